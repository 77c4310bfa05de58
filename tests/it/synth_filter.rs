//! The chapter-5 filter on real textures, and the command entry points end to end.

use shadetree::synth::commands::{
    gen_charcoal, gen_strokes, gen_tam, synth as synth_cmd, tones, CharcoalOptions, StrokesOptions,
    SynthOptions, TamOptions, TonesOptions,
};
use shadetree::synth::measure::{brightness_plane, mean_brightness, seam_report, std_dev};
use shadetree::synth::noise::{fbm2_periodic, NoiseBasis};
use shadetree::synth::{generate_strokes, load_image, save_png, synth, Image, KernelShape};
use std::num::NonZeroU32;

/// A tileable fBm texture with mean ~0.5 and visible contrast.
fn noise_image(size: u32) -> Image {
    let period = NonZeroU32::new(8).expect("8");
    Image::from_fn(size, size, |x, y| {
        let p = glam::Vec2::new(x as f32 + 0.5, y as f32 + 0.5) * (8.0 / size as f32);
        let v = fbm2_periodic(p, period, 11, NoiseBasis::Value, 4, 0.5);
        image::Rgba([v, v, v, 1.0])
    })
}

/// A hatching texture over white paper, the kind of image the thesis feeds the filter.
fn hatching(size: u32) -> Image {
    let strokes = generate_strokes(size, 2).expect("strokes");
    Image::from_fn(size, size, |x, y| {
        let p = strokes.get_pixel(x, y).0;
        let v = p[3] * p[0] + (1.0 - p[3]);
        image::Rgba([v, v, v, 1.0])
    })
}

#[test]
fn one_pass_moves_the_mean_towards_the_goal() {
    let img = noise_image(64);
    let m0 = mean_brightness(&img);
    for goal in [0.2f32, 0.8] {
        let (_, r) = synth(&img, goal, 5, 1, KernelShape::Box).expect("synth");
        println!("noise: mean {m0:.4} -> {:.4} with goal {goal}", r.mean);
        assert!(
            (r.mean - goal).abs() < (m0 - goal).abs(),
            "goal {goal}: {m0} -> {}",
            r.mean
        );
    }
}

/// Fraction of pixels clamped to black or white.
fn saturated(img: &Image) -> f32 {
    let b = brightness_plane(img);
    b.iter()
        .filter(|&&v| v <= 0.5 / 255.0 || v >= 254.5 / 255.0)
        .count() as f32
        / b.len() as f32
}

#[test]
fn iterating_overshoots_oscillates_and_saturates() {
    // The correction of one pass is a local contrast, not the distance to the goal: with the
    // goal a little below the mean, the first pass overshoots below it, the next flips back.
    let img = hatching(64);
    let m0 = mean_brightness(&img);
    let goal = m0 - 0.05;
    let (out, r) = synth(&img, goal, 5, 32, KernelShape::Box).expect("synth");
    let m = &r.iteration_means;
    println!(
        "hatching: mean {m0:.4}, goal {goal:.4}: means {m:?}, contrast {:.4}",
        r.contrast
    );
    assert_eq!(m.len(), 33);
    assert!(
        m[1] < goal,
        "first pass overshoots below the goal: {}",
        m[1]
    );
    assert!(m[2] > goal, "second pass flips back above it: {}", m[2]);
    // The mean keeps oscillating near the goal rather than settling on it.
    let crossings = m[1..]
        .windows(2)
        .filter(|w| (w[0] >= goal) != (w[1] >= goal))
        .count();
    assert!(crossings >= 3, "{crossings} crossings");
    assert!(m[1..].iter().all(|&v| (v - goal).abs() < 0.1));
    // Many passes do not grey the texture out: clamped pixels accumulate and contrast grows.
    let (two, r2) = synth(&img, goal, 5, 2, KernelShape::Box).expect("synth");
    println!(
        "contrast after 2 passes {:.4}, after 32 {:.4}; saturated {:.3} -> {:.3}",
        r2.contrast,
        r.contrast,
        saturated(&two),
        saturated(&out)
    );
    assert!(r.contrast > r2.contrast);
    assert!(saturated(&out) > saturated(&two));
    // Wrapping borders keep a tile seamless.
    let seams = seam_report(&out);
    assert!(seams.is_seamless(1.0 / 255.0), "{seams:?}");
}

#[test]
fn filter_is_deterministic() {
    let img = noise_image(32);
    let (a, _) = synth(&img, 0.3, 3, 3, KernelShape::Gauss).expect("a");
    let (b, _) = synth(&img, 0.3, 3, 3, KernelShape::Gauss).expect("b");
    assert_eq!(a.as_raw(), b.as_raw());
}

#[test]
fn commands_write_complete_sets() {
    let dir = tempfile::tempdir().expect("tempdir");
    let out = dir.path().join("charcoal");
    let s = gen_charcoal(&CharcoalOptions {
        dir: out.clone(),
        tones: 3,
        size: 32,
        seed: 1,
        paper: None,
    })
    .expect("gen_charcoal");
    assert_eq!(s.tones.len(), 3);
    assert!(s.steps().iter().all(|&d| d > 0.0));
    for (k, t) in s.tones.iter().enumerate() {
        assert_eq!(t.path, out.join(format!("tone_{k}.png")));
        let back = load_image(&t.path).expect("load");
        assert!((mean_brightness(&back) - t.mean).abs() < 1e-3);
    }
    // Only the tones, no temp files.
    assert_eq!(std::fs::read_dir(&out).expect("ls").count(), 3);

    let strokes = dir.path().join("s/strokes.png");
    let s = gen_strokes(&StrokesOptions {
        out: strokes.clone(),
        size: 32,
        seed: 1,
    })
    .expect("gen_strokes");
    assert!(s.coverage >= 0.3 && strokes.exists());

    let tam_dir = dir.path().join("tam");
    let s = gen_tam(&TamOptions {
        dir: tam_dir.clone(),
        tones: 2,
        size: 32,
        seed: 1,
    })
    .expect("gen_tam");
    assert_eq!(s.levels.len(), 2);
    assert_eq!(s.levels[0].len(), 2); // 32 and 16 px
    assert!(tam_dir.join("tone_1_mip1.png").exists());

    let scans: Vec<_> = (0..3)
        .map(|k| {
            let p = dir.path().join(format!("scan{k}.png"));
            let v = [0.7f32, 0.2, 0.5][k];
            let img = Image::from_fn(16, 16, |x, y| {
                let g = v + 0.1 * (((x * 7 + y * 13) % 5) as f32 / 5.0 - 0.5);
                image::Rgba([g, g, g, 1.0])
            });
            save_png(&p, &img).expect("save scan");
            p
        })
        .collect();
    let s = tones(&TonesOptions {
        inputs: scans.clone(),
        dir: dir.path().join("mine"),
        tileable: true,
        normalize: true,
    })
    .expect("tones");
    assert_eq!(
        s.sources,
        [scans[1].clone(), scans[2].clone(), scans[0].clone()]
    );
    let steps = s.set.steps();
    assert!((steps[0] - steps[1]).abs() < 0.01 * steps[0], "{steps:?}");

    let filtered = dir.path().join("f/out.png");
    let r = synth_cmd(&SynthOptions {
        input: scans[0].clone(),
        output: filtered.clone(),
        goal: 0.5,
        kernel: 3,
        iterations: 1,
        shape: KernelShape::Disk,
    })
    .expect("synth");
    assert!(filtered.exists() && r.iteration_means.len() == 2);

    // A bad input names its path and writes nothing.
    let e = synth_cmd(&SynthOptions {
        input: dir.path().join("missing.png"),
        output: dir.path().join("never.png"),
        goal: 0.5,
        kernel: 3,
        iterations: 1,
        shape: KernelShape::Box,
    })
    .expect_err("missing input");
    assert!(e.to_string().contains("missing.png"));
    assert!(!dir.path().join("never.png").exists());
}

#[test]
fn real_hatching_scans() {
    let Some(dir) = crate::support::skip::shared_asset("npr/tam-nkihrk-pencil") else {
        return;
    };
    // The filter on a real pencil hatching tile, thesis-style goals (8-bit 58 and 127).
    let img = load_image(&dir.join("hatch2.jpg")).expect("hatch2");
    let m0 = mean_brightness(&img);
    let c0 = std_dev(&brightness_plane(&img));
    for goal8 in [58.0f32, 127.0] {
        let goal = goal8 / 255.0;
        let (_, r) = synth(&img, goal, 5, 4, KernelShape::Box).expect("synth");
        println!(
            "pencil hatch2 {}x{}: mean {m0:.4} contrast {c0:.4}; goal {goal8}/255, 5x5 box, \
             4 passes: means {:?}, contrast {:.4}",
            img.width(),
            img.height(),
            r.iteration_means,
            r.contrast
        );
        assert!((r.iteration_means[1] - goal).abs() < (m0 - goal).abs());
    }
    // The six pencil tones as a user's scan set.
    let scans: Vec<Image> = (0..6)
        .map(|k| load_image(&dir.join(format!("hatch{k}.jpg"))).expect("scan"))
        .collect();
    let before: Vec<f32> = scans.iter().map(mean_brightness).collect();
    let set = shadetree::synth::normalize_tones(scans, false, true).expect("normalize");
    println!(
        "pencil means {before:?} -> {:?} (order {:?})",
        set.means, set.source_index
    );
    let steps: Vec<f32> = set.means.windows(2).map(|w| w[1] - w[0]).collect();
    let ideal = (set.means[5] - set.means[0]) / 5.0;
    assert!(
        steps.iter().all(|s| ((s - ideal) / ideal).abs() <= 0.01),
        "{steps:?}"
    );
}
