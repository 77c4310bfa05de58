//! `shadetree import maya`, driven through the real binary on small Maya ASCII scenes written
//! here: each supported node converted and evaluated with `shadetree eval`, against values
//! worked out by hand in Maya's semantics (NODES.md); bad scenes refused with file:line; the
//! real scenes of `../shared/assets/maya/` swept.

use crate::support::limits;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_shadetree");
const HEAD: &str = "//Maya ASCII 2024 scene\nrequires maya \"2024\";\ncurrentUnit -l centimeter -a degree -t film;\n";

fn run(dir: &Path, args: &[&str]) -> Output {
    Command::new(BIN)
        .args(args)
        .current_dir(dir)
        .output()
        .expect("runs shadetree")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Writes `body` as a scene, imports it into one `.shade` file; returns the folder and file.
fn import(body: &str) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("scene.ma"), format!("{HEAD}{body}")).unwrap();
    let o = run(
        dir.path(),
        &["import", "maya", "scene.ma", "-o", "out.shade"],
    );
    assert!(o.status.success(), "import failed:\n{}", stderr(&o));
    let shade = dir.path().join("out.shade");
    let check = run(dir.path(), &["check", "out.shade"]);
    assert!(check.status.success(), "check failed:\n{}", stderr(&check));
    let test = run(dir.path(), &["test", "out.shade"]);
    assert!(
        test.status.success(),
        "pinned tests failed:\n{}",
        stderr(&test)
    );
    (dir, shade)
}

/// `Ci` of `shader` in `file` at the given context values.
fn ci(file: &Path, shader: &str, given: &[&str]) -> [f32; 3] {
    let mut args = vec![
        "eval".to_string(),
        file.display().to_string(),
        "--json".into(),
        "--shader".into(),
        shader.into(),
    ];
    // Textures next to the scene, one folder up from the written file (the project's path rule).
    let up = file.parent().and_then(Path::parent).unwrap_or(file);
    args.extend(["--allow-path".to_string(), up.display().to_string()]);
    for g in given {
        args.extend(["--given".to_string(), g.to_string()]);
    }
    let o = Command::new(BIN).args(&args).output().unwrap();
    assert!(o.status.success(), "eval failed:\n{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let c = v["Ci"].as_array().unwrap_or_else(|| panic!("no Ci in {v}"));
    [0, 1, 2].map(|i| c[i].as_f64().unwrap() as f32)
}

fn close(actual: [f32; 3], expected: [f32; 3], what: &str) {
    for i in 0..3 {
        assert!(
            (actual[i] - expected[i]).abs() < 1e-5,
            "{what}: got {actual:?}, expected {expected:?}"
        );
    }
}

/// A surfaceShader `name` whose colour is the plug `from`.
fn surface(name: &str, from: &str) -> String {
    format!("createNode surfaceShader -n \"{name}\";\nconnectAttr \"{from}\" \"{name}.oc\";\n")
}

#[test]
fn v_ramp_at_v_quarter_takes_every_interpolation() {
    // Entries (sparse, out of order): position 1 -> (1, 0.5, 0.25), position 0 -> black.
    // At v = 0.25 the span weight d is 0.25, so Ci = w(d) * (1, 0.5, 0.25):
    //   none 0, linear 0.25, exponential up d^2 = 0.0625, exponential down 1-(1-d)^2 = 0.4375,
    //   smooth (1-cos(pi d))/2 = 0.1464466, bump (rising luminance) sin(pi d/2) = 0.3826834,
    //   spike (rising) 1-cos(pi d/2) = 0.0761205.
    let weights = [
        0.0,
        0.25,
        0.0625,
        0.4375,
        0.146_446_6,
        0.382_683_4,
        0.076_120_5,
    ];
    let mut body = String::from("createNode place2dTexture -n \"p\";\n");
    for (k, _) in weights.iter().enumerate() {
        body += &format!(
            "createNode ramp -n \"ramp{k}\";\n\tsetAttr \".in\" {k};\n\tsetAttr -s 2 \".cel\";\n\
             \tsetAttr \".cel[0].ep\" 1;\n\tsetAttr \".cel[0].ec\" -type \"float3\" 1 0.5 0.25;\n\
             \tsetAttr \".cel[3].ep\" 0;\n\tsetAttr \".cel[3].ec\" -type \"float3\" 0 0 0;\n\
             connectAttr \"p.o\" \"ramp{k}.uv\";\n{}",
            surface(&format!("m{k}"), &format!("ramp{k}.oc"))
        );
    }
    let (_dir, shade) = import(&body);
    for (k, w) in weights.iter().enumerate() {
        let got = ci(&shade, &format!("m{k}"), &["uv=vec2(0.6, 0.25)"]);
        close(got, [*w, w * 0.5, w * 0.25], &format!("interpolation {k}"));
    }
}

#[test]
fn place2d_texture_repeat_offset_and_rotate() {
    // outU and outV into the red and green of a surfaceShader: Ci = (u', v', 0).
    let case = |name: &str, sets: &str| {
        format!(
            "createNode place2dTexture -n \"{name}P\";\n{sets}createNode surfaceShader -n \"{name}\";\n\
             connectAttr \"{name}P.ou\" \"{name}.ocr\";\nconnectAttr \"{name}P.ov\" \"{name}.outColor.outColorG\";\n"
        )
    };
    let body = case("repeat", "\tsetAttr \".re\" -type \"float2\" 2 3;\n")
        + &case("offset", "\tsetAttr \".of\" -type \"float2\" 0.1 0.2;\n")
        // Maya files write rotateUV as `.r` (the file wins over the reference's `ro`).
        + &case("rotate", "\tsetAttr \".r\" 90;\n")
        + &case("rotateLong", "\tsetAttr \".rotateUV\" 90;\n");
    let (_dir, shade) = import(&body);
    // repeat (2, 3): (0.3, 0.7) -> (0.6, 2.1); offset: (0.3, 0.7) -> (0.4, 0.9).
    close(
        ci(&shade, "repeat", &["uv=vec2(0.3, 0.7)"]),
        [0.6, 2.1, 0.0],
        "repeat",
    );
    close(
        ci(&shade, "offset", &["uv=vec2(0.3, 0.7)"]),
        [0.4, 0.9, 0.0],
        "offset",
    );
    // rotateUV 90 turns the coordinates counter-clockwise about (0.5, 0.5):
    // (0.75, 0.5) - c = (0.25, 0) -> (0, 0.25) -> (0.5, 0.75).
    close(
        ci(&shade, "rotate", &["uv=vec2(0.75, 0.5)"]),
        [0.5, 0.75, 0.0],
        "rotate",
    );
    close(
        ci(&shade, "rotateLong", &["uv=vec2(0.75, 0.5)"]),
        [0.5, 0.75, 0.0],
        "rotateUV",
    );
}

#[test]
fn layered_texture_every_blend_mode() {
    // inputs[0] = f (1, 0, 0.5) alpha 0.5 in the mode; inputs[1] = b (0.2, 0.4, 0.6), None.
    let expected: [(&str, [f32; 3]); 13] = [
        ("none", [1.0, 0.0, 0.5]),
        ("over", [0.6, 0.2, 0.55]),
        ("in", [0.1, 0.2, 0.3]),
        ("out", [0.1, 0.2, 0.3]),
        ("add", [0.7, 0.4, 0.85]),
        ("subtract", [-0.3, 0.4, 0.35]),
        ("multiply", [0.2, 0.2, 0.45]),
        ("difference", [0.5, 0.4, 0.35]),
        ("lighten", [0.6, 0.4, 0.6]),
        ("darken", [0.2, 0.2, 0.55]),
        ("saturate", [0.3, 0.4, 0.75]),
        ("desaturate", [0.1, 0.4, 0.45]),
        ("illuminate", [0.3, 0.2, 0.6]),
    ];
    let mut body = String::new();
    for (mode, (name, _)) in expected.iter().enumerate() {
        body += &format!(
            "createNode layeredTexture -n \"lt_{name}\";\n\tsetAttr -s 2 \".cs\";\n\
             \tsetAttr \".cs[0].c\" -type \"float3\" 1 0 0.5;\n\tsetAttr \".cs[0].a\" 0.5;\n\
             \tsetAttr \".cs[0].bm\" {mode};\n\tsetAttr \".cs[1].c\" -type \"float3\" 0.2 0.4 0.6;\n\
             \tsetAttr \".cs[1].bm\" 0;\n{}",
            surface(&format!("m_{name}"), &format!("lt_{name}.oc"))
        );
    }
    let (_dir, shade) = import(&body);
    for (name, want) in expected {
        close(ci(&shade, &format!("m_{name}"), &[]), want, name);
    }
}

#[test]
fn layered_texture_alpha_and_visibility() {
    // A white Over layer on top of red: white; hidden, the red shows.
    let layers = |name: &str, visible: &str| {
        format!(
            "createNode layeredTexture -n \"{name}L\";\n\tsetAttr \".cs[0].c\" -type \"float3\" 1 1 1;\n\
             \tsetAttr \".cs[0].iv\" {visible};\n\tsetAttr \".cs[1].c\" -type \"float3\" 1 0 0;\n\
             \tsetAttr \".cs[1].bm\" 0;\n{}",
            surface(name, &format!("{name}L.oc"))
        )
    };
    let (_dir, shade) = import(&(layers("shown", "yes") + &layers("hidden", "no")));
    close(ci(&shade, "shown", &[]), [1.0, 1.0, 1.0], "visible layer");
    close(ci(&shade, "hidden", &[]), [1.0, 0.0, 0.0], "hidden layer");
}

#[test]
fn surface_luminance_drives_a_toon_ramp() {
    let body = "createNode surfaceLuminance -n \"lum\";\ncreateNode ramp -n \"toon\";\n\
        \tsetAttr \".in\" 0;\n\tsetAttr -s 2 \".cel\";\n\
        \tsetAttr \".cel[0:1].ep\" 0 0.5;\n\tsetAttr \".cel[0:1].ec\" -type \"float3\" 0.1 0.1 0.2\n\t\t 0.9 0.8 0.7;\n\
        connectAttr \"lum.ov\" \"toon.uv.v\";\n"
        .to_string()
        + &surface("toonShader", "toon.oc");
    let (_dir, shade) = import(&body);
    let text = std::fs::read_to_string(&shade).unwrap();
    assert!(
        text.contains("ramp(lum, interpolation: none)"),
        "the Barycentric idiom:\n{text}"
    );
    close(
        ci(&shade, "toonShader", &["luminance=0.3"]),
        [0.1, 0.1, 0.2],
        "dark side",
    );
    close(
        ci(&shade, "toonShader", &["luminance=0.7"]),
        [0.9, 0.8, 0.7],
        "lit side",
    );
}

#[test]
fn sampler_info_facing_ratio_through_reverse() {
    // reverse.output = 1 - (facingRatio, 0, 0).
    let body = "createNode samplerInfo -n \"info\";\ncreateNode reverse -n \"rev\";\n\
        connectAttr \"info.fr\" \"rev.ix\";\n"
        .to_string()
        + &surface("rim", "rev.o");
    let (_dir, shade) = import(&body);
    close(
        ci(&shade, "rim", &["facing=0.25"]),
        [0.75, 1.0, 1.0],
        "facing 0.25",
    );
    close(
        ci(&shade, "rim", &["facing=1"]),
        [0.0, 1.0, 1.0],
        "facing 1",
    );
}

#[test]
fn utility_nodes_follow_the_reference() {
    let node = |ty: &str, name: &str, sets: &str, out: &str| {
        format!("createNode {ty} -n \"{name}N\";\n{sets}")
            + &surface(name, &format!("{name}N.{out}"))
    };
    let f3 = |a: &str, v: &str| format!("\tsetAttr \".{a}\" -type \"float3\" {v};\n");
    let body = [
        node(
            "blendColors",
            "blend",
            &(f3("c1", "1 0 0") + &f3("c2", "0 0 1") + "\tsetAttr \".b\" 0.25;\n"),
            "op",
        ),
        node(
            "condition",
            "cond",
            "\tsetAttr \".ft\" 2;\n\tsetAttr \".st\" 1;\n\tsetAttr \".op\" 2;\n",
            "oc",
        ),
        node(
            "multiplyDivide",
            "divide",
            &(f3("i1", "1 2 3") + &f3("i2", "2 4 0.5") + "\tsetAttr \".op\" 2;\n"),
            "o",
        ),
        node(
            "multiplyDivide",
            "power",
            &(f3("i1", "2 3 4") + &f3("i2", "2 0.5 1") + "\tsetAttr \".op\" 3;\n"),
            "o",
        ),
        node(
            "plusMinusAverage",
            "average",
            &(f3("i3[0]", "1 2 3") + &f3("i3[2]", "3 4 5") + "\tsetAttr \".op\" 3;\n"),
            "o3",
        ),
        node(
            "plusMinusAverage",
            "subtract",
            &(f3("i3[0]", "1 2 3") + &f3("i3[2]", "3 4 5") + "\tsetAttr \".op\" 2;\n"),
            "o3",
        ),
        node(
            "clamp",
            "clampIt",
            &(f3("mn", "0.2 0.2 0.2") + &f3("mx", "0.8 0.8 0.8") + &f3("ip", "0.1 0.5 0.9")),
            "op",
        ),
        node(
            "setRange",
            "range",
            &(f3("v", "0.5 0.25 2") + &f3("om", "1 1 1") + &f3("m", "10 10 10")),
            "ov",
        ),
        node("contrast", "contrastIt", &f3("v", "0.25 0.75 0.5"), "ov"),
        node("rgbToHsv", "hsv", &f3("ir", "1 0 0"), "oh"),
        node(
            "colorCorrect",
            "correct",
            &(f3("ic", "0.5 0.25 0.1") + &f3("cg", "2 2 2")),
            "oc",
        ),
    ]
    .concat()
        + "createNode luminance -n \"lumN\";\n\tsetAttr \".v\" -type \"float3\" 1 0.5 0.25;\n\
           createNode surfaceShader -n \"lum\";\nconnectAttr \"lumN.ov\" \"lum.ocr\";\n";
    let (_dir, shade) = import(&body);
    // blendColors: c1 b + c2 (1 - b); condition 2 > 1: colorIfTrue (default black);
    // divide (1/2, 2/4, 3/0.5); average of (1,2,3), (3,4,5); subtract (1,2,3) - (3,4,5);
    // clamp into [0.2, 0.8]; setRange [0,1] -> [0,10] with 2 held at 1; contrast 2 about 0.5:
    // 0.5 (0.25/0.5)^2 = 0.125, 1 - 0.5 (0.25/0.5)^2 = 0.875, 0.5; rgbToHsv of red: hue 0, s 1,
    // v 1; colorCorrect gain 2; luminance 0.3 + 0.59/2 + 0.11/4 = 0.6225.
    let cases: [(&str, [f32; 3]); 12] = [
        ("blend", [0.25, 0.0, 0.75]),
        ("cond", [0.0, 0.0, 0.0]),
        ("divide", [0.5, 0.5, 6.0]),
        // power: (2^2, 3^0.5, 4^1).
        ("power", [4.0, 1.732_050_8, 4.0]),
        ("average", [2.0, 3.0, 4.0]),
        ("subtract", [-2.0, -2.0, -2.0]),
        ("clampIt", [0.2, 0.5, 0.8]),
        ("range", [5.0, 2.5, 10.0]),
        ("contrastIt", [0.125, 0.875, 0.5]),
        ("hsv", [0.0, 1.0, 1.0]),
        ("correct", [1.0, 0.5, 0.2]),
        ("lum", [0.6225, 0.0, 0.0]),
    ];
    for (name, want) in cases {
        close(ci(&shade, name, &[]), want, name);
    }
}

#[test]
fn lambert_family_is_colour_times_diffuse_luminance_plus_incandescence() {
    let body = "createNode lambert -n \"matte\";\n\tsetAttr \".c\" -type \"float3\" 0.5 0.25 1;\n\
        \tsetAttr \".ic\" -type \"float3\" 0.1 0 0;\n\
        createNode blinn -n \"shiny\";\n\tsetAttr \".c\" -type \"float3\" 0.5 0.25 1;\n\
        createNode shadingEngine -n \"matteSG\";\nconnectAttr \"matte.oc\" \"matteSG.ss\";\n";
    let (_dir, shade) = import(body);
    // lambert: (0.5, 0.25, 1) x 0.8 x 0.5 + (0.1, 0, 0); blinn adds specularColor 0.5 x 0.25.
    close(
        ci(&shade, "matte", &["luminance=0.5"]),
        [0.3, 0.1, 0.4],
        "lambert",
    );
    close(
        ci(&shade, "shiny", &["luminance=0.5", "specular=0.25"]),
        [0.325, 0.225, 0.525],
        "blinn",
    );
}

#[test]
fn unknown_nodes_are_warned_and_strict_refuses_them() {
    let dir = tempfile::tempdir().unwrap();
    let body = "createNode colorComposite -n \"mystery\";\ncreateNode lambert -n \"mat\";\n\
        connectAttr \"mystery.oc\" \"mat.c\";\n";
    std::fs::write(dir.path().join("scene.ma"), format!("{HEAD}{body}")).unwrap();
    let o = run(
        dir.path(),
        &["import", "maya", "scene.ma", "-o", "out.shade"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains("warning")
            && err.contains("`mystery` (colorComposite)")
            && err.contains("scene.ma:6:"),
        "{err}"
    );
    let text = std::fs::read_to_string(dir.path().join("out.shade")).unwrap();
    assert!(
        text.contains("color mystery = rgb(0.5, 0.5, 0.5)"),
        "{text}"
    );
    let strict = run(
        dir.path(),
        &[
            "import",
            "maya",
            "scene.ma",
            "-o",
            "strict.shade",
            "--strict",
        ],
    );
    assert_eq!(strict.status.code(), Some(1), "{}", stderr(&strict));
    assert!(
        stderr(&strict).contains("error[M0100]"),
        "{}",
        stderr(&strict)
    );
    assert!(!dir.path().join("strict.shade").exists());
}

#[test]
fn material_choice_and_output_forms() {
    let dir = tempfile::tempdir().unwrap();
    let body = "createNode lambert -n \"a\";\ncreateNode lambert -n \"b\";\n\tsetAttr \".c\" -type \"float3\" 1 0 0;\n";
    std::fs::write(dir.path().join("s.ma"), format!("{HEAD}{body}")).unwrap();
    // To stdout, only the material asked for.
    let o = run(dir.path(), &["import", "maya", "s.ma", "--material", "b"]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success() && text.contains("shader b()") && !text.contains("shader a()"),
        "{text}"
    );
    assert!(
        text.contains("let b = rgb(1, 0, 0) * 0.8 * luminance()"),
        "{text}"
    );
    // A folder: one file per material.
    let o = run(dir.path(), &["import", "maya", "s.ma", "-o", "mats/"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(dir.path().join("mats/a.shade").is_file() && dir.path().join("mats/b.shade").is_file());
    // The scene is never written over (an output that cannot be replaced: a usage error).
    let before = std::fs::read(dir.path().join("s.ma")).unwrap();
    let o = run(dir.path(), &["import", "maya", "s.ma", "-o", "s.ma"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("is also an input of this command"),
        "{}",
        stderr(&o)
    );
    assert_eq!(std::fs::read(dir.path().join("s.ma")).unwrap(), before);
    let o = run(dir.path(), &["import", "maya", "s.ma", "--material", "c"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("no material `c`") && stderr(&o).contains("a, b"),
        "{}",
        stderr(&o)
    );
}

/// A refused scene: exit 1, the message at `scene.ma:LINE:`, no panic, nothing written.
fn refused(name: &str, bytes: &[u8], line: Option<usize>, message: &str) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join(name), bytes).unwrap();
    let o = limits::run_capped(dir.path(), &["import", "maya", name, "-o", "out/"]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{name}: {err}");
    assert!(
        err.contains(message),
        "{name}: expected `{message}` in\n{err}"
    );
    if let Some(line) = line {
        assert!(
            err.contains(&format!("{name}:{line}:")),
            "{name}: no line {line} in\n{err}"
        );
    }
    assert!(!err.contains("panicked"), "{err}");
    assert!(
        !dir.path().join("out").exists(),
        "{name}: something was written"
    );
}

#[test]
fn bad_scenes_are_refused_with_their_line() {
    let scene = |body: &str| format!("{HEAD}{body}").into_bytes();
    refused(
        "truncated.ma",
        &scene("createNode lambert -n \"a\";\n\tsetAttr \".c\" -type \"float3\" 1 0"),
        Some(5),
        "never ends with `;`",
    );
    refused(
        "quotes.ma",
        &scene("createNode lambert -n \"a;\nsetAttr \".c\" 1;\n"),
        Some(4),
        "string is never closed",
    );
    refused(
        "dangling.ma",
        &scene("createNode lambert -n \"a\";\nconnectAttr \"ghost.oc\" \"a.c\";\n"),
        Some(5),
        "`ghost`, a node never created",
    );
    refused(
        "cycle.ma",
        &scene(
            "createNode blendColors -n \"b1\";\ncreateNode blendColors -n \"b2\";\ncreateNode lambert -n \"m\";\n\
             connectAttr \"b1.op\" \"b2.c1\";\nconnectAttr \"b2.op\" \"b1.c1\";\nconnectAttr \"b1.op\" \"m.c\";\n",
        ),
        None,
        "form a cycle",
    );
    refused(
        "index.ma",
        &scene("createNode ramp -n \"r\";\nsetAttr \".cel[2147483648].ep\" 0;\n"),
        Some(5),
        "over the limit",
    );
    refused(
        "size.ma",
        &scene("createNode ramp -n \"r\";\nsetAttr -s 2147483648 \".cel\";\n"),
        Some(5),
        "over the limit",
    );
    let mut ramp = String::from("createNode ramp -n \"r\";\n");
    for i in 0..1025 {
        ramp += &format!("\tsetAttr \".cel[{i}].ep\" 0.5;\n");
    }
    refused(
        "entries.ma",
        &scene(&(ramp + &surface("s", "r.oc"))),
        Some(4),
        "`r` (ramp) has 1025 colour entries, over the limit of 1024",
    );
    refused(
        "binary.mb",
        b"FOR4\0\0\0\x10Maya",
        None,
        "binary Maya scene",
    );
    refused(
        "other.ma",
        b"{\"not\": \"maya\"}",
        None,
        "not a Maya ASCII scene",
    );
}

#[test]
fn cycle_is_reported_at_a_connection() {
    let dir = tempfile::tempdir().unwrap();
    let body = "createNode blendColors -n \"b1\";\ncreateNode blendColors -n \"b2\";\ncreateNode lambert -n \"m\";\n\
        connectAttr \"b1.op\" \"b2.c1\";\nconnectAttr \"b2.op\" \"b1.c1\";\nconnectAttr \"b1.op\" \"m.c\";\n";
    std::fs::write(dir.path().join("c.ma"), format!("{HEAD}{body}")).unwrap();
    let o = run(dir.path(), &["import", "maya", "c.ma"]);
    let err = stderr(&o);
    assert!(err.contains("c.ma:7:") || err.contains("c.ma:8:"), "{err}");
}

/// The Maya corpus, `../shared/assets/maya` (see `support::skip` for where it is looked for
/// and what its absence does).
fn shared_maya() -> Option<PathBuf> {
    crate::support::skip::shared_asset("maya")
}

/// Every real scene converts to `.shade` files that check and pass their own tests, or
/// exits 1 naming what it cannot convert; never a panic.
#[test]
fn corpus_scenes_convert_or_say_why() {
    let Some(root) = shared_maya() else {
        return;
    };
    let mut scenes: Vec<PathBuf> = std::fs::read_dir(&root)
        .unwrap()
        .flatten()
        .filter(|e| e.path().is_dir())
        .flat_map(|e| {
            std::fs::read_dir(e.path())
                .unwrap()
                .flatten()
                .map(|f| f.path())
        })
        .filter(|p| p.extension().is_some_and(|x| x == "ma"))
        .collect();
    scenes.sort();
    let out = tempfile::tempdir().unwrap();
    let (mut converted, mut refused, mut shaders) = (0, 0, 0);
    let mut missing = std::collections::BTreeSet::new();
    let mut bump_reported = false;
    for (k, scene) in scenes.iter().enumerate() {
        let dir = out.path().join(format!("{k}"));
        let o = run(
            out.path(),
            &[
                "import",
                "maya",
                &scene.display().to_string(),
                "-o",
                &format!("{}/", dir.display()),
            ],
        );
        let err = stderr(&o);
        assert!(!err.contains("panicked"), "{}: {err}", scene.display());
        bump_reported |= err.contains("(bump2d) into `n` is not converted; skipped");
        for line in err.lines() {
            for marker in [") is not a node type", ") is a plug-in material"] {
                if let Some(end) = line.find(marker) {
                    let start = line[..end].rfind('(').map_or(0, |s| s + 1);
                    missing.insert(line[start..end].to_string());
                }
            }
        }
        match o.status.code() {
            Some(0) => {
                converted += 1;
                let files: Vec<PathBuf> = std::fs::read_dir(&dir)
                    .unwrap()
                    .flatten()
                    .map(|e| e.path())
                    .collect();
                shaders += files.len();
                let mut args = vec!["check".to_string()];
                args.extend(files.iter().map(|f| f.display().to_string()));
                let check = Command::new(BIN)
                    .args(&args)
                    .current_dir(out.path())
                    .output()
                    .unwrap();
                assert!(
                    check.status.success(),
                    "{}: check failed\n{}",
                    scene.display(),
                    stderr(&check)
                );
                let test = run(out.path(), &["test", &dir.display().to_string()]);
                assert!(
                    test.status.success(),
                    "{}: pinned tests failed\n{}",
                    scene.display(),
                    stderr(&test)
                );
            }
            Some(1) => {
                refused += 1;
                assert!(
                    err.contains("error"),
                    "{}: exit 1 without saying why\n{err}",
                    scene.display()
                );
            }
            other => panic!("{}: exit {other:?}\n{err}", scene.display()),
        }
    }
    eprintln!(
        "{} scenes: {converted} converted ({shaders} shaders), {refused} refused; node types not converted: {}",
        scenes.len(),
        missing.iter().cloned().collect::<Vec<_>>().join(", ")
    );
    // The corpus as SOURCES.md lists it: every scene converts; the plug-in surfaces and the
    // one colorComposite are the node types without a converter.
    assert_eq!((scenes.len(), converted, refused, shaders), (16, 16, 0, 53));
    assert_eq!(
        missing.into_iter().collect::<Vec<_>>(),
        ["CoronaSurface", "appleseedSurfaceShader", "colorComposite"]
    );
    assert!(bump_reported, "bumpMapping.ma's bump2d is not reported");
}

/// The committed examples are what the importer writes today, and they check and test clean.
#[test]
fn committed_examples_are_current() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut cases = vec![(root.join("examples/maya/toon.ma"), "toon.shade", None)];
    // Without the corpus (reported by shared_maya) the committed example is checked all the same.
    if let Some(corpus) = shared_maya() {
        cases.extend([
            (
                corpus.join("appleseedhq__appleseed-maya/batch_render.ma"),
                "batch_render.shade",
                None,
            ),
            (
                corpus.join("haggi__OpenMaya/mtco_blendColors.ma"),
                "mtco_blendColors.shade",
                Some("CoronaSurface2"),
            ),
        ]);
    }
    let dir = tempfile::tempdir().unwrap();
    for (scene, name, material) in cases {
        let out = dir.path().join(name);
        let mut args = vec![
            "import".to_string(),
            "maya".into(),
            scene.display().to_string(),
            "-o".into(),
            out.display().to_string(),
        ];
        if let Some(m) = material {
            args.extend(["--material".to_string(), m.to_string()]);
        }
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = run(root, &args);
        assert!(o.status.success(), "{}", stderr(&o));
        let committed = std::fs::read_to_string(root.join("examples/maya").join(name)).unwrap();
        assert_eq!(
            std::fs::read_to_string(&out).unwrap(),
            committed,
            "examples/maya/{name} is stale"
        );
    }
    let test = run(root, &["test", "examples/maya"]);
    assert!(test.status.success(), "{}", stderr(&test));
}

/// A 2 x 2 PNG, rows top to bottom: red, green / blue, white (sRGB 0 and 255 decode exactly).
fn grid_png(path: &Path) {
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    let px = [[255, 0, 0], [0, 255, 0], [0, 0, 255], [255, 255, 255]];
    let img = image::RgbImage::from_fn(2, 2, |x, y| image::Rgb(px[(y * 2 + x) as usize]));
    img.save(path).unwrap();
}

#[test]
fn file_textures_resolve_against_the_scene_and_project() {
    let dir = tempfile::tempdir().unwrap();
    grid_png(&dir.path().join("scenes/tex/grid.png"));
    let body = "createNode place2dTexture -n \"p\";\ncreateNode file -n \"grid\";\n\
        \tsetAttr \".ftn\" -type \"string\" \"tex/grid.png\";\n\tsetAttr \".ft\" 0;\n\
        connectAttr \"p.o\" \"grid.uv\";\nconnectAttr \"p.re\" \"grid.re\";\n"
        .to_string()
        + &surface("flat", "grid.oc")
        + "createNode place3dTexture -n \"box\";\n\tsetAttr \".t\" -type \"double3\" 1 0 0;\n\
           createNode projection -n \"proj\";\n\tsetAttr \".t\" 1;\n\
           connectAttr \"grid.oc\" \"proj.im\";\nconnectAttr \"box.wim[0]\" \"proj.pm\";\n"
        + &surface("planar", "proj.oc");
    std::fs::write(dir.path().join("scenes/scene.ma"), format!("{HEAD}{body}")).unwrap();
    // The project file lets out/looks.shade read the texture under scenes/.
    std::fs::write(dir.path().join("shadetree.toml"), "").unwrap();
    let o = run(
        dir.path(),
        &["import", "maya", "scenes/scene.ma", "-o", "out/looks.shade"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let shade = dir.path().join("out/looks.shade");
    let text = std::fs::read_to_string(&shade).unwrap();
    // The texture is named relative to the written file, which is what `.shade` resolves against.
    assert!(
        text.contains("texture grid_file = \"../scenes/tex/grid.png\""),
        "{text}"
    );
    assert!(run(dir.path(), &["test", "out/looks.shade"])
        .status
        .success());
    // Maya uv (0.25, 0.75) is the top-left texel, (0.75, 0.25) the bottom-right.
    close(
        ci(&shade, "flat", &["uv=vec2(0.25, 0.75)"]),
        [1.0, 0.0, 0.0],
        "top-left texel",
    );
    close(
        ci(&shade, "flat", &["uv=vec2(0.75, 0.25)"]),
        [1.0, 1.0, 1.0],
        "bottom-right texel",
    );
    // Planar projection through a place3dTexture moved by +1 in x: world (0.5, 0.5, 0) is
    // texture space (-0.5, 0.5, 0), uv ((1 - 0.5)/2, (1 + 0.5)/2) = (0.25, 0.75): red.
    close(
        ci(&shade, "planar", &["position=vec3(0.5, 0.5, 0)"]),
        [1.0, 0.0, 0.0],
        "planar red",
    );
    close(
        ci(&shade, "planar", &["position=vec3(1.5, -0.5, 0)"]),
        [1.0, 1.0, 1.0],
        "planar white",
    );
}

#[test]
fn ramp_shader_reads_its_ramp_at_the_light() {
    let body = "createNode rampShader -n \"toonRamp\";\n\tsetAttr -s 2 \".color\";\n\
        \tsetAttr \".color[0].color_Position\" 0;\n\tsetAttr \".color[0].color_Color\" -type \"float3\" 0.2 0.1 0.1;\n\
        \tsetAttr \".color[0].color_Interp\" 0;\n\tsetAttr \".color[1].color_Position\" 0.5;\n\
        \tsetAttr \".color[1].color_Color\" -type \"float3\" 0.9 0.7 0.5;\n\tsetAttr \".colorInput\" 2;\n";
    let (_dir, shade) = import(body);
    close(
        ci(&shade, "toonRamp", &["luminance=0.25"]),
        [0.2, 0.1, 0.1],
        "shadow tone",
    );
    close(
        ci(&shade, "toonRamp", &["luminance=0.75"]),
        [0.9, 0.7, 0.5],
        "lit tone",
    );
}

#[test]
fn ramp_types_map_the_uv_as_maya_does() {
    // Linear black -> white over [0, 1]: the grey is the ramp parameter t. At (u, v) =
    // (0.2, 0.7) (NODES.md 2.1): V 0.7, U 0.2, diagonal (u + v)/2 = 0.45, radial
    // atan2(u - 0.5, v - 0.5)/2pi + 0.5 = 0.343584, circular sqrt2 |(u, v) - c| = 0.509902,
    // box 2 max(|u - 0.5|, |v - 0.5|) = 0.6, UV R(2|u - 0.5|) R(2|v - 0.5|) = 0.6 * 0.4,
    // tartan (0.4 + 0.6)/2.
    let types = [0.7, 0.2, 0.45, 0.343_584, 0.509_902, 0.6, 0.24, -1.0, 0.5];
    let mut body = String::from("createNode place2dTexture -n \"p\";\n");
    for (t, want) in types.iter().enumerate() {
        if *want < 0.0 {
            continue;
        }
        body += &format!(
            "createNode ramp -n \"r{t}\";\n\tsetAttr \".t\" {t};\n\
             \tsetAttr \".cel[0].ep\" 0;\n\tsetAttr \".cel[0].ec\" -type \"float3\" 0 0 0;\n\
             \tsetAttr \".cel[1].ep\" 1;\n\tsetAttr \".cel[1].ec\" -type \"float3\" 1 1 1;\n\
             connectAttr \"p.o\" \"r{t}.uv\";\n{}",
            surface(&format!("type{t}"), &format!("r{t}.oc"))
        );
    }
    let (_dir, shade) = import(&body);
    for (t, want) in types.iter().enumerate().filter(|(_, w)| **w >= 0.0) {
        close(
            ci(&shade, &format!("type{t}"), &["uv=vec2(0.2, 0.7)"]),
            [*want; 3],
            &format!("type {t}"),
        );
    }
}

#[test]
fn place2d_texture_frame_mirror_stagger_and_wrap() {
    // outU and outV into the red and green of a surfaceShader: Ci = (u', v', 0).
    let case = |name: &str, sets: &str| {
        format!(
            "createNode place2dTexture -n \"{name}P\";\n{sets}createNode surfaceShader -n \"{name}\";\n\
             connectAttr \"{name}P.ou\" \"{name}.ocr\";\nconnectAttr \"{name}P.ov\" \"{name}.ocg\";\n"
        )
    };
    // A V ramp black -> white whose uv comes from the placement, default colour green: it
    // shows where the placement leaves the frame.
    let ramp = |name: &str, sets: &str| {
        format!(
            "createNode place2dTexture -n \"{name}P\";\n{sets}createNode ramp -n \"{name}R\";\n\
             \tsetAttr \".dc\" -type \"float3\" 0 1 0;\n\
             \tsetAttr \".cel[0].ep\" 0;\n\tsetAttr \".cel[0].ec\" -type \"float3\" 0 0 0;\n\
             \tsetAttr \".cel[1].ep\" 1;\n\tsetAttr \".cel[1].ec\" -type \"float3\" 1 1 1;\n\
             connectAttr \"{name}P.o\" \"{name}R.uv\";\n{}",
            surface(name, &format!("{name}R.oc"))
        )
    };
    let body = case(
        "framed",
        "\tsetAttr \".c\" -type \"float2\" 0.5 0.5;\n\tsetAttr \".tf\" -type \"float2\" 0.25 0.25;\n",
    ) + &case("turned", "\tsetAttr \".rf\" 90;\n")
        + &case(
            "mirrored",
            "\tsetAttr \".mu\" yes;\n\tsetAttr \".re\" -type \"float2\" 2 1;\n",
        )
        + &case(
            "staggered",
            "\tsetAttr \".s\" yes;\n\tsetAttr \".re\" -type \"float2\" 2 2;\n",
        )
        + &ramp("wrapped", "")
        + &ramp("unwrapped", "\tsetAttr \".wu\" no;\n");
    let (_dir, shade) = import(&body);
    // The pinned uv (0.1, 0.85) is outside the half-size frame: no number to pin.
    let text = std::fs::read_to_string(&shade).unwrap();
    assert!(
        text.contains("\n// At uv (0.1, 0.85), luminance 0.1, facing 0.2, specular 0, `Ci` is not a number (outside a texture frame): not pinned.\n"),
        "{text}"
    );
    // Frame of size 0.5 at (0.25, 0.25): (0.3, 0.6) - (0.25, 0.25) = (0.05, 0.35), / 0.5.
    close(
        ci(&shade, "framed", &["uv=vec2(0.3, 0.6)"]),
        [0.1, 0.7, 0.0],
        "coverage and translateFrame",
    );
    // rotateFrame 90 about (0.5, 0.5): (0.75, 0.5) -> (0.5, 0.75).
    close(
        ci(&shade, "turned", &["uv=vec2(0.75, 0.5)"]),
        [0.5, 0.75, 0.0],
        "turned",
    );
    // Repeat 2: u 0.7 -> 1.4, in the odd tile, mirrored to 2 * 1 + 1 - 1.4 = 1.6.
    close(
        ci(&shade, "mirrored", &["uv=vec2(0.7, 0.3)"]),
        [1.6, 0.3, 0.0],
        "mirrorU",
    );
    // Repeat 2: (0.1, 0.6) -> (0.2, 1.2); row 1 is odd, shifted half a tile: (0.7, 1.2).
    close(
        ci(&shade, "staggered", &["uv=vec2(0.1, 0.6)"]),
        [0.7, 1.2, 0.0],
        "staggered",
    );
    // u = 1.5 wraps back into the frame (the V ramp reads v = 0.5); unwrapped it is outside,
    // where the ramp shows its default colour.
    close(
        ci(&shade, "wrapped", &["uv=vec2(1.5, 0.5)"]),
        [0.5, 0.5, 0.5],
        "wrapU",
    );
    close(
        ci(&shade, "unwrapped", &["uv=vec2(1.5, 0.5)"]),
        [0.0, 1.0, 0.0],
        "no wrapU",
    );
}

#[test]
fn checker_hsv_to_rgb_and_condition() {
    let f3 = |a: &str, v: &str| format!("\tsetAttr \".{a}\" -type \"float3\" {v};\n");
    let body = format!(
        "createNode checker -n \"board\";\n{}{}",
        f3("c1", "1 0 0"),
        f3("c2", "0 0 1")
    ) + &surface("plain", "board.oc")
        + &format!(
            "createNode checker -n \"soft\";\n{}{}\tsetAttr \".ct\" 0.5;\n",
            f3("c1", "1 0 0"),
            f3("c2", "0 0 1")
        )
        + &surface("contrast", "soft.oc")
        + &format!("createNode hsvToRgb -n \"green\";\n{}", f3("ih", "120 1 1"))
        + &surface("hueGreen", "green.or")
        + &format!(
            "createNode hsvToRgb -n \"pale\";\n{}",
            f3("ih", "240 0.5 1")
        )
        + &surface("hueBlue", "pale.or")
        + &format!(
            "createNode condition -n \"less\";\n\tsetAttr \".ft\" 1;\n\tsetAttr \".st\" 2;\n\
             \tsetAttr \".op\" 4;\n{}{}",
            f3("ct", "0.2 0.4 0.6"),
            f3("cf", "0.9 0.8 0.7")
        )
        + &surface("isLess", "less.oc")
        + &format!(
            "createNode condition -n \"greater\";\n\tsetAttr \".ft\" 1;\n\tsetAttr \".st\" 2;\n\
             \tsetAttr \".op\" 2;\n{}{}",
            f3("ct", "0.2 0.4 0.6"),
            f3("cf", "0.9 0.8 0.7")
        )
        + &surface("isGreater", "greater.oc");
    let (_dir, shade) = import(&body);
    // The 2 x 2 board: color1 where floor(2u) + floor(2v) is even.
    close(
        ci(&shade, "plain", &["uv=vec2(0.25, 0.25)"]),
        [1.0, 0.0, 0.0],
        "even cell",
    );
    close(
        ci(&shade, "plain", &["uv=vec2(0.75, 0.25)"]),
        [0.0, 0.0, 1.0],
        "odd cell",
    );
    // Contrast 0.5 pulls color1 half way to the mean (0.5, 0, 0.5).
    close(
        ci(&shade, "contrast", &["uv=vec2(0.25, 0.25)"]),
        [0.75, 0.0, 0.25],
        "contrast",
    );
    close(ci(&shade, "hueGreen", &[]), [0.0, 1.0, 0.0], "hue 120");
    close(
        ci(&shade, "hueBlue", &[]),
        [0.5, 0.5, 1.0],
        "hue 240, s 0.5",
    );
    close(ci(&shade, "isLess", &[]), [0.2, 0.4, 0.6], "1 < 2");
    close(ci(&shade, "isGreater", &[]), [0.9, 0.8, 0.7], "not 1 > 2");
}

#[test]
fn materials_phong_standard_usd_and_layered_shader() {
    let f3 = |a: &str, v: &str| format!("\tsetAttr \".{a}\" -type \"float3\" {v};\n");
    let body = format!(
        "createNode phong -n \"glossy\";\n{}\tsetAttr \".cp\" 10;\n",
        f3("c", "0.5 0.25 1")
    ) + &format!(
        "createNode phongE -n \"satin\";\n{}\tsetAttr \".hs\" 0.4;\n",
        f3("c", "0.5 0.25 1")
    ) + &format!(
        "createNode lambert -n \"ambient\";\n{}{}\tsetAttr \".dc\" 1;\n",
        f3("c", "0.5 0.5 0.5"),
        f3("ambc", "0.2 0.2 0.2")
    ) + &format!(
        "createNode standardSurface -n \"std\";\n\tsetAttr \".b\" 1;\n{}\tsetAttr \".e\" 0.5;\n{}",
        f3("bc", "0.2 0.4 0.6"),
        f3("ec", "1 0 0")
    ) + &format!(
        "createNode usdPreviewSurface -n \"usd\";\n{}{}",
        f3("diffuseColor", "0.5 0.5 0.5"),
        f3("emissiveColor", "0 0.1 0")
    ) + &format!(
        "createNode layeredShader -n \"stack\";\n{}{}{}",
        f3("cs[0].c", "1 0 0"),
        f3("cs[0].t", "0.25 0.25 0.25"),
        f3("cs[1].c", "0 0 1")
    );
    let (_dir, shade) = import(&body);
    let at = ["luminance=0.5", "specular=0.25"];
    // phong: (0.5, 0.25, 1) x 0.8 x 0.5 + specularColor 0.5 x 0.25.
    close(ci(&shade, "glossy", &at), [0.325, 0.225, 0.525], "phong");
    // phongE: the same lit colour, its specular term the Blinn one (given 0.25 here).
    close(ci(&shade, "satin", &at), [0.325, 0.225, 0.525], "phongE");
    let text = std::fs::read_to_string(&shade).unwrap();
    assert!(
        text.contains("rgb(0.5, 0.5, 0.5) * specular(model: blinn, eccentricity: 0.4)")
            && text.contains("rgb(0.5, 0.5, 0.5) * specular(model: phong, exponent: 10)"),
        "{text}"
    );
    // lambert with an ambient colour: 0.5 x (1 x 0.5 + 0.2).
    close(ci(&shade, "ambient", &at), [0.35, 0.35, 0.35], "ambient");
    // standardSurface: (0.2, 0.4, 0.6) x 1 x 0.5 + 0.5 x (1, 0, 0).
    close(ci(&shade, "std", &at), [0.6, 0.2, 0.3], "standardSurface");
    // usdPreviewSurface: 0.5 x 0.5 + (0, 0.1, 0).
    close(
        ci(&shade, "usd", &at),
        [0.25, 0.35, 0.25],
        "usdPreviewSurface",
    );
    // layeredShader: red on top, a quarter transparent over blue.
    close(ci(&shade, "stack", &at), [0.75, 0.0, 0.25], "layeredShader");
}

#[test]
fn plugin_materials_and_bump2d_are_reported() {
    let dir = tempfile::tempdir().unwrap();
    let body = "createNode CoronaSurface -n \"corona\";\n\
        \tsetAttr \".diffuse\" -type \"float3\" 1 0.5 0;\n\
        \tsetAttr \".emissionColor\" -type \"float3\" 0 0 0.25;\n\
        createNode lambert -n \"bumpy\";\ncreateNode bump2d -n \"bump\";\n\
        connectAttr \"bump.o\" \"bumpy.n\";\ncreateNode shadingEngine -n \"coronaSG\";\n\
        connectAttr \"corona.oc\" \"coronaSG.ss\";\n";
    std::fs::write(dir.path().join("p.ma"), format!("{HEAD}{body}")).unwrap();
    let o = run(dir.path(), &["import", "maya", "p.ma", "-o", "p.shade"]);
    let err = stderr(&o);
    assert!(o.status.success(), "{err}");
    assert!(
        err.contains("`corona` (CoronaSurface) is a plug-in material; reduced to its colour input `diffuse`, lit by the light luminance, plus its emission `emissionColor`")
            && err.contains("p.ma:4:"),
        "{err}"
    );
    assert!(
        err.contains("the connection from `bump.outNormal` (bump2d) into `normalCamera` is not converted; skipped")
            || err.contains("the connection from `bump.o` (bump2d) into `normalCamera` is not converted; skipped"),
        "{err}"
    );
    let shade = dir.path().join("p.shade");
    // (1, 0.5, 0) x 0.5 + (0, 0, 0.25); the bumped lambert is its default grey lit.
    close(
        ci(&shade, "corona", &["luminance=0.5"]),
        [0.5, 0.25, 0.25],
        "plug-in",
    );
    close(
        ci(&shade, "bumpy", &["luminance=0.5"]),
        [0.2, 0.2, 0.2],
        "bump skipped",
    );
}

#[test]
fn sampler_info_uv_and_point_world() {
    let body = "createNode samplerInfo -n \"info\";\n".to_string()
        + &surface("uvs", "info.uv")
        + &surface("points", "info.pw");
    let (_dir, shade) = import(&body);
    close(
        ci(&shade, "uvs", &["uv=vec2(0.3, 0.6)"]),
        [0.3, 0.6, 0.0],
        "uvCoord",
    );
    close(
        ci(&shade, "points", &["position=vec3(1, -2, 3)"]),
        [1.0, -2.0, 3.0],
        "pointWorld",
    );
}

#[test]
fn a_node_read_twice_is_one_binding() {
    // One placement read by two ramps, stacked in a layeredTexture.
    let ramp = |name: &str| {
        format!(
            "createNode ramp -n \"{name}\";\n\tsetAttr \".cel[0].ep\" 0;\n\
             \tsetAttr \".cel[0].ec\" -type \"float3\" 0 0 0;\n\tsetAttr \".cel[1].ep\" 1;\n\
             \tsetAttr \".cel[1].ec\" -type \"float3\" 1 1 1;\nconnectAttr \"shared.o\" \"{name}.uv\";\n"
        )
    };
    let body = "createNode place2dTexture -n \"shared\";\n\tsetAttr \".re\" -type \"float2\" 2 2;\n"
        .to_string()
        + &ramp("a")
        + &ramp("b")
        + "createNode layeredTexture -n \"both\";\n\tsetAttr \".cs[0].bm\" 4;\n\tsetAttr \".cs[1].bm\" 0;\n\
           connectAttr \"a.oc\" \"both.cs[0].c\";\nconnectAttr \"b.oc\" \"both.cs[1].c\";\n"
        + &surface("sum", "both.oc");
    let (_dir, shade) = import(&body);
    let text = std::fs::read_to_string(&shade).unwrap();
    assert_eq!(text.matches("= place2d(").count(), 1, "{text}");
    assert!(
        text.contains("let shared = place2d(repeatUV: vec2(2, 2))"),
        "{text}"
    );
    // v = 0.3 repeated twice is 0.6 for both ramps; Add sums them: 1.2.
    close(
        ci(&shade, "sum", &["uv=vec2(0.1, 0.3)"]),
        [1.2, 1.2, 1.2],
        "shared placement",
    );
}

#[test]
fn four_corner_ramp_blends_the_first_four_entries() {
    // Entries (sorted) 0, 1, 2, 4 at (u, v) = (0.5, 0.25) (NODES.md 2.1):
    // 0.375 x 0 + 0.375 x 1 + 0.125 x 2 + 0.125 x 4 = 1.125.
    let mut body = String::from(
        "createNode place2dTexture -n \"p\";\ncreateNode ramp -n \"corners\";\n\tsetAttr \".t\" 7;\n",
    );
    for (i, (pos, grey)) in [(0.75, 4), (0.0, 0), (0.5, 2), (0.25, 1)]
        .iter()
        .enumerate()
    {
        body += &format!(
            "\tsetAttr \".cel[{i}].ep\" {pos};\n\tsetAttr \".cel[{i}].ec\" -type \"float3\" {grey} {grey} {grey};\n"
        );
    }
    body += "connectAttr \"p.o\" \"corners.uv\";\n";
    body += &surface("four", "corners.oc");
    let (_dir, shade) = import(&body);
    close(
        ci(&shade, "four", &["uv=vec2(0.5, 0.25)"]),
        [1.125; 3],
        "four corner",
    );
}

#[test]
fn missing_textures_keep_their_path_and_image_call() {
    let dir = tempfile::tempdir().unwrap();
    let body = "createNode place2dTexture -n \"p\";\n\tsetAttr \".re\" -type \"float2\" 3 3;\n\
        createNode file -n \"paper\";\n\tsetAttr \".ftn\" -type \"string\" \"tex/paper.png\";\n\
        \tsetAttr \".dc\" -type \"float3\" 0.2 0.3 0.4;\n\
        connectAttr \"p.o\" \"paper.uv\";\ncreateNode file -n \"blank\";\n"
        .to_string()
        + &surface("looks", "paper.oc")
        + &surface("empty", "blank.oc");
    std::fs::create_dir_all(dir.path().join("scenes")).unwrap();
    std::fs::write(dir.path().join("scenes/s.ma"), format!("{HEAD}{body}")).unwrap();
    let o = run(
        dir.path(),
        &["import", "maya", "scenes/s.ma", "-o", "out/s.shade"],
    );
    let err = stderr(&o);
    assert!(o.status.success(), "{err}");
    assert!(
        err.contains("`paper` (file): texture `tex/paper.png` cannot be read")
            && err.contains("`blank` (file): texture `` cannot be read (no file name is set)"),
        "{err}"
    );
    let text = std::fs::read_to_string(dir.path().join("out/s.shade")).unwrap();
    for want in [
        "    string paper_path = \"tex/paper.png\",\n    color paper_color = rgb(0.2, 0.3, 0.4),",
        "    // `paper` stands in for the file texture it reads, which is not there; with it:\n    //   image(\"../scenes/tex/paper.png\", uv: place2d(repeatUV: vec2(3, 3)), defaultColor: rgb(0.2, 0.3, 0.4))\n    let paper = paper_color\n",
    ] {
        assert!(text.contains(want), "no\n{want}\nin\n{text}");
    }
    // The placement is only in the comment: no binding is left unused.
    let check = run(dir.path(), &["check", "out/s.shade"]);
    assert!(
        check.status.success() && stderr(&check).contains("0 errors, 0 warnings"),
        "{}",
        stderr(&check)
    );
    close(
        ci(&dir.path().join("out/s.shade"), "looks", &[]),
        [0.2, 0.3, 0.4],
        "stand-in",
    );
}

#[test]
fn big_networks_stay_shallow() {
    // 400 layers and 2,000 summed inputs: the written expressions stay within the language's
    // nesting limits, the shaders check and their pinned tests pass.
    let mut body = String::from("createNode layeredShader -n \"tall\";\n");
    for i in 0..400 {
        body += &format!(
            "\tsetAttr \".cs[{i}].c\" -type \"float3\" 0 0 1;\n\tsetAttr \".cs[{i}].t\" -type \"float3\" 0.5 0.5 0.5;\n"
        );
    }
    body += "createNode plusMinusAverage -n \"wide\";\n";
    for i in 0..2000 {
        body += &format!("\tsetAttr \".i3[{i}]\" -type \"float3\" 0.001 0 0;\n");
    }
    body += &surface("sum", "wide.o3");
    let (_dir, shade) = import(&body);
    close(ci(&shade, "tall", &[]), [0.0, 0.0, 1.0], "400 blue layers");
    close(ci(&shade, "sum", &[]), [2.0, 0.0, 0.0], "2000 x 0.001");
}

/// A scene of one statement of five million tokens (10 MB): read under an address-space cap of
/// 4x the file plus a fixed base, whatever the statement is.
#[test]
fn one_statement_of_millions_of_tokens_reads_in_a_small_multiple_of_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let ones = "1 ".repeat(5_000_000);
    let material =
        "createNode lambert -n \"m\";\n\tsetAttr \".c\" -type \"float3\" 0.5 0.25 0.125;\n";
    let cases = [
        // Geometry data: read on, nothing kept.
        (
            "mesh.ma",
            format!("createNode mesh -n \"g\";\n\tsetAttr \".vt[0:1666666]\" {ones}1;\n"),
            0,
            "imported 1 material: m",
        ),
        // A command the importer skips.
        (
            "skipped.ma",
            format!("polyFoo {ones};\n"),
            0,
            "imported 1 material: m",
        ),
        // On a node it converts: refused at its line.
        (
            "shading.ma",
            format!("\tsetAttr \".c\" -type \"float3\" {ones};\n"),
            1,
            "shading.ma:6:2\n",
        ),
        (
            "create.ma",
            format!("createNode mesh {ones};\n"),
            1,
            "this `createNode` has more than 256 words",
        ),
        (
            "connect.ma",
            format!("connectAttr {ones};\n"),
            1,
            "this `connectAttr` has more than 256 words",
        ),
    ];
    for (name, statement, code, message) in cases {
        let text = format!("{HEAD}{material}{statement}");
        std::fs::write(dir.path().join(name), &text).unwrap();
        let cap = 64 * (1 << 20) + 4 * text.len() as u64;
        let o = limits::run_capped_at(
            dir.path(),
            &["import", "maya", name, "-o", "out.shade"],
            cap,
        );
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(code), "{name}: {err}");
        assert!(
            err.contains(message),
            "{name}: expected `{message}` in\n{err}"
        );
    }
    let o = limits::run_capped(dir.path(), &["import", "maya", "shading.ma"]);
    assert!(
        stderr(&o)
            .contains("error[M0001]: this `setAttr` on a lambert node has more than 65536 values"),
        "{}",
        stderr(&o)
    );
}

/// A mesh of a million vertices as Maya writes it (166 to a `setAttr` range, 13 MB): geometry
/// is read on, never kept, so the import stays within 4x the file plus a fixed base.
#[test]
fn a_million_vertex_mesh_is_read_without_keeping_it() {
    let dir = tempfile::tempdir().unwrap();
    let mut text = format!("{HEAD}createNode lambert -n \"m\";\ncreateNode mesh -n \"g\";\n");
    let vertex = "0.5 -0.5 0.5";
    for a in (0..1_000_000).step_by(166) {
        let b = (a + 165).min(999_999);
        let values = vec![vertex; b - a + 1].join(" ");
        text += &format!("\tsetAttr -s {} \".vt[{a}:{b}]\" {values};\n", b - a + 1);
    }
    std::fs::write(dir.path().join("mesh.ma"), &text).unwrap();
    let cap = 64 * (1 << 20) + 4 * text.len() as u64;
    let o = limits::run_capped_at(
        dir.path(),
        &["import", "maya", "mesh.ma", "-o", "out.shade"],
        cap,
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(stderr(&o), "imported 1 material: m\n");
}

/// Attributes the importer does not convert: ten are named, the rest counted.
#[test]
fn unconverted_attributes_are_named_up_to_ten() {
    let mut body = String::from("createNode lambert -n \"m\";\n");
    for i in 0..12 {
        body += &format!("\tsetAttr \".zz[{i}]\" 1;\n");
    }
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("scene.ma"), format!("{HEAD}{body}")).unwrap();
    let o = limits::run_capped(dir.path(), &["import", "maya", "scene.ma"]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(
        err.contains(
            "warning[M0100]: `m` (lambert): attributes `zz[0]`, `zz[10]`, `zz[11]`, `zz[1]`, `zz[2]`, \
             `zz[3]`, `zz[4]`, `zz[5]`, `zz[6]`, `zz[7]` and 2 more are not converted; ignored"
        ),
        "{err}"
    );
}

/// Names that sanitise alike stay apart: shaders, bindings and stand-in parameters each get
/// a suffix instead of one silently taking the other's place.
#[test]
fn names_that_sanitise_alike_get_suffixes() {
    let body = "createNode checker -n \"t:x\";\ncreateNode checker -n \"t_x\";\n\
        createNode blendColors -n \"b\";\nconnectAttr \"t:x.oc\" \"b.c1\";\nconnectAttr \"t_x.oc\" \"b.c2\";\n\
        createNode lambert -n \"a:b\";\nconnectAttr \"b.op\" \"a:b.c\";\ncreateNode lambert -n \"a_b\";\n\
        createNode mystery -n \"q:q\";\ncreateNode mystery -n \"q_q\";\ncreateNode blendColors -n \"b2\";\n\
        connectAttr \"q:q.oc\" \"b2.c1\";\nconnectAttr \"q_q.oc\" \"b2.c2\";\nconnectAttr \"b2.op\" \"a_b.c\";\n";
    let (_dir, shade) = import(body);
    let text = std::fs::read_to_string(&shade).unwrap();
    for line in [
        "shader a_b() {",
        "    let t_x = lerp(",
        "    let t_x_2 = lerp(",
        "    let b = lerp(t_x, t_x_2, 0.5)",
        "shader a_b_(",
        "    color q_q = rgb(0.5, 0.5, 0.5),",
        "    color q_q_2 = rgb(0.5, 0.5, 0.5),",
        "    let b2 = lerp(q_q_2, q_q, 0.5)",
    ] {
        assert!(
            text.lines().any(|l| l.starts_with(line)),
            "no `{line}` in\n{text}"
        );
    }
}

/// Node names are data: a name that would end the doc comment and write its own `import` and
/// shader is written as one escaped comment line and an identifier; the terminal sees it on
/// one line with its control characters escaped.
#[test]
fn a_node_name_never_becomes_code_or_terminal_control() {
    let attack = r#"x`\nimport \"evil_lib.shade\"\nshader injected() {\n    out color Ci = rgb(1, 0, 0)\n}\n/// `"#;
    let body = format!(
        "createNode lambert -n \"{attack}\";\n\tsetAttr \".c\" -type \"float3\" 0.5 0.25 0.125;\n\
         createNode lambert -n \"evil\u{202e}\u{1b}[31m\";\n"
    );
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("evil_lib.shade"),
        "shader injected_lib() { out color Ci = rgb(1, 0, 0) }\n",
    )
    .unwrap();
    std::fs::write(dir.path().join("scene.ma"), format!("{HEAD}{body}")).unwrap();
    let o = limits::run_capped(
        dir.path(),
        &["import", "maya", "scene.ma", "-o", "out.shade"],
    );
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(0), "{err}");
    let text = std::fs::read_to_string(dir.path().join("out.shade")).unwrap();
    let shaders: Vec<&str> = text.lines().filter(|l| l.starts_with("shader ")).collect();
    assert_eq!(
        shaders,
        [
            "shader x__import__evil_lib_shade__shader_injected_________out_color_Ci___rgb_1__0__0_________() {",
            "shader evil___31m() {",
        ]
    );
    assert!(
        !text.lines().any(|l| l.trim_start().starts_with("import")),
        "{text}"
    );
    assert!(
        !text
            .lines()
            .any(|l| l.contains("shader injected") && !l.starts_with("///")),
        "{text}"
    );
    assert!(
        !text.chars().any(|c| c == '\u{202e}' || c == '\u{1b}'),
        "raw control characters in\n{text}"
    );
    assert!(text.starts_with(
        "/// `x`\\nimport \"evil_lib.shade\"\\nshader injected() {\\n    out color Ci = rgb(1, 0, 0)\\n}\\n/// `` (lambert)"
    ), "{text}");
    assert!(
        text.contains("/// `evil\\u{202e}\\u{1b}[31m` (lambert)"),
        "{text}"
    );
    let check = limits::run_capped(dir.path(), &["check", "out.shade"]);
    assert!(check.status.success(), "{}", stderr(&check));
    let test = limits::run_capped(dir.path(), &["test", "out.shade"]);
    assert!(test.status.success(), "{}", stderr(&test));
    // One line, every control character written out.
    assert_eq!(
        err,
        "imported 2 materials: x`\\nimport \"evil_lib.shade\"\\nshader injected() {\\n    out color Ci = rgb(1, 0, 0)\\n}\\n/// `, evil\\u{202e}\\u{1b}[31m\n"
    );
    // The same names in a warning and an error.
    let o = limits::run_capped(
        dir.path(),
        &["import", "maya", "scene.ma", "--material", "a\u{202e}\nb"],
    );
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("the scene has no material `a\\u{202e}\\nb`"),
        "{err}"
    );
    assert!(
        !err.contains('\u{202e}') && !err.contains('\u{1b}'),
        "{err}"
    ); // A quoted line of the scene is shown, never obeyed.
    let bad = format!("{HEAD}{body}connectAttr \"ghost\u{202e}\u{1b}[2J.oc\" \"evil.c\";\n");
    std::fs::write(dir.path().join("bad.ma"), bad).unwrap();
    let o = limits::run_capped(dir.path(), &["import", "maya", "bad.ma"]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("`connectAttr` names `ghost\\u{202e}\\u{1b}[2J`, a node never created"),
        "{err}"
    );
    assert!(err.contains("connectAttr \"ghost????[2J.oc\""), "{err}");
    assert!(
        !err.contains('\u{202e}') && !err.contains('\u{1b}'),
        "{err}"
    );
}

/// `-inf`, `inf` and `nan` are values (not flags): each is a warning naming the node and the
/// attribute, and reads as 0; large finite values are float literals that read back.
#[test]
fn non_finite_and_huge_numbers_are_values() {
    let dir = tempfile::tempdir().unwrap();
    let body = "createNode surfaceShader -n \"minus\";\n\tsetAttr \".oc\" -type \"float3\" -inf 0.2 0.1;\n\
        createNode surfaceShader -n \"odd\";\n\tsetAttr \".oc\" -type \"float3\" 0.3 nan inf;\n\
        createNode surfaceShader -n \"big\";\n\tsetAttr \".oc\" -type \"float3\" 3.4e38 -1.5e20 1e-3;\n\
        createNode surfaceShader -n \"over\";\n\tsetAttr \".oc\" -type \"float3\" 0.5 1e39 0.5;\n";
    std::fs::write(dir.path().join("scene.ma"), format!("{HEAD}{body}")).unwrap();
    let o = limits::run_capped(
        dir.path(),
        &["import", "maya", "scene.ma", "-o", "out.shade"],
    );
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(0), "{err}");
    for (line, message) in [
        (5, "warning[M0100]: `minus.outColor`: `-inf` is not a finite number; 0 is used in its place"),
        (7, "warning[M0100]: `odd.outColor`: `nan` (and 1 more value) is not a finite number; 0 is used in its place"),
        (11, "warning[M0100]: `over.outColor`: `1e39` is not a finite number; 0 is used in its place"),
    ] {
        assert!(err.contains(&format!("{message}\n --> scene.ma:{line}:2")), "{message}\n{err}");
    }
    assert_eq!(err.matches("warning[").count(), 3, "{err}");
    let text = std::fs::read_to_string(dir.path().join("out.shade")).unwrap();
    assert!(text.contains("out color Ci = rgb(0, 0.2, 0.1)"), "{text}");
    assert!(text.contains("out color Ci = rgb(0.3, 0, 0)"), "{text}");
    assert!(
        text.contains("out color Ci = rgb(3.4e38, -1.5e20, 0.001)"),
        "{text}"
    );
    assert!(
        text.contains("expect big.Ci == rgb(3.4e38, -1.5e20, 0.001)"),
        "{text}"
    );
    let check = limits::run_capped(dir.path(), &["check", "out.shade"]);
    assert!(check.status.success(), "{}", stderr(&check));
    let shade = dir.path().join("out.shade");
    assert_eq!(ci(&shade, "big", &[]), [3.4e38, -1.5e20, 0.001]);
    assert_eq!(ci(&shade, "minus", &[]), [0.0, 0.2, 0.1]);
    // `--strict` refuses them.
    let o = limits::run_capped(dir.path(), &["import", "maya", "scene.ma", "--strict"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
}

/// An output that cannot be replaced is a usage error (exit 2), found before any work, as
/// `render` does; so is an output that is the scene itself, by any name.
#[test]
fn outputs_that_cannot_be_replaced_or_are_the_scene_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let scene = format!("{HEAD}createNode lambert -n \"m\";\n");
    std::fs::write(d.join("scene.ma"), &scene).unwrap();
    std::fs::write(d.join("victim.txt"), "precious").unwrap();
    std::os::unix::fs::symlink(d.join("victim.txt"), d.join("link.shade")).unwrap();
    let fifo = std::ffi::CString::new(d.join("fifo.shade").to_str().unwrap()).unwrap();
    assert_eq!(unsafe { libc::mkfifo(fifo.as_ptr(), 0o644) }, 0);
    std::fs::write(d.join("ro.shade"), "keep me").unwrap();
    let mut perm = std::fs::metadata(d.join("ro.shade")).unwrap().permissions();
    perm.set_readonly(true);
    std::fs::set_permissions(d.join("ro.shade"), perm).unwrap();
    std::fs::hard_link(d.join("scene.ma"), d.join("hard.shade")).unwrap();
    std::fs::create_dir(d.join("dir")).unwrap();
    std::fs::write(d.join("dir/m.shade"), "keep me too").unwrap();
    let mut perm = std::fs::metadata(d.join("dir/m.shade"))
        .unwrap()
        .permissions();
    perm.set_readonly(true);
    std::fs::set_permissions(d.join("dir/m.shade"), perm).unwrap();
    let cases = [
        (
            "link.shade",
            "`link.shade` is not a regular file (it is a symbolic link)",
        ),
        (
            "/dev/null",
            "`/dev/null` is not a regular file (it is a device)",
        ),
        (
            "fifo.shade",
            "`fifo.shade` is not a regular file (it is a pipe)",
        ),
        ("ro.shade", "`ro.shade` is read-only; it is not replaced"),
        (
            "scene.ma",
            "`scene.ma` is also an input of this command (`scene.ma`); it is not replaced",
        ),
        (
            "./scene.ma",
            "`./scene.ma` is also an input of this command (`scene.ma`); it is not replaced",
        ),
        (
            "hard.shade",
            "`hard.shade` is also an input of this command (`scene.ma`); it is not replaced",
        ),
        ("dir/", "`dir/m.shade` is read-only; it is not replaced"),
    ];
    for (out, message) in cases {
        let o = limits::run_capped(d, &["import", "maya", "scene.ma", "-o", out]);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{out}: {err}");
        assert!(
            err.contains(message),
            "{out}: expected `{message}` in\n{err}"
        );
    }
    assert_eq!(
        std::fs::read_to_string(d.join("victim.txt")).unwrap(),
        "precious"
    );
    assert_eq!(
        std::fs::read_to_string(d.join("ro.shade")).unwrap(),
        "keep me"
    );
    assert_eq!(std::fs::read_to_string(d.join("scene.ma")).unwrap(), scene);
    assert_eq!(
        std::fs::read_to_string(d.join("dir/m.shade")).unwrap(),
        "keep me too"
    );
    let mut names: Vec<String> = std::fs::read_dir(d)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            "dir",
            "fifo.shade",
            "hard.shade",
            "link.shade",
            "ro.shade",
            "scene.ma",
            "victim.txt"
        ]
    );
}
