//! Timed motion (issue 11, items 1 and 2): the tool Jacobian's time derivative against Pinocchio,
//! and along timed paths the joint rates and accelerations against finite differences of the
//! joint values, and the tool's velocity and acceleration against finite differences of the
//! forward kinematics, on the R-R-R, the UR5 and the Panda.
//!
//! Finite differences use the five-point stencils (error `O(h^4)`) with `h` a thousandth of the
//! duration; the joint values at the stencil points are inverse kinematics polished to the last
//! bit (three joints) or the minimum-norm path (redundant chains). Agreement is measured relative
//! to the largest value of the quantity at the points checked.

use chainacc::kinematics::ik::{self, IkOptions, Target};
use chainacc::kinematics::motion::{self, PathDerivatives, ToolMotion, tool_motion};
use chainacc::kinematics::schedule;
use chainacc::kinematics::timing::{Profile, Shape, TimeLaw, Timing, TimingRule, TimingSpec};
use chainacc::kinematics::trajectory::{PathGeometry, PathPoint, PathSpec};
use chainacc::{Chain, fk, jacobian};
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

use crate::common;
use common::compare::max_abs_diff;
use common::fixtures::{rad, rrr_chain};
use common::json::{matrix_of, vec_of};
use common::reference::{JAC_TOL, check_joint_names, load, read_json};

/// How far finite differences may be from the analytic rates, relative to their largest value.
const FD_RELATIVE: f64 = 1e-7;

/// The five-point first derivative.
fn d1(f: &[f64; 5], h: f64) -> f64 {
    (f[0] - 8.0 * f[1] + 8.0 * f[3] - f[4]) / (12.0 * h)
}

/// The five-point second derivative.
fn d2(f: &[f64; 5], h: f64) -> f64 {
    (-f[0] + 16.0 * f[1] - 30.0 * f[2] + 16.0 * f[3] - f[4]) / (12.0 * h * h)
}

/// Entry `i` of five vectors.
fn at<const N: usize>(v: &[Vec<f64>], i: usize) -> [f64; 5] {
    std::array::from_fn(|k| v[k][i])
}

/// The angular vector of the antisymmetric part of `a`: `w` for `a = [w x]`.
fn vee(a: &Matrix3<f64>) -> [f64; 3] {
    [
        0.5 * (a[(2, 1)] - a[(1, 2)]),
        0.5 * (a[(0, 2)] - a[(2, 0)]),
        0.5 * (a[(1, 0)] - a[(0, 1)]),
    ]
}

/// The largest entry by magnitude.
fn amax(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

/// The largest difference and the largest analytic value seen, per quantity.
#[derive(Default, Debug)]
struct Agreement {
    diff: [f64; 6],
    scale: [f64; 6],
}

const NAMES: [&str; 6] = [
    "qd",
    "qdd",
    "tool velocity",
    "tool acceleration",
    "angular velocity",
    "angular acceleration",
];

impl Agreement {
    fn add(&mut self, i: usize, ours: &[f64], fd: &[f64]) {
        let d = ours.iter().zip(fd).map(|(a, b)| (a - b).abs());
        self.diff[i] = d.fold(self.diff[i], f64::max);
        self.scale[i] = self.scale[i].max(amax(ours));
    }

    #[track_caller]
    fn check(&self, what: &str) -> f64 {
        let mut worst = 0.0f64;
        for (i, name) in NAMES.iter().enumerate() {
            let rel = self.diff[i] / self.scale[i];
            eprintln!("{what}: {name} agrees to {rel:.1e} relative");
            assert!(
                rel <= FD_RELATIVE,
                "{what}: {name} differs from finite differences by {:.3e} (largest value {:.3e})",
                self.diff[i],
                self.scale[i]
            );
            worst = worst.max(rel);
        }
        worst
    }
}

/// A timed path of a chain, and its configuration at any time.
struct Timed {
    chain: Chain,
    path: PathSpec,
    geometry: PathGeometry,
    timing: Timing,
    /// The configuration at the start of the path.
    start: Vec<f64>,
}

impl Timed {
    fn new(chain: Chain, path: PathSpec, spec: &TimingSpec, start: Vec<f64>) -> Self {
        let geometry = PathGeometry::new(&path).unwrap();
        let timing = schedule::timing(&chain, &path, spec, &start, &IkOptions::default()).unwrap();
        Self {
            chain,
            path,
            geometry,
            timing,
            start,
        }
    }

    /// The configurations at increasing times.
    fn configurations(&self, times: &[f64]) -> Vec<Vec<f64>> {
        let stations: Vec<f64> = times.iter().map(|&t| self.timing.at_time(t).s).collect();
        match &self.path {
            PathSpec::Joint(_) => stations
                .iter()
                .map(|&s| match self.geometry.point_at(s) {
                    PathPoint::Joints(q) => q,
                    PathPoint::Position(_) => unreachable!(),
                })
                .collect(),
            PathSpec::Cartesian(_) if motion::uses_minimum_norm(&self.chain) => {
                let mut all = vec![0.0];
                all.extend(&stations);
                let opts = IkOptions::default();
                let sols = motion::minimum_norm_path(
                    &self.chain,
                    &self.geometry,
                    &all,
                    &self.start,
                    &opts,
                )
                .unwrap();
                sols[1..].iter().map(|s| s.q.clone()).collect()
            }
            PathSpec::Cartesian(_) => {
                let mut q = self.start.clone();
                stations
                    .iter()
                    .map(|&s| {
                        let PathPoint::Position(p) = self.geometry.point_at(s) else {
                            unreachable!()
                        };
                        q = ik::solve(&self.chain, &Target::Position(p), &q, &IkOptions::default())
                            .unwrap()
                            .q;
                        polish(&self.chain, &mut q, &p);
                        q.clone()
                    })
                    .collect()
            }
        }
    }

    /// The analytic joint rates and tool motion at `q`, time `t`.
    fn rates(&self, q: &[f64], t: f64) -> (Vec<f64>, Vec<f64>, ToolMotion) {
        let state = self.timing.at_time(t);
        let dir = self.geometry.direction(state.leg);
        let der = match self.path {
            PathSpec::Joint(_) => PathDerivatives::joint(&dir),
            PathSpec::Cartesian(_) => {
                PathDerivatives::cartesian(&self.chain, q, &Vector3::new(dir[0], dir[1], dir[2]))
            }
        };
        let (qd, qdd) = der.rates(state.sd, state.sdd);
        let m = tool_motion(&self.chain, q, &qd, &qdd);
        (qd, qdd, m)
    }

    /// The corners of the profiles (where a trapezoid's acceleration jumps, and where legs meet).
    fn kinks(&self) -> Vec<f64> {
        let mut out = Vec::new();
        for l in self.timing.legs() {
            let (t0, d) = (l.start_time, l.law.duration());
            out.extend([t0, t0 + d]);
            let b = l.law.shape().blend;
            if b > 0.0 {
                out.extend([t0 + b * d, t0 + (1.0 - b) * d]);
            }
        }
        out
    }

    /// Compares the analytic rates with finite differences at fractions `taus` of the duration
    /// (skipping those near a kink); returns the agreement.
    fn agreement(&self, taus: &[f64]) -> Agreement {
        let duration = self.timing.duration();
        let h = 1e-3 * duration;
        let kinks = self.kinks();
        let centres: Vec<f64> = taus
            .iter()
            .map(|f| f * duration)
            .filter(|t| kinks.iter().all(|k| (t - k).abs() > 3.0 * h))
            .collect();
        assert!(centres.len() >= 3, "too few points to check");
        let times: Vec<f64> = centres
            .iter()
            .flat_map(|&t| [-2.0, -1.0, 0.0, 1.0, 2.0].map(|k| t + k * h))
            .collect();
        let qs = self.configurations(&times);
        let mut agree = Agreement::default();
        for (c, &t) in centres.iter().enumerate() {
            let q5 = &qs[5 * c..5 * c + 5];
            let (qd, qdd, m) = self.rates(&q5[2], t);
            let n = self.chain.dof();
            let fd_qd: Vec<f64> = (0..n).map(|j| d1(&at::<5>(q5, j), h)).collect();
            let fd_qdd: Vec<f64> = (0..n).map(|j| d2(&at::<5>(q5, j), h)).collect();
            agree.add(0, &qd, &fd_qd);
            agree.add(1, &qdd, &fd_qdd);
            let poses: Vec<_> = q5.iter().map(|q| fk::tool_pose(&self.chain, q)).collect();
            let p: Vec<Vec<f64>> = poses
                .iter()
                .map(|x| x.translation.vector.as_slice().to_vec())
                .collect();
            let v: Vec<f64> = (0..3).map(|i| d1(&at::<5>(&p, i), h)).collect();
            let a: Vec<f64> = (0..3).map(|i| d2(&at::<5>(&p, i), h)).collect();
            agree.add(2, &m.velocity, &v);
            agree.add(3, &m.acceleration, &a);
            let r: Vec<Vec<f64>> = poses
                .iter()
                .map(|x| x.rotation.matrix().as_slice().to_vec())
                .collect();
            let rd = Matrix3::from_fn(|i, j| d1(&at::<5>(&r, i + 3 * j), h));
            let rdd = Matrix3::from_fn(|i, j| d2(&at::<5>(&r, i + 3 * j), h));
            let rt = poses[2].rotation.matrix().transpose();
            agree.add(4, &m.angular_velocity, &vee(&(rd * rt)));
            agree.add(5, &m.angular_acceleration, &vee(&(rdd * rt)));
        }
        agree
    }
}

/// Newton steps with the inverse (or pseudo-inverse) of the tool-point Jacobian until the residual
/// stops decreasing: inverse kinematics to the last bit, so that finite differences see no noise.
fn polish(chain: &Chain, q: &mut [f64], p: &Vector3<f64>) {
    let residual = |q: &[f64]| (p - fk::tool_point(chain, q)).norm();
    for _ in 0..10 {
        let pinv = motion::pseudo_inverse(&jacobian::point(chain, q));
        let dq = pinv * (p - fk::tool_point(chain, q));
        let next: Vec<f64> = q.iter().zip(dq.iter()).map(|(a, b)| a + b).collect();
        if residual(&next) >= residual(q) {
            break;
        }
        q.copy_from_slice(&next);
    }
}

/// Fractions of the duration at which the rates are checked.
const TAUS: [f64; 9] = [0.07, 0.15, 0.23, 0.37, 0.5, 0.61, 0.72, 0.84, 0.93];

fn spec(profile: Profile, rule: TimingRule) -> TimingSpec {
    TimingSpec { profile, rule }
}

fn line(from: [f64; 3], to: [f64; 3]) -> PathSpec {
    PathSpec::Cartesian(vec![Vector3::from(from), Vector3::from(to)])
}

/// The R-R-R on the paper's branch at the start of the bundled config's segments.
fn rrr_start(p: [f64; 3]) -> Vec<f64> {
    let chain = rrr_chain();
    let target = Target::Position(Vector3::from(p));
    ik::solve(
        &chain,
        &target,
        &rad(&[15.0, 37.0, -79.0]),
        &IkOptions::default(),
    )
    .unwrap()
    .q
}

#[test]
fn rrr_timed_segments_match_finite_differences() {
    let cases = [
        // AB, CD and DE of the bundled config, each with another timing.
        (
            "AB quintic 2 s",
            line([-0.5, 1.5, 1.5], [0.0, 1.5, 1.5]),
            spec(Profile::Quintic, TimingRule::Duration(2.0)),
        ),
        (
            "CD trapezoidal 0.25 m/s, 0.5 m/s^2",
            line([-0.25, 1.05, 1.5], [-0.25, 1.55, 1.5]),
            spec(
                Profile::Trapezoidal,
                TimingRule::ToolLimits {
                    speed: Some(0.25),
                    acceleration: Some(0.5),
                },
            ),
        ),
        (
            "DE cubic, joints at most 20 deg/s",
            line([-0.25, 1.55, 1.5], [-0.25, 1.55, 1.0]),
            spec(
                Profile::Cubic,
                TimingRule::JointLimits {
                    speed: Some(vec![20f64.to_radians(); 3]),
                    acceleration: None,
                },
            ),
        ),
        (
            "a polyline, quintic 3 s",
            PathSpec::Cartesian(vec![
                Vector3::new(-0.5, 1.5, 1.5),
                Vector3::new(-0.25, 1.3, 1.4),
                Vector3::new(-0.1, 1.4, 1.2),
            ]),
            spec(Profile::Quintic, TimingRule::Duration(3.0)),
        ),
    ];
    for (name, path, spec) in cases {
        let PathSpec::Cartesian(pts) = &path else {
            unreachable!()
        };
        let start = rrr_start(pts[0].into());
        let timed = Timed::new(rrr_chain(), path, &spec, start);
        timed.agreement(&TAUS).check(&format!("R-R-R {name}"));
    }
}

/// A Cartesian line from the tool point of a reference configuration, and that configuration.
fn reference_line(file: &str, offset: [f64; 3]) -> (Chain, PathSpec, Vec<f64>) {
    let reference = read_json(file);
    let chain = load(&reference);
    let q = vec_of(&reference["samples"][1], "q");
    let p = fk::tool_point(&chain, &q);
    let path = PathSpec::Cartesian(vec![p, p + Vector3::from(offset)]);
    (chain, path, q)
}

#[test]
fn redundant_arms_follow_the_minimum_norm_path() {
    // The UR5 and the Panda have 6 and 7 joints for the tool point's 3 coordinates: their joint
    // rates are the minimum-norm ones, and the configuration the integral of them.
    for (file, offset) in [
        ("ref_ur5.json", [0.08, -0.05, 0.06]),
        ("ref_panda.json", [0.1, 0.05, -0.08]),
    ] {
        let (chain, path, q) = reference_line(file, offset);
        assert!(motion::uses_minimum_norm(&chain));
        for spec in [
            spec(Profile::Quintic, TimingRule::Duration(1.5)),
            spec(
                Profile::Trapezoidal,
                TimingRule::JointLimits {
                    speed: Some(vec![0.5; chain.dof()]),
                    acceleration: Some(vec![2.0; chain.dof()]),
                },
            ),
        ] {
            let timed = Timed::new(chain.clone(), path.clone(), &spec, q.clone());
            let agree = timed.agreement(&TAUS);
            agree.check(&format!("{file} {:?}", spec.rule));
        }
        // Minimum norm: the joint rates are orthogonal to the null space of J_p.
        let timed = Timed::new(
            chain.clone(),
            path.clone(),
            &spec(Profile::Cubic, TimingRule::Duration(1.0)),
            q,
        );
        let qs = timed.configurations(&[0.4]);
        let (qd, _, m) = timed.rates(&qs[0], 0.4);
        let jp = jacobian::point(&chain, &qs[0]);
        let pinv = motion::pseudo_inverse(&jp);
        let jp = DMatrix::from_column_slice(3, chain.dof(), jp.as_slice());
        let null = DMatrix::identity(chain.dof(), chain.dof()) - &pinv * &jp;
        assert!(amax((null * DVector::from_vec(qd)).as_slice()) < 1e-13);
        assert!(m.speed() > 0.0);
    }
}

#[test]
fn joint_paths_are_interpolated_exactly() {
    let chain = rrr_chain();
    let path = PathSpec::Joint(vec![
        rad(&[10.0, 30.0, -70.0]),
        rad(&[25.0, 20.0, -85.0]),
        rad(&[20.0, 45.0, -60.0]),
    ]);
    for spec in [
        spec(Profile::Quintic, TimingRule::Duration(2.0)),
        spec(
            Profile::Trapezoidal,
            TimingRule::JointLimits {
                speed: Some(vec![0.3; 3]),
                acceleration: Some(vec![1.0; 3]),
            },
        ),
        spec(
            Profile::Cubic,
            TimingRule::ToolLimits {
                speed: Some(0.3),
                acceleration: Some(1.5),
            },
        ),
    ] {
        let timed = Timed::new(chain.clone(), path.clone(), &spec, Vec::new());
        timed
            .agreement(&TAUS)
            .check(&format!("R-R-R joint path {:?}", spec.rule));
    }
}

/// The largest value of `f` over a dense grid of the path's duration.
fn largest_over(timed: &Timed, f: impl Fn(&[f64], &[f64], &ToolMotion) -> f64) -> f64 {
    let n = 400;
    let times: Vec<f64> = (0..=n)
        .map(|k| timed.timing.duration() * k as f64 / n as f64)
        .collect();
    let qs = timed.configurations(&times);
    qs.iter()
        .zip(&times)
        .map(|(q, &t)| {
            let (qd, qdd, m) = timed.rates(q, t);
            f(&qd, &qdd, &m)
        })
        .fold(0.0, f64::max)
}

#[test]
fn limits_hold_and_are_reached() {
    let ab = line([-0.5, 1.5, 1.5], [0.0, 1.5, 1.5]);
    let start = rrr_start([-0.5, 1.5, 1.5]);
    // Tool limits on a tool-point path: the profile's own peaks.
    for profile in [Profile::Trapezoidal, Profile::Cubic, Profile::Quintic] {
        let s = spec(
            profile,
            TimingRule::ToolLimits {
                speed: Some(0.2),
                acceleration: Some(0.3),
            },
        );
        let timed = Timed::new(rrr_chain(), ab.clone(), &s, start.clone());
        let speed = largest_over(&timed, |_, _, m| m.speed());
        let acc = largest_over(&timed, |_, _, m| m.acceleration_norm());
        assert!(
            speed <= 0.2 * (1.0 + 1e-12) && acc <= 0.3 * (1.0 + 1e-9),
            "{profile:?}"
        );
        assert!(
            speed > 0.2 * 0.999 || acc > 0.3 * 0.99,
            "{profile:?}: no limit reached"
        );
    }
    // Joint limits on a tool-point path: fitted at the leg's stations, so they hold to the
    // resolution of those and one of them is reached.
    let (vmax, amax_) = (15f64.to_radians(), 30f64.to_radians());
    for profile in [Profile::Trapezoidal, Profile::Cubic, Profile::Quintic] {
        let s = spec(
            profile,
            TimingRule::JointLimits {
                speed: Some(vec![vmax; 3]),
                acceleration: Some(vec![amax_; 3]),
            },
        );
        let timed = Timed::new(rrr_chain(), ab.clone(), &s, start.clone());
        let speed = largest_over(&timed, |qd, _, _| amax(qd)) / vmax;
        let acc = largest_over(&timed, |_, qdd, _| amax(qdd)) / amax_;
        assert!(
            speed <= 1.0 + 1e-3 && acc <= 1.0 + 1e-3,
            "{profile:?}: {speed} {acc}"
        );
        assert!(
            speed.max(acc) > 0.99,
            "{profile:?}: no limit reached ({speed}, {acc})"
        );
    }
}

#[test]
fn tool_dot_matches_pinocchio_on_the_ur5() {
    let reference = read_json("jdot_ur5.json");
    let chain = load(&reference);
    check_joint_names(&chain, &reference, "jdot_ur5.json");
    let (mut worst_jdot, mut worst_acc) = (0.0f64, 0.0f64);
    for (k, s) in reference["samples"].as_array().unwrap().iter().enumerate() {
        let (q, v, a) = (vec_of(s, "q"), vec_of(s, "v"), vec_of(s, "a"));
        // Rows [v; w], Pinocchio's LOCAL_WORLD_ALIGNED order.
        let ours = jacobian::tool_dot(&chain, &q, &v);
        let ours = DMatrix::from_column_slice(6, chain.dof(), ours.as_slice());
        let d = max_abs_diff(&ours, &matrix_of(s, "jacobian_dot_lwa"));
        assert!(d < JAC_TOL, "sample {k}: jacobian_dot_lwa differs by {d:e}");
        worst_jdot = worst_jdot.max(d);
        let m = tool_motion(&chain, &q, &v, &a);
        let expected = vec_of(s, "tip_linear_acceleration");
        let da = amax(&[
            m.acceleration[0] - expected[0],
            m.acceleration[1] - expected[1],
            m.acceleration[2] - expected[2],
        ]);
        assert!(
            da < JAC_TOL,
            "sample {k}: tip_linear_acceleration differs by {da:e}"
        );
        worst_acc = worst_acc.max(da);
    }
    eprintln!("UR5: dJ_t/dt within {worst_jdot:.1e}, d2p/dt2 within {worst_acc:.1e} of Pinocchio");
}

#[test]
fn tool_dot_matches_differences_of_the_pinocchio_checked_jacobian() {
    // No Jacobian derivative of the Panda (or the Kinova) was computed with Pinocchio; their tool
    // Jacobians equal Pinocchio's `jacobian_lwa` to 1e-12 (tests/pinocchio_reference.rs), and
    // `tool_dot` equals its central differences along `qd`.
    for file in [
        "ref_panda.json",
        "ref_panda_tcp.json",
        "ref_kinova.json",
        "ref_ur5.json",
    ] {
        let reference = read_json(file);
        let chain = load(&reference);
        let mut worst = 0.0f64;
        for s in reference["samples"].as_array().unwrap() {
            let q = vec_of(s, "q");
            let qd: Vec<f64> = (0..chain.dof()).map(|j| 0.7 - 0.3 * j as f64).collect();
            let h = 1e-4;
            let along =
                |k: f64| -> Vec<f64> { q.iter().zip(&qd).map(|(a, b)| a + k * h * b).collect() };
            let jt = |k: f64| jacobian::tool(&chain, &along(k));
            let fd = (jt(-2.0) - jt(-1.0) * 8.0 + jt(1.0) * 8.0 - jt(2.0)) / (12.0 * h);
            let ours = jacobian::tool_dot(&chain, &q, &qd);
            let rel = max_abs_diff(&ours, &fd) / ours.amax();
            assert!(
                rel < 1e-9,
                "{file}: tool_dot differs from differences by {rel:e} relative"
            );
            worst = worst.max(rel);
            // The tool Jacobian is Pinocchio's.
            let lwa =
                DMatrix::from_column_slice(6, chain.dof(), jacobian::tool(&chain, &q).as_slice());
            assert!(max_abs_diff(&lwa, &matrix_of(s, "jacobian_lwa")) < JAC_TOL);
        }
        eprintln!("{file}: tool_dot within {worst:.1e} relative of the differences");
    }
}

#[test]
fn time_laws_invert_and_chain_legs() {
    let legs = vec![
        TimeLaw::with_duration(Profile::Quintic, 0.3, 1.0).unwrap(),
        TimeLaw::new(Shape::trapezoid(0.2), 0.2, 0.8).unwrap(),
    ];
    let timing = Timing::new(legs).unwrap();
    assert_eq!(timing.duration(), 1.8);
    for k in 0..=36 {
        let t = 0.05 * k as f64;
        let state = timing.at_time(t);
        let back = timing.at_length(state.s, state.leg);
        assert!(
            (back.t - state.t).abs() < 1e-9,
            "t = {t}: {} vs {}",
            back.t,
            state.t
        );
        assert!((back.sd - state.sd).abs() < 1e-8);
    }
    // At rest where the legs meet and at both ends.
    for t in [0.0, 1.0, 1.8] {
        assert!(timing.at_time(t).sd.abs() < 1e-15);
    }
    let joints = [Profile::Cubic, Profile::Quintic, Profile::Trapezoidal].map(Profile::name);
    assert_eq!(joints, ["cubic", "quintic", "trapezoidal"]);
}
