//! `Expression` driven alone: every operator and function against Rust's
//! own `f64` functions, precedence and associativity, broadcasting, the
//! errors (with the character they point at), and random formulas against
//! a tree evaluated here.

use fpiac::blocks::Expression;
use fpiac::engine::{Kind, Probe, ProbeError, Signal};
use proptest::prelude::*;

const DT: f64 = 0.01;

fn scalar() -> Signal {
    Signal::new(1, Kind::Scalar)
}

/// `expr` of the scalar inputs `x`, `y` with parameters `params`, at
/// `(x, y)`.
fn at(expr: &str, params: &[(&str, f64)], x: f64, y: f64) -> f64 {
    let b = Expression::new(&["x", "y"], params, expr);
    let mut p = Probe::new(b, &[scalar(), scalar()], DT).unwrap();
    p.output(&[&[x], &[y]]).unwrap()[0][0]
}

/// The same `f64`, NaN equal to NaN.
fn same(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
}

type F1 = fn(f64) -> f64;
type F2 = fn(f64, f64) -> f64;

const XS: [f64; 9] = [-2.5, -1.0, -0.3, -0.0, 0.0, 0.25, 0.7, 1.0, 3.0];

#[test]
fn every_function_is_rusts() {
    let one: [(&str, F1); 16] = [
        ("sin", f64::sin),
        ("cos", f64::cos),
        ("tan", f64::tan),
        ("asin", f64::asin),
        ("acos", f64::acos),
        ("atan", f64::atan),
        ("sinh", f64::sinh),
        ("cosh", f64::cosh),
        ("tanh", f64::tanh),
        ("exp", f64::exp),
        ("ln", f64::ln),
        ("sqrt", f64::sqrt),
        ("abs", f64::abs),
        ("floor", f64::floor),
        ("ceil", f64::ceil),
        ("sign", |x| {
            // Simulink's: 0 at 0
            if x == 0.0 { x } else { x.signum() }
        }),
    ];
    for (name, f) in one {
        for x in XS {
            let got = at(&format!("{name}(x)"), &[], x, 0.0);
            assert!(same(got, f(x)), "{name}({x}) = {got}, Rust: {}", f(x));
        }
    }
    let two: [(&str, F2); 3] = [("atan2", f64::atan2), ("min", f64::min), ("max", f64::max)];
    for (name, f) in two {
        for x in XS {
            for y in XS {
                let got = at(&format!("{name}(x, y)"), &[], x, y);
                assert!(same(got, f(x, y)), "{name}({x}, {y}) = {got}");
            }
        }
    }
    assert_eq!(at("sign(x)", &[], -0.0, 0.0).to_bits(), (-0.0f64).to_bits());
}

#[test]
fn every_operator_is_rusts() {
    for x in XS {
        for y in XS {
            assert!(same(at("x + y", &[], x, y), x + y));
            assert!(same(at("x - y", &[], x, y), x - y));
            assert!(same(at("x * y", &[], x, y), x * y));
            assert!(same(at("x / y", &[], x, y), x / y));
            assert!(same(at("x ^ y", &[], x, y), x.powf(y)), "{x}^{y}");
            assert!(same(at("-x", &[], x, y), -x));
        }
    }
    assert_eq!(at("pi", &[], 0.0, 0.0), std::f64::consts::PI);
    assert_eq!(
        at("1e-3 + .5 + 2. + 1E+2", &[], 0.0, 0.0),
        1e-3 + 0.5 + 2.0 + 100.0
    );
}

#[test]
fn precedence_and_associativity() {
    let cases: [(&str, f64); 14] = [
        ("-x^2", -9.0),
        ("(-x)^2", 9.0),
        ("2^3^2", 512.0),
        ("(2^3)^2", 64.0),
        ("2^-1", 0.5),
        ("-2^-2", -0.25),
        ("x - y - 1", 3.0 - 2.0 - 1.0),
        ("x - (y - 1)", 2.0),
        ("x / y / 2", 3.0 / 2.0 / 2.0),
        ("x / (y / 2)", 3.0),
        ("1 + x * y", 7.0),
        ("(1 + x) * y", 8.0),
        ("-x * y", -6.0),
        ("x * -y + --x", -6.0 + 3.0),
    ];
    for (expr, want) in cases {
        assert_eq!(at(expr, &[], 3.0, 2.0), want, "{expr}");
    }
}

#[test]
fn parameters_are_read_by_name_and_scalars_broadcast() {
    let b = Expression::new(
        &["e", "ym", "k"],
        &[("gamma", 0.5), ("beta", 2.0)],
        "-gamma * e * ym + beta * k",
    );
    let v3 = Signal::new(3, Kind::Scalar);
    let mut p = Probe::new(b, &[v3, scalar(), v3], DT).unwrap();
    assert_eq!(p.ports()[0].signal, Some(v3));
    let (e, ym, k) = ([1.0, -2.0, 4.0], 3.0, [0.5, 0.25, -1.0]);
    let y = p.output(&[&e, &[ym], &k]).unwrap();
    let want: Vec<f64> = (0..3).map(|i| -0.5 * e[i] * ym + 2.0 * k[i]).collect();
    assert_eq!(y[0], want);
    // all scalar: a scalar output; no inputs at all: one too
    let b = Expression::new(&["a"], &[], "2 * a");
    let p = Probe::new(b, &[scalar()], DT).unwrap();
    assert_eq!(p.ports()[0].signal, Some(scalar()));
    let mut b = Expression::new(&[], &[("w", 2.0)], "w * pi");
    b.kind = Some(Kind::Velocity);
    let mut p = Probe::new(b, &[], DT).unwrap();
    assert_eq!(p.ports()[0].signal, Some(Signal::new(1, Kind::Velocity)));
    assert_eq!(p.output(&[]).unwrap()[0], [2.0 * std::f64::consts::PI]);
    // an input the formula does not use keeps its port
    let b = Expression::new(&["a", "unused"], &[], "a + 1");
    let mut p = Probe::new(b, &[scalar(), v3], DT).unwrap();
    assert_eq!(p.output(&[&[1.0], &[9.0; 3]]).unwrap()[0], [2.0; 3]);
}

/// The problem of `expr` of inputs `x`, `y` (and parameter `k`), with the
/// character it points at.
fn problem(expr: &str) -> (String, Option<usize>) {
    let b = Expression::new(&["x", "y"], &[("k", 1.0)], expr);
    match Probe::new(b, &[scalar(), scalar()], DT).unwrap_err() {
        ProbeError::Param(p) => {
            assert_eq!(p.param, "expr");
            (p.message, p.offset)
        }
        e => panic!("{e}"),
    }
}

#[test]
fn errors_point_at_their_character() {
    let cases: [(&str, usize, &str); 14] = [
        ("x + * y", 4, "expected a number, a name or `(`, found `*`"),
        (
            "x + kk",
            4,
            "unknown name `kk`: did you mean `k`? the formula may name inputs `x`, `y`, parameters `k`, the constant `pi`",
        ),
        ("sine(x)", 0, "unknown function `sine`: did you mean `sin`?"),
        ("atan2(x)", 0, "`atan2` takes 2 arguments but is given 1"),
        ("sin(x, y)", 0, "`sin` takes 1 argument but is given 2"),
        (
            "(x + y",
            6,
            "expected `)` to close the `(` at character 1, found the end of the formula",
        ),
        ("x + y)", 5, "a `)` that closes no `(`"),
        (
            "x y",
            2,
            "expected an operator or the end of the formula, found `y`",
        ),
        ("x # y", 2, "unexpected character `#`"),
        ("", 0, "the formula is empty"),
        ("1e+", 1, "a number's exponent needs digits"),
        ("x(2)", 0, "`x` is an input, not a function"),
        ("sqrt + 1", 0, "`sqrt` is a function: call it as sqrt(...)"),
        ("+x", 0, "(there is no unary plus)"),
    ];
    for (expr, offset, says) in cases {
        let (message, at) = problem(expr);
        assert_eq!(at, Some(offset), "{expr}: {message}");
        assert!(
            message.starts_with(&format!("character {}: ", offset + 1)),
            "{expr}: {message}"
        );
        assert!(message.contains(says), "{expr}: {message}");
    }
}

/// Formulas nested deeper than the limit (parentheses, unary minus, `^`,
/// calls, a long chain of one operator) are refused with their own message,
/// however deep: ten thousand levels used to overflow the stack (found by
/// the `expression` fuzz target). The limit itself is allowed.
#[test]
fn formulas_nested_too_deep_are_refused_not_overflowed() {
    use fpiac::blocks::expression::parse::MAX_DEPTH;
    let deep = |n: usize| {
        [
            format!("{}x{}", "(".repeat(n), ")".repeat(n)),
            format!("{}x", "-".repeat(n)),
            format!("{}x", "x^".repeat(n)),
            format!("{}x{}", "sin(".repeat(n), ")".repeat(n)),
            vec!["x"; n + 1].join(" + "),
            vec!["x"; n + 1].join(" * "),
        ]
    };
    for expr in deep(10_000).iter().chain(&deep(MAX_DEPTH + 1)) {
        let (message, _) = problem(expr);
        let says = format!("the formula nests more than {MAX_DEPTH} levels deep");
        assert!(message.contains(&says), "{}...: {message}", &expr[..20]);
    }
    // at the limit: a tree of height MAX_DEPTH, or MAX_DEPTH parentheses
    let at_limit = [
        format!("{}x{}", "(".repeat(MAX_DEPTH), ")".repeat(MAX_DEPTH)),
        vec!["x"; MAX_DEPTH].join(" + "),
        format!("{}x", "-".repeat(MAX_DEPTH - 1)),
    ];
    for expr in &at_limit {
        let b = Expression::new(&["x", "y"], &[], expr);
        let mut p = Probe::new(b, &[scalar(), scalar()], DT).unwrap();
        assert!(p.output(&[&[1.0], &[0.0]]).unwrap()[0][0].is_finite());
    }
}

#[test]
fn bad_names_and_values_are_refused() {
    let refuse = |b: Expression, param: &str, says: &str| match Probe::new(b, &[scalar()], DT) {
        Err(ProbeError::Param(p)) => {
            assert_eq!(p.param, param, "{}", p.message);
            assert!(p.message.contains(says), "{}", p.message);
        }
        other => panic!("{other:?}"),
    };
    refuse(
        Expression::new(&["pi"], &[], "pi"),
        "inputs",
        "`pi` is the constant pi",
    );
    refuse(
        Expression::new(&["exp"], &[], "1"),
        "inputs",
        "`exp` is the name of a function",
    );
    refuse(
        Expression::new(&["2x"], &[], "1"),
        "inputs",
        "`2x` is not a name",
    );
    let b = Expression::new(&["x"], &[("g", f64::INFINITY)], "g * x");
    refuse(b, "parameters.g", "must be finite, got inf");
    let b = Expression::new(&["x"], &[("x", 1.0)], "x");
    refuse(b, "parameters.x", "`x` is the name of an input too");
    let b = Expression::new(&["x", "x"], &[], "x");
    match Probe::new(b, &[scalar(), scalar()], DT) {
        Err(ProbeError::Param(p)) => assert!(p.message.contains("named twice")),
        other => panic!("{other:?}"),
    }
}

#[test]
fn non_scalar_inputs_of_different_sizes_are_refused_by_name() {
    let b = Expression::new(&["a", "s", "b"], &[], "a + s + b");
    let err = Probe::new(
        b,
        &[
            Signal::new(2, Kind::Scalar),
            scalar(),
            Signal::new(3, Kind::Scalar),
        ],
        DT,
    )
    .unwrap_err();
    assert_eq!(
        err.to_string(),
        "input `b`: has 3 components but `a` has 2: each input of a formula has one component (used for every component) or as many as the other non-scalar inputs"
    );
}

/// A formula tree, evaluated here by Rust directly and written as text.
#[derive(Debug, Clone)]
enum T {
    X,
    Y,
    K,
    Num(f64),
    Neg(Box<T>),
    Bin(char, Box<T>, Box<T>),
    F1(&'static str, Box<T>),
    F2(&'static str, Box<T>, Box<T>),
}

impl T {
    fn eval(&self, x: f64, y: f64, k: f64) -> f64 {
        match self {
            T::X => x,
            T::Y => y,
            T::K => k,
            T::Num(v) => *v,
            T::Neg(a) => -a.eval(x, y, k),
            T::Bin(op, a, b) => {
                let (a, b) = (a.eval(x, y, k), b.eval(x, y, k));
                match op {
                    '+' => a + b,
                    '-' => a - b,
                    '*' => a * b,
                    '/' => a / b,
                    _ => a.powf(b),
                }
            }
            T::F1(f, a) => {
                let a = a.eval(x, y, k);
                match *f {
                    "sin" => a.sin(),
                    "exp" => a.exp(),
                    "sqrt" => a.sqrt(),
                    "abs" => a.abs(),
                    _ => a.tanh(),
                }
            }
            T::F2(f, a, b) => {
                let (a, b) = (a.eval(x, y, k), b.eval(x, y, k));
                match *f {
                    "atan2" => a.atan2(b),
                    "min" => a.min(b),
                    _ => a.max(b),
                }
            }
        }
    }

    /// Fully parenthesised.
    fn text(&self) -> String {
        match self {
            T::X => "x".into(),
            T::Y => "y".into(),
            T::K => "k".into(),
            T::Num(v) => format!("{v:?}"),
            T::Neg(a) => format!("(-{})", a.text()),
            T::Bin(op, a, b) => format!("({} {op} {})", a.text(), b.text()),
            T::F1(f, a) => format!("{f}({})", a.text()),
            T::F2(f, a, b) => format!("{f}({}, {})", a.text(), b.text()),
        }
    }
}

fn tree() -> impl Strategy<Value = T> {
    let leaf = prop_oneof![
        Just(T::X),
        Just(T::Y),
        Just(T::K),
        (0.0..10.0f64).prop_map(T::Num),
    ];
    leaf.prop_recursive(5, 40, 2, |inner| {
        prop_oneof![
            inner.clone().prop_map(|a| T::Neg(Box::new(a))),
            (
                prop::sample::select(vec!['+', '-', '*', '/', '^']),
                inner.clone(),
                inner.clone()
            )
                .prop_map(|(op, a, b)| T::Bin(op, Box::new(a), Box::new(b))),
            (
                prop::sample::select(vec!["sin", "exp", "sqrt", "abs", "tanh"]),
                inner.clone()
            )
                .prop_map(|(f, a)| T::F1(f, Box::new(a))),
            (
                prop::sample::select(vec!["atan2", "min", "max"]),
                inner.clone(),
                inner
            )
                .prop_map(|(f, a, b)| T::F2(f, Box::new(a), Box::new(b))),
        ]
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// Any formula computes what Rust computes for its tree, bit for bit.
    #[test]
    fn random_formulas_are_evaluated_as_their_trees(
        t in tree(), x in -3.0..3.0f64, y in -3.0..3.0f64, k in -3.0..3.0f64,
    ) {
        let got = at(&t.text(), &[("k", k)], x, y);
        let want = t.eval(x, y, k);
        prop_assert!(same(got, want), "{} = {got}, want {want}", t.text());
    }
}
