//! Hostile and careless input, one test per class: each runs the real binary under a memory
//! cap in a job folder beside an `outside` folder, and asserts the exit code, the message,
//! that nothing outside was touched and that no output was left behind.

use crate::support::limits;

use limits::{run_capped, snapshot};
use std::path::{Path, PathBuf};

/// A job folder (`job/`, the working directory) and a folder beside it (`outside/`) holding a
/// secret, a texture and a `.shade` library.
struct Sandbox {
    _dir: tempfile::TempDir,
    job: PathBuf,
    outside: PathBuf,
}

const SECRET: &str = "shader leaked() { out float x = 1 } // TOP SECRET LINE\n";

fn sandbox() -> Sandbox {
    let dir = tempfile::tempdir().unwrap();
    let job = dir.path().join("job");
    let outside = dir.path().join("outside");
    std::fs::create_dir_all(&job).unwrap();
    std::fs::create_dir_all(&outside).unwrap();
    std::fs::write(outside.join("lib.shade"), SECRET).unwrap();
    std::fs::write(outside.join("secret.txt"), "TOP SECRET LINE\n").unwrap();
    std::fs::write(outside.join("victim.png"), "precious").unwrap();
    write_png(&outside.join("tex.png"), 2, 2);
    Sandbox {
        _dir: dir,
        job,
        outside,
    }
}

impl Sandbox {
    fn write(&self, name: &str, text: &str) -> PathBuf {
        let p = self.job.join(name);
        std::fs::write(&p, text).unwrap();
        p
    }

    /// Runs shadetree in the job folder; checks nothing outside changed. Returns (code, stderr).
    fn run(&self, args: &[&str]) -> (i32, String) {
        let before = snapshot(&self.outside);
        let out = run_capped(&self.job, args);
        assert_eq!(snapshot(&self.outside), before, "outside was touched");
        let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
        assert!(!stderr.contains("panicked"), "{stderr}");
        (out.status.code().unwrap_or(-1), stderr)
    }

    /// The job folder holds exactly these names.
    fn job_holds(&self, names: &[&str]) {
        let mut got: Vec<String> = snapshot(&self.job).into_iter().map(|(n, _)| n).collect();
        got.sort();
        let mut want: Vec<String> = names.iter().map(|s| s.to_string()).collect();
        want.sort();
        assert_eq!(got, want, "files in the job folder");
    }
}

/// A tiny valid recipe (8 x 8, 1 spp, one box) with `extra` appended.
fn recipe(extra: &str) -> String {
    format!(
        "width = 8\nheight = 8\nspp = 1\n{extra}\n[[object]]\nshape = \"box\"\n\
         [camera]\nposition = [0, 0, 5]\nlook_at = [0, 0, 0]\n"
    )
}

/// A PNG file: signature, IHDR of `w x h` 8-bit grey, one IDAT of 1x1's worth, IEND.
fn png_bytes(w: u32, h: u32, idat: &[u8]) -> Vec<u8> {
    fn crc(data: &[u8]) -> u32 {
        let mut c = 0xffff_ffffu32;
        for &b in data {
            c ^= b as u32;
            for _ in 0..8 {
                c = if c & 1 != 0 {
                    0xedb8_8320 ^ (c >> 1)
                } else {
                    c >> 1
                };
            }
        }
        !c
    }
    fn chunk(out: &mut Vec<u8>, kind: &[u8; 4], data: &[u8]) {
        out.extend((data.len() as u32).to_be_bytes());
        let mut body = kind.to_vec();
        body.extend(data);
        out.extend(&body);
        out.extend(crc(&body).to_be_bytes());
    }
    let mut out = b"\x89PNG\r\n\x1a\n".to_vec();
    let mut ihdr = Vec::new();
    ihdr.extend(w.to_be_bytes());
    ihdr.extend(h.to_be_bytes());
    ihdr.extend([8, 0, 0, 0, 0]);
    chunk(&mut out, b"IHDR", &ihdr);
    chunk(&mut out, b"IDAT", idat);
    chunk(&mut out, b"IEND", &[]);
    out
}

/// A real 8-bit grey PNG through the zlib stored-block format (no compression needed).
fn write_png(path: &Path, w: u32, h: u32) {
    let mut raw = Vec::new();
    for _ in 0..h {
        raw.push(0u8);
        raw.extend(std::iter::repeat_n(128u8, w as usize));
    }
    let mut z = vec![0x78, 0x01, 1];
    z.extend((raw.len() as u16).to_le_bytes());
    z.extend((!(raw.len() as u16)).to_le_bytes());
    z.extend(&raw);
    let (mut a, mut b) = (1u32, 0u32);
    for &x in &raw {
        a = (a + x as u32) % 65521;
        b = (b + a) % 65521;
    }
    z.extend(((b << 16) | a).to_be_bytes());
    std::fs::write(path, png_bytes(w, h, &z)).unwrap();
}

// ---- outside reads ------------------------------------------------------------------------

#[test]
fn an_import_outside_the_job_is_refused_and_never_quoted() {
    let s = sandbox();
    s.write(
        "a.shade",
        "import \"../outside/lib.shade\"\nshader a() { out float x = 1 }\n",
    );
    let (code, err) = s.run(&["check", "a.shade"]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("error[E0301]"), "{err}");
    assert!(
        err.contains("is outside the folders this job may read; pass `--allow-path"),
        "{err}"
    );
    assert!(!err.contains("TOP SECRET"), "{err}");
    s.job_holds(&["a.shade"]);
}

#[test]
fn a_texture_outside_the_job_is_refused_by_check_and_test() {
    let s = sandbox();
    s.write(
        "t.shade",
        "shader t() { out color Ci = image(\"../outside/tex.png\").outColor }\n\
         test \"grey\" { expect t.Ci == rgb(0.2, 0.2, 0.2) within 1 }\n",
    );
    for cmd in ["check", "test"] {
        let (code, err) = s.run(&[cmd, "t.shade"]);
        assert_eq!(code, 1, "{cmd}: {err}");
        assert!(
            err.contains("texture `") && err.contains("is outside the folders this graph may read"),
            "{cmd}: {err}"
        );
    }
    // --allow-path lifts it.
    let dir = s.outside.display().to_string();
    let (code, err) = s.run(&["check", "t.shade", "--allow-path", &dir]);
    assert_eq!(code, 0, "{err}");
}

#[test]
fn gltf_buffer_uris_leaving_the_folder_are_refused() {
    let s = sandbox();
    std::fs::write(s.outside.join("b.bin"), [0u8; 36]).unwrap();
    for uri in ["../outside/b.bin", "%2e%2e/outside/b.bin", "/etc/passwd"] {
        let gltf = format!(
            r#"{{"asset":{{"version":"2.0"}},"buffers":[{{"uri":"{uri}","byteLength":36}}]}}"#
        );
        s.write("s.gltf", &gltf);
        let (code, err) = s.run(&["render", "s.gltf", "-o", "out.png"]);
        assert_eq!(code, 1, "{uri}: {err}");
        assert!(
            err.contains("cannot read buffer 0: ") && err.contains("is outside the folders"),
            "{uri}: {err}"
        );
        s.job_holds(&["s.gltf"]);
    }
}

#[test]
fn a_recipe_gltf_or_height_field_outside_is_refused() {
    let s = sandbox();
    s.write(
        "r.toml",
        &recipe("gltf = \"../outside/scene.gltf\"\noutput = \"o.png\""),
    );
    std::fs::write(
        s.outside.join("scene.gltf"),
        r#"{"asset":{"version":"2.0"}}"#,
    )
    .unwrap();
    let (code, err) = s.run(&["render", "r.toml"]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("is outside the folders this job may read"),
        "{err}"
    );
    let hf =
        "output = \"o.png\"\n[[object]]\nshape = \"heightfield\"\nimage = \"../outside/tex.png\"";
    s.write("r.toml", &recipe(hf));
    let (code, err) = s.run(&["render", "r.toml"]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("is outside the folders this job may read"),
        "{err}"
    );
    s.job_holds(&["r.toml"]);
}

// ---- outside writes and device outputs ----------------------------------------------------

#[test]
fn a_recipe_output_outside_its_folder_is_refused_unless_o_overrides() {
    let s = sandbox();
    for out in ["../outside/victim.png", "/tmp/../OUTSIDE-shadetree.png"] {
        s.write("r.toml", &recipe(&format!("output = \"{out}\"")));
        let (code, err) = s.run(&["render", "r.toml"]);
        assert_eq!(code, 2, "{err}");
        assert!(
            err.contains("the folder of the file that names it; give the output with -o"),
            "{err}"
        );
        s.job_holds(&["r.toml"]);
    }
    assert!(!Path::new("/tmp/OUTSIDE-shadetree.png").exists());
    let (code, err) = s.run(&["render", "r.toml", "-o", "mine.png", "--quiet"]);
    assert_eq!(code, 0, "{err}");
    s.job_holds(&["r.toml", "mine.png"]);
}

#[test]
fn outputs_onto_a_pipe_a_symlink_or_a_read_only_file_are_refused() {
    let s = sandbox();
    s.write("r.toml", &recipe(""));
    let fifo = s.job.join("fifo.png");
    let c = std::ffi::CString::new(fifo.to_str().unwrap()).unwrap();
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o644) }, 0);
    std::os::unix::fs::symlink(s.outside.join("victim.png"), s.job.join("link.png")).unwrap();
    let ro = s.write("ro.png", "keep me");
    let mut perm = std::fs::metadata(&ro).unwrap().permissions();
    perm.set_readonly(true);
    std::fs::set_permissions(&ro, perm).unwrap();
    let cases = [
        ("fifo.png", "is not a regular file (it is a pipe)"),
        ("link.png", "is not a regular file (it is a symbolic link)"),
        ("ro.png", "is read-only; it is not replaced"),
    ];
    for (target, message) in cases {
        let (code, err) = s.run(&["render", "r.toml", "-o", target]);
        assert_eq!(code, 2, "{target}: {err}");
        assert!(err.contains(message), "{target}: {err}");
    }
    assert_eq!(std::fs::read_to_string(&ro).unwrap(), "keep me");
    s.job_holds(&["r.toml", "fifo.png", "link.png", "ro.png"]);
}

#[test]
fn png_and_exr_onto_one_file_several_frames_onto_one_name_and_wrong_extensions() {
    let s = sandbox();
    s.write("r.toml", &recipe(""));
    let cases: [(&[&str], &str); 4] = [
        (
            &["-o", "a.png", "--exr", "./a.png"],
            "-o and --exr name the same file",
        ),
        (
            &["-o", "same.png", "--frames", "1..3"],
            "several frames need `####` in the name",
        ),
        (
            &["-o", "a.exr"],
            "-o `a.exr`: the file name must end in .png",
        ),
        (
            &["--exr", "a.png"],
            "--exr `a.png`: the file name must end in .exr",
        ),
    ];
    for (flags, message) in cases {
        let mut args = vec!["render", "r.toml"];
        args.extend(flags);
        let (code, err) = s.run(&args);
        assert_eq!(code, 2, "{flags:?}: {err}");
        assert!(err.contains(message), "{flags:?}: {err}");
    }
    s.job_holds(&["r.toml"]);
}

// ---- device inputs ------------------------------------------------------------------------

#[test]
fn devices_are_never_read() {
    let s = sandbox();
    s.write(
        "imp.shade",
        "import \"/dev/zero\"\nshader a() { out float x = 1 }\n",
    );
    s.write("p.toml", "graph = \"/dev/zero\"\n");
    s.write(
        "s.gltf",
        r#"{"asset":{"version":"2.0"},"buffers":[{"uri":"/dev/zero","byteLength":4}]}"#,
    );
    let cases: [(&[&str], &str); 3] = [
        (
            &["check", "imp.shade"],
            "`/dev/zero` is not a regular file (it is a device)",
        ),
        (
            &["eval", "p.toml"],
            "`/dev/zero` is not a regular file (it is a device)",
        ),
        (
            &["render", "s.gltf", "-o", "o.png"],
            "`/dev/zero` is not a regular file (it is a device)",
        ),
    ];
    for (args, message) in cases {
        let mut args = args.to_vec();
        args.extend(["--allow-path", "/dev"]);
        let (code, err) = s.run(&args);
        assert_eq!(code, 1, "{args:?}: {err}");
        assert!(err.contains(message), "{args:?}: {err}");
    }
    s.job_holds(&["imp.shade", "p.toml", "s.gltf"]);
}

// ---- memory bombs -------------------------------------------------------------------------

#[test]
fn a_decompression_bomb_is_refused_from_its_header() {
    let s = sandbox();
    // 16000 x 16000 declared; the pixels are never decoded.
    std::fs::write(
        s.job.join("bomb.png"),
        png_bytes(16000, 16000, &[0x78, 0x01]),
    )
    .unwrap();
    s.write(
        "b.shade",
        "shader b() { out color Ci = image(\"bomb.png\").outColor }\n",
    );
    let (code, err) = s.run(&["check", "b.shade"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("(16000 x 16000): 256000000 is over the limit of 67108864 pixels of one image; pass --no-limits"),
        "{err}"
    );
    s.job_holds(&["bomb.png", "b.shade"]);
}

#[test]
fn huge_procedural_shapes_are_refused_before_they_are_built() {
    let s = sandbox();
    let shapes = [
        ("shape = \"plane\"\nsubdivisions = 4294967295", "a plane of"),
        (
            "shape = \"sphere\"\nsegments = 100000\nrings = 100000",
            "a sphere of 20000000000 triangles",
        ),
        (
            "shape = \"lathe\"\nsegments = 4294967295\nprofile = [[0, 0], [1, 1]]",
            "a lathe of 8589934590 triangles",
        ),
        (
            "shape = \"water\"\nresolution = 100000",
            "a water of 20000000000 triangles",
        ),
    ];
    for (shape, message) in shapes {
        s.write(
            "r.toml",
            &recipe(&format!("output = \"o.png\"\n[[object]]\n{shape}")),
        );
        let (code, err) = s.run(&["render", "r.toml"]);
        assert_eq!(code, 2, "{shape}: {err}");
        assert!(err.contains(message), "{shape}: {err}");
        assert!(
            err.contains("triangles of one procedural shape; pass --no-limits"),
            "{err}"
        );
        s.job_holds(&["r.toml"]);
    }
}

// ---- non-finite numbers -------------------------------------------------------------------

#[test]
fn nan_time_fps_and_fov_are_refused() {
    let s = sandbox();
    s.write("r.toml", &recipe(""));
    let (code, err) = s.run(&["render", "r.toml", "-o", "o.png", "--time", "NaN"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("--time must be a finite number of seconds, not NaN"),
        "{err}"
    );
    for (extra, message) in [
        (
            "[animation]\nfps = nan",
            "fps must be a positive number, not NaN",
        ),
        (
            "[animation]\nfps = 0.0",
            "fps must be a positive number, not 0",
        ),
        ("[animation]\nframes = [5, 1]", "frames 5..1 run backwards"),
    ] {
        s.write("r.toml", &recipe(extra));
        let (code, err) = s.run(&["render", "r.toml", "-o", "o####.png"]);
        assert_eq!(code, 2, "{extra}: {err}");
        assert!(err.contains(message), "{extra}: {err}");
    }
    let fov = "width = 8\nheight = 8\n[[object]]\nshape = \"box\"\n[camera]\nposition = [0, 0, 5]\nfov = nan\n";
    s.write("r.toml", fov);
    let (code, err) = s.run(&["render", "r.toml", "-o", "o.png"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("camera fov must be between 0 and 180 degrees, not NaN"),
        "{err}"
    );
    s.job_holds(&["r.toml"]);
}

// ---- closed pipe --------------------------------------------------------------------------

#[test]
fn a_closed_stderr_pipe_ends_quietly_with_the_errors_exit_code() {
    let s = sandbox();
    let many: String = (0..2000).map(|i| format!("let x{i} = nope{i}\n")).collect();
    s.write(
        "bad.shade",
        &format!("shader b() {{\n{many} out float x = 1\n}}\n"),
    );
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    let mut cmd = std::process::Command::new(env!("CARGO_BIN_EXE_shadetree"));
    cmd.args(["check", "bad.shade"]).current_dir(&s.job);
    cmd.stderr(writer);
    let out = spawn_capped_keep_stderr(cmd);
    assert_eq!(out.status.code(), Some(1), "{:?}", out.status);
    s.job_holds(&["bad.shade"]);
}

/// Like `spawn_capped` but leaving the caller's stderr in place.
fn spawn_capped_keep_stderr(mut cmd: std::process::Command) -> std::process::Output {
    use std::os::unix::process::CommandExt;
    unsafe {
        cmd.pre_exec(|| {
            let cap = limits::MEMORY_CAP;
            let lim = libc::rlimit {
                rlim_cur: cap,
                rlim_max: cap,
            };
            libc::setrlimit(libc::RLIMIT_AS, &lim);
            Ok(())
        });
    }
    cmd.stdin(std::process::Stdio::null());
    cmd.stdout(std::process::Stdio::null());
    let status = cmd.status().expect("run shadetree");
    std::process::Output {
        status,
        stdout: Vec::new(),
        stderr: Vec::new(),
    }
}

// ---- each budget --------------------------------------------------------------------------

#[test]
fn every_budget_refuses_before_work_starts_and_no_limits_lifts_it() {
    let s = sandbox();
    s.write("r.toml", &recipe(""));
    let cases: [(&[&str], &str); 6] = [
        (
            &["--width", "100000", "--height", "100000"],
            "a 100000 x 100000 frame: 10000000000 is over the limit of 268435456 pixels per frame",
        ),
        (
            &["--spp", "100000"],
            "--spp: 100000 is over the limit of 4096 samples per pixel",
        ),
        (
            &["--spp", "0"],
            "samples per pixel (--spp or `spp =`) must be at least 1",
        ),
        (
            &["--threads", "100000"],
            "--threads: 100000 is over the limit of 1024 threads",
        ),
        (
            &["--frames", "1..1000000"],
            "frames 1..1000000: 1000000 is over the limit of 100000 frames per call",
        ),
        (&["--fps", "NaN"], "--fps must be positive"),
    ];
    for (flags, message) in cases {
        let mut args = vec!["render", "r.toml", "-o", "o####.png"];
        args.extend(flags);
        let (code, err) = s.run(&args);
        assert_eq!(code, 2, "{flags:?}: {err}");
        assert!(err.contains(message), "{flags:?}: {err}");
    }
    let light =
        "[[light]]\nname = \"a\"\ntype = \"rect\"\nposition = [0, 2, 0]\nsamples = 4294967295";
    s.write("r.toml", &recipe(light));
    let (code, err) = s.run(&["render", "r.toml", "-o", "o.png"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("light 'a' samples: 4294967295 is over the limit of 4096 light samples; pass --no-limits if you mean it"),
        "{err}"
    );
    s.job_holds(&["r.toml"]);
    // --no-limits lets a sound job through that a limit would refuse: 5000 spp on 1 pixel.
    s.write("r.toml", &recipe(""));
    let args = [
        "render", "r.toml", "-o", "o.png", "--width", "1", "--height", "1",
    ];
    let (code, err) = s.run(&[&args[..], &["--spp", "5000", "--no-limits", "--quiet"]].concat());
    assert_eq!(code, 0, "{err}");
    s.job_holds(&["r.toml", "o.png"]);
}

// ---- glTF data-level faults ---------------------------------------------------------------

#[test]
fn gltf_faults_that_render_faithfully_warn_and_the_rest_fail() {
    let s = sandbox();
    let gltf = |min: &str, matrix: &str| {
        format!(
            r#"{{"asset":{{"version":"2.0"}},"scene":0,"scenes":[{{"nodes":[0]}}],
            "nodes":[{{"mesh":0,"matrix":{matrix}}}],
            "meshes":[{{"primitives":[{{"attributes":{{"POSITION":0}}}}]}}],
            "accessors":[{{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3",
              "min":{min},"max":[1,1,0]}}],
            "bufferViews":[{{"buffer":0,"byteLength":36}}],
            "buffers":[{{"byteLength":36,
              "uri":"data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"}}]}}"#
        )
    };
    let shear = "[1,0,0,0, 0.5,1,0,0, 0,0,1,0, 0,0,0,1]";
    s.write("s.gltf", &gltf("[-5,-5,-5]", shear));
    let (code, err) = s.run(&[
        "render", "s.gltf", "-o", "o.png", "--width", "8", "--height", "8",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("warning: mesh 0") && err.contains("POSITION declares min [-5, -5, -5] / max [1, 1, 0] but the positions span [0, 0, 0] .. [1, 1, 0]; the positions are used"),
        "{err}"
    );
    assert!(
        err.contains("warning: node 0 'node_0': matrix has shear (it is not translation, rotation and scale); rendered as given"),
        "{err}"
    );
    s.job_holds(&["s.gltf", "o.png"]);
    std::fs::remove_file(s.job.join("o.png")).unwrap();
    let flat = "[1,0,0,0, 0,0,0,0, 0,0,1,0, 0,0,0,1]";
    s.write("s.gltf", &gltf("[0,0,0]", flat));
    let (code, err) = s.run(&["render", "s.gltf", "-o", "o.png"]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("matrix is singular (it flattens the node to nothing)"),
        "{err}"
    );
    s.job_holds(&["s.gltf"]);
}

// ---- diagnostics on hostile text ----------------------------------------------------------

#[test]
fn a_million_character_name_is_echoed_shortened() {
    let s = sandbox();
    let name = "q".repeat(1_000_000);
    s.write(
        "long.shade",
        &format!("shader a() {{\n out float y = {name}\n}}\n"),
    );
    let start = std::time::Instant::now();
    let (code, err) = s.run(&["check", "long.shade"]);
    let took = start.elapsed();
    assert_eq!(code, 1, "{}", &err[..err.len().min(400)]);
    assert!(
        err.starts_with(&format!(
            "error[E0201]: unknown name `{}...` (1000000 characters)\n --> long.shade:2:16\n",
            "q".repeat(32)
        )),
        "{}",
        &err[..err.len().min(400)]
    );
    assert!(err.len() < 2000, "{} bytes of diagnostics", err.len());
    eprintln!("checked a 1M-character name in {took:?}");
    s.job_holds(&["long.shade"]);
}

#[test]
fn decoder_errors_are_plain_words() {
    let s = sandbox();
    std::fs::write(s.job.join("bad.png"), png_bytes(2, 2, b"not zlib at all")).unwrap();
    s.write(
        "b.shade",
        "shader b() { out color Ci = image(\"bad.png\").outColor }\n",
    );
    let (code, err) = s.run(&["check", "b.shade"]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("/job/bad.png: the PNG data is corrupt or truncated\n"),
        "{err}"
    );
    assert!(
        !err.contains("ChunkType") && !err.contains("Format error"),
        "{err}"
    );
}

#[test]
fn gif_and_gen_write_only_regular_files_and_decode_inside_the_budget() {
    let s = sandbox();
    write_png(&s.job.join("f.png"), 2, 2);
    std::os::unix::fs::symlink(s.outside.join("victim.png"), s.job.join("link.png")).unwrap();
    std::os::unix::fs::symlink(s.outside.join("victim.png"), s.job.join("link.gif")).unwrap();
    let symlink = "is not a regular file (it is a symbolic link)";
    for args in [
        &["gif", "f.png", "-o", "link.gif"][..],
        &["gen", "sunset", "f.png", "-o", "link.png", "--hue", "10"],
    ] {
        // An output that cannot be replaced is a usage error, as for `render`.
        let (code, err) = s.run(args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(symlink), "{args:?}: {err}");
    }
    std::fs::write(
        s.job.join("bomb.png"),
        png_bytes(16000, 16000, &[0x78, 0x01]),
    )
    .unwrap();
    let over = "(16000 x 16000): 256000000 is over the limit of 67108864 pixels of one image";
    for args in [
        &["gif", "bomb.png", "-o", "o.gif"][..],
        &["gen", "sunset", "bomb.png", "-o", "o.png", "--hue", "10"],
        &["palette", "bomb.png", "--colors", "2"],
    ] {
        let (code, err) = s.run(args);
        assert_ne!(code, 0, "{args:?}: {err}");
        assert!(err.contains(over), "{args:?}: {err}");
    }
    s.job_holds(&["f.png", "link.png", "link.gif", "bomb.png"]);
}

// ---- fuzz findings --------------------------------------------------------------------------

/// Found by the json fuzz target: a truncated JSON graph ending in a multi-byte character made
/// serde's byte column land inside it, and the location code sliced the text there.
#[test]
fn a_json_error_inside_a_multibyte_character_is_located_not_a_panic() {
    let s = sandbox();
    let bytes = std::fs::read(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("fuzz/corpus/json/crash-column-inside-a-character.json"),
    )
    .unwrap();
    std::fs::write(s.job.join("g.json"), bytes).unwrap();
    let (code, err) = s.run(&["eval", "g.json"]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("g.json:1:"), "{err}");
    s.job_holds(&["g.json"]);
}

// ---- outputs against inputs, budgets of the generators, decoders, the project root --------

/// The job folder with two grey PNG frames, a graph with a colour parameter `c`, and a tile
/// that is a copy of `a.png`.
fn frames_sandbox() -> Sandbox {
    let s = sandbox();
    write_png(&s.job.join("a.png"), 4, 4);
    write_png(&s.job.join("b.png"), 4, 4);
    s.write(
        "g.shade",
        "shader g(color c = rgb(0.5, 0.5, 0.5)) { out color Ci = c }\n",
    );
    std::fs::create_dir(s.job.join("t")).unwrap();
    write_png(&s.job.join("t/tone_1.png"), 4, 4);
    s
}

#[test]
fn an_output_never_replaces_an_input_of_the_same_command() {
    let s = frames_sandbox();
    let before = snapshot(&s.job);
    let cases: &[&[&str]] = &[
        &["gif", "a.png", "b.png", "-o", "b.png"],
        &["synth", "a.png", "-o", "./a.png", "--goal", "0.5"],
        &["gen", "sunset", "a.png", "-o", "t/../a.png", "--hue", "10"],
        &[
            "gen", "sunset", "a.png", "-o", "b.png", "--mask", "b.png", "--value", "0.1",
        ],
        &["tones", "a.png", "t/tone_1.png", "-o", "t"],
        &["composite", "g.shade", "--layer", "c=a.png", "-o", "a.png"],
        &["merge", "a.png", "-o", "a.png"],
        &[
            "palette", "a.png", "--colors", "1", "--preset", "g.shade", "--map", "c", "-o",
            "g.shade",
        ],
    ];
    for args in cases {
        let (code, err) = s.run(args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(
            err.contains("is also an input of this command"),
            "{args:?}: {err}"
        );
    }
    assert_eq!(snapshot(&s.job), before, "an input was touched");
}

#[test]
fn every_command_exits_2_for_an_output_it_cannot_replace() {
    let s = frames_sandbox();
    s.write("r.toml", &recipe(""));
    s.write(
        "m.ma",
        "//Maya ASCII 2024 scene\ncreateNode lambert -n \"paint\";\n",
    );
    let victim = s.outside.join("victim.png");
    for name in [
        "link.png",
        "link.gif",
        "link.glb",
        "link.toml",
        "link.shade",
    ] {
        std::os::unix::fs::symlink(&victim, s.job.join(name)).unwrap();
    }
    for dir in ["tones", "tam", "gallery"] {
        std::fs::create_dir(s.job.join(dir)).unwrap();
    }
    std::os::unix::fs::symlink(&victim, s.job.join("tones/tone_0.png")).unwrap();
    std::os::unix::fs::symlink(&victim, s.job.join("tam/tone_0.png")).unwrap();
    std::os::unix::fs::symlink(&victim, s.job.join("gallery/index.html")).unwrap();
    let cases: &[&[&str]] = &[
        &["render", "r.toml", "-o", "link.png"],
        &["render", "r.toml", "-o", "/dev/null"],
        &[
            "swatch", "g.shade", "-o", "link.png", "--width", "8", "--height", "8",
        ],
        &[
            "composite",
            "g.shade",
            "--layer",
            "c=a.png",
            "-o",
            "link.png",
        ],
        &["merge", "a.png", "-o", "link.png"],
        &["gif", "a.png", "-o", "link.gif"],
        &["gif", "a.png", "-o", "/dev/null"],
        &["gen", "strokes", "-o", "link.png", "--size", "16"],
        &[
            "gen", "charcoal", "-o", "tones", "--size", "16", "--tones", "2",
        ],
        &["gen", "tam", "-o", "tam", "--size", "16", "--tones", "2"],
        &["gen", "flower", "-o", "link.glb"],
        &["gen", "edgemap", "-o", "link.png", "--size", "16"],
        &["gen", "sunset", "a.png", "-o", "link.png", "--hue", "10"],
        &["tones", "a.png", "b.png", "-o", "tones"],
        &["synth", "a.png", "-o", "link.png", "--goal", "0.5"],
        &[
            "palette",
            "a.png",
            "--colors",
            "1",
            "--preset",
            "g.shade",
            "--map",
            "c",
            "-o",
            "link.toml",
        ],
        &["import", "maya", "m.ma", "-o", "link.shade"],
        &["import", "maya", "m.ma", "-o", "/dev/null"],
        &["gallery", "t", "-o", "gallery"],
    ];
    for args in cases {
        let (code, err) = s.run(args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains("error"), "{args:?}: {err}");
    }
    assert_eq!(std::fs::read(&victim).unwrap(), b"precious");
}

#[test]
fn the_generators_and_synth_are_budgeted_before_work() {
    let s = sandbox();
    write_png(&s.job.join("a.png"), 64, 64);
    // The header claims 8192 x 8192; the budget refuses it before a pixel is decoded.
    std::fs::write(s.job.join("big.png"), png_bytes(8192, 8192, &[0x78, 0x01])).unwrap();
    let cases: &[(&[&str], &str)] = &[
        (
            &["gen", "edgemap", "--size", "8192", "--petals", "32", "-o", "e.png"],
            "gen edgemap: 32 strips of 4096 x 8192 px: 1073741824 is over the limit of 268435456 pixels per frame",
        ),
        (
            &["gen", "charcoal", "--size", "100000", "-o", "c"],
            "9 textures of 100000 x 100000 px: 90000000000 is over the limit",
        ),
        (
            &["gen", "tam", "--size", "65536", "-o", "tam"],
            "8 textures of 65536 x 65536 px",
        ),
        (
            &["synth", "a.png", "-o", "o.png", "--goal", "0.5", "--iterations", "1000000000"],
            "synth of a 64 x 64 image with a 5 px kernel, 1000000000 passes: 102400000000000 is over the limit of 100000000000 kernel taps of one filter run",
        ),
        (
            &["synth", "big.png", "-o", "o.png", "--goal", "0.5", "--kernel", "1025"],
            "synth of a 8192 x 8192 image with a 1025 px kernel, 1 passes",
        ),
        (
            &["synth", "a.png", "-o", "o.png", "--goal", "0.5", "--kernel", "100001"],
            "kernel size 100001 is invalid",
        ),
    ];
    for (args, want) in cases {
        let (code, err) = s.run(args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(want), "{args:?}: {err}");
    }
    s.job_holds(&["a.png", "big.png"]);
    // --no-limits lifts the work budget (a small image, so it finishes).
    let (code, err) = s.run(&[
        "synth",
        "a.png",
        "-o",
        "o.png",
        "--goal",
        "0.5",
        "--iterations",
        "30",
        "--no-limits",
    ]);
    assert_eq!(code, 0, "{err}");
}

#[test]
fn a_truncated_jpeg_is_refused_by_palette_and_gif() {
    let s = sandbox();
    // Large enough that a third of it ends inside the scan data, past the header's tables.
    let img = image::RgbImage::from_fn(256, 256, |x, y| {
        image::Rgb([x as u8, y as u8, (x ^ y) as u8])
    });
    let mut bytes = Vec::new();
    img.write_to(
        &mut std::io::Cursor::new(&mut bytes),
        image::ImageFormat::Jpeg,
    )
    .unwrap();
    std::fs::write(s.job.join("cut.jpg"), &bytes[..bytes.len() / 3]).unwrap();
    for args in [
        &["palette", "cut.jpg", "--colors", "2"][..],
        &["gif", "cut.jpg", "-o", "o.gif"][..],
    ] {
        let (code, err) = s.run(args);
        assert_eq!(code, 1, "{args:?}: {err}");
        assert!(
            err.contains("cannot decode `cut.jpg`: the JPEG file is truncated"),
            "{args:?}: {err}"
        );
    }
    s.job_holds(&["cut.jpg"]);
}

#[test]
fn a_gltf_that_places_no_mesh_says_so() {
    let s = sandbox();
    // Accessor data outside its declared range, no scene and no mesh (as the glTF-Validator
    // corpus's `out_of_range_elements_float.gltf`): nothing to draw.
    s.write(
        "s.gltf",
        r#"{"asset":{"version":"2.0"},
            "buffers":[{"byteLength":4,"uri":"data:application/octet-stream;base64,AAAgQQ=="}],
            "bufferViews":[{"buffer":0,"byteLength":4}],
            "accessors":[{"bufferView":0,"componentType":5126,"count":1,"type":"SCALAR","min":[0],"max":[1]}]}"#,
    );
    let (code, err) = s.run(&[
        "render", "s.gltf", "-o", "o.png", "--width", "8", "--height", "8",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("the scene places no mesh (0 mesh(es) in the file, 0 node(s) in its scene): the frame shows only the background"),
        "{err}"
    );
}

#[test]
fn files_read_below_their_project_root_not_the_working_folder() {
    let s = sandbox();
    std::fs::create_dir(s.job.join("sub")).unwrap();
    s.write("lib.shade", "shader lib() { out float x = 0.5 }\n");
    s.write(
        "sub/a.shade",
        "import \"../lib.shade\"\nshader a() { out float y = lib().x }\n",
    );
    // Without a project file only the file's own folder opens, wherever shadetree runs.
    let (code, err) = s.run(&["check", "sub/a.shade"]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("is outside the folders this job may read"),
        "{err}"
    );
    // A shadetree.toml above it makes its folder the root.
    s.write("shadetree.toml", "");
    let (code, err) = s.run(&["check", "sub/a.shade"]);
    assert_eq!(code, 0, "{err}");
    // Run from the folder above job/ and outside/, the working folder is no root: the job's
    // project does not reach outside/.
    s.write(
        "b.shade",
        "import \"../outside/lib.shade\"\nshader b() { out float y = 1 }\n",
    );
    let parent = s.job.parent().unwrap();
    let out = run_capped(parent, &["check", "job/b.shade"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("is outside the folders this job may read"),
        "{err}"
    );
    assert!(!err.contains("TOP SECRET"), "{err}");
}
