//! Reading URDF text: the XML (roxmltree), the checks of what chainacc uses, then urdf-rs on a
//! minimal URDF that holds only that.
//!
//! urdf-rs stays the parser of the model, but it never sees the elements chainacc does not use
//! (see `minimal`): they cannot stop a robot from loading, and what is used is checked first with
//! the line of the element at fault.

use super::minimal;
use super::xml::{self, XmlError, one_line};
use crate::error::{Error, Result};
use roxmltree::{Document, Node};

/// A parsed URDF: urdf-rs's model of the elements chainacc uses, and what it cannot say.
pub(crate) struct ParsedUrdf {
    /// urdf-rs's model of the minimal URDF.
    pub(crate) robot: urdf_rs::Robot,
    /// For each of `robot.links` (same order): whether the link has an `<inertial>` element.
    /// urdf-rs gives a link without one an all-zero inertial, indistinguishable from one written
    /// with zeros.
    #[allow(dead_code)] // for the model's inertials (see the loading issue); not read yet
    pub(crate) has_inertial: Vec<bool>,
}

/// Parses URDF text: the checks of the text and of what chainacc uses (each error names the
/// file, the line and the element), then urdf-rs on the elements chainacc uses.
///
/// # Errors
/// A one-line [`Error::Urdf`]: an empty file, text that is not XML or not well-formed, XML
/// without a `<robot>` root, a xacro file, or a bad element or number that chainacc uses.
pub fn parse_robot(text: &str, origin: &str) -> Result<urdf_rs::Robot> {
    parse_urdf(text, origin).map(|p| p.robot)
}

/// [`parse_robot`], with what the minimal URDF leaves out (whether each link has an inertial).
pub(crate) fn parse_urdf(text: &str, origin: &str) -> Result<ParsedUrdf> {
    let err = |message: String| Error::Urdf {
        origin: origin.to_string(),
        message,
    };
    if named_xacro(origin) {
        return Err(xacro_error(origin, None));
    }
    if text.trim().is_empty() {
        return Err(err(
            "the file is empty, expected a URDF <robot> element".into()
        ));
    }
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    if !text.trim_start().starts_with('<') {
        return Err(err(
            "not XML: a URDF file starts with '<' (<?xml ...?> or <robot>)".into(),
        ));
    }
    if !text.contains("<robot") {
        return Err(err(NO_ROBOT.into()));
    }
    let parsed = match xml::well_formed(text) {
        Ok(t) => t,
        Err(XmlError::UndeclaredXacro) => return Err(xacro_error(origin, None)),
        Err(XmlError::Xml(e)) => return Err(xml_error(&e, text, origin)),
    };
    let doc = Document::parse_with_options(&parsed, xml::options())
        .map_err(|e| xml_error(&e, text, origin))?;
    if let Some(line) = xacro_content(&doc) {
        return Err(xacro_error(origin, Some(line)));
    }
    let root = doc.root_element();
    if !root.has_tag_name("robot") {
        return Err(Error::Urdf {
            origin: format!("{origin}:{}", xml::line_of(root)),
            message: format!(
                "XML but not a URDF: the root element is <{}>, not <robot>",
                root.tag_name().name()
            ),
        });
    }
    let minimal = minimal::extract(&doc, origin)?;
    let robot = urdf_rs::read_from_string(&minimal.text).map_err(|e| {
        let msg = one_line(&e.to_string());
        // urdf-rs names a joint as `joint [name]` in its own checks (URDF 1.2 limits).
        let line = msg
            .split_once("joint [")
            .and_then(|(_, rest)| rest.split_once(']'))
            .and_then(|(name, _)| xml::element_line(&doc, "joint", name));
        Error::Urdf {
            origin: line.map_or_else(|| origin.to_string(), |l| format!("{origin}:{l}")),
            message: format!("not a valid URDF: {msg}"),
        }
    })?;
    debug_assert_eq!(robot.links.len(), minimal.has_inertial.len());
    Ok(ParsedUrdf {
        robot,
        has_inertial: minimal.has_inertial,
    })
}

const NO_ROBOT: &str = "XML but not a URDF: there is no <robot> element";

/// The message for XML that is not well-formed, at its line.
fn xml_error(e: &roxmltree::Error, text: &str, origin: &str) -> Error {
    use roxmltree::Error as E;
    let (line, message) = match e {
        E::UnexpectedEndOfStream | E::UnclosedRootNode => (
            text.lines().count().max(1),
            "not a valid URDF: the XML ends before </robot> closes it (is the file truncated?)"
                .to_string(),
        ),
        E::NoRootNode => (1, NO_ROBOT.to_string()),
        e => (
            e.pos().row as usize,
            format!("not a valid URDF: the XML is not well-formed: {e}"),
        ),
    };
    Error::Urdf {
        origin: format!("{origin}:{line}"),
        message,
    }
}

/// A file named `*.xacro` (also `*.urdf.xacro`), whatever the case.
fn named_xacro(origin: &str) -> bool {
    origin.to_ascii_lowercase().ends_with(".xacro")
}

/// The line of the first xacro construct of the document: an element in the xacro namespace
/// (`<xacro:include>`, `<xacro:macro>` ...), or an attribute value with a xacro substitution
/// (`${...}`, `$(...)`). Comments and text do not count: files that xacro wrote keep comments
/// such as `<!-- generated by xacro from <xacro:include ...> -->`, and a declared but unused
/// `xmlns:xacro` is harmless.
fn xacro_content(doc: &Document) -> Option<usize> {
    let is_xacro_ns = |ns: Option<&str>| ns.is_some_and(|u| u.contains("xacro"));
    for node in doc.descendants().filter(Node::is_element) {
        let raw = &doc.input_text()[node.range()];
        if raw.starts_with("<xacro:") || is_xacro_ns(node.tag_name().namespace()) {
            return Some(xml::line_of(node));
        }
        for a in node.attributes() {
            if is_xacro_ns(a.namespace()) || has_substitution(a.value()) {
                return Some(xml::line_at(doc, a.range_value().start));
            }
        }
    }
    None
}

/// Whether a value holds a xacro substitution: `${...}` or `$(...)`.
fn has_substitution(v: &str) -> bool {
    [("${", '}'), ("$(", ')')]
        .iter()
        .any(|(open, close)| v.find(open).is_some_and(|i| v[i..].contains(*close)))
}

/// The message for a xacro file, with the command that expands it.
fn xacro_error(origin: &str, line: Option<usize>) -> Error {
    let expanded = match origin.len().checked_sub(".xacro".len()) {
        Some(i) if origin.is_char_boundary(i) && origin[i..].eq_ignore_ascii_case(".xacro") => {
            let stem = &origin[..i];
            if stem.to_ascii_lowercase().ends_with(".urdf") {
                stem.to_string()
            } else {
                format!("{stem}.urdf")
            }
        }
        _ => "robot.urdf".to_string(),
    };
    Error::Urdf {
        origin: line.map_or_else(|| origin.to_string(), |l| format!("{origin}:{l}")),
        message: format!(
            "this is a xacro file, not plain URDF: expand it first with `xacro {origin} > {expanded}` \
             and give chainacc the .urdf"
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn message(text: &str) -> String {
        parse_robot(text, "r.urdf").unwrap_err().to_string()
    }

    #[test]
    fn finds_words_that_are_not_numbers() {
        let text = "<robot name=\"r\">\n<!-- <origin xyz=\"a b c\"/> -->\n<link name=\"a\"/>\n<joint name=\"j\" type=\"fixed\">\n  <parent link=\"a\"/><child link=\"a\"/>\n  <axis xyz = '1 x 0 0'/>\n</joint>\n</robot>";
        assert_eq!(
            message(text),
            "r.urdf:6: <axis xyz=\"1 x 0 0\">: 'x' is not a number"
        );
        let ok = text.replace("1 x 0 0", "1 -2e-3 inf");
        assert!(parse_robot(&ok, "r.urdf").is_ok());
    }

    #[test]
    fn xacro_only_outside_comments() {
        let plain = "<?xml version=\"1.0\"?>\n<!-- generated by xacro from <xacro:include filename=\"${prefix}\"/> -->\n<robot name=\"r\" xmlns:xacro=\"http://www.ros.org/wiki/xacro\">\n  <link name=\"a\"/>\n  <gazebo><plugin>${not_an_attribute}</plugin></gazebo>\n</robot>";
        assert!(parse_robot(plain, "r.urdf").is_ok());
        let element = plain.replace("<link name=\"a\"/>", "<xacro:property name=\"p\"/>");
        assert!(message(&element).starts_with("r.urdf:4: this is a xacro file"));
        let substitution = plain.replace("\"a\"", "\"${p}_a\"");
        assert!(message(&substitution).starts_with("r.urdf:4: this is a xacro file"));
        let call = plain.replace("\"a\"", "\"$(arg p)\"");
        assert!(message(&call).contains("xacro file"));
        assert!(!has_substitution("a $ { b") && !has_substitution("${"));
    }

    #[test]
    fn documents_that_are_not_urdf() {
        assert!(message("<robot name=\"r\"><link name=\"a\">").contains("file truncated?"));
        assert_eq!(
            message("<!-- <robot> -->\n<foo/>"),
            "r.urdf:2: XML but not a URDF: the root element is <foo>, not <robot>"
        );
        assert!(message("<robot><a></b></robot>").starts_with("r.urdf:1: not a valid URDF"));
    }
}
