//! `chainacc map` and `chainacc merge` through the real binary: the cells equal the library's
//! tolerances and `chainacc tolerance --joints`; shards merged equal the whole map byte for byte
//! (CSV, JSON, HTML page and heat map); bad specs and bad merges fail with one line. The page
//! itself is checked in `tests/map_html.rs`.

use crate::common;

use assert_cmd::Command;
use chainacc::tolerance::{self, Allowed, Method, Row};
use chainacc::{jacobian, kinematics::fk, urdf};
use common::cli::{chainacc_within, run_json, run_ok};
use common::fixtures::repo;
use std::path::Path;
use std::time::Duration;

fn chainacc() -> Command {
    chainacc_within(Duration::from_secs(60))
}

fn rrr() -> String {
    repo("robots/rrr.urdf").display().to_string()
}

/// The CSV's rows as fields (header left out).
fn rows(dir: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(dir.join("map.csv")).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let body = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    (header, body)
}

fn num(s: &str) -> f64 {
    s.parse().unwrap_or_else(|_| panic!("not a number: '{s}'"))
}

fn map(out: &Path, args: &[&str]) -> String {
    let mut c = chainacc();
    c.arg("map").arg(rrr()).args(args).arg("--out").arg(out);
    run_ok(&mut c)
}

/// Every cell's allowed errors against `tolerance::joint_tolerances` at the cell's configuration
/// (q in columns 1..=3, allowed in the last 3).
fn check_against_library(dir: &Path, allowed: &Allowed, method: Method, q_at: usize) {
    let chain = urdf::load_chain(repo("robots/rrr.urdf"), &Default::default()).unwrap();
    let (_, body) = rows(dir);
    assert!(!body.is_empty());
    for r in &body {
        if r[r.len() - 6] != "1" {
            continue;
        }
        let q: Vec<f64> = r[q_at..q_at + 3].iter().map(|s| num(s)).collect();
        let t =
            tolerance::joint_tolerances(&chain, &jacobian::tool(&chain, &q), allowed, method, None)
                .unwrap();
        for j in 0..3 {
            let got = &r[r.len() - 3 + j];
            match t.combined[j].value() {
                Some(v) => approx::assert_relative_eq!(num(got), v, max_relative = 1e-12),
                None => assert!(
                    got.is_empty(),
                    "cell {}: joint {j} should be unconstrained",
                    r[0]
                ),
            }
        }
    }
}

/// Runs a command that must fail with one line `chainacc: error: ...` naming `needle` and status
/// `code`.
fn fails(cmd: &mut Command, code: i32, needle: &str) {
    let e = common::cli::fails_with(cmd, code);
    assert!(e.contains(needle), "'{needle}' missing from {e}");
}

#[test]
fn a_joint_grid_equals_the_library_cell_by_cell() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("m");
    map(
        &out,
        &[
            "--deg",
            "--grid",
            "joint2=-80:80:9,joint3=-170:170:7",
            "--joints",
            "15,0,0",
            "--allowed",
            "7.5mm,7.5mm,12.5mm",
        ],
    );
    let allowed = Allowed::new(0.0075, 0.0075, 0.0125).unwrap();
    check_against_library(&out, &allowed, Method::EqualErrors, 1);
    let (header, body) = rows(&out);
    assert_eq!(header[1], "joint1 [rad]");
    assert_eq!(body.len(), 63);
    // The first axis varies fastest.
    approx::assert_relative_eq!(num(&body[1][2]), (-60f64).to_radians(), epsilon = 1e-15);
    let mut files: Vec<String> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    files.sort();
    assert_eq!(
        files,
        ["map.csv", "map.html", "map.json", "map.png", "map.svg"],
        "the files of a whole two-dimensional map"
    );
    // One cell against `chainacc tolerance --joints` itself.
    let r = &body[10];
    let joints = format!("{},{},{}", r[1], r[2], r[3]);
    let j = run_json(chainacc().args([
        "tolerance",
        &rrr(),
        "--joints",
        &joints,
        "--allowed",
        "0.0075,0.0075,0.0125",
        "--json",
    ]));
    for k in 0..3 {
        let v = j["solutions"][0]["all_axes"][k].as_f64().unwrap();
        approx::assert_relative_eq!(num(&r[r.len() - 3 + k]), v, max_relative = 1e-12);
    }
}

#[test]
fn orientation_rows_and_equal_effects_equal_the_library() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("m");
    map(
        &out,
        &[
            "--sample",
            "200",
            "--seed",
            "7",
            "--allowed",
            "0.0075,0.0075,0.0125",
            "--allowed-rot",
            "0.01,0.01,0.02",
            "--method",
            "equal-effects",
        ],
    );
    let allowed = Allowed::from_rows([
        (Row::X, 0.0075),
        (Row::Y, 0.0075),
        (Row::Z, 0.0125),
        (Row::Rx, 0.01),
        (Row::Ry, 0.01),
        (Row::Rz, 0.02),
    ])
    .unwrap();
    check_against_library(&out, &allowed, Method::EqualEffects, 1);
}

#[test]
fn a_cartesian_plane_reaches_its_targets_and_equals_the_library() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("m");
    let text = map(
        &out,
        &[
            "--box",
            "x=-0.5:0.5:21,y=1.0:1.5:11,z=1.5",
            "--joints",
            "15,37,-79",
            "--deg",
            "--allowed",
            "0.0075,0.0075,0.0125",
        ],
    );
    assert!(text.contains("231 cells"), "{text}");
    let chain = urdf::load_chain(repo("robots/rrr.urdf"), &Default::default()).unwrap();
    let (_, body) = rows(&out);
    assert_eq!(body.len(), 231);
    for r in &body {
        assert_eq!(r[r.len() - 6], "1", "cell {} unreachable", r[0]);
        let q: Vec<f64> = r[4..7].iter().map(|s| num(s)).collect();
        let p = fk::tool_point(&chain, &q);
        for a in 0..3 {
            assert!(
                (p[a] - num(&r[1 + a])).abs() < 1e-11,
                "cell {}: target missed",
                r[0]
            );
        }
    }
    let allowed = Allowed::new(0.0075, 0.0075, 0.0125).unwrap();
    check_against_library(&out, &allowed, Method::EqualErrors, 4);
}

fn same_files(a: &Path, b: &Path) {
    for f in ["map.csv", "map.json", "map.html", "map.png", "map.svg"] {
        let (x, y) = (std::fs::read(a.join(f)), std::fs::read(b.join(f)));
        match (x, y) {
            (Ok(x), Ok(y)) => assert!(x == y, "{f} differs"),
            (Err(_), Err(_)) => {}
            _ => panic!("{f} exists in one folder only"),
        }
    }
}

fn sharded_equals_whole(args: &[&str], n: usize) {
    let d = tempfile::tempdir().unwrap();
    let whole = d.path().join("whole");
    map(&whole, args);
    let mut parts = Vec::new();
    // Computed out of order: the shards do not depend on each other.
    for k in (1..=n).rev() {
        let p = d.path().join(format!("part{k}"));
        let mut a = args.to_vec();
        let s = format!("{k}/{n}");
        a.extend(["--shard", &s]);
        map(&p, &a);
        parts.push(p);
    }
    let merged = d.path().join("merged");
    run_ok(
        chainacc()
            .arg("merge")
            .args(&parts)
            .arg("--out")
            .arg(&merged),
    );
    same_files(&whole, &merged);
}

#[test]
fn shards_merged_equal_the_whole_map_byte_for_byte() {
    sharded_equals_whole(
        &[
            "--grid",
            "joint2=-1.4:1.4:13,joint3=-3:3:11",
            "--allowed",
            "0.0075,0.0075,0.0125",
        ],
        4,
    );
    sharded_equals_whole(
        &[
            "--box",
            "x=-0.5:0.5:17,y=1.0:1.5:9",
            "--joints",
            "0.26,0.64,-1.37",
            "--allowed",
            "0.0075,0.0075,0.0125",
        ],
        3,
    );
    sharded_equals_whole(&["--sample", "101", "--allowed", "0.0075,0.0075,0.0125"], 5);
}

#[test]
fn bad_specs_fail_with_one_line() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("m");
    let a = ["--allowed", "0.0075,0.0075,0.0125"];
    let run = |spec: &[&str], code: i32, needle: &str| {
        let mut c = chainacc();
        c.arg("map")
            .arg(rrr())
            .args(spec)
            .args(a)
            .arg("--out")
            .arg(&out);
        fails(&mut c, code, needle);
    };
    run(&["--grid", "joint9=0:1:3"], 1, "unknown axis 'joint9'");
    run(&["--grid", "joint1=1:0:3"], 1, "above HI");
    run(&["--grid", "joint1=0:1:0"], 1, "not a positive integer");
    run(&["--grid", "joint1=0:1"], 1, "NAME=LO:HI:N");
    run(&["--grid", "joint1=0:1:3,joint1=0:1:3"], 1, "twice");
    run(&["--grid", "joint1=0mm:1mm:3"], 1, "joint1");
    run(&["--box", "w=0:1:3"], 1, "unknown axis 'w'");
    run(&["--grid", "joint1=0:1:3", "--shard", "4/3"], 1, "--shard");
    run(
        &["--grid", "joint1=0:1:3", "--sample", "3"],
        2,
        "cannot be used with",
    );
    run(&[], 2, "required");
    assert!(!out.exists(), "a failed map left its folder");
}

#[test]
fn bad_merges_fail_with_one_line() {
    let d = tempfile::tempdir().unwrap();
    let args = [
        "--grid",
        "joint2=-1:1:5,joint3=-2:2:4",
        "--allowed",
        "0.0075,0.0075,0.0125",
    ];
    let part = |name: &str, shard: &str, extra: &[&str]| {
        let p = d.path().join(name);
        let mut a = args.to_vec();
        a.extend(["--shard", shard]);
        a.extend(extra);
        map(&p, &a);
        p
    };
    let (p1, p2, p3) = (
        part("p1", "1/3", &[]),
        part("p2", "2/3", &[]),
        part("p3", "3/3", &[]),
    );
    let other = part("o3", "3/3", &["--method", "equal-effects"]);
    let out = d.path().join("merged");
    let merge = |parts: &[&Path], needle: &str| {
        let mut c = chainacc();
        c.arg("merge").args(parts).arg("--out").arg(&out);
        fails(&mut c, 1, needle);
    };
    merge(&[&p1, &p2], "missing");
    merge(&[&p1, &p2, &p2, &p3], "overlaps");
    merge(&[&p1, &p2, &other], "different maps");
    merge(&[&p1, &d.path().join("nothing")], "map.json");
    assert!(!out.join("map.csv").exists() && !out.join("map.html").exists());
    run_ok(
        chainacc()
            .arg("merge")
            .args([&p3, &p1, &p2])
            .arg("--out")
            .arg(&out),
    );
}

#[test]
fn no_progress_bar_when_stderr_is_not_a_terminal() {
    let d = tempfile::tempdir().unwrap();
    let mut c = chainacc();
    c.arg("map")
        .arg(rrr())
        .args([
            "--grid",
            "joint2=-1:1:5",
            "--allowed",
            "0.0075,0.0075,0.0125",
        ])
        .arg("--out")
        .arg(d.path().join("m"));
    let out = c.output().unwrap();
    assert!(out.status.success());
    assert!(
        out.stderr.is_empty(),
        "stderr: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}
