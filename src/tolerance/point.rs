//! The paper's problem at one configuration without heap allocation: the tool-point Jacobian of
//! the fused kernel ([`crate::kinematics::fused::FrameJacobian`]) and the equal-errors rule
//! (eq. 16) for the x, y and z rows, into fixed-size storage; conditioning only when asked for
//! ([`point_conditioning`]).
//!
//! The values are those of [`crate::tolerance::joint_tolerances`] with
//! [`crate::tolerance::Method::EqualErrors`] and rows x, y, z (to rounding: the fused Jacobian
//! equals the general one to about 1e-15), so trajectories, maps and batches can run it per point
//! and build the full [`crate::tolerance::Tolerances`] only for what they report.

use crate::kinematics::conditioning::rank;
use crate::kinematics::fused::{FrameJacobian, PointJacobian};
use crate::model::kernel::MAX_COORDINATES;
use crate::tolerance::NEAR_SINGULAR_CONDITION;
use crate::tolerance::share::{EffectsCount, JointTolerance, Method, share_row, zero_threshold};
use nalgebra::{Matrix3, Vector3};

/// The allowed joint errors by equal errors at one configuration, for the rows x, y, z.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointTolerances {
    /// The number of joints (the first `dof` entries of the arrays are set).
    pub dof: usize,
    /// The tool point (m, base frame).
    pub point: Vector3<f64>,
    /// `sum_j c_j |d a / d q_j|` for a = x, y, z (m per unit of joint error): eq. 16's denominator.
    pub sums: [f64; 3],
    /// The allowed error of each joint (rad or m) for x, y and z.
    pub axes: [[JointTolerance; MAX_COORDINATES]; 3],
    /// For each joint, the smallest over the three rows.
    pub combined: [JointTolerance; MAX_COORDINATES],
}

/// Equal errors (the paper's eq. 16) from the fused Jacobian of the last
/// [`FrameJacobian::update`].
///
/// # Arguments
/// * `fj`: the evaluated configuration.
/// * `allowed`: the allowed `|dx|, |dy|, |dz|` of the tool point (m, positive).
/// * `scales`: per-joint factors `c_j` (joint `j` gets `c_j t`), `None` for all 1. Not checked
///   here (the hot path): [`crate::tolerance::check_scales`] them once.
///
/// # Behavior
/// The rule of [`crate::tolerance::share`], as [`crate::tolerance::joint_tolerances`] runs it: a
/// row that no joint moves (every `|d a / d q_j|` at or below the
/// [`crate::tolerance::share::zero_threshold`] of the largest entry of the 3 x n Jacobian, which
/// is never below the absolute [`crate::tolerance::ZERO_SENSITIVITY_FLOOR`]) leaves every joint
/// [`JointTolerance::Unconstrained`].
///
/// # Performance
/// About `6 n` operations, no allocation.
///
/// # Example
/// ```
/// use chainacc::{jacobian, kinematics::fused::FrameJacobian, tolerance, urdf};
/// let chain = urdf::load_chain("robots/rrr.urdf", &Default::default()).unwrap();
/// let q: Vec<f64> = [15.123148, 36.939668, -78.679049].iter().map(|d: &f64| d.to_radians()).collect();
/// let mut fj = FrameJacobian::default();
/// fj.update(chain.kernel().unwrap(), &q);
/// let t = tolerance::point::equal_errors(&fj, [0.0075, 0.0075, 0.0125], None);
/// approx::assert_relative_eq!(t.axes[0][0].value().unwrap().to_degrees(), 0.2593679, epsilon = 1e-6);
/// ```
pub fn equal_errors(
    fj: &FrameJacobian,
    allowed: [f64; 3],
    scales: Option<&[f64]>,
) -> PointTolerances {
    equal_errors_of(fj.point(), &fj.point_columns(), fj.dof(), allowed, scales)
}

/// [`equal_errors`] from the tool-point Jacobian of the last [`PointJacobian::update`] (the
/// position part only: what the x, y, z rows need).
///
/// # Example
/// ```
/// use chainacc::{kinematics::fused::{FrameJacobian, PointJacobian}, tolerance, urdf};
/// let chain = urdf::load_chain("robots/rrr.urdf", &Default::default()).unwrap();
/// let (mut fj, mut pj) = (FrameJacobian::default(), PointJacobian::default());
/// fj.update(chain.kernel().unwrap(), &[0.26, 0.64, -1.37]);
/// pj.update(chain.kernel().unwrap(), &[0.26, 0.64, -1.37]);
/// let a = tolerance::point::equal_errors(&fj, [0.0075, 0.0075, 0.0125], None);
/// let b = tolerance::point::equal_errors_at(&pj, [0.0075, 0.0075, 0.0125], None);
/// let (ta, tb) = (a.combined[1].value().unwrap(), b.combined[1].value().unwrap());
/// approx::assert_relative_eq!(ta, tb, max_relative = 1e-14);
/// ```
pub fn equal_errors_at(
    pj: &PointJacobian,
    allowed: [f64; 3],
    scales: Option<&[f64]>,
) -> PointTolerances {
    equal_errors_of(pj.point(), pj.columns(), pj.dof(), allowed, scales)
}

/// Eq. 16 on the columns `cols` (the first `n`) of a tool-point Jacobian at `point`.
///
/// The zero threshold comes from the largest entry of the three rows; each row is then shared by
/// [`share_row`], and the combined tolerance of joint `j` is `min_a c_j t_a`.
#[inline]
fn equal_errors_of(
    point: Vector3<f64>,
    cols: &[[f64; 3]; MAX_COORDINATES],
    n: usize,
    allowed: [f64; 3],
    scales: Option<&[f64]>,
) -> PointTolerances {
    let mut largest = 0.0f64;
    for c in cols.iter().take(n) {
        for v in c {
            largest = largest.max(v.abs());
        }
    }
    let zero = zero_threshold(largest);
    let scale = |j: usize| scales.map_or(1.0, |s| s[j]);
    let mut sums = [0.0; 3];
    let mut axes = [[JointTolerance::Unconstrained; MAX_COORDINATES]; 3];
    let mut combined = [JointTolerance::Unconstrained; MAX_COORDINATES];
    for a in 0..3 {
        sums[a] = share_row(
            Method::EqualErrors,
            EffectsCount::All,
            allowed[a],
            |j| cols[j][a].abs(),
            scale,
            zero,
            &mut axes[a][..n],
        );
        for (t, x) in combined.iter_mut().zip(&axes[a]).take(n) {
            *t = t.min(*x);
        }
    }
    PointTolerances {
        dof: n,
        point,
        sums,
        axes,
        combined,
    }
}

/// The conditioning numbers of the 3 x n tool-point Jacobian, without allocation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointConditioning {
    /// The singular values, largest first (m per rad or m per m); zeros for fewer than 3 joints.
    pub singular_values: [f64; 3],
    /// The number above [`crate::tolerance::IMMOBILE_TOLERANCE`] times the largest and above
    /// [`crate::tolerance::SINGULAR_VALUE_FLOOR`] (the one rule,
    /// [`crate::kinematics::conditioning::rank`]).
    pub rank: usize,
    /// `sigma_max / sigma_min`, `None` below rank 3.
    pub condition_number: Option<f64>,
    /// Above [`NEAR_SINGULAR_CONDITION`] or below rank 3.
    pub near_singular: bool,
}

/// The singular values, rank and condition number of the tool-point Jacobian of `fj`, as
/// [`crate::tolerance::conditioning`] gives them, without allocation. The two agree to about
/// `1e-16 kappa` relative (1e-15 away from singular configurations; on the UR5, 1e-11 at
/// `kappa = 1e5` and 5e-7 at `kappa = 1e9`, measured along a path into a singularity): a
/// backward-stable SVD's own error in the smallest singular value is about `1e-16 sigma_max`.
///
/// # Behavior
/// The rows of `J_p` are orthogonalised (modified Gram-Schmidt, `J_p = L Q`, backward stable for
/// `L`); the singular values of `J_p` are those of the 3 x 3 `L`, from its SVD.
///
/// # Example
/// ```
/// use chainacc::{jacobian, kinematics::fused::FrameJacobian, tolerance, urdf};
/// let chain = urdf::load_chain("robots/rrr.urdf", &Default::default()).unwrap();
/// let q = [0.26, 0.64, -1.37];
/// let mut fj = FrameJacobian::default();
/// fj.update(chain.kernel().unwrap(), &q);
/// let fast = tolerance::point::point_conditioning(&fj);
/// let full = tolerance::conditioning(&jacobian::point(&chain, &q)).unwrap();
/// approx::assert_relative_eq!(fast.condition_number.unwrap(), full.condition_number.unwrap(), max_relative = 1e-12);
/// ```
pub fn point_conditioning(fj: &FrameJacobian) -> PointConditioning {
    let n = fj.dof();
    let cols = fj.point_columns();
    let mut rows = [[0.0f64; MAX_COORDINATES]; 3];
    for (j, c) in cols.iter().enumerate().take(n) {
        for a in 0..3 {
            rows[a][j] = c[a];
        }
    }
    let dot = |a: &[f64; MAX_COORDINATES], b: &[f64; MAX_COORDINATES]| -> f64 {
        a.iter().zip(b).take(n).map(|(x, y)| x * y).sum()
    };
    let mut l = Matrix3::zeros();
    for i in 0..3 {
        for k in 0..i {
            let qk = rows[k];
            let r = dot(&rows[i], &qk);
            l[(i, k)] = r;
            for j in 0..n {
                rows[i][j] -= r * qk[j];
            }
        }
        let norm = dot(&rows[i], &rows[i]).sqrt();
        l[(i, i)] = norm;
        if norm > 0.0 {
            for v in rows[i].iter_mut().take(n) {
                *v /= norm;
            }
        }
    }
    let mut sv = l.singular_values();
    sv.as_mut_slice().sort_by(|a, b| b.total_cmp(a));
    let sv = [sv[0], sv[1], sv[2]];
    let rank = rank(&sv);
    let condition_number = (rank == 3).then(|| sv[0] / sv[2]);
    PointConditioning {
        singular_values: sv,
        rank,
        condition_number,
        near_singular: condition_number.is_none_or(|k| k > NEAR_SINGULAR_CONDITION),
    }
}
