//! Fuzzing of YAML configs (see `tests/common/fuzz/` for the machinery and what is checked).
//!
//! * **Mutated configs** (`mutated_configs`): `configs/rrr.yaml` with its `urdf:` made absolute,
//!   with character edits and structured ones (keys renamed, values replaced by random scalars,
//!   lists and strings with units, `samples` set to 0, 1 or huge, negative allowed errors, lines
//!   deleted, duplicated or re-indented), through [`LoadedConfig::parse`] and [`LoadedConfig::analyze`]
//!   (bounded: no certification, every branch only at points, at most 200 samples a trajectory
//!   and 200 Monte Carlo samples), and for some cases through the report writers too.
//! * `replay_saved_inputs` replays the saved configs (`config-*`) named in
//!   `CHAINACC_FUZZ_REPLAY`.

use crate::common;

use chainacc::config::{LoadedConfig, Source};
use chainacc::report;
use common::fuzz::checks::{non_finite_in, one_line};
use common::fuzz::config::{base_config, bound_config, output_files};
use common::fuzz::mutate::{CharEdit, Pick, apply_char_edit, char_edit, number_token, pick};
use common::fuzz::{Counters, Kind, guarded, replay, run_fuzz};
use proptest::prelude::*;

// ---------------------------------------------------------------------------------------------
// Structured edits of YAML text
// ---------------------------------------------------------------------------------------------

/// The keys of the config schema (and a few near misses).
const YAML_KEYS: &[&str] = &[
    "robot",
    "urdf",
    "base",
    "tip",
    "tool",
    "xyz",
    "rpy",
    "display",
    "angle",
    "length",
    "allowed",
    "x",
    "y",
    "z",
    "methods",
    "joint_scale",
    "certify",
    "allocation",
    "weights",
    "monte_carlo",
    "samples",
    "seed",
    "distribution",
    "sigma",
    "points",
    "name",
    "position",
    "branch",
    "all_branches",
    "trajectories",
    "line",
    "from",
    "to",
    "waypoints",
    "joint_path",
    "robt",
    "sample",
    "Allowed",
    "tip_link",
    "",
    "- x",
    "x y",
];

const YAML_VALUES: &[&str] = &[
    "0",
    "1",
    "-1",
    "2",
    "3",
    "1e309",
    "-1e309",
    ".nan",
    ".inf",
    "-.inf",
    "~",
    "null",
    "true",
    "false",
    "\"\"",
    "[]",
    "{}",
    "[1, 2]",
    "[1, 2, 3]",
    "[1, 2, 3, 4]",
    "[[1, 2, 3]]",
    "[0, 0, 0]",
    "\"7.5 mm\"",
    "7.5 mm",
    "-7.5 mm",
    "0 mm",
    "\"-0 mm\"",
    "15 deg",
    "\"15 furlong\"",
    "1e400 mm",
    "7.5 deg",
    "0.26 rad",
    "\"1e-3m\"",
    "100000000000000000000",
    "18446744073709551616",
    "-0",
    "0x10",
    "'x'",
    "deg",
    "mm",
    "equal-errors",
    "[equal-effects]",
    "[equal-errors, equal-errors]",
    "[bogus]",
    "corners",
    "normal",
    "uniform",
    "rad",
    "m",
    "\"../robots/rrr.urdf\"",
    "/nonexistent.urdf",
    "base_link",
    "link3",
    "link2",
    "{ x: 1 mm, y: 1 mm, z: 1 mm }",
    "[-0.25, 1.50, 1.50]",
    "[\"15 deg\", \"37 deg\", \"-79 deg\"]",
    "[\"15 deg\", \"37 mm\", \"-79 deg\"]",
    "{ from: [0, 0, 0], to: [0, 0, 0] }",
    "{ from: [-0.5, 1.5, 1.5], to: [0.0, 1.5, 1.5] }",
    "[[0, 0, 0], [\"10 deg\", \"20 deg\", \"30 deg\"]]",
    "&a 1",
    "*a",
    "!!str 1",
    "|\n  text",
    "\"\\u0000\"",
    "\"é\"",
];

fn yaml_value() -> impl Strategy<Value = String> {
    prop_oneof![
        5 => prop::sample::select(YAML_VALUES).prop_map(str::to_string),
        2 => number_token(),
        1 => (number_token(), prop::sample::select(&["m", "cm", "mm", "um", "rad", "mrad", "deg", "arcsec", "km", "µm", "Deg"][..]))
            .prop_map(|(n, u)| format!("\"{n} {u}\"")),
        1 => prop::collection::vec(yaml_scalar(), 0..5).prop_map(|v| format!("[{}]", v.join(", "))),
        1 => "[ -~]{0,12}",
    ]
}

fn yaml_scalar() -> impl Strategy<Value = String> {
    prop_oneof![
        number_token(),
        prop::sample::select(&["\"1 mm\"", "\"2 deg\"", "~", "x", "[]", "\"-3 mm\""][..])
            .prop_map(str::to_string),
    ]
}

/// A structured edit of one line of the config (chosen by index among the lines with a key).
#[derive(Debug, Clone)]
enum YamlEdit {
    RenameKey(Pick, &'static str),
    ReplaceValue(Pick, String),
    DeleteLine(Pick),
    DuplicateLine(Pick),
    SwapLines(Pick, Pick),
    Indent(Pick, bool),
    Samples(String),
    NegativeAllowed(Pick, String),
}

fn yaml_edit() -> impl Strategy<Value = YamlEdit> {
    prop_oneof![
        3 => (pick(), prop::sample::select(YAML_KEYS)).prop_map(|(i, k)| YamlEdit::RenameKey(i, k)),
        6 => (pick(), yaml_value()).prop_map(|(i, v)| YamlEdit::ReplaceValue(i, v)),
        1 => pick().prop_map(YamlEdit::DeleteLine),
        1 => pick().prop_map(YamlEdit::DuplicateLine),
        1 => (pick(), pick()).prop_map(|(a, b)| YamlEdit::SwapLines(a, b)),
        1 => (pick(), any::<bool>()).prop_map(|(i, d)| YamlEdit::Indent(i, d)),
        2 => prop::sample::select(&["0", "1", "2", "3", "200", "201", "100000", "100001", "1000000", "18446744073709551615", "18446744073709551616", "-1", "1.5", "\"51\"", "~"][..])
            .prop_map(|s| YamlEdit::Samples(s.to_string())),
        2 => (pick(), prop::sample::select(&["-7.5 mm", "0", "-0", "\"0 mm\"", "-1", "1e-300", "-1e309", ".nan", "\"-0.001 m\"", "5 deg"][..]))
            .prop_map(|(i, v)| YamlEdit::NegativeAllowed(i, v.to_string())),
    ]
}

/// The byte offset of a line's key (`key:` after the indent and an optional `- `), if it has one.
fn key_span(line: &str) -> Option<(usize, usize)> {
    let start = line.len() - line.trim_start().len();
    let rest = &line[start..];
    let (start, rest) = match rest.strip_prefix("- ") {
        Some(r) => (start + 2, r),
        None => (start, rest),
    };
    if rest.starts_with('#') {
        return None;
    }
    let colon = rest.find(':')?;
    let key = &rest[..colon];
    if key.is_empty() || !key.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
        return None;
    }
    Some((start, start + colon))
}

fn apply_yaml_edit(text: &str, e: &YamlEdit) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    if lines.is_empty() {
        return text.to_string();
    }
    let keyed: Vec<usize> = (0..lines.len())
        .filter(|&i| key_span(&lines[i]).is_some())
        .collect();
    let pick = |i: &Pick| keyed.get(i.index(keyed.len().max(1))).copied();
    let replace_value = |line: &str, value: &str| -> String {
        match key_span(line) {
            Some((_, end)) => format!("{}: {value}", &line[..end]),
            None => line.to_string(),
        }
    };
    match e {
        YamlEdit::RenameKey(i, k) => {
            if let Some(l) = pick(i)
                && let Some((a, b)) = key_span(&lines[l])
            {
                lines[l].replace_range(a..b, k);
            }
        }
        YamlEdit::ReplaceValue(i, v) => {
            // Mostly a leaf (a key with a value on its line), sometimes a section.
            let leaves: Vec<usize> = keyed
                .iter()
                .copied()
                .filter(|&l| {
                    key_span(&lines[l]).is_some_and(|(_, end)| {
                        let rest = lines[l][end + 1..].trim();
                        !rest.is_empty() && !rest.starts_with('#')
                    })
                })
                .collect();
            let pool = if i.0 % 4 == 0 || leaves.is_empty() {
                &keyed
            } else {
                &leaves
            };
            if let Some(&l) = pool.get(i.index(pool.len())) {
                lines[l] = replace_value(&lines[l], v);
            }
        }
        YamlEdit::DeleteLine(i) => {
            let l = i.index(lines.len());
            lines.remove(l);
        }
        YamlEdit::DuplicateLine(i) => {
            let l = i.index(lines.len());
            let copy = lines[l].clone();
            lines.insert(l, copy);
        }
        YamlEdit::SwapLines(a, b) => {
            let n = lines.len();
            lines.swap(a.index(n), b.index(n));
        }
        YamlEdit::Indent(i, deeper) => {
            let l = i.index(lines.len());
            if *deeper {
                lines[l].insert_str(0, "  ");
            } else if let Some(s) = lines[l].strip_prefix("  ") {
                lines[l] = s.to_string();
            }
        }
        YamlEdit::Samples(v) => {
            for l in lines.iter_mut() {
                if l.trim_start().starts_with("samples:") {
                    *l = replace_value(l, v);
                }
            }
        }
        YamlEdit::NegativeAllowed(i, v) => {
            // The three lines after `allowed:`.
            if let Some(at) = lines.iter().position(|l| l.starts_with("allowed:")) {
                let l = at + 1 + i.index(3);
                if l < lines.len() {
                    lines[l] = replace_value(&lines[l], v);
                }
            }
        }
    }
    let mut out = lines.join("\n");
    out.push('\n');
    out
}

#[derive(Debug, Clone)]
struct YamlCase {
    structured: Vec<YamlEdit>,
    chars: Vec<CharEdit>,
    write_reports: bool,
}

fn yaml_case() -> impl Strategy<Value = YamlCase> {
    (
        prop::collection::vec(yaml_edit(), 0..4),
        prop_oneof![2 => Just(Vec::new()), 1 => prop::collection::vec(char_edit(), 1..4)],
        prop::bool::weighted(0.04),
    )
        .prop_map(|(structured, chars, write_reports)| YamlCase {
            structured,
            chars,
            write_reports,
        })
}

// ---------------------------------------------------------------------------------------------
// Mutated configs
// ---------------------------------------------------------------------------------------------

/// Every check of a config text: parse, and when it parses, a bounded [`LoadedConfig::analyze`] and (with
/// `write_reports`) the output files.
fn check_config_text(text: &str, write_reports: bool, counters: &Counters) -> Result<(), String> {
    let path = std::env::temp_dir()
        .join("chainacc-fuzz")
        .join("config.yaml");
    let mut cfg = match LoadedConfig::parse(text.to_string(), Source::File(path)) {
        Ok(c) => c,
        Err(e) => {
            one_line("LoadedConfig::parse", &e)?;
            counters.bump("refused_by_parse");
            return Ok(());
        }
    };
    counters.bump("parsed");
    bound_config(&mut cfg);
    let a = match cfg.analyze() {
        Ok(a) => a,
        Err(e) => {
            one_line("analysis::run", &e)?;
            counters.bump("refused_by_run");
            return Ok(());
        }
    };
    counters.bump("analysed");
    // Known issue (tolerance.rs, reported, not fixed here): an allowed error so small that
    // `da / (n |J|)` underflows to 0 (below about 1e-300 m) gives a zero joint tolerance and a
    // log-volume of -inf, which JSON writes as null, the mark of an unconstrained joint.
    let tiny = cfg
        .allowed()
        .is_ok_and(|al| al.values().iter().any(|&v| v < 1e-300));
    non_finite_in(&a, tiny)?;
    for (t, tc) in a.trajectories.iter().zip(&cfg.config.trajectories) {
        if t.samples.len() != tc.samples {
            return Err(format!(
                "trajectory '{}': {} samples, the config asks for {}",
                t.name,
                t.samples.len(),
                tc.samples
            ));
        }
    }
    let _ = report::summary(&a, &cfg.name());
    if write_reports {
        let files = output_files(&a, &cfg)?;
        if files.iter().any(|(_, b)| b.is_empty()) {
            return Err("an output file is empty".into());
        }
        counters.bump("reports_written");
    }
    Ok(())
}

#[test]
fn mutated_configs() {
    let counters = Counters::default();
    run_fuzz("mutated_configs", 1000, yaml_case(), &counters, |case| {
        let mut text = base_config().to_string();
        for e in &case.structured {
            text = apply_yaml_edit(&text, e);
        }
        for e in &case.chars {
            text = apply_char_edit(&text, e);
        }
        guarded("config", &text, || {
            check_config_text(&text, case.write_reports, &counters)
        })
    });
}

/// Replays the saved configs: `CHAINACC_FUZZ_REPLAY=file[,file...]` (`config-*`). Ignored unless asked for
/// (`--ignored`); it then fails without the variable.
#[test]
#[ignore = "replays saved inputs: CHAINACC_FUZZ_REPLAY=file,... cargo test --release -- --ignored replay_saved_inputs"]
fn replay_saved_inputs() {
    replay(Kind::Config, |_, text| {
        check_config_text(text, true, &Counters::default())
    });
}
