//! The default terminal output of `chainacc analyze`: what a person reads first, a screenful
//! (the bundled config in under 60 lines). Per point: the analysed branch, each method's allowed
//! joint errors for all axes at once with the corners outside the limits and the values
//! certified over the whole box; per trajectory: the smallest allowed errors along it and their
//! places, in a line per method. `--verbose` prints the full tables ([`super::summary`]: the
//! paper's Tables 1-3 with every corner), and `report.html` and `summary.json` hold everything.
//!
//! Numbers are those of the full summary, in the same display units and decimals; nothing is
//! computed here but the choice of what to show (the extremes of values the analysis holds).

use super::number::{fixed, fixed_no_minus_zero, sci};
use super::tables::{
    Ctx, certified_scaled_note, ctx, path_conditioning_line, point_notes, summary_head, table,
    timing_line, tolerance_extremes,
};
use crate::analysis::{Analysis, MethodResult, PointAnalysis, TrajectoryAnalysis};
use crate::tolerance::JointTolerance;
use crate::tolerance::verify::CornerTable;
use std::fmt::Write as _;

/// The short terminal summary of an analysis (the default of `chainacc analyze`; `--verbose`
/// prints [`super::summary`]).
///
/// # Example
/// ```
/// use chainacc::config::{LoadedConfig, Source};
/// let yaml = "robot: { urdf: ../robots/rrr.urdf }\n\
///             allowed: { x: 7.5 mm, y: 7.5 mm, z: 12.5 mm }\n\
///             points: [{ name: P0, position: [-0.25, 1.5, 1.5] }]\n";
/// let cfg = LoadedConfig::parse(yaml.into(), Source::File("configs/x.yaml".into())).unwrap();
/// let text = chainacc::report::brief_summary(&cfg.analyze().unwrap(), &cfg.name());
/// assert!(text.starts_with("chainacc analyze configs/x.yaml\nrobot 'rrr' (R-R-R)"));
/// assert!(text.contains("analysed branch ") && text.contains(" of 4: joint1 "));
/// assert!(text.contains("corners outside"));
/// ```
pub fn brief_summary(a: &Analysis, config_name: &str) -> String {
    let c = ctx(a);
    let mut out = String::new();
    summary_head(&c, a, config_name, &mut out);
    for p in &a.points {
        point_brief(&c, a, p, &mut out);
    }
    for t in &a.trajectories {
        trajectory_brief(&c, a, t, &mut out);
    }
    out
}

/// `first order`, `whole box` and `proven` rows of one method at a point: the allowed joint
/// errors for all axes at once, the corners outside with them, and the certified values.
fn method_rows(c: &Ctx, m: &MethodResult, rows: &mut Vec<Vec<String>>, notes: &mut Vec<String>) {
    let n = c.n();
    let title = m.tolerances.method.short_title();
    let mut first = vec![title.to_string(), "first order".into()];
    first.extend(
        m.tolerances
            .combined
            .iter()
            .enumerate()
            .map(|(j, &t)| c.tol(j, t)),
    );
    first.push(corners_outside(&m.combined_corners));
    rows.push(first);
    if let Some(cert) = &m.certified {
        for (criterion, scale) in [("whole box", cert.all.sampled), ("proven", cert.all.proven)] {
            let mut r = vec![String::new(), criterion.to_string()];
            r.extend((0..n).map(|j| {
                if scale.is_finite() {
                    c.tol(j, JointTolerance::Limited(scale * cert.shape[j]))
                } else {
                    "unconstrained".into()
                }
            }));
            rows.push(r);
        }
        if certified_scaled_note(cert).is_some() {
            notes.push(format!(
                "{title}: the first-order errors are not binding together; the certified ones \
                 scale them up by up to {} and still hold over the whole box",
                fixed(cert.all.first_order, 3)
            ));
        }
    }
}

/// The optimal allocation (the largest box of joint errors, first order) and its whole-box
/// scaling, with the box's volume against equal errors' in place of the corners.
fn optimal_rows(
    c: &Ctx,
    cmp: &crate::tolerance::allocation::Comparison,
    certified: Option<&crate::tolerance::certify::Certified>,
    rows: &mut Vec<Vec<String>>,
) {
    let n = c.n();
    let o = &cmp.optimal;
    let mut r = vec!["optimal allocation".to_string(), "first order".into()];
    r.extend(o.allocation.dq.iter().enumerate().map(|(j, v)| match v {
        Some(v) => c.tol(j, JointTolerance::Limited(*v)),
        None => "unconstrained".into(),
    }));
    r.push(format!("box {} x equal errors'", fixed(o.volume_ratio, 4)));
    rows.push(r);
    if let Some(cert) = certified {
        let s = cert.all.sampled;
        let mut r = vec![String::new(), "whole box".into()];
        r.extend((0..n).map(|j| c.tol(j, JointTolerance::Limited(cert.shape[j] * s))));
        rows.push(r);
    }
}

/// `1 of 24 (by up to 7.1e-6 m)`: the corner coordinates outside the limits with the all-axes
/// errors, and the largest excess of each kind (SI).
fn corners_outside(tables: &[CornerTable]) -> String {
    let outside: usize = tables.iter().map(|t| t.outside).sum();
    let total: usize = tables.iter().map(|t| t.corners.len()).sum();
    if outside == 0 {
        return format!("0 of {total}");
    }
    let largest = |angular: bool| {
        tables
            .iter()
            .filter(|t| t.axis.is_angular() == angular && t.outside > 0)
            .map(|t| t.max_excess())
            .reduce(f64::max)
    };
    let parts: Vec<String> = [(largest(false), "m"), (largest(true), "rad")]
        .into_iter()
        .filter_map(|(v, u)| v.map(|v| format!("{} {u}", sci(v, 1))))
        .collect();
    format!("{outside} of {total} (by up to {})", parts.join(", "))
}

fn point_brief(c: &Ctx, a: &Analysis, p: &PointAnalysis, out: &mut String) {
    let n = c.n();
    let _ = writeln!(
        out,
        "\n== Point {} at {} {} ==",
        p.name,
        c.point(p.position),
        c.lu()
    );
    let b = &p.branches[p.chosen];
    let q: Vec<String> = (0..n)
        .map(|j| format!("{} {}", c.names[j], c.q(j, b.q[j])))
        .collect();
    let units = if c.rot.iter().all(|&r| r) {
        format!(" {}", c.u.angle_label())
    } else {
        String::new()
    };
    let condition = p
        .results
        .first()
        .map(|m| {
            let k = &m.tolerances.conditioning;
            match k.condition_number {
                Some(v) => format!("; condition number {}", super::number::condition(v)),
                None => format!("; Jacobian rank {} of 3", k.rank),
            }
        })
        .unwrap_or_default();
    let _ = writeln!(
        out,
        "analysed branch {} of {}: {}{units}{}{condition}",
        p.chosen,
        p.branches.len(),
        q.join(", "),
        if b.within_limits {
            ""
        } else {
            " (outside the joint limits)"
        },
    );
    for note in point_notes(c, p) {
        let _ = writeln!(out, "  {note}");
    }
    if let Some(m) = p.results.first()
        && m.tolerances.conditioning.near_singular
    {
        let _ = writeln!(
            out,
            "  warning: NEAR SINGULAR (see --verbose or report.html for the directions)"
        );
    }
    let mut h = vec!["method".to_string(), "criterion".into()];
    h.extend((0..n).map(|j| format!("d{}", c.joint_label(j))));
    h.push("corners outside".into());
    let mut rows = vec![h];
    let mut notes = Vec::new();
    for m in &p.results {
        method_rows(c, m, &mut rows, &mut notes);
    }
    if let Some(cmp) = &p.allocation {
        optimal_rows(c, cmp, p.optimal_certified.as_ref(), &mut rows);
    }
    let _ = writeln!(
        out,
        "Allowed joint errors for all axes at once (first order; whole box and proven: certified \
         over the whole box):"
    );
    out.push_str(&table(&rows, 2));
    for note in notes {
        let _ = writeln!(out, "  ({note})");
    }
    if let Some(best) = p.best_branch
        && best != p.chosen
        && let Some(m) = a.methods.first()
    {
        let _ = writeln!(
            out,
            "  branch {best} allows the largest box of joint errors by {}; every branch in --verbose",
            m.short_title()
        );
    }
    if let Some(g) = &p.geometric {
        let u = super::geometric::units(c);
        let d = &g.direct;
        let _ = writeln!(
            out,
            "  geometric errors ({} parameters): tool |d| exact {} mm, worst case {} mm, 3 sigma {} mm",
            d.parameters.len(),
            u.len(d.exact.position().norm()),
            u.len(d.worst_case.position_norm),
            u.len(3.0 * d.sigma_norms[0]),
        );
    }
    if let Some(d) = &a.dynamics
        && let Some(t) = d.points.iter().find(|t| t.name == p.name)
    {
        let _ = writeln!(
            out,
            "  torques held still: {}",
            torque_text(&c.names, &d.torque_units, &t.torques)
        );
    }
}

/// `joint1 0.0000, joint2 76.7354, joint3 14.0088 N m; worst-case error up to 2.0042 N m`.
fn torque_text(
    names: &[String],
    units: &[&str],
    s: &crate::analysis::dynamic::StateTorques,
) -> String {
    let same_unit = units.windows(2).all(|w| w[0] == w[1]);
    let unit = |i: usize| {
        if same_unit && i + 1 < names.len() {
            String::new()
        } else {
            format!(" {}", units[i])
        }
    };
    let tau: Vec<String> = names
        .iter()
        .enumerate()
        .map(|(i, n)| format!("{n} {}{}", fixed_no_minus_zero(s.tau[i], 4), unit(i)))
        .collect();
    let mut text = tau.join(", ");
    if let Some(e) = &s.errors
        && let Some((i, w)) = e
            .worst_case
            .iter()
            .copied()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(&b.1))
    {
        let _ = write!(
            text,
            "; worst-case error up to {} {} ({})",
            fixed(w, 4),
            units[i],
            names[i]
        );
    }
    text
}

fn trajectory_brief(c: &Ctx, a: &Analysis, t: &TrajectoryAnalysis, out: &mut String) {
    let n = c.n();
    let first = &t.samples[0];
    let last = &t.samples[t.samples.len() - 1];
    let _ = writeln!(
        out,
        "\n== Trajectory {} ({}, {} samples, {} {} long, from {} to {} {}) ==",
        t.name,
        t.kind,
        t.samples_total,
        c.len(last.s),
        c.lu(),
        c.point(first.position),
        c.point(last.position),
        c.lu()
    );
    let mut h = vec!["smallest along the path".to_string()];
    h.extend((0..n).map(|j| format!("d{}", c.joint_label(j))));
    h.push(format!("at s [{}]", c.lu()));
    let mut rows = vec![h];
    for (mi, m) in a.methods.iter().enumerate() {
        let lows: Vec<Option<(f64, f64)>> = (0..n)
            .map(|j| tolerance_extremes(t, mi, j).map(|(lo, _)| lo))
            .collect();
        let mut r = vec![format!("{}, first order", m.short_title())];
        r.extend(lows.iter().enumerate().map(|(j, lo)| {
            lo.map_or("unconstrained".into(), |(v, _)| {
                c.tol(j, JointTolerance::Limited(v))
            })
        }));
        r.push(places(c, &lows));
        rows.push(r);
        let whole: Vec<Option<(f64, f64)>> = (0..n)
            .map(|j| {
                t.samples
                    .iter()
                    .filter_map(|s| {
                        let cert = s.certified.get(mi)?.as_ref()?;
                        let v = cert.all.sampled * cert.shape[j];
                        v.is_finite().then_some((v, s.s))
                    })
                    .min_by(|a, b| a.0.total_cmp(&b.0))
            })
            .collect();
        if whole.iter().any(Option::is_some) {
            let mut r = vec![format!("{}, whole box", m.short_title())];
            r.extend(whole.iter().enumerate().map(|(j, lo)| {
                lo.map_or("-".into(), |(v, _)| c.tol(j, JointTolerance::Limited(v)))
            }));
            r.push(places(c, &whole));
            rows.push(r);
        }
    }
    out.push_str(&table(&rows, 2));
    if let Some(line) = path_conditioning_line(c, t) {
        let line = line
            .replace(
                "Jacobian condition number along the path: largest ",
                "Jacobian condition number up to ",
            )
            .replace(
                "Jacobian condition number along the path: ",
                "Jacobian condition number ",
            );
        let _ = writeln!(out, "  {line}");
    }
    if let Some(line) = timing_line(c, t) {
        let _ = writeln!(
            out,
            "  timed: {}",
            line.strip_prefix(&format!("{}: ", t.name)).unwrap_or(&line)
        );
    }
    if let Some(d) = &a.dynamics
        && let Some(tt) = d.trajectories.iter().find(|x| x.name == t.name)
    {
        let largest = |suffix: &str| {
            c.names
                .iter()
                .enumerate()
                .filter_map(|(i, name)| {
                    let q = format!("{name}.{suffix}");
                    let x = tt.turning.iter().find(|x| x.name == q)?;
                    Some((i, x.max.value.abs().max(x.min.value.abs()), x.unit))
                })
                .max_by(|a, b| a.1.total_cmp(&b.1))
        };
        if let Some((i, v, unit)) = largest("tau") {
            let mut line = format!(
                "  torques: |tau| up to {} {unit} ({})",
                fixed(v, 4),
                c.names[i]
            );
            if let Some((i, v, unit)) = largest("dtau_worst") {
                let _ = write!(
                    line,
                    ", worst-case error up to {} {unit} ({})",
                    fixed(v, 4),
                    c.names[i]
                );
            }
            let _ = writeln!(out, "{line}");
        }
    }
    if t.reduced() {
        let _ = writeln!(
            out,
            "  (streamed: {} of the {} samples kept; {}.csv holds every one)",
            t.samples_kept, t.samples_total, t.name
        );
    }
    for w in &t.warnings {
        let _ = writeln!(out, "  warning: {w}");
    }
}

/// The places of the smallest values: one `s` when they all fall at the same sample, else one per
/// joint.
fn places(c: &Ctx, lows: &[Option<(f64, f64)>]) -> String {
    let s: Vec<String> = lows
        .iter()
        .map(|lo| lo.map_or("-".into(), |(_, s)| c.len(s)))
        .collect();
    if s.windows(2).all(|w| w[0] == w[1]) {
        s.first().cloned().unwrap_or_default()
    } else {
        s.join(", ")
    }
}
