//! What can go wrong while serving: each kind is answered with its JSON-RPC error code.

use lsp_server::ErrorCode;

#[derive(Debug, thiserror::Error)]
pub enum LspError {
    /// The editor's end of stdin or stdout failed: the session is over.
    #[error("the connection failed: {0}")]
    Io(#[from] std::io::Error),
    #[error("`{method}`: the parameters do not fit: {message}")]
    BadParams { method: String, message: String },
    #[error("`{0}` before `initialize`")]
    NotInitialized(String),
    #[error("`{0}` after `shutdown`")]
    ShutDown(String),
    #[error("no method `{0}`")]
    UnknownMethod(String),
    /// A handler failed where it never should (a panic, caught): a bug to report.
    #[error("internal error in `{method}`: {message} (please report this with the file)")]
    Internal { method: String, message: String },
}

impl LspError {
    /// The JSON-RPC error code the editor is answered with.
    pub fn code(&self) -> i32 {
        match self {
            LspError::Io(_) | LspError::Internal { .. } => ErrorCode::InternalError as i32,
            LspError::BadParams { .. } => ErrorCode::InvalidParams as i32,
            LspError::NotInitialized(_) => ErrorCode::ServerNotInitialized as i32,
            LspError::ShutDown(_) => ErrorCode::InvalidRequest as i32,
            LspError::UnknownMethod(_) => ErrorCode::MethodNotFound as i32,
        }
    }
}
