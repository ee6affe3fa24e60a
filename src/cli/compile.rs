//! `fpiac compile`: a Cargo project whose binary runs graphs compiled
//! (`fpiac::codegen`).

use super::error::CliError;
use fpiac::codegen::{ProjectOptions, write_project};
use std::path::PathBuf;

/// `fpiac compile` arguments.
#[derive(clap::Args)]
pub struct CompileArgs {
    /// The RON graph file(s). With several, the binary takes the graph's
    /// module name (the file stem) first.
    #[arg(required = true)]
    graphs: Vec<PathBuf>,
    /// The folder of the Cargo project to write.
    #[arg(long)]
    out: PathBuf,
    /// The fpiac crate to depend on, by path (default: this fpiac's source).
    #[arg(long)]
    fpiac: Option<PathBuf>,
}

/// Writes the project; returns the exit code.
pub fn main(args: &CompileArgs) -> i32 {
    super::error::finish(compile(args))
}

fn compile(args: &CompileArgs) -> Result<(), CliError> {
    let mut options = ProjectOptions::default();
    if let Some(p) = &args.fpiac {
        options.fpiac = p.clone();
    }
    let modules = write_project(&args.graphs, &args.out, &options).map_err(CliError::Compile)?;
    println!(
        "compiled {}: {} into {}",
        super::count(modules.len(), "graph"),
        modules.join(", "),
        args.out.display()
    );
    println!(
        "build and run: CARGO_TARGET_DIR={} cargo run --release --manifest-path {}/Cargo.toml -- {}[--duration S] [--dt S] [--set BLOCK.PARAM=VALUE]... [--log none|all] [--out DIR]",
        shared_target(&options.fpiac).display(),
        args.out.display(),
        if modules.len() > 1 { "GRAPH " } else { "" }
    );
    Ok(())
}

/// The target folder a compiled project shares with fpiac's own build, so
/// that fpiac's dependencies (with the same profiles and features, and the
/// same `Cargo.lock`) are not compiled again for each project: the
/// `CARGO_TARGET_DIR` of this command's environment when set, else
/// `target/` of the fpiac crate it depends on.
fn shared_target(fpiac: &std::path::Path) -> PathBuf {
    match std::env::var_os("CARGO_TARGET_DIR") {
        Some(dir) if !dir.is_empty() => PathBuf::from(dir),
        _ => fpiac
            .canonicalize()
            .unwrap_or_else(|_| fpiac.to_path_buf())
            .join("target"),
    }
}
