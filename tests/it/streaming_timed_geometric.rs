//! A long timed trajectory with `geometric_errors:` (`chainacc::analysis::stream`): each block
//! given its motion, its pose errors, its velocity and acceleration errors (eq. 57) and its
//! allowed joint-rate errors; the turning values (eq. 58, the motion errors' too) and the
//! smallest allowed joint-rate errors gathered as running reductions; `<name>_motion_errors.csv`
//! and `<name>_rates.csv` written block by block. Checked against independent references: at
//! every kept sample the row of `_motion_errors.csv` is the motion transfer matrix of the error
//! model (`errors::motion::motion_transfer`) applied to the section's errors at that sample's
//! joint values, rates and accelerations, to 1e-12; each turning value and each rate minimum is
//! what a plain scan of the streamed CSV files finds; every sample they name is kept; every
//! column the pose-error and motion-error figures plot has its extremes at kept samples in each
//! of the figures' stretches; the motion-error figure's turning markers sit at the turning
//! values' times.

use crate::common;
use chainacc::config::{LoadedConfig, Source};
use chainacc::errors::motion::motion_transfer;
use chainacc::report;
use common::stream::{assert_near, column, table};

/// The R-R-R with the bundled geometric errors (allowed velocity errors among them), allowed
/// acceleration errors so small that at some samples the held joint value errors alone use them
/// up (failed samples of the inverse), along a joint path that sweeps joint 1 back and forth,
/// quintic on each leg: the motion errors rise and fall again and again.
fn rrr(samples: usize) -> LoadedConfig {
    let yaml = format!(
        "robot: {{ urdf: {}/robots/rrr.urdf }}\n\
         allowed: {{ x: 7.5 mm, y: 7.5 mm, z: 12.5 mm }}\n\
         methods: [equal-errors, equal-effects]\n\
         {}  allowed_acceleration: {{ x: 2 mm/s^2, y: 2 mm/s^2, z: 2 mm/s^2 }}\n\
         trajectories:\n  - name: AB\n    \
         joint_path: [[-3.0, 0.4, -1.6], [3.0, 0.9, -1.0], [-3.0, 0.5, -1.4], [3.0, 0.8, -1.2]]\n    \
         samples: {samples}\n    timing: {{ duration: 6 s, profile: quintic }}\n",
        env!("CARGO_MANIFEST_DIR"),
        common::fixtures::rrr_section("geometric_errors"),
    );
    LoadedConfig::parse(yaml, Source::File("streaming_timed_geometric.yaml".into()))
        .expect("config")
}

#[test]
fn a_long_timed_joint_path_has_the_error_models_motion_errors_and_rate_minima() {
    let samples = 10_000;
    let run = common::stream::write(&rrr(samples), samples, samples / 4);
    let t = run.trajectory();
    let g = run.settings.geometric.as_ref().unwrap();
    // Every per-sample CSV streamed, none built in memory.
    for name in ["AB_geometric.csv", "AB_motion_errors.csv", "AB_rates.csv"] {
        assert!(run.written.files.iter().all(|(n, _)| n != name), "{name}");
    }
    let (mh, mrows) = table(&run.read("AB_motion_errors.csv"));
    assert_eq!(mrows.len(), samples);

    // At every kept sample: its row is the error model's motion errors at its q, qd, qdd.
    let mut checked = 0;
    for s in &t.samples {
        let m = s.motion.as_ref().unwrap();
        let e = motion_transfer(&g.model, &g.set, &s.q, &m.qd, &m.qdd).unwrap();
        let (lin, worst, rss) = (
            e.apply(&g.set.values, &g.rates),
            e.worst_case(&g.set.values, &g.rates),
            e.rss(&g.set.values, &g.rates),
        );
        let expected: Vec<f64> = [0, 6]
            .iter()
            .flat_map(|&off| {
                [&lin, &worst, &rss]
                    .into_iter()
                    .flat_map(move |v| (off..off + 6).map(move |i| v[i]))
            })
            .collect();
        let row = &mrows[s.index];
        assert_eq!(row[0], s.index.to_string());
        assert_eq!(row[2].parse::<f64>().unwrap(), m.t);
        for (c, v) in expected.iter().enumerate() {
            let cell: f64 = row[3 + c].parse().unwrap();
            assert_near(
                cell,
                *v,
                1e-12,
                1e-12,
                &format!("sample {}: {}", s.index, mh[3 + c]),
            );
        }
        checked += 1;
    }
    assert!(checked > 1_000, "{checked}");

    // The turning values (the pose, velocity and acceleration errors, timed): each motion
    // error's is the first largest (smallest) value of its column, at its row's time.
    assert_eq!(t.turning.len(), 24);
    assert!(t.turning.iter().all(|r| r.max.t.is_some()));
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
        let r = t.turning.iter().find(|r| r.name == name).unwrap();
        assert_eq!((r.max.sample, r.max.value), (hi, v[hi]), "{name} max");
        assert_eq!((r.min.sample, r.min.value), (lo, v[lo]), "{name} min");
        let time: f64 = mrows[hi][column(&mh, "t_s")].parse().unwrap();
        assert_eq!(r.max.t, Some(time), "{name}");
    }

    // Each rate minimum is the first smallest value of its joint's column among the rows of its
    // level and rule of `_rates.csv`; its failed samples are the rows with a note.
    let (rh, rrows) = table(&run.read("AB_rates.csv"));
    assert_eq!(t.rate_minima.len(), 4);
    let failed: usize = t.rate_minima.iter().map(|r| r.failed_samples.len()).sum();
    assert!(failed > 0, "some samples fail a rule");
    for r in &t.rate_minima {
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
            let c = column(&rh, &format!("{}_allowed", run.chain.joints()[j].name));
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
    // The summary prints a line per turning value and per rule and joint, naming its sample.
    let summary = report::summary(&run.written.analysis, "x");
    let named = summary.lines().filter(|l| l.contains(" at sample")).count();
    assert!(named >= 24 + 3, "{named} lines name a sample");

    // Every sample a turning value or a rate minimum names is kept.
    let named = t
        .turning
        .iter()
        .flat_map(|r| [r.max.sample, r.min.sample])
        .chain(
            t.rate_minima
                .iter()
                .flat_map(|r| r.joints.iter().flatten().map(|m| m.sample)),
        );
    for i in named {
        let s = common::stream::kept_sample(t, i);
        assert!(s.motion_errors.is_some() && s.allowed_rates.is_some());
    }

    // Every column the motion-error figure plots (signed, worst case and RSS of each component)
    // and the pose-error figure plots has its extremes at kept samples, in every stretch.
    let kept = run.kept();
    let plotted: Vec<usize> = (3..mh.len()).collect();
    assert_eq!(plotted.len(), 36);
    common::stream::stretch_extremes_kept(&mh, &mrows, &plotted, &kept);
    let (gh, grows) = table(&run.read("AB_geometric.csv"));
    let pose = common::stream::pose_error_columns(&gh);
    assert_eq!(pose.len(), 12);
    common::stream::stretch_extremes_kept(&gh, &grows, &pose, &kept);

    // The motion-error figure's turning markers, drawn from the kept samples: at the times of the
    // turning values (the samples looked up by index).
    let figure = report::plot::motion_error_figure(&run.written.analysis, t).expect("figure");
    let times: Vec<f64> = figure
        .panels
        .iter()
        .flat_map(|p| p.markers.iter().map(|m| m.x))
        .collect();
    assert_eq!(times.len(), 4 * 3 * 2);
    for (time, r) in times.chunks(2).zip(
        t.turning
            .iter()
            .filter(|r| r.name.starts_with("d") && r.unit.contains("/s")),
    ) {
        assert_eq!(time, [r.max.t.unwrap(), r.min.t.unwrap()], "{}", r.name);
    }
}
