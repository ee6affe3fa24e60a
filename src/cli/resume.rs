//! `fpiac sweep --resume`: the key of a sweep in its journal, the journal
//! to append to (new, or the one an interrupted run left), and the command
//! line that resumes.

use super::error::CliError;
use super::sweep::Job;
use fpiac::engine::Graph;
use fpiac::run::manifest::describe;
use fpiac::sweep::{Journal, fingerprint};
use std::path::Path;

/// The key of a sweep in its journal: a hash of the graph file's bytes, of
/// the loaded graph (every block's parameters, subsystems' included, the
/// wires and settings) and of every option that changes the rows.
pub fn sweep_key(job: &Job<'_>, graph: &Graph) -> Result<String, CliError> {
    let g = &job.graph;
    let bytes = std::fs::read(&g.graph).map_err(|source| CliError::io("read", &g.graph, source))?;
    let mut loaded = String::new();
    describe(graph, &mut loaded);
    let mut parts: Vec<Vec<u8>> = vec![env!("CARGO_PKG_VERSION").into(), bytes, loaded.into()];
    parts.extend(job.grid.iter().map(|a| format!("grid {a}").into_bytes()));
    parts.extend(g.set.iter().map(|a| format!("set {a}").into_bytes()));
    parts.push(format!("duration {:?} dt {:?}", g.duration, g.dt).into_bytes());
    parts.push(format!("settle {:?} shard {:?}", job.opts.settle, job.opts.shard).into_bytes());
    Ok(fingerprint(parts.iter().map(Vec::as_slice)))
}

/// What to do with the journal of an interrupted run.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Resume {
    /// Refuse to start while one exists (`fpiac sweep` without `--resume`).
    Off,
    /// Continue from it (`--resume`); note when there is none.
    On,
    /// Continue from it if there is one, silently (`fpiac figures`).
    Auto,
}

/// The command line to resume: this one with `--resume`.
pub fn resume_command() -> String {
    let mut args: Vec<String> = std::env::args().collect();
    if !args.iter().any(|a| a == "--resume") {
        args.push("--resume".into());
    }
    args.iter()
        .map(|a| {
            if a.chars()
                .all(|c| c.is_alphanumeric() || "-_./=:,".contains(c))
            {
                a.clone()
            } else {
                format!("'{}'", a.replace('\'', "'\\''"))
            }
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// The journal to append to and the rows it already holds: a new one, or
/// (`resume`) the one left by an interrupted run of the same sweep.
pub fn open_journal(
    path: &Path,
    key: &str,
    header: &[String],
    resume: Resume,
) -> Result<(Journal, Vec<Vec<String>>), CliError> {
    let exists = path.exists();
    if exists && resume == Resume::Off {
        return Err(CliError::Input(format!(
            "`{}` holds the finished runs of an interrupted sweep\n  help: add `--resume` to continue it, or delete the file to start over",
            path.display()
        )));
    }
    if exists {
        let (j, rows) = Journal::resume(path, key, header)?;
        errln!(
            "resuming: {} already done ({})",
            super::count(rows.len(), "run"),
            path.display()
        );
        return Ok((j, rows));
    }
    if resume == Resume::On {
        errln!(
            "note: no journal `{}`: nothing to resume, running the whole sweep",
            path.display()
        );
    }
    Journal::create(path, key, header)
        .map(|j| (j, Vec::new()))
        .map_err(|e| CliError::write(path, e))
}
