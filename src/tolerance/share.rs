//! The one rule that shares an allowed error among the coordinates that cause it: joints (the
//! joint tolerances, maps, batches, Python), geometric parameters (the inverse geometric model,
//! [`crate::errors::inverse`]) and inertial parameters (the inverse dynamic model,
//! [`crate::dynamics::inverse`]).
//!
//! To first order the error of a limited quantity `a` (a row of the tool's pose error, or a
//! joint's torque) is bounded by `|da| <= sum_j |d a / d p_j| |dp_j|` (the paper's eq. 5). With
//! the absolute coefficients `s_j = |d a / d p_j|` of one row and its allowed error `da`:
//!
//! * **equal errors** (Ursu-Fischer's eq. 7 and 16): every coordinate the same error,
//!   `|dp_j| = c_j t` with `t = da / sum_j c_j s_j`; the scale factors `c_j` are 1 for coordinates
//!   of one unit and are needed when units mix (rad and m, kg and kg m^2), so that they are not
//!   added. Every coordinate gets a value as soon as one of them moves the row.
//! * **equal effects**: every coordinate that moves the row the same share of it,
//!   `|dp_j| = da / (N s_j)`; a coordinate that does not move it is unconstrained by it
//!   ([`JointTolerance::Unconstrained`]), never an infinite number. `N` is a named option,
//!   [`EffectsCount`]: all coordinates of the problem (joints and geometric parameters) or only
//!   those that move the row (inertial parameters); its docs give the reason of each.
//!
//! For several rows at once each coordinate takes the smallest of its per-row values
//! ([`JointTolerance::min`]).
//!
//! **Zero.** A coefficient counts as zero (the coordinate does not move the row) at or below
//! [`zero_threshold`] of the largest coefficient it is compared with: [`ZERO_SENSITIVITY`] times
//! that largest, and never less than the absolute [`ZERO_SENSITIVITY_FLOOR`], so that rounding
//! noise (a tool point on a joint's axis gives about 1e-17) never turns into a tolerance of 1e13
//! rad. The largest is taken over coefficients of one unit: the three position rows of a tool
//! Jacobian (m per rad or per m) apart from its three angular rows (rad per rad); a row of the
//! transfer matrix or of the torque sensitivities on its own.

/// A coefficient at or below this times the largest one it is compared with (see the module
/// documentation) counts as zero: the coordinate does not move that row.
pub const ZERO_SENSITIVITY: f64 = 1e-12;

/// A coefficient at or below this, whatever the largest is, counts as zero too (m per rad, m per
/// m, rad per rad, or the row's unit per the coordinate's unit): a coefficient at rounding level (a
/// tool point on a joint's axis gives about 1e-17) means the coordinate does not move that row, so
/// it is unconstrained by it, not allowed 1e13 rad.
pub const ZERO_SENSITIVITY_FLOOR: f64 = 1e-12;

/// The value at or below which a coefficient counts as zero, when the largest coefficient it is
/// compared with is `largest` (non-negative):
/// `max(ZERO_SENSITIVITY largest, ZERO_SENSITIVITY_FLOOR)`.
///
/// # Example
/// ```
/// use chainacc::tolerance::share::{zero_threshold, ZERO_SENSITIVITY_FLOOR};
/// assert_eq!(zero_threshold(2.0), 2e-12);
/// assert_eq!(zero_threshold(1e-17), ZERO_SENSITIVITY_FLOOR);
/// ```
#[inline]
pub fn zero_threshold(largest: f64) -> f64 {
    (ZERO_SENSITIVITY * largest.max(f64::MIN_POSITIVE)).max(ZERO_SENSITIVITY_FLOOR)
}

/// `v` when it is above [`ZERO_SENSITIVITY_FLOOR`] in magnitude, else 0: a Jacobian coefficient
/// at rounding level is zero.
#[inline]
pub fn rounded_to_zero(v: f64) -> f64 {
    if v.abs() > ZERO_SENSITIVITY_FLOOR {
        v
    } else {
        0.0
    }
}

/// How the allowed error of a row is shared among the coordinates that cause it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// The paper's rule (eq. 16): the same error for every coordinate (`c_j t` with scale
    /// factors).
    EqualErrors,
    /// The same first-order effect from every coordinate that moves the row.
    EqualEffects,
}

impl Method {
    /// The name used on the command line and in the config: `equal-errors` or `equal-effects`.
    pub fn name(self) -> &'static str {
        match self {
            Method::EqualErrors => "equal-errors",
            Method::EqualEffects => "equal-effects",
        }
    }

    /// The title of the method in reports: `equal errors (the paper's eq. 16)`, `equal effects`.
    pub fn title(self) -> &'static str {
        match self {
            Method::EqualErrors => "equal errors (the paper's eq. 16)",
            Method::EqualEffects => "equal effects",
        }
    }

    /// The title of the method in figures: `equal errors (eq. 16)`, `equal effects`.
    pub fn short_title(self) -> &'static str {
        match self {
            Method::EqualErrors => "equal errors (eq. 16)",
            Method::EqualEffects => "equal effects",
        }
    }

    /// The method in words, without the reference: `equal errors`, `equal effects`.
    pub fn words(self) -> &'static str {
        match self {
            Method::EqualErrors => "equal errors",
            Method::EqualEffects => "equal effects",
        }
    }
}

/// Over how many coordinates equal effects divides a row's allowed error: the `N` of
/// `da / (N s_j)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EffectsCount {
    /// All `n` coordinates of the problem, whether they move the row or not: a coordinate that
    /// does not leaves its share unused. For joints (tolerances, maps) and geometric parameters:
    /// there a coefficient vanishes at isolated configurations (a derivative passing through zero
    /// along a path or across a map), and with this count the other coordinates' values do not
    /// jump where it does.
    All,
    /// Only the `N_i` coordinates that move the row, so that their shares add up to the whole
    /// allowed error. For inertial parameters (the torque of joint `i`): most of them do not move
    /// a given joint's torque at any state (the parameters of the links before joint `i` never
    /// load it), so counting them all would shrink every share by a structural factor, not by a
    /// configuration's accident.
    Acting,
}

/// The allowed error of one coordinate for one row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum JointTolerance {
    /// Allowed |dq_j| (rad or m; for parameters, their SI unit).
    Limited(f64),
    /// The coordinate does not move this row (to first order): any error is allowed by it.
    Unconstrained,
}

impl JointTolerance {
    /// The value, or `None` when unconstrained.
    pub fn value(self) -> Option<f64> {
        match self {
            JointTolerance::Limited(v) => Some(v),
            JointTolerance::Unconstrained => None,
        }
    }

    /// The smaller of two tolerances; unconstrained is larger than any value.
    pub fn min(self, other: Self) -> Self {
        match (self, other) {
            (JointTolerance::Limited(a), JointTolerance::Limited(b)) => {
                JointTolerance::Limited(a.min(b))
            }
            (JointTolerance::Unconstrained, o) | (o, JointTolerance::Unconstrained) => o,
        }
    }
}

impl serde::Serialize for JointTolerance {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        self.value().serialize(s)
    }
}

/// Shares the allowed error `da` of one row among `out.len()` coordinates (see the module
/// documentation); returns `sum_j c_j s_j`, eq. 16's denominator.
///
/// # Arguments
/// * `method`, `count`: the rule, and for equal effects its `N`.
/// * `da`: the row's allowed error (its unit), positive.
/// * `coeff(j)`: `s_j = |d a / d p_j|`, non-negative.
/// * `scale(j)`: the equal-errors factor `c_j` (1 for all when none are given; unused by equal
///   effects). Checked by the caller (positive and finite).
/// * `zero`: the [`zero_threshold`] of the largest coefficient of the row's kind.
/// * `out`: receives each coordinate's allowed error.
///
/// # Performance
/// About `4 n` operations, no allocation: the per-point path of maps and trajectories calls it.
///
/// # Example
/// One row `x` moved by three joints with `|dx/dq| = 1, 2, 0` m/rad, allowed 3 mm:
/// ```
/// use chainacc::tolerance::share::{share_row, zero_threshold, EffectsCount, JointTolerance, Method};
/// let s = [1.0, 2.0, 0.0];
/// let mut out = [JointTolerance::Unconstrained; 3];
/// let zero = zero_threshold(2.0);
/// let sum = share_row(Method::EqualErrors, EffectsCount::All, 3e-3, |j| s[j], |_| 1.0, zero, &mut out);
/// assert_eq!(sum, 3.0);
/// assert_eq!(out, [JointTolerance::Limited(1e-3); 3]); // eq. 16: 3 mm / 3 m
/// share_row(Method::EqualEffects, EffectsCount::All, 3e-3, |j| s[j], |_| 1.0, zero, &mut out);
/// assert_eq!(out[0], JointTolerance::Limited(1e-3)); // 3 mm / (3 * 1 m)
/// assert_eq!(out[2], JointTolerance::Unconstrained);
/// share_row(Method::EqualEffects, EffectsCount::Acting, 3e-3, |j| s[j], |_| 1.0, zero, &mut out);
/// assert_eq!(out[0], JointTolerance::Limited(1.5e-3)); // 3 mm / (2 * 1 m)
/// ```
#[inline]
pub fn share_row(
    method: Method,
    count: EffectsCount,
    da: f64,
    coeff: impl Fn(usize) -> f64,
    scale: impl Fn(usize) -> f64,
    zero: f64,
    out: &mut [JointTolerance],
) -> f64 {
    let n = out.len();
    let mut sum = 0.0;
    let mut acting = 0usize;
    for j in 0..n {
        let s = coeff(j);
        sum += s * scale(j);
        acting += usize::from(s > zero);
    }
    match method {
        Method::EqualErrors => {
            if acting > 0 {
                for (j, o) in out.iter_mut().enumerate() {
                    *o = JointTolerance::Limited(scale(j) * da / sum);
                }
            } else {
                out.fill(JointTolerance::Unconstrained);
            }
        }
        Method::EqualEffects => {
            let nf = match count {
                EffectsCount::All => n,
                EffectsCount::Acting => acting,
            } as f64;
            for (j, o) in out.iter_mut().enumerate() {
                let s = coeff(j);
                *o = if s > zero {
                    JointTolerance::Limited(da / (nf * s))
                } else {
                    JointTolerance::Unconstrained
                };
            }
        }
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Equal errors fills the row exactly (eq. 16: `sum_j s_j t = da`); equal effects over the
    /// acting coordinates too, over all of them it leaves the unused shares.
    #[test]
    fn shares_add_up_to_the_allowed_error() {
        let s = [0.3, 0.0, 1.7, 1e-20, 0.9];
        let da = 0.01;
        let zero = zero_threshold(1.7);
        let mut out = [JointTolerance::Unconstrained; 5];
        let effect = |out: &[JointTolerance]| -> f64 {
            out.iter()
                .zip(&s)
                .filter_map(|(t, s)| t.value().map(|v| v * s))
                .sum()
        };
        share_row(
            Method::EqualErrors,
            EffectsCount::All,
            da,
            |j| s[j],
            |_| 1.0,
            zero,
            &mut out,
        );
        approx::assert_relative_eq!(effect(&out), da, max_relative = 1e-15);
        share_row(
            Method::EqualEffects,
            EffectsCount::Acting,
            da,
            |j| s[j],
            |_| 1.0,
            zero,
            &mut out,
        );
        approx::assert_relative_eq!(effect(&out), da, max_relative = 1e-15);
        assert_eq!(out[1], JointTolerance::Unconstrained);
        assert_eq!(out[3], JointTolerance::Unconstrained);
        share_row(
            Method::EqualEffects,
            EffectsCount::All,
            da,
            |j| s[j],
            |_| 1.0,
            zero,
            &mut out,
        );
        approx::assert_relative_eq!(effect(&out), da * 3.0 / 5.0, max_relative = 1e-15);
    }

    /// A row that holds only rounding noise leaves every coordinate unconstrained by either rule.
    #[test]
    fn rounding_noise_constrains_nothing() {
        let s = [3e-17, 1e-17];
        let zero = zero_threshold(3e-17);
        let mut out = [JointTolerance::Limited(1.0); 2];
        for m in [Method::EqualErrors, Method::EqualEffects] {
            share_row(
                m,
                EffectsCount::All,
                1e-3,
                |j| s[j],
                |_| 1.0,
                zero,
                &mut out,
            );
            assert_eq!(out, [JointTolerance::Unconstrained; 2], "{m:?}");
        }
    }

    /// Scale factors give joint `j` the error `c_j t`, and every row holds with equality.
    #[test]
    fn scale_factors_shape_equal_errors() {
        let s = [0.5, 0.25];
        let c = [1.0, 0.1];
        let mut out = [JointTolerance::Unconstrained; 2];
        let sum = share_row(
            Method::EqualErrors,
            EffectsCount::All,
            1e-3,
            |j| s[j],
            |j| c[j],
            zero_threshold(0.5),
            &mut out,
        );
        approx::assert_relative_eq!(sum, 0.525, max_relative = 1e-15);
        let (a, b) = (out[0].value().unwrap(), out[1].value().unwrap());
        approx::assert_relative_eq!(b / a, 0.1, max_relative = 1e-15);
        approx::assert_relative_eq!(a * s[0] + b * s[1], 1e-3, max_relative = 1e-15);
    }
}
