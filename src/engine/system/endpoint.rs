//! Parsing wire endpoints: `"block.port"`, `"block.port[i]"`,
//! `"block.port[a..b]"`. The block may be a dotted path into subsystems
//! (`"controller.deformation.deformed[0]"`): the port is what follows the
//! last dot.

/// A parsed endpoint.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Endpoint<'a> {
    /// Block name, or dotted path into subsystems.
    pub block: &'a str,
    /// Port name.
    pub port: &'a str,
    /// Component range `[a, b)` when the endpoint selects components.
    pub range: Option<(usize, usize)>,
}

/// Why a text is not an endpoint; the message says what the form should be.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum EndpointError {
    /// No `block.port` (no dot, or an empty block or port name).
    #[error("`{0}` is not an endpoint: {FORM}")]
    NotAnEndpoint(String),
    /// A component selection without its closing bracket.
    #[error("`{0}`: missing `]`: {FORM}")]
    Unclosed(String),
    /// A component selection that is not `[i]` or `[a..b]` with `a < b`.
    #[error("`{text}`: bad component selection `[{selection}]`: {FORM}")]
    BadSelection {
        /// The endpoint as written.
        text: String,
        /// What is between the brackets.
        selection: String,
    },
}

impl<'a> Endpoint<'a> {
    /// Parses `text` (`block.port`, `block.port[i]`, `block.port[a..b]`).
    ///
    /// ```
    /// use fpiac::engine::Endpoint;
    /// let e = Endpoint::parse("controller.deformation.deformed[0]").unwrap();
    /// assert_eq!((e.block, e.port, e.range), ("controller.deformation", "deformed", Some((0, 1))));
    /// ```
    pub fn parse(text: &'a str) -> Result<Endpoint<'a>, EndpointError> {
        parse(text)
    }
}

/// The forms of an endpoint, as the errors give them.
const FORM: &str = "write `block.port`, `block.port[i]` or `block.port[a..b]`";

/// Parses `text`.
pub fn parse(text: &str) -> Result<Endpoint<'_>, EndpointError> {
    let head = text.split_once('[').map_or(text, |(h, _)| h);
    let Some(dot) = head.rfind('.') else {
        return Err(EndpointError::NotAnEndpoint(text.to_string()));
    };
    let (block, rest) = (&text[..dot], &text[dot + 1..]);
    let (port, range) = match rest.split_once('[') {
        None => (rest, None),
        Some((port, sel)) => {
            let sel = sel
                .strip_suffix(']')
                .ok_or_else(|| EndpointError::Unclosed(text.to_string()))?;
            let bad = || EndpointError::BadSelection {
                text: text.to_string(),
                selection: sel.to_string(),
            };
            let range = match sel.split_once("..") {
                Some((a, b)) => {
                    let a: usize = a.trim().parse().map_err(|_| bad())?;
                    let b: usize = b.trim().parse().map_err(|_| bad())?;
                    if b <= a {
                        return Err(bad());
                    }
                    (a, b)
                }
                None => {
                    let i: usize = sel.trim().parse().map_err(|_| bad())?;
                    (i, i + 1)
                }
            };
            (port, Some(range))
        }
    };
    if block.is_empty() || port.is_empty() {
        return Err(EndpointError::NotAnEndpoint(text.to_string()));
    }
    Ok(Endpoint { block, port, range })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_all_forms() {
        assert_eq!(
            parse("a.y").unwrap(),
            Endpoint {
                block: "a",
                port: "y",
                range: None
            }
        );
        assert_eq!(parse("a.y[2]").unwrap().range, Some((2, 3)));
        assert_eq!(parse("a.y[1..3]").unwrap().range, Some((1, 3)));
        assert_eq!(parse("ay"), Err(EndpointError::NotAnEndpoint("ay".into())));
        assert_eq!(parse("a.y[1"), Err(EndpointError::Unclosed("a.y[1".into())));
        let bad = |sel: &str| EndpointError::BadSelection {
            text: format!("a.y[{sel}]"),
            selection: sel.into(),
        };
        assert_eq!(parse("a.y[3..1]"), Err(bad("3..1")));
        assert_eq!(parse("a.y[x]"), Err(bad("x")));
        assert_eq!(parse(".y"), Err(EndpointError::NotAnEndpoint(".y".into())));
        assert_eq!(
            parse("a.y[x]").unwrap_err().to_string(),
            "`a.y[x]`: bad component selection `[x]`: write `block.port`, `block.port[i]` or `block.port[a..b]`"
        );
        let nested = parse("controller.deformation.deformed[0]").unwrap();
        assert_eq!(nested.block, "controller.deformation");
        assert_eq!(nested.port, "deformed");
        assert_eq!(nested.range, Some((0, 1)));
    }
}
