//! Torque errors caused by MD-type (mass distribution) errors, direct model (the seed's eq. 28
//! and 36-37 for the mass-distribution part).
//!
//! Link `L` (pose `(R, p)` in its body's frame, inertial `(m, c, I_c)` in its link frame) adds to
//! its body's parameters `m`, `h = m c_b` and `I_o = R I_c R^T + m (|c_b|^2 1 - c_b c_b^T)`, with
//! `c_b = R c + p`. The torque `tau = Y pi` is linear in the body parameters `pi`, so
//!
//! - a mass or an inertia error changes `pi` linearly: the linear torque error
//!   `dtau = Y dpi/dp dp` **is exact** (for any combination of mass and inertia errors);
//! - a centre-of-mass error changes `I_o` quadratically (and `h` bilinearly with a mass error):
//!   the linear error is first order, and the exact one (the perturbed model's torque minus the
//!   nominal one) differs from it by `O(dp^2)`.
//!
//! For errors given as bounds, the worst case is `sum_p |dtau/dp| |dp|`, and the RSS
//! `sqrt(sum_p (dtau/dp dp)^2)` the figure for independent errors.

use super::model::Model;
use super::parameters::{InertialError, InertialParameter, InertialQuantity};
use super::regressor::regressor;
use super::spatial::{PARAMETERS_PER_BODY, SpatialInertia};
use super::workspace::Workspace;
use crate::error::{Error, Result};
use crate::model::{Body, Chain, Inertial};
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

/// The derivative of the body parameters of `parameter`'s body with respect to it, at the
/// chain's nominal inertials (body frame, [`SpatialInertia`] layout).
pub fn body_parameter_derivative(chain: &Chain, parameter: &InertialParameter) -> SpatialInertia {
    let link = &chain.links()[parameter.link];
    let r = *link.pose.rotation.matrix();
    let (m, c) = match &link.inertial {
        Some(i) => (i.mass, i.com),
        None => (0.0, Vector3::zeros()),
    };
    let cb = r * c + link.pose.translation.vector;
    let parallel = |x: &Vector3<f64>| Matrix3::identity() * x.norm_squared() - x * x.transpose();
    match parameter.quantity {
        InertialQuantity::Mass => SpatialInertia {
            mass: 1.0,
            first_moment: cb,
            inertia: parallel(&cb),
        },
        InertialQuantity::Com(k) => {
            let u = r.column(k).into_owned();
            let d =
                Matrix3::identity() * (2.0 * cb.dot(&u)) - u * cb.transpose() - cb * u.transpose();
            SpatialInertia {
                mass: 0.0,
                first_moment: u * m,
                inertia: d * m,
            }
        }
        InertialQuantity::Inertia(e) => SpatialInertia {
            mass: 0.0,
            first_moment: Vector3::zeros(),
            inertia: r * e.unit() * r.transpose(),
        },
    }
}

/// The sensitivities `dtau_i / dp_k` (n x P: N m per kg, per m or per kg m^2) of the torques at
/// `(q, qd, qdd)` to the parameters `parameters`, at the nominal inertials.
pub fn torque_sensitivity(
    chain: &Chain,
    model: &Model,
    ws: &mut Workspace,
    state: [&[f64]; 3],
    parameters: &[InertialParameter],
) -> DMatrix<f64> {
    let y = regressor(model, ws, state[0], state[1], state[2]);
    let mut s = DMatrix::zeros(model.dof(), parameters.len());
    for (k, p) in parameters.iter().enumerate() {
        let Body::Joint(b) = chain.links()[p.link].body;
        let d = body_parameter_derivative(chain, p).to_parameters();
        let block = y.columns(PARAMETERS_PER_BODY * b, PARAMETERS_PER_BODY);
        s.set_column(k, &(block * DVector::from_column_slice(&d)));
    }
    s
}

/// The chain's link inertials with `errors` applied (several errors of one link add up).
///
/// # Errors
/// [`Error::Dynamics`] when an error makes a mass negative, naming the parameter.
pub fn perturbed_inertials(
    chain: &Chain,
    errors: &[InertialError],
) -> Result<Vec<Option<Inertial>>> {
    let mut out: Vec<Option<Inertial>> = chain.links().iter().map(|l| l.inertial).collect();
    for e in errors {
        let k = e.parameter.link;
        let i = e.parameter.quantity.apply(out[k], e.value);
        if i.mass < 0.0 {
            return Err(Error::Dynamics(format!(
                "{}: the error {} kg makes the mass of link '{}' negative ({} kg)",
                e.parameter.name(),
                e.value,
                e.parameter.link_name,
                i.mass
            )));
        }
        out[k] = Some(i);
    }
    Ok(out)
}

/// The torque errors of a set of MD-type errors at one state.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TorqueErrors {
    /// The parameters' names, in the order of the columns.
    pub parameters: Vec<String>,
    /// Their SI units (`kg`, `m`, `kg m^2`).
    pub units: Vec<&'static str>,
    /// Their errors (SI, signed).
    pub values: Vec<f64>,
    /// `dtau_i / dp_k` (n x P), N m (or N) per unit of each parameter.
    #[serde(skip)]
    pub sensitivity: DMatrix<f64>,
    /// The linear torque errors `sum_k dtau/dp_k dp_k` (N m or N): exact for mass and inertia
    /// errors, first order for centre-of-mass errors.
    pub linear: Vec<f64>,
    /// The exact torque errors: the torques of the perturbed model minus the nominal ones.
    pub exact: Vec<f64>,
    /// The worst case `sum_k |dtau/dp_k| |dp_k|` for errors bounded by `|dp_k|`.
    pub worst_case: Vec<f64>,
    /// The root sum of squares `sqrt(sum_k (dtau/dp_k dp_k)^2)`.
    pub rss: Vec<f64>,
}

/// The torque errors caused by `errors` at the state `(q, qd, qdd)` (see the module docs).
///
/// # Errors
/// As [`perturbed_inertials`].
///
/// # Example
/// A 1 % mass error of the PUMA 560's upper arm: linear and exact agree (torques are linear in the
/// masses).
/// ```
/// use chainacc::{config::inertial_file::errors_from_yaml, dynamics, urdf};
/// let chain = urdf::load_chain("robots/puma560.urdf", &Default::default()).unwrap();
/// let model = dynamics::Model::new(&chain).unwrap();
/// let mut ws = dynamics::Workspace::new(&model);
/// let errors = errors_from_yaml("link2.mass: 1%", "-", &chain).unwrap();
/// let z = [0.0; 6];
/// let t = dynamics::inertial_errors::torque_errors(&chain, &model, &mut ws, [&z, &z, &z], &errors).unwrap();
/// approx::assert_relative_eq!(t.linear[1], t.exact[1], epsilon = 1e-12);
/// assert!(t.linear[1] > 0.1);
/// ```
pub fn torque_errors(
    chain: &Chain,
    model: &Model,
    ws: &mut Workspace,
    state: [&[f64]; 3],
    errors: &[InertialError],
) -> Result<TorqueErrors> {
    let parameters: Vec<InertialParameter> = errors.iter().map(|e| e.parameter.clone()).collect();
    let values: Vec<f64> = errors.iter().map(|e| e.value).collect();
    let sensitivity = torque_sensitivity(chain, model, ws, state, &parameters);
    let perturbed = Model::with_link_inertials(chain, &perturbed_inertials(chain, errors)?)?;
    let nominal = Model::with_link_inertials(chain, &chain_inertials(chain))?;
    let dpi: Vec<f64> = perturbed
        .parameters()
        .iter()
        .zip(nominal.parameters())
        .map(|(a, b)| a - b)
        .collect();
    let y = regressor(model, ws, state[0], state[1], state[2]);
    let exact = (y * DVector::from_vec(dpi)).as_slice().to_vec();
    let n = model.dof();
    let term = |i: usize, k: usize| sensitivity[(i, k)] * values[k];
    let linear = (0..n)
        .map(|i| (0..values.len()).map(|k| term(i, k)).sum())
        .collect();
    let worst_case = (0..n)
        .map(|i| (0..values.len()).map(|k| term(i, k).abs()).sum())
        .collect();
    let rss = (0..n)
        .map(|i| {
            (0..values.len())
                .map(|k| term(i, k).powi(2))
                .sum::<f64>()
                .sqrt()
        })
        .collect();
    Ok(TorqueErrors {
        parameters: parameters.iter().map(InertialParameter::name).collect(),
        units: parameters.iter().map(|p| p.quantity.unit()).collect(),
        values,
        sensitivity,
        linear,
        exact,
        worst_case,
        rss,
    })
}

/// The chain's nominal link inertials.
fn chain_inertials(chain: &Chain) -> Vec<Option<Inertial>> {
    chain.links().iter().map(|l| l.inertial).collect()
}

/// The motion errors of MD-type errors at one state (the seed's eq. 39-40, at one state): the
/// actual robot (the perturbed model) driven by the nominal torques `tau(q, q', q'')` accelerates
/// by `q'' + dq''` instead of `q''`.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct AccelerationErrors {
    /// First order, `dq'' = -M(q)^-1 dtau` with `dtau` the linear torque errors (rad/s^2 or
    /// m/s^2).
    pub joint_linear: Vec<f64>,
    /// Exact: the perturbed model's forward dynamics under the nominal torques, minus `q''`.
    pub joint_exact: Vec<f64>,
    /// The tool's acceleration error `J_t dq''` of the exact joint errors (the velocity terms are
    /// the same at the same `q`, `q'`): tool-point linear acceleration (m/s^2), then angular
    /// (rad/s^2), base axes.
    pub tool: [f64; 6],
}

/// The joint and tool acceleration errors that `errors` cause at `(q, qd, qdd)` when the nominal
/// torques drive the actual robot. One state: along a timed trajectory (issue 11) this runs at
/// every sample, and the turning values (eq. 41) are the extremes over the samples.
///
/// # Errors
/// As [`perturbed_inertials`], and [`Error::Dynamics`] when a mass matrix is not positive
/// definite.
pub fn acceleration_errors(
    chain: &Chain,
    model: &Model,
    ws: &mut Workspace,
    state: [&[f64]; 3],
    errors: &[InertialError],
) -> Result<AccelerationErrors> {
    let [q, qd, qdd] = state;
    let linear = torque_errors(chain, model, ws, state, errors)?.linear;
    let tau = super::rnea(model, ws, q, qd, qdd).to_vec();
    let mut rhs: Vec<f64> = linear.iter().map(|t| -t).collect();
    super::mass_matrix(model, ws, q);
    ws.factor.copy_from(&ws.mass);
    if super::crba::cholesky_in_place(&mut ws.factor).is_err() {
        return Err(Error::Dynamics(
            "the mass matrix is not positive definite at this configuration".into(),
        ));
    }
    super::crba::cholesky_solve_in_place(&ws.factor, &mut rhs);
    let actual = Model::with_link_inertials(chain, &perturbed_inertials(chain, errors)?)?
        .with_gravity(model.gravity())?;
    let mut wa = Workspace::new(&actual);
    let exact: Vec<f64> = super::forward_dynamics(&actual, &mut wa, q, qd, &tau)?
        .iter()
        .zip(qdd)
        .map(|(a, b)| a - b)
        .collect();
    let jt = crate::kinematics::jacobian::tool(chain, q);
    let tool = jt * DVector::from_column_slice(&exact);
    Ok(AccelerationErrors {
        joint_linear: rhs,
        joint_exact: exact,
        tool: [tool[0], tool[1], tool[2], tool[3], tool[4], tool[5]],
    })
}
