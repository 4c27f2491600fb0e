//! The velocity and acceleration errors of `chainacc errors --vel` (text and JSON), and the
//! per-sample ones of a timed trajectory (`<name>_motion_errors.csv`, [`trajectory_csv`]):
//! formats [`MotionErrors`] and [`crate::analysis::trajectory_errors::SampleMotionErrors`] only.

use super::errors::ErrorUnits;
use super::tables::table;
use crate::analysis::motion_errors::{LevelErrors, MotionErrors, Part};
use crate::analysis::trajectory_errors::SampleMotionErrors;
use crate::errors::rate_inverse::RateTolerances;
use crate::model::Chain;
use serde_json::{Value, json};
use std::fmt::Write;

fn g(v: f64) -> String {
    super::number::sci(v, 4)
}

fn part_cells(what: &str, p: &Part) -> Vec<String> {
    let [ln, an] = p.norms();
    let mut row = vec![what.to_string()];
    row.extend(p.linear.iter().map(|v| g(*v)));
    row.push(g(ln));
    row.extend(p.angular.iter().map(|v| g(*v)));
    row.push(g(an));
    row
}

fn level_rows(l: &LevelErrors, lin: &str, ang: &str) -> Vec<Vec<String>> {
    let mut header = vec![String::new()];
    for a in ["x", "y", "z"] {
        header.push(format!("{lin}_{a}"));
    }
    header.push(format!("|{lin}|"));
    for a in ["x", "y", "z"] {
        header.push(format!("{ang}_{a}"));
    }
    header.push(format!("|{ang}|"));
    vec![
        header,
        part_cells("nominal", &l.nominal),
        part_cells("linear error", &l.linear_error),
        part_cells("exact error", &l.exact_error),
        part_cells("worst case", &l.worst_case),
        part_cells("RSS", &l.rss),
    ]
}

fn tolerance_rows(chain: &Chain, t: &[RateTolerances], unit: [&str; 2]) -> Vec<Vec<String>> {
    let mut rows = vec![{
        let mut h = vec!["joint".to_string(), "unit".to_string()];
        h.extend(t.iter().map(|x| x.tolerances.method.title().to_string()));
        h
    }];
    for (c, j) in chain.joints().iter().enumerate() {
        let mut r = vec![
            j.name.clone(),
            if j.kind.is_rotational() {
                unit[1]
            } else {
                unit[0]
            }
            .to_string(),
        ];
        r.extend(t.iter().map(|x| match x.tolerances.combined[c].value() {
            Some(v) => g(v),
            None => "unconstrained".into(),
        }));
        rows.push(r);
    }
    rows
}

/// The text block of the motion errors.
pub fn motion_text(chain: &Chain, _u: ErrorUnits, m: &MotionErrors) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "Velocity of the tool [v; w] (m/s, rad/s; base axes; eq. 57), {} error parameters:",
        m.motion_parameters.len()
    );
    out.push_str(&table(&level_rows(&m.velocity, "v", "w"), 2));
    let _ = writeln!(
        out,
        "\nAcceleration of the tool [a; alpha] (m/s^2, rad/s^2; a = d2p/dt2 of the tool point):"
    );
    out.push_str(&table(&level_rows(&m.acceleration, "a", "alpha"), 2));
    let _ = writeln!(
        out,
        "  (error = actual - nominal at the same instant, the actual chain driven by q + dq, \
         qd + dqd, qdd + dqdd; worst case = sum_j |E_ij| |e_j|)"
    );
    for (what, t, unit) in [
        ("joint-rate", &m.allowed_rates, ["m/s", "rad/s"]),
        (
            "joint-acceleration",
            &m.allowed_accelerations,
            ["m/s^2", "rad/s^2"],
        ),
    ] {
        if let Some(first) = t.first() {
            let limits: Vec<String> = first
                .allowed
                .iter()
                .zip(&first.held)
                .map(|((r, a), h)| format!("{r} {} (held errors use {})", g(*a), g(*h)))
                .collect();
            let _ = writeln!(
                out,
                "\nAllowed {what} errors for the allowed {} errors {} (the file's other errors held):",
                first.level.name(),
                limits.join(", ")
            );
            out.push_str(&table(&tolerance_rows(chain, t, unit), 2));
        }
    }
    for n in &m.notes {
        let _ = writeln!(out, "  note: {n}");
    }
    out
}

/// Adds the motion errors to the JSON of `chainacc errors`: `velocity` and `acceleration`
/// (`nominal`, `linear_error`, `worst_case`, `exact_error`, `rss`, each with `linear` and
/// `angular`), `motion_parameters`, `motion_transfer` (12 rows), `qd`, `qdd`, `rate_errors`, and
/// with allowed errors `allowed_rates` / `allowed_accelerations`.
pub fn extend_json(v: &mut Value, m: &MotionErrors) {
    let Value::Object(o) = v else { return };
    if let Value::Object(r) = serde_json::to_value(m).unwrap_or(Value::Null) {
        for (k, x) in r {
            o.insert(k, x);
        }
    }
    o.insert(
        "motion_conventions".into(),
        json!("SI (m/s, rad/s, m/s^2, rad/s^2), base axes; velocity [v; w] of the tool point and frame, acceleration [a; alpha] with a = d2p/dt2 of the tool point; error = actual - nominal; motion_transfer rows v_x, v_y, v_z, w_x, w_y, w_z, a_x, a_y, a_z, alpha_x, alpha_y, alpha_z"),
    );
}

/// `<name>_motion_errors.csv` of a timed trajectory with geometric errors (SI, base axes): per
/// timed sample `sample` (its [`crate::analysis::Sample::index`]), `u`, `t_s`, then for the
/// velocity error `dvx .. dwz` and the acceleration error `dax .. dalphaz` three groups each:
/// `linear_` (first order, signed, `E_va e`), `worstcase_` (`sum_j |E_ij| |e_j|`) and `rss_`
/// (`sqrt(sum_j (E_ij e_j)^2)`), named `<group>_<component>_<unit>`. `None` when no sample has
/// motion errors. (A streamed trajectory's is written while it is analysed:
/// [`MotionErrorRows`].)
///
/// # Errors
/// [`crate::Error::InvalidInput`] when the CSV cannot be written (not expected).
pub fn trajectory_csv(
    t: &crate::analysis::TrajectoryAnalysis,
) -> crate::error::Result<Option<Vec<u8>>> {
    use super::trajectory_csv::Rows as _;
    if t.samples.iter().all(|s| s.motion_errors.is_none()) {
        return Ok(None);
    }
    let mut out = MotionErrorRows.header()?;
    MotionErrorRows.rows(&t.samples, &mut out);
    Ok(Some(out))
}

/// The groups of `<name>_motion_errors.csv`: name, level, units and the part they show.
type Pick = fn(&SampleMotionErrors) -> &Part;
const GROUPS: [(&str, &str, [&str; 2], Pick); 6] = [
    ("linear", "dv", ["m/s", "rad/s"], |m| &m.velocity),
    ("worstcase", "dv", ["m/s", "rad/s"], |m| {
        &m.velocity_worst_case
    }),
    ("rss", "dv", ["m/s", "rad/s"], |m| &m.velocity_rss),
    ("linear", "da", ["m/s^2", "rad/s^2"], |m| &m.acceleration),
    ("worstcase", "da", ["m/s^2", "rad/s^2"], |m| {
        &m.acceleration_worst_case
    }),
    ("rss", "da", ["m/s^2", "rad/s^2"], |m| &m.acceleration_rss),
];

/// The lines of `<name>_motion_errors.csv`, one per timed sample with motion errors (the only
/// place that formats them, in memory or streamed).
pub(crate) struct MotionErrorRows;

impl super::trajectory_csv::Rows for MotionErrorRows {
    fn header(&self) -> crate::error::Result<Vec<u8>> {
        let err = |e: csv::Error| crate::Error::InvalidInput(format!("CSV: {e}"));
        let mut w = csv::Writer::from_writer(Vec::new());
        let mut h = vec!["sample".to_string(), "u".into(), "t_s".into()];
        for (group, level, [lu, au], _) in &GROUPS {
            let angular = if *level == "dv" { "dw" } else { "dalpha" };
            h.extend(["x", "y", "z"].map(|a| format!("{group}_{level}{a}_{lu}")));
            h.extend(["x", "y", "z"].map(|a| format!("{group}_{angular}{a}_{au}")));
        }
        w.write_record(&h).map_err(err)?;
        w.into_inner()
            .map_err(|e| crate::Error::InvalidInput(format!("CSV: {e}")))
    }

    /// Numbers only (never quoted: the text the `csv` crate writes).
    fn rows(&self, samples: &[crate::analysis::Sample], out: &mut Vec<u8>) {
        for s in samples {
            let (Some(m), Some(e)) = (&s.motion, &s.motion_errors) else {
                continue;
            };
            let mut r = super::trajectory_csv::Cells::new(out);
            r.put(format_args!("{}", s.index));
            r.put(format_args!("{}", s.u));
            r.put(format_args!("{}", m.t));
            for (_, _, _, pick) in &GROUPS {
                let p = pick(e);
                for v in p.linear.iter().chain(&p.angular) {
                    r.put(format_args!("{v:e}"));
                }
            }
            out.push(b'\n');
        }
    }
}
