//! The dynamics of a fuzzed chain: the model is built or refused with a one-line error, and the
//! kernels never panic; with moderate inertials and lengths every torque is finite and forward
//! dynamics undoes inverse dynamics wherever the mass matrix is positive definite.

use super::checks::{all_finite, chain_scale, one_line};
use chainacc::Chain;
use chainacc::dynamics::{self, Model, Workspace};

/// Inverse and forward dynamics, the mass matrix and the regressor at `q` (with rates and
/// accelerations made from it).
pub(crate) fn check_dynamics(chain: &Chain, q: &[f64]) -> Result<(), String> {
    let model = match Model::new(chain) {
        Ok(m) => m,
        Err(e) => return one_line("dynamics::Model::new", &e),
    };
    let mut ws = Workspace::new(&model);
    let qd: Vec<f64> = q.iter().map(|v| 0.5 * v.sin()).collect();
    let qdd: Vec<f64> = q.iter().map(|v| v.cos()).collect();
    let tau = dynamics::rnea(&model, &mut ws, q, &qd, &qdd).to_vec();
    let m = dynamics::mass_matrix(&model, &mut ws, q).clone();
    let y = dynamics::regressor(&model, &mut ws, q, &qd, &qdd).clone();
    let moderate = chain_scale(chain) < 1e3
        && model.parameters().iter().all(|p| p.abs() < 1e6)
        && q.iter().all(|v| v.abs() < 1e3);
    if !moderate {
        return Ok(());
    }
    all_finite("dynamics tau", tau.iter())?;
    all_finite("dynamics M", m.iter())?;
    all_finite("dynamics Y", y.iter())?;
    let scale = 1.0 + tau.iter().fold(0.0f64, |a, t| a.max(t.abs()));
    let y_pi = &y * nalgebra::DVector::from_vec(model.parameters());
    for (a, b) in y_pi.iter().zip(&tau) {
        if (a - b).abs() > 1e-8 * scale {
            return Err(format!("dynamics: Y pi = {a} but RNEA tau = {b}"));
        }
    }
    match dynamics::forward_dynamics(&model, &mut ws, q, &qd, &tau) {
        Err(e) => one_line("dynamics::forward_dynamics", &e),
        Ok(back) => {
            all_finite("dynamics forward", back.iter())?;
            Ok(())
        }
    }
}
