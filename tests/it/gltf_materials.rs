//! glTF material inputs reaching graphs (normal maps, occlusion, emissive,
//! metallic-roughness), KHR_texture_transform, and camera clipping, each on a hand-made file
//! rendered through the CLI with values worked out by hand.

use crate::support::gltf_builder as builder;

use std::path::{Path, PathBuf};
use std::process::Command;

use builder::{png, Builder};

const BIN: &str = env!("CARGO_BIN_EXE_shadetree");

/// A quad over [-1, 1]^2 at height `z`, facing +Z, with glTF uv u = (x + 1) / 2,
/// v = (1 - y) / 2 (image top at +Y) and normals +Z. Returns the mesh JSON's primitive.
fn quad(b: &mut Builder, z: f32, material: usize) -> String {
    quad_with(b, z, material, None)
}

/// [`quad`] with a TANGENT attribute (the same tangent at every vertex).
fn quad_with(b: &mut Builder, z: f32, material: usize, tangent: Option<[f32; 4]>) -> String {
    let pos = b.floats(
        &[-1.0, -1.0, z, 1.0, -1.0, z, 1.0, 1.0, z, -1.0, 1.0, z],
        "VEC3",
    );
    let nrm = b.floats(&[0.0, 0.0, 1.0].repeat(4), "VEC3");
    let uv = b.floats(&[0.0, 1.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0], "VEC2");
    let idx = b.u16s(&[0, 1, 2, 0, 2, 3], "SCALAR");
    let tan = match tangent {
        Some(t) => format!(r#","TANGENT":{}"#, b.floats(&t.repeat(4), "VEC4")),
        None => String::new(),
    };
    format!(
        r#"{{"attributes":{{"POSITION":{pos},"NORMAL":{nrm},"TEXCOORD_0":{uv}{tan}}},"indices":{idx},"material":{material}}}"#
    )
}

/// An orthographic camera at (0, 0, 1) looking down -Z over [-1, 1]^2, and a white directional
/// light of intensity 1 shining down -Z (so N·L is the luminance).
const CAMERA_AND_LIGHT: &str = r#"
    "cameras":[{"type":"orthographic","orthographic":{"xmag":1,"ymag":1,"znear":0.01,"zfar":10}}],
    "extensionsUsed":["KHR_lights_punctual","KHR_texture_transform"],
    "extensions":{"KHR_lights_punctual":{"lights":[{"type":"directional","intensity":1}]}}"#;

/// A plane with `material` (JSON) and one texture (the PNG `image`), camera and light.
fn textured_plane(dir: &Path, name: &str, material: &str, image: &[u8]) -> PathBuf {
    plane_scene(dir, name, material, image, None, "[0,0,0,1]")
}

/// [`textured_plane`] with an optional TANGENT and the light node's rotation quaternion.
fn plane_scene(
    dir: &Path,
    name: &str,
    material: &str,
    image: &[u8],
    tangent: Option<[f32; 4]>,
    light_rotation: &str,
) -> PathBuf {
    let mut b = Builder::default();
    let prim = quad_with(&mut b, 0.0, 0, tangent);
    let view = b.image_view(image);
    let body = format!(
        r#""scene":0,"scenes":[{{"nodes":[0,1,2]}}],
        "nodes":[{{"mesh":0}},{{"camera":0,"translation":[0,0,1]}},
                 {{"rotation":{light_rotation},"extensions":{{"KHR_lights_punctual":{{"light":0}}}}}}],
        "meshes":[{{"primitives":[{prim}]}}],
        "materials":[{material}],
        "textures":[{{"source":0,"sampler":0}}],
        "samplers":[{{"wrapS":33071,"wrapT":33071}}],
        "images":[{{"bufferView":{view},"mimeType":"image/png"}}],
        {CAMERA_AND_LIGHT}"#
    );
    b.write(dir, name, &body)
}

/// Renders `scene` with `graph` (text) to an 8x8 EXR; returns the named float channel.
fn render(dir: &Path, scene: &Path, graph: &str, channel: &str) -> Vec<f32> {
    let g = dir.join("look.shade");
    std::fs::write(&g, graph).unwrap();
    let exr = dir.join("out.exr");
    let o = Command::new(BIN)
        .arg("render")
        .arg(scene)
        .arg("--graph")
        .arg(&g)
        .args([
            "--width", "8", "--height", "8", "--spp", "4", "--quiet", "--exr",
        ])
        .arg(&exr)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    crate::support::exr::channel_of(&exr, channel)
}

/// Pixel (x, y) of an 8-wide channel, row 0 at the top.
fn at(v: &[f32], x: usize, y: usize) -> f32 {
    v[y * 8 + x]
}

const MAPPED: &str = "shader look() {
    let lum = luminance(shadows: false)
    out color Ci = rgb(lum, lum, lum)
    out float lum = lum
    out vec3 mapped = materialNormal()
}";

const PLAIN: &str = "shader look() {
    let lum = luminance(shadows: false)
    out color Ci = rgb(lum, lum, lum)
    out float lum = lum
}";

/// A 4x1 normal texture: the left half tilted towards +u, (255, 128, 255) -> t = (1, 1/255,
/// 1), the right half flat, (128, 128, 255) -> t = (1/255, 1/255, 1).
fn normal_map() -> Vec<u8> {
    png(4, 1, |x, _| {
        if x < 2 {
            [255, 128, 255, 255]
        } else {
            [128, 128, 255, 255]
        }
    })
}

#[test]
fn luminance_follows_the_normal_map_when_the_graph_asks_for_it() {
    let dir = tempfile::tempdir().unwrap();
    let material = r#"{"normalTexture":{"index":0}}"#;
    let scene = textured_plane(dir.path(), "nm", material, &normal_map());
    let lum = render(dir.path(), &scene, MAPPED, "lum.Y");
    // MikkTSpace on this quad: T = +X, B = +Y (w = 1), N = +Z. Left half (pixels x = 1 with
    // the whole pixel filter on u < 0.375): n = normalize(1, 1/255, 1), N·L = n.z =
    // 1 / sqrt(2 + 1/255^2) = 0.707105. Right half (x = 6, u > 0.625): n = normalize(1/255,
    // 1/255, 1), n.z = 1 / sqrt(1 + 2/255^2) = 0.999985.
    let tilted = 1.0 / (2.0f32 + 1.0 / 65025.0).sqrt();
    let flat = 1.0 / (1.0f32 + 2.0 / 65025.0).sqrt();
    for y in 2..6 {
        assert!((at(&lum, 1, y) - tilted).abs() < 1e-4, "{}", at(&lum, 1, y));
        assert!((at(&lum, 6, y) - flat).abs() < 1e-4, "{}", at(&lum, 6, y));
    }
    // Without `materialNormal()` the same file shades with the vertex normal: N·L = 1.
    let lum = render(dir.path(), &scene, PLAIN, "lum.Y");
    for y in 2..6 {
        assert!((at(&lum, 1, y) - 1.0).abs() < 1e-5);
        assert!((at(&lum, 6, y) - 1.0).abs() < 1e-5);
    }
}

#[test]
fn the_normal_scale_and_the_files_tangents_are_used() {
    // scale 0 flattens the map: t = (0, 0, 1) everywhere -> N·L = 1.
    let dir = tempfile::tempdir().unwrap();
    let material = r#"{"normalTexture":{"index":0,"scale":0}}"#;
    let scene = textured_plane(dir.path(), "nm0", material, &normal_map());
    let lum = render(dir.path(), &scene, MAPPED, "lum.Y");
    assert!((at(&lum, 1, 3) - 1.0).abs() < 1e-5);

    // A light turned 45° about +Y shines along -(1, 0, 1)/sqrt 2, so L = (1, 0, 1)/sqrt 2
    // tells tangent directions apart. e = 1/255, the map's left half is t = (1, e, 1).
    let light = "[0,0.38268343,0,0.9238795]";
    let e = 1.0f32 / 255.0;
    let s2 = std::f32::consts::SQRT_2;
    let material = r#"{"normalTexture":{"index":0}}"#;
    // Generated (MikkTSpace) T = +X: n = (1, e, 1)/|.|, N·L = 2 / (sqrt 2 |n|).
    let generated = plane_scene(dir.path(), "gen", material, &normal_map(), None, light);
    let lum = render(dir.path(), &generated, MAPPED, "lum.Y");
    let want = 2.0 / (s2 * (2.0 + e * e).sqrt());
    assert!(
        (at(&lum, 1, 3) - want).abs() < 1e-4,
        "{} != {want}",
        at(&lum, 1, 3)
    );
    // The file's TANGENT (0, 1, 0, 1): T = +Y, B = N x T = -X, n = (-e, 1, 1)/|.|,
    // N·L = (1 - e) / (sqrt 2 |n|).
    let given = plane_scene(
        dir.path(),
        "given",
        material,
        &normal_map(),
        Some([0.0, 1.0, 0.0, 1.0]),
        light,
    );
    let lum = render(dir.path(), &given, MAPPED, "lum.Y");
    let want = (1.0 - e) / (s2 * (2.0 + e * e).sqrt());
    assert!(
        (at(&lum, 1, 3) - want).abs() < 1e-4,
        "{} != {want}",
        at(&lum, 1, 3)
    );
}

#[test]
fn texture_transform_reads_the_known_texel() {
    // A 4x4 base colour texture in quadrants (glTF rows top to bottom): red green / blue
    // white, clamped. The plane's glTF uv spans [0, 1]^2. Scale 0.25, rotate 90° (+u turns
    // to -v, +v to +u: counter-clockwise as the image is seen), offset (0.7, 0.95):
    // uv' = (0.7 + 0.25 v, 0.95 - 0.25 u), inside [0.7, 0.95]^2 — the white quadrant, past
    // the texel centres at 0.625 where bilinear blending with the other quadrants stops —
    // for every point of the plane. With the rotation the other way (the sign of the GLSL
    // listing in the extension's README), uv' = (0.7 - 0.25 v, 0.95 + 0.25 u) would read the
    // blue quadrant at the bottom of the picture.
    let dir = tempfile::tempdir().unwrap();
    let colours = [
        [255, 0, 0, 255],
        [0, 255, 0, 255],
        [0, 0, 255, 255],
        [255; 4],
    ];
    let image = png(4, 4, |x, y| colours[((y / 2) * 2 + x / 2) as usize]);
    let material = r#"{"pbrMetallicRoughness":{"baseColorTexture":{"index":0,
        "extensions":{"KHR_texture_transform":{"offset":[0.7,0.95],"rotation":1.5707964,
        "scale":[0.25,0.25]}}}}}"#;
    let scene = textured_plane(dir.path(), "tt", material, &image);
    let graph = "shader look() {\n out color Ci = baseColor()\n out float red = split(baseColor()).r\n out float green = split(baseColor()).g\n out float blue = split(baseColor()).b\n}";
    let red = render(dir.path(), &scene, graph, "red.Y");
    let blue = render(dir.path(), &scene, graph, "blue.Y");
    for (x, y) in [(1, 1), (6, 1), (1, 6), (6, 6)] {
        assert!(
            (at(&red, x, y) - 1.0).abs() < 1e-5,
            "red at {x},{y}: {}",
            at(&red, x, y)
        );
        assert!(
            (at(&blue, x, y) - 1.0).abs() < 1e-5,
            "blue at {x},{y}: {}",
            at(&blue, x, y)
        );
    }
    // Without the transform each corner of the picture shows its own quadrant: the top
    // left (u, v < 0.375 for the whole pixel filter) is pure red.
    let plain = textured_plane(
        dir.path(),
        "plain",
        r#"{"pbrMetallicRoughness":{"baseColorTexture":{"index":0}}}"#,
        &image,
    );
    let red = render(dir.path(), &plain, graph, "red.Y");
    let green = render(dir.path(), &plain, graph, "green.Y");
    assert!((at(&red, 1, 1) - 1.0).abs() < 1e-5 && at(&green, 1, 1).abs() < 1e-5);
    assert!(at(&red, 6, 1).abs() < 1e-5 && (at(&green, 6, 1) - 1.0).abs() < 1e-5);
}

#[test]
fn occlusion_emissive_and_metallic_roughness_reach_the_graph() {
    // One 1x1 texture used by every slot: (51, 102, 204) = (0.2, 0.4, 0.8) linear as data,
    // sRGB-decoded as emissive colour. occlusion = 1 + 0.5 (0.2 - 1) = 0.6; roughness =
    // 0.5 * 0.4 = 0.2; metallic = 1 * 0.8; emissive red = 2 * srgb_to_linear(0.2).
    let dir = tempfile::tempdir().unwrap();
    let image = png(1, 1, |_, _| [51, 102, 204, 255]);
    let material = r#"{"occlusionTexture":{"index":0,"strength":0.5},
        "emissiveTexture":{"index":0},"emissiveFactor":[2,1,1],
        "pbrMetallicRoughness":{"metallicRoughnessTexture":{"index":0},"roughnessFactor":0.5}}"#;
    let scene = textured_plane(dir.path(), "mat", material, &image);
    let graph = "shader look() {
        out color Ci = emissive()
        out float occ = materialOcclusion()
        out float metal = metallicRoughness().metallic
        out float rough = metallicRoughness().roughness
        out float glow = split(emissive()).r
    }";
    let srgb = |c: f32| ((c + 0.055) / 1.055).powf(2.4);
    for (channel, want) in [
        ("occ.Y", 0.6),
        ("metal.Y", 0.8),
        ("rough.Y", 0.2),
        ("glow.Y", 2.0 * srgb(0.2)),
    ] {
        let v = render(dir.path(), &scene, graph, channel);
        assert!(
            (at(&v, 4, 4) - want).abs() < 1e-5,
            "{channel}: {} != {want}",
            at(&v, 4, 4)
        );
    }
}

/// Two quads seen by a perspective camera at z = 2 looking down -Z: a red one at z = 1
/// (distance 1) and a green one at z = 0 (distance 2).
fn two_planes(dir: &Path, camera: &str) -> PathBuf {
    let mut b = Builder::default();
    let near = quad(&mut b, 1.0, 0);
    let far = quad(&mut b, 0.0, 1);
    let body = format!(
        r#""scene":0,"scenes":[{{"nodes":[0,1,2]}}],
        "nodes":[{{"mesh":0}},{{"mesh":1}},{{"camera":0,"translation":[0,0,2]}}],
        "meshes":[{{"primitives":[{near}]}},{{"primitives":[{far}]}}],
        "materials":[{{"pbrMetallicRoughness":{{"baseColorFactor":[1,0,0,1]}}}},
                     {{"pbrMetallicRoughness":{{"baseColorFactor":[0,1,0,1]}}}}],
        "cameras":[{camera}]"#
    );
    b.write(dir, "planes", &body)
}

const BASE: &str = "shader look() {
    out color Ci = baseColor()
    out float red = split(baseColor()).r
    out float green = split(baseColor()).g
}";

#[test]
fn geometry_nearer_than_znear_is_not_drawn() {
    let dir = tempfile::tempdir().unwrap();
    let cam = |near: f32, far: &str| {
        format!(r#"{{"type":"perspective","perspective":{{"yfov":0.5,"znear":{near}{far}}}}}"#)
    };
    // znear 0.5: the red quad at distance 1 is in front.
    let scene = two_planes(dir.path(), &cam(0.5, ""));
    assert_eq!(at(&render(dir.path(), &scene, BASE, "red.Y"), 4, 4), 1.0);
    // znear 1.5: the red quad is clipped away, the green one behind it shows.
    let scene = two_planes(dir.path(), &cam(1.5, ""));
    assert_eq!(at(&render(dir.path(), &scene, BASE, "red.Y"), 4, 4), 0.0);
    assert_eq!(at(&render(dir.path(), &scene, BASE, "green.Y"), 4, 4), 1.0);
    // zfar 1.5 (znear 0.5): the green quad at distance 2 is beyond the far plane.
    let scene = two_planes(dir.path(), &cam(0.5, r#","zfar":1.5"#));
    assert_eq!(at(&render(dir.path(), &scene, BASE, "green.Y"), 4, 4), 0.0);
    assert_eq!(at(&render(dir.path(), &scene, BASE, "red.Y"), 4, 4), 1.0);
    // The corner pixels see the planes at an angle: the clip distance is along the view axis,
    // not the ray, so the red quad (depth 1 everywhere) is clipped at znear 1.05 in every
    // pixel even where the ray to it is longer than 1.05.
    let scene = two_planes(dir.path(), &cam(1.05, ""));
    let red = render(dir.path(), &scene, BASE, "red.Y");
    assert!(red.iter().all(|&r| r == 0.0), "{red:?}");
}

#[test]
fn orthographic_cameras_clip_too() {
    let dir = tempfile::tempdir().unwrap();
    let scene = two_planes(
        dir.path(),
        r#"{"type":"orthographic","orthographic":{"xmag":0.5,"ymag":0.5,"znear":1.5,"zfar":3}}"#,
    );
    assert_eq!(at(&render(dir.path(), &scene, BASE, "red.Y"), 4, 4), 0.0);
    assert_eq!(at(&render(dir.path(), &scene, BASE, "green.Y"), 4, 4), 1.0);
}
