//! The scene as read: nodes with their set attributes (canonical long-name keys, see
//! [`super::attrs`]) and the connections between them, each with where it was written.

use std::collections::{BTreeMap, HashMap};

/// One value of a `setAttr`: numbers (and `yes`/`no`/`on`/`off`, read as 1/0) or strings.
#[derive(Clone, Debug, PartialEq)]
pub enum Val {
    Num(f64),
    Str(String),
}

/// The values an attribute was last set to, and the byte range of that `setAttr`.
#[derive(Clone, Debug, PartialEq)]
pub struct Set {
    pub vals: Vec<Val>,
    pub at: (usize, usize),
}

impl Set {
    pub fn nums(&self) -> Vec<f32> {
        self.vals
            .iter()
            .filter_map(|v| match v {
                Val::Num(x) => Some(*x as f32),
                Val::Str(_) => None,
            })
            .collect()
    }

    pub fn text(&self) -> Option<&str> {
        self.vals.iter().find_map(|v| match v {
            Val::Str(s) => Some(s.as_str()),
            Val::Num(_) => None,
        })
    }
}

#[derive(Clone, Debug)]
pub struct Node {
    pub name: String,
    pub ty: String,
    /// Where the node was created (or first selected, for Maya's default nodes).
    pub at: (usize, usize),
    pub attrs: BTreeMap<String, Set>,
    /// A Maya default node the file only selects or names (`:lambert1`).
    pub implicit: bool,
    /// The DAG parent (`createNode ... -p PARENT`), as it was when this node was created.
    pub parent: Option<usize>,
}

/// One range of a `mesh` node's geometry (`.vt[0:7]`, `.ed[0:11]`, `.fc[0:5]`,
/// `.uvst[0].uvsp[0:13]`, `.pt[0:7]`), kept only when a scene is imported.
#[derive(Clone, Debug)]
pub struct Geometry {
    pub node: usize,
    /// The attribute's short name as written (`vt`, `ed`, `fc`, `uvsp`, `pt`).
    pub attr: String,
    /// The first element and the element count of the range.
    pub start: u64,
    pub count: u64,
    pub vals: Vec<Val>,
    pub at: (usize, usize),
}

/// `connectAttr src dst`.
#[derive(Clone, Debug)]
pub struct Conn {
    pub src: usize,
    pub src_attr: String,
    pub dst: usize,
    pub dst_attr: String,
    pub at: (usize, usize),
}

#[derive(Debug, Default)]
pub struct Scene {
    pub nodes: Vec<Node>,
    pub conns: Vec<Conn>,
    /// What the reading changed (a value that is not a finite number read as 0).
    pub warnings: Vec<super::Warning>,
    /// Whether mesh geometry is kept (`import maya --scene`), and what was kept.
    pub keep_geometry: bool,
    pub geometry: Vec<Geometry>,
    by_name: HashMap<String, usize>,
    /// Incoming connections of each node, by destination key.
    incoming: HashMap<usize, BTreeMap<String, usize>>,
}

/// The types of Maya's default nodes a file selects with `select -ne :name` without creating.
fn default_type(name: &str) -> &'static str {
    match name {
        "lambert1" => "lambert",
        "standardSurface1" => "standardSurface",
        "initialShadingGroup" | "initialParticleSE" => "shadingEngine",
        _ => "",
    }
}

impl Scene {
    pub fn find(&self, name: &str) -> Option<usize> {
        self.by_name.get(name).copied()
    }

    pub fn add(&mut self, name: &str, ty: &str, at: (usize, usize)) -> usize {
        let id = self.nodes.len();
        self.nodes.push(Node {
            name: name.to_string(),
            ty: ty.to_string(),
            at,
            attrs: BTreeMap::new(),
            implicit: false,
            parent: None,
        });
        self.by_name.insert(name.to_string(), id);
        id
    }

    /// A default node (`:lambert1`): found, or added with its known type.
    pub fn default_node(&mut self, name: &str, at: (usize, usize)) -> usize {
        match self.find(name) {
            Some(id) => id,
            None => {
                let id = self.add(name, default_type(name), at);
                self.nodes[id].implicit = true;
                id
            }
        }
    }

    pub fn connect(&mut self, c: Conn) {
        let i = self.conns.len();
        self.incoming
            .entry(c.dst)
            .or_default()
            .insert(c.dst_attr.clone(), i);
        self.conns.push(c);
    }

    /// The connection into `node`'s attribute `key`.
    pub fn input(&self, node: usize, key: &str) -> Option<&Conn> {
        self.incoming.get(&node)?.get(key).map(|&i| &self.conns[i])
    }

    /// Every connection into `node`, by destination key.
    pub fn inputs(&self, node: usize) -> impl Iterator<Item = (&str, &Conn)> {
        self.incoming
            .get(&node)
            .into_iter()
            .flatten()
            .map(|(k, &i)| (k.as_str(), &self.conns[i]))
    }

    /// The connections out of `node`.
    pub fn outputs(&self, node: usize) -> impl Iterator<Item = &Conn> {
        self.conns.iter().filter(move |c| c.src == node)
    }

    /// The indices of the multi attribute `multi` of `node` that are set or connected, sorted.
    pub fn indices(&self, node: usize, multi: &str) -> Vec<u32> {
        let prefix = format!("{multi}[");
        let index = |k: &str| -> Option<u32> {
            let rest = k.strip_prefix(&prefix)?;
            rest[..rest.find(']')?].parse().ok()
        };
        let mut out: Vec<u32> = self.nodes[node]
            .attrs
            .keys()
            .map(String::as_str)
            .chain(self.inputs(node).map(|(k, _)| k))
            .filter_map(index)
            .collect();
        out.sort_unstable();
        out.dedup();
        out
    }
}
