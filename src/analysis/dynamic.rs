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
//!   path, with the sample, `u` and `t`, a running reduction over the blocks
//!   ([`crate::analysis::running_torques`]).
//!
//! At a point: one state, the analysed branch's `q` with zero rates: the torques are the gravity
//! torques, and their errors.

pub use crate::analysis::result::{
    DynamicsAnalysis, PointTorques, StateTorques, TrajectoryTorques,
};
pub use crate::analysis::settings::DynamicsSettings;

use crate::analysis::result::{PointAnalysis, Sample, torque_unit};
use crate::analysis::turning::Turning;
use crate::dynamics::Workspace;
use crate::dynamics::allowed_inertial::allowed_inertial_at;
use crate::dynamics::error_set::{ErrorSet, joint_acceleration_error, torque_errors};
use crate::error::{Error, Result};
use crate::model::Chain;
use rayon::prelude::*;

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

/// The torques of timed trajectory `name` from its kept samples (taking their
/// [`Sample::torques`]) and the turning values of all its samples (`turning`, from
/// [`crate::analysis::running_torques::RunningTorqueTurning`]); `None` when no kept sample has
/// torques.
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

/// The torques at every point (held still, with the allowed inertial-parameter errors when
/// asked), and along every timed trajectory those its analysis gathered (`trajectories[i]` for
/// trajectory `i` of the settings, `None` when it has none: untimed).
///
/// # Errors
/// As [`state_torques`], naming the point.
pub fn analyse(
    chain: &Chain,
    d: &DynamicsSettings,
    points: &[PointAnalysis],
    trajectories: Vec<Option<TrajectoryTorques>>,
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
    let g = d.model.gravity();
    Ok(DynamicsAnalysis {
        gravity: [g.x, g.y, g.z],
        parameters: d.errors.as_ref().map(ErrorSet::names).unwrap_or_default(),
        torque_units: (0..chain.dof()).map(|i| torque_unit(chain, i)).collect(),
        points: out_points,
        trajectories: trajectories.into_iter().flatten().collect(),
    })
}
