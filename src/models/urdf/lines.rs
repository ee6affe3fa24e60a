//! Where an element is in a URDF file's text, for error messages (the
//! parser keeps no positions).

/// The 1-based line of the `<joint ... name="NAME" ... type=...>` tag
/// (a joint of the robot, not one named inside a `<transmission>`, which
/// has no `type`), outside comments.
pub fn joint_line(text: &str, name: &str) -> Option<usize> {
    tag_start(text, "joint", name).map(|at| line_of(text, at))
}

/// The 1-based line of the first `<CHILD` tag inside the joint `name`.
pub fn joint_child_line(text: &str, name: &str, child: &str) -> Option<usize> {
    child_line(text, "joint", name, child)
}

/// The 1-based line of the first `<CHILD` tag inside the link `name`
/// (`<mass`, `<inertia`, `<origin` of its `<inertial>`).
pub fn link_child_line(text: &str, name: &str, child: &str) -> Option<usize> {
    child_line(text, "link", name, child)
}

/// The 1-based line of the first `<CHILD` tag inside the `<ELEMENT>` named
/// `name`.
fn child_line(text: &str, element: &str, name: &str, child: &str) -> Option<usize> {
    let start = tag_start(text, element, name)?;
    let tag_end = text[start..].find('>').map_or(text.len(), |e| start + e);
    if text[..tag_end].ends_with('/') {
        return None; // <joint ... /> has no children
    }
    let end = text[start..]
        .find(&format!("</{element}>"))
        .map_or(text.len(), |e| start + e);
    let open = format!("<{child}");
    let at = text[start..end].find(&open)? + start;
    Some(line_of(text, at))
}

/// The 1-based line of the `<link name="NAME">` tag, outside comments.
pub fn link_line(text: &str, name: &str) -> Option<usize> {
    tag_start(text, "link", name).map(|at| line_of(text, at))
}

/// The 1-based line of byte offset `at`.
pub fn line_of(text: &str, at: usize) -> usize {
    text[..at].matches('\n').count() + 1
}

/// The byte offset of the first `<ELEMENT` tag outside comments whose
/// `name` attribute is `name` (joints: that also has a `type`).
fn tag_start(text: &str, element: &str, name: &str) -> Option<usize> {
    let open = format!("<{element}");
    let mut from = 0;
    while let Some(i) = text[from..].find(&open) {
        let at = from + i;
        from = at + open.len();
        let after = text[from..].chars().next();
        if !after.is_some_and(char::is_whitespace) || in_comment(text, at) {
            continue;
        }
        let end = text[from..].find('>').map_or(text.len(), |e| from + e);
        let tag = &text[from..end];
        if attribute(tag, "name") == Some(name)
            && (element != "joint" || attribute(tag, "type").is_some())
        {
            return Some(at);
        }
    }
    None
}

/// Whether byte `at` is inside a `<!-- ... -->` comment.
fn in_comment(text: &str, at: usize) -> bool {
    match text[..at].rfind("<!--") {
        None => false,
        Some(open) => text[open..at].find("-->").is_none(),
    }
}

/// The value of attribute `key` in the inside of a tag.
fn attribute<'a>(tag: &'a str, key: &str) -> Option<&'a str> {
    let mut rest = tag;
    while let Some(i) = rest.find(key) {
        let before = rest[..i].chars().next_back();
        let after = rest[i + key.len()..].trim_start();
        rest = &rest[i + key.len()..];
        if before.is_some_and(|c| !c.is_whitespace()) {
            continue;
        }
        let Some(value) = after.strip_prefix('=') else {
            continue;
        };
        let value = value.trim_start();
        let quote = value.chars().next()?;
        if quote != '"' && quote != '\'' {
            continue;
        }
        let body = &value[1..];
        return body.find(quote).map(|e| &body[..e]);
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "<robot name=\"r\">\n<!-- <joint name=\"a\" type=\"fixed\"> -->\n<link name=\"base\"/>\n<joint name='a' type=\"floating\">\n  <parent link=\"base\"/>\n  <mimic joint=\"b\"/>\n</joint>\n<transmission><joint name=\"b\"></joint></transmission>\n<joint  name=\"b\" type=\"revolute\"/>\n</robot>\n";

    #[test]
    fn finds_joints_links_and_children_outside_comments() {
        assert_eq!(joint_line(TEXT, "a"), Some(4));
        assert_eq!(joint_child_line(TEXT, "a", "mimic"), Some(6));
        assert_eq!(joint_line(TEXT, "b"), Some(9));
        assert_eq!(link_line(TEXT, "base"), Some(3));
        assert_eq!(joint_line(TEXT, "c"), None);
        assert_eq!(joint_child_line(TEXT, "b", "mimic"), None);
    }
}
