//! The page of `chainacc map`, `map.html`: what was mapped (robot, chain, domain and its axes, the
//! fixed joints or IK seed, limits, method), the statistics over the cells, the unreachable and
//! near-singular cells, and the heat map inline as SVG.
//!
//! The page is a function of `map.json`'s record and the heat map alone, so a merge of shards
//! writes the same bytes as the whole map computed at once. Allowed errors are shown in deg
//! (revolute joints) and mm (prismatic ones), grid axes in deg and m, as on the heat map; the SI
//! values are in `map.json`.

use super::markup::{Cell, escape, num, table, txt};
use super::{inline_svg, page_end, page_start};
use crate::batch::map::record::{AxisRecord, MapRecord};
use crate::report::plot::Rendered;
use crate::tolerance::{NEAR_SINGULAR_CONDITION, Row};
use std::fmt::Write as _;

/// A value with 6 significant digits (exponent form outside `1e-4 .. 1e6`).
fn sig(v: f64) -> String {
    crate::report::number::significant(v, 6)
}

/// The display factor and unit of an allowed error or a joint value in SI unit `unit`: rad in
/// deg, m in mm (`mm = true`) or m.
fn shown(unit: &str, mm: bool) -> (f64, &'static str) {
    match (unit, mm) {
        ("rad", _) => (1f64.to_degrees(), "deg"),
        (_, true) => (1e3, "mm"),
        _ => (1.0, "m"),
    }
}

fn facts(out: &mut String, rows: &[(&str, String)]) {
    out.push_str("<table>\n<tbody>\n");
    for (k, v) in rows {
        let _ = writeln!(
            out,
            "<tr><th class=\"text\" scope=\"row\">{}</th><td class=\"text\">{}</td></tr>",
            escape(k),
            escape(v)
        );
    }
    out.push_str("</tbody>\n</table>\n");
}

/// The self-contained HTML page of a map: `r` is `map.json`'s record, `heat` the rendered heat map
/// (a whole map with two axes of more than one value), inlined as SVG.
///
/// # Example
/// ```
/// use chainacc::batch::map::{Domain, GridAxis, MapSpec, Shard};
/// use chainacc::report::map::write_map;
/// use chainacc::tolerance::{Allowed, Method};
/// let chain = chainacc::urdf::load_chain("robots/rrr.urdf", &Default::default()).unwrap();
/// let spec = MapSpec {
///     domain: Domain::Joints {
///         base: vec![0.0; 3],
///         axes: vec![(1, GridAxis { lo: -1.0, hi: 1.0, count: 3 })],
///     },
///     allowed: Allowed::new(0.0075, 0.0075, 0.0125).unwrap(),
///     method: Method::EqualErrors,
///     scales: None,
///     ik: Default::default(),
/// };
/// let dir = tempfile::tempdir().unwrap();
/// let record = write_map(&chain, &spec, Shard::WHOLE, dir.path(), &|_| {}).unwrap();
/// let html = chainacc::report::html::map_html(&record, None);
/// assert!(html.starts_with("<!DOCTYPE html>") && html.ends_with("</html>\n"));
/// assert_eq!(std::fs::read_to_string(dir.path().join("map.html")).unwrap(), html);
/// ```
pub fn map_html(r: &MapRecord, heat: Option<&Rendered>) -> String {
    let h = &r.map;
    let mut out = String::new();
    page_start(&format!("chainacc map: {}", h.robot), &mut out);
    let _ = writeln!(
        out,
        "<p class=\"note\">chainacc {} &#8212; allowed joint errors (first order) over a map of \
         {} cells. Allowed errors in deg (revolute joints) and mm (prismatic ones); every cell is \
         in <code>map.csv</code> and the SI values of this page are in <code>map.json</code>.</p>",
        escape(env!("CARGO_PKG_VERSION")),
        h.cells
    );
    settings(r, &mut out);
    statistics(r, &mut out);
    out.push_str("<h2 id=\"heat-map\">Heat map</h2>\n");
    match heat {
        Some(f) => {
            out.push_str(
                "<p>The smallest allowed error over the joints in each cell; unreachable cells \
                 are left blank. The figure is also <code>map.png</code> and \
                 <code>map.svg</code>.</p>\n",
            );
            inline_svg(f, &mut out);
        }
        None => {
            let why = if r.shard[1] > 1 {
                "this is one part of a map; the merged map gets the heat map"
            } else {
                "a heat map needs a grid with exactly two axes of more than one value"
            };
            let _ = writeln!(out, "<p class=\"note\">No heat map: {why}.</p>");
        }
    }
    page_end(&mut out);
    out
}

fn domain_text(r: &MapRecord) -> String {
    let h = &r.map;
    match h.domain.as_str() {
        "joints" => "joint grid".into(),
        "sample" => format!(
            "{} configurations drawn uniformly within the joint limits, seed {}",
            h.cells,
            h.seed.unwrap_or_default()
        ),
        _ => "Cartesian grid of tool-point targets, inverse kinematics per cell warm-started \
              from the neighbour"
            .into(),
    }
}

fn settings(r: &MapRecord, out: &mut String) {
    let h = &r.map;
    out.push_str("<h2 id=\"settings\">What was mapped</h2>\n");
    let mut rows = vec![
        ("robot", h.robot.clone()),
        ("chain", h.chain.clone()),
        ("domain", domain_text(r)),
        ("cells", h.cells.to_string()),
        ("method", h.method.clone()),
    ];
    if r.shard[1] > 1 {
        rows.push((
            "part",
            format!(
                "{} of {} (cells {}..{})",
                r.shard[0], r.shard[1], r.first, r.end
            ),
        ));
    }
    if let Some(s) = &h.scales {
        let s: Vec<String> = s.iter().map(|c| c.to_string()).collect();
        rows.push(("scale factors c_j", s.join(", ")));
    }
    facts(out, &rows);

    out.push_str("<h3>Limits of the tool point</h3>\n");
    let limits: Vec<(Option<&str>, Vec<Cell>)> = h
        .allowed
        .iter()
        .map(|(name, v)| {
            let angular = Row::from_name(name).is_some_and(Row::is_angular);
            let (f, u) = shown(if angular { "rad" } else { "m" }, true);
            (None, vec![txt(name.clone()), num(sig(v * f)), txt(u)])
        })
        .collect();
    let head = ["row", "allowed |error|", "unit"].map(String::from);
    table(out, &head, &limits);

    if !h.axes.is_empty() {
        out.push_str("<h3>Grid axes (the first varies fastest)</h3>\n");
        let axis = |a: &AxisRecord| {
            let (f, u) = shown(&a.unit, false);
            let c = vec![
                txt(a.name.clone()),
                num(sig(a.lo * f)),
                num(sig(a.hi * f)),
                num(a.count.to_string()),
                txt(u),
            ];
            (None, c)
        };
        let rows: Vec<_> = h.axes.iter().map(axis).collect();
        let head = ["axis", "from", "to", "values", "unit"].map(String::from);
        table(out, &head, &rows);
    }
    configuration(r, out);
}

/// The fixed joints of a joint grid, the IK seed of a Cartesian map, or a sample's bounds.
fn configuration(r: &MapRecord, out: &mut String) {
    let h = &r.map;
    let sample = h.domain == "sample";
    let title = match h.domain.as_str() {
        "joints" => "Joint values (those not gridded are held here)",
        "sample" => "Joint ranges of the sample",
        _ => "Where inverse kinematics starts",
    };
    let _ = writeln!(out, "<h3>{title}</h3>");
    let rows: Vec<(Option<&str>, Vec<Cell>)> = h
        .joints
        .iter()
        .enumerate()
        .map(|(j, (name, unit))| {
            let (f, u) = shown(unit, false);
            let mut c = vec![txt(name.clone())];
            if sample {
                let lo = h.configuration.get(2 * j).copied().unwrap_or(f64::NAN);
                let hi = h.configuration.get(2 * j + 1).copied().unwrap_or(f64::NAN);
                c.extend([num(sig(lo * f)), num(sig(hi * f))]);
            } else if h.domain == "joints" && h.axes.iter().any(|a| &a.name == name) {
                c.push(txt("gridded"));
            } else {
                let v = h.configuration.get(j).copied().unwrap_or(f64::NAN);
                c.push(num(sig(v * f)));
            }
            c.push(txt(u));
            (None, c)
        })
        .collect();
    let head: Vec<String> = if sample {
        vec!["joint".into(), "from".into(), "to".into(), "unit".into()]
    } else {
        vec!["joint".into(), "value".into(), "unit".into()]
    };
    table(out, &head, &rows);
}

fn statistics(r: &MapRecord, out: &mut String) {
    let s = &r.summary;
    out.push_str("<h2 id=\"statistics\">Statistics</h2>\n");
    let pct = |x: f64| crate::report::number::percent(x, 2);
    let rows = vec![
        (
            None,
            vec![txt("all"), num(s.cells.to_string()), num("100.00")],
        ),
        (
            None,
            vec![
                txt("unreachable"),
                num(s.unreachable.to_string()),
                num(pct(s.unreachable_share)),
            ],
        ),
        (
            None,
            vec![
                txt("near singular"),
                num(s.singular.to_string()),
                num(pct(s.singular_share)),
            ],
        ),
    ];
    let head = ["cells", "count", "share [%]"].map(String::from);
    table(out, &head, &rows);
    let _ = writeln!(
        out,
        "<p class=\"note\">{} of {} cells are unreachable (inverse kinematics did not reach the \
         target; only Cartesian maps have such cells): they are left out of the statistics and \
         blank in the heat map. {} reachable cells are near singular (the tool-point Jacobian has \
         rank below 3 or a condition number above {}); they are counted in the statistics.</p>",
        s.unreachable, s.cells, s.singular, NEAR_SINGULAR_CONDITION
    );
    out.push_str(
        "<h3>Allowed joint error over the reachable cells, all limits at once</h3>\n\
         <p class=\"note\">Per joint, over the cells where it is limited: the smallest, median \
         and largest allowed error.</p>\n",
    );
    let rows: Vec<(Option<&str>, Vec<Cell>)> = s
        .joints
        .iter()
        .map(|j| {
            let (f, u) = shown(&j.unit, true);
            let v = |x: Option<f64>| num(x.map_or("-".to_string(), |x| sig(x * f)));
            let c = vec![
                txt(j.joint.clone()),
                txt(u),
                num(j.limited.to_string()),
                v(j.min),
                v(j.median),
                v(j.max),
            ];
            (None, c)
        })
        .collect();
    let head = ["joint", "unit", "cells limited", "min", "median", "max"].map(String::from);
    table(out, &head, &rows);
}

#[cfg(test)]
mod tests {
    use super::sig;

    #[test]
    fn six_significant_digits() {
        assert_eq!(sig(0.0), "0");
        assert_eq!(sig(1.0), "1.00000");
        assert_eq!(sig(-0.0123456789), "-0.0123457");
        assert_eq!(sig(123456.7), "123457");
        assert_eq!(sig(1.5e-7), "1.50000e-7");
        for v in [0.00012345678, 2.71234567, 98765.4321, 2.5e9] {
            let back: f64 = sig(v).parse().unwrap();
            assert!((back - v).abs() <= 5e-6 * v.abs(), "{v}");
        }
    }
}
