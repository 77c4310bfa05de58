//! One entry point per CLI command: plain options in, a printable summary out.
//!
//! Every command computes all its images in memory first and only then writes them, each to
//! a temp file beside its target and renamed into place once *all* are staged; a failure
//! leaves no partial tone set behind.

use super::file::save_all;
use super::measure::{brightness_plane, mean, quantize_8bit, std_dev};
use super::{
    filter, generate_charcoal, generate_strokes, generate_tam, load_image, normalize_tones,
    KernelShape, SynthError, SynthReport,
};
use std::fs;
use std::path::{Path, PathBuf};

/// Brightness statistics of one written texture.
#[derive(Debug, Clone, PartialEq)]
pub struct TextureSummary {
    /// Where it was written.
    pub path: PathBuf,
    /// Mean displayed brightness of the written 8-bit file (sRGB-encoded, over white for
    /// transparent textures).
    pub mean: f32,
    /// Standard deviation of the brightness.
    pub contrast: f32,
}

impl TextureSummary {
    /// Statistics of `img` as written (8-bit), not of the float image it came from.
    fn of(path: PathBuf, img: &super::Image) -> TextureSummary {
        let plane = brightness_plane(&quantize_8bit(img));
        TextureSummary {
            path,
            mean: mean(&plane),
            contrast: std_dev(&plane),
        }
    }
}

/// What a tone-set command wrote, darkest tone first.
#[derive(Debug, Clone, PartialEq)]
pub struct ToneSetSummary {
    /// One entry per tone, darkest first.
    pub tones: Vec<TextureSummary>,
}

impl ToneSetSummary {
    /// Differences between consecutive tone means (lighter minus darker).
    pub fn steps(&self) -> Vec<f32> {
        self.tones
            .windows(2)
            .map(|w| w[1].mean - w[0].mean)
            .collect()
    }
}

fn create_dir(dir: &Path) -> Result<(), SynthError> {
    fs::create_dir_all(dir).map_err(|source| SynthError::Io {
        action: "creating directory",
        path: dir.to_path_buf(),
        source,
    })
}

fn tone_path(dir: &Path, k: usize) -> PathBuf {
    dir.join(format!("tone_{k}.png"))
}

/// Options of `gen-charcoal`.
#[derive(Debug, Clone, PartialEq)]
pub struct CharcoalOptions {
    /// Output directory; receives `tone_0.png` (darkest) .. `tone_{n-1}.png`.
    pub dir: PathBuf,
    /// Number of tones (the thesis uses 9).
    pub tones: usize,
    /// Edge length in pixels.
    pub size: u32,
    /// Seed; the same seed gives the same files.
    pub seed: u32,
    /// A paper scan whose blue channel is the tooth height; a generated tooth when `None`.
    pub paper: Option<PathBuf>,
}

/// `gen-charcoal`: writes a seamless charcoal tone set with equal brightness steps.
pub fn gen_charcoal(opts: &CharcoalOptions) -> Result<ToneSetSummary, SynthError> {
    outputs_apart(&opts.dir, opts.tones, opts.paper.iter())?;
    let scan = opts.paper.as_deref().map(load_image).transpose()?;
    let images = generate_charcoal(opts.tones, opts.size, opts.seed, scan.as_ref())?;
    write_tones(&opts.dir, &images)
}

/// The tone files a set of `n` writes into `dir` may be replaced and name none of `inputs`.
fn outputs_apart<'a>(
    dir: &Path,
    n: usize,
    inputs: impl Iterator<Item = &'a PathBuf> + Clone,
) -> Result<(), SynthError> {
    for k in 0..n {
        let inputs = inputs.clone().map(PathBuf::as_path);
        crate::io::check_output_apart(&tone_path(dir, k), inputs)?;
    }
    Ok(())
}

fn write_tones(dir: &Path, images: &[super::Image]) -> Result<ToneSetSummary, SynthError> {
    create_dir(dir)?;
    let files: Vec<(PathBuf, &super::Image)> = images
        .iter()
        .enumerate()
        .map(|(k, img)| (tone_path(dir, k), img))
        .collect();
    save_all(&files)?;
    Ok(ToneSetSummary {
        tones: files
            .into_iter()
            .map(|(p, img)| TextureSummary::of(p, img))
            .collect(),
    })
}

/// Options of `gen-strokes`.
#[derive(Debug, Clone, PartialEq)]
pub struct StrokesOptions {
    /// Output PNG (RGBA).
    pub out: PathBuf,
    /// Edge length in pixels.
    pub size: u32,
    /// Seed.
    pub seed: u32,
}

/// What `gen-strokes` wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct StrokesSummary {
    /// Brightness over white paper.
    pub texture: TextureSummary,
    /// Mean alpha (ink coverage).
    pub coverage: f32,
}

/// `gen-strokes`: writes one seamless transparent stroke texture.
pub fn gen_strokes(opts: &StrokesOptions) -> Result<StrokesSummary, SynthError> {
    let img = generate_strokes(opts.size, opts.seed)?;
    if let Some(parent) = opts.out.parent().filter(|p| !p.as_os_str().is_empty()) {
        create_dir(parent)?;
    }
    save_all(&[(opts.out.clone(), &img)])?;
    let alpha: Vec<f32> = img.pixels().map(|p| p.0[3]).collect();
    Ok(StrokesSummary {
        texture: TextureSummary::of(opts.out.clone(), &img),
        coverage: mean(&alpha),
    })
}

/// Options of `gen-tam`.
#[derive(Debug, Clone, PartialEq)]
pub struct TamOptions {
    /// Output directory; receives `tone_k.png` (level 0) and `tone_k_mip{l}.png` for the
    /// coarser levels `l >= 1`, tone 0 darkest.
    pub dir: PathBuf,
    /// Number of tones (Praun et al. use 6).
    pub tones: usize,
    /// Edge length of level 0 in pixels.
    pub size: u32,
    /// Seed.
    pub seed: u32,
}

/// What `gen-tam` wrote: per tone (darkest first), per level (finest first).
#[derive(Debug, Clone, PartialEq)]
pub struct TamSummary {
    /// `levels[k][l]` describes tone `k`, mip level `l`.
    pub levels: Vec<Vec<TextureSummary>>,
    /// The mean brightness each tone was built to.
    pub targets: Vec<f32>,
}

/// `gen-tam`: writes a nested tonal art map with its per-level mip images.
pub fn gen_tam(opts: &TamOptions) -> Result<TamSummary, SynthError> {
    let tam = generate_tam(opts.tones, opts.size, opts.seed)?;
    create_dir(&opts.dir)?;
    let mut files = Vec::new();
    for (k, tone) in tam.iter().enumerate() {
        for (l, img) in tone.levels.iter().enumerate() {
            let name = if l == 0 {
                format!("tone_{k}.png")
            } else {
                format!("tone_{k}_mip{l}.png")
            };
            files.push((opts.dir.join(name), img));
        }
    }
    save_all(&files)?;
    let mut it = files.into_iter();
    let levels = tam
        .iter()
        .map(|tone| {
            (&mut it)
                .take(tone.levels.len())
                .map(|(p, img)| TextureSummary::of(p, img))
                .collect()
        })
        .collect();
    Ok(TamSummary {
        levels,
        targets: tam.iter().map(|t| t.target_mean).collect(),
    })
}

/// Options of `tones`: turn a user's scans into a tone set.
#[derive(Debug, Clone, PartialEq)]
pub struct TonesOptions {
    /// The scans, in any order.
    pub inputs: Vec<PathBuf>,
    /// Output directory; receives `tone_0.png` (darkest) ...
    pub dir: PathBuf,
    /// Make each image tile seamlessly.
    pub tileable: bool,
    /// Equalise the brightness steps between the darkest and lightest scan.
    pub normalize: bool,
}

/// What `tones` wrote, and which input each tone came from.
#[derive(Debug, Clone, PartialEq)]
pub struct TonesSummary {
    /// The written tone set, darkest first.
    pub set: ToneSetSummary,
    /// `sources[k]` is the input path tone `k` was made from.
    pub sources: Vec<PathBuf>,
}

/// `tones`: sorts scans by brightness, optionally makes them tileable and equalises their
/// steps, and writes them as `DIR/tone_k.png`.
pub fn tones(opts: &TonesOptions) -> Result<TonesSummary, SynthError> {
    outputs_apart(&opts.dir, opts.inputs.len(), opts.inputs.iter())?;
    let images = opts
        .inputs
        .iter()
        .map(|p| load_image(p))
        .collect::<Result<Vec<_>, _>>()?;
    let set = normalize_tones(images, opts.tileable, opts.normalize)?;
    let written = write_tones(&opts.dir, &set.images)?;
    Ok(TonesSummary {
        set: written,
        sources: set
            .source_index
            .iter()
            .map(|&i| opts.inputs[i].clone())
            .collect(),
    })
}

/// The width and height in `path`'s header, once it is known to be a regular file (a FIFO
/// would block the header read); `None` where the header is unreadable, which the decoder
/// then reports in full.
fn header_size(path: &Path) -> Result<Option<(u32, u32)>, SynthError> {
    let refused = crate::io::ImageError::Refused;
    crate::io::Policy::anywhere().check(path).map_err(refused)?;
    Ok(image::image_dimensions(path).ok())
}

/// Options of `synth`: the chapter-5 filter on one image.
#[derive(Debug, Clone, PartialEq)]
pub struct SynthOptions {
    /// Input image.
    pub input: PathBuf,
    /// Output PNG.
    pub output: PathBuf,
    /// Goal brightness in `[0, 1]` (8-bit goals divided by 255).
    pub goal: f32,
    /// Odd kernel width in pixels.
    pub kernel: usize,
    /// Number of passes.
    pub iterations: u32,
    /// Kernel shape.
    pub shape: KernelShape,
}

/// `synth`: filters IN towards the goal brightness and writes OUT; the report's
/// `iteration_means[0]` is the input's mean.
pub fn synth(opts: &SynthOptions) -> Result<SynthReport, SynthError> {
    crate::io::check_output_apart(&opts.output, [opts.input.as_path()])?;
    if let Some(size) = header_size(&opts.input)? {
        filter::check_work(size, opts.kernel, opts.iterations)?;
    }
    let img = load_image(&opts.input)?;
    let (out, report) = filter::synth(&img, opts.goal, opts.kernel, opts.iterations, opts.shape)?;
    if let Some(parent) = opts.output.parent().filter(|p| !p.as_os_str().is_empty()) {
        create_dir(parent)?;
    }
    save_all(&[(opts.output.clone(), &out)])?;
    Ok(report)
}
