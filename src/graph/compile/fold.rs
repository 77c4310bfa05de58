//! Pass 2: constant folding. A pure node whose inputs are all known is evaluated now; its
//! outputs become constants for the nodes that read them.

use super::build_error;
use crate::graph::{Graph, Input, NodeKind};
use crate::lang::Diagnostics;
use crate::nodes::{self, BuildEnv};
use crate::types::Value;
use petgraph::stable_graph::NodeIndex;
use std::collections::HashMap;

/// What a node became: known constants, or an instruction.
#[derive(Clone, Debug, PartialEq)]
pub(super) enum Done {
    Const(Vec<Value>),
    Runtime,
}

pub(super) type Folded = HashMap<NodeIndex, Done>;

/// The constant at input `i` of `n`, if it is one (written, or folded upstream).
pub(super) fn const_of(done: &Folded, g: &Graph, n: NodeIndex, i: usize) -> Option<Value> {
    match &g.dag[n].inputs[i] {
        Input::Const(v) => Some(v.clone()),
        Input::Connected => {
            let (src, o) = g.source(n, i)?;
            match &done[&src] {
                Done::Const(vs) => Some(vs[o as usize].clone()),
                Done::Runtime => None,
            }
        }
    }
}

/// Folds every node of `order` (topological); a kernel that fails on constant inputs is an
/// error in `diags` and its node stays a runtime node. A parameter without a value (an input,
/// see [`super::params`]) is a runtime node, and so is everything downstream of it.
pub(super) fn fold(
    g: &Graph,
    order: &[NodeIndex],
    params: &[Option<Value>],
    env: &BuildEnv,
    diags: &mut Diagnostics,
) -> Folded {
    let mut done = Folded::new();
    for &n in order {
        let node = &g.dag[n];
        let d = match node.kind {
            NodeKind::Param(i) => match &params[i] {
                Some(v) => Done::Const(vec![v.clone()]),
                None => Done::Runtime,
            },
            NodeKind::Op(def) => {
                let consts: Option<Vec<Value>> = (0..node.inputs.len())
                    .map(|i| const_of(&done, g, n, i))
                    .collect();
                match consts {
                    Some(vals) if def.is_pure() => {
                        let ctx = crate::eval::GivenContext::default();
                        match nodes::evaluate_in(def, &vals, node.entries, node.generic, &ctx, env)
                        {
                            Ok(regs) => Done::Const(
                                regs.iter()
                                    .zip(&node.output_types)
                                    .map(|(r, t)| {
                                        Value::from_register(*t, *r).unwrap_or(Value::Float(r.x))
                                    })
                                    .collect(),
                            ),
                            Err(e) => {
                                diags.push(build_error(g, n, def, e));
                                Done::Runtime
                            }
                        }
                    }
                    _ => Done::Runtime,
                }
            }
        };
        done.insert(n, d);
    }
    done
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::graph::compile::tests::{graph_of, labelled};
    use crate::types::Type;

    #[test]
    fn a_constant_subtree_folds_and_a_context_read_does_not() {
        let g = graph_of(
            "shader s(float k = 2.0) { let a = 1.0 + 2.0; let b = a * k; let c = b + uv().x; out float o = c; }",
        );
        let order = petgraph::algo::toposort(&g.dag, None).unwrap();
        let mut diags = Diagnostics::default();
        let params = [Some(Value::Float(5.0))];
        let done = fold(&g, &order, &params, BuildEnv::unrestricted(), &mut diags);
        assert!(diags.is_empty());
        assert_eq!(
            done[&labelled(&g, "a")],
            Done::Const(vec![Value::Float(3.0)])
        );
        // The parameter's value (5, not its default 2) is what folds.
        assert_eq!(
            done[&labelled(&g, "b")],
            Done::Const(vec![Value::Float(15.0)])
        );
        assert_eq!(done[&labelled(&g, "c")], Done::Runtime);
        assert_eq!(g.dag[labelled(&g, "c")].output_types, vec![Type::Float]);
    }

    #[test]
    fn an_input_parameter_and_what_reads_it_stay_runtime() {
        let g = graph_of(
            "shader s(float k = 2.0) { let a = 1.0 + 2.0; let b = a * k; out float o = b; }",
        );
        let order = petgraph::algo::toposort(&g.dag, None).unwrap();
        let mut diags = Diagnostics::default();
        let done = fold(&g, &order, &[None], BuildEnv::unrestricted(), &mut diags);
        assert!(diags.is_empty());
        assert_eq!(
            done[&labelled(&g, "a")],
            Done::Const(vec![Value::Float(3.0)])
        );
        assert_eq!(done[&labelled(&g, "k")], Done::Runtime);
        assert_eq!(done[&labelled(&g, "b")], Done::Runtime);
    }
}
