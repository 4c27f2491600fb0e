//! Maps of allowed joint errors: the first-order tolerances (any limited rows, equal errors or
//! equal effects) at every cell of a joint grid, a seeded joint sample, or a Cartesian grid of
//! tool-point targets (inverse kinematics per cell, warm-started from the neighbour).
//!
//! Every cell runs the fused kernel ([`crate::kinematics::fused`]) and allocation-free rules;
//! blocks of cells run in parallel and come out in cell order ([`compute`]), so a map streams to
//! a file in constant memory. A map can be cut into disjoint [`Shard`]s, computed anywhere and
//! joined: the cells of a shard are exactly those of the whole map.
//!
//! - [`spec`]: the domain, its axes (`NAME=LO:HI:N`) and shards.
//! - `compute`: the cells.
//! - [`summary`]: statistics over the cells (min, median, max per joint; shares singular and
//!   unreachable).
//! - [`record`]: what a map's files hold: `map.json`'s record and the rows of `map.csv`.
//! - [`merge`]: joining shards: checking that parts cover the map once, reading their rows back.

mod compute;
pub mod merge;
pub mod record;
pub mod spec;
pub mod summary;

pub use compute::{BLOCK_CELLS, compute};
pub use spec::{Domain, GridAxis, MAX_CELLS, Shard, cartesian_axis, joint_axis, parse_axes};
pub use summary::{JointStats, MapSummary, SummaryBuilder};

use crate::kinematics::ik::IkOptions;
use crate::model::kernel::MAX_COORDINATES;
use crate::tolerance::{Allowed, JointTolerance, Method};

/// What to map: the cells, the limits and the rule.
#[derive(Debug, Clone, PartialEq)]
pub struct MapSpec {
    /// The cells.
    pub domain: Domain,
    /// The limited rows and their allowed errors (m or rad).
    pub allowed: Allowed,
    /// How the allowed errors are shared among the joints.
    pub method: Method,
    /// Per-joint scale factors of equal errors (`None`: all 1).
    pub scales: Option<Vec<f64>>,
    /// Newton-Raphson's options for a Cartesian domain (`starts` and `distinct` unused).
    pub ik: IkOptions,
}

/// One cell of a map.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapCell {
    /// The cell's number.
    pub index: usize,
    /// The configuration (rad or m; the first `n` values are set).
    pub q: [f64; MAX_COORDINATES],
    /// The tool point at `q` (m, base frame).
    pub point: [f64; 3],
    /// A Cartesian cell's target (m, base frame).
    pub target: Option<[f64; 3]>,
    /// Whether the target was reached (always for joint domains).
    pub reachable: bool,
    /// The tool-point Jacobian's condition number, `None` below rank 3.
    pub condition: Option<f64>,
    /// Near singular: rank below 3 or condition number above
    /// [`crate::tolerance::NEAR_SINGULAR_CONDITION`].
    pub singular: bool,
    /// The allowed error of each joint for all limited rows at once (rad or m); all
    /// unconstrained when not reachable.
    pub allowed: [JointTolerance; MAX_COORDINATES],
}

impl MapCell {
    /// The smallest allowed error over the joints, `None` when every joint is unconstrained or
    /// the cell is unreachable: the value of the heat map.
    pub fn smallest(&self, n: usize) -> Option<f64> {
        if !self.reachable {
            return None;
        }
        self.allowed
            .iter()
            .take(n)
            .filter_map(|t| t.value())
            .reduce(f64::min)
    }
}
