//! A long trajectory with `geometric_errors:`, streamed (`chainacc::analysis::stream`): the pose
//! errors computed per block, the turning values (eq. 58) gathered as running reductions, the
//! trajectory's CSV and `<name>_geometric.csv` written block by block. Against the same trajectory
//! analysed in memory (`analyse_trajectory`, the turning values found by a scan of every sample):
//! both CSV files are byte for byte the same, so are the turning values (and `_turning.csv`, and
//! the summary's line of the geometric errors); the turning values are also checked against a scan
//! of the streamed `_geometric.csv` itself; every kept sample is the in-memory sample of its index,
//! every sample a turning value names is kept, and every column the pose-error figure plots has
//! its smallest and largest value at a kept sample.

use crate::common;
use chainacc::analysis;
use chainacc::config::{LoadedConfig, Source};
use chainacc::report;
use common::stream::{file, table};

/// An R-R-R line through P0 (as the bundled AB), untimed, with the bundled geometric errors.
fn rrr(samples: usize) -> LoadedConfig {
    rrr_along(
        "line: { from: [-0.5, 1.5, 1.5], to: [0.0, 1.5, 1.5] }\n    seed: [0.26, 0.64, -1.37]",
        samples,
    )
}

/// As [`rrr`], along `path` (its YAML).
fn rrr_along(path: &str, samples: usize) -> LoadedConfig {
    let yaml = format!(
        "robot: {{ urdf: {}/robots/rrr.urdf }}\n\
         allowed: {{ x: 7.5 mm, y: 7.5 mm, z: 12.5 mm }}\n\
         methods: [equal-errors, equal-effects]\n\
         {}\
         trajectories:\n  - name: AB\n    {path}\n    samples: {samples}\n",
        env!("CARGO_MANIFEST_DIR"),
        common::fixtures::rrr_section("geometric_errors"),
    );
    LoadedConfig::parse(yaml, Source::File("streaming_geometric.yaml".into())).expect("config")
}

#[test]
fn an_untimed_rrr_line_with_geometric_errors_streams_as_it_runs_in_memory() {
    streamed_equals_in_memory(&rrr(30_000), 30_000);
}

/// Joint 1 swept back and forth through most of a turn: the pose errors rise and fall again and
/// again between the joints' own extremes (at the ends of the legs), so that a stretch of the
/// figure holds an extreme of an error that no joint, allowed error or turning value names.
#[test]
fn a_joint_path_sweeping_joint_1_to_and_fro_keeps_every_stretchs_error_extremes() {
    let path =
        "joint_path: [[-3.0, 0.4, -1.6], [3.0, 0.9, -1.0], [-3.0, 0.5, -1.4], [3.0, 0.8, -1.2]]";
    streamed_equals_in_memory(&rrr_along(path, 24_000), 24_000);
}

/// Streams the one trajectory of `cfg` (`write_analysis`, as `chainacc analyze` does), analyses
/// it in memory, and compares the two.
fn streamed_equals_in_memory(cfg: &LoadedConfig, samples: usize) {
    let both = common::stream::stream_and_hold(cfg, samples);
    let (dir, w, full) = (&both.dir, &both.written, &both.full);
    let streamed = both.streamed();
    let csv = std::fs::read(dir.path().join("AB.csv")).unwrap();
    let geometric_csv = std::fs::read(dir.path().join("AB_geometric.csv")).unwrap();
    // Written once, streamed: not among the files built in memory.
    assert!(
        w.files
            .iter()
            .all(|(n, _)| n != "AB_geometric.csv" && n != "AB.csv")
    );

    // The same trajectory, every sample in memory, and its output files.
    let whole = both.whole();
    let in_memory = report::output_files(&whole, "x", &cfg.text).unwrap();
    assert!(
        csv == file(&in_memory, "AB.csv"),
        "the streamed CSV differs from the in-memory one"
    );
    assert!(
        geometric_csv == file(&in_memory, "AB_geometric.csv"),
        "the streamed geometric CSV differs from the in-memory one"
    );

    // The turning values: the pose components and the two worst-case bounds (untimed: no time).
    let names: Vec<&str> = full.turning.iter().map(|r| r.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "dx",
            "dy",
            "dz",
            "drx",
            "dry",
            "drz",
            "worst |d|",
            "worst |delta|"
        ]
    );
    assert_eq!(streamed.turning, full.turning);
    assert!(streamed.rate_minima.is_empty() && full.rate_minima.is_empty());
    assert_eq!(
        file(&w.files, "AB_turning.csv"),
        file(&in_memory, "AB_turning.csv")
    );
    // The summary's line of the geometric errors (largest bounds, where), from the kept samples.
    let line = |a: &analysis::Analysis| {
        report::summary(a, "x")
            .lines()
            .find(|l| l.contains("Geometric errors along the path"))
            .map(String::from)
            .expect("the geometric line")
    };
    assert_eq!(line(&w.analysis), line(&whole));

    // Independently: each turning value is the first largest (smallest) value of its column of
    // the streamed geometric CSV (written with `{:e}`: the value itself).
    let (header, rows) = table(&geometric_csv);
    assert_eq!(rows.len(), samples);
    let column = |name: &str| header.iter().position(|h| h == name).expect(name);
    let columns = [
        ("dx", "linear_dx_m"),
        ("dy", "linear_dy_m"),
        ("dz", "linear_dz_m"),
        ("drx", "linear_drx_rad"),
        ("dry", "linear_dry_rad"),
        ("drz", "linear_drz_rad"),
        ("worst |d|", "worstcase_norm_d_m"),
        ("worst |delta|", "worstcase_norm_delta_rad"),
    ];
    for (name, col) in columns {
        let c = column(col);
        let v: Vec<f64> = rows.iter().map(|r| r[c].parse().unwrap()).collect();
        let (hi, lo) = common::stream::first_extremes(&v);
        let r = streamed.turning.iter().find(|r| r.name == name).unwrap();
        assert_eq!((r.max.sample, r.max.value), (hi, v[hi]), "{name} max");
        assert_eq!((r.min.sample, r.min.value), (lo, v[lo]), "{name} min");
        let u: f64 = rows[hi][column("u")].parse().unwrap();
        assert!((r.max.u - u).abs() <= 1e-6, "{name}: u {} vs {u}", r.max.u);
        assert_eq!(r.max.t, None);
    }

    // The kept samples are the in-memory samples of the same index, in path order.
    let kept = common::stream::kept_samples_equal(streamed, full, |s| s.geometric.is_some());
    for r in &streamed.turning {
        for e in [r.max, r.min] {
            assert!(
                streamed.sample(e.sample).is_some(),
                "{} at {} not kept",
                r.name,
                e.sample
            );
        }
    }

    // Every column the pose-error figure plots (the bounds, worst case, 3 sigma and exact, and the
    // signed components) has its smallest and largest value at a kept row, over the whole path
    // and within each of the figure's stretches (FIGURE_BUCKETS equal ones).
    let plotted = common::stream::pose_error_columns(&header);
    assert_eq!(plotted.len(), 6 + 3 * 2, "{header:?}");
    common::stream::stretch_extremes_kept(&header, &rows, &plotted, &kept);
}
