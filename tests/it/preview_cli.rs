//! `shadetree preview` through its HTTP routes and event stream, as the page uses them: a
//! save re-renders, a broken graph reports its diagnostics and recovers, parameters and the
//! node picker re-render, presets are written, and nothing else is served.

use crate::support::preview;

use preview::{pixels, save, Preview, BIN, LOOK};
use std::process::Command;

#[test]
fn a_port_in_use_is_a_usage_error() {
    let taken = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let port = taken.local_addr().unwrap().port().to_string();
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("scene.toml"), preview::RECIPE).unwrap();
    std::fs::write(dir.path().join("look.shade"), LOOK).unwrap();
    let out = Command::new(BIN)
        .args(["preview", "scene.toml", "--port", &port])
        .current_dir(dir.path())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert_eq!(
        err.trim(),
        format!("error: port {port} on 127.0.0.1 is in use (another preview?); pick another with --port, or --port 0 for any free one")
    );
}

#[test]
fn passes_refine_to_the_full_size_and_a_save_re_renders() {
    let p = Preview::start(LOOK);
    let mut ev = p.events();
    let sig = ev.until("signature", |_| true);
    let names: Vec<&str> = sig["params"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["gain", "lit"]);
    assert_eq!(sig["params"][0]["control"]["kind"], "slider");
    assert_eq!(sig["params"][1]["control"]["kind"], "color");
    assert_eq!(sig["params"][1]["value"], "#e0a040");
    let views: Vec<&str> = sig["views"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v["name"].as_str().unwrap())
        .collect();
    assert_eq!(views, ["Ci", "tone", "base"]);
    let first = ev.until("frame", |_| true);
    assert_eq!(
        (first["pass"].as_u64(), first["width"].as_u64()),
        (Some(1), Some(12))
    );
    let before = ev.final_frame();
    assert_eq!(
        (
            before["passes"].as_u64(),
            before["width"].as_u64(),
            before["height"].as_u64()
        ),
        (Some(3), Some(48), Some(32))
    );
    assert_eq!(pixels(&before).dimensions(), (48, 32));
    save(&p.file("look.shade"), &LOOK.replace("#e0a040", "#40e0a0"));
    let gen = before["gen"].as_u64().unwrap();
    let after = ev.until("frame", |f| {
        f["gen"].as_u64() > Some(gen) && f["pass"] == f["passes"]
    });
    assert_ne!(pixels(&before), pixels(&after), "the edit shows");
}

#[test]
fn a_graph_broken_at_start_shows_its_diagnostic_then_recovers() {
    let broken = LOOK.replace("gain * 2.0)", "gain * 2.0");
    let p = Preview::start(&broken);
    let mut ev = p.events();
    let fail = ev.until("failure", |_| true);
    let text = fail["text"].as_str().unwrap();
    assert!(text.contains("look.shade:3:"), "{text}");
    save(&p.file("look.shade"), LOOK);
    let frame = ev.final_frame();
    assert_eq!(pixels(&frame).dimensions(), (48, 32));
    // A later break keeps the stream going; the page keeps the image.
    save(&p.file("look.shade"), &broken);
    let again = ev.until("failure", |_| true);
    assert!(again["gen"].as_u64() > frame["gen"].as_u64());
}

#[test]
fn a_parameter_and_a_viewed_binding_re_render() {
    let p = Preview::start(LOOK);
    let mut ev = p.events();
    let base = pixels(&ev.final_frame());
    let (status, _) = p.request("POST", "/set", &[], r#"{"name":"gain","value":"0.1"}"#);
    assert_eq!(status, 200);
    let darker = ev.final_frame();
    assert_ne!(pixels(&darker), base);
    let (status, _) = p.request("POST", "/view", &[], r#"{"name":"tone"}"#);
    assert_eq!(status, 200);
    let sig = ev.until("signature", |s| s["view"] == "tone");
    assert_eq!(sig["params"][0]["value"], "0.1", "the page's value is kept");
    let tone = ev.until("frame", |f| f["view"] == "tone" && f["pass"] == f["passes"]);
    let img = pixels(&tone);
    assert!(
        img.pixels().all(|p| p[0] == p[1] && p[1] == p[2]),
        "a float is grey"
    );
    assert!(img.pixels().any(|p| p[0] > 0), "and not all black");
    p.request("POST", "/view", &[], r#"{"name":null}"#);
    let back = ev.until("frame", |f| f["view"].is_null() && f["pass"] == f["passes"]);
    assert_eq!(pixels(&back), pixels(&darker));
}

#[test]
fn the_current_values_are_written_as_a_preset_that_renders() {
    let p = Preview::start(LOOK);
    let mut ev = p.events();
    ev.final_frame();
    p.request("POST", "/set", &[], r#"{"name":"gain","value":"0.75"}"#);
    ev.until("signature", |s| s["params"][0]["value"] == "0.75");
    let (status, body) = p.request("POST", "/preset", &[], r#"{"file":"mine.preset.toml"}"#);
    assert_eq!(status, 200, "{body}");
    let text = std::fs::read_to_string(p.file("mine.preset.toml")).unwrap();
    assert_eq!(
        text,
        "# Written by `shadetree preview`.\ngraph = \"look.shade\"\n\n[params]\ngain = 0.75\nlit = \"#e0a040\"\n"
    );
    let out = Command::new(BIN)
        .args([
            "eval",
            "mine.preset.toml",
            "--given",
            "luminance=1",
            "--json",
        ])
        .current_dir(p.dir.path())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for bad in ["../escape.toml", "x.shade", ".hidden.toml", ""] {
        let (status, body) = p.request("POST", "/preset", &[], &format!(r#"{{"file":"{bad}"}}"#));
        assert_eq!(status, 400, "{bad}: {body}");
    }
    assert!(!p.dir.path().parent().unwrap().join("escape.toml").exists());
}

#[test]
fn only_the_page_and_its_events_are_served() {
    let p = Preview::start(LOOK);
    for path in [
        "/look.shade",
        "/../look.shade",
        "/scene.toml",
        "/%2e%2e/etc/passwd",
    ] {
        assert_eq!(p.request("GET", path, &[], "").0, 404, "{path}");
    }
    let (status, page) = p.request("GET", "/", &[], "");
    assert_eq!(status, 200);
    assert!(page.contains("new EventSource(\"/events\")"));
    assert_eq!(
        p.request("GET", "/", &[("Host", "evil.example")], "").0,
        403
    );
    let (status, _) = p.request(
        "POST",
        "/set",
        &[("Origin", "http://evil.example")],
        r#"{"name":"gain","value":"0.1"}"#,
    );
    assert_eq!(status, 403);
    assert_eq!(p.request("POST", "/set", &[], "not json").0, 400);
    assert_eq!(p.request("DELETE", "/", &[], "").0, 405);
}

/// Save writes only `NAME.preset.toml`, a new file or one this preview wrote: never the
/// scene, the graph, a name with a line break or a bidi override, a path, or a preset of the
/// user's; each refusal says why and leaves the file as it was.
#[test]
fn save_writes_only_new_presets_or_its_own() {
    let p = Preview::start(LOOK);
    p.events().final_frame();
    std::fs::write(p.file("theirs.preset.toml"), "# the user's\n").unwrap();
    let files = ["scene.toml", "look.shade", "theirs.preset.toml"];
    let before: Vec<Vec<u8>> = files
        .iter()
        .map(|f| std::fs::read(p.file(f)).unwrap())
        .collect();
    let save = |name: &str| {
        let body = serde_json::json!({ "file": name }).to_string();
        p.request("POST", "/preset", &[], &body)
    };
    let rule = "a preset is saved beside the graph as NAME.preset.toml, NAME of letters, \
                digits, `_`, `-` and `.` (not first), at most 128 bytes in all";
    for (name, shown) in [
        ("scene.toml", "scene.toml"),
        ("look.shade", "look.shade"),
        ("x\n.preset.toml", "x\\n.preset.toml"),
        (
            "evil\u{202e}lmth.preset.toml",
            "evil\\u{202e}lmth.preset.toml",
        ),
        ("../x.preset.toml", "../x.preset.toml"),
        (".preset.toml", ".preset.toml"),
    ] {
        assert_eq!(save(name), (400, format!("`{shown}`: {rule}")), "{name:?}");
    }
    let (status, body) = save("theirs.preset.toml");
    assert_eq!(status, 400);
    assert_eq!(
        body,
        format!(
            "`{}` exists and this preview did not write it; Save replaces only presets it saved itself: give a new name",
            p.file("theirs.preset.toml").display()
        )
    );
    let after: Vec<Vec<u8>> = files
        .iter()
        .map(|f| std::fs::read(p.file(f)).unwrap())
        .collect();
    assert_eq!(before, after, "nothing was replaced");
    assert!(!p
        .dir
        .path()
        .parent()
        .unwrap()
        .join("x.preset.toml")
        .exists());
    assert_eq!(save("mine-2.v1.preset.toml").0, 200);
    assert!(p.file("mine-2.v1.preset.toml").is_file());
    assert_eq!(
        save("mine-2.v1.preset.toml").0,
        200,
        "its own preset is replaced"
    );
}

/// The page's own default name is one Save takes.
#[test]
fn the_page_saves_under_a_name_save_takes() {
    let page = include_str!("../../src/cli/preview/page.html");
    assert!(page.contains(r#"id="preset-name" type="text" value="preview.preset.toml""#));
    let p = Preview::start(LOOK);
    p.events().final_frame();
    let (status, body) = p.request("POST", "/preset", &[], r#"{"file":"preview.preset.toml"}"#);
    assert_eq!(status, 200, "{body}");
}

/// The resident memory of process `pid`, in bytes.
fn rss(pid: u32) -> u64 {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).unwrap();
    let kb: u64 = status
        .lines()
        .find_map(|l| l.strip_prefix("VmRSS:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
        .unwrap();
    kb * 1024
}

/// Pages that open the event stream and never read cost the preview a bounded queue each
/// and are capped in number: past the cap they are refused with 503, the memory stays
/// bounded while frames keep coming, and a page that reads still gets its frames.
#[test]
fn event_streams_that_are_never_read_stay_bounded() {
    use std::io::{Read, Write};
    let p = Preview::start(LOOK);
    let mut page = p.events();
    page.final_frame();
    let mut silent = Vec::new();
    for _ in 0..40 {
        let mut s = std::net::TcpStream::connect(("127.0.0.1", p.port)).unwrap();
        let head = format!("GET /events HTTP/1.1\r\nHost: 127.0.0.1:{}\r\n\r\n", p.port);
        s.write_all(head.as_bytes()).unwrap();
        silent.push(s);
    }
    // Only the status line of each is read: the accepted pages read nothing more.
    let mut statuses = Vec::new();
    for s in &mut silent {
        s.set_read_timeout(Some(preview::PATIENCE)).unwrap();
        let mut start = [0u8; 12];
        s.read_exact(&mut start).unwrap();
        statuses.push(String::from_utf8_lossy(&start[9..]).to_string());
    }
    let refused = statuses.iter().filter(|s| *s == "503").count();
    assert_eq!(
        refused,
        40 - 15,
        "with the page, 16 follow; the others are refused: {statuses:?}"
    );
    let rss_start = rss(p.pid());
    for i in 0..60 {
        let body = format!(r#"{{"name":"gain","value":"0.{}"}}"#, 10 + i);
        assert_eq!(p.request("POST", "/set", &[], &body).0, 200);
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    assert_eq!(p.request("GET", "/", &[], "").0, 200);
    // A page that left frees its place once a write to it fails.
    drop(silent);
    let start = std::time::Instant::now();
    let mut ev = loop {
        assert!(start.elapsed() < preview::PATIENCE, "no place freed");
        p.request("POST", "/set", &[], r#"{"name":"gain","value":"0.69"}"#);
        if let Some(ev) = p.try_events() {
            break ev;
        }
        std::thread::sleep(std::time::Duration::from_millis(100));
    };
    let sig = ev.until("signature", |_| true);
    assert_eq!(sig["params"][0]["value"], "0.69");
    ev.final_frame();
    // The page that read all along gets the newest values too.
    page.until("signature", |s| s["params"][0]["value"] == "0.69");
    page.final_frame();
    let grown = rss(p.pid()).saturating_sub(rss_start);
    assert!(grown < 32 << 20, "the preview grew by {grown} bytes");
}

/// A relative texture file in `--set` on the command line resolves against the working
/// folder, as every command-line path does, in `render`, `swatch` and `preview` alike: each
/// shows the working folder's red `t.png`, not the graph folder's green one.
#[test]
fn a_relative_set_resolves_against_the_working_folder_everywhere() {
    let dir = tempfile::tempdir().unwrap();
    let sub = dir.path().join("sub");
    std::fs::create_dir(&sub).unwrap();
    let solid = |path: std::path::PathBuf, rgb: [u8; 3]| {
        image::RgbImage::from_pixel(4, 4, image::Rgb(rgb))
            .save(path)
            .unwrap()
    };
    solid(dir.path().join("t.png"), [255, 0, 0]);
    solid(sub.join("t.png"), [0, 255, 0]);
    solid(sub.join("none.png"), [0, 0, 255]);
    std::fs::write(
        sub.join("g.shade"),
        "shader g(texture tx = \"none.png\") {\n    out color Ci = image(tx, filter: nearest).outColor\n}\n",
    )
    .unwrap();
    std::fs::write(
        sub.join("scene.toml"),
        preview::RECIPE.replace("look.shade", "g.shade"),
    )
    .unwrap();
    let centre = |img: &image::RgbaImage| {
        let p = img.get_pixel(img.width() / 2, img.height() / 2);
        [p[0], p[1], p[2]]
    };
    let common = ["--set", "tx=t.png", "--allow-path", "."];
    for (args, out) in [
        (
            vec!["render", "sub/scene.toml", "--graph", "sub/g.shade"],
            "r.png",
        ),
        (vec!["swatch", "sub/g.shade"], "s.png"),
    ] {
        let out_args = ["-o", out];
        let all: Vec<&str> = args
            .iter()
            .chain(&common)
            .chain(&out_args)
            .copied()
            .collect();
        let run = Command::new(BIN)
            .args(&all)
            .current_dir(dir.path())
            .output()
            .unwrap();
        assert!(
            run.status.success(),
            "{all:?}: {}",
            String::from_utf8_lossy(&run.stderr)
        );
        let img = image::open(dir.path().join(out)).unwrap().into_rgba8();
        assert_eq!(centre(&img), [255, 0, 0], "{all:?}");
    }
    let args: Vec<&std::ffi::OsStr> = ["sub/scene.toml", "--graph", "sub/g.shade"]
        .iter()
        .chain(&common)
        .map(std::ffi::OsStr::new)
        .collect();
    let p = Preview::run(dir, &args);
    let frame = p.events().final_frame();
    assert_eq!(centre(&pixels(&frame)), [255, 0, 0], "preview");
}

/// Each bad edit is a 400 saying what is wrong, and the preview goes on serving.
#[test]
fn bad_light_camera_and_time_edits_are_refused_with_a_message() {
    let p = Preview::start(LOOK);
    let mut ev = p.events();
    ev.final_frame();
    let bad = [
        ("/light", r#"{"name":"moon","direction":[0,-1,0]}"#, "no light `moon` in the scene; its lights: `sun`"),
        ("/light", r#"{"name":"sun","position":[0,5,0]}"#, "`sun` is a directional light: it has no position; give its `direction` (the way its light travels)"),
        ("/light", r#"{"name":"sun","direction":[0,0,1e300]}"#, "`direction`: 1e300 is past 1e6: coordinates must be finite and within 1e6 of the origin"),
        ("/light", r#"{"name":"sun","direction":[0,0,0]}"#, "`direction` has no length: give the way the light travels"),
        ("/light", r#"{"name":"sun"}"#, "give `light sun` a `position` or a `direction` ([x, y, z])"),
        ("/light", r#"{"name":"sun","direction":[NaN,0,0]}"#, "the body is not JSON: expected value at line 1 column 28"),
        ("/light", r#"{"name":"sun","direction":[0,"inf",0]}"#, "`direction` must be three numbers, [x, y, z]"),
        ("/camera", r#"{"position":[1e39,0,0],"look_at":[0,0,0]}"#, "`position`: 1e39 is past 1e6: coordinates must be finite and within 1e6 of the origin"),
        ("/camera", r#"{"position":[0,1,4],"look_at":[0,1,4]}"#, "`position` and `look_at` are the same point: the camera would look nowhere"),
        ("/camera", r#"{"position":[0,1,4],"look_at":[0,1,0],"fov":500}"#, "`fov` 500 is outside 1..170 degrees"),
        ("/camera", r#"{"position":[0,1,4]}"#, "`look_at` is needed: three numbers, [x, y, z]"),
        ("/camera", r#"{"position": [0, 1, 4]"#, "the body is not JSON: EOF while parsing an object at line 1 column 22"),
        ("/time", r#"{"frame":3}"#, "the scene has no animation to scrub"),
        ("/graph", r#"{"index":5}"#, "no graph 5: the scene has 1 (0 to 0)"),
    ];
    for (path, body, want) in bad {
        let (status, got) = p.request("POST", path, &[], body);
        assert_eq!((status, got.as_str()), (400, want), "{path} {body}");
    }
    // Still serving: a good edit renders.
    let (status, body) = p.request(
        "POST",
        "/light",
        &[],
        r#"{"name":"sun","direction":[0.5,-1,0.6]}"#,
    );
    assert_eq!(status, 200, "{body}");
    let f = ev.until("frame", |f| f["change"] == "light");
    // The last pass was kept: a light re-shades it alone (only shadow rays), at full size.
    assert_eq!(f["pass"], f["passes"], "{f}");
}

#[test]
fn a_light_and_the_camera_move_in_memory_and_reset_view_restores_the_scene() {
    let p = Preview::start(LOOK);
    let mut ev = p.events();
    let sig = ev.until("signature", |_| true);
    let light = &sig["lights"][0];
    assert_eq!(
        (&light["name"], &light["kind"], &light["position"]),
        (
            &"sun".into(),
            &"directional".into(),
            &serde_json::Value::Null
        )
    );
    assert_eq!(
        rounded(&light["direction"]),
        [-0.3941, -0.7881, -0.4729],
        "unit"
    );
    let camera = &sig["camera"];
    assert_eq!(rounded(&camera["position"]), [0.0, 1.5, 4.5]);
    assert_eq!(rounded(&camera["look_at"]), [0.0, 0.8, 0.0]);
    assert_eq!(camera["fov"], 40.0);
    let base = ev.final_frame();
    assert_eq!(base["change"], "reload");
    // The sun from the other side: the ball's lit side and its shadow swap.
    let (status, _) = p.request(
        "POST",
        "/light",
        &[],
        r#"{"name":"sun","direction":[0.5,-1,0.6]}"#,
    );
    assert_eq!(status, 200);
    let sig = ev.until("signature", |_| true);
    assert_eq!(
        rounded(&sig["lights"][0]["direction"]),
        [0.3941, -0.7881, 0.4729]
    );
    let lit = ev.until("frame", |f| {
        f["change"] == "light" && f["pass"] == f["passes"]
    });
    assert_ne!(pixels(&lit), pixels(&base), "the light moved");
    // A camera inside the ball renders (its inner faces), as a camera passing through would.
    let inside = r#"{"position":[0,1,0.25],"look_at":[0,1,-1],"fov":60}"#;
    let (status, body) = p.request("POST", "/camera", &[], inside);
    assert_eq!(
        (status, body.as_str()),
        (
            200,
            r#"{"fov":60.0,"gen":3,"look_at":[0.0,1.0,-1.0],"position":[0.0,1.0,0.25]}"#
        )
    );
    let inner = ev.until("frame", |f| {
        f["change"] == "camera" && f["pass"] == f["passes"]
    });
    assert_ne!(pixels(&inner), pixels(&lit));
    // A save reloads from disk and keeps the hand's light and camera.
    save(&p.file("look.shade"), &format!("{LOOK}// saved again\n"));
    let reloaded = ev.until("frame", |f| {
        f["change"] == "reload" && f["pass"] == f["passes"]
    });
    assert_eq!(
        pixels(&reloaded),
        pixels(&inner),
        "the edits outlive a reload"
    );
    let (status, _) = p.request("POST", "/camera", &[], r#"{"reset":true}"#);
    assert_eq!(status, 200);
    let back = ev.until("frame", |f| {
        f["change"] == "camera" && f["pass"] == f["passes"]
    });
    assert_eq!(
        pixels(&back),
        pixels(&base),
        "Reset view: the scene's own camera and light"
    );
}

/// A JSON array of numbers to four decimals.
fn rounded(v: &serde_json::Value) -> Vec<f64> {
    let items = v.as_array().expect("an array");
    items
        .iter()
        .map(|x| (x.as_f64().unwrap() * 1e4).round() / 1e4)
        .collect()
}

/// The ball rising over ten frames at 10 fps, the graph reading `time()` too.
const RISING: &str = "
[animation]
frames = [0, 10]
fps = 10
[[animate]]
target = \"object.ball.translate\"
keys = [[0, [0.0, 1.0, 0.0]], [10, [0.0, 2.0, 0.0]]]
";

const TIMED: &str = "shader timed(float gain = 0.5) {
    out color Ci = rgb(clamp(luminance() * gain * 2.0), time(), 0.2)
}
";

fn animated() -> Preview {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("scene.toml"),
        format!("{}{RISING}", preview::RECIPE),
    )
    .unwrap();
    std::fs::write(dir.path().join("look.shade"), TIMED).unwrap();
    Preview::run(dir, &[std::ffi::OsStr::new("scene.toml")])
}

#[test]
fn the_time_scrubs_through_the_recipes_frames() {
    let p = animated();
    let mut ev = p.events();
    let sig = ev.until("signature", |_| true);
    assert_eq!(
        sig["timing"],
        serde_json::json!({"first": 0.0, "last": 10.0, "fps": 10.0})
    );
    let first = ev.final_frame();
    let (status, body) = p.request("POST", "/time", &[], r#"{"frame":99}"#);
    assert_eq!(
        (status, body.as_str()),
        (200, r#"{"frame":10.0,"gen":2}"#),
        "clamped to the range"
    );
    let last = ev.until("frame", |f| {
        f["change"] == "time" && f["pass"] == f["passes"]
    });
    assert_eq!(last["frame"], 10.0);
    let img = pixels(&last);
    // time() is 1 s at frame 10: green is full wherever the background is not.
    assert!(img.pixels().any(|p| p[1] == 255), "the graph sees the time");
    assert!(!pixels(&first).pixels().any(|p| p[1] == 255));
    assert_ne!(img, pixels(&first));
    p.request("POST", "/time", &[], r#"{"frame":0}"#);
    let again = ev.until("frame", |f| {
        f["change"] == "time" && f["pass"] == f["passes"]
    });
    assert_eq!(
        pixels(&again),
        pixels(&first),
        "frame 0 again, the same bytes"
    );
    let (status, body) = p.request("POST", "/time", &[], r#"{"frame":"x"}"#);
    assert_eq!((status, body.as_str()), (400, "`frame` must be a number"));
}

#[test]
fn the_clock_runs_the_animation_by_itself() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("scene.toml"),
        format!("{}{RISING}", preview::RECIPE),
    )
    .unwrap();
    std::fs::write(dir.path().join("look.shade"), TIMED).unwrap();
    let args = ["scene.toml", "--clock", "--day", "2"].map(std::ffi::OsStr::new);
    let p = Preview::run(dir, &args);
    let mut ev = p.events();
    let sig = ev.until("signature", |s| s["clock"] == 2.0);
    let frame = sig["frame"].as_f64().unwrap();
    // No request: the clock moves the time on by itself.
    ev.until("frame", |f| {
        f["change"] == "time" && f["frame"].as_f64() != Some(frame)
    });
    let (status, body) = p.request("POST", "/clock", &[], r#"{"on":false}"#);
    assert_eq!((status, body.as_str()), (200, r#"{"day":null}"#));
    let (status, body) = p.request("POST", "/clock", &[], r#"{"on":true,"day":-1}"#);
    assert_eq!(
        (status, body.as_str()),
        (400, "`day` must be a number of seconds, at least 0.1")
    );
}
