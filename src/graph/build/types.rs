//! Types at build time: generic ports resolved to the widest argument, each input checked
//! against its port, and the checked node added to the graph.

use super::args::Built;
use super::hints::with_article;
use super::{Builder, Val};
use crate::graph::{port_type, Edge, Input, Node, NodeKind, Source};
use crate::lang::{Diagnostic, Span};
use crate::nodes::{NodeDef, Port, PortType};
use crate::types::{Type, Value};
use std::rc::Rc;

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

/// What the generic ports of a node resolve to: the widest numeric argument among them.
fn generic_of(types: impl Iterator<Item = Type>) -> Type {
    types
        .filter_map(|t| rank(t).map(|r| (r, t)))
        .max_by_key(|(r, _)| *r)
        .map_or(Type::Float, |(r, t)| if r == 0 { Type::Float } else { t })
}

/// The zero value of a runtime type (parameters without a default).
pub(super) fn zero_of(ty: Type) -> Option<Value> {
    Value::from_register(ty, glam::Vec4::ZERO)
}

impl Builder<'_> {
    pub(super) fn type_mismatch(&mut self, span: Span, want: Type, got: Type, what: &str) {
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

    /// Resolves the generic type, checks every input against its port and adds the node.
    pub(super) fn add_op(
        &mut self,
        def: &'static NodeDef,
        ports: &[&Port],
        built: Vec<Built>,
        entries: usize,
        span: Span,
    ) -> Val {
        let generic = generic_of(
            ports
                .iter()
                .zip(&built)
                .filter(|(p, _)| p.ty == PortType::Generic)
                .map(|(_, b)| b.1),
        );
        let mut ok = true;
        let mut inputs = Vec::with_capacity(built.len());
        let mut input_types = Vec::with_capacity(built.len());
        let mut input_spans = Vec::with_capacity(built.len());
        let mut edges = Vec::new();
        for (i, (port, (src, ty, sp))) in ports.iter().zip(built).enumerate() {
            let want = port_type(port.ty, generic);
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
                    let input = i as u16;
                    edges.push((n, Edge { output: o, input }));
                }
            }
        }
        if !ok {
            return Val::Error;
        }
        let output_types: Vec<Type> = def
            .outputs
            .iter()
            .map(|o| port_type(o.ty, generic))
            .collect();
        let node = self.graph.dag.add_node(Node {
            kind: NodeKind::Op(def),
            inputs,
            input_types,
            entries,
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
            return Val::One(Source::Node(node, 0), output_types[0]);
        }
        Val::Many(Rc::new(
            def.outputs
                .iter()
                .zip(output_types)
                .enumerate()
                .map(|(i, (o, t))| (o.name.to_string(), Source::Node(node, i as u16), t))
                .collect(),
        ))
    }
}
