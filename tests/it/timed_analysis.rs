//! Timed trajectories in `analyze` (issue 11, item 1): the `timing:` key of a trajectory, its
//! errors (one line, naming the key), and what the reports gain: the samples' time, joint rates
//! and accelerations and tool motion in the JSON and at the end of the CSV, a line per timed
//! trajectory after everything else in the summary, and a motion figure. An untimed trajectory
//! reports exactly what it did before.

use chainacc::analysis::TrajectoryAnalysis;
use chainacc::config::{LoadedConfig, Source};
use chainacc::report;
use std::time::Duration;

use crate::common;
use common::cli::chainacc_within;

const HEAD: &str = "robot: { urdf: ../robots/rrr.urdf, tool: { xyz: [0.15, 0.60, 0.40] } }\n\
                    allowed: { x: 7.5 mm, y: 7.5 mm, z: 12.5 mm }\n";

fn config(yaml: &str) -> LoadedConfig {
    LoadedConfig::parse(yaml.into(), Source::File("configs/x.yaml".into())).unwrap()
}

/// The R-R-R's AB with `timing` appended to the trajectory (empty: untimed).
fn ab(timing: &str, samples: usize) -> String {
    format!(
        "{HEAD}trajectories:\n  - name: AB\n    line: {{ from: [-0.5, 1.5, 1.5], to: [0.0, 1.5, 1.5] }}\n    \
         samples: {samples}\n    seed: [\"15 deg\", \"37 deg\", \"-79 deg\"]\n{timing}"
    )
}

fn analyse(yaml: &str) -> (LoadedConfig, chainacc::analysis::Analysis) {
    let cfg = config(yaml);
    let a = cfg.analyze().unwrap();
    (cfg, a)
}

fn error(yaml: &str) -> String {
    let parsed = LoadedConfig::parse(yaml.into(), Source::File("configs/x.yaml".into()));
    let e = parsed.and_then(|c| c.analyze()).unwrap_err().to_string();
    assert_eq!(e.lines().count(), 1, "not one line: {e}");
    e
}

#[test]
fn a_timed_trajectory_gains_time_rates_and_tool_motion() {
    let (_, untimed) = analyse(&ab("", 21));
    let (cfg, timed) = analyse(&ab("    timing: { duration: 2 s, profile: quintic }\n", 21));
    let (u, t) = (&untimed.trajectories[0], &timed.trajectories[0]);
    assert!(u.timing.is_none() && u.samples.iter().all(|s| s.motion.is_none()));
    let timing = t.timing.as_ref().unwrap();
    assert_eq!(
        (timing.duration, timing.configurations),
        (2.0, "inverse kinematics")
    );
    // Quintic: 15/8 L / T at the middle sample, at rest at both ends.
    let peak = &timing.peaks.speed;
    assert_eq!((peak.sample, peak.t), (10, 1.0));
    assert!((peak.value - 1.875 * 0.5 / 2.0).abs() < 1e-12);
    for (su, st) in u.samples.iter().zip(&t.samples) {
        assert_eq!(
            (su.u, su.s, &su.q, su.position),
            (st.u, st.s, &st.q, st.position)
        );
        let m = st.motion.as_ref().unwrap();
        // Along AB (parallel to x) the tool point moves along x only, at ds/dt.
        assert!((m.tool.velocity[0] - m.sd).abs() < 1e-12 * m.sd.max(1.0));
        assert!(m.tool.velocity[1].abs() < 1e-12 && m.tool.velocity[2].abs() < 1e-12);
        assert!((m.tool.acceleration[0] - m.sdd).abs() < 1e-12);
    }
    let first = t.samples[0].motion.as_ref().unwrap();
    let last = t.samples[20].motion.as_ref().unwrap();
    assert_eq!((first.t, last.t), (0.0, 2.0));
    assert!(first.qd.iter().chain(&last.qd).all(|v| v.abs() < 1e-15));

    // CSV: the untimed columns unchanged, the motion ones after them.
    let csv_u = String::from_utf8(report::trajectory_csv(&untimed, u).unwrap()).unwrap();
    let csv_t = String::from_utf8(report::trajectory_csv(&timed, t).unwrap()).unwrap();
    for (lu, lt) in csv_u.lines().zip(csv_t.lines()) {
        assert!(lt.starts_with(&format!("{lu},")), "{lt}");
    }
    let header = csv_t.lines().next().unwrap();
    assert!(header.ends_with(
        ",condition_number,t_s,qd_joint1_deg/s,qd_joint2_deg/s,qd_joint3_deg/s,\
         qdd_joint1_deg/s^2,qdd_joint2_deg/s^2,qdd_joint3_deg/s^2,vx_m/s,vy_m/s,vz_m/s,\
         wx_deg/s,wy_deg/s,wz_deg/s,ax_m/s^2,ay_m/s^2,az_m/s^2,\
         alphax_deg/s^2,alphay_deg/s^2,alphaz_deg/s^2"
    ));
    let middle: Vec<&str> = csv_t.lines().nth(11).unwrap().split(',').collect();
    let n = middle.len();
    assert_eq!((middle[n - 19], middle[n - 12]), ("1.000000", "0.468750"));

    // Summary: the untimed text, then the timed section.
    let text_u = report::summary(&untimed, "x");
    let text_t = report::summary(&timed, "x");
    let extra = text_t
        .strip_prefix(&text_u)
        .expect("the untimed summary comes first");
    assert_eq!(
        extra,
        "\n== Timed trajectories (tool point, base axes; largest values at the samples) ==\n  \
         AB: 2.000000 s, quintic profile (duration 2 s); speed up to 0.468750 m/s at t = 1.000000 s, \
         acceleration up to 0.715199 m/s^2 at t = 0.378511 s\n"
    );

    // JSON: the samples gain `motion`, the trajectory `timing`.
    let json: serde_json::Value =
        serde_json::from_slice(&report::summary_json(&timed, "x", &cfg.text).unwrap()).unwrap();
    let tj = &json["analysis"]["trajectories"][0];
    assert_eq!(tj["timing"]["spec"]["profile"], "quintic");
    assert_eq!(tj["timing"]["spec"]["rule"]["duration"], 2.0);
    assert_eq!(tj["samples"][10]["motion"]["t"], 1.0);
    assert_eq!(
        tj["samples"][10]["motion"]["qd"].as_array().unwrap().len(),
        3
    );
    assert!(tj["samples"][10]["motion"]["tool"]["angular_acceleration"].is_array());
    let json_u: serde_json::Value =
        serde_json::from_slice(&report::summary_json(&untimed, "x", "").unwrap()).unwrap();
    let uj = &json_u["analysis"]["trajectories"][0];
    assert!(uj.get("timing").is_none() && uj["samples"][0].get("motion").is_none());

    // Files: the motion figure after the other figures, and in the HTML report.
    let files = report::output_files(&timed, "x", &cfg.text).unwrap();
    let names: Vec<&str> = files.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(
        names,
        [
            "summary.json",
            "AB.csv",
            "AB_joints.png",
            "AB_joints.svg",
            "AB_tolerances.png",
            "AB_tolerances.svg",
            "AB_motion.png",
            "AB_motion.svg",
            "report.html"
        ]
    );
    let html = String::from_utf8(files.last().unwrap().1.clone()).unwrap();
    assert!(html.contains("<h3>Timing and tool motion</h3>"));
    assert!(html.contains("aria-label=\"AB: tool velocity and acceleration"));
}

/// The timing of `a`'s only trajectory.
fn only(a: &chainacc::analysis::Analysis) -> &TrajectoryAnalysis {
    &a.trajectories[0]
}

#[test]
fn limits_set_the_duration() {
    // Tool limits: 0.5 s up, 1.5 s at 0.25 m/s, 0.5 s down.
    let (_, a) = analyse(&ab(
        "    timing: { speed: 250 mm/s, acceleration: 0.5 m/s^2, profile: trapezoidal }\n",
        11,
    ));
    let timing = only(&a).timing.as_ref().unwrap();
    assert!((timing.duration - 2.5).abs() < 1e-12);
    assert!((timing.peaks.speed.value - 0.25).abs() < 1e-12);
    // The peak is where the cruise starts: the first sample at 0.25 m/s, at or after 0.5 s.
    assert!(timing.peaks.speed.t >= 0.5 - 1e-12);
    assert!(
        only(&a).samples[timing.peaks.speed.sample - 1]
            .motion
            .as_ref()
            .unwrap()
            .sd
            < 0.25
    );
    // Joint limits, one for all or one per joint.
    for limits in [
        "joint_speed: 20 deg/s",
        "joint_speed: [20 deg/s, 20 deg/s, 0.3490658503988659]",
    ] {
        let (_, a) = analyse(&ab(&format!("    timing: {{ {limits} }}\n"), 41));
        let t = only(&a);
        let largest = t
            .samples
            .iter()
            .flat_map(|s| s.motion.as_ref().unwrap().qd.clone())
            .fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(
            largest <= 20f64.to_radians() * (1.0 + 1e-3),
            "{limits}: {largest}"
        );
        assert!(largest >= 20f64.to_radians() * 0.98, "{limits}: {largest}");
    }
}

#[test]
fn a_redundant_arm_follows_the_minimum_norm_path() {
    let yaml = "robot: { urdf: ../robots/ur5.urdf, base: base_link, tip: tool0, tool: { xyz: [0, 0, 0.1] } }\n\
                allowed: { x: 0.5 mm, y: 0.5 mm, z: 0.5 mm }\n\
                trajectories:\n  - name: Ty\n    line: { from: [0.50, -0.10, 0.25], to: [0.50, 0.30, 0.25] }\n    \
                samples: 21\n    seed: [\"0 deg\", \"-90 deg\", \"90 deg\", \"-90 deg\", \"-90 deg\", \"0 deg\"]\n    \
                timing: { duration: 4 s }\n";
    let (_, a) = analyse(yaml);
    let t = only(&a);
    let timing = t.timing.as_ref().unwrap();
    assert_eq!(timing.configurations, "minimum-norm path");
    assert!((timing.peaks.speed.value - 1.875 * 0.4 / 4.0).abs() < 1e-9);
    let (_, untimed) = analyse(&yaml.replace("    timing: { duration: 4 s }\n", ""));
    for (su, st) in only(&untimed).samples.iter().zip(&t.samples) {
        assert_eq!(su.position, st.position);
    }
}

#[test]
fn timing_errors_name_the_key() {
    let t = |timing: &str| error(&ab(&format!("    timing: {timing}\n"), 11));
    let cases: [(&str, &[&str]); 10] = [
        (
            "{ duration: 2 s, speed: 0.1 m/s }",
            &["trajectory 'AB'.timing: give exactly one of `duration`"],
        ),
        (
            "{ profile: cubic }",
            &["trajectory 'AB'.timing: give exactly one of"],
        ),
        (
            "{ duration: 2 m }",
            &["trajectory 'AB'.timing.duration: '2 m' is not a time"],
        ),
        (
            "{ duration: -1 }",
            &["trajectory 'AB'.timing.duration: -1 s is not positive and finite"],
        ),
        (
            "{ speed: 0.1 m/s, profile: trapezoidal }",
            &["trapezoidal profile with limits needs `acceleration` too"],
        ),
        (
            "{ speed: 0.1 m/s^2 }",
            &["trajectory 'AB'.timing.speed: '0.1 m/s^2' is not a speed (m/s)"],
        ),
        (
            "{ joint_speed: [1, 2] }",
            &["trajectory 'AB'.timing.joint_speed: 2 values given for a chain of 3 joints"],
        ),
        (
            "{ joint_speed: 0.1 m/s }",
            &[
                "trajectory 'AB'.timing.joint_speed (joint 'joint1'): '0.1 m/s' is not an angular speed",
            ],
        ),
        (
            "{ joint_acceleration: [1, 0, 1] }",
            &["trajectory 'AB'.timing.joint_acceleration (joint 'joint2'): 0 is not positive"],
        ),
        (
            "{ durations: 2 s }",
            &["unknown field `durations`", "did you mean `duration`?"],
        ),
    ];
    for (timing, parts) in cases {
        let e = t(timing);
        for p in parts {
            assert!(e.contains(p), "{timing}: '{e}' lacks '{p}'");
        }
    }
    let e = t("{ duration: 2, profile: quadratic }");
    assert!(e.contains("unknown variant `quadratic`"), "{e}");
    let repeated = format!(
        "{HEAD}trajectories:\n  - name: W\n    waypoints: [[-0.5, 1.5, 1.5], [-0.4, 1.5, 1.5], [-0.4, 1.5, 1.5]]\n    \
         samples: 5\n    seed: [\"15 deg\", \"37 deg\", \"-79 deg\"]\n    timing: {{ duration: 1 }}\n"
    );
    let e = error(&repeated);
    assert!(
        e.contains("trajectory 'W'.timing: points 2 and 3 of the path are the same"),
        "{e}"
    );
    // Limits far out of range end in an error, never in a panic or a non-finite number.
    for timing in [
        "{ speed: 1e-320 m/s }",
        "{ acceleration: 1e308, speed: 1e308 }",
    ] {
        if let Ok(a) = config(&ab(&format!("    timing: {timing}\n"), 5)).analyze() {
            let m = a.trajectories[0].samples[2].motion.as_ref().unwrap();
            assert!(m.tool.is_finite() && m.t.is_finite(), "{timing}");
        }
    }
}

#[test]
fn the_binary_prints_one_line_for_a_bad_timing() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.yaml");
    let yaml = ab("    timing: { duration: 2 s, joint_speed: 1 }\n", 5).replace(
        "../robots/rrr.urdf",
        &common::fixtures::rrr_urdf().display().to_string(),
    );
    std::fs::write(&path, yaml).unwrap();
    let out = chainacc_within(Duration::from_secs(30))
        .args(["analyze", path.to_str().unwrap(), "--out"])
        .arg(dir.path().join("o"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(stderr.starts_with("chainacc: error: "), "{stderr}");
    assert!(
        stderr.contains("trajectory 'AB'.timing: give exactly one of"),
        "{stderr}"
    );
}
