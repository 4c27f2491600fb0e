//! The files a map is made of, as data: `map.json`'s record (what was mapped, the shard, the
//! statistics) and the rows of `map.csv` (one per cell, SI units). The report writes them
//! ([`crate::report::map`]), [`super::merge`] reads them back to join shards.
//!
//! Numbers in the CSV are written in Rust's shortest round-trip form (this is the map's data,
//! not display text), so reading them back gives the same values: merging shards gives the same
//! statistics and the same bytes as computing the whole map at once.

use super::{Domain, GridAxis, MapCell, MapSpec, MapSummary};
use crate::model::Chain;
use crate::tolerance::JointTolerance;
use serde::{Deserialize, Serialize};

/// One axis of a map as recorded in `map.json` (SI units).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AxisRecord {
    /// A joint's name, or `x`, `y`, `z`.
    pub name: String,
    /// `rad` or `m`.
    pub unit: String,
    /// The first value.
    pub lo: f64,
    /// The last value.
    pub hi: f64,
    /// The number of values.
    pub count: usize,
}

/// What a map is of: two shards can be merged only when their headers are equal.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MapHeader {
    /// The robot's name.
    pub robot: String,
    /// The chain, e.g. `base_link -> tool0 (RRRRRR)`.
    pub chain: String,
    /// Each joint's name and unit (`rad` or `m`).
    pub joints: Vec<(String, String)>,
    /// `equal-errors` or `equal-effects`.
    pub method: String,
    /// The limited rows and their allowed errors (m or rad).
    pub allowed: Vec<(String, f64)>,
    /// The scale factors of equal errors, if given.
    pub scales: Option<Vec<f64>>,
    /// `joints`, `sample` or `cartesian`.
    pub domain: String,
    /// The grid axes, first varying fastest (empty for a sample).
    pub axes: Vec<AxisRecord>,
    /// The fixed configuration of a joint grid, or the IK seed of a Cartesian map (rad or m).
    pub configuration: Vec<f64>,
    /// A sample's seed.
    pub seed: Option<u64>,
    /// The number of cells of the whole map.
    pub cells: usize,
}

/// `map.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MapRecord {
    /// What was mapped.
    pub map: MapHeader,
    /// Which part: `[index, count]` (1-based).
    pub shard: [usize; 2],
    /// The cells of this part, `first..end`.
    pub first: usize,
    /// One past the last cell.
    pub end: usize,
    /// The statistics of this part.
    pub summary: MapSummary,
}

fn unit_of(chain: &Chain, j: usize) -> &'static str {
    chain.joints()[j].kind.si_unit()
}

/// The header of `spec` on `chain`.
pub fn header(chain: &Chain, spec: &MapSpec) -> MapHeader {
    let joint = |j: usize| chain.joints()[j].name.clone();
    let rec = |name: String, unit: &str, a: &GridAxis| AxisRecord {
        name,
        unit: unit.into(),
        lo: a.lo,
        hi: a.hi,
        count: a.count,
    };
    let (domain, axes, configuration, seed) = match &spec.domain {
        Domain::Joints { base, axes } => (
            "joints",
            axes.iter()
                .map(|(j, a)| rec(joint(*j), unit_of(chain, *j), a))
                .collect(),
            base.clone(),
            None,
        ),
        Domain::Sample { seed, bounds, .. } => (
            "sample",
            Vec::new(),
            bounds.iter().flat_map(|(a, b)| [*a, *b]).collect(),
            Some(*seed),
        ),
        Domain::Cartesian { axes, seed } => (
            "cartesian",
            ["x", "y", "z"]
                .iter()
                .zip(axes)
                .map(|(n, a)| rec((*n).into(), "m", a))
                .collect(),
            seed.clone(),
            None,
        ),
    };
    MapHeader {
        robot: chain.robot_name().into(),
        chain: format!(
            "{} -> {} ({})",
            chain.base_link(),
            chain.tip_link(),
            chain.type_string()
        ),
        joints: (0..chain.dof())
            .map(|j| (joint(j), unit_of(chain, j).into()))
            .collect(),
        method: spec.method.name().into(),
        allowed: spec
            .allowed
            .iter()
            .map(|(r, v)| (r.name().into(), v))
            .collect(),
        scales: spec.scales.clone(),
        domain: domain.into(),
        axes,
        configuration,
        seed,
        cells: spec.domain.cells(),
    }
}

/// The CSV header line (with its newline).
pub fn csv_header(h: &MapHeader) -> String {
    let mut cols = vec!["cell".to_string()];
    if h.domain == "cartesian" {
        cols.extend(["target_x [m]", "target_y [m]", "target_z [m]"].map(String::from));
    }
    cols.extend(h.joints.iter().map(|(n, u)| format!("{n} [{u}]")));
    cols.extend(
        [
            "x [m]",
            "y [m]",
            "z [m]",
            "reachable",
            "singular",
            "condition",
        ]
        .map(String::from),
    );
    cols.extend(h.joints.iter().map(|(n, u)| format!("{n} allowed [{u}]")));
    let mut line = cols
        .iter()
        .map(|c| {
            if c.contains([',', '"']) {
                format!("\"{}\"", c.replace('"', "\"\""))
            } else {
                c.clone()
            }
        })
        .collect::<Vec<_>>()
        .join(",");
    line.push('\n');
    line
}

/// One CSV row (with its newline); empty fields for no value.
pub fn csv_row(out: &mut String, c: &MapCell, n: usize) {
    use std::fmt::Write as _;
    let _ = write!(out, "{}", c.index);
    if let Some(t) = c.target {
        let _ = write!(out, ",{},{},{}", t[0], t[1], t[2]);
    }
    for q in &c.q[..n] {
        let _ = write!(out, ",{q}");
    }
    let p = c.point;
    let _ = write!(
        out,
        ",{},{},{},{},{},",
        p[0],
        p[1],
        p[2],
        u8::from(c.reachable),
        u8::from(c.singular)
    );
    if let Some(k) = c.condition {
        let _ = write!(out, "{k}");
    }
    for t in &c.allowed[..n] {
        out.push(',');
        if let JointTolerance::Limited(v) = t {
            let _ = write!(out, "{v}");
        }
    }
    out.push('\n');
}

/// What the statistics and the heat map need of a cell, read back from a CSV row.
pub(crate) fn parse_row(line: &str, n: usize) -> Option<MapCell> {
    let f: Vec<&str> = line.split(',').collect();
    let k = f.len();
    if k < n + 4 {
        return None;
    }
    let mut cell = MapCell {
        index: f[0].parse().ok()?,
        q: [0.0; 8],
        point: [0.0; 3],
        target: None,
        reachable: f[k - n - 3] == "1",
        singular: f[k - n - 2] == "1",
        condition: None,
        allowed: [JointTolerance::Unconstrained; 8],
    };
    for (j, s) in f[k - n..].iter().enumerate() {
        if !s.is_empty() {
            cell.allowed[j] = JointTolerance::Limited(s.parse().ok()?);
        }
    }
    Some(cell)
}
