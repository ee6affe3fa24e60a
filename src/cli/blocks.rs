//! `fpiac blocks`: every registered block type, its parameters and ports.

use fpiac::engine::registered_blocks;

/// Prints every registered block type.
pub fn list() {
    for info in registered_blocks() {
        let b = (info.example)();
        println!("{}: {}", info.name, info.summary);
        let params = ron::to_string(&b)
            .ok()
            .and_then(|s| {
                // {"Type":(params)} -> (params)
                let start = s.find(':')? + 1;
                Some(s[start..s.len() - 1].to_string())
            })
            .unwrap_or_default();
        println!("  example: {params}");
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
                let ft = if p.feedthrough { "" } else { ", state" };
                format!("{}: {ty}{ft}", p.name)
            })
            .collect();
        println!(
            "  inputs:  {}",
            if ins.is_empty() {
                "none".into()
            } else {
                ins.join(", ")
            }
        );
        println!("  outputs: {}", outs.join(", "));
    }
}
