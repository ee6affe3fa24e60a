//! `--set BLOCK.PARAM=RON_VALUE`: changing any parameter of any block
//! through serde, with no per-block code. The block is serialised to a RON
//! value, the parameter replaced, and the block deserialised again, so every
//! check of a graph file applies to the new value as well.

use super::block::Block;
use super::error::{LoadError, Problem, closest};
use super::graph::Graph;
use ron::Value;
use serde::Deserialize;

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
    pub fn set(&mut self, path: &str, value: &str) -> Result<(), LoadError> {
        let file = self.source.file.clone();
        let err = |msg: String| LoadError::single(Problem::new(&file, format!("--set {path}={value}: {msg}")));
        let Some((name, param)) = path.split_once('.') else {
            return Err(err("the path must be `block.param`".into()));
        };
        let Some(slot) = self.blocks.iter_mut().find(|b| b.name == name) else {
            let names: Vec<&str> = self.blocks.iter().map(|b| b.name.as_str()).collect();
            let mut e = err(format!("unknown block `{name}` (the blocks are: {})", names.join(", ")));
            if let Some(c) = closest(name, names.iter().copied()) {
                e.problems[0].help = Some(format!("did you mean `{c}`?"));
            }
            return Err(e);
        };
        let text = ron::to_string(&slot.block).map_err(|e| err(format!("cannot serialise the block: {e}")))?;
        let mut tree: Value =
            ron::from_str(&text).map_err(|e| err(format!("cannot read the block back: {e}")))?;
        let new: Value = ron::from_str(value)
            .map_err(|e| err(format!("the value is not valid RON: {}", e.code)))?;
        let type_name = slot.block.typetag_name();
        let target = find(&mut tree, param).map_err(|(seg, keys)| {
            let mut e = err(format!(
                "block `{name}` ({type_name}) has no parameter `{seg}`; its parameters are: {}",
                keys.join(", ")
            ));
            if let Some(c) = closest(&seg, keys.iter().map(String::as_str)) {
                e.problems[0].help = Some(format!("did you mean `{c}`?"));
            }
            e
        })?;
        *target = new;
        let block = Box::<dyn Block>::deserialize(tree)
            .map_err(|e| err(format!("bad value for `{param}` of block `{name}` ({type_name}): {e}")))?;
        slot.block = block;
        Ok(())
    }
}

fn keys(v: &Value) -> Vec<String> {
    match v {
        Value::Map(m) => m
            .iter()
            .filter_map(|(k, _)| match k {
                Value::String(s) => Some(s.clone()),
                _ => None,
            })
            .collect(),
        _ => Vec::new(),
    }
}

/// The value at a dotted path, stepping through one-entry type tags
/// (`{"Gain": (...)}`, `{"CoupledSprings": (...)}`) transparently.
fn find<'v>(v: &'v mut Value, path: &str) -> Result<&'v mut Value, (String, Vec<String>)> {
    let mut cur = v;
    for seg in path.split('.') {
        cur = step(cur, seg)?;
    }
    Ok(cur)
}

fn step<'v>(v: &'v mut Value, seg: &str) -> Result<&'v mut Value, (String, Vec<String>)> {
    let key = Value::String(seg.to_string());
    let ks = keys(v);
    let Value::Map(m) = v else {
        return Err((seg.to_string(), ks));
    };
    if ks.iter().any(|k| k == seg) {
        return m.get_mut(&key).ok_or((seg.to_string(), ks));
    }
    if m.len() == 1 {
        let inner = m.values_mut().next().ok_or_else(|| (seg.to_string(), Vec::new()))?;
        if matches!(inner, Value::Map(_)) {
            return step(inner, seg);
        }
    }
    Err((seg.to_string(), ks))
}
