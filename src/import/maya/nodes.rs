//! Which converter each Maya node type goes through.

use super::convert::Cx;
use super::{materials, textures, utility};

/// The node types with a converter (everything else upstream becomes a parameter).
pub fn known(ty: &str) -> bool {
    converter(ty).is_some()
}

/// Whether `ty` is a material the importer writes a shader for.
pub fn is_material(ty: &str) -> bool {
    matches!(
        ty,
        "lambert"
            | "blinn"
            | "phong"
            | "phongE"
            | "rampShader"
            | "layeredShader"
            | "surfaceShader"
            | "standardSurface"
            | "usdPreviewSurface"
    )
}

fn converter(ty: &str) -> Option<fn(&mut Cx)> {
    Some(match ty {
        "place2dTexture" => textures::place2d,
        "place3dTexture" => textures::place3d,
        "uvChooser" => textures::uv_chooser,
        "ramp" => textures::ramp,
        "file" => textures::file,
        "checker" => textures::checker,
        "layeredTexture" => textures::layered_texture,
        "projection" => textures::projection,
        "samplerInfo" => utility::sampler_info,
        "surfaceLuminance" => utility::surface_luminance,
        "blendColors" => utility::blend_colors,
        "condition" => utility::condition,
        "reverse" => utility::reverse,
        "clamp" => utility::clamp,
        "setRange" => utility::set_range,
        "multiplyDivide" => utility::multiply_divide,
        "plusMinusAverage" => utility::plus_minus_average,
        "luminance" => utility::luminance,
        "contrast" => utility::contrast,
        "rgbToHsv" => utility::rgb_to_hsv,
        "hsvToRgb" => utility::hsv_to_rgb,
        "colorCorrect" => utility::color_correct,
        "lambert" | "blinn" | "phong" | "phongE" => materials::lambert,
        "surfaceShader" => materials::surface_shader,
        "standardSurface" => materials::standard_surface,
        "usdPreviewSurface" => materials::usd_preview_surface,
        "layeredShader" => materials::layered_shader,
        "rampShader" => materials::ramp_shader,
        _ => return None,
    })
}

/// Converts the node `cx` is about; an unknown type is a plug-in material when it is the
/// material being written.
pub fn convert(cx: &mut Cx, root: bool) {
    match converter(cx.ty()) {
        Some(f) => f(cx),
        None if root => materials::plugin(cx),
        None => {}
    }
}
