//! Flag groups shared by the commands (`#[command(flatten)]`): each flag is declared once,
//! with one help text, and read once.

use std::path::{Path, PathBuf};

use crate::nodes::BuildEnv;

use super::exit::{bad_usage, CliError};

/// `--set NAME=VALUE`: overrides of a graph's parameters.
#[derive(clap::Args, Clone, Debug, Default)]
pub struct SetArgs {
    /// Override a graph parameter: NAME=VALUE (e.g. scale=2.5, chalk=#f4f1ea, tint=rgb(1,0,0));
    /// a relative texture file resolves against the working folder
    #[arg(long = "set", value_name = "PARAM=VALUE")]
    pub set: Vec<String>,
}

impl SetArgs {
    /// The overrides as (name, value), each side trimmed.
    pub(crate) fn pairs(&self) -> Result<Vec<(String, String)>, CliError> {
        self.set
            .iter()
            .map(|s| {
                s.split_once('=')
                    .map(|(k, v)| (k.trim().to_string(), v.trim().to_string()))
                    .ok_or_else(|| bad_usage(format!("--set `{s}`: write NAME=VALUE")))
            })
            .collect()
    }
}

/// `--allow-path DIR`: folders a command may read besides those of the files it names.
#[derive(clap::Args, Clone, Debug, Default)]
pub struct PathArgs {
    /// Let the command read files (imports, textures, buffers) under DIR too
    #[arg(long = "allow-path", value_name = "DIR")]
    pub allow_path: Vec<PathBuf>,
}

impl PathArgs {
    /// The folders the graphs of a job on `scene` may read: the graph's, the scene's and
    /// every `--allow-path`.
    pub(crate) fn env(&self, graph: Option<&Path>, scene: &Path) -> BuildEnv {
        env_for(graph, &self.allow_path, scene)
    }
}

/// The folders graphs may read: `graph`'s and `scene`'s folders and `extra`.
pub(crate) fn env_for(graph: Option<&Path>, extra: &[PathBuf], scene: &Path) -> BuildEnv {
    let folder = |p: &Path| match p.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let roots = graph
        .map(folder)
        .into_iter()
        .chain(std::iter::once(folder(scene)))
        .chain(extra.iter().cloned());
    BuildEnv::allowing(roots)
}

/// `--width`, `--height`, `--spp`: the size and samples of a render.
#[derive(clap::Args, Clone, Debug, Default)]
pub struct SizeArgs {
    /// Image width in pixels (default: the recipe's, else 640)
    #[arg(long)]
    pub width: Option<u32>,
    /// Image height in pixels (default: the recipe's, else 480)
    #[arg(long)]
    pub height: Option<u32>,
    /// Samples per pixel (rounded to a perfect square)
    #[arg(long)]
    pub spp: Option<u32>,
}
