//! A block's structural parameters in graph-file syntax, from the Rust
//! source of their value ([`StructureSource::value`]): `fpiac::blocks::
//! PlantStructure { actuated: &[0], integrator:
//! fpiac::blocks::PlantIntegrator::Euler, substeps: 1 }` reads as
//! `actuated: [0]`, `integrator: Euler`, `substeps: 1`, so that a refusal
//! names the parameter and both values as a graph file writes them
//! (`plant.integrator: compiled Euler, given Rk4`).
//!
//! [`StructureSource::value`]: crate::engine::StructureSource

/// The fields that a block's `prepare` derives from its parameters rather
/// than reads (the inverse dynamics' free set and form of solve).
const DERIVED: [&str; 4] = ["free", "decoupled", "recursive", "constant_mass"];

/// The `(field, value)` pairs of a struct literal `Path { a: x, b: y }`,
/// each value in graph-file syntax; `None` when `source` is not one.
fn fields(source: &str) -> Option<Vec<(String, String)>> {
    let body = source.trim().strip_suffix('}')?;
    let (_, body) = body.split_once('{')?;
    let mut out = Vec::new();
    for part in split_top(body) {
        let (name, value) = part.split_once(':')?;
        out.push((name.trim().to_string(), graph_syntax(value.trim())));
    }
    Some(out)
}

/// `s` split at the commas outside brackets, braces, parentheses, string
/// literals and a closure's `|...|` parameters; empty parts dropped.
fn split_top(s: &str) -> Vec<&str> {
    let (mut depth, mut quoted, mut escaped, mut start) = (0i32, false, false, 0);
    let mut piped = false;
    let mut parts = Vec::new();
    for (i, c) in s.char_indices() {
        match c {
            _ if escaped => escaped = false,
            '\\' if quoted => escaped = true,
            '"' => quoted = !quoted,
            '|' if !quoted && depth == 0 => piped = !piped,
            '[' | '{' | '(' if !quoted => depth += 1,
            ']' | '}' | ')' if !quoted => depth -= 1,
            ',' if !quoted && !piped && depth == 0 => {
                parts.push(&s[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    parts.push(&s[start..]);
    parts.into_iter().filter(|p| !p.trim().is_empty()).collect()
}

/// A field's Rust value as a graph file writes it: `&[0, 1]` as `[0, 1]`,
/// `fpiac::blocks::PlantIntegrator::Rk4` as `Rk4`; others as they are.
fn graph_syntax(value: &str) -> String {
    let v = value.strip_prefix('&').unwrap_or(value);
    if v.contains("::")
        && v.chars()
            .all(|c| c.is_alphanumeric() || c == '_' || c == ':')
    {
        v.rsplit("::").next().unwrap_or(v).to_string()
    } else {
        v.to_string()
    }
}

/// What differs between the structural parameters `given` (the loaded
/// graph's) and `compiled` (both as Rust source or its `Debug` form), one
/// `{prefix}param: compiled X, given Y` for each differing field (`prefix`
/// as `plant.` or empty), joined by `; `; `None` when either is not a
/// struct literal of the same fields.
pub(crate) fn differences(prefix: &str, given: &str, compiled: &str) -> Option<String> {
    let (g, c) = (fields(given)?, fields(compiled)?);
    if g.len() != c.len() || g.iter().zip(&c).any(|(a, b)| a.0 != b.0) {
        return None;
    }
    let said: Vec<String> = g
        .iter()
        .zip(&c)
        // a formula's `eval` is its `code`, made a closure
        .filter(|(a, b)| a.1 != b.1 && a.0 != "eval")
        .map(|((name, given), (_, compiled))| {
            let name = match name.as_str() {
                "code" => "expr (in Rust)".to_string(),
                n if DERIVED.contains(&n) => format!("{n} (derived from the others)"),
                n => n.to_string(),
            };
            format!("{prefix}{name}: compiled {compiled}, given {given}")
        })
        .collect();
    (!said.is_empty()).then(|| said.join("; "))
}

/// [`differences`] without a prefix, or both values in full when they are
/// not struct literals: what [`crate::engine::FormError::Structure`] says.
pub(crate) fn form_difference(given: &str, compiled: &str) -> String {
    differences("", given, compiled).unwrap_or_else(|| format!("{given}, compiled for {compiled}"))
}

#[cfg(test)]
mod tests {
    use super::differences;

    #[test]
    fn names_each_differing_field_in_graph_syntax() {
        let p = |i: &str, n: usize| {
            format!(
                "fpiac::blocks::PlantStructure {{ actuated: &[0], integrator: fpiac::blocks::PlantIntegrator::{i}, substeps: {n} }}"
            )
        };
        assert_eq!(
            differences("plant.", &p("Rk4", 1), &p("Euler", 1)).as_deref(),
            Some("plant.integrator: compiled Euler, given Rk4")
        );
        assert_eq!(
            differences("plant.", &p("Rk4", 3), &p("Euler", 1)).as_deref(),
            Some(
                "plant.integrator: compiled Euler, given Rk4; plant.substeps: compiled 1, given 3"
            )
        );
        assert_eq!(differences("plant.", &p("Euler", 1), &p("Euler", 1)), None);
        let id = |p: &str, f: &str| {
            format!(
                "fpiac::blocks::InverseDynamicsStructure {{ prescribed: &{p}, actuated: &[0], free: &{f}, decoupled: true, recursive: false, constant_mass: true }}"
            )
        };
        assert_eq!(
            differences("response.", &id("[0, 1]", "[]"), &id("[0]", "[1]")).as_deref(),
            Some(
                "response.prescribed: compiled [0], given [0, 1]; response.free (derived from the others): compiled [1], given []"
            )
        );
        let f = |code: &str| {
            format!(
                "fpiac::blocks::expression::Formula {{ code: {code:?}, eval: |p: &[f64], u: &[f64]| -> f64 {{ f(p[0], u[1]) }} }}"
            )
        };
        assert_eq!(
            differences("law.", &f("a, b"), &f("a")).as_deref(),
            Some("law.expr (in Rust): compiled \"a\", given \"a, b\"")
        );
        assert_eq!(differences("x.", "X", &p("Euler", 1)), None);
    }
}
