//! The flower as a binary glTF 2.0 file: the bud as the base mesh, the half-open and open
//! flowers as morph targets (positions and normals), and one animation that blooms it.
//!
//! The bloom animation is a CUBICSPLINE channel on the petal node's weights whose keys and
//! tangents are the exact values and time derivatives of [`super::bloom_weights`] of
//! [`super::bloom_at`], so any glTF viewer plays the same smooth opening.

use super::{bloom_at, bloom_rate, bloom_weights, bloom_weights_slope, heart, petals};
use super::{FlowerSpec, Surface};
use glam::{Vec2, Vec3};
use serde_json::{json, Value};

/// Keys of the bloom animation (evenly spaced over the bloom).
const KEYS: usize = 13;

const FLOAT: u32 = 5126;
const UINT: u32 = 5125;
const ARRAY_BUFFER: u32 = 34962;
const ELEMENT_ARRAY_BUFFER: u32 = 34963;

/// The binary chunk and the JSON views and accessors into it.
#[derive(Default)]
struct Builder {
    bin: Vec<u8>,
    views: Vec<Value>,
    accessors: Vec<Value>,
}

impl Builder {
    /// Appends `bytes` as a buffer view (4-byte aligned); returns the view index.
    fn view(&mut self, bytes: &[u8], target: Option<u32>) -> usize {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        let mut v = json!({ "buffer": 0, "byteOffset": self.bin.len(), "byteLength": bytes.len() });
        if let Some(t) = target {
            v["target"] = json!(t);
        }
        self.bin.extend_from_slice(bytes);
        self.views.push(v);
        self.views.len() - 1
    }

    fn accessor(&mut self, view: usize, ctype: u32, count: usize, ty: &str) -> usize {
        self.accessors.push(json!({
            "bufferView": view, "componentType": ctype, "count": count, "type": ty
        }));
        self.accessors.len() - 1
    }

    /// VEC3 floats with the min/max glTF requires for positions.
    fn vec3(&mut self, v: &[Vec3], bounds: bool) -> usize {
        let bytes: Vec<u8> = v
            .iter()
            .flat_map(|p| p.to_array())
            .flat_map(f32::to_le_bytes)
            .collect();
        let view = self.view(&bytes, Some(ARRAY_BUFFER));
        let a = self.accessor(view, FLOAT, v.len(), "VEC3");
        if bounds {
            let lo = v.iter().copied().fold(Vec3::splat(f32::MAX), Vec3::min);
            let hi = v.iter().copied().fold(Vec3::splat(f32::MIN), Vec3::max);
            self.accessors[a]["min"] = json!(lo.to_array());
            self.accessors[a]["max"] = json!(hi.to_array());
        }
        a
    }

    fn vec2(&mut self, v: &[Vec2]) -> usize {
        let bytes: Vec<u8> = v
            .iter()
            .flat_map(|p| p.to_array())
            .flat_map(f32::to_le_bytes)
            .collect();
        let view = self.view(&bytes, Some(ARRAY_BUFFER));
        self.accessor(view, FLOAT, v.len(), "VEC2")
    }

    fn scalars(&mut self, v: &[f32], bounds: bool) -> usize {
        let bytes: Vec<u8> = v.iter().flat_map(|x| x.to_le_bytes()).collect();
        let view = self.view(&bytes, None);
        let a = self.accessor(view, FLOAT, v.len(), "SCALAR");
        if bounds {
            let lo = v.iter().copied().fold(f32::MAX, f32::min);
            let hi = v.iter().copied().fold(f32::MIN, f32::max);
            self.accessors[a]["min"] = json!([lo]);
            self.accessors[a]["max"] = json!([hi]);
        }
        a
    }

    fn indices(&mut self, tris: &[[u32; 3]]) -> usize {
        let bytes: Vec<u8> = tris
            .iter()
            .flatten()
            .flat_map(|i| i.to_le_bytes())
            .collect();
        let view = self.view(&bytes, Some(ELEMENT_ARRAY_BUFFER));
        self.accessor(view, UINT, tris.len() * 3, "SCALAR")
    }

    /// A primitive's attributes (uvs flipped to glTF's top-left origin) and indices.
    fn primitive(&mut self, s: &Surface, material: usize) -> Value {
        let uv: Vec<Vec2> = s.uvs.iter().map(|t| Vec2::new(t.x, 1.0 - t.y)).collect();
        json!({
            "attributes": {
                "POSITION": self.vec3(&s.positions, true),
                "NORMAL": self.vec3(&s.normals, false),
                "TEXCOORD_0": self.vec2(&uv),
            },
            "indices": self.indices(&s.triangles),
            "material": material,
        })
    }

    /// A morph target: position and normal differences from `base`.
    fn target(&mut self, base: &Surface, shape: &Surface) -> Value {
        let dp: Vec<Vec3> = shape
            .positions
            .iter()
            .zip(&base.positions)
            .map(|(a, b)| *a - *b)
            .collect();
        let dn: Vec<Vec3> = shape
            .normals
            .iter()
            .zip(&base.normals)
            .map(|(a, b)| *a - *b)
            .collect();
        json!({ "POSITION": self.vec3(&dp, true), "NORMAL": self.vec3(&dn, false) })
    }
}

/// Key times and CUBICSPLINE values (in-tangent, value, out-tangent per key, two weights
/// each) of the bloom.
pub fn bloom_keys(spec: &FlowerSpec) -> (Vec<f32>, Vec<f32>) {
    let times: Vec<f32> = (0..KEYS)
        .map(|k| spec.seconds() * k as f32 / (KEYS - 1) as f32)
        .collect();
    let mut values = Vec::with_capacity(KEYS * 6);
    for &t in &times {
        let b = bloom_at(spec, t);
        let rate = bloom_rate(spec, t);
        let slope = bloom_weights_slope(b).map(|s| s * rate);
        values.extend(slope);
        values.extend(bloom_weights(b));
        values.extend(slope);
    }
    (times, values)
}

/// The whole file.
pub fn write(spec: &FlowerSpec) -> Vec<u8> {
    let bud = petals(spec, 0.0);
    let half = petals(spec, 0.5);
    let open = petals(spec, 1.0);
    let mut b = Builder::default();
    let mut petal = b.primitive(&bud, 0);
    petal["targets"] = json!([b.target(&bud, &half), b.target(&bud, &open)]);
    let centre = b.primitive(&heart(spec), 1);
    let (times, values) = bloom_keys(spec);
    let input = b.scalars(&times, true);
    let output = b.scalars(&values, false);
    let doc = json!({
        "asset": { "version": "2.0", "generator": "shadetree gen flower" },
        "scene": 0,
        "scenes": [{ "nodes": [0, 1] }],
        "nodes": [
            { "name": "petals", "mesh": 0 },
            { "name": "heart", "mesh": 1 },
        ],
        "meshes": [
            { "name": "petals", "primitives": [petal], "weights": [0.0, 0.0],
              "extras": { "targetNames": ["half-open", "open"] } },
            { "name": "heart", "primitives": [centre] },
        ],
        "materials": [
            { "name": "petal", "doubleSided": true,
              "pbrMetallicRoughness": { "baseColorFactor": [0.8, 0.2, 0.15, 1.0], "metallicFactor": 0.0 } },
            { "name": "heart", "pbrMetallicRoughness": { "baseColorFactor": [0.9, 0.75, 0.2, 1.0], "metallicFactor": 0.0 } },
        ],
        "animations": [{
            "name": "bloom",
            "samplers": [{ "input": input, "output": output, "interpolation": "CUBICSPLINE" }],
            "channels": [{ "sampler": 0, "target": { "node": 0, "path": "weights" } }],
        }],
        "buffers": [{ "byteLength": b.bin.len() }],
        "bufferViews": b.views,
        "accessors": b.accessors,
    });
    container(&doc, b.bin)
}

/// The GLB container: header, JSON chunk padded with spaces, BIN chunk padded with zeros.
fn container(doc: &Value, mut bin: Vec<u8>) -> Vec<u8> {
    let mut text = serde_json::to_vec(doc).expect("a JSON value always serialises");
    while !text.len().is_multiple_of(4) {
        text.push(b' ');
    }
    while !bin.len().is_multiple_of(4) {
        bin.push(0);
    }
    let total = 12 + 8 + text.len() + 8 + bin.len();
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(text.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&text);
    out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(&bin);
    out
}
