//! Presets: a TOML file that names a graph and parameter values, to share a look.
//!
//! ```toml
//! graph = "charcoal.shade"   # relative to this file; a .shade or a graph .json
//! shader = "charcoal"        # optional: which shader of the file (default: the first)
//! [params]
//! scale = 3.0
//! chalk = "#f4f1ea"          # strings are read as shade literals: "rgb(1,0,0)", "none", ...
//! ```

use crate::types::{parse_literal, Type, Value};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Preset {
    pub graph: PathBuf,
    pub shader: Option<String>,
    #[serde(default)]
    pub params: BTreeMap<String, toml::Value>,
}

impl Preset {
    pub fn load(path: &Path) -> Result<Preset, String> {
        let text = crate::io::policy::current()
            .read_text(path, "a preset")
            .map_err(|e| format!("cannot read preset `{}`: {e}", path.display()))?;
        let mut p: Preset =
            toml::from_str(&text).map_err(|e| format!("preset `{}`: {e}", path.display()))?;
        if p.graph.is_relative() {
            p.graph = path.parent().unwrap_or(Path::new("")).join(&p.graph);
        }
        Ok(p)
    }

    /// The parameter values, typed by the graph's parameters (`ty_of` returns `None` for a
    /// name the graph does not have; that error is the compiler's to report with a hint).
    pub fn values(
        &self,
        ty_of: impl Fn(&str) -> Option<Type>,
    ) -> Result<Vec<(String, Value)>, String> {
        self.params
            .iter()
            .map(|(k, v)| {
                let ty = ty_of(k);
                let value = match v {
                    toml::Value::Float(x) => Value::Float(*x as f32),
                    toml::Value::Integer(i) => Value::Int(*i),
                    toml::Value::Boolean(b) => Value::Bool(*b),
                    toml::Value::String(s) => {
                        parse_literal(s, ty).map_err(|e| format!("preset parameter `{k}`: {e}"))?
                    }
                    toml::Value::Array(a) => {
                        let nums: Option<Vec<f32>> = a
                            .iter()
                            .map(|x| {
                                x.as_float()
                                    .or_else(|| x.as_integer().map(|i| i as f64))
                                    .map(|f| f as f32)
                            })
                            .collect();
                        let nums = nums.ok_or_else(|| {
                            format!("preset parameter `{k}`: arrays hold numbers")
                        })?;
                        match (nums.len(), ty) {
                            (2, _) => Value::Vec2(glam::Vec2::new(nums[0], nums[1])),
                            (3, Some(Type::Vec3)) => Value::Vec3(glam::Vec3::from_slice(&nums)),
                            (3, _) => Value::Color(glam::Vec3::from_slice(&nums)),
                            (n, _) => {
                                return Err(format!(
                                    "preset parameter `{k}`: {n} numbers make no value"
                                ))
                            }
                        }
                    }
                    other => {
                        return Err(format!("preset parameter `{k}`: unsupported value {other}"))
                    }
                };
                let value = match ty {
                    Some(t) => value
                        .coerce(t)
                        .ok_or_else(|| format!("preset parameter `{k}` is a {t}"))?,
                    None => value,
                };
                Ok((k.clone(), value))
            })
            .collect()
    }
}
