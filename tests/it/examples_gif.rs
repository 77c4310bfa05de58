//! `shadetree gif`: frames in, a looping GIF out with one frame per input at the asked rate;
//! bad inputs exit 1 naming the file and leave no output behind.

use std::path::Path;
use std::process::{Command, Output};

use image::codecs::gif::GifDecoder;
use image::{AnimationDecoder, Rgb, RgbImage};

const BIN: &str = env!("CARGO_BIN_EXE_shadetree");

fn shadetree(args: &[&str]) -> Output {
    Command::new(BIN).args(args).output().unwrap()
}

fn frame(dir: &Path, name: &str, w: u32, h: u32, grey: u8) -> String {
    let p = dir.join(name);
    RgbImage::from_pixel(w, h, Rgb([grey; 3])).save(&p).unwrap();
    p.to_str().unwrap().to_string()
}

#[test]
fn frames_become_a_gif_with_one_frame_each_at_the_given_rate() {
    let tmp = tempfile::tempdir().unwrap();
    let frames: Vec<String> = [0u8, 128, 255]
        .iter()
        .enumerate()
        .map(|(i, &g)| frame(tmp.path(), &format!("f{i}.png"), 8, 6, g))
        .collect();
    let out = tmp.path().join("out.gif");
    let mut args = vec!["gif"];
    args.extend(frames.iter().map(String::as_str));
    args.extend(["-o", out.to_str().unwrap(), "--fps", "10"]);
    let o = shadetree(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let file = std::io::BufReader::new(std::fs::File::open(&out).unwrap());
    let decoded = GifDecoder::new(file)
        .unwrap()
        .into_frames()
        .collect_frames()
        .unwrap();
    assert_eq!(decoded.len(), 3);
    for (f, want) in decoded.iter().zip([0u8, 128, 255]) {
        assert_eq!(f.buffer().dimensions(), (8, 6));
        assert_eq!(f.buffer().get_pixel(3, 3).0, [want, want, want, 255]);
        // 10 fps = 100 ms a frame.
        assert_eq!(f.delay().numer_denom_ms(), (100, 1));
    }
    assert!(!tmp.path().join("out.gif.partial").exists());
}

#[test]
fn a_frame_of_another_size_exits_1_naming_it() {
    let tmp = tempfile::tempdir().unwrap();
    let a = frame(tmp.path(), "a.png", 8, 6, 10);
    let b = frame(tmp.path(), "b.png", 6, 8, 10);
    let out = tmp.path().join("out.gif");
    let o = shadetree(&["gif", &a, &b, "-o", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("b.png") && err.contains("(6, 8)"), "{err}");
    assert!(!out.exists());
}

#[test]
fn a_missing_frame_and_a_bad_rate_exit_1() {
    let tmp = tempfile::tempdir().unwrap();
    let a = frame(tmp.path(), "a.png", 4, 4, 10);
    let out = tmp.path().join("out.gif");
    let out_s = out.to_str().unwrap();
    let o = shadetree(&["gif", &a, "nope.png", "-o", out_s]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("nope.png"));
    let o = shadetree(&["gif", &a, "-o", out_s, "--fps", "0"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--fps 0"));
    assert!(!out.exists());
}

/// A slow fade over more colours than a GIF frame holds: with one palette per frame the same
/// pixel colour would be quantised differently frame to frame (shimmer). One global palette,
/// no local ones, and an unchanged pixel keeps its decoded colour across frames.
#[test]
fn all_frames_share_one_global_palette() {
    let tmp = tempfile::tempdir().unwrap();
    let frames: Vec<String> = (0..4u32)
        .map(|i| {
            let p = tmp.path().join(format!("f{i}.png"));
            // The left half is the same 32x32 gradient (1024 colours) in every frame; the
            // right half brightens a little each frame.
            RgbImage::from_fn(64, 32, |x, y| {
                if x < 32 {
                    Rgb([(x * 8) as u8, (y * 8) as u8, 96])
                } else {
                    Rgb([(x * 4) as u8, 40 + (i * 10) as u8, (y * 8) as u8])
                }
            })
            .save(&p)
            .unwrap();
            p.to_str().unwrap().to_string()
        })
        .collect();
    let out = tmp.path().join("out.gif");
    let mut args = vec!["gif"];
    args.extend(frames.iter().map(String::as_str));
    args.extend(["-o", out.to_str().unwrap()]);
    let o = shadetree(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut opts = gif::DecodeOptions::new();
    opts.set_color_output(gif::ColorOutput::Indexed);
    let mut d = opts.read_info(std::fs::File::open(&out).unwrap()).unwrap();
    let global = d.global_palette().map(<[u8]>::len);
    assert_eq!(global, Some(256 * 3), "a full global palette");
    let mut left_halves = Vec::new();
    while let Some(f) = d.read_next_frame().unwrap() {
        assert!(f.palette.is_none(), "a frame carries its own palette");
        let idx: Vec<u8> = (0..32)
            .flat_map(|y| (0..32).map(move |x| (x, y)))
            .map(|(x, y)| f.buffer[y * 64 + x])
            .collect();
        left_halves.push(idx);
    }
    assert_eq!(left_halves.len(), 4);
    assert!(left_halves.windows(2).all(|w| w[0] == w[1]));
}
