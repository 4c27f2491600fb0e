//! `chainacc init` through the real binary: for every bundled robot, the starter config it prints
//! runs through `chainacc analyze` cleanly. Each test works in an empty temporary folder into which
//! the URDF is copied, so the relative `urdf:` path the starter writes must resolve from the
//! folder the config is saved in.

use serde_json::Value;
use std::path::Path;
use std::time::Duration;

use crate::common;
use common::cli::chainacc_within;
use common::fixtures::repo;

/// Runs `chainacc <args>` in `dir` (killed after 60 s), asserts exit 0 and an empty stderr, and
/// returns stdout.
fn run_in(dir: &Path, args: &[&str]) -> String {
    let out = chainacc_within(Duration::from_secs(60))
        .current_dir(dir)
        .args(args)
        .output()
        .expect("chainacc runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(
        out.status.code(),
        Some(0),
        "chainacc {}: stderr:\n{stderr}",
        args.join(" ")
    );
    // init says which tip it guessed on stderr; nothing else may be there.
    assert!(
        stderr
            .lines()
            .all(|l| l.starts_with("chainacc: note: tip '") && l.contains("guessed among")),
        "chainacc {}: stderr:\n{stderr}",
        args.join(" ")
    );
    String::from_utf8(out.stdout).expect("stdout is UTF-8")
}

/// Copies `robots/<robot>.urdf` to `<dir>/<dest>`, creating its folder.
fn copy_robot(dir: &Path, robot: &str, dest: &str) {
    let to = dir.join(dest);
    std::fs::create_dir_all(to.parent().unwrap()).unwrap();
    std::fs::copy(repo(&format!("robots/{robot}.urdf")), to).unwrap();
}

/// `chainacc init <init_args> > <name>.yaml && chainacc analyze <name>.yaml --out out`, in `dir`;
/// checks the analysis and returns the config text and the JSON summary.
fn init_then_analyze(dir: &Path, name: &str, init_args: &[&str]) -> (String, Value) {
    let mut args = vec!["init"];
    args.extend_from_slice(init_args);
    let yaml = run_in(dir, &args);
    let again = run_in(dir, &args);
    assert_eq!(yaml, again, "init is not deterministic");
    let config = format!("{name}.yaml");
    std::fs::write(dir.join(&config), &yaml).unwrap();
    let out = format!("out-{name}");
    let text = run_in(dir, &["analyze", &config, "--out", &out]);
    assert!(text.contains("== Point P0 at"), "{text}");
    let summary: Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join(&out).join("summary.json")).unwrap(),
    )
    .unwrap();
    let a = &summary["analysis"];
    let point = &a["points"][0];
    let chosen = &point["branches"][point["chosen"].as_u64().unwrap() as usize];
    assert_eq!(chosen["within_limits"], Value::Bool(true), "{yaml}");
    let trajectories = a["trajectories"].as_array().unwrap();
    assert_eq!(trajectories.len(), 1, "{yaml}");
    let t = &trajectories[0];
    assert_eq!(t["samples"].as_array().unwrap().len(), 21);
    assert_eq!(t["warnings"], Value::Array(vec![]), "{yaml}");
    assert!(t["largest_step"].as_f64().unwrap() < 0.1, "{yaml}");
    (yaml, summary)
}

/// Every line that sets a key carries a comment, on the line or on the line above.
fn every_key_commented(yaml: &str) {
    let lines: Vec<&str> = yaml.lines().collect();
    for (i, l) in lines.iter().enumerate() {
        let t = l.trim_start();
        if t.is_empty() || t.starts_with('#') {
            continue;
        }
        let above = i > 0 && lines[i - 1].trim_start().starts_with('#');
        assert!(
            l.contains(" # ") || above,
            "line {} has no comment: {l}\n{yaml}",
            i + 1
        );
    }
}

#[test]
fn init_rrr() {
    let dir = tempfile::tempdir().unwrap();
    copy_robot(dir.path(), "rrr", "rrr.urdf");
    let (yaml, summary) = init_then_analyze(dir.path(), "rrr", &["rrr.urdf"]);
    every_key_commented(&yaml);
    assert!(yaml.contains("  urdf: rrr.urdf "), "{yaml}");
    assert!(yaml.contains("  tip: tool_point "), "{yaml}");
    assert!(yaml.contains("methods: [equal-errors]"), "{yaml}");
    assert!(yaml.contains("The tool point at q = 0"), "{yaml}");
    // At q = 0 the paper's tool point is at (p1, L2 + p2, L1 + p3).
    assert!(yaml.contains("position: [0.15, 1.6, 1.4]"), "{yaml}");
    assert_eq!(
        summary["analysis"]["points"][0]["branches"]
            .as_array()
            .unwrap()
            .len(),
        4
    );
}

#[test]
fn init_puma560() {
    let dir = tempfile::tempdir().unwrap();
    copy_robot(dir.path(), "puma560", "puma560.urdf");
    let (yaml, _) = init_then_analyze(dir.path(), "puma", &["puma560.urdf"]);
    every_key_commented(&yaml);
    assert!(yaml.contains("  tip: flange "), "{yaml}");
    assert!(yaml.contains("the only leaf link"), "{yaml}");
}

#[test]
fn init_ur5_with_tip_in_a_subfolder() {
    // As in the README: `chainacc init robots/ur5.urdf --tip tool0 > ur5.yaml`.
    let dir = tempfile::tempdir().unwrap();
    copy_robot(dir.path(), "ur5", "robots/ur5.urdf");
    let (yaml, summary) = init_then_analyze(
        dir.path(),
        "ur5",
        &["robots/ur5.urdf", "--tip", "tool0", "--tool", "0,0,0.1"],
    );
    every_key_commented(&yaml);
    assert!(yaml.contains("  urdf: robots/ur5.urdf "), "{yaml}");
    assert!(yaml.contains("  tip: tool0 "), "{yaml}");
    assert!(yaml.contains("    xyz: [0, 0, 0.1] "), "{yaml}");
    assert!(!yaml.contains("Guessed"), "{yaml}");
    let tool = &summary["analysis"]["chain"]["tool_point"];
    assert_eq!(tool, &serde_json::json!([0.0, 0.0, 0.1]));
    // Six joints for three equations: many distinct solutions.
    let branches = summary["analysis"]["points"][0]["branches"]
        .as_array()
        .unwrap()
        .len();
    assert!(branches > 4, "{branches} branches");
}

#[test]
fn init_ur5_guesses_the_tip() {
    // The UR5 URDF has three leaves (ee_link, tool0, and `base` with no moving joint).
    let dir = tempfile::tempdir().unwrap();
    copy_robot(dir.path(), "ur5", "ur5.urdf");
    let (yaml, summary) = init_then_analyze(dir.path(), "ur5", &["ur5.urdf"]);
    every_key_commented(&yaml);
    assert!(yaml.contains("  base: world "), "{yaml}");
    assert!(yaml.contains("  tip: tool0 "), "{yaml}");
    assert!(
        yaml.contains("Guessed: the URDF has 3 leaf links"),
        "{yaml}"
    );
    assert!(yaml.contains("#   ee_link: 6 moving joints"), "{yaml}");
    assert!(yaml.contains("#   base: cannot be a tip"), "{yaml}");
    assert_eq!(summary["analysis"]["chain"]["tip_link"], "tool0");
}

#[test]
fn init_panda_guesses_the_hand_tcp_not_a_finger() {
    // The longest chain of moving joints ends at a finger (7 revolute + 1 prismatic joint), but a
    // finger is not the arm's end: init picks the TCP, named like a tool, and lists the fingers.
    let dir = tempfile::tempdir().unwrap();
    copy_robot(dir.path(), "panda", "panda.urdf");
    let (yaml, summary) = init_then_analyze(dir.path(), "panda", &["panda.urdf"]);
    every_key_commented(&yaml);
    assert!(yaml.contains("  tip: panda_hand_tcp "), "{yaml}");
    assert!(yaml.contains("#   panda_hand: 7 moving joints"), "{yaml}");
    // The right finger's joint mimics the left one's: its chain loads, with the left finger's
    // joint as its 8th coordinate.
    assert!(
        yaml.contains("#   panda_leftfinger: 8 moving joints, a finger"),
        "{yaml}"
    );
    assert!(
        yaml.contains("#   panda_rightfinger: 8 moving joints, a finger"),
        "{yaml}"
    );
    assert!(yaml.contains("methods: [equal-errors]"), "{yaml}");
    // q = 0 is outside joint 4's limits (-176 .. -4 deg): the middle of the ranges instead.
    assert!(yaml.contains("Passed over: q = 0"), "{yaml}");
    assert!(yaml.contains("\"-90 deg\""), "{yaml}");
    assert_eq!(summary["analysis"]["chain"]["types"], "R-R-R-R-R-R-R");
}

#[test]
fn init_panda_finger_mixes_joints_and_shares_by_effects() {
    // Asked for the finger (7 revolute + 1 prismatic joint): R and T mix, so the starter uses
    // equal-effects.
    let dir = tempfile::tempdir().unwrap();
    copy_robot(dir.path(), "panda", "panda.urdf");
    let (yaml, summary) = init_then_analyze(
        dir.path(),
        "panda",
        &["panda.urdf", "--tip", "panda_leftfinger"],
    );
    every_key_commented(&yaml);
    assert!(yaml.contains("  tip: panda_leftfinger "), "{yaml}");
    assert!(yaml.contains("methods: [equal-effects]"), "{yaml}");
    assert!(yaml.contains("mixes revolute and prismatic"), "{yaml}");
    assert_eq!(summary["analysis"]["chain"]["types"], "R-R-R-R-R-R-R-T");
}

#[test]
fn init_panda_hand_tcp() {
    let dir = tempfile::tempdir().unwrap();
    copy_robot(dir.path(), "panda", "panda.urdf");
    let (yaml, _) = init_then_analyze(
        dir.path(),
        "panda_tcp",
        &["panda.urdf", "--tip", "panda_hand_tcp"],
    );
    every_key_commented(&yaml);
    assert!(yaml.contains("methods: [equal-errors]"), "{yaml}");
    assert!(
        yaml.contains("seed: [\"0 deg\", \"0 deg\", \"0 deg\", \"-90 deg\", \"0 deg\", \"107 deg\", \"0 deg\"]"),
        "{yaml}"
    );
}

#[test]
fn init_with_an_absolute_path_and_a_base() {
    // An absolute URDF path is written as it is, so the config works from any folder.
    let dir = tempfile::tempdir().unwrap();
    let elsewhere = tempfile::tempdir().unwrap();
    copy_robot(elsewhere.path(), "ur5", "ur5.urdf");
    let urdf = elsewhere.path().join("ur5.urdf");
    let (yaml, summary) = init_then_analyze(
        dir.path(),
        "abs",
        &[
            urdf.to_str().unwrap(),
            "--base",
            "base_link",
            "--tip",
            "tool0",
            "--tool",
            "0,0,100mm,0,0,90",
            "--deg",
        ],
    );
    assert!(yaml.contains("An absolute path"), "{yaml}");
    assert!(yaml.contains("base link, as given"), "{yaml}");
    assert!(
        yaml.contains("rpy: [\"0 deg\", \"0 deg\", \"90 deg\"]"),
        "{yaml}"
    );
    assert_eq!(summary["analysis"]["chain"]["base_link"], "base_link");
}
