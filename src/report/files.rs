//! The output files of `chainacc analyze`: CSV, JSON, and writing them all or none.

use super::tables::{Ctx, ctx};
use crate::analysis::{Analysis, PointAnalysis, TrajectoryAnalysis};
use crate::error::{Error, Result};
use crate::tolerance::JointTolerance;
use std::path::{Path, PathBuf};

/// The CSV of one trajectory: path parameter, tool point, joints, every per-axis tolerance, the
/// Jacobian condition number (empty where it is undefined), and for a timed trajectory (last)
/// the time, the joint rates and accelerations and the tool's velocity and acceleration.
pub fn trajectory_csv(a: &Analysis, t: &TrajectoryAnalysis) -> Result<Vec<u8>> {
    let c = ctx(a);
    let n = a.chain.joints.len();
    let lu = c.lu();
    let unit = |j: usize| if c.rot[j] { c.u.angle_label() } else { lu };
    let axes: Vec<&str> = a
        .allowed_rows
        .iter()
        .map(|r| r.name())
        .chain(["all"])
        .collect();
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
        for axis in &axes {
            h.extend(
                (0..n)
                    .map(|j| format!("tol_{}_{axis}_{}_{}", m.name(), a.chain.joints[j], unit(j))),
            );
        }
    }
    // Whole-box and proven tolerances when the analysis certified every sample.
    let certified: Vec<bool> = (0..a.methods.len())
        .map(|mi| {
            t.samples
                .iter()
                .all(|s| s.certified.get(mi).is_some_and(|c| c.is_some()))
        })
        .collect();
    for (mi, m) in a.methods.iter().enumerate() {
        if !certified[mi] {
            continue;
        }
        for kind in ["wholebox", "proven"] {
            for axis in &axes {
                h.extend((0..n).map(|j| {
                    format!(
                        "{kind}_{}_{axis}_{}_{}",
                        m.name(),
                        a.chain.joints[j],
                        unit(j)
                    )
                }));
            }
        }
    }
    // Last, so that the columns before it keep their places; empty when undefined (rank < 3).
    h.push("condition_number".into());
    // A timed trajectory's motion after everything an untimed one has.
    let timed = t.samples.iter().all(|s| s.motion.is_some());
    if timed {
        h.extend(motion_header(&c));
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
        for (mi, cert) in s.certified.iter().enumerate() {
            let Some(cert) = cert.as_ref().filter(|_| certified[mi]) else {
                continue;
            };
            for pick in [
                |x: &crate::tolerance::certify::Scales| x.sampled,
                |x: &crate::tolerance::certify::Scales| x.proven,
            ] {
                for scales in cert.axes.iter().chain([&cert.all]) {
                    let scale = pick(scales);
                    r.extend(cert.shape.iter().enumerate().map(|(j, &w)| {
                        if scale.is_finite() {
                            csv_tol(&c, j, JointTolerance::Limited(scale * w))
                        } else {
                            String::new()
                        }
                    }));
                }
            }
        }
        r.push(
            s.tolerances
                .first()
                .and_then(|t| t.conditioning.condition_number)
                .map_or(String::new(), |k| k.to_string()),
        );
        if let Some(m) = s.motion.as_ref().filter(|_| timed) {
            r.extend(motion_cells(&c, m));
        }
        w.write_record(&r).map_err(csv_err)?;
    }
    w.into_inner()
        .map_err(|e| Error::InvalidInput(format!("CSV: {e}")))
}

/// The motion columns of a timed trajectory: `t_s`, the joint rates `qd_<joint>_<unit>` and
/// accelerations `qdd_...`, the tool point's velocity `vx vy vz` and the angular velocity
/// `wx wy wz`, the tool point's acceleration `ax ay az` and the angular acceleration
/// `alphax alphay alphaz` (base axes, display units).
fn motion_header(c: &Ctx) -> Vec<String> {
    let u = &c.u;
    let mut h = vec!["t_s".to_string()];
    for (prefix, order) in [("qd", 1), ("qdd", 2)] {
        h.extend(
            (0..c.n())
                .map(|j| format!("{prefix}_{}_{}", c.names[j], u.rate_label(c.rot[j], order))),
        );
    }
    for (name, unit) in [
        ("v", u.speed_label()),
        ("w", u.angular_speed_label()),
        ("a", u.acceleration_label()),
        ("alpha", u.angular_acceleration_label()),
    ] {
        h.extend(["x", "y", "z"].map(|axis| format!("{name}{axis}_{unit}")));
    }
    h
}

/// The motion cells of one sample, in the order of [`motion_header`].
fn motion_cells(c: &Ctx, m: &crate::analysis::SampleMotion) -> Vec<String> {
    let mut r = vec![format!("{:.6}", m.t)];
    r.extend(
        m.qd.iter()
            .chain(&m.qdd)
            .enumerate()
            .map(|(i, &v)| c.q(i % c.n(), v)),
    );
    let angle = |v: f64| format!("{:.*}", super::angle_decimals(&c.u), c.u.angle(v));
    let tool = &m.tool;
    r.extend(tool.velocity.iter().map(|&v| c.len(v)));
    r.extend(tool.angular_velocity.iter().map(|&v| angle(v)));
    r.extend(tool.acceleration.iter().map(|&v| c.len(v)));
    r.extend(tool.angular_acceleration.iter().map(|&v| angle(v)));
    r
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
    // With orientation rows the values have two units: two columns say which.
    let mixed = a.allowed.has_orientation();
    let mut h = vec!["method".to_string(), "errors_of".into(), "axis".into()];
    h.extend((0..n).map(|j| format!("sign_{}", a.chain.joints[j])));
    h.extend((0..n).map(|j| format!("{}_{}", a.chain.joints[j], unit(j))));
    if mixed {
        h.extend(
            [
                "value",
                "lower",
                "upper",
                "inside",
                "excess",
                "value_unit",
                "excess_unit",
            ]
            .map(String::from),
        );
    } else {
        h.extend([
            format!("value_{lu}"),
            format!("lower_{lu}"),
            format!("upper_{lu}"),
            "inside".into(),
            "excess_m".into(),
        ]);
    }
    w.write_record(&h).map_err(csv_err)?;
    let q = &p.branches[p.chosen].q;
    for m in &p.results {
        let tables = m
            .corners
            .iter()
            .map(|t| (t.axis.name(), t))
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
                    c.row_value(t.axis, corner.value),
                    c.row_value(t.axis, t.lower),
                    c.row_value(t.axis, t.upper),
                    corner.inside.to_string(),
                ]);
                r.push(format!("{:.3e}", corner.excess));
                if mixed {
                    r.push(c.row_unit(t.axis).to_string());
                    r.push(t.axis.unit().to_string());
                }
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
        "schema_version": super::SCHEMA_VERSION,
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
///
/// The JSON summary, a corner table per point, a CSV and two figures (PNG and SVG) per trajectory,
/// the motion figure of each timed trajectory, and the HTML report.
///
/// # Example
/// A config with one point and one short trajectory (cheap to analyse):
/// ```
/// use chainacc::config::{LoadedConfig, Source};
/// let yaml = "robot: { urdf: ../robots/rrr.urdf }\n\
///             allowed: { x: 7.5 mm, y: 7.5 mm, z: 12.5 mm }\n\
///             points: [{ name: P0, position: [-0.25, 1.5, 1.5] }]\n\
///             trajectories: [{ name: AB, line: { from: [-0.5, 1.5, 1.5], to: [0, 1.5, 1.5] }, samples: 3 }]\n";
/// let cfg = LoadedConfig::parse(yaml.into(), Source::File("configs/x.yaml".into())).unwrap();
/// let a = cfg.analyze().unwrap();
/// let files = chainacc::report::output_files(&a, &cfg.name(), &cfg.text).unwrap();
/// let names: Vec<&str> = files.iter().map(|(name, _)| name.as_str()).collect();
/// assert_eq!(names, ["summary.json", "P0_corners.csv", "AB.csv", "AB_joints.png", "AB_joints.svg",
///                    "AB_tolerances.png", "AB_tolerances.svg", "report.html"]);
/// ```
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
    // The turning values (eq. 58) of trajectories with geometric errors.
    for t in &a.trajectories {
        if !t.turning.is_empty() {
            files.push((
                format!("{}_turning.csv", t.name),
                super::turning::turning_csv(t)?,
            ));
        }
    }
    // The per-sample velocity and acceleration errors (eq. 57): linear, worst case and RSS.
    for t in &a.trajectories {
        if let Some(csv) = super::motion_errors::trajectory_csv(t)? {
            files.push((format!("{}_motion_errors.csv", t.name), csv));
        }
    }
    // The allowed joint-rate errors (inverse at velocity level) of timed trajectories.
    for t in &a.trajectories {
        if !t.rate_minima.is_empty() {
            let c = super::tables::ctx(a);
            files.push((
                format!("{}_rates.csv", t.name),
                super::turning::rates_csv(&c, t)?,
            ));
        }
    }
    let figures = crate::report::plot::all_figures(a)?;
    for f in &figures {
        for (kind, r) in [("joints", &f.joints), ("tolerances", &f.tolerances)] {
            files.push((format!("{}_{kind}.png", f.name), r.png.clone()));
            files.push((format!("{}_{kind}.svg", f.name), r.svg.clone().into_bytes()));
        }
    }
    // The motion figures of timed trajectories after the others.
    for f in &figures {
        if let Some(r) = &f.motion {
            files.push((format!("{}_motion.png", f.name), r.png.clone()));
            files.push((format!("{}_motion.svg", f.name), r.svg.clone().into_bytes()));
        }
    }
    files.extend(super::geometric::files(a)?);
    // The motion-error figures (eq. 57) of timed trajectories with geometric errors.
    for t in &a.trajectories {
        if let Some(f) = crate::report::plot::motion_error_figure(a, t) {
            let r = f.render()?;
            files.push((format!("{}_motion_errors.png", t.name), r.png));
            files.push((format!("{}_motion_errors.svg", t.name), r.svg.into_bytes()));
        }
    }
    files.extend(super::torques::files(a)?);
    files.push((
        "report.html".to_string(),
        super::html::report_html(a, config_name, config_text, &figures).into_bytes(),
    ));
    Ok(files)
}

/// Writes every file into `dir` so that a failure leaves no partial file: each is written to a
/// temporary name in `dir` first, and only when all are complete are they renamed into place.
/// A run killed while writing can leave its temporary files (`.NAME.tmp-PID`); the next call
/// removes those of the names it writes, and a run killed while renaming leaves some files from
/// the old run and some from the new, each of them complete.
///
/// # Returns
/// The paths written.
///
/// # Example
/// ```
/// let dir = tempfile::tempdir().unwrap();
/// let files = vec![("a.txt".to_string(), b"one".to_vec()), ("b.csv".to_string(), b"x,y\n".to_vec())];
/// let written = chainacc::report::write_atomically(dir.path(), &files).unwrap();
/// assert_eq!(written, [dir.path().join("a.txt"), dir.path().join("b.csv")]);
/// assert_eq!(std::fs::read(&written[1]).unwrap(), b"x,y\n");
/// // No temporary file is left behind.
/// assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 2);
/// ```
pub fn write_atomically(dir: &Path, files: &[(String, Vec<u8>)]) -> Result<Vec<PathBuf>> {
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| Error::Io { path, source }
    };
    std::fs::create_dir_all(dir).map_err(io(dir))?;
    remove_stale_temporaries(dir, files);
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

/// Removes the temporary files that a killed run (SIGKILL, power loss) left in `dir`: the names
/// [`write_atomically`] gives them, `.NAME.tmp-PID` for a NAME about to be written, from a process
/// that no longer runs (on Linux, no `/proc/PID`; elsewhere, untouched for ten minutes). Other
/// files are never touched, and failures are ignored: a stale temporary file is only clutter.
fn remove_stale_temporaries(dir: &Path, files: &[(String, Vec<u8>)]) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let own = std::process::id().to_string();
    for entry in entries.flatten() {
        let name = entry.file_name();
        let Some(name) = name.to_str() else {
            continue;
        };
        let Some((stem, pid)) = name.strip_prefix('.').and_then(|n| n.rsplit_once(".tmp-")) else {
            continue;
        };
        if pid.is_empty()
            || !pid.bytes().all(|b| b.is_ascii_digit())
            || pid == own
            || !files.iter().any(|(f, _)| f == stem)
        {
            continue;
        }
        let gone = if Path::new("/proc/self").exists() {
            !Path::new("/proc").join(pid).exists()
        } else {
            entry
                .metadata()
                .and_then(|m| m.modified())
                .ok()
                .and_then(|t| t.elapsed().ok())
                .is_some_and(|age| age.as_secs() > 600)
        };
        if gone && entry.file_type().is_ok_and(|t| t.is_file()) {
            let _ = std::fs::remove_file(entry.path());
        }
    }
}
