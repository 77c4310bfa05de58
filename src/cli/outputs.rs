//! Missing output folders are made (as `mkdir -p`) for every command that writes a file
//! named on its command line, so `-o renders/still.png` works on a fresh checkout. A folder
//! that names the frame (`####`) is left to fail at its frame: one folder per frame is not
//! made silently. Commands that write into a folder (`tones`, `gen charcoal`, `gen tam`,
//! `import maya`, `gallery`) make their folders themselves.

use std::path::PathBuf;

use super::exit::usage;
use super::{farm, Command};

/// The files `command` writes that are named on its command line.
fn outputs_of(command: &Command) -> Vec<&PathBuf> {
    match command {
        Command::Render { args, .. } | Command::Swatch { args, .. } => {
            [&args.output, &args.exr, &args.svg]
                .into_iter()
                .flatten()
                .collect()
        }
        Command::Farm(farm::Farm::Slurm(a)) => [&a.render.output, &a.render.exr, &a.render.svg]
            .into_iter()
            .flatten()
            .collect(),
        Command::Gen(g) => g.outputs(),
        Command::Synth { output, .. } | Command::Gif { output, .. } => vec![output],
        Command::Video(args) => vec![&args.output],
        Command::Palette(args) => args.out.iter().collect(),
        Command::Merge(m) => [&m.output, &m.exr].into_iter().flatten().collect(),
        Command::Composite(c) => [&c.output, &c.exr].into_iter().flatten().collect(),
        // The rest write no file named on the command line, or only into a folder.
        _ => Vec::new(),
    }
}

/// Makes the missing folders of the command's outputs; `Err` is the exit code (2).
pub fn make_folders(command: &Command) -> Result<(), u8> {
    for p in outputs_of(command) {
        let Some(dir) = p.parent().filter(|d| !d.as_os_str().is_empty()) else {
            continue;
        };
        if dir.exists() || dir.to_string_lossy().contains("####") {
            continue;
        }
        std::fs::create_dir_all(dir).map_err(|e| {
            usage(format!(
                "cannot make the output folder `{}`: {e}",
                dir.display()
            ))
        })?;
    }
    Ok(())
}
