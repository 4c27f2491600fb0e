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
        [
            1.0 - t * (y * y + z * z),
            t * x * y + s * z,
            t * x * z - s * y,
        ],
        [
            t * x * y - s * z,
            1.0 - t * (x * x + z * z),
            t * y * z + s * x,
        ],
        [
            t * x * z + s * y,
            t * y * z - s * x,
            1.0 - t * (x * x + y * y),
        ],
    ];
    *r = [rotate(r, m[0]), rotate(r, m[1]), rotate(r, m[2])];
}

/// A joint placement's rotation: a turn about a unit axis (an origin without rotation and a
/// revolute joint about a unit axis: `R^T x` costs four products) or a matrix.
#[derive(Debug, Clone, Copy)]
enum Rotation {
    /// `Rot_axis` with cosine `c` and sine `s`.
    Turn { axis: usize, c: f64, s: f64 },
    /// The columns of `R`.
    Matrix([V3; 3]),
}

/// The two axes that turn about `axis`, in the order of [`turn`].
#[inline(always)]
fn others(axis: usize) -> (usize, usize) {
    match axis {
        0 => (1, 2),
        1 => (2, 0),
        _ => (0, 1),
    }
}

impl Rotation {
    /// `R x`.
    #[inline(always)]
    fn apply(&self, x: V3) -> V3 {
        match *self {
            Rotation::Turn { axis, c, s } => {
                let each = |k: usize| {
                    let (i, j) = others(k);
                    let mut y = x;
                    y[i] = c * x[i] - s * x[j];
                    y[j] = s * x[i] + c * x[j];
                    y
                };
                match axis {
                    0 => each(0),
                    1 => each(1),
                    _ => each(2),
                }
            }
            Rotation::Matrix(r) => rotate(&r, x),
        }
    }

    /// `R^T x`.
    #[inline(always)]
    fn apply_back(&self, x: V3) -> V3 {
        match *self {
            Rotation::Turn { axis, c, s } => {
                let each = |k: usize| {
                    let (i, j) = others(k);
                    let mut y = x;
                    y[i] = c * x[i] + s * x[j];
                    y[j] = c * x[j] - s * x[i];
                    y
                };
                match axis {
                    0 => each(0),
                    1 => each(1),
                    _ => each(2),
                }
            }
            Rotation::Matrix(r) => rotate_back(&r, x),
        }
    }
}

/// `x + s e_axis`, the axis a constant at each call site.
#[inline(always)]
fn add_unit(x: V3, axis: usize, s: f64) -> V3 {
    let mut y = x;
    match axis {
        0 => y[0] += s,
        1 => y[1] += s,
        _ => y[2] += s,
    }
    y
}

/// `x x (s e_axis)`.
#[inline(always)]
fn cross_unit(x: V3, axis: usize, s: f64) -> V3 {
    match axis {
        0 => [0.0, x[2] * s, -x[1] * s],
        1 => [-x[2] * s, 0.0, x[0] * s],
        _ => [x[1] * s, -x[0] * s, 0.0],
    }
}

/// `x[axis]`.
#[inline(always)]
fn entry(x: V3, axis: usize) -> f64 {
    match axis {
        0 => x[0],
        1 => x[1],
        _ => x[2],
    }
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
    // The joint values and their sines first: independent of the recursion, they run in
    // parallel instead of lengthening its chain of products.
    let mut values = [(0.0, 0.0, 1.0, 0.0, 0.0); N];
    for (x, j) in values.iter_mut().zip(&chain.joints) {
        let (m, c) = (j.multiplier, j.coordinate);
        let th = m * q[c] + j.offset;
        let (s, co) = match j.motion {
            JointMotion::RevoluteUnit { .. } | JointMotion::RevoluteGeneral { .. } => sin_cos(th),
            _ => (0.0, 1.0),
        };
        *x = (th, s, co, m * qd[c], m * qdd[c]);
    }
    let mut rot = [Rotation::Matrix(IDENTITY); N];
    let mut pos = [[0.0; 3]; N];
    let mut force = [[[0.0; 3]; 2]; N];
    // Twist (w, v) and acceleration (dw, dv) of the previous body, its own frame.
    let (mut w, mut v) = ([0.0; 3], [0.0; 3]);
    let g = model.gravity();
    let (mut dw, mut dv) = ([0.0; 3], [-g.x, -g.y, -g.z]);
    let bodies = model.bodies();
    for (i, j) in chain.joints.iter().enumerate() {
        let (th, s, co, thd, thdd) = values[i];
        // The placement X_i = (R, p): origin times the joint's motion.
        let mut p = j.translation;
        let r = match j.motion {
            JointMotion::RevoluteUnit { axis, sign } if j.identity => Rotation::Turn {
                axis,
                c: co,
                s: s * sign,
            },
            JointMotion::RevoluteUnit { axis, sign } => {
                let mut r = j.rotation;
                turn(&mut r, axis, co, s * sign);
                Rotation::Matrix(r)
            }
            JointMotion::RevoluteGeneral { a } => {
                let mut r = j.rotation;
                turn_about(&mut r, a, co, s);
                Rotation::Matrix(r)
            }
            JointMotion::PrismaticUnit { axis, sign } => {
                p = add(p, scale(j.rotation[axis], sign * th));
                Rotation::Matrix(j.rotation)
            }
            JointMotion::PrismaticGeneral { a } => {
                p = add(p, scale(rotate(&j.rotation, a), th));
                Rotation::Matrix(j.rotation)
            }
        };
        // X^-1 of the previous body's twist and acceleration.
        let wi = r.apply_back(w);
        let vi = r.apply_back(add(v, cross(w, p)));
        let dwi = r.apply_back(dw);
        let dvi = r.apply_back(add(dv, cross(dw, p)));
        // Plus the joint's own motion S th', S th'' and V_i x S th'.
        (w, v, dw, dv) = match j.motion {
            JointMotion::RevoluteUnit { axis, sign } => {
                let (sd, sdd) = (sign * thd, sign * thdd);
                // V x (e sd, 0) = (w x e sd, v x e sd); w x e = w_i x e (e x e = 0).
                let own = |k: usize| {
                    (
                        add_unit(wi, k, sd),
                        vi,
                        add(add_unit(dwi, k, sdd), cross_unit(wi, k, sd)),
                        add(dvi, cross_unit(vi, k, sd)),
                    )
                };
                match axis {
                    0 => own(0),
                    1 => own(1),
                    _ => own(2),
                }
            }
            JointMotion::RevoluteGeneral { a } => {
                let e = scale(a, thd);
                let w = add(wi, e);
                let dw = add(add(dwi, scale(a, thdd)), cross(wi, e));
                (w, vi, dw, add(dvi, cross(vi, e)))
            }
            JointMotion::PrismaticUnit { axis, sign } => {
                let (sd, sdd) = (sign * thd, sign * thdd);
                let own = |k: usize| {
                    (
                        wi,
                        add_unit(vi, k, sd),
                        dwi,
                        add(add_unit(dvi, k, sdd), cross_unit(wi, k, sd)),
                    )
                };
                match axis {
                    0 => own(0),
                    1 => own(1),
                    _ => own(2),
                }
            }
            JointMotion::PrismaticGeneral { a } => {
                let e = scale(a, thd);
                let dv = add(add(dvi, scale(a, thdd)), cross(wi, e));
                (wi, add(vi, e), dwi, dv)
            }
        };
        force[i] = body_force(&bodies[i].inertia, w, v, dw, dv);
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
            JointMotion::RevoluteUnit { axis, sign } => sign * entry(n, axis),
            JointMotion::RevoluteGeneral { a } => dot(a, n),
            JointMotion::PrismaticUnit { axis, sign } => sign * entry(f, axis),
            JointMotion::PrismaticGeneral { a } => dot(a, f),
        };
        tau[j.coordinate] += j.multiplier * t;
        if i > 0 {
            let rf = rot[i].apply(f);
            n = add(rot[i].apply(n), cross(pos[i], rf));
            f = rf;
        }
    }
}

/// The net wrench `F = G a + V x* (G V)` on a body of spatial inertia `b` (about its frame's
/// origin) with the twist `(w, v)` and the acceleration `(dw, dv)`, its frame.
#[inline(always)]
fn body_force(b: &super::spatial::SpatialInertia, w: V3, v: V3, dw: V3, dv: V3) -> [V3; 2] {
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
    let (an, af) = (
        add(iw(dw), cross(h, dv)),
        add(scale(dv, mass), cross(dw, h)),
    );
    [
        add(an, add(cross(w, mn), cross(v, mf))),
        add(af, cross(w, mf)),
    ]
}
