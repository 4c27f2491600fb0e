//! An independent, strict URDF reader (roxmltree), to check what chainacc loads.

use super::checks::{chain_scale, pose_diff};
use crate::common::compare::h;
use chainacc::screw::{Pose, pose_from_xyz_rpy};
use chainacc::{Chain, JointKind, Limits, fk};
use nalgebra::{Rotation3, Translation3, Unit, Vector3};
use std::collections::HashMap;

/// One joint as the strict reader sees it.
#[derive(Debug)]
pub(crate) struct StrictJoint {
    pub name: String,
    pub kind: String,
    pub parent: String,
    pub child: String,
    pub origin: Pose,
    pub axis: Vector3<f64>,
    pub limit: Option<(f64, f64)>,
    /// `<mimic joint multiplier offset>`: the joint followed, `m` and `o` (defaults 1 and 0).
    pub mimic: Option<(String, f64, f64)>,
}

/// The reason a strict reader refuses a text, by kind.
#[derive(Debug, PartialEq, Eq, Clone, Copy)]
pub(crate) enum Refusal {
    /// Not well-formed XML (chainacc's XML parser is more lenient).
    Xml,
    /// A number or a list of numbers that does not parse strictly.
    Number,
    /// Anything else that the URDF specification requires (a revolute joint without <limit> ...).
    Spec,
}

pub(crate) fn strict_numbers(v: &str, count: usize) -> Result<Vec<f64>, String> {
    let parts: Vec<&str> = v.split_whitespace().collect();
    if parts.len() != count {
        return Err(format!("'{v}' does not hold {count} numbers"));
    }
    parts
        .iter()
        .map(|p| {
            p.parse::<f64>()
                .map_err(|_| format!("'{p}' in '{v}' is not a number"))
        })
        .collect()
}

pub(crate) fn strict_joints(text: &str) -> Result<HashMap<String, StrictJoint>, (Refusal, String)> {
    let doc = roxmltree::Document::parse(text).map_err(|e| (Refusal::Xml, e.to_string()))?;
    let robot = doc.root_element();
    if !robot.has_tag_name("robot") {
        return Err((Refusal::Spec, "root is not <robot>".into()));
    }
    let num = |e: String| (Refusal::Number, e);
    // Names with tabs and newlines as spaces (see compare_with_strict).
    let xml = xml_name;
    let mut out = HashMap::new();
    for j in robot.children().filter(|c| c.has_tag_name("joint")) {
        let name = xml(j.attribute("name").unwrap_or_default());
        let kind = j.attribute("type").unwrap_or_default().to_string();
        let child_el = |tag: &str| j.children().find(|c| c.has_tag_name(tag));
        let link_of = |tag: &str| -> Result<String, (Refusal, String)> {
            child_el(tag)
                .and_then(|c| c.attribute("link"))
                .map(xml)
                .ok_or((Refusal::Spec, format!("joint '{name}' has no <{tag} link>")))
        };
        let (mut xyz, mut rpy) = ([0.0; 3], [0.0; 3]);
        if let Some(o) = child_el("origin") {
            if let Some(v) = o.attribute("xyz") {
                let p = strict_numbers(v, 3).map_err(num)?;
                xyz = [p[0], p[1], p[2]];
            }
            if let Some(v) = o.attribute("rpy") {
                let p = strict_numbers(v, 3).map_err(num)?;
                rpy = [p[0], p[1], p[2]];
            }
        }
        let axis = match child_el("axis").and_then(|a| a.attribute("xyz")) {
            Some(v) => {
                let p = strict_numbers(v, 3).map_err(num)?;
                Vector3::new(p[0], p[1], p[2])
            }
            None => Vector3::x(),
        };
        let limit = match child_el("limit") {
            Some(l) => {
                let get = |a: &str| -> Result<f64, (Refusal, String)> {
                    match l.attribute(a) {
                        Some(v) => v
                            .trim()
                            .parse::<f64>()
                            .map_err(|_| (Refusal::Number, format!("limit {a}='{v}'"))),
                        None => Ok(0.0),
                    }
                };
                Some((get("lower")?, get("upper")?))
            }
            None => None,
        };
        if matches!(kind.as_str(), "revolute" | "prismatic") && limit.is_none() {
            return Err((
                Refusal::Spec,
                format!("{kind} joint '{name}' has no <limit>"),
            ));
        }
        let mimic = match child_el("mimic") {
            Some(m) => {
                let get = |a: &str, default: f64| -> Result<f64, (Refusal, String)> {
                    match m.attribute(a) {
                        Some(v) => v
                            .trim()
                            .parse::<f64>()
                            .map_err(|_| (Refusal::Number, format!("mimic {a}='{v}'"))),
                        None => Ok(default),
                    }
                };
                let target = m.attribute("joint").map(xml).ok_or((
                    Refusal::Spec,
                    format!("joint '{name}': <mimic> without joint"),
                ))?;
                Some((target, get("multiplier", 1.0)?, get("offset", 0.0)?))
            }
            None => None,
        };
        let sj = StrictJoint {
            mimic,
            parent: link_of("parent")?,
            child: link_of("child")?,
            name: name.clone(),
            kind,
            origin: pose_from_xyz_rpy(xyz, rpy),
            axis,
            limit,
        };
        out.insert(sj.child.clone(), sj);
    }
    Ok(out)
}

/// A name as XML reads an attribute value: line ends (`\r\n`, `\r`) as `\n`, then tabs and
/// newlines as spaces. RustyXML, under urdf-rs, keeps them; names are compared in this form.
pub(crate) fn xml_name(s: &str) -> String {
    s.replace("\r\n", "\n").replace(['\t', '\n', '\r'], " ")
}

/// How the strict reader judged a chain chainacc loaded.
pub(crate) enum Verdict {
    Agrees,
    Refused(Refusal, String),
}

/// Compares `chain` (loaded from `text` with no tool) with the strict reader's chain between the
/// same links: the same moving joints, kinds and limits, and the same FK at `q`.
pub(crate) fn compare_with_strict(text: &str, chain: &Chain, q: &[f64]) -> Result<Verdict, String> {
    let by_child = match strict_joints(text) {
        Ok(j) => j,
        Err((r, why)) => return Ok(Verdict::Refused(r, why)),
    };
    // XML turns a tab or a newline in an attribute value into a space; RustyXML (under urdf-rs)
    // keeps it. Names are compared as XML reads them.
    let xml = xml_name;
    let (tip, base) = (xml(chain.tip_link()), xml(chain.base_link()));
    let mut path = Vec::new();
    let mut link = tip.as_str();
    while link != base {
        let Some(j) = by_child.get(link) else {
            return Err(format!(
                "the strict reader finds no joint above link '{link}' on the way to '{}'",
                chain.base_link()
            ));
        };
        path.push(j);
        link = &j.parent;
        if path.len() > by_child.len() {
            return Err("the strict reader finds a cycle".into());
        }
    }
    path.reverse();
    let moving: Vec<&&StrictJoint> = path.iter().filter(|j| j.kind != "fixed").collect();
    let names: Vec<&str> = moving.iter().map(|j| j.name.as_str()).collect();
    let ours: Vec<String> = chain.motions().iter().map(|m| xml(&m.joint.name)).collect();
    if names != ours {
        return Err(format!(
            "moving joints: chainacc {ours:?}, strict reader {names:?}"
        ));
    }
    // The coordinates: each moving joint, or the joint a mimic follows, in order of appearance.
    let mut coordinates: Vec<String> = Vec::new();
    let mut drive = Vec::new(); // (coordinate, multiplier, offset) per moving joint
    for j in &moving {
        let (c, m, o) = match &j.mimic {
            Some((target, m, o)) => (target.clone(), *m, *o),
            None => (j.name.clone(), 1.0, 0.0),
        };
        let i = match coordinates.iter().position(|n| *n == c) {
            Some(i) => i,
            None => {
                coordinates.push(c);
                coordinates.len() - 1
            }
        };
        drive.push((i, m, o));
    }
    let ours: Vec<String> = chain.joints().iter().map(|j| xml(&j.name)).collect();
    if coordinates != ours {
        return Err(format!(
            "coordinates: chainacc {ours:?}, strict reader {coordinates:?}"
        ));
    }
    let mut t = Pose::identity();
    let mut k = 0;
    for j in &path {
        t *= j.origin;
        if j.kind == "fixed" {
            continue;
        }
        let cj = &chain.motions()[k].joint;
        let kind_ok = matches!(
            (j.kind.as_str(), cj.kind),
            ("revolute", JointKind::Revolute)
                | ("continuous", JointKind::Continuous)
                | ("prismatic", JointKind::Prismatic)
        );
        if !kind_ok {
            return Err(format!(
                "joint '{}': chainacc {:?}, strict reader '{}'",
                j.name, cj.kind, j.kind
            ));
        }
        let limits = match (cj.kind, j.limit) {
            (JointKind::Continuous, _) => None,
            (_, Some((lo, hi))) if lo.is_infinite() && hi.is_infinite() => None,
            (_, Some((lo, hi))) => Some(Limits {
                lower: lo,
                upper: hi,
            }),
            (_, None) => Some(Limits {
                lower: 0.0,
                upper: 0.0,
            }),
        };
        if limits != cj.limits {
            return Err(format!(
                "joint '{}': limits chainacc {:?}, strict reader {limits:?}",
                j.name, cj.limits
            ));
        }
        let axis = Unit::new_normalize(j.axis);
        let (c, m, o) = drive[k];
        let value = m * q[c] + o;
        let motion = if cj.kind == JointKind::Prismatic {
            Pose::from_parts(
                Translation3::from(axis.into_inner() * value),
                Rotation3::identity(),
            )
        } else {
            Pose::from_parts(
                Translation3::identity(),
                Rotation3::from_axis_angle(&axis, value),
            )
        };
        t *= motion;
        k += 1;
    }
    let ours = fk::tool_pose(chain, q);
    let d = pose_diff(&ours, &t, chain_scale(chain));
    if d.is_nan() || d > 1e-9 {
        return Err(format!(
            "FK differs from the strict reader's by {d:e} at q = {q:?}:\nchainacc {}\nstrict   {}",
            h(&ours),
            h(&t)
        ));
    }
    Ok(Verdict::Agrees)
}
