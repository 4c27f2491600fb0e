//! The tests' helpers: test data paths, expansion of small documents and a structural URDF
//! comparison.

use std::collections::BTreeMap;
use std::path::PathBuf;

use std::path::Path;

use chainacc_xacro::{XacroOptions, expand_str};

/// Every UR type of `ur_description`.
pub(crate) const UR_TYPES: [&str; 9] = [
    "ur3", "ur3e", "ur5", "ur5e", "ur10", "ur10e", "ur16e", "ur20", "ur30",
];
/// Every Franka arm of `franka_description`.
pub(crate) const FRANKA_ARMS: [&str; 3] = ["fr3", "fp3", "fer"];

/// The repository's `tests/data/xacro` (two folders above this crate's).
pub(crate) fn data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/xacro")
}

/// The args as owned pairs.
pub(crate) fn owned(args: &[(&str, &str)]) -> Vec<(String, String)> {
    args.iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect()
}

/// The two test packages and their folders.
pub(crate) fn test_packages() -> Vec<(String, PathBuf)> {
    let data = data_dir();
    vec![
        ("ur_description".into(), data.join("ur_description")),
        ("franka_description".into(), data.join("franka_description")),
    ]
}

/// Options resolving the two test packages, without the environment.
pub(crate) fn options(args: &[(&str, &str)]) -> XacroOptions {
    XacroOptions {
        args: owned(args),
        package_paths: test_packages(),
        use_environment: false,
    }
}

/// A reference variant: its name in `expected/`, the file below [`data_dir`] and the args.
pub(crate) type Variant = (
    &'static str,
    &'static str,
    &'static [(&'static str, &'static str)],
);

/// The further variants of `expected/`: safety controllers and a prefix, self-collision links
/// and ros2_control, another end effector, two arms from one file.
pub(crate) const VARIANTS: [Variant; 4] = [
    (
        "extra_ur10e_safety_prefix",
        "ur_description/urdf/ur.urdf.xacro",
        &[
            ("ur_type", "ur10e"),
            ("name", "ur"),
            ("safety_limits", "true"),
            ("tf_prefix", "left_"),
        ],
    ),
    (
        "extra_fr3_sc_ros2_control",
        "franka_description/robots/fr3/fr3.urdf.xacro",
        &[("with_sc", "true"), ("ros2_control", "true")],
    ),
    (
        "extra_fp3_cobot_pump",
        "franka_description/robots/fp3/fp3.urdf.xacro",
        &[("ee_id", "cobot_pump")],
    ),
    (
        "extra_multi_arm",
        "franka_description/robots/multi_arm/multi_arm.urdf.xacro",
        &[],
    ),
];

/// Whitespace-separated floats, if the whole value is numeric.
fn floats(s: &str) -> Option<Vec<f64>> {
    let v: Result<Vec<f64>, _> = s.split_whitespace().map(str::parse).collect();
    v.ok().filter(|v| !v.is_empty())
}

/// Whether two numbers agree to 1e-12 (relative for large magnitudes).
pub(crate) fn close(a: f64, b: f64) -> bool {
    a == b || (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1.0)
}

fn attr_close(a: &str, b: &str) -> bool {
    match (floats(a), floats(b)) {
        (Some(x), Some(y)) => x.len() == y.len() && x.iter().zip(&y).all(|(p, q)| close(*p, *q)),
        _ => a == b,
    }
}

/// The parts of a joint the kinematics depends on.
#[derive(Debug)]
pub(crate) struct Joint {
    pub(crate) kind: String,
    pub(crate) parent: String,
    pub(crate) child: String,
    pub(crate) axis: Vec<f64>,
    pub(crate) xyz: Vec<f64>,
    pub(crate) rpy: Vec<f64>,
    pub(crate) limit: BTreeMap<String, f64>,
}

/// A URDF reduced to its links and joints.
#[derive(Debug)]
pub(crate) struct Model {
    pub(crate) name: String,
    pub(crate) links: Vec<String>,
    pub(crate) joints: BTreeMap<String, Joint>,
}

fn child<'a, 'i>(n: roxmltree::Node<'a, 'i>, tag: &str) -> Option<roxmltree::Node<'a, 'i>> {
    n.children().find(|c| c.has_tag_name(tag))
}

fn vec3(node: Option<roxmltree::Node>, attr: &str, default: [f64; 3]) -> Vec<f64> {
    node.and_then(|n| n.attribute(attr))
        .map(|v| floats(v).unwrap_or_else(|| panic!("non-numeric {attr}='{v}'")))
        .unwrap_or_else(|| default.to_vec())
}

/// Parses the links and joints of a URDF document.
pub(crate) fn model(urdf: &str) -> Model {
    let doc = roxmltree::Document::parse(urdf).expect("expanded URDF must be well-formed XML");
    let robot = doc.root_element();
    assert_eq!(robot.tag_name().name(), "robot");
    let mut links: Vec<String> = robot
        .children()
        .filter(|n| n.has_tag_name("link"))
        .map(|n| n.attribute("name").unwrap_or_default().to_string())
        .collect();
    links.sort();
    let mut joints = BTreeMap::new();
    for j in robot.children().filter(|n| n.has_tag_name("joint")) {
        let link_of = |tag: &str| {
            child(j, tag)
                .and_then(|n| n.attribute("link"))
                .unwrap_or_default()
                .to_string()
        };
        let origin = child(j, "origin");
        let limit = child(j, "limit")
            .map(|l| {
                l.attributes()
                    .map(|a| {
                        (
                            a.name().to_string(),
                            a.value().parse::<f64>().expect("numeric limit"),
                        )
                    })
                    .collect()
            })
            .unwrap_or_default();
        let joint = Joint {
            kind: j.attribute("type").unwrap_or_default().to_string(),
            parent: link_of("parent"),
            child: link_of("child"),
            axis: vec3(child(j, "axis"), "xyz", [1.0, 0.0, 0.0]),
            xyz: vec3(origin, "xyz", [0.0; 3]),
            rpy: vec3(origin, "rpy", [0.0; 3]),
            limit,
        };
        let name = j.attribute("name").unwrap_or_default().to_string();
        assert!(
            joints.insert(name.clone(), joint).is_none(),
            "duplicate joint {name}"
        );
    }
    Model {
        name: robot.attribute("name").unwrap_or_default().to_string(),
        links,
        joints,
    }
}

fn same_vec(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| close(*x, *y))
}

/// Asserts that two URDFs have the same links and joints, with origins,
/// axes and limits equal to 1e-12.
pub(crate) fn assert_same_model(got: &str, want: &str, what: &str) {
    let (g, w) = (model(got), model(want));
    assert_eq!(g.name, w.name, "{what}: robot name");
    assert_eq!(g.links, w.links, "{what}: links");
    assert_eq!(
        g.joints.keys().collect::<Vec<_>>(),
        w.joints.keys().collect::<Vec<_>>(),
        "{what}: joints"
    );
    for (name, gj) in &g.joints {
        let wj = &w.joints[name];
        assert_eq!(
            (&gj.kind, &gj.parent, &gj.child),
            (&wj.kind, &wj.parent, &wj.child),
            "{what}: joint {name}"
        );
        assert!(
            same_vec(&gj.axis, &wj.axis),
            "{what}: {name} axis {:?} vs {:?}",
            gj.axis,
            wj.axis
        );
        assert!(
            same_vec(&gj.xyz, &wj.xyz),
            "{what}: {name} xyz {:?} vs {:?}",
            gj.xyz,
            wj.xyz
        );
        assert!(
            same_vec(&gj.rpy, &wj.rpy),
            "{what}: {name} rpy {:?} vs {:?}",
            gj.rpy,
            wj.rpy
        );
        assert_eq!(
            gj.limit.keys().collect::<Vec<_>>(),
            wj.limit.keys().collect::<Vec<_>>(),
            "{what}: {name} limit"
        );
        for (k, v) in &gj.limit {
            assert!(
                close(*v, wj.limit[k]),
                "{what}: {name} limit {k} {v} vs {}",
                wj.limit[k]
            );
        }
    }
}

/// Asserts that two XML documents have the same elements in the same order,
/// the same attribute names, and attribute values that are equal as text or
/// (when numeric) to 1e-12; non-whitespace text must match too.
pub(crate) fn assert_same_tree(got: &str, want: &str, what: &str) {
    let (g, w) = (
        roxmltree::Document::parse(got).unwrap(),
        roxmltree::Document::parse(want).unwrap(),
    );
    type Elem = (String, Vec<(String, String)>, String);
    let elems = |d: &roxmltree::Document<'_>| -> Vec<Elem> {
        d.descendants()
            .filter(|n| n.is_element())
            .map(|n| {
                let mut attrs: Vec<_> = n
                    .attributes()
                    .map(|a| (a.name().to_string(), a.value().to_string()))
                    .collect();
                attrs.sort();
                let text: String = n
                    .children()
                    .filter(|c| c.is_text())
                    .filter_map(|c| c.text())
                    .collect();
                (
                    n.tag_name().name().to_string(),
                    attrs,
                    text.trim().to_string(),
                )
            })
            .collect()
    };
    let (ge, we) = (elems(&g), elems(&w));
    assert_eq!(ge.len(), we.len(), "{what}: number of elements");
    for (i, ((gn, ga, gt), (wn, wa, wt))) in ge.iter().zip(&we).enumerate() {
        assert_eq!(gn, wn, "{what}: element #{i}");
        assert_eq!(gt, wt, "{what}: text of element #{i} <{gn}>");
        assert_eq!(
            ga.len(),
            wa.len(),
            "{what}: attributes of #{i} <{gn}>: {ga:?} vs {wa:?}"
        );
        for ((gk, gv), (wk, wv)) in ga.iter().zip(wa) {
            assert_eq!(gk, wk, "{what}: attribute names of #{i} <{gn}>");
            assert!(attr_close(gv, wv), "{what}: <{gn} {gk}> '{gv}' vs '{wv}'");
        }
    }
}

/// The reference output without the banner comment Python xacro adds.
pub(crate) fn without_banner(urdf: &str) -> String {
    urdf.lines()
        .filter(|l| !(l.starts_with("<!-- |") || l.starts_with("<!-- ====")))
        .collect::<Vec<_>>()
        .join("\n")
}

// ---- small documents ----

pub(crate) const HEAD: &str = r#"<?xml version="1.0"?>
<robot xmlns:xacro="http://www.ros.org/wiki/xacro" name="r">
"#;

pub(crate) fn doc(body: &str) -> String {
    format!("{HEAD}{body}\n</robot>\n")
}

pub(crate) fn run_with(body: &str, opts: &XacroOptions) -> Result<String, String> {
    expand_str(&doc(body), Path::new("robot.urdf.xacro"), opts).map_err(|e| e.to_string())
}

/// The expanded body (between `<robot name="r">` and `</robot>`), lines trimmed.
pub(crate) fn x_with(body: &str, opts: &XacroOptions) -> String {
    let out = run_with(body, opts).unwrap_or_else(|e| panic!("{e}\n--- in ---\n{body}"));
    let start = out.find("<robot name=\"r\">").map(|p| p + 16).unwrap_or(0);
    let end = out.rfind("</robot>").unwrap_or(out.len());
    out[start..end]
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join("\n")
}

pub(crate) fn x(body: &str) -> String {
    x_with(body, &XacroOptions::default())
}

pub(crate) fn err(body: &str) -> String {
    match run_with(body, &XacroOptions::default()) {
        Ok(out) => panic!("expected an error, got\n{out}"),
        Err(e) => e,
    }
}
