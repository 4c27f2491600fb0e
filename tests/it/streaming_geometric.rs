//! A long trajectory with `geometric_errors:` (`chainacc::analysis::stream`): the pose errors
//! computed per block, the turning values (eq. 58) gathered as running reductions,
//! `<name>_geometric.csv` written block by block. Checked against the kernels alone: every row
//! of `_geometric.csv` is the direct model (`errors::direct`) at the joint values the kinematics
//! give for its sample (the whole path followed at once, or the joint path's own values), to
//! 1e-12; each turning value is the first largest (smallest) value of its column, found by a
//! plain scan; every sample a turning value names is kept, and every column the pose-error figure
//! plots has its extremes at kept samples in each of the figure's stretches.

use crate::common;
use chainacc::config::{LoadedConfig, Source};
use chainacc::report;
use common::stream::{assert_near, column, joints_along, table};

/// An R-R-R line through P0 (as the bundled AB), untimed, with the bundled geometric errors.
fn rrr(samples: usize) -> LoadedConfig {
    rrr_along(
        "line: { from: [-0.5, 1.5, 1.5], to: [0.0, 1.5, 1.5] }\n    seed: [0.26, 0.64, -1.37]",
        samples,
    )
}

/// As [`rrr`], along `path` (its YAML).
fn rrr_along(path: &str, samples: usize) -> LoadedConfig {
    let yaml = format!(
        "robot: {{ urdf: {}/robots/rrr.urdf }}\n\
         allowed: {{ x: 7.5 mm, y: 7.5 mm, z: 12.5 mm }}\n\
         methods: [equal-errors, equal-effects]\n\
         {}\
         trajectories:\n  - name: AB\n    {path}\n    samples: {samples}\n",
        env!("CARGO_MANIFEST_DIR"),
        common::fixtures::rrr_section("geometric_errors"),
    );
    LoadedConfig::parse(yaml, Source::File("streaming_geometric.yaml".into())).expect("config")
}

#[test]
fn a_long_rrr_line_has_the_direct_models_pose_errors_at_every_sample() {
    pose_errors_are_the_direct_models(&rrr(20_000), 20_000);
}

/// Joint 1 swept back and forth through most of a turn: the pose errors rise and fall again and
/// again between the joints' own extremes (at the ends of the legs), so that a stretch of the
/// figure holds an extreme of an error that no joint, allowed error or turning value names.
#[test]
fn a_joint_path_sweeping_joint_1_to_and_fro_keeps_every_stretchs_error_extremes() {
    let path =
        "joint_path: [[-3.0, 0.4, -1.6], [3.0, 0.9, -1.0], [-3.0, 0.5, -1.4], [3.0, 0.8, -1.2]]";
    pose_errors_are_the_direct_models(&rrr_along(path, 12_000), 12_000);
}

/// Analyses the one trajectory of `cfg` into a folder (as `chainacc analyze` does) and checks
/// its `_geometric.csv`, turning values and kept samples against the kernels.
fn pose_errors_are_the_direct_models(cfg: &LoadedConfig, samples: usize) {
    let run = common::stream::write(cfg, samples, samples / 4);
    let t = run.trajectory();
    let g = run.settings.geometric.as_ref().unwrap();
    let geometric_csv = run.read("AB_geometric.csv");
    assert!(
        run.written
            .files
            .iter()
            .all(|(n, _)| n != "AB_geometric.csv")
    );
    let (header, rows) = table(&geometric_csv);
    assert_eq!(rows.len(), samples);

    // Every row: the direct model at the sample's joint values (written with `{:e}`: the value
    // itself), first order, exact, worst case and 3 sigma.
    for (k, (row, q)) in rows
        .iter()
        .zip(joints_along(&run.chain, run.spec(), &run.settings))
        .enumerate()
    {
        let d = chainacc::errors::direct(&g.model, &g.set, &q).unwrap();
        let norms = |e: &chainacc::errors::PoseError| [e.position().norm(), e.orientation().norm()];
        let expected: Vec<f64> = d
            .linear
            .0
            .iter()
            .copied()
            .chain(norms(&d.linear))
            .chain(d.exact.0.iter().copied())
            .chain(norms(&d.exact))
            .chain(d.worst_case.rows.0.iter().copied())
            .chain([d.worst_case.position_norm, d.worst_case.orientation_norm])
            .chain(d.three_sigma.0.iter().copied())
            .chain([3.0 * d.sigma_norms[0], 3.0 * d.sigma_norms[1]])
            .collect();
        assert_eq!(row.len(), 2 + expected.len());
        for (c, v) in expected.iter().enumerate() {
            let cell: f64 = row[2 + c].parse().unwrap();
            assert_near(
                cell,
                *v,
                1e-12,
                1e-9,
                &format!("row {k}: {}", header[2 + c]),
            );
        }
    }

    // The turning values: the pose components and the two worst-case bounds (untimed: no time),
    // each the first largest (smallest) value of its column, at a kept sample.
    let names: Vec<&str> = t.turning.iter().map(|r| r.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "dx",
            "dy",
            "dz",
            "drx",
            "dry",
            "drz",
            "worst |d|",
            "worst |delta|"
        ]
    );
    assert!(t.rate_minima.is_empty());
    let columns = [
        "linear_dx_m",
        "linear_dy_m",
        "linear_dz_m",
        "linear_drx_rad",
        "linear_dry_rad",
        "linear_drz_rad",
        "worstcase_norm_d_m",
        "worstcase_norm_delta_rad",
    ];
    for (r, col) in t.turning.iter().zip(columns) {
        let c = column(&header, col);
        let v: Vec<f64> = rows.iter().map(|r| r[c].parse().unwrap()).collect();
        let (hi, lo) = common::stream::first_extremes(&v);
        assert_eq!((r.max.sample, r.max.value), (hi, v[hi]), "{} max", r.name);
        assert_eq!((r.min.sample, r.min.value), (lo, v[lo]), "{} min", r.name);
        let u: f64 = rows[hi][column(&header, "u")].parse().unwrap();
        assert!(
            (r.max.u - u).abs() <= 1e-6,
            "{}: u {} vs {u}",
            r.name,
            r.max.u
        );
        assert_eq!(r.max.t, None);
        for e in [r.max, r.min] {
            let s = common::stream::kept_sample(t, e.sample);
            assert!(s.geometric.is_some());
        }
    }
    // The summary's line of the geometric errors names the largest bounds.
    assert!(
        report::summary(&run.written.analysis, "x")
            .lines()
            .any(|l| l.contains("Geometric errors along the path"))
    );

    // Every column the pose-error figure plots (the bounds, worst case, 3 sigma and exact, and the
    // signed components) has its smallest and largest value at a kept row, over the whole path
    // and within each of the figure's stretches.
    let plotted = common::stream::pose_error_columns(&header);
    assert_eq!(plotted.len(), 6 + 3 * 2, "{header:?}");
    common::stream::stretch_extremes_kept(&header, &rows, &plotted, &run.kept());
}
