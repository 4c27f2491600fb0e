//! The inverse problem of error theory: from allowed errors of the tool, allowed joint errors, and
//! how well they hold.
//!
//! - [`spec`]: the limited rows of the tool's pose error ([`Row`]) and their [`Allowed`] errors.
//! - [`share`]: the one rule that shares an allowed error (equal errors, eq. 16, with scale
//!   factors; equal effects) and its zero-sensitivity floor, for joints and parameters alike.
//! - `equal`: the joint tolerances of that rule from the tool Jacobian, at first order.
//! - [`point`]: equal errors at one configuration from the fused kernel, without allocation.
//! - [`verify`]: the corner tables of the paper (Tables 1-3).
//! - [`worst_case`]: the worst error over the whole joint-error box, sampled and proven.
//! - [`certify`]: the largest tolerances whose whole-box worst case stays within the limits.
//! - [`allocation`]: weighted and optimal (largest-box) allocations.
//! - [`yield_mc`]: the Monte Carlo yield of a set of tolerances.

pub mod allocation;
pub mod certify;
mod equal;
pub mod point;
pub mod share;
pub mod spec;
pub mod verify;
pub mod worst_case;
pub mod yield_mc;

pub use crate::kinematics::conditioning::{
    Conditioning, IMMOBILE_TOLERANCE, NEAR_SINGULAR_CONDITION, SINGULAR_VALUE_FLOOR, conditioning,
};
pub use equal::*;
pub use share::{
    JointTolerance, Method, ZERO_SENSITIVITY, ZERO_SENSITIVITY_FLOOR, share_row, zero_threshold,
};
pub use spec::{Allowed, Row, pose_error};
