//! [`Graph`]: a controller as named blocks and wires, loaded from a RON file
//! or built in code. [`Graph::build`] checks it and compiles a
//! [`Simulation`](super::Simulation).

use super::block::Block;
use super::error::{LoadError, Problem};
use super::source::Source;
use serde::Deserialize;
use serde::de::{self, MapAccess, Visitor};
use std::fmt;
use std::path::Path;

/// A named block of a graph.
#[derive(Debug, Clone)]
pub struct NamedBlock {
    /// The block's name, unique in the graph.
    pub name: String,
    /// The block.
    pub block: Box<dyn Block>,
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
    /// Length of a digital cycle (s).
    pub dt: f64,
    /// Simulated duration (s); the run has `round(duration/dt)` cycles.
    pub duration: f64,
    /// The blocks, in the order given.
    pub blocks: Vec<NamedBlock>,
    /// The wires.
    pub wires: Vec<Wire>,
    /// The signals to record (`"block.port"`); `None` records every output.
    pub log: Option<Vec<String>>,
    /// Divergence bound: a run stops with a fault when any output's absolute
    /// value reaches it. `None`: only non-finite values stop a run.
    pub divergence_bound: Option<f64>,
    /// Figure panels drawn from a run (`fpiac run --plots`).
    pub plots: Vec<crate::plot::PlotSpec>,
    /// Which signals sweep metrics use; `None`: the SPEC §8 defaults.
    pub metrics: Option<crate::sweep::MetricsSpec>,
    /// Where the graph came from, for error messages.
    pub source: Source,
}

impl Graph {
    /// An empty graph built in code.
    pub fn new(name: impl Into<String>, dt: f64, duration: f64) -> Self {
        Graph {
            name: name.into(),
            dt,
            duration,
            blocks: Vec::new(),
            wires: Vec::new(),
            log: None,
            divergence_bound: None,
            plots: Vec::new(),
            metrics: None,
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
            block,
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

    /// The block named `name`.
    pub fn block(&self, name: &str) -> Option<&dyn Block> {
        self.blocks
            .iter()
            .find(|b| b.name == name)
            .map(|b| b.block.as_ref())
    }

    /// Number of cycles of a run: `round(duration / dt)`.
    pub fn cycles(&self) -> usize {
        let n = (self.duration / self.dt).round();
        if n.is_finite() && n >= 0.0 {
            n as usize
        } else {
            0
        }
    }

    /// Reads and parses a RON graph file.
    pub fn load(path: impl AsRef<Path>) -> Result<Graph, LoadError> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| {
            let hint = match e.kind() {
                std::io::ErrorKind::NotFound => "check the path; bundled graphs are in `graphs/`",
                std::io::ErrorKind::PermissionDenied => "check the file's permissions",
                _ => "the file must be UTF-8 text in RON syntax",
            };
            LoadError::single(
                Problem::new(&file, format!("cannot read the graph file: {e}")).with_help(hint),
            )
        })?;
        let dir = path.parent().unwrap_or(Path::new(""));
        crate::models::with_base_dir(dir, || Graph::from_ron(&text, &file))
    }

    /// Parses a graph from RON text; `file` names it in error messages.
    pub fn from_ron(text: &str, file: &str) -> Result<Graph, LoadError> {
        let source = Source {
            file: file.to_string(),
            text: Some(text.to_string()),
        };
        let raw: GraphFile = ron::Options::default()
            .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
            .from_str(text)
            .map_err(|e| LoadError::single(super::parse::syntax_problem(&source, &e)))?;
        Ok(Graph {
            name: raw.name,
            dt: raw.dt,
            duration: raw.duration,
            blocks: raw.blocks.0,
            wires: raw
                .wires
                .into_iter()
                .map(|(from, to)| Wire { from, to })
                .collect(),
            log: raw.log,
            divergence_bound: raw.divergence_bound,
            plots: raw.plots,
            metrics: raw.metrics,
            source,
        })
    }
}

/// The serde form of a graph file.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct GraphFile {
    name: String,
    dt: f64,
    duration: f64,
    blocks: BlockMap,
    #[serde(default)]
    wires: Vec<(String, String)>,
    #[serde(default)]
    log: Option<Vec<String>>,
    #[serde(default)]
    divergence_bound: Option<f64>,
    #[serde(default)]
    plots: Vec<crate::plot::PlotSpec>,
    #[serde(default)]
    metrics: Option<crate::sweep::MetricsSpec>,
}

/// The `blocks` map, in file order, rejecting duplicate names.
struct BlockMap(Vec<NamedBlock>);

impl<'de> Deserialize<'de> for BlockMap {
    fn deserialize<D: de::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = BlockMap;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a map from block name to block, like {\"gain\": {\"Gain\": (k: 2.0)}}")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<BlockMap, A::Error> {
                let mut blocks: Vec<NamedBlock> = Vec::new();
                while let Some(name) = map.next_key::<String>()? {
                    if blocks.iter().any(|b| b.name == name) {
                        return Err(de::Error::custom(format!(
                            "duplicate block name `{name}`: every block needs its own name"
                        )));
                    }
                    let block: Box<dyn Block> = map.next_value()?;
                    blocks.push(NamedBlock { name, block });
                }
                Ok(BlockMap(blocks))
            }
        }
        d.deserialize_map(V)
    }
}
