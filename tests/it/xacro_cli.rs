//! Xacro descriptions through the real binary, as a user without ROS has them: the description
//! package copied alone into an empty folder, `ROS_PACKAGE_PATH` and `AMENT_PREFIX_PATH` unset.
//! `info` on all nine UR types gives what it gives on the reference expansion; `init` then
//! `analyze` works on every UR type and on the Franka FR3, FP3 and FER with and without hand;
//! `chainacc xacro` prints the reference expansion; errors are one line naming the xacro file, its
//! line and the undefined arg. Also `--version`, `completions` and `man`.

use assert_cmd::Command;
use std::path::Path;

use crate::common;
use common::cli::{chainacc, run, run_ok};
use common::xacro::{FRANKA_ARMS, UR_TYPES, data_dir, without_banner};

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let p = e.unwrap().path();
        let target = to.join(p.file_name().unwrap());
        if p.is_dir() {
            copy_dir(&p, &target);
        } else {
            std::fs::copy(&p, &target).unwrap();
        }
    }
}

/// An empty folder holding only the description package `package` (a copy of the test data).
fn user_folder(package: &str) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    copy_dir(&data_dir().join(package), &dir.path().join(package));
    dir
}

/// The binary in `dir`, without ROS in its environment.
fn in_folder(dir: &Path) -> Command {
    let mut c = chainacc();
    c.current_dir(dir)
        .env_remove("ROS_PACKAGE_PATH")
        .env_remove("AMENT_PREFIX_PATH");
    c
}

const UR_XACRO: &str = "ur_description/urdf/ur.urdf.xacro";

#[test]
fn info_on_every_ur_type_matches_the_reference_expansion() {
    let dir = user_folder("ur_description");
    for ur_type in UR_TYPES {
        let arg = format!("ur_type:={ur_type}");
        let got = run_ok(
            in_folder(dir.path())
                .args(["info", UR_XACRO, &arg, "name:=ur"])
                .args(["--tip", "tool0", "--json"]),
        );
        let reference = data_dir().join(format!("expected/{ur_type}.urdf"));
        let want = run_ok(
            chainacc()
                .arg("info")
                .arg(&reference)
                .args(["--tip", "tool0", "--json"]),
        );
        assert_eq!(got, want, "{ur_type}");
        let text = run_ok(
            in_folder(dir.path()).args(["info", UR_XACRO, &arg, "name:=ur", "--tip", "tool0"]),
        );
        assert!(
            text.starts_with("robot 'ur', chain world -> tool0: 6 joints, R-R-R-R-R-R\n"),
            "{ur_type}: {text}"
        );
    }
}

/// `chainacc init FILE ARGS... > NAME.yaml`, then `chainacc analyze NAME.yaml`; returns the config.
fn init_and_analyze(dir: &Path, name: &str, init_args: &[&str]) -> String {
    let config = run_ok(in_folder(dir).arg("init").args(init_args));
    std::fs::write(dir.join(format!("{name}.yaml")), &config).unwrap();
    let summary = run_ok(
        in_folder(dir)
            .args(["analyze", &format!("{name}.yaml"), "--out"])
            .arg(format!("out-{name}")),
    );
    assert!(
        summary.contains(&format!("files into out-{name}: report.html")),
        "{name}: {summary}"
    );
    assert!(dir.join(format!("out-{name}/summary.json")).is_file());
    config
}

#[test]
fn init_then_analyze_on_every_ur_type() {
    let dir = user_folder("ur_description");
    for ur_type in UR_TYPES {
        let arg = format!("ur_type:={ur_type}");
        let config = init_and_analyze(dir.path(), ur_type, &[UR_XACRO, &arg, "name:=ur"]);
        assert!(
            config.contains(&format!("  urdf: {UR_XACRO}"))
                && config.contains("  xacro_args:")
                && config.contains(&format!("    ur_type: {ur_type}\n    name: ur\n"))
                && config.contains("  tip: tool0"),
            "{ur_type}:\n{config}"
        );
    }
}

#[test]
fn init_then_analyze_on_the_franka_arms() {
    let dir = user_folder("franka_description");
    for arm in FRANKA_ARMS {
        let file = format!("franka_description/robots/{arm}/{arm}.urdf.xacro");
        let tcp = format!("{arm}_hand_tcp");
        let config = init_and_analyze(
            dir.path(),
            &format!("{arm}_hand"),
            &[&file, "hand:=true", "--tip", &tcp],
        );
        assert!(config.contains("    hand: \"true\"\n"), "{config}");
        let config = init_and_analyze(
            dir.path(),
            &format!("{arm}_nohand"),
            &[&file, "hand:=false"],
        );
        assert!(config.contains(&format!("  tip: {arm}_link8 ")), "{config}");
        let info = run_ok(in_folder(dir.path()).args(["info", &file, "--tip", &tcp]));
        assert!(
            info.contains(&format!("chain base -> {tcp}: 7 joints")),
            "{info}"
        );
    }
}

#[test]
fn config_package_paths_are_relative_to_the_config() {
    // The package elsewhere, named in the config: found without --package-path and without ROS.
    let dir = user_folder("ur_description");
    let configs = dir.path().join("configs");
    std::fs::create_dir(&configs).unwrap();
    let config = run_ok(in_folder(dir.path()).args([
        "init",
        UR_XACRO,
        "ur_type:=ur5e",
        "name:=ur",
        "--package-path",
        "ur_description=ur_description",
    ]));
    assert!(
        config.contains("  package_paths:\n    ur_description: ur_description\n"),
        "{config}"
    );
    let moved = config
        .replace(
            &format!("urdf: {UR_XACRO}"),
            &format!("urdf: ../{UR_XACRO}"),
        )
        .replace(
            "ur_description: ur_description",
            "ur_description: ../ur_description",
        );
    std::fs::write(configs.join("ur5e.yaml"), moved).unwrap();
    run_ok(in_folder(&configs).args(["analyze", "ur5e.yaml", "--out", "out"]));
    // A package folder that does not exist is named with its key.
    let broken = config.replace("ur_description: ur_description", "ur_description: nowhere");
    std::fs::write(dir.path().join("broken.yaml"), broken).unwrap();
    let (ok, _, stderr) = run(in_folder(dir.path()).args(["analyze", "broken.yaml"]));
    assert!(
        !ok && stderr.contains("robot.package_paths.ur_description: 'nowhere' is not a folder"),
        "{stderr}"
    );
}

#[test]
fn xacro_prints_the_reference_expansion() {
    let dir = user_folder("franka_description");
    for (file, args, reference) in [
        (
            "franka_description/robots/fp3/fp3.urdf.xacro",
            &["hand:=false"][..],
            "fp3_nohand",
        ),
        (
            "franka_description/robots/multi_arm/multi_arm.urdf.xacro",
            &[][..],
            "extra_multi_arm",
        ),
    ] {
        let got = run_ok(in_folder(dir.path()).arg("xacro").arg(file).args(args));
        let want =
            std::fs::read_to_string(data_dir().join(format!("expected/{reference}.urdf"))).unwrap();
        assert_eq!(
            got.trim_end(),
            without_banner(&want).trim_end(),
            "{reference}"
        );
    }
    // --package-path names a package that is not above the file.
    let ur = data_dir().join("ur_description");
    let got = run_ok(
        in_folder(dir.path())
            .arg("xacro")
            .arg(ur.join("urdf/ur.urdf.xacro"))
            .args(["ur_type:=ur3", "name:=ur", "--package-path"])
            .arg(format!("ur_description={}", ur.display())),
    );
    let want = std::fs::read_to_string(data_dir().join("expected/ur3.urdf")).unwrap();
    assert_eq!(got.trim_end(), without_banner(&want).trim_end());
}

#[test]
fn include_patterns_in_the_current_folder() {
    let dir = tempfile::tempdir().unwrap();
    let head = "<robot name=\"r\" xmlns:xacro=\"http://www.ros.org/wiki/xacro\">";
    for (name, value) in [("inc_a.xacro", "1"), ("inc_b.xacro", "2")] {
        let body = format!(
            "<robot xmlns:xacro=\"http://www.ros.org/wiki/xacro\"><link name=\"l{value}\"/></robot>"
        );
        std::fs::write(dir.path().join(name), body).unwrap();
    }
    std::fs::write(
        dir.path().join("top.urdf.xacro"),
        format!("{head}<xacro:include filename=\"inc_*.xacro\"/></robot>"),
    )
    .unwrap();
    let got = run_ok(in_folder(dir.path()).args(["xacro", "top.urdf.xacro"]));
    assert!(
        got.contains("<link name=\"l1\"/>\n  <link name=\"l2\"/>"),
        "{got}"
    );
}

#[test]
fn ros_package_path_finds_packages() {
    // The UR xacro file copied out of its package: $(find ur_description) through the environment.
    let dir = user_folder("ur_description");
    let outside = dir.path().join("robot.urdf.xacro");
    std::fs::copy(dir.path().join(UR_XACRO), &outside).unwrap();
    let args = [
        "info",
        "robot.urdf.xacro",
        "ur_type:=ur10",
        "name:=ur",
        "--tip",
        "tool0",
    ];
    let (ok, _, stderr) = run(in_folder(dir.path()).args(args));
    assert!(
        !ok && stderr.contains("$(find ur_description): package not found"),
        "{stderr}"
    );
    let text = run_ok(
        in_folder(dir.path())
            .args(args)
            .env("ROS_PACKAGE_PATH", dir.path()),
    );
    assert!(text.contains("chain world -> tool0: 6 joints"));
    let prefix = tempfile::tempdir().unwrap();
    copy_dir(
        &dir.path().join("ur_description"),
        &prefix.path().join("share/ur_description"),
    );
    let text = run_ok(
        in_folder(dir.path())
            .args(args)
            .env("AMENT_PREFIX_PATH", prefix.path()),
    );
    assert!(text.contains("chain world -> tool0: 6 joints"));
}

/// A failed run: exit status 1, nothing on stdout, one line on stderr; returns it.
fn one_line_error(cmd: &mut Command) -> String {
    let out = cmd.output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(out.stdout.is_empty());
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(stderr.starts_with("chainacc: error: "), "{stderr}");
    stderr
}

#[test]
fn errors_name_the_xacro_file_line_and_arg() {
    let dir = user_folder("ur_description");
    for cmd in ["info", "init", "xacro"] {
        let msg = one_line_error(in_folder(dir.path()).args([cmd, UR_XACRO, "ur_type:=ur5e"]));
        assert!(
            msg.contains(&format!(
                "{UR_XACRO}:2: undefined arg 'name' in '$(arg name)'; give name:=VALUE"
            )),
            "{msg}"
        );
    }
    let msg =
        one_line_error(in_folder(dir.path()).args(["info", UR_XACRO, "ur_type:=ur7", "name:=ur"]));
    assert!(
        msg.contains("ur_description/urdf/inc/ur_common.xacro:51: cannot read '")
            && msg.contains("ur_description/config/ur7/visual_parameters.yaml'"),
        "{msg}"
    );
    // An undefined property inside a macro of an included file.
    std::fs::write(
        dir.path().join("inc.xacro"),
        "<robot xmlns:xacro=\"http://www.ros.org/wiki/xacro\">\n<xacro:macro name=\"arm\">\n  <link name=\"${prefix}a\"/>\n</xacro:macro>\n</robot>\n",
    )
    .unwrap();
    std::fs::write(
        dir.path().join("top.urdf.xacro"),
        "<robot name=\"r\" xmlns:xacro=\"http://www.ros.org/wiki/xacro\">\n<xacro:include filename=\"inc.xacro\"/>\n<xacro:arm/>\n<xacro:amr/>\n</robot>\n",
    )
    .unwrap();
    let msg = one_line_error(in_folder(dir.path()).args(["fk", "top.urdf.xacro", "--joints", "0"]));
    assert!(
        msg.ends_with("inc.xacro:3: undefined property 'prefix' in '${prefix}' [in macro 'arm' called at top.urdf.xacro:3]\n"),
        "{msg}"
    );
    // A misspelt arg: a note in the error it leads to, a warning when the expansion succeeds.
    let msg =
        one_line_error(in_folder(dir.path()).args(["info", UR_XACRO, "ur_typ:=ur5e", "name:=ur"]));
    assert!(
        msg.contains("config/ur5x/") && msg.trim_end().ends_with("(note: arg 'ur_typ' is given but the document neither declares nor reads it; did you mean 'ur_type'?)"),
        "{msg}"
    );
    let (ok, _, stderr) = run(in_folder(dir.path()).args([
        "info",
        UR_XACRO,
        "ur_type:=ur5e",
        "name:=ur",
        "tf_prefx:=a_",
        "--tip",
        "tool0",
    ]));
    assert!(ok, "{stderr}");
    assert_eq!(
        stderr,
        "chainacc: ur.urdf.xacro: warning: arg 'tf_prefx' is given but the document neither declares nor reads it; did you mean 'tf_prefix'?\n"
    );
    // xacro args with a plain URDF; a malformed arg is a usage error (exit status 2).
    let rrr = common::fixtures::rrr_urdf();
    let msg = one_line_error(chainacc().arg("info").arg(&rrr).arg("x:=1"));
    assert!(
        msg.contains("rrr.urdf: xacro arg x:=... given, but this is plain URDF"),
        "{msg}"
    );
    let out = chainacc()
        .arg("info")
        .arg(&rrr)
        .arg("x=1")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("write NAME:=VALUE"));
}

#[test]
fn version_completions_and_man_page() {
    let version = run_ok(chainacc().arg("--version"));
    assert_eq!(
        version.trim(),
        format!("chainacc {}", env!("CARGO_PKG_VERSION"))
    );
    for shell in ["bash", "zsh", "fish"] {
        let script = run_ok(chainacc().args(["completions", shell]));
        for sub in [
            "info",
            "fk",
            "ik",
            "tolerance",
            "init",
            "analyze",
            "xacro",
            "completions",
            "man",
        ] {
            assert!(script.contains(sub), "{shell}: no '{sub}'");
        }
        assert!(script.contains("package-path"), "{shell}");
    }
    let man = run_ok(chainacc().arg("man"));
    assert!(man.contains(".TH chainacc 1"), "{man}");
    assert!(man.contains(".TH chainacc 1") && man.contains("xacro"));
}
