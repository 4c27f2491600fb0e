//! The allowed inertial-parameter errors at one state, by both first-order rules, over the
//! parameters a user names or over every inertial parameter of the moving links: the choice of
//! parameters ([`selected_parameters`]) and the two methods ([`allowed_inertial_at`]) behind
//! `chainacc dynamics --allowed-torque`, for any front end (an analyze config key is still to
//! come).
//!
//! Equal errors are equal *relative* errors (each parameter's scale factor is its nominal value,
//! [`relative_scales`]), so a parameter of nominal value 0 has none and is left out.

use super::error_set::ErrorSet;
use super::inertial_errors::torque_sensitivity;
use super::inverse::{AllowedInertialErrors, allowed_inertial_errors, relative_scales};
use super::parameters::{InertiaEntry, InertialParameter, InertialQuantity};
use super::{Model, Workspace};
use crate::error::{Error, Result};
use crate::model::Chain;
use crate::tolerance::Method;

/// The allowed inertial errors by both methods at one state.
#[derive(Debug, Clone)]
pub struct AllowedInertialReport {
    /// The parameters' nominal values (SI), in the order of the methods' parameters.
    pub nominal: Vec<f64>,
    /// The parameters left out (nominal value 0: no relative error, so no equal errors).
    pub left_out: Vec<String>,
    /// The allowed errors by equal errors (scaled by the nominal values) and by equal effects.
    pub methods: Vec<AllowedInertialErrors>,
}

/// Whether the nominal value of `p` is 0 up to round-off (the products of inertia of a URDF
/// inertia rotated into the link frame): 1e-12 m for a centre of mass, 1e-12 times the link's
/// largest principal entry for an inertia entry.
fn negligible(chain: &Chain, p: &InertialParameter) -> bool {
    let v = p.nominal(chain).abs();
    match p.quantity {
        InertialQuantity::Mass => v == 0.0,
        InertialQuantity::Com(_) => v <= 1e-12,
        InertialQuantity::Inertia(_) => {
            let inertial = chain.links()[p.link].inertial.as_ref();
            let largest = [InertiaEntry::Ixx, InertiaEntry::Iyy, InertiaEntry::Izz]
                .map(|e| InertialQuantity::Inertia(e).of(inertial).abs())
                .into_iter()
                .fold(0.0, f64::max);
            v <= 1e-12 * largest
        }
    }
}

/// The parameters to allow errors of: the inertial parameters of `errors` (each once, in their
/// order) when given, else every inertial parameter of the moving links; split into those kept
/// and the names of those left out for a nominal value of 0 ([`negligible`]).
pub fn selected_parameters(
    chain: &Chain,
    errors: Option<&ErrorSet>,
) -> (Vec<InertialParameter>, Vec<String>) {
    let candidates: Vec<InertialParameter> = match errors {
        Some(e) => {
            let mut ps: Vec<InertialParameter> = Vec::new();
            for p in e.inertial.iter().map(|e| &e.parameter) {
                if !ps.contains(p) {
                    ps.push(p.clone());
                }
            }
            ps
        }
        None => InertialParameter::all(chain),
    };
    let (kept, zero): (Vec<_>, Vec<_>) =
        candidates.into_iter().partition(|p| !negligible(chain, p));
    (kept, zero.iter().map(InertialParameter::name).collect())
}

/// The allowed inertial-parameter errors at `state` (`q`, `q'`, `q''`, rad or m and their rates)
/// for the allowed torque errors `allowed` (N m or N per joint), by equal errors (the same
/// relative error of every parameter) and by equal effects, over [`selected_parameters`].
///
/// # Errors
/// [`Error::InvalidInput`] when no parameter with a nonzero nominal value is left, or from
/// [`allowed_inertial_errors`] (a wrong number of allowed torques, a non-positive one).
pub fn allowed_inertial_at(
    chain: &Chain,
    model: &Model,
    ws: &mut Workspace,
    state: [&[f64]; 3],
    allowed: &[f64],
    errors: Option<&ErrorSet>,
) -> Result<AllowedInertialReport> {
    let (parameters, left_out) = selected_parameters(chain, errors);
    if parameters.is_empty() {
        return Err(Error::InvalidInput(format!(
            "no inertial parameter with a nonzero nominal value to allow errors of{}",
            if errors.is_some() {
                " among the given parameter errors (name some like `link3.mass: 1%`)"
            } else {
                ""
            }
        )));
    }
    let scales = relative_scales(chain, &parameters)?;
    let s = torque_sensitivity(chain, model, ws, state, &parameters);
    let methods: Vec<AllowedInertialErrors> = [Method::EqualErrors, Method::EqualEffects]
        .into_iter()
        .map(|m| allowed_inertial_errors(&s, &parameters, allowed, m, Some(&scales)))
        .collect::<Result<_>>()?;
    Ok(AllowedInertialReport {
        nominal: parameters.iter().map(|p| p.nominal(chain)).collect(),
        left_out,
        methods,
    })
}
