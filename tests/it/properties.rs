//! Property tests of the kinematics on random chains.
//!
//! * the product of exponentials equals URDF frame chaining;
//! * the analytic space, body and tool-point Jacobians equal central differences of FK;
//! * the Jacobians' time derivatives equal central differences of the Jacobians along `qd`;
//! * inverse kinematics reproduces the target and finds the branch it came from;
//! * the matrix logarithm keeps rotations too small for `acos` to resolve (the orientation residual
//!   of pose IK).
//!
//! Random chains have 1-8 joints of random kind (revolute, continuous, prismatic), random unit axes,
//! random joint origins (`xyz` in [-0.5, 0.5] m, `rpy` in [-pi, pi]), a random tip offset and tool.

use chainacc::ik::{self, IkOptions, Target};
use chainacc::screw::{self, Pose, pose_from_xyz_rpy};
use chainacc::{Chain, Joint, JointKind, Limits, fk, jacobian};
use nalgebra::{DMatrix, Matrix3xX, Matrix6, Matrix6xX, Rotation3, Translation3, Unit, Vector3};
use proptest::prelude::*;
use std::f64::consts::PI;

use crate::common;
use common::compare::{FD_STEP, FD_TOL, h, max_abs_diff, twist_of};
use common::fixtures::{rrr_chain, ur5_chain};
use common::strategies::{axis, joint_kind, rpy, xyz};

/// One random joint: kind, axis, origin, and its value and velocity for the test.
#[derive(Debug, Clone)]
struct JointSpec {
    kind: JointKind,
    axis: [f64; 3],
    xyz: [f64; 3],
    rpy: [f64; 3],
    q: f64,
    qd: f64,
}

fn pose() -> impl Strategy<Value = Pose> {
    (xyz(), rpy()).prop_map(|(t, r)| pose_from_xyz_rpy(t, r))
}

fn joint_spec(kinds: impl Strategy<Value = JointKind>) -> impl Strategy<Value = JointSpec> {
    (kinds, axis(), xyz(), rpy(), -PI..PI, -1.0f64..1.0).prop_map(
        |(kind, axis, xyz, rpy, q, qd)| {
            // Prismatic joints move at most 1 m.
            let q = if kind == JointKind::Prismatic {
                q / PI
            } else {
                q
            };
            JointSpec {
                kind,
                axis,
                xyz,
                rpy,
                q,
                qd,
            }
        },
    )
}

/// A random chain with the joint values and velocities to test it at.
#[derive(Debug, Clone)]
struct Case {
    chain: Chain,
    q: Vec<f64>,
    qd: Vec<f64>,
}

fn build(specs: &[JointSpec], tip: Pose, tool: Pose) -> Case {
    let joints = specs
        .iter()
        .enumerate()
        .map(|(i, s)| Joint {
            name: format!("j{i}"),
            kind: s.kind,
            limits: match s.kind {
                JointKind::Revolute => Some(Limits {
                    lower: -PI,
                    upper: PI,
                }),
                JointKind::Continuous => None,
                JointKind::Prismatic => Some(Limits {
                    lower: -1.0,
                    upper: 1.0,
                }),
            },
            child_link: format!("l{i}"),
            origin: pose_from_xyz_rpy(s.xyz, s.rpy),
            axis_local: Vector3::from(s.axis),
        })
        .collect();
    let chain = Chain::new("random", "base", "tip", joints, tip, tool).expect("valid random chain");
    Case {
        chain,
        q: specs.iter().map(|s| s.q).collect(),
        qd: specs.iter().map(|s| s.qd).collect(),
    }
}

fn chain_case(joints: std::ops::RangeInclusive<usize>) -> impl Strategy<Value = Case> {
    (
        prop::collection::vec(joint_spec(joint_kind()), joints),
        pose(),
        pose(),
    )
        .prop_map(|(specs, tip, tool)| build(&specs, tip, tool))
}

fn revolute_3r_case() -> impl Strategy<Value = Case> {
    (
        prop::collection::vec(joint_spec(Just(JointKind::Continuous)), 3),
        pose(),
        pose(),
    )
        .prop_map(|(specs, tip, tool)| build(&specs, tip, tool))
}

fn with_step(q: &[f64], i: usize, step: f64) -> Vec<f64> {
    let mut q = q.to_vec();
    q[i] += step;
    q
}

fn along(q: &[f64], qd: &[f64], step: f64) -> Vec<f64> {
    q.iter().zip(qd).map(|(a, b)| a + b * step).collect()
}

fn dyn6(m: &Matrix6xX<f64>) -> DMatrix<f64> {
    DMatrix::from_fn(6, m.ncols(), |i, j| m[(i, j)])
}

fn dyn3(m: &Matrix3xX<f64>) -> DMatrix<f64> {
    DMatrix::from_fn(3, m.ncols(), |i, j| m[(i, j)])
}

/// Joint values equal modulo 2 pi for rotational joints.
fn same_branch(chain: &Chain, a: &[f64], b: &[f64], eps: f64) -> bool {
    chain
        .joints()
        .iter()
        .zip(a.iter().zip(b))
        .all(|(j, (x, y))| {
            let d = if j.kind.is_rotational() {
                ik::wrap(x - y)
            } else {
                x - y
            };
            d.abs() < eps
        })
}

/// The smallest singular value of the 3 x n tool-point Jacobian.
fn point_sigma_min(chain: &Chain, q: &[f64]) -> f64 {
    dyn3(&jacobian::point(chain, q)).singular_values().min()
}

/// Checks the position-IK round trip on `chain` at `q`; returns `Err` with a message on failure.
fn check_position_ik(chain: &Chain, q: &[f64], options: &IkOptions) -> Result<(), TestCaseError> {
    let x = fk::tool_point(chain, q);
    let solutions = ik::solve_all(chain, &Target::Position(x), options)
        .map_err(|e| TestCaseError::fail(format!("solve_all failed at q = {q:?}: {e}")))?;
    for s in &solutions {
        let err = (fk::tool_point(chain, &s.q) - x).norm();
        prop_assert!(
            err < 1e-10,
            "solution {:?} misses the target by {err:e} m",
            s.q
        );
    }
    prop_assert!(
        solutions.iter().any(|s| same_branch(chain, &s.q, q, 1e-6)),
        "no solution is the branch of q = {q:?}; solutions: {:?}",
        solutions.iter().map(|s| &s.q).collect::<Vec<_>>()
    );
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, max_global_rejects: 1 << 16, ..ProptestConfig::default() })]

    #[test]
    fn product_of_exponentials_equals_frame_chaining(case in chain_case(1..=8)) {
        let poe = fk::tool_pose(&case.chain, &case.q);
        let frames = fk::frame_chaining(&case.chain, &case.q);
        let d = (h(&poe) - h(&frames)).abs().max();
        prop_assert!(d < 1e-9, "PoE and frame chaining differ by {d:e}");
        // And at q = 0 both are the home pose M.
        let zero = vec![0.0; case.chain.dof()];
        let d0 = (h(&fk::frame_chaining(&case.chain, &zero)) - h(case.chain.home())).abs().max();
        prop_assert!(d0 < 1e-12, "frame chaining at q = 0 differs from M by {d0:e}");
    }

    #[test]
    fn jacobians_equal_finite_differences_of_fk(case in chain_case(1..=8)) {
        let (chain, q) = (&case.chain, &case.q);
        let n = chain.dof();
        let t_inv = h(&fk::tool_pose(chain, q).inverse());
        let mut fd_space = DMatrix::zeros(6, n);
        let mut fd_body = DMatrix::zeros(6, n);
        let mut fd_point = DMatrix::zeros(3, n);
        for i in 0..n {
            let dt = (h(&fk::tool_pose(chain, &with_step(q, i, FD_STEP)))
                - h(&fk::tool_pose(chain, &with_step(q, i, -FD_STEP))))
                / (2.0 * FD_STEP);
            // Space twist: dT T^-1; body twist: T^-1 dT; point velocity: the translation of dT.
            let s = twist_of(&(dt * t_inv));
            let b = twist_of(&(t_inv * dt));
            for r in 0..6 {
                fd_space[(r, i)] = s[r];
                fd_body[(r, i)] = b[r];
            }
            for r in 0..3 {
                fd_point[(r, i)] = dt[(r, 3)];
            }
        }
        let ds = max_abs_diff(&dyn6(&jacobian::space(chain, q)), &fd_space);
        let db = max_abs_diff(&dyn6(&jacobian::body(chain, q)), &fd_body);
        let dp = max_abs_diff(&dyn3(&jacobian::point(chain, q)), &fd_point);
        prop_assert!(ds < FD_TOL, "space Jacobian differs from FD by {ds:e}");
        prop_assert!(db < FD_TOL, "body Jacobian differs from FD by {db:e}");
        prop_assert!(dp < FD_TOL, "point Jacobian differs from FD by {dp:e}");
        // The point Jacobian is also the angular rows crossed with p plus the linear rows.
        let js = jacobian::space(chain, q);
        let p = fk::tool_point(chain, q);
        let jp = jacobian::point(chain, q);
        for i in 0..n {
            let w = Vector3::new(js[(0, i)], js[(1, i)], js[(2, i)]);
            let v = Vector3::new(js[(3, i)], js[(4, i)], js[(5, i)]);
            let d = (v + w.cross(&p) - jp.column(i)).abs().max();
            prop_assert!(d < 1e-12, "column {i}: v + w x p differs from the point Jacobian by {d:e}");
        }
    }

    #[test]
    fn jacobian_derivatives_equal_finite_differences(case in chain_case(1..=8)) {
        let (chain, q, qd) = (&case.chain, &case.q, &case.qd);
        let plus = along(q, qd, FD_STEP);
        let minus = along(q, qd, -FD_STEP);
        let fd_space = (dyn6(&jacobian::space(chain, &plus)) - dyn6(&jacobian::space(chain, &minus))) / (2.0 * FD_STEP);
        let fd_point = (dyn3(&jacobian::point(chain, &plus)) - dyn3(&jacobian::point(chain, &minus))) / (2.0 * FD_STEP);
        let ds = max_abs_diff(&dyn6(&jacobian::space_dot(chain, q, qd)), &fd_space);
        let dp = max_abs_diff(&dyn3(&jacobian::point_dot(chain, q, qd)), &fd_point);
        prop_assert!(ds < FD_TOL, "space_dot differs from FD by {ds:e}");
        prop_assert!(dp < FD_TOL, "point_dot differs from FD by {dp:e}");
    }

    #[test]
    fn log_keeps_tiny_rotations(
        a in axis(),
        exponent in -14.0f64..-5.0,
        p in xyz(),
    ) {
        // Before the fix, log returned w = 0 for any angle acos could not resolve (below about
        // 1e-8 rad), so pose IK stalled with an uncorrected orientation error and its residual
        // reported 0 rad for it.
        let u = Unit::new_normalize(Vector3::from(a));
        let theta = 10f64.powf(exponent);
        let t = Pose::from_parts(Translation3::from(Vector3::from(p)), Rotation3::from_axis_angle(&u, theta));
        let xi = screw::log(&t);
        let dw = (xi.w - u.into_inner() * theta).norm();
        prop_assert!(dw < 1e-6 * theta, "log w off by {dw:e} for an angle of {theta:e} rad");
        // The exact linear part is G^-1 p theta = p - w x p / 2 + w x (w x p) / 12 + O(theta^4).
        let w = u.into_inner() * theta;
        let p = Vector3::from(p);
        let v = p - w.cross(&p) * 0.5 + w.cross(&w.cross(&p)) / 12.0;
        let dv = (xi.v - v).norm();
        prop_assert!(dv < 1e-15, "log v off by {dv:e} for an angle of {theta:e} rad");
    }

    #[test]
    fn position_ik_round_trip_on_the_rrr(q in prop::array::uniform3(-PI..PI)) {
        let chain = rrr_chain();
        // Away from singular configurations the branch is isolated and well conditioned.
        prop_assume!(point_sigma_min(&chain, &q) > 0.05);
        check_position_ik(&chain, &q, &IkOptions::default())?;
    }

    #[test]
    fn position_ik_round_trip_on_a_random_3r(case in revolute_3r_case()) {
        prop_assume!(point_sigma_min(&case.chain, &case.q) > 0.05);
        check_position_ik(&case.chain, &case.q, &IkOptions::default())?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 128, max_global_rejects: 1 << 16, ..ProptestConfig::default() })]

    #[test]
    fn pose_ik_round_trip_on_the_ur5(
        q in prop::array::uniform6(-PI..PI),
        perturbation in prop::array::uniform6(-0.1f64..0.1),
    ) {
        let chain = ur5_chain();
        let js = jacobian::space(&chain, &q);
        let sigma_min = Matrix6::from_fn(|i, j| js[(i, j)]).singular_values().min();
        prop_assume!(sigma_min > 0.02);
        let target = fk::tool_pose(&chain, &q);
        let seed: Vec<f64> = q.iter().zip(&perturbation).map(|(a, b)| a + b).collect();
        let sol = ik::solve(&chain, &Target::Pose(target), &seed, &IkOptions::default())
            .map_err(|e| TestCaseError::fail(format!("solve failed from seed {seed:?}: {e}")))?;
        let reached = fk::tool_pose(&chain, &sol.q);
        let d = (h(&reached) - h(&target)).abs().max();
        prop_assert!(d < 1e-10, "pose reproduced to {d:e} only");
        // The branch is not checked: near the stretched elbow (q3 close to 0) a 0.1 rad seed error
        // can legitimately land on the elbow-flipped solution of the same pose.
    }
}

/// Random joint-error half-widths up to about 3 deg (or 5 cm for prismatic joints).
fn box_widths(n: usize) -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(0.0f64..0.05, n)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 128, ..ProptestConfig::default() })]

    /// The proven bound of chainacc::tolerance::worst_case is never below a sampled error: not below the
    /// sampled worst case (corners plus local search), nor below any random point of the box; for
    /// the tool point's coordinates and for the rotation error about each base axis.
    #[test]
    fn worst_case_bound_is_never_below_a_sample(
        (case, dq, points) in chain_case(1..=6).prop_flat_map(|c| {
            let n = c.chain.dof();
            (Just(c), box_widths(n), prop::collection::vec(prop::collection::vec(-1.0f64..1.0, n), 16))
        })
    ) {
        use chainacc::tolerance::{pose_error, Row};
        use chainacc::tolerance::worst_case::{worst_case, WorstCaseOptions};
        let w = worst_case(&case.chain, &case.q, &dq, &Row::ALL, &WorstCaseOptions::default());
        let t0 = fk::tool_pose(&case.chain, &case.q);
        for (row, e) in Row::ALL.iter().zip(&w.axes) {
            prop_assert!(e.sampled <= e.bound * (1.0 + 1e-12) + 1e-15, "{row}: sampled {} > bound {}", e.sampled, e.bound);
            for u in &points {
                let q: Vec<f64> = case.q.iter().zip(u).zip(&dq).map(|((q, u), h)| q + u * h).collect();
                let d = pose_error(&t0, &fk::tool_pose(&case.chain, &q))[row.index()].abs();
                prop_assert!(d <= e.bound * (1.0 + 1e-12) + 1e-15, "{row}: point {d} > bound {}", e.bound);
                // The one-joint steps of the local search are exact for the tool point only.
                if !row.is_angular() {
                    prop_assert!(d <= e.sampled * (1.0 + 1e-9) + 1e-15, "{row}: random point {d} beats the sampled worst {}", e.sampled);
                }
            }
        }
        prop_assert!(w.euclidean.sampled <= w.euclidean.bound * (1.0 + 1e-12) + 1e-15);
    }
}
