//! Positions in a graph file: the line of a block, a parameter or a wire, so
//! that problems found after parsing still point into the file.

use super::error::Problem;

/// The text of a graph file and its name, for locating problems.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Source {
    /// File name as given by the user (`<code>` for graphs built in Rust).
    pub file: String,
    /// The file's text, when the graph came from a file.
    pub text: Option<String>,
}

impl Source {
    /// The source of a graph built in code.
    pub fn code() -> Self {
        Source {
            file: "<code>".to_string(),
            text: None,
        }
    }

    /// A problem at `line` (1-based), with that line as its snippet.
    pub fn at_line(&self, line: Option<usize>, message: impl Into<String>) -> Problem {
        let mut p = Problem::new(&self.file, message);
        p.line = line;
        p.snippet = line.and_then(|l| self.line_text(l));
        p
    }

    /// A problem at `line:column`.
    pub fn at(&self, line: usize, column: usize, message: impl Into<String>) -> Problem {
        let mut p = self.at_line(Some(line), message);
        p.column = Some(column);
        p
    }

    /// The text of line `line` (1-based).
    pub fn line_text(&self, line: usize) -> Option<String> {
        let text = self.text.as_deref()?;
        text.lines()
            .nth(line.checked_sub(1)?)
            .map(|l| l.trim_end().to_string())
    }

    /// The line of the top-level field `field:` (`dt`, `duration`, ...).
    pub fn field_line(&self, field: &str) -> Option<usize> {
        let text = self.text.as_deref()?;
        let at = find_word_followed_by(text, 0, field, ':')?;
        Some(line_of(text, at))
    }

    /// The byte offset where block `name` is defined (`"name": ...`).
    fn block_offset(&self, name: &str) -> Option<usize> {
        let text = self.text.as_deref()?;
        let quoted = format!("\"{name}\"");
        let mut from = 0;
        while let Some(i) = text[from..].find(&quoted) {
            let at = from + i;
            let rest = text[at + quoted.len()..].trim_start();
            if let Some(rest) = rest.strip_prefix(':')
                && rest.trim_start().starts_with('{')
            {
                return Some(at);
            }
            from = at + quoted.len();
        }
        None
    }

    /// The line where block `name` is defined.
    pub fn block_line(&self, name: &str) -> Option<usize> {
        let text = self.text.as_deref()?;
        self.block_offset(name).map(|at| line_of(text, at))
    }

    /// The line of parameter `param` of block `name` (the first path
    /// segment of a dotted parameter is searched), or the block's line.
    pub fn param_line(&self, name: &str, param: &str) -> Option<usize> {
        let text = self.text.as_deref()?;
        let start = self.block_offset(name)?;
        let first = param.split(['.', '[']).next().unwrap_or(param);
        let end = next_block_offset(text, start).unwrap_or(text.len());
        match find_word_followed_by(text, start, first, ':') {
            Some(at) if at < end => Some(line_of(text, at)),
            _ => Some(line_of(text, start)),
        }
    }

    /// The line of the wire `(from, to)`.
    pub fn wire_line(&self, from: &str, to: &str) -> Option<usize> {
        let text = self.text.as_deref()?;
        let wires = find_word_followed_by(text, 0, "wires", ':').unwrap_or(0);
        let quoted = format!("\"{from}\"");
        let mut at = wires;
        while let Some(i) = text[at..].find(&quoted) {
            let p = at + i;
            let rest = text[p + quoted.len()..].trim_start();
            if let Some(rest) = rest.strip_prefix(',')
                && rest.trim_start().starts_with(&format!("\"{to}\""))
            {
                return Some(line_of(text, p));
            }
            at = p + quoted.len();
        }
        None
    }

    /// The block (name and type) whose definition encloses line `line`,
    /// found in the text alone (for errors raised while parsing).
    /// The whole line counts, so that an error on a block's type name
    /// (`"b": {"Gainn": ...}`) names block `b`.
    pub fn block_before(&self, line: usize) -> Option<(String, String)> {
        let text = self.text.as_deref()?;
        let offset: usize = text.split_inclusive('\n').take(line).map(str::len).sum();
        let head = &text[..offset.min(text.len())];
        let start = find_word_followed_by(head, 0, "blocks", ':')?;
        // the last `"name": {"Type"` before the position
        let mut found = None;
        let mut at = start;
        while let Some(i) = head[at..].find('"') {
            let open = at + i;
            let Some(len) = head[open + 1..].find('"') else {
                break;
            };
            let name = &head[open + 1..open + 1 + len];
            let rest = head[open + 2 + len..].trim_start();
            if let Some(rest) = rest.strip_prefix(':')
                && let Some(rest) = rest.trim_start().strip_prefix('{')
                && let Some(rest) = rest.trim_start().strip_prefix('"')
                && let Some(end) = rest.find('"')
            {
                found = Some((name.to_string(), rest[..end].to_string()));
            }
            at = open + 2 + len;
        }
        found
    }

    /// The line of the signal `signal` in the `log` list.
    pub fn log_line(&self, signal: &str) -> Option<usize> {
        let text = self.text.as_deref()?;
        let log = find_word_followed_by(text, 0, "log", ':')?;
        let i = text[log..].find(&format!("\"{signal}\""))?;
        Some(line_of(text, log + i))
    }
}

fn line_of(text: &str, offset: usize) -> usize {
    text[..offset].matches('\n').count() + 1
}

/// Offset of the next `"name":` after `start` (the end of a block's text).
fn next_block_offset(text: &str, start: usize) -> Option<usize> {
    let bytes = text.as_bytes();
    let mut i = start + 1;
    // skip the block's own name
    while i < bytes.len() && bytes[i] != b'"' {
        i += 1;
    }
    i += 1;
    while i < bytes.len() {
        if bytes[i] == b'"' {
            let close = text[i + 1..].find('"')? + i + 1;
            if let Some(rest) = text[close + 1..].trim_start().strip_prefix(':')
                && rest.trim_start().starts_with('{')
            {
                return Some(i);
            }
            i = close + 1;
        } else {
            i += 1;
        }
    }
    None
}

/// Offset of `word` (as a whole identifier) followed by `next` after
/// optional whitespace, searching from `from`.
fn find_word_followed_by(text: &str, from: usize, word: &str, next: char) -> Option<usize> {
    let mut at = from;
    while let Some(i) = text.get(at..)?.find(word) {
        let p = at + i;
        let before_ok = p == 0 || {
            let c = text[..p].chars().next_back().unwrap_or(' ');
            !(c.is_alphanumeric() || c == '_' || c == '"')
        };
        let after = &text[p + word.len()..];
        let after_ok = !after
            .chars()
            .next()
            .is_some_and(|c| c.is_alphanumeric() || c == '_');
        if before_ok && after_ok && after.trim_start().starts_with(next) {
            return Some(p);
        }
        at = p + word.len();
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "(\n    name: \"x\",\n    dt: 0.001,\n    blocks: {\n        \"a\": {\"Gain\": (\n            k: 2.0,\n        )},\n        \"b\": {\"Gain\": (k: 1.0)},\n    },\n    wires: [\n        (\"a.y\", \"b.u\"),\n    ],\n)\n";

    fn src() -> Source {
        Source {
            file: "x.ron".into(),
            text: Some(TEXT.into()),
        }
    }

    #[test]
    fn finds_blocks_params_and_wires() {
        let s = src();
        assert_eq!(s.field_line("dt"), Some(3));
        assert_eq!(s.block_line("a"), Some(5));
        assert_eq!(s.param_line("a", "k"), Some(6));
        assert_eq!(s.param_line("b", "k"), Some(8));
        assert_eq!(s.param_line("b", "missing"), Some(8));
        assert_eq!(s.wire_line("a.y", "b.u"), Some(11));
        assert_eq!(s.wire_line("a.y", "c.u"), None);
    }
}
