//! [`Graph`]: a controller as named blocks, subsystems and wires, loaded
//! from a RON file or built in code. [`Graph::build`] flattens its
//! subsystems, checks it and compiles a [`Simulation`](crate::engine::run::simulation::Simulation).

use crate::engine::system::block::Block;
use crate::engine::text::source::Source;

/// What a name in a graph's `blocks` stands for: a block, or a subsystem
/// (another graph used as a block, flattened when the graph is built).
#[derive(Debug, Clone)]
pub enum Node {
    /// A block.
    Block(Box<dyn Block>),
    /// A graph used as a block through its `inputs` / `outputs` interface.
    Subsystem(Box<Subsystem>),
}

impl Node {
    /// The block, if this is one.
    pub fn as_block(&self) -> Option<&dyn Block> {
        match self {
            Node::Block(b) => Some(b.as_ref()),
            Node::Subsystem(_) => None,
        }
    }

    /// The subsystem, if this is one.
    pub fn as_subsystem(&self) -> Option<&Subsystem> {
        match self {
            Node::Subsystem(s) => Some(s),
            Node::Block(_) => None,
        }
    }

    /// The type name written in graph files (`Gain`, `Subsystem`).
    pub fn type_name(&self) -> &'static str {
        match self {
            Node::Block(b) => b.typetag_name(),
            Node::Subsystem(_) => "Subsystem",
        }
    }
}

/// A named block or subsystem of a graph.
#[derive(Debug, Clone)]
pub struct NamedBlock {
    /// The name, unique in the graph (letters, digits and `_`).
    pub name: String,
    /// The block or subsystem.
    pub node: Node,
}

/// A wire from an output (`"block.port"`, or a slice of it:
/// `"block.port[i]"`, `"block.port[a..b]"`) to an input (`"block.port"`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Wire {
    /// The source output.
    pub from: String,
    /// The destination input.
    pub to: String,
}

/// A sample rate of a graph (its `rates` section, [`Graph::rate`]): block
/// or subsystem `block` runs every `every` base cycles. As written: a rate
/// below 1 is a problem the graph's check reports.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Rate {
    /// The block or subsystem, by its name in this graph.
    pub block: String,
    /// Every how many base cycles it runs.
    pub every: i64,
}

/// A controller graph: what a RON graph file says, or what a program built.
///
/// ```
/// use fpiac::blocks::{Delay, Gain, Sum, Constant};
/// use fpiac::engine::Graph;
///
/// // y(k) = 1 + 0.5 y(k-1): a feedback loop through a delay.
/// let mut g = Graph::new("loop", 1e-3, 0.01);
/// g.add("one", Constant::new(vec![1.0]))
///     .add("sum", Sum::new(vec![1.0, 1.0]))
///     .add("half", Gain::new(0.5))
///     .add("delay", Delay::new(vec![0.0]))
///     .connect("one.q", "sum.u0")
///     .connect("delay.y", "half.u")
///     .connect("half.y", "sum.u1")
///     .connect("sum.y", "delay.u");
/// let mut sim = g.build().unwrap();
/// sim.run().unwrap();
/// let y = sim.log().column("sum.y[0]").unwrap();
/// assert_eq!(&y[..3], &[1.0, 1.5, 1.75]);
/// ```
#[derive(Debug, Clone)]
pub struct Graph {
    /// Name of the graph (the default output folder is `out/<name>`).
    pub name: String,
    /// Length of the base cycle (s); `None` in a file used as a subsystem
    /// that gives none (the including graph's applies).
    pub dt: Option<f64>,
    /// Simulated duration (s); the run has `round(duration/dt)` cycles.
    /// `None` like `dt` in a subsystem file that gives none.
    pub duration: Option<f64>,
    /// The blocks and subsystems, in the order given.
    pub blocks: Vec<NamedBlock>,
    /// The wires.
    pub wires: Vec<Wire>,
    /// The signals to record (`"block.port"`, dotted paths into
    /// subsystems); `None` records every output.
    pub log: Option<Vec<String>>,
    /// Divergence bound: a run stops with a fault when any output's absolute
    /// value reaches it. `None`: only non-finite values stop a run.
    pub divergence_bound: Option<f64>,
    /// The interface inputs, when the graph is used as a subsystem: each
    /// outer input and the inner inputs (`"block.port"`) it feeds.
    pub inputs: Vec<(String, Vec<String>)>,
    /// The interface outputs: each outer output and the inner output
    /// (`"block.port"`, `"block.port[i]"`) it shows.
    pub outputs: Vec<(String, String)>,
    /// Sample rates: a block or subsystem named here runs every `N` base
    /// cycles (see the [engine documentation](crate::engine)). Blocks not
    /// named run every cycle.
    pub rates: Vec<Rate>,
    /// Sections of the file that other layers read (`plots`, `metrics`),
    /// as `(name, RON text)`: the engine keeps them and knows no more.
    pub sections: Vec<(String, String)>,
    /// Where the graph came from, for error messages.
    pub source: Source,
}

impl Graph {
    /// An empty graph built in code.
    pub fn new(name: impl Into<String>, dt: f64, duration: f64) -> Self {
        Graph {
            name: name.into(),
            dt: Some(dt),
            duration: Some(duration),
            blocks: Vec::new(),
            wires: Vec::new(),
            log: None,
            divergence_bound: None,
            inputs: Vec::new(),
            outputs: Vec::new(),
            rates: Vec::new(),
            sections: Vec::new(),
            source: Source::code(),
        }
    }

    /// Adds a block named `name`.
    pub fn add(&mut self, name: impl Into<String>, block: impl Block + 'static) -> &mut Self {
        self.add_boxed(name, Box::new(block))
    }

    /// Adds an already boxed block.
    pub fn add_boxed(&mut self, name: impl Into<String>, block: Box<dyn Block>) -> &mut Self {
        self.blocks.push(NamedBlock {
            name: name.into(),
            node: Node::Block(block),
        });
        self
    }

    /// Adds `graph` as a subsystem named `name`, used through its
    /// interface ([`Graph::expose_input`], [`Graph::expose_output`]).
    pub fn add_subsystem(&mut self, name: impl Into<String>, graph: Graph) -> &mut Self {
        self.blocks.push(NamedBlock {
            name: name.into(),
            node: Node::Subsystem(Box::new(Subsystem::new(graph))),
        });
        self
    }

    /// Declares the interface input `name`, which feeds the inner inputs
    /// `targets` (`"block.port"`) when the graph is used as a subsystem.
    pub fn expose_input(
        &mut self,
        name: impl Into<String>,
        targets: impl IntoIterator<Item = impl Into<String>>,
    ) -> &mut Self {
        let targets = targets.into_iter().map(Into::into).collect();
        self.inputs.push((name.into(), targets));
        self
    }

    /// Declares the interface output `name`, showing the inner output
    /// `source` (`"block.port"`, `"block.port[i]"`).
    pub fn expose_output(
        &mut self,
        name: impl Into<String>,
        source: impl Into<String>,
    ) -> &mut Self {
        self.outputs.push((name.into(), source.into()));
        self
    }

    /// Runs block or subsystem `name` every `every` base cycles.
    pub fn rate(&mut self, name: impl Into<String>, every: usize) -> &mut Self {
        self.rates.push(Rate {
            block: name.into(),
            every: i64::try_from(every).unwrap_or(i64::MAX),
        });
        self
    }

    /// Wires output `from` (`"block.port"`, `"block.port[i]"`,
    /// `"block.port[a..b]"`) to input `to` (`"block.port"`).
    pub fn connect(&mut self, from: impl Into<String>, to: impl Into<String>) -> &mut Self {
        self.wires.push(Wire {
            from: from.into(),
            to: to.into(),
        });
        self
    }

    /// Records only the given signals (`"block.port"`).
    pub fn record(&mut self, signals: impl IntoIterator<Item = impl Into<String>>) -> &mut Self {
        self.log = Some(signals.into_iter().map(Into::into).collect());
        self
    }

    /// The block or subsystem named `name` in this graph (no dots).
    pub fn node(&self, name: &str) -> Option<&Node> {
        self.blocks.iter().find(|b| b.name == name).map(|b| &b.node)
    }

    /// The block at path `path`: a name of this graph, or a dotted path
    /// into subsystems (`"controller.deformation"`).
    pub fn block(&self, path: &str) -> Option<&dyn Block> {
        match path.split_once('.') {
            None => self.node(path)?.as_block(),
            Some((sub, rest)) => self.node(sub)?.as_subsystem()?.graph.block(rest),
        }
    }

    /// The RON text of section `name` (`plots`, `metrics`), if the file has
    /// it.
    pub fn section(&self, name: &str) -> Option<&str> {
        self.sections
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_str())
    }

    /// Number of cycles of a run: `round(duration / dt)`.
    pub fn cycles(&self) -> usize {
        let (Some(duration), Some(dt)) = (self.duration, self.dt) else {
            return 0;
        };
        let n = (duration / dt).round();
        if n.is_finite() && n >= 0.0 {
            n as usize
        } else {
            0
        }
    }
}

/// [`Subsystem`]: a graph used as a block of another graph (Drake's
/// Diagram as a System; Simulink's subsystem).
///
/// A graph file declares its interface at its top level,
///
/// ```ron
/// inputs: {"q": ["filter.u"], "qdd": ["response.qdd"]},  // outer input -> the inner inputs it feeds
/// outputs: {"u": "deformation.deformed"},                 // outer output -> the inner output
/// ```
///
/// and another graph uses it as a block:
/// `"controller": {"Subsystem": (file: "controllers/fpiac_affine.ron", set: {"desired.a": 5.0})}`.
/// The path is relative to the including file; `set` overrides inner
/// parameters of this instance, with the paths and values of `--set`. In a
/// file used as a subsystem `name`, `dt` and `duration` are optional and
/// ignored: the including graph's apply, as do its `log`, `plots`,
/// `metrics` and `divergence_bound` (the inner ones are ignored). Inner
/// `rates` apply, multiplied by the subsystem's own rate.
///
/// When the graph is built, subsystems are flattened: every inner block
/// becomes a block of the outer graph named by its dotted path
/// (`controller.deformation`), and every wire to or from an interface
/// port becomes wires between the inner blocks. A graph with subsystems
/// therefore runs exactly as fast as the same graph written flat, and its
/// ports take their types, and its outputs their direct feedthrough, from
/// the inner blocks: a loop through a subsystem is accepted exactly when the
/// flat graph with the same wiring would be. Wires may read any inner
/// output by its dotted path; inner inputs are fed only through the
/// interface. Subsystems nest to any depth; a file that includes itself,
/// directly or not, is an error.
#[derive(Debug, Clone)]
pub struct Subsystem {
    /// The inner graph, with the overrides of this instance (`set`)
    /// applied.
    pub graph: Graph,
}

impl Subsystem {
    /// A subsystem of `graph`.
    pub fn new(graph: Graph) -> Self {
        Subsystem { graph }
    }
}
