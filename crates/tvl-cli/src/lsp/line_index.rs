//! Byte offsets ↔ LSP positions.
//!
//! The front end counts bytes; LSP counts lines and, within a line, code units
//! of the negotiated encoding: UTF-8 when the client offers it, else UTF-16
//! (the protocol's default). A line ends at `\n`, `\r\n` or a lone `\r`, as LSP
//! says.

use lsp_types::{Position, Range};

use tvl_parser::Span;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Encoding {
    Utf8,
    Utf16,
}

/// Where each line of one text starts.
#[derive(Debug, Clone)]
pub struct LineIndex {
    starts: Vec<usize>,
    len: usize,
    encoding: Encoding,
}

impl LineIndex {
    pub fn new(text: &str, encoding: Encoding) -> Self {
        let bytes = text.as_bytes();
        let mut starts = vec![0];
        let mut i = 0;
        while i < bytes.len() {
            match bytes[i] {
                b'\n' => starts.push(i + 1),
                b'\r' if bytes.get(i + 1) == Some(&b'\n') => {
                    starts.push(i + 2);
                    i += 1;
                }
                b'\r' => starts.push(i + 1),
                _ => {}
            }
            i += 1;
        }
        LineIndex { starts, len: text.len(), encoding }
    }

    /// The position of a byte offset (clamped into the text, and back to a
    /// character boundary).
    pub fn position(&self, text: &str, offset: usize) -> Position {
        let mut offset = offset.min(self.len).min(text.len());
        while !text.is_char_boundary(offset) {
            offset -= 1;
        }
        let line = self.starts.partition_point(|&s| s <= offset) - 1;
        let start = self.starts[line];
        let segment = &text[start..offset];
        let character = match self.encoding {
            Encoding::Utf8 => segment.len(),
            Encoding::Utf16 => segment.chars().map(char::len_utf16).sum(),
        };
        Position::new(line as u32, character as u32)
    }

    pub fn range(&self, text: &str, span: Span) -> Range {
        Range::new(self.position(text, span.start), self.position(text, span.end))
    }

    /// The byte offset of a position; a character past the end of its line
    /// means the end of the line, a line past the end means the end of the text.
    pub fn offset(&self, text: &str, pos: Position) -> usize {
        let Some(&start) = self.starts.get(pos.line as usize) else {
            return text.len();
        };
        let end = self.starts.get(pos.line as usize + 1).copied().unwrap_or(text.len());
        let line = text[start..end].trim_end_matches(['\n', '\r']);
        let want = pos.character as usize;
        let mut units = 0;
        for (i, c) in line.char_indices() {
            if units >= want {
                return start + i;
            }
            units += match self.encoding {
                Encoding::Utf8 => c.len_utf8(),
                Encoding::Utf16 => c.len_utf16(),
            };
        }
        start + line.len()
    }

    /// The position just past the end of the text.
    pub fn end(&self, text: &str) -> Position {
        self.position(text, text.len())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn utf16_counts_code_units() {
        let text = "# ä😀\nlayer µ x=1\r\nend";
        let ix = LineIndex::new(text, Encoding::Utf16);
        let x = text.find("x=").unwrap();
        assert_eq!(ix.position(text, x), Position::new(1, 8));
        assert_eq!(ix.offset(text, Position::new(1, 8)), x);
        // After the emoji (two UTF-16 units).
        let nl = text.find('\n').unwrap();
        assert_eq!(ix.position(text, nl), Position::new(0, 5));
        assert_eq!(ix.position(text, text.len()), Position::new(2, 3));
        assert_eq!(ix.offset(text, Position::new(1, 99)), text.find("\r\n").unwrap());
        assert_eq!(ix.offset(text, Position::new(9, 0)), text.len());
    }

    #[test]
    fn utf8_counts_bytes() {
        let text = "µµ x";
        let ix = LineIndex::new(text, Encoding::Utf8);
        assert_eq!(ix.position(text, 5), Position::new(0, 5));
        assert_eq!(ix.offset(text, Position::new(0, 5)), 5);
        // Inside a character: back to its start.
        assert_eq!(ix.position(text, 1), Position::new(0, 0));
    }
}
