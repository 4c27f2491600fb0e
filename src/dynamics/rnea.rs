//! Inverse dynamics `tau(q, q', q'') = M(q) q'' + c(q, q') + g(q)`, the gravity and velocity
//! torques and the energies.
//!
//! The torques come from one recursion, the recursive Newton-Euler algorithm in the bodies' own
//! frames ([`super::local`], what Pinocchio's `rnea` does), for every chain. This module also
//! holds [`pass`], the same Newton-Euler equations written in the **base frame** (the seed's
//! choice: matrix exponentials and no link frames, section 5) as a *symmetric bilinear form* of
//! two velocity vectors:
//!
//! ```text
//!   forward, i = 1..n:   J_i  = Ad_{exp([S_1] th_1) ... exp([S_{i-1}] th_{i-1})} S_i
//!                        V_i  = V_{i-1} + J_i th'_i                      (V_0 = 0)
//!                        a_i  = a_{i-1} + J_i th''_i + [V_i, J_i] th'_i  (a_0 = (0, -g))
//!                        F_i  = G_i a_i + V_i x* (G_i V_i)
//!   backward, i = n..1:  W_i  = F_i + W_{i+1},   tau_i = J_i . W_i
//! ```
//!
//! `G_i` is body `i`'s spatial inertia about the base origin at `q`, `[V, J]` the Lie bracket
//! ([`Screw::bracket`]: `dJ_i/dt = [V_{i-1}, J_i]`), `x*` the dual cross product
//! ([`super::spatial::cross_dual`]) and gravity enters as the base acceleration `-g` (Modern
//! Robotics section 8.3, written in the space frame). `th_i = m q_c + o` for a mimic joint, with
//! `th'_i = m q'_c`, `th''_i = m q''_c`; a coordinate's generalised force is the sum over the
//! motions it drives of `m tau_i` (virtual work). Units: N m for revolute joints, N for prismatic
//! ones. [`pass`] is not an inverse dynamics of its own: it gives what the derivatives need in
//! the base frame (the Coriolis matrix's columns `B(q', e_j)`, [`super::crba`]; the bodies'
//! accelerations of the regressor, [`super::regressor`]; the state the torque sensitivities to
//! geometric errors linearise about, [`super::geometric_errors`]).

use super::model::Model;
use super::spatial::{Wrench, cross_dual};
use super::workspace::{BodyKinematics, PassBuffers, Workspace, update_kinematics};
use crate::model::screw::Screw;
use nalgebra::Vector3;

/// One Newton-Euler pass over the kinematics `kin`: the generalised forces
/// `M a + B(u, v) + g` into `out.torques`, where `B` is the symmetric bilinear form of the
/// velocity terms (`B(q', q') = c(q, q')`), `a` the accelerations (`None`: zero) and `g` counted
/// when `gravity` is set. With `u` and `v` the same slice it is the ordinary RNEA.
pub(super) fn pass(
    model: &Model,
    kin: &BodyKinematics,
    out: &mut PassBuffers,
    u: &[f64],
    v: &[f64],
    a: Option<&[f64]>,
    gravity: bool,
) {
    let same = std::ptr::eq(u, v);
    let zero = Screw::prismatic(nalgebra::Vector3::zeros());
    let (mut vu, mut vv) = (zero, zero);
    let mut acc = if gravity {
        Screw::prismatic(-model.gravity())
    } else {
        zero
    };
    for (i, d) in model.drives().iter().enumerate() {
        let j = &kin.columns[i];
        let (du, dv) = (
            d.multiplier * u[d.coordinate],
            d.multiplier * v[d.coordinate],
        );
        let da = a.map_or(0.0, |a| d.multiplier * a[d.coordinate]);
        vu.w += j.w * du;
        vu.v += j.v * du;
        let g = &kin.inertias[i];
        let f = if same {
            let b = vu.bracket(j);
            acc.w += j.w * da + b.w * du;
            acc.v += j.v * da + b.v * du;
            g.apply(&acc) + cross_dual(&vu, &g.apply(&vu))
        } else {
            vv.w += j.w * dv;
            vv.v += j.v * dv;
            let (bu, bv) = (vu.bracket(j), vv.bracket(j));
            acc.w += j.w * da + (bu.w * dv + bv.w * du) * 0.5;
            acc.v += j.v * da + (bu.v * dv + bv.v * du) * 0.5;
            g.apply(&acc) + (cross_dual(&vu, &g.apply(&vv)) + cross_dual(&vv, &g.apply(&vu))) * 0.5
        };
        out.velocities[i] = vu;
        out.accelerations[i] = acc;
        out.wrenches[i] = f;
    }
    let mut w = Wrench::zero();
    for i in (0..model.motions()).rev() {
        w += out.wrenches[i];
        out.motion_torques[i] = w.dot(&kin.columns[i]);
    }
    out.torques.iter_mut().for_each(|t| *t = 0.0);
    for (d, t) in model.drives().iter().zip(&out.motion_torques) {
        out.torques[d.coordinate] += d.multiplier * t;
    }
}

/// The base-frame state of the Newton-Euler equations at `(q, qd, qdd)` in `ws` (the bodies'
/// poses, screw axes, inertias, twists, accelerations and wrenches): what the tangent pass of
/// the torque sensitivities to geometric errors ([`super::geometric_errors`]) linearises about.
/// Its torques equal [`rnea`]'s to rounding; [`rnea`] is the one the library reports.
pub(super) fn linearisation_state(
    model: &Model,
    ws: &mut Workspace,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) {
    update_kinematics(model, &mut ws.kin, q);
    pass(model, &ws.kin, &mut ws.pass, qd, qd, Some(qdd), true);
}

/// Inverse dynamics: the joint torques `tau = M(q) q'' + c(q, q') + g(q)` (N m or N, one per
/// coordinate) that move the chain with velocities `qd` and accelerations `qdd` under the model's
/// gravity.
///
/// # Arguments
/// * `q`, `qd`, `qdd`: one value per coordinate (rad, rad/s, rad/s^2; m, m/s, m/s^2 for
///   prismatic joints). Lengths are not checked here (the hot path): check user input with
///   [`Model::check`].
///
/// # Performance
/// `O(n)`, no allocation: the recursion in the bodies' own frames, specialised per joint
/// ([`super::local`]); a few products per revolute joint about a unit axis of its frame.
///
/// # Example
/// A body held still against gravity needs `g(q)`; the PUMA 560 stretched out (`q = 0`) holds its
/// upper arm and forearm horizontal:
/// ```
/// use chainacc::{dynamics, urdf};
/// let chain = urdf::load_chain("robots/puma560.urdf", &Default::default()).unwrap();
/// let model = dynamics::Model::new(&chain).unwrap();
/// let mut ws = dynamics::Workspace::new(&model);
/// let z = [0.0; 6];
/// let tau = dynamics::rnea(&model, &mut ws, &z, &z, &z).to_vec();
/// let g = dynamics::gravity_torque(&model, &mut ws, &z).to_vec();
/// for (a, b) in tau.iter().zip(&g) {
///     approx::assert_relative_eq!(a, b, epsilon = 1e-12);
/// }
/// assert!(tau[1] > 30.0 && tau[0].abs() < 1e-12);
/// ```
pub fn rnea<'w>(
    model: &Model,
    ws: &'w mut Workspace,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> &'w [f64] {
    super::local::rnea_local(
        model.local(),
        model.gravity(),
        q,
        qd,
        qdd,
        &mut ws.pass.torques,
        &mut ws.local,
    );
    &ws.pass.torques
}

/// The gravity torques `g(q) = tau(q, 0, 0)` (N m or N): what holds the chain still.
pub fn gravity_torque<'w>(model: &Model, ws: &'w mut Workspace, q: &[f64]) -> &'w [f64] {
    ws.unit.iter_mut().for_each(|x| *x = 0.0);
    super::local::rnea_local(
        model.local(),
        model.gravity(),
        q,
        &ws.unit,
        &ws.unit,
        &mut ws.pass.torques,
        &mut ws.local,
    );
    &ws.pass.torques
}

/// The Coriolis and centrifugal torques `c(q, q') = C(q, q') q'` (N m or N), without gravity.
pub fn velocity_torque<'w>(
    model: &Model,
    ws: &'w mut Workspace,
    q: &[f64],
    qd: &[f64],
) -> &'w [f64] {
    ws.unit.iter_mut().for_each(|x| *x = 0.0);
    super::local::rnea_local(
        model.local(),
        Vector3::zeros(),
        q,
        qd,
        &ws.unit,
        &mut ws.pass.torques,
        &mut ws.local,
    );
    &ws.pass.torques
}

/// The kinetic energy `T = sum_i V_i . G_i V_i / 2 = q'^T M(q) q' / 2` (J).
pub fn kinetic_energy(model: &Model, ws: &mut Workspace, q: &[f64], qd: &[f64]) -> f64 {
    update_kinematics(model, &mut ws.kin, q);
    let zero = Screw::prismatic(nalgebra::Vector3::zeros());
    let mut v = zero;
    let mut e = 0.0;
    for (i, d) in model.drives().iter().enumerate() {
        let j = &ws.kin.columns[i];
        let r = d.multiplier * qd[d.coordinate];
        v.w += j.w * r;
        v.v += j.v * r;
        e += ws.kin.inertias[i].apply(&v).dot(&v);
    }
    0.5 * e
}

/// The potential energy in the model's gravity, `U = -sum_i g . h_i` with `h_i = m_i c_i` the
/// bodies' first moments about the base origin (J, zero at the base origin); `g(q) = dU/dq`.
pub fn potential_energy(model: &Model, ws: &mut Workspace, q: &[f64]) -> f64 {
    update_kinematics(model, &mut ws.kin, q);
    -ws.kin
        .inertias
        .iter()
        .map(|g| model.gravity().dot(&g.first_moment))
        .sum::<f64>()
}
