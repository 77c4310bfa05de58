//! `image` — Maya `file` / MaterialX `image`: sample a texture file at a uv (NODES.md §10).
//! Reference: [`DOC`].

use super::balance::{FileBalance, FileBalancePorts};
use super::ports::ports;
use super::util_texture::{self, COLORSPACE, DEFAULT_COLOR, FILTER, SEED, TILING};
use super::{BuildArgs, BuildError, Default, NodeDef, Output, Port, PortType};
use crate::eval::{Frame, Kernel};
use crate::texture::{Filter, Stochastic, Texture, Tiling, Wrap};
use crate::types::Type;
use glam::Vec2;
use std::sync::Arc;

const DOC: &str = "\
Maya `file` (MaterialX `image`): the colour of a texture file at a uv coordinate.

    image(\"textures/paper.png\", uv: place2d(repeatUV: vec2(4, 4)), filter: trilinear)

In a `texture` port (`triplanar`, `projection`) `image(\"f.png\")` names the file for that node
to sample at coordinates it computes; elsewhere it is this node.

**Ports.** `file` texture (constant, required; a path relative to the `.shade` file, loaded
when the graph is built, so a missing or unreadable file is a diagnostic at the argument,
never a shading-time failure). `uv` vec2 (default: the surface uv), whose footprint (the zw
lanes every uv carries) selects the mip level. `colorspace` `auto|srgb|linear` (auto: sRGB for
8/16-bit PNG/JPEG, linear for EXR). `filter` `nearest|bilinear|trilinear` (default trilinear,
shadetree choice: NODES.md suggests bilinear, but fine hatching moires without mip-maps; the
footprint is zero, and trilinear is then bilinear, where none is known). `wrapU`, `wrapV`
`periodic|clamp|mirror|constant` (default periodic: Maya files always tile). `defaultColor`
(0.5, 0.5, 0.5). Colour balance `colorGain` (1,1,1), `colorOffset` (0,0,0), `alphaGain` 1,
`alphaOffset` 0, `invert` false, `alphaIsLuminance` false (constant switches), `exposure` 0.
`tiling` `repeat|stochastic` (constant, default repeat) and `seed` (constant whole number, 0):
`stochastic` lays the image over the plane as randomly translated patches on a triangle grid
(about a third of a tile a side), blended so the image's histogram is kept (Heitz & Neyret
2018), so a tiling texture shows no repeat; patches are only translated, never turned, so
strokes keep their direction; the layout depends on the uv and `seed` only. It needs both
wraps periodic, filters (mip level, anisotropic taps) as repeat does, and costs about three
lookups; the texture's Gaussianised copy is built once, when the first graph asks for it.

**Outputs.** `outColor` (linear colour), `outAlpha` (the file's alpha, 1 without an alpha
channel). There is no `outTransparency`: it is `1 - outAlpha` (NODES.md §1.5).

**Math.** The texel colour `T` (rgb, a) is looked up with the Maya uv origin (bottom-left);
then (appleseed `maya_colorBalance` order, with exposure first, shadetree choice): `C = T.rgb
2^exposure`, `A = T.a`; if `invert`: `C = 1 - C`, `A = 1 - A`; if `alphaIsLuminance`:
`A = lumMaya(C)`; `C = C colorGain + colorOffset`, `A = A alphaGain + alphaOffset`.

**Edge cases.** A non-finite uv (NaN, or place2d's outside-the-frame marker) or a `constant`
axis outside [0, 1] gives `defaultColor` with alpha lumMaya(defaultColor), without colour
balance (as `uvRamp`).";

const F: PortType = PortType::Fixed(Type::Float);

ports! {
    /// The inputs of `image`.
    struct Image {
        FILE = util_texture::file_port("the image file, relative to the .shade file"),
        UV = Port::new(
            "uv",
            PortType::Fixed(Type::Vec2),
            Default::Context("uv"),
            "where to read (bottom-left origin); its footprint picks the mip level",
        ),
        COLORSPACE = COLORSPACE,
        FILTER = FILTER,
        WRAP_U = util_texture::wrap_port(
            "wrapU",
            "address mode along u: periodic, clamp, mirror, constant",
        ),
        WRAP_V = util_texture::wrap_port(
            "wrapV",
            "address mode along v: periodic, clamp, mirror, constant",
        ),
        DEFAULT_COLOR = DEFAULT_COLOR,
        BALANCE: FileBalancePorts,
        TILING = TILING,
        SEED = SEED,
    }
}

pub static IMAGE: NodeDef = NodeDef {
    name: "image",
    aliases: &["file"],
    category: "texture",
    summary: "Maya file texture: a PNG/JPEG/EXR sampled at a uv, with wrap, mip filter and colour balance",
    doc: DOC,
    inputs: &Image::PORTS,
    variadic: None,
    outputs: &[
        Output {
            name: "outColor",
            ty: PortType::Fixed(Type::Color),
            doc: "the texel colour after colour balance (linear)",
        },
        Output {
            name: "outAlpha",
            ty: F,
            doc: "the file's alpha after colour balance (1 without an alpha channel)",
        },
    ],
    services: &[],
    context: false,
    build,
};

fn build(args: &BuildArgs) -> Result<Box<dyn Kernel>, BuildError> {
    let cs = util_texture::colorspace(args, Image::COLORSPACE)?;
    let wrap = [
        util_texture::wrap(args, Image::WRAP_U)?,
        util_texture::wrap(args, Image::WRAP_V)?,
    ];
    let tiling = util_texture::tiling(
        args,
        Image::TILING,
        Image::SEED,
        &[(Image::WRAP_U, wrap[0]), (Image::WRAP_V, wrap[1])],
    )?;
    let texture = args.texture(Image::FILE, cs)?;
    let stochastic = match tiling {
        Tiling::Repeat => None,
        Tiling::Stochastic { seed } => Some((args.stochastic(&texture), seed)),
    };
    Ok(Box::new(ImageKernel {
        filter: util_texture::filter(args, Image::FILTER)?,
        wrap,
        stochastic,
        balance: FileBalance::build(args, Image::BALANCE)?,
        texture,
    }))
}

struct ImageKernel {
    texture: Arc<Texture>,
    filter: Filter,
    wrap: [Wrap; 2],
    /// Set for `tiling: stochastic`, with its seed.
    stochastic: Option<(Arc<Stochastic>, u32)>,
    balance: FileBalance,
}

impl Kernel for ImageKernel {
    fn eval(&self, f: &mut Frame<'_>) {
        let r = f.get(Image::UV);
        let (uv, footprint) = (Vec2::new(r.x, r.y), Vec2::new(r.z, r.w));
        let texel = match &self.stochastic {
            None => self.texture.sample(uv, footprint, self.filter, self.wrap),
            Some((s, seed)) => s.sample(uv, footprint, self.filter, *seed),
        };
        match texel {
            Some(t) => {
                let balanced = self.balance.apply(f, t);
                util_texture::write(f, balanced);
            }
            None => util_texture::write_default(f, Image::DEFAULT_COLOR),
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::eval::GivenContext;
    use crate::nodes::testing::{abcd, close4, png, run, try_run, Input};
    use crate::nodes::testing::{c, e, f};
    use crate::types::Value;
    use glam::Vec4;

    /// `image(file, uv, ...)` with the given options and default colour balance.
    fn inputs(file: Value, uv: Vec4, cs: &str, filter: &str, wu: &str, wv: &str) -> Vec<Input> {
        vec![
            file.into(),
            Input::Reg(uv),
            e(cs).into(),
            e(filter).into(),
            e(wu).into(),
            e(wv).into(),
            c(0.5, 0.5, 0.5).into(),
            c(1.0, 1.0, 1.0).into(),
            c(0.0, 0.0, 0.0).into(),
            f(1.0).into(),
            f(0.0).into(),
            Value::Bool(false).into(),
            Value::Bool(false).into(),
            f(0.0).into(),
            e("repeat").into(),
            Value::Int(0).into(),
        ]
    }

    fn at(file: &Value, u: f32, v: f32, filter: &str, wrap: &str) -> Vec<Vec4> {
        let uv = Vec4::new(u, v, 0.0, 0.0);
        let ins = inputs(file.clone(), uv, "linear", filter, wrap, wrap);
        run("image", ins, &GivenContext::default())
    }

    const A: Vec4 = Vec4::new(1.0, 0.0, 0.0, 0.0);
    const B: Vec4 = Vec4::new(0.0, 1.0, 0.0, 0.0);
    const D: Vec4 = Vec4::new(1.0, 1.0, 1.0, 0.0);
    const GREY: Vec4 = Vec4::new(0.5, 0.5, 0.5, 0.0);

    #[test]
    fn nodes_md_vectors() {
        let dir = tempfile::tempdir().unwrap();
        let t = abcd(dir.path());
        assert_eq!(at(&t, 0.25, 0.75, "nearest", "periodic"), [A, Vec4::ONE]);
        assert_eq!(at(&t, 0.75, 0.25, "nearest", "periodic"), [D, Vec4::ONE]);
        close4(at(&t, 0.5, 0.5, "bilinear", "periodic")[0], GREY, 1e-6);
        assert_eq!(at(&t, 1.25, 0.75, "nearest", "periodic")[0], A);
        assert_eq!(at(&t, 1.25, 0.75, "nearest", "mirror")[0], B);
        // constant outside [0, 1]: defaultColor, alpha lumMaya(0.5 grey) = 0.5
        assert_eq!(
            at(&t, 1.2, 0.75, "nearest", "constant"),
            [GREY, Vec4::splat(0.5)]
        );
        assert_eq!(at(&t, 1.7, 0.75, "nearest", "clamp")[0], B);
    }

    #[test]
    fn separate_wrap_per_axis() {
        let dir = tempfile::tempdir().unwrap();
        let t = abcd(dir.path());
        let uv = Vec4::new(1.25, 0.75, 0.0, 0.0);
        let ins = inputs(t.clone(), uv, "linear", "nearest", "periodic", "constant");
        assert_eq!(run("image", ins, &GivenContext::default())[0], A);
        let uv = Vec4::new(0.25, 1.75, 0.0, 0.0);
        let ins = inputs(t, uv, "linear", "nearest", "periodic", "constant");
        assert_eq!(run("image", ins, &GivenContext::default())[0], GREY);
    }

    #[test]
    fn non_finite_uv_gives_the_default_colour() {
        let dir = tempfile::tempdir().unwrap();
        let t = abcd(dir.path());
        for filter in ["nearest", "bilinear", "trilinear"] {
            let out = at(&t, f32::NAN, 0.5, filter, "periodic");
            assert_eq!(out, [GREY, Vec4::splat(0.5)]);
            let out = at(&t, 0.5, f32::INFINITY, filter, "clamp");
            assert_eq!(out, [GREY, Vec4::splat(0.5)]);
        }
    }

    #[test]
    fn srgb_files_are_decoded_and_alpha_is_not() {
        let dir = tempfile::tempdir().unwrap();
        // byte 128 decodes to ((128/255 + 0.055) / 1.055)^2.4 = 0.2158605; alpha 128/255
        let t = png(dir.path(), "g.png", 1, 1, &[[128, 128, 128, 128]]);
        for cs in ["auto", "srgb"] {
            let ins = inputs(
                t.clone(),
                Vec4::splat(0.5),
                cs,
                "bilinear",
                "periodic",
                "periodic",
            );
            let out = run("image", ins, &GivenContext::default());
            close4(
                out[0],
                Vec4::new(0.2158605, 0.2158605, 0.2158605, 0.0),
                1e-6,
            );
            close4(out[1], Vec4::splat(128.0 / 255.0), 1e-6);
        }
        let ins = inputs(
            t,
            Vec4::splat(0.5),
            "linear",
            "bilinear",
            "periodic",
            "periodic",
        );
        let out = run("image", ins, &GivenContext::default());
        close4(
            out[0],
            Vec4::new(128.0 / 255.0, 128.0 / 255.0, 128.0 / 255.0, 0.0),
            1e-6,
        );
    }

    #[test]
    fn trilinear_reads_the_footprint_in_zw() {
        let dir = tempfile::tempdir().unwrap();
        let t = abcd(dir.path());
        // Footprint two texels (1.0 in uv on a 2-texel image): level 1, the 1x1 average.
        let ins = inputs(
            t.clone(),
            Vec4::new(0.25, 0.75, 1.0, 1.0),
            "linear",
            "trilinear",
            "periodic",
            "periodic",
        );
        close4(run("image", ins, &GivenContext::default())[0], GREY, 1e-6);
        // No footprint: level 0, texel A exactly at its centre.
        let ins = inputs(
            t,
            Vec4::new(0.25, 0.75, 0.0, 0.0),
            "linear",
            "trilinear",
            "periodic",
            "periodic",
        );
        assert_eq!(run("image", ins, &GivenContext::default())[0], A);
    }

    #[test]
    fn colour_balance_order() {
        let dir = tempfile::tempdir().unwrap();
        // linear texel (0.2, 0.4, 0.6) alpha 0.8 (bytes 51, 102, 153, 204)
        let t = png(dir.path(), "t.png", 1, 1, &[[51, 102, 153, 204]]);
        let mut ins = inputs(
            t,
            Vec4::splat(0.5),
            "linear",
            "nearest",
            "periodic",
            "periodic",
        );
        ins[7] = c(2.0, 1.0, 0.5).into(); // colorGain
        ins[8] = c(0.1, 0.0, 0.0).into(); // colorOffset
        ins[9] = f(0.5).into(); // alphaGain
        ins[10] = f(0.25).into(); // alphaOffset
        ins[11] = Value::Bool(true).into(); // invert
        ins[13] = f(1.0).into(); // exposure: x2
                                 // exposure: (0.4, 0.8, 1.2); invert: (0.6, 0.2, -0.2), alpha 0.2;
                                 // gain/offset: (1.3, 0.2, -0.1), alpha 0.2 * 0.5 + 0.25 = 0.35
        let out = run("image", ins, &GivenContext::default());
        close4(out[0], Vec4::new(1.3, 0.2, -0.1, 0.0), 1e-5);
        close4(out[1], Vec4::splat(0.35), 1e-5);
    }

    #[test]
    fn alpha_is_luminance() {
        let dir = tempfile::tempdir().unwrap();
        let t = png(dir.path(), "t.png", 1, 1, &[[51, 102, 153, 0]]);
        let mut ins = inputs(
            t,
            Vec4::splat(0.5),
            "linear",
            "nearest",
            "periodic",
            "periodic",
        );
        ins[12] = Value::Bool(true).into();
        // lumMaya(0.2, 0.4, 0.6) = 0.06 + 0.236 + 0.066 = 0.362
        let out = run("image", ins, &GivenContext::default());
        close4(out[1], Vec4::splat(0.362), 1e-5);
    }

    #[test]
    fn missing_file_is_a_build_error_at_the_file_argument() {
        let dir = tempfile::tempdir().unwrap();
        let missing = Value::Texture(dir.path().join("nope.png").to_string_lossy().into());
        let ins = inputs(
            missing,
            Vec4::ZERO,
            "auto",
            "bilinear",
            "periodic",
            "periodic",
        );
        let err = try_run("image", ins, &GivenContext::default()).unwrap_err();
        assert_eq!(err.input, Some(0));
        assert!(err.message.contains("nope.png"), "{}", err.message);
    }

    #[test]
    fn stochastic_tiling_keeps_the_histogram_and_needs_periodic_wrap() {
        let dir = tempfile::tempdir().unwrap();
        // A single-colour image stays that colour under any layout.
        let t = png(dir.path(), "one.png", 2, 2, &[[51, 102, 153, 255]; 4]);
        let mut ins = inputs(
            t.clone(),
            Vec4::new(3.7, -2.2, 0.0, 0.0),
            "linear",
            "trilinear",
            "periodic",
            "periodic",
        );
        ins[14] = e("stochastic").into();
        ins[15] = Value::Int(9).into();
        let out = run("image", ins, &GivenContext::default());
        close4(out[0], Vec4::new(0.2, 0.4, 0.6, 0.0), 1e-6);
        // Clamped axes cannot tile stochastically: an error at the wrap.
        let mut ins = inputs(t, Vec4::ZERO, "linear", "trilinear", "periodic", "clamp");
        ins[14] = e("stochastic").into();
        let err = try_run("image", ins, &GivenContext::default()).unwrap_err();
        assert_eq!(err.input, Some(5));
    }

    #[test]
    fn stochastic_tiling_moves_the_texels_around() {
        let dir = tempfile::tempdir().unwrap();
        let t = abcd(dir.path());
        let look = |tiling: &str, u: f32| {
            let mut ins = inputs(
                t.clone(),
                Vec4::new(u, 0.75, 0.0, 0.0),
                "linear",
                "nearest",
                "periodic",
                "periodic",
            );
            ins[14] = e(tiling).into();
            run("image", ins, &GivenContext::default())[0]
        };
        // Repeat reads texel A at every whole tile; the stochastic layout does not.
        let stochastic: Vec<Vec4> = (0..16)
            .map(|k| look("stochastic", 0.25 + k as f32))
            .collect();
        assert!((0..16).all(|k| look("repeat", 0.25 + k as f32) == A));
        assert!(stochastic
            .iter()
            .any(|&c| (c - A).abs().max_element() > 0.1));
    }
}
