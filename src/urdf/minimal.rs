//! The part of a URDF that chainacc uses, checked and written out again as a minimal URDF for
//! urdf-rs.
//!
//! chainacc uses the robot's name (and `version`), every `<link>` with its first-level
//! `<inertial>` (origin, mass, inertia), and every `<joint>` with its name, type, origin, parent,
//! child, axis, limit and mimic. Everything else (visuals, collisions, materials and textures,
//! `<gazebo>`, `<transmission>`, `<ros2_control>`, sensors, plugins, a joint's calibration,
//! dynamics and safety controller, unknown elements) is skipped unread, so that an empty
//! `<texture/>` or two `<material>` in one `<visual>` cannot stop a robot from loading. What is
//! used is checked here, with the line of the element at fault: names, the joint type, a
//! `<parent>` and a `<child>` with a link, numbers (a word that is not a number, which urdf-rs
//! would skip, and the count of an `xyz`, `rpy` or `quat_xyzw`), and at most one of each element.

use super::xml::{line_at, line_of, one_line};
use crate::error::{Error, Result};
use roxmltree::{Document, Node};
use std::fmt::Write as _;

/// The minimal URDF and what the skipped text said about the links.
pub(super) struct Extracted {
    /// The URDF text handed to urdf-rs: only the elements and attributes chainacc uses.
    pub(super) text: String,
    /// For each `<link>`, in file order (urdf-rs's order): whether it has an `<inertial>`.
    pub(super) has_inertial: Vec<bool>,
}

/// The joint types urdf-rs knows.
const JOINT_TYPES: [&str; 7] = [
    "revolute",
    "continuous",
    "prismatic",
    "fixed",
    "floating",
    "planar",
    "spherical",
];

/// Errors pointing at the line of a node.
struct Check<'a> {
    origin: &'a str,
}

impl Check<'_> {
    fn at_line(&self, line: usize, message: String) -> Error {
        Error::Urdf {
            origin: format!("{}:{line}", self.origin),
            message,
        }
    }

    fn at(&self, node: Node, message: String) -> Error {
        self.at_line(line_of(node), message)
    }

    /// The only child element `tag` of `node`, `None` if there is none; two are an error.
    fn only_child<'a, 'i>(
        &self,
        node: Node<'a, 'i>,
        tag: &str,
        owner: &str,
    ) -> Result<Option<Node<'a, 'i>>> {
        let mut found = node.children().filter(|c| c.has_tag_name(tag));
        let first = found.next();
        if let (Some(a), Some(b)) = (first, found.next()) {
            return Err(self.at(
                b,
                format!(
                    "{owner}: two <{tag}> elements (lines {} and {}); URDF allows one",
                    line_of(a),
                    line_of(b)
                ),
            ));
        }
        Ok(first)
    }

    /// The child element `tag` of `node`, which URDF requires.
    fn required_child<'a, 'i>(
        &self,
        node: Node<'a, 'i>,
        tag: &str,
        owner: &str,
    ) -> Result<Node<'a, 'i>> {
        self.only_child(node, tag, owner)?
            .ok_or_else(|| self.at(node, format!("{owner} has no <{tag}>")))
    }

    /// The attribute `name` of `node`, which URDF requires.
    fn required_attr<'a>(&self, node: Node<'a, '_>, name: &str, owner: &str) -> Result<&'a str> {
        node.attribute(name).ok_or_else(|| {
            self.at(
                node,
                format!("{owner}: <{}> has no {name}", node.tag_name().name()),
            )
        })
    }

    /// Every listed attribute that `node` has is a number (urdf-rs's reading: trimmed `f64`, so
    /// `nan` and `inf` pass, for the model's checks to name).
    fn numbers(&self, node: Node, names: &[&str]) -> Result<()> {
        let listed =
            |a: &roxmltree::Attribute| a.namespace().is_none() && names.contains(&a.name());
        for a in node.attributes().filter(listed) {
            if a.value().trim().parse::<f64>().is_err() {
                return Err(self.attr_error(node, &a, &format!("'{}' is not a number", a.value())));
            }
        }
        Ok(())
    }

    /// The `xyz`, `rpy` and `quat_xyzw` attributes of `node`: numbers, three (four) of them.
    /// urdf-rs skips a word that is not a number: it reads `xyz="1 x 0 0"` as (1, 0, 0), and a
    /// typo in an axis or an origin would silently give another robot.
    fn number_lists(&self, node: Node) -> Result<()> {
        for a in node.attributes().filter(|a| a.namespace().is_none()) {
            let count = match a.name() {
                "xyz" | "rpy" => 3,
                "quat_xyzw" => 4,
                _ => continue,
            };
            let value = a.value();
            if let Some(word) = value.split_whitespace().find(|w| w.parse::<f64>().is_err()) {
                let word: String = word.chars().take(40).collect();
                return Err(self.attr_error(node, &a, &format!("'{word}' is not a number")));
            }
            let found = value.split_whitespace().count();
            if found != count {
                return Err(self.attr_error(
                    node,
                    &a,
                    &format!("expected {count} numbers, found {found}"),
                ));
            }
        }
        Ok(())
    }

    /// `file:line: <tag attr="value">: what`, at the line of the attribute's value.
    fn attr_error(&self, node: Node, a: &roxmltree::Attribute, what: &str) -> Error {
        let mut value = one_line(a.value());
        if value.chars().count() > 60 {
            value = value.chars().take(57).collect::<String>() + "...";
        }
        let line = line_at(node.document(), a.range_value().start);
        self.at_line(
            line,
            format!(
                "<{} {}=\"{value}\">: {what}",
                node.tag_name().name(),
                a.name()
            ),
        )
    }
}

/// Checks what chainacc uses of the document and writes it out as a minimal URDF.
pub(super) fn extract(doc: &Document, origin: &str) -> Result<Extracted> {
    let check = Check { origin };
    let robot = doc.root_element();
    let mut out = String::from("<robot");
    copy_attrs(&mut out, robot, &["name", "version"]);
    out.push_str(">\n");
    let mut has_inertial = Vec::new();
    let since_1_2 = version_at_least_1_2(robot.attribute("version"));
    for node in robot.children().filter(Node::is_element) {
        match node.tag_name().name() {
            "link" => has_inertial.push(link(&check, node, &mut out)?),
            "joint" => joint(&check, node, since_1_2, &mut out)?,
            _ => {}
        }
    }
    out.push_str("</robot>\n");
    Ok(Extracted {
        text: out,
        has_inertial,
    })
}

/// URDF 1.2 or later (urdf-rs's reading of `<robot version>`: a missing or malformed one is
/// 1.0): `<limit>` then needs no `velocity`.
fn version_at_least_1_2(version: Option<&str>) -> bool {
    let parse = |v: &str| -> Option<(u32, u32)> {
        let (major, minor) = v.trim().split_once('.')?;
        Some((major.parse().ok()?, minor.parse().ok()?))
    };
    version.and_then(parse).is_some_and(|v| v >= (1, 2))
}

/// Checks and writes one `<link>`; returns whether it has an `<inertial>`.
fn link(check: &Check, node: Node, out: &mut String) -> Result<bool> {
    let name = node
        .attribute("name")
        .ok_or_else(|| check.at(node, "a <link> without a name attribute".into()))?;
    let owner = format!("link '{name}'");
    out.push_str("  <link");
    copy_attrs(out, node, &["name"]);
    let Some(inertial) = check.only_child(node, "inertial", &owner)? else {
        out.push_str("/>\n");
        return Ok(false);
    };
    out.push_str(">\n    <inertial>\n");
    if let Some(o) = check.only_child(inertial, "origin", &owner)? {
        check.number_lists(o)?;
        element(out, "      ", o, &["xyz", "rpy", "quat_xyzw"]);
    }
    let mass = check.required_child(inertial, "mass", &format!("{owner}: <inertial>"))?;
    check.required_attr(mass, "value", &owner)?;
    check.numbers(mass, &["value"])?;
    element(out, "      ", mass, &["value"]);
    let inertia = check.required_child(inertial, "inertia", &format!("{owner}: <inertial>"))?;
    const INERTIA: [&str; 6] = ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"];
    for a in INERTIA {
        check.required_attr(inertia, a, &owner)?;
    }
    check.numbers(inertia, &INERTIA)?;
    element(out, "      ", inertia, &INERTIA);
    out.push_str("    </inertial>\n  </link>\n");
    Ok(true)
}

/// Checks and writes one `<joint>`.
fn joint(check: &Check, node: Node, since_1_2: bool, out: &mut String) -> Result<()> {
    let name = node
        .attribute("name")
        .ok_or_else(|| check.at(node, "a <joint> without a name attribute".into()))?;
    let owner = format!("joint '{name}'");
    let ty = node
        .attribute("type")
        .ok_or_else(|| check.at(node, format!("{owner} has no type attribute")))?;
    if !JOINT_TYPES.contains(&ty) {
        return Err(check.at(
            node,
            format!(
                "{owner}: type '{ty}' is not a URDF joint type (one of {})",
                JOINT_TYPES.join(", ")
            ),
        ));
    }
    out.push_str("  <joint");
    copy_attrs(out, node, &["name", "type"]);
    out.push_str(">\n");
    if let Some(o) = check.only_child(node, "origin", &owner)? {
        check.number_lists(o)?;
        element(out, "    ", o, &["xyz", "rpy", "quat_xyzw"]);
    }
    for tag in ["parent", "child"] {
        let el = check.required_child(node, tag, &owner)?;
        check.required_attr(el, "link", &owner)?;
        element(out, "    ", el, &["link"]);
    }
    if let Some(axis) = check.only_child(node, "axis", &owner)? {
        check.required_attr(axis, "xyz", &owner)?;
        check.number_lists(axis)?;
        element(out, "    ", axis, &["xyz"]);
    }
    if let Some(limit) = check.only_child(node, "limit", &owner)? {
        const LIMIT: [&str; 4] = ["lower", "upper", "effort", "velocity"];
        if !since_1_2 {
            check.required_attr(limit, "velocity", &owner)?;
        }
        check.numbers(limit, &LIMIT)?;
        element(out, "    ", limit, &LIMIT);
    }
    if let Some(mimic) = check.only_child(node, "mimic", &owner)? {
        check.required_attr(mimic, "joint", &owner)?;
        check.numbers(mimic, &["multiplier", "offset"])?;
        element(out, "    ", mimic, &["joint", "multiplier", "offset"]);
    }
    out.push_str("  </joint>\n");
    Ok(())
}

/// Writes `<tag attrs.../>` with the listed attributes that `node` has.
fn element(out: &mut String, indent: &str, node: Node, names: &[&str]) {
    out.push_str(indent);
    out.push('<');
    out.push_str(node.tag_name().name());
    copy_attrs(out, node, names);
    out.push_str("/>\n");
}

/// Writes ` name="value"` for each listed attribute that `node` has, in the list's order.
fn copy_attrs(out: &mut String, node: Node, names: &[&str]) {
    for name in names {
        if let Some(v) = node.attribute(*name) {
            let _ = write!(out, " {name}=\"{}\"", escape(v));
        }
    }
}

/// An attribute value as XML text that RustyXML (under urdf-rs) reads back as `s`: markup
/// characters as entities, control characters (a newline in a name) as character references.
fn escape(s: &str) -> String {
    let mut e = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => e.push_str("&amp;"),
            '<' => e.push_str("&lt;"),
            '>' => e.push_str("&gt;"),
            '"' => e.push_str("&quot;"),
            '\'' => e.push_str("&apos;"),
            c if c.is_control() => {
                let _ = write!(e, "&#{};", c as u32);
            }
            c => e.push(c),
        }
    }
    e
}

#[cfg(test)]
mod tests {
    use super::*;

    fn extract_text(text: &str) -> Result<Extracted> {
        let doc = Document::parse(text).unwrap();
        extract(&doc, "r.urdf")
    }

    #[test]
    fn keeps_only_what_chainacc_uses() {
        let text = r#"<robot name="r &amp; b" version="1.0">
  <material name="m"><texture/></material>
  <link name="a">
    <visual><geometry><box size="1 1 1"/></geometry><material name="x"/><material name="y"/></visual>
    <inertial><origin xyz="0 0 1"/><mass value="2"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
  </link>
  <link name="b"><collision><geometry><mesh/></geometry></collision></link>
  <gazebo reference="a"><sensor type="camera"><plugin name="p"/></sensor></gazebo>
  <joint name="j" type="revolute">
    <parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1" acceleration="3"/>
    <dynamics damping="x"/><calibration rising="y"/><safety_controller k_velocity="z"/>
  </joint>
  <transmission name="t"><joint name="j"/></transmission>
  <ros2_control name="c"/>
</robot>"#;
        let e = extract_text(text).unwrap();
        assert_eq!(e.has_inertial, [true, false]);
        for absent in [
            "material",
            "visual",
            "collision",
            "gazebo",
            "dynamics",
            "acceleration",
            "transmission",
        ] {
            assert!(!e.text.contains(absent), "{absent} in {}", e.text);
        }
        assert!(
            e.text
                .starts_with("<robot name=\"r &amp; b\" version=\"1.0\">")
        );
        let robot = urdf_rs::read_from_string(&e.text).unwrap();
        assert_eq!(robot.name, "r & b");
        assert_eq!(robot.links[0].inertial.mass.value, 2.0);
        assert_eq!(robot.joints[0].limit.upper, 1.0);
    }

    #[test]
    fn names_the_line_of_what_is_wrong() {
        let err = |body: &str| {
            let text = format!("<robot name=\"r\">\n<link name=\"a\"/>\n{body}\n</robot>");
            extract_text(&text).err().map(|e| e.to_string())
        };
        let joint = |inner: &str| format!("<joint name=\"j\" type=\"fixed\">\n{inner}\n</joint>");
        assert_eq!(
            err(&joint("<child link=\"a\"/>")).unwrap(),
            "r.urdf:3: joint 'j' has no <parent>"
        );
        assert_eq!(
            err(&joint(
                "<parent link=\"a\"/><child link=\"a\"/><origin xyz=\"1 0\"/>"
            ))
            .unwrap(),
            "r.urdf:4: <origin xyz=\"1 0\">: expected 3 numbers, found 2"
        );
        assert_eq!(
            err(&joint("<parent link=\"a\"/>\n<child/>")).unwrap(),
            "r.urdf:5: joint 'j': <child> has no link"
        );
        assert_eq!(
            err(&joint("<parent link=\"a\"/><child link=\"a\"/><axis xyz=\"1 0 0\"/>\n<axis xyz=\"0 1 0\"/>")).unwrap(),
            "r.urdf:5: joint 'j': two <axis> elements (lines 4 and 5); URDF allows one"
        );
        assert_eq!(
            err("<joint name=\"k\" type=\"ball\"/>").unwrap(),
            "r.urdf:3: joint 'k': type 'ball' is not a URDF joint type (one of revolute, \
             continuous, prismatic, fixed, floating, planar, spherical)"
        );
        assert_eq!(
            err("<link name=\"b\"><inertial><mass value=\"1kg\"/></inertial></link>").unwrap(),
            "r.urdf:3: <mass value=\"1kg\">: '1kg' is not a number"
        );
        assert!(
            err("<link/>")
                .unwrap()
                .contains("r.urdf:3: a <link> without a name")
        );
    }

    #[test]
    fn escapes_round_trip_through_urdf_rs() {
        let name = "a\n\"b\" <&> 'c'\t\u{fc}";
        assert_eq!(
            urdf_rs::read_from_string(&format!("<robot name=\"{}\"/>", escape(name)))
                .unwrap()
                .name,
            name
        );
        assert!(version_at_least_1_2(Some(" 1.2")));
        assert!(!version_at_least_1_2(Some("1.1")) && !version_at_least_1_2(None));
    }
}
