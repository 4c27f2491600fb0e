//! How well conditioned a 3 x n Jacobian is: singular values, rank, condition number, and the
//! directions that cannot be moved in (to first order). Used for the tool point's Jacobian (m per
//! rad) and for the angular rows (rad per rad).

use crate::error::{Error, Result};
use nalgebra::{Matrix3, Matrix3xX, SMatrix};

/// Above this condition number `sigma_max / sigma_min` of the tool-point Jacobian a configuration
/// is *near singular*.
///
/// The smallest singular value grows in proportion to the distance from a singular configuration:
/// for the paper's R-R-R near the stretched arm `sigma_max / sigma_min` is about `4.9 / delta`,
/// `delta` the elbow angle (rad) away from stretched. Above 1e3 the configuration is within a few
/// milliradians (4.9e-3 rad, 0.28 deg, for the R-R-R) of a singular one, so joint errors of the
/// size that tolerances usually have (the paper's are 0.26 to 0.52 deg) reach across it, and along
/// the weakest direction the tool point then moves at second order, which the first-order rule
/// (eq. 16) does not see. At the paper's P0 the condition number is 5.86.
pub const NEAR_SINGULAR_CONDITION: f64 = 1e3;

/// A singular value below this fraction of the largest one counts as zero: the tool point cannot
/// move along its left singular vector (to first order).
///
/// Far above the rounding of the SVD (about `1e-16 sigma_max`), so that a singular configuration
/// computed in floating point is recognised; far below anything an arm can use (a singular value of
/// `1e-9 sigma_max` is nanometres per radian). Everything in between is flagged by
/// [`NEAR_SINGULAR_CONDITION`].
pub const IMMOBILE_TOLERANCE: f64 = 1e-9;

/// A singular value at or below this (m per rad, or rad per rad for the angular rows) counts as
/// zero whatever the largest one is: a Jacobian that holds only rounding noise (a tool point on
/// the axis of the only joint gives entries of about 1e-17) has rank 0, not rank 1 with
/// tolerances of 1e13 rad. A picometre per radian is far below any arm's motion.
pub const SINGULAR_VALUE_FLOOR: f64 = 1e-12;

/// The value at or below which a singular value counts as zero when the largest one is `largest`:
/// `max(IMMOBILE_TOLERANCE largest, SINGULAR_VALUE_FLOOR)` (relative, and never below the
/// absolute floor). The one rule of rank for the Jacobians: [`rank`], [`conditioning`], the
/// allocation-free [`crate::tolerance::point::point_conditioning`], the minimum-norm
/// [`crate::kinematics::motion::pseudo_inverse`] and the solution families of
/// [`crate::analysis::family_dimension`].
///
/// # Example
/// ```
/// use chainacc::kinematics::conditioning::{zero_singular_value, SINGULAR_VALUE_FLOOR};
/// assert_eq!(zero_singular_value(2.0), 2e-9);
/// assert_eq!(zero_singular_value(1e-16), SINGULAR_VALUE_FLOOR);
/// ```
#[inline]
pub fn zero_singular_value(largest: f64) -> f64 {
    (IMMOBILE_TOLERANCE * largest).max(SINGULAR_VALUE_FLOOR)
}

/// The numerical rank of a matrix from its singular values (any order, non-negative): how many are
/// above [`zero_singular_value`] of the largest. 0 for a matrix of rounding noise.
///
/// # Example
/// ```
/// use chainacc::kinematics::conditioning::rank;
/// assert_eq!(rank(&[4.9, 0.7, 3e-10]), 2); // 3e-10 < 1e-9 * 4.9
/// assert_eq!(rank(&[2e-17, 1e-17, 0.0]), 0); // only rounding noise
/// assert_eq!(rank(&[]), 0);
/// ```
#[inline]
pub fn rank(singular_values: &[f64]) -> usize {
    let largest = singular_values.iter().fold(0.0f64, |m, &s| m.max(s));
    let zero = zero_singular_value(largest);
    singular_values.iter().filter(|&&s| s > zero).count()
}

/// The conditioning of the 3 x n tool-point Jacobian `J_p` at one configuration, from its SVD.
///
/// Computed on `J_p` as it is (m per rad, or m per m): for a chain that mixes revolute and
/// prismatic joints the singular values and the condition number depend on that choice of units
/// (1 m per rad); the rank and the immobile directions do not.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Conditioning {
    /// The three singular values of `J_p`, largest first (m per rad, or m per m); zeros fill in
    /// when the chain has fewer than 3 joints.
    pub singular_values: [f64; 3],
    /// The number of singular values above [`IMMOBILE_TOLERANCE`] times the largest and above
    /// [`SINGULAR_VALUE_FLOOR`] ([`rank`]; 0 when the tool point does not move at all).
    pub rank: usize,
    /// `sigma_max / sigma_min`; `None` when the rank is below 3 (never infinite or NaN).
    pub condition_number: Option<f64>,
    /// The condition number is above [`NEAR_SINGULAR_CONDITION`], or the rank is below 3. (A chain
    /// whose tool point can never move in 3 directions, with fewer than 3 joints or planar, is
    /// flagged at every configuration.)
    pub near_singular: bool,
    /// Unit vectors in the base frame (left singular vectors) along which the tool point cannot
    /// move to first order: `3 - rank` of them, e.g. the normal of a planar arm's plane, or for the
    /// stretched R-R-R the direction from the shoulder (where axes 1 and 2 cross) to the tool point.
    /// Each is signed so that its largest component is positive.
    pub immobile_directions: Vec<[f64; 3]>,
    /// The unit vector (base frame) along which the tool point moves least per unit of joint
    /// motion: the left singular vector of the smallest singular value, signed like the immobile
    /// directions.
    pub weakest_direction: [f64; 3],
}

/// The conditioning of the 3 x n tool-point Jacobian `jp`: singular values, rank, condition number,
/// near-singular flag and immobile directions.
///
/// # Errors
/// [`Error::InvalidInput`] when `jp` has an entry that is not finite.
///
/// # Example
/// The paper's R-R-R with the arm stretched (joint 3 turns the tool point in line with link 2) is
/// singular: the tool point cannot move away from the shoulder at (0, 0, 1) m.
/// ```
/// use chainacc::{kinematics::fk, kinematics::jacobian, tolerance, urdf};
/// let chain = urdf::load_chain("robots/rrr.urdf", &Default::default()).unwrap();
/// let q = [0.3, 0.5, -(0.4f64).atan2(0.6)];
/// let k = tolerance::conditioning(&jacobian::point(&chain, &q)).unwrap();
/// assert!(k.near_singular && k.rank == 2 && k.condition_number.is_none());
/// let radial = (fk::tool_point(&chain, &q) - nalgebra::Vector3::new(0.0, 0.0, 1.0)).normalize();
/// let d = nalgebra::Vector3::from(k.immobile_directions[0]);
/// approx::assert_relative_eq!(d.dot(&radial).abs(), 1.0, epsilon = 1e-12);
/// // At the paper's point P0 it is well conditioned.
/// let p0: Vec<f64> = [15.123148, 36.939668, -78.679049].iter().map(|d: &f64| d.to_radians()).collect();
/// let k = tolerance::conditioning(&jacobian::point(&chain, &p0)).unwrap();
/// assert!(!k.near_singular && k.condition_number.unwrap() < 10.0);
/// ```
pub fn conditioning(jp: &Matrix3xX<f64>) -> Result<Conditioning> {
    if let Some(v) = jp.iter().find(|v| !v.is_finite()) {
        return Err(Error::InvalidInput(format!(
            "the tool-point Jacobian has an entry {v} that is not finite"
        )));
    }
    let (sv, u) = svd_3xn(jp).ok_or_else(|| {
        Error::InvalidInput("the SVD of the tool-point Jacobian did not converge".into())
    })?;
    let rank = rank(&sv);
    let signed = |k: usize| -> [f64; 3] {
        let c = u.column(k);
        let big = c
            .iter()
            .fold(0.0f64, |b, v| if v.abs() > b.abs() { *v } else { b });
        let s = if big < 0.0 { -1.0 } else { 1.0 };
        [s * c[0], s * c[1], s * c[2]]
    };
    let condition_number = (rank == 3).then(|| sv[0] / sv[2]);
    Ok(Conditioning {
        singular_values: sv,
        rank,
        condition_number,
        near_singular: condition_number.is_none_or(|k| k > NEAR_SINGULAR_CONDITION),
        immobile_directions: (rank..3).map(signed).collect(),
        weakest_direction: signed(2),
    })
}

/// The singular values (largest first) and the left singular vectors of the 3 x n `jp`.
///
/// nalgebra's SVD (`try_svd`, `eps` = machine epsilon) of `jp` padded with zero columns to at
/// least 3; for 4 to 8 columns on fixed-size storage (the same algorithm, the same operations:
/// bit for bit the dynamic result, without allocation). A 3 x 3 `jp` stays dynamic: nalgebra
/// decomposes a fixed 3 x 3 through `J^T J`, which loses the small singular values this module
/// ranks.
fn svd_3xn(jp: &Matrix3xX<f64>) -> Option<([f64; 3], Matrix3<f64>)> {
    macro_rules! fixed {
        ($n:literal) => {{
            let m = SMatrix::<f64, 3, $n>::from_iterator(jp.iter().copied());
            let svd = m.try_svd(true, false, f64::EPSILON, 10_000)?;
            let s = svd.singular_values;
            Some(([s[0], s[1], s[2]], svd.u?))
        }};
    }
    match jp.ncols() {
        4 => fixed!(4),
        5 => fixed!(5),
        6 => fixed!(6),
        7 => fixed!(7),
        8 => fixed!(8),
        n => {
            // Zero columns up to 3 give the full 3 x 3 U (and zero singular values) for short
            // chains.
            let mut m = Matrix3xX::zeros(n.max(3));
            m.columns_mut(0, n).copy_from(jp);
            let svd = m.try_svd(true, false, f64::EPSILON, 10_000)?;
            let s = &svd.singular_values;
            let sv = [s[0], s[1], s[2]];
            Some((sv, svd.u?.fixed_columns::<3>(0).into_owned()))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix3xX;

    /// The dynamic SVD of `m` padded to 3 columns (as `conditioning` once computed it).
    fn dynamic(m: &Matrix3xX<f64>) -> ([f64; 3], Matrix3xX<f64>) {
        let mut p = Matrix3xX::zeros(m.ncols().max(3));
        p.columns_mut(0, m.ncols()).copy_from(m);
        let svd = p.try_svd(true, false, f64::EPSILON, 10_000).unwrap();
        let s = &svd.singular_values;
        ([s[0], s[1], s[2]], svd.u.unwrap())
    }

    /// The fixed-size SVD of 4 to 8 columns is the dynamic one bit for bit, on random, rank
    /// deficient and nearly rank deficient matrices.
    #[test]
    fn fixed_size_svd_is_the_dynamic_one_bit_for_bit() {
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let mut checked = 0;
        for n in 1..=9 {
            for case in 0..300 {
                let mut m = Matrix3xX::from_fn(n, |_, _| next());
                match case % 3 {
                    // Row 2 a combination of rows 0 and 1 (rank 2), or nearly so.
                    1 | 2 => {
                        let (a, b) = (next(), next());
                        let eps = if case % 3 == 1 { 0.0 } else { 1e-10 * next() };
                        for j in 0..n {
                            m[(2, j)] = a * m[(0, j)] + b * m[(1, j)] + eps * next();
                        }
                    }
                    _ => {}
                }
                let (sv, u) = svd_3xn(&m).unwrap();
                let (sv_d, u_d) = dynamic(&m);
                assert_eq!(sv.map(f64::to_bits), sv_d.map(f64::to_bits), "n = {n}");
                for (a, b) in u.iter().zip(u_d.iter()) {
                    assert_eq!(a.to_bits(), b.to_bits(), "n = {n}");
                }
                checked += 1;
            }
        }
        assert_eq!(checked, 2700);
    }
}
