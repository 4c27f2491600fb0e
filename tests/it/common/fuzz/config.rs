//! The config fuzzing's starting point and bounds: `configs/rrr.yaml` with an absolute `urdf:`,
//! and the limits that keep one config's analysis short.

use crate::common::fixtures::repo;
use chainacc::config::LoadedConfig;
use chainacc::{analysis, report};
use std::fmt::Write as _;
use std::sync::OnceLock;

/// configs/rrr.yaml with its `urdf:` made absolute.
pub(crate) fn base_config() -> &'static str {
    static TEXT: OnceLock<String> = OnceLock::new();
    TEXT.get_or_init(|| {
        let text = std::fs::read_to_string(repo("configs/rrr.yaml")).expect("configs/rrr.yaml");
        let urdf = repo("robots/rrr.urdf");
        let mut out = String::new();
        let mut replaced = false;
        for line in text.lines() {
            if line.trim_start().starts_with("urdf:") {
                let indent = &line[..line.len() - line.trim_start().len()];
                let _ = writeln!(out, "{indent}urdf: {}", urdf.display());
                replaced = true;
            } else {
                let _ = writeln!(out, "{line}");
            }
        }
        assert!(replaced, "configs/rrr.yaml has no urdf: line");
        out
    })
}

/// The most trajectory samples a fuzz case runs (more is clamped to this, unless it is above the
/// library's own limit, which must then be refused).
pub(crate) const FUZZ_SAMPLES: usize = 200;

/// Bounds the work of one config: no certification, at most [`FUZZ_SAMPLES`] samples a
/// trajectory and 200 Monte Carlo samples, every branch only at points.
pub(crate) fn bound_config(cfg: &mut LoadedConfig) {
    let c = &mut cfg.config;
    c.certify = false;
    if let Some(m) = &mut c.monte_carlo
        && m.samples > 200
        && m.samples <= chainacc::analysis::settings::MAX_MONTE_CARLO_SAMPLES
    {
        m.samples = 200;
    }
    for t in &mut c.trajectories {
        t.all_branches = false;
        if t.samples > FUZZ_SAMPLES
            && t.samples <= chainacc::analysis::settings::MAX_TRAJECTORY_SAMPLES
        {
            t.samples = FUZZ_SAMPLES;
        }
    }
    c.points.truncate(3);
    c.trajectories.truncate(4);
}

/// The output files `chainacc analyze` writes for an analysis of `cfg`.
pub(crate) fn output_files(
    a: &analysis::Analysis,
    cfg: &LoadedConfig,
) -> Result<Vec<(String, Vec<u8>)>, String> {
    report::output_files(a, &cfg.name(), &cfg.text)
        .map_err(|e| format!("report::output_files: {e}"))
}
