//! Where the parts of a RON text are, as `ron`'s own parser finds them: no
//! text search, so a comment or a string that looks like a block, a wire or
//! a parameter is never mistaken for one.
//!
//! [`Spans::of`] walks the text with `ron` (the same options as graph
//! files) and records every map or struct entry (its key and the key's
//! offset), every list element and every string value (its offset), each
//! with its parent. The offsets come from the parser itself: keys and
//! strings without escapes are borrowed from the text, so their position is
//! exact. The walk records as it goes, so on a syntax error everything
//! before the error is kept: what a syntax error needs to name its block.
//!
//! [`list_items`] gives the elements of a RON list, each as its text (for
//! `--grid NAME=[...]`).

use ron::value::RawValue;
use serde::de::{self, DeserializeSeed, MapAccess, SeqAccess, Visitor};
use std::cell::RefCell;
use std::collections::HashMap;
use std::fmt;

/// One part of a RON text: the root, an entry of a map or a struct, or an
/// element of a list or a tuple.
#[derive(Debug, Clone, PartialEq)]
pub struct Part {
    /// The entry's key (a struct field name or a map key); `None` for the
    /// root and for list elements.
    pub key: Option<String>,
    /// Byte offset of the key, or for a list element of its first string;
    /// `None` when the parser did not lend it (a key with escapes, a number).
    pub at: Option<usize>,
    /// The value when it is a string, with its offset when known.
    pub string: Option<(String, Option<usize>)>,
    /// The enclosing part (`None` for the root).
    pub parent: Option<usize>,
}

/// Every part of a RON text, in text order (parents before children).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Spans {
    parts: Vec<Part>,
    /// The children of each part, in text order.
    kids: Vec<Vec<usize>>,
    /// The first child of a part with a key, by part and key: a block of a
    /// graph of 10^5 blocks is found without a scan.
    keyed: HashMap<(usize, String), usize>,
}

impl Spans {
    /// Walks `text` with `ron`; on a syntax error the parts before it are
    /// kept.
    pub fn of(text: &str) -> Spans {
        let parts = RefCell::new(vec![Part {
            key: None,
            at: None,
            string: None,
            parent: None,
        }]);
        let walk = Walk {
            parts: &parts,
            text,
            me: 0,
        };
        let _ = crate::engine::text::ron::ron_options().from_str_seed(text, walk);
        let parts = parts.into_inner();
        let mut kids = vec![Vec::new(); parts.len()];
        let mut keyed = HashMap::new();
        for (c, part) in parts.iter().enumerate() {
            if let Some(p) = part.parent {
                kids[p].push(c);
                if let Some(k) = &part.key {
                    keyed.entry((p, k.clone())).or_insert(c);
                }
            }
        }
        Spans { parts, kids, keyed }
    }

    /// How many parts there are (the root included).
    pub fn len(&self) -> usize {
        self.parts.len()
    }

    /// Whether there is no part at all (not even the root).
    pub fn is_empty(&self) -> bool {
        self.parts.is_empty()
    }

    /// The part with index `i` (0 is the root).
    pub fn part(&self, i: usize) -> &Part {
        &self.parts[i]
    }

    /// The children of part `i`, in text order.
    pub fn children(&self, i: usize) -> impl Iterator<Item = usize> + '_ {
        self.kids.get(i).into_iter().flatten().copied()
    }

    /// The child of part `i` whose key is `key` (the first, in text order).
    pub fn child(&self, i: usize, key: &str) -> Option<usize> {
        self.keyed.get(&(i, key.to_string())).copied()
    }

    /// The part at the dotted `path` of keys below part `i`, stepping
    /// through one-entry maps (type tags such as `{"Gain": (...)}`)
    /// transparently; list indices (`poles[1]`) are not followed. Returns
    /// the deepest part found and whether the whole path was.
    pub fn find(&self, i: usize, path: &str) -> (usize, bool) {
        let mut at = i;
        for seg in path.split('.') {
            let seg = seg.split('[').next().unwrap_or(seg);
            loop {
                if let Some(c) = self.child(at, seg) {
                    at = c;
                    break;
                }
                let kids: Vec<usize> = self.children(at).collect();
                match kids[..] {
                    [tag] if self.parts[tag].key.is_some() => at = tag,
                    _ => return (at, false),
                }
            }
        }
        (at, true)
    }

    /// Where part `i` is: its own offset, or else the first known offset
    /// inside it (a tuple `("a.y", "b.u")` is where its first string is).
    pub fn first_at(&self, i: usize) -> Option<usize> {
        self.parts[i].at.or_else(|| {
            self.descendants(i)
                .into_iter()
                .find_map(|c| self.parts[c].at)
        })
    }

    /// The parts below part `i` (all depths), in text order.
    pub fn descendants(&self, i: usize) -> Vec<usize> {
        let mut out = Vec::new();
        let mut stack: Vec<usize> = self.children(i).collect();
        while let Some(c) = stack.pop() {
            out.push(c);
            stack.extend(self.children(c));
        }
        out.sort_unstable();
        out
    }
}

/// The seed that walks one value and records it as part `me`.
struct Walk<'a, 't> {
    parts: &'a RefCell<Vec<Part>>,
    text: &'t str,
    me: usize,
}

/// The offset of `s` in `text`, if `s` is borrowed from it.
fn offset_in(text: &str, s: &str) -> Option<usize> {
    let start = text.as_ptr() as usize;
    let p = s.as_ptr() as usize;
    (p >= start && p + s.len() <= start + text.len()).then(|| p - start)
}

impl Walk<'_, '_> {
    fn push(&self, key: Option<String>, at: Option<usize>) -> usize {
        let mut parts = self.parts.borrow_mut();
        parts.push(Part {
            key,
            at,
            string: None,
            parent: Some(self.me),
        });
        parts.len() - 1
    }

    fn child(&self, me: usize) -> Walk<'_, '_> {
        Walk {
            parts: self.parts,
            text: self.text,
            me,
        }
    }
}

impl<'de> DeserializeSeed<'de> for Walk<'_, '_> {
    type Value = ();
    fn deserialize<D: de::Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        d.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for Walk<'_, '_> {
    type Value = ();

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("any RON value")
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<(), A::Error> {
        while let Some((key, at)) = map.next_key_seed(KeySeed(self.text))? {
            let c = self.push(Some(key), at);
            map.next_value_seed(self.child(c))?;
        }
        Ok(())
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<(), A::Error> {
        loop {
            let c = self.push(None, None);
            if seq.next_element_seed(self.child(c))?.is_none() {
                self.parts.borrow_mut().pop();
                return Ok(());
            }
        }
    }

    fn visit_borrowed_str<E>(self, s: &'de str) -> Result<(), E> {
        let at = offset_in(self.text, s);
        let mut parts = self.parts.borrow_mut();
        let me = &mut parts[self.me];
        me.string = Some((s.to_string(), at));
        if me.key.is_none() && me.at.is_none() {
            me.at = at;
        }
        Ok(())
    }

    fn visit_str<E>(self, s: &str) -> Result<(), E> {
        self.parts.borrow_mut()[self.me].string = Some((s.to_string(), None));
        Ok(())
    }

    fn visit_some<D: de::Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        d.deserialize_any(self)
    }

    fn visit_newtype_struct<D: de::Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        d.deserialize_any(self)
    }

    fn visit_bool<E>(self, _: bool) -> Result<(), E> {
        Ok(())
    }
    fn visit_i64<E>(self, _: i64) -> Result<(), E> {
        Ok(())
    }
    fn visit_u64<E>(self, _: u64) -> Result<(), E> {
        Ok(())
    }
    fn visit_i128<E>(self, _: i128) -> Result<(), E> {
        Ok(())
    }
    fn visit_u128<E>(self, _: u128) -> Result<(), E> {
        Ok(())
    }
    fn visit_f64<E>(self, _: f64) -> Result<(), E> {
        Ok(())
    }
    fn visit_char<E>(self, _: char) -> Result<(), E> {
        Ok(())
    }
    fn visit_bytes<E>(self, _: &[u8]) -> Result<(), E> {
        Ok(())
    }
    fn visit_unit<E>(self) -> Result<(), E> {
        Ok(())
    }
    fn visit_none<E>(self) -> Result<(), E> {
        Ok(())
    }
}

/// Reads a key as text, with its offset when the parser lends it.
struct KeySeed<'t>(&'t str);

impl<'de> DeserializeSeed<'de> for KeySeed<'_> {
    type Value = (String, Option<usize>);
    fn deserialize<D: de::Deserializer<'de>>(self, d: D) -> Result<Self::Value, D::Error> {
        d.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for KeySeed<'_> {
    type Value = (String, Option<usize>);

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a key")
    }
    fn visit_borrowed_str<E>(self, s: &'de str) -> Result<Self::Value, E> {
        Ok((s.to_string(), offset_in(self.0, s)))
    }
    fn visit_str<E>(self, s: &str) -> Result<Self::Value, E> {
        Ok((s.to_string(), None))
    }
    fn visit_bool<E>(self, v: bool) -> Result<Self::Value, E> {
        Ok((v.to_string(), None))
    }
    fn visit_i64<E>(self, v: i64) -> Result<Self::Value, E> {
        Ok((v.to_string(), None))
    }
    fn visit_u64<E>(self, v: u64) -> Result<Self::Value, E> {
        Ok((v.to_string(), None))
    }
    fn visit_f64<E>(self, v: f64) -> Result<Self::Value, E> {
        Ok((v.to_string(), None))
    }
    fn visit_char<E>(self, v: char) -> Result<Self::Value, E> {
        Ok((v.to_string(), None))
    }
    fn visit_unit<E>(self) -> Result<Self::Value, E> {
        Ok(("()".to_string(), None))
    }
}

/// One level of a RON value: its elements if it is a list, each as raw text.
enum Level<'de> {
    #[cfg_attr(not(feature = "sweep"), allow(dead_code))]
    Elements(Vec<&'de RawValue>),
    Other,
}

impl<'de> de::Deserialize<'de> for Level<'de> {
    fn deserialize<D: de::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Level<'de>;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("any RON value")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Level<'de>, A::Error> {
                while map
                    .next_entry::<de::IgnoredAny, de::IgnoredAny>()?
                    .is_some()
                {}
                Ok(Level::Other)
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Level<'de>, A::Error> {
                let mut out = Vec::new();
                while let Some(v) = seq.next_element::<&'de RawValue>()? {
                    out.push(v);
                }
                Ok(Level::Elements(out))
            }
            fn visit_some<D: de::Deserializer<'de>>(self, d: D) -> Result<Level<'de>, D::Error> {
                de::Deserialize::deserialize(d)
            }
            fn visit_newtype_struct<D: de::Deserializer<'de>>(
                self,
                d: D,
            ) -> Result<Level<'de>, D::Error> {
                de::Deserialize::deserialize(d)
            }
            fn visit_bool<E>(self, _: bool) -> Result<Level<'de>, E> {
                Ok(Level::Other)
            }
            fn visit_i64<E>(self, _: i64) -> Result<Level<'de>, E> {
                Ok(Level::Other)
            }
            fn visit_u64<E>(self, _: u64) -> Result<Level<'de>, E> {
                Ok(Level::Other)
            }
            fn visit_f64<E>(self, _: f64) -> Result<Level<'de>, E> {
                Ok(Level::Other)
            }
            fn visit_char<E>(self, _: char) -> Result<Level<'de>, E> {
                Ok(Level::Other)
            }
            fn visit_str<E>(self, _: &str) -> Result<Level<'de>, E> {
                Ok(Level::Other)
            }
            fn visit_bytes<E>(self, _: &[u8]) -> Result<Level<'de>, E> {
                Ok(Level::Other)
            }
            fn visit_unit<E>(self) -> Result<Level<'de>, E> {
                Ok(Level::Other)
            }
            fn visit_none<E>(self) -> Result<Level<'de>, E> {
                Ok(Level::Other)
            }
        }
        d.deserialize_any(V)
    }
}

/// The byte offset in `text` of the character at byte `offset` of the
/// value of the RON string literal that follows position `from` (after
/// blanks and a `:`, as after a field's name): the literal's escapes
/// (`\n`, `\"`, `\u{..}`, ...) are counted as they are written, a raw
/// string (`r#"..."#`) as its text. `offset` may be the value's length (the
/// closing quote). `None` when no string literal is there or it is shorter.
pub fn char_in_literal(text: &str, from: usize, offset: usize) -> Option<usize> {
    let rest = text.get(from..)?;
    let skip = rest.find(|c: char| !(c.is_whitespace() || c == ':'))?;
    let (lit, base) = (&rest[skip..], from + skip);
    if let Some(raw) = lit.strip_prefix('r') {
        let hashes = raw.bytes().take_while(|&b| b == b'#').count();
        let body = raw.get(hashes..)?.strip_prefix('"')?;
        return (offset <= body.len()).then_some(base + 1 + hashes + 1 + offset);
    }
    let body = lit.strip_prefix('"')?;
    let (mut i, mut decoded) = (0, 0);
    while i <= body.len() {
        if decoded >= offset {
            return (decoded == offset).then_some(base + 1 + i);
        }
        let c = body[i..].chars().next()?;
        match c {
            '"' => return None,
            '\\' => {
                let (written, value) = escape(&body[i + 1..])?;
                i += 1 + written;
                decoded += value;
            }
            c => {
                i += c.len_utf8();
                decoded += c.len_utf8();
            }
        }
    }
    None
}

/// The escape after a `\` at the start of `s`: how many bytes it is
/// written with (after the backslash) and how many its value has.
fn escape(s: &str) -> Option<(usize, usize)> {
    let hex = |h: &str| u32::from_str_radix(h, 16).ok().and_then(char::from_u32);
    match s.as_bytes().first()? {
        b'u' if s[1..].starts_with('{') => {
            let close = s.find('}')?;
            Some((close + 1, hex(&s[2..close])?.len_utf8()))
        }
        b'u' => Some((5, hex(s.get(1..5)?)?.len_utf8())),
        b'x' => Some((3, hex(s.get(1..3)?)?.len_utf8())),
        _ => Some((1, 1)),
    }
}

/// Why a text is not a RON list `[V1, V2, ...]`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ListError {
    /// Valid RON, but not `[V1, V2, ...]`.
    #[error("it is not a list [V1, V2, ...]")]
    NotAList,
    /// Not RON: the parser's error.
    #[error("it is not valid RON: {0}")]
    Ron(Box<ron::error::SpannedError>),
}

/// The elements of the RON list `text` (`[a, b, ...]`), each as its text.
#[cfg_attr(not(feature = "sweep"), allow(dead_code))]
pub fn list_items(text: &str) -> Result<Vec<String>, ListError> {
    let options = crate::engine::text::ron::ron_options();
    match options.from_str::<Level<'_>>(text) {
        Ok(Level::Elements(items)) if text.trim_start().starts_with('[') => Ok(items
            .into_iter()
            .map(|v| v.trim().get_ron().to_string())
            .collect()),
        Ok(_) => Err(ListError::NotAList),
        Err(e) => Err(ListError::Ron(Box::new(e))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = r#"// "g": {"Gain": (k: 9.0)}, ("a.y", "g.u")
(
    dt: 0.1, /* log: ["g.y"] */
    blocks: {
        "a": {"Ramp": (rate: [1.0])},
        "g": {"Gain": (k: 2.0)},
    },
    wires: [("a.q", "g.u")],
    log: ["g.y"],
)"#;

    #[test]
    fn keys_and_strings_are_found_where_the_parser_read_them_never_in_comments() {
        let s = Spans::of(TEXT);
        let blocks = s.child(0, "blocks").unwrap();
        let g = s.child(blocks, "g").unwrap();
        assert_eq!(
            s.part(g).at,
            TEXT.find("\"g\": {\"Gain\": (k: 2").map(|i| i + 1)
        );
        let (k, whole) = s.find(g, "k");
        assert!(whole);
        assert_eq!(s.part(k).at, TEXT.find("k: 2.0"));
        let wires = s.child(0, "wires").unwrap();
        let wire = s.children(wires).next().unwrap();
        let ends: Vec<_> = s
            .children(wire)
            .map(|c| s.part(c).string.clone().unwrap().0)
            .collect();
        assert_eq!(ends, ["a.q", "g.u"]);
        let log = s.child(0, "log").unwrap();
        let y = s.children(log).next().unwrap();
        assert_eq!(s.part(y).at, TEXT.rfind("g.y"));
    }

    #[test]
    fn a_syntax_error_keeps_the_parts_before_it() {
        let broken = TEXT.replace("(k: 2.0)", "(k: 2.0 3.0)");
        let s = Spans::of(&broken);
        let blocks = s.child(0, "blocks").unwrap();
        assert!(s.child(blocks, "a").is_some());
        assert!(s.child(blocks, "g").is_some());
        assert!(s.child(0, "wires").is_none());
    }

    #[test]
    fn characters_of_string_literals_are_found_past_escapes_and_in_raw_strings() {
        let text = r####"(a: "x\ty\u{e9}z", b: r#"p"q"#)"####;
        let a = text.find("a:").unwrap() + 1;
        // "x\ty\u{e9}z" is x, tab, y, é (2 bytes), z
        let at = |o| char_in_literal(text, a, o).map(|i| &text[i..i + 1]);
        assert_eq!(at(0), Some("x"));
        assert_eq!(at(1), Some("\\"));
        assert_eq!(at(2), Some("y"));
        assert_eq!(at(3), Some("\\"));
        assert_eq!(at(5), Some("z"));
        assert_eq!(at(6), Some("\""));
        assert_eq!(at(4), None);
        assert_eq!(at(7), None);
        let b = text.find("b:").unwrap() + 1;
        let i = char_in_literal(text, b, 2).unwrap();
        assert_eq!(&text[i..i + 1], "q");
    }

    #[test]
    fn list_items_are_the_parsers_elements() {
        assert_eq!(
            list_items(r#"[[4.0], [8.0, 1.0], "a,]b", (x: 1)]"#).unwrap(),
            ["[4.0]", "[8.0, 1.0]", "\"a,]b\"", "(x: 1)"]
        );
        assert!(list_items("[1.0, [2.0]").is_err());
        assert!(list_items("(1.0, 2.0)").is_err());
    }
}
