//! The harbour example (`examples/harbour/`) through the real CLI: two frames at a small size
//! with every layer in an EXR. The sun moves between noon and sunset, the beauty is equation
//! (1) of its own layers, and the water's reflection carries shade: water in full direct sun
//! whose sunlit fraction is below 1 because what it mirrors is in shadow.

use std::path::Path;
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_shadetree");
const ROOT: &str = env!("CARGO_MANIFEST_DIR");
/// The sea is the fourth object of the recipe.
const SEA: f32 = 3.0;

struct Frame {
    channels: Vec<(String, Vec<f32>)>,
}

impl Frame {
    fn get(&self, name: &str) -> &[f32] {
        let names: Vec<&str> = self.channels.iter().map(|c| c.0.as_str()).collect();
        &self
            .channels
            .iter()
            .find(|c| c.0 == name)
            .unwrap_or_else(|| panic!("no channel {name} among {names:?}"))
            .1
    }
}

/// Renders frame `n` of the example at 80 x 50, one sample, to an EXR with the object ids and
/// the direct luminance.
fn frame(dir: &Path, n: u32) -> Frame {
    let exr = dir.join(format!("h{n}.exr"));
    let frames = format!("{n}..{n}");
    let pattern = dir.join("h####.exr");
    let o = Command::new(BIN)
        .current_dir(ROOT)
        .args([
            "render",
            "examples/harbour/harbour.toml",
            "--frames",
            &frames,
            "--exr",
            pattern.to_str().unwrap(),
            "--aov",
            "objectid,luminance",
            "--width",
            "80",
            "--height",
            "50",
            "--spp",
            "1",
            "--quiet",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let written = dir.join(format!("h{n:04}.exr"));
    std::fs::rename(&written, &exr).unwrap();
    let img = exr::prelude::read_all_flat_layers_from_file(&exr).unwrap();
    let channels = img.layer_data[0]
        .channel_data
        .list
        .iter()
        .map(|c| (c.name.to_string(), c.sample_data.values_as_f32().collect()))
        .collect();
    Frame { channels }
}

#[test]
fn the_sun_moves_and_the_layers_recombine_to_the_beauty() {
    let dir = tempfile::tempdir().unwrap();
    let noon = frame(dir.path(), 0);
    let sunset = frame(dir.path(), 47);
    // F: 1 at frame 0 (t = 0), 0 at frame 47 (t = 47 / 23.5 = 2 s = the duration).
    assert!(noon.get("daytime.Y").iter().all(|&f| f == 1.0));
    assert!(sunset.get("daytime.Y").iter().all(|&f| f == 0.0));
    let mean = |v: &[f32]| v.iter().sum::<f32>() / v.len() as f32;
    let (s0, s1) = (mean(noon.get("sunlight.Y")), mean(sunset.get("sunlight.Y")));
    assert!(s0 > s1 + 0.3, "sunlight at noon {s0}, at sunset {s1}");
    // Ci = P(S, F) of the T layers at every pixel (one sample each).
    for f in [&noon, &sunset] {
        let (s, t) = (f.get("sunlight.Y"), f.get("daytime.Y"));
        for (k, c) in ["R", "G", "B"].iter().enumerate() {
            let ci = f.get(c);
            let layer = |n: &str| f.get(&format!("{n}.{c}")).to_vec();
            let (t00, t01, t10, t11) = (layer("T00"), layer("T01"), layer("T10"), layer("T11"));
            for i in 0..ci.len() {
                let p = t00[i] * (1.0 - s[i]) * (1.0 - t[i])
                    + t01[i] * (1.0 - s[i]) * t[i]
                    + t10[i] * s[i] * (1.0 - t[i])
                    + t11[i] * s[i] * t[i];
                assert!(
                    (ci[i] - p).abs() < 1e-5,
                    "pixel {i} channel {k}: {} vs {p}",
                    ci[i]
                );
            }
        }
    }
}

/// Water in full direct sun (its own `luminance` at least 1, so its own S is 1) has
/// sunlight = lerp(1, S_reflected, w) with w <= 1; below 0.9 means the reflected point's S is
/// below 1: a shadow seen in the water.
#[test]
fn the_water_reflects_shadows() {
    let dir = tempfile::tempdir().unwrap();
    let noon = frame(dir.path(), 0);
    let (id, lum, s) = (
        noon.get("objectid.id"),
        noon.get("luminance.Y"),
        noon.get("sunlight.Y"),
    );
    let water_in_sun: Vec<usize> = (0..id.len())
        .filter(|&i| id[i] == SEA && lum[i] >= 1.0)
        .collect();
    assert!(
        water_in_sun.len() > 200,
        "{} sunlit water pixels",
        water_in_sun.len()
    );
    let shaded_reflections = water_in_sun.iter().filter(|&&i| s[i] < 0.9).count();
    assert!(
        shaded_reflections > 20,
        "{shaded_reflections} sunlit water pixels mirror a shadow"
    );
    // And the reflection is not all shade: sunlit points are mirrored too.
    assert!(water_in_sun.iter().any(|&i| s[i] > 0.99));
}
