//! File paths inside graph files: a relative path is relative to the folder
//! of the file that names it, for a subsystem's `file` and for every field
//! a layer registers as holding a path ([`register_path_field!`], e.g. a
//! URDF model's `file`).
//!
//! The loader resolves them explicitly, with the file's folder in hand:
//! before a file's text is deserialised, [`resolve_paths`] replaces each
//! relative path of a registered field by that path joined to the folder
//! ([`normalize`]d), so the value that reaches the deserialiser (and the
//! type that reads it) is already relative to the working directory. No
//! context is kept anywhere else (no thread-local, no global). A position
//! in the rewritten text (a deserialisation error) is mapped back to the
//! original text with [`Resolved::original_position`], so messages point
//! where the user's file has the token.

use crate::engine::text::ron::ron_options;
use crate::engine::text::spans::Spans;
use ron::error::SpannedError;
use serde::de::DeserializeOwned;
use std::borrow::Cow;
use std::path::{Component, Path, PathBuf};

/// A field that holds a file path: field `field` of the value tagged `tag`
/// (`{"Urdf": (file: "robots/ur5.urdf")}`: tag `Urdf`, field `file`).
#[derive(Debug)]
pub struct PathField {
    /// The type's tag in graph files.
    pub tag: &'static str,
    /// The field's name.
    pub field: &'static str,
}

inventory::collect!(PathField);

/// Registers a field that holds a file path relative to the file that
/// names it: `register_path_field!("Urdf", "file")`.
#[macro_export]
macro_rules! register_path_field {
    ($tag:expr, $field:expr) => {
        $crate::inventory::submit! {
            $crate::engine::PathField { tag: $tag, field: $field }
        }
    };
}

/// `path` with `a/../` and `./` removed (lexically), as the user would
/// write it: `graphs/../robots/ur5.urdf` is `robots/ur5.urdf`.
pub fn normalize(path: &Path) -> PathBuf {
    let mut out: Vec<Component<'_>> = Vec::new();
    for c in path.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir if matches!(out.last(), Some(Component::Normal(_))) => {
                out.pop();
            }
            c => out.push(c),
        }
    }
    out.iter().collect()
}

/// `path` (as written in a file in `dir`) relative to the working
/// directory: joined to `dir` when relative, and normalised.
pub fn relative_to(dir: &Path, path: &str) -> PathBuf {
    normalize(&dir.join(path))
}

/// One replaced path: where it was in the original text and how long it
/// was there and is now (in characters).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Edit {
    line: usize,
    /// 1-based column of the path's first character.
    col: usize,
    old_chars: usize,
    new_chars: usize,
}

/// A text with its registered paths resolved ([`resolve_paths`]).
#[derive(Debug)]
pub struct Resolved<'t> {
    /// The text to deserialise.
    pub text: Cow<'t, str>,
    edits: Vec<Edit>,
}

impl Resolved<'_> {
    /// The position in the original text of the 1-based `(line, col)` of
    /// the rewritten one (a position inside a replaced path is its start).
    pub fn original_position(&self, line: usize, col: usize) -> (usize, usize) {
        let mut shift = 0isize;
        for e in self.edits.iter().filter(|e| e.line == line) {
            let start = (e.col as isize + shift) as usize;
            let end = start + e.new_chars;
            if col >= end {
                shift += e.new_chars as isize - e.old_chars as isize;
            } else if col >= start {
                return (line, e.col);
            }
        }
        (line, (col as isize - shift).max(1) as usize)
    }
}

/// `text` (of a file in `dir`, walked as `spans`) with the relative path of
/// every registered [`PathField`] made relative to the working directory.
pub fn resolve_paths<'t>(text: &'t str, spans: &Spans, dir: &Path) -> Resolved<'t> {
    let fields: Vec<&PathField> = inventory::iter::<PathField>.into_iter().collect();
    let mut replaced: Vec<(usize, usize, String)> = Vec::new();
    if !fields.is_empty() && !dir.as_os_str().is_empty() {
        for i in 0..spans.len() {
            let part = spans.part(i);
            let (Some(key), Some((value, Some(at))), Some(parent)) =
                (&part.key, &part.string, part.parent)
            else {
                continue;
            };
            let tag = spans.part(parent).key.as_deref();
            let registered = fields.iter().any(|f| f.field == key && Some(f.tag) == tag);
            let exact = text.get(*at..at + value.len()) == Some(value.as_str());
            if registered && exact && Path::new(value).is_relative() {
                let new = relative_to(dir, value).display().to_string();
                replaced.push((*at, value.len(), new));
            }
        }
    }
    if replaced.is_empty() {
        return Resolved {
            text: Cow::Borrowed(text),
            edits: Vec::new(),
        };
    }
    replaced.sort_by_key(|r| r.0);
    let mut out = String::with_capacity(text.len());
    let mut edits = Vec::new();
    let mut last = 0;
    for (at, len, new) in replaced {
        out.push_str(&text[last..at]);
        out.push_str(&new);
        last = at + len;
        let line_start = text[..at].rfind('\n').map_or(0, |n| n + 1);
        edits.push(Edit {
            line: text[..at].matches('\n').count() + 1,
            col: text[line_start..at].chars().count() + 1,
            old_chars: text[at..at + len].chars().count(),
            new_chars: new.chars().count(),
        });
    }
    out.push_str(&text[last..]);
    Resolved {
        text: Cow::Owned(out),
        edits,
    }
}

/// Deserialises `text`, the text of a file in `dir` walked as `spans`, with
/// its registered paths resolved ([`resolve_paths`]); the positions of an
/// error are those of `text`.
pub fn from_str_in<T: DeserializeOwned>(
    text: &str,
    spans: &Spans,
    dir: &Path,
) -> Result<T, SpannedError> {
    let resolved = resolve_paths(text, spans, dir);
    ron_options().from_str(&resolved.text).map_err(|mut e| {
        for at in [&mut e.span.start, &mut e.span.end] {
            (at.line, at.col) = resolved.original_position(at.line, at.col);
        }
        e
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normalize_removes_dot_steps_but_not_leading_parents() {
        assert_eq!(
            normalize(Path::new("graphs/../robots/./ur5.urdf")),
            Path::new("robots/ur5.urdf")
        );
        assert_eq!(normalize(Path::new("../a/b")), Path::new("../a/b"));
    }

    #[test]
    fn positions_after_a_replaced_path_map_back() {
        let r = Resolved {
            text: Cow::Borrowed(""),
            edits: vec![Edit {
                line: 2,
                col: 10,
                old_chars: 4,
                new_chars: 9,
            }],
        };
        assert_eq!(r.original_position(2, 25), (2, 20));
        assert_eq!(r.original_position(2, 12), (2, 10));
        assert_eq!(r.original_position(2, 5), (2, 5));
        assert_eq!(r.original_position(3, 25), (3, 25));
    }
}
