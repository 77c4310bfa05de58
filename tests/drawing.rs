//! Drawings that read as drawings: lines that hold over reflections, on the real still life
//! through the real CLI.

use std::process::Command;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

fn shadetree(args: &[&str]) {
    let out = Command::new(env!("CARGO_BIN_EXE_shadetree"))
        .current_dir(ROOT)
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn channel(img: &exr::prelude::FlatImage, name: &str) -> Vec<f32> {
    let ch = img.layer_data[0]
        .channel_data
        .list
        .iter()
        .find(|c| c.name.to_string() == name)
        .unwrap_or_else(|| panic!("no channel {name}"));
    ch.sample_data.values_as_f32().collect()
}

/// The still life in charcoal at 200 x 150, 1 spp, with `reflectivity` on every object:
/// (linear R, G, B, the `lines` layer) of every pixel.
fn still_life(reflectivity: f32) -> Vec<([f32; 3], f32)> {
    let dir = tempfile::tempdir().unwrap();
    let exr = dir.path().join("still.exr");
    let png = dir.path().join("still.png");
    let r = format!("reflectivity={reflectivity}");
    shadetree(&[
        "render",
        "examples/still-life/charcoal.toml",
        "--width",
        "200",
        "--height",
        "150",
        "--spp",
        "1",
        "--graph",
        "graphs/charcoal.shade",
        "--set",
        "scale=1.0",
        "--set",
        "lineWidth=1.5",
        "--set",
        &r,
        "-o",
        png.to_str().unwrap(),
        "--exr",
        exr.to_str().unwrap(),
    ]);
    let img = exr::prelude::read_all_flat_layers_from_file(&exr).unwrap();
    let (r, g, b) = (channel(&img, "R"), channel(&img, "G"), channel(&img, "B"));
    let lines = channel(&img, "lines.Y");
    (0..r.len())
        .map(|i| ([r[i], g[i], b[i]], lines[i]))
        .collect()
}

#[test]
fn outlines_on_reflective_objects_stay_black() {
    let (matte, mirror) = (still_life(0.0), still_life(0.8));
    let on_line: Vec<usize> = (0..matte.len()).filter(|&i| mirror[i].1 >= 1.0).collect();
    assert!(on_line.len() > 200, "only {} line pixels", on_line.len());
    // The line is the darkest charcoal tone whatever the mirror shows beneath it.
    for &i in &on_line {
        assert_eq!(mirror[i].0, matte[i].0, "pixel {i}");
    }
    let mean = on_line.iter().map(|&i| mirror[i].0[0]).sum::<f32>() / on_line.len() as f32;
    assert!(mean < 0.05, "line pixels average {mean} linear");
    // The reflection is really there: off the lines the two pictures differ.
    let changed = (0..matte.len())
        .filter(|&i| mirror[i].1 == 0.0 && (mirror[i].0[0] - matte[i].0[0]).abs() > 0.05)
        .count();
    assert!(changed > 1000, "{changed}");
}
