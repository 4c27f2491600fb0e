//! Text and JSON of the geometric-error commands: `errors`, `identify` and `info --dh`, and the
//! tables they share with the `analyze` report ([`crate::report::geometric`]).
//!
//! Pose errors and parameter errors are printed in mm and mrad (deg with `--deg`), labelled; an
//! axis-direction change `dk` is printed as the angle it turns the axis by (its value in rad).
//! JSON is SI (m, rad) and says so.

use super::number::{fixed, percent};
use super::tables::table;
use crate::analysis::geometric::GeometricResult;
use crate::errors::direct::{Direct, PoseError, Share as Part};
use crate::errors::identify::Identification;
use crate::errors::params::ParamUnit;
use crate::model::Chain;
use crate::model::dh::DhTable;
use crate::model::screw::Pose;
use serde_json::{Value, json};
use std::fmt::Write as _;

/// How errors are printed: lengths in mm, angles in mrad or deg.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ErrorUnits {
    /// Angles in degrees (else mrad).
    pub deg: bool,
}

impl ErrorUnits {
    /// A length (m) in mm.
    pub fn len(&self, m: f64) -> String {
        crate::report::number::fixed(m * 1e3, 4)
    }

    /// An angle (rad) in mrad or deg.
    pub fn ang(&self, r: f64) -> String {
        if self.deg {
            crate::report::number::fixed(r.to_degrees(), 6)
        } else {
            crate::report::number::fixed(r * 1e3, 4)
        }
    }

    /// `mrad` or `deg`.
    pub fn ang_label(&self) -> &'static str {
        if self.deg { "deg" } else { "mrad" }
    }

    /// A parameter's value in its display unit.
    pub fn param(&self, u: ParamUnit, v: f64) -> String {
        if u.is_length() {
            self.len(v)
        } else {
            self.ang(v)
        }
    }

    /// A parameter's display unit.
    pub fn param_label(&self, u: ParamUnit) -> &'static str {
        if u.is_length() {
            "mm"
        } else {
            self.ang_label()
        }
    }
}

fn unit_of(si: &str) -> ParamUnit {
    match si {
        "m" => ParamUnit::Length,
        "rad" => ParamUnit::Angle,
        _ => ParamUnit::Direction,
    }
}

/// The parameters: name, unit, value and standard deviation.
pub(crate) fn parameter_rows(u: ErrorUnits, d: &Direct) -> Vec<Vec<String>> {
    let mut rows = vec![vec![
        "parameter".to_string(),
        "unit".into(),
        "value".into(),
        "sigma".into(),
    ]];
    for (j, name) in d.parameters.iter().enumerate() {
        let pu = unit_of(d.units[j]);
        rows.push(vec![
            name.clone(),
            u.param_label(pu).into(),
            u.param(pu, d.values[j]),
            d.sigmas[j].map_or("-".into(), |s| u.param(pu, s)),
        ]);
    }
    rows
}

/// One row of a pose error: the six components and the two lengths.
fn pose_cells(u: ErrorUnits, e: &PoseError, norms: [f64; 2]) -> Vec<String> {
    let mut r: Vec<String> = (0..3).map(|i| u.len(e.0[i])).collect();
    r.push(u.len(norms[0]));
    r.extend((3..6).map(|i| u.ang(e.0[i])));
    r.push(u.ang(norms[1]));
    r
}

/// The header of pose-error tables, `first` naming the first column.
pub(crate) fn pose_header(u: ErrorUnits, first: &str) -> Vec<String> {
    let mut h = vec![first.to_string()];
    h.extend(["d_x", "d_y", "d_z", "|d|"].map(|s| format!("{s} [mm]")));
    h.extend(
        ["delta_x", "delta_y", "delta_z", "|delta|"].map(|s| format!("{s} [{}]", u.ang_label())),
    );
    h
}

/// The pose error by every model: linear, second order, exact, worst case (bounds), RSS, 1 and
/// 3 sigma.
pub(crate) fn pose_rows(u: ErrorUnits, d: &Direct) -> Vec<Vec<String>> {
    let norms = |e: &PoseError| [e.position().norm(), e.orientation().norm()];
    let mut rows = vec![pose_header(u, "model")];
    let w = &d.worst_case;
    let entries: [(&str, &PoseError, [f64; 2]); 7] = [
        ("linear E e", &d.linear, norms(&d.linear)),
        ("second order", &d.second_order, norms(&d.second_order)),
        ("exact", &d.exact, norms(&d.exact)),
        ("worst case", &w.rows, [w.position_norm, w.orientation_norm]),
        ("RSS of bounds", &d.rss, norms(&d.rss)),
        ("1 sigma", &d.one_sigma, d.sigma_norms),
        ("3 sigma", &d.three_sigma, d.sigma_norms.map(|v| 3.0 * v)),
    ];
    for (name, e, n) in entries {
        let mut r = vec![name.to_string()];
        r.extend(pose_cells(u, e, n));
        rows.push(r);
    }
    rows
}

/// The transfer matrix, one row per parameter (SI: m or rad per m or rad).
pub(crate) fn transfer_rows(d: &Direct) -> Vec<Vec<String>> {
    let mut rows = vec![vec!["parameter".to_string(), "unit".into()]];
    rows[0].extend(["d_x", "d_y", "d_z", "delta_x", "delta_y", "delta_z"].map(String::from));
    for (j, name) in d.parameters.iter().enumerate() {
        let mut r = vec![name.clone(), d.units[j].to_string()];
        r.extend((0..6).map(|i| crate::report::number::fixed(d.transfer[(i, j)], 6)));
        rows.push(r);
    }
    rows
}

/// The largest shares of a variance with their cumulative sum, at most `top` rows.
pub(crate) fn share_rows(shares: &[Part], top: usize) -> Vec<Vec<String>> {
    let mut rows = vec![vec![
        "parameter".to_string(),
        "share [%]".into(),
        "cumulative [%]".into(),
    ]];
    let mut sum = 0.0;
    for s in shares.iter().take(top) {
        sum += s.share;
        rows.push(vec![
            s.parameter.clone(),
            percent(s.share, 1),
            percent(sum, 1),
        ]);
    }
    rows
}

/// Allowed parameter errors by every rule, one row per parameter.
pub(crate) fn allowed_rows(u: ErrorUnits, g: &GeometricResult) -> Vec<Vec<String>> {
    let d = &g.direct;
    let applies: Vec<_> = g
        .allowed_errors
        .iter()
        .filter(|a| a.result.is_some())
        .collect();
    let mut h = vec!["parameter".to_string(), "unit".into()];
    h.extend(applies.iter().map(|a| a.method.name().replace('-', " ")));
    if let Some(s) = &g.statistical {
        h.push(format!("sigma ({} %)", percent(s.probability, 2)));
        h.push("worst case, same shape".into());
    }
    let mut rows = vec![h];
    for (j, name) in d.parameters.iter().enumerate() {
        let pu = unit_of(d.units[j]);
        let cell = |v: Option<f64>| v.map_or("any".to_string(), |v| u.param(pu, v));
        let mut r = vec![name.clone(), u.param_label(pu).into()];
        r.extend(
            applies
                .iter()
                .filter_map(|a| a.result.as_ref().map(|res| cell(res.errors[j]))),
        );
        if let Some(s) = &g.statistical {
            r.push(cell(s.sigma[j]));
            r.push(cell(s.worst_case[j]));
        }
        rows.push(r);
    }
    rows
}

/// The text of `chainacc errors`.
pub fn errors_text(chain: &Chain, u: ErrorUnits, g: &GeometricResult) -> String {
    let d = &g.direct;
    let q_text: Vec<String> = chain
        .joints()
        .iter()
        .zip(&g.q)
        .map(|(j, &v)| match (j.kind.is_rotational(), u.deg) {
            (true, true) => format!("{:.4} deg", v.to_degrees()),
            (true, false) => format!("{v:.4} rad"),
            (false, _) => format!("{v:.4} m"),
        })
        .collect();
    let q_text = q_text.join(", ");
    let mut out = format!(
        "robot '{}' ({}), chain {} -> {}, at q = ({q_text}): {} error parameters\n",
        chain.robot_name(),
        chain.type_string(),
        chain.base_link(),
        chain.tip_link(),
        d.parameters.len()
    );
    out.push_str(&table(&parameter_rows(u, d), 2));
    out.push_str("\nPose error of the tool (base axes; worst case and sigmas are magnitudes):\n");
    out.push_str(&table(&pose_rows(u, d), 2));
    let _ = writeln!(
        out,
        "  (worst case = sum_j |E_ij| |e_j|; RSS and sigmas count a value as 3 sigma, a given sigma as it is)"
    );
    for (what, shares) in [
        ("|d|^2", &d.contributions.position),
        ("|delta|^2", &d.contributions.orientation),
    ] {
        if shares.iter().any(|s| s.share > 0.0) {
            let _ = writeln!(out, "\nContributions to the variance of {what} (Pareto):");
            out.push_str(&table(&share_rows(shares, 10), 2));
        }
    }
    out.push_str("\nTransfer matrix E (one row per parameter; SI, m or rad per unit):\n");
    out.push_str(&table(&transfer_rows(d), 2));
    out.push_str(&inverse_text(u, g));
    out
}

/// The notes that go with the allowed errors: rules that do not apply, the statistical
/// tolerances, their Monte Carlo check.
pub(crate) fn inverse_notes(g: &GeometricResult) -> Vec<String> {
    let mut out = Vec::new();
    for a in &g.allowed_errors {
        if let Some(n) = &a.note {
            out.push(format!(
                "(no {} column: {n})",
                a.method.name().replace('-', " ")
            ));
        }
    }
    if let Some(s) = &g.statistical {
        out.push(format!(
            "Statistical (the sigma column, shaped like equal effects): the tightest limited row's \
             limit is {} of its standard deviations, and all the rows hold at once with \
             probability >= {} % (Sidak's bound); 3 sigma is {} times the worst-case \
             tolerance of the same shape.",
            fixed(s.z, 2),
            percent(s.joint_probability_bound, 4),
            fixed(s.ratio, 3)
        ));
    }
    if let Some(mc) = &g.monte_carlo {
        out.push(format!(
            "Monte Carlo check ({} samples of normal errors with these sigmas, exact model, seed \
             {}): {} % of the tool poses within every limit (standard error {} %).",
            mc.samples,
            mc.seed,
            percent(mc.within_all, 3),
            percent(mc.standard_error, 3)
        ));
    }
    out
}

/// The title of the allowed-errors table.
pub(crate) const ALLOWED_TITLE: &str =
    "Allowed parameter errors for the allowed pose errors (first order, all limited rows at once)";

/// The allowed errors, statistical tolerances, Monte Carlo and minimum-norm parts, when present.
pub(crate) fn inverse_text(u: ErrorUnits, g: &GeometricResult) -> String {
    let mut out = String::new();
    if !g.allowed_errors.is_empty() {
        let _ = writeln!(out, "\n{ALLOWED_TITLE}:");
        out.push_str(&table(&allowed_rows(u, g), 2));
    }
    for n in inverse_notes(g) {
        let _ = writeln!(out, "  {n}");
    }
    if let Some(m) = &g.min_norm {
        let _ = writeln!(
            out,
            "\nMinimum-norm parameter errors that explain the measured pose error (rank {} of {}, \
             condition number {}):",
            m.rank,
            m.errors.len(),
            m.condition_number
                .map_or("undefined".into(), |k| crate::report::number::fixed(k, 3))
        );
        let mut rows = vec![vec!["parameter".to_string(), "unit".into(), "error".into()]];
        for (j, name) in g.direct.parameters.iter().enumerate() {
            let pu = unit_of(g.direct.units[j]);
            rows.push(vec![
                name.clone(),
                u.param_label(pu).into(),
                u.param(pu, m.errors[j]),
            ]);
        }
        out.push_str(&table(&rows, 2));
        let mut h = pose_header(u, "");
        h[0] = "residual".into();
        let mut r = vec![String::new()];
        let res = &m.residual;
        r.extend(pose_cells(
            u,
            res,
            [res.position().norm(), res.orientation().norm()],
        ));
        out.push_str(&table(&[h, r], 2));
    }
    out
}

/// The JSON of `chainacc errors` (SI): the direct model's keys at the top level (`parameters`,
/// `transfer`, `linear`, `second_order`, `exact`, `worst_case`, ...), then the inverse parts.
pub fn errors_json(chain: &Chain, g: &GeometricResult) -> Value {
    let mut v = serde_json::to_value(&g.direct).unwrap_or(Value::Null);
    let rest = serde_json::to_value(g).unwrap_or(Value::Null);
    if let (Value::Object(o), Value::Object(r)) = (&mut v, rest) {
        o.insert("robot".into(), json!(chain.robot_name()));
        o.insert(
            "joint_names".into(),
            json!(
                chain
                    .joints()
                    .iter()
                    .map(|j| j.name.as_str())
                    .collect::<Vec<_>>()
            ),
        );
        for (k, x) in r {
            if k != "direct" {
                o.insert(k, x);
            }
        }
        o.insert(
            "conventions".into(),
            json!("SI (m, rad); pose error [d; delta]: d = p_actual - p_nominal, delta the rotation vector of R_actual R_nominal^T, base axes; transfer rows d_x, d_y, d_z, delta_x, delta_y, delta_z"),
        );
    }
    v
}

/// The text of `chainacc identify`.
pub fn identify_text(chain: &Chain, model: &str, seed: u64, id: &Identification) -> String {
    let n = id.parameters.len();
    let mut out = format!(
        "robot '{}' ({}), chain {} -> {}: the {model} model, {n} parameters, from {} random \
         configurations inside the joint limits (seed {seed})\n",
        chain.robot_name(),
        chain.type_string(),
        chain.base_link(),
        chain.tip_link(),
        id.configurations
    );
    let _ = writeln!(
        out,
        "rank {} of {n}: the tool poses reveal {} independent combinations of the parameters; \
         condition number {} (columns scaled to unit length)",
        id.rank,
        id.rank,
        id.condition_number
            .map_or("undefined".into(), |k| crate::report::number::fixed(k, 4))
    );
    if id.combinations.is_empty() {
        out.push_str("every parameter can be identified.\n");
        return out;
    }
    let _ = writeln!(
        out,
        "{} combinations cannot be identified (no tool pose tells them apart):",
        id.combinations.len()
    );
    for (i, c) in id.combinations.iter().enumerate() {
        let _ = writeln!(out, "  {}. {}", i + 1, c.text);
    }
    out
}

/// The JSON of `chainacc identify`.
pub fn identify_json(chain: &Chain, model: &str, seed: u64, id: &Identification) -> Value {
    let mut v = serde_json::to_value(id).unwrap_or(Value::Null);
    if let Value::Object(o) = &mut v {
        o.insert("robot".into(), json!(chain.robot_name()));
        o.insert("model".into(), json!(model));
        o.insert("seed".into(), json!(seed));
    }
    v
}

/// `v` with six decimals, without a minus sign on a zero.
fn six(v: f64) -> String {
    super::number::fixed_no_minus_zero(v, 6)
}

fn xyz_rpy(p: &Pose) -> ([f64; 3], [f64; 3]) {
    let t = p.translation.vector;
    let (r, pi, y) = p.rotation.euler_angles();
    ([t.x, t.y, t.z], [r, pi, y])
}

/// The random configurations over which `info --dh` compares the DH table with the product of
/// exponentials.
const DH_CHECK_CONFIGURATIONS: usize = 20;

/// The text of `chainacc info --dh`: the modified DH table, its base and tool transforms, and the
/// largest difference of its forward kinematics from the product of exponentials.
pub fn dh_text(chain: &Chain, deg: bool) -> String {
    let t = DhTable::from_chain(chain);
    let (au, af) = if deg {
        ("deg", 180.0 / std::f64::consts::PI)
    } else {
        ("rad", 1.0)
    };
    let mut out = String::from(
        "\nmodified DH table (Craig; Hayati's beta where an axis is parallel to the previous one):\n  \
         T(q) = B A_1 ... A_n T_tool, A_i = Rx(alpha_i) Tx(a_i) Ry(beta_i) Rz(theta_i + q_i) Tz(d_i) \
         (prismatic: Tz(d_i + q_i))\n",
    );
    let pose = |name: &str, p: &Pose| {
        let (x, r) = xyz_rpy(p);
        format!(
            "  {name}: xyz ({}, {}, {}) m, rpy ({}, {}, {}) {au}\n",
            six(x[0]),
            six(x[1]),
            six(x[2]),
            six(r[0] * af),
            six(r[1] * af),
            six(r[2] * af)
        )
    };
    out.push_str(&pose("B (DH frame 0 in the base frame)", &t.base));
    let mut rows = vec![
        ["#", "joint", "type"]
            .iter()
            .map(|s| s.to_string())
            .chain([
                format!("alpha [{au}]"),
                "a [m]".into(),
                format!("beta [{au}]"),
                format!("theta [{au}]"),
                "d [m]".into(),
                "parallel".into(),
            ])
            .collect::<Vec<_>>(),
    ];
    for (i, r) in t.rows.iter().enumerate() {
        rows.push(vec![
            (i + 1).to_string(),
            r.joint.clone(),
            format!("{:?}", r.kind).to_lowercase(),
            six(r.alpha * af),
            six(r.a),
            six(r.beta * af),
            six(r.theta * af),
            six(r.d),
            if r.parallel { "yes" } else { "no" }.into(),
        ]);
    }
    out.push_str(&table(&rows, 2));
    out.push_str(&pose("T_tool (the tool frame in DH frame n)", &t.tool));
    let gap = crate::errors::dh::largest_gap(chain, &t, DH_CHECK_CONFIGURATIONS, 1);
    let _ = writeln!(
        out,
        "  z_i along the URDF axis (+q turns about +z_i); x_i along the common normal, the direction \
         nearer the previous x (theta in (-90, 90] deg); parallel axes: the normal through the \
         previous origin (d = 0) and beta.\n  DH forward kinematics = product of exponentials to \
         {} (largest entry of T over {DH_CHECK_CONFIGURATIONS} random configurations)",
        super::number::sci(gap, 1)
    );
    out
}

/// The DH table in JSON (SI), with its convention.
pub fn dh_json(chain: &Chain) -> Value {
    let t = DhTable::from_chain(chain);
    let (bx, br) = xyz_rpy(&t.base);
    let (tx, tr) = xyz_rpy(&t.tool);
    json!({
        "convention": "modified DH (Craig) with Hayati's beta: A_i = Rx(alpha_i) Tx(a_i) Ry(beta_i) Rz(theta_i + q_i) Tz(d_i), prismatic Tz(d_i + q_i); T(q) = B A_1 ... A_n T_tool; SI (m, rad); rpy fixed axes (URDF)",
        "base": {"xyz": bx, "rpy": br},
        "rows": t.rows,
        "tool": {"xyz": tx, "rpy": tr},
    })
}
