//! Parsing wire endpoints: `"block.port"`, `"block.port[i]"`,
//! `"block.port[a..b]"`.

/// A parsed endpoint.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Endpoint<'a> {
    /// Block name.
    pub block: &'a str,
    /// Port name.
    pub port: &'a str,
    /// Component range `[a, b)` when the endpoint selects components.
    pub range: Option<(usize, usize)>,
}

/// Parses `text`; the error says what the form should be.
pub fn parse(text: &str) -> Result<Endpoint<'_>, String> {
    let form = "write `block.port`, `block.port[i]` or `block.port[a..b]`";
    let Some((block, rest)) = text.split_once('.') else {
        return Err(format!("`{text}` is not an endpoint: {form}"));
    };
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
    }
}
