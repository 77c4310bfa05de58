//! The flat tone images the tests of `graphs/charcoal_ramp.shade` read, and those tests.
//!
//! `graphs/textures/tone_{k}.png` are 4x4 grey PNGs with the 8-bit code [`CODES`]`[k]`; this
//! test (re)creates any that are missing or differ, deterministically, so the committed files
//! can always be regenerated from here. Then it runs the graph's `test` blocks.

use shadetree::graph::{test, Library};
use shadetree::io::{write_png8, PngLayout};
use std::path::{Path, PathBuf};

/// Grey code of tone k: 32 k, the last one 255 (paper white). The `.shade` file's tests
/// expect their sRGB decodes.
const CODES: [u8; 9] = [0, 32, 64, 96, 128, 160, 192, 224, 255];
const SIZE: u32 = 4;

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

#[test]
fn tone_textures_are_flat_greys() {
    let dir = graphs().join("textures");
    std::fs::create_dir_all(&dir).expect("create graphs/textures");
    for (k, &code) in CODES.iter().enumerate() {
        let path = dir.join(format!("tone_{k}.png"));
        if !is_flat(&path, code) {
            let bytes = vec![code; (SIZE * SIZE) as usize];
            write_png8(&path, SIZE, SIZE, PngLayout::Gray, &bytes).expect("write tone");
            eprintln!("wrote {}", path.display());
        }
        assert!(is_flat(&path, code), "{}", path.display());
    }
}

#[test]
fn charcoal_ramp_tests_pass() {
    // The tones must exist before the graph builds; creating them is idempotent.
    tone_textures_are_flat_greys();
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
