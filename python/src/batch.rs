//! The batched kernels: one call over the `m` rows of an `(m, n)` array of joint values, run in
//! parallel with rayon while the GIL is released (the caller detaches).
//!
//! Each takes the chain and the joint values row by row (already checked: `m * n` finite values)
//! and returns the outputs row by row, ready to be reshaped into a NumPy array. Tool poses, tool
//! and tool-point Jacobians come from the library's batch path ([`chainacc::batch`]: the fused
//! kernels over lane groups, the path of maps), by chunks of [`CHUNK`] rows so that memory beside
//! the output does not grow with `m`; they equal the single calls' general kernel to rounding
//! (about 1e-15 relative). The tolerances share those Jacobians by the one rule of
//! [`chainacc::tolerance::share`]. Space and body Jacobians, which the batch path does not
//! compute, and chains without joints go through the general kernel row by row.

use crate::convert::{Kind, pose_into};
use chainacc::batch::{self as lanes, ToolJacobians, ToolPoses};
use chainacc::tolerance::{self, Allowed, Method};
use chainacc::{Chain, fk, jacobian};
use rayon::prelude::*;

/// Rows per call of the library's batch path (a UR5's poses and Jacobians of a chunk: 6 MB).
const CHUNK: usize = 1 << 14;

/// The rows of `q` (`m` rows of `n` values; `n` may be 0).
fn rows(q: &[f64], m: usize, n: usize) -> impl IndexedParallelIterator<Item = &[f64]> {
    (0..m).into_par_iter().map(move |i| &q[i * n..(i + 1) * n])
}

/// The tool pose at every row: `m` row-major 4 x 4 matrices.
pub fn fk(chain: &Chain, q: &[f64], m: usize) -> Vec<f64> {
    let n = chain.dof();
    let mut out = vec![0.0; m * 16];
    if n == 0 {
        out.par_chunks_mut(16)
            .for_each(|o| pose_into(&fk::tool_pose(chain, &[]), o));
        return out;
    }
    let mut poses = ToolPoses::default();
    for (o, qc) in out.chunks_mut(16 * CHUNK).zip(q.chunks(n * CHUNK)) {
        // Whole configurations of at least one joint: the batch path takes them (were it to
        // refuse, the general kernel computes the chunk).
        if lanes::tool_poses(chain, qc, &mut poses).is_ok() {
            o.par_chunks_mut(16)
                .enumerate()
                .for_each(|(i, o)| pose_into(&poses.pose(i), o));
        } else {
            o.par_chunks_mut(16)
                .zip(rows(qc, qc.len() / n, n))
                .for_each(|(o, qi)| pose_into(&fk::tool_pose(chain, qi), o));
        }
    }
    out
}

/// Calls `each(chunk output, tool Jacobians of the chunk's rows)` for consecutive chunks of
/// [`CHUNK`] rows of `q` (`per` output values per row), from the library's batch path. `false`
/// for a chain without joints, which the batch path does not take (or were it to refuse a
/// chunk): the caller then computes every row with the general kernel.
fn by_tool_jacobians(
    chain: &Chain,
    q: &[f64],
    out: &mut [f64],
    per: usize,
    each: impl Fn(&mut [f64], &ToolJacobians),
) -> bool {
    let n = chain.dof();
    if n == 0 {
        return false;
    }
    let mut tj = ToolJacobians::default();
    for (o, qc) in out.chunks_mut(per * CHUNK).zip(q.chunks(n * CHUNK)) {
        if lanes::tool_jacobians(chain, qc, &mut tj).is_err() {
            return false;
        }
        each(o, &tj);
    }
    true
}

/// The Jacobian of `kind` at every row: `m` row-major `kind.rows() x n` matrices.
pub fn jacobian(chain: &Chain, q: &[f64], m: usize, kind: Kind) -> Vec<f64> {
    let n = chain.dof();
    let r = kind.rows();
    let per = r * n;
    if per == 0 {
        return Vec::new();
    }
    let mut out = vec![0.0; m * per];
    // Rows 0..3 of the tool Jacobian are the tool-point Jacobian.
    if matches!(kind, Kind::Point | Kind::Tool)
        && by_tool_jacobians(chain, q, &mut out, per, |o, tj| {
            o.par_chunks_mut(per).enumerate().for_each(|(k, o)| {
                for i in 0..r {
                    for j in 0..n {
                        o[i * n + j] = tj.entry(k, i, j);
                    }
                }
            })
        })
    {
        return out;
    }
    out.par_chunks_mut(per)
        .zip(rows(q, m, n))
        .for_each(|(o, qi)| {
            let write = |get: &dyn Fn(usize, usize) -> f64, o: &mut [f64]| {
                for i in 0..r {
                    for j in 0..n {
                        o[i * n + j] = get(i, j);
                    }
                }
            };
            match kind {
                Kind::Space => {
                    let jm = jacobian::space(chain, qi);
                    write(&|i, j| jm[(i, j)], o);
                }
                Kind::Body => {
                    let jm = jacobian::body(chain, qi);
                    write(&|i, j| jm[(i, j)], o);
                }
                Kind::Point => {
                    let jm = jacobian::point(chain, qi);
                    write(&|i, j| jm[(i, j)], o);
                }
                Kind::Tool => {
                    let jm = jacobian::tool(chain, qi);
                    write(&|i, j| jm[(i, j)], o);
                }
            }
        });
    out
}

/// The all-rows (combined) tolerances at every row: `m * n` values (rad or m), NaN for a joint
/// unconstrained by every limited row.
///
/// # Errors
/// The first row's error (with its index), as `tolerance::joint_tolerances` gives it.
pub fn tolerances(
    chain: &Chain,
    q: &[f64],
    m: usize,
    allowed: &Allowed,
    method: Method,
    scales: Option<&[f64]>,
) -> Result<Vec<f64>, (usize, chainacc::Error)> {
    let n = chain.dof();
    let mut out = vec![0.0; m * n];
    let first_error = std::sync::Mutex::new(None::<(usize, chainacc::Error)>);
    let offset = std::sync::atomic::AtomicUsize::new(0);
    let batched = by_tool_jacobians(chain, q, &mut out, n, |o, tj| {
        let start = offset.fetch_add(o.len() / n, std::sync::atomic::Ordering::Relaxed);
        o.par_chunks_mut(n).enumerate().for_each(|(k, o)| {
            match tolerance::joint_tolerances(chain, &tj.jacobian(k), allowed, method, scales) {
                Ok(t) => {
                    for (x, v) in o.iter_mut().zip(&t.combined) {
                        *x = v.value().unwrap_or(f64::NAN);
                    }
                }
                Err(e) => {
                    let mut first = first_error.lock().unwrap_or_else(|p| p.into_inner());
                    if first.as_ref().is_none_or(|(i, _)| start + k < *i) {
                        *first = Some((start + k, e));
                    }
                }
            }
        })
    });
    if !batched {
        return general_tolerances(chain, q, m, allowed, method, scales);
    }
    match first_error.into_inner().unwrap_or_else(|p| p.into_inner()) {
        Some(e) => Err(e),
        None => Ok(out),
    }
}

/// [`tolerances`] with the general kernel, row by row (chains without joints).
fn general_tolerances(
    chain: &Chain,
    q: &[f64],
    m: usize,
    allowed: &Allowed,
    method: Method,
    scales: Option<&[f64]>,
) -> Result<Vec<f64>, (usize, chainacc::Error)> {
    let n = chain.dof();
    let per_row: Vec<Vec<f64>> = rows(q, m, n)
        .enumerate()
        .map(|(i, qi)| {
            let jt = jacobian::tool(chain, qi);
            tolerance::joint_tolerances(chain, &jt, allowed, method, scales)
                .map(|t| {
                    t.combined
                        .iter()
                        .map(|v| v.value().unwrap_or(f64::NAN))
                        .collect()
                })
                .map_err(|e| (i, e))
        })
        .collect::<Result<_, _>>()?;
    Ok(per_row.concat())
}
