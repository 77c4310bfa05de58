//! Every request at every position of broken and half-typed texts answers without a panic.

use super::documents::Documents;
use super::{completion, definition, diagnostics, hover, symbols};
use lsp_types::Uri;
use std::str::FromStr;

const TEXT: &str = "import \"lib/nowhere.shade\"\n/// Doc é.\nshader s(float a = 1, color c = #fff, ) {\n    let x = ramp(clamp(a), interpolation: none) { 0: c, 0.5: rgb(1, 0, 𝄞) }\n    let y = layeredTexture(layer(x, alpha: a), layer(\n    out color Ci = x.outColor * y + s.Ci\n    out float f = noise(\"unterminated\n}\ntest \"t\" { given a = 2\n expect s.Ci == x within }\n/* open";

#[test]
fn no_position_of_a_broken_text_makes_a_handler_fail() {
    let mut docs = Documents::default();
    let uri = Uri::from_str("file:///nonexistent/dir/t.shade").unwrap();
    for end in (0..=TEXT.len()).filter(|&i| TEXT.is_char_boundary(i)) {
        docs.set(uri.clone(), TEXT[..end].to_string());
        let doc = docs.get(&uri).unwrap();
        completion::complete(&docs, doc, end);
        hover::hover(&docs, doc, end);
        symbols::symbols(doc);
    }
    docs.set(uri.clone(), TEXT.to_string());
    let doc = docs.get(&uri).unwrap();
    assert!(!diagnostics::of(&docs, doc).is_empty());
    for at in 0..=TEXT.len() + 2 {
        let pos = doc.lines.position(TEXT, at);
        let offset = doc.offset(pos);
        completion::complete(&docs, doc, offset);
        hover::hover(&docs, doc, offset);
        definition::definition(&docs, doc, offset);
    }
}
