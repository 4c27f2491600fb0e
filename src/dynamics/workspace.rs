//! Reusable buffers of the dynamics kernels, and the kinematics they share.
//!
//! Like [`crate::kinematics::jacobian::Workspace`] (and Pinocchio's `Data`): create one per model
//! (and per thread) with [`Workspace::new`]; every kernel then runs without heap allocation.

use super::local::LocalScratch;
use super::model::Model;
use super::spatial::{SpatialInertia, Wrench};
use crate::model::screw::{Pose, Screw};
use nalgebra::DMatrix;

/// The kinematics of every body at one `q`, base frame.
#[derive(Debug, Clone)]
pub(super) struct BodyKinematics {
    /// The body frames `T_i(q)`.
    pub poses: Vec<Pose>,
    /// The space-frame screw axes of the motions at `q` (the columns of the space Jacobian,
    /// `J_i = Ad_{exp([S_1] th_1) ... exp([S_{i-1}] th_{i-1})} S_i`).
    pub columns: Vec<Screw>,
    /// The bodies' spatial inertias about the base origin, base axes.
    pub inertias: Vec<SpatialInertia>,
}

/// The per-motion results of one Newton-Euler pass, base frame.
#[derive(Debug, Clone)]
pub(super) struct PassBuffers {
    /// The twist of every body (the velocity `u` of the pass).
    pub velocities: Vec<Screw>,
    /// The spatial acceleration of every body (gravity included as a base acceleration `-g`).
    pub accelerations: Vec<Screw>,
    /// The net wrench on every body, `F_i = G_i a_i + V_i x* G_i V_i`.
    pub wrenches: Vec<Wrench>,
    /// The torque (or force) of every motion's joint (N m or N).
    pub motion_torques: Vec<f64>,
    /// The generalised forces of the coordinates (N m or N).
    pub torques: Vec<f64>,
}

/// Work buffers for the dynamics kernels of one [`Model`].
#[derive(Debug, Clone)]
pub struct Workspace {
    /// The buffers of the inverse dynamics ([`super::local`]).
    pub(super) local: LocalScratch,
    pub(super) kin: BodyKinematics,
    pub(super) pass: PassBuffers,
    /// A unit coordinate vector (the Coriolis matrix's columns).
    pub(super) unit: Vec<f64>,
    /// `tau - c - g`, then `q''` (forward dynamics).
    pub(super) rhs: Vec<f64>,
    /// The mass matrix `M(q)` (n x n) of the last [`super::mass_matrix`].
    pub(super) mass: DMatrix<f64>,
    /// The Cholesky factor of `M` (forward dynamics).
    pub(super) factor: DMatrix<f64>,
    /// The Coriolis matrix `C(q, q')` of the last [`super::coriolis_matrix`].
    pub(super) coriolis: DMatrix<f64>,
    /// The regressor `Y` (n x 10 bodies) of the last [`super::regressor`].
    pub(super) regressor: DMatrix<f64>,
}

impl Workspace {
    /// Buffers sized for `model`.
    pub fn new(model: &Model) -> Self {
        let (n, nm) = (model.dof(), model.motions());
        let zero = Screw::prismatic(nalgebra::Vector3::zeros());
        Self {
            local: LocalScratch::new(nm),
            kin: BodyKinematics {
                poses: model.homes().to_vec(),
                columns: vec![zero; nm],
                inertias: vec![SpatialInertia::zero(); nm],
            },
            pass: PassBuffers {
                velocities: vec![zero; nm],
                accelerations: vec![zero; nm],
                wrenches: vec![Wrench::zero(); nm],
                motion_torques: vec![0.0; nm],
                torques: vec![0.0; n],
            },
            unit: vec![0.0; n],
            rhs: vec![0.0; n],
            mass: DMatrix::zeros(n, n),
            factor: DMatrix::zeros(n, n),
            coriolis: DMatrix::zeros(n, n),
            regressor: DMatrix::zeros(n, super::spatial::PARAMETERS_PER_BODY * nm),
        }
    }
}

/// The body frames, the motions' screw axes and the bodies' inertias at `q`, base frame.
///
/// `T_i = exp([S_1] th_1) ... exp([S_i] th_i) M_i`, `J_i = Ad_{T_{1..i-1}} S_i`, and the body
/// inertia moved to the base origin by [`SpatialInertia::transformed`].
///
/// # Performance
/// One exponential, one adjoint and one inertia transform per motion; no allocation.
pub(super) fn update_kinematics(model: &Model, kin: &mut BodyKinematics, q: &[f64]) {
    let mut t = Pose::identity();
    for (i, (s, d)) in model.screws().iter().zip(model.drives()).enumerate() {
        kin.columns[i] = s.transformed(&t);
        t *= s.exp(d.multiplier * q[d.coordinate] + d.offset);
        kin.poses[i] = t * model.homes()[i];
        kin.inertias[i] = model.bodies()[i].inertia.transformed(&kin.poses[i]);
    }
}
