//! `shadetree gallery DIR... -o OUT/`: a swatch of every shader (each of a file's) and preset
//! under the folders,
//! rendered in parallel into `OUT/swatches/HASH.png` and listed in `OUT/index.html`. The hash
//! covers everything a swatch depends on (its files' bytes, the swatch scene and size), so a
//! second run re-renders only what changed; swatches no entry names any more are removed.
//!
//! One job per file: `find` (the files), `entry` (loading every shader of a file or the
//! preset, its description and cache key, titles made unique), `doc` (a doc comment as HTML,
//! its maths laid out), `html` (the page: a dense grid of swatches with search and filters).

mod doc;
mod entry;
mod find;
mod html;

use std::path::{Path, PathBuf};

use rayon::prelude::*;

use crate::eval::Program;
use crate::job::write_png;
use crate::texture::TextureCache;

use entry::Entry;

#[derive(clap::Args, Clone, Debug)]
pub struct GalleryArgs {
    /// Folders to look for .shade files and presets in (recursively)
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// The folder to write index.html and swatches/ into
    #[arg(short = 'o', long = "out", value_name = "OUT")]
    pub out: PathBuf,
    /// Swatch width and height in pixels
    #[arg(long, default_value_t = 160)]
    pub size: u32,
    #[command(flatten)]
    pub allow: crate::cli::flags::PathArgs,
}

/// Swatch files are the hash and `.png`; nothing else in `swatches/` is touched.
fn is_swatch_name(name: &str) -> bool {
    name.strip_suffix(".png")
        .is_some_and(|h| h.len() == 32 && h.bytes().all(|b| b.is_ascii_hexdigit()))
}

pub fn run(args: &GalleryArgs) -> u8 {
    if args.size == 0 || args.size > 4096 {
        eprintln!("error: --size must be 1 to 4096");
        return 2;
    }
    let found = match find::entries(&args.dirs) {
        Ok(f) => f,
        Err(e) => {
            eprintln!("error: {e}");
            return 1;
        }
    };
    if let Err(e) = crate::io::check_output(&args.out.join("index.html")) {
        eprintln!("error: -o: {e}");
        return 2;
    }
    let env =
        crate::nodes::BuildEnv::allowing(args.dirs.iter().chain(&args.allow.allow_path).cloned());
    let swatches = args.out.join("swatches");
    if let Err(e) = std::fs::create_dir_all(&swatches) {
        eprintln!("error: cannot make `{}`: {e}", swatches.display());
        return 3;
    }
    let loaded: Vec<Vec<(Entry, Option<Program>)>> = found
        .par_iter()
        .map(|(p, k)| entry::load_all(p, *k, args.size, &env))
        .collect();
    let (mut entries, programs): (Vec<Entry>, Vec<Option<Program>>) =
        loaded.into_iter().flatten().unzip();
    entry::unique_titles(&mut entries);
    let file = |key: &str| swatches.join(format!("{key}.png"));
    let todo: Vec<(&Entry, Program)> = entries
        .iter()
        .zip(programs)
        .filter_map(|(e, p)| Some((e, p?)))
        .filter(|(e, _)| e.body.as_ref().is_ok_and(|s| !file(&s.key).is_file()))
        .collect();
    let cache = TextureCache::new();
    let rendered: Vec<Result<(), String>> = todo
        .into_par_iter()
        .map(|(e, p)| {
            render(e, p, args.size, &file, &cache)
                .map_err(|err| format!("{}: {err}", e.path.display()))
        })
        .collect();
    let mut failed = entries.iter().filter(|e| e.body.is_err()).count();
    for err in rendered.iter().filter_map(|r| r.as_ref().err()) {
        eprintln!("error: {err}");
        failed += 1;
    }
    for e in &entries {
        if let Err(err) = &e.body {
            eprintln!("error: {}: the graph has errors:\n{err}", e.path.display());
        }
    }
    let page = html::index(&entries, |e| {
        let s = e.body.as_ref().ok()?;
        file(&s.key)
            .is_file()
            .then(|| format!("swatches/{}.png", s.key))
    });
    let index = args.out.join("index.html");
    if let Err(e) = crate::io::write_atomic(&index, |w| w.write_all(page.as_bytes())) {
        eprintln!("error: {e}");
        return 3;
    }
    prune(&swatches, &entries);
    let done = rendered.iter().filter(|r| r.is_ok()).count();
    let cached =
        entries.len() - rendered.len() - entries.iter().filter(|e| e.body.is_err()).count();
    println!(
        "gallery: {} entries, {done} rendered, {cached} cached, {failed} failed -> {}",
        entries.len(),
        index.display()
    );
    if failed > 0 {
        1
    } else {
        0
    }
}

fn render(
    e: &Entry,
    program: Program,
    size: u32,
    file: &dyn Fn(&str) -> PathBuf,
    cache: &TextureCache,
) -> Result<(), String> {
    let Ok(s) = &e.body else {
        return Ok(());
    };
    let surface = super::swatch::Surface::of_doc(&e.doc)?;
    let job = super::swatch::swatch_job_on(program, size, surface);
    let (image, _) = job
        .render(0.0, 0.0, cache, &|_, _| {})
        .map_err(|e| e.to_string())?;
    write_png(&file(&s.key), &image, false).map_err(|e| e.to_string())
}

/// Removes swatch files no entry names any more.
fn prune(swatches: &Path, entries: &[Entry]) {
    let keep: std::collections::HashSet<String> = entries
        .iter()
        .filter_map(|e| e.body.as_ref().ok())
        .map(|s| format!("{}.png", s.key))
        .collect();
    let Ok(dir) = std::fs::read_dir(swatches) else {
        return;
    };
    for f in dir.flatten() {
        let name = f.file_name().to_string_lossy().into_owned();
        if is_swatch_name(&name) && !keep.contains(&name) {
            let _ = std::fs::remove_file(f.path());
        }
    }
}
