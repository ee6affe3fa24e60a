//! `fpiac sweep`: run a graph over a grid of parameters in parallel, write
//! `sweep.csv`, optionally a stability map; `fpiac sweep merge` joins the
//! outputs of shards.

use super::error::{CliError, finish};
use super::resume::{Resume, open_journal, resume_command};
use super::{GraphArgs, count, load_with};
use clap::Subcommand;
use clap::builder::PossibleValuesParser;
use fpiac::engine::Graph;
use fpiac::plot::Format;
use fpiac::progress::sweep_bar;
use fpiac::run::manifest::{Manifest, describe, fingerprint, guard, manifest_path, overrides};
use fpiac::run::{signal_exit_code, signal_name, signals};
use fpiac::sweep::{
    Axis, Ended, Grid, METRIC_NAMES, MapSpec, Outcome, ScaleKind, Shard, Status, SweepOptions,
    SweepTable, check_points, header, journal_path, render_map, run_points, shard_len,
};
use std::collections::HashSet;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// `fpiac sweep` arguments.
#[derive(clap::Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct SweepArgs {
    #[command(subcommand)]
    command: Option<SweepCommand>,
    /// The RON graph file.
    #[arg(required = true)]
    graph: Option<PathBuf>,
    /// A grid axis (repeatable; the runs are the Cartesian product):
    /// `BLOCK.PARAM=START:STOP:COUNT` (COUNT evenly spaced values, both ends
    /// included), `BLOCK.PARAM=[V1,V2,...]` (RON values), or a variable
    /// `NAME=...` used as `{NAME}` in `--set` values.
    #[arg(long = "grid", value_name = "NAME=VALUES", required = true)]
    grid: Vec<String>,
    /// Set a parameter for every run: BLOCK.PARAM=RON_VALUE (repeatable);
    /// `{NAME}` in the value is replaced by the grid variable NAME.
    #[arg(long = "set", value_name = "BLOCK.PARAM=VALUE")]
    set: Vec<String>,
    /// Override the simulated duration (s).
    #[arg(long, allow_negative_numbers = true)]
    duration: Option<f64>,
    /// Override the cycle time (s).
    #[arg(long, allow_negative_numbers = true)]
    dt: Option<f64>,
    /// Tracking error metrics ignore t < SETTLE (s).
    #[arg(long, default_value_t = 3.0, allow_negative_numbers = true)]
    settle: f64,
    /// Output folder (default `out/<graph name>/sweep`).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Run only slice I of N (0-based): the grid indices i with i % N == I.
    #[arg(long, value_name = "I/N")]
    shard: Option<String>,
    /// Number of threads (default: one per core).
    #[arg(long, allow_negative_numbers = true)]
    threads: Option<usize>,
    /// Continue an interrupted sweep from its journal
    /// (`<output>.journal`), with the same graph, grid and options.
    #[arg(long)]
    resume: bool,
    /// Run the grid even if some of its points are invalid (they get the
    /// status `invalid` in sweep.csv). Without it, the points are checked
    /// before the first run (every point of a grid of up to 2048, a sample
    /// of a larger one: see docs/SWEEPS.md) and an invalid one refuses the
    /// sweep (exit 2), listing the invalid points.
    #[arg(long)]
    allow_invalid: bool,
    /// Replace an earlier sweep's CSV in the output folder. Without it, a
    /// `sweep.csv` from another sweep (per its `sweep.manifest.ron`) is
    /// refused (exit 2); the same sweep again replaces it.
    #[arg(long)]
    overwrite: bool,
    #[command(flatten)]
    map: MapArgs,
}

/// `--map` and `--metric`.
#[derive(clap::Args)]
struct MapArgs {
    /// Draw a stability map (PNG, SVG) over two swept axes: `--map X,Y`,
    /// where X and Y are two names given to `--grid` (every other axis must
    /// have one value); checked before the first run. `fpiac sweep merge
    /// FILE... --out F --map X,Y` redraws a map from existing sweep.csv
    /// files without running anything.
    #[arg(long, value_name = "X,Y")]
    map: Option<String>,
    /// The metric of the map.
    #[arg(long, default_value = "rms_error", value_parser = PossibleValuesParser::new(METRIC_NAMES))]
    metric: String,
    /// The map's colour scale: `percentile` (a value's colour is its
    /// percentile rank among the map's values, so that one unstable column
    /// does not take the whole scale; the colour bar shows the values at the
    /// 0th, 20th, ..., 100th percentiles), `linear` (min to max) or `log`
    /// (min to max, every value > 0).
    #[arg(long, value_enum, default_value_t = ScaleKind::Percentile)]
    scale: ScaleKind,
}

#[derive(Subcommand)]
enum SweepCommand {
    /// Join the sweep.csv files of shards into one (sorted by grid index),
    /// and with `--map X,Y` draw (or redraw) its map; one file is enough to
    /// redraw the map of a finished sweep without running it again.
    Merge {
        /// The shard files.
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// The merged file.
        #[arg(long)]
        out: PathBuf,
        #[command(flatten)]
        map: MapArgs,
    },
}

/// A sweep to run, from the command line or from `fpiac figures`.
pub struct Job<'a> {
    /// Graph file and fixed overrides.
    pub graph: GraphArgs,
    /// `--grid` axes.
    pub grid: &'a [String],
    /// Settings.
    pub opts: SweepOptions,
    /// Output folder (None: `out/<graph>/sweep`).
    pub out: Option<PathBuf>,
    /// Threads (None: rayon's default).
    pub threads: Option<usize>,
    /// `(X, Y, metric)` of a map.
    pub map: Option<(String, String, String)>,
    /// The map's colour scale.
    pub scale: ScaleKind,
    /// The metric's unit when known (`m`; default: that of the metric's kind).
    pub unit: Option<String>,
    /// Title of the map (default: the graph's name).
    pub title: Option<String>,
    /// Formats of the map.
    pub formats: &'a [Format],
    /// Whether to continue from the journal (`--resume`).
    pub resume: Resume,
    /// Run invalid grid points instead of refusing the sweep.
    pub allow_invalid: bool,
    /// Replace an earlier sweep's CSV even if it came from another sweep.
    pub overwrite: bool,
}

/// The key of a sweep in its journal: a hash of the graph file's bytes, of
/// the loaded graph (every block's parameters, subsystems' included, the
/// wires and settings) and of every option that changes the rows.
fn sweep_key(job: &Job<'_>, graph: &Graph) -> String {
    let g = &job.graph;
    let bytes = fpiac::run::manifest::file_bytes(graph).to_vec();
    let mut loaded = String::new();
    describe(graph, &mut loaded);
    let mut parts: Vec<Vec<u8>> = vec![env!("CARGO_PKG_VERSION").into(), bytes, loaded.into()];
    parts.extend(job.grid.iter().map(|a| format!("grid {a}").into_bytes()));
    parts.extend(g.set.iter().map(|a| format!("set {a}").into_bytes()));
    parts.push(format!("duration {:?} dt {:?}", g.duration, g.dt).into_bytes());
    parts.push(format!("settle {:?} shard {:?}", job.opts.settle, job.opts.shard).into_bytes());
    fingerprint(parts.iter().map(Vec::as_slice))
}

fn parse_map(text: &str, metric: &str) -> Result<(String, String, String), String> {
    match text.split_once(',') {
        Some((x, y)) if !x.trim().is_empty() && !y.trim().is_empty() => {
            Ok((x.trim().into(), y.trim().into(), metric.into()))
        }
        _ => Err(format!("--map {text}: expected X,Y (two swept axes)")),
    }
}

/// Runs a sweep job; returns the exit code.
pub fn run_job(job: &Job<'_>) -> i32 {
    finish(sweep(job))
}

/// Runs a sweep job: Ok when every point ran (and the map was drawn).
fn sweep(job: &Job<'_>) -> Result<(), CliError> {
    // from the start: a signal during the checks stops the sweep before its
    // first run, with the sweep's own exit code and message
    signals::install();
    let axes: Vec<Axis> = job
        .grid
        .iter()
        .map(|g| Axis::parse(g))
        .collect::<Result<_, _>>()?;
    let (grid, plain) = Grid::new(axes, &job.graph.set)?;
    let graph = load_with(&job.graph, &plain)?;
    if job.map.is_some() && job.opts.shard.is_some() {
        return Err(CliError::Input(
            "--map needs the whole grid: draw it after `fpiac sweep merge ... --map X,Y`".into(),
        ));
    }
    if let Some(m) = &job.map {
        check_map(&grid, m).map_err(CliError::Input)?;
    }
    grid.check(&graph)?;
    if !job.allow_invalid {
        let checked = check_points(&graph, &grid, job.opts.shard);
        if !checked.invalid.is_empty() {
            return Err(CliError::Input(
                checked.refusal(grid.len(), "`--allow-invalid`"),
            ));
        }
    }
    let dir = job
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(&graph.name).join("sweep"));
    std::fs::create_dir_all(&dir)
        .map_err(|source| CliError::io("create the output folder", &dir, source))?;
    let file = match job.opts.shard {
        Some(s) => format!("sweep-shard-{}-of-{}.csv", s.index, s.count),
        None => "sweep.csv".to_string(),
    };
    let path = dir.join(file);
    let key = sweep_key(job, &graph);
    guard(&path, &key, job.overwrite).map_err(|e| CliError::Run(e.into()))?;
    let mpath = manifest_path(&path);
    let mut fixed = overrides(&job.graph.set, job.graph.duration, job.graph.dt);
    fixed.extend(job.grid.iter().map(|g| format!("--grid {g}")));
    fixed.push(format!("--settle {}", job.opts.settle));
    if let Some(s) = job.opts.shard {
        fixed.push(format!("--shard {}/{}", s.index, s.count));
    }
    let mut manifest = Manifest::start("sweep", &graph, key.clone(), fixed);
    manifest.dt = graph.dt.unwrap_or_default();
    manifest.cycles = shard_len(grid.len(), job.opts.shard);
    let header = header(&grid);
    let jpath = journal_path(&path);
    // the journal first: refused, it leaves an interrupted sweep's manifest as it was
    let (mut journal, done) = open_journal(&jpath, &key, &header, job.resume)?;
    manifest
        .write(&mpath)
        .map_err(|e| CliError::write(&mpath, e))?;
    let done: HashSet<usize> = done
        .iter()
        .filter_map(|r| r.first().and_then(|i| i.parse().ok()))
        .collect();
    let total = shard_len(grid.len(), job.opts.shard);
    let pb = sweep_bar(total as u64);
    pb.set_position(done.len() as u64);
    let threads = job.threads.unwrap_or_else(rayon::current_num_threads);
    let start = Instant::now();
    let mut write_error = None;
    let mut stopped_runs = 0usize;
    let mut finished = 0usize;
    let ended = run_points(
        &graph,
        &grid,
        &job.opts,
        threads,
        &|i| done.contains(&i),
        &|| signals::FLAG.requested().is_some(),
        |_, row| {
            if write_error.is_none()
                && let Err(e) = journal.append(&row.fields())
            {
                write_error = Some(e);
            }
            if row.outcome != Outcome::Finished {
                stopped_runs += 1;
            }
            finished += 1;
            pb.set_message(format!(
                "{stopped_runs} stopped, {:.1} runs/s",
                finished as f64 / start.elapsed().as_secs_f64()
            ));
            pb.inc(1);
        },
    );
    pb.finish_and_clear();
    let ended = ended?;
    if let Some(e) = write_error {
        return Err(CliError::write(&jpath, e));
    }
    let wall = start.elapsed().as_secs_f64();
    if ended == Ended::Stopped {
        let sig = signals::FLAG.requested().unwrap_or(libc::SIGINT);
        let rows = journal.rows().map_or(0, |r| r.len());
        manifest.done = rows;
        manifest.wall_s = wall;
        manifest.status = format!("interrupted by {}", signal_name(sig));
        manifest.exit_code = Some(signal_exit_code(sig));
        let unsaved = match manifest.write(&mpath) {
            Ok(()) => String::new(),
            Err(e) => format!("\n  {}", CliError::write(&mpath, e)),
        };
        return Err(CliError::Run(fpiac::run::RunError::Interrupted {
            message: format!(
                "interrupted by {} after {wall:.2} s: {rows} of {} are done, kept in `{}`\n  resume with: {}{unsaved}",
                signal_name(sig),
                count(total, "run"),
                jpath.display(),
                resume_command()
            ),
            signal: sig,
        }));
    }
    let mut rows = journal.rows()?;
    rows.sort_by_key(|r| r[0].parse::<usize>().unwrap_or(usize::MAX));
    let table = SweepTable { header, rows };
    fpiac::engine::write_atomically(&path, table.to_csv().as_bytes())
        .map_err(|e| CliError::write(&path, e))?;
    let _ = std::fs::remove_file(&jpath);
    // the rows of earlier sessions are read back from the journal as text
    let status = table.column("status").unwrap_or(0);
    let ok = table
        .rows
        .iter()
        .filter(|r| Status::parse(&r[status]) == Some(Status::Ok))
        .count();
    outln!(
        "{}: {} ({ok} ok, {} stopped or invalid) in {wall:.2} s wall on {}",
        graph.name,
        count(table.rows.len(), "run"),
        table.rows.len() - ok,
        count(threads, "thread")
    );
    outln!("sweep: {}", path.display());
    if !job.graph.set.is_empty() || job.graph.duration.is_some() || job.graph.dt.is_some() {
        let fixed = overrides(&job.graph.set, job.graph.duration, job.graph.dt);
        outln!("overrides (every run): {}", fixed.join(" "));
    }
    let drawn = match &job.map {
        Some(m) => {
            let title = job.title.clone().unwrap_or_else(|| graph.name.clone());
            let look = Look {
                title: &title,
                unit: job.unit.as_deref(),
                scale: job.scale,
            };
            draw_map(&table, m, &look, &dir, job.formats)
        }
        None => Ok(()),
    };
    manifest.done = table.rows.len();
    manifest.wall_s = wall;
    manifest.status = if drawn.is_ok() { "ok" } else { "map failed" }.into();
    manifest.exit_code = Some(drawn.as_ref().map_or_else(CliError::exit_code, |_| 0));
    if let Err(e) = manifest.write(&mpath) {
        if let Err(first) = drawn {
            errln!("{first}");
        }
        return Err(CliError::write(&mpath, e));
    }
    outln!("manifest: {}", mpath.display());
    drawn
}

/// Checks `--map X,Y` against the grid before anything runs: two
/// different axes, every other axis with one value.
fn check_map(grid: &Grid, (x, y, _): &(String, String, String)) -> Result<(), String> {
    let names: Vec<&str> = grid.axes.iter().map(|a| a.name.as_str()).collect();
    for a in [x, y] {
        if !names.contains(&a.as_str()) {
            return Err(format!(
                "--map {x},{y}: `{a}` is not a swept axis; the axes are: {}",
                names.join(", ")
            ));
        }
    }
    if x == y {
        return Err(format!("--map {x},{y}: give two different swept axes"));
    }
    if let Some(a) = grid
        .axes
        .iter()
        .find(|a| a.name != *x && a.name != *y && a.values.len() > 1)
    {
        return Err(format!(
            "--map {x},{y}: axis `{}` has several values; a map needs every other axis fixed (sweep it with one value)",
            a.name
        ));
    }
    Ok(())
}

/// How a map looks: title, unit, colour scale.
struct Look<'a> {
    title: &'a str,
    unit: Option<&'a str>,
    scale: ScaleKind,
}

fn draw_map(
    table: &SweepTable,
    (x, y, metric): &(String, String, String),
    look: &Look<'_>,
    dir: &Path,
    formats: &[Format],
) -> Result<(), CliError> {
    let spec = MapSpec {
        x: x.clone(),
        y: y.clone(),
        metric: metric.clone(),
        title: look.title.to_string(),
        unit: look.unit.map(String::from),
        scale: look.scale,
        size: (820, 560),
    };
    let file = format!("map_{metric}");
    for f in render_map(table, &spec, dir, &file, formats)? {
        outln!("map: {}", f.display());
    }
    Ok(())
}

fn merge(files: &[PathBuf], out: &Path, map: &MapArgs) -> Result<(), CliError> {
    let mut tables = Vec::new();
    for f in files {
        let name = f.display().to_string();
        // a file the user names is input (exit 2), as the graph file of `run`
        let text = std::fs::read_to_string(f)
            .map_err(|e| CliError::Input(format!("{name}: cannot read: {e}")))?;
        tables.push((name.clone(), SweepTable::from_csv(&text, &name)?));
    }
    let (table, missing) = SweepTable::merge(tables)?;
    if !missing.is_empty() {
        let shown: Vec<String> = missing.iter().take(10).map(usize::to_string).collect();
        errln!(
            "warning: {} grid indices are missing (a shard not given or not finished): {}{}",
            missing.len(),
            shown.join(", "),
            if missing.len() > 10 { ", ..." } else { "" }
        );
    }
    fpiac::engine::write_atomically(out, table.to_csv().as_bytes())
        .map_err(|e| CliError::write(out, e))?;
    outln!("merged {} rows into {}", table.rows.len(), out.display());
    match &map.map {
        Some(text) => {
            let m = parse_map(text, &map.metric).map_err(CliError::Input)?;
            let dir = out.parent().filter(|p| !p.as_os_str().is_empty());
            let look = Look {
                title: "sweep",
                unit: None,
                scale: map.scale,
            };
            draw_map(
                &table,
                &m,
                &look,
                dir.unwrap_or(Path::new(".")),
                &[Format::Png, Format::Svg],
            )
        }
        None => Ok(()),
    }
}

/// `fpiac sweep`; returns the exit code.
pub fn main(args: SweepArgs) -> i32 {
    if let Some(SweepCommand::Merge { files, out, map }) = &args.command {
        return finish(merge(files, out, map));
    }
    match job_of(args) {
        Ok(f) => f(),
        Err(e) => finish(Err(e)),
    }
}

/// Checks the flags of `fpiac sweep`; the sweep to run.
fn job_of(args: SweepArgs) -> Result<impl FnOnce() -> i32, CliError> {
    let Some(graph) = args.graph else {
        return Err(CliError::Input(
            "give a graph file (or `fpiac sweep merge ...`)".into(),
        ));
    };
    let shard = args.shard.as_deref().map(Shard::parse).transpose()?;
    let map = args
        .map
        .map
        .as_deref()
        .map(|m| parse_map(m, &args.map.metric))
        .transpose()
        .map_err(CliError::Input)?;
    if !(args.settle.is_finite() && args.settle >= 0.0) {
        return Err(CliError::Input(format!(
            "--settle {}: must be a time >= 0 (s)",
            args.settle
        )));
    }
    let grid = args.grid;
    let (set, duration, dt, out, threads) =
        (args.set, args.duration, args.dt, args.out, args.threads);
    let (resume, allow_invalid, overwrite) = (args.resume, args.allow_invalid, args.overwrite);
    let settle = args.settle;
    let scale = args.map.scale;
    Ok(move || {
        run_job(&Job {
            graph: GraphArgs {
                graph,
                set,
                duration,
                dt,
            },
            grid: &grid,
            opts: SweepOptions { settle, shard },
            out,
            threads,
            map,
            scale,
            unit: None,
            title: None,
            formats: &[Format::Png, Format::Svg],
            resume: if resume { Resume::On } else { Resume::Off },
            allow_invalid,
            overwrite,
        })
    })
}
