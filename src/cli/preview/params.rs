//! The focus graph's signature as page controls (a slider per number, a colour picker per
//! colour, a menu per enum, a check box per bool, a text field otherwise), and the current
//! values written back as a preset TOML.

use std::path::Path;

use serde_json::{json, Value as Json};

use crate::graph::{port_at, Graph, NodeKind};
use crate::math::linear_to_srgb;
use crate::nodes::PortType;
use crate::types::{fmt_float, Type, Value};

/// How the page edits a parameter.
#[derive(Clone, Debug, PartialEq)]
pub enum Control {
    /// The language declares no ranges: the slider spans 0..1 for a default in that range,
    /// else 0..2x the default (to either side of zero).
    Slider {
        min: f32,
        max: f32,
        step: f32,
    },
    Color,
    Check,
    Menu(Vec<&'static str>),
    Text,
}

#[derive(Clone, Debug, PartialEq)]
pub struct ParamInfo {
    pub name: String,
    pub ty: Type,
    /// The default and the current value as `--set` takes them.
    pub default: String,
    pub value: String,
    pub control: Control,
}

/// The parameters of `g`, each with its current value: the last override of its name in
/// `overrides` (presets, `--set`, the page), else its default.
pub fn param_infos(g: &Graph, overrides: &[(String, Value)]) -> Vec<ParamInfo> {
    g.params
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let current = overrides
                .iter()
                .rev()
                .find(|(n, _)| *n == p.name)
                .map_or(&p.default, |(_, v)| v);
            ParamInfo {
                name: p.name.clone(),
                ty: p.ty,
                default: text_of(&p.default),
                value: text_of(current),
                control: control_of(g, i, &p.default),
            }
        })
        .collect()
}

/// A value as `--set` and a preset take it; colours as `#rrggbb` (sRGB) for the colour
/// picker, rounded to 8 bits.
pub fn text_of(v: &Value) -> String {
    match v {
        Value::Color(c) => {
            let b = |x: f32| (linear_to_srgb(x.clamp(0.0, 1.0)) * 255.0 + 0.5) as u8;
            format!("#{:02x}{:02x}{:02x}", b(c.x), b(c.y), b(c.z))
        }
        Value::Float(x) => fmt_float(*x),
        Value::Enum(s) | Value::String(s) | Value::Texture(s) => s.clone(),
        other => other.to_string(),
    }
}

fn control_of(g: &Graph, param: usize, default: &Value) -> Control {
    match default {
        Value::Float(d) => slider(*d, 0.01),
        Value::Int(d) => {
            let Control::Slider { min, max, .. } = slider(*d as f32, 1.0) else {
                unreachable!("slider makes a slider")
            };
            Control::Slider {
                min: min.floor(),
                max: max.ceil().max(min.floor() + 1.0),
                step: 1.0,
            }
        }
        Value::Color(_) => Control::Color,
        Value::Bool(_) => Control::Check,
        Value::Enum(_) => enum_names(g, param).map_or(Control::Text, Control::Menu),
        _ => Control::Text,
    }
}

fn slider(d: f32, fine: f32) -> Control {
    let (min, max) = if (0.0..=1.0).contains(&d) {
        (0.0, 1.0)
    } else {
        (d.min(0.0) * 2.0, d.max(0.0) * 2.0)
    };
    Control::Slider {
        min,
        max,
        step: ((max - min) * fine).max(f32::MIN_POSITIVE),
    }
}

/// The names an enum parameter may take: those of the first port it feeds.
fn enum_names(g: &Graph, param: usize) -> Option<Vec<&'static str>> {
    let node = g
        .dag
        .node_indices()
        .find(|&n| g.dag[n].kind == NodeKind::Param(param))?;
    g.dag.edges(node).find_map(|e| {
        use petgraph::visit::EdgeRef;
        let NodeKind::Op(def) = g.dag[e.target()].kind else {
            return None;
        };
        match port_at(def, e.weight().input as usize).ty {
            PortType::Enum(names) => Some(names.to_vec()),
            _ => None,
        }
    })
}

/// The controls as the page reads them.
pub fn to_json(params: &[ParamInfo]) -> Json {
    Json::Array(
        params
            .iter()
            .map(|p| {
                let mut o = json!({
                    "name": p.name,
                    "type": p.ty.to_string(),
                    "default": p.default,
                    "value": p.value,
                });
                let control = match &p.control {
                    Control::Slider { min, max, step } => {
                        json!({"kind": "slider", "min": min, "max": max, "step": step})
                    }
                    Control::Color => json!({"kind": "color"}),
                    Control::Check => json!({"kind": "check"}),
                    Control::Menu(names) => json!({"kind": "menu", "options": names}),
                    Control::Text => json!({"kind": "text"}),
                };
                o["control"] = control;
                o
            })
            .collect(),
    )
}

/// A preset naming `graph` (a file beside the preset) with every parameter's current value.
pub fn preset_toml(graph: &Path, params: &[ParamInfo]) -> String {
    let mut values = toml::Table::new();
    for p in params {
        let v = match p.ty {
            Type::Float => p.value.parse::<f64>().ok().map(toml::Value::Float),
            Type::Int => p.value.parse::<i64>().ok().map(toml::Value::Integer),
            Type::Bool => p.value.parse::<bool>().ok().map(toml::Value::Boolean),
            _ => None,
        };
        let v = v.unwrap_or_else(|| toml::Value::String(p.value.clone()));
        values.insert(p.name.clone(), v);
    }
    let mut top = toml::Table::new();
    top.insert(
        "graph".into(),
        toml::Value::String(graph.to_string_lossy().into_owned()),
    );
    top.insert("params".into(), toml::Value::Table(values));
    format!(
        "# Written by `shadetree preview`.\n{}",
        toml::to_string(&top).unwrap_or_default()
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn graph_of(src: &str) -> Graph {
        let env = crate::nodes::BuildEnv::unrestricted();
        crate::graph::load_text(Path::new("t.shade"), src, Default::default(), env)
            .unwrap()
            .graph
    }

    const SRC: &str =
        "shader s(float k = 0.25, float gain = 4.0, int n = 3, color c = #ff8000, bool on = true) {
        out color Ci = c * k * gain
    }";

    #[test]
    fn controls_follow_the_signature() {
        let g = graph_of(SRC);
        let p = param_infos(&g, &[("gain".into(), Value::Float(6.0))]);
        let view: Vec<(&str, &str, &str, &Control)> = p
            .iter()
            .map(|p| (&*p.name, &*p.default, &*p.value, &p.control))
            .collect();
        assert_eq!(
            view,
            vec![
                (
                    "k",
                    "0.25",
                    "0.25",
                    &Control::Slider {
                        min: 0.0,
                        max: 1.0,
                        step: 0.01
                    }
                ),
                (
                    "gain",
                    "4.0",
                    "6.0",
                    &Control::Slider {
                        min: 0.0,
                        max: 8.0,
                        step: 0.08
                    }
                ),
                (
                    "n",
                    "3",
                    "3",
                    &Control::Slider {
                        min: 0.0,
                        max: 6.0,
                        step: 1.0
                    }
                ),
                ("c", "#ff8000", "#ff8000", &Control::Color),
                ("on", "true", "true", &Control::Check),
            ]
        );
    }

    #[test]
    fn a_negative_default_slides_below_zero() {
        assert_eq!(
            slider(-2.0, 0.01),
            Control::Slider {
                min: -4.0,
                max: 0.0,
                step: 0.04
            }
        );
    }

    #[test]
    fn the_preset_reads_back_to_the_same_values() {
        let g = graph_of(SRC);
        let p = param_infos(&g, &[("k".into(), Value::Float(0.5))]);
        let text = preset_toml(Path::new("look.shade"), &p);
        let t: toml::Table = text.parse().unwrap();
        assert_eq!(t["graph"].as_str(), Some("look.shade"));
        let v = t["params"].as_table().unwrap();
        assert_eq!(v["k"].as_float(), Some(0.5));
        assert_eq!(v["n"].as_integer(), Some(3));
        assert_eq!(v["c"].as_str(), Some("#ff8000"));
        assert_eq!(v["on"].as_bool(), Some(true));
    }
}
