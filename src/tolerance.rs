//! The inverse problem of error theory: from allowed errors of the tool point, allowed joint errors.
//!
//! To first order, the error of a tool coordinate `a` (x, y or z of the tool point, base frame) is
//! bounded by `|da| <= sum_j |d a / d q_j| |dq_j|` (the paper's eq. 5). Two ways to share the
//! allowed `|da|` among the joints:
//!
//! * **equal errors** (the paper's eq. 7 and 16): every joint gets the same error,
//!   `|dq| = |da| / sum_j |d a / d q_j|`. With per-joint scale factors `c_j`, joint `j` gets
//!   `c_j t` with `t = |da| / sum_j c_j |d a / d q_j|` (needed when revolute and prismatic joints
//!   mix, so that rad and m are not added).
//! * **equal effects**: every joint contributes the same share of the error,
//!   `|dq_j| = |da| / (n |d a / d q_j|)`, `n` the number of joints. A joint that does not move the
//!   coordinate is *unconstrained* by that axis ([`JointTolerance::Unconstrained`]), never an
//!   infinite number; its share is left unused, so that the other joints' values do not jump
//!   where one derivative passes through zero along a path.
//!
//! For all three axes at once, each joint takes the smallest of its per-axis values.

use crate::chain::Chain;
use crate::error::{Error, Result};
use nalgebra::Matrix3xX;

/// A derivative smaller than this (m per rad or m per m), relative to the largest one of the
/// chain's Jacobian, counts as zero: the joint does not move that coordinate.
pub const ZERO_SENSITIVITY: f64 = 1e-12;

/// How the allowed error of a coordinate is shared among the joints.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// The paper's rule (eq. 16): the same error for every joint.
    EqualErrors,
    /// The same first-order effect from every joint.
    EqualEffects,
}

impl Method {
    /// The name used on the command line and in the config: `equal-errors` or `equal-effects`.
    pub fn name(self) -> &'static str {
        match self {
            Method::EqualErrors => "equal-errors",
            Method::EqualEffects => "equal-effects",
        }
    }
}

/// The three base axes of the tool point.
pub const AXES: [&str; 3] = ["x", "y", "z"];

/// Allowed absolute errors of the tool point along the base x, y and z axes (m).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Allowed(pub [f64; 3]);

impl Allowed {
    /// Checks that every value is finite and positive.
    pub fn new(x: f64, y: f64, z: f64) -> Result<Self> {
        for (name, v) in AXES.iter().zip([x, y, z]) {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::InvalidInput(format!(
                    "allowed error along {name} must be a positive number of metres, got {v}"
                )));
            }
        }
        Ok(Self([x, y, z]))
    }
}

/// The allowed error of one joint for one axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum JointTolerance {
    /// Allowed |dq_j| (rad or m).
    Limited(f64),
    /// The joint does not move this coordinate (to first order): any error is allowed by it.
    Unconstrained,
}

impl JointTolerance {
    /// The value, or `None` when unconstrained.
    pub fn value(self) -> Option<f64> {
        match self {
            JointTolerance::Limited(v) => Some(v),
            JointTolerance::Unconstrained => None,
        }
    }

    /// The smaller of two tolerances; unconstrained is larger than any value.
    pub fn min(self, other: Self) -> Self {
        match (self, other) {
            (JointTolerance::Limited(a), JointTolerance::Limited(b)) => {
                JointTolerance::Limited(a.min(b))
            }
            (JointTolerance::Unconstrained, o) | (o, JointTolerance::Unconstrained) => o,
        }
    }
}

impl serde::Serialize for JointTolerance {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        self.value().serialize(s)
    }
}

/// The allowed joint errors for one tool coordinate.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct AxisTolerance {
    /// `"x"`, `"y"` or `"z"`.
    pub axis: &'static str,
    /// The allowed error of the coordinate (m).
    pub allowed: f64,
    /// `|d a / d q_j|` for each joint (m per rad, or m per m).
    pub sensitivity: Vec<f64>,
    /// `sum_j c_j |d a / d q_j|`, the denominator of eq. 16 (m per unit of joint error).
    pub sum: f64,
    /// The allowed error of each joint (rad or m).
    pub joints: Vec<JointTolerance>,
}

/// The allowed joint errors for each axis and for all axes at once.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Tolerances {
    /// The rule used.
    pub method: Method,
    /// One entry per axis x, y, z.
    pub axes: Vec<AxisTolerance>,
    /// For each joint, the smallest allowed error over the three axes.
    pub combined: Vec<JointTolerance>,
}

/// Allowed joint errors at a configuration, from the 3 x n tool-point Jacobian `jp`.
///
/// # Arguments
/// * `jp`: the tool-point Jacobian at the configuration ([`crate::jacobian::point`]).
/// * `allowed`: allowed errors of x, y, z (m).
/// * `scales`: per-joint factors `c_j` for equal errors (dimensionless for joints of one kind; a
///   length for prismatic joints when they mix with revolute ones). `None` means all 1.
///
/// # Errors
/// [`Error::Tolerance`] for equal errors on a chain that mixes revolute and prismatic joints without
/// scale factors, or for scale factors that are not positive and finite.
///
/// # Example
/// ```
/// use chainacc::{jacobian, tolerance, urdf};
/// let chain = urdf::load_chain("robots/rrr.urdf", &Default::default()).unwrap();
/// let q: Vec<f64> = [15.123148, 36.939668, -78.679049].iter().map(|d: &f64| d.to_radians()).collect();
/// let jp = jacobian::point(&chain, &q);
/// let allowed = tolerance::Allowed::new(0.0075, 0.0075, 0.0125).unwrap();
/// let t = tolerance::joint_tolerances(&chain, &jp, &allowed, tolerance::Method::EqualErrors, None).unwrap();
/// let x = t.axes[0].joints[0].value().unwrap().to_degrees();
/// approx::assert_relative_eq!(x, 0.2593679, epsilon = 1e-6);
/// ```
pub fn joint_tolerances(
    chain: &Chain,
    jp: &Matrix3xX<f64>,
    allowed: &Allowed,
    method: Method,
    scales: Option<&[f64]>,
) -> Result<Tolerances> {
    let n = chain.dof();
    if jp.ncols() != n {
        return Err(Error::InvalidInput(format!(
            "Jacobian has {} columns for a chain of {n} joints",
            jp.ncols()
        )));
    }
    let ones = vec![1.0; n];
    let scales = match scales {
        Some(s) => {
            if s.len() != n {
                return Err(Error::Tolerance(format!(
                    "joint_scale has {} values for {n} joints",
                    s.len()
                )));
            }
            if let Some((i, v)) = s
                .iter()
                .enumerate()
                .find(|(_, v)| !(v.is_finite() && **v > 0.0))
            {
                return Err(Error::Tolerance(format!(
                    "joint_scale for joint '{}' must be positive and finite, got {v}",
                    chain.joints[i].name
                )));
            }
            s
        }
        None => {
            if method == Method::EqualErrors && chain.mixes_units() {
                return Err(Error::Tolerance(format!(
                    "chain {} mixes revolute and prismatic joints: equal errors would add rad and m; \
                     give per-joint scale factors (`joint_scale:` in the config) or use the equal-effects method",
                    chain.type_string()
                )));
            }
            &ones
        }
    };
    let scale_of_jacobian = jp
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()))
        .max(f64::MIN_POSITIVE);
    let zero = ZERO_SENSITIVITY * scale_of_jacobian;
    let mut axes = Vec::with_capacity(3);
    for (a, name) in AXES.iter().enumerate() {
        let da = allowed.0[a];
        let sensitivity: Vec<f64> = (0..n).map(|j| jp[(a, j)].abs()).collect();
        let moves: Vec<bool> = sensitivity.iter().map(|&s| s > zero).collect();
        let sum: f64 = sensitivity.iter().zip(scales).map(|(s, c)| s * c).sum();
        let joints = match method {
            Method::EqualErrors => {
                if moves.iter().any(|&m| m) {
                    let t = da / sum;
                    scales
                        .iter()
                        .map(|c| JointTolerance::Limited(c * t))
                        .collect()
                } else {
                    vec![JointTolerance::Unconstrained; n]
                }
            }
            Method::EqualEffects => {
                let n = n as f64;
                sensitivity
                    .iter()
                    .zip(&moves)
                    .map(|(&s, &m)| {
                        if m {
                            JointTolerance::Limited(da / (n * s))
                        } else {
                            JointTolerance::Unconstrained
                        }
                    })
                    .collect()
            }
        };
        axes.push(AxisTolerance {
            axis: name,
            allowed: da,
            sensitivity,
            sum,
            joints,
        });
    }
    let combined = (0..n)
        .map(|j| {
            axes.iter()
                .map(|a| a.joints[j])
                .fold(JointTolerance::Unconstrained, JointTolerance::min)
        })
        .collect();
    Ok(Tolerances {
        method,
        axes,
        combined,
    })
}
