//! The cells of a map, block by block: each block's cells run in parallel (rayon, one fused
//! workspace per thread), and the blocks are handed over in cell order, so a caller can stream
//! them out with memory that does not grow with the number of cells.

use super::spec::{Domain, GridAxis};
use super::{MapCell, MapSpec};
use crate::batch::trajectory::newton;
use crate::error::{Error, Result};
use crate::kinematics::fused::FrameJacobian;
use crate::kinematics::ik::{self, Target};
use crate::model::Chain;
use crate::model::kernel::{Kernel, MAX_COORDINATES};
use crate::tolerance::point::point_conditioning;
use crate::tolerance::share::{EffectsCount, share_row, zero_threshold};
use crate::tolerance::{Allowed, JointTolerance, Method, check_scales, mixed_units_error};
use nalgebra::Vector3;
use rayon::prelude::*;
use std::ops::Range;

/// Cells per block handed to the caller.
pub const BLOCK_CELLS: usize = 1 << 15;

/// The validated inputs of the per-cell work.
struct Prepared<'a> {
    kernel: &'a Kernel,
    spec: &'a MapSpec,
    scales: [f64; MAX_COORDINATES],
}

/// Computes the cells `range` of `spec` and hands them to `sink` in cell order, by blocks of at
/// most [`BLOCK_CELLS`].
///
/// # Errors
/// [`Error::InvalidInput`] for a chain of more than 8 coordinates, a base or seed configuration of
/// the wrong length, a range beyond the map; [`Error::Tolerance`] for bad scale factors or equal
/// errors on a chain that mixes revolute and prismatic joints without them; and whatever `sink`
/// returns. A cell whose target is not reached is not an error: it is marked unreachable.
pub fn compute(
    chain: &Chain,
    spec: &MapSpec,
    range: Range<usize>,
    sink: &mut dyn FnMut(&[MapCell]) -> Result<()>,
) -> Result<()> {
    let p = prepare(chain, spec)?;
    if range.end > spec.domain.cells() || range.start > range.end {
        return Err(Error::InvalidInput(format!(
            "cells {}..{} are outside the map of {} cells",
            range.start,
            range.end,
            spec.domain.cells()
        )));
    }
    match &spec.domain {
        Domain::Cartesian { axes, seed } => cartesian(chain, &p, axes, seed, range, sink),
        _ => {
            let mut start = range.start;
            while start < range.end {
                let end = (start + BLOCK_CELLS).min(range.end);
                let cells: Vec<MapCell> = (start..end)
                    .into_par_iter()
                    .map_init(FrameJacobian::default, |fj, i| {
                        let q = joint_cell(&spec.domain, i);
                        fj.update(p.kernel, &q[..p.kernel.dof]);
                        evaluate(&p, fj, i, q, None, true)
                    })
                    .collect();
                sink(&cells)?;
                start = end;
            }
            Ok(())
        }
    }
}

fn prepare<'a>(chain: &'a Chain, spec: &'a MapSpec) -> Result<Prepared<'a>> {
    let kernel = chain.kernel().ok_or_else(|| {
        Error::InvalidInput(format!(
            "chain {} has {} coordinates: maps take at most {MAX_COORDINATES}",
            chain.type_string(),
            chain.dof()
        ))
    })?;
    let mut scales = [1.0; MAX_COORDINATES];
    match &spec.scales {
        Some(s) => {
            check_scales(chain, s)?;
            scales[..s.len()].copy_from_slice(s);
        }
        None if spec.method == Method::EqualErrors && chain.mixes_units() => {
            return Err(mixed_units_error(chain));
        }
        None => {}
    }
    match &spec.domain {
        Domain::Joints { base, .. } => chain.check_joints(base)?,
        Domain::Cartesian { seed, .. } => chain.check_joints(seed)?,
        Domain::Sample { bounds, .. } if bounds.len() != chain.dof() => {
            return Err(Error::InvalidInput(format!(
                "a sample needs one range per joint ({}), got {}",
                chain.dof(),
                bounds.len()
            )));
        }
        Domain::Sample { .. } => {}
    }
    Ok(Prepared {
        kernel,
        spec,
        scales,
    })
}

/// The configuration of cell `i` of a joint grid or sample.
fn joint_cell(domain: &Domain, i: usize) -> [f64; MAX_COORDINATES] {
    let mut q = [0.0; MAX_COORDINATES];
    match domain {
        Domain::Joints { base, axes } => {
            q[..base.len()].copy_from_slice(base);
            let mut rest = i;
            for (j, a) in axes {
                q[*j] = a.value(rest % a.count);
                rest /= a.count;
            }
        }
        Domain::Sample { seed, bounds, .. } => {
            for (j, (lo, hi)) in bounds.iter().enumerate() {
                let u = unit_random(*seed, i as u64, j as u64);
                q[j] = lo + (hi - lo) * u;
            }
        }
        Domain::Cartesian { .. } => {}
    }
    q
}

/// A uniform number in [0, 1) that depends only on its arguments (SplitMix64 of a combined key).
fn unit_random(seed: u64, cell: u64, joint: u64) -> f64 {
    let mut z = seed
        .wrapping_mul(0x9E37_79B9_7F4A_7C15)
        .wrapping_add(cell.wrapping_mul(0xD1B5_4A32_D192_ED03))
        .wrapping_add(joint.wrapping_mul(0x8CB9_2BA7_2F3D_8DD7))
        .wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    (z >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// The cell from the evaluated configuration in `fj`.
fn evaluate(
    p: &Prepared,
    fj: &FrameJacobian,
    index: usize,
    q: [f64; MAX_COORDINATES],
    target: Option<Vector3<f64>>,
    reachable: bool,
) -> MapCell {
    let c = point_conditioning(fj);
    let allowed = if reachable {
        tolerances(fj, &p.spec.allowed, p.spec.method, &p.scales)
    } else {
        [JointTolerance::Unconstrained; MAX_COORDINATES]
    };
    MapCell {
        index,
        q,
        point: fj.point().into(),
        target: target.map(Into::into),
        reachable,
        condition: c.condition_number,
        singular: c.near_singular,
        allowed,
    }
}

/// The combined allowed joint errors of [`crate::tolerance::joint_tolerances`] (any limited rows,
/// either method: the one rule of [`crate::tolerance::share`], its zero threshold per kind of
/// row), from the fused tool Jacobian, without allocation.
fn tolerances(
    fj: &FrameJacobian,
    allowed: &Allowed,
    method: Method,
    scales: &[f64; MAX_COORDINATES],
) -> [JointTolerance; MAX_COORDINATES] {
    let n = fj.dof();
    let cols = fj.tool_columns();
    let mut largest = [0.0f64; 2];
    for c in cols.iter().take(n) {
        for (r, v) in c.iter().enumerate() {
            largest[r / 3] = largest[r / 3].max(v.abs());
        }
    }
    let zero = largest.map(zero_threshold);
    let mut combined = [JointTolerance::Unconstrained; MAX_COORDINATES];
    let mut row_out = [JointTolerance::Unconstrained; MAX_COORDINATES];
    for (row, da) in allowed.iter() {
        let r = row.index();
        share_row(
            method,
            EffectsCount::All,
            da,
            |j| cols[j][r].abs(),
            |j| scales[j],
            zero[usize::from(row.is_angular())],
            &mut row_out[..n],
        );
        for (t, x) in combined.iter_mut().zip(&row_out).take(n) {
            *t = t.min(*x);
        }
    }
    combined
}

/// The cells of a Cartesian grid: rows along x. The first cell of every row is reached by a
/// walk over the rows' first cells (y forward, then backward on the next z, from the seed), so
/// each row start depends only on the map, not on the range; each row is then followed along x
/// from its start, in parallel over the rows.
fn cartesian(
    chain: &Chain,
    p: &Prepared,
    axes: &[GridAxis; 3],
    seed: &[f64],
    range: Range<usize>,
    sink: &mut dyn FnMut(&[MapCell]) -> Result<()>,
) -> Result<()> {
    let (nx, ny, nz) = (axes[0].count, axes[1].count, axes[2].count);
    let n = p.kernel.dof;
    let target = |ix: usize, row: usize| {
        Vector3::new(
            axes[0].value(ix),
            axes[1].value(row % ny),
            axes[2].value(row / ny),
        )
    };
    if range.is_empty() {
        return Ok(());
    }
    let last_row = (range.end - 1) / nx;
    // Row starts, walked in serpentine order over every row up to the last one needed.
    let mut starts = vec![[0.0; MAX_COORDINATES]; last_row + 1];
    let mut q = [0.0; MAX_COORDINATES];
    q[..n].copy_from_slice(seed);
    let opts = p.spec.ik;
    if let Ok(s) = ik::solve(chain, &Target::Position(target(0, 0)), seed, &opts) {
        q[..n].copy_from_slice(&s.q);
    }
    let mut fj = FrameJacobian::default();
    for iz in 0..nz {
        for k in 0..ny {
            let iy = if iz % 2 == 0 { k } else { ny - 1 - k };
            let row = iy + ny * iz;
            let mut trial = q;
            let (_, res) = newton(p.kernel, &mut fj, &target(0, row), &mut trial, &opts);
            if res < opts.tolerance {
                q = trial;
            }
            if row <= last_row {
                starts[row] = trial;
            }
        }
    }
    let first_row = range.start / nx;
    let mut row = first_row;
    while row <= last_row {
        let rows_per_block = (BLOCK_CELLS / nx).max(1);
        let end_row = (row + rows_per_block).min(last_row + 1);
        let blocks: Vec<Vec<MapCell>> = (row..end_row)
            .into_par_iter()
            .map_init(FrameJacobian::default, |fj, r| {
                follow_row(p, fj, r, nx, &starts[r], &target, &range)
            })
            .collect();
        let cells: Vec<MapCell> = blocks.into_iter().flatten().collect();
        sink(&cells)?;
        row = end_row;
    }
    Ok(())
}

/// One row of a Cartesian grid from its start, keeping the cells inside `range`. A cell that is
/// not reached is marked, and the next starts from the last cell that was.
fn follow_row(
    p: &Prepared,
    fj: &mut FrameJacobian,
    row: usize,
    nx: usize,
    start: &[f64; MAX_COORDINATES],
    target: &dyn Fn(usize, usize) -> Vector3<f64>,
    range: &Range<usize>,
) -> Vec<MapCell> {
    let opts = &p.spec.ik;
    let mut good = *start;
    let mut out = Vec::new();
    let last = ((range.end - row * nx).min(nx)).max(1);
    for ix in 0..last {
        let index = row * nx + ix;
        let t = target(ix, row);
        let mut q = good;
        let (_, res) = newton(p.kernel, fj, &t, &mut q, opts);
        let reachable = res < opts.tolerance;
        if reachable {
            good = q;
        }
        if range.contains(&index) {
            out.push(evaluate(p, fj, index, q, Some(t), reachable));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_random_is_in_range_and_spread() {
        let v: Vec<f64> = (0..1000).map(|i| unit_random(7, i, 0)).collect();
        assert!(v.iter().all(|&u| (0.0..1.0).contains(&u)));
        let mean = v.iter().sum::<f64>() / 1000.0;
        assert!((mean - 0.5).abs() < 0.05);
        assert_ne!(unit_random(7, 1, 0), unit_random(7, 1, 1));
    }
}
