//! The wire: `Content-Length` framed JSON-RPC messages on stdin and stdout.
//!
//! `lsp_server`'s own reader ends the session on the first frame that is not a JSON-RPC
//! message; an editor (or a plugin) that sends one bad frame should not lose its server, so
//! frames are cut here and a bad one is reported to the caller, which logs it and goes on.
//! Messages are `lsp_server::Message`s either way.
//!
//! After a bad frame its length cannot be trusted, so the reader resynchronises: it skips to
//! the next `Content-Length:` (wherever it is: a body is followed by the next header with no
//! line break) and reads on from there. A failed body is searched for that header too, so a
//! length that was too long does not swallow the messages it ran into.

use lsp_server::Message;
use std::io::{self, BufRead, BufReader, Read, Write};

/// The longest header line read (headers are a few dozen bytes).
const MAX_HEADER_LINE: usize = 8 << 10;
/// The largest message body read: a `.shade` file may have 16 MiB (the loader's cap), which
/// JSON escaping can make larger. A larger length is refused unread.
pub const MAX_BODY: usize = 64 << 20;
/// What a resynchronising reader looks for (names compare without case).
const HEADER: &[u8] = b"content-length:";

/// One read from the wire.
#[derive(Debug)]
pub enum Frame {
    Message(Message),
    /// Something that is not a message, and why; reading can go on after it.
    Garbage(String),
    /// The editor closed stdin.
    End,
}

/// The editor's byte stream, with the bytes a bad frame gave back to be searched again.
pub struct Wire<R> {
    inner: BufReader<R>,
    back: Vec<u8>,
    at: usize,
    /// The last frame was bad: skip to the next header before reading one.
    lost: bool,
}

impl<R: Read> Wire<R> {
    pub fn new(inner: R) -> Wire<R> {
        Wire {
            inner: BufReader::new(inner),
            back: Vec::new(),
            at: 0,
            lost: false,
        }
    }

    /// Whether bytes are at hand that a read would not wait for.
    pub fn has_buffered(&self) -> bool {
        self.at < self.back.len() || !self.inner.buffer().is_empty()
    }

    /// Puts `bytes` back in front of what is still to be read.
    fn give_back(&mut self, bytes: &[u8]) {
        let mut back = bytes.to_vec();
        back.extend_from_slice(&self.back[self.at..]);
        self.back = back;
        self.at = 0;
    }

    fn giving_back(&self) -> bool {
        self.at < self.back.len()
    }
}

impl<R: Read> Read for Wire<R> {
    fn read(&mut self, out: &mut [u8]) -> io::Result<usize> {
        let buf = self.fill_buf()?;
        let n = buf.len().min(out.len());
        out[..n].copy_from_slice(&buf[..n]);
        self.consume(n);
        Ok(n)
    }
}

impl<R: Read> BufRead for Wire<R> {
    fn fill_buf(&mut self) -> io::Result<&[u8]> {
        if self.at < self.back.len() {
            return Ok(&self.back[self.at..]);
        }
        self.inner.fill_buf()
    }

    fn consume(&mut self, n: usize) {
        if self.at < self.back.len() {
            self.at += n;
            if self.at == self.back.len() {
                self.back = Vec::new();
                self.at = 0;
            }
        } else {
            self.inner.consume(n);
        }
    }
}

/// Reads the next frame.
pub fn read<R: Read>(w: &mut Wire<R>) -> io::Result<Frame> {
    if std::mem::take(&mut w.lost) && !skip_to_header(w)? {
        return Ok(Frame::End);
    }
    let frame = read_frame(w)?;
    if matches!(frame, Frame::Garbage(_)) {
        w.lost = true;
    }
    Ok(frame)
}

/// Skips to the next `Content-Length:`, leaving it to be read; false at the end of input.
fn skip_to_header<R: Read>(w: &mut Wire<R>) -> io::Result<bool> {
    let mut matched = 0;
    loop {
        let buf = w.fill_buf()?;
        if buf.is_empty() {
            return Ok(false);
        }
        let mut used = buf.len();
        for (i, b) in buf.iter().enumerate() {
            // No proper prefix of the name recurs in it, so a mismatch restarts the match
            // at this byte.
            matched = match matched {
                m if b.to_ascii_lowercase() == HEADER[m] => m + 1,
                _ if b.to_ascii_lowercase() == HEADER[0] => 1,
                _ => 0,
            };
            if matched == HEADER.len() {
                used = i + 1;
                break;
            }
        }
        w.consume(used);
        if matched == HEADER.len() {
            w.give_back(b"Content-Length:");
            return Ok(true);
        }
    }
}

/// Where `HEADER` starts in `bytes` at or after `from`.
fn find_header(bytes: &[u8], from: usize) -> Option<usize> {
    (from..bytes.len().saturating_sub(HEADER.len() - 1))
        .find(|&i| bytes[i..i + HEADER.len()].eq_ignore_ascii_case(HEADER))
}

/// A bad header line: the rest of it, from a `Content-Length:` after its start, is read
/// again (a body that ran into the next header leaves that header on this line).
fn bad_line<R: Read>(w: &mut Wire<R>, line: &[u8], why: String) -> Frame {
    if let Some(i) = find_header(line, 1) {
        w.give_back(&line[i..]);
    } else if line.last() != Some(&b'\n') {
        // A cut line: the header may start in its last bytes.
        let keep = line.len().saturating_sub(HEADER.len() - 1).max(1);
        w.give_back(&line[keep.min(line.len())..]);
    }
    Frame::Garbage(why)
}

/// One header line (with its line break), at most `MAX_HEADER_LINE` bytes of it.
fn header_line<R: Read>(w: &mut Wire<R>) -> io::Result<Vec<u8>> {
    let mut line = Vec::new();
    w.by_ref()
        .take(MAX_HEADER_LINE as u64)
        .read_until(b'\n', &mut line)?;
    Ok(line)
}

/// Whether `name` is an HTTP header name (a token).
fn is_token(name: &str) -> bool {
    !name.is_empty()
        && name
            .bytes()
            .all(|b| b.is_ascii_alphanumeric() || b"!#$%&'*+-.^_`|~".contains(&b))
}

/// The header block up to its blank line: the body's length, or the bad frame it is.
fn read_header<R: Read>(w: &mut Wire<R>) -> io::Result<Result<usize, Frame>> {
    let mut length: Option<usize> = None;
    let mut any = false;
    loop {
        let line = header_line(w)?;
        if line.is_empty() {
            return Ok(Err(if any {
                Frame::Garbage("the input ended inside a message header".into())
            } else {
                Frame::End
            }));
        }
        any = true;
        if line.last() != Some(&b'\n') {
            let why = match line.len() {
                MAX_HEADER_LINE => format!("a header line longer than {MAX_HEADER_LINE} bytes"),
                _ => "the input ended inside a message header".into(),
            };
            return Ok(Err(bad_line(w, &line, why)));
        }
        let text = String::from_utf8_lossy(&line);
        let text = text.trim_end_matches(['\r', '\n']);
        if text.is_empty() {
            return Ok(match length {
                Some(n) => Ok(n),
                None => Err(Frame::Garbage("a message without `Content-Length`".into())),
            });
        }
        let why = match text.split_once(':') {
            Some((name, value)) if name.trim().eq_ignore_ascii_case("content-length") => {
                match parse_length(value.trim()) {
                    Ok(n) => {
                        length = Some(n);
                        continue;
                    }
                    Err(why) => why,
                }
            }
            Some((name, _)) if is_token(name.trim()) => continue,
            _ => format!("not a header: `{}`", clip(text)),
        };
        return Ok(Err(bad_line(w, &line, why)));
    }
}

/// A `Content-Length` value: a decimal number of at most `MAX_BODY`.
fn parse_length(value: &str) -> Result<usize, String> {
    if value.is_empty() || !value.bytes().all(|b| b.is_ascii_digit()) {
        return Err(format!(
            "`Content-Length` is not a number of bytes: `{}`",
            clip(value)
        ));
    }
    match value.parse::<usize>() {
        Ok(n) if n <= MAX_BODY => Ok(n),
        _ => Err(format!(
            "a message of {} bytes, over the limit of {MAX_BODY} (skipped unread)",
            clip(value.trim_start_matches('0'))
        )),
    }
}

/// One frame, header and body.
fn read_frame<R: Read>(w: &mut Wire<R>) -> io::Result<Frame> {
    let length = match read_header(w)? {
        Ok(n) => n,
        Err(frame) => return Ok(frame),
    };
    // Bytes given back are searched once: searching them again on a second failure could
    // make one long input cost its length squared.
    let first_look = !w.giving_back();
    let mut body = Vec::new();
    w.by_ref().take(length as u64).read_to_end(&mut body)?;
    let frame = if body.len() < length {
        Frame::Garbage(format!(
            "the input ended inside a message body ({} of {length} bytes)",
            body.len()
        ))
    } else {
        parse(&body)
    };
    if matches!(frame, Frame::Garbage(_)) && first_look {
        if let Some(i) = find_header(&body, 0) {
            w.give_back(&body[i..]);
        }
    }
    Ok(frame)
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
        let mut r = Wire::new(input);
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

    /// A framed request for `method` with id `id`.
    fn good(id: u32, method: &str) -> String {
        let body = format!(r#"{{"jsonrpc":"2.0","id":{id},"method":"{method}"}}"#);
        format!("Content-Length: {}\r\n\r\n{body}", body.len())
    }

    #[test]
    fn bad_frames_are_reported_and_reading_goes_on() {
        let input = format!(
            "garbage line\r\n\r\nContent-Length: 9\r\n\r\nnot json!Content-Length: 5\r\n\r\n[1,2]{}",
            good(1, "shutdown")
        );
        assert_eq!(
            frames(input.as_bytes()),
            [
                "garbage: not a header: `garbage line`",
                "garbage: a message that is not JSON (9 bytes: `not json!`): expected ident at line 1 column 2",
                "garbage: JSON that is not a JSON-RPC message: data did not match any variant of untagged enum Message",
                "request shutdown",
            ]
        );
    }

    #[test]
    fn each_bad_header_is_reported_and_the_next_message_read() {
        let body = r#"{"jsonrpc":"2.0","id":9,"method":"x"}"#;
        let bad = [
            (format!("\r\n{body}"), "a message without `Content-Length`".to_string()),
            (
                format!("Content-Type: x\r\n\r\n{body}"),
                "a message without `Content-Length`".into(),
            ),
            (
                format!("Content-Length: ten\r\n\r\n{body}"),
                "`Content-Length` is not a number of bytes: `ten`".into(),
            ),
            (
                format!("Content-Length: -5\r\n\r\n{body}"),
                "`Content-Length` is not a number of bytes: `-5`".into(),
            ),
            (
                format!("Content-Length: 18446744073709551616\r\n\r\n{body}"),
                format!("a message of 18446744073709551616 bytes, over the limit of {MAX_BODY} (skipped unread)"),
            ),
            (
                format!("Content-Length: 99999999999\r\n\r\n{body}"),
                format!("a message of 99999999999 bytes, over the limit of {MAX_BODY} (skipped unread)"),
            ),
            (
                format!("Content-Length: 5\r\n{body}"),
                r#"not a header: `{"jsonrpc":"2.0","id":9,"method":"x"}Content-Length: 46`"#.into(),
            ),
            (
                format!("Content-Length: 10\r\n\r\n{body}"),
                r#"a message that is not JSON (10 bytes: `{"jsonrpc"`): EOF while parsing an object at line 1 column 10"#.into(),
            ),
        ];
        for (frame, why) in bad {
            let input = format!("{frame}{}{}", good(1, "initialize"), good(2, "shutdown"));
            assert_eq!(
                frames(input.as_bytes()),
                [
                    format!("garbage: {why}"),
                    "request initialize".into(),
                    "request shutdown".into()
                ],
                "{frame:?}"
            );
        }
    }

    #[test]
    fn a_length_too_long_gives_back_the_messages_it_ran_into() {
        let input = format!(
            "Content-Length: 150\r\n\r\n{{}}{}{}",
            good(1, "initialize"),
            good(2, "shutdown")
        );
        let got = frames(input.as_bytes());
        assert_eq!(
            got[1..],
            ["request initialize", "request shutdown"],
            "{got:?}"
        );
        let input = format!("Content-Length: 500\r\n\r\n{{}}{}", good(1, "initialize"));
        assert_eq!(
            frames(input.as_bytes()),
            [
                "garbage: the input ended inside a message body (70 of 500 bytes)",
                "request initialize"
            ]
        );
    }

    #[test]
    fn oversized_and_truncated_frames() {
        let input = format!("Content-Length: {}\r\n\r\n", MAX_BODY + 1);
        let mut bytes = input.into_bytes();
        bytes.resize(bytes.len() + 1000, b' ');
        bytes.extend_from_slice(b"Content-Length: 10\r\n\r\n{}");
        assert_eq!(
            frames(&bytes),
            [
                format!(
                    "garbage: a message of {} bytes, over the limit of {MAX_BODY} (skipped unread)",
                    MAX_BODY + 1
                ),
                "garbage: the input ended inside a message body (2 of 10 bytes)".to_string(),
            ]
        );
        let long = format!(
            "X-{}: 1\r\n\r\n{}",
            "a".repeat(MAX_HEADER_LINE),
            good(1, "x")
        );
        assert_eq!(
            frames(long.as_bytes()),
            [
                format!("garbage: a header line longer than {MAX_HEADER_LINE} bytes"),
                "request x".into()
            ]
        );
    }
}
