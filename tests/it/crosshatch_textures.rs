//! The tiny stroke texture the tests of `graphs/crosshatch_layers.shade` read, and those tests.
//!
//! `graphs/textures/strokes_test.png` is a 4x4 grey+alpha PNG: black everywhere, with the
//! alpha pattern [`ALPHA`] (two horizontal strokes of known, uneven alpha). This test
//! (re)creates it when it is missing or differs, deterministically, so the committed file can
//! always be regenerated from here; then it runs the graph's `test` blocks.

use shadetree::graph::{test, Library};
use shadetree::io::{write_png8, PngLayout};
use std::path::{Path, PathBuf};

const SIZE: u32 = 4;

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

#[test]
fn stroke_texture_has_the_known_alpha_pattern() {
    let dir = graphs().join("textures");
    std::fs::create_dir_all(&dir).expect("create graphs/textures");
    let path = dir.join("strokes_test.png");
    if !is_strokes(&path) {
        write_png8(&path, SIZE, SIZE, PngLayout::GrayAlpha, &bytes()).expect("write strokes");
        eprintln!("wrote {}", path.display());
    }
    assert!(is_strokes(&path), "{}", path.display());
}

#[test]
fn crosshatch_layers_tests_pass() {
    // The texture must exist before the graph builds; creating it is idempotent.
    stroke_texture_has_the_known_alpha_pattern();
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
