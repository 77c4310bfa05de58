//! Viewing an intermediate value (Blender's viewer node, Maya's per-node swatch): the same
//! graph with one `let` binding or output as its only output, so it compiles and renders like
//! any other graph and the dead rest is removed by the compiler's live pass.

use super::{Graph, GraphOutput, Source};
use crate::types::Type;

/// Where a viewable value comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ViewKind {
    Output,
    Binding,
}

/// A value of the graph that can be shown as an image.
#[derive(Clone, Debug, PartialEq)]
pub struct Viewable {
    pub name: String,
    pub ty: Type,
    pub kind: ViewKind,
}

/// Whether a value of `ty` has pixels: numbers and vectors do; strings, enums and textures
/// exist only at compile time.
fn has_pixels(ty: Type) -> bool {
    matches!(
        ty,
        Type::Float | Type::Int | Type::Bool | Type::Color | Type::Vec2 | Type::Vec3
    )
}

/// Every output, then every top-level `let` binding not named like an output, that can be
/// shown as an image.
pub fn viewables(g: &Graph) -> Vec<Viewable> {
    let outputs = g.outputs.iter().map(|o| Viewable {
        name: o.name.clone(),
        ty: o.ty,
        kind: ViewKind::Output,
    });
    let bindings = g
        .bindings
        .iter()
        .filter(|b| !g.outputs.iter().any(|o| o.name == b.name))
        .map(|b| Viewable {
            name: b.name.clone(),
            ty: b.ty,
            kind: ViewKind::Binding,
        });
    outputs
        .chain(bindings)
        .filter(|v| has_pixels(v.ty))
        .collect()
}

/// `g` with the output or binding `name` as its one output (named `name`, of its own type);
/// `None` when the graph has no such viewable value.
pub fn view(g: &Graph, name: &str) -> Option<Graph> {
    let (source, ty): (Source, Type) = match g.outputs.iter().find(|o| o.name == name) {
        Some(o) => (o.source.clone(), o.ty),
        None => {
            let b = g.bindings.iter().find(|b| b.name == name)?;
            (b.source.clone(), b.ty)
        }
    };
    if !has_pixels(ty) {
        return None;
    }
    let mut out = g.clone();
    out.outputs = vec![GraphOutput {
        name: name.to_string(),
        ty,
        source,
        span: None,
    }];
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eval::GivenContext;
    use crate::graph::compile::tests::graph_of;
    use crate::graph::{compile, CompileOptions};

    const SRC: &str = "shader s(float k = 0.25) {
        let half = luminance() * 0.5
        let tint = rgb(half, k, 1.0)
        let name = \"label\"
        out color Ci = tint * 2.0
        out float lum = half
    }";

    fn run(g: &Graph, lum: f32) -> Vec<glam::Vec4> {
        let p = compile(g, &CompileOptions::default()).unwrap();
        let mut ctx = GivenContext::default();
        ctx.set("luminance", &crate::types::Value::Float(lum))
            .unwrap();
        let mut m = p.machine();
        m.run(&ctx);
        (0..p.outputs.len()).map(|i| m.output(i)).collect()
    }

    #[test]
    fn outputs_then_bindings_with_pixels_are_viewable() {
        let names: Vec<(String, Type, ViewKind)> = viewables(&graph_of(SRC))
            .into_iter()
            .map(|v| (v.name, v.ty, v.kind))
            .collect();
        assert_eq!(
            names,
            vec![
                ("Ci".into(), Type::Color, ViewKind::Output),
                ("lum".into(), Type::Float, ViewKind::Output),
                ("half".into(), Type::Float, ViewKind::Binding),
                ("tint".into(), Type::Color, ViewKind::Binding),
            ]
        );
    }

    #[test]
    fn a_viewed_binding_is_the_only_output_with_its_value() {
        let g = view(&graph_of(SRC), "tint").unwrap();
        assert_eq!(g.outputs.len(), 1);
        assert_eq!(g.outputs[0].name, "tint");
        assert_eq!(g.outputs[0].ty, Type::Color);
        let out = run(&g, 0.8);
        assert_eq!(out[0].truncate(), glam::Vec3::new(0.4, 0.25, 1.0));
    }

    #[test]
    fn a_viewed_float_binding_keeps_its_type() {
        let g = view(&graph_of(SRC), "half").unwrap();
        assert_eq!(g.outputs[0].ty, Type::Float);
        assert_eq!(run(&g, 0.6)[0].x, 0.3);
    }

    #[test]
    fn names_without_pixels_or_unknown_are_not_viewable() {
        let g = graph_of(SRC);
        assert!(view(&g, "name").is_none());
        assert!(view(&g, "nothing").is_none());
        assert!(view(&g, "k").is_none(), "parameters are not bindings");
    }
}
