//! The formula's text to a tree: a tokenizer and a precedence-climbing
//! parser that resolves every name as it reads it, each token with its byte
//! offset in the text, so that an error points at its character.
//!
//! The grammar (lowest precedence first):
//!
//! ```text
//! sum     = product (("+" | "-") product)*        left-associative
//! product = unary (("*" | "/") unary)*            left-associative
//! unary   = "-" unary | power
//! power   = atom ("^" unary)?                     right-associative
//! atom    = number | name | name "(" sum ("," sum)* ")" | "(" sum ")"
//! number  = digits ["." [digits]] [("e" | "E") ["+" | "-"] digits]
//!         | "." digits [("e" | "E") ["+" | "-"] digits]
//! name    = (letter | "_") (letter | digit | "_")*   (ASCII)
//! ```
//!
//! `^` binds tighter than unary minus (`-x^2 = -(x^2)`, `2^-1 = 0.5`, as in
//! most mathematical languages and Simulink's Fcn block) and groups to the
//! right (`a^b^c = a^(b^c)`).
//!
//! A formula nests at most [`MAX_DEPTH`] levels: its tree is at most that
//! high, and parentheses, calls, unary minus and `^` at most that deep
//! (the parser, the evaluator's compiler and the code generator recurse on
//! the tree, so a formula of ten thousand parentheses or of ten thousand
//! terms would otherwise overflow the stack).

use super::functions::Func;
use std::fmt;

/// What a name of the formula stands for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Name {
    /// Input `i`, in the order of the block's `inputs`.
    Input(usize),
    /// Parameter `i`, in the order of their names.
    Param(usize),
    /// The constant `pi`.
    Pi,
}

/// A binary operator.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BinOp {
    /// `+`
    Add,
    /// `-`
    Sub,
    /// `*`
    Mul,
    /// `/`
    Div,
    /// `^`, [`super::functions::ops::pow`].
    Pow,
}

impl BinOp {
    /// `a op b`: the one definition of each operator, which the evaluator
    /// and the compiled formula both use.
    #[inline(always)]
    pub fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            BinOp::Add => a + b,
            BinOp::Sub => a - b,
            BinOp::Mul => a * b,
            BinOp::Div => a / b,
            BinOp::Pow => super::functions::ops::pow(a, b),
        }
    }

    /// How tightly it binds (higher first).
    pub(crate) fn precedence(self) -> u8 {
        match self {
            BinOp::Add | BinOp::Sub => 1,
            BinOp::Mul | BinOp::Div => 2,
            BinOp::Pow => 4,
        }
    }
}

/// The formula as a tree, its names resolved.
#[derive(Debug, Clone, PartialEq)]
pub enum Ast {
    /// A number as written.
    Number(f64),
    /// An input, a parameter or `pi`.
    Name(Name),
    /// `-a`.
    Neg(Box<Ast>),
    /// `a op b`.
    Binary(BinOp, Box<Ast>, Box<Ast>),
    /// `f(a)` or `f(a, b)`.
    Call(Func, Vec<Ast>),
}

/// Why a formula cannot be read, and the byte offset (in the formula's
/// text) of the character it is about.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ExprError {
    /// Byte offset of the offending character in the formula.
    pub at: usize,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for ExprError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for ExprError {}

/// The names a formula may use: the block's inputs and parameters.
#[derive(Debug, Clone, Copy)]
pub struct Scope<'a> {
    /// The input names, in order.
    pub inputs: &'a [String],
    /// The parameter names, in order.
    pub params: &'a [&'a str],
}

impl Scope<'_> {
    fn name(&self, name: &str) -> Option<Name> {
        if let Some(i) = self.inputs.iter().position(|n| n == name) {
            Some(Name::Input(i))
        } else if let Some(i) = self.params.iter().position(|n| *n == name) {
            Some(Name::Param(i))
        } else {
            (name == "pi").then_some(Name::Pi)
        }
    }

    /// What the formula may name, for an error's hint.
    fn listing(&self) -> String {
        let mut parts = Vec::new();
        if !self.inputs.is_empty() {
            parts.push(format!(
                "inputs {}",
                quoted(self.inputs.iter().map(|s| s.as_str()))
            ));
        }
        if !self.params.is_empty() {
            parts.push(format!(
                "parameters {}",
                quoted(self.params.iter().copied())
            ));
        }
        parts.push("the constant `pi`".to_string());
        parts.join(", ")
    }

    fn all(&self) -> impl Iterator<Item = &str> {
        self.inputs
            .iter()
            .map(|s| s.as_str())
            .chain(self.params.iter().copied())
            .chain(["pi"])
    }
}

fn quoted<'a>(names: impl Iterator<Item = &'a str>) -> String {
    names
        .map(|n| format!("`{n}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Whether `s` can be a name in a formula.
pub fn is_name(s: &str) -> bool {
    let mut c = s.chars();
    c.next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && c.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// One token and where it starts.
#[derive(Debug, Clone, PartialEq)]
enum Tok<'t> {
    Number(f64),
    Name(&'t str),
    Op(char),
    Open,
    Close,
    Comma,
    End,
}

impl fmt::Display for Tok<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Tok::Number(x) => write!(f, "the number {x}"),
            Tok::Name(n) => write!(f, "`{n}`"),
            Tok::Op(c) => write!(f, "`{c}`"),
            Tok::Open => f.write_str("`(`"),
            Tok::Close => f.write_str("`)`"),
            Tok::Comma => f.write_str("`,`"),
            Tok::End => f.write_str("the end of the formula"),
        }
    }
}

/// The tokens of `text`, each with its byte offset (the last is `End`).
fn tokens(text: &str) -> Result<Vec<(Tok<'_>, usize)>, ExprError> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let c = b[i];
        let start = i;
        match c {
            b' ' | b'\t' | b'\n' | b'\r' => i += 1,
            b'+' | b'-' | b'*' | b'/' | b'^' => {
                out.push((Tok::Op(c as char), i));
                i += 1;
            }
            b'(' | b')' | b',' => {
                out.push((
                    match c {
                        b'(' => Tok::Open,
                        b')' => Tok::Close,
                        _ => Tok::Comma,
                    },
                    i,
                ));
                i += 1;
            }
            b'0'..=b'9' | b'.' => {
                let digits = |i: &mut usize| {
                    let s = *i;
                    while *i < b.len() && b[*i].is_ascii_digit() {
                        *i += 1;
                    }
                    *i > s
                };
                let whole = digits(&mut i);
                let mut fraction = false;
                if i < b.len() && b[i] == b'.' {
                    i += 1;
                    fraction = digits(&mut i);
                }
                if !whole && !fraction {
                    return Err(ExprError {
                        at: start,
                        message: "a `.` that starts no number (write 0.5, not .)".into(),
                    });
                }
                if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
                    let e = i;
                    i += 1;
                    if i < b.len() && (b[i] == b'+' || b[i] == b'-') {
                        i += 1;
                    }
                    if !digits(&mut i) {
                        return Err(ExprError {
                            at: e,
                            message: "a number's exponent needs digits (as in 1e-3)".into(),
                        });
                    }
                }
                let s = &text[start..i];
                let x = s
                    .parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| ExprError {
                        at: start,
                        message: format!("`{s}` is not a finite number"),
                    })?;
                out.push((Tok::Number(x), start));
            }
            c if c.is_ascii_alphabetic() || c == b'_' => {
                while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_') {
                    i += 1;
                }
                out.push((Tok::Name(&text[start..i]), start));
            }
            _ => {
                let ch = text[i..].chars().next().unwrap_or('?');
                return Err(ExprError {
                    at: i,
                    message: format!(
                        "unexpected character `{ch}` (a formula has numbers, names, + - * / ^, parentheses and commas)"
                    ),
                });
            }
        }
    }
    out.push((Tok::End, b.len()));
    Ok(out)
}

/// How deep a formula may nest: the height of its tree (an operator above
/// its operands, a function above its arguments) and the nesting of its
/// parentheses, calls, unary minus and `^`.
pub const MAX_DEPTH: usize = 200;

struct Parser<'t, 's> {
    toks: Vec<(Tok<'t>, usize)>,
    pos: usize,
    scope: &'s Scope<'s>,
    /// The parentheses, calls, unary minus and `^` open where the parser is.
    depth: usize,
}

/// A subtree and its height.
type Parsed = Result<(Ast, usize), ExprError>;

/// Parses `text` with the names of `scope`.
pub fn parse(text: &str, scope: &Scope<'_>) -> Result<Ast, ExprError> {
    let toks = tokens(text)?;
    let mut p = Parser {
        toks,
        pos: 0,
        scope,
        depth: 0,
    };
    if p.peek() == &Tok::End {
        return Err(ExprError {
            at: 0,
            message: "the formula is empty".into(),
        });
    }
    let (ast, _) = p.sum()?;
    match p.peek() {
        Tok::End => Ok(ast),
        Tok::Close => Err(p.error("a `)` that closes no `(`".into())),
        t => {
            let t = t.to_string();
            Err(p.error(format!(
                "expected an operator or the end of the formula, found {t}"
            )))
        }
    }
}

impl<'t> Parser<'t, '_> {
    fn peek(&self) -> &Tok<'t> {
        &self.toks[self.pos].0
    }

    fn at(&self) -> usize {
        self.toks[self.pos].1
    }

    fn next(&mut self) -> (Tok<'t>, usize) {
        let t = self.toks[self.pos].clone();
        if self.pos + 1 < self.toks.len() {
            self.pos += 1;
        }
        t
    }

    fn error(&self, message: String) -> ExprError {
        ExprError {
            at: self.at(),
            message,
        }
    }

    fn binary_op(&self, ops: &[(char, BinOp)]) -> Option<BinOp> {
        match self.peek() {
            Tok::Op(c) => ops.iter().find(|(o, _)| o == c).map(|(_, op)| *op),
            _ => None,
        }
    }

    /// The error of a formula nested deeper than [`MAX_DEPTH`], at the
    /// current token.
    fn too_deep(&self) -> ExprError {
        self.error(format!(
            "the formula nests more than {MAX_DEPTH} levels deep (operators, parentheses and \
             calls); split it into several Expression blocks"
        ))
    }

    /// A node of height `h`, refused above [`MAX_DEPTH`].
    fn node(&self, ast: Ast, h: usize) -> Parsed {
        if h > MAX_DEPTH {
            return Err(self.too_deep());
        }
        Ok((ast, h))
    }

    /// `inner` one level deeper (a parenthesis, a call's arguments, the
    /// operand of unary minus or the exponent), refused below [`MAX_DEPTH`].
    fn nested<T>(
        &mut self,
        inner: impl FnOnce(&mut Self) -> Result<T, ExprError>,
    ) -> Result<T, ExprError> {
        if self.depth >= MAX_DEPTH {
            return Err(self.too_deep());
        }
        self.depth += 1;
        let out = inner(self);
        self.depth -= 1;
        out
    }

    fn sum(&mut self) -> Parsed {
        let (mut a, mut h) = self.product()?;
        while let Some(op) = self.binary_op(&[('+', BinOp::Add), ('-', BinOp::Sub)]) {
            self.next();
            let (b, hb) = self.product()?;
            (a, h) = self.node(Ast::Binary(op, Box::new(a), Box::new(b)), h.max(hb) + 1)?;
        }
        Ok((a, h))
    }

    fn product(&mut self) -> Parsed {
        let (mut a, mut h) = self.unary()?;
        while let Some(op) = self.binary_op(&[('*', BinOp::Mul), ('/', BinOp::Div)]) {
            self.next();
            let (b, hb) = self.unary()?;
            (a, h) = self.node(Ast::Binary(op, Box::new(a), Box::new(b)), h.max(hb) + 1)?;
        }
        Ok((a, h))
    }

    fn unary(&mut self) -> Parsed {
        if self.peek() == &Tok::Op('-') {
            self.next();
            let (a, h) = self.nested(Self::unary)?;
            return self.node(Ast::Neg(Box::new(a)), h + 1);
        }
        self.power()
    }

    fn power(&mut self) -> Parsed {
        let (a, ha) = self.atom()?;
        if self.peek() == &Tok::Op('^') {
            self.next();
            let (b, hb) = self.nested(Self::unary)?;
            return self.node(
                Ast::Binary(BinOp::Pow, Box::new(a), Box::new(b)),
                ha.max(hb) + 1,
            );
        }
        Ok((a, ha))
    }

    fn atom(&mut self) -> Parsed {
        let (t, at) = self.next();
        match t {
            Tok::Number(x) => Ok((Ast::Number(x), 1)),
            Tok::Open => {
                let a = self.nested(Self::sum)?;
                if self.peek() != &Tok::Close {
                    let t = self.peek().to_string();
                    return Err(self.error(format!(
                        "expected `)` to close the `(` at character {}, found {t}",
                        at + 1
                    )));
                }
                self.next();
                Ok(a)
            }
            Tok::Name(name) if self.peek() == &Tok::Open => self.call(name, at),
            Tok::Name(name) => {
                if let Some(n) = self.scope.name(name) {
                    return Ok((Ast::Name(n), 1));
                }
                let message = if Func::named(name).is_some() {
                    format!("`{name}` is a function: call it as {name}(...)")
                } else {
                    let hint = super::closest(name, self.scope.all())
                        .map(|c| format!("did you mean `{c}`? "))
                        .unwrap_or_default();
                    format!(
                        "unknown name `{name}`: {hint}the formula may name {}",
                        self.scope.listing()
                    )
                };
                Err(ExprError { at, message })
            }
            t => Err(ExprError {
                at,
                message: format!(
                    "expected a number, a name or `(`, found {t}{}",
                    if matches!(t, Tok::Op('+')) {
                        " (there is no unary plus)"
                    } else {
                        ""
                    }
                ),
            }),
        }
    }

    /// `name(...)` with `(` next.
    fn call(&mut self, name: &str, at: usize) -> Parsed {
        let Some(f) = Func::named(name) else {
            let what = match self.scope.name(name) {
                Some(Name::Input(_)) => format!("`{name}` is an input, not a function"),
                Some(Name::Param(_)) => format!("`{name}` is a parameter, not a function"),
                Some(Name::Pi) => "`pi` is a constant, not a function".to_string(),
                None => {
                    let hint = super::closest(name, Func::NAMES.iter().copied())
                        .map(|c| format!("did you mean `{c}`? "))
                        .unwrap_or_default();
                    format!(
                        "unknown function `{name}`: {hint}the functions are {}",
                        Func::NAMES.join(" ")
                    )
                }
            };
            return Err(ExprError { at, message: what });
        };
        let open = self.next().1;
        let (args, h) = self.nested(|p| {
            let (first, mut h) = p.sum()?;
            let mut args = vec![first];
            while p.peek() == &Tok::Comma {
                p.next();
                let (a, ha) = p.sum()?;
                args.push(a);
                h = h.max(ha);
            }
            Ok((args, h))
        })?;
        if self.peek() != &Tok::Close {
            let t = self.peek().to_string();
            return Err(self.error(format!(
                "expected `,` or `)` to close the `(` of `{name}` at character {}, found {t}",
                open + 1
            )));
        }
        self.next();
        if args.len() != f.arity() {
            return Err(ExprError {
                at,
                message: format!(
                    "`{name}` takes {} but is given {}",
                    crate::engine::count(f.arity(), "argument"),
                    args.len()
                ),
            });
        }
        self.node(Ast::Call(f, args), h + 1)
    }
}
