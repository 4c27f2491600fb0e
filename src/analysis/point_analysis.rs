//! One analysed point: every IK branch at its target, the chosen branch's allowed errors and
//! corner tables by each method ([`super::point`]), and on request every branch's allowed errors,
//! the allocations, certified tolerances, yields and geometric errors there.

use crate::analysis::branches::{best, summarise_branch};
use crate::analysis::point::{dq_of, family_dimension, method_result, shortfall};
use crate::analysis::result::{MethodResult, PointAnalysis, YieldEntry};
use crate::analysis::settings::{PointSpec, Settings};
use crate::error::{Error, Result};
use crate::kinematics::ik::{self, Target};
use crate::kinematics::jacobian;
use crate::kinematics::trajectory::BranchChoice;
use crate::model::Chain;
use crate::tolerance::Allowed;
use crate::tolerance::allocation::{self, Comparison, Constraints};
use crate::tolerance::certify::{self, Certified, CertifyOptions};
use crate::tolerance::yield_mc::{self, YieldOptions};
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
