//! Geometric and joint errors carried forward to the tool, and back: the direct and inverse models
//! of Negrean and Crisan's accuracy paper, on any URDF chain.
//!
//! This floor owns the **forward propagation of geometric and joint errors**: which error
//! parameters a chain has, how each one moves the tool (the transfer matrix `E`, 6 x N, from the
//! differentials of the product of exponentials), the pose error they cause (first order, second
//! order, exact, worst case, statistical), and the inverse questions (which parameter errors
//! explain a measured pose error, which ones can be identified at all, which ones are allowed).
//!
//! # Conventions
//! - **Pose error** `[d; delta]` (as in [`crate::tolerance::pose_error`]): `d = p_actual -
//!   p_nominal` (m, base axes), `delta` the rotation vector of `R_actual R_nominal^T` (rad, base
//!   axes). To first order `[d; delta] = E e` (the seed's eq. 56), `E` the 6 x N transfer matrix of
//!   the N parameter errors `e` (rows `d_x, d_y, d_z, delta_x, delta_y, delta_z`).
//! - **Parameters** ([`params`]), named in configs, files and every output:
//!   - `J.q` (rad or m): the value of coordinate `J` (its column of `E` is the tool Jacobian's,
//!     [`crate::kinematics::jacobian::tool`]);
//!   - ME type, `J.axis.px|py|pz` (m) and `J.axis.kx|ky|kz` (dimensionless): the screw axis of
//!     motion `J` in the base frame at home (the seed's eq. 8-10), `M` unchanged: the axis point
//!     `p` (the joint origin at home) moves by `dp`, the direction becomes
//!     `k' = (k + dk) / |k + dk|` (a prismatic joint has only `k`);
//!   - GP type, `J.origin.x|y|z` (m) and `J.origin.rx|ry|rz` (rad) for every URDF joint on the
//!     path, fixed ones included: `T_origin_actual = T_origin Trans(x, y, z) Rot(rx, ry, rz)`,
//!     `Rot` in URDF's rpy convention `Rz(rz) Ry(ry) Rx(rx)`, in the joint's own frame; and
//!     `tool.x .. tool.rz` for the tool frame, applied the same way;
//!   - DH type, `J.dh.theta|d|a|alpha|beta` on the modified DH table of [`crate::model::dh`]
//!     (errors added to the table's values).
//! - Errors of several types may be combined, except DH ones, which describe the whole chain on
//!   their own: they combine only with `J.q` and `tool.*`.
//!
//! # Modules
//! - [`params`]: the parameter catalogue of a chain and parameter sets.
//! - [`transfer`]: the transfer matrix, one file per error type.
//! - [`direct`]: the direct model: linear, second order, exact, worst case, RSS and sigmas,
//!   contributions.
//! - [`inverse`]: minimum-norm parameter errors, allowed parameter errors.
//! - [`statistical`]: statistical tolerances for a yield, and their Monte Carlo check.
//! - [`identify`]: identifiability over many configurations.
//! - [`dh`]: how closely the modified DH table agrees with the product of exponentials.
//! - [`motion`]: velocity and acceleration errors (eq. 57) and their turning values (eq. 58).
//! - [`rate_file`]: the names of the joint-rate and joint-acceleration error parameters.
//! - [`rate_inverse`]: allowed joint-rate and joint-acceleration errors.

pub mod dh;
pub mod direct;
pub mod identify;
pub mod inverse;
pub mod motion;
pub mod params;
pub mod rate_file;
pub mod rate_inverse;
pub mod statistical;
pub mod transfer;

pub use direct::{Direct, PoseError, direct};
pub use params::{Catalogue, ErrorType, ParamUnit, Parameter, ParameterSet};
pub use transfer::ErrorModel;
