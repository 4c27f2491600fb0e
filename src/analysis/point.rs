//! One configuration: the allowed joint errors by each method, their corner tables, certified
//! tolerances, allocations and yields; and one analysed point (every IK branch at a target).

use crate::analysis::branches::{best, summarise_branch};
use crate::analysis::result::{MethodResult, PointAnalysis, Shortfall, YieldEntry};
use crate::analysis::settings::{PointSpec, Settings};
use crate::error::{Error, Result};
use crate::kinematics::ik::{self, IkOptions, Target};
use crate::kinematics::trajectory::BranchChoice;
use crate::kinematics::{fk, jacobian};
use crate::model::Chain;
use crate::tolerance::allocation::{self, Comparison, Constraints};
use crate::tolerance::certify::{self, Certified, CertifyOptions};
use crate::tolerance::verify::{self, CornerTable};
use crate::tolerance::yield_mc::{self, YieldOptions};
use crate::tolerance::{self, Allowed, JointTolerance, Method, Tolerances};
use nalgebra::Vector3;
use rayon::prelude::*;

/// Every branch at the point's target, and the allowed errors and corner tables of the chosen one.
///
/// # Errors
/// IK that does not converge, a branch index beyond the branches found, or an allocation that
/// cannot be posed.
pub fn analyse_point(chain: &Chain, p: &PointSpec, settings: &Settings) -> Result<PointAnalysis> {
    let target = Target::Position(p.position);
    let mut branches = ik::solve_all(chain, &target, &settings.ik)?;
    let chosen = match &p.choice {
        BranchChoice::Index(i) => {
            if *i >= branches.len() {
                return Err(Error::InvalidInput(format!(
                    "branch {i} requested but only {} branches exist (0..{})",
                    branches.len(),
                    branches.len() - 1
                )));
            }
            *i
        }
        BranchChoice::Seed(seed) => {
            let sol = ik::solve(chain, &target, seed, &settings.ik)?;
            match branches
                .iter()
                .position(|b| ik::same_branch(chain, &b.q, &sol.q, settings.ik.distinct))
            {
                Some(i) => i,
                None => {
                    branches.push(sol);
                    branches.len() - 1
                }
            }
        }
    };
    let q = branches[chosen].q.clone();
    let scales = settings.scales.as_deref();
    let results = settings
        .methods
        .iter()
        .map(|&m| method_result(chain, &q, &settings.allowed, m, scales, settings.certify))
        .collect::<Result<Vec<_>>>()?;
    let branch_table = if p.all_branches {
        branches
            .iter()
            .enumerate()
            .map(|(i, b)| summarise_branch(chain, i, std::slice::from_ref(b), settings))
            .collect::<Result<Vec<_>>>()?
    } else {
        Vec::new()
    };
    let best_branch = best(&branch_table);
    let allocation = match &settings.allocation {
        Some(weights) => {
            let c = Constraints::from_tool_jacobian(&jacobian::tool(chain, &q), &settings.allowed)?;
            Some(allocation::compare(&c, weights.as_deref())?)
        }
        None => None,
    };
    let optimal_certified = match (&allocation, settings.certify) {
        (Some(cmp), true) => {
            let shape: Option<Vec<f64>> = cmp.optimal.allocation.dq.iter().copied().collect();
            shape.map(|s| {
                certify::certify(chain, &q, &s, &settings.allowed, &CertifyOptions::default())
            })
        }
        _ => None,
    };
    let yields = match &settings.monte_carlo {
        Some(opts) => point_yields(
            chain,
            &q,
            &results,
            allocation.as_ref(),
            optimal_certified.as_ref(),
            &settings.allowed,
            opts,
        ),
        None => Vec::new(),
    };
    let geometric = match &settings.geometric {
        Some(g) => {
            let opts = crate::analysis::geometric::GeometricOptions {
                allowed: Some(settings.allowed.clone()),
                probability: g.probability,
                samples: g.samples,
                seed: g.seed,
                measured: None,
            };
            Some(crate::analysis::geometric::geometric_at(
                &g.model, &g.set, &q, &opts,
            )?)
        }
        None => None,
    };
    Ok(PointAnalysis {
        name: p.name.clone(),
        position: [p.position.x, p.position.y, p.position.z],
        shortfall: shortfall(chain, &p.position, &q),
        family_dimension: branches
            .iter()
            .map(|b| family_dimension(chain, &b.q, false))
            .min()
            .unwrap_or(0),
        branches,
        chosen,
        results,
        branch_table,
        best_branch,
        allocation,
        optimal_certified,
        yields,
        geometric,
    })
}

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

/// The yield of every set of tolerances computed at a point. Joints that a set leaves
/// unconstrained are held at their nominal value.
fn point_yields(
    chain: &Chain,
    q: &[f64],
    results: &[MethodResult],
    allocation: Option<&Comparison>,
    optimal_certified: Option<&Certified>,
    allowed: &Allowed,
    opts: &YieldOptions,
) -> Vec<YieldEntry> {
    let mut sets: Vec<(String, Vec<f64>)> = Vec::new();
    for r in results {
        let name = r.tolerances.method.name();
        sets.push((
            format!("{name}, first order"),
            dq_of(&r.tolerances.combined),
        ));
        if let Some(c) = &r.certified {
            sets.push((format!("{name}, whole box"), c.shape_at(c.all.sampled)));
            sets.push((format!("{name}, proven"), c.shape_at(c.all.proven)));
        }
    }
    if let Some(cmp) = allocation {
        for e in cmp.entries().into_iter().skip(1) {
            let dq = e.allocation.dq.iter().map(|v| v.unwrap_or(0.0)).collect();
            sets.push((format!("{} allocation", e.allocation.method), dq));
        }
    }
    if let Some(c) = optimal_certified {
        sets.push((
            "optimal allocation, whole box".into(),
            c.shape_at(c.all.sampled),
        ));
    }
    sets.into_par_iter()
        .map(|(label, dq)| {
            let report = yield_mc::yield_estimate(chain, q, &dq, allowed, opts);
            YieldEntry { label, dq, report }
        })
        .collect()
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
