//! `shadetree nodes [NAME]`: the node reference, generated from the registry.

use crate::graph::build::{did_you_mean, node_names, signature};
use crate::nodes::{self, Default as D, Mode, NodeDef, PortType, VariadicSyntax};

pub fn run(name: Option<&str>) -> u8 {
    match name {
        None => {
            let mut cat = "";
            for d in nodes::registry() {
                if d.category != cat {
                    cat = d.category;
                    println!("\n{cat}");
                }
                println!("  {:<18} {}", d.name, d.summary);
                println!(
                    "  {:<18} {}",
                    "",
                    signature(d).trim_start_matches("usage: ")
                );
            }
            0
        }
        Some(n) => match nodes::find(n) {
            Some(d) => {
                print!("{}", reference(d));
                0
            }
            None => {
                let hint = did_you_mean(n, node_names())
                    .map(|s| format!("; {s}"))
                    .unwrap_or_default();
                eprintln!("error: no node `{n}`{hint}");
                1
            }
        },
    }
}

/// The full reference entry of one node.
pub fn reference(d: &NodeDef) -> String {
    let mut s = format!("{} — {}\n", d.name, d.summary);
    if !d.aliases.is_empty() {
        s += &format!("also called: {}\n", d.aliases.join(", "));
    }
    s += &format!("{}\n\ninputs:\n", signature(d));
    let port = |p: &nodes::Port| {
        let ty = match p.ty {
            PortType::Fixed(t) => t.keyword().to_string(),
            PortType::Generic => "float|vec2|vec3|color".into(),
            PortType::Enum(names) => names.join(" | "),
        };
        let default = match p.default {
            D::Required => "required".to_string(),
            D::Context(c) => format!("default {c}()"),
            other => format!(
                "default {}",
                other.value().map(|v| v.to_string()).unwrap_or_default()
            ),
        };
        let mode = match p.mode {
            Mode::Eager => "",
            Mode::Lazy => ", lazy",
            Mode::Const => ", constant",
        };
        format!(
            "  {:<16} {ty} ({default}{mode})\n  {:<16} {}\n",
            p.name, "", p.doc
        )
    };
    for p in d.inputs {
        s += &port(p);
    }
    if let Some(v) = d.variadic {
        let how = match v.syntax {
            VariadicSyntax::Positional => "extra positional arguments".to_string(),
            VariadicSyntax::Stops => "a `{ position: value, ... }` block".to_string(),
            VariadicSyntax::Record(r) => format!("`{r}(...)` arguments"),
        };
        s += &format!("{} (at least {}, as {how}):\n", v.name, v.min);
        for p in v.fields {
            s += &port(p);
        }
    }
    s += "outputs:\n";
    for o in d.outputs {
        let ty = match o.ty {
            PortType::Fixed(t) => t.keyword(),
            _ => "same as inputs",
        };
        s += &format!("  {:<16} {ty}: {}\n", o.name, o.doc);
    }
    if !d.services.is_empty() {
        let names: Vec<&str> = d.services.iter().map(|s| s.name()).collect();
        s += &format!("traces: {}\n", names.join(", "));
    }
    s += &format!("\n{}\n", d.doc.trim());
    s
}
