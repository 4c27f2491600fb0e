//! Every real URDF in the repository loads and gives the right kinematics.
//!
//! The files are enumerated (`robots/*.urdf` and `tests/data/reference/urdf/*.urdf`), so a new
//! one is covered without editing this test:
//!
//! * each loads with its default chain (the root link to the only leaf) or, when it has several
//!   leaves, with the tip of its Pinocchio reference (or, without one, the tip
//!   [`urdf::guess_tip`] chooses);
//! * where a Pinocchio reference (`tests/data/reference/pinocchio/ref_*.json`) was computed on the
//!   same URDF text (matched by content: `robots/ur5.urdf` and `robots/panda.urdf` are copies of
//!   the reference files), FK agrees with it to 1e-10 and the three Jacobians to 1e-9 at its
//!   configurations, on its base and tip;
//! * every file, with or without a reference: the product of exponentials equals URDF frame
//!   chaining (1e-12) and the tool-point and space Jacobians equal central differences of FK
//!   (1e-8) at random configurations within the joint limits.

use chainacc::urdf::{self, ChainSpec};
use chainacc::{Chain, fk, jacobian};
use nalgebra::Vector3;
use rand::SeedableRng;
use rand_pcg::Pcg64;
use std::path::Path;

use crate::common;
use common::compare::{FD_STEP, FD_TOL, twist_of};
use common::fixtures::{name_of, random_q, repo, urdf_files};
use common::json::str_of;
use common::reference::{check_reference, references, references_of, spec_of};

/// The chain a file loads by default, or with `tip` when the file has several leaves.
fn default_chain(path: &Path, tip: Option<&str>) -> Chain {
    let name = name_of(path);
    match urdf::load_chain(path, &ChainSpec::default()) {
        Ok(c) => c,
        Err(e) => {
            let msg = e.to_string();
            assert!(
                msg.contains("several leaf links"),
                "{name}: the default chain fails for another reason than several leaves: {msg}"
            );
            let tip = match tip {
                Some(t) => t.to_string(),
                None => {
                    urdf::guess_tip_in_file(path, None)
                        .unwrap_or_else(|e| panic!("{name}: no tip can be guessed: {e}"))
                        .tip
                }
            };
            let spec = ChainSpec {
                tip: Some(tip.clone()),
                ..Default::default()
            };
            urdf::load_chain(path, &spec)
                .unwrap_or_else(|e| panic!("{name}: does not load with tip '{tip}': {e}"))
        }
    }
}

#[test]
fn every_urdf_loads_with_its_default_or_reference_chain() {
    let refs = references();
    for path in urdf_files() {
        let text = std::fs::read_to_string(&path).expect("URDF text");
        let mine = references_of(&text, &refs);
        let tip = mine.first().map(|r| str_of(&r.json, "tip_link"));
        let chain = default_chain(&path, tip);
        assert!(chain.dof() >= 1, "{}: no moving joint", name_of(&path));
        eprintln!(
            "{}: {} -> {}, {} ({} reference(s))",
            name_of(&path),
            chain.base_link(),
            chain.tip_link(),
            chain.type_string(),
            mine.len()
        );
    }
}

#[test]
fn copies_in_robots_are_the_reference_files() {
    // robots/ur5.urdf and robots/panda.urdf are byte-identical copies of the reference URDFs, so
    // the Pinocchio values check them too. A robots/ file named after a reference robot must stay
    // one (or the reference would silently stop covering it).
    let refs = references();
    for r in &refs {
        let robot = str_of(&r.json, "robot");
        let candidate = repo("robots").join(format!("{robot}.urdf"));
        if candidate.is_file() {
            let text = std::fs::read_to_string(&candidate).expect("URDF text");
            assert!(
                text == r.urdf_text,
                "{} differs from tests/data/reference/urdf/{}, the file {} was computed on",
                name_of(&candidate),
                str_of(&r.json, "urdf"),
                r.file
            );
        }
    }
    for name in ["ur5", "panda"] {
        let text = std::fs::read_to_string(repo("robots").join(format!("{name}.urdf"))).unwrap();
        assert!(
            !references_of(&text, &refs).is_empty(),
            "robots/{name}.urdf matches no reference"
        );
    }
}

#[test]
fn urdfs_with_a_pinocchio_reference_match_it() {
    let refs = references();
    let mut covered = std::collections::HashSet::new();
    for path in urdf_files() {
        let text = std::fs::read_to_string(&path).expect("URDF text");
        for r in references_of(&text, &refs) {
            let spec = spec_of(&r.json);
            let what = format!("{} against {}", name_of(&path), r.file);
            let chain = urdf::load_chain(&path, &spec).unwrap_or_else(|e| panic!("{what}: {e}"));
            let (p, j) = check_reference(&chain, &r.json, &what);
            eprintln!("{what}: largest pose error {p:.1e}, largest Jacobian error {j:.1e}");
            covered.insert(r.file.clone());
        }
    }
    // Every reference is used by at least one file.
    for r in &refs {
        assert!(covered.contains(&r.file), "{} matches no URDF file", r.file);
    }
}

/// PoE FK against frame chaining, and the tool-point and space Jacobians against central
/// differences, at random configurations; returns the largest errors.
fn check_self_consistency(chain: &Chain, what: &str, rng: &mut Pcg64) -> (f64, f64) {
    let (mut worst_fk, mut worst_fd) = (0.0f64, 0.0f64);
    for k in 0..200 {
        let q = random_q(chain, rng);
        let poe = fk::tool_pose(chain, &q).to_homogeneous();
        let frames = fk::frame_chaining(chain, &q).to_homogeneous();
        let d = (poe - frames).abs().max();
        assert!(
            d < 1e-12,
            "{what} configuration {k}: PoE and frame chaining differ by {d:e}"
        );
        worst_fk = worst_fk.max(d);
        let jp = jacobian::point(chain, &q);
        let js = jacobian::space(chain, &q);
        let t_inv = fk::tool_pose(chain, &q).inverse().to_homogeneous();
        for i in 0..chain.dof() {
            let step = |h: f64| {
                let mut x = q.clone();
                x[i] += h;
                fk::tool_pose(chain, &x).to_homogeneous()
            };
            let dt = (step(FD_STEP) - step(-FD_STEP)) / (2.0 * FD_STEP);
            let dp = Vector3::new(dt[(0, 3)], dt[(1, 3)], dt[(2, 3)]);
            let e = (jp.column(i) - dp).abs().max();
            assert!(
                e < FD_TOL,
                "{what} configuration {k}: point Jacobian column {i} off by {e:e}"
            );
            let s = twist_of(&(dt * t_inv));
            let e2 = (0..6).fold(0.0f64, |m, r| m.max((js[(r, i)] - s[r]).abs()));
            assert!(
                e2 < FD_TOL,
                "{what} configuration {k}: space Jacobian column {i} off by {e2:e}"
            );
            worst_fd = worst_fd.max(e).max(e2);
        }
    }
    (worst_fk, worst_fd)
}

#[test]
fn every_urdf_is_self_consistent_at_random_configurations() {
    let refs = references();
    let mut rng = Pcg64::seed_from_u64(5);
    for path in urdf_files() {
        let text = std::fs::read_to_string(&path).expect("URDF text");
        let mine = references_of(&text, &refs);
        let tip = mine.first().map(|r| str_of(&r.json, "tip_link"));
        let chain = default_chain(&path, tip);
        let what = name_of(&path);
        let (f, d) = check_self_consistency(&chain, &what, &mut rng);
        eprintln!(
            "{what}: PoE vs frame chaining {f:.1e}, Jacobians vs central differences {d:.1e}"
        );
    }
}
