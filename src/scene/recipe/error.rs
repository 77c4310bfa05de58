//! Recipe errors: the file, the line and column, the offending line with a caret, and a hint.

use std::ops::Range;
use std::path::{Path, PathBuf};

use crate::scene::SceneError;

/// Why a recipe could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum RecipeError {
    /// Something in the file is wrong; `excerpt` quotes the line with a caret under the spot.
    #[error("{}:{line}:{column}: {message}\n{excerpt}", file.display())]
    At {
        /// The recipe file.
        file: PathBuf,
        /// 1-based line.
        line: usize,
        /// 1-based column (in characters).
        column: usize,
        /// What is wrong, with a hint where there is one.
        message: String,
        /// The offending line and a caret line.
        excerpt: String,
    },
    /// The recipe could not be read.
    #[error("{}: cannot read: {source}", file.display())]
    Read {
        /// The recipe file.
        file: PathBuf,
        /// The operating-system error.
        source: std::io::Error,
    },
    /// A scene the recipe names could not be loaded.
    #[error(transparent)]
    Scene(#[from] SceneError),
}

/// A recipe's text, for turning byte spans into positions.
#[derive(Debug, Clone)]
pub struct Source {
    /// The recipe file.
    pub file: PathBuf,
    /// Its text.
    pub text: String,
}

impl Source {
    /// An error at byte range `span` (an empty or out-of-range span points at the file start).
    pub fn error(&self, span: Range<usize>, message: impl Into<String>) -> RecipeError {
        let start = span.start.min(self.text.len());
        let line_start = self.text[..start].rfind('\n').map_or(0, |i| i + 1);
        let line_end = self.text[start..]
            .find('\n')
            .map_or(self.text.len(), |i| start + i);
        let line = self.text[..start].matches('\n').count() + 1;
        let column = self.text[line_start..start].chars().count() + 1;
        let text = self.text[line_start..line_end].trim_end_matches('\r');
        let end = span.end.clamp(start, line_end);
        let width = self.text[start..end].chars().count().max(1);
        let gutter = line.to_string().len();
        let excerpt = format!(
            "{:gutter$} |\n{line} | {text}\n{:gutter$} | {}{}",
            "",
            "",
            " ".repeat(column - 1),
            "^".repeat(width)
        );
        RecipeError::At {
            file: self.file.clone(),
            line,
            column,
            message: message.into(),
            excerpt,
        }
    }

    /// The folder paths in the recipe are relative to.
    pub fn dir(&self) -> &Path {
        self.file.parent().unwrap_or(Path::new(""))
    }
}
