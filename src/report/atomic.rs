//! Writing output files all or none: files built in memory and files streamed to a temporary
//! name ([`Staged`]) are renamed into place together, only once every one of them is complete;
//! on an error, every temporary file is removed. Nothing here knows what the files hold.

use crate::error::{Error, Result};
use std::path::{Path, PathBuf};

/// A file written under a temporary name in its folder (`.NAME.tmp-PID`), renamed into place by
/// [`write_atomically_with`] (or [`Staged::commit`]), removed when dropped before.
#[derive(Debug)]
pub struct Staged {
    tmp: PathBuf,
    /// The final path (read by `write_analysis` to order the staged files).
    pub(super) path: PathBuf,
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
pub(crate) fn remove_stale_temporaries(dir: &Path, files: &[&str]) {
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
