//! `--set BLOCK.PARAM=RON_VALUE`: changing any parameter of any block
//! through serde, with no per-block code. The block is serialised to RON,
//! the parameter's value replaced in that text, and the block deserialised
//! again, so every check of a graph file applies to the new value as well.
//! (The text is patched rather than a `ron::Value` tree because `Value`
//! forgets the names of unit enum variants such as `kind: Position`.)

use super::block::Block;
use super::error::{LoadError, Problem, closest};
use super::graph::{Graph, Node};
use serde::de::DeserializeSeed as _;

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
        let file = self.source.file.clone();
        self.set_within(path, "", path, value, &file)
    }

    /// [`Graph::set`] of `path` (what is left of `full` below `prefix`).
    fn set_within(
        &mut self,
        full: &str,
        prefix: &str,
        path: &str,
        value: &str,
        file: &str,
    ) -> Result<(), LoadError> {
        let err = |msg: String| {
            LoadError::single(Problem::new(file, format!("--set {full}={value}: {msg}")))
        };
        let Some((name, param)) = path.split_once('.') else {
            return Err(err("the path must be `block.param`".into()));
        };
        if name == "rates" && self.node("rates").is_none() {
            return self.set_rate(param, value).map_err(err);
        }
        let names: Vec<String> = self.blocks.iter().map(|b| b.name.clone()).collect();
        let Some(slot) = self.blocks.iter_mut().find(|b| b.name == name) else {
            let mut e = err(format!(
                "unknown block `{prefix}{name}` (the blocks{} are: {})",
                if prefix.is_empty() {
                    String::new()
                } else {
                    format!(" of subsystem `{}`", prefix.trim_end_matches('.'))
                },
                names.join(", ")
            ));
            if let Some(c) = closest(name, names.iter().map(String::as_str)) {
                e.problems[0].help = Some(format!("did you mean `{prefix}{c}`?"));
            }
            return Err(e);
        };
        let target: &mut Box<dyn Block> = match &mut slot.node {
            Node::Subsystem(sub) => {
                let prefix = format!("{prefix}{name}.");
                return sub.graph.set_within(full, &prefix, param, value, file);
            }
            Node::Block(b) => b,
        };
        let name = format!("{prefix}{name}");
        let mut text = ron::to_string(&*target)
            .map_err(|e| err(format!("cannot serialise the block: {e}")))?;
        let new_value = match ron::from_str::<ron::Value>(value) {
            Ok(v) => v,
            Err(e) => return Err(err(format!("the value is not valid RON: {}", e.code))),
        };
        let type_name = target.typetag_name();
        let (a, b) = value_span(&text, param).map_err(|(seg, keys)| {
            let mut e = err(format!(
                "block `{name}` ({type_name}) has no parameter `{seg}`; its parameters are: {}",
                keys.join(", ")
            ));
            if let Some(c) = closest(&seg, keys.iter().map(String::as_str)) {
                e.problems[0].help = Some(format!("did you mean `{c}`?"));
            }
            e
        })?;
        let old = text[a..b].to_string();
        if let Ok(old_value) = ron::from_str::<ron::Value>(&old) {
            let (was, now) = (shape(&old_value), shape(&new_value));
            if was != now && !(was == "a number" && now == "an integer") {
                return Err(err(format!(
                    "`{param}` of block `{name}` ({type_name}) takes {was} (it is `{old}`), got {now}"
                )));
            }
        }
        text.replace_range(a..b, value);
        let options = ron::Options::default()
            .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME);
        let block: Box<dyn Block> = ron::Deserializer::from_str_with_options(&text, &options)
            .map_err(|e| err(format!("the value is not valid RON: {e}")))
            .and_then(|mut de| {
                std::marker::PhantomData::<Box<dyn Block>>
                    .deserialize(&mut de)
                    .map_err(|e| {
                        err(format!(
                            "bad value for `{param}` of block `{name}` ({type_name}): {e}"
                        ))
                    })
            })?;
        *target = block;
        Ok(())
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
        match self.rates.iter_mut().find(|(n, _)| n == name) {
            Some(r) => r.1 = every,
            None => self.rates.push((name.to_string(), every)),
        }
        Ok(())
    }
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

/// Byte span of the value at dotted `path` in compact RON `text` (as
/// `ron::to_string` writes it), stepping through one-entry type tags
/// (`{"Gain":(...)}`, `{"CoupledSprings":(...)}`) transparently. On failure:
/// the path segment not found and the names available there.
fn value_span(text: &str, path: &str) -> Result<(usize, usize), (String, Vec<String>)> {
    let b = text.as_bytes();
    let mut span = (0, skip_value(b, 0));
    for seg in path.split('.') {
        loop {
            let entries = entries(b, span.0);
            if let Some(e) = entries.iter().find(|e| e.0 == seg) {
                span = (e.1, e.2);
                break;
            }
            // a one-entry map is a type tag: look inside it
            if b.get(span.0) == Some(&b'{') && entries.len() == 1 {
                span = (entries[0].1, entries[0].2);
                continue;
            }
            return Err((seg.to_string(), entries.into_iter().map(|e| e.0).collect()));
        }
    }
    Ok(span)
}

/// The entries of the struct `( name: v, ...)` or map `{"k": v, ...}`
/// starting at `open`: `(name, value start, value end)`.
fn entries(b: &[u8], open: usize) -> Vec<(String, usize, usize)> {
    let mut out = Vec::new();
    let (Some(&o), true) = (b.get(open), true) else {
        return out;
    };
    let close = match o {
        b'(' => b')',
        b'{' => b'}',
        _ => return out,
    };
    let mut i = open + 1;
    while i < b.len() && b[i] != close {
        let key_end = skip_value(b, i);
        let key = String::from_utf8_lossy(&b[i..key_end])
            .trim_matches('"')
            .to_string();
        if b.get(key_end) != Some(&b':') {
            return Vec::new(); // a tuple or a list: no names
        }
        let v = key_end + 1;
        let v_end = skip_value(b, v);
        out.push((key, v, v_end));
        i = v_end;
        if b.get(i) == Some(&b',') {
            i += 1;
        }
    }
    out
}

/// The end of the value (or key) starting at `i`.
fn skip_value(b: &[u8], mut i: usize) -> usize {
    let mut depth = 0usize;
    while i < b.len() {
        match b[i] {
            b'"' => {
                i += 1;
                while i < b.len() && b[i] != b'"' {
                    i += if b[i] == b'\\' { 2 } else { 1 };
                }
            }
            b'(' | b'[' | b'{' => depth += 1,
            b')' | b']' | b'}' => {
                if depth == 0 {
                    return i;
                }
                depth -= 1;
                if depth == 0 {
                    return i + 1;
                }
            }
            b',' | b':' if depth == 0 => return i,
            _ => {}
        }
        i += 1;
    }
    i
}
