//! Statistical tolerances: the standard deviations of the parameter errors for which the tool stays
//! within its allowed errors with a given probability (say 99.73 %), and their Monte Carlo check.
//!
//! # The analytic model
//! With independent errors `e_j ~ N(0, sigma_j^2)`, the first-order pose error `y = E e` is
//! Gaussian with covariance `E diag(sigma^2) E^T` (the probabilistic tolerance volume of Lee and
//! Woo, 1988). Row `a` has the standard deviation `s_a = sqrt(sum_j E_aj^2 sigma_j^2)` and stays
//! within `|y_a| <= da_a` with the probability `2 Phi(da_a / s_a) - 1`, exactly (to first order).
//! The sigmas have a shape `sigma_j = t w_j`, from the one sharing rule
//! ([`crate::tolerance::share`]): equal errors, `w_j = 1` (parameters of one kind of unit) or
//! `w_j` the given weights (scale factors); equal effects, `w_j = 1 / max_a (|E_aj| / da_a)`
//! (every parameter's largest normalised effect the same: the shape of the equal-effects allowed
//! errors of [`crate::errors::inverse::allowed_errors`]). The scale `t` is the largest that meets
//! the target:
//! - **per row**: every limited row on its own with probability `p`: `da_a / s_a >= z`,
//!   `z = Phi^-1((1 + p) / 2)` (3.0 for 99.73 %);
//! - **all rows jointly**: the rows of `y` are correlated and the probability of the box has no
//!   closed form; by Sidak's inequality (1967), for a centred Gaussian
//!   `P(all |y_a| <= da_a) >= prod_a P(|y_a| <= da_a)`. The scale is the largest for which that
//!   product reaches `p` (found by bisection: it lies between the scale that gives each of the `k`
//!   rows `p^(1/k)` and the per-row scale), so at least `p` of the tool poses hold every row at
//!   once (exactly `p` when the rows are independent, conservative otherwise).
//!   [`Statistical::joint_probability_bound`] is that product at the result.
//!
//! Beside them: the worst-case tolerances of the same shape (`sum_j |E_aj| w_j t <= da_a`), and
//! how much larger the statistical `3 sigma` is than the worst-case bound.
//!
//! [`monte_carlo`] draws the errors and evaluates the exact pose error of the actual chain (the
//! joint values alone are also what [`crate::tolerance::yield_mc`] samples).

use crate::error::{Error, Result};
use crate::errors::direct::exact_error;
use crate::errors::params::{ParamUnit, ParameterSet};
use crate::errors::transfer::{ErrorModel, Workspace};
use crate::tolerance::{Allowed, Method, Row};
use nalgebra::Matrix6xX;
use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};
use rand_pcg::Pcg64Dxsm;
use rayon::prelude::*;

/// One limited row at the result.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RowStatistic {
    /// The row.
    pub row: Row,
    /// Its allowed error (m or rad).
    pub allowed: f64,
    /// Its standard deviation at the result (m or rad).
    pub sigma: f64,
    /// `P(|y_a| <= da_a) = 2 Phi(da_a / sigma) - 1`.
    pub probability: f64,
}

/// Statistical tolerances (see the module documentation).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Statistical {
    /// The target probability `p`.
    pub probability: f64,
    /// Whether `p` is for all rows jointly (else for each row on its own).
    pub jointly: bool,
    /// `z`: the binding row's limit is `z` of its standard deviations.
    pub z: f64,
    /// The standard deviation of each parameter (SI); `None` for a parameter that moves no
    /// limited row.
    pub sigma: Vec<Option<f64>>,
    /// Each limited row at the result.
    pub rows: Vec<RowStatistic>,
    /// `prod_a P(|y_a| <= da_a)`: a lower bound of the joint probability (Sidak).
    pub joint_probability_bound: f64,
    /// The worst-case (first-order) tolerances of the same shape.
    pub worst_case: Vec<Option<f64>>,
    /// `3 sigma_j / worst_case_j` (the same for every parameter): how much larger a `3 sigma`
    /// statistical tolerance is than the worst-case one.
    pub ratio: f64,
}

/// The standard normal distribution function `Phi(x)`.
pub fn normal_cdf(x: f64) -> f64 {
    0.5 * libm::erfc(-x / std::f64::consts::SQRT_2)
}

/// `Phi^-1(p)` for `p` in `(0, 1)`, by bisection on [`normal_cdf`] to rounding (`x` in
/// `[-40, 40]`).
pub fn normal_quantile(p: f64) -> f64 {
    let (mut lo, mut hi) = (-40.0f64, 40.0f64);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if normal_cdf(mid) < p {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo <= 4.0 * f64::EPSILON * mid.abs().max(1.0) {
            break;
        }
    }
    0.5 * (lo + hi)
}

/// The statistical tolerances of the parameters of `e` for the probability `p`.
///
/// # Errors
/// [`Error::InvalidInput`] for `p` outside `(0, 1)`, weights of the wrong length or sign;
/// [`Error::Tolerance`] for equal errors over lengths and angles without weights, or when no
/// parameter moves a limited row.
///
/// `weights` are the scale factors of equal errors (as for the joint tolerances, equal effects
/// does not use them).
///
/// # Example
/// One row, two equal parameters: `sigma = da / (3 sqrt 2)` for 99.73 %.
/// ```
/// use chainacc::errors::{params::ParamUnit, statistical::statistical};
/// use chainacc::tolerance::{Allowed, Method, Row};
/// use nalgebra::Matrix6xX;
/// let e = Matrix6xX::from_column_slice(&[1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
/// let allowed = Allowed::from_rows([(Row::X, 1e-3)]).unwrap();
/// let s = statistical(&e, &[ParamUnit::Length; 2], &allowed, 0.9973, Method::EqualErrors, None, true).unwrap();
/// approx::assert_relative_eq!(s.sigma[0].unwrap(), 1e-3 / (3.0 * 2f64.sqrt()), max_relative = 1e-3);
/// // Worst case: 0.5 mm each; 3 sigma = 0.707 mm each.
/// approx::assert_relative_eq!(s.ratio, 2f64.sqrt(), max_relative = 1e-3);
/// ```
pub fn statistical(
    e: &Matrix6xX<f64>,
    units: &[ParamUnit],
    allowed: &Allowed,
    p: f64,
    method: Method,
    weights: Option<&[f64]>,
    jointly: bool,
) -> Result<Statistical> {
    if !(p > 0.0 && p < 1.0) {
        return Err(Error::InvalidInput(format!(
            "the probability must be between 0 and 1 (exclusive), got {p}"
        )));
    }
    let n = e.ncols();
    let rows: Vec<(Row, f64)> = allowed.iter().collect();
    let (w, moves) = shape_weights(e, units, allowed, &rows, method, weights)?;
    let row_sigma = |a: usize, t: f64| -> f64 {
        (0..n)
            .map(|j| (e[(a, j)] * w[j] * t).powi(2))
            .sum::<f64>()
            .sqrt()
    };
    // (allowed, standard deviation at scale 1) of the rows that some parameter moves.
    let sigmas: Vec<(f64, f64)> = rows
        .iter()
        .map(|&(r, da)| (da, row_sigma(r.index(), 1.0)))
        .filter(|(_, s)| *s > 0.0)
        .collect();
    let t = scale(&sigmas, p, jointly);
    // The binding row's limit in its standard deviations.
    let z = sigmas
        .iter()
        .map(|(da, s)| da / (s * t))
        .fold(f64::INFINITY, f64::min);
    let stats: Vec<RowStatistic> = rows
        .iter()
        .map(|&(row, da)| {
            let sigma = row_sigma(row.index(), t);
            let probability = if sigma > 0.0 {
                2.0 * normal_cdf(da / sigma) - 1.0
            } else {
                1.0
            };
            RowStatistic {
                row,
                allowed: da,
                sigma,
                probability,
            }
        })
        .collect();
    let t_wc = rows
        .iter()
        .filter_map(|&(r, da)| {
            let s: f64 = (0..n).map(|j| e[(r.index(), j)].abs() * w[j]).sum();
            (s > 0.0).then(|| da / s)
        })
        .fold(f64::INFINITY, f64::min);
    let pick = |scale: f64| -> Vec<Option<f64>> {
        (0..n).map(|j| moves[j].then(|| w[j] * scale)).collect()
    };
    Ok(Statistical {
        probability: p,
        jointly,
        z,
        sigma: pick(t),
        joint_probability_bound: stats.iter().map(|s| s.probability).product(),
        rows: stats,
        worst_case: pick(t_wc),
        ratio: 3.0 * t / t_wc,
    })
}

/// The shape `w` of the sigmas (0 for a parameter that moves no limited row) and which
/// parameters move some row.
fn shape_weights(
    e: &Matrix6xX<f64>,
    units: &[ParamUnit],
    allowed: &Allowed,
    rows: &[(Row, f64)],
    method: Method,
    weights: Option<&[f64]>,
) -> Result<(Vec<f64>, Vec<bool>)> {
    let n = e.ncols();
    // |E_aj| / da_a; which parameters move some row is the allocation's rule (the coefficients
    // relative to their row's allowed error, zero at or below ZERO_SENSITIVITY of the largest).
    let norm = |r: &(Row, f64), j: usize| e[(r.0.index(), j)].abs() / r.1;
    let moves = crate::errors::inverse::constraints(e, allowed)?.constrained();
    if !moves.iter().any(|&m| m) {
        return Err(Error::Tolerance(
            "no parameter moves a limited row: there is nothing to tolerance".into(),
        ));
    }
    let w: Vec<f64> = match (method, weights) {
        (Method::EqualErrors, None) => {
            if crate::errors::inverse::mixes(units) {
                return Err(Error::Tolerance(
                    "equal standard deviations over lengths and angles would add m and rad: use \
                     equal effects or weights"
                        .into(),
                ));
            }
            vec![1.0; n]
        }
        (Method::EqualEffects, _) => (0..n)
            .map(|j| {
                let m = rows.iter().map(|r| norm(r, j)).fold(0.0f64, f64::max);
                if m > 0.0 { 1.0 / m } else { 0.0 }
            })
            .collect(),
        (Method::EqualErrors, Some(w)) => {
            if w.len() != n || w.iter().any(|v| !(v.is_finite() && *v > 0.0)) {
                return Err(Error::InvalidInput(format!(
                    "{n} positive weights expected, got {} values",
                    w.len()
                )));
            }
            w.to_vec()
        }
    };
    let w = w
        .iter()
        .zip(&moves)
        .map(|(v, &m)| if m { *v } else { 0.0 })
        .collect();
    Ok((w, moves))
}

/// The scale `t` of the sigmas for the rows `(da_a, s_a)` (`s_a` at `t = 1`, positive): per row,
/// the largest with `2 Phi(da_a / (t s_a)) - 1 >= p` for every row; jointly, the largest with
/// the product of those probabilities `>= p` (Sidak).
fn scale(sigmas: &[(f64, f64)], p: f64, jointly: bool) -> f64 {
    let scale_for = |z: f64| {
        sigmas
            .iter()
            .map(|(da, s)| da / (z * s))
            .fold(f64::INFINITY, f64::min)
    };
    // Every row on its own at p: the per-row answer, and for the joint one an upper end (the
    // binding row alone already has probability p there).
    let per_row = scale_for(normal_quantile(0.5 * (1.0 + p)));
    if !jointly {
        return per_row;
    }
    let product = |t: f64| -> f64 {
        sigmas
            .iter()
            .map(|(da, s)| 2.0 * normal_cdf(da / (s * t)) - 1.0)
            .product()
    };
    // Each of the k rows at p^(1/k) is enough (the lower end); the product decreases with t.
    let k = sigmas.len() as f64;
    let mut lo = scale_for(normal_quantile(0.5 * (1.0 + p.powf(1.0 / k))));
    let mut hi = per_row;
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if product(mid) >= p {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo <= 1e-14 * hi {
            break;
        }
    }
    lo
}

/// A Monte Carlo yield of Gaussian parameter errors, on the exact pose error.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MonteCarlo {
    /// Samples drawn.
    pub samples: usize,
    /// The seed.
    pub seed: u64,
    /// Fraction of samples within each limited row.
    pub within: Vec<f64>,
    /// Fraction within every limited row at once.
    pub within_all: f64,
    /// The binomial standard error of `within_all`.
    pub standard_error: f64,
}

/// Samples per chunk; each chunk has its own generator, seeded from `(seed, chunk)`, so the result
/// does not depend on the number of threads.
const CHUNK: usize = 4096;

/// The yield of errors `e_j ~ N(0, sigma_j^2)` of `set`'s parameters (`sigma[j]`, SI) at `q`:
/// the fraction of samples whose exact pose error stays within `allowed`.
///
/// # Errors
/// [`Error::InvalidInput`] for a `sigma` of the wrong length or negative, `samples == 0`, or joint
/// values of the wrong length.
pub fn monte_carlo(
    model: &ErrorModel,
    set: &ParameterSet,
    q: &[f64],
    sigma: &[f64],
    allowed: &Allowed,
    samples: usize,
    seed: u64,
) -> Result<MonteCarlo> {
    model.chain().check_joints(q)?;
    if sigma.len() != set.len() || sigma.iter().any(|s| !(s.is_finite() && *s >= 0.0)) {
        return Err(Error::InvalidInput(format!(
            "{} standard deviations (>= 0) expected",
            set.len()
        )));
    }
    if samples == 0 {
        return Err(Error::InvalidInput("at least one sample is needed".into()));
    }
    let columns = model.columns(set);
    let mut ws = Workspace::new(model);
    ws.update(model.chain(), q);
    let rows: Vec<(Row, f64)> = allowed.iter().collect();
    let k = rows.len();
    let counts: Vec<Vec<usize>> = (0..samples.div_ceil(CHUNK))
        .into_par_iter()
        .map(|c| -> Result<Vec<usize>> {
            let mut rng =
                Pcg64Dxsm::seed_from_u64(seed ^ (c as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15));
            let mut values = vec![0.0; set.len()];
            let mut count = vec![0usize; k + 1];
            for _ in (c * CHUNK)..((c + 1) * CHUNK).min(samples) {
                for (v, s) in values.iter_mut().zip(sigma) {
                    let z: f64 = StandardNormal.sample(&mut rng);
                    *v = s * z;
                }
                let err = exact_error(model, &ws, &columns, &values)?;
                let mut all = true;
                for (r, (row, da)) in rows.iter().enumerate() {
                    let ok = err[row.index()].abs() <= *da;
                    count[r] += usize::from(ok);
                    all &= ok;
                }
                count[k] += usize::from(all);
            }
            Ok(count)
        })
        .collect::<Result<Vec<_>>>()?;
    let total = counts.iter().fold(vec![0usize; k + 1], |mut acc, c| {
        acc.iter_mut().zip(c).for_each(|(a, b)| *a += b);
        acc
    });
    let frac = |c: usize| c as f64 / samples as f64;
    let within_all = frac(total[k]);
    Ok(MonteCarlo {
        samples,
        seed,
        within: total[..k].iter().map(|&c| frac(c)).collect(),
        within_all,
        standard_error: (within_all * (1.0 - within_all) / samples as f64).sqrt(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_functions() {
        approx::assert_relative_eq!(normal_cdf(0.0), 0.5, epsilon = 1e-16);
        approx::assert_relative_eq!(normal_cdf(3.0), 0.998_650_101_968_369_9, epsilon = 1e-15);
        approx::assert_relative_eq!(normal_quantile(0.5 * (1.0 + 0.9973)), 3.0, epsilon = 1e-3);
        approx::assert_relative_eq!(
            normal_quantile(0.975),
            1.959_963_984_540_054,
            epsilon = 1e-12
        );
        approx::assert_relative_eq!(normal_quantile(normal_cdf(-5.5)), -5.5, epsilon = 1e-9);
    }
}
