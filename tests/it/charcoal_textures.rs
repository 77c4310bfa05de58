//! The flat tone images the tests of `graphs/charcoal_ramp.shade` read, and those tests.
//!
//! `graphs/textures/tone_{k}.png` are 4x4 grey PNGs with the 8-bit code [`CODES`]`[k]`; this
//! test checks the committed files against that definition and fails on a missing or different
//! one, naming the command that rewrites them from here ([`REGENERATE`]: the suite's bless
//! switch; a plain `cargo test` never writes into the tree). Then it runs the graph's `test`
//! blocks.

use crate::support::golden::bless;
use shadetree::graph::{test, Library};
use shadetree::io::{write_png8, PngLayout};
use std::path::{Path, PathBuf};

/// Grey code of tone k: 32 k, the last one 255 (paper white). The `.shade` file's tests
/// expect their sRGB decodes.
const CODES: [u8; 9] = [0, 32, 64, 96, 128, 160, 192, 224, 255];
const SIZE: u32 = 4;

/// What rewrites the tones from [`CODES`].
const REGENERATE: &str = "SHADETREE_BLESS=1 cargo test --test it charcoal_textures";

fn graphs() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("graphs")
}

/// Whether `path` is a SIZE x SIZE image whose every sample is `code`.
fn is_flat(path: &Path, code: u8) -> bool {
    match image::open(path) {
        Ok(img) => {
            let img = img.into_luma8();
            img.dimensions() == (SIZE, SIZE) && img.pixels().all(|p| p.0 == [code])
        }
        Err(_) => false,
    }
}

/// Checks the tones in `dir` (rewriting them first when `write`): `Err` names every tone
/// that is missing or differs, and the command that regenerates them.
fn check_tones(dir: &Path, write: bool) -> Result<(), String> {
    let mut stale = Vec::new();
    for (k, &code) in CODES.iter().enumerate() {
        let path = dir.join(format!("tone_{k}.png"));
        if write && !is_flat(&path, code) {
            std::fs::create_dir_all(dir).expect("create the textures folder");
            let bytes = vec![code; (SIZE * SIZE) as usize];
            write_png8(&path, SIZE, SIZE, PngLayout::Gray, &bytes).expect("write tone");
            eprintln!("wrote {}", path.display());
        }
        if !is_flat(&path, code) {
            stale.push(format!(
                "{} is not a flat {SIZE}x{SIZE} grey {code}",
                path.display()
            ));
        }
    }
    if stale.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "{}\nregenerate with `{REGENERATE}`",
            stale.join("\n")
        ))
    }
}

#[test]
fn tone_textures_are_flat_greys() {
    if let Err(e) = check_tones(&graphs().join("textures"), bless()) {
        panic!("{e}");
    }
}

/// A stale tone fails the check, naming the command, and the check leaves the file as it was
/// (on a copy of the committed tones in a temporary folder).
#[test]
fn a_stale_tone_fails_without_being_rewritten() {
    let dir = tempfile::tempdir().unwrap();
    for k in 0..CODES.len() {
        let name = format!("tone_{k}.png");
        std::fs::copy(
            graphs().join("textures").join(&name),
            dir.path().join(&name),
        )
        .unwrap();
    }
    assert_eq!(check_tones(dir.path(), false), Ok(()));
    let stale = dir.path().join("tone_3.png");
    write_png8(&stale, SIZE, SIZE, PngLayout::Gray, &[97; 16]).unwrap();
    let before = std::fs::read(&stale).unwrap();
    let e = check_tones(dir.path(), false).unwrap_err();
    assert!(e.contains("tone_3.png") && e.contains(REGENERATE), "{e}");
    assert!(!e.contains("tone_2.png"), "{e}");
    assert_eq!(
        std::fs::read(&stale).unwrap(),
        before,
        "the check rewrote the file"
    );
}

#[test]
fn charcoal_ramp_tests_pass() {
    let mut lib = Library::default();
    let (file, diags) = lib.load(&graphs().join("charcoal_ramp.shade"));
    assert!(!diags.has_errors(), "{diags:?}");
    let file = file.expect("parsed");
    let results = test::run_file(&lib, file);
    assert_eq!(results.len(), 6);
    for r in results {
        let o = r.unwrap_or_else(|d| panic!("does not build: {d:?}"));
        assert!(o.failures.is_empty(), "{}: {:?}", o.name, o.failures);
    }
}
