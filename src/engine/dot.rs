//! Graphviz export: blocks as records whose fields are their ports, wires
//! as edges between ports, subsystems as nested clusters.

use super::flatten::Flat;
use super::graph::Graph;
use std::fmt::Write as _;

fn escape(s: &str) -> String {
    s.replace('\\', "\\\\")
        .replace('"', "\\\"")
        .replace(['{', '}', '|', '<', '>'], "_")
}

impl Graph {
    /// The graph in Graphviz DOT syntax (`dot -Tsvg`). Feedthrough outputs
    /// are drawn solid, state outputs (delays, plants) dashed; subsystems
    /// are clusters holding their blocks, named by their dotted paths.
    pub fn to_dot(&self) -> String {
        let flat = Flat::new(self);
        let mut s = format!(
            "digraph \"{}\" {{\n  rankdir=LR;\n  node [shape=record, fontname=\"Helvetica\"];\n",
            escape(&self.name)
        );
        write_level(&flat, 0, 1, &mut s);
        for w in &flat.wires {
            let Ok((from, dests)) = &w.ends else {
                continue;
            };
            let fb = flat.blocks[from.block].block;
            let unknown = vec![None; fb.inputs().len()];
            let feedthrough = fb
                .outputs(&unknown)
                .ok()
                .and_then(|o| o.into_iter().find(|p| p.name == from.port))
                .is_none_or(|p| p.feedthrough);
            let label = match from.range {
                Some((a, b)) if b == a + 1 => format!("label=\"[{a}]\", "),
                Some((a, b)) => format!("label=\"[{a}..{b}]\", "),
                None => String::new(),
            };
            let style = if feedthrough { "" } else { ", style=dashed" };
            for to in dests {
                let _ = writeln!(
                    s,
                    "  \"{}\":o_{}:e -> \"{}\":i_{}:w [{label}arrowhead=normal{style}];",
                    escape(&flat.blocks[from.block].path),
                    escape(&from.port),
                    escape(&flat.blocks[to.block].path),
                    escape(&to.port),
                );
            }
        }
        s.push_str("}\n");
        s
    }
}

/// Writes the blocks of level `lv` and, as clusters, its subsystems.
fn write_level(flat: &Flat<'_>, lv: usize, depth: usize, s: &mut String) {
    let pad = "  ".repeat(depth);
    for fb in &flat.blocks {
        if fb.level != lv {
            continue;
        }
        let ins: Vec<String> = fb
            .block
            .inputs()
            .iter()
            .map(|p| format!("<i_{0}> {0}", escape(&p.name)))
            .collect();
        let unknown = vec![None; fb.block.inputs().len()];
        let outs: Vec<String> = fb
            .block
            .outputs(&unknown)
            .unwrap_or_default()
            .iter()
            .map(|p| format!("<o_{0}> {0}", escape(&p.name)))
            .collect();
        let _ = writeln!(
            s,
            "{pad}\"{}\" [label=\"{{{{{}}}|{}\\n({})|{{{}}}}}\"];",
            escape(&fb.path),
            ins.join("|"),
            escape(fb.local),
            fb.block.typetag_name(),
            outs.join("|")
        );
    }
    for (inner, level) in flat.levels.iter().enumerate() {
        if inner == 0 || flat.parent(inner) != Some(lv) {
            continue;
        }
        let path = level.prefix.trim_end_matches('.');
        let _ = writeln!(
            s,
            "{pad}subgraph \"cluster_{}\" {{\n{pad}  label=\"{} ({})\";\n{pad}  style=rounded;",
            escape(path),
            escape(path),
            escape(&level.graph.source.file)
        );
        write_level(flat, inner, depth + 1, s);
        let _ = writeln!(s, "{pad}}}");
    }
}
