//! A reader over bytes in memory that knows how far `tobj` has read, so an error it returns
//! (it gives none of its own) is placed at the line it was reading.

use std::io::{BufRead, Read};

pub struct Lines<'a> {
    bytes: &'a [u8],
    pos: usize,
}

impl<'a> Lines<'a> {
    pub fn new(bytes: &'a [u8]) -> Lines<'a> {
        Lines { bytes, pos: 0 }
    }

    /// The 1-based line of the last byte handed out: `tobj` reads a whole line, newline
    /// included, before it parses it, so that is the line it failed on.
    pub fn line(&self) -> usize {
        let read = &self.bytes[..self.pos];
        let ended = read.iter().filter(|&&b| b == b'\n').count();
        if read.last() == Some(&b'\n') {
            ended
        } else {
            ended + 1
        }
    }
}

impl Read for Lines<'_> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = self.fill_buf()?.read(buf)?;
        self.consume(n);
        Ok(n)
    }
}

impl BufRead for Lines<'_> {
    fn fill_buf(&mut self) -> std::io::Result<&[u8]> {
        Ok(&self.bytes[self.pos..])
    }

    fn consume(&mut self, amt: usize) {
        self.pos = (self.pos + amt).min(self.bytes.len());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_line_is_the_one_last_read() {
        let mut r = Lines::new(b"a\nb\nc");
        let mut s = String::new();
        r.read_line(&mut s).unwrap();
        assert_eq!(r.line(), 1);
        r.read_line(&mut s).unwrap();
        assert_eq!(r.line(), 2);
        r.read_line(&mut s).unwrap();
        assert_eq!(r.line(), 3);
    }
}
