//! `fpiac blocks`: every registered block type, its parameters (with units
//! and valid ranges) and ports.

use fpiac::engine::{ParamInfo, registered_blocks};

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
        let unknown = vec![None; b.inputs().len()];
        let outs: Vec<String> = b
            .outputs(&unknown)
            .unwrap_or_default()
            .iter()
            .map(|p| {
                let ty = p
                    .signal
                    .map_or("(as inputs)".to_string(), |s| s.to_string());
                let ft = if p.feedthrough { "" } else { " (state)" };
                format!("{}: {ty}{ft}", p.name)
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
