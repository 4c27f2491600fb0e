//! The timed part of a trajectory: the timing of its legs, and at every sample the time, the
//! joint rates and accelerations and the nominal velocity and acceleration of the tool
//! ([`crate::kinematics::motion`]), with their largest values.
//!
//! The samples stay where the untimed trajectory has them (evenly spaced by length); timing adds
//! to each the instant the profile reaches it. This is where the velocity and acceleration errors
//! (the seed's eq. 57, with the transfer matrix of the geometric errors) will be evaluated per
//! sample, from the same `q`, `qd` and `qdd`.

use crate::analysis::result::{LegTiming, MotionPeaks, Peak, Sample, SampleMotion, TimingSummary};
use crate::analysis::settings::TrajectorySpec;
use crate::error::{Error, Result};
use crate::kinematics::ik::{IkOptions, IkSolution};
use crate::kinematics::motion::{self, PathDerivatives, ToolMotion};
use crate::kinematics::schedule;
use crate::kinematics::timing::TimingSpec;
use crate::kinematics::trajectory::{self, PathGeometry, PathSpec, Waypoint};
use crate::model::Chain;
use nalgebra::Vector3;
use rayon::prelude::*;

/// The configurations of a timed tool-point path of a redundant chain: the minimum-norm path
/// from the first sample's IK solution (chosen as for an untimed path), through every sample.
///
/// # Errors
/// The first sample's IK, or a sample the minimum-norm path cannot reach.
pub(super) fn minimum_norm_solutions(
    chain: &Chain,
    t: &TrajectorySpec,
    waypoints: &[Waypoint],
    first_target: &Vector3<f64>,
    ik: &IkOptions,
) -> Result<Vec<IkSolution>> {
    let geometry = PathGeometry::new(&t.path)?;
    let first = trajectory::first_solution(chain, first_target, &t.choice, ik).map_err(|e| {
        Error::InvalidInput(format!(
            "sample 0 at ({:.6}, {:.6}, {:.6}) m: {e}",
            first_target.x, first_target.y, first_target.z
        ))
    })?;
    let stations: Vec<f64> = waypoints.iter().map(|w| w.u * geometry.total()).collect();
    motion::minimum_norm_path(chain, &geometry, &stations, &first.q, ik)
}

/// Times the trajectory: its legs' laws from `spec`, and every sample's motion.
///
/// # Errors
/// Limits that give no finite timing, a configuration along the path that cannot be found while
/// fitting limits, or rates that are not finite (near a singular configuration, or limits out of
/// range), naming the sample.
pub(super) fn timed(
    chain: &Chain,
    t: &TrajectorySpec,
    spec: &TimingSpec,
    waypoints: &[Waypoint],
    samples: &mut [Sample],
    ik: &IkOptions,
) -> Result<TimingSummary> {
    let geometry = PathGeometry::new(&t.path)?;
    let timing = schedule::timing(chain, &t.path, spec, &samples[0].q, ik)
        .map_err(|e| Error::InvalidInput(format!("timing: {e}")))?;
    let cartesian = matches!(t.path, PathSpec::Cartesian(_));
    samples
        .par_iter_mut()
        .zip(waypoints)
        .enumerate()
        .try_for_each(|(k, (sample, w))| {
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
                    "sample {k} (t = {:.6} s): the joint rates are not finite (a singular \
                     configuration, or limits out of range)",
                    state.t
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
        })?;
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
    Ok(TimingSummary {
        spec: spec.clone(),
        duration: timing.duration(),
        legs,
        configurations,
        peaks: peaks(samples),
    })
}

/// The largest magnitudes of the tool's motion over the samples.
fn peaks(samples: &[Sample]) -> MotionPeaks {
    let peak = |f: fn(&ToolMotion) -> f64| largest(samples, |s| f(&s.tool));
    MotionPeaks {
        speed: peak(ToolMotion::speed),
        acceleration: peak(ToolMotion::acceleration_norm),
        angular_speed: peak(ToolMotion::angular_speed),
        angular_acceleration: peak(ToolMotion::angular_acceleration_norm),
    }
}

/// The largest `value` over the timed samples, and the first sample within a billionth of it
/// (so that on a plateau, a trapezoid's cruise, it is where the plateau starts).
pub fn largest(samples: &[Sample], value: impl Fn(&SampleMotion) -> f64) -> Peak {
    let timed = || {
        samples
            .iter()
            .enumerate()
            .filter_map(|(k, s)| s.motion.as_ref().map(|m| (k, m, value(m))))
    };
    let top = timed().map(|(_, _, v)| v).fold(f64::NEG_INFINITY, f64::max);
    timed()
        .find(|&(_, _, v)| v >= top - 1e-9 * top.abs())
        .map_or(
            Peak {
                value: top,
                sample: 0,
                t: 0.0,
            },
            |(k, m, _)| Peak {
                value: top,
                sample: k,
                t: m.t,
            },
        )
}
