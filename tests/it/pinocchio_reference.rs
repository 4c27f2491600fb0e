//! chainacc's kinematics against Pinocchio 4.1.0 on three real arms (UR5, Panda, Kinova Jaco2).
//!
//! The reference values are in `tests/data/reference/pinocchio/` (see the README there). Pinocchio
//! puts the linear rows of a Jacobian first and chainacc the angular rows:
//! `tests/common/reference.rs` says which rows every comparison takes from where.

use chainacc::jacobian;
use nalgebra::DVector;

use crate::common;
use common::compare::max_abs_diff;
use common::json::{matrix_of, str_of, vec_of};
use common::reference::{
    JAC_TOL, check_joint_names, check_reference, linear_first, load, read_json, reference_dir, rows,
};

/// Compares FK and the three Jacobians at every sample; returns the largest errors seen
/// (pose, Jacobians) for the message.
fn check_robot(file: &str) -> (f64, f64) {
    let reference = read_json(file);
    let chain = load(&reference);
    let samples = reference["samples"].as_array().expect("samples");
    assert_eq!(samples.len(), 5, "{file}: five samples");
    let (worst_pose, worst_jac) = check_reference(&chain, &reference, file);
    eprintln!(
        "{file}: largest pose error {worst_pose:.2e}, largest Jacobian error {worst_jac:.2e}"
    );
    (worst_pose, worst_jac)
}

#[test]
fn ur5_base_link_to_tool0() {
    check_robot("ref_ur5.json");
}

#[test]
fn panda_link0_to_link8() {
    check_robot("ref_panda.json");
}

#[test]
fn panda_link0_to_hand_tcp() {
    check_robot("ref_panda_tcp.json");
}

#[test]
fn kinova_base_to_end_effector() {
    check_robot("ref_kinova.json");
}

#[test]
fn ur5_jacobian_time_derivative_and_tip_acceleration() {
    let reference = read_json("jdot_ur5.json");
    let chain = load(&reference);
    check_joint_names(&chain, &reference, "jdot_ur5.json");
    let samples = reference["samples"].as_array().expect("samples");
    assert_eq!(samples.len(), 5);
    let (mut worst_jdot, mut worst_acc) = (0.0f64, 0.0f64);
    for (k, s) in samples.iter().enumerate() {
        let q = vec_of(s, "q");
        let v = vec_of(s, "v");
        let a = vec_of(s, "a");
        let jsd = jacobian::space_dot(&chain, &q, &v);
        let jpd = jacobian::point_dot(&chain, &q, &v);
        let ours = linear_first(&jpd, &rows(&jsd, 0));
        let d = max_abs_diff(&ours, &matrix_of(s, "jacobian_dot_lwa"));
        assert!(
            d < JAC_TOL,
            "sample {k}: jacobian_dot_lwa, largest difference {d:e}"
        );
        worst_jdot = worst_jdot.max(d);

        let jp = jacobian::point(&chain, &q);
        let acc = &jp * DVector::from_vec(a) + &jpd * DVector::from_vec(v);
        let expected = vec_of(s, "tip_linear_acceleration");
        let da = (0..3).fold(0.0f64, |m, i| m.max((acc[i] - expected[i]).abs()));
        assert!(
            da < JAC_TOL,
            "sample {k}: tip_linear_acceleration, largest difference {da:e}"
        );
        worst_acc = worst_acc.max(da);
    }
    eprintln!(
        "jdot_ur5.json: largest dJ error {worst_jdot:.2e}, largest acceleration error {worst_acc:.2e}"
    );
}

#[test]
fn reference_files_name_the_pinned_urdfs() {
    // Each ref_*.json records the SHA-256 of the URDF it was computed from; SHA256SUMS pins the
    // copies (`sha256sum -c urdf/SHA256SUMS`). The two must agree, and the copies must exist.
    let sums =
        std::fs::read_to_string(reference_dir().join("urdf/SHA256SUMS")).expect("SHA256SUMS");
    for file in [
        "ref_ur5.json",
        "ref_panda.json",
        "ref_panda_tcp.json",
        "ref_kinova.json",
    ] {
        let reference = read_json(file);
        let urdf = str_of(&reference, "urdf");
        let line = format!("{}  urdf/{urdf}", str_of(&reference, "urdf_sha256"));
        assert!(
            sums.lines().any(|l| l == line),
            "{file}: '{line}' not in SHA256SUMS"
        );
        assert!(
            reference_dir().join("urdf").join(urdf).is_file(),
            "{urdf} missing"
        );
    }
}
