//! The figures and the HTML report of `analyze`, through the real binary: the bundled default run
//! (the paper's R-R-R robot with trajectories AB, CD and DE, all timed) in an empty temporary
//! folder.

use chainacc::report::plot::{JOINTS_HEIGHT, MOTION_HEIGHT, TOLERANCES_METHODS_HEIGHT, WIDTH};
use std::collections::HashSet;
use std::path::{Path, PathBuf};

use crate::common;
use common::cli::chainacc;

const TRAJECTORIES: [&str; 3] = ["AB", "CD", "DE"];
const JOINTS: [&str; 3] = ["joint1", "joint2", "joint3"];

/// Runs `chainacc analyze --out out` in `dir` and returns the output folder.
fn analyze(dir: &Path) -> PathBuf {
    chainacc()
        .current_dir(dir)
        .args(["analyze", "--out", "out"])
        .assert()
        .success();
    dir.join("out")
}

/// The figure files of the default run with their documented sizes (the config has two methods)
/// and the texts their legends must hold: the joints, or the axes of the motion figures.
fn figures() -> Vec<(String, u32, u32, &'static [&'static str])> {
    const MOTION: [&str; 4] = ["x", "y", "z", "magnitude"];
    const MOTION_ERRORS: [&str; 7] = [
        "x",
        "y",
        "z",
        "worst-case band",
        "RSS band",
        "maximum (turning value, eq. 58)",
        "minimum (turning value, eq. 58)",
    ];
    const TORQUES: [&str; 3] = [
        "nominal torque",
        "worst case",
        "maximum (turning value, eq. 58)",
    ];
    let torques = chainacc::report::torques::figure_height(JOINTS.len());
    TRAJECTORIES
        .iter()
        .flat_map(|t| {
            [
                (format!("{t}_joints"), WIDTH, JOINTS_HEIGHT, &JOINTS[..]),
                (
                    format!("{t}_tolerances"),
                    WIDTH,
                    TOLERANCES_METHODS_HEIGHT,
                    &JOINTS[..],
                ),
                (format!("{t}_motion"), WIDTH, MOTION_HEIGHT, &MOTION[..]),
                // Issue 11: the velocity and acceleration errors with their bands.
                (
                    format!("{t}_motion_errors"),
                    WIDTH,
                    MOTION_HEIGHT,
                    &MOTION_ERRORS[..],
                ),
                (format!("{t}_torques"), WIDTH, torques, &TORQUES[..]),
            ]
        })
        .collect()
}

fn check_png(path: &Path, width: u32, height: u32) {
    let file = std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let decoder = png::Decoder::new(std::io::BufReader::new(file));
    let mut reader = decoder.read_info().expect("a PNG header");
    let mut buf = vec![0; reader.output_buffer_size().expect("a buffer size")];
    let info = reader.next_frame(&mut buf).expect("PNG image data");
    let name = path.display();
    assert_eq!((info.width, info.height), (width, height), "{name}: size");
    assert_eq!(info.color_type, png::ColorType::Rgb, "{name}: colour type");
    let pixels: Vec<[u8; 3]> = buf[..info.buffer_size()]
        .chunks_exact(3)
        .map(|p| [p[0], p[1], p[2]])
        .collect();
    let colours: HashSet<[u8; 3]> = pixels.iter().copied().collect();
    assert!(colours.len() > 2, "{name}: only {} colours", colours.len());
    let dark = pixels.iter().filter(|p| p.iter().all(|&c| c < 80)).count();
    assert!(
        dark > 2000,
        "{name}: only {dark} dark (text or axis) pixels"
    );
    let white = pixels.iter().filter(|p| **p == [255, 255, 255]).count();
    assert!(
        white > pixels.len() / 2,
        "{name}: the background is not white"
    );
}

fn check_svg(path: &Path, width: u32, height: u32, legend: &[&str]) {
    let text = std::fs::read_to_string(path).unwrap();
    let name = path.display();
    let doc = roxmltree::Document::parse(&text).unwrap_or_else(|e| panic!("{name}: {e}"));
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "svg", "{name}");
    assert_eq!(root.attribute("width"), Some(width.to_string().as_str()));
    assert_eq!(root.attribute("height"), Some(height.to_string().as_str()));
    let texts: Vec<String> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| n.text().unwrap_or("").trim().to_string())
        .collect();
    for j in legend {
        assert!(
            texts
                .iter()
                .any(|t| t == j || t.contains(&format!("{j} ")) || t.ends_with(j)),
            "{name}: no legend text names {j}: {texts:?}"
        );
    }
    for bad in ["inf", "NaN"] {
        assert!(
            !texts.iter().any(|t| t.contains(bad)),
            "{name}: a text says {bad}"
        );
    }
    // Angles in deg, or torques in N m (the torque figures of the dynamics section, issue 12).
    assert!(
        texts.iter().any(|t| t.contains("deg") || t.contains("N m")),
        "{name}: no unit in the labels"
    );
}

fn check_report(path: &Path) {
    let html = std::fs::read_to_string(path).unwrap();
    assert!(html.starts_with("<!DOCTYPE html>\n"), "no doctype");
    let body = html.trim_start_matches("<!DOCTYPE html>");
    let doc = roxmltree::Document::parse(body).unwrap_or_else(|e| panic!("report.html: {e}"));
    assert_eq!(doc.root_element().tag_name().name(), "html");

    // Nothing is loaded from elsewhere: no URL but the SVG namespace, no scripts or links.
    let rest = html.replace("http://www.w3.org/2000/svg", "");
    assert!(!rest.contains("http://") && !rest.contains("https://"));
    for tag in ["script", "link", "img", "iframe"] {
        assert!(
            !doc.descendants().any(|n| n.has_tag_name(tag)),
            "report.html has a <{tag}>"
        );
    }
    assert!(!doc.descendants().any(|n| n.attribute("src").is_some()));

    // Every figure is inline: six per timed trajectory (joints, tolerances, motion, pose error of
    // the geometric errors, since issue 11 the velocity and acceleration errors, and the torques of
    // the dynamics section), each naming its trajectory in the title, and the Pareto figure of P0.
    let svgs: Vec<_> = doc
        .descendants()
        .filter(|n| n.tag_name().name() == "svg")
        .collect();
    assert_eq!(svgs.len(), 6 * TRAJECTORIES.len() + 1, "inline SVG figures");
    for t in TRAJECTORIES {
        let n = svgs
            .iter()
            .filter(|s| {
                s.attribute("aria-label")
                    .is_some_and(|l| l.starts_with(&format!("{t}:")))
            })
            .count();
        assert_eq!(n, 6, "figures of trajectory {t}");
    }

    // The paper's number, the highlighted corners, the chosen branch and the config.
    assert!(html.contains("0.2593679"));
    let outside = doc
        .descendants()
        .filter(|n| n.has_tag_name("tr") && n.attribute("class") == Some("outside"))
        .count();
    assert!(outside >= 2, "only {outside} highlighted corner rows");
    assert!(
        doc.descendants()
            .any(|n| n.has_tag_name("tr") && n.attribute("class") == Some("chosen"))
    );
    let pre = doc
        .descendants()
        .find(|n| n.has_tag_name("pre"))
        .and_then(|n| n.text())
        .expect("the config in a <pre>");
    assert!(pre.contains("trajectories:") && pre.contains("7.5 mm"));
}

#[test]
fn analyze_writes_figures_and_a_self_contained_report() {
    let dir = tempfile::tempdir().unwrap();
    let out = analyze(dir.path());
    for (stem, w, h, legend) in figures() {
        check_png(&out.join(format!("{stem}.png")), w, h);
        check_svg(&out.join(format!("{stem}.svg")), w, h, legend);
    }
    check_report(&out.join("report.html"));

    // The same run gives the same bytes (no date, no randomness).
    let again = tempfile::tempdir().unwrap();
    let out2 = analyze(again.path());
    for (stem, _, _, _) in figures() {
        for ext in ["png", "svg"] {
            let f = format!("{stem}.{ext}");
            assert!(
                std::fs::read(out.join(&f)).unwrap() == std::fs::read(out2.join(&f)).unwrap(),
                "{f} differs between two runs"
            );
        }
    }
    assert_eq!(
        std::fs::read(out.join("report.html")).unwrap(),
        std::fs::read(out2.join("report.html")).unwrap()
    );
}

/// The figures of the bundled `geometric_errors:` section: the pose error along every trajectory
/// and the Pareto figure of P0, as PNG and SVG of the documented sizes, the same in two runs.
#[test]
fn analyze_writes_the_geometric_error_figures() {
    use chainacc::report::geometric::{CONTRIBUTIONS_HEIGHT, POSE_ERROR_HEIGHT};
    let dir = tempfile::tempdir().unwrap();
    let out = analyze(dir.path());
    let mut stems: Vec<(String, u32)> = TRAJECTORIES
        .iter()
        .map(|t| (format!("{t}_pose_error"), POSE_ERROR_HEIGHT))
        .collect();
    stems.push(("P0_contributions".into(), CONTRIBUTIONS_HEIGHT));
    for (stem, h) in &stems {
        check_png(&out.join(format!("{stem}.png")), WIDTH, *h);
        let svg = std::fs::read_to_string(out.join(format!("{stem}.svg"))).unwrap();
        let doc = roxmltree::Document::parse(&svg).unwrap();
        assert_eq!(
            doc.root_element().attribute("height"),
            Some(h.to_string().as_str())
        );
        assert!(svg.contains("mm") || svg.contains("%"), "{stem}: no unit");
        assert!(!svg.contains("NaN") && !svg.contains(">inf"), "{stem}");
    }
    assert!(
        std::fs::read_to_string(out.join("P0_contributions.svg"))
            .unwrap()
            .contains("joint2.q")
    );
    let csv = std::fs::read_to_string(out.join("AB_geometric.csv")).unwrap();
    assert!(csv.starts_with("u,s_m,linear_dx_m,"));
    assert_eq!(csv.lines().count(), 52);
}

/// A filled polygon (a marker symbol) or a polyline (a curve, or a piece of one) of an SVG, in
/// document order: its colour (`fill` or `stroke`) and its points (px).
enum Shape {
    Polygon(String, Vec<(f64, f64)>),
    Polyline(String, Vec<(f64, f64)>),
}

fn shapes(svg: &str) -> Vec<Shape> {
    let doc = roxmltree::Document::parse(svg).unwrap();
    let points = |n: &roxmltree::Node| -> Vec<(f64, f64)> {
        n.attribute("points")
            .unwrap_or("")
            .split_whitespace()
            .map(|p| {
                let (x, y) = p.split_once(',').unwrap();
                (x.parse().unwrap(), y.parse().unwrap())
            })
            .collect()
    };
    doc.descendants()
        .filter_map(|n| match n.tag_name().name() {
            "polygon" => Some(Shape::Polygon(n.attribute("fill")?.to_string(), points(&n))),
            "polyline" => Some(Shape::Polyline(
                n.attribute("stroke")?.to_string(),
                points(&n),
            )),
            _ => None,
        })
        .collect()
}

/// The fill of the legend's marker symbols.
const LEGEND_GREY: &str = "#5A5A5A";

/// One marker drawn: its centre (the middle of its bounding box, px), colour, and whether it
/// points up (a maximum).
struct Drawn {
    centre: (f64, f64),
    color: String,
    up: bool,
}

/// Checks the markers of `svg` against `expected` (in drawing order: whether a maximum, and the
/// sample) and returns them: as many as expected, each of its shape, centred on vertex `sample`
/// of the nearest curve drawn before it in its colour with `samples` vertices (the solid
/// series of its panel).
fn check_markers(what: &str, svg: &str, expected: &[(bool, usize)], samples: usize) -> Vec<Drawn> {
    let shapes = shapes(svg);
    let mut out = Vec::new();
    for (i, s) in shapes.iter().enumerate() {
        let Shape::Polygon(fill, pts) = s else {
            continue;
        };
        if fill == LEGEND_GREY {
            continue;
        }
        assert_eq!(pts.len(), 3, "{what}: a marker is a triangle");
        let (lo, hi) = pts.iter().fold(
            (
                (f64::INFINITY, f64::INFINITY),
                (f64::NEG_INFINITY, f64::NEG_INFINITY),
            ),
            |(lo, hi), p| {
                (
                    (lo.0.min(p.0), lo.1.min(p.1)),
                    (hi.0.max(p.0), hi.1.max(p.1)),
                )
            },
        );
        let centre = (0.5 * (lo.0 + hi.0), 0.5 * (lo.1 + hi.1));
        // Up: one vertex at the top (the smallest SVG y), two at the bottom.
        let up = pts.iter().filter(|p| p.1 == lo.1).count() == 1;
        let k = out.len();
        assert!(
            k < expected.len(),
            "{what}: more markers than turning values"
        );
        let (max, sample) = expected[k];
        assert_eq!(up, max, "{what}: marker {k} points the wrong way");
        let curve = shapes[..i]
            .iter()
            .rev()
            .find_map(|s| match s {
                Shape::Polyline(c, p) if c == fill && p.len() == samples => Some(p),
                _ => None,
            })
            .unwrap_or_else(|| panic!("{what}: no curve of colour {fill} before marker {k}"));
        let v = curve[sample];
        assert!(
            (v.0 - centre.0).abs() <= 1.0 && (v.1 - centre.1).abs() <= 1.0,
            "{what}: marker {k} at {centre:?}, its sample {sample} on the curve at {v:?}"
        );
        out.push(Drawn {
            centre,
            color: fill.clone(),
            up,
        });
    }
    assert_eq!(
        out.len(),
        expected.len(),
        "{what}: markers vs turning values"
    );
    out
}

/// Least-squares `px = a + b v` over `(v, px)`; returns `b` and the largest residual (px).
fn affine(points: &[(f64, f64)]) -> (f64, f64) {
    let n = points.len() as f64;
    let (mv, mp) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), p| (a + p.0 / n, b + p.1 / n));
    let (sxy, sxx) = points.iter().fold((0.0, 0.0), |(a, b), p| {
        (a + (p.0 - mv) * (p.1 - mp), b + (p.0 - mv).powi(2))
    });
    let b = sxy / sxx;
    let worst = points
        .iter()
        .map(|p| (mp + b * (p.0 - mv) - p.1).abs())
        .fold(0.0, f64::max);
    (b, worst)
}

/// The PNG's pixel at `(x, y)` (px).
fn pixel(png: &[u8], w: usize, x: f64, y: f64) -> [u8; 3] {
    let i = (y.round() as usize * w + x.round() as usize) * 3;
    [png[i], png[i + 1], png[i + 2]]
}

fn decode(path: &Path) -> (Vec<u8>, usize) {
    let file = std::fs::File::open(path).unwrap();
    let mut reader = png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    (buf, info.width as usize)
}

fn hex(c: [u8; 3]) -> String {
    format!("#{:02X}{:02X}{:02X}", c[0], c[1], c[2])
}

/// Issue 11, item 4: the turning values (eq. 58) of every plotted error component are marked on
/// the figures, one source with the JSON (and so the `_turning.csv`): on the motion-error figure
/// a maximum and a minimum of `dvx .. dalphaz`, each at its sample's vertex of its curve, in
/// one affine axis mapping per panel (time to px, value to px, fitted over the panel's markers);
/// the worst-case pose bounds on the pose-error figure; the nominal torques on the torque
/// figure. The PNG has the marker's colour at every SVG marker's centre.
#[test]
fn turning_values_are_marked_where_they_occur() {
    let dir = tempfile::tempdir().unwrap();
    let out = analyze(dir.path());
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let a = &summary["analysis"];
    let extremes = |list: &serde_json::Value, name: &str| -> Option<[(bool, usize, f64, f64); 2]> {
        let r = list.as_array()?.iter().find(|r| r["name"] == name)?;
        let e = |w: &str, max: bool| {
            (
                max,
                r[w]["sample"].as_u64().unwrap() as usize,
                r[w]["t"].as_f64().unwrap_or(f64::NAN),
                r[w]["value"].as_f64().unwrap(),
            )
        };
        Some([e("max", true), e("min", false)])
    };
    for (ti, t) in a["trajectories"].as_array().unwrap().iter().enumerate() {
        let name = t["name"].as_str().unwrap();
        let samples = t["samples"].as_array().unwrap().len();
        let turning = &t["turning"];
        // The motion-error figure: per panel, per axis, max then min.
        let mut expected = Vec::new();
        let mut panels = Vec::new();
        for prefix in ["dv", "dw", "da", "dalpha"] {
            let mut panel = Vec::new();
            for (i, axis) in ["x", "y", "z"].iter().enumerate() {
                let Some(e) = extremes(turning, &format!("{prefix}{axis}")) else {
                    continue;
                };
                for x in e {
                    expected.push((x.0, x.1));
                    panel.push((i, x.2, x.3));
                }
            }
            panels.push(panel);
        }
        assert_eq!(
            expected.len(),
            24,
            "{name}: 12 components with turning values"
        );
        let stem = format!("{name}_motion_errors");
        let svg = std::fs::read_to_string(out.join(format!("{stem}.svg"))).unwrap();
        let drawn = check_markers(&stem, &svg, &expected, samples);
        let mut k = 0;
        for panel in &panels {
            let mut xs = Vec::new();
            let mut ys = Vec::new();
            for &(axis, time, value) in panel {
                let d = &drawn[k];
                assert_eq!(d.color, hex(chainacc::report::plot::joint_color(axis)));
                xs.push((time, d.centre.0));
                ys.push((value, d.centre.1));
                k += 1;
            }
            let (bx, rx) = affine(&xs);
            let (by, ry) = affine(&ys);
            assert!(
                bx > 0.0 && rx <= 1.0,
                "{stem}: time to px: slope {bx}, off by {rx} px"
            );
            assert!(
                by < 0.0 && ry <= 1.0,
                "{stem}: value to px: slope {by}, off by {ry} px"
            );
        }
        let (png, w) = decode(&out.join(format!("{stem}.png")));
        for d in &drawn {
            let p = pixel(&png, w, d.centre.0, d.centre.1);
            // Another marker may cover it (several extremes at one sample, e.g. zero at t = 0).
            assert!(
                drawn.iter().any(|o| {
                    let near = (o.centre.0 - d.centre.0).hypot(o.centre.1 - d.centre.1) <= 14.0;
                    near && hex(p) == o.color
                }),
                "{stem}: PNG pixel {p:?} at {:?} is no marker's colour ({}, up {})",
                d.centre,
                d.color,
                d.up
            );
        }

        // The pose-error figure: the worst-case bounds |d| and |delta|, then the signed
        // components dx .. drz, each on its curve.
        let expected: Vec<(bool, usize)> = [
            "worst |d|",
            "worst |delta|",
            "dx",
            "dy",
            "dz",
            "drx",
            "dry",
            "drz",
        ]
        .iter()
        .flat_map(|q| extremes(turning, q).unwrap())
        .map(|x| (x.0, x.1))
        .collect();
        let stem = format!("{name}_pose_error");
        let svg = std::fs::read_to_string(out.join(format!("{stem}.svg"))).unwrap();
        check_markers(&stem, &svg, &expected, samples);

        // The torque figure: the nominal torque of every joint.
        let d = &a["dynamics"]["trajectories"][ti];
        assert_eq!(d["name"], name);
        let expected: Vec<(bool, usize)> = JOINTS
            .iter()
            .flat_map(|j| extremes(&d["turning"], &format!("{j}.tau")).unwrap())
            .map(|x| (x.0, x.1))
            .collect();
        let stem = format!("{name}_torques");
        let svg = std::fs::read_to_string(out.join(format!("{stem}.svg"))).unwrap();
        let states = d["t"].as_array().unwrap().len();
        check_markers(&stem, &svg, &expected, states);
    }
}

/// Renders report.html with headless Chromium: the page must load without network and paint
/// something. Ignored unless asked for, since CI has no Chromium (Debian's `chromium` package);
/// asked for, it fails without it.
#[test]
#[ignore = "needs headless Chromium: cargo test --release -- --ignored report_renders_in_chromium"]
fn report_renders_in_chromium() {
    let chromium = ["/usr/bin/chromium", "/usr/bin/chromium-browser"]
        .iter()
        .map(Path::new)
        .find(|p| p.is_file())
        .expect("headless Chromium at /usr/bin/chromium (Debian's chromium package)");
    let dir = tempfile::tempdir().unwrap();
    let out = analyze(dir.path());
    let shot = dir.path().join("report.png");
    let status = std::process::Command::new(chromium)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--hide-scrollbars",
            "--window-size=1200,2000",
        ])
        .arg(format!("--screenshot={}", shot.display()))
        .arg(format!(
            "--user-data-dir={}",
            dir.path().join("profile").display()
        ))
        .arg(format!("file://{}", out.join("report.html").display()))
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .status()
        .expect("chromium runs");
    assert!(status.success(), "chromium failed: {status}");
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&shot).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!((info.width, info.height), (1200, 2000));
    let px = info.color_type.samples();
    let colours: HashSet<&[u8]> = buf[..info.buffer_size()].chunks_exact(px).collect();
    assert!(colours.len() > 20, "the screenshot is nearly blank");
}

/// The Pareto figure of P0 names its parameters under its bars, largest share first (the order of
/// summary.json's contributions, each panel its own), draws each share as a filled bar, and has
/// no numbered x axis (it read "1.0, 2.0, ..." with the names only in a colour legend).
#[test]
fn pareto_figure_names_every_bar_on_its_axis() {
    let dir = tempfile::tempdir().unwrap();
    let out = analyze(dir.path());
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let c = &v["analysis"]["points"][0]["geometric"]["direct"]["contributions"];
    let svg = std::fs::read_to_string(out.join("P0_contributions.svg")).unwrap();
    let doc = roxmltree::Document::parse(&svg).unwrap();
    // The upright names under the bars, in drawing order (the y-axis labels are upright too).
    let names: Vec<(f64, String)> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter(|n| {
            n.attribute("transform")
                .is_some_and(|t| t.starts_with("rotate(270"))
        })
        .map(|n| {
            let x: f64 = n.attribute("x").unwrap().parse().unwrap();
            (x, n.text().unwrap_or("").trim().to_string())
        })
        .filter(|(_, t)| !t.starts_with("share of the variance"))
        .collect();
    let mut at = 0;
    for key in ["position", "orientation"] {
        let expected: Vec<&str> = c[key]
            .as_array()
            .unwrap()
            .iter()
            .filter(|s| s["share"].as_f64().unwrap() > 0.0)
            .take(10)
            .map(|s| s["parameter"].as_str().unwrap())
            .collect();
        assert!(expected.len() >= 4, "{key}: {expected:?}");
        let drawn = &names[at..at + expected.len()];
        let texts: Vec<&str> = drawn.iter().map(|(_, t)| t.as_str()).collect();
        assert_eq!(texts, expected, "{key}");
        // Evenly spaced from left to right, one per bar.
        let steps: Vec<f64> = drawn.windows(2).map(|w| w[1].0 - w[0].0).collect();
        assert!(
            steps
                .iter()
                .all(|&d| d > 20.0 && (d - steps[0]).abs() <= 1.0),
            "{steps:?}"
        );
        at += expected.len();
    }
    assert_eq!(at, names.len(), "{names:?}");
    // One filled bar per name, all of one colour.
    let bars: Vec<String> = doc
        .descendants()
        .filter(|n| n.has_tag_name("polygon"))
        .filter_map(|n| n.attribute("fill").map(String::from))
        .collect();
    assert_eq!(bars.len(), names.len(), "{bars:?}");
    assert!(bars.iter().all(|b| b == &bars[0]), "{bars:?}");
    // No numbered x axis.
    let texts: Vec<&str> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text())
        .map(str::trim)
        .collect();
    assert!(
        !texts.contains(&"1.0") && !texts.contains(&"2.0"),
        "{texts:?}"
    );
}
