//! `geometric_errors.allowed_velocity` and `.allowed_acceleration` of `chainacc analyze` through
//! the real binary (issue 11, item 5): the smallest allowed joint-rate (joint-acceleration)
//! errors along a timed trajectory, fed back as `J.qd` (`J.qdd`) errors through `chainacc
//! errors --vel` at their sample with the held joint value errors and the geometric errors, give
//! a worst-case velocity (acceleration) error equal to the allowed one on the binding row; and
//! one-line config errors naming the key.

use serde_json::Value;

use crate::common;
use common::cli::{chainacc, run_json};
use common::fixtures::path;

/// The geometric errors of the config, also written to the parameter file of `errors`.
const GEOMETRIC: &str = "    joint2.origin.z: 0.05 mm
    joint3.origin.y: 0.05 mm
    joint2.origin.ry: 0.01 deg
    joint3.axis.kz: 0.1 mrad
    tool.x: 0.05 mm
";

fn config(allowed: &str) -> String {
    format!(
        "robot:
  urdf: {urdf}
  tool: {{ xyz: [0.15, 0.60, 0.40] }}
allowed: {{ x: 7.5 mm, y: 7.5 mm, z: 12.5 mm }}
methods: [equal-errors, equal-effects]
geometric_errors:
  parameters:
{GEOMETRIC}    joint1.q: 0.001 deg
{allowed}
trajectories:
  - name: AB
    line: {{ from: [-0.50, 1.50, 1.50], to: [0.00, 1.50, 1.50] }}
    samples: 21
    seed: [\"15 deg\", \"37 deg\", \"-79 deg\"]
    timing: {{ duration: 2 s, profile: quintic }}
",
        urdf = path("robots/rrr.urdf")
    )
}

fn write(dir: &tempfile::TempDir, name: &str, text: &str) -> std::path::PathBuf {
    let p = dir.path().join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn list(v: &Value) -> String {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| format!("{:e}", x.as_f64().unwrap()))
        .collect::<Vec<_>>()
        .join(",")
}

/// Per level and rule, the joint minima fed back at their samples.
#[test]
fn smallest_allowed_rate_errors_fed_back_reach_the_allowed_error_on_the_binding_row() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = write(
        &dir,
        "c.yaml",
        &config(
            "  allowed_velocity: { x: 20 mm/s, y: 20 mm/s, z: 20 mm/s }\n  \
             allowed_acceleration: { x: 50 mm/s^2, rz: 5 deg/s^2 }",
        ),
    );
    let out = dir.path().join("out");
    let v = run_json(
        chainacc()
            .arg("analyze")
            .arg(&cfg)
            .arg("--out")
            .arg(&out)
            .args(["--json", "-q"]),
    );
    assert!(out.join("AB_rates.csv").exists());
    let t = &v["analysis"]["trajectories"][0];
    let minima = t["rate_minima"].as_array().unwrap();
    assert_eq!(minima.len(), 4, "{minima:?}");
    let mut checked = 0;
    for m in minima {
        let level = m["level"].as_str().unwrap();
        let method = m["method"].as_str().unwrap();
        for jm in m["joints"].as_array().unwrap() {
            let k = jm["sample"].as_u64().unwrap() as usize;
            let s = &t["samples"][k];
            let rates = &s["allowed_rates"];
            let r = rates[level]
                .as_array()
                .unwrap()
                .iter()
                .find(|r| r["method"] == method)
                .unwrap();
            // Equal errors: the all-rows errors bind on the row of the smallest budget; equal
            // effects: each row's own errors bind on that row (the all-rows minimum per joint of
            // equal effects is conservative on every row).
            let mut cases: Vec<(Vec<Value>, Option<String>)> = Vec::new();
            if method == "equal-errors" {
                cases.push((r["combined"].as_array().unwrap().clone(), None));
            } else {
                for a in r["axes"].as_array().unwrap() {
                    cases.push((
                        a["joints"].as_array().unwrap().clone(),
                        Some(a["axis"].as_str().unwrap().to_string()),
                    ));
                }
            }
            for (rates_given, only_row) in cases {
                let ratio = fed_back(&dir, level, s, rates, &rates_given, r, only_row.as_deref());
                // Equal effects gives each of the n joints 1/n of the budget left `A - H`; a joint
                // that does not move the row (unconstrained) leaves its share unused.
                let expected = match &only_row {
                    None => 1.0,
                    Some(row) => {
                        let i = r["allowed"]
                            .as_array()
                            .unwrap()
                            .iter()
                            .position(|a| a[0] == row.as_str())
                            .unwrap();
                        let a = r["allowed"][i][1].as_f64().unwrap();
                        let h = r["held"][i].as_f64().unwrap();
                        let n = rates_given.len() as f64;
                        let used = rates_given.iter().filter(|v| v.is_number()).count() as f64;
                        (h + used / n * (a - h)) / a
                    }
                };
                assert!(
                    (ratio / expected - 1.0).abs() < 1e-9,
                    "{level} {method} {only_row:?} at sample {k}: worst/allowed {ratio}"
                );
            }
            checked += 1;
        }
    }
    assert_eq!(checked, 12);
}

/// The largest worst-case/allowed ratio over the limited rows (or on `only_row`) of `errors
/// --vel` at sample `s` with the held joint value errors, the geometric errors and the given
/// rate (or acceleration) errors.
fn fed_back(
    dir: &tempfile::TempDir,
    level: &str,
    s: &Value,
    rates: &Value,
    given: &[Value],
    r: &Value,
    only_row: Option<&str>,
) -> f64 {
    let joints = ["joint1", "joint2", "joint3"];
    let suffix = if level == "velocity" { "qd" } else { "qdd" };
    let mut params = GEOMETRIC.replace("    ", "");
    for (j, name) in joints.iter().enumerate() {
        let held = rates["held_q"][j].as_f64().unwrap();
        let rate = given[j].as_f64().unwrap_or(0.0);
        params.push_str(&format!("{name}.q: {held:e}\n{name}.{suffix}: {rate:e}\n"));
    }
    let p = write(dir, "params.yaml", &params);
    let e = run_json(
        chainacc()
            .arg("errors")
            .arg(path("robots/rrr.urdf"))
            .args(["--tool", "0.15,0.60,0.40", "--joints", &list(&s["q"])])
            .arg("--params")
            .arg(&p)
            .args(["--vel", &list(&s["motion"]["qd"])])
            .args(["--acc", &list(&s["motion"]["qdd"]), "--json"]),
    );
    let worst = &e[level]["worst_case"];
    r["allowed"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|a| only_row.is_none_or(|o| a[0] == o))
        .map(|a| {
            let row = a[0].as_str().unwrap();
            let i = ["x", "y", "z", "rx", "ry", "rz"]
                .iter()
                .position(|&n| n == row)
                .unwrap();
            let w = if i < 3 {
                &worst["linear"][i]
            } else {
                &worst["angular"][i - 3]
            };
            w.as_f64().unwrap() / a[1].as_f64().unwrap()
        })
        .fold(0.0_f64, f64::max)
}

fn config_error(allowed: &str) -> String {
    let dir = tempfile::tempdir().unwrap();
    let cfg = write(&dir, "c.yaml", &config(allowed));
    let out = chainacc()
        .arg("analyze")
        .arg(&cfg)
        .arg("--out")
        .arg(dir.path().join("out"))
        .arg("-q")
        .output()
        .unwrap();
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert_eq!(out.status.code(), Some(1), "stderr: {stderr}");
    assert_eq!(stderr.trim_end().lines().count(), 1, "{stderr}");
    stderr
}

#[test]
fn bad_allowed_velocity_keys_and_units_are_one_line_errors_naming_the_key() {
    let err = config_error("  allowed_velocity: { q: 1 mm/s }");
    assert!(
        err.contains("geometric_errors.allowed_velocity") && err.contains("`q`"),
        "{err}"
    );
    let err = config_error("  allowed_velocity: { x: 1 mm }");
    assert!(err.contains("geometric_errors.allowed_velocity.x"), "{err}");
    let err = config_error("  allowed_acceleration: { rz: 1 deg/s }");
    assert!(
        err.contains("geometric_errors.allowed_acceleration.rz"),
        "{err}"
    );
    let err = config_error("  allowed_velocity: { x: -1 mm/s }");
    assert!(err.contains("geometric_errors.allowed_velocity.x"), "{err}");
    let err = config_error("  allowed_velocity: {}");
    assert!(err.contains("geometric_errors.allowed_velocity"), "{err}");
}
