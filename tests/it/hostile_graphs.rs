//! Hostile and careless graph input through the real CLI: inputs whose size once set the depth
//! of a recursion (100,000 chained bindings, a JSON graph as deep, a long import chain), preset
//! chains that come back to themselves, non-finite parameter values, and JSON/preset mistakes
//! that must be reported at their line and column. Each run must end with exit 0 or a clean
//! error (exit 1), never a crash.

use std::path::Path;
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_shadetree");

/// Runs the CLI in `dir`: exit code, stdout, stderr.
fn run(dir: &Path, args: &[&str]) -> (i32, String, String) {
    let o = Command::new(BIN)
        .current_dir(dir)
        .args(args)
        .output()
        .unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// `a0 = x; a1 = a0 + 1; ...; out r = a(n-1)`, the bindings written last-first so the order
/// must be worked out from the dependencies.
fn chain_shade(n: usize) -> String {
    let mut s = String::from("shader deep(float x = 1.0) {\n");
    for i in (1..n).rev() {
        s += &format!("  let a{i} = a{} + 1.0;\n", i - 1);
    }
    s += "  let a0 = x;\n";
    s += &format!("  out float r = a{};\n}}\n", n - 1);
    s
}

#[test]
fn a_hundred_thousand_chained_lets_check_and_evaluate() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("deep.shade"), chain_shade(100_000)).unwrap();
    let (code, _, err) = run(dir.path(), &["check", "deep.shade"]);
    assert_eq!(
        (code, err.as_str()),
        (0, "checked 1 file: 0 errors, 0 warnings\n")
    );
    let (code, out, err) = run(dir.path(), &["eval", "deep.shade"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(out, "r = 100000.0\n");
    // The same depth as a JSON graph, exported and read back.
    let (code, json, err) = run(dir.path(), &["graph", "deep.shade", "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    std::fs::write(dir.path().join("deep.json"), json).unwrap();
    // 32 MB of JSON is over the default file budget; lifted, it reads without recursion.
    let (code, _, err) = run(dir.path(), &["eval", "deep.json"]);
    assert_eq!(code, 1);
    assert!(
        err.contains("over the limit") && err.contains("--no-limits"),
        "{err}"
    );
    let args = ["--no-limits", "eval", "deep.json", "--set", "x=2"];
    let (code, out, err) = run(dir.path(), &args);
    assert_eq!((code, out.as_str()), (0, "r = 100001.0\n"), "{err}");
}

#[test]
fn a_loop_among_many_bindings_is_one_cycle_error() {
    let dir = tempfile::tempdir().unwrap();
    // a0 reads the last binding: every binding is part of one loop.
    let src = chain_shade(50_000).replace("let a0 = x;", "let a0 = a49999 + x;");
    std::fs::write(dir.path().join("loop.shade"), src).unwrap();
    let (code, _, err) = run(dir.path(), &["check", "loop.shade"]);
    assert_eq!(code, 1);
    // Written last-first, so the first named is a49999; the message names eight, not 50,000.
    assert!(
        err.starts_with(
            "error[E0221]: cycle between bindings: `a49999` -> `a49998` -> `a49997` -> `a49996` -> \
             `a49995` -> `a49994` -> `a49993` -> `a49992` -> ... (49992 more) -> `a49999`\n"
        ),
        "{}",
        &err[..300.min(err.len())]
    );
    assert!(err.ends_with("checked 1 file: 1 error, 0 warnings\n"));
}

#[test]
fn a_long_import_chain_loads() {
    let dir = tempfile::tempdir().unwrap();
    // 5,000 files: deep enough that a recursive walk would need far more stack than a
    // small file's imports, quick enough for a debug build.
    let n = 5_000;
    for i in 0..n {
        let import = if i + 1 < n {
            format!("import \"f{}.shade\"\n", i + 1)
        } else {
            String::new()
        };
        let text = format!("{import}shader s{i}(float x = 1.0) {{ out float o = x + {i}.0; }}\n");
        std::fs::write(dir.path().join(format!("f{i}.shade")), text).unwrap();
    }
    let (code, _, err) = run(dir.path(), &["check", "f0.shade"]);
    assert_eq!(
        (code, err.as_str()),
        (0, "checked 1 file: 0 errors, 0 warnings\n")
    );
}

#[test]
fn shaders_nested_too_deeply_are_an_error_not_a_crash() {
    let dir = tempfile::tempdir().unwrap();
    let n = 100;
    for i in 0..n {
        let (import, body) = if i + 1 < n {
            (
                format!("import \"f{}.shade\"\n", i + 1),
                format!("s{}(x) + 1.0", i + 1),
            )
        } else {
            (String::new(), "x".to_string())
        };
        let text = format!("{import}shader s{i}(float x = 1.0) {{ out float o = {body}; }}\n");
        std::fs::write(dir.path().join(format!("f{i}.shade")), text).unwrap();
    }
    let (code, _, err) = run(dir.path(), &["check", "f0.shade"]);
    assert_eq!(code, 1);
    assert!(
        err.starts_with("error[E0224]: shaders nested more than 64 deep (`s0` -> ... -> `s65`)\n"),
        "{err}"
    );
    assert!(err.contains("help: flatten the chain"), "{err}");
    assert!(
        err.ends_with("checked 1 file: 1 error, 0 warnings\n"),
        "{err}"
    );
}

#[test]
fn a_preset_that_names_itself_is_a_cycle_error() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("p.toml"), "graph = \"p.toml\"\n").unwrap();
    let (code, out, err) = run(dir.path(), &["eval", "p.toml"]);
    assert_eq!((code, out.as_str()), (1, ""));
    assert_eq!(
        err,
        "error[E0312]: preset cycle: p.toml -> p.toml
 --> p.toml:1:9
   ,-[p.toml:1:9]
 1 | graph = \"p.toml\"
   :         ^^^^^^^^
   :             `-- this leads back to a preset already in the chain
   `----
  help: a preset names a .shade or .json graph, or a preset that does not lead back
"
    );
}

#[test]
fn two_presets_naming_each_other_are_a_cycle_error() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("a.toml"), "graph = \"b.toml\"\n").unwrap();
    std::fs::write(
        dir.path().join("b.toml"),
        "# the other half\ngraph = \"a.toml\"\n",
    )
    .unwrap();
    let (code, _, err) = run(dir.path(), &["graph", "a.toml"]);
    assert_eq!(code, 1);
    assert!(
        err.starts_with(
            "error[E0312]: preset cycle: a.toml -> b.toml -> a.toml\n --> b.toml:2:9\n"
        ),
        "{err}"
    );
}

#[test]
fn a_chain_of_presets_applies_every_preset() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(
        d.join("g.shade"),
        "shader g(float a = 1.0, float b = 2.0) { out float o = a * 10.0 + b; }\n",
    )
    .unwrap();
    std::fs::write(
        d.join("inner.toml"),
        "graph = \"g.shade\"\n[params]\nb = 5.0\n",
    )
    .unwrap();
    std::fs::write(
        d.join("outer.toml"),
        "graph = \"inner.toml\"\n[params]\na = 3.0\n",
    )
    .unwrap();
    let (code, out, err) = run(d, &["eval", "outer.toml"]);
    assert_eq!((code, out.as_str()), (0, "o = 35.0\n"), "{err}");
}

#[test]
fn non_finite_parameter_values_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(
        d.join("g.shade"),
        "shader g(float k = 1.0, color c = rgb(1, 1, 1)) { out color o = c * k; }\n",
    )
    .unwrap();
    // The literal reader takes no nan or inf (nor a number too big for a float).
    for (v, why) in [
        ("nan", "expected a float, found enum `nan`"),
        ("inf", "expected a float, found enum `inf`"),
        ("1e39", "expected a float, found enum `1e39`"),
        ("rgb(1, nan, 0)", "`nan` is not a number"),
    ] {
        let (code, out, err) = run(d, &["eval", "g.shade", "--set", &format!("k={v}")]);
        assert_eq!((code, out.as_str()), (1, ""), "{v}");
        assert_eq!(err, format!("error: --set k: {why}\n"));
    }
    std::fs::write(
        d.join("p.toml"),
        "graph = \"g.shade\"\n\n[params]\nk = nan\n",
    )
    .unwrap();
    let (code, _, err) = run(d, &["eval", "p.toml"]);
    assert_eq!(code, 1);
    assert_eq!(
        err,
        "error[E0313]: preset parameter `k` is not a finite number
 --> p.toml:4:5
   ,-[p.toml:4:5]
 3 | [params]
 4 | k = nan
   :     ^^^
   :      `-- this value
   `----
  help: parameters take finite numbers: no nan or inf, nothing beyond 3.4e38
"
    );
    std::fs::write(
        d.join("q.toml"),
        "graph = \"g.shade\"\n[params]\nc = [1.0, inf, 0.0]\n",
    )
    .unwrap();
    let (code, _, err) = run(d, &["eval", "q.toml"]);
    assert_eq!(code, 1);
    assert!(
        err.starts_with(
            "error[E0313]: preset parameter `c` is not a finite number\n --> q.toml:3:5\n"
        ),
        "{err}"
    );
}

/// `graphs/toon.shade` exported as a JSON graph.
fn toon_json() -> String {
    let (code, json, err) = run(
        Path::new(env!("CARGO_MANIFEST_DIR")),
        &["graph", "graphs/toon.shade", "--format", "json"],
    );
    assert_eq!(code, 0, "{err}");
    json
}

#[test]
fn json_graph_mistakes_are_located() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let json = toon_json();
    // A typo in a node name.
    let first = json.find("\"node\": \"").unwrap() + "\"node\": \"".len();
    let end = first + json[first..].find('"').unwrap();
    let typo = format!("{}{}x{}", &json[..first], &json[first..end], &json[end..]);
    std::fs::write(d.join("typo.json"), &typo).unwrap();
    let (code, _, err) = run(d, &["eval", "typo.json"]);
    assert_eq!(code, 1);
    let line = typo[..first].lines().count();
    assert!(err.starts_with(&"error[E0292]: node ".to_string()), "{err}");
    assert!(err.contains(&format!(" --> typo.json:{line}:")), "{err}");
    assert!(err.contains("help: "), "{err}");
    // A syntax error: line and column, and the line quoted.
    std::fs::write(
        d.join("cut.json"),
        "{\n  \"shadetree\": 1,\n  \"name\": \"x\",\n  \"params\": [\n",
    )
    .unwrap();
    let (code, _, err) = run(d, &["eval", "cut.json"]);
    assert_eq!(code, 1);
    assert!(
        err.starts_with("error[E0290]: graph JSON: EOF while parsing a list\n --> cut.json:"),
        "{err}"
    );
    // A wrong-typed constant: the validator names the node and input, at the input.
    let wrong = json.replacen("\"const\": ", "\"const\": \"text\", \"x\": ", 1);
    std::fs::write(d.join("wrong.json"), &wrong).unwrap();
    let (code, _, err) = run(d, &["eval", "wrong.json"]);
    assert_eq!(code, 1);
    assert!(
        err.starts_with("error[E0290]: graph JSON: ") || err.starts_with("error[E0286]: "),
        "{err}"
    );
    assert!(err.contains(" --> wrong.json:"), "{err}");
}

#[test]
fn a_ramp_with_too_many_entries_is_refused_at_the_first_one_too_many() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let mut s = String::from("shader big(float x = 0.5) {\n  out float r = ramp(x) {\n");
    for i in 0..5000 {
        s += &format!("    {}: {},\n", i as f32 / 5000.0, i % 2);
    }
    s += "  }\n}\n";
    std::fs::write(d.join("big.shade"), &s).unwrap();
    let (code, _, err) = run(d, &["check", "big.shade"]);
    assert_eq!(code, 1, "{err}");
    // Entry 4097 is on line 3 + 4096.
    assert!(
        err.starts_with(
            "error[E0247]: `ramp` takes at most 4096 entries; 5000 given\n --> big.shade:4099:5\n"
        ),
        "{err}"
    );
    assert!(
        err.ends_with("checked 1 file: 1 error, 0 warnings\n"),
        "{err}"
    );
}

#[test]
fn a_json_node_claiming_a_trillion_entries_is_refused_before_allocating() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let json = toon_json();
    let first = json.find("\"entries\": 0").expect("a node with entries");
    let bomb = json.replacen("\"entries\": 0", "\"entries\": 1000000000000", 1);
    std::fs::write(d.join("bomb.json"), &bomb).unwrap();
    let (code, _, err) = run(d, &["eval", "bomb.json"]);
    assert_eq!(code, 1, "{err}");
    let line = json[..first].lines().count();
    assert!(
        err.starts_with("error[E0292]: node ")
            && err.contains(": 1000000000000 entries; a node takes at most 4096\n"),
        "{err}"
    );
    assert!(err.contains(&format!(" --> bomb.json:{line}:")), "{err}");
}
