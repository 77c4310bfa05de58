//! The O'Keeffe flower end to end through the CLI: `gen flower`, `gen edgemap`, `palette`
//! (with its bad inputs and exit codes), the shipped presets and the example recipes.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use image::{Rgba, RgbaImage};

const BIN: &str = env!("CARGO_BIN_EXE_shadetree");

fn shadetree(args: &[&str]) -> Output {
    Command::new(BIN)
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Four vertical fields of 10x20 pixels: red, navy, cream, green.
fn four_fields(dir: &Path) -> String {
    let fields = [
        [200u8, 40, 30],
        [30, 20, 60],
        [240, 230, 200],
        [90, 140, 60],
    ];
    let img = RgbaImage::from_fn(40, 20, |x, _| {
        let c = fields[(x / 10) as usize];
        Rgba([c[0], c[1], c[2], 255])
    });
    let p = dir.join("fields.png");
    img.save(&p).unwrap();
    p.to_str().unwrap().to_string()
}

#[test]
fn palette_prints_the_colours_dark_to_light_with_their_shares() {
    let tmp = tempfile::tempdir().unwrap();
    let img = four_fields(tmp.path());
    let o = shadetree(&["palette", &img, "--colors", "4", "--seed", "3"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        String::from_utf8_lossy(&o.stdout),
        "#1e143c   25.0%\n#c8281e   25.0%\n#5a8c3c   25.0%\n#f0e6c8   25.0%\n"
    );
    // A region: only the first two fields.
    let o = shadetree(&["palette", &img, "--colors", "2", "--region", "0,0,20,20"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        String::from_utf8_lossy(&o.stdout),
        "#1e143c   50.0%\n#c8281e   50.0%\n"
    );
}

#[test]
fn palette_writes_a_preset_the_graph_reads() {
    let tmp = tempfile::tempdir().unwrap();
    let img = four_fields(tmp.path());
    let out = tmp.path().join("fields.toml");
    let graph = root().join("graphs/okeeffe.shade");
    let o = shadetree(&[
        "palette",
        &img,
        "--colors",
        "4",
        "--preset",
        graph.to_str().unwrap(),
        "--map",
        "color10,color11,color12,color13",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.contains("color10 = \"#1e143c\""), "{text}");
    assert!(text.contains("color13 = \"#f0e6c8\""), "{text}");
    // The preset names the graph relative to itself and evaluates: fully lit takes color13
    // (#f0e6c8 decoded: 240/255 -> 0.871367, 230/255 -> 0.791298, 200/255 -> 0.577580).
    // The preset lies outside the repository, so the graph it names needs --allow-path.
    let graphs = Path::new(env!("CARGO_MANIFEST_DIR")).join("graphs");
    let o = shadetree(&[
        "eval",
        out.to_str().unwrap(),
        "--given",
        "luminance=1",
        "--json",
        "--allow-path",
        graphs.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let ci: Vec<f64> = v["Ci"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    for (got, want) in ci.iter().zip([0.871367, 0.791298, 0.577580]) {
        assert!((got - want).abs() < 1e-3, "{ci:?}");
    }
}

/// Paths are data in the preset palette writes: an image name with line breaks cannot end the
/// comment and add TOML, and a graph folder with both quotes is a TOML string.
#[test]
fn palette_writes_paths_into_the_preset_as_data() {
    let tmp = tempfile::tempdir().unwrap();
    let img = four_fields(tmp.path());
    let hostile = tmp
        .path()
        .join("f\n[params]\ncolor10 = \"#ff0000\"\n#\u{202e}.png");
    std::fs::rename(&img, &hostile).unwrap();
    let folder = tmp.path().join("q\"u'o");
    std::fs::create_dir(&folder).unwrap();
    std::fs::copy(
        root().join("graphs/okeeffe.shade"),
        folder.join("okeeffe.shade"),
    )
    .unwrap();
    std::fs::create_dir(folder.join("okeeffe")).unwrap();
    std::fs::copy(
        root().join("graphs/okeeffe/edges.png"),
        folder.join("okeeffe/edges.png"),
    )
    .unwrap();
    let out = tmp.path().join("fields.toml");
    let o = shadetree(&[
        "palette",
        hostile.to_str().unwrap(),
        "--colors",
        "4",
        "--preset",
        folder.join("okeeffe.shade").to_str().unwrap(),
        "--map",
        "color10,color11,color12,color13",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&out).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert!(
        lines[0].starts_with("# Proposed by `shadetree palette ")
            && lines[0].ends_with(
                "f\\n[params]\\ncolor10 = \"#ff0000\"\\n#\\u{202e}.png --colors 4 --seed 1`:"
            ),
        "{text}"
    );
    assert_eq!(lines[2], r#"graph = """q"u'o/okeeffe.shade""""#, "{text}");
    assert_eq!(lines[5], "color10 = \"#1e143c\"  # 25.0%", "{text}");
    assert_eq!(lines.len(), 9, "{text}");
    let o = shadetree(&["eval", out.to_str().unwrap(), "--given", "luminance=1"]);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn palette_bad_inputs_exit_with_clear_errors() {
    let tmp = tempfile::tempdir().unwrap();
    let img = four_fields(tmp.path());
    // Usage (2): no colours.
    let o = shadetree(&["palette", &img, "--colors", "0"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--colors"), "{}", stderr(&o));
    // Input (1): a region outside the 40x20 image.
    let o = shadetree(&["palette", &img, "--colors", "2", "--region", "30,0,20,10"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("region 30,0,20,10 is not inside the 40x20 image"),
        "{}",
        stderr(&o)
    );
    // Usage (2): a region that is not four numbers.
    let o = shadetree(&["palette", &img, "--colors", "2", "--region", "1,2,3"]);
    assert_eq!(o.status.code(), Some(2));
    // Input (1): a file that is not an image.
    let not = tmp.path().join("notes.png");
    std::fs::write(&not, "these are words").unwrap();
    let o = shadetree(&["palette", not.to_str().unwrap(), "--colors", "3"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("notes.png"), "{}", stderr(&o));
    // Input (1): a map naming parameters the graph lacks; nothing is written.
    let out = tmp.path().join("p.toml");
    let o = shadetree(&[
        "palette",
        &img,
        "--colors",
        "2",
        "--preset",
        "graphs/okeeffe.shade",
        "--map",
        "color10,petalRed",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    let e = stderr(&o);
    assert!(
        e.contains("no colour parameter `petalRed`") && e.contains("color13"),
        "{e}"
    );
    assert!(!out.exists());
    // Usage (2): a map of the wrong length, and --preset without --map.
    let o = shadetree(&[
        "palette",
        &img,
        "--colors",
        "3",
        "--preset",
        "graphs/okeeffe.shade",
        "--map",
        "color10,color11",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    let o = shadetree(&[
        "palette",
        &img,
        "--colors",
        "3",
        "--preset",
        "graphs/okeeffe.shade",
    ]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn gen_flower_and_edgemap_write_their_files_and_refuse_bad_flags() {
    let tmp = tempfile::tempdir().unwrap();
    let glb = tmp.path().join("f.glb");
    let o = shadetree(&[
        "gen",
        "flower",
        "-o",
        glb.to_str().unwrap(),
        "--petals",
        "5",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(&std::fs::read(&glb).unwrap()[..4], b"glTF");
    let o = shadetree(&[
        "gen",
        "flower",
        "-o",
        glb.to_str().unwrap(),
        "--petals",
        "2",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--petals 2"), "{}", stderr(&o));
    let png = tmp.path().join("e.png");
    let o = shadetree(&[
        "gen",
        "edgemap",
        "--petals",
        "5",
        "--size",
        "64",
        "-o",
        png.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        image::open(&png).unwrap().to_luma8().dimensions(),
        (160, 64)
    );
}

/// The example flowers, each with its recipe and the style it is generated in.
const EXAMPLES: [(&str, &str); 3] = [("canna", "canna"), ("iris", "iris"), ("jimson", "jimson")];

#[test]
fn a_recipe_flower_is_the_flower_gen_flower_writes() {
    let tmp = tempfile::tempdir().unwrap();
    let glb = tmp.path().join("iris.glb");
    let o = shadetree(&[
        "gen",
        "flower",
        "-o",
        glb.to_str().unwrap(),
        "--style",
        "iris",
        "--seconds",
        "1.9",
        "--resolution",
        "12",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let rest = "width = 48\nheight = 48\nspp = 1\n";
    let flower = "[flower]\nstyle = \"iris\"\nseconds = 1.9\nresolution = 12\n";
    let recipes = [
        ("file.toml", format!("gltf = \"iris.glb\"\n{rest}")),
        ("made.toml", format!("{rest}{flower}")),
    ];
    let mut pixels = Vec::new();
    for (name, text) in &recipes {
        let recipe = tmp.path().join(name);
        std::fs::write(&recipe, text).unwrap();
        let png = tmp.path().join(format!("{name}.png"));
        let o = shadetree(&[
            "render",
            recipe.to_str().unwrap(),
            "-o",
            png.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{name}: {}", stderr(&o));
        pixels.push(image::open(&png).unwrap().to_rgba8());
    }
    assert!(
        pixels[0] == pixels[1],
        "the [flower] scene differs from gen flower's file"
    );

    // Bad tables: both sources, an unknown style, a resolution out of range; each names the
    // line of `[flower]` and exits 1.
    let bad = [
        (
            format!("gltf = \"iris.glb\"\n{rest}{flower}"),
            "give `gltf` or `[flower]`, not both",
        ),
        (
            format!("{rest}[flower]\nstyle = \"rose\"\n"),
            "no flower style `rose`: give one of",
        ),
        (
            format!("{rest}[flower]\nresolution = 500\n"),
            "resolution 500: give 2 to 128",
        ),
    ];
    for (text, want) in bad {
        let recipe = tmp.path().join("bad.toml");
        std::fs::write(&recipe, &text).unwrap();
        let o = shadetree(&["render", recipe.to_str().unwrap(), "-o", "/dev/null/x.png"]);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{text}: {err}");
        let line = text.lines().position(|l| l == "[flower]").unwrap() + 1;
        let at = format!("bad.toml:{line}:");
        assert!(err.contains(want) && err.contains(&at), "{text}: {err}");
    }
}

#[test]
fn the_shipped_edge_map_is_what_the_generator_makes() {
    let tmp = tempfile::tempdir().unwrap();
    let png = tmp.path().join("e.png");
    let o = shadetree(&[
        "gen",
        "edgemap",
        "--petals",
        "6",
        "-o",
        png.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let ours = image::open(&png).unwrap().to_luma8();
    let shipped = image::open(root().join("graphs/okeeffe/edges.png"))
        .unwrap()
        .to_luma8();
    assert!(ours == shipped);
}

/// `[params]` of a preset and `[shading].set` of a recipe, as strings.
fn table(path: &Path, keys: &[&str]) -> Vec<(String, String)> {
    let v: toml::Value = toml::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let mut t = &v;
    for k in keys {
        t = &t[*k];
    }
    let mut out: Vec<(String, String)> = t
        .as_table()
        .unwrap()
        .iter()
        .map(|(k, v)| {
            let s = match v {
                toml::Value::String(s) => s.clone(),
                toml::Value::Float(f) => format!("{f:?}"),
                other => other.to_string(),
            };
            (k.clone(), s)
        })
        .collect();
    out.sort();
    out
}

#[test]
fn the_example_recipes_use_their_presets_colours() {
    for (recipe, preset) in [
        ("canna", "red-canna"),
        ("iris", "black-iris"),
        ("jimson", "jimson-weed"),
    ] {
        let r = table(
            &root().join(format!("examples/flower/{recipe}.toml")),
            &["shading", "set"],
        );
        let p = table(
            &root().join(format!("presets/okeeffe/{preset}.toml")),
            &["params"],
        );
        assert_eq!(r, p, "{recipe}.toml vs {preset}.toml");
    }
}

#[test]
fn every_okeeffe_preset_evaluates() {
    for p in ["red-canna", "jimson-weed", "black-iris"] {
        let path = format!("presets/okeeffe/{p}.toml");
        let o = shadetree(&["eval", &path, "--given", "luminance=0.5"]);
        assert!(o.status.success(), "{p}: {}", stderr(&o));
    }
}

#[test]
fn the_example_opens_the_flower_and_moves_the_camera() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("f_####.png");
    let o = shadetree(&[
        "render",
        "examples/flower/canna.toml",
        "--frames",
        "0..0",
        "-o",
        out.to_str().unwrap(),
        "--width",
        "48",
        "--height",
        "48",
        "--spp",
        "1",
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = shadetree(&[
        "render",
        "examples/flower/canna.toml",
        "--frames",
        "47..47",
        "-o",
        out.to_str().unwrap(),
        "--width",
        "48",
        "--height",
        "48",
        "--spp",
        "1",
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let first = image::open(tmp.path().join("f_0000.png"))
        .unwrap()
        .to_rgb8();
    let last = image::open(tmp.path().join("f_0047.png"))
        .unwrap()
        .to_rgb8();
    let bg = first.get_pixel(0, 0).0;
    // The open flower covers far more of the frame than the bud.
    let covered = |img: &image::RgbImage| img.pixels().filter(|p| p.0 != bg).count();
    let (bud, open) = (covered(&first), covered(&last));
    assert!(open > 2 * bud, "bud covers {bud} pixels, open {open}");
    let differing = first
        .pixels()
        .zip(last.pixels())
        .filter(|(a, b)| a != b)
        .count();
    assert!(differing > 48 * 48 / 4, "{differing} pixels differ");
}

/// The synthetic painting of the roles tests: a flower disc on a plain grey ground, every role
/// a known colour (a little deterministic jitter, as paint has), and a green stem of an
/// unrelated hue that must fill no role.
const GROUND: [u8; 3] = [0xc8, 0xc0, 0xb8];
const ROLES: [(&str, [u8; 3]); 9] = [
    ("color10", [0x7a, 0x1c, 0x14]),
    ("color11", [0xa8, 0x30, 0x1c]),
    ("color12", [0xd0, 0x4c, 0x22]),
    ("color13", [0xf0, 0x80, 0x40]),
    ("color21", [0xff, 0xf4, 0xdc]),
    ("shadowColor1", [0x2a, 0x0a, 0x1c]),
    ("shadowColor2", [0x4a, 0x18, 0x36]),
    ("borderColor", [0x14, 0x04, 0x08]),
    ("colorEdge", [0xf8, 0xc0, 0x40]),
];

fn known_roles_painting(dir: &Path) -> String {
    let img = RgbaImage::from_fn(200, 160, |x, y| {
        let (dx, dy) = (x as f32 - 100.0, y as f32 - 70.0);
        let r = dx.hypot(dy);
        let role = |i: usize| Some(ROLES[i].1);
        let c = if r < 10.0 {
            role(4)
        } else if r < 44.0 {
            // The four diffuse shades in quadrants.
            role(((dy.atan2(dx).to_degrees() + 180.0) / 90.0).min(3.0) as usize)
        } else if r < 50.0 {
            role(if dx < 0.0 { 5 } else { 6 })
        } else if r < 55.0 {
            role(8)
        } else if r < 58.0 {
            role(7)
        } else if (96..104).contains(&x) && y >= 128 {
            Some([0x3c, 0x8c, 0x3c])
        } else {
            None
        };
        let c = c.unwrap_or(GROUND);
        let j = ((x * 7 + y * 13) % 7) as i32 - 3;
        Rgba(
            c.map(|v| (v as i32 + j).clamp(0, 255) as u8)
                .into_iter()
                .chain([255])
                .collect::<Vec<_>>()
                .try_into()
                .unwrap(),
        )
    });
    let p = dir.join("known.png");
    img.save(&p).unwrap();
    p.to_str().unwrap().to_string()
}

/// `name = "#rrggbb"` lines of a preset.
fn preset_colours(text: &str) -> Vec<(String, [u8; 3])> {
    text.lines()
        .filter_map(|l| {
            let (k, v) = l.split_once(" = \"#")?;
            let hex = v.get(..6)?;
            let c = [0, 2, 4].map(|i| u8::from_str_radix(&hex[i..i + 2], 16).unwrap());
            Some((k.trim().to_string(), c))
        })
        .collect()
}

fn far(a: [u8; 3], b: [u8; 3]) -> f32 {
    (0..3)
        .map(|i| (a[i] as f32 - b[i] as f32).abs() / 255.0)
        .fold(0.0, f32::max)
}

#[test]
fn palette_fills_every_role_of_the_graph_from_a_painting() {
    let tmp = tempfile::tempdir().unwrap();
    let img = known_roles_painting(tmp.path());
    let out = tmp.path().join("roles.toml");
    let o = shadetree(&[
        "palette",
        &img,
        "--preset",
        "graphs/okeeffe.shade",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let shown = String::from_utf8_lossy(&o.stdout);
    assert!(shown.contains("(background)"), "{shown}");
    // Not a terminal: no escape codes.
    assert!(!shown.contains('\x1b'), "{shown}");
    let got = preset_colours(&std::fs::read_to_string(&out).unwrap());
    assert_eq!(got.len(), ROLES.len(), "{got:?}");
    for (name, want) in ROLES {
        let c = got
            .iter()
            .find(|g| g.0 == name)
            .unwrap_or_else(|| panic!("{name}: {got:?}"))
            .1;
        assert!(far(c, want) <= 0.06, "{name}: {c:?} vs {want:?}\n{shown}");
        assert!(far(c, GROUND) > 0.06, "{name} is the background");
        assert!(
            far(c, [0x3c, 0x8c, 0x3c]) > 0.06,
            "{name} took the stem's green"
        );
    }
    assert!(shown.contains("an unrelated hue, not used"), "{shown}");
    // --map still overrides: the four named parameters only, dark to light.
    let o = shadetree(&[
        "palette",
        &img,
        "--colors",
        "2",
        "--preset",
        "graphs/okeeffe.shade",
        "--map",
        "color10,color13",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        preset_colours(&std::fs::read_to_string(&out).unwrap()).len(),
        2
    );
    // An explicit background that is not in the painting leaves the ground in: the ground's
    // grey is then a colour of the painting (a neutral fills a role).
    let o = shadetree(&[
        "palette",
        &img,
        "--preset",
        "graphs/okeeffe.shade",
        "--background",
        "none",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("(no background left out)"));
}

#[test]
fn palette_fills_the_timelapse_constants_and_their_sunset() {
    let tmp = tempfile::tempdir().unwrap();
    let img = known_roles_painting(tmp.path());
    let out = tmp.path().join("tl.toml");
    let o = shadetree(&[
        "palette",
        &img,
        "--preset",
        "presets/timelapse/constants.toml",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&out).unwrap();
    // The preset follows the constants preset (projector = "" kept) and sets its colours.
    assert!(text.contains("constants.toml\""), "{text}");
    let got = preset_colours(&text);
    let names: Vec<&str> = got.iter().map(|g| g.0.as_str()).collect();
    assert_eq!(names, ["sunNoon", "shadeNoon", "sunSunset", "shadeSunset"]);
    let c = |n: &str| got.iter().find(|g| g.0 == n).unwrap().1;
    let warmth = |c: [u8; 3]| c[0] as i32 - c[2] as i32;
    // The sunset sun is the noon sun warmer; the sunset shade darker than the noon shade.
    assert!(warmth(c("sunSunset")) > warmth(c("sunNoon")), "{got:?}");
    let sum = |c: [u8; 3]| c.iter().map(|&v| v as u32).sum::<u32>();
    assert!(sum(c("shadeSunset")) < sum(c("shadeNoon")), "{got:?}");
    for (_, v) in &got {
        assert!(
            far(*v, GROUND) > 0.06 && far(*v, [0x3c, 0x8c, 0x3c]) > 0.06,
            "{got:?}"
        );
    }
    // It loads: the time-lapse graph with these constants evaluates.
    let o = shadetree(&[
        "eval",
        out.to_str().unwrap(),
        "--given",
        "luminance=1",
        "--json",
        "--allow-path",
        root().to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn palette_roles_on_the_canna_still_leave_out_its_background() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("canna.toml");
    let o = shadetree(&[
        "palette",
        "docs/images/flower-canna.png",
        "--preset",
        "graphs/okeeffe.shade",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let shown = String::from_utf8_lossy(&o.stdout).into_owned();
    let bg_line = shown
        .lines()
        .find(|l| l.starts_with("(background)"))
        .unwrap();
    let hex = bg_line.split_whitespace().nth(1).unwrap();
    let bg = [1, 3, 5].map(|i| u8::from_str_radix(&hex[i..i + 2], 16).unwrap());
    let got = preset_colours(&std::fs::read_to_string(&out).unwrap());
    assert_eq!(got.len(), 9, "{shown}");
    for (name, c) in got {
        assert!(
            far(c, bg) > 0.1,
            "{name} {c:?} is the background {hex}\n{shown}"
        );
    }
}

#[test]
fn palette_roles_refuse_bad_presets_and_flat_images() {
    let tmp = tempfile::tempdir().unwrap();
    let img = known_roles_painting(tmp.path());
    let out = tmp.path().join("x.toml");
    let out_s = out.to_str().unwrap();
    // A preset that is not a graph: a PNG.
    let o = shadetree(&["palette", &img, "--preset", &img, "-o", out_s]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("known.png` is not a graph"),
        "{}",
        stderr(&o)
    );
    // A text file that is no shader.
    let text = tmp.path().join("notes.shade");
    std::fs::write(&text, "hello\n").unwrap();
    let o = shadetree(&[
        "palette",
        &img,
        "--preset",
        text.to_str().unwrap(),
        "-o",
        out_s,
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("defines no shader"), "{}", stderr(&o));
    // A graph that declares no roles.
    let plain = tmp.path().join("plain.shade");
    std::fs::write(
        &plain,
        "shader plain(color a = rgb(1, 0, 0)) {\n    out color Ci = a\n}\n",
    )
    .unwrap();
    let o = shadetree(&[
        "palette",
        &img,
        "--preset",
        plain.to_str().unwrap(),
        "-o",
        out_s,
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("declares no colour roles") && stderr(&o).contains("--map"));
    // A painting of one colour.
    let flat = tmp.path().join("flat.png");
    RgbaImage::from_pixel(16, 16, Rgba([200, 40, 30, 255]))
        .save(&flat)
        .unwrap();
    let o = shadetree(&[
        "palette",
        flat.to_str().unwrap(),
        "--preset",
        "graphs/okeeffe.shade",
        "--background",
        "none",
        "-o",
        out_s,
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("1 distinct colour"), "{}", stderr(&o));
    let o = shadetree(&[
        "palette",
        flat.to_str().unwrap(),
        "--preset",
        "graphs/okeeffe.shade",
        "-o",
        out_s,
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("flat.png"), "{}", stderr(&o));
    // Flags that do not go together, and a bad background.
    let o = shadetree(&[
        "palette",
        &img,
        "--preset",
        "graphs/okeeffe.shade",
        "--colors",
        "4",
        "-o",
        out_s,
    ]);
    assert_eq!(o.status.code(), Some(2));
    let o = shadetree(&[
        "palette",
        &img,
        "--preset",
        "graphs/okeeffe.shade",
        "--background",
        "teal",
        "-o",
        out_s,
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--background `teal`"));
    assert!(!out.exists());
}

#[test]
fn gen_flower_refuses_an_unknown_style_and_no_petals() {
    let tmp = tempfile::tempdir().unwrap();
    let glb = tmp.path().join("f.glb");
    let o = shadetree(&[
        "gen",
        "flower",
        "-o",
        glb.to_str().unwrap(),
        "--style",
        "tulip",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o)
            .contains("no flower style `tulip`: give one of plain, canna, iris, jimson, poppy"),
        "{}",
        stderr(&o)
    );
    let o = shadetree(&[
        "gen",
        "flower",
        "-o",
        glb.to_str().unwrap(),
        "--petals",
        "0",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("--petals 0: a whorl takes 3 to 32 petals"),
        "{}",
        stderr(&o)
    );
    assert!(!glb.exists());
    // A style gives its own petal count: the iris has three per whorl.
    let o = shadetree(&[
        "gen",
        "flower",
        "-o",
        glb.to_str().unwrap(),
        "--style",
        "iris",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        String::from_utf8_lossy(&o.stdout).contains("iris flower, 3 petals in 2 whorl(s)"),
        "{}",
        String::from_utf8_lossy(&o.stdout)
    );
}

/// The object id AOV of `recipe`'s frame `frame` at `size` pixels square.
fn object_ids(recipe: &str, frame: u32, size: u32) -> Vec<f32> {
    let tmp = tempfile::tempdir().unwrap();
    let exr = tmp.path().join("f.exr");
    let size = size.to_string();
    let frames = format!("{frame}..{frame}");
    let o = shadetree(&[
        "render",
        recipe,
        "--frames",
        &frames,
        "-o",
        tmp.path().join("f_####.png").to_str().unwrap(),
        "--exr",
        exr.to_str().unwrap(),
        "--aov",
        "objectid",
        "--width",
        &size,
        "--height",
        &size,
        "--spp",
        "1",
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let file = if exr.exists() {
        exr
    } else {
        tmp.path().join(format!("f_{frame:04}.exr"))
    };
    crate::support::exr::channel_of(&file, "objectid.id")
}

/// Share of the frame the flower covers, and how many of the four edges it crosses.
fn coverage(ids: &[f32], size: usize) -> (f32, usize) {
    let on = |x: usize, y: usize| ids[y * size + x] >= 0.0;
    let covered = ids.iter().filter(|&&i| i >= 0.0).count() as f32 / ids.len() as f32;
    let last = size - 1;
    let edges = [
        (0..size).any(|x| on(x, 0)),
        (0..size).any(|x| on(x, last)),
        (0..size).any(|y| on(0, y)),
        (0..size).any(|y| on(last, y)),
    ];
    (covered, edges.iter().filter(|&&e| e).count())
}

#[test]
fn the_examples_close_up_on_the_open_flower() {
    for (name, _) in EXAMPLES {
        let recipe = format!("examples/flower/{name}.toml");
        let (covered, edges) = coverage(&object_ids(&recipe, 47, 64), 64);
        assert!(
            covered >= 0.85 && edges >= 2,
            "{name}: the open flower covers {:.1} % of the last frame and crosses {edges} edges",
            100.0 * covered
        );
    }
}

/// A copy of the O'Keeffe graph (with its edge map) whose `swatch:` doc line is `line`.
fn okeeffe_with(dir: &Path, line: &str) -> PathBuf {
    let text = std::fs::read_to_string(root().join("graphs/okeeffe.shade")).unwrap();
    assert!(text.contains("/// swatch: flower\n"));
    let path = dir.join("okeeffe.shade");
    std::fs::write(&path, text.replace("/// swatch: flower\n", line)).unwrap();
    std::fs::create_dir_all(dir.join("okeeffe")).unwrap();
    std::fs::copy(
        root().join("graphs/okeeffe/edges.png"),
        dir.join("okeeffe/edges.png"),
    )
    .unwrap();
    path
}

#[test]
fn the_okeeffe_swatch_is_a_flower_and_a_bad_surface_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let flower = tmp.path().join("flower.png");
    let o = shadetree(&[
        "swatch",
        "graphs/okeeffe.shade",
        "-o",
        flower.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let plain = tmp.path().join("sphere");
    std::fs::create_dir(&plain).unwrap();
    let graph = okeeffe_with(&plain, "");
    let sphere = tmp.path().join("sphere.png");
    let o = shadetree(&[
        "swatch",
        graph.to_str().unwrap(),
        "-o",
        sphere.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    // Without the doc line the same graph shows on the sphere: another picture.
    let (a, b) = (
        image::open(&flower).unwrap().to_rgb8(),
        image::open(&sphere).unwrap().to_rgb8(),
    );
    let differing = a.pixels().zip(b.pixels()).filter(|(p, q)| p != q).count();
    assert!(differing > 256 * 256 / 4, "{differing} pixels differ");
    let bad = tmp.path().join("bad");
    std::fs::create_dir(&bad).unwrap();
    let graph = okeeffe_with(&bad, "/// swatch: teapot\n");
    let o = shadetree(&[
        "swatch",
        graph.to_str().unwrap(),
        "-o",
        sphere.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains(
            "the doc comment asks for the swatch surface `teapot`: give sphere or flower"
        ),
        "{}",
        stderr(&o)
    );
}
