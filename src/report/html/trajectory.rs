//! The section of a trajectory in the HTML report: where it goes, its warnings and conditioning,
//! its two figures inline as SVG, for a timed trajectory its timing and motion figure, per method
//! a table of sampled joint values and allowed errors with the extremes along the path, and every
//! branch's allowed errors.

use super::branch_section;
use super::markup::{Cell, escape, inline_svg, num, table, txt};
use crate::analysis::{Analysis, TrajectoryAnalysis};
use crate::report::plot::TrajectoryFigures;
use crate::report::tables::{
    Ctx, path_conditioning_line, sample_picks, sample_rows, timing_line, tolerance_extremes,
};
use crate::tolerance::JointTolerance;
use std::fmt::Write as _;

pub(super) fn trajectory_section(
    a: &Analysis,
    c: &Ctx,
    t: &TrajectoryAnalysis,
    figures: Option<&TrajectoryFigures>,
    out: &mut String,
) {
    let first = &t.samples[0];
    let last = &t.samples[t.samples.len() - 1];
    let _ = writeln!(
        out,
        "<h2 id=\"trajectory-{name}\">Trajectory {name}</h2>\n<p>{} path, {} samples, {} {} long, \
         from {} to {} {}. Every sample is in <code>{name}.csv</code>; the \
         figures are also <code>{name}_joints.png</code> and <code>{name}_tolerances.png</code> \
         (and .svg).</p>",
        t.kind,
        t.samples_total,
        c.len(last.s),
        c.lu(),
        c.point(first.position),
        c.point(last.position),
        c.lu(),
        name = escape(&t.name)
    );
    if let Some(note) = crate::report::summary::reduced_note(t) {
        let _ = writeln!(out, "<p class=\"note\">{}</p>", escape(&note));
    }
    for w in &t.warnings {
        let _ = writeln!(out, "<p class=\"warning\">warning: {}</p>", escape(w));
    }
    if let Some(line) = path_conditioning_line(c, t) {
        let _ = writeln!(out, "<p class=\"note\">{}.</p>", escape(&line));
    }
    if let Some(f) = figures {
        inline_svg(&f.joints, out);
        inline_svg(&f.tolerances, out);
    }
    if let Some(line) = timing_line(c, t) {
        let _ = writeln!(
            out,
            "<h3>Timing and tool motion</h3>\n<p>{}. The joint rates and accelerations and the \
             tool's velocity and acceleration at every sample are the last columns of \
             <code>{name}.csv</code>; the figure is also <code>{name}_motion.png</code> (and .svg).</p>",
            escape(&line),
            name = escape(&t.name)
        );
    }
    if let Some(m) = figures.and_then(|f| f.motion.as_ref()) {
        inline_svg(m, out);
    }
    let picks = sample_picks(t.samples.len());
    for (mi, m) in a.methods.iter().enumerate() {
        let _ = writeln!(
            out,
            "<h3>Joint values and allowed errors for all axes at once, {}</h3>",
            escape(m.title())
        );
        // Every column is a number, the path length too.
        let rows = sample_rows(c, t, mi, &picks);
        let (h, body) = rows
            .split_first()
            .expect("sample_rows starts with the header");
        let body: Vec<(Option<&str>, Vec<Cell>)> = body
            .iter()
            .zip(&picks)
            .map(|(r, &k)| {
                let cells = r.iter().map(|s| num(s.clone())).collect();
                ((!t.samples[k].within_limits).then_some("outside"), cells)
            })
            .collect();
        table(out, h, &body);
        extremes(c, t, mi, out);
    }
    branch_section(
        c,
        &a.methods,
        "along the whole path (the smallest values)",
        &t.branch_table,
        t.best_branch,
        out,
    );
    crate::report::geometric::trajectory_html(a, c, t, out);
    if let Some(f) = crate::report::plot::motion_error_figure(a, t)
        && let Ok(r) = f.render()
    {
        out.push_str(
            "<h3>Velocity and acceleration errors along the path (eq. 57)</h3>\n<p>First-order \
             errors of the tool's velocity and acceleration with their worst-case (dotted) and \
             RSS (dashed) bands; the turning values (eq. 58) of every component are marked \
             (maximum: upward triangle, minimum: downward) and listed in the summary and the \
             trajectory's _turning.csv; every sample is in its _motion_errors.csv.</p>\n",
        );
        inline_svg(&r, out);
    }
}

/// The smallest and largest allowed error of each joint along the path (all axes at once).
fn extremes(c: &Ctx, t: &TrajectoryAnalysis, mi: usize, out: &mut String) {
    let mut h = vec!["joint".to_string()];
    h.extend(
        ["smallest", "at s", "largest", "at s"]
            .iter()
            .map(|s| s.to_string()),
    );
    let mut rows = Vec::new();
    for j in 0..c.n() {
        let r = match tolerance_extremes(t, mi, j) {
            Some((lo, hi)) => vec![
                txt(format!("d{}", c.joint_label(j))),
                num(c.tol(j, JointTolerance::Limited(lo.0))),
                num(format!("{} {}", c.len(lo.1), c.lu())),
                num(c.tol(j, JointTolerance::Limited(hi.0))),
                num(format!("{} {}", c.len(hi.1), c.lu())),
            ],
            None => vec![
                txt(format!("d{}", c.joint_label(j))),
                txt("unconstrained along the whole path"),
            ],
        };
        rows.push((None, r));
    }
    table(out, &h, &rows);
}
