//! The report of the `dynamics:` section ([`crate::analysis::dynamic`]): torque tables at the
//! points, the torques and their error bands along the timed trajectories (`<trajectory>_torques.
//! csv`, `<trajectory>_torques.png/.svg`), and the turning values (the seed's eq. 41) in the
//! terminal summary and the HTML report. Torques in N m (N for prismatic joints), SI in the CSV.

use super::plot::{Dash, Figure, Panel, SHARED_COLOR, Series, WIDTH, joint_color, turning_markers};
use super::tables::table;
use super::trajectory_csv::{Cells, Rows};
use crate::analysis::Analysis;
use crate::analysis::Sample;
use crate::analysis::dynamic::{DynamicsAnalysis, StateTorques, TrajectoryTorques};
use crate::analysis::turning::Turning;
use crate::error::{Error, Result};
use std::fmt::Write as _;

/// Height of a torque figure per row of panels (px).
const ROW_HEIGHT: u32 = 260;

/// A value with 4 decimals, in exponent form outside `1e-3 .. 1e5`.
fn num(v: f64) -> String {
    super::number::fixed_or_sci(v, 4, 4, 1e-3, 1e5)
}

/// The rows of one state's torque table: joint, tau, and with errors linear, worst case, RSS,
/// `dq''`.
fn state_rows(names: &[String], units: &[&str], s: &StateTorques) -> Vec<Vec<String>> {
    let mut h = vec!["joint", "tau"];
    if s.errors.is_some() {
        h.extend(["dtau linear", "worst case", "RSS", "dq'' (SI)"]);
    }
    h.push("unit");
    let mut rows = vec![h.into_iter().map(String::from).collect::<Vec<_>>()];
    for (i, n) in names.iter().enumerate() {
        let mut r = vec![n.clone(), num(s.tau[i])];
        if let (Some(e), Some(a)) = (&s.errors, &s.joint_acceleration_error) {
            r.extend([
                num(e.linear[i]),
                num(e.worst_case[i]),
                num(e.rss[i]),
                num(a[i]),
            ]);
        }
        r.push(units[i].to_string());
        rows.push(r);
    }
    rows
}

/// The turning-value rows: quantity, max (sample, u, t), min (sample, u, t), unit.
fn turning_rows(turning: &[Turning]) -> Vec<Vec<String>> {
    let mut rows = vec![
        [
            "quantity", "max", "sample", "u", "t [s]", "min", "sample", "u", "t [s]", "unit",
        ]
        .map(String::from)
        .to_vec(),
    ];
    for x in turning {
        let t = |e: Option<f64>| e.map_or("-".into(), |t| crate::report::number::fixed(t, 3));
        rows.push(vec![
            x.name.clone(),
            num(x.max.value),
            x.max.sample.to_string(),
            crate::report::number::fixed(x.max.u, 3),
            t(x.max.t),
            num(x.min.value),
            x.min.sample.to_string(),
            crate::report::number::fixed(x.min.u, 3),
            t(x.min.t),
            x.unit.to_string(),
        ]);
    }
    rows
}

/// The line above a point's allowed inertial errors: the allowed torque errors they are for.
fn allowed_inertial_heading(
    r: &crate::dynamics::allowed_inertial::AllowedInertialReport,
) -> String {
    let torques: Vec<String> = r
        .methods
        .first()
        .map(|m| {
            m.allowed_torque
                .iter()
                .zip(&r.torque_units)
                .map(|(t, u)| format!("{t} {u}"))
                .collect()
        })
        .unwrap_or_default();
    format!(
        "  allowed inertial-parameter errors for allowed torque errors {}:\n",
        torques.join(", ")
    )
}

/// Whether the torques `t` are of a streamed trajectory (held at its kept samples only).
fn streamed(a: &Analysis, t: &TrajectoryTorques) -> bool {
    a.trajectories
        .iter()
        .any(|x| x.name == t.name && x.reduced())
}

/// The timed samples of the trajectory of the torques `t`: all of a streamed trajectory, else
/// those `t` holds.
fn samples(a: &Analysis, t: &TrajectoryTorques) -> usize {
    a.trajectories
        .iter()
        .find(|x| x.name == t.name && x.reduced())
        .map_or(t.states.len(), |x| x.samples_total)
}

fn joint_names(a: &Analysis) -> Vec<String> {
    a.chain.joints.clone()
}

/// The summary text of the `dynamics:` section (empty without one).
pub fn summary_text(a: &Analysis) -> String {
    let Some(d) = &a.dynamics else {
        return String::new();
    };
    let names = joint_names(a);
    let mut out = format!(
        "\n== Dynamics (gravity [{}, {}, {}] m/s^2; {}) ==\n",
        d.gravity[0],
        d.gravity[1],
        d.gravity[2],
        if d.parameters.is_empty() {
            "no parameter errors".to_string()
        } else {
            format!("parameter errors: {}", d.parameters.join(", "))
        }
    );
    for p in &d.points {
        let _ = writeln!(out, "point {}: held still (gravity torques)", p.name);
        out += &table(&state_rows(&names, &d.torque_units, &p.torques), 2);
        if let Some(r) = &p.allowed_inertial_errors {
            out += &allowed_inertial_heading(r);
            out += &table(&super::dynamics::allowed_inertial_rows(r), 2);
            let _ = writeln!(out, "  ({})", super::dynamics::ALLOWED_INERTIAL_NOTE);
            if !r.left_out.is_empty() {
                let _ = writeln!(
                    out,
                    "  left out (nominal value 0 up to round-off): {}",
                    r.left_out.join(", ")
                );
            }
        }
    }
    for t in &d.trajectories {
        let _ = writeln!(
            out,
            "trajectory {}: turning values along its {} timed samples ({}_torques.csv, \
             {}_torques.png)",
            t.name,
            samples(a, t),
            t.name,
            t.name
        );
        out += &table(&turning_rows(&t.turning), 2);
    }
    if !d.parameters.is_empty() {
        out += "  (dtau linear = sum dtau/dp dp; worst case = sum |dtau/dp| |dp|, the half-width of \
                the error band; dq'' = -M^-1 dtau of the actual robot under the nominal torques; \
                dax..daz the tool acceleration error J dq'')\n";
    }
    out
}

/// The header of a trajectory's torque CSV: sample, u, t, then per joint `tau`, and with errors
/// `dtau` (linear), `dtau_worst`, `dtau_rss`, `dqdd`, then the tool's `dax .. dwz`.
fn csv_header(names: &[String], with_errors: bool) -> Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut h = vec!["sample".to_string(), "u".into(), "t_s".into()];
    for n in names {
        h.push(format!("{n}_tau"));
        if with_errors {
            h.extend(["dtau", "dtau_worst", "dtau_rss", "dqdd"].map(|x| format!("{n}_{x}")));
        }
    }
    if with_errors {
        h.extend(["dax", "day", "daz", "dwx", "dwy", "dwz"].map(String::from));
    }
    let err = |e: csv::Error| Error::InvalidInput(format!("CSV: {e}"));
    w.write_record(&h).map_err(err)?;
    w.into_inner()
        .map_err(|e| Error::InvalidInput(format!("CSV: {e}")))
}

/// Appends the line of the torques `s` at sample `sample` (path parameter `u`, time `t`) to
/// `out`, in the order of [`csv_header`] (the only place that formats a torque CSV row, held in
/// memory or streamed).
fn csv_row(out: &mut Vec<u8>, sample: usize, u: f64, t: f64, s: &StateTorques, with_errors: bool) {
    let mut r = Cells::new(out);
    r.put(format_args!("{sample}"));
    r.put(format_args!("{u:.6}"));
    r.put(format_args!("{t}"));
    for (i, tau) in s.tau.iter().enumerate() {
        r.put(format_args!("{tau:e}"));
        if let (Some(e), Some(a)) = (&s.errors, &s.joint_acceleration_error) {
            for v in [e.linear[i], e.worst_case[i], e.rss[i], a[i]] {
                r.put(format_args!("{v:e}"));
            }
        }
    }
    if let Some(tool) = s.tool_acceleration_error.filter(|_| with_errors) {
        for v in tool {
            r.put(format_args!("{v:e}"));
        }
    }
    out.push(b'\n');
}

/// The CSV of the torques of a trajectory held in memory (SI; a streamed trajectory's is written
/// while it is analysed, by [`TorqueRows`]): the columns of [`csv_header`], a row per state.
///
/// # Errors
/// A CSV error.
pub fn trajectory_csv(names: &[String], t: &TrajectoryTorques) -> Result<Vec<u8>> {
    let with_errors = t.states.iter().all(|s| s.errors.is_some());
    let mut out = csv_header(names, with_errors)?;
    for (k, s) in t.states.iter().enumerate() {
        csv_row(&mut out, t.samples[k], t.u[k], t.t[k], s, with_errors);
    }
    Ok(out)
}

/// The lines of a streamed trajectory's torque CSV (`<trajectory>_torques.csv`, the columns of
/// [`trajectory_csv`]): a row per sample with a motion and torques ([`Sample::torques`]).
pub(crate) struct TorqueRows {
    /// The joints' names.
    pub(crate) names: Vec<String>,
    /// Whether the parameter errors' columns are there (`dynamics.errors` given).
    pub(crate) with_errors: bool,
}

impl Rows for TorqueRows {
    fn header(&self) -> Result<Vec<u8>> {
        csv_header(&self.names, self.with_errors)
    }
    fn rows(&self, samples: &[Sample], out: &mut Vec<u8>) {
        for s in samples {
            if let (Some(m), Some(st)) = (&s.motion, &s.torques) {
                csv_row(out, s.index, s.u, m.t, st, self.with_errors);
            }
        }
    }
}

/// The torques of a trajectory against time, one panel per joint: the nominal torque and, with
/// errors, the band `tau +/- worst case` and `tau + dtau` (linear).
pub fn trajectory_figure(d: &DynamicsAnalysis, names: &[String], t: &TrajectoryTorques) -> Figure {
    let panels = names
        .iter()
        .enumerate()
        .map(|(i, n)| {
            let curve = |f: &dyn Fn(&StateTorques) -> Option<f64>| -> Vec<(f64, Option<f64>)> {
                t.t.iter().zip(&t.states).map(|(x, s)| (*x, f(s))).collect()
            };
            let mut series = vec![Series {
                name: "nominal torque".into(),
                color: joint_color(i),
                dash: Dash::Solid,
                right_axis: false,
                points: curve(&|s| Some(s.tau[i])),
            }];
            if t.states.iter().all(|s| s.errors.is_some()) {
                let band = |sign: f64| {
                    move |s: &StateTorques| {
                        s.errors.as_ref().map(|e| s.tau[i] + sign * e.worst_case[i])
                    }
                };
                for sign in [1.0, -1.0] {
                    series.push(Series {
                        name: "nominal +/- worst case (the error band)".into(),
                        color: SHARED_COLOR,
                        dash: Dash::Dashed,
                        right_axis: false,
                        points: curve(&band(sign)),
                    });
                }
                series.push(Series {
                    name: "nominal + linear error".into(),
                    color: joint_color(i),
                    dash: Dash::Dotted,
                    right_axis: false,
                    points: curve(&|s| s.errors.as_ref().map(|e| s.tau[i] + e.linear[i])),
                });
            }
            Panel {
                title: n.clone(),
                y_label: format!("[{}]", d.torque_units[i]),
                y2_label: None,
                y_from_zero: false,
                note: None,
                series,
                // The turning values (eq. 58) of the nominal torque, on its curve.
                markers: t
                    .turning
                    .iter()
                    .filter(|r| r.name == format!("{n}.tau"))
                    .flat_map(|r| {
                        // By sample index: a streamed trajectory holds its kept samples only.
                        let x = |k| t.position(k).map_or(f64::NAN, |p| t.t[p]);
                        turning_markers(r, joint_color(i), x, |v| v)
                    })
                    .collect(),
                categories: Vec::new(),
            }
        })
        .collect::<Vec<_>>();
    Figure {
        title: format!("{}: joint torques and their error bands", t.name),
        x_label: "t [s]".into(),
        width: WIDTH,
        height: figure_height(names.len()),
        columns: 2,
        panels,
    }
}

/// The height of a torque figure of `joints` joints (px): two panels per row.
pub fn figure_height(joints: usize) -> u32 {
    120 + ROW_HEIGHT * joints.div_ceil(2) as u32
}

/// The output files of the `dynamics:` section: per timed trajectory its torque CSV and figure.
///
/// # Errors
/// If a CSV or a figure cannot be made.
pub fn files(a: &Analysis) -> Result<Vec<(String, Vec<u8>)>> {
    let Some(d) = &a.dynamics else {
        return Ok(Vec::new());
    };
    let names = joint_names(a);
    let mut out = Vec::new();
    for t in &d.trajectories {
        // A streamed trajectory's CSV is written while it is analysed (write_analysis).
        if !streamed(a, t) {
            out.push((
                format!("{}_torques.csv", t.name),
                trajectory_csv(&names, t)?,
            ));
        }
        let r = trajectory_figure(d, &names, t).render()?;
        out.push((format!("{}_torques.png", t.name), r.png));
        out.push((format!("{}_torques.svg", t.name), r.svg.into_bytes()));
    }
    Ok(out)
}

/// The HTML section of the `dynamics:` section (nothing without one).
pub(crate) fn html(a: &Analysis, out: &mut String) {
    let Some(d) = &a.dynamics else { return };
    let names = joint_names(a);
    let _ = writeln!(
        out,
        "<h2 id=\"dynamics\">Dynamics</h2>\n<p class=\"note\">The torques of the URDF's inertials \
         (gravity [{}, {}, {}] m/s<sup>2</sup>) and, with the config's <code>dynamics.errors</code>, \
         the torque errors: linear, worst case (the half-width of the error band), RSS, and the \
         joint-acceleration error M<sup>-1</sup>dtau of the actual robot under the nominal \
         torques (SI).</p>",
        d.gravity[0], d.gravity[1], d.gravity[2]
    );
    for p in &d.points {
        let _ = writeln!(
            out,
            "<h3>Point {}: held still</h3>",
            super::html::markup::escape(&p.name)
        );
        super::html::markup::rows_table(
            out,
            &state_rows(&names, &d.torque_units, &p.torques),
            |_| None,
        );
        if let Some(r) = &p.allowed_inertial_errors {
            let _ = writeln!(
                out,
                "<p>{}</p>",
                super::html::markup::escape(allowed_inertial_heading(r).trim())
            );
            super::html::markup::rows_table(
                out,
                &super::dynamics::allowed_inertial_rows(r),
                |_| None,
            );
            let _ = writeln!(
                out,
                "<p class=\"note\">{}{}</p>",
                super::html::markup::escape(super::dynamics::ALLOWED_INERTIAL_NOTE),
                if r.left_out.is_empty() {
                    String::new()
                } else {
                    format!(
                        "; left out (nominal value 0): {}",
                        super::html::markup::escape(&r.left_out.join(", "))
                    )
                }
            );
        }
    }
    for t in &d.trajectories {
        let _ = writeln!(
            out,
            "<h3>Trajectory {}: turning values of the torques and their errors</h3>",
            super::html::markup::escape(&t.name)
        );
        super::html::markup::rows_table(out, &turning_rows(&t.turning), |_| None);
        if let Ok(r) = trajectory_figure(d, &names, t).render() {
            super::html::markup::inline_svg(&r, out);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::LoadedConfig;

    /// The torque CSV, written cell by cell, is what the `csv` crate writes of the same cells
    /// (`{:e}` numbers, `u` with 6 decimals, `t` in full): with parameter errors (the bundled
    /// R-R-R's timed passes) and without.
    #[test]
    fn torque_csv_is_what_the_csv_crate_writes() {
        let cfg = LoadedConfig::from_file("configs/rrr.yaml").unwrap();
        let a = cfg.analyze().unwrap();
        let names = joint_names(&a);
        let d = a.dynamics.as_ref().unwrap();
        let mut without = d.trajectories[0].clone();
        for s in &mut without.states {
            s.errors = None;
            s.joint_acceleration_error = None;
            s.tool_acceleration_error = None;
        }
        for t in d.trajectories.iter().chain([&without]) {
            let with_errors = t.states[0].errors.is_some();
            let mut w = csv::Writer::from_writer(Vec::new());
            let mut h = vec!["sample".to_string(), "u".into(), "t_s".into()];
            for n in &names {
                h.push(format!("{n}_tau"));
                if with_errors {
                    h.extend(
                        ["dtau", "dtau_worst", "dtau_rss", "dqdd"].map(|x| format!("{n}_{x}")),
                    );
                }
            }
            if with_errors {
                h.extend(["dax", "day", "daz", "dwx", "dwy", "dwz"].map(String::from));
            }
            w.write_record(&h).unwrap();
            for (k, s) in t.states.iter().enumerate() {
                let mut r = vec![
                    t.samples[k].to_string(),
                    crate::report::number::fixed(t.u[k], 6),
                    format!("{}", t.t[k]),
                ];
                for i in 0..names.len() {
                    r.push(format!("{:e}", s.tau[i]));
                    if let (Some(e), Some(a)) = (&s.errors, &s.joint_acceleration_error) {
                        r.extend(
                            [e.linear[i], e.worst_case[i], e.rss[i], a[i]]
                                .map(|v| format!("{v:e}")),
                        );
                    }
                }
                r.extend(
                    s.tool_acceleration_error
                        .iter()
                        .flatten()
                        .map(|v| format!("{v:e}")),
                );
                w.write_record(&r).unwrap();
            }
            let expected = w.into_inner().unwrap();
            assert_eq!(
                String::from_utf8(trajectory_csv(&names, t).unwrap()).unwrap(),
                String::from_utf8(expected).unwrap(),
                "{}",
                t.name
            );
        }
    }
}
