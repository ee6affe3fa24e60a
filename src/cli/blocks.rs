//! `fpiac blocks`: every registered block type, its parameters (with units
//! and valid ranges) and ports.

use fpiac::engine::{Block, Kind, ParamInfo, Signal, registered_blocks};

/// A value in RON on one line, with a space after each `:` and `,`
/// (`{"Gain": (k: 2.0)}`), as a graph file would write it.
pub(super) fn one_line<T: serde::Serialize + ?Sized>(v: &T) -> String {
    let config = ron::ser::PrettyConfig::new()
        .new_line("")
        .indentor("")
        .separator(" ")
        .compact_arrays(true)
        .compact_structs(true)
        .compact_maps(true);
    // `Some(Force)` written `Force`, as graph files (which enable
    // implicit_some) write it, without the `#![enable(..)]` attribute
    fpiac::engine::ron_options()
        .to_string_pretty(v, config)
        .unwrap_or_default()
}

/// Prints the parameter lines of a listing (or `none`).
pub(super) fn print_params(params: &[ParamInfo]) {
    if params.is_empty() {
        outln!("  parameters: none");
        return;
    }
    outln!("  parameters:");
    for p in params {
        outln!("    {}", p.line());
    }
}

/// Prints every registered block type.
pub fn list() {
    outln!(
        "Every block type, with its parameters (valid range [unit] (default): meaning), an example \
         and the example's ports. Models (the `model` parameter) are listed by `fpiac models`."
    );
    for info in registered_blocks() {
        let b = (info.example)();
        outln!();
        outln!("{}: {}", info.name, info.summary);
        print_params(info.params);
        let text = one_line(&b);
        // {"Type": (params)} -> (params)
        let params = text
            .split_once(": ")
            .map(|(_, rest)| rest.strip_suffix('}').unwrap_or(rest).to_string())
            .unwrap_or_default();
        outln!("  example: {params}");
        let ins: Vec<String> = b
            .inputs()
            .iter()
            .map(|p| {
                let dim = p.dim.map_or("n".to_string(), |d| d.to_string());
                let kind = p.kind.map_or("any".to_string(), |k| k.to_string());
                format!("{}: {kind}[{dim}]", p.name)
            })
            .collect();
        let outs: Vec<String> = output_types(b.as_ref())
            .into_iter()
            .map(|(name, ty, feedthrough)| {
                let ft = if feedthrough { "" } else { " (state)" };
                format!("{name}: {ty}{ft}")
            })
            .collect();
        outln!(
            "  inputs:  {}",
            if ins.is_empty() {
                "none".into()
            } else {
                ins.join(", ")
            }
        );
        outln!("  outputs: {}", outs.join(", "));
        if !info.ports.is_empty() {
            outln!("  ports depend on the parameters: {}", info.ports);
        }
    }
}

/// Every output of the block with its type as a graph will see it
/// (`force[2]`; `force[n]` when the dimension follows the inputs; `(as
/// inputs)` when the kind does) and whether it is feedthrough. The inputs
/// that take any kind or dimension are tried with several (the example's
/// declared ones kept), and what does not change across them is the
/// output's own.
fn output_types(b: &dyn Block) -> Vec<(String, String, bool)> {
    let unknown = vec![None; b.inputs().len()];
    let ports = b.outputs(&unknown).unwrap_or_default();
    // the outputs for every probe kind and dimension that the block accepts
    let mut tried: Vec<Vec<Option<Signal>>> = Vec::new();
    // every kind an input of any kind is tried with, to tell an output's
    // own kind from one that follows the inputs
    for kind in Kind::ALL {
        for dim in [1, 3] {
            let inputs: Vec<Option<Signal>> = b
                .inputs()
                .iter()
                .map(|p| Some(Signal::new(p.dim.unwrap_or(dim), p.kind.unwrap_or(kind))))
                .collect();
            if let Ok(outs) = b.outputs(&inputs)
                && outs.len() == ports.len()
            {
                tried.push(outs.iter().map(|o| o.signal).collect());
            }
        }
    }
    ports
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let ty = match p.signal {
                Some(s) => s.to_string(),
                None => {
                    let seen: Vec<Signal> = tried.iter().filter_map(|o| o[i]).collect();
                    let same = |f: fn(&Signal) -> usize| seen.iter().all(|s| f(s) == f(&seen[0]));
                    match seen.first() {
                        Some(s0) if seen.iter().all(|s| s.kind == s0.kind) => {
                            let dim = if same(|s| s.dim) {
                                s0.dim.to_string()
                            } else {
                                "n".to_string()
                            };
                            format!("{}[{dim}]", s0.kind)
                        }
                        _ => "(as inputs)".to_string(),
                    }
                }
            };
            (p.name.clone(), ty, p.feedthrough)
        })
        .collect()
}
