//! The gallery's entries: every `.shade` file and preset `.toml` under the folders, walked
//! with an explicit stack (a deep tree cannot overflow it) in name order. A `.toml` is a
//! preset when it names a `graph` at its top level (a recipe names graphs in tables).

use std::path::{Path, PathBuf};

/// What an entry is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Kind {
    Shader,
    Preset,
}

pub fn entries(dirs: &[PathBuf]) -> Result<Vec<(PathBuf, Kind)>, String> {
    let mut out = Vec::new();
    for dir in dirs {
        if !dir.is_dir() {
            return Err(format!("`{}` is not a folder", dir.display()));
        }
        let mut stack = vec![dir.clone()];
        while let Some(d) = stack.pop() {
            let mut children: Vec<PathBuf> = std::fs::read_dir(&d)
                .map_err(|e| format!("cannot read `{}`: {e}", d.display()))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .collect();
            children.sort();
            // Folders are pushed in reverse so they come off the stack in name order.
            for c in children.iter().rev().filter(|c| is_folder(c)) {
                stack.push(c.clone());
            }
            out.extend(
                children
                    .into_iter()
                    .filter_map(|c| kind_of(&c).map(|k| (c, k))),
            );
        }
    }
    out.sort();
    out.dedup();
    Ok(out)
}

/// A real folder, not a link to one (a link could lead out of the tree or round in a loop).
fn is_folder(p: &Path) -> bool {
    std::fs::symlink_metadata(p).is_ok_and(|m| m.is_dir())
}

fn kind_of(p: &Path) -> Option<Kind> {
    if !std::fs::symlink_metadata(p).is_ok_and(|m| m.is_file()) {
        return None;
    }
    match p.extension()?.to_str()? {
        "shade" => Some(Kind::Shader),
        "toml" if names_a_graph(p) => Some(Kind::Preset),
        _ => None,
    }
}

fn names_a_graph(p: &Path) -> bool {
    crate::io::current()
        .read_text(p, "a preset")
        .ok()
        .and_then(|t| t.parse::<toml::Table>().ok())
        .is_some_and(|t| t.get("graph").is_some_and(toml::Value::is_str))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shaders_and_presets_in_name_order_recipes_left_out() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        std::fs::create_dir_all(d.join("b/c")).unwrap();
        std::fs::write(d.join("z.shade"), "").unwrap();
        std::fs::write(d.join("b/a.toml"), "graph = \"../z.shade\"\n").unwrap();
        std::fs::write(d.join("b/c/r.toml"), "[shading]\ngraph = \"x.shade\"\n").unwrap();
        std::fs::write(d.join("b/c/notes.txt"), "").unwrap();
        let got = entries(&[d.to_path_buf()]).unwrap();
        assert_eq!(
            got,
            vec![
                (d.join("b/a.toml"), Kind::Preset),
                (d.join("z.shade"), Kind::Shader),
            ]
        );
        assert!(entries(&[d.join("z.shade")]).is_err());
    }
}
