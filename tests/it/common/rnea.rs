//! The tests' reference inverse dynamics: the recursive Newton-Euler algorithm written in the
//! **base frame** from the model's space-frame screws, as the seed writes it (section 5, matrix
//! exponentials and no link frames), independent of the library's recursion in the bodies'
//! frames (`src/dynamics/local.rs`), from the [`Model`]'s public data only:
//!
//! ```text
//!   forward, i = 1..n:   J_i = Ad_{exp([S_1] th_1) ... exp([S_{i-1}] th_{i-1})} S_i
//!                        V_i = V_{i-1} + J_i th'_i                      (V_0 = 0)
//!                        a_i = a_{i-1} + J_i th''_i + [V_i, J_i] th'_i  (a_0 = (0, -g))
//!                        F_i = G_i a_i + V_i x* (G_i V_i)
//!   backward, i = n..1:  W_i = F_i + W_{i+1},   tau_i = J_i . W_i
//! ```
//!
//! `G_i` body `i`'s spatial inertia about the base origin at `q` (its body-frame inertia moved by
//! `T_i(q) = exp([S_1] th_1) ... exp([S_i] th_i) M_i`), `th_i = m q_c + o`, and a coordinate's
//! force the sum of `m tau_i` over the motions it drives (Modern Robotics section 8.3 in the
//! space frame). Units: SI, N m or N per coordinate.

use chainacc::Pose;
use chainacc::dynamics::Model;
use chainacc::dynamics::spatial::{Wrench, cross_dual};
use chainacc::model::screw::Screw;
use nalgebra::Vector3;

/// `tau(q, q', q'')` of `model` by the base-frame recursion; `gravity` false leaves gravity out
/// (the velocity and acceleration terms alone).
pub(crate) fn rnea_base_frame(
    model: &Model,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    gravity: bool,
) -> Vec<f64> {
    let zero = Screw::prismatic(Vector3::zeros());
    let (mut v, mut a) = (zero, zero);
    if gravity {
        a = Screw::prismatic(-model.gravity());
    }
    let mut t = Pose::identity();
    let (mut columns, mut forces) = (Vec::new(), Vec::new());
    for (i, (s, d)) in model.screws().iter().zip(model.drives()).enumerate() {
        let j = s.transformed(&t);
        t *= s.exp(d.multiplier * q[d.coordinate] + d.offset);
        let g = model.bodies()[i]
            .inertia
            .transformed(&(t * model.homes()[i]));
        let (rate, acc) = (
            d.multiplier * qd[d.coordinate],
            d.multiplier * qdd[d.coordinate],
        );
        v.w += j.w * rate;
        v.v += j.v * rate;
        let b = v.bracket(&j);
        a.w += j.w * acc + b.w * rate;
        a.v += j.v * acc + b.v * rate;
        forces.push(g.apply(&a) + cross_dual(&v, &g.apply(&v)));
        columns.push(j);
    }
    let mut tau = vec![0.0; model.dof()];
    let mut w = Wrench::zero();
    for i in (0..columns.len()).rev() {
        w += forces[i];
        let d = &model.drives()[i];
        tau[d.coordinate] += d.multiplier * w.dot(&columns[i]);
    }
    tau
}
