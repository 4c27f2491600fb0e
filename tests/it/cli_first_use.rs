//! What a new user hits first, each through the real binary: flag errors and negative values,
//! IK inside the joint limits, targets the chain only approaches, init's tip, and long chains.
//! The wording of the output is in `cli_output_wording.rs`.
//!
//! The corpus files used here are copies from example-robot-data
//! (`tests/data/corpus/example-robot-data/`, with its licence).

use crate::common;
use chainacc::fk;
use chainacc::ik::{self, IkOptions, Target};
use chainacc::urdf::{self, ChainSpec};
use common::cli::{chainacc, list, run_json, run_ok};
use common::fixtures::{path, repo};

fn corpus(rel: &str) -> String {
    path(&format!(
        "tests/data/corpus/example-robot-data/robots/{rel}"
    ))
}

/// Asserts a failure with exit code `code` and a single `chainacc: error: ...` line on stderr
/// that contains every one of `words`; returns that line.
fn fails(args: &[&str], code: i32, words: &[&str]) -> String {
    let line = common::cli::fails_with(chainacc().args(args), code);
    for w in words {
        assert!(line.contains(w), "{args:?}: '{w}' missing from {line}");
    }
    line
}

/// Every value flag takes a negative number (and says what is wrong with it), every
/// clap error is one line with status 2, failures have status 1.
#[test]
fn negative_values_are_accepted_and_errors_are_one_line() {
    let rrr = path("robots/rrr.urdf");
    let neg = ["tolerance", &rrr, "--joints", "0.1,0.2,0.3", "--allowed"];
    fails(
        &[&neg[..], &["-0.0075,0.0075,0.0125"]].concat(),
        1,
        &["must be a positive number", "-0.0075"],
    );
    // Negative values in every other value flag are read as values, not as flags.
    let out = run_ok(chainacc().args([
        "tolerance",
        &rrr,
        "--joints",
        "-0.1,-0.2,-0.3",
        "--allowed",
        "1mm,1mm,1mm",
        "--tool",
        "-0.1,-0.2,-0.3",
        "--scale",
        "1,1,1",
    ]));
    assert!(out.contains("configuration given with --joints"), "{out}");
    run_ok(chainacc().args([
        "ik",
        &rrr,
        "--target",
        "-0.25,1.5,1.5",
        "--seed",
        "-1,-2,-3",
    ]));
    fails(
        &[
            "tolerance",
            &rrr,
            "--joints",
            "0,0,0",
            "--allowed",
            "1mm,1mm,1mm",
            "--bogus",
        ],
        2,
        &["--bogus", "usage:"],
    );
    fails(&["tolerance", &rrr, "--joints", "0,0,0"], 2, &["--allowed"]);
    fails(&["fk", &rrr], 2, &["--joints"]);
}

/// IK prefers a converged solution inside the joint limits; when none exists it says so,
/// in the text and in the JSON.
#[test]
fn ik_prefers_solutions_inside_the_limits_and_warns_when_none_is() {
    let baxter = corpus("baxter_description/urdf/baxter.urdf");
    let spec = ChainSpec {
        tip: Some("left_gripper".into()),
        ..Default::default()
    };
    let chain = urdf::load_chain(&baxter, &spec).unwrap();
    let q0: Vec<f64> = chain
        .joints()
        .iter()
        .map(|j| j.limits.map_or(0.0, |l| 0.5 * (l.lower + l.upper) + 0.2))
        .collect();
    let p = fk::tool_point(&chain, &q0);
    let target = Target::Position(p);
    // A seed from which plain Newton-Raphson converges outside the limits.
    let seed = ik::starting_points(&chain, 192)
        .into_iter()
        .find(|s| {
            ik::solve(&chain, &target, s, &IkOptions::default()).is_ok_and(|r| !r.within_limits)
        })
        .expect("a seed that converges outside the limits");
    let t = list(&[p.x, p.y, p.z]);
    let args = [
        "ik",
        &baxter,
        "--tip",
        "left_gripper",
        "--target",
        &t,
        "--seed",
        &list(&seed),
    ];
    let j = run_json(chainacc().args(args).arg("--json"));
    assert_eq!(j["solutions"][0]["within_limits"], true, "{j}");
    assert_eq!(j["solution_within_limits"], true);
    let text = run_ok(chainacc().args(args));
    assert!(!text.contains("warning"), "{text}");
    // Joint 1 limited to +/-0.1 rad: no branch of P0 is inside.
    let tight = path("tests/data/rough/rrr_tight.urdf");
    let ik = ["ik", &tight, "--target", "-0.25,1.5,1.5"];
    let text = run_ok(chainacc().args(ik));
    assert!(
        text.contains("warning: no solution inside the joint limits was found"),
        "{text}"
    );
    let j = run_json(chainacc().args(ik).arg("--json"));
    assert_eq!(j["solution_within_limits"], false);
    let tol = [
        "tolerance",
        &tight,
        "--target",
        "-0.25,1.5,1.5",
        "--allowed",
        "1mm,1mm,1mm",
    ];
    let text = run_ok(chainacc().args(tol));
    assert!(
        text.contains("no solution inside the joint limits"),
        "{text}"
    );
    assert!(text.contains("(outside joint limits)"), "{text}");
    let j = run_json(chainacc().args(tol).arg("--json"));
    assert_eq!(j["solution_within_limits"], false);
}

/// A target a planar arm can only approach is accepted within a hundredth of the
/// smallest allowed error, and its distance reported; IK errors print the target with every
/// digit; `init` writes points its configs reach.
#[test]
fn targets_the_chain_only_approaches_are_reported_with_their_distance() {
    let two = corpus("asr_twodof_description/urdf/TwoDofs.urdf");
    let chain = urdf::load_chain(&two, &ChainSpec::default()).unwrap();
    let p = fk::tool_point(&chain, &[0.4, 0.9]);
    // 2 um off the arm's plane (z = const): within 1 % of 0.5 mm, not within 1e-12 m.
    let t = list(&[p.x, p.y, p.z + 2e-6]);
    let args = [
        "tolerance",
        &two,
        "--target",
        &t,
        "--allowed",
        "0.5mm,0.5mm,0.5mm",
    ];
    let text = run_ok(chainacc().args(args));
    assert!(
        text.contains("The target is 2.0e-6 m from the closest point the chain reaches; it cannot move along (0.000000, 0.000000, 1.000000)"),
        "{text}"
    );
    let j = run_json(chainacc().args(args).arg("--json"));
    let d = j["solutions"][0]["shortfall"]["distance_m"]
        .as_f64()
        .unwrap();
    assert!((d - 2e-6).abs() < 1e-12, "{j}");
    // Beyond 1 % of the allowed error the target is refused, printed with every digit.
    let far = list(&[p.x, p.y, p.z + 1e-4]);
    let far_z = (p.z + 1e-4).to_string();
    let e = fails(
        &[
            "tolerance",
            &two,
            "--target",
            &far,
            "--allowed",
            "0.5mm,0.5mm,0.5mm",
        ],
        1,
        &["did not converge", &far_z],
    );
    assert!(e.contains(&p.x.to_string()), "{e}");
    // init + analyze on the two planar arms of the corpus: the configs analyse, with the points
    // written exactly where rounding would leave the chain's reach.
    for (urdf, reach_point) in [
        (two.clone(), false),
        (
            corpus("double_pendulum_description/urdf/double_pendulum_continuous.urdf"),
            true,
        ),
    ] {
        let dir = tempfile::tempdir().unwrap();
        let yaml = run_ok(chainacc().args(["init", &urdf]));
        let cfg = dir.path().join("c.yaml");
        std::fs::write(&cfg, &yaml).unwrap();
        let out = run_ok(
            chainacc()
                .args(["analyze", "--verbose"])
                .arg(&cfg)
                .arg("--out")
                .arg(dir.path().join("o")),
        );
        assert!(
            !out.contains("closest point the chain reaches"),
            "{urdf}: {out}"
        );
        let position = yaml
            .lines()
            .find(|l| l.trim_start().starts_with("position:"))
            .unwrap();
        let digits = position
            .split(['[', ',', ']'])
            .map(|v| v.trim().split('.').nth(1).map_or(0, str::len))
            .max();
        assert_eq!(digits.unwrap() > 6, reach_point, "{urdf}: {position}");
    }
}

/// Init's tip is the end of the arm, not a finger, and it says which it chose and which
/// others exist.
#[test]
fn init_picks_the_arm_not_a_finger() {
    let tiago_text =
        std::fs::read_to_string(corpus("tiago_description/robots/tiago.urdf")).unwrap();
    // (Its xacro comments are another issue: without them the file is plain URDF.)
    let mut stripped = String::new();
    let mut rest = tiago_text.as_str();
    while let Some(i) = rest.find("<!--") {
        stripped.push_str(&rest[..i]);
        rest = rest[i..].split_once("-->").map_or("", |(_, r)| r);
    }
    stripped.push_str(rest);
    let dir = tempfile::tempdir().unwrap();
    let tiago = dir.path().join("tiago.urdf");
    std::fs::write(&tiago, stripped).unwrap();
    let cases = [
        (
            corpus("baxter_description/urdf/baxter.urdf"),
            "left_gripper",
            "l_gripper_l_finger_tip",
        ),
        (
            corpus("kinova_description/robots/kinova.urdf"),
            "j2s6s200_end_effector",
            "j2s6s200_link_finger_tip_1",
        ),
        (
            path("robots/panda.urdf"),
            "panda_hand_tcp",
            "panda_leftfinger",
        ),
        (
            tiago.display().to_string(),
            "hand_grasping_frame",
            "hand_index_flex_3_link",
        ),
    ];
    for (urdf, tip, finger) in cases {
        let out = chainacc().args(["init", &urdf]).output().unwrap();
        assert!(out.status.success());
        let yaml = String::from_utf8(out.stdout).unwrap();
        let stderr = String::from_utf8(out.stderr).unwrap();
        assert!(yaml.contains(&format!("  tip: {tip} ")), "{urdf}: {yaml}");
        assert!(
            yaml.contains(&format!("#   {finger}: ")) && yaml.contains("a finger"),
            "{yaml}"
        );
        assert!(
            stderr.contains(&format!("note: tip '{tip}' guessed among")),
            "{stderr}"
        );
    }
}

/// Above 8 joints the reports list the worst corners and the counts, and the corner CSV
/// keeps every corner.
#[test]
fn long_chains_list_the_worst_corners_and_keep_every_corner_in_the_csv() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = repo("tests/data/rough/snake10.urdf");
    let yaml = run_ok(chainacc().arg("init").arg(&urdf));
    let cfg = dir.path().join("snake.yaml");
    std::fs::write(&cfg, yaml).unwrap();
    let o = dir.path().join("o");
    let text = run_ok(
        chainacc()
            .args(["analyze", "--verbose"])
            .arg(&cfg)
            .arg("--out")
            .arg(&o),
    );
    assert!(text.lines().count() < 300, "{} lines", text.lines().count());
    assert!(text.contains("only the 16 corners farthest from nominal of the 1024 are listed (10 joints); P0_corners.csv holds every corner"), "{text}");
    assert!(text.contains("of 1024 corners outside"), "{text}");
    let size = |f: &str| std::fs::metadata(o.join(f)).unwrap().len();
    assert!(size("summary.json") < 1_000_000 && size("report.html") < 500_000);
    let json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(o.join("summary.json")).unwrap()).unwrap();
    let table = &json["analysis"]["points"][0]["results"][0]["corners"][0];
    assert_eq!(table["corners"].as_array().unwrap().len(), 16);
    assert_eq!(table["corners_total"], 1024);
    let html = std::fs::read_to_string(o.join("report.html")).unwrap();
    assert!(html.contains("P0_corners.csv holds every corner"));
    // The CSV: every corner of the 3 per-axis and 3 all-axes tables, and a header.
    let csv = std::fs::read_to_string(o.join("P0_corners.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 6 * 1024);
}
