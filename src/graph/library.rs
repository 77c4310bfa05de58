//! Loading a `.shade` file with everything it imports.
//!
//! A file sees its own shaders and those of the files it imports directly; a shader of an
//! imported file is used like a node (a node group). Imports resolve relative to the
//! importing file; loops are reported with the whole chain.

use crate::lang::ast::{Item, Module, Shader, Test};
use crate::lang::{parse, Diagnostic, Diagnostics, FileId, Sources, Span};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

pub struct LoadedFile {
    pub module: Module,
    /// Files imported by this one, in order.
    pub imports: Vec<FileId>,
    /// Whether parsing dropped items with mistakes (so an empty module is not "nothing here").
    pub syntax_errors: bool,
}

#[derive(Default)]
pub struct Library {
    pub sources: Sources,
    files: HashMap<FileId, LoadedFile>,
    by_path: HashMap<PathBuf, FileId>,
    /// Texts that stand in for files on disk (an editor's unsaved buffers), by the key
    /// [`Library::load`] looks files up by.
    overlay: HashMap<PathBuf, String>,
}

/// A file being loaded: its imports are loaded one by one before it is finished.
struct Frame {
    id: FileId,
    dir: PathBuf,
    module: Module,
    /// The next item of `module` to look at for an import.
    next: usize,
    imports: Vec<FileId>,
    syntax_errors: bool,
}

/// What starting to load a file gave: a result at once (already loaded, or failed), or a
/// file whose imports are still to load.
enum Entered {
    Done(Option<FileId>),
    Started(Frame),
}

/// The key a path is known by: its canonical form when it exists, else as given.
fn key_of(path: &Path) -> PathBuf {
    std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf())
}

impl Library {
    /// Makes `text` the content of `path` for every later load (the file itself, or an import
    /// of it), instead of what is on disk; the file need not exist.
    pub fn overlay(&mut self, path: &Path, text: String) {
        self.overlay.insert(key_of(path), text);
    }

    /// Loads `path` and its imports. Returns the file's id (if it could be read at all) and
    /// every diagnostic found on the way. The import tree is walked with an explicit stack (the
    /// files being loaded, outermost first), so a long import chain cannot overflow the
    /// thread's stack, and a file that comes back onto the stack is an import cycle.
    pub fn load(&mut self, path: &Path) -> (Option<FileId>, Diagnostics) {
        let mut diags = Diagnostics::default();
        let mut stack: Vec<Frame> = Vec::new();
        match self.enter(path, None, &stack, &mut diags) {
            Entered::Done(id) => return (id, diags),
            Entered::Started(f) => stack.push(f),
        }
        loop {
            let top = stack.last_mut().expect("a file is being loaded");
            if let Some((target, span)) = next_import(top) {
                match self.enter(&target, Some(span), &stack, &mut diags) {
                    Entered::Done(Some(f)) => stack.last_mut().expect("a file").imports.push(f),
                    Entered::Done(None) => {}
                    Entered::Started(f) => stack.push(f),
                }
                continue;
            }
            let done = stack.pop().expect("a file is being loaded");
            let id = done.id;
            self.files.insert(
                id,
                LoadedFile {
                    module: done.module,
                    imports: done.imports,
                    syntax_errors: done.syntax_errors,
                },
            );
            match stack.last_mut() {
                Some(parent) => parent.imports.push(id),
                None => return (Some(id), diags),
            }
        }
    }

    /// Starts loading `path` (imported at `from`, when imported), with `stack` the files being
    /// loaded.
    fn enter(
        &mut self,
        path: &Path,
        from: Option<Span>,
        stack: &[Frame],
        diags: &mut Diagnostics,
    ) -> Entered {
        let key = key_of(path);
        if let Some(&id) = self.by_path.get(&key) {
            if let Some(pos) = stack.iter().position(|f| f.id == id) {
                let chain: Vec<String> = stack[pos..]
                    .iter()
                    .map(|f| f.id)
                    .chain(std::iter::once(id))
                    .map(|f| self.sources.get(f).path.display().to_string())
                    .collect();
                let mut d = Diagnostic::error("E0302", "import cycle").hint(format!(
                    "the chain is {}; move the shared shaders into a file that both import",
                    chain.join(" -> ")
                ));
                if let Some(span) = from {
                    d = d.at(span, "this import leads back to itself");
                }
                diags.push(d);
                return Entered::Done(None);
            }
            return Entered::Done(Some(id));
        }
        if let Some(text) = self.overlay.remove(&key) {
            self.sources.add(path.to_path_buf(), text);
        }
        let id = match crate::lang::load(&mut self.sources, path) {
            Ok(id) => id,
            Err(mut d) => {
                if let Some(span) = from {
                    d.code = "E0301";
                    d = d
                        .at(span, "imported here")
                        .hint("import paths are relative to the importing file");
                }
                diags.push(d);
                return Entered::Done(None);
            }
        };
        self.by_path.insert(key, id);
        let (module, parse_diags) = parse(id, &self.sources.get(id).text);
        let syntax_errors = parse_diags.has_errors();
        diags.extend(parse_diags);
        Entered::Started(Frame {
            id,
            dir: path.parent().map(Path::to_path_buf).unwrap_or_default(),
            module,
            next: 0,
            imports: Vec::new(),
            syntax_errors,
        })
    }

    /// The loaded file at `path`, if any.
    pub fn file_of(&self, path: &Path) -> Option<FileId> {
        self.by_path.get(&key_of(path)).copied()
    }

    /// The files `file` imports directly (none if it is not loaded).
    pub fn imports(&self, file: FileId) -> &[FileId] {
        self.files.get(&file).map_or(&[], |f| &f.imports)
    }

    pub fn module(&self, file: FileId) -> &Module {
        &self.files[&file].module
    }

    /// Shaders defined in `file`.
    pub fn shaders(&self, file: FileId) -> impl Iterator<Item = &Shader> {
        self.module(file).items.iter().filter_map(|i| match i {
            Item::Shader(s) => Some(s),
            _ => None,
        })
    }

    pub fn tests(&self, file: FileId) -> impl Iterator<Item = &Test> {
        self.module(file).items.iter().filter_map(|i| match i {
            Item::Test(t) => Some(t),
            _ => None,
        })
    }

    /// The shaders visible in `file`: its own, then those of its direct imports.
    pub fn visible(&self, file: FileId) -> Vec<(FileId, &Shader)> {
        let mut out: Vec<(FileId, &Shader)> = self.shaders(file).map(|s| (file, s)).collect();
        for &imp in &self.files[&file].imports {
            out.extend(self.shaders(imp).map(|s| (imp, s)));
        }
        out
    }

    /// File-level rules: something to check, unique shader names, no shader hiding a node.
    pub fn validate(&self, file: FileId) -> Diagnostics {
        let mut diags = Diagnostics::default();
        let module = self.module(file);
        let nothing = !module.items.iter().any(|i| !matches!(i, Item::Import(_)));
        if nothing && !self.files[&file].syntax_errors {
            let path = self.sources.get(file).path.display().to_string();
            let text = &self.sources.get(file).text;
            let mut d = Diagnostic::error(
                "E0200",
                format!("`{path}` defines no shader and no test"),
            )
            .hint(
                "a .shade file holds `shader NAME(...) { ... }` and `test \"...\" { ... }` blocks",
            );
            d = d.at(
                Span::new(file, 0, text.len().min(1)),
                if text.is_empty() {
                    "the file is empty"
                } else {
                    "nothing to build in this file"
                },
            );
            diags.push(d);
        }
        let mut seen: HashMap<&str, Span> = HashMap::new();
        for (f, s) in self.visible(file) {
            if let Some(&prev) = seen.get(s.name.name.as_str()) {
                let here = if f == file { s.name.span } else { prev };
                diags.push(
                    Diagnostic::error(
                        "E0216",
                        format!("shader `{}` is defined twice", s.name.name),
                    )
                    .at(here, "defined again here")
                    .also(
                        if f == file { prev } else { s.name.span },
                        "first defined here",
                    )
                    .hint("shader names must be unique among a file and its imports"),
                );
                continue;
            }
            seen.insert(&s.name.name, s.name.span);
            if f == file && crate::nodes::find(&s.name.name).is_some() {
                diags.push(
                    Diagnostic::error(
                        "E0215",
                        format!("shader `{}` has the name of a built-in node", s.name.name),
                    )
                    .at(s.name.span, "hides the node")
                    .hint("rename the shader"),
                );
            }
        }
        diags
    }

    /// The shader called `name` as seen from `file`.
    pub fn find_shader(&self, file: FileId, name: &str) -> Option<(FileId, &Shader)> {
        self.visible(file)
            .into_iter()
            .find(|(_, s)| s.name.name == name)
    }
}

/// The next import of the file being loaded: the imported path (relative to the file's
/// folder) and where the import was written.
fn next_import(f: &mut Frame) -> Option<(PathBuf, Span)> {
    while let Some(item) = f.module.items.get(f.next) {
        f.next += 1;
        if let Item::Import(imp) = item {
            return Some((f.dir.join(&imp.path), imp.span));
        }
    }
    None
}
