//! One configuration: the allowed joint errors by each method with their corner tables, the
//! certified tolerances, how far the tool point is from its target, and the dimension of the
//! family of solutions.

use crate::analysis::result::{MethodResult, Shortfall};
use crate::error::Result;
use crate::kinematics::ik::IkOptions;
use crate::kinematics::{fk, jacobian};
use crate::model::Chain;
use crate::tolerance::certify::{self, Certified, CertifyOptions};
use crate::tolerance::verify::{self, CornerTable};
use crate::tolerance::{self, Allowed, JointTolerance, Method, Tolerances};
use nalgebra::Vector3;

/// The [`Shortfall`] of joint values `q` from the position `target`: `None` when the tool point
/// is within the convergence threshold of inverse kinematics (1e-12 m) of it.
///
/// # Example
/// ```
/// use chainacc::{analysis::point::shortfall, fk, urdf};
/// let chain = urdf::load_chain("robots/rrr.urdf", &Default::default()).unwrap();
/// let q = [0.1, 0.2, 0.3];
/// let p = fk::tool_point(&chain, &q);
/// assert!(shortfall(&chain, &p, &q).is_none());
/// let s = shortfall(&chain, &(p + nalgebra::Vector3::new(0.0, 0.0, -5e-7)), &q).unwrap();
/// approx::assert_relative_eq!(s.distance_m, 5e-7, epsilon = 1e-12);
/// assert_eq!(s.direction, [0.0, 0.0, 1.0]);
/// ```
pub fn shortfall(chain: &Chain, target: &Vector3<f64>, q: &[f64]) -> Option<Shortfall> {
    let e = target - fk::tool_point(chain, q);
    let d = e.norm();
    // A NaN distance (a non-finite target) is no shortfall either.
    if d.is_nan() || d < IkOptions::default().tolerance {
        return None;
    }
    let big = e
        .iter()
        .fold(0.0f64, |b, v| if v.abs() > b.abs() { *v } else { b });
    let u = e / d * if big < 0.0 { -1.0 } else { 1.0 };
    // Exact signs of zero components read better than -0.
    let clean = |v: f64| if v == 0.0 { 0.0 } else { v };
    Some(Shortfall {
        distance_m: d,
        direction: [clean(u.x), clean(u.y), clean(u.z)],
    })
}

/// The dimension of the solution family at a configuration: joints minus the rank of the
/// Jacobian of the target's equations there (the tool-point Jacobian for a position target, the
/// space Jacobian for a pose); 0 when the solutions are isolated. At a singular configuration the
/// rank drops: take the smallest over the branches found.
///
/// # Example
/// ```
/// let spec = chainacc::urdf::ChainSpec { tip: Some("tool0".into()), ..Default::default() };
/// let chain = chainacc::urdf::load_chain("robots/ur5.urdf", &spec).unwrap();
/// let q = [0.3, -1.1, 1.7, -0.6, 1.2, 2.0];
/// assert_eq!(chainacc::analysis::family_dimension(&chain, &q, false), 3); // 6 joints, 3 equations
/// assert_eq!(chainacc::analysis::family_dimension(&chain, &q, true), 0);
/// ```
pub fn family_dimension(chain: &Chain, q: &[f64], pose: bool) -> usize {
    let n = chain.dof();
    let rank = if pose {
        let j = jacobian::space(chain, q);
        crate::kinematics::conditioning::rank(j.svd(false, false).singular_values.as_slice())
    } else {
        tolerance::conditioning(&jacobian::point(chain, q)).map_or(0, |k| k.rank)
    };
    n.saturating_sub(rank)
}

/// The joint errors of a set of tolerances, 0 for an unconstrained joint (held at its nominal).
pub(crate) fn dq_of(t: &[JointTolerance]) -> Vec<f64> {
    t.iter().map(|v| v.value().unwrap_or(0.0)).collect()
}

/// Allowed errors at `q` by `method`, with their corner tables and, if `certify`, the tolerances
/// that hold over the whole box.
///
/// # Errors
/// A method that cannot be posed ([`tolerance::joint_tolerances`]) or a chain too long for corner
/// tables.
pub fn method_result(
    chain: &Chain,
    q: &[f64],
    allowed: &Allowed,
    method: Method,
    scales: Option<&[f64]>,
    certify: bool,
) -> Result<MethodResult> {
    let jt = jacobian::tool(chain, q);
    let tolerances = tolerance::joint_tolerances(chain, &jt, allowed, method, scales)?;
    let corners = tolerances
        .axes
        .iter()
        .map(|ax| verify::corner_table(chain, q, &dq_of(&ax.joints), ax.axis, ax.allowed))
        .collect::<Result<Vec<CornerTable>>>()?;
    let rows: Vec<_> = allowed.iter().collect();
    let combined_corners = verify::corner_tables(chain, q, &dq_of(&tolerances.combined), &rows)?;
    let certified = if certify {
        certified(chain, q, &tolerances, allowed)
    } else {
        None
    };
    Ok(MethodResult {
        tolerances,
        corners,
        combined_corners,
        certified,
    })
}

/// Certifies the combined (all rows at once) allocation of `tolerances`; `None` when a joint is
/// unconstrained by every row (there is no finite allocation to scale).
pub fn certified(
    chain: &Chain,
    q: &[f64],
    tolerances: &Tolerances,
    allowed: &Allowed,
) -> Option<Certified> {
    let shape: Option<Vec<f64>> = tolerances.combined.iter().map(|t| t.value()).collect();
    match shape {
        Some(s) if s.iter().all(|v| *v > 0.0) => Some(certify::certify(
            chain,
            q,
            &s,
            allowed,
            &CertifyOptions::default(),
        )),
        _ => None,
    }
}
