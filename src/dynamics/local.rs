//! The recursive Newton-Euler algorithm in the bodies' own frames, specialised per joint: the fast
//! evaluation of [`super::rnea::rnea`] for chains of at most [`MAX_LOCAL_MOTIONS`] motions.
//!
//! # What is computed
//! The same torques `tau = M(q) q'' + c(q, q') + g(q)` as the base-frame recursion of
//! [`super::rnea`], evaluated as Pinocchio evaluates its `rnea`: every twist, acceleration and
//! wrench of body `i` is expressed in body `i`'s frame (the joint frame, [`super::model`]), and the
//! frames are related by the joint placement `X_i = (R_i, p_i)`, body `i` in body `i-1`:
//!
//! ```text
//!   forward:   V_i = X_i^-1 V_{i-1} + S_i th'_i
//!              a_i = X_i^-1 a_{i-1} + S_i th''_i + V_i x (S_i th'_i)       (a_0 = (0, -g))
//!              F_i = G_i a_i + V_i x* (G_i V_i)
//!   backward:  tau_i = S_i . F_i,   F_{i-1} += X_i F_i
//! ```
//!
//! with `X^-1 (w, v) = (R^T w, R^T (v + w x p))` and `X (n, f) = (R n + p x R f, R f)`, twists
//! and wrenches angular first as in [`super::spatial`]. In its joint frame a joint's motion
//! subspace `S_i` is sparse: a revolute joint about a unit axis `e_k` of its frame has
//! `S = (+-e_k, 0)`, so `S th'`, `S . F` and the products with it cost a few multiplications. The
//! placement is the URDF origin (folded by [`crate::model::kernel::Kernel`]) times the joint's own
//! motion: no 6 x 6 matrix is ever formed, and the per-body state lives in stack arrays.
//!
//! # Accuracy
//! Equal to the base-frame recursion to rounding (about 1e-13 N m on the bundled arms); the tests
//! hold it to 1e-12 on the UR5, the Panda, the PUMA 560, the R-R-R and random-axis chains.

use super::model::Model;
use crate::kinematics::lanes::sin_cos;
use crate::model::kernel::{JointMotion, Kernel, OriginRotation};

/// The most motions the local recursion handles (stack storage); longer chains use the
/// base-frame one.
pub const MAX_LOCAL_MOTIONS: usize = 8;

type V3 = [f64; 3];

/// One motion of the local recursion: its fixed origin in the previous body's frame and its
/// joint's motion in its own frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct LocalJoint {
    /// The origin's rotation, columns.
    rotation: [V3; 3],
    /// `true` when the rotation is exactly the identity.
    identity: bool,
    /// The origin's translation (m).
    translation: V3,
    motion: JointMotion,
    coordinate: usize,
    multiplier: f64,
    offset: f64,
}

/// The chain's motions compiled for the local recursion.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct LocalChain {
    joints: Vec<LocalJoint>,
}

impl LocalChain {
    /// The local chain of `kernel`, or `None` when it has more than [`MAX_LOCAL_MOTIONS`]
    /// motions.
    pub fn new(kernel: &Kernel) -> Option<Self> {
        if kernel.joints.len() > MAX_LOCAL_MOTIONS {
            return None;
        }
        let joints = kernel
            .joints
            .iter()
            .map(|j| {
                let rotation = match j.rotation {
                    OriginRotation::Identity => IDENTITY,
                    OriginRotation::About { axis, cos, sin } => {
                        let mut r = IDENTITY;
                        turn(&mut r, axis, cos, sin);
                        r
                    }
                    OriginRotation::General(g) => g,
                };
                LocalJoint {
                    rotation,
                    identity: j.rotation == OriginRotation::Identity,
                    translation: j.translation,
                    motion: j.motion,
                    coordinate: j.coordinate,
                    multiplier: j.multiplier,
                    offset: j.offset,
                }
            })
            .collect();
        Some(Self { joints })
    }
}

const IDENTITY: [V3; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

#[inline(always)]
fn add(a: V3, b: V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

#[inline(always)]
fn scale(a: V3, s: f64) -> V3 {
    [a[0] * s, a[1] * s, a[2] * s]
}

#[inline(always)]
fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[inline(always)]
fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// `R x`, `r` the columns of `R`.
#[inline(always)]
fn rotate(r: &[V3; 3], x: V3) -> V3 {
    add(add(scale(r[0], x[0]), scale(r[1], x[1])), scale(r[2], x[2]))
}

/// `R^T x`.
#[inline(always)]
fn rotate_back(r: &[V3; 3], x: V3) -> V3 {
    [dot(r[0], x), dot(r[1], x), dot(r[2], x)]
}

/// `R <- R Rot_axis(c, s)`: the two columns other than `axis` turn.
#[inline(always)]
fn turn(r: &mut [V3; 3], axis: usize, c: f64, s: f64) {
    let (i, j) = match axis {
        0 => (1, 2),
        1 => (2, 0),
        _ => (0, 1),
    };
    let (ci, cj) = (r[i], r[j]);
    r[i] = add(scale(ci, c), scale(cj, s));
    r[j] = add(scale(cj, c), scale(ci, -s));
}

/// `R <- R Rot(a, theta)` (Rodrigues, `a` a unit axis).
#[inline(always)]
fn turn_about(r: &mut [V3; 3], a: V3, c: f64, s: f64) {
    let t = 1.0 - c;
    let [x, y, z] = a;
    let m = [
        [1.0 - t * (y * y + z * z), t * x * y + s * z, t * x * z - s * y],
        [t * x * y - s * z, 1.0 - t * (x * x + z * z), t * y * z + s * x],
        [t * x * z + s * y, t * y * z - s * x, 1.0 - t * (x * x + y * y)],
    ];
    *r = [rotate(r, m[0]), rotate(r, m[1]), rotate(r, m[2])];
}

/// A unit vector times `s`: `s e_axis`.
#[inline(always)]
fn unit(axis: usize, s: f64) -> V3 {
    let mut u = [0.0; 3];
    u[axis] = s;
    u
}

/// The inverse dynamics by the local recursion into `tau` (one entry per coordinate, zeroed
/// here): see the module documentation. `q`, `qd`, `qdd` one value per coordinate (rad, rad/s,
/// rad/s^2; m for prismatic joints), lengths not checked.
#[multiversion::multiversion(targets("x86_64+avx2+fma"))]
pub(crate) fn rnea_local(
    model: &Model,
    chain: &LocalChain,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    tau: &mut [f64],
) {
    const N: usize = MAX_LOCAL_MOTIONS;
    let mut rot = [IDENTITY; N];
    let mut pos = [[0.0; 3]; N];
    let mut force = [[[0.0; 3]; 2]; N];
    // Twist (w, v) and acceleration (dw, dv) of the previous body, its own frame.
    let (mut w, mut v) = ([0.0; 3], [0.0; 3]);
    let g = model.gravity();
    let (mut dw, mut dv) = ([0.0; 3], [-g.x, -g.y, -g.z]);
    let bodies = model.bodies();
    for (i, j) in chain.joints.iter().enumerate() {
        let (m, c) = (j.multiplier, j.coordinate);
        let (th, thd, thdd) = (m * q[c] + j.offset, m * qd[c], m * qdd[c]);
        // The placement X_i = (R, p): origin times the joint's motion.
        let mut r = j.rotation;
        let mut p = j.translation;
        match j.motion {
            JointMotion::RevoluteUnit { axis, sign } => {
                let (s, co) = sin_cos(th);
                turn(&mut r, axis, co, s * sign);
            }
            JointMotion::RevoluteGeneral { a } => {
                let (s, co) = sin_cos(th);
                turn_about(&mut r, a, co, s);
            }
            JointMotion::PrismaticUnit { axis, sign } => {
                let d = if j.identity {
                    unit(axis, sign)
                } else {
                    scale(r[axis], sign)
                };
                p = add(p, scale(d, th));
            }
            JointMotion::PrismaticGeneral { a } => p = add(p, scale(rotate(&r, a), th)),
        }
        // X^-1 of the previous body's twist and acceleration.
        let wi = rotate_back(&r, w);
        let vi = rotate_back(&r, add(v, cross(w, p)));
        let dwi = rotate_back(&r, dw);
        let dvi = rotate_back(&r, add(dv, cross(dw, p)));
        // Plus the joint's own motion S th', S th'' and V_i x S th'.
        (w, v, dw, dv) = match j.motion {
            JointMotion::RevoluteUnit { axis, sign } => {
                let (sd, sdd) = (sign * thd, sign * thdd);
                let mut w = wi;
                w[axis] += sd;
                let mut dw = dwi;
                dw[axis] += sdd;
                // V x (e sd, 0) = (w x e sd, v x e sd); w x e = w_i x e (e x e = 0).
                let e = unit(axis, sd);
                (w, vi, add(dw, cross(wi, e)), add(dvi, cross(vi, e)))
            }
            JointMotion::RevoluteGeneral { a } => {
                let e = scale(a, thd);
                let w = add(wi, e);
                let dw = add(add(dwi, scale(a, thdd)), cross(wi, e));
                (w, vi, dw, add(dvi, cross(vi, e)))
            }
            JointMotion::PrismaticUnit { axis, sign } => {
                let e = unit(axis, sign * thd);
                let mut v = vi;
                v[axis] += sign * thd;
                let mut dv = dvi;
                dv[axis] += sign * thdd;
                (wi, v, dwi, add(dv, cross(wi, e)))
            }
            JointMotion::PrismaticGeneral { a } => {
                let e = scale(a, thd);
                let dv = add(add(dvi, scale(a, thdd)), cross(wi, e));
                (wi, add(vi, e), dwi, dv)
            }
        };
        // F = G a + V x* (G V), G about the body frame's origin.
        let b = &bodies[i].inertia;
        let (mass, h, inertia) = (b.mass, b.first_moment, &b.inertia);
        let h = [h.x, h.y, h.z];
        let iw = |x: V3| {
            [
                inertia[(0, 0)] * x[0] + inertia[(0, 1)] * x[1] + inertia[(0, 2)] * x[2],
                inertia[(1, 0)] * x[0] + inertia[(1, 1)] * x[1] + inertia[(1, 2)] * x[2],
                inertia[(2, 0)] * x[0] + inertia[(2, 1)] * x[1] + inertia[(2, 2)] * x[2],
            ]
        };
        let (mn, mf) = (add(iw(w), cross(h, v)), add(scale(v, mass), cross(w, h)));
        let (an, af) = (add(iw(dw), cross(h, dv)), add(scale(dv, mass), cross(dw, h)));
        force[i] = [
            add(an, add(cross(w, mn), cross(v, mf))),
            add(af, cross(w, mf)),
        ];
        rot[i] = r;
        pos[i] = p;
    }
    tau.iter_mut().for_each(|t| *t = 0.0);
    let (mut n, mut f) = ([0.0; 3], [0.0; 3]);
    for (i, j) in chain.joints.iter().enumerate().rev() {
        // The wrench carried by joint i: body i's and everything beyond (F_i += X_{i+1} F_{i+1}).
        n = add(n, force[i][0]);
        f = add(f, force[i][1]);
        let t = match j.motion {
            JointMotion::RevoluteUnit { axis, sign } => sign * n[axis],
            JointMotion::RevoluteGeneral { a } => dot(a, n),
            JointMotion::PrismaticUnit { axis, sign } => sign * f[axis],
            JointMotion::PrismaticGeneral { a } => dot(a, f),
        };
        tau[j.coordinate] += j.multiplier * t;
        if i > 0 {
            let rf = rotate(&rot[i], f);
            n = add(rotate(&rot[i], n), cross(pos[i], rf));
            f = rf;
        }
    }
}
