//! Monte Carlo yield (src/yield_mc.rs): reproducibility across seeds and thread counts, bounds from
//! the corner tables, and the first-order (linear) regime for tiny errors.

use chainacc::tolerance::yield_mc::{
    Distribution, MAX_SAMPLES, YieldOptions, YieldReport, yield_estimate,
};
use chainacc::tolerance::{Allowed, Row};
use chainacc::{Error, fk, jacobian, tolerance::verify};

use crate::common;
use common::fixtures::{DA, paper_allowed, rrr, ur5};

fn opts(samples: usize, seed: u64, distribution: Distribution) -> YieldOptions {
    YieldOptions {
        samples,
        seed,
        distribution,
    }
}

fn in_pool(threads: usize, f: impl FnOnce() -> YieldReport + Send) -> YieldReport {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(f)
}

#[test]
fn same_seed_same_report_whatever_the_thread_count() {
    let (chain, q) = ur5();
    let dq = [2e-3; 6];
    for dist in [
        Distribution::Uniform,
        Distribution::Normal {
            sigma: vec![1e-3; 6],
        },
    ] {
        // Not a multiple of the chunk size, so the last chunk is short.
        let o = opts(20_001, 42, dist);
        let base = yield_estimate(&chain, &q, &dq, &paper_allowed(), &o);
        assert_eq!(base, yield_estimate(&chain, &q, &dq, &paper_allowed(), &o));
        for threads in [1, 2, 3, 7] {
            let r = in_pool(threads, || {
                yield_estimate(&chain, &q, &dq, &paper_allowed(), &o)
            });
            assert_eq!(r, base, "{threads} threads");
        }
        let other = yield_estimate(
            &chain,
            &q,
            &dq,
            &paper_allowed(),
            &YieldOptions { seed: 43, ..o },
        );
        assert_ne!(other.percentiles, base.percentiles);
        // Fractions and counts agree.
        assert_eq!(base.samples, 20_001);
        assert_eq!(base.within_all, base.inside_all_count as f64 / 20_001.0);
        for a in 0..3 {
            assert!(base.inside_all_count <= base.inside_count[a]);
        }
        // Percentiles ascend.
        for p in &base.percentiles {
            assert!(p.values().windows(2).all(|w| w[0] <= w[1]), "{p:?}");
        }
    }
}

#[test]
fn uniform_samples_stay_within_the_corner_bound() {
    // The paper's point with the equal-errors z tolerance on every joint (Table 3): two corners
    // fail in z. The sampled |dz| can come close to the worst corner but not exceed it by more than
    // second order terms.
    let (chain, q) = rrr();
    let dq = vec![0.3215568f64.to_radians(); 3];
    let r = yield_estimate(
        &chain,
        &q,
        &dq,
        &paper_allowed(),
        &opts(20_000, 1, Distribution::Uniform),
    );
    assert_eq!(r.within_joint_box, 1.0);
    let p0 = fk::tool_point(&chain, &q);
    assert_eq!(r.nominal, [p0.x, p0.y, p0.z]);
    // Second-order bound: |p(q + e) - p(q) - J e| <= R (sum |e_j|)^2 / 2, R the largest distance
    // from a joint axis to the tool point (3 m is generous for links of 1 m). The worst corner's
    // first-order part is sum_j |J_aj| dq_j, the largest over the box, so the sampled maximum
    // exceeds the corners' by at most R (sum dq)^2.
    let sum_dq: f64 = dq.iter().sum();
    let margin = 3.0 * sum_dq * sum_dq;
    for (axis, da) in DA.into_iter().enumerate() {
        let table = verify::corner_table(&chain, &q, &dq, Row::POSITION[axis], da).unwrap();
        let corner_max = table
            .corners
            .iter()
            .map(|c| (c.value - table.nominal).abs())
            .fold(0.0, f64::max);
        let sampled = r.percentiles[axis].max;
        assert!(
            sampled <= corner_max + margin,
            "axis {axis}: sampled max {sampled} > corner max {corner_max} + {margin}"
        );
        // 20 000 samples of a 3-joint box reach 80 % of the worst corner.
        assert!(
            sampled >= 0.8 * corner_max,
            "axis {axis}: {sampled} vs {corner_max}"
        );
        if axis == 2 {
            assert_eq!(table.outside, 2);
        }
    }
    // The first-order bound of eq. 16 holds with equality for z: every sample's first-order |dz|
    // is at most da_z, so only second-order terms can push a sample out.
    let jp = jacobian::point(&chain, &q);
    let first_order: f64 = (0..3).map(|j| jp[(2, j)].abs() * dq[j]).sum();
    assert!((first_order - DA[2]).abs() < 1e-8, "{first_order}");
    assert!(r.percentiles[2].max <= DA[2] + margin);
    // The Euclidean error is at least each axis error.
    for k in 0..3 {
        assert!(r.percentiles[3].max >= r.percentiles[k].max);
    }
}

#[test]
fn tiny_uniform_errors_are_all_inside() {
    let (chain, q) = rrr();
    let r = yield_estimate(
        &chain,
        &q,
        &[1e-6; 3],
        &paper_allowed(),
        &opts(20_000, 9, Distribution::Uniform),
    );
    assert_eq!(r.within, [1.0; 3]);
    assert_eq!(r.within_all, 1.0);
    assert_eq!(r.inside_all_count, 20_000);
    // |d| <= sum_j |J_j| dq_j, to first order.
    let jp = jacobian::point(&chain, &q);
    let bound: f64 = (0..3).map(|j| jp.column(j).norm() * 1e-6).sum();
    assert!(r.percentiles[3].max <= bound * (1.0 + 1e-3));
}

#[test]
fn tiny_normal_errors_scale_linearly() {
    // In the first-order regime d = J e with e ~ N(0, diag(sigma^2)), so d_x is normal with
    // sd_x = sqrt(sum_j (J_xj sigma_j)^2) and the percentiles of |d_x| are those of |N(0, sd_x)|:
    // p50 = 0.6745 sd, p90 = 1.6449 sd, p95 = 1.9600 sd, p99 = 2.5758 sd.
    let (chain, q) = ur5();
    let sigma = [1e-6, 2e-6, 1e-6, 3e-6, 1e-6, 2e-6];
    let jp = jacobian::point(&chain, &q);
    let run = |scale: f64| {
        let s: Vec<f64> = sigma.iter().map(|v| v * scale).collect();
        yield_estimate(
            &chain,
            &q,
            &[0.0; 6],
            &paper_allowed(),
            &opts(100_000, 5, Distribution::Normal { sigma: s }),
        )
    };
    let r = run(1.0);
    assert_eq!(r.within_all, 1.0);
    assert_eq!(r.distribution, "normal");
    assert_eq!(
        r.within_joint_box, 0.0,
        "no sample lands exactly on zero errors"
    );
    let quantiles = [(0, 0.674_49), (1, 1.644_85), (2, 1.959_96), (3, 2.575_83)];
    for axis in 0..3 {
        let sd = (0..6)
            .map(|j| (jp[(axis, j)] * sigma[j]).powi(2))
            .sum::<f64>()
            .sqrt();
        let p = r.percentiles[axis].values();
        for (k, z) in quantiles {
            let want = z * sd;
            assert!(
                (p[k] - want).abs() < 0.02 * want,
                "axis {axis} percentile {k}: {} vs {want}",
                p[k]
            );
        }
    }
    // Doubling sigma doubles every percentile (same seed: the same standard normals), up to
    // second-order terms of relative size ~ sigma.
    let r2 = run(2.0);
    for (a, b) in r.percentiles.iter().zip(&r2.percentiles) {
        for (x, y) in a.values().iter().zip(b.values()) {
            assert!((y - 2.0 * x).abs() < 1e-4 * y, "{} {x} {y}", a.measure);
        }
    }
}

#[test]
fn normal_samples_are_counted_against_the_box() {
    // Box of +/- 1 sigma on every joint of a 3-joint chain: 0.6827^3 = 0.318 of the samples.
    let (chain, q) = rrr();
    let s = 1e-3;
    let r = yield_estimate(
        &chain,
        &q,
        &[s; 3],
        &paper_allowed(),
        &opts(20_000, 3, Distribution::Normal { sigma: vec![s; 3] }),
    );
    let p = 0.682_689_5f64.powi(3);
    assert!(
        (r.within_joint_box - p).abs() < 4.0 * r.standard_error(p),
        "{} vs {p}",
        r.within_joint_box
    );
}

/// The kernel trusts its input; the entry points validate it once: the allowed errors when they
/// are built, the sample count and the spreads when the settings of an analysis are checked.
#[test]
fn bad_input_is_rejected_at_the_entry() {
    let (chain, q) = rrr();
    let o = YieldOptions::default();
    assert_eq!(o.samples, 100_000);
    assert_eq!(o.seed, 1);
    assert_eq!(o.distribution, Distribution::Uniform);
    assert!(matches!(
        Allowed::new(0.0075, 0.0, 0.0125),
        Err(Error::InvalidInput(_))
    ));
    assert!(matches!(
        Allowed::new(0.0075, f64::NAN, 0.0125),
        Err(Error::InvalidInput(_))
    ));
    let settings = |mc: YieldOptions| {
        let cfg = chainacc::config::LoadedConfig::bundled().unwrap();
        let (_, mut s) = cfg.resolve().unwrap();
        s.monte_carlo = Some(mc);
        s
    };
    let bad = |mc: YieldOptions| {
        let e = settings(mc).check(&chain).unwrap_err();
        assert!(matches!(e, Error::InvalidInput(_)), "{e}");
        e.to_string()
    };
    for samples in [0, MAX_SAMPLES + 1] {
        let m = bad(YieldOptions {
            samples,
            ..Default::default()
        });
        assert!(m.contains("monte_carlo.samples"), "{m}");
    }
    for sigma in [
        vec![1e-3; 2],
        vec![1e-3, -1.0, 1e-3],
        vec![1e-3, f64::INFINITY, 1e-3],
    ] {
        let m = bad(opts(10, 1, Distribution::Normal { sigma }));
        assert!(m.contains("monte_carlo.sigma"), "{m}");
    }
    assert!(
        settings(opts(10, 1, Distribution::Uniform))
            .check(&chain)
            .is_ok()
    );
    // One sample works, and its percentiles are all the same value.
    let r = yield_estimate(
        &chain,
        &q,
        &[1e-3; 3],
        &paper_allowed(),
        &opts(1, 1, Distribution::Uniform),
    );
    for p in &r.percentiles {
        assert!(p.values().iter().all(|v| *v == p.max));
    }
}
