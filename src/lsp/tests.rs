//! Every request at every position of broken and half-typed texts answers without a panic.

use super::documents::Documents;
use super::{
    actions, completion, definition, diagnostics, formatting, hover, references, signature, symbols,
};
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
        signature::signature_help(&docs, doc, offset);
        references::references(&docs, doc, offset);
        let _ = references::rename(&docs, doc, offset, "renamed");
    }
    let whole = lsp_types::Range::new(
        doc.lines.position(TEXT, 0),
        doc.lines.position(TEXT, TEXT.len()),
    );
    actions::code_actions(&docs, doc, whole);
    assert_eq!(formatting::formatting(doc), None);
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
    // A value of the `let` without one: every other name the broken shader binds, the
    // shaders, nodes; not the binding being defined.
    let value = labels(at("let half =", 0, 10));
    for name in ["scale", "lit", "tone", "Ci", "paper", "toon", "ramp"] {
        assert!(value.contains(&name.to_string()), "{name}");
    }
    assert!(!value.contains(&"half".to_string()), "{value:?}");
    let inside = labels(at("clamp(", 0, 6));
    assert!(!inside.contains(&"lit".to_string()) && inside.contains(&"tone".to_string()));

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

/// Documents opened from `(uri, text)` pairs.
fn open(files: &[(&str, &str)]) -> Documents {
    let mut docs = Documents::default();
    for (uri, text) in files {
        docs.set(Uri::from_str(uri).unwrap(), text.to_string());
    }
    docs
}

const TOON: &str = "shader toon(float scale = 2.0) {\n    let lit = clamp(luminance()) * scale\n    out color Ci = rgb(lit, lit, scale)\n}\n";

/// (line, character) of each location's start, sorted, with its file name.
fn starts(found: &[lsp_types::Location]) -> Vec<(String, u32, u32)> {
    let mut v: Vec<(String, u32, u32)> = found
        .iter()
        .map(|l| {
            let name = l.uri.as_str().rsplit('/').next().unwrap().to_string();
            (name, l.range.start.line, l.range.start.character)
        })
        .collect();
    v.sort();
    v
}

#[test]
fn signature_help_marks_the_port_the_argument_fills() {
    let text = "shader s() {\n    let x = ramp(lit, interpolation: none)\n}\n";
    let docs = open(&[("file:///nonexistent/s.shade", text)]);
    let doc = docs.all().next().unwrap();
    let active = |offset: usize| {
        let h = signature::signature_help(&docs, doc, offset).unwrap();
        let sig = &h.signatures[0];
        let k = h.active_parameter.unwrap() as usize;
        match &sig.parameters.as_ref().unwrap()[k].label {
            lsp_types::ParameterLabel::Simple(l) => (sig.label.clone(), l.clone()),
            _ => panic!(),
        }
    };
    let (label, first) = active(text.find("lit").unwrap());
    assert!(label.starts_with("ramp(t: "), "{label}");
    assert!(first.starts_with("t: "), "{first}");
    let (_, named) = active(text.find("none").unwrap());
    assert!(named.starts_with("interpolation: "), "{named}");
    assert!(signature::signature_help(&docs, doc, text.find("let").unwrap()).is_none());
}

#[test]
fn references_and_rename_of_a_binding_stay_in_its_shader() {
    let docs = open(&[("file:///nonexistent/toon.shade", TOON)]);
    let doc = docs.all().next().unwrap();
    let lit = TOON.find("lit").unwrap();
    let found = references::references(&docs, doc, lit + 1).unwrap();
    let f = |l, c| ("toon.shade".to_string(), l, c);
    assert_eq!(starts(&found), [f(1, 8), f(2, 23), f(2, 28)]);
    let scale = TOON.rfind("scale").unwrap();
    let found = references::references(&docs, doc, scale).unwrap();
    assert_eq!(starts(&found), [f(0, 18), f(1, 35), f(2, 33)]);

    let edit = references::rename(&docs, doc, lit, "light")
        .unwrap()
        .unwrap();
    let edits = &edit.changes.unwrap()[&doc.uri];
    assert_eq!(edits.len(), 3);
    assert!(edits.iter().all(|e| e.new_text == "light"));
    assert!(references::rename(&docs, doc, lit, "let").is_err());
    assert!(references::rename(&docs, doc, lit, "2x").is_err());
    assert_eq!(
        references::rename(&docs, doc, lit, "scale").unwrap_err(),
        "`scale` is already bound in shader `toon`"
    );
}

#[test]
#[allow(clippy::mutable_key_type)] // lsp-types' `WorkspaceEdit::changes`, keyed by `Uri`
fn rename_of_a_shader_reaches_the_files_importing_it() {
    let lib = "shader paper(float grain = 1.0) {\n    out color Ci = rgb(grain, grain, grain)\n}\n";
    let main =
        "import \"lib.shade\"\n\nshader toon() {\n    out color Ci = paper(0.5).Ci * paper\n}\n";
    // A file with its own `paper` is not touched.
    let other = "shader paper() {\n    out color Ci = #fff\n}\n";
    let docs = open(&[
        ("file:///nonexistent/dir/lib.shade", lib),
        ("file:///nonexistent/dir/main.shade", main),
        ("file:///nonexistent/dir/other.shade", other),
    ]);
    let doc = docs
        .all()
        .find(|d| d.uri.as_str().ends_with("main.shade"))
        .unwrap();
    let at = main.find("paper").unwrap();
    let found = references::references(&docs, doc, at).unwrap();
    let f = |n: &str, l, c| (n.to_string(), l, c);
    assert_eq!(
        starts(&found),
        [
            f("lib.shade", 0, 7),
            f("main.shade", 3, 19),
            f("main.shade", 3, 35)
        ]
    );
    // From the definition too.
    let lib_doc = docs
        .all()
        .find(|d| d.uri.as_str().ends_with("lib.shade"))
        .unwrap();
    let again = references::references(&docs, lib_doc, 8).unwrap();
    assert_eq!(starts(&again), starts(&found));
    let edit = references::rename(&docs, doc, at, "sheet")
        .unwrap()
        .unwrap();
    let changes = edit.changes.unwrap();
    assert_eq!(changes.len(), 2);
    assert_eq!(changes[&lib_doc.uri].len(), 1);
    assert_eq!(changes[&doc.uri].len(), 2);
}

#[test]
fn a_did_you_mean_hint_is_a_quick_fix() {
    let text = "shader s() {\n    out float f = lumnance()\n}\n";
    let docs = open(&[("file:///nonexistent/s.shade", text)]);
    let doc = docs.all().next().unwrap();
    let line = lsp_types::Range::new(
        lsp_types::Position::new(1, 0),
        lsp_types::Position::new(1, 4),
    );
    let everything = lsp_types::Range::new(
        lsp_types::Position::new(0, 0),
        lsp_types::Position::new(3, 0),
    );
    assert!(actions::code_actions(&docs, doc, line).is_empty());
    let found = actions::code_actions(&docs, doc, everything);
    let [lsp_types::CodeActionOrCommand::CodeAction(a)] = &found[..] else {
        panic!("{found:?}");
    };
    assert_eq!(a.title, "Replace `lumnance` with `luminance`");
    let edits = &a.edit.as_ref().unwrap().changes.as_ref().unwrap()[&doc.uri];
    assert_eq!(edits[0].new_text, "luminance");
    assert_eq!(
        edits[0].range,
        lsp_types::Range::new(
            lsp_types::Position::new(1, 18),
            lsp_types::Position::new(1, 26)
        )
    );
}

#[test]
fn formatting_is_the_layout_of_fmt() {
    let text = "shader s(float a=1){\nlet x=a*2\nout float f=x // why\n}\n";
    let docs = open(&[
        ("file:///nonexistent/a.shade", text),
        ("file:///nonexistent/b.shade", TOON),
        (
            "file:///nonexistent/c.shade",
            "shader s() {\n    let x = ramp(\n}\n",
        ),
    ]);
    let mut all = docs.all();
    let edits = formatting::formatting(all.next().unwrap()).unwrap();
    assert_eq!(edits.len(), 1);
    assert_eq!(
        edits[0].new_text,
        "shader s(float a = 1) {\n    let x = a * 2\n    out float f = x // why\n}\n"
    );
    assert_eq!(
        edits[0].range,
        lsp_types::Range::new(
            lsp_types::Position::new(0, 0),
            lsp_types::Position::new(4, 0)
        )
    );
    assert_eq!(
        formatting::formatting(all.next().unwrap()),
        Some(Vec::new())
    );
    assert_eq!(formatting::formatting(all.next().unwrap()), None);
}
