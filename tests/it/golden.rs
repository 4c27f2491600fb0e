//! Golden outputs: the bundled analysis, the example configs and the README's commands, run
//! through the real binary and compared with files recorded by an earlier build
//! (`tests/data/golden/`). A refactoring must leave every one of them unchanged; a change that
//! means to change a printed number re-records them and says why in its commit.
//!
//! How they are compared ([`same_number`], [`text_difference`], [`not_contained`]): every number
//! (in text, CSV and JSON alike) to a relative [`REL_TOL`] = 1e-12, with an absolute floor of
//! [`ABS_FLOOR`] = 1e-12 for values near zero (rounding noise of quantities that cancel, such
//! as a residual or a difference of two torques); everything else exactly, character for
//! character, except that a run of spaces matches a run of any length (a table's columns are
//! as wide as their widest number, and a value at rounding noise, `-2.2204e-16` for `0.0000`,
//! is printed wider). So the numerics may improve in the last bits (a faster recursion, another
//! order of summation) without re-recording, while any real change of a printed number fails
//! ([`the_comparison_fails_on_a_relative_change_of_1e_10`] keeps that true).
//!
//! JSON may gain keys (new results), but every recorded key keeps its value.
//!
//! Re-record with `CHAINACC_GOLDEN_RECORD=1 cargo test --release --test it -- golden::`.

use std::path::{Path, PathBuf};

use crate::common;
use common::cli::{chainacc, output_ok};
use common::fixtures::{BUNDLED_OUTPUTS, repo, root};

/// The relative tolerance of every recorded number.
const REL_TOL: f64 = 1e-12;
/// The absolute floor below which two numbers are equal whatever their ratio: values this close
/// to zero are rounding noise (in whatever unit they are printed).
const ABS_FLOOR: f64 = 1e-12;

fn golden_dir() -> PathBuf {
    repo("tests/data/golden")
}

fn recording() -> bool {
    std::env::var_os("CHAINACC_GOLDEN_RECORD").is_some()
}

/// Whether the recorded number `g` and the new `a` agree: `|g - a| <= max(REL_TOL max(|g|,
/// |a|), ABS_FLOOR)`; equal values (infinities included) agree, a NaN agrees only with a NaN.
fn same_number(g: f64, a: f64) -> bool {
    if g == a || (g.is_nan() && a.is_nan()) {
        return true;
    }
    (g - a).abs() <= (REL_TOL * g.abs().max(a.abs())).max(ABS_FLOOR)
}

/// A piece of text: a number (its characters and value) or the text between numbers.
#[derive(Debug, PartialEq)]
enum Piece<'a> {
    Number(&'a str, f64),
    Text(&'a str),
}

/// The length of the number at the start of `s` (`[-+]?(digits[.digits]|.digits)([eE][-+]?digits)?`),
/// 0 when there is none.
fn number_len(s: &[u8]) -> usize {
    let digits = |i: usize| s[i..].iter().take_while(|c| c.is_ascii_digit()).count();
    let mut i = usize::from(matches!(s.first(), Some(b'-' | b'+')));
    let int = digits(i);
    i += int;
    let mut frac = 0;
    if s.get(i) == Some(&b'.') {
        frac = digits(i + 1);
        if int > 0 || frac > 0 {
            i += 1 + frac;
        }
    }
    if int == 0 && frac == 0 {
        return 0;
    }
    if matches!(s.get(i), Some(b'e' | b'E')) {
        let sign = usize::from(matches!(s.get(i + 1), Some(b'-' | b'+')));
        let exp = digits(i + 1 + sign);
        if exp > 0 {
            i += 1 + sign + exp;
        }
    }
    i
}

/// `s` cut into numbers and the text between them. A number starts where a digit, a sign or a
/// point begins one and the character before is not a letter, a digit, `_` or `.` (so the `2` of
/// `link2` and the `5` of `UR5` stay text).
fn pieces(s: &str) -> Vec<Piece<'_>> {
    let b = s.as_bytes();
    let (mut out, mut text, mut i) = (Vec::new(), 0, 0);
    while i < b.len() {
        let word = i > 0 && (b[i - 1].is_ascii_alphanumeric() || matches!(b[i - 1], b'_' | b'.'));
        let n = if word { 0 } else { number_len(&b[i..]) };
        match s[i..i + n].parse::<f64>() {
            Ok(v) if n > 0 => {
                if text < i {
                    out.push(Piece::Text(&s[text..i]));
                }
                out.push(Piece::Number(&s[i..i + n], v));
                i += n;
                text = i;
            }
            _ => i += 1,
        }
    }
    if text < b.len() {
        out.push(Piece::Text(&s[text..]));
    }
    out
}

/// Whether two pieces of text between numbers agree: the same characters, a run of spaces
/// matching a run of any length (but not none).
fn same_text(g: &str, a: &str) -> bool {
    let squeeze = |s: &str| {
        let mut out = String::with_capacity(s.len());
        for c in s.chars() {
            if !(c == ' ' && out.ends_with(' ')) {
                out.push(c);
            }
        }
        out
    };
    g == a || squeeze(g) == squeeze(a)
}

/// Where the new text `a` differs from the recorded `g`: the first line whose text differs
/// ([`same_text`]), or one of whose numbers is not [`same_number`]; `None` when they agree.
fn text_difference(g: &str, a: &str) -> Option<String> {
    let (gl, al): (Vec<&str>, Vec<&str>) = (g.split('\n').collect(), a.split('\n').collect());
    for (k, (x, y)) in gl.iter().zip(&al).enumerate() {
        let (px, py) = (pieces(x), pieces(y));
        let agree = px.len() == py.len()
            && px.iter().zip(&py).all(|(p, q)| match (p, q) {
                (Piece::Number(_, u), Piece::Number(_, v)) => same_number(*u, *v),
                (Piece::Text(u), Piece::Text(v)) => same_text(u, v),
                _ => false,
            });
        if !agree {
            return Some(format!("line {}:\n  golden: {x:?}\n  now:    {y:?}", k + 1));
        }
    }
    (gl.len() != al.len())
        .then(|| format!("{} lines in the golden file, {} now", gl.len(), al.len()))
}

/// Where the golden JSON value `g` is not contained in `a`: every key of a golden object must be
/// in the new one with a contained value, arrays must have the same length and contained
/// elements, numbers must be [`same_number`] and every other value equal. New keys may be added.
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
        (Value::Number(x), Value::Number(y))
            if x.as_f64()
                .zip(y.as_f64())
                .is_some_and(|(u, v)| same_number(u, v)) =>
        {
            None
        }
        _ if g == a => None,
        _ => Some(format!("{at}: golden {g}, now {a}")),
    }
}

/// Where `actual` differs from the golden content `expected` of the file `name`: JSON files (and
/// JSON printed by a command) as [`not_contained`], everything else as [`text_difference`].
fn difference(name: &str, expected: &[u8], actual: &[u8]) -> Option<String> {
    if name.ends_with(".json") || name.ends_with("_json.out") {
        let golden: serde_json::Value = serde_json::from_slice(expected).unwrap();
        let now: serde_json::Value = match serde_json::from_slice(actual) {
            Ok(v) => v,
            Err(e) => return Some(format!("not JSON any more: {e}")),
        };
        return not_contained(&golden, &now, "");
    }
    match (std::str::from_utf8(expected), std::str::from_utf8(actual)) {
        (Ok(g), Ok(a)) => text_difference(g, a),
        _ => (expected != actual).then(|| "the bytes differ (not UTF-8)".to_string()),
    }
}

/// Compares `actual` with the golden file `name` (or writes it when recording).
fn check(name: &str, actual: &[u8]) {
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
    if let Some(d) = difference(name, &expected, actual) {
        panic!("{name} differs from the golden file: {d}");
    }
}

/// Every number `> 1e-3` of `v` (`every`) or its first one scaled by `factor`; returns how many.
fn scale_json(v: &mut serde_json::Value, factor: f64, every: bool, changed: &mut usize) {
    use serde_json::Value;
    match v {
        Value::Object(m) => m
            .values_mut()
            .for_each(|x| scale_json(x, factor, every, changed)),
        Value::Array(a) => a
            .iter_mut()
            .for_each(|x| scale_json(x, factor, every, changed)),
        Value::Number(n) => {
            let x = n.as_f64().unwrap();
            if x.abs() > 1e-3 && (every || *changed == 0) {
                *v = serde_json::json!(x * factor);
                *changed += 1;
            }
        }
        _ => {}
    }
}

/// The golden content of `name` with its numbers `> 1e-3` (`every`) or its first one scaled
/// by `factor`.
fn scaled(name: &str, golden: &str, factor: f64, every: bool) -> String {
    let mut changed = 0;
    let out = if name.ends_with(".json") {
        let mut v: serde_json::Value = serde_json::from_str(golden).unwrap();
        scale_json(&mut v, factor, every, &mut changed);
        v.to_string()
    } else {
        let mut out = String::new();
        for p in pieces(golden) {
            match p {
                Piece::Number(_, v) if v.abs() > 1e-3 && (every || changed == 0) => {
                    out.push_str(&format!("{:e}", v * factor));
                    changed += 1;
                }
                Piece::Number(t, _) | Piece::Text(t) => out.push_str(t),
            }
        }
        out
    };
    assert!(changed > 0, "{name}: no number to perturb");
    out
}

/// A golden file with one number scaled by `1 + 1e-10` must fail the comparison, and the same
/// file with every number moved by 1e-14 relative must pass: the tolerance is 1e-12, and the
/// comparison can fail at all. Checked on a text, a CSV and a JSON golden file.
#[test]
fn the_comparison_fails_on_a_relative_change_of_1e_10() {
    for name in [
        "analyze_bundled.out",
        "analyze_bundled_files/AB.csv",
        "analyze_ur5_summary.json",
    ] {
        let golden = std::fs::read_to_string(golden_dir().join(name)).unwrap();
        assert_eq!(difference(name, golden.as_bytes(), golden.as_bytes()), None);
        let one = scaled(name, &golden, 1.0 + 1e-10, false);
        assert!(
            difference(name, golden.as_bytes(), one.as_bytes()).is_some(),
            "{name}: a number changed by 1e-10 went unnoticed"
        );
        let all = scaled(name, &golden, 1.0 + 1e-14, true);
        assert_eq!(
            difference(name, golden.as_bytes(), all.as_bytes()),
            None,
            "{name}: numbers changed by 1e-14 must agree"
        );
    }
}

#[test]
fn numbers_are_cut_out_of_words_and_text() {
    use Piece::{Number as N, Text as T};
    assert_eq!(
        pieces("link2 at -1.5e-3 m, UR5 q=.25;x 7."),
        [
            T("link2 at "),
            N("-1.5e-3", -1.5e-3),
            T(" m, UR5 q="),
            N(".25", 0.25),
            T(";x "),
            N("7.", 7.0),
        ]
    );
    assert!(same_number(1.0, 1.0 + 5e-13));
    assert!(!same_number(1.0, 1.0 + 1e-11));
    assert!(same_number(3e-13, -4e-13));
    assert!(!same_number(0.0, 2e-12));
    assert!(same_text("  joint  tau ", " joint        tau  "));
    assert!(!same_text("joint tau", "jointtau"));
    assert!(!same_text("joint tau", "joint tau:"));
    assert_eq!(
        text_difference("  q   0.0000  N m\n", "  q  -2.2204e-16  N m\n"),
        None
    );
    assert!(text_difference("  q   0.0000  N m\n", "  q   0.0001  N m\n").is_some());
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
