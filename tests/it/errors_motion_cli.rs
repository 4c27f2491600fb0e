//! `chainacc errors --vel --acc --allowed-vel --allowed-acc` through the real binary: the
//! velocity and acceleration blocks of the JSON (issue 11), the rate errors `J.qd`, `J.qdd` of a
//! parameter file, and one-line errors naming the flag or the parameter.

use assert_cmd::Command;
use std::path::PathBuf;

use crate::common;
use common::cli::{chainacc, fails, run_json};
use common::fixtures::path;

fn params_file(dir: &tempfile::TempDir, text: &str) -> PathBuf {
    let p = dir.path().join("params.yaml");
    std::fs::write(&p, text).unwrap();
    p
}

fn errors_cmd(params: &PathBuf, extra: &[&str]) -> Command {
    let mut c = chainacc();
    c.arg("errors")
        .arg(path("robots/rrr.urdf"))
        .args(["--joints", "0.3,0.5,-1.0", "--params"])
        .arg(params)
        .args(extra);
    c
}

#[test]
fn vel_and_acc_add_the_velocity_and_acceleration_blocks() {
    let dir = tempfile::tempdir().unwrap();
    let p = params_file(
        &dir,
        "joint2.origin.z: 0.5 mm\njoint1.q: 0.01 deg\njoint1.qd: 0.01 deg/s\njoint2.qdd: 0.1 deg/s^2\n",
    );
    let v = run_json(&mut errors_cmd(
        &p,
        &[
            "--vel",
            "0.1,0.2,0.3",
            "--acc",
            "0.5,0.2,-0.3",
            "--allowed-vel",
            "1 mm/s,1 mm/s,1 mm/s",
            "--allowed-acc",
            "10 mm/s^2,10 mm/s^2,10 mm/s^2",
            "--json",
        ],
    ));
    for level in ["velocity", "acceleration"] {
        for block in [
            "nominal",
            "linear_error",
            "worst_case",
            "exact_error",
            "rss",
        ] {
            for part in ["linear", "angular"] {
                let x = &v[level][block][part];
                assert_eq!(
                    x.as_array().map(|a| a.len()),
                    Some(3),
                    "{level}.{block}.{part}"
                );
            }
        }
    }
    // The pose blocks stay, and E_va has 12 rows of 2 + 2 x 3 columns.
    assert!(v["transfer"].is_array() && v["linear"].is_object());
    let e = v["motion_transfer"].as_array().unwrap();
    assert_eq!(e.len(), 12);
    assert_eq!(e[0].as_array().unwrap().len(), 2 + 6);
    assert_eq!(v["motion_parameters"][2], "joint1.qd");
    // Joint 1's rate error turns the tool about z by 0.01 deg/s, exactly.
    let wz = v["velocity"]["exact_error"]["angular"][2].as_f64().unwrap();
    assert!((wz - 0.01f64.to_radians()).abs() < 1e-12, "{wz}");
    // Linear and exact agree to first order.
    let lin = v["velocity"]["linear_error"]["linear"][0].as_f64().unwrap();
    let exact = v["velocity"]["exact_error"]["linear"][0].as_f64().unwrap();
    assert!(
        (lin - exact).abs() < 1e-2 * lin.abs().max(1e-9),
        "{lin} vs {exact}"
    );
    assert_eq!(v["allowed_rates"].as_array().unwrap().len(), 2);
    assert_eq!(v["allowed_accelerations"].as_array().unwrap().len(), 2);
}

#[test]
fn a_file_of_rate_errors_alone_needs_vel() {
    let dir = tempfile::tempdir().unwrap();
    let p = params_file(&dir, "joint3.qd: 0.02 rad/s\n");
    let v = run_json(&mut errors_cmd(&p, &["--vel", "0,0,1", "--json"]));
    assert_eq!(v["rate_errors"]["qd"][2], 0.02);
    let err = fails(&mut errors_cmd(&p, &[]));
    assert!(err.contains("--vel"), "{err}");
}

#[test]
fn bad_rates_name_the_flag_or_the_parameter() {
    let dir = tempfile::tempdir().unwrap();
    let p = params_file(&dir, "joint2.origin.z: 0.5 mm\n");
    let err = fails(&mut errors_cmd(&p, &["--vel", "1,2"]));
    assert!(err.contains("--vel"), "{err}");
    let err = fails(&mut errors_cmd(&p, &["--vel", "1 mm,0,0"]));
    assert!(err.contains("--vel"), "{err}");
    let err = fails(&mut errors_cmd(
        &p,
        &["--allowed-vel", "1 mm/s,1 mm/s,1 mm/s"],
    ));
    assert!(err.contains("--allowed-vel"), "{err}");
    let err = fails(&mut errors_cmd(
        &p,
        &["--vel", "0,0,1", "--allowed-vel", "1 mm,1 mm,1 mm"],
    ));
    assert!(err.contains("--allowed-vel"), "{err}");
    let q = params_file(&dir, "jont2.qd: 0.1 rad/s\n");
    let err = fails(&mut errors_cmd(&q, &["--vel", "0,0,1"]));
    assert!(err.contains("did you mean 'joint2'"), "{err}");
    let q = params_file(&dir, "joint2.qd: 0.1 mm\n");
    let err = fails(&mut errors_cmd(&q, &["--vel", "0,0,1"]));
    assert!(err.contains("joint2.qd"), "{err}");
}
