//! [`Graph`] to [`Program`], in passes of one job each: [`params`] (parameter values),
//! [`cse`] (repeated nodes merged), [`fold`] (constant folding), [`live`] (dead-node
//! removal), [`blocks`] (lazy and shared blocks), [`regs`] (register allocation), then
//! kernels are built and instructions
//! emitted here. The graph is valid ([`validate`](super::validate)), so every pass may rely on
//! its invariants.

mod blocks;
mod cse;
mod fold;
mod live;
mod params;
mod regs;

use super::{port_at, Graph, NodeKind, Source};
use crate::eval::{Arg, Instr, Program, ProgramInput, ProgramOutput, ServiceSet, NO_BLOCK};
use crate::lang::{Diagnostic, Diagnostics, Span};
use crate::nodes::{self, BuildArgs, Mode, NodeDef};
use crate::types::{Type, Value};
use blocks::Blocks;
use fold::{const_of, Done, Folded};
use glam::Vec4;
use petgraph::stable_graph::NodeIndex;
use regs::Layout;

/// Parameter values for one compilation (`--set`, presets, a test's call).
#[derive(Clone, Debug, Default)]
pub struct CompileOptions {
    pub params: Vec<(String, Value)>,
    /// Parameters bound per evaluation instead (`shadetree composite`'s image layers): each
    /// becomes a [`crate::eval::ProgramInput`], in this order. Empty for a render, whose
    /// program is then exactly what it would be without the field.
    pub inputs: Vec<String>,
    /// Texture cache and the folders textures may come from.
    pub env: nodes::BuildEnv,
}

pub fn compile(g: &Graph, opts: &CompileOptions) -> Result<Program, Diagnostics> {
    let values = params::values(g, &opts.params, &opts.inputs)?;
    let merged = cse::merged(g, &topological(g));
    let g = &*merged;
    let order = topological(g);
    let mut diags = Diagnostics::default();
    let done = fold::fold(g, &order, &values, &opts.env, &mut diags);
    let needed = live::live(g, &done);
    let blocks = blocks::place(g, &order, &needed);
    let layout = regs::allocate(g, &order, &blocks);
    let mut e = Emitter {
        g,
        opts,
        done: &done,
        blocks: &blocks,
        layout: &layout,
        init: Vec::new(),
        instrs: Vec::new(),
        args: Vec::new(),
        services: ServiceSet::default(),
        diags,
    };
    let mut ranges = Vec::with_capacity(layout.per_block.len());
    for list in &layout.per_block {
        let start = e.instrs.len() as u32;
        for &n in list {
            // An input parameter has a register the caller writes, and no instruction.
            if let NodeKind::Op(def) = g.dag[n].kind {
                e.instr(n, def);
            }
        }
        ranges.push(start..e.instrs.len() as u32);
    }
    if e.diags.has_errors() {
        return Err(e.diags);
    }
    let mut regs = vec![Vec4::ZERO; layout.base as usize];
    regs.extend(std::mem::take(&mut e.init));
    let done_regs = done_flags(&blocks, &mut regs);
    let outputs = g
        .outputs
        .iter()
        .map(|o| ProgramOutput {
            name: o.name.clone(),
            ty: o.ty,
            reg: output_reg(&done, &layout, &o.source, o.ty, &mut regs),
        })
        .collect();
    let inputs = opts
        .inputs
        .iter()
        .map(|name| input(g, name, &layout, &mut regs))
        .collect();
    Ok(Program {
        instrs: e.instrs,
        args: e.args,
        blocks: ranges,
        done: done_regs,
        init: regs,
        outputs,
        inputs,
        services: e.services,
    })
}

/// Iterative (petgraph's toposort keeps its own stack), so a deep graph cannot overflow.
fn topological(g: &Graph) -> Vec<NodeIndex> {
    petgraph::algo::toposort(&g.dag, None).expect("graphs are acyclic (checked by graph::validate)")
}

/// A register per shared block marking it done in a run (zero before each run), after
/// everything else in the file.
fn done_flags(blocks: &Blocks, regs: &mut Vec<Vec4>) -> Vec<u32> {
    let mut done = vec![NO_BLOCK; blocks.parent.len()];
    let mut shared: Vec<u32> = blocks.shared.values().copied().collect();
    shared.sort_unstable();
    for b in shared {
        regs.push(Vec4::ZERO);
        done[b as usize] = regs.len() as u32 - 1;
    }
    done
}

/// The registers of the input parameter `name`: one per node of it that some output reads
/// (a JSON graph may have several), or a scratch register when none does, so the caller
/// can write every input alike.
fn input(g: &Graph, name: &str, layout: &Layout, regs: &mut Vec<Vec4>) -> ProgramInput {
    let i = g
        .param(name)
        .expect("inputs are parameters (checked by params::values)");
    let mut reg: Vec<u32> = g
        .dag
        .node_indices()
        .filter(|n| g.dag[*n].kind == NodeKind::Param(i))
        .filter_map(|n| layout.out_reg.get(&n).copied())
        .collect();
    if reg.is_empty() {
        regs.push(Vec4::ZERO);
        reg.push(regs.len() as u32 - 1);
    }
    ProgramInput {
        name: name.to_string(),
        ty: g.params[i].ty,
        regs: reg,
    }
}

/// The register a graph output reads: its node's, or a new one holding its constant.
fn output_reg(done: &Folded, layout: &Layout, src: &Source, ty: Type, regs: &mut Vec<Vec4>) -> u32 {
    let constant = match src {
        Source::Node(n, i) => match &done[n] {
            Done::Runtime => return layout.out_reg[n] + *i as u32,
            Done::Const(vs) => &vs[*i as usize],
        },
        Source::Const(v) => v,
    };
    regs.push(
        constant
            .coerce(ty)
            .unwrap_or_else(|| constant.clone())
            .to_register()
            .unwrap_or(Vec4::ZERO),
    );
    regs.len() as u32 - 1
}

/// The program under construction.
struct Emitter<'a> {
    g: &'a Graph,
    opts: &'a CompileOptions,
    done: &'a Folded,
    blocks: &'a Blocks,
    layout: &'a Layout,
    /// Constant registers, in order of use (placed after the instruction outputs).
    init: Vec<Vec4>,
    instrs: Vec<Instr>,
    args: Vec<Arg>,
    services: ServiceSet,
    diags: Diagnostics,
}

impl Emitter<'_> {
    /// Builds node `n`'s kernel (`def`) and appends its instruction (or reports why it cannot).
    fn instr(&mut self, n: NodeIndex, def: &'static NodeDef) {
        let (g, node) = (self.g, &self.g.dag[n]);
        for s in def.services {
            self.services.insert(*s);
        }
        let consts: Vec<Option<Value>> = (0..node.inputs.len())
            .map(|i| const_of(self.done, g, n, i))
            .collect();
        let a0 = self.args.len() as u32;
        let mut not_constant = false;
        for (i, c) in consts.iter().enumerate() {
            let arg = match c {
                Some(v) => {
                    self.init.push(v.to_register().unwrap_or(Vec4::ZERO));
                    Arg {
                        reg: self.layout.base + self.init.len() as u32 - 1,
                        block: NO_BLOCK,
                    }
                }
                None => {
                    if port_mode(def, i) == Mode::Const {
                        not_constant = true;
                        self.diags.push(not_a_constant(g, n, def, i));
                    }
                    self.runtime_arg(n, i)
                }
            };
            self.args.push(arg);
        }
        if not_constant {
            // Reported above; the kernel would only repeat it in its own words.
            self.args.truncate(a0 as usize);
            return;
        }
        let kernel = (def.build)(&BuildArgs {
            consts: &consts,
            entries: node.entries,
            types: &node.input_types,
            generic: node.generic,
            env: &self.opts.env,
        });
        match kernel {
            Ok(kernel) => self.instrs.push(Instr {
                kernel,
                args: a0..self.args.len() as u32,
                out: self.layout.out_reg[&n],
                node: def.name,
            }),
            Err(e) => {
                self.diags.push(build_error(g, n, def, e));
                self.args.truncate(a0 as usize);
            }
        }
    }

    /// A runtime input: the register of the output it reads, and the block to run first:
    /// the source's shared block, or the input's own lazy block (empty when the source
    /// lives in a shared block, which is then the block to run).
    fn runtime_arg(&self, n: NodeIndex, i: usize) -> Arg {
        let (src, o) = self.g.source(n, i).expect("runtime inputs are connected");
        let block = (self.blocks.shared.get(&src))
            .or_else(|| self.blocks.lazy.get(&(n, i)))
            .copied()
            .filter(|b| !self.layout.per_block[*b as usize].is_empty())
            .unwrap_or(NO_BLOCK);
        Arg {
            reg: self.layout.out_reg[&src] + o as u32,
            block,
        }
    }
}

fn port_mode(def: &NodeDef, i: usize) -> Mode {
    port_at(def, i).mode
}

fn not_a_constant(g: &Graph, n: NodeIndex, def: &NodeDef, i: usize) -> Diagnostic {
    let mut d = Diagnostic::error(
        "E0250",
        format!(
            "`{}` of `{}` must be a constant",
            port_at(def, i).name,
            def.name
        ),
    )
    .hint("use a literal or a shader parameter here");
    if let Some(s) = span_of(g, n, i) {
        d = d.at(s, "this depends on the shading context");
    }
    d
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

#[cfg(test)]
pub(super) mod tests {
    use crate::graph::{build_shader, Graph, Library};
    use petgraph::stable_graph::NodeIndex;
    use std::path::Path;

    /// The graph of the first shader of `src` (which must build without errors).
    pub fn graph_of(src: &str) -> Graph {
        let mut lib = Library::default();
        let path = Path::new("<test>.shade");
        lib.sources.add(path.to_path_buf(), src.to_string());
        let (file, diags) = lib.load(path);
        assert!(!diags.has_errors(), "{diags:?}");
        let file = file.unwrap();
        let name = lib.shaders(file).next().unwrap().name.name.clone();
        let (g, diags) = build_shader(&lib, file, &name);
        assert!(!diags.has_errors(), "{diags:?}");
        g
    }

    /// The node the `let` called `label` bound.
    pub fn labelled(g: &Graph, label: &str) -> NodeIndex {
        g.dag
            .node_indices()
            .find(|&n| g.dag[n].label.as_deref() == Some(label))
            .unwrap_or_else(|| panic!("no node labelled `{label}`"))
    }

    #[test]
    fn both_readers_of_a_shared_value_run_its_block_and_each_run_starts_it_afresh() {
        use crate::eval::{GivenContext, NO_BLOCK};
        use crate::graph::{compile, CompileOptions};
        // o = lerp(2s, s + 1, v) with s = u * u shared by the lerp's two lazy inputs.
        let g = graph_of(
            "shader s() { let s = uv().x * uv().x; out float o = lerp(s * 2.0, s + 1.0, uv().y); }",
        );
        let p = compile(&g, &CompileOptions::default()).unwrap();
        let shared: Vec<usize> = (0..p.blocks.len())
            .filter(|&b| p.done[b] != NO_BLOCK)
            .collect();
        assert_eq!(shared.len(), 1);
        let via_shared = p
            .args
            .iter()
            .filter(|a| a.block as usize == shared[0])
            .count();
        assert_eq!(via_shared, 2, "the multiply and the add both ask for it");
        let mut m = p.machine();
        let mut ctx = GivenContext::default();
        for (u, v, want) in [(0.5, 0.0, 0.5), (0.5, 1.0, 1.25), (0.25, 0.5, 0.59375)] {
            ctx.geom.uv = glam::Vec2::new(u, v);
            m.run(&ctx);
            assert_eq!(m.output(0).x, want, "u {u} v {v}");
        }
    }

    #[test]
    fn an_input_parameter_is_read_from_its_register_at_every_run() {
        use crate::eval::GivenContext;
        use crate::graph::{compile, CompileOptions};
        use glam::Vec4;
        // k is folded (3), c is an input: o = c * k, read through a colour broadcast of k.
        let g = graph_of(
            "shader s(float k = 3.0, color c = rgb(1, 1, 1), float unused = 0.0) { out color o = c * k; out float f = k; }",
        );
        let opts = CompileOptions {
            inputs: vec!["c".into(), "unused".into()],
            ..CompileOptions::default()
        };
        let p = compile(&g, &opts).unwrap();
        assert_eq!(p.inputs.len(), 2);
        assert_eq!(p.inputs[0].ty, crate::types::Type::Color);
        // `unused` feeds nothing: one scratch register nobody reads.
        assert_eq!(p.inputs[1].regs.len(), 1);
        let mut m = p.machine();
        let ctx = GivenContext::default();
        for (c, want) in [(0.5, 1.5), (0.25, 0.75)] {
            m.set_input(0, Vec4::new(c, 2.0 * c, 0.0, 0.0));
            m.set_input(1, Vec4::splat(9.0));
            m.run(&ctx);
            assert_eq!(m.output(0), Vec4::new(want, 2.0 * want, 0.0, 0.0));
            assert_eq!(m.output(1).x, 3.0);
        }
        // Without inputs the same graph folds to constants: no instruction runs.
        let folded = compile(&g, &CompileOptions::default()).unwrap();
        assert!(folded.is_empty() && folded.inputs.is_empty());
    }
}
