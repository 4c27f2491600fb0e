//! Writing output files all or none: files built in memory and files streamed to a temporary
//! name ([`Staged`]) are renamed into place together, only once every one of them is complete;
//! on an error, every temporary file is removed. Also [`write_analysis`], which runs `analyze`
//! with the CSV of long trajectories streamed straight into the output folder.

use crate::analysis::stream::SampleSink;
use crate::analysis::{self, Analysis, Settings};
use crate::error::{Error, Result};
use crate::model::Chain;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

/// A file written under a temporary name in its folder (`.NAME.tmp-PID`), renamed into place by
/// [`write_atomically_with`] (or [`Staged::commit`]), removed when dropped before.
#[derive(Debug)]
pub struct Staged {
    tmp: PathBuf,
    path: PathBuf,
    done: bool,
}

impl Staged {
    /// The file `name` of folder `dir`, to be written at [`Staged::tmp`].
    pub fn new(dir: &Path, name: &str) -> Self {
        Self {
            tmp: dir.join(temporary_name(name)),
            path: dir.join(name),
            done: false,
        }
    }

    /// Where to write it.
    pub fn tmp(&self) -> &Path {
        &self.tmp
    }

    /// Its final path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Renames the complete file into place.
    ///
    /// # Errors
    /// [`Error::Io`] naming the final path.
    pub fn commit(mut self) -> Result<()> {
        std::fs::rename(&self.tmp, &self.path).map_err(|source| Error::Io {
            path: self.path.clone(),
            source,
        })?;
        self.done = true;
        Ok(())
    }
}

impl Drop for Staged {
    fn drop(&mut self) {
        if !self.done {
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}

fn temporary_name(name: &str) -> String {
    format!(".{name}.tmp-{}", std::process::id())
}

/// Writes every file into `dir` so that a failure leaves no partial file: each is written to a
/// temporary name in `dir` first, and only when all are complete are they renamed into place.
/// A run killed while writing can leave its temporary files (`.NAME.tmp-PID`); the next call
/// removes those of the names it writes, and a run killed while renaming leaves some files from
/// the old run and some from the new, each of them complete.
///
/// # Returns
/// The paths written.
///
/// # Example
/// ```
/// let dir = tempfile::tempdir().unwrap();
/// let files = vec![("a.txt".to_string(), b"one".to_vec()), ("b.csv".to_string(), b"x,y\n".to_vec())];
/// let written = chainacc::report::write_atomically(dir.path(), &files).unwrap();
/// assert_eq!(written, [dir.path().join("a.txt"), dir.path().join("b.csv")]);
/// assert_eq!(std::fs::read(&written[1]).unwrap(), b"x,y\n");
/// // No temporary file is left behind.
/// assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 2);
/// ```
pub fn write_atomically(dir: &Path, files: &[(String, Vec<u8>)]) -> Result<Vec<PathBuf>> {
    write_atomically_with(dir, files, Vec::new())
}

/// As [`write_atomically`], with files already written to their temporary names (`staged`, in
/// `dir`) joining the same all-or-nothing rename (after the others: their paths come last). On an
/// error every temporary file is removed, the staged ones too.
///
/// # Errors
/// [`Error::Io`] naming the file that could not be written or renamed.
pub fn write_atomically_with(
    dir: &Path,
    files: &[(String, Vec<u8>)],
    staged: Vec<Staged>,
) -> Result<Vec<PathBuf>> {
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| Error::Io { path, source }
    };
    std::fs::create_dir_all(dir).map_err(io(dir))?;
    let names: Vec<&str> = files.iter().map(|(n, _)| n.as_str()).collect();
    remove_stale_temporaries(dir, &names);
    let mut temps: Vec<(PathBuf, PathBuf)> = Vec::new();
    let result = (|| {
        for (name, bytes) in files {
            let final_path = dir.join(name);
            let tmp = dir.join(temporary_name(name));
            temps.push((tmp.clone(), final_path));
            let mut f = std::fs::File::create(&tmp).map_err(io(&tmp))?;
            std::io::Write::write_all(&mut f, bytes).map_err(io(&tmp))?;
            f.sync_all().map_err(io(&tmp))?;
        }
        // A folder in the way would make its rename fail after the others were done.
        for fin in temps
            .iter()
            .map(|(_, f)| f)
            .chain(staged.iter().map(|s| &s.path))
        {
            if fin.is_dir() {
                return Err(io(fin)(std::io::ErrorKind::IsADirectory.into()));
            }
        }
        for (tmp, fin) in &temps {
            std::fs::rename(tmp, fin).map_err(io(fin))?;
        }
        let mut written: Vec<PathBuf> = temps.iter().map(|(_, f)| f.clone()).collect();
        for s in staged {
            written.push(s.path.clone());
            s.commit()?;
        }
        Ok(written)
    })();
    if result.is_err() {
        for (tmp, _) in &temps {
            let _ = std::fs::remove_file(tmp);
        }
    }
    result
}

/// Removes the temporary files that a killed run (SIGKILL, power loss) left in `dir`: the names
/// [`write_atomically`] gives them, `.NAME.tmp-PID` for a NAME about to be written, from a process
/// that no longer runs (on Linux, no `/proc/PID`; elsewhere, untouched for ten minutes). Other
/// files are never touched, and failures are ignored: a stale temporary file is only clutter.
fn remove_stale_temporaries(dir: &Path, files: &[&str]) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let own = std::process::id().to_string();
    for entry in entries.flatten() {
        let name = entry.file_name();
        let Some(name) = name.to_str() else {
            continue;
        };
        let Some((stem, pid)) = name.strip_prefix('.').and_then(|n| n.rsplit_once(".tmp-")) else {
            continue;
        };
        if pid.is_empty()
            || !pid.bytes().all(|b| b.is_ascii_digit())
            || pid == own
            || !files.contains(&stem)
        {
            continue;
        }
        let gone = if Path::new("/proc/self").exists() {
            !Path::new("/proc").join(pid).exists()
        } else {
            entry
                .metadata()
                .and_then(|m| m.modified())
                .ok()
                .and_then(|t| t.elapsed().ok())
                .is_some_and(|age| age.as_secs() > 600)
        };
        if gone && entry.file_type().is_ok_and(|t| t.is_file()) {
            let _ = std::fs::remove_file(entry.path());
        }
    }
}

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
