//! Numeric comparisons: slices entry by entry, nalgebra matrices, and the finite differences that
//! check the Jacobians.

use chainacc::Pose;
use nalgebra::{Dim, Matrix, Matrix4, RawStorage};

/// Asserts that `a` and `b` have the same length and agree entry by entry to `tol` (absolute);
/// a NaN never agrees.
#[track_caller]
pub(crate) fn assert_close(a: &[f64], b: &[f64], tol: f64, what: &str) {
    assert_eq!(a.len(), b.len(), "{what}: lengths differ");
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert!(
            (x - y).abs() <= tol,
            "{what}[{i}]: {x} vs {y} (tolerance {tol})\n  left:  {a:?}\n  right: {b:?}"
        );
    }
}

/// [`assert_close`] for two slices of `N` entries each (a 3-vector, or a 3 x 3 or 4 x 4 matrix
/// through `as_slice`).
///
/// (nalgebra 0.35 implements approx 0.5's traits, the dev-dependency is approx 0.7, so matrix
/// comparisons go through slices.)
#[track_caller]
pub(crate) fn assert_close_n<const N: usize>(a: &[f64], b: &[f64], eps: f64, what: &str) {
    assert_eq!(a.len(), N, "{what}: left length");
    assert_eq!(b.len(), N, "{what}: right length");
    assert_close(a, b, eps, what);
}

/// The largest absolute difference between two matrices of the same shape (NaN if any entry
/// differs by NaN).
#[track_caller]
pub(crate) fn max_abs_diff<R: Dim, C: Dim, S1, S2>(
    a: &Matrix<f64, R, C, S1>,
    b: &Matrix<f64, R, C, S2>,
) -> f64
where
    S1: RawStorage<f64, R, C>,
    S2: RawStorage<f64, R, C>,
{
    assert_eq!(a.shape(), b.shape(), "shapes differ");
    a.iter()
        .zip(b.iter())
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, |m: f64, d| if d > m || d.is_nan() { d } else { m })
}

/// The 4 x 4 homogeneous matrix of a pose.
pub(crate) fn h(p: &Pose) -> Matrix4<f64> {
    p.to_homogeneous()
}

/// Step of the central differences. The truncation error is about `h^2 |T'''| / 6` and the
/// rounding error about `eps |T| / h`; `h = 1e-5` balances them for these few-metre chains, with
/// errors up to about 1e-9 over 20000 cases (with `h = 1e-6`, rounding alone reaches 3e-9).
pub(crate) const FD_STEP: f64 = 1e-5;
/// How far an analytic Jacobian may be from central differences of FK.
pub(crate) const FD_TOL: f64 = 1e-8;

/// The twist `(w, v)` of an element `[V] = [[w]x, v; 0, 0]` of se(3), angular first.
pub(crate) fn twist_of(m: &Matrix4<f64>) -> [f64; 6] {
    [
        0.5 * (m[(2, 1)] - m[(1, 2)]),
        0.5 * (m[(0, 2)] - m[(2, 0)]),
        0.5 * (m[(1, 0)] - m[(0, 1)]),
        m[(0, 3)],
        m[(1, 3)],
        m[(2, 3)],
    ]
}
