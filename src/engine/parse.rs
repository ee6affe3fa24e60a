//! Turning RON parse and deserialisation errors into [`Problem`]s with the
//! file, line, column, the offending line and a hint.

use super::error::{Problem, closest};
use super::source::Source;
use ron::error::{Error as RonError, SpannedError};

/// The problem for a RON error of `source`.
pub fn syntax_problem(source: &Source, err: &SpannedError) -> Problem {
    let (line, column) = token_start(source, err.span.start.line, err.span.start.col);
    let message = match &err.code {
        RonError::NoSuchStructField { .. }
        | RonError::MissingStructField { .. }
        | RonError::DuplicateStructField { .. }
        | RonError::NoSuchEnumVariant { .. }
        | RonError::Message(_) => describe(&err.code),
        other => format!("syntax error: {}", describe(other)),
    };
    let mut p = source.at(line, column, message);
    p.help = hint(&err.code);
    p
}

fn describe(code: &RonError) -> String {
    let text = code.to_string();
    // typetag reports unknown block types as "unknown variant"; say what it is.
    if let Some(rest) = text.strip_prefix("unknown variant ") {
        return format!("unknown block or model type {rest}");
    }
    text
}

fn hint(code: &RonError) -> Option<String> {
    match code {
        RonError::NoSuchStructField {
            expected, found, ..
        } => closest(found, expected.iter().copied()).map(|c| format!("did you mean `{c}`?")),
        RonError::NoSuchEnumVariant {
            expected, found, ..
        } => closest(found, expected.iter().copied()).map(|c| format!("did you mean `{c}`?")),
        RonError::MissingStructField { field, .. } => {
            Some(format!("add `{field}: ...` to the parameters"))
        }
        RonError::ExpectedMapColon | RonError::ExpectedComma => {
            Some("entries of lists and maps are separated by commas".into())
        }
        RonError::ExpectedDifferentStructName { .. } | RonError::ExpectedMapEnd => None,
        RonError::Message(m) if m.starts_with("unknown variant") => {
            let (found, expected) = split_unknown_variant(m)?;
            let c = closest(&found, expected.iter().map(String::as_str))?;
            Some(format!("did you mean `{c}`?"))
        }
        RonError::Message(m) if m.contains("expected a map") || m.contains("Expected opening `{`") => {
            Some("a block is written {\"Type\": (param: value, ...)}".into())
        }
        RonError::ExpectedMap => Some("a block is written {\"Type\": (param: value, ...)}".into()),
        _ => None,
    }
}

/// From "unknown variant `X`, expected one of `A`, `B`", the found name and
/// the expected names.
fn split_unknown_variant(m: &str) -> Option<(String, Vec<String>)> {
    let mut parts = m.split('`').skip(1).step_by(2).map(str::to_string);
    let found = parts.next()?;
    Some((found, parts.collect()))
}

/// RON spans start at the whitespace before the bad token: move to the
/// token itself.
fn token_start(source: &Source, line: usize, col: usize) -> (usize, usize) {
    let Some(text) = source.text.as_deref() else {
        return (line, col);
    };
    let mut l = line;
    let mut c = col;
    let lines: Vec<&str> = text.lines().collect();
    while let Some(s) = lines.get(l.wrapping_sub(1)) {
        let rest: Vec<char> = s.chars().skip(c.saturating_sub(1)).collect();
        if let Some(i) = rest.iter().position(|ch| !ch.is_whitespace()) {
            return (l, c + i);
        }
        if l >= lines.len() {
            break;
        }
        l += 1;
        c = 1;
    }
    (line, col)
}
