//! [`Graph`] to [`Program`]: substitute parameters, fold constants, drop what no output needs,
//! place lazily evaluated inputs in blocks, allocate registers, build kernels.

use super::{Graph, Input, NodeKind};
use crate::eval::{Arg, Instr, Program, ProgramOutput, ServiceSet, NO_BLOCK};
use crate::lang::{Diagnostic, Diagnostics, Span};
use crate::nodes::{self, BuildArgs, Mode, NodeDef};
use crate::types::Value;
use glam::Vec4;
use petgraph::stable_graph::NodeIndex;
use std::collections::HashMap;

/// Parameter values for one compilation (`--set`, presets, a test's call).
#[derive(Clone, Debug, Default)]
pub struct CompileOptions {
    pub params: Vec<(String, Value)>,
    /// Texture cache and the folders textures may come from.
    pub env: nodes::BuildEnv,
}

/// What each node became: known constants, or an instruction's first output register.
#[derive(Clone, Debug)]
enum Done {
    Const(Vec<Value>),
    Runtime,
}

pub fn compile(g: &Graph, opts: &CompileOptions) -> Result<Program, Diagnostics> {
    let mut diags = Diagnostics::default();
    let mut values: Vec<Value> = g.params.iter().map(|p| p.default.clone()).collect();
    for (name, v) in &opts.params {
        match g.param(name) {
            Some(i) => match v.coerce(g.params[i].ty) {
                Some(v) => values[i] = v,
                None => diags.push(Diagnostic::error(
                    "E0260",
                    format!(
                        "parameter `{name}` is a {}, not a {}",
                        g.params[i].ty,
                        v.ty()
                    ),
                )),
            },
            None => {
                let mut d = Diagnostic::error(
                    "E0261",
                    format!("shader `{}` has no parameter `{name}`", g.name),
                );
                let names = g.params.iter().map(|p| p.name.as_str());
                d = match nodes::closest(name, names.clone()) {
                    Some(s) => d.hint(format!("did you mean `{s}`?")),
                    None => d.hint(format!(
                        "its parameters are {}",
                        names.collect::<Vec<_>>().join(", ")
                    )),
                };
                diags.push(d);
            }
        }
    }
    if diags.has_errors() {
        return Err(diags);
    }

    let order = petgraph::algo::toposort(&g.dag, None)
        .expect("graphs are acyclic by construction (cycles are build errors)");
    let mut done: HashMap<NodeIndex, Done> = HashMap::new();
    let const_of = |done: &HashMap<NodeIndex, Done>, g: &Graph, n: NodeIndex, i: usize| match &g.dag
        [n]
        .inputs[i]
    {
        Input::Const(v) => Some(v.clone()),
        Input::Connected => {
            let (src, o) = g.source(n, i)?;
            match &done[&src] {
                Done::Const(vs) => Some(vs[o as usize].clone()),
                Done::Runtime => None,
            }
        }
    };

    // Fold.
    for &n in &order {
        let node = &g.dag[n];
        let d = match node.kind {
            NodeKind::Param(i) => Done::Const(vec![values[i].clone()]),
            NodeKind::Op(def) => {
                let consts: Vec<Option<Value>> = (0..node.inputs.len())
                    .map(|i| const_of(&done, g, n, i))
                    .collect();
                if def.is_pure() && consts.iter().all(Option::is_some) {
                    let vals: Vec<Value> = consts.into_iter().map(Option::unwrap).collect();
                    match nodes::evaluate_in(
                        def,
                        &vals,
                        node.entries,
                        node.generic,
                        &crate::eval::GivenContext::default(),
                        &opts.env,
                    ) {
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
                } else {
                    Done::Runtime
                }
            }
        };
        done.insert(n, d);
    }

    // What the outputs need.
    let mut needed: HashMap<NodeIndex, bool> = HashMap::new();
    let mut stack: Vec<NodeIndex> = g
        .outputs
        .iter()
        .filter_map(|o| match o.source {
            super::Source::Node(n, _) => Some(n),
            _ => None,
        })
        .collect();
    while let Some(n) = stack.pop() {
        if !matches!(done[&n], Done::Runtime) || needed.insert(n, true).is_some() {
            continue;
        }
        for i in 0..g.dag[n].inputs.len() {
            if let Some((src, _)) = g.source(n, i) {
                stack.push(src);
            }
        }
    }

    // Blocks: a node lives in the innermost block that contains all of its uses.
    let mut block_parent: Vec<u32> = vec![NO_BLOCK]; // block 0 = main
    let mut lazy_block: HashMap<(NodeIndex, usize), u32> = HashMap::new();
    let mut block_of: HashMap<NodeIndex, u32> = HashMap::new();
    let depth = |parents: &Vec<u32>, mut b: u32| {
        let mut d = 0;
        while parents[b as usize] != NO_BLOCK {
            b = parents[b as usize];
            d += 1;
        }
        d
    };
    let lca = |parents: &Vec<u32>, a: u32, b: u32| {
        let (mut a, mut b) = (a, b);
        let (mut da, mut db) = (depth(parents, a), depth(parents, b));
        while da > db {
            a = parents[a as usize];
            da -= 1;
        }
        while db > da {
            b = parents[b as usize];
            db -= 1;
        }
        while a != b {
            a = parents[a as usize];
            b = parents[b as usize];
        }
        a
    };
    let consumers_of = |n: NodeIndex| {
        g.dag
            .edges_directed(n, petgraph::Direction::Outgoing)
            .map(|e| {
                use petgraph::visit::EdgeRef;
                (e.target(), e.weight().input as usize)
            })
            .collect::<Vec<_>>()
    };
    for &n in order.iter().rev() {
        if !needed.contains_key(&n) {
            continue;
        }
        let mut b: Option<u32> = None;
        let used_by_output = g
            .outputs
            .iter()
            .any(|o| matches!(o.source, super::Source::Node(m, _) if m == n));
        if used_by_output {
            b = Some(0);
        }
        for (c, input) in consumers_of(n) {
            let Some(&cb) = block_of.get(&c) else {
                continue; // consumer folded or not needed
            };
            let NodeKind::Op(cdef) = g.dag[c].kind else {
                continue;
            };
            let use_block = if port_mode(cdef, &g.dag[c], input) == Mode::Lazy {
                *lazy_block.entry((c, input)).or_insert_with(|| {
                    block_parent.push(cb);
                    block_parent.len() as u32 - 1
                })
            } else {
                cb
            };
            b = Some(match b {
                None => use_block,
                Some(prev) => lca(&block_parent, prev, use_block),
            });
        }
        block_of.insert(n, b.unwrap_or(0));
    }

    // Registers: constants first, then each instruction's outputs.
    let mut init: Vec<Vec4> = Vec::new();
    let const_reg = |v: &Value, init: &mut Vec<Vec4>| -> u32 {
        init.push(v.to_register().unwrap_or(Vec4::ZERO));
        init.len() as u32 - 1
    };
    let mut out_reg: HashMap<NodeIndex, u32> = HashMap::new();
    let mut per_block: Vec<Vec<NodeIndex>> = vec![Vec::new(); block_parent.len()];
    for &n in &order {
        if let Some(&b) = block_of.get(&n) {
            per_block[b as usize].push(n);
        }
    }
    let mut next = 0u32;
    let runtime_nodes: Vec<NodeIndex> = per_block.iter().flatten().copied().collect();
    for &n in &runtime_nodes {
        out_reg.insert(n, next);
        next += g.dag[n].output_types.len() as u32;
    }
    // Constants go after the outputs so instruction registers are dense at the front.
    let base = next;
    let mut instrs = Vec::new();
    let mut args = Vec::new();
    let mut blocks = Vec::with_capacity(per_block.len());
    let mut services = ServiceSet::default();
    for list in &per_block {
        let start = instrs.len() as u32;
        for &n in list {
            let node = &g.dag[n];
            let NodeKind::Op(def) = node.kind else {
                unreachable!("parameters are constants")
            };
            for s in def.services {
                services.insert(*s);
            }
            let consts: Vec<Option<Value>> = (0..node.inputs.len())
                .map(|i| const_of(&done, g, n, i))
                .collect();
            let a0 = args.len() as u32;
            let mut not_constant = false;
            for (i, c) in consts.iter().enumerate() {
                let mode = port_mode(def, node, i);
                let arg = match c {
                    Some(v) => Arg {
                        reg: base + const_reg(v, &mut init),
                        block: NO_BLOCK,
                    },
                    None => {
                        if mode == Mode::Const {
                            not_constant = true;
                            let mut d = Diagnostic::error(
                                "E0250",
                                format!(
                                    "`{}` of `{}` must be a constant",
                                    port_name(def, node, i),
                                    def.name
                                ),
                            )
                            .hint("use a literal or a shader parameter here");
                            if let Some(s) = span_of(g, n, i) {
                                d = d.at(s, "this depends on the shading context");
                            }
                            diags.push(d);
                        }
                        let (src, o) = g.source(n, i).expect("runtime inputs are connected");
                        let block = lazy_block
                            .get(&(n, i))
                            .copied()
                            .filter(|b| !per_block[*b as usize].is_empty())
                            .unwrap_or(NO_BLOCK);
                        Arg {
                            reg: out_reg[&src] + o as u32,
                            block,
                        }
                    }
                };
                args.push(arg);
            }
            if not_constant {
                // Reported above; the kernel would only repeat it in its own words.
                args.truncate(a0 as usize);
                continue;
            }
            let kernel = (def.build)(&BuildArgs {
                consts: &consts,
                entries: node.entries,
                types: &node.input_types,
                generic: node.generic,
                env: &opts.env,
            });
            match kernel {
                Ok(kernel) => instrs.push(Instr {
                    kernel,
                    args: a0..args.len() as u32,
                    out: out_reg[&n],
                    node: def.name,
                }),
                Err(e) => {
                    diags.push(build_error(g, n, def, e));
                    args.truncate(a0 as usize);
                }
            }
        }
        blocks.push(start..instrs.len() as u32);
    }
    if diags.has_errors() {
        return Err(diags);
    }
    let mut regs = vec![Vec4::ZERO; base as usize];
    regs.extend(init);
    let outputs = g
        .outputs
        .iter()
        .map(|o| {
            let reg = match &o.source {
                super::Source::Node(n, i) => match &done[n] {
                    Done::Runtime => out_reg[n] + *i as u32,
                    Done::Const(vs) => {
                        regs.push(
                            vs[*i as usize]
                                .coerce(o.ty)
                                .unwrap_or_else(|| vs[*i as usize].clone())
                                .to_register()
                                .unwrap_or(Vec4::ZERO),
                        );
                        regs.len() as u32 - 1
                    }
                },
                super::Source::Const(v) => {
                    regs.push(
                        v.coerce(o.ty)
                            .unwrap_or_else(|| v.clone())
                            .to_register()
                            .unwrap_or(Vec4::ZERO),
                    );
                    regs.len() as u32 - 1
                }
            };
            ProgramOutput {
                name: o.name.clone(),
                ty: o.ty,
                reg,
            }
        })
        .collect();
    Ok(Program {
        instrs,
        args,
        blocks,
        init: regs,
        outputs,
        services,
    })
}

fn port_of<'d>(def: &'d NodeDef, node: &super::Node, i: usize) -> &'d nodes::Port {
    let _ = node;
    let fixed = def.inputs.len();
    if i < fixed {
        &def.inputs[i]
    } else {
        let v = def
            .variadic
            .expect("inputs past the fixed ports are variadic");
        &v.fields[(i - fixed) % v.fields.len()]
    }
}

fn port_mode(def: &NodeDef, node: &super::Node, i: usize) -> Mode {
    port_of(def, node, i).mode
}

fn port_name(def: &NodeDef, node: &super::Node, i: usize) -> &'static str {
    port_of(def, node, i).name
}

/// Where input `i` of `n` was written (graphs read from JSON have no spans).
fn span_of(g: &Graph, n: NodeIndex, i: usize) -> Option<Span> {
    let node = &g.dag[n];
    node.input_spans.get(i).copied().flatten().or(node.span)
}

fn build_error(g: &Graph, n: NodeIndex, def: &NodeDef, e: nodes::BuildError) -> Diagnostic {
    let span = match e.input {
        Some(i) => span_of(g, n, i),
        None => g.dag[n].span,
    };
    let mut d = Diagnostic::error("E0251", format!("`{}`: {}", def.name, e.message));
    if let Some(s) = span {
        d = d.at(s, "here");
    }
    if let Some(h) = e.hint {
        d = d.hint(h);
    }
    d
}
