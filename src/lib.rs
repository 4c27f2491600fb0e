//! # chainacc: how accurate can a serial robot be?
//!
//! chainacc loads a serial chain from a URDF, does its kinematics with the product of exponentials,
//! and solves the inverse problem of error theory of Ursu-Fischer (2016): from allowed errors of the
//! tool point, the allowed joint errors, checked at the corners of the joint-error box.
//!
//! Units are SI everywhere in the library: metres and radians (prismatic joints in metres).
//! Degrees and millimetres appear only at the edges (config, command line, reports), labelled.
//! Twists and 6-row Jacobians are angular-first, `(w, v)`.
//!
//! ```
//! use chainacc::{ik, jacobian, tolerance, urdf};
//! let chain = urdf::load_chain("robots/rrr.urdf", &Default::default()).unwrap();
//! let target = ik::Target::Position(nalgebra::Vector3::new(-0.25, 1.5, 1.5));
//! let branches = ik::solve_all(&chain, &target, &Default::default()).unwrap();
//! assert_eq!(branches.len(), 4);
//! let jp = jacobian::point(&chain, &branches[0].q);
//! let allowed = tolerance::Allowed::new(0.0075, 0.0075, 0.0125).unwrap();
//! let tol = tolerance::joint_tolerances(&chain, &jp, &allowed, tolerance::Method::EqualErrors, None).unwrap();
//! assert!(tol.combined.iter().all(|t| t.value().is_some()));
//! ```

pub mod chain;
pub mod error;
pub mod fk;
pub mod ik;
pub mod init;
pub mod jacobian;
pub mod screw;
pub mod suggest;
pub mod tolerance;
pub mod urdf;
pub mod verify;

pub use chain::{Chain, Joint, JointKind, Limits};
pub use error::{Error, Result};
pub use screw::{Pose, Screw};
pub mod allocation;
pub mod analyze;
pub mod certify;
pub mod config;
pub mod plot;
pub mod report;
pub mod trajectory;
pub mod units;
pub mod worst_case;
pub mod yield_mc;
