//! Parsing wire endpoints: `"block.port"`, `"block.port[i]"`,
//! `"block.port[a..b]"`. The block may be a dotted path into subsystems
//! (`"controller.deformation.deformed[0]"`): the port is what follows the
//! last dot.

/// A parsed endpoint.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Endpoint<'a> {
    /// Block name, or dotted path into subsystems.
    pub block: &'a str,
    /// Port name.
    pub port: &'a str,
    /// Component range `[a, b)` when the endpoint selects components.
    pub range: Option<(usize, usize)>,
}

/// Parses `text`; the error says what the form should be.
pub fn parse(text: &str) -> Result<Endpoint<'_>, String> {
    let form = "write `block.port`, `block.port[i]` or `block.port[a..b]`";
    let head = text.split_once('[').map_or(text, |(h, _)| h);
    let Some(dot) = head.rfind('.') else {
        return Err(format!("`{text}` is not an endpoint: {form}"));
    };
    let (block, rest) = (&text[..dot], &text[dot + 1..]);
    let (port, range) = match rest.split_once('[') {
        None => (rest, None),
        Some((port, sel)) => {
            let sel = sel
                .strip_suffix(']')
                .ok_or_else(|| format!("`{text}`: missing `]`: {form}"))?;
            let bad = || format!("`{text}`: bad component selection `[{sel}]`: {form}");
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
        return Err(format!("`{text}` is not an endpoint: {form}"));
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
        assert!(parse("ay").is_err());
        assert!(parse("a.y[3..1]").is_err());
        assert!(parse("a.y[x]").is_err());
        assert!(parse(".y").is_err());
        let nested = parse("controller.deformation.deformed[0]").unwrap();
        assert_eq!(nested.block, "controller.deformation");
        assert_eq!(nested.port, "deformed");
        assert_eq!(nested.range, Some((0, 1)));
    }
}
