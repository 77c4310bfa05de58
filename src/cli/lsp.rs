//! `shadetree lsp`: the language server on stdin/stdout ([`crate::lsp`]).

use std::path::PathBuf;

#[derive(clap::Args, Debug)]
pub struct LspArgs {
    /// Let the documents read imports and textures under DIR too (besides the root of each
    /// open document, which a closed one no longer grants)
    #[arg(long = "allow-path", value_name = "DIR")]
    pub allow_path: Vec<PathBuf>,
}

/// Exit 0 after `shutdown` and `exit`, 1 when the editor left without `shutdown` or the
/// connection failed.
pub fn run() -> u8 {
    let stdin = std::io::stdin();
    let stdout = std::io::stdout();
    match crate::lsp::serve(stdin.lock(), stdout.lock(), crate::io::policy::current()) {
        Ok(clean) => u8::from(!clean),
        Err(e) => {
            eprintln!("error: shadetree lsp: {e}");
            1
        }
    }
}
