//! The fused kernels: the tool pose and every Jacobian column in one pass over the joints, from
//! the chain's [`Kernel`] (joints specialised at load time), into fixed-size storage.
//!
//! # What is computed
//! The same functions as [`crate::kinematics::fk::tool_pose`] and
//! [`crate::kinematics::jacobian::Workspace::update`], the product of exponentials, evaluated as
//! its equal chain of URDF frames: with `(R_i, p_i)` the pose of joint `i`'s frame (base frame, at
//! the current `q`) and `a_i` its unit axis in that frame, the space-Jacobian column of a revolute
//! joint is `(w_i, v_i) = (R_i a_i, p_i x w_i)` (Modern Robotics' `Ad_{T_1..T_{i-1}} S_i`, angular
//! first), of a prismatic one `(0, R_i a_i)`; the tool-point column is `v_i + w_i x p`. A mimic
//! coordinate's column is the sum of `m` times its motions' columns. Units m and rad, base frame.
//!
//! # Accuracy
//! Equal to the general kernel to about 1e-15 relative (rounding only: the products are taken in
//! another order, and [`crate::kinematics::lanes::sin_cos`] replaces the standard library's); the
//! tests hold them to 1e-14 on every bundled robot, random chains and mimic chains. Huge revolute
//! values lose nothing (the reduction modulo `pi / 2` is exact up to 1.6e6 rad).
//!
//! # Performance
//! One sine and cosine per revolute joint; an origin without rotation costs nothing, one about a
//! unit axis 12 products, any other 27; the joint's own turn 12. No heap allocation. Every
//! function is generic over [`Real`], so [`crate::batch`] runs the very same operations on lane
//! groups of 4 or 8 configurations.

use crate::kinematics::lanes::Real;
use crate::model::kernel::{JointMotion, Kernel, MAX_COORDINATES, OriginRotation};
use crate::model::screw::{Pose, Screw};
use nalgebra::{Matrix3, Rotation3, Translation3, Vector3, Vector6};

/// A frame: the columns of its rotation and its origin (base frame).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Frame<T> {
    /// `r[k]` is column `k` of the rotation matrix.
    pub r: [[T; 3]; 3],
    /// The origin (m).
    pub p: [T; 3],
}

/// Space-Jacobian columns per coordinate, angular part `w` and linear part `v` (fixed storage).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Columns<T> {
    pub w: [[T; 3]; MAX_COORDINATES],
    pub v: [[T; 3]; MAX_COORDINATES],
}

impl<T: Real> Columns<T> {
    #[inline(always)]
    pub(crate) fn zero() -> Self {
        let z = [T::splat(0.0); 3];
        Self {
            w: [z; MAX_COORDINATES],
            v: [z; MAX_COORDINATES],
        }
    }
}

#[inline(always)]
fn add3<T: Real>(a: [T; 3], b: [T; 3]) -> [T; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

#[inline(always)]
fn scale3<T: Real>(a: [T; 3], s: T) -> [T; 3] {
    [a[0] * s, a[1] * s, a[2] * s]
}

#[inline(always)]
pub(crate) fn cross<T: Real>(a: [T; 3], b: [T; 3]) -> [T; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// `R x` for the rotation with columns `r`.
#[inline(always)]
fn rotate<T: Real>(r: &[[T; 3]; 3], x: [f64; 3]) -> [T; 3] {
    let (a, b, c) = (T::splat(x[0]), T::splat(x[1]), T::splat(x[2]));
    add3(add3(scale3(r[0], a), scale3(r[1], b)), scale3(r[2], c))
}

/// `R * Rot_axis`, `Rot_axis` the rotation about unit axis `axis` with cosine `c` and sine `s`:
/// the two other columns turn, `axis`'s stays.
#[inline(always)]
fn turn<T: Real>(r: &mut [[T; 3]; 3], axis: usize, c: T, s: T) {
    let (i, j) = match axis {
        0 => (1, 2),
        1 => (2, 0),
        _ => (0, 1),
    };
    let (ci, cj) = (r[i], r[j]);
    r[i] = add3(scale3(ci, c), scale3(cj, s));
    r[j] = add3(scale3(cj, c), scale3(ci, -s));
}

/// `R * G` for a general rotation `g` (columns).
#[inline(always)]
fn times<T: Real>(r: &[[T; 3]; 3], g: &[[f64; 3]; 3]) -> [[T; 3]; 3] {
    [rotate(r, g[0]), rotate(r, g[1]), rotate(r, g[2])]
}

/// The frame moved by a fixed transform (rotation `rot`, translation `xyz` in the frame).
#[inline(always)]
fn apply_origin<T: Real>(f: &mut Frame<T>, rot: &OriginRotation, xyz: [f64; 3]) {
    // URDF origins are mostly along one axis: skip the exact zeros (`R 0` adds nothing).
    for (k, &x) in xyz.iter().enumerate() {
        if x != 0.0 {
            f.p = add3(f.p, scale3(f.r[k], T::splat(x)));
        }
    }
    match rot {
        OriginRotation::Identity => {}
        OriginRotation::About { axis, cos, sin } => {
            // Constant axis per call site: the match is resolved once per joint.
            match axis {
                0 => turn(&mut f.r, 0, T::splat(*cos), T::splat(*sin)),
                1 => turn(&mut f.r, 1, T::splat(*cos), T::splat(*sin)),
                _ => turn(&mut f.r, 2, T::splat(*cos), T::splat(*sin)),
            }
        }
        OriginRotation::General(g) => f.r = times(&f.r, g),
    }
}

/// Rodrigues' rotation about the unit axis `a` by the angle with sine `s` and cosine `c`, as
/// columns: `I + s [a] + (1 - c) [a]^2`.
#[inline(always)]
fn rodrigues<T: Real>(r: &[[T; 3]; 3], a: [f64; 3], s: T, c: T) -> [[T; 3]; 3] {
    let one = T::splat(1.0);
    let t = one - c;
    let (x, y, z) = (T::splat(a[0]), T::splat(a[1]), T::splat(a[2]));
    let m = [
        [
            one - t * (y * y + z * z),
            t * x * y + s * z,
            t * x * z - s * y,
        ],
        [
            t * x * y - s * z,
            one - t * (x * x + z * z),
            t * y * z + s * x,
        ],
        [
            t * x * z + s * y,
            t * y * z - s * x,
            one - t * (x * x + y * y),
        ],
    ];
    let col = |k: usize| {
        add3(
            add3(scale3(r[0], m[k][0]), scale3(r[1], m[k][1])),
            scale3(r[2], m[k][2]),
        )
    };
    [col(0), col(1), col(2)]
}

/// Motions whose values and sines are computed ahead of the frames (longer chains compute the
/// rest in the loop).
const PRECOMPUTED: usize = MAX_COORDINATES;

/// The joint's value `theta = m q + o` (`q` itself without mimic).
#[inline(always)]
fn joint_value<T: Real>(j: &crate::model::kernel::JointKernel, q: &[T]) -> T {
    if j.own {
        q[j.coordinate]
    } else {
        q[j.coordinate] * T::splat(j.multiplier) + T::splat(j.offset)
    }
}

/// The tool frame at `q` (one value per coordinate), and with `cols` the space-Jacobian columns
/// into it (their first `kernel.dof` entries).
#[inline(always)]
pub(crate) fn evaluate<T: Real>(
    kernel: &Kernel,
    q: &[T],
    mut cols: Option<&mut Columns<T>>,
) -> Frame<T> {
    let (zero, one) = (T::splat(0.0), T::splat(1.0));
    let mut f = Frame {
        r: [[one, zero, zero], [zero, one, zero], [zero, zero, one]],
        p: [zero; 3],
    };
    if kernel.mimic
        && let Some(cols) = cols.as_deref_mut()
    {
        *cols = Columns::zero();
    }
    // The joint values and their sines and cosines first: they do not depend on the frames, so
    // they run in parallel instead of lengthening the chain of frame products.
    let mut values = [(zero, zero, zero); PRECOMPUTED];
    for (v, j) in values.iter_mut().zip(&kernel.joints) {
        let theta = joint_value(j, q);
        let (s, c) = match j.motion {
            JointMotion::RevoluteUnit { .. } | JointMotion::RevoluteGeneral { .. } => {
                theta.sin_cos()
            }
            _ => (zero, one),
        };
        *v = (theta, s, c);
    }
    for (index, j) in kernel.joints.iter().enumerate() {
        let (theta, s, c) = match values.get(index) {
            Some(v) => *v,
            None => {
                let theta = joint_value(j, q);
                let (s, c) = theta.sin_cos();
                (theta, s, c)
            }
        };
        apply_origin(&mut f, &j.rotation, j.translation);
        let (w, v) = match j.motion {
            JointMotion::RevoluteUnit { axis, sign } => {
                let w = scale3(f.r[axis], T::splat(sign));
                let s = s * T::splat(sign);
                match axis {
                    0 => turn(&mut f.r, 0, c, s),
                    1 => turn(&mut f.r, 1, c, s),
                    _ => turn(&mut f.r, 2, c, s),
                }
                (w, cross(f.p, w))
            }
            JointMotion::RevoluteGeneral { a } => {
                let w = rotate(&f.r, a);
                f.r = rodrigues(&f.r, a, s, c);
                (w, cross(f.p, w))
            }
            JointMotion::PrismaticUnit { axis, sign } => {
                let d = scale3(f.r[axis], T::splat(sign));
                f.p = add3(f.p, scale3(d, theta));
                ([zero; 3], d)
            }
            JointMotion::PrismaticGeneral { a } => {
                let d = rotate(&f.r, a);
                f.p = add3(f.p, scale3(d, theta));
                ([zero; 3], d)
            }
        };
        if let Some(cols) = cols.as_deref_mut() {
            // A revolute joint's origin p stays where it is; a prismatic joint's direction d
            // does not turn: the column is the same before and after the joint's own motion.
            let c = j.coordinate;
            if kernel.mimic {
                let m = T::splat(j.multiplier);
                cols.w[c] = add3(cols.w[c], scale3(w, m));
                cols.v[c] = add3(cols.v[c], scale3(v, m));
            } else {
                cols.w[c] = w;
                cols.v[c] = v;
            }
        }
    }
    apply_origin(&mut f, &kernel.tip_rotation, kernel.tip_translation);
    f
}

/// Column `i` of the tool-point Jacobian, `v_i + w_i x p`.
#[inline(always)]
pub(crate) fn point_column<T: Real>(cols: &Columns<T>, i: usize, p: [T; 3]) -> [T; 3] {
    add3(cols.v[i], cross(cols.w[i], p))
}

/// The tool pose `T(q)` in the base frame (the value of [`crate::kinematics::fk::tool_pose`]).
///
/// # Arguments
/// * `kernel`: [`crate::Chain::kernel`]. `q`: one value per coordinate (rad or m), not checked.
///
/// # Example
/// ```
/// use chainacc::{kinematics::{fk, fused}, urdf};
/// let chain = urdf::load_chain("robots/puma560.urdf", &Default::default()).unwrap();
/// let q = [0.1, -0.4, 0.7, 1.0, -0.5, 0.3];
/// let fast = fused::tool_pose(chain.kernel().unwrap(), &q);
/// approx::assert_relative_eq!(fast.to_homogeneous(), fk::tool_pose(&chain, &q).to_homogeneous(), epsilon = 1e-14);
/// ```
pub fn tool_pose(kernel: &Kernel, q: &[f64]) -> Pose {
    to_pose(&frame_only(kernel, q))
}

// The single-call entry points, compiled also for AVX2 + FMA (and AVX-512) and picked at run
// time: the wider encodings save register copies; the results are the same bits (no
// contraction into fused multiply-adds).
#[multiversion::multiversion(targets("x86_64+avx2+fma"))]
fn frame_only(kernel: &Kernel, q: &[f64]) -> Frame<f64> {
    evaluate::<f64>(kernel, q, None)
}

#[multiversion::multiversion(targets("x86_64+avx512f+avx512vl+avx2+fma", "x86_64+avx2+fma"))]
fn frame_and_columns(kernel: &Kernel, q: &[f64], cols: &mut Columns<f64>) -> Frame<f64> {
    evaluate::<f64>(kernel, q, Some(cols))
}

pub(crate) fn to_pose(f: &Frame<f64>) -> Pose {
    let r = Matrix3::from_columns(&[f.r[0].into(), f.r[1].into(), f.r[2].into()]);
    Pose::from_parts(
        Translation3::new(f.p[0], f.p[1], f.p[2]),
        Rotation3::from_matrix_unchecked(r),
    )
}

/// The pose and the Jacobian columns of one configuration, in fixed-size storage: the fused
/// counterpart of [`crate::kinematics::jacobian::Workspace`] for chains of up to
/// [`MAX_COORDINATES`] coordinates. `Copy`, no heap.
///
/// # Example
/// ```
/// use chainacc::{kinematics::{fused::FrameJacobian, jacobian}, urdf};
/// let chain = urdf::load_chain("robots/rrr.urdf", &Default::default()).unwrap();
/// let q = [0.3, -0.2, 0.9];
/// let mut fj = FrameJacobian::default();
/// fj.update(chain.kernel().unwrap(), &q);
/// let jp = jacobian::point(&chain, &q);
/// for i in 0..3 {
///     approx::assert_relative_eq!(fj.point_column(i), jp.column(i).into_owned(), epsilon = 1e-14);
/// }
/// ```
#[derive(Debug, Clone, Copy)]
pub struct FrameJacobian {
    frame: Frame<f64>,
    cols: Columns<f64>,
    dof: usize,
}

impl Default for FrameJacobian {
    fn default() -> Self {
        Self {
            frame: Frame {
                r: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
                p: [0.0; 3],
            },
            cols: Columns::zero(),
            dof: 0,
        }
    }
}

impl FrameJacobian {
    /// Evaluates the tool pose and every space-Jacobian column at `q` (one value per coordinate,
    /// rad or m; its length is not checked).
    #[inline]
    pub fn update(&mut self, kernel: &Kernel, q: &[f64]) {
        self.frame = frame_and_columns(kernel, q, &mut self.cols);
        self.dof = kernel.dof;
    }

    /// The number of coordinates of the last update.
    pub fn dof(&self) -> usize {
        self.dof
    }

    /// The tool pose `T(q)` (base frame).
    pub fn pose(&self) -> Pose {
        to_pose(&self.frame)
    }

    /// The tool point `p(q)` (m, base frame).
    #[inline]
    pub fn point(&self) -> Vector3<f64> {
        self.frame.p.into()
    }

    /// Column `i` of the space Jacobian, angular first (as [`crate::kinematics::jacobian::space`]).
    #[inline]
    pub fn space_column(&self, i: usize) -> Screw {
        Screw {
            w: self.cols.w[i].into(),
            v: self.cols.v[i].into(),
        }
    }

    /// Column `i` of the tool-point Jacobian, `v_i + w_i x p` (m per rad or m per m, base frame).
    #[inline]
    pub fn point_column(&self, i: usize) -> Vector3<f64> {
        point_column(&self.cols, i, self.frame.p).into()
    }

    /// Column `i` of the tool Jacobian, position rows first: `(v_i + w_i x p; w_i)` (as
    /// [`crate::kinematics::jacobian::tool`]).
    #[inline]
    pub fn tool_column(&self, i: usize) -> Vector6<f64> {
        let l = point_column(&self.cols, i, self.frame.p);
        let w = self.cols.w[i];
        Vector6::new(l[0], l[1], l[2], w[0], w[1], w[2])
    }

    /// The 3 x n tool-point Jacobian as fixed columns (the first [`FrameJacobian::dof`] are set).
    #[inline]
    pub fn point_columns(&self) -> [[f64; 3]; MAX_COORDINATES] {
        let mut out = [[0.0; 3]; MAX_COORDINATES];
        for (i, o) in out.iter_mut().enumerate().take(self.dof) {
            *o = point_column(&self.cols, i, self.frame.p);
        }
        out
    }

    /// The 6 x n tool Jacobian as fixed columns, position rows first (the first
    /// [`FrameJacobian::dof`] are set).
    #[inline]
    pub fn tool_columns(&self) -> [[f64; 6]; MAX_COORDINATES] {
        let mut out = [[0.0; 6]; MAX_COORDINATES];
        for (i, o) in out.iter_mut().enumerate().take(self.dof) {
            let l = point_column(&self.cols, i, self.frame.p);
            let w = self.cols.w[i];
            *o = [l[0], l[1], l[2], w[0], w[1], w[2]];
        }
        out
    }
}

/// The tool point and the 3 x n tool-point Jacobian of one configuration, in fixed-size storage:
/// the position part of [`FrameJacobian`] only. `Copy`, no heap.
///
/// Column `i` of a revolute joint is `w_i x (p - p_i)` (its unit axis `w_i` and its frame's
/// origin `p_i`, base frame), of a prismatic one its direction `d_i`: the same values as
/// [`FrameJacobian::point_column`] (`v_i + w_i x p` with `v_i = p_i x w_i`) with fewer products,
/// and neither the linear space-Jacobian parts nor the tool's orientation are formed. Mimic
/// chains sum `m` times the columns of the motions of a coordinate.
#[derive(Debug, Clone, Copy, Default)]
pub struct PointJacobian {
    point: [f64; 3],
    cols: [[f64; 3]; MAX_COORDINATES],
    dof: usize,
}

impl PointJacobian {
    /// Evaluates the tool point and the tool-point Jacobian at `q` (one value per coordinate,
    /// rad or m; its length is not checked).
    #[inline]
    pub fn update(&mut self, kernel: &Kernel, q: &[f64]) {
        self.point = point_and_columns(kernel, q, &mut self.cols);
        self.dof = kernel.dof;
    }

    /// The number of coordinates of the last update.
    pub fn dof(&self) -> usize {
        self.dof
    }

    /// The tool point `p(q)` (m, base frame).
    #[inline]
    pub fn point(&self) -> Vector3<f64> {
        self.point.into()
    }

    /// The columns `d p / d q_j` (m per rad or m per m, base frame; the first
    /// [`PointJacobian::dof`] are set).
    #[inline]
    pub fn columns(&self) -> &[[f64; 3]; MAX_COORDINATES] {
        &self.cols
    }
}

#[multiversion::multiversion(targets("x86_64+avx512f+avx512vl+avx2+fma", "x86_64+avx2+fma"))]
fn point_and_columns(
    kernel: &Kernel,
    q: &[f64],
    out: &mut [[f64; 3]; MAX_COORDINATES],
) -> [f64; 3] {
    if kernel.mimic || kernel.joints.len() > MAX_COORDINATES {
        let mut cols = Columns::zero();
        let f = evaluate::<f64>(kernel, q, Some(&mut cols));
        for (i, o) in out.iter_mut().enumerate().take(kernel.dof) {
            *o = point_column(&cols, i, f.p);
        }
        return f.p;
    }
    let mut f = Frame {
        r: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        p: [0.0; 3],
    };
    let mut values = [(0.0, 0.0, 1.0); MAX_COORDINATES];
    for (v, j) in values.iter_mut().zip(&kernel.joints) {
        let theta = joint_value(j, q);
        let (s, c) = match j.motion {
            JointMotion::RevoluteUnit { .. } | JointMotion::RevoluteGeneral { .. } => {
                crate::kinematics::lanes::sin_cos(theta)
            }
            _ => (0.0, 1.0),
        };
        *v = (theta, s, c);
    }
    // Per motion (one per coordinate here): the axis w into `out` and the origin p_i of a
    // revolute joint (bit set in `revolute`), or the direction d of a prismatic one.
    let mut origins = [[0.0; 3]; MAX_COORDINATES];
    let mut revolute = 0u32;
    for (index, j) in kernel.joints.iter().enumerate() {
        let (theta, s, c) = values[index];
        apply_origin(&mut f, &j.rotation, j.translation);
        let k = j.coordinate;
        match j.motion {
            JointMotion::RevoluteUnit { axis, sign } => {
                out[k] = scale3(f.r[axis], sign);
                let s = s * sign;
                match axis {
                    0 => turn(&mut f.r, 0, c, s),
                    1 => turn(&mut f.r, 1, c, s),
                    _ => turn(&mut f.r, 2, c, s),
                }
                origins[k] = f.p;
                revolute |= 1 << k;
            }
            JointMotion::RevoluteGeneral { a } => {
                out[k] = rotate(&f.r, a);
                f.r = rodrigues(&f.r, a, s, c);
                origins[k] = f.p;
                revolute |= 1 << k;
            }
            JointMotion::PrismaticUnit { axis, sign } => {
                let d = scale3(f.r[axis], sign);
                f.p = add3(f.p, scale3(d, theta));
                out[k] = d;
            }
            JointMotion::PrismaticGeneral { a } => {
                let d = rotate(&f.r, a);
                f.p = add3(f.p, scale3(d, theta));
                out[k] = d;
            }
        }
    }
    // The tip's translation only: the tool's orientation is not needed.
    for (k, &x) in kernel.tip_translation.iter().enumerate() {
        if x != 0.0 {
            f.p = add3(f.p, scale3(f.r[k], x));
        }
    }
    for (k, (o, pi)) in out.iter_mut().zip(&origins).enumerate().take(kernel.dof) {
        if revolute & (1 << k) != 0 {
            *o = cross(*o, [f.p[0] - pi[0], f.p[1] - pi[1], f.p[2] - pi[2]]);
        }
    }
    f.p
}

/// The tool point and the 3 x n tool-point Jacobian at `q`: the first `kernel.dof` columns
/// (m per rad or m per m, base frame), by [`PointJacobian`].
///
/// # Example
/// ```
/// use chainacc::{kinematics::{fk, fused}, urdf};
/// let chain = urdf::load_chain("robots/rrr.urdf", &Default::default()).unwrap();
/// let (p, _jp) = fused::point_jacobian(chain.kernel().unwrap(), &[0.0, 0.0, 0.0]);
/// approx::assert_relative_eq!(p, fk::tool_point(&chain, &[0.0; 3]), epsilon = 1e-14);
/// ```
#[inline]
pub fn point_jacobian(kernel: &Kernel, q: &[f64]) -> (Vector3<f64>, [[f64; 3]; MAX_COORDINATES]) {
    let mut pj = PointJacobian::default();
    pj.update(kernel, q);
    (pj.point(), pj.cols)
}
