//! Node groups: a shader used like a node is inlined, its parameters bound to the call's
//! arguments (or their defaults), its outs becoming the call's outputs.

use super::hints::signature_of_shader;
use super::scope::Scope;
use super::types::zero_of;
use super::{Builder, Val};
use crate::graph::Source;
use crate::lang::ast::{Arg, Shader};
use crate::lang::{Diagnostic, FileId, Span};
use crate::nodes::PortType;
use crate::types::Type;
use std::rc::Rc;

/// How many shaders may be inlined inside one another. Each level is a few frames of the
/// builder's recursion, so the depth is capped to keep a long import chain from overflowing
/// the stack; real node groups nest a handful deep.
pub const MAX_GROUP_DEPTH: usize = 64;

impl<'l> Builder<'l> {
    /// Inlines another shader (a node group): its parameters are bound to the arguments.
    pub(super) fn group_call(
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
            self.uses_itself(&key, shader, span);
            return Val::Error;
        }
        if self.stack.len() > MAX_GROUP_DEPTH {
            self.nested_too_deeply(shader, span);
            return Val::Error;
        }
        let given = self.match_shader_args(shader, args);
        let mut bound = Vec::new();
        for (p, a) in shader.params.iter().zip(given) {
            let v = match Type::from_keyword(&p.ty.name) {
                Some(ty) => self.bind_param(file, target_file, p, ty, a, scope),
                None => Val::Error,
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

    fn uses_itself(&mut self, key: &(FileId, String), shader: &Shader, span: Span) {
        let chain: Vec<&str> = self
            .stack
            .iter()
            .skip_while(|k| *k != key)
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
    }

    fn nested_too_deeply(&mut self, shader: &Shader, span: Span) {
        let outer = self.stack.first().map_or("", |(_, n)| n.as_str());
        self.diags.push(
            Diagnostic::error(
                "E0224",
                format!(
                    "shaders nested more than {MAX_GROUP_DEPTH} deep (`{outer}` -> ... -> `{}`)",
                    shader.name.name
                ),
            )
            .at(span, "one use too many")
            .hint("flatten the chain: let a shader use the ones it needs directly"),
        );
    }

    /// Which argument gives each parameter of `shader` (by position or by name).
    fn match_shader_args<'a>(&mut self, shader: &Shader, args: &'a [Arg]) -> Vec<Option<&'a Arg>> {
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
        given
    }

    /// A parameter's value inside the inlined body: the argument (built in the caller's
    /// scope), else the default (built in the shader's own file), else zero.
    fn bind_param(
        &mut self,
        file: FileId,
        target_file: FileId,
        p: &crate::lang::ast::Param,
        ty: Type,
        a: Option<&Arg>,
        scope: &mut Scope,
    ) -> Val {
        match (a, &p.default) {
            (Some(a), _) => {
                let v = self.expr(file, &a.value, scope, Some(PortType::Fixed(ty)));
                match self.single(v, Some(ty), a.span) {
                    Some((s, t)) if t.coerces_to(ty) => Val::One(s, ty),
                    Some((_, t)) => {
                        let what = format!("parameter `{}`", p.name.name);
                        self.type_mismatch(a.value.span, ty, t, &what);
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
        }
    }
}
