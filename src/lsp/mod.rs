//! `shadetree lsp`: a language server for `.shade` files over stdin/stdout (JSON-RPC framed
//! by `Content-Length`, with `lsp-server`'s messages and `lsp-types`' shapes).
//!
//! It reports what `shadetree check` reports, as the editor types (the open document's text,
//! not the file on disk), and answers hover, completion, signature help, go-to-definition,
//! references, rename, document symbols, quick fixes for "did you mean" hints and formatting
//! (the layout of `shadetree fmt`). The node registry is the one source of node names, ports, defaults and docs.
//!
//! One job per file: [`transport`] (frames on the wire), [`server`] (the session and its
//! dispatch), [`documents`] (open texts and the library they load with), [`position`] (byte
//! offsets and UTF-16 positions), [`uri`] (file URIs), [`outline`] (the items of a text's
//! syntax tree, broken ones as far as they read), [`cursor`] (the name and the call at a
//! position, from the same tree),
//! [`analysis`] (what a called name is), and one file per feature: [`diagnostics`],
//! [`hover`], [`completion`], [`signature`], [`definition`], [`references`] (and rename),
//! [`symbols`], [`actions`], [`formatting`].

pub mod actions;
pub mod analysis;
pub mod completion;
pub mod cursor;
pub mod definition;
pub mod diagnostics;
pub mod documents;
pub mod error;
pub mod formatting;
pub mod hover;
pub mod outline;
pub mod position;
pub mod references;
pub mod server;
pub mod signature;
pub mod symbols;
#[cfg(test)]
mod tests;
pub mod transport;
pub mod uri;

pub use error::LspError;
pub use server::serve;
