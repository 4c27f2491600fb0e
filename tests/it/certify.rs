//! Tolerances that really hold, at the paper's point: the certified (whole-box) tolerances of the
//! reference sheet, and the proven bound against an independent grid search.

use chainacc::tolerance::Row;
use chainacc::tolerance::certify::certify;
use chainacc::tolerance::worst_case::{
    ErrorMeasure, WorstCaseOptions, bounds, sampled_error, worst_case,
};
use chainacc::{Chain, fk};

use crate::common;
use common::fixtures::{paper_allowed, rad, rrr_chain};

/// The paper's branch at P0 to full precision (deg, from the reference sheet).
fn p0_branch() -> Vec<f64> {
    rad(&[15.1231482367968, 36.939667563257885, -78.6790491065711])
}

#[test]
fn certified_tolerances_match_the_reference_sheet() {
    // "The largest equal tolerance that holds at all eight corners (bisection): x 0.259122 deg,
    // y 0.512258 deg, z 0.321482 deg."
    let c = certify(
        &rrr_chain(),
        &p0_branch(),
        &[1.0; 3],
        &paper_allowed(),
        &Default::default(),
    );
    let expected = [0.259122, 0.512258, 0.321482];
    let first = [0.2593679, 0.5176329, 0.3215568];
    for a in 0..3 {
        let s = c.axes[a].sampled.to_degrees();
        assert!((s - expected[a]).abs() < 1e-5, "axis {a}: {s}");
        assert!((c.axes[a].first_order.to_degrees() - first[a]).abs() < 1e-6);
        // The proven tolerance is smaller than the sampled one, but not by much.
        assert!(c.axes[a].proven <= c.axes[a].sampled);
        assert!(c.axes[a].proven > 0.9 * c.axes[a].sampled);
    }
    // All axes at once: x limits, as in first order.
    assert!((c.all.sampled - c.axes[0].sampled).abs() < 1e-12);
    assert!(
        c.all.proven
            <= c.axes
                .iter()
                .map(|a| a.proven)
                .fold(f64::INFINITY, f64::min)
                + 1e-15
    );
}

/// The largest |d a| over a regular grid of the box, the reference sheet's independent check.
fn grid_max(chain: &Chain, q: &[f64], dq: &[f64], axis: usize, k: usize) -> f64 {
    let p0 = fk::tool_point(chain, q)[axis];
    let mut worst: f64 = 0.0;
    for i in 0..k {
        for j in 0..k {
            for l in 0..k {
                let u = |m: usize| -1.0 + 2.0 * m as f64 / (k - 1) as f64;
                let qq = [
                    q[0] + u(i) * dq[0],
                    q[1] + u(j) * dq[1],
                    q[2] + u(l) * dq[2],
                ];
                worst = worst.max((fk::tool_point(chain, &qq)[axis] - p0).abs());
            }
        }
    }
    worst
}

#[test]
fn whole_box_worst_case_agrees_with_a_grid_and_stays_below_the_bound() {
    let chain = rrr_chain();
    let q = p0_branch();
    let c = certify(&chain, &q, &[1.0; 3], &paper_allowed(), &Default::default());
    for a in 0..3 {
        let dq = [c.axes[a].sampled; 3];
        let (sampled, _, at_corner) = sampled_error(
            &chain,
            &q,
            &dq,
            ErrorMeasure::Row(Row::POSITION[a]),
            &WorstCaseOptions::default(),
        );
        let grid = grid_max(&chain, &q, &dq, a, 21);
        // "A 21^3 grid over the box finds no worse point than the corners for these sizes."
        assert!(
            grid <= sampled + 1e-15,
            "axis {a}: grid {grid} > sampled {sampled}"
        );
        assert!(at_corner);
        // At the certified size the worst case just fits.
        assert!(
            sampled <= paper_allowed().values()[a]
                && sampled > paper_allowed().values()[a] * (1.0 - 1e-8)
        );
        let b = bounds(&chain, &q, &dq);
        assert!(b.row(Row::POSITION[a]) >= sampled);
    }
}

#[test]
fn an_interior_maximum_is_found_where_corners_miss_it() {
    // With joint 1 alone moving by up to 170 deg, P swings round the z axis on a circle: the
    // largest x error and the largest distance lie inside the box or on its edge, not only at
    // its two corners. Compare with a fine scan of the one free joint.
    let chain = rrr_chain();
    let q = p0_branch();
    let dq = [170f64.to_radians(), 0.0, 0.0];
    let w = worst_case(
        &chain,
        &q,
        &dq,
        &Row::POSITION,
        &WorstCaseOptions::default(),
    );
    let e = &w.euclidean;
    let p0 = fk::tool_point(&chain, &q);
    let scan = (0..=3400)
        .map(|k| {
            let d = -dq[0] + 2.0 * dq[0] * k as f64 / 3400.0;
            (fk::tool_point(&chain, &[q[0] + d, q[1], q[2]]) - p0).norm()
        })
        .fold(0.0f64, f64::max);
    assert!((e.sampled - scan).abs() < 1e-9, "{} vs {scan}", e.sampled);
    // x(d) is a sinusoid in d whose extreme lies strictly inside the box.
    let x = &w.axes[0];
    let xscan = (0..=3400)
        .map(|k| {
            let d = -dq[0] + 2.0 * dq[0] * k as f64 / 3400.0;
            (fk::tool_point(&chain, &[q[0] + d, q[1], q[2]]) - p0)[0].abs()
        })
        .fold(0.0f64, f64::max);
    assert!(x.sampled >= xscan - 1e-12, "{} vs {xscan}", x.sampled);
    assert!(
        !x.at_corner,
        "the x maximum lies inside the box: {:?}",
        x.at
    );
    assert!(x.bound >= x.sampled);
}

#[test]
fn monte_carlo_yield_is_one_at_the_certified_z_tolerance_and_below_at_first_order() {
    use chainacc::tolerance::yield_mc::{Distribution, YieldOptions, yield_estimate};
    let chain = rrr_chain();
    let q = p0_branch();
    let c = certify(&chain, &q, &[1.0; 3], &paper_allowed(), &Default::default());
    let run = |tol: f64, distribution: Distribution| {
        let opts = YieldOptions {
            samples: 20_000,
            seed: 7,
            distribution,
        };
        yield_estimate(&chain, &q, &[tol; 3], &paper_allowed(), &opts)
    };
    // Full-size offsets (each joint at -dq or +dq): the first-order z tolerance fails at two of
    // the eight corners, so about a quarter of the samples fall outside; the certified one never.
    let first = run(c.axes[2].first_order, Distribution::Corners);
    assert!(first.within[2] < 1.0);
    assert!((first.within[2] - 0.75).abs() < 0.02, "{}", first.within[2]);
    let certified = run(c.axes[2].sampled, Distribution::Corners);
    assert_eq!(certified.within[2], 1.0);
    // Uniform errors inside the certified box never leave the limits either.
    let uniform = run(c.axes[2].sampled, Distribution::Uniform);
    assert_eq!(uniform.within[2], 1.0);
    // The largest sampled |dz| never exceeds the proven bound.
    let b = bounds(&chain, &q, &[c.axes[2].sampled; 3]);
    let dz = uniform
        .percentiles
        .iter()
        .find(|p| p.measure == "|dz|")
        .unwrap();
    assert!(dz.max <= b.row(Row::Z));
}

#[test]
fn the_bundled_analysis_names_the_most_tolerant_branch() {
    let cfg = chainacc::config::LoadedConfig::bundled().unwrap();
    let a = cfg.analyze().unwrap();
    let p = &a.points[0];
    assert_eq!(p.branch_table.len(), 4);
    // The best branch has the largest all-axes equal-errors tolerance, computed independently here.
    let jp_tol = |q: &[f64]| {
        let jt = chainacc::jacobian::tool(&rrr_chain(), q);
        let t = chainacc::tolerance::joint_tolerances(
            &rrr_chain(),
            &jt,
            &paper_allowed(),
            chainacc::tolerance::Method::EqualErrors,
            None,
        )
        .unwrap();
        t.combined[0].value().unwrap()
    };
    let best = p.best_branch.unwrap();
    for b in &p.branches {
        assert!(jp_tol(&b.q) <= jp_tol(&p.branches[best].q) + 1e-15);
    }
    // Along AB every branch is tried; the ones that wrap past the joint limits are reported.
    let ab = &a.trajectories[0];
    assert_eq!(ab.branch_table.len(), 4);
    assert!(ab.branch_table.iter().any(|b| b.failed.is_none()));
    let best = ab.best_branch.unwrap();
    assert!(ab.branch_table[best].failed.is_none());
    // The analysed (seeded) branch's smallest tolerance along AB equals the smallest of its samples.
    let smallest = ab
        .samples
        .iter()
        .map(|s| s.tolerances[0].combined[0].value().unwrap())
        .fold(f64::INFINITY, f64::min);
    let seeded = ab
        .branch_table
        .iter()
        .find(|b| chainacc::ik::same_branch(&rrr_chain(), &b.q, &ab.samples[0].q, 1e-6))
        .unwrap();
    assert!((seeded.combined[0][0].value().unwrap() - smallest).abs() < 1e-12);
    // Certified values sit beside the first-order ones at every sample; along AB the first-order
    // equal errors fail somewhere in the box, so the whole-box scale is at most 1.
    for s in &ab.samples {
        let cert = s.certified[0].as_ref().unwrap();
        assert!(cert.all.sampled <= 1.0 + 1e-9, "scale {}", cert.all.sampled);
        assert!(cert.all.proven <= cert.all.sampled);
    }
}
