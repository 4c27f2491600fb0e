//! Fixtures shared by integration tests: the paper's R-R-R at its point P0.

use chainacc::{Chain, urdf};

/// The paper's allowed errors |dx|, |dy|, |dz| (m).
pub const DA: [f64; 3] = [0.0075, 0.0075, 0.0125];

/// A path inside the repository.
pub fn path(rel: &str) -> String {
    format!("{}/{rel}", env!("CARGO_MANIFEST_DIR"))
}

/// The bundled R-R-R and the paper's branch at P0, (15.123148, 36.939668, -78.679049) deg.
pub fn rrr() -> (Chain, Vec<f64>) {
    let chain = urdf::load_chain(path("robots/rrr.urdf"), &Default::default()).unwrap();
    let q = [15.123148f64, 36.939668, -78.679049]
        .iter()
        .map(|d| d.to_radians())
        .collect();
    (chain, q)
}
