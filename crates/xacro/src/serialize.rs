//! Writes the expanded tree as XML text, laid out like Python xacro's output
//! (`toprettyxml(indent='  ')` with xacro's fixed element writer): sorted
//! attributes, two-space indentation, a lone text child kept inline, and
//! whitespace-only text between elements dropped.

use super::dom::{Element, Node};

fn escape_text(s: &str, out: &mut String) {
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            c => out.push(c),
        }
    }
}

fn escape_attr(s: &str, out: &mut String) {
    for c in s.chars() {
        match c {
            '\n' => out.push_str("&#10;"),
            '\r' => out.push_str("&#13;"),
            '\t' => out.push_str("&#9;"),
            c => escape_text(c.encode_utf8(&mut [0; 4]), out),
        }
    }
}

/// Comment text that is valid XML (`--` is not allowed inside comments).
fn comment_text(s: &str) -> String {
    let mut t = s.replace("--", "- -");
    while t.contains("--") {
        t = t.replace("--", "- -");
    }
    if t.ends_with('-') {
        t.push(' ');
    }
    t
}

fn write_node(node: &Node, indent: &str, out: &mut String) {
    match node {
        Node::Element(e) => write_element(e, indent, out),
        Node::Text(t, _) => {
            out.push_str(indent);
            escape_text(t, out);
            out.push('\n');
        }
        Node::Comment(c) => {
            out.push_str(indent);
            out.push_str("<!--");
            out.push_str(&comment_text(c));
            out.push_str("-->\n");
        }
        Node::Pi(target, value) => {
            out.push_str(indent);
            out.push_str("<?");
            out.push_str(target);
            if let Some(v) = value {
                out.push(' ');
                out.push_str(&v.replace("?>", "? >"));
            }
            out.push_str("?>\n");
        }
    }
}

fn write_element(e: &Element, indent: &str, out: &mut String) {
    out.push_str(indent);
    out.push('<');
    out.push_str(&e.name);
    let mut attrs: Vec<_> = e.attrs.iter().collect();
    attrs.sort_by(|a, b| a.name.cmp(&b.name));
    for a in attrs {
        out.push(' ');
        out.push_str(&a.name);
        out.push_str("=\"");
        escape_attr(&a.value, out);
        out.push('"');
    }
    match e.children.as_slice() {
        [] => out.push_str("/>\n"),
        [Node::Text(t, _)] => {
            out.push('>');
            escape_text(t, out);
            out.push_str("</");
            out.push_str(&e.name);
            out.push_str(">\n");
        }
        children => {
            out.push_str(">\n");
            let inner = format!("{indent}  ");
            for c in children {
                if let Node::Text(t, _) = c
                    && t.trim().is_empty()
                {
                    continue;
                }
                write_node(c, &inner, out);
            }
            out.push_str(indent);
            out.push_str("</");
            out.push_str(&e.name);
            out.push_str(">\n");
        }
    }
}

/// Serialises a document: XML declaration, the nodes before the root, the
/// root element and the nodes after it.
pub(crate) fn write_document(before: &[Node], root: &Element, after: &[Node]) -> String {
    let mut out = String::from("<?xml version=\"1.0\" ?>\n");
    for n in before {
        write_node(n, "", &mut out);
    }
    write_element(root, "", &mut out);
    for n in after {
        write_node(n, "", &mut out);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dom::{Attr, Loc};
    use std::path::PathBuf;
    use std::rc::Rc;

    #[test]
    fn pretty_prints_like_xacro() {
        let loc = Loc {
            file: Rc::new(PathBuf::from("x")),
            line: 1,
        };
        let attr = |n: &str, v: &str| Attr {
            name: n.into(),
            value: v.into(),
            line: 1,
        };
        let leaf = Element {
            name: "origin".into(),
            attrs: vec![attr("xyz", "0 0 1"), attr("rpy", "a<\"b\"")],
            children: vec![],
            loc: loc.clone(),
        };
        let text = Element {
            name: "param".into(),
            attrs: vec![],
            children: vec![Node::Text("x & y".into(), loc.clone())],
            loc: loc.clone(),
        };
        let root = Element {
            name: "robot".into(),
            attrs: vec![attr("name", "r")],
            children: vec![
                Node::Text("\n  ".into(), loc.clone()),
                Node::Comment(" c--d ".into()),
                Node::Element(leaf),
                Node::Element(text),
            ],
            loc,
        };
        let got = write_document(&[], &root, &[]);
        let want = "<?xml version=\"1.0\" ?>\n<robot name=\"r\">\n  <!-- c- -d -->\n  <origin rpy=\"a&lt;&quot;b&quot;\" xyz=\"0 0 1\"/>\n  <param>x &amp; y</param>\n</robot>\n";
        assert_eq!(got, want);
    }
}
