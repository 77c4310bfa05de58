//! The flower as a binary glTF 2.0 file: the bud as the base mesh, the half-open and open
//! flowers as morph targets (positions and normals), and one animation that blooms it.
//! `TEXCOORD_0` is the petal layout the edge term reads, `TEXCOORD_1` the veins and throat
//! (see the parent module). The document is built with the `gltf` crate's typed JSON.
//!
//! The bloom animation is a CUBICSPLINE channel on the petal node's weights whose keys and
//! tangents are the exact values and time derivatives of [`super::bloom_weights`] of
//! [`super::bloom_at`], so any glTF viewer plays the same smooth opening.

use super::{bloom_at, bloom_rate, bloom_weights, bloom_weights_slope, heart, petals};
use super::{FlowerSpec, Surface};
use glam::{Vec2, Vec3};
use gltf::json::{self, validation::Checked::Valid, Index};
use json::accessor::{ComponentType, GenericComponentType, Type};
use json::buffer::Target;
use json::mesh::{MorphTarget, Semantic};
use std::collections::BTreeMap;

/// Keys of the bloom animation (evenly spaced over the bloom).
const KEYS: usize = 13;

/// The binary chunk and the typed glTF document whose views and accessors point into it.
#[derive(Default)]
struct Builder {
    bin: Vec<u8>,
    root: json::Root,
}

impl Builder {
    /// Appends `bytes` as a buffer view (4-byte aligned); returns the view.
    fn view(&mut self, bytes: &[u8], target: Option<Target>) -> Index<json::buffer::View> {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        let view = json::buffer::View {
            buffer: Index::new(0),
            byte_length: bytes.len().into(),
            byte_offset: Some(self.bin.len().into()),
            byte_stride: None,
            name: None,
            target: target.map(Valid),
            extensions: None,
            extras: None,
        };
        self.bin.extend_from_slice(bytes);
        self.root.push(view)
    }

    /// An accessor of `count` elements of `ty` over `view`; `bounds` its min and max.
    fn accessor(
        &mut self,
        view: Index<json::buffer::View>,
        ctype: ComponentType,
        count: usize,
        ty: Type,
        bounds: Option<(Vec<f32>, Vec<f32>)>,
    ) -> Index<json::Accessor> {
        let (min, max) = match bounds {
            Some((lo, hi)) => (Some(lo.into()), Some(hi.into())),
            None => (None, None),
        };
        self.root.push(json::Accessor {
            buffer_view: Some(view),
            byte_offset: None,
            count: count.into(),
            component_type: Valid(GenericComponentType(ctype)),
            extensions: None,
            extras: None,
            type_: Valid(ty),
            min,
            max,
            name: None,
            normalized: false,
            sparse: None,
        })
    }

    /// VEC3 floats with the min/max glTF requires for positions.
    fn vec3(&mut self, v: &[Vec3], bounds: bool) -> Index<json::Accessor> {
        let bytes: Vec<u8> = v
            .iter()
            .flat_map(|p| p.to_array())
            .flat_map(f32::to_le_bytes)
            .collect();
        let view = self.view(&bytes, Some(Target::ArrayBuffer));
        let bounds = bounds.then(|| {
            let lo = v.iter().copied().fold(Vec3::splat(f32::MAX), Vec3::min);
            let hi = v.iter().copied().fold(Vec3::splat(f32::MIN), Vec3::max);
            (lo.to_array().to_vec(), hi.to_array().to_vec())
        });
        self.accessor(view, ComponentType::F32, v.len(), Type::Vec3, bounds)
    }

    fn vec2(&mut self, v: &[Vec2]) -> Index<json::Accessor> {
        let bytes: Vec<u8> = v
            .iter()
            .flat_map(|p| p.to_array())
            .flat_map(f32::to_le_bytes)
            .collect();
        let view = self.view(&bytes, Some(Target::ArrayBuffer));
        self.accessor(view, ComponentType::F32, v.len(), Type::Vec2, None)
    }

    fn scalars(&mut self, v: &[f32], bounds: bool) -> Index<json::Accessor> {
        let bytes: Vec<u8> = v.iter().flat_map(|x| x.to_le_bytes()).collect();
        let view = self.view(&bytes, None);
        let bounds = bounds.then(|| {
            let lo = v.iter().copied().fold(f32::MAX, f32::min);
            let hi = v.iter().copied().fold(f32::MIN, f32::max);
            (vec![lo], vec![hi])
        });
        self.accessor(view, ComponentType::F32, v.len(), Type::Scalar, bounds)
    }

    fn indices(&mut self, tris: &[[u32; 3]]) -> Index<json::Accessor> {
        let bytes: Vec<u8> = tris
            .iter()
            .flatten()
            .flat_map(|i| i.to_le_bytes())
            .collect();
        let view = self.view(&bytes, Some(Target::ElementArrayBuffer));
        self.accessor(view, ComponentType::U32, tris.len() * 3, Type::Scalar, None)
    }

    /// A primitive's attributes (uvs flipped to glTF's top-left origin) and indices.
    fn primitive(&mut self, s: &Surface, material: u32) -> json::mesh::Primitive {
        let flip =
            |uvs: &[Vec2]| -> Vec<Vec2> { uvs.iter().map(|t| Vec2::new(t.x, 1.0 - t.y)).collect() };
        let mut attributes = BTreeMap::new();
        attributes.insert(Valid(Semantic::Positions), self.vec3(&s.positions, true));
        attributes.insert(Valid(Semantic::Normals), self.vec3(&s.normals, false));
        attributes.insert(Valid(Semantic::TexCoords(0)), self.vec2(&flip(&s.uvs)));
        attributes.insert(Valid(Semantic::TexCoords(1)), self.vec2(&flip(&s.uv1)));
        json::mesh::Primitive {
            attributes,
            extensions: None,
            extras: None,
            indices: Some(self.indices(&s.triangles)),
            material: Some(Index::new(material)),
            mode: Valid(json::mesh::Mode::Triangles),
            targets: None,
        }
    }

    /// A morph target: position and normal differences from `base`.
    fn target(&mut self, base: &Surface, shape: &Surface) -> MorphTarget {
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
        MorphTarget {
            positions: Some(self.vec3(&dp, true)),
            normals: Some(self.vec3(&dn, false)),
            tangents: None,
        }
    }
}

/// A matte material of `rgb` (the renderer shades it with the recipe's graph; viewers show
/// the colour).
fn material(name: &str, rgb: [f32; 3], double_sided: bool) -> json::Material {
    json::Material {
        name: Some(name.into()),
        double_sided,
        pbr_metallic_roughness: json::material::PbrMetallicRoughness {
            base_color_factor: json::material::PbrBaseColorFactor([rgb[0], rgb[1], rgb[2], 1.0]),
            metallic_factor: json::material::StrengthFactor(0.0),
            ..Default::default()
        },
        ..Default::default()
    }
}

fn node(name: &str, mesh: u32) -> json::Node {
    json::Node {
        name: Some(name.into()),
        mesh: Some(Index::new(mesh)),
        ..Default::default()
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
    petal.targets = Some(vec![b.target(&bud, &half), b.target(&bud, &open)]);
    let centre = b.primitive(&heart(spec), 1);
    let (times, values) = bloom_keys(spec);
    let input = b.scalars(&times, true);
    let output = b.scalars(&values, false);
    let names =
        serde_json::value::RawValue::from_string(r#"{"targetNames":["half-open","open"]}"#.into())
            .expect("a literal JSON object");
    let bin_len = b.bin.len();
    let root = &mut b.root;
    root.asset.generator = Some("shadetree gen flower".into());
    root.push(json::Mesh {
        name: Some("petals".into()),
        primitives: vec![petal],
        weights: Some(vec![0.0, 0.0]),
        extras: Some(names),
        extensions: None,
    });
    root.push(json::Mesh {
        name: Some("heart".into()),
        primitives: vec![centre],
        weights: None,
        extras: None,
        extensions: None,
    });
    let petals_node = root.push(node("petals", 0));
    let heart_node = root.push(node("heart", 1));
    let scene = root.push(json::Scene {
        name: None,
        nodes: vec![petals_node, heart_node],
        extensions: None,
        extras: None,
    });
    root.scene = Some(scene);
    root.push(material("petal", [0.8, 0.2, 0.15], true));
    root.push(material("heart", [0.9, 0.75, 0.2], false));
    root.push(json::Animation {
        name: Some("bloom".into()),
        samplers: vec![json::animation::Sampler {
            input,
            output,
            interpolation: Valid(json::animation::Interpolation::CubicSpline),
            extensions: None,
            extras: None,
        }],
        channels: vec![json::animation::Channel {
            sampler: Index::new(0),
            target: json::animation::Target {
                node: petals_node,
                path: Valid(json::animation::Property::MorphTargetWeights),
                extensions: None,
                extras: None,
            },
            extensions: None,
            extras: None,
        }],
        extensions: None,
        extras: None,
    });
    root.push(json::Buffer {
        byte_length: bin_len.into(),
        name: None,
        uri: None,
        extensions: None,
        extras: None,
    });
    container(&b.root, b.bin)
}

/// The GLB container: header, JSON chunk padded with spaces, BIN chunk padded with zeros.
///
/// The JSON goes through a `serde_json::Value`, whose objects are sorted by key, so the
/// chunk's layout does not follow the field order of the `gltf` crate's structs.
fn container(doc: &json::Root, mut bin: Vec<u8>) -> Vec<u8> {
    let value = doc.to_value().expect("a glTF root always serialises");
    let mut text = serde_json::to_vec(&value).expect("a JSON value always serialises");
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
