//! `--set BLOCK.PARAM=RON_VALUE`: changing any parameter of any block
//! through serde, with no per-block code, and with no text of the block.
//!
//! A block's *document* is the block serialised into a tree of serde values
//! (a [`tree::Node`], which keeps field and variant names; not a
//! `ron::Value`, which forgets the names of unit variants such as
//! `kind: Position`). A value given as RON text (`--set`, a subsystem's
//! `set:`, a sweep's grid point) is parsed once, guided by the node of the
//! parameter it replaces ([`tree::read`]: where that node is an enum, a
//! struct, a list or a map, ron is asked for one, so variant names, maps and
//! names inside lists are kept), and put in the document in place of that
//! node. The block is then deserialised from the document, so every check
//! of a graph file applies to the new value as well.
//!
//! The document is made from the block when one of its parameters is first
//! set, not kept from the file: the block is what the graph runs (a graph
//! built in code has no file, `Graph::blocks` is public and may have been
//! changed since loading, and the block's serialisation has every field,
//! defaults included, under the names its deserialiser reads back). It
//! lives while the sets of one call are applied ([`Graph::set_all`], a
//! subsystem's `set:`, a grid point's values, [`Simulation::set_each`]):
//! every set of that call on one block patches the same document, and the
//! block is deserialised once, when the call ends. A value that named
//! another variant or type tag than the current one has parts that no
//! current node guided: the block is then deserialised (and its document
//! made again) before its next set. When a block cannot be deserialised
//! from its document, its sets are applied again one at a time, so that
//! each problem names the value that caused it and the others are kept,
//! exactly as if each value had been set on its own.
//!
//! [`Simulation::set_each`]: crate::engine::Simulation::set_each

use crate::engine::load::tree::{self, from_node, to_node};
use crate::engine::system::block::Block;
use crate::engine::system::graph::{Graph, Node, Rate};
use crate::engine::text::error::{LoadError, Problem, ProblemKind, closest};

impl Graph {
    /// Sets parameter `path` (`block.param`, or `block.model.param` for a
    /// nested parameter) to `value`, written in RON.
    ///
    /// ```
    /// # use fpiac::engine::Graph;
    /// # use fpiac::blocks::Gain;
    /// let mut g = Graph::new("g", 0.1, 1.0);
    /// g.add("gain", Gain::new(1.0));
    /// g.set("gain.k", "2.5").unwrap();
    /// assert!(g.set("gain.kk", "2.5").unwrap_err().to_string().contains("did you mean `k`?"));
    /// ```
    ///
    /// A path into a subsystem is dotted (`controller.deformation.lambda_a`);
    /// `rates.NAME` sets the rate of block or subsystem `NAME` (unless the
    /// graph has a block named `rates`).
    pub fn set(&mut self, path: &str, value: &str) -> Result<(), LoadError> {
        self.set_said(path, value, &format!("--set {path}={value}"))
    }

    /// [`Graph::set`], its problems introduced by `said` (where the value
    /// comes from: `--grid NAME: value V`) instead of `--set PATH=VALUE`.
    pub fn set_said(&mut self, path: &str, value: &str, said: &str) -> Result<(), LoadError> {
        self.set_each(&[(path, value, said)])
    }

    /// [`Graph::set`] for each `PATH=VALUE` of `sets` (as `--set` gives
    /// them), reporting every bad one, not only the first; each block is
    /// deserialised once, however many of its parameters are set.
    pub fn set_all(&mut self, sets: &[String]) -> Result<(), LoadError> {
        let mut problems = Vec::new();
        let mut said = Vec::new();
        for (i, s) in sets.iter().enumerate() {
            match s.split_once('=') {
                Some((path, value)) => {
                    let (path, value) = (path.trim(), value.trim());
                    said.push((i, path, value, format!("--set {path}={value}")));
                }
                None => problems.push((
                    i,
                    Problem::new(
                        ProblemKind::Override,
                        &self.source.file,
                        format!("--set {s}: expected BLOCK.PARAM=VALUE"),
                    )
                    .with_help("for example `--set deformation.lambda_a=0.5`"),
                )),
            }
        }
        let each: Vec<(&str, &str, &str)> = said
            .iter()
            .map(|(_, p, v, s)| (*p, *v, s.as_str()))
            .collect();
        // each problem where its value is in `sets`
        let set = self.set_indexed(&each);
        problems.extend(set.into_iter().map(|(j, p)| (said[j].0, p)));
        in_order(problems)
    }

    /// Loads the graph file `path` with the command line's overrides:
    /// every `PATH=VALUE` of `sets` ([`Graph::set_all`]) and the simulated
    /// `duration` and cycle time `dt` when given.
    pub fn load_with(
        path: impl AsRef<std::path::Path>,
        sets: &[String],
        duration: Option<f64>,
        dt: Option<f64>,
    ) -> Result<Graph, LoadError> {
        let mut g = Graph::load(path)?;
        g.set_times(duration, dt)?;
        g.set_all(sets)?;
        Ok(g)
    }

    /// Overrides the simulated `duration` and the cycle time `dt` when
    /// given, as `--duration` and `--dt` do: each must be a positive
    /// finite number (the problem names the option). Nothing is changed
    /// when one is refused.
    pub fn set_times(&mut self, duration: Option<f64>, dt: Option<f64>) -> Result<(), LoadError> {
        let options: Vec<Problem> = [("--duration", duration), ("--dt", dt)]
            .into_iter()
            .filter_map(|(option, v)| option_problem(&self.source.file, option, v?))
            .collect();
        if !options.is_empty() {
            return Err(LoadError { problems: options });
        }
        if let Some(d) = duration {
            self.duration = Some(d);
        }
        if let Some(dt) = dt {
            self.dt = Some(dt);
        }
        Ok(())
    }

    /// Sets each `(path, value, said)` of `sets` as [`Graph::set_said`]
    /// does, in order, patching each block's document and deserialising each
    /// block once (see the module's documentation). Every problem is
    /// returned, in the order of the values that caused them; the values
    /// without one are set.
    pub(crate) fn set_each(&mut self, sets: &[(&str, &str, &str)]) -> Result<(), LoadError> {
        let problems = self.set_indexed(sets);
        in_order(problems)
    }

    /// [`Graph::set_each`]: each problem with the index of its value.
    pub(crate) fn set_indexed(&mut self, sets: &[(&str, &str, &str)]) -> Vec<(usize, Problem)> {
        let file = self.source.file.clone();
        let mut problems: Vec<(usize, Problem)> = Vec::new();
        let mut pending: Vec<Pending> = Vec::new();
        for (i, &(path, value, said)) in sets.iter().enumerate() {
            let err = |msg: String| said_problem(&file, said, msg);
            let (block, param) = match self.locate("", path, value) {
                Ok(None) => continue,
                Ok(Some(found)) => found,
                Err((msg, help)) => {
                    let mut e = err(msg);
                    e.problems[0].help = help;
                    problems.extend(e.problems.into_iter().map(|p| (i, p)));
                    continue;
                }
            };
            let k = match pending.iter().position(|p| p.block == block) {
                Some(k) => k,
                None => {
                    pending.push(Pending {
                        block,
                        doc: None,
                        exact: true,
                        applied: Vec::new(),
                    });
                    pending.len() - 1
                }
            };
            let p = &mut pending[k];
            let Some(target) = self.block_mut(&p.block) else {
                continue;
            };
            if !p.exact {
                // the last value left parts that no current node guided:
                // the block first, then its document again
                p.commit(target, &file, sets, &mut problems);
            }
            let doc = match p.doc.take() {
                Some(doc) => doc,
                None => match to_node(&**target) {
                    Ok(doc) => doc,
                    Err(e) => {
                        let e = err(format!("cannot serialise the block: {e}"));
                        problems.extend(e.problems.into_iter().map(|p| (i, p)));
                        continue;
                    }
                },
            };
            let param = in_document(&**target, &param);
            let doc = p.doc.insert(doc);
            match patch(doc, &p.block, &**target, &param, value, &err) {
                Ok(exact) => {
                    p.applied.push((i, param));
                    p.exact = exact;
                }
                Err(e) => problems.extend(e.problems.into_iter().map(|p| (i, p))),
            }
        }
        for mut p in pending {
            if let Some(target) = self.block_mut(&p.block) {
                p.commit(target, &file, sets, &mut problems);
            }
        }
        problems
    }

    /// Where `path` (what is left below `prefix`) is: `(block, param)`, the
    /// block by its dotted path from this graph; None for a rate, which is
    /// set here to `value`. On failure: the message and its help.
    fn locate(
        &mut self,
        prefix: &str,
        path: &str,
        value: &str,
    ) -> Result<Option<(String, String)>, Refusal> {
        let Some((name, param)) = path.split_once('.') else {
            return Err(("the path must be `block.param`".into(), None));
        };
        if name == "rates" && self.node("rates").is_none() {
            return self
                .set_rate(param, value)
                .map(|()| None)
                .map_err(|m| (m, None));
        }
        let Some(slot) = self.blocks.iter_mut().find(|b| b.name == name) else {
            let names: Vec<&str> = self.blocks.iter().map(|b| b.name.as_str()).collect();
            let msg = format!(
                "unknown block `{prefix}{name}` (the blocks{} are: {})",
                if prefix.is_empty() {
                    String::new()
                } else {
                    format!(" of subsystem `{}`", prefix.trim_end_matches('.'))
                },
                names.join(", ")
            );
            let help = closest(name, names.iter().copied())
                .map(|c| format!("did you mean `{prefix}{c}`?"));
            return Err((msg, help));
        };
        match &mut slot.node {
            Node::Subsystem(sub) => sub.graph.locate(&format!("{prefix}{name}."), param, value),
            Node::Block(_) => Ok(Some((format!("{prefix}{name}"), param.to_string()))),
        }
    }

    /// The block at dotted `path` (as [`Graph::locate`] gives it).
    fn block_mut(&mut self, path: &str) -> Option<&mut Box<dyn Block>> {
        let (name, rest) = match path.split_once('.') {
            Some((name, rest)) => (name, Some(rest)),
            None => (path, None),
        };
        let slot = self.blocks.iter_mut().find(|b| b.name == name)?;
        match (&mut slot.node, rest) {
            (Node::Subsystem(sub), Some(rest)) => sub.graph.block_mut(rest),
            (Node::Block(b), None) => Some(b),
            _ => None,
        }
    }

    /// Sets the rate of block or subsystem `name` to the integer `value`.
    fn set_rate(&mut self, name: &str, value: &str) -> Result<(), String> {
        let every: i64 = value.trim().parse().map_err(|_| {
            format!("a rate is an integer number of base cycles (>= 1), got `{value}`")
        })?;
        if self.node(name).is_none() {
            let names: Vec<&str> = self.blocks.iter().map(|b| b.name.as_str()).collect();
            return Err(format!(
                "rates: unknown block `{name}` (the blocks are: {})",
                names.join(", ")
            ));
        }
        match self.rates.iter_mut().find(|r| r.block == name) {
            Some(r) => r.every = every,
            None => self.rates.push(Rate {
                block: name.to_string(),
                every,
            }),
        }
        Ok(())
    }
}

/// The node at dotted `path` in `tree`, stepping through one-entry maps
/// (type tags such as `{"Gain": (...)}`) transparently. On failure: the
/// path segment not found and the names available there.
fn find<'a>(
    root: &'a mut tree::Node,
    path: &str,
) -> Result<&'a mut tree::Node, (String, Vec<String>)> {
    let mut node = root;
    for seg in path.split('.') {
        loop {
            let names: Vec<String> = node.entries_mut().into_iter().map(|e| e.0).collect();
            if let Some(i) = names.iter().position(|n| n == seg) {
                node = entry(node, i);
                break;
            }
            if node.is_tag() {
                node = entry(node, 0);
                continue;
            }
            return Err((seg.to_string(), names));
        }
    }
    Ok(node)
}

/// The value of entry `i` of a struct or a map.
fn entry(node: &mut tree::Node, i: usize) -> &mut tree::Node {
    node.entries_mut().swap_remove(i).1
}

/// The problems, in the order of the indices of the values that caused
/// them; Ok when there is none.
fn in_order(mut problems: Vec<(usize, Problem)>) -> Result<(), LoadError> {
    if problems.is_empty() {
        return Ok(());
    }
    problems.sort_by_key(|p| p.0);
    Err(LoadError {
        problems: problems.into_iter().map(|p| p.1).collect(),
    })
}

/// Why a path names no block: the message and its help.
type Refusal = (String, Option<String>);

/// What kind of value `n` is, in words, for the nodes whose kind a new
/// value must keep (None: any).
fn node_shape(n: &tree::Node) -> Option<&'static str> {
    Some(match n {
        tree::Node::Bool(_) => "a boolean",
        tree::Node::I64(_) | tree::Node::U64(_) => "an integer",
        tree::Node::F64(_) => "a number",
        tree::Node::Char(_) => "a character",
        tree::Node::Str(_) => "a string",
        tree::Node::None | tree::Node::Some(_) => "an option",
        tree::Node::Unit | tree::Node::UnitVariant(..) => "a name",
        tree::Node::Seq(_) => "a list",
        tree::Node::Struct(..) | tree::Node::Map(_) => "a map or struct",
        _ => return None,
    })
}

/// What kind of RON value `v` is, in words.
fn shape(v: &ron::Value) -> &'static str {
    use ron::Value;
    match v {
        Value::Bool(_) => "a boolean",
        Value::Char(_) => "a character",
        Value::Map(_) => "a map or struct",
        Value::Number(n) if !matches!(n, ron::Number::F64(_) | ron::Number::F32(_)) => "an integer",
        Value::Number(_) => "a number",
        Value::Option(_) => "an option",
        Value::String(_) => "a string",
        Value::Bytes(_) => "bytes",
        Value::Seq(_) => "a list",
        Value::Unit => "a name",
    }
}

/// Whether a parameter that is `was` takes a value that is `now` (a number
/// takes an integer).
fn fits(was: &str, now: &str) -> bool {
    was == now || (was == "a number" && now == "an integer")
}

/// The sets of one call on one block ([`Graph::set_each`]): its document,
/// patched by the values `applied` (their index in the call's sets and the
/// parameter) since the block was last deserialised.
struct Pending {
    /// The block's dotted path.
    block: String,
    /// Its document, once made.
    doc: Option<tree::Node>,
    /// Whether the last value patched into it was read exactly: every part
    /// of it guided by the node it replaced ([`tree::read`]).
    exact: bool,
    /// The values patched in since the block was last deserialised: their
    /// index in the call's sets and the parameter.
    applied: Vec<(usize, String)>,
}

impl Pending {
    /// Deserialises `target`, this block, from the document; when it cannot
    /// be, sets the values one at a time as [`Graph::set`] would, each
    /// problem at the index of its value. The document is dropped (made
    /// again from the block when needed).
    fn commit(
        &mut self,
        target: &mut Box<dyn Block>,
        file: &str,
        sets: &[(&str, &str, &str)],
        problems: &mut Vec<(usize, Problem)>,
    ) {
        let doc = self.doc.take();
        self.exact = true;
        let applied = std::mem::take(&mut self.applied);
        let Some(doc) = doc.filter(|_| !applied.is_empty()) else {
            return;
        };
        if let Ok(block) = deserialise(doc) {
            *target = block;
            return;
        }
        for (i, param) in applied {
            let (_, value, said) = sets[i];
            let err = |msg: String| said_problem(file, said, msg);
            match remade(&**target, &self.block, &[(&param, value, &err)]) {
                Ok(block) => *target = block,
                Err(e) => problems.extend(e.problems.into_iter().map(|p| (i, p))),
            }
        }
    }
}

/// A problem of `file` introduced by `said`.
/// The problem of a time given on the command line (`--dt`, `--duration`):
/// it must be a finite number of seconds > 0. Named by its option, since
/// the file's line is not where it came from.
fn option_problem(file: &str, option: &str, v: f64) -> Option<Problem> {
    let msg = if v.is_nan() || v <= 0.0 {
        format!("{option}: must be > 0, got {v}")
    } else if v.is_infinite() {
        format!("{option}: must be a finite number of seconds, got {v}")
    } else {
        return None;
    };
    let help = if option == "--dt" {
        "the paper's cycle time is `--dt 0.001` (s)"
    } else {
        "for example `--duration 10` (s)"
    };
    Some(Problem::new(ProblemKind::Override, file, msg).with_help(help))
}

fn said_problem(file: &str, said: &str, msg: String) -> LoadError {
    LoadError::single(Problem::new(
        ProblemKind::Override,
        file,
        format!("{said}: {msg}"),
    ))
}

/// The error of one value: a problem made from its message.
pub(crate) type ErrorOf<'a> = &'a dyn Fn(String) -> LoadError;

/// Block `base`, named `name`, made anew with each `(param, value, err)`
/// of `sets` (`param` as `k` or `model.m1`, `value` in RON): its document
/// made, patched by each value in turn ([`patch`]) and the block
/// deserialised once. A problem is made by the `err` of its value (of the
/// last one for what the block's deserialiser refuses).
pub(crate) fn remade(
    base: &dyn Block,
    name: &str,
    sets: &[(&str, &str, ErrorOf<'_>)],
) -> Result<Box<dyn Block>, LoadError> {
    let type_name = base.typetag_name();
    let Some(&(last, _, last_err)) = sets.last() else {
        return Ok(base.clone_box());
    };
    let mut doc =
        to_node(base).map_err(|e| last_err(format!("cannot serialise the block: {e}")))?;
    for &(param, value, err) in sets {
        patch(&mut doc, name, base, &in_document(base, param), value, err)?;
    }
    deserialise(doc).map_err(|e| last_err(bad_value(last, name, type_name, &e)))
}

/// Where parameter `param` of `block` (dotted, as an override names it)
/// is in the block's document: its first name replaced by the block's
/// [`Block::param_path`] for it, if it gives one.
fn in_document(block: &dyn Block, param: &str) -> String {
    let (first, rest) = match param.split_once('.') {
        Some((first, rest)) => (first, Some(rest)),
        None => (param, None),
    };
    match (block.param_path(first), rest) {
        (Some(path), Some(rest)) => format!("{path}.{rest}"),
        (Some(path), None) => path,
        (None, _) => param.to_string(),
    }
}

/// Replaces parameter `param` of `doc`, the document of block `name`
/// (`block`, as it was before), by `value` read from RON guided by its current node
/// ([`tree::read`]): whether it was read exactly. The value must be of the
/// parameter's kind (a number, a list, a name, ...).
fn patch(
    doc: &mut tree::Node,
    name: &str,
    block: &dyn Block,
    param: &str,
    value: &str,
    err: &dyn Fn(String) -> LoadError,
) -> Result<bool, LoadError> {
    let type_name = block.typetag_name();
    let not_ron = |e: ron::Error| err(format!("the value is not valid RON: {e}"));
    let at = match find(doc, param) {
        Ok(at) => at,
        Err((seg, mut keys)) => {
            // at the top, the parameters kept elsewhere in the document too
            if param.split('.').next() == Some(seg.as_str()) {
                keys.extend(block.named_params());
            }
            // a value that is no RON at all says so first
            if let Err(e) = crate::engine::text::ron::ron_options().from_str::<ron::Value>(value) {
                return Err(not_ron(e.code));
            }
            let mut e = err(format!(
                "block `{name}` ({type_name}) has no parameter `{seg}`; its parameters are: {}",
                keys.join(", ")
            ));
            if let Some(c) = closest(&seg, keys.iter().map(String::as_str)) {
                e.problems[0].help = Some(format!("did you mean `{c}`?"));
            }
            return Err(e);
        }
    };
    let was = node_shape(at);
    let refuse = |was: &str, now: &str, at: &tree::Node| {
        let old = ron::to_string(at).unwrap_or_default();
        err(format!(
            "`{param}` of block `{name}` ({type_name}) takes {was} (it is `{old}`), got {now}"
        ))
    };
    match tree::read(value, at) {
        Ok(r) => {
            if let Some(was) = was
                && !fits(was, r.shape)
            {
                return Err(refuse(was, r.shape, at));
            }
            *at = r.node;
            Ok(r.exact)
        }
        // why, in the words of the whole text: not RON, of another kind,
        // or what ron said
        Err(e) => match crate::engine::text::ron::ron_options().from_str::<ron::Value>(value) {
            Err(syntax) => Err(not_ron(syntax.code)),
            Ok(v) => match was {
                Some(was) if !fits(was, shape(&v)) => Err(refuse(was, shape(&v), at)),
                _ => Err(err(bad_value(param, name, type_name, &e))),
            },
        },
    }
}

/// The block deserialised from its document `doc`.
fn deserialise(doc: tree::Node) -> Result<Box<dyn Block>, ron::Error> {
    #[cfg(test)]
    tests::DESERIALISED.with(|n| n.set(n.get() + 1));
    from_node(std::marker::PhantomData::<Box<dyn Block>>, doc)
}

/// The message of a value that the block's deserialiser refused.
fn bad_value(param: &str, name: &str, type_name: &str, e: &ron::Error) -> String {
    format!("bad value for `{param}` of block `{name}` ({type_name}): {e}")
}

#[cfg(test)]
mod tests {
    use crate::blocks::{Constant, Gain};
    use crate::engine::Graph;
    use std::cell::Cell;

    thread_local! {
        /// Blocks deserialised from a document on this thread.
        pub(super) static DESERIALISED: Cell<usize> = const { Cell::new(0) };
    }

    fn deserialised() -> usize {
        DESERIALISED.with(Cell::get)
    }

    /// Every value of one call on one block patches its document: the block
    /// is deserialised once, and the last value is the one kept.
    #[test]
    fn a_block_set_several_times_in_one_call_is_deserialised_once() {
        let mut g = Graph::new("g", 0.1, 1.0);
        g.add("one", Constant::new(vec![1.0]))
            .add("gain", Gain::new(1.0));
        let n = deserialised();
        g.set_all(&[
            "gain.k=2".into(),
            "gain.k=3.5".into(),
            "one.value=[2.0]".into(),
        ])
        .unwrap();
        assert_eq!(deserialised() - n, 2, "once per block");
        let gain = ron::to_string(&g.block("gain").unwrap()).unwrap();
        assert_eq!(gain, "{\"Gain\":(k:3.5)}");
        // bad values among good ones: the others are kept, each problem is
        // the bad one's, as if each had been set alone, in the order given
        let e = g
            .set_all(&[
                "gain.k=4".into(),
                "one.value=x".into(),
                "oops".into(),
                "gain.kk=1".into(),
            ])
            .unwrap_err();
        let messages: Vec<&str> = e.problems.iter().map(|p| p.message.as_str()).collect();
        assert_eq!(messages.len(), 3, "{messages:?}");
        assert!(
            messages[0]
                .starts_with("--set one.value=x: `value` of block `one` (Constant) takes a list")
        );
        assert_eq!(messages[1], "--set oops: expected BLOCK.PARAM=VALUE");
        assert!(
            messages[2].starts_with("--set gain.kk=1: block `gain` (Gain) has no parameter `kk`")
        );
        let gain = ron::to_string(&g.block("gain").unwrap()).unwrap();
        assert_eq!(gain, "{\"Gain\":(k:4.0)}");
    }
}
