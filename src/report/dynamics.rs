//! Text and JSON of the dynamics: the terms of the equations of motion at one state, the torque
//! errors of inertial-parameter errors, the base parameters and the allowed inertial errors.
//!
//! Text uses the display angle unit for joint values and rates and labels every column; torques
//! are N m (revolute) or N (prismatic); JSON is SI and names its units.

use super::tables::table;
use crate::dynamics::Terms;
pub use crate::dynamics::allowed_inertial::AllowedInertialReport;
use crate::dynamics::identify::BaseParameters;
use crate::dynamics::inertial_errors::TorqueErrors;
use crate::dynamics::inverse::AllowedInertialErrors;
use crate::model::Chain;
use crate::units::DisplayUnits;
use nalgebra::DMatrix;
use serde_json::{Value, json};
use std::fmt::Write as _;

/// The unit of a joint's torque: `N m` (revolute, continuous) or `N` (prismatic).
fn torque_unit(chain: &Chain, i: usize) -> &'static str {
    if chain.joints()[i].kind.is_rotational() {
        "N m"
    } else {
        "N"
    }
}

fn rows_of(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|r| m.row(r).iter().copied().collect())
        .collect()
}

fn matrix_text(chain: &Chain, m: &DMatrix<f64>) -> String {
    let mut rows = vec![
        std::iter::once(String::new())
            .chain(chain.joints().iter().map(|j| j.name.clone()))
            .collect::<Vec<_>>(),
    ];
    for (i, j) in chain.joints().iter().enumerate() {
        let mut r = vec![j.name.clone()];
        r.extend(m.row(i).iter().map(|&v| crate::report::number::fixed(v, 6)));
        rows.push(r);
    }
    table(&rows, 2)
}

/// The terms of the equations of motion as text: one row per joint (q, q', q'', tau, M q'', c, g),
/// then `M(q)` and `C(q, q')`.
///
/// # Example
/// ```
/// use chainacc::{dynamics, report::dynamics::dynamics_text, units::DisplayUnits, urdf};
/// let chain = urdf::load_chain("robots/rrr.urdf", &Default::default()).unwrap();
/// let model = dynamics::Model::new(&chain).unwrap();
/// let mut ws = dynamics::Workspace::new(&model);
/// let t = dynamics::terms(&model, &mut ws, &[0.0; 3], &[0.0; 3], &[0.0; 3]).unwrap();
/// let text = dynamics_text(&chain, &DisplayUnits::default(), &t, None);
/// assert!(text.contains("mass matrix M(q)"), "{text}");
/// ```
pub fn dynamics_text(
    chain: &Chain,
    u: &DisplayUnits,
    t: &Terms,
    errors: Option<&TorqueErrors>,
) -> String {
    let g = t.gravity;
    let mut out = format!(
        "robot '{}', chain {} -> {}: {} joints; gravity ({}, {}, {}) m/s^2 in the base frame\n",
        chain.robot_name(),
        chain.base_link(),
        chain.tip_link(),
        chain.dof(),
        g.x,
        g.y,
        g.z
    );
    let mut rows = vec![
        [
            "joint", "q", "q'", "q''", "unit", "tau", "M q''", "c", "g", "unit",
        ]
        .map(String::from)
        .to_vec(),
    ];
    for (i, j) in chain.joints().iter().enumerate() {
        let v = |x: f64| crate::report::number::fixed(u.joint(j.kind, x), 6);
        let unit = u.joint_label(j.kind);
        let f = |x: f64| crate::report::number::fixed(x, 6);
        rows.push(vec![
            j.name.clone(),
            v(t.q[i]),
            v(t.qd[i]),
            v(t.qdd[i]),
            format!("{unit}, {unit}/s, {unit}/s^2"),
            f(t.tau[i]),
            f(t.inertia_torque[i]),
            f(t.coriolis[i]),
            f(t.gravity_torque[i]),
            torque_unit(chain, i).into(),
        ]);
    }
    out += &table(&rows, 2);
    out += "  (tau = M q'' + c + g by recursive Newton-Euler; c Coriolis and centrifugal, g gravity)\n";
    out += "\nmass matrix M(q) (kg m^2 between revolute joints, kg m or kg with prismatic ones):\n";
    out += &matrix_text(chain, &t.mass_matrix);
    out += "\nCoriolis matrix C(q, q') (c = C q', M' - 2C skew-symmetric; N m s per rad):\n";
    out += &matrix_text(chain, &t.coriolis_matrix);
    if let Some(e) = errors {
        out += &torque_errors_text(chain, e);
    }
    out
}

/// The torque errors as text: the parameters and their errors, then one row per joint.
pub fn torque_errors_text(chain: &Chain, e: &TorqueErrors) -> String {
    let mut out = format!("\nparameter errors ({}):\n", e.parameters.len());
    let mut rows = vec![["parameter", "error", "unit"].map(String::from).to_vec()];
    for ((p, v), unit) in e.parameters.iter().zip(&e.values).zip(&e.units) {
        rows.push(vec![
            p.clone(),
            crate::report::number::sci(*v, 6),
            unit.to_string(),
        ]);
    }
    out += &table(&rows, 2);
    out += "torque errors:\n";
    let mut rows = vec![
        ["joint", "linear", "exact", "worst case", "RSS", "unit"]
            .map(String::from)
            .to_vec(),
    ];
    for (i, j) in chain.joints().iter().enumerate() {
        let f = |x: f64| crate::report::number::sci(x, 6);
        rows.push(vec![
            j.name.clone(),
            f(e.linear[i]),
            f(e.exact[i]),
            f(e.worst_case[i]),
            f(e.rss[i]),
            torque_unit(chain, i).into(),
        ]);
    }
    out += &table(&rows, 2);
    let _ = writeln!(
        out,
        "  (linear = sum dtau/dp dp, exact for mass and inertia errors, first order for centre-of-mass \
         and geometric errors; exact = perturbed model - nominal; worst case = sum |dtau/dp| |dp|; RSS = \
         sqrt(sum (dtau/dp dp)^2))"
    );
    out
}

/// The terms (and the torque errors) as JSON, SI units.
pub fn dynamics_json(chain: &Chain, t: &Terms, errors: Option<&TorqueErrors>) -> Value {
    let units: Vec<&str> = (0..chain.dof()).map(|i| torque_unit(chain, i)).collect();
    let mut v = json!({
        "robot": chain.robot_name(), "base_link": chain.base_link(), "tip_link": chain.tip_link(),
        "joints": chain.joints().iter().map(|j| j.name.as_str()).collect::<Vec<_>>(),
        "torque_units": units,
        "units": {
            "q": "rad (m for prismatic joints)", "qd": "rad/s (m/s)", "qdd": "rad/s^2 (m/s^2)",
            "gravity": "m/s^2, base frame",
            "tau": "N m (N for prismatic joints), as torque_units",
            "mass_matrix": "kg m^2 between revolute joints, kg m or kg with prismatic ones",
            "coriolis": "c(q, q') = C q', as tau", "coriolis_matrix": "C(q, q'), tau per joint rate",
        },
        "gravity": [t.gravity.x, t.gravity.y, t.gravity.z],
        "q": t.q, "qd": t.qd, "qdd": t.qdd,
        "tau": t.tau, "inertia_torque": t.inertia_torque, "coriolis": t.coriolis,
        "gravity_torque": t.gravity_torque,
        "mass_matrix": rows_of(&t.mass_matrix), "coriolis_matrix": rows_of(&t.coriolis_matrix),
    });
    if let Some(e) = errors {
        v["torque_error"] = torque_errors_json(e);
    }
    v
}

/// The torque errors as JSON: parameters (name, unit, value), the sensitivities (n x P rows) and
/// `linear`, `exact`, `worst_case`, `rss` per joint.
pub fn torque_errors_json(e: &TorqueErrors) -> Value {
    let parameters: Vec<Value> = e
        .parameters
        .iter()
        .zip(&e.units)
        .zip(&e.values)
        .map(|((n, u), v)| json!({"name": n, "unit": u, "value": v}))
        .collect();
    json!({
        "parameters": parameters,
        "sensitivity": rows_of(&e.sensitivity),
        "linear": e.linear, "exact": e.exact, "worst_case": e.worst_case, "rss": e.rss,
    })
}

/// A coefficient for the words of the base parameters: 6 significant digits.
fn coefficient(c: f64) -> String {
    let a = c.abs();
    if (1e-3..1e4).contains(&a) {
        super::number::trimmed(&super::number::fixed(a, 6))
    } else {
        super::number::sci(a, 5)
    }
}

/// `a + 0.4318 b - c`: a leading name (or none) and signed terms, a coefficient 1 left out.
fn combination(lead: &str, terms: &[(usize, f64)], names: &[String]) -> String {
    let mut s = lead.to_string();
    for (k, c) in terms {
        let sign = match (c < &0.0, s.is_empty()) {
            (true, true) => "-",
            (true, false) => " - ",
            (false, true) => "",
            (false, false) => " + ",
        };
        let factor = coefficient(*c);
        let factor = if factor == "1" {
            String::new()
        } else {
            factor + " "
        };
        let _ = write!(s, "{sign}{factor}{}", names[*k]);
    }
    s
}

/// A value: fixed with 6 decimals between 1e-3 and 1e4 (and for 0), else in exponent form.
fn number(v: f64) -> String {
    super::number::fixed_or_sci(v, 6, 6, 1e-3, 1e4)
}

/// The base parameters in words: the rank, the parameters with no effect, the ones that cannot be
/// told apart from others, and every base parameter with its value.
///
/// # Example
/// ```
/// use chainacc::{dynamics, report::dynamics::base_parameters_text, urdf};
/// let chain = urdf::load_chain("robots/rrr.urdf", &Default::default()).unwrap();
/// let model = dynamics::Model::new(&chain).unwrap();
/// let ids = dynamics::identify::base_parameters(&chain, &model, &Default::default()).unwrap();
/// let text = base_parameters_text(&ids);
/// assert!(text.starts_with("base inertial parameters from 50 random states: rank 15 of 30\n"), "{text}");
/// ```
pub fn base_parameters_text(ids: &BaseParameters) -> String {
    let names = &ids.parameters;
    let mut out = format!(
        "base inertial parameters from {} random states: rank {} of {}\n",
        ids.samples,
        ids.rank,
        names.len()
    );
    let list = |v: &[usize]| {
        v.iter()
            .map(|&k| names[k].as_str())
            .collect::<Vec<_>>()
            .join(", ")
    };
    if !ids.no_effect.is_empty() {
        let _ = writeln!(
            out,
            "  no effect on any torque ({}): {}",
            ids.no_effect.len(),
            list(&ids.no_effect)
        );
    }
    if !ids.regrouped.is_empty() {
        let _ = writeln!(
            out,
            "  cannot be told apart from earlier parameters ({}): a change of the first moves every \
             torque as the changes on the right would",
            ids.regrouped.len()
        );
        for r in &ids.regrouped {
            let rhs = combination("", &r.same_effect_as, names);
            let _ = writeln!(out, "    {} acts as {rhs}", names[r.parameter]);
        }
    }
    let _ = writeln!(
        out,
        "  base parameters ({}; the torques depend on these combinations only):",
        ids.base.len()
    );
    for b in &ids.base {
        let unit = crate::dynamics::spatial::PARAMETER_UNITS[b.parameter % 10];
        let _ = writeln!(
            out,
            "    {} = {} {unit}",
            combination(&names[b.parameter], &b.regrouped, names),
            number(b.value)
        );
    }
    out
}

/// The allowed inertial errors as text: one row per parameter, the combined value and the joint
/// that sets it.
pub fn allowed_inertial_text(a: &AllowedInertialErrors) -> String {
    let out = format!(
        "allowed inertial-parameter errors by {} for allowed torque errors {:?} (N m or N):\n",
        a.method.words(),
        a.allowed_torque
    );
    let mut rows = vec![
        ["parameter", "allowed |error|", "unit"]
            .map(String::from)
            .to_vec(),
    ];
    for (k, p) in a.parameters.iter().enumerate() {
        let v = a.combined[k]
            .value()
            .map_or("unconstrained".to_string(), |v| {
                crate::report::number::sci(v, 6)
            });
        rows.push(vec![p.clone(), v, a.units[k].to_string()]);
    }
    out + &table(&rows, 2)
}

fn allowed_value(v: Option<f64>) -> String {
    v.map_or("unconstrained".to_string(), |v| {
        crate::report::number::sci(v, 6)
    })
}

/// The allowed inertial errors of both methods as text: one row per parameter with its nominal
/// value, the allowed |error| by each method and the joint that sets it.
pub fn allowed_inertial_report_text(chain: &Chain, r: &AllowedInertialReport) -> String {
    let Some(first) = r.methods.first() else {
        return String::new();
    };
    let torques: Vec<String> = first
        .allowed_torque
        .iter()
        .enumerate()
        .map(|(i, t)| format!("{t} {}", torque_unit(chain, i)))
        .collect();
    let mut out = format!(
        "\nallowed inertial-parameter errors for allowed torque errors {} ({} parameters):\n",
        torques.join(", "),
        first.parameters.len()
    );
    out += &table(&allowed_inertial_rows(r), 2);
    let _ = writeln!(out, "  ({})", ALLOWED_INERTIAL_NOTE);
    if !r.left_out.is_empty() {
        let _ = writeln!(
            out,
            "  left out (nominal value 0 up to round-off, so no relative error): {}",
            r.left_out.join(", ")
        );
    }
    out
}

/// What the allowed inertial errors are (below their table).
pub(crate) const ALLOWED_INERTIAL_NOTE: &str = "first order, at this state; equal errors: every \
    parameter the same relative error (scale factors the nominal values); equal effects: every \
    parameter the same share of the torque error; each the smallest over the joints, 'set by' the \
    joint that binds";

/// The table of the allowed inertial errors: a header, then per parameter its name, nominal
/// value, per method the allowed |error| and the joint that sets it, and its unit.
pub(crate) fn allowed_inertial_rows(r: &AllowedInertialReport) -> Vec<Vec<String>> {
    let Some(first) = r.methods.first() else {
        return Vec::new();
    };
    let mut head = vec!["parameter".to_string(), "nominal".into()];
    for a in &r.methods {
        head.push(a.method.words().into());
        head.push("set by".into());
    }
    head.push("unit".into());
    let mut rows = vec![head];
    for (k, p) in first.parameters.iter().enumerate() {
        let mut row = vec![p.clone(), crate::report::number::sci(r.nominal[k], 6)];
        for a in &r.methods {
            row.push(allowed_value(a.combined[k].value()));
            row.push(
                AllowedInertialReport::binding_joint(a, k)
                    .map_or("-".into(), |i| r.joints[i].clone()),
            );
        }
        row.push(first.units[k].to_string());
        rows.push(row);
    }
    rows
}

/// The allowed inertial errors as JSON (SI): [`AllowedInertialReport::json`].
pub fn allowed_inertial_report_json(r: &AllowedInertialReport) -> Value {
    r.json()
}
