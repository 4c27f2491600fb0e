//! The analysis: what `chainacc analyze` computes, from validated [`Settings`] to a plain
//! [`Analysis`] that [`crate::report`] formats.
//!
//! For every point: every IK branch, the chosen branch's allowed joint errors by each method, the
//! corner tables (the paper's Tables 1-3), and on request certified tolerances, allocations and
//! yields. For every trajectory: warm-started IK at each sample and the allowed joint errors along
//! the path (the paper's Figs. 5-10); for a timed one also the joint rates and accelerations and the
//! tool's velocity and acceleration at each sample. Every trajectory, short or long, takes one
//! path ([`stream::analyse_trajectory`]): its samples block by block, every reported value a
//! running reduction; a short one is one block and keeps every sample.
//!
//! The modules, from the bottom up (each imports only those above it in this list):
//!
//! - [`settings`]: the validated, SI-unit input ([`Settings`], [`PointSpec`], [`TrajectorySpec`],
//!   [`GeometricSettings`], [`dynamic::DynamicsSettings`]).
//! - [`turning`]: turning values (extremes, eq. 58) and the rule that tracks them.
//! - [`geometric`]: geometric errors at one configuration (the `geometric_errors:` section).
//! - [`motion_errors`]: velocity and acceleration errors at one state.
//! - [`result`]: the output types.
//! - [`point`]: one configuration: allowed errors by each method ([`method_result`]), certified
//!   tolerances, shortfall, family dimension.
//! - [`motion`]: the timing of a trajectory and the motion at the samples of a block.
//! - [`samples`]: the samples of a block: IK, allowed errors, certified and geometric errors.
//! - [`trajectory_errors`]: the motion errors and allowed joint-rate errors at the samples of a
//!   block, and the turning quantities.
//! - [`dynamic`]: the torques and their errors (the `dynamics:` section) at a state, a block's
//!   samples and the points.
//! - The running reductions over a trajectory's samples, in path order: [`running_peaks`] (the
//!   motion peaks), [`running_errors`] (turning values of the errors, rate minima),
//!   [`running_torques`] (turning values of the torques), [`path_stats`] (warnings and
//!   conditioning), [`kept`] (the kept samples).
//! - [`branches`]: every IK branch side by side, at a point or along a path.
//! - [`point_analysis`]: one point ([`point_analysis::analyse_point`]).
//! - [`stream`]: one trajectory ([`stream::analyse_trajectory`]), its samples handed to a
//!   [`stream::SampleSink`].
//! - this module: [`run`], every point and trajectory.

pub mod branches;
pub mod dynamic;
pub mod geometric;
pub mod kept;
pub mod motion;
pub mod motion_errors;
pub mod path_stats;
pub mod point;
pub mod point_analysis;
pub mod result;
pub mod running_errors;
pub mod running_peaks;
pub mod running_torques;
pub mod samples;
pub mod settings;
pub mod stream;
pub mod trajectory_errors;
pub mod turning;

pub use point::{certified, family_dimension, method_result, shortfall};
pub use result::{
    Analysis, BranchSummary, ChainSummary, LegTiming, MethodResult, MotionPeaks, Peak,
    PointAnalysis, Sample, SampleMotion, Shortfall, TimingSummary, TrajectoryAnalysis, YieldEntry,
};
pub use settings::{
    DynamicsSettings, GeometricSettings, PathKind, PointSpec, Settings, TrajectorySpec,
};

use crate::error::{Error, Result};
use crate::model::Chain;
use rayon::prelude::*;

/// Runs the whole analysis: [`Settings::check`] once, then every point and trajectory in
/// parallel (results in the settings' order).
///
/// # Errors
/// Invalid settings; any IK or tolerance error, naming the point or trajectory it concerns.
///
/// # Example
/// ```
/// let cfg = chainacc::config::LoadedConfig::bundled().unwrap();
/// let (chain, settings) = cfg.resolve().unwrap();
/// let a = chainacc::analysis::run(&chain, &settings).unwrap();
/// assert_eq!(a.points[0].branches.len(), 4);
/// assert_eq!(a.trajectories.len(), 3);
/// println!("{}", chainacc::report::summary(&a, &cfg.name()));
/// ```
pub fn run(chain: &Chain, settings: &Settings) -> Result<Analysis> {
    run_streamed(chain, settings, &|_| Ok(Box::new(stream::Discard)))
}

/// As [`run`], handing every sample of each trajectory that keeps only some of its samples
/// ([`stream::streams`]) to the sink that `sink(i)` makes for trajectory `i` of the settings
/// (called only for those). The other trajectories keep every sample.
///
/// # Errors
/// As [`run`], and those of the sinks.
pub fn run_streamed(
    chain: &Chain,
    settings: &Settings,
    sink: &(dyn Fn(usize) -> Result<Box<dyn stream::SampleSink>> + Sync),
) -> Result<Analysis> {
    settings.check(chain)?;
    let points = settings
        .points
        .par_iter()
        .map(|p| {
            point_analysis::analyse_point(chain, p, settings)
                .map_err(|e| Error::InvalidInput(format!("point '{}': {e}", p.name)))
        })
        .collect::<Result<Vec<_>>>()?;
    let trajectories = settings
        .trajectories
        .par_iter()
        .enumerate()
        .map(|(i, t)| {
            // A trajectory that keeps every sample has its CSV files written from them.
            let mut sink = if stream::streams(t) {
                sink(i)?
            } else {
                Box::new(stream::Discard)
            };
            stream::analyse_trajectory(chain, t, settings, sink.as_mut())
        })
        .collect::<Result<Vec<_>>>()?;
    let (trajectories, torques): (Vec<_>, Vec<_>) = trajectories.into_iter().unzip();
    let dynamics = settings
        .dynamics
        .as_ref()
        .map(|d| dynamic::analyse(chain, d, &points, torques))
        .transpose()?;
    Ok(Analysis {
        points,
        trajectories,
        dynamics,
        ..Analysis::head(chain, settings)
    })
}

impl Analysis {
    /// The analysis of `chain` with `settings` before anything is computed: the chain, the
    /// limits, the methods and display units, the settings' warnings; no point, trajectory or
    /// dynamics yet (what a report needs to lay out its tables and CSV columns).
    pub fn head(chain: &Chain, settings: &Settings) -> Self {
        Analysis {
            chain: ChainSummary::of(chain),
            allowed: settings.allowed.clone(),
            allowed_rows: settings.allowed.rows().to_vec(),
            display: settings.display,
            methods: settings.methods.clone(),
            joint_scale: settings.scales.clone(),
            points: Vec::new(),
            trajectories: Vec::new(),
            warnings: settings::unit_warnings(chain, &settings.allowed),
            dynamics: None,
        }
    }
}
