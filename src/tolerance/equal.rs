//! The first-order rules: allowed joint errors from allowed errors of the tool.
//!
//! To first order, the error of a limited row `a` of the tool's pose error (x, y, z of the tool
//! point, or the rotation about x, y, z; [`crate::tolerance::Row`]) is bounded by
//! `|da| <= sum_j |d a / d q_j| |dq_j|` (the paper's eq. 5). The allowed `|da|` is shared among
//! the joints by the one rule of [`crate::tolerance::share`]: **equal errors** (the paper's eq. 7
//! and 16, `|dq| = |da| / sum_j |d a / d q_j|`, or `c_j t` with per-joint scale factors, needed
//! when revolute and prismatic joints mix) or **equal effects** (`|dq_j| = |da| / (n |d a / d
//! q_j|)`, `n` the number of joints, [`crate::tolerance::share::EffectsCount::All`]: a joint that
//! does not move the row is unconstrained by it and its share is left unused, so that the other
//! joints' values do not jump where one derivative passes through zero along a path).
//!
//! For all rows at once, each joint takes the smallest of its per-row values.
//!
//! **Singular configurations.** Every [`Tolerances`] carries the [`Conditioning`] of the tool-point
//! Jacobian (and of the angular rows when orientation is limited): its singular values, its
//! condition number, whether the configuration is near singular
//! ([`crate::kinematics::conditioning::NEAR_SINGULAR_CONDITION`]) and the directions the tool cannot
//! move in to first order. The allowed joint errors stay finite there (eq. 16 divides by sums of
//! `|d a / d q_j|`, which do not vanish when only a combination of the joints is lost): that is
//! the paper's rule and the numbers are not changed. But the inverse problem is ill-conditioned:
//! along the weakest direction the tool moves mainly at second order, which the first-order rule
//! does not see, so the reports say "near singular" beside the numbers.

use crate::error::{Error, Result};
use crate::kinematics::conditioning::{Conditioning, conditioning};
use crate::model::Chain;
use crate::tolerance::share::{EffectsCount, JointTolerance, Method, share_row, zero_threshold};
use crate::tolerance::spec::{Allowed, Row};
use nalgebra::Matrix6xX;

/// One value per joint, held inline up to 8 joints (no heap allocation for the chains that
/// [`crate::model::kernel`] specialises); read it as a slice.
pub type PerJoint<T> = smallvec::SmallVec<[T; 8]>;

/// The allowed joint errors for one limited row.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct AxisTolerance {
    /// The row: `x`, `y`, `z` (tool point) or `rx`, `ry`, `rz` (orientation).
    pub axis: Row,
    /// The allowed error of the row (m or rad).
    pub allowed: f64,
    /// `|d a / d q_j|` for each joint (m or rad per rad, or per m).
    pub sensitivity: PerJoint<f64>,
    /// `sum_j c_j |d a / d q_j|`, the denominator of eq. 16 (row unit per unit of joint error).
    pub sum: f64,
    /// The allowed error of each joint (rad or m).
    pub joints: PerJoint<JointTolerance>,
}

/// The allowed joint errors for each axis and for all axes at once.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Tolerances {
    /// The rule used.
    pub method: Method,
    /// One entry per limited row, in the order of [`Allowed::rows`].
    pub axes: Vec<AxisTolerance>,
    /// For each joint, the smallest allowed error over the rows.
    pub combined: PerJoint<JointTolerance>,
    /// How well conditioned the tool-point Jacobian is at the configuration (the same for every
    /// method).
    pub conditioning: Conditioning,
    /// With orientation rows: how well conditioned the angular rows of the tool Jacobian are (rad
    /// per rad).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub angular_conditioning: Option<Conditioning>,
}

/// Allowed joint errors at a configuration, from the 6 x n tool Jacobian `jt`.
///
/// # Arguments
/// * `jt`: the tool Jacobian at the configuration ([`crate::kinematics::jacobian::tool`]: rows x,
///   y, z of the tool point's velocity, then rx, ry, rz of the angular velocity, base axes).
/// * `allowed`: the limited rows and their allowed errors (m or rad).
/// * `scales`: per-joint factors `c_j` for equal errors (dimensionless for joints of one kind; a
///   length for prismatic joints when they mix with revolute ones). `None` means all 1.
///
/// # Errors
/// [`Error::Tolerance`] for equal errors on a chain that mixes revolute and prismatic joints without
/// scale factors, or for scale factors that are not positive and finite; [`Error::InvalidInput`]
/// for a Jacobian of the wrong width or with an entry that is not finite.
///
/// # Example
/// ```
/// use chainacc::{jacobian, tolerance::{self, Allowed, Row}, urdf};
/// let chain = urdf::load_chain("robots/rrr.urdf", &Default::default()).unwrap();
/// let q: Vec<f64> = [15.123148, 36.939668, -78.679049].iter().map(|d: &f64| d.to_radians()).collect();
/// let jt = jacobian::tool(&chain, &q);
/// let allowed = Allowed::new(0.0075, 0.0075, 0.0125).unwrap();
/// let t = tolerance::joint_tolerances(&chain, &jt, &allowed, tolerance::Method::EqualErrors, None).unwrap();
/// let x = t.axes[0].joints[0].value().unwrap().to_degrees();
/// approx::assert_relative_eq!(x, 0.2593679, epsilon = 1e-6);
/// // Also limit the rotation about z to 0.5 deg: joints 1 and 2 turn the tool about z.
/// let both = Allowed::from_rows([(Row::X, 0.0075), (Row::Rz, 0.5f64.to_radians())]).unwrap();
/// let t = tolerance::joint_tolerances(&chain, &jt, &both, tolerance::Method::EqualErrors, None).unwrap();
/// assert_eq!(t.axes[1].axis, Row::Rz);
/// approx::assert_relative_eq!(t.axes[1].sum, jt.row(5).abs().sum(), epsilon = 1e-15);
/// ```
pub fn joint_tolerances(
    chain: &Chain,
    jt: &Matrix6xX<f64>,
    allowed: &Allowed,
    method: Method,
    scales: Option<&[f64]>,
) -> Result<Tolerances> {
    let mut all = joint_tolerances_each(chain, jt, allowed, &[method], scales)?;
    Ok(all.remove(0))
}

/// [`joint_tolerances`] by each of `methods` (in that order), from one Jacobian: the
/// conditioning (one SVD, the same for every method) is computed once and shared.
///
/// # Errors
/// As [`joint_tolerances`], for the first method that fails.
///
/// # Example
/// ```
/// use chainacc::{jacobian, tolerance::{self, Allowed, Method}, urdf};
/// let chain = urdf::load_chain("robots/rrr.urdf", &Default::default()).unwrap();
/// let jt = jacobian::tool(&chain, &[0.26, 0.64, -1.37]);
/// let allowed = Allowed::new(0.0075, 0.0075, 0.0125).unwrap();
/// let methods = [Method::EqualErrors, Method::EqualEffects];
/// let both = tolerance::joint_tolerances_each(&chain, &jt, &allowed, &methods, None).unwrap();
/// for (t, m) in both.iter().zip(methods) {
///     assert_eq!(*t, tolerance::joint_tolerances(&chain, &jt, &allowed, m, None).unwrap());
/// }
/// ```
pub fn joint_tolerances_each(
    chain: &Chain,
    jt: &Matrix6xX<f64>,
    allowed: &Allowed,
    methods: &[Method],
    scales: Option<&[f64]>,
) -> Result<Vec<Tolerances>> {
    let n = chain.dof();
    if jt.ncols() != n {
        return Err(Error::InvalidInput(format!(
            "Jacobian has {} columns for a chain of {n} joints",
            jt.ncols()
        )));
    }
    if let Some(s) = scales {
        check_scales(chain, s)?;
    }
    // A coefficient counts as zero relative to the largest of its kind (m per rad: rows 0..3, rad
    // per rad: rows 3..6), and at rounding level whatever the largest.
    let largest_of = |first: usize| {
        let mut m = 0.0f64;
        for j in 0..n {
            for r in first..first + 3 {
                m = m.max(jt[(r, j)].abs());
            }
        }
        m
    };
    let zero = [zero_threshold(largest_of(0)), zero_threshold(largest_of(3))];
    let mut shared: Option<(Conditioning, Option<Conditioning>)> = None;
    let mut out = Vec::with_capacity(methods.len());
    for &method in methods {
        if scales.is_none() && method == Method::EqualErrors && chain.mixes_units() {
            return Err(mixed_units_error(chain));
        }
        let axes: Vec<AxisTolerance> = allowed
            .iter()
            .map(|(row, da)| {
                let sensitivity: PerJoint<f64> =
                    (0..n).map(|j| jt[(row.index(), j)].abs()).collect();
                row_tolerance(
                    row,
                    da,
                    sensitivity,
                    zero[usize::from(row.is_angular())],
                    scales,
                    method,
                )
            })
            .collect();
        let combined = (0..n)
            .map(|j| {
                axes.iter()
                    .map(|a| a.joints[j])
                    .fold(JointTolerance::Unconstrained, JointTolerance::min)
            })
            .collect();
        let (conditioning, angular_conditioning) = match &shared {
            Some(c) => c.clone(),
            None => {
                let c = (
                    conditioning(&jt.fixed_rows::<3>(0).into_owned())?,
                    if allowed.has_orientation() {
                        Some(conditioning(&jt.fixed_rows::<3>(3).into_owned())?)
                    } else {
                        None
                    },
                );
                shared.insert(c).clone()
            }
        };
        out.push(Tolerances {
            method,
            axes,
            combined,
            conditioning,
            angular_conditioning,
        });
    }
    Ok(out)
}

/// One row's allowed joint errors by `method`, from its absolute coefficients (`scales` `None`
/// for all 1).
fn row_tolerance(
    row: Row,
    da: f64,
    sensitivity: PerJoint<f64>,
    zero: f64,
    scales: Option<&[f64]>,
    method: Method,
) -> AxisTolerance {
    let mut joints: PerJoint<JointTolerance> =
        smallvec::smallvec![JointTolerance::Unconstrained; sensitivity.len()];
    let sum = share_row(
        method,
        EffectsCount::All,
        da,
        |j| sensitivity[j],
        |j| scales.map_or(1.0, |s| s[j]),
        zero,
        &mut joints,
    );
    AxisTolerance {
        axis: row,
        allowed: da,
        sensitivity,
        sum,
        joints,
    }
}

/// Checks per-joint scale factors: one per joint, each positive and finite.
///
/// # Errors
/// [`Error::Tolerance`] naming the count or the joint.
pub fn check_scales(chain: &Chain, s: &[f64]) -> Result<()> {
    let n = chain.dof();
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
            chain.joints()[i].name
        )));
    }
    Ok(())
}

/// The error of equal errors without scale factors on a chain that mixes revolute and prismatic
/// joints.
pub fn mixed_units_error(chain: &Chain) -> Error {
    Error::Tolerance(format!(
        "chain {} mixes revolute and prismatic joints: equal errors would add rad and m; \
         give one scale factor per joint ({} of them: `--scale c1,c2,...` on the command line, \
         `joint_scale: [c1, c2, ...]` in a config) or use equal effects (`--method equal-effects` \
         on the command line, `methods: [equal-effects]` in a config)",
        chain.type_string(),
        chain.dof()
    ))
}
