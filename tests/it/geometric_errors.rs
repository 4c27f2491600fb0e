//! The transfer matrices of the three geometric error types (ME, GP, DH) and of the joint values,
//! against central differences of the chain rebuilt with one parameter changed, on the R-R-R
//! (tool (0.15, 0.6, 0.4)), the PUMA 560 and the UR5; the second-order and exact models against
//! the rebuilt chains.
//!
//! The rebuilt chains are independent of the transfer code: GP through `Chain::with_origins` and
//! `Chain::with_tool`, ME through a product of exponentials of the moved screws written here, DH
//! through `DhTable::tool_pose` with the changed table, joint values through `fk::tool_pose`.

use chainacc::errors::params::{DhField, Kind};
use chainacc::errors::{ErrorModel, ErrorType, ParameterSet};
use chainacc::model::dh::DhTable;
use chainacc::tolerance::pose_error;
use chainacc::{Chain, ChainSpec, Pose, Screw, fk, jacobian, screw, urdf};
use nalgebra::{Matrix6xX, Vector3, Vector6};

use crate::common;
use common::fixtures::{puma_chain, repo, rrr_tool_chain as rrr_tool, ur5};

/// The three robots and a regular configuration of each.
fn robots() -> Vec<(&'static str, Chain, Vec<f64>)> {
    let (u, qu) = ur5();
    vec![
        ("rrr", rrr_tool(), vec![0.26, 0.64, -1.37]),
        (
            "puma560",
            puma_chain(),
            vec![0.1, -0.4, 0.7, 1.0, -0.5, 0.3],
        ),
        ("ur5", u, qu),
    ]
}

/// The catalogue's parameters of one type (`Gp` includes `tool.*`).
fn of_type(model: &ErrorModel, t: ErrorType) -> Vec<usize> {
    let cat = model.catalogue();
    (0..cat.len())
        .filter(|&i| cat.get(i).kind.error_type() == t)
        .collect()
}

/// The tool pose of `chain` at `q` with the catalogue parameters `idx` set to `values`, rebuilt
/// independently of the transfer code.
fn rebuilt(model: &ErrorModel, idx: &[usize], values: &[f64], q: &[f64]) -> Pose {
    let chain = model.chain();
    let cat = model.catalogue();
    let kinds: Vec<Kind> = idx.iter().map(|&i| cat.get(i).kind).collect();
    let mut dq = vec![0.0; chain.dof()];
    let mut origins = chain.origins().to_vec();
    let mut tips = chain.tip_origins().to_vec();
    let mut tool = [0.0; 6];
    let mut dp = vec![Vector3::zeros(); chain.motions().len()];
    let mut dk = vec![Vector3::zeros(); chain.motions().len()];
    let mut table = model.catalogue().dh().clone();
    let (mut gp, mut me, mut dh) = (false, false, false);
    let mut origin_errors = std::collections::HashMap::new();
    for (k, &v) in kinds.iter().zip(values) {
        match *k {
            Kind::Joint { coordinate } => dq[coordinate] += v,
            Kind::AxisPoint { motion, axis } => {
                me = true;
                dp[motion][axis] += v;
            }
            Kind::AxisDirection { motion, axis } => {
                me = true;
                dk[motion][axis] += v;
            }
            Kind::Origin {
                motion,
                index,
                component,
            } => {
                gp = true;
                origin_errors.entry((motion, index)).or_insert([0.0; 6])[component] += v;
            }
            Kind::Tool { component } => tool[component] += v,
            Kind::Dh { motion, field } => {
                dh = true;
                let r = &mut table.rows[motion];
                match field {
                    DhField::Theta => r.theta += v,
                    DhField::D => r.d += v,
                    DhField::A => r.a += v,
                    DhField::Alpha => r.alpha += v,
                    DhField::Beta => r.beta += v,
                }
            }
        }
    }
    let qe: Vec<f64> = q.iter().zip(&dq).map(|(a, b)| a + b).collect();
    let local = |e: &[f64; 6]| {
        Pose::from_parts(
            nalgebra::Translation3::new(e[0], e[1], e[2]),
            screw::rotation_from_rpy(e[3], e[4], e[5]),
        )
    };
    if dh {
        assert!(!gp && !me);
        let mut t = table;
        t.tool *= local(&tool);
        return t.tool_pose(chain, &qe);
    }
    let mut chain = chain.clone();
    if gp {
        for ((motion, index), e) in &origin_errors {
            let o = match motion {
                Some(m) => &mut origins[*m][*index],
                None => &mut tips[*index],
            };
            o.pose *= local(e);
        }
        chain = chain.with_origins(origins, tips).unwrap();
    }
    chain = chain.with_tool(chain.tool() * local(&tool)).unwrap();
    if me {
        // The product of exponentials of the moved screws, M unchanged.
        let mut t = Pose::identity();
        let mut frame = Pose::identity();
        for (i, (m, s)) in chain.motions().iter().zip(chain.screws()).enumerate() {
            frame *= m.joint.origin;
            let moved = if m.joint.kind.is_rotational() {
                let k = (s.w + dk[i]).normalize();
                Screw::revolute(k, frame.translation.vector + dp[i])
            } else {
                Screw::prismatic((s.v + dk[i]).normalize())
            };
            t *= moved.exp(m.value(&qe));
        }
        return t * *chain.home();
    }
    fk::tool_pose(&chain, &qe)
}

/// Central differences of the rebuilt chain, one column per parameter.
fn central_differences(model: &ErrorModel, idx: &[usize], q: &[f64], h: f64) -> Matrix6xX<f64> {
    let nominal = fk::tool_pose(model.chain(), q);
    let mut out = Matrix6xX::zeros(idx.len());
    for (c, &i) in idx.iter().enumerate() {
        let plus = pose_error(&nominal, &rebuilt(model, &[i], &[h], q));
        let minus = pose_error(&nominal, &rebuilt(model, &[i], &[-h], q));
        out.set_column(c, &((plus - minus) / (2.0 * h)));
    }
    out
}

#[test]
fn every_column_matches_central_differences_of_the_rebuilt_chain() {
    let mut worst = 0.0f64;
    for (name, chain, q) in robots() {
        let model = ErrorModel::new(&chain).unwrap();
        let cat = model.catalogue();
        for t in [
            ErrorType::Joint,
            ErrorType::Me,
            ErrorType::Gp,
            ErrorType::Dh,
        ] {
            let idx = of_type(&model, t);
            let set = ParameterSet::with_values(cat, idx.clone(), vec![0.0; idx.len()]).unwrap();
            let e = model.transfer(&set, &q);
            let fd = central_differences(&model, &idx, &q, 1e-5);
            for (c, &i) in idx.iter().enumerate() {
                let (a, b) = (e.column(c), fd.column(c));
                let scale = a.amax();
                let gap = (a - b).amax();
                worst = worst.max(if scale > 1e-6 { gap / scale } else { 0.0 });
                let pname = &cat.get(i).name;
                if scale > 1e-6 {
                    assert!(
                        gap <= 1e-8 * scale,
                        "{name} {pname}: E {:?} vs central differences {:?} (gap {gap:e})",
                        a.as_slice(),
                        b.as_slice()
                    );
                } else {
                    // Zero to within the URDF's rounding (the UR5's axes are tilted by 5e-12 rad
                    // by its 11-digit pi/2): both must be that small.
                    assert!(
                        scale < 1e-10 && b.amax() < 1e-9,
                        "{name} {pname}: a zero column must be zero in both ({:?}, {:?})",
                        a.as_slice(),
                        b.as_slice()
                    );
                }
            }
        }
    }
    eprintln!("largest relative gap between E and central differences: {worst:.1e}");
}

#[test]
fn joint_columns_are_the_tool_jacobian() {
    for (name, chain, q) in robots() {
        let model = ErrorModel::new(&chain).unwrap();
        let idx = of_type(&model, ErrorType::Joint);
        let set =
            ParameterSet::with_values(model.catalogue(), idx, vec![0.0; chain.dof()]).unwrap();
        let e = model.transfer(&set, &q);
        let jt = jacobian::tool(&chain, &q);
        assert!((e - jt).amax() < 1e-15, "{name}");
    }
}

/// Deterministic values in `[-1, 1] * scale`.
fn values(n: usize, scale: f64) -> Vec<f64> {
    (0..n)
        .map(|i| scale * ((i as f64 * 0.754_877_666 + 0.3).fract() * 2.0 - 1.0))
        .collect()
}

#[test]
fn exact_model_is_the_rebuilt_chain() {
    for (name, chain, q) in robots() {
        let model = ErrorModel::new(&chain).unwrap();
        let cat = model.catalogue();
        for types in [
            vec![ErrorType::Joint, ErrorType::Me],
            vec![ErrorType::Joint, ErrorType::Gp],
            vec![ErrorType::Dh],
        ] {
            let mut idx: Vec<usize> = types.iter().flat_map(|&t| of_type(&model, t)).collect();
            if types == [ErrorType::Dh] {
                idx.extend(of_type(&model, ErrorType::Joint));
                // tool.* combines with DH too.
                idx.extend((0..6).map(|c| {
                    cat.index(&format!("tool.{}", ["x", "y", "z", "rx", "ry", "rz"][c]))
                        .unwrap()
                }));
            }
            for scale in [1e-3, 0.05] {
                let v = values(idx.len(), scale);
                let set = ParameterSet::with_values(cat, idx.clone(), v.clone()).unwrap();
                let d = chainacc::errors::direct(&model, &set, &q).unwrap();
                let reference =
                    pose_error(&fk::tool_pose(&chain, &q), &rebuilt(&model, &idx, &v, &q));
                assert!(
                    (d.exact.0 - reference).amax() < 1e-13,
                    "{name} {types:?} at {scale}: {:?} vs {reference:?}",
                    d.exact.0
                );
            }
        }
    }
}

#[test]
fn halving_the_errors_quarters_the_linear_gap_and_divides_the_second_order_gap_by_eight() {
    for (name, chain, q) in robots() {
        let model = ErrorModel::new(&chain).unwrap();
        let cat = model.catalogue();
        for t in [ErrorType::Me, ErrorType::Gp, ErrorType::Dh] {
            let mut idx = of_type(&model, t);
            if t != ErrorType::Dh {
                idx.extend(of_type(&model, ErrorType::Joint));
            }
            let gaps = |scale: f64| -> (f64, f64) {
                let v = values(idx.len(), scale);
                let set = ParameterSet::with_values(cat, idx.clone(), v.clone()).unwrap();
                let d = chainacc::errors::direct(&model, &set, &q).unwrap();
                let exact: Vector6<f64> =
                    pose_error(&fk::tool_pose(&chain, &q), &rebuilt(&model, &idx, &v, &q));
                (
                    (d.linear.0 - exact).norm(),
                    (d.second_order.0 - exact).norm(),
                )
            };
            let (l1, s1) = gaps(2e-3);
            let (l2, s2) = gaps(1e-3);
            assert!(
                (l1 / l2 - 4.0).abs() < 0.08,
                "{name} {t:?}: linear gaps {l1:e} -> {l2:e}, ratio {}",
                l1 / l2
            );
            assert!(
                (s1 / s2 - 8.0).abs() < 0.16,
                "{name} {t:?}: second-order gaps {s1:e} -> {s2:e}, ratio {}",
                s1 / s2
            );
            assert!(
                s2 < 1e-2 * l2,
                "{name} {t:?}: second order must be much closer"
            );
        }
    }
}

#[test]
fn an_axis_point_or_direction_moved_along_its_own_axis_has_a_zero_column() {
    let chain = rrr_tool();
    let model = ErrorModel::new(&chain).unwrap();
    let cat = model.catalogue();
    // Joint 1 turns about z, joints 2 and 3 about x.
    let names = [
        "joint1.axis.pz",
        "joint1.axis.kz",
        "joint2.axis.px",
        "joint2.axis.kx",
        "joint3.axis.px",
        "joint3.axis.kx",
    ];
    let idx: Vec<usize> = names.iter().map(|n| cat.index(n).unwrap()).collect();
    let set = ParameterSet::with_values(cat, idx, vec![0.0; names.len()]).unwrap();
    for q in [[0.26, 0.64, -1.37], [-2.0, 1.0, 0.5]] {
        assert_eq!(model.transfer(&set, &q).amax(), 0.0, "at {q:?}");
    }
    // The other components do move the tool.
    let other =
        ParameterSet::with_values(cat, vec![cat.index("joint2.axis.py").unwrap()], vec![0.0])
            .unwrap();
    assert!(model.transfer(&other, &[0.26, 0.64, -1.37]).amax() > 0.1);
}

#[test]
fn dh_tables_match_the_published_ones() {
    use std::f64::consts::FRAC_PI_2 as R;
    let check = |chain: &Chain, a: [f64; 7], d: [f64; 7], alpha: [f64; 7], n: usize, what: &str| {
        let t = DhTable::from_chain(chain);
        assert_eq!(t.rows.len(), n);
        for (i, r) in t.rows.iter().enumerate() {
            assert!(
                (r.a - a[i]).abs() < 1e-9,
                "{what} row {}: a {} vs {}",
                i + 1,
                r.a,
                a[i]
            );
            assert!(
                (r.d - d[i]).abs() < 1e-9,
                "{what} row {}: d {} vs {}",
                i + 1,
                r.d,
                d[i]
            );
            assert!(
                (r.alpha - alpha[i]).abs() < 1e-9,
                "{what} row {}: alpha {} vs {}",
                i + 1,
                r.alpha,
                alpha[i]
            );
            assert!(
                r.theta.abs() < 1e-9 && r.beta.abs() < 1e-9,
                "{what} row {}",
                i + 1
            );
        }
    };
    // Franka's modified DH (a, d, alpha per joint; the flange 0.107 m in the tool).
    let panda = urdf::load_chain(
        repo("robots/panda.urdf"),
        &ChainSpec {
            tip: Some("panda_link8".into()),
            ..Default::default()
        },
    )
    .unwrap();
    check(
        &panda,
        [0.0, 0.0, 0.0, 0.0825, -0.0825, 0.0, 0.088],
        [0.333, 0.0, 0.316, 0.0, 0.384, 0.0, 0.0],
        [0.0, -R, R, R, -R, R, R],
        7,
        "panda",
    );
    let tool = DhTable::from_chain(&panda).tool;
    assert!((tool.translation.vector - Vector3::new(0.0, 0.0, 0.107)).amax() < 1e-12);
    // PUMA 560 (Corke's standard DH: a = [0, 0.4318, 0.0203, 0, 0, 0], d = [0, 0, 0.15005,
    // 0.4318, 0, 0], alpha = [pi/2, 0, -pi/2, pi/2, -pi/2, 0]); modified row i holds the standard
    // a_{i-1} and alpha_{i-1}. The URDF's z axes are Corke's, so every sign agrees.
    check(
        &puma_chain(),
        [0.0, 0.0, 0.4318, 0.0203, 0.0, 0.0, 0.0],
        [0.0, 0.0, 0.15005, 0.4318, 0.0, 0.0, 0.0],
        [0.0, R, 0.0, -R, R, -R, 0.0],
        6,
        "puma560",
    );
    // UR5 (Universal Robots' standard DH: d = [0.089159, 0, 0, 0.10915, 0.09465, 0.0823],
    // a = [0, -0.425, -0.39225, 0, 0, 0], alpha = [pi/2, 0, 0, pi/2, -pi/2, 0]). Modified row i
    // holds a_{i-1} and alpha_{i-1}; d_6 moves into the tool. UR's DH base is the URDF's `base`
    // frame, turned by pi about z from `base_link`: with base_link as the base every x axis points
    // the other way, so a and alpha change sign (d does not).
    let (ur, _) = ur5();
    check(
        &ur,
        [0.0, 0.0, 0.425, 0.39225, 0.0, 0.0, 0.0],
        [0.089159, 0.0, 0.0, 0.10915, 0.09465, 0.0, 0.0],
        [0.0, -R, 0.0, 0.0, -R, R, 0.0],
        6,
        "ur5",
    );
    let tool = DhTable::from_chain(&ur).tool;
    assert!((tool.translation.vector.norm() - 0.0823).abs() < 1e-12);
}

#[test]
fn dh_model_reproduces_the_forward_kinematics_of_every_urdf() {
    for f in common::fixtures::urdf_files() {
        let text = std::fs::read_to_string(&f).unwrap();
        let Ok(chain) =
            urdf::chain_from_str(&text, &f.display().to_string(), &ChainSpec::default())
        else {
            // Several leaves: the longest chain is tested through its guessed tip.
            let tip = urdf::guess_tip_in_file(&f, None).unwrap().tip;
            let spec = ChainSpec {
                tip: Some(tip),
                ..Default::default()
            };
            let chain = urdf::load_chain(&f, &spec).unwrap();
            check_dh_fk(&chain, &f.display().to_string());
            continue;
        };
        check_dh_fk(&chain, &f.display().to_string());
    }
    check_dh_fk(&rrr_tool(), "rrr with tool");
}

fn check_dh_fk(chain: &Chain, what: &str) {
    let t = DhTable::from_chain(chain);
    for q in chainacc::errors::identify::random_configurations(chain, 20, 3) {
        let gap = (t.tool_pose(chain, &q).to_homogeneous()
            - fk::tool_pose(chain, &q).to_homogeneous())
        .amax();
        assert!(
            gap < 1e-12,
            "{what}: DH forward kinematics off by {gap:e} at {q:?}"
        );
    }
}
