//! The integration tests of the expander, in one binary: features on small documents
//! ([`expand`]), errors and robustness ([`errors`]), `looks_like_xacro` on real files
//! ([`detect`]), and real descriptions against the reference expansions of Python xacro
//! ([`reference`]).
//!
//! The test data is the repository's `tests/data/xacro/` (the UR and Franka description packages
//! with their licences, and the reference expansions), shared with chainacc's own tests.

mod common;

mod detect;
mod errors;
mod expand;
mod reference;
