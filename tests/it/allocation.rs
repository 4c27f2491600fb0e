//! Tolerance allocation (src/allocation.rs), checked independently of the solver: feasibility from
//! the Jacobian itself, the optimality (KKT) conditions, a closed form for one row, and feasible
//! perturbations that never increase the log-volume.

use chainacc::tolerance::allocation::{
    Allocation, Constraints, Status, box_log_volume, compare, equal_errors, optimal, weighted,
};
use chainacc::tolerance::{self, Allowed, Method};
use chainacc::{Chain, Error, jacobian};
use nalgebra::Matrix3xX;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

use crate::common;
use common::fixtures::{DA, puma_wrist_chain, rrr, ur5};

fn puma3() -> (Chain, Vec<f64>) {
    (puma_wrist_chain(), vec![0.35, -0.6, 0.9])
}

/// Row sums `sum_j |jp_aj| dq_j`, computed from the Jacobian directly.
fn row_sums(jp: &Matrix3xX<f64>, dq: &[Option<f64>]) -> [f64; 3] {
    std::array::from_fn(|a| {
        dq.iter()
            .enumerate()
            .filter_map(|(j, d)| d.map(|d| jp[(a, j)].abs() * d))
            .sum()
    })
}

/// Feasibility to 1e-9, an active row, and the KKT conditions of max sum ln dq s.t. rows.
#[track_caller]
fn assert_optimal(c: &Constraints, a: &Allocation) {
    assert_eq!(a.status, Status::Solved, "{a:?}");
    let rows = c.rows();
    for (r, s) in rows.iter().zip(&a.slacks) {
        let sum: f64 = r
            .coeffs
            .iter()
            .zip(&a.dq)
            .filter_map(|(k, d)| d.map(|d| k * d))
            .sum();
        assert!(
            sum <= r.allowed * (1.0 + 1e-12),
            "row {}: {sum} > {}",
            r.name,
            r.allowed
        );
        assert!(*s >= -1e-12 * r.allowed, "row {}: slack {s}", r.name);
    }
    assert!(
        !a.active_rows(c, 1e-9).is_empty(),
        "no active row: {:?}",
        a.slacks
    );
    let lambda = a.multipliers.as_ref().unwrap();
    let mut m = 0.0;
    for (j, d) in a.dq.iter().enumerate() {
        let Some(d) = d else { continue };
        m += 1.0;
        assert!(*d > 0.0 && d.is_finite());
        let g: f64 = rows.iter().zip(lambda).map(|(r, l)| l * r.coeffs[j]).sum();
        assert!(
            (g * d - 1.0).abs() < 1e-9,
            "stationarity, joint {j}: dq {d}, sum lambda A = {g}"
        );
    }
    for ((r, l), s) in rows.iter().zip(lambda).zip(&a.slacks) {
        assert!(*l >= 0.0);
        assert!(
            l * s < 1e-9,
            "complementary slackness, row {}: {l} * {s}",
            r.name
        );
    }
    let dual: f64 = rows.iter().zip(lambda).map(|(r, l)| l * r.allowed).sum();
    assert!(
        (dual - m).abs() < 1e-9 * m,
        "sum lambda da = {dual}, m = {m}"
    );
}

#[test]
fn optimal_beats_equal_errors_on_three_robots() {
    for (name, (chain, q)) in [
        ("R-R-R", rrr()),
        ("PUMA 560 (1-3)", puma3()),
        ("UR5", ur5()),
    ] {
        let jp = jacobian::point(&chain, &q);
        let c = Constraints::from_point_jacobian(&jp, DA).unwrap();
        let opt = optimal(&c).unwrap();
        let eq = equal_errors(&c).unwrap();
        assert_optimal(&c, &opt);
        // Feasibility straight from the Jacobian.
        for (a, s) in row_sums(&jp, &opt.dq).iter().enumerate() {
            assert!(*s <= DA[a] * (1.0 + 1e-9), "{name} axis {a}: {s}");
        }
        for (a, s) in row_sums(&jp, &eq.dq).iter().enumerate() {
            assert!(*s <= DA[a] * (1.0 + 1e-12), "{name} axis {a}: {s}");
        }
        assert!(opt.log_volume >= eq.log_volume - 1e-12);
        assert!((box_log_volume(&opt.dq) - opt.log_volume).abs() < 1e-12);
        // Equal errors is eq. 16 for all axes at once: the combined tolerance of the tolerance
        // module, joint for joint.
        let allowed = Allowed::new(DA[0], DA[1], DA[2]).unwrap();
        let t = tolerance::joint_tolerances(
            &chain,
            &jacobian::tool(&chain, &q),
            &allowed,
            Method::EqualErrors,
            None,
        )
        .unwrap();
        for (e, t) in eq.dq.iter().zip(&t.combined) {
            // (The tolerance module gives a joint that moves nothing the common value too.)
            let (Some(e), Some(t)) = (e, t.value()) else {
                continue;
            };
            assert!((e - t).abs() <= 1e-12 * t, "{name}: {e} vs {t}");
        }
        if name == "UR5" {
            // tool0 lies on the axis of joint 6: it moves nothing and is unconstrained.
            assert!(jp.column(5).norm() < 1e-12);
            assert_eq!(opt.dq[5], None);
            assert_eq!(eq.dq[5], None);
            assert!(opt.dq[..5].iter().all(|d| d.is_some()));
        } else {
            assert!(opt.dq.iter().all(|d| d.is_some()));
        }
        eprintln!(
            "{name}: equal errors ln V = {:.6}, optimal ln V = {:.6}, ratio {:.4}; dq opt (deg) = {:?}, active rows {:?}",
            eq.log_volume,
            opt.log_volume,
            (opt.log_volume - eq.log_volume).exp(),
            opt.dq
                .iter()
                .map(|d| d.map(f64::to_degrees))
                .collect::<Vec<_>>(),
            opt.active_rows(&c, 1e-9)
        );
    }
}

#[test]
fn rrr_joint_1_is_limited_by_x_and_y_only() {
    let (chain, q) = rrr();
    let jp = jacobian::point(&chain, &q);
    assert!(jp[(2, 0)].abs() < 1e-15, "dz/dq1 = {}", jp[(2, 0)]);
    let c = Constraints::from_point_jacobian(&jp, DA).unwrap();
    assert!(c.constrained().iter().all(|&b| b));
    let opt = optimal(&c).unwrap();
    assert_optimal(&c, &opt);
    assert!(opt.dq.iter().all(|d| d.is_some()));
    // Compare with the paper's equal errors, 0.2593679 deg (x decides).
    let eq = equal_errors(&c).unwrap();
    for d in &eq.dq {
        assert!((d.unwrap().to_degrees() - 0.2593679).abs() < 1e-6);
    }
}

#[test]
fn single_row_optimum_gives_equal_effects() {
    let mut rng = Pcg64::seed_from_u64(7);
    for n in 1..=8 {
        let mut coeffs: Vec<f64> = (0..n).map(|_| rng.random_range(0.01..2.0)).collect();
        // Some signs negative (absolute values are taken) and, for n > 2, a joint that moves
        // nothing.
        coeffs[0] = -coeffs[0];
        if n > 2 {
            coeffs[1] = 0.0;
        }
        let da = rng.random_range(0.001..0.02);
        let c = Constraints::empty(n)
            .unwrap()
            .with_row("x", coeffs.clone(), da)
            .unwrap();
        let a = optimal(&c).unwrap();
        assert_optimal(&c, &a);
        let m = coeffs.iter().filter(|v| **v != 0.0).count() as f64;
        for (d, k) in a.dq.iter().zip(&coeffs) {
            if *k == 0.0 {
                assert_eq!(*d, None);
            } else {
                let want = da / (m * k.abs());
                assert!(
                    (d.unwrap() - want).abs() < 1e-9 * want,
                    "n {n}: {d:?} vs {want}"
                );
            }
        }
    }
}

/// A random point of the feasible polytope `{x >= 0: rows}` over the joints that `a` constrains.
fn random_feasible(c: &Constraints, a: &Allocation, rng: &mut Pcg64) -> Vec<Option<f64>> {
    let y: Vec<Option<f64>> =
        a.dq.iter()
            .map(|d| d.map(|d| d * rng.random_range(0.0..3.0)))
            .collect();
    let worst = c
        .rows()
        .iter()
        .map(|r| r.effect(&y) / r.allowed)
        .fold(0.0, f64::max);
    let f = rng.random_range(0.5..1.0) / worst.max(1e-300);
    y.iter()
        .map(|v| v.map(|v| v * f.min(1.0 / worst)))
        .collect()
}

#[test]
fn random_three_row_problems_are_optimal() {
    let mut rng = Pcg64::seed_from_u64(2016);
    for case in 0..60 {
        let n = rng.random_range(2..8usize);
        let rows: Vec<(String, Vec<f64>, f64)> = (0..3)
            .map(|a| {
                let coeffs = (0..n)
                    .map(|_| {
                        if rng.random::<f64>() < 0.15 {
                            0.0
                        } else {
                            rng.random_range(-1.5..1.5)
                        }
                    })
                    .collect();
                (format!("r{a}"), coeffs, rng.random_range(0.002..0.02))
            })
            .collect();
        let c = Constraints::empty(n).unwrap().with_rows(rows).unwrap();
        let a = optimal(&c).unwrap();
        if a.status == Status::NoConstrainedJoints {
            continue;
        }
        assert_optimal(&c, &a);
        let f0 = a.log_volume;
        for _ in 0..100 {
            let y = random_feasible(&c, &a, &mut rng);
            assert!(c.slacks(&y).iter().all(|s| *s >= -1e-15));
            assert!(
                box_log_volume(&y) <= f0 + 1e-9,
                "case {case}: a feasible point beats the optimum"
            );
            for s in [1e-6, 1e-4, 1e-2, 0.1, 0.5] {
                let z: Vec<Option<f64>> =
                    a.dq.iter()
                        .zip(&y)
                        .map(|(x, y)| x.zip(*y).map(|(x, y)| x + s * (y - x)))
                        .collect();
                assert!(
                    box_log_volume(&z) <= f0 + 1e-9,
                    "case {case}: step {s} toward a feasible point gains {}",
                    box_log_volume(&z) - f0
                );
            }
        }
    }
}

#[test]
fn weighted_allocation_keeps_the_ratios_and_touches_a_row() {
    let (chain, q) = ur5();
    let jp = jacobian::point(&chain, &q);
    let c = Constraints::from_point_jacobian(&jp, DA).unwrap();
    let w = [1.0, 1.0, 2.0, 4.0, 4.0, 8.0];
    let a = weighted(&c, &w).unwrap();
    assert_eq!(a.status, Status::ClosedForm);
    assert_eq!(a.dq[5], None, "joint 6 moves nothing");
    let t = a.dq[0].unwrap() / w[0];
    for (d, w) in a.dq[..5].iter().zip(w) {
        assert!((d.unwrap() / w - t).abs() < 1e-14 * t);
    }
    let worst = row_sums(&jp, &a.dq)
        .iter()
        .zip(DA)
        .map(|(s, da)| s / da)
        .fold(0.0, f64::max);
    assert!(worst <= 1.0 && worst > 1.0 - 1e-12, "{worst}");
    // Scaling all weights changes nothing; equal weights are equal errors.
    let eq = equal_errors(&c).unwrap();
    let three = weighted(&c, &[3.0; 6]).unwrap();
    assert_eq!(eq.dq, three.dq);
    // Weighting by the optimum reproduces it (it touches a row, so t = 1).
    let opt = optimal(&c).unwrap();
    let w_opt: Vec<f64> = opt.dq.iter().map(|d| d.unwrap_or(1.0)).collect();
    let back = weighted(&c, &w_opt).unwrap();
    assert_eq!(back.dq[5], None);
    for (x, y) in opt.dq[..5].iter().zip(&back.dq) {
        assert!((x.unwrap() - y.unwrap()).abs() < 1e-9 * x.unwrap());
    }
    // The optimum is at least as large as any weighted box.
    assert!(opt.log_volume >= a.log_volume);
}

#[test]
fn orientation_rows_constrain_the_wrist() {
    let (chain, q) = ur5();
    let jp = jacobian::point(&chain, &q);
    let js = jacobian::space(&chain, &q);
    let jw: Matrix3xX<f64> = js.fixed_rows::<3>(0).into_owned();
    let pos = Constraints::from_point_jacobian(&jp, DA).unwrap();
    let both = pos
        .clone()
        .with_orientation(&jw, [2e-3, 2e-3, 2e-3])
        .unwrap();
    assert_eq!(both.rows().len(), 6);
    assert_eq!(both.rows()[3].name, "rx");
    let a = optimal(&pos).unwrap();
    let b = optimal(&both).unwrap();
    assert_optimal(&both, &b);
    assert_eq!(b.slacks.len(), 6);
    // Orientation errors from the space Jacobian's angular rows, directly.
    for r in 0..3 {
        let s: f64 = (0..6).map(|j| jw[(r, j)].abs() * b.dq[j].unwrap()).sum();
        assert!(s <= 2e-3 * (1.0 + 1e-9));
    }
    // More rows, a smaller (or equal) box; and these rows bite.
    assert!(b.log_volume <= a.log_volume + 1e-12);
    assert!(b.log_volume < a.log_volume - 1e-3);
    assert!(!b.active_rows(&both, 1e-9).iter().all(|&r| r < 3));
}

#[test]
fn joints_that_move_nothing_are_unconstrained() {
    // Joint 2 (index 1) moves nothing; joint 4 moves only z.
    let jp = Matrix3xX::from_columns(&[
        nalgebra::Vector3::new(0.5, -0.3, 0.0),
        nalgebra::Vector3::zeros(),
        nalgebra::Vector3::new(-0.2, 0.8, 0.4),
        nalgebra::Vector3::new(0.0, 0.0, 1.1),
    ]);
    let c = Constraints::from_point_jacobian(&jp, DA).unwrap();
    assert_eq!(c.constrained(), vec![true, false, true, true]);
    for a in [
        optimal(&c).unwrap(),
        equal_errors(&c).unwrap(),
        weighted(&c, &[1.0, 2.0, 3.0, 4.0]).unwrap(),
    ] {
        assert_eq!(a.dq[1], None, "{}", a.method);
        assert!(a.dq.iter().flatten().all(|d| d.is_finite() && *d > 0.0));
        assert!(a.log_volume.is_finite());
        assert!(a.slacks.iter().all(|s| s.is_finite() && *s >= 0.0));
    }
    assert_optimal(&c, &optimal(&c).unwrap());
    // Nothing moves at all.
    let zero = Constraints::from_point_jacobian(&Matrix3xX::zeros(3), DA).unwrap();
    for a in [optimal(&zero).unwrap(), equal_errors(&zero).unwrap()] {
        assert_eq!(a.status, Status::NoConstrainedJoints);
        assert_eq!(a.dq, vec![None; 3]);
        assert_eq!(a.log_volume, 0.0);
        assert_eq!(a.slacks, DA.to_vec());
    }
}

#[test]
fn comparison_reports_volumes_against_equal_errors() {
    let (chain, q) = puma3();
    let jp = jacobian::point(&chain, &q);
    let c = Constraints::from_point_jacobian(&jp, DA).unwrap();
    let cmp = compare(&c, Some(&[1.0, 2.0, 2.0])).unwrap();
    assert_eq!(cmp.equal_errors.volume_ratio, 1.0);
    assert_eq!(cmp.entries().len(), 3);
    let w = cmp.weighted.as_ref().unwrap();
    assert_eq!(w.allocation.method, "weighted");
    for e in cmp.entries() {
        let expect = (e.log_volume - cmp.equal_errors.log_volume).exp();
        assert!((e.volume_ratio - expect).abs() < 1e-12 * expect);
        assert_eq!(e.log_volume, e.allocation.log_volume);
    }
    assert!(cmp.optimal.volume_ratio >= 1.0);
    assert!(cmp.optimal.volume_ratio >= w.volume_ratio);
    assert!(compare(&c, None).unwrap().weighted.is_none());
}

#[test]
fn bad_input_is_rejected() {
    let jp = Matrix3xX::from_element(3, 1.0);
    let invalid = |r: chainacc::Result<Constraints>| matches!(r, Err(Error::InvalidInput(_)));
    assert!(invalid(Constraints::from_point_jacobian(
        &jp,
        [0.01, -0.01, 0.01]
    )));
    assert!(invalid(Constraints::from_point_jacobian(
        &jp,
        [0.01, f64::NAN, 0.01]
    )));
    assert!(invalid(Constraints::from_point_jacobian(
        &jp,
        [0.01, 0.0, 0.01]
    )));
    assert!(invalid(Constraints::from_point_jacobian(
        &Matrix3xX::zeros(0),
        DA
    )));
    let mut bad = jp.clone();
    bad[(1, 2)] = f64::INFINITY;
    assert!(invalid(Constraints::from_point_jacobian(&bad, DA)));
    let c = Constraints::from_point_jacobian(&jp, DA).unwrap();
    assert!(invalid(c.clone().with_row("short", vec![1.0; 2], 0.1)));
    assert!(invalid(
        c.clone().with_orientation(&Matrix3xX::zeros(2), [0.1; 3])
    ));
    assert!(invalid(Constraints::empty(0)));
    for w in [
        vec![1.0; 2],
        vec![1.0, 0.0, 1.0],
        vec![1.0, f64::NAN, 1.0],
        vec![1.0, -2.0, 1.0],
    ] {
        assert!(
            matches!(weighted(&c, &w), Err(Error::InvalidInput(_))),
            "{w:?}"
        );
    }
}
