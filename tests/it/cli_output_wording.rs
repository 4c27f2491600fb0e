//! The wording of the output, through the real binary: branches in `tolerance`, a URDF given to
//! analyze, units on some values only, allowed errors beyond reach, the mixed-joint error,
//! `analyze --help`, families of solutions, the documented numbers, certified values above first
//! order, and the numerics of the conditioning. Flags, IK and init are in `cli_first_use.rs`.

use crate::common;
use common::cli::{chainacc, run, run_json, run_ok};
use common::fixtures::{path, repo, root};
use serde_json::Value;

fn rrr() -> String {
    path("robots/rrr.urdf")
}

/// `chainacc tolerance robots/rrr.urdf --target P0 --allowed 7.5mm,7.5mm,12.5mm` and `more`.
fn tolerance_p0(more: &[&str]) -> String {
    let args = [
        "tolerance",
        &rrr(),
        "--target=-0.25,1.5,1.5",
        "--allowed",
        "7.5mm,7.5mm,12.5mm",
    ];
    run_ok(chainacc().args(args).args(more))
}

/// Runs and asserts a failure (chainacc's own, status 1) whose one-line error contains every one
/// of `words`.
fn error_of(args: &[&str], words: &[&str]) -> String {
    let err = common::cli::fails(chainacc().args(args));
    for w in words {
        assert!(err.contains(w), "'{w}' missing from {err}");
    }
    err
}

/// `tolerance --target --all` numbers its blocks as `ik --all` does and names the branch
/// with the largest box; without `--all` it says which branch it analysed and how many others
/// exist.
#[test]
fn tolerance_names_its_branches() {
    let all = tolerance_p0(&["--all", "--deg"]);
    for i in 0..4 {
        assert!(all.contains(&format!("\nbranch {i}:\n")), "{all}");
    }
    assert!(!all.contains("configuration 0"), "{all}");
    assert!(
        all.contains("(* = branch 1: the largest box of all-axes joint errors"),
        "{all}"
    );
    assert!(
        all.lines()
            .any(|l| l.trim_start().starts_with("* 1 ") && l.contains("-176.198504")),
        "{all}"
    );
    let one = tolerance_p0(&["--deg"]);
    assert!(
        one.contains("branch 2 of the 4 branches at the target (numbered as `ik --all` lists them), reached from the zero configuration; 3 others"),
        "{one}"
    );
    let seeded = tolerance_p0(&["--deg", "--seed", "15,37,-79"]);
    assert!(seeded.contains("branch 3 of the 4 branches") && seeded.contains("from --seed"));
    let j = run_json(
        chainacc()
            .args(["tolerance", &rrr(), "--target=-0.25,1.5,1.5"])
            .args(["--allowed", "7.5mm,7.5mm,12.5mm", "--all", "--json"]),
    );
    assert_eq!(j["largest_box_branch"], 1);
    assert_eq!(j["branches_found"], 4);
    assert_eq!(j["solutions"][3]["branch"], 3);
}

/// A URDF given to analyze is recognised.
#[test]
fn analyze_accepts_a_urdf() {
    let e = error_of(
        &["analyze", &rrr()],
        &[
            "this is a URDF",
            "write a config for it with `chainacc init",
            "> rrr.yaml`",
        ],
    );
    assert!(!e.contains("<robot"), "{e}");
}

/// A unit on some values of a list only is an error, for every list flag (the tool
/// per part: position, angles).
#[test]
fn a_unit_on_some_values_of_a_list_only_is_an_error() {
    let r = rrr();
    let tol = ["tolerance", r.as_str()];
    let cases: [&[&str]; 8] = [
        &["--joints", "10,20,30deg", "--allowed", "1mm,1mm,1mm"],
        &[
            "--target=-0.25,1.5,1.5",
            "--seed",
            "15deg,37,-79",
            "--allowed",
            "1mm,1mm,1mm",
        ],
        &["--target=-250mm,1.5,1.5", "--allowed", "1mm,1mm,1mm"],
        &["--joints", "0,0,0", "--allowed", "1mm,1,1mm"],
        &["--joints", "0,0,0", "--allowed-rot", "0.1deg,0.1,0.1deg"],
        &[
            "--joints",
            "0,0,0",
            "--allowed",
            "1mm,1mm,1mm",
            "--tool",
            "0.1,0.2,30mm",
        ],
        &[
            "--joints",
            "0,0,0",
            "--allowed",
            "1mm,1mm,1mm",
            "--tool",
            "1mm,2mm,3mm,10deg,5,0",
        ],
        &["--joints", "1m,2,3", "--allowed", "1mm,1mm,1mm"],
    ];
    for c in cases {
        error_of(&[&tol[..], c].concat(), &["a unit on some values only"]);
    }
    error_of(
        &["ik", &r, "--target=-0.25,1.5,1.5", "--rpy", "0,10deg,20"],
        &["--rpy: a unit on some values only"],
    );
    // Every value or none, per part of the tool; a bare 0 goes with any unit.
    run_ok(
        chainacc()
            .args(tol)
            .args(["--joints", "10deg,0,30deg", "--allowed", "1mm,1mm,1mm"]),
    );
    run_ok(chainacc().args(tol).args([
        "--joints",
        "0,0,0",
        "--allowed",
        "1mm,1mm,1mm",
        "--tool",
        "1mm,2mm,3mm,0.1,0.2,0.3",
    ]));
}

/// An allowed error beyond the robot's reach is warned about, on stderr and in the
/// analyze summary.
#[test]
fn allowed_errors_beyond_reach_are_warned_about() {
    let (ok, _, err) = run(chainacc().args([
        "tolerance",
        &rrr(),
        "--joints",
        "0.1,0.2,0.3",
        "--allowed",
        "7.5,7.5,12.5",
    ]));
    assert!(ok);
    assert!(
        err.contains(
            "chainacc: warning: the allowed |dx| = 7.5 m is larger than the robot's reach (2.737 m"
        ),
        "{err}"
    );
    assert!(err.contains("did you mean 12.5 mm?"), "{err}");
    let dir = tempfile::tempdir().unwrap();
    let cfg = dir.path().join("c.yaml");
    let yaml = format!(
        "robot: {{ urdf: {} }}\nallowed: {{ x: 7.5, y: 7.5, z: 12.5 }}\npoints: [{{ name: P0, position: [-0.25, 1.5, 1.5] }}]\n",
        rrr()
    );
    std::fs::write(&cfg, yaml).unwrap();
    let out = chainacc()
        .arg("analyze")
        .arg(&cfg)
        .arg("--out")
        .arg(dir.path().join("o"))
        .output()
        .unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains("  warning: the allowed |dz| = 12.5 m is larger than the robot's reach"),
        "{text}"
    );
    assert!(
        String::from_utf8(out.stderr)
            .unwrap()
            .contains("warning: the allowed |dx|")
    );
    // Millimetres: no warning.
    let (_, _, err) = run(chainacc().args([
        "tolerance",
        &rrr(),
        "--joints",
        "0.1,0.2,0.3",
        "--allowed",
        "7.5mm,7.5mm,12.5mm",
    ]));
    assert!(err.is_empty(), "{err}");
}

/// The mixed-joint error names `--scale` for the command line and `joint_scale:`
/// for a config.
#[test]
fn the_mixed_joint_error_names_both_remedies() {
    let rt = path("tests/data/rough/rt.urdf");
    error_of(
        &[
            "tolerance",
            &rt,
            "--joints",
            "0.1,0.2",
            "--allowed",
            "1mm,1mm,1mm",
        ],
        &[
            "mixes revolute and prismatic",
            "`--scale c1,c2,...` on the command line",
            "--method equal-effects",
        ],
    );
    run_ok(chainacc().args([
        "tolerance",
        &rt,
        "--joints",
        "0.1,0.2",
        "--allowed",
        "1mm,1mm,1mm",
        "--scale",
        "1,0.1",
    ]));
    let dir = tempfile::tempdir().unwrap();
    let cfg = dir.path().join("c.yaml");
    std::fs::write(&cfg, format!("robot: {{ urdf: {rt} }}\nallowed: {{ x: 1 mm }}\npoints: [{{ name: P, position: [0.3, 0.1, 0.5] }}]\n")).unwrap();
    let (ok, _, err) = run(chainacc()
        .arg("analyze")
        .arg(&cfg)
        .arg("--out")
        .arg(dir.path().join("o")));
    assert!(
        !ok && err.contains("`joint_scale: [c1, c2, ...]` in a config"),
        "{err}"
    );
}

/// `analyze --help` names everything it writes.
#[test]
fn analyze_help_names_every_output() {
    let help = run_ok(chainacc().args(["analyze", "--help"]));
    for w in [
        "summary.json",
        "CSV",
        "figures (PNG and SVG)",
        "report.html",
    ] {
        assert!(help.contains(w), "'{w}' missing from {help}");
    }
}

/// A redundant arm's solutions are one continuous family: its dimension is said, a
/// few spread-out members shown, and `--joints` or a pose target recommended; the JSON keeps every
/// member. For the double pendulum, whose second joint does not move the tip, n - rank.
#[test]
fn families_of_solutions_are_summarised() {
    let ur5 = path("robots/ur5.urdf");
    let ik = [
        "ik",
        &ur5,
        "--tip",
        "tool0",
        "--target",
        "0.4,0.1,0.3",
        "--all",
        "--deg",
    ];
    let text = run_ok(chainacc().args(ik));
    assert!(text.lines().count() < 12, "{text}");
    assert!(
        text.contains("a continuous family of dimension 3 (6 joints for 3 equations)"),
        "{text}"
    );
    assert!(
        text.contains("--rpy") && text.contains("--joints"),
        "{text}"
    );
    let j = run_json(chainacc().args(ik).arg("--json"));
    assert_eq!(j["family_dimension"], 3);
    assert!(j["solutions"].as_array().unwrap().len() > 100);
    let tol = [
        "tolerance",
        &ur5,
        "--tip",
        "tool0",
        "--target",
        "0.4,0.1,0.3",
        "--allowed",
        "0.5mm,0.5mm,0.5mm",
        "--all",
        "--deg",
    ];
    let text = run_ok(chainacc().args(tol));
    let blocks = text
        .lines()
        .filter(|l| l.starts_with("branch ") && l.ends_with(':'))
        .count();
    assert!((2..=6).contains(&blocks), "{blocks} blocks: {text}");
    assert!(text.contains("continuous family of dimension 3") && text.contains("--joints"));
    let j = run_json(chainacc().args(tol).arg("--json"));
    assert!(j["solutions"].as_array().unwrap().len() > 100);
    // The double pendulum: joint 2 does not move the tip.
    let dp = path(
        "tests/data/corpus/example-robot-data/robots/double_pendulum_description/urdf/double_pendulum_continuous.urdf",
    );
    let fk = run_json(chainacc().args(["fk", &dp, "--joints", "0.7,0.2", "--json"]));
    let p: Vec<String> = (0..3)
        .map(|i| fk["position_m"][i].as_f64().unwrap().to_string())
        .collect();
    let j = run_json(chainacc().args(["ik", &dp, "--target", &p.join(","), "--all", "--json"]));
    assert_eq!(j["family_dimension"], 1, "{j}");
}

/// The guide's numbers (its R-R-R chapter) are the program's: the near-singular threshold is
/// 0.28 deg (4.9e-3 rad) from the stretched R-R-R, and the certified table is printed whole.
#[test]
fn the_documented_threshold_and_the_certified_table() {
    let readme = std::fs::read_to_string(repo("docs/src/paper-rrr.md")).unwrap();
    let words = readme.split_whitespace().collect::<Vec<_>>().join(" ");
    assert!(words.contains("within 0.28 deg (4.9e-3 rad) of the stretched arm"));
    let stretched = -(0.4f64).atan2(0.6);
    let k = |delta: f64| -> f64 {
        let q = format!("0.3,0.5,{}", stretched + delta);
        let j = run_json(chainacc().args([
            "tolerance",
            &rrr(),
            "--joints",
            &q,
            "--allowed",
            "7.5mm,7.5mm,12.5mm",
            "--json",
        ]));
        j["solutions"][0]["conditioning"]["condition_number"]
            .as_f64()
            .unwrap()
    };
    assert!(k(4.8e-3) > 1000.0 && k(4.9e-3) < 1000.0);
    assert!((0.277..0.283).contains(&4.86e-3f64.to_degrees()));
    // The certified table of the guide is the command's, every row.
    let out = run_ok(chainacc().current_dir(root()).args([
        "tolerance",
        "robots/rrr.urdf",
        "--target",
        "-0.25,1.5,1.5",
        "--seed",
        "15,37,-79",
        "--deg",
        "--allowed",
        "7.5mm,7.5mm,12.5mm",
        "--certify",
    ]));
    let printed: Vec<&str> = out
        .lines()
        .skip_while(|l| !l.starts_with("  axis    criterion"))
        .collect();
    let start = readme.find("  axis    criterion").unwrap();
    let in_readme: Vec<&str> = readme[start..]
        .lines()
        .take_while(|l| !l.starts_with("```"))
        .collect();
    assert_eq!(in_readme.len(), 13);
    assert_eq!(in_readme, printed[..13], "{out}");
}

/// A certified value larger than the first-order value it certifies is explained where
/// it is printed: the text, the HTML and the figure.
#[test]
fn a_certified_value_above_first_order_is_explained() {
    let text = tolerance_p0(&[
        "--seed",
        "15,37,-79",
        "--deg",
        "--method",
        "equal-effects",
        "--certify",
    ]);
    assert!(text.contains("note: the all-axes errors (each joint's smallest per-axis value) are not binding together: at first order every axis still holds with all of them scaled by 1.500"), "{text}");
    // Equal errors binds: no note.
    assert!(!tolerance_p0(&["--seed", "15,37,-79", "--deg", "--certify"]).contains("not binding"));
    let dir = tempfile::tempdir().unwrap();
    let out = run_ok(
        chainacc()
            .current_dir(dir.path())
            .args(["analyze", "--verbose"]),
    );
    assert!(
        out.contains("(whole-box values above the first-order ones, equal effects"),
        "{out}"
    );
    assert!(
        out.contains("note (whole box): the all-axes errors"),
        "{out}"
    );
    let files = dir.path().join("chainacc-out");
    let html = std::fs::read_to_string(files.join("report.html")).unwrap();
    assert!(html.contains(
        "Note: the all-axes errors (each joint&#39;s smallest per-axis value) are not binding"
    ));
    let svg = std::fs::read_to_string(files.join("AB_tolerances.svg")).unwrap();
    assert!(
        svg.contains("dotted above solid: these errors are not"),
        "no note in the figure"
    );
}

/// The singular values are those of numpy's SVD of the Jacobian (a committed reference,
/// `tests/data/reference/numpy/`, near-singular configurations included), and the rank has an
/// absolute floor: a Jacobian of rounding noise (a tool point on the only joint's axis) is rank 0
/// and leaves the joint unconstrained, not allowed 1e13 rad.
#[test]
fn conditioning_has_a_relative_and_an_absolute_floor() {
    let text =
        std::fs::read_to_string(repo("tests/data/reference/numpy/svd_reference.json")).unwrap();
    let reference: Value = serde_json::from_str(&text).unwrap();
    let cases = reference["cases"].as_array().unwrap();
    assert!(cases.len() >= 10);
    for c in cases {
        let q: Vec<String> = c["q"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap().to_string())
            .collect();
        let urdf = path(c["urdf"].as_str().unwrap());
        let args = [
            "tolerance",
            &urdf,
            "--tip",
            c["tip"].as_str().unwrap(),
            "--joints",
            &q.join(","),
            "--allowed",
            "1mm,1mm,1mm",
            "--json",
        ];
        let j = run_json(chainacc().args(args));
        let k = &j["solutions"][0]["conditioning"];
        let expected: Vec<f64> = c["singular_values"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        for (i, e) in expected.iter().enumerate() {
            let got = k["singular_values"][i].as_f64().unwrap();
            assert!(
                (got - e).abs() <= 1e-14 * expected[0],
                "{}: sigma_{i} {got} vs numpy {e}",
                c["label"]
            );
        }
        let rank = expected.iter().filter(|&&s| s > 1e-9 * expected[0]).count();
        assert_eq!(k["rank"], rank, "{}", c["label"]);
    }
    let axis = path("tests/data/rough/on_axis.urdf");
    let args = [
        "tolerance",
        &axis,
        "--tool",
        "0.3,0,0.4",
        "--joints",
        "0.3",
        "--allowed",
        "1mm,1mm,1mm",
    ];
    let j = run_json(chainacc().args(args).arg("--json"));
    assert_eq!(j["solutions"][0]["conditioning"]["rank"], 0, "{j}");
    assert_eq!(j["solutions"][0]["all_axes"][0], Value::Null, "{j}");
    let text = run_ok(chainacc().args(args));
    assert!(
        text.contains("unconstrained") && text.contains("rank 0 of 3"),
        "{text}"
    );
}
