//! Dynamics in product-of-exponentials form: torques from the URDF inertials, and their errors
//! (the seed's section 5, eq. 28-41).
//!
//! A [`Model`] (the chain's moving bodies with their merged inertials, and gravity) is built once
//! from a [`crate::Chain`]; every algorithm is a free function over it and a reusable
//! [`Workspace`], allocation-free, in the style of Pinocchio's `Model` / `Data`. Everything is
//! computed in the base frame from the space-frame screw axes, as the seed does with its matrix
//! exponentials (no link frames), except the inverse dynamics ([`rnea`], [`gravity_torque`],
//! [`velocity_torque`]), which run one recursion in the bodies' own frames, specialised per joint
//! (`local.rs`, as Pinocchio's `rnea`), for every chain and every geometry. The base-frame
//! recursion it is checked against is the tests' reference (`tests/it/common/rnea.rs`). Units: SI
//! (N m, N, kg, m, rad, s); twists and wrenches angular first.
//!
//! - [`model`]: the [`Model`]: bodies, merged inertials ([`MovingBody`]), gravity.
//! - [`spatial`]: spatial inertias (the ten inertial parameters), wrenches.
//! - [`rnea`]: inverse dynamics `tau(q, q', q'')`, `g(q)`, `c(q, q')`, energies; the base-frame
//!   Newton-Euler pass the derivatives use.
//! - `local`: the recursion in the bodies' frames behind the inverse dynamics.
//! - [`crba`]: the mass matrix `M(q)`, the Coriolis matrix `C(q, q')`, forward dynamics.
//! - [`regressor`]: `Y(q, q', q'')` with `tau = Y pi`.
//! - [`terms`]: every term of the equations of motion at one state.
//! - [`identify`]: the base (identifiable) inertial parameters.
//! - [`parameters`]: the MD-type error parameters (mass, centre of mass, inertia of each link):
//!   names, values, the YAML file of errors.
//! - [`inertial_errors`]: the torque errors the MD-type errors cause, direct.
//! - [`inverse`]: allowed inertial-parameter errors from allowed torque errors.
//! - [`geometric_errors`]: the torque errors caused by geometric and joint errors (the seed's
//!   `dM`, `dV`, `dQ_g` of eq. 29-37): the actual robot, and the analytic derivative of the RNEA.
//! - [`error_set`]: MD-type and geometric errors in one set, their torque errors together, and
//!   `M^-1 dtau` with the tool acceleration error (eq. 39-40). Along timed trajectories, with
//!   turning values (eq. 41): [`crate::analysis::dynamic`].
//!
//! # Example
//! ```
//! use chainacc::{dynamics, urdf};
//! let chain = urdf::load_chain("robots/puma560.urdf", &Default::default()).unwrap();
//! let model = dynamics::Model::new(&chain).unwrap();
//! let mut ws = dynamics::Workspace::new(&model);
//! let (q, qd, qdd) = ([0.1, -0.4, 0.7, 1.0, -0.5, 0.3], [0.5; 6], [1.0; 6]);
//! let tau = dynamics::rnea(&model, &mut ws, &q, &qd, &qdd).to_vec();
//! let m = dynamics::mass_matrix(&model, &mut ws, &q).clone();
//! let c = dynamics::velocity_torque(&model, &mut ws, &q, &qd).to_vec();
//! let g = dynamics::gravity_torque(&model, &mut ws, &q).to_vec();
//! let m_qdd = &m * nalgebra::DVector::from_column_slice(&qdd);
//! for i in 0..6 {
//!     approx::assert_relative_eq!(tau[i], m_qdd[i] + c[i] + g[i], epsilon = 1e-10);
//! }
//! ```

pub mod allowed_inertial;
pub mod crba;
pub mod error_set;
pub mod geometric_errors;
pub mod identify;
pub mod inertial_errors;
pub mod inverse;
mod local;
pub mod model;
pub mod parameters;
pub mod regressor;
pub mod rnea;
pub mod spatial;
pub mod terms;
mod workspace;

pub use crba::{coriolis_matrix, forward_dynamics, mass_matrix};
pub use model::{DEFAULT_GRAVITY, Drive, Model, MovingBody};
pub use regressor::{regressor, regressor_parameter_names};
pub use rnea::{gravity_torque, kinetic_energy, potential_energy, rnea, velocity_torque};
pub use spatial::{SpatialInertia, Wrench};
pub use terms::{Terms, terms};
pub use workspace::Workspace;
