//! What a render job asks for, checked before anything is allocated: the resource budget
//! (frame size, samples, threads, light samples; the frames of a call are counted where the
//! sequence is split, in `sequence.rs`), finite numbers, and outputs the path policy allows.
//! Every refusal names the limit or the flag.

use std::path::Path;

use crate::budget::{check, Limit};
use crate::io;
use crate::scene::{CameraChoice, SceneLight};

use super::error::JobError;
use super::recipe::Job;

/// Checks `job` (with `time`, the `--time` flag) before it starts.
pub(crate) fn check_job(job: &Job, time: Option<f32>) -> Result<(), JobError> {
    budget(job).map_err(JobError::budget)?;
    numbers(job, time).map_err(JobError::usage)?;
    outputs(job.output.as_deref(), job.exr.as_deref()).map_err(JobError::usage)
}

/// The job's frame size, samples, threads, frames and light samples against the budget.
pub fn budget(job: &Job) -> Result<(), String> {
    let s = &job.settings;
    if s.spp == 0 {
        return Err("samples per pixel (--spp or `spp =`) must be at least 1".into());
    }
    let pixels = u64::from(s.width) * u64::from(s.height);
    let size = format!("a {} x {} frame", s.width, s.height);
    check(Limit::FramePixels, pixels, size).map_err(|e| e.to_string())?;
    check(Limit::Spp, s.spp.into(), "--spp").map_err(|e| e.to_string())?;
    if let Some(t) = s.threads {
        check(Limit::Threads, t as u64, "--threads").map_err(|e| e.to_string())?;
    }
    for l in &job.lights {
        if let SceneLight::Area(a) = l {
            let what = format!("light '{}' samples", a.name);
            check(Limit::LightSamples, a.samples.into(), what).map_err(|e| e.to_string())?;
        }
    }
    Ok(())
}

/// Numbers that must be finite (a NaN time indexes animation keys with garbage).
fn numbers(job: &Job, time: Option<f32>) -> Result<(), String> {
    if let Some(t) = time.filter(|t| !t.is_finite()) {
        return Err(format!(
            "--time must be a finite number of seconds, not {t}"
        ));
    }
    if !job.fps.is_finite() || job.fps <= 0.0 {
        return Err(format!("fps must be a positive number, not {}", job.fps));
    }
    if let Some((a, b)) = job.frames.filter(|(a, b)| a > b) {
        return Err(format!(
            "frames {a}..{b} run backwards; write A..B with A <= B"
        ));
    }
    for t in &job.tracks {
        let s = &t.sampler;
        if let Some(f) = s.times.iter().chain(&s.values).find(|x| !x.is_finite()) {
            return Err(format!("an animate key holds {f}, not a finite number"));
        }
    }
    if let CameraChoice::LookAt { fov, .. } = job.camera {
        if !(fov.is_finite() && fov > 0.0 && fov < 180.0) {
            return Err(format!(
                "camera fov must be between 0 and 180 degrees, not {fov}"
            ));
        }
    }
    Ok(())
}

/// Outputs (`-o`, `--exr`): the right extension, distinct files, and targets the policy may
/// replace.
pub fn outputs(output: Option<&Path>, exr: Option<&Path>) -> Result<(), String> {
    if let (Some(png), Some(exr)) = (output, exr) {
        if io::same_file(png, exr) {
            return Err(format!(
                "-o and --exr name the same file `{}`",
                png.display()
            ));
        }
    }
    let named = [(output, "png", "-o"), (exr, "exr", "--exr")];
    for (path, ext, flag) in named {
        let Some(p) = path else { continue };
        let got = p
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        if got.as_deref() != Some(ext) {
            return Err(format!(
                "{flag} `{}`: the file name must end in .{ext}",
                p.display()
            ));
        }
        // A frame pattern names files of its own; each is checked again as it is written.
        if !p.to_string_lossy().contains('#') {
            io::check_output(p).map_err(|e| e.to_string())?;
        }
    }
    Ok(())
}

/// A recipe's own `output`/`exr` must stay under the recipe's folder, unless `-o`/`--exr`
/// (`overridden`: png, exr) replace them.
pub fn recipe_outputs(recipe: &Path, job: &Job, overridden: [bool; 2]) -> Result<(), JobError> {
    for (p, over) in [&job.output, &job.exr].into_iter().zip(overridden) {
        if let (Some(p), false) = (p, over) {
            io::output_within(recipe, p).map_err(JobError::usage)?;
        }
    }
    Ok(())
}

/// `--frames A..B` over several frames needs `####` in `-o`/`--exr`, else one file would be
/// overwritten frame after frame (the `composite` command's outputs; `render` checks its
/// own in `sequence.rs`).
pub fn frame_names(
    frames: Option<&str>,
    outputs: [(Option<&Path>, &str); 2],
) -> Result<(), JobError> {
    let Some((a, b)) = frames.and_then(|f| f.split_once("..")) else {
        return Ok(());
    };
    if a.trim() == b.trim() {
        return Ok(());
    }
    for (path, flag) in outputs {
        if let Some(p) = path.filter(|p| !p.to_string_lossy().contains('#')) {
            return Err(JobError::usage(format!(
                "{flag} `{}`: several frames need `####` in the name (replaced by the frame number)",
                p.display()
            )));
        }
    }
    Ok(())
}
