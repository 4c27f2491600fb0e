//! The data of a figure: a [`Figure`] is a grid of [`Panel`]s sharing one x axis, each a list of
//! named [`Series`] drawn in a [`Dash`] style and a colour ([`joint_color`]) and of point
//! [`Marker`]s (the turning values, eq. 58: a maximum as an upward triangle, a minimum as a
//! downward one); [`Rendered`] is what [`Figure::render`] makes of it. Nothing here draws.

use crate::analysis::turning::Turning;

/// Line colours per joint (Okabe-Ito, readable by colour-blind readers), then repeated darker.
const PALETTE: [[u8; 3]; 7] = [
    [0, 114, 178],   // blue
    [213, 94, 0],    // vermillion
    [0, 158, 115],   // bluish green
    [204, 121, 167], // reddish purple
    [230, 159, 0],   // orange
    [86, 180, 233],  // sky blue
    [120, 120, 120], // grey
];

/// Width of every figure (px), for up to two methods side by side.
pub const WIDTH: u32 = 1000;

/// The colour of a line that stands for several joints at once.
pub const SHARED_COLOR: [u8; 3] = [0, 0, 0];

/// The colour of joint `j` (the same in every figure).
pub fn joint_color(j: usize) -> [u8; 3] {
    let c = PALETTE[j % PALETTE.len()];
    if (j / PALETTE.len()) % 2 == 1 {
        c.map(|v| v / 2)
    } else {
        c
    }
}

/// How a line is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dash {
    /// A solid line.
    Solid,
    /// Long dashes.
    Dashed,
    /// Short dashes.
    Dotted,
    /// Not a line but a filled bar: the points outline the shape, filled with the colour (its
    /// legend entry is a filled box).
    Bar,
}

impl Dash {
    /// `(on, off)` in px, or `None` for solid.
    pub(super) fn pattern(self) -> Option<(i32, i32)> {
        match self {
            Dash::Solid | Dash::Bar => None,
            Dash::Dashed => Some((14, 8)),
            Dash::Dotted => Some((4, 6)),
        }
    }
}

/// One named curve. Points are `(x, y)`; `y = None` is a gap.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// The legend text; series with the same name in several panels share one legend entry.
    pub name: String,
    /// RGB colour.
    pub color: [u8; 3],
    /// Line style.
    pub dash: Dash,
    /// Drawn against the panel's right y axis ([`Panel::y2_label`]).
    pub right_axis: bool,
    /// The points, in x order.
    pub points: Vec<(f64, Option<f64>)>,
}

/// The symbol of a [`Marker`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum MarkerShape {
    /// A filled triangle pointing up: a maximum.
    Max,
    /// A filled triangle pointing down: a minimum.
    Min,
}

impl MarkerShape {
    /// The legend text that explains the symbol.
    pub fn legend(self) -> &'static str {
        match self {
            MarkerShape::Max => "maximum (turning value, eq. 58)",
            MarkerShape::Min => "minimum (turning value, eq. 58)",
        }
    }
}

/// A marked point of a panel, e.g. where a curve takes its largest value.
///
/// The marker is centred on `(x, y)` in the panel's axes (the same units as its series): the
/// centre of the triangle's bounding box is that point. Every shape used in a figure gets one
/// legend entry ([`MarkerShape::legend`]), after the series' entries.
#[derive(Debug, Clone, PartialEq)]
pub struct Marker {
    /// x, in the figure's x units.
    pub x: f64,
    /// y, in the panel's y units (of the right axis when `right_axis`).
    pub y: f64,
    /// The symbol.
    pub shape: MarkerShape,
    /// The fill colour (RGB); the outline is black.
    pub color: [u8; 3],
    /// Against the panel's right y axis.
    pub right_axis: bool,
    /// A short text drawn beside the symbol (e.g. the quantity's name), if any.
    pub label: Option<String>,
}

/// The two markers of a quantity's turning values (eq. 58), maximum then minimum, taken from the
/// very [`Turning`] the CSV and the JSON report: at `x(sample)` (the figure's x value of the
/// extreme's sample) and `y(value)` (the value in the panel's display unit).
pub fn turning_markers(
    r: &Turning,
    color: [u8; 3],
    x: impl Fn(usize) -> f64,
    y: impl Fn(f64) -> f64,
) -> [Marker; 2] {
    let at = |e: &crate::analysis::turning::Extreme, shape| Marker {
        x: x(e.sample),
        y: y(e.value),
        shape,
        color,
        right_axis: false,
        label: None,
    };
    [at(&r.max, MarkerShape::Max), at(&r.min, MarkerShape::Min)]
}

/// One panel: a set of axes with its curves.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Panel {
    /// Caption above the panel (may be empty).
    pub title: String,
    /// The left y-axis label, with its unit.
    pub y_label: String,
    /// The right y-axis label, for series with `right_axis`.
    pub y2_label: Option<String>,
    /// Start the y axes at zero (for magnitudes such as allowed errors).
    pub y_from_zero: bool,
    /// Lines of text in the panel's top left corner, above the curves (e.g. which series are
    /// unconstrained); `\n` separates lines.
    pub note: Option<String>,
    /// The curves.
    pub series: Vec<Series>,
    /// Marked points, drawn over the curves (non-finite ones are skipped).
    pub markers: Vec<Marker>,
    /// For a bar chart: the names of the x positions 1, 2, ..., n, written under the bars in
    /// place of numbers (each panel its own, e.g. the parameters of a Pareto chart, largest
    /// first); empty for a numeric x axis.
    pub categories: Vec<String>,
}

/// A figure: panels in a grid sharing the x axis, a title above and a legend below.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// The title.
    pub title: String,
    /// The x-axis label, with its unit (shown under the bottom row of panels).
    pub x_label: String,
    /// Size in px.
    pub width: u32,
    /// Size in px.
    pub height: u32,
    /// Panels per row.
    pub columns: usize,
    /// The panels, row by row.
    pub panels: Vec<Panel>,
}

/// A rendered figure.
#[derive(Debug, Clone, PartialEq)]
pub struct Rendered {
    /// The figure's title (for captions and alternative texts).
    pub title: String,
    /// Size in px.
    pub width: u32,
    /// Size in px.
    pub height: u32,
    /// The PNG file.
    pub png: Vec<u8>,
    /// The SVG document (no XML declaration, so that it can also be inlined in HTML).
    pub svg: String,
}

impl Figure {
    /// The x range shared by all panels: half a position beyond the first and the last
    /// category of a bar chart, else the series' x values.
    pub(super) fn x_range(&self) -> (f64, f64) {
        let categories = self.panels.iter().map(|p| p.categories.len()).max();
        if let Some(n) = categories.filter(|&n| n > 0) {
            return (0.5, n as f64 + 0.5);
        }
        let xs = self
            .panels
            .iter()
            .flat_map(|p| &p.series)
            .flat_map(|s| &s.points)
            .map(|p| p.0)
            .filter(|x| x.is_finite());
        let (lo, hi) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
        if !(lo.is_finite() && hi.is_finite()) {
            (0.0, 1.0)
        } else if hi - lo <= 1e-12 * hi.abs().max(1.0) {
            (lo - 0.5, hi + 0.5)
        } else {
            (lo, hi)
        }
    }

    /// The legend entries: one per distinct series name, in order of appearance, then one per
    /// marker shape used (maximum before minimum).
    pub(super) fn legend(&self) -> Vec<LegendEntry<'_>> {
        let mut seen = std::collections::HashSet::new();
        let mut out: Vec<LegendEntry> = self
            .panels
            .iter()
            .flat_map(|p| &p.series)
            .filter(|s| seen.insert(s.name.as_str()))
            .map(LegendEntry::Line)
            .collect();
        for shape in [MarkerShape::Max, MarkerShape::Min] {
            let used = self
                .panels
                .iter()
                .flat_map(|p| &p.markers)
                .any(|m| m.shape == shape);
            if used {
                out.push(LegendEntry::Marker(shape));
            }
        }
        out
    }
}

/// One entry of a figure's legend: a series' line sample, or a marker symbol.
#[derive(Debug, Clone, Copy)]
pub(super) enum LegendEntry<'a> {
    /// A series (its name, colour and dash).
    Line(&'a Series),
    /// A marker shape (drawn in dark grey, with [`MarkerShape::legend`]).
    Marker(MarkerShape),
}

impl LegendEntry<'_> {
    /// The entry's text.
    pub(super) fn text(&self) -> &str {
        match self {
            LegendEntry::Line(s) => &s.name,
            LegendEntry::Marker(m) => m.legend(),
        }
    }
}
