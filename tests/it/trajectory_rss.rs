//! The per-sample RSS of the velocity and acceleration errors along a timed trajectory (issue
//! 11): on the bundled R-R-R config, with joint-rate and joint-acceleration errors added, every
//! sample's `velocity_rss` and `acceleration_rss` against an RSS built independently of
//! `E_va`: each error's contribution `E_j e_j` as the central difference of the actual motion
//! (the chain rebuilt with that error alone scaled by `+-h`), summed in quadrature. The
//! `<name>_motion_errors.csv` columns are checked to carry the same numbers.

use chainacc::config::{LoadedConfig, Source};
use chainacc::errors::motion::{RateErrors, Vector12, actual_motion, motion_vector};

use crate::common;
use common::fixtures::repo;

/// configs/rrr.yaml with a joint-rate and a joint-acceleration error added to its parameters.
fn config() -> LoadedConfig {
    let path = repo("configs/rrr.yaml");
    let text = std::fs::read_to_string(&path).unwrap();
    let text = text.replacen(
        "  parameters:\n",
        "  parameters:\n    joint1.qd: 0.01 deg/s\n    joint2.qdd: 0.1 deg/s^2\n",
        1,
    );
    assert!(text.contains("joint2.qdd"), "the parameters section moved");
    LoadedConfig::parse(text, Source::File(path)).unwrap()
}

#[test]
fn per_sample_rss_is_the_quadrature_sum_of_the_finite_difference_contributions() {
    let cfg = config();
    let (chain, settings) = cfg.resolve().unwrap();
    let a = chainacc::analysis::run(&chain, &settings).unwrap();
    let g = settings.geometric.as_ref().expect("geometric_errors:");
    assert!(g.rates.qd.iter().any(|&v| v != 0.0) && g.rates.qdd.iter().any(|&v| v != 0.0));
    let n = chain.dof();
    let h = 1e-4;
    let mut checked = 0;
    for t in &a.trajectories {
        let csv = chainacc::report::motion_errors::trajectory_csv(t)
            .unwrap()
            .expect("a motion-errors CSV");
        let csv = String::from_utf8(csv).unwrap();
        let mut lines = csv.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let rows: Vec<Vec<f64>> = lines
            .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
            .collect();
        assert_eq!(
            rows.len(),
            t.samples.len(),
            "{}: one row per sample",
            t.name
        );
        let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
        let rss_cols: Vec<usize> = ["dvx_m/s", "dwx_rad/s", "dax_m/s^2", "dalphax_rad/s^2"]
            .iter()
            .map(|c| col(&format!("rss_{c}")))
            .collect();
        for (k, s) in t.samples.iter().enumerate().step_by(7) {
            let (m, e) = (
                s.motion.as_ref().unwrap(),
                s.motion_errors.as_ref().unwrap(),
            );
            // The contributions: one parameter at a time, then one rate error at a time.
            let motion = |values: Vec<f64>, rates: &RateErrors| -> Vector12 {
                let set = g.set.with_new_values(values);
                motion_vector(&actual_motion(&g.model, &set, rates, &s.q, &m.qd, &m.qdd).unwrap())
            };
            let mut sum = Vector12::zeros();
            let zeros = RateErrors::zeros(n);
            for j in 0..g.set.len() {
                let at = |x: f64| {
                    let mut v = vec![0.0; g.set.len()];
                    v[j] = x * g.set.values[j];
                    motion(v, &zeros)
                };
                sum += ((at(h) - at(-h)) / (2.0 * h)).map(|c| c * c);
            }
            for j in 0..n {
                for order in [1, 2] {
                    let given = if order == 1 {
                        g.rates.qd[j]
                    } else {
                        g.rates.qdd[j]
                    };
                    if given == 0.0 {
                        continue;
                    }
                    let at = |x: f64| {
                        let mut r = RateErrors::zeros(n);
                        let slot = if order == 1 { &mut r.qd } else { &mut r.qdd };
                        slot[j] = x * given;
                        motion(vec![0.0; g.set.len()], &r)
                    };
                    sum += ((at(h) - at(-h)) / (2.0 * h)).map(|c| c * c);
                }
            }
            let expected = sum.map(f64::sqrt);
            let ours: Vec<f64> = [e.velocity_rss, e.acceleration_rss]
                .iter()
                .flat_map(|p| {
                    p.linear
                        .iter()
                        .chain(&p.angular)
                        .copied()
                        .collect::<Vec<_>>()
                })
                .collect();
            let scale = expected.amax().max(1e-12);
            for i in 0..12 {
                let gap = (ours[i] - expected[i]).abs();
                assert!(
                    gap <= 1e-6 * scale,
                    "{} sample {k} row {i}: RSS {} vs finite differences {} (gap {gap:.2e})",
                    t.name,
                    ours[i],
                    expected[i]
                );
                // The CSV holds the same number (rows of 3: v, w, a, alpha).
                let c = rss_cols[i / 3] + i % 3;
                let cell = rows[k][c];
                assert!(
                    (cell - ours[i]).abs() <= 1e-12 * scale,
                    "{} sample {k}: CSV {} = {cell} vs {}",
                    t.name,
                    header[c],
                    ours[i]
                );
            }
            // RSS never exceeds the worst case, per axis.
            for (rss, worst) in [
                (e.velocity_rss, e.velocity_worst_case),
                (e.acceleration_rss, e.acceleration_worst_case),
            ] {
                for (r, w) in rss
                    .linear
                    .iter()
                    .chain(&rss.angular)
                    .zip(worst.linear.iter().chain(&worst.angular))
                {
                    assert!(
                        *r <= w * (1.0 + 1e-12) + 1e-18,
                        "RSS {r} above worst case {w}"
                    );
                }
            }
            checked += 1;
        }
    }
    assert!(checked >= 9, "only {checked} samples checked");
}
