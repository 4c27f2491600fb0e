//! Single-call kernels, per robot (R-R-R, UR5, Panda): `cargo bench --bench kinematics`.
//!
//! Rows of issue 13's table, each for the general kernel (`general`), the fused one (`fused`) and,
//! where it has the operation, the k crate (`k`), all in the same run:
//! * `fk/<robot>`: the tool pose;
//! * `fk_jacobian/<robot>`: the tool pose and the 6 x n tool Jacobian (Pinocchio's
//!   `computeFrameJacobian(LOCAL_WORLD_ALIGNED)`);
//! * `point_jacobian/<robot>`: the tool point and the 3 x n tool-point Jacobian (`fused`: the
//!   position-only [`fused::PointJacobian`]; target <= 100 ns on the UR5);
//! * `point_tolerances/<robot>`: the paper's problem at one point, tool-point Jacobian and
//!   equal-errors tolerances (`general` also computes the conditioning, as `analyze` reports it;
//!   `fused` on the full [`FrameJacobian`] without it, `fused_point` on the position-only
//!   [`fused::PointJacobian`] (the target row, <= 200 ns on the UR5), `fused_conditioning` with
//!   the fixed-size conditioning);
//! * `ik_pose_warm/<robot>`: Newton-Raphson to a pose target 0.01 rad away in every joint.
//!
//! Configurations cycle through 64 random ones within the limits, as Pinocchio's timing does.

use chainacc::kinematics::fused::{self, FrameJacobian};
use chainacc::{Workspace, fk, ik, jacobian, tolerance};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use nalgebra::{Matrix3xX, Matrix6xX};
use std::hint::black_box;
use std::time::Duration;

mod common;
use common::{Robot, k_chain, robots};

fn fk_rows(c: &mut Criterion, r: &Robot) {
    let kernel = r.chain.kernel().expect("fused kernel");
    let mut g = c.benchmark_group("fk");
    let mut i = 0usize;
    g.bench_function(BenchmarkId::new("general", r.name), |b| {
        b.iter(|| {
            i += 1;
            fk::tool_pose(&r.chain, black_box(r.q(i)))
        })
    });
    g.bench_function(BenchmarkId::new("fused", r.name), |b| {
        b.iter(|| {
            i += 1;
            fused::tool_pose(kernel, black_box(r.q(i)))
        })
    });
    let kc = k_chain(r);
    g.bench_function(BenchmarkId::new("k", r.name), |b| {
        b.iter(|| {
            i += 1;
            kc.set_joint_positions_unchecked(black_box(r.q(i)));
            kc.update_transforms();
            kc.end_transform()
        })
    });
    g.finish();
}

fn jacobian_rows(c: &mut Criterion, r: &Robot) {
    let kernel = r.chain.kernel().expect("fused kernel");
    let n = r.chain.dof();
    let mut i = 0usize;
    let mut g = c.benchmark_group("fk_jacobian");
    let mut ws = Workspace::new(&r.chain);
    let mut jt = Matrix6xX::zeros(n);
    g.bench_function(BenchmarkId::new("general", r.name), |b| {
        b.iter(|| {
            i += 1;
            ws.update(&r.chain, black_box(r.q(i)));
            ws.tool_jacobian_into(&mut jt);
            black_box((&ws.pose, &jt));
        })
    });
    let mut fj = FrameJacobian::default();
    g.bench_function(BenchmarkId::new("fused", r.name), |b| {
        b.iter(|| {
            i += 1;
            fj.update(kernel, black_box(r.q(i)));
            black_box((fj.pose(), fj.tool_columns()))
        })
    });
    let kc = k_chain(r);
    g.bench_function(BenchmarkId::new("k", r.name), |b| {
        b.iter(|| {
            i += 1;
            kc.set_joint_positions_unchecked(black_box(r.q(i)));
            kc.update_transforms();
            (kc.end_transform(), k::jacobian(&kc))
        })
    });
    g.finish();

    let mut g = c.benchmark_group("point_jacobian");
    let mut jp = Matrix3xX::zeros(n);
    g.bench_function(BenchmarkId::new("general", r.name), |b| {
        b.iter(|| {
            i += 1;
            ws.update(&r.chain, black_box(r.q(i)));
            ws.point_jacobian_into(&mut jp);
            black_box((ws.point(), &jp));
        })
    });
    let mut pj = fused::PointJacobian::default();
    g.bench_function(BenchmarkId::new("fused", r.name), |b| {
        b.iter(|| {
            i += 1;
            pj.update(kernel, black_box(r.q(i)));
            black_box(&pj);
        })
    });
    g.finish();
}

fn tolerance_rows(c: &mut Criterion, r: &Robot) {
    let kernel = r.chain.kernel().expect("fused kernel");
    let allowed = tolerance::Allowed::new(0.0075, 0.0075, 0.0125).expect("positive");
    let scales = r.chain.mixes_units().then(|| vec![1.0; r.chain.dof()]);
    let mut i = 0usize;
    let mut g = c.benchmark_group("point_tolerances");
    g.bench_function(BenchmarkId::new("general", r.name), |b| {
        b.iter(|| {
            i += 1;
            let jt = jacobian::tool(&r.chain, black_box(r.q(i)));
            tolerance::joint_tolerances(
                &r.chain,
                &jt,
                &allowed,
                tolerance::Method::EqualErrors,
                scales.as_deref(),
            )
            .expect("tolerances")
        })
    });
    let mut fj = FrameJacobian::default();
    g.bench_function(BenchmarkId::new("fused", r.name), |b| {
        b.iter(|| {
            i += 1;
            fj.update(kernel, black_box(r.q(i)));
            tolerance::point::equal_errors(&fj, [0.0075, 0.0075, 0.0125], scales.as_deref())
        })
    });
    // The paper's problem at one point: the position-only Jacobian and equal errors (the target
    // row of issue 13, at most 200 ns on the UR5).
    let mut pj = fused::PointJacobian::default();
    g.bench_function(BenchmarkId::new("fused_point", r.name), |b| {
        b.iter(|| {
            i += 1;
            pj.update(kernel, black_box(r.q(i)));
            tolerance::point::equal_errors_at(&pj, [0.0075, 0.0075, 0.0125], scales.as_deref())
        })
    });
    g.bench_function(BenchmarkId::new("fused_conditioning", r.name), |b| {
        b.iter(|| {
            i += 1;
            fj.update(kernel, black_box(r.q(i)));
            let t =
                tolerance::point::equal_errors(&fj, [0.0075, 0.0075, 0.0125], scales.as_deref());
            (t, tolerance::point::point_conditioning(&fj))
        })
    });
    g.finish();
}

fn ik_rows(c: &mut Criterion, r: &Robot) {
    if r.chain.dof() < 6 {
        return;
    }
    let options = ik::IkOptions::default();
    let seed = r.q(0).to_vec();
    let moved: Vec<f64> = seed.iter().map(|v| v + 0.01).collect();
    let goal = fk::tool_pose(&r.chain, &moved);
    let target = ik::Target::Pose(goal);
    let mut g = c.benchmark_group("ik_pose_warm");
    g.bench_function(BenchmarkId::new("general", r.name), |b| {
        b.iter(|| {
            ik::solve(&r.chain, black_box(&target), black_box(&seed), &options).expect("converges")
        })
    });
    let kc = k_chain(r);
    // k's default accuracy (1 mm, 0.005 rad) is far looser than chainacc's 1e-12: ask for 1e-9.
    let solver = k::JacobianIkSolver::new(1e-9, 1e-9, 1.0, 100);
    let t = goal.translation.vector;
    let q = k::nalgebra::UnitQuaternion::from_rotation_matrix(
        &k::nalgebra::Rotation3::from_matrix_unchecked(k::nalgebra::Matrix3::from_iterator(
            goal.rotation.matrix().iter().copied(),
        )),
    );
    let k_target =
        k::nalgebra::Isometry3::from_parts(k::nalgebra::Translation3::new(t.x, t.y, t.z), q);
    g.bench_function(BenchmarkId::new("k", r.name), |b| {
        b.iter(|| {
            kc.set_joint_positions_unchecked(&seed);
            use k::InverseKinematicsSolver;
            solver
                .solve(&kc, black_box(&k_target))
                .expect("k converges")
        })
    });
    g.finish();
}

fn kinematics(c: &mut Criterion) {
    for r in robots() {
        fk_rows(c, &r);
        jacobian_rows(c, &r);
        tolerance_rows(c, &r);
        ik_rows(c, &r);
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .without_plots()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
        .sample_size(40);
    targets = kinematics
}
criterion_main!(benches);
