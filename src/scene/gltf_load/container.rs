//! The byte level of a glTF file: GLB container checks, buffer and data-URI resolution.

use std::path::{Path, PathBuf};

/// Checks the GLB container the way the Khronos validator does (the `gltf` crate accepts
/// unaligned chunks, misplaced or duplicate BIN chunks). `Err` carries the reason.
pub(super) fn check_glb(bytes: &[u8]) -> Result<(), String> {
    let word = |at: usize| -> Option<u32> {
        bytes
            .get(at..at + 4)
            .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    };
    if bytes.len() < 12 {
        return Err(format!(
            "GLB header truncated ({} bytes, need 12)",
            bytes.len()
        ));
    }
    let version = word(4).unwrap_or(0);
    if version != 2 {
        return Err(format!("GLB version {version}, expected 2"));
    }
    let length = word(8).unwrap_or(0) as usize;
    if length != bytes.len() {
        return Err(format!(
            "GLB header says {length} bytes but the file has {}",
            bytes.len()
        ));
    }
    let mut at = 12;
    let mut chunk = 0;
    while at < bytes.len() {
        let (Some(len), Some(kind)) = (word(at), word(at + 4)) else {
            return Err(format!("GLB chunk {chunk} header truncated at byte {at}"));
        };
        let len = len as usize;
        if !len.is_multiple_of(4) {
            return Err(format!(
                "GLB chunk {chunk} length {len} is not a multiple of 4"
            ));
        }
        if at + 8 + len > bytes.len() {
            return Err(format!(
                "GLB chunk {chunk} ({len} bytes at byte {}) runs past the end of the file",
                at + 8
            ));
        }
        match (chunk, &kind.to_le_bytes()) {
            (0, b"JSON") => {}
            (0, _) => return Err("GLB first chunk is not JSON".into()),
            (1, b"BIN\0") => {}
            (_, b"BIN\0") => return Err(format!("GLB chunk {chunk}: unexpected BIN chunk")),
            (_, b"JSON") => return Err(format!("GLB chunk {chunk}: second JSON chunk")),
            // Unknown chunk types must be ignored by loaders.
            _ => {}
        }
        at += 8 + len;
        chunk += 1;
    }
    if chunk == 0 {
        return Err("GLB has no JSON chunk".into());
    }
    Ok(())
}

/// Where a URI points.
pub(super) enum Resource {
    /// Decoded bytes of a `data:` URI, with its MIME type.
    Data(Vec<u8>, Option<String>),
    /// A file relative to the glTF file.
    File(PathBuf),
}

/// Resolves a glTF URI: `data:` URIs are decoded, anything else is a relative path
/// (percent-decoded) under `base`. `Err` carries the reason.
pub(super) fn resolve_uri(uri: &str, base: &Path) -> Result<Resource, String> {
    if let Some(rest) = uri.strip_prefix("data:") {
        let (header, payload) = rest
            .split_once(',')
            .ok_or_else(|| "data URI without a ',' separator".to_string())?;
        let mut parts = header.split(';');
        let mime = parts.next().unwrap_or("");
        let params: Vec<&str> = parts.collect();
        if params.last() != Some(&"base64") || params.iter().any(|p| p.is_empty()) {
            return Err(format!(
                "data URI header 'data:{header}' is not of the form 'data:<mime>;base64'"
            ));
        }
        let bytes = base64_decode(payload)?;
        let mime = (!mime.is_empty()).then(|| mime.to_string());
        return Ok(Resource::Data(bytes, mime));
    }
    if uri.contains("://") {
        return Err(format!(
            "URI scheme of '{uri}' is not supported (only relative paths and data URIs)"
        ));
    }
    Ok(Resource::File(base.join(percent_decode(uri)?)))
}

fn percent_decode(s: &str) -> Result<String, String> {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = s
                .get(i + 1..i + 3)
                .and_then(|h| u8::from_str_radix(h, 16).ok())
                .ok_or_else(|| format!("bad percent escape in URI '{s}'"))?;
            out.push(hex);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).map_err(|_| format!("URI '{s}' is not UTF-8 after percent decoding"))
}

/// Standard base64 (RFC 4648) with optional padding.
pub(super) fn base64_decode(s: &str) -> Result<Vec<u8>, String> {
    let value = |c: u8| -> Option<u32> {
        match c {
            b'A'..=b'Z' => Some((c - b'A') as u32),
            b'a'..=b'z' => Some((c - b'a') as u32 + 26),
            b'0'..=b'9' => Some((c - b'0') as u32 + 52),
            b'+' => Some(62),
            b'/' => Some(63),
            _ => None,
        }
    };
    let data = s.trim_end_matches('=').as_bytes();
    if data.len() % 4 == 1 {
        return Err("base64 payload has an impossible length".into());
    }
    let mut out = Vec::with_capacity(data.len() * 3 / 4);
    for chunk in data.chunks(4) {
        let mut acc = 0u32;
        for (i, &c) in chunk.iter().enumerate() {
            let v = value(c).ok_or_else(|| format!("invalid base64 character '{}'", c as char))?;
            acc |= v << (18 - 6 * i);
        }
        let bytes = acc.to_be_bytes();
        out.extend_from_slice(&bytes[1..chunk.len()]);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_round_values() {
        assert_eq!(base64_decode("TWFu").unwrap(), b"Man");
        assert_eq!(base64_decode("TWE=").unwrap(), b"Ma");
        assert_eq!(base64_decode("TQ==").unwrap(), b"M");
        assert_eq!(base64_decode("").unwrap(), b"");
        assert!(base64_decode("T").is_err());
        assert!(base64_decode("TW!u").is_err());
    }

    #[test]
    fn data_uri_headers() {
        let base = Path::new("/x");
        assert!(matches!(
            resolve_uri("data:application/octet-stream;base64,AA==", base),
            Ok(Resource::Data(ref b, Some(ref m))) if b == &[0] && m == "application/octet-stream"
        ));
        assert!(resolve_uri("data:application/octet-stream;;base64,AA==", base).is_err());
        assert!(resolve_uri("data:application/octet-stream,AA==", base).is_err());
        assert!(matches!(
            resolve_uri("my%20file.bin", base),
            Ok(Resource::File(ref p)) if p == Path::new("/x/my file.bin")
        ));
    }
}
