//! An owned XML tree with source locations, built from `roxmltree`.
//!
//! Element and attribute names are kept as written (`prefix:local`), since
//! xacro works on qualified names; an element or attribute in a xacro
//! namespace is always named with the `xacro:` prefix. Namespace declarations
//! become `xmlns`/`xmlns:p` attributes of the element that declares them.

use std::path::PathBuf;
use std::rc::Rc;

/// Namespace URIs that mark xacro elements.
pub(crate) const XACRO_URIS: [&str; 3] = [
    "http://www.ros.org/wiki/xacro",
    "http://ros.org/wiki/xacro",
    "http://wiki.ros.org/xacro",
];

/// URI given to prefixes that a document uses without declaring them (xacro,
/// like Python's minidom, does not require declarations).
const UNDECLARED_URI: &str = "urn:xacro-dev:undeclared-prefix";

/// Deepest element nesting accepted.
const MAX_XML_DEPTH: usize = 500;

/// A source location.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Loc {
    /// The file (shared by all nodes from it).
    pub file: Rc<PathBuf>,
    /// 1-based line.
    pub line: u32,
}

/// An attribute.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Attr {
    pub name: String,
    pub value: String,
    pub line: u32,
}

/// An element.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Element {
    pub name: String,
    pub attrs: Vec<Attr>,
    pub children: Vec<Node>,
    pub loc: Loc,
}

impl Element {
    /// The value of attribute `name`.
    pub(crate) fn attr(&self, name: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|a| a.name == name)
            .map(|a| a.value.as_str())
    }

    /// The attribute `name` itself.
    pub(crate) fn attr_node(&self, name: &str) -> Option<&Attr> {
        self.attrs.iter().find(|a| a.name == name)
    }

    /// Sets (or adds) an attribute.
    pub(crate) fn set_attr(&mut self, name: &str, value: String) {
        match self.attrs.iter_mut().find(|a| a.name == name) {
            Some(a) => a.value = value,
            None => self.attrs.push(Attr {
                name: name.to_string(),
                value,
                line: self.loc.line,
            }),
        }
    }
}

/// A node of the tree.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Node {
    Element(Element),
    Text(String, Loc),
    Comment(String),
    Pi(String, Option<String>),
}

/// A parsed document: the root element and the nodes around it.
#[derive(Debug, Clone)]
pub(crate) struct Document {
    pub before: Vec<Node>,
    pub root: Element,
    pub after: Vec<Node>,
}

/// Parse failure: message and 1-based line.
#[derive(Debug, Clone)]
pub(crate) struct ParseError {
    pub message: String,
    pub line: u32,
}

/// Byte offset just after the root element's tag name, if found.
fn root_tag_end(text: &str) -> Option<usize> {
    let bytes = text.as_bytes();
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] != b'<' {
            i += 1;
            continue;
        }
        let rest = &text[i..];
        let skip_to = if rest.starts_with("<!--") {
            rest.find("-->").map(|p| p + 3)
        } else if rest.starts_with("<?") {
            rest.find("?>").map(|p| p + 2)
        } else if rest.starts_with("<!") {
            rest.find('>').map(|p| p + 1)
        } else {
            let name_len = rest[1..]
                .find(|c: char| c.is_whitespace() || c == '/' || c == '>')
                .unwrap_or(rest.len() - 1);
            return Some(i + 1 + name_len);
        };
        i += skip_to?;
    }
    None
}

/// Parses `text` (from `file`) into a [`Document`].
pub(crate) fn parse(text: &str, file: Rc<PathBuf>) -> Result<Document, ParseError> {
    let mut source = text.to_string();
    for _ in 0..64 {
        let opts = roxmltree::ParsingOptions {
            allow_dtd: true,
            ..Default::default()
        };
        match roxmltree::Document::parse_with_options(&source, opts) {
            Ok(doc) => return convert(&doc, &file),
            Err(roxmltree::Error::UnknownNamespace(prefix, pos)) => {
                let uri = if prefix == "xacro" {
                    XACRO_URIS[0]
                } else {
                    UNDECLARED_URI
                };
                let Some(at) = root_tag_end(&source) else {
                    return Err(ParseError {
                        message: format!("unknown namespace prefix '{prefix}'"),
                        line: pos.row,
                    });
                };
                source.insert_str(at, &format!(" xmlns:{prefix}=\"{uri}\""));
            }
            Err(e) => {
                return Err(ParseError {
                    message: e.to_string(),
                    line: e.pos().row,
                });
            }
        }
    }
    Err(ParseError {
        message: "too many undeclared namespace prefixes".into(),
        line: 1,
    })
}

fn convert(doc: &roxmltree::Document, file: &Rc<PathBuf>) -> Result<Document, ParseError> {
    let mut before = Vec::new();
    let mut after = Vec::new();
    let mut root = None;
    for child in doc.root().children() {
        if child.is_element() {
            root = Some(convert_element(doc, child, file, 0)?);
        } else if let Some(node) = convert_leaf(doc, child, file) {
            if root.is_none() {
                before.push(node)
            } else {
                after.push(node)
            }
        }
    }
    let root = root.ok_or(ParseError {
        message: "no root element".into(),
        line: 1,
    })?;
    Ok(Document {
        before,
        root,
        after,
    })
}

fn line_of(doc: &roxmltree::Document, pos: usize) -> u32 {
    doc.text_pos_at(pos).row
}

fn convert_leaf(doc: &roxmltree::Document, n: roxmltree::Node, file: &Rc<PathBuf>) -> Option<Node> {
    match n.node_type() {
        roxmltree::NodeType::Text => {
            let loc = Loc {
                file: file.clone(),
                line: line_of(doc, n.range().start),
            };
            Some(Node::Text(n.text().unwrap_or("").to_string(), loc))
        }
        roxmltree::NodeType::Comment => Some(Node::Comment(n.text().unwrap_or("").to_string())),
        roxmltree::NodeType::PI => n
            .pi()
            .map(|pi| Node::Pi(pi.target.to_string(), pi.value.map(str::to_string))),
        _ => None,
    }
}

/// The qualified name written at `range` (an element's start tag or an
/// attribute's qname), normalised to the `xacro:` prefix for xacro URIs.
fn qualified(text: &str, namespace: Option<&str>, local: &str) -> String {
    if namespace.is_some_and(|ns| XACRO_URIS.contains(&ns)) {
        return format!("xacro:{local}");
    }
    text.to_string()
}

fn convert_element(
    doc: &roxmltree::Document,
    n: roxmltree::Node,
    file: &Rc<PathBuf>,
    depth: usize,
) -> Result<Element, ParseError> {
    let line = line_of(doc, n.range().start);
    if depth > MAX_XML_DEPTH {
        return Err(ParseError {
            message: format!("elements nested deeper than {MAX_XML_DEPTH}"),
            line,
        });
    }
    let input = doc.input_text();
    let start = n.range().start + 1;
    let raw_name = input
        .get(start..)
        .and_then(|s| {
            s.split(|c: char| c.is_whitespace() || c == '/' || c == '>')
                .next()
        })
        .unwrap_or(n.tag_name().name());
    let tag = n.tag_name();
    let name = qualified(raw_name, tag.namespace(), tag.name());

    let mut attrs = Vec::new();
    let parent_ns: Vec<(Option<&str>, &str)> = n
        .parent_element()
        .map(|p| p.namespaces().map(|ns| (ns.name(), ns.uri())).collect())
        .unwrap_or_default();
    for ns in n.namespaces() {
        let key = (ns.name(), ns.uri());
        if parent_ns.contains(&key) || ns.name() == Some("xml") || ns.uri() == UNDECLARED_URI {
            continue;
        }
        let attr_name = match ns.name() {
            Some(p) => format!("xmlns:{p}"),
            None => "xmlns".to_string(),
        };
        attrs.push(Attr {
            name: attr_name,
            value: ns.uri().to_string(),
            line,
        });
    }
    for a in n.attributes() {
        let raw = input.get(a.range_qname()).unwrap_or(a.name());
        attrs.push(Attr {
            name: qualified(raw, a.namespace(), a.name()),
            value: a.value().to_string(),
            line: line_of(doc, a.range().start),
        });
    }
    let mut children = Vec::new();
    for c in n.children() {
        if c.is_element() {
            children.push(Node::Element(convert_element(doc, c, file, depth + 1)?));
        } else if let Some(leaf) = convert_leaf(doc, c, file) {
            children.push(leaf);
        }
    }
    Ok(Element {
        name,
        attrs,
        children,
        loc: Loc {
            file: file.clone(),
            line,
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse_str(s: &str) -> Result<Document, ParseError> {
        parse(s, Rc::new(PathBuf::from("t.xacro")))
    }

    #[test]
    fn keeps_names_lines_and_namespaces() {
        let doc = parse_str(
            "<?xml version=\"1.0\"?>\n<!-- c -->\n<robot xmlns:xacro=\"http://wiki.ros.org/xacro\" name=\"r\">\n  <xacro:property name=\"a\" value=\"1\"/>\n</robot>",
        )
        .unwrap();
        assert_eq!(doc.before.len(), 1);
        assert_eq!(doc.root.name, "robot");
        assert_eq!(
            doc.root.attr("xmlns:xacro"),
            Some("http://wiki.ros.org/xacro")
        );
        let Node::Element(p) = &doc.root.children[1] else {
            panic!()
        };
        assert_eq!(p.name, "xacro:property");
        assert_eq!(p.loc.line, 4);
    }

    #[test]
    fn accepts_undeclared_prefixes() {
        let doc = parse_str("<robot><xacro:if value=\"1\"/><gz:plugin/></robot>").unwrap();
        let names: Vec<_> = doc
            .root
            .children
            .iter()
            .filter_map(|n| {
                if let Node::Element(e) = n {
                    Some(e.name.clone())
                } else {
                    None
                }
            })
            .collect();
        assert_eq!(names, ["xacro:if", "gz:plugin"]);
        assert_eq!(doc.root.attr("xmlns:gz"), None);
    }

    #[test]
    fn reports_malformed_xml() {
        for s in [
            "",
            "<a>",
            "<a></b>",
            "<a b=\"1\" b=\"2\"/>",
            "text",
            "<a>&bogus;</a>",
        ] {
            assert!(parse_str(s).is_err(), "{s}");
        }
        // conversion recurses: run it on a large stack, as the public API does
        let deep = std::thread::Builder::new()
            .stack_size(64 << 20)
            .spawn(|| {
                let nested = |n| "<a>".repeat(n) + &"</a>".repeat(n);
                (
                    parse_str(&nested(2000)).is_err(),
                    parse_str(&nested(400)).is_ok(),
                )
            })
            .unwrap()
            .join()
            .unwrap();
        assert_eq!(deep, (true, true));
    }
}
