//! Logical lines: a `\` before a line break joins the next physical line;
//! comments are collected for the formatter.

use super::Comment;
use crate::diagnostic::Span;

/// One logical line: `start..end` in the source, without its final newline.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LogicalLine {
    pub start: usize,
    pub end: usize,
}

/// Cut the source into logical lines: a `\` right before a line break joins the
/// next physical line (outside comments and strings). Comments are collected.
pub fn logical_lines(source: &str) -> (Vec<LogicalLine>, Vec<Comment>) {
    let bytes = source.as_bytes();
    let mut lines = Vec::new();
    let mut comments = Vec::new();
    let mut start = 0;
    let mut i = 0;
    let mut in_string = false;
    let mut comment_start: Option<usize> = None;
    let mut code_on_line = false;
    while i < bytes.len() {
        let b = bytes[i];
        if b == b'\n' || b == b'\r' {
            if let Some(cs) = comment_start.take() {
                comments.push(Comment { span: Span::new(cs, i), trailing: code_on_line });
            }
            in_string = false;
            code_on_line = false;
            let nl_len = if b == b'\r' && bytes.get(i + 1) == Some(&b'\n') { 2 } else { 1 };
            let continued = i > start && bytes[i - 1] == b'\\' && !in_comment_at(bytes, start, i - 1);
            if !continued {
                lines.push(LogicalLine { start, end: i });
                start = i + nl_len;
            }
            i += nl_len;
            continue;
        }
        if comment_start.is_none() {
            if b == b'"' {
                in_string = !in_string;
            } else if b == b'#' && !in_string {
                comment_start = Some(i);
            } else if !b.is_ascii_whitespace() && b != b'\\' {
                code_on_line = true;
            }
        }
        i += 1;
    }
    if let Some(cs) = comment_start {
        comments.push(Comment { span: Span::new(cs, bytes.len()), trailing: code_on_line });
    }
    if start < bytes.len() {
        lines.push(LogicalLine { start, end: bytes.len() });
    }
    (lines, comments)
}

/// Whether byte `pos` lies inside a comment of the physical line segment that
/// starts at or after `from`.
fn in_comment_at(bytes: &[u8], from: usize, pos: usize) -> bool {
    let seg_start = bytes[from..pos].iter().rposition(|&b| b == b'\n' || b == b'\r').map_or(from, |p| from + p + 1);
    let mut in_string = false;
    for &b in &bytes[seg_start..pos] {
        match b {
            b'"' => in_string = !in_string,
            b'#' if !in_string => return true,
            _ => {}
        }
    }
    false
}

/// The text with a leading byte-order mark (some Windows editors write one)
/// read as three spaces: the same bytes, so every span still points into the
/// original text.
pub(crate) fn without_bom(source: &str) -> std::borrow::Cow<'_, str> {
    match source.strip_prefix('\u{feff}') {
        Some(rest) => std::borrow::Cow::Owned(format!("   {rest}")),
        None => std::borrow::Cow::Borrowed(source),
    }
}

/// The first word of a line (an identifier, or `}`), skipping white space and
/// line continuations; `None` for a blank or comment-only line.
pub(super) fn first_word(text: &str) -> Option<&str> {
    let t = text.trim_start_matches([' ', '\t', '\\', '\r', '\n']);
    if t.is_empty() || t.starts_with('#') {
        return None;
    }
    if t.starts_with('}') {
        return Some("}");
    }
    let end = t.find(|c: char| !(c.is_ascii_alphanumeric() || c == '_')).unwrap_or(t.len());
    Some(if end == 0 { "" } else { &t[..end] })
}
