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
use crate::kinematics::timing::{Timing, TimingSpec};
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
    minimum_norm_block(chain, t, 0, waypoints, first_target, None, ik)
}

/// The configurations of samples `first..` of a timed tool-point path of a redundant chain (their
/// waypoints `waypoints`): the minimum-norm path continued from `prev` (the solution at the sample
/// before and its path parameter `u`), or from the first sample's IK solution when `prev` is
/// `None` (then `first_target` is sample 0's target). Block after block, the same configurations
/// as [`minimum_norm_solutions`] on the whole path.
///
/// # Errors
/// As [`minimum_norm_solutions`].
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
    let timing = schedule_of(chain, t, spec, &samples[0].q, ik)?;
    add_motion(chain, t, &timing, waypoints, samples)?;
    Ok(summary(chain, t, spec, &timing, peaks(samples)))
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

/// The tool motion's magnitudes that [`MotionPeaks`] reports, in its field order.
const PEAK_QUANTITIES: [fn(&ToolMotion) -> f64; 4] = [
    ToolMotion::speed,
    ToolMotion::acceleration_norm,
    ToolMotion::angular_speed,
    ToolMotion::angular_acceleration_norm,
];

/// The [`MotionPeaks`] of a trajectory whose samples arrive block by block, in path order (a
/// streamed one): for each magnitude the same value and sample as [`largest`] over all of them.
#[derive(Debug, Clone, Default)]
pub struct RunningPeaks {
    /// Per magnitude, in the order of [`MotionPeaks`].
    peaks: [RunningPeak; 4],
}

/// [`largest`] as a running reduction. [`largest`] names the first sample within a billionth of
/// the overall largest value; that sample is larger than every sample before it (a strict
/// running maximum, a "record"). So the candidates are the records, and a record below the
/// threshold of the largest value so far can never be named (the threshold only grows): only
/// the records near the top are kept, a handful.
#[derive(Debug, Clone)]
struct RunningPeak {
    top: f64,
    /// (sample, value, t) of the records not yet ruled out, in path order.
    records: Vec<(usize, f64, f64)>,
}

impl Default for RunningPeak {
    fn default() -> Self {
        Self {
            top: f64::NEG_INFINITY,
            records: Vec::new(),
        }
    }
}

/// The threshold of [`largest`]: within a billionth of `top`.
fn threshold(top: f64) -> f64 {
    top - 1e-9 * top.abs()
}

impl RunningPeak {
    fn add(&mut self, sample: usize, v: f64, t: f64) {
        if v > self.top || (self.records.is_empty() && v >= self.top) {
            self.top = v;
            self.records.push((sample, v, t));
            // Twice the band, to stay clear of rounding in the threshold.
            let keep = threshold(threshold(v));
            self.records.retain(|&(_, r, _)| r >= keep);
        }
    }

    fn peak(&self) -> Peak {
        let thr = threshold(self.top);
        self.records.iter().find(|&&(_, v, _)| v >= thr).map_or(
            Peak {
                value: self.top,
                sample: 0,
                t: 0.0,
            },
            |&(sample, _, t)| Peak {
                value: self.top,
                sample,
                t,
            },
        )
    }
}

impl RunningPeaks {
    /// Adds the next samples (in path order; those without a motion are skipped, as
    /// [`largest`] skips them).
    pub fn add(&mut self, samples: &[Sample]) {
        for s in samples {
            let Some(m) = s.motion.as_deref() else {
                continue;
            };
            for (p, f) in self.peaks.iter_mut().zip(PEAK_QUANTITIES) {
                p.add(s.index, f(&m.tool), m.t);
            }
        }
    }

    /// The samples that a peak may still name (to keep).
    pub fn candidates(&self) -> impl Iterator<Item = usize> + '_ {
        self.peaks
            .iter()
            .flat_map(|p| p.records.iter().map(|&(k, _, _)| k))
    }

    /// The peaks of every sample added.
    pub fn peaks(&self) -> MotionPeaks {
        let [speed, acceleration, angular_speed, angular_acceleration] =
            self.peaks.each_ref().map(RunningPeak::peak);
        MotionPeaks {
            speed,
            acceleration,
            angular_speed,
            angular_acceleration,
        }
    }
}
