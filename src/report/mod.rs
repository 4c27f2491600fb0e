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
//! Three layers; imports run down, or one way within a layer (no two files import each other):
//! - the **outputs** of `analyze` put the topics together: `summary` (the full terminal text,
//!   `--verbose`: the paper's Tables 1-3 with every corner), `brief` (its default, a
//!   screenful), the HTML page ([`html`]), `files` (the list of output files) and `staging`
//!   ([`write_analysis`]: computing while streaming, then writing all or none);
//! - a **topic** file holds everything about one kind of result, in every format it appears in
//!   (terminal text, CSV, JSON, its part of the HTML page, its figure):
//!   - [`commands`] (`info`, `fk`, `ik`) and `tolerance` (`tolerance`);
//!   - [`errors`] (`errors`, `identify`, `info --dh`) and [`geometric`] (the
//!     `geometric_errors:` part of `analyze`, on the tables of `errors`);
//!   - [`motion_errors`] and `turning`: motion errors and turning values along a trajectory;
//!   - [`dynamics`] (`chainacc dynamics`, the base parameters, the allowed inertial errors) and
//!     [`torques`] (the `dynamics:` part of `analyze`);
//!   - [`map`]: writing the files of a map;
//! - the **format** files turn numbers, rows and the data of figures into text, markup and
//!   pixels, and import no topic or output file:
//!   - `number`: the text of every number (fixed, exponent, significant digits, percent, the
//!     fast CSV writer); nothing else in `report/` formats a number itself;
//!   - [`tables`]: the display context of a chain (units, decimals), aligned text tables, and
//!     the rows of the tolerance, branch, corner and trajectory tables shared by text and HTML;
//!   - `trajectory_csv`: CSV cells and rows, in memory or streamed;
//!   - [`plot`]: figures (panels, series, bars, heat maps; PNG and SVG);
//!   - `html::markup`: escaping, tables and inlined figures of the HTML pages;
//!   - `atomic`: writing files all or none ([`Staged`], [`write_atomically`]).

mod atomic;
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

pub use atomic::{Staged, write_atomically, write_atomically_with};
pub use brief::brief_summary;
pub use files::{corners_csv, output_files, summary_json};
pub use staging::{Written, write_analysis};
pub use summary::summary;
pub use tables::{angle_decimals, length_decimals, table};
pub use trajectory_csv::trajectory_csv;
