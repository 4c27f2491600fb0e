//! # chainacc: how accurate can a serial robot be?
//!
//! chainacc loads a serial chain from a URDF (or a xacro description, expanded natively by
//! the workspace crate [`chainacc_xacro`]), does its kinematics with the product of exponentials,
//! and solves the inverse problem of error theory of Ursu-Fischer (2016): from allowed errors of the
//! tool (position and orientation), the allowed joint errors, checked at the corners of the
//! joint-error box, certified over the whole box, allocated for the largest box, and with their
//! Monte Carlo yield.
//!
//! # Conventions
//! Units are SI everywhere in the library: metres and radians (prismatic joints in metres).
//! Degrees and millimetres appear only at the edges (config, command line, reports), labelled.
//! Screws, twists and the space and body Jacobians are angular first, `(w, v)`; the tool
//! Jacobian [`jacobian::tool`] and the pose error `[d; delta]` ([`tolerance::Row`]) are position
//! first, as the error model of the Negrean paper. Vectors are in the base link's frame unless a
//! name says otherwise.
//!
//! # Architecture
//! Data flows one way, each floor using only the ones before it:
//! [`model`] (the immutable [`Chain`]) -> [`urdf`] (building it from a file) ->
//! [`kinematics`] (FK, Jacobians, IK, trajectories, their timing and the motion along them;
//! reusable [`Workspace`]s, no allocation on the hot path) -> [`tolerance`] (the inverse problem
//! over named limit rows) -> [`analysis`] (validated [`analysis::Settings`] in, plain results
//! out) -> [`report`] (text, CSV, JSON, figures, HTML). [`config`] turns a YAML file (and the
//! command line) into settings, once.
//!
//! # Example
//! The paper's robot end to end: load it, solve the inverse geometric problem at its point P0,
//! share the allowed errors of the tool point among the joints (eq. 16), check them at the corners
//! (Table 3 has two corners outside) and certify the tolerances that hold over the whole box.
//! ```
//! use chainacc::tolerance::{self, Allowed, Method, Row, certify, verify};
//! use chainacc::{ik, jacobian, load_chain};
//! // The URDF's tip link is the paper's point P, (0.15, 0.60, 0.40) m in frame 3.
//! let chain = load_chain("robots/rrr.urdf", &Default::default()).unwrap();
//! let target = ik::Target::Position(nalgebra::Vector3::new(-0.25, 1.5, 1.5));
//! let branches = ik::solve_all(&chain, &target, &Default::default()).unwrap();
//! assert_eq!(branches.len(), 4);
//! let q = &branches[3].q; // the paper's branch (15.123, 36.940, -78.679) deg
//! let allowed = Allowed::new(0.0075, 0.0075, 0.0125).unwrap();
//! let t = tolerance::joint_tolerances(&chain, &jacobian::tool(&chain, q), &allowed, Method::EqualErrors, None).unwrap();
//! approx::assert_relative_eq!(t.axes[2].joints[0].value().unwrap().to_degrees(), 0.3215568, epsilon = 1e-6);
//! let dz = vec![t.axes[2].joints[0].value().unwrap(); 3];
//! let table = verify::corner_table(&chain, q, &dz, Row::Z, 0.0125).unwrap();
//! assert_eq!(table.outside, 2);
//! let cert = certify::certify(&chain, q, &[1.0; 3], &allowed, &Default::default());
//! approx::assert_relative_eq!(cert.row(Row::Z).unwrap().sampled.to_degrees(), 0.321482, epsilon = 1e-5);
//! ```

pub mod analysis;
pub mod batch;
pub mod config;
pub mod dynamics;
pub mod error;
pub mod errors;
pub mod kinematics;
pub mod model;
pub mod report;
pub mod suggest;
pub mod tolerance;
pub mod units;
pub mod urdf;

pub use error::{Error, Result};
pub use kinematics::jacobian::Workspace;
pub use kinematics::{fk, ik, jacobian, motion, timing, trajectory};
pub use model::{Chain, Joint, JointKind, Limits, Pose, Screw, screw};
pub use urdf::{ChainSpec, load_chain};
