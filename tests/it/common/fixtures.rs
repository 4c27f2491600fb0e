//! The repository's files and robots: paths, the paper's R-R-R at its point P0, the UR5 and the
//! PUMA 560.

use chainacc::ik::{self, IkOptions, Target};
use chainacc::tolerance::Allowed;
use chainacc::urdf::{self, ChainSpec};
use chainacc::{Chain, screw};
use nalgebra::Vector3;
use std::path::{Path, PathBuf};

// ---------------------------------------------------------------------------------------------
// Paths
// ---------------------------------------------------------------------------------------------

/// The repository's root folder.
pub(crate) fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A path inside the repository.
pub(crate) fn repo(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

/// A path inside the repository, as a string (for argument lists of `&str`).
pub(crate) fn path(rel: &str) -> String {
    format!("{}/{rel}", env!("CARGO_MANIFEST_DIR"))
}

/// A path relative to the repository root when it is inside it, for messages.
pub(crate) fn name_of(p: &Path) -> String {
    p.strip_prefix(root()).unwrap_or(p).display().to_string()
}

/// The section `key:` of the bundled R-R-R config (`configs/rrr.yaml`), its YAML text: its first
/// line, then up to the next top-level key (e.g. `geometric_errors`, `dynamics`).
pub(crate) fn rrr_section(key: &str) -> String {
    let text = std::fs::read_to_string(repo("configs/rrr.yaml")).unwrap();
    let start = text.find(&format!("\n{key}:")).expect(key) + 1;
    let mut section = String::new();
    for (k, line) in text[start..].lines().enumerate() {
        if k > 0 && line.starts_with(|c: char| c.is_ascii_alphabetic()) {
            break;
        }
        section.push_str(line);
        section.push('\n');
    }
    section
}

/// The bundled R-R-R (`robots/rrr.urdf`).
pub(crate) fn rrr_urdf() -> PathBuf {
    repo("robots/rrr.urdf")
}

/// The UR5 of the Pinocchio reference (`tests/data/reference/urdf/ur5_robot.urdf`).
pub(crate) fn ur5_urdf() -> PathBuf {
    repo("tests/data/reference/urdf/ur5_robot.urdf")
}

/// The bundled PUMA 560 (`robots/puma560.urdf`).
pub(crate) fn puma_urdf() -> PathBuf {
    repo("robots/puma560.urdf")
}

/// Every URDF file of `robots/` and `tests/data/reference/urdf/`, sorted.
pub(crate) fn urdf_files() -> Vec<PathBuf> {
    let mut files = Vec::new();
    for dir in ["robots", "tests/data/reference/urdf"] {
        let entries = std::fs::read_dir(repo(dir)).unwrap_or_else(|e| panic!("{dir}: {e}"));
        for e in entries {
            let p = e.expect("folder entry").path();
            if p.extension()
                .is_some_and(|x| x.eq_ignore_ascii_case("urdf"))
            {
                files.push(p);
            }
        }
    }
    files.sort();
    assert!(
        files.len() >= 7,
        "expected at least the 7 bundled URDFs, found {files:?}"
    );
    files
}

/// The files the bundled analysis writes besides its figures and report.
pub(crate) const BUNDLED_OUTPUTS: [&str; 5] = [
    "summary.json",
    "P0_corners.csv",
    "AB.csv",
    "CD.csv",
    "DE.csv",
];

// ---------------------------------------------------------------------------------------------
// The paper's R-R-R
// ---------------------------------------------------------------------------------------------

/// The tool point (p1, p2, p3) in frame 3 of the paper's R-R-R (m).
pub(crate) const P: [f64; 3] = [0.15, 0.60, 0.40];
/// The R-R-R's link lengths (m): joint 2's axis at height L1, link 2 of length L2.
pub(crate) const L1: f64 = 1.0;
pub(crate) const L2: f64 = 1.0;

/// The paper's allowed errors |dx|, |dy|, |dz| (m).
pub(crate) const DA: [f64; 3] = [0.0075, 0.0075, 0.0125];

/// The paper's point P0 (m).
pub(crate) const P0: [f64; 3] = [-0.25, 1.50, 1.50];

/// The chain a file loads by default, or to the tip `chainacc init` would guess.
pub(crate) fn load_or_guess_tip(path: &Path) -> Chain {
    chainacc::load_chain(path, &ChainSpec::default()).unwrap_or_else(|_| {
        let tip = urdf::guess_tip_in_file(path, None).unwrap().tip;
        let spec = ChainSpec {
            tip: Some(tip),
            ..Default::default()
        };
        chainacc::load_chain(path, &spec).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
    })
}

/// The paper's allowed errors as [`Allowed`].
pub(crate) fn paper_allowed() -> Allowed {
    Allowed::new(DA[0], DA[1], DA[2]).unwrap()
}

/// Degrees to radians, entry by entry.
pub(crate) fn rad(v: &[f64]) -> Vec<f64> {
    v.iter().map(|x| x.to_radians()).collect()
}

/// Radians to degrees, entry by entry.
pub(crate) fn deg(v: &[f64]) -> Vec<f64> {
    v.iter().map(|x| x.to_degrees()).collect()
}

/// The bundled R-R-R with its default chain (base_link to tool_point).
pub(crate) fn rrr_chain() -> Chain {
    urdf::load_chain(rrr_urdf(), &ChainSpec::default()).expect("bundled URDF loads")
}

/// The paper's R-R-R as the config has it: base_link to link3 with the tool point P.
pub(crate) fn rrr_tool_chain() -> Chain {
    let spec = ChainSpec {
        base: None,
        tip: Some("link3".into()),
        tool: Some(screw::pose_from_xyz_rpy(P, [0.0; 3])),
    };
    urdf::load_chain(rrr_urdf(), &spec).expect("bundled URDF loads")
}

/// The bundled R-R-R and the paper's branch at P0, (15.123148, 36.939668, -78.679049) deg.
pub(crate) fn rrr() -> (Chain, Vec<f64>) {
    (rrr_chain(), rad(&[15.123148, 36.939668, -78.679049]))
}

/// P0 as an IK target.
pub(crate) fn p0() -> Target {
    Target::Position(Vector3::from(P0))
}

/// The paper's branch at P0, solved by IK from (15, 37, -79) deg.
pub(crate) fn paper_branch(chain: &Chain) -> Vec<f64> {
    ik::solve(
        chain,
        &p0(),
        &rad(&[15.0, 37.0, -79.0]),
        &IkOptions::default(),
    )
    .expect("converges from near the paper's branch")
    .q
}

// ---------------------------------------------------------------------------------------------
// UR5 and PUMA 560
// ---------------------------------------------------------------------------------------------

/// The UR5 of the Pinocchio reference, base_link to tool0.
pub(crate) fn ur5_chain() -> Chain {
    let spec = ChainSpec {
        base: Some("base_link".into()),
        tip: Some("tool0".into()),
        tool: None,
    };
    let chain = urdf::load_chain(ur5_urdf(), &spec).expect("ur5_robot.urdf");
    assert_eq!(chain.dof(), 6);
    chain
}

/// The UR5 at a regular configuration.
pub(crate) fn ur5() -> (Chain, Vec<f64>) {
    (ur5_chain(), vec![0.4, -1.1, 1.3, -0.7, 0.9, 0.2])
}

/// The bundled PUMA 560 with its default chain (base_link to flange).
pub(crate) fn puma_chain() -> Chain {
    urdf::load_chain(puma_urdf(), &ChainSpec::default()).expect("bundled URDF")
}

/// The PUMA 560's first three joints, to link3 with the wrist centre (a3, d4, d3) as the tool.
pub(crate) fn puma_wrist_chain() -> Chain {
    let spec = ChainSpec {
        base: None,
        tip: Some("link3".into()),
        tool: Some(screw::pose_from_xyz_rpy(
            [0.0203, 0.4318, 0.15005],
            [0.0; 3],
        )),
    };
    let chain = urdf::load_chain(puma_urdf(), &spec).unwrap();
    assert_eq!(chain.dof(), 3);
    chain
}

/// A random configuration within the joint limits (angles within [-pi, pi] where a joint has
/// none, prismatic values within [-0.5, 0.5] m).
pub(crate) fn random_q(chain: &Chain, rng: &mut rand_pcg::Pcg64) -> Vec<f64> {
    use rand::RngExt;
    use std::f64::consts::PI;
    chain
        .joints()
        .iter()
        .map(|j| {
            let (lo, hi) = match (j.limits, j.kind.is_rotational()) {
                (Some(l), true) => (l.lower.max(-PI), l.upper.min(PI)),
                (Some(l), false) => (l.lower.max(-0.5), l.upper.min(0.5)),
                (None, true) => (-PI, PI),
                (None, false) => (-0.5, 0.5),
            };
            if hi > lo {
                rng.random_range(lo..hi)
            } else {
                lo
            }
        })
        .collect()
}
