//! The `dynamics:` section of an analysis: the torques and their errors at every point (held
//! still) and along every timed trajectory (the seed's eq. 37-41).
//!
//! At each sample of a timed trajectory, from its `q`, `q'`, `q''`:
//! - the nominal torques `tau = M q'' + c + g` ([`crate::dynamics::rnea`]);
//! - with parameter errors (MD-type and geometric/joint, [`ErrorSet`]): the linear torque errors
//!   `dtau = sum dtau/dp dp`, the worst case `sum |dtau/dp| |dp|` (the half-width of the error
//!   band), the RSS;
//! - the joint-acceleration error `dq'' = -M^-1 dtau` of the actual robot driven by the nominal
//!   torques, and the tool acceleration error `J_t dq''` it causes (eq. 39-40);
//! - the **turning values** (eq. 41): the largest and smallest of every one of these along the
//!   path, with the sample, `u` and `t` ([`crate::analysis::turning`]).
//!
//! At a point: one state, the analysed branch's `q` with zero rates: the torques are the gravity
//! torques, and their errors.

use crate::analysis::result::{PointAnalysis, Sample, TrajectoryAnalysis};
use crate::analysis::turning::{Extreme, Turning, extreme_samples, track, turning};
use crate::dynamics::allowed_inertial::{AllowedInertialReport, allowed_inertial_at};
use crate::dynamics::error_set::{ErrorSet, joint_acceleration_error, torque_errors};
use crate::dynamics::inertial_errors::TorqueErrors;
use crate::dynamics::{Model, Workspace};
use crate::error::{Error, Result};
use crate::model::Chain;
use rayon::prelude::*;

/// The validated `dynamics:` section.
#[derive(Debug, Clone)]
pub struct DynamicsSettings {
    /// The dynamic model (with the section's gravity).
    pub model: Model,
    /// The parameter errors, when given.
    pub errors: Option<ErrorSet>,
    /// The allowed torque error of each joint (N m or N), when given: the allowed
    /// inertial-parameter errors at every point.
    pub allowed_torque: Option<Vec<f64>>,
}

/// The torques at one state and their errors.
#[derive(Debug, Clone, serde::Serialize)]
pub struct StateTorques {
    /// The nominal torques (N m or N, one per joint).
    pub tau: Vec<f64>,
    /// The torque errors (with parameter errors).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub errors: Option<TorqueErrors>,
    /// `dq'' = -M^-1 dtau` (rad/s^2 or m/s^2) of the linear torque errors.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub joint_acceleration_error: Option<Vec<f64>>,
    /// The tool acceleration error `J_t dq''` (m/s^2 then rad/s^2, base axes).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tool_acceleration_error: Option<[f64; 6]>,
}

/// The torques at a point.
#[derive(Debug, Clone, serde::Serialize)]
pub struct PointTorques {
    /// The point's name.
    pub name: String,
    /// The analysed branch's joint values (rad or m).
    pub q: Vec<f64>,
    /// Torques held still there.
    pub torques: StateTorques,
    /// With `allowed_torque`: the allowed inertial-parameter errors held still there, by equal
    /// errors and equal effects ([`crate::dynamics::allowed_inertial::allowed_inertial_at`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub allowed_inertial_errors: Option<AllowedInertialReport>,
}

/// The torques along a timed trajectory.
#[derive(Debug, Clone, serde::Serialize)]
pub struct TrajectoryTorques {
    /// The trajectory's name.
    pub name: String,
    /// The sample indices ([`Sample::index`]) with a motion (all of a timed trajectory; of a
    /// streamed one, its kept samples), in path order.
    pub samples: Vec<usize>,
    /// The time of each (s).
    pub t: Vec<f64>,
    /// The path parameter of each.
    pub u: Vec<f64>,
    /// The torques at each.
    pub states: Vec<StateTorques>,
    /// The turning values: `J.tau`, and with errors `J.dtau`, `J.dtau_worst`, `J.dqdd`, and the
    /// tool's `dax`, `day`, `daz` (m/s^2); over every sample, also of a streamed trajectory.
    pub turning: Vec<Turning>,
}

impl TrajectoryTorques {
    /// The position in `t`, `u` and `states` of sample `index` ([`Sample::index`]), if it is
    /// there (every sample of a timed trajectory is, unless it was streamed).
    pub fn position(&self, index: usize) -> Option<usize> {
        let k = self.samples.partition_point(|&i| i < index);
        (self.samples.get(k) == Some(&index)).then_some(k)
    }
}

/// Everything the `dynamics:` section gives.
#[derive(Debug, Clone, serde::Serialize)]
pub struct DynamicsAnalysis {
    /// Gravity (m/s^2, base frame).
    pub gravity: [f64; 3],
    /// The parameter errors' names (empty without errors).
    pub parameters: Vec<String>,
    /// The torque units per joint (`N m` or `N`).
    pub torque_units: Vec<&'static str>,
    /// One entry per point.
    pub points: Vec<PointTorques>,
    /// One entry per timed trajectory (untimed ones have no rates: no entry).
    pub trajectories: Vec<TrajectoryTorques>,
}

/// `N m` for a revolute joint, `N` for a prismatic one.
pub fn torque_unit(chain: &Chain, i: usize) -> &'static str {
    if chain.joints()[i].kind.is_rotational() {
        "N m"
    } else {
        "N"
    }
}

/// The torques at one state and their errors.
///
/// # Errors
/// A mass matrix that is not positive definite, a negative perturbed mass.
pub fn state_torques(
    chain: &Chain,
    d: &DynamicsSettings,
    ws: &mut Workspace,
    state: [&[f64]; 3],
) -> Result<StateTorques> {
    let tau = crate::dynamics::rnea(&d.model, ws, state[0], state[1], state[2]).to_vec();
    let Some(e) = &d.errors else {
        return Ok(StateTorques {
            tau,
            errors: None,
            joint_acceleration_error: None,
            tool_acceleration_error: None,
        });
    };
    let t = torque_errors(chain, &d.model, ws, state, e)?;
    let (dq, tool) = joint_acceleration_error(chain, &d.model, ws, state[0], &t.linear)?;
    Ok(StateTorques {
        tau,
        errors: Some(t),
        joint_acceleration_error: Some(dq),
        tool_acceleration_error: Some(tool),
    })
}

/// A turning quantity of the torques (see [`TrajectoryTorques::turning`]).
#[derive(Debug, Clone, Copy)]
enum Quantity {
    /// The nominal torque of joint `i`.
    Tau(usize),
    /// Its linear error.
    Dtau(usize),
    /// Its worst-case error.
    Worst(usize),
    /// The joint-acceleration error of joint `i`.
    Dqdd(usize),
    /// Component `k` (x, y, z) of the tool acceleration error.
    Tool(usize),
}

impl Quantity {
    /// Its value at state `s` (`None` without parameter errors, except the nominal torque).
    fn of(self, s: &StateTorques) -> Option<f64> {
        match self {
            Self::Tau(i) => Some(s.tau[i]),
            Self::Dtau(i) => s.errors.as_ref().map(|e| e.linear[i]),
            Self::Worst(i) => s.errors.as_ref().map(|e| e.worst_case[i]),
            Self::Dqdd(i) => s.joint_acceleration_error.as_ref().map(|a| a[i]),
            Self::Tool(k) => s.tool_acceleration_error.map(|a| a[k]),
        }
    }
}

/// The turning quantities of `chain`'s torques, in their report order: per joint `tau`, `dtau`,
/// `dtau_worst`, `dqdd`, then the tool's `dax`, `day`, `daz`; with their names and SI units.
fn quantities(chain: &Chain) -> Vec<(String, &'static str, Quantity)> {
    let mut out = Vec::new();
    for (i, j) in chain.joints().iter().enumerate() {
        let unit = torque_unit(chain, i);
        let rate = if j.kind.is_rotational() {
            "rad/s^2"
        } else {
            "m/s^2"
        };
        out.push((format!("{}.tau", j.name), unit, Quantity::Tau(i)));
        out.push((format!("{}.dtau", j.name), unit, Quantity::Dtau(i)));
        out.push((format!("{}.dtau_worst", j.name), unit, Quantity::Worst(i)));
        out.push((format!("{}.dqdd", j.name), rate, Quantity::Dqdd(i)));
    }
    for (k, name) in ["dax", "day", "daz"].iter().enumerate() {
        out.push((name.to_string(), "m/s^2", Quantity::Tool(k)));
    }
    out
}

/// The turning values of a trajectory's torques (see [`TrajectoryTorques::turning`]), by one
/// scan of all its states: a quantity that some state lacks is left out.
fn turning_values(chain: &Chain, tt: &TrajectoryTorques) -> Vec<Turning> {
    let t = Some(tt.t.as_slice());
    quantities(chain)
        .into_iter()
        .filter_map(|(name, unit, q)| {
            let v: Vec<f64> = tt.states.iter().map(|s| q.of(s)).collect::<Option<_>>()?;
            turning(&name, unit, &v, &tt.u, t)
        })
        .collect()
}

/// The turning values of the torques of a streamed timed trajectory, as a running reduction over
/// its blocks: the quantities and rules of [`turning_values`] over every sample at once
/// (non-finite values skipped, the first sample kept on a tie, a quantity some sample lacks left
/// out), each extreme naming its sample by [`Sample::index`].
#[derive(Debug, Clone)]
pub struct RunningTorqueTurning {
    /// Name, unit and quantity, in report order.
    quantities: Vec<(String, &'static str, Quantity)>,
    /// Per quantity, `(max, min)` once a finite value was seen.
    extremes: Vec<Option<(Extreme, Extreme)>>,
    /// Per quantity, whether a sample lacked it.
    missing: Vec<bool>,
}

impl RunningTorqueTurning {
    /// No sample seen yet, for the torques of `chain`.
    pub fn new(chain: &Chain) -> Self {
        let quantities = quantities(chain);
        let m = quantities.len();
        Self {
            quantities,
            extremes: vec![None; m],
            missing: vec![false; m],
        }
    }

    /// Takes in the next samples (in path order, after those seen before): those with a motion
    /// and torques ([`Sample::torques`]).
    pub fn add(&mut self, samples: &[Sample]) {
        for s in samples {
            let (Some(m), Some(st)) = (&s.motion, &s.torques) else {
                continue;
            };
            for ((_, _, q), (slot, missing)) in self
                .quantities
                .iter()
                .zip(self.extremes.iter_mut().zip(&mut self.missing))
            {
                let Some(value) = q.of(st) else {
                    *missing = true;
                    continue;
                };
                if !value.is_finite() {
                    continue;
                }
                let here = Extreme {
                    value,
                    sample: s.index,
                    u: s.u,
                    t: Some(m.t),
                };
                track(slot, here);
            }
        }
    }

    /// The samples holding an extreme so far (to be kept).
    pub fn candidates(&self) -> Vec<usize> {
        extreme_samples(&self.extremes)
    }

    /// The turning values, in the order of [`turning_values`].
    pub fn turning(&self) -> Vec<Turning> {
        self.quantities
            .iter()
            .zip(self.extremes.iter().zip(&self.missing))
            .filter_map(|((name, unit, _), (e, &missing))| {
                let (max, min) = e.filter(|_| !missing)?;
                Some(Turning {
                    name: name.clone(),
                    unit,
                    max,
                    min,
                })
            })
            .collect()
    }
}

/// The torques at sample `s` of a trajectory, from its joint values, rates and accelerations
/// (`None` without a motion: an untimed sample).
///
/// # Errors
/// As [`state_torques`], naming the sample (by [`Sample::index`]).
pub fn sample_torques(
    chain: &Chain,
    d: &DynamicsSettings,
    ws: &mut Workspace,
    s: &Sample,
) -> Result<Option<StateTorques>> {
    let Some(m) = &s.motion else { return Ok(None) };
    state_torques(chain, d, ws, [&s.q, &m.qd, &m.qdd])
        .map(Some)
        .map_err(|e| Error::InvalidInput(format!("sample {}: dynamics: {e}", s.index)))
}

/// Sets [`Sample::torques`] of every sample of a block with a motion ([`sample_torques`]), the
/// samples in parallel (one dynamics workspace per thread).
///
/// # Errors
/// As [`sample_torques`], at the first sample (in path order) that fails.
pub fn add_torques(chain: &Chain, d: &DynamicsSettings, samples: &mut [Sample]) -> Result<()> {
    let torques: Vec<Result<Option<StateTorques>>> = samples
        .par_iter()
        .map_init(
            || Workspace::new(&d.model),
            |ws, s| sample_torques(chain, d, ws, s),
        )
        .collect();
    for (s, t) in samples.iter_mut().zip(torques) {
        s.torques = t?.map(Box::new);
    }
    Ok(())
}

/// The torques of a streamed trajectory `name` from its kept samples (taking their
/// [`Sample::torques`]) and the turning values of all its samples (`turning`, from
/// [`RunningTorqueTurning`]); `None` when no kept sample has torques.
pub fn kept_torques(
    name: &str,
    kept: &mut [Sample],
    turning: Vec<Turning>,
) -> Option<TrajectoryTorques> {
    let mut tt = TrajectoryTorques {
        name: name.to_string(),
        samples: Vec::new(),
        t: Vec::new(),
        u: Vec::new(),
        states: Vec::new(),
        turning,
    };
    for s in kept {
        let (Some(m), Some(st)) = (&s.motion, s.torques.take()) else {
            continue;
        };
        tt.samples.push(s.index);
        tt.t.push(m.t);
        tt.u.push(s.u);
        tt.states.push(*st);
    }
    (!tt.states.is_empty()).then_some(tt)
}

/// The torques at every point and along every timed trajectory of an analysis; for a streamed
/// trajectory (`streamed[i]` for `trajectories[i]`, when `Some`) the torques its analysis
/// gathered ([`kept_torques`]).
///
/// # Errors
/// As [`state_torques`], naming the point or trajectory (and sample).
pub fn analyse(
    chain: &Chain,
    d: &DynamicsSettings,
    points: &[PointAnalysis],
    trajectories: &[TrajectoryAnalysis],
    streamed: Vec<Option<TrajectoryTorques>>,
) -> Result<DynamicsAnalysis> {
    let mut ws = Workspace::new(&d.model);
    let zero = vec![0.0; chain.dof()];
    let mut out_points = Vec::new();
    for p in points {
        let q = p.branches[p.chosen].q.clone();
        let at = |e: Error| Error::InvalidInput(format!("point '{}': dynamics: {e}", p.name));
        let torques = state_torques(chain, d, &mut ws, [&q, &zero, &zero]).map_err(at)?;
        let allowed_inertial_errors = d
            .allowed_torque
            .as_ref()
            .map(|allowed| {
                allowed_inertial_at(
                    chain,
                    &d.model,
                    &mut ws,
                    [&q, &zero, &zero],
                    allowed,
                    d.errors.as_ref(),
                )
                .map_err(|e| at(Error::InvalidInput(format!("allowed_torque: {e}"))))
            })
            .transpose()?;
        out_points.push(PointTorques {
            name: p.name.clone(),
            q,
            torques,
            allowed_inertial_errors,
        });
    }
    // A streamed trajectory's torques were gathered while it was analysed.
    let mut out_traj = Vec::new();
    for (tr, done) in trajectories.iter().zip(streamed) {
        let tt = match done {
            Some(tt) => Some(tt),
            None => trajectory_torques(chain, d, &mut ws, tr)?,
        };
        out_traj.extend(tt);
    }
    let g = d.model.gravity();
    Ok(DynamicsAnalysis {
        gravity: [g.x, g.y, g.z],
        parameters: d.errors.as_ref().map(ErrorSet::names).unwrap_or_default(),
        torque_units: (0..chain.dof()).map(|i| torque_unit(chain, i)).collect(),
        points: out_points,
        trajectories: out_traj,
    })
}

/// The torques along trajectory `tr` held in memory, at every sample with a motion, and their
/// turning values (`None` for an untimed trajectory).
///
/// # Errors
/// As [`sample_torques`], naming the trajectory.
fn trajectory_torques(
    chain: &Chain,
    d: &DynamicsSettings,
    ws: &mut Workspace,
    tr: &TrajectoryAnalysis,
) -> Result<Option<TrajectoryTorques>> {
    let mut tt = TrajectoryTorques {
        name: tr.name.clone(),
        samples: Vec::new(),
        t: Vec::new(),
        u: Vec::new(),
        states: Vec::new(),
        turning: Vec::new(),
    };
    for s in &tr.samples {
        let Some(m) = &s.motion else { continue };
        let at = |e: Error| Error::InvalidInput(format!("trajectory '{}': {e}", tr.name));
        let Some(st) = sample_torques(chain, d, ws, s).map_err(at)? else {
            continue;
        };
        tt.samples.push(s.index);
        tt.t.push(m.t);
        tt.u.push(s.u);
        tt.states.push(st);
    }
    if tt.states.is_empty() {
        return Ok(None);
    }
    tt.turning = turning_values(chain, &tt);
    Ok(Some(tt))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::{LoadedConfig, Source};

    /// Block by block, the turning values of the torques equal those of one scan of every state
    /// ([`turning_values`]), ties included: the samples of a short timed R-R-R line with the
    /// bundled parameter errors, each repeated (equal values at two samples) and the path walked
    /// back.
    #[test]
    fn running_torque_turning_values_equal_one_scan_ties_included() {
        let text =
            std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/configs/rrr.yaml"))
                .unwrap();
        let section = &text[text.find("\ndynamics:").unwrap() + 1..];
        let yaml = format!(
            "robot: {{ urdf: {}/robots/rrr.urdf }}\n\
             allowed: {{ x: 7.5 mm, y: 7.5 mm, z: 12.5 mm }}\n\
             trajectories:\n  - name: AB\n    line: {{ from: [-0.5, 1.5, 1.5], to: [0.0, 1.6, 1.4] }}\n    \
             samples: 9\n    seed: [0.26, 0.64, -1.37]\n    timing: {{ duration: 2 s, profile: quintic }}\n{section}",
            env!("CARGO_MANIFEST_DIR"),
        );
        let cfg = LoadedConfig::parse(yaml, Source::File("x.yaml".into())).unwrap();
        let (chain, settings) = cfg.resolve().unwrap();
        let a = cfg.analyze().unwrap();
        let tt = &a.dynamics.as_ref().unwrap().trajectories[0];
        let one: Vec<Sample> = a.trajectories[0]
            .samples
            .iter()
            .zip(&tt.states)
            .map(|(s, st)| Sample {
                torques: Some(Box::new(st.clone())),
                ..s.clone()
            })
            .collect();
        let samples = crate::analysis::running_errors::doubled_and_walked_back(&one);
        let all = TrajectoryTorques {
            name: "AB".into(),
            samples: (0..samples.len()).collect(),
            t: samples
                .iter()
                .map(|s| s.motion.as_ref().unwrap().t)
                .collect(),
            u: samples.iter().map(|s| s.u).collect(),
            states: samples
                .iter()
                .map(|s| *s.torques.clone().unwrap())
                .collect(),
            turning: Vec::new(),
        };
        let expected = turning_values(&chain, &all);
        assert_eq!(expected.len(), 3 * 4 + 3);
        // The doubled path's first extreme is at twice the sample of the single one.
        let doubled: Vec<Turning> = tt
            .turning
            .iter()
            .map(|r| {
                let mut r = r.clone();
                r.max.sample *= 2;
                r.min.sample *= 2;
                r
            })
            .collect();
        assert_eq!(expected, doubled);
        for block in [1, 2, 3, 5, samples.len()] {
            let mut running = RunningTorqueTurning::new(&chain);
            for chunk in samples.chunks(block) {
                running.add(chunk);
            }
            assert_eq!(running.turning(), expected, "blocks of {block}");
            for r in &expected {
                assert!(running.candidates().contains(&r.max.sample));
                assert!(running.candidates().contains(&r.min.sample));
            }
        }
        // Torques computed per sample in parallel are those of the serial analysis.
        let mut again = a.trajectories[0].samples.clone();
        add_torques(&chain, settings.dynamics.as_ref().unwrap(), &mut again).unwrap();
        for (s, st) in again.iter().zip(&tt.states) {
            assert_eq!(
                serde_json::to_value(s.torques.as_deref().unwrap()).unwrap(),
                serde_json::to_value(st).unwrap()
            );
        }
    }
}
