//! Row builders shared by the terminal summary, the single commands and the HTML report: the
//! display context of a chain ([`Ctx`]), aligned text tables, and the rows of every table (IK
//! branches, tolerances, certification, allocations, yields, conditioning). The summary and the
//! HTML differ only in markup.
//!
//! - here: the display context, number formats and the aligned text table.
//! - `rows`: the rows of the point, branch, allocation, yield, corner and trajectory tables.
//! - `conditioning`: the lines about the Jacobian's conditioning and near-singular warnings.
//! - `family`: the members of a continuous family of IK solutions that are shown.
//! - `motion`: the line about a timed trajectory (duration, largest tool speed and acceleration).

mod conditioning;
mod family;
mod motion;
mod rows;

use super::number::fixed;
use crate::analysis::Analysis;
use crate::tolerance::{Allowed, JointTolerance, Row};
use crate::units::{AngleUnit, DisplayUnits, LengthUnit};
use std::fmt::Write as _;

pub(crate) use conditioning::{
    conditioning_line, conditioning_line_of, path_conditioning_line, singular_warning,
};
pub(crate) use family::{
    FAMILY_ROWS, family_note, point_notes, point_picks, shortfall_text, spread,
};
pub(crate) use motion::timing_line;
pub(crate) use rows::{
    allocation_rows, branch_notes, branch_rows, branch_table_rows, certified_rows,
    certified_scaled_note, certified_text, corner_rows, labelled_branch_rows, listed_note,
    picked_branch_rows, sample_picks, sample_rows, tolerance_extremes, tolerance_rows, yield_rows,
};

/// Decimals of a length in the display unit (micrometre resolution).
pub fn length_decimals(u: &DisplayUnits) -> usize {
    match u.length {
        LengthUnit::M => 6,
        LengthUnit::Mm => 3,
    }
}

/// Decimals of an angle in the display unit.
pub fn angle_decimals(u: &DisplayUnits) -> usize {
    match u.angle {
        AngleUnit::Deg => 6,
        AngleUnit::Rad => 8,
    }
}

/// A joint value in display units with its decimals (tolerances get one more digit).
pub(crate) fn joint_text(u: &DisplayUnits, rotational: bool, v: f64, extra: usize) -> String {
    if rotational {
        fixed(u.angle(v), angle_decimals(u) + extra)
    } else {
        fixed(u.length(v), length_decimals(u) + extra)
    }
}

/// A length in the display unit with its decimals.
pub(crate) fn length_text(u: &DisplayUnits, v: f64) -> String {
    fixed(u.length(v), length_decimals(u))
}

/// Display context: the joints' names and kinds, and the display units.
pub(crate) struct Ctx {
    pub(crate) names: Vec<String>,
    pub(crate) u: DisplayUnits,
    pub(crate) rot: Vec<bool>,
}

impl Ctx {
    /// The context of a chain.
    pub(crate) fn of_chain(chain: &crate::Chain, u: DisplayUnits) -> Self {
        Self {
            names: chain.joints().iter().map(|j| j.name.clone()).collect(),
            u,
            rot: chain
                .joints()
                .iter()
                .map(|j| j.kind.is_rotational())
                .collect(),
        }
    }

    /// The number of joints.
    pub(crate) fn n(&self) -> usize {
        self.names.len()
    }

    pub(crate) fn joint_label(&self, j: usize) -> String {
        let unit = if self.rot[j] {
            self.u.angle_label()
        } else {
            self.u.length_label()
        };
        format!("{} [{unit}]", self.names[j])
    }

    pub(crate) fn q(&self, j: usize, v: f64) -> String {
        joint_text(&self.u, self.rot[j], v, 0)
    }

    pub(crate) fn tol(&self, j: usize, t: JointTolerance) -> String {
        match t {
            JointTolerance::Limited(v) => joint_text(&self.u, self.rot[j], v, 1),
            JointTolerance::Unconstrained => "unconstrained".to_string(),
        }
    }

    pub(crate) fn len(&self, v: f64) -> String {
        length_text(&self.u, v)
    }

    /// A point `(x, y, z)` in the display length unit (without the unit).
    pub(crate) fn point(&self, p: [f64; 3]) -> String {
        format!(
            "({}, {}, {})",
            self.len(p[0]),
            self.len(p[1]),
            self.len(p[2])
        )
    }

    pub(crate) fn lu(&self) -> &'static str {
        self.u.length_label()
    }

    /// A value of a limited row in display units: a length (m or mm) or an angle (deg or rad).
    pub(crate) fn row_value(&self, row: Row, v: f64) -> String {
        if row.is_angular() {
            fixed(self.u.angle(v), angle_decimals(&self.u))
        } else {
            self.len(v)
        }
    }

    /// The display unit of a row's values.
    pub(crate) fn row_unit(&self, row: Row) -> &'static str {
        if row.is_angular() {
            self.u.angle_label()
        } else {
            self.lu()
        }
    }

    /// `|dx| = 0.007500 m, |dy| = ..., |drz| = 0.050000 deg`: the allowed errors in display units.
    pub(crate) fn allowed_text(&self, allowed: &Allowed) -> String {
        allowed
            .iter()
            .map(|(r, v)| format!("|d{r}| = {} {}", self.row_value(r, v), self.row_unit(r)))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// An excess over a limit in SI units with the row's unit: `2.9e-6 m`, `1.2e-7 rad`.
pub(crate) fn excess_text(row: Row, v: f64) -> String {
    format!("{} {}", super::number::sci(v, 1), row.unit())
}

/// The first lines of `analyze`'s terminal summary, short or `--verbose`: the config, the robot
/// and its chain, the tool point (display units), the allowed errors and the settings' warnings.
pub(crate) fn summary_head(c: &Ctx, a: &Analysis, config_name: &str, out: &mut String) {
    use std::fmt::Write as _;
    let ch = &a.chain;
    let _ = writeln!(
        out,
        "chainacc analyze {config_name}\nrobot '{}' ({}), chain {} -> {}, tool point {} {} in {}",
        ch.robot,
        ch.types,
        ch.base_link,
        ch.tip_link,
        c.point(ch.tool_point),
        c.lu(),
        ch.tip_link
    );
    let _ = writeln!(out, "allowed {}", c.allowed_text(&a.allowed));
    for w in &a.warnings {
        let _ = writeln!(out, "  warning: {w}");
    }
}

/// "x, y, z" or "x, rz": the names of the limited rows.
pub(crate) fn row_names(rows: &[Row]) -> String {
    rows.iter().map(|r| r.name()).collect::<Vec<_>>().join(", ")
}

pub(crate) fn ctx(a: &Analysis) -> Ctx {
    Ctx {
        names: a.chain.joints.clone(),
        u: a.display,
        rot: a.chain.kinds.iter().map(|k| k.is_rotational()).collect(),
    }
}

/// Pads cells into aligned columns (right-aligned), each line indented by `indent` spaces.
pub fn table(rows: &[Vec<String>], indent: usize) -> String {
    let cols = rows.iter().map(|r| r.len()).max().unwrap_or(0);
    let widths: Vec<usize> = (0..cols)
        .map(|c| {
            rows.iter()
                .filter_map(|r| r.get(c))
                .map(|s| s.chars().count())
                .max()
                .unwrap_or(0)
        })
        .collect();
    let mut out = String::new();
    for r in rows {
        let line: Vec<String> = r
            .iter()
            .enumerate()
            .map(|(c, s)| format!("{s:>w$}", w = widths[c]))
            .collect();
        let _ = writeln!(out, "{}{}", " ".repeat(indent), line.join("  ").trim_end());
    }
    out
}

pub(crate) fn signs_text(s: &[i8]) -> String {
    s.iter()
        .map(|&v| if v > 0 { "+" } else { "-" })
        .collect::<Vec<_>>()
        .join(",")
}

/// The unit of a derivative of a row by the joints: `m/rad`, `rad/rad`, `m/m` or `m/unit` for a
/// chain that mixes joint kinds.
fn sum_unit(c: &Ctx, angular: bool) -> String {
    let per = if c.rot.iter().all(|&r| r) {
        "rad"
    } else if c.rot.iter().all(|&r| !r) {
        "m"
    } else {
        "unit"
    };
    format!("{}/{per}", if angular { "rad" } else { "m" })
}
