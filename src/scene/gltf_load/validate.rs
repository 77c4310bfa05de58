//! Checks the `gltf` crate does not make but relies on (it panics or slices out of range
//! without them), run before the crate's own validation and before any data is read.

use gltf::json;

/// References the crate dereferences without checking: primitive attribute accessors (its
/// validation hook indexes `accessors[POSITION]` directly) and node light references
/// (`Node::light` unwraps the root light list). `Err((location, problem))`.
pub(super) fn check_json_references(root: &json::Root) -> Result<(), (String, String)> {
    let accessors = root.accessors.len();
    for (m, mesh) in root.meshes.iter().enumerate() {
        for (p, prim) in mesh.primitives.iter().enumerate() {
            let here = || format!("mesh {m} primitive {p}");
            for (semantic, index) in &prim.attributes {
                if index.value() >= accessors {
                    let name = match semantic {
                        json::validation::Checked::Valid(s) => s.to_string(),
                        json::validation::Checked::Invalid => "<invalid>".to_string(),
                    };
                    return Err((
                        here(),
                        format!(
                            "attribute {name} refers to accessor {} but the file has {accessors}",
                            index.value()
                        ),
                    ));
                }
            }
            let targets = prim.targets.iter().flatten();
            for (t, target) in targets.enumerate() {
                for index in [&target.positions, &target.normals, &target.tangents]
                    .into_iter()
                    .flatten()
                {
                    if index.value() >= accessors {
                        return Err((
                            here(),
                            format!(
                                "morph target {t} refers to accessor {} but the file has {accessors}",
                                index.value()
                            ),
                        ));
                    }
                }
            }
        }
    }
    let lights = root
        .extensions
        .as_ref()
        .and_then(|e| e.khr_lights_punctual.as_ref())
        .map(|l| l.lights.len());
    for (n, node) in root.nodes.iter().enumerate() {
        let light = node
            .extensions
            .as_ref()
            .and_then(|e| e.khr_lights_punctual.as_ref());
        if let Some(light) = light {
            match lights {
                None => {
                    return Err((
                        format!("node {n}"),
                        "refers to a KHR_lights_punctual light but the file defines no lights"
                            .into(),
                    ))
                }
                Some(count) if light.light.value() >= count => {
                    return Err((
                        format!("node {n}"),
                        format!(
                            "refers to light {} but the file has {count}",
                            light.light.value()
                        ),
                    ))
                }
                Some(_) => {}
            }
        }
    }
    Ok(())
}

/// Every buffer view lies inside its buffer's data, and every accessor (dense part and sparse
/// index/value arrays) inside its views. The crate's readers slice without these checks.
pub(super) fn check_accessors(
    doc: &gltf::Document,
    buffers: &[Vec<u8>],
) -> Result<(), (String, String)> {
    for view in doc.views() {
        let len = buffers[view.buffer().index()].len();
        let end = view.offset().checked_add(view.length());
        if end.is_none_or(|e| e > len) {
            return Err((
                format!("bufferView {}", view.index()),
                format!(
                    "bytes {}..{} lie outside buffer {} ({len} bytes)",
                    view.offset(),
                    view.offset().saturating_add(view.length()),
                    view.buffer().index()
                ),
            ));
        }
        if let Some(stride) = view.stride() {
            if !(4..=252).contains(&stride) || stride % 4 != 0 {
                return Err((
                    format!("bufferView {}", view.index()),
                    format!("byteStride {stride} is not a multiple of 4 in 4..=252"),
                ));
            }
        }
    }
    for acc in doc.accessors() {
        let here = || format!("accessor {}", acc.index());
        let elem = acc.size();
        let count = acc.count();
        if let Some(view) = acc.view() {
            let stride = view.stride().unwrap_or(elem);
            if stride < elem {
                return Err((
                    here(),
                    format!("byteStride {stride} is smaller than the element size {elem}"),
                ));
            }
            let need = count
                .checked_sub(1)
                .map(|c| acc.offset() + c * stride + elem)
                .unwrap_or(0);
            if need > view.length() {
                return Err((
                    here(),
                    format!(
                        "{count} elements need {need} bytes but bufferView {} has {}",
                        view.index(),
                        view.length()
                    ),
                ));
            }
        }
        if let Some(sparse) = acc.sparse() {
            let n = sparse.count();
            if n > count {
                return Err((
                    here(),
                    format!("sparse count {n} exceeds the accessor count {count}"),
                ));
            }
            let indices = sparse.indices();
            let index_size = match indices.index_type() {
                gltf::accessor::sparse::IndexType::U8 => 1,
                gltf::accessor::sparse::IndexType::U16 => 2,
                gltf::accessor::sparse::IndexType::U32 => 4,
            };
            let iv = indices.view();
            if indices.offset() + n * index_size > iv.length() {
                return Err((here(), "sparse indices run past their bufferView".into()));
            }
            let values = sparse.values();
            if values.offset() + n * elem > values.view().length() {
                return Err((here(), "sparse values run past their bufferView".into()));
            }
            // Sparse indices must be strictly increasing and inside the accessor.
            let data = &buffers[iv.buffer().index()][iv.offset() + indices.offset()..];
            let mut previous: Option<usize> = None;
            for k in 0..n {
                let b = &data[k * index_size..(k + 1) * index_size];
                let i = match index_size {
                    1 => b[0] as usize,
                    2 => u16::from_le_bytes([b[0], b[1]]) as usize,
                    _ => u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as usize,
                };
                if i >= count || previous.is_some_and(|p| i <= p) {
                    return Err((
                        here(),
                        format!("sparse index {i} (entry {k}) is out of order or >= {count}"),
                    ));
                }
                previous = Some(i);
            }
        }
    }
    Ok(())
}
