//! The transfer matrix `E` (6 x N) of error parameters, from the differentials of the product of
//! exponentials (the seed's eq. 45-49).
//!
//! # How every parameter enters the chain
//! Every error is a small rigid motion inserted at a fixed place of the chain's product: a
//! *factor* `exp([eta] e)` with a twist `eta` given in the base frame at home (angular first,
//! [`crate::model::screw`]), attached to the body after `b` motions. At the configuration `q` the
//! nominal partial product `P_b(q) = exp([S_1] theta_1) ... exp([S_b] theta_b)` carries it to
//! `Ad_{P_b(q)} eta`, so the actual pose is
//!
//! ```text
//! T'(q) = prod_k exp([Ad_{P_b_k(q)} eta_k] e_k) T(q)        (factors in chain order)
//! ```
//!
//! exactly (the factors are written in the space frame; [`crate::errors::direct`] evaluates this
//! product for the exact model and its second-order expansion). To first order the space twist of
//! the pose error is `sum_k Ad_{P_b_k} eta_k e_k`, and a space twist `(w, v)` moves the tool point
//! `p` by `v + w x p` and turns the tool by `w`: the column of `E` is `(v + w x p; w)`, the same
//! map that gives the tool Jacobian its columns.
//!
//! The factors of each type (one file each):
//! - [`joint`]: `J.q` is `exp([S_i] m dq)` right after motion `i` (the seed's eq. 45, second term):
//!   its column is the tool Jacobian's.
//! - [`axis`]: the ME errors move motion `i`'s screw to `S' = Ad_g S` with `g` the displacement
//!   that takes the axis `(p, k)` to `(p + dp, k')`, so `exp([S'] theta) = g exp([S] theta) g^-1`:
//!   a factor `g` before the motion and `g^-1` after it. Their sum is the differential of the
//!   exponential with respect to the axis, `Ad_{P_{i-1}} (I - Ad_{exp([S_i] theta_i)}) eta`
//!   (the seed's eq. 46-48).
//! - [`origin`]: a GP error of an origin is `Trans(x, y, z) Rz(rz) Ry(ry) Rx(rx)` in the origin's
//!   frame `H` (its pose at home): six factors with the twists `Ad_H (0, e_x)` .. `Ad_H (e_x, 0)`
//!   (the seed's eq. 45, first term `Delta T^(0)`); `tool.*` likewise in the tool frame.
//! - [`dh`]: the DH errors are the factors `Rx(d alpha)`, `Tx(d a)`, `Ry(d beta)`, `Rz(d theta)`,
//!   `Tz(d d)` in the DH frames.
//!
//! # Performance
//! [`ErrorModel::transfer_into`] writes `E` into a caller's matrix with a reusable [`Workspace`]:
//! one exponential and one 4 x 4 product per motion, one adjoint per factor, no allocation.

pub mod axis;
pub mod dh;
pub mod joint;
pub mod origin;

use crate::error::{Error, Result};
use crate::errors::params::{Catalogue, ParameterSet};
use crate::model::Chain;
use crate::model::screw::{Pose, Screw, skew};
use nalgebra::{Matrix3, Matrix6xX, Rotation3, Translation3, Vector3, Vector6};

/// One factor of the actual chain (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Factor {
    /// Chain order: `(slot, sub)` with slot `2 i` before motion `i`, `2 i + 1` after it, `2 n`
    /// after the last.
    pub key: (usize, usize),
    /// The number of motions before it: its twist moves with `P_body(q)`.
    pub body: usize,
    /// The factor itself.
    pub kind: FactorKind,
}

/// What a factor is.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum FactorKind {
    /// `exp([twist] e_param)`: the twist in the base frame at home (per unit of the parameter).
    Linear {
        /// Catalogue index.
        param: usize,
        /// The twist per unit of the parameter, angular first.
        twist: Screw,
    },
    /// The turn of an axis direction `k` about the point `p`: `exp(sign [(r, p x r)])` with `r`
    /// the rotation vector of the smallest rotation taking `k` to `(k + dk) / |k + dk|`,
    /// `dk = (e_kx, e_ky, e_kz)`.
    Turn {
        /// Catalogue indices of `kx`, `ky`, `kz`.
        params: [usize; 3],
        /// The nominal unit direction (base frame, home).
        k: Vector3<f64>,
        /// The centre of the turn (m).
        p: Vector3<f64>,
        /// `+1` for `g`, `-1` for `g^-1`.
        sign: f64,
    },
}

impl FactorKind {
    /// `(r, p x r)`: the twist of a rotation `r` (rad, rotation vector) about `p`.
    pub(crate) fn turn_twist(p: &Vector3<f64>, r: Vector3<f64>) -> Screw {
        Screw {
            w: r,
            v: p.cross(&r),
        }
    }
}

/// A chain with its error catalogue and the factors of every parameter, built once.
#[derive(Debug, Clone)]
pub struct ErrorModel {
    chain: Chain,
    catalogue: Catalogue,
    factors: Vec<Factor>,
}

impl ErrorModel {
    /// The error model of `chain`: its [`Catalogue`] and the factor of every parameter.
    ///
    /// # Errors
    /// As [`Catalogue::new`].
    ///
    /// # Example
    /// The `J.q` columns of `E` are the tool Jacobian's:
    /// ```
    /// use chainacc::{errors::{ErrorModel, ParameterSet}, jacobian, urdf};
    /// let chain = urdf::load_chain("robots/rrr.urdf", &Default::default()).unwrap();
    /// let model = ErrorModel::new(&chain).unwrap();
    /// let cat = model.catalogue();
    /// let set = ParameterSet::with_values(cat, vec![cat.index("joint2.q").unwrap()], vec![0.0]).unwrap();
    /// let q = [0.3, -0.4, 1.1];
    /// let e = model.transfer(&set, &q);
    /// approx::assert_relative_eq!(e.column(0), jacobian::tool(&chain, &q).column(1), epsilon = 1e-15);
    /// ```
    pub fn new(chain: &Chain) -> Result<Self> {
        let catalogue = Catalogue::new(chain)?;
        let mut factors = joint::factors(chain, &catalogue);
        factors.extend(axis::factors(chain, &catalogue));
        factors.extend(origin::factors(chain, &catalogue));
        factors.extend(dh::factors(chain, &catalogue));
        factors.sort_by_key(|f| f.key);
        Ok(Self {
            chain: chain.clone(),
            catalogue,
            factors,
        })
    }

    /// The chain.
    pub fn chain(&self) -> &Chain {
        &self.chain
    }

    /// The parameter catalogue.
    pub fn catalogue(&self) -> &Catalogue {
        &self.catalogue
    }

    pub(crate) fn factors(&self) -> &[Factor] {
        &self.factors
    }

    /// For each catalogue parameter, its column in `set` (`None` when not in it).
    pub fn columns(&self, set: &ParameterSet) -> Vec<Option<usize>> {
        let mut c = vec![None; self.catalogue.len()];
        for (k, &i) in set.indices.iter().enumerate() {
            c[i] = Some(k);
        }
        c
    }

    /// The 6 x N transfer matrix of `set` at `q` (rows `d_x, d_y, d_z, delta_x, delta_y,
    /// delta_z`: m or rad per unit of each parameter).
    pub fn transfer(&self, set: &ParameterSet, q: &[f64]) -> Matrix6xX<f64> {
        let mut ws = Workspace::new(self);
        let mut out = Matrix6xX::zeros(set.len());
        let columns = self.columns(set);
        self.transfer_into(&mut ws, &columns, q, &mut out);
        out
    }

    /// Writes the transfer matrix at `q` into `out` (N columns, one per `Some` of `columns`, from
    /// [`ErrorModel::columns`]); `ws` keeps the partial products for
    /// [`Workspace::partial`].
    ///
    /// # Performance
    /// No allocation. The lengths are not checked (the hot path): `q` has one value per
    /// coordinate and `out` as many columns as `columns` names.
    pub fn transfer_into(
        &self,
        ws: &mut Workspace,
        columns: &[Option<usize>],
        q: &[f64],
        out: &mut Matrix6xX<f64>,
    ) {
        ws.update(&self.chain, q);
        out.fill(0.0);
        let p = ws.point();
        for f in &self.factors {
            let at = &ws.partial[f.body];
            match &f.kind {
                FactorKind::Linear { param, twist } => {
                    if let Some(c) = columns[*param] {
                        let col = tool_rows(&twist.transformed(at), &p);
                        let mut dst = out.column_mut(c);
                        dst += col;
                    }
                }
                FactorKind::Turn {
                    params,
                    k,
                    p: centre,
                    sign,
                } => {
                    for (a, param) in params.iter().enumerate() {
                        if let Some(c) = columns[*param] {
                            // dr/d(dk_a) = k x e_a (the part of e_a along k does not turn k).
                            let r = k.cross(&Vector3::ith(a, 1.0)) * *sign;
                            let tw = FactorKind::turn_twist(centre, r).transformed(at);
                            let mut dst = out.column_mut(c);
                            dst += tool_rows(&tw, &p);
                        }
                    }
                }
            }
        }
    }
}

/// Reusable buffers: the partial products `P_0 .. P_n` and the tool pose at the last `q`.
#[derive(Debug, Clone)]
pub struct Workspace {
    partial: Vec<Pose>,
    pose: Pose,
}

impl Workspace {
    /// Buffers sized for `model`'s chain.
    pub fn new(model: &ErrorModel) -> Self {
        Self {
            partial: vec![Pose::identity(); model.chain.motions().len() + 1],
            pose: *model.chain.home(),
        }
    }

    /// Evaluates the partial products and the tool pose at `q` (no allocation).
    pub fn update(&mut self, chain: &Chain, q: &[f64]) {
        let mut t = Pose::identity();
        self.partial[0] = t;
        for (i, (s, m)) in chain.screws().iter().zip(chain.motions()).enumerate() {
            t *= s.exp(m.value(q));
            self.partial[i + 1] = t;
        }
        self.pose = t * *chain.home();
    }

    /// `P_b(q)`: the product of the first `b` motions' exponentials at the last update.
    pub fn partial(&self, b: usize) -> &Pose {
        &self.partial[b]
    }

    /// The nominal tool pose `T(q)` at the last update.
    pub fn pose(&self) -> &Pose {
        &self.pose
    }

    /// The nominal tool point (m, base frame).
    pub fn point(&self) -> Vector3<f64> {
        self.pose.translation.vector
    }
}

/// The pose-error rows `(v + w x p; w)` of a space twist `(w, v)` for the tool point `p`.
#[inline]
pub fn tool_rows(twist: &Screw, p: &Vector3<f64>) -> Vector6<f64> {
    let d = twist.v + twist.w.cross(p);
    Vector6::new(d.x, d.y, d.z, twist.w.x, twist.w.y, twist.w.z)
}

/// The exponential of any twist `(w, v)` (not only unit screws): the rotation `exp([w])` and the
/// translation `G(w) v`, `G = I + (1 - cos t)/t^2 [w] + (t - sin t)/t^3 [w]^2`, `t = |w|`
/// (series below `t = 1e-4`).
pub fn twist_exp(x: &Screw) -> Pose {
    let t = x.w.norm();
    let k = skew(&x.w);
    let (a, b) = if t < 1e-4 {
        let t2 = t * t;
        (0.5 - t2 / 24.0, 1.0 / 6.0 - t2 / 120.0)
    } else {
        ((1.0 - t.cos()) / (t * t), (t - t.sin()) / (t * t * t))
    };
    let g = Matrix3::identity() + k * a + k * k * b;
    Pose::from_parts(Translation3::from(g * x.v), Rotation3::new(x.w))
}

/// The scaled twist `s x`.
pub(crate) fn scaled(x: &Screw, s: f64) -> Screw {
    Screw {
        w: x.w * s,
        v: x.v * s,
    }
}

/// Checks that a set's DH parameters and the chain agree (they always do for sets of the model's
/// own catalogue); kept for callers that build sets by hand.
pub(crate) fn check_set(model: &ErrorModel, set: &ParameterSet) -> Result<()> {
    if set.indices.iter().any(|&i| i >= model.catalogue.len()) {
        return Err(Error::InvalidInput(
            "the parameter set does not belong to this chain's catalogue".into(),
        ));
    }
    Ok(())
}
