//! The turning values (eq. 58) of a trajectory's errors: the terminal lines and
//! `<name>_turning.csv` (formats [`crate::analysis::turning::Turning`] only).

use crate::analysis::result::TrajectoryAnalysis;
use crate::analysis::turning::{Extreme, Turning};
use crate::error::{Error, Result};
use std::fmt::Write;

fn at(e: &Extreme) -> String {
    match e.t {
        Some(t) => format!("sample {}, u = {:.3}, t = {t:.3} s", e.sample, e.u),
        None => format!("sample {}, u = {:.3}", e.sample, e.u),
    }
}

/// The terminal block: one line per quantity, max and min with where (SI units).
pub(crate) fn turning_text(t: &TrajectoryAnalysis) -> String {
    let mut out = String::new();
    if t.turning.is_empty() {
        return out;
    }
    let _ = writeln!(
        out,
        "Turning values of the errors along {} (eq. 58; first order, SI, base axes):",
        t.name
    );
    for r in &t.turning {
        let _ = writeln!(
            out,
            "  {:>15} ({:>7}): max {:>11.4e} at {}; min {:>11.4e} at {}",
            r.name,
            r.unit,
            r.max.value,
            at(&r.max),
            r.min.value,
            at(&r.min)
        );
    }
    out
}

/// `<name>_turning.csv`: `quantity, unit, extreme (max|min), value, sample, u, t_s`.
///
/// # Errors
/// [`Error::InvalidInput`] when the CSV cannot be written (not expected).
pub(crate) fn turning_csv(t: &TrajectoryAnalysis) -> Result<Vec<u8>> {
    let err = |e: csv::Error| Error::InvalidInput(format!("CSV: {e}"));
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(["quantity", "unit", "extreme", "value", "sample", "u", "t_s"])
        .map_err(err)?;
    for r in &t.turning {
        for (which, e) in [("max", &r.max), ("min", &r.min)] {
            w.write_record(row(r, which, e)).map_err(err)?;
        }
    }
    w.into_inner()
        .map_err(|e| Error::InvalidInput(format!("CSV: {e}")))
}

fn row(r: &Turning, which: &str, e: &Extreme) -> Vec<String> {
    vec![
        r.name.clone(),
        r.unit.to_string(),
        which.to_string(),
        format!("{:e}", e.value),
        e.sample.to_string(),
        format!("{}", e.u),
        e.t.map_or(String::new(), |t| format!("{t}")),
    ]
}

/// The SI unit of a joint's rate (`order` 1) or acceleration (2) error.
fn rate_unit(rot: bool, order: u8) -> &'static str {
    match (rot, order) {
        (true, 1) => "rad/s",
        (false, 1) => "m/s",
        (true, _) => "rad/s^2",
        (false, _) => "m/s^2",
    }
}

/// The terminal block of the inverse at velocity level: per level and rule, the smallest allowed
/// joint-rate (joint-acceleration) error of each joint along the path, and where.
pub(crate) fn rates_text(c: &crate::report::tables::Ctx, t: &TrajectoryAnalysis) -> String {
    use crate::errors::rate_inverse::Level;
    let mut out = String::new();
    if t.rate_minima.is_empty() {
        return out;
    }
    let allowed = |lv: Level| -> Option<String> {
        let s = t.samples.iter().find_map(|s| s.allowed_rates.as_ref())?;
        let list = match lv {
            Level::Velocity => &s.velocity,
            Level::Acceleration => &s.acceleration,
        };
        let r = list.first()?;
        Some(
            r.allowed
                .iter()
                .map(|(row, a)| format!("{row} {a:.4e}"))
                .collect::<Vec<_>>()
                .join(", "),
        )
    };
    let _ = writeln!(
        out,
        "Allowed joint-rate errors along {} (inverse at velocity level; joint values held at the \
         first method's all-axes tolerances of each sample, the other geometric errors at their \
         values; SI):",
        t.name
    );
    for r in &t.rate_minima {
        let order = if r.level == Level::Velocity { 1 } else { 2 };
        let what = if order == 1 { "rate" } else { "acceleration" };
        let _ = writeln!(
            out,
            "  {}, allowed {} errors {}; the smallest allowed joint-{what} error per joint:",
            r.method.title(),
            r.level.name(),
            allowed(r.level).unwrap_or_default()
        );
        for (j, m) in r.joints.iter().enumerate() {
            let name = c.names.get(j).map_or("?", String::as_str);
            let unit = rate_unit(c.rot.get(j).copied().unwrap_or(true), order);
            match m {
                Some(m) => {
                    let _ = writeln!(
                        out,
                        "    {name:>12}: {:.4e} {unit} at sample {}, u = {:.3}, t = {:.3} s",
                        m.value, m.sample, m.u, m.t
                    );
                }
                None => {
                    let _ = writeln!(out, "    {name:>12}: unconstrained");
                }
            }
        }
        if !r.failed_samples.is_empty() {
            let _ = writeln!(
                out,
                "    at {} sample(s) (first {}) the held errors alone use up an allowed {} \
                 error: no joint-{what} error is allowed there",
                r.failed_samples.len(),
                r.failed_samples[0],
                r.level.name()
            );
        }
    }
    out
}

/// `<name>_rates.csv`: per timed sample (`sample` its [`crate::analysis::Sample::index`]), level
/// and rule, the all-rows allowed joint-rate (or joint-acceleration) error of each joint (empty
/// when unconstrained, or when the rule could not be applied, with the reason in `note`), and the
/// joint value errors held. (A streamed trajectory's is written while it is analysed:
/// [`RatesRows`].)
///
/// # Errors
/// [`Error::InvalidInput`] when the CSV cannot be written (not expected).
pub(crate) fn rates_csv(c: &crate::report::tables::Ctx, t: &TrajectoryAnalysis) -> Result<Vec<u8>> {
    use crate::report::trajectory_csv::Rows as _;
    let rows = RatesRows::new(c);
    let mut out = rows.header()?;
    rows.rows(&t.samples, &mut out);
    Ok(out)
}

/// The lines of `<name>_rates.csv` (the only place that formats them, in memory or streamed).
pub(crate) struct RatesRows {
    /// The joints' names.
    names: Vec<String>,
}

impl RatesRows {
    /// The rows of a chain shown with `c`.
    pub(crate) fn new(c: &crate::report::tables::Ctx) -> Self {
        Self {
            names: c.names.clone(),
        }
    }
}

impl crate::report::trajectory_csv::Rows for RatesRows {
    fn header(&self) -> Result<Vec<u8>> {
        let err = |e: csv::Error| Error::InvalidInput(format!("CSV: {e}"));
        let mut w = csv::Writer::from_writer(Vec::new());
        let mut head: Vec<String> = ["sample", "u", "t_s", "level", "method"]
            .map(String::from)
            .to_vec();
        head.extend(self.names.iter().map(|n| format!("{n}_allowed")));
        head.extend(self.names.iter().map(|n| format!("{n}_held_q")));
        head.push("note".into());
        w.write_record(&head).map_err(err)?;
        w.into_inner()
            .map_err(|e| Error::InvalidInput(format!("CSV: {e}")))
    }

    /// Through the `csv` crate (a note may need quoting); writing into `out` cannot fail.
    fn rows(&self, samples: &[crate::analysis::Sample], out: &mut Vec<u8>) {
        use crate::errors::rate_inverse::Level;
        use crate::tolerance::Method;
        let mut w = csv::Writer::from_writer(out);
        for s in samples {
            let (Some(a), Some(m)) = (&s.allowed_rates, &s.motion) else {
                continue;
            };
            for level in [Level::Velocity, Level::Acceleration] {
                let list = match level {
                    Level::Velocity => &a.velocity,
                    Level::Acceleration => &a.acceleration,
                };
                for method in [Method::EqualErrors, Method::EqualEffects] {
                    let prefix = format!("{} {}:", level.name(), method.title());
                    let note = a.notes.iter().find(|n| n.starts_with(&prefix));
                    let tol = list.iter().find(|t| t.tolerances.method == method);
                    if tol.is_none() && note.is_none() {
                        continue;
                    }
                    let mut rec = vec![
                        s.index.to_string(),
                        format!("{}", s.u),
                        format!("{}", m.t),
                        level.name().to_string(),
                        method.name().to_string(),
                    ];
                    for j in 0..s.q.len() {
                        rec.push(
                            tol.and_then(|t| t.tolerances.combined[j].value())
                                .map_or(String::new(), |v| format!("{v:e}")),
                        );
                    }
                    rec.extend(a.held_q.iter().map(|v| format!("{v:e}")));
                    rec.push(note.cloned().unwrap_or_default());
                    // Into a Vec: no I/O error is possible.
                    let _ = w.write_record(&rec);
                }
            }
        }
        let _ = w.flush();
    }
}
