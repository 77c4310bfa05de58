//! Reading a source file into [`Sources`] (placeholder until the front end lands).

use super::diag::Diagnostic;
use super::source::{FileId, Sources};
use std::path::Path;

pub fn load(sources: &mut Sources, path: &Path) -> Result<FileId, Diagnostic> {
    let bytes = std::fs::read(path).map_err(|e| {
        Diagnostic::error("E0100", format!("cannot read `{}`: {e}", path.display()))
    })?;
    let text = String::from_utf8(bytes).map_err(|e| {
        Diagnostic::error(
            "E0101",
            format!(
                "`{}` is not UTF-8 (byte {})",
                path.display(),
                e.utf8_error().valid_up_to()
            ),
        )
    })?;
    Ok(sources.add(path.to_path_buf(), text))
}
