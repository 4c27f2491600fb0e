//! The errors along a trajectory with `geometric_errors:`: at every sample of a timed trajectory
//! the velocity and acceleration errors (the seed's eq. 57, [`crate::errors::motion`]) from the
//! section's geometric and joint-rate errors, and the turning values (eq. 58,
//! [`super::turning`]) of every error component along the path.
//!
//! # Turning values
//! For every component of the first-order (signed) errors: the pose error `dx, dy, dz, drx, dry,
//! drz` (m, rad), and on a timed trajectory the velocity error `dvx .. dwz` (m/s, rad/s) and the
//! acceleration error `dax .. dalphaz` (m/s^2, rad/s^2), base axes; and the worst-case bounds of
//! the magnitudes: `|d|`, `|delta|` as the pose model bounds them (`sum_j |e_j| |E_j|`), `|dv|`,
//! `|dw|`, `|da|`, `|dalpha|` as the norms of the components' worst cases. The maximum and the
//! minimum of each, with the sample, the path parameter `u` and the time.

use crate::analysis::motion_errors::Part;
use crate::analysis::result::Sample;
use crate::analysis::settings::GeometricSettings;
use crate::analysis::turning::{Turning, turning};
use crate::error::Result;
use crate::errors::ParameterSet;
use crate::errors::motion::{MotionTransfer, MotionWorkspace, motion_transfer_into};
use crate::errors::rate_inverse::{Held, Level, RateTolerances, allowed_rates};
use crate::tolerance::{Allowed, Method};
use rayon::prelude::*;

/// The velocity and acceleration errors at one sample (first order, base axes): signed, worst
/// case and RSS, each per axis.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SampleMotionErrors {
    /// `E_va e` of the velocity `[v; w]` (m/s, rad/s).
    pub velocity: Part,
    /// Its worst case `sum_j |E_ij| |e_j|`.
    pub velocity_worst_case: Part,
    /// `E_va e` of the acceleration `[a; alpha]` (m/s^2, rad/s^2).
    pub acceleration: Part,
    /// Its worst case.
    pub acceleration_worst_case: Part,
    /// The RSS `sqrt(sum_j (E_ij e_j)^2)` of the velocity error, per axis (the parameter errors
    /// taken as independent standard deviations; [`MotionTransfer::rss`]).
    pub velocity_rss: Part,
    /// The RSS of the acceleration error, per axis.
    pub acceleration_rss: Part,
}

/// Adds the motion errors to every timed sample (samples without motion are left alone).
///
/// # Errors
/// None in practice (the samples' vectors have the chain's lengths); kept for the caller's `?`.
pub fn add_motion_errors(g: &GeometricSettings, samples: &mut [Sample]) -> Result<()> {
    let columns = g.model.columns(&g.set);
    let dof = g.model.chain().dof();
    samples.par_iter_mut().for_each_init(
        || {
            (
                MotionWorkspace::new(&g.model),
                MotionTransfer::zeros(g.set.len(), dof),
            )
        },
        |(ws, e), s| {
            let Some(m) = &s.motion else { return };
            motion_transfer_into(&g.model, ws, &columns, &s.q, &m.qd, &m.qdd, e);
            let lin = e.apply(&g.set.values, &g.rates);
            let worst = e.worst_case(&g.set.values, &g.rates);
            let rss = e.rss(&g.set.values, &g.rates);
            s.motion_errors = Some(Box::new(SampleMotionErrors {
                velocity: Part::of(&lin, 0),
                velocity_worst_case: Part::of(&worst, 0),
                acceleration: Part::of(&lin, 6),
                acceleration_worst_case: Part::of(&worst, 6),
                velocity_rss: Part::of(&rss, 0),
                acceleration_rss: Part::of(&rss, 6),
            }));
        },
    );
    Ok(())
}

/// The names and units of the turning quantities, in order (see the [module docs](self)).
pub const QUANTITIES: [(&str, &str); 24] = [
    ("dx", "m"),
    ("dy", "m"),
    ("dz", "m"),
    ("drx", "rad"),
    ("dry", "rad"),
    ("drz", "rad"),
    ("dvx", "m/s"),
    ("dvy", "m/s"),
    ("dvz", "m/s"),
    ("dwx", "rad/s"),
    ("dwy", "rad/s"),
    ("dwz", "rad/s"),
    ("dax", "m/s^2"),
    ("day", "m/s^2"),
    ("daz", "m/s^2"),
    ("dalphax", "rad/s^2"),
    ("dalphay", "rad/s^2"),
    ("dalphaz", "rad/s^2"),
    ("worst |d|", "m"),
    ("worst |delta|", "rad"),
    ("worst |dv|", "m/s"),
    ("worst |dw|", "rad/s"),
    ("worst |da|", "m/s^2"),
    ("worst |dalpha|", "rad/s^2"),
];

/// The values of quantity `k` of [`QUANTITIES`] at a sample (`NaN` where it has none).
pub fn quantity(s: &Sample, k: usize) -> f64 {
    let nan = f64::NAN;
    let g = s.geometric.as_ref();
    let m = s.motion_errors.as_ref();
    let norm = |a: &[f64; 3]| (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    match k {
        0..6 => g.map_or(nan, |g| g.linear.0[k]),
        6..9 => m.map_or(nan, |m| m.velocity.linear[k - 6]),
        9..12 => m.map_or(nan, |m| m.velocity.angular[k - 9]),
        12..15 => m.map_or(nan, |m| m.acceleration.linear[k - 12]),
        15..18 => m.map_or(nan, |m| m.acceleration.angular[k - 15]),
        18 => g.map_or(nan, |g| g.worst_case.position_norm),
        19 => g.map_or(nan, |g| g.worst_case.orientation_norm),
        20 => m.map_or(nan, |m| norm(&m.velocity_worst_case.linear)),
        21 => m.map_or(nan, |m| norm(&m.velocity_worst_case.angular)),
        22 => m.map_or(nan, |m| norm(&m.acceleration_worst_case.linear)),
        23 => m.map_or(nan, |m| norm(&m.acceleration_worst_case.angular)),
        _ => nan,
    }
}

/// The turning values of every quantity of [`QUANTITIES`] that the samples have.
pub fn turning_values(samples: &[Sample]) -> Vec<Turning> {
    let u: Vec<f64> = samples.iter().map(|s| s.u).collect();
    let t: Option<Vec<f64>> = samples
        .iter()
        .map(|s| s.motion.as_ref().map(|m| m.t))
        .collect();
    QUANTITIES
        .iter()
        .enumerate()
        .filter_map(|(k, (name, unit))| {
            let v: Vec<f64> = samples.iter().map(|s| quantity(s, k)).collect();
            turning(name, unit, &v, &u, t.as_deref())
        })
        .collect()
}

/// The allowed joint-rate and joint-acceleration errors at one timed sample, from the section's
/// `allowed_velocity` and `allowed_acceleration` (see [`add_allowed_rates`]).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SampleRates {
    /// The joint value errors `J.q` held (rad or m): the first method's all-axes allowed joint
    /// errors at the sample (0 for a joint it leaves unconstrained).
    pub held_q: Vec<f64>,
    /// With allowed velocity errors: the allowed joint-rate errors, equal errors then equal
    /// effects (a rule that cannot be applied is a note).
    /// In JSON, compact: per rule its `method`, `allowed` rows, `held` worst cases, `combined`
    /// (all rows at once) and per row (`axes`) the joints' allowed errors.
    #[serde(skip_serializing_if = "Vec::is_empty", serialize_with = "compact")]
    pub velocity: Vec<RateTolerances>,
    /// With allowed acceleration errors: the allowed joint-acceleration errors.
    #[serde(skip_serializing_if = "Vec::is_empty", serialize_with = "compact")]
    pub acceleration: Vec<RateTolerances>,
    /// Rules that could not be applied, with the reason.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub notes: Vec<String>,
}

/// The rules' results without the sensitivities and conditioning (kept small: one per sample).
fn compact<S: serde::Serializer>(
    list: &[RateTolerances],
    s: S,
) -> std::result::Result<S::Ok, S::Error> {
    use serde::ser::SerializeSeq;
    let mut seq = s.serialize_seq(Some(list.len()))?;
    for r in list {
        let axes: Vec<serde_json::Value> = r
            .tolerances
            .axes
            .iter()
            .map(|a| serde_json::json!({ "axis": a.axis, "joints": a.joints }))
            .collect();
        seq.serialize_element(&serde_json::json!({
            "method": r.tolerances.method,
            "allowed": r.allowed,
            "held": r.held,
            "combined": r.tolerances.combined,
            "axes": axes,
        }))?;
    }
    seq.end()
}

/// The inverse at velocity level at every timed sample: from the allowed errors of the tool's
/// velocity (and acceleration), the allowed joint-rate (and joint-acceleration) errors by equal
/// errors and equal effects ([`crate::errors::rate_inverse`]), with the joint value errors `J.q`
/// held at the position-level tolerances of the sample (the first method's all-axes allowed
/// joint errors, in place of any `J.q` of the section), the section's other geometric errors at
/// their values and, for accelerations, its `J.qd` errors.
///
/// # Errors
/// None in practice (the catalogue names every joint's `J.q`); kept for the caller's `?`.
pub fn add_allowed_rates(
    g: &GeometricSettings,
    scales: Option<&[f64]>,
    samples: &mut [Sample],
) -> Result<()> {
    if g.allowed_velocity.is_none() && g.allowed_acceleration.is_none() {
        return Ok(());
    }
    let chain = g.model.chain();
    let cat = g.model.catalogue();
    let mut indices = g.set.indices.clone();
    let mut values = g.set.values.clone();
    let mut slots = Vec::with_capacity(chain.dof());
    for j in chain.joints() {
        let i = cat.index(&format!("{}.q", j.name))?;
        match indices.iter().position(|&k| k == i) {
            Some(k) => slots.push(k),
            None => {
                slots.push(indices.len());
                indices.push(i);
                values.push(0.0);
            }
        }
    }
    let set = ParameterSet::with_values(cat, indices, values)?;
    let columns = g.model.columns(&set);
    samples.par_iter_mut().for_each_init(
        || {
            (
                MotionWorkspace::new(&g.model),
                MotionTransfer::zeros(set.len(), chain.dof()),
                set.values.clone(),
            )
        },
        |(ws, e, vals), s| {
            let Some(m) = &s.motion else { return };
            let Some(tol) = s.tolerances.first() else {
                return;
            };
            let held_q: Vec<f64> = tol
                .combined
                .iter()
                .map(|t| t.value().unwrap_or(0.0))
                .collect();
            for (&k, &v) in slots.iter().zip(&held_q) {
                vals[k] = v;
            }
            motion_transfer_into(&g.model, ws, &columns, &s.q, &m.qd, &m.qdd, e);
            let held = Held {
                values: vals,
                rates: &g.rates,
            };
            let mut notes = Vec::new();
            let mut inverse = |allowed: &Option<Allowed>, lv: Level| -> Vec<RateTolerances> {
                let Some(a) = allowed else { return Vec::new() };
                [Method::EqualErrors, Method::EqualEffects]
                    .into_iter()
                    .filter_map(|method| {
                        match allowed_rates(chain, e, &held, a, lv, method, scales) {
                            Ok(t) => Some(t),
                            Err(err) => {
                                notes.push(format!("{} {}: {err}", lv.name(), method.title()));
                                None
                            }
                        }
                    })
                    .collect()
            };
            let velocity = inverse(&g.allowed_velocity, Level::Velocity);
            let acceleration = inverse(&g.allowed_acceleration, Level::Acceleration);
            s.allowed_rates = Some(Box::new(SampleRates {
                held_q,
                velocity,
                acceleration,
                notes,
            }));
        },
    );
    Ok(())
}

/// Where one joint's allowed rate (or acceleration) error is smallest along a trajectory.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct JointMinimum {
    /// The smallest all-rows allowed error (rad/s or m/s; rad/s^2 or m/s^2).
    pub value: f64,
    /// The sample (the first, on a tie).
    pub sample: usize,
    /// Its path parameter.
    pub u: f64,
    /// Its time (s).
    pub t: f64,
}

/// The smallest allowed joint-rate (or joint-acceleration) errors of one rule along a trajectory.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RateMinimum {
    /// Velocity (joint rates) or acceleration (joint accelerations).
    pub level: Level,
    /// Equal errors or equal effects.
    pub method: Method,
    /// Per joint, the smallest of its all-rows allowed errors over the samples (`None` when no
    /// sample limits it).
    pub joints: Vec<Option<JointMinimum>>,
    /// Samples where the rule could not be applied (the held errors alone use up an allowed
    /// error: no joint-rate error is allowed there).
    pub failed_samples: Vec<usize>,
}

/// The smallest allowed errors per level, rule and joint over the samples with
/// [`Sample::allowed_rates`] (empty when none has them), each naming its sample by
/// [`Sample::index`]: one pass of [`super::running_errors::RunningRates`] over every sample (a
/// streamed trajectory takes the same reduction block by block).
pub fn rate_minima(samples: &[Sample]) -> Vec<RateMinimum> {
    let mut running = super::running_errors::RunningRates::default();
    running.add(samples);
    running.minima()
}
