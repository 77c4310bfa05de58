//! The glTF binaries shadetree writes (`gen flower`, every style) pass the Khronos glTF
//! validator (`tests/validator/validate.mjs`, the official validator from npm): no error, no
//! warning, and no info but the unused texture coordinates (the glTF materials name no texture;
//! the graphs read `uv` and `uv1`). Where node or the npm package are missing it skips
//! visibly, and fails under CI (`support::skip`; `.ci/run` installs them).

use std::path::Path;
use std::process::Command;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");
const BIN: &str = env!("CARGO_BIN_EXE_shadetree");

fn missing() -> Option<String> {
    if Command::new("node").arg("--version").output().is_err() {
        return Some("node is not installed".into());
    }
    let pkg = Path::new(ROOT).join("tests/validator/node_modules/gltf-validator");
    if !pkg.is_dir() {
        return Some("gltf-validator is not installed (npm ci in tests/validator)".into());
    }
    None
}

#[test]
fn every_flower_style_passes_the_khronos_validator() {
    if let Some(why) = missing() {
        crate::support::skip::cannot_run(&why);
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let styles = ["canna", "iris", "jimson", "poppy", "plain"];
    let files: Vec<_> = styles
        .iter()
        .map(|style| {
            let file = dir.path().join(format!("{style}.glb"));
            let out = Command::new(BIN)
                .args(["gen", "flower", "--style", style, "--resolution", "8", "-o"])
                .arg(&file)
                .output()
                .unwrap();
            assert!(
                out.status.success(),
                "{}",
                String::from_utf8_lossy(&out.stderr)
            );
            file
        })
        .collect();
    let out = Command::new("node")
        .arg(Path::new(ROOT).join("tests/validator/validate.mjs"))
        .args(&files)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "validator failed:\n{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let reports: Vec<serde_json::Value> = stdout
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(reports.len(), styles.len(), "{stdout}");
    for r in &reports {
        assert_eq!(
            (r["errors"].as_u64(), r["warnings"].as_u64()),
            (Some(0), Some(0)),
            "{r}"
        );
        for m in r["messages"].as_array().unwrap() {
            let m = m.as_str().unwrap();
            assert!(
                m.starts_with("UNUSED_OBJECT ") && m.contains("/attributes/TEXCOORD_"),
                "unexpected validator message in {}: {m}",
                r["file"]
            );
        }
    }
}
