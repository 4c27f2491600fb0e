//! Drawing a whole [`Figure`] on a backend: the title above, the legend below (entries flow left
//! to right in rows centred under the panels), and the grid of panels between them
//! ([`super::panel`]).

use super::figure::{Dash, Figure, LegendEntry};
use super::panel::draw_panel;
use super::panel::draw_symbol;
use super::style::{DrawOut, DrawResult, LEGEND_SIZE, LINE_WIDTH, Px, TITLE_SIZE, font, rgb};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Width of a legend entry's line sample (px, before scaling).
const SWATCH: i32 = 46;
/// Gap between a legend entry's line sample and its text (px).
const SWATCH_GAP: i32 = 10;
/// Gap between two legend entries in a row (px).
const ENTRY_GAP: i32 = 30;
/// Height of a legend row (px).
const ROW_HEIGHT: i32 = 32;
/// The fill of a marker's legend symbol.
const MARKER_GREY: [u8; 3] = [90, 90, 90];
/// Height of the title strip (px).
const TITLE_HEIGHT: i32 = 52;

/// One row of the legend: its entries, each with its width (px, scaled).
type LegendRow<'a> = Vec<(LegendEntry<'a>, i32)>;

fn legend_font(k: i32) -> TextStyle<'static> {
    font(LEGEND_SIZE, k).pos(Pos::new(HPos::Left, VPos::Center))
}

/// Draws `fig` with every size in px multiplied by `px.k`.
pub(super) fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &Figure,
    px: Px,
) -> DrawResult<DB> {
    let k = px.k;
    root.fill(&WHITE)?;
    let (w, h) = (fig.width as i32 * k, fig.height as i32 * k);
    let rows = legend_rows(root, fig, k)?;
    let legend_h = if rows.is_empty() {
        0
    } else {
        rows.len() as i32 * (ROW_HEIGHT * k) + 18 * k
    };

    let title_h = TITLE_HEIGHT * k;
    let (top, rest) = root.split_vertically(title_h);
    top.draw_text(
        &fig.title,
        &font(TITLE_SIZE, k).pos(Pos::new(HPos::Center, VPos::Center)),
        (w / 2, title_h / 2 + 2 * k + px.dy(TITLE_SIZE)),
    )?;
    let (plots, legend) = rest.split_vertically(h - title_h - legend_h);
    draw_legend(&legend, &rows, w, px)?;

    let n_rows = fig.panels.len().div_ceil(fig.columns);
    let cells = plots.split_evenly((n_rows, fig.columns));
    let x_range = fig.x_range();
    for (i, (cell, panel)) in cells.iter().zip(&fig.panels).enumerate() {
        let bottom = i + fig.columns >= fig.panels.len();
        draw_panel(
            cell,
            panel,
            x_range,
            bottom.then_some(fig.x_label.as_str()),
            px,
        )?;
    }
    Ok(())
}

/// The legend entries of `fig` flowed into rows that fit the figure's width.
fn legend_rows<'f, DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    fig: &'f Figure,
    k: i32,
) -> DrawOut<DB, Vec<LegendRow<'f>>> {
    let legend_font = legend_font(k);
    let (swatch, gap, col_gap) = (SWATCH * k, SWATCH_GAP * k, ENTRY_GAP * k);
    let avail = fig.width as i32 * k - 40 * k;
    let mut rows: Vec<LegendRow> = vec![Vec::new()];
    let mut x = 0;
    for s in fig.legend() {
        let tw = root.estimate_text_size(s.text(), &legend_font)?.0 as i32;
        let ew = swatch + gap + tw;
        if x > 0 && x + ew > avail {
            rows.push(Vec::new());
            x = 0;
        }
        if let Some(r) = rows.last_mut() {
            r.push((s, ew));
        }
        x += ew + col_gap;
    }
    rows.retain(|r| !r.is_empty());
    Ok(rows)
}

/// Draws the legend rows, each centred in the width `w`.
fn draw_legend<DB: DrawingBackend>(
    legend: &DrawingArea<DB, Shift>,
    rows: &[LegendRow],
    w: i32,
    px: Px,
) -> DrawResult<DB> {
    let k = px.k;
    let legend_font = legend_font(k);
    let (swatch, gap, col_gap, row_h) = (SWATCH * k, SWATCH_GAP * k, ENTRY_GAP * k, ROW_HEIGHT * k);
    for (r, row) in rows.iter().enumerate() {
        let total = row.iter().map(|(_, ew)| ew).sum::<i32>() + col_gap * (row.len() as i32 - 1);
        let mut x = (w - total) / 2;
        let y = 6 * k + r as i32 * row_h + row_h / 2;
        for (entry, ew) in row {
            match entry {
                LegendEntry::Line(s) if s.dash == Dash::Bar => {
                    let (h, inset) = (8 * k, 8 * k);
                    legend.draw(&Rectangle::new(
                        [(x + inset, y - h), (x + swatch - inset, y + h)],
                        rgb(s.color).filled(),
                    ))?;
                }
                LegendEntry::Line(s) => {
                    let style = rgb(s.color).stroke_width(LINE_WIDTH * k as u32);
                    for (a, b) in dash_segments(s.dash, k, x, x + swatch) {
                        legend.draw(&PathElement::new(vec![(a, y), (b, y)], style))?;
                    }
                }
                LegendEntry::Marker(shape) => {
                    draw_symbol(legend, (x + swatch / 2, y), *shape, MARKER_GREY, k)?;
                }
            }
            legend.draw_text(
                entry.text(),
                &legend_font,
                (x + swatch + gap, y + px.dy(LEGEND_SIZE)),
            )?;
            x += ew + col_gap;
        }
    }
    Ok(())
}

/// The pieces `(from, to)` of a horizontal line from `a` to `b` in the style `dash`.
fn dash_segments(dash: Dash, k: i32, a: i32, b: i32) -> Vec<(i32, i32)> {
    match dash.pattern() {
        None => vec![(a, b)],
        Some((on, off)) => {
            let mut v = Vec::new();
            let mut x = a;
            while x < b {
                v.push((x, (x + on * k).min(b)));
                x += (on + off) * k;
            }
            v
        }
    }
}
