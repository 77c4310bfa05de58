//! The wire: `Content-Length` framed JSON-RPC messages on stdin and stdout.
//!
//! `lsp_server`'s own reader ends the session on the first frame that is not a JSON-RPC
//! message; an editor (or a plugin) that sends one bad frame should not lose its server, so
//! frames are cut here and a bad one is reported to the caller, which logs it and goes on.
//! Messages are `lsp_server::Message`s either way.

use lsp_server::Message;
use std::io::{self, BufRead, Read, Write};

/// The longest header line read (headers are a few dozen bytes).
const MAX_HEADER_LINE: u64 = 8 << 10;
/// The largest message body read: a `.shade` file may have 16 MiB (the loader's cap), which
/// JSON escaping can make larger.
pub const MAX_BODY: usize = 64 << 20;

/// One read from the wire.
#[derive(Debug)]
pub enum Frame {
    Message(Message),
    /// Something that is not a message, and why; reading can go on after it.
    Garbage(String),
    /// The editor closed stdin.
    End,
}

/// Reads the next frame.
pub fn read(r: &mut impl BufRead) -> io::Result<Frame> {
    let mut length: Option<usize> = None;
    let mut bad_header: Option<String> = None;
    let mut any = false;
    loop {
        let mut line = Vec::new();
        let n = r
            .by_ref()
            .take(MAX_HEADER_LINE)
            .read_until(b'\n', &mut line)?;
        if n == 0 {
            return Ok(if any {
                Frame::Garbage("the input ended inside a message header".into())
            } else {
                Frame::End
            });
        }
        any = true;
        if line.last() != Some(&b'\n') {
            if n as u64 == MAX_HEADER_LINE {
                skip_line(r)?;
                bad_header.get_or_insert_with(|| {
                    format!("a header line longer than {MAX_HEADER_LINE} bytes")
                });
                continue;
            }
            return Ok(Frame::Garbage(
                "the input ended inside a message header".into(),
            ));
        }
        let text = String::from_utf8_lossy(&line);
        let text = text.trim_end_matches(['\r', '\n']);
        if text.is_empty() {
            break;
        }
        match text.split_once(':') {
            Some((name, value)) if name.trim().eq_ignore_ascii_case("content-length") => {
                match value.trim().parse::<usize>() {
                    Ok(v) => length = Some(v),
                    Err(_) => {
                        bad_header.get_or_insert_with(|| {
                            format!("`Content-Length` is not a number: `{}`", value.trim())
                        });
                    }
                }
            }
            Some(_) => {}
            None => {
                bad_header.get_or_insert_with(|| format!("not a header: `{}`", clip(text)));
            }
        }
    }
    let Some(length) = length else {
        return Ok(Frame::Garbage(
            bad_header.unwrap_or_else(|| "a message without `Content-Length`".into()),
        ));
    };
    if length > MAX_BODY {
        io::copy(&mut r.by_ref().take(length as u64), &mut io::sink())?;
        return Ok(Frame::Garbage(format!(
            "a message of {length} bytes, over the limit of {MAX_BODY}"
        )));
    }
    let mut body = vec![0; length];
    if let Err(e) = r.read_exact(&mut body) {
        return match e.kind() {
            io::ErrorKind::UnexpectedEof => Ok(Frame::Garbage(
                "the input ended inside a message body".into(),
            )),
            _ => Err(e),
        };
    }
    Ok(parse(&body))
}

/// A body as a message, or why it is not one.
fn parse(body: &[u8]) -> Frame {
    let value: serde_json::Value = match serde_json::from_slice(body) {
        Ok(v) => v,
        Err(e) => {
            return Frame::Garbage(format!(
                "a message that is not JSON ({} bytes: `{}`): {e}",
                body.len(),
                clip(&String::from_utf8_lossy(body))
            ))
        }
    };
    match serde_json::from_value::<Message>(value) {
        Ok(m) => Frame::Message(m),
        Err(e) => Frame::Garbage(format!("JSON that is not a JSON-RPC message: {e}")),
    }
}

/// Reads up to the end of the current line.
fn skip_line(r: &mut impl BufRead) -> io::Result<()> {
    loop {
        let buf = r.fill_buf()?;
        if buf.is_empty() {
            return Ok(());
        }
        match buf.iter().position(|&b| b == b'\n') {
            Some(i) => {
                r.consume(i + 1);
                return Ok(());
            }
            None => {
                let n = buf.len();
                r.consume(n);
            }
        }
    }
}

/// The start of a long text, for a log line.
fn clip(s: &str) -> String {
    const MAX: usize = 80;
    match s.char_indices().nth(MAX) {
        Some((i, _)) => format!("{}...", &s[..i]),
        None => s.to_string(),
    }
}

/// Writes one message and flushes it.
pub fn write(w: &mut impl Write, msg: Message) -> io::Result<()> {
    msg.write(w)?;
    w.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frames(input: &[u8]) -> Vec<String> {
        let mut r = io::BufReader::new(input);
        let mut out = Vec::new();
        loop {
            match read(&mut r).unwrap() {
                Frame::End => return out,
                Frame::Garbage(why) => out.push(format!("garbage: {why}")),
                Frame::Message(Message::Request(q)) => out.push(format!("request {}", q.method)),
                Frame::Message(m) => out.push(format!("{m:?}")),
            }
        }
    }

    #[test]
    fn bad_frames_are_reported_and_reading_goes_on() {
        let ok = r#"{"jsonrpc":"2.0","id":1,"method":"shutdown"}"#;
        let input = format!(
            "Content-Length: 9\r\n\r\nnot json!Content-Length: 5\r\n\r\n[1,2]garbage line\r\n\r\nContent-Length: {}\r\n\r\n{ok}",
            ok.len()
        );
        assert_eq!(
            frames(input.as_bytes()),
            [
                "garbage: a message that is not JSON (9 bytes: `not json!`): expected ident at line 1 column 2",
                "garbage: JSON that is not a JSON-RPC message: data did not match any variant of untagged enum Message",
                "garbage: not a header: `garbage line`",
                "request shutdown",
            ]
        );
    }

    #[test]
    fn oversized_and_truncated_frames() {
        let input = format!("Content-Length: {}\r\n\r\n", MAX_BODY + 1);
        let mut bytes = input.into_bytes();
        bytes.resize(bytes.len() + MAX_BODY + 1, b' ');
        bytes.extend_from_slice(b"Content-Length: 10\r\n\r\n{}");
        assert_eq!(
            frames(&bytes),
            [
                format!(
                    "garbage: a message of {} bytes, over the limit of {MAX_BODY}",
                    MAX_BODY + 1
                ),
                "garbage: the input ended inside a message body".to_string(),
            ]
        );
    }
}
