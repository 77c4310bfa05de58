//! AST to [`Graph`]: name resolution, node-group inlining, argument matching, type checking.
//!
//! Bindings are declarative (a `let` may use one defined below it, as in a node network), so
//! they are ordered by their dependencies first; a loop among them is a cycle error. Every
//! mistake is reported, not just the first: a failed expression becomes [`Val::Error`] and
//! checking goes on.

use super::library::Library;
use super::{Edge, Graph, GraphOutput, Input, Node, NodeKind, Param, Source};
use crate::lang::ast::{Arg, Expr, ExprKind, Ident, Shader, Stmt, Stop};
use crate::lang::{Diagnostic, Diagnostics, FileId, Span};
use crate::nodes::{self, Default as PortDefault, NodeDef, Port, PortType, VariadicSyntax};
use crate::types::{Type, Value};
use glam::Vec3;
use petgraph::graph::DiGraph;
use petgraph::stable_graph::NodeIndex;
use std::collections::HashMap;
use std::rc::Rc;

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

/// Widening order of the generic numeric types.
fn rank(t: Type) -> Option<u8> {
    match t {
        Type::Float | Type::Int | Type::Bool => Some(0),
        Type::Vec2 => Some(1),
        Type::Vec3 => Some(2),
        Type::Color => Some(3),
        _ => None,
    }
}

fn generic_of(types: impl Iterator<Item = Type>) -> Type {
    types
        .filter_map(|t| rank(t).map(|r| (r, t)))
        .max_by_key(|(r, _)| *r)
        .map_or(Type::Float, |(r, t)| if r == 0 { Type::Float } else { t })
}

/// sRGB-encoded byte to linear (NODES.md §1): `#rrggbb` literals are decoded once, here.
pub fn srgb_byte_to_linear(b: u8) -> f32 {
    let x = b as f32 / 255.0;
    if x <= 0.04045 {
        x / 12.92
    } else {
        ((x + 0.055) / 1.055).powf(2.4)
    }
}

pub(crate) struct Builder<'l> {
    pub lib: &'l Library,
    pub graph: Graph,
    pub diags: Diagnostics,
    /// Shaders being inlined, outermost first (a shader using itself is an error).
    stack: Vec<(FileId, String)>,
}

/// A lexical scope: the bindings of one shader body.
#[derive(Default)]
struct Scope {
    vals: HashMap<String, Val>,
    used: HashMap<String, bool>,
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

    /// An expression outside any shader body (a test's `expect`), as one value.
    pub(crate) fn free_expr(&mut self, file: FileId, e: &Expr) -> Option<(Source, Type)> {
        let mut scope = Scope::default();
        let v = self.expr(file, e, &mut scope, None);
        self.single(v, None, e.span)
    }

    /// The shader's parameters become parameter nodes; its outs become the graph's outputs.
    fn top_level(&mut self, file: FileId, shader: &Shader) {
        let mut bound = Vec::new();
        for p in &shader.params {
            let Some(ty) = self.param_type(&p.ty) else {
                bound.push((p.name.name.clone(), Val::Error));
                continue;
            };
            let default = match &p.default {
                Some(e) => match self.constant(file, e, ty) {
                    Some(v) => v,
                    None => {
                        bound.push((p.name.name.clone(), Val::Error));
                        continue;
                    }
                },
                None => match zero_of(ty) {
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
                        bound.push((p.name.name.clone(), Val::Error));
                        continue;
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
            bound.push((p.name.name.clone(), Val::One(Source::Node(node, 0), ty)));
        }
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

    fn param_type(&mut self, ty: &Ident) -> Option<Type> {
        let t = Type::from_keyword(&ty.name);
        if t.is_none() {
            let mut d = Diagnostic::error("E0213", format!("unknown type `{}`", ty.name))
                .at(ty.span, "not a type");
            if let Some(s) = nodes::closest(&ty.name, Type::PARAM_KEYWORDS.iter().copied()) {
                d = d.hint(format!("did you mean `{s}`?"));
            } else {
                d = d.hint(format!("types are {}", Type::PARAM_KEYWORDS.join(", ")));
            }
            self.diags.push(d);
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

    /// Folds a pure node whose inputs are all constant (used for defaults and positions).
    fn fold(&mut self, n: NodeIndex, o: u16) -> Option<Value> {
        let node = &self.graph.dag[n];
        let NodeKind::Op(def) = node.kind else {
            return None;
        };
        if !def.is_pure() {
            return None;
        }
        let mut vals = Vec::new();
        for i in 0..node.inputs.len() {
            match self.graph.input(n, i) {
                Source::Const(v) => vals.push(v),
                Source::Node(m, mo) => vals.push(self.fold(m, mo)?),
            }
        }
        let node = &self.graph.dag[n];
        let regs = nodes::evaluate(
            def,
            &vals,
            node.entries,
            node.generic,
            &crate::eval::GivenContext::default(),
        )
        .ok()?;
        Value::from_register(node.output_types[o as usize], regs[o as usize])
    }

    /// Builds a shader body with its parameters bound; returns its outs.
    fn body(
        &mut self,
        file: FileId,
        shader: &Shader,
        params: Vec<(String, Val)>,
    ) -> Vec<(String, Source, Type, Span)> {
        let mut scope = Scope::default();
        for (name, v) in params {
            scope.used.insert(name.clone(), true);
            scope.vals.insert(name, v);
        }
        // Collect bindings, reporting duplicates.
        let mut lets: Vec<(&Ident, &Expr)> = Vec::new();
        let mut first: HashMap<&str, Span> = HashMap::new();
        for p in &shader.params {
            first.insert(&p.name.name, p.name.span);
        }
        for stmt in &shader.body {
            if let Stmt::Let { name, value, .. } = stmt {
                if let Some(&prev) = first.get(name.name.as_str()) {
                    self.diags.push(
                        Diagnostic::error("E0220", format!("`{}` is defined twice", name.name))
                            .at(name.span, "defined again here")
                            .also(prev, "first defined here")
                            .hint("rename one of them"),
                    );
                    continue;
                }
                first.insert(&name.name, name.span);
                lets.push((name, value));
            }
        }
        // Order bindings by their dependencies; report loops.
        let index: HashMap<&str, usize> = lets
            .iter()
            .enumerate()
            .map(|(i, (n, _))| (n.name.as_str(), i))
            .collect();
        let mut deps = DiGraph::<usize, ()>::new();
        let ids: Vec<_> = (0..lets.len()).map(|i| deps.add_node(i)).collect();
        for (i, (_, e)) in lets.iter().enumerate() {
            let mut refs = Vec::new();
            free_names(e, &mut refs);
            for r in refs {
                if let Some(&j) = index.get(r) {
                    deps.update_edge(ids[j], ids[i], ());
                }
            }
        }
        let mut in_cycle = vec![false; lets.len()];
        for scc in petgraph::algo::tarjan_scc(&deps) {
            let looped = scc.len() > 1 || deps.contains_edge(scc[0], scc[0]);
            if looped {
                let mut members: Vec<usize> = scc.iter().map(|&n| deps[n]).collect();
                members.sort_unstable();
                let names: Vec<&str> = members.iter().map(|&i| lets[i].0.name.as_str()).collect();
                let (head, _) = lets[members[0]];
                let mut d = Diagnostic::error(
                    "E0221",
                    format!("cycle between bindings: {}", cycle_text(&names)),
                )
                .at(head.span, "this binding depends on itself")
                .hint("a shading network must be acyclic: break the loop with a parameter or a separate value");
                for &m in &members[1..] {
                    d = d.also(lets[m].0.span, "part of the cycle");
                }
                self.diags.push(d);
                for m in members {
                    in_cycle[m] = true;
                }
            }
        }
        let order = petgraph::algo::toposort(
            &petgraph::visit::NodeFiltered::from_fn(&deps, |n| !in_cycle[deps[n]]),
            None,
        )
        .unwrap_or_default();
        for (i, _) in lets.iter().enumerate() {
            if in_cycle[i] {
                scope.vals.insert(lets[i].0.name.clone(), Val::Error);
            }
        }
        for n in order {
            let i = deps[n];
            let (name, e) = lets[i];
            let v = self.expr(file, e, &mut scope, None);
            if let Val::One(Source::Node(node, _), _) = &v {
                let w = &mut self.graph.dag[*node];
                if w.label.is_none() {
                    w.label = Some(name.name.clone());
                }
            }
            scope.vals.insert(name.name.clone(), v);
            scope.used.entry(name.name.clone()).or_insert(false);
        }
        // Outputs.
        let mut outs = Vec::new();
        let mut out_names: HashMap<&str, Span> = HashMap::new();
        for stmt in &shader.body {
            let Stmt::Out {
                ty, name, value, ..
            } = stmt
            else {
                continue;
            };
            if let Some(&prev) = out_names.get(name.name.as_str()) {
                self.diags.push(
                    Diagnostic::error("E0222", format!("output `{}` is declared twice", name.name))
                        .at(name.span, "declared again here")
                        .also(prev, "first declared here")
                        .hint("each `out` needs its own name"),
                );
                continue;
            }
            out_names.insert(&name.name, name.span);
            let Some(t) = self.param_type(ty) else {
                continue;
            };
            let v = self.expr(file, value, &mut scope, Some(PortType::Fixed(t)));
            if let Some((src, vt)) = self.single(v, Some(t), value.span) {
                if !vt.coerces_to(t) {
                    self.type_mismatch(value.span, t, vt, &format!("output `{}`", name.name));
                    continue;
                }
                let src = match src {
                    Source::Const(c) => Source::Const(c.coerce(t).unwrap_or(c)),
                    s => s,
                };
                outs.push((name.name.clone(), src, t, name.span));
            }
        }
        // Unused bindings.
        for (name, _) in &lets {
            if scope.used.get(name.name.as_str()) == Some(&false) && !name.name.starts_with('_') {
                self.diags.push(
                    Diagnostic::warning("W0001", format!("`{}` is never used", name.name))
                        .at(name.span, "unused binding")
                        .hint(
                            "use it in an `out`, or remove it (prefix with `_` to keep it quiet)",
                        ),
                );
            }
        }
        outs
    }

    /// Resolves a build-time value to one output, preferring one that fits `want`.
    pub(crate) fn single(
        &mut self,
        v: Val,
        want: Option<Type>,
        span: Span,
    ) -> Option<(Source, Type)> {
        let one = self.pick(v, want, span)?;
        // A file name where a texture is wanted resolves against the file that wrote it.
        Some(match one {
            (Source::Const(Value::String(path)), _) if want == Some(Type::Texture) => (
                Source::Const(Value::Texture(self.resolve_path(span.file, &path))),
                Type::Texture,
            ),
            one => one,
        })
    }

    fn pick(&mut self, v: Val, want: Option<Type>, span: Span) -> Option<(Source, Type)> {
        match v {
            Val::One(s, t) => Some((s, t)),
            Val::Many(outs) => {
                let pick = want
                    .and_then(|w| outs.iter().find(|(_, _, t)| *t == w))
                    .or_else(|| want.and_then(|w| outs.iter().find(|(_, _, t)| t.coerces_to(w))))
                    .or(outs.first());
                pick.map(|(_, s, t)| (s.clone(), *t))
            }
            Val::Name(id) => {
                self.unknown_name(&id, std::iter::empty());
                let _ = span;
                None
            }
            Val::Error => None,
        }
    }

    /// `id` names nothing; `in_scope` are the bindings and parameters it may be a typo of.
    fn unknown_name<'a>(&mut self, id: &Ident, in_scope: impl Iterator<Item = &'a str>) {
        let mut d = Diagnostic::error("E0201", format!("unknown name `{}`", id.name))
            .at(id.span, "not defined");
        let mut local: Vec<&str> = in_scope.collect();
        local.sort_unstable();
        let s =
            nodes::closest(&id.name, local.iter().copied()).or_else(|| nodes::suggest(&id.name));
        if let Some(s) = s {
            d = d.hint(format!("did you mean `{s}`?"));
        } else {
            d = d.hint("define it with `let`, declare it as a parameter, or import the shader that defines it");
        }
        self.diags.push(d);
    }

    fn type_mismatch(&mut self, span: Span, want: Type, got: Type, what: &str) {
        let hint = match (got, want) {
            (Type::Color, Type::Float) => "use `luma(c)` to turn a colour into a float".to_string(),
            (Type::String, _) => "remove the quotes".to_string(),
            _ => format!("{what} must be {}", with_article(want)),
        };
        self.diags.push(
            Diagnostic::error(
                "E0230",
                format!("type mismatch: expected {want}, found {got}"),
            )
            .at(span, format!("this is a {got}"))
            .hint(hint),
        );
    }

    fn expr(&mut self, file: FileId, e: &Expr, scope: &mut Scope, want: Option<PortType>) -> Val {
        let k = |v: Value| {
            let t = v.ty();
            Val::One(Source::Const(v), t)
        };
        match &e.kind {
            ExprKind::Float(x) => k(Value::Float(*x as f32)),
            ExprKind::Int(i) => k(Value::Int(*i)),
            ExprKind::Bool(b) => k(Value::Bool(*b)),
            ExprKind::Str(s) => k(Value::String(s.clone())),
            ExprKind::Hex([r, g, b]) => k(Value::Color(Vec3::new(
                srgb_byte_to_linear(*r),
                srgb_byte_to_linear(*g),
                srgb_byte_to_linear(*b),
            ))),
            ExprKind::Ident(id) => {
                if matches!(want, Some(PortType::Enum(_))) {
                    return Val::Name(id.clone());
                }
                if let Some(v) = scope.vals.get(&id.name) {
                    scope.used.insert(id.name.clone(), true);
                    return v.clone();
                }
                if self.lib.find_shader(file, &id.name).is_some() {
                    return self.call(file, id, &[], None, e.span, scope);
                }
                if let Some(def) = nodes::find(&id.name) {
                    if def
                        .inputs
                        .iter()
                        .all(|p| p.default != PortDefault::Required)
                        && def.variadic.is_none_or(|v| v.min == 0)
                    {
                        return self.node_call(file, def, &[], None, e.span, scope);
                    }
                }
                // Not an enum port, so the name must be a value: report it here, where the
                // names in scope are known for the suggestion.
                self.unknown_name(id, scope.vals.keys().map(String::as_str));
                Val::Error
            }
            ExprKind::Member { base, member } => {
                let b = self.expr(file, base, scope, None);
                match b {
                    Val::Many(outs) => match outs.iter().find(|(n, _, _)| *n == member.name) {
                        Some((_, s, t)) => Val::One(s.clone(), *t),
                        None => {
                            let names: Vec<&str> =
                                outs.iter().map(|(n, _, _)| n.as_str()).collect();
                            let mut d =
                                Diagnostic::error("E0202", format!("no output `{}`", member.name))
                                    .at(member.span, "not an output of this node");
                            d = match nodes::closest(&member.name, names.iter().copied()) {
                                Some(s) => d.hint(format!("did you mean `{s}`?")),
                                None => d.hint(format!("its outputs are {}", names.join(", "))),
                            };
                            self.diags.push(d);
                            Val::Error
                        }
                    },
                    Val::One(src, t) => match self.component(src, t, member, e.span) {
                        Some(v) => v,
                        None => {
                            self.diags.push(
                                Diagnostic::error(
                                    "E0203",
                                    format!("a {t} has no output `{}`", member.name),
                                )
                                .at(member.span, "no such output")
                                .hint(match t {
                                    Type::Color => "a colour's components are .r, .g, .b",
                                    Type::Vec3 => "a vec3's components are .x, .y, .z",
                                    Type::Vec2 => "a vec2's components are .x, .y",
                                    _ => "member access picks one output of a node with several outputs",
                                }),
                            );
                            Val::Error
                        }
                    },
                    Val::Name(id) => {
                        self.unknown_name(&id, std::iter::empty());
                        Val::Error
                    }
                    Val::Error => Val::Error,
                }
            }
            ExprKind::Call {
                callee,
                args,
                stops,
            } => self.call(file, callee, args, stops.as_deref(), e.span, scope),
            ExprKind::Unary { op, operand } => {
                let def = nodes::find(op.node_name()).expect("operator nodes are registered");
                let args = [Arg {
                    name: None,
                    value: (**operand).clone(),
                    span: operand.span,
                }];
                self.node_call(file, def, &args, None, e.span, scope)
            }
            ExprKind::Binary { op, lhs, rhs } => {
                let def = nodes::find(op.node_name()).expect("operator nodes are registered");
                let args = [
                    Arg {
                        name: None,
                        value: (**lhs).clone(),
                        span: lhs.span,
                    },
                    Arg {
                        name: None,
                        value: (**rhs).clone(),
                        span: rhs.span,
                    },
                ];
                self.node_call(file, def, &args, None, e.span, scope)
            }
        }
    }

    fn call(
        &mut self,
        file: FileId,
        callee: &Ident,
        args: &[Arg],
        stops: Option<&[Stop]>,
        span: Span,
        scope: &mut Scope,
    ) -> Val {
        if let Some((f, shader)) = self.lib.find_shader(file, &callee.name) {
            if nodes::find(&callee.name).is_some() {
                // A shader may not hide a built-in node; reported where the shader is checked.
            }
            return self.group_call(file, f, shader, args, span, scope);
        }
        match nodes::find(&callee.name) {
            Some(def) => self.node_call(file, def, args, stops, span, scope),
            None => {
                let shaders: Vec<&str> = self
                    .lib
                    .visible(file)
                    .into_iter()
                    .map(|(_, s)| s.name.name.as_str())
                    .collect();
                let hint = did_you_mean(&callee.name, shaders.iter().copied())
                    .or_else(|| did_you_mean(&callee.name, node_names()))
                    .unwrap_or_else(|| {
                        "`shadetree nodes` lists every node; shaders from other files need an `import`".into()
                    });
                self.diags.push(
                    Diagnostic::error("E0204", format!("unknown node `{}`", callee.name))
                        .at(callee.span, "not a node or shader")
                        .hint(hint),
                );
                // Still check the arguments, so their mistakes are reported too.
                for a in args {
                    let _ = self.expr(file, &a.value, scope, None);
                }
                Val::Error
            }
        }
    }

    /// Inlines another shader (a node group): its parameters are bound to the arguments.
    fn group_call(
        &mut self,
        file: FileId,
        target_file: FileId,
        shader: &'l Shader,
        args: &[Arg],
        span: Span,
        scope: &mut Scope,
    ) -> Val {
        let key = (target_file, shader.name.name.clone());
        if self.stack.contains(&key) {
            let chain: Vec<&str> = self
                .stack
                .iter()
                .skip_while(|k| **k != key)
                .map(|(_, n)| n.as_str())
                .chain(std::iter::once(shader.name.name.as_str()))
                .collect();
            self.diags.push(
                Diagnostic::error(
                    "E0223",
                    format!("shader `{}` uses itself", shader.name.name),
                )
                .at(span, "this use makes a cycle")
                .hint(format!("the chain is {}", chain.join(" -> "))),
            );
            return Val::Error;
        }
        // Match arguments to parameters.
        let mut given: Vec<Option<&Arg>> = vec![None; shader.params.len()];
        let mut positional = 0;
        for a in args {
            let slot = match &a.name {
                None => {
                    let s = positional;
                    positional += 1;
                    if s >= shader.params.len() {
                        self.diags.push(
                            Diagnostic::error(
                                "E0240",
                                format!(
                                    "too many arguments: `{}` takes {}",
                                    shader.name.name,
                                    shader.params.len()
                                ),
                            )
                            .at(a.span, "extra argument")
                            .hint(signature_of_shader(shader)),
                        );
                        continue;
                    }
                    s
                }
                Some(n) => match shader.params.iter().position(|p| p.name.name == n.name) {
                    Some(s) => s,
                    None => {
                        self.unknown_argument(
                            n,
                            shader.params.iter().map(|p| p.name.name.as_str()),
                            &shader.name.name,
                        );
                        continue;
                    }
                },
            };
            if given[slot].is_some() {
                self.diags.push(
                    Diagnostic::error(
                        "E0242",
                        format!("`{}` is given twice", shader.params[slot].name.name),
                    )
                    .at(a.span, "given again here")
                    .hint("give each argument once"),
                );
                continue;
            }
            given[slot] = Some(a);
        }
        let mut bound = Vec::new();
        for (p, a) in shader.params.iter().zip(given) {
            let Some(ty) = Type::from_keyword(&p.ty.name) else {
                bound.push((p.name.name.clone(), Val::Error));
                continue;
            };
            let v = match (a, &p.default) {
                (Some(a), _) => {
                    let v = self.expr(file, &a.value, scope, Some(PortType::Fixed(ty)));
                    match self.single(v, Some(ty), a.span) {
                        Some((s, t)) if t.coerces_to(ty) => Val::One(s, ty),
                        Some((_, t)) => {
                            self.type_mismatch(
                                a.value.span,
                                ty,
                                t,
                                &format!("parameter `{}`", p.name.name),
                            );
                            Val::Error
                        }
                        None => Val::Error,
                    }
                }
                (None, Some(d)) => {
                    let mut empty = Scope::default();
                    let v = self.expr(target_file, d, &mut empty, Some(PortType::Fixed(ty)));
                    match self.single(v, Some(ty), d.span) {
                        Some((s, _)) => Val::One(s, ty),
                        None => Val::Error,
                    }
                }
                (None, None) => match zero_of(ty) {
                    Some(z) => Val::One(Source::Const(z), ty),
                    None => Val::Error,
                },
            };
            bound.push((p.name.name.clone(), v));
        }
        self.stack.push(key);
        let errors = self.diags.iter().filter(|d| d.is_error()).count();
        let outs = self.body(target_file, shader, bound);
        self.stack.pop();
        if self.diags.iter().filter(|d| d.is_error()).count() > errors {
            return Val::Error;
        }
        Val::Many(Rc::new(
            outs.into_iter().map(|(n, s, t, _)| (n, s, t)).collect(),
        ))
    }

    fn unknown_argument<'a>(
        &mut self,
        name: &Ident,
        ports: impl Iterator<Item = &'a str> + Clone,
        node: &str,
    ) {
        let list: Vec<&str> = ports.clone().collect();
        let hint = match nodes::closest(&name.name, ports) {
            Some(s) => format!("did you mean `{s}`?"),
            None => format!("`{node}` takes {}", list.join(", ")),
        };
        self.diags.push(
            Diagnostic::error("E0241", format!("`{node}` has no argument `{}`", name.name))
                .at(name.span, "unknown argument")
                .hint(hint),
        );
    }

    /// A call of a registry node: match arguments to ports, build inputs, check types.
    fn node_call(
        &mut self,
        file: FileId,
        def: &'static NodeDef,
        args: &[Arg],
        stops: Option<&[Stop]>,
        span: Span,
        scope: &mut Scope,
    ) -> Val {
        let fixed = def.inputs.len();
        // With positional or record entries (`bspline(t, c0, c1, ..., degree: 2)`,
        // `layeredTexture(layer(a), layer(b))`), positional arguments fill only the leading
        // required ports; optional ones are given by name.
        let positional_fixed = if def
            .variadic
            .is_some_and(|v| v.syntax != VariadicSyntax::Stops)
        {
            def.inputs
                .iter()
                .take_while(|p| p.default == PortDefault::Required)
                .count()
        } else {
            fixed
        };
        // Each flattened input: (port, expression or default, span).
        let mut slots: Vec<Option<(&Expr, Span)>> = vec![None; fixed];
        let mut extra: Vec<&Arg> = Vec::new();
        let mut positional = 0;
        let mut ok = true;
        for a in args {
            match &a.name {
                None => {
                    if positional < positional_fixed {
                        slots[positional] = Some((&a.value, a.span));
                        positional += 1;
                    } else if def
                        .variadic
                        .is_some_and(|v| v.syntax != VariadicSyntax::Stops)
                    {
                        extra.push(a);
                    } else {
                        self.diags.push(
                            Diagnostic::error(
                                "E0240",
                                format!("too many arguments: `{}` takes {fixed}", def.name),
                            )
                            .at(a.span, "extra argument")
                            .hint(signature(def)),
                        );
                        ok = false;
                    }
                }
                Some(n) => match def.input(&n.name) {
                    Some(i) if slots[i].is_some() => {
                        self.diags.push(
                            Diagnostic::error("E0242", format!("`{}` is given twice", n.name))
                                .at(n.span, "given again here")
                                .hint("give each argument once, by position or by name"),
                        );
                        ok = false;
                    }
                    Some(i) => slots[i] = Some((&a.value, a.span)),
                    None => {
                        self.unknown_argument(n, def.inputs.iter().map(|p| p.name), def.name);
                        ok = false;
                    }
                },
            }
        }
        // Variadic entries.
        let mut entries: Vec<Vec<Option<(&Expr, Span)>>> = Vec::new();
        match (def.variadic, stops) {
            (Some(v), Some(stops)) if v.syntax == VariadicSyntax::Stops => {
                for s in stops {
                    entries.push(vec![
                        Some((&s.position, s.position.span)),
                        Some((&s.value, s.value.span)),
                    ]);
                }
            }
            (_, Some(stops)) => {
                let at = stops.first().map_or(span, |s| s.span);
                self.diags.push(
                    Diagnostic::error("E0243", format!("`{}` takes no stops block", def.name))
                        .at(at, "unexpected stops")
                        .hint("only ramp-like nodes take `{ position: value }` entries"),
                );
                ok = false;
            }
            _ => {}
        }
        if let Some(v) = def.variadic {
            match v.syntax {
                VariadicSyntax::Positional => {
                    for a in &extra {
                        entries.push(vec![Some((&a.value, a.span))]);
                    }
                }
                VariadicSyntax::Record(record) => {
                    for a in &extra {
                        match &a.value.kind {
                            ExprKind::Call {
                                callee,
                                args: rargs,
                                stops: None,
                            } if callee.name == record => {
                                let mut fields: Vec<Option<(&Expr, Span)>> =
                                    vec![None; v.fields.len()];
                                let mut pos = 0;
                                for ra in rargs {
                                    let slot = match &ra.name {
                                        None => {
                                            pos += 1;
                                            if pos > v.fields.len() {
                                                self.diags.push(
                                                    Diagnostic::error("E0240", format!("too many arguments: `{record}` takes {}", v.fields.len()))
                                                        .at(ra.span, "extra argument")
                                                        .hint(record_signature(record, v.fields)),
                                                );
                                                ok = false;
                                                continue;
                                            }
                                            pos - 1
                                        }
                                        Some(n) => {
                                            match v.fields.iter().position(|f| f.name == n.name) {
                                                Some(i) => i,
                                                None => {
                                                    self.unknown_argument(
                                                        n,
                                                        v.fields.iter().map(|f| f.name),
                                                        record,
                                                    );
                                                    ok = false;
                                                    continue;
                                                }
                                            }
                                        }
                                    };
                                    fields[slot] = Some((&ra.value, ra.span));
                                }
                                entries.push(fields);
                            }
                            _ => {
                                self.diags.push(
                                    Diagnostic::error(
                                        "E0244",
                                        format!("`{}` takes `{record}(...)` entries", def.name),
                                    )
                                    .at(a.value.span, format!("expected `{record}(...)`"))
                                    .hint(record_signature(record, v.fields)),
                                );
                                ok = false;
                            }
                        }
                    }
                }
                VariadicSyntax::Stops => {}
            }
            if entries.len() < v.min {
                self.diags.push(
                    Diagnostic::error(
                        "E0245",
                        format!("`{}` needs at least {} {}", def.name, v.min, v.name),
                    )
                    .at(span, format!("{} given", entries.len()))
                    .hint(signature(def)),
                );
                ok = false;
            }
        }
        // Build every input value.
        let ports: Vec<&Port> = def
            .inputs
            .iter()
            .chain(
                entries
                    .iter()
                    .flat_map(|_| def.variadic.map_or(&[][..], |v| v.fields).iter()),
            )
            .collect();
        let flat: Vec<Option<(&Expr, Span)>> = slots
            .into_iter()
            .chain(entries.iter().flatten().copied())
            .collect();
        let mut built: Vec<Option<(Source, Type, Option<Span>)>> = Vec::with_capacity(ports.len());
        for (port, slot) in ports.iter().zip(&flat) {
            let b = match slot {
                Some((e, sp)) => self.port_value(file, def, port, e, *sp, scope),
                None => match port.default {
                    PortDefault::Required => {
                        self.diags.push(
                            Diagnostic::error(
                                "E0246",
                                format!("`{}` needs its `{}` argument", def.name, port.name),
                            )
                            .at(span, format!("`{}` missing", port.name))
                            .hint(signature(def)),
                        );
                        None
                    }
                    PortDefault::Context(name) => {
                        let ctx_def =
                            nodes::find(name).expect("context defaults name registered nodes");
                        match self.node_call(file, ctx_def, &[], None, span, scope) {
                            Val::One(s, t) => Some((s, t, None)),
                            Val::Many(o) => o.first().map(|(_, s, t)| (s.clone(), *t, None)),
                            _ => None,
                        }
                    }
                    d => d.value().map(|v| {
                        let t = v.ty();
                        (Source::Const(v), t, None)
                    }),
                },
            };
            if b.is_none() {
                ok = false;
            }
            built.push(b);
        }
        if !ok {
            return Val::Error;
        }
        let built: Vec<(Source, Type, Option<Span>)> =
            built.into_iter().map(Option::unwrap).collect();
        // Generic type and type checks.
        let generic = generic_of(
            ports
                .iter()
                .zip(&built)
                .filter(|(p, _)| p.ty == PortType::Generic)
                .map(|(_, b)| b.1),
        );
        let mut inputs = Vec::with_capacity(built.len());
        let mut input_types = Vec::with_capacity(built.len());
        let mut input_spans = Vec::with_capacity(built.len());
        let mut edges = Vec::new();
        for (i, (port, (src, ty, sp))) in ports.iter().zip(built).enumerate() {
            let want = match port.ty {
                PortType::Fixed(t) => t,
                PortType::Generic => generic,
                PortType::Enum(_) => Type::Enum,
            };
            if !ty.coerces_to(want) {
                self.type_mismatch(sp.unwrap_or(span), want, ty, &format!("`{}`", port.name));
                ok = false;
                continue;
            }
            input_types.push(want);
            input_spans.push(sp);
            match src {
                Source::Const(v) => inputs.push(Input::Const(v.coerce(want).unwrap_or(v))),
                Source::Node(n, o) => {
                    inputs.push(Input::Connected);
                    edges.push((
                        n,
                        Edge {
                            output: o,
                            input: i as u16,
                        },
                    ));
                }
            }
        }
        if !ok {
            return Val::Error;
        }
        let output_types: Vec<Type> = def
            .outputs
            .iter()
            .map(|o| match o.ty {
                PortType::Fixed(t) => t,
                PortType::Generic => generic,
                PortType::Enum(_) => Type::Enum,
            })
            .collect();
        let node = self.graph.dag.add_node(Node {
            kind: NodeKind::Op(def),
            inputs,
            input_types,
            entries: entries.len(),
            generic,
            output_types: output_types.clone(),
            span: Some(span),
            input_spans,
            label: None,
        });
        for (src, w) in edges {
            self.graph.dag.add_edge(src, node, w);
        }
        if def.outputs.len() == 1 {
            Val::One(Source::Node(node, 0), output_types[0])
        } else {
            Val::Many(Rc::new(
                def.outputs
                    .iter()
                    .enumerate()
                    .map(|(i, o)| {
                        (
                            o.name.to_string(),
                            Source::Node(node, i as u16),
                            output_types[i],
                        )
                    })
                    .collect(),
            ))
        }
    }

    /// `c.g`, `p.x`, `uv().y`: one component of a colour or vector, through its split node.
    fn component(&mut self, src: Source, ty: Type, member: &Ident, span: Span) -> Option<Val> {
        let (node, names): (&str, &[&str]) = match ty {
            Type::Color => ("split", &["r", "g", "b"]),
            Type::Vec3 => ("splitVec3", &["x", "y", "z"]),
            Type::Vec2 => ("splitVec2", &["x", "y"]),
            _ => return None,
        };
        let index = names.iter().position(|n| *n == member.name)? as u16;
        let def = nodes::find(node).expect("split nodes are registered");
        let (input, edge) = match src {
            Source::Const(v) => (Input::Const(v), None),
            Source::Node(n, o) => (Input::Connected, Some((n, o))),
        };
        let n = self.graph.dag.add_node(Node {
            kind: NodeKind::Op(def),
            inputs: vec![input],
            input_types: vec![ty],
            entries: 0,
            generic: ty,
            output_types: vec![Type::Float; def.outputs.len()],
            span: Some(span),
            input_spans: vec![Some(span)],
            label: None,
        });
        if let Some((from, output)) = edge {
            self.graph.dag.add_edge(from, n, Edge { output, input: 0 });
        }
        Some(Val::One(Source::Node(n, index), Type::Float))
    }

    /// The value for one port from its argument expression.
    fn port_value(
        &mut self,
        file: FileId,
        def: &NodeDef,
        port: &Port,
        e: &Expr,
        span: Span,
        scope: &mut Scope,
    ) -> Option<(Source, Type, Option<Span>)> {
        if let PortType::Enum(names) = port.ty {
            let name = match &e.kind {
                ExprKind::Ident(id) => Some(id.name.as_str()),
                ExprKind::Str(s) => Some(s.as_str()),
                _ => None,
            };
            return match name {
                Some(n) if names.contains(&n) => Some((
                    Source::Const(Value::Enum(n.to_string())),
                    Type::Enum,
                    Some(e.span),
                )),
                _ => {
                    let written = name.map_or_else(|| "this".to_string(), |n| format!("`{n}`"));
                    let hint = name
                        .and_then(|n| nodes::closest(n, names.iter().copied()))
                        .map(|s| format!("did you mean `{s}`?"))
                        .unwrap_or_else(|| format!("choose one of {}", names.join(", ")));
                    self.diags.push(
                        Diagnostic::error(
                            "E0231",
                            format!(
                                "{written} is not a valid `{}` for `{}`",
                                port.name, def.name
                            ),
                        )
                        .at(e.span, format!("expected one of {}", names.join(", ")))
                        .hint(hint),
                    );
                    None
                }
            };
        }
        let want = match port.ty {
            PortType::Fixed(t) => Some(t),
            _ => None,
        };
        // In a texture port, `image("t.png")` names the file to sample, not a colour.
        let e = match (&e.kind, want) {
            (
                ExprKind::Call {
                    callee,
                    args,
                    stops: None,
                },
                Some(Type::Texture),
            ) if matches!(callee.name.as_str(), "image" | "file") => match args.as_slice() {
                [a] if a.name.as_ref().is_none_or(|n| n.name == "file") => &a.value,
                _ => {
                    self.diags.push(
                            Diagnostic::error(
                                "E0232",
                                format!("`{}` samples the texture itself: give `image` only its file", def.name),
                            )
                            .at(e.span, "options of `image` have no effect here")
                            .hint(format!("write `image(\"file.png\")` and set filter, wrap or colorspace on `{}`", def.name)),
                        );
                    return None;
                }
            },
            _ => e,
        };
        let v = self.expr(file, e, scope, Some(port.ty));
        let _ = span;
        let (src, ty) = self.single(v, want, e.span)?;
        Some((src, ty, Some(e.span)))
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

/// Names an expression refers to as values (not callees), for binding order.
fn free_names<'e>(e: &'e Expr, out: &mut Vec<&'e str>) {
    let mut stack = vec![e];
    while let Some(e) = stack.pop() {
        match &e.kind {
            ExprKind::Ident(id) => out.push(&id.name),
            ExprKind::Member { base, .. } => stack.push(base),
            ExprKind::Call { args, stops, .. } => {
                stack.extend(args.iter().map(|a| &a.value));
                if let Some(stops) = stops {
                    for s in stops {
                        stack.push(&s.position);
                        stack.push(&s.value);
                    }
                }
            }
            ExprKind::Unary { operand, .. } => stack.push(operand),
            ExprKind::Binary { lhs, rhs, .. } => {
                stack.push(lhs);
                stack.push(rhs);
            }
            _ => {}
        }
    }
}

fn cycle_text(names: &[&str]) -> String {
    let mut s: Vec<String> = names.iter().map(|n| format!("`{n}`")).collect();
    s.push(format!("`{}`", names[0]));
    s.join(" -> ")
}

/// Every registry node name and alias.
pub fn node_names() -> impl Iterator<Item = &'static str> + Clone {
    nodes::registry()
        .iter()
        .flat_map(|d| std::iter::once(d.name).chain(d.aliases.iter().copied()))
}

/// `did you mean `ramp`?` for a likely typo of one of `candidates`. Candidates tied for the
/// closest are all named, the same length first (`rmap`: `ramp` or `remap`), since picking
/// one by list order would hide the other.
pub fn did_you_mean<'a>(
    name: &str,
    candidates: impl Iterator<Item = &'a str> + Clone,
) -> Option<String> {
    let best = nodes::closest(name, candidates.clone())?;
    let lower = name.to_ascii_lowercase();
    let dist = |c: &str| nodes::edit_distance(&lower, &c.to_ascii_lowercase());
    let d = dist(best);
    let mut tied: Vec<&str> = candidates.filter(|c| dist(c) == d).collect();
    tied.sort_by_key(|c| (c.len().abs_diff(name.len()), *c));
    tied.dedup();
    let list: Vec<String> = tied.iter().map(|c| format!("`{c}`")).collect();
    Some(format!("did you mean {}?", list.join(" or ")))
}

/// `a float`, `an int`.
fn with_article(t: Type) -> String {
    let name = t.keyword();
    let an = name.starts_with(['a', 'e', 'i', 'o', 'u']);
    format!("{} {name}", if an { "an" } else { "a" })
}

/// The zero value of a runtime type (parameters without a default).
fn zero_of(ty: Type) -> Option<Value> {
    Value::from_register(ty, glam::Vec4::ZERO)
}

/// `lerp(a: generic, b: generic, t: float)` for hints.
pub fn signature(def: &NodeDef) -> String {
    let mut parts: Vec<String> = def.inputs.iter().map(port_text).collect();
    if let Some(v) = def.variadic {
        parts.push(match v.syntax {
            VariadicSyntax::Stops => format!("{{ position: value, ... }} {}", v.name),
            VariadicSyntax::Positional => format!("{}...", v.name),
            VariadicSyntax::Record(r) => format!("{}...", record_signature(r, v.fields)),
        });
    }
    format!("usage: {}({})", def.name, parts.join(", "))
}

fn record_signature(name: &str, fields: &[Port]) -> String {
    format!(
        "{name}({})",
        fields.iter().map(port_text).collect::<Vec<_>>().join(", ")
    )
}

fn port_text(p: &Port) -> String {
    let ty = match p.ty {
        PortType::Fixed(t) => t.keyword().to_string(),
        PortType::Generic => "float|color|vec".to_string(),
        PortType::Enum(names) => names.join("|"),
    };
    match p.default {
        PortDefault::Required => format!("{}: {ty}", p.name),
        PortDefault::Context(node) => format!("{}: {ty} = {node}()", p.name),
        d => match d.value() {
            Some(v) => format!("{}: {ty} = {v}", p.name),
            None => format!("{}: {ty}", p.name),
        },
    }
}

fn signature_of_shader(s: &Shader) -> String {
    let ps: Vec<String> = s
        .params
        .iter()
        .map(|p| format!("{} {}", p.ty.name, p.name.name))
        .collect();
    format!("usage: {}({})", s.name.name, ps.join(", "))
}
