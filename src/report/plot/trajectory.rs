//! The two figures of a trajectory: the joint values along the path (the paper's Figs. 5-7,
//! [`joints_figure`]) and the allowed joint errors along the path (Figs. 8-10,
//! [`tolerances_figure`]), built as [`Figure`]s and rendered by [`trajectory_figures`] and
//! [`all_figures`].
//!
//! When revolute and prismatic joints mix, the prismatic joints are drawn dashed against a second
//! y axis on the right, labelled with its unit, and their legend entries say so.

use super::figure::{Dash, Figure, Panel, Rendered, SHARED_COLOR, Series, WIDTH, joint_color};
use crate::analysis::{Analysis, Sample, TrajectoryAnalysis};
use crate::error::Result;
use crate::tolerance::{JointTolerance, Method};
use rayon::prelude::*;

/// Height of the joint-values figure (px).
pub const JOINTS_HEIGHT: u32 = 650;
/// Height of the allowed-errors figure of one method (px): a 2 x 2 grid of panels x, y, z and all
/// axes at once.
pub const TOLERANCES_HEIGHT: u32 = 800;
/// Height of the allowed-errors figure of several methods (px): one row per axis x, y, z and all
/// axes, one column per method (the width grows by 500 px per method beyond two).
pub const TOLERANCES_METHODS_HEIGHT: u32 = 1250;

/// The two figures of one trajectory.
#[derive(Debug, Clone, PartialEq)]
pub struct TrajectoryFigures {
    /// The trajectory's name.
    pub name: String,
    /// Joint values against the path length (`<name>_joints`).
    pub joints: Rendered,
    /// Allowed joint errors against the path length (`<name>_tolerances`).
    pub tolerances: Rendered,
    /// For a timed trajectory: the tool's velocity and acceleration against time
    /// (`<name>_motion`, [`super::motion_figure`]).
    pub motion: Option<Rendered>,
}

/// The points of one curve: `(s, value)`, `None` for a gap.
type Points = Vec<(f64, Option<f64>)>;

/// A number with up to 6 decimals and no trailing zeros.
fn short(v: f64) -> String {
    use crate::report::number::{fixed, trimmed};
    trimmed(&fixed(v, 6))
}

/// The joint kinds present in the chain, revolute first: `(rotational, the joints of that kind)`.
/// The first is drawn against the left y axis, the second (if any) against the right one.
fn kinds(a: &Analysis) -> Vec<(bool, Vec<usize>)> {
    let rot: Vec<bool> = a.chain.kinds.iter().map(|k| k.is_rotational()).collect();
    [true, false]
        .into_iter()
        .map(|r| {
            (
                r,
                (0..rot.len()).filter(|&j| rot[j] == r).collect::<Vec<_>>(),
            )
        })
        .filter(|(_, js)| !js.is_empty())
        .collect()
}

/// One side of a panel: the joints of one kind, drawn against the left (`index` 0) or the right
/// (`index` 1) y axis.
#[derive(Clone, Copy)]
struct Side<'k> {
    index: usize,
    rotational: bool,
    joints: &'k [usize],
}

impl<'k> Side<'k> {
    /// The sides of [`kinds`], left first.
    fn all(kinds: &'k [(bool, Vec<usize>)]) -> impl Iterator<Item = Side<'k>> {
        kinds
            .iter()
            .enumerate()
            .map(|(index, (rotational, joints))| Side {
                index,
                rotational: *rotational,
                joints,
            })
    }

    fn right(self) -> bool {
        self.index == 1
    }

    /// Series against the right axis are dashed, so that a line is never hidden by one that
    /// happens to coincide with it on the other axis.
    fn dash(self) -> Dash {
        if self.right() {
            Dash::Dashed
        } else {
            Dash::Solid
        }
    }

    /// A series on this side; the legend text of one against the right axis says so.
    fn series(self, name: String, color: [u8; 3], dash: Dash, points: Points) -> Series {
        let name = if self.right() {
            format!("{name} (right axis)")
        } else {
            name
        };
        Series {
            name,
            color,
            dash,
            right_axis: self.right(),
            points,
        }
    }
}

fn unit_label(a: &Analysis, rotational: bool) -> &'static str {
    if rotational {
        a.display.angle_label()
    } else {
        a.display.length_label()
    }
}

fn to_display(a: &Analysis, rotational: bool, v: f64) -> f64 {
    if rotational {
        a.display.angle(v)
    } else {
        a.display.length(v)
    }
}

fn kind_name(rotational: bool) -> &'static str {
    if rotational {
        "revolute joints"
    } else {
        "prismatic joints"
    }
}

/// `value(sample)` at every sample of `t`, against the path length in display units.
fn along(a: &Analysis, t: &TrajectoryAnalysis, value: impl Fn(&Sample) -> Option<f64>) -> Points {
    t.samples
        .iter()
        .map(|s| (a.display.length(s.s), value(s)))
        .collect()
}

fn x_label(a: &Analysis, t: &TrajectoryAnalysis) -> String {
    format!("s along {} [{}]", t.name, a.display.length_label())
}

/// The joint values against the path length (the paper's Figs. 5-7): one line per joint. When
/// revolute and prismatic joints mix, the prismatic ones are drawn against the right axis.
pub fn joints_figure(a: &Analysis, t: &TrajectoryAnalysis) -> Figure {
    let kinds = kinds(a);
    let label = |rot: bool| format!("joint value [{}]", unit_label(a, rot));
    let mut series = Vec::new();
    for side in Side::all(&kinds) {
        for &j in side.joints {
            let points = along(a, t, |s| Some(to_display(a, side.rotational, s.q[j])));
            let name = a.chain.joints[j].clone();
            series.push(side.series(name, joint_color(j), side.dash(), points));
        }
    }
    Figure {
        title: format!(
            "{}: joint values along the path ({}, {} samples)",
            t.name, t.kind, t.samples_total
        ),
        x_label: x_label(a, t),
        width: WIDTH,
        height: JOINTS_HEIGHT,
        columns: 1,
        panels: vec![Panel {
            title: String::new(),
            y_label: label(kinds[0].0),
            y2_label: kinds.get(1).map(|k| label(k.0)),
            y_from_zero: false,
            note: None,
            series,
            markers: Vec::new(),
            categories: Vec::new(),
        }],
    }
}

/// The note of a panel naming the joints unconstrained along the whole path, and those
/// unconstrained at some samples (where their lines have gaps).
fn unconstrained_note(everywhere: &[String], somewhere: &[String]) -> Option<String> {
    let mut parts = Vec::new();
    if !everywhere.is_empty() {
        parts.push(format!(
            "unconstrained (any error): {}",
            everywhere.join(", ")
        ));
    }
    if !somewhere.is_empty() {
        parts.push(format!("gaps = unconstrained: {}", somewhere.join(", ")));
    }
    (!parts.is_empty()).then(|| parts.join("\n"))
}

/// Whether every series of `group` has the same values (and gaps) at every sample.
fn all_equal(group: &[Points]) -> bool {
    let first = &group[0];
    group[1..].iter().all(|g| {
        g.iter().zip(first).all(|(a, b)| match (a.1, b.1) {
            (Some(x), Some(y)) => (x - y).abs() <= 1e-9 * x.abs().max(y.abs()),
            (None, None) => true,
            _ => false,
        })
    })
}

/// The curves of the joints `js` (one `values` entry each): one black line named `shared()` when
/// there are several and they coincide along the whole path, else one line per joint named
/// `each(j)` in the joint's colour. `push` receives `(name, colour, points)`.
fn shared_or_each(
    js: &[usize],
    values: Vec<Points>,
    shared: impl FnOnce() -> String,
    each: impl Fn(usize) -> String,
    mut push: impl FnMut(String, [u8; 3], Points),
) {
    if js.len() > 1 && all_equal(&values) {
        push(shared(), SHARED_COLOR, values[0].clone());
    } else {
        for (&j, v) in js.iter().zip(values) {
            push(each(j), joint_color(j), v);
        }
    }
}

/// The curves of a panel of the allowed-errors figure, and the joints its note names.
#[derive(Default)]
struct Lines {
    series: Vec<Series>,
    /// Joints (or shared lines) unconstrained along the whole path.
    unconstrained: Vec<String>,
    /// Joints (or shared lines) unconstrained at some samples.
    gaps: Vec<String>,
}

/// One panel of the allowed-errors figure: row `axis` of the allowed errors, or all rows at once
/// when `axis` is the number of rows, of method `mi`.
#[derive(Clone, Copy)]
struct TolerancePanel<'a> {
    a: &'a Analysis,
    t: &'a TrajectoryAnalysis,
    axis: usize,
    mi: usize,
}

impl TolerancePanel<'_> {
    /// Whether the panel shows one row (else all rows at once).
    fn one_row(self) -> bool {
        self.axis < self.a.allowed_rows.len()
    }

    fn title(self) -> String {
        let a = self.a;
        let title = if self.one_row() {
            let (r, v) = (a.allowed_rows[self.axis], a.allowed.values()[self.axis]);
            let (v, unit) = if r.is_angular() {
                (a.display.angle(v), a.display.angle_label())
            } else {
                (a.display.length(v), a.display.length_label())
            };
            format!("{r}: |d{r}| = {} {unit}", short(v))
        } else {
            "all axes at once".to_string()
        };
        if a.methods.len() > 1 {
            format!("{}, {title}", a.methods[self.mi].words())
        } else {
            title
        }
    }

    fn panel(self, kinds: &[(bool, Vec<usize>)]) -> Panel {
        let label = |rot: bool| format!("allowed error [{}]", unit_label(self.a, rot));
        let mut lines = Lines::default();
        for side in Side::all(kinds) {
            self.allowed_lines(side, &mut lines);
            if self.certified_shown() {
                self.certified_lines(side, &mut lines);
            }
        }
        let note = [
            unconstrained_note(&lines.unconstrained, &lines.gaps),
            self.scaled_note(),
        ]
        .into_iter()
        .flatten()
        .collect::<Vec<_>>();
        Panel {
            title: self.title(),
            y_label: label(kinds[0].0),
            y2_label: kinds.get(1).map(|k| label(k.0)),
            y_from_zero: true,
            note: (!note.is_empty()).then(|| note.join("\n")),
            series: lines.series,
            markers: Vec::new(),
            categories: Vec::new(),
        }
    }

    /// In the all-axes panel, when the certified (dotted) values can sit above the first-order
    /// ones because the all-axes allocation is not binding (equal effects): why.
    fn scaled_note(self) -> Option<String> {
        if self.one_row() || !self.certified_shown() {
            return None;
        }
        let largest = self
            .t
            .samples
            .iter()
            .filter_map(|s| {
                s.certified
                    .get(self.mi)?
                    .as_ref()
                    .map(|c| c.all.first_order)
            })
            .filter(|v| v.is_finite())
            .fold(1.0f64, f64::max);
        (largest > 1.0 + 1e-6).then(|| {
            format!(
                "dotted above solid: these errors are not\nbinding (first order allows x{largest:.2})"
            )
        })
    }

    /// `value(sample)` at every sample of the path, against the path length.
    fn along(self, value: impl Fn(&Sample) -> Option<f64>) -> Points {
        along(self.a, self.t, value)
    }

    /// The allowed error of joint `j` along the path.
    fn allowed(self, rotational: bool, j: usize) -> Points {
        self.along(|s| {
            let tol = &s.tolerances[self.mi];
            let v: JointTolerance = if self.one_row() {
                tol.axes[self.axis].joints[j]
            } else {
                tol.combined[j]
            };
            v.value().map(|v| to_display(self.a, rotational, v))
        })
    }

    /// The allowed errors of one side's joints, solid (dashed on the right axis).
    fn allowed_lines(self, side: Side, lines: &mut Lines) {
        let js = side.joints;
        let values = js
            .iter()
            .map(|&j| self.allowed(side.rotational, j))
            .collect();
        let shared = || {
            if js.len() <= 4 {
                js.iter()
                    .map(|&j| self.a.chain.joints[j].as_str())
                    .collect::<Vec<_>>()
                    .join(" = ")
            } else {
                format!("all {} {}", js.len(), kind_name(side.rotational))
            }
        };
        let each = |j: usize| self.a.chain.joints[j].clone();
        shared_or_each(js, values, shared, each, |name, color, points| {
            if points.iter().all(|p| p.1.is_none()) {
                lines.unconstrained.push(name.clone());
            } else if points.iter().any(|p| p.1.is_none()) {
                lines.gaps.push(name.clone());
            }
            lines
                .series
                .push(side.series(name, color, side.dash(), points));
        });
    }

    /// With certification, the tolerances that hold over the whole box are drawn dotted: they
    /// scale the all-axes allocation, so they belong in the all-axes panel, and in the per-axis
    /// panels only where every axis shares that shape (equal errors).
    fn certified_shown(self) -> bool {
        let same_shape = !self.one_row() || self.a.methods[self.mi] == Method::EqualErrors;
        same_shape
            && self
                .t
                .samples
                .iter()
                .all(|s| s.certified.get(self.mi).is_some_and(|c| c.is_some()))
    }

    /// The certified tolerance of joint `j` along the path (only when [`Self::certified_shown`]).
    fn certified(self, rotational: bool, j: usize) -> Points {
        self.along(|s| {
            let c = s.certified[self.mi].as_ref().expect("certified_shown");
            let scale = if self.one_row() {
                c.axes[self.axis].sampled
            } else {
                c.all.sampled
            };
            (scale * c.shape[j])
                .is_finite()
                .then(|| to_display(self.a, rotational, scale * c.shape[j]))
        })
    }

    /// The certified tolerances of one side's joints, dotted.
    fn certified_lines(self, side: Side, lines: &mut Lines) {
        let js = side.joints;
        let values = js
            .iter()
            .map(|&j| self.certified(side.rotational, j))
            .collect();
        let shared = || "whole box (certified)".to_string();
        let each = |j: usize| format!("{}, whole box", self.a.chain.joints[j]);
        shared_or_each(js, values, shared, each, |name, color, points| {
            lines
                .series
                .push(side.series(name, color, Dash::Dotted, points));
        });
    }
}

/// The methods of `a` in words for a title: "A", "A and B", "A, B and C".
fn methods_words(a: &Analysis) -> String {
    let methods = a
        .methods
        .iter()
        .map(|&m| m.short_title())
        .collect::<Vec<_>>();
    match methods.split_last() {
        Some((last, rest)) if !rest.is_empty() => format!("{} and {last}", rest.join(", ")),
        _ => methods.join(""),
    }
}

/// The allowed joint errors against the path length (the paper's Figs. 8-10): one panel per axis
/// x, y, z and all axes at once, and per method (one column each); one line per joint (the
/// joints' colours of [`joints_figure`]). Joints whose errors coincide along the whole path (equal
/// errors without scale factors) share one black line. An unconstrained error is a gap, and a
/// joint unconstrained anywhere along the path is named in the panel's note.
pub fn tolerances_figure(a: &Analysis, t: &TrajectoryAnalysis) -> Figure {
    let kinds = kinds(a);
    let m = a.methods.len();
    let rows = a.allowed_rows.len();
    let panel = |axis: usize, mi: usize| TolerancePanel { a, t, axis, mi }.panel(&kinds);
    // Four panels (x, y, z, all) fill the sizes below; more rows add height in proportion.
    let grid_rows = (rows + 1).div_ceil(2) as u32;
    let (panels, columns, width, height) = if m == 1 {
        let p = (0..=rows).map(|axis| panel(axis, 0)).collect();
        (p, 2, WIDTH, TOLERANCES_HEIGHT * grid_rows.max(2) / 2)
    } else {
        let p = (0..=rows)
            .flat_map(|axis| (0..m).map(move |mi| (axis, mi)))
            .map(|(axis, mi)| panel(axis, mi))
            .collect();
        let width = WIDTH.max(500 * m as u32);
        let height = TOLERANCES_METHODS_HEIGHT * (rows as u32 + 1).max(4) / 4;
        (p, m, width, height)
    };
    Figure {
        title: format!("{}: allowed joint errors by {}", t.name, methods_words(a)),
        x_label: x_label(a, t),
        width,
        height,
        columns,
        panels,
    }
}

/// The figures of one trajectory, rendered: joints and tolerances, and motion when it is timed.
///
/// # Errors
/// If drawing fails.
pub fn trajectory_figures(a: &Analysis, t: &TrajectoryAnalysis) -> Result<TrajectoryFigures> {
    Ok(TrajectoryFigures {
        name: t.name.clone(),
        joints: joints_figure(a, t).render()?,
        tolerances: tolerances_figure(a, t).render()?,
        motion: super::motion::motion_figure(a, t)
            .map(|f| f.render())
            .transpose()?,
    })
}

/// The figures of every trajectory of `a`, in order (rendered in parallel).
///
/// # Errors
/// If drawing fails.
pub fn all_figures(a: &Analysis) -> Result<Vec<TrajectoryFigures>> {
    a.trajectories
        .par_iter()
        .map(|t| trajectory_figures(a, t))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::short;

    #[test]
    fn short_numbers() {
        assert_eq!(short(0.0075), "0.0075");
        assert_eq!(short(7.5), "7.5");
    }
}
