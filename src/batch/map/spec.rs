//! What a map covers: the [`Domain`] (a joint grid, a seeded joint sample or a Cartesian box of
//! tool-point targets), parsed from the command line's `NAME=LO:HI:N` axes, and the [`Shard`] of
//! its cells one run computes.

use crate::error::{Error, Result};
use crate::model::Chain;
use crate::units::{AngleUnit, Dimension, Quantity};

/// One axis of a grid: `count` values from `lo` to `hi`, both included (SI: rad or m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridAxis {
    /// The first value (rad or m).
    pub lo: f64,
    /// The last value (rad or m); equal to `lo` when `count` is 1.
    pub hi: f64,
    /// The number of values, at least 1.
    pub count: usize,
}

impl GridAxis {
    /// Value `i` of the axis: `lo + (hi - lo) i / (count - 1)`, exactly `hi` for the last.
    pub fn value(&self, i: usize) -> f64 {
        if self.count <= 1 {
            self.lo
        } else if i + 1 == self.count {
            self.hi
        } else {
            self.lo + (self.hi - self.lo) * (i as f64 / (self.count - 1) as f64)
        }
    }
}

/// The cells of a map. Cells are numbered from 0; in a grid the first axis varies fastest
/// (`cell = i0 + n0 (i1 + n1 (i2 + ...))`).
#[derive(Debug, Clone, PartialEq)]
pub enum Domain {
    /// A grid over some joints (coordinate index, axis); the other joints stay at `base`.
    Joints {
        /// The configuration of the joints that are not gridded (rad or m, one per coordinate).
        base: Vec<f64>,
        /// The gridded joints, in the order given.
        axes: Vec<(usize, GridAxis)>,
    },
    /// `count` configurations drawn uniformly within each joint's limits (continuous joints and
    /// joints without limits: -pi..pi), from `seed`; cell `i` depends only on `seed` and `i`.
    Sample {
        /// The number of configurations.
        count: usize,
        /// The seed.
        seed: u64,
        /// The range of each coordinate (rad or m).
        bounds: Vec<(f64, f64)>,
    },
    /// Tool-point targets on a grid over the base frame's x, y, z (m; a plane or a line when some
    /// counts are 1), each solved by inverse kinematics warm-started from its neighbour.
    Cartesian {
        /// The x, y and z axes (m).
        axes: [GridAxis; 3],
        /// Where inverse kinematics starts for cell 0 (rad or m, one per coordinate).
        seed: Vec<f64>,
    },
}

impl Domain {
    /// The number of cells.
    pub fn cells(&self) -> usize {
        match self {
            Domain::Joints { axes, .. } => axes.iter().map(|(_, a)| a.count).product(),
            Domain::Sample { count, .. } => *count,
            Domain::Cartesian { axes, .. } => axes.iter().map(|a| a.count).product(),
        }
    }

    /// The grid axes with more than one value (their position in the cell numbering, axis), at
    /// most the first two: a heat map needs exactly two.
    pub fn plane(&self) -> Vec<(usize, GridAxis)> {
        let axes: Vec<GridAxis> = match self {
            Domain::Joints { axes, .. } => axes.iter().map(|(_, a)| *a).collect(),
            Domain::Sample { .. } => Vec::new(),
            Domain::Cartesian { axes, .. } => axes.to_vec(),
        };
        axes.into_iter()
            .enumerate()
            .filter(|(_, a)| a.count > 1)
            .collect()
    }
}

/// The largest number of cells of one map (2^40).
pub const MAX_CELLS: usize = 1 << 40;

/// Parses `NAME=LO:HI:N` (or `NAME=V`, one value) axes separated by commas.
///
/// `name` maps an axis name to its index and dimension; bare numbers of an angle are read in
/// `bare` units, and every number may carry a unit (`-90deg:90deg:181`, `0.2m:0.4m:5`).
///
/// # Errors
/// [`Error::InvalidInput`] starting with `what` naming the bad axis: an unknown name, a repeated
/// one, a missing `=`, not 1 or 3 `:`-separated fields, a count that is not a positive integer,
/// `LO > HI`, or more than [`MAX_CELLS`] cells.
pub fn parse_axes(
    text: &str,
    what: &str,
    bare: AngleUnit,
    name: &dyn Fn(&str) -> Option<(usize, Dimension)>,
) -> Result<Vec<(usize, GridAxis)>> {
    let bad = |m: String| Error::InvalidInput(format!("{what}: {m}"));
    let mut out: Vec<(usize, GridAxis)> = Vec::new();
    for part in text.split(',').map(str::trim).filter(|p| !p.is_empty()) {
        let (key, range) = part
            .split_once('=')
            .ok_or_else(|| bad(format!("'{part}' is not NAME=LO:HI:N")))?;
        let key = key.trim();
        let (index, dim) =
            name(key).ok_or_else(|| bad(format!("unknown axis '{key}' in '{part}'")))?;
        if out.iter().any(|(i, _)| *i == index) {
            return Err(bad(format!("axis '{key}' is given twice")));
        }
        let value = |t: &str| -> Result<f64> {
            let q = Quantity::parse(t).map_err(|e| bad(format!("axis '{key}': {e}")))?;
            let w = format!("{what} (axis '{key}')");
            match dim {
                Dimension::Angle => q.angle(bare, &w),
                d => q.to_si(d, &w),
            }
        };
        let fields: Vec<&str> = range.split(':').collect();
        let axis = match fields.as_slice() {
            [v] => {
                let v = value(v)?;
                GridAxis {
                    lo: v,
                    hi: v,
                    count: 1,
                }
            }
            [lo, hi, n] => {
                let (lo, hi) = (value(lo)?, value(hi)?);
                let count: usize = n.trim().parse().ok().filter(|&c| c >= 1).ok_or_else(|| {
                    bad(format!(
                        "axis '{key}': count '{}' is not a positive integer",
                        n.trim()
                    ))
                })?;
                if lo > hi {
                    return Err(bad(format!("axis '{key}': LO {lo} is above HI {hi}")));
                }
                if count == 1 && lo != hi {
                    return Err(bad(format!(
                        "axis '{key}': one value from {lo} to {hi}; give N of at least 2 or a single value"
                    )));
                }
                GridAxis { lo, hi, count }
            }
            _ => return Err(bad(format!("'{part}' is not NAME=LO:HI:N or NAME=VALUE"))),
        };
        out.push((index, axis));
    }
    if out.is_empty() {
        return Err(bad("no axis given (NAME=LO:HI:N,...)".into()));
    }
    let cells = out
        .iter()
        .try_fold(1usize, |acc, (_, a)| acc.checked_mul(a.count))
        .filter(|&c| c <= MAX_CELLS);
    if cells.is_none() {
        return Err(bad(format!("more than {MAX_CELLS} cells")));
    }
    Ok(out)
}

/// The joint of `chain` named `key` (its name or its 1-based number) and its dimension.
pub fn joint_axis(chain: &Chain, key: &str) -> Option<(usize, Dimension)> {
    let index = chain
        .joints()
        .iter()
        .position(|j| j.name == key)
        .or_else(|| {
            key.parse::<usize>()
                .ok()
                .filter(|&k| k >= 1 && k <= chain.dof())
                .map(|k| k - 1)
        })?;
    let dim = if chain.joints()[index].kind.is_rotational() {
        Dimension::Angle
    } else {
        Dimension::Length
    };
    Some((index, dim))
}

/// The Cartesian axis `x`, `y` or `z` (m).
pub fn cartesian_axis(key: &str) -> Option<(usize, Dimension)> {
    ["x", "y", "z"]
        .iter()
        .position(|a| *a == key)
        .map(|i| (i, Dimension::Length))
}

/// Part `index` (1-based) of `count` disjoint parts of a map: the cells
/// `floor(cells (index - 1) / count) .. floor(cells index / count)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// Which part, 1..=count.
    pub index: usize,
    /// The number of parts.
    pub count: usize,
}

impl Shard {
    /// The whole map.
    pub const WHOLE: Shard = Shard { index: 1, count: 1 };

    /// Parses `K/N` with 1 <= K <= N.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] for anything else.
    ///
    /// # Example
    /// ```
    /// use chainacc::batch::map::Shard;
    /// let s = Shard::parse("2/3").unwrap();
    /// assert_eq!(s.range(10), 3..6);
    /// assert!(Shard::parse("0/3").is_err() && Shard::parse("4/3").is_err());
    /// ```
    pub fn parse(text: &str) -> Result<Self> {
        let err = || {
            Error::InvalidInput(format!(
                "--shard: '{text}' is not K/N with 1 <= K <= N (e.g. 3/8)"
            ))
        };
        let (k, n) = text.split_once('/').ok_or_else(err)?;
        let (index, count): (usize, usize) = (
            k.trim().parse().map_err(|_| err())?,
            n.trim().parse().map_err(|_| err())?,
        );
        if index == 0 || index > count {
            return Err(err());
        }
        Ok(Shard { index, count })
    }

    /// The cells of this part of a map of `cells` cells.
    pub fn range(&self, cells: usize) -> std::ops::Range<usize> {
        let at = |k: usize| ((cells as u128 * k as u128) / self.count as u128) as usize;
        at(self.index - 1)..at(self.index)
    }
}
