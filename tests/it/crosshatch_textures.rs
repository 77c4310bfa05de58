//! The tiny stroke texture the tests of `graphs/crosshatch_layers.shade` read, and those tests.
//!
//! `graphs/textures/strokes_test.png` is a 4x4 grey+alpha PNG: black everywhere, with the
//! alpha pattern [`ALPHA`] (two horizontal strokes of known, uneven alpha). This test checks
//! the committed file against that definition and fails when it is missing or differs, naming
//! the command that rewrites it from here ([`REGENERATE`]: the suite's bless switch; a plain
//! `cargo test` never writes into the tree); then it runs the graph's `test` blocks.

use crate::support::golden::bless;
use shadetree::graph::{test, Library};
use shadetree::io::{write_png8, PngLayout};
use std::path::{Path, PathBuf};

const SIZE: u32 = 4;

/// What rewrites the texture from [`ALPHA`].
const REGENERATE: &str = "SHADETREE_BLESS=1 cargo test --test it crosshatch_textures";

/// Alpha bytes, row 0 (the TOP row, Maya v in [0.75, 1]) first: a stroke fading from 1.0 to
/// 0.4 along u, an empty row, a faint stroke of 0.2, an empty row. Multiples of 51, so every
/// alpha is an exact tenth (0.2, 0.4, 0.6, 0.8, 1).
const ALPHA: [[u8; 4]; 4] = [
    [255, 204, 153, 102],
    [0, 0, 0, 0],
    [51, 51, 51, 51],
    [0, 0, 0, 0],
];

fn graphs() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("graphs")
}

/// The grey+alpha bytes of the texture, row-major from the top.
fn bytes() -> Vec<u8> {
    ALPHA.iter().flatten().flat_map(|&a| [0, a]).collect()
}

/// Whether `path` holds exactly the stroke texture.
fn is_strokes(path: &Path) -> bool {
    match image::open(path) {
        Ok(img) => {
            let img = img.into_luma_alpha8();
            img.dimensions() == (SIZE, SIZE) && img.into_raw() == bytes()
        }
        Err(_) => false,
    }
}

/// Checks the texture at `path` (rewriting it first when `write`): `Err` says it is missing or
/// differs and names the command that regenerates it.
fn check_strokes(path: &Path, write: bool) -> Result<(), String> {
    if write && !is_strokes(path) {
        std::fs::create_dir_all(path.parent().unwrap()).expect("create the textures folder");
        write_png8(path, SIZE, SIZE, PngLayout::GrayAlpha, &bytes()).expect("write strokes");
        eprintln!("wrote {}", path.display());
    }
    if is_strokes(path) {
        Ok(())
    } else {
        Err(format!(
            "{} is missing or not the stroke pattern; regenerate with `{REGENERATE}`",
            path.display()
        ))
    }
}

#[test]
fn stroke_texture_has_the_known_alpha_pattern() {
    let path = graphs().join("textures/strokes_test.png");
    if let Err(e) = check_strokes(&path, bless()) {
        panic!("{e}");
    }
}

/// A stale texture fails the check, naming the command, and the check leaves the file as it
/// was (on a copy of the committed texture in a temporary folder).
#[test]
fn a_stale_stroke_texture_fails_without_being_rewritten() {
    let dir = tempfile::tempdir().unwrap();
    let copy = dir.path().join("strokes_test.png");
    std::fs::copy(graphs().join("textures/strokes_test.png"), &copy).unwrap();
    assert_eq!(check_strokes(&copy, false), Ok(()));
    let mut stale = bytes();
    stale[1] = 250;
    write_png8(&copy, SIZE, SIZE, PngLayout::GrayAlpha, &stale).unwrap();
    let before = std::fs::read(&copy).unwrap();
    let e = check_strokes(&copy, false).unwrap_err();
    assert!(e.contains(REGENERATE), "{e}");
    assert_eq!(
        std::fs::read(&copy).unwrap(),
        before,
        "the check rewrote the file"
    );
}

#[test]
fn crosshatch_layers_tests_pass() {
    let mut lib = Library::default();
    let (file, diags) = lib.load(&graphs().join("crosshatch_layers.shade"));
    assert!(!diags.has_errors(), "{diags:?}");
    let file = file.expect("parsed");
    let results = test::run_file(&lib, file);
    assert!(results.len() >= 8, "{} test blocks", results.len());
    for r in results {
        let o = r.unwrap_or_else(|d| panic!("does not build: {d:?}"));
        assert!(o.failures.is_empty(), "{}: {:?}", o.name, o.failures);
    }
}
