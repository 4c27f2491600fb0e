//! The inverse dynamics ([`dynamics::rnea`], [`dynamics::gravity_torque`],
//! [`dynamics::velocity_torque`]: the recursion in the bodies' frames, specialised per joint)
//! against the tests' base-frame recursion ([`common::rnea::rnea_base_frame`]) to 1e-12 N m (or
//! 1e-12 relative above 1 N m): the UR5, the Panda, the PUMA 560, the R-R-R, random chains (unit
//! and general axes, origins with no rotation, one about a unit axis and general ones, revolute
//! and prismatic joints, a mimic joint), chains longer than the compiled kernels (9 to 14
//! joints) and geometries changed by geometric errors (axes off their frames' origins), at
//! random states, with gravity in any direction. The Pinocchio references
//! (`dynamics_pinocchio.rs`) go through `rnea` too.

use chainacc::dynamics::geometric_errors::actual_model;
use chainacc::dynamics::{self, Model, Workspace};
use chainacc::errors::{ErrorModel, ParameterSet};
use chainacc::urdf::{ChainSpec, chain_from_str};
use chainacc::{Chain, load_chain};
use nalgebra::Vector3;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

use crate::common;
use common::fixtures::repo;
use common::rnea::rnea_base_frame;

const TOL: f64 = 1e-12;

/// Asserts `fast` equals the reference `reference` to [`TOL`] times the scale of the torques
/// (their largest magnitude, at least 1 N m: rounding is relative to the whole sum, and a joint
/// whose torque cancels to 0 carries the others' rounding); returns the largest reference entry.
#[track_caller]
fn agree(fast: &[f64], reference: &[f64], what: &str) -> f64 {
    assert_eq!(fast.len(), reference.len(), "{what}: lengths");
    let largest = reference.iter().fold(0.0f64, |m, b| m.max(b.abs()));
    for (i, (a, b)) in fast.iter().zip(reference).enumerate() {
        assert!(
            (a - b).abs() <= TOL * largest.max(1.0),
            "{what} joint {i}: local {a} vs base frame {b} (largest {largest})"
        );
    }
    largest
}

/// Compares `rnea`, `gravity_torque` and `velocity_torque` of `model` with the base-frame
/// reference at `samples` random states; returns the largest torque (N m) seen, so that callers
/// can check the comparison was not trivial.
fn check_model(model: &Model, what: &str, samples: usize, rng: &mut Pcg64) -> f64 {
    let n = model.dof();
    let mut ws = Workspace::new(model);
    let mut largest = 0.0f64;
    for k in 0..samples {
        let mut r = |s: f64| (0..n).map(|_| rng.random_range(-s..s)).collect::<Vec<_>>();
        let (q, qd, qdd) = (r(3.0), r(2.0), r(4.0));
        let z = vec![0.0; n];
        let at = format!("{what} sample {k} (q {q:?})");
        let tau = dynamics::rnea(model, &mut ws, &q, &qd, &qdd).to_vec();
        largest = largest.max(agree(
            &tau,
            &rnea_base_frame(model, &q, &qd, &qdd, true),
            &at,
        ));
        let g = dynamics::gravity_torque(model, &mut ws, &q).to_vec();
        agree(
            &g,
            &rnea_base_frame(model, &q, &z, &z, true),
            &format!("{at}, g(q)"),
        );
        let c = dynamics::velocity_torque(model, &mut ws, &q, &qd).to_vec();
        agree(
            &c,
            &rnea_base_frame(model, &q, &qd, &z, false),
            &format!("{at}, c(q, q')"),
        );
    }
    largest
}

/// [`check_model`] on the model of `chain` under standard gravity and a random one.
fn check(chain: &Chain, what: &str, samples: usize, rng: &mut Pcg64) -> f64 {
    let mut largest = 0.0f64;
    for gravity in [
        Vector3::new(0.0, 0.0, -9.81),
        Vector3::new(
            rng.random_range(-5.0..5.0),
            rng.random_range(-5.0..5.0),
            3.0,
        ),
    ] {
        let model = Model::new(chain).unwrap().with_gravity(gravity).unwrap();
        largest = largest.max(check_model(&model, what, samples, rng));
    }
    largest
}

fn bundled(name: &str) -> Chain {
    let path = repo(&format!("robots/{name}.urdf"));
    load_chain(&path, &ChainSpec::default()).unwrap_or_else(|_| {
        let tip = chainacc::urdf::guess_tip_in_file(&path, None).unwrap().tip;
        let spec = ChainSpec {
            tip: Some(tip),
            ..Default::default()
        };
        load_chain(&path, &spec).unwrap()
    })
}

#[test]
fn bundled_robots() {
    let mut rng = Pcg64::seed_from_u64(13);
    for name in ["ur5", "panda", "puma560", "rrr"] {
        let chain = bundled(name);
        assert!(chain.kernel().is_some(), "{name}: compiled");
        let largest = check(&chain, name, 200, &mut rng);
        assert!(
            largest > 1.0,
            "{name}: torques {largest} N m are not trivial"
        );
    }
}

/// A random serial chain as URDF: `joints` joints with random origins (none, one unit axis or a
/// general rotation), axes (unit, negative unit or general), kinds and inertials; with `mimic`
/// the third joint follows the second.
fn random_urdf(rng: &mut Pcg64, joints: usize, mimic: bool) -> String {
    let mut s = String::from("<robot name=\"random\">\n<link name=\"l0\"/>\n");
    for i in 1..=joints {
        let (ixx, iyy) = (rng.random_range(0.01..0.2), rng.random_range(0.01..0.2));
        s += &format!(
            "<link name=\"l{i}\"><inertial><origin xyz=\"{} {} {}\" rpy=\"{} 0 {}\"/>\
             <mass value=\"{}\"/><inertia ixx=\"{ixx}\" ixy=\"0.01\" ixz=\"-0.005\" \
             iyy=\"{iyy}\" iyz=\"0.002\" izz=\"{}\"/></inertial></link>\n",
            rng.random_range(-0.2..0.2),
            rng.random_range(-0.2..0.2),
            rng.random_range(-0.2..0.2),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(0.5..5.0),
            ixx + iyy - 0.001,
        );
        let rpy = match rng.random_range(0..3) {
            0 => "0 0 0".to_string(),
            1 => ["{} 0 0", "0 {} 0", "0 0 {}"][rng.random_range(0..3)]
                .replace("{}", &rng.random_range(-3.0..3.0f64).to_string()),
            _ => format!(
                "{} {} {}",
                rng.random_range(-3.0..3.0),
                rng.random_range(-1.5..1.5),
                rng.random_range(-3.0..3.0)
            ),
        };
        let axis = match rng.random_range(0..3) {
            0 => ["1 0 0", "0 1 0", "0 0 1"][rng.random_range(0..3)].to_string(),
            1 => ["-1 0 0", "0 -1 0", "0 0 -1"][rng.random_range(0..3)].to_string(),
            _ => {
                let a = Vector3::new(
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                )
                .normalize();
                format!("{} {} {}", a.x, a.y, a.z)
            }
        };
        let kind = if rng.random_range(0..4) == 0 {
            "prismatic"
        } else {
            "revolute"
        };
        let mimic_tag = if mimic && i == 3 {
            "<mimic joint=\"j2\" multiplier=\"-0.7\" offset=\"0.2\"/>"
        } else {
            ""
        };
        s += &format!(
            "<joint name=\"j{i}\" type=\"{kind}\"><parent link=\"l{}\"/><child link=\"l{i}\"/>\
             <origin xyz=\"{} {} {}\" rpy=\"{rpy}\"/><axis xyz=\"{axis}\"/>\
             <limit lower=\"-3\" upper=\"3\" effort=\"1\" velocity=\"1\"/>{mimic_tag}</joint>\n",
            i - 1,
            rng.random_range(-0.5..0.5),
            if rng.random_range(0..2) == 0 {
                0.0
            } else {
                rng.random_range(-0.5..0.5)
            },
            rng.random_range(-0.5..0.5),
        );
    }
    s + "</robot>\n"
}

#[test]
fn random_chains() {
    let mut rng = Pcg64::seed_from_u64(2026);
    for k in 0..60 {
        let joints = rng.random_range(1..=8);
        let mimic = joints >= 3 && k % 4 == 0;
        let text = random_urdf(&mut rng, joints, mimic);
        let what = format!("random chain {k} ({joints} joints, mimic {mimic})");
        let chain = chain_from_str(&text, "random.urdf", &ChainSpec::default())
            .unwrap_or_else(|e| panic!("{what}: {e}\n{text}"));
        assert!(chain.kernel().is_some(), "{what}: compiled");
        let largest = check(&chain, &what, 20, &mut rng);
        assert!(largest > 0.1, "{what}: torques {largest} are not trivial");
    }
}

/// Chains of 9 to 14 joints have no compiled kernel: their placements come from the screws and
/// homes.
#[test]
fn long_chains() {
    let mut rng = Pcg64::seed_from_u64(7);
    for k in 0..12 {
        let joints = rng.random_range(9..=14);
        let text = random_urdf(&mut rng, joints, k % 3 == 0);
        let what = format!("long chain {k} ({joints} joints)");
        let chain = chain_from_str(&text, "random.urdf", &ChainSpec::default())
            .unwrap_or_else(|e| panic!("{what}: {e}\n{text}"));
        assert!(chain.kernel().is_none(), "{what}: longer than a kernel");
        let largest = check(&chain, &what, 10, &mut rng);
        assert!(largest > 0.1, "{what}: torques {largest} are not trivial");
    }
}

/// Models whose geometry was changed by random geometric errors of every parameter (axes and
/// origins moved, so the body-frame screws have a linear part) on the bundled arms.
#[test]
fn changed_geometries() {
    let mut rng = Pcg64::seed_from_u64(41);
    for name in ["ur5", "panda", "puma560", "rrr"] {
        let chain = bundled(name);
        let model = Model::new(&chain).unwrap();
        let em = ErrorModel::new(&chain).unwrap();
        // Every parameter but the DH ones (which describe the whole chain on their own).
        let cat = em.catalogue();
        let all: Vec<usize> = (0..cat.len())
            .filter(|&i| !cat.get(i).name.contains(".dh."))
            .collect();
        for trial in 0..3 {
            let values = all.iter().map(|_| rng.random_range(-0.05..0.05)).collect();
            let set = ParameterSet::with_values(em.catalogue(), all.clone(), values).unwrap();
            let actual = actual_model(&model, &em, &set).unwrap();
            let moved = actual
                .screws()
                .iter()
                .zip(model.screws())
                .any(|(a, b)| (a.v - b.v).norm() > 1e-3);
            assert!(moved, "{name}: the errors move the axes");
            let what = format!("{name} with geometric errors, trial {trial}");
            let largest = check_model(&actual, &what, 20, &mut rng);
            assert!(largest > 1.0, "{what}: torques {largest} are not trivial");
        }
    }
}
