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
    // The PNG beside the EXR: a sequence's outputs share the folder of its manifest.
    let png = dir.join("h####.png");
    let o = Command::new(BIN)
        .current_dir(ROOT)
        .args([
            "render",
            "examples/harbour/harbour.toml",
            "--frames",
            &frames,
            "-o",
            png.to_str().unwrap(),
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
    assert!(s0 > s1 + 0.15, "sunlight at noon {s0}, at sunset {s1}");
    // The shadows move, not only the light dims: noon has short shadows, and pixels in full
    // sun at noon lie in the long shadows of sunset.
    let (a, b) = (noon.get("sunlight.Y"), sunset.get("sunlight.Y"));
    let count = |f: &dyn Fn(f32, f32) -> bool| (0..a.len()).filter(|&i| f(a[i], b[i])).count();
    let short = count(&|x, _| x < 0.05);
    let lengthened = count(&|x, y| x > 0.95 && y < 0.05);
    assert!(short > 50, "{short} pixels in shadow at noon");
    assert!(lengthened > 300, "{lengthened} pixels fall into shadow");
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

/// Sunlight (S) at the centre pixel of a flat mirror water (`mirror = 1`, no Fresnel, so its
/// S is the reflected point's), seen from (0, 1, 4) looking at the origin. The centre ray
/// hits the water at the origin, direction (0, -1, -4): it reflects along (0, 1, -4) to the
/// wall (z = -2) at (0, 0.5, -2). The sun travels along (0, -0.2, -1); a boat (box x in
/// [-0.2, 0.2], y in [0.4, 0.8], z in [-1.2, -0.8]) shades the wall points (0, y, -2) whose
/// ray to the sun, y + 0.2 s at z = -2 + s, passes y in [0.4, 0.8] for s in [0.8, 1.2]:
/// y in [0.16, 0.64], which holds 0.5. The reflection ray is at y <= 0.3 for z >= -1.2, below
/// the boat. The wall faces the sun at N.L = 0.98 with intensity 2: lit, its S is 1.
fn mirrored_sunlight(boat_x: f32) -> f32 {
    mirrored_sunlight_at(boat_x, "", 0.0)
}

/// As [`mirrored_sunlight`], with `waves` (a recipe `waves = [...]` line, or empty for a flat
/// sea of 64 quads a side) at `time` seconds.
fn mirrored_sunlight_at(boat_x: f32, waves: &str, time: f32) -> f32 {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let graph = format!("{ROOT}/graphs/timelapse.shade");
    let recipe = format!(
        "width = 64\nheight = 64\nspp = 1\n\
         [shading]\ngraph = \"{graph}\"\n\
         [[shading.assign]]\nobject = \"sea\"\ngraph = \"{graph}\"\nset = {{ mirror = 1.0 }}\n\
         [[projector]]\nname = \"painting\"\nposition = [0, 1, 4]\nlook_at = [0, 0, 0]\n\
         [[object]]\nname = \"sea\"\nshape = \"water\"\nsize = [6, 6]\nresolution = 64\n{waves}\n\
         [[object]]\nname = \"wall\"\nshape = \"plane\"\nsize = 6\nrotate = [90, 0, 0]\ntranslate = [0, 0, -2]\n\
         [[object]]\nname = \"boat\"\nshape = \"box\"\nsize = [0.4, 0.4, 0.4]\ntranslate = [{boat_x}, 0.6, -1]\n\
         [[light]]\nname = \"sun\"\ntype = \"directional\"\ndirection = [0, -0.2, -1]\nintensity = 2\n\
         [camera]\nposition = [0, 1, 4]\nlook_at = [0, 0, 0]\nfov = 40\n"
    );
    let path = d.join("mirror.toml");
    std::fs::write(&path, recipe).unwrap();
    let exr = d.join("m.exr");
    let o = Command::new(BIN)
        .args([
            "render",
            path.to_str().unwrap(),
            "--exr",
            exr.to_str().unwrap(),
            "--time",
            &time.to_string(),
            "--quiet",
            // The recipe lies outside the repository and names its graph.
            "--allow-path",
            &format!("{ROOT}/graphs"),
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let img = exr::prelude::read_all_flat_layers_from_file(&exr).unwrap();
    let s = img.layer_data[0]
        .channel_data
        .list
        .iter()
        .find(|c| c.name.to_string() == "sunlight.Y")
        .unwrap();
    let s: Vec<f32> = s.sample_data.values_as_f32().collect();
    s[32 * 64 + 32]
}

#[test]
fn a_boat_shadow_shows_in_the_water_reflection() {
    assert_eq!(
        mirrored_sunlight(0.0),
        0.0,
        "the mirrored wall point is in the boat's shadow"
    );
    assert_eq!(
        mirrored_sunlight(4.0),
        1.0,
        "with the boat moved aside it is in full sun"
    );
}

/// Decoded RGBA pixels of a PNG.
fn rgba(p: &Path) -> Vec<[u8; 4]> {
    image::open(p)
        .unwrap()
        .to_rgba8()
        .pixels()
        .map(|p| p.0)
        .collect()
}

/// The paper's compositing step on the real graph: frame 30 of the example (F = 1 - 30/47,
/// long shadows, the paintings thrown by the projector, water mirroring them) rendered
/// directly with `graphs/timelapse.shade`, and `shadetree composite` of the T00..T11, S and
/// F layers that render wrote, through `graphs/timelapse_composite.shade`. At one sample per
/// pixel each layer is the value at the pixel's one hit, so equation (1) over the layers is
/// the graph's own `Ci` and the 8-bit pictures agree exactly (the issue allows 1 level). At
/// more samples per pixel the layers are averages and the products of averages differ a
/// little from the average of products.
#[test]
fn compositing_the_layers_of_the_real_graph_gives_the_direct_render() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let pattern = |ext: &str| d.join(format!("direct####.{ext}"));
    let o = Command::new(BIN)
        .current_dir(ROOT)
        .args([
            "render",
            "examples/harbour/harbour.toml",
            "--frames",
            "30..30",
        ])
        .args(["--width", "80", "--height", "50", "--spp", "1", "--quiet"])
        .arg("-o")
        .arg(pattern("png"))
        .arg("--exr")
        .arg(pattern("exr"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (direct, exr) = (d.join("direct0030.png"), d.join("direct0030.exr"));
    let e = exr.to_str().unwrap();
    let out = d.join("composite.png");
    let mut args = vec![
        "composite".to_string(),
        "graphs/timelapse_composite.shade".into(),
    ];
    for (param, layer) in [
        ("T00", "T00"),
        ("T01", "T01"),
        ("T10", "T10"),
        ("T11", "T11"),
        ("S", "sunlight"),
        ("F", "daytime"),
    ] {
        args.extend(["--layer".into(), format!("{param}={e}:{layer}")]);
    }
    args.extend(["-o".into(), out.to_str().unwrap().into(), "--quiet".into()]);
    let o = Command::new(BIN)
        .current_dir(ROOT)
        .args(&args)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (a, b) = (rgba(&direct), rgba(&out));
    assert_eq!(a.len(), 80 * 50);
    assert!(
        a.iter().all(|p| p[3] == 255),
        "geometry fills the frame (the sky is a plane)"
    );
    // The layers are not trivial: S spans shade to sun and F is mid-afternoon.
    let img = exr::prelude::read_all_flat_layers_from_file(&exr).unwrap();
    let get = |name: &str| -> Vec<f32> {
        let c = img.layer_data[0]
            .channel_data
            .list
            .iter()
            .find(|c| c.name.to_string() == name)
            .unwrap();
        c.sample_data.values_as_f32().collect()
    };
    let s = get("sunlight.Y");
    assert!(s.iter().any(|&x| x < 0.05) && s.iter().any(|&x| x > 0.95));
    assert!(get("daytime.Y")
        .iter()
        .all(|&f| (f - 17.0 / 47.0).abs() < 1e-6));
    assert_eq!(a, b, "the composite is the direct render, byte for byte");

    // The example's re-timing route: the same layers under another F curve, frame by frame
    // (`####` in the layer files, time() = 30 / 23.5 from --frames and --fps).
    let layers = d.join("direct####.exr");
    let l = layers.to_str().unwrap();
    let retimed = d.join("retimed####.exr");
    let mut args = vec![
        "composite".to_string(),
        "examples/harbour/retime.shade".into(),
    ];
    for t in ["T00", "T01", "T10", "T11"] {
        args.extend(["--layer".into(), format!("{t}={l}:{t}")]);
    }
    args.extend(["--layer".into(), format!("S={l}:sunlight")]);
    args.extend(["--frames", "30..30", "--fps", "23.5", "--quiet", "--exr"].map(String::from));
    args.push(retimed.to_str().unwrap().into());
    let o = Command::new(BIN)
        .current_dir(ROOT)
        .args(&args)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let img = exr::prelude::read_all_flat_layers_from_file(d.join("retimed0030.exr")).unwrap();
    let f = img.layer_data[0]
        .channel_data
        .list
        .iter()
        .find(|c| c.name.to_string() == "daytime.Y")
        .unwrap();
    // F = (1 - (30 / 23.5) / 2)^0.4 = (17 / 47)^0.4 = 0.66579.
    let want = (17.0f32 / 47.0).powf(0.4);
    assert!((want - 0.66579).abs() < 1e-5);
    assert!(f
        .sample_data
        .values_as_f32()
        .all(|x| (x - want).abs() < 1e-5));
}

#[test]
fn the_example_graphs_pass_their_own_tests() {
    let o = Command::new(BIN)
        .current_dir(ROOT)
        .args(["test", "examples/harbour/"])
        .output()
        .unwrap();
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "{out}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(out.contains("3 passed, 0 failed"), "{out}");
}

/// Reflection rays follow the water's animated normals. One wave along +Z, wavelength 6
/// (k = 2 pi / 6), amplitude 0.1 / k = 0.095493, speed 1.5: at the origin the phase is
/// -k 1.5 t. At t = 1 the phase is -pi / 2, a trough (height -0.095493, flat normal): the
/// centre ray meets the water at z = -0.382 and reflects along (0, 1, -4) to the wall at
/// y = -0.0955 + 1.618 / 4 = 0.309, inside the boat's shadow (y in [0.16, 0.64]): S = 0. At
/// t = 0 the phase is 0: height 0 and slope dh/dz = 0.1, normal (0, 1, -0.1) normalised; the
/// ray (0, -1, -4) / sqrt 17 reflects to (0, 0.0457, -0.9989) and meets the wall at
/// y = 0.0915, below the shadow: S = 1.
#[test]
fn reflections_follow_the_moving_water() {
    let wave =
        "waves = [{ amplitude = 0.095493, wavelength = 6.0, direction = [0.0, 1.0], speed = 1.5 }]";
    assert_eq!(
        mirrored_sunlight_at(0.0, wave, 1.0),
        0.0,
        "the trough mirrors the shadow"
    );
    assert_eq!(
        mirrored_sunlight_at(0.0, wave, 0.0),
        1.0,
        "the slope mirrors the sunlit wall below it"
    );
}
