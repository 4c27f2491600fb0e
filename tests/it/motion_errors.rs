//! `E_va` (the seed's eq. 57): every column, for the joint values, rates and accelerations and the
//! three geometric error types (ME, GP, DH), against central differences of the exact motion of
//! the actual chain, on the R-R-R (with the paper's tool), the UR5, the Panda and the PUMA 560;
//! and the exact motion against chains rebuilt independently (GP through `Chain::with_origins`
//! and `Chain::with_tool`, joint values through `tool_motion` at `q + dq`).

use chainacc::errors::motion::{
    MatrixVa, RateErrors, Vector12, actual_motion, motion_transfer, motion_vector,
};
use chainacc::errors::params::Kind;
use chainacc::errors::{ErrorModel, ErrorType, ParameterSet};
use chainacc::kinematics::motion::tool_motion;
use chainacc::{Chain, ChainSpec, Pose, screw, urdf};

use crate::common;
use common::fixtures::{puma_chain, repo, rrr_tool_chain, ur5};

fn panda() -> Chain {
    let spec = ChainSpec {
        base: None,
        tip: Some("panda_link8".into()),
        tool: None,
    };
    urdf::load_chain(repo("robots/panda.urdf"), &spec).expect("panda.urdf")
}

/// The robots with a regular configuration, rates and accelerations each.
#[allow(clippy::type_complexity)]
fn robots() -> Vec<(&'static str, Chain, Vec<f64>, Vec<f64>, Vec<f64>)> {
    let (u, qu) = ur5();
    vec![
        (
            "rrr",
            rrr_tool_chain(),
            vec![0.26, 0.64, -1.37],
            vec![0.7, -0.4, 1.1],
            vec![-1.3, 0.8, 2.1],
        ),
        (
            "ur5",
            u,
            qu,
            vec![0.5, -0.3, 0.8, 1.1, -0.6, 0.4],
            vec![-0.7, 1.2, 0.3, -0.9, 0.5, 1.4],
        ),
        (
            "panda",
            panda(),
            vec![0.1, -0.5, 0.3, -2.0, 0.2, 1.6, 0.7],
            vec![0.4, -0.2, 0.6, 0.9, -0.5, 0.3, 1.0],
            vec![0.8, -1.1, 0.2, 0.6, -0.4, 1.3, -0.9],
        ),
        (
            "puma560",
            puma_chain(),
            vec![0.1, -0.4, 0.7, 1.0, -0.5, 0.3],
            vec![0.5, -1.0, 2.0, 0.3, -0.2, 1.1],
            vec![-0.4, 0.9, -1.2, 0.6, 0.8, -0.3],
        ),
    ]
}

/// Every parameter of one type (DH and the rest cannot be combined in one set).
fn sets(model: &ErrorModel) -> Vec<Vec<usize>> {
    let cat = model.catalogue();
    let of = |f: &dyn Fn(ErrorType) -> bool| -> Vec<usize> {
        (0..cat.len())
            .filter(|&i| f(cat.get(i).kind.error_type()))
            .collect()
    };
    vec![of(&|t| t != ErrorType::Dh), of(&|t| t == ErrorType::Dh)]
}

fn check(what: &str, ours: &Vector12, fd: &Vector12, scale: f64, worst: &mut f64) {
    let err = (ours - fd).amax() / scale.max(ours.amax());
    *worst = worst.max(err);
    assert!(
        err < 1e-7,
        "{what}: analytic {ours:?}\nvs central differences {fd:?}: {err:.2e} relative"
    );
}

#[test]
fn every_column_of_e_va_matches_central_differences_of_the_actual_motion() {
    let h = 1e-6;
    for (name, chain, q, qd, qdd) in robots() {
        let model = ErrorModel::new(&chain).unwrap();
        let cat = model.catalogue();
        let n = chain.dof();
        let nominal = motion_vector(&tool_motion(&chain, &q, &qd, &qdd));
        // The scale of a column: the nominal motion's (a column is per unit error).
        let scale = nominal.amax().max(1.0);
        let mut worst = 0.0f64;
        for idx in sets(&model) {
            let set = ParameterSet::with_values(cat, idx.clone(), vec![0.0; idx.len()]).unwrap();
            let e = motion_transfer(&model, &set, &q, &qd, &qdd).unwrap();
            for (c, &i) in idx.iter().enumerate() {
                let at = |v: f64| {
                    let mut values = vec![0.0; idx.len()];
                    values[c] = v;
                    let s = set.with_new_values(values);
                    motion_vector(
                        &actual_motion(&model, &s, &RateErrors::zeros(n), &q, &qd, &qdd).unwrap(),
                    )
                };
                let fd = (at(h) - at(-h)) / (2.0 * h);
                let ours: Vector12 = e.geometric.column(c).into_owned();
                check(
                    &format!("{name} {}", cat.get(i).name),
                    &ours,
                    &fd,
                    scale,
                    &mut worst,
                );
            }
        }
        let empty = ParameterSet::with_values(cat, vec![], vec![]).unwrap();
        let e = motion_transfer(&model, &empty, &q, &qd, &qdd).unwrap();
        for j in 0..n {
            for (order, block) in [(1, &e.rates), (2, &e.accelerations)] {
                let at = |v: f64| {
                    let mut r = RateErrors::zeros(n);
                    if order == 1 {
                        r.qd[j] = v
                    } else {
                        r.qdd[j] = v
                    }
                    motion_vector(&actual_motion(&model, &empty, &r, &q, &qd, &qdd).unwrap())
                };
                let fd = (at(h) - at(-h)) / (2.0 * h);
                let ours: Vector12 = block.column(j).into_owned();
                check(
                    &format!("{name} joint {j} rate order {order}"),
                    &ours,
                    &fd,
                    scale,
                    &mut worst,
                );
            }
        }
        eprintln!("{name}: worst relative gap {worst:.2e}");
    }
}

#[test]
fn the_actual_motion_is_the_rebuilt_chains() {
    for (name, chain, q, qd, qdd) in robots() {
        let model = ErrorModel::new(&chain).unwrap();
        let cat = model.catalogue();
        let n = chain.dof();
        // Joint values and rates: the nominal chain at q + dq, qd + dqd, qdd + dqdd.
        let dq: Vec<f64> = (0..n).map(|i| 1e-3 * (i as f64 + 1.0)).collect();
        let idx: Vec<usize> = (0..n)
            .map(|c| cat.index(&format!("{}.q", chain.joints()[c].name)).unwrap())
            .collect();
        let set = ParameterSet::with_values(cat, idx, dq.clone()).unwrap();
        let rates = RateErrors {
            qd: (0..n).map(|i| 2e-3 * (i as f64 - 1.0)).collect(),
            qdd: (0..n).map(|i| -3e-3 * (i as f64 + 0.5)).collect(),
        };
        let add =
            |a: &[f64], b: &[f64]| -> Vec<f64> { a.iter().zip(b).map(|(x, y)| x + y).collect() };
        let ours = motion_vector(&actual_motion(&model, &set, &rates, &q, &qd, &qdd).unwrap());
        let rebuilt = motion_vector(&tool_motion(
            &chain,
            &add(&q, &dq),
            &add(&qd, &rates.qd),
            &add(&qdd, &rates.qdd),
        ));
        assert!(
            (ours - rebuilt).amax() < 1e-12,
            "{name} joint errors: {ours:?} vs {rebuilt:?}"
        );
        // GP: every origin and the tool, rebuilt through with_origins and with_tool.
        let mut origins = chain.origins().to_vec();
        let mut tips = chain.tip_origins().to_vec();
        let (mut idx, mut values) = (Vec::new(), Vec::new());
        let local = |e: &[f64; 6]| {
            Pose::from_parts(
                nalgebra::Translation3::new(e[0], e[1], e[2]),
                screw::rotation_from_rpy(e[3], e[4], e[5]),
            )
        };
        let mut tool = [0.0; 6];
        let mut errors = std::collections::HashMap::new();
        for i in 0..cat.len() {
            let v = 1e-3 * ((i % 7) as f64 - 3.0);
            match cat.get(i).kind {
                Kind::Origin {
                    motion,
                    index,
                    component,
                } => {
                    errors.entry((motion, index)).or_insert([0.0; 6])[component] = v;
                }
                Kind::Tool { component } => tool[component] = v,
                _ => continue,
            }
            idx.push(i);
            values.push(v);
        }
        for ((motion, index), e) in &errors {
            let o = match motion {
                Some(m) => &mut origins[*m][*index],
                None => &mut tips[*index],
            };
            o.pose *= local(e);
        }
        let rebuilt_chain = chain.with_origins(origins, tips).unwrap();
        let rebuilt_chain = rebuilt_chain
            .with_tool(rebuilt_chain.tool() * local(&tool))
            .unwrap();
        let set = ParameterSet::with_values(cat, idx, values).unwrap();
        let ours = motion_vector(
            &actual_motion(&model, &set, &RateErrors::zeros(n), &q, &qd, &qdd).unwrap(),
        );
        let rebuilt = motion_vector(&tool_motion(&rebuilt_chain, &q, &qd, &qdd));
        assert!(
            (ours - rebuilt).amax() < 1e-12,
            "{name} GP errors: {ours:?} vs {rebuilt:?}"
        );
    }
}

#[test]
fn halving_the_errors_quarters_the_gap_between_linear_and_exact() {
    for (name, chain, q, qd, qdd) in robots() {
        let model = ErrorModel::new(&chain).unwrap();
        let cat = model.catalogue();
        let n = chain.dof();
        let idx = sets(&model).remove(0);
        let base: Vec<f64> = (0..idx.len())
            .map(|i| 1e-3 * ((i % 5) as f64 - 2.0))
            .collect();
        let set = ParameterSet::with_values(cat, idx.clone(), base.clone()).unwrap();
        let e = motion_transfer(&model, &set, &q, &qd, &qdd).unwrap();
        let full: MatrixVa = e.full();
        assert_eq!(full.ncols(), idx.len() + 2 * n);
        let nominal = motion_vector(&tool_motion(&chain, &q, &qd, &qdd));
        let gap = |k: f64| {
            let values: Vec<f64> = base.iter().map(|v| v * k).collect();
            let rates = RateErrors {
                qd: vec![1e-3 * k; n],
                qdd: vec![-2e-3 * k; n],
            };
            let s = set.with_new_values(values.clone());
            let exact =
                motion_vector(&actual_motion(&model, &s, &rates, &q, &qd, &qdd).unwrap()) - nominal;
            (exact - e.apply(&values, &rates)).amax()
        };
        let ratio = gap(1.0) / gap(0.5);
        assert!((ratio - 4.0).abs() < 0.2, "{name}: ratio {ratio}");
    }
}
