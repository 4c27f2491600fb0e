//! `chainacc dynamics`: the JSON against the library, the text, `--params`, `--gravity`, `--deg`,
//! and one-line errors naming the file, key, flag or link.

use crate::common;
use chainacc::dynamics::{self, Model, Workspace};
use chainacc::urdf::load_chain;
use common::cli::{chainacc, run, run_json, run_ok};
use common::fixtures::path;
use common::json::{f64s, matrix_of};

use common::cli::{PUMA_Q as Q, PUMA_QD as QD, PUMA_QDD as QDD, puma_dynamics};

fn puma_cmd() -> assert_cmd::Command {
    puma_dynamics()
}

#[test]
fn json_holds_the_library_values() {
    let v = run_json(puma_cmd().arg("--json"));
    let chain = load_chain(path("robots/puma560.urdf"), &Default::default()).unwrap();
    let model = Model::new(&chain).unwrap();
    let mut ws = Workspace::new(&model);
    let t = dynamics::terms(&model, &mut ws, &Q, &QD, &QDD).unwrap();
    assert_eq!(f64s(&v["tau"]), t.tau);
    assert_eq!(f64s(&v["gravity_torque"]), t.gravity_torque);
    assert_eq!(f64s(&v["coriolis"]), t.coriolis);
    assert_eq!(matrix_of(&v, "mass_matrix"), t.mass_matrix);
    assert_eq!(matrix_of(&v, "coriolis_matrix"), t.coriolis_matrix);
    assert_eq!(f64s(&v["gravity"]), [0.0, 0.0, -9.81]);
    assert!(v["units"]["tau"].as_str().unwrap().contains("N m"));
    assert!(v.get("torque_error").is_none());
}

#[test]
fn params_add_the_torque_errors() {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("errors.yaml");
    std::fs::write(
        &f,
        "link2.mass: 1%\nlink3.com.x: 2 mm\nlink3.inertia.ixx: 0.001\n",
    )
    .unwrap();
    let v = run_json(puma_cmd().args(["--json", "--params"]).arg(&f));
    let e = &v["torque_error"];
    let names: Vec<&str> = e["parameters"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["link2.mass", "link3.com.x", "link3.inertia.ixx"]);
    let (lin, worst, rss) = (f64s(&e["linear"]), f64s(&e["worst_case"]), f64s(&e["rss"]));
    assert_eq!((lin.len(), worst.len(), rss.len()), (6, 6, 6));
    for i in 0..6 {
        assert!(worst[i] >= lin[i].abs() - 1e-15 && worst[i] >= rss[i] - 1e-15);
    }
    assert!(worst[1] > 0.0);
    // The text shows the same block.
    let text = run_ok(puma_cmd().arg("--params").arg(&f));
    assert!(
        text.contains("torque errors:") && text.contains("link3.com.x"),
        "{text}"
    );
}

/// `chainacc dynamics robots/rrr.urdf ARGS...`.
fn rrr(args: &[&str]) -> assert_cmd::Command {
    let mut c = chainacc();
    c.args(["dynamics", &path("robots/rrr.urdf")]).args(args);
    c
}

#[test]
fn gravity_and_degrees() {
    let v = run_json(&mut rrr(&[
        "--joints",
        "0,0,0",
        "--gravity",
        "0,0,-1.62",
        "--json",
    ]));
    let g = f64s(&v["gravity_torque"]);
    // Moon gravity on the R-R-R stretched out along y: link 2 (8 kg at 0.5 m) and link 3 (4 kg
    // at 1.3 m) about joint 2.
    assert!(
        (g[1] - 1.62 * (8.0 * 0.5 + 4.0 * 1.3)).abs() < 1e-12,
        "{g:?}"
    );
    // --deg reads degrees (and deg/s) and prints them; the torques are those of radians.
    let deg = [
        "--joints",
        "0,90,0",
        "--vel",
        "0,57.29577951308232,0",
        "--deg",
    ];
    let text = run_ok(&mut rrr(&deg));
    assert!(
        text.contains("deg, deg/s, deg/s^2") && text.contains("90.000000"),
        "{text}"
    );
    let rad = run_json(&mut rrr(&[
        "--joints",
        "0,1.5707963267948966,0",
        "--vel",
        "0,1,0",
        "--json",
    ]));
    let deg = run_json(rrr(&deg).arg("--json"));
    for (a, b) in f64s(&rad["tau"]).iter().zip(f64s(&deg["tau"])) {
        assert!((a - b).abs() < 1e-12);
    }
}

#[test]
fn errors_are_one_line_and_name_the_culprit() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.yaml");
    let check = |args: &[&str], needles: &[&str]| {
        let (ok, _, err) = run(chainacc().args(args));
        assert!(!ok, "{args:?} should fail");
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        for n in needles {
            assert!(err.contains(n), "{args:?}: {err}");
        }
    };
    let puma = path("robots/puma560.urdf");
    let b = bad.to_str().unwrap();
    // `chainacc dynamics PUMA --joints 0,...,0 EXTRA...` must fail naming all the needles.
    let on_puma = |extra: &[&str], needles: &[&str]| {
        let mut args = vec!["dynamics", &puma, "--joints", "0,0,0,0,0,0"];
        args.extend_from_slice(extra);
        check(&args, needles);
    };
    std::fs::write(&bad, "link3.mas: 1%\n").unwrap();
    on_puma(
        &["--params", b],
        &["bad.yaml", "did you mean 'link3.mass'?"],
    );
    std::fs::write(&bad, "link2.inertia.ixy: 1%\n").unwrap();
    on_puma(
        &["--params", b],
        &["bad.yaml", "link2.inertia.ixy", "nominal value 0"],
    );
    on_puma(
        &["--params", "/nonexistent/e.yaml"],
        &["/nonexistent/e.yaml"],
    );
    on_puma(&["--vel", "1,2"], &["--vel"]);
    on_puma(&["--gravity", "0,0"], &["--gravity"]);
    on_puma(&["--gravity", "0,0,inf"], &["gravity"]);
    check(
        &["dynamics", &puma, "--joints", "0,0,0"],
        &["--joints", "6 joints"],
    );
    let massless = path("tests/data/mimic/arm_with_coupled_joints.urdf");
    check(
        &["dynamics", &massless, "--joints", "0,0"],
        &[
            "arm_with_coupled_joints.urdf",
            "joint 'joint1'",
            "'link1'",
            "<inertial>",
        ],
    );
}

#[test]
fn the_readme_example_prints_the_toolbox_gravity_load() {
    // README, "Dynamics": the PUMA 560 at qn holds 31.6399 and 6.0351 N m at joints 2 and 3.
    let mut c = chainacc();
    c.args([
        "dynamics",
        &path("robots/puma560.urdf"),
        "--joints",
        "0,45,180,0,45,0",
        "--deg",
    ]);
    let text = run_ok(&mut c);
    let row = |j: &str| {
        text.lines()
            .find(|l| l.trim_start().starts_with(j))
            .unwrap()
            .to_string()
    };
    assert!(
        row("joint2").contains("45.000000") && row("joint2").contains("31.639880"),
        "{text}"
    );
    assert!(
        row("joint3").contains("180.000000") && row("joint3").contains("6.035138"),
        "{text}"
    );
}
