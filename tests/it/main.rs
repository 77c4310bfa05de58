//! The integration tests, one binary: each former `tests/NAME.rs` is the module `NAME`, and
//! `support` holds what several of them share. One binary links the crate and its
//! dependencies once instead of once per file, which was most of a fresh `cargo test`.
//! Run one module with `cargo test --test it NAME::`.
//!
//! The fuzz corpus replay stays its own binary (`tests/fuzz_replay.rs`): it installs a
//! process-wide budget, read policy and (when mutating) panic hook.

mod support;

mod charcoal_textures;
mod check_corpus;
mod cli_commands;
mod cli_eval;
mod cli_graph_json;
mod cli_newcomer;
mod cli_readme;
mod composite;
mod crosshatch_textures;
mod drawing;
mod editors;
mod examples_gif;
mod examples_render;
mod farm;
mod flower_cli;
mod fmt_cli;
mod gallery_cli;
mod gen_sunset;
mod gltf_materials;
mod gltf_validator;
mod harbour;
mod harbour_motion;
mod hostile;
mod hostile_graphs;
mod import_maya;
mod import_maya_scene;
mod io_assets_textures;
mod lsp;
mod outline_gate;
mod preview_browser;
mod preview_cli;
mod projector;
mod render_cli;
mod render_golden;
mod reshade;
mod rig;
mod scene_assets;
mod scene_gltf;
mod scene_obj;
mod scene_procedural;
mod scene_recipe_animation;
mod skinning;
mod strokes;
mod style_antialiasing;
mod style_golden;
mod style_tone_reproduction;
mod synth_filter;
mod synth_tones;
mod terminator;
mod tidy;
mod video;
