//! The schema of the YAML config: one struct per section, unknown keys rejected.

use crate::kinematics::timing::Profile;
use crate::tolerance::{Method, Row};
use crate::units::{DisplayUnits, Quantity, QuantityVisitor};
use serde::Deserialize;
use std::collections::BTreeMap;

/// The whole config file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Config {
    /// Which URDF, which chain in it, and the tool.
    pub robot: RobotConfig,
    /// Units of the printed results (default: deg and m).
    #[serde(default)]
    pub display: DisplayUnits,
    /// Allowed absolute errors of the tool point along the base x, y, z axes and of the tool
    /// frame's rotation about them.
    pub allowed: AllowedConfig,
    /// The rules that share the allowed errors among joints (default: `[equal-errors]`).
    #[serde(default = "default_methods")]
    pub methods: Vec<Method>,
    /// Per-joint scale factors for equal errors (needed when R and T joints mix).
    #[serde(default)]
    pub joint_scale: Option<Vec<f64>>,
    /// Also compute the tolerances that really hold (whole-box worst case, bisection): at every
    /// point and trajectory sample, beside the first-order ones. Default `false`.
    #[serde(default)]
    pub certify: bool,
    /// At every point, also compare equal errors with a weighted and the optimal allocation
    /// (the largest box of joint errors that meets every axis to first order).
    #[serde(default)]
    pub allocation: Option<AllocationConfig>,
    /// At every point, also estimate the yield by Monte Carlo: the fraction of random joint errors
    /// for which the tool point stays within the allowed errors.
    #[serde(default)]
    pub monte_carlo: Option<MonteCarloConfig>,
    /// Geometric and joint errors (bounds or standard deviations) carried to the tool at every
    /// point and trajectory sample (the direct model), with allowed parameter errors and
    /// statistical tolerances at points.
    #[serde(default)]
    pub geometric_errors: Option<GeometricErrorsConfig>,
    /// Single points: every IK branch, the allowed joint errors and the corner tables.
    #[serde(default)]
    pub points: Vec<PointConfig>,
    /// Trajectories: IK along the path and the allowed joint errors at every sample.
    #[serde(default)]
    pub trajectories: Vec<TrajectoryConfig>,
    /// The torques from the URDF inertials, and their errors, at the points and along the timed
    /// trajectories.
    #[serde(default)]
    pub dynamics: Option<super::dynamics::DynamicsConfig>,
}

fn default_methods() -> Vec<Method> {
    vec![Method::EqualErrors]
}

/// The `robot:` section.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotConfig {
    /// Path of the URDF or xacro file, relative to the config file.
    pub urdf: String,
    /// Args of a xacro `urdf`, `NAME: VALUE` (xacro's `NAME:=VALUE`).
    #[serde(default)]
    pub xacro_args: BTreeMap<String, XacroArgValue>,
    /// Folders of the ROS packages a xacro `urdf` finds with `$(find NAME)`, `NAME: DIR`,
    /// relative to the config file.
    #[serde(default)]
    pub package_paths: BTreeMap<String, String>,
    /// Base link (default: the URDF's root link).
    #[serde(default)]
    pub base: Option<String>,
    /// Tip link (default: the only leaf link).
    #[serde(default)]
    pub tip: Option<String>,
    /// Tool frame in the tip link's frame.
    #[serde(default)]
    pub tool: Option<ToolConfig>,
}

/// The value of a xacro arg: a string, or a YAML boolean or number, passed on as its text
/// (`true`, `0.5`).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum XacroArgValue {
    /// A string.
    Text(String),
    /// `true` or `false`.
    Bool(bool),
    /// An integer.
    Int(i64),
    /// A number.
    Float(f64),
}

impl std::fmt::Display for XacroArgValue {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Text(s) => f.write_str(s),
            Self::Bool(b) => write!(f, "{b}"),
            Self::Int(i) => write!(f, "{i}"),
            Self::Float(x) => write!(f, "{x}"),
        }
    }
}

/// A tool frame: `xyz` (m) and `rpy` (rad) in the tip link's frame, URDF convention.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ToolConfig {
    /// Position of the tool point.
    pub xyz: [Quantity; 3],
    /// Orientation of the tool frame, fixed-axis roll, pitch, yaw (default 0).
    #[serde(default)]
    pub rpy: Option<[Quantity; 3]>,
}

/// The `allowed:` section: any of `x`, `y`, `z` (lengths: the tool point's error along the base
/// axes) and `rx`, `ry`, `rz` (angles: the tool frame's rotation error about the base axes).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AllowedConfig {
    /// Allowed |dx|.
    #[serde(default)]
    pub x: Option<Quantity>,
    /// Allowed |dy|.
    #[serde(default)]
    pub y: Option<Quantity>,
    /// Allowed |dz|.
    #[serde(default)]
    pub z: Option<Quantity>,
    /// Allowed rotation error about the base x axis.
    #[serde(default)]
    pub rx: Option<Quantity>,
    /// Allowed rotation error about the base y axis.
    #[serde(default)]
    pub ry: Option<Quantity>,
    /// Allowed rotation error about the base z axis.
    #[serde(default)]
    pub rz: Option<Quantity>,
}

impl AllowedConfig {
    /// The given rows and their quantities, in the order x, y, z, rx, ry, rz.
    pub fn rows(&self) -> Vec<(Row, &Quantity)> {
        [&self.x, &self.y, &self.z, &self.rx, &self.ry, &self.rz]
            .into_iter()
            .zip(Row::ALL)
            .filter_map(|(q, r)| q.as_ref().map(|q| (r, q)))
            .collect()
    }
}

/// One analysed point.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointConfig {
    /// Name used in reports and file names.
    pub name: String,
    /// Tool point position in the base frame.
    pub position: [Quantity; 3],
    /// Start configuration of Newton-Raphson, selecting the branch to analyse.
    #[serde(default)]
    pub seed: Option<Vec<Quantity>>,
    /// Index of the branch to analyse in the sorted list of all branches (instead of `seed`).
    #[serde(default)]
    pub branch: Option<usize>,
    /// Also tabulate the allowed errors of every IK branch and name the one that allows the
    /// largest errors. Default `false`.
    #[serde(default)]
    pub all_branches: bool,
}

/// One trajectory: exactly one of `line`, `waypoints` or `joint_path`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrajectoryConfig {
    /// Name used in reports and file names.
    pub name: String,
    /// A straight segment of the tool point.
    #[serde(default)]
    pub line: Option<LineConfig>,
    /// A polyline of the tool point through these points.
    #[serde(default)]
    pub waypoints: Option<Vec<[Quantity; 3]>>,
    /// A path in joint space through these configurations (no IK needed).
    #[serde(default)]
    pub joint_path: Option<Vec<Vec<Quantity>>>,
    /// Number of samples, ends included, evenly spaced along the path (at least 2).
    pub samples: usize,
    /// Start configuration for the first sample's IK.
    #[serde(default)]
    pub seed: Option<Vec<Quantity>>,
    /// Branch index for the first sample's IK (instead of `seed`).
    #[serde(default)]
    pub branch: Option<usize>,
    /// Also follow the path from every IK branch of its first sample, tabulate each branch's
    /// smallest allowed errors along the path, and name the best. Default `false`.
    #[serde(default)]
    pub all_branches: bool,
    /// How the path is travelled in time (default: untimed).
    #[serde(default)]
    pub timing: Option<TimingConfig>,
}

/// The `timing:` of a trajectory: exactly one of `duration`, the tool point's `speed` and
/// `acceleration` limits, or the joints' `joint_speed` and `joint_acceleration` limits; and the
/// `profile` of every leg (rest to rest from waypoint to waypoint).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimingConfig {
    /// How long the whole trajectory takes (s), shared among its legs in proportion to their
    /// lengths.
    #[serde(default)]
    pub duration: Option<Quantity>,
    /// The tool point's largest speed (m/s, or e.g. `250 mm/s`).
    #[serde(default)]
    pub speed: Option<Quantity>,
    /// The tool point's largest acceleration (m/s^2).
    #[serde(default)]
    pub acceleration: Option<Quantity>,
    /// Every joint's largest rate: one value for all (rad/s, or e.g. `30 deg/s`) or one per joint
    /// (m/s for prismatic joints).
    #[serde(default)]
    pub joint_speed: Option<PerJoint>,
    /// Every joint's largest acceleration: one value for all or one per joint.
    #[serde(default)]
    pub joint_acceleration: Option<PerJoint>,
    /// `trapezoidal`, `cubic` or `quintic` (default).
    #[serde(default)]
    pub profile: Profile,
}

/// One value for every joint, or a list of one per joint.
#[derive(Debug, Clone, PartialEq)]
pub enum PerJoint {
    /// The same value for every joint.
    All(Quantity),
    /// One value per joint, base to tip.
    Each(Vec<Quantity>),
}

impl<'de> Deserialize<'de> for PerJoint {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> serde::de::Visitor<'de> for V {
            type Value = PerJoint;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str(
                    "one value for every joint (like \"30 deg/s\") or a list of one per joint",
                )
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<PerJoint, E> {
                serde::de::Visitor::visit_f64(QuantityVisitor, v).map(PerJoint::All)
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<PerJoint, E> {
                serde::de::Visitor::visit_i64(QuantityVisitor, v).map(PerJoint::All)
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<PerJoint, E> {
                serde::de::Visitor::visit_u64(QuantityVisitor, v).map(PerJoint::All)
            }
            fn visit_i128<E: serde::de::Error>(self, v: i128) -> Result<PerJoint, E> {
                serde::de::Visitor::visit_i128(QuantityVisitor, v).map(PerJoint::All)
            }
            fn visit_u128<E: serde::de::Error>(self, v: u128) -> Result<PerJoint, E> {
                serde::de::Visitor::visit_u128(QuantityVisitor, v).map(PerJoint::All)
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<PerJoint, E> {
                serde::de::Visitor::visit_str(QuantityVisitor, v).map(PerJoint::All)
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                mut seq: A,
            ) -> Result<PerJoint, A::Error> {
                let mut out = Vec::new();
                while let Some(q) = seq.next_element::<Quantity>()? {
                    out.push(q);
                }
                Ok(PerJoint::Each(out))
            }
        }
        d.deserialize_any(V)
    }
}

/// The `allocation:` section.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AllocationConfig {
    /// Per-joint weights `w_j > 0` of the weighted allocation `dq_j = w_j t` (for example the
    /// inverse of each joint's precision cost). Without them only equal errors and the optimum
    /// are compared.
    #[serde(default)]
    pub weights: Option<Vec<f64>>,
}

/// The `geometric_errors:` section.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeometricErrorsConfig {
    /// Parameter name to error, as in a parameter file ([`crate::config::params_file`]):
    /// `joint2.origin.z: 0.5 mm`, `joint1.q: { sigma: 0.01 deg }`.
    pub parameters: serde_yaml::Mapping,
    /// The probability of the statistical tolerances, all limited rows at once (default 0.9973).
    #[serde(default)]
    pub probability: Option<f64>,
    /// Monte Carlo samples to check the statistical tolerances at points (default 0: no check).
    #[serde(default)]
    pub samples: usize,
    /// The Monte Carlo seed (default 1).
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// Allowed errors of the tool's velocity along timed trajectories: any of `x`, `y`, `z` (m/s,
    /// or with units: `1 mm/s`) and `rx`, `ry`, `rz` (rad/s, `0.1 deg/s`). At every timed sample
    /// they give the allowed joint-rate errors (equal errors and equal effects,
    /// [`crate::errors::rate_inverse`]).
    #[serde(default)]
    pub allowed_velocity: Option<AllowedConfig>,
    /// Allowed errors of the tool's acceleration (m/s^2, rad/s^2): the allowed
    /// joint-acceleration errors likewise.
    #[serde(default)]
    pub allowed_acceleration: Option<AllowedConfig>,
}

/// The `monte_carlo:` section.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MonteCarloConfig {
    /// Number of samples (default 100 000).
    #[serde(default = "default_samples")]
    pub samples: usize,
    /// Seed of the random generator: the same seed gives the same numbers (default 1).
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// `uniform` in the joint-error box (default), `corners` (each joint at -dq or +dq), or
    /// `normal` with `sigma`.
    #[serde(default)]
    pub distribution: DistributionName,
    /// One standard deviation per joint for `normal` (rad or m, or with units).
    #[serde(default)]
    pub sigma: Option<Vec<Quantity>>,
}

fn default_samples() -> usize {
    100_000
}

fn default_seed() -> u64 {
    1
}

/// The name of a Monte Carlo distribution.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum DistributionName {
    /// Uniform in the box.
    #[default]
    Uniform,
    /// Each joint at one of the box's two ends.
    Corners,
    /// Normal with `sigma`.
    Normal,
}

/// A straight segment from `from` to `to`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LineConfig {
    /// Start point A.
    pub from: [Quantity; 3],
    /// End point B.
    pub to: [Quantity; 3],
}
