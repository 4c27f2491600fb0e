//! Running the real `chainacc` binary.

use assert_cmd::Command;
use serde_json::Value;
use std::path::PathBuf;
use std::time::Duration;

/// The path of the built binary, for a `std::process::Command`.
pub(crate) fn chainacc_bin() -> PathBuf {
    assert_cmd::cargo::cargo_bin("chainacc")
}

/// The binary.
pub(crate) fn chainacc() -> Command {
    Command::cargo_bin("chainacc").expect("the chainacc binary is built")
}

/// The binary, killed after `limit` (a hang fails the test instead of blocking it).
pub(crate) fn chainacc_within(limit: Duration) -> Command {
    let mut c = chainacc();
    c.timeout(limit);
    c
}

/// Runs the command, asserts success and a clean stderr, and returns stdout.
pub(crate) fn run_ok(cmd: &mut Command) -> String {
    let out = output_ok(cmd);
    String::from_utf8(out.stdout).expect("stdout is UTF-8")
}

/// [`run_ok`], and stdout parsed as JSON.
pub(crate) fn run_json(cmd: &mut Command) -> Value {
    let text = run_ok(cmd);
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("not JSON ({e}):\n{text}"))
}

/// Runs the command and asserts that it succeeded without a panic (the message shows its
/// stderr).
pub(crate) fn output_ok(cmd: &mut Command) -> std::process::Output {
    let out = output(cmd);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// Runs the command: whether it succeeded, its stdout and its stderr. A panic fails the test.
pub(crate) fn run(cmd: &mut Command) -> (bool, String, String) {
    let out = output(cmd);
    (
        out.status.success(),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

/// Runs the command and returns its output; a panic (on stderr) fails the test. Every runner
/// here goes through this one.
pub(crate) fn output(cmd: &mut Command) -> std::process::Output {
    let out = cmd.output().expect("chainacc runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "panic:\n{stderr}");
    out
}

/// Runs a command that must fail with chainacc's own error and exit status `code`: one line
/// `chainacc: error: ...` on stderr, nothing on stdout, no panic. Returns that line.
pub(crate) fn fails_with(cmd: &mut Command, code: i32) -> String {
    let out = output(cmd);
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(
        out.status.code(),
        Some(code),
        "exit status {:?}, stderr:\n{stderr}",
        out.status
    );
    assert!(stdout.is_empty(), "stdout of a failed run:\n{stdout}");
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 1, "stderr is not one line:\n{stderr}");
    assert!(
        lines[0].starts_with("chainacc: error: "),
        "stderr: {stderr}"
    );
    lines[0].to_string()
}

/// [`fails_with`] exit status 1 (chainacc's own errors; 2 is clap's).
pub(crate) fn fails(cmd: &mut Command) -> String {
    fails_with(cmd, 1)
}

/// A joint list for `--joints`/`--seed` that round-trips the f64 values exactly.
pub(crate) fn list(q: &[f64]) -> String {
    q.iter().map(f64::to_string).collect::<Vec<_>>().join(",")
}

/// The names of the entries of a folder, sorted.
pub(crate) fn names_in(dir: &std::path::Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// The PUMA 560 state of the `chainacc dynamics` tests: joint values (rad), rates (rad/s) and
/// accelerations (rad/s^2), none of them zero, so that every torque term counts.
pub(crate) const PUMA_Q: [f64; 6] = [0.1, -0.4, 0.7, 1.0, -0.5, 0.3];
/// See [`PUMA_Q`].
pub(crate) const PUMA_QD: [f64; 6] = [0.5, -0.2, 0.3, 1.0, -0.7, 0.4];
/// See [`PUMA_Q`].
pub(crate) const PUMA_QDD: [f64; 6] = [1.0, 0.5, -0.3, 0.2, 0.8, -1.5];

/// `chainacc dynamics robots/puma560.urdf` at [`PUMA_Q`], [`PUMA_QD`], [`PUMA_QDD`].
pub(crate) fn puma_dynamics() -> Command {
    let mut c = chainacc();
    c.args([
        "dynamics",
        &super::fixtures::path("robots/puma560.urdf"),
        "--joints",
        &list(&PUMA_Q),
        "--vel",
        &list(&PUMA_QD),
        "--acc",
        &list(&PUMA_QDD),
    ]);
    c
}
