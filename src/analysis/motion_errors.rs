//! The errors of the tool's velocity and acceleration at one instant (the seed's eq. 57): the
//! nominal motion, the linear error `E_va e`, the worst case `sum_j |E_ij| |e_j|`, the RSS and
//! the exact error of the actual chain ([`crate::errors::motion`]); with allowed errors, the
//! allowed joint-rate and joint-acceleration errors ([`crate::errors::rate_inverse`]).
//!
//! Every block is split into `linear` (the tool point's, m/s or m/s^2, base axes) and `angular`
//! (rad/s or rad/s^2) parts.

use crate::error::Result;
use crate::errors::motion::{
    MatrixVa, RateErrors, Vector12, actual_motion, motion_transfer, motion_vector,
};
use crate::errors::rate_inverse::{Held, Level, RateTolerances, allowed_rates};
use crate::errors::{ErrorModel, ParameterSet};
use crate::kinematics::motion::tool_motion;
use crate::tolerance::{Allowed, Method};

/// A linear and an angular 3-vector.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Part {
    /// Of the tool point (m/s or m/s^2).
    pub linear: [f64; 3],
    /// Angular (rad/s or rad/s^2).
    pub angular: [f64; 3],
}

impl Part {
    /// The part of `v` starting at row `off` (0 velocity, 6 acceleration).
    pub fn of(v: &Vector12, off: usize) -> Self {
        Self {
            linear: [v[off], v[off + 1], v[off + 2]],
            angular: [v[off + 3], v[off + 4], v[off + 5]],
        }
    }

    /// `|linear|` and `|angular|`.
    pub fn norms(&self) -> [f64; 2] {
        let n = |a: &[f64; 3]| (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
        [n(&self.linear), n(&self.angular)]
    }
}

/// The errors of one level (velocity or acceleration).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct LevelErrors {
    /// The nominal motion.
    pub nominal: Part,
    /// `E_va e` (first order, signed).
    pub linear_error: Part,
    /// `sum_j |E_ij| |e_j|` (magnitudes).
    pub worst_case: Part,
    /// The exact error of the actual chain (signed).
    pub exact_error: Part,
    /// `sqrt(sum_j (E_ij e_j)^2)`.
    pub rss: Part,
}

/// The velocity and acceleration errors at one instant.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MotionErrors {
    /// The joint rates (rad/s or m/s).
    pub qd: Vec<f64>,
    /// The joint accelerations (rad/s^2 or m/s^2).
    pub qdd: Vec<f64>,
    /// The joint-rate and joint-acceleration errors given.
    pub rate_errors: RateErrors,
    /// Velocity `[v; w]`.
    pub velocity: LevelErrors,
    /// Acceleration `[a; alpha]`.
    pub acceleration: LevelErrors,
    /// The names of the columns of `motion_transfer`: the set's, then `J.qd`, then `J.qdd`.
    pub motion_parameters: Vec<String>,
    /// `E_va`, 12 rows (`v_x .. w_z, a_x .. alpha_z`) of as many columns as parameters.
    #[serde(serialize_with = "rows12")]
    pub motion_transfer: MatrixVa,
    /// With allowed velocity errors: the allowed joint-rate errors (equal errors, equal effects).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub allowed_rates: Vec<RateTolerances>,
    /// With allowed acceleration errors: the allowed joint-acceleration errors.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub allowed_accelerations: Vec<RateTolerances>,
    /// Rules that could not be applied, with the reason.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub notes: Vec<String>,
}

fn rows12<S: serde::Serializer>(m: &MatrixVa, s: S) -> std::result::Result<S::Ok, S::Error> {
    use serde::ser::SerializeSeq;
    let mut seq = s.serialize_seq(Some(12))?;
    for r in 0..12 {
        let row: Vec<f64> = m.row(r).iter().copied().collect();
        seq.serialize_element(&row)?;
    }
    seq.end()
}

/// What the inverse at velocity level is asked.
#[derive(Debug, Clone, Default)]
pub struct MotionOptions {
    /// Allowed velocity errors (m/s, rad/s).
    pub allowed_velocity: Option<Allowed>,
    /// Allowed acceleration errors (m/s^2, rad/s^2).
    pub allowed_acceleration: Option<Allowed>,
    /// Per-joint scale factors for equal errors (chains that mix R and P joints).
    pub scales: Option<Vec<f64>>,
}

/// The velocity and acceleration errors of `set` and `rates` at `q`, `qd`, `qdd`.
///
/// # Errors
/// [`crate::Error::InvalidInput`] for vectors of the wrong length or not finite; axis-direction
/// errors that cancel a direction. A rule of the inverse that cannot be applied is a note.
///
/// # Example
/// ```
/// use chainacc::analysis::motion_errors::{motion_errors_at, MotionOptions};
/// use chainacc::{config::params_file, errors::ErrorModel};
/// let chain = chainacc::urdf::load_chain("robots/rrr.urdf", &Default::default()).unwrap();
/// let model = ErrorModel::new(&chain).unwrap();
/// let (set, rates) = params_file::parse_with_rates(&chain, model.catalogue(), "joint1.qd: 0.01 rad/s\n", "p").unwrap();
/// let m = motion_errors_at(&model, &set, &rates, &[0.3, 0.4, -1.0], &[0.5, 0.0, 0.0], &[0.0; 3], &MotionOptions::default()).unwrap();
/// // Joint 1 turns about the base z axis: its rate error turns the tool by 0.01 rad/s about z.
/// approx::assert_relative_eq!(m.velocity.linear_error.angular[2], 0.01, epsilon = 1e-15);
/// ```
pub fn motion_errors_at(
    model: &ErrorModel,
    set: &ParameterSet,
    rates: &RateErrors,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    opts: &MotionOptions,
) -> Result<MotionErrors> {
    let chain = model.chain();
    let e = motion_transfer(model, set, q, qd, qdd)?;
    let nominal = motion_vector(&tool_motion(chain, q, qd, qdd));
    let exact = motion_vector(&actual_motion(model, set, rates, q, qd, qdd)?) - nominal;
    let linear = e.apply(&set.values, rates);
    let worst = e.worst_case(&set.values, rates);
    let rss = e.rss(&set.values, rates);
    let level = |off| LevelErrors {
        nominal: Part::of(&nominal, off),
        linear_error: Part::of(&linear, off),
        worst_case: Part::of(&worst, off),
        exact_error: Part::of(&exact, off),
        rss: Part::of(&rss, off),
    };
    let mut names = set.names(model.catalogue());
    for suffix in ["qd", "qdd"] {
        names.extend(
            chain
                .joints()
                .iter()
                .map(|j| format!("{}.{suffix}", j.name)),
        );
    }
    let mut notes = Vec::new();
    let held = Held {
        values: &set.values,
        rates,
    };
    let mut inverse = |allowed: &Option<Allowed>, lv: Level| -> Vec<RateTolerances> {
        let Some(a) = allowed else { return Vec::new() };
        [Method::EqualErrors, Method::EqualEffects]
            .into_iter()
            .filter_map(|m| {
                match allowed_rates(chain, &e, &held, a, lv, m, opts.scales.as_deref()) {
                    Ok(t) => Some(t),
                    Err(err) => {
                        notes.push(format!("{} {}: {err}", lv.name(), m.title()));
                        None
                    }
                }
            })
            .collect()
    };
    let allowed_rates = inverse(&opts.allowed_velocity, Level::Velocity);
    let allowed_accelerations = inverse(&opts.allowed_acceleration, Level::Acceleration);
    Ok(MotionErrors {
        qd: qd.to_vec(),
        qdd: qdd.to_vec(),
        rate_errors: rates.clone(),
        velocity: level(0),
        acceleration: level(6),
        motion_parameters: names,
        motion_transfer: e.full(),
        allowed_rates,
        allowed_accelerations,
        notes,
    })
}
