//! Tolerances that really hold: the largest scale of a joint-error allocation for which the
//! whole-box worst case stays within the allowed errors, found by bisection.
//!
//! The paper's eq. 16 is a first-order rule, and its own Table 3 shows corners outside the limits.
//! For an allocation `c` (all ones for equal errors, or any other per-joint shape) this module
//! finds the largest `s` with every error over the box `q +/- s c` within the allowed ones, in two
//! senses:
//!
//! * **sampled**: the worst case found by [`crate::tolerance::worst_case`] (all corners plus a local search of
//!   edges and interior) stays within the limits; for the paper's point this is the corner answer
//!   (x 0.259122, y 0.512258, z 0.321482 deg);
//! * **proven**: the second-order upper bound stays within the limits, so the tolerance holds
//!   everywhere in the box, not only where it was sampled.
//!
//! Scales are in the allocation's units (rad per unit of `c`, or m for prismatic joints).

use crate::kinematics::jacobian;
use crate::model::Chain;
use crate::tolerance::share::rounded_to_zero;
use crate::tolerance::spec::{Allowed, Row};
use crate::tolerance::worst_case::{ErrorMeasure, WorstCaseOptions, bounds, sampled_error};
use rayon::prelude::*;

/// The largest scales of one allocation, by three criteria.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Scales {
    /// First order (the paper's eq. 16 when `c` is all ones): `da / sum_j |d a / d q_j| c_j`.
    pub first_order: f64,
    /// The largest scale whose sampled whole-box worst case is within the limits.
    pub sampled: f64,
    /// The largest scale whose proven bound is within the limits.
    pub proven: f64,
}

/// Certified scales per limited row and for all rows at once.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Certified {
    /// The allocation shape `c` (per joint): joint `j` is allowed `s c_j`.
    pub shape: Vec<f64>,
    /// The limited rows, in the order of `axes`.
    pub rows: Vec<Row>,
    /// One entry per limited row.
    pub axes: Vec<Scales>,
    /// Every row at once.
    pub all: Scales,
}

impl Certified {
    /// The joint errors at scale `s`: `s c_j` per joint (rad or m).
    pub fn shape_at(&self, s: f64) -> Vec<f64> {
        self.shape.iter().map(|c| c * s).collect()
    }

    /// The scales of `row`, if it is limited.
    pub fn row(&self, row: Row) -> Option<&Scales> {
        self.rows
            .iter()
            .position(|r| *r == row)
            .map(|i| &self.axes[i])
    }
}

/// Options of the bisection.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CertifyOptions {
    /// Relative width at which the bisection stops. Default `1e-9`.
    pub relative_tolerance: f64,
    /// The local search of the worst case.
    pub worst_case: WorstCaseOptions,
}

impl Default for CertifyOptions {
    fn default() -> Self {
        Self {
            relative_tolerance: 1e-9,
            worst_case: WorstCaseOptions::default(),
        }
    }
}

/// Which criterion a bisection uses.
#[derive(Clone, Copy)]
enum Criterion {
    Sampled,
    Proven,
}

/// Certified scales of the allocation `shape` at `q`, for every limited row of `allowed` and for
/// all of them at once.
///
/// # Arguments
/// `q` has one value per joint (rad or m) and `shape` one positive, finite value per joint: not
/// checked here.
///
/// # Example
/// ```
/// use chainacc::{tolerance::{certify, Allowed, Row}, urdf};
/// let chain = urdf::load_chain("robots/rrr.urdf", &Default::default()).unwrap();
/// let q: Vec<f64> = [15.123148, 36.939668, -78.679049f64].iter().map(|d| d.to_radians()).collect();
/// let allowed = Allowed::new(0.0075, 0.0075, 0.0125).unwrap();
/// let c = certify::certify(&chain, &q, &[1.0; 3], &allowed, &Default::default());
/// let z = c.row(Row::Z).unwrap();
/// approx::assert_relative_eq!(z.sampled.to_degrees(), 0.321482, epsilon = 1e-5);
/// assert!(z.proven <= z.sampled && z.sampled < z.first_order);
/// ```
pub fn certify(
    chain: &Chain,
    q: &[f64],
    shape: &[f64],
    allowed: &Allowed,
    options: &CertifyOptions,
) -> Certified {
    let jt = jacobian::tool(chain, q);
    let first: Vec<f64> = allowed
        .iter()
        .map(|(r, da)| {
            // Coefficients at rounding level are zero, as for the first-order rule.
            let sum: f64 = (0..chain.dof())
                .map(|j| rounded_to_zero(jt[(r.index(), j)].abs()))
                .zip(shape)
                .filter(|(a, _)| *a > 0.0)
                .map(|(a, c)| a * c)
                .sum();
            if sum > 0.0 { da / sum } else { f64::INFINITY }
        })
        .collect();
    let rows: Vec<(Row, f64)> = allowed.iter().collect();
    let dq_at = |s: f64| -> Vec<f64> { shape.iter().map(|c| c * s).collect() };
    // The largest ratio of worst error to allowed error over the rows of `set`: fits when <= 1.
    let ratio = |set: &[usize], crit: Criterion, s: f64| -> f64 {
        let dq = dq_at(s);
        let mut r: f64 = 0.0;
        match crit {
            Criterion::Proven => {
                let b = bounds(chain, q, &dq);
                for &k in set {
                    r = r.max(b.row(rows[k].0) / rows[k].1);
                }
            }
            Criterion::Sampled => {
                for &k in set {
                    let m = ErrorMeasure::Row(rows[k].0);
                    let (e, _, _) = sampled_error(chain, q, &dq, m, &options.worst_case);
                    r = r.max(e / rows[k].1);
                }
            }
        }
        r
    };
    let scales_of = |set: &[usize], crit: Criterion| -> f64 {
        let start = set.iter().map(|&k| first[k]).fold(f64::INFINITY, f64::min);
        let start = if start.is_finite() { start } else { 1.0 };
        bisect(start, options.relative_tolerance, |s| ratio(set, crit, s))
    };
    // The rows and the two criteria are independent searches: in parallel, collected in order,
    // so the result does not depend on the number of threads.
    let both = |set: &[usize]| {
        rayon::join(
            || scales_of(set, Criterion::Sampled),
            || scales_of(set, Criterion::Proven),
        )
    };
    let every: Vec<usize> = (0..rows.len()).collect();
    let (axes, all) = rayon::join(
        || {
            (0..rows.len())
                .into_par_iter()
                .map(|k| {
                    let (sampled, proven) = both(&[k]);
                    Scales {
                        first_order: first[k],
                        sampled,
                        proven,
                    }
                })
                .collect()
        },
        || {
            let (sampled, proven) = both(&every);
            Scales {
                first_order: first.iter().copied().fold(f64::INFINITY, f64::min),
                sampled,
                proven,
            }
        },
    );
    Certified {
        shape: shape.to_vec(),
        rows: allowed.rows().to_vec(),
        axes,
        all,
    }
}

/// The largest `s` with `ratio(s) <= 1`, assuming the ratio grows with `s` (nested boxes) from
/// `ratio(0) = 0`; `start` is a first guess. An axis that no joint moves fits at every scale: the
/// result is infinite.
///
/// Bracketing root finding on `ratio(s) - 1` by the Illinois variant of false position, which
/// keeps the bracket `[lo, hi]` (`lo` fits, `hi` does not) and converges superlinearly on the
/// smooth pieces of the worst case; a step that would not shrink the bracket falls back to
/// bisection. The returned `lo` always fits.
fn bisect(start: f64, rel: f64, mut ratio: impl FnMut(f64) -> f64) -> f64 {
    let (mut lo, mut glo) = (0.0, -1.0);
    let mut hi = start;
    let mut ghi = ratio(hi) - 1.0;
    let mut grown = 0;
    while ghi <= 0.0 {
        (lo, glo) = (hi, ghi);
        hi *= 2.0;
        ghi = ratio(hi) - 1.0;
        grown += 1;
        if grown > 60 || !hi.is_finite() {
            return f64::INFINITY;
        }
    }
    let mut side = 0i8; // which end was kept last time (-1 lo, +1 hi), for the Illinois halving
    for _ in 0..200 {
        if hi - lo <= rel * hi {
            break;
        }
        let mut x = hi - ghi * (hi - lo) / (ghi - glo);
        if x <= lo || x >= hi || !x.is_finite() {
            x = 0.5 * (lo + hi);
        }
        let gx = ratio(x) - 1.0;
        if gx <= 0.0 {
            (lo, glo) = (x, gx);
            if side == -1 {
                ghi *= 0.5;
            }
            side = -1;
        } else {
            (hi, ghi) = (x, gx);
            if side == 1 {
                glo *= 0.5;
            }
            side = 1;
        }
    }
    lo
}
