//! The `geometric_errors:` part of the `analyze` report: tables at every point (text and HTML),
//! the pose-error bound along every trajectory (a line of the summary, a CSV and a figure).
//!
//! Errors are shown in mm and in mrad (deg when the display angle is deg); the CSV is SI.

use super::errors::{ErrorUnits, inverse_text, parameter_rows, pose_rows, share_rows};
use super::plot::{Dash, Figure, Panel, Series, WIDTH, joint_color, turning_markers};
use super::tables::{Ctx, table};
use crate::analysis::geometric::GeometricResult;
use crate::analysis::{Analysis, PointAnalysis, Sample, TrajectoryAnalysis};
use crate::error::{Error, Result};
use crate::errors::direct::Share;
use crate::units::AngleUnit;
use std::fmt::Write as _;

/// The height of a trajectory's pose-error figure (px; the width is [`WIDTH`]).
pub const POSE_ERROR_HEIGHT: u32 = 2 * super::plot::JOINTS_HEIGHT + 250;

/// The colour of the worst-case magnitudes of the pose-error figure (and of their turning
/// values); the other magnitudes are [`MAGNITUDE_GREY`].
const MAGNITUDE_COLOR: [u8; 3] = [0, 0, 0];

/// The colour of the 3-sigma and exact magnitudes of the pose-error figure.
const MAGNITUDE_GREY: [u8; 3] = [110, 110, 110];

/// The height of a point's Pareto figure (px).
pub const CONTRIBUTIONS_HEIGHT: u32 = super::plot::JOINTS_HEIGHT + 350;

/// The error units of a display context.
pub(crate) fn units(c: &Ctx) -> ErrorUnits {
    ErrorUnits {
        deg: c.u.angle == AngleUnit::Deg,
    }
}

/// The largest shares, as `name 45.1 %, name 30.2 %, ...`.
fn top_shares(shares: &[Share], k: usize) -> String {
    shares
        .iter()
        .take(k)
        .filter(|s| s.share > 0.0)
        .map(|s| format!("{} {} %", s.parameter, super::number::percent(s.share, 1)))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The text of a point's geometric errors.
pub(crate) fn point_text(c: &Ctx, g: &GeometricResult, out: &mut String) {
    let u = units(c);
    let d = &g.direct;
    let _ = writeln!(
        out,
        "\nGeometric errors at the analysed branch ({} parameters, geometric_errors):",
        d.parameters.len()
    );
    out.push_str(&table(&parameter_rows(u, d), 2));
    out.push_str(&table(&pose_rows(u, d), 2));
    for (what, s) in [
        ("|d|^2", &d.contributions.position),
        ("|delta|^2", &d.contributions.orientation),
    ] {
        let top = top_shares(s, 4);
        if !top.is_empty() {
            let _ = writeln!(out, "  largest shares of {what}: {top}");
        }
    }
    out.push_str(&inverse_text(u, g));
}

/// The largest values of the pose-error figures along a trajectory, as one line; `None` without
/// geometric errors.
pub(crate) fn trajectory_line(c: &Ctx, t: &TrajectoryAnalysis) -> Option<String> {
    let u = units(c);
    let g: Vec<_> = t
        .samples
        .iter()
        .filter_map(|s| s.geometric.as_ref().map(|g| (s.s, g)))
        .collect();
    if g.is_empty() {
        return None;
    }
    let largest = |f: &dyn Fn(&crate::analysis::geometric::GeometricSample) -> f64| {
        g.iter()
            .map(|(s, x)| (*s, f(x)))
            .fold(
                (0.0, f64::NEG_INFINITY),
                |a, b| if b.1 > a.1 { b } else { a },
            )
    };
    let (sw, w) = largest(&|x| x.worst_case.position_norm);
    let (_, s3) = largest(&|x| x.three_sigma_norms[0]);
    let (_, e) = largest(&|x| x.exact.position().norm());
    let (_, wr) = largest(&|x| x.worst_case.orientation_norm);
    Some(format!(
        "Geometric errors along the path: worst-case |d| up to {} mm (at s = {} {}), 3 sigma |d| up \
         to {} mm, exact |d| up to {} mm; worst-case |delta| up to {} {} ({}_geometric.csv, \
         {}_pose_error.png)",
        u.len(w),
        c.len(sw),
        c.lu(),
        u.len(s3),
        u.len(e),
        u.ang(wr),
        u.ang_label(),
        t.name,
        t.name
    ))
}

/// The CSV of a trajectory's geometric errors (SI): per sample the path parameter and length,
/// then linear, exact, worst-case and 3-sigma `d_x .. delta_z` and the lengths (of a streamed
/// trajectory, written while it is analysed: [`GeometricRows`]).
pub fn trajectory_csv(t: &TrajectoryAnalysis) -> Result<Vec<u8>> {
    use super::trajectory_csv::Rows as _;
    let mut out = GeometricRows.header()?;
    GeometricRows.rows(&t.samples, &mut out);
    Ok(out)
}

/// The lines of `<name>_geometric.csv`, one per sample with geometric errors (the only place that
/// formats them, in memory or streamed).
pub(crate) struct GeometricRows;

impl super::trajectory_csv::Rows for GeometricRows {
    fn header(&self) -> Result<Vec<u8>> {
        let mut w = csv::Writer::from_writer(Vec::new());
        let mut h = vec!["u".to_string(), "s_m".into()];
        let comps = ["dx_m", "dy_m", "dz_m", "drx_rad", "dry_rad", "drz_rad"];
        for model in ["linear", "exact", "worstcase", "threesigma"] {
            h.extend(comps.iter().map(|c| format!("{model}_{c}")));
            h.push(format!("{model}_norm_d_m"));
            h.push(format!("{model}_norm_delta_rad"));
        }
        let err = |e: csv::Error| Error::InvalidInput(format!("CSV: {e}"));
        w.write_record(&h).map_err(err)?;
        w.into_inner()
            .map_err(|e| Error::InvalidInput(format!("CSV: {e}")))
    }

    /// Numbers only (never quoted: the text the `csv` crate writes).
    fn rows(&self, samples: &[Sample], out: &mut Vec<u8>) {
        for s in samples {
            let Some(g) = &s.geometric else { continue };
            let mut r = super::trajectory_csv::Cells::new(out);
            r.put(format_args!("{:.6}", s.u));
            r.put(format_args!("{}", s.s));
            let mut push = |e: &nalgebra::Vector6<f64>, n: [f64; 2]| {
                for v in e.iter().chain(&n) {
                    r.put(format_args!("{v:e}"));
                }
            };
            let norms =
                |e: &crate::errors::PoseError| [e.position().norm(), e.orientation().norm()];
            push(&g.linear.0, norms(&g.linear));
            push(&g.exact.0, norms(&g.exact));
            push(
                &g.worst_case.rows.0,
                [g.worst_case.position_norm, g.worst_case.orientation_norm],
            );
            push(&g.three_sigma.0, g.three_sigma_norms);
            out.push(b'\n');
        }
    }
}

/// The pose error along a trajectory against the path length: the bounds `|d|` and `|delta|`
/// (worst case, 3 sigma and exact), then the signed first-order components `dx .. drz` of the
/// given values ([`component_panel`]), each with its turning values (eq. 58) marked; `None`
/// without geometric errors.
pub fn trajectory_figure(a: &Analysis, t: &TrajectoryAnalysis) -> Option<Figure> {
    if t.samples.iter().all(|s| s.geometric.is_none()) {
        return None;
    }
    let deg = a.display.angle == AngleUnit::Deg;
    let (al, af) = if deg {
        ("deg", 180.0 / std::f64::consts::PI)
    } else {
        ("mrad", 1e3)
    };
    type Pick = fn(&crate::analysis::geometric::GeometricSample, usize) -> f64;
    // The magnitudes in black and grey: the colours of the lower panels are the axes x, y, z.
    let curves: [(&str, Dash, [u8; 3], Pick); 3] = [
        (
            "worst case of the bounds (first order)",
            Dash::Solid,
            MAGNITUDE_COLOR,
            |g, k| {
                if k == 0 {
                    g.worst_case.position_norm
                } else {
                    g.worst_case.orientation_norm
                }
            },
        ),
        (
            "3 sigma of all (a bound counts as 3 sigma)",
            Dash::Dashed,
            MAGNITUDE_GREY,
            |g, k| g.three_sigma_norms[k],
        ),
        (
            "exact, the given values",
            Dash::Dotted,
            MAGNITUDE_GREY,
            |g, k| {
                if k == 0 {
                    g.exact.position().norm()
                } else {
                    g.exact.orientation().norm()
                }
            },
        ),
    ];
    let panel = |k: usize| Panel {
        title: if k == 0 {
            "position error |d|"
        } else {
            "orientation error |delta|"
        }
        .into(),
        y_label: if k == 0 {
            "[mm]".into()
        } else {
            format!("[{al}]")
        },
        y2_label: None,
        y_from_zero: true,
        note: None,
        // The turning values (eq. 58) of the worst-case bound, on its curve.
        markers: t
            .turning
            .iter()
            .filter(|r| r.name == ["worst |d|", "worst |delta|"][k])
            .flat_map(|r| {
                let f = if k == 0 { 1e3 } else { af };
                turning_markers(
                    r,
                    MAGNITUDE_COLOR,
                    |i| a.display.length(t.sample(i).map_or(f64::NAN, |s| s.s)),
                    |v| v * f,
                )
            })
            .collect(),
        series: curves
            .iter()
            .map(|(name, dash, color, pick)| Series {
                name: (*name).into(),
                color: *color,
                dash: *dash,
                right_axis: false,
                points: t
                    .samples
                    .iter()
                    .map(|s| {
                        let f = if k == 0 { 1e3 } else { af };
                        (
                            a.display.length(s.s),
                            s.geometric.as_ref().map(|g| pick(g, k) * f),
                        )
                    })
                    .collect(),
            })
            .collect(),
        categories: Vec::new(),
    };
    Some(Figure {
        title: format!(
            "{}: pose error of the geometric errors along the path",
            t.name
        ),
        x_label: format!("s [{}]", a.display.length_label()),
        width: WIDTH,
        height: POSE_ERROR_HEIGHT,
        columns: 1,
        panels: vec![
            panel(0),
            panel(1),
            component_panel(a, t, 0),
            component_panel(a, t, 1),
        ],
    })
}

/// The signed first-order pose error of the given values along the path (eq. 14's `d` and
/// `delta`, base axes): its x, y, z components (`k` = 0: position in mm, `k` = 1: orientation in
/// the display angle unit) with their turning values (eq. 58) marked.
fn component_panel(a: &Analysis, t: &TrajectoryAnalysis, k: usize) -> Panel {
    let (unit, f) = if k == 0 {
        ("mm".to_string(), 1e3)
    } else if a.display.angle == AngleUnit::Deg {
        ("deg".to_string(), 180.0 / std::f64::consts::PI)
    } else {
        ("mrad".to_string(), 1e3)
    };
    let prefix = ["d", "dr"][k];
    let axes = ["x", "y", "z"];
    Panel {
        title: if k == 0 {
            "position error d (first order, the given values)"
        } else {
            "orientation error delta (first order, the given values)"
        }
        .into(),
        y_label: format!("[{unit}]"),
        y2_label: None,
        y_from_zero: false,
        note: None,
        markers: axes
            .iter()
            .enumerate()
            .flat_map(|(i, axis)| {
                let name = format!("{prefix}{axis}");
                t.turning
                    .iter()
                    .filter(move |r| r.name == name)
                    .flat_map(move |r| {
                        turning_markers(
                            r,
                            joint_color(i),
                            |i| a.display.length(t.sample(i).map_or(f64::NAN, |s| s.s)),
                            |v| v * f,
                        )
                    })
            })
            .collect(),
        series: axes
            .iter()
            .enumerate()
            .map(|(i, axis)| Series {
                // "x" in both panels: one legend entry per axis.
                name: (*axis).to_string(),
                color: joint_color(i),
                dash: Dash::Solid,
                right_axis: false,
                points: t
                    .samples
                    .iter()
                    .map(|s| {
                        (
                            a.display.length(s.s),
                            s.geometric.as_ref().map(|g| g.linear.0[3 * k + i] * f),
                        )
                    })
                    .collect(),
            })
            .collect(),
        categories: Vec::new(),
    }
}

/// The most parameters a Pareto figure shows.
const PARETO_BARS: usize = 10;

/// The colour of the bars of a Pareto figure.
const PARETO_BAR_COLOR: [u8; 3] = [86, 180, 233];

/// The Pareto figure of a point: each parameter's share of the variance of `|d|^2` and of
/// `|delta|^2`, as filled bars (largest first, at most [`PARETO_BARS`]) named under the x axis,
/// with the cumulative share as a line; `None` without geometric errors.
pub fn contributions_figure(p: &PointAnalysis) -> Option<Figure> {
    let g = p.geometric.as_ref()?;
    let c = &g.direct.contributions;
    let panel = |title: &str, shares: &[Share]| {
        let shown: Vec<&Share> = shares
            .iter()
            .filter(|s| s.share > 0.0)
            .take(PARETO_BARS)
            .collect();
        let mut series: Vec<Series> = shown
            .iter()
            .enumerate()
            .map(|(k, s)| {
                let (x, h) = (k as f64 + 1.0, 100.0 * s.share);
                Series {
                    name: "share of the variance".into(),
                    color: PARETO_BAR_COLOR,
                    dash: Dash::Bar,
                    right_axis: false,
                    points: vec![
                        (x - 0.3, Some(0.0)),
                        (x - 0.3, Some(h)),
                        (x + 0.3, Some(h)),
                        (x + 0.3, Some(0.0)),
                    ],
                }
            })
            .collect();
        let mut sum = 0.0;
        series.push(Series {
            name: "cumulative share".into(),
            color: [0, 0, 0],
            dash: Dash::Solid,
            right_axis: false,
            points: shown
                .iter()
                .enumerate()
                .map(|(k, s)| {
                    sum += 100.0 * s.share;
                    (k as f64 + 1.0, Some(sum))
                })
                .collect(),
        });
        Panel {
            title: title.into(),
            y_label: "share of the variance [%]".into(),
            y2_label: None,
            y_from_zero: true,
            note: None,
            series,
            markers: Vec::new(),
            categories: shown.iter().map(|s| s.parameter.clone()).collect(),
        }
    };
    Some(Figure {
        title: format!(
            "{}: each parameter's share of the pose error (Pareto)",
            p.name
        ),
        x_label: "error parameter, largest share first".into(),
        width: WIDTH,
        height: CONTRIBUTIONS_HEIGHT,
        columns: 1,
        panels: vec![
            panel("position error |d|^2", &c.position),
            panel("orientation error |delta|^2", &c.orientation),
        ],
    })
}

/// The geometric output files of an analysis: per point with geometric errors its Pareto figure,
/// per trajectory its CSV and its pose-error figure (PNG and SVG).
///
/// # Errors
/// If a CSV or a figure cannot be made.
pub fn files(a: &Analysis) -> Result<Vec<(String, Vec<u8>)>> {
    let mut out = Vec::new();
    for p in &a.points {
        if let Some(f) = contributions_figure(p) {
            let r = f.render()?;
            out.push((format!("{}_contributions.png", p.name), r.png));
            out.push((format!("{}_contributions.svg", p.name), r.svg.into_bytes()));
        }
    }
    for t in &a.trajectories {
        let Some(f) = trajectory_figure(a, t) else {
            continue;
        };
        // A streamed trajectory's CSV is written while it is analysed (write_analysis).
        if !t.reduced() {
            out.push((format!("{}_geometric.csv", t.name), trajectory_csv(t)?));
        }
        let r = f.render()?;
        out.push((format!("{}_pose_error.png", t.name), r.png));
        out.push((format!("{}_pose_error.svg", t.name), r.svg.into_bytes()));
    }
    Ok(out)
}

/// The HTML of a point's geometric errors.
pub(crate) fn point_html(c: &Ctx, p: &PointAnalysis, out: &mut String) {
    let Some(g) = &p.geometric else { return };
    let u = units(c);
    let d = &g.direct;
    let _ = writeln!(
        out,
        "<h3>Geometric errors at the analysed branch</h3>\n<p class=\"note\">The direct model of \
         the config's <code>geometric_errors</code>: the pose error of the tool (base axes; worst \
         case and sigmas are magnitudes, a value counts as 3 sigma), the parameters' shares of its \
         variance, and the allowed parameter errors for the allowed errors.</p>"
    );
    super::html::markup::rows_table(out, &parameter_rows(u, d), |_| None);
    super::html::markup::rows_table(out, &pose_rows(u, d), |_| None);
    super::html::markup::rows_table(out, &share_rows(&d.contributions.position, 10), |_| None);
    if let Some(f) = contributions_figure(p)
        && let Ok(r) = f.render()
    {
        super::html::markup::inline_svg(&r, out);
    }
    if !g.allowed_errors.is_empty() {
        let _ = writeln!(out, "<h3>{}</h3>", super::errors::ALLOWED_TITLE);
        super::html::markup::rows_table(out, &super::errors::allowed_rows(u, g), |_| None);
    }
    for n in super::errors::inverse_notes(g) {
        let _ = writeln!(
            out,
            "<p class=\"note\">{}</p>",
            super::html::markup::escape(&n)
        );
    }
}

/// The HTML of a trajectory's geometric errors: the summary line and the figure.
pub(crate) fn trajectory_html(a: &Analysis, c: &Ctx, t: &TrajectoryAnalysis, out: &mut String) {
    let Some(line) = trajectory_line(c, t) else {
        return;
    };
    let _ = writeln!(
        out,
        "<h3>Geometric errors along the path</h3>\n<p>{}.</p>",
        super::html::markup::escape(&line)
    );
    if let Some(f) = trajectory_figure(a, t)
        && let Ok(r) = f.render()
    {
        super::html::markup::inline_svg(&r, out);
    }
}
