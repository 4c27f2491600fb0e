//! What the benchmarks share: the robots (chainacc and k chains of the same URDF), and 64 random
//! configurations per robot, cycled through as Pinocchio's timing program does.

#![allow(dead_code)]

use chainacc::urdf::{ChainSpec, load_chain};
use chainacc::{Chain, JointKind};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

/// Configurations cycled through per robot (a power of two: index with `& (CONFIGS - 1)`).
pub(crate) const CONFIGS: usize = 64;

/// One benchmarked robot.
pub(crate) struct Robot {
    /// `rrr`, `ur5` or `panda`.
    pub name: &'static str,
    /// The URDF file.
    pub path: String,
    /// The chainacc chain.
    pub chain: Chain,
    /// The URDF joint whose child is the tip (for k's serial chain).
    pub tip_joint: String,
    /// `CONFIGS` random configurations within the joint limits, one after the other.
    pub qs: Vec<f64>,
}

impl Robot {
    /// Configuration `i` (cycled).
    pub(crate) fn q(&self, i: usize) -> &[f64] {
        let n = self.chain.dof();
        let k = i & (CONFIGS - 1);
        &self.qs[k * n..(k + 1) * n]
    }
}

fn robot(name: &'static str, rel: &str, base: Option<&str>, tip: Option<&str>) -> Robot {
    let path = format!("{}/{rel}", env!("CARGO_MANIFEST_DIR"));
    let spec = ChainSpec {
        base: base.map(Into::into),
        tip: tip.map(Into::into),
        tool: None,
    };
    let chain = load_chain(&path, &spec).unwrap_or_else(|e| panic!("{path}: {e}"));
    let tip_joint = chain
        .tip_origins()
        .last()
        .map(|o| o.joint.clone())
        .or_else(|| chain.motions().last().map(|m| m.joint.name.clone()))
        .expect("a joint");
    let mut rng = Pcg64::seed_from_u64(13);
    let qs = (0..CONFIGS)
        .flat_map(|_| {
            chain
                .joints()
                .iter()
                .map(|j| match (j.limits, j.kind) {
                    (Some(l), _) => rng.random_range(l.lower..=l.upper),
                    (None, JointKind::Prismatic) => rng.random_range(-1.0..1.0),
                    (None, _) => rng.random_range(-std::f64::consts::PI..std::f64::consts::PI),
                })
                .collect::<Vec<_>>()
        })
        .collect();
    Robot {
        name,
        path,
        chain,
        tip_joint,
        qs,
    }
}

/// The paper's R-R-R, the UR5 (base_link to tool0) and the Panda (panda_link0 to panda_link8),
/// the chains Pinocchio's timing program uses.
pub(crate) fn robots() -> Vec<Robot> {
    vec![
        robot("rrr", "robots/rrr.urdf", None, None),
        robot(
            "ur5",
            "tests/data/reference/urdf/ur5_robot.urdf",
            Some("base_link"),
            Some("tool0"),
        ),
        robot(
            "panda",
            "tests/data/reference/urdf/panda.urdf",
            Some("panda_link0"),
            Some("panda_link8"),
        ),
    ]
}

/// The k crate's serial chain of the same URDF and tip.
pub(crate) fn k_chain(r: &Robot) -> k::SerialChain<f64> {
    let full = k::Chain::<f64>::from_urdf_file(&r.path).expect("k loads the URDF");
    let end = full.find(&r.tip_joint).expect("tip joint in k's chain");
    k::SerialChain::from_end(end)
}
