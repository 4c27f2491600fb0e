//! Maps and dynamics: `cargo bench --bench map`.
//!
//! * `map/joint_grid_1000x1000/ur5`: the cells of a 1000 x 1000 grid over the UR5's joints 2 and
//!   3 ([`chainacc::batch::map::compute`]: fused Jacobian, equal errors, conditioning), no file.
//! * `map/csv_1000x1000/rrr`: the same grid on the R-R-R written as `chainacc map` writes it
//!   (streamed CSV, statistics, heat map) into a temporary folder.
//! * `map/cartesian_300x300/rrr`: a 300 x 300 plane of tool-point targets, IK per cell.
//! * `rnea/ur5`: inverse dynamics at one state, as Pinocchio's `rnea`.

use chainacc::batch::map::{self, Domain, GridAxis, MapSpec, Shard};
use chainacc::dynamics;
use chainacc::tolerance::{Allowed, Method};
use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;

mod common;
use common::robots;

fn grid(base: Vec<f64>, a: usize, b: usize, n: usize) -> Domain {
    let axis = GridAxis {
        lo: -3.0,
        hi: 3.0,
        count: n,
    };
    Domain::Joints {
        base,
        axes: vec![(a, axis), (b, axis)],
    }
}

fn spec(domain: Domain) -> MapSpec {
    MapSpec {
        domain,
        allowed: Allowed::new(0.001, 0.001, 0.001).expect("allowed"),
        method: Method::EqualErrors,
        scales: None,
        ik: Default::default(),
    }
}

fn maps(c: &mut Criterion) {
    let rs = robots();
    let mut g = c.benchmark_group("map");
    g.sample_size(10).measurement_time(Duration::from_secs(12));
    let ur5 = rs.iter().find(|r| r.name == "ur5").expect("ur5");
    let s = spec(grid(ur5.q(0).to_vec(), 1, 2, 1000));
    g.throughput(Throughput::Elements(1_000_000));
    g.bench_function(BenchmarkId::new("joint_grid_1000x1000", "ur5"), |b| {
        b.iter(|| {
            let mut k = 0usize;
            map::compute(&ur5.chain, &s, 0..1_000_000, &mut |cells| {
                k += cells.len();
                Ok(())
            })
            .expect("map");
            black_box(k)
        })
    });
    let rrr = rs.iter().find(|r| r.name == "rrr").expect("rrr");
    let s = spec(grid(vec![0.0; 3], 1, 2, 1000));
    let dir = tempfile::tempdir().expect("temp dir");
    g.bench_function(BenchmarkId::new("csv_1000x1000", "rrr"), |b| {
        b.iter(|| {
            chainacc::report::map::write_map(&rrr.chain, &s, Shard::WHOLE, dir.path(), &|_| {})
                .expect("map files")
        })
    });
    let plane = Domain::Cartesian {
        axes: [
            GridAxis {
                lo: -0.5,
                hi: 0.5,
                count: 300,
            },
            GridAxis {
                lo: 1.0,
                hi: 1.5,
                count: 300,
            },
            GridAxis {
                lo: 1.5,
                hi: 1.5,
                count: 1,
            },
        ],
        seed: vec![0.26, 0.64, -1.37],
    };
    let s = spec(plane);
    g.throughput(Throughput::Elements(90_000));
    g.bench_function(BenchmarkId::new("cartesian_300x300", "rrr"), |b| {
        b.iter(|| {
            map::compute(&rrr.chain, &s, 0..90_000, &mut |cells| {
                black_box(cells.len());
                Ok(())
            })
            .expect("map")
        })
    });
    g.finish();
}

fn rnea(c: &mut Criterion) {
    let rs = robots();
    let ur5 = rs.iter().find(|r| r.name == "ur5").expect("ur5");
    let model = dynamics::Model::new(&ur5.chain).expect("UR5 inertials");
    let mut ws = dynamics::Workspace::new(&model);
    let (qd, qdd) = ([0.3; 6], [0.2; 6]);
    let mut i = 0;
    c.bench_function("rnea/ur5", |b| {
        b.iter(|| {
            i = (i + 1) & (common::CONFIGS - 1);
            dynamics::rnea(&model, &mut ws, black_box(ur5.q(i)), &qd, &qdd)[0]
        })
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().without_plots();
    targets = maps, rnea
}
criterion_main!(benches);
