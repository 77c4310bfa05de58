//! Where a job's notes and tile progress go on a terminal: notes to stderr unless `--quiet`,
//! a tile progress bar only when stderr is a terminal.

use std::io::IsTerminal;

use crate::job::{FrameProgress, Report};

/// The command line's [`Report`]: `quiet` drops notes and the bar.
pub(crate) struct Terminal {
    pub(crate) quiet: bool,
}

impl Report for Terminal {
    fn note(&self, line: &str) {
        if !self.quiet {
            eprintln!("{line}");
        }
    }

    fn frame(&self) -> Box<dyn FrameProgress + '_> {
        Box::new(ProgressBar::new(self.quiet))
    }
}

/// A tile progress bar on stderr, only when it is a terminal and not `--quiet`.
pub(crate) struct ProgressBar(Option<indicatif::ProgressBar>);

impl ProgressBar {
    pub(crate) fn new(quiet: bool) -> ProgressBar {
        ProgressBar((!quiet && std::io::stderr().is_terminal()).then(|| {
            let b = indicatif::ProgressBar::new(0);
            if let Ok(style) = indicatif::ProgressStyle::with_template(
                "{bar:40.cyan/blue} {pos}/{len} tiles  {elapsed_precise}  ETA {eta}",
            ) {
                b.set_style(style);
            }
            b
        }))
    }
}

impl FrameProgress for ProgressBar {
    fn tiles(&self, done: u64, total: u64) {
        if let Some(b) = &self.0 {
            b.set_length(total);
            b.set_position(done);
        }
    }

    fn finish(&self) {
        if let Some(b) = &self.0 {
            b.finish_and_clear();
        }
    }
}
