//! The chains of the real xacro descriptions (issue 14's "Done when"): every UR type and every
//! Franka arm, expanded natively, gives the chain of the Python xacro reference expansion
//! (`tests/data/xacro/expected/`, loaded as plain URDF): the same leaves, and for every leaf that
//! ends a chain the same joint names, kinds and limits and the same FK to 1e-12 at several
//! configurations. And the UR types' FK is the standard UR Denavit-Hartenberg FK built here from
//! the DH table in their `config/<type>/default_kinematics.yaml`.
//!
//! Frames of the DH comparison: DH frame 0 is the URDF link `base` (the UR controller's base
//! frame: `base_link` turned by pi about z, which is also where `shoulder_pan_joint` starts,
//! `base_link_inertia`), and DH frame 6 is `tool0` (the controller's tool flange frame; `flange`
//! is the same point with the x axis along the tool axis). chainacc's chain runs from
//! `base_link` (a chain cannot start at the leaf `base`), so the test compares
//! `T(base_link -> base)^-1 * FK(q)` with the DH product.

use crate::common;

use chainacc::Chain;
use chainacc::fk;
use chainacc::urdf::{ChainSpec, Description, XacroSettings, load_chain};
use common::compare::{h, max_abs_diff};
use common::xacro::{FRANKA_ARMS, UR_TYPES, VARIANTS, data_dir, owned, test_packages};
use nalgebra::{Matrix4, Rotation3, Translation3};
use std::f64::consts::{FRAC_PI_2, PI};
use std::path::Path;

/// How far the native and the reference chains' FK may be apart (m, and rotation entries).
const SAME_FK: f64 = 1e-12;

fn settings(args: &[(&str, &str)]) -> XacroSettings {
    XacroSettings {
        args: owned(args),
        package_paths: test_packages(),
        hermetic: true,
    }
}

fn expanded(file: &str, args: &[(&str, &str)]) -> Description {
    let d = Description::read(data_dir().join(file), &settings(args))
        .unwrap_or_else(|e| panic!("{file} {args:?}: {e}"));
    assert!(
        d.expanded && d.warnings.is_empty(),
        "{file}: {:?}",
        d.warnings
    );
    d
}

fn reference(name: &str) -> Description {
    let path = data_dir().join("expected").join(format!("{name}.urdf"));
    let d = Description::read(&path, &XacroSettings::default()).unwrap();
    assert!(!d.expanded, "{name}: the reference is plain URDF");
    d
}

fn spec(base: Option<&str>, tip: &str) -> ChainSpec {
    ChainSpec {
        base: base.map(str::to_string),
        tip: Some(tip.to_string()),
        tool: None,
    }
}

/// Deterministic configurations inside the joint limits (`[-pi, pi]` for a joint without
/// limits): the zero configuration and five spread over the ranges.
fn configurations(chain: &Chain) -> Vec<Vec<f64>> {
    let mut qs = vec![vec![0.0; chain.dof()]];
    for k in 1..=5 {
        let q = chain
            .joints()
            .iter()
            .enumerate()
            .map(|(j, joint)| {
                let (lo, hi) = joint.limits.map_or((-PI, PI), |l| (l.lower, l.upper));
                let t = (0.618_034 * k as f64 + 0.414_214 * j as f64 + 0.1).fract();
                lo + (hi - lo) * t
            })
            .collect();
        qs.push(q);
    }
    qs
}

/// Asserts the same joints (names, kinds, limits) and FK to [`SAME_FK`]; returns the largest FK
/// difference.
fn assert_same_chain(got: &Chain, want: &Chain, what: &str) -> f64 {
    let joints = |c: &Chain| {
        c.joints()
            .iter()
            .map(|j| (j.name.clone(), j.kind, j.limits.map(|l| (l.lower, l.upper))))
            .collect::<Vec<_>>()
    };
    assert_eq!(joints(got), joints(want), "{what}: joints");
    assert_eq!(
        (got.base_link(), got.tip_link()),
        (want.base_link(), want.tip_link())
    );
    let mut worst = 0.0f64;
    for q in configurations(want) {
        let d = max_abs_diff(&h(&fk::tool_pose(got, &q)), &h(&fk::tool_pose(want, &q)));
        assert!(d <= SAME_FK, "{what}: FK differs by {d:e} at {q:?}");
        worst = worst.max(d);
    }
    worst
}

/// Every leaf of the reference: the same leaves (and reasons a leaf cannot be a tip) natively, and
/// the same chain to every leaf that ends one. Returns the number of chains compared.
fn assert_same_chains(got: &Description, want: &Description, what: &str) -> usize {
    assert_same_chains_below(got, want, None, what)
}

/// [`assert_same_chains`] from the link `base`.
fn assert_same_chains_below(
    got: &Description,
    want: &Description,
    base: Option<&str>,
    what: &str,
) -> usize {
    let leaves = want.guess_tip(base).unwrap();
    assert_eq!(got.guess_tip(base).unwrap(), leaves, "{what}: leaves");
    let mut compared = 0;
    for leaf in leaves.leaves.iter().filter(|l| l.problem.is_none()) {
        let s = spec(base, &leaf.link);
        let (g, w) = (got.chain(&s).unwrap(), want.chain(&s).unwrap());
        assert_same_chain(&g, &w, &format!("{what} -> {}", leaf.link));
        compared += 1;
    }
    compared
}

#[test]
fn every_ur_type_gives_the_reference_chain() {
    for ur_type in UR_TYPES {
        let got = expanded(
            "ur_description/urdf/ur.urdf.xacro",
            &[("ur_type", ur_type), ("name", "ur")],
        );
        let want = reference(ur_type);
        // The candidate tips: the two leaves and `flange`, inside the tree but named like a tool.
        assert_eq!(assert_same_chains(&got, &want, ur_type), 3, "{ur_type}");
        let chain = got.chain(&spec(None, "tool0")).unwrap();
        assert_eq!(chain.type_string(), "R-R-R-R-R-R");
    }
}

#[test]
fn every_franka_arm_gives_the_reference_chain() {
    for arm in FRANKA_ARMS {
        for (hand, suffix) in [("true", "hand"), ("false", "nohand")] {
            let name = format!("{arm}_{suffix}");
            let file = format!("franka_description/robots/{arm}/{arm}.urdf.xacro");
            let got = expanded(&file, &[("hand", hand)]);
            let want = reference(&name);
            assert!(assert_same_chains(&got, &want, &name) >= 1, "{name}");
            let tip = if hand == "true" {
                format!("{arm}_hand_tcp")
            } else {
                format!("{arm}_link8")
            };
            let chain = got.chain(&spec(None, &tip)).unwrap();
            assert_eq!(chain.dof(), 7, "{name}");
        }
    }
}

#[test]
fn variants_give_the_reference_chains() {
    for (name, file, args) in VARIANTS {
        // the cobot pump is a second root; the arm hangs from `base`
        let base = name.contains("cobot_pump").then_some("base");
        let got = expanded(file, args);
        assert!(assert_same_chains_below(&got, &reference(name), base, name) >= 1);
    }
}

/// One UR type's DH table, read from its `default_kinematics.yaml`.
#[derive(Debug)]
struct Dh {
    d1: f64,
    a2: f64,
    a3: f64,
    d4: f64,
    d5: f64,
    d6: f64,
}

/// The DH table of the calibrated form in `default_kinematics.yaml`: `shoulder.z = d1`,
/// `forearm.x = a2`, `wrist_1 = (a3, 0, d4)`, `wrist_2.y = -d5`, `wrist_3.y = d6`. The rest of
/// the file must be what UR's conversion writes for a DH robot: the alphas as rolls (pi/2 rounded
/// to 1.570796327 and the flip at wrist 3), and zeros up to its rounding (1e-10).
fn dh_of(ur_type: &str) -> Dh {
    let path = data_dir().join(format!(
        "ur_description/config/{ur_type}/default_kinematics.yaml"
    ));
    let text = std::fs::read_to_string(&path).unwrap();
    let yaml: serde_yaml::Value = serde_yaml::from_str(&text).unwrap();
    let k = &yaml["kinematics"];
    let v = |seg: &str, key: &str| {
        k[seg][key]
            .as_f64()
            .unwrap_or_else(|| panic!("{ur_type}: kinematics.{seg}.{key}"))
    };
    let expected_rest: [(&str, &[(&str, f64)]); 6] = [
        (
            "shoulder",
            &[
                ("x", 0.0),
                ("y", 0.0),
                ("roll", 0.0),
                ("pitch", 0.0),
                ("yaw", 0.0),
            ],
        ),
        (
            "upper_arm",
            &[
                ("x", 0.0),
                ("y", 0.0),
                ("z", 0.0),
                ("roll", FRAC_PI_2),
                ("yaw", 0.0),
            ],
        ),
        (
            "forearm",
            &[
                ("y", 0.0),
                ("z", 0.0),
                ("roll", 0.0),
                ("pitch", 0.0),
                ("yaw", 0.0),
            ],
        ),
        (
            "wrist_1",
            &[("y", 0.0), ("roll", 0.0), ("pitch", 0.0), ("yaw", 0.0)],
        ),
        (
            "wrist_2",
            &[
                ("x", 0.0),
                ("z", 0.0),
                ("roll", FRAC_PI_2),
                ("pitch", 0.0),
                ("yaw", 0.0),
            ],
        ),
        (
            "wrist_3",
            &[
                ("x", 0.0),
                ("z", 0.0),
                ("roll", FRAC_PI_2),
                ("pitch", PI),
                ("yaw", PI),
            ],
        ),
    ];
    for (seg, entries) in expected_rest {
        for &(key, want) in entries {
            let got = v(seg, key);
            assert!(
                (got - want).abs() < 1e-9,
                "{ur_type}: {seg}.{key} = {got}, not {want}"
            );
        }
    }
    Dh {
        d1: v("shoulder", "z"),
        a2: v("forearm", "x"),
        a3: v("wrist_1", "x"),
        d4: v("wrist_1", "z"),
        d5: -v("wrist_2", "y"),
        d6: v("wrist_3", "y"),
    }
}

/// Standard DH: `T = prod_i Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i)`, UR's table with
/// `alpha = (pi/2, 0, 0, pi/2, -pi/2, 0)`, `a = (0, a2, a3, 0, 0, 0)`, `d = (d1, 0, 0, d4, d5, d6)`
/// and `theta_i = q_i` (no offsets).
fn dh_fk(dh: &Dh, q: &[f64]) -> Matrix4<f64> {
    let alpha = [FRAC_PI_2, 0.0, 0.0, FRAC_PI_2, -FRAC_PI_2, 0.0];
    let a = [0.0, dh.a2, dh.a3, 0.0, 0.0, 0.0];
    let d = [dh.d1, 0.0, 0.0, dh.d4, dh.d5, dh.d6];
    let mut t = Matrix4::identity();
    for i in 0..6 {
        let (st, ct) = q[i].sin_cos();
        let (sa, ca) = alpha[i].sin_cos();
        #[rustfmt::skip]
        let link = Matrix4::new(
            ct, -st * ca,  st * sa, a[i] * ct,
            st,  ct * ca, -ct * sa, a[i] * st,
            0.0,      sa,       ca,      d[i],
            0.0,     0.0,      0.0,       1.0,
        );
        t *= link;
    }
    t
}

/// How far the URDF's FK may be from the DH FK: the YAML writes pi/2 as 1.570796327 (3.2e-10
/// rad off) and leaves residues of 2e-11 m, which move a 2 m arm by a few 1e-10 m (3.1e-10 at
/// most over these configurations).
const DH_TOL: f64 = 1e-9;

#[test]
fn ur_fk_matches_the_dh_parameters_of_default_kinematics() {
    // UR's published DH tables (d1, a2, a3, d4, d5, d6 in m), which the YAML files must hold.
    let published: [(&str, [f64; 6]); 9] = [
        (
            "ur3",
            [0.1519, -0.24365, -0.21325, 0.11235, 0.08535, 0.0819],
        ),
        (
            "ur3e",
            [0.15185, -0.24355, -0.2132, 0.13105, 0.08535, 0.0921],
        ),
        (
            "ur5",
            [0.089159, -0.425, -0.39225, 0.10915, 0.09465, 0.0823],
        ),
        ("ur5e", [0.1625, -0.425, -0.3922, 0.1333, 0.0997, 0.0996]),
        ("ur10", [0.1273, -0.612, -0.5723, 0.163941, 0.1157, 0.0922]),
        (
            "ur10e",
            [0.1807, -0.6127, -0.57155, 0.17415, 0.11985, 0.11655],
        ),
        ("ur16e", [0.1807, -0.4784, -0.36, 0.17415, 0.11985, 0.11655]),
        ("ur20", [0.2363, -0.862, -0.7287, 0.201, 0.1593, 0.1543]),
        ("ur30", [0.2363, -0.637, -0.5037, 0.201, 0.1593, 0.1543]),
    ];
    // base_link -> base: a turn by pi about z (ur_macro.xacro's base_link-base_fixed_joint).
    let base_link_to_base: Matrix4<f64> = (Translation3::identity()
        * Rotation3::from_axis_angle(&nalgebra::Vector3::z_axis(), PI))
    .to_homogeneous();
    let mut worst = 0.0f64;
    for (ur_type, table) in published {
        let dh = dh_of(ur_type);
        let from_yaml = [dh.d1, dh.a2, dh.a3, dh.d4, dh.d5, dh.d6];
        assert_eq!(from_yaml, table, "{ur_type}: the YAML's DH table");
        let d = expanded(
            "ur_description/urdf/ur.urdf.xacro",
            &[("ur_type", ur_type), ("name", "ur")],
        );
        let chain = d.chain(&spec(Some("base_link"), "tool0")).unwrap();
        let to_base = base_link_to_base.try_inverse().unwrap();
        for q in configurations(&chain) {
            let urdf = to_base * h(&fk::tool_pose(&chain, &q));
            let diff = max_abs_diff(&urdf, &dh_fk(&dh, &q));
            assert!(
                diff <= DH_TOL,
                "{ur_type}: DH FK differs by {diff:e} at {q:?}"
            );
            worst = worst.max(diff);
        }
    }
    eprintln!("largest difference between the URDF FK and the DH FK: {worst:.2e}");
}

#[test]
fn load_chain_expands_xacro_with_its_defaults() {
    // The Franka arm's own package is found from the file's folder (its package.xml).
    let file = data_dir().join("franka_description/robots/fer/fer.urdf.xacro");
    let spec = spec(None, "fer_hand_tcp");
    let chain = load_chain(&file, &spec).unwrap();
    let want = reference("fer_hand").chain(&spec).unwrap();
    assert_same_chain(&chain, &want, "fer defaults");
    assert!(Path::new(&file).exists());
}
