//! Positions in a graph file: the line of a block, a parameter or a wire, so
//! that problems found after parsing still point into the file.

use crate::engine::text::error::{Problem, ProblemKind};
use crate::engine::text::spans::Spans;
use std::sync::{Arc, OnceLock};

/// The text of a graph file and its name, for locating problems.
#[derive(Debug, Clone, Default)]
pub struct Source {
    /// File name as given by the user (`<code>` for graphs built in Rust).
    pub file: String,
    /// The file's text, when the graph came from a file.
    pub text: Option<String>,
    /// Where the parts of `text` are, parsed once (clones share it).
    spans: OnceLock<Arc<Spans>>,
    /// The byte offset where each line of `text` starts, found once: a
    /// line is found by a binary search, not by counting from the start.
    lines: OnceLock<Arc<Vec<usize>>>,
}

impl PartialEq for Source {
    fn eq(&self, other: &Source) -> bool {
        self.file == other.file && self.text == other.text
    }
}

impl Eq for Source {}

impl Source {
    /// The source of the file `file` with its text.
    pub fn new(file: impl Into<String>, text: Option<String>) -> Self {
        Source {
            file: file.into(),
            text,
            spans: OnceLock::new(),
            lines: OnceLock::new(),
        }
    }

    /// The source of a graph built in code.
    pub fn code() -> Self {
        Source::new("<code>", None)
    }

    /// A problem at `line` (1-based), with that line as its snippet.
    pub fn at_line(
        &self,
        kind: ProblemKind,
        line: Option<usize>,
        message: impl Into<String>,
    ) -> Problem {
        let mut p = Problem::new(kind, &self.file, message);
        p.line = line;
        p.snippet = line.and_then(|l| self.line_text(l));
        p
    }

    /// A problem at `line:column`.
    pub fn at(
        &self,
        kind: ProblemKind,
        line: usize,
        column: usize,
        message: impl Into<String>,
    ) -> Problem {
        let mut p = self.at_line(kind, Some(line), message);
        p.column = Some(column);
        p
    }

    /// The text of line `line` (1-based).
    pub fn line_text(&self, line: usize) -> Option<String> {
        let text = self.text.as_deref()?;
        let starts = self.line_starts();
        let i = line.checked_sub(1)?;
        let start = *starts.get(i)?;
        // past the last line (`str::lines` yields no empty last line)
        if start >= text.len() {
            return None;
        }
        let end = starts.get(i + 1).map_or(text.len(), |&e| e - 1);
        Some(text[start..end].trim_end().to_string())
    }

    /// The byte offset where each line starts (0 first).
    fn line_starts(&self) -> Arc<Vec<usize>> {
        self.lines
            .get_or_init(|| {
                let text = self.text.as_deref().unwrap_or("");
                let ends = text.match_indices('\n').map(|(i, _)| i + 1);
                Arc::new(std::iter::once(0).chain(ends).collect())
            })
            .clone()
    }

    /// Where the parts of the file are, as the RON parser read them (empty
    /// for a graph built in code).
    pub fn spans(&self) -> Arc<Spans> {
        self.spans
            .get_or_init(|| Arc::new(self.text.as_deref().map(Spans::of).unwrap_or_default()))
            .clone()
    }

    /// The line (1-based) of byte `offset` of the text.
    pub fn line_at(&self, offset: Option<usize>) -> Option<usize> {
        let text = self.text.as_deref()?;
        let offset = offset?.min(text.len());
        // the lines starting at or before `offset`: one more than the
        // newlines before it
        Some(self.line_starts().partition_point(|&s| s <= offset))
    }

    /// The byte offset of `line:column` (both 1-based) in the text.
    fn offset_of(&self, line: usize, column: usize) -> Option<usize> {
        let text = self.text.as_deref()?;
        let start = self
            .line_starts()
            .get(line.saturating_sub(1))
            .map_or(text.len(), |&s| s);
        Some(start + column.saturating_sub(1))
    }

    /// The line of the top-level field `field:` (`dt`, `duration`, ...).
    pub fn field_line(&self, field: &str) -> Option<usize> {
        let s = self.spans();
        self.line_at(s.part(s.child(0, field)?).at)
    }

    /// The part that defines block `name` (`"name": ...` in `blocks`).
    fn block_part(s: &Spans, name: &str) -> Option<usize> {
        s.child(s.child(0, "blocks")?, name)
    }

    /// The line where block `name` is defined.
    pub fn block_line(&self, name: &str) -> Option<usize> {
        let s = self.spans();
        self.line_at(s.part(Self::block_part(&s, name)?).at)
    }

    /// The line of the entry `"key": ...` of the `set:` map of subsystem
    /// block `name`; `None` when the file does not write it.
    pub fn set_entry_line(&self, name: &str, key: &str) -> Option<usize> {
        let s = self.spans();
        let (set, whole) = s.find(Self::block_part(&s, name)?, "set");
        if !whole {
            return None;
        }
        self.line_at(s.first_at(s.child(set, key)?))
    }

    /// The line of parameter `param` of block `name` (a dotted path is
    /// followed as far as the file writes it), or the block's line.
    pub fn param_line(&self, name: &str, param: &str) -> Option<usize> {
        let s = self.spans();
        let block = Self::block_part(&s, name)?;
        let (at, _) = s.find(block, param);
        self.line_at(s.first_at(at))
    }

    /// The line and column (both 1-based, the column in characters) of
    /// the character at byte `offset` of the string value of parameter
    /// `param` of block `name`, as the file writes it: in a string with
    /// escapes (`"a\tb"`) or a raw string (`r#"..."#`) too. `None` when
    /// the parameter is not a string written in the file.
    pub fn param_char(&self, name: &str, param: &str, offset: usize) -> Option<(usize, usize)> {
        let text = self.text.as_deref()?;
        let s = self.spans();
        let (at, whole) = s.find(Self::block_part(&s, name)?, param);
        let part = s.part(at);
        let (value, lent) = part.string.as_ref().filter(|_| whole)?;
        if offset > value.len() {
            return None;
        }
        let pos = match lent {
            // borrowed from the text: no escapes, the bytes are the file's
            Some(start) => start + offset,
            None => {
                let key = part.key.as_deref()?;
                crate::engine::text::spans::char_in_literal(text, part.at? + key.len(), offset)?
            }
        };
        let line_start = text[..pos].rfind('\n').map_or(0, |i| i + 1);
        Some((
            self.line_at(Some(pos))?,
            text[line_start..pos].chars().count() + 1,
        ))
    }

    /// The line of the wire `(from, to)`.
    pub fn wire_line(&self, from: &str, to: &str) -> Option<usize> {
        let s = self.spans();
        let wires = s.child(0, "wires")?;
        let wire = s.children(wires).find(|&w| {
            let ends: Vec<Option<&str>> = s
                .children(w)
                .map(|e| s.part(e).string.as_ref().map(|x| x.0.as_str()))
                .collect();
            ends == [Some(from), Some(to)]
        })?;
        self.line_at(s.first_at(wire))
    }

    /// The block (name and type) whose definition encloses line `line`,
    /// for errors raised while parsing: the last block whose name comes
    /// before the end of that line, if the line is inside `blocks`. The
    /// whole line counts, so that an error on a block's type name
    /// (`"b": {"Gainn": ...}`) names block `b`.
    pub fn block_before(&self, line: usize) -> Option<(String, String)> {
        // the start of the next line
        let end = self.offset_of(line + 1, 1)?;
        let s = self.spans();
        let blocks = s.child(0, "blocks")?;
        // the section after `blocks` starts where it is no longer inside
        let after = s
            .children(0)
            .filter(|&c| c > blocks)
            .find_map(|c| s.part(c).at);
        if after.is_some_and(|a| a < end) || s.part(blocks).at.is_some_and(|a| a >= end) {
            return None;
        }
        let block = s
            .children(blocks)
            .take_while(|&b| s.part(b).at.is_some_and(|a| a < end))
            .last()?;
        let name = s.part(block).key.clone()?;
        let kind = s
            .children(block)
            .next()
            .and_then(|t| s.part(t).key.clone())
            .unwrap_or_default();
        Some((name, kind))
    }

    /// The parameter (a dotted path below its block, type tags left out)
    /// whose value holds `line:column`: the innermost entry of a block
    /// that starts before that position.
    pub fn param_at(&self, line: usize, column: usize) -> Option<String> {
        let offset = self.offset_of(line, column)?;
        let s = self.spans();
        let blocks = s.child(0, "blocks")?;
        let inside = s.descendants(blocks);
        let mut at = *inside
            .iter()
            .rfind(|&&i| s.part(i).key.is_some() && s.part(i).at.is_some_and(|a| a <= offset))?;
        let mut path = Vec::new();
        while s.part(at).parent != Some(blocks) {
            let key = s.part(at).key.as_deref();
            // type tags (`Gain`, `CoupledSprings`) are CamelCase, parameters not
            if let Some(k) = key.filter(|k| !k.starts_with(|c: char| c.is_ascii_uppercase())) {
                path.push(k.to_string());
            }
            at = s.part(at).parent?;
        }
        path.reverse();
        (!path.is_empty()).then(|| path.join("."))
    }

    /// The line of the signal `signal` in the `log` list.
    pub fn log_line(&self, signal: &str) -> Option<usize> {
        let s = self.spans();
        let log = s.child(0, "log")?;
        let entry = s
            .children(log)
            .find(|&e| s.part(e).string.as_ref().is_some_and(|x| x.0 == signal))?;
        self.line_at(s.part(entry).at)
    }
}

#[cfg(test)]
mod tests {
    use super::Source;

    /// The line table gives what counting from the start gives: the line
    /// of every offset, the text of every line (none past the last), the
    /// offset of every line's start.
    #[test]
    fn lines_found_by_the_table_are_those_counted_from_the_start() {
        for text in ["", "a", "a\n", "a\nb", "\n\n", "ab\r\ncd\r\n", "é\nxy\n\nz"] {
            let s = Source::new("f", Some(text.to_string()));
            for offset in 0..=text.len() + 2 {
                let end = offset.min(text.len());
                if text.is_char_boundary(end) {
                    let counted = text[..end].matches('\n').count() + 1;
                    assert_eq!(s.line_at(Some(offset)), Some(counted), "{text:?} {offset}");
                }
            }
            for line in 0..text.len() + 3 {
                let counted = line
                    .checked_sub(1)
                    .and_then(|i| text.lines().nth(i))
                    .map(|l| l.trim_end().to_string());
                assert_eq!(s.line_text(line), counted, "{text:?} line {line}");
                let start: usize = text
                    .split_inclusive('\n')
                    .take(line.saturating_sub(1))
                    .map(str::len)
                    .sum();
                assert_eq!(
                    s.offset_of(line, 3),
                    Some(start + 2),
                    "{text:?} line {line}"
                );
            }
        }
    }
}
