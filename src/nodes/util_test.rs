//! Test helper: runs a node on raw input registers (so vec2 footprints in zw can be set),
//! with constant ports given as values.

use super::{find, BuildArgs};
use crate::eval::GivenContext;
use crate::types::{Type, Value};
use glam::Vec4;

/// Evaluates node `name` on registers `regs` (one per input, flattened order); `consts[i]` is
/// `Some` for constant ports. `generic` is the node's resolved generic type.
pub fn run_regs(name: &str, regs: &[Vec4], consts: &[Option<Value>], generic: Type) -> Vec<Vec4> {
    let def = find(name).unwrap_or_else(|| panic!("no node {name}"));
    let types: Vec<Type> = consts
        .iter()
        .map(|c| c.as_ref().map_or(generic, Value::ty))
        .collect();
    let args = BuildArgs {
        consts,
        entries: 0,
        types: &types,
        generic,
        env: crate::nodes::BuildEnv::unrestricted(),
    };
    super::run_once(def, &args, regs, &GivenContext::default())
        .unwrap_or_else(|e| panic!("{name}: {e:?}"))
}

/// A context whose services echo their parameters, so tests see what a node asked for.
pub struct Probe(pub crate::eval::Geom);

impl crate::eval::ShadingContext for Probe {
    fn geom(&self) -> &crate::eval::Geom {
        &self.0
    }
    /// `10·light + shadows` (light -1 for all).
    fn luminance(&self, shadows: bool, light: Option<u32>) -> f32 {
        10.0 * light.map_or(-1.0, |l| l as f32) + f32::from(u8::from(shadows))
    }
    fn shadow(&self, light: Option<u32>) -> f32 {
        light.map_or(-1.0, |l| l as f32)
    }
    fn ao(&self, samples: u32, radius: f32) -> f32 {
        samples as f32 + radius
    }
    fn reflect(&self) -> glam::Vec3 {
        glam::Vec3::new(1.0, 2.0, 3.0)
    }
    fn outline(&self, width: f32) -> f32 {
        width
    }
    fn border(&self, radius: f32, samples: u32) -> f32 {
        samples as f32 + radius
    }
    /// `100·model + exponent` with phong 0, blinnphong 1, blinn 2.
    fn specular(&self, model: crate::eval::SpecularModel, exponent: f32) -> f32 {
        use crate::eval::SpecularModel::*;
        let m = match model {
            Phong => 0.0,
            BlinnPhong => 1.0,
            Blinn => 2.0,
        };
        100.0 * m + exponent
    }
}

/// Evaluates node `name` on constant `inputs` in the [`Probe`] context.
pub fn eval_probe(name: &str, inputs: &[Value]) -> Vec<Vec4> {
    let def = find(name).unwrap_or_else(|| panic!("no node {name}"));
    super::evaluate(def, inputs, 0, Type::Float, &Probe(Default::default()))
        .unwrap_or_else(|e| panic!("{name}: {e:?}"))
}

/// The build error of node `name` on constant `inputs`.
pub fn build_error(name: &str, inputs: &[Value]) -> super::BuildError {
    let def = find(name).unwrap_or_else(|| panic!("no node {name}"));
    match super::evaluate(def, inputs, 0, Type::Float, &GivenContext::default()) {
        Ok(_) => panic!("{name} accepted {inputs:?}"),
        Err(e) => e,
    }
}
