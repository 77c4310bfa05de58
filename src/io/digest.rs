//! SHA-256 digests of files and bytes, as lowercase hex: what a job record compares to tell a
//! finished output or an unchanged input from one that changed.

use std::fs::File;
use std::io::Read;
use std::path::Path;

use sha2::{Digest, Sha256};

use super::policy::{PathError, Policy};

/// The digest of `bytes`.
pub fn sha256(bytes: &[u8]) -> String {
    hex(&Sha256::digest(bytes))
}

/// A file's size and digest, read in blocks (a 1 GiB glTF is never held in memory). The file
/// must be a regular file (checked as by [`Policy::check`], anywhere).
pub fn sha256_file(path: &Path) -> Result<(u64, String), PathError> {
    let full = Policy::anywhere().check(path)?;
    let err = |source| PathError::Read {
        path: path.to_path_buf(),
        source,
    };
    let mut file = File::open(full).map_err(err)?;
    let mut hasher = Sha256::new();
    let mut block = vec![0u8; 1 << 16];
    let mut size = 0u64;
    loop {
        let n = file.read(&mut block).map_err(err)?;
        if n == 0 {
            break;
        }
        size += n as u64;
        hasher.update(&block[..n]);
    }
    Ok((size, hex(&hasher.finalize())))
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn digests_match_the_published_test_vector() {
        let abc = "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad";
        assert_eq!(sha256(b"abc"), abc);
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("abc.txt");
        std::fs::write(&p, "abc").unwrap();
        assert_eq!(sha256_file(&p).unwrap(), (3, abc.to_string()));
        assert!(matches!(
            sha256_file(&dir.path().join("none")),
            Err(PathError::Missing { .. })
        ));
        assert!(matches!(
            sha256_file(dir.path()),
            Err(PathError::NotRegular { .. })
        ));
    }
}
