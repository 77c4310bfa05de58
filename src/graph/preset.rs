//! Presets: a TOML file that names a graph and parameter values, to share a look.
//!
//! ```toml
//! graph = "charcoal.shade"   # relative to this file; a .shade, a graph .json or a preset
//! shader = "charcoal"        # optional: which shader of the file (default: the first)
//! [params]
//! scale = 3.0
//! chalk = "#f4f1ea"          # strings are read as shade literals: "rgb(1,0,0)", "none", ...
//! ```
//!
//! Errors point into the TOML text (toml gives every value's span), like `.shade` diagnostics.

use crate::lang::{Diagnostic, FileId, Sources, Span};
use crate::types::{parse_literal, Type, Value};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use toml::Spanned;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PresetToml {
    graph: Spanned<PathBuf>,
    shader: Option<String>,
    #[serde(default)]
    params: BTreeMap<String, Spanned<toml::Value>>,
}

/// A preset as read, with where each part was written.
#[derive(Debug)]
pub struct Preset {
    /// The file the preset was read from, in the [`Sources`] it was read into.
    pub file: FileId,
    /// The graph it names, resolved against the preset's folder.
    pub graph: PathBuf,
    /// Where `graph = ...` was written.
    pub graph_span: Span,
    pub shader: Option<String>,
    /// Parameter values in name order, with the span of each value.
    pub params: Vec<(String, Span, toml::Value)>,
}

impl Preset {
    /// Parses the preset `text` of `path`, adding it to `sources` so errors can quote it.
    pub fn read(sources: &mut Sources, path: &Path, text: String) -> Result<Preset, Diagnostic> {
        let file = sources.add_quote_only(path.to_path_buf(), text);
        let p: PresetToml = toml::from_str(&sources.get(file).text).map_err(|e| {
            let len = sources.get(file).text.len();
            let r = e.span().unwrap_or(0..len.min(1));
            Diagnostic::error("E0310", format!("preset: {}", e.message().trim_end()))
                .at(Span::new(file, r.start, r.end.max(r.start)), "here")
                .hint("a preset holds `graph = \"FILE\"`, an optional `shader = \"NAME\"` and a `[params]` table")
        })?;
        let graph_span = Span::new(file, p.graph.span().start, p.graph.span().end);
        let mut graph = p.graph.into_inner();
        if graph.is_relative() {
            graph = path.parent().unwrap_or(Path::new("")).join(&graph);
        }
        let params = p
            .params
            .into_iter()
            .map(|(k, v)| {
                let s = v.span();
                (k, Span::new(file, s.start, s.end), v.into_inner())
            })
            .collect();
        Ok(Preset {
            file,
            graph,
            graph_span,
            shader: p.shader,
            params,
        })
    }

    /// The parameter values, typed by the graph's parameters (`ty_of` returns `None` for a
    /// name the graph does not have; that error is the compiler's to report with a hint).
    pub fn values(
        &self,
        ty_of: impl Fn(&str) -> Option<Type>,
    ) -> Result<Vec<(String, Value)>, Diagnostic> {
        self.params
            .iter()
            .map(|(k, span, v)| {
                let ty = ty_of(k);
                let bad = |code, message: String, hint: &str| {
                    Diagnostic::error(code, message)
                        .at(*span, "this value")
                        .hint(hint)
                };
                let value = value_of(v, ty).map_err(|m| {
                    let hint = match ty {
                        Some(t) => format!("`{k}` is a {t}"),
                        None => "write a number, a boolean, an array of numbers or a shade literal"
                            .into(),
                    };
                    bad("E0311", format!("preset parameter `{k}`: {m}"), &hint)
                })?;
                if value
                    .components()
                    .is_some_and(|c| c.iter().any(|x| !x.is_finite()))
                {
                    return Err(bad(
                        "E0313",
                        format!("preset parameter `{k}` is not a finite number"),
                        "parameters take finite numbers: no nan or inf, nothing beyond 3.4e38",
                    ));
                }
                let value = match ty {
                    Some(t) => value.coerce(t).ok_or_else(|| {
                        bad(
                            "E0311",
                            format!("preset parameter `{k}` is a {t}"),
                            "write a value of that type",
                        )
                    })?,
                    None => value,
                };
                Ok((k.clone(), value))
            })
            .collect()
    }
}

/// A TOML value as a shade value of `ty` (where known); the error says why not.
fn value_of(v: &toml::Value, ty: Option<Type>) -> Result<Value, String> {
    Ok(match v {
        toml::Value::Float(x) => Value::Float(*x as f32),
        toml::Value::Integer(i) => Value::Int(*i),
        toml::Value::Boolean(b) => Value::Bool(*b),
        toml::Value::String(s) => parse_literal(s, ty)?,
        toml::Value::Array(a) => {
            let nums: Option<Vec<f32>> = a
                .iter()
                .map(|x| {
                    x.as_float()
                        .or_else(|| x.as_integer().map(|i| i as f64))
                        .map(|f| f as f32)
                })
                .collect();
            let nums = nums.ok_or("arrays hold numbers")?;
            match (nums.len(), ty) {
                (2, _) => Value::Vec2(glam::Vec2::new(nums[0], nums[1])),
                (3, Some(Type::Vec3)) => Value::Vec3(glam::Vec3::from_slice(&nums)),
                (3, _) => Value::Color(glam::Vec3::from_slice(&nums)),
                (n, _) => return Err(format!("{n} numbers make no value")),
            }
        }
        other => return Err(format!("unsupported value {other}")),
    })
}
