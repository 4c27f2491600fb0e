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

use crate::analysis::result::{PointAnalysis, TrajectoryAnalysis};
use crate::analysis::turning::{Turning, turning};
use crate::dynamics::allowed_inertial::{AllowedInertialReport, allowed_inertial_at};
use crate::dynamics::error_set::{ErrorSet, joint_acceleration_error, torque_errors};
use crate::dynamics::inertial_errors::TorqueErrors;
use crate::dynamics::{Model, Workspace};
use crate::error::{Error, Result};
use crate::model::Chain;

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
    /// The sample indices with a motion (all of a timed trajectory).
    pub samples: Vec<usize>,
    /// The time of each (s).
    pub t: Vec<f64>,
    /// The path parameter of each.
    pub u: Vec<f64>,
    /// The torques at each.
    pub states: Vec<StateTorques>,
    /// The turning values: `J.tau`, and with errors `J.dtau`, `J.dtau_worst`, `J.dqdd`, and the
    /// tool's `dax`, `day`, `daz` (m/s^2).
    pub turning: Vec<Turning>,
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
    let tau = crate::dynamics::rnea_base_frame(&d.model, ws, state[0], state[1], state[2]).to_vec();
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

/// The turning values of a trajectory's torques (see [`TrajectoryTorques::turning`]).
fn turning_values(chain: &Chain, tt: &TrajectoryTorques) -> Vec<Turning> {
    let mut out = Vec::new();
    let t = Some(tt.t.as_slice());
    let mut push = |name: String, unit: &'static str, v: Vec<f64>| {
        if let Some(x) = turning(&name, unit, &v, &tt.u, t) {
            out.push(x);
        }
    };
    for (i, j) in chain.joints().iter().enumerate() {
        let unit = torque_unit(chain, i);
        let col = |f: &dyn Fn(&StateTorques) -> Option<f64>| -> Option<Vec<f64>> {
            tt.states.iter().map(f).collect()
        };
        push(
            format!("{}.tau", j.name),
            unit,
            tt.states.iter().map(|s| s.tau[i]).collect(),
        );
        if let Some(v) = col(&|s| s.errors.as_ref().map(|e| e.linear[i])) {
            push(format!("{}.dtau", j.name), unit, v);
        }
        if let Some(v) = col(&|s| s.errors.as_ref().map(|e| e.worst_case[i])) {
            push(format!("{}.dtau_worst", j.name), unit, v);
        }
        if let Some(v) = col(&|s| s.joint_acceleration_error.as_ref().map(|a| a[i])) {
            let unit = if j.kind.is_rotational() {
                "rad/s^2"
            } else {
                "m/s^2"
            };
            push(format!("{}.dqdd", j.name), unit, v);
        }
    }
    for (k, name) in ["dax", "day", "daz"].iter().enumerate() {
        let v: Option<Vec<f64>> = tt
            .states
            .iter()
            .map(|s| s.tool_acceleration_error.map(|a| a[k]))
            .collect();
        if let Some(v) = v {
            push(name.to_string(), "m/s^2", v);
        }
    }
    out
}

/// The torques at every point and along every timed trajectory of an analysis.
///
/// # Errors
/// As [`state_torques`], naming the point or trajectory (and sample).
pub fn analyse(
    chain: &Chain,
    d: &DynamicsSettings,
    points: &[PointAnalysis],
    trajectories: &[TrajectoryAnalysis],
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
    let mut out_traj = Vec::new();
    for tr in trajectories {
        let mut tt = TrajectoryTorques {
            name: tr.name.clone(),
            samples: Vec::new(),
            t: Vec::new(),
            u: Vec::new(),
            states: Vec::new(),
            turning: Vec::new(),
        };
        for (k, s) in tr.samples.iter().enumerate() {
            let Some(m) = &s.motion else { continue };
            let st = state_torques(chain, d, &mut ws, [&s.q, &m.qd, &m.qdd]).map_err(|e| {
                Error::InvalidInput(format!(
                    "trajectory '{}': sample {k}: dynamics: {e}",
                    tr.name
                ))
            })?;
            tt.samples.push(k);
            tt.t.push(m.t);
            tt.u.push(s.u);
            tt.states.push(st);
        }
        if tt.states.is_empty() {
            continue;
        }
        tt.turning = turning_values(chain, &tt);
        out_traj.push(tt);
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
