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

/// The labels completion offers at the `|` of `text`.
fn labels_at(text_with_cursor: &str) -> Vec<String> {
    let offset = text_with_cursor.find('|').unwrap();
    let text = text_with_cursor.replacen('|', "", 1);
    let mut docs = Documents::default();
    let uri = Uri::from_str("file:///nonexistent/c.shade").unwrap();
    docs.set(uri.clone(), text);
    let doc = docs.get(&uri).unwrap();
    completion::complete(&docs, doc, offset)
        .into_iter()
        .map(|i| i.label)
        .collect()
}

#[test]
fn completion_fits_the_place() {
    let types = [
        "float", "int", "bool", "color", "vec2", "vec3", "string", "texture",
    ];
    assert_eq!(labels_at("shader s(float a, |"), types);
    assert_eq!(labels_at("shader s() {\n    out |"), types);
    assert_eq!(labels_at("|"), ["shader", "import", "test"]);
    assert_eq!(labels_at("shader s() {}\n|"), ["shader", "import", "test"]);
    assert_eq!(
        labels_at("import \"a.shade\"\n|"),
        ["shader", "import", "test"]
    );
    assert!(labels_at("shader s() {\n    let x = image(\"te|\n}").is_empty());
    assert!(labels_at("shader s() {\n    // a ramp(|\n}").is_empty());
    let line_start = labels_at("shader s(float a) {\n    let b = 1\n    |\n}");
    assert_eq!(line_start[..2], ["let", "out"]);
    assert!(line_start.contains(&"a".to_string()) && line_start.contains(&"b".to_string()));
    // A record's fields inside `layeredTexture(layer(...))`.
    let fields = labels_at("shader s() {\n    let x = layeredTexture(layer(|");
    let node = crate::nodes::find("layeredTexture").unwrap();
    let expected: Vec<&str> = node
        .variadic
        .unwrap()
        .fields
        .iter()
        .map(|p| p.name)
        .collect();
    assert_eq!(fields[..expected.len()], expected[..]);
}
