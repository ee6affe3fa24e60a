//! Graphviz export: blocks as records whose fields are their ports, wires
//! as edges between ports labelled with the type they carry, subsystems as
//! nested clusters, and a legend.
//!
//! Layout, top to bottom (inputs on top of a block, outputs below): a wire
//! into a block whose outputs are all state (a plant, a delay) is where a
//! loop closes: it is drawn dark red and does not constrain the ranking
//! (`constraint=false`), so the plant sits at the top, the controller's
//! path reads downwards, and loops close back up at the side without
//! dragging blocks across the picture. Wires from state outputs are dashed.

use crate::engine::check::flatten::{Flat, FlatBlock};
use crate::engine::system::graph::Graph;
use crate::engine::system::port::OutputPort;
use crate::engine::system::signal::Signal;
use std::fmt::Write as _;

fn escape(s: &str) -> String {
    s.replace('\\', "\\\\")
        .replace('"', "\\\"")
        .replace(['{', '}', '|', '<', '>'], "_")
}

/// The block's output ports with the types it knows without its inputs.
fn outputs(fb: &FlatBlock<'_>) -> Vec<OutputPort> {
    let unknown = vec![None; fb.block.inputs().len()];
    fb.block.outputs(&unknown).unwrap_or_default()
}

/// The colour of wires from state outputs (dashed).
const STATE: &str = "#3465a4";

/// The colour of wires into an input that is no same-cycle dependency (a
/// plant's, a delay's, an update-only input; drawn back: the loop closes
/// there).
const BACK: &str = "#a40000";

/// The legend: what solid, dashed and dark red edges and the edge labels
/// mean (one table node).
const LEGEND: &str = r##"  "legend" [shape=plaintext, fontname="Helvetica", fontsize=9, label=<
    <table border="1" cellborder="0" cellspacing="0" cellpadding="2" color="gray60">
      <tr><td colspan="2"><b>legend</b></td></tr>
      <tr><td align="left">&#8212;&#8212;&#8212;</td><td align="left">feedthrough output: read in the same cycle</td></tr>
      <tr><td align="left"><font color="#3465a4">- - - -</font></td><td align="left"><font color="#3465a4">state output (sources, plants, delays): its value since the last update</font></td></tr>
      <tr><td align="left"><font color="#a40000">&#8212;&#8212;&#8212;</font></td><td align="left"><font color="#a40000">into a plant or delay, read by its update: the loop closes (label port: kind[n])</font></td></tr>
      <tr><td align="left">kind[n]</td><td align="left">the signal on the wire; [i]: components i of the output</td></tr>
    </table>>];
"##;

impl Graph {
    /// The graph in Graphviz DOT syntax (`dot -Tpng`). Blocks are records
    /// (inputs on top, name and type, outputs below); each wire is labelled
    /// with the kind and dimension it carries (resolved by building the
    /// graph; without them when the graph does not build) and the
    /// components it selects. Feedthrough outputs are drawn solid, state
    /// outputs dashed; wires into a block whose outputs are all state (a
    /// plant, a delay: where loops close) dark red, without constraining the
    /// layout. Subsystems are clusters holding
    /// their blocks, named by their dotted paths. A legend explains the
    /// edges.
    pub fn to_dot(&self) -> String {
        let flat = Flat::new(self);
        let sim = self.build().ok();
        let mut s = format!(
            "digraph \"{}\" {{\n  rankdir=TB;\n  newrank=true;\n  fontname=\"Helvetica\";\n  nodesep=0.25;\n  ranksep=0.45;\n  \
             node [shape=record, fontname=\"Helvetica\", fontsize=11];\n  \
             edge [fontname=\"Helvetica\", fontsize=9, arrowsize=0.7];\n",
            escape(&self.name)
        );
        write_level(&flat, 0, 1, &mut s);
        for w in &flat.wires {
            let Ok((from, dests)) = &w.ends else {
                continue;
            };
            let fb = &flat.blocks[from.block];
            let outs = outputs(fb);
            let index = outs.iter().position(|p| p.name == from.port);
            let feedthrough = index.is_none_or(|i| outs[i].feedthrough);
            let whole: Option<Signal> = index.and_then(|i| {
                sim.as_ref()
                    .and_then(|sim| sim.output_type(from.block, i))
                    .or(outs[i].signal)
            });
            let carried = match (whole, from.range) {
                (Some(s), Some((a, b))) if b <= s.dim => Some(Signal::new(b - a, s.kind)),
                (s, None) => s,
                _ => None,
            };
            let selection = match from.range {
                Some((a, b)) if b == a + 1 => format!("[{a}]"),
                Some((a, b)) => format!("[{a}..{b}]"),
                None => String::new(),
            };
            let ty = carried.map_or("?".to_string(), |s| s.to_string());
            let style = if feedthrough {
                String::new()
            } else {
                format!(", style=dashed, color=\"{STATE}\", fontcolor=\"{STATE}\"")
            };
            let from_path = escape(&fb.path);
            let from_port = escape(&from.port);
            for to in dests {
                let tb = &flat.blocks[to.block];
                // into an input that is no same-cycle dependency (of a
                // plant, a delay, an update-only input): the loop closes
                // here. Drawn from the side of the whole block (an output
                // field's side is inside the record), named by its port,
                // and left out of the ranking
                let touts = outputs(tb);
                let back = match tb.block.inputs().iter().find(|i| i.name == to.port) {
                    Some(i) => !i.is_direct(&touts),
                    None => !touts.iter().any(|p| p.feedthrough),
                };
                let (tail, label, extra) = if back {
                    (
                        format!("\"{from_path}\":e"),
                        format!("{from_port}{selection}: {ty}"),
                        format!(", color=\"{BACK}\", fontcolor=\"{BACK}\", constraint=false"),
                    )
                } else {
                    let sep = if selection.is_empty() { "" } else { ": " };
                    (
                        format!("\"{from_path}\":o_{from_port}:s"),
                        format!("{selection}{sep}{ty}"),
                        String::new(),
                    )
                };
                let head = if back { "e" } else { "n" };
                let _ = writeln!(
                    s,
                    "  {tail} -> \"{}\":i_{}:{head} [label=\"{label}\"{style}{extra}];",
                    escape(&tb.path),
                    escape(&to.port),
                );
            }
        }
        s.push_str(LEGEND);
        s.push_str("}\n");
        s
    }
}

/// A record field group `{<p_a> a|<p_b> b}`, or `None` without ports.
fn ports<'a>(prefix: &str, names: impl Iterator<Item = &'a str>) -> Option<String> {
    let fields: Vec<String> = names
        .map(|n| format!("<{prefix}_{0}> {0}", escape(n)))
        .collect();
    (!fields.is_empty()).then(|| format!("{{{}}}", fields.join("|")))
}

/// Writes the blocks of level `lv` and, as clusters, its subsystems.
fn write_level(flat: &Flat<'_>, lv: usize, depth: usize, s: &mut String) {
    let pad = "  ".repeat(depth);
    for fb in &flat.blocks {
        if fb.level != lv {
            continue;
        }
        let inputs = fb.block.inputs();
        let outs = outputs(fb);
        let mut fields = Vec::new();
        fields.extend(ports("i", inputs.iter().map(|p| p.name.as_str())));
        fields.push(format!(
            "{}\\n({})",
            escape(fb.local),
            fb.block.typetag_name()
        ));
        fields.extend(ports("o", outs.iter().map(|p| p.name.as_str())));
        let _ = writeln!(
            s,
            "{pad}\"{}\" [label=\"{{{}}}\"];",
            escape(&fb.path),
            fields.join("|")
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
