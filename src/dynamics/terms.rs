//! Every term of the equations of motion `tau = M(q) q'' + c(q, q') + g(q)` at one state, for
//! reports and the command line.

use super::model::Model;
use super::workspace::Workspace;
use crate::error::Result;
use nalgebra::{DMatrix, DVector, Vector3};

/// The terms of the equations of motion at one state; SI units (N m or N per joint).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Terms {
    /// Joint values (rad or m).
    pub q: Vec<f64>,
    /// Joint rates (rad/s or m/s).
    pub qd: Vec<f64>,
    /// Joint accelerations (rad/s^2 or m/s^2).
    pub qdd: Vec<f64>,
    /// The gravity vector (m/s^2, base frame).
    pub gravity: Vector3<f64>,
    /// `tau = M q'' + c + g`, by RNEA.
    pub tau: Vec<f64>,
    /// `M(q) q''`.
    pub inertia_torque: Vec<f64>,
    /// `c(q, q') = C(q, q') q'`, Coriolis and centrifugal.
    pub coriolis: Vec<f64>,
    /// `g(q)`.
    pub gravity_torque: Vec<f64>,
    /// `M(q)` (n x n).
    #[serde(skip)]
    pub mass_matrix: DMatrix<f64>,
    /// `C(q, q')` (n x n), with `M' - 2C` skew-symmetric.
    #[serde(skip)]
    pub coriolis_matrix: DMatrix<f64>,
}

/// The [`Terms`] at `(q, qd, qdd)`.
///
/// # Errors
/// When a vector does not have one finite value per coordinate ([`Model::check`]).
pub fn terms(
    model: &Model,
    ws: &mut Workspace,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> Result<Terms> {
    model.check(&[("q", q), ("q'", qd), ("q''", qdd)])?;
    let tau = super::rnea(model, ws, q, qd, qdd).to_vec();
    let coriolis = super::velocity_torque(model, ws, q, qd).to_vec();
    let gravity_torque = super::gravity_torque(model, ws, q).to_vec();
    let mass_matrix = super::mass_matrix(model, ws, q).clone();
    let coriolis_matrix = super::coriolis_matrix(model, ws, q, qd).clone();
    let inertia_torque = (&mass_matrix * DVector::from_column_slice(qdd))
        .as_slice()
        .to_vec();
    Ok(Terms {
        q: q.to_vec(),
        qd: qd.to_vec(),
        qdd: qdd.to_vec(),
        gravity: model.gravity(),
        tau,
        inertia_torque,
        coriolis,
        gravity_torque,
        mass_matrix,
        coriolis_matrix,
    })
}
