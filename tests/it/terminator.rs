//! The shadow terminator on a coarse mesh with smooth normals (Hanika 2021): an 8-segment
//! sphere, toon-shaded, lit from 60 degrees to the right of the eye. Shadow rays start on the
//! curved surface the vertex normals describe, so the lit side does not shadow itself along
//! the facets, and the toon boundary is a smooth curve rather than a row of teeth.
//!
//! The sphere is turned 10 degrees so that the terminator crosses its facets where they lean
//! away from the light: from the flat triangles, 1031 pixels facing the light by more than 0.2
//! were in shadow there, and the toon boundary followed a facet edge, 1.17 px off a smooth fit.

use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_shadetree");
const SIZE: usize = 160;

/// Renders the sphere; returns the `lum` (toon light), `shadow` and `normal` AOVs.
fn render(dir: &std::path::Path) -> (Vec<f32>, Vec<f32>, Vec<[f32; 3]>) {
    let graphs = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("graphs");
    let recipe = dir.join("sphere.toml");
    std::fs::write(
        &recipe,
        format!(
            r#"width = {SIZE}
height = {SIZE}
spp = 1
background = [1.0, 1.0, 1.0]

[shading]
graph = "{}"
set = {{ threshold = "0.25", rim = "0.0" }}

[[object]]
name = "ball"
shape = "sphere"
radius = 1.0
segments = 8
rings = 8
rotate = [0.0, -10.0, 0.0]

[[light]]
name = "key"
type = "directional"
direction = [-0.8660254, 0.0, -0.5]
intensity = 1.0

[camera]
position = [0.0, 0.0, 4.0]
look_at = [0.0, 0.0, 0.0]
fov = 32
"#,
            graphs.join("toon.shade").display()
        ),
    )
    .unwrap();
    let exr = dir.join("sphere.exr");
    let o = Command::new(BIN)
        .args(["render", recipe.to_str().unwrap(), "-o"])
        .arg(dir.join("sphere.png"))
        .arg("--exr")
        .arg(&exr)
        .args(["--aov", "shadow,normal", "--quiet", "--allow-path"])
        .arg(&graphs)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let img = crate::support::exr::read(&exr);
    let channel = |name: &str| crate::support::exr::channel(&img, name);
    let (nx, ny, nz) = (
        channel("normal.X"),
        channel("normal.Y"),
        channel("normal.Z"),
    );
    let normals = (0..nx.len()).map(|i| [nx[i], ny[i], nz[i]]).collect();
    (channel("lum.Y"), channel("shadow.Y"), normals)
}

/// Least-squares polynomial of `degree` through `(x, y)`; returns its values at the `x`.
fn fit(points: &[(f64, f64)], degree: usize) -> Vec<f64> {
    let n = degree + 1;
    let mut a = vec![vec![0.0f64; n + 1]; n];
    for &(x, y) in points {
        let powers: Vec<f64> = (0..n).map(|k| x.powi(k as i32)).collect();
        for r in 0..n {
            for c in 0..n {
                a[r][c] += powers[r] * powers[c];
            }
            a[r][n] += powers[r] * y;
        }
    }
    // Gauss-Jordan with partial pivoting on the normal equations.
    for col in 0..n {
        let pivot = (col..n)
            .max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))
            .unwrap();
        a.swap(col, pivot);
        let top = a[col].clone();
        for (r, row) in a.iter_mut().enumerate() {
            if r != col {
                let f = row[col] / top[col];
                for (x, p) in row.iter_mut().zip(&top).skip(col) {
                    *x -= f * p;
                }
            }
        }
    }
    let coef: Vec<f64> = (0..n).map(|k| a[k][n] / a[k][k]).collect();
    points
        .iter()
        .map(|&(x, _)| (0..n).map(|k| coef[k] * x.powi(k as i32)).sum())
        .collect()
}

#[test]
fn a_coarse_toon_sphere_has_a_clean_terminator() {
    let dir = tempfile::tempdir().unwrap();
    let (lum, shadow, normals) = render(dir.path());
    let to_light = [0.8660254f32, 0.0, 0.5];
    // No pixel whose smooth normal faces the light by more than 0.2 is in shadow.
    let mut facing = 0;
    let mut shadowed = Vec::new();
    for i in 0..SIZE * SIZE {
        let n = normals[i];
        let cos = n[0] * to_light[0] + n[1] * to_light[1] + n[2] * to_light[2];
        if n != [0.0; 3] && cos > 0.2 {
            facing += 1;
            if shadow[i] > 0.0 {
                shadowed.push((i % SIZE, i / SIZE, cos));
            }
        }
    }
    assert!(facing > 3000, "{facing} pixels face the light");
    assert!(
        shadowed.is_empty(),
        "{} of {facing} pixels facing the light are in shadow, e.g. {:?}",
        shadowed.len(),
        &shadowed[..shadowed.len().min(5)]
    );
    // The toon boundary (lum crosses the 0.25 threshold): in each of the 110 rows through the
    // sphere's middle, where lum first rises through 0.25 from the dark (left) side, to a
    // fraction of a pixel (linear between the two pixel centres); a smooth curve (a quartic
    // in the row) fits it within a pixel.
    let mut boundary = Vec::new();
    for y in SIZE / 2 - 55..SIZE / 2 + 55 {
        let row = &lum[y * SIZE..(y + 1) * SIZE];
        let Some(first) = (0..SIZE).find(|&x| normals[y * SIZE + x] != [0.0; 3]) else {
            continue;
        };
        if let Some(x) = (first..SIZE - 1).find(|&x| row[x] <= 0.25 && row[x + 1] > 0.25) {
            let t = (0.25 - row[x]) / (row[x + 1] - row[x]);
            let centred = (y as f64 - SIZE as f64 / 2.0) / 55.0;
            boundary.push((centred, x as f64 + t as f64));
        }
    }
    assert_eq!(boundary.len(), 110);
    let smooth = fit(&boundary, 4);
    let worst = boundary
        .iter()
        .zip(&smooth)
        .map(|((_, x), s)| (x - s).abs())
        .fold(0.0, f64::max);
    assert!(
        worst <= 1.0,
        "the terminator strays {worst:.2} px from a smooth fit"
    );
}
