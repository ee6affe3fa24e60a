//! Checking a [`Graph`] and compiling it into a [`Simulation`]: wires are
//! resolved, port types inferred and checked, parameters validated,
//! algebraic loops found and the schedule fixed, all before the first cycle.
//! Every problem is collected; nothing stops at the first.

use super::block::{PortProblem, Setup};
use super::endpoint;
use super::error::{LoadError, Problem, closest};
use super::graph::Graph;
use super::port::{InputPort, OutputPort};
use super::schedule;
use super::signal::Signal;
use super::simulation::{BlockIo, Parts, Simulation};
use super::source::Source;

/// A resolved wire feeding one input.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Feed {
    pub wire: usize,
    pub block: usize,
    pub port: usize,
    pub range: Option<(usize, usize)>,
}

/// What is known about the graph while it is checked.
struct Checker<'g> {
    graph: &'g Graph,
    src: &'g Source,
    types: Vec<&'static str>,
    ins: Vec<Vec<InputPort>>,
    outs: Vec<Vec<OutputPort>>,
    feeds: Vec<Vec<Option<Feed>>>,
    problems: Vec<Problem>,
    /// Blocks with invalid parameters: their ports are not asked for (a
    /// `Mux` of 10^12 inputs must not allocate them) and wires to them are
    /// not checked.
    broken: Vec<bool>,
    /// Inputs fed by a wire from a broken block: connected, type unknown.
    fed_by_broken: Vec<Vec<bool>>,
}

impl Checker<'_> {
    fn label(&self, b: usize) -> String {
        format!("block `{}` ({})", self.graph.blocks[b].name, self.types[b])
    }

    fn name(&self, b: usize) -> &str {
        &self.graph.blocks[b].name
    }

    fn block_problem(&mut self, b: usize, message: String) {
        let line = self.src.block_line(self.name(b));
        self.problems.push(self.src.at_line(line, message));
    }

    fn find_block(&self, name: &str) -> Option<usize> {
        self.graph.blocks.iter().position(|b| b.name == name)
    }

    fn port_list(ports: impl Iterator<Item = String>) -> String {
        let v: Vec<String> = ports.collect();
        if v.is_empty() {
            "none".to_string()
        } else {
            v.join(", ")
        }
    }

    fn input_type(&self, b: usize, p: usize) -> Option<Signal> {
        let f = self.feeds[b][p]?;
        let s = self.outs[f.block].get(f.port)?.signal?;
        match f.range {
            None => Some(s),
            Some((a, e)) if e <= s.dim => Some(Signal::new(e - a, s.kind)),
            Some(_) => None,
        }
    }

    fn input_types(&self, b: usize) -> Vec<Option<Signal>> {
        (0..self.ins[b].len())
            .map(|p| self.input_type(b, p))
            .collect()
    }
}

pub(crate) fn build(graph: &Graph) -> Result<Simulation, LoadError> {
    let src = &graph.source;
    let mut c = Checker {
        graph,
        src,
        types: graph
            .blocks
            .iter()
            .map(|b| b.block.typetag_name())
            .collect(),
        ins: Vec::new(),
        outs: Vec::new(),
        feeds: Vec::new(),
        problems: Vec::new(),
        broken: vec![false; graph.blocks.len()],
        fed_by_broken: Vec::new(),
    };
    check_top_level(&mut c);
    check_parameters(&mut c);
    for b in 0..graph.blocks.len() {
        if c.broken[b] {
            c.ins.push(Vec::new());
            c.outs.push(Vec::new());
            continue;
        }
        c.ins.push(graph.blocks[b].block.inputs());
        let unknown = vec![None; c.ins[b].len()];
        let outs = match graph.blocks[b].block.outputs(&unknown) {
            Ok(o) => o,
            Err(p) => {
                let msg = format!("{}: input `{}`: {}", c.label(b), p.port, p.message);
                c.block_problem(b, msg);
                Vec::new()
            }
        };
        c.outs.push(outs);
    }
    c.feeds = c.ins.iter().map(|i| vec![None; i.len()]).collect();
    c.fed_by_broken = c.ins.iter().map(|i| vec![false; i.len()]).collect();
    let wiring_ok = resolve_wires(&mut c);
    infer_types(&mut c);
    check_types(&mut c, wiring_ok);
    let loops = schedule::algebraic_loops(graph, &c.outs, &c.feeds);
    for lp in loops {
        let first = lp.first().map(|e| (e.0.clone(), e.1.clone()));
        let walk: Vec<String> = lp.iter().map(|(a, b)| format!("{a} -> {b}")).collect();
        let line = first.and_then(|(a, b)| src.wire_line(&a, &b));
        c.problems.push(
            src.at_line(
                line,
                format!(
                    "algebraic loop: {} (every output on this loop is direct feedthrough)",
                    walk.join(", ")
                ),
            )
            .with_help(
                "break the loop with a `Delay` (or any block whose output is not feedthrough)",
            ),
        );
    }
    let log = resolve_log(&mut c);
    if !c.problems.is_empty() {
        return Err(LoadError {
            problems: c.problems,
        });
    }
    compile(c, log)
}

fn check_top_level(c: &mut Checker<'_>) {
    let g = c.graph;
    for (field, v) in [("dt", g.dt), ("duration", g.duration)] {
        if !(v.is_finite() && v > 0.0) {
            let line = c.src.field_line(field);
            c.problems.push(
                c.src
                    .at_line(
                        line,
                        format!("`{field}` must be a positive, finite number of seconds, got {v}"),
                    )
                    .with_help(if field == "dt" {
                        "the paper's cycle time is `dt: 0.001`"
                    } else {
                        "for example `duration: 10.0`"
                    }),
            );
        }
    }
    if let Some(b) = g.divergence_bound
        && (b.is_nan() || b <= 0.0)
    {
        c.problems.push(c.src.at_line(
            c.src.field_line("divergence_bound"),
            format!("`divergence_bound` must be positive, got {b}"),
        ));
    }
    if g.blocks.is_empty() {
        c.problems.push(
            c.src
                .at_line(c.src.field_line("blocks"), "the graph has no blocks")
                .with_help("add blocks as `blocks: {\"name\": {\"Type\": (...)}}`"),
        );
    }
    for (i, b) in g.blocks.iter().enumerate() {
        if g.blocks[..i].iter().any(|o| o.name == b.name) {
            c.problems.push(c.src.at_line(
                c.src.block_line(&b.name),
                format!(
                    "duplicate block name `{}`: every block needs its own name",
                    b.name
                ),
            ));
        }
        if b.name.is_empty() || b.name.contains(['.', '[', ']', '"']) {
            c.problems.push(c.src.at_line(
                c.src.block_line(&b.name),
                format!(
                    "block name `{}` is not usable in wires: use letters, digits and `_`",
                    b.name
                ),
            ));
        }
    }
}

fn check_parameters(c: &mut Checker<'_>) {
    for (b, nb) in c.graph.blocks.iter().enumerate() {
        for p in nb.block.check_parameters() {
            c.broken[b] = true;
            let line = c.src.param_line(&nb.name, &p.param);
            let msg = format!("{}: parameter `{}`: {}", c.label(b), p.param, p.message);
            c.problems.push(c.src.at_line(line, msg));
        }
    }
}

/// Resolves every wire; returns whether all of them resolved.
fn resolve_wires(c: &mut Checker<'_>) -> bool {
    let mut ok = true;
    for (wi, w) in c.graph.wires.iter().enumerate() {
        let line = c.src.wire_line(&w.from, &w.to);
        let here = format!("wire (\"{}\", \"{}\")", w.from, w.to);
        let fail = |c: &mut Checker<'_>, msg: String, help: Option<String>| {
            let mut p = c.src.at_line(line, format!("{here}: {msg}"));
            p.help = help;
            c.problems.push(p);
        };
        let (from, to) = match (endpoint::parse(&w.from), endpoint::parse(&w.to)) {
            (Ok(f), Ok(t)) => (f, t),
            (f, t) => {
                for e in [f.err(), t.err()].into_iter().flatten() {
                    fail(c, e, None);
                }
                ok = false;
                continue;
            }
        };
        if to.range.is_some() {
            fail(
                c,
                format!(
                    "the destination `{}` selects components; a wire feeds a whole input",
                    w.to
                ),
                Some("select on the source side: (\"a.y[0]\", \"b.u\")".into()),
            );
            ok = false;
            continue;
        }
        let mut ends = [None, None];
        for (side, e) in [from.clone(), to.clone()].into_iter().enumerate() {
            match c.find_block(e.block) {
                Some(b) => ends[side] = Some(b),
                None => {
                    let names = c.graph.blocks.iter().map(|b| b.name.as_str());
                    let help = closest(e.block, names).map(|n| format!("did you mean `{n}`?"));
                    let all = Checker::port_list(c.graph.blocks.iter().map(|b| b.name.clone()));
                    fail(
                        c,
                        format!("unknown block `{}` (the blocks are: {all})", e.block),
                        help,
                    );
                }
            }
        }
        let (Some(sb), Some(db)) = (ends[0], ends[1]) else {
            ok = false;
            continue;
        };
        if c.broken[sb] || c.broken[db] {
            // reported as a parameter problem already
            if !c.broken[db]
                && let Some(dp) = c.ins[db].iter().position(|p| p.name == to.port)
            {
                c.fed_by_broken[db][dp] = true;
            }
            ok = false;
            continue;
        }
        let sp = c.outs[sb].iter().position(|p| p.name == from.port);
        if sp.is_none() {
            let outs = Checker::port_list(c.outs[sb].iter().map(|p| p.name.clone()));
            let is_input = c.ins[sb].iter().any(|p| p.name == from.port);
            let help = if is_input {
                Some(format!(
                    "`{}` is an input; a wire goes from an output to an input",
                    from.port
                ))
            } else {
                closest(from.port, c.outs[sb].iter().map(|p| p.name.as_str()))
                    .map(|n| format!("did you mean `{}.{n}`?", from.block))
            };
            let label = c.label(sb);
            fail(
                c,
                format!(
                    "{label} has no output `{}`; its outputs are: {outs}",
                    from.port
                ),
                help,
            );
        }
        let dp = c.ins[db].iter().position(|p| p.name == to.port);
        if dp.is_none() {
            let ins = Checker::port_list(c.ins[db].iter().map(|p| p.name.clone()));
            let is_output = c.outs[db].iter().any(|p| p.name == to.port);
            let help = if is_output {
                Some(format!(
                    "`{}` is an output; a wire goes from an output to an input",
                    to.port
                ))
            } else {
                closest(to.port, c.ins[db].iter().map(|p| p.name.as_str()))
                    .map(|n| format!("did you mean `{}.{n}`?", to.block))
            };
            let label = c.label(db);
            fail(
                c,
                format!("{label} has no input `{}`; its inputs are: {ins}", to.port),
                help,
            );
        }
        let (Some(sp), Some(dp)) = (sp, dp) else {
            ok = false;
            continue;
        };
        if let Some(prev) = c.feeds[db][dp] {
            let pw = &c.graph.wires[prev.wire];
            let pline = c.src.wire_line(&pw.from, &pw.to);
            let at = pline.map(|l| format!(" (line {l})")).unwrap_or_default();
            fail(
                c,
                format!(
                    "input `{}` is fed twice: by `{}`{at} and by `{}`",
                    w.to, pw.from, w.from
                ),
                Some("an input takes exactly one wire; add the signals with a `Sum` block".into()),
            );
            ok = false;
            continue;
        }
        c.feeds[db][dp] = Some(Feed {
            wire: wi,
            block: sb,
            port: sp,
            range: from.range,
        });
    }
    for b in 0..c.ins.len() {
        for p in 0..c.ins[b].len() {
            if c.feeds[b][p].is_none() && !c.fed_by_broken[b][p] {
                let port = format!("{}.{}", c.name(b), c.ins[b][p].name);
                let label = c.label(b);
                let line = c.src.block_line(c.name(b));
                c.problems.push(
                    c.src
                        .at_line(line, format!("{label}: input `{port}` is not connected"))
                        .with_help(format!("add a wire (\"<block>.<output>\", \"{port}\")")),
                );
                ok = false;
            }
        }
    }
    ok
}

/// Propagates port types through the graph until nothing changes.
fn infer_types(c: &mut Checker<'_>) {
    loop {
        let mut changed = false;
        for b in 0..c.ins.len() {
            if c.broken[b] {
                continue;
            }
            let it = c.input_types(b);
            if let Ok(outs) = c.graph.blocks[b].block.outputs(&it)
                && outs != c.outs[b]
                && outs.len() == c.outs[b].len()
            {
                c.outs[b] = outs;
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
}

fn check_types(c: &mut Checker<'_>, wiring_ok: bool) {
    // wires: selections in range, dimensions and kinds as declared
    for b in 0..c.ins.len() {
        for p in 0..c.ins[b].len() {
            let Some(f) = c.feeds[b][p] else { continue };
            let Some(s) = c.outs[f.block][f.port].signal else {
                continue;
            };
            let w = &c.graph.wires[f.wire];
            let line = c.src.wire_line(&w.from, &w.to);
            let here = format!("wire (\"{}\", \"{}\")", w.from, w.to);
            let from_port = format!("{}.{}", c.name(f.block), c.outs[f.block][f.port].name);
            if let Some((_, e)) = f.range
                && e > s.dim
            {
                c.problems.push(c.src.at_line(
                    line,
                    format!(
                        "{here}: `{}` selects component {} but `{from_port}` has only {} (components count from 0)",
                        w.from,
                        e - 1,
                        s.dim
                    ),
                ));
                continue;
            }
            let Some(got) = c.input_type(b, p) else {
                continue;
            };
            let decl = &c.ins[b][p];
            if let Some(d) = decl.dim
                && d != got.dim
            {
                c.problems.push(c.src.at_line(
                    line,
                    format!(
                        "{here}: dimension mismatch: `{}` has {} component{} but `{}` takes {d}",
                        w.from,
                        got.dim,
                        if got.dim == 1 { "" } else { "s" },
                        w.to
                    ),
                ));
            }
            if let Some(k) = decl.kind
                && k != got.kind
            {
                c.problems.push(c.src.at_line(
                    line,
                    format!(
                        "{here}: kind mismatch: `{}` is a {} signal but `{}` takes a {k} signal",
                        w.from, got.kind, w.to
                    ),
                ));
            }
        }
    }
    // blocks' own checks of their input types, and outputs left unknown
    for b in 0..c.ins.len() {
        if c.broken[b] {
            continue;
        }
        let it = c.input_types(b);
        match c.graph.blocks[b].block.outputs(&it) {
            Err(PortProblem { port, message }) => {
                let msg = format!("{}: input `{}.{port}`: {message}", c.label(b), c.name(b));
                c.block_problem(b, msg);
            }
            Ok(outs) if wiring_ok => {
                for o in outs.iter().filter(|o| o.signal.is_none()) {
                    let msg = format!(
                        "{}: cannot infer the type of output `{}.{}`: it depends on inputs whose type is unknown (a loop of generic blocks?)",
                        c.label(b),
                        c.name(b),
                        o.name
                    );
                    c.block_problem(b, msg);
                }
            }
            Ok(_) => {}
        }
    }
}

/// The recorded signals: `(block, port, range)`.
type LogSpec = Vec<(usize, usize, Option<(usize, usize)>)>;

fn resolve_log(c: &mut Checker<'_>) -> LogSpec {
    let mut spec = Vec::new();
    match &c.graph.log {
        None => {
            for b in 0..c.outs.len() {
                for p in 0..c.outs[b].len() {
                    spec.push((b, p, None));
                }
            }
        }
        Some(list) => {
            for s in list {
                let line = c.src.log_line(s);
                let e = match endpoint::parse(s) {
                    Ok(e) => e,
                    Err(m) => {
                        c.problems.push(c.src.at_line(line, format!("log: {m}")));
                        continue;
                    }
                };
                if c.find_block(e.block).is_some_and(|b| c.broken[b]) {
                    continue;
                }
                let Some(b) = c.find_block(e.block) else {
                    let help = closest(e.block, c.graph.blocks.iter().map(|b| b.name.as_str()))
                        .map(|n| format!("did you mean `{n}`?"));
                    let mut p = c
                        .src
                        .at_line(line, format!("log: unknown block `{}` in `{s}`", e.block));
                    p.help = help;
                    c.problems.push(p);
                    continue;
                };
                let Some(p) = c.outs[b].iter().position(|o| o.name == e.port) else {
                    let outs = Checker::port_list(c.outs[b].iter().map(|p| p.name.clone()));
                    let label = c.label(b);
                    c.problems.push(c.src.at_line(
                        line,
                        format!(
                            "log: {label} has no output `{}`; its outputs are: {outs}",
                            e.port
                        ),
                    ));
                    continue;
                };
                if let (Some((_, end)), Some(sig)) = (e.range, c.outs[b][p].signal)
                    && end > sig.dim
                {
                    c.problems.push(c.src.at_line(
                        line,
                        format!(
                            "log: `{s}` selects beyond the {} components of the signal",
                            sig.dim
                        ),
                    ));
                    continue;
                }
                spec.push((b, p, e.range));
            }
        }
    }
    spec
}

fn compile(c: Checker<'_>, log: LogSpec) -> Result<Simulation, LoadError> {
    let g = c.graph;
    let n = g.blocks.len();
    // output buffer layout: each block's outputs contiguous
    let mut offset = 0;
    let mut out_start = Vec::with_capacity(n);
    let mut out_ranges: Vec<Vec<(usize, usize)>> = Vec::with_capacity(n);
    for outs in &c.outs {
        out_start.push(offset);
        let mut rel = 0;
        let mut r = Vec::with_capacity(outs.len());
        for o in outs {
            let d = o.signal.map_or(0, |s| s.dim);
            r.push((rel, rel + d));
            rel += d;
        }
        offset += rel;
        out_ranges.push(r);
    }
    let mut problems = Vec::new();
    let mut io = Vec::with_capacity(n);
    let mut blocks: Vec<_> = g.blocks.iter().map(|b| b.block.clone()).collect();
    for b in 0..n {
        let types: Vec<Signal> = c.input_types(b).into_iter().flatten().collect();
        let mut in_ranges = Vec::new();
        for p in 0..c.ins[b].len() {
            let Some(f) = c.feeds[b][p] else { continue };
            let (a, e) = out_ranges[f.block][f.port];
            let (a, e) = match f.range {
                Some((ra, re)) => (a + ra, a + re),
                None => (a, e),
            };
            let at = out_start[f.block];
            in_ranges.push((at + a, at + e));
        }
        let setup = Setup {
            dt: g.dt,
            inputs: &types,
        };
        if let Err(m) = blocks[b].prepare(&setup) {
            let line = c.src.block_line(&g.blocks[b].name);
            problems.push(c.src.at_line(line, format!("{}: {m}", c.label(b))));
        }
        let end = out_start[b] + out_ranges[b].last().map_or(0, |r| r.1);
        io.push(BlockIo::new(
            in_ranges,
            (out_start[b], end),
            out_ranges[b].clone(),
        ));
    }
    if !problems.is_empty() {
        return Err(LoadError { problems });
    }
    let order = schedule::order(n, &c.outs, &c.feeds);
    let mut columns = Vec::new();
    let mut recorded = Vec::new();
    for (b, p, range) in log {
        let (a, e) = out_ranges[b][p];
        let (a, e) = range.map_or((a, e), |(ra, re)| (a + ra, a + re));
        let base = range.map_or(0, |r| r.0);
        for i in 0..(e - a) {
            columns.push(format!(
                "{}.{}[{}]",
                g.blocks[b].name,
                c.outs[b][p].name,
                base + i
            ));
        }
        let (a, e) = (out_start[b] + a, out_start[b] + e);
        // one copy for neighbouring ranges (recording everything is one)
        match recorded.last_mut() {
            Some((_, end)) if *end == a => *end = e,
            _ => recorded.push((a, e)),
        }
    }
    let names = g.blocks.iter().map(|b| b.name.clone()).collect();
    let ports = c
        .outs
        .iter()
        .map(|o| o.iter().map(|p| p.name.clone()).collect())
        .collect();
    Ok(Simulation::new(Parts {
        name: g.name.clone(),
        dt: g.dt,
        cycles: g.cycles(),
        blocks,
        names,
        types: c.types,
        ports,
        io,
        order,
        signal_len: offset,
        columns,
        recorded,
        divergence_bound: g.divergence_bound,
    }))
}
