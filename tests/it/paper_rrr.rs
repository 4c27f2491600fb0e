//! The Ursu-Fischer R-R-R example, pinned to the independently recomputed reference sheet
//! (`../shared/reference/rrr-paper-example.md`) and to the paper's own closed forms (eq. 14 and
//! its printed partial derivatives).

use chainacc::tolerance::{JointTolerance, Method, Row, joint_tolerances};
use chainacc::{fk, ik, jacobian, tolerance::verify, urdf};
use nalgebra::Vector3;

use crate::common;
use common::fixtures::{L1, L2, P, deg, p0, paper_allowed, paper_branch, rrr_chain, rrr_urdf};

/// The paper's eq. 14, written out.
fn eq14(phi: &[f64]) -> Vector3<f64> {
    let (s1, c1) = phi[0].sin_cos();
    let (s2, c2) = phi[1].sin_cos();
    let (s3, c3) = phi[2].sin_cos();
    let [p1, p2, p3] = P;
    let a = p2 * c3 - p3 * s3 + L2;
    let b = p2 * s3 + p3 * c3;
    let r = a * c2 - b * s2;
    Vector3::new(p1 * c1 - r * s1, p1 * s1 + r * c1, a * s2 + b * c2 + L1)
}

/// The paper's printed partial derivatives (section 4), rows x, y, z.
fn paper_derivatives(phi: &[f64]) -> [[f64; 3]; 3] {
    let (s1, c1) = phi[0].sin_cos();
    let (s2, c2) = phi[1].sin_cos();
    let (s3, c3) = phi[2].sin_cos();
    let [p1, p2, p3] = P;
    let a = p2 * c3 - p3 * s3 + L2;
    let b = p2 * s3 + p3 * c3;
    [
        [
            -p1 * s1 - (a * c2 - b * s2) * c1,
            (a * s2 + b * c2) * s1,
            // The paper prints `(p2 s3 + p3 c3 - L2) c2`: L2 does not depend on phi3, so its term
            // is a misprint (eq. 14 differentiated gives no L2 here, and the y row has none).
            ((p2 * s3 + p3 * c3) * c2 + (p2 * c3 - p3 * s3) * s2) * s1,
        ],
        [
            p1 * c1 - (a * c2 - b * s2) * s1,
            (-a * s2 - b * c2) * c1,
            ((-p2 * s3 - p3 * c3) * c2 - (p2 * c3 - p3 * s3) * s2) * c1,
        ],
        [
            0.0,
            a * c2 - b * s2,
            (-p2 * s3 - p3 * c3) * s2 + (p2 * c3 - p3 * s3) * c2,
        ],
    ]
}

#[test]
fn poe_forward_kinematics_equals_eq_14() {
    let chain = rrr_chain();
    for phi in [
        [0.0, 0.0, 0.0],
        [0.3, -1.2, 2.0],
        [-2.9, 0.7, -0.4],
        [1.0, 2.0, 3.0],
    ] {
        let p = fk::tool_point(&chain, &phi);
        assert!(
            (p - eq14(&phi)).norm() < 1e-14,
            "{phi:?}: {p} vs {}",
            eq14(&phi)
        );
    }
}

#[test]
fn tool_point_jacobian_equals_the_papers_derivatives() {
    let chain = rrr_chain();
    for phi in [[0.26, 0.64, -1.37], [0.3, -1.2, 2.0], [-2.9, 0.7, -0.4]] {
        let jp = jacobian::point(&chain, &phi);
        let d = paper_derivatives(&phi);
        for a in 0..3 {
            for j in 0..3 {
                assert!(
                    (jp[(a, j)] - d[a][j]).abs() < 1e-12,
                    "d{}/dphi{} at {phi:?}: {} vs paper {}",
                    ["x", "y", "z"][a],
                    j + 1,
                    jp[(a, j)],
                    d[a][j]
                );
            }
        }
    }
}

#[test]
fn four_ik_branches_at_p0() {
    let chain = rrr_chain();
    let sols = ik::solve_all(&chain, &p0(), &Default::default()).unwrap();
    let expected = [
        [15.123148, -0.371597, 11.298914],
        [15.123148, 36.939668, -78.679049],
        [-176.198504, 143.060332, 11.298914],
        [-176.198504, -179.628403, -78.679049],
    ];
    assert_eq!(sols.len(), 4, "{sols:?}");
    for e in expected {
        let found = sols
            .iter()
            .any(|s| deg(&s.q).iter().zip(e).all(|(a, b)| (a - b).abs() < 1e-6));
        assert!(
            found,
            "branch {e:?} missing from {:?}",
            sols.iter().map(|s| deg(&s.q)).collect::<Vec<_>>()
        );
    }
    for s in &sols {
        assert!(s.within_limits);
        assert!(s.residual < 1e-12);
        assert!((eq14(&s.q) - Vector3::new(-0.25, 1.5, 1.5)).norm() < 1e-12);
    }
    // The paper's radian line misprints 15.123 deg as 0.02674333; the right value is 0.26394873
    // rad. Its other two radian values are its degrees rounded to 3 decimals (36.940, -78.679),
    // then converted.
    let q = paper_branch(&chain);
    assert!((q[0] - 0.26394873).abs() < 1e-8);
    let rounded = |v: f64| (v.to_degrees() * 1e3).round() / 1e3;
    assert!((rounded(q[1]).to_radians() - 0.64472462).abs() < 1e-8);
    assert!((rounded(q[2]).to_radians() + 1.37320760).abs() < 1e-8);
}

#[test]
fn equal_error_tolerances_at_p0() {
    let chain = rrr_chain();
    let q = paper_branch(&chain);
    let jt = jacobian::tool(&chain, &q);
    let t = joint_tolerances(&chain, &jt, &paper_allowed(), Method::EqualErrors, None).unwrap();
    let sums = [1.6567908, 0.8301604, 2.2272804];
    let tols = [0.2593679, 0.5176329, 0.3215568];
    for a in 0..3 {
        assert!(
            (t.axes[a].sum - sums[a]).abs() < 1e-7,
            "sum {a}: {}",
            t.axes[a].sum
        );
        for j in 0..3 {
            let v = t.axes[a].joints[j].value().unwrap().to_degrees();
            assert!((v - tols[a]).abs() < 1e-6, "axis {a} joint {j}: {v}");
        }
    }
    // All axes at once: the smallest, x's.
    for j in 0..3 {
        assert!((t.combined[j].value().unwrap().to_degrees() - 0.2593679).abs() < 1e-6);
    }
}

#[test]
fn equal_effects_leaves_joint_1_unconstrained_in_z() {
    let chain = rrr_chain();
    let q = paper_branch(&chain);
    let jt = jacobian::tool(&chain, &q);
    let t = joint_tolerances(&chain, &jt, &paper_allowed(), Method::EqualEffects, None).unwrap();
    assert_eq!(t.axes[2].joints[0], JointTolerance::Unconstrained);
    // Every joint's first-order effect is |da| / n.
    for a in 0..3 {
        for j in 0..3 {
            if let Some(v) = t.axes[a].joints[j].value() {
                let effect = jt[(a, j)].abs() * v;
                assert!((effect - t.axes[a].allowed / 3.0).abs() < 1e-15);
            }
        }
    }
}

/// The reference sheet's corner values, in the paper's row order.
const CORNERS: [[f64; 8]; 3] = [
    [
        -0.243661, -0.243903, -0.242507, -0.242734, -0.257257, -0.257507, -0.256064, -0.256299,
    ],
    [
        1.505541, 1.507420, 1.496912, 1.498565, 1.501008, 1.502877, 1.492420, 1.494065,
    ],
    [
        1.487497, 1.495505, 1.504476, 1.512497, 1.487497, 1.495505, 1.504476, 1.512497,
    ],
];

#[test]
fn corner_tables_match_the_reference_sheet() {
    let chain = rrr_chain();
    let q = paper_branch(&chain);
    let jt = jacobian::tool(&chain, &q);
    let t = joint_tolerances(&chain, &jt, &paper_allowed(), Method::EqualErrors, None).unwrap();
    // Which rows are outside: x (+,-,+) = row 5, y (+,+,-) = row 6, z (.,-,-) = rows 0 and 4.
    let outside: [&[usize]; 3] = [&[5], &[6], &[0, 4]];
    for a in 0..3 {
        let dq: Vec<f64> = t.axes[a]
            .joints
            .iter()
            .map(|v| v.value().unwrap())
            .collect();
        let table =
            verify::corner_table(&chain, &q, &dq, t.axes[a].axis, t.axes[a].allowed).unwrap();
        assert_eq!(table.corners.len(), 8);
        for (k, c) in table.corners.iter().enumerate() {
            assert!(
                (c.value - CORNERS[a][k]).abs() < 1e-6,
                "axis {a} row {k}: {}",
                c.value
            );
            assert_eq!(
                c.inside,
                !outside[a].contains(&k),
                "axis {a} row {k}: {c:?}"
            );
            // Cross-check the corner against the paper's closed form.
            let qc: Vec<f64> = (0..3)
                .map(|j| q[j] + f64::from(c.signs[j]) * dq[j])
                .collect();
            assert!((eq14(&qc)[a] - c.value).abs() < 1e-14);
        }
        assert_eq!(table.outside, outside[a].len());
    }
    // x fails by 7e-6 m at (+,-,+).
    let dq = vec![t.axes[0].joints[0].value().unwrap(); 3];
    let x = verify::corner_table(&chain, &q, &dq, Row::X, 0.0075).unwrap();
    assert_eq!(x.corners[5].signs, vec![1, -1, 1]);
    assert!(
        (x.corners[5].excess - 7e-6).abs() < 1e-6,
        "{}",
        x.corners[5].excess
    );
    assert_eq!(x.worst, 5);
}

#[test]
fn the_papers_rounded_tolerances() {
    // With 0.259, 0.518, 0.322 deg: x stays inside, y fails at (+,+,-) = 1.492415, z at four
    // corners (1.487480 twice, 1.512514 twice).
    let chain = rrr_chain();
    let q = paper_branch(&chain);
    let check = |axis: usize, tol_deg: f64, allowed: f64| {
        verify::corner_table(
            &chain,
            &q,
            &[tol_deg.to_radians(); 3],
            Row::POSITION[axis],
            allowed,
        )
        .unwrap()
    };
    assert_eq!(check(0, 0.259, 0.0075).outside, 0);
    let y = check(1, 0.518, 0.0075);
    assert_eq!(y.outside, 1);
    assert!((y.corners[6].value - 1.492415).abs() < 1e-6);
    let z = check(2, 0.322, 0.0125);
    assert_eq!(z.outside, 4);
    let mut bad: Vec<f64> = z
        .corners
        .iter()
        .filter(|c| !c.inside)
        .map(|c| c.value)
        .collect();
    bad.sort_by(f64::total_cmp);
    for (v, e) in bad.iter().zip([1.487480, 1.487480, 1.512514, 1.512514]) {
        assert!((v - e).abs() < 1e-6, "{v} vs {e}");
    }
}

#[test]
fn tool_given_in_the_config_equals_the_fixed_tool_link() {
    let spec = urdf::ChainSpec {
        base: Some("base_link".into()),
        tip: Some("link3".into()),
        tool: Some(chainacc::screw::pose_from_xyz_rpy(P, [0.0; 3])),
    };
    let a = urdf::load_chain(rrr_urdf(), &spec).unwrap();
    let b = rrr_chain();
    assert_eq!(b.tip_link(), "tool_point");
    for q in [[0.1, 0.2, 0.3], [-1.0, 2.0, -3.0]] {
        assert!((fk::tool_point(&a, &q) - fk::tool_point(&b, &q)).norm() < 1e-15);
    }
}
