//! `chainacc dynamics --allowed-torque`: the allowed inertial-parameter errors, checked through
//! an independent path (`chainacc dynamics --params` of those errors), the restriction to the
//! parameters of `--params`, and one-line errors naming the flag.

use crate::common;
use common::cli::{chainacc, list, run, run_json};
use common::fixtures::path;
use common::json::{f64s, parameter_names};
use serde_json::Value;

use common::cli::{PUMA_Q as Q, puma_dynamics};
const ALLOWED: [f64; 6] = [2.0, 1.0, 0.5, 0.1, 0.1, 0.05];

fn puma_cmd() -> assert_cmd::Command {
    let mut c = puma_dynamics();
    c.arg("--json");
    c
}

/// The torque errors (`torque_error` block) of the errors `values` of `names` by
/// `chainacc dynamics --params`.
fn torque_error_of(dir: &std::path::Path, names: &[String], values: &[f64]) -> Value {
    let f = dir.join("allowed.yaml");
    let text: String = names
        .iter()
        .zip(values)
        .map(|(n, v)| format!("{n}: {v:?}\n"))
        .collect();
    std::fs::write(&f, text).unwrap();
    let v = run_json(puma_cmd().arg("--params").arg(&f));
    let e = v["torque_error"].clone();
    assert_eq!(names, parameter_names(&e));
    e
}

#[test]
fn equal_errors_use_the_allowed_torque_of_the_binding_joint() {
    let v = run_json(puma_cmd().args(["--allowed-torque", &list(&ALLOWED)]));
    let a = &v["allowed_inertial_errors"];
    assert_eq!(f64s(&a["allowed_torque"]), ALLOWED);
    let names = parameter_names(a);
    assert!(names.len() > 20 && names.contains(&"link2.mass".to_string()));
    let nominal: Vec<f64> = a["parameters"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["nominal"].as_f64().unwrap())
        .collect();
    let ee = f64s(&a["equal_errors"]["values"]);
    // Equal errors: every parameter the same relative error.
    let rel = ee[0] / nominal[0].abs();
    assert!(
        ee.iter()
            .zip(&nominal)
            .all(|(e, n)| (e / n.abs() - rel).abs() < 1e-12 * rel)
    );
    let binding = a["equal_errors"]["binding_joint"][0].as_str().unwrap();
    let b = v["joints"]
        .as_array()
        .unwrap()
        .iter()
        .position(|j| j == binding)
        .unwrap();
    let dir = tempfile::tempdir().unwrap();
    let e = torque_error_of(dir.path(), &names, &ee);
    let worst = f64s(&e["worst_case"]);
    assert!(
        (worst[b] - ALLOWED[b]).abs() < 1e-9 * ALLOWED[b],
        "{worst:?}"
    );
    for i in 0..6 {
        assert!(
            worst[i] <= ALLOWED[i] * (1.0 + 1e-9),
            "joint {i}: {worst:?}"
        );
    }
    // Signs by the binding joint's sensitivities: the linear error reaches the allowed one.
    let s = &e["sensitivity"][b];
    let signed: Vec<f64> = ee
        .iter()
        .enumerate()
        .map(|(k, v)| v.copysign(s[k].as_f64().unwrap()))
        .collect();
    let e = torque_error_of(dir.path(), &names, &signed);
    let linear = f64s(&e["linear"]);
    assert!(
        (linear[b] - ALLOWED[b]).abs() < 1e-9 * ALLOWED[b],
        "{linear:?}"
    );
    let worst = f64s(&e["worst_case"]);
    assert!(
        worst
            .iter()
            .zip(ALLOWED)
            .all(|(w, t)| *w <= t * (1.0 + 1e-9))
    );
}

#[test]
fn equal_effects_hold_on_every_joint() {
    let v = run_json(puma_cmd().args(["--allowed-torque", &list(&ALLOWED)]));
    let a = &v["allowed_inertial_errors"];
    let names = parameter_names(a);
    let ef: Vec<Option<f64>> = a["equal_effects"]["values"]
        .as_array()
        .unwrap()
        .iter()
        .map(Value::as_f64)
        .collect();
    let (n, vals): (Vec<String>, Vec<f64>) = names
        .iter()
        .zip(&ef)
        .filter_map(|(n, v)| v.map(|v| (n.clone(), v)))
        .unzip();
    let dir = tempfile::tempdir().unwrap();
    let e = torque_error_of(dir.path(), &n, &vals);
    let worst = f64s(&e["worst_case"]);
    for i in 0..6 {
        assert!(
            worst[i] <= ALLOWED[i] * (1.0 + 1e-9),
            "joint {i}: {worst:?}"
        );
    }
    // Not vacuous: the values are of the size of the allowed ones.
    assert!(worst.iter().zip(ALLOWED).any(|(w, t)| *w > 0.1 * t));
}

#[test]
fn params_restrict_the_parameters_and_the_text_names_them() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("errors.yaml");
    std::fs::write(&f, "link2.mass: 1%\nlink3.mass: 1%\nlink3.com.x: 2 mm\n").unwrap();
    let v = run_json(
        puma_cmd()
            .args(["--allowed-torque", &list(&ALLOWED), "--params"])
            .arg(&f),
    );
    let a = &v["allowed_inertial_errors"];
    assert_eq!(parameter_names(a), ["link2.mass", "link3.mass"]);
    assert_eq!(a["left_out"][0], "link3.com.x");
    let mut c = chainacc();
    c.args([
        "dynamics",
        &path("robots/puma560.urdf"),
        "--joints",
        &list(&Q),
        "--allowed-torque",
        &list(&ALLOWED),
        "--params",
    ])
    .arg(&f);
    let (ok, out, err) = run(&mut c);
    assert!(ok, "{err}");
    assert!(
        out.contains("allowed inertial-parameter errors")
            && out.contains("equal errors")
            && out.contains("equal effects")
            && out.contains("link3.mass"),
        "{out}"
    );
}

#[test]
fn a_wrong_count_is_a_one_line_error_naming_the_flag() {
    for bad in ["1,2", "1,2,3,4,5,x", "1,2,3,4,5,-1"] {
        let (ok, _, err) = run(puma_cmd().args(["--allowed-torque", bad]));
        assert!(!ok);
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(err.contains("--allowed-torque"), "{err}");
    }
}

#[test]
fn torques_with_units_equal_the_bare_si_values() {
    // 2 N m, 1 N m, 0.5 N m, 0.1 N m, 0.1 N m, 0.05 N m in five spellings.
    let with_units = "2 N m,1Nm,500 mN m,0.1 N*m,0.1,50mN m";
    let bare = run_json(puma_cmd().args(["--allowed-torque", &list(&ALLOWED)]));
    let units = run_json(puma_cmd().args(["--allowed-torque", with_units]));
    assert_eq!(
        f64s(&units["allowed_inertial_errors"]["allowed_torque"]),
        ALLOWED
    );
    assert_eq!(bare, units);
}

#[test]
fn a_force_for_a_revolute_joint_is_refused_naming_the_joint() {
    let cases = [
        ("2 N,1,0.5,0.1,0.1,0.05", "is not a torque (N m)"),
        ("2 kg,1,0.5,0.1,0.1,0.05", "unknown unit 'kg'"),
        ("2,1,0.5,0.1,0.1,-0.05 N m", "is not positive"),
    ];
    for (bad, needle) in cases {
        let (ok, _, err) = run(puma_cmd().args(["--allowed-torque", bad]));
        assert!(!ok);
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(
            err.contains("--allowed-torque") && err.contains(needle),
            "{bad}: {err}"
        );
    }
    let (_, _, err) = run(puma_cmd().args(["--allowed-torque", "2 N,1,0.5,0.1,0.1,0.05"]));
    assert!(err.contains("(joint '"), "names the joint: {err}");
}

/// The library's [`allowed_inertial_at`] (the one implementation the binary and analyze share)
/// gives the binary's numbers, parameter by parameter, by both methods.
#[test]
fn the_library_gives_the_binary_numbers() {
    use chainacc::dynamics::allowed_inertial::allowed_inertial_at;
    use common::cli::{PUMA_QD, PUMA_QDD};
    let chain =
        chainacc::urdf::load_chain(path("robots/puma560.urdf"), &Default::default()).unwrap();
    let model = chainacc::dynamics::Model::new(&chain).unwrap();
    let mut ws = chainacc::dynamics::Workspace::new(&model);
    let r = allowed_inertial_at(
        &chain,
        &model,
        &mut ws,
        [&Q, &PUMA_QD, &PUMA_QDD],
        &ALLOWED,
        None,
    )
    .unwrap();
    let v = run_json(puma_cmd().args(["--allowed-torque", &list(&ALLOWED)]));
    let a = &v["allowed_inertial_errors"];
    for m in &r.methods {
        assert_eq!(parameter_names(a), m.parameters);
        let key = m.method.name().replace('-', "_");
        let binary = a[&key]["values"].as_array().unwrap();
        assert_eq!(binary.len(), m.combined.len());
        for (b, c) in binary.iter().zip(&m.combined) {
            assert_eq!(b.as_f64(), c.value(), "{key}");
        }
    }
}
