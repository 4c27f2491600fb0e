//! Torque errors caused by geometric and joint errors (the seed's `dM`, `dV`, `dQ_g` of eq. 29-37
//! for the kinematic errors `E_yQk`), direct model.
//!
//! The parameters are those of [`crate::errors`]: joint offsets `J.q`, ME (`J.axis.*`), GP
//! (`J.origin.*`, `tool.*`) and DH (`J.dh.*`). Each is a factor `exp([eta] e)` inserted into the
//! product of exponentials at a fixed slot ([`crate::errors::transfer`]); the **actual robot** is
//! the nominal one with those factors in place:
//!
//! ```text
//!     T'_i(q) = F_0 exp([S_1] th_1) F_1 ... exp([S_i] th_i) F_i' M_i
//!             = exp([S'_1] th_1) ... exp([S'_i] th_i) M'_i,
//!     S'_i = Ad_{B_i} S_i,   M'_i = D_i M_i
//! ```
//!
//! with `B_i` the product of the factors before motion `i` and `D_i` the product of the factors
//! up to and including those right after motion `i` (a `J.q` error of motion `i` turns body `i`,
//! an origin error of joint `i + 1` does not). The bodies' inertias stay in their body frames
//! (joint frames): a link moves with its joint. This is the **exact** perturbed model
//! ([`actual_model`]): its RNEA minus the nominal RNEA is the exact torque error.
//!
//! The **linear** model is the analytic derivative of the base-frame RNEA
//! ([`super::rnea`]) along each parameter, exact to rounding. At `q` a factor after `b` motions
//! moves everything downstream of its slot by the space twist `zeta = Ad_{P_b(q)} eta` per unit
//! of the parameter, so
//!
//! ```text
//!   dJ_i = [Z_i, J_i]                      Z_i: sum of the zetas before motion i
//!   dG_i = d/de (Ad*_{exp(-Z'_i e)} G_i)   Z'_i: sum of the zetas up to body i:
//!          dh = w x h + m v,  dI_o = [w] I_o - I_o [w] + 2 (h . v) 1 - v h^T - h v^T
//! ```
//!
//! (`Z = (w, v)`, `h` the first moment and `I_o` the inertia about the base origin), and the
//! tangents of the Newton-Euler recursion follow by the product rule:
//!
//! ```text
//!   dV_i = dV_{i-1} + dJ_i th'_i
//!   da_i = da_{i-1} + dJ_i th''_i + ([dV_i, J_i] + [V_i, dJ_i]) th'_i        (da_0 = 0)
//!   dF_i = dG_i a_i + G_i da_i + dV_i x* G_i V_i + V_i x* (dG_i V_i + G_i dV_i)
//!   dW_i = dF_i + dW_{i+1},   dtau_i = dJ_i . W_i + J_i . dW_i
//! ```
//!
//! The columns `dtau/de_k` are the seed's transfer matrix of the dynamic errors (eq. 38-39, the
//! driving-force rows `dQ_m`) for the kinematic errors. Units: N m (or N) per m, per rad, or per
//! unit of an axis-direction component.

use super::model::Model;
use super::spatial::{SpatialInertia, Wrench, cross_dual};
use super::workspace::Workspace;
use crate::error::{Error, Result};
use crate::errors::ErrorModel;
use crate::errors::params::ParameterSet;
use crate::errors::transfer::axis::turn;
use crate::errors::transfer::{FactorKind, Workspace as ErrorWorkspace, twist_exp};
use crate::model::screw::{Pose, Screw, skew};
use nalgebra::{DMatrix, Matrix3, Vector3};

/// The zero twist.
fn zero() -> Screw {
    Screw {
        w: Vector3::zeros(),
        v: Vector3::zeros(),
    }
}

/// `a + b s` for twists.
fn add_scaled(a: &Screw, b: &Screw, s: f64) -> Screw {
    Screw {
        w: a.w + b.w * s,
        v: a.v + b.v * s,
    }
}

/// The value of catalogue parameter `param` in `set` (0 when not in it).
fn value(columns: &[Option<usize>], set: &ParameterSet, param: usize) -> f64 {
    columns[param].map_or(0.0, |c| set.values[c])
}

/// Every factor of `set` evaluated exactly at home: `(slot, exp([eta] e))`, in chain order.
///
/// # Errors
/// [`Error::InvalidInput`] when axis-direction errors cancel a direction (`k + dk = 0`).
fn factor_poses(em: &ErrorModel, set: &ParameterSet) -> Result<Vec<(usize, Pose)>> {
    let columns = em.columns(set);
    let mut out = Vec::new();
    for f in em.factors() {
        let twist = match &f.kind {
            FactorKind::Linear { param, twist } => {
                let v = value(&columns, set, *param);
                if v == 0.0 {
                    continue;
                }
                add_scaled(&zero(), twist, v)
            }
            FactorKind::Turn { params, k, p, sign } => {
                let dk = Vector3::from_fn(|a, _| value(&columns, set, params[a]));
                if dk == Vector3::zeros() {
                    continue;
                }
                let r = turn(k, &dk).ok_or_else(|| {
                    Error::InvalidInput(format!(
                        "the axis direction errors of '{}' cancel the direction itself (k + dk = 0)",
                        em.catalogue().get(params[0]).name
                    ))
                })?;
                FactorKind::turn_twist(p, r * *sign)
            }
        };
        out.push((f.key.0, twist_exp(&twist)));
    }
    Ok(out)
}

/// The actual robot: `model` with the geometric and joint errors `set` applied exactly (the
/// screws `S'_i` and body frames `M'_i` of the module docs; inertias and gravity unchanged).
/// `em` must be the error model of the chain `model` was built from.
///
/// # Errors
/// As [`crate::errors::direct::direct`]'s exact model: cancelled axis directions.
///
/// # Example
/// A joint offset is the same as turning the joint: `tau'(q) = tau(q + dq)`.
/// ```
/// use chainacc::{dynamics, errors::{ErrorModel, ParameterSet}, urdf};
/// let chain = urdf::load_chain("robots/rrr.urdf", &Default::default()).unwrap();
/// let model = dynamics::Model::new(&chain).unwrap();
/// let em = ErrorModel::new(&chain).unwrap();
/// let set = ParameterSet::with_values(em.catalogue(), vec![em.catalogue().index("joint2.q").unwrap()], vec![0.01]).unwrap();
/// let actual = dynamics::geometric_errors::actual_model(&model, &em, &set).unwrap();
/// let (mut wa, mut wn) = (dynamics::Workspace::new(&actual), dynamics::Workspace::new(&model));
/// let a = dynamics::gravity_torque(&actual, &mut wa, &[0.2, 0.3, -0.4]).to_vec();
/// let b = dynamics::gravity_torque(&model, &mut wn, &[0.2, 0.31, -0.4]).to_vec();
/// for i in 0..3 { approx::assert_relative_eq!(a[i], b[i], epsilon = 1e-12); }
/// ```
pub fn actual_model(model: &Model, em: &ErrorModel, set: &ParameterSet) -> Result<Model> {
    let factors = factor_poses(em, set)?;
    let (mut screws, mut homes) = (Vec::new(), Vec::new());
    let mut t = Pose::identity();
    let mut k = 0;
    for (i, (s, m)) in model.screws().iter().zip(model.homes()).enumerate() {
        while k < factors.len() && factors[k].0 <= 2 * i {
            t *= factors[k].1;
            k += 1;
        }
        screws.push(s.transformed(&t));
        while k < factors.len() && factors[k].0 <= 2 * i + 1 {
            t *= factors[k].1;
            k += 1;
        }
        homes.push(t * m);
    }
    Ok(model.with_geometry(screws, homes))
}

/// `d/de` of a spatial inertia `g` (about the base origin) carried by the rigid motion
/// `exp([z] e)` (space twist `z = (w, v)`): `dm = 0`, `dh = w x h + m v`,
/// `dI_o = [w] I_o - I_o [w] + 2 (h . v) 1 - v h^T - h v^T`.
pub fn inertia_derivative(g: &SpatialInertia, z: &Screw) -> SpatialInertia {
    let (h, m, i) = (g.first_moment, g.mass, g.inertia);
    let sw = skew(&z.w);
    SpatialInertia {
        mass: 0.0,
        first_moment: z.w.cross(&h) + z.v * m,
        inertia: sw * i - i * sw + Matrix3::identity() * (2.0 * h.dot(&z.v))
            - z.v * h.transpose()
            - h * z.v.transpose(),
    }
}

/// The space twists `zeta` (per unit) of every factor of every parameter of `set` at the
/// configuration of `ews`: for column `c`, `(slot, zeta)` in chain order.
fn parameter_twists(
    em: &ErrorModel,
    ews: &ErrorWorkspace,
    set: &ParameterSet,
) -> Vec<Vec<(usize, Screw)>> {
    let columns = em.columns(set);
    let mut out = vec![Vec::new(); set.len()];
    for f in em.factors() {
        let at = ews.partial(f.body);
        match &f.kind {
            FactorKind::Linear { param, twist } => {
                if let Some(c) = columns[*param] {
                    out[c].push((f.key.0, twist.transformed(at)));
                }
            }
            FactorKind::Turn { params, k, p, sign } => {
                for (a, param) in params.iter().enumerate() {
                    if let Some(c) = columns[*param] {
                        // dr/d(dk_a) = k x e_a, as in the transfer matrix.
                        let r = k.cross(&Vector3::ith(a, 1.0)) * *sign;
                        out[c].push((f.key.0, FactorKind::turn_twist(p, r).transformed(at)));
                    }
                }
            }
        }
    }
    out
}

/// The tangent of the Newton-Euler pass along one parameter whose factors move the chain by the
/// twists `zetas` (`(slot, zeta)`, chain order), at the base-frame state of the last
/// [`super::rnea::linearisation_state`] in `ws`: `dtau` per coordinate, added into `out`.
fn tangent_pass(
    model: &Model,
    ws: &Workspace,
    zetas: &[(usize, Screw)],
    rates: [&[f64]; 2],
    out: &mut [f64],
) {
    let [qd, qdd] = rates;
    let nm = model.motions();
    let (mut dv, mut da, mut z) = (zero(), zero(), zero());
    let mut dj = vec![zero(); nm];
    let mut df = vec![Wrench::zero(); nm];
    let mut k = 0;
    for (i, d) in model.drives().iter().enumerate() {
        while k < zetas.len() && zetas[k].0 <= 2 * i {
            z = add_scaled(&z, &zetas[k].1, 1.0);
            k += 1;
        }
        let j = &ws.kin.columns[i];
        dj[i] = z.bracket(j);
        while k < zetas.len() && zetas[k].0 <= 2 * i + 1 {
            z = add_scaled(&z, &zetas[k].1, 1.0);
            k += 1;
        }
        let g = &ws.kin.inertias[i];
        let dg = inertia_derivative(g, &z);
        let (u, a) = (
            d.multiplier * qd[d.coordinate],
            d.multiplier * qdd[d.coordinate],
        );
        let (vi, ai) = (&ws.pass.velocities[i], &ws.pass.accelerations[i]);
        dv = add_scaled(&dv, &dj[i], u);
        let b = add_scaled(&dv.bracket(j), &vi.bracket(&dj[i]), 1.0);
        da = add_scaled(&add_scaled(&da, &dj[i], a), &b, u);
        df[i] = dg.apply(ai)
            + g.apply(&da)
            + cross_dual(&dv, &g.apply(vi))
            + cross_dual(vi, &(dg.apply(vi) + g.apply(&dv)));
    }
    let (mut w, mut dw) = (Wrench::zero(), Wrench::zero());
    for i in (0..nm).rev() {
        w += ws.pass.wrenches[i];
        dw += df[i];
        let d = &model.drives()[i];
        out[d.coordinate] += d.multiplier * (dw.dot(&ws.kin.columns[i]) + w.dot(&dj[i]));
    }
}

/// The sensitivities `dtau_i / de_k` (n x N: N m or N per unit of each parameter of `set`) of
/// the torques at the state `(q, qd, qdd)`, analytic (see the module docs). `em` must be the
/// error model of the chain `model` was built from.
///
/// # Performance
/// One RNEA, then `O(n + factors)` per parameter; allocates the result and small buffers.
pub fn torque_sensitivity(
    model: &Model,
    ws: &mut Workspace,
    em: &ErrorModel,
    set: &ParameterSet,
    state: [&[f64]; 3],
) -> DMatrix<f64> {
    let [q, qd, qdd] = state;
    super::rnea::linearisation_state(model, ws, q, qd, qdd);
    let mut ews = ErrorWorkspace::new(em);
    ews.update(em.chain(), q);
    let twists = parameter_twists(em, &ews, set);
    let mut s = DMatrix::zeros(model.dof(), set.len());
    let mut col = vec![0.0; model.dof()];
    for (c, z) in twists.iter().enumerate() {
        col.iter_mut().for_each(|x| *x = 0.0);
        tangent_pass(model, ws, z, [qd, qdd], &mut col);
        s.set_column(c, &nalgebra::DVector::from_column_slice(&col));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::errors::transfer::twist_exp;
    use approx::assert_relative_eq;

    #[test]
    fn inertia_derivative_matches_central_differences() {
        let g = SpatialInertia {
            mass: 2.5,
            first_moment: Vector3::new(0.3, -0.2, 0.5),
            inertia: Matrix3::new(0.9, 0.05, -0.02, 0.05, 0.7, 0.03, -0.02, 0.03, 0.4),
        };
        let z = Screw {
            w: Vector3::new(0.3, -0.5, 0.8),
            v: Vector3::new(-0.2, 0.4, 0.1),
        };
        let h = 1e-6;
        let at = |e: f64| g.transformed(&twist_exp(&add_scaled(&zero(), &z, e)));
        let (p, m) = (at(h), at(-h));
        let d = inertia_derivative(&g, &z);
        assert_relative_eq!(
            d.first_moment,
            (p.first_moment - m.first_moment) / (2.0 * h),
            epsilon = 1e-8
        );
        assert_relative_eq!(
            d.inertia,
            (p.inertia - m.inertia) / (2.0 * h),
            epsilon = 1e-8
        );
    }
}
