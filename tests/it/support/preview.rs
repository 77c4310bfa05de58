//! A `shadetree preview` process on a small scene in a temporary folder, and a client for its
//! HTTP routes and event stream (shared by the preview's CLI and browser tests).

#![allow(dead_code)]

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

pub const BIN: &str = env!("CARGO_BIN_EXE_shadetree");

/// Waits longer than any render here takes on a loaded machine; nothing is timed.
pub const PATIENCE: Duration = Duration::from_secs(120);

/// A lit sphere on a plane, small so each pass is quick.
pub const RECIPE: &str = r#"
width = 48
height = 32
spp = 4
background = [0.2, 0.2, 0.2]
[shading]
graph = "look.shade"
[[object]]
name = "ball"
shape = "sphere"
radius = 1.0
translate = [0.0, 1.0, 0.0]
[[object]]
name = "ground"
shape = "plane"
size = [8.0]
[[light]]
name = "sun"
type = "directional"
direction = [-0.5, -1.0, -0.6]
intensity = 1.0
[camera]
position = [0.0, 1.5, 4.5]
look_at = [0.0, 0.8, 0.0]
fov = 40
"#;

/// The graph: a two-tone ramp on the light with a `gain` slider.
pub const LOOK: &str = "/// Two tones on the light.
shader look(float gain = 0.5, color lit = #e0a040) {
    let tone = clamp(luminance() * gain * 2.0)
    let base = lerp(rgb(0.05, 0.05, 0.3), lit, tone)
    out color Ci = base
}
";

pub struct Preview {
    pub dir: tempfile::TempDir,
    pub url: String,
    pub port: u16,
    child: Child,
}

impl Drop for Preview {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

impl Preview {
    /// Writes the scene (with `look` as its graph) and starts the preview on a free port.
    pub fn start(look: &str) -> Preview {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("scene.toml"), RECIPE).unwrap();
        std::fs::write(dir.path().join("look.shade"), look).unwrap();
        let scene = dir.path().join("scene.toml");
        Preview::run(dir, &[scene.as_os_str()])
    }

    /// `shadetree preview ARGS --port 0` run in `dir`.
    pub fn run(dir: tempfile::TempDir, args: &[&std::ffi::OsStr]) -> Preview {
        let mut child = Command::new(BIN)
            .arg("preview")
            .args(args)
            .args(["--port", "0"])
            .current_dir(dir.path())
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .expect("the binary runs");
        let mut line = String::new();
        BufReader::new(child.stdout.take().unwrap())
            .read_line(&mut line)
            .unwrap();
        let url = line
            .trim()
            .strip_prefix("preview: ")
            .unwrap_or_else(|| panic!("no address printed: {line:?}"))
            .to_string();
        let port = url
            .trim_end_matches('/')
            .rsplit(':')
            .next()
            .unwrap()
            .parse()
            .unwrap();
        Preview {
            dir,
            url,
            port,
            child,
        }
    }

    /// The preview process's id.
    pub fn pid(&self) -> u32 {
        self.child.id()
    }

    pub fn file(&self, name: &str) -> PathBuf {
        self.dir.path().join(name)
    }

    /// A request with `Host` set as a browser would; returns the status and body.
    pub fn request(
        &self,
        method: &str,
        path: &str,
        headers: &[(&str, &str)],
        body: &str,
    ) -> (u16, String) {
        let mut s = TcpStream::connect(("127.0.0.1", self.port)).unwrap();
        let mut head = format!(
            "{method} {path} HTTP/1.1\r\nContent-Length: {}\r\n",
            body.len()
        );
        if !headers.iter().any(|(k, _)| k.eq_ignore_ascii_case("host")) {
            head.push_str(&format!("Host: 127.0.0.1:{}\r\n", self.port));
        }
        for (k, v) in headers {
            head.push_str(&format!("{k}: {v}\r\n"));
        }
        head.push_str("\r\n");
        s.write_all(head.as_bytes()).unwrap();
        s.write_all(body.as_bytes()).unwrap();
        let mut out = String::new();
        s.read_to_string(&mut out).unwrap();
        let status = out[9..12].parse().unwrap();
        let body = out
            .split_once("\r\n\r\n")
            .map_or("", |(_, b)| b)
            .to_string();
        (status, body)
    }

    pub fn events(&self) -> Events {
        self.try_events().expect("the event stream is served")
    }

    /// The event stream, or `None` when the preview refuses it (too many pages follow it).
    pub fn try_events(&self) -> Option<Events> {
        let mut s = TcpStream::connect(("127.0.0.1", self.port)).unwrap();
        write!(
            s,
            "GET /events HTTP/1.1\r\nHost: 127.0.0.1:{}\r\n\r\n",
            self.port
        )
        .unwrap();
        s.set_read_timeout(Some(PATIENCE)).unwrap();
        let mut r = BufReader::new(s);
        let mut line = String::new();
        r.read_line(&mut line).unwrap();
        if !line.starts_with("HTTP/1.1 200") {
            return None;
        }
        while r.read_line(&mut line).unwrap() > 0 && line != "\r\n" {
            line.clear();
        }
        Some(Events(r))
    }
}

/// The page's event stream.
pub struct Events(BufReader<TcpStream>);

impl Events {
    /// The next event: its kind and JSON data.
    pub fn next(&mut self) -> (String, serde_json::Value) {
        let (mut kind, mut data) = (String::new(), String::new());
        loop {
            let mut line = String::new();
            assert!(self.0.read_line(&mut line).unwrap() > 0, "the stream ended");
            let line = line.trim_end();
            if let Some(k) = line.strip_prefix("event: ") {
                kind = k.to_string();
            } else if let Some(d) = line.strip_prefix("data: ") {
                data = d.to_string();
            } else if line.is_empty() && !kind.is_empty() {
                return (kind, serde_json::from_str(&data).unwrap());
            }
        }
    }

    /// Skips to the next event of `kind` matching `want`.
    pub fn until(
        &mut self,
        kind: &str,
        want: impl Fn(&serde_json::Value) -> bool,
    ) -> serde_json::Value {
        let start = Instant::now();
        loop {
            assert!(start.elapsed() < PATIENCE, "no `{kind}` event came");
            let (k, v) = self.next();
            if k == kind && want(&v) {
                return v;
            }
        }
    }

    /// The next frame of the last pass.
    pub fn final_frame(&mut self) -> serde_json::Value {
        self.until("frame", |f| f["pass"] == f["passes"])
    }
}

/// A frame's image, decoded.
pub fn pixels(frame: &serde_json::Value) -> image::RgbaImage {
    use base64::Engine;
    let png = base64::engine::general_purpose::STANDARD
        .decode(frame["png"].as_str().unwrap())
        .unwrap();
    image::load_from_memory(&png).unwrap().into_rgba8()
}

/// Writes `path` through a temporary file renamed over it, as editors save.
pub fn save(path: &Path, text: &str) {
    let tmp = path.with_extension("saving");
    std::fs::write(&tmp, text).unwrap();
    std::fs::rename(&tmp, path).unwrap();
}
