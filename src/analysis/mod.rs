//! The analysis: what `chainacc analyze` computes, from validated [`Settings`] to a plain
//! [`Analysis`] that [`crate::report`] formats.
//!
//! For every point: every IK branch, the chosen branch's allowed joint errors by each method, the
//! corner tables (the paper's Tables 1-3), and on request certified tolerances, allocations and
//! yields. For every trajectory: warm-started IK at each sample and the allowed joint errors along
//! the path (the paper's Figs. 5-10); for a timed one also the joint rates and accelerations and the
//! tool's velocity and acceleration at each sample.
//!
//! - [`settings`]: the validated, SI-unit input ([`Settings`], [`PointSpec`], [`TrajectorySpec`]).
//! - [`result`]: the output types.
//! - [`point`]: one configuration ([`method_result`]) and one point ([`point::analyse_point`]).
//! - [`branches`]: every IK branch side by side.
//! - [`geometric`]: geometric errors at one configuration (the `geometric_errors:` section).
//! - [`motion`]: the timing of a trajectory and the motion at its samples.
//! - [`trajectory`]: one trajectory.
//! - [`stream`]: a long trajectory, block by block, keeping a bounded set of samples.
//! - [`path_stats`]: the warnings and conditioning of a path, gathered sample by sample.
//! - [`dynamic`]: the torques and their errors (the `dynamics:` section).
//! - [`turning`]: the turning values (extremes, eq. 58) of a quantity along a trajectory.

pub mod branches;
pub mod dynamic;
pub mod geometric;
pub mod motion;
pub mod motion_errors;
pub mod path_stats;
pub mod point;
pub mod result;
pub mod running_errors;
pub mod settings;
pub mod stream;
pub mod trajectory;
pub mod trajectory_errors;
pub mod turning;

pub use point::{certified, family_dimension, method_result, shortfall};
pub use result::{
    Analysis, BranchSummary, ChainSummary, LegTiming, MethodResult, MotionPeaks, Peak,
    PointAnalysis, Sample, SampleMotion, Shortfall, TimingSummary, TrajectoryAnalysis, YieldEntry,
};
pub use settings::{GeometricSettings, PathKind, PointSpec, Settings, TrajectorySpec};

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

/// As [`run`], handing every sample of each streamed trajectory ([`stream::streams`]) to the sink
/// that `sink(i)` makes for trajectory `i` of the settings (called only for those). The other
/// trajectories keep every sample.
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
            point::analyse_point(chain, p, settings)
                .map_err(|e| Error::InvalidInput(format!("point '{}': {e}", p.name)))
        })
        .collect::<Result<Vec<_>>>()?;
    let trajectories = settings
        .trajectories
        .par_iter()
        .enumerate()
        .map(|(i, t)| {
            if stream::streams(t) {
                stream::analyse_streamed(chain, t, settings, sink(i)?.as_mut())
            } else {
                trajectory::analyse_trajectory(chain, t, settings).map(|t| (t, None))
            }
        })
        .collect::<Result<Vec<_>>>()?;
    let (trajectories, streamed_torques): (Vec<_>, Vec<_>) = trajectories.into_iter().unzip();
    let dynamics = settings
        .dynamics
        .as_ref()
        .map(|d| dynamic::analyse(chain, d, &points, &trajectories, streamed_torques))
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
