//! Mimic joints: a joint with `<mimic joint="J" multiplier="m" offset="o"/>` follows
//! `q = m q_J + o`. The chain's coordinates are its independent joints; FK, Jacobians, IK and the
//! tolerances work on them. Checked against the same URDF with the mimic tags removed (an
//! independent rebuild whose joints are set by hand) and against central differences.

use chainacc::urdf::{ChainSpec, chain_from_str};
use chainacc::{Chain, fk, ik, jacobian};
use nalgebra::Vector3;

use crate::common;
use common::cli::{chainacc, run_ok};
use common::fixtures::repo;

fn text(name: &str) -> String {
    std::fs::read_to_string(repo(&format!("tests/data/mimic/{name}"))).unwrap()
}

fn coupled() -> Chain {
    chain_from_str(
        &text("arm_with_coupled_joints.urdf"),
        "arm.urdf",
        &ChainSpec::default(),
    )
    .unwrap()
}

/// The same arm with its mimic tags removed: four independent joints.
fn independent() -> Chain {
    let t: String = text("arm_with_coupled_joints.urdf")
        .lines()
        .filter(|l| !l.contains("<mimic"))
        .collect::<Vec<_>>()
        .join("\n");
    chain_from_str(&t, "independent.urdf", &ChainSpec::default()).unwrap()
}

/// The independent arm's joint values for the coupled arm's coordinates.
fn expanded(q: &[f64]) -> [f64; 4] {
    [q[0], q[1], -0.5 * q[1] + 0.2, 0.01 * q[0]]
}

#[test]
fn coordinates_are_the_independent_joints() {
    let c = coupled();
    assert_eq!(c.dof(), 2);
    let names: Vec<&str> = c.joints().iter().map(|j| j.name.as_str()).collect();
    assert_eq!(names, ["joint1", "joint2"]);
    assert_eq!(c.motions().len(), 4);
    assert!(c.has_mimic());
    let m = &c.motions()[2];
    assert_eq!((m.coordinate, m.multiplier, m.offset), (1, -0.5, 0.2));
    assert!(!independent().has_mimic());
}

#[test]
fn fk_and_jacobians_match_the_independent_rebuild() {
    let (c, free) = (coupled(), independent());
    for q in [[0.0, 0.0], [0.3, -0.7], [-1.2, 1.4], [2.5, 0.1]] {
        let e = expanded(&q);
        let a = fk::tool_pose(&c, &q).to_homogeneous();
        let b = fk::tool_pose(&free, &e).to_homogeneous();
        assert!((a - b).abs().max() < 1e-14, "{q:?}");
        let f = fk::frame_chaining(&c, &q).to_homogeneous();
        assert!((a - f).abs().max() < 1e-14, "{q:?}");
        // The coordinate's column is the sum of m times its motions' columns.
        let js = jacobian::space(&c, &q);
        let jf = jacobian::space(&free, &e);
        let col0 = jf.column(0) + jf.column(3) * 0.01;
        let col1 = jf.column(1) + jf.column(2) * -0.5;
        assert!((js.column(0) - col0).abs().max() < 1e-14);
        assert!((js.column(1) - col1).abs().max() < 1e-14);
    }
}

#[test]
fn jacobians_match_central_differences_in_the_coordinates() {
    let c = coupled();
    let q = [0.4, -0.9];
    let qd = [0.7, -1.3];
    let h = 1e-6;
    let jt = jacobian::tool(&c, &q);
    for j in 0..2 {
        let (mut plus, mut minus) = (q, q);
        plus[j] += h;
        minus[j] -= h;
        let fd = (fk::tool_point(&c, &plus) - fk::tool_point(&c, &minus)) / (2.0 * h);
        let col = Vector3::new(jt[(0, j)], jt[(1, j)], jt[(2, j)]);
        assert!((col - fd).norm() < 1e-8, "column {j}: {col:?} vs {fd:?}");
    }
    // dJ/dt along qd, against a central difference of J along the motion.
    let step = |s: f64| [q[0] + s * qd[0], q[1] + s * qd[1]];
    let fd = (jacobian::space(&c, &step(h)) - jacobian::space(&c, &step(-h))) / (2.0 * h);
    let jd = jacobian::space_dot(&c, &q, &qd);
    let d = (&jd - &fd).abs().max();
    assert!(d < 1e-7, "{d}");
}

#[test]
fn ik_solves_for_the_coordinates() {
    let c = coupled();
    let q = [0.5, 0.8];
    let target = ik::Target::Position(fk::tool_point(&c, &q));
    let sol = ik::solve_or_search(&c, &target, Some(&[0.4, 0.6]), &Default::default());
    // Two coordinates cannot reach every point: solve the reachable target exactly.
    let sol = sol.unwrap();
    assert!((fk::tool_point(&c, &sol.q) - fk::tool_point(&c, &q)).norm() < 1e-12);
    assert_eq!(sol.q.len(), 2);
}

#[test]
fn limits_of_a_mimic_joint_count() {
    let c = coupled();
    assert!(c.within_limits(&[2.9, 0.0]));
    assert!(c.within_limits(&[0.0, -1.9]));
    // With joint3's offset at 1.5 rad, q2 = -1.5 puts joint3 at 0.75 + 1.5 = 2.25 rad, beyond its
    // limit of 2 rad, though joint2 itself is inside its own.
    let t = text("arm_with_coupled_joints.urdf").replace("offset=\"0.2\"", "offset=\"1.5\"");
    let shifted = chain_from_str(&t, "shifted.urdf", &ChainSpec::default()).unwrap();
    assert!(!shifted.within_limits(&[0.0, -1.5]));
    assert!(shifted.within_limits(&[0.0, 0.0]));
}

#[test]
fn a_finger_that_follows_an_off_path_joint() {
    // The Panda's right finger follows the left finger's joint, which is not on the path to the
    // right finger: that joint becomes the chain's coordinate under its own name.
    let panda = repo("robots/panda.urdf");
    let spec = ChainSpec {
        tip: Some("panda_rightfinger".into()),
        ..Default::default()
    };
    let c = chainacc::load_chain(&panda, &spec).unwrap();
    assert_eq!(c.dof(), 8);
    assert_eq!(c.joints()[7].name, "panda_finger_joint1");
    assert_eq!(c.motions()[7].joint.name, "panda_finger_joint2");
    // Opening the fingers by d moves the right finger along its own axis (the hand's -y).
    let q0 = [0.0, -0.5, 0.0, -2.0, 0.0, 1.5, 0.8, 0.0];
    let mut q1 = q0;
    q1[7] = 0.03;
    let d = fk::tool_point(&c, &q1) - fk::tool_point(&c, &q0);
    assert!((d.norm() - 0.03).abs() < 1e-12, "{d:?}");
    let left = chainacc::load_chain(
        &panda,
        &ChainSpec {
            tip: Some("panda_leftfinger".into()),
            ..Default::default()
        },
    )
    .unwrap();
    let dl = fk::tool_point(&left, &q1) - fk::tool_point(&left, &q0);
    // The fingers open in opposite directions.
    assert!((d + dl).norm() < 1e-12, "{d:?} {dl:?}");
}

#[test]
fn info_lists_the_mimic_joints() {
    let out = run_ok(
        chainacc()
            .arg("info")
            .arg(repo("tests/data/mimic/arm_with_coupled_joints.urdf")),
    );
    assert!(out.contains("2 joints"), "{out}");
    assert!(
        out.contains("mimic joint joint3 = -0.5 * joint2 + 0.2 rad"),
        "{out}"
    );
    assert!(
        out.contains("mimic joint slide = 0.01 * joint1 + 0 m"),
        "{out}"
    );
    let json = run_ok(
        chainacc()
            .arg("info")
            .arg(repo("tests/data/mimic/arm_with_coupled_joints.urdf"))
            .arg("--json"),
    );
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(v["coordinates"], serde_json::json!(["joint1", "joint2"]));
    assert_eq!(v["joints"][2]["mimic"]["joint"], "joint2");
    assert_eq!(v["joints"][2]["mimic"]["multiplier"], -0.5);
}

#[test]
fn tolerances_are_per_coordinate() {
    let out = run_ok(
        chainacc()
            .arg("tolerance")
            .arg(repo("tests/data/mimic/arm_with_coupled_joints.urdf"))
            .args(["--joints", "0.3,-0.5", "--allowed", "1mm,1mm,1mm"]),
    );
    assert!(
        out.contains("djoint1 [rad]") && out.contains("djoint2 [rad]"),
        "{out}"
    );
    assert!(!out.contains("djoint3"), "{out}");
}

/// `chainacc info tests/data/mimic/<name>`, which must fail with one line; returns that line.
fn fails(name: &str) -> String {
    common::cli::fails(
        chainacc()
            .arg("info")
            .arg(repo(&format!("tests/data/mimic/{name}"))),
    )
}

#[test]
fn a_missing_target_is_a_clear_error() {
    let e = fails("missing_target.urdf");
    assert!(e.contains("missing_target.urdf:14:"), "{e}");
    assert!(
        e.contains(
            "joint 'joint2' mimics joint 'joint_1', which does not exist; did you mean 'joint1'?"
        ),
        "{e}"
    );
}

#[test]
fn a_mimic_of_a_mimic_is_a_clear_error() {
    let e = fails("mimic_of_mimic.urdf");
    assert!(e.contains("mimic_of_mimic.urdf:22:"), "{e}");
    assert!(
        e.contains("joint 'joint3' mimics joint 'joint2', which is itself a mimic joint"),
        "{e}"
    );
}

#[test]
fn two_joint_mimic_chain_loads() {
    let c = chainacc::load_chain(
        repo("tests/data/mimic/two_joints.urdf"),
        &ChainSpec::default(),
    )
    .unwrap();
    assert_eq!((c.dof(), c.motions().len()), (1, 2));
    // Both joints turn together: joint2 = joint1.
    let p = fk::tool_point(&c, &[0.4]);
    assert!(p.iter().all(|v| v.is_finite()));
}

/// Regression (found by the URDF fuzzer): IK brought a coordinate into (-pi, pi] although a
/// prismatic mimic joint follows it (0.01 m per rad), so a full turn moved the slider and FK(IK(x))
/// missed x. A coordinate is an angle modulo 2 pi only if every joint it drives turns by an
/// integer multiple of it.
#[test]
fn a_coordinate_that_drives_a_slider_is_not_wrapped() {
    let c = coupled();
    assert!(!c.is_periodic(0), "joint1 drives the slider");
    assert!(
        !c.is_periodic(1),
        "joint2 drives joint3 by -0.5: half a turn per turn"
    );
    let same = chainacc::load_chain(
        repo("tests/data/mimic/two_joints.urdf"),
        &ChainSpec::default(),
    )
    .unwrap();
    assert!(same.is_periodic(0), "joint2 follows joint1 turn for turn");
}

#[test]
fn wrapping_keeps_the_pose() {
    let c = coupled();
    let q = [3.5, 0.3];
    let mut w = q;
    ik::normalise(&c, &mut w);
    let d = (fk::tool_pose(&c, &q).to_homogeneous() - fk::tool_pose(&c, &w).to_homogeneous())
        .abs()
        .max();
    assert!(d < 1e-12, "normalise moved the tool by {d}");
    assert!(!ik::same_branch(
        &c,
        &[0.1, 0.2],
        &[0.1 + std::f64::consts::TAU, 0.2],
        1e-6
    ));
    let free = independent();
    assert!(ik::same_branch(
        &free,
        &[0.1, 0.2, 0.0, 0.0],
        &[0.1 + std::f64::consts::TAU, 0.2, 0.0, 0.0],
        1e-6
    ));
}
