//! Reports: everything the user reads. The terminal summary, one CSV per trajectory, a
//! corner-table CSV per point, a JSON summary, figures (PNG and SVG), one self-contained HTML
//! page, all written so that a failed run leaves no half-written file; and the text and JSON of
//! the single commands (`info`, `fk`, `ik`, `tolerance`). The report only formats: every number
//! comes from [`crate::analysis`] or the floors below it.
//!
//! Text and CSV use the display units and name them in every header; JSON is always SI (m, rad)
//! and says so.
//!
//! - [`tables`]: the display context and the rows of every table, shared by text and HTML.
//! - `summary`: the terminal summary of `analyze`.
//! - [`commands`]: the text and JSON of the single commands (`tolerance`'s in `tolerance`).
//! - [`dynamics`]: the text and JSON of `chainacc dynamics`, the base parameters, the allowed
//!   inertial errors.
//! - [`errors`]: the text and JSON of `errors`, `identify` and `info --dh`.
//! - [`html`]: the HTML report.
//! - [`geometric`]: the `geometric_errors:` tables, CSV and figure of `analyze`.
//! - `files`: the corner CSV, the JSON and the list of every output file.
//! - `trajectory_csv`: a trajectory's CSV, in memory or streamed; `fixed`: its numbers' text.
//! - `staging`: writing the output files all or none, streamed ones included; `write_analysis`.
//! - [`plot`]: the figures.

pub mod commands;
pub mod dynamics;
pub mod errors;
mod files;
mod fixed;
pub mod geometric;
pub mod html;
pub mod map;
pub mod motion_errors;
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

pub use files::{corners_csv, output_files, summary_json};
pub use staging::{Staged, Written, write_analysis, write_atomically, write_atomically_with};
pub use summary::summary;
pub use tables::{angle_decimals, length_decimals, table};
pub use trajectory_csv::trajectory_csv;
