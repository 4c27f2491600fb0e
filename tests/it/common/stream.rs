//! Helpers for the tests of long trajectories (analysed block by block, keeping only some
//! samples): the analysis written into a folder as `chainacc analyze` writes it, its CSV files
//! read back, and the plain scans of the kernels they are compared with.

use chainacc::analysis::settings::{Settings, TrajectorySpec};
use chainacc::analysis::stream::FIGURE_BUCKETS;
use chainacc::analysis::{Sample, TrajectoryAnalysis};
use chainacc::config::LoadedConfig;
use chainacc::kinematics::trajectory::{self, PathPoint, PathSpec};
use chainacc::model::Chain;
use chainacc::report;

/// The one trajectory of a config, analysed and written into a folder as `chainacc analyze`
/// writes it (its per-sample CSV files streamed while it is analysed).
pub(crate) struct Run {
    pub chain: Chain,
    pub settings: Settings,
    /// The folder written.
    pub dir: tempfile::TempDir,
    pub written: report::Written,
}

impl Run {
    /// The trajectory (its kept samples only).
    pub(crate) fn trajectory(&self) -> &TrajectoryAnalysis {
        &self.written.analysis.trajectories[0]
    }

    /// The trajectory's settings.
    pub(crate) fn spec(&self) -> &TrajectorySpec {
        &self.settings.trajectories[0]
    }

    /// The contents of file `name` of the folder.
    pub(crate) fn read(&self, name: &str) -> Vec<u8> {
        std::fs::read(self.dir.path().join(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
    }

    /// The indices of the kept samples.
    pub(crate) fn kept(&self) -> Vec<usize> {
        self.trajectory().samples.iter().map(|s| s.index).collect()
    }
}

/// Analyses the one trajectory of `cfg` (of `samples` samples) into a new folder; checks that
/// it keeps some of its samples only (fewer than `kept_below`), in path order, the first and the
/// last among them, that its per-sample CSV files were streamed (not built in memory) and that
/// no file is left under a temporary name.
pub(crate) fn write(cfg: &LoadedConfig, samples: usize, kept_below: usize) -> Run {
    let (chain, settings) = cfg.resolve().unwrap();
    assert!(chainacc::analysis::stream::streams(
        &settings.trajectories[0]
    ));
    let dir = tempfile::tempdir().unwrap();
    let written = report::write_analysis(&chain, &settings, "x", &cfg.text, dir.path()).unwrap();
    let run = Run {
        chain,
        settings,
        dir,
        written,
    };
    let t = run.trajectory();
    assert_eq!(t.samples_total, samples);
    assert_eq!(t.samples_kept, t.samples.len());
    assert!(t.reduced());
    assert!(t.samples_kept < kept_below, "{} kept", t.samples_kept);
    let kept = run.kept();
    assert!(
        kept.windows(2).all(|w| w[0] < w[1]),
        "kept samples out of order"
    );
    assert_eq!((kept[0], *kept.last().unwrap()), (0, samples - 1));
    let name = format!("{}.csv", t.name);
    assert!(run.written.files.iter().all(|(n, _)| *n != name));
    assert!(run.written.paths.contains(&run.dir.path().join(&name)));
    for e in std::fs::read_dir(run.dir.path()).unwrap() {
        let name = e.unwrap().file_name().into_string().unwrap();
        assert!(!name.starts_with('.'), "{name} left behind");
    }
    run
}

/// The joint values of every sample of `spec` from the kinematics alone: the whole path followed
/// at once (`trajectory::follow`, IK warm-started sample after sample), or a joint path's given
/// values; with the waypoints' path parameters and tool-point targets.
pub(crate) fn joints_along(
    chain: &Chain,
    spec: &TrajectorySpec,
    settings: &Settings,
) -> Vec<Vec<f64>> {
    let waypoints = trajectory::sample(&spec.path, spec.samples).unwrap();
    match &spec.path {
        PathSpec::Cartesian(_) => {
            let targets: Vec<nalgebra::Vector3<f64>> = waypoints
                .iter()
                .map(|w| match &w.at {
                    PathPoint::Position(p) => *p,
                    PathPoint::Joints(_) => unreachable!("a tool-point path"),
                })
                .collect();
            trajectory::follow(chain, &targets, &spec.choice, &settings.ik)
                .unwrap()
                .into_iter()
                .map(|s| s.q)
                .collect()
        }
        PathSpec::Joint(_) => waypoints
            .into_iter()
            .map(|w| match w.at {
                PathPoint::Joints(q) => q,
                PathPoint::Position(_) => unreachable!("a joint path"),
            })
            .collect(),
    }
}

/// Asserts that `a` is `b` to `rel` relative to the larger of `|b|` and `floor`.
#[track_caller]
pub(crate) fn assert_near(a: f64, b: f64, rel: f64, floor: f64, what: &str) {
    assert!(
        (a - b).abs() <= rel * b.abs().max(floor),
        "{what}: {a} vs {b} (relative {rel})"
    );
}

/// The rows of a CSV text (header first), split at commas (numbers only, or text without commas).
pub(crate) fn table(text: &[u8]) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::str::from_utf8(text).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    (header, rows)
}

/// The position of column `name` in `header`.
#[track_caller]
pub(crate) fn column(header: &[String], name: &str) -> usize {
    header.iter().position(|h| h == name).expect(name)
}

/// The contents of file `name` among `files` (as [`report::output_files`] returns them).
pub(crate) fn file<'a>(files: &'a [(String, Vec<u8>)], name: &str) -> &'a [u8] {
    &files.iter().find(|(n, _)| n == name).expect(name).1
}

/// Each of the columns `plotted` of a per-sample CSV (`rows[k]` the row of sample `k`) has its
/// smallest and its largest value at a `kept` sample, over the whole path and within each of the
/// figure's stretches (`FIGURE_BUCKETS` equal ones).
pub(crate) fn stretch_extremes_kept(
    header: &[String],
    rows: &[Vec<String>],
    plotted: &[usize],
    kept: &[usize],
) {
    let samples = rows.len();
    let bucket = samples.div_ceil(FIGURE_BUCKETS);
    let stretches: Vec<std::ops::Range<usize>> = std::iter::once(0..samples)
        .chain(
            (0..samples)
                .step_by(bucket)
                .map(|b| b..(b + bucket).min(samples)),
        )
        .collect();
    for &c in plotted {
        for range in &stretches {
            let values = || {
                range
                    .clone()
                    .filter(|&k| !rows[k][c].is_empty())
                    .map(|k| (k, rows[k][c].parse::<f64>().unwrap()))
            };
            let (Some(lo), Some(hi)) = (
                values().min_by(|a, b| a.1.total_cmp(&b.1)),
                values().max_by(|a, b| a.1.total_cmp(&b.1)),
            ) else {
                continue;
            };
            for (k, v) in [lo, hi] {
                assert!(
                    kept.iter()
                        .any(|&i| range.contains(&i) && rows[i][c] == rows[k][c]),
                    "{}: the extreme {v} (row {k}) of rows {range:?} is at no kept sample",
                    header[c]
                );
            }
        }
    }
}

/// The samples of the first largest and the first smallest of `values` (the turning values'
/// rule, found by a plain scan).
pub(crate) fn first_extremes(values: &[f64]) -> (usize, usize) {
    let (mut hi, mut lo) = (0, 0);
    for k in 1..values.len() {
        if values[k] > values[hi] {
            hi = k;
        }
        if values[k] < values[lo] {
            lo = k;
        }
    }
    (hi, lo)
}

/// The columns of a `_geometric.csv` header the pose-error figure plots: the signed first-order
/// components `linear_d..` and the bounds (worst case, 3 sigma, exact).
pub(crate) fn pose_error_columns(header: &[String]) -> Vec<usize> {
    header
        .iter()
        .enumerate()
        .filter(|(_, h)| {
            h.starts_with("linear_d") && !h.contains("norm")
                || ["worstcase_norm", "threesigma_norm", "exact_norm"]
                    .iter()
                    .any(|p| h.starts_with(p))
        })
        .map(|(c, _)| c)
        .collect()
}

/// The sample of index `index` among the kept ones.
#[track_caller]
pub(crate) fn kept_sample(t: &TrajectoryAnalysis, index: usize) -> &Sample {
    t.sample(index)
        .unwrap_or_else(|| panic!("sample {index} not kept"))
}
