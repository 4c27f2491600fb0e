//! The files of a map: `map.csv` (one row per cell, SI units, streamed), `map.json` (what was
//! mapped, the shard and the statistics), `map.html` (the same, readable, with the heat map
//! inline: [`crate::report::html::map_html`]) and for a whole two-dimensional grid (not a shard)
//! the heat map `map.png` / `map.svg` of the smallest allowed joint error; and the merge of shards.
//!
//! Numbers in the CSV are written in Rust's shortest round-trip form, so reading them back gives
//! the same values: merging shards gives the same statistics and the same bytes as computing the
//! whole map at once.

use crate::batch::map::{self, Domain, MapCell, MapSpec, MapSummary, Shard, SummaryBuilder};
use crate::error::{Error, Result};
use crate::model::Chain;
use crate::report::Staged;
use crate::report::plot::{HeatAxis, HeatMap};
use crate::tolerance::JointTolerance;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::io::{BufRead, Write};
use std::path::{Path, PathBuf};

/// One axis of a map as recorded in `map.json` (SI units).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AxisRecord {
    /// A joint's name, or `x`, `y`, `z`.
    pub name: String,
    /// `rad` or `m`.
    pub unit: String,
    /// The first value.
    pub lo: f64,
    /// The last value.
    pub hi: f64,
    /// The number of values.
    pub count: usize,
}

/// What a map is of: two shards can be merged only when their headers are equal.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MapHeader {
    /// The robot's name.
    pub robot: String,
    /// The chain, e.g. `base_link -> tool0 (RRRRRR)`.
    pub chain: String,
    /// Each joint's name and unit (`rad` or `m`).
    pub joints: Vec<(String, String)>,
    /// `equal-errors` or `equal-effects`.
    pub method: String,
    /// The limited rows and their allowed errors (m or rad).
    pub allowed: Vec<(String, f64)>,
    /// The scale factors of equal errors, if given.
    pub scales: Option<Vec<f64>>,
    /// `joints`, `sample` or `cartesian`.
    pub domain: String,
    /// The grid axes, first varying fastest (empty for a sample).
    pub axes: Vec<AxisRecord>,
    /// The fixed configuration of a joint grid, or the IK seed of a Cartesian map (rad or m).
    pub configuration: Vec<f64>,
    /// A sample's seed.
    pub seed: Option<u64>,
    /// The number of cells of the whole map.
    pub cells: usize,
}

/// `map.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MapRecord {
    /// What was mapped.
    pub map: MapHeader,
    /// Which part: `[index, count]` (1-based).
    pub shard: [usize; 2],
    /// The cells of this part, `first..end`.
    pub first: usize,
    /// One past the last cell.
    pub end: usize,
    /// The statistics of this part.
    pub summary: MapSummary,
}

fn unit_of(chain: &Chain, j: usize) -> &'static str {
    chain.joints()[j].kind.si_unit()
}

/// The header of `spec` on `chain`.
pub fn header(chain: &Chain, spec: &MapSpec) -> MapHeader {
    let joint = |j: usize| chain.joints()[j].name.clone();
    let rec = |name: String, unit: &str, a: &map::GridAxis| AxisRecord {
        name,
        unit: unit.into(),
        lo: a.lo,
        hi: a.hi,
        count: a.count,
    };
    let (domain, axes, configuration, seed) = match &spec.domain {
        Domain::Joints { base, axes } => (
            "joints",
            axes.iter()
                .map(|(j, a)| rec(joint(*j), unit_of(chain, *j), a))
                .collect(),
            base.clone(),
            None,
        ),
        Domain::Sample { seed, bounds, .. } => (
            "sample",
            Vec::new(),
            bounds.iter().flat_map(|(a, b)| [*a, *b]).collect(),
            Some(*seed),
        ),
        Domain::Cartesian { axes, seed } => (
            "cartesian",
            ["x", "y", "z"]
                .iter()
                .zip(axes)
                .map(|(n, a)| rec((*n).into(), "m", a))
                .collect(),
            seed.clone(),
            None,
        ),
    };
    MapHeader {
        robot: chain.robot_name().into(),
        chain: format!(
            "{} -> {} ({})",
            chain.base_link(),
            chain.tip_link(),
            chain.type_string()
        ),
        joints: (0..chain.dof())
            .map(|j| (joint(j), unit_of(chain, j).into()))
            .collect(),
        method: spec.method.name().into(),
        allowed: spec
            .allowed
            .iter()
            .map(|(r, v)| (r.name().into(), v))
            .collect(),
        scales: spec.scales.clone(),
        domain: domain.into(),
        axes,
        configuration,
        seed,
        cells: spec.domain.cells(),
    }
}

/// The CSV header line (with its newline).
pub fn csv_header(h: &MapHeader) -> String {
    let mut cols = vec!["cell".to_string()];
    if h.domain == "cartesian" {
        cols.extend(["target_x [m]", "target_y [m]", "target_z [m]"].map(String::from));
    }
    cols.extend(h.joints.iter().map(|(n, u)| format!("{n} [{u}]")));
    cols.extend(
        [
            "x [m]",
            "y [m]",
            "z [m]",
            "reachable",
            "singular",
            "condition",
        ]
        .map(String::from),
    );
    cols.extend(h.joints.iter().map(|(n, u)| format!("{n} allowed [{u}]")));
    let mut line = cols
        .iter()
        .map(|c| {
            if c.contains([',', '"']) {
                format!("\"{}\"", c.replace('"', "\"\""))
            } else {
                c.clone()
            }
        })
        .collect::<Vec<_>>()
        .join(",");
    line.push('\n');
    line
}

/// One CSV row (with its newline); empty fields for no value.
pub fn csv_row(out: &mut String, c: &MapCell, n: usize) {
    use std::fmt::Write as _;
    let _ = write!(out, "{}", c.index);
    if let Some(t) = c.target {
        let _ = write!(out, ",{},{},{}", t[0], t[1], t[2]);
    }
    for q in &c.q[..n] {
        let _ = write!(out, ",{q}");
    }
    let p = c.point;
    let _ = write!(
        out,
        ",{},{},{},{},{},",
        p[0],
        p[1],
        p[2],
        u8::from(c.reachable),
        u8::from(c.singular)
    );
    if let Some(k) = c.condition {
        let _ = write!(out, "{k}");
    }
    for t in &c.allowed[..n] {
        out.push(',');
        if let JointTolerance::Limited(v) = t {
            let _ = write!(out, "{v}");
        }
    }
    out.push('\n');
}

/// What the statistics and the heat map need of a cell, read back from a CSV row.
fn parse_row(line: &str, n: usize) -> Option<MapCell> {
    let f: Vec<&str> = line.split(',').collect();
    let k = f.len();
    if k < n + 4 {
        return None;
    }
    let mut cell = MapCell {
        index: f[0].parse().ok()?,
        q: [0.0; 8],
        point: [0.0; 3],
        target: None,
        reachable: f[k - n - 3] == "1",
        singular: f[k - n - 2] == "1",
        condition: None,
        allowed: [JointTolerance::Unconstrained; 8],
    };
    for (j, s) in f[k - n..].iter().enumerate() {
        if !s.is_empty() {
            cell.allowed[j] = JointTolerance::Limited(s.parse().ok()?);
        }
    }
    Some(cell)
}

/// Collects what the statistics and the heat map need, cell after cell.
struct Collector {
    n: usize,
    summary: SummaryBuilder,
    plane: Option<Vec<Option<f64>>>,
}

impl Collector {
    fn new(h: &MapHeader) -> Self {
        let plane = (h.axes.iter().filter(|a| a.count > 1).count() == 2).then(Vec::new);
        Self {
            n: h.joints.len(),
            summary: SummaryBuilder::new(h.joints.clone()),
            plane,
        }
    }

    fn add(&mut self, c: &MapCell) {
        self.summary.add(c);
        if let Some(p) = &mut self.plane {
            p.push(c.smallest(self.n));
        }
    }
}

/// The heat map of the smallest allowed joint error, for a grid with exactly two axes of more
/// than one value; deg for revolute chains, mm for prismatic ones, SI when they mix.
fn heat_map(h: &MapHeader, values: Vec<Option<f64>>) -> Option<HeatMap> {
    let axes: Vec<&AxisRecord> = h.axes.iter().filter(|a| a.count > 1).collect();
    let [ax, ay] = axes.as_slice() else {
        return None;
    };
    let show = |a: &AxisRecord| -> (f64, &'static str) {
        if a.unit == "rad" {
            (1f64.to_degrees(), "deg")
        } else {
            (1.0, "m")
        }
    };
    let units: Vec<&str> = h.joints.iter().map(|(_, u)| u.as_str()).collect();
    let (vf, vu) = if units.iter().all(|u| *u == "rad") {
        (1f64.to_degrees(), "deg")
    } else if units.iter().all(|u| *u == "m") {
        (1e3, "mm")
    } else {
        (1.0, "rad or m")
    };
    let (fx, ux) = show(ax);
    let (fy, uy) = show(ay);
    let method = h.method.replace('-', " ");
    Some(HeatMap {
        title: format!("Smallest allowed joint error ({method}), {}", h.robot),
        x_label: format!("{} [{ux}]", ax.name),
        y_label: format!("{} [{uy}]", ay.name),
        value_label: format!("allowed error [{vu}]"),
        x: HeatAxis {
            lo: ax.lo * fx,
            hi: ax.hi * fx,
            count: ax.count,
        },
        y: HeatAxis {
            lo: ay.lo * fy,
            hi: ay.hi * fy,
            count: ay.count,
        },
        values: values.into_iter().map(|v| v.map(|v| v * vf)).collect(),
    })
}

fn io_err(path: &Path) -> impl Fn(std::io::Error) -> Error + '_ {
    move |source| Error::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// Writes `map.json`, `map.html` (and the heat map) from the collected cells, then puts the staged CSV in
/// place: no file is ever partial, and on an error none of the new files is left.
fn finish(
    dir: &Path,
    h: MapHeader,
    shard: Shard,
    first: usize,
    end: usize,
    col: Collector,
    csv: Staged,
) -> Result<MapRecord> {
    let record = MapRecord {
        map: h,
        shard: [shard.index, shard.count],
        first,
        end,
        summary: col.summary.finish(),
    };
    let mut files = vec![("map.json".to_string(), {
        let mut j =
            serde_json::to_vec_pretty(&record).map_err(|e| Error::InvalidInput(e.to_string()))?;
        j.push(b'\n');
        j
    })];
    // Only the whole map gets a heat map: a shard's cells are a strip of it.
    let whole = first == 0 && end == record.map.cells;
    let heat = match col
        .plane
        .filter(|_| whole)
        .and_then(|v| heat_map(&record.map, v))
    {
        Some(hm) => Some(hm.render()?),
        None => None,
    };
    // The page depends only on the record and the heat map: a merge writes the same bytes.
    let html = crate::report::html::map_html(&record, heat.as_ref());
    files.push(("map.html".into(), html.into_bytes()));
    if let Some(r) = heat {
        files.push(("map.png".into(), r.png));
        files.push(("map.svg".into(), r.svg.into_bytes()));
    }
    // The staged CSV joins the same all-or-nothing rename.
    crate::report::write_atomically_with(dir, &files, vec![csv])?;
    Ok(record)
}

/// Computes shard `shard` of `spec` into `dir`: `map.csv` streamed block by block, `map.json`,
/// `map.html`, and the heat map for a two-dimensional grid. `progress` is told the cells done so far.
///
/// # Errors
/// Those of [`map::compute`], and [`Error::Io`] naming the file that could not be written.
pub fn write_map(
    chain: &Chain,
    spec: &MapSpec,
    shard: Shard,
    dir: &Path,
    progress: &dyn Fn(usize),
) -> Result<MapRecord> {
    let h = header(chain, spec);
    let range = shard.range(h.cells);
    std::fs::create_dir_all(dir).map_err(io_err(dir))?;
    let staged = Staged::new(dir, "map.csv");
    let file = std::fs::File::create(staged.tmp()).map_err(io_err(staged.tmp()))?;
    let mut w = std::io::BufWriter::with_capacity(1 << 20, file);
    w.write_all(csv_header(&h).as_bytes())
        .map_err(io_err(staged.tmp()))?;
    let mut col = Collector::new(&h);
    let n = chain.dof();
    let mut done = 0;
    map::compute(chain, spec, range.clone(), &mut |cells| {
        // Formatting the numbers costs more than computing them: in parallel, kept in order.
        let texts: Vec<String> = cells
            .par_chunks(2048)
            .map(|chunk| {
                let mut text = String::with_capacity(chunk.len() * 200);
                for c in chunk {
                    csv_row(&mut text, c, n);
                }
                text
            })
            .collect();
        for t in &texts {
            w.write_all(t.as_bytes()).map_err(io_err(staged.tmp()))?;
        }
        for c in cells {
            col.add(c);
        }
        done += cells.len();
        progress(done);
        Ok(())
    })?;
    let file = w
        .into_inner()
        .map_err(|e| io_err(staged.tmp())(e.into_error()))?;
    file.sync_all().map_err(io_err(staged.tmp()))?;
    finish(dir, h, shard, range.start, range.end, col, staged)
}

/// Joins the shards in `parts` (folders written by [`write_map`]) into `dir`, as if the whole map
/// had been computed at once (the same bytes).
///
/// # Errors
/// [`Error::InvalidInput`] in one line naming the folders: a part that is not a map, parts of
/// different maps, overlapping parts, or missing cells; [`Error::Io`] for files that cannot be
/// read or written.
pub fn merge(parts: &[PathBuf], dir: &Path) -> Result<MapRecord> {
    let bad = |m: String| Error::InvalidInput(m);
    let mut records = Vec::new();
    for p in parts {
        let path = p.join("map.json");
        let text = std::fs::read_to_string(&path).map_err(io_err(&path))?;
        let r: MapRecord = serde_json::from_str(&text).map_err(|e| {
            bad(format!(
                "{} is not a chainacc map record: {e}",
                path.display()
            ))
        })?;
        records.push((p.clone(), r));
    }
    let Some((p0, r0)) = records.first().cloned() else {
        return Err(bad("merge: no parts given".into()));
    };
    if let Some((p, _)) = records.iter().find(|(_, r)| r.map != r0.map) {
        return Err(bad(format!(
            "{} and {} are parts of different maps (robot, limits, method or cells differ)",
            p0.display(),
            p.display()
        )));
    }
    records.sort_by_key(|(_, r)| (r.first, r.end));
    let mut at = 0;
    for (p, r) in &records {
        if r.first < at {
            return Err(bad(format!(
                "{} overlaps another part: cells {}..{} are in both",
                p.display(),
                r.first,
                at.min(r.end)
            )));
        }
        if r.first > at {
            return Err(bad(format!(
                "cells {at}..{} are missing: no part holds them",
                r.first
            )));
        }
        at = r.end;
    }
    if at != r0.map.cells {
        return Err(bad(format!(
            "cells {at}..{} are missing: no part holds them",
            r0.map.cells
        )));
    }
    let h = r0.map.clone();
    let header = csv_header(&h);
    std::fs::create_dir_all(dir).map_err(io_err(dir))?;
    let staged = Staged::new(dir, "map.csv");
    let file = std::fs::File::create(staged.tmp()).map_err(io_err(staged.tmp()))?;
    let mut w = std::io::BufWriter::with_capacity(1 << 20, file);
    w.write_all(header.as_bytes())
        .map_err(io_err(staged.tmp()))?;
    let mut col = Collector::new(&h);
    let n = h.joints.len();
    for (p, r) in &records {
        let path = p.join("map.csv");
        let f = std::fs::File::open(&path).map_err(io_err(&path))?;
        let mut lines = std::io::BufReader::new(f).lines();
        let first = lines.next().transpose().map_err(io_err(&path))?;
        if first.as_deref() != Some(header.trim_end()) {
            return Err(bad(format!(
                "{}: the CSV header does not match its map.json",
                path.display()
            )));
        }
        let mut count = 0;
        for line in lines {
            let line = line.map_err(io_err(&path))?;
            let cell = parse_row(&line, n)
                .filter(|c| c.index == r.first + count)
                .ok_or_else(|| {
                    bad(format!(
                        "{}: row {} is not cell {} of the map",
                        path.display(),
                        count + 2,
                        r.first + count
                    ))
                })?;
            col.add(&cell);
            w.write_all(line.as_bytes())
                .and_then(|_| w.write_all(b"\n"))
                .map_err(io_err(staged.tmp()))?;
            count += 1;
        }
        if count != r.end - r.first {
            return Err(bad(format!(
                "{}: {count} rows for cells {}..{}",
                path.display(),
                r.first,
                r.end
            )));
        }
    }
    let file = w
        .into_inner()
        .map_err(|e| io_err(staged.tmp())(e.into_error()))?;
    file.sync_all().map_err(io_err(staged.tmp()))?;
    finish(dir, h, Shard::WHOLE, 0, r0.map.cells, col, staged)
}
