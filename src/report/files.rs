//! The output files of `chainacc analyze`: CSV, JSON, and writing them all or none.

use super::tables::ctx;
use crate::analysis::{Analysis, PointAnalysis, TrajectoryAnalysis};
use crate::error::{Error, Result};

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
                r.push(crate::report::number::sci(corner.excess, 3));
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

/// The JSON summary (SI units throughout): pretty-printed, every object's keys in sorted order.
///
/// Written as `serde_json::to_vec_pretty(&json!({..., "analysis": a, ...}))` writes it, byte for
/// byte, but without the JSON tree of every trajectory sample at once: the tree holds the analysis
/// without its samples, and each sample's tree is built, written and dropped in turn (a long
/// trajectory's kept samples are most of the file; their trees would be several times its size).
pub fn summary_json(a: &Analysis, config_name: &str, config_text: &str) -> Result<Vec<u8>> {
    let head = without_samples(a);
    let v = serde_json::json!({
        "schema_version": super::SCHEMA_VERSION,
        "tool": "chainacc",
        "version": env!("CARGO_PKG_VERSION"),
        "config": config_name,
        "units": "SI: lengths in m, angles and revolute joint values in rad, prismatic joint values in m; null tolerance = unconstrained",
        "analysis": head,
        "config_text": config_text,
    });
    let tree = Tree {
        v: &v,
        at: At::Root,
        a,
    };
    serde_json::to_vec_pretty(&tree).map_err(|e| Error::InvalidInput(format!("JSON: {e}")))
}

/// `a` without its trajectories' samples.
fn without_samples(a: &Analysis) -> Analysis {
    Analysis {
        chain: a.chain.clone(),
        allowed: a.allowed.clone(),
        allowed_rows: a.allowed_rows.clone(),
        display: a.display,
        methods: a.methods.clone(),
        joint_scale: a.joint_scale.clone(),
        points: a.points.clone(),
        trajectories: a
            .trajectories
            .iter()
            .map(|t| TrajectoryAnalysis {
                name: t.name.clone(),
                kind: t.kind,
                samples_total: t.samples_total,
                samples_kept: t.samples_kept,
                samples: Vec::new(),
                largest_step: t.largest_step,
                warnings: t.warnings.clone(),
                branch_table: t.branch_table.clone(),
                best_branch: t.best_branch,
                timing: t.timing.clone(),
                turning: t.turning.clone(),
                rate_minima: t.rate_minima.clone(),
                conditioning: t.conditioning.clone(),
            })
            .collect(),
        warnings: a.warnings.clone(),
        dynamics: a.dynamics.clone(),
    }
}

/// Where a node of the summary's tree is: the samples of trajectory `i` are at
/// `analysis.trajectories[i].samples`.
#[derive(Clone, Copy)]
enum At {
    Root,
    Analysis,
    Trajectories,
    Trajectory(usize),
    Other,
}

/// A node of the summary's JSON tree, serialised as it is, except the (empty) samples of each
/// trajectory, which become that trajectory's samples of `a`, each converted to a tree (its keys
/// sorted) on its own.
struct Tree<'a> {
    v: &'a serde_json::Value,
    at: At,
    a: &'a Analysis,
}

impl serde::Serialize for Tree<'_> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        use serde::ser::{SerializeMap, SerializeSeq};
        use serde_json::Value;
        let child = |v, at| Tree { v, at, a: self.a };
        match self.v {
            Value::Object(map) => {
                let mut m = s.serialize_map(Some(map.len()))?;
                for (k, v) in map {
                    match (self.at, k.as_str()) {
                        (At::Trajectory(i), "samples") => {
                            m.serialize_entry(k, &Samples(&self.a.trajectories[i].samples))?;
                        }
                        (At::Root, "analysis") => m.serialize_entry(k, &child(v, At::Analysis))?,
                        (At::Analysis, "trajectories") => {
                            m.serialize_entry(k, &child(v, At::Trajectories))?;
                        }
                        _ => m.serialize_entry(k, &child(v, At::Other))?,
                    }
                }
                m.end()
            }
            Value::Array(list) => {
                let mut q = s.serialize_seq(Some(list.len()))?;
                for (i, v) in list.iter().enumerate() {
                    let at = match self.at {
                        At::Trajectories => At::Trajectory(i),
                        _ => At::Other,
                    };
                    q.serialize_element(&child(v, at))?;
                }
                q.end()
            }
            leaf => leaf.serialize(s),
        }
    }
}

/// The samples of a trajectory, each as its own sorted JSON tree.
struct Samples<'a>(&'a [crate::analysis::Sample]);

impl serde::Serialize for Samples<'_> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        use serde::ser::{Error as _, SerializeSeq};
        let mut q = s.serialize_seq(Some(self.0.len()))?;
        for sample in self.0 {
            let v = serde_json::to_value(sample).map_err(S::Error::custom)?;
            q.serialize_element(&v)?;
        }
        q.end()
    }
}

/// Every output file of an analysis: `(file name, contents)`.
///
/// The JSON summary, a corner table per point, a CSV (except for a streamed trajectory, whose CSV,
/// `_geometric.csv`, `_motion_errors.csv`, `_rates.csv` and `_torques.csv`
/// [`super::write_analysis`] writes while it is analysed) and two figures (PNG and SVG) per
/// trajectory, the motion figure of each timed trajectory, and the HTML report.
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
    // A streamed trajectory's CSV is written while it is analysed (write_analysis).
    for t in a.trajectories.iter().filter(|t| !t.reduced()) {
        files.push((format!("{}.csv", t.name), super::trajectory_csv(a, t)?));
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
    // The per-sample velocity and acceleration errors (eq. 57): linear, worst case and RSS (a
    // streamed trajectory's written while it is analysed, as the two below).
    for t in a.trajectories.iter().filter(|t| !t.reduced()) {
        if let Some(csv) = super::motion_errors::trajectory_csv(t)? {
            files.push((format!("{}_motion_errors.csv", t.name), csv));
        }
    }
    // The allowed joint-rate errors (inverse at velocity level) of timed trajectories.
    for t in a.trajectories.iter().filter(|t| !t.reduced()) {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::LoadedConfig;

    /// The summary written sample by sample is the one of the whole tree, byte for byte: on the
    /// bundled configs (points, timed trajectories, geometric errors, dynamics).
    #[test]
    fn summary_equals_the_whole_tree_written_at_once() {
        for config in [
            "configs/rrr.yaml",
            "configs/ur5.yaml",
            "configs/puma560.yaml",
        ] {
            let cfg = LoadedConfig::from_file(config).unwrap();
            let text = cfg.text.clone();
            let a = cfg.analyze().unwrap();
            assert!(
                a.trajectories.iter().any(|t| !t.samples.is_empty()),
                "{config}"
            );
            let whole = serde_json::json!({
                "schema_version": super::super::SCHEMA_VERSION,
                "tool": "chainacc",
                "version": env!("CARGO_PKG_VERSION"),
                "config": "c",
                "units": "SI: lengths in m, angles and revolute joint values in rad, prismatic joint values in m; null tolerance = unconstrained",
                "analysis": &a,
                "config_text": &text,
            });
            let expected = serde_json::to_vec_pretty(&whole).unwrap();
            assert_eq!(summary_json(&a, "c", &text).unwrap(), expected, "{config}");
        }
    }
}
