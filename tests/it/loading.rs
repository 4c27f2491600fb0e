//! Loading real URDFs through the real binary (issue 9, items 1 and 2): files that xacro wrote
//! (xacro in their comments), elements chainacc never uses (`<texture/>`, two `<material>` in one
//! `<visual>`, `<gazebo>`, `<transmission>`, `<ros2_control>`, sensors, plugins) load; real xacro
//! files and errors in what chainacc does use are still refused, on one line naming the file,
//! the line and the element.

use assert_cmd::Command;
use std::path::{Path, PathBuf};
use std::time::Duration;

use crate::common;
use common::cli::{chainacc_within, output_ok, run};
use common::fixtures::{repo, rrr_urdf};

fn chainacc() -> Command {
    chainacc_within(Duration::from_secs(60))
}

fn corpus(rel: &str) -> PathBuf {
    repo("tests/data/corpus/example-robot-data/robots").join(rel)
}

/// Runs `info FILE [--tip TIP]` and asserts that it loads a chain of `joints` moving joints.
fn loads(file: &Path, tip: Option<&str>, joints: usize) {
    let mut cmd = chainacc();
    cmd.arg("info").arg(file);
    if let Some(t) = tip {
        cmd.arg(format!("--tip={t}"));
    }
    let out = output_ok(&mut cmd);
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert!(
        stdout
            .lines()
            .next()
            .unwrap()
            .contains(&format!(": {joints} joints")),
        "{}: {stdout}",
        file.display()
    );
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Runs `info FILE` on a file that must be refused; returns the one-line message.
fn refused(file: &Path) -> String {
    let (ok, stdout, stderr) = run(chainacc().arg("info").arg(file));
    assert!(
        !ok && stdout.is_empty(),
        "{}: loaded:\n{stdout}",
        file.display()
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 1, "not one line:\n{stderr}");
    assert!(lines[0].starts_with("chainacc: error: "), "{stderr}");
    lines[0].to_string()
}

/// The text outside XML comments.
fn outside_comments(text: &str) -> String {
    let mut out = String::new();
    let mut rest = text;
    while let Some(i) = rest.find("<!--") {
        out.push_str(&rest[..i]);
        rest = rest[i..].find("-->").map_or("", |j| &rest[i + j + 3..]);
    }
    out + rest
}

#[test]
fn files_that_xacro_wrote_load() {
    // Each keeps xacro elements or substitutions in its comments only (16 of the corpus's 69
    // files were refused as "a xacro file" for that).
    let files = [
        (
            "talos_data/robots/talos_left_arm.urdf",
            Some("gripper_left_motor_double_link"),
            7,
        ),
        (
            "talos_data/robots/talos_reduced.urdf",
            Some("gripper_left_motor_double_link"),
            10,
        ),
        (
            "tiago_description/robots/tiago_no_hand.urdf",
            Some("wrist_ft_tool_link"),
            8,
        ),
        (
            "pr2_description/urdf/pr2.urdf",
            Some("r_gripper_tool_frame"),
            8,
        ),
        ("solo_description/robots/solo.urdf", Some("FL_FOOT"), 2),
        ("bolt_description/robots/bolt.urdf", Some("FL_FOOT"), 3),
        ("b1_description/urdf/b1.urdf", Some("FR_foot"), 3),
        ("finger_edu_description/robots/finger_edu.urdf", None, 3),
    ];
    for (rel, tip, joints) in files {
        let path = corpus(rel);
        let text = std::fs::read_to_string(&path).unwrap();
        let xacro = |t: &str| t.contains("<xacro:") || t.contains("${") || t.contains("xacro:");
        assert!(xacro(&text), "{rel} does not mention xacro");
        assert!(
            !xacro(&outside_comments(&text).replace("xmlns:xacro", "")),
            "{rel}"
        );
        loads(&path, tip, joints);
    }
}

#[test]
fn real_xacro_is_expanded_and_its_errors_name_the_line() {
    let dir = tempfile::tempdir().unwrap();
    let base = std::fs::read_to_string(corpus("talos_data/robots/talos_left_arm.urdf")).unwrap();
    // A xacro element, and a substitution in an attribute value, outside the comments.
    let n = base
        .lines()
        .position(|l| l.contains("<link name=\"arm_left_1_link\""))
        .unwrap();
    for (name, with) in [
        ("element.urdf", "<xacro:include filename=\"arm.xacro\"/>"),
        ("substitution.urdf", "<link name=\"${prefix}extra\"/>"),
        ("call.urdf", "<link name=\"$(arg prefix)extra\"/>"),
    ] {
        let mut lines: Vec<&str> = base.lines().collect();
        lines.insert(n, with);
        let path = dir.path().join(name);
        std::fs::write(&path, lines.join("\n")).unwrap();
        // Real xacro is recognised by its content and expanded natively; what it lacks here (the
        // included file, the property, the arg) is named with the file and line.
        let msg = refused(&path);
        let missing = match name {
            "element.urdf" => "cannot include 'arm.xacro'",
            "substitution.urdf" => "prefix",
            _ => "prefix",
        };
        assert!(
            msg.contains(&format!("{name}:{}:", n + 1)) && msg.contains(missing),
            "{msg}"
        );
    }
}

#[test]
fn empty_textures_do_not_block_loading() {
    // urdf-rs said "missing field `filename`", without a line, for these.
    for rel in [
        "icub_description/robots/icub.urdf",
        "icub_description/robots/icub_reduced.urdf",
        "romeo_description/urdf/romeo_laas_small.urdf",
    ] {
        let path = corpus(rel);
        assert!(
            std::fs::read_to_string(&path)
                .unwrap()
                .contains("<texture />"),
            "{rel}"
        );
        loads(
            &path,
            Some("l_gripper"),
            if rel.contains("romeo") { 9 } else { 10 },
        );
    }
}

#[test]
fn elements_chainacc_never_uses_are_skipped() {
    // The R-R-R with two <material> in a <visual>, empty <texture/>s, <gazebo> with a sensor and
    // plugins, <transmission>, <ros2_control>, an undeclared <sensor:camera>, and values that are
    // not numbers in a visual origin, a calibration, dynamics and a safety controller.
    let fancy = repo("tests/data/loading/rrr_with_unused_elements.urdf");
    let text = std::fs::read_to_string(&fancy).unwrap();
    for e in [
        "<texture/>",
        "<gazebo",
        "<transmission",
        "<ros2_control",
        "<sensor type=",
        "<plugin",
        "<sensor:camera",
        "<dynamics damping=\"some\"",
    ] {
        assert!(text.contains(e), "the fixture lacks {e}");
    }
    let body = &text[text.find("<robot").unwrap()..];
    let visual = &body[body.find("<visual>").unwrap()..body.find("</visual>").unwrap()];
    assert_eq!(visual.matches("<material").count(), 2);
    let same = |args: &[&str]| {
        let a = output_ok(chainacc().arg(args[0]).arg(&fancy).args(&args[1..])).stdout;
        let b = output_ok(chainacc().arg(args[0]).arg(rrr_urdf()).args(&args[1..])).stdout;
        assert_eq!(
            String::from_utf8(a).unwrap(),
            String::from_utf8(b).unwrap(),
            "{args:?}"
        );
    };
    same(&["info"]);
    same(&["info", "--json"]);
    same(&["fk", "--joints", "0.3,-0.4,1.1", "--json"]);
    // init and analyze run on it.
    let dir = tempfile::tempdir().unwrap();
    let init = output_ok(chainacc().arg("init").arg(&fancy)).stdout;
    std::fs::write(dir.path().join("cfg.yaml"), init).unwrap();
    output_ok(
        chainacc()
            .current_dir(dir.path())
            .args(["analyze", "cfg.yaml", "--out", "out"]),
    );
    assert!(dir.path().join("out/summary.json").is_file());
}

#[test]
fn a_doctype_and_a_byte_order_mark_are_accepted() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(rrr_urdf()).unwrap();
    let text = text.replacen("<robot", "<!DOCTYPE robot>\n<robot", 1);
    let path = dir.path().join("doctype.urdf");
    std::fs::write(&path, format!("\u{feff}{text}")).unwrap();
    loads(&path, None, 3);
}

/// The R-R-R with `from` replaced by `to` (once), written to `dir/name`; the 1-based line of
/// `marker` (the first line holding it) in the new text.
fn edited(dir: &Path, name: &str, from: &str, to: &str, marker: &str) -> (PathBuf, usize) {
    let text = std::fs::read_to_string(rrr_urdf()).unwrap();
    assert!(text.contains(from), "{from}");
    let text = text.replacen(from, to, 1);
    let line = text.lines().position(|l| l.contains(marker)).expect(marker) + 1;
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    (path, line)
}

#[test]
fn errors_in_what_chainacc_uses_name_the_file_the_line_and_the_element() {
    let dir = tempfile::tempdir().unwrap();
    let joint2 = "<joint name=\"joint2\" type=\"revolute\">\n    <parent link=\"link1\"/>";
    let cases = [
        (
            "no_parent.urdf",
            joint2.to_string(),
            "<joint name=\"joint2\" type=\"revolute\">".to_string(),
            "<joint name=\"joint2\"",
            "joint 'joint2' has no <parent>",
        ),
        (
            "two_counts.urdf",
            "<origin xyz=\"0 0 1.0\"".into(),
            "<origin xyz=\"0 1.0\"".into(),
            "<origin xyz=\"0 1.0\"",
            "<origin xyz=\"0 1.0\">: expected 3 numbers, found 2",
        ),
        (
            "two_origins.urdf",
            "<origin xyz=\"0 0 1.0\" rpy=\"0 0 0\"/>".into(),
            "<origin xyz=\"0 0 1.0\" rpy=\"0 0 0\"/>\n    <origin xyz=\"0 0 2\"/>".into(),
            "<origin xyz=\"0 0 2\"/>",
            "joint 'joint2': two <origin> elements",
        ),
        (
            "ball.urdf",
            "<joint name=\"joint2\" type=\"revolute\">".into(),
            "<joint name=\"joint2\" type=\"ball\">".into(),
            "<joint name=\"joint2\"",
            "joint 'joint2': type 'ball' is not a URDF joint type",
        ),
        (
            "mass.urdf",
            "<mass value=\"8\"/>".into(),
            "<mass value=\"heavy\"/>".into(),
            "<mass value=\"heavy\"",
            "<mass value=\"heavy\">: 'heavy' is not a number",
        ),
        (
            "axis_word.urdf",
            "<axis xyz=\"1 0 0\"/>".into(),
            "<axis xyz=\"1 x 0\"/>".into(),
            "<axis xyz=\"1 x 0\"/>",
            "<axis xyz=\"1 x 0\">: 'x' is not a number",
        ),
        (
            "not_closed.urdf",
            "</joint>".into(),
            "</joints>".into(),
            "</joints>",
            "not a valid URDF: the XML is not well-formed",
        ),
    ];
    for (name, from, to, marker, message) in cases {
        let (path, line) = edited(dir.path(), name, &from, &to, marker);
        let msg = refused(&path);
        assert!(
            msg.contains(&format!("{name}:{line}: ")),
            "no line {line}: {msg}"
        );
        assert!(msg.contains(message), "{name}: {msg}");
    }
}
