//! The inverse problem at the level of velocities and accelerations (the seed's eq. 57 read
//! backwards): from the allowed errors of the tool's velocity `[v; w]` (or acceleration
//! `[a; alpha]`), the allowed errors of the joint rates `J.qd` (or accelerations `J.qdd`), with
//! the other errors (joint values, geometry and, for accelerations, the rates) held at given
//! values.
//!
//! # Behavior
//! The rows of `E_va` are linear in the errors, so the worst case of a limited row `r` is
//! `sum_j |E_rj| |e_j|` over the held errors plus `sum_k |E_rk| |dqd_k|` over the rates. The held
//! part uses up `H_r` of the allowed `A_r`; the rest `A_r - H_r` is shared among the rates by the
//! position-level rules ([`crate::tolerance::joint_tolerances`], equal errors or equal effects):
//! the `J.qd` columns of the velocity rows are the tool Jacobian's, and so are the `J.qdd`
//! columns of the acceleration rows, so the rules apply unchanged to the reduced budget. The rows
//! are named like the pose rows ([`Row`]): `x`, `y`, `z` for the tool point's velocity (m/s) or
//! acceleration (m/s^2), `rx`, `ry`, `rz` for the angular velocity (rad/s) or acceleration
//! (rad/s^2), base axes.

use crate::error::{Error, Result};
use crate::errors::motion::{MotionTransfer, RateErrors};
use crate::model::Chain;
use crate::tolerance::{Allowed, Method, Tolerances, joint_tolerances};
use nalgebra::Matrix6xX;

/// The level of the inverse problem.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Level {
    /// Allowed velocity errors give allowed joint-rate errors.
    Velocity,
    /// Allowed acceleration errors give allowed joint-acceleration errors.
    Acceleration,
}

impl Level {
    /// `velocity` or `acceleration`.
    pub fn name(self) -> &'static str {
        match self {
            Level::Velocity => "velocity",
            Level::Acceleration => "acceleration",
        }
    }

    /// The first of the level's 12 rows of `E_va` (0 or 6).
    pub fn offset(self) -> usize {
        match self {
            Level::Velocity => 0,
            Level::Acceleration => 6,
        }
    }
}

/// The allowed joint-rate (or joint-acceleration) errors for one rule.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RateTolerances {
    /// Velocity or acceleration.
    pub level: Level,
    /// The limited rows and their allowed errors (m/s, rad/s or m/s^2, rad/s^2).
    pub allowed: Vec<(String, f64)>,
    /// Per limited row, the worst case of the held errors `H_r`.
    pub held: Vec<f64>,
    /// The rule's allowed errors for the reduced budgets `A_r - H_r`: per row and combined, per
    /// coordinate (rad/s or m/s; rad/s^2 or m/s^2).
    pub tolerances: Tolerances,
}

/// The errors held at given values.
#[derive(Debug, Clone, Copy)]
pub struct Held<'a> {
    /// The geometric errors (joint values included) of the columns of `E_va`'s geometric block,
    /// taken as bounds.
    pub values: &'a [f64],
    /// The rate errors: `qd` is held for [`Level::Acceleration`]; the rest is unused.
    pub rates: &'a RateErrors,
}

/// The allowed rate (or acceleration) errors, see the [module docs](self).
///
/// # Arguments
/// * `e`: `E_va` at the instant, with the held geometric errors' columns;
/// * `held`: the errors held at given values;
/// * `allowed`: the allowed errors of the limited rows;
/// * `method`, `scales`: as [`joint_tolerances`].
///
/// # Errors
/// [`Error::Tolerance`] when the held errors alone use up the allowed error of a row (naming it);
/// as [`joint_tolerances`].
pub fn allowed_rates(
    chain: &Chain,
    e: &MotionTransfer,
    held: &Held,
    allowed: &Allowed,
    level: Level,
    method: Method,
    scales: Option<&[f64]>,
) -> Result<RateTolerances> {
    let off = level.offset();
    let held_rates = match level {
        Level::Velocity => RateErrors::zeros(chain.dof()),
        Level::Acceleration => RateErrors {
            qd: held.rates.qd.clone(),
            qdd: vec![0.0; chain.dof()],
        },
    };
    let worst = e.worst_case(held.values, &held_rates);
    let mut budgets = Vec::new();
    let mut used = Vec::new();
    for (row, a) in allowed.iter() {
        let h = worst[off + row.index()];
        if h >= a {
            return Err(Error::Tolerance(format!(
                "the held errors alone give a {} error of {h:.3e} in {}, more than the allowed \
                 {a:.3e}: nothing is left for the joint {}",
                level.name(),
                row.name(),
                if level == Level::Velocity {
                    "rates"
                } else {
                    "accelerations"
                }
            )));
        }
        used.push(h);
        budgets.push((row, a - h));
    }
    let block = match level {
        Level::Velocity => &e.rates,
        Level::Acceleration => &e.accelerations,
    };
    let jt = Matrix6xX::from_fn(chain.dof(), |r, c| block[(off + r, c)]);
    let tolerances = joint_tolerances(chain, &jt, &Allowed::from_rows(budgets)?, method, scales)?;
    Ok(RateTolerances {
        level,
        allowed: allowed
            .iter()
            .map(|(r, a)| (r.name().to_string(), a))
            .collect(),
        held: used,
        tolerances,
    })
}
