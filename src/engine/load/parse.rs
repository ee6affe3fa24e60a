//! Turning RON parse and deserialisation errors into [`Problem`]s with the
//! file, line, column, the offending line and a hint.

use crate::engine::text::error::{Problem, ProblemKind, closest};
use crate::engine::text::source::Source;
use ron::error::{Error as RonError, SpannedError};

/// The problem for a RON error of `source`, by the error's kind (ron's
/// [`RonError`] variants carry the names involved; typetag's errors reach
/// ron through serde's own `unknown_variant` and `missing_field`, so they
/// arrive as the same variants).
pub fn syntax_problem(source: &Source, err: &SpannedError) -> Problem {
    let code = match &err.code {
        RonError::MissingStructField { field, outer } => Code::MissingField {
            field,
            outer: outer.as_deref(),
        },
        RonError::NoSuchStructField {
            expected,
            found,
            outer,
        } => Code::NoField {
            expected,
            found,
            outer: outer.as_deref(),
        },
        RonError::NoSuchEnumVariant {
            expected, found, ..
        } => Code::NoVariant { expected, found },
        code => Code::Other(code),
    };
    syntax_problem_of(source, err, code)
}

/// The error of [`syntax_problem`], with the names ron's variants carry
/// borrowed: from the variants themselves, or read back from the text of
/// an error that reached ron as a message.
enum Code<'a> {
    /// [`RonError::MissingStructField`].
    MissingField {
        field: &'a str,
        outer: Option<&'a str>,
    },
    /// [`RonError::NoSuchStructField`].
    NoField {
        expected: &'a [&'a str],
        found: &'a str,
        outer: Option<&'a str>,
    },
    /// [`RonError::NoSuchEnumVariant`].
    NoVariant {
        expected: &'a [&'a str],
        found: &'a str,
    },
    /// Any other.
    Other(&'a RonError),
}

/// [`syntax_problem`] for the error `code` at `err`'s position.
fn syntax_problem_of(source: &Source, err: &SpannedError, code: Code<'_>) -> Problem {
    let (line, column) = token_start(source, err.span.start.line, err.span.start.col);
    let block = source.block_before(line);
    let within = block
        .as_ref()
        .map(|(name, ty)| format!("block `{name}` ({ty}): "))
        .unwrap_or_default();
    let top_level = |outer: Option<&str>| outer == Some("GraphFile");
    let (message, help) = match code {
        Code::MissingField { field, outer } if top_level(outer) => (
            format!("missing `{field}`"),
            Some(format!("add `{field}: ...` at the top level of the graph")),
        ),
        Code::MissingField { field, .. } => {
            // a parameter of the block itself, or of a value inside it (a
            // model: `fpiac models` lists those)
            let of_block = block.as_ref().is_some_and(|(_, ty)| {
                crate::engine::system::block::registered_blocks()
                    .iter()
                    .any(|b| b.name == ty.as_str() && b.params.iter().any(|p| p.name == field))
            });
            let listing = if of_block {
                "see `fpiac blocks` for the block's parameters and an example"
            } else {
                "see `fpiac blocks` for a block's parameters, `fpiac models` for a model's"
            };
            (
                format!("{within}missing parameter `{field}`"),
                Some(format!("add `{field}: ...` ({listing})")),
            )
        }
        Code::NoField {
            expected,
            found,
            outer,
        } => {
            let what = if top_level(outer) {
                "section"
            } else {
                "parameter"
            };
            let at = if top_level(outer) {
                ""
            } else {
                within.as_str()
            };
            (
                format!(
                    "{at}unknown {what} `{found}`; the {what}s are: {}",
                    expected.join(", ")
                ),
                did_you_mean(found, expected),
            )
        }
        Code::NoVariant { expected, found } => {
            let blocks: Vec<&str> = registered_block_names();
            // typetag lists every block type linked in, registered for
            // `fpiac blocks` or not: all the registered ones are there
            let is_block = !blocks.is_empty() && blocks.iter().all(|b| expected.contains(b));
            // the value of a parameter named `model` (as the parser read it)
            let is_model = !is_block
                && source
                    .param_at(line, column)
                    .is_some_and(|p| p.rsplit('.').next() == Some("model"));
            let (what, at, extra) = if is_block {
                let at = block
                    .as_ref()
                    .map(|(n, _)| format!("block `{n}`: "))
                    .unwrap_or_default();
                (
                    "block type",
                    at,
                    ", and Subsystem (a graph file used as a block)",
                )
            } else if is_model {
                (
                    "model type",
                    within.clone(),
                    " (`fpiac models` describes each)",
                )
            } else {
                ("variant", within.clone(), "")
            };
            (
                format!(
                    "{at}unknown {what} `{found}`; the known ones are: {}{extra}",
                    expected.join(", ")
                ),
                did_you_mean(found, expected),
            )
        }
        // ron's errors raised inside a block (behind typetag) come back
        // through erased-serde as text, ron's `Display` of the same
        // variants: read the names back from it
        Code::Other(RonError::Message(text)) => {
            if let Some(field) = missing_field(text) {
                let code = Code::MissingField {
                    field: &field,
                    outer: None,
                };
                return syntax_problem_of(source, err, code);
            }
            for (what, variant) in [("field", true), ("enum variant", false)] {
                if let Some((found, expected)) = named_and_expected(text, what) {
                    let expected: Vec<&str> = expected.iter().map(String::as_str).collect();
                    let code = if variant {
                        Code::NoField {
                            expected: &expected,
                            found: &found,
                            outer: None,
                        }
                    } else {
                        Code::NoVariant {
                            expected: &expected,
                            found: &found,
                        }
                    };
                    return syntax_problem_of(source, err, code);
                }
            }
            // a value of the wrong kind names its parameter
            let param = is_value_error(text)
                .then(|| source.param_at(line, column))
                .flatten()
                .map(|p| format!("parameter `{p}`: "))
                .unwrap_or_default();
            (format!("{within}{param}{text}"), hint_from_text(text))
        }
        // a syntax error sits between blocks as often as inside one
        Code::Other(code) => (format!("syntax error: {code}"), hint(code)),
    };
    let mut p = source.at(ProblemKind::Syntax, line, column, message);
    p.help = help;
    p
}

/// From "Unexpected <what> named `X`, expected one of `a`, `b`" (ron's
/// `Display` of `NoSuchStructField` and `NoSuchEnumVariant`): `X` and the
/// expected names.
fn named_and_expected(text: &str, what: &str) -> Option<(String, Vec<String>)> {
    let rest = text.split_once(&format!("{what} named `"))?.1;
    let (found, rest) = rest.split_once('`')?;
    let rest = rest.split_once("expected").map_or("", |r| r.1);
    let expected = rest
        .split('`')
        .skip(1)
        .step_by(2)
        .map(str::to_string)
        .collect();
    Some((found.to_string(), expected))
}

/// From "Unexpected missing field named `X` in `Y`" (ron's `Display` of
/// `MissingStructField`): `X`.
fn missing_field(text: &str) -> Option<String> {
    let rest = text.split_once("missing field named `")?.1;
    Some(rest.split_once('`')?.0.to_string())
}

/// The type names of the registered blocks.
fn registered_block_names() -> Vec<&'static str> {
    crate::engine::system::block::registered_blocks()
        .iter()
        .map(|b| b.name)
        .collect()
}

/// Whether ron's error `text` is about a value (a number where a list was
/// expected, ...), not about the punctuation between values.
fn is_value_error(text: &str) -> bool {
    let punctuation = ["comma", "closing", "opening", "colon", "map colon"];
    (text.starts_with("Expected ") && !punctuation.iter().any(|p| text.contains(p)))
        || text.starts_with("invalid type")
        || text.starts_with("invalid value")
        || text.starts_with("invalid length")
}

/// Hints for ron's errors that reach us as text only (through typetag).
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

fn did_you_mean(found: &str, expected: &[&str]) -> Option<String> {
    closest(found, expected.iter().copied()).map(|c| format!("did you mean `{c}`?"))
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
