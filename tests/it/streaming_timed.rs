//! A long timed trajectory, streamed (`chainacc::analysis::stream`): timed once up front, each
//! block given its motion, the motion peaks gathered as running reductions, and on a redundant
//! chain the minimum-norm path integrated block after block. Against the same trajectory analysed
//! in memory (`analyse_trajectory`, every sample at once, the motion peaks found by a scan of
//! every sample): the CSV is byte for byte the same, so are the timing summary and its peaks,
//! every kept sample is the in-memory sample of its index, and every plotted column's smallest
//! and largest value (and each motion magnitude's) is at a kept sample.

use crate::common;
use chainacc::analysis;
use chainacc::config::{LoadedConfig, Source};
use chainacc::kinematics::motion::ToolMotion;
use chainacc::report;

/// An R-R-R line at the tool point's limits, trapezoidal (its cruise is a plateau of the speed:
/// the peak is the first sample of it), and a UR5 (6 joints for a tool point: redundant, the
/// minimum-norm path) through two legs in a given time.
fn rrr(samples: usize) -> LoadedConfig {
    let yaml = format!(
        "robot: {{ urdf: {}/robots/rrr.urdf }}\n\
         allowed: {{ x: 7.5 mm, y: 7.5 mm, z: 12.5 mm }}\n\
         methods: [equal-errors, equal-effects]\n\
         trajectories:\n  - name: AB\n    line: {{ from: [-0.5, 1.5, 1.5], to: [0.0, 1.5, 1.5] }}\n    \
         samples: {samples}\n    seed: [0.26, 0.64, -1.37]\n    \
         timing: {{ speed: 0.25 m/s, acceleration: 0.5 m/s^2, profile: trapezoidal }}\n",
        env!("CARGO_MANIFEST_DIR"),
    );
    LoadedConfig::parse(yaml, Source::File("streaming_timed.yaml".into())).expect("config")
}

fn ur5(samples: usize) -> LoadedConfig {
    let yaml = format!(
        "robot: {{ urdf: {}/robots/ur5.urdf, base: base_link, tip: tool0, tool: {{ xyz: [0, 0, 0.1] }} }}\n\
         allowed: {{ x: 0.5 mm, y: 0.5 mm, z: 0.5 mm }}\n\
         methods: [equal-errors, equal-effects]\n\
         trajectories:\n  - name: T\n    \
         waypoints: [[0.50, -0.10, 0.25], [0.50, 0.10, 0.25], [0.45, 0.10, 0.30]]\n    \
         samples: {samples}\n    \
         seed: [\"0 deg\", \"-90 deg\", \"90 deg\", \"-90 deg\", \"-90 deg\", \"0 deg\"]\n    \
         timing: {{ duration: 2 s, profile: quintic }}\n",
        env!("CARGO_MANIFEST_DIR"),
    );
    LoadedConfig::parse(yaml, Source::File("streaming_timed.yaml".into())).expect("config")
}

/// The motion figure's magnitudes.
const MAGNITUDES: [fn(&ToolMotion) -> f64; 4] = [
    ToolMotion::speed,
    ToolMotion::angular_speed,
    ToolMotion::acceleration_norm,
    ToolMotion::angular_acceleration_norm,
];

/// Streams the one trajectory of `cfg` into a folder (`write_analysis`, as `chainacc analyze`
/// does) and analyses it in memory, and compares the two.
fn streamed_equals_in_memory(cfg: &LoadedConfig, samples: usize, configurations: &str) {
    let both = common::stream::stream_and_hold(cfg, samples);
    let (chain, settings, full) = (&both.chain, &both.settings, &both.full);
    let spec = &settings.trajectories[0];
    let csv = std::fs::read(both.dir.path().join(format!("{}.csv", spec.name))).unwrap();
    let streamed = both.streamed();

    // The same trajectory, every sample in memory (the path short trajectories take).
    let whole = analysis::Analysis::head(chain, settings);
    let in_memory_csv = report::trajectory_csv(&whole, full).unwrap();
    assert!(
        csv == in_memory_csv,
        "the streamed CSV differs from the in-memory one"
    );

    // The timing summary, its peaks (value, sample, time) included.
    let (ts, tf) = (
        streamed.timing.as_ref().unwrap(),
        full.timing.as_ref().unwrap(),
    );
    assert_eq!(ts.configurations, configurations);
    assert_eq!(ts.peaks, tf.peaks);
    assert_eq!(
        serde_json::to_value(ts).unwrap(),
        serde_json::to_value(tf).unwrap()
    );
    assert_eq!(streamed.warnings, full.warnings);
    assert_eq!(streamed.largest_step, full.largest_step);
    assert_eq!(streamed.conditioning, full.conditioning);

    // The kept samples are the in-memory samples of the same index, in path order, with motion.
    let kept = common::stream::kept_samples_equal(streamed, full, |s| s.motion.is_some());
    // The peaks name kept samples.
    for p in [
        ts.peaks.speed,
        ts.peaks.acceleration,
        ts.peaks.angular_speed,
        ts.peaks.angular_acceleration,
    ] {
        assert!(
            kept.contains(&p.sample),
            "peak at sample {} not kept",
            p.sample
        );
    }

    // Every plotted column's smallest and largest value, by a scan of the CSV, is at a kept row:
    // joints, allowed errors, condition number, the tool's velocity and acceleration components.
    let text = String::from_utf8(csv).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), samples + 1);
    let header: Vec<&str> = lines[0].split(',').collect();
    let rows: Vec<Vec<&str>> = lines[1..].iter().map(|l| l.split(',').collect()).collect();
    let n = chain.dof();
    let plotted: Vec<usize> = (0..header.len())
        .filter(|&c| {
            let h = header[c];
            (5..5 + n).contains(&c)
                || h.starts_with("tol_")
                || h == "condition_number"
                || [
                    "vx_", "vy_", "vz_", "wx_", "wy_", "wz_", "ax_", "ay_", "az_", "alpha",
                ]
                .iter()
                .any(|p| h.starts_with(p))
        })
        .collect();
    assert_eq!(plotted.len(), n + 2 * 4 * n + 1 + 12, "{header:?}");
    let mut checked = 0;
    for &c in &plotted {
        let values = || {
            rows.iter()
                .enumerate()
                .filter(|(_, r)| !r[c].is_empty())
                .map(|(k, r)| (k, r[c].parse::<f64>().unwrap()))
        };
        let (Some(lo), Some(hi)) = (
            values().min_by(|a, b| a.1.total_cmp(&b.1)),
            values().max_by(|a, b| a.1.total_cmp(&b.1)),
        ) else {
            continue;
        };
        checked += 1;
        for (k, v) in [lo, hi] {
            assert!(
                kept.iter().any(|&i| rows[i][c] == rows[k][c]),
                "{}: the extreme {v} (row {k}) is at no kept sample",
                header[c]
            );
        }
    }
    // (a joint that does not move the tool point has empty columns: at most one per method and
    // row)
    assert!(
        checked >= plotted.len() - 2 * 4,
        "{checked} columns with values"
    );
    // The magnitudes the motion figure draws: their extremes over every sample are kept ones.
    for f in MAGNITUDES {
        let value = |s: &analysis::Sample| f(&s.motion.as_ref().unwrap().tool);
        let all = || full.samples.iter().map(value);
        let (lo, hi) = (
            all().fold(f64::INFINITY, f64::min),
            all().fold(f64::NEG_INFINITY, f64::max),
        );
        for x in [lo, hi] {
            assert!(
                streamed.samples.iter().any(|s| value(s) == x),
                "a magnitude's extreme {x} is at no kept sample"
            );
        }
    }
}

#[test]
fn a_timed_rrr_line_streams_as_it_runs_in_memory() {
    let samples = 40_000;
    streamed_equals_in_memory(&rrr(samples), samples, "inverse kinematics");
}

#[test]
fn a_timed_redundant_path_streams_its_minimum_norm_path_block_by_block() {
    let samples = 20_000;
    streamed_equals_in_memory(&ur5(samples), samples, "minimum-norm path");
}

/// Whatever a long timed trajectory asks for (dynamics, geometric errors, certification, every
/// branch), it is accepted beyond the 10^5 samples that once had to fit in memory, and streamed.
#[test]
fn every_long_trajectory_is_accepted_and_streamed() {
    let over = rrr(200_001);
    for (top, trajectory) in [
        ("dynamics: {}\n", ""),
        (
            "geometric_errors: { parameters: { joint2.q: 0.01 deg } }\n",
            "",
        ),
        ("certify: true\n", ""),
        ("", "    all_branches: true\n"),
    ] {
        let text = format!("{top}{}{trajectory}", over.text);
        let cfg = LoadedConfig::parse(text, Source::File("x.yaml".into())).unwrap();
        let (chain, settings) = cfg.resolve().unwrap();
        settings
            .check(&chain)
            .unwrap_or_else(|e| panic!("{top}{trajectory}: {e}"));
        let spec = &settings.trajectories[0];
        assert_eq!(spec.samples, 200_001);
        assert!(analysis::stream::streams(spec), "{top}{trajectory}");
    }
}
