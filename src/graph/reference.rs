//! The reference text of a node, generated from the registry: what `shadetree nodes NAME`
//! prints and what the language server shows on hover.

use crate::graph::build::signature;
use crate::nodes::{Default as D, Mode, NodeDef, Port, PortType, VariadicSyntax};

/// The full reference entry of one node: [`reference_head`], a blank line, the doc.
pub fn reference(d: &NodeDef) -> String {
    format!("{}\n{}\n", reference_head(d), d.doc.trim())
}

/// The name, summary, signature, ports and outputs of a node (the reference without its doc).
pub fn reference_head(d: &NodeDef) -> String {
    let mut s = format!("{} — {}\n", d.name, d.summary);
    if !d.aliases.is_empty() {
        s += &format!("also called: {}\n", d.aliases.join(", "));
    }
    s += &format!("{}\n\ninputs:\n", signature(d));
    for p in d.inputs {
        s += &port_entry(p);
    }
    if let Some(v) = d.variadic {
        let how = match v.syntax {
            VariadicSyntax::Positional => "extra positional arguments".to_string(),
            VariadicSyntax::Stops => "a `{ position: value, ... }` block".to_string(),
            VariadicSyntax::Record(r) => format!("`{r}(...)` arguments"),
        };
        s += &format!("{} (at least {}, as {how}):\n", v.name, v.min);
        for p in v.fields {
            s += &port_entry(p);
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
    s
}

/// The type of a port as the reference writes it.
pub fn port_type(p: &Port) -> String {
    match p.ty {
        PortType::Fixed(t) => t.keyword().to_string(),
        PortType::Generic => "float|vec2|vec3|color".into(),
        PortType::Enum(names) => names.join(" | "),
    }
}

/// The default of a port as the reference writes it (`required`, `default 0.5`, ...).
pub fn port_default(p: &Port) -> String {
    match p.default {
        D::Required => "required".to_string(),
        D::Context(c) => format!("default {c}()"),
        other => format!(
            "default {}",
            other.value().map(|v| v.to_string()).unwrap_or_default()
        ),
    }
}

/// Two lines of the reference for one port: name, type, default and mode; its doc.
pub fn port_entry(p: &Port) -> String {
    let mode = match p.mode {
        Mode::Eager => "",
        Mode::Lazy => ", lazy",
        Mode::Const => ", constant",
    };
    format!(
        "  {:<16} {} ({}{mode})\n  {:<16} {}\n",
        p.name,
        port_type(p),
        port_default(p),
        "",
        p.doc
    )
}
