//! The HTML report of `chainacc analyze`: one self-contained `report.html` with the chain, the
//! allowed errors, per point the IK branches, the allowed joint errors of each method and the
//! corner tables (outside corners highlighted), per trajectory its figures inline as SVG and a
//! short table, and the config echoed.
//!
//! The file loads nothing (no network, no scripts, no external CSS or fonts), carries no date (the
//! same run gives the same bytes), and is written so that it is also well-formed XML: void tags
//! are self-closed and text is escaped with [`escape`].
//!
//! - `markup`: [`escape`], cells and tables.
//! - `point`: the section of a point (branches, allowed errors, corner tables, allocations,
//!   yields).
//! - `trajectory`: the section of a trajectory (figures, sampled table, extremes).
//! - `map`: the page of `chainacc map` ([`map_html`]), on the same skeleton and style.
//! - here: the page itself, the chain, and the every-branch tables both sections share.

mod map;
pub(crate) mod markup;
mod point;
mod trajectory;

use super::tables::{Ctx, branch_notes, branch_table_rows, ctx};
use crate::analysis::{Analysis, BranchSummary};
use crate::report::plot::TrajectoryFigures;
use crate::tolerance::Method;
use markup::{Cell, num, table, txt};
use std::fmt::Write as _;

pub use map::map_html;
pub use markup::escape;
pub(crate) use markup::inline_svg;
pub(crate) use markup::rows_table;

const STYLE: &str = "
body { font-family: 'DejaVu Sans', Verdana, system-ui, sans-serif; margin: 0 auto; max-width: 1080px;
  padding: 0 16px 48px; color: #111; line-height: 1.45; }
h1 { font-size: 1.6em; margin-top: 1em; }
h2 { border-bottom: 2px solid #ccc; padding-bottom: 0.2em; margin-top: 2em; }
h3 { margin-top: 1.5em; }
h4 { margin: 1.2em 0 0.4em; font-size: 1em; }
table { border-collapse: collapse; margin: 0.4em 0 0.8em; font-variant-numeric: tabular-nums; }
th, td { border: 1px solid #ccc; padding: 0.2em 0.6em; }
th { background: #f0f0f0; font-weight: 600; }
td { text-align: right; white-space: nowrap; }
td.text, th.text { text-align: left; }
tr.chosen td { background: #e3eefc; font-weight: 600; }
tr.outside td { background: #fbdada; }
tr.outside td.flag { color: #a00000; font-weight: 700; }
.note { color: #555; font-size: 0.92em; }
.warning { background: #fff4d6; border-left: 4px solid #e6a700; padding: 0.4em 0.8em; }
figure { margin: 1em 0; }
figure svg { display: block; max-width: 100%; height: auto; border: 1px solid #ddd; }
pre { background: #f6f6f6; border: 1px solid #ddd; padding: 0.8em; overflow-x: auto; font-size: 0.9em; }
details { margin: 0.5em 0 1em; }
summary { cursor: pointer; font-weight: 600; }
code { font-size: 0.95em; }
";

/// The self-contained HTML report of an analysis, with the figures of every trajectory inline.
///
/// # Example
/// A config with one point and no trajectory, so no figures:
/// ```
/// use chainacc::config::{LoadedConfig, Source};
/// let yaml = "robot: { urdf: ../robots/rrr.urdf }\n\
///             allowed: { x: 7.5 mm, y: 7.5 mm, z: 12.5 mm }\n\
///             points: [{ name: P0, position: [-0.25, 1.5, 1.5] }]\n";
/// let cfg = LoadedConfig::parse(yaml.into(), Source::File("configs/x.yaml".into())).unwrap();
/// let a = cfg.analyze().unwrap();
/// let html = chainacc::report::html::report_html(&a, &cfg.name(), &cfg.text, &[]);
/// assert!(html.starts_with("<!DOCTYPE html>") && html.ends_with("</html>\n"));
/// assert!(html.contains("<title>chainacc report: configs/x.yaml</title>"));
/// ```
pub fn report_html(
    a: &Analysis,
    config_name: &str,
    config_text: &str,
    figures: &[TrajectoryFigures],
) -> String {
    let c = ctx(a);
    let mut out = String::new();
    page_start(&format!("chainacc report: {config_name}"), &mut out);
    let _ = writeln!(
        out,
        "<p class=\"note\">chainacc {} &#8212; the inverse problem of error theory of \
         N. Ursu-Fischer (2016), for any serial chain. Lengths in {}, angles in {}; SI values are in \
         <code>summary.json</code>, every sample in the trajectory CSV files.</p>",
        escape(env!("CARGO_PKG_VERSION")),
        c.lu(),
        c.u.angle_label()
    );
    contents(a, &mut out);
    chain_section(a, &c, &mut out);
    for p in &a.points {
        point::point_section(&c, &a.methods, p, &mut out);
    }
    for t in &a.trajectories {
        let f = figures.iter().find(|f| f.name == t.name);
        trajectory::trajectory_section(a, &c, t, f, &mut out);
    }
    crate::report::torques::html(a, &mut out);
    out.push_str("<h2 id=\"config\">Config</h2>\n");
    let _ = writeln!(
        out,
        "<p><code>{}</code></p>\n<pre>{}</pre>",
        escape(config_name),
        escape(config_text)
    );
    page_end(&mut out);
    out
}

/// The start of a self-contained page (doctype, head with the shared style, `<h1>` of `title`):
/// the skeleton of every HTML file chainacc writes. Close it with [`page_end`].
pub(crate) fn page_start(title: &str, out: &mut String) {
    let _ = write!(
        out,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"/>\n\
         <title>{t}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n<h1>{t}</h1>\n",
        t = escape(title)
    );
}

/// The end of a page begun with [`page_start`].
pub(crate) fn page_end(out: &mut String) {
    out.push_str("</body>\n</html>\n");
}

fn contents(a: &Analysis, out: &mut String) {
    out.push_str("<nav><ul>\n<li><a href=\"#chain\">Chain and allowed errors</a></li>\n");
    for p in &a.points {
        let _ = writeln!(
            out,
            "<li><a href=\"#point-{n}\">Point {n}</a></li>",
            n = escape(&p.name)
        );
    }
    for t in &a.trajectories {
        let _ = writeln!(
            out,
            "<li><a href=\"#trajectory-{n}\">Trajectory {n}</a></li>",
            n = escape(&t.name)
        );
    }
    out.push_str("<li><a href=\"#config\">Config</a></li>\n</ul></nav>\n");
}

fn chain_section(a: &Analysis, c: &Ctx, out: &mut String) {
    let ch = &a.chain;
    out.push_str("<h2 id=\"chain\">Chain and allowed errors</h2>\n");
    let tool = format!("{} {} in {}", c.point(ch.tool_point), c.lu(), ch.tip_link);
    let facts = [
        ("robot", ch.robot.clone()),
        ("joint types", ch.types.clone()),
        ("chain", format!("{} -> {}", ch.base_link, ch.tip_link)),
        ("tool point", tool),
        (
            "methods",
            a.methods
                .iter()
                .map(|&m| m.title())
                .collect::<Vec<_>>()
                .join("; "),
        ),
    ];
    out.push_str("<table>\n<tbody>\n");
    for (k, v) in facts {
        let _ = writeln!(
            out,
            "<tr><th class=\"text\" scope=\"row\">{}</th><td class=\"text\">{}</td></tr>",
            escape(k),
            escape(&v)
        );
    }
    out.push_str("</tbody>\n</table>\n");

    let mut rows = Vec::new();
    for j in 0..c.n() {
        let mut r = vec![
            num((j + 1).to_string()),
            txt(ch.joints[j].clone()),
            txt(if c.rot[j] { "rotational" } else { "prismatic" }),
            txt(if c.rot[j] { c.u.angle_label() } else { c.lu() }),
        ];
        if let Some(s) = &a.joint_scale {
            r.push(num(format!("{}", s[j])));
        }
        rows.push((None, r));
    }
    let mut h: Vec<String> = vec!["#".into(), "joint".into(), "kind".into(), "unit".into()];
    if a.joint_scale.is_some() {
        h.push("scale c_j".into());
    }
    out.push_str("<h3>Joints, base to tip</h3>\n");
    table(out, &h, &rows);

    out.push_str("<h3>Allowed errors of the tool point</h3>\n");
    let orientation = a.allowed.has_orientation();
    let h = if orientation {
        vec!["axis".to_string(), "allowed |error|".into(), "unit".into()]
    } else {
        vec!["axis".to_string(), format!("allowed |error| [{}]", c.lu())]
    };
    let rows: Vec<(Option<&str>, Vec<Cell>)> = a
        .allowed
        .iter()
        .map(|(r, v)| {
            let mut cells = vec![txt(r.name()), num(c.row_value(r, v))];
            if orientation {
                cells.push(txt(c.row_unit(r)));
            }
            (None, cells)
        })
        .collect();
    table(out, &h, &rows);
    for w in &a.warnings {
        let _ = writeln!(out, "<p class=\"warning\">warning: {}</p>", escape(w));
    }
}

/// Every branch's allowed errors, the best one highlighted.
fn branch_section(
    c: &Ctx,
    methods: &[Method],
    where_: &str,
    table_rows: &[BranchSummary],
    best: Option<usize>,
    out: &mut String,
) {
    if table_rows.is_empty() {
        return;
    }
    for (mi, m) in methods.iter().enumerate() {
        let _ = writeln!(
            out,
            "<h3>Every branch {}, allowed errors for all axes at once, {}</h3>",
            escape(where_),
            escape(m.title())
        );
        let rows = branch_table_rows(c, mi, table_rows, best);
        rows_table(out, &rows, |i| {
            (best == Some(table_rows[i].branch)).then_some("chosen")
        });
    }
    for note in branch_notes(methods, table_rows, best) {
        let _ = writeln!(out, "<p class=\"note\">{}</p>", escape(&note));
    }
}
