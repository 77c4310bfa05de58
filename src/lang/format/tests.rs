use super::{format, FormatError};
use crate::lang::FileId;

fn fmt(text: &str) -> String {
    match format(FileId(0), text) {
        Ok(s) => s,
        Err(e) => panic!("{e}: {e:?}"),
    }
}

/// `text` formats to `want`, and `want` to itself.
fn check(text: &str, want: &str) {
    assert_eq!(fmt(text), want);
    assert_eq!(fmt(want), want);
}

#[test]
fn spacing_is_canonical() {
    check(
        "shader s(float a=1.50,color c=#FFF){\nlet x=a*2+-a/(1.0/3)\nout color Ci=mix(c,x,t:0.5).rgb\n}\n",
        "shader s(float a = 1.50, color c = #FFF) {\n    let x = a * 2 + -a / (1.0 / 3)\n    out color Ci = mix(c, x, t: 0.5).rgb\n}\n",
    );
}

#[test]
fn statements_split_at_semicolons_and_blank_lines_shrink_to_one() {
    check(
        "shader s() {\n\n  let a = 1; let b = 2\n\n\n\n  out float f = a + b\n\n}",
        "shader s() {\n    let a = 1\n    let b = 2\n\n    out float f = a + b\n}\n",
    );
}

#[test]
fn items_are_one_blank_line_apart_and_imports_stay_together() {
    check(
        "import \"a.shade\"\nimport \"b.shade\"\nshader s() {\n}\ntest \"t\" {\ngiven luminance = 0.5, shadow = 1\nexpect s() == 0\n}",
        "import \"a.shade\"\nimport \"b.shade\"\n\nshader s() {}\n\ntest \"t\" {\n    given luminance = 0.5, shadow = 1\n    expect s() == 0\n}\n",
    );
}

#[test]
fn comments_stay_where_they_were() {
    check(
        "// header\n\n/// doc\nshader s(\n  float a = 1, // why a\n  // about b\n  float b = 2\n) { // body\n  let x = a /* inline */ + b\n  // before out\n  out float f = x // last\n  // dangling\n}\n// tail\n",
        "// header\n\n/// doc\nshader s(\n    float a = 1, // why a\n    // about b\n    float b = 2,\n) { // body\n    let x = a + /* inline */ b\n    // before out\n    out float f = x // last\n    // dangling\n}\n// tail\n",
    );
}

#[test]
fn a_line_comment_inside_an_expression_keeps_its_line_break() {
    check(
        "shader s() {\n    out float f = 1 + // one\n        2\n}\n",
        "shader s() {\n    out float f = 1 +\n        // one\n        2\n}\n",
    );
}

#[test]
fn long_calls_break_one_argument_a_line_with_a_trailing_comma() {
    let long = "shader s() {\n    out color Ci = mix(rgb(0.25, 0.5, 0.75), rgb(0.125, 0.25, 0.375), luminance(shadows: true), clampOutput: true)\n}\n";
    check(
        long,
        "shader s() {\n    out color Ci = mix(\n        rgb(0.25, 0.5, 0.75),\n        rgb(0.125, 0.25, 0.375),\n        luminance(shadows: true),\n        clampOutput: true,\n    )\n}\n",
    );
}

#[test]
fn a_short_call_written_broken_is_joined() {
    check(
        "shader s() {\n    let r = ramp(lum,\n        interpolation: none) {\n        0.0: #000,\n        1.0: #fff\n    }\n}\n",
        "shader s() {\n    let r = ramp(lum, interpolation: none) { 0.0: #000, 1.0: #fff }\n}\n",
    );
}

#[test]
fn long_stops_break_after_the_arguments() {
    check(
        "shader s() {\n    let r = ramp(luminance(shadows: true), interpolation: smooth) { 0.0: #101010, 0.5: #808080, 1.0: #f0f0f0 }\n}\n",
        "shader s() {\n    let r = ramp(luminance(shadows: true), interpolation: smooth) {\n        0.0: #101010,\n        0.5: #808080,\n        1.0: #f0f0f0,\n    }\n}\n",
    );
}

#[test]
fn long_operator_chains_break_after_their_operators() {
    let terms: Vec<String> = (0..12).map(|i| format!("value{i:02}")).collect();
    let text = format!(
        "shader s() {{\n    out float f = {}\n}}\n",
        terms.join(" + ")
    );
    let want = format!(
        "shader s() {{\n    out float f = {} +\n        {}\n}}\n",
        terms[0],
        terms[1..].join(" +\n        ")
    );
    check(&text, &want);
}

#[test]
fn redundant_parentheses_are_kept_once() {
    check(
        "shader s() {\n    out float f = ((a + b)) * (c)\n}\n",
        "shader s() {\n    out float f = (a + b) * (c)\n}\n",
    );
}

#[test]
fn a_file_with_syntax_errors_is_refused() {
    match format(FileId(0), "shader s() {\n    let x = ramp(lit, \n}\n") {
        Err(FormatError::Syntax(d)) => assert!(d.has_errors()),
        other => panic!("{other:?}"),
    }
}

#[test]
fn empty_and_comment_only_files() {
    check("", "");
    check("\n\n// only\n\n\n// comments\n", "// only\n\n// comments\n");
}
