//! Golden outputs: the bundled analysis, the example configs and the README's commands, run
//! through the real binary and compared byte for byte with files recorded by an earlier build
//! (`tests/data/golden/`). A refactoring must leave every one of them unchanged; a change that
//! means to change a printed number re-records them and says why in its commit.
//!
//! JSON may gain keys (new results), but every recorded key keeps its value exactly.
//!
//! Re-record with `CHAINACC_GOLDEN_RECORD=1 cargo test --release --test golden`.

use std::path::{Path, PathBuf};

use crate::common;
use common::cli::{chainacc, output_ok};
use common::fixtures::{BUNDLED_OUTPUTS, repo, root};

fn golden_dir() -> PathBuf {
    repo("tests/data/golden")
}

fn recording() -> bool {
    std::env::var_os("CHAINACC_GOLDEN_RECORD").is_some()
}

/// Where the golden JSON value `g` is not contained in `a`: every key of a golden object must be
/// in the new one with a contained value, arrays must have the same length and contained
/// elements, and every other value must be equal (numbers exactly). New keys may be added.
fn not_contained(g: &serde_json::Value, a: &serde_json::Value, at: &str) -> Option<String> {
    use serde_json::Value;
    match (g, a) {
        (Value::Object(g), Value::Object(a)) => g.iter().find_map(|(k, gv)| match a.get(k) {
            Some(av) => not_contained(gv, av, &format!("{at}.{k}")),
            None => Some(format!("{at}.{k} is missing")),
        }),
        (Value::Array(g), Value::Array(a)) if g.len() == a.len() => g
            .iter()
            .zip(a)
            .enumerate()
            .find_map(|(i, (gv, av))| not_contained(gv, av, &format!("{at}[{i}]"))),
        _ if g == a => None,
        _ => Some(format!("{at}: golden {g}, now {a}")),
    }
}

/// Compares `actual` with the golden file `name` (or writes it when recording). JSON files (and
/// JSON printed by a command) may gain keys; everything else must be byte for byte the same.
fn check(name: &str, actual: &[u8]) {
    if !recording() && (name.ends_with(".json") || name.ends_with("_json.out")) {
        let path = golden_dir().join(name);
        let golden: serde_json::Value =
            serde_json::from_slice(&std::fs::read(&path).unwrap()).unwrap();
        let now: serde_json::Value = serde_json::from_slice(actual)
            .unwrap_or_else(|e| panic!("{name} is not JSON any more: {e}"));
        if let Some(d) = not_contained(&golden, &now, "") {
            panic!("{name}: {d}");
        }
        return;
    }
    let path = golden_dir().join(name);
    if recording() {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, actual).unwrap();
        return;
    }
    let expected = std::fs::read(&path).unwrap_or_else(|e| {
        panic!(
            "{}: {e} (record with CHAINACC_GOLDEN_RECORD=1)",
            path.display()
        )
    });
    if expected != actual {
        let (e, a) = (
            String::from_utf8_lossy(&expected),
            String::from_utf8_lossy(actual),
        );
        let line = e
            .lines()
            .zip(a.lines())
            .position(|(x, y)| x != y)
            .unwrap_or_else(|| e.lines().count().min(a.lines().count()));
        panic!(
            "{name} differs from the golden file at line {}:\n  golden: {:?}\n  now:    {:?}",
            line + 1,
            e.lines().nth(line).unwrap_or("<end>"),
            a.lines().nth(line).unwrap_or("<end>")
        );
    }
}

/// Runs a command from the repository root and checks its stdout, stderr and exit code.
fn command(name: &str, args: &[&str]) {
    let out = chainacc().current_dir(root()).args(args).output().unwrap();
    check(&format!("{name}.out"), &out.stdout);
    check(&format!("{name}.err"), &out.stderr);
    let rc = format!("{}\n", out.status.code().unwrap_or(-1));
    check(&format!("{name}.rc"), rc.as_bytes());
}

#[test]
fn bundled_analysis_text_json_and_csv() {
    let dir = tempfile::tempdir().unwrap();
    let out = chainacc()
        .current_dir(dir.path())
        .args(["analyze", "--verbose"])
        .output()
        .unwrap();
    assert!(out.status.success());
    check("analyze_bundled.out", &out.stdout);
    let files = dir.path().join("chainacc-out");
    for f in BUNDLED_OUTPUTS {
        check(
            &format!("analyze_bundled_files/{f}"),
            &std::fs::read(files.join(f)).unwrap(),
        );
    }
    // `--json` prints the same summary.json.
    let json = chainacc()
        .current_dir(dir.path())
        .args(["analyze", "--json", "--out", "second"])
        .output()
        .unwrap();
    assert!(json.status.success());
    if !recording() {
        let file = std::fs::read(files.join("summary.json")).unwrap();
        assert!(
            json.stdout.strip_suffix(b"\n") == Some(file.as_slice()),
            "analyze --json differs from summary.json"
        );
    }
}

fn example_config(name: &str) {
    let dir = tempfile::tempdir().unwrap();
    let o = dir.path().join("o");
    let out = output_ok(
        chainacc()
            .current_dir(root())
            .args(["analyze", "--verbose"])
            .arg(format!("configs/{name}.yaml"))
            .arg("--out")
            .arg(&o),
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let text = text.replace(&o.display().to_string(), "OUT");
    check(&format!("analyze_{name}.out"), text.as_bytes());
    check(
        &format!("analyze_{name}_summary.json"),
        &std::fs::read(Path::new(&o).join("summary.json")).unwrap(),
    );
}

#[test]
fn example_config_puma560() {
    example_config("puma560");
}

#[test]
fn example_config_ur5() {
    example_config("ur5");
}

#[test]
fn example_config_panda() {
    example_config("panda");
}

/// The README's single commands, on the UR5 (`my_robot.urdf` there), and the R-R-R ones.
#[test]
fn readme_commands() {
    let r = "robots/ur5.urdf";
    let cases: &[(&str, &[&str])] = &[
        ("readme_info", &["info", r, "--tip", "tool0"]),
        ("readme_info_json", &["info", r, "--tip", "tool0", "--json"]),
        (
            "readme_fk",
            &[
                "fk",
                r,
                "--tip",
                "tool0",
                "--joints",
                "0,-90,90,0,0,0",
                "--deg",
            ],
        ),
        (
            "readme_fk_json",
            &[
                "fk",
                r,
                "--tip",
                "tool0",
                "--joints",
                "0,-90,90,0,0,0",
                "--deg",
                "--json",
            ],
        ),
        (
            "readme_ik_all",
            &[
                "ik",
                r,
                "--tip",
                "tool0",
                "--target",
                "0.4,0.1,0.3",
                "--all",
                "--deg",
            ],
        ),
        (
            "readme_ik_pose",
            &[
                "ik",
                r,
                "--tip",
                "tool0",
                "--target",
                "0.4,0.1,0.3",
                "--rpy",
                "180,0,0",
                "--deg",
            ],
        ),
        (
            "readme_ik_pose_json",
            &[
                "ik",
                r,
                "--tip",
                "tool0",
                "--target",
                "0.4,0.1,0.3",
                "--rpy",
                "180,0,0",
                "--deg",
                "--json",
            ],
        ),
        (
            "readme_tol_all",
            &[
                "tolerance",
                r,
                "--tip",
                "tool0",
                "--target",
                "0.4,0.1,0.3",
                "--allowed",
                "0.5mm,0.5mm,0.5mm",
                "--all",
                "--deg",
            ],
        ),
        (
            "readme_tol_json",
            &[
                "tolerance",
                r,
                "--tip",
                "tool0",
                "--joints",
                "0,-90,90,0,0,0",
                "--deg",
                "--allowed",
                "0.5mm,0.5mm,1mm",
                "--json",
            ],
        ),
        (
            "readme_tol_singular",
            &[
                "tolerance",
                "robots/rrr.urdf",
                "--joints",
                "0.3,0.5,-0.5880026035475676",
                "--allowed",
                "7.5mm,7.5mm,12.5mm",
            ],
        ),
        (
            "rrr_tol_p0_certify",
            &[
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
            ],
        ),
        (
            "rrr_tol_p0_certify_json",
            &[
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
                "--json",
            ],
        ),
        (
            "rrr_tol_effects",
            &[
                "tolerance",
                "robots/rrr.urdf",
                "--target",
                "-0.25,1.5,1.5",
                "--all",
                "--deg",
                "--allowed",
                "7.5mm,7.5mm,12.5mm",
                "--method",
                "equal-effects",
            ],
        ),
        ("rrr_info", &["info", "robots/rrr.urdf"]),
        ("puma_info_json", &["info", "robots/puma560.urdf", "--json"]),
        ("init_ur5", &["init", "robots/ur5.urdf"]),
        ("init_panda", &["init", "robots/panda.urdf"]),
        (
            "init_rrr",
            &["init", "robots/rrr.urdf", "--tool", "0.15,0.6,0.4"],
        ),
    ];
    for (name, args) in cases {
        command(name, args);
    }
}
