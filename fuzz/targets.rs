//! The fuzz targets' bodies, shared by the cargo-fuzz binaries (`fuzz/fuzz_targets/*.rs`) and
//! the stable corpus replay in `tests/fuzz_replay.rs`. Each takes arbitrary bytes and must
//! return without panicking, whatever they hold; errors are fine.

#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use shadetree::budget::{self, Limits};
use shadetree::graph::{self, CompileOptions, Library, Preset};
use shadetree::lang::ast::Item;
use shadetree::lang::{self, FileId, Sources};
use shadetree::types::Type;

/// A fuzz target: its name and the function that feeds it one input.
pub type Target = (&'static str, fn(&[u8]));

/// Every target by name, for the replay driver.
pub const TARGETS: &[Target] = &[
    ("shade", shade),
    ("preset", preset),
    ("json", json),
    ("recipe", recipe),
    ("gltf", gltf),
    ("manifest", manifest),
    ("lsp_frames", lsp_frames),
    ("preview_http", preview_http),
    ("maya", maya),
];

/// Small limits so one input cannot take seconds or gigabytes (a real job would be refused
/// the same way, only at larger sizes), and a scratch folder for targets that need a file.
fn setup() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        budget::install(Limits {
            frame_pixels: 64 * 64,
            spp: 16,
            light_samples: 16,
            frames: 4,
            threads: 4,
            triangles: 20_000,
            texture_pixels: 256 * 256,
            file_bytes: 1 << 20,
            filter_work: 1 << 24,
        });
        let dir = std::env::temp_dir().join(format!("shadetree-fuzz-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("scratch folder");
        shadetree::io::install(shadetree::io::Policy::within([dir.clone()]));
        dir
    })
}

/// Writes `data` to a scratch file of this thread named `name`.
fn scratch(name: &str, data: &[u8]) -> PathBuf {
    let dir = setup();
    let p = dir.join(format!("{:?}-{name}", std::thread::current().id()).replace(['(', ')'], ""));
    std::fs::write(&p, data).expect("scratch file");
    p
}

/// `.shade` front end: parse, check, build every shader, compile it, render every diagnostic.
pub fn shade(data: &[u8]) {
    setup();
    let text = String::from_utf8_lossy(data).into_owned();
    // Any text is a tree: its broken items lie within it, in order.
    let (module, _) = shadetree::lang::parse(FileId(0), &text);
    let mut end = 0;
    for item in &module.items {
        if let Item::Error(e) = item {
            assert!(end <= e.span.start && e.span.start <= e.span.end);
            assert!(e.span.end as usize <= text.len());
            end = e.span.end;
        }
    }
    let mut lib = Library::default();
    let path = PathBuf::from("fuzz.shade");
    lib.sources.add(path.clone(), text);
    let (file, mut diags) = lib.load(&path);
    if let Some(file) = file {
        diags.extend(lib.validate(file));
        let names: Vec<String> = lib.shaders(file).map(|s| s.name.name.clone()).collect();
        for name in names.iter().take(8) {
            let (g, d) = graph::build_shader(&lib, file, name);
            let built = !d.has_errors();
            diags.extend(d);
            if built {
                if let Err(d) = graph::compile(&g, &CompileOptions::default()) {
                    diags.extend(d);
                }
            }
        }
    }
    let _ = lang::render_all(&diags, &lib.sources);
}

/// Presets: the TOML schema and the typed parameter values.
pub fn preset(data: &[u8]) {
    setup();
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let mut sources = Sources::default();
    let p = match Preset::read(&mut sources, Path::new("fuzz.toml"), text.to_string()) {
        Ok(p) => p,
        Err(d) => {
            let _ = lang::render(&d, &sources);
            return;
        }
    };
    for ty in [
        None,
        Some(Type::Float),
        Some(Type::Color),
        Some(Type::Vec3),
        Some(Type::Int),
    ] {
        let _ = p.values(|_| ty);
    }
}

/// JSON graphs: read, then compile what reads.
pub fn json(data: &[u8]) {
    setup();
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let mut sources = Sources::default();
    match graph::read_json(&mut sources, Path::new("fuzz.json"), text.to_string()) {
        Ok(g) => {
            let _ = graph::compile(&g, &CompileOptions::default());
        }
        Err(d) => {
            let _ = lang::render_all(&d, &sources);
        }
    }
}

/// Recipes: everything `from_recipe` does (shapes, lights, cameras, tracks, graphs).
pub fn recipe(data: &[u8]) {
    let p = scratch("r.toml", data);
    let env = shadetree::nodes::BuildEnv::allowing([setup().to_path_buf()]);
    let _ = shadetree::job::Job::from_recipe(&p, &env);
}

/// glTF loading (JSON or GLB), then the scene at two times (animation sampling).
pub fn gltf(data: &[u8]) {
    let name = if data.starts_with(b"glTF") {
        "s.glb"
    } else {
        "s.gltf"
    };
    let p = scratch(name, data);
    if let Ok(scene) = shadetree::scene::Scene::load(&p) {
        let _ = scene.frame(0.0);
        let _ = scene.frame(0.75);
    }
}

/// Frame manifests: the real loader, then `farm status`'s computation for the recorded
/// sequence and for the span of the recorded frames, under the scratch folder's policy. `@DIR@`
/// in the input stands for the scratch folder, which holds `f0000.png` (the 8 bytes
/// `frame 0\n`) and `f0001.png`, a symlink to it, so entries can be intact, changed or links.
pub fn manifest(data: &[u8]) {
    use shadetree::job::FrameRange;
    use shadetree::job::Manifest;
    let dir = setup();
    static FRAMES: OnceLock<()> = OnceLock::new();
    FRAMES.get_or_init(|| {
        std::fs::write(dir.join("f0000.png"), "frame 0\n").expect("scratch frame");
        let _ = std::os::unix::fs::symlink(dir.join("f0000.png"), dir.join("f0001.png"));
    });
    let text = String::from_utf8_lossy(data).replace("@DIR@", &dir.to_string_lossy());
    let p = scratch("f####.frames.json", text.as_bytes());
    let Ok(m) = Manifest::load(&p) else {
        return;
    };
    let policy = shadetree::io::current();
    if let Some(seq) = m.sequence {
        let _ = m.status(&p, seq, "the sequence", &policy);
    }
    if let (Some(first), Some(last)) = (m.frames.keys().next(), m.frames.keys().last()) {
        let _ = m.status(&p, FrameRange::new(*first, *last), "the frames", &policy);
    }
}

/// The language server's framing: every frame of the bytes, to the end. Each read takes at
/// least one byte or ends, so more reads than bytes mean a reader that stopped making progress.
pub fn lsp_frames(data: &[u8]) {
    use shadetree::lsp::transport::{read, Frame, Wire};
    let mut wire = Wire::new(data);
    for _ in 0..=data.len() {
        match read(&mut wire) {
            Ok(Frame::End) | Err(_) => return,
            Ok(_) => {}
        }
    }
    panic!("the LSP reader read more frames than the input has bytes");
}

/// The preview's HTTP request reader on a request of any bytes.
pub fn preview_http(data: &[u8]) {
    if let Ok(r) = shadetree::cli::preview::http::read_request(data) {
        let _ = (r.header("host"), r.header("content-length"));
    }
}

/// Maya ASCII import: lexer, parser, converter and emitter on a scratch `.ma`; every shader
/// it writes must be `.shade` text that loads without an error (names are data: nothing in
/// a scene may write code or break the text).
pub fn maya(data: &[u8]) {
    let p = scratch("s.ma", data);
    let req = shadetree::import::maya::Request {
        scene: &p,
        materials: &[],
        out_dir: setup(),
        stage: true,
    };
    let Ok(import) = shadetree::import::maya::import(&req) else {
        return;
    };
    // The staged recipe is TOML whatever the scene names hold.
    if let Some(st) = &import.staged {
        let parsed = st.recipe.parse::<toml::Table>();
        assert!(parsed.is_ok(), "the recipe does not parse:\n{}", st.recipe);
    }
    let _ = lang::render_all(&import.diagnostics, &import.sources);
    for shader in &import.shaders {
        let mut lib = Library::default();
        let path = setup().join(format!("{}.shade", shader.name));
        lib.sources.add(path.clone(), shader.text.clone());
        let (file, mut diags) = lib.load(&path);
        if let Some(file) = file {
            diags.extend(lib.validate(file));
        }
        let written = file.is_some() && !diags.has_errors();
        assert!(
            written,
            "`{}` was written as text that does not load:\n{}\n{}",
            shader.material,
            lang::render_all(&diags, &lib.sources),
            shader.text
        );
    }
}
