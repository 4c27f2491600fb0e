//! A long trajectory (`chainacc::analysis::stream`): its samples computed block by block, its
//! CSV written while it is analysed, a bounded set of samples kept. Checked against the kernels
//! alone (the whole path followed at once by `trajectory::follow`, the tool Jacobian and
//! `tolerance::joint_tolerances` at every sample): every CSV row holds the kernel values of its
//! sample to the printed digits, every kept sample holds them to 1e-12, the kept samples include
//! every extreme of each plotted quantity in each of the figure's stretches, the largest joint
//! step and the conditioning are those of the plain scan; summary.json stays bounded; a short
//! trajectory (one block) keeps every sample; a failure in the middle of the stream leaves no
//! file behind.

use crate::common;
use chainacc::analysis::settings::Settings;
use chainacc::analysis::stream::{FIGURE_BUCKETS, KEPT_SAMPLES};
use chainacc::analysis::{self, Sample};
use chainacc::config::{LoadedConfig, Source};
use chainacc::model::Chain;
use chainacc::tolerance::{self, JointTolerance, Tolerances};
use chainacc::{jacobian, report};
use common::stream::{assert_near, column, joints_along, table};

const SAMPLES: usize = 60_000;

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

/// The kernel values of one sample: its joint values and the allowed errors by each method.
struct Kernel {
    q: Vec<f64>,
    tolerances: Vec<Tolerances>,
}

/// Every sample of the one trajectory of `settings`, from the kernels alone.
fn kernel_scan(chain: &Chain, settings: &Settings) -> Vec<Kernel> {
    joints_along(chain, &settings.trajectories[0], settings)
        .into_iter()
        .map(|q| {
            let jt = jacobian::tool(chain, &q);
            let tolerances = settings
                .methods
                .iter()
                .map(|&m| {
                    tolerance::joint_tolerances(chain, &jt, &settings.allowed, m, None).unwrap()
                })
                .collect();
            Kernel { q, tolerances }
        })
        .collect()
}

/// The allowed errors of `t` in the CSV's order: per method, each row's and then all rows'.
fn tolerance_cells(t: &[Tolerances]) -> Vec<JointTolerance> {
    t.iter()
        .flat_map(|t| {
            t.axes
                .iter()
                .flat_map(|a| a.joints.iter().copied())
                .chain(t.combined.iter().copied())
        })
        .collect()
}

/// Cell `cell` of column `name` holds `v` (SI) to the digits printed (degrees in a `_deg`
/// column); an empty cell is an unconstrained joint.
#[track_caller]
fn assert_cell(name: &str, cell: &str, v: Option<f64>) {
    let Some(v) = v else {
        assert_eq!(cell, "", "{name}");
        return;
    };
    let shown = if name.ends_with("_deg") {
        v.to_degrees()
    } else {
        v
    };
    let digits = cell.split_once('.').map_or(0, |(_, d)| d.len());
    let printed: f64 = cell.parse().unwrap_or_else(|_| panic!("{name}: '{cell}'"));
    assert!(
        (printed - shown).abs() <= 0.5e-6f64.max(0.5 * 10f64.powi(-(digits as i32))) * 1.001,
        "{name}: '{cell}' vs {shown}"
    );
}

/// The kept sample `s` holds the kernel values of its sample to 1e-12.
#[track_caller]
fn assert_kept_is_kernel(s: &Sample, k: &Kernel) {
    common::compare::assert_close(&s.q, &k.q, 1e-12, &format!("q of sample {}", s.index));
    let (a, b) = (
        tolerance_cells(&s.tolerances),
        tolerance_cells(&k.tolerances),
    );
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(&b) {
        match (x.value(), y.value()) {
            (Some(x), Some(y)) => assert_near(x, y, 1e-12, 1e-300, "allowed error"),
            (x, y) => assert_eq!(x, y, "sample {}", s.index),
        }
    }
    let (c, d) = (
        s.tolerances[0].conditioning.condition_number,
        k.tolerances[0].conditioning.condition_number,
    );
    assert_eq!(c.is_some(), d.is_some());
    if let (Some(c), Some(d)) = (c, d) {
        assert_near(c, d, 1e-12, 1.0, "condition number");
    }
}

#[test]
fn a_long_line_writes_every_sample_and_keeps_the_kernel_values_and_every_extreme() {
    let cfg = config(SAMPLES, [0.0, 1.5]);
    let run = common::stream::write(&cfg, SAMPLES, SAMPLES / 10);
    let t = run.trajectory();
    let kernel = kernel_scan(&run.chain, &run.settings);
    let csv = run.read("AB.csv");
    let (header, rows) = table(&csv);
    assert_eq!(rows.len(), SAMPLES, "a row per sample");

    // Every row: u, s, the tool point, the joints, every allowed error and the condition number
    // are the kernel values of its sample (to the digits printed).
    let waypoints = chainacc::kinematics::trajectory::sample(&run.spec().path, SAMPLES).unwrap();
    let q0 = column(&header, "joint1_deg");
    let t0 = q0 + 4;
    let cond = column(&header, "condition_number");
    for (k, (row, kern)) in rows.iter().zip(&kernel).enumerate() {
        let u = waypoints[k].u;
        assert_cell("u", &row[0], Some(u));
        assert_cell("s_m", &row[1], Some(0.5 * u));
        let p = chainacc::fk::tool_point(&run.chain, &kern.q);
        for i in 0..3 {
            assert_cell(&header[2 + i], &row[2 + i], Some(p[i]));
        }
        for j in 0..3 {
            assert_cell(&header[q0 + j], &row[q0 + j], Some(kern.q[j]));
        }
        let cells = tolerance_cells(&kern.tolerances);
        assert_eq!(t0 + cells.len(), cond);
        for (i, c) in cells.iter().enumerate() {
            assert_cell(&header[t0 + i], &row[t0 + i], c.value());
        }
        match kern.tolerances[0].conditioning.condition_number {
            Some(c) => assert_near(row[cond].parse().unwrap(), c, 1e-12, 1.0, "condition"),
            None => assert_eq!(row[cond], ""),
        }
    }

    // Every kept sample holds its kernel values; evenly spaced samples are among them.
    for s in &t.samples {
        assert_kept_is_kernel(s, &kernel[s.index]);
    }
    let kept = run.kept();
    let stride = (SAMPLES - 1).div_ceil(KEPT_SAMPLES - 1);
    assert!((0..SAMPLES).step_by(stride).all(|i| t.sample(i).is_some()));
    // Evenly spaced samples, plus at most a minimum and a maximum per quantity and stretch.
    let quantities = 3 + 2 * 4 * 3 + 1;
    assert!(t.samples_kept >= KEPT_SAMPLES);
    assert!(t.samples_kept <= KEPT_SAMPLES + 1 + 2 * quantities * FIGURE_BUCKETS + 4);

    // The kept samples hold every extreme of the joints, the allowed errors and the condition
    // number, over the path and in each of the figure's stretches (found in the CSV).
    let plotted: Vec<usize> = (q0..q0 + 3).chain(t0..=cond).collect();
    common::stream::stretch_extremes_kept(&header, &rows, &plotted, &kept);

    // The largest step and the conditioning line: those of the plain scan.
    let largest_step = kernel
        .windows(2)
        .flat_map(|w| w[0].q.iter().zip(&w[1].q).map(|(a, b)| (a - b).abs()))
        .fold(0.0, f64::max);
    assert_near(t.largest_step, largest_step, 1e-12, 1e-12, "largest step");
    let conditions: Vec<Option<f64>> = kernel
        .iter()
        .map(|k| k.tolerances[0].conditioning.condition_number)
        .collect();
    let c = &t.conditioning;
    assert_eq!(c.samples, SAMPLES);
    assert_eq!(
        c.rank_deficient,
        conditions.iter().filter(|c| c.is_none()).count()
    );
    let largest = conditions.iter().flatten().copied().fold(0.0, f64::max);
    let (value, s) = c.largest.unwrap();
    assert_near(value, largest, 1e-12, 1.0, "largest condition number");
    let at = c.largest_sample.unwrap();
    assert_near(s, 0.5 * waypoints[at].u, 1e-12, 1.0, "its path length");
    assert!(
        t.sample(at).is_some(),
        "the largest condition number is kept"
    );
    assert!(report::summary(&run.written.analysis, "x").contains("AB.csv holds every sample"));

    // summary.json holds the kept samples only: bounded, whatever the trajectory's length.
    let json = run.read("summary.json");
    let v: serde_json::Value = serde_json::from_slice(&json).unwrap();
    let tj = &v["analysis"]["trajectories"][0];
    assert_eq!(tj["samples_total"], SAMPLES);
    assert_eq!(tj["samples_kept"], t.samples_kept);
    assert_eq!(tj["samples"].as_array().unwrap().len(), t.samples_kept);
    let per_sample = serde_json::to_vec_pretty(&t.samples[0]).unwrap().len();
    // (deeper indentation in the document than alone: at most three times as long)
    assert!(json.len() < 3 * t.samples_kept * per_sample + 1_000_000);
    assert!(
        json.len() * 5 < SAMPLES * per_sample,
        "not bounded by the kept samples"
    );
}

/// A trajectory of at most `KEPT_SAMPLES` samples is one block and keeps every sample, in
/// order, each the kernel values of its sample; its CSV is built from them. One more sample and
/// it keeps only some.
#[test]
fn a_short_trajectory_keeps_every_sample() {
    let cfg = config(KEPT_SAMPLES, [0.0, 1.5]);
    let (chain, settings) = cfg.resolve().unwrap();
    assert!(!analysis::stream::streams(&settings.trajectories[0]));
    let a = analysis::run(&chain, &settings).unwrap();
    let t = &a.trajectories[0];
    assert_eq!(
        (t.samples_total, t.samples_kept),
        (KEPT_SAMPLES, KEPT_SAMPLES)
    );
    assert!(!t.reduced());
    assert!(t.samples.iter().enumerate().all(|(k, s)| s.index == k));
    for (s, k) in t.samples.iter().zip(kernel_scan(&chain, &settings)) {
        assert_kept_is_kernel(s, &k);
    }
    let files = report::output_files(&a, "x", &cfg.text).unwrap();
    let (_, rows) = table(common::stream::file(&files, "AB.csv"));
    assert_eq!(rows.len(), KEPT_SAMPLES);

    let longer = config(KEPT_SAMPLES + 1, [0.0, 1.5]).analyze().unwrap();
    let t = &longer.trajectories[0];
    assert!(
        t.reduced() && t.samples_total == KEPT_SAMPLES + 1,
        "{}",
        t.samples_kept
    );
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
