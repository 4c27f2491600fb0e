//! The one-point pipeline ([`chainacc::tolerance::point`]) against the general one
//! ([`chainacc::tolerance::joint_tolerances`] on the general kernel's tool Jacobian): the
//! tool-point Jacobian of [`PointJacobian`] (position part only) and of [`FrameJacobian`], and
//! equal errors on both, to 1e-14 relative on every bundled and reference robot at random
//! configurations, with and without per-joint scales.

use chainacc::kinematics::fused::{FrameJacobian, PointJacobian};
use chainacc::tolerance::{self, Allowed, JointTolerance, Method};
use chainacc::{JointKind, jacobian};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

use crate::common;
use common::fixtures::{load_or_guess_tip as load, urdf_files};

const TOL: f64 = 1e-14;
const ALLOWED: [f64; 3] = [0.0075, 0.0075, 0.0125];

fn same(a: JointTolerance, b: JointTolerance, what: &str) {
    match (a.value(), b.value()) {
        (Some(x), Some(y)) => assert!((x - y).abs() <= TOL * y.abs(), "{what}: {x} vs {y}"),
        (None, None) => {}
        _ => panic!("{what}: {a:?} vs {b:?}"),
    }
}

#[test]
fn point_pipeline_equals_the_general_one() {
    let mut rng = Pcg64::seed_from_u64(100);
    let allowed = Allowed::new(ALLOWED[0], ALLOWED[1], ALLOWED[2]).unwrap();
    let mut checked = 0;
    for f in urdf_files() {
        let chain = load(&f);
        let Some(kernel) = chain.kernel() else {
            continue;
        };
        let n = chain.dof();
        let (mut fj, mut pj) = (FrameJacobian::default(), PointJacobian::default());
        for k in 0..40 {
            let q: Vec<f64> = chain
                .joints()
                .iter()
                .map(|j| match j.kind {
                    JointKind::Prismatic => rng.random_range(-0.5..0.5),
                    _ => rng.random_range(-4.0..4.0),
                })
                .collect();
            let what = format!("{} sample {k}", f.display());
            fj.update(kernel, &q);
            pj.update(kernel, &q);
            let jp = jacobian::point(&chain, &q);
            let scale = jp.abs().max().max(1.0);
            for j in 0..n {
                for r in 0..3 {
                    let (a, b) = (pj.columns()[j][r], jp[(r, j)]);
                    assert!(
                        (a - b).abs() <= TOL * scale,
                        "{what}: column {j} {a} vs {b}"
                    );
                    assert!((fj.point_column(j)[r] - b).abs() <= TOL * scale, "{what}");
                }
            }
            assert!(
                (pj.point() - fj.point()).norm() <= TOL * scale,
                "{what}: point"
            );
            let scales: Option<Vec<f64>> = (chain.mixes_units() || k % 2 == 1)
                .then(|| (0..n).map(|_| rng.random_range(0.2..3.0)).collect());
            let general = tolerance::joint_tolerances(
                &chain,
                &jacobian::tool(&chain, &q),
                &allowed,
                Method::EqualErrors,
                scales.as_deref(),
            )
            .unwrap();
            for t in [
                tolerance::point::equal_errors(&fj, ALLOWED, scales.as_deref()),
                tolerance::point::equal_errors_at(&pj, ALLOWED, scales.as_deref()),
            ] {
                for j in 0..n {
                    same(
                        t.combined[j],
                        general.combined[j],
                        &format!("{what} joint {j}"),
                    );
                    for a in 0..3 {
                        same(t.axes[a][j], general.axes[a].joints[j], &what);
                    }
                }
                for a in 0..3 {
                    let s = general.axes[a].sum;
                    assert!((t.sums[a] - s).abs() <= TOL * s.max(1e-300), "{what}");
                }
                checked += 1;
            }
        }
    }
    assert!(checked > 100, "{checked} points");
}
