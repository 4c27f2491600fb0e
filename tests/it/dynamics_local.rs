//! The local-frame, per-joint specialised RNEA ([`dynamics::rnea`] on chains of at most 8
//! motions) against the base-frame recursion ([`dynamics::rnea_base_frame`]) to 1e-12 N m: the
//! UR5, the Panda, the PUMA 560, the R-R-R, random chains (unit and general axes, origins with
//! no rotation, one about a unit axis and general ones, revolute and prismatic joints, a mimic
//! joint) at random states, with gravity in any direction. The Pinocchio references
//! (`tests/dynamics_pinocchio.rs`) go through `rnea` too, so they check the local recursion.

use chainacc::dynamics::{self, Model, Workspace};
use chainacc::urdf::{ChainSpec, chain_from_str};
use chainacc::{Chain, load_chain};
use nalgebra::Vector3;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

use crate::common;
use common::fixtures::repo;

const TOL: f64 = 1e-12;

/// Compares `rnea` with `rnea_base_frame` at `samples` random states; returns the largest
/// torque (N m) seen, so that callers can check the comparison was not trivial.
fn check(chain: &Chain, what: &str, samples: usize, rng: &mut Pcg64) -> f64 {
    let n = chain.dof();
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
        let mut ws = Workspace::new(&model);
        for k in 0..samples {
            let mut r = |s: f64| (0..n).map(|_| rng.random_range(-s..s)).collect::<Vec<_>>();
            let (q, qd, qdd) = (r(3.0), r(2.0), r(4.0));
            let fast = dynamics::rnea(&model, &mut ws, &q, &qd, &qdd).to_vec();
            let general = dynamics::rnea_base_frame(&model, &mut ws, &q, &qd, &qdd).to_vec();
            for (i, (a, b)) in fast.iter().zip(&general).enumerate() {
                assert!(
                    (a - b).abs() <= TOL * b.abs().max(1.0),
                    "{what} sample {k} joint {i}: local {a} vs base frame {b} (q {q:?})"
                );
                largest = largest.max(b.abs());
            }
        }
    }
    largest
}

#[test]
fn bundled_robots() {
    let mut rng = Pcg64::seed_from_u64(13);
    for name in ["ur5", "panda", "puma560", "rrr"] {
        let path = repo(&format!("robots/{name}.urdf"));
        let chain = load_chain(&path, &ChainSpec::default()).unwrap_or_else(|_| {
            let tip = chainacc::urdf::guess_tip_in_file(&path, None).unwrap().tip;
            let spec = ChainSpec {
                tip: Some(tip),
                ..Default::default()
            };
            load_chain(&path, &spec).unwrap()
        });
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
