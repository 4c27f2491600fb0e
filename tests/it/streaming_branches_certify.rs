//! Long trajectories with `all_branches` or `certify` (`chainacc::analysis::stream`).
//!
//! - `all_branches`: every branch of the first sample is followed block by block. Against each
//!   branch followed along the whole path at once (`trajectory::follow`) with its allowed errors
//!   computed sample by sample (`tolerance::joint_tolerances`): a branch reported followed has
//!   exactly those smallest values, a branch reported lost really jumps by more than
//!   `LARGE_STEP` first between the samples named.
//! - `certify`: each sample certified in its block. Every kept sample's certificate is the one
//!   `tolerance::certify` gives for the allowed errors the kernels find at its joint values, and
//!   its CSV row holds it; every whole-box column (the figure's dotted curves) has its extremes,
//!   over the path and in each of the figure's stretches, at a kept sample. Where no limited row
//!   constrains a joint there is no certificate: the columns are there, empty.

use crate::common;
use chainacc::analysis::path_stats::LARGE_STEP;
use chainacc::config::{LoadedConfig, Source};
use chainacc::kinematics::trajectory::{self, BranchChoice, PathPoint};
use chainacc::tolerance::certify::{CertifyOptions, certify};
use chainacc::tolerance::{self, JointTolerance};
use common::stream::{assert_near, column, table};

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
    let b = common::stream::write(&cfg, samples, samples / 4);
    let streamed = b.trajectory();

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
    // The best branch allows the largest box by the first method.
    let best = streamed.best_branch.expect("a best branch");
    let volume = |i: usize| streamed.branch_table[i].log_volume[0].unwrap_or(f64::NEG_INFINITY);
    assert!(
        streamed
            .branch_table
            .iter()
            .all(|b| b.failed.is_some() || volume(b.branch) <= volume(best))
    );
}

#[test]
fn a_long_certified_trajectory_keeps_the_certificates_of_its_samples() {
    // Certifying costs milliseconds a sample: a short line, one method.
    let samples = 1_250;
    let cfg = rrr(
        PAPER_ALLOWED,
        "[equal-errors]",
        "certify: true\n",
        "",
        samples,
    );
    let b = common::stream::write(&cfg, samples, samples);
    let t = b.trajectory();
    let (header, rows) = table(&b.read("AB.csv"));
    assert_eq!(rows.len(), samples);

    // Every kept sample's certificate: the one of the allowed errors the kernels find there; its
    // row's whole-box and proven columns hold it (to the digits printed).
    for s in &t.samples {
        let jt = chainacc::jacobian::tool(&b.chain, &s.q);
        let tol = tolerance::joint_tolerances(
            &b.chain,
            &jt,
            &b.settings.allowed,
            b.settings.methods[0],
            None,
        )
        .unwrap();
        let shape: Vec<f64> = tol.combined.iter().map(|t| t.value().unwrap()).collect();
        let expected = certify(
            &b.chain,
            &s.q,
            &shape,
            &b.settings.allowed,
            &CertifyOptions::default(),
        );
        let got = s.certified[0].as_ref().expect("a certificate");
        common::compare::assert_close(&got.shape, &expected.shape, 1e-12, "shape");
        for (g, e) in got
            .axes
            .iter()
            .chain([&got.all])
            .zip(expected.axes.iter().chain([&expected.all]))
        {
            assert_near(g.first_order, e.first_order, 1e-12, 1e-12, "first order");
            assert_near(g.sampled, e.sampled, 1e-12, 1e-12, "whole box");
            assert_near(g.proven, e.proven, 1e-12, 1e-12, "proven");
        }
        let row = &rows[s.index];
        for (a, scales) in ["x", "y", "z", "all"]
            .iter()
            .zip(expected.axes.iter().chain([&expected.all]))
        {
            for (j, w) in expected.shape.iter().enumerate() {
                let c = column(
                    &header,
                    &format!("wholebox_equal-errors_{a}_joint{}_deg", j + 1),
                );
                let cell: f64 = row[c].parse().unwrap();
                assert!(
                    (cell - (scales.sampled * w).to_degrees()).abs() <= 0.6e-7,
                    "{}",
                    header[c]
                );
            }
        }
    }

    // Every whole-box column has its extremes at a kept row, overall and in each stretch.
    let plotted: Vec<usize> = (0..header.len())
        .filter(|&c| header[c].starts_with("wholebox_"))
        .collect();
    assert_eq!(plotted.len(), 4 * 3, "{header:?}");
    common::stream::stretch_extremes_kept(&header, &rows, &plotted, &b.kept());
    // The summary's whole-box table comes from the kept samples.
    let text = chainacc::report::summary(&b.written.analysis, "x");
    assert!(text.lines().any(|l| l.contains("whole")));
    assert!(
        b.written
            .files
            .iter()
            .any(|(n, _)| n == "AB_tolerances.svg")
    );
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
    let b = common::stream::write(&cfg, samples, samples);
    assert!(b.trajectory().samples.iter().all(|s| s.certified == [None]));
    let (header, rows) = table(&b.read("AB.csv"));
    assert_eq!(rows.len(), samples);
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
