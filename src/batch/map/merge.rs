//! Joining the shards of a map: the parts computed with `--shard K/N` (each a folder with its
//! `map.json` and `map.csv`, [`super::record`]) are checked to be disjoint parts of one map that
//! together hold every cell, then their rows are read back in cell order. Writing the joined
//! files is the report's ([`crate::report::map::write_merged`]).

use super::MapCell;
use super::record::{MapHeader, MapRecord, csv_header, parse_row};
use crate::error::{Error, Result};
use std::io::BufRead;
use std::path::{Path, PathBuf};

/// The parts of one map, checked and in cell order.
#[derive(Debug, Clone)]
pub struct Parts {
    /// What was mapped (the same in every part).
    header: MapHeader,
    /// Each part's folder and record, by their first cell.
    parts: Vec<(PathBuf, MapRecord)>,
}

fn io_err(path: &Path) -> impl Fn(std::io::Error) -> Error + '_ {
    move |source| Error::Io {
        path: path.to_path_buf(),
        source,
    }
}

impl Parts {
    /// Reads each folder's `map.json` and checks that the folders are parts of one map, that
    /// none overlaps another and that together they hold every cell.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] in one line naming the folders: a part that is not a map, parts
    /// of different maps, overlapping parts, or missing cells; [`Error::Io`] for a file that
    /// cannot be read.
    pub fn read(folders: &[PathBuf]) -> Result<Self> {
        let bad = |m: String| Error::InvalidInput(m);
        let mut records = Vec::new();
        for p in folders {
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
        Ok(Self {
            header: r0.map,
            parts: records,
        })
    }

    /// What was mapped.
    pub fn header(&self) -> &MapHeader {
        &self.header
    }

    /// Reads every part's `map.csv` in cell order and hands each row to `row`: its text (without
    /// the newline) and the cell read back from it (index, reachable, singular and the allowed
    /// errors; what the statistics and the heat map need). Checks that each CSV's header is the
    /// map's and that its rows are exactly the part's cells.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] naming the file and row that does not fit; [`Error::Io`] for a
    /// file that cannot be read; and any error of `row`.
    pub fn rows(&self, row: &mut dyn FnMut(&str, &MapCell) -> Result<()>) -> Result<()> {
        let bad = |m: String| Error::InvalidInput(m);
        let header = csv_header(&self.header);
        let n = self.header.joints.len();
        for (p, r) in &self.parts {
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
                row(&line, &cell)?;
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
        Ok(())
    }
}
