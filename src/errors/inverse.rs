//! The inverse model (the seed's eq. 59): from the tool's pose error back to parameter errors.
//!
//! - [`min_norm`]: the parameter errors of least size that explain a measured pose error `y`,
//!   `e = E^+ y` by the singular value decomposition, with the rank and the condition number of
//!   `E`. `E` is rarely square or invertible (the seed writes `E^-1`): with more parameters than
//!   six rows the pseudo-inverse picks, among all the errors that explain `y`, the smallest.
//! - [`allowed_errors`]: from allowed pose errors (the named rows of [`crate::tolerance::Allowed`]),
//!   the allowed parameter errors by equal errors, equal effects or the optimal (largest box)
//!   allocation of [`crate::tolerance::allocation`], which the joint tolerances use: every row must
//!   hold to first order, `sum_j |E_aj| |e_j| <= da_a`.
//!
//! # Units
//! Lengths (m) and angles (rad) differ, so a "size" needs a scale. [`min_norm`] minimises
//! `sum_j (e_j / s_j)^2` for per-parameter scales `s_j` (1 in SI units when none are given) and
//! weighs the orientation rows by a length `L` (m per rad) against the position rows. Equal errors
//! on parameters of both kinds would add m and rad: it needs weights, like the joint tolerances'
//! scale factors; equal effects and the optimum do not depend on units.

use crate::error::{Error, Result};
use crate::errors::direct::PoseError;
use crate::errors::params::ParamUnit;
use crate::tolerance::Allowed;
use crate::tolerance::allocation::{self, Constraints};
use crate::tolerance::share::{EffectsCount, JointTolerance, Method, share_row, zero_threshold};
use nalgebra::{DMatrix, DVector, Matrix6xX, Vector6};

/// Singular values below this fraction of the largest count as zero (rank and pseudo-inverse).
pub const RANK_TOLERANCE: f64 = 1e-10;

/// The minimum-norm parameter errors that explain a measured pose error.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MinNorm {
    /// The parameter errors `e` (SI), one per column of `E`.
    pub errors: Vec<f64>,
    /// The rank of the weighted `E`.
    pub rank: usize,
    /// Its singular values, largest first (m per scale unit).
    pub singular_values: Vec<f64>,
    /// `sigma_max / sigma_min` over the singular values that count (`None` for rank 0).
    pub condition_number: Option<f64>,
    /// `y - E e`: what the parameters cannot explain (zero when `y` is in the range of `E`).
    pub residual: PoseError,
}

/// The minimum-norm solution `e = E^+ y` (see the module documentation).
///
/// # Arguments
/// * `e`: the transfer matrix (6 x N).
/// * `measured`: the pose error `[d; delta]` (m, rad).
/// * `scales`: `s_j > 0` per parameter (its unit), or `None` for all 1.
/// * `length`: `L > 0` (m per rad) weighing the orientation rows.
///
/// # Errors
/// [`Error::InvalidInput`] for scales of the wrong length or not positive, or `L <= 0`.
///
/// # Example
/// Two joints that turn the tool about the same axis share an orientation error equally:
/// ```
/// use chainacc::errors::inverse::min_norm;
/// use nalgebra::{Matrix6xX, Vector6};
/// let e = Matrix6xX::from_column_slice(&[0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]);
/// let m = min_norm(&e, &Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.002), None, 1.0).unwrap();
/// assert_eq!(m.rank, 1);
/// approx::assert_relative_eq!(m.errors.as_slice(), [0.001, 0.001].as_slice(), epsilon = 1e-15);
/// ```
pub fn min_norm(
    e: &Matrix6xX<f64>,
    measured: &Vector6<f64>,
    scales: Option<&[f64]>,
    length: f64,
) -> Result<MinNorm> {
    let n = e.ncols();
    let ones = vec![1.0; n];
    let s = scales.unwrap_or(&ones);
    if s.len() != n || s.iter().any(|v| !(v.is_finite() && *v > 0.0)) {
        return Err(Error::InvalidInput(format!(
            "min_norm: {n} positive scales expected, got {:?}",
            s
        )));
    }
    if !(length.is_finite() && length > 0.0) {
        return Err(Error::InvalidInput(format!(
            "min_norm: the length scale must be positive, got {length}"
        )));
    }
    let w = |r: usize| if r < 3 { 1.0 } else { length };
    let a = DMatrix::from_fn(6, n, |r, c| e[(r, c)] * w(r) * s[c]);
    let y = DVector::from_fn(6, |r, _| measured[r] * w(r));
    let svd = a.svd(true, true);
    let (u, vt) = match (&svd.u, &svd.v_t) {
        (Some(u), Some(vt)) => (u, vt),
        _ => return Err(Error::InvalidInput("min_norm: SVD failed".into())),
    };
    let sv = &svd.singular_values;
    let largest = sv.iter().fold(0.0f64, |m, v| m.max(*v));
    let cut = RANK_TOLERANCE * largest;
    let mut x = DVector::zeros(n);
    let mut rank = 0;
    let mut smallest = f64::INFINITY;
    for (k, &sk) in sv.iter().enumerate() {
        if sk > cut && sk > 0.0 {
            rank += 1;
            smallest = smallest.min(sk);
            let coef = u.column(k).dot(&y) / sk;
            x += vt.row(k).transpose() * coef;
        }
    }
    let errors: Vec<f64> = x.iter().zip(s).map(|(v, sj)| v * sj).collect();
    let explained = e * DVector::from_column_slice(&errors);
    let mut sorted: Vec<f64> = sv.iter().copied().collect();
    sorted.sort_by(|a, b| b.total_cmp(a));
    Ok(MinNorm {
        errors,
        rank,
        singular_values: sorted,
        condition_number: (rank > 0).then(|| largest / smallest),
        residual: PoseError(Vector6::from_fn(|r, _| measured[r] - explained[r])),
    })
}

/// How allowed errors are shared among the parameters: one of the two rules of the one sharing
/// rule ([`crate::tolerance::share`]), or the largest box
/// ([`crate::tolerance::allocation::optimal`]), which is an allocation, not a sharing rule.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Share {
    /// Equal errors (`w_j t` with weights) or equal effects (`da / (N |E_aj|)`, `N` all the
    /// parameters: [`crate::tolerance::share::EffectsCount::All`]).
    Rule(Method),
    /// The largest box of parameter errors ([`crate::tolerance::allocation::optimal`]).
    Optimal,
}

impl Share {
    /// Equal errors.
    pub const EQUAL_ERRORS: Share = Share::Rule(Method::EqualErrors);
    /// Equal effects.
    pub const EQUAL_EFFECTS: Share = Share::Rule(Method::EqualEffects);

    /// `equal-errors`, `equal-effects` or `optimal`.
    pub fn name(self) -> &'static str {
        match self {
            Share::Rule(m) => m.name(),
            Share::Optimal => "optimal",
        }
    }
}

impl serde::Serialize for Share {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

/// Allowed parameter errors by one rule.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct AllowedErrors {
    /// The rule.
    pub method: Share,
    /// The allowed `|e_j|` (SI); `None` for a parameter that moves no limited row (any error of
    /// it is allowed to first order).
    pub errors: Vec<Option<f64>>,
    /// `da_a - sum_j |E_aj| e_j` per limited row (`>= 0`).
    pub slacks: Vec<f64>,
    /// `sum_j ln e_j` over the constrained parameters.
    pub log_volume: f64,
}

/// The constraints `sum_j |E_aj| e_j <= da_a`, one per limited row of `allowed`.
///
/// # Errors
/// [`Error::InvalidInput`] for a matrix without columns or with entries that are not finite.
pub fn constraints(e: &Matrix6xX<f64>, allowed: &Allowed) -> Result<Constraints> {
    let mut c = Constraints::empty(e.ncols())?;
    for (row, da) in allowed.iter() {
        let coeffs: Vec<f64> = e.row(row.index()).iter().copied().collect();
        c = c.with_row(row.name(), coeffs, da)?;
    }
    Ok(c)
}

/// Allowed parameter errors for allowed pose errors, to first order (see the module
/// documentation).
///
/// # Arguments
/// * `e`: the transfer matrix; `units`: the parameters' units.
/// * `weights`: for equal errors, `w_j > 0` per parameter (`e_j = w_j t`); needed when lengths
///   and angles mix.
///
/// # Errors
/// [`Error::Tolerance`] for equal errors over lengths and angles without weights;
/// [`Error::InvalidInput`] for weights of the wrong length or sign; the conic solver's failure.
///
/// # Example
/// ```
/// use chainacc::{errors::{ErrorModel, ParameterSet, inverse::{self, Share}}, tolerance::Allowed, urdf};
/// let chain = urdf::load_chain("robots/rrr.urdf", &Default::default()).unwrap();
/// let model = ErrorModel::new(&chain).unwrap();
/// let cat = model.catalogue();
/// let names = ["joint2.origin.y", "joint2.origin.z", "joint3.origin.y"];
/// let idx: Vec<usize> = names.iter().map(|n| cat.index(n).unwrap()).collect();
/// let set = ParameterSet::with_values(cat, idx, vec![0.0; 3]).unwrap();
/// let e = model.transfer(&set, &[0.3, 0.6, -1.2]);
/// let allowed = Allowed::new(1e-3, 1e-3, 1e-3).unwrap();
/// let eq = inverse::allowed_errors(&e, &set.units(cat), &allowed, Share::EQUAL_ERRORS, None).unwrap();
/// let opt = inverse::allowed_errors(&e, &set.units(cat), &allowed, Share::Optimal, None).unwrap();
/// assert!(opt.log_volume >= eq.log_volume - 1e-9);
/// assert!(eq.slacks.iter().chain(&opt.slacks).all(|s| *s >= 0.0));
/// ```
pub fn allowed_errors(
    e: &Matrix6xX<f64>,
    units: &[ParamUnit],
    allowed: &Allowed,
    method: Share,
    weights: Option<&[f64]>,
) -> Result<AllowedErrors> {
    let c = constraints(e, allowed)?;
    let errors: Vec<Option<f64>> = match method {
        Share::Rule(Method::EqualErrors) => {
            let w = match weights {
                Some(w) => w.to_vec(),
                None => {
                    if mixes(units) {
                        return Err(Error::Tolerance(
                            "equal errors over lengths and angles would add m and rad: give \
                             per-parameter weights, or use equal effects or the optimal allocation"
                                .into(),
                        ));
                    }
                    vec![1.0; e.ncols()]
                }
            };
            allocation::weighted(&c, &w)?.dq
        }
        Share::Optimal => allocation::optimal(&c)?.dq,
        Share::Rule(Method::EqualEffects) => equal_effects(&c),
    };
    Ok(AllowedErrors {
        method,
        slacks: c.slacks(&errors),
        log_volume: allocation::box_log_volume(&errors),
        errors,
    })
}

/// Whether the units mix lengths with angles (directions count as angles).
pub fn mixes(units: &[ParamUnit]) -> bool {
    units.iter().any(|u| u.is_length()) && units.iter().any(|u| !u.is_length())
}

/// Equal effects for all rows at once by the one rule ([`crate::tolerance::share`], over all
/// `N` parameters, [`EffectsCount::All`]): per row `da / (N |A_aj|)` for the parameters that move
/// it (above the [`zero_threshold`] of the row's largest coefficient), the smallest over the rows.
fn equal_effects(c: &Constraints) -> Vec<Option<f64>> {
    let n = c.dof();
    let on = c.constrained();
    let mut combined = vec![JointTolerance::Unconstrained; n];
    let mut row_out = vec![JointTolerance::Unconstrained; n];
    for r in c.rows() {
        let largest = r.coeffs.iter().fold(0.0f64, |m, v| m.max(*v));
        share_row(
            Method::EqualEffects,
            EffectsCount::All,
            r.allowed,
            |j| r.coeffs[j],
            |_| 1.0,
            zero_threshold(largest),
            &mut row_out,
        );
        for (t, x) in combined.iter_mut().zip(&row_out) {
            *t = t.min(*x);
        }
    }
    combined
        .iter()
        .zip(&on)
        .map(|(t, &on)| if on { t.value() } else { None })
        .collect()
}
