//! What a written PNG says made it (`shadetree info IMAGE` reads it back): the command line
//! as it bears on the picture. Metadata must not break determinism: the same inputs give the
//! same bytes, so the recorded line leaves out what does not change the picture (where the
//! outputs go, threads, progress, how the frames are split) and names a file given by an
//! absolute path by its file name alone (the same scene rendered from another folder, or on
//! another machine, is the same picture; and a home folder is not published in an image).

use std::ffi::OsString;
use std::path::Path;

/// Flags whose value is left out with them.
const DROPPED_WITH_VALUE: [&str; 9] = [
    "-o",
    "--out",
    "--output",
    "--exr",
    "--svg",
    "--threads",
    "--chunk",
    "--tile",
    "--frames",
];
/// Flags left out alone.
const DROPPED: [&str; 4] = ["-q", "--quiet", "--skip-existing", "--no-limits"];

/// The recorded command line of `argv` (the program's own name first).
pub fn recorded(argv: &[OsString]) -> String {
    let mut out = vec!["shadetree".to_string()];
    let mut skip_value = false;
    for a in argv.iter().skip(1) {
        let a = a.to_string_lossy();
        if std::mem::take(&mut skip_value) {
            continue;
        }
        if DROPPED_WITH_VALUE.contains(&a.as_ref()) {
            skip_value = true;
            continue;
        }
        let flag = a.split_once('=').map_or(a.as_ref(), |(f, _)| f);
        if DROPPED.contains(&a.as_ref())
            || (a.starts_with("--") && DROPPED_WITH_VALUE.contains(&flag))
        {
            continue;
        }
        out.push(quote(&relative(&a)));
    }
    out.join(" ")
}

/// `word` with an absolute path (alone, or after `--flag=` or `NAME=`) cut to its file name.
fn relative(word: &str) -> String {
    let (head, path) = match word.find("=/") {
        Some(i) => word.split_at(i + 1),
        None if word.starts_with('/') => ("", word),
        None => return word.to_string(),
    };
    let name = Path::new(path)
        .file_name()
        .map_or_else(|| path.to_string(), |n| n.to_string_lossy().into_owned());
    format!("{head}{name}")
}

/// `word` as one shell word: as is when it holds only safe characters, else single-quoted.
fn quote(word: &str) -> String {
    let safe = |c: char| c.is_ascii_alphanumeric() || "-_./=:,+@%#".contains(c);
    if !word.is_empty() && word.chars().all(safe) {
        word.to_string()
    } else {
        format!("'{}'", word.replace('\'', "'\\''"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rec(args: &[&str]) -> String {
        let argv: Vec<OsString> = args.iter().map(OsString::from).collect();
        recorded(&argv)
    }

    #[test]
    fn outputs_threads_and_splits_are_left_out() {
        assert_eq!(
            rec(&[
                "/usr/bin/shadetree",
                "render",
                "scene.toml",
                "-o",
                "out/a.png",
                "--threads",
                "4",
                "--spp",
                "16",
                "--exr=a.exr",
                "--chunk",
                "2/3",
                "--skip-existing",
                "-q",
            ]),
            "shadetree render scene.toml --spp 16"
        );
    }

    #[test]
    fn absolute_paths_keep_their_file_name_and_odd_words_are_quoted() {
        assert_eq!(
            rec(&[
                "st", "swatch", "/home/ann/looks/toon.shade", "--set", "tex=/tmp/x/paper.png",
                "--set", "lit=#f2e6d0", "--background", "rgb(1, 1, 1)",
            ]),
            "shadetree swatch toon.shade --set tex=paper.png --set lit=#f2e6d0 --background 'rgb(1, 1, 1)'"
        );
    }
}
