//! The page's routes. Nothing is served from disk: the page is compiled in and the images are
//! the renders themselves, so no request can reach a file, inside the scene's folders or out.
//! Requests must name this server as their `Host` (a page on another site that rebinds a
//! name to the loopback is refused), and a POST from a page of another origin is refused.

use std::io::Write;
use std::net::{TcpListener, TcpStream};
use std::sync::Arc;
use std::time::Duration;

use serde_json::{json, Value as Json};

use super::events::MAX_CLIENTS;
use super::http::{read_request, respond, start_events, Request};
use super::session::Session;
use super::{clock, edits};

const PAGE: &str = include_str!("page.html");

/// Who may be asked for: the bound address and, on the loopback, `localhost`.
pub struct Origin {
    pub hosts: Vec<String>,
}

impl Origin {
    fn allows_host(&self, host: Option<&str>) -> bool {
        host.is_some_and(|h| self.hosts.iter().any(|a| a == h))
    }

    fn allows_origin(&self, origin: Option<&str>) -> bool {
        match origin {
            None => true,
            Some(o) => self.hosts.iter().any(|h| o == format!("http://{h}")),
        }
    }
}

/// Answers requests until the process ends, one thread per connection.
pub fn serve(listener: TcpListener, session: Arc<Session>, origin: Arc<Origin>) {
    for stream in listener.incoming().flatten() {
        let (session, origin) = (session.clone(), origin.clone());
        std::thread::spawn(move || handle(stream, &session, &origin));
    }
}

fn handle(mut stream: TcpStream, session: &Session, origin: &Origin) {
    let _ = stream.set_read_timeout(Some(Duration::from_secs(10)));
    let req = match read_request(&mut stream) {
        Ok(r) => r,
        Err(e) => {
            let _ = respond(&mut stream, 400, "text/plain", e.as_bytes());
            return;
        }
    };
    if !origin.allows_host(req.header("host")) {
        let _ = respond(&mut stream, 403, "text/plain", b"unknown Host");
        return;
    }
    if req.method == "POST" && !origin.allows_origin(req.header("origin")) {
        let _ = respond(&mut stream, 403, "text/plain", b"cross-origin request");
        return;
    }
    let path = req.path.split('?').next().unwrap_or("");
    let answer = match (req.method.as_str(), path) {
        ("GET", "/") => Ok((200, "text/html; charset=utf-8", PAGE.as_bytes().to_vec())),
        ("GET", "/events") => return events(stream, session),
        ("POST", "/set") => post(&req, |v| {
            let name = v["name"].as_str().ok_or("name")?;
            let value = v["value"].as_str().ok_or("value")?;
            Ok(json!({"gen": session.set(name, value)}))
        }),
        ("POST", "/reset") => post(&req, |_| {
            session.reset();
            Ok(json!({}))
        }),
        ("POST", "/view") => post(&req, |v| {
            session.view(v["name"].as_str().map(str::to_string));
            Ok(json!({}))
        }),
        ("POST", "/preset") => post(&req, |v| {
            let file = v["file"].as_str().ok_or("file")?;
            let path = session.write_preset(file)?;
            Ok(json!({"path": path.display().to_string()}))
        }),
        ("POST", "/light") => post(&req, |v| {
            let (e, gen) = session.light(v)?;
            Ok(json!({
                "gen": gen,
                "name": e.name,
                "position": e.position.map(|p| p.to_array()),
                "direction": e.direction.map(|d| d.to_array()),
            }))
        }),
        ("POST", "/camera") => post(&req, |v| {
            if v.get("reset").and_then(Json::as_bool) == Some(true) {
                return Ok(json!({"gen": session.camera(None)}));
            }
            let e = edits::camera_edit(v)?;
            let gen = session.camera(Some(e));
            Ok(
                json!({"gen": gen, "position": e.position.to_array(), "look_at": e.look_at.to_array(), "fov": e.fov}),
            )
        }),
        ("POST", "/time") => post(&req, |v| {
            let frame = v["frame"].as_f64().ok_or("`frame` must be a number")?;
            let (frame, gen) = session.time(frame)?;
            Ok(json!({"gen": gen, "frame": frame}))
        }),
        ("POST", "/clock") => post(&req, |v| {
            let day = match (v["on"].as_bool(), &v["day"]) {
                (Some(false), _) => None,
                (Some(true), Json::Null) => Some(clock::REAL_DAY),
                (Some(true), d) => match d.as_f64() {
                    Some(d) if d.is_finite() && d >= 0.1 => Some(d),
                    _ => return Err("`day` must be a number of seconds, at least 0.1".into()),
                },
                (None, _) => return Err("`on` must be true or false".into()),
            };
            session.set_clock(day);
            Ok(json!({"day": day}))
        }),
        ("POST", "/graph") => post(&req, |v| {
            let index = v["index"]
                .as_u64()
                .ok_or("`index` must be a graph's number in the scene (from 0)")?;
            session.pick_graph(usize::try_from(index).unwrap_or(usize::MAX))?;
            Ok(json!({}))
        }),
        (
            _,
            "/" | "/events" | "/set" | "/reset" | "/view" | "/preset" | "/light" | "/camera"
            | "/time" | "/clock" | "/graph",
        ) => Err((405, "method not allowed".to_string())),
        _ => Err((404, format!("no such page: {path}"))),
    };
    let _ = match answer {
        Ok((status, ctype, body)) => respond(&mut stream, status, ctype, &body),
        Err((status, msg)) => respond(&mut stream, status, "text/plain", msg.as_bytes()),
    };
}

type Answer = Result<(u16, &'static str, Vec<u8>), (u16, String)>;

/// A JSON body in, a JSON answer out; a missing field or failed action is a 400 saying why.
fn post(req: &Request, act: impl FnOnce(&Json) -> Result<Json, String>) -> Answer {
    let v: Json = serde_json::from_slice(&req.body)
        .map_err(|e| (400, format!("the body is not JSON: {e}")))?;
    match act(&v) {
        Ok(out) => Ok((200, "application/json", out.to_string().into_bytes())),
        Err(e) => Err((400, e)),
    }
}

/// How long a write to a page may block: a page that reads nothing for that long is dropped
/// (its thread would otherwise wait for it forever).
const EVENT_WRITE_TIMEOUT: Duration = Duration::from_secs(5);

/// The event stream: every event of the session, a comment every 15 s so a dead page is
/// noticed (its write fails) and dropped; refused when [`MAX_CLIENTS`] pages follow already.
fn events(mut stream: TcpStream, session: &Session) {
    let Some(sub) = session.hub.subscribe() else {
        let why = format!("{MAX_CLIENTS} pages follow this preview already; close one");
        let _ = respond(&mut stream, 503, "text/plain", why.as_bytes());
        return;
    };
    if stream.set_write_timeout(Some(EVENT_WRITE_TIMEOUT)).is_err()
        || start_events(&mut stream).is_err()
    {
        return;
    }
    loop {
        let msg = sub
            .next(Duration::from_secs(15))
            .unwrap_or_else(|| ": keep-alive\n\n".into());
        if stream
            .write_all(msg.as_bytes())
            .and_then(|_| stream.flush())
            .is_err()
        {
            return;
        }
    }
}
