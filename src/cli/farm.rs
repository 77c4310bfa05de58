//! `shadetree farm`: frame sequences on a scheduler.
//!
//! `farm slurm SCENE --frames A..B --chunks N -o PATTERN [--partition P] [render flags]`
//! prints an sbatch array script, one task per chunk, each running `render ... --chunk I/N
//! --skip-existing` (a requeued task finishes only what its first run left). `farm status
//! PATTERN` reads the sequence's manifest: done, stale or missing per frame; exit 0 only when
//! every frame is done. The manifest is untrusted input: it is checked whole before any frame
//! is reported (see `job::manifest`). See `docs/farm.md`.

use std::ffi::OsString;
use std::path::{Path, PathBuf};

use crate::job::{manifest_path, shown, Entry, FrameRange, Manifest, ManifestError, State};

use super::exit::{bad_input, bad_usage, CliError};
use super::render::{job_of, RenderArgs};

// Parsed once per process: the size of the larger variant does not matter.
#[allow(clippy::large_enum_variant)]
#[derive(clap::Subcommand, Debug)]
pub enum Farm {
    /// Print an sbatch array script rendering the frames in N chunks, one task each
    #[command(args_override_self = true)]
    Slurm(SlurmArgs),
    /// Where each frame of a sequence stands: done, stale or missing (exit 0 when all are done)
    Status {
        /// The sequence's -o (or --exr) pattern, or its .frames.json manifest
        pattern: PathBuf,
        /// The frames to report (default: the sequence last rendered)
        #[arg(long, value_name = "A..B[:STEP]")]
        frames: Option<String>,
        #[command(flatten)]
        allow: super::flags::PathArgs,
    },
}

#[derive(clap::Args, Debug)]
pub struct SlurmArgs {
    /// The scene or recipe, as for `render`
    pub scene: PathBuf,
    /// How many array tasks share the frames (equal contiguous chunks)
    #[arg(long)]
    pub chunks: u32,
    /// The Slurm partition to submit to
    #[arg(long)]
    pub partition: Option<String>,
    #[command(flatten)]
    pub render: RenderArgs,
}

pub fn run(farm: &Farm) -> u8 {
    match farm {
        Farm::Slurm(a) => match slurm(a) {
            Ok(script) => {
                print!("{script}");
                0
            }
            Err(e) => e.exit(),
        },
        Farm::Status {
            pattern, frames, ..
        } => match status(pattern, frames.as_deref()) {
            Ok(all_done) => u8::from(!all_done),
            Err(e) => e.exit(),
        },
    }
}

/// The sbatch script, after loading the job as every task will (so a bad scene, graph or
/// flag is found at submission, not on the cluster).
fn slurm(a: &SlurmArgs) -> Result<String, CliError> {
    if a.render.chunk.is_some() || a.render.tile.is_some() {
        return Err(bad_usage(
            "farm slurm gives each task its --chunk itself, and does not split frames into --tile bands",
        ));
    }
    let job = job_of(&a.scene, &a.render)?;
    let seq = super::frames::sequence_of(&job, &a.render)?.ok_or_else(|| {
        bad_usage("farm slurm splits a frame sequence: add --frames A..B (or a recipe's `frames`)")
    })?;
    if job.output.is_none() && job.exr.is_none() {
        return Err(bad_usage("no output: give -o OUT.png and/or --exr OUT.exr"));
    }
    let n = a.chunks;
    if n == 0 || u64::from(n) > seq.count() {
        return Err(bad_usage(format!(
            "--chunks {n}: frames {seq} split into 1 to {} chunks",
            seq.count()
        )));
    }
    let cwd = std::env::current_dir().map_err(|e| bad_usage(format!("no working folder: {e}")))?;
    let bin = std::env::current_exe().map_err(|e| bad_usage(format!("no program path: {e}")))?;
    let passed = passthrough(std::env::args_os().collect())?;
    let pattern = job.output.as_ref().or(job.exr.as_ref()).cloned();
    let log_dir = output_folder(pattern.as_deref().unwrap_or(Path::new("")))?;
    Ok(script(&Script {
        name: a
            .scene
            .file_stem()
            .map_or("scene".into(), |s| s.to_string_lossy().into()),
        seq,
        chunks: n,
        partition: a.partition.as_deref(),
        threads: a.render.threads,
        cwd: &cwd,
        bin: &bin,
        args: &passed,
        pattern: pattern.as_deref().unwrap_or(Path::new("")),
        log_dir: &log_dir,
    }))
}

/// The folder of the sequence's outputs, checked at submission: every task writes its frames
/// and Slurm its log there, and a missing or read-only folder would fail every array task
/// (Slurm does not make the folder of `--output`). `cli::outputs` has made a missing one.
fn output_folder(pattern: &Path) -> Result<PathBuf, CliError> {
    let dir = match pattern.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    if dir.to_string_lossy().contains("####") {
        return Err(bad_usage(format!(
            "-o `{}`: `####` names the frame in the file name, not in its folder",
            pattern.display()
        )));
    }
    if !dir.is_dir() {
        return Err(bad_usage(format!(
            "the output folder `{}` is not a folder: every array task would fail",
            dir.display()
        )));
    }
    if !writable(&dir) {
        return Err(bad_usage(format!(
            "the output folder `{}` is not writable: every array task would fail (check its permissions)",
            dir.display()
        )));
    }
    Ok(dir)
}

/// Whether this user may create files in `dir` (`access(2)` with write and search).
fn writable(dir: &Path) -> bool {
    use std::os::unix::ffi::OsStrExt;
    let Ok(c) = std::ffi::CString::new(dir.as_os_str().as_bytes()) else {
        return false;
    };
    // SAFETY: `c` is a valid NUL-terminated path for the duration of the call.
    unsafe { libc::access(c.as_ptr(), libc::W_OK | libc::X_OK) == 0 }
}

/// The command line after `farm slurm`, less the options only `farm slurm` reads, as given.
fn passthrough(argv: Vec<OsString>) -> Result<Vec<String>, CliError> {
    let argv: Vec<String> = argv
        .into_iter()
        .map(|a| {
            a.into_string()
                .map_err(|a| bad_usage(format!("{a:?} is not UTF-8")))
        })
        .collect::<Result<_, _>>()?;
    let farm = argv.iter().position(|a| a == "farm").unwrap_or(0);
    let rest = argv
        .iter()
        .skip(farm + 1)
        .skip_while(|a| *a != "slurm")
        .skip(1);
    let mut out = Vec::new();
    let mut skip_value = false;
    for a in rest {
        if std::mem::take(&mut skip_value) {
            continue;
        }
        match a.as_str() {
            "--chunks" | "--partition" => skip_value = true,
            "--skip-existing" => {}
            s if s.starts_with("--chunks=") || s.starts_with("--partition=") => {}
            _ => out.push(a.clone()),
        }
    }
    if crate::budget::current() == crate::budget::Limits::NONE
        && !out.iter().any(|a| a == "--no-limits")
    {
        out.push("--no-limits".into());
    }
    Ok(out)
}

struct Script<'a> {
    name: String,
    seq: FrameRange,
    chunks: u32,
    partition: Option<&'a str>,
    threads: Option<usize>,
    cwd: &'a Path,
    bin: &'a Path,
    args: &'a [String],
    pattern: &'a Path,
    /// Where Slurm writes each task's log.
    log_dir: &'a Path,
}

fn script(s: &Script<'_>) -> String {
    let name: String = s
        .name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "._-".contains(c) {
                c
            } else {
                '_'
            }
        })
        .collect();
    let cwd = quote(&s.cwd.to_string_lossy());
    let mut out = format!(
        "#!/bin/bash\n\
         # shadetree: frames {seq} of {scene} in {n} chunks, one Slurm array task each.\n\
         # Submit with `sbatch FILE`; see progress with `shadetree farm status {pattern}`.\n\
         # Each task passes --skip-existing: a task run again renders only what is not finished.\n\
         #SBATCH --job-name=shadetree-{name}\n\
         #SBATCH --array=1-{n}\n\
         #SBATCH --chdir={cwd}\n\
         #SBATCH --output={log}\n",
        seq = s.seq,
        scene = s.name,
        n = s.chunks,
        pattern = quote(&s.pattern.to_string_lossy()),
        log = quote(
            &s.log_dir
                .join(format!("shadetree-{name}-%A_%a.log"))
                .to_string_lossy()
        ),
    );
    if let Some(p) = s.partition {
        out.push_str(&format!("#SBATCH --partition={}\n", quote(p)));
    }
    if let Some(t) = s.threads {
        out.push_str(&format!("#SBATCH --cpus-per-task={t}\n"));
    }
    let args: Vec<String> = s.args.iter().map(|a| quote(a)).collect();
    out.push_str(&format!(
        "set -eu\ncd {cwd}\nexec {bin} render {args} --chunk \"$((SLURM_ARRAY_TASK_ID))/{n}\" --skip-existing\n",
        bin = quote(&s.bin.to_string_lossy()),
        args = args.join(" "),
        n = s.chunks,
    ));
    out
}

/// `word` as one shell word: as is when it holds only safe characters, else single-quoted.
fn quote(word: &str) -> String {
    let safe = |c: char| c.is_ascii_alphanumeric() || "-_./=:,+@%".contains(c);
    if !word.is_empty() && word.chars().all(safe) {
        word.to_string()
    } else {
        format!("'{}'", word.replace('\'', r"'\''"))
    }
}

/// Prints each frame's state and a summary; returns whether every frame is done (exit 0, else
/// 1). A bad manifest is an input error (exit 1), frames over the budget a usage error (2),
/// found before any frame is listed.
fn status(pattern: &Path, frames: Option<&str>) -> Result<bool, CliError> {
    let path = if pattern.to_string_lossy().ends_with(".frames.json") {
        pattern.to_path_buf()
    } else {
        manifest_path(pattern)
    };
    let flag = frames
        .map(FrameRange::parse)
        .transpose()
        .map_err(|e| bad_usage(format!("--frames {e}")))?;
    let m = Manifest::load(&path).map_err(bad_input)?;
    let (seq, what) = match (flag, m.sequence) {
        (Some(f), _) => (f, format!("--frames {}", frames.unwrap_or_default())),
        (None, Some(s)) => (s, format!("the sequence {s} of `{}`", path.display())),
        (None, None) => {
            return Err(bad_input(format!(
                "no frame of `{}` is recorded (no manifest `{}`); give --frames to list the frames",
                pattern.display(),
                path.display()
            )))
        }
    };
    let states = m
        .status(&path, seq, &what, &crate::io::current())
        .map_err(|e| match e {
            ManifestError::Budget(e) => bad_usage(e),
            e => bad_input(e),
        })?;
    let mut counts = [0usize; 3];
    let mut settings = std::collections::BTreeSet::new();
    for (f, s) in &states {
        println!("{}", line(*f, s));
        let i = match s {
            State::Done(e) => {
                settings.extend(m.inputs.get(&e.inputs).map(|i| &i.settings));
                0
            }
            State::Stale(..) => 1,
            State::Missing(_) => 2,
        };
        counts[i] += 1;
    }
    println!(
        "{} frames: {} done, {} stale, {} missing",
        states.len(),
        counts[0],
        counts[1],
        counts[2]
    );
    if settings.len() > 1 {
        println!(
            "note: the done frames were rendered with {} different settings",
            settings.len()
        );
    }
    Ok(counts[0] == states.len())
}

fn line(frame: i64, s: &State<'_>) -> String {
    let file = |e: &Entry| {
        e.png
            .as_ref()
            .or(e.exr.as_ref())
            .map_or(String::new(), |o| shown(&o.file))
    };
    match s {
        State::Done(e) => format!(
            "{frame:>6}  done     {}  {:.2} s  {} spp",
            file(e),
            e.seconds,
            e.samples
        ),
        State::Stale(e, changed) => {
            let names: Vec<String> = changed.iter().map(|p| shown(p)).collect();
            format!(
                "{frame:>6}  stale    {}  changed: {}",
                file(e),
                names.join(", ")
            )
        }
        State::Missing(why) => format!("{frame:>6}  missing  ({why})"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn words_are_quoted_only_when_the_shell_would_split_or_expand_them() {
        assert_eq!(quote("out/f-1.png"), "out/f-1.png");
        assert_eq!(quote("out/f####.png"), "'out/f####.png'");
        assert_eq!(quote("a b"), "'a b'");
        assert_eq!(quote("it's"), r"'it'\''s'");
        assert_eq!(quote("$HOME"), "'$HOME'");
        assert_eq!(quote(""), "''");
    }

    #[test]
    fn only_the_farm_options_are_left_out() {
        let argv = |s: &str| s.split(' ').map(OsString::from).collect::<Vec<_>>();
        let got = passthrough(argv(
            "st farm slurm s.toml --chunks 4 --frames 0..11 --partition=debug -o o####.png --spp 2 --skip-existing",
        ))
        .unwrap();
        assert_eq!(
            got,
            [
                "s.toml",
                "--frames",
                "0..11",
                "-o",
                "o####.png",
                "--spp",
                "2"
            ]
        );
    }
}
