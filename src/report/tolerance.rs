//! The text and JSON of `tolerance`: the allowed joint errors of a configuration given with
//! `--joints`, or of the branches at a target, numbered as `ik --all` numbers them, with the
//! branch that allows the largest box, the family a redundant arm's solutions form, and the
//! distance to a target the chain only approaches. Re-exported by [`super::commands`].

use super::tables::{
    Ctx, FAMILY_ROWS, certified_text, conditioning_line, conditioning_line_of, family_note,
    labelled_branch_rows, shortfall_text, singular_warning, spread, table,
};
use crate::analysis::branches::TargetBranches;
use crate::analysis::{MethodResult, shortfall};
use crate::kinematics::fk;
use crate::kinematics::ik::{IkSolution, Target};
use crate::model::Chain;
use crate::tolerance::certify::Certified;
use crate::tolerance::verify::CornerTable;
use crate::tolerance::{Allowed, Method};
use crate::units::DisplayUnits;
use serde_json::{Value, json};
use std::fmt::Write as _;

fn joint_names(chain: &Chain) -> Vec<&str> {
    chain.joints().iter().map(|j| j.name.as_str()).collect()
}

fn joint_units(chain: &Chain) -> Vec<&'static str> {
    chain.joints().iter().map(|j| j.kind.si_unit()).collect()
}

/// Where the configurations of `tolerance` come from.
#[derive(Debug, Clone, Copy)]
pub enum Configurations<'a> {
    /// One configuration given with `--joints`.
    Given(&'a IkSolution),
    /// From inverse kinematics at a position target: the seed's branch, or every branch.
    Target {
        /// Every branch at the target, and which are analysed.
        branches: &'a TargetBranches,
        /// Every branch is analysed (`--all`).
        every: bool,
        /// A seed was given (else IK started from the zero configuration).
        seeded: bool,
    },
}

impl Configurations<'_> {
    /// The configurations analysed, each with its label: its branch number in the sorted list of
    /// every branch, or `None` when given.
    pub fn list(&self) -> Vec<(Option<usize>, &IkSolution)> {
        match self {
            Configurations::Given(c) => vec![(None, *c)],
            Configurations::Target { branches, .. } => branches
                .chosen
                .iter()
                .map(|&i| (Some(i), &branches.all[i]))
                .collect(),
        }
    }
}

/// The branch (its label) whose all-axes joint errors make the largest box (their product);
/// `None` when a joint is unconstrained everywhere or there is one configuration.
fn largest_box(labels: &[Option<usize>], results: &[MethodResult]) -> Option<usize> {
    if results.len() < 2 {
        return None;
    }
    labels
        .iter()
        .zip(results)
        .filter_map(|(l, r)| {
            let v: Option<f64> = r
                .tolerances
                .combined
                .iter()
                .map(|t| t.value().map(f64::ln))
                .sum();
            Some(((*l)?, v?))
        })
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(l, _)| l)
}

/// The lines before the configurations: how they were found, how many branches there are, and
/// which allows the largest box; the labels of the configurations to print in full.
fn target_lines(
    c: &Ctx,
    configs: &Configurations,
    labels: &[Option<usize>],
    best: Option<usize>,
    out: &mut String,
) -> Vec<Option<usize>> {
    let Configurations::Target {
        branches,
        every,
        seeded,
    } = configs
    else {
        return labels.to_vec();
    };
    let found = branches.all.len();
    let family = branches.family_dimension > 0;
    if *every {
        let _ = writeln!(
            out,
            "{found} {} at the target, each analysed (numbered as `ik --all` lists them)",
            if family { "solutions" } else { "branches" }
        );
    } else {
        let i = labels.first().copied().flatten().unwrap_or(0);
        let from = if *seeded {
            "--seed"
        } else {
            "the zero configuration"
        };
        let others = branches.others();
        let _ = writeln!(
            out,
            "branch {i} of the {found} {} at the target (numbered as `ik --all` lists them), \
             reached from {from}{}",
            if family { "solutions" } else { "branches" },
            if others > 0 {
                format!(
                    "; {others} other{}: `--all` analyses every one, `--seed` picks another",
                    if others == 1 { "" } else { "s" }
                )
            } else {
                String::new()
            }
        );
    }
    let picks: Vec<usize> = if *every && family {
        let qs: Vec<&[f64]> = branches.all.iter().map(|b| b.q.as_slice()).collect();
        let keep: Vec<usize> = best.into_iter().collect();
        spread(&c.rot, &qs, &keep, FAMILY_ROWS)
    } else {
        labels.iter().flatten().copied().collect()
    };
    if family {
        let advice = "To analyse one configuration, give it with --joints (`chainacc ik ... --rpy` \
                      finds the configurations with a given tool orientation too).";
        let shown = if *every { picks.len() } else { 1 };
        let _ = writeln!(
            out,
            "{}",
            family_note(c.n(), 3, branches.family_dimension, found, shown, advice)
        );
    }
    if let Some(b) = best {
        let _ = writeln!(
            out,
            "(* = branch {b}: the largest box of all-axes joint errors, their product; --seed \
             near it, or --joints, analyses it alone)"
        );
    }
    if branches.all.iter().all(|b| !b.within_limits) {
        let _ = writeln!(out, "{}", NONE_IN_LIMITS);
    }
    picks.into_iter().map(Some).collect()
}

/// The warning when no converged solution is inside the joint limits.
pub(super) const NONE_IN_LIMITS: &str = "warning: no solution inside the joint limits was found (neither from \
                              the seed nor from any start of the multi-start): every solution \
                              shown is outside them";

/// The allowed joint errors of each configuration as text, with the corner check's counts and the
/// Jacobian's conditioning (a NEAR SINGULAR warning where it applies). At a target the
/// configurations are numbered as `ik --all` lists the branches, the branch with the largest box
/// is named, and of a continuous family only a few spread-out members are printed.
pub fn tolerance_text(
    chain: &Chain,
    u: &DisplayUnits,
    allowed: &Allowed,
    method: Method,
    configs: &Configurations,
    results: &[MethodResult],
) -> String {
    let c = Ctx::of_chain(chain, *u);
    // Lengths as given (m); angles in the display unit.
    let limits: Vec<String> = allowed
        .iter()
        .map(|(r, v)| {
            if r.is_angular() {
                format!("|d{r}| = {} {}", c.row_value(r, v), c.row_unit(r))
            } else {
                format!("|d{r}| = {v} m")
            }
        })
        .collect();
    let mut out = format!("allowed {}; method {}\n", limits.join(", "), method.name());
    let list = configs.list();
    let labels: Vec<Option<usize>> = list.iter().map(|(l, _)| *l).collect();
    let best = match configs {
        Configurations::Target { every: true, .. } => largest_box(&labels, results),
        _ => None,
    };
    let shown = target_lines(&c, configs, &labels, best, &mut out);
    let target = match configs {
        Configurations::Target { branches, .. } => match branches.target {
            Target::Position(p) => Some(p),
            Target::Pose(t) => Some(t.translation.vector),
        },
        Configurations::Given(_) => None,
    };
    for ((label, cfg), r) in list.iter().zip(results) {
        if shown.contains(label) {
            configuration_text(&c, *label, best, cfg, r, &mut out);
            if let Some(s) = target.and_then(|p| shortfall(chain, &p, &cfg.q)) {
                let _ = writeln!(out, "  note: {}", shortfall_text(&s));
            }
        }
    }
    out
}

/// One configuration of [`tolerance_text`].
fn configuration_text(
    c: &Ctx,
    label: Option<usize>,
    best: Option<usize>,
    cfg: &IkSolution,
    r: &MethodResult,
    out: &mut String,
) {
    let count = |ts: &[CornerTable]| {
        format!(
            "{} of {}",
            ts.iter().map(|t| t.outside).sum::<usize>(),
            ts.iter().map(|t| t.corners.len()).sum::<usize>()
        )
    };
    let flag = if cfg.within_limits {
        ""
    } else {
        " (outside joint limits)"
    };
    let (head, row) = match label {
        Some(i) if best == Some(i) => (format!("branch {i}"), format!("* {i}")),
        Some(i) => (format!("branch {i}"), i.to_string()),
        None => (
            "configuration given with --joints".to_string(),
            "given".to_string(),
        ),
    };
    let _ = writeln!(out, "\n{head}{flag}:");
    out.push_str(&table(&labelled_branch_rows(c, &[(row, cfg)]), 2));
    let mut h = vec!["axis".to_string(), "sum |da/dq|".into()];
    h.extend((0..c.n()).map(|j| format!("d{}", c.joint_label(j))));
    h.push("corners outside".into());
    let mut rows = vec![h];
    for (ax, ct) in r.tolerances.axes.iter().zip(&r.corners) {
        let mut row = vec![ax.axis.to_string(), crate::report::number::fixed(ax.sum, 7)];
        row.extend(ax.joints.iter().enumerate().map(|(j, t)| c.tol(j, *t)));
        row.push(count(std::slice::from_ref(ct)));
        rows.push(row);
    }
    let mut row = vec!["all".to_string(), String::new()];
    row.extend(
        r.tolerances
            .combined
            .iter()
            .enumerate()
            .map(|(j, t)| c.tol(j, *t)),
    );
    row.push(count(&r.combined_corners));
    rows.push(row);
    out.push_str(&table(&rows, 2));
    let k = &r.tolerances.conditioning;
    let _ = writeln!(out, "  {}", conditioning_line(c, k));
    for line in singular_warning(k) {
        let _ = writeln!(out, "  {line}");
    }
    if let Some(k) = &r.tolerances.angular_conditioning {
        let _ = writeln!(out, "  {}", conditioning_line_of(c, k, true));
    }
    if let Some(cert) = &r.certified {
        out.push_str(&certified_text(c, cert));
    }
}

/// The allowed joint errors of each configuration in JSON (SI; null = unconstrained), each with
/// its branch number at a target, and how many branches there are.
pub fn tolerance_json(
    chain: &Chain,
    method: Method,
    configs: &Configurations,
    results: &[MethodResult],
) -> Value {
    let list = configs.list();
    let labels: Vec<Option<usize>> = list.iter().map(|(l, _)| *l).collect();
    let sols: Vec<Value> = list
        .iter()
        .zip(results)
        .map(|((label, c), r)| {
            let p = fk::tool_point(chain, &c.q);
            let mut v = json!({
                "q": c.q, "within_limits": c.within_limits, "position_m": [p.x, p.y, p.z],
                "per_axis": r.tolerances.axes.iter().map(|a| json!({
                    "axis": a.axis, "unit": a.axis.unit(), "allowed_m": a.allowed, "sum_abs_derivatives": a.sum,
                    "joint_errors": a.joints,
                })).collect::<Vec<_>>(),
                "all_axes": r.tolerances.combined,
                "conditioning": r.tolerances.conditioning,
                "corners_outside": r.corners.iter().map(|t| t.outside).collect::<Vec<_>>(),
                "corner_max_excess_m": r.corners.iter().map(CornerTable::max_excess).collect::<Vec<_>>(),
                "certified": r.certified.as_ref().map(certified_json),
                "branch": label,
            });
            if let Configurations::Target { branches, .. } = configs {
                let p = match branches.target {
                    Target::Position(p) => p,
                    Target::Pose(t) => t.translation.vector,
                };
                v["shortfall"] = json!(shortfall(chain, &p, &c.q));
            }
            if let Some(k) = &r.tolerances.angular_conditioning {
                v["angular_conditioning"] = json!(k);
            }
            v
        })
        .collect();
    let mut v = json!({
        "method": method.name(),
        "joint_names": joint_names(chain),
        "joint_units": joint_units(chain),
        "units": "joint values and joint errors in joint_units (rad or m); lengths in m; null = unconstrained; \
                  conditioning: singular values of the tool-point Jacobian in m per joint unit, condition_number null when the rank is below 3",
        "solutions": sols,
    });
    if let Configurations::Target {
        branches, every, ..
    } = configs
    {
        v["branches_found"] = json!(branches.all.len());
        v["family_dimension"] = json!(branches.family_dimension);
        v["solution_within_limits"] = json!(branches.all.iter().any(|b| b.within_limits));
        if *every {
            v["largest_box_branch"] = json!(largest_box(&labels, results));
        }
    }
    v
}

/// Certified joint tolerances in JSON: per axis and for all axes, the first-order, whole-box and
/// proven joint errors (rad or m; null = unconstrained).
pub fn certified_json(cert: &Certified) -> Value {
    let joints = |s: f64| -> Vec<Option<f64>> {
        cert.shape
            .iter()
            .map(|w| s.is_finite().then_some(s * w))
            .collect()
    };
    let entry = |s: &crate::tolerance::certify::Scales| json!({"first_order": joints(s.first_order), "whole_box": joints(s.sampled), "proven": joints(s.proven)});
    let mut v = serde_json::Map::new();
    for (r, s) in cert.rows.iter().zip(&cert.axes) {
        v.insert(r.name().to_string(), entry(s));
    }
    v.insert("all".into(), entry(&cert.all));
    Value::Object(v)
}
