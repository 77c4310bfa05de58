//! `shadetree gif FRAMES... -o OUT.gif [--fps N]`: rendered frames (PNG, in the order given)
//! become one looping animated GIF, so a turntable can go straight into a README.
//!
//! Every frame must have the size of the first. All frames share one global palette: a
//! palette per frame re-quantises the same wall to a slightly different colour every frame,
//! which shows as shimmer in a slow time-lapse. The palette is exact when the sequence has at
//! most 256 colours, else NeuQuant trained on every frame's pixels (a bounded sample of
//! each). Frames are read twice (once for the palette, once to index them) so memory stays
//! one frame whatever the length. The GIF is encoded in memory, written to a temporary name
//! beside OUT and renamed.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use color_quant::NeuQuant;
use image::RgbaImage;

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
    #[error("frame `{file}` is {got:?} pixels; a GIF is at most 65535 pixels each way")]
    TooLarge { file: PathBuf, got: (u32, u32) },
    #[error("cannot write `{file}`: {problem}")]
    Write { file: PathBuf, problem: String },
}

/// Pixels with alpha below this are the GIF's transparent index.
const OPAQUE: u8 = 128;
/// At most this many pixels of each frame train NeuQuant (evenly strided).
const SAMPLE_PER_FRAME: usize = 1 << 16;

/// The sequence's one palette: its colours and how a pixel finds its index.
enum Palette {
    /// Every colour of the sequence, sorted; index = position.
    Exact(Vec<[u8; 3]>),
    Quantised(Box<NeuQuant>),
}

impl Palette {
    fn rgb(&self) -> Vec<u8> {
        match self {
            Palette::Exact(c) => c.iter().flatten().copied().collect(),
            Palette::Quantised(q) => q.color_map_rgb(),
        }
    }

    fn len(&self) -> usize {
        self.rgb().len() / 3
    }

    fn index(&self, p: [u8; 4]) -> u8 {
        match self {
            // Every colour of the sequence is in its exact palette, unless a frame changed
            // between the palette pass and this one: then a neighbour in the sorted list.
            Palette::Exact(c) => match c.binary_search(&[p[0], p[1], p[2]]) {
                Ok(i) => i as u8,
                Err(i) => i.min(c.len().saturating_sub(1)) as u8,
            },
            Palette::Quantised(q) => q.index_of(&[p[0], p[1], p[2], 255]) as u8,
        }
    }
}

/// Reads every frame once, checking sizes, and returns the size and the shared palette with
/// whether a transparent index is needed.
fn palette_of(frames: &[PathBuf]) -> Result<((u32, u32), Palette, bool), GifError> {
    let mut size = None;
    let mut exact: BTreeMap<[u8; 3], ()> = BTreeMap::new();
    let mut too_many = false;
    let mut sample: Vec<u8> = Vec::new();
    let mut transparent = false;
    for path in frames {
        let img = read_frame(path, &mut size)?;
        let opaque: Vec<[u8; 4]> = img
            .pixels()
            .map(|p| p.0)
            .filter(|p| {
                let o = p[3] >= OPAQUE;
                transparent |= !o;
                o
            })
            .collect();
        if !too_many {
            exact.extend(opaque.iter().map(|p| ([p[0], p[1], p[2]], ())));
            too_many = exact.len() > 256;
        }
        let stride = opaque.len().div_ceil(SAMPLE_PER_FRAME).max(1);
        for p in opaque.iter().step_by(stride) {
            sample.extend([p[0], p[1], p[2], 255]);
        }
    }
    let room = if transparent { 255 } else { 256 };
    let palette = if exact.len() <= room {
        Palette::Exact(exact.into_keys().collect())
    } else {
        Palette::Quantised(Box::new(NeuQuant::new(10, room, &sample)))
    };
    let size = size.expect("frames is not empty");
    Ok((size, palette, transparent))
}

/// One frame as RGBA, checked against the first frame's size (which it sets when `None`).
fn read_frame(path: &Path, size: &mut Option<(u32, u32)>) -> Result<RgbaImage, GifError> {
    let img = crate::io::read_image(path)?.into_rgba8();
    let got = img.dimensions();
    if got.0 > u16::MAX as u32 || got.1 > u16::MAX as u32 {
        return Err(GifError::TooLarge {
            file: path.to_path_buf(),
            got,
        });
    }
    let want = *size.get_or_insert(got);
    if got != want {
        return Err(GifError::Size {
            file: path.to_path_buf(),
            got,
            want,
        });
    }
    Ok(img)
}

/// The GIF delay of one frame in hundredths of a second.
fn delay(fps: u32) -> u16 {
    ((100.0 / fps as f64).round() as u16).max(1)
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
    let ((w, h), palette, transparent) = palette_of(frames)?;
    let clear = transparent.then_some(palette.len() as u8);
    let mut table = palette.rgb();
    if clear.is_some() {
        table.extend([0, 0, 0]);
    }
    // Encoded in memory (a turntable is a few MB at most) so write errors are never lost in
    // a flush on drop.
    let mut bytes = Vec::new();
    {
        let mut encoder =
            gif::Encoder::new(&mut bytes, w as u16, h as u16, &table).map_err(|e| write_err(&e))?;
        encoder
            .set_repeat(gif::Repeat::Infinite)
            .map_err(|e| write_err(&e))?;
        let mut size = Some((w, h));
        for path in frames {
            let img = read_frame(path, &mut size)?;
            let indices: Vec<u8> = img
                .pixels()
                .map(|p| match clear {
                    Some(c) if p.0[3] < OPAQUE => c,
                    _ => palette.index(p.0),
                })
                .collect();
            let mut frame = gif::Frame::from_indexed_pixels(w as u16, h as u16, indices, clear);
            frame.delay = delay(fps);
            // Each frame replaces the last whole, so a transparent pixel shows no earlier frame.
            frame.dispose = gif::DisposalMethod::Background;
            encoder.write_frame(&frame).map_err(|e| write_err(&e))?;
        }
        // The encoder writes the GIF trailer when dropped, at the end of this block.
    }
    crate::io::write_atomic(out, |w| w.write_all(&bytes)).map_err(|e| write_err(&e))
}

/// The `gif` command: 0 on success, 1 on bad frames or a failed write, 2 for an output that
/// cannot be replaced (a device, a symlink, read-only, one of the frames).
pub fn run(frames: &[PathBuf], out: &Path, fps: u32) -> u8 {
    let inputs = frames.iter().map(PathBuf::as_path);
    if let Err(e) = crate::io::check_output_apart(out, inputs) {
        crate::cli::colour::eprint_error(&format!("-o: {e}"));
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
            crate::cli::colour::eprint_error(&e.to_string());
            1
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn delays_round_to_hundredths() {
        assert_eq!(delay(10), 10);
        assert_eq!(delay(12), 8);
        assert_eq!(delay(100), 1);
        assert_eq!(delay(1), 100);
    }

    #[test]
    fn an_exact_palette_indexes_every_colour() {
        let p = Palette::Exact(vec![[0, 0, 0], [10, 20, 30], [255, 0, 0]]);
        assert_eq!(p.index([10, 20, 30, 255]), 1);
        assert_eq!(p.index([255, 0, 0, 200]), 2);
        assert_eq!(p.len(), 3);
    }
}
