//! `shadetree merge TILES... -o OUT.png [--exr OUT.exr]`: the tiles of one frame
//! (`render --tile I/N`) assembled into the whole frame, the same bytes a whole-frame render
//! writes. PNG tiles (each with its `.json` sidecar) make `-o`, EXR tiles (every layer) make
//! `--exr`; overlapping, missing or mismatched tiles are refused.

use super::exit::{bad_usage, usage, CliError};
use std::path::{Path, PathBuf};

use crate::io::{self, IoError};
use crate::job::{merge_exr, merge_png, MergeError};

#[derive(clap::Args, Debug)]
pub struct MergeArgs {
    /// The tiles: .png files (each beside its .json sidecar) and/or .exr files
    #[arg(required = true)]
    pub tiles: Vec<PathBuf>,
    /// The assembled PNG
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// The assembled EXR, every layer of the tiles
    #[arg(long)]
    pub exr: Option<PathBuf>,
}

/// The tiles of one kind and where they go, checked before anything is read.
fn target<'a>(
    tiles: &'a [PathBuf],
    out: Option<&'a Path>,
    ext: &str,
    flag: &str,
) -> Result<Option<(Vec<PathBuf>, &'a Path)>, CliError> {
    let has = |p: &Path| {
        p.extension()
            .and_then(|e| e.to_str())
            .is_some_and(|e| e.eq_ignore_ascii_case(ext))
    };
    let mine: Vec<PathBuf> = tiles.iter().filter(|p| has(p)).cloned().collect();
    match (mine.is_empty(), out) {
        (true, None) => Ok(None),
        (true, Some(o)) => Err(bad_usage(format!(
            "{flag} `{}` is made of .{ext} tiles, and none is given",
            o.display()
        ))),
        (false, None) => Err(bad_usage(format!(
            "{} .{ext} tiles given: add {flag} OUT.{ext} for them",
            mine.len()
        ))),
        (false, Some(o)) if !has(o) => Err(bad_usage(format!(
            "{flag} `{}`: the file name must end in .{ext}",
            o.display()
        ))),
        (false, Some(o)) => {
            io::check_output_apart(o, tiles.iter().map(PathBuf::as_path)).map_err(bad_usage)?;
            Ok(Some((mine, o)))
        }
    }
}

/// Exit code of a failed merge: a bad or missing tile is an input error, a failed write 3.
fn code_of(e: &MergeError) -> u8 {
    match e {
        MergeError::Io(
            IoError::Os { .. }
            | IoError::MissingDir { .. }
            | IoError::NoFileName { .. }
            | IoError::Encode { .. }
            | IoError::InvalidImage { .. },
        ) => 3,
        _ => 1,
    }
}

pub fn run(args: &MergeArgs) -> u8 {
    for t in &args.tiles {
        let ext = t.extension().and_then(|e| e.to_str()).unwrap_or("");
        if !["png", "exr"].contains(&ext.to_ascii_lowercase().as_str()) {
            return usage(format!(
                "`{}`: tiles are .png files (with their .json sidecars) or .exr files",
                t.display()
            ));
        }
    }
    if args.output.is_none() && args.exr.is_none() {
        return usage("no output: give -o OUT.png and/or --exr OUT.exr");
    }
    let png = target(&args.tiles, args.output.as_deref(), "png", "-o");
    let exr = target(&args.tiles, args.exr.as_deref(), "exr", "--exr");
    let (png, exr) = match (png, exr) {
        (Ok(p), Ok(e)) => (p, e),
        (Err(e), _) | (_, Err(e)) => return e.exit(),
    };
    // The whole frame says what its tiles say (they agree: `--tile` is not recorded), so a
    // merged frame has the bytes of the same frame rendered whole. A tile that cannot be read
    // is the merge's to report.
    if let Some(first) = png.as_ref().and_then(|(tiles, _)| tiles.first()) {
        if let Ok(info) = crate::io::read_png_info(first) {
            crate::io::install_copied_text(info.text);
        }
    }
    let merged = png
        .map(|(tiles, out)| (merge_png(&tiles, out), out))
        .into_iter()
        .chain(exr.map(|(tiles, out)| (merge_exr(&tiles, out), out)));
    for (result, out) in merged {
        if let Err(e) = result {
            crate::cli::colour::eprint_error(&e.to_string());
            return code_of(&e);
        }
        eprintln!("wrote {}", out.display());
    }
    0
}
