//! robots/puma560.urdf against the standard DH table of Corke's `mdl_puma560` (Armstrong, Khatib &
//! Burdick 1986; Corke & Armstrong-Helouvry 1994), computed here independently of the URDF loader:
//! `A_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i)` as explicit 4 x 4 matrices.

use approx::assert_relative_eq;
use chainacc::ik::{self, Target};
use chainacc::urdf;
use chainacc::{fk, screw};
use nalgebra::{Matrix3, Matrix4, Vector3};
use std::f64::consts::{FRAC_PI_2, PI};

use crate::common;
use common::compare::assert_close_n;
use common::fixtures::{puma_chain, puma_urdf, puma_wrist_chain};

/// (d, a, alpha) of links 1..6, m and rad.
const DH: [(f64, f64, f64); 6] = [
    (0.0, 0.0, FRAC_PI_2),
    (0.0, 0.4318, 0.0),
    (0.15005, 0.0203, -FRAC_PI_2),
    (0.4318, 0.0, FRAC_PI_2),
    (0.0, 0.0, -FRAC_PI_2),
    (0.0, 0.0, 0.0),
];

/// Corke's qlim in degrees.
const QLIM_DEG: [(f64, f64); 6] = [
    (-160.0, 160.0),
    (-45.0, 225.0),
    (-225.0, 45.0),
    (-110.0, 170.0),
    (-100.0, 100.0),
    (-266.0, 266.0),
];

const D3: f64 = 0.15005;
const A2: f64 = 0.4318;
const A3: f64 = 0.0203;
const D4: f64 = 0.4318;

fn rz(t: f64) -> Matrix4<f64> {
    let (s, c) = t.sin_cos();
    Matrix4::new(
        c, -s, 0.0, 0.0, s, c, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0,
    )
}

fn rx(t: f64) -> Matrix4<f64> {
    let (s, c) = t.sin_cos();
    Matrix4::new(
        1.0, 0.0, 0.0, 0.0, 0.0, c, -s, 0.0, 0.0, s, c, 0.0, 0.0, 0.0, 0.0, 1.0,
    )
}

fn tz(d: f64) -> Matrix4<f64> {
    Matrix4::new(
        1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, d, 0.0, 0.0, 0.0, 1.0,
    )
}

fn tx(a: f64) -> Matrix4<f64> {
    Matrix4::new(
        1.0, 0.0, 0.0, a, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0,
    )
}

/// The DH link transform A_i (i from 1).
fn dh_link(i: usize, theta: f64) -> Matrix4<f64> {
    let (d, a, alpha) = DH[i - 1];
    rz(theta) * tz(d) * tx(a) * rx(alpha)
}

/// A_1 ... A_k for the first k joint values of q.
fn dh_product(q: &[f64], k: usize) -> Matrix4<f64> {
    (1..=k).fold(Matrix4::identity(), |t, i| t * dh_link(i, q[i - 1]))
}

fn translation(t: &Matrix4<f64>) -> Vector3<f64> {
    Vector3::new(t[(0, 3)], t[(1, 3)], t[(2, 3)])
}

/// Deterministic uniform samples in (-pi, pi) (xorshift64*), no extra crate.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let u = (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64;
        (2.0 * u - 1.0) * PI
    }

    fn config(&mut self, n: usize) -> Vec<f64> {
        (0..n).map(|_| self.next()).collect()
    }
}

#[test]
fn loads_with_default_base_and_tip() {
    let chain = puma_chain();
    assert_eq!(chain.robot_name(), "puma560");
    assert_eq!(chain.base_link(), "base_link");
    assert_eq!(chain.tip_link(), "flange");
    assert_eq!(chain.dof(), 6);
    assert_eq!(chain.type_string(), "R-R-R-R-R-R");
    for (i, (j, (lo, hi))) in chain.joints().iter().zip(QLIM_DEG).enumerate() {
        assert_eq!(j.name, format!("joint{}", i + 1));
        assert_eq!(j.kind, chainacc::JointKind::Revolute);
        let l = j.limits.expect("revolute joints have limits");
        assert_relative_eq!(l.lower, lo.to_radians(), epsilon = 1e-15);
        assert_relative_eq!(l.upper, hi.to_radians(), epsilon = 1e-15);
    }
}

#[test]
fn zero_pose_is_corkes_fkine_qz() {
    let chain = puma_chain();
    let q = [0.0; 6];
    let t = fk::tool_pose(&chain, &q);
    // p560.fkine(qz): identity rotation, t = (0.4521, -0.15005, 0.4318) m.
    assert_close_n::<3>(
        t.translation.vector.as_slice(),
        &[0.4521, -0.15005, 0.4318],
        1e-12,
        "fkine(qz) t",
    );
    assert_close_n::<9>(
        t.rotation.matrix().as_slice(),
        Matrix3::<f64>::identity().as_slice(),
        1e-12,
        "fkine(qz) R",
    );
    // ... which is the DH product at zero angles.
    assert_close_n::<16>(
        t.to_homogeneous().as_slice(),
        dh_product(&q, 6).as_slice(),
        1e-12,
        "DH at qz",
    );
}

#[test]
fn flange_pose_equals_the_dh_product() {
    let chain = puma_chain();
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    for _ in 0..200 {
        let q = rng.config(6);
        let dh = dh_product(&q, 6);
        assert_close_n::<16>(
            fk::tool_pose(&chain, &q).to_homogeneous().as_slice(),
            dh.as_slice(),
            1e-12,
            "PoE vs DH",
        );
        assert_close_n::<16>(
            fk::frame_chaining(&chain, &q).to_homogeneous().as_slice(),
            dh.as_slice(),
            1e-12,
            "frames vs DH",
        );
    }
}

#[test]
fn tool_on_link3_is_the_dh_wrist_centre() {
    let chain = puma_wrist_chain();
    let full = puma_chain();
    assert_eq!(chain.dof(), 3);
    assert_eq!(chain.tip_link(), "link3");
    // The fixture's tool is the DH wrist centre (a3, d4, d3) in link 3's frame.
    assert_eq!(
        *chain.tool(),
        screw::pose_from_xyz_rpy([A3, D4, D3], [0.0; 3])
    );
    let mut rng = Rng(0x0123_4567_89AB_CDEF);
    for _ in 0..200 {
        let q = rng.config(6);
        // Origin of DH frame 4 = (0, 0, d4) in DH frame 3; it does not depend on q4.
        let wc = translation(&dh_product(&q, 4));
        assert_close_n::<3>(
            wc.as_slice(),
            translation(&(dh_product(&q, 3) * tz(D4))).as_slice(),
            1e-12,
            "frame 4 origin",
        );
        assert_close_n::<3>(
            fk::tool_point(&chain, &q[..3]).as_slice(),
            wc.as_slice(),
            1e-12,
            "link3 tool point",
        );
        // With a4 = a5 = a6 = d5 = d6 = 0 the flange origin is the wrist centre too.
        assert_close_n::<3>(
            fk::tool_point(&full, &q).as_slice(),
            wc.as_slice(),
            1e-12,
            "flange origin",
        );
    }
}

/// The closed-form position IK of the wrist centre for this DH table, all 4 branches.
///
/// In frame 1 (after A_1) joints 2 and 3 turn about z1 = (s1, -c1, 0) and everything after them
/// stays at offset d3 along z1, so `s1 px - c1 py = d3`:
/// `theta1 = atan2(py, px) + atan2(d3, +-sqrt(px^2 + py^2 - d3^2))`. In the arm plane (x1, y1 = z0)
/// the wrist is `Rz(theta2) (a2 + u, v)` with `u = a3 c3 - d4 s3`, `v = a3 s3 + d4 c3`, so
/// `u = (rho^2 - a2^2 - a3^2 - d4^2) / (2 a2)` with `rho^2 = |p|^2 - d3^2`:
/// `theta3 = -atan2(d4, a3) +- acos(u / sqrt(a3^2 + d4^2))`, and
/// `theta2 = atan2(pz, x1) - atan2(v, a2 + u)` with `x1 = c1 px + s1 py`.
fn closed_form(p: &Vector3<f64>) -> Vec<[f64; 3]> {
    let r2 = p.x * p.x + p.y * p.y;
    let lateral = (r2 - D3 * D3).sqrt();
    let rho2 = p.norm_squared() - D3 * D3;
    let u = (rho2 - A2 * A2 - A3 * A3 - D4 * D4) / (2.0 * A2);
    let big_r = (A3 * A3 + D4 * D4).sqrt();
    assert!(
        lateral > 1e-3 && (u / big_r).abs() < 1.0 - 1e-3,
        "test point must be generic"
    );
    let mut out = Vec::new();
    for s1 in [1.0, -1.0] {
        let t1 = p.y.atan2(p.x) + D3.atan2(s1 * lateral);
        let x1 = t1.cos() * p.x + t1.sin() * p.y;
        for s3 in [1.0, -1.0] {
            let t3 = -D4.atan2(A3) + s3 * (u / big_r).acos();
            let v = A3 * t3.sin() + D4 * t3.cos();
            let t2 = p.z.atan2(x1) - v.atan2(A2 + u);
            out.push([t1, t2, t3]);
        }
    }
    out
}

#[test]
fn wrist_centre_ik_finds_the_four_closed_form_branches() {
    let chain = puma_wrist_chain();
    let q_gen = [0.5, 0.3, -1.2];
    let p = fk::tool_point(&chain, &q_gen);
    let expected = closed_form(&p);
    // The closed form itself reproduces the point (checked against the independent DH product).
    for e in &expected {
        let q = [e[0], e[1], e[2], 0.0, 0.0, 0.0];
        assert_close_n::<3>(
            translation(&dh_product(&q, 4)).as_slice(),
            p.as_slice(),
            1e-12,
            "closed form",
        );
    }

    let branches = ik::solve_all(&chain, &Target::Position(p), &Default::default()).unwrap();
    for b in &branches {
        println!(
            "branch: q = ({:.6}, {:.6}, {:.6}) deg, within limits: {}",
            b.q[0].to_degrees(),
            b.q[1].to_degrees(),
            b.q[2].to_degrees(),
            b.within_limits
        );
    }
    assert_eq!(branches.len(), 4, "left/right arm x elbow up/down");
    let mut matched = [false; 4];
    for b in &branches {
        assert_close_n::<3>(
            fk::tool_point(&chain, &b.q).as_slice(),
            p.as_slice(),
            1e-10,
            "IK branch",
        );
        assert_close_n::<3>(
            translation(&dh_product(&[b.q[0], b.q[1], b.q[2], 0.0], 4)).as_slice(),
            p.as_slice(),
            1e-10,
            "IK branch (DH)",
        );
        // Geometric condition on theta1: the wrist centre is at signed offset d3 along z1.
        let (s1, c1) = b.q[0].sin_cos();
        assert_relative_eq!(s1 * p.x - c1 * p.y, D3, epsilon = 1e-10);
        let k = expected
            .iter()
            .position(|e| {
                e.iter()
                    .zip(&b.q)
                    .all(|(x, y)| ik::wrap(x - y).abs() < 1e-8)
            })
            .unwrap_or_else(|| panic!("branch {:?} is not a closed-form solution", b.q));
        assert!(
            !matched[k],
            "two branches match the same closed-form solution"
        );
        matched[k] = true;
    }
    assert!(matched.iter().all(|&m| m));
    // Exactly two distinct theta1 values (left and right arm), two theta3 values (elbow).
    let distinct = |idx: usize| {
        let mut v: Vec<f64> = Vec::new();
        for b in &branches {
            if !v.iter().any(|x| ik::wrap(x - b.q[idx]).abs() < 1e-8) {
                v.push(b.q[idx]);
            }
        }
        v.len()
    };
    assert_eq!(distinct(0), 2);
    assert_eq!(distinct(2), 2);
}

#[test]
fn inertials_are_corkes_values_in_dh_link_frames() {
    // Corke's mdl_puma560: m (kg), r (m, DH frame i), diag I about the COM (kg m^2, DH frame i).
    let corke: [(f64, [f64; 3], [f64; 3]); 6] = [
        (0.0, [0.0, 0.0, 0.0], [0.0, 0.35, 0.0]),
        (17.4, [-0.3638, 0.006, 0.2275], [0.13, 0.524, 0.539]),
        (4.8, [-0.0203, -0.0141, 0.070], [0.066, 0.086, 0.0125]),
        (0.82, [0.0, 0.019, 0.0], [1.8e-3, 1.3e-3, 1.8e-3]),
        (0.34, [0.0, 0.0, 0.0], [0.3e-3, 0.4e-3, 0.3e-3]),
        (0.09, [0.0, 0.0, 0.032], [0.15e-3, 0.15e-3, 0.04e-3]),
    ];
    let text = std::fs::read_to_string(puma_urdf()).unwrap();
    let robot = urdf::parse_robot(&text, "puma560.urdf").unwrap();
    for (i, (m, r, inertia)) in corke.iter().enumerate() {
        let name = format!("link{}", i + 1);
        let link = robot.links.iter().find(|l| l.name == name).unwrap();
        let inr = &link.inertial;
        // DH frame i in URDF link i's frame: Tz(d_i) Tx(a_i) Rx(alpha_i); COM frame = that * Tr(r).
        let (d, a, alpha) = DH[i];
        let com_frame = tz(d) * tx(a) * rx(alpha) * Matrix4::new_translation(&Vector3::from(*r));
        let urdf_frame =
            screw::pose_from_xyz_rpy(inr.origin.xyz.0, inr.origin.rpy.0).to_homogeneous();
        assert_close_n::<16>(
            urdf_frame.as_slice(),
            com_frame.as_slice(),
            1e-12,
            &format!("{name} inertial frame"),
        );
        assert_eq!(inr.mass.value, *m, "{name} mass");
        let got = [inr.inertia.ixx, inr.inertia.iyy, inr.inertia.izz];
        assert_eq!(&got, inertia, "{name} inertia");
        assert_eq!(
            [inr.inertia.ixy, inr.inertia.ixz, inr.inertia.iyz],
            [0.0; 3]
        );
    }
}
