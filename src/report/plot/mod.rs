//! Figures of a trajectory: the joint values along the path (the paper's Figs. 5-7), the allowed
//! joint errors along the path (Figs. 8-10), and for a timed trajectory the tool's velocity and
//! acceleration against time, as PNG and SVG.
//!
//! A [`Figure`] is a grid of [`Panel`]s sharing one x axis, each a list of named [`Series`], with a
//! title above and one legend below the panels (so that it never covers a curve). A series value
//! of `None` is a gap in its line: an unconstrained joint error is never drawn as a number.
//! [`joints_figure`] and [`tolerances_figure`] build the two figures of a trajectory; further
//! curves (certified tolerances, error extremes) are further series.
//!
//! When revolute and prismatic joints mix, the prismatic joints are drawn dashed against a second
//! y axis on the right, labelled with its unit, and their legend entries say so.
//!
//! Text is drawn with DejaVu Sans built into the binary (the `dejavu` crate), so no system font
//! is needed. PNGs are drawn at twice their size into an RGB buffer, averaged down (smooth lines)
//! and encoded with the `png` crate. Output is deterministic: the same analysis gives the same
//! bytes.
//!
//! - `figure`: the data of a figure ([`Figure`], [`Panel`], [`Series`], [`Dash`], [`Marker`],
//!   [`Rendered`]) and the joint colours.
//! - `render`: [`Figure::render`], SVG and supersampled PNG.
//! - `draw`, `panel`, `style`: drawing a figure, one panel, and the shared sizes and font.
//! - `trajectory`: the figures of a trajectory.
//! - `heatmap`: [`HeatMap`], values over a grid (maps of allowed errors).
//! - `motion`: the tool's velocity and acceleration along a timed trajectory.
//! - `motion_errors`: their errors (eq. 57) with worst-case and RSS bands, turning values marked.

mod draw;
mod figure;
mod heatmap;
mod motion;
mod motion_errors;
mod panel;
mod render;
mod style;
mod trajectory;

pub use figure::{
    Dash, Figure, Marker, MarkerShape, Panel, Rendered, SHARED_COLOR, Series, WIDTH, joint_color,
    turning_markers,
};
pub use heatmap::{HeatAxis, HeatMap, MAX_BINS};
pub use motion::{MOTION_HEIGHT, motion_figure};
pub use motion_errors::motion_error_figure;
pub use trajectory::{
    JOINTS_HEIGHT, TOLERANCES_HEIGHT, TOLERANCES_METHODS_HEIGHT, TrajectoryFigures, all_figures,
    joints_figure, tolerances_figure, trajectory_figures,
};
