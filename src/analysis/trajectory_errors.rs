//! The errors along a trajectory with `geometric_errors:`: at every sample of a timed trajectory
//! the velocity and acceleration errors (the seed's eq. 57, [`crate::errors::motion`]) from the
//! section's geometric and joint-rate errors, and the allowed joint-rate errors; and the
//! quantities whose turning values (eq. 58) are reported ([`QUANTITIES`], gathered by
//! [`super::running_errors`]).
//!
//! # Turning values
//! For every component of the first-order (signed) errors: the pose error `dx, dy, dz, drx, dry,
//! drz` (m, rad), and on a timed trajectory the velocity error `dvx .. dwz` (m/s, rad/s) and the
//! acceleration error `dax .. dalphaz` (m/s^2, rad/s^2), base axes; and the worst-case bounds of
//! the magnitudes: `|d|`, `|delta|` as the pose model bounds them (`sum_j |e_j| |E_j|`), `|dv|`,
//! `|dw|`, `|da|`, `|dalpha|` as the norms of the components' worst cases. The maximum and the
//! minimum of each, with the sample, the path parameter `u` and the time.

pub use crate::analysis::result::{JointMinimum, RateMinimum, SampleMotionErrors, SampleRates};

use crate::analysis::motion_errors::Part;
use crate::analysis::result::Sample;
use crate::analysis::settings::GeometricSettings;
use crate::error::Result;
use crate::errors::ParameterSet;
use crate::errors::motion::{MotionTransfer, MotionWorkspace, motion_transfer_into};
use crate::errors::rate_inverse::{Held, Level, RateTolerances, allowed_rates};
use crate::tolerance::{Allowed, Method};
use rayon::prelude::*;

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
