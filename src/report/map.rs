//! Writing the files of a map: `map.csv` (one row per cell, SI units, streamed), `map.json` (what
//! was mapped, the shard and the statistics), `map.html` (the same, readable, with the heat map
//! inline: [`crate::report::html::map_html`]) and for a whole two-dimensional grid (not a shard)
//! the heat map `map.png` / `map.svg` of the smallest allowed joint error; of a computed map
//! ([`write_map`]) or of shards joined ([`write_merged`]).
//!
//! What the files hold, and reading shards back, is the map's own
//! ([`crate::batch::map::record`], [`crate::batch::map::merge`]); all files of one call are
//! written all or none.

use crate::batch::map::merge::Parts;
use crate::batch::map::record::{AxisRecord, MapHeader, MapRecord, csv_header, csv_row, header};
use crate::batch::map::{self, MapCell, MapSpec, Shard, SummaryBuilder};
use crate::error::{Error, Result};
use crate::model::Chain;
use crate::report::Staged;
use crate::report::plot::{HeatAxis, HeatMap};
use rayon::prelude::*;
use std::io::Write;
use std::path::Path;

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

/// Writes the map joined from `parts` ([`Parts::read`]) into `dir`, as if the whole map had been
/// computed at once (the same bytes).
///
/// # Errors
/// Those of [`Parts::rows`], and [`Error::Io`] for files that cannot be written.
pub fn write_merged(parts: &Parts, dir: &Path) -> Result<MapRecord> {
    let h = parts.header().clone();
    std::fs::create_dir_all(dir).map_err(io_err(dir))?;
    let staged = Staged::new(dir, "map.csv");
    let file = std::fs::File::create(staged.tmp()).map_err(io_err(staged.tmp()))?;
    let mut w = std::io::BufWriter::with_capacity(1 << 20, file);
    w.write_all(csv_header(&h).as_bytes())
        .map_err(io_err(staged.tmp()))?;
    let mut col = Collector::new(&h);
    parts.rows(&mut |line, cell| {
        col.add(cell);
        w.write_all(line.as_bytes())
            .and_then(|_| w.write_all(b"\n"))
            .map_err(io_err(staged.tmp()))
    })?;
    let file = w
        .into_inner()
        .map_err(|e| io_err(staged.tmp())(e.into_error()))?;
    file.sync_all().map_err(io_err(staged.tmp()))?;
    let cells = h.cells;
    finish(dir, h, Shard::WHOLE, 0, cells, col, staged)
}
