//! The fused kernels ([`chainacc::kinematics::fused`], [`chainacc::batch`]) against the general
//! product-of-exponentials kernel: pose, space, tool-point and tool Jacobians to 1e-14 on every
//! bundled and reference robot, random chains (axis-aligned and general axes and origins, mimic
//! joints), and the mimic arm; batches bit for bit against the single call; and the reduction of
//! huge revolute values modulo 2 pi.

use chainacc::kinematics::fused::{self, FrameJacobian};
use chainacc::screw::{Pose, pose_from_xyz_rpy};
use chainacc::urdf::{ChainSpec, chain_from_str};
use chainacc::{Chain, Joint, JointKind, Limits, fk, jacobian};
use nalgebra::Vector3;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

use crate::common;
use common::fixtures::{load_or_guess_tip as load, repo, urdf_files};

const TOL: f64 = 1e-14;

fn mimic_arm() -> Chain {
    let p = repo("tests/data/mimic/arm_with_coupled_joints.urdf");
    let text = std::fs::read_to_string(&p).unwrap();
    chain_from_str(&text, "arm.urdf", &ChainSpec::default()).unwrap()
}

/// Relative difference, scaled by the chain's size (m) for linear quantities.
fn close(a: f64, b: f64, scale: f64) -> bool {
    (a - b).abs() <= TOL * scale.max(1.0)
}

/// Checks every fused output against the general kernel at `q`.
fn check(chain: &Chain, q: &[f64], what: &str) {
    let kernel = chain.kernel().expect("at most 8 coordinates");
    let scale = chain.home().translation.vector.norm()
        + chain
            .motions()
            .iter()
            .map(|m| m.joint.origin.translation.vector.norm())
            .sum::<f64>();
    let general = fk::tool_pose(chain, q).to_homogeneous();
    let fast = fused::tool_pose(kernel, q).to_homogeneous();
    for (a, b) in general.iter().zip(fast.iter()) {
        assert!(close(*a, *b, scale), "{what}: pose {general} vs {fast}");
    }
    let mut fj = FrameJacobian::default();
    fj.update(kernel, q);
    assert_eq!(fj.pose().to_homogeneous(), fast, "{what}: fused pose");
    let js = jacobian::space(chain, q);
    let jt = jacobian::tool(chain, q);
    for i in 0..chain.dof() {
        let s = fj.space_column(i).to_vector();
        let t = fj.tool_column(i);
        for r in 0..6 {
            assert!(close(js[(r, i)], s[r], scale), "{what}: space {i} {js} {s}");
            assert!(close(jt[(r, i)], t[r], scale), "{what}: tool {i} {jt} {t}");
        }
        let p = fj.point_column(i);
        for r in 0..3 {
            assert_eq!(p[r], t[r], "{what}: point and tool columns");
        }
    }
}

fn random_q(chain: &Chain, rng: &mut Pcg64) -> Vec<f64> {
    chain
        .joints()
        .iter()
        .map(|j| match j.kind {
            JointKind::Prismatic => rng.random_range(-1.0..1.0),
            _ => rng.random_range(-7.0..7.0),
        })
        .collect()
}

#[test]
fn every_bundled_and_reference_robot() {
    let mut rng = Pcg64::seed_from_u64(13);
    for f in urdf_files() {
        let chain = load(&f);
        for _ in 0..50 {
            let q = random_q(&chain, &mut rng);
            check(&chain, &q, &f.display().to_string());
        }
        check(&chain, &vec![0.0; chain.dof()], &f.display().to_string());
    }
}

#[test]
fn the_mimic_arm() {
    let chain = mimic_arm();
    assert!(chain.has_mimic());
    let mut rng = Pcg64::seed_from_u64(5);
    for _ in 0..200 {
        let q = random_q(&chain, &mut rng);
        check(&chain, &q, "mimic arm");
    }
}

/// An axis: a signed unit axis of the joint frame, or any direction.
fn axis(rng: &mut Pcg64) -> Vector3<f64> {
    let k = rng.random_range(0..4usize);
    let s = if rng.random_bool(0.5) { 1.0 } else { -1.0 };
    match k {
        3 => Vector3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0) + 2.0,
        ),
        _ => Vector3::ith(k, s),
    }
}

/// An origin: none, about one axis, or any rotation; any translation.
fn origin(rng: &mut Pcg64) -> Pose {
    let xyz = [0; 3].map(|_| rng.random_range(-0.5..0.5));
    let mut rpy = [0.0; 3];
    match rng.random_range(0..3) {
        0 => {}
        1 => rpy[rng.random_range(0..3usize)] = rng.random_range(-3.2..3.2),
        _ => rpy = [0; 3].map(|_| rng.random_range(-3.2..3.2)),
    }
    pose_from_xyz_rpy(xyz, rpy)
}

fn random_chain(rng: &mut Pcg64) -> Chain {
    let n = rng.random_range(1..=8usize);
    let joints = (0..n)
        .map(|i| {
            let kind = match rng.random_range(0..5) {
                0 => JointKind::Prismatic,
                1 => JointKind::Continuous,
                _ => JointKind::Revolute,
            };
            Joint {
                name: format!("j{i}"),
                kind,
                limits: (kind != JointKind::Continuous).then_some(Limits {
                    lower: -10.0,
                    upper: 10.0,
                }),
                child_link: format!("l{i}"),
                origin: origin(rng),
                axis_local: axis(rng),
            }
        })
        .collect();
    Chain::new("random", "base", "tip", joints, origin(rng), origin(rng)).unwrap()
}

#[test]
fn random_chains() {
    let mut rng = Pcg64::seed_from_u64(2024);
    for c in 0..400 {
        let chain = random_chain(&mut rng);
        for _ in 0..5 {
            let q = random_q(&chain, &mut rng);
            check(
                &chain,
                &q,
                &format!("random chain {c} {}", chain.type_string()),
            );
        }
    }
}

#[test]
fn random_mimic_chains() {
    let mut rng = Pcg64::seed_from_u64(99);
    for c in 0..200 {
        let base = random_chain(&mut rng);
        let dof = base.dof();
        let coords = rng.random_range(1..=dof);
        // The first `coords` joints are the coordinates; each later one follows one of them.
        let motions: Vec<chainacc::model::Motion> = base
            .motions()
            .iter()
            .enumerate()
            .map(|(i, m)| {
                if i < coords {
                    chainacc::model::Motion::own(m.joint.clone(), i)
                } else {
                    chainacc::model::Motion {
                        joint: m.joint.clone(),
                        coordinate: rng.random_range(0..coords),
                        multiplier: rng.random_range(-2.0..2.0),
                        offset: rng.random_range(-0.5..0.5),
                    }
                }
            })
            .collect();
        let joints = base.joints()[..coords].to_vec();
        let chain = Chain::from_urdf_parts(
            "mimic",
            "base",
            "tip",
            joints,
            motions,
            base.origins().to_vec(),
            base.tip_origins().to_vec(),
            *base.tool(),
            Vec::new(),
        )
        .unwrap();
        for _ in 0..5 {
            let q = random_q(&chain, &mut rng);
            check(&chain, &q, &format!("random mimic chain {c}"));
        }
    }
}

/// q = 1e6 rad + x turns the joint as x does: the pose's rounding no longer grows with |q|
/// (issue 9, item 13). The angle a huge f64 value stands for is taken from the standard library's
/// exactly reduced sine and cosine; without the reduction the product of exponentials is off by
/// about 2e-10 m at 1e6 rad.
#[test]
fn huge_revolute_values_are_reduced_modulo_two_pi() {
    let chain = common::fixtures::ur5_chain();
    let tau = std::f64::consts::TAU;
    let x = [0.3, -1.1, 0.7, 2.0, -0.4, 1.3];
    for turns in [1.0e3, 159_155.0, 1.0e8] {
        let big: Vec<f64> = x.iter().map(|v| v + turns * tau).collect();
        let angle: Vec<f64> = big.iter().map(|b| b.sin().atan2(b.cos())).collect();
        let want = fk::tool_pose(&chain, &angle).to_homogeneous();
        let got = fk::tool_pose(&chain, &big).to_homogeneous();
        let fast = fused::tool_pose(chain.kernel().unwrap(), &big).to_homogeneous();
        let (e, f) = ((want - got).abs().max(), (want - fast).abs().max());
        assert!(
            e < 1e-14 && f < 1e-14,
            "{turns} turns: general {e:e}, fused {f:e}"
        );
    }
}

/// A batch equals the single call bit for bit, partial last block included.
fn check_batch(chain: &Chain, count: usize, rng: &mut Pcg64) {
    let n = chain.dof();
    let qs: Vec<f64> = (0..count).flat_map(|_| random_q(chain, rng)).collect();
    let mut out = chainacc::batch::ToolJacobians::default();
    chainacc::batch::tool_jacobians(chain, &qs, &mut out).unwrap();
    let mut poses = chainacc::batch::ToolPoses::default();
    chainacc::batch::tool_poses(chain, &qs, &mut poses).unwrap();
    assert_eq!(out.len(), count);
    let kernel = chain.kernel().unwrap();
    let mut fj = FrameJacobian::default();
    for (i, q) in qs.chunks_exact(n).enumerate() {
        fj.update(kernel, q);
        assert_eq!(out.pose(i), fj.pose(), "{} config {i}", chain.robot_name());
        assert_eq!(
            poses.pose(i),
            fj.pose(),
            "{} config {i}",
            chain.robot_name()
        );
        for c in 0..n {
            let t = fj.tool_column(c);
            for r in 0..6 {
                assert_eq!(out.entry(i, r, c).to_bits(), t[r].to_bits());
            }
        }
    }
}

#[test]
fn batches_equal_the_single_call_bit_for_bit() {
    let mut rng = Pcg64::seed_from_u64(8);
    for f in urdf_files() {
        check_batch(&load(&f), 1100, &mut rng);
    }
    check_batch(&mimic_arm(), 77, &mut rng);
    for _ in 0..50 {
        let chain = random_chain(&mut rng);
        let count = rng.random_range(1..40);
        check_batch(&chain, count, &mut rng);
    }
    let chain = load(&repo("robots/rrr.urdf"));
    assert!(chainacc::batch::tool_jacobians(&chain, &[0.0; 4], &mut Default::default()).is_err());
}

/// The parallel path follower agrees with the general one (warm-started `ik::solve` and
/// `joint_tolerances`) on the paper's segment AB, densely sampled, and converges on the UR5.
#[test]
fn followed_paths_match_the_general_follower() {
    use chainacc::batch::trajectory::{FollowOptions, follow_points};
    use chainacc::kinematics::trajectory::{BranchChoice, follow};
    use chainacc::tolerance::{self, Allowed, Method};
    let chain = load(&repo("robots/rrr.urdf"));
    let targets: Vec<Vector3<f64>> = (0..=5000)
        .map(|k| Vector3::new(-0.5 + 0.5 * k as f64 / 5000.0, 1.5, 1.5))
        .collect();
    let seed = [0.26, 0.64, -1.37];
    let allowed = [0.0075, 0.0075, 0.0125];
    let options = FollowOptions {
        chunk: 333,
        ..Default::default()
    };
    let fast = follow_points(&chain, &targets, &seed, allowed, None, &options).unwrap();
    let general = follow(
        &chain,
        &targets,
        &BranchChoice::Seed(seed.to_vec()),
        &Default::default(),
    )
    .unwrap();
    let limits = Allowed::new(allowed[0], allowed[1], allowed[2]).unwrap();
    for (k, (f, g)) in fast.iter().zip(&general).enumerate().step_by(7) {
        assert!(f.converged && f.residual < 1e-12, "sample {k}");
        for j in 0..3 {
            assert!(
                (f.q[j] - g.q[j]).abs() < 1e-9,
                "sample {k} joint {j}: {} {}",
                f.q[j],
                g.q[j]
            );
        }
        let t = tolerance::joint_tolerances(
            &chain,
            &jacobian::tool(&chain, &g.q),
            &limits,
            Method::EqualErrors,
            None,
        )
        .unwrap();
        for j in 0..3 {
            let (a, b) = (
                f.combined(j, None).value().unwrap(),
                t.combined[j].value().unwrap(),
            );
            assert!((a - b).abs() < 1e-9 * b, "sample {k}: {a} {b}");
        }
    }
    let ur5 = common::fixtures::ur5_chain();
    let q0 = [0.3, -1.2, 1.4, -0.6, 1.1, 0.2];
    let p0 = fk::tool_point(&ur5, &q0);
    let line: Vec<Vector3<f64>> = (0..20_000)
        .map(|k| p0 + Vector3::new(0.1, 0.05, -0.05) * (k as f64 / 20_000.0))
        .collect();
    let path = follow_points(&ur5, &line, &q0, allowed, None, &FollowOptions::default()).unwrap();
    assert!(path.iter().all(|p| p.converged));
    let again = follow_points(&ur5, &line, &q0, allowed, None, &FollowOptions::default()).unwrap();
    assert_eq!(path, again, "deterministic");
}
