//! Attribute tables of the Maya node types the importer converts: long and short names, the
//! value type, the default and the children of compound attributes, after Autodesk's node
//! reference (help.autodesk.com, Maya-Tech-Docs/Nodes/*.html). Where a real file disagrees
//! with the reference the file wins; such rows carry a comment.
//!
//! Canonical attribute paths: every name is long, and a compound parent without an index is
//! dropped before its child (`uvCoord.vCoord` is `vCoord`, `cel[2].ec.ecr` is
//! `colorEntryList[2].colorR`), since a child's name is unique on its node.

/// A value type on the `.shade` side.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ty {
    Float,
    Color,
    Vec2,
    Vec3,
}

impl Ty {
    pub fn keyword(self) -> &'static str {
        match self {
            Ty::Float => "float",
            Ty::Color => "color",
            Ty::Vec2 => "vec2",
            Ty::Vec3 => "vec3",
        }
    }

    pub fn from_keyword(k: &str) -> Option<Ty> {
        Some(match k {
            "float" => Ty::Float,
            "color" => Ty::Color,
            "vec2" => Ty::Vec2,
            "vec3" => Ty::Vec3,
            _ => return None,
        })
    }

    pub fn width(self) -> usize {
        match self {
            Ty::Float => 1,
            Ty::Vec2 => 2,
            Ty::Color | Ty::Vec3 => 3,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// An input the converter reads.
    In(Ty),
    /// A string input (file names, colour spaces).
    Str,
    /// An output a consumer may connect from.
    Out(Ty),
    /// An attribute with no effect on the colour (viewport, bookkeeping, a copy of the
    /// placement the file node receives from its place2dTexture).
    Ignored,
}

#[derive(Clone, Copy, Debug)]
pub struct AttrDef {
    pub long: &'static str,
    pub short: &'static str,
    pub kind: Kind,
    pub default: [f32; 3],
    /// Long and short names of the children of a compound (R, G, B or X, Y, Z or U, V).
    pub children: &'static [(&'static str, &'static str)],
}

macro_rules! f {
    ($l:literal, $s:literal, $d:expr) => {
        AttrDef {
            long: $l,
            short: $s,
            kind: Kind::In(Ty::Float),
            default: [$d, $d, $d],
            children: &[],
        }
    };
}
/// A three-component attribute: children are the names plus each suffix (`colorR`, `cr`).
macro_rules! triple {
    ($kind:expr, $l:literal, $s:literal, $d:expr, [$($long:literal / $short:literal),*]) => {
        AttrDef {
            long: $l,
            short: $s,
            kind: $kind,
            default: $d,
            children: &[$((concat!($l, $long), concat!($s, $short))),*],
        }
    };
}
macro_rules! rgb {
    ($kind:expr, $l:literal, $s:literal, $d:expr) => {
        triple!($kind, $l, $s, $d, ["R" / "r", "G" / "g", "B" / "b"])
    };
}
macro_rules! c {
    ($l:literal, $s:literal, $d:expr) => {
        rgb!(Kind::In(Ty::Color), $l, $s, $d)
    };
}
macro_rules! oc {
    ($l:literal, $s:literal) => {
        rgb!(Kind::Out(Ty::Color), $l, $s, [0.0; 3])
    };
}
macro_rules! xyz {
    ($kind:expr, $l:literal, $s:literal, $d:expr) => {
        triple!($kind, $l, $s, $d, ["X" / "x", "Y" / "y", "Z" / "z"])
    };
}
macro_rules! v3 {
    ($l:literal, $s:literal, $d:expr) => {
        xyz!(Kind::In(Ty::Vec3), $l, $s, $d)
    };
}
macro_rules! v2 {
    ($kind:expr, $l:literal, $s:literal, $d:expr, $u:expr, $v:expr) => {
        AttrDef {
            long: $l,
            short: $s,
            kind: $kind,
            default: [$d[0], $d[1], 0.0],
            children: &[$u, $v],
        }
    };
}
macro_rules! out {
    ($l:literal, $s:literal, $t:ident) => {
        AttrDef {
            long: $l,
            short: $s,
            kind: Kind::Out(Ty::$t),
            default: [0.0; 3],
            children: &[],
        }
    };
}
macro_rules! s {
    ($l:literal, $s:literal) => {
        AttrDef {
            long: $l,
            short: $s,
            kind: Kind::Str,
            default: [0.0; 3],
            children: &[],
        }
    };
}
macro_rules! ign {
    ($l:literal, $s:literal) => {
        AttrDef {
            long: $l,
            short: $s,
            kind: Kind::Ignored,
            default: [0.0; 3],
            children: &[],
        }
    };
}

/// Every dependency node has these.
const COMMON: &[AttrDef] = &[
    ign!("message", "msg"),
    ign!("caching", "cch"),
    ign!("frozen", "frz"),
    ign!("isHistoricallyInteresting", "ihi"),
    ign!("nodeState", "nds"),
    ign!("binMembership", "bnm"),
];

/// The texture2d attributes shared by ramp, file and checker.
const TEXTURE2D: &[AttrDef] = &[
    v2!(
        Kind::In(Ty::Vec2),
        "uvCoord",
        "uv",
        [0.0, 0.0],
        ("uCoord", "u"),
        ("vCoord", "v")
    ),
    c!("defaultColor", "dc", [0.5; 3]),
    c!("colorGain", "cg", [1.0; 3]),
    c!("colorOffset", "co", [0.0; 3]),
    f!("alphaGain", "ag", 1.0),
    f!("alphaOffset", "ao", 0.0),
    f!("alphaIsLuminance", "ail", 0.0),
    f!("invert", "i", 0.0),
    oc!("outColor", "oc"),
    out!("outAlpha", "oa", Float),
    oc!("outTransparency", "ot"),
    ign!("uvFilterSize", "fs"),
    ign!("uvFilterSizeX", "fsx"),
    ign!("uvFilterSizeY", "fsy"),
    ign!("filter", "f"),
    ign!("filterOffset", "fo"),
];

const RAMP: &[AttrDef] = &[
    f!("type", "t", 0.0),
    f!("interpolation", "in", 1.0),
    ign!("colorEntryList", "cel"),
    f!("position", "ep", 0.0),
    c!("color", "ec", [0.0; 3]),
    f!("uWave", "uw", 0.0),
    f!("vWave", "vw", 0.0),
    f!("noise", "n", 0.0),
    f!("noiseFreq", "nf", 0.5),
    f!("hueNoise", "hn", 0.0),
    f!("satNoise", "sn", 0.0),
    f!("valNoise", "vn", 0.0),
    ign!("hueNoiseFreq", "hnf"),
    ign!("satNoiseFreq", "snf"),
    ign!("valNoiseFreq", "vnf"),
];

const FILE: &[AttrDef] = &[
    s!("fileTextureName", "ftn"),
    s!("colorSpace", "cs"),
    f!("exposure", "exp", 0.0),
    // The placement the file receives from its place2dTexture: the place2d node applies it.
    ign!("coverage", "c"),
    ign!("coverageU", "cu"),
    ign!("coverageV", "cv"),
    ign!("translateFrame", "tf"),
    ign!("translateFrameU", "tfu"),
    ign!("translateFrameV", "tfv"),
    ign!("rotateFrame", "rf"),
    ign!("mirrorU", "mu"),
    ign!("mirrorV", "mv"),
    ign!("stagger", "s"),
    ign!("wrapU", "wu"),
    ign!("wrapV", "wv"),
    ign!("repeatUV", "re"),
    ign!("repeatU", "reu"),
    ign!("repeatV", "rev"),
    ign!("offset", "of"),
    ign!("offsetU", "ofu"),
    ign!("offsetV", "ofv"),
    ign!("rotateUV", "ro"),
    ign!("noiseUV", "n"),
    ign!("noiseU", "nu"),
    ign!("noiseV", "nv"),
    ign!("vertexUvOne", "vt1"),
    ign!("vertexUvTwo", "vt2"),
    ign!("vertexUvThree", "vt3"),
    ign!("vertexCameraOne", "vc1"),
    ign!("vertexCameraTwo", "vc2"),
    ign!("vertexCameraThree", "vc3"),
    ign!("filterType", "ft"),
    ign!("filterWidth", "fw"),
    ign!("ignoreColorSpaceFileRules", "ifr"),
    ign!("fileHasAlpha", "fha"),
    ign!("uvTilingMode", "uvt"),
    ign!("useFrameExtension", "ufe"),
    ign!("frameExtension", "fe"),
    ign!("outSize", "os"),
    ign!("outSizeX", "osx"),
    ign!("outSizeY", "osy"),
    ign!("fileTextureNamePattern", "ftnp"),
    ign!("computedFileTextureNamePattern", "cftnp"),
    ign!("colorProfile", "cp"),
    ign!("workingSpace", "ws"),
    ign!("viewNameUsed", "vnu"),
    ign!("viewNameStr", "vns"),
    ign!("colorManagementEnabled", "cme"),
    ign!("colorManagementConfigFileEnabled", "cmcf"),
    ign!("colorManagementConfigFilePath", "cmcp"),
    ign!("preFilter", "pf"),
    ign!("preFilterRadius", "pfr"),
    ign!("blurPixelation", "bp"),
    ign!("doTransform", "dt"),
];

const CHECKER: &[AttrDef] = &[
    c!("color1", "c1", [1.0; 3]),
    c!("color2", "c2", [0.0; 3]),
    f!("contrast", "ct", 1.0),
];

const PLACE2D: &[AttrDef] = &[
    v2!(
        Kind::In(Ty::Vec2),
        "uvCoord",
        "uv",
        [0.0, 0.0],
        ("uCoord", "u"),
        ("vCoord", "v")
    ),
    v2!(
        Kind::In(Ty::Vec2),
        "coverage",
        "c",
        [1.0, 1.0],
        ("coverageU", "cu"),
        ("coverageV", "cv")
    ),
    v2!(
        Kind::In(Ty::Vec2),
        "translateFrame",
        "tf",
        [0.0, 0.0],
        ("translateFrameU", "tfu"),
        ("translateFrameV", "tfv")
    ),
    f!("rotateFrame", "rf", 0.0),
    f!("mirrorU", "mu", 0.0),
    f!("mirrorV", "mv", 0.0),
    f!("stagger", "s", 0.0),
    f!("wrapU", "wu", 1.0),
    f!("wrapV", "wv", 1.0),
    v2!(
        Kind::In(Ty::Vec2),
        "repeatUV",
        "re",
        [1.0, 1.0],
        ("repeatU", "reu"),
        ("repeatV", "rev")
    ),
    v2!(
        Kind::In(Ty::Vec2),
        "offset",
        "of",
        [0.0, 0.0],
        ("offsetU", "ofu"),
        ("offsetV", "ofv")
    ),
    // The reference names rotateUV's short name `ro`; Maya 2022 files connect
    // `place2dTexture.r` to `file.ro` (Autodesk maya-usd test scenes), so `r` is read as
    // rotateUV too.
    f!("rotateUV", "ro", 0.0),
    f!("rotateUV", "r", 0.0),
    v2!(
        Kind::In(Ty::Vec2),
        "noiseUV",
        "n",
        [0.0, 0.0],
        ("noiseU", "nu"),
        ("noiseV", "nv")
    ),
    v2!(
        Kind::Out(Ty::Vec2),
        "outUV",
        "o",
        [0.0, 0.0],
        ("outU", "ou"),
        ("outV", "ov")
    ),
    ign!("fast", "f"),
    ign!("outUvFilterSize", "ofs"),
    ign!("outUvFilterSizeX", "ofsx"),
    ign!("outUvFilterSizeY", "ofsy"),
    ign!("uvFilterSize", "fs"),
    ign!("vertexUvOne", "vt1"),
    ign!("vertexUvTwo", "vt2"),
    ign!("vertexUvThree", "vt3"),
    ign!("vertexCameraOne", "vc1"),
    ign!("doTransform", "dt"),
];

const PLACE3D: &[AttrDef] = &[
    v3!("translate", "t", [0.0; 3]),
    v3!("rotate", "r", [0.0; 3]),
    v3!("scale", "s", [1.0; 3]),
    out!("worldInverseMatrix", "wim", Vec3),
    ign!("visibility", "v"),
    ign!("rotateOrder", "ro"),
    ign!("instObjGroups", "iog"),
    ign!("worldMatrix", "wm"),
];

const PROJECTION: &[AttrDef] = &[
    f!("projType", "t", 1.0),
    c!("image", "im", [0.0; 3]),
    f!("uAngle", "ua", 180.0),
    f!("vAngle", "va", 90.0),
    ign!("placementMatrix", "pm"),
    ign!("transparency", "it"),
];

const SAMPLER_INFO: &[AttrDef] = &[
    out!("facingRatio", "fr", Float),
    out!("flippedNormal", "fn", Float),
    v2!(
        Kind::Out(Ty::Vec2),
        "uvCoord",
        "uv",
        [0.0, 0.0],
        ("uCoord", "u"),
        ("vCoord", "v")
    ),
    xyz!(Kind::Out(Ty::Vec3), "pointWorld", "pw", [0.0; 3]),
    xyz!(Kind::Out(Ty::Vec3), "pointObj", "po", [0.0; 3]),
    xyz!(Kind::Out(Ty::Vec3), "pointCamera", "p", [0.0; 3]),
    xyz!(Kind::Out(Ty::Vec3), "normalCamera", "n", [0.0; 3]),
    xyz!(Kind::Out(Ty::Vec3), "rayDirection", "r", [0.0; 3]),
    v2!(
        Kind::Out(Ty::Vec2),
        "pixelCenter",
        "pc",
        [0.0, 0.0],
        ("pixelCenterX", "pcx"),
        ("pixelCenterY", "pcy")
    ),
];

const SURFACE_LUMINANCE: &[AttrDef] = &[out!("outValue", "ov", Float), ign!("normalCamera", "n")];

const BLEND_COLORS: &[AttrDef] = &[
    c!("color1", "c1", [1.0, 0.0, 0.0]),
    c!("color2", "c2", [0.0, 0.0, 1.0]),
    f!("blender", "b", 0.5),
    oc!("output", "op"),
];

const CONDITION: &[AttrDef] = &[
    f!("firstTerm", "ft", 0.0),
    f!("secondTerm", "st", 0.0),
    f!("operation", "op", 0.0),
    c!("colorIfTrue", "ct", [0.0; 3]),
    c!("colorIfFalse", "cf", [1.0; 3]),
    oc!("outColor", "oc"),
];

const REVERSE: &[AttrDef] = &[
    v3!("input", "i", [0.0; 3]),
    xyz!(Kind::Out(Ty::Vec3), "output", "o", [0.0; 3]),
];

const CLAMP: &[AttrDef] = &[
    c!("min", "mn", [0.0; 3]),
    c!("max", "mx", [0.0; 3]),
    c!("input", "ip", [0.0; 3]),
    oc!("output", "op"),
];

const SET_RANGE: &[AttrDef] = &[
    v3!("value", "v", [0.0; 3]),
    v3!("min", "n", [0.0; 3]),
    v3!("max", "m", [0.0; 3]),
    v3!("oldMin", "on", [0.0; 3]),
    v3!("oldMax", "om", [0.0; 3]),
    xyz!(Kind::Out(Ty::Vec3), "outValue", "ov", [0.0; 3]),
];

const MULTIPLY_DIVIDE: &[AttrDef] = &[
    f!("operation", "op", 1.0),
    v3!("input1", "i1", [0.0; 3]),
    v3!("input2", "i2", [1.0; 3]),
    xyz!(Kind::Out(Ty::Vec3), "output", "o", [0.0; 3]),
];

const PLUS_MINUS_AVERAGE: &[AttrDef] = &[
    f!("operation", "op", 1.0),
    f!("input1D", "i1", 0.0),
    v2!(
        Kind::In(Ty::Vec2),
        "input2D",
        "i2",
        [0.0, 0.0],
        ("input2Dx", "i2x"),
        ("input2Dy", "i2y")
    ),
    v3!("input3D", "i3", [0.0; 3]),
    out!("output1D", "o1", Float),
    v2!(
        Kind::Out(Ty::Vec2),
        "output2D",
        "o2",
        [0.0, 0.0],
        ("output2Dx", "o2x"),
        ("output2Dy", "o2y")
    ),
    xyz!(Kind::Out(Ty::Vec3), "output3D", "o3", [0.0; 3]),
];

const LUMINANCE: &[AttrDef] = &[c!("value", "v", [0.0; 3]), out!("outValue", "ov", Float)];

const CONTRAST: &[AttrDef] = &[
    v3!("value", "v", [0.0; 3]),
    v3!("contrast", "c", [2.0; 3]),
    v3!("bias", "b", [0.5; 3]),
    xyz!(Kind::Out(Ty::Vec3), "outValue", "ov", [0.0; 3]),
];

const RGB_TO_HSV: &[AttrDef] = &[
    c!("inRgb", "ir", [0.0; 3]),
    AttrDef {
        long: "outHsv",
        short: "oh",
        kind: Kind::Out(Ty::Vec3),
        default: [0.0; 3],
        children: &[("outHsvH", "ohh"), ("outHsvS", "ohs"), ("outHsvV", "ohv")],
    },
];

const HSV_TO_RGB: &[AttrDef] = &[
    AttrDef {
        long: "inHsv",
        short: "ih",
        kind: Kind::In(Ty::Vec3),
        default: [0.0; 3],
        children: &[("inHsvR", "ihr"), ("inHsvG", "ihg"), ("inHsvB", "ihb")],
    },
    oc!("outRgb", "or"),
];

const COLOR_CORRECT: &[AttrDef] = &[
    c!("inColor", "ic", [0.0; 3]),
    f!("inAlpha", "ia", 1.0),
    f!("hueShift", "hs", 0.0),
    f!("satGain", "sg", 1.0),
    f!("valGain", "vg", 1.0),
    c!("colGain", "cg", [1.0; 3]),
    c!("colOffset", "cof", [0.0; 3]),
    v3!("colGamma", "cgm", [1.0; 3]),
    f!("alphaGain", "ag", 1.0),
    f!("alphaOffset", "ao", 0.0),
    oc!("outColor", "oc"),
    out!("outAlpha", "oa", Float),
];

/// lambert and what every lambert-derived material adds to it.
const LAMBERT: &[AttrDef] = &[
    c!("color", "c", [0.5; 3]),
    c!("transparency", "it", [0.0; 3]),
    c!("ambientColor", "ambc", [0.0; 3]),
    c!("incandescence", "ic", [0.0; 3]),
    f!("diffuse", "dc", 0.8),
    oc!("outColor", "oc"),
    oc!("outTransparency", "ot"),
    ign!("normalCamera", "n"),
    ign!("translucence", "tc"),
    ign!("translucenceDepth", "trsd"),
    ign!("translucenceFocus", "tcf"),
    ign!("glowIntensity", "gi"),
    ign!("refractions", "rfn"),
    ign!("refractiveIndex", "rfi"),
    ign!("matteOpacityMode", "mom"),
    ign!("matteOpacity", "mog"),
    ign!("hideSource", "hs"),
    ign!("outGlowColor", "ogc"),
    ign!("outMatteOpacity", "omo"),
    ign!("hardwareShader", "hws"),
    ign!("materialAlphaGain", "maga"),
    ign!("lightAbsorbance", "la"),
    ign!("surfaceThickness", "sut"),
    ign!("shadowAttenuation", "sa"),
    ign!("chromaticAberration", "crab"),
    ign!("reflectionLimit", "rdl"),
    ign!("refractionLimit", "rfl2"),
];

const SPECULAR: &[AttrDef] = &[
    c!("specularColor", "sc", [0.5; 3]),
    f!("eccentricity", "ec", 0.3),
    f!("specularRollOff", "sro", 0.7),
    f!("cosinePower", "cp", 20.0),
    f!("roughness", "rg", 0.5),
    f!("highlightSize", "hs", 0.5),
    ign!("reflectivity", "rfl"),
    ign!("reflectedColor", "rc"),
    ign!("whiteness", "wn"),
    ign!("reflectionSpecularity", "rsp"),
];

const LAYERED_TEXTURE: &[AttrDef] = &[
    ign!("inputs", "cs"),
    c!("color", "c", [0.0; 3]),
    f!("alpha", "a", 1.0),
    f!("blendMode", "bm", 1.0),
    f!("isVisible", "iv", 1.0),
    f!("alphaIsLuminance", "ail", 0.0),
    oc!("outColor", "oc"),
    out!("outAlpha", "oa", Float),
    oc!("outTransparency", "ot"),
    ign!("hardwareColor", "hc"),
];

// rampShader's colour ramp is a curve attribute whose children the reference names only in
// long form; files write them so (`.color[0].color_Position`).
const RAMP_SHADER: &[AttrDef] = &[
    ign!("color", "clr"),
    f!("color_Position", "clrp", 0.0),
    c!("color_Color", "clrc", [0.0; 3]),
    f!("color_Interp", "clri", 1.0),
    f!("colorInput", "cin", 0.0),
    f!("diffuse", "dc", 0.8),
    c!("incandescence", "ic", [0.0; 3]),
    oc!("outColor", "oc"),
    ign!("normalCamera", "n"),
    ign!("transparency", "it"),
    ign!("specularColor", "sc"),
    ign!("eccentricity", "ec"),
    ign!("specularity", "spl"),
];

const LAYERED_SHADER: &[AttrDef] = &[
    ign!("inputs", "cs"),
    ign!("compositingFlag", "cf"),
    ign!("glowColor", "g"),
    c!("color", "c", [0.0; 3]),
    c!("transparency", "t", [0.0; 3]),
    oc!("outColor", "oc"),
    oc!("outTransparency", "ot"),
];

const SURFACE_SHADER: &[AttrDef] = &[
    // surfaceShader's outColor is its input: it is what the shader shows, as set.
    c!("outColor", "oc", [0.0; 3]),
    ign!("outTransparency", "ot"),
    ign!("outGlowColor", "ogc"),
    ign!("outMatteOpacity", "omo"),
];

const STANDARD_SURFACE: &[AttrDef] = &[
    f!("base", "b", 0.8),
    c!("baseColor", "bc", [0.8; 3]),
    f!("emission", "e", 0.0),
    c!("emissionColor", "ec", [1.0; 3]),
    oc!("outColor", "oc"),
    ign!("specular", "s"),
    ign!("specularColor", "sc"),
    ign!("specularRoughness", "sr"),
    ign!("metalness", "m"),
    ign!("normalCamera", "n"),
    ign!("opacity", "op"),
    ign!("coat", "c"),
    ign!("sheen", "sh"),
    ign!("subsurface", "sss"),
    ign!("transmission", "t"),
    ign!("thinWalled", "tw"),
    ign!("diffuseRoughness", "dr"),
    ign!("specularIOR", "sior"),
];

const USD_PREVIEW_SURFACE: &[AttrDef] = &[
    c!("diffuseColor", "dc", [0.18; 3]),
    c!("emissiveColor", "ec", [0.0; 3]),
    oc!("outColor", "oc"),
    ign!("roughness", "rgh"),
    ign!("metallic", "mtl"),
    ign!("occlusion", "ocl"),
    ign!("opacity", "opc"),
    ign!("opacityThreshold", "opt"),
    ign!("ior", "ior"),
    ign!("normal", "nrm"),
    ign!("displacement", "dsp"),
    ign!("specularColor", "spc"),
    ign!("useSpecularWorkflow", "usw"),
    ign!("clearcoat", "cc"),
    ign!("clearcoatRoughness", "ccr"),
];

const SHADING_ENGINE: &[AttrDef] = &[
    ign!("surfaceShader", "ss"),
    ign!("volumeShader", "vs"),
    ign!("displacementShader", "ds"),
    ign!("dagSetMembers", "dsm"),
    ign!("groupNodes", "gn"),
    ign!("partition", "pa"),
    ign!("renderableOnlySet", "ro"),
];

const UV_CHOOSER: &[AttrDef] = &[
    v2!(
        Kind::Out(Ty::Vec2),
        "outUv",
        "ouv",
        [0.0, 0.0],
        ("outU", "ou"),
        ("outV", "ov")
    ),
    ign!("uvSets", "uvs"),
    ign!("outVertexUvOne", "ov1"),
    ign!("outVertexUvTwo", "ov2"),
    ign!("outVertexUvThree", "ov3"),
    ign!("outVertexCameraOne", "oc1"),
];

const TRANSFORM: &[AttrDef] = &[ign!("visibility", "v"), ign!("instObjGroups", "iog")];

/// The tables of a node type, most specific first; `None` for a type the importer does not
/// know.
pub fn tables(ty: &str) -> Option<&'static [&'static [AttrDef]]> {
    Some(match ty {
        "ramp" => &[RAMP, TEXTURE2D, COMMON],
        "file" => &[FILE, TEXTURE2D, COMMON],
        "checker" => &[CHECKER, TEXTURE2D, COMMON],
        "place2dTexture" => &[PLACE2D, COMMON],
        "place3dTexture" => &[PLACE3D, COMMON],
        "projection" => &[PROJECTION, TEXTURE2D, COMMON],
        "samplerInfo" => &[SAMPLER_INFO, COMMON],
        "surfaceLuminance" => &[SURFACE_LUMINANCE, COMMON],
        "blendColors" => &[BLEND_COLORS, COMMON],
        "condition" => &[CONDITION, COMMON],
        "reverse" => &[REVERSE, COMMON],
        "clamp" => &[CLAMP, COMMON],
        "setRange" => &[SET_RANGE, COMMON],
        "multiplyDivide" => &[MULTIPLY_DIVIDE, COMMON],
        "plusMinusAverage" => &[PLUS_MINUS_AVERAGE, COMMON],
        "luminance" => &[LUMINANCE, COMMON],
        "contrast" => &[CONTRAST, COMMON],
        "rgbToHsv" => &[RGB_TO_HSV, COMMON],
        "hsvToRgb" => &[HSV_TO_RGB, COMMON],
        "colorCorrect" => &[COLOR_CORRECT, COMMON],
        "layeredTexture" => &[LAYERED_TEXTURE, COMMON],
        "lambert" => &[LAMBERT, COMMON],
        "blinn" | "phong" | "phongE" => &[SPECULAR, LAMBERT, COMMON],
        "layeredShader" => &[LAYERED_SHADER, COMMON],
        "rampShader" => &[RAMP_SHADER, COMMON],
        "surfaceShader" => &[SURFACE_SHADER, COMMON],
        "standardSurface" => &[STANDARD_SURFACE, COMMON],
        "usdPreviewSurface" => &[USD_PREVIEW_SURFACE, COMMON],
        "shadingEngine" => &[SHADING_ENGINE, COMMON],
        "transform" => &[TRANSFORM, COMMON],
        "uvChooser" => &[UV_CHOOSER, COMMON],
        _ => return None,
    })
}

/// The definition of the attribute called `name` (long or short) on `ty`, and for a child the
/// index among its parent's children.
pub fn find(ty: &str, name: &str) -> Option<(&'static AttrDef, Option<usize>)> {
    let rows = || tables(ty).into_iter().flatten().flat_map(|t| t.iter());
    if let Some(d) = rows().find(|d| d.long == name || d.short == name) {
        return Some((rows().find(|r| r.long == d.long).unwrap_or(d), None));
    }
    rows().find_map(|d| {
        d.children
            .iter()
            .position(|&(l, s)| l == name || s == name)
            .map(|i| (d, Some(i)))
    })
}

/// The long name of `name` on `ty` (the name itself when unknown).
pub fn long_name(ty: &str, name: &str) -> String {
    match find(ty, name) {
        Some((d, None)) => d.long.to_string(),
        Some((d, Some(i))) => d.children[i].0.to_string(),
        None => name.to_string(),
    }
}

/// The key of a child of the attribute at `parent_key`: the child replaces an unindexed
/// parent, and follows an indexed one.
pub fn child_key(parent_key: &str, child: &str) -> String {
    if parent_key.ends_with(']') {
        return format!("{parent_key}.{child}");
    }
    match parent_key.rfind('.') {
        Some(k) => format!("{}.{child}", &parent_key[..k]),
        None => child.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_names_children_and_keys() {
        assert_eq!(long_name("ramp", "cel"), "colorEntryList");
        assert_eq!(long_name("ramp", "ecr"), "colorR");
        assert_eq!(long_name("place2dTexture", "r"), "rotateUV");
        assert_eq!(long_name("place2dTexture", "rev"), "repeatV");
        assert_eq!(long_name("ramp", "v"), "vCoord");
        assert_eq!(long_name("mystery", "xyz"), "xyz");
        assert_eq!(find("place2dTexture", "r").map(|d| d.0.short), Some("ro"));
        assert_eq!(
            child_key("colorEntryList[2].color", "colorR"),
            "colorEntryList[2].colorR"
        );
        assert_eq!(child_key("input3D[1]", "input3Dx"), "input3D[1].input3Dx");
        assert_eq!(child_key("uvCoord", "vCoord"), "vCoord");
    }
}
