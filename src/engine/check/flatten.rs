//! Flattening a [`Graph`] with subsystems into one list of blocks and
//! wires, the form the checker and the schedule work on. Every inner block
//! is named by its dotted path (`controller.deformation`); wires to and from
//! interface ports become wires between the inner blocks; rates multiply
//! down the hierarchy. Names are resolved here; ports, types and loops are
//! checked on the flat form, so a graph with subsystems obeys exactly the
//! rules of the same graph written flat.

use crate::engine::system::block::{Block, ParamProblem};
use crate::engine::system::endpoint::{self, Endpoint, EndpointError};
use crate::engine::system::graph::{Graph, Node, Rate, Wire};
use crate::engine::text::error::{Problem, ProblemKind, closest};
use crate::engine::text::source::Source;
use std::collections::{HashMap, HashSet};

/// One level of the hierarchy: the top graph or one subsystem instance.
pub(crate) struct Level<'g> {
    /// The graph of this level.
    pub graph: &'g Graph,
    /// The dotted path of the level followed by a dot (`""` at the top).
    pub prefix: String,
    /// Where the level's file is included, outermost first.
    pub included_from: Vec<String>,
    /// Per entry of `graph.blocks`: its flat block, or its level.
    members: Vec<Member>,
    /// The entry of `graph.blocks` with each name (the first, if a name is
    /// repeated): names are looked up in constant time, not by a scan.
    index: HashMap<&'g str, usize>,
    /// The graph's endpoints, each parsed once.
    ends: Ends<'g>,
}

/// An endpoint as parsed from its text.
type Parsed<'g> = Result<Endpoint<'g>, EndpointError>;

/// The endpoints a graph writes, parsed once, in the order of the graph's
/// lists: its wires' ends and its interface's targets.
struct Ends<'g> {
    /// Per wire: its source and its destination.
    wires: Vec<(Parsed<'g>, Parsed<'g>)>,
    /// Per interface input: the inner inputs it feeds.
    inputs: Vec<Vec<Parsed<'g>>>,
    /// Per interface output: the inner output it is.
    outputs: Vec<Parsed<'g>>,
}

impl<'g> Ends<'g> {
    fn of(graph: &'g Graph) -> Self {
        Ends {
            wires: graph
                .wires
                .iter()
                .map(|w| (endpoint::parse(&w.from), endpoint::parse(&w.to)))
                .collect(),
            inputs: graph
                .inputs
                .iter()
                .map(|(_, ts)| ts.iter().map(|t| endpoint::parse(t)).collect())
                .collect(),
            outputs: graph
                .outputs
                .iter()
                .map(|(_, t)| endpoint::parse(t))
                .collect(),
        }
    }
}

/// A problem of an endpoint's text.
fn bad_end(e: &EndpointError) -> Fail {
    Fail::new(e.to_string(), None)
}

#[derive(Clone, Copy)]
enum Member {
    Block(usize),
    Level(usize),
}

impl Level<'_> {
    /// The source of the level's file.
    pub fn src(&self) -> &Source {
        &self.graph.source
    }

    /// A problem at `line` of this level's file, with the include chain.
    pub fn at_line(&self, kind: ProblemKind, line: Option<usize>, m: impl Into<String>) -> Problem {
        let mut p = self.src().at_line(kind, line, m);
        p.included_from = self.included_from.clone();
        p
    }

    fn member(&self, name: &str) -> Option<Member> {
        let i = *self.index.get(name)?;
        Some(self.members[i])
    }

    fn names(&self) -> impl Iterator<Item = &str> {
        self.graph.blocks.iter().map(|b| b.name.as_str())
    }
}

/// A block of the flat graph.
pub(crate) struct FlatBlock<'g> {
    /// Dotted path from the top graph (`controller.deformation`).
    pub path: String,
    /// The name in its own file.
    pub local: &'g str,
    /// The block.
    pub block: &'g dyn Block,
    /// Its level.
    pub level: usize,
    /// It runs every `rate` base cycles.
    pub rate: usize,
}

/// A resolved end of a wire or a log entry: a flat block, a port name and
/// the selected components.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct FlatEnd {
    pub block: usize,
    pub port: String,
    pub range: Option<(usize, usize)>,
}

/// A problem of a wire, found while resolving names.
#[derive(Debug, Clone)]
pub(crate) struct Fail {
    /// What is wrong.
    pub message: String,
    /// The fix, where one is obvious.
    pub help: Option<String>,
    /// The name (dotted path) of the block that does not exist, when that
    /// is the problem.
    pub unknown_block: Option<String>,
}

impl Fail {
    /// A problem other than an unknown block.
    pub fn new(message: String, help: Option<String>) -> Fail {
        Fail {
            message,
            help,
            unknown_block: None,
        }
    }
}

/// A wire as written, with its resolved ends: one source, and the inputs it
/// feeds (several when it feeds a subsystem input that fans out).
pub(crate) struct FlatWire<'g> {
    /// The level where it is written.
    pub level: usize,
    /// The wire as written.
    pub written: &'g Wire,
    /// The resolved ends, or the problems found (in the order to report).
    pub ends: Result<(FlatEnd, Vec<FlatEnd>), Vec<Fail>>,
}

/// A resolved entry of the top graph's `log`.
pub(crate) struct FlatLog<'g> {
    pub written: &'g str,
    pub end: Result<FlatEnd, Fail>,
}

/// The flat graph.
pub(crate) struct Flat<'g> {
    pub levels: Vec<Level<'g>>,
    pub blocks: Vec<FlatBlock<'g>>,
    pub wires: Vec<FlatWire<'g>>,
    pub log: Option<Vec<FlatLog<'g>>>,
    /// Inner inputs of interface inputs that no outer wire feeds: reported
    /// once, on the outer port, not again as unconnected inner inputs.
    pub excused: Vec<(usize, String)>,
    /// Problems of the hierarchy itself (names, interfaces, rates).
    pub problems: Vec<Problem>,
    /// Subsystem inputs that the including graph does not feed: reported
    /// after the wires' problems, as the unconnected inputs of blocks are,
    /// so that a wire's misspelt port (the cause) comes before them.
    pub unfed: Vec<Problem>,
}

impl<'g> Flat<'g> {
    /// The flat form of `top`.
    pub fn new(top: &'g Graph) -> Self {
        let mut f = Flat {
            levels: Vec::new(),
            blocks: Vec::new(),
            wires: Vec::new(),
            log: None,
            excused: Vec::new(),
            problems: Vec::new(),
            unfed: Vec::new(),
        };
        f.add_level(top, String::new(), Vec::new(), 1);
        for lv in 0..f.levels.len() {
            let graph = f.levels[lv].graph;
            for (wi, w) in graph.wires.iter().enumerate() {
                let ends = f.resolve_wire(lv, wi);
                f.wires.push(FlatWire {
                    level: lv,
                    written: w,
                    ends,
                });
            }
        }
        f.check_interfaces();
        f.log = top.log.as_ref().map(|list| {
            list.iter()
                .map(|s| FlatLog {
                    written: s,
                    end: f.resolve_log(s),
                })
                .collect()
        });
        f
    }

    /// Adds `graph` as a level and its blocks, recursively.
    fn add_level(&mut self, graph: &'g Graph, prefix: String, chain: Vec<String>, rate: usize) {
        let lv = self.levels.len();
        let mut index = HashMap::with_capacity(graph.blocks.len());
        for (i, nb) in graph.blocks.iter().enumerate() {
            index.entry(nb.name.as_str()).or_insert(i);
        }
        self.levels.push(Level {
            graph,
            prefix: prefix.clone(),
            included_from: chain.clone(),
            members: Vec::new(),
            index,
            ends: Ends::of(graph),
        });
        // the first valid rate of each block
        let mut rates: HashMap<&str, usize> = HashMap::new();
        for (n, every) in self.rates(lv) {
            rates.entry(n).or_insert(every);
        }
        let mut members = Vec::with_capacity(graph.blocks.len());
        for nb in &graph.blocks {
            let own = rates.get(nb.name.as_str()).copied().unwrap_or(1);
            let rate = match rate.checked_mul(own) {
                Some(r) => r,
                None => {
                    let line = graph.source.field_line("rates");
                    let p = self.levels[lv].at_line(
                        ProblemKind::Rate,
                        line,
                        format!(
                            "rates: the rate of `{prefix}{}` ({rate} x {own} base cycles) is too large",
                            nb.name
                        ),
                    );
                    self.problems.push(p);
                    1
                }
            };
            match &nb.node {
                Node::Block(b) => {
                    members.push(Member::Block(self.blocks.len()));
                    self.blocks.push(FlatBlock {
                        path: format!("{prefix}{}", nb.name),
                        local: &nb.name,
                        block: b.as_ref(),
                        level: lv,
                        rate,
                    });
                }
                Node::Subsystem(sub) => {
                    members.push(Member::Level(self.levels.len()));
                    let line = graph.source.block_line(&nb.name);
                    let at = match line {
                        Some(l) => format!("{}:{l}", graph.source.file),
                        None => graph.source.file.clone(),
                    };
                    let mut chain = chain.clone();
                    chain.push(format!("{at} (subsystem `{prefix}{}`)", nb.name));
                    self.add_level(&sub.graph, format!("{prefix}{}.", nb.name), chain, rate);
                }
            }
        }
        self.levels[lv].members = members;
    }

    /// The valid rates of level `lv`; the invalid ones become problems.
    fn rates(&mut self, lv: usize) -> Vec<(&'g str, usize)> {
        let graph = self.levels[lv].graph;
        let mut ok = Vec::new();
        for Rate { block: name, every } in &graph.rates {
            let known = self.levels[lv].index.contains_key(name.as_str());
            let problem = if !known {
                let help = closest(name, graph.blocks.iter().map(|b| b.name.as_str()))
                    .map(|c| format!("did you mean `{c}`?"));
                let all: Vec<&str> = graph.blocks.iter().map(|b| b.name.as_str()).collect();
                Some((
                    format!(
                        "rates: unknown block `{name}` (the blocks are: {})",
                        all.join(", ")
                    ),
                    help,
                ))
            } else if *every < 1 {
                Some((
                    format!(
                        "rates: the rate of `{name}` must be an integer >= 1 (it runs every N base cycles), got {every}"
                    ),
                    Some(
                        "`rates: {\"controller\": 10}` runs `controller` every 10 cycles of `dt`"
                            .into(),
                    ),
                ))
            } else {
                None
            };
            match problem {
                Some((m, help)) => {
                    let line = graph.source.field_line("rates");
                    let mut p = self.levels[lv].at_line(ProblemKind::Rate, line, m);
                    p.help = help;
                    self.problems.push(p);
                }
                None => ok.push((name.as_str(), usize::try_from(*every).unwrap_or(usize::MAX))),
            }
        }
        ok
    }

    /// The flat ends of wire `w` of level `lv`, or its problems in the order
    /// the checker reports them.
    fn resolve_wire(&self, lv: usize, wi: usize) -> Result<(FlatEnd, Vec<FlatEnd>), Vec<Fail>> {
        let w = &self.levels[lv].graph.wires[wi];
        let (from, to) = match &self.levels[lv].ends.wires[wi] {
            (Ok(f), Ok(t)) => (*f, *t),
            (f, t) => {
                return Err([f.as_ref().err(), t.as_ref().err()]
                    .into_iter()
                    .flatten()
                    .map(bad_end)
                    .collect());
            }
        };
        if to.range.is_some() {
            return Err(vec![Fail::new(
                format!(
                    "the destination `{}` selects components; a wire feeds a whole input",
                    w.to
                ),
                Some("select on the source side: (\"a.y[0]\", \"b.u\")".into()),
            )]);
        }
        let source = self.source_end(lv, from.block, from.port, from.range);
        let dests = self.dest_ends(lv, to.block, to.port);
        match (source, dests) {
            (Ok(s), Ok(d)) => Ok((s, d)),
            (s, d) => Err([s.err(), d.err()].into_iter().flatten().collect()),
        }
    }

    /// The problem of a name `block` not found at level `lv`.
    fn unknown(&self, lv: usize, block: &str) -> Fail {
        let level = &self.levels[lv];
        let help = closest(block, level.names()).map(|n| format!("did you mean `{n}`?"));
        let names: Vec<&str> = level.names().collect();
        let all = if names.is_empty() {
            "none".to_string()
        } else {
            names.join(", ")
        };
        Fail {
            message: format!(
                "unknown block `{}{block}` (the blocks are: {all})",
                level.prefix
            ),
            help,
            unknown_block: Some(format!("{}{block}", level.prefix)),
        }
    }

    /// The flat source of output `port` (with `range`) of `block` (a name or
    /// a dotted path) at level `lv`.
    fn source_end(
        &self,
        lv: usize,
        block: &str,
        port: &str,
        range: Option<(usize, usize)>,
    ) -> Result<FlatEnd, Fail> {
        let (first, rest) = match block.split_once('.') {
            Some((a, b)) => (a, Some(b)),
            None => (block, None),
        };
        let level = &self.levels[lv];
        match (level.member(first), rest) {
            (None, _) => Err(self.unknown(lv, block)),
            (Some(Member::Block(b)), None) => Ok(FlatEnd {
                block: b,
                port: port.to_string(),
                range,
            }),
            (Some(Member::Block(_)), Some(_)) => Err(Fail::new(
                format!(
                    "`{}{first}` is a block, not a subsystem: write `{first}.port`",
                    level.prefix
                ),
                None,
            )),
            (Some(Member::Level(inner)), Some(rest)) => self.source_end(inner, rest, port, range),
            (Some(Member::Level(inner)), None) => {
                let sub = &self.levels[inner];
                let Some(i) = sub.graph.outputs.iter().position(|(n, _)| n == port) else {
                    return Err(self.no_interface_port(lv, first, inner, port, false));
                };
                let e = sub.ends.outputs[i].as_ref().map_err(bad_end)?;
                let inner_range = match (e.range, range) {
                    (None, r) => r,
                    (Some(r), None) => Some(r),
                    (Some((a, b)), Some((c, d))) if a + d <= b => Some((a + c, a + d)),
                    (Some((a, b)), Some(_)) => {
                        return Err(Fail::new(
                            format!(
                                "the selection goes beyond the {} of `{}{first}.{port}`",
                                crate::engine::text::error::count(b - a, "component"),
                                level.prefix
                            ),
                            None,
                        ));
                    }
                };
                self.source_end(inner, e.block, e.port, inner_range)
            }
        }
    }

    /// The flat inputs fed by a wire to input `port` of `block` at level
    /// `lv` (several for a subsystem input feeding several inner inputs).
    fn dest_ends(&self, lv: usize, block: &str, port: &str) -> Result<Vec<FlatEnd>, Fail> {
        let level = &self.levels[lv];
        if let Some((first, _)) = block.split_once('.') {
            return Err(match level.member(first) {
                None => self.unknown(lv, block),
                Some(_) => Fail::new(
                    format!(
                        "`{}{block}.{port}` is inside a subsystem: an inner input is fed through the subsystem's interface",
                        level.prefix
                    ),
                    Some(format!(
                        "wire to an input of `{first}` as listed in its `inputs`"
                    )),
                ),
            });
        }
        match level.member(block) {
            None => Err(self.unknown(lv, block)),
            Some(Member::Block(b)) => Ok(vec![FlatEnd {
                block: b,
                port: port.to_string(),
                range: None,
            }]),
            Some(Member::Level(inner)) => {
                let sub = &self.levels[inner];
                let Some(i) = sub.graph.inputs.iter().position(|(n, _)| n == port) else {
                    return Err(self.no_interface_port(lv, block, inner, port, true));
                };
                let mut all = Vec::new();
                for e in &sub.ends.inputs[i] {
                    let e = e.as_ref().map_err(bad_end)?;
                    all.extend(self.dest_ends(inner, e.block, e.port)?);
                }
                Ok(all)
            }
        }
    }

    fn no_interface_port(
        &self,
        lv: usize,
        name: &str,
        inner: usize,
        port: &str,
        input: bool,
    ) -> Fail {
        let sub = &self.levels[inner];
        let (what, list): (&str, Vec<&str>) = if input {
            (
                "input",
                sub.graph.inputs.iter().map(|(n, _)| n.as_str()).collect(),
            )
        } else {
            (
                "output",
                sub.graph.outputs.iter().map(|(n, _)| n.as_str()).collect(),
            )
        };
        let help = closest(port, list.iter().copied())
            .map(|c| format!("did you mean `{name}.{c}`?"))
            .or_else(|| {
                Some(format!(
                    "a subsystem's ports are declared in its file's `{what}s` ({})",
                    sub.src().file
                ))
            });
        Fail::new(
            format!(
                "subsystem `{}{name}` ({}) has no {what} `{port}`; its {what}s are: {}",
                self.levels[lv].prefix,
                sub.src().file,
                if list.is_empty() {
                    "none".to_string()
                } else {
                    list.join(", ")
                }
            ),
            help,
        )
    }

    /// Checks every subsystem's interface: each entry names inner blocks
    /// and ports that exist, and each interface input is fed by the outer
    /// graph (else it is reported once, and its inner inputs are excused).
    fn check_interfaces(&mut self) {
        for lv in 1..self.levels.len() {
            let level = &self.levels[lv];
            let graph = level.graph;
            let mut problems = Vec::new();
            for ((name, targets), parsed) in graph.inputs.iter().zip(&level.ends.inputs) {
                for (t, e) in targets.iter().zip(parsed) {
                    let r = e
                        .as_ref()
                        .map_err(bad_end)
                        .and_then(|e| self.dest_ends(lv, e.block, e.port));
                    match r {
                        Err(Fail {
                            message: m, help, ..
                        }) => problems.push((
                            "inputs",
                            format!("inputs: `{name}` -> `{t}`: {m}"),
                            help,
                        )),
                        Ok(ends) => {
                            for e in ends {
                                if let Some(m) = self.missing_port(&e, true) {
                                    problems.push((
                                        "inputs",
                                        format!("inputs: `{name}` -> `{t}`: {m}"),
                                        None,
                                    ));
                                }
                            }
                        }
                    }
                }
            }
            for ((name, target), e) in graph.outputs.iter().zip(&level.ends.outputs) {
                let r = e
                    .as_ref()
                    .map_err(bad_end)
                    .and_then(|e| self.source_end(lv, e.block, e.port, e.range));
                match r {
                    Err(Fail {
                        message: m, help, ..
                    }) => problems.push((
                        "outputs",
                        format!("outputs: `{name}` -> `{target}`: {m}"),
                        help,
                    )),
                    Ok(e) => {
                        if let Some(m) = self.missing_port(&e, false) {
                            problems.push((
                                "outputs",
                                format!("outputs: `{name}` -> `{target}`: {m}"),
                                None,
                            ));
                        }
                    }
                }
            }
            for (field, m, help) in problems {
                let line = graph.source.field_line(field);
                let mut p = self.levels[lv].at_line(ProblemKind::Wiring, line, m);
                p.help = help;
                self.problems.push(p);
            }
        }
        // interface inputs the including graph does not feed
        for lv in 0..self.levels.len() {
            let level = &self.levels[lv];
            // the inputs `(block, port)` fed at this level: by a wire, or by
            // the level's own interface (then it is checked one level up)
            let mut fed_here: HashSet<(&str, &str)> = HashSet::new();
            if level.members.iter().any(|m| matches!(m, Member::Level(_))) {
                let by_wire = level.ends.wires.iter().map(|(_, to)| to);
                let by_interface = level.ends.inputs.iter().flatten().filter(|_| lv > 0);
                for e in by_wire.chain(by_interface).flatten() {
                    fed_here.insert((e.block, e.port));
                }
            }
            for (i, nb) in level.graph.blocks.iter().enumerate() {
                let Member::Level(inner) = level.members[i] else {
                    continue;
                };
                let sub = &self.levels[inner];
                for ((port, _), targets) in sub.graph.inputs.iter().zip(&sub.ends.inputs) {
                    if fed_here.contains(&(nb.name.as_str(), port.as_str())) {
                        continue;
                    }
                    let line = level.src().block_line(&nb.name);
                    let p = level
                        .at_line(
                            ProblemKind::Wiring,
                            line,
                            format!(
                                "subsystem `{}{}` ({}): input `{}{}.{port}` is not connected",
                                level.prefix,
                                nb.name,
                                self.levels[inner].src().file,
                                level.prefix,
                                nb.name
                            ),
                        )
                        .with_help(format!(
                            "add a wire (\"<block>.<output>\", \"{}.{port}\")",
                            nb.name
                        ));
                    self.unfed.push(p);
                    for e in targets {
                        if let Ok(e) = e
                            && let Ok(ends) = self.dest_ends(inner, e.block, e.port)
                        {
                            self.excused
                                .extend(ends.into_iter().map(|e| (e.block, e.port)));
                        }
                    }
                }
            }
        }
    }

    /// Whether the port of `e` is missing on its block (asked only of blocks
    /// whose parameters are valid): the message, with the ports there are.
    fn missing_port(&self, e: &FlatEnd, input: bool) -> Option<String> {
        let fb = &self.blocks[e.block];
        if !fb.block.check_parameters().is_empty() {
            return None;
        }
        let names: Vec<String> = if input {
            fb.block.inputs().into_iter().map(|p| p.name).collect()
        } else {
            let unknown = vec![None; fb.block.inputs().len()];
            fb.block
                .outputs(&unknown)
                .ok()?
                .into_iter()
                .map(|p| p.name)
                .collect()
        };
        if names.contains(&e.port) {
            return None;
        }
        let what = if input { "input" } else { "output" };
        Some(format!(
            "block `{}` ({}) has no {what} `{}`; its {what}s are: {}",
            fb.path,
            fb.block.typetag_name(),
            e.port,
            if names.is_empty() {
                "none".to_string()
            } else {
                names.join(", ")
            }
        ))
    }

    /// Resolves a `log` entry of the top graph.
    fn resolve_log(&self, s: &str) -> Result<FlatEnd, Fail> {
        let e = endpoint::parse(s).map_err(|e| bad_end(&e))?;
        self.source_end(0, e.block, e.port, e.range)
    }

    /// The level that includes level `lv` (`None` for the top).
    pub fn parent(&self, lv: usize) -> Option<usize> {
        self.levels.iter().position(|l| {
            l.members
                .iter()
                .any(|m| matches!(m, Member::Level(i) if *i == lv))
        })
    }

    /// The level of flat block `b`.
    pub fn level_of(&self, b: usize) -> &Level<'g> {
        &self.levels[self.blocks[b].level]
    }

    /// A problem at the line where flat block `b` is defined.
    pub fn block_problem(
        &self,
        kind: ProblemKind,
        b: usize,
        message: impl Into<String>,
    ) -> Problem {
        let level = self.level_of(b);
        let line = level.src().block_line(self.blocks[b].local);
        level.at_line(kind, line, message)
    }

    /// The problem `p` of flat block `b`, at the line of its parameter,
    /// or at the line and column of the character it is about
    /// ([`ParamProblem::offset`]).
    pub fn param_problem(&self, b: usize, p: &ParamProblem, message: impl Into<String>) -> Problem {
        let level = self.level_of(b);
        let src = level.src();
        let local = self.blocks[b].local;
        match p.offset.and_then(|o| src.param_char(local, &p.param, o)) {
            Some((line, column)) => {
                let mut problem = level.at_line(ProblemKind::Parameter, Some(line), message);
                problem.column = Some(column);
                problem
            }
            None => level.at_line(
                ProblemKind::Parameter,
                src.param_line(local, &p.param),
                message,
            ),
        }
    }

    /// A problem at the line of flat wire `w`.
    pub fn wire_problem(&self, kind: ProblemKind, w: usize, message: impl Into<String>) -> Problem {
        let fw = &self.wires[w];
        let level = &self.levels[fw.level];
        level.at_line(
            kind,
            level.src().wire_line(&fw.written.from, &fw.written.to),
            message,
        )
    }

    /// The flat text of an end: `path.port` with its selection.
    pub fn end_text(&self, e: &FlatEnd) -> String {
        let sel = match e.range {
            None => String::new(),
            Some((a, b)) if b == a + 1 => format!("[{a}]"),
            Some((a, b)) => format!("[{a}..{b}]"),
        };
        format!("{}.{}{sel}", self.blocks[e.block].path, e.port)
    }
}
