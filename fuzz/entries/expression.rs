//! Any byte string as an `Expression` block's text: the first line names
//! the inputs (comma-separated), the second the parameters
//! (`name=value`, comma-separated), the rest is the formula. The formula
//! is parsed with those names, compiled to its stack program, evaluated at
//! two points and written as Rust code (a compiled graph's form); then the
//! block is built in a graph fed by constants and run for 3 cycles.

use fpiac::blocks::Constant;
use fpiac::blocks::expression::{Expression, Program, Scope, eval, parse};
use fpiac::engine::Graph;

/// Runs one input; whether the formula parsed and its block ran.
pub fn run(data: &[u8]) -> bool {
    let Ok(text) = std::str::from_utf8(data) else {
        return false;
    };
    let mut lines = text.splitn(3, '\n');
    let (Some(inputs), Some(parameters), Some(formula)) =
        (lines.next(), lines.next(), lines.next())
    else {
        return false;
    };
    let inputs: Vec<String> = names(inputs).map(str::to_string).collect();
    let parameters: Vec<(&str, f64)> = names(parameters)
        .map(|p| match p.split_once('=') {
            Some((n, v)) => (n.trim(), v.trim().parse().unwrap_or(1.0)),
            None => (p, 1.0),
        })
        .collect();
    let params: Vec<&str> = parameters.iter().map(|(n, _)| *n).collect();
    let scope = Scope {
        inputs: &inputs,
        params: &params,
    };
    let parsed = match parse::parse(formula, &scope) {
        Ok(ast) => {
            let program = Program::new(&ast);
            let mut stack = vec![0.0; program.depth()];
            let p: Vec<f64> = parameters.iter().map(|(_, v)| *v).collect();
            for x in [0.0, -1.5] {
                let u = vec![x; inputs.len()];
                let _ = program.eval(&p, &u, &mut stack);
            }
            let _ = eval::rust(&ast, &inputs, &params);
            true
        }
        Err(e) => {
            let _ = e.to_string();
            false
        }
    };
    in_a_graph(&inputs, &parameters, formula) && parsed
}

fn names(line: &str) -> impl Iterator<Item = &str> {
    line.split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .take(16)
}

/// The block, its inputs fed by constants (one of two components, the
/// others of one), built and run.
fn in_a_graph(inputs: &[String], parameters: &[(&str, f64)], formula: &str) -> bool {
    let names: Vec<&str> = inputs.iter().map(String::as_str).collect();
    let mut graph = Graph::new("expression", 0.01, 0.03);
    graph.add("law", Expression::new(&names, parameters, formula));
    for (i, name) in inputs.iter().enumerate() {
        let source = format!("u{i}");
        let value = if i == 0 { vec![0.5, -2.0] } else { vec![0.25] };
        graph.add(source.clone(), Constant::new(value));
        graph.connect(format!("{source}.q"), format!("law.{name}"));
    }
    super::load_run::build_and_run(graph, 3)
}
