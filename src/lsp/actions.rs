//! Code actions: a quick fix for each "did you mean" hint of the checker's diagnostics in the
//! requested range, replacing the misspelt name with the suggestion (one fix for each of tied
//! suggestions, the first preferred).

use super::documents::{Doc, Documents};
use lsp_types::{CodeAction, CodeActionKind, CodeActionOrCommand, Range, TextEdit, WorkspaceEdit};
use std::collections::HashMap;

pub fn code_actions(docs: &Documents, doc: &Doc, range: Range) -> Vec<CodeActionOrCommand> {
    let (_, file, diags) = docs.check(doc);
    let mut out = Vec::new();
    for d in diags.iter() {
        let (Some(l), Some(hint)) = (&d.primary, &d.hint) else {
            continue;
        };
        if Some(l.span.file) != file {
            continue;
        }
        let at = doc.range(l.span.range());
        let written = doc.text.get(l.span.range()).unwrap_or("");
        if !overlaps(at, range) || !is_word(written) {
            continue;
        }
        for (k, s) in suggestions(hint).into_iter().enumerate() {
            let edit = TextEdit::new(at, s.to_string());
            out.push(CodeActionOrCommand::CodeAction(CodeAction {
                title: format!("Replace `{written}` with `{s}`"),
                kind: Some(CodeActionKind::QUICKFIX),
                edit: Some(WorkspaceEdit {
                    changes: Some(HashMap::from([(doc.uri.clone(), vec![edit])])),
                    ..WorkspaceEdit::default()
                }),
                is_preferred: Some(k == 0),
                ..CodeAction::default()
            }));
        }
    }
    out
}

/// The names a hint suggests: the backquoted words of its "did you mean `a` or `b`?".
fn suggestions(hint: &str) -> Vec<&str> {
    let Some(at) = hint.find("did you mean ") else {
        return Vec::new();
    };
    let rest = &hint[at + "did you mean ".len()..];
    let rest = &rest[..rest.find('?').unwrap_or(rest.len())];
    rest.split('`')
        .skip(1)
        .step_by(2)
        .filter(|w| is_word(w))
        .collect()
}

fn is_word(s: &str) -> bool {
    !s.is_empty() && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// Whether two ranges share a position (an empty request range at the diagnostic counts).
fn overlaps(a: Range, b: Range) -> bool {
    a.start <= b.end && b.start <= a.end
}

#[cfg(test)]
mod tests {
    #[test]
    fn suggestions_are_the_quoted_names() {
        assert_eq!(super::suggestions("did you mean `ramp`?"), ["ramp"]);
        assert_eq!(
            super::suggestions("did you mean `ramp` or `remap`? (see `shadetree nodes`)"),
            ["ramp", "remap"]
        );
        assert!(super::suggestions("write a value").is_empty());
    }
}
