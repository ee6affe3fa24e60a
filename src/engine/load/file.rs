//! The graph file format: one RON value, parsed into a [`Graph`]. Files
//! used as subsystems are loaded here too, relative to the including file,
//! with their `set` overrides applied and include cycles refused.

use crate::engine::load::paths::{from_str_in, relative_to, resolve_paths};
use crate::engine::system::block::Block;
use crate::engine::system::graph::Subsystem;
use crate::engine::system::graph::{Graph, NamedBlock, Node, Rate, Wire};
use crate::engine::text::error::{LoadError, Problem, ProblemKind};
use crate::engine::text::source::Source;
use crate::engine::text::spans::Spans;
use ron::value::RawValue;
use serde::Deserialize;
use serde::de::{self, DeserializeSeed, IntoDeserializer, MapAccess, Visitor};
use std::collections::HashSet;
use std::fmt;
use std::marker::PhantomData;
use std::path::{Path, PathBuf};

impl Graph {
    /// Reads and parses a RON graph file, and every file it uses as a
    /// subsystem.
    pub fn load(path: impl AsRef<Path>) -> Result<Graph, LoadError> {
        load_file(path.as_ref(), &[])
    }

    /// Parses a graph from RON text; `file` names it in error messages and
    /// subsystem files are found relative to it.
    pub fn from_ron(text: &str, file: &str) -> Result<Graph, LoadError> {
        from_text(text, file, Path::new(""), &[])
    }
}

/// A file being loaded, and the files that include it (outermost first):
/// what include-cycle detection and error chains need.
#[derive(Clone)]
struct Including {
    /// The canonical path, for cycle detection.
    canonical: PathBuf,
    /// The path as the user sees it.
    shown: String,
}

fn load_file(path: &Path, chain: &[Including]) -> Result<Graph, LoadError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| {
        let hint = match e.kind() {
            std::io::ErrorKind::NotFound => "check the path; bundled graphs are in `graphs/`",
            std::io::ErrorKind::PermissionDenied => "check the file's permissions",
            _ => "the file must be UTF-8 text in RON syntax",
        };
        LoadError::single(
            Problem::new(
                ProblemKind::Read,
                &file,
                format!("cannot read the graph file: {e}"),
            )
            .with_help(hint),
        )
    })?;
    from_file_text(&text, path, chain)
}

/// [`from_text`] for the text of the file at `path`: the paths that the
/// file names are relative to its folder.
fn from_file_text(text: &str, path: &Path, chain: &[Including]) -> Result<Graph, LoadError> {
    let dir = path.parent().unwrap_or(Path::new(""));
    from_text(text, &path.display().to_string(), dir, chain)
}

/// The graph of `text`, the file `file` in folder `dir` (relative paths in
/// it are relative to `dir`), included through `chain`.
fn from_text(text: &str, file: &str, dir: &Path, chain: &[Including]) -> Result<Graph, LoadError> {
    let source = Source::new(file, Some(text.to_string()));
    // parsed for its positions once, before the graph is cloned (a sweep
    // builds a clone for every grid point)
    let raw: GraphFile = from_str_in(text, &source.spans(), dir)
        .map_err(|e| LoadError::single(crate::engine::load::parse::syntax_problem(&source, &e)))?;
    let mut graph = Graph {
        name: raw.name.unwrap_or_else(|| {
            Path::new(file)
                .file_stem()
                .map_or_else(|| "graph".to_string(), |s| s.to_string_lossy().into_owned())
        }),
        dt: raw.dt,
        duration: raw.duration,
        blocks: Vec::new(),
        wires: raw
            .wires
            .into_iter()
            .map(|(from, to)| Wire { from, to })
            .collect(),
        log: raw.log,
        divergence_bound: raw.divergence_bound,
        inputs: raw.inputs.0,
        outputs: raw.outputs.0,
        rates: Vec::new(),
        sections: raw
            .sections
            .into_iter()
            .map(|(name, v)| (name, v.get_ron().to_string()))
            .collect(),
        source,
    };
    let mut me = chain.to_vec();
    me.push(Including {
        canonical: std::fs::canonicalize(file).unwrap_or_else(|_| PathBuf::from(file)),
        shown: file.to_string(),
    });
    let mut problems = Vec::new();
    for (name, every) in raw.rates.0 {
        // written as a number so that `2.5` gets this message, not ron's
        if every.fract() == 0.0 && every.abs() < 1e15 {
            graph.rates.push(Rate {
                block: name,
                every: every as i64,
            });
        } else {
            problems.push(
                graph.source.at_line(
                    ProblemKind::Rate,
                    graph.source.field_line("rates"),
                    format!(
                        "rates: the rate of `{name}` must be an integer >= 1 (it runs every N base cycles), got {every}"
                    ),
                ),
            );
        }
    }
    for (name, entry) in raw.blocks.map_or_else(Vec::new, |b| b.0) {
        let node = match entry {
            Entry::Block(b) => Node::Block(b),
            Entry::Subsystem(spec) => match include(&graph.source, &name, spec, &me) {
                Ok(s) => Node::Subsystem(Box::new(s)),
                Err(e) => {
                    problems.extend(e.problems);
                    continue;
                }
            },
        };
        graph.blocks.push(NamedBlock { name, node });
    }
    if problems.is_empty() {
        Ok(graph)
    } else {
        Err(LoadError { problems })
    }
}

/// Loads the subsystem `name` of the file `outer` (being loaded, with the
/// chain `chain` ending with it): its file relative to `outer`'s folder,
/// with `set` applied.
fn include(
    outer: &Source,
    name: &str,
    spec: SubsystemFile,
    chain: &[Including],
) -> Result<Subsystem, LoadError> {
    let line = outer.block_line(name);
    let here = match line {
        Some(l) => format!("{}:{l}", outer.file),
        None => outer.file.clone(),
    };
    // relative to the including file's folder, as every path in it
    let dir = Path::new(&outer.file).parent().unwrap_or(Path::new(""));
    let path = relative_to(dir, &spec.file);
    let canonical = std::fs::canonicalize(&path).unwrap_or_else(|_| path.clone());
    if let Some(i) = chain.iter().position(|c| c.canonical == canonical) {
        let mut walk: Vec<&str> = chain[i..].iter().map(|c| c.shown.as_str()).collect();
        let shown = path.display().to_string();
        walk.push(&shown);
        return Err(LoadError::single(
            outer
                .at_line(
                    ProblemKind::Subsystem,
                    line,
                    format!(
                        "include cycle: subsystem `{name}` uses `{}`, which is already being included: {}",
                        spec.file,
                        walk.join(" -> ")
                    ),
                )
                .with_help("a subsystem file cannot use itself, directly or through others"),
        ));
    }
    let within = |mut e: LoadError| {
        for p in &mut e.problems {
            p.included_from
                .insert(0, format!("{here} (subsystem `{name}`)"));
        }
        e
    };
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) => {
            return Err(LoadError::single(
                outer
                    .at_line(
                        ProblemKind::Subsystem,
                        line,
                        format!(
                            "subsystem `{name}`: cannot read `{}` (resolved to `{}`): {e}",
                            spec.file,
                            path.display()
                        ),
                    )
                    .with_help("the path is relative to the including file's folder"),
            ));
        }
    };
    let mut graph = from_file_text(&text, &path, chain).map_err(within)?;
    // a path in a value is relative to the including file's folder
    let values: Vec<_> = spec
        .set
        .0
        .iter()
        .map(|(param, value)| {
            let value = value.trim().get_ron();
            let value = resolve_paths(value, &Spans::of(value), dir).text;
            // the entry as the `set:` map writes it
            let said = format!("set {{\"{param}\": {value}}}");
            (param.as_str(), value, said)
        })
        .collect();
    let sets: Vec<(&str, &str, &str)> = values
        .iter()
        .map(|(param, value, said)| (*param, value.as_ref(), said.as_str()))
        .collect();
    let mut problems = graph.set_indexed(&sets);
    if !problems.is_empty() {
        problems.sort_by_key(|(i, _)| *i);
        let problems = problems
            .into_iter()
            .map(|(i, mut p)| {
                // the line of the entry in the including file's `set:` map
                let at = outer.set_entry_line(name, sets[i].0).or(line);
                p.file = outer.file.clone();
                p.line = at;
                p.snippet = at.and_then(|l| outer.line_text(l));
                p.message = format!("subsystem `{name}`: {}", p.message);
                p
            })
            .collect();
        return Err(LoadError { problems });
    }
    Ok(Subsystem::new(graph))
}

/// The serde form of a graph file. Sections that other layers own (the
/// figure panels, the sweep metrics) are kept as RON text for them
/// ([`crate::engine::load::section`]); any other name is an unknown section.
#[derive(Default)]
struct GraphFile {
    name: Option<String>,
    dt: Option<f64>,
    duration: Option<f64>,
    blocks: Option<OrderedMap<Entry>>,
    wires: Vec<(String, String)>,
    log: Option<Vec<String>>,
    divergence_bound: Option<f64>,
    inputs: OrderedMap<Vec<String>>,
    outputs: OrderedMap<String>,
    rates: OrderedMap<f64>,
    sections: Vec<(String, Box<RawValue>)>,
}

/// The engine's own top-level fields of a graph file.
const FIELDS: &[&str] = &[
    "name",
    "dt",
    "duration",
    "blocks",
    "wires",
    "log",
    "divergence_bound",
    "inputs",
    "outputs",
    "rates",
];

/// Every top-level name a graph file may use: the engine's and the
/// registered sections'.
fn all_fields() -> &'static [&'static str] {
    static ALL: std::sync::OnceLock<&'static [&'static str]> = std::sync::OnceLock::new();
    ALL.get_or_init(|| {
        let mut v: Vec<&'static str> = FIELDS.to_vec();
        v.extend(
            crate::engine::load::section::registered_sections()
                .iter()
                .map(|s| s.name),
        );
        Box::leak(v.into_boxed_slice())
    })
}

impl<'de> Deserialize<'de> for GraphFile {
    fn deserialize<D: de::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visit;
        impl<'de> Visitor<'de> for Visit {
            type Value = GraphFile;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(
                    "a graph: (name: ..., dt: ..., duration: ..., blocks: {...}, wires: [...])",
                )
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<GraphFile, A::Error> {
                let mut g = GraphFile::default();
                let mut seen: Vec<String> = Vec::new();
                while let Some(key) = map.next_key::<String>()? {
                    if seen.contains(&key) {
                        return Err(de::Error::custom(format!(
                            "`{key}` is given twice: write each section once"
                        )));
                    }
                    match key.as_str() {
                        "name" => g.name = Some(map.next_value()?),
                        "dt" => g.dt = Some(map.next_value()?),
                        "duration" => g.duration = Some(map.next_value()?),
                        "blocks" => g.blocks = Some(map.next_value()?),
                        "wires" => g.wires = map.next_value()?,
                        "log" => g.log = map.next_value()?,
                        "divergence_bound" => g.divergence_bound = map.next_value()?,
                        "inputs" => g.inputs = map.next_value()?,
                        "outputs" => g.outputs = map.next_value()?,
                        "rates" => g.rates = map.next_value()?,
                        other if all_fields().contains(&other) => {
                            let raw: Box<RawValue> = map.next_value()?;
                            g.sections.push((key.clone(), raw));
                        }
                        other => return Err(de::Error::unknown_field(other, all_fields())),
                    }
                    seen.push(key);
                }
                if g.blocks.is_none() {
                    return Err(de::Error::missing_field("blocks"));
                }
                Ok(g)
            }
        }
        d.deserialize_struct("GraphFile", all_fields(), Visit)
    }
}

/// A `{"name": value, ...}` map in file order, rejecting duplicate names.
struct OrderedMap<V>(Vec<(String, V)>);

/// What the names of an [`OrderedMap`] name, for the duplicate-name error.
trait Named {
    const WHAT: &'static str;
}

impl Named for Entry {
    const WHAT: &'static str = "block";
}
impl Named for Vec<String> {
    const WHAT: &'static str = "input";
}
impl Named for String {
    const WHAT: &'static str = "output";
}
impl Named for f64 {
    const WHAT: &'static str = "rate";
}
impl Named for Box<RawValue> {
    const WHAT: &'static str = "parameter";
}

impl<V> Default for OrderedMap<V> {
    fn default() -> Self {
        OrderedMap(Vec::new())
    }
}

impl<'de, V: Deserialize<'de> + Named> Deserialize<'de> for OrderedMap<V> {
    fn deserialize<D: de::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visit<V>(PhantomData<V>);
        impl<'de, V: Deserialize<'de> + Named> Visitor<'de> for Visit<V> {
            type Value = OrderedMap<V>;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a map from names to values, like {\"name\": ...}")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Self::Value, A::Error> {
                let mut out: Vec<(String, V)> = Vec::new();
                // the names seen, for a duplicate in constant time
                let mut seen: HashSet<String> = HashSet::new();
                while let Some(name) = map.next_key::<String>()? {
                    if !seen.insert(name.clone()) {
                        let what = V::WHAT;
                        return Err(de::Error::custom(format!(
                            "duplicate {what} name `{name}`: every {what} needs its own name"
                        )));
                    }
                    let v = map.next_value()?;
                    out.push((name, v));
                }
                Ok(OrderedMap(out))
            }
        }
        d.deserialize_map(Visit(PhantomData))
    }
}

/// One entry of `blocks`: `{"Type": (...)}` for a block,
/// `{"Subsystem": (file: "...", set: {...})}` for a subsystem.
enum Entry {
    Block(Box<dyn Block>),
    Subsystem(SubsystemFile),
}

/// The serde form of a subsystem entry.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SubsystemFile {
    /// The graph file, relative to the including file.
    file: String,
    /// Overrides of inner parameters, as for `--set`.
    #[serde(default)]
    set: OrderedMap<Box<RawValue>>,
}

impl<'de> Deserialize<'de> for Entry {
    fn deserialize<D: de::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visit;
        impl<'de> Visitor<'de> for Visit {
            type Value = Entry;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a block, like {\"Gain\": (k: 2.0)}, or a subsystem, like {\"Subsystem\": (file: \"controller.ron\")}")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Entry, A::Error> {
                let Some(tag) = map.next_key::<String>()? else {
                    return Err(de::Error::invalid_length(0, &self));
                };
                if tag == "Subsystem" {
                    let spec: SubsystemFile = map.next_value()?;
                    if map.next_key::<String>()?.is_some() {
                        return Err(de::Error::invalid_length(2, &self));
                    }
                    return Ok(Entry::Subsystem(spec));
                }
                // hand the tag back to typetag, which reads it again
                let replay = Replay {
                    tag: Some(tag),
                    map,
                };
                let block: Box<dyn Block> =
                    Deserialize::deserialize(de::value::MapAccessDeserializer::new(replay))?;
                Ok(Entry::Block(block))
            }
        }
        d.deserialize_map(Visit)
    }
}

/// A map whose first key was read already: yields it again, then the rest.
struct Replay<A> {
    tag: Option<String>,
    map: A,
}

impl<'de, A: MapAccess<'de>> MapAccess<'de> for Replay<A> {
    type Error = A::Error;

    fn next_key_seed<K: DeserializeSeed<'de>>(
        &mut self,
        seed: K,
    ) -> Result<Option<K::Value>, A::Error> {
        match self.tag.take() {
            Some(tag) => seed.deserialize(tag.into_deserializer()).map(Some),
            None => self.map.next_key_seed(seed),
        }
    }

    fn next_value_seed<V: DeserializeSeed<'de>>(&mut self, seed: V) -> Result<V::Value, A::Error> {
        self.map.next_value_seed(seed)
    }
}
