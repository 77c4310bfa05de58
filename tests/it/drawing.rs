//! Drawings that read as drawings: lines that hold over reflections, on the real still life
//! through the real CLI.

use crate::support::exr::channel;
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

/// The still life in charcoal at 200 x 150, 1 spp, with `reflectivity` on every object and
/// the outline last (`linesOnTop` 1) or in the thesis's place: (linear R, G, B, the `lines`
/// layer) of every pixel.
fn still_life(reflectivity: f32, lines_on_top: bool) -> Vec<([f32; 3], f32)> {
    let dir = tempfile::tempdir().unwrap();
    let exr = dir.path().join("still.exr");
    let png = dir.path().join("still.png");
    let r = format!("reflectivity={reflectivity}");
    let on_top = format!("linesOnTop={}", u8::from(lines_on_top));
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
        "--set",
        &on_top,
        "-o",
        png.to_str().unwrap(),
        "--exr",
        exr.to_str().unwrap(),
    ]);
    let img = crate::support::exr::read(&exr);
    let (r, g, b) = (channel(&img, "R"), channel(&img, "G"), channel(&img, "B"));
    let lines = channel(&img, "lines.Y");
    (0..r.len())
        .map(|i| ([r[i], g[i], b[i]], lines[i]))
        .collect()
}

#[test]
fn outlines_on_reflective_objects_stay_black_with_lines_on_top() {
    let (matte, mirror) = (still_life(0.0, true), still_life(0.8, true));
    let on_line: Vec<usize> = (0..matte.len()).filter(|&i| mirror[i].1 >= 1.0).collect();
    // Strokes are anti-aliased and taper: fewer pixels are fully inked than the binary
    // outline gave.
    assert!(on_line.len() > 80, "only {} line pixels", on_line.len());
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

/// In the thesis's order the reflection comes after the outline, so a mirror shows over its
/// own lines (by `reflectivity`), and the matte lines are the same either way.
#[test]
fn in_the_thesis_order_a_reflection_covers_the_line() {
    let (matte, mirror) = (still_life(0.0, false), still_life(0.8, false));
    assert_eq!(
        matte,
        still_life(0.0, true),
        "with no mirror and no highlight on a line the order changes nothing"
    );
    let on_line: Vec<usize> = (0..matte.len()).filter(|&i| mirror[i].1 >= 1.0).collect();
    let covered = on_line
        .iter()
        .filter(|&&i| (mirror[i].0[0] - matte[i].0[0]).abs() > 0.01)
        .count();
    assert!(
        covered * 2 > on_line.len(),
        "{covered} of {} line pixels",
        on_line.len()
    );
}

/// Luminance of an 8-bit sRGB PNG as rows of floats.
fn grey(png: &std::path::Path) -> (usize, Vec<f32>) {
    let img = image::open(png).unwrap().to_luma32f();
    (img.width() as usize, img.into_raw())
}

/// The dominant stroke direction, in degrees in (-90, 90] (0 = screen horizontal, positive =
/// rising to the right), of the pixels `keep` selects: the structure tensor's gradient
/// orientation turned a quarter.
fn stroke_angle(w: usize, lum: &[f32], keep: impl Fn(usize) -> bool) -> f32 {
    let (mut xx, mut xy, mut yy) = (0.0f64, 0.0f64, 0.0f64);
    let h = lum.len() / w;
    for y in 1..h - 1 {
        for x in 1..w - 1 {
            let i = y * w + x;
            if !(keep(i) && keep(i - 1) && keep(i + 1) && keep(i - w) && keep(i + w)) {
                continue;
            }
            let gx = (lum[i + 1] - lum[i - 1]) as f64;
            // Image rows go down; flip so positive is up.
            let gy = (lum[i - w] - lum[i + w]) as f64;
            xx += gx * gx;
            xy += gx * gy;
            yy += gy * gy;
        }
    }
    let gradient = 0.5 * (2.0 * xy).atan2(xx - yy);
    let stroke = gradient.to_degrees() + 90.0;
    (if stroke > 90.0 {
        stroke - 180.0
    } else {
        stroke
    }) as f32
}

#[test]
fn tri_planar_hatching_runs_the_same_way_on_every_face_of_a_cube() {
    let dir = tempfile::tempdir().unwrap();
    // A cube turned 45 degrees about y, seen level: two side faces, each at 45 degrees to the
    // view. Only the 45-degree stroke copy is drawn (tone3 above any light, the others below).
    let recipe = format!(
        "width = 240\nheight = 160\nspp = 1\nbackground = [1, 1, 1]\n\
         [shading]\ngraph = \"{ROOT}/graphs/crosshatch.shade\"\n\
         set = {{ repeat = \"2.0\", tone1 = \"-1\", tone2 = \"-1\", tone3 = \"2\", tone4 = \"-1\", \
         lineWidth = \"0\", paper = \"#ffffff\", ink = \"#000000\" }}\n\
         [[object]]\nshape = \"box\"\nsize = [1.6, 1.6, 1.6]\nrotate = [0, 45, 0]\n\
         [camera]\nposition = [0, 0, 5]\nlook_at = [0, 0, 0]\nfov = 35\n"
    );
    let path = dir.path().join("cube.toml");
    std::fs::write(&path, recipe).unwrap();
    let png = dir.path().join("cube.png");
    let exr = dir.path().join("cube.exr");
    shadetree(&[
        "render",
        path.to_str().unwrap(),
        "--allow-path",
        &format!("{ROOT}/graphs"),
        "--aov",
        "normal",
        "-o",
        png.to_str().unwrap(),
        "--exr",
        exr.to_str().unwrap(),
    ]);
    let img = crate::support::exr::read(&exr);
    let nx = channel(&img, "normal.X");
    let (w, lum) = grey(&png);
    let left = stroke_angle(w, &lum, |i| nx[i] < -0.6);
    let right = stroke_angle(w, &lum, |i| nx[i] > 0.6);
    // Both faces read the 45-degree copy the same way round (a mirrored face would slope the
    // other way), steeper than 45 on screen as each face is foreshortened across.
    assert!(
        left.abs() > 30.0 && left.signum() == right.signum(),
        "left {left}, right {right}"
    );
    assert!((left - right).abs() < 15.0, "left {left}, right {right}");
}

/// Renders a paper plane square to the camera at `distance`, shaded by one charcoal tone
/// mapped tri-planar at `pixels` pixels a tile (0: in world units), and returns the width in
/// pixels of its marks, measured on the brightness of the central 96 x 96 pixels.
fn mark_width(distance: f32, pixels: u32) -> f32 {
    let dir = tempfile::tempdir().unwrap();
    let recipe = dir.path().join("plane.toml");
    std::fs::write(
        &recipe,
        format!(
            "width = 160\nheight = 160\nspp = 1\n\
             [[object]]\nname = \"sheet\"\nshape = \"plane\"\nsize = [40.0]\nrotate = [90, 0, 0]\n\
             [camera]\nposition = [0.0, 0.0, {distance}]\nlook_at = [0.0, 0.0, 0.0]\nfov = 30\n"
        ),
    )
    .unwrap();
    let png = dir.path().join("plane.png");
    shadetree(&[
        "render",
        recipe.to_str().unwrap(),
        "--graph",
        "graphs/lib/charcoal_tone.shade",
        "--set",
        &format!("pixels={pixels}"),
        "--set",
        "scale=0.5",
        "--allow-path",
        "graphs",
        "-o",
        png.to_str().unwrap(),
    ]);
    let img = image::open(&png).unwrap().to_luma32f();
    let (x0, n) = (32u32, 96u32);
    let v: Vec<Vec<f32>> = (x0..x0 + n)
        .map(|y| (x0..x0 + n).map(|x| img.get_pixel(x, y).0[0]).collect())
        .collect();
    let count = (n * n) as f32;
    let mean = v.iter().flatten().sum::<f32>() / count;
    let std = (v.iter().flatten().map(|x| (x - mean).powi(2)).sum::<f32>() / count).sqrt();
    let steps: Vec<f32> = v
        .iter()
        .flat_map(|row| row.windows(2).map(|w| (w[1] - w[0]).abs()))
        .collect();
    // Contrast over mean step: a texture drawn k times larger has the same contrast and
    // k times gentler steps between neighbouring pixels.
    std / (steps.iter().sum::<f32>() / steps.len() as f32)
}

#[test]
fn charcoal_marks_keep_their_size_on_screen_as_the_camera_backs_away() {
    let (near, mid, far) = (
        mark_width(3.0, 256),
        mark_width(4.3, 256),
        mark_width(6.0, 256),
    );
    println!("screen-space marks: {near:.2} px at 3, {mid:.2} px at 4.3, {far:.2} px at 6");
    for w in [mid, far] {
        let ratio = w.max(near) / w.min(near);
        assert!(
            ratio < 1.5,
            "marks {near} px near, {w} px farther (ratio {ratio})"
        );
    }
    // The control: sized in world units, the same marks shrink on screen as the camera backs
    // away.
    let (world_near, world_far) = (mark_width(1.5, 0), mark_width(3.0, 0));
    println!("world-space marks: {world_near:.2} px at 1.5, {world_far:.2} px at 3");
    assert!(world_near / world_far > 1.3, "{world_near} vs {world_far}");
}

/// Box blur of radius `r` of a `w x h` plane, edges clamped.
fn box_blur(plane: &[f32], w: usize, h: usize, r: usize) -> Vec<f32> {
    let sums = crate::support::plane::SummedArea::new(plane, w, h);
    (0..w * h)
        .map(|i| {
            let (x, y) = (i % w, i / w);
            let (x0, y0) = (x.saturating_sub(r), y.saturating_sub(r));
            sums.mean(x0, y0, (x + r + 1).min(w), (y + r + 1).min(h)) as f32
        })
        .collect()
}

fn mean_std(values: impl Iterator<Item = f32>) -> (f64, f64, usize) {
    let v: Vec<f64> = values.map(f64::from).collect();
    let m = v.iter().sum::<f64>() / v.len().max(1) as f64;
    let var = v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / v.len().max(1) as f64;
    (m, var.sqrt(), v.len())
}

/// The charcoal still life as the README shows it, 960 x 720 at 4 spp: the drawing (8-bit
/// grey of the PNG, in [0, 1]), the light it depicts (the graph's `lum` output: the light
/// with the shadow and occlusion layers' share taken out) and its `lines`.
fn charcoal_still_life_960() -> (usize, usize, Vec<f32>, Vec<f32>, Vec<f32>) {
    let dir = tempfile::tempdir().unwrap();
    let (png, exr) = (dir.path().join("c.png"), dir.path().join("c.exr"));
    shadetree(&[
        "render",
        "examples/still-life/charcoal.toml",
        "--width",
        "960",
        "--height",
        "720",
        "--spp",
        "4",
        "-o",
        png.to_str().unwrap(),
        "--exr",
        exr.to_str().unwrap(),
    ]);
    let drawing: Vec<f32> = image::open(&png)
        .unwrap()
        .to_luma8()
        .pixels()
        .map(|p| f32::from(p.0[0]) / 255.0)
        .collect();
    let img = crate::support::exr::read(&exr);
    let light = channel(&img, "lum.Y")
        .iter()
        .map(|l| l.clamp(0.0, 1.0))
        .collect();
    (960, 720, drawing, light, channel(&img, "lines.Y"))
}

#[test]
fn charcoal_lights_are_paper_and_the_drawing_follows_the_light() {
    let (w, h, drawing, light, lines) = charcoal_still_life_960();
    // The lightest ninth of the light is paper with a little tooth: the fine grain (what a
    // 9 px box blur removes) stays near a scanned sheet's 0.009.
    let low9 = box_blur(&drawing, w, h, 4);
    let (_, grain, n) = mean_std(
        (0..w * h)
            .filter(|&i| light[i] >= 8.0 / 9.0)
            .map(|i| drawing[i] - low9[i]),
    );
    assert!(n > w * h / 10, "the lightest ninth covers {n} px");
    assert!(
        grain <= 0.04,
        "fine grain over the lightest ninth {grain:.4}"
    );

    // At arm's length (13 px blur of both, so a silhouette is not counted as a drawing that
    // strays from the light) every ninth of the light is drawn in one value: it varies by
    // at most half a step between ninths. Lines are drawn whatever the light, so the pixels
    // within 6 px of one are left out.
    let (drawn, lit) = (box_blur(&drawing, w, h, 6), box_blur(&light, w, h, 6));
    let near_line = box_blur(
        &lines
            .iter()
            .map(|&l| f32::from(u8::from(l > 0.01)))
            .collect::<Vec<_>>(),
        w,
        h,
        6,
    );
    let keep: Vec<usize> = (0..w * h).filter(|&i| near_line[i] == 0.0).collect();
    let bin = |i: usize| ((lit[i] * 9.0) as usize).min(8);
    // Ninths with too few pixels to measure (the scene has little of the darkest light) are
    // left out; the step is the mean between neighbouring measured ninths.
    let bins: Vec<(usize, f64, f64, usize)> = (0..9)
        .map(|k| {
            let (m, sd, n) = mean_std(keep.iter().filter(|&&i| bin(i) == k).map(|&i| drawn[i]));
            (k, m, sd, n)
        })
        .filter(|&(_, _, _, n)| n >= 200)
        .collect();
    let step = bins
        .windows(2)
        .map(|p| (p[1].1 - p[0].1).abs())
        .sum::<f64>()
        / (bins.len() - 1) as f64;
    for (k, m, sd, n) in &bins {
        println!("ninth {k}: mean {m:.3} std {sd:.4} ({n} px)");
        assert!(
            *sd <= step / 2.0,
            "ninth {k} varies by {sd:.4}, half a step is {:.4}",
            step / 2.0
        );
    }
    // And the drawing is a straight function of the light.
    let (ml, sl, _) = mean_std(keep.iter().map(|&i| lit[i]));
    let (md, sd, _) = mean_std(keep.iter().map(|&i| drawn[i]));
    let cov = keep
        .iter()
        .map(|&i| (lit[i] as f64 - ml) * (drawn[i] as f64 - md))
        .sum::<f64>()
        / keep.len() as f64;
    let r2 = (cov / (sl * sd)).powi(2);
    assert!(r2 >= 0.9, "R^2 of the drawing on the light {r2:.3}");

    // No tile shows on the backdrop (the top 40 % of the frame): the grain (a 31 px box
    // high-pass) does not correlate with itself at any shift of 96..400 px.
    let top = h * 2 / 5;
    let low = box_blur(&drawing[..w * top], w, top, 15);
    let grain: Vec<f64> = (0..w * top)
        .map(|i| f64::from(drawing[i] - low[i]))
        .collect();
    let var = grain.iter().map(|g| g * g).sum::<f64>() / grain.len() as f64;
    let at = |x: usize, y: usize| grain[y * w + x];
    let shifted = |dx: usize, dy: usize| {
        let (xs, ys) = (w - dx, top - dy);
        let sum: f64 = (0..ys)
            .flat_map(|y| (0..xs).map(move |x| (x, y)))
            .map(|(x, y)| at(x, y) * at(x + dx, y + dy))
            .sum();
        sum / (xs * ys) as f64 / var
    };
    for lag in 96..=400 {
        let c = shifted(lag, 0);
        assert!(
            c < 0.08,
            "backdrop grain correlates {c:.3} at {lag} px across"
        );
        if lag < top - 32 {
            let c = shifted(0, lag);
            assert!(
                c < 0.08,
                "backdrop grain correlates {c:.3} at {lag} px down"
            );
        }
    }
}

/// Frame-to-frame correlation of the fine grain (what a 5 px box blur removes) between
/// frames 1 and 2 of a mapping turntable, over the flattest 80 % of the frame: silhouettes
/// and lines move little between frames in either mapping, so they are left out.
fn turntable_grain_correlation(recipe: &str) -> f64 {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("f_####.png");
    shadetree(&[
        "render",
        recipe,
        "--frames",
        "1..2",
        "-o",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    let frame = |k: u32| -> (usize, usize, Vec<f32>) {
        let img = image::open(dir.path().join(format!("f_{k:04}.png")))
            .unwrap()
            .to_luma8();
        let (w, h) = (img.width() as usize, img.height() as usize);
        (
            w,
            h,
            img.pixels().map(|p| f32::from(p.0[0]) / 255.0).collect(),
        )
    };
    let ((w, h, a), (_, _, b)) = (frame(1), frame(2));
    let grain = |d: &[f32]| -> Vec<f32> {
        let low = box_blur(d, w, h, 2);
        d.iter().zip(&low).map(|(v, l)| v - l).collect()
    };
    // Local contrast at 9 px, the edges' measure; its 80th percentile splits flat from edge.
    let contrast = |d: &[f32]| {
        let low = box_blur(d, w, h, 4);
        let dev: Vec<f32> = d.iter().zip(&low).map(|(v, l)| (v - l).abs()).collect();
        box_blur(&dev, w, h, 4)
    };
    let (ca, cb) = (contrast(&a), contrast(&b));
    let mut sorted = ca.clone();
    sorted.sort_by(f32::total_cmp);
    let cut = sorted[sorted.len() * 4 / 5];
    let (ga, gb) = (grain(&a), grain(&b));
    let keep: Vec<usize> = (0..w * h).filter(|&i| ca[i] < cut && cb[i] < cut).collect();
    let (ma, sa, _) = mean_std(keep.iter().map(|&i| ga[i]));
    let (mb, sb, _) = mean_std(keep.iter().map(|&i| gb[i]));
    let cov = keep
        .iter()
        .map(|&i| (f64::from(ga[i]) - ma) * (f64::from(gb[i]) - mb))
        .sum::<f64>()
        / keep.len() as f64;
    cov / (sa * sb)
}

#[test]
fn tri_planar_grain_sticks_to_the_turning_scene_and_camera_projection_swims() {
    // Camera projection keeps the grain on the screen: consecutive frames share it.
    let camera = turntable_grain_correlation("examples/mapping/camera.toml");
    // Tri-planar grain rides on the surfaces, which move under the circling camera.
    let triplanar = turntable_grain_correlation("examples/mapping/triplanar.toml");
    println!("grain correlation of frames 1 and 2: camera {camera:.3}, tri-planar {triplanar:.3}");
    assert!(camera > 0.4, "camera projection: {camera:.3}");
    assert!(triplanar < 0.15, "tri-planar: {triplanar:.3}");
}

/// The dominant stroke direction (as [`stroke_angle`]) over the middle of a ball under one
/// directional light shining from `towards` (on the screen plane), drawn with only the first
/// cross-hatching layer, `follow` 0 (tri-planar planes) or 1 (the light's field), the ball
/// turned `spin` degrees about the view axis.
fn ball_strokes(towards: [f32; 2], follow: u8, spin: f32) -> f32 {
    let dir = tempfile::tempdir().unwrap();
    let profile: Vec<String> = (0..=24)
        .map(|i| {
            let a = std::f32::consts::PI * i as f32 / 24.0;
            format!("[{:.5}, {:.5}]", a.sin(), 1.0 - a.cos())
        })
        .collect();
    let [x, y] = towards;
    let recipe = format!(
        "width = 160\nheight = 160\nspp = 1\nbackground = [1, 1, 1]\n\
         [shading]\ngraph = \"{ROOT}/graphs/crosshatch.shade\"\n\
         set = {{ repeat = \"3.0\", tone1 = \"2\", tone2 = \"-1\", tone3 = \"-1\", tone4 = \"-1\", \
         tone5 = \"-1\", tone6 = \"-1\", lift = \"0\", lineWidth = \"0\", follow = \"{follow}\", \
         paper = \"#ffffff\", ink = \"#000000\" }}\n\
         [[object]]\nshape = \"lathe\"\nprofile = [{}]\ntranslate = [0, -1, 0]\n\
         rotate = [0, 0, {spin}]\n\
         [[light]]\nname = \"sun\"\ntype = \"directional\"\ndirection = [{}, {}, -0.3]\nintensity = 1\n\
         [camera]\nposition = [0, 0, 6]\nlook_at = [0, 0, 0]\nfov = 25\n",
        profile.join(", "),
        -x,
        -y,
    );
    let path = dir.path().join("ball.toml");
    std::fs::write(&path, recipe).unwrap();
    let png = dir.path().join("ball.png");
    shadetree(&[
        "render",
        path.to_str().unwrap(),
        "--allow-path",
        &format!("{ROOT}/graphs"),
        "-o",
        png.to_str().unwrap(),
    ]);
    let (w, lum) = grey(&png);
    // The middle third of the frame lies on the ball, facing the camera within 25 degrees.
    stroke_angle(w, &lum, |i| {
        (53..107).contains(&(i % w)) && (53..107).contains(&(i / w))
    })
}

/// The gap between two stroke directions, in degrees (strokes have no head or tail).
fn turn_between(a: f32, b: f32) -> f32 {
    let d = (a - b).rem_euclid(180.0);
    d.min(180.0 - d)
}

#[test]
fn hatching_that_follows_the_light_runs_round_the_form_and_stays_with_the_light() {
    // On the planes the first layer runs along the Z image's u: level on the screen.
    let planes = ball_strokes([1.0, 1.0], 0, 0.0);
    assert!(turn_between(planes, 0.0) < 10.0, "planes {planes}");
    // Following the light from the upper right, the strokes run across its fall, round the
    // ball: down to the right (-45); from the upper left, up to the right (45).
    let right = ball_strokes([1.0, 1.0], 1, 0.0);
    let left = ball_strokes([-1.0, 1.0], 1, 0.0);
    assert!(
        turn_between(right, -45.0) < 10.0,
        "upper-right light {right}"
    );
    assert!(turn_between(left, 45.0) < 10.0, "upper-left light {left}");
    // Turning the ball turns strokes held by its planes, but not strokes that follow the
    // light: the field is carried into the ball's own space and back.
    let spun_planes = ball_strokes([1.0, 1.0], 0, 30.0);
    let spun = ball_strokes([1.0, 1.0], 1, 30.0);
    assert!(
        turn_between(spun_planes, 30.0) < 10.0,
        "spun planes {spun_planes}"
    );
    assert!(
        turn_between(spun, right) < 6.0,
        "spun {spun} against {right}"
    );
}
