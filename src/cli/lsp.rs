//! `shadetree lsp`: the language server on stdin/stdout ([`crate::lsp`]).

#[derive(clap::Args, Debug)]
pub struct LspArgs {
    #[command(flatten)]
    pub allow: super::flags::PathArgs,
}

/// Exit 0 after `shutdown` and `exit`, 1 when the editor left without `shutdown` or the
/// connection failed.
pub fn run() -> u8 {
    let stdin = std::io::stdin();
    let stdout = std::io::stdout();
    match crate::lsp::serve(stdin.lock(), stdout.lock(), crate::io::current()) {
        Ok(clean) => u8::from(!clean),
        Err(e) => {
            crate::cli::colour::eprint_error(&format!("shadetree lsp: {e}"));
            1
        }
    }
}
