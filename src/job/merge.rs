//! Tiles of a split frame: writing one (`--tile I/N`) and assembling them again (`merge`).
//!
//! A tile is a band of rows ([`Slice::band`](super::split::Slice::band)) rendered with the frame's own camera and
//! sampling: every sample is hashed from its full-frame pixel index, so a tile's pixels are
//! the whole frame's, bit for bit, and the assembled files equal a whole-frame render's bytes.
//!
//! An EXR tile is a standard OpenEXR partial image: the display window is the whole frame and
//! the data window the band, so any OpenEXR reader places it. A PNG cannot say where it sits,
//! so a PNG tile `NAME.png` has a sidecar `NAME.json`:
//! `{"frame_width":W,"frame_height":H,"window":{"x":0,"y":Y,"width":W,"height":h}}`.

use std::path::{Path, PathBuf};

use crate::io::{self, ExrLayer, ExrWindow, IoError, PngLayout};

use super::output::exr_layers;
use super::split::Slice;
use crate::render::Image;
use crate::render::Window;

/// Why tiles could not be assembled; every variant names the files.
#[derive(Debug, thiserror::Error)]
pub enum MergeError {
    #[error(transparent)]
    Io(#[from] IoError),
    #[error("{}: {message}", path.display())]
    Sidecar { path: PathBuf, message: String },
    #[error("`{}` is a tile of a {}x{} frame, `{}` of a {}x{} one: the tiles come from different frames",
        b.display(), fb.0, fb.1, a.display(), fa.0, fa.1)]
    Frames {
        a: PathBuf,
        fa: (u32, u32),
        b: PathBuf,
        fb: (u32, u32),
    },
    #[error("`{}` holds {window}, outside its {}x{} frame", path.display(), frame.0, frame.1)]
    Outside {
        path: PathBuf,
        window: Window,
        frame: (u32, u32),
    },
    #[error("`{}` and `{}` overlap at {window}: each pixel must come from one tile",
        a.display(), b.display())]
    Overlap {
        a: PathBuf,
        b: PathBuf,
        window: Window,
    },
    #[error(
        "no tile holds pixel ({x}, {y}) (rows {y}..{rows_end} are incomplete): is a tile missing?"
    )]
    Gap { x: u32, y: u32, rows_end: u32 },
    #[error("`{}` {what}, but `{}` {other}: tiles of one frame hold the same layers",
        b.display(), a.display())]
    Layers {
        a: PathBuf,
        b: PathBuf,
        what: String,
        other: String,
    },
}

#[derive(serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct Sidecar {
    frame_width: u32,
    frame_height: u32,
    window: Window,
}

/// `big.png` -> `big.tile2of4.png`: each tile of a frame gets its own file.
pub fn tile_path(path: &Path, slice: Slice) -> PathBuf {
    let tag = format!("tile{}of{}", slice.index(), slice.count());
    let stem = path.file_stem().unwrap_or_default().to_string_lossy();
    let name = match path.extension() {
        Some(ext) => format!("{stem}.{tag}.{}", ext.to_string_lossy()),
        None => format!("{stem}.{tag}"),
    };
    path.with_file_name(name)
}

/// The sidecar of a PNG tile: the same name ending in `.json`.
pub fn sidecar_path(png: &Path) -> PathBuf {
    png.with_extension("json")
}

/// Writes `image` (the pixels of `window` of a `frame`-sized frame) as a PNG tile and its
/// sidecar, each atomically (the sidecar last: a tile without one is unfinished).
pub fn write_png_tile(
    path: &Path,
    image: &Image,
    alpha: bool,
    frame: (u32, u32),
    window: Window,
) -> Result<(), IoError> {
    super::output::write_png(path, image, alpha)?;
    let record = Sidecar {
        frame_width: frame.0,
        frame_height: frame.1,
        window,
    };
    let text = serde_json::to_string(&record).unwrap_or_default();
    io::write_atomic(&sidecar_path(path), |w| writeln!(w, "{text}"))
}

/// Writes `image` as an EXR tile: the data window `window` of a `frame`-sized display window.
pub fn write_exr_tile(
    path: &Path,
    image: &Image,
    frame: (u32, u32),
    window: Window,
) -> Result<(), IoError> {
    let at = ExrWindow {
        frame,
        origin: (window.x, window.y),
    };
    io::write_exr_window(path, image.width, image.height, at, &exr_layers(image))
}

/// Where each tile sits; checks that they tile one frame exactly. Returns the frame size.
fn place(tiles: &[(PathBuf, (u32, u32), Window)]) -> Result<(u32, u32), MergeError> {
    let (first, frame, _) = &tiles[0];
    for (i, (path, f, w)) in tiles.iter().enumerate() {
        if f != frame {
            return Err(MergeError::Frames {
                a: first.clone(),
                fa: *frame,
                b: path.clone(),
                fb: *f,
            });
        }
        if !w.inside(f.0, f.1) {
            return Err(MergeError::Outside {
                path: path.clone(),
                window: *w,
                frame: *f,
            });
        }
        for (other, _, ow) in &tiles[..i] {
            if let Some(window) = w.overlap(ow) {
                return Err(MergeError::Overlap {
                    a: other.clone(),
                    b: path.clone(),
                    window,
                });
            }
        }
    }
    let covered: u64 = tiles.iter().map(|t| t.2.area()).sum();
    if covered < Window::full(frame.0, frame.1).area() {
        return Err(gap(tiles, *frame));
    }
    Ok(*frame)
}

/// The first pixel no tile holds (the tiles do not overlap but cover less than the frame).
fn gap(tiles: &[(PathBuf, (u32, u32), Window)], frame: (u32, u32)) -> MergeError {
    let hole = |y: u32| {
        let mut spans: Vec<(u32, u32)> = tiles
            .iter()
            .map(|t| t.2)
            .filter(|w| w.y <= y && y < w.y + w.height)
            .map(|w| (w.x, w.x + w.width))
            .collect();
        spans.sort_unstable();
        let mut x = 0;
        for (a, b) in spans {
            if a > x {
                return Some(x);
            }
            x = x.max(b);
        }
        (x < frame.0).then_some(x)
    };
    let (y, x) = (0..frame.1)
        .find_map(|y| hole(y).map(|x| (y, x)))
        .unwrap_or((0, 0));
    let rows_end = (y..frame.1).find(|&r| hole(r).is_none()).unwrap_or(frame.1);
    MergeError::Gap { x, y, rows_end }
}

/// Assembles PNG tiles (each with its sidecar) into `out`.
pub fn merge_png(tiles: &[PathBuf], out: &Path) -> Result<(), MergeError> {
    let mut read = Vec::new();
    for path in tiles {
        let side = sidecar_path(path);
        let bad = |message: String| MergeError::Sidecar {
            path: side.clone(),
            message,
        };
        let text = crate::io::Policy::anywhere()
            .read_text(&side, "a tile sidecar")
            .map_err(|e| bad(format!("{e} (every PNG tile has one, written with it)")))?;
        let s: Sidecar = serde_json::from_str(&text)
            .map_err(|e| bad(format!("{}:{}: {e}", e.line(), e.column())))?;
        let (w, h, layout, bytes) = io::read_png8(path)?;
        if (w, h) != (s.window.width, s.window.height) {
            return Err(bad(format!(
                "says {}x{} pixels, the PNG has {w}x{h}",
                s.window.width, s.window.height
            )));
        }
        read.push((
            path.clone(),
            (s.frame_width, s.frame_height),
            s.window,
            layout,
            bytes,
        ));
    }
    for r in &read[1..] {
        if r.3 != read[0].3 {
            let name = |l: PngLayout| format!("is {l:?}");
            return Err(MergeError::Layers {
                a: read[0].0.clone(),
                b: r.0.clone(),
                what: name(r.3),
                other: name(read[0].3),
            });
        }
    }
    let places: Vec<_> = read.iter().map(|r| (r.0.clone(), r.1, r.2)).collect();
    let (fw, fh) = place(&places)?;
    let layout = read[0].3;
    let ch = layout.channels();
    let mut pixels = vec![0u8; fw as usize * fh as usize * ch];
    for (_, _, win, _, bytes) in &read {
        copy_rows(&mut pixels, bytes, *win, fw, ch);
    }
    Ok(io::write_png8(out, fw, fh, layout, &pixels)?)
}

/// Copies a window's rows (`per` values a pixel) into a frame `frame_width` wide.
fn copy_rows<T: Copy>(frame: &mut [T], tile: &[T], win: Window, frame_width: u32, per: usize) {
    let row = win.width as usize * per;
    for j in 0..win.height as usize {
        let dst = ((win.y as usize + j) * frame_width as usize + win.x as usize) * per;
        frame[dst..dst + row].copy_from_slice(&tile[j * row..(j + 1) * row]);
    }
}

/// Assembles EXR tiles into `out`, every layer of them.
pub fn merge_exr(tiles: &[PathBuf], out: &Path) -> Result<(), MergeError> {
    let mut parts = Vec::new();
    for path in tiles {
        parts.push((path.clone(), io::read_exr(path)?));
    }
    let names = |p: &io::ExrPart| p.channels.iter().map(|c| c.0.clone()).collect::<Vec<_>>();
    let (first, p0) = &parts[0];
    for (path, p) in &parts[1..] {
        if names(p) != names(p0) || p.name != p0.name {
            let say = |p: &io::ExrPart| format!("has part '{}' with {:?}", p.name, names(p));
            return Err(MergeError::Layers {
                a: first.clone(),
                b: path.clone(),
                what: say(p),
                other: say(p0),
            });
        }
    }
    let places: Vec<_> = parts
        .iter()
        .map(|(path, p)| {
            let (x, y) = p.window.origin;
            let window = Window {
                x,
                y,
                width: p.width,
                height: p.height,
            };
            (path.clone(), p.window.frame, window)
        })
        .collect();
    let (fw, fh) = place(&places)?;
    let area = fw as usize * fh as usize;
    let mut channels: Vec<(String, Vec<f32>)> = names(p0)
        .into_iter()
        .map(|n| (n, vec![0.0; area]))
        .collect();
    for ((_, p), (_, _, win)) in parts.iter().zip(&places) {
        for ((_, frame), (_, tile)) in channels.iter_mut().zip(&p.channels) {
            copy_rows(frame, tile, *win, fw, 1);
        }
    }
    // Every channel under its full name in the first (unprefixed) layer reproduces the
    // names a whole frame's layers are written with.
    let layer = ExrLayer {
        name: p0.name.clone(),
        channels,
    };
    Ok(io::write_exr(out, fw, fh, &[layer])?)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(y: u32, height: u32) -> Window {
        Window {
            x: 0,
            y,
            width: 4,
            height,
        }
    }

    fn tiles(windows: &[Window]) -> Vec<(PathBuf, (u32, u32), Window)> {
        windows
            .iter()
            .enumerate()
            .map(|(i, w)| (PathBuf::from(format!("t{i}.png")), (4, 6), *w))
            .collect()
    }

    #[test]
    fn tiles_must_cover_the_frame_once() {
        assert_eq!(place(&tiles(&[at(0, 3), at(3, 3)])).unwrap(), (4, 6));
        let e = place(&tiles(&[at(0, 3), at(2, 4)]))
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            "`t0.png` and `t1.png` overlap at columns 0..4, rows 2..3: each pixel must come from one tile"
        );
        let e = place(&tiles(&[at(0, 2), at(4, 2)]))
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            "no tile holds pixel (0, 2) (rows 2..4 are incomplete): is a tile missing?"
        );
        let e = place(&tiles(&[at(0, 3), at(3, 4)]))
            .unwrap_err()
            .to_string();
        assert!(e.contains("outside its 4x6 frame"), "{e}");
        let mut t = tiles(&[at(0, 3), at(3, 3)]);
        t[1].1 = (4, 7);
        let e = place(&t).unwrap_err().to_string();
        assert!(e.contains("different frames"), "{e}");
    }

    #[test]
    fn tile_names_carry_their_place() {
        let s = Slice::parse("2/4").unwrap();
        assert_eq!(
            tile_path(Path::new("out/f0001.png"), s),
            Path::new("out/f0001.tile2of4.png")
        );
        assert_eq!(
            sidecar_path(Path::new("a.tile2of4.png")),
            Path::new("a.tile2of4.json")
        );
    }
}
