//! The network upstream of a material, converted node by node into `let` bindings.
//!
//! Nodes are converted in dependency order with an explicit work stack (never recursion): a
//! node's converter reads its inputs; if a source is not converted yet the attempt is
//! dropped, the sources are pushed, and the node is tried again once they are done. A source
//! that is still waiting on its own inputs when asked for again closes a cycle.

use super::attrs::{self, AttrDef, Kind, Ty};
use super::expr::{compose, literal, Expr};
use super::scene::{Conn, Scene};
use super::{Error, Warning};
use std::collections::{HashMap, HashSet};
use std::path::Path;

/// The most unconverted attributes one warning names (the rest are counted).
pub const MAX_LISTED: usize = 10;

/// `let NAME = EXPR`.
#[derive(Clone, Debug)]
pub struct Let {
    pub name: String,
    pub expr: String,
    /// Comment lines written above the binding.
    pub note: Vec<String>,
}

/// A shader parameter standing in for what could not be converted (or is worth editing).
#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    pub ty: &'static str,
    pub name: String,
    pub value: String,
    /// For a texture, its absolute path (what the pinned tests are computed with, before the
    /// written file's folder exists).
    pub absolute: Option<String>,
    /// For a stand-in, the node and plug it stands in for: two nodes whose names sanitise
    /// alike (`q:q`, `q_q`) get two parameters, a plug read twice one.
    pub origin: Option<(usize, String)>,
}

/// Where the conversion happens: the scene, the names given out, what was made so far.
pub struct Net<'s> {
    pub scene: &'s Scene,
    pub scene_path: &'s Path,
    /// The folder of the `.shade` file written (texture paths are written relative to it).
    pub out_dir: &'s Path,
    /// The converters, by node type (kept outside this module, which only drives them).
    pub library: Library,
    done: HashMap<usize, HashMap<&'static str, Expr>>,
    names: HashMap<usize, String>,
    taken: HashSet<String>,
    pub lets: Vec<Let>,
    /// Where each binding of `lets` is, by name.
    let_index: HashMap<String, usize>,
    pub params: Vec<Param>,
    /// Where each parameter of `params` is, by name.
    param_index: HashMap<String, usize>,
    pub warnings: Vec<Warning>,
}

/// Which node types have a converter, and the converter of each.
#[derive(Clone, Copy)]
pub struct Library {
    pub known: fn(&str) -> bool,
    /// Converts the node `Cx` is about; `true` for the material being written.
    pub convert: fn(&mut Cx, bool),
}

/// What one converter call sees and makes; kept only if no source was missing.
pub struct Cx<'n, 's> {
    pub net: &'n Net<'s>,
    pub node: usize,
    pub name: String,
    missing: Vec<(usize, (usize, usize))>,
    read: HashSet<String>,
    pub lets: Vec<Let>,
    pub params: Vec<Param>,
    pub warnings: Vec<Warning>,
    pub outputs: HashMap<&'static str, Expr>,
    /// Why this node cannot be converted at all (over a budget): the import stops here.
    pub error: Option<Error>,
}

/// The attribute name at the end of a key: `colorEntryList[2].color` -> `color`.
pub fn leaf(key: &str) -> &str {
    let last = key.rsplit('.').next().unwrap_or(key);
    last.split('[').next().unwrap_or(last)
}

/// A `.shade` identifier from a Maya name (namespaces and DAG separators become `_`).
pub fn sanitize(name: &str) -> String {
    let mut s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if !s.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_') {
        s.insert(0, '_');
    }
    const RESERVED: &[&str] = &[
        "import", "shader", "let", "out", "test", "given", "expect", "within", "true", "false",
        "Ci",
    ];
    if RESERVED.contains(&s.as_str()) || crate::nodes::find(&s).is_some() {
        s.push('_');
    }
    s
}

impl<'s> Net<'s> {
    pub fn new(
        scene: &'s Scene,
        scene_path: &'s Path,
        out_dir: &'s Path,
        library: Library,
    ) -> Net<'s> {
        Net {
            scene,
            scene_path,
            out_dir,
            library,
            done: HashMap::new(),
            names: HashMap::new(),
            taken: HashSet::new(),
            lets: Vec::new(),
            let_index: HashMap::new(),
            params: Vec::new(),
            param_index: HashMap::new(),
            warnings: Vec::new(),
        }
    }

    /// The binding name of `node`, unique in this shader.
    fn name_of(&mut self, node: usize) -> String {
        if let Some(n) = self.names.get(&node) {
            return n.clone();
        }
        let base = sanitize(&self.scene.nodes[node].name);
        let mut name = base.clone();
        let mut k = 2;
        while !self.taken.insert(name.clone()) {
            name = format!("{base}_{k}");
            k += 1;
        }
        self.names.insert(node, name.clone());
        name
    }

    /// Converts `root` and everything upstream of it that it reads; returns `root`'s outputs.
    pub fn convert(&mut self, root: usize) -> Result<HashMap<&'static str, Expr>, Error> {
        let mut stack = vec![root];
        let mut waiting: HashSet<usize> = HashSet::new();
        while let Some(&n) = stack.last() {
            if self.done.contains_key(&n) {
                stack.pop();
                continue;
            }
            let name = self.name_of(n);
            let mut cx = Cx::new(self, n, name);
            (self.library.convert)(&mut cx, n == root);
            if let Some(e) = cx.error.take() {
                return Err(e);
            }
            if cx.missing.is_empty() {
                cx.leftovers();
                let Cx {
                    lets,
                    params,
                    warnings,
                    outputs,
                    ..
                } = cx;
                for l in lets {
                    self.let_index.insert(l.name.clone(), self.lets.len());
                    self.lets.push(l);
                }
                for p in params {
                    if !self.param_index.contains_key(&p.name) {
                        self.param_index.insert(p.name.clone(), self.params.len());
                        self.params.push(p);
                    }
                }
                self.warnings.extend(warnings);
                self.done.insert(n, outputs);
                waiting.remove(&n);
                stack.pop();
                continue;
            }
            let missing = std::mem::take(&mut cx.missing);
            waiting.insert(n);
            for (m, at) in missing {
                if m == n || waiting.contains(&m) {
                    let (a, b) = (&self.scene.nodes[m].name, &self.scene.nodes[n].name);
                    return Err(Error::new(
                        at.0,
                        at.1,
                        format!("the connections between `{a}` and `{b}` form a cycle"),
                    )
                    .hint("a shading network must not feed a node's output back into its inputs"));
                }
                stack.push(m);
            }
        }
        Ok(self.done.get(&root).cloned().unwrap_or_default())
    }
}

impl<'n, 's> Cx<'n, 's> {
    fn new(net: &'n Net<'s>, node: usize, name: String) -> Cx<'n, 's> {
        Cx {
            net,
            node,
            name,
            missing: Vec::new(),
            read: HashSet::new(),
            lets: Vec::new(),
            params: Vec::new(),
            warnings: Vec::new(),
            outputs: HashMap::new(),
            error: None,
        }
    }

    /// Stops the import at this node with `message`.
    pub fn fail(&mut self, message: String, hint: &str) {
        let at = self.net.scene.nodes[self.node].at;
        self.error = Some(Error::new(at.0, at.1, message).hint(hint));
    }

    pub fn scene(&self) -> &'s Scene {
        self.net.scene
    }

    pub fn ty(&self) -> &'s str {
        &self.net.scene.nodes[self.node].ty
    }

    pub fn warn(&mut self, message: String) {
        let at = self.net.scene.nodes[self.node].at;
        self.warnings.push(Warning { at, message });
    }

    /// Binds `expr` to this node's name (or `name_suffix`) and returns the name.
    pub fn bind(&mut self, suffix: &str, expr: String) -> String {
        let name = if suffix.is_empty() {
            self.name.clone()
        } else {
            format!("{}_{suffix}", self.name)
        };
        self.lets.push(Let {
            name: name.clone(),
            expr,
            note: Vec::new(),
        });
        name
    }

    /// Binds `expr` to this node's name with comment lines above it.
    pub fn bind_noted(&mut self, expr: String, note: Vec<String>) -> String {
        let name = self.bind("", expr);
        if let Some(l) = self.lets.last_mut() {
            l.note = note;
        }
        name
    }

    /// The expression a binding made earlier in this shader stands for (`name` itself when
    /// it is not a binding).
    pub fn expansion(&self, name: &str) -> String {
        match self.net.let_index.get(name) {
            Some(&k) => self.net.lets[k].expr.clone(),
            None => name.to_string(),
        }
    }

    pub fn output(&mut self, attr: &'static str, text: String, ty: Ty) {
        self.outputs.insert(attr, Expr::new(text, ty));
    }

    fn def(&self, long: &str) -> Option<&'static AttrDef> {
        attrs::find(self.ty(), long).map(|d| d.0)
    }

    /// Records `key` as converted (for attributes read without [`Cx::get`]).
    pub fn mark(&mut self, key: &str) {
        self.read.insert(key.to_string());
    }

    /// Whether the attribute (or a child) is connected or set in the file.
    pub fn given(&self, key: &str) -> bool {
        let node = &self.net.scene.nodes[self.node];
        let keys = self.keys(key);
        keys.iter()
            .any(|k| node.attrs.contains_key(k) || self.net.scene.input(self.node, k).is_some())
    }

    fn keys(&self, key: &str) -> Vec<String> {
        let long = leaf(key);
        let mut keys = vec![key.to_string()];
        if let Some(d) = self.def(long) {
            keys.extend(d.children.iter().map(|c| attrs::child_key(key, c.0)));
        }
        keys
    }

    /// The value at `key` (a long-name key such as `colorGain` or `colorEntryList[2].color`):
    /// the connected source, or a compound of connected and set children, or the value set,
    /// or the reference default.
    pub fn get(&mut self, key: &str) -> Expr {
        let long = leaf(key);
        let Some(def) = self.def(long) else {
            return Expr::new("0", Ty::Float);
        };
        let ty = match def.kind {
            Kind::In(t) | Kind::Out(t) => t,
            _ => Ty::Float,
        };
        for k in self.keys(key) {
            self.read.insert(k);
        }
        let scene = self.net.scene;
        if let Some(c) = scene.input(self.node, key) {
            return self.source(c, ty);
        }
        let node = &scene.nodes[self.node];
        let mut vals = def.default;
        if let Some(s) = node.attrs.get(key) {
            for (v, x) in vals.iter_mut().zip(s.nums()) {
                *v = x;
            }
        }
        let mut parts: Vec<Expr> = Vec::new();
        let mut connected = false;
        for (i, (child, _)) in def.children.iter().enumerate().take(ty.width()) {
            let ck = attrs::child_key(key, child);
            if let Some(s) = node.attrs.get(&ck) {
                if let Some(&x) = s.nums().first() {
                    vals[i] = x;
                }
            }
            match scene.input(self.node, &ck) {
                Some(c) => {
                    connected = true;
                    parts.push(self.source(c, Ty::Float));
                }
                None => parts.push(literal(Ty::Float, &[vals[i]])),
            }
        }
        if connected {
            return compose(ty, &parts);
        }
        literal(ty, &vals)
    }

    /// A constant input (an enum, a switch): its set value or default; a connection is
    /// reported and ignored.
    pub fn constant(&mut self, key: &str) -> f32 {
        self.read.insert(key.to_string());
        if self.net.scene.input(self.node, key).is_some() {
            self.warn(format!(
                "`{}.{key}` is connected, but only its value can be converted; the value is used",
                self.net.scene.nodes[self.node].name
            ));
        }
        let set = self.net.scene.nodes[self.node]
            .attrs
            .get(key)
            .and_then(|s| s.nums().first().copied());
        set.or_else(|| self.def(leaf(key)).map(|d| d.default[0]))
            .unwrap_or(0.0)
    }

    /// The string set at `key`.
    pub fn text(&mut self, key: &str) -> Option<String> {
        self.read.insert(key.to_string());
        self.net.scene.nodes[self.node]
            .attrs
            .get(key)
            .and_then(|s| s.text().map(str::to_string))
    }

    /// Output `attr` of the node `c` comes from, if that node is converted (else it is asked for).
    pub fn output_of(&mut self, c: &Conn, attr: &str) -> Option<Expr> {
        if !(self.net.library.known)(&self.net.scene.nodes[c.src].ty) {
            return None;
        }
        match self.net.done.get(&c.src) {
            Some(outputs) => outputs.get(attr).cloned(),
            None => {
                self.missing.push((c.src, c.at));
                None
            }
        }
    }

    /// The expression of the plug `c` comes from, as a `want`.
    pub fn source(&mut self, c: &Conn, want: Ty) -> Expr {
        let scene = self.net.scene;
        let src = &scene.nodes[c.src];
        if !(self.net.library.known)(&src.ty) {
            return self.stand_in(c, want);
        }
        let Some(outputs) = self.net.done.get(&c.src) else {
            self.missing.push((c.src, c.at));
            return literal(want, &[0.0; 3]);
        };
        // `worldInverseMatrix[0]`: the instance index does not matter here.
        let attr = c.src_attr.split('[').next().unwrap_or(&c.src_attr);
        if let Some(e) = outputs.get(attr) {
            return e.to(want);
        }
        if let Some((d, Some(i))) = attrs::find(&src.ty, attr) {
            if let Some(e) = outputs.get(d.long) {
                return e.component(i).to(want);
            }
        }
        self.warn(format!(
            "`{}.{}` ({}) is not an output the importer converts; a parameter stands in",
            src.name, c.src_attr, src.ty
        ));
        self.stand_in(c, want)
    }

    /// A parameter named after the node (and plug) that could not be converted, holding the
    /// value the file last set on that plug (0.5 grey when none).
    fn stand_in(&mut self, c: &Conn, want: Ty) -> Expr {
        let src = &self.net.scene.nodes[c.src];
        let main = matches!(
            c.src_attr.as_str(),
            "outColor" | "oc" | "output" | "outValue"
        );
        let base = if main {
            sanitize(&src.name)
        } else {
            sanitize(&format!("{}_{}", src.name, c.src_attr))
        };
        let origin = Some((c.src, c.src_attr.clone()));
        let (mut name, mut k) = (base.clone(), 2);
        loop {
            let found = match self.net.param_index.get(&name) {
                Some(&i) => Some(&self.net.params[i]),
                None => self.params.iter().find(|p| p.name == name),
            };
            match found {
                // A plug read again (by another input, another consumer) is the same parameter.
                Some(p) if p.origin == origin => {
                    if let Some(ty) = Ty::from_keyword(p.ty) {
                        return Expr::new(name, ty).to(want);
                    }
                }
                Some(_) => {}
                None if !self.net.taken.contains(&name) => break,
                None => {}
            }
            name = format!("{base}_{k}");
            k += 1;
        }
        let value = match src
            .attrs
            .get(&c.src_attr)
            .map(|s| s.nums())
            .filter(|v| !v.is_empty())
        {
            Some(v) => literal(
                want,
                &if v.len() == 1 {
                    [v[0]; 3]
                } else {
                    [v[0], v[1], *v.get(2).unwrap_or(&0.0)]
                },
            ),
            None => literal(want, &[0.5; 3]),
        };
        let kind = if src.ty.is_empty() {
            "a default node"
        } else {
            "not a node type the importer converts"
        };
        self.warnings.push(Warning {
            at: c.at,
            message: format!(
                "`{}` ({}) is {kind}; the parameter `{name}` stands in with its last value {}",
                src.name, src.ty, value.text
            ),
        });
        self.params.push(Param {
            ty: want.keyword(),
            name: name.clone(),
            value: value.text,
            absolute: None,
            origin,
        });
        Expr::new(name, want)
    }

    /// Warns about what this node has in the file that the conversion did not read.
    /// At most [`MAX_LISTED`] attributes are named.
    fn leftovers(&mut self) {
        let scene = self.net.scene;
        let node = &scene.nodes[self.node];
        let known = |k: &str| attrs::find(&node.ty, leaf(k)).map(|d| d.0.kind);
        let unread = |k: &&str| !self.read.contains(*k);
        // The keys come sorted; a few are named, the rest counted (a scene may set millions).
        let mut unknown = node
            .attrs
            .keys()
            .map(String::as_str)
            .filter(unread)
            .filter(|k| known(k).is_none());
        let list: Vec<String> = unknown
            .by_ref()
            .take(MAX_LISTED)
            .map(|k| format!("`{k}`"))
            .collect();
        let more = unknown.count();
        let mut skipped = Vec::new();
        for (k, c) in scene.inputs(self.node).filter(|(k, _)| unread(k)) {
            let src = &scene.nodes[c.src];
            match known(k) {
                Some(Kind::Ignored) if !k.starts_with("normalCamera") => {}
                // Bookkeeping: shading groups, message plugs, Maya's default nodes.
                _ if src.ty == "shadingEngine"
                    || c.src_attr == "message"
                    || (src.implicit && src.ty.is_empty()) => {}
                _ => skipped.push(format!(
                    "`{}.{}` ({}) into `{k}`",
                    src.name, c.src_attr, src.ty
                )),
            }
        }
        if !list.is_empty() {
            let more = match more {
                0 => String::new(),
                1 => " and 1 more".to_string(),
                n => format!(" and {n} more"),
            };
            self.warn(format!(
                "`{}` ({}): {} not converted; ignored",
                node.name,
                node.ty,
                if list.len() == 1 && more.is_empty() {
                    format!("attribute {} is", list[0])
                } else {
                    format!("attributes {}{more} are", list.join(", "))
                }
            ));
        }
        for s in skipped {
            self.warn(format!(
                "`{}` ({}): the connection from {s} is not converted; skipped",
                node.name, node.ty
            ));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_identifiers() {
        assert_eq!(sanitize("pasted__file1"), "pasted__file1");
        assert_eq!(sanitize("ns:ramp1"), "ns_ramp1");
        assert_eq!(sanitize("1st"), "_1st");
        assert_eq!(sanitize("ramp"), "ramp_");
        assert_eq!(sanitize("out"), "out_");
    }
}
