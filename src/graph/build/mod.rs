//! AST to [`Graph`]: name resolution, node-group inlining, argument matching, type checking.
//!
//! Bindings are declarative (a `let` may use one defined below it, as in a node network), so
//! they are ordered by their dependencies first; a loop among them is a cycle error. Every
//! mistake is reported, not just the first: a failed expression becomes [`Val::Error`] and
//! checking goes on.
//!
//! One job per file: [`scope`] (a shader body: bindings, their order, outputs), [`expr`]
//! (expressions and name resolution), [`args`] (matching a call's arguments to a node's
//! ports), [`types`] (generic resolution and type checks, adding the node), [`inline`]
//! (node groups: another shader used like a node), [`hints`] (messages and "did you mean").
//! The finished graph goes through [`validate`](super::validate) like every other producer's.

mod args;
mod expr;
pub(crate) mod hints;
mod inline;
mod scope;
mod types;

use super::library::Library;
use super::{Graph, GraphOutput, Node, NodeKind, Param, Source};
use crate::lang::ast::{Expr, Ident, Shader};
use crate::lang::{Diagnostic, Diagnostics, FileId};
use crate::nodes::{self, PortType};
use crate::types::{Type, Value};
use petgraph::stable_graph::NodeIndex;
use scope::Scope;
use std::rc::Rc;

pub use hints::{did_you_mean, node_names, signature};

/// The build-time value of an expression.
#[derive(Clone, Debug)]
pub(crate) enum Val {
    /// One value of a known type.
    One(Source, Type),
    /// Several named outputs (a node with several outputs, or an inlined shader); which one is
    /// meant is decided where it is used (member access, or the first that fits).
    Many(Rc<Vec<(String, Source, Type)>>),
    /// An identifier that names nothing in scope: valid only where an enum value is expected.
    Name(Ident),
    /// Already reported.
    Error,
}

pub(crate) struct Builder<'l> {
    pub lib: &'l Library,
    pub graph: Graph,
    pub diags: Diagnostics,
    /// Shaders being inlined, outermost first (a shader using itself is an error).
    stack: Vec<(FileId, String)>,
}

/// Builds the graph of shader `name` in `file` with its parameters exposed.
pub fn build_shader(lib: &Library, file: FileId, name: &str) -> (Graph, Diagnostics) {
    let mut b = Builder::new(lib);
    match lib.find_shader(file, name) {
        Some((f, shader)) => {
            b.graph.name = shader.name.name.clone();
            b.top_level(f, shader);
        }
        None => b.diags.push(Diagnostic::error(
            "E0210",
            format!("no shader `{name}` in this file"),
        )),
    }
    if !b.diags.has_errors() {
        // The builder's own checks make this hold; a failure here is a bug in the builder,
        // reported as a diagnostic rather than compiled into a wrong program.
        if let Err(d) = super::validate(&b.graph) {
            b.diags.extend(d);
        }
    }
    (b.graph, b.diags)
}

impl<'l> Builder<'l> {
    pub(crate) fn new(lib: &'l Library) -> Builder<'l> {
        Builder {
            lib,
            graph: Graph::default(),
            diags: Diagnostics::default(),
            stack: Vec::new(),
        }
    }

    /// Whether the body being built is the graph's own shader, not an inlined node group.
    pub(crate) fn at_top_level(&self) -> bool {
        self.stack.len() == 1
    }

    /// An expression outside any shader body (a test's `expect`), as one value.
    pub(crate) fn free_expr(&mut self, file: FileId, e: &Expr) -> Option<(Source, Type)> {
        let mut scope = Scope::default();
        let v = self.expr(file, e, &mut scope, None);
        self.single(v, None, e.span)
    }

    /// The shader's parameters become parameter nodes; its outs become the graph's outputs.
    fn top_level(&mut self, file: FileId, shader: &Shader) {
        let bound = shader
            .params
            .iter()
            .map(|p| {
                let v = self.param_node(file, p);
                (p.name.name.clone(), v)
            })
            .collect();
        self.stack.push((file, shader.name.name.clone()));
        let outs = self.body(file, shader, bound);
        self.stack.pop();
        for (name, src, ty, span) in outs {
            self.graph.outputs.push(GraphOutput {
                name,
                ty,
                source: src,
                span: Some(span),
            });
        }
        if self.graph.outputs.is_empty() && !self.diags.has_errors() {
            self.diags.push(
                Diagnostic::error(
                    "E0212",
                    format!("shader `{}` has no `out`", shader.name.name),
                )
                .at(shader.name.span, "declares no output")
                .hint("add e.g. `out color Ci = ...`"),
            );
        }
    }

    /// One exposed parameter: its type, its default, and the parameter node that stands for it.
    fn param_node(&mut self, file: FileId, p: &crate::lang::ast::Param) -> Val {
        let Some(ty) = self.param_type(&p.ty) else {
            return Val::Error;
        };
        let default = match &p.default {
            Some(e) => match self.constant(file, e, ty) {
                Some(v) => v,
                None => return Val::Error,
            },
            None => match types::zero_of(ty) {
                Some(v) => v,
                None => {
                    self.diags.push(
                        Diagnostic::error(
                            "E0211",
                            format!("parameter `{}` needs a default", p.name.name),
                        )
                        .at(p.name.span, "no default value")
                        .hint(format!("write `{} {} = ...`", p.ty.name, p.name.name)),
                    );
                    return Val::Error;
                }
            },
        };
        let index = self.graph.params.len();
        self.graph.params.push(Param {
            name: p.name.name.clone(),
            ty,
            default,
            span: Some(p.name.span),
        });
        let node = self.graph.dag.add_node(Node {
            kind: NodeKind::Param(index),
            inputs: Vec::new(),
            input_types: Vec::new(),
            entries: 0,
            generic: ty,
            output_types: vec![ty],
            span: Some(p.name.span),
            input_spans: Vec::new(),
            label: Some(p.name.name.clone()),
        });
        Val::One(Source::Node(node, 0), ty)
    }

    fn param_type(&mut self, ty: &Ident) -> Option<Type> {
        let t = Type::from_keyword(&ty.name);
        if t.is_none() {
            self.unknown_type(ty);
        }
        t
    }

    /// An expression that must be a constant (parameter defaults, stop positions).
    pub(crate) fn constant(&mut self, file: FileId, e: &Expr, ty: Type) -> Option<Value> {
        let before: std::collections::HashSet<NodeIndex> = self.graph.dag.node_indices().collect();
        let v = self.constant_value(file, e, ty);
        // The nodes built to compute the constant are not part of the graph.
        let added: Vec<NodeIndex> = self
            .graph
            .dag
            .node_indices()
            .filter(|n| !before.contains(n))
            .collect();
        for n in added {
            self.graph.dag.remove_node(n);
        }
        v
    }

    fn constant_value(&mut self, file: FileId, e: &Expr, ty: Type) -> Option<Value> {
        let mut scope = Scope::default();
        let v = self.expr(file, e, &mut scope, Some(PortType::Fixed(ty)));
        match self.single(v, Some(ty), e.span) {
            Some((Source::Const(v), vt)) => match v.coerce(ty) {
                Some(v) => Some(v),
                None => {
                    self.type_mismatch(e.span, ty, vt, "this value");
                    None
                }
            },
            Some((Source::Node(n, o), _)) => match self.fold(n, o) {
                Some(v) => v.coerce(ty),
                None => {
                    self.diags.push(
                        Diagnostic::error("E0214", "expected a constant")
                            .at(e.span, "this depends on the shading context")
                            .hint("defaults and positions must be known before rendering"),
                    );
                    None
                }
            },
            None => None,
        }
    }

    /// Folds the pure nodes under output `o` of `n` whose inputs are all constant (used for
    /// defaults and positions), with an explicit stack so a long chain cannot overflow it.
    fn fold(&mut self, n: NodeIndex, o: u16) -> Option<Value> {
        let mut values: std::collections::HashMap<NodeIndex, Vec<Option<Value>>> =
            Default::default();
        let mut stack = vec![n];
        while let Some(&m) = stack.last() {
            if values.contains_key(&m) {
                stack.pop();
                continue;
            }
            let node = &self.graph.dag[m];
            let NodeKind::Op(def) = node.kind else {
                return None;
            };
            if !def.is_pure() {
                return None;
            }
            let mut inputs = Vec::with_capacity(node.inputs.len());
            let mut pending = false;
            for i in 0..node.inputs.len() {
                match self.graph.input(m, i) {
                    Source::Const(v) => inputs.push(v),
                    Source::Node(s, so) => match values.get(&s) {
                        Some(vs) => inputs.push(vs.get(so as usize)?.clone()?),
                        None => {
                            stack.push(s);
                            pending = true;
                        }
                    },
                }
            }
            if pending {
                continue;
            }
            stack.pop();
            let regs = nodes::evaluate(
                def,
                &inputs,
                node.entries,
                node.generic,
                &crate::eval::GivenContext::default(),
            )
            .ok()?;
            let outs = node
                .output_types
                .iter()
                .zip(&regs)
                .map(|(t, r)| Value::from_register(*t, *r))
                .collect();
            values.insert(m, outs);
        }
        values.remove(&n)?.get(o as usize).cloned().flatten()
    }

    /// `path` as written in `file`, joined to that file's folder and made absolute, so the
    /// graph means the same file wherever it is exported or compiled from.
    fn resolve_path(&self, file: FileId, path: &str) -> String {
        let dir = self
            .lib
            .sources
            .get(file)
            .path
            .parent()
            .unwrap_or(std::path::Path::new(""));
        let joined = dir.join(path);
        std::path::absolute(&joined)
            .unwrap_or(joined)
            .to_string_lossy()
            .into_owned()
    }
}
