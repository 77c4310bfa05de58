//! `shadetree lsp` driven like an editor drives it: Content-Length framed JSON-RPC over the
//! real binary's stdin and stdout.

use crate::support::limits;

use serde_json::{json, Value};
use std::io::{BufRead, BufReader, Read, Write};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::mpsc::{channel, Receiver};
use std::time::Duration;

/// A guard against a server that stops answering (the test fails instead of hanging); the
/// answers themselves come in milliseconds.
const HANG: Duration = Duration::from_secs(120);

struct Editor {
    child: Child,
    stdin: ChildStdin,
    from_server: Receiver<Value>,
    next_id: i64,
    /// Notifications received while waiting for something else.
    seen: Vec<Value>,
}

fn read_frame(r: &mut impl BufRead) -> Option<Value> {
    let mut length = None;
    loop {
        let mut line = String::new();
        if r.read_line(&mut line).ok()? == 0 {
            return None;
        }
        let line = line.trim_end();
        if line.is_empty() {
            break;
        }
        if let Some(v) = line.strip_prefix("Content-Length: ") {
            length = v.parse::<usize>().ok();
        }
    }
    let mut body = vec![0; length?];
    r.read_exact(&mut body).ok()?;
    serde_json::from_slice(&body).ok()
}

impl Editor {
    fn start() -> Editor {
        let mut child = Command::new(env!("CARGO_BIN_EXE_shadetree"))
            .arg("lsp")
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("start shadetree lsp");
        let stdin = child.stdin.take().unwrap();
        let mut stdout = BufReader::new(child.stdout.take().unwrap());
        let (tx, rx) = channel();
        std::thread::spawn(move || {
            while let Some(v) = read_frame(&mut stdout) {
                if tx.send(v).is_err() {
                    break;
                }
            }
        });
        Editor {
            child,
            stdin,
            from_server: rx,
            next_id: 1,
            seen: Vec::new(),
        }
    }

    fn send_raw(&mut self, body: &[u8]) {
        write!(self.stdin, "Content-Length: {}\r\n\r\n", body.len()).unwrap();
        self.stdin.write_all(body).unwrap();
        self.stdin.flush().unwrap();
    }

    fn notify(&mut self, method: &str, params: Value) {
        let m = json!({"jsonrpc": "2.0", "method": method, "params": params});
        self.send_raw(m.to_string().as_bytes());
    }

    /// Sends a request and waits for its answer (the whole response object).
    fn request(&mut self, method: &str, params: Value) -> Value {
        let id = self.next_id;
        self.next_id += 1;
        let m = json!({"jsonrpc": "2.0", "id": id, "method": method, "params": params});
        self.send_raw(m.to_string().as_bytes());
        loop {
            let v = self.from_server.recv_timeout(HANG).expect("an answer");
            if v["id"] == json!(id) {
                return v;
            }
            self.seen.push(v);
        }
    }

    /// The next diagnostics published for `uri`.
    fn diagnostics(&mut self, uri: &str) -> Vec<Value> {
        let matches = |v: &Value| {
            v["method"] == "textDocument/publishDiagnostics" && v["params"]["uri"] == uri
        };
        if let Some(i) = self.seen.iter().position(matches) {
            let v = self.seen.remove(i);
            return v["params"]["diagnostics"].as_array().unwrap().clone();
        }
        loop {
            let v = self.from_server.recv_timeout(HANG).expect("diagnostics");
            if matches(&v) {
                return v["params"]["diagnostics"].as_array().unwrap().clone();
            }
            self.seen.push(v);
        }
    }

    /// `shutdown`, `exit`: the exit code and stderr.
    fn finish(mut self) -> (i32, String) {
        let r = self.request("shutdown", Value::Null);
        assert_eq!(r["result"], Value::Null, "{r}");
        self.notify("exit", Value::Null);
        drop(self.stdin);
        let mut err = String::new();
        self.child
            .stderr
            .take()
            .unwrap()
            .read_to_string(&mut err)
            .unwrap();
        let code = self.child.wait().unwrap().code().unwrap_or(-1);
        assert!(!err.contains("panicked"), "the server panicked:\n{err}");
        (code, err)
    }
}

fn uri_of(path: &std::path::Path) -> String {
    format!("file://{}", path.display()).replace(' ', "%20")
}

fn open(ed: &mut Editor, uri: &str, text: &str) {
    ed.notify(
        "textDocument/didOpen",
        json!({"textDocument": {"uri": uri, "languageId": "shade", "version": 1, "text": text}}),
    );
}

fn at(uri: &str, line: u32, character: u32) -> Value {
    json!({"textDocument": {"uri": uri}, "position": {"line": line, "character": character}})
}

fn initialized(root: &std::path::Path) -> Editor {
    let mut ed = Editor::start();
    let r = ed.request(
        "initialize",
        json!({"processId": null, "rootUri": uri_of(root), "capabilities": {}}),
    );
    let caps = &r["result"]["capabilities"];
    assert_eq!(caps["hoverProvider"], true, "{r}");
    assert_eq!(caps["definitionProvider"], true, "{r}");
    assert_eq!(caps["documentSymbolProvider"], true, "{r}");
    assert_eq!(caps["positionEncoding"], "utf-16", "{r}");
    assert_eq!(caps["textDocumentSync"]["change"], 1, "{r}");
    ed.notify("initialized", json!({}));
    ed
}

/// The mistake is in the editor's buffer, not in the file on disk (which is fine): the
/// column counts UTF-16 units (`𝄞` is two, `é` one).
const BROKEN: &str = "shader toon(float scale = 2.0) {
    let lit = clamp(luminance())
    let tone = ramp(lit, interpolation: none) { 0: #000000, 0.5: #ffffff }
    out color Ci = tone /* 𝄞é */ * scale + unknownName
}
";

#[test]
fn diagnostics_hover_completion_definition_like_an_editor() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("my toon.shade");
    std::fs::write(
        &file,
        "shader toon() {\n    out color Ci = rgb(1, 0, 0)\n}\n",
    )
    .unwrap();
    let uri = uri_of(&file);
    let mut ed = initialized(dir.path());

    open(&mut ed, &uri, BROKEN);
    let diags = ed.diagnostics(&uri);
    assert_eq!(diags.len(), 1, "{diags:?}");
    let d = &diags[0];
    // 43 characters come before the name (the terminal's 1-based column 44), 44 UTF-16 units
    // (`𝄞` is two): the editor's 0-based column.
    let col = "    out color Ci = tone /* 𝄞é */ * scale + "
        .encode_utf16()
        .count() as u64;
    assert_eq!(col, 44);
    assert_eq!(
        d["range"],
        json!({"start": {"line": 3, "character": col}, "end": {"line": 3, "character": col + 11}})
    );
    assert_eq!(d["severity"], 1);
    assert_eq!(d["source"], "shadetree");
    // The message and code are `shadetree check`'s for the same text saved.
    let saved = dir.path().join("saved.shade");
    std::fs::write(&saved, BROKEN).unwrap();
    let check = std::process::Command::new(env!("CARGO_BIN_EXE_shadetree"))
        .arg("check")
        .arg(&saved)
        .output()
        .unwrap();
    let printed = String::from_utf8(check.stderr).unwrap();
    let message = d["message"].as_str().unwrap();
    let first = message.lines().next().unwrap();
    let code = d["code"].as_str().unwrap();
    assert!(
        printed.starts_with(&format!("error[{code}]: {first}\n")),
        "{printed}\nvs {message}"
    );
    assert!(first.starts_with("unknown name `unknownName`"), "{message}");
    assert!(printed.contains(":4:44\n"), "{printed}");

    // Hover on `ramp`: the reference `shadetree nodes ramp` prints.
    let r = ed.request("textDocument/hover", at(&uri, 2, 16));
    let value = r["result"]["contents"]["value"].as_str().unwrap();
    let nodes = std::process::Command::new(env!("CARGO_BIN_EXE_shadetree"))
        .args(["nodes", "ramp"])
        .output()
        .unwrap();
    let reference = String::from_utf8(nodes.stdout).unwrap();
    assert_eq!(
        value
            .replacen("```text\n", "", 1)
            .replacen("```\n\n", "\n", 1),
        reference
    );
    assert_eq!(
        r["result"]["range"],
        json!({"start": {"line": 2, "character": 15}, "end": {"line": 2, "character": 19}})
    );

    // Completion after `ramp(`: its ports, in the registry's order, as `name: `.
    let edited = BROKEN.replace("    out color", "    let more = ramp(\n    out color");
    ed.notify(
        "textDocument/didChange",
        json!({"textDocument": {"uri": uri, "version": 2}, "contentChanges": [{"text": edited}]}),
    );
    let r = ed.request("textDocument/completion", at(&uri, 3, 20));
    let items = r["result"].as_array().unwrap();
    let ports: Vec<(&str, &str)> = items
        .iter()
        .filter(|i| i["kind"] == 5)
        .map(|i| {
            (
                i["label"].as_str().unwrap(),
                i["insertText"].as_str().unwrap(),
            )
        })
        .collect();
    assert_eq!(
        ports,
        [
            ("t", "t: "),
            ("interpolation", "interpolation: "),
            ("colorGain", "colorGain: "),
            ("colorOffset", "colorOffset: "),
            ("alphaGain", "alphaGain: "),
            ("alphaOffset", "alphaOffset: "),
            ("invert", "invert: "),
            ("alphaIsLuminance", "alphaIsLuminance: "),
        ]
    );
    let labels: Vec<&str> = items.iter().map(|i| i["label"].as_str().unwrap()).collect();
    for name in ["lit", "tone", "scale", "clamp", "toon"] {
        assert!(labels.contains(&name), "{name} in {labels:?}");
    }
    // Not the binding being written: `more` cannot be its own value.
    assert!(!labels.contains(&"more"), "{labels:?}");

    // Definition of `tone` (used on the `out` line) is its `let`, two lines up.
    let r = ed.request("textDocument/definition", at(&uri, 4, 20));
    assert_eq!(r["result"]["uri"], uri);
    assert_eq!(
        r["result"]["range"],
        json!({"start": {"line": 2, "character": 8}, "end": {"line": 2, "character": 12}})
    );

    // A frame that is not JSON is logged; the next request is answered.
    ed.send_raw(b"this is not JSON");
    let r = ed.request("textDocument/hover", at(&uri, 1, 15));
    assert!(
        r["result"]["contents"]["value"]
            .as_str()
            .unwrap()
            .starts_with("```text\nclamp — "),
        "{r}"
    );
    let (code, err) = ed.finish();
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains(
            "shadetree lsp: ignored a message that is not JSON (16 bytes: `this is not JSON`)"
        ),
        "{err}"
    );
}

#[test]
fn imports_resolve_through_open_buffers_and_the_path_policy() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("lib")).unwrap();
    let paper = dir.path().join("lib/paper.shade");
    // On disk the import is fine; the editor's unsaved buffer has a mistake.
    std::fs::write(
        &paper,
        "shader paper(float grain = 1.0) {\n    out color Ci = rgb(grain, grain, grain)\n}\n",
    )
    .unwrap();
    let main = dir.path().join("main.shade");
    let main_text = "import \"lib/paper.shade\"\n\nshader main(float k = 0.5) {\n    let g = paper(0.25)\n    out color Ci = ramp(k, interpolation: linear) { 0: g, 1: #ffffff }\n}\n";
    let (paper_uri, main_uri) = (uri_of(&paper), uri_of(&main));
    let mut ed = initialized(dir.path());
    open(
        &mut ed,
        &paper_uri,
        "shader paper(float grain = 1.0) {\n    out color Ci = rgb(grain, grain, nope)\n}\n",
    );
    open(&mut ed, &main_uri, main_text);
    let diags = ed.diagnostics(&main_uri);
    assert_eq!(diags.len(), 1, "{diags:?}");
    let d = &diags[0];
    assert_eq!(
        d["range"],
        json!({"start": {"line": 0, "character": 7}, "end": {"line": 0, "character": 24}})
    );
    let message = d["message"].as_str().unwrap();
    let place = format!("in {}:2:38: unknown name `nope`", paper.display());
    assert!(message.starts_with(&place), "{message}");
    let related = &d["relatedInformation"][0]["location"];
    assert_eq!(related["uri"], paper_uri);
    assert_eq!(
        related["range"],
        json!({"start": {"line": 1, "character": 37}, "end": {"line": 1, "character": 41}})
    );

    // The imported shader's name, and the import's path.
    let r = ed.request("textDocument/definition", at(&main_uri, 3, 14));
    assert_eq!(r["result"]["uri"], paper_uri, "{r}");
    assert_eq!(
        r["result"]["range"],
        json!({"start": {"line": 0, "character": 7}, "end": {"line": 0, "character": 12}})
    );
    let r = ed.request("textDocument/definition", at(&main_uri, 0, 12));
    assert_eq!(r["result"]["uri"], paper_uri, "{r}");
    assert_eq!(
        r["result"]["range"]["start"],
        json!({"line": 0, "character": 0})
    );
    let r = ed.request("textDocument/hover", at(&main_uri, 3, 14));
    assert_eq!(
        r["result"]["contents"]["value"],
        "```shade\nshader paper(float grain = 1.0)\n```\n"
    );

    // An enum port's values after `interpolation: `.
    let edited = main_text.replace("interpolation: linear", "interpolation: ");
    ed.notify(
        "textDocument/didChange",
        json!({"textDocument": {"uri": main_uri, "version": 2}, "contentChanges": [{"text": edited}]}),
    );
    let r = ed.request("textDocument/completion", at(&main_uri, 4, 42));
    let labels: Vec<&str> = r["result"]
        .as_array()
        .unwrap()
        .iter()
        .map(|i| i["label"].as_str().unwrap())
        .collect();
    assert_eq!(
        labels,
        [
            "none",
            "linear",
            "exponentialUp",
            "exponentialDown",
            "smooth",
            "bump",
            "spike",
            "ease",
            "bspline",
            "cardinal"
        ]
    );

    // Symbols: the import, then the shader with its parameter and bindings.
    let r = ed.request(
        "textDocument/documentSymbol",
        json!({"textDocument": {"uri": main_uri}}),
    );
    let syms = r["result"].as_array().unwrap();
    let names: Vec<(&str, i64)> = syms
        .iter()
        .map(|s| (s["name"].as_str().unwrap(), s["kind"].as_i64().unwrap()))
        .collect();
    assert_eq!(names, [("lib/paper.shade", 1), ("main", 12)]);
    let children: Vec<&str> = syms[1]["children"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["name"].as_str().unwrap())
        .collect();
    assert_eq!(children, ["k", "g", "Ci"]);

    // Leaving without `shutdown` is exit code 1, as the protocol says.
    ed.notify("exit", Value::Null);
    let status = ed.child.wait().unwrap();
    assert_eq!(status.code(), Some(1));
}

/// One message framed as an editor frames it.
fn framed(m: &Value) -> String {
    let body = m.to_string();
    format!("Content-Length: {}\r\n\r\n{body}", body.len())
}

/// The frames of a server's whole output.
fn frames_of(mut out: &[u8]) -> Vec<Value> {
    std::iter::from_fn(|| read_frame(&mut out)).collect()
}

/// Each kind of bad frame, then a good message: the server logs the bad one to the editor
/// and answers the good one. The run is capped in memory and time, so a length of 2^64 or
/// 100 GB that were allocated or waited for fail the test.
#[test]
fn after_each_bad_frame_the_next_message_is_answered() {
    let dir = tempfile::tempdir().unwrap();
    let doc = dir.path().join("doc.shade");
    let uri = uri_of(&doc);
    let body = json!({"jsonrpc": "2.0", "id": 99, "method": "x"}).to_string();
    let bad = [
        format!("\r\n{body}"),
        format!("Content-Length: ten\r\n\r\n{body}"),
        format!("Content-Length: -5\r\n\r\n{body}"),
        format!("Content-Length: 18446744073709551616\r\n\r\n{body}"),
        format!("Content-Length: 99999999999\r\n\r\n{body}"),
        format!("Content-Length: 5\r\n{body}"),
        format!("Content-Length: 10\r\n\r\n{body}"),
    ];
    let request = |id: usize, method: &str, params: Value| {
        framed(&json!({"jsonrpc": "2.0", "id": id, "method": method, "params": params}))
    };
    let notify = |method: &str, params: Value| {
        framed(&json!({"jsonrpc": "2.0", "method": method, "params": params}))
    };
    let symbols = json!({"textDocument": {"uri": uri}});
    let mut input = bad[0].clone();
    input += &request(
        1,
        "initialize",
        json!({"processId": null, "capabilities": {}}),
    );
    input += &notify("initialized", json!({}));
    input += &bad[1];
    input += &notify(
        "textDocument/didOpen",
        json!({"textDocument": {"uri": uri, "languageId": "shade", "version": 1,
            "text": "shader s(float k = 1) {\n    out color Ci = rgb(k, k, k)\n}\n"}}),
    );
    for (i, b) in bad[2..].iter().enumerate() {
        input += b;
        input += &request(2 + i, "textDocument/documentSymbol", symbols.clone());
    }
    // A length too long for what follows: the messages it ran into are read all the same.
    input += "Content-Length: 900\r\n\r\n{}";
    let last = 2 + bad.len() - 2;
    input += &request(last, "shutdown", Value::Null);
    input += &notify("exit", Value::Null);
    let stdin = dir.path().join("stdin");
    std::fs::write(&stdin, &input).unwrap();

    let mut cmd = Command::new("sh");
    cmd.args(["-c", "exec \"$0\" lsp < \"$1\""])
        .arg(env!("CARGO_BIN_EXE_shadetree"))
        .arg(&stdin)
        .current_dir(dir.path());
    let out = limits::spawn_capped(cmd);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{err}");
    let frames = frames_of(&out.stdout);
    let answered: Vec<i64> = frames.iter().filter_map(|f| f["id"].as_i64()).collect();
    assert_eq!(
        answered,
        (1..=last as i64).collect::<Vec<_>>(),
        "{frames:?}"
    );
    for f in frames
        .iter()
        .filter(|f| f["id"].as_i64().is_some_and(|i| i > 1))
    {
        assert!(f.get("error").is_none(), "{f}");
    }
    let second = frames.iter().find(|f| f["id"] == 2).unwrap();
    assert_eq!(second["result"][0]["name"], "s", "the document was opened");
    let logged: Vec<&str> = frames
        .iter()
        .filter(|f| f["method"] == "window/logMessage")
        .map(|f| f["params"]["message"].as_str().unwrap())
        .collect();
    assert_eq!(
        logged,
        [
            "shadetree lsp: ignored a message without `Content-Length`".to_string(),
            "shadetree lsp: ignored `Content-Length` is not a number of bytes: `ten`".into(),
            "shadetree lsp: ignored `Content-Length` is not a number of bytes: `-5`".into(),
            "shadetree lsp: ignored a message of 18446744073709551616 bytes, over the limit of 67108864 (skipped unread)".into(),
            "shadetree lsp: ignored a message of 99999999999 bytes, over the limit of 67108864 (skipped unread)".into(),
            format!("shadetree lsp: ignored not a header: `{body}Content-Length: 132`"),
            "shadetree lsp: ignored a message that is not JSON (10 bytes: `{\"id\":99,\"`): EOF while parsing a string at line 1 column 10".into(),
            "shadetree lsp: ignored the input ended inside a message body (151 of 900 bytes)".into(),
        ],
        "{frames:?}"
    );
}

/// A huge length is refused at once: the server does not wait for 100 GB that never come
/// before answering the editor's next request.
#[test]
fn a_huge_length_is_not_waited_for() {
    let mut ed = initialized(std::path::Path::new(env!("CARGO_MANIFEST_DIR")));
    ed.stdin
        .write_all(b"Content-Length: 99999999999\r\n\r\n{}")
        .unwrap();
    let r = ed.request(
        "textDocument/documentSymbol",
        json!({"textDocument": {"uri": "file:///none.shade"}}),
    );
    assert_eq!(r["result"], Value::Null, "{r}");
    assert_eq!(
        ed.seen[0]["params"]["message"],
        "shadetree lsp: ignored a message of 99999999999 bytes, over the limit of 67108864 (skipped unread)"
    );
    let (code, err) = ed.finish();
    assert_eq!(code, 0, "{err}");
}

/// A document's folder may be read while it is open and no longer once it is closed: an
/// import from folder A of a file in folder B is refused, allowed while a document of B is
/// open, refused again after it closes, and the refused file's text is never quoted.
#[test]
fn a_closed_document_no_longer_opens_its_folder() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("A"), dir.path().join("B"));
    std::fs::create_dir(&a).unwrap();
    std::fs::create_dir(&b).unwrap();
    std::fs::write(b.join("secret.shade"), "password = hunter2\n").unwrap();
    let a_uri = uri_of(&a.join("a.shade"));
    let b_uri = uri_of(&b.join("b.shade"));
    let mut ed = initialized(&a);
    open(&mut ed, &a_uri, "import \"../B/secret.shade\"\n");
    let refused = ed.diagnostics(&a_uri);
    open(
        &mut ed,
        &b_uri,
        "shader b() {\n    out color Ci = #ffffff\n}\n",
    );
    let allowed = ed.diagnostics(&a_uri);
    ed.notify(
        "textDocument/didClose",
        json!({"textDocument": {"uri": b_uri}}),
    );
    let again = ed.diagnostics(&a_uri);
    let text = |d: &[Value]| serde_json::to_string(d).unwrap();
    let outside = format!(
        "is outside the folders this job may read; pass `--allow-path {}`",
        b.canonicalize().unwrap().display()
    );
    assert!(text(&refused).contains(&outside), "{}", text(&refused));
    assert!(
        !text(&allowed).contains("outside the folders"),
        "{}",
        text(&allowed)
    );
    assert!(text(&again).contains(&outside), "{}", text(&again));
    for d in [&refused, &again] {
        assert!(!text(d).contains("hunter2"), "{}", text(d));
    }
    let (code, err) = ed.finish();
    assert_eq!(code, 0, "{err}");
}
