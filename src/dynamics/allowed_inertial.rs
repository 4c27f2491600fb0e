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
///
/// In JSON (SI): `allowed_torque` and `torque_units` per joint, the `parameters` (name, unit,
/// nominal), `left_out`, and per method (`equal_errors`, `equal_effects`) the allowed |error| of
/// each parameter (`values`, null: unconstrained) and the joint that sets it (`binding_joint`).
#[derive(Debug, Clone)]
pub struct AllowedInertialReport {
    /// The parameters' nominal values (SI), in the order of the methods' parameters.
    pub nominal: Vec<f64>,
    /// The parameters left out (nominal value 0: no relative error, so no equal errors).
    pub left_out: Vec<String>,
    /// The allowed errors by equal errors (scaled by the nominal values) and by equal effects.
    pub methods: Vec<AllowedInertialErrors>,
    /// The chain's joint names, base to tip (the joints the torques are of).
    pub joints: Vec<String>,
    /// Each joint's torque unit: `N m` (rotational) or `N` (prismatic).
    pub torque_units: Vec<&'static str>,
}

impl AllowedInertialReport {
    /// The joint whose allowed torque sets the combined value of parameter `k` by `method` (the
    /// smallest per-joint value), if any joint limits it.
    pub fn binding_joint(method: &AllowedInertialErrors, k: usize) -> Option<usize> {
        (0..method.per_joint.len())
            .filter_map(|i| method.per_joint[i][k].value().map(|v| (i, v)))
            .min_by(|x, y| x.1.total_cmp(&y.1))
            .map(|(i, _)| i)
    }

    /// The report as JSON (see the type's docs); null when there is no method.
    pub fn json(&self) -> serde_json::Value {
        use serde_json::json;
        let Some(first) = self.methods.first() else {
            return serde_json::Value::Null;
        };
        let parameters: Vec<serde_json::Value> = first
            .parameters
            .iter()
            .zip(&first.units)
            .zip(&self.nominal)
            .map(|((n, u), v)| json!({"name": n, "unit": u, "nominal": v}))
            .collect();
        let mut v = json!({
            "allowed_torque": first.allowed_torque,
            "torque_units": self.torque_units,
            "parameters": parameters,
            "left_out": self.left_out,
        });
        for a in &self.methods {
            let values: Vec<Option<f64>> = a.combined.iter().map(|c| c.value()).collect();
            let joints: Vec<Option<&str>> = (0..a.parameters.len())
                .map(|k| Self::binding_joint(a, k).map(|i| self.joints[i].as_str()))
                .collect();
            v[a.method.name().replace('-', "_")] =
                json!({"values": values, "binding_joint": joints});
        }
        v
    }
}

impl serde::Serialize for AllowedInertialReport {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        self.json().serialize(s)
    }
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
        joints: chain.joints().iter().map(|j| j.name.clone()).collect(),
        torque_units: chain
            .joints()
            .iter()
            .map(|j| if j.kind.is_rotational() { "N m" } else { "N" })
            .collect(),
    })
}
