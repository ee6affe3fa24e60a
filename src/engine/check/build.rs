//! Checking a [`Graph`] and compiling it into a [`Simulation`]: the graph
//! is flattened ([`crate::engine::check::flatten`]), wires are resolved, port types
//! inferred and checked, parameters validated, algebraic loops found and the
//! schedule fixed, all before the first cycle. Every problem is collected;
//! nothing stops at the first.

use crate::engine::check::checker::{Checker, Feed, LogSpec};
use crate::engine::check::flatten::{Flat, FlatEnd};
use crate::engine::check::schedule;
use crate::engine::run::simulation::Simulation;
use crate::engine::system::block::PortProblem;
use crate::engine::system::graph::Graph;
use crate::engine::system::signal::Kind;
use crate::engine::text::error::{LoadError, Problem, ProblemKind, closest};
use std::collections::{BTreeSet, HashSet};

pub(crate) fn build(graph: &Graph) -> Result<Simulation, LoadError> {
    let flat = Flat::new(graph);
    let n = flat.blocks.len();
    let mut c = Checker {
        graph,
        types: flat.blocks.iter().map(|b| b.block.typetag_name()).collect(),
        flat,
        ins: Vec::new(),
        outs: Vec::new(),
        feeds: Vec::new(),
        problems: Vec::new(),
        broken: vec![false; n],
        fed_by_broken: Vec::new(),
    };
    check_top_level(&mut c);
    let hierarchy = std::mem::take(&mut c.flat.problems);
    c.problems.extend(hierarchy);
    check_parameters(&mut c);
    for b in 0..n {
        if c.broken[b] {
            c.ins.push(Vec::new());
            c.outs.push(Vec::new());
            continue;
        }
        let block = c.flat.blocks[b].block;
        c.ins.push(block.inputs());
        let unknown = vec![None; c.ins[b].len()];
        let outs = match block.outputs(&unknown) {
            Ok(o) => o,
            Err(p) => {
                let msg = format!("{}: input `{}`: {}", c.label(b), p.port, p.message);
                c.block_problem(ProblemKind::Wiring, b, msg);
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
    for lp in schedule::algebraic_loops(&c.ins, &c.outs, &c.feeds) {
        let problem = loop_problem(&c, &lp);
        c.problems.push(problem);
    }
    let log = resolve_log(&mut c);
    if !c.problems.is_empty() {
        return Err(LoadError {
            problems: c.problems,
        });
    }
    crate::engine::check::compile::compile(c, log)
}

/// The problem of an algebraic loop, given as the feeds `(block, input)`
/// walked around it: the loop port by port, with flat (dotted) paths.
fn loop_problem(c: &Checker<'_>, lp: &[(usize, usize)]) -> Problem {
    let mut walk = Vec::new();
    let mut state_outputs = Vec::new();
    for &(b, p) in lp {
        let Some(f) = c.feeds[b][p] else { continue };
        let from = FlatEnd {
            block: f.block,
            port: c.outs[f.block][f.port].name.clone(),
            range: f.range,
        };
        walk.push(format!(
            "{} -> {}.{}",
            c.flat.end_text(&from),
            c.name(b),
            c.ins[b][p].name
        ));
        if !c.outs[f.block][f.port].feedthrough {
            state_outputs.push(format!("`{}.{}`", c.name(f.block), from.port));
        }
    }
    let why = if state_outputs.is_empty() {
        "every output on this loop is direct feedthrough".to_string()
    } else {
        format!(
            "the loop passes the state output{} {}, but {} block also has feedthrough outputs: a block computes all its outputs at once, so then every one of its inputs is a same-cycle dependency",
            if state_outputs.len() == 1 { "" } else { "s" },
            state_outputs.join(", "),
            if state_outputs.len() == 1 {
                "its"
            } else {
                "each such"
            }
        )
    };
    let line_wire = lp.first().and_then(|&(b, p)| c.feeds[b][p]).map(|f| f.wire);
    let msg = format!("algebraic loop: {} ({why})", walk.join(", "));
    let p = match line_wire {
        Some(w) => c.flat.wire_problem(ProblemKind::AlgebraicLoop, w, msg),
        None => Problem::new(ProblemKind::AlgebraicLoop, &c.graph.source.file, msg),
    };
    p.with_help("break the loop with a `Delay` (or any block whose output is not feedthrough)")
}

fn check_top_level(c: &mut Checker<'_>) {
    let g = c.graph;
    let src = &g.source;
    for (field, v) in [("dt", g.dt), ("duration", g.duration)] {
        let Some(v) = v else {
            c.problems.push(
                src.at_line(ProblemKind::Settings, None, format!("the graph has no `{field}`"))
                    .with_help(format!(
                        "add `{field}: ...` (a file used as a subsystem may leave it out; run on its own it needs it)"
                    )),
            );
            continue;
        };
        if !(v.is_finite() && v > 0.0) {
            let line = src.field_line(field);
            c.problems.push(
                src.at_line(
                    ProblemKind::Settings,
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
    if !is_folder_name(&g.name) {
        c.problems.push(
            src.at_line(
                ProblemKind::Settings,
                src.field_line("name"),
                format!(
                    "graph name `{}` is not usable as the output folder `out/<name>`: use letters, digits, `_`, `-` and `.`, without `/` and not `.` or `..`",
                    g.name
                ),
            )
            .with_help("a graph writes only under `out/` (or the `--out` folder given)"),
        );
    }
    if let Some(b) = g.divergence_bound
        && (b.is_nan() || b <= 0.0)
    {
        c.problems.push(src.at_line(
            ProblemKind::Settings,
            src.field_line("divergence_bound"),
            format!("`divergence_bound` must be positive, got {b}"),
        ));
    }
    for level in &c.flat.levels {
        let lg = level.graph;
        if lg.blocks.is_empty() {
            c.problems.push(
                level
                    .at_line(
                        ProblemKind::Settings,
                        lg.source.field_line("blocks"),
                        "the graph has no blocks",
                    )
                    .with_help("add blocks as `blocks: {\"name\": {\"Type\": (...)}}`"),
            );
        }
        let mut seen = HashSet::with_capacity(lg.blocks.len());
        for b in &lg.blocks {
            // looked up only for a problem
            let line = || lg.source.block_line(&b.name);
            if !seen.insert(b.name.as_str()) {
                c.problems.push(level.at_line(
                    ProblemKind::Settings,
                    line(),
                    format!(
                        "duplicate block name `{}{}`: every block needs its own name",
                        level.prefix, b.name
                    ),
                ));
            }
            if b.name.is_empty() || b.name.contains(['.', '[', ']', '"']) {
                c.problems.push(level.at_line(
                    ProblemKind::Settings,
                    line(),
                    format!(
                        "block name `{}` is not usable in wires: use letters, digits and `_`",
                        b.name
                    ),
                ));
            }
        }
    }
}

/// Whether `name` is one plain folder name: no path separators, not `.`
/// or `..`, nothing that would let a graph write outside `out/`.
fn is_folder_name(name: &str) -> bool {
    !name.is_empty()
        && name != "."
        && name != ".."
        && name
            .chars()
            .all(|c| c.is_alphanumeric() || matches!(c, '_' | '-' | '.'))
}

fn check_parameters(c: &mut Checker<'_>) {
    for b in 0..c.flat.blocks.len() {
        for p in c.flat.blocks[b].block.check_parameters() {
            c.broken[b] = true;
            let msg = format!("{}: parameter `{}`: {}", c.label(b), p.param, p.message);
            let problem = c.flat.param_problem(b, &p, msg);
            c.problems.push(problem);
        }
    }
}

/// The problem of a wire naming `port`, which block `b` lacks (among its
/// inputs if `input`, else its outputs): the ports it has, and a hint.
fn no_such_port(c: &Checker<'_>, b: usize, port: &str, input: bool) -> (String, Option<String>) {
    let (what, other, own, others) = if input {
        (
            "input",
            "output",
            &c.ins[b].iter().map(|p| p.name.as_str()).collect::<Vec<_>>(),
            c.outs[b]
                .iter()
                .map(|p| p.name.as_str())
                .collect::<Vec<_>>(),
        )
    } else {
        (
            "output",
            "input",
            &c.outs[b]
                .iter()
                .map(|p| p.name.as_str())
                .collect::<Vec<_>>(),
            c.ins[b].iter().map(|p| p.name.as_str()).collect::<Vec<_>>(),
        )
    };
    let help = if others.contains(&port) {
        Some(format!(
            "`{port}` is an {other}; a wire goes from an output to an input"
        ))
    } else {
        closest(port, own.iter().copied()).map(|n| format!("did you mean `{}.{n}`?", c.name(b)))
    };
    let list = Checker::port_list(own.iter().map(|p| p.to_string()));
    (
        format!(
            "{} has no {what} `{port}`; its {what}s are: {list}",
            c.label(b)
        ),
        help,
    )
}

/// Resolves every wire; returns whether all of them resolved.
fn resolve_wires(c: &mut Checker<'_>) -> bool {
    // an unfed subsystem input is reported already; its inner inputs have
    // no type, which says nothing more
    let mut ok = c.flat.excused.is_empty();
    for wi in 0..c.flat.wires.len() {
        let w = c.flat.wires[wi].written;
        let here = format!("wire (\"{}\", \"{}\")", w.from, w.to);
        let fail = |c: &mut Checker<'_>, msg: String, help: Option<String>| {
            let mut p = c
                .flat
                .wire_problem(ProblemKind::Wiring, wi, format!("{here}: {msg}"));
            p.help = help;
            c.problems.push(p);
        };
        let (from, dests) = match &c.flat.wires[wi].ends {
            Ok((f, d)) => (f.clone(), d.clone()),
            Err(fails) => {
                for f in fails.clone() {
                    fail(c, f.message, f.help);
                }
                ok = false;
                continue;
            }
        };
        let sb = from.block;
        if c.broken[sb] || dests.iter().any(|d| c.broken[d.block]) {
            // reported as a parameter problem already
            for d in &dests {
                if !c.broken[d.block]
                    && let Some(dp) = c.ins[d.block].iter().position(|p| p.name == d.port)
                {
                    c.fed_by_broken[d.block][dp] = true;
                }
            }
            ok = false;
            continue;
        }
        let sp = c.outs[sb].iter().position(|p| p.name == from.port);
        if sp.is_none() {
            let (m, h) = no_such_port(c, sb, &from.port, false);
            fail(c, m, h);
        }
        for to in &dests {
            let db = to.block;
            let dp = c.ins[db].iter().position(|p| p.name == to.port);
            if dp.is_none() {
                let (m, h) = no_such_port(c, db, &to.port, true);
                fail(c, m, h);
            }
            let (Some(sp), Some(dp)) = (sp, dp) else {
                ok = false;
                continue;
            };
            if let Some(prev) = c.feeds[db][dp] {
                let pw = c.flat.wires[prev.wire].written;
                let pline = c.flat.wire_problem(ProblemKind::Wiring, prev.wire, "").line;
                let at = pline.map(|l| format!(" (line {l})")).unwrap_or_default();
                let input = format!("{}.{}", c.name(db), to.port);
                let shown = if input == w.to { w.to.clone() } else { input };
                fail(
                    c,
                    format!(
                        "input `{shown}` is fed twice: by `{}`{at} and by `{}`",
                        pw.from, w.from
                    ),
                    Some(
                        "an input takes exactly one wire; add the signals with a `Sum` block"
                            .into(),
                    ),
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
    }
    // after the wires: a misspelt port of a subsystem's wire is the cause
    let unfed = std::mem::take(&mut c.flat.unfed);
    c.problems.extend(unfed);
    let excused: HashSet<(usize, String)> = c.flat.excused.iter().cloned().collect();
    for b in 0..c.ins.len() {
        for p in 0..c.ins[b].len() {
            let excused = !excused.is_empty() && excused.contains(&(b, c.ins[b][p].name.clone()));
            if c.feeds[b][p].is_none() && !c.fed_by_broken[b][p] && !excused {
                let port = format!("{}.{}", c.name(b), c.ins[b][p].name);
                let local = format!("{}.{}", c.flat.blocks[b].local, c.ins[b][p].name);
                let label = c.label(b);
                let problem = c
                    .flat
                    .block_problem(
                        ProblemKind::Wiring,
                        b,
                        format!("{label}: input `{port}` is not connected"),
                    )
                    .with_help(format!("add a wire (\"<block>.<output>\", \"{local}\")"));
                c.problems.push(problem);
                ok = false;
            }
        }
    }
    ok
}

/// Propagates port types through the graph until nothing changes.
///
/// Sweeps the blocks in order, as often as a type changes, but asks only
/// the blocks whose inputs changed since they were last asked (a block's
/// output types depend on its input types alone, so asking the others would
/// change nothing): the same types as full sweeps, found in time linear in
/// the number of blocks (times log n) even when the blocks are listed
/// against the flow of the signals.
fn infer_types(c: &mut Checker<'_>) {
    let n = c.ins.len();
    // the blocks each block feeds
    let mut fed: Vec<Vec<usize>> = vec![Vec::new(); n];
    for (b, fs) in c.feeds.iter().enumerate() {
        for f in fs.iter().flatten() {
            fed[f.block].push(b);
        }
    }
    let mut dirty: BTreeSet<usize> = (0..n).filter(|&b| !c.broken[b]).collect();
    let mut next = 0;
    // the next block to ask in this sweep, else the first of the next sweep
    while let Some(b) = dirty
        .range(next..)
        .next()
        .or_else(|| dirty.iter().next())
        .copied()
    {
        dirty.remove(&b);
        next = b + 1;
        let it = c.input_types(b);
        if let Ok(outs) = c.flat.blocks[b].block.outputs(&it)
            && outs != c.outs[b]
            && outs.len() == c.outs[b].len()
        {
            c.outs[b] = outs;
            dirty.extend(fed[b].iter().filter(|&&t| !c.broken[t]));
        }
    }
}

/// `a force`, `an acceleration`, `an angle`.
fn with_article(k: Kind) -> String {
    let s = k.to_string();
    if s.starts_with(['a', 'e', 'i', 'o', 'u']) {
        format!("an {s}")
    } else {
        format!("a {s}")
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
            let w = c.flat.wires[f.wire].written;
            let here = format!("wire (\"{}\", \"{}\")", w.from, w.to);
            let from_port = format!("{}.{}", c.name(f.block), c.outs[f.block][f.port].name);
            if let Some((_, e)) = f.range
                && e > s.dim
            {
                c.problems.push(c.flat.wire_problem(
                    ProblemKind::Wiring,
                    f.wire,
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
                c.problems.push(c.flat.wire_problem(
                    ProblemKind::Wiring,
                    f.wire,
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
                c.problems.push(
                    c.flat
                        .wire_problem(
                            ProblemKind::Wiring,
                            f.wire,
                            format!(
                                "{here}: kind mismatch: `{}` is {} signal but `{}` takes {} signal",
                                w.from,
                                with_article(got.kind),
                                w.to,
                                with_article(k)
                            ),
                        )
                        .with_help(if c.types[f.block] == "Gain" {
                            // the case: a gain meant as a stiffness
                            format!(
                                "where the factor of `{}` makes the {} signal {}, state the kind there: `kind: {k:?}` in its parameters (`{{\"Gain\": (k: ..., kind: {k:?})}}`)",
                                c.name(f.block),
                                got.kind,
                                with_article(k)
                            )
                        } else {
                            format!(
                                "where a factor makes the {} signal {}, state the kind: a `Gain` with `kind: {k:?}` between them (`{{\"Gain\": (k: 1.0, kind: {k:?})}}`)",
                                got.kind,
                                with_article(k)
                            )
                        }),
                );
            }
        }
    }
    // blocks' own checks of their input types, and outputs left unknown
    for b in 0..c.ins.len() {
        if c.broken[b] {
            continue;
        }
        let it = c.input_types(b);
        match c.flat.blocks[b].block.outputs(&it) {
            Err(PortProblem { port, message }) => {
                let msg = format!("{}: input `{}.{port}`: {message}", c.label(b), c.name(b));
                c.block_problem(ProblemKind::Wiring, b, msg);
            }
            Ok(outs) if wiring_ok => {
                for o in outs.iter().filter(|o| o.signal.is_none()) {
                    let msg = format!(
                        "{}: cannot infer the type of output `{}.{}`: it depends on inputs whose type is unknown (a loop of generic blocks?)",
                        c.label(b),
                        c.name(b),
                        o.name
                    );
                    c.block_problem(ProblemKind::Wiring, b, msg);
                }
            }
            Ok(_) => {}
        }
    }
}

fn resolve_log(c: &mut Checker<'_>) -> LogSpec {
    let mut spec = Vec::new();
    let Some(list) = c.flat.log.as_ref() else {
        for b in 0..c.outs.len() {
            for p in 0..c.outs[b].len() {
                spec.push((b, p, None));
            }
        }
        return spec;
    };
    let src = &c.graph.source;
    let mut problems = Vec::new();
    for entry in list {
        let s = entry.written;
        // looked up only for a problem
        let line = || src.log_line(s);
        let e = match &entry.end {
            Ok(e) => e,
            Err(fail) => {
                // an unknown block reads better short here than with the list
                let text = match &fail.unknown_block {
                    Some(name) => format!("log: unknown block `{name}` in `{s}`"),
                    None => format!("log: {}", fail.message),
                };
                let mut p = src.at_line(ProblemKind::Section, line(), text);
                p.help = fail.help.clone();
                problems.push(p);
                continue;
            }
        };
        let b = e.block;
        if c.broken[b] {
            continue;
        }
        let Some(p) = c.outs[b].iter().position(|o| o.name == e.port) else {
            let outs = Checker::port_list(c.outs[b].iter().map(|p| p.name.clone()));
            problems.push(src.at_line(
                ProblemKind::Section,
                line(),
                format!(
                    "log: {} has no output `{}`; its outputs are: {outs}",
                    c.label(b),
                    e.port
                ),
            ));
            continue;
        };
        if let (Some((_, end)), Some(sig)) = (e.range, c.outs[b][p].signal)
            && end > sig.dim
        {
            problems.push(src.at_line(
                ProblemKind::Section,
                line(),
                format!(
                    "log: `{s}` selects beyond the {} of the signal",
                    crate::engine::text::error::count(sig.dim, "component")
                ),
            ));
            continue;
        }
        spec.push((b, p, e.range));
    }
    c.problems.extend(problems);
    spec
}
