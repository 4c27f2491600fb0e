//! Checks of a streamed trajectory against the same trajectory analysed in memory.

use chainacc::analysis::settings::Settings;
use chainacc::analysis::stream::FIGURE_BUCKETS;
use chainacc::analysis::{self, Sample, TrajectoryAnalysis, trajectory};
use chainacc::config::LoadedConfig;
use chainacc::model::Chain;
use chainacc::report::{self, Written};

/// The one trajectory of a config, streamed into a folder as `chainacc analyze` writes it, and
/// the same trajectory analysed with every sample in memory (the path short trajectories take).
pub struct StreamedAndHeld {
    pub chain: Chain,
    pub settings: Settings,
    /// The folder the streamed analysis wrote.
    pub dir: tempfile::TempDir,
    pub written: Written,
    pub full: TrajectoryAnalysis,
}

impl StreamedAndHeld {
    /// The streamed trajectory (its kept samples only).
    pub fn streamed(&self) -> &TrajectoryAnalysis {
        &self.written.analysis.trajectories[0]
    }

    /// The analysis with the trajectory held in memory (every sample), as the short path builds
    /// it (for its output files).
    pub fn whole(&self) -> analysis::Analysis {
        analysis::Analysis {
            trajectories: vec![self.full.clone()],
            ..analysis::Analysis::head(&self.chain, &self.settings)
        }
    }
}

/// Analyses the one trajectory of `cfg` (of `samples` samples) both ways; checks that it streams,
/// that the streamed one keeps under a quarter of its samples and the held one every sample.
pub fn stream_and_hold(cfg: &LoadedConfig, samples: usize) -> StreamedAndHeld {
    stream_and_hold_keeping(cfg, samples, samples / 4)
}

/// As [`stream_and_hold`], the streamed trajectory keeping fewer than `kept_below` samples.
pub fn stream_and_hold_keeping(
    cfg: &LoadedConfig,
    samples: usize,
    kept_below: usize,
) -> StreamedAndHeld {
    let (chain, settings) = cfg.resolve().unwrap();
    let spec = &settings.trajectories[0];
    assert!(analysis::stream::streams(spec));
    let dir = tempfile::tempdir().unwrap();
    let written = report::write_analysis(&chain, &settings, "x", &cfg.text, dir.path()).unwrap();
    let streamed = &written.analysis.trajectories[0];
    assert_eq!(streamed.samples_total, samples);
    assert!(streamed.reduced());
    assert!(
        streamed.samples_kept < kept_below,
        "{}",
        streamed.samples_kept
    );
    let full = trajectory::analyse_trajectory(&chain, spec, &settings).unwrap();
    assert_eq!(full.samples.len(), samples);
    StreamedAndHeld {
        chain,
        settings,
        dir,
        written,
        full,
    }
}

/// Every kept sample of `streamed` is the sample of the same index of `full` (compared as JSON:
/// every field), in path order, and passes `each`; returns the kept indices.
pub fn kept_samples_equal(
    streamed: &TrajectoryAnalysis,
    full: &TrajectoryAnalysis,
    each: impl Fn(&Sample) -> bool,
) -> Vec<usize> {
    let mut prev = None;
    for s in &streamed.samples {
        assert!(
            prev.is_none_or(|p| p < s.index),
            "sample {} out of order",
            s.index
        );
        prev = Some(s.index);
        assert!(each(s), "sample {}", s.index);
        assert_eq!(
            serde_json::to_value(s).unwrap(),
            serde_json::to_value(&full.samples[s.index]).unwrap(),
            "sample {}",
            s.index
        );
    }
    streamed.samples.iter().map(|s| s.index).collect()
}

/// The rows of a CSV text (header first), split at commas (numbers only, or text without commas).
pub fn table(text: &[u8]) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::str::from_utf8(text).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    (header, rows)
}

/// The contents of file `name` among `files` (as [`report::output_files`] returns them).
pub fn file<'a>(files: &'a [(String, Vec<u8>)], name: &str) -> &'a [u8] {
    &files.iter().find(|(n, _)| n == name).expect(name).1
}

/// Each of the columns `plotted` of a per-sample CSV (`rows[k]` the row of sample `k`) has its
/// smallest and its largest value at a `kept` sample, over the whole path and within each of the
/// figure's stretches (`FIGURE_BUCKETS` equal ones).
pub fn stretch_extremes_kept(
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
                    .map(|k| (k, rows[k][c].parse::<f64>().unwrap()))
            };
            let lo = values().min_by(|a, b| a.1.total_cmp(&b.1)).unwrap();
            let hi = values().max_by(|a, b| a.1.total_cmp(&b.1)).unwrap();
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
pub fn first_extremes(values: &[f64]) -> (usize, usize) {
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
pub fn pose_error_columns(header: &[String]) -> Vec<usize> {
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
