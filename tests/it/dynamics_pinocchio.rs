//! Dynamics against Pinocchio 4.1.0 (`tests/data/reference/pinocchio/dyn_*.json`): RNEA torques,
//! the CRBA mass matrix and the gravity torques of the UR5, the Panda and the Kinova arm at five
//! seeded states each, to 1e-9.
//!
//! The references' conventions (read from each file and checked here): gravity (0, 0, -9.81)
//! m/s^2 in the base frame; every link rigidly attached to a chain link counts, through fixed
//! joints and through joints off the chain locked at 0 (`locked_joints`: the Panda's fingers, with
//! its hand, hang below the tip `panda_link8` and count); links above the base do not move.

use crate::common;
use chainacc::dynamics::{self, Model, Workspace};
use common::json::{matrix_of, str_of, vec_of};
use common::reference::{check_joint_names, load, read_json};
use nalgebra::Vector3;

/// How far chainacc may be from Pinocchio (N m, kg m^2).
const TOL: f64 = 1e-9;

/// Compares every sample of `dyn_<robot>.json`; returns the largest differences of tau, M, g.
fn check(robot: &str) -> [f64; 3] {
    let r = read_json(&format!("dyn_{robot}.json"));
    let chain = load(&r);
    check_joint_names(&chain, &r, robot);
    let g = vec_of(&r, "gravity");
    assert_eq!(g, [0.0, 0.0, -9.81], "{robot}: gravity of the reference");
    let conventions = str_of(&r["conventions"], "inertia");
    assert!(
        conventions.contains("locked off-chain joints"),
        "{robot}: {conventions}"
    );
    // The locked joints are off the chain: their child links are on the chain's bodies.
    let locked: Vec<&str> = r["locked_joints"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    assert!(
        locked
            .iter()
            .all(|j| chain.joints().iter().all(|c| c.name != *j))
    );
    let model = Model::new(&chain)
        .unwrap()
        .with_gravity(Vector3::new(g[0], g[1], g[2]))
        .unwrap();
    let mut ws = Workspace::new(&model);
    let mut worst = [0.0f64; 3];
    for (k, s) in r["samples"].as_array().unwrap().iter().enumerate() {
        let (q, v, a) = (vec_of(s, "q"), vec_of(s, "v"), vec_of(s, "a"));
        let what = format!("{robot} sample {k}");
        let tau = dynamics::rnea(&model, &mut ws, &q, &v, &a).to_vec();
        let d_tau = diff(&tau, &vec_of(s, "tau"));
        let m = dynamics::mass_matrix(&model, &mut ws, &q).clone();
        let d_m = (m - matrix_of(s, "mass_matrix")).abs().max();
        let gq = dynamics::gravity_torque(&model, &mut ws, &q).to_vec();
        let d_g = diff(&gq, &vec_of(s, "gravity_torque"));
        assert!(d_tau < TOL, "{what}: tau differs by {d_tau:e}");
        assert!(d_m < TOL, "{what}: M differs by {d_m:e}");
        assert!(d_g < TOL, "{what}: g differs by {d_g:e}");
        for (w, d) in worst.iter_mut().zip([d_tau, d_m, d_g]) {
            *w = w.max(d);
        }
    }
    eprintln!(
        "{robot}: largest differences tau {:.1e} N m, M {:.1e}, g {:.1e} N m",
        worst[0], worst[1], worst[2]
    );
    worst
}

fn diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

#[test]
fn ur5_matches_pinocchio() {
    check("ur5");
}

#[test]
fn panda_with_its_hand_and_fingers_matches_pinocchio() {
    check("panda");
}

#[test]
fn kinova_matches_pinocchio() {
    check("kinova");
}
