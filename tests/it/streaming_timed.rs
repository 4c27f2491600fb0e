//! A long timed trajectory (`chainacc::analysis::stream`): timed once up front, each block given
//! its motion, the motion peaks gathered as running reductions, and on a redundant chain the
//! minimum-norm path integrated block after block. Checked against independent references: on a
//! trapezoidal R-R-R line every CSV row's time, tool velocity and acceleration are those of the
//! profile in closed form, each kept sample's joint rates give the tool's velocity through the
//! Jacobian and its joint accelerations its acceleration (with the Jacobian's rate by finite
//! differences), the speed peaks where the cruise starts; on the UR5 each kept sample is on the
//! path and its joint rates are the minimum-norm ones.

use crate::common;
use chainacc::analysis;
use chainacc::config::{LoadedConfig, Source};
use chainacc::kinematics::trajectory::{self, PathPoint};
use chainacc::{fk, jacobian};
use common::stream::{assert_near, column, table};
use nalgebra::{DMatrix, DVector, Vector3};

/// An R-R-R line of 0.5 m at the tool point's limits, trapezoidal: 0.5 s up to 0.25 m/s at
/// 0.5 m/s^2, 1.5 s of cruise, 0.5 s down.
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

/// The UR5's tool point (6 joints for 3 coordinates: redundant, the minimum-norm path) through
/// the waypoints [`UR5_WAYPOINTS`], quintic on each leg.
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

const UR5_WAYPOINTS: [[f64; 3]; 3] = [[0.50, -0.10, 0.25], [0.50, 0.10, 0.25], [0.45, 0.10, 0.30]];

/// The trapezoid of [`rrr`] at path length `s` (m): time, speed and acceleration along the path.
fn trapezoid(s: f64) -> (f64, f64, f64) {
    let (v, a, length) = (0.25, 0.5, 0.5);
    let ramp = v * v / (2.0 * a);
    if s < ramp {
        let t = (2.0 * s / a).sqrt();
        (t, a * t, a)
    } else if s <= length - ramp {
        (v / a + (s - ramp) / v, v, 0.0)
    } else {
        let total = 2.0 * v / a + (length - 2.0 * ramp) / v;
        let left = (2.0 * (length - s) / a).sqrt();
        (total - left, a * left, -a)
    }
}

/// `cell` holds `v` to the digits printed.
#[track_caller]
fn assert_printed(cell: &str, v: f64, what: &str) {
    let digits = cell.split_once('.').map_or(0, |(_, d)| d.len()) as i32;
    let printed: f64 = cell.parse().unwrap();
    assert!(
        (printed - v).abs() <= 0.5001 * 10f64.powi(-digits) + 1e-12 * v.abs(),
        "{what}: '{cell}' vs {v}"
    );
}

/// `J qdd + (dJ/dt) qd` at `q`: the tool point's acceleration, the Jacobian's rate by central
/// differences along `qd`.
fn acceleration_by_differences(
    chain: &chainacc::model::Chain,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> Vector3<f64> {
    let h = 1e-6;
    let at = |sign: f64| -> Vec<f64> { q.iter().zip(qd).map(|(a, b)| a + sign * h * b).collect() };
    let jdot = (jacobian::point(chain, &at(1.0)) - jacobian::point(chain, &at(-1.0))) / (2.0 * h);
    let (qd, qdd) = (
        DVector::from_column_slice(qd),
        DVector::from_column_slice(qdd),
    );
    jacobian::point(chain, q) * qdd + jdot * qd
}

#[test]
fn a_long_trapezoidal_line_has_the_profiles_motion_at_every_sample() {
    let samples = 20_000;
    let run = common::stream::write(&rrr(samples), samples, samples / 4);
    let t = run.trajectory();
    let timing = t.timing.as_ref().unwrap();
    assert_eq!(timing.configurations, "inverse kinematics");
    assert_near(timing.duration, 2.5, 1e-12, 1.0, "duration");
    let path_length = |k: usize| 0.5 * k as f64 / (samples - 1) as f64;

    // Every row: the time, the tool's velocity and acceleration of the profile, along x only.
    let (header, rows) = table(&run.read("AB.csv"));
    assert_eq!(rows.len(), samples);
    let c = |name: &str| column(&header, name);
    let (ct, cv, ca) = (c("t_s"), c("vx_m/s"), c("ax_m/s^2"));
    for (k, row) in rows.iter().enumerate() {
        let (time, speed, acceleration) = trapezoid(path_length(k));
        assert_printed(&row[ct], time, "t");
        assert_printed(&row[cv], speed, "vx");
        assert_printed(&row[cv + 1], 0.0, "vy");
        assert_printed(&row[cv + 2], 0.0, "vz");
        assert_printed(&row[ca], acceleration, "ax");
        assert_printed(&row[ca + 1], 0.0, "ay");
        assert_printed(&row[ca + 2], 0.0, "az");
    }

    // Every kept sample: its joint rates give the tool's velocity through the Jacobian, its
    // joint accelerations the tool's acceleration (to the finite differences' accuracy).
    for s in &t.samples {
        let m = s.motion.as_ref().unwrap();
        let (time, speed, acceleration) = trapezoid(path_length(s.index));
        assert_near(m.t, time, 1e-9, 1.0, "t");
        let v = jacobian::point(&run.chain, &s.q) * DVector::from_column_slice(&m.qd);
        common::compare::assert_close(v.as_slice(), &[speed, 0.0, 0.0], 1e-9, "J qd");
        let a = acceleration_by_differences(&run.chain, &s.q, &m.qd, &m.qdd);
        common::compare::assert_close(a.as_slice(), &[acceleration, 0.0, 0.0], 1e-6, "accel");
    }

    // The speed peaks where the cruise starts (the first sample at 0.25 m/s), the acceleration
    // at the first sample; both kept.
    let p = &timing.peaks;
    let cruise = (0..samples).find(|&k| path_length(k) >= 0.0625).unwrap();
    assert_eq!(p.speed.sample, cruise);
    assert_near(p.speed.value, 0.25, 1e-12, 1.0, "peak speed");
    assert_near(
        p.speed.t,
        trapezoid(path_length(cruise)).0,
        1e-9,
        1.0,
        "its time",
    );
    assert_eq!(p.acceleration.sample, 0);
    assert_near(p.acceleration.value, 0.5, 1e-9, 1.0, "peak acceleration");
    for peak in [
        p.speed,
        p.acceleration,
        p.angular_speed,
        p.angular_acceleration,
    ] {
        let s = common::stream::kept_sample(t, peak.sample);
        assert_eq!(s.motion.as_ref().unwrap().t, peak.t);
    }
    // The angular peaks: no row's magnitude is larger (to the digits printed).
    let (cw, cal) = (c("wx_deg/s"), c("alphax_deg/s^2"));
    let norm = |row: &[String], c0: usize| {
        (0..3)
            .map(|i| row[c0 + i].parse::<f64>().unwrap().to_radians().powi(2))
            .sum::<f64>()
            .sqrt()
    };
    for row in &rows {
        assert!(norm(row, cw) <= p.angular_speed.value + 1e-7);
        assert!(norm(row, cal) <= p.angular_acceleration.value + 1e-7);
    }

    // Every plotted column's extremes in each of the figure's stretches are at kept samples.
    let plotted: Vec<usize> = (0..header.len())
        .filter(|&i| {
            let h = &header[i];
            h.starts_with("joint")
                || h.starts_with("tol_")
                || h == "condition_number"
                || [
                    "vx_", "vy_", "vz_", "wx_", "wy_", "wz_", "ax_", "ay_", "az_", "alpha",
                ]
                .iter()
                .any(|p| h.starts_with(p))
        })
        .collect();
    assert_eq!(plotted.len(), 3 + 2 * 4 * 3 + 1 + 12, "{header:?}");
    common::stream::stretch_extremes_kept(&header, &rows, &plotted, &run.kept());
}

#[test]
fn a_long_timed_redundant_path_follows_the_minimum_norm_path_block_by_block() {
    let samples = 10_000;
    // (six joints: more plotted quantities, more extremes kept)
    let run = common::stream::write(&ur5(samples), samples, samples / 2);
    let t = run.trajectory();
    let timing = t.timing.as_ref().unwrap();
    assert_eq!(timing.configurations, "minimum-norm path");
    assert_eq!(timing.legs.len(), 2);
    let waypoints = trajectory::sample(&run.spec().path, samples).unwrap();
    let legs: Vec<Vector3<f64>> = UR5_WAYPOINTS
        .windows(2)
        .map(|w| Vector3::from(w[1]) - Vector3::from(w[0]))
        .collect();
    let first = legs[0].norm();
    let total = first + legs[1].norm();
    let mut times = Vec::new();
    for s in &t.samples {
        let m = s.motion.as_ref().unwrap();
        times.push(m.t);
        // On the path.
        let PathPoint::Position(target) = waypoints[s.index].at else {
            unreachable!("a tool-point path")
        };
        let p = fk::tool_point(&run.chain, &s.q);
        common::compare::assert_close(p.as_slice(), target.as_slice(), 1e-9, "on the path");
        // The joint rates give the tool the path's velocity, and are the smallest that do: they
        // lie in the row space of the Jacobian (nothing along its null space).
        let along = waypoints[s.index].u * total;
        let dir = if along <= first { legs[0] } else { legs[1] }.normalize();
        let j = jacobian::point(&run.chain, &s.q);
        let qd = DVector::from_column_slice(&m.qd);
        let v = &j * &qd;
        common::compare::assert_close(v.as_slice(), (dir * m.sd).as_slice(), 1e-9, "J qd");
        let jd = DMatrix::from_iterator(3, 6, j.iter().copied());
        let pinv = jd.transpose() * (&jd * jd.transpose()).try_inverse().unwrap();
        let null = (DMatrix::identity(6, 6) - &pinv * &jd) * &qd;
        assert!(
            null.norm() <= 1e-9 * qd.norm().max(1.0),
            "sample {}",
            s.index
        );
    }
    assert!(times.windows(2).all(|w| w[0] < w[1]));
    assert_eq!(times[0], 0.0);
    assert_near(
        *times.last().unwrap(),
        timing.duration,
        1e-12,
        1.0,
        "the last sample's time",
    );
}

/// Whatever a long timed trajectory asks for (dynamics, geometric errors, certification, every
/// branch), it is accepted beyond the 10^5 samples that once had to fit in memory, and keeps only
/// some of its samples.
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
