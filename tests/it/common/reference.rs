//! The Pinocchio 4.1.0 reference values in `tests/data/reference/pinocchio/` (see the README
//! there) and the comparison of a chain with them.
//!
//! Pinocchio puts the linear rows of a Jacobian first; chainacc puts the angular rows first:
//!
//! * `jacobian_lwa` (LOCAL_WORLD_ALIGNED): rows 0-2 = velocity of the tip origin, base axes =
//!   [`jacobian::point`]; rows 3-5 = angular velocity = rows 0-2 of [`jacobian::space`].
//! * `jacobian_world` (WORLD): rows 0-2 = rows 3-5 of [`jacobian::space`], rows 3-5 = rows 0-2.
//! * `jacobian_local` (LOCAL): the same reordering of [`jacobian::body`].

use super::compare::max_abs_diff;
use super::fixtures::repo;
use super::json::{matrix_of, str_of, vec_of};
use chainacc::urdf::{ChainSpec, load_chain};
use chainacc::{Chain, fk, jacobian};
use nalgebra::{DMatrix, Matrix3, Matrix3xX, Matrix6xX, Vector3};
use serde_json::Value;
use std::path::PathBuf;

/// How far chainacc's FK (position in m, rotation entries) may be from Pinocchio's.
pub(crate) const POSE_TOL: f64 = 1e-10;
/// How far chainacc's Jacobians may be from Pinocchio's.
pub(crate) const JAC_TOL: f64 = 1e-9;

/// `tests/data/reference`: `pinocchio/` (the values) and `urdf/` (the URDFs they were computed on).
pub(crate) fn reference_dir() -> PathBuf {
    repo("tests/data/reference")
}

/// One file of `tests/data/reference/pinocchio/`.
pub(crate) fn read_json(name: &str) -> Value {
    let path = reference_dir().join("pinocchio").join(name);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// A Pinocchio reference and the text of the URDF it was computed on.
pub(crate) struct Reference {
    pub file: String,
    pub json: Value,
    pub urdf_text: String,
}

/// Every `ref_*.json` of the pinocchio folder, sorted by file name.
pub(crate) fn references() -> Vec<Reference> {
    let dir = reference_dir().join("pinocchio");
    let mut out = Vec::new();
    for e in std::fs::read_dir(&dir).expect("pinocchio folder") {
        let p = e.expect("entry").path();
        let name = p.file_name().unwrap().to_string_lossy().into_owned();
        if !(name.starts_with("ref_") && name.ends_with(".json")) {
            continue;
        }
        let json = read_json(&name);
        let urdf = json["urdf"].as_str().expect("\"urdf\" field");
        let urdf_path = reference_dir().join("urdf").join(urdf);
        let urdf_text = std::fs::read_to_string(&urdf_path)
            .unwrap_or_else(|e| panic!("{name} names {}: {e}", urdf_path.display()));
        out.push(Reference {
            file: name,
            json,
            urdf_text,
        });
    }
    out.sort_by(|a, b| a.file.cmp(&b.file));
    assert!(out.len() >= 4, "expected the four ref_*.json files");
    out
}

/// The references computed on this URDF text.
pub(crate) fn references_of<'a>(text: &str, refs: &'a [Reference]) -> Vec<&'a Reference> {
    refs.iter().filter(|r| r.urdf_text == text).collect()
}

/// The chain of a reference: its URDF copy, from its base link to its tip link.
pub(crate) fn load(reference: &Value) -> Chain {
    let urdf = reference_dir().join("urdf").join(str_of(reference, "urdf"));
    load_chain(&urdf, &spec_of(reference)).unwrap_or_else(|e| panic!("{}: {e}", urdf.display()))
}

/// The base and tip of a reference.
pub(crate) fn spec_of(reference: &Value) -> ChainSpec {
    ChainSpec {
        base: Some(str_of(reference, "base_link").to_string()),
        tip: Some(str_of(reference, "tip_link").to_string()),
        tool: None,
    }
}

/// The chain's moving joints are the reference's, in order.
#[track_caller]
pub(crate) fn check_joint_names(chain: &Chain, reference: &Value, what: &str) {
    let expected: Vec<&str> = reference["joint_names"]
        .as_array()
        .expect("joint_names")
        .iter()
        .map(|v| v.as_str().expect("joint name"))
        .collect();
    let ours: Vec<&str> = chain.joints().iter().map(|j| j.name.as_str()).collect();
    assert_eq!(ours, expected, "{what}: joint names of the chain");
}

/// A 6 x n Jacobian in Pinocchio's order (linear rows first) from chainacc's linear and angular rows.
pub(crate) fn linear_first(linear: &Matrix3xX<f64>, angular: &Matrix3xX<f64>) -> DMatrix<f64> {
    let n = linear.ncols();
    DMatrix::from_fn(6, n, |i, j| {
        if i < 3 {
            linear[(i, j)]
        } else {
            angular[(i - 3, j)]
        }
    })
}

/// Three rows of a 6 x n Jacobian, from row `from`.
pub(crate) fn rows(m: &Matrix6xX<f64>, from: usize) -> Matrix3xX<f64> {
    m.fixed_rows::<3>(from).into_owned()
}

/// FK and the three Jacobians of `chain` at one reference sample (`what` names it in the
/// messages); returns the largest errors (pose, Jacobians).
#[track_caller]
pub(crate) fn check_sample(chain: &Chain, s: &Value, what: &str) -> (f64, f64) {
    let q = vec_of(s, "q");
    assert_eq!(q.len(), chain.dof(), "{what}: q length");

    // Forward kinematics.
    let pose = fk::tool_pose(chain, &q);
    let p = vec_of(s, "position");
    let dp = (pose.translation.vector - Vector3::new(p[0], p[1], p[2]))
        .abs()
        .max();
    let r = matrix_of(s, "rotation");
    let r = Matrix3::from_fn(|i, j| r[(i, j)]);
    let dr = (pose.rotation.matrix() - r).abs().max();
    assert!(dp < POSE_TOL, "{what}: position error {dp:e}");
    assert!(dr < POSE_TOL, "{what}: rotation error {dr:e}");

    // Jacobians.
    let js = jacobian::space(chain, &q);
    let jb = jacobian::body(chain, &q);
    let jp = jacobian::point(chain, &q);
    let checks = [
        ("jacobian_lwa", linear_first(&jp, &rows(&js, 0))),
        ("jacobian_world", linear_first(&rows(&js, 3), &rows(&js, 0))),
        ("jacobian_local", linear_first(&rows(&jb, 3), &rows(&jb, 0))),
    ];
    let mut worst_jac = 0.0f64;
    for (key, ours) in checks {
        let theirs = matrix_of(s, key);
        let d = max_abs_diff(&ours, &theirs);
        assert!(d < JAC_TOL, "{what}: {key}, largest difference {d:e}");
        worst_jac = worst_jac.max(d);
    }
    (dp.max(dr), worst_jac)
}

/// The joint names, then FK and the three Jacobians at every sample of a reference (`what`
/// names it in the messages); returns the largest errors (pose, Jacobians).
#[track_caller]
pub(crate) fn check_reference(chain: &Chain, reference: &Value, what: &str) -> (f64, f64) {
    check_joint_names(chain, reference, what);
    let samples = reference["samples"].as_array().expect("samples");
    assert!(!samples.is_empty(), "{what}: no samples");
    let (mut worst_pose, mut worst_jac) = (0.0f64, 0.0f64);
    for (k, s) in samples.iter().enumerate() {
        let (p, j) = check_sample(chain, s, &format!("{what} sample {k}"));
        worst_pose = worst_pose.max(p);
        worst_jac = worst_jac.max(j);
    }
    (worst_pose, worst_jac)
}
