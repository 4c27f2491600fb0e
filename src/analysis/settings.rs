//! What an analysis is asked to do, resolved to SI units and validated once.
//!
//! A config file ([`crate::config`]) or the command line becomes one [`Settings`] value before any
//! work starts; [`Settings::check`] (called by [`crate::analysis::run`]) validates it against the
//! chain, and every step below trusts it.

use crate::error::{Error, Result};
use crate::kinematics::ik::IkOptions;
use crate::kinematics::timing::{Profile, TimingRule, TimingSpec};
use crate::kinematics::trajectory::{BranchChoice, PathGeometry, PathSpec};
use crate::model::Chain;
use crate::tolerance::yield_mc::{Distribution, YieldOptions};
use crate::tolerance::{Allowed, Method, check_scales, mixed_units_error};
use crate::units::DisplayUnits;
use nalgebra::Vector3;

/// The most samples one trajectory may have. A trajectory is analysed block by block
/// ([`super::stream`]): it keeps a bounded set of samples in memory, whatever its length.
pub const MAX_TRAJECTORY_SAMPLES: usize = 10_000_000;

/// The most Monte Carlo samples per set of tolerances (memory: 8 bytes per sample and measure).
pub const MAX_MONTE_CARLO_SAMPLES: usize = crate::tolerance::yield_mc::MAX_SAMPLES;

/// Everything an analysis needs, in SI units.
#[derive(Debug, Clone)]
pub struct Settings {
    /// The limited rows of the tool's pose error and their allowed errors.
    pub allowed: Allowed,
    /// The rules that share the allowed errors among the joints (at least one).
    pub methods: Vec<Method>,
    /// Per-joint scale factors of equal errors (one per joint, positive).
    pub scales: Option<Vec<f64>>,
    /// Inverse-kinematics options.
    pub ik: IkOptions,
    /// Also certify the tolerances over the whole box, at every point and trajectory sample.
    pub certify: bool,
    /// Compare allocations at points: `Some(weights)` (the weights may be absent).
    pub allocation: Option<Option<Vec<f64>>>,
    /// Estimate the yield at points.
    pub monte_carlo: Option<YieldOptions>,
    /// Geometric errors carried to the tool at every point and sample.
    pub geometric: Option<GeometricSettings>,
    /// Display units of the report.
    pub display: DisplayUnits,
    /// Single points, in order.
    pub points: Vec<PointSpec>,
    /// Trajectories, in order.
    pub trajectories: Vec<TrajectorySpec>,
    /// The torques and their errors (the `dynamics:` section).
    pub dynamics: Option<DynamicsSettings>,
}

/// The `geometric_errors:` of an analysis: the chain's error model, the parameter set and the
/// options at points.
#[derive(Debug, Clone)]
pub struct GeometricSettings {
    /// The chain's error model.
    pub model: crate::errors::ErrorModel,
    /// The parameters and their errors.
    pub set: crate::errors::ParameterSet,
    /// The probability of the statistical tolerances (in `(0, 1)`).
    pub probability: f64,
    /// Monte Carlo samples of their check (0: none).
    pub samples: usize,
    /// The Monte Carlo seed.
    pub seed: u64,
    /// The joint-rate and joint-acceleration errors (`J.qd`, `J.qdd`) of the section, used along
    /// timed trajectories ([`crate::errors::motion`]).
    pub rates: crate::errors::motion::RateErrors,
    /// Allowed errors of the tool's velocity (m/s, rad/s): at every timed sample, the allowed
    /// joint-rate errors ([`crate::analysis::trajectory_errors`]).
    pub allowed_velocity: Option<crate::tolerance::Allowed>,
    /// Allowed errors of the tool's acceleration (m/s^2, rad/s^2): the allowed
    /// joint-acceleration errors.
    pub allowed_acceleration: Option<crate::tolerance::Allowed>,
}

/// The validated `dynamics:` section.
#[derive(Debug, Clone)]
pub struct DynamicsSettings {
    /// The dynamic model (with the section's gravity).
    pub model: crate::dynamics::Model,
    /// The parameter errors, when given.
    pub errors: Option<crate::dynamics::error_set::ErrorSet>,
    /// The allowed torque error of each joint (N m or N), when given: the allowed
    /// inertial-parameter errors at every point.
    pub allowed_torque: Option<Vec<f64>>,
}

/// One point: a tool-point target and the branch to analyse.
#[derive(Debug, Clone)]
pub struct PointSpec {
    /// Its name (becomes a file name).
    pub name: String,
    /// The tool point target (m, base frame).
    pub position: Vector3<f64>,
    /// Which IK branch to analyse.
    pub choice: BranchChoice,
    /// Also tabulate every branch.
    pub all_branches: bool,
}

/// What kind of path a trajectory is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PathKind {
    /// A straight segment of the tool point.
    Line,
    /// A polyline of the tool point.
    Waypoints,
    /// A polyline in joint space.
    JointPath,
}

impl PathKind {
    /// `line`, `waypoints` or `joint_path`.
    pub fn name(self) -> &'static str {
        match self {
            PathKind::Line => "line",
            PathKind::Waypoints => "waypoints",
            PathKind::JointPath => "joint_path",
        }
    }
}

/// One trajectory.
#[derive(Debug, Clone)]
pub struct TrajectorySpec {
    /// Its name (becomes a file name).
    pub name: String,
    /// What kind of path.
    pub kind: PathKind,
    /// The path: tool points (m) or joint values (rad or m).
    pub path: PathSpec,
    /// Samples, ends included.
    pub samples: usize,
    /// The branch of the first sample (tool-point paths).
    pub choice: BranchChoice,
    /// Also follow the path from every branch of its first sample.
    pub all_branches: bool,
    /// How the path is travelled in time; `None`: untimed (positions only).
    pub timing: Option<TimingSpec>,
}

impl Settings {
    /// Checks the settings against the chain: what the config's types cannot say.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] naming the key at fault: no method, nothing to analyse, names that
    /// are not unique or not safe as file names, scale factors of the wrong length or sign, equal
    /// errors on a chain that mixes revolute and prismatic joints without scale factors, Monte Carlo
    /// samples out of range or `sigma` of the wrong length, joint vectors of the wrong length or
    /// not finite, `all_branches` on a joint path, a timing whose values are not positive, without
    /// a limit, a trapezoidal profile with limits but no acceleration, or a timed path with two
    /// equal consecutive points.
    pub fn check(&self, chain: &Chain) -> Result<()> {
        let bad = |m: String| Err(Error::InvalidInput(m));
        if self.methods.is_empty() {
            return bad("methods: give at least one of equal-errors, equal-effects".into());
        }
        if self.points.is_empty() && self.trajectories.is_empty() {
            return bad(
                "nothing to analyse: give at least one entry under `points:` or `trajectories:`"
                    .into(),
            );
        }
        self.check_names()?;
        if let Some(s) = &self.scales {
            check_scales(chain, s)?;
        } else if self.methods.contains(&Method::EqualErrors) && chain.mixes_units() {
            return Err(mixed_units_error(chain));
        }
        if let Some(m) = &self.monte_carlo {
            if m.samples == 0 || m.samples > MAX_MONTE_CARLO_SAMPLES {
                return bad(format!(
                    "monte_carlo.samples must be between 1 and {MAX_MONTE_CARLO_SAMPLES}, got {}",
                    m.samples
                ));
            }
            if let Distribution::Normal { sigma } = &m.distribution {
                check_joint_vector(chain, sigma, "monte_carlo.sigma")?;
                if let Some(v) = sigma.iter().find(|v| **v < 0.0) {
                    return bad(format!("monte_carlo.sigma: {v} is negative"));
                }
            }
        }
        if let Some(g) = &self.geometric {
            if !(g.probability > 0.0 && g.probability < 1.0) {
                return bad(format!(
                    "geometric_errors.probability must be between 0 and 1 (exclusive), got {}",
                    g.probability
                ));
            }
            if g.samples > MAX_MONTE_CARLO_SAMPLES {
                return bad(format!(
                    "geometric_errors.samples must be at most {MAX_MONTE_CARLO_SAMPLES}, got {}",
                    g.samples
                ));
            }
        }
        for p in &self.points {
            if let BranchChoice::Seed(s) = &p.choice {
                check_joint_vector(chain, s, &format!("points '{}'.seed", p.name))?;
            }
        }
        for t in &self.trajectories {
            self.check_trajectory(chain, t)?;
        }
        Ok(())
    }

    fn check_trajectory(&self, chain: &Chain, t: &TrajectorySpec) -> Result<()> {
        let what = format!("trajectory '{}'", t.name);
        if t.samples < 2 {
            return Err(Error::InvalidInput(format!(
                "{what}: samples must be at least 2, got {}",
                t.samples
            )));
        }
        if t.samples > MAX_TRAJECTORY_SAMPLES {
            return Err(Error::InvalidInput(format!(
                "{what}: samples must be at most {MAX_TRAJECTORY_SAMPLES}, got {}",
                t.samples
            )));
        }
        if t.all_branches && t.kind == PathKind::JointPath {
            return Err(Error::InvalidInput(format!(
                "{what}: `all_branches` needs a tool-point path, not a joint_path"
            )));
        }
        if let PathSpec::Joint(qs) = &t.path {
            for q in qs {
                check_joint_vector(chain, q, &format!("{what}.joint_path"))?;
            }
        }
        if let BranchChoice::Seed(s) = &t.choice {
            check_joint_vector(chain, s, &format!("{what}.seed"))?;
        }
        if let Some(timing) = &t.timing {
            check_timing(chain, timing, &t.path, &format!("{what}.timing"))?;
        }
        Ok(())
    }

    /// Names become file names: they must be unique and safe.
    fn check_names(&self) -> Result<()> {
        let names = self
            .points
            .iter()
            .map(|p| &p.name)
            .chain(self.trajectories.iter().map(|t| &t.name));
        let mut seen = std::collections::HashSet::new();
        for n in names {
            if n.is_empty()
                || !n
                    .chars()
                    .all(|ch| ch.is_ascii_alphanumeric() || "-_.".contains(ch))
                || n.starts_with('.')
            {
                return Err(Error::InvalidInput(format!(
                    "name '{n}': use letters, digits, '-', '_' or '.' (it becomes a file name)"
                )));
            }
            if !seen.insert(n.as_str()) {
                return Err(Error::InvalidInput(format!(
                    "name '{n}' is used twice among points and trajectories"
                )));
            }
        }
        Ok(())
    }
}

/// Checks a trajectory's timing: positive finite values, one limit per joint, an acceleration
/// for a trapezoidal profile with limits, and legs of nonzero length. `what` names the key.
fn check_timing(chain: &Chain, spec: &TimingSpec, path: &PathSpec, what: &str) -> Result<()> {
    let bad = |m: String| Err(Error::InvalidInput(m));
    let positive = |v: f64, key: &str, unit: &str| {
        if v > 0.0 && v.is_finite() {
            Ok(())
        } else {
            Err(Error::InvalidInput(format!(
                "{what}.{key}: {v} {unit} is not positive and finite"
            )))
        }
    };
    let (speed_key, acc_key, has_speed, has_acc) = match &spec.rule {
        TimingRule::Duration(t) => {
            positive(*t, "duration", "s")?;
            ("", "", true, true)
        }
        TimingRule::ToolLimits {
            speed,
            acceleration,
        } => {
            if let Some(v) = speed {
                positive(*v, "speed", "m/s")?;
            }
            if let Some(a) = acceleration {
                positive(*a, "acceleration", "m/s^2")?;
            }
            (
                "speed",
                "acceleration",
                speed.is_some(),
                acceleration.is_some(),
            )
        }
        TimingRule::JointLimits {
            speed,
            acceleration,
        } => {
            for (key, l) in [("joint_speed", speed), ("joint_acceleration", acceleration)] {
                if let Some(l) = l {
                    check_joint_vector(chain, l, &format!("{what}.{key}"))?;
                    if let Some((j, v)) = l.iter().enumerate().find(|(_, v)| **v <= 0.0) {
                        return bad(format!(
                            "{what}.{key} (joint '{}'): {v} is not positive",
                            chain.joints()[j].name
                        ));
                    }
                }
            }
            (
                "joint_speed",
                "joint_acceleration",
                speed.is_some(),
                acceleration.is_some(),
            )
        }
    };
    if !has_speed && !has_acc {
        return bad(format!(
            "{what}: give `{speed_key}` or `{acc_key}` (or both)"
        ));
    }
    if spec.profile == Profile::Trapezoidal && !has_acc {
        return bad(format!(
            "{what}: a trapezoidal profile with limits needs `{acc_key}` too"
        ));
    }
    let geometry =
        PathGeometry::new(path).map_err(|e| Error::InvalidInput(format!("{what}: {e}")))?;
    if let Some(k) = (0..geometry.legs()).find(|&k| geometry.leg_length(k) <= 0.0) {
        return bad(format!(
            "{what}: points {} and {} of the path are the same; a timed path needs legs of nonzero length",
            k + 1,
            k + 2
        ));
    }
    Ok(())
}

/// Checks that `q` has one finite value per joint of `chain`; `what` names it in the message.
pub fn check_joint_vector(chain: &Chain, q: &[f64], what: &str) -> Result<()> {
    if q.len() != chain.dof() {
        return Err(Error::InvalidInput(format!(
            "{what}: {} values given for a chain of {} joints ({})",
            q.len(),
            chain.dof(),
            chain
                .joints()
                .iter()
                .map(|j| j.name.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        )));
    }
    if let Some((j, v)) = q.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(Error::InvalidInput(format!(
            "{what} (joint '{}'): {v} is not finite",
            chain.joints()[j].name
        )));
    }
    Ok(())
}

/// The robot's reach from its base (m): the lengths of every joint origin, of the fixed origins
/// after the last moving joint and of the tool, plus the travel of each prismatic joint, added up.
/// No tool point is farther than this from the base origin, at any configuration.
///
/// # Example
/// ```
/// let chain = chainacc::urdf::load_chain("robots/rrr.urdf", &Default::default()).unwrap();
/// // The paper's R-R-R: 1 m of column, 1 m of link 2, and the tool point (0.15, 0.6, 0.4) m.
/// let reach = chainacc::analysis::settings::reach(&chain);
/// assert!(reach > 2.0 && reach < 3.0, "{reach}");
/// ```
pub fn reach(chain: &Chain) -> f64 {
    let travel = |j: &crate::model::Joint| match (j.kind.is_rotational(), j.limits) {
        (false, Some(l)) => l.lower.abs().max(l.upper.abs()),
        _ => 0.0,
    };
    let joints: f64 = chain
        .motions()
        .iter()
        .map(|m| m.joint.origin.translation.vector.norm() + travel(&m.joint))
        .sum();
    joints + chain.tip_offset().translation.vector.norm() + chain.tool().translation.vector.norm()
}

/// Warnings about allowed errors that are probably in the wrong unit: a position error larger than
/// the robot's [`reach`] (a bare `7.5` is 7.5 m, not 7.5 mm), a rotation error of more than half a
/// turn (a bare `5` is 5 rad). Empty when every value is plausible.
///
/// # Example
/// ```
/// use chainacc::{analysis::settings::unit_warnings, tolerance::Allowed, urdf};
/// let chain = urdf::load_chain("robots/rrr.urdf", &Default::default()).unwrap();
/// let w = unit_warnings(&chain, &Allowed::new(7.5, 7.5, 12.5).unwrap());
/// assert_eq!(w.len(), 3);
/// assert!(w[0].contains("did you mean 7.5 mm?"), "{}", w[0]);
/// assert!(unit_warnings(&chain, &Allowed::new(0.0075, 0.0075, 0.0125).unwrap()).is_empty());
/// ```
pub fn unit_warnings(chain: &Chain, allowed: &Allowed) -> Vec<String> {
    let reach = reach(chain);
    allowed
        .iter()
        .filter_map(|(r, v)| {
            if r.is_angular() {
                (v > std::f64::consts::PI).then(|| {
                    format!(
                        "the allowed |d{r}| = {v} rad is more than half a turn; bare angles are \
                         radians (degrees with --deg): did you mean {v} deg?"
                    )
                })
            } else {
                (v > reach).then(|| {
                    format!(
                        "the allowed |d{r}| = {v} m is larger than the robot's reach ({reach:.3} m, \
                         the joint origins, prismatic travel and tool added up); bare lengths are \
                         metres: did you mean {} mm?",
                        v
                    )
                })
            }
        })
        .collect()
}
