//! `chainacc analyze` of a long trajectory: `cargo bench --bench analyze`.
//!
//! * `analyze/line_1000000/ur5`: the UR5 example's 400 mm line (`configs/ur5.yaml`, the paper's
//!   problem: allowed tool-point errors, equal errors and equal effects) with 1,000,000 samples,
//!   analysed and written as `chainacc analyze` writes it ([`chainacc::report::write_analysis`]:
//!   warm-started IK, the allowed errors, the streamed CSV, summary.json, the figures, the HTML)
//!   into a temporary folder.
//! * `analyze/line_1000000/rrr`: the same on the R-R-R (one method).
//!
//! The target: under 2 s on 2 cores, peak memory under 100 MB (measure the memory with
//! `/usr/bin/time -v target/release/chainacc analyze CONFIG --out DIR`).

use chainacc::config::{LoadedConfig, Source};
use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use std::time::Duration;

const SAMPLES: usize = 1_000_000;

fn ur5() -> LoadedConfig {
    let path = format!("{}/configs/ur5.yaml", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).expect("configs/ur5.yaml");
    let text = text.replace("samples: 41", &format!("samples: {SAMPLES}"));
    assert!(text.contains(&format!("samples: {SAMPLES}")));
    LoadedConfig::parse(text, Source::File(path.into())).expect("ur5 config")
}

fn rrr() -> LoadedConfig {
    let yaml = format!(
        "robot: {{ urdf: {}/robots/rrr.urdf }}\n\
         allowed: {{ x: 7.5 mm, y: 7.5 mm, z: 12.5 mm }}\n\
         trajectories:\n  - name: AB\n    line: {{ from: [-0.5, 1.5, 1.5], to: [0.0, 1.5, 1.5] }}\n    \
         samples: {SAMPLES}\n    seed: [0.26, 0.64, -1.37]\n",
        env!("CARGO_MANIFEST_DIR")
    );
    LoadedConfig::parse(yaml, Source::File("rrr_line.yaml".into())).expect("rrr config")
}

fn analyze(c: &mut Criterion) {
    let mut g = c.benchmark_group("analyze");
    g.sample_size(10).measurement_time(Duration::from_secs(30));
    g.throughput(Throughput::Elements(SAMPLES as u64));
    for (name, cfg) in [("ur5", ur5()), ("rrr", rrr())] {
        let (chain, settings) = cfg.resolve().expect("resolve");
        g.bench_function(BenchmarkId::new("line_1000000", name), |b| {
            b.iter(|| {
                let dir = tempfile::tempdir().expect("temp dir");
                let w =
                    chainacc::report::write_analysis(&chain, &settings, "x", &cfg.text, dir.path())
                        .expect("analyze");
                assert_eq!(w.analysis.trajectories[0].samples_total, SAMPLES);
            })
        });
    }
    g.finish();
}

criterion_group!(benches, analyze);
criterion_main!(benches);
