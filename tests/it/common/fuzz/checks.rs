//! The checks shared by every chain that loads: the chain itself, FK, the Jacobians, IK, the
//! tolerances, the worst-case bound, the corner tables and certification, each with its
//! identities; and no NaN or infinity in what the library returns.

use crate::common::compare::FD_STEP;
use chainacc::ik::{self, IkOptions, Target};
use chainacc::screw::Pose;
use chainacc::tolerance::certify::{self, CertifyOptions};
use chainacc::tolerance::{self, Allowed, JointTolerance, Method, Row};
use chainacc::{
    Chain, JointKind, analysis, fk, jacobian, tolerance::verify, tolerance::worst_case,
};
use nalgebra::Vector3;
use std::f64::consts::PI;
use std::fmt::Write as _;

pub(crate) fn one_line(what: &str, e: &chainacc::Error) -> Result<(), String> {
    let s = e.to_string();
    if s.contains('\n') || s.contains('\r') || s.trim().is_empty() {
        return Err(format!(
            "{what}: the error message is not one non-empty line: {s:?}"
        ));
    }
    Ok(())
}

pub(crate) fn all_finite<'a>(
    what: &str,
    values: impl IntoIterator<Item = &'a f64>,
) -> Result<(), String> {
    for v in values {
        if !v.is_finite() {
            return Err(format!("{what}: {v} is not finite"));
        }
    }
    Ok(())
}

pub(crate) fn pose_finite(what: &str, p: &Pose) -> Result<(), String> {
    all_finite(what, p.to_homogeneous().iter())
}

/// The largest difference of two poses: rotation entries absolute, translation relative to
/// `scale` (m).
pub(crate) fn pose_diff(a: &Pose, b: &Pose, scale: f64) -> f64 {
    let dr = (a.rotation.matrix() - b.rotation.matrix()).abs().max();
    let dt = (a.translation.vector - b.translation.vector).abs().max() / scale;
    dr.max(dt)
}

/// A length scale of the chain (m): 1 plus every translation it holds, so that every tool point
/// at joint values |q| <= 1 m (prismatic) is within it.
pub(crate) fn chain_scale(chain: &Chain) -> f64 {
    let t = |p: &Pose| p.translation.vector.norm();
    1.0 + chain
        .motions()
        .iter()
        .map(|m| t(&m.joint.origin))
        .sum::<f64>()
        + t(chain.tip_offset())
        + t(chain.tool())
        + chain.dof() as f64
}

/// Everything a [`Chain`] holds is finite and consistent.
pub(crate) fn check_chain(chain: &Chain) -> Result<(), String> {
    if chain.dof() == 0 || chain.screws().len() != chain.motions().len() {
        return Err(format!(
            "{} joints, {} moving joints, {} screws",
            chain.dof(),
            chain.motions().len(),
            chain.screws().len()
        ));
    }
    for m in chain.motions() {
        if m.coordinate >= chain.dof() || !(m.multiplier.is_finite() && m.offset.is_finite()) {
            return Err(format!("joint '{}': driven by {m:?}", m.joint.name));
        }
    }
    for (j, s) in chain.motions().iter().map(|m| &m.joint).zip(chain.screws()) {
        pose_finite(&format!("joint '{}' origin", j.name), &j.origin)?;
        all_finite(&format!("joint '{}' axis", j.name), j.axis_local.iter())?;
        all_finite(
            &format!("joint '{}' screw", j.name),
            s.w.iter().chain(s.v.iter()),
        )?;
        if (j.axis_local.norm() - 1.0).abs() > 1e-12 {
            return Err(format!(
                "joint '{}': axis {:?} is not a unit vector",
                j.name, j.axis_local
            ));
        }
        let (wn, vn) = (s.w.norm(), s.v.norm());
        let ok = match j.kind {
            JointKind::Prismatic => wn == 0.0 && (vn - 1.0).abs() < 1e-12,
            _ => (wn - 1.0).abs() < 1e-12,
        };
        if !ok {
            return Err(format!(
                "joint '{}' ({:?}): screw |w| = {wn}, |v| = {vn}",
                j.name, j.kind
            ));
        }
        if let Some(l) = j.limits {
            if l.lower.is_nan() || l.upper.is_nan() || l.lower > l.upper {
                return Err(format!("joint '{}': limits {l:?}", j.name));
            }
            if j.kind == JointKind::Continuous {
                return Err(format!("continuous joint '{}' has limits {l:?}", j.name));
            }
        }
    }
    pose_finite("tip offset", chain.tip_offset())?;
    pose_finite("tool", chain.tool())?;
    pose_finite("home pose M", chain.home())?;
    if !chain_scale(chain).is_finite() {
        return Err("the chain's translations add up to infinity".into());
    }
    Ok(())
}

/// Joint values from `u` in [-1, 1]: angles in [-pi, pi], prismatic values in [-1, 1] m.
pub(crate) fn joint_values(chain: &Chain, u: &[f64]) -> Vec<f64> {
    chain
        .joints()
        .iter()
        .enumerate()
        .map(|(i, j)| {
            let x = u[i % u.len()];
            if j.kind.is_rotational() { x * PI } else { x }
        })
        .collect()
}

/// Which of the more expensive checks to run on a chain.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Depth {
    pub ik: bool,
    pub certify: bool,
}

/// What [`check_kinematics`] reached, for the counters.
#[derive(Default)]
pub(crate) struct Reached {
    pub ik_branches: bool,
    pub tolerances: bool,
    pub certified: bool,
}

/// Every kinematic computation on `chain` at `q`, with its identities.
pub(crate) fn check_kinematics(
    chain: &Chain,
    q: &[f64],
    u: &[f64],
    allowed: [f64; 3],
    depth: Depth,
) -> Result<Reached, String> {
    let mut reached = Reached::default();
    check_chain(chain)?;
    let n = chain.dof();
    let scale = chain_scale(chain);

    // Forward kinematics: PoE against frame chaining.
    let poe = fk::tool_pose(chain, q);
    let frames = fk::frame_chaining(chain, q);
    pose_finite("fk::tool_pose", &poe)?;
    pose_finite("fk::frame_chaining", &frames)?;
    let d = pose_diff(&poe, &frames, scale);
    if d > 1e-9 {
        return Err(format!(
            "PoE FK and frame chaining differ by {d:e} (relative to {scale:e} m) at q = {q:?}"
        ));
    }
    let zero = vec![0.0; n];
    let d0 = pose_diff(&fk::tool_pose(chain, &zero), chain.home(), scale);
    if d0 > 1e-12 {
        return Err(format!("FK at q = 0 differs from M by {d0:e}"));
    }

    // Jacobians: analytic against central differences; the point Jacobian from the space one.
    let js = jacobian::space(chain, q);
    let jb = jacobian::body(chain, q);
    let jp = jacobian::point(chain, q);
    all_finite("jacobian::space", js.iter())?;
    all_finite("jacobian::body", jb.iter())?;
    all_finite("jacobian::point", jp.iter())?;
    let p = poe.translation.vector;
    for i in 0..n {
        let mut plus = q.to_vec();
        let mut minus = q.to_vec();
        plus[i] += FD_STEP;
        minus[i] -= FD_STEP;
        let fd = (fk::tool_point(chain, &plus) - fk::tool_point(chain, &minus)) / (2.0 * FD_STEP);
        let col = jp.column(i).into_owned();
        let err = (col - fd).abs().max() / scale;
        if err > 1e-6 {
            return Err(format!(
                "point Jacobian column {i} {col:?} differs from central differences {fd:?} by {err:e} (relative to {scale:e} m)"
            ));
        }
        let w = Vector3::new(js[(0, i)], js[(1, i)], js[(2, i)]);
        let v = Vector3::new(js[(3, i)], js[(4, i)], js[(5, i)]);
        let e = (v + w.cross(&p) - col).abs().max() / scale;
        if e > 1e-12 {
            return Err(format!(
                "column {i}: v + w x p differs from the point Jacobian by {e:e}"
            ));
        }
    }

    // Inverse kinematics.
    let target = Target::Position(p);
    match ik::solve(chain, &target, q, &IkOptions::default()) {
        Ok(s) if s.iterations == 0 => {}
        Ok(s) => {
            return Err(format!(
                "IK from the exact solution took {} iterations",
                s.iterations
            ));
        }
        Err(e) => return Err(format!("IK from the exact solution failed: {e}")),
    }
    match ik::solve(chain, &Target::Pose(poe), q, &IkOptions::default()) {
        Ok(_) => {}
        Err(e) => return Err(format!("pose IK from the exact solution failed: {e}")),
    }
    if depth.ik {
        let options = IkOptions {
            starts: 16,
            max_iterations: 30,
            ..Default::default()
        };
        match ik::solve_all(chain, &target, &options) {
            Ok(sols) => {
                if sols.is_empty() {
                    return Err("solve_all returned Ok with no solution".into());
                }
                for s in &sols {
                    check_solution(chain, s, &p, scale)?;
                }
                reached.ik_branches = true;
            }
            Err(e) => {
                one_line("ik::solve_all", &e)?;
                if let chainacc::Error::IkNotConverged { residual, .. } = e
                    && residual.is_nan()
                {
                    return Err("IkNotConverged with a NaN residual".into());
                }
            }
        }
        // A pose target from a perturbed seed: when it converges, it reaches the pose.
        let seed: Vec<f64> = q
            .iter()
            .enumerate()
            .map(|(i, v)| v + 0.05 * u[(i + 3) % u.len()])
            .collect();
        match ik::solve(chain, &Target::Pose(poe), &seed, &options) {
            Ok(s) => {
                all_finite("pose IK q", s.q.iter())?;
                let d = pose_diff(&fk::tool_pose(chain, &s.q), &poe, scale);
                if d > 1e-9 {
                    return Err(format!("pose IK solution misses the pose by {d:e}"));
                }
            }
            Err(e) => one_line("pose ik::solve", &e)?,
        }
    }

    // Allowed joint errors.
    let allowed_v = Allowed::new(allowed[0], allowed[1], allowed[2]).map_err(|e| e.to_string())?;
    let scales: Vec<f64> = (0..n).map(|i| 0.01 + u[(i + 5) % u.len()].abs()).collect();
    let mut combined_dq = None;
    for (method, sc) in [
        (Method::EqualErrors, None),
        (Method::EqualEffects, None),
        (Method::EqualErrors, Some(scales.as_slice())),
    ] {
        match tolerance::joint_tolerances(chain, &jacobian::tool(chain, q), &allowed_v, method, sc)
        {
            Ok(t) => {
                check_tolerances(chain, &jp, &allowed_v, method, sc, &t)?;
                if combined_dq.is_none() {
                    combined_dq = Some(t.combined.clone());
                }
                reached.tolerances = true;
            }
            Err(e) => {
                one_line("tolerance::joint_tolerances", &e)?;
                if !(method == Method::EqualErrors && sc.is_none() && chain.mixes_units()) {
                    return Err(format!("joint_tolerances({method:?}) failed: {e}"));
                }
            }
        }
    }

    // The worst case over a box: the proven bound is never below a sampled error.
    let dq: Vec<f64> = match &combined_dq {
        Some(c) => c
            .iter()
            .map(|t| t.value().unwrap_or(0.0).min(1.0))
            .collect(),
        None => (0..n).map(|i| 0.01 * u[(i + 1) % u.len()].abs()).collect(),
    };
    let b = worst_case::bounds(chain, q, &dq);
    all_finite(
        "worst_case::bounds",
        b.first_order
            .iter()
            .chain([&b.euclidean_first_order, &b.remainder]),
    )?;
    let slack = |bound: f64| bound * (1.0 + 1e-9) + 1e-12 * scale;
    for k in 0..8 {
        let qd: Vec<f64> = q
            .iter()
            .zip(&dq)
            .enumerate()
            .map(|(i, (v, h))| v + h * u[(i * 3 + k) % u.len()])
            .collect();
        let dp = fk::tool_point(chain, &qd) - p;
        for a in 0..3 {
            if dp[a].abs() > slack(b.row(Row::POSITION[a])) {
                return Err(format!(
                    "axis {a}: the error {} at {qd:?} is above the proven bound {}",
                    dp[a].abs(),
                    b.row(Row::POSITION[a])
                ));
            }
        }
    }

    // Corner tables (the paper's Tables 1-3) of the same box.
    if n <= 8 {
        for (a, &allowed_a) in allowed.iter().enumerate() {
            let t = verify::corner_table(chain, q, &dq, Row::POSITION[a], allowed_a)
                .map_err(|e| format!("verify::corner_table: {e}"))?;
            if t.corners.len() != 1 << n || t.worst >= t.corners.len() {
                return Err(format!(
                    "corner table of {n} joints has {} corners, worst {}",
                    t.corners.len(),
                    t.worst
                ));
            }
            all_finite("corner table", [t.nominal, t.lower, t.upper].iter())?;
            let mut outside = 0;
            for c in &t.corners {
                all_finite("corner", [c.value, c.excess].iter())?;
                if c.inside != (c.excess == 0.0) || c.excess < 0.0 {
                    return Err(format!("corner {c:?}: inside and excess disagree"));
                }
                outside += usize::from(!c.inside);
                if (c.value - t.nominal).abs() > slack(b.row(Row::POSITION[a])) {
                    return Err(format!(
                        "axis {a}: corner {:?} is {} from nominal, above the proven bound {}",
                        c.signs,
                        (c.value - t.nominal).abs(),
                        b.row(Row::POSITION[a])
                    ));
                }
            }
            if outside != t.outside {
                return Err(format!(
                    "corner table counts {} outside, not {outside}",
                    t.outside
                ));
            }
        }
    }

    // Certification, on small chains.
    if depth.certify && n <= 3 {
        let shape: Vec<f64> = match &combined_dq {
            Some(c)
                if c.iter()
                    .all(|t| t.value().is_some_and(|v| v > 0.0 && v < 1.0)) =>
            {
                c.iter().map(|t| t.value().unwrap_or(1.0)).collect()
            }
            _ => vec![0.01; n],
        };
        let options = CertifyOptions {
            relative_tolerance: 1e-6,
            ..Default::default()
        };
        let c = certify::certify(chain, q, &shape, &allowed_v, &options);
        for (a, s) in c.axes.iter().chain([&c.all]).enumerate() {
            for (name, v) in [
                ("first_order", s.first_order),
                ("sampled", s.sampled),
                ("proven", s.proven),
            ] {
                if v.is_nan() || v < 0.0 || v == f64::NEG_INFINITY {
                    return Err(format!("certified {name} scale of axis {a} is {v}"));
                }
            }
            // Beyond joint errors of 1000 rad (or m) FK's rounding grows with the joint values,
            // and the sampled worst case measures rounding (a point on its only joint's axis
            // "moves" by 1e-5 m at 1e13 rad) where the bound rightly says it never moves.
            let meaningful = s.sampled * shape.iter().fold(0.0f64, |m, v| m.max(*v)) < 1e3;
            if meaningful && s.proven > s.sampled * (1.0 + 1e-6) + 1e-300 {
                return Err(format!(
                    "axis {a}: proven scale {} is above the sampled one {}",
                    s.proven, s.sampled
                ));
            }
            if s.proven.is_finite() && s.proven > 0.0 {
                let dq: Vec<f64> = shape.iter().map(|w| w * s.proven).collect();
                let b = worst_case::bounds(chain, q, &dq);
                let axes: Vec<usize> = if a < 3 { vec![a] } else { vec![0, 1, 2] };
                for ax in axes {
                    if b.row(Row::POSITION[ax]) > allowed[ax] * (1.0 + 1e-9) {
                        return Err(format!(
                            "axis {ax}: the proven scale {} gives a bound {} above the allowed {}",
                            s.proven,
                            b.row(Row::POSITION[ax]),
                            allowed[ax]
                        ));
                    }
                }
            }
        }
        reached.certified = true;
    }
    Ok(reached)
}

pub(crate) fn check_solution(
    chain: &Chain,
    s: &ik::IkSolution,
    target: &Vector3<f64>,
    scale: f64,
) -> Result<(), String> {
    if s.q.len() != chain.dof() {
        return Err(format!("IK solution of {} values", s.q.len()));
    }
    all_finite("IK solution", s.q.iter().chain([&s.residual]))?;
    if s.residual >= IkOptions::default().tolerance {
        return Err(format!("IK solution with residual {:e}", s.residual));
    }
    let miss = (fk::tool_point(chain, &s.q) - target).norm() / scale;
    if miss > 1e-9 {
        return Err(format!(
            "FK(IK(x)) misses x by {miss:e} (relative) at q = {:?}",
            s.q
        ));
    }
    if s.within_limits != chain.within_limits(&s.q) {
        return Err(format!("IK solution {:?}: within_limits is wrong", s.q));
    }
    Ok(())
}

pub(crate) fn check_tolerances(
    chain: &Chain,
    jp: &nalgebra::Matrix3xX<f64>,
    allowed: &Allowed,
    method: Method,
    scales: Option<&[f64]>,
    t: &tolerance::Tolerances,
) -> Result<(), String> {
    let n = chain.dof();
    if t.axes.len() != 3 || t.combined.len() != n {
        return Err("tolerances of the wrong shape".into());
    }
    // Every number the result holds (the conditioning too) is finite.
    non_finite("the tolerances", t, &|_, _| false)?;
    for (a, ax) in t.axes.iter().enumerate() {
        all_finite(
            "tolerance sensitivity",
            ax.sensitivity.iter().chain([&ax.sum]),
        )?;
        if ax.allowed != allowed.values()[a] || ax.joints.len() != n {
            return Err(format!("axis {a}: allowed or joints of the wrong shape"));
        }
        let mut used = 0.0;
        let mut limited = 0;
        for (j, tol) in ax.joints.iter().enumerate() {
            if (ax.sensitivity[j] - jp[(a, j)].abs()).abs() > 0.0 {
                return Err(format!("axis {a} joint {j}: sensitivity is not |J|"));
            }
            if let JointTolerance::Limited(v) = *tol {
                if !(v.is_finite() && v >= 0.0) {
                    return Err(format!(
                        "axis {a} joint {j} ({method:?}): allowed joint error {v} (sensitivities {:?})",
                        ax.sensitivity
                    ));
                }
                used += ax.sensitivity[j] * v;
                limited += 1;
            }
        }
        if limited > 0 {
            // Equal errors use up the allowed error exactly; equal effects give each constrained
            // joint the share da / n, so the constrained ones use up at most da.
            let ok = match method {
                Method::EqualErrors => {
                    limited == n && (used - ax.allowed).abs() <= 1e-9 * ax.allowed
                }
                Method::EqualEffects => used <= ax.allowed * (1.0 + 1e-9),
            };
            if !ok {
                return Err(format!(
                    "axis {a} ({method:?}, scales {scales:?}): the joint errors use {used:e} of the allowed {:e} ({limited} limited)",
                    ax.allowed
                ));
            }
        }
    }
    for j in 0..n {
        let m = t
            .axes
            .iter()
            .map(|a| a.joints[j])
            .fold(JointTolerance::Unconstrained, JointTolerance::min);
        if m != t.combined[j] {
            return Err(format!(
                "joint {j}: combined is not the smallest over the axes"
            ));
        }
    }
    Ok(())
}

/// Every f64 in a result, through its YAML value (which keeps NaN and the infinities, where JSON
/// would turn them into `null`); `allow(path, x)` accepts a documented non-finite value.
pub(crate) fn non_finite<T: serde::Serialize>(
    what: &str,
    value: &T,
    allow: &dyn Fn(&str, f64) -> bool,
) -> Result<(), String> {
    pub(crate) fn walk(
        v: &serde_yaml::Value,
        path: &mut String,
        allow: &dyn Fn(&str, f64) -> bool,
    ) -> Result<(), String> {
        match v {
            serde_yaml::Value::Number(n) => match n.as_f64() {
                Some(x) if !x.is_finite() && !allow(path, x) => Err(format!("{x} at {path}")),
                _ => Ok(()),
            },
            serde_yaml::Value::Sequence(items) => {
                for (i, item) in items.iter().enumerate() {
                    let len = path.len();
                    let _ = write!(path, "[{i}]");
                    walk(item, path, allow)?;
                    path.truncate(len);
                }
                Ok(())
            }
            serde_yaml::Value::Mapping(m) => {
                for (k, item) in m {
                    let len = path.len();
                    let _ = write!(path, ".{}", k.as_str().unwrap_or("?"));
                    walk(item, path, allow)?;
                    path.truncate(len);
                }
                Ok(())
            }
            serde_yaml::Value::Tagged(t) => walk(&t.value, path, allow),
            _ => Ok(()),
        }
    }
    let v = serde_yaml::to_value(value).map_err(|e| format!("{what} does not serialise: {e}"))?;
    walk(&v, &mut what.to_string(), allow).map_err(|e| format!("{what} holds {e}"))
}

/// No NaN or infinity anywhere in an analysis, but for the known issue below.
pub(crate) fn non_finite_in(a: &analysis::Analysis, tiny_allowed: bool) -> Result<(), String> {
    non_finite("the analysis", a, &|path, x| {
        x == f64::NEG_INFINITY && tiny_allowed && path.contains("log_volume")
    })
}
