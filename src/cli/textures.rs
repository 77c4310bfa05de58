//! `shadetree gen charcoal|strokes|tam|flower|edgemap`, `shadetree tones`, `shadetree synth`: the tone
//! textures of the thesis, made by the project or from the user's own scans.

use super::exit::usage;
use super::input::fail;
use crate::io::write_atomic;
use crate::scene::procedural::flower::{self, FlowerSpec, Style};
use crate::synth::commands::{self, TextureSummary, ToneSetSummary};
use crate::synth::edgemap::{edge_map, EdgeMapSpec};
use crate::synth::{sunset, KernelShape};
use clap::{Subcommand, ValueEnum};
use std::path::{Path, PathBuf};

#[derive(Subcommand)]
pub enum Gen {
    /// Seamless charcoal-grain tones with equal mean-brightness steps (tone_0 darkest)
    Charcoal {
        /// Folder for tone_0.png ... (made if missing)
        #[arg(short = 'o', long = "out", value_name = "DIR")]
        dir: PathBuf,
        /// How many tones, darkest to lightest
        #[arg(long, default_value_t = 9)]
        tones: usize,
        /// Side of each square tone in pixels
        #[arg(long, default_value_t = 512)]
        size: u32,
        /// Noise seed: the same seed gives the same bytes
        #[arg(long, default_value_t = 1)]
        seed: u32,
        /// A paper scan whose blue channel is the tooth height (default: a generated tooth)
        #[arg(long, value_name = "IMAGE")]
        paper: Option<PathBuf>,
    },
    /// One seamless transparent stroke texture for layered cross-hatching
    Strokes {
        /// Output PNG (RGBA: ink in alpha)
        #[arg(short = 'o', long = "out", value_name = "FILE")]
        file: PathBuf,
        /// Side of the square texture in pixels
        #[arg(long, default_value_t = 512)]
        size: u32,
        /// Noise seed: the same seed gives the same bytes
        #[arg(long, default_value_t = 1)]
        seed: u32,
    },
    /// A tonal art map (Praun et al. 2001): nested strokes, consistent across mip levels
    Tam {
        /// Folder for tone_K.png and its tone_K_mipL.png levels
        #[arg(short = 'o', long = "out", value_name = "DIR")]
        dir: PathBuf,
        /// How many tones
        #[arg(long, default_value_t = 6)]
        tones: usize,
        /// Side of the largest level in pixels
        #[arg(long, default_value_t = 256)]
        size: u32,
        /// Stroke seed: the same seed gives the same bytes
        #[arg(long, default_value_t = 1)]
        seed: u32,
    },
    /// A blooming flower as a glTF binary: the bud with half-open and open morph targets and
    /// an animation of their weights (the O'Keeffe proxy flower)
    Flower {
        /// Output glTF binary
        #[arg(short = 'o', long = "out", value_name = "FILE.glb")]
        file: PathBuf,
        /// The painting the forms follow: canna (Red Canna), iris (Black Iris), jimson (Jimson
        /// Weed), poppy (Oriental Poppies), or plain (smooth fan petals)
        #[arg(long, default_value = "canna", value_parser = Style::parse)]
        style: Style,
        /// Petals per whorl [default: the style's]
        #[arg(long)]
        petals: Option<u32>,
        /// Rings of petals, the inner ones smaller and later to open [default: the style's]
        #[arg(long)]
        whorls: Option<u32>,
        /// Seconds from bud to open flower
        #[arg(long, default_value_t = 2.0)]
        seconds: f32,
        /// Grid steps along and across each petal
        #[arg(long, default_value_t = 24)]
        resolution: u32,
    },
    /// The petal-edge map T(u,v) of the O'Keeffe shader, one strip per petal of a whorl
    Edgemap {
        /// Output PNG (grey)
        #[arg(short = 'o', long = "out", value_name = "FILE.png")]
        file: PathBuf,
        /// Petals per whorl (as `gen flower --petals`)
        #[arg(long, default_value_t = 6)]
        petals: u32,
        /// Height in pixels; each petal strip is half as wide
        #[arg(long, default_value_t = 256)]
        size: u32,
        /// Width of the edge band in petal lengths
        #[arg(long, default_value_t = 0.08)]
        band: f32,
    },
    /// A sunset control painting from a noon one: hue/saturation/value shifts and glazes, each
    /// over the region a mask selects (`--mask M.png --sun|--shade SUNLIT.png --hue H
    /// --saturation S --value V --glaze #rrggbb`, repeatable; a shift before any --mask covers
    /// the whole image)
    Sunset {
        /// The noon painting (PNG/JPEG)
        input: PathBuf,
        /// The sunset painting to write (PNG)
        #[arg(short = 'o', long = "out", value_name = "OUT.png")]
        output: PathBuf,
        /// Shift groups, in order: --mask FILE, --sun|--shade SUNLIT.png (the group covers the
        /// sunlit or the shaded part), --hue DEGREES, --saturation S, --value V (each a factor,
        /// 1.2 for 20% more, or a change in percent, +20% or -45%), --glaze #rrggbb
        /// (multiplies by a light's colour)
        #[arg(trailing_var_arg = true, allow_hyphen_values = true, num_args = 0..)]
        shifts: Vec<String>,
    },
}

impl Gen {
    /// The files it writes that are named on the command line (not its output folders).
    pub fn outputs(&self) -> Vec<&PathBuf> {
        match self {
            Gen::Strokes { file, .. } | Gen::Flower { file, .. } | Gen::Edgemap { file, .. } => {
                vec![file]
            }
            Gen::Sunset { output, .. } => vec![output],
            Gen::Charcoal { .. } | Gen::Tam { .. } => Vec::new(),
        }
    }

    /// The files named on the command line: a paper scan, a noon painting and its masks.
    pub fn files(&self) -> Vec<PathBuf> {
        match self {
            Gen::Charcoal { paper, .. } => paper.iter().cloned().collect(),
            Gen::Sunset { input, shifts, .. } => std::iter::once(input.clone())
                .chain(
                    sunset::parse_shifts(shifts)
                        .iter()
                        .flatten()
                        .flat_map(|s| s.files().cloned()),
                )
                .collect(),
            Gen::Strokes { .. } | Gen::Tam { .. } | Gen::Flower { .. } | Gen::Edgemap { .. } => {
                Vec::new()
            }
        }
    }
}

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum Shape {
    Box,
    Disk,
    Gauss,
}

pub fn gen(g: &Gen) -> u8 {
    let result = match g {
        Gen::Charcoal {
            dir,
            tones,
            size,
            seed,
            paper,
        } => commands::gen_charcoal(&commands::CharcoalOptions {
            dir: dir.clone(),
            tones: *tones,
            size: *size,
            seed: *seed,
            paper: paper.clone(),
        })
        .map(|s| print_set(&s)),
        Gen::Strokes { file, size, seed } => commands::gen_strokes(&commands::StrokesOptions {
            out: file.clone(),
            size: *size,
            seed: *seed,
        })
        .map(|s| {
            print_texture(&s.texture);
            println!("ink coverage {:.3}", s.coverage);
        }),
        Gen::Tam {
            dir,
            tones,
            size,
            seed,
        } => commands::gen_tam(&commands::TamOptions {
            dir: dir.clone(),
            tones: *tones,
            size: *size,
            seed: *seed,
        })
        .map(|s| {
            for (k, levels) in s.levels.iter().enumerate() {
                let means: Vec<String> = levels.iter().map(|l| format!("{:.3}", l.mean)).collect();
                println!(
                    "tone {k}: target {:.3}, levels {}",
                    s.targets[k],
                    means.join(" ")
                );
            }
        }),
        Gen::Flower {
            file,
            style,
            petals,
            whorls,
            seconds,
            resolution,
        } => {
            let form = style.form();
            let petals = petals.unwrap_or(form.petals);
            let whorls = whorls.unwrap_or(form.whorls);
            return flower(file, *style, (petals, whorls), *seconds, *resolution);
        }
        Gen::Edgemap {
            file,
            petals,
            size,
            band,
        } => return edgemap(file, *petals, *size, *band),
        Gen::Sunset {
            input,
            output,
            shifts,
        } => {
            let shifts = match sunset::parse_shifts(shifts) {
                Ok(s) => s,
                Err(e) => {
                    crate::cli::colour::eprint_error(&format!("gen sunset: {e}"));
                    return 2;
                }
            };
            sunset::gen_sunset(input, output, &shifts)
                .map(|()| println!("wrote {} ({} shifts)", output.display(), shifts.len()))
        }
    };
    match result {
        Ok(()) => 0,
        Err(e) => failed(e),
    }
}

/// Exit code of a failed texture command: 2 for a flag value out of range, an output that
/// cannot be replaced or a request over the budget (as clap's own usage errors), else 1.
fn failed(e: crate::synth::SynthError) -> u8 {
    use crate::synth::SynthError as E;
    let code = match e {
        E::Refused(_) | E::Budget(_) | E::InvalidKernel(_) | E::InvalidGoal(_) => 2,
        _ => 1,
    };
    crate::cli::colour::eprint_error(&e.to_string());
    code
}

/// `--style NAME`: one of [`Style::ALL`].
fn flower(
    file: &Path,
    style: Style,
    (petals, whorls): (u32, u32),
    seconds: f32,
    resolution: u32,
) -> u8 {
    let spec = match FlowerSpec::new(petals, whorls, resolution, seconds) {
        Ok(s) => s.with_style(style),
        // Each message starts with the setting's name, which is its flag here.
        Err(e) => return usage(format!("--{e}")),
    };
    let bytes = flower::glb::write(&spec);
    if let Err(e) = crate::io::check_output(file) {
        return usage(e);
    }
    match write_atomic(file, |w| w.write_all(&bytes)) {
        Ok(()) => {
            println!(
                "{}: {} flower, {} petals in {} whorl(s), bloom over {}s ({} bytes)",
                file.display(),
                style.name(),
                petals,
                whorls,
                seconds,
                bytes.len()
            );
            0
        }
        Err(e) => fail(e),
    }
}

fn edgemap(file: &Path, petals: u32, size: u32, band: f32) -> u8 {
    let img = match edge_map(&EdgeMapSpec { petals, size, band }) {
        Ok(i) => i,
        Err(e) => return usage(e),
    };
    match crate::synth::save_png(file, &img) {
        Ok(()) => {
            let (w, h) = img.dimensions();
            println!("{}: {w}x{h}, {petals} petal strips", file.display());
            0
        }
        Err(e) => failed(e),
    }
}

/// A flag value out of range: exit 2, as clap's own usage errors.
pub fn tones(inputs: &[PathBuf], dir: &std::path::Path, normalize: bool, tileable: bool) -> u8 {
    match commands::tones(&commands::TonesOptions {
        inputs: inputs.to_vec(),
        dir: dir.to_path_buf(),
        tileable,
        normalize,
    }) {
        Ok(s) => {
            for (t, src) in s.set.tones.iter().zip(&s.sources) {
                println!("{} <- {}", summary(t), src.display());
            }
            print_steps(&s.set);
            0
        }
        Err(e) => failed(e),
    }
}

pub struct SynthArgs<'a> {
    pub input: &'a std::path::Path,
    pub output: &'a std::path::Path,
    pub goal: f32,
    pub kernel: usize,
    pub iterations: u32,
    pub shape: Shape,
}

pub fn synth(a: &SynthArgs) -> u8 {
    let shape = match a.shape {
        Shape::Box => KernelShape::Box,
        Shape::Disk => KernelShape::Disk,
        Shape::Gauss => KernelShape::Gauss,
    };
    // Goals above 1 are read as 8-bit levels, as the thesis writes them (58, 127).
    if !(a.goal.is_finite() && (0.0..=255.0).contains(&a.goal)) {
        return usage(format!(
            "--goal {}: give a brightness in 0..1 or an 8-bit level in 0..255 (58, 127)",
            a.goal
        ));
    }
    let goal = if a.goal > 1.0 { a.goal / 255.0 } else { a.goal };
    match commands::synth(&commands::SynthOptions {
        input: a.input.to_path_buf(),
        output: a.output.to_path_buf(),
        goal,
        kernel: a.kernel,
        iterations: a.iterations,
        shape,
    }) {
        Ok(r) => {
            let means: Vec<String> = r
                .iteration_means
                .iter()
                .map(|m| format!("{m:.3}"))
                .collect();
            println!("mean per pass: {}", means.join(" -> "));
            println!(
                "result: mean {:.3}, contrast {:.3} (goal {goal:.3})",
                r.mean, r.contrast
            );
            if r.contrast > 0.3 {
                println!(
                    "note: many passes push pixels to black and white; fewer passes keep the grain"
                );
            }
            0
        }
        Err(e) => failed(e),
    }
}

fn summary(t: &TextureSummary) -> String {
    format!(
        "{}: mean {:.4}, contrast {:.4}",
        t.path.display(),
        t.mean,
        t.contrast
    )
}

fn print_texture(t: &TextureSummary) {
    println!("{}", summary(t));
}

fn print_set(s: &ToneSetSummary) {
    for t in &s.tones {
        print_texture(t);
    }
    print_steps(s);
}

fn print_steps(s: &ToneSetSummary) {
    let steps: Vec<String> = s.steps().iter().map(|d| format!("{d:.4}")).collect();
    println!("mean steps: {}", steps.join(" "));
}
