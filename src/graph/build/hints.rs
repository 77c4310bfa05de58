//! The builder's messages for names that name nothing, with "did you mean" and usage hints.

use super::Builder;
use crate::lang::ast::{Ident, Shader};
use crate::lang::Diagnostic;
use crate::nodes::{self, Default as PortDefault, NodeDef, Port, PortType, VariadicSyntax};
use crate::types::Type;

impl Builder<'_> {
    /// `id` names nothing; `in_scope` are the bindings and parameters it may be a typo of.
    pub(super) fn unknown_name<'a>(&mut self, id: &Ident, in_scope: impl Iterator<Item = &'a str>) {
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

    pub(super) fn unknown_type(&mut self, ty: &Ident) {
        let mut d = Diagnostic::error("E0213", format!("unknown type `{}`", ty.name))
            .at(ty.span, "not a type");
        if let Some(s) = nodes::closest(&ty.name, Type::PARAM_KEYWORDS.iter().copied()) {
            d = d.hint(format!("did you mean `{s}`?"));
        } else {
            d = d.hint(format!("types are {}", Type::PARAM_KEYWORDS.join(", ")));
        }
        self.diags.push(d);
    }

    /// `node.member` where the node has no output `member`; `names` are its outputs.
    pub(super) fn no_output(&mut self, member: &Ident, names: &[&str]) {
        let mut d = Diagnostic::error("E0202", format!("no output `{}`", member.name))
            .at(member.span, "not an output of this node");
        d = match nodes::closest(&member.name, names.iter().copied()) {
            Some(s) => d.hint(format!("did you mean `{s}`?")),
            None => d.hint(format!("its outputs are {}", names.join(", "))),
        };
        self.diags.push(d);
    }

    /// `value.member` where a value of type `t` has no component `member`.
    pub(super) fn no_component(&mut self, t: Type, member: &Ident) {
        self.diags.push(
            Diagnostic::error("E0203", format!("a {t} has no output `{}`", member.name))
                .at(member.span, "no such output")
                .hint(match t {
                    Type::Color => "a colour's components are .r, .g, .b",
                    Type::Vec3 => "a vec3's components are .x, .y, .z",
                    Type::Vec2 => "a vec2's components are .x, .y",
                    _ => "member access picks one output of a node with several outputs",
                }),
        );
    }

    pub(super) fn unknown_argument<'a>(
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
pub(super) fn with_article(t: Type) -> String {
    let name = t.keyword();
    let an = name.starts_with(['a', 'e', 'i', 'o', 'u']);
    format!("{} {name}", if an { "an" } else { "a" })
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

pub(super) fn record_signature(name: &str, fields: &[Port]) -> String {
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

pub(super) fn signature_of_shader(s: &Shader) -> String {
    let ps: Vec<String> = s
        .params
        .iter()
        .map(|p| format!("{} {}", p.ty.name, p.name.name))
        .collect();
    format!("usage: {}({})", s.name.name, ps.join(", "))
}
