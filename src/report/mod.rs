//! Reports: everything the user reads. The terminal summary, one CSV per trajectory, a
//! corner-table CSV per point, a JSON summary, figures (PNG and SVG), one self-contained HTML
//! page, all written so that a failed run leaves no half-written file; and the text and JSON of
//! the single commands (`info`, `fk`, `ik`, `tolerance`, `errors`, `identify`, `dynamics`, `map`).
//! The report only formats: every number comes from [`crate::analysis`] or the floors below it.
//!
//! Text and CSV use the display units and name them in every header; JSON is always SI (m, rad)
//! and says so.
//!
//! # How it is organised: by topic, on shared format machinery
//! A **topic** file holds everything about one kind of result, in every format it appears in
//! (terminal text, CSV, JSON, the rows the HTML page shows, its figure). The **format** files
//! beneath them know nothing of robots: they turn numbers and rows into text, markup and pixels.
//! Imports run one way: topic files use format files, never the reverse, and no topic file
//! imports another topic file except the shared row builders of [`tables`].
//!
//! Format machinery:
//! - `number`: the text of every number (fixed, exponent, significant digits, percent, the fast
//!   CSV writer); nothing else in `report/` formats a number itself.
//! - [`tables`]: the display context of a chain (units, decimals), aligned text tables, and the
//!   rows of the tolerance, branch, corner and trajectory tables shared by text and HTML.
//! - `trajectory_csv`: the CSV cells and rows, in memory or streamed.
//! - [`plot`]: figures (panels, series, heat maps; PNG and SVG).
//! - [`html`]: the HTML markup and the pages (the analysis report, the map page).
//! - `files`, `staging`: the list of output files and writing them all or none
//!   (`write_analysis`).
//!
//! Topics:
//! - `summary`: the full terminal summary of `analyze` (`--verbose`: the paper's Tables 1-3 with
//!   every corner); `brief`: its default, a screenful.
//! - [`commands`] (`info`, `fk`, `ik`), `tolerance` (`tolerance`).
//! - [`errors`]: `errors`, `identify` and `info --dh`; [`geometric`]: the `geometric_errors:`
//!   part of `analyze`.
//! - [`motion_errors`], `turning`: the motion errors and turning values along a trajectory.
//! - [`dynamics`]: `chainacc dynamics`, the base parameters, the allowed inertial errors;
//!   [`torques`]: the `dynamics:` part of `analyze`.
//! - [`map`]: the files of a map (`map.csv`, `map.json`, `map.html`, the heat map).

mod brief;
pub mod commands;
pub mod dynamics;
pub mod errors;
mod files;
pub mod geometric;
pub mod html;
pub mod map;
pub mod motion_errors;
mod number;
pub mod plot;
mod staging;
mod summary;
pub mod tables;
mod tolerance;
pub mod torques;
mod trajectory_csv;
mod turning;

/// The version of the JSON outputs' schema (`schema/*.schema.json`): the top-level
/// `schema_version` of every `--json` output and of `summary.json`.
///
/// Semantic versioning of the keys, not of the numbers: the **minor** version goes up when keys
/// are added (a reader written for `1.0.0` reads every `1.x.y`), the **major** version when a key
/// is removed or renamed, or its type, unit or meaning changes; the **patch** version for a
/// correction of the schema files that changes no output.
pub const SCHEMA_VERSION: &str = "1.0.0";

/// `v` with the top-level `schema_version` ([`SCHEMA_VERSION`]) when it is a JSON object.
pub fn with_schema_version(mut v: serde_json::Value) -> serde_json::Value {
    if let serde_json::Value::Object(o) = &mut v {
        o.insert("schema_version".into(), SCHEMA_VERSION.into());
    }
    v
}

pub use brief::brief_summary;
pub use files::{corners_csv, output_files, summary_json};
pub use staging::{Staged, Written, write_analysis, write_atomically, write_atomically_with};
pub use summary::summary;
pub use tables::{angle_decimals, length_decimals, table};
pub use trajectory_csv::trajectory_csv;
