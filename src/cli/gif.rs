//! `shadetree gif FRAMES... -o OUT.gif [--fps N]`: rendered frames (PNG, in the order given)
//! become one looping animated GIF, so a turntable can go straight into a README.
//!
//! Every frame must have the size of the first. Each frame gets its own 256-colour palette
//! (NeuQuant), which keeps charcoal grain intact better than one shared palette would. The
//! GIF is encoded in memory, written to a temporary name beside OUT and renamed.

use std::path::{Path, PathBuf};

use image::codecs::gif::{GifEncoder, Repeat};
use image::{Delay, Frame};

/// Why a GIF could not be made.
#[derive(Debug, thiserror::Error)]
pub enum GifError {
    #[error("no frames given")]
    NoFrames,
    #[error("--fps {0}: GIF frame delays need 1 to 100 frames per second")]
    Fps(u32),
    #[error("frame {0}")]
    Frame(#[from] crate::io::ImageError),
    #[error("frame `{file}` is {got:?} pixels but the first frame is {want:?}")]
    Size {
        file: PathBuf,
        got: (u32, u32),
        want: (u32, u32),
    },
    #[error("cannot write `{file}`: {problem}")]
    Write { file: PathBuf, problem: String },
}

/// Encodes `frames` into a looping GIF at `out`, `fps` frames per second.
pub fn write_gif(frames: &[PathBuf], out: &Path, fps: u32) -> Result<(), GifError> {
    if frames.is_empty() {
        return Err(GifError::NoFrames);
    }
    if !(1..=100).contains(&fps) {
        return Err(GifError::Fps(fps));
    }
    let write_err = |e: &dyn std::fmt::Display| GifError::Write {
        file: out.to_path_buf(),
        problem: e.to_string(),
    };
    // Encoded in memory (a turntable is a few MB at most) so write errors are never lost in
    // a flush on drop.
    let mut bytes = Vec::new();
    {
        let mut encoder = GifEncoder::new_with_speed(&mut bytes, 10);
        encoder
            .set_repeat(Repeat::Infinite)
            .map_err(|e| write_err(&e))?;
        let delay = Delay::from_numer_denom_ms(1000, fps);
        let mut size = None;
        for path in frames {
            let img = crate::io::read_image(path)?.into_rgba8();
            let got = img.dimensions();
            let want = *size.get_or_insert(got);
            if got != want {
                return Err(GifError::Size {
                    file: path.clone(),
                    got,
                    want,
                });
            }
            encoder
                .encode_frame(Frame::from_parts(img, 0, 0, delay))
                .map_err(|e| write_err(&e))?;
        }
        // The encoder writes the GIF trailer when dropped, at the end of this block.
    }
    crate::io::write_atomic(out, |w| w.write_all(&bytes)).map_err(|e| write_err(&e))
}

/// The `gif` command: 0 on success, 1 on bad frames or a failed write, 2 for an output that
/// cannot be replaced (a device, a symlink, read-only, one of the frames).
pub fn run(frames: &[PathBuf], out: &Path, fps: u32) -> u8 {
    let inputs = frames.iter().map(PathBuf::as_path);
    if let Err(e) = crate::io::policy::check_output_apart(out, inputs) {
        eprintln!("error: -o: {e}");
        return 2;
    }
    match write_gif(frames, out, fps) {
        Ok(()) => {
            println!(
                "wrote {} ({} frames at {fps} fps)",
                out.display(),
                frames.len()
            );
            0
        }
        Err(e) => {
            eprintln!("error: {e}");
            1
        }
    }
}
