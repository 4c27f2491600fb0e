//! Output integrity: a run of `chainacc analyze` killed at any moment leaves every output file
//! either as the previous run wrote it or complete from the new run, never truncated.
//!
//! `write_atomically` writes each file to a temporary name (`.NAME.tmp-PID`) in the output folder
//! and renames it into place only when every file is complete. This test runs the real binary on
//! a config that takes a while (the bundled R-R-R config with certification and more samples),
//! into a folder that holds a complete previous run (the same config with fewer samples and no
//! certification, so that old and new files differ), and kills it (SIGKILL) at a series of delays
//! spread over the run's measured duration, most of them while it writes its files (from its
//! first temporary file, as a measuring run shows, to its end). After each kill every output file must be byte-identical to the previous run's or
//! parse completely as the new run's: `summary.json` as JSON with every trajectory sample, each
//! CSV with all its rows, each PNG decoded to the last pixel, each SVG as XML, `report.html` up
//! to `</html>`. Temporary files a kill leaves must follow the naming pattern, and the next
//! successful run must remove them.

use std::collections::BTreeMap;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use crate::common;
use common::cli::chainacc_bin;
use common::fixtures::repo;

/// Trajectory samples of the previous run and of the run that is killed.
const OLD_SAMPLES: usize = 11;
const NEW_SAMPLES: usize = 30;
/// The number of kills, and the time they may take in all (the delays shrink to fit).
const KILLS: usize = 20;
const KILL_BUDGET: Duration = Duration::from_secs(8);

/// configs/rrr.yaml with an absolute URDF path, `samples` trajectory samples and `certify`; the
/// previous run also allows another z error, so that every one of its files differs.
/// The files of a bundled run: summary, report, P0's corners, 5 per trajectory (CSV, joints and
/// tolerances figures), 2 per timed trajectory (the motion figure), and with `geometric_errors:`
/// P0's Pareto figure (2) and 3 per trajectory (CSV, pose-error figure).
/// With timing and `geometric_errors:`, one more per trajectory: its turning values
/// (`<name>_turning.csv`, issue 11), and two: its motion-error figure (PNG and SVG); and with
/// `dynamics:` 3 per timed trajectory (the torques CSV and figure, issue 12); with
/// `geometric_errors.allowed_velocity`, one per timed trajectory (`<name>_rates.csv`); and one
/// per timed trajectory with `geometric_errors:`, its per-sample velocity and acceleration
/// errors (`<name>_motion_errors.csv`: linear, worst case and RSS).
const FILES: usize = 18 + 3 * 2 + 2 + 3 * 3 + 3 + 3 * 2 + 3 * 3 + 3 + 3;

fn config_text(samples: usize, certify: bool, previous: bool) -> String {
    let text = std::fs::read_to_string(repo("configs/rrr.yaml")).expect("configs/rrr.yaml");
    let urdf = repo("robots/rrr.urdf");
    let mut out = String::new();
    for line in text.lines() {
        let t = line.trim_start();
        let indent = &line[..line.len() - t.len()];
        let line = if t.starts_with("urdf:") {
            format!("{indent}urdf: {}", urdf.display())
        } else if t.starts_with("samples:") && indent.len() == 4 {
            format!("{indent}samples: {samples}")
        } else if t.starts_with("certify:") {
            format!("certify: {certify}")
        } else if previous && t.starts_with("z: 12.5 mm") {
            format!("{indent}z: 12 mm")
        } else if previous && t.starts_with("joint2.origin.z:") {
            // The Pareto figure depends on the geometric errors only.
            format!("{indent}joint2.origin.z: 0.04 mm")
        } else {
            line.to_string()
        };
        out.push_str(&line);
        out.push('\n');
    }
    assert!(out.contains(&format!("samples: {samples}\n")));
    out
}

fn chainacc(config: &Path, out: &Path) -> Command {
    let mut c = Command::new(chainacc_bin());
    c.arg("analyze")
        .arg(config)
        .arg("--out")
        .arg(out)
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    c
}

fn run_to_completion(config: &Path, out: &Path) -> Duration {
    let started = Instant::now();
    let o = chainacc(config, out).output().expect("chainacc runs");
    assert!(
        o.status.success(),
        "chainacc analyze failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    started.elapsed()
}

/// Runs to completion, watching `out`: when the first temporary file appears, and when the run
/// ends.
fn time_run(config: &Path, out: &Path) -> (Duration, Duration) {
    let started = Instant::now();
    let mut child = chainacc(config, out).spawn().expect("chainacc starts");
    let mut first_temporary = None;
    loop {
        if first_temporary.is_none()
            && std::fs::read_dir(out).is_ok_and(|entries| {
                entries
                    .flatten()
                    .any(|e| temporary_of(&e.file_name().to_string_lossy()).is_some())
            })
        {
            first_temporary = Some(started.elapsed());
        }
        if let Some(status) = child.try_wait().expect("child status") {
            assert!(status.success(), "chainacc analyze failed: {status}");
            break;
        }
        std::thread::sleep(Duration::from_micros(200));
    }
    let end = started.elapsed();
    (first_temporary.unwrap_or(end.mul_f64(0.9)), end)
}

fn snapshot(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .expect("output folder")
        .flatten()
        .filter(|e| !e.file_name().to_string_lossy().starts_with('.'))
        .map(|e| {
            (
                e.file_name().to_string_lossy().into_owned(),
                std::fs::read(e.path()).expect("output file"),
            )
        })
        .collect()
}

/// Checks that `bytes` is a complete output file of the new run; `Err` says what is wrong.
fn complete(name: &str, bytes: &[u8]) -> Result<(), String> {
    let text = || std::str::from_utf8(bytes).map_err(|e| format!("not UTF-8: {e}"));
    if name == "summary.json" {
        let v: serde_json::Value =
            serde_json::from_slice(bytes).map_err(|e| format!("JSON does not parse: {e}"))?;
        let trajectories = v["analysis"]["trajectories"]
            .as_array()
            .ok_or("no analysis.trajectories")?;
        if trajectories.len() != 3 {
            return Err(format!("{} trajectories", trajectories.len()));
        }
        for t in trajectories {
            let n = t["samples"].as_array().map_or(0, Vec::len);
            if n != NEW_SAMPLES {
                return Err(format!("trajectory {} has {n} samples", t["name"]));
            }
        }
        if v["config_text"].as_str().is_none() {
            return Err("no config_text".into());
        }
    } else if name.ends_with(".csv") {
        let mut r = csv::Reader::from_reader(bytes);
        let width = r.headers().map_err(|e| format!("CSV header: {e}"))?.len();
        let mut rows = 0;
        for rec in r.records() {
            let rec = rec.map_err(|e| format!("CSV row {rows}: {e}"))?;
            if rec.len() != width {
                return Err(format!(
                    "CSV row {rows} has {} of {width} fields",
                    rec.len()
                ));
            }
            rows += 1;
        }
        if !bytes.ends_with(b"\n") {
            return Err("CSV does not end with a newline".into());
        }
        // A trajectory has one row per sample; the corner table 3 methods-axes x 8 corners x 2
        // methods x 2 (per-axis and all-axes errors) = 96 rows.
        // The turning values (issue 11): a max and a min row for each of the 24 error components.
        let expected = if name.ends_with("_corners.csv") {
            96
        } else if name.ends_with("_turning.csv") {
            2 * chainacc::analysis::trajectory_errors::QUANTITIES.len()
        } else if name.ends_with("_rates.csv") {
            // The allowed joint-rate errors: a row per sample and rule (allowed velocity only).
            2 * NEW_SAMPLES
        } else {
            NEW_SAMPLES
        };
        if rows != expected {
            return Err(format!("{rows} CSV rows, expected {expected}"));
        }
    } else if name.ends_with(".png") {
        let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
        let mut reader = decoder
            .read_info()
            .map_err(|e| format!("PNG header: {e}"))?;
        let mut buf = vec![0; reader.output_buffer_size().ok_or("PNG too large")?];
        let info = reader
            .next_frame(&mut buf)
            .map_err(|e| format!("PNG data: {e}"))?;
        if info.width != 1000 {
            return Err(format!("PNG {} px wide", info.width));
        }
        reader.finish().map_err(|e| format!("PNG end: {e}"))?;
    } else if name.ends_with(".svg") {
        roxmltree::Document::parse(text()?).map_err(|e| format!("SVG does not parse: {e}"))?;
    } else if name == "report.html" {
        let t = text()?;
        if !t.trim_end().ends_with("</html>") || !t.contains("<svg") {
            return Err("report.html does not end with </html>".into());
        }
    } else {
        return Err("an unexpected output file".into());
    }
    Ok(())
}

/// When a kill comes: after a delay from the start (s), or after a delay from the run's first
/// temporary file (s).
#[derive(Debug, Clone, Copy)]
enum Kill {
    After(f64),
    Writing(f64),
}

impl std::fmt::Display for Kill {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Kill::After(d) => write!(f, "{:5.1} ms after the start", d * 1e3),
            Kill::Writing(d) => write!(f, "{:5.1} ms into the writing", d * 1e3),
        }
    }
}

/// Waits until `child` has created a temporary file in `out` (or has ended).
fn wait_for_own_temporary(child: &mut std::process::Child, out: &Path) {
    let own = format!(".tmp-{}", child.id());
    let deadline = Instant::now() + Duration::from_secs(30);
    while Instant::now() < deadline {
        let writing = std::fs::read_dir(out).is_ok_and(|entries| {
            entries
                .flatten()
                .any(|e| e.file_name().to_string_lossy().ends_with(&own))
        });
        if writing || child.try_wait().ok().flatten().is_some() {
            return;
        }
        std::thread::sleep(Duration::from_micros(100));
    }
}

/// `Some(name)` for a temporary file of `write_atomically`: `.NAME.tmp-PID`.
fn temporary_of(file: &str) -> Option<&str> {
    let (name, pid) = file.strip_prefix('.')?.rsplit_once(".tmp-")?;
    (!pid.is_empty() && pid.bytes().all(|b| b.is_ascii_digit())).then_some(name)
}

/// What one kill left.
#[derive(Debug, Default)]
struct Left {
    old: usize,
    new: usize,
    temporaries: usize,
}

/// Checks the output folder after a kill against the previous run's files.
fn check_folder(dir: &Path, old: &BTreeMap<String, Vec<u8>>) -> Result<Left, String> {
    let mut left = Left::default();
    let mut seen = std::collections::BTreeSet::new();
    for e in std::fs::read_dir(dir).map_err(|e| e.to_string())?.flatten() {
        let file = e.file_name().to_string_lossy().into_owned();
        if let Some(name) = temporary_of(&file) {
            if !old.contains_key(name) {
                return Err(format!("temporary file {file} of an unknown output"));
            }
            left.temporaries += 1;
            continue;
        }
        let Some(before) = old.get(&file) else {
            return Err(format!("unexpected file {file}"));
        };
        seen.insert(file.clone());
        let bytes = std::fs::read(e.path()).map_err(|e| format!("{file}: {e}"))?;
        if &bytes == before {
            left.old += 1;
        } else {
            complete(&file, &bytes).map_err(|why| {
                format!(
                    "{file} ({} bytes) is neither the previous run's ({} bytes) nor complete: {why}",
                    bytes.len(),
                    before.len()
                )
            })?;
            left.new += 1;
        }
    }
    for name in old.keys() {
        if !seen.contains(name) {
            return Err(format!("{name} is missing"));
        }
    }
    Ok(left)
}

#[test]
fn a_killed_analyze_leaves_old_or_complete_files() {
    let tmp = tempfile::tempdir().expect("temporary folder");
    let old_cfg = tmp.path().join("old.yaml");
    let new_cfg = tmp.path().join("new.yaml");
    std::fs::write(&old_cfg, config_text(OLD_SAMPLES, false, true)).unwrap();
    std::fs::write(&new_cfg, config_text(NEW_SAMPLES, true, false)).unwrap();
    let out = tmp.path().join("out");

    // The previous run, and how long a complete new run takes.
    run_to_completion(&old_cfg, &out);
    let old = snapshot(&out);
    assert_eq!(old.len(), FILES, "files of a run: {:?}", old.keys());
    // A complete new run over a copy of the previous one: how long it takes, and when it starts
    // writing (its first temporary file appears).
    let measure = tmp.path().join("measure");
    run_to_completion(&old_cfg, &measure);
    let (write_start, duration) = time_run(&new_cfg, &measure);
    for (name, bytes) in snapshot(&measure) {
        complete(&name, &bytes).unwrap_or_else(|why| panic!("a complete run's {name}: {why}"));
        assert_ne!(
            old.get(&name),
            Some(&bytes),
            "{name} is the same in both runs"
        );
    }

    // When to kill: a third of the kills at delays spread over the computation; the others once
    // the run has created its first temporary file (it is writing), after offsets spread over
    // its writing time and a little beyond. The budget may allow fewer of the latter.
    let (w, t) = (write_start.as_secs_f64(), duration.as_secs_f64());
    let writing = (t - w).max(0.005);
    let third = KILLS / 3;
    let mut plan: Vec<Kill> = (0..third)
        .map(|k| Kill::After(w * (k as f64 + 0.5) / third as f64))
        .collect();
    let early_cost: f64 = (0..third)
        .map(|k| w * (k as f64 + 0.5) / third as f64 + 0.03)
        .sum();
    let late = (((KILL_BUDGET.as_secs_f64() - early_cost) / (t + 0.03)).floor() as usize)
        .clamp(3, KILLS - third);
    plan.extend((0..late).map(|k| Kill::Writing(1.2 * writing * k as f64 / (late - 1) as f64)));
    eprintln!("a complete run takes {t:.3} s and writes its files from {w:.3} s");

    let kills = plan.len();
    let (mut mixed, mut all_new, mut with_temporaries) = (0, 0, 0);
    for (k, kill) in plan.iter().enumerate() {
        let started = Instant::now();
        let mut child = chainacc(&new_cfg, &out).spawn().expect("chainacc starts");
        match *kill {
            Kill::After(d) => std::thread::sleep(Duration::from_secs_f64(d)),
            Kill::Writing(d) => {
                wait_for_own_temporary(&mut child, &out);
                std::thread::sleep(Duration::from_secs_f64(d));
            }
        }
        let finished = child.try_wait().expect("child status").is_some();
        let _ = child.kill(); // SIGKILL on Unix
        let status = child.wait().expect("child ends");
        let at = started.elapsed().as_secs_f64();
        let left = check_folder(&out, &old).unwrap_or_else(|why| {
            panic!(
                "kill {k} ({kill}) at {at:.3} s of {t:.3} s (finished: {finished}, {status}): {why}"
            )
        });
        if left.new > 0 && left.old > 0 {
            mixed += 1;
        }
        if left.old == 0 {
            all_new += 1;
        }
        if left.temporaries > 0 {
            with_temporaries += 1;
        }
        eprintln!(
            "kill {k:2} ({kill}, at {at:.3} s): {:2} old, {:2} new, {:2} temporary file(s){}",
            left.old,
            left.new,
            left.temporaries,
            if finished { " (had finished)" } else { "" }
        );
        // Start again from the previous run, so that every kill is checked against it.
        if left.new > 0 {
            run_to_completion(&old_cfg, &out);
            assert_eq!(snapshot(&out), old, "the previous run does not reproduce");
        }
    }
    eprintln!(
        "{kills} kills: {mixed} left old and new files side by side, {all_new} only new ones, \
         {with_temporaries} left temporary files"
    );
    assert!(
        with_temporaries + mixed + all_new > 0,
        "no kill landed while the files were written"
    );

    // A successful run removes what the killed ones left, and writes every file complete.
    run_to_completion(&new_cfg, &out);
    let left = check_folder(&out, &old).expect("after a complete run");
    assert_eq!(
        (left.old, left.new, left.temporaries),
        (0, FILES, 0),
        "after a complete run: {left:?}"
    );
}

#[test]
fn stale_temporary_files_are_removed_and_others_kept() {
    // A temporary file of a process that no longer runs is removed by the next write; one of a
    // running process (here, a child that waits for its input) and files of other names are
    // kept.
    let dir = tempfile::tempdir().unwrap();
    let dead_pid = {
        let mut c = Command::new(chainacc_bin())
            .arg("--version")
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        let pid = c.id();
        c.wait().unwrap();
        pid
    };
    let mut live = Command::new(chainacc_bin())
        .arg("analyze")
        .arg("/dev/stdin")
        .stdin(Stdio::piped())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let live_pid = live.id();
    let files = [
        format!(".summary.json.tmp-{dead_pid}"),
        format!(".AB.csv.tmp-{live_pid}"),
        format!(".other.txt.tmp-{dead_pid}"),
        ".summary.json.tmp-notapid".to_string(),
        "notes.txt".to_string(),
    ];
    for f in &files {
        std::fs::write(dir.path().join(f), b"partial").unwrap();
    }
    let outputs = vec![
        ("summary.json".to_string(), b"{}".to_vec()),
        ("AB.csv".to_string(), b"u\n".to_vec()),
    ];
    chainacc::report::write_atomically(dir.path(), &outputs).unwrap();
    let _ = live.kill();
    let _ = live.wait();
    let mut left: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    left.sort();
    let mut expected = vec![
        files[1].clone(),
        files[2].clone(),
        files[3].clone(),
        "AB.csv".to_string(),
        "notes.txt".to_string(),
        "summary.json".to_string(),
    ];
    if !Path::new("/proc/self").exists() {
        // Elsewhere only files untouched for ten minutes count as stale.
        expected.push(files[0].clone());
    }
    expected.sort();
    assert_eq!(left, expected);
}
