//! The versioned JSON schema (`schema/*.schema.json`): every `--json` output of the real binary on
//! the bundled robots, and `summary.json` of every bundled config, validates against the schema
//! file of its kind and carries `schema_version` equal to [`chainacc::report::SCHEMA_VERSION`];
//! every schema file names that version. The top level of each schema is closed, so a key added to
//! an output fails here until the schema file (and the minor version) says so.

use crate::common;

use common::cli::{chainacc, run_json};
use common::fixtures::root;
use serde_json::Value;
use std::path::Path;

use chainacc::report::SCHEMA_VERSION;

/// Every output kind with a schema file.
const KINDS: [&str; 8] = [
    "info",
    "fk",
    "ik",
    "tolerance",
    "errors",
    "identify",
    "dynamics",
    "summary",
];

const PARAMS: &str =
    "joint2.origin.z: 0.5 mm\njoint3.origin.y: -0.2 mm\njoint1.q: {sigma: 0.01 deg}\n";
const INERTIAL: &str = "link3.mass: 1%\nlink3.com.x: 2 mm\n";

fn schema(kind: &str) -> Value {
    let path = root().join("schema").join(format!("{kind}.schema.json"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn owned(argv: &[&str]) -> Vec<String> {
    argv.iter().map(|a| a.to_string()).collect()
}

/// The runs of each kind: the command line without `--json`.
fn runs(dir: &Path) -> Vec<(&'static str, Vec<String>)> {
    let params = dir.join("params.yaml");
    let inertial = dir.join("inertial.yaml");
    std::fs::write(&params, PARAMS).unwrap();
    std::fs::write(&inertial, INERTIAL).unwrap();
    let (p, i) = (params.display().to_string(), inertial.display().to_string());
    let ur5 = ["robots/ur5.urdf", "--tip", "tool0"];
    let q6 = "0.1,0.2,0.3,0.4,0.5,0.6";
    let rrr_p0 = ["robots/rrr.urdf", "--target=-0.25,1.5,1.5"];
    let mut out = vec![
        ("info", owned(&["info", "robots/rrr.urdf"])),
        ("info", owned(&[&["info"], &ur5[..], &["--dh"]].concat())),
        ("info", owned(&["info", "robots/puma560.urdf"])),
        (
            "info",
            owned(&["info", "robots/panda.urdf", "--tip", "panda_hand_tcp"]),
        ),
        (
            "fk",
            owned(&["fk", "robots/rrr.urdf", "--joints", "0.1,0.2,0.3"]),
        ),
        (
            "fk",
            owned(&[&["fk"], &ur5[..], &["--joints", q6]].concat()),
        ),
        ("ik", owned(&[&["ik"], &rrr_p0[..]].concat())),
        ("ik", owned(&[&["ik"], &rrr_p0[..], &["--all"]].concat())),
        (
            "ik",
            owned(
                &[
                    &["ik"],
                    &ur5[..],
                    &["--target", "0.3,0.2,0.4", "--rpy", "0,3.14,0"],
                ]
                .concat(),
            ),
        ),
        (
            "tolerance",
            owned(
                &[
                    &["tolerance"],
                    &rrr_p0[..],
                    &["--allowed", "7.5mm,7.5mm,12.5mm", "--all", "--certify"],
                ]
                .concat(),
            ),
        ),
        (
            "tolerance",
            owned(
                &[
                    &["tolerance"],
                    &ur5[..],
                    &["--joints", q6, "--allowed", "1mm,1mm,1mm"],
                    &[
                        "--allowed-rot",
                        "0.1deg,0.1deg,0.1deg",
                        "--method",
                        "equal-effects",
                    ],
                ]
                .concat(),
            ),
        ),
        (
            "errors",
            owned(&[
                "errors",
                "robots/rrr.urdf",
                "--joints",
                "0.3,0.5,-1",
                "--params",
                &p,
            ]),
        ),
        (
            "errors",
            owned(&[
                "errors",
                "robots/rrr.urdf",
                "--joints",
                "0.3,0.5,-1",
                "--params",
                &p,
                "--allowed",
                "1mm,1mm,1mm",
                "--samples",
                "50",
                "--measured",
                "0.1mm,0,0",
            ]),
        ),
        (
            "identify",
            owned(&[&["identify"], &ur5[..], &["--model", "me"]].concat()),
        ),
        (
            "identify",
            owned(&["identify", "robots/rrr.urdf", "--model", "dh"]),
        ),
        (
            "identify",
            owned(&["identify", "robots/rrr.urdf", "--model", "inertial"]),
        ),
        (
            "errors",
            owned(&[
                "errors",
                "robots/rrr.urdf",
                "--joints",
                "0.3,0.5,-1",
                "--params",
                &p,
                "--vel",
                "0.1,0.2,0.3",
                "--acc",
                "0.1,0.1,0.1",
                "--allowed-vel",
                "1mm/s,1mm/s,1mm/s",
            ]),
        ),
        (
            "dynamics",
            owned(&["dynamics", "robots/puma560.urdf", "--joints", q6]),
        ),
        (
            "dynamics",
            owned(&[
                "dynamics",
                "robots/puma560.urdf",
                "--joints",
                q6,
                "--acc",
                "1,1,1,1,1,1",
                "--params",
                &i,
            ]),
        ),
        (
            "dynamics",
            owned(&[
                "dynamics",
                "robots/puma560.urdf",
                "--joints",
                q6,
                "--vel",
                "1,1,1,1,1,1",
                "--allowed-torque",
                "2,1,0.5,0.1,0.1,0.05",
            ]),
        ),
    ];
    for (k, c) in ["rrr", "ur5", "panda", "puma560"].iter().enumerate() {
        let folder = dir.join(format!("out{k}")).display().to_string();
        let config = format!("configs/{c}.yaml");
        out.push(("summary", owned(&["analyze", &config, "--out", &folder])));
    }
    out
}

fn errors_of(validator: &jsonschema::Validator, v: &Value) -> Vec<String> {
    validator
        .iter_errors(v)
        .take(5)
        .map(|e| format!("{} at {}", e, e.instance_path()))
        .collect()
}

#[test]
fn every_json_output_validates_against_its_schema() {
    let dir = tempfile::tempdir().unwrap();
    let validators: Vec<(&str, jsonschema::Validator)> = KINDS
        .iter()
        .map(|k| {
            let v = jsonschema::validator_for(&schema(k))
                .unwrap_or_else(|e| panic!("schema/{k}.schema.json is not a valid schema: {e}"));
            (*k, v)
        })
        .collect();
    let mut seen = std::collections::BTreeSet::new();
    for (kind, argv) in runs(dir.path()) {
        let v = run_json(chainacc().current_dir(root()).args(&argv).arg("--json"));
        assert_eq!(
            v["schema_version"].as_str(),
            Some(SCHEMA_VERSION),
            "{argv:?}: schema_version"
        );
        let (_, validator) = validators.iter().find(|(k, _)| *k == kind).unwrap();
        let errors = errors_of(validator, &v);
        assert!(
            errors.is_empty(),
            "{argv:?} against schema/{kind}.schema.json: {errors:#?}"
        );
        seen.insert(kind);
    }
    assert_eq!(seen.len(), KINDS.len(), "every kind is run");
    // The summary.json written into --out is the one printed.
    let written = std::fs::read_to_string(dir.path().join("out0").join("summary.json")).unwrap();
    let written: Value = serde_json::from_str(&written).unwrap();
    assert_eq!(written["schema_version"], SCHEMA_VERSION);
    let (_, summary) = validators.iter().find(|(k, _)| *k == "summary").unwrap();
    assert!(errors_of(summary, &written).is_empty());
}

#[test]
fn every_schema_file_names_the_version_and_closes_its_top_level() {
    for kind in KINDS {
        let s = schema(kind);
        assert_eq!(
            s["properties"]["schema_version"]["const"], SCHEMA_VERSION,
            "schema/{kind}.schema.json"
        );
        assert_eq!(s["additionalProperties"], false, "{kind}");
        assert!(
            s["required"]
                .as_array()
                .is_some_and(|r| r.contains(&"schema_version".into())),
            "{kind}: schema_version is required"
        );
        assert_eq!(
            s["$schema"], "https://json-schema.org/draft/2020-12/schema",
            "{kind}"
        );
    }
    // The version is semantic: MAJOR.MINOR.PATCH.
    let parts: Vec<&str> = SCHEMA_VERSION.split('.').collect();
    assert_eq!(parts.len(), 3);
    assert!(parts.iter().all(|p| p.parse::<u32>().is_ok()));
}

#[test]
fn a_key_missing_or_added_fails_validation() {
    let v = run_json(chainacc().current_dir(root()).args([
        "fk",
        "robots/rrr.urdf",
        "--joints",
        "0.1,0.2,0.3",
        "--json",
    ]));
    let validator = jsonschema::validator_for(&schema("fk")).unwrap();
    assert!(validator.is_valid(&v));
    let mut missing = v.clone();
    missing.as_object_mut().unwrap().remove("position_m");
    assert!(!validator.is_valid(&missing));
    let mut added = v.clone();
    added["new_key"] = 1.into();
    assert!(!validator.is_valid(&added));
    let mut old = v;
    old["schema_version"] = "0.9.0".into();
    assert!(!validator.is_valid(&old));
}
