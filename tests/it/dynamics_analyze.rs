//! Issue 12 through the real binary: `chainacc dynamics --params` with MD-type and geometric
//! names mixed, `chainacc identify --model inertial`, and the `dynamics:` section of `analyze`
//! (torque tables, `<trajectory>_torques.csv/.png/.svg`, turning values, summary.json, one-line
//! errors naming the key).

use crate::common;
use chainacc::dynamics::{self, Model, Workspace};
use chainacc::urdf::load_chain;
use common::cli::{chainacc, list, names_in, run, run_json, run_ok};
use common::fixtures::path;
use common::json::f64s;

const Q: [f64; 6] = [0.1, -0.4, 0.7, 1.0, -0.5, 0.3];

#[test]
fn params_mix_inertial_and_geometric_errors() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("errors.yaml");
    std::fs::write(
        &f,
        "link2.mass: 1%\njoint2.q: 0.001\njoint3.origin.x: 0.5 mm\n",
    )
    .unwrap();
    let puma = path("robots/puma560.urdf");
    let mut cmd = chainacc();
    cmd.args([
        "dynamics",
        &puma,
        "--joints",
        &list(&Q),
        "--json",
        "--params",
    ])
    .arg(&f);
    let v = run_json(&mut cmd);
    let e = &v["torque_error"];
    let names: Vec<&str> = e["parameters"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["link2.mass", "joint2.q", "joint3.origin.x"]);
    // The joint column is the gravity torques' derivative along q2: against central differences.
    let chain = load_chain(&puma, &Default::default()).unwrap();
    let model = Model::new(&chain).unwrap();
    let mut ws = Workspace::new(&model);
    let h = 1e-6;
    let mut g = |d: f64| {
        let mut q = Q;
        q[1] += d;
        dynamics::gravity_torque(&model, &mut ws, &q).to_vec()
    };
    let (a, b) = (g(h), g(-h));
    let sens = &e["sensitivity"];
    for i in 0..6 {
        let analytic = sens[i][1].as_f64().unwrap();
        let fd = (a[i] - b[i]) / (2.0 * h);
        assert!(
            (analytic - fd).abs() < 1e-6 * fd.abs().max(1.0),
            "{i}: {analytic} {fd}"
        );
    }
    let (lin, exact, worst) = (
        f64s(&e["linear"]),
        f64s(&e["exact"]),
        f64s(&e["worst_case"]),
    );
    for i in 0..6 {
        assert!(worst[i] >= lin[i].abs() - 1e-15);
        assert!((lin[i] - exact[i]).abs() < 1e-3 * worst[i].max(1e-9) + 1e-9);
    }
    // A standard deviation is refused in one line naming the key.
    std::fs::write(&f, "joint2.q: { sigma: 0.01 deg }\n").unwrap();
    let (ok, _, err) = run(chainacc()
        .args(["dynamics", &puma, "--joints", &list(&Q), "--params"])
        .arg(&f));
    assert!(
        !ok && err.trim_end().lines().count() == 1 && err.contains("joint2.q"),
        "{err}"
    );
}

#[test]
fn identify_inertial_prints_the_rank_and_the_regrouped_parameters() {
    let rrr = path("robots/rrr.urdf");
    let text =
        run_ok(chainacc().args(["identify", &rrr, "--model", "inertial", "--samples", "40"]));
    assert!(
        text.starts_with("base inertial parameters from 40 random states: rank "),
        "{text}"
    );
    assert!(
        text.contains("cannot be told apart") && text.contains("acts as"),
        "{text}"
    );
    let v = run_json(chainacc().args([
        "identify",
        &rrr,
        "--model",
        "inertial",
        "--samples",
        "40",
        "--json",
    ]));
    assert_eq!(v["model"], "inertial");
    assert_eq!(
        v["rank"].as_u64().unwrap() as usize,
        v["base"].as_array().unwrap().len()
    );
    assert_eq!(v["parameters"].as_array().unwrap().len(), 30);
}

fn config(dynamics: &str) -> String {
    format!(
        "robot: {{ urdf: {}, tool: {{ xyz: [0.15, 0.60, 0.40] }} }}\n\
         allowed: {{ x: 7.5 mm, y: 7.5 mm, z: 12.5 mm }}\n\
         points:\n  - name: P0\n    position: [-0.25, 1.50, 1.50]\n    seed: [\"15 deg\", \"37 deg\", \"-79 deg\"]\n\
         trajectories:\n  - name: AB\n    line: {{ from: [-0.5, 1.5, 1.5], to: [0.0, 1.5, 1.5] }}\n    \
         samples: 11\n    seed: [\"15 deg\", \"37 deg\", \"-79 deg\"]\n    timing: {{ duration: 2 s, profile: quintic }}\n\
         {dynamics}",
        path("robots/rrr.urdf")
    )
}

#[test]
fn analyze_reports_torques_their_bands_and_turning_values() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = dir.path().join("dyn.yaml");
    std::fs::write(
        &cfg,
        config("dynamics:\n  errors: { link2.mass: 2%, joint2.origin.z: 0.05 mm, joint2.q: 0.01 deg }\n"),
    )
    .unwrap();
    let out = dir.path().join("out");
    let text = run_ok(
        chainacc()
            .args(["analyze", "--verbose"])
            .arg(&cfg)
            .arg("--out")
            .arg(&out),
    );
    assert!(text.contains("== Dynamics"), "{text}");
    assert!(
        text.contains("point P0: held still") && text.contains("joint2.dtau_worst"),
        "{text}"
    );
    let names = names_in(&out);
    for f in ["AB_torques.csv", "AB_torques.png", "AB_torques.svg"] {
        assert!(names.iter().any(|n| n == f), "{f} missing: {names:?}");
    }
    let csv = std::fs::read_to_string(out.join("AB_torques.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(
        header.starts_with("sample,u,t_s,joint1_tau,joint1_dtau,joint1_dtau_worst"),
        "{header}"
    );
    assert_eq!(csv.lines().count(), 12);
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let d = &json["analysis"]["dynamics"];
    let d = if d.is_null() { &json["dynamics"] } else { d };
    let turning = d["trajectories"][0]["turning"].as_array().unwrap();
    let t2 = turning.iter().find(|t| t["name"] == "joint2.tau").unwrap();
    assert!(t2["max"]["value"].as_f64().unwrap() >= t2["min"]["value"].as_f64().unwrap());
    assert!(t2["max"]["t"].as_f64().is_some());
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(
        html.contains("id=\"dynamics\"") && html.contains("joint torques and their error bands")
    );
}

#[test]
fn dynamics_section_errors_name_the_key() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = dir.path().join("bad.yaml");
    for (section, needle) in [
        ("dynamics:\n  errors: { link9.mass: 1% }\n", "link9"),
        (
            "dynamics:\n  errors: { joint2.origin.q: 1 mm }\n",
            "joint2.origin.q",
        ),
        ("dynamics:\n  gravity: [0, 0]\n", "gravity"),
        ("dynamics:\n  gravit: [0, 0, -9.81]\n", "gravit"),
    ] {
        std::fs::write(&cfg, config(section)).unwrap();
        let (ok, _, err) = run(chainacc()
            .arg("analyze")
            .arg(&cfg)
            .arg("--out")
            .arg(dir.path().join("o")));
        assert!(!ok, "{section}");
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(err.contains(needle), "{section}: {err}");
    }
}

#[test]
fn dynamics_errors_name_their_line() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = dir.path().join("bad.yaml");
    for bad in [
        "joint2.origin.q: 1 mm",
        "joint2.origin.z: { value: 0.1 mm, sigma: 0.1 mm }",
        "joint2.origin.z: 2 deg",
        // The message also names link2.mass (did you mean): the line is link2.mas's.
        "link2.mas: 2%",
        "link2.com.x: 2 deg",
    ] {
        let text = config(&format!(
            "dynamics:\n  errors:\n    link2.mass: 1%\n    {bad}\n    joint2.q: 0.01 deg\n"
        ));
        let line = text.lines().position(|l| l.trim() == bad).unwrap() + 1;
        std::fs::write(&cfg, &text).unwrap();
        let (ok, _, err) = run(chainacc()
            .arg("analyze")
            .arg(&cfg)
            .arg("--out")
            .arg(dir.path().join("o")));
        assert!(!ok, "{bad}");
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        let at = format!("{}:{line}: dynamics.errors: ", cfg.display());
        assert!(err.contains(&at), "{bad}: {err} (expected {at})");
        let key = bad.split(':').next().unwrap();
        assert!(err.contains(key), "{bad}: {err}");
    }
}
