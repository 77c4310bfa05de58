//! `shadetree graph FILE --format dot|json`

use super::input::load;
use super::GraphArgs;
use crate::graph::{to_dot, to_json};
use std::path::Path;

pub fn run(path: &Path, as_json: bool, args: &GraphArgs) -> u8 {
    let mut loaded = match load(path, args) {
        Ok(l) => l,
        Err(e) => return e.exit(),
    };
    // `--set` changes the exported defaults, so a tweaked look can be saved as a new preset.
    for (name, v) in &loaded.options.params {
        if let Some(i) = loaded.graph.param(name) {
            if let Some(v) = v.coerce(loaded.graph.params[i].ty) {
                loaded.graph.params[i].default = v;
            }
        }
    }
    if as_json {
        print!("{}", to_json(&loaded.graph));
    } else {
        print!("{}", to_dot(&loaded.graph));
    }
    0
}
