//! The timed part of a trajectory: the timing of its legs ([`schedule_of`], once, from the first
//! sample), and at every sample of a block the time, the joint rates and accelerations and the
//! nominal velocity and acceleration of the tool ([`add_motion`], [`crate::kinematics::motion`]);
//! on a redundant chain the configurations of the minimum-norm path, block after block
//! ([`minimum_norm_block`]); and the timing summary ([`summary`]). The largest values of the
//! motion are a running reduction ([`super::running_peaks`]).
//!
//! The samples stay where the untimed trajectory has them (evenly spaced by length); timing adds
//! to each the instant the profile reaches it.

use crate::analysis::result::{LegTiming, MotionPeaks, Sample, SampleMotion, TimingSummary};
use crate::analysis::settings::TrajectorySpec;
use crate::error::{Error, Result};
use crate::kinematics::ik::{IkOptions, IkSolution};
use crate::kinematics::motion::{self, PathDerivatives};
use crate::kinematics::schedule;
use crate::kinematics::timing::{Timing, TimingSpec};
use crate::kinematics::trajectory::{self, PathGeometry, PathSpec, Waypoint};
use crate::model::Chain;
use nalgebra::Vector3;
use rayon::prelude::*;

/// The configurations of samples `first..` of a timed tool-point path of a redundant chain (their
/// waypoints `waypoints`): the minimum-norm path continued from `prev` (the solution at the sample
/// before and its path parameter `u`), or from the first sample's IK solution when `prev` is
/// `None` (then `first_target` is sample 0's target). Block after block, the same configurations
/// as on the whole path at once.
///
/// # Errors
/// The first sample's IK, or a sample the minimum-norm path cannot reach.
pub(super) fn minimum_norm_block(
    chain: &Chain,
    t: &TrajectorySpec,
    first: usize,
    waypoints: &[Waypoint],
    first_target: &Vector3<f64>,
    prev: Option<(&IkSolution, f64)>,
    ik: &IkOptions,
) -> Result<Vec<IkSolution>> {
    let geometry = PathGeometry::new(&t.path)?;
    let stations: Vec<f64> = waypoints.iter().map(|w| w.u * geometry.total()).collect();
    let (from, q) = match prev {
        Some((sol, u)) => ((first, u * geometry.total()), sol.q.clone()),
        None => {
            let sol =
                trajectory::first_solution(chain, first_target, &t.choice, ik).map_err(|e| {
                    Error::InvalidInput(format!(
                        "sample 0 at ({:.6}, {:.6}, {:.6}) m: {e}",
                        first_target.x, first_target.y, first_target.z
                    ))
                })?;
            ((first, stations.first().copied().unwrap_or(0.0)), sol.q)
        }
    };
    motion::minimum_norm_path_from(chain, &geometry, from, &stations, &q, ik)
}

/// The timing of trajectory `t` from `spec`, its first sample at joint values `q0`.
///
/// # Errors
/// Limits that give no finite timing, a configuration along the path that cannot be found while
/// fitting limits.
pub(super) fn schedule_of(
    chain: &Chain,
    t: &TrajectorySpec,
    spec: &TimingSpec,
    q0: &[f64],
    ik: &IkOptions,
) -> Result<Timing> {
    schedule::timing(chain, &t.path, spec, q0, ik)
        .map_err(|e| Error::InvalidInput(format!("timing: {e}")))
}

/// Adds to every sample (any samples of `t`, their waypoints `waypoints`) its motion under
/// `timing`, in parallel.
///
/// # Errors
/// Rates that are not finite (near a singular configuration, or limits out of range), naming the
/// sample.
pub(super) fn add_motion(
    chain: &Chain,
    t: &TrajectorySpec,
    timing: &Timing,
    waypoints: &[Waypoint],
    samples: &mut [Sample],
) -> Result<()> {
    let geometry = PathGeometry::new(&t.path)?;
    let cartesian = matches!(t.path, PathSpec::Cartesian(_));
    samples
        .par_iter_mut()
        .zip(waypoints)
        .try_for_each(|(sample, w)| {
            let s = w.u * geometry.total();
            let leg = geometry.leg_of(s);
            let state = timing.at_length(s, leg);
            let dir = geometry.direction(leg);
            let der = if cartesian {
                PathDerivatives::cartesian(chain, &sample.q, &Vector3::new(dir[0], dir[1], dir[2]))
            } else {
                PathDerivatives::joint(&dir)
            };
            let (qd, qdd) = der.rates(state.sd, state.sdd);
            let tool = motion::tool_motion(chain, &sample.q, &qd, &qdd);
            if !(tool.is_finite() && qd.iter().chain(&qdd).all(|v| v.is_finite())) {
                return Err(Error::InvalidInput(format!(
                    "sample {} (t = {:.6} s): the joint rates are not finite (a singular \
                     configuration, or limits out of range)",
                    sample.index, state.t
                )));
            }
            sample.motion = Some(Box::new(SampleMotion {
                t: state.t,
                sd: state.sd,
                sdd: state.sdd,
                qd,
                qdd,
                tool,
            }));
            Ok(())
        })
}

/// The timing summary of trajectory `t`: what was asked, the legs of `timing`, how the
/// configurations were found, and the motion's peaks.
pub(super) fn summary(
    chain: &Chain,
    t: &TrajectorySpec,
    spec: &TimingSpec,
    timing: &Timing,
    peaks: MotionPeaks,
) -> TimingSummary {
    let legs = timing
        .legs()
        .iter()
        .map(|l| LegTiming {
            length: l.law.length(),
            start: l.start_time,
            duration: l.law.duration(),
        })
        .collect();
    let configurations = match (&t.path, motion::uses_minimum_norm(chain)) {
        (PathSpec::Joint(_), _) => "joint path",
        (PathSpec::Cartesian(_), true) => "minimum-norm path",
        (PathSpec::Cartesian(_), false) => "inverse kinematics",
    };
    TimingSummary {
        spec: spec.clone(),
        duration: timing.duration(),
        legs,
        configurations,
        peaks,
    }
}
