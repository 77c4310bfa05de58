//! `shadetree gallery`: a swatch per shader and preset, a static page linking them, and a
//! content-hash cache so an unchanged swatch is never rendered twice.

use std::path::Path;
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_shadetree");

const LOOK: &str = "/// Two tones on the light.
shader look(float gain = 0.5, color lit = #e0a040) {
    let tone = clamp(luminance() * gain * 2.0)
    out color Ci = lerp(rgb(0.05, 0.05, 0.3), lit, tone)
}
";

fn gallery(dir: &Path) -> (i32, String, String) {
    let out = Command::new(BIN)
        .args(["gallery", "looks", "-o", "site", "--size", "24"])
        .current_dir(dir)
        .output()
        .unwrap();
    (
        out.status.code().unwrap(),
        String::from_utf8_lossy(&out.stdout).trim().to_string(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Every `<img src="...">` of the page.
fn images(html: &str) -> Vec<String> {
    html.split("<img src=\"")
        .skip(1)
        .map(|s| s[..s.find('"').unwrap()].to_string())
        .collect()
}

fn folder() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let looks = dir.path().join("looks");
    std::fs::create_dir_all(looks.join("presets")).unwrap();
    std::fs::write(looks.join("look.shade"), LOOK).unwrap();
    std::fs::write(
        looks.join("presets/warm.toml"),
        "graph = \"../look.shade\"\n[params]\nlit = \"#ff6020\"\n",
    )
    .unwrap();
    std::fs::write(
        looks.join("presets/cool.toml"),
        "graph = \"../look.shade\"\n[params]\nlit = \"#2060ff\"\ngain = 0.8\n",
    )
    .unwrap();
    dir
}

#[test]
fn two_presets_are_listed_with_working_images_and_a_second_run_renders_nothing() {
    let dir = folder();
    let (code, out, err) = gallery(dir.path());
    assert_eq!(code, 0, "{err}");
    assert_eq!(
        out,
        "gallery: 3 entries, 3 rendered, 0 cached, 0 failed -> site/index.html"
    );
    let html = std::fs::read_to_string(dir.path().join("site/index.html")).unwrap();
    for text in [
        "<h2 title=\"cool\">cool</h2>",
        "<h2 title=\"warm\">warm</h2>",
        "<h2 title=\"look\">look</h2>",
        "<p>Two tones on the light.</p>",
        "<code class=\"cmd\">shadetree swatch looks/presets/cool.toml -o cool.png</code>",
        "<button data-copy=\"shadetree swatch looks/presets/cool.toml -o cool.png\">copy command</button>",
        "<tr><td>gain</td><td class=\"kind\">float</td><td>0.8 <span class=\"kind\">(default 0.5)</span></td></tr>",
        "<tr><td>lit</td><td class=\"kind\">color</td><td><span class=\"chip\" style=\"background:#e0a040\" title=\"#e0a040\"></span> #e0a040</td></tr>",
    ] {
        assert!(html.contains(text), "{text} missing from\n{html}");
    }
    let srcs = images(&html);
    assert_eq!(srcs.len(), 3);
    let mut distinct = srcs.clone();
    distinct.sort();
    distinct.dedup();
    assert_eq!(distinct.len(), 3, "each swatch is its own image");
    let pixels: Vec<image::RgbaImage> = srcs
        .iter()
        .map(|s| {
            image::open(dir.path().join("site").join(s))
                .unwrap()
                .into_rgba8()
        })
        .collect();
    assert!(pixels.iter().all(|p| p.dimensions() == (24, 24)));
    assert_ne!(pixels[0], pixels[1], "the presets' colours show");

    let (code, out, _) = gallery(dir.path());
    assert_eq!(code, 0);
    assert_eq!(
        out,
        "gallery: 3 entries, 0 rendered, 3 cached, 0 failed -> site/index.html"
    );
    let again = std::fs::read_to_string(dir.path().join("site/index.html")).unwrap();
    assert_eq!(again, html);
}

#[test]
fn an_edit_re_renders_only_what_depends_on_it() {
    let dir = folder();
    assert_eq!(gallery(dir.path()).0, 0);
    let warm = dir.path().join("looks/presets/warm.toml");
    std::fs::write(
        &warm,
        "graph = \"../look.shade\"\n[params]\nlit = \"#ff2010\"\n",
    )
    .unwrap();
    let (_, out, _) = gallery(dir.path());
    assert_eq!(
        out,
        "gallery: 3 entries, 1 rendered, 2 cached, 0 failed -> site/index.html"
    );
    let swatches = std::fs::read_dir(dir.path().join("site/swatches"))
        .unwrap()
        .count();
    assert_eq!(swatches, 3, "the old swatch was removed");
    // Both presets read the shader: editing it re-renders all three.
    let look = dir.path().join("looks/look.shade");
    std::fs::write(&look, LOOK.replace("0.05, 0.05, 0.3", "0.3, 0.05, 0.05")).unwrap();
    let (_, out, _) = gallery(dir.path());
    assert_eq!(
        out,
        "gallery: 3 entries, 3 rendered, 0 cached, 0 failed -> site/index.html"
    );
}

#[test]
fn a_broken_shader_is_shown_with_its_diagnostic_and_the_rest_render() {
    let dir = folder();
    std::fs::write(
        dir.path().join("looks/broken.shade"),
        "shader b() {\n    out color Ci = nosuch()\n}\n",
    )
    .unwrap();
    let (code, out, err) = gallery(dir.path());
    assert_eq!(code, 1);
    assert_eq!(
        out,
        "gallery: 4 entries, 3 rendered, 0 cached, 1 failed -> site/index.html"
    );
    assert!(err.contains("broken.shade:2:20"), "{err}");
    let html = std::fs::read_to_string(dir.path().join("site/index.html")).unwrap();
    assert!(
        html.contains("<pre class=\"error\">") && html.contains("broken.shade:2:20"),
        "{html}"
    );
    assert_eq!(images(&html).len(), 3);
}

#[test]
fn every_shader_of_a_file_gets_a_card_and_no_two_cards_share_a_name() {
    let dir = tempfile::tempdir().unwrap();
    let looks = dir.path().join("looks");
    std::fs::create_dir_all(&looks).unwrap();
    let two = format!("{LOOK}\nshader rim() {{\n    out color Ci = rgb(1, 1, 1) * facing()\n}}\n");
    std::fs::write(looks.join("a.shade"), &two).unwrap();
    std::fs::write(looks.join("b.shade"), LOOK).unwrap();
    let (code, out, err) = gallery(dir.path());
    assert_eq!(code, 0, "{err}");
    assert_eq!(
        out,
        "gallery: 3 entries, 3 rendered, 0 cached, 0 failed -> site/index.html"
    );
    let html = std::fs::read_to_string(dir.path().join("site/index.html")).unwrap();
    for text in [
        "<h2 title=\"look (a.shade)\">look (a.shade)</h2>",
        "<h2 title=\"look (b.shade)\">look (b.shade)</h2>",
        "<h2 title=\"rim\">rim</h2>",
        "data-nodes=\"facingRatio mul rgb\"",
        "<button data-copy=\"shadetree eval looks/a.shade --shader rim\">copy command</button>",
    ] {
        assert!(html.contains(text), "{text} missing from\n{html}");
    }
    assert_eq!(images(&html).len(), 3);
}
