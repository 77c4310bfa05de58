//! Reading a `.shade` file into [`Sources`], with diagnostics for files that cannot be read or
//! are not UTF-8.

use std::path::Path;

use super::diag::Diagnostic;
use super::source::{FileId, Sources, Span};

/// Reads `path` into `sources` (once: a path already loaded returns its id). A UTF-8 byte order
/// mark is dropped. Errors: `E0020` the file cannot be read (the OS error is named), `E0021` the
/// file is not UTF-8 (the byte offset and line:col of the first bad byte are named).
pub fn load(sources: &mut Sources, path: &Path) -> Result<FileId, Diagnostic> {
    if let Some(id) = sources.find(path) {
        return Ok(id);
    }
    let unreadable = |message: String| {
        Diagnostic::error("E0020", message)
            .hint("check the path (relative paths start at the current directory)")
    };
    std::fs::metadata(path)
        .map_err(|e| unreadable(format!("cannot read `{}`: {e}", path.display())))?;
    // Confined, regular files only, size-capped: an import of `/dev/zero` or of a file outside
    // the job's folders is refused before a byte is read (so none is ever quoted).
    let bytes = crate::io::current()
        .read(path, crate::io::cap::TEXT, "a .shade file")
        .map_err(|e| match e {
            crate::io::PathError::Outside { .. } => Diagnostic::error("E0020", e.to_string()).hint(
                "a file reads below its project root (the nearest folder above it holding a \
                 shadetree.toml, else its own folder); add one there, or allow the folder",
            ),
            e => unreadable(e.to_string()),
        })?;
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(&bytes);
    let text = std::str::from_utf8(bytes).map_err(|e| {
        // The lossy text lets the diagnostic quote the line; the file itself is not used.
        let lossy = String::from_utf8_lossy(bytes).into_owned();
        let at = e.valid_up_to();
        let before = &bytes[..at];
        let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
        let line_start = before.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
        // Columns count characters; the bytes before `at` on this line are valid UTF-8.
        let col = String::from_utf8_lossy(&before[line_start..]).chars().count() + 1;
        // Valid bytes decode to themselves, so the bad byte's offset is unchanged.
        let lossy_at = at;
        let quoted = sources.add_quote_only(path.to_path_buf(), lossy);
        Diagnostic::error(
            "E0021",
            format!(
                "`{}` is not UTF-8: invalid byte 0x{:02x} at offset {at} (line {line}, column {col})",
                path.display(),
                bytes[at]
            ),
        )
        .hint("save the file as UTF-8")
        .at(
            Span::new(quoted, lossy_at, lossy_at + '\u{fffd}'.len_utf8()),
            "not UTF-8 (shown as \u{fffd})",
        )
    })?;
    Ok(sources.add(path.to_path_buf(), text.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strips_bom_and_reuses_loaded_files() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.shade");
        std::fs::write(&p, b"\xEF\xBB\xBFshader a() {}\n").unwrap();
        let mut s = Sources::default();
        let id = load(&mut s, &p).unwrap();
        assert_eq!(s.get(id).text, "shader a() {}\n");
        assert_eq!(load(&mut s, &p).unwrap(), id);
    }

    #[test]
    fn names_the_first_bad_byte() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("b.shade");
        std::fs::write(&p, b"// ok\nlet \xc3\xa9 = \xff\xfe\n").unwrap();
        let d = load(&mut Sources::default(), &p).unwrap_err();
        assert_eq!(d.code, "E0021");
        assert!(
            d.message
                .ends_with("invalid byte 0xff at offset 15 (line 2, column 9)"),
            "{}",
            d.message
        );
        assert_eq!(d.hint.as_deref(), Some("save the file as UTF-8"));
    }

    #[test]
    fn names_a_missing_file() {
        let d = load(&mut Sources::default(), Path::new("/nonexistent/x.shade")).unwrap_err();
        assert_eq!(d.code, "E0020");
        assert!(
            d.message
                .starts_with("cannot read `/nonexistent/x.shade`: "),
            "{}",
            d.message
        );
        assert!(d.primary.is_none());
    }
}
