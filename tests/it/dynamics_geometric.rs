//! Torque errors of geometric and joint errors (the seed's dM, dV, dQ_g of eq. 29-37) on the
//! R-R-R, the PUMA 560 and the UR5: the analytic sensitivities against central differences of the
//! rebuilt (actual) robot, the actual robot against independent rebuilds (GP errors through
//! `Chain::with_origins`, joint offsets through a shifted `q`), and halving all errors quarters
//! the gap between the linear and the exact torque errors.

use chainacc::config::inertial_file::error_set_from_yaml;
use chainacc::dynamics::error_set::{ErrorSet, torque_errors};
use chainacc::dynamics::geometric_errors::{actual_model, torque_sensitivity};
use chainacc::dynamics::{self, Model, Workspace};
use chainacc::errors::params::Kind;
use chainacc::errors::{ErrorModel, ErrorType, ParameterSet};
use chainacc::{Chain, Pose, screw};

use crate::common;
use common::fixtures::{puma_chain, rrr_tool_chain, ur5};

/// The three robots and a state of each (q, q', q'').
fn robots() -> Vec<(&'static str, Chain, [Vec<f64>; 3])> {
    let (u, qu) = ur5();
    let n = |v: &[f64]| v.to_vec();
    vec![
        (
            "rrr",
            rrr_tool_chain(),
            [
                n(&[0.26, 0.64, -1.37]),
                n(&[0.4, -0.7, 1.1]),
                n(&[1.3, 0.2, -0.9]),
            ],
        ),
        (
            "puma560",
            puma_chain(),
            [
                n(&[0.1, -0.4, 0.7, 1.0, -0.5, 0.3]),
                n(&[0.5, -0.3, 0.8, -0.6, 0.4, 0.9]),
                n(&[1.0, 0.7, -0.5, 0.3, -1.2, 0.6]),
            ],
        ),
        (
            "ur5",
            u,
            [
                qu,
                n(&[0.3, -0.5, 0.7, 0.2, -0.4, 0.6]),
                n(&[-0.8, 0.6, 0.4, -1.1, 0.9, 0.2]),
            ],
        ),
    ]
}

fn of_type(em: &ErrorModel, t: ErrorType) -> Vec<usize> {
    let cat = em.catalogue();
    (0..cat.len())
        .filter(|&i| cat.get(i).kind.error_type() == t)
        .collect()
}

fn tau(model: &Model, s: &[Vec<f64>; 3]) -> Vec<f64> {
    let mut ws = Workspace::new(model);
    dynamics::rnea(model, &mut ws, &s[0], &s[1], &s[2]).to_vec()
}

fn set(em: &ErrorModel, idx: &[usize], values: &[f64]) -> ParameterSet {
    ParameterSet::with_values(em.catalogue(), idx.to_vec(), values.to_vec()).unwrap()
}

/// Largest |torque| of the state: the scale of the relative comparisons.
fn scale(t: &[f64]) -> f64 {
    t.iter().fold(1.0_f64, |a, b| a.max(b.abs()))
}

#[test]
fn sensitivities_match_central_differences_of_the_actual_robot() {
    for (name, chain, s) in robots() {
        let model = Model::new(&chain).unwrap();
        let em = ErrorModel::new(&chain).unwrap();
        let state = [s[0].as_slice(), s[1].as_slice(), s[2].as_slice()];
        for t in [
            ErrorType::Joint,
            ErrorType::Me,
            ErrorType::Gp,
            ErrorType::Dh,
        ] {
            let idx = of_type(&em, t);
            let zeros = vec![0.0; idx.len()];
            let mut ws = Workspace::new(&model);
            let sens = torque_sensitivity(&model, &mut ws, &em, &set(&em, &idx, &zeros), state);
            let h = 1e-6;
            let mut worst = 0.0_f64;
            for (c, &p) in idx.iter().enumerate() {
                let at = |v: f64| {
                    let mut vals = zeros.clone();
                    vals[c] = v;
                    tau(
                        &actual_model(&model, &em, &set(&em, &idx, &vals)).unwrap(),
                        &s,
                    )
                };
                let (a, b) = (at(h), at(-h));
                let sc = scale(&sens.column(c).iter().copied().collect::<Vec<_>>()).max(1.0);
                for i in 0..chain.dof() {
                    let fd = (a[i] - b[i]) / (2.0 * h);
                    let gap = (sens[(i, c)] - fd).abs() / sc;
                    worst = worst.max(gap);
                    assert!(
                        gap < 1e-7,
                        "{name} {}: joint {i}: analytic {} vs central {fd}",
                        em.catalogue().get(p).name,
                        sens[(i, c)]
                    );
                }
            }
            eprintln!(
                "{name} {t:?}: {} parameters, worst gap {worst:.1e}",
                idx.len()
            );
        }
    }
}

#[test]
fn joint_columns_are_the_torque_change_of_a_turned_joint() {
    for (name, chain, s) in robots() {
        let model = Model::new(&chain).unwrap();
        let em = ErrorModel::new(&chain).unwrap();
        let idx = of_type(&em, ErrorType::Joint);
        let dq: Vec<f64> = (0..idx.len()).map(|i| 1e-3 * (i as f64 - 1.5)).collect();
        let actual = actual_model(&model, &em, &set(&em, &idx, &dq)).unwrap();
        let shifted: Vec<f64> = s[0].iter().zip(&dq).map(|(a, b)| a + b).collect();
        let (a, b) = (
            tau(&actual, &s),
            tau(&model, &[shifted, s[1].clone(), s[2].clone()]),
        );
        for i in 0..a.len() {
            assert!(
                (a[i] - b[i]).abs() < 1e-10 * scale(&b),
                "{name}: {a:?} vs {b:?}"
            );
        }
    }
}

#[test]
fn gp_actual_robot_is_the_chain_rebuilt_with_its_origins() {
    for (name, chain, s) in robots() {
        let model = Model::new(&chain).unwrap();
        let em = ErrorModel::new(&chain).unwrap();
        let cat = em.catalogue();
        // Every origin of a moving joint's path (not the tip's: it moves no inertia).
        let idx: Vec<usize> = (0..cat.len())
            .filter(|&i| {
                matches!(
                    cat.get(i).kind,
                    Kind::Origin {
                        motion: Some(_),
                        ..
                    }
                )
            })
            .collect();
        let vals: Vec<f64> = (0..idx.len())
            .map(|i| 1e-3 * ((i as f64 * 0.754_877_666 + 0.3).fract() * 2.0 - 1.0))
            .collect();
        let mut origins = chain.origins().to_vec();
        let mut errors = std::collections::HashMap::new();
        for (&i, &v) in idx.iter().zip(&vals) {
            if let Kind::Origin {
                motion: Some(m),
                index,
                component,
            } = cat.get(i).kind
            {
                errors.entry((m, index)).or_insert([0.0; 6])[component] += v;
            }
        }
        for ((m, index), e) in &errors {
            origins[*m][*index].pose *= Pose::from_parts(
                nalgebra::Translation3::new(e[0], e[1], e[2]),
                screw::rotation_from_rpy(e[3], e[4], e[5]),
            );
        }
        let rebuilt = chain
            .with_origins(origins, chain.tip_origins().to_vec())
            .unwrap();
        let reference = tau(&Model::new(&rebuilt).unwrap(), &s);
        let actual = tau(
            &actual_model(&model, &em, &set(&em, &idx, &vals)).unwrap(),
            &s,
        );
        for i in 0..actual.len() {
            assert!(
                (actual[i] - reference[i]).abs() < 1e-10 * scale(&reference),
                "{name}: joint {i}: {} vs {}",
                actual[i],
                reference[i]
            );
        }
    }
}

/// Mixed MD-type and geometric errors of every kind but DH, from a parameter file.
fn mixed(chain: &Chain, em: &ErrorModel, dh: bool) -> String {
    let cat = em.catalogue();
    let mut text = String::new();
    for (k, l) in chain.links().iter().enumerate() {
        if l.inertial.is_some_and(|i| i.mass > 0.0) && k % 2 == 0 {
            text += &format!("{}.mass: 2%\n{}.com.y: -1 mm\n", l.name, l.name);
        }
    }
    for (i, p) in cat.parameters().iter().enumerate() {
        let keep = (p.kind.error_type() == ErrorType::Dh) == dh;
        if keep && i % 3 == 0 {
            let v = if p.unit.is_length() {
                "0.4 mm"
            } else {
                "0.02 deg"
            };
            let v = if p.kind.error_type() == ErrorType::Me && !p.unit.is_length() {
                "0.0004"
            } else {
                v
            };
            text += &format!("{}: {v}\n", p.name);
        }
    }
    text
}

#[test]
fn halving_the_errors_quarters_the_gap_between_linear_and_exact() {
    for (name, chain, s) in robots() {
        let model = Model::new(&chain).unwrap();
        let em = ErrorModel::new(&chain).unwrap();
        let state = [s[0].as_slice(), s[1].as_slice(), s[2].as_slice()];
        for dh in [false, true] {
            let errors = error_set_from_yaml(&mixed(&chain, &em, dh), "mixed", &chain).unwrap();
            let mut ws = Workspace::new(&model);
            let gap = |e: &ErrorSet, ws: &mut Workspace| {
                let t = torque_errors(&chain, &model, ws, state, e).unwrap();
                t.linear
                    .iter()
                    .zip(&t.exact)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0_f64, f64::max)
            };
            let (g1, g2) = (gap(&errors, &mut ws), gap(&errors.scaled(0.5), &mut ws));
            let ratio = g1 / g2;
            eprintln!("{name} dh={dh}: gap {g1:.3e} -> {g2:.3e}, ratio {ratio:.3}");
            assert!(
                (ratio - 4.0).abs() < 0.1,
                "{name} dh={dh}: halving divides the gap by {ratio}"
            );
        }
    }
}
