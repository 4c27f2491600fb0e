//! A long trajectory, streamed (`chainacc::analysis::stream`): its CSV, written block by block
//! while it is analysed, equals byte for byte the CSV of the same trajectory analysed in memory
//! (`analyse_trajectory`, every sample at once); the samples kept are those samples exactly and
//! hold the smallest value of every tolerance column of the CSV; summary.json stays bounded; and a
//! failure in the middle of the stream leaves no file behind.

use chainacc::analysis::stream::{FIGURE_BUCKETS, KEPT_SAMPLES};
use chainacc::analysis::{self, trajectory};
use chainacc::config::{LoadedConfig, Source};
use chainacc::report;

const SAMPLES: usize = 300_000;

fn config(samples: usize, to: [f64; 2]) -> LoadedConfig {
    let yaml = format!(
        "robot: {{ urdf: {}/robots/rrr.urdf }}\n\
         allowed: {{ x: 7.5 mm, y: 7.5 mm, z: 12.5 mm }}\n\
         methods: [equal-errors, equal-effects]\n\
         trajectories:\n  - name: AB\n    line: {{ from: [-0.5, 1.5, 1.5], to: [{}, {}, 1.5] }}\n    \
         samples: {samples}\n    seed: [0.26, 0.64, -1.37]\n",
        env!("CARGO_MANIFEST_DIR"),
        to[0],
        to[1]
    );
    LoadedConfig::parse(yaml, Source::File("streaming.yaml".into())).expect("config")
}

#[test]
fn streamed_csv_equals_the_in_memory_one_and_the_kept_samples_hold_the_minima() {
    let cfg = config(SAMPLES, [0.0, 1.5]);
    let (chain, settings) = cfg.resolve().unwrap();
    assert!(analysis::stream::streams(&settings.trajectories[0]));
    let dir = tempfile::tempdir().unwrap();
    let w = report::write_analysis(&chain, &settings, "x", &cfg.text, dir.path()).unwrap();
    let csv = std::fs::read(dir.path().join("AB.csv")).unwrap();
    let streamed = &w.analysis.trajectories[0];
    assert_eq!(streamed.samples_total, SAMPLES);
    assert_eq!(streamed.samples_kept, streamed.samples.len());
    assert!(streamed.reduced());

    // The same trajectory, every sample in memory (the path short trajectories take).
    let full =
        trajectory::analyse_trajectory(&chain, &settings.trajectories[0], &settings).unwrap();
    assert_eq!(full.samples.len(), SAMPLES);
    let mut whole = analysis::Analysis::head(&chain, &settings);
    let in_memory_csv = report::trajectory_csv(&whole, &full).unwrap();
    assert!(
        csv == in_memory_csv,
        "the streamed CSV differs from the in-memory one"
    );
    let text = String::from_utf8(csv).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), SAMPLES + 1, "a header and a row per sample");

    // The kept samples are the in-memory samples of the same index, in path order.
    let mut prev = None;
    for s in &streamed.samples {
        assert!(prev.is_none_or(|p| p < s.index));
        prev = Some(s.index);
        assert_eq!(
            serde_json::to_value(s).unwrap(),
            serde_json::to_value(&full.samples[s.index]).unwrap()
        );
    }
    assert_eq!(streamed.samples[0].index, 0);
    assert_eq!(streamed.samples.last().unwrap().index, SAMPLES - 1);
    // Evenly spaced samples, plus at most a minimum and a maximum per quantity and bucket.
    let quantities = 3 + 2 * 4 * 3 + 1;
    assert!(streamed.samples_kept >= KEPT_SAMPLES);
    assert!(streamed.samples_kept <= KEPT_SAMPLES + 1 + 2 * quantities * FIGURE_BUCKETS + 4);

    // The smallest value of each tolerance column, found by scanning the CSV, is at a kept row.
    let header: Vec<&str> = lines[0].split(',').collect();
    let rows: Vec<Vec<&str>> = lines[1..].iter().map(|l| l.split(',').collect()).collect();
    let kept: Vec<usize> = streamed.samples.iter().map(|s| s.index).collect();
    let tol_columns: Vec<usize> = (0..header.len())
        .filter(|&c| header[c].starts_with("tol_"))
        .collect();
    assert_eq!(tol_columns.len(), 2 * 4 * 3);
    let mut checked = 0;
    for &c in &tol_columns {
        // A joint unconstrained along the whole path has an empty column.
        let Some((k_min, v_min)) = rows
            .iter()
            .enumerate()
            .filter(|(_, r)| !r[c].is_empty())
            .map(|(k, r)| (k, r[c].parse::<f64>().unwrap()))
            .min_by(|a, b| a.1.total_cmp(&b.1))
        else {
            continue;
        };
        checked += 1;
        assert!(
            kept.iter().any(|&k| rows[k][c] == rows[k_min][c]),
            "{}: the smallest value {v_min} (row {k_min}) is at no kept sample",
            header[c]
        );
    }
    assert!(checked >= 2 * 4 * 3 - 3, "{checked} columns with values");

    // The report and the warnings are those of the in-memory analysis.
    assert_eq!(streamed.warnings, full.warnings);
    assert_eq!(streamed.largest_step, full.largest_step);
    assert_eq!(streamed.conditioning, full.conditioning);
    whole.trajectories.push(full);
    let (a, b) = (
        report::summary(&w.analysis, "x"),
        report::summary(&whole, "x"),
    );
    let smallest = |s: &str| -> Vec<String> {
        s.lines()
            .filter(|l| !l.starts_with("note:"))
            .filter(|l| l.contains("smallest") || l.contains("condition number"))
            .map(String::from)
            .collect()
    };
    assert!(!smallest(&a).is_empty());
    assert_eq!(smallest(&a), smallest(&b));
    assert!(a.contains("AB.csv holds every sample"));

    // summary.json holds the kept samples only: bounded, whatever the trajectory's length.
    let json = std::fs::read(dir.path().join("summary.json")).unwrap();
    let v: serde_json::Value = serde_json::from_slice(&json).unwrap();
    let t = &v["analysis"]["trajectories"][0];
    assert_eq!(t["samples_total"], SAMPLES);
    assert_eq!(t["samples_kept"], streamed.samples_kept);
    assert_eq!(
        t["samples"].as_array().unwrap().len(),
        streamed.samples_kept
    );
    let per_sample = serde_json::to_vec_pretty(&streamed.samples[0])
        .unwrap()
        .len();
    // (deeper indentation in the document than alone: at most three times as long)
    assert!(json.len() < 3 * streamed.samples_kept * per_sample + 1_000_000);
    assert!(
        json.len() * 20 < SAMPLES * per_sample,
        "not bounded by the kept samples"
    );
    // Every file of the folder is final: none is left under a temporary name.
    for e in std::fs::read_dir(dir.path()).unwrap() {
        let name = e.unwrap().file_name().into_string().unwrap();
        assert!(!name.starts_with('.'), "{name} left behind");
    }
    assert!(w.paths.contains(&dir.path().join("AB.csv")));
}

#[test]
fn a_failure_in_the_middle_of_the_stream_leaves_no_file() {
    // The line leaves the reach of the arm after about 19,000 samples (a few blocks streamed).
    let cfg = config(20_000, [-0.5, 1.58]);
    let (chain, settings) = cfg.resolve().unwrap();
    assert!(analysis::stream::streams(&settings.trajectories[0]));
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("AB.csv"), "old\n").unwrap();
    let fresh = dir.path().join("new");
    let msg = match report::write_analysis(&chain, &settings, "x", &cfg.text, dir.path()) {
        Ok(_) => panic!("the analysis should fail"),
        Err(e) => e.to_string(),
    };
    assert!(msg.contains("trajectory 'AB': sample "), "{msg}");
    let sample: usize = msg
        .split("sample ")
        .nth(1)
        .and_then(|r| r.split(' ').next())
        .and_then(|k| k.parse().ok())
        .unwrap();
    assert!(
        sample > 10_000,
        "the failure comes after some blocks: {msg}"
    );
    let names: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    assert_eq!(names, ["AB.csv"], "only the old file is left");
    assert_eq!(std::fs::read(dir.path().join("AB.csv")).unwrap(), b"old\n");
    // Into a folder that does not exist yet: it is not left behind.
    assert!(report::write_analysis(&chain, &settings, "x", &cfg.text, &fresh).is_err());
    assert!(!fresh.exists(), "a failed analysis left its output folder");
}

#[test]
fn above_the_limits_is_a_clear_error() {
    let cfg = config(analysis::settings::MAX_TRAJECTORY_SAMPLES + 1, [0.0, 1.5]);
    let e = cfg.analyze().unwrap_err().to_string();
    assert!(e.contains("samples must be at most 10000000"), "{e}");
}
