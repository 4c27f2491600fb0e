//! The paper's problem at one configuration without heap allocation: the tool-point Jacobian of
//! the fused kernel ([`crate::kinematics::fused::FrameJacobian`]) and the equal-errors rule
//! (eq. 16) for the x, y and z rows, into fixed-size storage; conditioning only when asked for
//! ([`point_conditioning`]).
//!
//! The values are those of [`crate::tolerance::joint_tolerances`] with
//! [`crate::tolerance::Method::EqualErrors`] and rows x, y, z (to rounding: the fused Jacobian
//! equals the general one to about 1e-15), so trajectories, maps and batches can run it per point
//! and build the full [`crate::tolerance::Tolerances`] only for what they report.

use crate::kinematics::fused::{FrameJacobian, PointJacobian};
use crate::model::kernel::MAX_COORDINATES;
use crate::tolerance::{
    IMMOBILE_TOLERANCE, JointTolerance, NEAR_SINGULAR_CONDITION, ZERO_SENSITIVITY,
};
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
/// As [`crate::tolerance::joint_tolerances`]: a row that no joint moves (every `|d a / d q_j|`
/// below [`ZERO_SENSITIVITY`] times the largest entry of the 3 x n Jacobian) leaves every joint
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
/// Every row's sum and largest entry come from one pass; the combined tolerance of joint `j` is
/// `c_j min_a t_a` (the same number as `min_a c_j t_a`: rounding is monotone).
#[inline]
fn equal_errors_of(
    point: Vector3<f64>,
    cols: &[[f64; 3]; MAX_COORDINATES],
    n: usize,
    allowed: [f64; 3],
    scales: Option<&[f64]>,
) -> PointTolerances {
    let mut sums = [0.0; 3];
    let mut row_max = [0.0f64; 3];
    for (j, c) in cols.iter().enumerate().take(n) {
        let cj = scales.map_or(1.0, |s| s[j]);
        for a in 0..3 {
            let s = c[a].abs();
            sums[a] += s * cj;
            row_max[a] = row_max[a].max(s);
        }
    }
    let largest = row_max[0]
        .max(row_max[1])
        .max(row_max[2])
        .max(f64::MIN_POSITIVE);
    let zero = ZERO_SENSITIVITY * largest;
    let mut axes = [[JointTolerance::Unconstrained; MAX_COORDINATES]; 3];
    let mut combined = [JointTolerance::Unconstrained; MAX_COORDINATES];
    let mut smallest: Option<f64> = None;
    for a in 0..3 {
        if row_max[a] <= zero {
            continue;
        }
        let t = allowed[a] / sums[a];
        smallest = Some(smallest.map_or(t, |m| m.min(t)));
        match scales {
            None => axes[a][..n].fill(JointTolerance::Limited(t)),
            Some(sc) => {
                for (x, c) in axes[a].iter_mut().zip(sc).take(n) {
                    *x = JointTolerance::Limited(c * t);
                }
            }
        }
    }
    if let Some(t) = smallest {
        for (j, x) in combined.iter_mut().enumerate().take(n) {
            *x = JointTolerance::Limited(scales.map_or(1.0, |s| s[j]) * t);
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
    /// The number above [`IMMOBILE_TOLERANCE`] times the largest.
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
    let zero = IMMOBILE_TOLERANCE * sv[0];
    let rank = if sv[0] > 0.0 {
        sv.iter().filter(|&&s| s > zero).count()
    } else {
        0
    };
    let condition_number = (rank == 3).then(|| sv[0] / sv[2]);
    PointConditioning {
        singular_values: sv,
        rank,
        condition_number,
        near_singular: condition_number.is_none_or(|k| k > NEAR_SINGULAR_CONDITION),
    }
}
