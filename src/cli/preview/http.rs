//! Just enough HTTP/1.1 for a page on the loopback: one request per connection, bounded
//! header and body sizes, `Connection: close` on every answer but the event stream.

use std::io::{self, BufRead, BufReader, Read, Write};

/// Larger requests are refused: the page sends a few short JSON bodies.
const MAX_HEADER: usize = 16 * 1024;
const MAX_BODY: usize = 64 * 1024;

#[derive(Debug, PartialEq)]
pub struct Request {
    pub method: String,
    pub path: String,
    pub headers: Vec<(String, String)>,
    pub body: Vec<u8>,
}

impl Request {
    /// A header's value (names compare without case).
    pub fn header(&self, name: &str) -> Option<&str> {
        self.headers
            .iter()
            .find(|(n, _)| n.eq_ignore_ascii_case(name))
            .map(|(_, v)| v.as_str())
    }
}

/// Reads one request; the error says what was wrong with it.
pub fn read_request(stream: impl Read) -> Result<Request, String> {
    let mut r = BufReader::new(stream.take((MAX_HEADER + MAX_BODY) as u64));
    let mut lines = Vec::new();
    let mut size = 0;
    loop {
        let mut line = String::new();
        let n = r.read_line(&mut line).map_err(|e| e.to_string())?;
        size += n;
        if n == 0 || size > MAX_HEADER {
            return Err("the request's header is cut short or too long".into());
        }
        let line = line.trim_end_matches(['\r', '\n']).to_string();
        if line.is_empty() {
            break;
        }
        lines.push(line);
    }
    let first = lines.first().ok_or("an empty request")?;
    let mut parts = first.split(' ');
    let (Some(method), Some(path), Some(_)) = (parts.next(), parts.next(), parts.next()) else {
        return Err(format!("`{first}` is not an HTTP request line"));
    };
    let headers: Vec<(String, String)> = lines[1..]
        .iter()
        .filter_map(|l| l.split_once(':'))
        .map(|(n, v)| (n.trim().to_string(), v.trim().to_string()))
        .collect();
    let mut req = Request {
        method: method.to_string(),
        path: path.to_string(),
        headers,
        body: Vec::new(),
    };
    let len: usize = match req.header("content-length") {
        Some(v) => v.parse().map_err(|_| format!("Content-Length `{v}`"))?,
        None => 0,
    };
    if len > MAX_BODY {
        return Err(format!(
            "a {len}-byte body is over the {MAX_BODY}-byte limit"
        ));
    }
    req.body = vec![0; len];
    r.read_exact(&mut req.body).map_err(|e| e.to_string())?;
    Ok(req)
}

fn reason(status: u16) -> &'static str {
    match status {
        200 => "OK",
        400 => "Bad Request",
        403 => "Forbidden",
        404 => "Not Found",
        405 => "Method Not Allowed",
        503 => "Service Unavailable",
        _ => "Error",
    }
}

/// A complete answer.
pub fn respond(mut w: impl Write, status: u16, ctype: &str, body: &[u8]) -> io::Result<()> {
    write!(
        w,
        "HTTP/1.1 {status} {}\r\nContent-Type: {ctype}\r\nContent-Length: {}\r\n\
         Cache-Control: no-store\r\nX-Content-Type-Options: nosniff\r\nConnection: close\r\n\r\n",
        reason(status),
        body.len()
    )?;
    w.write_all(body)?;
    w.flush()
}

/// The head of an event stream; events follow as they come.
pub fn start_events(mut w: impl Write) -> io::Result<()> {
    w.write_all(
        b"HTTP/1.1 200 OK\r\nContent-Type: text/event-stream\r\nCache-Control: no-store\r\n\
          Connection: keep-alive\r\n\r\n",
    )?;
    w.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_post_is_read_with_its_body() {
        let raw = b"POST /set HTTP/1.1\r\nHost: 127.0.0.1:1\r\ncontent-length: 5\r\n\r\nhello";
        let r = read_request(&raw[..]).unwrap();
        assert_eq!(r.method, "POST");
        assert_eq!(r.path, "/set");
        assert_eq!(r.header("Content-Length"), Some("5"));
        assert_eq!(r.body, b"hello");
    }

    #[test]
    fn oversized_and_broken_requests_are_refused() {
        let big = format!(
            "POST / HTTP/1.1\r\nContent-Length: {}\r\n\r\n",
            MAX_BODY + 1
        );
        assert!(read_request(big.as_bytes())
            .unwrap_err()
            .contains("over the"));
        assert!(read_request(&b"GET /\r\n\r\n"[..]).is_err());
        assert!(read_request(&b"GET / HTTP/1.1\r\n"[..]).is_err());
        let long = format!("GET / HTTP/1.1\r\nX: {}\r\n\r\n", "a".repeat(MAX_HEADER));
        assert!(read_request(long.as_bytes()).is_err());
    }
}
