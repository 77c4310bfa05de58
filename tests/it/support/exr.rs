//! Reading back the EXRs the CLI writes.

use std::path::Path;

pub use exr::prelude::FlatImage;

/// Every layer of the EXR at `path`.
pub fn read(path: &Path) -> FlatImage {
    exr::prelude::read_all_flat_layers_from_file(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Channel `name` (`R`, `sunlight.Y`, `objectid.id`) of the first layer, in pixel order.
pub fn channel(img: &FlatImage, name: &str) -> Vec<f32> {
    img.layer_data[0]
        .channel_data
        .list
        .iter()
        .find(|c| c.name.to_string() == name)
        .unwrap_or_else(|| panic!("no channel {name}"))
        .sample_data
        .values_as_f32()
        .collect()
}

/// Channel `name` of the EXR at `path`.
pub fn channel_of(path: &Path, name: &str) -> Vec<f32> {
    channel(&read(path), name)
}
