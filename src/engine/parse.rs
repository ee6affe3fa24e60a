//! Turning RON parse and deserialisation errors into [`Problem`]s with the
//! file, line, column, the offending line and a hint.

use super::error::{Problem, closest};
use super::source::Source;
use ron::error::{Error as RonError, SpannedError};

/// The problem for a RON error of `source`.
pub fn syntax_problem(source: &Source, err: &SpannedError) -> Problem {
    let (line, column) = token_start(source, err.span.start.line, err.span.start.col);
    let text = err.code.to_string();
    let block = source.block_before(line);
    let within = block
        .as_ref()
        .map(|(name, ty)| format!("block `{name}` ({ty}): "))
        .unwrap_or_default();
    let (message, help) = if let Some(field) = missing_field(&text) {
        (
            format!("{within}missing parameter `{field}`"),
            Some(format!(
                "add `{field}: ...` (see `fpiac blocks` for an example)"
            )),
        )
    } else if let Some((found, expected)) = named_and_expected(&text, "field") {
        (
            format!(
                "{within}unknown parameter `{found}`; the parameters are: {}",
                expected.join(", ")
            ),
            did_you_mean(&found, &expected),
        )
    } else if let Some((found, expected)) = named_and_expected(&text, "enum variant") {
        let what = if expected.iter().any(|e| e == "Constant") {
            "block type"
        } else if expected.iter().any(|e| e == "Arm3") {
            "model type"
        } else {
            "variant"
        };
        (
            format!(
                "{}unknown {what} `{found}`; the known ones are: {}",
                if what == "block type" {
                    block
                        .as_ref()
                        .map(|(n, _)| format!("block `{n}`: "))
                        .unwrap_or_default()
                } else {
                    within.clone()
                },
                expected.join(", ")
            ),
            did_you_mean(&found, &expected),
        )
    } else if let Some(field) = missing_field(&text) {
        (
            format!("{within}missing parameter `{field}`"),
            Some(format!(
                "add `{field}: ...` (see `fpiac blocks` for an example)"
            )),
        )
    } else {
        let m = match &err.code {
            RonError::Message(_) => format!("{within}{text}"),
            // a syntax error sits between blocks as often as inside one
            _ => format!("syntax error: {text}"),
        };
        (m, hint(&err.code).or_else(|| hint_from_text(&text)))
    };
    let mut p = source.at(line, column, message);
    p.help = help;
    p
}

fn did_you_mean(found: &str, expected: &[String]) -> Option<String> {
    closest(found, expected.iter().map(String::as_str)).map(|c| format!("did you mean `{c}`?"))
}

/// Hints for errors that reach us as text only (through typetag).
fn hint_from_text(text: &str) -> Option<String> {
    if text.contains("Expected comma") {
        Some("entries are separated by commas; or is a bracket not closed?".into())
    } else if text.contains("Expected float") || text.contains("Expected integer") {
        Some("write a number, like `2.5` or `1e-3` (integers without a point)".into())
    } else if text.contains("Expected boolean") {
        Some("write `true` or `false`".into())
    } else if text.contains("Expected array") || text.contains("Expected sequence") {
        Some("a vector is a list: `[1.0, 2.0]`".into())
    } else {
        None
    }
}

/// From "Unexpected <what> named `X`, expected one of `a`, `b`" (the form
/// ron and serde give, also through typetag): `X` and the expected names.
fn named_and_expected(text: &str, what: &str) -> Option<(String, Vec<String>)> {
    let rest = text.split_once(&format!("{what} named `"))?.1;
    let (found, rest) = rest.split_once('`')?;
    let expected = rest
        .split('`')
        .skip(1)
        .step_by(2)
        .map(str::to_string)
        .collect();
    Some((found.to_string(), expected))
}

/// From "Unexpected missing field named `X` in `Y`" (ron) or "missing
/// field `X`" (serde): `X`.
fn missing_field(text: &str) -> Option<String> {
    let rest = text
        .split_once("missing field named `")
        .or_else(|| text.split_once("missing field `"))?
        .1;
    Some(rest.split_once('`')?.0.to_string())
}

fn hint(code: &RonError) -> Option<String> {
    match code {
        RonError::ExpectedMapColon | RonError::ExpectedComma => {
            Some("entries of lists and maps are separated by commas".into())
        }
        RonError::ExpectedMap => Some("a block is written {\"Type\": (param: value, ...)}".into()),
        RonError::ExpectedOption => Some("write the value itself, or `None`".into()),
        RonError::Eof => Some("a bracket or parenthesis is not closed".into()),
        _ => None,
    }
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
