//! Rewriting numbers of a design file in place: the byte span of each coordinate of a point, in
//! flow (`[a, b, c]`) or block-sequence (`- a` lines) form, found from the key's position
//! ([`super::locate`]); every other byte of the file is kept.

use super::locate;
use crate::math::Real;
use std::ops::Range;

/// A YAML value as far as points need: a scalar's byte span, or a sequence of values.
#[derive(Debug, Clone, PartialEq)]
enum Node {
    Scalar(Range<usize>),
    Seq(Vec<Node>),
}

/// Byte offset of the start of 1-based `line`, `column` (columns count bytes, as `locate` does).
fn offset_of(source: &str, line: usize, column: usize) -> Option<usize> {
    let mut at = 0;
    for (n, l) in source.split_inclusive('\n').enumerate() {
        if n + 1 == line {
            return (column >= 1 && column - 1 <= l.len()).then_some(at + column - 1);
        }
        at += l.len();
    }
    None
}

/// Skips spaces, tabs, newlines and `#` comments.
fn skip_blank(b: &[u8], mut i: usize) -> usize {
    while i < b.len() {
        match b[i] {
            b' ' | b'\t' | b'\r' | b'\n' => i += 1,
            b'#' => {
                while i < b.len() && b[i] != b'\n' {
                    i += 1;
                }
            }
            _ => break,
        }
    }
    i
}

/// The column (bytes from its line's start) of offset `i`.
fn column_of(b: &[u8], i: usize) -> usize {
    let start = b[..i].iter().rposition(|&c| c == b'\n').map_or(0, |p| p + 1);
    i - start
}

/// A flow value at `i` (a scalar, or `[ … ]`); returns it and the offset after it.
fn flow(b: &[u8], i: usize) -> Option<(Node, usize)> {
    let i = skip_blank(b, i);
    if b.get(i) == Some(&b'[') {
        let mut items = Vec::new();
        let mut j = skip_blank(b, i + 1);
        if b.get(j) == Some(&b']') {
            return Some((Node::Seq(items), j + 1));
        }
        loop {
            let (node, after) = flow(b, j)?;
            items.push(node);
            j = skip_blank(b, after);
            match b.get(j)? {
                b',' => j += 1,
                b']' => return Some((Node::Seq(items), j + 1)),
                _ => return None,
            }
        }
    }
    let start = i;
    let mut j = i;
    while j < b.len() && !matches!(b[j], b',' | b']' | b'\n' | b'\r' | b'#' | b'{' | b'}' | b'[') {
        j += 1;
    }
    let mut end = j;
    while end > start && matches!(b[end - 1], b' ' | b'\t') {
        end -= 1;
    }
    (end > start).then_some((Node::Scalar(start..end), j))
}

/// The value after a key's `:` (or a block item's `- `) at offset `i`: flow on the same line, or a
/// block sequence of `- item` lines indented at least `min_indent`.
fn value(b: &[u8], i: usize, min_indent: usize) -> Option<Node> {
    let j = skip_blank(b, i);
    if b.get(j) == Some(&b'-') && b.get(j + 1).is_some_and(|c| c.is_ascii_whitespace()) {
        let indent = column_of(b, j);
        if indent < min_indent {
            return None;
        }
        let mut items = Vec::new();
        let mut k = j;
        loop {
            items.push(value(b, k + 2, indent + 1)?);
            // The next item: a `-` at the same indent on a later line.
            let line_end = b[k..].iter().position(|&c| c == b'\n').map_or(b.len(), |p| k + p);
            let next = skip_blank(b, line_end);
            let mut n = next;
            // A nested block item may span several lines: find the next line at our indent.
            while n < b.len() && column_of(b, n) > indent {
                let e = b[n..].iter().position(|&c| c == b'\n').map_or(b.len(), |p| n + p);
                n = skip_blank(b, e);
            }
            if n < b.len() && column_of(b, n) == indent && b[n] == b'-' && b.get(n + 1).is_some_and(|c| c.is_ascii_whitespace()) {
                k = n;
            } else {
                return Some(Node::Seq(items));
            }
        }
    }
    flow(b, j).map(|(n, _)| n)
}

/// The byte spans of `key`'s value in the file: for a point `[x, y, z]` the three numbers' spans;
/// `key` may end in indices (`actuation.rocker_axis[1]`).
pub fn point_spans(source: &str, key: &str) -> Option<[Range<usize>; 3]> {
    let (path, indices) = split_indices(key)?;
    let (line, column) = locate(source, path)?;
    let b = source.as_bytes();
    let at = offset_of(source, line, column)?;
    // `locate` falls back to an enclosing key: make sure it found this one.
    let last = path.rsplit('.').next()?;
    let name_end = at + last.len();
    if source.get(at..name_end) != Some(last) {
        return None;
    }
    let colon = name_end + b[name_end..].iter().position(|&c| c == b':')?;
    if !b[name_end..colon].iter().all(|c| matches!(c, b' ' | b'"' | b'\'')) {
        return None;
    }
    let mut node = value(b, colon + 1, 0)?;
    for i in indices {
        node = match node {
            Node::Seq(mut items) if i < items.len() => items.swap_remove(i),
            _ => return None,
        };
    }
    match node {
        Node::Seq(items) if items.len() == 3 => {
            let mut spans = items.into_iter().map(|n| match n {
                Node::Scalar(r) => Some(r),
                Node::Seq(_) => None,
            });
            Some([spans.next()??, spans.next()??, spans.next()??])
        }
        _ => None,
    }
}

/// `a.b[1][2]` → (`a.b`, [1, 2]).
fn split_indices(key: &str) -> Option<(&str, Vec<usize>)> {
    let (path, rest) = match key.find('[') {
        Some(i) => (&key[..i], &key[i..]),
        None => (key, ""),
    };
    let mut indices = Vec::new();
    for part in rest.split('[').skip(1) {
        indices.push(part.strip_suffix(']')?.parse().ok()?);
    }
    Some((path, indices))
}

/// One number to rewrite: the coordinate `axis` of the point at `key`.
#[derive(Debug, Clone, PartialEq)]
pub struct Edit {
    pub key: String,
    pub axis: usize,
    pub value: Real,
}

/// Why an edit cannot be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("cannot find the number {key}[{axis}] in the design file (points are [x, y, z] lists, flow or block)")]
pub struct EditError {
    pub key: String,
    pub axis: usize,
}

/// The file's text with each edit's number replaced by the shortest text that reads back as its
/// value; every other byte kept.
pub fn rewrite(source: &str, edits: &[Edit]) -> Result<String, EditError> {
    let mut spans: Vec<(Range<usize>, String)> = Vec::new();
    for e in edits {
        let spans3 = point_spans(source, &e.key).ok_or_else(|| EditError { key: e.key.clone(), axis: e.axis })?;
        let mut text = String::new();
        crate::format::format_number(e.value, &mut text);
        spans.push((spans3[e.axis].clone(), text));
    }
    spans.sort_by_key(|(r, _)| r.start);
    let mut out = String::with_capacity(source.len() + 16 * spans.len());
    let mut at = 0;
    for (r, text) in spans {
        if r.start < at {
            continue; // the same number twice: the first edit wins
        }
        out.push_str(&source[at..r.start]);
        out.push_str(&text);
        at = r.end;
    }
    out.push_str(&source[at..]);
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    const SRC: &str = "name: x  # [9, 9, 9]\nhardpoints:\n  upper_front:   [130, 250, 300]      # UF [1, 2, 3]\n  tie_rod_inner:\n    - -60\n    - 210.5   # y\n    - 1e2\nactuation:\n  rocker_axis: [[40, 230, 420], [-40, 230, 425]]\n  rocker_rod:\n    - [0, 1, 2]\n";

    fn text<'a>(s: &'a str, r: &Range<usize>) -> &'a str {
        &s[r.clone()]
    }

    #[test]
    fn finds_flow_block_and_nested_numbers() {
        let f = point_spans(SRC, "hardpoints.upper_front").unwrap();
        assert_eq!([text(SRC, &f[0]), text(SRC, &f[1]), text(SRC, &f[2])], ["130", "250", "300"]);
        let b = point_spans(SRC, "hardpoints.tie_rod_inner").unwrap();
        assert_eq!([text(SRC, &b[0]), text(SRC, &b[1]), text(SRC, &b[2])], ["-60", "210.5", "1e2"]);
        let r = point_spans(SRC, "actuation.rocker_axis[1]").unwrap();
        assert_eq!([text(SRC, &r[0]), text(SRC, &r[1]), text(SRC, &r[2])], ["-40", "230", "425"]);
        assert!(point_spans(SRC, "actuation.rocker_rod").is_none(), "a list of one list is not a point");
        assert!(point_spans(SRC, "hardpoints.lower_ball").is_none());
    }

    #[test]
    fn rewrites_only_the_numbers() {
        let edits = [
            Edit { key: "hardpoints.upper_front".into(), axis: 2, value: 301.25 },
            Edit { key: "hardpoints.tie_rod_inner".into(), axis: 1, value: -3.0 },
        ];
        let out = rewrite(SRC, &edits).unwrap();
        assert_eq!(out, SRC.replace("300]", "301.25]").replace("210.5   # y", "-3   # y"));
    }
}
