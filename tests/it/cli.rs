//! The command line on good input: every test runs the real `chainacc` binary.
//!
//! `analyze` runs with its working directory set to an empty temporary folder, which proves that
//! the bundled config (and its URDF) work from anywhere.

use predicates::prelude::*;
use serde_json::Value;
use std::path::Path;

use crate::common;
use common::cli::{chainacc, list, names_in, run_json, run_ok};
use common::compare::assert_close;
use common::fixtures::{BUNDLED_OUTPUTS, root, rrr_urdf, ur5_urdf};
use common::json::f64s;

fn fk_json(urdf: &Path, extra: &[&str], q: &[f64]) -> Value {
    run_json(
        chainacc()
            .arg("fk")
            .arg(urdf)
            .args(extra)
            .arg(format!("--joints={}", list(q)))
            .arg("--json"),
    )
}

fn rotation(v: &Value) -> Vec<f64> {
    v["rotation"]
        .as_array()
        .expect("rotation rows")
        .iter()
        .flat_map(f64s)
        .collect()
}

// ---------------------------------------------------------------------------------------------
// analyze

/// The lines of one corner table ("Corner check of {axis}") inside the section of one method.
fn corner_rows<'a>(stdout: &'a str, method_heading: &str, axis: &str) -> Vec<&'a str> {
    let start = stdout
        .find(method_heading)
        .unwrap_or_else(|| panic!("no '{method_heading}' in stdout"));
    let section = &stdout[start..];
    let section = match section[method_heading.len()..].find("\nAllowed joint errors") {
        Some(end) => &section[..method_heading.len() + end],
        None => section,
    };
    let heading = format!("Corner check of {axis} ");
    let at = section
        .find(&heading)
        .unwrap_or_else(|| panic!("no '{heading}' under '{method_heading}'"));
    section[at..]
        .lines()
        .skip(2) // the heading and the column titles
        .take_while(|l| !l.trim().is_empty() && !l.contains("corners outside"))
        .collect()
}

/// The row of a corner table whose signs column is `signs`, e.g. "+,-,+".
fn row<'a>(rows: &[&'a str], signs: &str) -> &'a str {
    let found: Vec<&str> = rows
        .iter()
        .copied()
        .filter(|r| r.split_whitespace().next() == Some(signs))
        .collect();
    assert_eq!(found.len(), 1, "rows with signs {signs}: {found:?}");
    found[0]
}

const SIGNS: [&str; 8] = [
    "-,-,-", "-,-,+", "-,+,-", "-,+,+", "+,-,-", "+,-,+", "+,+,-", "+,+,+",
];

fn check_corner_table(stdout: &str, axis: &str, values: [&str; 8], outside: &[&str]) {
    let rows = corner_rows(stdout, "Allowed joint errors, equal errors", axis);
    assert_eq!(rows.len(), 8, "corner table of {axis}: {rows:#?}");
    for (signs, value) in SIGNS.iter().zip(values) {
        let r = row(&rows, signs);
        let cells: Vec<&str> = r.split_whitespace().collect();
        assert!(
            cells.contains(&value),
            "{axis} corner {signs} should have {value}: {r}"
        );
        if outside.contains(signs) {
            assert!(
                r.contains("NO"),
                "{axis} corner {signs} should be flagged: {r}"
            );
        } else {
            assert!(
                !r.contains("NO") && r.contains("yes"),
                "{axis} corner {signs} should be inside: {r}"
            );
        }
    }
}

#[test]
fn analyze_bundled_config_from_an_empty_folder() {
    let dir = tempfile::tempdir().unwrap();
    let stdout =
        run_ok(
            chainacc()
                .current_dir(dir.path())
                .args(["analyze", "--verbose", "--out", "out"]),
        );

    // The four IK branches at P0 (deg).
    for v in [
        "15.123148",
        "36.939668",
        "-78.679049",
        "-176.198504",
        "143.060332",
        "11.298914",
        "-0.371597",
        "-179.628403",
    ] {
        assert!(stdout.contains(v), "stdout lacks branch value {v}");
    }
    assert!(stdout.contains("4 branches"), "{stdout}");
    // The paper's allowed joint errors (deg) for x, y and z.
    for v in ["0.2593679", "0.5176329", "0.3215568"] {
        assert!(stdout.contains(v), "stdout lacks tolerance {v}");
    }

    // The paper's Tables 1-3: corner values and the corners outside the allowed box.
    check_corner_table(
        &stdout,
        "x",
        [
            "-0.243661",
            "-0.243903",
            "-0.242507",
            "-0.242734",
            "-0.257257",
            "-0.257507",
            "-0.256064",
            "-0.256299",
        ],
        &["+,-,+"],
    );
    check_corner_table(
        &stdout,
        "y",
        [
            "1.505541", "1.507420", "1.496912", "1.498565", "1.501008", "1.502877", "1.492420",
            "1.494065",
        ],
        &["+,+,-"],
    );
    check_corner_table(
        &stdout,
        "z",
        [
            "1.487497", "1.495505", "1.504476", "1.512497", "1.487497", "1.495505", "1.504476",
            "1.512497",
        ],
        &["-,-,-", "+,-,-"],
    );
    let x_rows = corner_rows(&stdout, "Allowed joint errors, equal errors", "x");
    let flagged = x_rows.iter().find(|r| r.contains("-0.257507")).unwrap();
    assert!(flagged.contains("NO"), "{flagged}");

    // The files.
    let out = dir.path().join("out");
    for f in BUNDLED_OUTPUTS {
        assert!(out.join(f).is_file(), "{f} was not written");
        assert!(stdout.contains(f), "stdout does not list {f}");
    }
    let leftovers: Vec<String> = names_in(&out)
        .into_iter()
        .filter(|n| n.starts_with('.'))
        .collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");

    let summary: Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    let j = summary["analysis"]["points"][0]["results"][0]["tolerances"]["axes"][0]["joints"][0]
        .as_f64()
        .expect("analysis.points[0].results[0].tolerances.axes[0].joints[0]");
    let expected = 0.2593679_f64.to_radians();
    assert!(
        (j - expected).abs() < 1e-9,
        "x tolerance of joint1: {j} rad, expected {expected} rad"
    );
    assert_eq!(summary["analysis"]["points"][0]["name"], "P0");

    let ab = std::fs::read_to_string(out.join("AB.csv")).unwrap();
    let mut lines = ab.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for col in [
        "u",
        "s_m",
        "x_m",
        "y_m",
        "z_m",
        "joint1_deg",
        "joint2_deg",
        "joint3_deg",
        "tol_equal-errors_x_joint1_deg",
        "tol_equal-effects_all_joint3_deg",
    ] {
        assert!(
            header.contains(&col),
            "AB.csv header lacks {col}: {header:?}"
        );
    }
    let data: Vec<&str> = lines.filter(|l| !l.trim().is_empty()).collect();
    assert_eq!(data.len(), 51, "AB.csv data rows");
    for l in &data {
        assert_eq!(l.split(',').count(), header.len(), "ragged row: {l}");
        assert!(!l.contains("inf") && !l.contains("NaN"), "{l}");
    }
}

/// The line of `text` that starts (after its indentation) with `start`.
fn line_starting<'a>(text: &'a str, start: &str) -> &'a str {
    text.lines()
        .find(|l| l.trim_start().starts_with(start))
        .unwrap_or_else(|| panic!("no line starting with '{start}' in:\n{text}"))
}

/// The numbers of a line of text, in order (words that parse as numbers).
fn numbers(line: &str) -> Vec<f64> {
    line.split([' ', ',', '(', ')'])
        .filter_map(|w| w.parse().ok())
        .collect()
}

#[test]
fn analyze_prints_a_screenful_by_default_and_every_table_with_verbose() {
    let dir = tempfile::tempdir().unwrap();
    let brief = run_ok(
        chainacc()
            .current_dir(dir.path())
            .args(["analyze", "--out", "out"]),
    );
    let lines = brief.lines().count();
    assert!(lines <= 60, "{lines} lines:\n{brief}");
    // The analysed branch: branch 3 of the four at P0 (the paper's solution, deg).
    let branch = line_starting(&brief, "analysed branch 3 of 4: ");
    let q = numbers(branch);
    for (got, want) in q[1..4].iter().zip([15.123148, 36.939668, -78.679049]) {
        assert!((got - want).abs() <= 5e-7, "{branch}");
    }
    // Each method's allowed errors for all axes at once (first order), the corners outside the
    // limits with them, and the values certified over the whole box.
    let equal = numbers(line_starting(&brief, "equal errors (eq. 16)  first order"));
    // The paper's Table 1: 0.2593679 deg for every joint; one of the 24 corner coordinates out.
    assert_eq!(&equal[1..4], &[0.2593679; 3], "{brief}");
    assert!(
        line_starting(&brief, "equal errors (eq. 16)  first order")
            .contains("1 of 24 (by up to 7.1e-6 m)"),
        "{brief}"
    );
    let effects = line_starting(&brief, "equal effects  first order");
    assert_eq!(
        &numbers(effects)[..3],
        &[0.0954930, 0.1577588, 0.3343564],
        "{brief}"
    );
    assert!(effects.ends_with("0 of 24"), "{effects}");
    let certified: Vec<Vec<f64>> = brief
        .lines()
        .filter(|l| l.trim_start().starts_with("whole box") || l.trim_start().starts_with("proven"))
        .map(numbers)
        .collect();
    // Equal errors whole box and proven, equal effects whole box and proven, the optimal
    // allocation's whole box: each below or at its first-order value for equal errors.
    assert_eq!(certified.len(), 5, "{brief}");
    assert!(
        certified[0].iter().all(|&v| v > 0.25 && v < 0.2593679),
        "{brief}"
    );
    assert!(
        certified[1]
            .iter()
            .all(|&v| v > 0.25 && v < certified[0][0]),
        "{brief}"
    );
    // Every trajectory in a few lines: the smallest allowed errors along it.
    for t in ["AB", "CD", "DE"] {
        assert!(
            brief.contains(&format!("== Trajectory {t} (line, 51 samples")),
            "{brief}"
        );
    }
    let ab = &brief[brief.find("== Trajectory AB").unwrap()..];
    let smallest = numbers(line_starting(ab, "equal errors (eq. 16), first order"));
    // The smallest of the AB table of the full output, at s = 0.
    // (the first number is the 16 of "eq. 16").
    assert_eq!(
        &smallest[1..5],
        &[0.2511321, 0.2511321, 0.2511321, 0.0],
        "{ab}"
    );
    assert!(brief.contains("files into out: report.html"), "{brief}");
    assert!(!brief.contains("Corner check"), "{brief}");
    // --verbose prints the paper's Tables 1-3 (the corner checks) and every file written.
    let verbose =
        run_ok(
            chainacc()
                .current_dir(dir.path())
                .args(["analyze", "--verbose", "--out", "out"]),
        );
    for axis in ["x", "y", "z"] {
        assert!(
            verbose.contains(&format!("Corner check of {axis} ")),
            "{verbose}"
        );
    }
    assert!(verbose.lines().count() > 300, "{verbose}");
    assert!(verbose.contains("\nwrote:\n"), "{verbose}");
    assert!(
        verbose.lines().any(|l| l.ends_with("report.html")),
        "{verbose}"
    );
}

#[test]
fn analyze_repo_config_matches_the_bundled_run() {
    let dir = tempfile::tempdir().unwrap();
    run_ok(
        chainacc()
            .current_dir(dir.path())
            .args(["analyze", "--out", "bundled"]),
    );
    run_ok(
        chainacc()
            .current_dir(root())
            .arg("analyze")
            .arg("configs/rrr.yaml")
            .arg("--out")
            .arg(dir.path().join("repo")),
    );
    let read = |sub: &str| -> Value {
        serde_json::from_slice(&std::fs::read(dir.path().join(sub).join("summary.json")).unwrap())
            .unwrap()
    };
    let (bundled, from_repo) = (read("bundled"), read("repo"));
    assert!(bundled["analysis"].is_object());
    assert_eq!(bundled["analysis"], from_repo["analysis"]);
    assert_eq!(bundled["config_text"], from_repo["config_text"]);
}

#[test]
fn analyze_json_prints_the_summary() {
    let dir = tempfile::tempdir().unwrap();
    let v = run_json(
        chainacc()
            .current_dir(dir.path())
            .args(["analyze", "--json", "--out", "o"]),
    );
    assert_eq!(v["tool"], "chainacc");
    assert_eq!(v["analysis"]["trajectories"].as_array().unwrap().len(), 3);
    let file: Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("o/summary.json")).unwrap()).unwrap();
    assert_eq!(v, file);
}

// ---------------------------------------------------------------------------------------------
// info

#[test]
fn info_lists_the_joints() {
    let stdout = run_ok(chainacc().arg("info").arg(rrr_urdf()));
    for s in ["joint1", "joint2", "joint3", "revolute", "R-R-R"] {
        assert!(stdout.contains(s), "info lacks {s}:\n{stdout}");
    }
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[test]
fn info_json_gives_the_screw_axes() {
    let v = run_json(chainacc().arg("info").arg(rrr_urdf()).arg("--json"));
    assert_eq!(v["robot"], "rrr");
    assert_eq!(v["types"], "R-R-R");
    let joints = v["joints"].as_array().unwrap();
    let names: Vec<&str> = joints.iter().map(|j| j["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["joint1", "joint2", "joint3"]);
    // A point on each axis at q = 0 (robots/rrr.urdf): joint1 at the origin, joint2 at (0,0,1),
    // joint3 at (0,1,1).
    let on_axis = [[0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 1.0]];
    let axes = [[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [1.0, 0.0, 0.0]];
    for (i, j) in joints.iter().enumerate() {
        assert_eq!(j["type"], "revolute");
        let w = f64s(&j["screw_axis_space"]["w"]);
        let v = f64s(&j["screw_axis_space"]["v"]);
        assert_close(&w, &axes[i], 1e-12, &format!("w of joint{}", i + 1));
        let wq = cross(axes[i], on_axis[i]);
        let expected = [-wq[0], -wq[1], -wq[2]];
        assert_close(&v, &expected, 1e-12, &format!("v of joint{}", i + 1));
    }
    // joint2 by hand: v = -(1,0,0) x (0,0,1) = (0,1,0).
    assert_close(
        &f64s(&joints[1]["screw_axis_space"]["v"]),
        &[0.0, 1.0, 0.0],
        1e-12,
        "v of joint2",
    );
    let home = v["home_pose"].as_array().unwrap();
    let p: Vec<f64> = (0..3).map(|r| home[r][3].as_f64().unwrap()).collect();
    assert_close(&p, &[0.15, 1.6, 1.4], 1e-12, "home position");
}

// ---------------------------------------------------------------------------------------------
// fk

#[test]
fn fk_at_zero_is_the_home_position() {
    let stdout = run_ok(
        chainacc()
            .arg("fk")
            .arg(rrr_urdf())
            .args(["--joints", "0,0,0"]),
    );
    assert!(
        stdout.contains("position (0.150000, 1.600000, 1.400000) m"),
        "{stdout}"
    );
    let v = fk_json(&rrr_urdf(), &[], &[0.0, 0.0, 0.0]);
    assert_close(
        &f64s(&v["position_m"]),
        &[0.15, 1.6, 1.4],
        1e-12,
        "position",
    );
}

#[test]
fn fk_of_the_paper_branch_in_degrees_reaches_p0() {
    let v = run_json(chainacc().arg("fk").arg(rrr_urdf()).args([
        "--deg",
        "--joints",
        "15.123148,36.939668,-78.679049",
        "--json",
    ]));
    assert_close(
        &f64s(&v["position_m"]),
        &[-0.25, 1.5, 1.5],
        1e-6,
        "position",
    );
    assert_close(
        &f64s(&v["q"]),
        &[
            15.123148_f64.to_radians(),
            36.939668_f64.to_radians(),
            (-78.679049_f64).to_radians(),
        ],
        1e-12,
        "q in rad",
    );
}

// ---------------------------------------------------------------------------------------------
// ik

#[test]
fn ik_all_finds_four_branches_that_reproduce_the_target() {
    let v = run_json(chainacc().arg("ik").arg(rrr_urdf()).args([
        "--target=-0.25,1.5,1.5",
        "--all",
        "--json",
    ]));
    let sols = v["solutions"].as_array().unwrap();
    assert_eq!(sols.len(), 4, "{v}");
    for s in sols {
        assert_eq!(s["within_limits"], true, "{s}");
        let q = f64s(&s["q"]);
        let p = fk_json(&rrr_urdf(), &[], &q);
        assert_close(
            &f64s(&p["position_m"]),
            &[-0.25, 1.5, 1.5],
            1e-10,
            "fk of an IK branch",
        );
    }
    // The branches are distinct.
    for a in 0..4 {
        for b in a + 1..4 {
            let (qa, qb) = (f64s(&sols[a]["q"]), f64s(&sols[b]["q"]));
            assert!(
                qa.iter().zip(&qb).any(|(x, y)| (x - y).abs() > 1e-3),
                "{qa:?} {qb:?}"
            );
        }
    }
}

#[test]
fn ik_all_text_lists_the_branches_in_degrees() {
    let stdout = run_ok(chainacc().arg("ik").arg(rrr_urdf()).args([
        "--target=-0.25,1.5,1.5",
        "--all",
        "--deg",
    ]));
    assert!(stdout.contains("4 solutions"), "{stdout}");
    for v in ["15.123148", "36.939668", "-78.679049", "-176.198504"] {
        assert!(stdout.contains(v), "{stdout}");
    }
}

/// Roll, pitch, yaw (fixed axes, URDF: R = Rz(yaw) Ry(pitch) Rx(roll)) of a row-major rotation.
fn rpy(r: &[f64]) -> [f64; 3] {
    let (r11, r21, r31, r32, r33) = (r[0], r[3], r[6], r[7], r[8]);
    [r32.atan2(r33), (-r31).atan2(r32.hypot(r33)), r21.atan2(r11)]
}

#[test]
fn ik_pose_target_with_rpy_on_a_six_joint_arm() {
    let chain = ["--base", "base_link", "--tip", "tool0"];
    let q0 = [0.3, -1.0, 1.2, -0.8, 0.5, 0.7];
    let pose = fk_json(&ur5_urdf(), &chain, &q0);
    let p = f64s(&pose["position_m"]);
    let r = rotation(&pose);
    let a = rpy(&r);
    let seed: Vec<f64> = q0.iter().map(|q| q + 0.05).collect();
    let v = run_json(
        chainacc()
            .arg("ik")
            .arg(ur5_urdf())
            .args(chain)
            .arg(format!("--target={}", list(&p)))
            .arg(format!("--rpy={}", list(&a)))
            .arg(format!("--seed={}", list(&seed)))
            .arg("--json"),
    );
    assert_eq!(v["joint_names"].as_array().unwrap().len(), 6);
    let sols = v["solutions"].as_array().unwrap();
    assert_eq!(sols.len(), 1);
    let q = f64s(&sols[0]["q"]);
    let back = fk_json(&ur5_urdf(), &chain, &q);
    assert_close(&f64s(&back["position_m"]), &p, 1e-9, "position");
    assert_close(&rotation(&back), &r, 1e-9, "rotation");
}

// ---------------------------------------------------------------------------------------------
// tolerance

#[test]
fn tolerance_for_every_branch() {
    let v = run_json(chainacc().arg("tolerance").arg(rrr_urdf()).args([
        "--target=-0.25,1.5,1.5",
        "--allowed",
        "0.0075,0.0075,0.0125",
        "--all",
        "--json",
    ]));
    assert_eq!(v["method"], "equal-errors");
    let sols = v["solutions"].as_array().unwrap();
    assert_eq!(sols.len(), 4);
    let mut paper_branch = 0;
    for s in sols {
        let axes = s["per_axis"].as_array().unwrap();
        assert_eq!(axes.len(), 3);
        for (ax, name) in axes.iter().zip(["x", "y", "z"]) {
            assert_eq!(ax["axis"], name);
            let e = f64s(&ax["joint_errors"]);
            assert_eq!(e.len(), 3);
            assert!(e.iter().all(|&x| x > 0.0 && x.is_finite()), "{ax}");
            // Equal errors: one value for every joint.
            assert!(e.iter().all(|&x| (x - e[0]).abs() < 1e-15), "{ax}");
        }
        assert_close(
            &f64s(&s["position_m"]),
            &[-0.25, 1.5, 1.5],
            1e-9,
            "position",
        );
        let q = f64s(&s["q"]);
        if (q[0].to_degrees() - 15.123148).abs() < 1e-5
            && (q[1].to_degrees() - 36.939668).abs() < 1e-5
        {
            paper_branch += 1;
            let x = f64s(&axes[0]["joint_errors"])[0];
            assert!((x - 0.2593679_f64.to_radians()).abs() < 1e-9, "{x}");
        }
    }
    assert_eq!(paper_branch, 1, "the paper's branch is among the solutions");
}

#[test]
fn tolerance_equal_effects_marks_unconstrained_joints_as_null() {
    let mut cmd = chainacc();
    cmd.arg("tolerance").arg(rrr_urdf()).args([
        "--target=-0.25,1.5,1.5",
        "--allowed",
        "0.0075,0.0075,0.0125",
        "--all",
        "--json",
        "--method",
        "equal-effects",
    ]);
    let text = run_ok(&mut cmd);
    for bad in ["inf", "NaN", "Infinity"] {
        assert!(!text.contains(bad), "stdout contains {bad}");
    }
    let v: Value = serde_json::from_str(&text).unwrap();
    assert_eq!(v["method"], "equal-effects");
    let sols = v["solutions"].as_array().unwrap();
    assert_eq!(sols.len(), 4);
    for s in sols {
        let z = &s["per_axis"][2];
        assert_eq!(z["axis"], "z");
        // Joint 1 turns about z: it cannot move the point along z.
        assert!(z["joint_errors"][0].is_null(), "{z}");
        assert!(z["joint_errors"][1].as_f64().unwrap() > 0.0);
        assert!(s["all_axes"][0].as_f64().unwrap() > 0.0, "{s}");
    }

    // The text output says so in words.
    let text = run_ok(chainacc().arg("tolerance").arg(rrr_urdf()).args([
        "--target=-0.25,1.5,1.5",
        "--allowed",
        "7.5mm,7.5mm,12.5mm",
        "--deg",
        "--method",
        "equal-effects",
    ]));
    assert!(text.contains("unconstrained"), "{text}");
    for bad in ["inf", "NaN"] {
        assert!(!text.contains(bad), "stdout contains {bad}");
    }
}

#[test]
fn tolerance_from_joints_in_degrees_matches_the_paper() {
    chainacc()
        .arg("tolerance")
        .arg(rrr_urdf())
        .args([
            "--joints",
            "15.123148,36.939668,-78.679049",
            "--deg",
            "--allowed",
            "7.5mm,7.5mm,12.5mm",
        ])
        .assert()
        .success()
        .stdout(
            predicate::str::contains("0.2593679")
                .and(predicate::str::contains("0.5176329"))
                .and(predicate::str::contains("0.3215568")),
        )
        .stderr(predicate::str::is_empty());
}
