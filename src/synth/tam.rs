//! Tonal art maps after Praun, Hoppe, Webb and Finkelstein, "Real-Time Hatching" (SIGGRAPH
//! 2001): a set of hatching tones, each with its own hand-made mip chain, nested so that every
//! stroke of a lighter tone appears in every darker tone and every coarser level's stroke
//! appears in the finer levels.
//!
//! Construction (Praun §4.2, simplified to one candidate rule):
//! - Tones are built lightest first; each starts from all strokes of the previous tone.
//! - Every level is drawn at its own resolution with the *same stroke width in pixels*, so a
//!   stroke darkens a coarse level more, as a pen would on a smaller drawing.
//! - Each step draws the best of 12 random candidate strokes (most ink added, summed over the
//!   levels it goes to, i.e. least overlap) into the coarsest level that is still lighter than
//!   the tone's target and into every finer level. Once a level reaches the target it gets no
//!   more strokes of this tone; the tone is done when all levels have reached it.
//! - Strokes are horizontal for the lightest tones, add vertical strokes in the middle tones
//!   and diagonals in the darkest, as in Praun's Fig. 5.
//!
//! Tones are black ink on white paper, opaque greys (brightness `1 - ink`); the output is
//! darkest first like every tone set here.

use super::noise::{hash2, rand01};
use super::stroke::{best_candidate, InkPlane, Stroke};
use super::tones::{tone_targets, MIN_SIZE};
use super::{Image, SynthError};
use glam::Vec2;
use image::Rgba;

/// Mean brightness of the darkest TAM tone.
pub const TAM_DARKEST: f32 = 0.25;
/// Mean brightness of the lightest TAM tone (a few strokes on white paper).
pub const TAM_LIGHTEST: f32 = 0.9;

/// One tone of a tonal art map.
#[derive(Debug, Clone)]
pub struct TamTone {
    /// The mean brightness every level was built to reach.
    pub target_mean: f32,
    /// Mip chain: level 0 at full size, each next level half the size, down to
    /// [`MIN_SIZE`] px.
    pub levels: Vec<Image>,
}

fn tam_stroke(tone: u32, step: u32, candidate: u32, build_fraction: f32, seed: u32) -> Stroke {
    let id = step * 16 + candidate;
    let tone_seed = hash2(tone as i32, 0x7a3, seed);
    let r = |stream| rand01(id, stream, tone_seed);
    // Which directions this tone adds (Praun: horizontal, then vertical, then diagonals).
    let dirs: &[f32] = if build_fraction < 0.4 {
        &[0.0]
    } else if build_fraction < 0.7 {
        &[0.0, std::f32::consts::FRAC_PI_2]
    } else {
        &[0.0, std::f32::consts::FRAC_PI_2, 0.785, -0.785]
    };
    let base = dirs[(r(0) * dirs.len() as f32) as usize % dirs.len()];
    let angle = base + (r(1) - 0.5) * 0.16;
    Stroke {
        start: Vec2::new(r(2), r(3)),
        dir: Vec2::new(angle.cos(), angle.sin()),
        length: 0.3 + 0.3 * r(4),
        half_width: 0.7,
        softness: 1.0,
        wobble: 0.003,
        pressure: 0.85 + 0.15 * r(5),
        grain: 0.15,
        taper: 0.06,
        seed: hash2(id as i32, 9, tone_seed),
    }
}

fn level_sizes(size: u32) -> Vec<u32> {
    std::iter::successors(Some(size), |s| Some(s / 2))
        .take_while(|&s| s >= MIN_SIZE)
        .collect()
}

/// Generates a `tones`-tone tonal art map of `size x size` pixels, darkest first, each tone
/// with its mip chain. Every level of tone `k` has mean brightness at most its target, within
/// one stroke of it; tone `k` contains every stroke of tone `k + 1` at every level.
pub fn generate_tam(tones: usize, size: u32, seed: u32) -> Result<Vec<TamTone>, SynthError> {
    if tones < 2 {
        return Err(SynthError::TooFewTones(tones));
    }
    if size < MIN_SIZE {
        return Err(SynthError::SizeTooSmall {
            got: size,
            min: MIN_SIZE,
        });
    }
    // A mip chain holds a third more than its top level.
    super::tones::generated_pixels((tones as u64).saturating_mul(4).div_ceil(3), size)?;
    let mut levels: Vec<InkPlane> = level_sizes(size).into_iter().map(InkPlane::new).collect();
    let mut built = Vec::with_capacity(tones);
    // Build lightest (targets' last entry) to darkest.
    for (j, &target) in tone_targets(tones, TAM_DARKEST, TAM_LIGHTEST)
        .iter()
        .rev()
        .enumerate()
    {
        let fraction = j as f32 / (tones - 1) as f32;
        let need = 1.0 - target; // mean ink each level must reach
        let mut step = 0u32;
        while let Some(coarsest) = levels.iter().rposition(|l| l.mean() < need) {
            let candidates: Vec<Stroke> = (0..12)
                .map(|c| tam_stroke(j as u32, step, c, fraction, seed))
                .collect();
            let receivers = &levels[..=coarsest];
            match best_candidate(receivers, &candidates) {
                Some(s) if receivers.iter().any(|l| l.gain(&s) > 1e-9) => {
                    levels[..=coarsest].iter_mut().for_each(|l| l.draw(&s));
                }
                _ => {
                    return Err(SynthError::ToneUnreachable {
                        what: format!("TAM tone {} level {coarsest}", tones - 1 - j),
                        target,
                        achieved: 1.0 - levels[coarsest].mean(),
                    })
                }
            }
            step += 1;
        }
        built.push(TamTone {
            target_mean: target,
            levels: levels.iter().map(to_image).collect(),
        });
    }
    built.reverse();
    Ok(built)
}

fn to_image(plane: &InkPlane) -> Image {
    Image::from_fn(plane.size, plane.size, |x, y| {
        let v = 1.0 - plane.ink[(y * plane.size + x) as usize];
        Rgba([v, v, v, 1.0])
    })
}
