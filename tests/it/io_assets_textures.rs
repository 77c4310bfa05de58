//! Loads the real tonal-art-map textures from `../shared/assets` (skipped when absent).

use std::path::{Path, PathBuf};

use glam::Vec4;
use shadetree::texture::{ColorSpace, TextureCache};

fn assets() -> Option<PathBuf> {
    crate::support::skip::shared_assets()
}

/// The six tones of a TAM set, lightest first (per SOURCES.md).
fn tam(root: &Path, set: &str, ext: &str) -> Vec<PathBuf> {
    (0..6)
        .map(|i| root.join("npr").join(set).join(format!("hatch{i}.{ext}")))
        .collect()
}

#[test]
fn tonal_art_maps_load_once_and_darken_in_order() {
    let Some(root) = assets() else { return };
    let cache = TextureCache::new();
    let sets = [
        ("tam-nkihrk-pencil", "jpg", true),
        ("tam-vibber-crosshatch-webgl", "png", true),
        // Grey + alpha PNGs: only the decoding path is checked.
        ("tam-nkihrk-comic", "png", false),
    ];
    for (set, ext, ordered) in sets {
        let means: Vec<f32> = tam(&root, set, ext)
            .iter()
            .map(|path| {
                let t = cache
                    .get(path, ColorSpace::Auto)
                    .unwrap_or_else(|e| panic!("{e}"));
                assert_eq!((t.width(), t.height(), t.mip_count()), (256, 256, 9));
                // The 1x1 level is the image mean; luminance of the linear colour.
                let m: Vec4 = t.texel(8, 0, 0).unwrap();
                assert!(m.cmpge(Vec4::ZERO).all() && m.cmple(Vec4::ONE).all(), "{m}");
                0.3 * m.x + 0.59 * m.y + 0.11 * m.z
            })
            .collect();
        if ordered {
            assert!(means.windows(2).all(|w| w[0] > w[1]), "{set}: {means:?}");
        }
    }
    assert_eq!(cache.loads(), 18);
    let again = cache.get(&tam(&root, "tam-nkihrk-pencil", "jpg")[0], ColorSpace::Auto);
    assert!(again.is_ok());
    assert_eq!(cache.loads(), 18);
}
