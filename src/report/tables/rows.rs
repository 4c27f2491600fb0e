//! The rows of the report's tables, header first, as strings in display units: IK branches,
//! allowed joint errors, certified tolerances, allocations, Monte Carlo yields, every branch's
//! errors, corner tables and trajectory samples. Text and HTML lay out the same rows.

use super::{Ctx, excess_text, signs_text, sum_unit, table};
use crate::analysis::{BranchSummary, TrajectoryAnalysis};
use crate::kinematics::ik::IkSolution;
use crate::tolerance::certify::Certified;
use crate::tolerance::verify::CornerTable;
use crate::tolerance::{JointTolerance, Method, Tolerances};

/// One row per IK branch: joint values, limits flag, iterations, residual (m); `chosen` is starred.
pub(crate) fn branch_rows(c: &Ctx, sols: &[IkSolution], chosen: Option<usize>) -> Vec<Vec<String>> {
    let picks: Vec<usize> = (0..sols.len()).collect();
    picked_branch_rows(c, sols, &picks, chosen)
}

/// [`branch_rows`] of the branches `picks` only (indices into `sols`, which label the rows).
pub(crate) fn picked_branch_rows(
    c: &Ctx,
    sols: &[IkSolution],
    picks: &[usize],
    chosen: Option<usize>,
) -> Vec<Vec<String>> {
    let rows: Vec<(String, &IkSolution)> = picks
        .iter()
        .map(|&i| {
            let label = if chosen == Some(i) {
                format!("* {i}")
            } else {
                i.to_string()
            };
            (label, &sols[i])
        })
        .collect();
    labelled_branch_rows(c, &rows)
}

/// [`branch_rows`] with a label per row (a branch number, or `given` for a configuration given
/// with `--joints`).
pub(crate) fn labelled_branch_rows(c: &Ctx, sols: &[(String, &IkSolution)]) -> Vec<Vec<String>> {
    let mut h = vec!["branch".to_string()];
    h.extend((0..c.n()).map(|j| c.joint_label(j)));
    h.extend([
        "in limits".into(),
        "iterations".into(),
        "residual [m]".into(),
    ]);
    let mut rows = vec![h];
    for (label, s) in sols {
        let mut r = vec![label.clone()];
        r.extend(s.q.iter().enumerate().map(|(j, &v)| c.q(j, v)));
        r.push(if s.within_limits {
            "yes".into()
        } else {
            "NO".into()
        });
        r.push(s.iterations.to_string());
        r.push(crate::report::number::sci(s.residual, 1));
        rows.push(r);
    }
    rows
}

/// The rows of the allocation comparison.
pub(crate) fn allocation_rows(
    c: &Ctx,
    cmp: &crate::tolerance::allocation::Comparison,
    optimal_certified: Option<&crate::tolerance::certify::Certified>,
) -> Vec<Vec<String>> {
    let n = c.n();
    let mut h = vec!["allocation".to_string()];
    h.extend((0..n).map(|j| format!("d{}", c.joint_label(j))));
    h.push("box volume / equal errors".into());
    let mut rows = vec![h];
    for e in cmp.entries() {
        let mut r = vec![e.allocation.method.to_string()];
        r.extend(e.allocation.dq.iter().enumerate().map(|(j, v)| match v {
            Some(v) => c.tol(j, JointTolerance::Limited(*v)),
            None => "unconstrained".into(),
        }));
        r.push(crate::report::number::fixed(e.volume_ratio, 4));
        rows.push(r);
    }
    if let Some(cert) = optimal_certified {
        let s = cert.all.sampled;
        let mut r = vec!["optimal, whole box".to_string()];
        r.extend(
            cert.shape
                .iter()
                .enumerate()
                .map(|(j, w)| c.tol(j, JointTolerance::Limited(w * s))),
        );
        let ratio = cmp.optimal.volume_ratio * s.powi(cert.shape.len() as i32);
        r.push(crate::report::number::fixed(ratio, 4));
        rows.push(r);
    }
    rows
}

/// The rows of the Monte Carlo yield table.
pub(crate) fn yield_rows(c: &Ctx, yields: &[crate::analysis::YieldEntry]) -> Vec<Vec<String>> {
    let lu = c.lu();
    let Some(first) = yields.first() else {
        return Vec::new();
    };
    let mut h = vec!["joint tolerances".to_string()];
    h.extend(first.report.rows.iter().map(|r| r.name().to_string()));
    h.extend([
        "all axes".into(),
        format!("p99 |dp| [{lu}]"),
        format!("max |dp| [{lu}]"),
    ]);
    let mut rows = vec![h];
    for y in yields {
        let r = &y.report;
        let euclid = r.percentiles.iter().find(|p| p.measure == "euclidean");
        let mut row = vec![y.label.clone()];
        row.extend(r.within.iter().map(|&w| crate::report::number::fixed(w, 6)));
        row.extend([
            crate::report::number::fixed(r.within_all, 6),
            euclid.map_or(String::new(), |p| c.len(p.p99)),
            euclid.map_or(String::new(), |p| c.len(p.max)),
        ]);
        rows.push(row);
    }
    rows
}

/// One row per branch for method `mi`: joint values, limits, all-axes errors (and whole-box ones).
pub(crate) fn branch_table_rows(
    c: &Ctx,
    mi: usize,
    table_rows: &[BranchSummary],
    best: Option<usize>,
) -> Vec<Vec<String>> {
    let n = c.n();
    let mut h = vec!["branch".to_string()];
    h.extend((0..n).map(|j| c.joint_label(j)));
    h.push("in limits".into());
    h.extend((0..n).map(|j| format!("d{}", c.joint_label(j))));
    let certified = table_rows
        .iter()
        .any(|b| b.whole_box.get(mi).is_some_and(|w| w.is_some()));
    if certified {
        h.extend((0..n).map(|j| format!("whole-box d{}", c.joint_label(j))));
    }
    let mut rows = vec![h];
    for b in table_rows {
        let mut r = vec![if best == Some(b.branch) {
            format!("* {}", b.branch)
        } else {
            b.branch.to_string()
        }];
        r.extend(b.q.iter().enumerate().map(|(j, &v)| c.q(j, v)));
        r.push(if b.within_limits {
            "yes".into()
        } else {
            "NO".into()
        });
        match (&b.failed, b.combined.get(mi)) {
            (None, Some(comb)) => {
                r.extend(comb.iter().enumerate().map(|(j, &v)| c.tol(j, v)));
                if let Some(Some(w)) = b.whole_box.get(mi) {
                    r.extend(
                        w.iter()
                            .enumerate()
                            .map(|(j, &v)| c.tol(j, JointTolerance::Limited(v))),
                    );
                }
            }
            (Some(_), _) => r.push("not followed (see below)".into()),
            (None, None) => {}
        }
        rows.push(r);
    }
    rows
}

/// Why branches were not followed, and which is best.
pub(crate) fn branch_notes(
    methods: &[Method],
    table_rows: &[BranchSummary],
    best: Option<usize>,
) -> Vec<String> {
    let mut notes: Vec<String> = table_rows
        .iter()
        .filter_map(|b| {
            b.failed
                .as_ref()
                .map(|why| format!("branch {} not followed: {why}", b.branch))
        })
        .collect();
    if let Some(b) = best {
        notes.push(format!(
            "(* = branch {b}: the largest allowed box (product of the joint errors) by {})",
            methods.first().map_or("", |m| m.name())
        ));
    }
    for (mi, m) in methods.iter().enumerate() {
        let above = table_rows
            .iter()
            .any(|b| match (b.combined.get(mi), b.whole_box.get(mi)) {
                (Some(first), Some(Some(whole))) => first
                    .iter()
                    .zip(whole)
                    .any(|(f, w)| f.value().is_some_and(|f| *w > f * NOT_BINDING)),
                _ => false,
            });
        if above {
            notes.push(format!(
                "(whole-box values above the first-order ones, {}: the all-axes errors are not \
                 binding together, so the whole-box ones scale them up until an axis reaches its \
                 limit; they still hold over the whole box)",
                m.words()
            ));
        }
    }
    notes
}

pub(crate) fn tolerance_rows(c: &Ctx, t: &Tolerances, with_sum: bool) -> Vec<Vec<String>> {
    let n = c.n();
    // With orientation rows the sums have two units: each cell says its own.
    let mixed = t.axes.iter().any(|a| a.axis.is_angular());
    let mut h = vec!["axis".to_string()];
    if with_sum {
        h.push(if mixed {
            "sum |da/dq|".to_string()
        } else {
            format!("sum |da/dq| [{}]", sum_unit(c, false))
        });
    }
    h.extend((0..n).map(|j| c.joint_label(j)));
    let mut rows = vec![h];
    for ax in &t.axes {
        let mut r = vec![ax.axis.to_string()];
        if with_sum {
            r.push(if mixed {
                format!("{:.7} {}", ax.sum, sum_unit(c, ax.axis.is_angular()))
            } else {
                crate::report::number::fixed(ax.sum, 7)
            });
        }
        r.extend(ax.joints.iter().enumerate().map(|(j, &v)| c.tol(j, v)));
        rows.push(r);
    }
    let mut r = vec!["all".to_string()];
    if with_sum {
        r.push(String::new());
    }
    r.extend(t.combined.iter().enumerate().map(|(j, &v)| c.tol(j, v)));
    rows.push(r);
    rows
}

/// About eleven evenly spaced sample indices out of `n`, always with the first and the last.
pub(crate) fn sample_picks(n: usize) -> Vec<usize> {
    let step = n.saturating_sub(1).div_ceil(10).max(1);
    (0..n)
        .step_by(step)
        .chain(n.checked_sub(1))
        .collect::<std::collections::BTreeSet<_>>()
        .into_iter()
        .collect()
}

/// The corner table of one row at the joint values `q`, the corners `listed` only
/// ([`crate::analysis::result::listed_corners`]): the signs of the corner, the joint values
/// there, the row's value and whether it is inside the limits (`yes`, or `NO, by` the excess);
/// the header first.
pub(crate) fn corner_rows(
    c: &Ctx,
    t: &CornerTable,
    q: &[f64],
    listed: &[usize],
) -> Vec<Vec<String>> {
    let n = c.n();
    let mut h = vec!["signs".to_string()];
    h.extend((0..n).map(|j| c.joint_label(j)));
    h.push(format!("{} [{}]", t.axis, c.row_unit(t.axis)));
    h.push("inside".into());
    let mut rows = vec![h];
    for corner in listed.iter().map(|&i| &t.corners[i]) {
        let mut r = vec![signs_text(&corner.signs)];
        r.extend((0..n).map(|j| c.q(j, q[j] + f64::from(corner.signs[j]) * t.dq[j])));
        r.push(c.row_value(t.axis, corner.value));
        r.push(if corner.inside {
            "yes".into()
        } else {
            format!("NO, by {}", excess_text(t.axis, corner.excess))
        });
        rows.push(r);
    }
    rows
}

/// The path length, the joint values and the allowed errors for all axes at once of method `mi`
/// at the samples `picks` of a trajectory ([`sample_picks`]); the header first.
pub(crate) fn sample_rows(
    c: &Ctx,
    t: &TrajectoryAnalysis,
    mi: usize,
    picks: &[usize],
) -> Vec<Vec<String>> {
    let n = c.n();
    let mut h = vec![format!("s [{}]", c.lu())];
    h.extend((0..n).map(|j| c.joint_label(j)));
    h.extend((0..n).map(|j| format!("d{}", c.joint_label(j))));
    let mut rows = vec![h];
    for &k in picks {
        let s = &t.samples[k];
        let mut r = vec![c.len(s.s)];
        r.extend(s.q.iter().enumerate().map(|(j, &v)| c.q(j, v)));
        r.extend(
            s.tolerances[mi]
                .combined
                .iter()
                .enumerate()
                .map(|(j, &v)| c.tol(j, v)),
        );
        rows.push(r);
    }
    rows
}

/// The smallest and the largest allowed error of joint `j` along a trajectory (all axes at once,
/// method `mi`), each as `(value, s)`; `None` when the joint is unconstrained along the whole path.
pub(crate) fn tolerance_extremes(
    t: &TrajectoryAnalysis,
    mi: usize,
    j: usize,
) -> Option<((f64, f64), (f64, f64))> {
    let vals: Vec<(f64, f64)> = t
        .samples
        .iter()
        .filter_map(|s| s.tolerances[mi].combined[j].value().map(|v| (v, s.s)))
        .collect();
    let lo = vals.iter().min_by(|a, b| a.0.total_cmp(&b.0))?;
    let hi = vals.iter().max_by(|a, b| a.0.total_cmp(&b.0))?;
    Some((*lo, *hi))
}

/// The tolerances that hold over the whole box, beside the first-order ones, per axis.
pub(crate) fn certified_text(c: &Ctx, cert: &Certified) -> String {
    let mut out = format!(
        "  Tolerances that hold over the whole box: each row scales the all-axes allocation as far as \
         its criterion allows (first order; the worst error over the whole box, by bisection; the \
         proven second-order bound):\n{}",
        table(&certified_rows(c, cert), 2)
    );
    if let Some(note) = certified_scaled_note(cert) {
        out.push_str(&format!("  note: {note}\n"));
    }
    out
}

/// The all-axes allocation's first-order scale above which [`certified_scaled_note`] explains
/// why certified values exceed the all-axes row.
const NOT_BINDING: f64 = 1.0 + 1e-6;

/// Why certified values can exceed the all-axes errors they certify: the all-axes allocation (each
/// joint's smallest per-axis value, as equal effects gives it) is not binding, every axis still
/// holds at first order when it is scaled up; `None` when some axis binds (equal errors).
pub(crate) fn certified_scaled_note(cert: &Certified) -> Option<String> {
    let s = cert.all.first_order;
    (s.is_finite() && s > NOT_BINDING).then(|| {
        format!(
            "the all-axes errors (each joint's smallest per-axis value) are not binding together: \
             at first order every axis still holds with all of them scaled by {s:.3} (the 'all, \
             first order' row), so the whole-box and proven values, which scale the same \
             allocation, can be larger than the all-axes row of the first-order table: they are \
             that allocation scaled up, and still within every limit."
        )
    })
}

/// The rows of [`certified_text`]: per axis, first order, whole box and proven joint errors.
pub(crate) fn certified_rows(c: &Ctx, cert: &Certified) -> Vec<Vec<String>> {
    let mut h = vec!["axis".to_string(), "criterion".into()];
    h.extend((0..c.n()).map(|j| format!("d{}", c.joint_label(j))));
    let mut rows = vec![h];
    let names = cert.rows.iter().map(|r| r.name()).chain(["all"]);
    for (name, s) in names.zip(cert.axes.iter().chain([&cert.all])) {
        for (crit, scale) in [
            ("first order", s.first_order),
            ("whole box", s.sampled),
            ("proven", s.proven),
        ] {
            let mut row = vec![name.to_string(), crit.to_string()];
            row.extend(cert.shape.iter().enumerate().map(|(j, &w)| {
                if scale.is_finite() {
                    c.tol(j, JointTolerance::Limited(scale * w))
                } else {
                    "unconstrained".to_string()
                }
            }));
            rows.push(row);
        }
    }
    rows
}

/// The note under a corner table that lists only the worst corners of a long chain; `None` when
/// every corner is listed.
pub(crate) fn listed_note(t: &CornerTable, listed: &[usize], point: &str) -> Option<String> {
    (listed.len() < t.corners.len()).then(|| {
        format!(
            "only the {} corners farthest from nominal of the {} are listed ({} joints); \
             {point}_corners.csv holds every corner",
            listed.len(),
            t.corners.len(),
            t.dq.len()
        )
    })
}
