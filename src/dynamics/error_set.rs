//! Parameter errors for dynamics: MD-type errors (`link3.mass: 1%`) and geometric and joint
//! errors (`joint2.q: 0.01 deg`, `joint2.origin.z: 0.5 mm`) in one set, and the torque errors
//! they cause together (the seed's eq. 37-39: `E_ydQk = [E_yQk; E_MDQk]`).
//!
//! - [`ErrorSet`]: the two kinds, validated and in SI (read from one YAML mapping at the entry,
//!   [`crate::config::inertial_file::error_set_from_yaml`]).
//! - [`torque_errors`]: linear (the MD sensitivities of [`super::inertial_errors`] and the
//!   analytic geometric ones of [`super::geometric_errors`], side by side), exact (the RNEA of
//!   the actual robot: perturbed inertials and geometry), worst case and RSS.
//! - [`joint_acceleration_error`]: `dq'' = -M^-1 dtau` and the tool acceleration error
//!   `J_t dq''` when the nominal torques drive the actual robot (eq. 39-40).

use super::inertial_errors::{self, TorqueErrors, perturbed_inertials};
use super::model::Model;
use super::parameters::{InertialError, InertialParameter};
use super::workspace::Workspace;
use crate::error::{Error, Result};
use crate::errors::ErrorModel;
use crate::errors::params::ParameterSet;
use crate::model::Chain;
use nalgebra::{DMatrix, DVector};

/// MD-type and geometric/joint errors together.
#[derive(Debug, Clone)]
pub struct ErrorSet {
    /// The MD-type errors (SI, signed).
    pub inertial: Vec<InertialError>,
    /// The error model of the chain (catalogue and factors).
    pub model: ErrorModel,
    /// The geometric and joint errors (signed values, SI; maybe empty).
    pub geometric: ParameterSet,
}

/// Whether `name` is an MD-type parameter name (`L.mass`, `L.com.*`, `L.inertia.*`).
pub fn is_inertial_name(name: &str) -> bool {
    name.ends_with(".mass") || name.contains(".com.") || name.contains(".inertia.")
}

impl ErrorSet {
    /// The parameters' names: the MD-type ones, then the geometric ones.
    pub fn names(&self) -> Vec<String> {
        let mut v: Vec<String> = self.inertial.iter().map(|e| e.parameter.name()).collect();
        v.extend(self.geometric.names(self.model.catalogue()));
        v
    }

    /// The number of parameters.
    pub fn len(&self) -> usize {
        self.inertial.len() + self.geometric.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The same errors scaled by `s` (the halving tests).
    pub fn scaled(&self, s: f64) -> Self {
        let mut e = self.clone();
        e.inertial.iter_mut().for_each(|x| x.value *= s);
        e.geometric.values.iter_mut().for_each(|x| *x *= s);
        e
    }

    /// The actual robot: `model` with the inertials and the geometry perturbed, exactly.
    ///
    /// # Errors
    /// A negative mass, a cancelled axis direction.
    pub fn actual_model(&self, chain: &Chain, model: &Model) -> Result<Model> {
        let base = if self.inertial.is_empty() {
            model.clone()
        } else {
            Model::with_link_inertials(chain, &perturbed_inertials(chain, &self.inertial)?)?
                .with_gravity(model.gravity())?
        };
        if self.geometric.is_empty() {
            return Ok(base);
        }
        super::geometric_errors::actual_model(&base, &self.model, &self.geometric)
    }
}

/// The torque errors of `errors` at the state `(q, qd, qdd)`: the sensitivities of the MD-type
/// and of the geometric parameters side by side, the linear, exact, worst-case and RSS errors
/// ([`TorqueErrors`]; units N m per kg, m, kg m^2, rad, or 1). `model` must be `chain`'s.
///
/// # Errors
/// As [`ErrorSet::actual_model`].
pub fn torque_errors(
    chain: &Chain,
    model: &Model,
    ws: &mut Workspace,
    state: [&[f64]; 3],
    errors: &ErrorSet,
) -> Result<TorqueErrors> {
    let params: Vec<InertialParameter> = errors
        .inertial
        .iter()
        .map(|e| e.parameter.clone())
        .collect();
    let md = inertial_errors::torque_sensitivity(chain, model, ws, state, &params);
    let geo = super::geometric_errors::torque_sensitivity(
        model,
        ws,
        &errors.model,
        &errors.geometric,
        state,
    );
    let n = model.dof();
    let mut sensitivity = DMatrix::zeros(n, errors.len());
    sensitivity.columns_mut(0, md.ncols()).copy_from(&md);
    sensitivity
        .columns_mut(md.ncols(), geo.ncols())
        .copy_from(&geo);
    let mut values: Vec<f64> = errors.inertial.iter().map(|e| e.value).collect();
    values.extend(&errors.geometric.values);
    let mut units: Vec<&'static str> = params.iter().map(|p| p.quantity.unit()).collect();
    units.extend(
        errors
            .geometric
            .units(errors.model.catalogue())
            .iter()
            .map(|u| u.si()),
    );
    let [q, qd, qdd] = state;
    let nominal = super::rnea(model, ws, q, qd, qdd).to_vec();
    let actual = errors.actual_model(chain, model)?;
    let mut wa = Workspace::new(&actual);
    let exact = super::rnea(&actual, &mut wa, q, qd, qdd)
        .iter()
        .zip(&nominal)
        .map(|(a, b)| a - b)
        .collect();
    let term = |i: usize, k: usize| sensitivity[(i, k)] * values[k];
    let p = values.len();
    let linear = (0..n).map(|i| (0..p).map(|k| term(i, k)).sum()).collect();
    let worst_case = (0..n)
        .map(|i| (0..p).map(|k| term(i, k).abs()).sum())
        .collect();
    let rss = (0..n)
        .map(|i| (0..p).map(|k| term(i, k).powi(2)).sum::<f64>().sqrt())
        .collect();
    Ok(TorqueErrors {
        parameters: errors.names(),
        units,
        values,
        sensitivity,
        linear,
        exact,
        worst_case,
        rss,
    })
}

/// The joint-acceleration error `dq'' = -M(q)^-1 dtau` (rad/s^2 or m/s^2) of the actual robot
/// under the nominal torques, to first order, and the tool acceleration error `J_t(q) dq''` it
/// causes (tool-point linear acceleration m/s^2, then angular rad/s^2, base axes): the seed's
/// eq. 39-40 at one state.
///
/// # Errors
/// [`Error::Dynamics`] when the mass matrix is not positive definite.
pub fn joint_acceleration_error(
    chain: &Chain,
    model: &Model,
    ws: &mut Workspace,
    q: &[f64],
    dtau: &[f64],
) -> Result<(Vec<f64>, [f64; 6])> {
    super::mass_matrix(model, ws, q);
    ws.factor.copy_from(&ws.mass);
    if super::crba::cholesky_in_place(&mut ws.factor).is_err() {
        return Err(Error::Dynamics(
            "the mass matrix is not positive definite at this configuration".into(),
        ));
    }
    let mut rhs: Vec<f64> = dtau.iter().map(|t| -t).collect();
    super::crba::cholesky_solve_in_place(&ws.factor, &mut rhs);
    let jt = crate::kinematics::jacobian::tool(chain, q);
    let t = jt * DVector::from_column_slice(&rhs);
    Ok((rhs, [t[0], t[1], t[2], t[3], t[4], t[5]]))
}
