//! The terminal summary of `chainacc analyze`.

use super::{Ctx, branch_rows, ctx, method_title, signs_text, table};
use crate::analyze::{Analysis, MethodResult, PointAnalysis, TrajectoryAnalysis};
use crate::tolerance::{JointTolerance, Method, Tolerances};
use crate::verify::CornerTable;
use std::fmt::Write as _;

/// The readable terminal summary of an analysis.
pub fn summary(a: &Analysis, config_name: &str) -> String {
    let c = ctx(a);
    let mut out = String::new();
    let ch = &a.chain;
    let _ = writeln!(
        out,
        "chainacc analyze {config_name}\nrobot '{}' ({}), chain {} -> {}, tool point ({}, {}, {}) {} in {}",
        ch.robot,
        ch.types,
        ch.base_link,
        ch.tip_link,
        c.len(ch.tool_point[0]),
        c.len(ch.tool_point[1]),
        c.len(ch.tool_point[2]),
        c.lu(),
        ch.tip_link
    );
    let _ = writeln!(
        out,
        "allowed |dx| = {} {lu}, |dy| = {} {lu}, |dz| = {} {lu}",
        c.len(a.allowed.0[0]),
        c.len(a.allowed.0[1]),
        c.len(a.allowed.0[2]),
        lu = c.lu()
    );
    for p in &a.points {
        point_summary(&c, p, &mut out);
    }
    for t in &a.trajectories {
        trajectory_summary(&c, &a.methods, t, &mut out);
    }
    out
}

fn point_summary(c: &Ctx, p: &PointAnalysis, out: &mut String) {
    let _ = writeln!(
        out,
        "\n== Point {} at ({}, {}, {}) {} ==",
        p.name,
        c.len(p.position[0]),
        c.len(p.position[1]),
        c.len(p.position[2]),
        c.lu()
    );
    let _ = writeln!(
        out,
        "Inverse kinematics (Newton-Raphson, multi-start): {} branches",
        p.branches.len()
    );
    let rows = branch_rows(c, &p.branches, Some(p.chosen));
    out.push_str(&table(&rows, 2));
    let _ = writeln!(out, "  (* = the analysed branch)");
    let q = &p.branches[p.chosen].q;
    for m in &p.results {
        method_summary(c, m, q, out);
    }
}

fn sum_unit(c: &Ctx) -> String {
    let per = if c.rot.iter().all(|&r| r) {
        "rad"
    } else if c.rot.iter().all(|&r| !r) {
        "m"
    } else {
        "unit"
    };
    format!("m/{per}")
}

fn tolerance_rows(c: &Ctx, t: &Tolerances, with_sum: bool) -> Vec<Vec<String>> {
    let n = c.n();
    let mut h = vec!["axis".to_string()];
    if with_sum {
        h.push(format!("sum |da/dq| [{}]", sum_unit(c)));
    }
    h.extend((0..n).map(|j| c.joint_label(j)));
    let mut rows = vec![h];
    for ax in &t.axes {
        let mut r = vec![ax.axis.to_string()];
        if with_sum {
            r.push(format!("{:.7}", ax.sum));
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

fn method_summary(c: &Ctx, m: &MethodResult, q: &[f64], out: &mut String) {
    let _ = writeln!(
        out,
        "\nAllowed joint errors, {}:",
        method_title(m.tolerances.method)
    );
    out.push_str(&table(&tolerance_rows(c, &m.tolerances, true), 2));
    let _ = writeln!(
        out,
        "  (all = every axis at once: the smallest of x, y, z per joint)"
    );
    for t in &m.corners {
        corner_summary(c, t, q, out);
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
            format!(
                " (largest excess {:.3e} m)",
                m.combined_corners
                    .iter()
                    .map(|t| t.max_excess())
                    .fold(0.0, f64::max)
            )
        } else {
            String::new()
        }
    );
}

fn corner_summary(c: &Ctx, t: &CornerTable, q: &[f64], out: &mut String) {
    let n = c.n();
    let _ = writeln!(
        out,
        "\n  Corner check of {} (joint +/- its {} error): limits {} .. {} {}",
        t.axis,
        t.axis,
        c.len(t.lower),
        c.len(t.upper),
        c.lu()
    );
    let mut h = vec!["signs".to_string()];
    h.extend((0..n).map(|j| c.joint_label(j)));
    h.push(format!("{} [{}]", t.axis, c.lu()));
    h.push("inside".into());
    let mut rows = vec![h];
    for (k, corner) in t.corners.iter().enumerate() {
        let mut r = vec![signs_text(&corner.signs)];
        r.extend((0..n).map(|j| c.q(j, q[j] + f64::from(corner.signs[j]) * t.dq[j])));
        r.push(c.len(corner.value));
        r.push(if corner.inside {
            "yes".into()
        } else {
            format!("NO, by {:.1e} m", corner.excess)
        });
        if k == t.worst {
            r.push("<- worst".into());
        }
        rows.push(r);
    }
    out.push_str(&table(&rows, 4));
    let _ = writeln!(
        out,
        "    {} of {} corners outside; worst ({}) is {:.3e} m from nominal",
        t.outside,
        t.corners.len(),
        signs_text(&t.corners[t.worst].signs),
        (t.corners[t.worst].value - t.nominal).abs()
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
        t.samples.len(),
        c.len(last.s),
        c.lu()
    );
    let _ = writeln!(
        out,
        "from ({}, {}, {}) to ({}, {}, {}) {}",
        c.len(first.position[0]),
        c.len(first.position[1]),
        c.len(first.position[2]),
        c.len(last.position[0]),
        c.len(last.position[1]),
        c.len(last.position[2]),
        c.lu()
    );
    let step = (t.samples.len() - 1).div_ceil(10).max(1);
    let picks: Vec<usize> = (0..t.samples.len())
        .step_by(step)
        .chain(std::iter::once(t.samples.len() - 1))
        .collect::<std::collections::BTreeSet<_>>()
        .into_iter()
        .collect();
    for (mi, m) in methods.iter().enumerate() {
        let _ = writeln!(
            out,
            "Joint values and allowed errors for all axes at once, {}:",
            method_title(*m)
        );
        let mut h = vec![format!("s [{}]", c.lu())];
        h.extend((0..n).map(|j| c.joint_label(j)));
        h.extend((0..n).map(|j| format!("d{}", c.joint_label(j))));
        let mut rows = vec![h];
        for &k in &picks {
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
        out.push_str(&table(&rows, 2));
        for j in 0..n {
            let vals: Vec<(f64, f64)> = t
                .samples
                .iter()
                .filter_map(|s| s.tolerances[mi].combined[j].value().map(|v| (v, s.s)))
                .collect();
            if let (Some(lo), Some(hi)) = (
                vals.iter().min_by(|a, b| a.0.total_cmp(&b.0)),
                vals.iter().max_by(|a, b| a.0.total_cmp(&b.0)),
            ) {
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
    for w in &t.warnings {
        let _ = writeln!(out, "  warning: {w}");
    }
}
