//! Fixtures and helpers shared by the integration tests; each test file has `mod common;`.
//!
//! * [`fixtures`]: repository paths and the robots (the paper's R-R-R at P0, the UR5, the
//!   PUMA 560);
//! * [`compare`]: comparisons of slices and nalgebra matrices, finite differences;
//! * [`json`]: numbers and strings out of JSON values;
//! * [`stream`]: a long trajectory written into a folder, its CSV files read back, plain scans of
//!   the kernels to compare with;
//! * [`reference`]: the Pinocchio reference values and the comparison of a chain with them;
//! * [`rnea`]: the base-frame Newton-Euler recursion, the reference of the inverse dynamics;
//! * [`strategies`]: proptest strategies for random chains;
//! * [`cli`]: running the real binary;
//! * [`fuzz`]: the fuzzing machinery of `tests/fuzz_*.rs`;
//! * [`xacro`]: the xacro test data (the expander's own tests are in `crates/xacro/tests/`).
//!
//! Every test binary compiles this module and uses only part of it.
#![allow(dead_code)]

pub(crate) mod cli;
pub(crate) mod compare;
pub(crate) mod fixtures;
pub(crate) mod fuzz;
pub(crate) mod json;
pub(crate) mod reference;
pub(crate) mod rnea;
pub(crate) mod strategies;
pub(crate) mod stream;
pub(crate) mod xacro;
