//! The JSON form of a graph: exported by `shadetree graph --format json`, it reads back to the
//! same graph (library level) and evaluates to the same outputs (`shadetree eval graph.json`).

use shadetree::graph::{self, from_json, to_json, Library};
use std::path::Path;
use std::process::Command;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn run(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_shadetree"))
        .args(args)
        .current_dir(ROOT)
        .output()
        .expect("run shadetree");
    let text = |b: &[u8]| String::from_utf8_lossy(b).into_owned();
    let (stdout, stderr) = (text(&out.stdout), text(&out.stderr));
    assert!(!stderr.contains("panicked"), "{args:?} panicked:\n{stderr}");
    (out.status.code().unwrap_or(-1), stdout, stderr)
}

fn shipped() -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(Path::new(ROOT).join("graphs"))
        .expect("graphs/")
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".shade"))
        .map(|n| format!("graphs/{n}"))
        .collect();
    v.sort();
    v
}

/// Context values that reach every branch of the shipped graphs somewhere.
const CONTEXTS: [&[&str]; 4] = [
    &[],
    &[
        "--given",
        "luminance=0.3",
        "--given",
        "facing=1",
        "--given",
        "time=2.5",
    ],
    &[
        "--given",
        "luminance=0.8",
        "--given",
        "specular=0.95",
        "--given",
        "shadow=0.5",
        "--given",
        "border=0.75",
    ],
    &[
        "--given",
        "luminance=0.5",
        "--given",
        "facing=0.1",
        "--given",
        "outline=1",
        "--given",
        "time=12",
    ],
];

#[test]
fn exported_json_evaluates_like_the_source() {
    let dir = tempfile::tempdir().expect("temp dir");
    for g in shipped() {
        let (code, text, stderr) = run(&["graph", &g, "--format", "json"]);
        assert_eq!(code, 0, "{g}: {stderr}");
        let path = dir.path().join("graph.json");
        std::fs::write(&path, &text).expect("write json");
        let path = path.to_str().expect("utf-8 temp path");
        for ctx in CONTEXTS {
            let eval = |file: &str| {
                // The exported graph names its textures by absolute path, outside the temp
                // folder it was saved to: allow the shipped graphs' folder explicitly.
                let mut args = vec!["eval", file, "--json", "--allow-path", "graphs"];
                args.extend_from_slice(ctx);
                let (code, stdout, stderr) = run(&args);
                assert_eq!(code, 0, "{args:?}: {stderr}");
                serde_json::from_str::<serde_json::Value>(&stdout).expect("json")
            };
            assert_eq!(eval(&g), eval(path), "{g} with {ctx:?}");
        }
    }
}

#[test]
fn set_changes_the_exported_defaults() {
    let (code, text, _) = run(&[
        "graph",
        "graphs/toon.shade",
        "--format",
        "json",
        "--set",
        "threshold=0.9",
    ]);
    assert_eq!(code, 0);
    let g = from_json(&text).expect("reads back");
    let p = &g.params[g.param("threshold").expect("threshold")];
    assert_eq!(p.default, shadetree::types::Value::Float(0.9));
}

#[test]
fn json_reads_back_to_the_same_graph() {
    for g in shipped() {
        let mut lib = Library::default();
        let (file, diags) = lib.load(&Path::new(ROOT).join(&g));
        assert!(!diags.has_errors(), "{g}");
        let file = file.expect("loaded");
        let name = lib
            .shaders(file)
            .next()
            .expect("a shader")
            .name
            .name
            .clone();
        let (built, diags) = graph::build_shader(&lib, file, &name);
        assert!(!diags.has_errors(), "{g}");
        let text = to_json(&built);
        let back = from_json(&text).unwrap_or_else(|e| panic!("{g}: {e}"));
        assert!(back == built, "{g}: the graph read back differs");
        // And it is stable: writing the read-back graph gives the same text.
        assert_eq!(to_json(&back), text, "{g}");
    }
}

#[test]
fn bad_json_is_a_clear_error() {
    let dir = tempfile::tempdir().expect("temp dir");
    // (text, the error line, where it points, the hint): located like a .shade diagnostic.
    let cases = [
        (
            "{",
            "error[E0290]: graph JSON: EOF while parsing an object",
            "1:1",
            "help: the file must be a graph written by `shadetree graph FILE --format json`",
        ),
        (
            r#"{"shadetree": 9, "name": "x", "params": [], "nodes": [], "outputs": []}"#,
            "error[E0291]: graph format 9 is not supported (expected 1)",
            "1:2",
            "help: write the graph again with this version of shadetree",
        ),
        (
            r#"{"shadetree": 1, "name": "x", "params": [], "nodes": [{"node": "rmap", "generic": "float", "inputs": []}], "outputs": []}"#,
            "error[E0292]: node 0: unknown node `rmap`",
            "1:56",
            "help: did you mean `ramp` or `remap`?",
        ),
    ];
    for (i, (text, head, at, hint)) in cases.iter().enumerate() {
        let path = dir.path().join(format!("bad{i}.json"));
        std::fs::write(&path, text).expect("write");
        let p = path.to_str().expect("utf-8");
        let (code, stdout, stderr) = run(&["eval", p]);
        assert_eq!(code, 1, "{text}");
        assert_eq!(stdout, "");
        assert!(
            stderr.starts_with(&format!("{head}\n --> {p}:{at}\n")),
            "{text}: {stderr}"
        );
        assert!(stderr.ends_with(&format!("  {hint}\n")), "{text}: {stderr}");
    }
}

#[test]
fn check_compiles_an_exported_json_graph_and_locates_its_errors() {
    let dir = tempfile::tempdir().expect("temp dir");
    let (code, text, stderr) = run(&["graph", "graphs/toon.shade", "--format", "json"]);
    assert_eq!(code, 0, "{stderr}");
    let good = dir.path().join("toon.json");
    std::fs::write(&good, &text).expect("write json");
    let good = good.to_str().expect("utf-8 temp path");
    let (code, _, stderr) = run(&["check", good, "--allow-path", "graphs"]);
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(stderr, "checked 1 file: 0 errors, 0 warnings\n");

    let bad = dir.path().join("broken.json");
    std::fs::write(&bad, "{\n  \"nodes\": [,]\n}\n").expect("write json");
    let bad = bad.to_str().expect("utf-8 temp path");
    let (code, _, stderr) = run(&["check", bad]);
    assert_eq!(code, 1, "{stderr}");
    assert!(stderr.contains(&format!("{bad}:2:")), "{stderr}");
    assert!(
        stderr.ends_with("checked 1 file: 1 error, 0 warnings\n"),
        "{stderr}"
    );
}
