//! MD-type (mass distribution) errors and the torque errors they cause, against URDFs rebuilt
//! with the changed inertials; the allowed inertial errors (inverse); the base parameters.

use crate::common;
use chainacc::config::inertial_file::errors_from_yaml;
use chainacc::dynamics::identify::{IdentifyOptions, base_parameters};
use chainacc::dynamics::inertial_errors::{torque_errors, torque_sensitivity};
use chainacc::dynamics::inverse::{allowed_inertial_errors, relative_scales};
use chainacc::dynamics::parameters::{InertialError, InertialParameter};
use chainacc::dynamics::{self, Model, Workspace};
use chainacc::tolerance::Method;
use chainacc::urdf::{ChainSpec, chain_from_str};
use chainacc::{Chain, Error};
use common::fixtures::repo;
use nalgebra::DVector;

struct Arm {
    name: &'static str,
    text: String,
    spec: ChainSpec,
}

fn arms() -> Vec<Arm> {
    let spec = |b: &str, t: &str| ChainSpec {
        base: Some(b.into()),
        tip: Some(t.into()),
        tool: None,
    };
    let read = |p: &str| std::fs::read_to_string(repo(p)).unwrap();
    vec![
        Arm {
            name: "rrr",
            text: read("robots/rrr.urdf"),
            spec: ChainSpec::default(),
        },
        Arm {
            name: "puma560",
            text: read("robots/puma560.urdf"),
            spec: ChainSpec::default(),
        },
        Arm {
            name: "ur5",
            text: read("tests/data/reference/urdf/ur5_robot.urdf"),
            spec: spec("base_link", "tool0"),
        },
        Arm {
            name: "panda",
            text: read("tests/data/reference/urdf/panda.urdf"),
            spec: spec("panda_link0", "panda_link8"),
        },
        Arm {
            name: "kinova",
            text: read("tests/data/reference/urdf/kinova.urdf"),
            spec: spec("base", "j2s6s200_end_effector"),
        },
    ]
}

/// The URDF text with every `<mass value="X"/>` multiplied by `factor`, by editing the text.
fn scale_masses(text: &str, factor: f64) -> String {
    let mut out = String::new();
    let mut rest = text;
    while let Some(i) = rest.find("<mass") {
        let (head, tail) = rest.split_at(i);
        out += head;
        let v = tail.find("value=").unwrap() + "value=".len();
        let quote = &tail[v..v + 1];
        let end = v + 1 + tail[v + 1..].find(quote).unwrap();
        let m: f64 = tail[v + 1..end].trim().parse().unwrap();
        out += &tail[..v + 1];
        out += &format!("{:e}", m * factor);
        rest = &tail[end..];
    }
    out + rest
}

fn tau_of(chain: &Chain, q: &[f64], qd: &[f64], qdd: &[f64]) -> Vec<f64> {
    let model = Model::new(chain).unwrap();
    let mut ws = Workspace::new(&model);
    dynamics::rnea(&model, &mut ws, q, qd, qdd).to_vec()
}

#[test]
fn one_percent_mass_errors_match_the_rebuilt_urdf() {
    for arm in arms() {
        let chain = chain_from_str(&arm.text, arm.name, &arm.spec).unwrap();
        let heavier = chain_from_str(&scale_masses(&arm.text, 1.01), arm.name, &arm.spec).unwrap();
        let yaml: String = chain
            .links()
            .iter()
            .filter(|l| l.inertial.is_some_and(|i| i.mass > 0.0))
            .map(|l| format!("{}.mass: 1%\n", l.name))
            .collect();
        let errors = errors_from_yaml(&yaml, "masses.yaml", &chain).unwrap();
        let model = Model::new(&chain).unwrap();
        let mut ws = Workspace::new(&model);
        let n = chain.dof();
        for k in 0..4 {
            let q: Vec<f64> = (0..n).map(|i| 0.3 * k as f64 - 0.2 * i as f64).collect();
            let qd: Vec<f64> = (0..n).map(|i| 0.5 - 0.1 * (i + k) as f64).collect();
            let qdd: Vec<f64> = (0..n).map(|i| 1.0 - 0.3 * (i * k) as f64).collect();
            let t = torque_errors(&chain, &model, &mut ws, [&q, &qd, &qdd], &errors).unwrap();
            let nominal = tau_of(&chain, &q, &qd, &qdd);
            let rebuilt = tau_of(&heavier, &q, &qd, &qdd);
            for i in 0..n {
                let d = rebuilt[i] - nominal[i];
                assert!(
                    (t.linear[i] - d).abs() < 1e-9,
                    "{} state {k} joint {i}: linear {} vs rebuilt {d}",
                    arm.name,
                    t.linear[i]
                );
                assert!((t.exact[i] - d).abs() < 1e-9, "{}: exact", arm.name);
                assert!(
                    t.worst_case[i] >= t.linear[i].abs() - 1e-12
                        && t.rss[i] <= t.worst_case[i] + 1e-12
                );
            }
        }
    }
}

#[test]
fn every_sensitivity_matches_central_differences_of_the_rebuilt_model() {
    // Each column dtau/dp against (tau(p + h) - tau(p - h)) / 2h of the model with the link's
    // inertial changed; exact for mass and inertia, O(h^2) for the centre of mass.
    for arm in arms().into_iter().take(2) {
        let chain = chain_from_str(&arm.text, arm.name, &arm.spec).unwrap();
        let params = InertialParameter::all(&chain);
        let model = Model::new(&chain).unwrap();
        let mut ws = Workspace::new(&model);
        let n = chain.dof();
        let (q, qd, qdd): (Vec<f64>, Vec<f64>, Vec<f64>) = (
            (0..n).map(|i| 0.4 - 0.3 * i as f64).collect(),
            vec![0.7; n],
            vec![-1.1; n],
        );
        let s = torque_sensitivity(&chain, &model, &mut ws, [&q, &qd, &qdd], &params);
        let h = 1e-5;
        for (k, p) in params.iter().enumerate() {
            let shifted = |d: f64| {
                let e = [InertialError {
                    parameter: p.clone(),
                    value: d,
                }];
                let inertials = dynamics::inertial_errors::perturbed_inertials(&chain, &e).unwrap();
                let m = Model::with_link_inertials(&chain, &inertials).unwrap();
                let mut w = Workspace::new(&m);
                dynamics::rnea(&m, &mut w, &q, &qd, &qdd).to_vec()
            };
            // A mass is linear and may be 0 (the PUMA's link 1): a forward difference.
            let mass = matches!(
                p.quantity,
                chainacc::dynamics::parameters::InertialQuantity::Mass
            );
            let (up, down, span) = if mass {
                (shifted(h), shifted(0.0), h)
            } else {
                (shifted(h), shifted(-h), 2.0 * h)
            };
            for i in 0..n {
                let fd = (up[i] - down[i]) / span;
                assert!(
                    (s[(i, k)] - fd).abs() < 1e-6 * (1.0 + fd.abs()),
                    "{} {}: joint {i}: {} vs {fd}",
                    arm.name,
                    p.name(),
                    s[(i, k)]
                );
            }
        }
    }
}

#[test]
fn centre_of_mass_errors_are_linear_to_first_order_only() {
    // Halving a centre-of-mass error quarters the gap between the linear and the exact torque
    // error; mass and inertia errors have no gap at all.
    let arm = &arms()[1];
    let chain = chain_from_str(&arm.text, arm.name, &arm.spec).unwrap();
    let model = Model::new(&chain).unwrap();
    let mut ws = Workspace::new(&model);
    let (q, qd, qdd) = ([0.3, -0.6, 1.1, 0.7, -0.9, 2.0], [0.5; 6], [1.0; 6]);
    let mut gap = |text: &str| {
        let e = errors_from_yaml(text, "e.yaml", &chain).unwrap();
        let t = torque_errors(&chain, &model, &mut ws, [&q, &qd, &qdd], &e).unwrap();
        (0..6)
            .map(|i| (t.exact[i] - t.linear[i]).abs())
            .fold(0.0, f64::max)
    };
    let g1 = gap("link3.com.x: 20 mm\nlink3.com.y: -10 mm\nlink2.com.z: 30 mm");
    let g2 = gap("link3.com.x: 10 mm\nlink3.com.y: -5 mm\nlink2.com.z: 15 mm");
    assert!(g1 > 1e-6, "gap {g1}");
    assert!((g1 / g2 - 4.0).abs() < 1e-3, "ratio {}", g1 / g2);
    let g3 =
        gap("link2.mass: 5%\nlink3.inertia.ixy: 0.01\nlink2.inertia.izz: -10%\nlink4.mass: 0.2 kg");
    assert!(g3 < 1e-12, "mass and inertia gap {g3}");
}

#[test]
fn parameter_names_and_values_are_checked() {
    let arm = &arms()[1];
    let chain = chain_from_str(&arm.text, arm.name, &arm.spec).unwrap();
    let err = |t: &str| {
        errors_from_yaml(t, "e.yaml", &chain)
            .unwrap_err()
            .to_string()
    };
    let e = err("link3.mas: 1%");
    assert!(
        e.starts_with("e.yaml:1: ") && e.contains("did you mean 'link3.mass'?"),
        "{e}"
    );
    // A message about a key names the key's line.
    let e = err("link2.mass: 1%\n# a comment\nlink2.com.x: 2 kg");
    assert!(e.starts_with("e.yaml:3: link2.com.x"), "{e}");
    let e = err("lnk3.mass: 1%");
    assert!(
        e.contains("no link 'lnk3'") && e.contains("did you mean 'link3.mass'?"),
        "{e}"
    );
    let e = err("base_link.mass: 1 kg");
    assert!(
        e.contains("no link 'base_link' moves with the chain"),
        "{e}"
    );
    let e = err("link2.inertia.ixy: 1%");
    assert!(e.contains("relative error of the nominal value 0"), "{e}");
    let e = err("link2.mass: 2 mm");
    assert!(e.contains("link2.mass") && e.contains("unit 'mm'"), "{e}");
    let e = err("link2.com.x: 2 kg");
    assert!(
        e.contains("link2.com.x") && e.contains("unit 'kg'") && e.contains("m, cm, mm, um"),
        "{e}"
    );
    assert!(err("[1, 2]").contains("expected a mapping"));
    assert!(err("{}").contains("no parameters"));
    for e in ["link3.mas: 1%", "link2.mass: {sigma: 1}", "link2.mass: abc"] {
        assert!(!err(e).contains('\n'), "{e}");
    }
    // A negative mass is refused when the errors are applied.
    let model = Model::new(&chain).unwrap();
    let mut ws = Workspace::new(&model);
    let e = errors_from_yaml("link2.mass: -200%", "e.yaml", &chain).unwrap();
    let z = [0.0; 6];
    let msg = torque_errors(&chain, &model, &mut ws, [&z, &z, &z], &e).unwrap_err();
    assert!(
        matches!(msg, Error::Dynamics(_)) && msg.to_string().contains("negative"),
        "{msg}"
    );
    // Units and percentages (link4's izz, link axes, is Iyy = 1.3e-3 of its DH frame, turned by
    // the inertial's rpy).
    let e = errors_from_yaml(
        "link2.mass: 150 g\nlink3.com.z: 2mm\nlink4.inertia.izz: 50%",
        "e",
        &chain,
    )
    .unwrap();
    let v: Vec<f64> = e.iter().map(|e| e.value).collect();
    assert!(
        (v[0] - 0.15).abs() < 1e-15
            && (v[1] - 0.002).abs() < 1e-15
            && (v[2] - 0.65e-3).abs() < 1e-15,
        "{v:?}"
    );
}

#[test]
fn allowed_inertial_errors_use_the_allowed_torque_exactly() {
    let arm = &arms()[1];
    let chain = chain_from_str(&arm.text, arm.name, &arm.spec).unwrap();
    let model = Model::new(&chain).unwrap();
    let mut ws = Workspace::new(&model);
    let params: Vec<InertialParameter> = InertialParameter::all(&chain)
        .into_iter()
        .filter(|p| p.nominal(&chain) != 0.0)
        .collect();
    let q = [0.0, 0.8, 3.0, 0.0, 0.8, 0.0];
    let s = torque_sensitivity(&chain, &model, &mut ws, [&q, &[0.3; 6], &[1.0; 6]], &params);
    let allowed = [2.0, 1.0, 0.5, 0.1, 0.1, 0.05];
    // Mixed units need scales for equal errors.
    assert!(allowed_inertial_errors(&s, &params, &allowed, Method::EqualErrors, None).is_err());
    let scales = relative_scales(&chain, &params).unwrap();
    for method in [Method::EqualErrors, Method::EqualEffects] {
        let a = allowed_inertial_errors(&s, &params, &allowed, method, Some(&scales)).unwrap();
        for (i, row) in a.per_joint.iter().enumerate() {
            // Each joint's allowed errors, as a worst case, give exactly its allowed torque error.
            let worst: f64 = row
                .iter()
                .enumerate()
                .filter_map(|(k, t)| t.value().map(|v| s[(i, k)].abs() * v))
                .sum();
            let acting = (0..params.len()).any(|k| s[(i, k)] != 0.0);
            if acting {
                assert!(
                    (worst - allowed[i]).abs() < 1e-9 * allowed[i],
                    "{method:?} joint {i}: {worst}"
                );
            }
        }
        // The combined ones hold for every joint.
        let dp: Vec<f64> = a
            .combined
            .iter()
            .map(|t| t.value().unwrap_or(0.0))
            .collect();
        for i in 0..6 {
            let worst: f64 = (0..params.len()).map(|k| s[(i, k)].abs() * dp[k]).sum();
            assert!(worst <= allowed[i] * (1.0 + 1e-12), "{method:?} joint {i}");
        }
    }
    // Equal errors with relative scales: every parameter the same percentage.
    let a =
        allowed_inertial_errors(&s, &params, &allowed, Method::EqualErrors, Some(&scales)).unwrap();
    let text = chainacc::report::dynamics::allowed_inertial_text(&a);
    assert!(
        text.contains("by equal errors") && text.contains("link2.mass"),
        "{text}"
    );
    let pct: Vec<f64> = a
        .combined
        .iter()
        .zip(&scales)
        .map(|(t, c)| t.value().unwrap() / c)
        .collect();
    assert!(pct.iter().all(|p| (p - pct[0]).abs() < 1e-12 * pct[0]));
}

#[test]
fn base_parameters_explain_the_regressor() {
    for arm in arms() {
        let chain = chain_from_str(&arm.text, arm.name, &arm.spec).unwrap();
        let model = Model::new(&chain).unwrap();
        let ids = base_parameters(&chain, &model, &IdentifyOptions::default()).unwrap();
        let p = ids.parameters.len();
        assert_eq!(p, 10 * chain.motions().len());
        assert_eq!(ids.rank, ids.base.len(), "{}", arm.name);
        assert_eq!(
            ids.rank + ids.regrouped.len() + ids.no_effect.len(),
            p,
            "{}",
            arm.name
        );
        assert!(ids.rank < p, "{}: some parameters always regroup", arm.name);
        // At states not used for the identification, Y pi = Y_base pi_base, and every regrouped
        // column is the combination found.
        let mut ws = Workspace::new(&model);
        let n = chain.dof();
        let pi = model.parameters();
        let q: Vec<f64> = (0..n).map(|i| 0.37 * i as f64 - 0.5).collect();
        let (qd, qdd) = (vec![0.9; n], vec![-0.6; n]);
        let y = dynamics::regressor(&model, &mut ws, &q, &qd, &qdd).clone();
        let tau = &y * DVector::from_vec(pi);
        let scale = 1.0 + tau.abs().max();
        let base_tau: DVector<f64> = ids
            .base
            .iter()
            .map(|b| y.column(b.parameter) * b.value)
            .fold(DVector::zeros(n), |a, c| a + c);
        assert!(
            (&tau - base_tau).abs().max() < 1e-8 * scale,
            "{}: base parameters",
            arm.name
        );
        for r in &ids.regrouped {
            let combo = r
                .same_effect_as
                .iter()
                .fold(DVector::zeros(n), |a, (k, c)| a + y.column(*k) * *c);
            let d = (y.column(r.parameter) - combo).abs().max();
            assert!(
                d < 1e-8 * (1.0 + y.abs().max()),
                "{}: {} regrouped",
                arm.name,
                ids.parameters[r.parameter]
            );
        }
        for &k in &ids.no_effect {
            assert!(
                y.column(k).abs().max() < 1e-9 * (1.0 + y.abs().max()),
                "{}: {}",
                arm.name,
                ids.parameters[k]
            );
        }
        eprintln!("{}: rank {} of {}", arm.name, ids.rank, p);
    }
}

#[test]
fn known_regroupings_of_the_first_joint() {
    // Joint 1 of the R-R-R turns about the fixed vertical axis: of its body only izz acts, and
    // the mass of body 2 (on joint 2's axis, which is fixed in body 1) cannot be told from
    // body 1's parameters.
    let arm = &arms()[0];
    let chain = chain_from_str(&arm.text, arm.name, &arm.spec).unwrap();
    let model = Model::new(&chain).unwrap();
    let ids = base_parameters(&chain, &model, &IdentifyOptions::default()).unwrap();
    let idx = |n: &str| ids.parameters.iter().position(|p| p == n).unwrap();
    for p in ["m", "mx", "my", "mz", "ixx", "ixy", "iyy", "ixz", "iyz"] {
        assert!(
            ids.no_effect.contains(&idx(&format!("joint1.body.{p}"))),
            "joint1.body.{p}"
        );
    }
    assert!(
        ids.base
            .iter()
            .any(|b| b.parameter == idx("joint1.body.izz"))
    );
    assert!(!ids.base.iter().any(|b| b.parameter == idx("joint2.body.m")));
    // The R-R-R has 3 + 7 + 7 = ... base parameters; record it.
    eprintln!("rrr: rank {}", ids.rank);
    // The same seed gives the same result.
    let again = base_parameters(&chain, &model, &IdentifyOptions::default()).unwrap();
    assert_eq!(ids, again);
}

#[test]
fn acceleration_errors_of_the_actual_robot_under_nominal_torques() {
    use chainacc::dynamics::inertial_errors::acceleration_errors;
    let arm = &arms()[1];
    let chain = chain_from_str(&arm.text, arm.name, &arm.spec).unwrap();
    let model = Model::new(&chain).unwrap();
    let mut ws = Workspace::new(&model);
    let (q, qd, qdd) = ([0.3, -0.6, 1.1, 0.7, -0.9, 2.0], [0.5; 6], [1.0; 6]);
    let mut gap = |pct: f64| {
        let text = format!("link2.mass: {pct}%\nlink3.mass: {pct}%\nlink3.inertia.izz: {pct}%");
        let e = errors_from_yaml(&text, "e.yaml", &chain).unwrap();
        let a = acceleration_errors(&chain, &model, &mut ws, [&q, &qd, &qdd], &e).unwrap();
        // The tool's error is J_t dq''.
        let jt = chainacc::jacobian::tool(&chain, &q) * DVector::from_column_slice(&a.joint_exact);
        assert!((0..6).all(|i| (jt[i] - a.tool[i]).abs() < 1e-14));
        let size = a.joint_exact.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let g = (0..6)
            .map(|i| (a.joint_exact[i] - a.joint_linear[i]).abs())
            .fold(0.0, f64::max);
        (size, g)
    };
    let (s1, g1) = gap(2.0);
    let (s2, g2) = gap(1.0);
    assert!(s1 > 1e-3 && (s1 / s2 - 2.0).abs() < 0.05, "sizes {s1} {s2}");
    assert!(
        (g1 / g2 - 4.0).abs() < 0.05,
        "second-order gap ratio {}",
        g1 / g2
    );
}
