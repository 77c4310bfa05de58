//! `shadetree eval` on real files: `--given`, `--set`, `--json`, presets and imports. Expected
//! values are computed by hand from graphs/toon.shade (see the comments there): light =
//! saturate(luminance), lit = light > threshold (softness 0), tone = lerp(shade, base, lit),
//! Ci = lerp(spot, ink, max(facing < rim, outline)).

use std::process::Command;

fn run(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_shadetree"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run shadetree");
    let text = |b: &[u8]| String::from_utf8_lossy(b).into_owned();
    let (stdout, stderr) = (text(&out.stdout), text(&out.stderr));
    assert!(!stderr.contains("panicked"), "{args:?} panicked:\n{stderr}");
    (out.status.code().unwrap_or(-1), stdout, stderr)
}

/// `eval ARGS --json`, parsed; panics with the stderr if it fails.
fn eval_json(args: &[&str]) -> serde_json::Map<String, serde_json::Value> {
    let mut all = vec!["eval"];
    all.extend_from_slice(args);
    all.push("--json");
    let (code, stdout, stderr) = run(&all);
    assert_eq!(code, 0, "{all:?}:\n{stderr}");
    match serde_json::from_str(&stdout) {
        Ok(serde_json::Value::Object(m)) => m,
        other => panic!("{all:?}: not a JSON object: {other:?}\n{stdout}"),
    }
}

fn numbers(v: &serde_json::Value) -> Vec<f64> {
    match v {
        serde_json::Value::Array(a) => a.iter().map(|x| x.as_f64().expect("number")).collect(),
        x => vec![x.as_f64().expect("number")],
    }
}

fn assert_close(got: &serde_json::Value, want: &[f64], what: &str) {
    let got = numbers(got);
    assert_eq!(got.len(), want.len(), "{what}: {got:?} vs {want:?}");
    for (g, w) in got.iter().zip(want) {
        assert!((g - w).abs() <= 1e-5, "{what}: {got:?} vs {want:?}");
    }
}

const BASE: [f64; 3] = [0.8, 0.4, 0.2];
const SHADE: [f64; 3] = [0.2, 0.1, 0.05];

#[test]
fn given_values_drive_the_toon_graph() {
    // light 0.6 > 0.5: the base tone; facing 0.8 is not < 0.2, no outline, no specular.
    let (code, stdout, stderr) = run(&[
        "eval",
        "graphs/toon.shade",
        "--given",
        "luminance=0.6",
        "--given",
        "facing=0.8",
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(stdout, "Ci = rgb(0.8, 0.4, 0.2)\nlum = 0.6\n");
    assert_eq!(stderr, "");
}

#[test]
fn json_output_is_keyed_by_output_name() {
    let m = eval_json(&[
        "graphs/toon.shade",
        "--given",
        "luminance=0.3",
        "--given",
        "facing=1",
    ]);
    let mut keys: Vec<&str> = m.keys().map(String::as_str).collect();
    keys.sort_unstable();
    assert_eq!(keys, ["Ci", "lum"]);
    assert_close(&m["Ci"], &SHADE, "Ci");
    assert_close(&m["lum"], &[0.3], "lum");
    // The JSON holds the shortest decimals of the f32 values.
    let (_, stdout, _) = run(&[
        "eval",
        "graphs/toon.shade",
        "--given",
        "luminance=0.3",
        "--json",
    ]);
    assert!(stdout.contains("\"lum\":0.3"), "{stdout}");
}

#[test]
fn more_context_values() {
    // facing 0.1 < rim 0.2: inked whatever the light.
    let m = eval_json(&[
        "graphs/toon.shade",
        "--given",
        "luminance=0.9",
        "--given",
        "facing=0.1",
    ]);
    assert_close(&m["Ci"], &[0.0, 0.0, 0.0], "rim");
    // specular 0.95 > gloss 0.9: the highlight.
    let m = eval_json(&[
        "graphs/toon.shade",
        "--given",
        "luminance=0.9",
        "--given",
        "facing=1",
        "--given",
        "specular=0.95",
    ]);
    assert_close(&m["Ci"], &[1.0, 1.0, 1.0], "highlight");
    // luminance 1.6 saturates to 1.
    let m = eval_json(&[
        "graphs/toon.shade",
        "--given",
        "luminance=1.6",
        "--given",
        "facing=1",
    ]);
    assert_close(&m["lum"], &[1.0], "saturated");
}

#[test]
fn set_overrides_parameters() {
    // threshold 0.9: light 0.8 is below it, the shade tone.
    let m = eval_json(&[
        "graphs/toon.shade",
        "--given",
        "luminance=0.8",
        "--given",
        "facing=1",
        "--set",
        "threshold=0.9",
    ]);
    assert_close(&m["Ci"], &SHADE, "threshold 0.9");
    // A colour parameter, and softness 0.1 at light 0.45: lit = 0.15625 (see toon.shade),
    // Ci = shade + (base - shade) * 0.15625 with base = (0.1, 0.2, 0.3):
    // (0.2 - 0.1*0.15625, 0.1 + 0.1*0.15625, 0.05 + 0.25*0.15625).
    let m = eval_json(&[
        "graphs/toon.shade",
        "--given",
        "luminance=0.45",
        "--given",
        "facing=1",
        "--set",
        "base=rgb(0.1, 0.2, 0.3)",
        "--set",
        "softness=0.1",
    ]);
    assert_close(&m["Ci"], &[0.184375, 0.115625, 0.0890625], "soft, new base");
    // `#808080` is sRGB: 0.215861 linear.
    let m = eval_json(&[
        "graphs/toon.shade",
        "--given",
        "luminance=0.8",
        "--given",
        "facing=1",
        "--set",
        "base=#808080",
    ]);
    assert_close(&m["Ci"], &[0.215861, 0.215861, 0.215861], "hex base");
}

#[test]
fn bad_given_and_set_are_clear_errors() {
    let cases: [(&[&str], &str); 5] = [
        (
            &["--given", "luminanse=0.3"],
            "error: --given: `luminanse` is not a context value; did you mean `luminance`?\n",
        ),
        (
            &["--given", "luminance=bright"],
            "error: --given luminance: expected a float, found enum `bright`\n",
        ),
        (
            &["--given", "luminance"],
            "error: --given `luminance`: write NAME=VALUE\n",
        ),
        (
            &["--set", "thresh=0.3"],
            "error[E0261]: shader `toon` has no parameter `thresh`\n  help: did you mean `threshold`?\n",
        ),
        (
            &["--set", "threshold=#fff"],
            "error: --set threshold: expected a float, found color `#fff`\n",
        ),
    ];
    for (extra, want) in cases {
        let mut args = vec!["eval", "graphs/toon.shade"];
        args.extend_from_slice(extra);
        let (code, stdout, stderr) = run(&args);
        assert_eq!(code, 1, "{extra:?}");
        assert_eq!(stdout, "", "{extra:?}");
        assert_eq!(stderr, want, "{extra:?}");
    }
}

#[test]
fn a_preset_sets_parameters_and_set_overrides_it() {
    // The preset: threshold 0.7, base (0.5, 0.6, 0.7). Light 0.8 > 0.7: the preset's base.
    let args = [
        "tests/fixtures/toon_preset.toml",
        "--given",
        "luminance=0.8",
        "--given",
        "facing=1",
    ];
    let m = eval_json(&args);
    assert_close(&m["Ci"], &[0.5, 0.6, 0.7], "preset");
    // Light 0.6 is above the default threshold but below the preset's.
    let m = eval_json(&[
        "tests/fixtures/toon_preset.toml",
        "--given",
        "luminance=0.6",
    ]);
    assert_close(&m["Ci"], &SHADE, "preset threshold");
    // --set wins over the preset.
    let mut over = args.to_vec();
    over.extend(["--set", "threshold=0.9"]);
    assert_close(&eval_json(&over)["Ci"], &SHADE, "--set over preset");
    let mut over = args.to_vec();
    over.extend(["--set", "base=rgb(0.8, 0.4, 0.2)"]);
    assert_close(&eval_json(&over)["Ci"], &BASE, "--set base over preset");
}

#[test]
fn bad_presets_are_clear_errors() {
    let (code, _, stderr) = run(&["eval", "tests/fixtures/preset_bad_value.toml"]);
    assert_eq!(code, 1);
    // Located like a .shade diagnostic: file:line:col, the line, a caret under the value.
    assert_eq!(
        stderr,
        "error[E0311]: preset parameter `threshold`: expected a float, found color `rgb(1, 0, 0)`
 --> tests/fixtures/preset_bad_value.toml:3:13
   ,-[tests/fixtures/preset_bad_value.toml:3:13]
 2 | [params]
 3 | threshold = \"rgb(1, 0, 0)\"
   :             ^^^^^^^^^^^^^^
   :                    `-- this value
   `----
  help: `threshold` is a float
"
    );
    let (code, _, stderr) = run(&["eval", "tests/fixtures/preset_unknown_key.toml"]);
    assert_eq!(code, 1);
    assert!(
        stderr.starts_with("error[E0310]: preset: unknown field `colour`, expected one of `graph`, `shader`, `params`\n --> tests/fixtures/preset_unknown_key.toml:2:1\n"),
        "{stderr}"
    );
    assert!(
        stderr.contains(" 2 | colour = \"red\"\n   : ^^^^^^\n"),
        "{stderr}"
    );
    let (code, _, stderr) = run(&["eval", "tests/fixtures/preset_unknown_param.toml"]);
    assert_eq!(code, 1);
    assert_eq!(
        stderr,
        "error[E0261]: shader `toon` has no parameter `treshold`\n  help: did you mean `threshold`?\n"
    );
    let (code, _, stderr) = run(&["eval", "tests/fixtures/no_such_preset.toml"]);
    assert_eq!(code, 1);
    assert!(
        stderr.starts_with("error: cannot read preset `tests/fixtures/no_such_preset.toml`: "),
        "{stderr}"
    );
}

#[test]
fn an_imported_shader_is_a_node_with_arguments_and_members() {
    // tone(dark (0.1, 0.2, 0.3), light (0.9, 0.8, 0.7), split 0.25): lit when luminance > 0.25.
    let m = eval_json(&["tests/fixtures/uses_tone.shade", "--given", "luminance=0.3"]);
    assert_close(&m["Ci"], &[0.9, 0.8, 0.7], "lit");
    assert_close(&m["lit"], &[1.0], "lit fraction");
    let m = eval_json(&["tests/fixtures/uses_tone.shade", "--given", "luminance=0.2"]);
    assert_close(&m["Ci"], &[0.1, 0.2, 0.3], "dark");
    assert_close(&m["lit"], &[0.0], "dark fraction");
    // The importing shader's parameter flows into the imported one's argument.
    let m = eval_json(&[
        "tests/fixtures/uses_tone.shade",
        "--given",
        "luminance=0.3",
        "--set",
        "level=0.5",
    ]);
    assert_close(&m["Ci"], &[0.1, 0.2, 0.3], "level 0.5");
}

#[test]
fn a_diamond_import_loads_the_shared_file_once() {
    // left = 2 l, right = 3 l + 1: at l = 0.5, 1 + 2.5 = 3.5.
    let m = eval_json(&["tests/fixtures/diamond.shade", "--given", "luminance=0.5"]);
    assert_close(&m["sum"], &[3.5], "diamond");
    let (code, _, stderr) = run(&["check", "tests/fixtures/diamond.shade"]);
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(stderr, "checked 1 file: 0 errors, 0 warnings\n");
}

#[test]
fn eval_of_a_missing_file_names_it() {
    let (code, _, stderr) = run(&["eval", "graphs/nope.shade"]);
    assert_eq!(code, 1);
    assert!(
        stderr.starts_with("error[E0020]: cannot read `graphs/nope.shade`: "),
        "{stderr}"
    );
}

#[test]
fn bspline_takes_positional_controls_and_a_named_degree() {
    // Degree 1 over 3 controls is the linear ramp with stops at 0, 0.5, 1: at 0.25, 0.5.
    let m = eval_json(&[
        "tests/fixtures/bspline_named_degree.shade",
        "--given",
        "luminance=0.25",
    ]);
    assert_close(&m["x"], &[0.5], "bspline degree 1");
    let m = eval_json(&[
        "tests/fixtures/bspline_named_degree.shade",
        "--given",
        "luminance=0.5",
    ]);
    assert_close(&m["x"], &[1.0], "bspline at the middle control");
}
