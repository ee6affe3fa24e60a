//! `fpiac compile`'s output: a Cargo project whose binary runs compiled
//! graphs.

use super::generate::Codegen;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Where the generated project finds fpiac, and what it is called.
#[derive(Debug, Clone)]
pub struct ProjectOptions {
    /// The fpiac crate the project depends on, by path (default: the
    /// source tree of this fpiac).
    pub fpiac: PathBuf,
    /// The package and binary name (default: the output folder's name).
    pub name: Option<String>,
}

impl Default for ProjectOptions {
    fn default() -> Self {
        ProjectOptions {
            fpiac: PathBuf::from(env!("CARGO_MANIFEST_DIR")),
            name: None,
        }
    }
}

/// Why a project was not written.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ProjectError {
    /// A graph that does not load or build (its problems), or no graph.
    Graph(String),
    /// A file that cannot be read or written.
    Io(String),
}

impl std::fmt::Display for ProjectError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ProjectError::Graph(m) | ProjectError::Io(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for ProjectError {}

/// A Rust identifier from a graph file's stem (`fig13_springs_affine`).
fn module_name(file: &Path) -> String {
    let stem = file
        .file_stem()
        .map_or_else(String::new, |s| s.to_string_lossy().into_owned());
    let mut m: String = stem
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '_'
            }
        })
        .collect();
    // not a keyword, and not `main` (the file `src/main.rs` is the binary's)
    const TAKEN: &[&str] = &[
        "main", "as", "async", "await", "break", "const", "continue", "crate", "dyn", "else",
        "enum", "extern", "false", "fn", "for", "gen", "if", "impl", "in", "let", "loop", "match",
        "mod", "move", "mut", "pub", "ref", "return", "self", "static", "struct", "super", "trait",
        "true", "try", "type", "unsafe", "use", "where", "while", "abstract", "become", "box",
        "do", "final", "macro", "override", "priv", "typeof", "unsized", "virtual", "yield",
    ];
    if !m.starts_with(|c: char| c.is_ascii_alphabetic()) || TAKEN.contains(&m.as_str()) {
        m.insert_str(0, "g_");
    }
    m
}

/// A package name from the output folder.
fn package_name(dir: &Path) -> String {
    let name = dir
        .canonicalize()
        .ok()
        .and_then(|d| d.file_name().map(|n| n.to_string_lossy().into_owned()))
        .unwrap_or_default();
    let name: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '-'
            }
        })
        .collect();
    if name.starts_with(|c: char| c.is_ascii_alphabetic()) {
        name
    } else {
        format!("compiled-{name}")
    }
}

/// Writes into `dir` a Cargo project (`Cargo.toml`, fpiac's `Cargo.lock`,
/// `src/main.rs`, one module per graph) whose binary runs the given
/// graphs compiled. With one graph it takes `fpiac run`'s options
/// (`--duration`, `--dt`, `--set`, `--log`, `--out`, and `--graph` for
/// another parameter file of the same structure); with several, the
/// graph's module name comes first (`BIN fig13_springs_affine --out
/// DIR`). Its dev and release profiles are fpiac's, so with fpiac's
/// target folder (`CARGO_TARGET_DIR`) its dependencies are not compiled
/// again (fpiac itself is, once: cargo builds a path dependency outside
/// its workspace as another unit).
/// Returns the module names. Every graph is loaded and checked first: an
/// invalid graph is an error naming its file, and nothing is written.
pub fn write_project(
    graphs: &[PathBuf],
    dir: &Path,
    options: &ProjectOptions,
) -> Result<Vec<String>, ProjectError> {
    if graphs.is_empty() {
        return Err(ProjectError::Graph(
            "error: no graph to compile".to_string(),
        ));
    }
    let codegen = Codegen::new();
    let mut modules: Vec<(String, String)> = Vec::new();
    for g in graphs {
        let abs = g.canonicalize().map_err(|e| {
            ProjectError::Graph(format!("error: cannot read `{}`: {e}", g.display()))
        })?;
        let name = module_name(g);
        if modules.iter().any(|(m, _)| *m == name) {
            return Err(ProjectError::Graph(format!(
                "error: two graphs compile to the module `{name}` (`{}`): give them other file names",
                g.display()
            )));
        }
        let code = codegen
            .module(&abs)
            .map_err(|e| ProjectError::Graph(e.to_string().trim_end().to_string()))?;
        modules.push((name, code));
    }
    let fpiac = options.fpiac.canonicalize().map_err(|e| {
        ProjectError::Io(format!(
            "error: cannot find the fpiac crate `{}`: {e}",
            options.fpiac.display()
        ))
    })?;
    let io = |what: &str, p: &Path, e: std::io::Error| {
        ProjectError::Io(format!("error: cannot {what} `{}`: {e}", p.display()))
    };
    let src = dir.join("src");
    std::fs::create_dir_all(&src).map_err(|e| io("create the output folder", &src, e))?;
    let name = options.name.clone().unwrap_or_else(|| package_name(dir));
    let manifest = cargo_toml(&name, &fpiac);
    // each file through a temporary file and a rename: never a torn one
    let write = |p: PathBuf, text: &str| {
        crate::engine::write_atomically(&p, text.as_bytes()).map_err(|e| io("write", &p, e))
    };
    write(dir.join("Cargo.toml"), &manifest)?;
    let lock = fpiac.join("Cargo.lock");
    if lock.exists() {
        // the same versions as fpiac's own build, so its artifacts are shared
        let text = std::fs::read_to_string(&lock).map_err(|e| io("read", &lock, e))?;
        write(dir.join("Cargo.lock"), &lock_for(&text, &name))?;
    }
    for (m, code) in &modules {
        write(src.join(format!("{m}.rs")), code)?;
    }
    write(src.join("main.rs"), &main_rs(&modules))?;
    Ok(modules.into_iter().map(|(m, _)| m).collect())
}

fn cargo_toml(name: &str, fpiac: &Path) -> String {
    format!(
        r#"# Generated by `fpiac compile`.
[package]
name = "{name}"
version = "0.1.0"
edition = "2024"
publish = false

[dependencies]
fpiac = {{ path = {:?} }}

# not part of any enclosing workspace
[workspace]

# fpiac's own profiles, so that a shared target folder reuses its build
[profile.dev]
opt-level = 1

[profile.dev.package."*"]
opt-level = 2

[profile.dev.package.fpiac]
opt-level = 1

# Uncomment for a faster binary (the blocks inlined across crates; Fig. 13
# about 1.15x faster, Fig. 5 the same, docs/PERFORMANCE.md) at the price of
# a release build of every dependency of its own:
# [profile.release]
# lto = "fat"
# codegen-units = 1
"#,
        fpiac.display().to_string()
    )
}

/// fpiac's lock file with the generated package added.
fn lock_for(lock: &str, name: &str) -> String {
    let mut s = lock.trim_end().to_string();
    let _ = write!(
        s,
        "\n\n[[package]]\nname = \"{name}\"\nversion = \"0.1.0\"\ndependencies = [\n \"fpiac\",\n]\n"
    );
    s
}

fn main_rs(modules: &[(String, String)]) -> String {
    let mut s = String::from(
        "//! Generated by `fpiac compile`: runs the compiled graphs.\n\n#![allow(missing_docs)]\n\n",
    );
    for (m, _) in modules {
        let _ = writeln!(s, "mod {m};");
    }
    s.push_str("\nfn main() {\n    let mut args = std::env::args();\n    let program = args.next().unwrap_or_default();\n");
    if let [(m, _)] = modules {
        let _ = writeln!(
            s,
            "    std::process::exit(fpiac::codegen::main(&program, args, {m}::GRAPH, {m}::Compiled::new));"
        );
    } else {
        let names: Vec<&str> = modules.iter().map(|(m, _)| m.as_str()).collect();
        s.push_str("    let graph = args.next().unwrap_or_default();\n    let code = match graph.as_str() {\n");
        for m in &names {
            let _ = writeln!(
                s,
                "        {m:?} => fpiac::codegen::main(&format!(\"{{program}} {m}\"), args, {m}::GRAPH, {m}::Compiled::new),"
            );
        }
        let _ = writeln!(
            s,
            "        other => {{\n            eprintln!(\"error: unknown graph `{{other}}`; the compiled graphs are: {}\");\n            2\n        }}\n    }};\n    std::process::exit(code);",
            names.join(", ")
        );
    }
    s.push_str("}\n");
    s
}

#[cfg(test)]
mod tests {
    use super::module_name;
    use std::path::Path;

    #[test]
    fn module_names_are_identifiers_and_not_main() {
        assert_eq!(module_name(Path::new("graphs/fig13-x.ron")), "fig13_x");
        assert_eq!(module_name(Path::new("13.ron")), "g_13");
        assert_eq!(module_name(Path::new("main.ron")), "g_main");
        assert_eq!(module_name(Path::new("type.ron")), "g_type");
    }
}
