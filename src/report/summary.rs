//! The terminal summary of `chainacc analyze`.

use super::tables::{
    Ctx, allocation_rows, branch_notes, branch_rows, branch_table_rows, certified_scaled_note,
    certified_text, conditioning_line, conditioning_line_of, corner_rows, ctx, listed_note,
    path_conditioning_line, picked_branch_rows, point_notes, point_picks, row_names, sample_picks,
    sample_rows, signs_text, singular_warning, summary_head, table, timing_line,
    tolerance_extremes, tolerance_rows, yield_rows,
};
use crate::analysis::result::listed_corners;
use crate::analysis::{Analysis, BranchSummary, MethodResult, PointAnalysis, TrajectoryAnalysis};
use crate::tolerance::verify::CornerTable;
use crate::tolerance::{JointTolerance, Method};
use std::fmt::Write as _;

/// The readable terminal summary of an analysis.
///
/// # Example
/// A config with one point (cheap; the bundled config also follows three trajectories):
/// ```
/// use chainacc::config::{LoadedConfig, Source};
/// let yaml = "robot: { urdf: ../robots/rrr.urdf }\n\
///             allowed: { x: 7.5 mm, y: 7.5 mm, z: 12.5 mm }\n\
///             points: [{ name: P0, position: [-0.25, 1.5, 1.5] }]\n";
/// let cfg = LoadedConfig::parse(yaml.into(), Source::File("configs/x.yaml".into())).unwrap();
/// let text = chainacc::report::summary(&cfg.analyze().unwrap(), &cfg.name());
/// assert!(text.starts_with("chainacc analyze configs/x.yaml\nrobot 'rrr' (R-R-R)"));
/// assert!(text.contains("== Point P0 at (-0.250000, 1.500000, 1.500000) m =="));
/// assert!(text.contains("multi-start): 4 branches"));
/// ```
pub fn summary(a: &Analysis, config_name: &str) -> String {
    let c = ctx(a);
    let mut out = String::new();
    summary_head(&c, a, config_name, &mut out);
    for p in &a.points {
        point_summary(&c, &a.methods, p, &mut out);
    }
    for t in &a.trajectories {
        trajectory_summary(&c, &a.methods, t, &mut out);
    }
    // After everything else, so that an untimed report reads as before.
    let timed: Vec<String> = a
        .trajectories
        .iter()
        .filter_map(|t| timing_line(&c, t))
        .collect();
    if !timed.is_empty() {
        let _ = writeln!(
            out,
            "\n== Timed trajectories (tool point, base axes; largest values at the samples) =="
        );
        for line in timed {
            let _ = writeln!(out, "  {line}");
        }
    }
    // The dynamics section last (new in issue 12): earlier output reads as before.
    out += &super::torques::summary_text(a);
    out
}

/// The rows of every branch's allowed errors that are shown: those of `picks` (a family's
/// spread-out members), or all.
pub(crate) fn shown_branch_table(
    table: &[BranchSummary],
    picks: Option<&[usize]>,
) -> Vec<BranchSummary> {
    table
        .iter()
        .filter(|b| picks.is_none_or(|p| p.contains(&b.branch)))
        .cloned()
        .collect()
}

/// The most IK branches listed in the text summary (a redundant arm has continuous families).
const MAX_BRANCH_ROWS: usize = 12;

fn point_summary(c: &Ctx, methods: &[Method], p: &PointAnalysis, out: &mut String) {
    let _ = writeln!(
        out,
        "\n== Point {} at {} {} ==",
        p.name,
        c.point(p.position),
        c.lu()
    );
    let _ = writeln!(
        out,
        "Inverse kinematics (Newton-Raphson, multi-start): {} branches",
        p.branches.len()
    );
    let picks = point_picks(c, p);
    let mut rows = match &picks {
        Some(picks) => picked_branch_rows(c, &p.branches, picks, Some(p.chosen)),
        None => branch_rows(c, &p.branches, Some(p.chosen)),
    };
    let shown = rows.len() - 1;
    if shown > MAX_BRANCH_ROWS {
        // Keep the header, the first rows and the analysed branch.
        let chosen_row = rows[p.chosen + 1].clone();
        rows.truncate(MAX_BRANCH_ROWS);
        if p.chosen + 1 >= MAX_BRANCH_ROWS {
            rows.push(chosen_row);
        }
    }
    out.push_str(&table(&rows, 2));
    if shown > MAX_BRANCH_ROWS {
        let _ = writeln!(
            out,
            "  ... {} more in summary.json.",
            shown - (rows.len() - 1),
        );
    }
    for note in point_notes(c, p) {
        let _ = writeln!(out, "  {note}");
    }
    let _ = writeln!(out, "  (* = the analysed branch)");
    if let Some(m) = p.results.first() {
        let k = &m.tolerances.conditioning;
        let _ = writeln!(out, "{}", conditioning_line(c, k));
        for line in singular_warning(k) {
            let _ = writeln!(out, "  {line}");
        }
        if let Some(k) = &m.tolerances.angular_conditioning {
            let _ = writeln!(out, "{}", conditioning_line_of(c, k, true));
        }
    }
    let q = &p.branches[p.chosen].q;
    for m in &p.results {
        method_summary(c, m, q, &p.name, out);
    }
    let table_rows = shown_branch_table(&p.branch_table, picks.as_deref());
    branch_table_summary(c, methods, "at this point", &table_rows, p.best_branch, out);
    if let Some(cmp) = &p.allocation {
        allocation_summary(c, cmp, p.optimal_certified.as_ref(), out);
    }
    if !p.yields.is_empty() {
        yield_summary(c, &p.yields, out);
    }
    if let Some(g) = &p.geometric {
        super::geometric::point_text(c, g, out);
    }
}

/// Equal errors against the weighted and optimal allocations (first order, all axes at once).
fn allocation_summary(
    c: &Ctx,
    cmp: &crate::tolerance::allocation::Comparison,
    optimal_certified: Option<&crate::tolerance::certify::Certified>,
    out: &mut String,
) {
    let _ = writeln!(
        out,
        "\nAllocations for all axes at once (first order): the optimal one has the largest box of joint errors"
    );
    out.push_str(&table(&allocation_rows(c, cmp, optimal_certified), 2));
}

/// Monte Carlo yields: the fraction of samples inside the limits, per axis and for all at once.
fn yield_summary(c: &Ctx, yields: &[crate::analysis::YieldEntry], out: &mut String) {
    let first = &yields[0].report;
    let _ = writeln!(
        out,
        "\nMonte Carlo yield ({} {} samples of the joint errors, seed {}): fraction of tool points within the limits",
        first.samples, first.distribution, first.seed
    );
    out.push_str(&table(&yield_rows(c, yields), 2));
}

/// The allowed errors of every branch, and the one that allows the largest.
fn branch_table_summary(
    c: &Ctx,
    methods: &[Method],
    where_: &str,
    table_rows: &[BranchSummary],
    best: Option<usize>,
    out: &mut String,
) {
    if table_rows.is_empty() {
        return;
    }
    for (mi, m) in methods.iter().enumerate() {
        let _ = writeln!(
            out,
            "\nEvery branch {where_}, allowed errors for all axes at once, {}:",
            m.title()
        );
        out.push_str(&table(&branch_table_rows(c, mi, table_rows, best), 2));
    }
    for line in branch_notes(methods, table_rows, best) {
        let _ = writeln!(out, "  {line}");
    }
}

fn method_summary(c: &Ctx, m: &MethodResult, q: &[f64], point: &str, out: &mut String) {
    let _ = writeln!(
        out,
        "\nAllowed joint errors, {}:",
        m.tolerances.method.title()
    );
    out.push_str(&table(&tolerance_rows(c, &m.tolerances, true), 2));
    let rows: Vec<_> = m.tolerances.axes.iter().map(|a| a.axis).collect();
    let _ = writeln!(
        out,
        "  (all = every axis at once: the smallest of {} per joint)",
        row_names(&rows)
    );
    if let Some(cert) = &m.certified {
        out.push_str(&certified_text(c, cert));
    }
    for t in &m.corners {
        corner_summary(c, t, q, point, out);
    }
    let worst = m.combined_corners.iter().map(|t| t.outside).sum::<usize>();
    let _ = writeln!(
        out,
        "  With the 'all' errors: {} of {} corner coordinates outside the limits{}",
        worst,
        m.combined_corners
            .iter()
            .map(|t| t.corners.len())
            .sum::<usize>(),
        if worst > 0 {
            // The largest excess of each kind (m, rad).
            let largest = |angular: bool| {
                m.combined_corners
                    .iter()
                    .filter(|t| t.axis.is_angular() == angular && t.outside > 0)
                    .map(|t| t.max_excess())
                    .reduce(f64::max)
            };
            let parts: Vec<String> = [(largest(false), "m"), (largest(true), "rad")]
                .into_iter()
                .filter_map(|(v, u)| v.map(|v| format!("{v:.3e} {u}")))
                .collect();
            format!(" (largest excess {})", parts.join(", "))
        } else {
            String::new()
        }
    );
}

fn corner_summary(c: &Ctx, t: &CornerTable, q: &[f64], point: &str, out: &mut String) {
    let (row, unit) = (t.axis, c.row_unit(t.axis));
    let _ = writeln!(
        out,
        "\n  Corner check of {row} (joint +/- its {row} error): limits {} .. {} {unit}",
        c.row_value(row, t.lower),
        c.row_value(row, t.upper),
    );
    let listed = listed_corners(t);
    let mut rows = corner_rows(c, t, q, &listed);
    if let Some(k) = listed.iter().position(|&i| i == t.worst) {
        rows[k + 1].push("<- worst".into());
    }
    out.push_str(&table(&rows, 4));
    if let Some(note) = listed_note(t, &listed, point) {
        let _ = writeln!(out, "    ({note})");
    }
    let _ = writeln!(
        out,
        "    {} of {} corners outside; worst ({}) is {:.3e} {} from nominal",
        t.outside,
        t.corners.len(),
        signs_text(&t.corners[t.worst].signs),
        (t.corners[t.worst].value - t.nominal).abs(),
        row.unit()
    );
}

fn trajectory_summary(c: &Ctx, methods: &[Method], t: &TrajectoryAnalysis, out: &mut String) {
    let n = c.n();
    let first = &t.samples[0];
    let last = &t.samples[t.samples.len() - 1];
    let _ = writeln!(
        out,
        "\n== Trajectory {} ({}, {} samples, {} {} long) ==",
        t.name,
        t.kind,
        t.samples_total,
        c.len(last.s),
        c.lu()
    );
    if let Some(note) = reduced_note(t) {
        let _ = writeln!(out, "{note}");
    }
    let _ = writeln!(
        out,
        "from {} to {} {}",
        c.point(first.position),
        c.point(last.position),
        c.lu()
    );
    let picks = sample_picks(t.samples.len());
    for (mi, m) in methods.iter().enumerate() {
        let _ = writeln!(
            out,
            "Joint values and allowed errors for all axes at once (first order{}), {}:",
            if t.samples
                .iter()
                .any(|s| s.certified.get(mi).is_some_and(|c| c.is_some()))
            {
                "; and over the whole box"
            } else {
                ""
            },
            m.title()
        );
        let mut rows = sample_rows(c, t, mi, &picks);
        let certified = t
            .samples
            .iter()
            .all(|s| s.certified.get(mi).is_some_and(|c| c.is_some()));
        if certified {
            rows[0].extend((0..n).map(|j| format!("whole-box d{}", c.joint_label(j))));
        }
        for (r, &k) in rows[1..].iter_mut().zip(&picks) {
            if let Some(Some(cert)) = t.samples[k].certified.get(mi) {
                r.extend(
                    cert.shape
                        .iter()
                        .enumerate()
                        .map(|(j, &w)| c.tol(j, JointTolerance::Limited(cert.all.sampled * w))),
                );
            }
        }
        out.push_str(&table(&rows, 2));
        if certified
            && let Some(note) = picks.iter().find_map(|&k| {
                t.samples[k]
                    .certified
                    .get(mi)?
                    .as_ref()
                    .and_then(certified_scaled_note)
            })
        {
            let _ = writeln!(out, "  note (whole box): {note}");
        }
        for j in 0..n {
            if let Some((lo, hi)) = tolerance_extremes(t, mi, j) {
                let _ = writeln!(
                    out,
                    "  d{}: smallest {} at s = {}, largest {} at s = {}",
                    c.joint_label(j),
                    c.tol(j, JointTolerance::Limited(lo.0)),
                    c.len(lo.1),
                    c.tol(j, JointTolerance::Limited(hi.0)),
                    c.len(hi.1)
                );
            }
        }
    }
    branch_table_summary(
        c,
        methods,
        "along the whole path (smallest values)",
        &t.branch_table,
        t.best_branch,
        out,
    );
    if let Some(line) = path_conditioning_line(c, t) {
        let _ = writeln!(out, "{line}");
    }
    if let Some(line) = super::geometric::trajectory_line(c, t) {
        let _ = writeln!(out, "{line}");
    }
    out.push_str(&super::turning::turning_text(t));
    out.push_str(&super::turning::rates_text(c, t));
    for w in &t.warnings {
        let _ = writeln!(out, "  warning: {w}");
    }
}

/// For a streamed trajectory, that the summary, the JSON and the figures show some samples and
/// the CSV every one; `None` when every sample is kept.
pub(crate) fn reduced_note(t: &TrajectoryAnalysis) -> Option<String> {
    t.reduced().then(|| {
        format!(
            "note: the tables, summary.json and the figures show {} of the {} samples (evenly \
             spaced, plus those holding the smallest and largest value of every plotted quantity \
             in each of {} stretches of the path); {}.csv holds every sample",
            t.samples_kept,
            t.samples_total,
            crate::analysis::stream::FIGURE_BUCKETS,
            t.name
        )
    })
}
