//! Singular configurations (GitHub issue 5, item 2): the conditioning of the tool-point Jacobian,
//! the near-singular flag and the immobile directions, and inverse kinematics at, outside and just
//! inside the workspace boundary of the paper's R-R-R, and at the aligned wrist of the PUMA 560.
//!
//! The R-R-R (robots/rrr.urdf): joint 1 about the base z axis, joints 2 and 3 about x, joint 2's
//! axis through the shoulder O2 = (0, 0, L1), link 2 of length L2 along y, the tool point at
//! (p1, p2, p3) = (0.15, 0.6, 0.4) m in frame 3. In the plane of joints 2 and 3 the tool point is at
//! `L2 (0, 1) + R(q3) (p2, p3)` from joint 2's axis, farthest from it (the arm stretched) when
//! `R(q3) (p2, p3)` points along the link: `p2 sin q3 + p3 cos q3 = 0` with `p2 cos q3 - p3 sin q3
//! > 0`, i.e. `q3 = -atan2(p3, p2)`. There joints 2 and 3 move the tool point along the same
//! tangent, and joint 1's axis passes through O2 too: no joint changes the distance |P - O2|,
//! which is at its largest, so the immobile direction is the radial one `(P - O2) / |P - O2|`.

use chainacc::ik::{self, IkOptions, Target};
use chainacc::tolerance::{self, Allowed, JointTolerance, Method};
use chainacc::{Chain, Error, Joint, JointKind, Pose, fk, jacobian, screw};
use nalgebra::{Matrix3, SymmetricEigen, Translation3, Vector3};
use serde_json::Value;

use crate::common;
use common::cli::{chainacc, list, run};
use common::fixtures::{L1, L2, P, paper_allowed, paper_branch, path, puma_chain, rrr_chain};
use common::json::f64s;

/// The joint 3 angle of the stretched arm, by hand (see the module comment).
fn stretched_q3() -> f64 {
    -P[2].atan2(P[1])
}

fn shoulder() -> Vector3<f64> {
    Vector3::new(0.0, 0.0, L1)
}

/// Configurations of the stretched arm: several joint 1 and 2 angles, joint 3 stretched.
fn stretched_configs() -> Vec<[f64; 3]> {
    let mut out = Vec::new();
    for i in 0..7 {
        for k in 0..7 {
            // Away from q2 = +/-90 deg, where the arm also points along joint 1's axis (rank 1).
            let q2 = -2.9 + 0.83 * k as f64;
            out.push([-3.0 + 0.97 * i as f64, q2, stretched_q3()]);
        }
    }
    out
}

/// The conditioning computed independently: the eigenvalues of `J J^T` (nalgebra's SymmetricEigen).
fn eigen_singular_values(jp: &nalgebra::Matrix3xX<f64>) -> [f64; 3] {
    let jjt: Matrix3<f64> = jp * jp.transpose();
    let mut ev: Vec<f64> = SymmetricEigen::new(jjt)
        .eigenvalues
        .iter()
        .map(|l| l.max(0.0).sqrt())
        .collect();
    ev.sort_by(|a, b| b.total_cmp(a));
    [ev[0], ev[1], ev[2]]
}

#[test]
fn stretched_angle_maximises_the_radius_about_joint_2() {
    let chain = rrr_chain();
    let q3 = stretched_q3();
    // The frame-3 point vector (p2, p3) turned by q3 lies along the link (y): no z component.
    let (s, c) = q3.sin_cos();
    assert!((P[1] * s + P[2] * c).abs() < 1e-15);
    assert!(P[1] * c - P[2] * s > 0.0);
    // Its radius about joint 2's axis is L2 + |(p2, p3)|, the largest over joint 3.
    let radius = |q3: f64| {
        let p = fk::tool_point(&chain, &[0.0, 0.0, q3]);
        ((p.y).powi(2) + (p.z - L1).powi(2)).sqrt()
    };
    let r_max = L2 + (P[1] * P[1] + P[2] * P[2]).sqrt();
    assert!((radius(q3) - r_max).abs() < 1e-12);
    for d in [-0.1, -1e-3, 1e-3, 0.1] {
        assert!(radius(q3 + d) < r_max);
    }
}

#[test]
fn condition_number_matches_the_eigenvalues_of_j_jt() {
    let chain = rrr_chain();
    let mut configs = vec![paper_branch(&chain)];
    for k in 0..20 {
        let t = k as f64;
        configs.push(vec![-3.0 + 0.31 * t, 2.5 - 0.27 * t, -2.9 + 0.29 * t]);
    }
    for q in &configs {
        let jp = jacobian::point(&chain, q);
        let k = tolerance::conditioning(&jp).unwrap();
        let ev = eigen_singular_values(&jp);
        for (a, b) in k.singular_values.iter().zip(ev) {
            assert!((a - b).abs() <= 1e-9 * ev[0], "{q:?}: {a} vs {b}");
        }
        let kappa = k
            .condition_number
            .expect("these configurations are regular");
        assert!(
            (kappa - ev[0] / ev[2]).abs() <= 1e-7 * kappa,
            "{q:?}: {kappa} vs {}",
            ev[0] / ev[2]
        );
        assert_eq!(k.rank, 3);
        assert!(k.immobile_directions.is_empty());
        assert_eq!(
            k.near_singular,
            kappa > tolerance::NEAR_SINGULAR_CONDITION,
            "{q:?}"
        );
        // The weakest direction is a unit vector that J^T barely sees: |J^T d| = sigma_min.
        let d = Vector3::from(k.weakest_direction);
        assert!((d.norm() - 1.0).abs() < 1e-12);
        assert!(((jp.transpose() * d).norm() - ev[2]).abs() <= 1e-9 * ev[0]);
    }
}

/// A planar R-R arm (links a and b, both axes along z) built with `Chain::new`.
fn planar_rr(a: f64, b: f64) -> Chain {
    let joint = |name: &str, x: f64| Joint {
        name: name.into(),
        kind: JointKind::Continuous,
        limits: None,
        child_link: format!("{name}_link"),
        origin: Translation3::new(x, 0.0, 0.0).into(),
        axis_local: Vector3::z(),
    };
    let tip = Translation3::new(b, 0.0, 0.0).into();
    Chain::new(
        "rr",
        "base",
        "tip",
        vec![joint("j1", 0.0), joint("j2", a)],
        tip,
        Pose::identity(),
    )
    .unwrap()
}

#[test]
fn planar_arm_closed_form_and_its_plane_normal() {
    let (a, b) = (1.0, 0.7);
    let chain = planar_rr(a, b);
    let allowed = Allowed::new(1e-3, 1e-3, 1e-3).unwrap();
    for (q1, q2) in [(0.3, 1.1), (-2.0, 0.4), (1.0, -2.5)] {
        let jp = jacobian::point(&chain, &[q1, q2]);
        let k = tolerance::conditioning(&jp).unwrap();
        // The 2 x 2 planar Jacobian: sigma1 sigma2 = |det| = a b |sin q2| and
        // sigma1^2 + sigma2^2 = |J|_F^2 = a^2 + 2 b^2 + 2 a b cos q2.
        let det = a * b * q2.sin().abs();
        let f = a * a + 2.0 * b * b + 2.0 * a * b * q2.cos();
        let disc = (f * f - 4.0 * det * det).sqrt();
        let (s1, s2) = (((f + disc) / 2.0).sqrt(), ((f - disc) / 2.0).sqrt());
        assert!((k.singular_values[0] - s1).abs() < 1e-12, "{k:?} vs {s1}");
        assert!((k.singular_values[1] - s2).abs() < 1e-12, "{k:?} vs {s2}");
        assert_eq!(k.singular_values[2], 0.0);
        assert_eq!(
            (k.rank, k.condition_number, k.near_singular),
            (2, None, true)
        );
        assert_eq!(k.immobile_directions.len(), 1);
        let n = Vector3::from(k.immobile_directions[0]);
        assert!((n - Vector3::z()).norm() < 1e-12, "plane normal {n:?}");
        // z is unconstrained for every joint, as before; x and y are limited.
        let jt = jacobian::tool(&chain, &[q1, q2]);
        let t =
            tolerance::joint_tolerances(&chain, &jt, &allowed, Method::EqualErrors, None).unwrap();
        assert!(
            t.axes[2]
                .joints
                .iter()
                .all(|j| *j == JointTolerance::Unconstrained)
        );
        assert!(t.combined.iter().all(|j| j.value().is_some()));
        assert_eq!(t.conditioning, k);
    }
    // Stretched (q2 = 0): rank 1, the tool point can move neither out of the plane nor radially.
    let q1: f64 = 0.7;
    let k = tolerance::conditioning(&jacobian::point(&chain, &[q1, 0.0])).unwrap();
    assert_eq!(k.rank, 1);
    assert!((k.singular_values[0] - ((a + b) * (a + b) + b * b).sqrt()).abs() < 1e-12);
    let radial = Vector3::new(q1.cos(), q1.sin(), 0.0);
    let dirs: Vec<Vector3<f64>> = k
        .immobile_directions
        .iter()
        .map(|d| Vector3::from(*d))
        .collect();
    assert_eq!(dirs.len(), 2);
    // They span the plane of z and the radial direction.
    for d in &dirs {
        let in_span = d.dot(&Vector3::z()).powi(2) + d.dot(&radial).powi(2);
        assert!((in_span - 1.0).abs() < 1e-12, "{d:?}");
    }
    assert!(dirs[0].dot(&dirs[1]).abs() < 1e-12);
}

#[test]
fn tool_point_on_the_only_axis_does_not_move_at_all() {
    let j = Joint {
        name: "j1".into(),
        kind: JointKind::Revolute,
        limits: None,
        child_link: "l1".into(),
        origin: Pose::identity(),
        axis_local: Vector3::z(),
    };
    let tip = Translation3::new(0.0, 0.0, 0.5).into();
    let chain = Chain::new("one", "base", "tip", vec![j], tip, Pose::identity()).unwrap();
    let jt = jacobian::tool(&chain, &[0.4]);
    let allowed = Allowed::new(1e-3, 1e-3, 1e-3).unwrap();
    let t = tolerance::joint_tolerances(&chain, &jt, &allowed, Method::EqualErrors, None).unwrap();
    let k = &t.conditioning;
    assert_eq!(
        (k.rank, k.condition_number, k.near_singular),
        (0, None, true)
    );
    assert_eq!(k.singular_values, [0.0; 3]);
    assert_eq!(k.immobile_directions.len(), 3);
    assert!(
        t.combined
            .iter()
            .all(|j| *j == JointTolerance::Unconstrained)
    );
    let json = serde_json::to_string(&t).unwrap();
    assert!(!json.contains("NaN") && !json.contains("inf"), "{json}");
}

#[test]
fn non_finite_jacobian_is_refused() {
    let mut jp = jacobian::point(&rrr_chain(), &[0.1, 0.2, 0.3]);
    jp[(1, 2)] = f64::NAN;
    assert!(matches!(
        tolerance::conditioning(&jp),
        Err(Error::InvalidInput(m)) if m.contains("not finite")
    ));
}

#[test]
fn stretched_rrr_is_near_singular_and_p0_is_not() {
    let chain = rrr_chain();
    let allowed = paper_allowed();
    // The paper's point P0 on its branch (15.123, 36.940, -78.679) deg.
    let q0 = paper_branch(&chain);
    let t0 = tolerance::joint_tolerances(
        &chain,
        &jacobian::tool(&chain, &q0),
        &allowed,
        Method::EqualErrors,
        None,
    )
    .unwrap();
    let k0 = &t0.conditioning;
    assert!(!k0.near_singular, "{k0:?}");
    assert!((k0.condition_number.unwrap() - 5.86).abs() < 0.01, "{k0:?}");
    assert!(k0.immobile_directions.is_empty());

    for q in stretched_configs() {
        let jp = jacobian::point(&chain, &q);
        let t = tolerance::joint_tolerances(
            &chain,
            &jacobian::tool(&chain, &q),
            &allowed,
            Method::EqualErrors,
            None,
        )
        .unwrap();
        let k = &t.conditioning;
        assert!(k.near_singular, "{q:?}: {k:?}");
        assert_eq!((k.rank, k.condition_number), (2, None), "{q:?}: {k:?}");
        let radial = (fk::tool_point(&chain, &q) - shoulder()).normalize();
        assert_eq!(k.immobile_directions.len(), 1);
        let d = Vector3::from(k.immobile_directions[0]);
        assert!(
            (d - radial).norm() < 1e-9 || (d + radial).norm() < 1e-9,
            "{q:?}: immobile {d:?}, radial {radial:?}"
        );
        // The paper's rule is unchanged there: finite, |da| / sum_j |da/dq_j|.
        for (a, ax) in t.axes.iter().enumerate() {
            let sum: f64 = (0..3).map(|j| jp[(a, j)].abs()).sum();
            for j in &ax.joints {
                let v = j.value().expect("every axis is moved by some joint");
                assert!(v.is_finite() && (v - allowed.values()[a] / sum).abs() <= 1e-15 * v);
            }
        }
    }

    // Bent away from stretched by delta, the condition number is about 4.9 / delta: flagged
    // within a few milliradians, with the radial direction the weakest one.
    let base = [0.3, 0.5, stretched_q3()];
    for (delta, flagged) in [(1e-1, false), (1e-2, false), (3e-3, true), (1e-4, true)] {
        let q = [base[0], base[1], base[2] + delta];
        let k = tolerance::conditioning(&jacobian::point(&chain, &q)).unwrap();
        let kappa = k.condition_number.unwrap();
        assert!(
            (kappa * delta / 4.86 - 1.0).abs() < 0.05,
            "delta {delta}: {kappa}"
        );
        assert_eq!(k.near_singular, flagged, "delta {delta}: {kappa}");
        assert_eq!(k.rank, 3);
        let radial = (fk::tool_point(&chain, &q) - shoulder()).normalize();
        assert!(Vector3::from(k.weakest_direction).dot(&radial).abs() > 1.0 - delta);
    }
}

/// The target `O2 + (1 + eps) (P(q) - O2)`: outside the workspace for eps > 0 at a stretched q.
fn radial_target(chain: &Chain, q: &[f64], eps: f64) -> Target {
    let p = fk::tool_point(chain, q);
    Target::Position(shoulder() + (p - shoulder()) * (1.0 + eps))
}

fn assert_reaches(chain: &Chain, target: &Target, sol: &ik::IkSolution, what: &str) {
    let Target::Position(p) = target else {
        unreachable!()
    };
    assert!(sol.q.iter().all(|v| v.is_finite()), "{what}: {sol:?}");
    assert!(sol.residual < 1e-12, "{what}: {sol:?}");
    assert!(
        (fk::tool_point(chain, &sol.q) - p).norm() < 1e-12,
        "{what}: {sol:?}"
    );
}

#[test]
fn ik_on_the_outer_boundary_converges() {
    let chain = rrr_chain();
    let opts = IkOptions::default();
    for q in stretched_configs() {
        let t = radial_target(&chain, &q, 0.0);
        let seed = [q[0] + 0.05, q[1] - 0.04, q[2] + 0.03];
        let sol = ik::solve(&chain, &t, &seed, &opts).unwrap_or_else(|e| panic!("{q:?}: {e}"));
        assert_reaches(&chain, &t, &sol, "on the boundary");
    }
    let q = [0.3, 0.5, stretched_q3()];
    let t = radial_target(&chain, &q, 0.0);
    let all = ik::solve_all(&chain, &t, &opts).unwrap();
    assert!(!all.is_empty());
    for s in &all {
        assert_reaches(&chain, &t, s, "solve_all on the boundary");
    }
}

#[test]
fn ik_just_outside_the_boundary_fails_cleanly() {
    let chain = rrr_chain();
    let opts = IkOptions::default();
    let reach = (fk::tool_point(&chain, &[0.0, 0.0, stretched_q3()]) - shoulder()).norm();
    for q in stretched_configs().into_iter().step_by(5) {
        for eps in [1e-9, 1e-6, 1e-3] {
            let t = radial_target(&chain, &q, eps);
            for seed in [
                q.to_vec(),
                vec![q[0] + 0.05, q[1] - 0.04, q[2] + 0.03],
                vec![0.0; 3],
            ] {
                match ik::solve(&chain, &t, &seed, &opts) {
                    Err(Error::IkNotConverged {
                        residual, starts, ..
                    }) => {
                        assert_eq!(starts, 1);
                        // The best residual is at least the distance outside, and not far above.
                        assert!(
                            residual.is_finite()
                                && residual >= eps * reach * (1.0 - 1e-3)
                                && residual < eps * reach * 1.1 + 1e-10,
                            "{q:?} eps {eps}: residual {residual:e}, {:e} outside",
                            eps * reach
                        );
                    }
                    other => panic!("{q:?} eps {eps} seed {seed:?}: {other:?}"),
                }
            }
            let e = ik::solve_all(&chain, &t, &opts).unwrap_err();
            let msg = e.to_string();
            assert!(
                msg.starts_with("inverse kinematics did not converge: residual ")
                    && !msg.contains("NaN")
                    && !msg.contains("inf"),
                "{msg}"
            );
        }
    }
}

#[test]
fn ik_just_inside_the_boundary_converges_even_from_the_singular_configuration() {
    let chain = rrr_chain();
    let opts = IkOptions::default();
    for q in stretched_configs() {
        for eps in [-1e-12, -1e-9, -1e-6, -1e-3] {
            let t = radial_target(&chain, &q, eps);
            // From nearby, and from the singular configuration itself: there the error lies along
            // the immobile direction and Newton's step is zero; the solver nudges the joints.
            for seed in [vec![q[0] + 0.05, q[1] - 0.04, q[2] + 0.03], q.to_vec()] {
                let sol = ik::solve(&chain, &t, &seed, &opts)
                    .unwrap_or_else(|e| panic!("{q:?} eps {eps} seed {seed:?}: {e}"));
                assert_reaches(&chain, &t, &sol, "just inside");
                // It stays near the seed (the same arm posture, elbow barely bent).
                for (a, b) in sol.q.iter().zip(&q) {
                    assert!(ik::wrap(a - b).abs() < 0.2, "{q:?} eps {eps}: {sol:?}");
                }
            }
        }
    }
}

#[test]
fn puma_pose_ik_with_axes_4_and_6_aligned() {
    let chain = puma_chain();
    assert_eq!(chain.dof(), 6);
    let opts = IkOptions::default();
    for (i, q) in [
        [0.2, 0.5, -0.3, 0.4, 0.0, -0.6],
        [-1.0, 1.2, -2.0, 1.5, 0.0, 2.0],
        [0.7, 0.1, 0.4, -0.9, 0.0, 0.3],
    ]
    .iter()
    .enumerate()
    {
        // Joint 5 = 0: axes 4 and 6 are the same line, the 6 x 6 Jacobian is singular.
        let js = jacobian::space(&chain, q);
        let (w4, w6) = (js.fixed_view::<3, 1>(0, 3), js.fixed_view::<3, 1>(0, 5));
        assert!((w4 - w6).norm() < 1e-12);
        let pose = fk::tool_pose(&chain, q);
        let t = Target::Pose(pose);
        let seeds = [
            q.to_vec(),
            // Exactly singular too, with joints 4 and 6 off.
            vec![q[0], q[1], q[2], q[3] + 0.3, 0.0, q[5] + 0.2],
            q.iter().map(|v| v + 0.05).collect(),
            q.iter().map(|v| v - 0.2).collect(),
        ];
        for seed in &seeds {
            match ik::solve(&chain, &t, seed, &opts) {
                Ok(sol) => {
                    assert!(sol.residual < 1e-12, "{i}: {sol:?}");
                    let got = fk::tool_pose(&chain, &sol.q);
                    let d = (got.to_homogeneous() - pose.to_homogeneous()).abs().max();
                    assert!(d < 1e-11, "{i}: pose differs by {d:e}");
                    // On the family q4 + q6 = const (mod 2 pi) with q5 = 0, or the wrist flipped.
                    assert!(sol.q.iter().all(|v| v.is_finite()));
                }
                Err(e @ Error::IkNotConverged { residual, .. }) => {
                    assert!(residual.is_finite(), "{e}");
                    assert!(e.to_string().contains("residual"), "{e}");
                    panic!("{i}: seed {seed:?} should converge here: {e}");
                }
                Err(e) => panic!("{i}: {e}"),
            }
        }
    }
    // An unreachable pose (1 m beyond the arm) fails cleanly from the singular configuration.
    let q = [0.2, 0.5, -0.3, 0.4, 0.0, -0.6];
    let mut far = fk::tool_pose(&chain, &q);
    far.translation.vector += Vector3::new(1.0, 0.0, 0.0);
    match ik::solve(&chain, &Target::Pose(far), &q, &opts) {
        Err(e @ Error::IkNotConverged { residual, .. }) => {
            assert!(residual.is_finite() && residual > 0.1, "{e}");
            assert!(e.to_string().contains("residual"), "{e}");
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn puma_position_ik_of_the_flange_at_the_aligned_wrist() {
    // The flange origin is the wrist centre: joints 4 to 6 do not move it, so joint 5 = 0 does
    // not matter for position IK (6 joints, 3 equations: damped least squares).
    let chain = puma_chain();
    let q = [0.2, 0.5, -0.3, 0.4, 0.0, -0.6];
    let p = fk::tool_point(&chain, &q);
    let k = tolerance::conditioning(&jacobian::point(&chain, &q)).unwrap();
    assert_eq!(k.rank, 3, "{k:?}");
    let seed: Vec<f64> = q.iter().map(|v| v + 0.1).collect();
    let sol = ik::solve(&chain, &Target::Position(p), &seed, &IkOptions::default()).unwrap();
    assert!((fk::tool_point(&chain, &sol.q) - p).norm() < 1e-12);
}

// ---------------------------------------------------------------------------------------------
// Through the binary
// ---------------------------------------------------------------------------------------------

/// Every `null` in the JSON is under one of `allowed` keys; every number is finite.
fn check_nulls(v: &Value, key: &str, allowed: &[&str], path: &str) {
    match v {
        Value::Null => assert!(allowed.contains(&key), "null at {path}"),
        Value::Number(n) => assert!(n.as_f64().is_some_and(f64::is_finite), "{path}: {n}"),
        Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                check_nulls(x, key, allowed, &format!("{path}[{i}]"));
            }
        }
        Value::Object(o) => {
            for (k, x) in o {
                check_nulls(x, k, allowed, &format!("{path}.{k}"));
            }
        }
        _ => {}
    }
}

#[test]
fn cli_tolerance_json_at_the_stretched_configuration_has_no_nan() {
    let q = [0.3, 0.5, stretched_q3()];
    let (ok, out, err) = run(chainacc().args([
        "tolerance",
        &path("robots/rrr.urdf"),
        "--joints",
        &list(&q),
        "--allowed",
        "7.5mm,7.5mm,12.5mm",
        "--certify",
        "--json",
    ]));
    assert!(ok, "{err}");
    assert!(
        !out.contains("NaN") && !out.contains("inf") && !err.contains("panicked"),
        "{out}"
    );
    let v: Value = serde_json::from_str(&out).unwrap();
    // A configuration given with --joints is no IK branch: its `branch` is null.
    check_nulls(&v, "", &["condition_number", "branch"], "");
    assert_eq!(v["solutions"][0]["branch"], Value::Null);
    let k = &v["solutions"][0]["conditioning"];
    assert_eq!(k["near_singular"], true);
    assert_eq!(k["rank"], 2);
    assert!(k["condition_number"].is_null());
    let d = f64s(&k["immobile_directions"][0]);
    let radial = (fk::tool_point(&rrr_chain(), &q) - shoulder()).normalize();
    assert!((Vector3::new(d[0], d[1], d[2]).dot(&radial).abs() - 1.0).abs() < 1e-9);

    let (ok, text, err) = run(chainacc().args([
        "tolerance",
        &path("robots/rrr.urdf"),
        "--joints",
        &list(&q),
        "--allowed",
        "7.5mm,7.5mm,12.5mm",
    ]));
    assert!(ok, "{err}");
    assert!(
        text.contains("  Jacobian condition number undefined, rank 2 of 3 (singular values "),
        "{text}"
    );
    assert!(
        text.contains("warning: NEAR SINGULAR (rank 2 of 3): the tool point cannot move along ("),
        "{text}"
    );
}

#[test]
fn cli_tolerance_at_p0_is_well_conditioned() {
    let (ok, text, err) = run(chainacc().args([
        "tolerance",
        &path("robots/rrr.urdf"),
        "--target",
        "-0.25,1.5,1.5",
        "--seed",
        "15,37,-79",
        "--deg",
        "--allowed",
        "7.5mm,7.5mm,12.5mm",
    ]));
    assert!(ok, "{err}");
    assert!(
        text.contains("  Jacobian condition number 5.86 (singular values 1.725858, 1.518984, 0.294281 m/rad)\n"),
        "{text}"
    );
    assert!(!text.contains("SINGULAR"), "{text}");
    // The existing rows are unchanged.
    assert!(text.contains("0.2593679"), "{text}");
}

#[test]
fn cli_ik_outside_the_boundary_is_a_clean_error() {
    let chain = rrr_chain();
    let q = [0.3, 0.5, stretched_q3()];
    let Target::Position(p) = radial_target(&chain, &q, 1e-6) else {
        unreachable!()
    };
    let (ok, _, err) = run(chainacc().args([
        "ik",
        &path("robots/rrr.urdf"),
        "--target",
        &list(p.as_slice()),
        "--seed",
        &list(&q),
    ]));
    assert!(!ok);
    assert!(
        err.starts_with("chainacc: error: inverse kinematics did not converge: residual ")
            && !err.contains("panicked")
            && !err.contains("NaN"),
        "{err}"
    );
    // Just inside, from the singular configuration: converges.
    let Target::Position(p) = radial_target(&chain, &q, -1e-9) else {
        unreachable!()
    };
    let (ok, out, err) = run(chainacc().args([
        "ik",
        &path("robots/rrr.urdf"),
        "--target",
        &list(p.as_slice()),
        "--seed",
        &list(&q),
        "--json",
    ]));
    assert!(ok, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert!(
        v["solutions"][0]["residual"].as_f64().unwrap() < 1e-12,
        "{out}"
    );
}

#[test]
fn cli_puma_pose_ik_with_the_wrist_aligned() {
    let chain = puma_chain();
    let q = [0.2, 0.5, -0.3, 0.4, 0.0, -0.6];
    let pose = fk::tool_pose(&chain, &q);
    let (r, p, y) = pose.rotation.euler_angles();
    let back = screw::pose_from_xyz_rpy(pose.translation.vector.into(), [r, p, y]);
    assert!((back.to_homogeneous() - pose.to_homogeneous()).abs().max() < 1e-12);
    let seed = [0.25, 0.45, -0.25, 0.5, 0.0, -0.7];
    let (ok, out, err) = run(chainacc().args([
        "ik",
        &path("robots/puma560.urdf"),
        "--target",
        &list(pose.translation.vector.as_slice()),
        "--rpy",
        &list(&[r, p, y]),
        "--seed",
        &list(&seed),
        "--json",
    ]));
    assert!(ok, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    let sol = &v["solutions"][0];
    assert!(sol["residual"].as_f64().unwrap() < 1e-12, "{out}");
    let got = f64s(&sol["q"]);
    // The wrist stays aligned; joints 4 and 6 share the rotation about their common axis.
    assert!(got[4].abs() < 1e-9, "{got:?}");
    assert!(
        ik::wrap(got[3] + got[5] - (q[3] + q[5])).abs() < 1e-9,
        "{got:?}"
    );
    let d = (fk::tool_pose(&chain, &got).to_homogeneous() - pose.to_homogeneous())
        .abs()
        .max();
    assert!(d < 1e-11);
}

#[test]
fn cli_analyze_a_path_through_the_stretched_arm() {
    let dir = tempfile::tempdir().unwrap();
    let q3 = stretched_q3();
    let yaml = format!(
        "robot: {{ urdf: {urdf}, tip: link3, tool: {{ xyz: [0.15, 0.60, 0.40] }} }}\n\
         allowed: {{ x: 7.5 mm, y: 7.5 mm, z: 12.5 mm }}\n\
         trajectories:\n\
         \x20 - name: bend\n\
         \x20   joint_path: [[0.3, 0.5, {a}], [0.3, 0.5, {b}]]\n\
         \x20   samples: 21\n",
        urdf = path("robots/rrr.urdf"),
        a = q3 - 0.2,
        b = q3 + 0.2,
    );
    let cfg = dir.path().join("bend.yaml");
    std::fs::write(&cfg, yaml).unwrap();
    let out = dir.path().join("out");
    let (ok, text, err) = run(chainacc()
        .args(["analyze", "--verbose"])
        .arg(&cfg)
        .arg("--out")
        .arg(&out));
    assert!(ok, "{err}");
    assert!(
        text.contains(
            "Jacobian condition number along the path: undefined (rank below 3) at 1 of 21 samples, \
             the first at s = "
        ),
        "{text}"
    );
    // Only the stretched sample: its neighbours, bent by 0.02 rad, have condition numbers of 243.
    assert!(
        text.contains(
            "  warning: NEAR SINGULAR: 1 of 21 samples are near a singular configuration \
             (Jacobian condition number above 1000, or rank below 3), the first is sample 10 (u = 0.5000)"
        ),
        "{text}"
    );
    let csv = std::fs::read_to_string(out.join("bend.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header.last(), Some(&"condition_number"));
    let last: Vec<&str> = lines.map(|l| l.rsplit(',').next().unwrap()).collect();
    assert_eq!(last.len(), 21);
    assert_eq!(last[10], "", "the stretched sample has no condition number");
    for (i, v) in last.iter().enumerate().filter(|(i, _)| *i != 10) {
        let k: f64 = v.parse().unwrap_or_else(|_| panic!("sample {i}: {v:?}"));
        assert!(k.is_finite() && k > 1.0, "sample {i}: {k}");
    }
    assert!(!csv.contains("NaN") && !csv.contains("inf"));
    let json = std::fs::read_to_string(out.join("summary.json")).unwrap();
    assert!(!json.contains("NaN") && !json.contains("inf"));
    let v: Value = serde_json::from_str(&json).unwrap();
    let k = &v["analysis"]["trajectories"][0]["samples"][10]["tolerances"][0]["conditioning"];
    assert_eq!(k["rank"], 2, "{k}");
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(html.contains("<p class=\"warning\">warning: NEAR SINGULAR: "));
    assert!(html.contains("Jacobian condition number along the path: undefined (rank below 3)"));
}
