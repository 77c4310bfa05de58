//! A shader body: its bindings (declarative, so ordered by their dependencies, with loops
//! reported as cycles), its outputs and the unused-binding warnings.

use super::{Builder, Val};
use crate::graph::order;
use crate::graph::{Binding, Source};
use crate::lang::ast::{Expr, ExprKind, Ident, Shader, Stmt};
use crate::lang::{Diagnostic, FileId, Span};
use crate::nodes::PortType;
use crate::types::Type;
use petgraph::graph::DiGraph;
use std::collections::HashMap;

/// A lexical scope: the bindings of one shader body.
#[derive(Default)]
pub(super) struct Scope {
    pub vals: HashMap<String, Val>,
    pub used: HashMap<String, bool>,
}

type Let<'s> = (&'s Ident, &'s Expr);

impl Builder<'_> {
    /// Builds a shader body with its parameters bound; returns its outs.
    pub(super) fn body(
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
        let lets = self.collect_lets(shader);
        let (order, in_cycle) = self.order_lets(&lets);
        for (i, &(name, _)) in lets.iter().enumerate() {
            if in_cycle[i] {
                scope.vals.insert(name.name.clone(), Val::Error);
            }
        }
        for i in order {
            let (name, e) = lets[i];
            let v = self.expr(file, e, &mut scope, None);
            if let Val::One(Source::Node(node, _), _) = &v {
                let w = &mut self.graph.dag[*node];
                if w.label.is_none() {
                    w.label = Some(name.name.clone());
                }
            }
            if let (Val::One(source, ty), true) = (&v, self.at_top_level()) {
                self.graph.bindings.push(Binding {
                    name: name.name.clone(),
                    ty: *ty,
                    source: source.clone(),
                });
            }
            scope.vals.insert(name.name.clone(), v);
            scope.used.entry(name.name.clone()).or_insert(false);
        }
        let outs = self.outputs(file, shader, &mut scope);
        self.warn_unused(&lets, &scope);
        outs
    }

    /// The body's bindings in written order, reporting a name defined twice.
    fn collect_lets<'s>(&mut self, shader: &'s Shader) -> Vec<Let<'s>> {
        let mut lets = Vec::new();
        let mut first: HashMap<&str, Span> = HashMap::new();
        for p in &shader.params {
            first.insert(&p.name.name, p.name.span);
        }
        for stmt in &shader.body {
            let Stmt::Let { name, value, .. } = stmt else {
                continue;
            };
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
        lets
    }

    /// The order to build `lets` in (each after the bindings it uses), and which are part of
    /// a loop (reported here, one error per loop).
    fn order_lets(&mut self, lets: &[Let]) -> (Vec<usize>, Vec<bool>) {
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
        for scc in order::sccs(&deps) {
            let looped = scc.len() > 1 || deps.contains_edge(scc[0], scc[0]);
            if looped {
                let mut members: Vec<usize> = scc.iter().map(|&n| deps[n]).collect();
                members.sort_unstable();
                self.binding_cycle(lets, &members);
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
        (order.into_iter().map(|n| deps[n]).collect(), in_cycle)
    }

    fn binding_cycle(&mut self, lets: &[Let], members: &[usize]) {
        let names: Vec<&str> = members.iter().map(|&i| lets[i].0.name.as_str()).collect();
        let (head, _) = lets[members[0]];
        let mut d = Diagnostic::error(
            "E0221",
            format!("cycle between bindings: {}", cycle_text(&names)),
        )
        .at(head.span, "this binding depends on itself")
        .hint("a shading network must be acyclic: break the loop with a parameter or a separate value");
        for &m in members[1..].iter().take(SHOWN_IN_CYCLE - 1) {
            d = d.also(lets[m].0.span, "part of the cycle");
        }
        self.diags.push(d);
    }

    /// The body's `out`s, checked against their declared types.
    fn outputs(
        &mut self,
        file: FileId,
        shader: &Shader,
        scope: &mut Scope,
    ) -> Vec<(String, Source, Type, Span)> {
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
            let v = self.expr(file, value, scope, Some(PortType::Fixed(t)));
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
        outs
    }

    fn warn_unused(&mut self, lets: &[Let], scope: &Scope) {
        for (name, _) in lets {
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

/// How many bindings of a cycle its error names and marks (a generated file may loop through
/// thousands).
const SHOWN_IN_CYCLE: usize = 8;

fn cycle_text(names: &[&str]) -> String {
    let mut s: Vec<String> = names
        .iter()
        .take(SHOWN_IN_CYCLE)
        .map(|n| format!("`{n}`"))
        .collect();
    if names.len() > SHOWN_IN_CYCLE {
        s.push(format!("... ({} more)", names.len() - SHOWN_IN_CYCLE));
    }
    s.push(format!("`{}`", names[0]));
    s.join(" -> ")
}
