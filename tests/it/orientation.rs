//! Orientation limits: allowed rotation errors of the tool frame about the base axes (rows rx, ry,
//! rz), through the tool Jacobian's angular rows, equal errors and equal effects, the corner
//! tables, the whole-box worst case and its proven bound, certification and allocation, on the UR5
//! and the Panda; the tool Jacobian against Pinocchio's LOCAL_WORLD_ALIGNED Jacobian.

use chainacc::tolerance::allocation::{self, Constraints};
use chainacc::tolerance::certify::certify;
use chainacc::tolerance::verify::corner_tables;
use chainacc::tolerance::worst_case::{WorstCaseOptions, worst_case};
use chainacc::tolerance::{Allowed, Method, Row, joint_tolerances, pose_error};
use chainacc::{Chain, fk, jacobian};
use serde_json::Value;

use crate::common;
use common::cli::{chainacc, run_json, run_ok};
use common::fixtures::{repo, ur5};
use common::json::{matrix_of, vec_of};
use common::reference::{load, read_json};

/// Position and orientation limits of a precision task: 0.5 mm and 0.05 deg.
fn six_rows() -> Allowed {
    let a = 0.05f64.to_radians();
    Allowed::from_rows([
        (Row::X, 5e-4),
        (Row::Y, 5e-4),
        (Row::Z, 5e-4),
        (Row::Rx, a),
        (Row::Ry, a),
        (Row::Rz, a),
    ])
    .unwrap()
}

fn panda() -> (Chain, Vec<f64>) {
    let reference = read_json("ref_panda.json");
    let chain = load(&reference);
    let q = vec_of(&reference["samples"][0], "q");
    (chain, q)
}

#[test]
fn tool_jacobian_is_pinocchios_local_world_aligned_jacobian() {
    for file in ["ref_ur5.json", "ref_panda.json", "ref_kinova.json"] {
        let reference = read_json(file);
        let chain = load(&reference);
        for s in reference["samples"].as_array().unwrap() {
            let q = vec_of(s, "q");
            let ours = jacobian::tool(&chain, &q);
            let theirs = matrix_of(s, "jacobian_lwa");
            let d = (0..6)
                .flat_map(|r| (0..chain.dof()).map(move |c| (r, c)))
                .map(|(r, c)| (ours[(r, c)] - theirs[(r, c)]).abs())
                .fold(0.0, f64::max);
            assert!(d < 1e-12, "{file}: tool Jacobian differs by {d:e}");
        }
    }
}

#[test]
fn equal_errors_with_orientation_rows() {
    let (chain, q) = ur5();
    let jt = jacobian::tool(&chain, &q);
    let allowed = six_rows();
    let t = joint_tolerances(&chain, &jt, &allowed, Method::EqualErrors, None).unwrap();
    assert_eq!(t.axes.len(), 6);
    for (ax, (row, da)) in t.axes.iter().zip(allowed.iter()) {
        assert_eq!(ax.axis, row);
        // Eq. 16 on the row: da / sum_j |J_t[row, j]|.
        let sum: f64 = (0..6).map(|j| jt[(row.index(), j)].abs()).sum();
        let v = ax.joints[0].value().unwrap();
        assert!((v - da / sum).abs() <= 1e-15 * v, "{row}");
    }
    // The combined tolerance is the smallest row's, and an orientation row binds on the UR5 here.
    let all = t.combined[0].value().unwrap();
    let smallest = t
        .axes
        .iter()
        .map(|a| a.joints[0].value().unwrap())
        .fold(f64::INFINITY, f64::min);
    assert_eq!(all, smallest);
    assert!(t.angular_conditioning.is_some());
}

#[test]
fn equal_effects_give_every_joint_the_same_share_of_a_rotation_row() {
    let (chain, q) = panda();
    let jt = jacobian::tool(&chain, &q);
    let rz = Allowed::from_rows([(Row::Rz, 1e-3)]).unwrap();
    let t = joint_tolerances(&chain, &jt, &rz, Method::EqualEffects, None).unwrap();
    let n = chain.dof() as f64;
    for (j, tol) in t.axes[0].joints.iter().enumerate() {
        if let Some(v) = tol.value() {
            assert!((jt[(5, j)].abs() * v - 1e-3 / n).abs() < 1e-15);
        }
    }
}

#[test]
fn corner_tables_worst_case_and_bound_agree_for_rotations() {
    let (chain, q) = panda();
    let dq = vec![2e-3; chain.dof()];
    let rows: Vec<(Row, f64)> = Row::ALL.iter().map(|&r| (r, 1.0)).collect();
    let tables = corner_tables(&chain, &q, &dq, &rows).unwrap();
    let t0 = fk::tool_pose(&chain, &q);
    let w = worst_case(&chain, &q, &dq, &Row::ALL, &WorstCaseOptions::default());
    for ((row, table), e) in Row::ALL.iter().zip(&tables).zip(&w.axes) {
        assert_eq!(table.corners.len(), 1 << chain.dof());
        // An orientation row's nominal is 0 and its values are the rotation error at the corner.
        let k = 77; // an arbitrary corner
        let c = &table.corners[k];
        let qc: Vec<f64> = q
            .iter()
            .zip(&c.signs)
            .zip(&dq)
            .map(|((q, s), h)| q + f64::from(*s) * h)
            .collect();
        let expected = if row.is_angular() {
            pose_error(&t0, &fk::tool_pose(&chain, &qc))[row.index()]
        } else {
            fk::tool_point(&chain, &qc)[row.axis()]
        };
        assert!((c.value - expected).abs() < 1e-15, "{row}");
        // Every corner is within the sampled worst case, which is within the proven bound.
        let worst = table
            .corners
            .iter()
            .map(|c| (c.value - table.nominal).abs())
            .fold(0.0, f64::max);
        assert!(
            worst <= e.sampled * (1.0 + 1e-12),
            "{row}: {worst} > {}",
            e.sampled
        );
        assert!(e.sampled <= e.bound, "{row}");
        // First order is close to the sampled worst for a small box.
        assert!(
            (e.sampled - e.first_order).abs() < 0.05 * e.first_order,
            "{row}"
        );
    }
}

#[test]
fn certified_orientation_tolerances_hold_over_the_box() {
    let (chain, q) = ur5();
    let allowed = Allowed::from_rows([(Row::X, 5e-4), (Row::Rz, 0.05f64.to_radians())]).unwrap();
    let jt = jacobian::tool(&chain, &q);
    let t = joint_tolerances(&chain, &jt, &allowed, Method::EqualErrors, None).unwrap();
    let shape: Vec<f64> = t.combined.iter().map(|v| v.value().unwrap()).collect();
    let c = certify(&chain, &q, &shape, &allowed, &Default::default());
    let rz = c.row(Row::Rz).unwrap();
    assert!(
        rz.proven <= rz.sampled && rz.proven > 0.9 * rz.first_order,
        "{rz:?}"
    );
    // At the proven scale the bound holds, and no corner leaves the limits.
    let dq: Vec<f64> = c.shape_at(c.all.proven);
    let rows: Vec<(Row, f64)> = allowed.iter().collect();
    for table in corner_tables(&chain, &q, &dq, &rows).unwrap() {
        assert_eq!(table.outside, 0, "{}", table.axis);
    }
}

#[test]
fn allocation_with_orientation_rows_beats_equal_errors() {
    let (chain, q) = panda();
    let c = Constraints::from_tool_jacobian(&jacobian::tool(&chain, &q), &six_rows()).unwrap();
    let opt = allocation::optimal(&c).unwrap();
    let eq = allocation::equal_errors(&c).unwrap();
    assert!(opt.log_volume > eq.log_volume);
    assert!(opt.slacks.iter().all(|s| *s >= -1e-12));
    assert_eq!(c.rows().len(), 6);
}

#[test]
fn cli_allowed_rot_limits_the_tool_rotation() {
    let ur5 = repo("robots/ur5.urdf");
    let out = run_ok(chainacc().arg("tolerance").arg(&ur5).args([
        "--tip",
        "tool0",
        "--joints",
        "0,-90,90,0,90,0",
        "--deg",
        "--allowed",
        "0.5mm,0.5mm,0.5mm",
        "--allowed-rot",
        "0.05,0.05,0.05",
        "--certify",
    ]));
    assert!(out.contains("|drx| = 0.050000 deg"), "{out}");
    for row in ["rx", "ry", "rz"] {
        assert!(
            out.lines().any(|l| l.trim_start().starts_with(row)),
            "{row}: {out}"
        );
    }
    assert!(out.contains("Angular Jacobian condition number"), "{out}");
    let json: Value = run_json(chainacc().arg("tolerance").arg(&ur5).args([
        "--tip",
        "tool0",
        "--joints",
        "0,-90,90,0,90,0",
        "--deg",
        "--allowed-rot",
        "0.05,0.05,0.05",
        "--json",
    ]));
    let axes: Vec<&str> = json["solutions"][0]["per_axis"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| a["axis"].as_str().unwrap())
        .collect();
    assert_eq!(axes, ["rx", "ry", "rz"]);
    assert_eq!(json["solutions"][0]["per_axis"][0]["unit"], "rad");
}

#[test]
fn config_with_orientation_rows_analyses_end_to_end() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = repo("robots/ur5.urdf");
    let yaml = format!(
        "robot: {{ urdf: {}, tip: tool0 }}\n\
         allowed: {{ x: 0.5 mm, z: 0.5 mm, rz: 0.05 deg, rx: 0.1 deg }}\n\
         methods: [equal-errors, equal-effects]\n\
         certify: true\n\
         allocation: {{}}\n\
         monte_carlo: {{ samples: 2000, distribution: corners }}\n\
         points: [{{ name: P, position: [0.3, 0.2, 0.4], seed: [0.3, -1.2, 1.5, -1.9, -1.5, 0.0] }}]\n\
         trajectories: [{{ name: L, line: {{ from: [0.3, 0.2, 0.4], to: [0.3, 0.25, 0.4] }}, samples: 5, seed: [0.3, -1.2, 1.5, -1.9, -1.5, 0.0] }}]\n",
        urdf.display()
    );
    let cfg = dir.path().join("ur5.yaml");
    std::fs::write(&cfg, yaml).unwrap();
    let out = run_ok(
        chainacc()
            .args(["analyze", "--verbose"])
            .arg(&cfg)
            .arg("--out")
            .arg(dir.path().join("out")),
    );
    assert!(
        out.contains("allowed |dx| = 0.000500 m, |dz| = 0.000500 m, |drx| = 0.100000 deg, |drz| = 0.050000 deg"),
        "{out}"
    );
    assert!(out.contains("Corner check of rz"), "{out}");
    let summary: Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("out/summary.json")).unwrap(),
    )
    .unwrap();
    let a = &summary["analysis"];
    assert_eq!(a["allowed_rows"], serde_json::json!(["x", "z", "rx", "rz"]));
    let r = &a["points"][0]["results"][0];
    assert_eq!(
        r["certified"]["rows"],
        serde_json::json!(["x", "z", "rx", "rz"])
    );
    assert_eq!(r["combined_corners"].as_array().unwrap().len(), 4);
    let y = &a["points"][0]["yields"][0]["report"];
    assert_eq!(y["within"].as_array().unwrap().len(), 4);
    let csv = std::fs::read_to_string(dir.path().join("out/L.csv")).unwrap();
    assert!(
        csv.lines().next().unwrap().contains("tol_equal-errors_rz_"),
        "{csv}"
    );
    let corners = std::fs::read_to_string(dir.path().join("out/P_corners.csv")).unwrap();
    assert!(
        corners
            .lines()
            .next()
            .unwrap()
            .ends_with("value_unit,excess_unit")
    );
    assert!(
        corners
            .lines()
            .any(|l| l.contains(",rz,") && l.ends_with(",deg,rad"))
    );
}
