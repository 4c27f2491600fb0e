//! Drawing one [`Panel`] in its cell of the grid: the y range of each side, room for the tick
//! and axis labels, the mesh and the axes (a second y axis on the right when some series use it),
//! the curves with their gaps, the markers over them, and the note in the top left corner.

use super::figure::{Dash, Marker, MarkerShape, Panel, Series};
use super::style::{
    CAPTION_SIZE, DESC_SIZE, DrawOut, DrawResult, LABEL_SIZE, LINE_WIDTH, NOTE_SIZE, Px, font, rgb,
};
use plotters::chart::DualCoordChartContext;
use plotters::coord::Shift;
use plotters::coord::cartesian::Cartesian2d;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

type Coords = Cartesian2d<RangedCoordf64, RangedCoordf64>;
/// A panel's chart: the left y axis, and the right one as the secondary coordinates.
type Chart<'a, DB> = DualCoordChartContext<'a, DB, Coords, Coords>;

/// One axis of a panel: its range and the decimals of its tick labels.
#[derive(Clone, Copy)]
struct Axis {
    lo: f64,
    hi: f64,
    decimals: usize,
}

impl Axis {
    fn new((lo, hi): (f64, f64)) -> Self {
        Axis {
            lo,
            hi,
            decimals: decimals(hi - lo),
        }
    }

    /// The tick label of `v`.
    fn label(&self, v: &f64) -> String {
        tick(*v, self.decimals, self.hi - self.lo)
    }
}

/// The three axes of a panel: x, the left y axis and the right one.
struct Axes {
    x: Axis,
    y: Axis,
    z: Axis,
}

/// The room a panel's labels take and how many tick labels fit (px, scaled).
struct Layout {
    /// Some series is drawn against a right y axis, or the panel labels one.
    two_axes: bool,
    left_area: i32,
    right_area: i32,
    x_area: i32,
    x_labels: usize,
    y_labels: usize,
}

/// Decimals for tick labels on an axis spanning `range`.
fn decimals(range: f64) -> usize {
    if !(range.is_finite() && range > 0.0) {
        return 2;
    }
    (-(range / 10.0).log10().floor()).clamp(0.0, 9.0) as usize
}

fn tick(v: f64, d: usize, range: f64) -> String {
    // No "-0.00" for a tick at zero.
    let v = if v.abs() < range * 1e-9 { 0.0 } else { v };
    format!("{v:.d$}")
}

/// The y range of the series on one side of a panel.
fn y_range(p: &Panel, right: bool) -> (f64, f64) {
    let (lo, hi) = p
        .series
        .iter()
        .filter(|s| s.right_axis == right)
        .flat_map(|s| &s.points)
        .filter_map(|p| p.1)
        .filter(|y| y.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| {
            (a.min(y), b.max(y))
        });
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.0, 1.0);
    }
    // Room above the curves for the note, so that it covers none.
    let lines = p.note.as_ref().map_or(0, |n| n.lines().count());
    let top = 0.06 + 0.13 * lines as f64;
    if p.y_from_zero && lo >= 0.0 {
        return (0.0, if hi > 0.0 { hi * (1.06 + top) } else { 1.0 });
    }
    let span = hi - lo;
    if span <= 1e-9 * hi.abs().max(lo.abs()).max(1e-12) {
        let pad = (hi.abs() * 0.05).max(1e-6);
        (lo - pad, hi + pad * (1.0 + 10.0 * top))
    } else {
        (lo - 0.06 * span, hi + top * span)
    }
}

/// Draws `panel` in `cell` over the shared x range, with the x-axis label when it is in the
/// bottom row.
pub(super) fn draw_panel<DB: DrawingBackend>(
    cell: &DrawingArea<DB, Shift>,
    panel: &Panel,
    x_range: (f64, f64),
    x_label: Option<&str>,
    px: Px,
) -> DrawResult<DB> {
    let axes = Axes {
        x: Axis::new(x_range),
        y: Axis::new(y_range(panel, false)),
        z: Axis::new(y_range(panel, true)),
    };
    let layout = layout(cell, panel, &axes, x_label.is_some(), px.k)?;
    let mut chart = build_chart(cell, panel, &layout, &axes, px.k)?;
    draw_axes(&mut chart, panel, &layout, &axes, x_label, px)?;
    for s in &panel.series {
        draw_series(&mut chart, s, px.k)?;
    }
    draw_categories(cell, &chart, panel, axes.y.lo, px.k)?;
    for m in &panel.markers {
        draw_marker(cell, &chart, m, px.k)?;
    }
    if let Some(note) = &panel.note {
        draw_note(&chart, note, px.k)?;
    }
    Ok(())
}

/// The widest tick label of `axis` at `values` (px).
fn widest<DB: DrawingBackend>(
    cell: &DrawingArea<DB, Shift>,
    axis: &Axis,
    values: &[f64],
    k: i32,
) -> DrawOut<DB, i32> {
    let style = font(LABEL_SIZE, k);
    values
        .iter()
        .map(|v| {
            cell.estimate_text_size(&axis.label(v), &style)
                .map(|s| s.0 as i32)
        })
        .try_fold(0, |m, w| w.map(|w| m.max(w)))
}

/// Room for the widest tick label of a y axis, the tick marks and the rotated axis label.
fn label_area<DB: DrawingBackend>(
    cell: &DrawingArea<DB, Shift>,
    axis: &Axis,
    k: i32,
) -> DrawOut<DB, i32> {
    let (lo, hi) = (axis.lo, axis.hi);
    let w = widest(cell, axis, &[lo, hi, 0.5 * (lo + hi)], k)?;
    Ok(w + 12 * k + 10 * k + (DESC_SIZE * 1.05) as i32 * k)
}

fn layout<DB: DrawingBackend>(
    cell: &DrawingArea<DB, Shift>,
    panel: &Panel,
    axes: &Axes,
    has_x_label: bool,
    k: i32,
) -> DrawOut<DB, Layout> {
    let two_axes = panel.y2_label.is_some() || panel.series.iter().any(|s| s.right_axis);
    let left_area = label_area(cell, &axes.y, k)?;
    let right_area = if two_axes {
        label_area(cell, &axes.z, k)?
    } else {
        0
    };
    // As many x labels as fit with room between them; none for a bar chart, whose names are
    // written under the bars, upright (the room they take is the longest name).
    let x_text = widest(cell, &axes.x, &[axes.x.lo, axes.x.hi], k)?;
    let plot_w = cell.dim_in_pixel().0 as i32 - left_area - right_area - 40 * k;
    let (x_labels, names) = if panel.categories.is_empty() {
        ((plot_w / (x_text + 14 * k).max(1)).clamp(3, 10) as usize, 0)
    } else {
        let style = font(LABEL_SIZE, k);
        let longest = panel
            .categories
            .iter()
            .map(|c| cell.estimate_text_size(c, &style).map(|s| s.0 as i32))
            .try_fold(0, |m, w| w.map(|w| m.max(w)))?;
        (0, longest + 16 * k)
    };
    let x_area = names + if has_x_label { 66 * k } else { 36 * k };
    let caption_h = if panel.title.is_empty() {
        0
    } else {
        (CAPTION_SIZE * 1.5) as i32 * k
    };
    let plot_h = cell.dim_in_pixel().1 as i32 - x_area - caption_h - 10 * k;
    let y_labels = (plot_h / ((LABEL_SIZE * 1.6) as i32 * k)).clamp(4, 12) as usize;
    Ok(Layout {
        two_axes,
        left_area,
        right_area,
        x_area,
        x_labels,
        y_labels,
    })
}

/// The panel's chart with its caption and margins, the right y axis as secondary coordinates.
fn build_chart<'a, DB: DrawingBackend>(
    cell: &'a DrawingArea<DB, Shift>,
    panel: &Panel,
    layout: &Layout,
    axes: &Axes,
    k: i32,
) -> DrawOut<DB, Chart<'a, DB>> {
    let mut b = ChartBuilder::on(cell);
    b.margin_top(6 * k)
        .margin_bottom(4 * k)
        .margin_left(10 * k)
        .margin_right(if layout.two_axes { 10 * k } else { 28 * k })
        .x_label_area_size(layout.x_area)
        .y_label_area_size(layout.left_area)
        .right_y_label_area_size(layout.right_area);
    if !panel.title.is_empty() {
        b.caption(&panel.title, font(CAPTION_SIZE, k));
    }
    let (x, y, z) = (&axes.x, &axes.y, &axes.z);
    Ok(b.build_cartesian_2d(x.lo..x.hi, y.lo..y.hi)?
        .set_secondary_coord(x.lo..x.hi, z.lo..z.hi))
}

/// The mesh, the x axis and the left y axis, and the right y axis when the panel has one.
fn draw_axes<DB: DrawingBackend>(
    chart: &mut Chart<DB>,
    panel: &Panel,
    layout: &Layout,
    axes: &Axes,
    x_label: Option<&str>,
    px: Px,
) -> DrawResult<DB> {
    let k = px.k;
    let xf = |v: &f64| axes.x.label(v);
    let yf = |v: &f64| axes.y.label(v);
    let zf = |v: &f64| axes.z.label(v);
    let mut mesh = chart.configure_mesh();
    mesh.x_labels(layout.x_labels)
        .y_labels(layout.y_labels)
        .x_label_formatter(&xf)
        .y_label_formatter(&yf)
        .label_style(font(LABEL_SIZE, k))
        .axis_desc_style(font(DESC_SIZE, k))
        .y_desc(panel.y_label.as_str())
        .set_all_tick_mark_size(6 * k)
        .y_label_offset(px.dy(LABEL_SIZE))
        .max_light_lines(0)
        .bold_line_style(RGBColor(215, 215, 215).stroke_width(k as u32))
        .light_line_style(RGBColor(240, 240, 240).stroke_width(k as u32))
        .axis_style(RGBColor(60, 60, 60).stroke_width(k as u32));
    if let Some(l) = x_label {
        mesh.x_desc(l);
    }
    mesh.draw()?;
    if layout.two_axes {
        chart
            .configure_secondary_axes()
            .y_labels(layout.y_labels)
            .y_label_formatter(&zf)
            .label_style(font(LABEL_SIZE, k))
            .axis_desc_style(font(DESC_SIZE, k))
            .y_desc(panel.y2_label.as_deref().unwrap_or(""))
            .set_all_tick_mark_size(6 * k)
            .y_label_offset(px.dy(LABEL_SIZE))
            .axis_style(RGBColor(60, 60, 60).stroke_width(k as u32))
            .draw()?;
    }
    Ok(())
}

/// The names of a bar chart's positions under its x axis, each turned to read upwards and ending
/// just under its bar.
fn draw_categories<DB: DrawingBackend>(
    cell: &DrawingArea<DB, Shift>,
    chart: &Chart<DB>,
    panel: &Panel,
    y_lo: f64,
    k: i32,
) -> DrawResult<DB> {
    use plotters::style::text_anchor::{HPos, Pos, VPos};
    let style = font(LABEL_SIZE, k)
        .transform(FontTransform::Rotate270)
        .pos(Pos::new(HPos::Right, VPos::Center));
    let (ox, oy) = cell.get_base_pixel();
    for (i, name) in panel.categories.iter().enumerate() {
        let (x, y) = chart.backend_coord(&(i as f64 + 1.0, y_lo));
        cell.draw_text(name, &style, (x - ox, y - oy + 8 * k))?;
    }
    Ok(())
}

/// One series, run by run between its gaps, against its side's axis; a [`Dash::Bar`] series is
/// a filled shape per run.
fn draw_series<DB: DrawingBackend>(chart: &mut Chart<DB>, s: &Series, k: i32) -> DrawResult<DB> {
    let style = rgb(s.color).stroke_width(LINE_WIDTH * k as u32);
    if s.dash == Dash::Bar {
        for run in runs(&s.points) {
            let bar = std::iter::once(Polygon::new(run, rgb(s.color).filled()));
            if s.right_axis {
                chart.draw_secondary_series(bar)?;
            } else {
                chart.draw_series(bar)?;
            }
        }
        return Ok(());
    }
    for run in runs(&s.points) {
        // A lone point between gaps is a dot; a run is a line.
        let dot = || std::iter::once(Circle::new(run[0], 3 * k, style.filled()));
        match (run.len(), s.dash.pattern(), s.right_axis) {
            (1, _, false) => {
                chart.draw_series(dot())?;
            }
            (1, _, true) => {
                chart.draw_secondary_series(dot())?;
            }
            (_, None, false) => {
                chart.draw_series(LineSeries::new(run, style))?;
            }
            (_, None, true) => {
                chart.draw_secondary_series(LineSeries::new(run, style))?;
            }
            (_, Some((on, off)), false) => {
                chart.draw_series(DashedLineSeries::new(run, on * k, off * k, style))?;
            }
            (_, Some((on, off)), true) => {
                chart.draw_secondary_series(DashedLineSeries::new(run, on * k, off * k, style))?;
            }
        }
    }
    Ok(())
}

/// Half the size of a marker's symbol (px, before scaling).
const MARKER_HALF: i32 = 7;

/// Draws a marker symbol centred on `at` (px in `area`): the triangle of `shape` filled with
/// `color` and outlined in black. Its bounding box is centred on `at`: `Max` points up (its apex
/// [`MARKER_HALF`] px above `at`), `Min` down.
pub(super) fn draw_symbol<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    at: (i32, i32),
    shape: MarkerShape,
    color: [u8; 3],
    k: i32,
) -> DrawResult<DB> {
    let (x, y, r) = (at.0, at.1, MARKER_HALF * k);
    let s = match shape {
        MarkerShape::Max => 1,
        MarkerShape::Min => -1,
    };
    let mut pts = vec![(x, y - s * r), (x + r, y + s * r), (x - r, y + s * r)];
    area.draw(&Polygon::new(pts.clone(), rgb(color).filled()))?;
    pts.push(pts[0]);
    area.draw(&PathElement::new(pts, BLACK.stroke_width(k as u32)))?;
    Ok(())
}

/// One marker against its side's axis: the symbol and its label, drawn on the whole `cell` so
/// that a marker at the edge of the plotting area is not cut in half.
fn draw_marker<DB: DrawingBackend>(
    cell: &DrawingArea<DB, Shift>,
    chart: &Chart<DB>,
    m: &Marker,
    k: i32,
) -> DrawResult<DB> {
    if !(m.x.is_finite() && m.y.is_finite()) {
        return Ok(());
    }
    let at = if m.right_axis {
        chart.borrow_secondary().backend_coord(&(m.x, m.y))
    } else {
        chart.backend_coord(&(m.x, m.y))
    };
    let area = cell;
    let (ox, oy) = area.get_base_pixel();
    let (x, y) = (at.0 - ox, at.1 - oy);
    draw_symbol(area, (x, y), m.shape, m.color, k)?;
    if let Some(label) = &m.label {
        let style = font(NOTE_SIZE, k).color(&RGBColor(70, 70, 70));
        let r = MARKER_HALF * k;
        area.draw_text(label, &style, (x + r + 3 * k, y - r))?;
    }
    Ok(())
}

/// The note's lines in the top left corner of the plotting area.
fn draw_note<DB: DrawingBackend>(chart: &Chart<DB>, note: &str, k: i32) -> DrawResult<DB> {
    let area = chart.plotting_area().strip_coord_spec();
    let style = font(NOTE_SIZE, k).color(&RGBColor(70, 70, 70));
    for (i, line) in note.lines().enumerate() {
        let y = 6 * k + i as i32 * (NOTE_SIZE as i32 + 4) * k;
        area.draw_text(line, &style, (8 * k, y))?;
    }
    Ok(())
}

/// The gap-free runs of a series (a non-finite value is a gap too).
fn runs(points: &[(f64, Option<f64>)]) -> Vec<Vec<(f64, f64)>> {
    let mut out = Vec::new();
    let mut cur = Vec::new();
    for &(x, y) in points {
        match y {
            Some(y) if x.is_finite() && y.is_finite() => cur.push((x, y)),
            _ => {
                if !cur.is_empty() {
                    out.push(std::mem::take(&mut cur));
                }
            }
        }
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gaps_split_runs() {
        let r = runs(&[
            (0.0, Some(1.0)),
            (1.0, None),
            (2.0, Some(2.0)),
            (3.0, Some(f64::INFINITY)),
            (4.0, Some(3.0)),
            (5.0, Some(4.0)),
        ]);
        assert_eq!(
            r,
            vec![
                vec![(0.0, 1.0)],
                vec![(2.0, 2.0)],
                vec![(4.0, 3.0), (5.0, 4.0)]
            ]
        );
    }

    #[test]
    fn tick_text() {
        assert_eq!(decimals(0.5), 2);
        assert_eq!(decimals(60.0), 0);
        assert_eq!(tick(-1e-17, 2, 0.5), "0.00");
    }
}
