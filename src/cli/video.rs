//! `shadetree video FRAMES... -o OUT.mp4|OUT.webm [--fps N]`: rendered frames (PNG, in the
//! order given) become a video through `ffmpeg`: H.264 in MP4, or VP9 in WebM, chosen by
//! OUT's extension.
//!
//! The frames are read here (through the path policy, sizes checked against the first) and
//! piped to ffmpeg as raw RGBA, so ffmpeg opens no file of the user's. ffmpeg writes into a
//! private temporary folder; only a finished video is copied to OUT (atomically), so a
//! missing or failing ffmpeg leaves nothing behind. 4:2:0 video needs even sizes: an odd
//! width or height is padded by one row or column of the edge's colour.

use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// The command's flags.
#[derive(clap::Args, Debug)]
pub struct VideoArgs {
    /// The frames (PNG), in order
    #[arg(required = true)]
    pub frames: Vec<PathBuf>,
    /// The video: `.mp4` (H.264) or `.webm` (VP9)
    #[arg(short = 'o', long = "out", value_name = "OUT.mp4")]
    pub output: PathBuf,
    /// Frames per second (1 to 240)
    #[arg(long, default_value_t = 24, value_parser = clap::value_parser!(u32).range(1..=240))]
    fps: u32,
    /// The ffmpeg to run
    #[arg(long, value_name = "PATH", default_value = "ffmpeg")]
    ffmpeg: PathBuf,
}

/// Why no video came out.
#[derive(Debug, thiserror::Error)]
enum VideoError {
    #[error("frame {0}")]
    Frame(#[from] crate::io::ImageError),
    #[error("frame `{file}` is {got:?} pixels but the first frame is {want:?}")]
    Size {
        file: PathBuf,
        got: (u32, u32),
        want: (u32, u32),
    },
    #[error(
        "cannot run `{ffmpeg}`: {problem}\n  hint: install ffmpeg (Debian: `apt-get install \
         ffmpeg`), name it with --ffmpeg PATH, or make a GIF with `shadetree gif`"
    )]
    Missing { ffmpeg: PathBuf, problem: String },
    #[error("`{ffmpeg}` failed ({status}): {log}")]
    Failed {
        ffmpeg: PathBuf,
        status: String,
        log: String,
    },
    #[error("cannot write `{file}`: {problem}")]
    Write { file: PathBuf, problem: String },
}

impl VideoError {
    /// 1 for bad frames, 3 when the video could not be encoded or written.
    fn code(&self) -> u8 {
        match self {
            VideoError::Frame(_) | VideoError::Size { .. } => 1,
            _ => 3,
        }
    }
}

/// The container and encoder for OUT's extension.
fn codec(out: &Path) -> Option<(&'static str, &'static [&'static str])> {
    let ext = out.extension()?.to_str()?.to_ascii_lowercase();
    match ext.as_str() {
        "mp4" => Some((
            "mp4",
            &[
                "-c:v",
                "libx264",
                "-crf",
                "18",
                "-preset",
                "medium",
                "-movflags",
                "+faststart",
            ],
        )),
        "webm" => Some(("webm", &["-c:v", "libvpx-vp9", "-crf", "30", "-b:v", "0"])),
        _ => None,
    }
}

/// A folder of our own under the system's temporary folder, removed when dropped.
struct Scratch(PathBuf);

impl Scratch {
    fn new() -> std::io::Result<Scratch> {
        use std::sync::atomic::{AtomicU64, Ordering};
        static N: AtomicU64 = AtomicU64::new(0);
        loop {
            let n = N.fetch_add(1, Ordering::Relaxed);
            let dir =
                std::env::temp_dir().join(format!("shadetree-video-{}-{n}", std::process::id()));
            match std::fs::create_dir(&dir) {
                Ok(()) => return Ok(Scratch(dir)),
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
                Err(e) => return Err(e),
            }
        }
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// The frame at `path` as RGBA bytes, checked against the first frame's size.
fn frame(path: &Path, want: (u32, u32)) -> Result<Vec<u8>, VideoError> {
    let img = crate::io::read_image(path)?.into_rgba8();
    if img.dimensions() != want {
        return Err(VideoError::Size {
            file: path.to_path_buf(),
            got: img.dimensions(),
            want,
        });
    }
    Ok(img.into_raw())
}

/// Encodes the frames with ffmpeg into `scratch`, returning the video's bytes.
fn encode(
    a: &VideoArgs,
    format: &str,
    args: &[&str],
    scratch: &Path,
) -> Result<Vec<u8>, VideoError> {
    let first = crate::io::read_image(&a.frames[0])?;
    let (w, h) = (first.width(), first.height());
    drop(first);
    let file = scratch.join(format!("video.{format}"));
    let size = format!("{w}x{h}");
    let fps = a.fps.to_string();
    let mut cmd = Command::new(&a.ffmpeg);
    cmd.args(["-hide_banner", "-loglevel", "error", "-nostats", "-y"])
        .args([
            "-f", "rawvideo", "-pix_fmt", "rgba", "-s", &size, "-r", &fps,
        ])
        .args(["-i", "-", "-an"])
        .args([
            "-vf",
            "pad=ceil(iw/2)*2:ceil(ih/2)*2",
            "-pix_fmt",
            "yuv420p",
        ])
        .args(args)
        // No encoder version or date in the file: the same frames give the same bytes.
        .args([
            "-map_metadata",
            "-1",
            "-fflags",
            "+bitexact",
            "-flags:v",
            "+bitexact",
        ])
        .args(["-r", &fps, "-f", format])
        .arg(&file)
        .stdin(Stdio::piped())
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    let mut child = cmd.spawn().map_err(|e| VideoError::Missing {
        ffmpeg: a.ffmpeg.clone(),
        problem: e.to_string(),
    })?;
    // ffmpeg's log is read on its own thread so a chatty ffmpeg never blocks on a full pipe
    // while we are blocked writing its input.
    let mut err = child.stderr.take().expect("stderr is piped");
    let log = std::thread::spawn(move || {
        let mut s = String::new();
        let _ = err.read_to_string(&mut s);
        s
    });
    let mut stdin = child.stdin.take().expect("stdin is piped");
    let mut fed = Ok(());
    for path in &a.frames {
        match frame(path, (w, h)) {
            // A write fails when ffmpeg has exited; its status and log say why.
            Ok(bytes) => {
                if stdin.write_all(&bytes).is_err() {
                    break;
                }
            }
            Err(e) => {
                fed = Err(e);
                break;
            }
        }
    }
    drop(stdin);
    let status = child.wait().map_err(|e| VideoError::Missing {
        ffmpeg: a.ffmpeg.clone(),
        problem: e.to_string(),
    })?;
    let log = log.join().unwrap_or_default();
    fed?;
    if !status.success() {
        let log = crate::io::escape_line(log.trim());
        return Err(VideoError::Failed {
            ffmpeg: a.ffmpeg.clone(),
            status: status.to_string(),
            log: if log.is_empty() {
                "no message".into()
            } else {
                log.into_owned()
            },
        });
    }
    std::fs::read(&file).map_err(|e| VideoError::Failed {
        ffmpeg: a.ffmpeg.clone(),
        status: status.to_string(),
        log: format!("it wrote no video ({e})"),
    })
}

fn write_video(a: &VideoArgs, format: &str, args: &[&str]) -> Result<(), VideoError> {
    let write_err = |e: &dyn std::fmt::Display| VideoError::Write {
        file: a.output.clone(),
        problem: e.to_string(),
    };
    let scratch = Scratch::new().map_err(|e| write_err(&e))?;
    let bytes = encode(a, format, args, &scratch.0)?;
    crate::io::write_atomic(&a.output, |w| w.write_all(&bytes)).map_err(|e| write_err(&e))
}

/// The `video` command: 0 on success, 1 on bad frames, 2 for an output that is not `.mp4` or
/// `.webm` or cannot be replaced, 3 when ffmpeg is missing or fails.
pub fn run(a: &VideoArgs) -> u8 {
    let Some((format, args)) = codec(&a.output) else {
        crate::cli::colour::eprint_error(&format!(
            "-o `{}`: name an .mp4 (H.264) or a .webm (VP9) file",
            a.output.display()
        ));
        return 2;
    };
    let inputs = a.frames.iter().map(PathBuf::as_path);
    if let Err(e) = crate::io::check_output_apart(&a.output, inputs) {
        crate::cli::colour::eprint_error(&format!("-o: {e}"));
        return 2;
    }
    match write_video(a, format, args) {
        Ok(()) => {
            println!(
                "wrote {} ({} frames at {} fps)",
                a.output.display(),
                a.frames.len(),
                a.fps
            );
            0
        }
        Err(e) => {
            crate::cli::colour::eprint_error(&e.to_string());
            e.code()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_extension_chooses_the_codec() {
        assert_eq!(codec(Path::new("a/b.mp4")).unwrap().0, "mp4");
        assert_eq!(codec(Path::new("b.WEBM")).unwrap().0, "webm");
        assert!(codec(Path::new("b.gif")).is_none());
        assert!(codec(Path::new("b")).is_none());
    }
}
