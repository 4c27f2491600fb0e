//! The samples of a trajectory, a block of them at a time: the waypoints, the tool points and the
//! joint values (IK warm-started from the sample before the block, the minimum-norm path of a
//! timed redundant chain, or the given joint values of a joint-space path), and at each sample the
//! allowed joint errors by every method, the certified ones and the geometric errors.

use crate::analysis::point::certified;
use crate::analysis::result::Sample;
use crate::analysis::settings::{Settings, TrajectorySpec};
use crate::error::Result;
use crate::kinematics;
use crate::kinematics::ik::IkSolution;
use crate::kinematics::trajectory::{self, PathPoint, PathSpec, Waypoint};
use crate::kinematics::{fk, jacobian};
use crate::model::Chain;
use crate::tolerance;
use nalgebra::{Matrix6xX, Vector3};
use rayon::prelude::*;

/// Samples computed at once along a trajectory that keeps only some of its samples (rounded up to
/// whole figure buckets), and the blocks in which every branch of an `all_branches` trajectory is
/// followed.
pub(crate) const BLOCK: usize = 1 << 13;

/// A block's waypoints, tool points and joint values.
pub(crate) type BlockIk = (
    Vec<trajectory::Waypoint>,
    Vec<Vector3<f64>>,
    Vec<IkSolution>,
);

/// The waypoints of samples `start..start + block` of `t` (clipped to the path), their tool
/// points and joint values: along a Cartesian path IK warm-started from `prev` (the solution at
/// the sample before `start`, and its path parameter), or for a timed path of a redundant chain
/// the minimum-norm path continued from it; the given joint values along a joint-space one.
pub(crate) fn block_ik(
    chain: &Chain,
    t: &TrajectorySpec,
    settings: &Settings,
    start: usize,
    block: usize,
    prev: Option<(&IkSolution, f64)>,
) -> Result<BlockIk> {
    let total = t.samples;
    let range = start..(start + block).min(total);
    let waypoints = trajectory::sample_range(&t.path, total, range)?;
    let (positions, solutions) = match &t.path {
        PathSpec::Cartesian(_) => {
            let targets = targets_of(&waypoints);
            let sols = if t.timing.is_some() && kinematics::motion::uses_minimum_norm(chain) {
                crate::analysis::motion::minimum_norm_block(
                    chain,
                    t,
                    start,
                    &waypoints,
                    &targets[0],
                    prev,
                    &settings.ik,
                )?
            } else {
                let prev = prev.map(|(sol, _)| sol);
                trajectory::follow_from(chain, &targets, prev, start, &t.choice, &settings.ik)?
            };
            (targets, sols)
        }
        PathSpec::Joint(_) => given_joints(chain, &waypoints),
    };
    Ok((waypoints, positions, solutions))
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
