//! Byte offsets in a text and LSP positions (0-based line, column in UTF-16 code units, the
//! protocol's default encoding). Lines end at LF, CRLF or a bare CR, as the protocol says and
//! as [`SourceFile`](crate::lang::SourceFile) numbers them for the terminal.

use lsp_types::{Position, Range};

/// Where each line of one text starts.
#[derive(Clone, Debug)]
pub struct LineIndex {
    starts: Vec<usize>,
    len: usize,
}

impl LineIndex {
    pub fn new(text: &str) -> LineIndex {
        let bytes = text.as_bytes();
        let starts = std::iter::once(0)
            .chain(bytes.iter().enumerate().filter_map(|(i, &b)| {
                let ends = b == b'\n' || (b == b'\r' && bytes.get(i + 1) != Some(&b'\n'));
                ends.then_some(i + 1)
            }))
            .collect();
        LineIndex {
            starts,
            len: text.len(),
        }
    }

    /// The position of byte `offset` (clamped to the text, and back to a character start).
    pub fn position(&self, text: &str, offset: usize) -> Position {
        let offset = floor_char(text, offset.min(text.len()));
        let line = self.starts.partition_point(|&s| s <= offset) - 1;
        let start = self.starts[line];
        let character = text[start..offset].encode_utf16().count();
        Position::new(to_u32(line), to_u32(character))
    }

    pub fn range(&self, text: &str, bytes: std::ops::Range<usize>) -> Range {
        Range::new(
            self.position(text, bytes.start),
            self.position(text, bytes.end.max(bytes.start)),
        )
    }

    /// The byte offset of `pos`. A line past the end is the end of the text; a column past the
    /// end of its line is the line's end; a column inside a surrogate pair is the start of
    /// that character.
    pub fn offset(&self, text: &str, pos: Position) -> usize {
        let line = pos.line as usize;
        let Some(&start) = self.starts.get(line) else {
            return self.len;
        };
        let end = self.starts.get(line + 1).copied().unwrap_or(self.len);
        let body = text[start..end].trim_end_matches(['\r', '\n']);
        let mut units = 0usize;
        for (i, c) in body.char_indices() {
            let next = units + c.len_utf16();
            if next > pos.character as usize {
                return start + i;
            }
            units = next;
        }
        start + body.len()
    }
}

fn to_u32(n: usize) -> u32 {
    u32::try_from(n).unwrap_or(u32::MAX)
}

/// The largest char boundary of `s` at or below `i`.
fn floor_char(s: &str, mut i: usize) -> usize {
    while !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pos(line: u32, character: u32) -> Position {
        Position::new(line, character)
    }

    #[test]
    fn columns_count_utf16_units() {
        // `é` is 2 bytes and 1 unit, `𝄞` 4 bytes and 2 units, `木` 3 bytes and 1 unit.
        let text = "let é = 1\n  𝄞木x = y\n";
        let ix = LineIndex::new(text);
        assert_eq!(ix.position(text, text.find('=').unwrap()), pos(0, 6));
        let x = text.find('x').unwrap();
        assert_eq!(x, 20);
        assert_eq!(ix.position(text, x), pos(1, 5));
        assert_eq!(ix.offset(text, pos(1, 5)), x);
        assert_eq!(ix.offset(text, pos(0, 6)), text.find('=').unwrap());
        // The end of the text is on the empty last line.
        assert_eq!(ix.position(text, text.len()), pos(2, 0));
    }

    #[test]
    fn positions_inside_characters_and_past_ends_clamp() {
        let text = "a𝄞b\ncd";
        let ix = LineIndex::new(text);
        // Byte 2 is inside `𝄞` (bytes 1..5): its start.
        assert_eq!(ix.position(text, 2), pos(0, 1));
        // Unit 2 is the second half of the pair: the character's start, byte 1.
        assert_eq!(ix.offset(text, pos(0, 2)), 1);
        assert_eq!(ix.offset(text, pos(0, 3)), 5);
        // Past the line's end: the end of the line, not the next line.
        assert_eq!(ix.offset(text, pos(0, 99)), 6);
        assert_eq!(ix.offset(text, pos(7, 0)), text.len());
        assert_eq!(ix.position(text, 999), pos(1, 2));
    }

    #[test]
    fn lf_crlf_and_bare_cr_end_lines_as_the_terminal_counts_them() {
        for text in ["ä\nbc\nd", "ä\r\nbc\r\nd", "ä\rbc\rd"] {
            let ix = LineIndex::new(text);
            let c = text.find('c').unwrap();
            assert_eq!(ix.position(text, c), pos(1, 1), "{text:?}");
            assert_eq!(ix.offset(text, pos(1, 1)), c, "{text:?}");
            // The line break is not part of the line.
            assert_eq!(ix.offset(text, pos(0, 5)), 2, "{text:?}");
            let f = crate::lang::SourceFile::new("a".into(), text.into());
            assert_eq!(f.line_col(c), (2, 2), "{text:?}");
        }
    }
}
