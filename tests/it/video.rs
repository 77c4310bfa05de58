//! `shadetree video`: frames through ffmpeg into MP4 (H.264) and WebM (VP9), read back with
//! ffprobe; a missing or failing ffmpeg and a bad extension are clear errors that leave no
//! file behind.

use std::path::Path;
use std::process::{Command, Output};

use image::{Rgb, RgbImage};

use crate::support::skip::cannot_run;

const BIN: &str = env!("CARGO_BIN_EXE_shadetree");

fn shadetree(args: &[&str]) -> Output {
    Command::new(BIN).args(args).output().unwrap()
}

/// `n` frames of 64x48, a bar moving across.
fn frames(dir: &Path, n: u32) -> Vec<String> {
    (0..n)
        .map(|i| {
            let p = dir.join(format!("f{i:02}.png"));
            RgbImage::from_fn(64, 48, |x, _| {
                if x / 8 == i % 8 {
                    Rgb([250, 200, 40])
                } else {
                    Rgb([30, 60, 120])
                }
            })
            .save(&p)
            .unwrap();
            p.to_str().unwrap().to_string()
        })
        .collect()
}

fn have(tool: &str) -> bool {
    let found = Command::new(tool).arg("-version").output().is_ok();
    if !found {
        cannot_run(&format!("{tool} is not installed"));
    }
    found
}

/// ffprobe's codec, width, height and counted frames of the first video stream.
fn probe(file: &Path) -> String {
    let o = Command::new("ffprobe")
        .args(["-v", "error", "-count_frames", "-select_streams", "v:0"])
        .args([
            "-show_entries",
            "stream=codec_name,width,height,nb_read_frames",
        ])
        .args(["-of", "csv=p=0"])
        .arg(file)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8(o.stdout).unwrap().trim().to_string()
}

fn video(frames: &[String], out: &Path, extra: &[&str]) -> Output {
    let mut args = vec!["video"];
    args.extend(frames.iter().map(String::as_str));
    args.extend(["-o", out.to_str().unwrap(), "--fps", "12"]);
    args.extend(extra);
    shadetree(&args)
}

#[test]
fn frames_round_trip_through_mp4_and_webm() {
    if !have("ffmpeg") || !have("ffprobe") {
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let f = frames(tmp.path(), 10);
    for (name, codec) in [("out.mp4", "h264"), ("out.webm", "vp9")] {
        let out = tmp.path().join(name);
        let o = video(&f, &out, &[]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        assert_eq!(probe(&out), format!("{codec},64,48,10"), "{name}");
    }
    // Odd sizes are padded to even ones (4:2:0).
    let odd: Vec<String> = (0..3)
        .map(|i| {
            let p = tmp.path().join(format!("odd{i}.png"));
            RgbImage::from_pixel(33, 21, Rgb([i * 80, 90, 10]))
                .save(&p)
                .unwrap();
            p.to_str().unwrap().to_string()
        })
        .collect();
    let out = tmp.path().join("odd.mp4");
    let o = video(&odd, &out, &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(probe(&out), "h264,34,22,3");
}

#[test]
fn a_missing_or_failing_ffmpeg_is_named_and_writes_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let f = frames(tmp.path(), 3);
    let out = tmp.path().join("out.mp4");
    let o = video(&f, &out, &["--ffmpeg", "/no/such/ffmpeg"]);
    assert_eq!(o.status.code(), Some(3));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("cannot run `/no/such/ffmpeg`") && err.contains("apt-get install ffmpeg"),
        "{err}"
    );
    assert!(!out.exists());
    // An ffmpeg that exits at once with a failure (here `false`).
    let o = video(&f, &out, &["--ffmpeg", "false"]);
    assert_eq!(o.status.code(), Some(3));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("`false` failed"), "{err}");
    assert!(!out.exists());
    // Nothing left in the folder but the frames.
    let left = std::fs::read_dir(tmp.path()).unwrap().count();
    assert_eq!(left, 3);
}

#[test]
fn bad_outputs_and_frames_are_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let mut f = frames(tmp.path(), 2);
    let o = video(&f, &tmp.path().join("out.avi"), &[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains(".mp4 (H.264) or a .webm"));
    let big = tmp.path().join("big.png");
    RgbImage::new(32, 32).save(&big).unwrap();
    f.push(big.to_str().unwrap().to_string());
    let out = tmp.path().join("out.mp4");
    // A frame of another size is an input error, whether or not ffmpeg is there.
    let o = video(&f, &out, &[]);
    let err = String::from_utf8_lossy(&o.stderr);
    if o.status.code() == Some(3) && err.contains("cannot run") {
        return;
    }
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("big.png") && err.contains("(32, 32)"), "{err}");
    assert!(!out.exists());
}
