//! One trajectory: warm-started IK at every sample and the allowed joint errors along the path
//! (the paper's Figs. 5-10), with warnings about branch switches, limits and singularities; when
//! it is timed, the motion at every sample ([`super::motion`]).

use crate::analysis::branches::{best, every_branch};
use crate::analysis::point::certified;
use crate::analysis::result::{Sample, TrajectoryAnalysis};
use crate::analysis::settings::{Settings, TrajectorySpec};
use crate::error::{Error, Result};
use crate::kinematics::ik::IkSolution;
use crate::kinematics::trajectory::{self, PathPoint, PathSpec, Waypoint};
use crate::kinematics::{fk, jacobian, motion};
use crate::model::Chain;
use crate::tolerance;
use nalgebra::{Matrix6xX, Vector3};
use rayon::prelude::*;

/// Samples the trajectory, solves IK along it (tool-point paths) and computes the allowed joint
/// errors at every sample.
///
/// # Errors
/// A sample where IK does not converge, or a path that cannot be sampled; the message names the
/// trajectory.
pub fn analyse_trajectory(
    chain: &Chain,
    t: &TrajectorySpec,
    settings: &Settings,
) -> Result<TrajectoryAnalysis> {
    let what = format!("trajectory '{}'", t.name);
    let err = |e: Error| Error::InvalidInput(format!("{what}: {e}"));
    let waypoints = trajectory::sample(&t.path, t.samples).map_err(err)?;
    let mut branch_table = Vec::new();
    let (positions, solutions): (Vec<Vector3<f64>>, Vec<IkSolution>) = match &t.path {
        PathSpec::Cartesian(_) => {
            let targets = targets_of(&waypoints);
            let sols = if t.timing.is_some() && motion::uses_minimum_norm(chain) {
                // Timed, redundant: the path whose joint rates are the minimum-norm ones.
                super::motion::minimum_norm_solutions(
                    chain,
                    t,
                    &waypoints,
                    &targets[0],
                    &settings.ik,
                )
            } else {
                trajectory::follow(chain, &targets, &t.choice, &settings.ik)
            }
            .map_err(err)?;
            if t.all_branches {
                branch_table = every_branch(chain, &t.path, t.samples, settings).map_err(err)?;
            }
            (targets, sols)
        }
        PathSpec::Joint(_) => given_joints(chain, &waypoints),
    };
    let s = trajectory::arc_length(&positions);
    let mut samples =
        samples_along(chain, 0, &waypoints, &positions, &solutions, &s, settings).map_err(err)?;
    let timing = match &t.timing {
        Some(spec) => Some(
            super::motion::timed(chain, t, spec, &waypoints, &mut samples, &settings.ik)
                .map_err(err)?,
        ),
        None => None,
    };
    if let Some(g) = &settings.geometric {
        super::trajectory_errors::add_motion_errors(g, &mut samples).map_err(err)?;
        super::trajectory_errors::add_allowed_rates(g, settings.scales.as_deref(), &mut samples)
            .map_err(err)?;
    }
    let rate_minima = super::trajectory_errors::rate_minima(&samples);
    let turning = settings
        .geometric
        .as_ref()
        .map(|_| super::trajectory_errors::turning_values(&samples))
        .unwrap_or_default();
    let mut stats = super::path_stats::PathStats::default();
    stats.add(chain, t.kind, &samples);
    let warnings = stats.warnings(t.kind);
    let best_branch = best(&branch_table);
    Ok(TrajectoryAnalysis {
        name: t.name.clone(),
        kind: t.kind.name(),
        samples_total: samples.len(),
        samples_kept: samples.len(),
        samples,
        largest_step: stats.largest_step,
        warnings,
        branch_table,
        best_branch,
        timing,
        turning,
        rate_minima,
        conditioning: stats.conditioning,
    })
}

/// The tool-point targets of a Cartesian path's waypoints.
pub(crate) fn targets_of(waypoints: &[trajectory::Waypoint]) -> Vec<Vector3<f64>> {
    waypoints
        .iter()
        .map(|w| match &w.at {
            PathPoint::Position(p) => *p,
            PathPoint::Joints(_) => Vector3::zeros(),
        })
        .collect()
}

/// The tool points and the given joint values of a joint-space path's waypoints.
pub(crate) fn given_joints(
    chain: &Chain,
    waypoints: &[trajectory::Waypoint],
) -> (Vec<Vector3<f64>>, Vec<IkSolution>) {
    waypoints
        .iter()
        .map(|w| {
            let q = match &w.at {
                PathPoint::Joints(q) => q.clone(),
                PathPoint::Position(_) => Vec::new(),
            };
            (fk::tool_point(chain, &q), IkSolution::given(chain, q))
        })
        .unzip()
}

/// The allowed joint errors (and certified ones) at every sample, in parallel, in path order:
/// samples `first..` of a trajectory, with their path lengths `s` (m).
pub(crate) fn samples_along(
    chain: &Chain,
    first: usize,
    waypoints: &[Waypoint],
    positions: &[Vector3<f64>],
    solutions: &[IkSolution],
    s: &[f64],
    settings: &Settings,
) -> Result<Vec<Sample>> {
    let allowed = &settings.allowed;
    waypoints
        .par_iter()
        .zip(positions)
        .zip(solutions)
        .zip(s)
        .enumerate()
        .map_init(
            || {
                (
                    jacobian::Workspace::new(chain),
                    Matrix6xX::zeros(chain.dof()),
                )
            },
            |(ws, jt), (k, (((w, p), sol), &s))| {
                // The tool Jacobian as jacobian::tool computes it, in this thread's buffers.
                ws.update(chain, &sol.q);
                ws.tool_jacobian_into(jt);
                let tolerances = tolerance::joint_tolerances_each(
                    chain,
                    jt,
                    allowed,
                    &settings.methods,
                    settings.scales.as_deref(),
                )?;
                let certified = if settings.certify {
                    tolerances
                        .iter()
                        .map(|t| certified(chain, &sol.q, t, allowed))
                        .collect()
                } else {
                    Vec::new()
                };
                let geometric = settings
                    .geometric
                    .as_ref()
                    .map(|g| crate::analysis::geometric::geometric_sample(&g.model, &g.set, &sol.q))
                    .transpose()?;
                Ok(Sample {
                    index: first + k,
                    u: w.u,
                    s,
                    position: [p.x, p.y, p.z],
                    q: sol.q.clone(),
                    within_limits: sol.within_limits,
                    tolerances,
                    certified,
                    geometric: geometric.map(Box::new),
                    motion_errors: None,
                    allowed_rates: None,
                    motion: None,
                    torques: None,
                })
            },
        )
        .collect()
}
