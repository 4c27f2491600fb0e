//! Text and JSON of the single commands `info`, `fk` and `ik` (`tolerance`'s are in
//! `report::tolerance`).
//!
//! Text uses the given display units and labels every column; JSON is SI and names its units.

use super::tables::{
    Ctx, FAMILY_ROWS, branch_rows, family_note, picked_branch_rows, spread, table,
};
use crate::kinematics::ik::{IkSolution, Target};
use crate::model::Chain;
use crate::model::screw::Pose;
use crate::units::DisplayUnits;
use serde_json::{Value, json};
use std::fmt::Write as _;

fn joint_names(chain: &Chain) -> Vec<&str> {
    chain.joints().iter().map(|j| j.name.as_str()).collect()
}

fn joint_units(chain: &Chain) -> Vec<&'static str> {
    chain.joints().iter().map(|j| j.kind.si_unit()).collect()
}

/// The chain as a table: joints, types, axes, limits, screw axes, and the home pose.
///
/// # Example
/// ```
/// use chainacc::{report::commands::chain_text, units::DisplayUnits, urdf};
/// let chain = urdf::load_chain("robots/rrr.urdf", &Default::default()).unwrap();
/// let text = chain_text(&chain, &DisplayUnits::default());
/// assert!(text.starts_with("robot 'rrr', chain base_link -> tool_point: 3 joints, R-R-R\n"));
/// assert!(text.contains("home pose M of the tool frame (q = 0):\n  position (0.150000, 1.600000, 1.400000) m"));
/// ```
pub fn chain_text(chain: &Chain, u: &DisplayUnits) -> String {
    let mut out = format!(
        "robot '{}', chain {} -> {}: {} joints, {}\n",
        chain.robot_name(),
        chain.base_link(),
        chain.tip_link(),
        chain.dof(),
        chain.type_string()
    );
    let mut rows = vec![vec![
        "#".to_string(),
        "joint".into(),
        "type".into(),
        "axis (joint frame)".into(),
        "lower".into(),
        "upper".into(),
        "unit".into(),
        "screw axis S = (w; v) in base frame, v in m".into(),
    ]];
    for (i, (j, s)) in chain
        .motions()
        .iter()
        .map(|m| &m.joint)
        .zip(chain.screws())
        .enumerate()
    {
        let lim = |v: Option<f64>| {
            v.map_or("none".to_string(), |v| {
                crate::report::number::fixed(u.joint(j.kind, v), 4)
            })
        };
        rows.push(vec![
            (i + 1).to_string(),
            j.name.clone(),
            format!("{:?}", j.kind).to_lowercase(),
            format!(
                "({:.4}, {:.4}, {:.4})",
                j.axis_local.x, j.axis_local.y, j.axis_local.z
            ),
            lim(j.limits.map(|l| l.lower)),
            lim(j.limits.map(|l| l.upper)),
            u.joint_label(j.kind).to_string(),
            format!(
                "({:.4}, {:.4}, {:.4}; {:.4}, {:.4}, {:.4})",
                s.w.x, s.w.y, s.w.z, s.v.x, s.v.y, s.v.z
            ),
        ]);
    }
    out.push_str(&table(&rows, 2));
    out.push_str(&mimic_text(chain, u));
    out.push_str(&pose_text(
        "home pose M of the tool frame (q = 0)",
        chain.home(),
        u,
    ));
    out
}

/// The mimic joints of the chain and the coordinates they follow, as text lines; empty without
/// mimic joints.
fn mimic_text(chain: &Chain, u: &DisplayUnits) -> String {
    if !chain.has_mimic() {
        return String::new();
    }
    let names: Vec<&str> = chain.joints().iter().map(|j| j.name.as_str()).collect();
    let mut out = format!(
        "  coordinates (independent joints, the order of joint values): {}\n",
        names.join(", ")
    );
    for m in chain.motions() {
        let c = &chain.joints()[m.coordinate];
        if !m.is_mimic(&c.name) {
            continue;
        }
        let _ = writeln!(
            out,
            "  mimic joint {} = {} * {} + {} {}",
            m.joint.name,
            m.multiplier,
            c.name,
            u.joint(m.joint.kind, m.offset),
            u.joint_label(m.joint.kind)
        );
    }
    out
}

/// The chain in JSON (SI): the moving joints with limits and space screw axes (a mimic joint with
/// the coordinate it follows), the coordinates, and the home pose `M`.
pub fn chain_json(chain: &Chain) -> Value {
    let joints: Vec<Value> = chain
        .motions()
        .iter()
        .zip(chain.screws())
        .map(|(m, s)| {
            let j = &m.joint;
            let mut v = json!({
                "name": j.name, "type": j.kind, "unit": j.kind.si_unit(), "child_link": j.child_link,
                "axis_local": [j.axis_local.x, j.axis_local.y, j.axis_local.z],
                "limits": j.limits,
                "screw_axis_space": {"w": [s.w.x, s.w.y, s.w.z], "v": [s.v.x, s.v.y, s.v.z]},
            });
            let c = &chain.joints()[m.coordinate];
            if m.is_mimic(&c.name) {
                v["mimic"] = json!({"joint": c.name, "multiplier": m.multiplier, "offset": m.offset});
            }
            v
        })
        .collect();
    let m = chain.home().to_homogeneous();
    let rows: Vec<Vec<f64>> = (0..4)
        .map(|r| (0..4).map(|c| m[(r, c)]).collect())
        .collect();
    json!({
        "robot": chain.robot_name(), "base_link": chain.base_link(), "tip_link": chain.tip_link(),
        "types": chain.type_string(), "joints": joints, "home_pose": rows,
        "coordinates": chain.joints().iter().map(|j| j.name.as_str()).collect::<Vec<_>>(),
        "conventions": "screw axes angular first (w, v), base frame, at q = 0; SI units",
        "bodies": bodies_json(chain),
    })
}

/// The moving bodies and their merged inertials (body frame = the joint's frame): joint, links,
/// mass (kg), centre of mass (m, `null` when massless), inertia about the body frame's origin
/// (kg m^2, rows).
fn bodies_json(chain: &Chain) -> Value {
    let inertials: Vec<_> = chain.links().iter().map(|l| l.inertial).collect();
    let Ok(model) = crate::dynamics::Model::with_link_inertials(chain, &inertials) else {
        return Value::Null;
    };
    let bodies: Vec<Value> = model
        .bodies()
        .iter()
        .map(|b| {
            let g = &b.inertia;
            let i = &g.inertia;
            json!({
                "joint": b.joint, "links": b.links, "mass": g.mass,
                "com": g.com().map(|c| [c.x, c.y, c.z]),
                "inertia_about_origin": (0..3).map(|r| [i[(r, 0)], i[(r, 1)], i[(r, 2)]]).collect::<Vec<_>>(),
            })
        })
        .collect();
    Value::Array(bodies)
}

/// A pose as text: position (m), rotation matrix, and URDF rpy in the display angle unit.
pub fn pose_text(title: &str, t: &Pose, u: &DisplayUnits) -> String {
    let p = t.translation.vector;
    let mut out = format!(
        "{title}:\n  position ({:.6}, {:.6}, {:.6}) m\n",
        p.x, p.y, p.z
    );
    let r = t.rotation.matrix();
    for i in 0..3 {
        let _ = writeln!(
            out,
            "  rotation [{:>10.6} {:>10.6} {:>10.6}]",
            r[(i, 0)],
            r[(i, 1)],
            r[(i, 2)]
        );
    }
    let (roll, pitch, yaw) = t.rotation.euler_angles();
    let _ = writeln!(
        out,
        "  rpy (fixed axes, URDF) ({:.6}, {:.6}, {:.6}) {}",
        u.angle(roll),
        u.angle(pitch),
        u.angle(yaw),
        u.angle_label()
    );
    out
}

/// The result of `fk` in JSON: joint values, position (m) and rotation rows.
pub fn pose_json(q: &[f64], t: &Pose) -> Value {
    let m = t.to_homogeneous();
    let rows: Vec<Vec<f64>> = (0..3)
        .map(|r| (0..3).map(|c| m[(r, c)]).collect())
        .collect();
    let p = t.translation.vector;
    json!({"q": q, "position_m": [p.x, p.y, p.z], "rotation": rows})
}

/// IK solutions as a table: one row per branch with limits flag, iterations and residual.
///
/// # Example
/// ```
/// use chainacc::{kinematics::ik, report::commands::solutions_text, units::DisplayUnits, urdf};
/// let chain = urdf::load_chain("robots/rrr.urdf", &Default::default()).unwrap();
/// let target = ik::Target::Position(nalgebra::Vector3::new(-0.25, 1.5, 1.5));
/// let sols = ik::solve_all(&chain, &target, &Default::default()).unwrap();
/// let text = solutions_text(&chain, &DisplayUnits::default(), &sols);
/// assert_eq!(text.lines().count(), 5); // a header and the four branches
/// assert!(text.lines().next().unwrap().trim_start().starts_with("branch  joint1 [deg]"));
/// assert!(text.contains("15.123148     36.939668    -78.679049"));
/// ```
pub fn solutions_text(chain: &Chain, u: &DisplayUnits, sols: &[IkSolution]) -> String {
    table(&branch_rows(&Ctx::of_chain(chain, *u), sols, None), 2)
}

/// IK solutions in JSON, with joint names and units.
pub fn solutions_json(chain: &Chain, sols: &[IkSolution]) -> Value {
    json!({"joint_names": joint_names(chain), "joint_units": joint_units(chain), "solutions": sols})
}

use super::tolerance::NONE_IN_LIMITS;
pub use super::tolerance::{Configurations, certified_json, tolerance_json, tolerance_text};

/// The family dimension of IK solutions (0 for isolated branches, or fewer than 2 solutions).
fn solutions_family(chain: &Chain, target: &Target, sols: &[IkSolution]) -> usize {
    if sols.len() < 2 {
        return 0;
    }
    let pose = matches!(target, Target::Pose(_));
    sols.iter()
        .map(|s| crate::analysis::family_dimension(chain, &s.q, pose))
        .min()
        .unwrap_or(0)
}

/// The text of `ik`: how many solutions, the table (of a continuous family, a few spread-out
/// members and what the family is), and a warning when none is inside the joint limits.
///
/// # Example
/// ```
/// use chainacc::{kinematics::ik, report::commands::ik_text, units::DisplayUnits, urdf};
/// let spec = urdf::ChainSpec { tip: Some("tool0".into()), ..Default::default() };
/// let chain = urdf::load_chain("robots/ur5.urdf", &spec).unwrap();
/// let target = ik::Target::Position(nalgebra::Vector3::new(0.4, 0.1, 0.3));
/// let sols = ik::solve_all(&chain, &target, &Default::default()).unwrap();
/// let text = ik_text(&chain, &DisplayUnits::default(), &target, &sols, true);
/// assert!(text.contains("a continuous family of dimension 3"), "{text}");
/// assert!(text.lines().count() < 15);
/// ```
pub fn ik_text(
    chain: &Chain,
    u: &DisplayUnits,
    target: &Target,
    sols: &[IkSolution],
    all: bool,
) -> String {
    let c = Ctx::of_chain(chain, *u);
    let m = target.equations();
    let dimension = if all {
        solutions_family(chain, target, sols)
    } else {
        0
    };
    let mut out = format!(
        "{} solution{} for {m} equations:\n",
        sols.len(),
        if sols.len() == 1 { "" } else { "s" }
    );
    let picks: Vec<usize> = if dimension > 0 {
        let qs: Vec<&[f64]> = sols.iter().map(|s| s.q.as_slice()).collect();
        spread(&c.rot, &qs, &[], FAMILY_ROWS)
    } else {
        (0..sols.len()).collect()
    };
    out.push_str(&table(&picked_branch_rows(&c, sols, &picks, None), 2));
    if dimension > 0 {
        let advice = if m == 3 {
            "Every member is in --json. Give the orientation too (--rpy roll,pitch,yaw: 6 \
             equations) for isolated solutions, or analyse one configuration with `chainacc \
             tolerance ... --joints`."
        } else {
            "Every member is in --json; analyse one configuration with `chainacc tolerance ... \
             --joints`."
        };
        let note = family_note(c.n(), m, dimension, sols.len(), picks.len(), advice);
        let _ = writeln!(out, "  {note}");
    }
    if !sols.is_empty() && sols.iter().all(|s| !s.within_limits) {
        let _ = writeln!(out, "  {NONE_IN_LIMITS}");
    }
    out
}

/// The JSON of `ik`: [`solutions_json`], whether a solution inside the joint limits was found,
/// and with `all` the family dimension (0 for isolated branches).
pub fn ik_json(chain: &Chain, target: &Target, sols: &[IkSolution], all: bool) -> Value {
    let mut v = solutions_json(chain, sols);
    v["solution_within_limits"] = json!(sols.iter().any(|s| s.within_limits));
    if all {
        v["family_dimension"] = json!(solutions_family(chain, target, sols));
    }
    v
}
