//! How deep a URDF file's elements nest, read before the XML parser sees the
//! text: the parser recurses once per level, so a file of a hundred thousand
//! nested elements would overflow the stack. A URDF nests a handful of
//! levels (`robot`, `link`, `visual`, `geometry`, `mesh`; a Gazebo or
//! ros2_control section a few more), so [`MAX_NESTING`] leaves ample room.

/// The deepest nesting of elements a URDF file may have.
pub const MAX_NESTING: usize = 64;

/// The byte offset of the first start tag nested deeper than `limit`, if
/// any. Comments, CDATA sections, processing instructions and declarations
/// (`<!DOCTYPE ...>`) are skipped; a `>` inside a quoted attribute value does
/// not end its tag. One pass over the text; text that is not well-formed is
/// left to the parser.
pub fn too_deep(text: &str, limit: usize) -> Option<usize> {
    let b = text.as_bytes();
    let mut depth = 0usize;
    let mut i = 0;
    while let Some(lt) = b[i..].iter().position(|&c| c == b'<') {
        let at = i + lt;
        let rest = &text[at..];
        let skip_to = |end: &str| rest.find(end).map_or(b.len(), |e| at + e + end.len());
        i = if rest.starts_with("<!--") {
            skip_to("-->")
        } else if rest.starts_with("<![CDATA[") {
            skip_to("]]>")
        } else if rest.starts_with("<?") {
            skip_to("?>")
        } else if rest.starts_with("<!") || rest.starts_with("</") {
            if rest.starts_with("</") {
                depth = depth.saturating_sub(1);
            }
            skip_to(">")
        } else {
            let end = tag_end(b, at + 1);
            if b[..end].ends_with(b"/>") {
                end
            } else {
                depth += 1;
                if depth > limit {
                    return Some(at);
                }
                end
            }
        };
    }
    None
}

/// The offset just after the `>` that ends the tag whose name starts at
/// `from` (quoted attribute values skipped), or the text's end.
fn tag_end(b: &[u8], from: usize) -> usize {
    let mut quote = None;
    for (k, &c) in b[from..].iter().enumerate() {
        match (quote, c) {
            (None, b'"' | b'\'') => quote = Some(c),
            (Some(q), _) if c == q => quote = None,
            (None, b'>') => return from + k + 1,
            _ => {}
        }
    }
    b.len()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_elements_not_comments_declarations_or_empty_tags() {
        let ok = r#"<?xml version="1.0"?><!DOCTYPE robot><robot name="r">
            <!-- <a><b><c> --><link name="a"><visual><geometry><box size="1 1 1"/>
            </geometry></visual></link><![CDATA[<x><y><z>]]><joint name="j>"/></robot>"#;
        assert_eq!(too_deep(ok, 4), None);
        assert_eq!(too_deep(ok, 3), ok.find("<geometry>"));
        let deep = format!("<robot>{}{}</robot>", "<x>".repeat(100), "</x>".repeat(100));
        assert_eq!(
            too_deep(&deep, MAX_NESTING),
            Some(7 + 3 * (MAX_NESTING - 1))
        );
        assert_eq!(too_deep(&deep, 101), None);
        assert_eq!(too_deep("<a><b", 1), Some(3));
    }
}
