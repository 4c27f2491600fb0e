//! One trajectory, whatever its length, analysed block by block: the samples are computed a block
//! at a time ([`super::samples`]: IK warm-started from the previous sample, as
//! [`crate::kinematics::trajectory::follow`] does on the whole path; the allowed errors of a
//! block in parallel), each block handed to a [`SampleSink`] (the CSV writer of
//! [`crate::report`]) in path order, and every reported value gathered by running reductions, so
//! that memory does not grow with the samples:
//!
//! - the warnings, the largest joint step and the conditioning ([`super::path_stats`]);
//! - a timed trajectory is timed once up front ([`crate::kinematics::schedule::timing`], from the
//!   path and the first sample's joint values); each block then gets its motion
//!   ([`super::motion`], in parallel) and the motion peaks are a running reduction
//!   ([`super::running_peaks`]). A timed tool-point path of a redundant chain (the minimum-norm
//!   path, [`crate::kinematics::motion::minimum_norm_path`]) is integrated block after block from
//!   the last configuration of the block before;
//! - with `geometric_errors:`, each block's pose errors per sample, and when timed its velocity
//!   and acceleration errors (eq. 57) and allowed joint-rate errors ([`super::trajectory_errors`]);
//!   their turning values (eq. 58) and the rate minima are running reductions
//!   ([`super::running_errors`]);
//! - with `dynamics:`, a timed trajectory's torques and their errors at each sample
//!   ([`dynamic::add_torques`], in parallel) and their turning values (eq. 41,
//!   [`super::running_torques`]);
//! - with `all_branches`, every branch of the first sample followed along the whole path after
//!   the stream, block by block too ([`super::branches`]);
//! - the kept samples ([`super::kept`]): every sample of a trajectory of at most
//!   [`KEPT_SAMPLES`] samples (computed as one block), else a bounded set holding every reported
//!   extreme and every sample the warnings, peaks, turning values and rate minima name.
//!
//! A trajectory whose samples are not all kept ([`streams`]) has its per-sample CSV files
//! written by the sink while it is analysed; one that keeps every sample has them written from
//! its samples afterwards.

pub use crate::analysis::kept::{FIGURE_BUCKETS, KEPT_SAMPLES};

use crate::analysis::dynamic::{self, TrajectoryTorques};
use crate::analysis::kept::Keeper;
use crate::analysis::motion;
use crate::analysis::path_stats::PathStats;
use crate::analysis::result::{Sample, TrajectoryAnalysis};
use crate::analysis::running_errors::{RunningRates, RunningTurning};
use crate::analysis::running_peaks::RunningPeaks;
use crate::analysis::running_torques::RunningTorqueTurning;
use crate::analysis::samples::{BLOCK, block_ik, samples_along};
use crate::analysis::settings::{Settings, TrajectorySpec};
use crate::analysis::{branches, trajectory_errors};
use crate::error::{Error, Result};
use crate::kinematics::trajectory::PathSpec;
use crate::model::Chain;
use nalgebra::Vector3;

/// Receives the samples of a trajectory, block by block, in path order.
pub trait SampleSink: Send {
    /// The next block of samples (`block[0].index` follows the last sample received).
    ///
    /// # Errors
    /// Whatever stops the stream (a file that cannot be written); the analysis stops with it.
    fn samples(&mut self, block: &[Sample]) -> Result<()>;
    /// Every sample was received.
    ///
    /// # Errors
    /// As [`SampleSink::samples`].
    fn finish(&mut self) -> Result<()>;
}

/// A sink that drops every sample (when only the kept samples are wanted).
pub struct Discard;

impl SampleSink for Discard {
    fn samples(&mut self, _: &[Sample]) -> Result<()> {
        Ok(())
    }
    fn finish(&mut self) -> Result<()> {
        Ok(())
    }
}

/// Whether trajectory `t` keeps only some of its samples: more than [`KEPT_SAMPLES`] samples (a
/// shorter one keeps every sample). Its per-sample CSV files are then written by a
/// [`SampleSink`] while it is analysed.
pub fn streams(t: &TrajectorySpec) -> bool {
    t.samples > KEPT_SAMPLES
}

/// Analyses trajectory `t` block by block (one block when it keeps every sample), handing every
/// sample to `sink` in path order, and keeps the samples listed in the [module docs](self). With
/// `dynamics:`, a timed trajectory's samples reach the sink with their torques
/// ([`Sample::torques`]), and its torques are returned too: at the kept samples, with the turning
/// values of every sample.
///
/// # Errors
/// A sample where IK does not converge, a path that cannot be sampled or timed, motion or
/// torques that cannot be computed, the sink's errors; the message names the trajectory (and the
/// sample).
pub fn analyse_trajectory(
    chain: &Chain,
    t: &TrajectorySpec,
    settings: &Settings,
    sink: &mut dyn SampleSink,
) -> Result<(TrajectoryAnalysis, Option<TrajectoryTorques>)> {
    let what = format!("trajectory '{}'", t.name);
    let err = |e: Error| Error::InvalidInput(format!("{what}: {e}"));
    let total = t.samples;
    let mut keeper = Keeper::new(total);
    let block = keeper.block(BLOCK);
    let mut stats = PathStats::default();
    let mut peaks = RunningPeaks::default();
    let mut turning = RunningTurning::default();
    let mut rates = RunningRates::default();
    let dynamics = settings.dynamics.as_ref().filter(|_| t.timing.is_some());
    let mut torque_turning = dynamics.map(|_| RunningTorqueTurning::new(chain));
    let mut prev_p: Option<Vector3<f64>> = None;
    let mut s_acc = 0.0;
    // The IK of block b + 1 (sequential: each sample is warm-started from the one before) runs
    // beside the allowed errors, the motion, the CSV rows and the kept samples of block b.
    let first = block_ik(chain, t, settings, 0, block, None).map_err(err)?;
    // The timing, once, from the first sample's joint values.
    let timing = match (&t.timing, first.2.first()) {
        (Some(spec), Some(q0)) => Some((
            spec,
            motion::schedule_of(chain, t, spec, &q0.q, &settings.ik).map_err(err)?,
        )),
        _ => None,
    };
    let mut next = Some(first);
    for start in (0..total).step_by(block) {
        let Some((waypoints, positions, solutions)) = next.take() else {
            break;
        };
        let following = start + block;
        let last = solutions.last().cloned();
        let last_u = waypoints.last().map_or(0.0, |w| w.u);
        let (ik, done) = rayon::join(
            || {
                (following < total).then(|| {
                    let prev = last.as_ref().map(|l| (l, last_u));
                    block_ik(chain, t, settings, following, block, prev)
                })
            },
            || -> Result<()> {
                // The path length as trajectory::arc_length sums it over the whole path.
                let s: Vec<f64> = positions
                    .iter()
                    .map(|p| {
                        if let Some(pp) = prev_p {
                            s_acc += (p - pp).norm();
                        }
                        prev_p = Some(*p);
                        s_acc
                    })
                    .collect();
                let mut samples = samples_along(
                    chain, start, &waypoints, &positions, &solutions, &s, settings,
                )
                .map_err(err)?;
                if let Some((_, timing)) = &timing {
                    motion::add_motion(chain, t, timing, &waypoints, &mut samples).map_err(err)?;
                    peaks.add(&samples);
                }
                if let Some(g) = &settings.geometric {
                    // The motion errors and allowed rates per sample (nothing on an untimed one).
                    trajectory_errors::add_motion_errors(g, &mut samples).map_err(err)?;
                    trajectory_errors::add_allowed_rates(
                        g,
                        settings.scales.as_deref(),
                        &mut samples,
                    )
                    .map_err(err)?;
                    turning.add(&samples);
                    rates.add(&samples);
                }
                if let (Some(d), Some(running)) = (dynamics, torque_turning.as_mut()) {
                    dynamic::add_torques(chain, d, &mut samples).map_err(err)?;
                    running.add(&samples);
                }
                stats.add(chain, t.kind, &samples);
                sink.samples(&samples)?;
                let mut named = stats.named_samples();
                named.extend(peaks.candidates());
                named.extend(turning.candidates());
                named.extend(rates.candidates());
                named.extend(
                    torque_turning
                        .iter()
                        .flat_map(RunningTorqueTurning::candidates),
                );
                keeper.add(start, samples, &named);
                Ok(())
            },
        );
        // Block b's errors first, as a sequential run meets them.
        done?;
        next = ik.transpose().map_err(err)?;
    }
    sink.finish()?;
    // Every branch followed along the whole path, block by block, after the chosen one.
    let branch_table = match &t.path {
        PathSpec::Cartesian(_) if t.all_branches => {
            branches::every_branch(chain, &t.path, total, settings).map_err(err)?
        }
        _ => Vec::new(),
    };
    let mut samples = keeper.into_kept();
    let torques = torque_turning
        .and_then(|running| dynamic::kept_torques(&t.name, &mut samples, running.turning()));
    let analysis = TrajectoryAnalysis {
        name: t.name.clone(),
        kind: t.kind.name(),
        samples_total: total,
        samples_kept: samples.len(),
        samples,
        largest_step: stats.largest_step,
        warnings: stats.warnings(t.kind),
        best_branch: branches::best(&branch_table),
        branch_table,
        timing: timing
            .map(|(spec, timing)| motion::summary(chain, t, spec, &timing, peaks.peaks())),
        turning: turning.turning(),
        rate_minima: rates.minima(),
        conditioning: stats.conditioning,
    };
    Ok((analysis, torques))
}
