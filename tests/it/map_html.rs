//! `map.html` of `chainacc map` through the real binary: one self-contained page (well-formed,
//! nothing loaded from elsewhere) with the settings, the statistics (equal to `map.json`'s and to
//! those recomputed here from `map.csv`), the unreachable and near-singular counts, and the heat map
//! inline (the same SVG as `map.svg`); a part and a sample get the page without a heat map.

use crate::common;

use assert_cmd::Command;
use common::cli::{chainacc_within, run_ok};
use common::fixtures::repo;
use serde_json::Value;
use std::path::Path;
use std::time::Duration;

fn chainacc() -> Command {
    chainacc_within(Duration::from_secs(60))
}

fn map(out: &Path, args: &[&str]) {
    let mut c = chainacc();
    c.arg("map")
        .arg(repo("robots/rrr.urdf"))
        .args(args)
        .arg("--out")
        .arg(out);
    run_ok(&mut c);
}

fn num(s: &str) -> f64 {
    s.parse().unwrap_or_else(|_| panic!("not a number: '{s}'"))
}

/// The page parsed as XML (it is written well-formed), after its doctype; checks that it loads
/// nothing: no URL but the SVG namespace, no scripts, links, images or frames, no `src`, and no
/// `href` but links within the page.
fn self_contained(html: &str) -> roxmltree::Document<'_> {
    assert!(html.starts_with("<!DOCTYPE html>\n"), "no doctype");
    assert!(html.ends_with("</html>\n"));
    let rest = html.replace("http://www.w3.org/2000/svg", "");
    assert!(!rest.contains("http://") && !rest.contains("https://"));
    let doc = roxmltree::Document::parse(html.trim_start_matches("<!DOCTYPE html>"))
        .unwrap_or_else(|e| panic!("map.html: {e}"));
    assert_eq!(doc.root_element().tag_name().name(), "html");
    for tag in ["script", "link", "img", "iframe", "object", "embed"] {
        assert!(
            !doc.descendants().any(|n| n.has_tag_name(tag)),
            "map.html has a <{tag}>"
        );
    }
    for n in doc.descendants() {
        assert!(n.attribute("src").is_none(), "a src attribute");
        if let Some(h) = n.attribute("href") {
            assert!(h.starts_with('#'), "href {h}");
        }
    }
    doc
}

/// The body rows (cell texts) of the first table whose header row holds `column`.
fn table_with(doc: &roxmltree::Document, column: &str) -> Vec<Vec<String>> {
    let t = doc
        .descendants()
        .filter(|n| n.has_tag_name("table"))
        .find(|t| {
            t.descendants()
                .any(|n| n.has_tag_name("th") && n.text() == Some(column))
        })
        .unwrap_or_else(|| panic!("no table with a column '{column}'"));
    t.descendants()
        .filter(|n| n.has_tag_name("tr") && n.children().any(|c| c.has_tag_name("td")))
        .map(|r| {
            r.children()
                .filter(|c| c.is_element())
                .map(|c| c.text().unwrap_or("").to_string())
                .collect()
        })
        .collect()
}

/// Per joint (min, median, max, limited) recomputed from `map.csv`'s last `n` columns over the
/// reachable cells.
fn csv_statistics(dir: &Path, n: usize) -> Vec<(f64, f64, f64, usize)> {
    let text = std::fs::read_to_string(dir.join("map.csv")).unwrap();
    let mut values = vec![Vec::new(); n];
    for line in text.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let k = f.len();
        if f[k - n - 3] != "1" {
            continue;
        }
        for (j, s) in f[k - n..].iter().enumerate() {
            if !s.is_empty() {
                values[j].push(num(s));
            }
        }
    }
    values
        .into_iter()
        .map(|mut v| {
            v.sort_by(f64::total_cmp);
            let k = v.len();
            let median = if k % 2 == 1 {
                v[k / 2]
            } else {
                0.5 * (v[k / 2 - 1] + v[k / 2])
            };
            (v[0], median, v[k - 1], k)
        })
        .collect()
}

/// The statistics tables of the page against `map.json` and against `map.csv` (6 significant
/// digits in the page: a relative difference of at most 5e-6).
fn statistics_match(doc: &roxmltree::Document, dir: &Path) {
    let json: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("map.json")).unwrap()).unwrap();
    let s = &json["summary"];
    let counts = table_with(doc, "share [%]");
    let count = |row: &str| -> (u64, f64) {
        let r = counts.iter().find(|r| r[0] == row).unwrap();
        (num(&r[1]) as u64, num(&r[2]))
    };
    assert_eq!(count("all").0, s["cells"].as_u64().unwrap());
    for (row, key) in [
        ("unreachable", "unreachable"),
        ("near singular", "singular"),
    ] {
        let (k, pct) = count(row);
        assert_eq!(k, s[key].as_u64().unwrap(), "{row}");
        let share = s[&format!("{key}_share")].as_f64().unwrap();
        assert!((pct - 100.0 * share).abs() <= 0.005 + 1e-12, "{row} share");
    }
    let joints = table_with(doc, "median");
    let from_csv = csv_statistics(dir, joints.len());
    let close = |shown: &str, si: f64, factor: f64, what: &str| {
        let v = num(shown) / factor;
        assert!((v - si).abs() <= 5e-6 * si.abs(), "{what}: {v} vs {si}");
    };
    for (j, (row, csv)) in joints.iter().zip(&from_csv).enumerate() {
        let js = &s["joints"][j];
        assert_eq!(row[0], js["joint"].as_str().unwrap());
        let factor = match (js["unit"].as_str().unwrap(), row[1].as_str()) {
            ("rad", "deg") => 1f64.to_degrees(),
            ("m", "mm") => 1e3,
            (u, shown) => panic!("joint {j}: {u} shown in {shown}"),
        };
        assert_eq!(num(&row[2]) as u64, js["limited"].as_u64().unwrap());
        assert_eq!(num(&row[2]) as usize, csv.3);
        for (c, key, recomputed) in [(3, "min", csv.0), (4, "median", csv.1), (5, "max", csv.2)] {
            let si = js[key].as_f64().unwrap();
            assert_eq!(si, recomputed, "joint {j} {key}: map.json against map.csv");
            close(&row[c], si, factor, key);
        }
    }
}

fn svgs<'a>(doc: &'a roxmltree::Document) -> Vec<roxmltree::Node<'a, 'a>> {
    doc.descendants()
        .filter(|n| n.tag_name().name() == "svg")
        .collect()
}

#[test]
fn a_grid_page_holds_the_settings_statistics_and_heat_map() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("m");
    map(
        &out,
        &[
            "--deg",
            "--grid",
            "joint2=-80:80:9,joint3=-170:170:7",
            "--joints",
            "15,0,0",
            "--allowed",
            "7.5mm,7.5mm,12.5mm",
            "--method",
            "equal-effects",
        ],
    );
    let html = std::fs::read_to_string(out.join("map.html")).unwrap();
    let doc = self_contained(&html);
    statistics_match(&doc, &out);

    // The heat map is map.svg itself, inline (labelled for screen readers).
    assert_eq!(svgs(&doc).len(), 1, "inline SVG figures");
    let svg = std::fs::read_to_string(out.join("map.svg")).unwrap();
    let body = svg.trim().strip_prefix("<svg ").unwrap();
    assert!(
        html.contains(body),
        "the inline heat map differs from map.svg"
    );
    assert!(html.contains("<svg role=\"img\" aria-label=\"Smallest allowed joint error"));

    // The settings: method, limits in mm, both axes in deg, the joint held at 15 deg.
    let facts = table_with(&doc, "allowed |error|");
    let limits: Vec<(String, f64)> = facts.iter().map(|r| (r[0].clone(), num(&r[1]))).collect();
    assert_eq!(
        limits,
        [("x".into(), 7.5), ("y".into(), 7.5), ("z".into(), 12.5)]
    );
    assert!(html.contains("<td class=\"text\">equal-effects</td>"));
    let axes = table_with(&doc, "values");
    assert_eq!(axes[0][..4], ["joint2", "-80.0000", "80.0000", "9"]);
    assert_eq!(axes[1][..4], ["joint3", "-170.000", "170.000", "7"]);
    let held = table_with(&doc, "value");
    assert_eq!(held[0][..2], ["joint1", "15.0000"]);
    assert_eq!(held[1][1], "gridded");

    // The same run writes the same bytes (no date in the page).
    let again = d.path().join("again");
    map(
        &again,
        &[
            "--deg",
            "--grid",
            "joint2=-80:80:9,joint3=-170:170:7",
            "--joints",
            "15,0,0",
            "--allowed",
            "7.5mm,7.5mm,12.5mm",
            "--method",
            "equal-effects",
        ],
    );
    assert_eq!(
        std::fs::read(again.join("map.html")).unwrap(),
        html.as_bytes()
    );
}

#[test]
fn a_box_page_counts_the_unreachable_cells() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("m");
    map(
        &out,
        &[
            "--box",
            "x=-4:4:9,y=-1:4:6,z=1.5",
            "--joints",
            "15,37,-79",
            "--deg",
            "--allowed",
            "7.5mm,7.5mm,12.5mm",
        ],
    );
    let html = std::fs::read_to_string(out.join("map.html")).unwrap();
    let doc = self_contained(&html);
    statistics_match(&doc, &out);
    let json: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("map.json")).unwrap()).unwrap();
    let unreachable = json["summary"]["unreachable"].as_u64().unwrap();
    // Some cells of the box are out of the arm's reach, some within.
    assert!(unreachable > 0 && unreachable < 54, "{unreachable}");
    assert!(html.contains(&format!("{unreachable} of 54 cells are unreachable")));
    assert_eq!(svgs(&doc).len(), 1);
    let axes = table_with(&doc, "values");
    assert_eq!(axes.len(), 3);
    assert_eq!(axes[2][..4], ["z", "1.50000", "1.50000", "1"]);
}

#[test]
fn a_part_and_a_sample_get_the_page_without_a_heat_map() {
    let d = tempfile::tempdir().unwrap();
    let part = d.path().join("p");
    map(
        &part,
        &[
            "--grid",
            "joint2=-1:1:5,joint3=-2:2:4",
            "--allowed",
            "0.0075,0.0075,0.0125",
            "--shard",
            "2/3",
        ],
    );
    let html = std::fs::read_to_string(part.join("map.html")).unwrap();
    let doc = self_contained(&html);
    statistics_match(&doc, &part);
    assert!(svgs(&doc).is_empty());
    assert!(!part.join("map.svg").exists());
    assert!(html.contains("2 of 3 (cells 6..13)"), "the part is named");
    assert!(html.contains("No heat map: this is one part of a map"));

    let sample = d.path().join("s");
    map(
        &sample,
        &[
            "--sample",
            "40",
            "--seed",
            "3",
            "--allowed",
            "0.0075,0.0075,0.0125",
        ],
    );
    let html = std::fs::read_to_string(sample.join("map.html")).unwrap();
    let doc = self_contained(&html);
    statistics_match(&doc, &sample);
    assert!(svgs(&doc).is_empty());
    assert!(html.contains("40 configurations drawn uniformly within the joint limits, seed 3"));
    let ranges = table_with(&doc, "from");
    assert_eq!(ranges.len(), 3, "one range per joint");
}
