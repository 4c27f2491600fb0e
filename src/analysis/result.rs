//! The results of an analysis: plain data that [`crate::report`] formats (text, CSV, JSON,
//! figures, HTML). SI units throughout (m, rad; prismatic joint values in m).

use crate::analysis::geometric::{GeometricResult, GeometricSample};
use crate::analysis::motion_errors::Part;
use crate::analysis::turning::Turning;
use crate::dynamics::allowed_inertial::AllowedInertialReport;
use crate::dynamics::inertial_errors::TorqueErrors;
use crate::errors::rate_inverse::{Level, RateTolerances};
use crate::kinematics::ik::IkSolution;
use crate::kinematics::motion::ToolMotion;
use crate::kinematics::timing::TimingSpec;
use crate::model::{Chain, JointKind};
use crate::tolerance::allocation::Comparison;
use crate::tolerance::certify::Certified;
use crate::tolerance::verify::CornerTable;
use crate::tolerance::yield_mc::YieldReport;
use crate::tolerance::{Allowed, JointTolerance, Method, Row, Tolerances};
use crate::units::DisplayUnits;

/// Everything `analyze` computed.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Analysis {
    /// The chain analysed.
    pub chain: ChainSummary,
    /// The allowed errors of the limited rows (m or rad), in the order of `allowed_rows`.
    pub allowed: Allowed,
    /// The limited rows: `x`, `y`, `z`, `rx`, `ry`, `rz`.
    pub allowed_rows: Vec<Row>,
    /// Display units of the report.
    pub display: DisplayUnits,
    /// The methods applied.
    pub methods: Vec<Method>,
    /// Per-joint scale factors of equal errors, when given.
    pub joint_scale: Option<Vec<f64>>,
    /// Point analyses, in config order.
    pub points: Vec<PointAnalysis>,
    /// Trajectory analyses, in config order.
    pub trajectories: Vec<TrajectoryAnalysis>,
    /// Things the user should know about the settings, e.g. an allowed error larger than the
    /// robot's reach ([`crate::analysis::settings::unit_warnings`]).
    pub warnings: Vec<String>,
    /// With `dynamics:`: the torques and their errors at the points and along the timed
    /// trajectories.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dynamics: Option<DynamicsAnalysis>,
}

/// What the report says about the chain.
#[derive(Debug, Clone, serde::Serialize)]
pub struct ChainSummary {
    /// Robot name from the URDF.
    pub robot: String,
    /// Base link.
    pub base_link: String,
    /// Tip link.
    pub tip_link: String,
    /// Joint types, e.g. `R-R-R`.
    pub types: String,
    /// Joint names, base to tip.
    pub joints: Vec<String>,
    /// Joint value units (`rad` or `m`), base to tip.
    pub units: Vec<&'static str>,
    /// Joint kinds, base to tip.
    #[serde(skip)]
    pub kinds: Vec<JointKind>,
    /// The tool point in the tip frame (m).
    pub tool_point: [f64; 3],
}

impl ChainSummary {
    /// The summary of `chain`.
    pub fn of(chain: &Chain) -> Self {
        let t = chain.tool().translation.vector;
        Self {
            robot: chain.robot_name().to_string(),
            base_link: chain.base_link().to_string(),
            tip_link: chain.tip_link().to_string(),
            types: chain.type_string(),
            joints: chain.joints().iter().map(|j| j.name.clone()).collect(),
            units: chain.joints().iter().map(|j| j.kind.si_unit()).collect(),
            kinds: chain.joints().iter().map(|j| j.kind).collect(),
            tool_point: [t.x, t.y, t.z],
        }
    }
}

/// The results of one method at one configuration.
#[derive(Debug, Clone, serde::Serialize)]
pub struct MethodResult {
    /// Allowed joint errors per axis and combined.
    pub tolerances: Tolerances,
    /// Corner tables per limited row with that row's joint errors (Tables 1-3). Joints a method leaves
    /// unconstrained are held at their nominal value. In JSON, a chain of more than
    /// [`FULL_CORNER_JOINTS`] joints lists only the [`LISTED_CORNERS`] worst corners of each.
    #[serde(serialize_with = "corner_tables_json")]
    pub corners: Vec<CornerTable>,
    /// Corner tables of every limited row with the combined (all rows at once) joint errors.
    #[serde(serialize_with = "corner_tables_json")]
    pub combined_corners: Vec<CornerTable>,
    /// Tolerances that really hold, when asked for: the largest scale of this method's combined
    /// allocation whose whole-box worst case stays within the limits.
    pub certified: Option<Certified>,
}

/// Up to this many joints the reports (text, HTML, JSON) list every corner of a corner table;
/// beyond it (2^9 = 512 corners and more) they list the [`LISTED_CORNERS`] farthest from nominal
/// and the counts, and the corner CSV keeps every corner.
pub const FULL_CORNER_JOINTS: usize = 8;

/// How many corners the reports list of a chain longer than [`FULL_CORNER_JOINTS`].
pub const LISTED_CORNERS: usize = 16;

/// The corners a report lists: every one, or the [`LISTED_CORNERS`] worst of a long chain.
pub fn listed_corners(t: &CornerTable) -> Vec<usize> {
    if t.dq.len() > FULL_CORNER_JOINTS {
        t.worst_corners(LISTED_CORNERS)
    } else {
        (0..t.corners.len()).collect()
    }
}

/// The corner tables in JSON: as they are up to [`FULL_CORNER_JOINTS`] joints; beyond, each with
/// its [`LISTED_CORNERS`] worst corners only (each with its `index` in the full table, which the
/// corner CSV holds), `corners_total` and a note.
fn corner_tables_json<S: serde::Serializer>(
    tables: &[CornerTable],
    s: S,
) -> std::result::Result<S::Ok, S::Error> {
    use serde::ser::SerializeSeq;
    let mut seq = s.serialize_seq(Some(tables.len()))?;
    for t in tables {
        if t.dq.len() <= FULL_CORNER_JOINTS {
            seq.serialize_element(t)?;
            continue;
        }
        let listed: Vec<serde_json::Value> = listed_corners(t)
            .into_iter()
            .map(|i| {
                let mut v = serde_json::json!(t.corners[i]);
                v["index"] = serde_json::json!(i);
                v
            })
            .collect();
        seq.serialize_element(&serde_json::json!({
            "axis": t.axis, "nominal": t.nominal, "lower": t.lower, "upper": t.upper, "dq": t.dq,
            "corners": listed, "corners_total": t.corners.len(), "worst": t.worst,
            "outside": t.outside,
            "corners_listed": format!(
                "the {} corners farthest from nominal of {} (each with its index in the full table); \
                 the corner CSV of the point holds every corner", LISTED_CORNERS, t.corners.len()
            ),
        }))?;
    }
    seq.end()
}

/// One analysed point.
#[derive(Debug, Clone, serde::Serialize)]
pub struct PointAnalysis {
    /// Its name.
    pub name: String,
    /// The tool point target (m).
    pub position: [f64; 3],
    /// Every branch found, sorted.
    pub branches: Vec<IkSolution>,
    /// Index into `branches` of the analysed one.
    pub chosen: usize,
    /// When the analysed branch only approaches the target: how far it stays from it.
    pub shortfall: Option<Shortfall>,
    /// The dimension of the family of solutions when the chain has more joints than the target
    /// constrains (`n - rank` of the tool-point Jacobian); 0 for isolated branches.
    pub family_dimension: usize,
    /// One entry per method.
    pub results: Vec<MethodResult>,
    /// With `all_branches`: every branch's allowed errors (empty otherwise).
    pub branch_table: Vec<BranchSummary>,
    /// With `all_branches`: the branch that allows the largest errors.
    pub best_branch: Option<usize>,
    /// With `allocation:`: equal errors, weighted and optimal allocations at the chosen branch.
    pub allocation: Option<Comparison>,
    /// With `allocation:` and certification: the optimal allocation's shape scaled so that its
    /// whole-box worst case holds.
    pub optimal_certified: Option<Certified>,
    /// With `monte_carlo:`: the yield of each method's all-axes tolerances (first order and,
    /// when certified, whole box), and of the optimal allocation.
    pub yields: Vec<YieldEntry>,
    /// With `geometric_errors:`: the direct model at the analysed branch, the allowed parameter
    /// errors and the statistical tolerances.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub geometric: Option<GeometricResult>,
}

/// How far a position target is from the point the chain reaches, when it only approaches it (a
/// planar arm and a point slightly off its plane): inverse kinematics converged in every direction
/// the tool point can move in, and what is left lies along `direction`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Shortfall {
    /// The distance from the target to the point reached (m).
    pub distance_m: f64,
    /// The unit vector (base frame) from the point reached to the target, signed so that its
    /// largest component is positive: the tool point cannot move along it (to first order).
    pub direction: [f64; 3],
}

/// The Monte Carlo yield of one set of joint tolerances.
#[derive(Debug, Clone, serde::Serialize)]
pub struct YieldEntry {
    /// What the tolerances are, e.g. `equal-errors, first order`.
    pub label: String,
    /// The joint-error box half-widths sampled (rad or m).
    pub dq: Vec<f64>,
    /// The estimate.
    pub report: YieldReport,
}

/// How much error one IK branch allows, at a point or along a whole trajectory.
#[derive(Debug, Clone, serde::Serialize)]
pub struct BranchSummary {
    /// Index into the sorted list of branches (at the point, or at a trajectory's first sample).
    pub branch: usize,
    /// The branch's joint values there (rad or m).
    pub q: Vec<f64>,
    /// Whether the branch stays inside the joint limits (at the point, or at every sample).
    pub within_limits: bool,
    /// Why the branch could not be followed to the end of the trajectory, if it could not.
    pub failed: Option<String>,
    /// Per method: the all-axes allowed error of each joint (the smallest along a trajectory).
    pub combined: Vec<Vec<JointTolerance>>,
    /// Per method: `sum_j ln dq_j` of `combined`, the log-volume of the allowed box (`None` when a
    /// joint is unconstrained).
    pub log_volume: Vec<Option<f64>>,
    /// Per method, with certification: the all-axes joint errors that hold over the whole box
    /// (the smallest along a trajectory).
    pub whole_box: Vec<Option<Vec<f64>>>,
}

/// One sample of a trajectory (the optional parts boxed: a long trajectory moves many samples).
#[derive(Debug, Clone, serde::Serialize)]
pub struct Sample {
    /// The sample's index along the whole trajectory (0 at the start): the row of the CSV, also
    /// when only some samples are kept ([`TrajectoryAnalysis::samples_kept`]).
    pub index: usize,
    /// Path parameter in `[0, 1]`.
    pub u: f64,
    /// Tool-point path length from the start (m).
    pub s: f64,
    /// Tool point (m).
    pub position: [f64; 3],
    /// Joint values (rad or m).
    pub q: Vec<f64>,
    /// Whether `q` is inside the joint limits.
    pub within_limits: bool,
    /// One entry per method.
    pub tolerances: Vec<Tolerances>,
    /// One entry per method when certification is on (see [`MethodResult::certified`]).
    pub certified: Vec<Option<Certified>>,
    /// With `geometric_errors:`: the pose error of the parameter errors at this sample.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub geometric: Option<Box<GeometricSample>>,
    /// With `timing:`: the time, the joint rates and accelerations and the tool's motion.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub motion: Option<Box<SampleMotion>>,
    /// With `timing:` and `geometric_errors:`: the velocity and acceleration errors (eq. 57).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub motion_errors: Option<Box<SampleMotionErrors>>,
    /// With `timing:` and `geometric_errors.allowed_velocity` (or `allowed_acceleration`): the
    /// allowed joint-rate (and joint-acceleration) errors at this sample.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub allowed_rates: Option<Box<SampleRates>>,
    /// With `timing:` and `dynamics:`: the torques at this sample, from when its block is
    /// computed until they are written and reduced (and for a kept sample until
    /// [`crate::analysis::dynamic::kept_torques`] gathers them). Not in the JSON: the torques are
    /// reported in [`DynamicsAnalysis`].
    #[serde(skip)]
    pub torques: Option<Box<StateTorques>>,
}

/// The motion at one sample of a timed trajectory (SI units, base axes).
///
/// The nominal values of the seed's velocity and acceleration errors (Negrean & Crisan, eq. 57):
/// the joint rates and accelerations are the `J.qd` and `J.qdd` of its error model.
#[derive(Debug, Clone, serde::Serialize)]
pub struct SampleMotion {
    /// Time from the start of the trajectory (s).
    pub t: f64,
    /// Rate of the path parameter `ds/dt` (m/s, or joint-space units per s for a joint path).
    pub sd: f64,
    /// `d2s/dt2`.
    pub sdd: f64,
    /// Joint rates (rad/s or m/s).
    pub qd: Vec<f64>,
    /// Joint accelerations (rad/s^2 or m/s^2).
    pub qdd: Vec<f64>,
    /// The tool's velocity and classical acceleration.
    pub tool: ToolMotion,
}

/// The largest value of one quantity along a timed trajectory, over its samples.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Peak {
    /// The value (SI).
    pub value: f64,
    /// The sample where it occurs (the first, on a tie).
    pub sample: usize,
    /// The time of that sample (s).
    pub t: f64,
}

/// The largest magnitudes of the tool's motion along a timed trajectory.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct MotionPeaks {
    /// Tool-point speed `|dp/dt|` (m/s).
    pub speed: Peak,
    /// Tool-point acceleration `|d2p/dt2|` (m/s^2).
    pub acceleration: Peak,
    /// Angular speed `|w|` (rad/s).
    pub angular_speed: Peak,
    /// Angular acceleration `|dw/dt|` (rad/s^2).
    pub angular_acceleration: Peak,
}

/// One leg of a timed trajectory.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct LegTiming {
    /// Its length (m, or joint-space length).
    pub length: f64,
    /// When it starts (s).
    pub start: f64,
    /// How long it takes (s).
    pub duration: f64,
}

/// How a trajectory is timed, and the largest values of its motion.
#[derive(Debug, Clone, serde::Serialize)]
pub struct TimingSummary {
    /// What was asked (SI units).
    pub spec: TimingSpec,
    /// The whole trajectory's duration (s).
    pub duration: f64,
    /// Its legs, rest to rest, in order.
    pub legs: Vec<LegTiming>,
    /// How the configurations along the path were found: `inverse kinematics` at every sample,
    /// the `minimum-norm path` of a redundant chain, or the `joint path` itself.
    pub configurations: &'static str,
    /// The largest magnitudes of the tool's motion, over the samples.
    pub peaks: MotionPeaks,
}

/// One analysed trajectory.
#[derive(Debug, Clone, serde::Serialize)]
pub struct TrajectoryAnalysis {
    /// Its name.
    pub name: String,
    /// `line`, `waypoints` or `joint_path`.
    pub kind: &'static str,
    /// How many samples the trajectory has (every one is a row of its CSV).
    pub samples_total: usize,
    /// How many of them `samples` holds: all of them, up to
    /// [`crate::analysis::kept::KEPT_SAMPLES`]; for a longer trajectory a bounded set: evenly
    /// spaced samples plus those holding the extremes of every plotted quantity
    /// ([`crate::analysis::kept`]).
    pub samples_kept: usize,
    /// The samples kept, in path order (each with its `index`).
    pub samples: Vec<Sample>,
    /// The largest change of one joint between consecutive samples (rad or m).
    pub largest_step: f64,
    /// Things the user should know (possible branch switch, samples outside the joint limits).
    pub warnings: Vec<String>,
    /// With `all_branches`: the path followed from every branch of its first sample.
    pub branch_table: Vec<BranchSummary>,
    /// With `all_branches`: the branch that allows the largest errors along the whole path.
    pub best_branch: Option<usize>,
    /// With `timing:`: the timing and the largest values of the tool's motion.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub timing: Option<TimingSummary>,
    /// With `geometric_errors:`: the turning values (eq. 58) of every error component along the
    /// path (pose; with `timing:` also velocity and acceleration).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub turning: Vec<Turning>,
    /// With `geometric_errors.allowed_velocity` (or `allowed_acceleration`) on a timed
    /// trajectory: per level and rule, the smallest allowed joint-rate (or joint-acceleration)
    /// error of each joint along the path, and where.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub rate_minima: Vec<RateMinimum>,
    /// The Jacobian's conditioning over every sample (kept or not).
    #[serde(skip)]
    pub conditioning: PathConditioning,
}

impl TrajectoryAnalysis {
    /// Whether `samples` holds only some of the samples (a long trajectory, whose per-sample CSV
    /// files were written while it was analysed).
    pub fn reduced(&self) -> bool {
        self.samples_kept < self.samples_total
    }

    /// Sample `index` of the trajectory (by [`Sample::index`]), if it is kept (every sample is,
    /// unless the trajectory is [`Self::reduced`]).
    pub fn sample(&self, index: usize) -> Option<&Sample> {
        let k = self.samples.partition_point(|s| s.index < index);
        self.samples.get(k).filter(|s| s.index == index)
    }
}

/// The Jacobian's conditioning along a whole trajectory (every sample, kept or not).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PathConditioning {
    /// Samples seen.
    pub samples: usize,
    /// Samples where the condition number is undefined (rank below 3).
    pub rank_deficient: usize,
    /// The path length `s` (m) of the first of those.
    pub first_rank_deficient_s: Option<f64>,
    /// The largest finite condition number and the path length (m) where it occurs (the last
    /// sample, on a tie).
    pub largest: Option<(f64, f64)>,
    /// The sample index of `largest`.
    pub largest_sample: Option<usize>,
}

/// The velocity and acceleration errors at one sample (first order, base axes): signed, worst
/// case and RSS, each per axis.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SampleMotionErrors {
    /// `E_va e` of the velocity `[v; w]` (m/s, rad/s).
    pub velocity: Part,
    /// Its worst case `sum_j |E_ij| |e_j|`.
    pub velocity_worst_case: Part,
    /// `E_va e` of the acceleration `[a; alpha]` (m/s^2, rad/s^2).
    pub acceleration: Part,
    /// Its worst case.
    pub acceleration_worst_case: Part,
    /// The RSS `sqrt(sum_j (E_ij e_j)^2)` of the velocity error, per axis (the parameter errors
    /// taken as independent standard deviations; [`MotionTransfer::rss`]).
    pub velocity_rss: Part,
    /// The RSS of the acceleration error, per axis.
    pub acceleration_rss: Part,
}

/// The allowed joint-rate and joint-acceleration errors at one timed sample, from the section's
/// `allowed_velocity` and `allowed_acceleration` (see [`add_allowed_rates`]).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SampleRates {
    /// The joint value errors `J.q` held (rad or m): the first method's all-axes allowed joint
    /// errors at the sample (0 for a joint it leaves unconstrained).
    pub held_q: Vec<f64>,
    /// With allowed velocity errors: the allowed joint-rate errors, equal errors then equal
    /// effects (a rule that cannot be applied is a note).
    /// In JSON, compact: per rule its `method`, `allowed` rows, `held` worst cases, `combined`
    /// (all rows at once) and per row (`axes`) the joints' allowed errors.
    #[serde(skip_serializing_if = "Vec::is_empty", serialize_with = "compact")]
    pub velocity: Vec<RateTolerances>,
    /// With allowed acceleration errors: the allowed joint-acceleration errors.
    #[serde(skip_serializing_if = "Vec::is_empty", serialize_with = "compact")]
    pub acceleration: Vec<RateTolerances>,
    /// Rules that could not be applied, with the reason.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub notes: Vec<String>,
}

/// The rules' results without the sensitivities and conditioning (kept small: one per sample).
fn compact<S: serde::Serializer>(
    list: &[RateTolerances],
    s: S,
) -> std::result::Result<S::Ok, S::Error> {
    use serde::ser::SerializeSeq;
    let mut seq = s.serialize_seq(Some(list.len()))?;
    for r in list {
        let axes: Vec<serde_json::Value> = r
            .tolerances
            .axes
            .iter()
            .map(|a| serde_json::json!({ "axis": a.axis, "joints": a.joints }))
            .collect();
        seq.serialize_element(&serde_json::json!({
            "method": r.tolerances.method,
            "allowed": r.allowed,
            "held": r.held,
            "combined": r.tolerances.combined,
            "axes": axes,
        }))?;
    }
    seq.end()
}

/// Where one joint's allowed rate (or acceleration) error is smallest along a trajectory.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct JointMinimum {
    /// The smallest all-rows allowed error (rad/s or m/s; rad/s^2 or m/s^2).
    pub value: f64,
    /// The sample (the first, on a tie).
    pub sample: usize,
    /// Its path parameter.
    pub u: f64,
    /// Its time (s).
    pub t: f64,
}

/// The smallest allowed joint-rate (or joint-acceleration) errors of one rule along a trajectory.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RateMinimum {
    /// Velocity (joint rates) or acceleration (joint accelerations).
    pub level: Level,
    /// Equal errors or equal effects.
    pub method: Method,
    /// Per joint, the smallest of its all-rows allowed errors over the samples (`None` when no
    /// sample limits it).
    pub joints: Vec<Option<JointMinimum>>,
    /// Samples where the rule could not be applied (the held errors alone use up an allowed
    /// error: no joint-rate error is allowed there).
    pub failed_samples: Vec<usize>,
}

/// The torques at one state and their errors.
#[derive(Debug, Clone, serde::Serialize)]
pub struct StateTorques {
    /// The nominal torques (N m or N, one per joint).
    pub tau: Vec<f64>,
    /// The torque errors (with parameter errors).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub errors: Option<TorqueErrors>,
    /// `dq'' = -M^-1 dtau` (rad/s^2 or m/s^2) of the linear torque errors.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub joint_acceleration_error: Option<Vec<f64>>,
    /// The tool acceleration error `J_t dq''` (m/s^2 then rad/s^2, base axes).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tool_acceleration_error: Option<[f64; 6]>,
}

/// The torques at a point.
#[derive(Debug, Clone, serde::Serialize)]
pub struct PointTorques {
    /// The point's name.
    pub name: String,
    /// The analysed branch's joint values (rad or m).
    pub q: Vec<f64>,
    /// Torques held still there.
    pub torques: StateTorques,
    /// With `allowed_torque`: the allowed inertial-parameter errors held still there, by equal
    /// errors and equal effects ([`crate::dynamics::allowed_inertial::allowed_inertial_at`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub allowed_inertial_errors: Option<AllowedInertialReport>,
}

/// The torques along a timed trajectory.
#[derive(Debug, Clone, serde::Serialize)]
pub struct TrajectoryTorques {
    /// The trajectory's name.
    pub name: String,
    /// The indices ([`Sample::index`]) of the kept samples (all of them, up to
    /// [`crate::analysis::kept::KEPT_SAMPLES`]), in path order.
    pub samples: Vec<usize>,
    /// The time of each (s).
    pub t: Vec<f64>,
    /// The path parameter of each.
    pub u: Vec<f64>,
    /// The torques at each.
    pub states: Vec<StateTorques>,
    /// The turning values: `J.tau`, and with errors `J.dtau`, `J.dtau_worst`, `J.dqdd`, and the
    /// tool's `dax`, `day`, `daz` (m/s^2); over every sample, kept or not.
    pub turning: Vec<Turning>,
}

impl TrajectoryTorques {
    /// The position in `t`, `u` and `states` of sample `index` ([`Sample::index`]), if it is
    /// there (every sample is, unless the trajectory keeps only some).
    pub fn position(&self, index: usize) -> Option<usize> {
        let k = self.samples.partition_point(|&i| i < index);
        (self.samples.get(k) == Some(&index)).then_some(k)
    }
}

/// Everything the `dynamics:` section gives.
#[derive(Debug, Clone, serde::Serialize)]
pub struct DynamicsAnalysis {
    /// Gravity (m/s^2, base frame).
    pub gravity: [f64; 3],
    /// The parameter errors' names (empty without errors).
    pub parameters: Vec<String>,
    /// The torque units per joint (`N m` or `N`).
    pub torque_units: Vec<&'static str>,
    /// One entry per point.
    pub points: Vec<PointTorques>,
    /// One entry per timed trajectory (untimed ones have no rates: no entry).
    pub trajectories: Vec<TrajectoryTorques>,
}

/// `N m` for a revolute joint, `N` for a prismatic one.
pub fn torque_unit(chain: &Chain, i: usize) -> &'static str {
    if chain.joints()[i].kind.is_rotational() {
        "N m"
    } else {
        "N"
    }
}
