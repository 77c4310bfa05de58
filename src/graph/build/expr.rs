//! Expressions: literals, names (bindings, shaders, context nodes), member access, calls and
//! operators, each to a build-time [`Val`].

use super::hints::{did_you_mean, node_names};
use super::scope::Scope;
use super::{Builder, Val};
use crate::graph::{Edge, Input, Node, NodeKind, Source};
use crate::lang::ast::{Arg, Expr, ExprKind, Ident, Stop};
use crate::lang::{Diagnostic, FileId, Span};
use crate::math::srgb_byte_to_linear;
use crate::nodes::{self, Default as PortDefault, PortType};
use crate::types::{Type, Value};
use glam::Vec3;

impl Builder<'_> {
    pub(super) fn expr(
        &mut self,
        file: FileId,
        e: &Expr,
        scope: &mut Scope,
        want: Option<PortType>,
    ) -> Val {
        let k = |v: Value| {
            let t = v.ty();
            Val::One(Source::Const(v), t)
        };
        match &e.kind {
            ExprKind::Float(x) => k(Value::Float(*x as f32)),
            ExprKind::Int(i) => k(Value::Int(*i)),
            ExprKind::Bool(b) => k(Value::Bool(*b)),
            ExprKind::Str(s) => k(Value::String(s.clone())),
            // `#rrggbb` literals are sRGB, decoded once, here (NODES.md §1).
            ExprKind::Hex([r, g, b]) => k(Value::Color(Vec3::new(
                srgb_byte_to_linear(*r),
                srgb_byte_to_linear(*g),
                srgb_byte_to_linear(*b),
            ))),
            ExprKind::Ident(id) => self.ident(file, id, e.span, scope, want),
            ExprKind::Member { base, member } => {
                let b = self.expr(file, base, scope, None);
                self.member(b, member, e.span)
            }
            ExprKind::Call {
                callee,
                args,
                stops,
                ..
            } => self.call(file, callee, args, stops.as_deref(), e.span, scope),
            // Only broken items hold one, and the builder is given whole items only.
            ExprKind::Error => Val::Error,
            ExprKind::Unary { op, operand } => {
                self.operator(file, op.node_name(), &[&**operand], e.span, scope)
            }
            ExprKind::Binary { op, lhs, rhs } => {
                self.operator(file, op.node_name(), &[&**lhs, &**rhs], e.span, scope)
            }
        }
    }

    /// An operator is a call of its node with the operands as positional arguments.
    fn operator(
        &mut self,
        file: FileId,
        node: &str,
        operands: &[&Expr],
        span: Span,
        scope: &mut Scope,
    ) -> Val {
        let def = nodes::find(node).expect("operator nodes are registered");
        let args: Vec<Arg> = operands
            .iter()
            .map(|o| Arg {
                name: None,
                value: (*o).clone(),
                span: o.span,
            })
            .collect();
        self.node_call(file, def, &args, None, span, scope)
    }

    /// A name: a binding or parameter, a shader without arguments, a node whose inputs all
    /// have defaults, or (where an enum is wanted) the enum value itself.
    fn ident(
        &mut self,
        file: FileId,
        id: &Ident,
        span: Span,
        scope: &mut Scope,
        want: Option<PortType>,
    ) -> Val {
        if matches!(want, Some(PortType::Enum(_))) {
            return Val::Name(id.clone());
        }
        if let Some(v) = scope.vals.get(&id.name) {
            scope.used.insert(id.name.clone(), true);
            return v.clone();
        }
        if self.lib.find_shader(file, &id.name).is_some() {
            return self.call(file, id, &[], None, span, scope);
        }
        if let Some(def) = nodes::find(&id.name) {
            if def
                .inputs
                .iter()
                .all(|p| p.default != PortDefault::Required)
                && def.variadic.is_none_or(|v| v.min == 0)
            {
                return self.node_call(file, def, &[], None, span, scope);
            }
        }
        // Not an enum port, so the name must be a value: report it here, where the
        // names in scope are known for the suggestion.
        self.unknown_name(id, scope.vals.keys().map(String::as_str));
        Val::Error
    }

    /// `base.member`: one output of a node with several, or a component of a colour/vector.
    fn member(&mut self, base: Val, member: &Ident, span: Span) -> Val {
        match base {
            Val::Many(outs) => match outs.iter().find(|(n, _, _)| *n == member.name) {
                Some((_, s, t)) => Val::One(s.clone(), *t),
                None => {
                    let names: Vec<&str> = outs.iter().map(|(n, _, _)| n.as_str()).collect();
                    self.no_output(member, &names);
                    Val::Error
                }
            },
            Val::One(src, t) => match self.component(src, t, member, span) {
                Some(v) => v,
                None => {
                    self.no_component(t, member);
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

    pub(super) fn call(
        &mut self,
        file: FileId,
        callee: &Ident,
        args: &[Arg],
        stops: Option<&[Stop]>,
        span: Span,
        scope: &mut Scope,
    ) -> Val {
        // A shader with the name of a built-in node is reported where the shader is checked.
        if let Some((f, shader)) = self.lib.find_shader(file, &callee.name) {
            return self.group_call(file, f, shader, args, span, scope);
        }
        if let Some(def) = nodes::find(&callee.name) {
            return self.node_call(file, def, args, stops, span, scope);
        }
        let shaders: Vec<&str> = self
            .lib
            .visible(file)
            .into_iter()
            .map(|(_, s)| s.name.name.as_str())
            .collect();
        let hint = did_you_mean(&callee.name, shaders.iter().copied())
            .or_else(|| did_you_mean(&callee.name, node_names()))
            .unwrap_or_else(|| {
                "`shadetree nodes` lists every node; shaders from other files need an `import`"
                    .into()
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

    /// Resolves a build-time value to one output, preferring one that fits `want`.
    pub(crate) fn single(
        &mut self,
        v: Val,
        want: Option<Type>,
        span: Span,
    ) -> Option<(Source, Type)> {
        let one = self.pick(v, want)?;
        // A file name where a texture is wanted resolves against the file that wrote it.
        Some(match one {
            (Source::Const(Value::String(path)), _) if want == Some(Type::Texture) => (
                Source::Const(Value::Texture(self.resolve_path(span.file, &path))),
                Type::Texture,
            ),
            one => one,
        })
    }

    fn pick(&mut self, v: Val, want: Option<Type>) -> Option<(Source, Type)> {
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
                None
            }
            Val::Error => None,
        }
    }
}
