//! The command line on bad input: every test runs the real `chainacc` binary and expects a
//! non-zero exit, one line on stderr starting with "chainacc: error:" that names the file and the
//! joint, link or key at fault, nothing on stdout, and no panic. The fixtures are in
//! tests/data/bad/ (each says in a comment what is wrong with it).

use assert_cmd::Command;
use std::path::{Path, PathBuf};
use std::time::Duration;

use crate::common;
use common::cli::{chainacc_bin, chainacc_within, fails, names_in, output_ok};
use common::fixtures::{repo, rrr_urdf};

fn bad(name: &str) -> PathBuf {
    repo("tests/data/bad").join(name)
}

/// Every run on bad input is bounded: a hang fails the test (the bound is generous: the bundled
/// analysis takes about 2 s alone, far longer on a loaded machine).
fn chainacc() -> Command {
    chainacc_within(Duration::from_secs(120))
}

/// Runs a command clap must reject (bad flags): non-zero exit, no panic.
fn usage_error(cmd: &mut Command) {
    let out = cmd.output().expect("chainacc runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "a usage error exited with success");
    assert!(!stderr.contains("panicked"), "panic:\n{stderr}");
    assert!(!stderr.trim().is_empty(), "no usage message");
}

fn has(msg: &str, parts: &[&str]) {
    for p in parts {
        assert!(msg.contains(p), "message lacks '{p}': {msg}");
    }
}

/// The 1-based line of the first line of `file` containing `needle`.
fn line_of(file: &Path, needle: &str) -> usize {
    let text = std::fs::read_to_string(file).unwrap();
    text.lines()
        .position(|l| l.contains(needle))
        .unwrap_or_else(|| panic!("'{needle}' not in {}", file.display()))
        + 1
}

/// Line and column of `needle` in `file`, both 1-based.
fn line_column_of(file: &Path, needle: &str) -> (usize, usize) {
    let text = std::fs::read_to_string(file).unwrap();
    for (i, l) in text.lines().enumerate() {
        if let Some(c) = l.find(needle) {
            return (i + 1, c + 1);
        }
    }
    panic!("'{needle}' not in {}", file.display())
}

/// The numbers after `file_name:` in the message, e.g. `[14, 14]` for `x.yaml:14:14:`.
fn location(msg: &str, file_name: &str) -> Vec<usize> {
    let at = msg
        .find(&format!("{file_name}:"))
        .unwrap_or_else(|| panic!("no '{file_name}:' in: {msg}"));
    msg[at + file_name.len()..]
        .split(':')
        .skip(1)
        .map_while(|s| s.parse().ok())
        .collect()
}

fn info(urdf: &Path) -> String {
    fails(chainacc().arg("info").arg(urdf))
}

// ---------------------------------------------------------------------------------------------
// Files that are not a URDF

#[test]
fn truncated_urdf() {
    let msg = info(&bad("truncated.urdf"));
    has(
        &msg,
        &["truncated.urdf", "not a valid URDF", "file truncated?"],
    );
}

#[test]
fn not_xml() {
    let msg = info(&bad("not_xml.urdf"));
    has(&msg, &["not_xml.urdf", "not XML"]);
}

#[test]
fn xml_but_not_urdf() {
    let msg = info(&bad("not_urdf.urdf"));
    has(&msg, &["not_urdf.urdf", "not a URDF", "<robot>"]);
}

#[test]
fn empty_file() {
    let msg = info(&bad("empty.urdf"));
    has(&msg, &["empty.urdf", "empty"]);
}

#[test]
fn xacro_file() {
    // Expanded natively; the model's errors name the xacro file.
    let msg = info(&bad("robot.urdf.xacro"));
    has(
        &msg,
        &["robot.urdf.xacro (xacro output)", "no child joints"],
    );
}

#[test]
fn urdf_file_missing_or_a_folder() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("nowhere.urdf");
    let msg = info(&missing);
    has(&msg, &["nowhere.urdf", "os error 2"]);
    assert_eq!(
        msg.matches("os error").count(),
        1,
        "the OS error is repeated: {msg}"
    );
    let msg = info(dir.path());
    has(&msg, &[&dir.path().display().to_string(), "os error"]);
    assert_eq!(msg.matches("os error").count(), 1, "{msg}");
}

// ---------------------------------------------------------------------------------------------
// Invalid models

#[test]
fn missing_tip_link_lists_the_links() {
    let msg = fails(
        chainacc()
            .arg("info")
            .arg(rrr_urdf())
            .args(["--tip", "nosuchlink"]),
    );
    has(
        &msg,
        &[
            "rrr.urdf",
            "nosuchlink",
            "base_link, link1, link2, link3, tool_point",
        ],
    );
}

#[test]
fn missing_base_link() {
    let msg = fails(chainacc().arg("fk").arg(rrr_urdf()).args([
        "--base",
        "nosuchbase",
        "--joints",
        "0,0,0",
    ]));
    has(&msg, &["rrr.urdf", "nosuchbase", "link3"]);
}

/// The message names the file with the line of `<joint name="{joint}"`, and every part.
fn joint_error(fixture: &str, joint: &str, parts: &[&str]) {
    let path = bad(fixture);
    let msg = info(&path);
    let line = line_of(&path, &format!("<joint name=\"{joint}\""));
    has(
        &msg,
        &[&format!("{fixture}:{line}:"), &format!("'{joint}'")],
    );
    has(&msg, parts);
}

#[test]
fn joint_with_missing_parent_link() {
    joint_error("missing_parent.urdf", "joint2", &["link_missing", "parent"]);
}

#[test]
fn duplicate_link_name() {
    let path = bad("duplicate_link.urdf");
    let msg = info(&path);
    let line = line_of(&path, "<link name=\"link1\"");
    has(
        &msg,
        &[
            &format!("duplicate_link.urdf:{line}:"),
            "duplicate link",
            "'link1'",
        ],
    );
}

#[test]
fn duplicate_joint_name() {
    joint_error("duplicate_joint.urdf", "joint1", &["duplicate joint"]);
}

#[test]
fn floating_joint_on_the_path() {
    joint_error("floating.urdf", "joint2", &["floating"]);
}

#[test]
fn planar_joint_on_the_path() {
    joint_error("planar.urdf", "joint2", &["planar"]);
}

#[test]
fn mimic_joint_whose_target_is_missing() {
    let path = repo("tests/data/mimic/missing_target.urdf");
    let msg = info(&path);
    has(
        &msg,
        &[
            "missing_target.urdf:14:",
            "'joint2'",
            "'joint_1'",
            "does not exist",
        ],
    );
}

#[test]
fn zero_axis() {
    joint_error("zero_axis.urdf", "joint2", &["axis", "zero"]);
}

#[test]
fn nan_axis() {
    joint_error("nan_axis.urdf", "joint2", &["axis", "NaN"]);
}

#[test]
fn infinite_origin() {
    joint_error(
        "inf_origin.urdf",
        "joint2",
        &["origin", "inf", "not finite"],
    );
}

#[test]
fn infinite_axis() {
    joint_error("inf_axis.urdf", "joint2", &["axis", "inf"]);
}

#[test]
fn nan_origin() {
    joint_error(
        "nan_origin.urdf",
        "joint2",
        &["origin", "NaN", "not finite"],
    );
}

#[test]
fn lower_limit_above_upper_limit() {
    joint_error(
        "lower_above_upper.urdf",
        "joint2",
        &["lower", "upper", "1.5"],
    );
}

#[test]
fn several_leaves_without_tip() {
    let msg = info(&bad("two_leaves.urdf"));
    has(&msg, &["two_leaves.urdf", "link2", "link3", "--tip"]);
}

#[test]
fn tip_not_below_base() {
    let msg = fails(
        chainacc()
            .arg("info")
            .arg(rrr_urdf())
            .args(["--base", "link2", "--tip", "link1"]),
    );
    has(&msg, &["rrr.urdf", "'link1'", "'link2'", "not below"]);
}

// ---------------------------------------------------------------------------------------------
// Bad numbers on the command line

#[test]
fn unreachable_target_for_ik() {
    for all in [false, true] {
        let mut cmd = chainacc();
        cmd.arg("ik").arg(rrr_urdf()).arg("--target=5,5,5");
        if all {
            cmd.arg("--all");
        }
        let msg = fails(&mut cmd);
        has(
            &msg,
            &["did not converge", "residual", "iterations", "(5, 5, 5) m"],
        );
    }
}

#[test]
fn unreachable_target_for_tolerance() {
    let msg = fails(chainacc().arg("tolerance").arg(rrr_urdf()).args([
        "--target=5,5,5",
        "--allowed",
        "1mm,1mm,1mm",
    ]));
    has(&msg, &["did not converge", "residual", "iterations"]);
}

#[test]
fn allowed_error_zero_negative_or_nan() {
    let tol = |allowed: &str| {
        fails(
            chainacc()
                .arg("tolerance")
                .arg(rrr_urdf())
                .args(["--target=-0.25,1.5,1.5", &format!("--allowed={allowed}")]),
        )
    };
    has(&tol("0,1mm,1mm"), &["allowed", "along x", "positive", "0"]);
    has(
        &tol("1mm,-1mm,1mm"),
        &["allowed", "along y", "positive", "-0.001"],
    );
    has(&tol("1mm,1mm,NaN"), &["--allowed", "'NaN'"]);
    has(&tol("1mm,1mm"), &["--allowed", "three", "2"]);
}

#[test]
fn wrong_number_of_joint_values() {
    for q in ["0,0", "0,0,0,0"] {
        let msg = fails(chainacc().arg("fk").arg(rrr_urdf()).args(["--joints", q]));
        has(&msg, &["--joints", "3 joints", "joint1, joint2, joint3"]);
    }
    let msg = fails(chainacc().arg("tolerance").arg(rrr_urdf()).args([
        "--joints",
        "0.1,0.2",
        "--allowed",
        "1mm,1mm,1mm",
    ]));
    has(&msg, &["--joints", "2 values", "3 joints"]);
    let msg = fails(chainacc().arg("ik").arg(rrr_urdf()).args([
        "--target=-0.25,1.5,1.5",
        "--seed",
        "0,0",
    ]));
    has(&msg, &["--seed", "2 values"]);
    let msg = fails(
        chainacc()
            .arg("fk")
            .arg(rrr_urdf())
            .args(["--joints", "0,abc,0"]),
    );
    has(&msg, &["--joints", "'abc'"]);
}

#[test]
fn clap_rejects_bad_flags() {
    usage_error(chainacc().arg("fk").arg(rrr_urdf()));
    usage_error(
        chainacc()
            .arg("fk")
            .arg(rrr_urdf())
            .args(["--joints", "0,0,0", "--bogus"]),
    );
    usage_error(chainacc().arg("tolerance").arg(rrr_urdf()).args([
        "--target=-0.25,1.5,1.5",
        "--allowed",
        "1mm,1mm,1mm",
        "--method",
        "equal-nothing",
    ]));
    usage_error(chainacc().arg("tolerance").arg(rrr_urdf()).args([
        "--target=-0.25,1.5,1.5",
        "--joints",
        "0,0,0",
        "--allowed",
        "1mm,1mm,1mm",
    ]));
    usage_error(chainacc().arg("frobnicate"));
}

// ---------------------------------------------------------------------------------------------
// Bad configs

fn analyze(config: &Path) -> String {
    let dir = tempfile::tempdir().unwrap();
    let msg = fails(
        chainacc()
            .current_dir(dir.path())
            .arg("analyze")
            .arg(config)
            .args(["--out", "out"]),
    );
    assert!(
        !dir.path().join("out").exists(),
        "a failed analyze created its output folder"
    );
    msg
}

#[test]
fn malformed_yaml() {
    let msg = analyze(&bad("malformed.yaml"));
    let loc = location(&msg, "malformed.yaml");
    assert_eq!(loc.len(), 2, "no line:column in: {msg}");
    assert!(
        loc[0] >= line_of(&bad("malformed.yaml"), "position:"),
        "{msg}"
    );
}

#[test]
fn yaml_with_an_unknown_key() {
    let path = bad("unknown_key.yaml");
    let msg = analyze(&path);
    has(&msg, &["colour", "unknown field"]);
    let (line, column) = line_column_of(&path, "colour:");
    assert_eq!(location(&msg, "unknown_key.yaml"), [line, column], "{msg}");
}

#[test]
fn yaml_with_a_wrong_type() {
    let path = bad("wrong_type.yaml");
    let msg = analyze(&path);
    has(&msg, &["samples", "\"many\""]);
    let (line, column) = line_column_of(&path, "many");
    assert_eq!(location(&msg, "wrong_type.yaml"), [line, column], "{msg}");
}

#[test]
fn yaml_trajectory_without_a_path() {
    let msg = analyze(&bad("no_path.yaml"));
    has(
        &msg,
        &["no_path.yaml", "trajectory 'AB'", "line", "waypoints"],
    );
}

#[test]
fn yaml_too_few_samples() {
    for (file, n) in [("samples_0.yaml", "0"), ("samples_1.yaml", "1")] {
        let msg = analyze(&bad(file));
        has(&msg, &[file, "trajectory 'AB'", "samples", "at least 2"]);
        assert!(msg.ends_with(&format!("got {n}")), "{msg}");
    }
}

#[test]
fn yaml_too_many_samples_fails_fast() {
    let start = std::time::Instant::now();
    let msg = analyze(&bad("samples_huge.yaml"));
    has(
        &msg,
        &[
            "samples_huge.yaml",
            "trajectory 'AB'",
            "at most",
            "10000000000",
        ],
    );
    assert!(
        start.elapsed() < Duration::from_secs(5),
        "took {:?}",
        start.elapsed()
    );
}

#[test]
fn yaml_urdf_that_does_not_exist() {
    let msg = analyze(&bad("missing_urdf.yaml"));
    has(
        &msg,
        &[
            "missing_urdf.yaml",
            "robot.urdf",
            "no_such_robot.urdf",
            "does not exist",
        ],
    );
}

#[test]
fn yaml_negative_allowed_error() {
    let msg = analyze(&bad("allowed_negative.yaml"));
    has(
        &msg,
        &["allowed_negative.yaml", "allowed", "along z", "positive"],
    );
}

#[test]
fn config_file_that_does_not_exist() {
    let msg = analyze(&repo("tests/data/bad/no_such_config.yaml"));
    has(&msg, &["no_such_config.yaml", "os error 2"]);
    assert_eq!(msg.matches("os error").count(), 1, "{msg}");
}

// ---------------------------------------------------------------------------------------------
// Output folder

#[test]
fn unwritable_output_folder() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("file.txt"), "a regular file").unwrap();
    let out = dir.path().join("file.txt").join("out");
    let msg = fails(
        chainacc()
            .current_dir(dir.path())
            .arg("analyze")
            .arg("--out")
            .arg(&out),
    );
    has(&msg, &["file.txt", "out"]);
    assert_eq!(
        std::fs::read_to_string(dir.path().join("file.txt")).unwrap(),
        "a regular file"
    );
}

#[test]
fn analyze_failing_midway_writes_nothing() {
    let config = bad("second_trajectory_unreachable.yaml");
    // Into a new folder: no file at all.
    let msg = analyze(&config);
    has(
        &msg,
        &[
            "second_trajectory_unreachable.yaml",
            "trajectory 'FAR'",
            "residual",
            "iterations",
        ],
    );

    // Into a folder holding an older run: that run is left as it was.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    std::fs::create_dir(&out).unwrap();
    let old = b"{\"an\": \"older summary\"}\n".to_vec();
    std::fs::write(out.join("summary.json"), &old).unwrap();
    let msg = fails(
        chainacc()
            .current_dir(dir.path())
            .arg("analyze")
            .arg(&config)
            .args(["--out", "out"]),
    );
    has(&msg, &["trajectory 'FAR'"]);
    assert_eq!(names_in(&out), ["summary.json"]);
    assert_eq!(std::fs::read(out.join("summary.json")).unwrap(), old);
}

#[test]
fn analyze_with_a_folder_in_the_way_writes_nothing() {
    // DE.csv, the last file written, is a folder: the rename would fail after the others.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    std::fs::create_dir_all(out.join("DE.csv")).unwrap();
    std::fs::write(out.join("DE.csv").join("keep"), "x").unwrap();
    let old = b"older summary".to_vec();
    std::fs::write(out.join("summary.json"), &old).unwrap();
    let msg = fails(
        chainacc()
            .current_dir(dir.path())
            .args(["analyze", "--out", "out"]),
    );
    has(&msg, &["DE.csv"]);
    assert_eq!(names_in(&out), ["DE.csv", "summary.json"]);
    assert_eq!(std::fs::read(out.join("summary.json")).unwrap(), old);
}

#[test]
fn out_is_the_config_file_itself() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = dir.path().join("c.yaml");
    std::fs::copy(repo("configs/rrr.yaml"), &cfg).unwrap();
    let before = std::fs::read(&cfg).unwrap();
    let msg = fails(
        chainacc()
            .current_dir(dir.path())
            .args(["analyze", "c.yaml", "--out", "c.yaml"]),
    );
    has(&msg, &["c.yaml"]);
    assert_eq!(std::fs::read(&cfg).unwrap(), before);
}

// ---------------------------------------------------------------------------------------------
// Stdout closed early (`chainacc analyze --json | head -1`)

#[test]
fn closed_stdout_exits_quietly() {
    use std::process::Stdio;
    let dir = tempfile::tempdir().unwrap();
    // The JSON summary is far larger than a pipe's buffer, so the write must fail.
    let mut child = std::process::Command::new(chainacc_bin())
        .current_dir(dir.path())
        .args(["analyze", "--json", "--out", "out"])
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(stderr.trim().is_empty(), "{stderr}");
    // The reader went away: nothing failed, so chainacc exits quietly with status 0.
    assert!(out.status.success(), "{:?}", out.status);
    // The files were complete before the printing started.
    assert!(dir.path().join("out/DE.csv").is_file());
}

// ---------------------------------------------------------------------------------------------
// Hints: "did you mean ...?", xacro, meshes

#[test]
fn yaml_misspelt_key_suggests_the_valid_one() {
    let path = bad("misspelt_key.yaml");
    let msg = analyze(&path);
    has(
        &msg,
        &[
            "unknown field `positon`",
            "expected one of",
            "did you mean `position`?",
        ],
    );
    let (line, column) = line_column_of(&path, "positon:");
    assert_eq!(location(&msg, "misspelt_key.yaml"), [line, column], "{msg}");
}

#[test]
fn yaml_misspelt_key_of_two_suggests_the_valid_one() {
    // serde's "expected `angle` or `length`" form.
    let path = bad("misspelt_display_key.yaml");
    let msg = analyze(&path);
    has(&msg, &["unknown field `lenght`", "did you mean `length`?"]);
    let (line, column) = line_column_of(&path, "lenght:");
    assert_eq!(
        location(&msg, "misspelt_display_key.yaml"),
        [line, column],
        "{msg}"
    );
}

#[test]
fn yaml_misspelt_method_suggests_the_valid_one() {
    let msg = analyze(&bad("misspelt_method.yaml"));
    has(
        &msg,
        &[
            "misspelt_method.yaml:",
            "unknown variant `equal-error`",
            "did you mean `equal-errors`?",
        ],
    );
}

#[test]
fn yaml_key_far_from_every_valid_one_gets_no_suggestion() {
    let msg = analyze(&bad("unknown_key.yaml"));
    has(&msg, &["colour"]);
    assert!(!msg.contains("did you mean"), "{msg}");
}

#[test]
fn misspelt_unit_suggests_the_known_one() {
    let path = bad("misspelt_unit.yaml");
    let msg = analyze(&path);
    has(
        &msg,
        &[
            "allowed.y",
            "unknown unit 'mmm'",
            "did you mean 'mm'?",
            "known units:",
        ],
    );
    assert_eq!(
        location(&msg, "misspelt_unit.yaml")[0],
        line_of(&path, "y: 7.5 mmm")
    );
    // The same on the command line, and for angles.
    let msg = fails(chainacc().arg("tolerance").arg(rrr_urdf()).args([
        "--target=-0.25,1.5,1.5",
        "--allowed",
        "1mm,1mmm,1mm",
    ]));
    has(&msg, &["--allowed", "'mmm'", "did you mean 'mm'?"]);
    let msg = fails(
        chainacc()
            .arg("fk")
            .arg(rrr_urdf())
            .args(["--joints", "10degs,0,0"]),
    );
    has(&msg, &["--joints", "'degs'", "did you mean 'deg'?"]);
    let msg = fails(
        chainacc()
            .arg("fk")
            .arg(rrr_urdf())
            .args(["--joints", "10degrees,0,0"]),
    );
    has(&msg, &["'degrees'", "did you mean 'deg'?"]);
    let msg = fails(
        chainacc()
            .arg("fk")
            .arg(rrr_urdf())
            .args(["--joints", "1furlong,0,0"]),
    );
    has(&msg, &["unknown unit 'furlong'"]);
    assert!(!msg.contains("did you mean"), "{msg}");
}

#[test]
fn misspelt_link_suggests_the_valid_one() {
    let msg = fails(
        chainacc()
            .arg("info")
            .arg(rrr_urdf())
            .args(["--tip", "link_3"]),
    );
    has(
        &msg,
        &[
            "rrr.urdf",
            "no link named 'link_3'",
            "did you mean 'link3'?",
        ],
    );
    let msg = fails(
        chainacc()
            .arg("init")
            .arg(rrr_urdf())
            .args(["--tip", "link_3"]),
    );
    has(&msg, &["no link named 'link_3'", "did you mean 'link3'?"]);
}

#[test]
fn xacro_file_names_and_contents() {
    // Named .urdf.xacro (the usual name) or .xacro in any case: expanded, and the errors of the
    // URDF it expands to name the xacro file.
    let dir = tempfile::tempdir().unwrap();
    for name in ["robot.urdf.xacro", "arm.xacro", "ARM.XACRO"] {
        let p = dir.path().join(name);
        std::fs::copy(bad("robot.urdf.xacro"), &p).unwrap();
        let msg = info(&p);
        has(
            &msg,
            &[
                &format!("{name} (xacro output)"),
                "'base_link' has no child joints",
            ],
        );
    }
    // Named .urdf but xacro inside: xacro elements, or only ${...} substitutions.
    let msg = info(&bad("xacro_in_a_urdf.urdf"));
    has(
        &msg,
        &["xacro_in_a_urdf.urdf (xacro output)", "no child joints"],
    );
    let msg = info(&bad("xacro_substitution.urdf"));
    has(
        &msg,
        &[
            "xacro_substitution.urdf:4: ",
            "undefined property 'prefix' in '${prefix}'",
        ],
    );
    // init says the same.
    let msg = fails(chainacc().arg("init").arg(bad("xacro_substitution.urdf")));
    has(
        &msg,
        &["xacro_substitution.urdf:4: ", "undefined property 'prefix'"],
    );
}

#[test]
fn meshes_are_never_opened() {
    // Not an error: the meshes of missing_meshes.urdf point at files that do not exist
    // (package://, relative, absolute, file://), and chainacc never opens them.
    let path = bad("missing_meshes.urdf");
    let dir = tempfile::tempdir().unwrap();
    for args in [
        vec!["info"],
        vec!["fk", "--joints", "0.1,0.2"],
        vec!["init"],
    ] {
        let out = chainacc()
            .current_dir(dir.path())
            .arg(args[0])
            .arg(&path)
            .args(&args[1..])
            .output()
            .expect("chainacc runs");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{args:?}: {stderr}");
        assert!(stderr.trim().is_empty(), "{args:?}: {stderr}");
    }
    // The real arms' package:// meshes are not in the repository either.
    let panda = repo("robots/panda.urdf");
    assert!(
        std::fs::read_to_string(&panda)
            .unwrap()
            .contains("package://example-robot-data/robots/panda_description/meshes")
    );
    output_ok(
        chainacc()
            .arg("info")
            .arg(&panda)
            .args(["--tip", "panda_hand_tcp"]),
    );
}
