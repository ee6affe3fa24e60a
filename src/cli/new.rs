//! `fpiac new`: writes a graph file that runs at once, from a template
//! (`robot` from a URDF, `pid`, `figure13`, `empty`).

use super::error::CliError;
use std::path::{Component, Path, PathBuf};

mod robot;

/// The templates of `fpiac new`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Template {
    /// FPIAC (the structure of graphs/ur5_fpiac.ron) on the robot of a URDF
    /// file, every movable joint actuated, its model 30% heavier.
    Robot,
    /// The control library's PID driving a mass-spring-damper transfer
    /// function.
    Pid,
    /// The Fig. 13 controller (graphs/controllers/fpiac_springs_affine.ron)
    /// around a springs plant whose parameters are named.
    Figure13,
    /// One source block, with comments on how to go on.
    Empty,
}

/// `fpiac new` arguments.
#[derive(clap::Args)]
pub struct NewArgs {
    /// The template.
    #[arg(value_enum)]
    template: Template,
    /// The URDF file of `robot` (none for the other templates).
    urdf: Option<PathBuf>,
    /// The graph file to write (its folder is created if missing).
    #[arg(long)]
    out: PathBuf,
    /// Overwrite `--out` if it exists.
    #[arg(long)]
    force: bool,
}

const PID: &str = include_str!("templates/pid.ron");
const EMPTY: &str = include_str!("templates/empty.ron");
const FIGURE13: &str = include_str!("templates/figure13.ron");

/// The Fig. 13 controller subsystem, in this fpiac's source.
fn controller_file() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("graphs/controllers/fpiac_springs_affine.ron")
}

/// Writes the graph; returns the exit code.
pub fn main(args: &NewArgs) -> i32 {
    super::error::finish(new(args))
}

fn new(args: &NewArgs) -> Result<(), CliError> {
    let out = &args.out;
    match (args.template, &args.urdf) {
        (Template::Robot, None) => {
            return Err(CliError::Input(
                "`fpiac new robot` takes the robot's URDF file: `fpiac new robot robots/ur5.urdf --out my_robot.ron`".into(),
            ));
        }
        (t, Some(u)) if t != Template::Robot => {
            return Err(CliError::Input(format!(
                "`fpiac new {}` takes no URDF file (got `{}`); only `fpiac new robot` does",
                name(t),
                u.display()
            )));
        }
        _ => {}
    }
    if out.exists() && !args.force {
        return Err(CliError::Input(format!(
            "--out {}: the file exists; pass --force to overwrite it",
            out.display()
        )));
    }
    let folder = out
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let graph_name = out
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "my_graph".into());
    let text = match args.template {
        Template::Robot => {
            let urdf = args.urdf.as_deref().unwrap_or(Path::new(""));
            robot::graph(urdf, &relative(urdf, folder), &graph_name, out)?
        }
        Template::Pid => fill(PID, &graph_name, out),
        Template::Empty => fill(EMPTY, &graph_name, out),
        Template::Figure13 => {
            let c = controller_file();
            if !c.is_file() {
                return Err(CliError::Input(format!(
                    "`fpiac new figure13` uses the controller {}, which is not there (fpiac's source moved?)",
                    c.display()
                )));
            }
            fill(FIGURE13, &graph_name, out)
                .replace("{{CONTROLLER_REL}}", &relative(&c, folder))
                .replace(
                    "{{CONTROLLER}}",
                    "graphs/controllers/fpiac_springs_affine.ron",
                )
        }
    };
    std::fs::create_dir_all(folder)
        .map_err(|e| CliError::io("create the output folder", folder, e))?;
    fpiac::engine::write_atomically(out, text.as_bytes()).map_err(|e| CliError::write(out, e))?;
    println!(
        "wrote {} ({} template); run it: fpiac run {} --plots",
        out.display(),
        name(args.template),
        out.display()
    );
    Ok(())
}

/// The template's name on the command line.
fn name(t: Template) -> &'static str {
    match t {
        Template::Robot => "robot",
        Template::Pid => "pid",
        Template::Figure13 => "figure13",
        Template::Empty => "empty",
    }
}

/// The template with the graph's name and file filled in.
fn fill(template: &str, name: &str, out: &Path) -> String {
    template
        .replace("{{NAME}}", name)
        .replace("{{FILE}}", &out.display().to_string())
}

/// `path` relative to the folder `from` (both relative to the working
/// directory or absolute), with `/` separators: what a graph file in
/// `from` writes to name `path`.
pub(super) fn relative(path: &Path, from: &Path) -> String {
    let abs = |p: &Path| {
        std::path::absolute(p)
            .unwrap_or_else(|_| p.to_path_buf())
            .components()
            .fold(PathBuf::new(), |mut acc, c| {
                match c {
                    Component::ParentDir => {
                        acc.pop();
                    }
                    Component::CurDir => {}
                    c => acc.push(c),
                }
                acc
            })
    };
    let (p, f) = (abs(path), abs(from));
    let (pc, fc): (Vec<_>, Vec<_>) = (p.components().collect(), f.components().collect());
    let common = pc.iter().zip(&fc).take_while(|(a, b)| a == b).count();
    // nothing but the root in common: the absolute path reads better
    if common <= 1 {
        return p.display().to_string();
    }
    let mut parts: Vec<String> = vec!["..".into(); fc.len() - common];
    parts.extend(
        pc[common..]
            .iter()
            .map(|c| c.as_os_str().to_string_lossy().into_owned()),
    );
    parts.join("/")
}
