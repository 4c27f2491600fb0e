//! Fuzzing of URDF text (see `tests/common/fuzz/` for the machinery and what is checked).
//!
//! * **Mutated URDFs** (`mutated_urdfs`, and every structured edit once on every robot in
//!   `each_structured_edit_on_each_robot`): the bundled `robots/*.urdf` and
//!   `tests/data/reference/urdf/*.urdf`, with structured edits (an attribute of a joint's origin,
//!   axis or limit replaced by a random token, a parent or child link renamed, a joint type
//!   changed, a joint duplicated or an element removed, a mimic added) and then character edits
//!   (deletions, duplications, swaps, insertions of quotes, `<`, `>`, digits, `nan`, `inf`,
//!   `-1e309` ..., truncation). Each text goes through [`urdf::chain_from_str`] with the default
//!   spec, with the original chain's tip and with its base and tip, and through
//!   [`urdf::guess_tip`] and `chainacc init`'s starter config; every chain that loads goes through
//!   FK, the Jacobians, IK (one start, and `solve_all` with 16 starts of 30 iterations), the
//!   tolerances, the worst-case bound, the corner tables and (chains of up to 3 joints)
//!   certification.
//! * `replay_saved_inputs` replays the saved mutated URDFs named in `CHAINACC_FUZZ_REPLAY`
//!   (`urdf-<robot>-*`, `structured-*`, `accepted-*`).
//! * `fixes_found_by_fuzzing`: what the fuzzing found, as plain regression tests.

use crate::common;

use chainacc::config::{LoadedConfig, Source};
use chainacc::urdf::{self, ChainSpec};
use common::fuzz::checks::Depth;
use common::fuzz::config::base_config;
use common::fuzz::load::{
    allowed_errors, check_urdf_text, load_and_check, replay_urdf_text, seeds,
};
use common::fuzz::mutate::{CharEdit, Pick, apply_char_edit, attribute_token, char_edit, pick};
use common::fuzz::{Counters, Kind, fixed_u, guarded, replay, run_fuzz};
use proptest::prelude::*;
use std::time::Instant;

// ---------------------------------------------------------------------------------------------
// Structured edits of URDF text
// ---------------------------------------------------------------------------------------------

/// A structured edit of one joint of a URDF (chosen by index among the robot's joints).
#[derive(Debug, Clone)]
enum UrdfEdit {
    /// Replace (or add) `attr` of the joint's child element `element` (or of the joint itself
    /// when `element` is empty).
    Attribute {
        joint: Pick,
        element: &'static str,
        attr: &'static str,
        value: String,
    },
    /// Point the joint's parent (or child) at another link of the file, or at a new name.
    Relink {
        joint: Pick,
        parent: bool,
        link: Pick,
        new_name: Option<String>,
    },
    JointType(Pick, &'static str),
    /// Insert a copy of the joint after it: same name, renamed, or renamed with a new child link.
    Duplicate(Pick, u8),
    /// Remove one child element of the joint (origin, parent, child, axis, limit, ...).
    RemoveChild(Pick, Pick),
    /// Remove a whole joint or link element.
    RemoveElement(Pick, bool),
    AddMimic(Pick, Pick),
    SwapParentChild(Pick),
}

const JOINT_TYPES: &[&str] = &[
    "floating",
    "planar",
    "continuous",
    "prismatic",
    "revolute",
    "fixed",
    "spherical",
    "",
    "Revolute",
    "revolute ",
    "ball",
];

fn urdf_edit() -> impl Strategy<Value = UrdfEdit> {
    let target = prop::sample::select(
        &[
            ("origin", "xyz"),
            ("origin", "rpy"),
            ("axis", "xyz"),
            ("limit", "lower"),
            ("limit", "upper"),
            ("limit", "effort"),
            ("limit", "velocity"),
            ("parent", "link"),
            ("child", "link"),
            ("", "name"),
            ("", "type"),
            ("mimic", "joint"),
            ("origin", "quat_xyzw"),
        ][..],
    );
    prop_oneof![
        6 => (pick(), target, attribute_token()).prop_map(|(joint, (element, attr), value)| {
            UrdfEdit::Attribute { joint, element, attr, value }
        }),
        2 => (pick(), any::<bool>(), pick(), prop::option::weighted(0.3, "[a-z_]{1,8}"))
            .prop_map(|(joint, parent, link, new_name)| UrdfEdit::Relink { joint, parent, link, new_name }),
        2 => (pick(), prop::sample::select(JOINT_TYPES)).prop_map(|(j, t)| UrdfEdit::JointType(j, t)),
        2 => (pick(), 0u8..4).prop_map(|(j, k)| UrdfEdit::Duplicate(j, k)),
        1 => (pick(), pick()).prop_map(|(j, c)| UrdfEdit::RemoveChild(j, c)),
        1 => (pick(), any::<bool>()).prop_map(|(j, l)| UrdfEdit::RemoveElement(j, l)),
        1 => (pick(), pick()).prop_map(|(j, o)| UrdfEdit::AddMimic(j, o)),
        1 => pick().prop_map(UrdfEdit::SwapParentChild),
    ]
}

fn splice(text: &str, range: std::ops::Range<usize>, with: &str) -> String {
    let mut s = String::with_capacity(text.len() + with.len());
    s.push_str(&text[..range.start]);
    s.push_str(with);
    s.push_str(&text[range.end..]);
    s
}

/// Where to insert text just after an element's start-tag name (for a new attribute).
fn after_tag_name(node: roxmltree::Node) -> usize {
    node.range().start + 1 + node.tag_name().name().len()
}

/// Where to insert a new child element: before the end tag, or `None` for `<joint .../>`.
fn before_end_tag(text: &str, node: roxmltree::Node) -> Option<usize> {
    let r = node.range();
    let inner = &text[r.clone()];
    if inner.ends_with("/>") {
        return None;
    }
    inner.rfind("</").map(|i| r.start + i)
}

/// Applies a structured edit; a text that roxmltree cannot parse (after earlier edits) is left as
/// it is.
fn apply_urdf_edit(text: &str, e: &UrdfEdit) -> String {
    let Ok(doc) = roxmltree::Document::parse(text) else {
        return text.to_string();
    };
    let robot = doc.root_element();
    let joints: Vec<roxmltree::Node> = robot
        .children()
        .filter(|c| c.has_tag_name("joint"))
        .collect();
    let links: Vec<roxmltree::Node> = robot
        .children()
        .filter(|c| c.has_tag_name("link"))
        .collect();
    if joints.is_empty() {
        return text.to_string();
    }
    fn child<'a, 'i>(j: roxmltree::Node<'a, 'i>, tag: &str) -> Option<roxmltree::Node<'a, 'i>> {
        j.children().find(|c| c.has_tag_name(tag))
    }
    let set_attr = |node: roxmltree::Node, attr: &str, value: &str| -> String {
        match node.attributes().find(|a| a.name() == attr) {
            Some(a) => splice(text, a.range_value(), value),
            None => {
                let at = after_tag_name(node);
                splice(text, at..at, &format!(" {attr}=\"{value}\""))
            }
        }
    };
    match e {
        UrdfEdit::Attribute {
            joint,
            element,
            attr,
            value,
        } => {
            let j = joints[joint.index(joints.len())];
            if element.is_empty() {
                return set_attr(j, attr, value);
            }
            match child(j, element) {
                Some(el) => set_attr(el, attr, value),
                None => match before_end_tag(text, j) {
                    Some(at) => splice(text, at..at, &format!("<{element} {attr}=\"{value}\"/>")),
                    None => text.to_string(),
                },
            }
        }
        UrdfEdit::Relink {
            joint,
            parent,
            link,
            new_name,
        } => {
            let j = joints[joint.index(joints.len())];
            let Some(el) = child(j, if *parent { "parent" } else { "child" }) else {
                return text.to_string();
            };
            let name = match (new_name, links.is_empty()) {
                (Some(n), _) => n.clone(),
                (None, false) => links[link.index(links.len())]
                    .attribute("name")
                    .unwrap_or_default()
                    .to_string(),
                (None, true) => "nowhere".into(),
            };
            set_attr(el, "link", &name)
        }
        UrdfEdit::JointType(joint, ty) => set_attr(joints[joint.index(joints.len())], "type", ty),
        UrdfEdit::Duplicate(joint, how) => {
            let j = joints[joint.index(joints.len())];
            let r = j.range();
            let mut copy = text[r.clone()].to_string();
            let name = j.attribute("name").unwrap_or_default();
            let new = format!("{name}_copy");
            if *how >= 1 {
                copy = copy.replacen(&format!("\"{name}\""), &format!("\"{new}\""), 1);
            }
            let mut extra = String::new();
            if *how >= 2
                && let Some(c) = child(j, "child").and_then(|c| c.attribute("link"))
            {
                let link = format!("{c}_copy");
                copy = copy.replace(&format!("\"{c}\""), &format!("\"{link}\""));
                if *how == 3 {
                    // A new leaf: the chain may get another tip.
                    extra = format!("\n  <link name=\"{link}\"/>");
                }
            }
            splice(text, r.end..r.end, &format!("\n  {copy}{extra}"))
        }
        UrdfEdit::RemoveChild(joint, which) => {
            let j = joints[joint.index(joints.len())];
            let kids: Vec<roxmltree::Node> = j.children().filter(|c| c.is_element()).collect();
            if kids.is_empty() {
                return text.to_string();
            }
            splice(text, kids[which.index(kids.len())].range(), "")
        }
        UrdfEdit::RemoveElement(which, link) => {
            let pool = if *link && !links.is_empty() {
                &links
            } else {
                &joints
            };
            splice(text, pool[which.index(pool.len())].range(), "")
        }
        UrdfEdit::AddMimic(joint, other) => {
            let j = joints[joint.index(joints.len())];
            let o = joints[other.index(joints.len())]
                .attribute("name")
                .unwrap_or_default();
            match before_end_tag(text, j) {
                Some(at) => splice(
                    text,
                    at..at,
                    &format!("<mimic joint=\"{o}\" multiplier=\"1\"/>"),
                ),
                None => text.to_string(),
            }
        }
        UrdfEdit::SwapParentChild(joint) => {
            let j = joints[joint.index(joints.len())];
            let (Some(p), Some(c)) = (child(j, "parent"), child(j, "child")) else {
                return text.to_string();
            };
            let (Some(pl), Some(cl)) = (p.attribute("link"), c.attribute("link")) else {
                return text.to_string();
            };
            let (pr, cr) = (
                p.attributes()
                    .find(|a| a.name() == "link")
                    .map(|a| a.range_value()),
                c.attributes()
                    .find(|a| a.name() == "link")
                    .map(|a| a.range_value()),
            );
            let (Some(pr), Some(cr)) = (pr, cr) else {
                return text.to_string();
            };
            // Replace the later range first so that the earlier one stays valid.
            let (first, second) = if pr.start < cr.start {
                ((pr, cl), (cr, pl))
            } else {
                ((cr, pl), (pr, cl))
            };
            let t = splice(text, second.0, second.1);
            splice(&t, first.0, first.1)
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Mutated URDF text
// ---------------------------------------------------------------------------------------------

#[derive(Debug, Clone)]
struct UrdfCase {
    seed: Pick,
    structured: Vec<UrdfEdit>,
    chars: Vec<CharEdit>,
    u: Vec<f64>,
    allowed: [f64; 3],
    certify: bool,
}

fn urdf_case() -> impl Strategy<Value = UrdfCase> {
    (
        pick(),
        prop::collection::vec(urdf_edit(), 0..4),
        prop_oneof![3 => Just(Vec::new()), 2 => prop::collection::vec(char_edit(), 1..4)],
        prop::collection::vec(-1.0f64..1.0, 16),
        allowed_errors(),
        prop::bool::weighted(0.15),
    )
        .prop_map(|(seed, structured, chars, u, allowed, certify)| UrdfCase {
            seed,
            structured,
            chars,
            u,
            allowed,
            certify,
        })
}

#[test]
fn mutated_urdfs() {
    let counters = Counters::default();
    run_fuzz("mutated_urdfs", 2000, urdf_case(), &counters, |case| {
        let seeds = seeds();
        let seed = &seeds[case.seed.index(seeds.len())];
        let mut text = seed.text.clone();
        for e in &case.structured {
            text = apply_urdf_edit(&text, e);
        }
        for e in &case.chars {
            text = apply_char_edit(&text, e);
        }
        let label = format!("urdf-{}", seed.name.trim_end_matches(".urdf"));
        let depth = Depth {
            ik: true,
            certify: case.certify,
        };
        guarded(&label, &text, || {
            check_urdf_text(&text, seed, &case.u, case.allowed, depth, &counters)
        })
    });
}

/// Every structured edit, alone, on every seed robot: the same checks (a quick, exhaustive pass
/// over the edit kinds, so that none is left to chance).
#[test]
fn each_structured_edit_on_each_robot() {
    let counters = Counters::default();
    let started = Instant::now();
    let edits: Vec<UrdfEdit> = {
        let i = Pick;
        let mut v = Vec::new();
        for (element, attr) in [
            ("origin", "xyz"),
            ("origin", "rpy"),
            ("axis", "xyz"),
            ("limit", "lower"),
            ("limit", "upper"),
        ] {
            for value in [
                "nan",
                "inf 0 0",
                "-1e309 0 0",
                "1e308 1e308 1e308",
                "0 0 0",
                "1 x 0 0",
                "1 0",
                "",
            ] {
                v.push(UrdfEdit::Attribute {
                    joint: i(1),
                    element,
                    attr,
                    value: value.to_string(),
                });
            }
        }
        for t in JOINT_TYPES {
            v.push(UrdfEdit::JointType(i(2), t));
        }
        for k in 0..4 {
            v.push(UrdfEdit::Duplicate(i(3), k));
        }
        v.push(UrdfEdit::Relink {
            joint: i(1),
            parent: true,
            link: i(0),
            new_name: Some("nowhere".into()),
        });
        v.push(UrdfEdit::Relink {
            joint: i(2),
            parent: false,
            link: i(5),
            new_name: None,
        });
        v.push(UrdfEdit::RemoveChild(i(1), i(0)));
        v.push(UrdfEdit::RemoveElement(i(1), true));
        v.push(UrdfEdit::RemoveElement(i(1), false));
        v.push(UrdfEdit::AddMimic(i(2), i(1)));
        v.push(UrdfEdit::SwapParentChild(i(2)));
        v
    };
    let u = fixed_u();
    for seed in seeds() {
        for e in &edits {
            counters.bump("cases");
            let text = apply_urdf_edit(&seed.text, e);
            let r = guarded("structured", &text, || {
                let spec = seed.tip_spec();
                let depth = Depth {
                    ik: true,
                    certify: false,
                };
                load_and_check(&text, &spec, &u, [1e-3; 3], depth, &counters)?;
                load_and_check(
                    &text,
                    &ChainSpec::default(),
                    &u,
                    [1e-3; 3],
                    depth,
                    &counters,
                )?;
                Ok(())
            });
            if let Err(e) = r {
                panic!("{} with {e:?}: {e}", seed.name);
            }
        }
    }
    counters.report("each_structured_edit_on_each_robot", started);
}

/// Replays the saved mutated URDFs: `CHAINACC_FUZZ_REPLAY=file[,file...]` (`urdf-<robot>-*`
/// against that robot, `structured-*` and `accepted-*` against every robot). Ignored unless asked for
/// (`--ignored`); it then fails without the variable.
#[test]
#[ignore = "replays saved inputs: CHAINACC_FUZZ_REPLAY=file,... cargo test --release -- --ignored replay_saved_inputs"]
fn replay_saved_inputs() {
    replay(Kind::Urdf, replay_urdf_text);
}

// ---------------------------------------------------------------------------------------------
// What the fuzzing found, as plain regression tests
// ---------------------------------------------------------------------------------------------

/// A two-joint URDF: the first joint 1e308 m out, the second (`name`) with this origin, axis and
/// limit element.
fn two_joints(name: &str, origin: &str, axis: &str, limit: &str) -> String {
    format!(
        r#"<robot name="r">
  <link name="a"/><link name="b"/><link name="c"/>
  <joint name="j1" type="revolute">
    <parent link="a"/><child link="b"/>
    <origin xyz="1e308 0 0"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <joint name="{name}" type="revolute">
    <parent link="b"/><child link="c"/>
    <origin xyz="{origin}"/>
    <axis xyz="{axis}"/>{limit}
  </joint>
</robot>"#
    )
}

const LIMIT: &str = r#"<limit lower="-1" upper="1" effort="1" velocity="1"/>"#;

#[test]
fn fixes_found_by_fuzzing() {
    let load = |t: &str| urdf::chain_from_str(t, "r.urdf", &ChainSpec::default());
    // Finite origins whose lengths add up to infinity: refused, not a chain with a NaN M.
    let e = load(&two_joints("j2", "1e308 0 0", "0 0 1", LIMIT)).unwrap_err();
    assert!(e.to_string().contains("too long to compute with"), "{e}");
    assert!(load(&two_joints("j2", "-1e308 0 0", "0 0 1", LIMIT)).is_err());
    let ok = |origin: &str, axis: &str, limit: &str| {
        two_joints("j2", origin, axis, limit).replace("1e308 0 0", "0 0 0")
    };
    assert!(load(&ok("1 0 0", "0 0 1", LIMIT)).is_ok());
    // A word that is not a number in an axis: refused with its line (urdf-rs would skip it).
    let e = load(&ok("1 0 0", "1 x 0 0", LIMIT))
        .unwrap_err()
        .to_string();
    assert_eq!(e, "r.urdf:11: <axis xyz=\"1 x 0 0\">: 'x' is not a number");
    // A revolute joint without <limit> on the chain: refused (urdf-rs would lock it at 0).
    let e = load(&ok("1 0 0", "0 0 1", "")).unwrap_err().to_string();
    assert!(e.contains("joint 'j2' on the chain has no <limit>"), "{e}");
    // A newline in a name: the message stays on one line, and `init` writes a config that parses
    // and names the chain's links exactly.
    let text = ok("1 0 0", "0 0 1", LIMIT).replace("\"c\"", "\"c&#10;d\"");
    let e = urdf::chain_from_str(
        &text,
        "r.urdf",
        &ChainSpec {
            tip: Some("nowhere".into()),
            ..Default::default()
        },
    )
    .unwrap_err()
    .to_string();
    assert!(!e.contains('\n') && e.contains("c\\nd"), "{e}");
    let chain = load(&text).unwrap();
    assert_eq!(chain.tip_link(), "c\nd");
    let starter = chainacc::config::init::starter_config(&chain, "r.urdf", &Default::default());
    let cfg = LoadedConfig::parse(starter, Source::File("starter.yaml".into())).unwrap();
    assert_eq!(cfg.config.robot.tip.as_deref(), Some("c\nd"));
    // An integer beyond 64 bits is a number (and, as an allowed error, too large a one).
    let yaml = base_config().replace("x: 7.5 mm", "x: 123456789012345678901234567890");
    let cfg = LoadedConfig::parse(yaml, Source::File("c.yaml".into())).unwrap();
    let e = cfg.allowed().unwrap_err().to_string();
    assert!(
        e.contains("must be at most 1e9 metres, got 1.2345678901234568e29"),
        "{e}"
    );
}
