//! Geometric errors at one configuration, as `chainacc errors` and the `geometric_errors:` section
//! of `analyze` report them: the direct model ([`crate::errors::direct`]), and with allowed errors
//! the allowed parameter errors by three rules, the statistical tolerances for a probability and
//! their Monte Carlo check; with a measured pose error, the minimum-norm parameter errors.

use crate::error::Result;
use crate::errors::direct::{Bound, Direct, PoseError};
use crate::errors::inverse::{self, AllowedErrors, MinNorm, Share};
use crate::errors::statistical::{self, MonteCarlo, Statistical};
use crate::errors::{ErrorModel, ParameterSet};
use crate::tolerance::Allowed;
use nalgebra::Vector6;

/// The default probability of the statistical tolerances: 99.73 % (three sigma of one row).
pub const DEFAULT_PROBABILITY: f64 = 0.9973;

/// What to compute besides the direct model.
#[derive(Debug, Clone, PartialEq)]
pub struct GeometricOptions {
    /// Allowed pose errors: allowed parameter errors and statistical tolerances for them.
    pub allowed: Option<Allowed>,
    /// The probability of the statistical tolerances (all limited rows at once).
    pub probability: f64,
    /// Monte Carlo samples of the statistical check (0: no check).
    pub samples: usize,
    /// The Monte Carlo seed.
    pub seed: u64,
    /// A measured pose error `[d; delta]` (m, rad) to explain by minimum-norm parameter errors.
    pub measured: Option<Vector6<f64>>,
}

impl Default for GeometricOptions {
    /// No allowed errors, 99.73 %, no Monte Carlo, seed 1, nothing measured.
    fn default() -> Self {
        Self {
            allowed: None,
            probability: DEFAULT_PROBABILITY,
            samples: 0,
            seed: 1,
            measured: None,
        }
    }
}

/// One rule of allowed parameter errors, or why it does not apply.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct AllowedEntry {
    /// The rule.
    pub method: Share,
    /// Its allowed errors, when it applies.
    pub result: Option<AllowedErrors>,
    /// Why it does not apply (equal errors over lengths and angles).
    pub note: Option<String>,
}

/// Geometric errors at one configuration.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct GeometricResult {
    /// The configuration (rad or m per coordinate).
    pub q: Vec<f64>,
    /// The direct model.
    pub direct: Direct,
    /// With allowed errors: equal errors, equal effects and the optimal allocation.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub allowed_errors: Vec<AllowedEntry>,
    /// With allowed errors: statistical tolerances, equal effects shape, all rows at once.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub statistical: Option<Statistical>,
    /// With allowed errors and samples: their Monte Carlo check on the exact model.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub monte_carlo: Option<MonteCarlo>,
    /// With a measured pose error: the minimum-norm parameter errors that explain it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub min_norm: Option<MinNorm>,
}

/// The geometric errors of `set` at `q` (see the module documentation).
///
/// # Errors
/// The direct model's errors; a statistical problem that cannot be posed (no parameter moves a
/// limited row); a Monte Carlo sample that breaks an axis direction.
///
/// # Example
/// ```
/// use chainacc::analysis::geometric::{geometric_at, GeometricOptions};
/// use chainacc::{config::params_file as file, errors::ErrorModel};
/// use chainacc::tolerance::Allowed;
/// let chain = chainacc::urdf::load_chain("robots/rrr.urdf", &Default::default()).unwrap();
/// let model = ErrorModel::new(&chain).unwrap();
/// let set = file::parse(model.catalogue(), "joint2.origin.z: 0.5 mm\njoint3.origin.y: -0.2 mm\n", "p.yaml").unwrap();
/// let opts = GeometricOptions { allowed: Some(Allowed::new(1e-3, 1e-3, 1e-3).unwrap()), ..Default::default() };
/// let g = geometric_at(&model, &set, &[0.3, 0.5, -1.0], &opts).unwrap();
/// assert_eq!(g.allowed_errors.len(), 3);
/// assert!(g.statistical.unwrap().ratio > 0.0);
/// ```
pub fn geometric_at(
    model: &ErrorModel,
    set: &ParameterSet,
    q: &[f64],
    opts: &GeometricOptions,
) -> Result<GeometricResult> {
    let direct = crate::errors::direct(model, set, q)?;
    let units = set.units(model.catalogue());
    let mut allowed_errors = Vec::new();
    let mut stat = None;
    let mut mc = None;
    if let Some(allowed) = &opts.allowed {
        for method in [Share::EQUAL_ERRORS, Share::EQUAL_EFFECTS, Share::Optimal] {
            let entry =
                match inverse::allowed_errors(&direct.transfer, &units, allowed, method, None) {
                    Ok(r) => AllowedEntry {
                        method,
                        result: Some(r),
                        note: None,
                    },
                    Err(crate::Error::Tolerance(m)) => AllowedEntry {
                        method,
                        result: None,
                        note: Some(m),
                    },
                    Err(e) => return Err(e),
                };
            allowed_errors.push(entry);
        }
        let s = statistical::statistical(
            &direct.transfer,
            &units,
            allowed,
            opts.probability,
            crate::tolerance::Method::EqualEffects,
            None,
            true,
        );
        match s {
            Ok(s) => {
                if opts.samples > 0 {
                    let sigma: Vec<f64> = s.sigma.iter().map(|v| v.unwrap_or(0.0)).collect();
                    mc = Some(statistical::monte_carlo(
                        model,
                        set,
                        q,
                        &sigma,
                        allowed,
                        opts.samples,
                        opts.seed,
                    )?);
                }
                stat = Some(s);
            }
            Err(crate::Error::Tolerance(_)) => {}
            Err(e) => return Err(e),
        }
    }
    let min_norm = opts
        .measured
        .map(|y| inverse::min_norm(&direct.transfer, &y, None, 1.0))
        .transpose()?;
    Ok(GeometricResult {
        q: q.to_vec(),
        direct,
        allowed_errors,
        statistical: stat,
        monte_carlo: mc,
        min_norm,
    })
}

/// The pose-error figures of one trajectory sample.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct GeometricSample {
    /// `E e`.
    pub linear: PoseError,
    /// The exact pose error.
    pub exact: PoseError,
    /// The worst case for the values taken as bounds.
    pub worst_case: Bound,
    /// Three standard deviations per row.
    pub three_sigma: PoseError,
    /// Three times the RMS of `|d|` and of `|delta|` (m, rad).
    pub three_sigma_norms: [f64; 2],
}

/// The pose-error figures of `set` at `q` (a trajectory sample).
///
/// # Errors
/// As [`crate::errors::direct()`].
pub fn geometric_sample(
    model: &ErrorModel,
    set: &ParameterSet,
    q: &[f64],
) -> Result<GeometricSample> {
    let d = crate::errors::direct(model, set, q)?;
    Ok(GeometricSample {
        linear: d.linear,
        exact: d.exact,
        worst_case: d.worst_case,
        three_sigma: d.three_sigma,
        three_sigma_norms: [3.0 * d.sigma_norms[0], 3.0 * d.sigma_norms[1]],
    })
}
