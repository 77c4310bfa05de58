//! A tiny glTF writer for tests: accessors over one `.bin` buffer, the JSON assembled by the
//! test around them (`scenes`, `nodes`, `meshes`, ... given as JSON text).

#![allow(dead_code)]

use std::path::{Path, PathBuf};

/// Accumulates buffer data and the accessor and buffer-view JSON that describe it.
#[derive(Default)]
pub struct Builder {
    bin: Vec<u8>,
    views: Vec<String>,
    accessors: Vec<String>,
}

impl Builder {
    fn view(&mut self, bytes: &[u8]) -> usize {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        let offset = self.bin.len();
        self.bin.extend_from_slice(bytes);
        self.views.push(format!(
            r#"{{"buffer":0,"byteOffset":{offset},"byteLength":{}}}"#,
            bytes.len()
        ));
        self.views.len() - 1
    }

    fn accessor(
        &mut self,
        view: usize,
        component: u32,
        count: usize,
        ty: &str,
        extra: &str,
    ) -> usize {
        self.accessors.push(format!(
            r#"{{"bufferView":{view},"componentType":{component},"count":{count},"type":"{ty}"{extra}}}"#
        ));
        self.accessors.len() - 1
    }

    /// Float data, `width` floats per element of type `ty` (SCALAR, VEC2, VEC3, VEC4, MAT4).
    pub fn floats(&mut self, data: &[f32], ty: &str) -> usize {
        let width = match ty {
            "SCALAR" => 1,
            "VEC2" => 2,
            "VEC3" => 3,
            "VEC4" => 4,
            "MAT4" => 16,
            _ => panic!("type {ty}"),
        };
        let bytes: Vec<u8> = data.iter().flat_map(|x| x.to_le_bytes()).collect();
        let view = self.view(&bytes);
        let extra = if ty == "VEC3" {
            // POSITION needs min/max; harmless elsewhere.
            let lo: Vec<String> = (0..3)
                .map(|k| {
                    fmt(data
                        .iter()
                        .skip(k)
                        .step_by(3)
                        .copied()
                        .fold(f32::INFINITY, f32::min))
                })
                .collect();
            let hi: Vec<String> = (0..3)
                .map(|k| {
                    fmt(data
                        .iter()
                        .skip(k)
                        .step_by(3)
                        .copied()
                        .fold(f32::NEG_INFINITY, f32::max))
                })
                .collect();
            format!(r#","min":[{}],"max":[{}]"#, lo.join(","), hi.join(","))
        } else {
            String::new()
        };
        self.accessor(view, 5126, data.len() / width, ty, &extra)
    }

    /// Unsigned 16-bit data (indices: SCALAR; joints: VEC4).
    pub fn u16s(&mut self, data: &[u16], ty: &str) -> usize {
        let width = if ty == "VEC4" { 4 } else { 1 };
        let bytes: Vec<u8> = data.iter().flat_map(|x| x.to_le_bytes()).collect();
        let view = self.view(&bytes);
        self.accessor(view, 5123, data.len() / width, ty, "")
    }

    /// An image stored in the buffer (for `"images":[{"bufferView":N,"mimeType":...}]`);
    /// returns the buffer view index.
    pub fn image_view(&mut self, bytes: &[u8]) -> usize {
        self.view(bytes)
    }

    /// Writes `name.gltf` and `name.bin` into `dir`; `body` is the rest of the root object
    /// (`"scenes":..., "nodes":..., ...`, without a leading comma).
    pub fn write(&self, dir: &Path, name: &str, body: &str) -> PathBuf {
        std::fs::write(dir.join(format!("{name}.bin")), &self.bin).unwrap();
        let json = format!(
            r#"{{"asset":{{"version":"2.0"}},{body},
            "buffers":[{{"uri":"{name}.bin","byteLength":{}}}],
            "bufferViews":[{}],"accessors":[{}]}}"#,
            self.bin.len(),
            self.views.join(","),
            self.accessors.join(",")
        );
        let path = dir.join(format!("{name}.gltf"));
        std::fs::write(&path, json).unwrap();
        path
    }
}

fn fmt(x: f32) -> String {
    format!("{x:?}")
}

/// An encoded PNG of `w x h` RGBA pixels from `f(x, y)` (row 0 at the top).
pub fn png(w: u32, h: u32, f: impl Fn(u32, u32) -> [u8; 4]) -> Vec<u8> {
    let img = image::RgbaImage::from_fn(w, h, |x, y| image::Rgba(f(x, y)));
    let mut out = Vec::new();
    img.write_to(&mut std::io::Cursor::new(&mut out), image::ImageFormat::Png)
        .unwrap();
    out
}
