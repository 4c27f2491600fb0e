//! The CSV of one trajectory: one row per sample, built by one function ([`row`]) whether the
//! trajectory is held in memory ([`trajectory_csv`]) or streamed block by block ([`CsvSink`]).

use super::tables::{Ctx, ctx};
use crate::analysis::stream::SampleSink;
use crate::analysis::{Analysis, Sample, TrajectoryAnalysis};
use crate::error::{Error, Result};
use crate::tolerance::JointTolerance;
use rayon::prelude::*;
use std::io::Write as _;

/// What decides the columns of a trajectory's CSV: the display context, whether each method's
/// whole-box and proven tolerances are there (a certified analysis: empty cells at a sample
/// without a certificate), whether the motion columns are (a timed trajectory).
pub(crate) struct CsvLayout {
    c: Ctx,
    /// The limited rows' names, then `all`.
    axes: Vec<&'static str>,
    joints: Vec<String>,
    methods: Vec<&'static str>,
    certified: bool,
    timed: bool,
}

impl CsvLayout {
    /// The layout of trajectory `t` of analysis `a`.
    pub(crate) fn of(a: &Analysis, t: &TrajectoryAnalysis) -> Self {
        // Whole-box and proven tolerances when the analysis certified (its samples carry one
        // certificate, or none, per method).
        let certified = t
            .samples
            .first()
            .is_some_and(|s| s.certified.len() == a.methods.len());
        let timed = t.samples.iter().all(|s| s.motion.is_some());
        Self::new(a, certified, timed)
    }

    /// The layout of a streamed trajectory of `a`, with the whole-box and proven columns when it
    /// is `certified` and the motion columns when it is `timed` (the columns of [`Self::of`] on
    /// the same trajectory held in memory); `a` needs no trajectory ([`Analysis::head`]).
    pub(crate) fn streamed(a: &Analysis, certified: bool, timed: bool) -> Self {
        Self::new(a, certified, timed)
    }

    fn new(a: &Analysis, certified: bool, timed: bool) -> Self {
        Self {
            c: ctx(a),
            axes: a
                .allowed_rows
                .iter()
                .map(|r| r.name())
                .chain(["all"])
                .collect(),
            joints: a.chain.joints.clone(),
            methods: a.methods.iter().map(|m| m.name()).collect(),
            certified,
            timed,
        }
    }

    /// The header: path parameter, path length, tool point, joints, `within_limits`, every
    /// per-axis tolerance, the certified ones, the condition number, and for a timed trajectory
    /// (last) the motion columns ([`motion_header`]).
    pub(crate) fn header(&self) -> Vec<String> {
        let c = &self.c;
        let n = self.joints.len();
        let lu = c.lu();
        let unit = |j: usize| if c.rot[j] { c.u.angle_label() } else { lu };
        let mut h = vec![
            "u".to_string(),
            format!("s_{lu}"),
            format!("x_{lu}"),
            format!("y_{lu}"),
            format!("z_{lu}"),
        ];
        h.extend((0..n).map(|j| format!("{}_{}", self.joints[j], unit(j))));
        h.push("within_limits".into());
        for m in &self.methods {
            for axis in &self.axes {
                h.extend((0..n).map(|j| format!("tol_{m}_{axis}_{}_{}", self.joints[j], unit(j))));
            }
        }
        for m in self.methods.iter().filter(|_| self.certified) {
            for kind in ["wholebox", "proven"] {
                for axis in &self.axes {
                    h.extend(
                        (0..n).map(|j| format!("{kind}_{m}_{axis}_{}_{}", self.joints[j], unit(j))),
                    );
                }
            }
        }
        // Last, so that the columns before it keep their places; empty when undefined (rank < 3).
        h.push("condition_number".into());
        // A timed trajectory's motion after everything an untimed one has.
        if self.timed {
            h.extend(motion_header(c));
        }
        h
    }
}

/// The CSV of one trajectory held in memory (every sample: a streamed trajectory's CSV is
/// written while it is analysed, by [`super::write_analysis`]): path parameter, tool point,
/// joints, every per-axis tolerance, the Jacobian condition number (empty where it is undefined),
/// and for a timed trajectory (last) the time, the joint rates and accelerations and the tool's
/// velocity and acceleration.
///
/// # Errors
/// A CSV error.
pub fn trajectory_csv(a: &Analysis, t: &TrajectoryAnalysis) -> Result<Vec<u8>> {
    let l = CsvLayout::of(a, t);
    let mut out = header_bytes(&l)?;
    rows(&l, &t.samples, &mut out);
    Ok(out)
}

/// The header line.
fn header_bytes(l: &CsvLayout) -> Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(l.header()).map_err(csv_err)?;
    w.into_inner()
        .map_err(|e| Error::InvalidInput(format!("CSV: {e}")))
}

/// Appends the rows of `samples` to `out` (room for all of them reserved from the length of the
/// first, so that `out` grows once).
fn rows(l: &CsvLayout, samples: &[Sample], out: &mut Vec<u8>) {
    for (k, s) in samples.iter().enumerate() {
        let before = out.len();
        row(l, s, &mut Cells::new(out));
        out.push(b'\n');
        if k == 0 {
            let first = out.len() - before;
            out.reserve((first + first / 8) * (samples.len() - 1));
        }
    }
}

/// The cells of one CSV row, written straight into a text: numbers, booleans and empty cells,
/// which never need quoting (so the text equals what the `csv` crate writes).
pub(crate) struct Cells<'a> {
    out: &'a mut Vec<u8>,
    first: bool,
}

impl<'a> Cells<'a> {
    pub(crate) fn new(out: &'a mut Vec<u8>) -> Self {
        Self { out, first: true }
    }

    /// The next cell.
    pub(crate) fn put(&mut self, cell: std::fmt::Arguments) {
        if !std::mem::take(&mut self.first) {
            self.out.push(b',');
        }
        // Writing to a Vec cannot fail.
        let _ = self.out.write_fmt(cell);
    }

    /// The next cell: `v` with `decimals` digits after the point (as `{:.decimals$}` writes it).
    pub(crate) fn fixed(&mut self, v: f64, decimals: usize) {
        if !std::mem::take(&mut self.first) {
            self.out.push(b',');
        }
        super::number::push_fixed(self.out, v, decimals);
    }
}

/// The cells of one sample's row, in the order of [`CsvLayout::header`] (the only place that
/// formats a trajectory's CSV row, in memory or streamed).
pub(crate) fn row(l: &CsvLayout, s: &Sample, r: &mut Cells) {
    let u = &l.c.u;
    let (ld, ad) = (super::length_decimals(u), super::angle_decimals(u));
    let len = |r: &mut Cells, v: f64| r.fixed(u.length(v), ld);
    // A joint value (extra = 0) or a tolerance (extra = 1) as tables::joint_text writes it.
    let joint = |r: &mut Cells, j: usize, v: f64, extra: usize| {
        if l.c.rot[j] {
            r.fixed(u.angle(v), ad + extra)
        } else {
            r.fixed(u.length(v), ld + extra)
        }
    };
    // An unconstrained tolerance is an empty cell (never inf or NaN).
    let tol = |r: &mut Cells, j: usize, t: JointTolerance| match t {
        JointTolerance::Limited(v) => joint(r, j, v, 1),
        JointTolerance::Unconstrained => r.put(format_args!("")),
    };
    r.fixed(s.u, 6);
    len(r, s.s);
    for &v in &s.position {
        len(r, v);
    }
    for (j, &v) in s.q.iter().enumerate() {
        joint(r, j, v, 0);
    }
    r.put(format_args!("{}", s.within_limits));
    for t in &s.tolerances {
        for ax in &t.axes {
            for (j, &v) in ax.joints.iter().enumerate() {
                tol(r, j, v);
            }
        }
        for (j, &v) in t.combined.iter().enumerate() {
            tol(r, j, v);
        }
    }
    for cert in s.certified.iter().filter(|_| l.certified) {
        let Some(cert) = cert else {
            // No certificate at this sample (a joint no limited row constrains): empty cells.
            let cells = 2 * l.axes.len() * l.joints.len();
            (0..cells).for_each(|_| r.put(format_args!("")));
            continue;
        };
        for pick in [
            |x: &crate::tolerance::certify::Scales| x.sampled,
            |x: &crate::tolerance::certify::Scales| x.proven,
        ] {
            for scales in cert.axes.iter().chain([&cert.all]) {
                let scale = pick(scales);
                for (j, &w) in cert.shape.iter().enumerate() {
                    if scale.is_finite() {
                        tol(r, j, JointTolerance::Limited(scale * w));
                    } else {
                        r.put(format_args!(""));
                    }
                }
            }
        }
    }
    // Empty where the condition number is undefined (rank < 3).
    match s
        .tolerances
        .first()
        .and_then(|t| t.conditioning.condition_number)
    {
        Some(k) => r.put(format_args!("{k}")),
        None => r.put(format_args!("")),
    }
    if let Some(m) = s.motion.as_ref().filter(|_| l.timed) {
        // The motion cells, in the order of motion_header.
        r.fixed(m.t, 6);
        for (i, &v) in m.qd.iter().chain(&m.qdd).enumerate() {
            joint(r, i % l.joints.len(), v, 0);
        }
        let angle = |r: &mut Cells, v: f64| r.fixed(u.angle(v), ad);
        let tool = &m.tool;
        for &v in &tool.velocity {
            len(r, v);
        }
        for &v in &tool.angular_velocity {
            angle(r, v);
        }
        for &v in &tool.acceleration {
            len(r, v);
        }
        for &v in &tool.angular_acceleration {
            angle(r, v);
        }
    }
}

/// The lines of a per-sample CSV file, as a streamed trajectory's sink writes them.
pub(crate) trait Rows: Send + Sync {
    /// The header line.
    ///
    /// # Errors
    /// A CSV error.
    fn header(&self) -> Result<Vec<u8>>;
    /// Appends the lines of `samples` (those a file has no line for skipped) to `out`.
    fn rows(&self, samples: &[Sample], out: &mut Vec<u8>);
}

impl Rows for CsvLayout {
    fn header(&self) -> Result<Vec<u8>> {
        header_bytes(self)
    }
    fn rows(&self, samples: &[Sample], out: &mut Vec<u8>) {
        rows(self, samples, out);
    }
}

/// Streams a per-sample CSV of a trajectory (its own, or one of the geometric report's) into a
/// file: the header first, then each block's rows, formatted
/// in parallel (formatting costs more than computing) and appended in path order by a writer
/// thread (so that copying the text into the file overlaps the next block's work).
pub(crate) struct CsvSink {
    layout: Box<dyn Rows>,
    /// The texts to append, in order; `None` once finished.
    texts: Option<std::sync::mpsc::SyncSender<Vec<Vec<u8>>>>,
    /// The writer thread: the file written and flushed, or the first write error.
    writer: Option<std::thread::JoinHandle<std::io::Result<std::fs::File>>>,
    path: std::path::PathBuf,
    /// Where the finished file goes ([`super::atomic::Staged`] left with it until `finish`).
    staged: Option<super::atomic::Staged>,
    done: std::sync::Arc<std::sync::Mutex<Vec<super::atomic::Staged>>>,
}

impl CsvSink {
    /// A sink writing to the temporary file of `staged`, which joins `done` once every sample is
    /// written (and is removed if the stream stops before).
    pub(crate) fn new(
        layout: Box<dyn Rows>,
        staged: super::atomic::Staged,
        done: std::sync::Arc<std::sync::Mutex<Vec<super::atomic::Staged>>>,
    ) -> Result<Self> {
        let path = staged.tmp().to_path_buf();
        let io = |source| Error::Io {
            path: path.clone(),
            source,
        };
        let f = std::fs::File::create(&path).map_err(io)?;
        let mut file = std::io::BufWriter::with_capacity(1 << 20, f);
        file.write_all(&layout.header()?).map_err(io)?;
        // Two blocks in flight at most: memory stays bounded when the disk is slow.
        let (texts, receive) = std::sync::mpsc::sync_channel::<Vec<Vec<u8>>>(2);
        let writer = std::thread::Builder::new()
            .name("csv writer".into())
            .spawn(move || {
                for block in receive {
                    for t in &block {
                        file.write_all(t)?;
                    }
                }
                file.into_inner()
                    .map_err(std::io::IntoInnerError::into_error)
            })
            .map_err(io)?;
        Ok(Self {
            layout,
            texts: Some(texts),
            writer: Some(writer),
            path,
            staged: Some(staged),
            done,
        })
    }

    fn io(&self) -> impl Fn(std::io::Error) -> Error + '_ {
        move |source| Error::Io {
            path: self.path.clone(),
            source,
        }
    }

    /// Stops the writer thread and returns its file (or its first error).
    fn join(&mut self) -> Result<std::fs::File> {
        drop(self.texts.take());
        let writer = self
            .writer
            .take()
            .ok_or_else(|| Error::InvalidInput("CSV: the writer already stopped".into()))?;
        let file = writer
            .join()
            .map_err(|_| Error::InvalidInput("CSV: the writer panicked".into()))?;
        file.map_err(self.io())
    }
}

impl Drop for CsvSink {
    /// A sink dropped before `finish` (the analysis failed) waits for its writer, so that the
    /// staged file it leaves with is closed when it is removed.
    fn drop(&mut self) {
        drop(self.texts.take());
        if let Some(w) = self.writer.take() {
            let _ = w.join();
        }
    }
}

/// Rows formatted per task.
const ROWS_PER_TASK: usize = 1024;

impl SampleSink for CsvSink {
    fn samples(&mut self, block: &[Sample]) -> Result<()> {
        let texts: Vec<Vec<u8>> = block
            .par_chunks(ROWS_PER_TASK)
            .map(|chunk| {
                let mut out = Vec::new();
                self.layout.rows(chunk, &mut out);
                out
            })
            .collect();
        let sent = self.texts.as_ref().is_some_and(|t| t.send(texts).is_ok());
        if !sent {
            // The writer stopped: its error says why.
            self.join()?;
            return Err(Error::InvalidInput("CSV: the writer stopped".into()));
        }
        Ok(())
    }

    fn finish(&mut self) -> Result<()> {
        let file = self.join()?;
        file.sync_all().map_err(self.io())?;
        if let Some(s) = self.staged.take() {
            self.done
                .lock()
                .map_err(|_| Error::InvalidInput("CSV: a writer panicked".into()))?
                .push(s);
        }
        Ok(())
    }
}

/// The motion columns of a timed trajectory: `t_s`, the joint rates `qd_<joint>_<unit>` and
/// accelerations `qdd_...`, the tool point's velocity `vx vy vz` and the angular velocity
/// `wx wy wz`, the tool point's acceleration `ax ay az` and the angular acceleration
/// `alphax alphay alphaz` (base axes, display units).
fn motion_header(c: &Ctx) -> Vec<String> {
    let u = &c.u;
    let mut h = vec!["t_s".to_string()];
    for (prefix, order) in [("qd", 1), ("qdd", 2)] {
        h.extend(
            (0..c.n())
                .map(|j| format!("{prefix}_{}_{}", c.names[j], u.rate_label(c.rot[j], order))),
        );
    }
    for (name, unit) in [
        ("v", u.speed_label()),
        ("w", u.angular_speed_label()),
        ("a", u.acceleration_label()),
        ("alpha", u.angular_acceleration_label()),
    ] {
        h.extend(["x", "y", "z"].map(|axis| format!("{name}{axis}_{unit}")));
    }
    h
}

fn csv_err(e: csv::Error) -> Error {
    Error::InvalidInput(format!("CSV: {e}"))
}
