//! The modified DH table as a second model of the chain's geometry: how closely its forward
//! kinematics `T(q) = B A_1 ... A_n T_tool` ([`crate::model::dh`]) agrees with the product of
//! exponentials ([`crate::kinematics::fk::tool_pose`]). DH-type error parameters (`J.dh.*`) are
//! added to this table, so they describe the same robot only where the two agree.

use crate::model::Chain;
use crate::model::dh::DhTable;

/// The largest difference of any entry of the 4 x 4 tool transform (m for the translation,
/// dimensionless for the rotation) between the DH table `table` and the product of exponentials
/// of `chain`, over `configurations` random configurations inside the joint limits
/// ([`super::identify::random_configurations`] from `seed`).
///
/// # Example
/// ```
/// use chainacc::{errors::dh::largest_gap, model::dh::DhTable, urdf};
/// let chain = urdf::load_chain("robots/puma560.urdf", &Default::default()).unwrap();
/// let gap = largest_gap(&chain, &DhTable::from_chain(&chain), 20, 1);
/// assert!(gap < 1e-12, "{gap:e}");
/// ```
pub fn largest_gap(chain: &Chain, table: &DhTable, configurations: usize, seed: u64) -> f64 {
    super::identify::random_configurations(chain, configurations, seed)
        .iter()
        .map(|q| {
            (table.tool_pose(chain, q).to_homogeneous()
                - crate::kinematics::fk::tool_pose(chain, q).to_homogeneous())
            .amax()
        })
        .fold(0.0f64, f64::max)
}
