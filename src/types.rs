//! The value types that flow along graph edges.
//!
//! Every runtime value fits one [`Vec4`] register: a float in `x`, a colour or vec3 in `xyz`,
//! a vec2 in `xy` with its screen-space filter footprint in `zw` (so texture coordinates carry
//! the width that mip-mapping needs through every `place2d`, like Maya's `outUvFilterSize`).
//! Strings, enums and textures exist only at compile time: ports of those types take constants.

use glam::{Vec2, Vec3, Vec4};
use serde::{Deserialize, Serialize};
use std::fmt;

/// The type of a port, a parameter or an expression.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Type {
    Float,
    Int,
    Bool,
    Color,
    Vec2,
    Vec3,
    String,
    /// A loaded image that a node samples itself (triplanar, projection) at coordinates it
    /// computes. Produced by `image(...)`; a compile-time handle.
    Texture,
    /// One of a fixed set of names, e.g. a ramp's interpolation. Compile-time.
    Enum,
}

impl Type {
    /// Types whose values exist only while compiling (they never occupy a register at run time).
    pub fn is_compile_time(self) -> bool {
        matches!(self, Type::String | Type::Texture | Type::Enum)
    }

    /// Whether a value of type `self` may be passed where `to` is expected.
    /// Numbers broadcast to colours and vectors; bools and ints read as floats.
    pub fn coerces_to(self, to: Type) -> bool {
        use Type::*;
        self == to
            || matches!(
                (self, to),
                (Float | Int | Bool, Float)
                    | (Int | Bool, Int)
                    | (Float | Int, Color | Vec3 | Vec2)
                    | (Color, Vec3)
                    | (Vec3, Color)
                    | (Float | Int, Bool)
                    | (String, Texture)
            )
    }

    /// The keyword used in `.shade` source for this type, if it can be written there.
    pub fn keyword(self) -> &'static str {
        match self {
            Type::Float => "float",
            Type::Int => "int",
            Type::Bool => "bool",
            Type::Color => "color",
            Type::Vec2 => "vec2",
            Type::Vec3 => "vec3",
            Type::String => "string",
            Type::Texture => "texture",
            Type::Enum => "enum",
        }
    }

    pub fn from_keyword(s: &str) -> Option<Type> {
        Some(match s {
            "float" => Type::Float,
            "int" => Type::Int,
            "bool" => Type::Bool,
            "color" => Type::Color,
            "vec2" => Type::Vec2,
            "vec3" => Type::Vec3,
            "string" => Type::String,
            "texture" => Type::Texture,
            _ => return None,
        })
    }

    /// Keywords a user may write for a parameter type (for "did you mean" hints).
    pub const PARAM_KEYWORDS: &'static [&'static str] = &[
        "float", "int", "bool", "color", "vec2", "vec3", "string", "texture",
    ];
}

impl fmt::Display for Type {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.keyword())
    }
}

/// A constant value: a literal, a parameter value, a folded expression, a test expectation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", content = "value", rename_all = "lowercase")]
pub enum Value {
    Float(f32),
    Int(i64),
    Bool(bool),
    Color(Vec3),
    Vec2(Vec2),
    Vec3(Vec3),
    String(String),
    Enum(String),
    /// A texture file, already resolved against the `.shade` file that named it.
    Texture(String),
}

impl Value {
    pub fn ty(&self) -> Type {
        match self {
            Value::Float(_) => Type::Float,
            Value::Int(_) => Type::Int,
            Value::Bool(_) => Type::Bool,
            Value::Color(_) => Type::Color,
            Value::Vec2(_) => Type::Vec2,
            Value::Vec3(_) => Type::Vec3,
            Value::String(_) => Type::String,
            Value::Enum(_) => Type::Enum,
            Value::Texture(_) => Type::Texture,
        }
    }

    /// The register image of a runtime value; `None` for compile-time-only values.
    pub fn to_register(&self) -> Option<Vec4> {
        Some(match self {
            Value::Float(x) => Vec4::splat(*x),
            Value::Int(i) => Vec4::splat(*i as f32),
            Value::Bool(b) => Vec4::splat(if *b { 1.0 } else { 0.0 }),
            Value::Color(c) | Value::Vec3(c) => c.extend(0.0),
            Value::Vec2(v) => Vec4::new(v.x, v.y, 0.0, 0.0),
            Value::String(_) | Value::Enum(_) | Value::Texture(_) => return None,
        })
    }

    /// Reads a register back as a value of type `ty` (compile-time types have no register).
    pub fn from_register(ty: Type, r: Vec4) -> Option<Value> {
        Some(match ty {
            Type::Float => Value::Float(r.x),
            Type::Int => Value::Int(r.x as i64),
            Type::Bool => Value::Bool(r.x != 0.0),
            Type::Color => Value::Color(r.truncate()),
            Type::Vec3 => Value::Vec3(r.truncate()),
            Type::Vec2 => Value::Vec2(Vec2::new(r.x, r.y)),
            _ => return None,
        })
    }

    /// Converts to type `to` by the rules of [`Type::coerces_to`].
    pub fn coerce(&self, to: Type) -> Option<Value> {
        if self.ty() == to {
            return Some(self.clone());
        }
        if let (Value::String(path), Type::Texture) = (self, to) {
            return Some(Value::Texture(path.clone()));
        }
        if !self.ty().coerces_to(to) {
            return None;
        }
        let r = self.to_register()?;
        Value::from_register(to, r)
    }

    /// The components of a numeric value, for tolerant comparison in tests.
    pub fn components(&self) -> Option<Vec<f32>> {
        Some(match self {
            Value::Float(x) => vec![*x],
            Value::Int(i) => vec![*i as f32],
            Value::Bool(b) => vec![if *b { 1.0 } else { 0.0 }],
            Value::Color(c) | Value::Vec3(c) => c.to_array().to_vec(),
            Value::Vec2(v) => v.to_array().to_vec(),
            Value::String(_) | Value::Enum(_) | Value::Texture(_) => return None,
        })
    }
}

/// Formats like the source language, so diagnostics and `eval` output can be pasted back.
impl fmt::Display for Value {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Value::Float(x) => write!(f, "{}", fmt_float(*x)),
            Value::Int(i) => write!(f, "{i}"),
            Value::Bool(b) => write!(f, "{b}"),
            Value::Color(c) => write!(
                f,
                "rgb({}, {}, {})",
                fmt_float(c.x),
                fmt_float(c.y),
                fmt_float(c.z)
            ),
            Value::Vec2(v) => write!(f, "vec2({}, {})", fmt_float(v.x), fmt_float(v.y)),
            Value::Vec3(v) => write!(
                f,
                "vec3({}, {}, {})",
                fmt_float(v.x),
                fmt_float(v.y),
                fmt_float(v.z)
            ),
            Value::String(s) => write!(f, "{s:?}"),
            Value::Enum(s) => f.write_str(s),
            Value::Texture(p) => write!(f, "image({p:?})"),
        }
    }
}

/// Shortest representation that reads back to the same `f32`, always with a decimal point.
pub fn fmt_float(x: f32) -> String {
    if x.is_finite() && x == x.trunc() && x.abs() < 1e7 {
        format!("{x:.1}")
    } else if x.is_finite() && x.abs() >= 1e16 {
        // `{}` writes every digit of 3.4e38 and no point: an integer literal, out of range.
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn broadcast_rules() {
        assert!(Type::Float.coerces_to(Type::Color));
        assert!(Type::Int.coerces_to(Type::Float));
        assert!(!Type::Color.coerces_to(Type::Float));
        assert!(!Type::String.coerces_to(Type::Float));
        assert_eq!(
            Value::Float(0.5).coerce(Type::Color),
            Some(Value::Color(Vec3::splat(0.5)))
        );
        assert_eq!(Value::Int(2).coerce(Type::Float), Some(Value::Float(2.0)));
    }

    #[test]
    fn display_reads_back() {
        assert_eq!(Value::Float(1.0).to_string(), "1.0");
        assert_eq!(Value::Float(0.1).to_string(), "0.1");
        assert_eq!(
            Value::Color(Vec3::new(1.0, 0.5, 0.0)).to_string(),
            "rgb(1.0, 0.5, 0.0)"
        );
        // Past 1e16 the plain form would be an integer literal no integer holds.
        assert_eq!(Value::Float(3.4e38).to_string(), "3.4e38");
        assert_eq!(Value::Float(-1.5e20).to_string(), "-1.5e20");
    }
}

/// Parses a literal as written on the command line (`--set scale=2.5`, `--given uv=vec2(0.5,0.5)`):
/// numbers, `true`/`false`, `#rrggbb` (sRGB, decoded), `rgb(r,g,b)` (linear), `vec2(..)`,
/// `vec3(..)`, quoted strings, or a bare name (an enum value). Coerced to `ty` when given.
pub fn parse_literal(text: &str, ty: Option<Type>) -> Result<Value, String> {
    let t = text.trim();
    // Where text is wanted (a file name), the text itself is the value; quotes are optional.
    if let Some(want @ (Type::String | Type::Texture)) = ty {
        let s = t
            .strip_prefix('"')
            .and_then(|s| s.strip_suffix('"'))
            .unwrap_or(t)
            .to_string();
        return Ok(if want == Type::Texture {
            Value::Texture(s)
        } else {
            Value::String(s)
        });
    }
    let v = parse_literal_raw(t)?;
    match ty {
        None => Ok(v),
        Some(Type::Enum) => match v {
            Value::Enum(_) | Value::String(_) => Ok(Value::Enum(t.trim_matches('"').to_string())),
            _ => Err(format!("expected a name, found `{t}`")),
        },
        Some(want) => v
            .coerce(want)
            .ok_or_else(|| format!("expected a {want}, found {} `{t}`", v.ty())),
    }
}

fn parse_literal_raw(t: &str) -> Result<Value, String> {
    let num = |s: &str| -> Result<f32, String> {
        s.trim()
            .parse::<f32>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| format!("`{}` is not a number", s.trim()))
    };
    if t == "true" || t == "false" {
        return Ok(Value::Bool(t == "true"));
    }
    if let Ok(i) = t.parse::<i64>() {
        return Ok(Value::Int(i));
    }
    if let Ok(x) = num(t) {
        return Ok(Value::Float(x));
    }
    if let Some(hex) = t.strip_prefix('#') {
        let bytes = match hex.len() {
            6 => (0..3)
                .map(|i| u8::from_str_radix(&hex[2 * i..2 * i + 2], 16))
                .collect::<Result<Vec<u8>, _>>(),
            3 => hex
                .chars()
                .map(|c| u8::from_str_radix(&format!("{c}{c}"), 16))
                .collect::<Result<Vec<u8>, _>>(),
            _ => return Err(format!("`{t}` is not a colour: write #rrggbb or #rgb")),
        }
        .map_err(|_| format!("`{t}` is not a colour: write #rrggbb or #rgb"))?;
        let lin = crate::math::srgb_byte_to_linear;
        return Ok(Value::Color(Vec3::new(
            lin(bytes[0]),
            lin(bytes[1]),
            lin(bytes[2]),
        )));
    }
    if let Some(s) = t.strip_prefix('"').and_then(|s| s.strip_suffix('"')) {
        return Ok(Value::String(s.to_string()));
    }
    for (name, n) in [("rgb", 3), ("vec3", 3), ("vec2", 2)] {
        if let Some(inner) = t
            .strip_prefix(name)
            .map(str::trim_start)
            .and_then(|s| s.strip_prefix('('))
            .and_then(|s| s.strip_suffix(')'))
        {
            let parts: Vec<f32> = inner.split(',').map(num).collect::<Result<_, _>>()?;
            if parts.len() != n {
                return Err(format!("`{name}` takes {n} numbers"));
            }
            return Ok(match name {
                "rgb" => Value::Color(Vec3::new(parts[0], parts[1], parts[2])),
                "vec3" => Value::Vec3(Vec3::new(parts[0], parts[1], parts[2])),
                _ => Value::Vec2(Vec2::new(parts[0], parts[1])),
            });
        }
    }
    if !t.is_empty() && t.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
        return Ok(Value::Enum(t.to_string()));
    }
    Err(format!("cannot read `{t}` as a value (numbers, #rrggbb, rgb(r,g,b), vec2(x,y), vec3(x,y,z), true/false, \"text\")"))
}

#[cfg(test)]
mod literal_tests {
    use super::*;

    #[test]
    fn literals() {
        assert_eq!(
            parse_literal("2.5", Some(Type::Float)),
            Ok(Value::Float(2.5))
        );
        assert_eq!(parse_literal("2", Some(Type::Float)), Ok(Value::Float(2.0)));
        assert_eq!(
            parse_literal("rgb(1, 0.5, 0)", Some(Type::Color)),
            Ok(Value::Color(Vec3::new(1.0, 0.5, 0.0)))
        );
        assert_eq!(parse_literal("#ffffff", None), Ok(Value::Color(Vec3::ONE)));
        assert_eq!(
            parse_literal("none", Some(Type::Enum)),
            Ok(Value::Enum("none".into()))
        );
        assert!(parse_literal("rgb(1,2)", None).is_err());
        assert!(parse_literal("#12g", None).is_err());
        assert!(parse_literal("0.5", Some(Type::Vec2)).is_ok());
        assert!(parse_literal("rgb(1,0,0)", Some(Type::Float)).is_err());
    }
}
