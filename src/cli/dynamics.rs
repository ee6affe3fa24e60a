//! `fpiac dynamics MODEL --q "[...]" --qd "[...]" [--regressor [--v "[...]"
//! --a "[...]"]]`: a model's `M(q)`, `h(q, qd)`, `g(q) = h(q, 0)`, its
//! Coriolis matrix `C(q, qd)` and regressor `Y(q, qd, v, a)` at one state,
//! as JSON.

use super::EXIT_INPUT;
use fpiac::engine::{Problem, ProblemKind, Source, Spans};
use fpiac::models::{DomainError, Model};
use nalgebra::DMatrix;
use std::io::{self, Write};
use std::path::{Path, PathBuf};

/// Arguments of `fpiac dynamics`.
#[derive(clap::Args)]
pub struct DynamicsArgs {
    /// A file holding one RON model value, e.g. {"Urdf": (file: "robots/ur5.urdf")}
    /// (a URDF path in it is relative to this file's folder).
    model: PathBuf,
    /// The coordinates q, a list with one value per coordinate: "[0.0, 0.5, ...]".
    #[arg(long, allow_hyphen_values = true)]
    q: String,
    /// The velocities qd, a list like q.
    #[arg(long, allow_hyphen_values = true)]
    qd: String,
    /// Also print Slotine and Li's regressor Y(q, qd, v, a) (with
    /// Y theta = M a + C v + g), theta and theta's names: for a model whose
    /// parameters enter its equations linearly.
    #[arg(long)]
    regressor: bool,
    /// The reference velocity v of the regressor, a list like q (default: qd).
    #[arg(long, allow_hyphen_values = true, requires = "regressor")]
    v: Option<String>,
    /// The reference acceleration a of the regressor, a list like q (default: zeros).
    #[arg(long, allow_hyphen_values = true, requires = "regressor")]
    a: Option<String>,
}

/// What the regressor adds: `Y`, `theta` and its names.
struct Regressor {
    y: DMatrix<f64>,
    theta: Vec<f64>,
    names: Vec<String>,
}

/// Prints `{"joints": [...], "M": [[...], ...], "h": [...], "g": [...]}`,
/// with `"C"` (rows) when the model has a regressor form and, with
/// `--regressor`, `"Y"` (rows), `"theta"` and `"theta_names"` (every number
/// in the shortest form that reads back to the same `f64`); exit code 0,
/// 2 with the problem on standard error for bad input, or 3 when a value
/// at the state is not finite (it names the quantity; nothing is printed on
/// standard output, so the output is always valid JSON).
pub fn main(args: DynamicsArgs) -> i32 {
    match evaluate(&args) {
        Ok(values) => {
            // like `outln!`, a closed standard output is not an error
            let mut w = io::BufWriter::new(io::stdout().lock());
            let _ = write_json(&mut w, &values).and_then(|()| w.flush());
            0
        }
        Err(Failure::Input(problem)) => {
            errln!("{problem}");
            EXIT_INPUT
        }
        Err(Failure::NotFinite(message)) => {
            errln!("error: {}: {message}", args.model.display());
            fpiac::run::EXIT_FAULT
        }
    }
}

/// Why `fpiac dynamics` prints no JSON.
enum Failure {
    /// Bad input (exit 2).
    Input(Box<Problem>),
    /// A value at the state that is not finite, named (exit 3).
    NotFinite(String),
}

impl From<Box<Problem>> for Failure {
    fn from(p: Box<Problem>) -> Self {
        Failure::Input(p)
    }
}

impl From<Problem> for Failure {
    fn from(p: Problem) -> Self {
        Failure::Input(Box::new(p))
    }
}

/// The first entry of `values` (the quantity `name`, a matrix of `rows`
/// rows stored column-major when `rows > 0`, else a vector) that is not
/// finite, as `name[i][j] = value` or `name[i] = value`.
fn not_finite(name: &str, values: &[f64], rows: usize) -> Option<String> {
    let k = values.iter().position(|x| !x.is_finite())?;
    let at = if rows > 0 {
        format!("{name}[{}][{}]", k % rows, k / rows)
    } else {
        format!("{name}[{k}]")
    };
    Some(format!(
        "{at} = {} is not finite at this state (the model's values overflow); no JSON is printed",
        values[k]
    ))
}

/// What `fpiac dynamics` prints, evaluated and checked finite.
struct Values {
    names: Vec<String>,
    m: DMatrix<f64>,
    h: Vec<f64>,
    g: Vec<f64>,
    c: Option<DMatrix<f64>>,
    regressor: Option<Regressor>,
}

fn evaluate(args: &DynamicsArgs) -> Result<Values, Failure> {
    let file = args.model.display().to_string();
    let model = load_model(&args.model, &file)?;
    let problems = model.check_parameters();
    if !problems.is_empty() {
        let all: Vec<String> = problems
            .iter()
            .map(|p| format!("parameter `{}`: {}", p.param, p.message))
            .collect();
        return Err(fail(Problem::new(
            ProblemKind::Parameter,
            &file,
            format!("model {}", all.join("; ")),
        )));
    }
    if let Some(w) = model.size_warning() {
        errln!("warning: {w}");
    }
    let n = model.dof();
    let names = model.coordinates();
    let q = vector("--q", &args.q, n, &names, &file)?;
    let qd = vector("--qd", &args.qd, n, &names, &file)?;
    let theta = model.regressor_parameters();
    if args.regressor && theta.is_none() {
        return Err(fail(Problem::new(
            ProblemKind::Override,
            "--regressor",
            format!(
                "the model of {file} ({}) has no regressor form: its parameters do not enter its \
                 equations linearly",
                model.typetag_name()
            ),
        )));
    }
    let v = match &args.v {
        Some(text) => vector("--v", text, n, &names, &file)?,
        None => qd.clone(),
    };
    let a = match &args.a {
        Some(text) => vector("--a", text, n, &names, &file)?,
        None => vec![0.0; n],
    };
    let outside = |e: DomainError| {
        Problem::new(
            ProblemKind::Override,
            &file,
            format!("the state is outside the model's domain: {e}"),
        )
    };
    let mut m = DMatrix::zeros(n, n);
    let (mut h, mut g) = (vec![0.0; n], vec![0.0; n]);
    // the regressor's workspace (n x n motion subspaces) only when asked for
    let mut evaluator = if args.regressor {
        model.regressor_evaluator()
    } else {
        model.evaluator()
    };
    evaluator
        .mass_and_bias(&q, &qd, &mut m, &mut h)
        .map_err(outside)?;
    evaluator.bias(&q, &vec![0.0; n], &mut g).map_err(outside)?;
    let mut c = None;
    let mut regressor = None;
    if let Some(theta) = theta {
        let mut cm = DMatrix::zeros(n, n);
        evaluator.coriolis(&q, &qd, &mut cm).map_err(outside)?;
        c = Some(cm);
        if args.regressor {
            let mut y = DMatrix::zeros(n, theta.len());
            evaluator
                .regressor(&q, &qd, &v, &a, &mut y)
                .map_err(outside)?;
            let names = model.regressor_parameter_names();
            regressor = Some(Regressor { y, theta, names });
        }
    }
    let n_rows = |x: &DMatrix<f64>| x.nrows();
    let mut quantities: Vec<(&str, &[f64], usize)> =
        vec![("M", m.as_slice(), n_rows(&m)), ("h", &h, 0), ("g", &g, 0)];
    if let Some(c) = &c {
        quantities.push(("C", c.as_slice(), n_rows(c)));
    }
    if let Some(r) = &regressor {
        quantities.push(("Y", r.y.as_slice(), n_rows(&r.y)));
        quantities.push(("theta", &r.theta, 0));
    }
    if let Some(message) = quantities
        .iter()
        .find_map(|(name, v, rows)| not_finite(name, v, *rows))
    {
        return Err(Failure::NotFinite(message));
    }
    Ok(Values {
        names,
        m,
        h,
        g,
        c,
        regressor,
    })
}

fn fail(p: Problem) -> Failure {
    Failure::Input(Box::new(p))
}

/// The model of a RON file, with URDF paths relative to its folder.
fn load_model(path: &Path, file: &str) -> Result<Box<dyn Model>, Box<Problem>> {
    let text = std::fs::read_to_string(path).map_err(|e| {
        Problem::new(
            ProblemKind::Read,
            file,
            format!("cannot read the model file: {e}"),
        )
        .with_help("the file holds one model value, like {\"Urdf\": (file: \"robots/ur5.urdf\")}")
    })?;
    let dir = path.parent().unwrap_or(Path::new(""));
    fpiac::engine::from_str_in::<Box<dyn Model>>(&text, &Spans::of(&text), dir).map_err(|e| {
        let source = Source::new(file, Some(text.clone()));
        Box::new(source.at(
            ProblemKind::Syntax,
            e.span.start.line,
            e.span.start.col,
            e.code.to_string(),
        ))
    })
}

/// A list of `n` finite numbers from `text` (the option `option`).
fn vector(
    option: &str,
    text: &str,
    n: usize,
    names: &[String],
    file: &str,
) -> Result<Vec<f64>, Box<Problem>> {
    let v: Vec<f64> = ron::from_str(text).map_err(|e| {
        Problem::new(
            ProblemKind::Override,
            option,
            format!("expected a list of numbers, got `{text}`: {}", e.code),
        )
        .with_help("write it like \"[0.0, 0.5, -1.2]\", one value per coordinate")
    })?;
    if v.len() != n {
        return Err(Box::new(Problem::new(
            ProblemKind::Override,
            option,
            format!(
                "has {} values but the model of {file} has {n} coordinates: {}",
                v.len(),
                names.join(", ")
            ),
        )));
    }
    if let Some(i) = v.iter().position(|x| !x.is_finite()) {
        return Err(Box::new(Problem::new(
            ProblemKind::Override,
            option,
            format!("value {i} ({}) is {} but must be finite", names[i], v[i]),
        )));
    }
    Ok(v)
}

/// Writes the JSON object to `w` as it goes (a 5,000-body robot's `M` and
/// `C` are 1 GB of text, never held); `{:?}` of an `f64` is its shortest
/// round-trip form (`1.0`, `0.1`, `1e-20`), which JSON reads.
/// Every number is finite (checked before).
fn write_json(w: &mut dyn Write, v: &Values) -> io::Result<()> {
    write!(w, "{{\"joints\": ")?;
    strings(w, &v.names)?;
    write!(w, ", \"M\": ")?;
    rows(w, &v.m)?;
    write!(w, ", \"h\": ")?;
    list(w, &mut v.h.iter().copied())?;
    write!(w, ", \"g\": ")?;
    list(w, &mut v.g.iter().copied())?;
    if let Some(c) = &v.c {
        write!(w, ", \"C\": ")?;
        rows(w, c)?;
    }
    if let Some(r) = &v.regressor {
        write!(w, ", \"Y\": ")?;
        rows(w, &r.y)?;
        write!(w, ", \"theta\": ")?;
        list(w, &mut r.theta.iter().copied())?;
        write!(w, ", \"theta_names\": ")?;
        strings(w, &r.names)?;
    }
    writeln!(w, "}}")
}

/// `["a", "b"]`.
fn strings(w: &mut dyn Write, s: &[String]) -> io::Result<()> {
    write!(w, "[")?;
    for (i, n) in s.iter().enumerate() {
        let sep = if i == 0 { "" } else { ", " };
        write!(w, "{sep}{}", json_string(n))?;
    }
    write!(w, "]")
}

/// `[1.0, 2.5]`.
fn list(w: &mut dyn Write, v: &mut dyn Iterator<Item = f64>) -> io::Result<()> {
    write!(w, "[")?;
    for (i, x) in v.enumerate() {
        let sep = if i == 0 { "" } else { ", " };
        write!(w, "{sep}{x:?}")?;
    }
    write!(w, "]")
}

/// `[[row 0], [row 1]]`.
fn rows(w: &mut dyn Write, m: &DMatrix<f64>) -> io::Result<()> {
    write!(w, "[")?;
    for r in 0..m.nrows() {
        let sep = if r == 0 { "" } else { ", " };
        write!(w, "{sep}")?;
        list(w, &mut (0..m.ncols()).map(|c| m[(r, c)]))?;
    }
    write!(w, "]")
}

fn json_string(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if (c as u32) < 0x20 => out.push_str(&format!("\\u{:04x}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}
