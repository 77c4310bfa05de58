//! Progressive rendering: a quarter-size image at one sample per pixel first (it arrives
//! fast), then the full size at one sample, then the full size at the requested samples.
//! Every pass checks the cancel flag between tiles, so a newer edit stops a stale render.
//!
//! Each pass keeps what it traced ([`Reshader`]): after a change of parameters the passes
//! re-shade without a ray, after a change of the lights they trace only shadow rays, and
//! once the last pass is kept they go straight to it (it is then as fast as a coarse pass).

use std::sync::atomic::AtomicBool;
use std::time::{Duration, Instant};

use crate::io::png_bytes;
use crate::job::Job;
use crate::render::{Image, RenderError, RenderSettings, Stale, TracedFrame};
use crate::texture::TextureCache;
use crate::types::Type;

/// One finished pass, ready to send.
pub struct Frame {
    pub pass: usize,
    pub passes: usize,
    pub width: u32,
    pub height: u32,
    /// The size of the last pass (coarse passes are shown at it).
    pub full: (u32, u32),
    pub spp: u32,
    pub elapsed: Duration,
    pub png: Vec<u8>,
}

/// What changed since the last render of the session, ordered by how much of the loaded
/// state it invalidates (the session keeps the largest of the changes it skipped over).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Change {
    /// Graph parameters (or the viewed value): re-shaded from what was traced.
    Params,
    /// A light: only the shadow rays are traced again.
    Light,
    /// The camera, the time or the files: everything is traced again.
    Camera,
    Time,
    Reload,
}

impl Change {
    fn stale(self) -> Stale {
        match self {
            Change::Params => Stale::Nothing,
            Change::Light => Stale::Lights,
            Change::Camera | Change::Time | Change::Reload => Stale::All,
        }
    }
}

/// What the passes traced, one cache per pass, kept by the session between renders.
#[derive(Default)]
pub struct Reshader {
    passes: Vec<TracedFrame>,
}

impl Reshader {
    /// The cache of each of `n` passes (a new plan starts empty).
    fn for_passes(&mut self, n: usize) -> &mut [TracedFrame] {
        if self.passes.len() != n {
            self.passes = (0..n).map(|_| TracedFrame::default()).collect();
        }
        &mut self.passes
    }
}

/// The sizes and sample counts of the passes for `s`: coarse to final, no pass twice.
pub fn passes(s: &RenderSettings) -> Vec<(u32, u32, u32)> {
    let (w, h, spp) = (s.width, s.height, s.effective_spp());
    let mut out = vec![((w / 4).max(1), (h / 4).max(1), 1), (w, h, 1), (w, h, spp)];
    out.dedup();
    out
}

/// Renders the passes of `job`, handing each to `send`; stops with `Cancelled` as soon as
/// `cancel` is set. `view` is the viewed value's output (shown instead of the beauty);
/// `change` is what changed since the render `reshader` kept.
pub fn render(
    job: &mut Job,
    view: Option<&(String, Type)>,
    change: Change,
    reshader: &mut Reshader,
    cancel: &AtomicBool,
    send: &mut dyn FnMut(Frame),
) -> Result<(), RenderError> {
    let plan = passes(&job.settings);
    let full = job.settings.clone();
    let cache = TextureCache::new();
    let start = Instant::now();
    let stale = change.stale();
    let traced = reshader.for_passes(plan.len());
    // A kept last pass re-shades as fast as a coarse one would render: show it at once.
    let first = match traced.last() {
        Some(t) if t.is_kept() && stale != Stale::All => plan.len() - 1,
        _ => 0,
    };
    for (i, &(w, h, spp)) in plan.iter().enumerate().skip(first) {
        job.settings = RenderSettings {
            width: w,
            height: h,
            spp,
            // A viewed value is shown where geometry is: the beauty's alpha is then the
            // coverage its premultiplied layer is divided by.
            background: if view.is_some() {
                None
            } else {
                full.background
            },
            ..full.clone()
        };
        let keep = Some((&mut traced[i], stale));
        let (frame, fps) = (full.frame_number, job.fps.max(f32::MIN_POSITIVE));
        let rendered =
            job.render_frame_traced(frame, frame / fps, &cache, &|_, _| {}, cancel, keep);
        job.settings = full.clone();
        let image = rendered?.image;
        let pixels = match view {
            Some((name, ty)) => viewed(&image, name, *ty),
            None => image.beauty_straight(),
        };
        let png = png_bytes(w, h, &pixels, true)?;
        send(Frame {
            pass: i + 1,
            passes: plan.len(),
            width: w,
            height: h,
            full: (full.width, full.height),
            spp,
            elapsed: start.elapsed(),
            png,
        });
    }
    Ok(())
}

/// The layer of output `name` (premultiplied by coverage, the alpha of a beauty rendered
/// without background) as straight-alpha colour: floats (and ints, bools) as grey,
/// vec2 as red and green, vec3 and colour as they are.
pub fn viewed(image: &Image, name: &str, ty: Type) -> Vec<[f32; 4]> {
    let Some(layer) = image.layers.iter().find(|l| l.name == name) else {
        return image.beauty_straight();
    };
    layer
        .pixels
        .iter()
        .zip(&image.beauty)
        .map(|(p, b)| {
            let a = b[3];
            let k = if a > 0.0 { 1.0 / a } else { 0.0 };
            let rgb = match ty {
                Type::Color | Type::Vec3 => [p[0], p[1], p[2]],
                Type::Vec2 => [p[0], p[1], 0.0],
                _ => [p[0]; 3],
            };
            [rgb[0] * k, rgb[1] * k, rgb[2] * k, a]
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::Layer;

    #[test]
    fn passes_go_from_a_quarter_at_one_sample_to_the_full_samples() {
        let s = RenderSettings {
            width: 64,
            height: 48,
            spp: 9,
            ..RenderSettings::default()
        };
        assert_eq!(passes(&s), vec![(16, 12, 1), (64, 48, 1), (64, 48, 9)]);
        let one = RenderSettings { spp: 1, ..s };
        assert_eq!(passes(&one), vec![(16, 12, 1), (64, 48, 1)]);
    }

    fn job() -> Job {
        let env = crate::nodes::BuildEnv::unrestricted();
        let program = crate::render::load_graph(None, &[], std::path::Path::new("."), env).unwrap();
        super::super::super::swatch::swatch_job(program, 16)
    }

    #[test]
    fn every_pass_is_sent_coarse_to_fine() {
        let mut sizes = Vec::new();
        let (mut job, mut reshader) = (job(), Reshader::default());
        render(
            &mut job,
            None,
            Change::Reload,
            &mut reshader,
            &AtomicBool::new(false),
            &mut |f| {
                sizes.push((f.pass, f.width, f.spp, f.full));
                assert!(image::load_from_memory(&f.png).is_ok());
            },
        )
        .unwrap();
        assert_eq!(
            sizes,
            vec![
                (1, 4, 1, (16, 16)),
                (2, 16, 1, (16, 16)),
                (3, 16, 4, (16, 16))
            ]
        );
    }

    #[test]
    fn a_cancelled_render_sends_nothing() {
        let mut sent = 0;
        let cancel = AtomicBool::new(true);
        let mut reshader = Reshader::default();
        let r = render(
            &mut job(),
            None,
            Change::Reload,
            &mut reshader,
            &cancel,
            &mut |_| sent += 1,
        );
        assert!(matches!(r, Err(RenderError::Cancelled)));
        assert_eq!(sent, 0);
    }

    #[test]
    fn after_a_parameter_change_only_the_kept_last_pass_is_sent_the_same_png() {
        let (mut job, mut reshader) = (job(), Reshader::default());
        let no = AtomicBool::new(false);
        let mut last = Vec::new();
        render(
            &mut job,
            None,
            Change::Reload,
            &mut reshader,
            &no,
            &mut |f| {
                last = f.png;
            },
        )
        .unwrap();
        for change in [Change::Params, Change::Light] {
            let mut sent = Vec::new();
            render(&mut job, None, change, &mut reshader, &no, &mut |f| {
                sent.push((f.pass, f.width, f.spp, f.png))
            })
            .unwrap();
            assert_eq!(sent.len(), 1, "{change:?}");
            assert_eq!((sent[0].0, sent[0].1, sent[0].2), (3, 16, 4), "{change:?}");
            assert!(sent[0].3 == last, "{change:?}: the re-shade differs");
        }
    }

    #[test]
    fn a_viewed_float_is_grey_and_a_vec2_red_green() {
        let image = Image {
            width: 2,
            height: 1,
            beauty_name: "Ci".into(),
            beauty: vec![[0.0, 0.0, 0.0, 0.5], [0.0, 0.0, 0.0, 0.0]],
            layers: vec![
                Layer {
                    name: "f".into(),
                    ty: Type::Float,
                    pixels: vec![[0.25; 4], [0.0; 4]],
                },
                Layer {
                    name: "uv".into(),
                    ty: Type::Vec2,
                    pixels: vec![[0.1, 0.2, 0.3, 0.4], [0.0; 4]],
                },
            ],
        };
        assert_eq!(
            viewed(&image, "f", Type::Float),
            vec![[0.5, 0.5, 0.5, 0.5], [0.0, 0.0, 0.0, 0.0]]
        );
        assert_eq!(viewed(&image, "uv", Type::Vec2)[0], [0.2, 0.4, 0.0, 0.5]);
    }
}
