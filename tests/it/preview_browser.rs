//! The preview page in real headless Chromium, driven by playwright-core
//! (`tests/browser/preview.mjs`): an edit on disk, a syntax error, a slider and the node
//! picker, each seen in the image's pixels: the edited colour appears, the slider darkens the
//! image and moves the tone boundary. Where Chromium, node or the npm package are missing it
//! skips visibly, and fails under CI (`support::skip`; `.ci/run` installs them).
//! `SHADETREE_SCREENSHOT=PATH.png` keeps the page's screenshot.

use crate::support::preview;

use std::path::Path;
use std::process::Command;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn missing() -> Option<String> {
    let chromium = std::env::var("CHROMIUM").unwrap_or_else(|_| "/usr/bin/chromium".into());
    if !Path::new(&chromium).exists() {
        return Some(format!("{chromium} is not installed"));
    }
    if Command::new("node").arg("--version").output().is_err() {
        return Some("node is not installed".into());
    }
    let pkg = Path::new(ROOT).join("tests/browser/node_modules/playwright-core");
    if !pkg.is_dir() {
        return Some("playwright-core is not installed (npm ci in tests/browser)".into());
    }
    None
}

#[test]
fn the_page_follows_edits_errors_sliders_and_the_node_picker() {
    if let Some(why) = missing() {
        crate::support::skip::cannot_run(&why);
        return;
    }
    let p = preview::Preview::start(preview::LOOK);
    let mut cmd = Command::new("node");
    cmd.arg(Path::new(ROOT).join("tests/browser/preview.mjs"))
        .arg(&p.url)
        .arg(p.file("look.shade"));
    if let Ok(shot) = std::env::var("SHADETREE_SCREENSHOT") {
        cmd.arg(shot);
    }
    let out = cmd.output().expect("node runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    println!("{stdout}");
    assert!(
        out.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stdout.contains("browser: all checks passed"));
}
