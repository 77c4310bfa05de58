//! The session: the `initialize` handshake, requests answered in order, diagnostics
//! published once the editor has nothing more queued (a burst of edits is checked once), and
//! `shutdown`/`exit`. A handler that panics answers its request with an internal error (and
//! the panic is logged to stderr); the session goes on.

use super::documents::Documents;
use super::error::LspError;
use super::transport::{self, Frame, Wire};
use super::uri::to_path;
use super::{
    actions, completion, definition, diagnostics, formatting, hover, references, signature, symbols,
};
use crate::io::{self, Policy};
use lsp_server::{Message, Notification, Request, Response};
use lsp_types::notification::{
    DidChangeTextDocument, DidCloseTextDocument, DidOpenTextDocument, DidSaveTextDocument,
    LogMessage, Notification as _, PublishDiagnostics,
};
use lsp_types::request::{
    CodeActionRequest, Completion, DocumentSymbolRequest, Formatting, GotoDefinition, HoverRequest,
    Initialize, References, Rename, Request as _, Shutdown, SignatureHelpRequest,
};
use lsp_types::{
    CodeActionKind, CodeActionOptions, CodeActionProviderCapability, CompletionOptions,
    CompletionResponse, DocumentSymbolResponse, GotoDefinitionResponse, HoverProviderCapability,
    InitializeResult, LogMessageParams, MessageType, OneOf, PositionEncodingKind,
    PublishDiagnosticsParams, ServerCapabilities, ServerInfo, SignatureHelpOptions,
    TextDocumentPositionParams, TextDocumentSyncCapability, TextDocumentSyncKind,
    TextDocumentSyncOptions, TextDocumentSyncSaveOptions, Uri,
};
use serde::de::DeserializeOwned;
use serde_json::Value;
use std::collections::BTreeSet;
use std::io::{Read, Write};
use std::panic::{catch_unwind, AssertUnwindSafe};

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum State {
    Starting,
    Running,
    ShutDown,
}

struct Server<W: Write> {
    out: W,
    docs: Documents,
    /// The roots every document may read (the command line's `--allow-path` folders).
    base: Policy,
    /// `base` and the root of each open document: the policy installed.
    policy: Policy,
    state: State,
    /// Documents whose diagnostics are to be published.
    dirty: BTreeSet<String>,
}

/// Serves one session from `input` to `output`, reading files under `policy` and the root of
/// each open document ([`io::root_of`]; a closed document's root is dropped again).
/// Returns whether the editor ended it properly (`shutdown` before `exit`).
pub fn serve(input: impl Read, output: impl Write, policy: Policy) -> Result<bool, LspError> {
    let mut input = Wire::new(input);
    let mut s = Server {
        out: output,
        docs: Documents::default(),
        base: policy.clone(),
        policy,
        state: State::Starting,
        dirty: BTreeSet::new(),
    };
    loop {
        if !input.has_buffered() {
            s.publish()?;
        }
        match transport::read(&mut input)? {
            Frame::End => return Ok(s.state == State::ShutDown),
            Frame::Garbage(why) => s.log(&format!("shadetree lsp: ignored {why}"))?,
            Frame::Message(Message::Request(r)) => {
                let response = s.answer(r);
                transport::write(&mut s.out, response.into())?;
            }
            Frame::Message(Message::Notification(n)) if n.method == "exit" => {
                return Ok(s.state == State::ShutDown);
            }
            Frame::Message(Message::Notification(n)) => s.notified(n),
            // The server sends no requests, so a response answers nothing.
            Frame::Message(Message::Response(r)) => {
                eprintln!(
                    "shadetree lsp: ignored a response to no request ({:?})",
                    r.id
                )
            }
        }
    }
}

/// The message of a caught panic.
fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "a panic".into())
}

fn params<P: DeserializeOwned>(method: &str, v: Value) -> Result<P, LspError> {
    serde_json::from_value(v).map_err(|e| LspError::BadParams {
        method: method.to_string(),
        message: e.to_string(),
    })
}

fn json(v: impl serde::Serialize) -> Value {
    serde_json::to_value(v).unwrap_or(Value::Null)
}

impl<W: Write> Server<W> {
    fn answer(&mut self, r: Request) -> Response {
        let method = r.method.clone();
        let result = catch_unwind(AssertUnwindSafe(|| self.request(&r.method, r.params)))
            .unwrap_or_else(|p| {
                Err(LspError::Internal {
                    method: method.clone(),
                    message: panic_message(&*p),
                })
            });
        match result {
            Ok(v) => Response::new_ok(r.id, v),
            Err(e) => {
                if matches!(e, LspError::Internal { .. }) {
                    eprintln!("shadetree lsp: {e}");
                }
                Response::new_err(r.id, e.code(), e.to_string())
            }
        }
    }

    fn request(&mut self, method: &str, p: Value) -> Result<Value, LspError> {
        match (self.state, method) {
            (State::Starting, Initialize::METHOD) => self.initialize(p),
            (State::Starting, _) => Err(LspError::NotInitialized(method.into())),
            (State::ShutDown, _) => Err(LspError::ShutDown(method.into())),
            (_, Initialize::METHOD) => Err(LspError::BadParams {
                method: method.into(),
                message: "the session is already initialized".into(),
            }),
            (_, Shutdown::METHOD) => {
                self.state = State::ShutDown;
                Ok(Value::Null)
            }
            (_, HoverRequest::METHOD) => {
                let q: lsp_types::HoverParams = params(method, p)?;
                Ok(
                    self.at(&q.text_document_position_params, |docs, doc, offset| {
                        json(hover::hover(docs, doc, offset))
                    }),
                )
            }
            (_, Completion::METHOD) => {
                let q: lsp_types::CompletionParams = params(method, p)?;
                Ok(self.at(&q.text_document_position, |docs, doc, offset| {
                    json(CompletionResponse::Array(completion::complete(
                        docs, doc, offset,
                    )))
                }))
            }
            (_, GotoDefinition::METHOD) => {
                let q: lsp_types::GotoDefinitionParams = params(method, p)?;
                Ok(
                    self.at(&q.text_document_position_params, |docs, doc, offset| {
                        json(
                            definition::definition(docs, doc, offset)
                                .map(GotoDefinitionResponse::Scalar),
                        )
                    }),
                )
            }
            (_, SignatureHelpRequest::METHOD) => {
                let q: lsp_types::SignatureHelpParams = params(method, p)?;
                Ok(
                    self.at(&q.text_document_position_params, |docs, doc, offset| {
                        json(signature::signature_help(docs, doc, offset))
                    }),
                )
            }
            (_, References::METHOD) => {
                let q: lsp_types::ReferenceParams = params(method, p)?;
                Ok(self.at(&q.text_document_position, |docs, doc, offset| {
                    json(references::references(docs, doc, offset))
                }))
            }
            (_, Rename::METHOD) => {
                let q: lsp_types::RenameParams = params(method, p)?;
                let at = &q.text_document_position;
                let Some(doc) = self.docs.get(&at.text_document.uri) else {
                    return Ok(Value::Null);
                };
                let offset = doc.offset(at.position);
                references::rename(&self.docs, doc, offset, &q.new_name)
                    .map(json)
                    .map_err(|message| LspError::BadParams {
                        method: method.into(),
                        message,
                    })
            }
            (_, CodeActionRequest::METHOD) => {
                let q: lsp_types::CodeActionParams = params(method, p)?;
                Ok(match self.docs.get(&q.text_document.uri) {
                    Some(doc) => json(actions::code_actions(&self.docs, doc, q.range)),
                    None => Value::Null,
                })
            }
            (_, Formatting::METHOD) => {
                let q: lsp_types::DocumentFormattingParams = params(method, p)?;
                Ok(match self.docs.get(&q.text_document.uri) {
                    Some(doc) => json(formatting::formatting(doc)),
                    None => Value::Null,
                })
            }
            (_, DocumentSymbolRequest::METHOD) => {
                let q: lsp_types::DocumentSymbolParams = params(method, p)?;
                Ok(match self.docs.get(&q.text_document.uri) {
                    Some(doc) => json(DocumentSymbolResponse::Nested(symbols::symbols(doc))),
                    None => Value::Null,
                })
            }
            _ => Err(LspError::UnknownMethod(method.into())),
        }
    }

    /// Runs `f` on the open document and byte offset of `at` (null for a closed document).
    fn at(
        &self,
        at: &TextDocumentPositionParams,
        f: impl FnOnce(&Documents, &super::documents::Doc, usize) -> Value,
    ) -> Value {
        match self.docs.get(&at.text_document.uri) {
            Some(doc) => f(&self.docs, doc, doc.offset(at.position)),
            None => Value::Null,
        }
    }

    /// The workspace folders grant nothing: a document reads under its own root (the
    /// project holding it) as the command line does, so opening a file never opens a folder
    /// for the others.
    fn initialize(&mut self, p: Value) -> Result<Value, LspError> {
        let _: lsp_types::InitializeParams = params(Initialize::METHOD, p)?;
        io::install(self.policy.clone());
        self.state = State::Running;
        Ok(json(InitializeResult {
            capabilities: capabilities(),
            server_info: Some(ServerInfo {
                name: "shadetree".into(),
                version: Some(env!("CARGO_PKG_VERSION").into()),
            }),
        }))
    }

    fn notified(&mut self, n: Notification) {
        if self.state != State::Running {
            return;
        }
        let method = n.method.clone();
        let done = catch_unwind(AssertUnwindSafe(|| self.notification(n)));
        let failed = match done {
            Ok(r) => r.err(),
            Err(p) => Some(LspError::Internal {
                method,
                message: panic_message(&*p),
            }),
        };
        if let Some(e) = failed {
            eprintln!("shadetree lsp: {e}");
        }
    }

    fn notification(&mut self, n: Notification) -> Result<(), LspError> {
        let method = n.method.as_str();
        match method {
            DidOpenTextDocument::METHOD => {
                let q: lsp_types::DidOpenTextDocumentParams = params(method, n.params)?;
                self.open(q.text_document.uri, q.text_document.text);
            }
            DidChangeTextDocument::METHOD => {
                let q: lsp_types::DidChangeTextDocumentParams = params(method, n.params)?;
                let uri = q.text_document.uri;
                let Some(doc) = self.docs.get(&uri) else {
                    return Ok(());
                };
                let mut text = doc.text.clone();
                for c in q.content_changes {
                    text = match c.range {
                        // Full sync is asked for; a ranged edit is applied all the same.
                        Some(r) => {
                            let ix = super::position::LineIndex::new(&text);
                            let (a, b) = (ix.offset(&text, r.start), ix.offset(&text, r.end));
                            let (a, b) = (a.min(b), a.max(b));
                            format!("{}{}{}", &text[..a], c.text, &text[b..])
                        }
                        None => c.text,
                    };
                }
                self.open(uri, text);
            }
            DidCloseTextDocument::METHOD => {
                let q: lsp_types::DidCloseTextDocumentParams = params(method, n.params)?;
                if self.docs.close(&q.text_document.uri).is_some() {
                    self.follow_documents();
                    self.send_diagnostics(q.text_document.uri, Vec::new())?;
                    self.dirty
                        .extend(self.docs.uris().iter().map(|u| u.as_str().to_string()));
                }
            }
            DidSaveTextDocument::METHOD => {
                self.dirty
                    .extend(self.docs.uris().iter().map(|u| u.as_str().to_string()));
            }
            _ => {}
        }
        Ok(())
    }

    /// Sets a document's text; every open document is checked again (any may import it).
    fn open(&mut self, uri: Uri, text: String) {
        self.docs.set(uri, text);
        self.follow_documents();
        self.dirty
            .extend(self.docs.uris().iter().map(|u| u.as_str().to_string()));
    }

    /// Installs the base roots and the root of each open document (and no other).
    fn follow_documents(&mut self) {
        let mut now = self.base.clone();
        for uri in self.docs.uris() {
            if let Some(path) = to_path(&uri) {
                now.add_root(&io::root_of(&path));
            }
        }
        if now != self.policy {
            self.policy = now;
            io::install(self.policy.clone());
        }
    }

    /// A line for the editor's log (and stderr).
    fn log(&mut self, message: &str) -> Result<(), LspError> {
        eprintln!("{message}");
        let p = LogMessageParams {
            typ: MessageType::WARNING,
            message: message.to_string(),
        };
        let n = Notification::new(LogMessage::METHOD.into(), p);
        transport::write(&mut self.out, n.into())?;
        Ok(())
    }

    /// Publishes the diagnostics of every document changed since the last time.
    fn publish(&mut self) -> Result<(), LspError> {
        for key in std::mem::take(&mut self.dirty) {
            let Some(uri) = self.docs.uris().into_iter().find(|u| u.as_str() == key) else {
                continue;
            };
            let found = catch_unwind(AssertUnwindSafe(|| {
                self.docs
                    .get(&uri)
                    .map(|doc| diagnostics::of(&self.docs, doc))
            }));
            match found {
                Ok(Some(d)) => self.send_diagnostics(uri, d)?,
                Ok(None) => {}
                Err(p) => eprintln!(
                    "shadetree lsp: {}",
                    LspError::Internal {
                        method: "checking the document".into(),
                        message: panic_message(&*p)
                    }
                ),
            }
        }
        Ok(())
    }

    fn send_diagnostics(
        &mut self,
        uri: Uri,
        diagnostics: Vec<lsp_types::Diagnostic>,
    ) -> Result<(), LspError> {
        let p = PublishDiagnosticsParams {
            uri,
            diagnostics,
            version: None,
        };
        let n = Notification::new(PublishDiagnostics::METHOD.into(), p);
        transport::write(&mut self.out, n.into())?;
        Ok(())
    }
}

fn capabilities() -> ServerCapabilities {
    ServerCapabilities {
        position_encoding: Some(PositionEncodingKind::UTF16),
        text_document_sync: Some(TextDocumentSyncCapability::Options(
            TextDocumentSyncOptions {
                open_close: Some(true),
                change: Some(TextDocumentSyncKind::FULL),
                save: Some(TextDocumentSyncSaveOptions::Supported(true)),
                ..TextDocumentSyncOptions::default()
            },
        )),
        hover_provider: Some(HoverProviderCapability::Simple(true)),
        completion_provider: Some(CompletionOptions {
            trigger_characters: Some(vec!["(".into(), ",".into(), ":".into()]),
            ..CompletionOptions::default()
        }),
        signature_help_provider: Some(SignatureHelpOptions {
            trigger_characters: Some(vec!["(".into(), ",".into()]),
            ..SignatureHelpOptions::default()
        }),
        definition_provider: Some(OneOf::Left(true)),
        references_provider: Some(OneOf::Left(true)),
        rename_provider: Some(OneOf::Left(true)),
        code_action_provider: Some(CodeActionProviderCapability::Options(CodeActionOptions {
            code_action_kinds: Some(vec![CodeActionKind::QUICKFIX]),
            ..CodeActionOptions::default()
        })),
        document_formatting_provider: Some(OneOf::Left(true)),
        document_symbol_provider: Some(OneOf::Left(true)),
        ..ServerCapabilities::default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;
    use std::str::FromStr;

    /// A running session with `text` open at `uri` (no policy installed: the process's is
    /// shared by the other tests).
    fn session(uri: &str, text: &str) -> Server<Vec<u8>> {
        let mut s = Server {
            out: Vec::new(),
            docs: Documents::default(),
            base: Policy::default(),
            policy: Policy::default(),
            state: State::Running,
            dirty: BTreeSet::new(),
        };
        s.docs.set(Uri::from_str(uri).unwrap(), text.to_string());
        s
    }

    #[test]
    fn the_new_requests_are_advertised_and_answered() {
        let caps = json(capabilities());
        for key in [
            "signatureHelpProvider",
            "referencesProvider",
            "renameProvider",
            "codeActionProvider",
            "documentFormattingProvider",
        ] {
            assert!(!caps[key].is_null(), "{key} in {caps}");
        }
        let uri = "file:///nonexistent/s.shade";
        let text = "shader s(float a=1) {\n    out float f = lumnance() * a\n}\n";
        let mut s = session(uri, text);
        let doc = json!({"uri": uri});
        let at = |line: u32, character: u32| json!({"textDocument": doc, "position": {"line": line, "character": character}});
        let r = s
            .request(
                "textDocument/formatting",
                json!({"textDocument": doc, "options": {"tabSize": 4, "insertSpaces": true}}),
            )
            .unwrap();
        assert_eq!(
            r[0]["newText"],
            "shader s(float a = 1) {\n    out float f = lumnance() * a\n}\n"
        );
        // Inside `lumnance(`: no such node, so no signature.
        let r = s.request("textDocument/signatureHelp", at(1, 27)).unwrap();
        assert!(r.is_null(), "{r}");
        let mut rename = at(1, 32);
        rename["newName"] = json!("amount");
        let r = s.request("textDocument/rename", rename).unwrap();
        assert_eq!(r["changes"][uri].as_array().unwrap().len(), 2, "{r}");
        let mut refs = at(0, 15);
        refs["context"] = json!({"includeDeclaration": true});
        let r = s.request("textDocument/references", refs).unwrap();
        assert_eq!(r.as_array().unwrap().len(), 2, "{r}");
        let r = s
            .request(
                "textDocument/codeAction",
                json!({"textDocument": doc, "range": {"start": {"line": 1, "character": 20}, "end": {"line": 1, "character": 20}}, "context": {"diagnostics": []}}),
            )
            .unwrap();
        assert_eq!(r[0]["title"], "Replace `lumnance` with `luminance`", "{r}");
        let mut bad = at(1, 32);
        bad["newName"] = json!("let");
        assert!(matches!(
            s.request("textDocument/rename", bad),
            Err(LspError::BadParams { .. })
        ));
    }
}
