//! The recursive Newton-Euler algorithm in the bodies' own frames, specialised per joint: the
//! one evaluation of the inverse dynamics behind [`super::rnea`], [`super::gravity_torque`] and
//! [`super::velocity_torque`], for every chain and every geometry.
//!
//! # What is computed
//! The torques `tau = M(q) q'' + c(q, q') + g(q)` (Modern Robotics section 8.3, Featherstone's
//! RNEA), evaluated as Pinocchio evaluates its `rnea`: every twist, acceleration and wrench of
//! body `i` is expressed in body `i`'s frame (the joint frame, [`super::model`]), and the frames
//! are related by the joint placement `X_i = (R_i, p_i)`, body `i` in body `i-1`:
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
//! `S = (+-e_k, 0)`, so `S th'`, `S . F` and the products with it cost a few multiplications.
//!
//! # The placements
//! In product-of-exponentials form `T_i(q) = exp([S_1] th_1) ... exp([S_i] th_i) M_i =
//! T_{i-1}(q) O_i exp([B_i] th_i)` with the fixed origin `O_i = M_{i-1}^-1 M_i` and the body-frame
//! screw `B_i = Ad_{M_i^-1} S_i`. For a model built from a chain with a
//! [`crate::model::kernel::Kernel`] the origin is the folded URDF origin and `B_i` the URDF axis,
//! their structure detected exactly ([`LocalChain::from_kernel`]); for any other model (a long
//! chain, a geometry changed by geometric errors, [`super::Model::with_geometry`]) both come from
//! the screws and homes ([`LocalChain::from_screws`]), and a revolute `B_i` may then have a
//! linear part (its axis off the frame origin): `exp([B] th) = (Rot(a, th), (1 - Rot(a, th))
//! (a x v) + a (a . v) th)`. No 6 x 6 matrix is ever formed.
//!
//! # Accuracy
//! Equal to the base-frame recursion of the tests (`tests/it/common/rnea.rs`) to rounding (about
//! 1e-13 N m on the bundled arms); `tests/it/dynamics_local.rs` holds it to 1e-12 on the UR5, the
//! Panda, the PUMA 560, the R-R-R, random-axis chains, long chains and changed geometries, and
//! the Pinocchio references to theirs.

use super::spatial::SpatialInertia;
use crate::kinematics::lanes::sin_cos;
use crate::model::kernel::{JointMotion, Kernel, OriginRotation};
use crate::model::screw::{Pose, Screw};
use nalgebra::Vector3;

type V3 = [f64; 3];

/// How a joint moves in its own frame: [`JointMotion`], and a revolute screw whose axis misses
/// the frame origin (a changed geometry).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Motion {
    /// As in [`JointMotion`].
    RevoluteUnit { axis: usize, sign: f64 },
    /// As in [`JointMotion`].
    RevoluteGeneral { a: V3 },
    /// Rotation about the unit axis `a` with the body-frame screw `(a, v)`.
    RevoluteScrew { a: V3, v: V3 },
    /// As in [`JointMotion`].
    PrismaticUnit { axis: usize, sign: f64 },
    /// As in [`JointMotion`].
    PrismaticGeneral { a: V3 },
}

impl From<JointMotion> for Motion {
    fn from(m: JointMotion) -> Self {
        match m {
            JointMotion::RevoluteUnit { axis, sign } => Motion::RevoluteUnit { axis, sign },
            JointMotion::RevoluteGeneral { a } => Motion::RevoluteGeneral { a },
            JointMotion::PrismaticUnit { axis, sign } => Motion::PrismaticUnit { axis, sign },
            JointMotion::PrismaticGeneral { a } => Motion::PrismaticGeneral { a },
        }
    }
}

/// One motion of the local recursion: its fixed origin in the previous body's frame and its
/// joint's motion in its own frame.
#[derive(Debug, Clone, Copy, PartialEq)]
struct LocalJoint {
    /// The origin's rotation, columns.
    rotation: [V3; 3],
    /// `true` when the rotation is exactly the identity.
    identity: bool,
    /// The origin's translation (m).
    translation: V3,
    motion: Motion,
    coordinate: usize,
    multiplier: f64,
    offset: f64,
}

/// The chain's motions compiled for the local recursion, with the bodies' spatial inertias
/// (about their frames' origins, body axes).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct LocalChain {
    joints: Vec<LocalJoint>,
    inertias: Vec<SpatialInertia>,
}

/// The columns of an origin rotation.
fn columns(r: OriginRotation) -> [V3; 3] {
    match r {
        OriginRotation::Identity => IDENTITY,
        OriginRotation::About { axis, cos, sin } => {
            let mut m = IDENTITY;
            turn(&mut m, axis, cos, sin);
            m
        }
        OriginRotation::General(g) => g,
    }
}

impl LocalChain {
    /// The local chain of `kernel` (the placements as the URDF gives them) with the body
    /// inertias `inertias` (one per motion).
    pub(crate) fn from_kernel(kernel: &Kernel, inertias: Vec<SpatialInertia>) -> Self {
        let joints = kernel
            .joints
            .iter()
            .map(|j| LocalJoint {
                rotation: columns(j.rotation),
                identity: j.rotation == OriginRotation::Identity,
                translation: j.translation,
                motion: j.motion.into(),
                coordinate: j.coordinate,
                multiplier: j.multiplier,
                offset: j.offset,
            })
            .collect();
        Self { joints, inertias }
    }

    /// The local chain of the space-frame screws `screws` and the body frames at home `homes`
    /// (one per motion): origins `O_i = M_{i-1}^-1 M_i`, body screws `B_i = Ad_{M_i^-1} S_i`
    /// (see the module documentation); `drives[i]` = (coordinate, multiplier, offset).
    pub(crate) fn from_screws(
        screws: &[Screw],
        homes: &[Pose],
        drives: impl Iterator<Item = (usize, f64, f64)>,
        inertias: Vec<SpatialInertia>,
    ) -> Self {
        let mut previous = Pose::identity();
        let v3 = |x: &Vector3<f64>| [x.x, x.y, x.z];
        let joints = screws
            .iter()
            .zip(homes)
            .zip(drives)
            .map(|((s, m), (coordinate, multiplier, offset))| {
                let origin = previous.inverse() * m;
                previous = *m;
                let b = s.transformed(&m.inverse());
                let motion = if b.w.norm_squared() == 0.0 {
                    Motion::PrismaticGeneral { a: v3(&b.v) }
                } else {
                    Motion::RevoluteScrew {
                        a: v3(&b.w),
                        v: v3(&b.v),
                    }
                };
                let rotation = OriginRotation::of(origin.rotation.matrix());
                LocalJoint {
                    rotation: columns(rotation),
                    identity: rotation == OriginRotation::Identity,
                    translation: v3(&origin.translation.vector),
                    motion,
                    coordinate,
                    multiplier,
                    offset,
                }
            })
            .collect();
        Self { joints, inertias }
    }

    /// The same chain with the body inertias `inertias` (one per motion).
    pub(crate) fn with_inertias(&self, inertias: Vec<SpatialInertia>) -> Self {
        Self {
            joints: self.joints.clone(),
            inertias,
        }
    }
}

/// The per-motion buffers of the recursion, sized once per model (in the dynamics
/// [`super::Workspace`]).
#[derive(Debug, Clone)]
pub(crate) struct LocalScratch {
    /// `(th, sin th, cos th, th', th'')` of every motion.
    values: Vec<(f64, f64, f64, f64, f64)>,
    /// The placements' rotations.
    rotations: Vec<Rotation>,
    /// The placements' translations (m).
    positions: Vec<V3>,
    /// The net wrench on every body, its frame.
    forces: Vec<[V3; 2]>,
}

impl LocalScratch {
    /// Buffers for `motions` motions.
    pub(crate) fn new(motions: usize) -> Self {
        Self {
            values: vec![(0.0, 0.0, 1.0, 0.0, 0.0); motions],
            rotations: vec![Rotation::Matrix(IDENTITY); motions],
            positions: vec![[0.0; 3]; motions],
            forces: vec![[[0.0; 3]; 2]; motions],
        }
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
/// here): see the module documentation. `gravity` the gravity vector (m/s^2, base frame; zero
/// for the velocity terms alone), `q`, `qd`, `qdd` one value per coordinate (rad, rad/s,
/// rad/s^2; m for prismatic joints), lengths not checked; `scratch` sized for the chain.
#[multiversion::multiversion(targets("x86_64+avx2+fma"))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn rnea_local(
    chain: &LocalChain,
    gravity: Vector3<f64>,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    tau: &mut [f64],
    scratch: &mut LocalScratch,
) {
    let n = chain.joints.len();
    let joints = &chain.joints[..n];
    let inertias = &chain.inertias[..n];
    let values = &mut scratch.values[..n];
    let rot = &mut scratch.rotations[..n];
    let pos = &mut scratch.positions[..n];
    let force = &mut scratch.forces[..n];
    // The joint values and their sines first: independent of the recursion, they run in
    // parallel instead of lengthening its chain of products.
    for (x, j) in values.iter_mut().zip(joints) {
        let (m, c) = (j.multiplier, j.coordinate);
        let th = m * q[c] + j.offset;
        let (s, co) = match j.motion {
            Motion::PrismaticUnit { .. } | Motion::PrismaticGeneral { .. } => (0.0, 1.0),
            _ => sin_cos(th),
        };
        *x = (th, s, co, m * qd[c], m * qdd[c]);
    }
    // Twist (w, v) and acceleration (dw, dv) of the previous body, its own frame.
    let (mut w, mut v) = ([0.0; 3], [0.0; 3]);
    let (mut dw, mut dv) = ([0.0; 3], [-gravity.x, -gravity.y, -gravity.z]);
    for (i, j) in joints.iter().enumerate() {
        let (th, s, co, thd, thdd) = values[i];
        // The placement X_i = (R, p): origin times the joint's motion.
        let mut p = j.translation;
        let r = match j.motion {
            Motion::RevoluteUnit { axis, sign } if j.identity => Rotation::Turn {
                axis,
                c: co,
                s: s * sign,
            },
            Motion::RevoluteUnit { axis, sign } => {
                let mut r = j.rotation;
                turn(&mut r, axis, co, s * sign);
                Rotation::Matrix(r)
            }
            Motion::RevoluteGeneral { a } => {
                let mut r = j.rotation;
                turn_about(&mut r, a, co, s);
                Rotation::Matrix(r)
            }
            Motion::RevoluteScrew { a, v } => {
                // exp([B] th) moves the origin by (1 - Rot) u + a (a . v) th, u = a x v
                // (Rot u = u cos + (a x u) sin, as a . u = 0).
                let u = cross(a, v);
                let moved = add(
                    add(scale(u, 1.0 - co), scale(cross(a, u), -s)),
                    scale(a, dot(a, v) * th),
                );
                p = add(p, rotate(&j.rotation, moved));
                let mut r = j.rotation;
                turn_about(&mut r, a, co, s);
                Rotation::Matrix(r)
            }
            Motion::PrismaticUnit { axis, sign } => {
                p = add(p, scale(j.rotation[axis], sign * th));
                Rotation::Matrix(j.rotation)
            }
            Motion::PrismaticGeneral { a } => {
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
            Motion::RevoluteUnit { axis, sign } => {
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
            Motion::RevoluteGeneral { a } => {
                let e = scale(a, thd);
                let w = add(wi, e);
                let dw = add(add(dwi, scale(a, thdd)), cross(wi, e));
                (w, vi, dw, add(dvi, cross(vi, e)))
            }
            Motion::RevoluteScrew { a, v } => {
                // V x (S th') = (w x a th', w x v th' + v_i x a th').
                let (e, f) = (scale(a, thd), scale(v, thd));
                let w = add(wi, e);
                let dw = add(add(dwi, scale(a, thdd)), cross(wi, e));
                let dv = add(add(dvi, scale(v, thdd)), add(cross(wi, f), cross(vi, e)));
                (w, add(vi, f), dw, dv)
            }
            Motion::PrismaticUnit { axis, sign } => {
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
            Motion::PrismaticGeneral { a } => {
                let e = scale(a, thd);
                let dv = add(add(dvi, scale(a, thdd)), cross(wi, e));
                (wi, add(vi, e), dwi, dv)
            }
        };
        force[i] = body_force(&inertias[i], w, v, dw, dv);
        rot[i] = r;
        pos[i] = p;
    }
    tau.iter_mut().for_each(|t| *t = 0.0);
    let (mut n, mut f) = ([0.0; 3], [0.0; 3]);
    for (i, j) in joints.iter().enumerate().rev() {
        // The wrench carried by joint i: body i's and everything beyond (F_i += X_{i+1} F_{i+1}).
        n = add(n, force[i][0]);
        f = add(f, force[i][1]);
        let t = match j.motion {
            Motion::RevoluteUnit { axis, sign } => sign * entry(n, axis),
            Motion::RevoluteGeneral { a } => dot(a, n),
            Motion::RevoluteScrew { a, v } => dot(a, n) + dot(v, f),
            Motion::PrismaticUnit { axis, sign } => sign * entry(f, axis),
            Motion::PrismaticGeneral { a } => dot(a, f),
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
fn body_force(b: &SpatialInertia, w: V3, v: V3, dw: V3, dv: V3) -> [V3; 2] {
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
