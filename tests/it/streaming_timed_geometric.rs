//! A long timed trajectory with `geometric_errors:`, streamed (`chainacc::analysis::stream`):
//! each block given its motion, its pose errors, its velocity and acceleration errors (eq. 57)
//! and its allowed joint-rate errors; the turning values (eq. 58, the motion errors' too) and the
//! smallest allowed joint-rate errors gathered as running reductions; the trajectory's CSV,
//! `<name>_geometric.csv`, `<name>_motion_errors.csv` and `<name>_rates.csv` written block by
//! block. Against the same trajectory analysed in memory (`analyse_trajectory`): every CSV is byte
//! for byte the same, so are the turning values, the rate minima and the summary's lines of
//! them; both are also checked against scans of the streamed CSV files themselves; every kept
//! sample is the in-memory sample of its index, every sample a turning value or a rate minimum
//! names is kept, every column the pose-error and motion-error figures plot has its smallest and
//! largest value at a kept sample in each of the figures' stretches, and the motion-error
//! figure's turning markers sit at the turning values' times.

use crate::common;
use chainacc::analysis;
use chainacc::config::{LoadedConfig, Source};
use chainacc::report;
use common::stream::{file, table};

/// The R-R-R with the bundled geometric errors (allowed velocity errors among them), and
/// `extra` (YAML lines) added to the section, along `path` (its YAML), timed by `timing`.
fn rrr(path: &str, timing: &str, extra: &str, samples: usize) -> LoadedConfig {
    let yaml = format!(
        "robot: {{ urdf: {}/robots/rrr.urdf }}\n\
         allowed: {{ x: 7.5 mm, y: 7.5 mm, z: 12.5 mm }}\n\
         methods: [equal-errors, equal-effects]\n\
         {}{extra}\
         trajectories:\n  - name: AB\n    {path}\n    samples: {samples}\n    timing: {timing}\n",
        env!("CARGO_MANIFEST_DIR"),
        common::fixtures::rrr_section("geometric_errors"),
    );
    LoadedConfig::parse(yaml, Source::File("streaming_timed_geometric.yaml".into()))
        .expect("config")
}

/// The bundled AB of the R-R-R (through P0), trapezoidal at the tool point's limits.
#[test]
fn a_timed_rrr_line_with_geometric_errors_streams_as_it_runs_in_memory() {
    let cfg = rrr(
        "line: { from: [-0.5, 1.5, 1.5], to: [0.0, 1.5, 1.5] }\n    seed: [0.26, 0.64, -1.37]",
        "{ speed: 0.25 m/s, acceleration: 0.5 m/s^2, profile: trapezoidal }",
        "",
        20_000,
    );
    streamed_equals_in_memory(&cfg, 20_000, false);
}

/// Joint 1 swept back and forth, quintic on each leg: the motion errors rise and fall again and
/// again; allowed acceleration errors so small that at some samples the held joint value errors
/// alone use them up (failed samples of the inverse, counted block by block).
#[test]
fn a_timed_joint_path_with_failing_rate_rules_streams_as_it_runs_in_memory() {
    let cfg = rrr(
        "joint_path: [[-3.0, 0.4, -1.6], [3.0, 0.9, -1.0], [-3.0, 0.5, -1.4], [3.0, 0.8, -1.2]]",
        "{ duration: 6 s, profile: quintic }",
        "  allowed_acceleration: { x: 2 mm/s^2, y: 2 mm/s^2, z: 2 mm/s^2 }\n",
        10_000,
    );
    streamed_equals_in_memory(&cfg, 10_000, true);
}

/// Streams the one trajectory of `cfg` (`write_analysis`, as `chainacc analyze` does), analyses
/// it in memory, and compares the two; `failing`: some samples of some rule fail.
fn streamed_equals_in_memory(cfg: &LoadedConfig, samples: usize, failing: bool) {
    let both = common::stream::stream_and_hold(cfg, samples);
    let (chain, dir, w, full) = (&both.chain, &both.dir, &both.written, &both.full);
    let streamed = both.streamed();
    let whole = both.whole();
    let in_memory = report::output_files(&whole, "x", &cfg.text).unwrap();

    // Every per-sample CSV: streamed (not among the files built in memory), byte for byte the
    // in-memory one.
    let per_sample = [
        "AB.csv",
        "AB_geometric.csv",
        "AB_motion_errors.csv",
        "AB_rates.csv",
    ];
    let mut streamed_csv = Vec::new();
    for name in per_sample {
        assert!(
            w.files.iter().all(|(n, _)| n != name),
            "{name} built in memory"
        );
        let text = std::fs::read(dir.path().join(name)).unwrap();
        assert!(
            text == file(&in_memory, name),
            "the streamed {name} differs from the in-memory one"
        );
        streamed_csv.push(text);
    }
    // Every other file of the in-memory run is there too (figures of the kept samples).
    let names = |files: &[(String, Vec<u8>)]| -> Vec<String> {
        files
            .iter()
            .map(|(n, _)| n.clone())
            .filter(|n| !per_sample.contains(&n.as_str()))
            .collect()
    };
    assert_eq!(names(&w.files), names(&in_memory));

    // The turning values (the pose, velocity and acceleration errors, timed) and the rate minima.
    assert_eq!(full.turning.len(), 24);
    assert!(full.turning.iter().all(|r| r.max.t.is_some()));
    assert_eq!(streamed.turning, full.turning);
    assert_eq!(streamed.rate_minima, full.rate_minima);
    let failed: usize = full
        .rate_minima
        .iter()
        .map(|r| r.failed_samples.len())
        .sum();
    assert_eq!(failed > 0, failing, "{failed} failed samples");
    assert_eq!(
        file(&w.files, "AB_turning.csv"),
        file(&in_memory, "AB_turning.csv")
    );
    // The summary's lines (the turning values and the allowed joint-rate errors among them).
    let text = |a: &analysis::Analysis| {
        report::summary(a, "x")
            .lines()
            .filter(|l| !l.contains("sample") || l.contains(" at sample"))
            .filter(|l| !l.contains("kept"))
            .map(String::from)
            .collect::<Vec<_>>()
    };
    let (ts, tf) = (text(&w.analysis), text(&whole));
    let lines: Vec<&String> = tf.iter().filter(|l| l.contains(" at sample")).collect();
    // Per turning value one line, per rule and joint one.
    assert!(lines.len() >= 24 + 3, "{lines:?}");
    for line in lines {
        assert!(ts.contains(line), "{line}");
    }

    // Independently: each motion error's turning value is the first largest (smallest) value of
    // its column of the streamed `_motion_errors.csv` (written with `{:e}`: the value itself).
    let (mh, mrows) = table(&streamed_csv[2]);
    assert_eq!(mrows.len(), samples);
    let column = |h: &[String], name: &str| h.iter().position(|x| x == name).expect(name);
    for (name, col) in [
        ("dvx", "linear_dvx_m/s"),
        ("dvz", "linear_dvz_m/s"),
        ("dwy", "linear_dwy_rad/s"),
        ("day", "linear_day_m/s^2"),
        ("dalphax", "linear_dalphax_rad/s^2"),
        ("dalphaz", "linear_dalphaz_rad/s^2"),
    ] {
        let c = column(&mh, col);
        let v: Vec<f64> = mrows.iter().map(|r| r[c].parse().unwrap()).collect();
        let (hi, lo) = common::stream::first_extremes(&v);
        let r = streamed.turning.iter().find(|r| r.name == name).unwrap();
        assert_eq!((r.max.sample, r.max.value), (hi, v[hi]), "{name} max");
        assert_eq!((r.min.sample, r.min.value), (lo, v[lo]), "{name} min");
        let t: f64 = mrows[hi][column(&mh, "t_s")].parse().unwrap();
        assert_eq!(r.max.t, Some(t), "{name}");
        assert_eq!(mrows[hi][column(&mh, "sample")], hi.to_string());
    }

    // Independently: each rate minimum is the first smallest value of its joint's column among
    // the rows of its level and rule of the streamed `_rates.csv`; its failed samples are the
    // rows with a note.
    let (rh, rrows) = table(&streamed_csv[3]);
    assert!(!streamed.rate_minima.is_empty());
    for r in &streamed.rate_minima {
        let rule: Vec<&Vec<String>> = rrows
            .iter()
            .filter(|row| row[3] == r.level.name() && row[4] == r.method.name())
            .collect();
        let failed_rows: Vec<usize> = rule
            .iter()
            .filter(|row| !row.last().unwrap().is_empty())
            .map(|row| row[0].parse().unwrap())
            .collect();
        assert_eq!(r.failed_samples, failed_rows);
        for (j, m) in r.joints.iter().enumerate() {
            let c = column(&rh, &format!("{}_allowed", chain.joints()[j].name));
            let mut best: Option<(usize, f64)> = None;
            for row in &rule {
                let Ok(v) = row[c].parse::<f64>() else {
                    continue;
                };
                if best.is_none_or(|(_, b)| v < b) {
                    best = Some((row[0].parse().unwrap(), v));
                }
            }
            let m = m.expect("a minimum");
            assert_eq!(Some((m.sample, m.value)), best, "{:?} joint {j}", r.level);
        }
    }

    // The kept samples are the in-memory samples of the same index; those the turning values and
    // the rate minima name are among them.
    let kept = common::stream::kept_samples_equal(streamed, full, |s| {
        s.motion_errors.is_some() && s.allowed_rates.is_some()
    });
    let named = streamed
        .turning
        .iter()
        .flat_map(|r| [r.max.sample, r.min.sample])
        .chain(
            streamed
                .rate_minima
                .iter()
                .flat_map(|r| r.joints.iter().flatten().map(|m| m.sample)),
        );
    for i in named {
        assert!(streamed.sample(i).is_some(), "sample {i} not kept");
    }

    // Every column the motion-error figure plots (signed, worst case and RSS of each component)
    // and the pose-error figure plots has its extremes at kept samples, in every stretch.
    let plotted: Vec<usize> = (3..mh.len()).collect();
    assert_eq!(plotted.len(), 36);
    common::stream::stretch_extremes_kept(&mh, &mrows, &plotted, &kept);
    let (gh, grows) = table(&streamed_csv[1]);
    let pose = common::stream::pose_error_columns(&gh);
    assert_eq!(pose.len(), 12);
    common::stream::stretch_extremes_kept(&gh, &grows, &pose, &kept);

    // The motion-error figure's turning markers, drawn from the kept samples: at the times of the
    // turning values (the samples looked up by index).
    let figure = report::plot::motion_error_figure(&w.analysis, streamed).expect("figure");
    let times: Vec<f64> = figure
        .panels
        .iter()
        .flat_map(|p| p.markers.iter().map(|m| m.x))
        .collect();
    assert_eq!(times.len(), 4 * 3 * 2);
    for (t, r) in times.chunks(2).zip(
        streamed
            .turning
            .iter()
            .filter(|r| r.name.starts_with("d") && r.unit.contains("/s")),
    ) {
        assert_eq!(t, [r.max.t.unwrap(), r.min.t.unwrap()], "{}", r.name);
    }
}
