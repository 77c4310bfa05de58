//! Colour on a terminal for what `check`, `test` and every command print to stderr: the
//! diagnostics (rendered plain by `lang::diag`, the same bytes in files and snapshot tests)
//! are painted here, line by line, by the parts of their fixed layout: the `error[...]` or
//! `warning[...]` header, the `-->` location, the caret lines and the `help:` hint.
//!
//! Colour is on when stderr is a terminal (and `TERM` is not `dumb`); `NO_COLOR` (set and not
//! empty) turns it off, `CLICOLOR_FORCE` (set and not `0`) turns it on anywhere, as
//! <https://no-color.org> and the CLICOLOR convention ask. `NO_COLOR` wins.

use std::io::IsTerminal;

const RED: &str = "\x1b[1;31m";
const YELLOW: &str = "\x1b[1;33m";
const BLUE: &str = "\x1b[1;34m";
const CYAN: &str = "\x1b[36m";
const BOLD: &str = "\x1b[1m";
const RESET: &str = "\x1b[0m";

/// Whether stderr gets colour, from the environment and the terminal.
pub fn enabled() -> bool {
    decide(
        std::env::var_os("NO_COLOR").as_deref(),
        std::env::var_os("CLICOLOR_FORCE").as_deref(),
        std::io::stderr().is_terminal() && std::env::var_os("TERM").is_none_or(|t| t != "dumb"),
    )
}

fn decide(
    no_color: Option<&std::ffi::OsStr>,
    force: Option<&std::ffi::OsStr>,
    terminal: bool,
) -> bool {
    if no_color.is_some_and(|v| !v.is_empty()) {
        return false;
    }
    if force.is_some_and(|v| !v.is_empty() && v != "0") {
        return true;
    }
    terminal
}

/// Prints rendered diagnostics (or any text with `error:` / `warning:` lines) to stderr,
/// painted when [`enabled`].
pub fn eprint_diagnostics(text: &str) {
    if enabled() {
        eprint!("{}", paint(text));
    } else {
        eprint!("{text}");
    }
}

/// Prints one `error: MESSAGE` line to stderr, `error` painted when [`enabled`].
pub fn eprint_error(message: &str) {
    if enabled() {
        eprintln!("{RED}error{RESET}{BOLD}:{RESET} {message}");
    } else {
        eprintln!("error: {message}");
    }
}

/// `text` with escape codes around the parts of each diagnostic line.
fn paint(text: &str) -> String {
    let mut out = String::with_capacity(text.len() * 5 / 4);
    let mut colour = RED;
    for line in text.split_inclusive('\n') {
        let (body, end) = line.strip_suffix('\n').map_or((line, ""), |b| (b, "\n"));
        out += &paint_line(body, &mut colour);
        out += end;
    }
    out
}

/// One line; `colour` is the current diagnostic's (red for errors, yellow for warnings), set
/// by its header and used for its carets.
fn paint_line(line: &str, colour: &mut &'static str) -> String {
    for (word, c) in [("error", RED), ("warning", YELLOW)] {
        if let Some(rest) = line.strip_prefix(word) {
            if rest.starts_with('[') || rest.starts_with(':') {
                *colour = c;
                let (head, message) = rest.split_once(": ").unwrap_or((rest, ""));
                return format!("{c}{word}{head}{RESET}{BOLD}: {message}{RESET}");
            }
        }
    }
    let trimmed = line.trim_start();
    let indent = &line[..line.len() - trimmed.len()];
    if let Some(loc) = trimmed.strip_prefix("--> ") {
        return format!("{indent}{BLUE}-->{RESET} {loc}");
    }
    if let Some(hint) = trimmed.strip_prefix("help:") {
        return format!("{indent}{CYAN}help:{RESET}{hint}");
    }
    // A snippet's caret line: `  :   ^^^ label` (the gutter, then carets and the label).
    if let Some((gutter, marks)) = line.split_once(": ") {
        let carets = marks.trim_start();
        if gutter.trim().is_empty() && carets.starts_with(['^', '`', '|']) {
            let pad = &marks[..marks.len() - carets.len()];
            return format!("{gutter}: {pad}{}{carets}{RESET}", *colour);
        }
    }
    line.to_string()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::ffi::OsStr;

    #[test]
    fn no_color_wins_force_paints_anywhere_else_the_terminal_decides() {
        let (on, off, empty) = (
            Some(OsStr::new("1")),
            Some(OsStr::new("0")),
            Some(OsStr::new("")),
        );
        assert!(!decide(on, on, true));
        assert!(decide(empty, on, false));
        assert!(!decide(None, off, false));
        assert!(decide(None, None, true));
        assert!(!decide(None, None, false));
    }

    #[test]
    fn a_diagnostic_is_painted_by_its_parts() {
        let text = "error[E0011]: expected an expression\n --> a.shade:3:12\n3 |     let x =\n  :            ^ found end of line\n  help: write a value\n";
        assert_eq!(
            paint(text),
            "\x1b[1;31merror[E0011]\x1b[0m\x1b[1m: expected an expression\x1b[0m\n \x1b[1;34m-->\x1b[0m a.shade:3:12\n3 |     let x =\n  :            \x1b[1;31m^ found end of line\x1b[0m\n  \x1b[36mhelp:\x1b[0m write a value\n"
        );
    }
}
