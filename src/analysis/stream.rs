//! Long trajectories, streamed: the samples are computed block by block (IK warm-started from
//! the previous sample, as [`crate::kinematics::trajectory::follow`] does on the whole path; the
//! allowed errors of a block in parallel), each block handed to a [`SampleSink`] (the CSV writer
//! of [`crate::report`]) in path order, and only a bounded set of samples is kept:
//!
//! - [`KEPT_SAMPLES`] evenly spaced samples (and the last one);
//! - in each of [`FIGURE_BUCKETS`] equal stretches of the path, the samples holding the minimum and
//!   the maximum of every plotted quantity (each joint value, each allowed joint error per method
//!   and row and for all rows at once, the condition number, and for a timed trajectory each
//!   component and the magnitude of the tool's velocity, angular velocity, acceleration and
//!   angular acceleration, and with `geometric_errors:` the pose-error figure's bounds `|d|`,
//!   `|delta|` (worst case, 3 sigma, exact) and signed components `dx .. drz`, and when timed
//!   too the motion-error figure's components of the velocity and acceleration errors, signed,
//!   worst case and RSS, and with `dynamics:` the torque figure's curves), so that no narrow dip
//!   (near a singularity) disappears from a figure and every reported extreme is a kept sample;
//! - the samples the warnings name (the first near-singular one, ...), those the motion peaks
//!   name, those the turning values (eq. 58, and of the torques eq. 41) name and those the rate
//!   minima name.
//!
//! A timed trajectory is timed once up front ([`crate::kinematics::schedule::timing`], from the
//! path and the first sample's joint values); each block then gets its motion (in parallel, as
//! [`crate::analysis::motion`] does on the whole path) and the motion peaks are running
//! reductions ([`RunningPeaks`]). A timed tool-point path of a redundant chain (the minimum-norm
//! path, [`crate::kinematics::motion::minimum_norm_path`]) is integrated block after block from
//! the last configuration of the block before. The timing summary and the kept samples equal
//! those of the in-memory analysis.
//!
//! A trajectory with `geometric_errors:` gets its pose errors per sample in each block (as in
//! memory), and its turning values are a running reduction ([`RunningTurning`], the same
//! first-on-a-tie rule); its `<name>_geometric.csv` is streamed beside its CSV (by the sink). A
//! timed one also gets, after its motion, its velocity and acceleration errors (eq. 57) and its
//! allowed joint-rate errors per sample in each block (as in memory), which the turning values
//! cover too; its rate minima are a running reduction ([`RunningRates`], first on a tie, each
//! naming its sample by [`Sample::index`]); its `<name>_motion_errors.csv` and `<name>_rates.csv`
//! are streamed too.
//!
//! With `all_branches`, every branch of the first sample is followed along the whole path after
//! the stream, block by block too ([`crate::analysis::branches`]), so the branch table needs no
//! sample kept. With certification, each sample's certificate is computed in its block, the CSV
//! has the whole-box and proven columns (empty cells at a sample without a certificate), and the
//! figure's dotted whole-box curves are among the kept quantities.
//!
//! A timed trajectory with `dynamics:` gets the torques and their errors of each block's samples
//! ([`dynamic::add_torques`], in parallel, one dynamics workspace per thread; [`Sample::torques`]),
//! and their turning values (eq. 41) are a running reduction ([`RunningTorqueTurning`], first on a
//! tie, the samples they name kept); its `<name>_torques.csv` is streamed beside its CSV (by the
//! sink), the torque figure's curves (each joint's torque and, with parameter errors, its band
//! `tau +/- worst case` and `tau + dtau`) are among the quantities whose per-bucket extremes are
//! kept, and its [`TrajectoryTorques`] hold the kept samples' torques and the turning values of
//! every sample ([`dynamic::kept_torques`]).
//!
//! Every trajectory of more than [`KEPT_SAMPLES`] samples streams, whatever it asks for; a
//! shorter one is analysed in memory and keeps every sample.

use crate::analysis::dynamic::{self, RunningTorqueTurning, TrajectoryTorques};
use crate::analysis::motion::{self, RunningPeaks};
use crate::analysis::path_stats::PathStats;
use crate::analysis::result::{Sample, TrajectoryAnalysis};
use crate::analysis::running_errors::{RunningRates, RunningTurning};
use crate::analysis::settings::{Settings, TrajectorySpec};
use crate::error::{Error, Result};
use crate::kinematics;
use crate::kinematics::ik::IkSolution;
use crate::kinematics::trajectory::{self, PathSpec};
use crate::model::Chain;
use nalgebra::Vector3;
use rayon::prelude::*;

/// The evenly spaced samples a streamed trajectory keeps (summary, JSON, HTML, figures); a
/// trajectory of at most this many samples keeps every sample and is not streamed.
pub const KEPT_SAMPLES: usize = 1_000;

/// The stretches of a streamed trajectory in each of which the samples holding the minimum and
/// the maximum of every plotted quantity are kept.
pub const FIGURE_BUCKETS: usize = 250;

/// Samples computed at once (rounded up to whole figure buckets; also the blocks in which every
/// branch of an `all_branches` trajectory is followed).
pub(crate) const BLOCK: usize = 1 << 13;

/// Receives the samples of a streamed trajectory, block by block, in path order.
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

/// Whether trajectory `t` is streamed: more than [`KEPT_SAMPLES`] samples (a shorter one keeps
/// every sample).
pub fn streams(t: &TrajectorySpec) -> bool {
    t.samples > KEPT_SAMPLES
}

/// Analyses trajectory `t` block by block, handing every sample to `sink` in path order, and
/// keeps the samples listed in the [module docs](self). The kept samples, the warnings, the
/// largest step, the conditioning, the timing summary and the turning values equal those of
/// [`crate::analysis::trajectory::analyse_trajectory`] on the same trajectory. With `dynamics:`,
/// a timed trajectory's samples reach the sink with their torques ([`Sample::torques`]), and its
/// torques are returned too: at the kept samples, with the turning values of every sample (those
/// of [`dynamic::analyse`] on the trajectory held in memory, restricted to the kept samples).
///
/// # Errors
/// As [`crate::analysis::trajectory::analyse_trajectory`], and the sink's errors.
pub fn analyse_streamed(
    chain: &Chain,
    t: &TrajectorySpec,
    settings: &Settings,
    sink: &mut dyn SampleSink,
) -> Result<(TrajectoryAnalysis, Option<TrajectoryTorques>)> {
    let what = format!("trajectory '{}'", t.name);
    let err = |e: Error| Error::InvalidInput(format!("{what}: {e}"));
    let total = t.samples;
    let mut keeper = Keeper::new(total);
    let block = BLOCK.div_ceil(keeper.bucket) * keeper.bucket;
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
    // The timing, once, from the first sample's joint values (as the in-memory analysis).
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
                let mut samples = super::trajectory::samples_along(
                    chain, start, &waypoints, &positions, &solutions, &s, settings,
                )
                .map_err(err)?;
                if let Some((_, timing)) = &timing {
                    motion::add_motion(chain, t, timing, &waypoints, &mut samples).map_err(err)?;
                    peaks.add(&samples);
                }
                if let Some(g) = &settings.geometric {
                    // Per sample, as the in-memory analysis (nothing on an untimed one).
                    super::trajectory_errors::add_motion_errors(g, &mut samples).map_err(err)?;
                    super::trajectory_errors::add_allowed_rates(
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
            super::branches::every_branch(chain, &t.path, total, settings).map_err(err)?
        }
        _ => Vec::new(),
    };
    let mut samples = keeper.kept;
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
        best_branch: super::branches::best(&branch_table),
        branch_table,
        timing: timing
            .map(|(spec, timing)| motion::summary(chain, t, spec, &timing, peaks.peaks())),
        turning: turning.turning(),
        rate_minima: rates.minima(),
        conditioning: stats.conditioning,
    };
    Ok((analysis, torques))
}

/// A block's waypoints, tool points and joint values.
type BlockIk = (
    Vec<trajectory::Waypoint>,
    Vec<Vector3<f64>>,
    Vec<IkSolution>,
);

/// The waypoints of samples `start..start + block` of `t` (clipped to the path), their tool
/// points and joint values: along a Cartesian path IK warm-started from `prev` (the solution at
/// the sample before `start`, and its path parameter), or for a timed path of a redundant chain
/// the minimum-norm path continued from it; the given joint values along a joint-space one.
fn block_ik(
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
            let targets = super::trajectory::targets_of(&waypoints);
            let sols = if t.timing.is_some() && kinematics::motion::uses_minimum_norm(chain) {
                motion::minimum_norm_block(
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
        PathSpec::Joint(_) => super::trajectory::given_joints(chain, &waypoints),
    };
    Ok((waypoints, positions, solutions))
}

/// Chooses the kept samples of a streamed trajectory, bucket by bucket.
struct Keeper {
    total: usize,
    /// Samples per figure bucket.
    bucket: usize,
    /// Every `stride`-th sample is kept (and the last).
    stride: usize,
    kept: Vec<Sample>,
}

impl Keeper {
    fn new(total: usize) -> Self {
        Self {
            total,
            bucket: total.div_ceil(FIGURE_BUCKETS).max(1),
            stride: (total.saturating_sub(1)).div_ceil(KEPT_SAMPLES - 1).max(1),
            kept: Vec::new(),
        }
    }

    /// Keeps what it must of `samples` (samples `start..`; `start` is a multiple of the bucket
    /// length), `named` the indices the warnings name.
    fn add(&mut self, start: usize, samples: Vec<Sample>, named: &[usize]) {
        // Each bucket's extremes in parallel; the samples not kept are dropped in parallel too.
        let keep: Vec<bool> = samples
            .par_chunks(self.bucket)
            .enumerate()
            .flat_map_iter(|(b, chunk)| {
                let mut flags = vec![false; chunk.len()];
                for k in extremes(chunk) {
                    flags[k] = true;
                }
                for (k, flag) in flags.iter_mut().enumerate() {
                    let i = start + b * self.bucket + k;
                    *flag |=
                        i.is_multiple_of(self.stride) || i + 1 == self.total || named.contains(&i);
                }
                flags
            })
            .collect();
        let kept: Vec<Sample> = samples
            .into_par_iter()
            .zip(keep)
            .filter_map(|(s, k)| k.then_some(s))
            .collect();
        self.kept.extend(kept);
    }
}

/// The plotted (and reported) quantities of a sample: joint values, allowed joint errors per
/// method, row and all rows at once, the condition number, and for a timed trajectory the
/// components and magnitudes of the tool's velocity, angular velocity, acceleration and angular
/// acceleration; with geometric errors the pose-error figure's bounds and components, and when
/// timed too the motion-error figure's components of the velocity and acceleration errors
/// (signed, worst case, RSS); with certification the whole-box curves; with `dynamics:` the torque
/// figure's curves; `None` where undefined.
fn quantities(s: &Sample) -> impl Iterator<Item = Option<f64>> + '_ {
    let q = s.q.iter().map(|&v| Some(v));
    let tol = s.tolerances.iter().flat_map(|t| {
        t.axes
            .iter()
            .flat_map(|a| a.joints.iter())
            .chain(&t.combined)
            .map(|j| j.value())
    });
    let cond = s
        .tolerances
        .first()
        .map(|t| t.conditioning.condition_number);
    // The motion figure's curves: each component and the magnitude of the four vectors.
    let motion = s.motion.iter().flat_map(|m| {
        let tool = &m.tool;
        [
            tool.velocity,
            tool.angular_velocity,
            tool.acceleration,
            tool.angular_acceleration,
        ]
        .into_iter()
        .flat_map(|v| {
            let norm = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            [v[0], v[1], v[2], norm].map(Some)
        })
    });
    // The pose-error figure's curves: the bounds |d| and |delta| (worst case, 3 sigma, exact)
    // and the signed first-order components dx .. drz.
    let geometric = s.geometric.iter().flat_map(|g| {
        let bounds = [
            g.worst_case.position_norm,
            g.worst_case.orientation_norm,
            g.three_sigma_norms[0],
            g.three_sigma_norms[1],
            g.exact.position().norm(),
            g.exact.orientation().norm(),
        ];
        bounds
            .into_iter()
            .chain(g.linear.0.iter().copied())
            .map(Some)
    });
    // The motion-error figure's curves (a timed trajectory with geometric errors): each
    // component of the velocity and acceleration errors, signed, worst case and RSS (the bands
    // are drawn at plus and minus these).
    let motion_errors = s.motion_errors.iter().flat_map(|m| {
        [
            &m.velocity,
            &m.velocity_worst_case,
            &m.velocity_rss,
            &m.acceleration,
            &m.acceleration_worst_case,
            &m.acceleration_rss,
        ]
        .into_iter()
        .flat_map(|p| p.linear.iter().chain(&p.angular).copied().map(Some))
    });
    // With certification, the figure's dotted curves (each row's and all rows' whole-box
    // tolerance of each joint) and the note's all-rows first-order scale.
    // A sample without a certificate has as many quantities, all undefined.
    let per_method = (s.tolerances.first().map_or(0, |t| t.axes.len()) + 1) * s.q.len() + 1;
    let certified = s.certified.iter().flat_map(move |c| {
        let values: Vec<Option<f64>> = match c {
            Some(c) => c
                .axes
                .iter()
                .chain([&c.all])
                .flat_map(|scales| c.shape.iter().map(|w| Some(scales.sampled * w)))
                .chain([Some(c.all.first_order)])
                .collect(),
            None => vec![None; per_method],
        };
        values
    });
    // The torque figure's curves: per joint the nominal torque and, with parameter errors, the
    // band `tau +/- worst case` and `tau + dtau`.
    let torques = s.torques.iter().flat_map(|st| {
        (0..st.tau.len()).flat_map(move |i| {
            let tau = st.tau[i];
            let band = st.errors.as_ref().map(|e| {
                [
                    tau + e.worst_case[i],
                    tau - e.worst_case[i],
                    tau + e.linear[i],
                ]
            });
            std::iter::once(tau)
                .chain(band.into_iter().flatten())
                .map(Some)
        })
    });
    q.chain(tol)
        .chain(cond)
        .chain(motion)
        .chain(geometric)
        .chain(motion_errors)
        .chain(certified)
        .chain(torques)
}

/// Within `chunk`, the indices of the first minimum and the last maximum of every quantity.
fn extremes(chunk: &[Sample]) -> Vec<usize> {
    let Some(first) = chunk.first() else {
        return Vec::new();
    };
    let m = quantities(first).count();
    // (index, value) of the minimum and the maximum of each quantity.
    let mut lo: Vec<Option<(usize, f64)>> = vec![None; m];
    let mut hi: Vec<Option<(usize, f64)>> = vec![None; m];
    for (k, s) in chunk.iter().enumerate() {
        for (i, v) in quantities(s).enumerate().take(m) {
            let Some(v) = v.filter(|v| !v.is_nan()) else {
                continue;
            };
            if lo[i].is_none_or(|(_, l)| v < l) {
                lo[i] = Some((k, v));
            }
            if hi[i].is_none_or(|(_, h)| v >= h) {
                hi[i] = Some((k, v));
            }
        }
    }
    lo.into_iter().chain(hi).flatten().map(|(k, _)| k).collect()
}
