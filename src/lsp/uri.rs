//! `file://` URIs and paths. A URI of another scheme (an editor's unsaved `untitled:` buffer)
//! has no file: it is known by its text, and its imports start at the working directory.

use lsp_types::Uri;
use std::ffi::OsString;
use std::os::unix::ffi::{OsStrExt, OsStringExt};
use std::path::{Path, PathBuf};
use std::str::FromStr;

/// The file a URI names, if it is a `file:` URI (percent-escapes decoded).
pub fn to_path(uri: &Uri) -> Option<PathBuf> {
    let rest = uri.as_str().strip_prefix("file://")?;
    // `file:///p` has an empty authority; `file://localhost/p` names this machine too.
    let path = rest.strip_prefix("localhost").unwrap_or(rest);
    if !path.starts_with('/') {
        return None;
    }
    let path = path.split(['?', '#']).next().unwrap_or(path);
    Some(PathBuf::from(OsString::from_vec(decode(path.as_bytes()))))
}

/// The path an open document is checked under: its file, or for a document that is not a
/// file, its URI as a name in the working directory.
pub fn doc_path(uri: &Uri) -> PathBuf {
    to_path(uri).unwrap_or_else(|| {
        let name: String = uri
            .as_str()
            .chars()
            .map(|c| if c == '/' { '_' } else { c })
            .collect();
        PathBuf::from(name)
    })
}

/// The `file://` URI of `path` (made absolute).
pub fn from_path(path: &Path) -> Option<Uri> {
    let full = std::path::absolute(path).ok()?;
    let mut s = String::from("file://");
    for &b in full.as_os_str().as_bytes() {
        if b.is_ascii_alphanumeric() || b"/-._~".contains(&b) {
            s.push(b as char);
        } else {
            s += &format!("%{b:02X}");
        }
    }
    Uri::from_str(&s).ok()
}

/// `%xx` escapes decoded (a malformed one is kept as written).
fn decode(s: &[u8]) -> Vec<u8> {
    let hex = |b: u8| (b as char).to_digit(16).map(|d| d as u8);
    let mut out = Vec::with_capacity(s.len());
    let mut i = 0;
    while i < s.len() {
        let pair = (s[i] == b'%')
            .then(|| Some((hex(*s.get(i + 1)?)?, hex(*s.get(i + 2)?)?)))
            .flatten();
        match pair {
            Some((h, l)) => {
                out.push(h * 16 + l);
                i += 3;
            }
            None => {
                out.push(s[i]);
                i += 1;
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_with_spaces_and_non_ascii_go_there_and_back() {
        let p = Path::new("/tmp/a b/tōne 100%.shade");
        let uri = from_path(p).unwrap();
        assert_eq!(uri.as_str(), "file:///tmp/a%20b/t%C5%8Dne%20100%25.shade");
        assert_eq!(to_path(&uri).unwrap(), p);
    }

    #[test]
    fn other_schemes_have_no_file() {
        let u = Uri::from_str("untitled:Untitled-1").unwrap();
        assert_eq!(to_path(&u), None);
        assert_eq!(doc_path(&u), PathBuf::from("untitled:Untitled-1"));
        let l = Uri::from_str("file://localhost/x/y.shade").unwrap();
        assert_eq!(to_path(&l).unwrap(), Path::new("/x/y.shade"));
        // fluent-uri refuses a malformed escape; decoding keeps one as written.
        assert!(Uri::from_str("file:///x/%zz").is_err());
        assert_eq!(decode(b"/x/%zz%41%4"), b"/x/%zzA%4");
    }
}
