//! Tidy: rules of the code base checked on its source text (after rust-analyzer's `tidy`).
//!
//! 1. Imports go downward only. Every `use crate::...`, `use super::...` and inline
//!    `crate::x::` path in `src/` is resolved to the file it names; an import from one
//!    top-level module into another must go to a lower layer of the order written in
//!    `ARCHITECTURE.md` (its `layers` block), never along a forbidden edge, and into the node
//!    library only through its registry.
//! 2. One door: outside a top-level module, a path names only what the module's `mod.rs`
//!    re-exports, never one of its child modules (bar the API submodules listed in
//!    [`API_CHILDREN`]): no `crate::io::policy::check_output`, and no `use crate::io::policy;`
//!    while `policy` is public. A private child (`mod policy;`) the compiler already guards.
//! 3. No import loops between files. A module's `mod.rs` naming its own children (declaring,
//!    re-exporting, listing them in a registry) is the module's facade and does not count; any
//!    other cycle of files importing each other does.
//!
//! Known violations being removed elsewhere are listed in [`ALLOWED`]; an entry that no longer
//! matches anything fails the test too, so the list only shrinks.

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

/// Imports a layer order allows but the design does not: (from module, to module, why).
const FORBIDDEN: &[(&str, &str, &str)] = &[(
    "render",
    "lang",
    "the renderer loads shaders through the graph's front door, never the parser itself",
)];

/// Modules other modules may enter only through these files: the node library is its
/// registry (`nodes/mod.rs`) and build environment; node files are private to it, so shared
/// math lives below (`math`), not in a node file.
const FACADES: &[(&str, &[&str])] = &[("nodes", &["nodes/mod.rs", "nodes/env.rs"])];

/// The child modules other modules may name, each with why: names that read best qualified.
/// Every other child of a top-level module is entered through its parent's `mod.rs`.
const API_CHILDREN: &[(&str, &str, &str)] = &[
    (
        "job",
        "composite",
        "its checks and bindings read as `composite::check`",
    ),
    (
        "lang",
        "ast",
        "the syntax tree's types read as `ast::Expr`, `ast::Item`",
    ),
    (
        "graph",
        "given",
        "eval's context from the command line: `given::context`",
    ),
    (
        "graph",
        "reference",
        "a node's reference text: `reference::port_type` (a type as text)",
    ),
    (
        "graph",
        "test",
        "the `test` block runner: `test::run_file`, `test::Outcome`",
    ),
    (
        "lines",
        "svg",
        "a file format: `svg::write`, `svg::read`, `svg::Group`",
    ),
    (
        "import",
        "maya",
        "one child per foreign format: `maya::Request`",
    ),
    (
        "nodes",
        "env",
        "the build environment nodes are made in (see `FACADES`)",
    ),
];

/// Known violations, each being fixed by a change in flight; the lead empties this list when
/// those changes merge. An entry is an import (`from.rs -> to.rs`) or an import loop (its
/// files, sorted, joined by ` <-> `).
const ALLOWED: &[&str] = &[
    // One door for `scene` and `synth` (issue 33, item 2) is not made yet: their children
    // `procedural`, `recipe`, `commands`, `edgemap`, `palette`, `roles` and `sunset` are
    // still public and named from outside.
    "cli/swatch.rs -> scene::procedural",
    "cli/textures.rs -> scene::procedural",
    "job/recipe.rs -> scene::procedural",
    "synth/edgemap.rs -> scene::procedural",
    "cli/preview/edits.rs -> scene::recipe",
    "cli/preview/scene.rs -> scene::recipe",
    "cli/preview/session.rs -> scene::recipe",
    "job/open.rs -> scene::recipe",
    "job/recipe.rs -> scene::recipe",
    "render/error.rs -> scene::recipe",
    "cli/textures.rs -> synth::commands",
    "cli/textures.rs -> synth::edgemap",
    "cli/palette.rs -> synth::palette",
    "cli/palette/roles.rs -> synth::palette",
    "cli/palette/roles.rs -> synth::roles",
    "cli/textures.rs -> synth::sunset",
];

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The layer order from `ARCHITECTURE.md`: module name -> layer (0 at the bottom).
fn layers() -> BTreeMap<String, usize> {
    let text = fs::read_to_string(root().join("ARCHITECTURE.md")).expect("ARCHITECTURE.md");
    let start = text
        .find("```layers\n")
        .expect("ARCHITECTURE.md has a ```layers block");
    let body = &text[start + "```layers\n".len()..];
    let body = &body[..body.find("```").expect("the layers block is closed")];
    let rows: Vec<Vec<String>> = body
        .lines()
        .map(|l| l.split('#').next().unwrap_or(""))
        .map(|l| l.split_whitespace().map(str::to_string).collect::<Vec<_>>())
        .filter(|r| !r.is_empty())
        .collect();
    // Written top first.
    let n = rows.len();
    let mut out = BTreeMap::new();
    for (i, row) in rows.into_iter().enumerate() {
        for m in row {
            assert!(
                out.insert(m.clone(), n - 1 - i).is_none(),
                "{m} is listed twice"
            );
        }
    }
    out
}

/// Every `.rs` file under `dir`.
fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in fs::read_dir(dir).expect("readable src") {
        let path = entry.expect("dir entry").path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The source with comments, strings and character literals blanked (same length, so byte
/// offsets and line numbers stay valid).
fn code_only(src: &str) -> String {
    let b = src.as_bytes();
    let mut out = b.to_vec();
    let mut i = 0;
    let blank = |out: &mut Vec<u8>, from: usize, to: usize| {
        for c in &mut out[from..to] {
            if *c != b'\n' {
                *c = b' ';
            }
        }
    };
    while i < b.len() {
        let rest = &b[i..];
        if rest.starts_with(b"//") {
            let end = rest
                .iter()
                .position(|&c| c == b'\n')
                .map_or(b.len(), |p| i + p);
            blank(&mut out, i, end);
            i = end;
        } else if rest.starts_with(b"/*") {
            let (mut depth, mut j) = (1, i + 2);
            while j < b.len() && depth > 0 {
                if b[j..].starts_with(b"/*") {
                    depth += 1;
                    j += 2;
                } else if b[j..].starts_with(b"*/") {
                    depth -= 1;
                    j += 2;
                } else {
                    j += 1;
                }
            }
            blank(&mut out, i, j);
            i = j;
        } else if rest.starts_with(b"r#") || rest.starts_with(b"r\"") {
            let hashes = rest[1..].iter().take_while(|&&c| c == b'#').count();
            if rest.get(1 + hashes) != Some(&b'"') || (i > 0 && is_ident(b[i - 1])) {
                i += 1;
                continue;
            }
            let close: Vec<u8> = std::iter::once(b'"').chain(vec![b'#'; hashes]).collect();
            let body = i + 2 + hashes;
            let end = b[body..]
                .windows(close.len())
                .position(|w| w == close.as_slice())
                .map_or(b.len(), |p| body + p + close.len());
            blank(&mut out, i, end);
            i = end;
        } else if b[i] == b'"' {
            let mut j = i + 1;
            while j < b.len() && b[j] != b'"' {
                j += if b[j] == b'\\' { 2 } else { 1 };
            }
            blank(&mut out, i, (j + 1).min(b.len()));
            i = j + 1;
        } else if b[i] == b'\'' {
            // A char literal ('x', '\n', '\u{..}'); a lifetime has no closing quote.
            let end = if rest.get(1) == Some(&b'\\') {
                rest[2..]
                    .iter()
                    .position(|&c| c == b'\'')
                    .map(|p| i + 3 + p)
            } else {
                let len = std::str::from_utf8(&rest[1..])
                    .ok()
                    .or_else(|| std::str::from_utf8(&rest[1..rest.len().min(5)]).ok())
                    .and_then(|s| s.chars().next())
                    .map_or(1, char::len_utf8);
                (rest.get(1 + len) == Some(&b'\'')).then_some(i + 2 + len)
            };
            match end {
                Some(e) => {
                    blank(&mut out, i, e);
                    i = e;
                }
                None => i += 1,
            }
        } else {
            i += 1;
        }
    }
    String::from_utf8(out).expect("blanking keeps UTF-8")
}

fn is_ident(c: u8) -> bool {
    c.is_ascii_alphanumeric() || c == b'_'
}

/// The paths of one `use` tree (`a::{b, c::{d, e as f}, self}`), without aliases.
fn expand_use(tree: &str) -> Vec<String> {
    let tree: String = tree.split_whitespace().collect::<Vec<_>>().join(" ");
    let tree = tree
        .replace(" :: ", "::")
        .replace(":: ", "::")
        .replace(" ::", "::");
    fn go(prefix: &str, t: &str, out: &mut Vec<String>) {
        let t = t.trim();
        if t.is_empty() {
            return;
        }
        if let Some(open) = t.find('{') {
            let head = t[..open].trim_end_matches("::");
            let inner = &t[open + 1..t.rfind('}').expect("balanced use tree")];
            let base = join(prefix, head);
            for part in split_top(inner) {
                go(&base, part, out);
            }
        } else {
            let t = t.split(" as ").next().unwrap_or(t).trim();
            let path = if t == "self" {
                prefix.to_string()
            } else {
                join(prefix, t)
            };
            out.push(path);
        }
    }
    fn join(a: &str, b: &str) -> String {
        match (a.is_empty(), b.is_empty()) {
            (true, _) => b.to_string(),
            (_, true) => a.to_string(),
            _ => format!("{a}::{b}"),
        }
    }
    fn split_top(s: &str) -> Vec<&str> {
        let (mut out, mut depth, mut start) = (Vec::new(), 0, 0);
        for (i, c) in s.char_indices() {
            match c {
                '{' => depth += 1,
                '}' => depth -= 1,
                ',' if depth == 0 => {
                    out.push(&s[start..i]);
                    start = i + 1;
                }
                _ => {}
            }
        }
        out.push(&s[start..]);
        out
    }
    let mut out = Vec::new();
    go("", &tree, &mut out);
    out
}

/// A source file: where it sits in the module tree and what it imports.
struct File {
    /// Relative to `src/`, with `/` separators.
    rel: String,
    /// Module path (`["nodes", "ramp"]`; a `mod.rs` is its folder's module).
    module: Vec<String>,
    code: String,
}

impl File {
    fn top(&self) -> Option<&str> {
        self.module.first().map(String::as_str)
    }
}

/// The file that defines module `path`, if it is a file module.
fn module_file(src: &Path, path: &[String]) -> Option<String> {
    if path.is_empty() {
        return Some("lib.rs".into());
    }
    let joined = path.join("/");
    [format!("{joined}.rs"), format!("{joined}/mod.rs")]
        .into_iter()
        .find(|rel| src.join(rel).is_file())
}

/// Inline `mod name { ... }` spans of a file: (start, end, name).
fn inline_mods(code: &str) -> Vec<(usize, usize, String)> {
    let b = code.as_bytes();
    let mut out = Vec::new();
    let mut at = 0;
    while let Some(p) = code[at..].find("mod ") {
        let start = at + p;
        at = start + 4;
        if start > 0 && is_ident(b[start - 1]) {
            continue;
        }
        let name: String = code[at..]
            .chars()
            .take_while(|&c| c.is_alphanumeric() || c == '_')
            .collect();
        let after = code[at + name.len()..].trim_start();
        if name.is_empty() || !after.starts_with('{') {
            continue;
        }
        let open = code.len() - after.len();
        let mut depth = 0;
        let mut end = code.len();
        for (i, c) in code[open..].char_indices() {
            match c {
                '{' => depth += 1,
                '}' => {
                    depth -= 1;
                    if depth == 0 {
                        end = open + i;
                        break;
                    }
                }
                _ => {}
            }
        }
        out.push((open, end, name));
    }
    out
}

/// Every crate-relative path a file names, with its byte offset: `use` trees and inline
/// `crate::` / `super::` / `self::` paths.
fn paths(code: &str) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    let mut rest = code.to_string();
    let mut at = 0;
    while let Some(p) = code[at..].find("use ") {
        let start = at + p;
        at = start + 4;
        if start > 0 && is_ident(code.as_bytes()[start - 1]) {
            continue;
        }
        let Some(end) = code[start..].find(';') else {
            break;
        };
        let tree = &code[start + 4..start + end];
        for path in expand_use(tree) {
            out.push((start, path));
        }
        rest.replace_range(start..start + end, &" ".repeat(end));
    }
    let b = rest.as_bytes();
    for kw in ["crate::", "super::", "self::"] {
        let mut at = 0;
        while let Some(p) = rest[at..].find(kw) {
            let start = at + p;
            at = start + kw.len();
            if start > 0 && (is_ident(b[start - 1]) || (b[start - 1] == b':' && kw != "crate::")) {
                continue;
            }
            let end = rest[start..]
                .find(|c: char| !(c.is_alphanumeric() || c == '_' || c == ':'))
                .map_or(rest.len(), |e| start + e);
            out.push((start, rest[start..end].trim_end_matches(':').to_string()));
        }
    }
    out
}

struct Tree {
    src: PathBuf,
    /// For each `mod.rs` / `lib.rs`: re-exported name -> the path it re-exports.
    reexports: BTreeMap<String, BTreeMap<String, Vec<String>>>,
}

impl Tree {
    /// The file a path names from module `here`, following one `pub use` of a module file.
    fn resolve(&self, here: &[String], path: &str) -> Option<String> {
        let segs: Vec<&str> = path.split("::").filter(|s| !s.is_empty()).collect();
        let mut module: Vec<String> = here.to_vec();
        let mut i = 0;
        match segs.first().copied() {
            Some("crate") | Some("$crate") => {
                module.clear();
                i = 1;
            }
            Some("super") | Some("self") => {
                while let Some(&s) = segs.get(i) {
                    match s {
                        "super" => {
                            module.pop()?;
                        }
                        "self" => {}
                        _ => break,
                    }
                    i += 1;
                }
            }
            _ => return None,
        }
        self.descend(module, &segs[i..], 0)
    }

    fn descend(&self, mut module: Vec<String>, segs: &[&str], depth: usize) -> Option<String> {
        let mut i = 0;
        while let Some(&s) = segs.get(i) {
            let mut next = module.clone();
            next.push(s.to_string());
            if module_file(&self.src, &next).is_none() {
                break;
            }
            module = next;
            i += 1;
        }
        let file = module_file(&self.src, &module)?;
        if let (Some(&name), true) = (segs.get(i), depth < 4) {
            if let Some(target) = self.reexports.get(&file).and_then(|m| m.get(name)) {
                let target: Vec<&str> = target.iter().map(String::as_str).collect();
                let here = module.clone();
                let resolved = match target.first().copied() {
                    Some("crate") => self.descend(Vec::new(), &target[1..], depth + 1),
                    Some("super") | Some("self") => self.resolve(&here, &target.join("::")),
                    _ => self.descend(here, &target, depth + 1),
                };
                if resolved.is_some() {
                    return resolved;
                }
            }
        }
        Some(file)
    }
}

/// Re-exports of a module file: `pub use a::b::{C, D as E};` gives C -> a::b::C, E -> a::b::D.
fn reexports(code: &str) -> BTreeMap<String, Vec<String>> {
    let mut out = BTreeMap::new();
    let mut at = 0;
    while let Some(p) = code[at..].find("pub use ") {
        let start = at + p;
        at = start + 8;
        let Some(end) = code[start..].find(';') else {
            break;
        };
        let tree = &code[start + 8..start + end];
        let flat: String = tree.split_whitespace().collect::<Vec<_>>().join(" ");
        for path in expand_use(&flat) {
            let name = path.rsplit("::").next().unwrap_or(&path).to_string();
            out.insert(name, path.split("::").map(str::to_string).collect());
        }
        // Aliases: `X as Y` exports Y.
        for part in flat.split([',', '{', '}']) {
            if let Some((orig, alias)) = part.split_once(" as ") {
                let orig = orig.trim();
                if let Some(p) = expand_use(&flat).into_iter().find(|p| p.ends_with(orig)) {
                    out.insert(
                        alias.trim().to_string(),
                        p.split("::").map(str::to_string).collect(),
                    );
                }
            }
        }
    }
    out
}

/// One import: from file, to file, and where (file:line, the path as written).
type Edges = BTreeMap<(String, String), Vec<String>>;

fn load() -> (Vec<File>, Edges) {
    let src = root().join("src");
    let mut paths_on_disk = Vec::new();
    rust_files(&src, &mut paths_on_disk);
    paths_on_disk.sort();
    let mut files = Vec::new();
    for path in paths_on_disk {
        let rel = path
            .strip_prefix(&src)
            .expect("under src")
            .to_string_lossy()
            .replace('\\', "/");
        if rel == "main.rs" {
            continue;
        }
        let mut module: Vec<String> = rel
            .trim_end_matches(".rs")
            .split('/')
            .map(str::to_string)
            .collect();
        if module.last().is_some_and(|l| l == "mod" || l == "lib") {
            module.pop();
        }
        let code = code_only(&fs::read_to_string(&path).expect("readable source"));
        files.push(File { rel, module, code });
    }
    let tree = Tree {
        src: src.clone(),
        reexports: files
            .iter()
            .filter(|f| f.rel.ends_with("mod.rs") || f.rel == "lib.rs")
            .map(|f| (f.rel.clone(), reexports(&f.code)))
            .collect(),
    };
    let mut edges = Edges::new();
    for f in &files {
        let mods = inline_mods(&f.code);
        for (at, path) in paths(&f.code) {
            let mut here = f.module.clone();
            for (s, e, name) in &mods {
                if *s < at && at < *e {
                    here.push(name.clone());
                }
            }
            // An inline module's own `super` is the file; resolve within the file's modules.
            let Some(to) = tree.resolve(&here, &path).or_else(|| {
                // `here` names inline modules that have no file: drop them and retry.
                let file_depth = f.module.len();
                let inline = here.len() - file_depth;
                let supers = path.split("::").take_while(|s| *s == "super").count();
                (inline > 0 && supers <= inline).then(|| f.rel.clone())
            }) else {
                continue;
            };
            if to != f.rel {
                let line = f.code[..at].matches('\n').count() + 1;
                edges
                    .entry((f.rel.clone(), to))
                    .or_default()
                    .push(format!("src/{}:{line}: {path}", f.rel));
            }
        }
    }
    (files, edges)
}

fn top_of(rel: &str) -> Option<&str> {
    let first = rel.split('/').next()?;
    (first != "lib.rs").then(|| first.trim_end_matches(".rs"))
}

/// Imports against the layer order or a forbidden edge, as `from.rs -> to.rs` with details.
fn layer_violations(files: &[File], edges: &Edges) -> Vec<(String, String)> {
    let layers = layers();
    let mut out = Vec::new();
    for f in files {
        if let Some(top) = f.top() {
            assert!(
                layers.contains_key(top),
                "module `{top}` is missing from the layers block of ARCHITECTURE.md"
            );
        }
    }
    for ((from, to), sites) in edges {
        let (Some(a), Some(b)) = (top_of(from), top_of(to)) else {
            continue;
        };
        if a == b {
            continue;
        }
        let why = if let Some(&(_, _, why)) = FORBIDDEN.iter().find(|f| f.0 == a && f.1 == b) {
            format!("`{a}` must not import `{b}`: {why}")
        } else if let Some((_, open)) = FACADES.iter().find(|f| f.0 == b && !open_to(f.1, to)) {
            format!(
                "`{a}` reaches into `{to}`; outside `{b}` use only {}",
                open.join(", ")
            )
        } else if layers[b] >= layers[a] {
            format!(
                "`{a}` (layer {}) imports `{b}` (layer {}), which is not below it",
                layers[a], layers[b]
            )
        } else {
            continue;
        };
        out.push((
            format!("{from} -> {to}"),
            format!("{why}\n    {}", sites.join("\n    ")),
        ));
    }
    out
}

/// Paths that enter a one-door module through a child (`crate::render::tiles::Progress` from
/// outside `render`), as `from.rs -> module::child` with the sites.
fn door_violations(files: &[File]) -> Vec<(String, String)> {
    let src = root().join("src");
    let mut found: BTreeMap<String, Vec<String>> = BTreeMap::new();
    for f in files {
        let Some(top) = f.top() else {
            continue;
        };
        for (at, path) in paths(&f.code) {
            let segs: Vec<&str> = path.split("::").collect();
            let [first, module, child, ..] = segs[..] else {
                continue;
            };
            if first != "crate" || module == top {
                continue;
            }
            let api = API_CHILDREN.iter().any(|a| a.0 == module && a.1 == child);
            let child_path = [module.to_string(), child.to_string()];
            if api || module_file(&src, &child_path).is_none() {
                continue;
            }
            // A path ending at a private child names the item its parent re-exports under
            // the child's name (`crate::io::decode`, a function); a public child is a door.
            if segs.len() == 3 && !declared_public(&src, module, child) {
                continue;
            }
            let line = f.code[..at].matches('\n').count() + 1;
            found
                .entry(format!("{} -> {module}::{child}", f.rel))
                .or_default()
                .push(format!("src/{}:{line}: {path}", f.rel));
        }
    }
    found
        .into_iter()
        .map(|(key, sites)| {
            let module = key
                .rsplit(" -> ")
                .next()
                .unwrap_or("")
                .split("::")
                .next()
                .unwrap_or("");
            let why = format!("outside `{module}`, use what `{module}/mod.rs` re-exports");
            (key, format!("{why}\n    {}", sites.join("\n    ")))
        })
        .collect()
}

/// Whether `module/mod.rs` declares `child` visible outside it (`pub mod child;`).
fn declared_public(src: &Path, module: &str, child: &str) -> bool {
    let text = fs::read_to_string(src.join(module).join("mod.rs")).unwrap_or_default();
    text.lines().any(|l| {
        let l = l.trim();
        l.starts_with("pub") && l.ends_with(&format!(" mod {child};"))
    })
}

fn open_to(files: &[&str], to: &str) -> bool {
    files.contains(&to)
}

/// Import loops between files (strongly connected sets of more than one file), each as its
/// sorted files joined by ` <-> `.
fn loops(files: &[File], edges: &Edges) -> Vec<(String, String)> {
    let index: BTreeMap<&str, usize> = files
        .iter()
        .enumerate()
        .map(|(i, f)| (f.rel.as_str(), i))
        .collect();
    let mut next: Vec<Vec<usize>> = vec![Vec::new(); files.len()];
    for (from, to) in edges.keys() {
        let (Some(&a), Some(&b)) = (index.get(from.as_str()), index.get(to.as_str())) else {
            continue;
        };
        // A module file naming its own descendants is the module's facade.
        let dir = from.trim_end_matches("mod.rs");
        let facade = (from.ends_with("mod.rs") && to.starts_with(dir)) || from == "lib.rs";
        if !facade {
            next[a].push(b);
        }
    }
    let mut out = Vec::new();
    for scc in tarjan(&next) {
        if scc.len() < 2 {
            continue;
        }
        let mut names: Vec<&str> = scc.iter().map(|&i| files[i].rel.as_str()).collect();
        names.sort();
        let set: BTreeSet<&str> = names.iter().copied().collect();
        let detail: Vec<String> = edges
            .iter()
            .filter(|((a, b), _)| set.contains(a.as_str()) && set.contains(b.as_str()))
            .map(|((a, b), sites)| format!("{a} -> {b} ({})", sites[0]))
            .collect();
        out.push((names.join(" <-> "), detail.join("\n    ")));
    }
    out
}

/// Strongly connected components (Tarjan), iteratively.
fn tarjan(next: &[Vec<usize>]) -> Vec<Vec<usize>> {
    let n = next.len();
    let (mut index, mut low, mut on) = (vec![usize::MAX; n], vec![0; n], vec![false; n]);
    let (mut stack, mut out, mut counter) = (Vec::new(), Vec::new(), 0);
    for root in 0..n {
        if index[root] != usize::MAX {
            continue;
        }
        let mut work = vec![(root, 0)];
        while let Some((v, child)) = work.pop() {
            if child == 0 {
                index[v] = counter;
                low[v] = counter;
                counter += 1;
                stack.push(v);
                on[v] = true;
            }
            if let Some(&w) = next[v].get(child) {
                work.push((v, child + 1));
                if index[w] == usize::MAX {
                    work.push((w, 0));
                } else if on[w] {
                    low[v] = low[v].min(index[w]);
                }
                continue;
            }
            if let Some(&(parent, _)) = work.last() {
                low[parent] = low[parent].min(low[v]);
            }
            if low[v] == index[v] {
                let mut scc = Vec::new();
                while let Some(w) = stack.pop() {
                    on[w] = false;
                    scc.push(w);
                    if w == v {
                        break;
                    }
                }
                out.push(scc);
            }
        }
    }
    out
}

#[test]
fn imports_follow_the_layers_and_make_no_loops() {
    let (files, edges) = load();
    let found: Vec<(String, String)> = layer_violations(&files, &edges)
        .into_iter()
        .chain(door_violations(&files))
        .chain(loops(&files, &edges))
        .collect();
    let new: Vec<String> = found
        .iter()
        .filter(|(key, _)| !ALLOWED.contains(&key.as_str()))
        .map(|(key, detail)| format!("{key}\n  {detail}"))
        .collect();
    let stale: Vec<&str> = ALLOWED
        .iter()
        .copied()
        .filter(|a| !found.iter().any(|(key, _)| key == a))
        .collect();
    assert!(
        new.is_empty(),
        "imports against the layers of ARCHITECTURE.md, through a side door, or in loops:\n{}",
        new.join("\n")
    );
    assert!(
        stale.is_empty(),
        "allowed violations that no longer occur (delete them from ALLOWED):\n{}",
        stale.join("\n")
    );
}

#[test]
fn the_parser_sees_through_comments_strings_and_use_trees() {
    let code = code_only("let s = \"crate::a\"; // crate::b\n/* crate::c */ crate::d::e(); 'x';");
    assert!(!code.contains("crate::a") && !code.contains("crate::b") && !code.contains("crate::c"));
    assert!(code.contains("crate::d::e"));
    assert_eq!(
        expand_use("crate::{a::{B, C as D}, e, self}"),
        ["crate::a::B", "crate::a::C", "crate::e", "crate"]
    );
    let found: Vec<String> = paths("use super::{x, y::Z};\nfn f() { crate::m::n(); }")
        .into_iter()
        .map(|(_, p)| p)
        .collect();
    assert_eq!(found, ["super::x", "super::y::Z", "crate::m::n"]);
}

#[test]
fn a_path_into_a_child_module_is_found() {
    let file = |rel: &str, code: &str| File {
        rel: rel.into(),
        module: rel
            .trim_end_matches(".rs")
            .split('/')
            .map(str::to_string)
            .collect(),
        code: code.into(),
    };
    let found = door_violations(&[
        file(
            "cli/x.rs",
            "use crate::render::tiles::Progress;\nuse crate::render::Image;",
        ),
        file("cli/y.rs", "fn f() { crate::job::composite::check(); }"),
        file("render/z.rs", "use crate::render::tiles::Progress;"),
        file(
            "job/w.rs",
            "use crate::io::policy::check_output;\nfn f() { crate::io::decode(p, b); }",
        ),
    ]);
    let keys: Vec<&str> = found.iter().map(|(k, _)| k.as_str()).collect();
    assert_eq!(
        keys,
        ["cli/x.rs -> render::tiles", "job/w.rs -> io::policy"]
    );
    assert!(
        found[0]
            .1
            .contains("src/cli/x.rs:1: crate::render::tiles::Progress"),
        "{}",
        found[0].1
    );
}

#[test]
fn loops_are_found() {
    // 0 -> 1 -> 2 -> 0 is one loop; 3 stands alone.
    let mut sccs: Vec<Vec<usize>> = tarjan(&[vec![1], vec![2], vec![0, 3], vec![]])
        .into_iter()
        .map(|mut s| {
            s.sort();
            s
        })
        .collect();
    sccs.sort();
    assert_eq!(sccs, [vec![0, 1, 2], vec![3]]);
}
