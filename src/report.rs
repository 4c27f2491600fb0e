//! Reports: the terminal summary, one CSV per trajectory, a corner-table CSV per point, and a JSON
//! summary; written so that a failed run leaves no half-written file.
//!
//! Text and CSV use the config's display units and name them in every header; JSON is always SI
//! (m, rad) and says so.

use crate::analyze::{Analysis, MethodResult, PointAnalysis, TrajectoryAnalysis};
use crate::error::{Error, Result};
use crate::tolerance::{AXES, JointTolerance, Method, Tolerances};
use crate::units::{AngleUnit, DisplayUnits, LengthUnit};
use crate::verify::CornerTable;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Decimals of a length in the display unit (micrometre resolution).
pub fn length_decimals(u: &DisplayUnits) -> usize {
    match u.length {
        LengthUnit::M => 6,
        LengthUnit::Mm => 3,
    }
}

/// Decimals of an angle in the display unit.
pub fn angle_decimals(u: &DisplayUnits) -> usize {
    match u.angle {
        AngleUnit::Deg => 6,
        AngleUnit::Rad => 8,
    }
}

/// A joint value in display units with its decimals (tolerances get one more digit).
fn joint_text(u: &DisplayUnits, rotational: bool, v: f64, extra: usize) -> String {
    if rotational {
        format!("{:.*}", angle_decimals(u) + extra, u.angle(v))
    } else {
        format!("{:.*}", length_decimals(u) + extra, u.length(v))
    }
}

fn length_text(u: &DisplayUnits, v: f64) -> String {
    format!("{:.*}", length_decimals(u), u.length(v))
}

struct Ctx<'a> {
    a: &'a Analysis,
    u: DisplayUnits,
    rot: Vec<bool>,
}

impl Ctx<'_> {
    fn joint_label(&self, j: usize) -> String {
        let unit = if self.rot[j] {
            self.u.angle_label()
        } else {
            self.u.length_label()
        };
        format!("{} [{unit}]", self.a.chain.joints[j])
    }

    fn q(&self, j: usize, v: f64) -> String {
        joint_text(&self.u, self.rot[j], v, 0)
    }

    fn tol(&self, j: usize, t: JointTolerance) -> String {
        match t {
            JointTolerance::Limited(v) => joint_text(&self.u, self.rot[j], v, 1),
            JointTolerance::Unconstrained => "unconstrained".to_string(),
        }
    }

    fn len(&self, v: f64) -> String {
        length_text(&self.u, v)
    }

    fn lu(&self) -> &'static str {
        self.u.length_label()
    }
}

fn ctx(a: &Analysis) -> Ctx<'_> {
    Ctx {
        a,
        u: a.display,
        rot: a.chain.units.iter().map(|u| *u == "rad").collect(),
    }
}

fn method_title(m: Method) -> &'static str {
    match m {
        Method::EqualErrors => "equal errors (the paper's eq. 16)",
        Method::EqualEffects => "equal effects",
    }
}

/// Pads cells into aligned columns (right-aligned), each line indented by `indent` spaces.
pub fn table(rows: &[Vec<String>], indent: usize) -> String {
    let cols = rows.iter().map(|r| r.len()).max().unwrap_or(0);
    let widths: Vec<usize> = (0..cols)
        .map(|c| {
            rows.iter()
                .filter_map(|r| r.get(c))
                .map(|s| s.chars().count())
                .max()
                .unwrap_or(0)
        })
        .collect();
    let mut out = String::new();
    for r in rows {
        let line: Vec<String> = r
            .iter()
            .enumerate()
            .map(|(c, s)| format!("{s:>w$}", w = widths[c]))
            .collect();
        let _ = writeln!(out, "{}{}", " ".repeat(indent), line.join("  ").trim_end());
    }
    out
}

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
        trajectory_summary(&c, t, &mut out);
    }
    out
}

fn point_summary(c: &Ctx, p: &PointAnalysis, out: &mut String) {
    let n = c.a.chain.joints.len();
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
    let mut rows = vec![{
        let mut h = vec!["branch".to_string()];
        h.extend((0..n).map(|j| c.joint_label(j)));
        h.extend([
            "in limits".into(),
            "iterations".into(),
            format!("residual [{}]", "m"),
        ]);
        h
    }];
    for (i, b) in p.branches.iter().enumerate() {
        let mut r = vec![if i == p.chosen {
            format!("* {i}")
        } else {
            i.to_string()
        }];
        r.extend(b.q.iter().enumerate().map(|(j, &v)| c.q(j, v)));
        r.push(if b.within_limits {
            "yes".into()
        } else {
            "NO".into()
        });
        r.push(b.iterations.to_string());
        r.push(format!("{:.1e}", b.residual));
        rows.push(r);
    }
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
    let n = c.a.chain.joints.len();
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

fn signs_text(s: &[i8]) -> String {
    s.iter()
        .map(|&v| if v > 0 { "+" } else { "-" })
        .collect::<Vec<_>>()
        .join(",")
}

fn corner_summary(c: &Ctx, t: &CornerTable, q: &[f64], out: &mut String) {
    let n = c.a.chain.joints.len();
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

fn trajectory_summary(c: &Ctx, t: &TrajectoryAnalysis, out: &mut String) {
    let n = c.a.chain.joints.len();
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
    for (mi, m) in c.a.methods.iter().enumerate() {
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

/// The CSV of one trajectory: path parameter, tool point, joints, and every per-axis tolerance.
pub fn trajectory_csv(a: &Analysis, t: &TrajectoryAnalysis) -> Result<Vec<u8>> {
    let c = ctx(a);
    let n = a.chain.joints.len();
    let lu = c.lu();
    let unit = |j: usize| if c.rot[j] { c.u.angle_label() } else { lu };
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut h = vec![
        "u".to_string(),
        format!("s_{lu}"),
        format!("x_{lu}"),
        format!("y_{lu}"),
        format!("z_{lu}"),
    ];
    h.extend((0..n).map(|j| format!("{}_{}", a.chain.joints[j], unit(j))));
    h.push("within_limits".into());
    for m in &a.methods {
        for axis in AXES.iter().chain(["all"].iter()) {
            h.extend(
                (0..n)
                    .map(|j| format!("tol_{}_{axis}_{}_{}", m.name(), a.chain.joints[j], unit(j))),
            );
        }
    }
    w.write_record(&h).map_err(csv_err)?;
    for s in &t.samples {
        let mut r = vec![format!("{:.6}", s.u), c.len(s.s)];
        r.extend(s.position.iter().map(|&v| c.len(v)));
        r.extend(s.q.iter().enumerate().map(|(j, &v)| c.q(j, v)));
        r.push(s.within_limits.to_string());
        for tol in &s.tolerances {
            for ax in &tol.axes {
                r.extend(
                    ax.joints
                        .iter()
                        .enumerate()
                        .map(|(j, &v)| csv_tol(&c, j, v)),
                );
            }
            r.extend(
                tol.combined
                    .iter()
                    .enumerate()
                    .map(|(j, &v)| csv_tol(&c, j, v)),
            );
        }
        w.write_record(&r).map_err(csv_err)?;
    }
    w.into_inner()
        .map_err(|e| Error::InvalidInput(format!("CSV: {e}")))
}

/// An unconstrained tolerance is an empty CSV cell (never inf or NaN).
fn csv_tol(c: &Ctx, j: usize, t: JointTolerance) -> String {
    match t {
        JointTolerance::Limited(_) => c.tol(j, t),
        JointTolerance::Unconstrained => String::new(),
    }
}

/// The corner tables of one point as CSV: one row per method, axis and corner.
pub fn corners_csv(a: &Analysis, p: &PointAnalysis) -> Result<Vec<u8>> {
    let c = ctx(a);
    let n = a.chain.joints.len();
    let lu = c.lu();
    let unit = |j: usize| if c.rot[j] { c.u.angle_label() } else { lu };
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut h = vec!["method".to_string(), "errors_of".into(), "axis".into()];
    h.extend((0..n).map(|j| format!("sign_{}", a.chain.joints[j])));
    h.extend((0..n).map(|j| format!("{}_{}", a.chain.joints[j], unit(j))));
    h.extend([
        format!("value_{lu}"),
        format!("lower_{lu}"),
        format!("upper_{lu}"),
        "inside".into(),
        "excess_m".into(),
    ]);
    w.write_record(&h).map_err(csv_err)?;
    let q = &p.branches[p.chosen].q;
    for m in &p.results {
        let tables = m
            .corners
            .iter()
            .map(|t| (t.axis, t))
            .chain(m.combined_corners.iter().map(|t| ("all", t)));
        for (errors_of, t) in tables {
            for corner in &t.corners {
                let mut r = vec![
                    m.tolerances.method.name().to_string(),
                    errors_of.to_string(),
                    t.axis.to_string(),
                ];
                r.extend(corner.signs.iter().map(|&s| {
                    if s > 0 {
                        "+".to_string()
                    } else {
                        "-".to_string()
                    }
                }));
                r.extend((0..n).map(|j| c.q(j, q[j] + f64::from(corner.signs[j]) * t.dq[j])));
                r.extend([
                    c.len(corner.value),
                    c.len(t.lower),
                    c.len(t.upper),
                    corner.inside.to_string(),
                ]);
                r.push(format!("{:.3e}", corner.excess));
                w.write_record(&r).map_err(csv_err)?;
            }
        }
    }
    w.into_inner()
        .map_err(|e| Error::InvalidInput(format!("CSV: {e}")))
}

fn csv_err(e: csv::Error) -> Error {
    Error::InvalidInput(format!("CSV: {e}"))
}

/// The JSON summary (SI units throughout).
pub fn summary_json(a: &Analysis, config_name: &str, config_text: &str) -> Result<Vec<u8>> {
    let v = serde_json::json!({
        "tool": "chainacc",
        "version": env!("CARGO_PKG_VERSION"),
        "config": config_name,
        "units": "SI: lengths in m, angles and revolute joint values in rad, prismatic joint values in m; null tolerance = unconstrained",
        "analysis": a,
        "config_text": config_text,
    });
    serde_json::to_vec_pretty(&v).map_err(|e| Error::InvalidInput(format!("JSON: {e}")))
}

/// Every output file of an analysis: `(file name, contents)`.
pub fn output_files(
    a: &Analysis,
    config_name: &str,
    config_text: &str,
) -> Result<Vec<(String, Vec<u8>)>> {
    let mut files = vec![(
        "summary.json".to_string(),
        summary_json(a, config_name, config_text)?,
    )];
    for p in &a.points {
        files.push((format!("{}_corners.csv", p.name), corners_csv(a, p)?));
    }
    for t in &a.trajectories {
        files.push((format!("{}.csv", t.name), trajectory_csv(a, t)?));
    }
    Ok(files)
}

/// Writes every file into `dir` so that a failure leaves no partial file: each is written to a
/// temporary name in `dir` first, and only when all are complete are they renamed into place.
///
/// # Returns
/// The paths written.
pub fn write_atomically(dir: &Path, files: &[(String, Vec<u8>)]) -> Result<Vec<PathBuf>> {
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| Error::Io { path, source }
    };
    std::fs::create_dir_all(dir).map_err(io(dir))?;
    let mut temps: Vec<(PathBuf, PathBuf)> = Vec::new();
    let result = (|| {
        for (name, bytes) in files {
            let final_path = dir.join(name);
            let tmp = dir.join(format!(".{name}.tmp-{}", std::process::id()));
            temps.push((tmp.clone(), final_path));
            let mut f = std::fs::File::create(&tmp).map_err(io(&tmp))?;
            std::io::Write::write_all(&mut f, bytes).map_err(io(&tmp))?;
            f.sync_all().map_err(io(&tmp))?;
        }
        // A folder in the way would make its rename fail after the others were done.
        for (_, fin) in &temps {
            if fin.is_dir() {
                return Err(io(fin)(std::io::ErrorKind::IsADirectory.into()));
            }
        }
        for (tmp, fin) in &temps {
            std::fs::rename(tmp, fin).map_err(io(fin))?;
        }
        Ok(temps.iter().map(|(_, f)| f.clone()).collect())
    })();
    if result.is_err() {
        for (tmp, _) in &temps {
            let _ = std::fs::remove_file(tmp);
        }
    }
    result
}
