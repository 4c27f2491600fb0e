//! analyze's `dynamics.allowed_torque`: the allowed inertial-parameter errors at every point,
//! checked through the forward model (analyze's own `dynamics.errors` set to those errors gives
//! torque errors that reach the allowed torque on the binding joint and stay within it on every
//! joint), against `chainacc dynamics --allowed-torque` at the point's configuration, in the text
//! and HTML reports, and one-line errors naming the key.

use crate::common;
use common::cli::{chainacc, list, run, run_json, run_ok};
use common::fixtures::path;
use common::json::{f64s, parameter_names};
use serde_json::Value;
use std::path::Path;

const ALLOWED: [f64; 3] = [0.5, 1.0, 0.2];

/// A R-R-R config with point P0, the `errors:` lines given (indented) and `allowed_torque`.
fn config(dir: &Path, errors: &str, allowed: &str) -> std::path::PathBuf {
    let f = dir.join("c.yaml");
    let text = format!(
        "robot: {{ urdf: {} }}\n\
         allowed: {{ x: 7.5 mm, y: 7.5 mm, z: 12.5 mm }}\n\
         points:\n  - {{ name: P0, position: [-0.25, 1.5, 1.5] }}\n\
         dynamics:\n{errors}{allowed}",
        path("robots/rrr.urdf")
    );
    std::fs::write(&f, text).unwrap();
    f
}

/// `chainacc analyze CFG --json`, run in the config's (temporary) folder so that its output
/// folder is written there, never into the working tree.
fn analyze_json(cfg: &Path) -> Value {
    run_json(
        chainacc()
            .current_dir(cfg.parent().unwrap())
            .arg("analyze")
            .arg(cfg)
            .arg("--json"),
    )
}

/// The point's dynamics block of an analyze summary.
fn point(v: &Value) -> &Value {
    &v["analysis"]["dynamics"]["points"][0]
}

const ERRORS: &str = "  errors:\n    link2.mass: 2%\n    link3.mass: 2%\n    link3.com.y: 5 mm\n";

fn allowed_line() -> String {
    format!("  allowed_torque: [0.5 N m, \"1 N m\", {}]\n", ALLOWED[2])
}

#[test]
fn allowed_errors_reach_the_allowed_torque_through_the_forward_model() {
    let dir = tempfile::tempdir().unwrap();
    let v = analyze_json(&config(dir.path(), ERRORS, &allowed_line()));
    let a = &point(&v)["allowed_inertial_errors"];
    assert_eq!(f64s(&a["allowed_torque"]), ALLOWED);
    let names = parameter_names(a);
    // The MD-type parameters of `errors`, in their order.
    assert_eq!(names, ["link2.mass", "link3.mass", "link3.com.y"]);
    let joints: Vec<String> = v["analysis"]["chain"]["joints"]
        .as_array()
        .unwrap()
        .iter()
        .map(|j| j.as_str().unwrap().to_string())
        .collect();
    for method in ["equal_errors", "equal_effects"] {
        let values = f64s(&a[method]["values"]);
        // analyze again with those errors as the parameter errors: the torque errors' worst case.
        let errors: String = std::iter::once("  errors:\n".to_string())
            .chain(
                names
                    .iter()
                    .zip(&values)
                    .map(|(n, e)| format!("    {n}: {e:?}\n")),
            )
            .collect();
        let sub = tempfile::tempdir().unwrap();
        let w = analyze_json(&config(sub.path(), &errors, ""));
        let worst = f64s(&point(&w)["torques"]["errors"]["worst_case"]);
        for (i, t) in ALLOWED.iter().enumerate() {
            assert!(
                worst[i] <= t * (1.0 + 1e-9),
                "{method}, joint {i}: {worst:?}"
            );
        }
        // Each parameter's binding joint is reached: by equal errors every parameter binds at
        // the same joint, whose worst case is then its allowed torque; by equal effects the
        // binding joint of a parameter gets exactly its share from it.
        let binding: Vec<usize> = a[method]["binding_joint"]
            .as_array()
            .unwrap()
            .iter()
            .map(|j| {
                joints
                    .iter()
                    .position(|n| n == j.as_str().unwrap())
                    .unwrap()
            })
            .collect();
        if method == "equal_errors" {
            let b = binding[0];
            assert!(binding.iter().all(|&x| x == b), "{binding:?}");
            assert!(
                (worst[b] - ALLOWED[b]).abs() < 1e-9 * ALLOWED[b],
                "{method}: {worst:?}"
            );
        } else {
            // Each parameter alone: its worst case per joint is its effect there.
            let alone: Vec<Vec<f64>> = (0..names.len())
                .map(|k| {
                    let one = format!("  errors:\n    {}: {:?}\n", names[k], values[k]);
                    let sub = tempfile::tempdir().unwrap();
                    let w = analyze_json(&config(sub.path(), &one, ""));
                    f64s(&point(&w)["torques"]["errors"]["worst_case"])
                })
                .collect();
            for (k, &b) in binding.iter().enumerate() {
                // The binding joint's allowed torque shared equally among the parameters that
                // move it.
                let largest = alone.iter().map(|e| e[b]).fold(0.0, f64::max);
                let moving = alone.iter().filter(|e| e[b] > 1e-12 * largest).count();
                let expected = ALLOWED[b] / moving as f64;
                assert!(
                    (alone[k][b] - expected).abs() < 1e-9 * expected,
                    "{method}, {}: {} vs {expected}",
                    names[k],
                    alone[k][b]
                );
            }
        }
    }
}

#[test]
fn analyze_gives_what_the_dynamics_command_gives_at_the_point() {
    let dir = tempfile::tempdir().unwrap();
    let v = analyze_json(&config(dir.path(), ERRORS, &allowed_line()));
    let q = f64s(&point(&v)["q"]);
    let params = dir.path().join("params.yaml");
    std::fs::write(
        &params,
        "link2.mass: 2%\nlink3.mass: 2%\nlink3.com.y: 5 mm\n",
    )
    .unwrap();
    let mut cmd = chainacc();
    cmd.args([
        "dynamics",
        &path("robots/rrr.urdf"),
        "--joints",
        &list(&q),
        "--allowed-torque",
        &list(&ALLOWED),
        "--json",
        "--params",
    ])
    .arg(&params);
    let d = run_json(&mut cmd);
    assert_eq!(
        d["allowed_inertial_errors"],
        point(&v)["allowed_inertial_errors"]
    );
}

#[test]
fn without_errors_every_nonzero_inertial_parameter_and_the_reports_show_them() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = config(dir.path(), "", &allowed_line());
    let out = dir.path().join("out");
    let text = run_ok(
        chainacc()
            .args(["analyze", "--verbose"])
            .arg(&cfg)
            .arg("--out")
            .arg(&out),
    );
    let v: Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    let a = &point(&v)["allowed_inertial_errors"];
    let names = parameter_names(a);
    for n in ["link1.mass", "link2.mass", "link3.mass", "link3.com.y"] {
        assert!(names.iter().any(|x| x == n), "{names:?}");
    }
    assert!(text.contains(
        "allowed inertial-parameter errors for allowed torque errors 0.5 N m, 1 N m, 0.2 N m"
    ));
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(html.contains("allowed inertial-parameter errors for allowed torque errors"));
    // Every parameter's equal-errors value is a row of the text table.
    for (k, n) in names.iter().enumerate() {
        let e = a["equal_errors"]["values"][k].as_f64().unwrap();
        let row = text
            .lines()
            .find(|l| l.split_whitespace().next() == Some(n.as_str()))
            .unwrap_or_else(|| panic!("no row for {n}"));
        assert!(row.contains(&format!("{e:.6e}")), "{row}");
    }
}

#[test]
fn bad_allowed_torques_are_one_line_errors_naming_the_key() {
    let dir = tempfile::tempdir().unwrap();
    for (line, expected) in [
        (
            "  allowed_torque: [1, 2]\n",
            "2 values given for a chain of 3 joints",
        ),
        ("  allowed_torque: [1 N, 2, 3]\n", "is not a torque"),
        ("  allowed_torque: [1, -2, 3]\n", "is not positive"),
    ] {
        let cfg = config(dir.path(), ERRORS, line);
        let (ok, _, err) = run(chainacc().current_dir(dir.path()).arg("analyze").arg(&cfg));
        assert!(!ok, "{line}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(err.contains("dynamics.allowed_torque"), "{err}");
        assert!(err.contains(expected), "{err}");
        assert!(err.contains("c.yaml"), "{err}");
    }
}
