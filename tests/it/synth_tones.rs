//! Generated tone sets: equal brightness steps, seamlessness, stroke uniformity, TAM nesting.

use shadetree::synth::measure::{
    brightness_plane, fine_grain, half_tile_correlation, mean, mean_brightness,
    mean_brightness_8bit, seam_report, std_dev,
};
use shadetree::synth::tones::{CHARCOAL_DARKEST, CHARCOAL_LIGHTEST, STROKE_COVERAGE};
use shadetree::synth::{
    generate_charcoal, generate_strokes, generate_tam, make_tileable, normalize_tones, Image,
    Paper, SynthError,
};

/// The wrap-around seam is no more visible than an interior pixel boundary: its mean
/// absolute brightness difference is at most the largest interior one plus 1/255.
fn assert_seamless(img: &Image, what: &str) {
    let r = seam_report(img);
    assert!(r.is_seamless(1.0 / 255.0), "{what}: {r:?}");
}

fn assert_equal_steps(means: &[f32], what: &str) {
    let steps: Vec<f32> = means.windows(2).map(|w| w[1] - w[0]).collect();
    let ideal = (means[means.len() - 1] - means[0]) / steps.len() as f32;
    for (k, s) in steps.iter().enumerate() {
        assert!(
            ((s - ideal) / ideal).abs() <= 0.01,
            "{what}: step {k} is {s}, ideal {ideal} (means {means:?})"
        );
    }
}

#[test]
fn nine_charcoal_tones_have_equal_steps_and_tile() {
    let tones = generate_charcoal(9, 64, 1, None).expect("generate");
    assert_eq!(tones.len(), 9);
    let means: Vec<f32> = tones.iter().map(mean_brightness).collect();
    let means8: Vec<f32> = tones.iter().map(mean_brightness_8bit).collect();
    println!("charcoal means (f32): {means:?}");
    println!("charcoal means (8-bit): {means8:?}");
    assert!((means[0] - CHARCOAL_DARKEST).abs() < 1e-4, "darkest first");
    assert!((means[8] - CHARCOAL_LIGHTEST).abs() < 1e-4);
    assert_equal_steps(&means, "f32");
    // What the renderer will load from the PNGs holds the same property.
    assert_equal_steps(&means8, "8-bit");
    for (k, t) in tones.iter().enumerate() {
        assert_seamless(t, &format!("tone {k}"));
        // Charcoal grain, not flat grey.
        let c = std_dev(&brightness_plane(t));
        println!("tone {k}: contrast {c:.4}");
        assert!(c > 0.02, "tone {k} contrast {c}");
    }
}

/// Mean brightness of the pixels whose tooth height is in `lo..hi`.
fn mean_where(img: &Image, paper: &Paper, lo: f32, hi: f32) -> f32 {
    let (w, h) = img.dimensions();
    let picked: Vec<f32> = (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .filter(|&(x, y)| (lo..hi).contains(&paper.height(x, y)))
        .map(|(x, y)| img.get_pixel(x, y).0[0])
        .collect();
    mean(&picked)
}

#[test]
fn the_peaks_take_pigment_first_and_pressure_fills_the_valleys() {
    let tones = generate_charcoal(9, 128, 3, None).expect("generate");
    let paper = Paper::generated(128, 3);
    // Valleys minus peaks, tone by tone, as a share of the tone's pigment (paper 0.95 minus
    // its mean): how much more of it the tooth's tops hold.
    let shares: Vec<f32> = tones
        .iter()
        .map(|t| {
            let gap = mean_where(t, &paper, 0.0, 0.3) - mean_where(t, &paper, 0.7, 1.01);
            gap / (0.95 - mean_brightness(t))
        })
        .collect();
    println!("valley - peak over pigment, darkest tone first: {shares:.3?}");
    // Light and middle pressure: the peaks hold clearly more of the pigment.
    for (k, share) in shares.iter().enumerate().skip(2) {
        assert!(
            *share > 0.25,
            "tone {k}: valleys only {share} of the pigment lighter"
        );
    }
    // The darkest tone is ground into the valleys: its tooth hardly shows.
    assert!(shares[0] < 0.15, "darkest tone: {}", shares[0]);
    // Hard pressure reaches the valleys too: the darkest tone is filled, not dotted.
    let deep = mean_where(&tones[0], &paper, 0.0, 0.2);
    println!("darkest tone: valleys {deep:.3}");
    assert!(deep < 0.2, "valleys of the darkest tone {deep}");
}

#[test]
fn the_lightest_tone_is_paper_with_a_little_tooth_and_no_tone_echoes_in_its_tile() {
    let tones = generate_charcoal(9, 256, 1, None).expect("generate");
    for (k, t) in tones.iter().enumerate() {
        let v = brightness_plane(t);
        let corr = half_tile_correlation(&v, 256);
        assert!(
            corr.abs() <= 0.15,
            "tone {k}: top and bottom halves correlate {corr}"
        );
    }
    // A scanned sheet of drawing paper measures 0.009 here.
    let grain = fine_grain(&brightness_plane(&tones[8]), 256);
    assert!(grain <= 0.03, "fine grain of the lightest tone {grain}");
}

#[test]
fn a_scanned_paper_sets_the_grain_and_keeps_the_steps() {
    // A "scan" whose blue channel (height) is a grid of peaks; red and green are noise the
    // generator must ignore.
    let scan = Image::from_fn(96, 80, |x, y| {
        let peak = if x % 4 == 0 && y % 4 == 0 { 1.0 } else { 0.3 };
        image::Rgba([((x * 7 + y * 3) % 11) as f32 / 11.0, 0.5, peak, 1.0])
    });
    let tones = generate_charcoal(9, 64, 1, Some(&scan)).expect("generate");
    let means: Vec<f32> = tones.iter().map(mean_brightness).collect();
    assert_equal_steps(&means, "scanned paper");
    let paper = Paper::from_scan(&scan, 64, 1).expect("paper");
    // A light middle tone, where the grain shows most (the lightest is rubbed into a haze).
    let light = &tones[6];
    let (peaks, rest) = (
        mean_where(light, &paper, 0.9, 1.01),
        mean_where(light, &paper, 0.0, 0.5),
    );
    println!("scanned paper, tone 6: peaks {peaks:.3}, rest {rest:.3}");
    assert!(
        // One-pixel peaks: the stick's drag spreads their pigment over its neighbours.
        peaks < rest - 0.04,
        "the scan's peaks take the pigment: {peaks} vs {rest}"
    );
    for (k, t) in tones.iter().enumerate() {
        assert_seamless(t, &format!("scanned tone {k}"));
    }
}

#[test]
fn charcoal_is_deterministic_and_seeded() {
    let a = generate_charcoal(3, 32, 7, None).expect("a");
    let b = generate_charcoal(3, 32, 7, None).expect("b");
    let c = generate_charcoal(3, 32, 8, None).expect("c");
    assert!(a.iter().zip(&b).all(|(x, y)| x.as_raw() == y.as_raw()));
    assert!(a.iter().zip(&c).any(|(x, y)| x.as_raw() != y.as_raw()));
}

#[test]
fn generators_reject_bad_sizes() {
    assert!(matches!(
        generate_charcoal(1, 64, 0, None),
        Err(SynthError::TooFewTones(1))
    ));
    assert!(matches!(
        generate_charcoal(9, 8, 0, None),
        Err(SynthError::SizeTooSmall { got: 8, .. })
    ));
    assert!(matches!(
        generate_strokes(4, 0),
        Err(SynthError::SizeTooSmall { .. })
    ));
    assert!(matches!(
        generate_tam(0, 64, 0),
        Err(SynthError::TooFewTones(0))
    ));
}

#[test]
fn stroke_texture_is_uniform_transparent_and_seamless() {
    let img = generate_strokes(128, 3).expect("strokes");
    let alpha: Vec<f32> = img.pixels().map(|p| p.0[3]).collect();
    let total = mean(&alpha);
    println!("stroke coverage {total}");
    assert!((STROKE_COVERAGE..STROKE_COVERAGE + 0.01).contains(&total));
    // Bare paper is transparent, strokes are dark.
    assert!(alpha.iter().filter(|&&a| a == 0.0).count() > alpha.len() / 4);
    assert!(img.pixels().all(|p| p.0[0] < 0.2));
    // Density is even: each quadrant's coverage is within 20 % of the whole.
    for (qx, qy) in [(0, 0), (64, 0), (0, 64), (64, 64)] {
        let q: Vec<f32> = (qy..qy + 64)
            .flat_map(|y| (qx..qx + 64).map(move |x| (x, y)))
            .map(|(x, y)| img.get_pixel(x, y).0[3])
            .collect();
        let m = mean(&q);
        println!("quadrant ({qx},{qy}) coverage {m}");
        assert!(
            (m - total).abs() <= 0.2 * total,
            "quadrant {qx},{qy}: {m} vs {total}"
        );
    }
    assert_seamless(&img, "stroke texture");
}

#[test]
fn tam_tones_nest_and_every_level_reaches_its_tone() {
    let tam = generate_tam(6, 64, 5).expect("tam");
    assert_eq!(tam.len(), 6);
    let sizes: Vec<u32> = tam[0].levels.iter().map(|l| l.width()).collect();
    assert_eq!(sizes, [64, 32, 16]);
    for (k, tone) in tam.iter().enumerate() {
        let means: Vec<f32> = tone.levels.iter().map(mean_brightness).collect();
        println!(
            "TAM tone {k} target {:.4}: level means {means:?}",
            tone.target_mean
        );
        for (l, m) in means.iter().enumerate() {
            // Each level reaches its tone, overshooting by at most a few strokes' worth.
            assert!(*m <= tone.target_mean + 1e-6, "tone {k} level {l}: {m}");
            assert!(*m > tone.target_mean - 0.06, "tone {k} level {l}: {m}");
        }
        for (l, img) in tone.levels.iter().enumerate() {
            assert_seamless(img, &format!("TAM tone {k} level {l}"));
        }
    }
    for k in 0..tam.len() - 1 {
        let (dark, light) = (&tam[k], &tam[k + 1]);
        for l in 0..dark.levels.len() {
            // Nesting: every mark of the lighter tone is in the darker one, at every level.
            for (d, li) in dark.levels[l].pixels().zip(light.levels[l].pixels()) {
                assert!(
                    d.0[0] <= li.0[0] + 1e-6,
                    "tone {k} lighter than {} at level {l}",
                    k + 1
                );
            }
            // Ordering on every mip level: no popping when blending tones at a distance.
            let (md, ml) = (
                mean_brightness(&dark.levels[l]),
                mean_brightness(&light.levels[l]),
            );
            assert!(md < ml, "level {l}: tone {k} {md} vs tone {} {ml}", k + 1);
        }
    }
}

#[test]
fn normalize_tones_sorts_equalises_and_tiles() {
    // Three "scans": non-tileable gradients with grain at different brightness, given out of
    // order and with unequal steps.
    let scan = |base: f32, seed: u32| {
        Image::from_fn(48, 40, |x, y| {
            let grain = shadetree::synth::noise::value2(
                glam::Vec2::new(x as f32 * 0.7, y as f32 * 0.7),
                seed,
            );
            let v = (base + 0.2 * x as f32 / 48.0 + 0.15 * (grain - 0.5)).clamp(0.0, 1.0);
            image::Rgba([v, v, v, 1.0])
        })
    };
    let inputs = vec![scan(0.6, 1), scan(0.1, 2), scan(0.5, 3)];
    let r = seam_report(&inputs[0]);
    assert!(
        r.seam_x > 2.0 * r.interior_x_max,
        "the test scan has a seam: {r:?}"
    );
    let set = normalize_tones(inputs, true, true).expect("normalize");
    assert_eq!(set.source_index, [1, 2, 0]);
    println!("normalised means {:?}", set.means);
    assert_equal_steps(&set.means, "normalised");
    for (k, img) in set.images.iter().enumerate() {
        assert_seamless(img, &format!("normalised tone {k}"));
        // A quarter of each side goes into the cross-fade.
        assert_eq!(img.dimensions(), (36, 30));
    }
    assert!(matches!(
        normalize_tones(vec![scan(0.5, 1)], false, true),
        Err(SynthError::TooFewTones(1))
    ));
    assert!(normalize_tones(vec![scan(0.5, 1)], true, false).is_ok());
}

#[test]
fn make_tileable_keeps_contrast() {
    let img = Image::from_fn(64, 64, |x, y| {
        let v = shadetree::synth::noise::value2(glam::Vec2::new(x as f32, y as f32) * 0.5, 4);
        image::Rgba([v, v, v, 1.0])
    });
    let before = std_dev(&brightness_plane(&img));
    let after = std_dev(&brightness_plane(&make_tileable(&img)));
    println!("contrast before {before}, after {after}");
    assert!(
        (after - before).abs() < 0.15 * before,
        "{before} -> {after}"
    );
}

/// `make_tileable` wraps without a seam and does not echo itself: the tile is a quarter
/// smaller on each axis, its wrap-around steps are no larger than its inner neighbour steps,
/// and a half-tile roll of it correlates with it no more than unrelated grain does (the old
/// blend with a half-shifted copy repeated exactly every half tile).
#[test]
fn make_tileable_has_no_seam_and_no_half_tile_echo() {
    let img = Image::from_fn(128, 96, |x, y| {
        let v = shadetree::synth::noise::value2(glam::Vec2::new(x as f32, y as f32) * 0.7, 4);
        image::Rgba([v, v, v, 1.0])
    });
    let out = make_tileable(&img);
    assert_eq!(out.dimensions(), (96, 72));
    assert_eq!(shadetree::synth::tileable_source(96), 128);
    let (w, h) = out.dimensions();
    let at = |x: u32, y: u32| out.get_pixel(x % w, y % h).0[0] as f64;
    let step = |dx: u32, dy: u32, x: u32, y: u32| (at(x + dx, y + dy) - at(x, y)).abs();
    let inner: f64 = (0..h)
        .flat_map(|y| (0..w - 1).map(move |x| (x, y)))
        .map(|(x, y)| step(1, 0, x, y))
        .sum::<f64>()
        / f64::from((w - 1) * h);
    let wrap: f64 = (0..h).map(|y| step(1, 0, w - 1, y)).sum::<f64>() / f64::from(h);
    let wrap_y: f64 = (0..w).map(|x| step(0, 1, x, h - 1)).sum::<f64>() / f64::from(w);
    assert!(
        wrap < 1.5 * inner && wrap_y < 1.5 * inner,
        "{wrap} {wrap_y} vs {inner}"
    );
    let mean = (0..w * h).map(|i| at(i % w, i / w)).sum::<f64>() / f64::from(w * h);
    let corr = |dx: u32, dy: u32| {
        let (mut num, mut den) = (0.0, 0.0);
        for y in 0..h {
            for x in 0..w {
                let (a, b) = (at(x, y) - mean, at(x + dx, y + dy) - mean);
                num += a * b;
                den += a * a;
            }
        }
        num / den
    };
    for (dx, dy) in [(w / 2, 0), (0, h / 2), (w / 2, h / 2)] {
        let c = corr(dx, dy);
        assert!(c.abs() < 0.3, "roll ({dx}, {dy}) correlates {c}");
    }
}

#[test]
fn a_flat_paper_scan_is_refused_and_alpha_is_ignored() {
    // A scan whose blue channel is one value has no tooth: ranking it would draw a ramp.
    let flat = Image::from_fn(64, 64, |x, _| image::Rgba([x as f32 / 64.0, 0.2, 0.6, 1.0]));
    match generate_charcoal(9, 32, 1, Some(&flat)) {
        Err(SynthError::FlatPaper(h)) => assert!((h - 0.6).abs() < 1e-6, "{h}"),
        other => panic!("expected FlatPaper, got {:?}", other.map(|t| t.len())),
    }
    // Alpha does not take part: the same heights under any alpha give the same tones.
    let scan = |alpha: f32| {
        Image::from_fn(64, 64, |x, y| {
            image::Rgba([0.5, 0.5, ((x * 5 + y * 11) % 17) as f32 / 17.0, alpha])
        })
    };
    let opaque = generate_charcoal(3, 32, 1, Some(&scan(1.0))).expect("opaque scan");
    let faint = generate_charcoal(3, 32, 1, Some(&scan(0.1))).expect("translucent scan");
    assert_eq!(opaque, faint);
}
