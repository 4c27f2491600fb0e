//! A long timed trajectory with `dynamics:` (`chainacc::analysis::stream`): the torques of each
//! block computed per sample in parallel, their turning values (eq. 41) gathered as running
//! reductions, `<name>_torques.csv` written block by block. Checked against independent
//! references: at every kept sample the row of `_torques.csv` holds the inverse dynamics of its
//! joint values, rates and accelerations (both recursions, `dynamics::rnea` and
//! `dynamics::rnea_base_frame`, to 1e-12), the torque errors and the joint- and tool-acceleration
//! errors of the error set there; the trajectory's torques are those of its kept samples; each
//! turning value is the first largest (smallest) value of its column found by a plain scan, at a
//! kept sample; every curve of the torque figure has its extremes at kept samples in each of the
//! figure's stretches.

use crate::common;
use chainacc::analysis::stream::FIGURE_BUCKETS;
use chainacc::config::{LoadedConfig, Source};
use chainacc::dynamics::error_set::{joint_acceleration_error, torque_errors};
use chainacc::dynamics::{self, Workspace};
use chainacc::report;
use common::stream::assert_near;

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
fn a_long_timed_rrr_line_has_the_inverse_dynamics_at_its_samples() {
    torques_are_the_inverse_dynamics(
        &rrr_along(LINE, 20_000, &common::fixtures::rrr_section("dynamics")),
        20_000,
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
    torques_are_the_inverse_dynamics(
        &rrr_along(path, 12_000, &common::fixtures::rrr_section("dynamics")),
        12_000,
    );
}

/// Without parameter errors: the nominal torques only (their columns, turning values, curve).
#[test]
fn a_timed_line_with_dynamics_and_no_errors_has_its_nominal_torques() {
    torques_are_the_inverse_dynamics(&rrr_along(LINE, 16_000, "dynamics: {}\n"), 16_000);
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

/// Analyses the one trajectory of `cfg` into a folder (as `chainacc analyze` does) and checks
/// its torques against the dynamics kernels.
fn torques_are_the_inverse_dynamics(cfg: &LoadedConfig, samples: usize) {
    let run = common::stream::write(cfg, samples, samples / 4);
    let (chain, t) = (&run.chain, run.trajectory());
    let d = run.settings.dynamics.as_ref().unwrap();
    let with_errors = d.errors.is_some();
    let torques_csv = run.read("AB_torques.csv");
    assert!(run.written.files.iter().all(|(n, _)| n != "AB_torques.csv"));
    let text = String::from_utf8(torques_csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), samples);
    let column = |name: &str| header.iter().position(|h| *h == name).expect(name);

    // The trajectory's torques: those of its kept samples, in order.
    let dynamics = run.written.analysis.dynamics.as_ref().unwrap();
    let tt = &dynamics.trajectories[0];
    let kept = run.kept();
    assert_eq!(tt.samples, kept);
    assert_eq!(tt.states.len(), kept.len());

    // At every kept sample, its row and its state: the inverse dynamics of its q, qd, qdd by
    // both recursions, and the errors of the error set there.
    let mut ws = Workspace::new(&d.model);
    let n = chain.dof();
    for (s, st) in t.samples.iter().zip(&tt.states) {
        let m = s.motion.as_ref().unwrap();
        let row = &rows[s.index];
        assert_eq!(row[0], s.index as f64);
        assert_eq!(row[column("t_s")], m.t);
        let fast = dynamics::rnea(&d.model, &mut ws, &s.q, &m.qd, &m.qdd).to_vec();
        let base = common::rnea::rnea_base_frame(&d.model, &s.q, &m.qd, &m.qdd, true);
        for j in 0..n {
            let name = &chain.joints()[j].name;
            let tau = row[column(&format!("{name}_tau"))];
            assert_near(tau, fast[j], 1e-12, 1.0, "tau by the local recursion");
            assert_near(tau, base[j], 1e-12, 1.0, "tau by the base-frame recursion");
            assert_eq!(st.tau[j], tau);
        }
        let Some(errors) = &d.errors else {
            assert!(st.errors.is_none());
            continue;
        };
        let state = [s.q.as_slice(), m.qd.as_slice(), m.qdd.as_slice()];
        let e = torque_errors(chain, &d.model, &mut ws, state, errors).unwrap();
        let (dq, tool) =
            joint_acceleration_error(chain, &d.model, &mut ws, &s.q, &e.linear).unwrap();
        for (j, joint) in chain.joints().iter().enumerate() {
            let name = &joint.name;
            for (key, v) in [
                ("dtau", e.linear[j]),
                ("dtau_worst", e.worst_case[j]),
                ("dtau_rss", e.rss[j]),
                ("dqdd", dq[j]),
            ] {
                let cell = row[column(&format!("{name}_{key}"))];
                assert_near(
                    cell,
                    v,
                    1e-12,
                    1e-6,
                    &format!("sample {}: {name}_{key}", s.index),
                );
            }
        }
        for (k, key) in ["dax", "day", "daz", "dwx", "dwy", "dwz"]
            .iter()
            .enumerate()
        {
            assert_near(row[column(key)], tool[k], 1e-12, 1e-6, key);
        }
    }

    // The turning values: per joint the torque, and with errors its linear and worst-case errors
    // and the joint-acceleration error, then the tool's acceleration error; each the first
    // largest (smallest) value of its column (written with `{:e}`: the value itself), at that
    // row's u and t, at a kept sample.
    assert_eq!(tt.turning.len(), if with_errors { 3 * 4 + 3 } else { 3 });
    for r in &tt.turning {
        let c = column(
            &r.name
                .replace(".dtau_worst", "_dtau_worst")
                .replace('.', "_"),
        );
        let values: Vec<f64> = rows.iter().map(|r| r[c]).collect();
        let (hi, lo) = common::stream::first_extremes(&values);
        for (e, k) in [(r.max, hi), (r.min, lo)] {
            assert_eq!((e.sample, e.value), (k, rows[k][c]), "{}", r.name);
            assert!((e.u - rows[k][column("u")]).abs() <= 1e-6, "{}", r.name);
            assert_eq!(e.t, Some(rows[k][column("t_s")]), "{}", r.name);
            assert!(
                t.sample(e.sample).is_some(),
                "{} at {} not kept",
                r.name,
                e.sample
            );
        }
    }
    // The figure marks each joint's torque turning values.
    let figure =
        report::torques::trajectory_figure(dynamics, &run.written.analysis.chain.joints, tt);
    for p in &figure.panels {
        assert_eq!(p.markers.len(), 2, "{}", p.title);
    }
    // The summary's dynamics section counts every timed sample.
    let summary = report::summary(&run.written.analysis, "x");
    let dyn_lines = section(&summary, "== Dynamics", "==");
    assert!(
        dyn_lines
            .iter()
            .any(|l| l.contains(&format!("its {samples} timed samples"))),
        "{dyn_lines:?}"
    );

    torque_curves_extremes_kept(
        &header,
        &rows,
        &run.written.analysis.chain.joints,
        with_errors,
        &kept,
    );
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
