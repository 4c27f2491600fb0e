//! Running the real `chainacc` binary.

use assert_cmd::Command;
use serde_json::Value;
use std::path::PathBuf;
use std::time::Duration;

/// The path of the built binary, for a `std::process::Command`.
pub fn chainacc_bin() -> PathBuf {
    assert_cmd::cargo::cargo_bin("chainacc")
}

/// The binary.
pub fn chainacc() -> Command {
    Command::cargo_bin("chainacc").expect("the chainacc binary is built")
}

/// The binary, killed after `limit` (a hang fails the test instead of blocking it).
pub fn chainacc_within(limit: Duration) -> Command {
    let mut c = chainacc();
    c.timeout(limit);
    c
}

/// Runs the command, asserts success and a clean stderr, and returns stdout.
pub fn run_ok(cmd: &mut Command) -> String {
    let out = cmd.assert().success().get_output().clone();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "stderr: {stderr}");
    String::from_utf8(out.stdout).expect("stdout is UTF-8")
}

/// [`run_ok`], and stdout parsed as JSON.
pub fn run_json(cmd: &mut Command) -> Value {
    let text = run_ok(cmd);
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("not JSON ({e}):\n{text}"))
}

/// Runs the command and asserts that it succeeded (the message shows its stderr).
pub fn output_ok(cmd: &mut Command) -> std::process::Output {
    let out = cmd.output().expect("chainacc runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// Runs the command: whether it succeeded, its stdout and its stderr.
pub fn run(cmd: &mut Command) -> (bool, String, String) {
    let out = cmd.output().expect("runs");
    (
        out.status.success(),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

/// A joint list for `--joints`/`--seed` that round-trips the f64 values exactly.
pub fn list(q: &[f64]) -> String {
    q.iter().map(f64::to_string).collect::<Vec<_>>().join(",")
}

/// The names of the entries of a folder, sorted.
pub fn names_in(dir: &std::path::Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// The PUMA 560 state of the `chainacc dynamics` tests: joint values (rad), rates (rad/s) and
/// accelerations (rad/s^2), none of them zero, so that every torque term counts.
pub const PUMA_Q: [f64; 6] = [0.1, -0.4, 0.7, 1.0, -0.5, 0.3];
/// See [`PUMA_Q`].
pub const PUMA_QD: [f64; 6] = [0.5, -0.2, 0.3, 1.0, -0.7, 0.4];
/// See [`PUMA_Q`].
pub const PUMA_QDD: [f64; 6] = [1.0, 0.5, -0.3, 0.2, 0.8, -1.5];

/// `chainacc dynamics robots/puma560.urdf` at [`PUMA_Q`], [`PUMA_QD`], [`PUMA_QDD`].
pub fn puma_dynamics() -> Command {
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
