//! `chainacc errors`, `chainacc identify` and `chainacc info --dh` through the real binary, and
//! bad parameter files: one line on stderr starting with "chainacc: error:", naming the file and
//! the line, exit status 1.

use assert_cmd::Command;
use std::path::PathBuf;

use crate::common;
use common::cli::{chainacc, fails, run_json, run_ok};
use common::fixtures::path;

const RRR: [&str; 5] = ["--tip", "link3", "--tool", "0.15,0.6,0.4", "--deg"];

fn params_file(dir: &tempfile::TempDir, text: &str) -> PathBuf {
    let p = dir.path().join("params.yaml");
    std::fs::write(&p, text).unwrap();
    p
}

fn errors_cmd(params: &PathBuf) -> Command {
    let mut c = chainacc();
    c.arg("errors")
        .arg(path("robots/rrr.urdf"))
        .args(RRR)
        .args(["--joints", "15,37,-79", "--params"])
        .arg(params);
    c
}

#[test]
fn errors_prints_every_model_and_the_json_has_the_documented_keys() {
    let dir = tempfile::tempdir().unwrap();
    let p = params_file(
        &dir,
        "joint2.origin.z: 0.5 mm\njoint3.axis.ky: 0.2 mrad\njoint1.q: { sigma: 0.01 deg }\ntool.z: -0.1 mm\n",
    );
    let text = run_ok(&mut errors_cmd(&p));
    for part in [
        "4 error parameters",
        "linear E e",
        "second order",
        "exact",
        "worst case",
        "3 sigma",
        "Contributions to the variance of |d|^2 (Pareto):",
        "Transfer matrix E",
    ] {
        assert!(text.contains(part), "missing {part:?} in\n{text}");
    }
    let json = run_json(errors_cmd(&p).arg("--json"));
    assert_eq!(json["parameters"][0], "joint2.origin.z");
    assert_eq!(json["parameters"].as_array().unwrap().len(), 4);
    let transfer = json["transfer"].as_array().unwrap();
    assert_eq!(transfer.len(), 6);
    assert!(transfer.iter().all(|r| r.as_array().unwrap().len() == 4));
    // joint2.origin.z lifts the tool by its own amount: d_z row 1, others 0.
    assert_eq!(transfer[2][0].as_f64().unwrap(), 1.0);
    for key in ["linear", "second_order", "exact", "worst_case"] {
        let p = json[key]["position_error"].as_array().unwrap();
        let o = json[key]["orientation_error"].as_array().unwrap();
        assert_eq!((p.len(), o.len()), (3, 3), "{key}");
    }
    // The worst case is a first-order bound: the exact error may pass it by second-order terms
    // (here 1.4e-8 m on d_x, for errors of 0.5 mm and 0.2 mrad).
    for r in 0..3 {
        let w = json["worst_case"]["position_error"][r].as_f64().unwrap();
        let e = json["exact"]["position_error"][r].as_f64().unwrap();
        assert!(e.abs() <= w + 1e-7, "row {r}: {e} vs {w}");
    }
    assert_eq!(json["sigmas"][2].as_f64().unwrap(), 0.01f64.to_radians());
}

#[test]
fn errors_with_allowed_gives_allowed_and_statistical_tolerances_checked_by_monte_carlo() {
    let dir = tempfile::tempdir().unwrap();
    let p = params_file(
        &dir,
        "joint2.origin.z: 0.5 mm\njoint3.origin.y: 0.2 mm\ntool.z: 0.1 mm\n",
    );
    let json = run_json(errors_cmd(&p).args([
        "--allowed",
        "0.5mm,0.5mm,0.5mm",
        "--samples",
        "20000",
        "--json",
    ]));
    let methods: Vec<&str> = json["allowed_errors"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| a["method"].as_str().unwrap())
        .collect();
    assert_eq!(methods, ["equal-errors", "equal-effects", "optimal"]);
    let s = &json["statistical"];
    assert!(s["joint_probability_bound"].as_f64().unwrap() >= 0.9973 - 1e-12);
    let mc = json["monte_carlo"]["within_all"].as_f64().unwrap();
    let se = json["monte_carlo"]["standard_error"].as_f64().unwrap();
    assert!(mc >= 0.9973 - 4.0 * se, "{mc}");
    let text = run_ok(errors_cmd(&p).args(["--allowed", "0.5mm,0.5mm,0.5mm"]));
    assert!(text.contains("Allowed parameter errors for the allowed pose errors"));
    assert!(text.contains("Sidak's bound"));
}

#[test]
fn errors_explains_a_measured_pose_error_by_minimum_norm_errors() {
    let dir = tempfile::tempdir().unwrap();
    let p = params_file(&dir, "joint2.origin.z: 0\njoint1.origin.x: 0\n");
    let json = run_json(errors_cmd(&p).args(["--measured", "0.1mm,0,0.2mm", "--json"]));
    let e: Vec<f64> = json["min_norm"]["errors"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert!(
        (e[0] - 0.2e-3).abs() < 1e-12 && (e[1] - 0.1e-3).abs() < 1e-12,
        "{e:?}"
    );
    assert_eq!(json["min_norm"]["rank"], 2);
}

#[test]
fn identify_prints_and_explains_the_rank_of_the_rrr_me_model() {
    let text = run_ok(
        chainacc()
            .args(["identify", &path("robots/rrr.urdf")])
            .args(RRR)
            .args(["--model", "me", "--samples", "40"]),
    );
    assert!(text.contains("rank 15 of 21"), "{text}");
    assert!(text.contains("6 combinations cannot be identified"));
    assert!(text.contains(
        "1. moving the axis point of joint1 along its own axis has no effect (joint1.axis.pz)"
    ));
    assert!(text.contains("changing the axis direction of joint3 along itself has no effect"));
    let json = run_json(
        chainacc()
            .args([
                "identify",
                &path("robots/puma560.urdf"),
                "--model",
                "gp",
                "--json",
            ])
            .args(["--samples", "30", "--seed", "3"]),
    );
    let n = json["parameters"].as_array().unwrap().len();
    let rank = json["rank"].as_u64().unwrap() as usize;
    assert!(rank < n && rank > 0);
    assert_eq!(json["combinations"].as_array().unwrap().len(), n - rank);
    let dh = run_json(chainacc().args([
        "identify",
        &path("robots/puma560.urdf"),
        "--model",
        "dh",
        "--json",
    ]));
    assert!(dh["rank"].as_u64().unwrap() > 0);
}

#[test]
fn info_dh_prints_the_table_and_its_json() {
    let text = run_ok(chainacc().args([
        "info",
        &path("robots/panda.urdf"),
        "--tip",
        "panda_link8",
        "--dh",
        "--deg",
    ]));
    assert!(text.contains("modified DH table"));
    assert!(
        text.contains("panda_joint5  revolute   -90.000000  -0.082500"),
        "{text}"
    );
    assert!(
        text.contains(
            "T_tool (the tool frame in DH frame n): xyz (0.000000, 0.000000, 0.107000) m"
        )
    );
    let json = run_json(chainacc().args(["info", &path("robots/puma560.urdf"), "--dh", "--json"]));
    let rows = json["dh"]["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 6);
    assert!((rows[2]["a"].as_f64().unwrap() - 0.4318).abs() < 1e-12);
    assert!((rows[3]["d"].as_f64().unwrap() - 0.4318).abs() < 1e-12);
    // Without --dh the JSON has no "dh" key (the golden files pin the rest).
    let plain = run_json(chainacc().args(["info", &path("robots/puma560.urdf"), "--json"]));
    assert!(plain.get("dh").is_none());
}

#[test]
fn a_misspelt_parameter_gets_a_did_you_mean_with_its_line() {
    let dir = tempfile::tempdir().unwrap();
    let p = params_file(&dir, "joint1.q: 0.01 deg\njoint2.orgin.z: 0.5 mm\n");
    let msg = fails(&mut errors_cmd(&p));
    assert!(
        msg.contains(&format!(
            "{}:2: unknown error parameter 'joint2.orgin.z'; did you mean 'joint2.origin.z'?",
            p.display()
        )),
        "{msg}"
    );
}

#[test]
fn a_parameter_of_no_joint_lists_the_forms() {
    let dir = tempfile::tempdir().unwrap();
    let p = params_file(&dir, "elbow.q: 1 deg\n");
    let msg = fails(&mut errors_cmd(&p));
    assert!(
        msg.contains("unknown error parameter 'elbow.q'; parameters are named J.q"),
        "{msg}"
    );
}

#[test]
fn a_value_of_the_wrong_unit_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let p = params_file(&dir, "joint2.origin.z: 0.5 deg\n");
    let msg = fails(&mut errors_cmd(&p));
    assert!(
        msg.contains(":1: joint2.origin.z: '0.5 deg' is not a length"),
        "{msg}"
    );
    let p = params_file(&dir, "joint2.origin.rx: 3 mm\n");
    assert!(fails(&mut errors_cmd(&p)).contains("'3 mm' is not an angle"));
    let p = params_file(&dir, "joint2.origin.z: 0.5 furlong\n");
    assert!(fails(&mut errors_cmd(&p)).contains("unknown unit 'furlong'"));
    let p = params_file(&dir, "joint2.origin.z: { sigma: -1 mm }\n");
    assert!(fails(&mut errors_cmd(&p)).contains("sigma must be >= 0"));
    let p = params_file(&dir, "joint2.origin.z: { sigam: 1 mm }\n");
    assert!(fails(&mut errors_cmd(&p)).contains("did you mean 'sigma'?"));
}

#[test]
fn a_file_that_is_not_yaml_or_not_a_mapping_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let p = params_file(&dir, "joint2.origin.z: [0.5 mm\n");
    let msg = fails(&mut errors_cmd(&p));
    assert!(msg.contains("not YAML"), "{msg}");
    assert!(msg.contains(&format!("{}:", p.display())));
    let p = params_file(&dir, "- joint2.origin.z\n");
    assert!(
        fails(&mut errors_cmd(&p)).contains("must be a mapping from parameter names to errors")
    );
    let p = params_file(&dir, "");
    assert!(fails(&mut errors_cmd(&p)).contains("no error parameters"));
    let missing = dir.path().join("missing.yaml");
    assert!(fails(&mut errors_cmd(&missing)).contains("missing.yaml"));
}

#[test]
fn dh_parameters_do_not_mix_with_origin_or_axis_parameters() {
    let dir = tempfile::tempdir().unwrap();
    let p = params_file(&dir, "joint2.dh.a: 0.1 mm\njoint2.origin.z: 0.5 mm\n");
    let msg = fails(&mut errors_cmd(&p));
    assert!(
        msg.contains("DH parameters describe the whole chain on their own"),
        "{msg}"
    );
    let p = params_file(
        &dir,
        "joint2.dh.a: 0.1 mm\njoint2.q: 0.01 deg\ntool.x: 0.1 mm\n",
    );
    run_ok(&mut errors_cmd(&p));
}

#[test]
fn identify_refuses_a_sample_count_of_zero() {
    let msg = fails(chainacc().args([
        "identify",
        &path("robots/rrr.urdf"),
        "--model",
        "me",
        "--samples",
        "0",
    ]));
    assert!(msg.contains("--samples must be between 1 and"), "{msg}");
}
