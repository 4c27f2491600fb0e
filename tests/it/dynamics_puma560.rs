//! The PUMA 560's inertials (`robots/puma560.urdf`: Armstrong, Khatib and Burdick 1986 as in
//! Corke's Robotics Toolbox `mdl_puma560`, "params of 8/95") against an independent model built
//! from the toolbox's own standard-DH table, with its centres of mass `r` and inertias `I` in the
//! DH frames (not the URDF's link frames): the gravity torques `g(q)` and the mass matrix agree,
//! so the conversion of the data from DH frames to URDF frames is right. The toolbox's published
//! gravity loads (`p560.gravload`, P. Corke, *Robotics, Vision and Control*, section on gravity
//! loading) are matched at the poses `qz`, `qr`, `qs` and `qn` to their 4 printed decimals.

use crate::common;
use chainacc::dynamics::{self, Model, Workspace};
use chainacc::urdf::load_chain;
use common::fixtures::puma_urdf;
use nalgebra::{Matrix3, Matrix4, Vector3, Vector4};
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

/// `mdl_puma560`: d, a, alpha, m, r (DH frame i), I diagonal about the centre (DH frame i).
const D: [f64; 6] = [0.0, 0.0, 0.15005, 0.4318, 0.0, 0.0];
const A: [f64; 6] = [0.0, 0.4318, 0.0203, 0.0, 0.0, 0.0];
const ALPHA: [f64; 6] = [FRAC_PI_2, 0.0, -FRAC_PI_2, FRAC_PI_2, -FRAC_PI_2, 0.0];
const M: [f64; 6] = [0.0, 17.4, 4.8, 0.82, 0.34, 0.09];
const R: [[f64; 3]; 6] = [
    [0.0, 0.0, 0.0],
    [-0.3638, 0.006, 0.2275],
    [-0.0203, -0.0141, 0.070],
    [0.0, 0.019, 0.0],
    [0.0, 0.0, 0.0],
    [0.0, 0.0, 0.032],
];
const I: [[f64; 3]; 6] = [
    [0.0, 0.35, 0.0],
    [0.13, 0.524, 0.539],
    [0.066, 0.086, 0.0125],
    [1.8e-3, 1.3e-3, 1.8e-3],
    [0.3e-3, 0.4e-3, 0.3e-3],
    [0.15e-3, 0.15e-3, 0.04e-3],
];

/// Standard DH: `A_i = Rz(theta) Tz(d) Tx(a) Rx(alpha)`.
fn dh(i: usize, theta: f64) -> Matrix4<f64> {
    let (st, ct) = theta.sin_cos();
    let (sa, ca) = ALPHA[i].sin_cos();
    Matrix4::new(
        ct,
        -st * ca,
        st * sa,
        A[i] * ct,
        st,
        ct * ca,
        -ct * sa,
        A[i] * st,
        0.0,
        sa,
        ca,
        D[i],
        0.0,
        0.0,
        0.0,
        1.0,
    )
}

/// The DH frames 1..6 at `q`.
fn frames(q: &[f64]) -> Vec<Matrix4<f64>> {
    let mut t = Matrix4::identity();
    (0..6)
        .map(|i| {
            t *= dh(i, q[i]);
            t
        })
        .collect()
}

/// The potential energy of the DH model, gravity 9.81 m/s^2 along -z (J).
fn potential(q: &[f64]) -> f64 {
    frames(q)
        .iter()
        .zip(M.iter().zip(&R))
        .map(|(t, (m, r))| m * 9.81 * (t * Vector4::new(r[0], r[1], r[2], 1.0)).z)
        .sum()
}

/// `g = dU/dq` of the DH model, by central differences.
fn dh_gravity(q: &[f64]) -> Vec<f64> {
    let h = 1e-6;
    (0..6)
        .map(|j| {
            let (mut a, mut b) = (q.to_vec(), q.to_vec());
            a[j] += h;
            b[j] -= h;
            (potential(&a) - potential(&b)) / (2.0 * h)
        })
        .collect()
}

/// The DH model's kinetic energy at `(q, qd)`, by differentiating the centres of mass and the
/// frames' rotations numerically: `sum m |c'|^2 / 2 + w^T R I R^T w / 2`.
fn dh_kinetic(q: &[f64], qd: &[f64]) -> f64 {
    let h = 1e-6;
    let at = |s: f64| -> Vec<f64> { q.iter().zip(qd).map(|(a, b)| a + s * h * b).collect() };
    let (fp, fm, f0) = (frames(&at(1.0)), frames(&at(-1.0)), frames(q));
    let mut e = 0.0;
    for i in 0..6 {
        let r = Vector4::new(R[i][0], R[i][1], R[i][2], 1.0);
        let v = ((fp[i] - fm[i]) * r / (2.0 * h)).xyz();
        let rot = |t: &Matrix4<f64>| t.fixed_view::<3, 3>(0, 0).into_owned();
        let rdot = (rot(&fp[i]) - rot(&fm[i])) / (2.0 * h);
        let w_skew = rdot * rot(&f0[i]).transpose();
        let w = Vector3::new(w_skew[(2, 1)], w_skew[(0, 2)], w_skew[(1, 0)]);
        let inertia =
            rot(&f0[i]) * Matrix3::from_diagonal(&Vector3::from(I[i])) * rot(&f0[i]).transpose();
        e += 0.5 * M[i] * v.norm_squared() + 0.5 * w.dot(&(inertia * w));
    }
    e
}

fn puma() -> (Model, Workspace) {
    let chain = load_chain(puma_urdf(), &Default::default()).unwrap();
    let model = Model::new(&chain).unwrap();
    let ws = Workspace::new(&model);
    (model, ws)
}

const QZ: [f64; 6] = [0.0; 6];
const QR: [f64; 6] = [0.0, FRAC_PI_2, -FRAC_PI_2, 0.0, 0.0, 0.0];
const QS: [f64; 6] = [0.0, 0.0, -FRAC_PI_2, 0.0, 0.0, 0.0];
const QN: [f64; 6] = [0.0, FRAC_PI_4, PI, 0.0, FRAC_PI_4, 0.0];

#[test]
fn gravity_matches_the_toolbox_dh_model() {
    let (model, mut ws) = puma();
    let mut states = vec![QZ.to_vec(), QR.to_vec(), QS.to_vec(), QN.to_vec()];
    states.push(vec![0.3, -0.6, 1.1, 0.7, -0.9, 2.0]);
    states.push(vec![-2.0, 2.5, -3.0, 1.5, 1.2, -0.4]);
    for q in states {
        let ours = dynamics::gravity_torque(&model, &mut ws, &q).to_vec();
        let theirs = dh_gravity(&q);
        for j in 0..6 {
            assert!(
                (ours[j] - theirs[j]).abs() < 1e-7,
                "q {q:?}: g[{j}] {} vs DH {}",
                ours[j],
                theirs[j]
            );
        }
    }
}

#[test]
fn mass_matrix_matches_the_toolbox_dh_model() {
    // q'^T M q' / 2 is the DH model's kinetic energy for every q'.
    let (model, mut ws) = puma();
    for (q, qd) in [
        (QN, [0.3, -0.5, 0.8, 1.2, -0.7, 0.4]),
        (
            [0.3, -0.6, 1.1, 0.7, -0.9, 2.0],
            [1.0, 0.2, -0.3, 0.5, 0.9, -1.1],
        ),
    ] {
        let m = dynamics::mass_matrix(&model, &mut ws, &q).clone();
        let v = nalgebra::DVector::from_column_slice(&qd);
        let ours = 0.5 * v.dot(&(&m * &v));
        let theirs = dh_kinetic(&q, &qd);
        assert!((ours - theirs).abs() < 1e-8, "{q:?}: {ours} vs {theirs}");
    }
}

#[test]
fn gravity_loads_are_the_published_ones() {
    // p560.gravload(...) as printed by the toolbox (N m, 4 decimals).
    let published: [(&str, [f64; 6], [f64; 6]); 4] = [
        ("qz", QZ, [0.0, 37.4837, 0.2489, 0.0, 0.0, 0.0]),
        ("qr", QR, [0.0, -0.7752, 0.2489, 0.0, 0.0, 0.0]),
        ("qs", QS, [0.0, 46.0069, 8.7722, 0.0, 0.0283, 0.0]),
        ("qn", QN, [0.0, 31.6399, 6.0351, 0.0, 0.0283, 0.0]),
    ];
    let (model, mut ws) = puma();
    for (name, q, expected) in published {
        let g = dynamics::gravity_torque(&model, &mut ws, &q).to_vec();
        eprintln!("gravload({name}) = {g:.4?}");
        for j in 0..6 {
            assert!(
                (g[j] - expected[j]).abs() < 5e-5,
                "{name}: g[{j}] = {} vs {}",
                g[j],
                expected[j]
            );
        }
    }
}
