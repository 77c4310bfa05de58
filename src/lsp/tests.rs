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

/// A file whose shader being edited is broken (an unclosed call, a `let` without a value),
/// between two whole items.
const EDITING: &str = "shader paper(float grain = 1.0) {\n    out color Ci = rgb(grain, grain, grain)\n}\n/// Tones.\nshader toon(float scale = 2.0) {\n    let lit = clamp(luminance())\n    let tone = ramp(lit, interpolation: \n    let half =\n    out color Ci = tone * scale + paper(0.5)\n}\ntest \"t\" {\n    expect toon.Ci == #000000\n}\n";

fn editing() -> (Documents, Uri) {
    let mut docs = Documents::default();
    let uri = Uri::from_str("file:///nonexistent/editing.shade").unwrap();
    docs.set(uri.clone(), EDITING.to_string());
    (docs, uri)
}

/// The byte offset `d` bytes after the `n`th (0-based) `word` of `EDITING`.
fn at(word: &str, n: usize, d: usize) -> usize {
    EDITING.match_indices(word).nth(n).unwrap().0 + d
}

#[test]
fn a_broken_shader_answers_from_the_tree() {
    let (docs, uri) = editing();
    let doc = docs.get(&uri).unwrap();
    assert!(matches!(
        &doc.module.items[..],
        [
            crate::lang::ast::Item::Shader(_),
            crate::lang::ast::Item::Error(_),
            crate::lang::ast::Item::Test(_)
        ]
    ));
    // Completion: the enum's values right after `interpolation: ` of the unclosed `ramp(`.
    let labels = |offset: usize| -> Vec<String> {
        completion::complete(&docs, doc, offset)
            .into_iter()
            .map(|i| i.label)
            .collect()
    };
    let values = labels(at("interpolation: ", 0, 15));
    assert_eq!(values[..3], ["none", "linear", "exponentialUp"]);
    // A new argument of the unclosed call: the ports not given yet, then what a value can be
    // (the broken shader's own names among them, and the shader after it).
    let ports = labels(at("lit, ", 0, 5));
    for port in ["t", "interpolation", "colorGain", "lit", "scale"] {
        assert!(ports.contains(&port.to_string()), "{port} in {ports:?}");
    }
    // A value of the `let` without one: every name the broken shader binds, the shaders, nodes.
    let value = labels(at("let half =", 0, 10));
    for name in [
        "scale", "lit", "tone", "half", "Ci", "paper", "toon", "ramp",
    ] {
        assert!(value.contains(&name.to_string()), "{name}");
    }

    // Hover: the node of the unclosed call, and a binding of the broken shader as written.
    let hover = |offset: usize| {
        hover::hover(&docs, doc, offset).map(|h| match h.contents {
            lsp_types::HoverContents::Markup(m) => m.value,
            _ => String::new(),
        })
    };
    assert!(hover(at("ramp", 0, 1))
        .unwrap()
        .starts_with("```text\nramp — "));
    assert_eq!(
        hover(at("tone", 1, 2)).unwrap(),
        "```shade\nlet tone = ramp(lit, interpolation:\n```\n"
    );
    assert_eq!(
        hover(at("scale", 1, 0)).unwrap(),
        "```shade\nfloat scale = 2.0\n```\nparameter of `toon`\n"
    );
    assert_eq!(
        hover(at("paper(0.5)", 0, 0)).unwrap(),
        "```shade\nshader paper(float grain = 1.0)\n```\n"
    );

    // Definition: a name of the broken shader, a shader above it, from the test below it.
    let line_col = |offset: usize| {
        let l = definition::definition(&docs, doc, offset)
            .unwrap()
            .range
            .start;
        (l.line, l.character)
    };
    assert_eq!(line_col(at("tone", 1, 0)), (6, 8));
    assert_eq!(line_col(at("paper(0.5)", 0, 2)), (0, 7));
    assert_eq!(line_col(at("toon.Ci", 0, 1)), (4, 7));

    // Symbols: the broken shader with every name it binds, between the whole items.
    let syms = symbols::symbols(doc);
    let names: Vec<&str> = syms.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(names, ["paper", "toon", "t"]);
    let children: Vec<&str> = syms[1]
        .children
        .iter()
        .flatten()
        .map(|s| s.name.as_str())
        .collect();
    assert_eq!(children, ["scale", "lit", "tone", "half", "Ci"]);
}
