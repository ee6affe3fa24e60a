//! Graphviz export: blocks as records whose fields are their ports, wires
//! as edges between ports.

use super::graph::Graph;

fn escape(s: &str) -> String {
    s.replace('\\', "\\\\")
        .replace('"', "\\\"")
        .replace(['{', '}', '|', '<', '>'], "_")
}

impl Graph {
    /// The graph in Graphviz DOT syntax (`dot -Tsvg`). Feedthrough outputs
    /// are drawn solid, state outputs (delays, plants) dashed.
    pub fn to_dot(&self) -> String {
        let mut s = format!(
            "digraph \"{}\" {{\n  rankdir=LR;\n  node [shape=record, fontname=\"Helvetica\"];\n",
            escape(&self.name)
        );
        for nb in &self.blocks {
            let ins: Vec<String> = nb
                .block
                .inputs()
                .iter()
                .map(|p| format!("<i_{0}> {0}", escape(&p.name)))
                .collect();
            let unknown = vec![None; nb.block.inputs().len()];
            let outs: Vec<String> = nb
                .block
                .outputs(&unknown)
                .unwrap_or_default()
                .iter()
                .map(|p| format!("<o_{0}> {0}", escape(&p.name)))
                .collect();
            s.push_str(&format!(
                "  \"{}\" [label=\"{{{{{}}}|{}\\n({})|{{{}}}}}\"];\n",
                escape(&nb.name),
                ins.join("|"),
                escape(&nb.name),
                nb.block.typetag_name(),
                outs.join("|")
            ));
        }
        for w in &self.wires {
            let (Ok(f), Ok(t)) = (
                super::endpoint::parse(&w.from),
                super::endpoint::parse(&w.to),
            ) else {
                continue;
            };
            let feedthrough = self
                .block(f.block)
                .and_then(|b| {
                    let unknown = vec![None; b.inputs().len()];
                    b.outputs(&unknown).ok()
                })
                .and_then(|o| o.into_iter().find(|p| p.name == f.port))
                .is_none_or(|p| p.feedthrough);
            let label = f
                .range
                .map(|(a, b)| {
                    if b == a + 1 {
                        format!(" [label=\"[{a}]\"")
                    } else {
                        format!(" [label=\"[{a}..{b}]\"")
                    }
                })
                .unwrap_or_else(|| " [".to_string());
            let style = if feedthrough { "" } else { ", style=dashed" };
            let label = if label == " [" {
                format!(" [arrowhead=normal{style}]")
            } else {
                format!("{label}{style}]")
            };
            s.push_str(&format!(
                "  \"{}\":o_{}:e -> \"{}\":i_{}:w{};\n",
                escape(f.block),
                escape(f.port),
                escape(t.block),
                escape(t.port),
                label
            ));
        }
        s.push_str("}\n");
        s
    }
}
