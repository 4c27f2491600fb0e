//! Long trajectories with `all_branches` or `certify`, streamed (`chainacc::analysis::stream`).
//!
//! - `all_branches`: every branch of the first sample is followed block by block. Against the
//!   in-memory analysis (the same table), and independently against each branch followed along
//!   the whole path at once (`trajectory::follow`) with its allowed errors computed sample by
//!   sample: a branch reported followed has exactly those smallest values, a branch reported lost
//!   really jumps by more than `LARGE_STEP` first between the samples named.
//! - `certify`: each sample certified in its block. The CSV (with its whole-box and proven
//!   columns) is byte for byte the in-memory one, every kept sample is the in-memory sample, and
//!   every whole-box column (the figure's dotted curves) has its extremes, over the path and in
//!   each of the figure's stretches, at a kept sample. Where no limited row constrains a joint
//!   there is no certificate: the columns are there, empty.

use crate::common;
use chainacc::analysis;
use chainacc::analysis::branches::LARGE_STEP;
use chainacc::config::{LoadedConfig, Source};
use chainacc::kinematics::trajectory::{self, BranchChoice, PathPoint};
use chainacc::report;
use chainacc::tolerance::{self, JointTolerance};

/// An R-R-R line (the bundled AB) of `samples` samples, with `extra` trajectory keys and the
/// `allowed:` and `methods:` given.
fn rrr(allowed: &str, methods: &str, top: &str, extra: &str, samples: usize) -> LoadedConfig {
    let yaml = format!(
        "robot: {{ urdf: {}/robots/rrr.urdf }}\n\
         allowed: {allowed}\n\
         methods: {methods}\n\
         {top}\
         trajectories:\n  - name: AB\n    \
         line: {{ from: [-0.5, 1.5, 1.5], to: [0.0, 1.5, 1.5] }}\n    \
         seed: [\"15 deg\", \"37 deg\", \"-79 deg\"]\n    \
         samples: {samples}\n{extra}",
        env!("CARGO_MANIFEST_DIR"),
    );
    LoadedConfig::parse(yaml, Source::File("streaming_branches_certify.yaml".into()))
        .expect("config")
}

const PAPER_ALLOWED: &str = "{ x: 7.5 mm, y: 7.5 mm, z: 12.5 mm }";

/// The one trajectory of `cfg` streamed (as `chainacc analyze`) and held in memory, its CSV as
/// streamed, and the in-memory output files; the CSV must be byte for byte the in-memory one.
struct Both {
    held: common::stream::StreamedAndHeld,
    csv: Vec<u8>,
    in_memory: Vec<(String, Vec<u8>)>,
}

fn both(cfg: &LoadedConfig, samples: usize) -> Both {
    // Certified samples keep many more samples (each whole-box curve's extremes too).
    let held = common::stream::stream_and_hold_keeping(cfg, samples, samples);
    let in_memory = report::output_files(&held.whole(), "x", &cfg.text).unwrap();
    let csv = std::fs::read(held.dir.path().join("AB.csv")).unwrap();
    assert!(
        csv == in_memory.iter().find(|(n, _)| n == "AB.csv").unwrap().1,
        "the streamed CSV differs from the in-memory one"
    );
    Both {
        held,
        csv,
        in_memory,
    }
}

#[test]
fn all_branches_streams_and_follows_every_branch_as_the_whole_path_does() {
    let samples = 20_000;
    let cfg = rrr(
        PAPER_ALLOWED,
        "[equal-errors, equal-effects]",
        "",
        "    all_branches: true\n",
        samples,
    );
    let b = both(&cfg, samples).held;
    let streamed = b.streamed();
    let json = |t: &analysis::TrajectoryAnalysis| serde_json::to_value(&t.branch_table).unwrap();
    assert_eq!(json(streamed), json(&b.full));
    assert_eq!(streamed.best_branch, b.full.best_branch);
    common::stream::kept_samples_equal(streamed, &b.full, |_| true);

    // Independently: each branch followed along the whole path at once.
    let spec = &b.settings.trajectories[0];
    let targets: Vec<nalgebra::Vector3<f64>> = trajectory::sample(&spec.path, samples)
        .unwrap()
        .iter()
        .map(|w| match &w.at {
            PathPoint::Position(p) => *p,
            PathPoint::Joints(_) => unreachable!("a line"),
        })
        .collect();
    let (mut followed, mut lost) = (0, 0);
    for branch in &streamed.branch_table {
        let path = trajectory::follow(
            &b.chain,
            &targets,
            &BranchChoice::Seed(branch.q.clone()),
            &b.settings.ik,
        )
        .unwrap();
        // The first step of some joint by more than LARGE_STEP.
        let first_jump = path.windows(2).position(|w| {
            w[0].q
                .iter()
                .zip(&w[1].q)
                .any(|(a, c)| (c - a).abs() > LARGE_STEP)
        });
        match &branch.failed {
            Some(why) => {
                lost += 1;
                let k = first_jump.expect("a lost branch jumps");
                assert!(
                    why.contains(&format!("between samples {k} and {}", k + 1)),
                    "branch {}: {why}, first jump at {k}",
                    branch.branch
                );
            }
            None => {
                followed += 1;
                assert_eq!(first_jump, None, "branch {}", branch.branch);
                assert_eq!(path[0].q, branch.q);
                assert_eq!(branch.within_limits, path.iter().all(|s| s.within_limits));
                for (mi, &m) in b.settings.methods.iter().enumerate() {
                    let mut smallest = vec![JointTolerance::Unconstrained; 3];
                    for s in &path {
                        let jt = chainacc::jacobian::tool(&b.chain, &s.q);
                        let t = tolerance::joint_tolerances(
                            &b.chain,
                            &jt,
                            &b.settings.allowed,
                            m,
                            None,
                        )
                        .unwrap();
                        for (acc, &v) in smallest.iter_mut().zip(t.combined.iter()) {
                            *acc = acc.min(v);
                        }
                    }
                    assert_eq!(branch.combined[mi], smallest, "branch {}", branch.branch);
                }
            }
        }
    }
    // The bundled AB: two branches wrap past +/-180 deg, two are followed to the end.
    assert_eq!((followed, lost), (2, 2));
}

#[test]
fn a_certified_trajectory_streams_as_it_runs_in_memory() {
    // Certifying costs milliseconds a sample: a short line, one method.
    let samples = 1_250;
    let cfg = rrr(
        PAPER_ALLOWED,
        "[equal-errors]",
        "certify: true\n",
        "",
        samples,
    );
    let b = both(&cfg, samples);
    let streamed = b.held.streamed();
    let kept = common::stream::kept_samples_equal(streamed, &b.held.full, |s| {
        s.certified.len() == 1 && s.certified[0].is_some()
    });

    // Every whole-box column has its extremes at a kept row, overall and in each stretch.
    let (header, rows) = common::stream::table(&b.csv);
    assert_eq!(rows.len(), samples);
    let plotted: Vec<usize> = (0..header.len())
        .filter(|&c| header[c].starts_with("wholebox_"))
        .collect();
    assert_eq!(plotted.len(), 4 * 3, "{header:?}");
    common::stream::stretch_extremes_kept(&header, &rows, &plotted, &kept);
    // The summary's whole-box table and note come from the kept samples: the same text.
    let whole_box = |text: &str| {
        text.lines()
            .filter(|l| l.contains("whole"))
            .map(String::from)
            .collect::<Vec<_>>()
    };
    let text = report::summary(&b.held.written.analysis, "x");
    assert!(!whole_box(&text).is_empty());
    assert_eq!(
        whole_box(&text),
        whole_box(&report::summary(&b.held.whole(), "x"))
    );
    assert!(b.in_memory.iter().any(|(n, _)| n == "AB_tolerances.svg"));
}

#[test]
fn without_a_certificate_the_certified_columns_are_empty() {
    // Only z limited: joint 1 (about z) does not move the tool point along z, so equal effects
    // leave it unconstrained and no sample has a certificate.
    let samples = 1_100;
    let cfg = rrr(
        "{ z: 12.5 mm }",
        "[equal-effects]",
        "certify: true\n",
        "",
        samples,
    );
    let b = both(&cfg, samples);
    assert!(b.held.full.samples.iter().all(|s| s.certified == [None]));
    let (header, rows) = common::stream::table(&b.csv);
    let certified: Vec<usize> = (0..header.len())
        .filter(|&c| header[c].starts_with("wholebox_") || header[c].starts_with("proven_"))
        .collect();
    // Whole-box and proven, for rows z and all, for three joints.
    assert_eq!(certified.len(), 2 * 2 * 3, "{header:?}");
    for row in &rows {
        assert_eq!(row.len(), header.len());
        assert!(certified.iter().all(|&c| row[c].is_empty()));
    }
}
