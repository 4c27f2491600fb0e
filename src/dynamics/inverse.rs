//! The inverse problem for the mass distribution: from allowed torque errors per joint, the
//! allowed errors of the inertial (MD-type) parameters, by the one first-order rule of
//! [`crate::tolerance::share`] (the seed's inverse model, eq. 38-40, for the MD-type errors).
//!
//! To first order `|dtau_i| <= sum_k |dtau_i/dp_k| |dp_k|` (exact for mass and inertia errors,
//! whose torques are linear). With the allowed `|dtau_i| <= T_i`:
//!
//! * **equal errors**: every parameter the same error `c_k t`, `t = T_i / sum_k c_k |dtau_i/dp_k|`.
//!   Parameters of different units (kg, m, kg m^2) cannot share one number: give scale factors
//!   `c_k`, e.g. [`relative_scales`] (the nominal values: every parameter the same percentage);
//!   without them the parameters must all have the same unit.
//! * **equal effects**: every parameter the same share of the torque error,
//!   `|dp_k| = T_i / (N_i |dtau_i/dp_k|)`, `N_i` the number of parameters that move joint `i`
//!   ([`crate::tolerance::share::EffectsCount::Acting`]: most parameters never move a given
//!   joint's torque, see there); a parameter that does not is *unconstrained* by it.
//!
//! A sensitivity counts as zero at or below [`crate::tolerance::share::zero_threshold`] of the
//! largest of its joint's row (relative, and never below the absolute floor, so that a row of
//! rounding noise constrains nothing).
//!
//! For all joints at once, each parameter takes the smallest of its per-joint values. The result
//! holds at the state it was computed at; along a timed trajectory (issue 11) the smallest over the
//! samples holds everywhere.

use super::parameters::InertialParameter;
use crate::error::{Error, Result};
use crate::model::Chain;
use crate::tolerance::share::{EffectsCount, share_row, zero_threshold};
use crate::tolerance::{JointTolerance, Method};
use nalgebra::DMatrix;

/// Allowed errors of inertial parameters.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct AllowedInertialErrors {
    /// The rule used.
    pub method: Method,
    /// The parameters' names.
    pub parameters: Vec<String>,
    /// Their SI units.
    pub units: Vec<&'static str>,
    /// The allowed torque error of each joint (N m or N).
    pub allowed_torque: Vec<f64>,
    /// `per_joint[i][k]`: the allowed error of parameter `k` for joint `i`'s torque alone.
    pub per_joint: Vec<Vec<JointTolerance>>,
    /// The allowed error of each parameter for every joint at once (the smallest).
    pub combined: Vec<JointTolerance>,
}

/// The nominal values' magnitudes as equal-errors scale factors: every parameter the same
/// relative error.
///
/// # Errors
/// A parameter whose nominal value is 0 (no relative error can be taken of it), named.
pub fn relative_scales(chain: &Chain, parameters: &[InertialParameter]) -> Result<Vec<f64>> {
    parameters
        .iter()
        .map(|p| {
            let v = p.nominal(chain).abs();
            if v > 0.0 {
                Ok(v)
            } else {
                Err(Error::Tolerance(format!(
                    "{}: its nominal value is 0, so it has no relative error; leave it out or \
                     give scale factors",
                    p.name()
                )))
            }
        })
        .collect()
}

/// The allowed errors of the parameters whose torque sensitivities are `sensitivity` (n x P, from
/// [`super::inertial_errors::torque_sensitivity`]) for the allowed torque errors `allowed`.
///
/// # Errors
/// [`Error::Tolerance`] when `allowed` does not have one positive finite value per joint, the
/// scales are not one positive finite value per parameter, or equal errors would add different
/// units without scales.
///
/// # Example
/// ```
/// use chainacc::{dynamics::{self, inertial_errors, inverse, parameters::InertialParameter}, tolerance::Method, urdf};
/// let chain = urdf::load_chain("robots/puma560.urdf", &Default::default()).unwrap();
/// let model = dynamics::Model::new(&chain).unwrap();
/// let mut ws = dynamics::Workspace::new(&model);
/// let masses: Vec<_> = InertialParameter::all(&chain).into_iter()
///     .filter(|p| p.name().ends_with(".mass") && p.nominal(&chain) > 0.0).collect();
/// let q = [0.0, 0.8, 3.0, 0.0, 0.8, 0.0];
/// let s = inertial_errors::torque_sensitivity(&chain, &model, &mut ws, [&q, &[0.0; 6], &[0.0; 6]], &masses);
/// let a = inverse::allowed_inertial_errors(&s, &masses, &[1.0; 6], Method::EqualErrors, None).unwrap();
/// // One allowed mass error (kg) for every link, set by the joint that feels masses most.
/// let t = a.combined[0].value().unwrap();
/// assert!(a.combined.iter().all(|c| c.value() == Some(t)));
/// ```
pub fn allowed_inertial_errors(
    sensitivity: &DMatrix<f64>,
    parameters: &[InertialParameter],
    allowed: &[f64],
    method: Method,
    scales: Option<&[f64]>,
) -> Result<AllowedInertialErrors> {
    let (n, np) = (sensitivity.nrows(), sensitivity.ncols());
    if allowed.len() != n || allowed.iter().any(|a| !(a.is_finite() && *a > 0.0)) {
        return Err(Error::Tolerance(format!(
            "allowed torque errors: expected {n} positive finite values (N m or N, one per joint), \
             got {allowed:?}"
        )));
    }
    if parameters.len() != np {
        return Err(Error::Tolerance(format!(
            "{} parameters for {np} sensitivity columns",
            parameters.len()
        )));
    }
    let units: Vec<&'static str> = parameters.iter().map(|p| p.quantity.unit()).collect();
    let scales: Vec<f64> = match scales {
        Some(s) if s.len() != np || s.iter().any(|c| !(c.is_finite() && *c > 0.0)) => {
            return Err(Error::Tolerance(format!(
                "scale factors: expected {np} positive finite values, one per parameter"
            )));
        }
        Some(s) => s.to_vec(),
        None => {
            if method == Method::EqualErrors && units.iter().any(|u| *u != units[0]) {
                return Err(Error::Tolerance(
                    "equal errors would add kg, m and kg m^2: give scale factors (e.g. the \
                     nominal values, for equal relative errors) or use equal effects"
                        .into(),
                ));
            }
            vec![1.0; np]
        }
    };
    let per_joint: Vec<Vec<JointTolerance>> = (0..n)
        .map(|i| {
            let row: Vec<f64> = (0..np).map(|k| sensitivity[(i, k)].abs()).collect();
            let largest = row.iter().copied().fold(0.0, f64::max);
            let mut out = vec![JointTolerance::Unconstrained; np];
            share_row(
                method,
                EffectsCount::Acting,
                allowed[i],
                |k| row[k],
                |k| scales[k],
                zero_threshold(largest),
                &mut out,
            );
            out
        })
        .collect();
    let combined = (0..np)
        .map(|k| {
            per_joint
                .iter()
                .fold(JointTolerance::Unconstrained, |acc, row| acc.min(row[k]))
        })
        .collect();
    Ok(AllowedInertialErrors {
        method,
        parameters: parameters.iter().map(InertialParameter::name).collect(),
        units,
        allowed_torque: allowed.to_vec(),
        per_joint,
        combined,
    })
}
