//! Parsing the URDF text as XML (roxmltree): well-formedness, line numbers, and the leniencies
//! real URDFs need.
//!
//! XML namespaces are the one place where roxmltree is stricter than the URDF tools: files that use
//! a prefix they never declare (`<sensor:camera>`, `gazebo:...` attributes) are well-formed XML
//! 1.0 but not namespace-well-formed. Such a prefix gets a declaration on the root element (added
//! on the root's first line, so that every line number stays the file's), and parsing goes on.

use roxmltree::{Document, Node, ParsingOptions};
use std::borrow::Cow;

/// How many undeclared prefixes are declared before giving up (each costs a parse).
const MAX_UNDECLARED_PREFIXES: usize = 32;

/// Why the text is not an XML document.
pub(super) enum XmlError {
    /// roxmltree's error.
    Xml(roxmltree::Error),
    /// An element or attribute with the undeclared prefix `xacro:`.
    UndeclaredXacro,
}

/// The parsing options: a DTD is allowed (some URDFs start with `<!DOCTYPE robot>`).
pub(super) fn options<'a>() -> ParsingOptions<'a> {
    ParsingOptions {
        allow_dtd: true,
        ..ParsingOptions::default()
    }
}

/// The text roxmltree parses: `text` itself, or `text` with declarations for its undeclared
/// prefixes.
pub(super) fn well_formed(text: &str) -> Result<Cow<'_, str>, XmlError> {
    let mut current: Cow<'_, str> = Cow::Borrowed(text);
    for _ in 0..=MAX_UNDECLARED_PREFIXES {
        let error = match Document::parse_with_options(&current, options()) {
            Ok(_) => return Ok(current),
            Err(e) => e,
        };
        match &error {
            roxmltree::Error::UnknownNamespace(prefix, _) if prefix == "xacro" => {
                return Err(XmlError::UndeclaredXacro);
            }
            roxmltree::Error::UnknownNamespace(prefix, _) => {
                match declare_prefix(&current, prefix) {
                    Some(t) => current = Cow::Owned(t),
                    None => return Err(XmlError::Xml(error)),
                }
            }
            _ => return Err(XmlError::Xml(error)),
        }
    }
    Document::parse_with_options(&current, options()).map_err(XmlError::Xml)?;
    Ok(current)
}

/// `text` with `xmlns:prefix="..."` added to the root element's start tag, right after its name
/// (no newline: line numbers stay the same); `None` if the root's start tag cannot be found.
fn declare_prefix(text: &str, prefix: &str) -> Option<String> {
    let at = root_name_end(text)?;
    let mut s = String::with_capacity(text.len() + prefix.len() + 48);
    s.push_str(&text[..at]);
    s.push_str(&format!(
        " xmlns:{prefix}=\"urn:chainacc:undeclared:{prefix}\""
    ));
    s.push_str(&text[at..]);
    Some(s)
}

/// The byte offset just after the root element's name: the first `<` that opens an element
/// (comments, processing instructions and declarations skipped).
fn root_name_end(text: &str) -> Option<usize> {
    let mut i = 0;
    loop {
        let start = i + text[i..].find('<')?;
        let tail = &text[start..];
        let skip = [("<!--", "-->"), ("<?", "?>"), ("<!", ">")]
            .into_iter()
            .find(|(open, _)| tail.starts_with(open));
        match skip {
            Some((_, close)) => i = start + tail.find(close)? + close.len(),
            None => {
                let name_len = tail[1..]
                    .find(|c: char| c.is_whitespace() || c == '>' || c == '/')
                    .unwrap_or(tail.len() - 1);
                return (name_len > 0).then_some(start + 1 + name_len);
            }
        }
    }
}

/// The 1-based line of a byte offset of the parsed text.
pub(super) fn line_at(doc: &Document, pos: usize) -> usize {
    doc.text_pos_at(pos).row as usize
}

/// The 1-based line where an element (or any node) starts.
pub(super) fn line_of(node: Node) -> usize {
    line_at(node.document(), node.range().start)
}

/// The line of the first element `<tag name="name">` of the document (the robot's own elements
/// first, then any other).
pub(super) fn element_line(doc: &Document, tag: &str, name: &str) -> Option<usize> {
    let matches = |n: &Node| n.has_tag_name(tag) && n.attribute("name") == Some(name);
    let root = doc.root_element();
    root.children()
        .find(matches)
        .or_else(|| root.descendants().find(matches))
        .map(line_of)
}

/// The text with every run of whitespace as one space.
pub(super) fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn undeclared_prefixes_are_declared_on_the_root_line() {
        let text = "<?xml version=\"1.0\"?>\n<!-- c -->\n<robot name=\"r\">\n  <sensor:camera a=\"1\"/>\n  <link gazebo:x=\"2\" name=\"l\"/>\n</robot>";
        let fixed = match well_formed(text) {
            Ok(t) => t.into_owned(),
            Err(_) => panic!("not parsed"),
        };
        assert!(fixed.contains("<robot xmlns:"), "{fixed}");
        let doc = Document::parse_with_options(&fixed, options()).unwrap();
        let link = doc.descendants().find(|n| n.has_tag_name("link")).unwrap();
        assert_eq!(line_of(link), 5);
        assert!(matches!(
            well_formed("<robot><xacro:macro name=\"m\"/></robot>"),
            Err(XmlError::UndeclaredXacro)
        ));
        assert!(matches!(
            well_formed("<robot><a></b></robot>"),
            Err(XmlError::Xml(_))
        ));
    }
}
