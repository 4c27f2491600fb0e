//! [`write_analysis`], which runs `analyze` with the CSV of long trajectories streamed straight
//! into the output folder and writes every output file all or none ([`super::atomic`]).

use super::atomic::{Staged, remove_stale_temporaries, write_atomically_with};
use crate::analysis::stream::SampleSink;
use crate::analysis::{self, Analysis, Settings};
use crate::error::{Error, Result};
use crate::model::Chain;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

/// Hands every block to each of its sinks in turn (a streamed trajectory's CSV files).
struct Tee(Vec<Box<dyn SampleSink>>);

impl SampleSink for Tee {
    fn samples(&mut self, block: &[crate::analysis::Sample]) -> Result<()> {
        self.0.iter_mut().try_for_each(|s| s.samples(block))
    }
    fn finish(&mut self) -> Result<()> {
        self.0.iter_mut().try_for_each(|s| s.finish())
    }
}

/// What [`write_analysis`] computed and wrote.
#[derive(Debug)]
pub struct Written {
    /// The analysis (a streamed trajectory with its kept samples only).
    pub analysis: Analysis,
    /// The files built in memory, as [`super::output_files`] returns them (without the CSV files
    /// of streamed trajectories, per sample: its own, `_geometric.csv`, `_motion_errors.csv`,
    /// `_rates.csv`, `_torques.csv`).
    pub files: Vec<(String, Vec<u8>)>,
    /// Every path written, the streamed CSV files last.
    pub paths: Vec<PathBuf>,
}

/// Runs the analysis of `chain` with `settings` ([`analysis::run_streamed`]) and writes every
/// output file into `dir`: the CSV of each streamed trajectory
/// ([`crate::analysis::stream::streams`]), with geometric errors its `_geometric.csv` (and when
/// timed its `_motion_errors.csv` and `_rates.csv`) and if timed with dynamics its
/// `_torques.csv`, row block by row block while it is computed, so memory
/// does not grow with its samples, and the other files ([`super::output_files`]) afterwards; all
/// of them are renamed into place together ([`write_atomically_with`]), and an error (also in the
/// middle of a stream) leaves none of the new files, not even a temporary one.
///
/// # Errors
/// Those of [`analysis::run`], and [`Error::Io`] naming the file that could not be written.
pub fn write_analysis(
    chain: &Chain,
    settings: &Settings,
    config_name: &str,
    config_text: &str,
    dir: &Path,
) -> Result<Written> {
    // The folder is made only when a file is written: a failed analysis leaves no new folder.
    let existed = dir.exists();
    let head = Analysis::head(chain, settings);
    let done: Arc<Mutex<Vec<Staged>>> = Arc::default();
    let analysis = analysis::run_streamed(chain, settings, &|i| {
        std::fs::create_dir_all(dir).map_err(|source| Error::Io {
            path: dir.to_path_buf(),
            source,
        })?;
        let t = &settings.trajectories[i];
        let mut files: Vec<(String, Box<dyn super::trajectory_csv::Rows>)> = vec![(
            format!("{}.csv", t.name),
            Box::new(super::trajectory_csv::CsvLayout::streamed(
                &head,
                settings.certify,
                t.timing.is_some(),
            )),
        )];
        if let Some(g) = &settings.geometric {
            files.push((
                format!("{}_geometric.csv", t.name),
                Box::new(super::geometric::GeometricRows),
            ));
            // A timed one's velocity and acceleration errors, and with allowed velocity or
            // acceleration errors its allowed joint-rate errors.
            if t.timing.is_some() {
                files.push((
                    format!("{}_motion_errors.csv", t.name),
                    Box::new(super::motion_errors::MotionErrorRows),
                ));
                if g.allowed_velocity.is_some() || g.allowed_acceleration.is_some() {
                    files.push((
                        format!("{}_rates.csv", t.name),
                        Box::new(super::turning::RatesRows::new(&super::tables::ctx(&head))),
                    ));
                }
            }
        }
        if let Some(d) = settings.dynamics.as_ref().filter(|_| t.timing.is_some()) {
            files.push((
                format!("{}_torques.csv", t.name),
                Box::new(super::torques::TorqueRows {
                    names: head.chain.joints.clone(),
                    with_errors: d.errors.is_some(),
                }),
            ));
        }
        let names: Vec<&str> = files.iter().map(|(n, _)| n.as_str()).collect();
        remove_stale_temporaries(dir, &names);
        let sinks = files
            .into_iter()
            .map(|(name, rows)| {
                let sink = super::trajectory_csv::CsvSink::new(
                    rows,
                    Staged::new(dir, &name),
                    done.clone(),
                )?;
                Ok(Box::new(sink) as Box<dyn SampleSink>)
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(Box::new(Tee(sinks)))
    })
    .inspect_err(|_| {
        // The finished streams' temporary files first.
        if let Ok(mut d) = done.lock() {
            d.clear();
        }
        if !existed {
            // Only an empty folder is removed (the streamed files are gone by now).
            let _ = std::fs::remove_dir(dir);
        }
    })?;
    let mut staged = std::mem::take(
        &mut *done
            .lock()
            .map_err(|_| Error::InvalidInput("CSV: a writer panicked".into()))?,
    );
    // In the settings' order, whatever order the trajectories finished in, each trajectory's
    // own CSV before its geometric ones and its torques.
    let order = |s: &Staged| {
        settings.trajectories.iter().enumerate().find_map(|(i, t)| {
            ["", "_geometric", "_motion_errors", "_rates", "_torques"]
                .iter()
                .position(|kind| s.path == dir.join(format!("{}{kind}.csv", t.name)))
                .map(|k| (i, k))
        })
    };
    staged.sort_by_key(order);
    let files = super::output_files(&analysis, config_name, config_text)?;
    let paths = write_atomically_with(dir, &files, staged)?;
    Ok(Written {
        analysis,
        files,
        paths,
    })
}
