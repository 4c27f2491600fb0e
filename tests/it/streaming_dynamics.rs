//! A long timed trajectory with `dynamics:`, streamed (`chainacc::analysis::stream`): the torques
//! of each block computed per sample in parallel, their turning values (eq. 41) gathered as
//! running reductions, `<name>_torques.csv` written block by block beside the trajectory's CSV.
//! Against the same trajectory analysed in memory (`analyse_trajectory`, then
//! `dynamic::analyse`, the turning values found by a scan of every sample): both CSV files are
//! byte for byte the same, so are the turning values (also against a scan of the streamed
//! `_torques.csv` itself), the summary's and the HTML report's dynamics tables, and summary.json's
//! `dynamics` (its states at the kept samples the in-memory states of the same index); every kept
//! sample is the in-memory sample of its index, every sample a turning value names is kept (and
//! marked where the in-memory figure marks it), and every curve of the torque figure has its
//! smallest and largest value of each of the figure's stretches at a kept sample.

use crate::common;
use chainacc::analysis::stream::FIGURE_BUCKETS;
use chainacc::analysis::{self, dynamic};
use chainacc::config::{LoadedConfig, Source};
use chainacc::report;
use serde_json::Value;

/// The R-R-R along `path` (its YAML, timing included) with `dynamics` (a section).
fn rrr_along(path: &str, samples: usize, dynamics: &str) -> LoadedConfig {
    let yaml = format!(
        "robot: {{ urdf: {}/robots/rrr.urdf }}\n\
         allowed: {{ x: 7.5 mm, y: 7.5 mm, z: 12.5 mm }}\n\
         methods: [equal-errors, equal-effects]\n\
         {dynamics}\
         trajectories:\n  - name: AB\n    {path}\n    samples: {samples}\n",
        env!("CARGO_MANIFEST_DIR"),
    );
    LoadedConfig::parse(yaml, Source::File("streaming_dynamics.yaml".into())).expect("config")
}

/// An R-R-R line through P0 (as the bundled AB) at the tool point's limits, trapezoidal.
const LINE: &str = "line: { from: [-0.5, 1.5, 1.5], to: [0.0, 1.5, 1.5] }\n    \
                    seed: [0.26, 0.64, -1.37]\n    \
                    timing: { speed: 0.25 m/s, acceleration: 0.5 m/s^2, profile: trapezoidal }";

#[test]
fn a_timed_rrr_line_with_dynamics_streams_as_it_runs_in_memory() {
    streamed_equals_in_memory(
        &rrr_along(LINE, 30_000, &common::fixtures::rrr_section("dynamics")),
        30_000,
    );
}

/// Joint 1 swept to and fro while joints 2 and 3 rise and fall, each leg quintic: the torques
/// (gravity and inertial) and their error bands rise and fall again and again, so that a stretch
/// of the figure holds an extreme that no turning value or joint names.
#[test]
fn a_timed_joint_path_to_and_fro_keeps_every_stretchs_torque_extremes() {
    let path = "joint_path: [[-2.0, 0.4, -1.6], [2.0, 1.2, -0.6], [-2.0, 0.3, -1.8], \
                [2.0, 1.0, -0.8]]\n    \
                timing: { joint_speed: 60 deg/s, joint_acceleration: 120 deg/s^2, profile: quintic }";
    streamed_equals_in_memory(
        &rrr_along(path, 24_000, &common::fixtures::rrr_section("dynamics")),
        24_000,
    );
}

/// Without parameter errors: the nominal torques only (their columns, turning values, curve).
#[test]
fn a_timed_line_with_dynamics_and_no_errors_streams_its_nominal_torques() {
    streamed_equals_in_memory(&rrr_along(LINE, 20_000, "dynamics: {}\n"), 20_000);
}

fn file<'a>(files: &'a [(String, Vec<u8>)], name: &str) -> &'a [u8] {
    &files.iter().find(|(n, _)| n == name).expect(name).1
}

/// The lines of `text` from the one starting with `from` up to (without) the first one after it
/// starting with `to`.
fn section<'a>(text: &'a str, from: &str, to: &str) -> Vec<&'a str> {
    let mut lines = text.lines().skip_while(|l| !l.starts_with(from));
    let first = lines.next().expect(from);
    std::iter::once(first)
        .chain(lines.take_while(|l| !l.starts_with(to)))
        .collect()
}

/// Streams the one trajectory of `cfg` (`write_analysis`, as `chainacc analyze` does), analyses
/// it in memory, and compares the two.
fn streamed_equals_in_memory(cfg: &LoadedConfig, samples: usize) {
    let both = common::stream::stream_and_hold(cfg, samples);
    let (chain, settings, dir, w, full) = (
        &both.chain,
        &both.settings,
        &both.dir,
        &both.written,
        &both.full,
    );
    let streamed = both.streamed();
    let csv = std::fs::read(dir.path().join("AB.csv")).unwrap();
    let torques_csv = std::fs::read(dir.path().join("AB_torques.csv")).unwrap();
    // Written once, streamed: not among the files built in memory.
    assert!(
        w.files
            .iter()
            .all(|(n, _)| n != "AB_torques.csv" && n != "AB.csv")
    );
    assert!(w.paths.iter().any(|p| p.ends_with("AB_torques.csv")));

    // The same trajectory, every sample in memory, its torques and its output files.
    let d = settings.dynamics.as_ref().unwrap();
    let dynamics = dynamic::analyse(chain, d, &[], std::slice::from_ref(full), vec![None]).unwrap();
    let whole = analysis::Analysis {
        dynamics: Some(dynamics),
        ..both.whole()
    };
    let in_memory = report::output_files(&whole, "x", &cfg.text).unwrap();
    assert!(
        csv == file(&in_memory, "AB.csv"),
        "the streamed CSV differs from the in-memory one"
    );
    assert!(
        torques_csv == file(&in_memory, "AB_torques.csv"),
        "the streamed torque CSV differs from the in-memory one"
    );
    let (ds, df) = (
        w.analysis.dynamics.as_ref().unwrap(),
        whole.dynamics.as_ref().unwrap(),
    );
    let (ts, tf) = (&ds.trajectories[0], &df.trajectories[0]);
    assert_eq!(tf.states.len(), samples);

    // The turning values: per joint the torque, and with errors its linear and worst-case errors
    // and the joint-acceleration error, then the tool's acceleration error.
    let with_errors = d.errors.is_some();
    let names: Vec<&str> = tf.turning.iter().map(|r| r.name.as_str()).collect();
    assert_eq!(
        names.len(),
        if with_errors { 3 * 4 + 3 } else { 3 },
        "{names:?}"
    );
    assert_eq!(ts.turning, tf.turning);

    // Independently: each turning value is the first largest (smallest) value of its column of
    // the streamed torque CSV (written with `{:e}`: the value itself), at that row's u and t.
    let text = String::from_utf8(torques_csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), samples);
    let column = |name: &str| header.iter().position(|h| *h == name).expect(name);
    for r in &tf.turning {
        let c = column(
            &r.name
                .replace(".dtau_worst", "_dtau_worst")
                .replace('.', "_"),
        );
        let values: Vec<f64> = rows.iter().map(|r| r[c]).collect();
        let (hi, lo) = common::stream::first_extremes(&values);
        for (e, k) in [(r.max, hi), (r.min, lo)] {
            assert_eq!((e.sample, e.value), (k, rows[k][c]), "{}", r.name);
            assert_eq!(rows[k][column("sample")], k as f64);
            assert!((e.u - rows[k][column("u")]).abs() <= 1e-6, "{}", r.name);
            assert_eq!(e.t, Some(rows[k][column("t_s")]), "{}", r.name);
        }
    }

    // The summary's dynamics section and the HTML report's dynamics tables (the figure drawn
    // from the kept samples, after them, aside).
    let (sum_s, sum_f) = (
        report::summary(&w.analysis, "x"),
        report::summary(&whole, "x"),
    );
    let dyn_s = section(&sum_s, "== Dynamics", "==");
    assert_eq!(dyn_s, section(&sum_f, "== Dynamics", "=="));
    assert!(
        dyn_s
            .iter()
            .any(|l| l.contains(&format!("its {samples} timed samples"))),
        "{dyn_s:?}"
    );
    let html = |files: &[(String, Vec<u8>)]| {
        let h = String::from_utf8(file(files, "report.html").to_vec()).unwrap();
        let at = h.find("<h2 id=\"dynamics\">").expect("dynamics");
        let end = at + h[at..].find("<svg").expect("figure");
        h[at..end].to_string()
    };
    assert_eq!(html(&w.files), html(&in_memory));

    // summary.json's dynamics: all but the states as in memory; the states those of the kept
    // samples, each the in-memory one of its index.
    let json = |bytes: &[u8]| -> Value {
        let v: Value = serde_json::from_slice(bytes).unwrap();
        v["analysis"]["dynamics"].clone()
    };
    let (js, jf) = (
        json(&std::fs::read(dir.path().join("summary.json")).unwrap()),
        json(file(&in_memory, "summary.json")),
    );
    for key in ["gravity", "parameters", "torque_units", "points"] {
        assert_eq!(js[key], jf[key], "{key}");
    }
    let (js, jf) = (&js["trajectories"][0], &jf["trajectories"][0]);
    assert_eq!(js["name"], jf["name"]);
    assert_eq!(js["turning"], jf["turning"]);
    let kept: Vec<usize> = streamed.samples.iter().map(|s| s.index).collect();
    let indices: Vec<usize> = js["samples"]
        .as_array()
        .unwrap()
        .iter()
        .map(|i| i.as_u64().unwrap() as usize)
        .collect();
    assert_eq!(indices, kept);
    for (k, &i) in kept.iter().enumerate() {
        for key in ["states", "t", "u"] {
            assert_eq!(js[key][k], jf[key][i], "{key} of sample {i}");
        }
    }

    // The kept samples are the in-memory samples of the same index, in path order; the samples
    // the turning values name are kept, and the figure marks them where the in-memory one does.
    common::stream::kept_samples_equal(streamed, full, |s| s.motion.is_some());
    for r in &ts.turning {
        for e in [r.max, r.min] {
            assert!(
                streamed.sample(e.sample).is_some(),
                "{} at {} not kept",
                r.name,
                e.sample
            );
        }
    }
    let joints = &whole.chain.joints;
    let (fig_s, fig_f) = (
        report::torques::trajectory_figure(ds, joints, ts),
        report::torques::trajectory_figure(df, joints, tf),
    );
    for (ps, pf) in fig_s.panels.iter().zip(&fig_f.panels) {
        assert_eq!(ps.markers.len(), 2, "{}", ps.title);
        assert_eq!(ps.markers, pf.markers, "{}", ps.title);
        assert_eq!(ps.series.len(), pf.series.len());
    }

    torque_curves_extremes_kept(&header, &rows, joints, with_errors, &kept);
}

/// A curve of the torque figure, from a row of the torque CSV.
type Curve = Box<dyn Fn(&[f64]) -> f64>;

/// Every curve of the torque figure (per joint the nominal torque and, with errors, tau +/-
/// worst case and tau + linear, as the figure computes them, from the rows of the torque CSV) has
/// its smallest and largest value at a `kept` row, over the whole path and within each of the
/// figure's stretches.
fn torque_curves_extremes_kept(
    header: &[&str],
    rows: &[Vec<f64>],
    joints: &[String],
    with_errors: bool,
    kept: &[usize],
) {
    let column = |name: &str| header.iter().position(|h| *h == name).expect(name);
    let mut curves: Vec<Curve> = Vec::new();
    for j in joints {
        let tau = column(&format!("{j}_tau"));
        curves.push(Box::new(move |r| r[tau]));
        if with_errors {
            let (lin, worst) = (
                column(&format!("{j}_dtau")),
                column(&format!("{j}_dtau_worst")),
            );
            curves.push(Box::new(move |r| r[tau] + r[worst]));
            curves.push(Box::new(move |r| r[tau] - r[worst]));
            curves.push(Box::new(move |r| r[tau] + r[lin]));
        }
    }
    let bucket = rows.len().div_ceil(FIGURE_BUCKETS);
    let stretches: Vec<std::ops::Range<usize>> = std::iter::once(0..rows.len())
        .chain(
            (0..rows.len())
                .step_by(bucket)
                .map(|b| b..(b + bucket).min(rows.len())),
        )
        .collect();
    // How many stretches hold an extreme at neither of their ends (the curves turn inside).
    let mut inside = 0;
    for (c, curve) in curves.iter().enumerate() {
        for range in &stretches {
            let values = || range.clone().map(|k| (k, curve(&rows[k])));
            let lo = values().min_by(|a, b| a.1.total_cmp(&b.1)).unwrap();
            let hi = values().max_by(|a, b| a.1.total_cmp(&b.1)).unwrap();
            for (k, v) in [lo, hi] {
                if k != range.start && k + 1 != range.end {
                    inside += 1;
                }
                assert!(
                    kept.iter()
                        .any(|&i| range.contains(&i) && curve(&rows[i]) == v),
                    "curve {c}: the extreme {v} (row {k}) of rows {range:?} is at no kept sample"
                );
            }
        }
    }
    assert!(inside > 0);
}
