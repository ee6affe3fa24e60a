//! `--plots`: checking a graph's `plots` section before a run and making
//! sure its signals are recorded.

use fpiac::engine::{Graph, LoadError, Problem};
use fpiac::plot::{Format, PlotSpec};

/// The formats `fpiac run --plots` writes.
pub const FORMATS: [Format; 2] = [Format::Png, Format::Svg];

/// The text with its comments (`// ...`, `/* ... */`, nested) blanked
/// out, byte for byte (newlines kept), so that a search in it finds no
/// text inside a comment and its offsets are the original's.
fn without_comments(text: &str) -> String {
    let b = text.as_bytes();
    let mut out = b.to_vec();
    let (mut i, mut quoted, mut depth) = (0, false, 0usize);
    let blank = |out: &mut Vec<u8>, i: usize| {
        if out[i] != b'\n' {
            out[i] = b' ';
        }
    };
    while i < b.len() {
        let next = b.get(i + 1).copied();
        if depth > 0 {
            if b[i] == b'*' && next == Some(b'/') {
                depth -= 1;
                blank(&mut out, i);
                blank(&mut out, i + 1);
                i += 2;
                continue;
            }
            if b[i] == b'/' && next == Some(b'*') {
                depth += 1;
                blank(&mut out, i);
                blank(&mut out, i + 1);
                i += 2;
                continue;
            }
            blank(&mut out, i);
        } else if quoted {
            if b[i] == b'\\' {
                i += 1;
            } else if b[i] == b'"' {
                quoted = false;
            }
        } else if b[i] == b'"' {
            quoted = true;
        } else if b[i] == b'/' && next == Some(b'/') {
            while i < b.len() && b[i] != b'\n' {
                blank(&mut out, i);
                i += 1;
            }
            continue;
        } else if b[i] == b'/' && next == Some(b'*') {
            depth = 1;
            blank(&mut out, i);
            blank(&mut out, i + 1);
            i += 2;
            continue;
        }
        i += 1;
    }
    // only ASCII bytes were replaced, by ASCII spaces
    String::from_utf8(out).unwrap_or_default()
}

/// The line of the `nth` (from 0) `file: "<name>"` of the graph's text,
/// comments left out.
fn plot_line(graph: &Graph, name: &str, nth: usize) -> Option<usize> {
    let text = without_comments(graph.source.text.as_deref()?);
    let quoted = format!("\"{name}\"");
    let at = text
        .match_indices(&quoted)
        .filter(|(at, _)| {
            let before = text[..*at].trim_end();
            before
                .strip_suffix(':')
                .is_some_and(|b| b.trim_end().ends_with("file"))
        })
        .nth(nth)?
        .0;
    Some(text[..at].matches('\n').count() + 1)
}

/// Checks the `plots` section against every signal the graph has, adds
/// the plotted signals to a restricted `log`, and returns the panels. Errors
/// name the plot and list the graph's columns.
pub fn prepare(graph: &mut Graph) -> Result<Vec<PlotSpec>, LoadError> {
    let plots = fpiac::plot::plots_of(graph)?;
    if plots.is_empty() {
        return Err(LoadError::single(
            Problem::new(&graph.source.file, "`--plots`: the graph has no `plots` section")
                .with_help("add `plots: [(file: ..., title: ..., signals: [...], y_label: ...)]`; see `fpiac::plot::PlotSpec`"),
        ));
    }
    let mut all = graph.clone();
    all.log = None;
    let sim = all.build()?;
    let columns = sim.log().columns();
    let mut problems = Vec::new();
    for (k, p) in plots.iter().enumerate() {
        // the how-manieth plot of this file name: its own line, not the first's
        let nth = plots[..k].iter().filter(|q| q.file == p.file).count();
        if let Err(m) = p.lines(columns) {
            problems.push(graph.source.at_line(plot_line(graph, &p.file, nth), m));
        }
        if nth > 0
            && !problems
                .iter()
                .any(|q: &Problem| q.message.contains("twice"))
        {
            problems.push(graph.source.at_line(
                plot_line(graph, &p.file, nth),
                format!("plot `{}`: the file name is used twice", p.file),
            ));
        }
    }
    if !problems.is_empty() {
        return Err(LoadError { problems });
    }
    if graph.log.is_some() {
        // record what the panels draw, unless the log has it already
        let logged = graph.build()?;
        let have = logged.log().columns();
        let covered = |s: &str| {
            have.iter()
                .any(|c| c == s || c.strip_prefix(s).is_some_and(|r| r.starts_with('[')))
        };
        let missing: Vec<String> = plots
            .iter()
            .flat_map(|p| p.signals.iter())
            .filter(|s| !covered(s))
            .cloned()
            .collect();
        if let Some(log) = &mut graph.log {
            for s in missing {
                if !log.contains(&s) {
                    log.push(s);
                }
            }
        }
    }
    Ok(plots)
}
