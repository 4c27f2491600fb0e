//! The dynamics' identities, on every bundled and reference arm and on an arm with mimic joints:
//! `M` symmetric positive definite, `tau = M q'' + c + g`, `c = C q'`, `M' - 2C` skew-symmetric,
//! the power balance `q'^T (tau - g) = d/dt (q'^T M q' / 2)` along a motion, `g = dU/dq`, forward
//! dynamics undoing inverse dynamics, and the regressor `Y pi = tau`. Mimic joints are checked
//! against the same arm with the mimic tags removed (an independent rebuild).

use crate::common;
use chainacc::dynamics::{self, Model, Workspace};
use chainacc::urdf::{ChainSpec, chain_from_str, load_chain};
use chainacc::{Chain, Error};
use common::fixtures::repo;
use nalgebra::{DMatrix, DVector};

/// A small deterministic generator of numbers in [-1, 1).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
    fn vec(&mut self, n: usize, scale: f64) -> Vec<f64> {
        (0..n).map(|_| scale * self.next()).collect()
    }
}

/// The mimic arm of `tests/data/mimic` with an inertial on every link (its fixture has none).
fn coupled_text(with_mimic: bool) -> String {
    let text =
        std::fs::read_to_string(repo("tests/data/mimic/arm_with_coupled_joints.urdf")).unwrap();
    let mut out = String::new();
    for (k, line) in text.lines().enumerate() {
        if !with_mimic && line.contains("<mimic") {
            continue;
        }
        let t = line.trim();
        if let Some(name) = t
            .strip_prefix("<link name=\"")
            .and_then(|r| r.strip_suffix("\"/>"))
        {
            let m = 1.0 + 0.3 * k as f64;
            out += &format!(
                "<link name=\"{name}\"><inertial><origin xyz=\"0.1 -0.05 0.08\" rpy=\"0.2 0.1 -0.3\"/>\
                 <mass value=\"{m}\"/><inertia ixx=\"0.02\" ixy=\"0.001\" ixz=\"-0.002\" iyy=\"0.03\" \
                 iyz=\"0.003\" izz=\"0.025\"/></inertial></link>\n"
            );
        } else {
            out += line;
            out += "\n";
        }
    }
    out
}

fn robots() -> Vec<(String, Chain)> {
    let reference = |f: &str, base: &str, tip: &str| {
        let spec = ChainSpec {
            base: Some(base.into()),
            tip: Some(tip.into()),
            tool: None,
        };
        load_chain(repo(&format!("tests/data/reference/urdf/{f}")), &spec).unwrap()
    };
    vec![
        (
            "rrr".into(),
            load_chain(repo("robots/rrr.urdf"), &Default::default()).unwrap(),
        ),
        (
            "puma560".into(),
            load_chain(repo("robots/puma560.urdf"), &Default::default()).unwrap(),
        ),
        (
            "ur5".into(),
            reference("ur5_robot.urdf", "base_link", "tool0"),
        ),
        (
            "panda".into(),
            reference("panda.urdf", "panda_link0", "panda_link8"),
        ),
        (
            "kinova".into(),
            reference("kinova.urdf", "base", "j2s6s200_end_effector"),
        ),
        (
            "coupled".into(),
            chain_from_str(&coupled_text(true), "coupled.urdf", &ChainSpec::default()).unwrap(),
        ),
    ]
}

fn max_abs(a: &[f64]) -> f64 {
    a.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

#[test]
fn equations_of_motion_hold_on_every_arm() {
    for (name, chain) in robots() {
        let model = Model::new(&chain).unwrap();
        let mut ws = Workspace::new(&model);
        let n = chain.dof();
        let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
        for k in 0..6 {
            let (q, qd, qdd) = (rng.vec(n, 2.0), rng.vec(n, 1.5), rng.vec(n, 3.0));
            let what = format!("{name} state {k}");
            let tau = dynamics::rnea(&model, &mut ws, &q, &qd, &qdd).to_vec();
            let m = dynamics::mass_matrix(&model, &mut ws, &q).clone();
            let c = dynamics::velocity_torque(&model, &mut ws, &q, &qd).to_vec();
            let g = dynamics::gravity_torque(&model, &mut ws, &q).to_vec();
            let cm = dynamics::coriolis_matrix(&model, &mut ws, &q, &qd).clone();
            let scale = 1.0 + max_abs(&tau);

            // M symmetric positive definite.
            assert!(
                (&m - m.transpose()).abs().max() < 1e-13 * m.abs().max(),
                "{what}: M symmetric"
            );
            let eig = m.clone().symmetric_eigen().eigenvalues;
            assert!(eig.min() > 0.0, "{what}: M eigenvalues {eig}");

            // tau = M q'' + c + g and c = C q'.
            let split = &m * DVector::from_column_slice(&qdd);
            let cq = &cm * DVector::from_column_slice(&qd);
            for i in 0..n {
                assert!(
                    (tau[i] - split[i] - c[i] - g[i]).abs() < 1e-11 * scale,
                    "{what}: tau split"
                );
                assert!((c[i] - cq[i]).abs() < 1e-11 * scale, "{what}: c = C q'");
            }

            // M' - 2C skew, with M' by central differences along q'.
            let h = 1e-6;
            let shifted =
                |s: f64| -> Vec<f64> { q.iter().zip(&qd).map(|(a, b)| a + s * h * b).collect() };
            let mp = dynamics::mass_matrix(&model, &mut ws, &shifted(1.0)).clone();
            let mm = dynamics::mass_matrix(&model, &mut ws, &shifted(-1.0)).clone();
            let mdot = (mp - mm) / (2.0 * h);
            let nmat = &mdot - &cm * 2.0;
            let skew_err = (&nmat + nmat.transpose()).abs().max();
            assert!(
                skew_err < 1e-6 * (1.0 + mdot.abs().max()),
                "{what}: M' - 2C not skew ({skew_err:e})"
            );

            // Kinetic energy from the bodies' twists is q'^T M q' / 2.
            let ke = dynamics::kinetic_energy(&model, &mut ws, &q, &qd);
            let qdv = DVector::from_column_slice(&qd);
            let quad = 0.5 * qdv.dot(&(&m * &qdv));
            assert!(
                (ke - quad).abs() < 1e-12 * (1.0 + ke),
                "{what}: kinetic energy"
            );

            // g = dU/dq.
            for j in 0..n {
                let mut a = q.clone();
                a[j] += h;
                let up = dynamics::potential_energy(&model, &mut ws, &a);
                a[j] -= 2.0 * h;
                let down = dynamics::potential_energy(&model, &mut ws, &a);
                let fd = (up - down) / (2.0 * h);
                assert!(
                    (fd - g[j]).abs() < 1e-6 * (1.0 + max_abs(&g)),
                    "{what}: g[{j}] vs dU/dq"
                );
            }

            // Forward dynamics undoes inverse dynamics.
            let back = dynamics::forward_dynamics(&model, &mut ws, &q, &qd, &tau)
                .unwrap()
                .to_vec();
            let err: Vec<f64> = back.iter().zip(&qdd).map(|(a, b)| a - b).collect();
            assert!(
                max_abs(&err) < 1e-8 * (1.0 + max_abs(&qdd)),
                "{what}: forward dynamics {err:?}"
            );

            // The regressor reproduces RNEA.
            let y = dynamics::regressor(&model, &mut ws, &q, &qd, &qdd).clone();
            let ypi = &y * DVector::from_vec(model.parameters());
            for i in 0..n {
                assert!(
                    (ypi[i] - tau[i]).abs() < 1e-10 * scale,
                    "{what}: Y pi vs tau {} {}",
                    ypi[i],
                    tau[i]
                );
            }
        }
    }
}

#[test]
fn power_balance_holds_along_a_motion() {
    // q(t) = q0 + A sin(w t + phi): the power of the non-gravity torques is the rate of change of
    // the kinetic energy, d/dt (q'^T M q' / 2) by central differences in time.
    for (name, chain) in robots() {
        let model = Model::new(&chain).unwrap();
        let mut ws = Workspace::new(&model);
        let n = chain.dof();
        let mut rng = Rng(12345);
        let (q0, amp, w, phi) = (
            rng.vec(n, 1.0),
            rng.vec(n, 0.8),
            rng.vec(n, 2.0),
            rng.vec(n, 3.0),
        );
        let state = |t: f64| {
            let q: Vec<f64> = (0..n)
                .map(|i| q0[i] + amp[i] * (w[i] * t + phi[i]).sin())
                .collect();
            let qd: Vec<f64> = (0..n)
                .map(|i| amp[i] * w[i] * (w[i] * t + phi[i]).cos())
                .collect();
            let qdd: Vec<f64> = (0..n)
                .map(|i| -amp[i] * w[i] * w[i] * (w[i] * t + phi[i]).sin())
                .collect();
            (q, qd, qdd)
        };
        for k in 0..8 {
            let t = 0.37 * k as f64;
            let (q, qd, qdd) = state(t);
            let tau = dynamics::rnea(&model, &mut ws, &q, &qd, &qdd).to_vec();
            let g = dynamics::gravity_torque(&model, &mut ws, &q).to_vec();
            let power: f64 = (0..n).map(|i| qd[i] * (tau[i] - g[i])).sum();
            let h = 1e-5;
            let energy = |ws: &mut Workspace, s: f64| {
                let (q, qd, _) = state(s);
                let m = dynamics::mass_matrix(&model, ws, &q).clone();
                let v = DVector::from_vec(qd);
                0.5 * v.dot(&(m * &v))
            };
            let rate = (energy(&mut ws, t + h) - energy(&mut ws, t - h)) / (2.0 * h);
            assert!(
                (power - rate).abs() < 1e-6 * (1.0 + power.abs()),
                "{name} t = {t}: power {power} W, dT/dt {rate} W"
            );
        }
    }
}

#[test]
fn mimic_torques_are_the_virtual_work_of_the_independent_rebuild() {
    // The coupled arm: q3 = -0.5 q2 + 0.2, slide = 0.01 q1. Its generalised forces are B^T tau of
    // the independent arm at the expanded state, and its mass matrix B^T M B.
    let c = chain_from_str(&coupled_text(true), "coupled.urdf", &ChainSpec::default()).unwrap();
    let f = chain_from_str(&coupled_text(false), "free.urdf", &ChainSpec::default()).unwrap();
    assert_eq!((c.dof(), f.dof()), (2, 4));
    let (mc, mf) = (Model::new(&c).unwrap(), Model::new(&f).unwrap());
    let (mut wc, mut wf) = (Workspace::new(&mc), Workspace::new(&mf));
    let b = DMatrix::from_row_slice(4, 2, &[1.0, 0.0, 0.0, 1.0, 0.0, -0.5, 0.01, 0.0]);
    let offset = DVector::from_vec(vec![0.0, 0.0, 0.2, 0.0]);
    for (q, qd, qdd) in [
        ([0.3, -0.7], [0.5, 1.1], [-0.4, 2.0]),
        ([-1.2, 1.4], [-2.0, 0.3], [1.0, -1.0]),
    ] {
        let qf = &b * DVector::from_column_slice(&q) + &offset;
        let qdf = &b * DVector::from_column_slice(&qd);
        let qddf = &b * DVector::from_column_slice(&qdd);
        let tc = dynamics::rnea(&mc, &mut wc, &q, &qd, &qdd).to_vec();
        let tf =
            dynamics::rnea(&mf, &mut wf, qf.as_slice(), qdf.as_slice(), qddf.as_slice()).to_vec();
        let expected = b.transpose() * DVector::from_vec(tf);
        assert!(
            (DVector::from_vec(tc) - &expected).abs().max() < 1e-12,
            "tau"
        );
        let m_c = dynamics::mass_matrix(&mc, &mut wc, &q).clone();
        let m_f = dynamics::mass_matrix(&mf, &mut wf, qf.as_slice()).clone();
        assert!((m_c - b.transpose() * m_f * &b).abs().max() < 1e-12, "M");
    }
}

#[test]
fn a_body_without_any_inertial_is_an_error_naming_its_links() {
    let text =
        std::fs::read_to_string(repo("tests/data/mimic/arm_with_coupled_joints.urdf")).unwrap();
    let chain = chain_from_str(&text, "arm.urdf", &ChainSpec::default()).unwrap();
    let e = Model::new(&chain).unwrap_err();
    assert!(matches!(e, Error::Dynamics(_)));
    let msg = e.to_string();
    assert!(
        msg.contains("joint 'joint1'") && msg.contains("'link1'"),
        "{msg}"
    );
    assert!(!msg.contains('\n'));
    // A massless frame on a body with mass is fine: the R-R-R's tool point, the UR5's tool0.
    let rrr = load_chain(repo("robots/rrr.urdf"), &Default::default()).unwrap();
    let model = Model::new(&rrr).unwrap();
    assert_eq!(model.bodies()[2].links, ["link3", "tool_point"]);
}

#[test]
fn fixed_links_are_merged_by_the_parallel_axis_theorem() {
    // The Panda's last body carries link7, link8, the hand, its TCP frame and both fingers (locked
    // off-chain joints): its mass is the sum of theirs and its first moment the sum of m c.
    let spec = ChainSpec {
        base: Some("panda_link0".into()),
        tip: Some("panda_link8".into()),
        tool: None,
    };
    let chain = load_chain(repo("tests/data/reference/urdf/panda.urdf"), &spec).unwrap();
    let model = Model::new(&chain).unwrap();
    let last = model.bodies().last().unwrap();
    for l in [
        "panda_link7",
        "panda_link8",
        "panda_hand",
        "panda_leftfinger",
        "panda_rightfinger",
    ] {
        assert!(last.links.iter().any(|x| x == l), "{l} in {:?}", last.links);
    }
    let parts: Vec<_> = chain
        .links()
        .iter()
        .filter(|l| last.links.contains(&l.name))
        .collect();
    let mass: f64 = parts
        .iter()
        .filter_map(|l| l.inertial.map(|i| i.mass))
        .sum();
    assert!((last.inertia.mass - mass).abs() < 1e-12);
    let h: nalgebra::Vector3<f64> = parts
        .iter()
        .filter_map(|l| {
            l.inertial
                .map(|i| (l.pose * nalgebra::Point3::from(i.com)).coords * i.mass)
        })
        .sum();
    assert!((last.inertia.first_moment - h).abs().max() < 1e-12);
}
