//! One sharing rule and one rank (issue 20, items 1 and 2): the same configuration through
//! `chainacc analyze`, `chainacc tolerance --joints`, `chainacc map --grid` (one cell) and the
//! library (`tolerance::joint_tolerances`, the fused per-point rule, the allocation-free
//! conditioning) gives the same allowed joint errors and the same near-singular verdict, for
//! equal errors and equal effects, at the paper's P0 and near the stretched arm of the R-R-R
//! (condition number about 5e4). The allowed errors are also checked against eq. 16 computed
//! here by hand from the Jacobian, so that the paths agree on the right answer, not only with each
//! other. The Python package is compared with the command line in `python/tests/test_share.py`.
//!
//! A chain whose tool point lies on its only joint's axis has a tool-point Jacobian of rounding
//! noise (about 1e-17 m/rad): every path leaves the joint unconstrained and calls the Jacobian
//! rank 0 (the fused per-point rule used to allow it 1e13 m).

use chainacc::kinematics::conditioning;
use chainacc::kinematics::fused::FrameJacobian;
use chainacc::tolerance::{self, Allowed, JointTolerance, Method};
use chainacc::{Chain, fk, jacobian};
use serde_json::Value;
use std::path::Path;

use crate::common;
use common::cli::{chainacc, list, run_json, run_ok};
use common::fixtures::{path, rrr_chain};

/// The paper's allowed errors of the tool point (m), as `--allowed` takes them.
const ALLOWED: [f64; 3] = [0.0075, 0.0075, 0.0125];

/// Relative agreement of two paths: the fused Jacobian equals the general one to about 1e-15, and
/// eq. 16 is a ratio of sums of its entries, so 1e-12 leaves three orders of margin.
const SAME: f64 = 1e-12;

fn allowed() -> Allowed {
    Allowed::new(ALLOWED[0], ALLOWED[1], ALLOWED[2]).unwrap()
}

fn allowed_arg() -> String {
    list(&ALLOWED)
}

/// What one path says at one configuration: the combined allowed joint errors (`None`
/// unconstrained) and whether the configuration is near singular.
#[derive(Debug)]
struct Verdict {
    what: &'static str,
    combined: Vec<Option<f64>>,
    near_singular: bool,
}

fn joint_values(v: &Value) -> Vec<Option<f64>> {
    v.as_array()
        .unwrap_or_else(|| panic!("not an array: {v}"))
        .iter()
        .map(Value::as_f64)
        .collect()
}

/// Eq. 16 and the equal-effects rule by hand, from the tool-point Jacobian: per row
/// `da / sum_j |J_aj|` (equal errors) or `da / (n |J_aj|)` (equal effects), the smallest over the
/// rows.
fn by_hand(chain: &Chain, q: &[f64], method: Method) -> Vec<Option<f64>> {
    let jp = jacobian::point(chain, q);
    let n = chain.dof();
    (0..n)
        .map(|j| {
            (0..3)
                .filter_map(|a| {
                    let row = jp.row(a).abs();
                    match method {
                        Method::EqualErrors => Some(ALLOWED[a] / row.sum()),
                        Method::EqualEffects => {
                            (row[j] > 1e-9).then(|| ALLOWED[a] / (n as f64 * row[j]))
                        }
                    }
                })
                .reduce(f64::min)
        })
        .collect()
}

/// `chainacc analyze` of a one-point config at `position` from `seed`: the branch it analysed and
/// each method's verdict.
fn analyze(dir: &Path, position: [f64; 3], seed: &[f64]) -> (Vec<f64>, Vec<(Method, Verdict)>) {
    let cfg = dir.join("point.yaml");
    std::fs::write(
        &cfg,
        format!(
            "robot:\n  urdf: {}\nallowed: {{ x: {} m, y: {} m, z: {} m }}\n\
             methods: [equal-errors, equal-effects]\npoints:\n  - name: P\n    \
             position: [{}]\n    seed: [{}]\n",
            path("robots/rrr.urdf"),
            ALLOWED[0],
            ALLOWED[1],
            ALLOWED[2],
            list(&position),
            list(seed)
        ),
    )
    .unwrap();
    // Its files (the corner tables) go into the temporary folder, not the working tree.
    let j = run_json(
        chainacc()
            .arg("analyze")
            .arg(&cfg)
            .arg("--json")
            .arg("--out")
            .arg(dir.join("out")),
    );
    let p = &j["analysis"]["points"][0];
    let chosen = p["chosen"].as_u64().expect("a branch was analysed") as usize;
    let q: Vec<f64> = p["branches"][chosen]["q"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let verdicts = p["results"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| {
            let t = &r["tolerances"];
            let method = match t["method"].as_str().unwrap() {
                "equal-errors" => Method::EqualErrors,
                "equal-effects" => Method::EqualEffects,
                m => panic!("unknown method {m}"),
            };
            let v = Verdict {
                what: "analyze",
                combined: joint_values(&t["combined"]),
                near_singular: t["conditioning"]["near_singular"].as_bool().unwrap(),
            };
            (method, v)
        })
        .collect();
    (q, verdicts)
}

fn tolerance_cli(q: &[f64], method: Method) -> Verdict {
    let j = run_json(chainacc().args([
        "tolerance",
        &path("robots/rrr.urdf"),
        "--joints",
        &list(q),
        "--allowed",
        &allowed_arg(),
        "--method",
        method.name(),
        "--json",
    ]));
    let s = &j["solutions"][0];
    Verdict {
        what: "tolerance",
        combined: joint_values(&s["all_axes"]),
        near_singular: s["conditioning"]["near_singular"].as_bool().unwrap(),
    }
}

/// One cell of `chainacc map --grid joint1=q1,joint2=q2,joint3=q3`, from its CSV.
fn map_cli(dir: &Path, q: &[f64], method: Method) -> Verdict {
    let out = dir.join(format!("map-{}", method.name()));
    let grid: Vec<String> = q
        .iter()
        .enumerate()
        .map(|(j, v)| format!("joint{}={v}", j + 1))
        .collect();
    run_ok(
        chainacc()
            .args(["map", &path("robots/rrr.urdf"), "--grid", &grid.join(",")])
            .args(["--allowed", &allowed_arg(), "--method", method.name(), "-q"])
            .arg("--out")
            .arg(&out),
    );
    let text = std::fs::read_to_string(out.join("map.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let cells: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(cells.len(), 1, "one cell:\n{text}");
    let cell = &cells[0];
    let col = |name: &str| header.iter().position(|h| *h == name).expect(name);
    for (j, v) in q.iter().enumerate() {
        let got: f64 = cell[col(&format!("joint{} [rad]", j + 1))].parse().unwrap();
        assert_eq!(got, *v, "the map's cell is the configuration asked for");
    }
    Verdict {
        what: "map",
        combined: (0..q.len())
            .map(|j| {
                let s = cell[col(&format!("joint{} allowed [rad]", j + 1))];
                (!s.is_empty()).then(|| s.parse().unwrap())
            })
            .collect(),
        near_singular: cell[col("singular")] == "1",
    }
}

/// The library's general path and its fused per-point path (equal errors) at `q`.
fn library(chain: &Chain, q: &[f64], method: Method) -> Vec<Verdict> {
    let jt = jacobian::tool(chain, q);
    let t = tolerance::joint_tolerances(chain, &jt, &allowed(), method, None).unwrap();
    let mut out = vec![Verdict {
        what: "joint_tolerances",
        combined: t.combined.iter().map(|c| c.value()).collect(),
        near_singular: t.conditioning.near_singular,
    }];
    let mut fj = FrameJacobian::default();
    fj.update(chain.kernel().unwrap(), q);
    let fast = tolerance::point::point_conditioning(&fj);
    assert_eq!(fast.rank, t.conditioning.rank, "one rank");
    if method == Method::EqualErrors {
        let p = tolerance::point::equal_errors(&fj, ALLOWED, None);
        out.push(Verdict {
            what: "point::equal_errors",
            combined: p.combined[..chain.dof()]
                .iter()
                .map(|c| c.value())
                .collect(),
            near_singular: fast.near_singular,
        });
    }
    out
}

fn assert_same(reference: &[Option<f64>], v: &Verdict, near_singular: bool, case: &str) {
    assert_eq!(
        v.near_singular, near_singular,
        "{case}, {}: near singular",
        v.what
    );
    assert_eq!(v.combined.len(), reference.len(), "{case}, {}", v.what);
    for (j, (a, b)) in v.combined.iter().zip(reference).enumerate() {
        match (a, b) {
            (Some(a), Some(b)) => approx::assert_relative_eq!(*a, *b, max_relative = SAME),
            (None, None) => {}
            _ => panic!("{case}, {}: joint {j} is {a:?}, by hand {b:?}", v.what),
        }
    }
}

/// Every path at the configuration that `analyze` reaches from `seed` towards `position`; returns
/// the near-singular verdict and the condition number there.
fn every_path_agrees(case: &str, position: [f64; 3], seed: &[f64]) -> (bool, f64) {
    let chain = rrr_chain();
    let d = tempfile::tempdir().unwrap();
    let (q, from_analyze) = analyze(d.path(), position, seed);
    let reached = fk::tool_point(&chain, &q);
    assert!(
        (reached - nalgebra::Vector3::from(position)).norm() < 1e-9,
        "{case}: IK"
    );
    let k = conditioning::conditioning(&jacobian::point(&chain, &q)).unwrap();
    let kappa = k
        .condition_number
        .expect("rank 3 near, not at, the singularity");
    assert_eq!(from_analyze.len(), 2, "{case}: both methods");
    for (method, a) in &from_analyze {
        let hand = by_hand(&chain, &q, *method);
        let case = format!("{case}, {}", method.name());
        assert_same(&hand, a, k.near_singular, &case);
        assert_same(&hand, &tolerance_cli(&q, *method), k.near_singular, &case);
        assert_same(
            &hand,
            &map_cli(d.path(), &q, *method),
            k.near_singular,
            &case,
        );
        for v in library(&chain, &q, *method) {
            assert_same(&hand, &v, k.near_singular, &case);
        }
    }
    (k.near_singular, kappa)
}

#[test]
fn analyze_tolerance_map_and_library_agree_at_the_papers_p0() {
    let seed = [15f64, 37.0, -79.0].map(f64::to_radians);
    let (near, kappa) = every_path_agrees("P0", [-0.25, 1.5, 1.5], &seed);
    assert!(
        !near && kappa < 10.0,
        "P0 is well conditioned (kappa {kappa})"
    );
}

#[test]
fn analyze_tolerance_map_and_library_agree_near_the_stretched_arm() {
    let chain = rrr_chain();
    // The stretched arm: q3 = -atan2(p3, p2) with P = (0.15, 0.6, 0.4) m in frame 3
    // (tests/it/singular.rs); 1e-4 rad away from it the condition number is about 5e4.
    let q = [0.3, 0.5, -(0.4f64).atan2(0.6) + 1e-4];
    let p = fk::tool_point(&chain, &q);
    let (near, kappa) = every_path_agrees("near singular", [p.x, p.y, p.z], &q);
    assert!(near && kappa > 1e4, "near singular (kappa {kappa})");
}

/// A one-joint chain whose tool point lies on the joint's (oblique) axis: the tool-point Jacobian
/// is `k x p`, rounding noise. Every path leaves the joint unconstrained and calls it rank 0.
#[test]
fn a_jacobian_of_rounding_noise_constrains_nothing_on_any_path() {
    let d = tempfile::tempdir().unwrap();
    let urdf = d.path().join("on_axis.urdf");
    let axis = [1.0f64, 2.0, 3.0].map(|v| v / 14f64.sqrt());
    let tip = axis.map(|v| 0.7 * v);
    std::fs::write(
        &urdf,
        format!(
            r#"<robot name="on_axis">
  <link name="base"/><link name="arm"/><link name="tip"/>
  <joint name="joint1" type="revolute">
    <parent link="base"/><child link="arm"/><axis xyz="{}"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/>
  </joint>
  <joint name="tool" type="fixed">
    <parent link="arm"/><child link="tip"/><origin xyz="{}"/>
  </joint>
</robot>"#,
            list(&axis).replace(',', " "),
            list(&tip).replace(',', " ")
        ),
    )
    .unwrap();
    let chain = chainacc::urdf::load_chain(&urdf, &Default::default()).unwrap();
    let q = [0.7];
    let jp = jacobian::point(&chain, &q);
    assert!(jp.amax() < 1e-15, "rounding noise, got {jp}");
    let k = conditioning::conditioning(&jp).unwrap();
    assert_eq!((k.rank, k.near_singular), (0, true));
    for method in [Method::EqualErrors, Method::EqualEffects] {
        let none = [None];
        for v in library(&chain, &q, method) {
            assert_same(&none, &v, true, method.name());
        }
        let j = run_json(chainacc().args([
            "tolerance",
            urdf.to_str().unwrap(),
            "--joints",
            "0.7",
            "--allowed",
            &allowed_arg(),
            "--method",
            method.name(),
            "--json",
        ]));
        assert_eq!(
            j["solutions"][0]["all_axes"][0],
            Value::Null,
            "{}",
            method.name()
        );
        assert_eq!(j["solutions"][0]["conditioning"]["rank"], 0);
    }
    let mut fj = FrameJacobian::default();
    fj.update(chain.kernel().unwrap(), &q);
    let p = tolerance::point::equal_errors(&fj, ALLOWED, None);
    assert_eq!(p.axes[0][0], JointTolerance::Unconstrained);
    assert_eq!(tolerance::point::point_conditioning(&fj).rank, 0);
}
