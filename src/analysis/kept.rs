//! The samples a trajectory keeps (for the summary, the JSON, the HTML report and the figures),
//! chosen block by block as its samples are computed:
//!
//! - a trajectory of at most [`KEPT_SAMPLES`] samples keeps every sample;
//! - a longer one keeps [`KEPT_SAMPLES`] evenly spaced samples (and the last one), in each of
//!   [`FIGURE_BUCKETS`] equal stretches of the path the samples holding the minimum and the
//!   maximum of every plotted quantity, so that no narrow dip (near a
//!   singularity) disappears from a figure, and the samples its warnings, motion peaks, turning
//!   values and rate minima name (given by the running reductions).

use crate::analysis::result::Sample;
use rayon::prelude::*;

/// The evenly spaced samples a long trajectory keeps (summary, JSON, HTML, figures); a
/// trajectory of at most this many samples keeps every sample.
pub const KEPT_SAMPLES: usize = 1_000;

/// The stretches of a long trajectory in each of which the samples holding the minimum and the
/// maximum of every plotted quantity are kept.
pub const FIGURE_BUCKETS: usize = 250;

/// Chooses the kept samples of a trajectory, block by block in path order (see the
/// [module docs](self)).
pub(crate) struct Keeper {
    total: usize,
    /// Samples per figure bucket.
    bucket: usize,
    /// Every `stride`-th sample is kept (and the last): 1 keeps every sample.
    stride: usize,
    kept: Vec<Sample>,
}

impl Keeper {
    /// Nothing kept yet, of a trajectory of `total` samples.
    pub(crate) fn new(total: usize) -> Self {
        Self {
            total,
            bucket: total.div_ceil(FIGURE_BUCKETS).max(1),
            stride: (total.saturating_sub(1)).div_ceil(KEPT_SAMPLES - 1).max(1),
            kept: Vec::new(),
        }
    }

    /// Whether every sample is kept (a trajectory of at most [`KEPT_SAMPLES`] samples).
    pub(crate) fn keeps_every_sample(&self) -> bool {
        self.stride == 1
    }

    /// The samples computed at once: the whole path when every sample is kept, else about
    /// `block` rounded up to whole figure buckets (so that a block starts a bucket).
    pub(crate) fn block(&self, block: usize) -> usize {
        if self.keeps_every_sample() {
            self.total.max(1)
        } else {
            block.div_ceil(self.bucket) * self.bucket
        }
    }

    /// Keeps what it must of `samples` (samples `start..`, in path order after those added
    /// before; `start` is a multiple of [`Self::block`]), `named` the indices the warnings and the
    /// running reductions name.
    pub(crate) fn add(&mut self, start: usize, samples: Vec<Sample>, named: &[usize]) {
        if self.keeps_every_sample() {
            self.kept.extend(samples);
            return;
        }
        // Each bucket's extremes in parallel; the samples not kept are dropped in parallel too.
        let keep: Vec<bool> = samples
            .par_chunks(self.bucket)
            .enumerate()
            .flat_map_iter(|(b, chunk)| {
                let mut flags = vec![false; chunk.len()];
                for k in extremes(chunk) {
                    flags[k] = true;
                }
                for (k, flag) in flags.iter_mut().enumerate() {
                    let i = start + b * self.bucket + k;
                    *flag |=
                        i.is_multiple_of(self.stride) || i + 1 == self.total || named.contains(&i);
                }
                flags
            })
            .collect();
        let kept: Vec<Sample> = samples
            .into_par_iter()
            .zip(keep)
            .filter_map(|(s, k)| k.then_some(s))
            .collect();
        self.kept.extend(kept);
    }

    /// The kept samples, in path order.
    pub(crate) fn into_kept(self) -> Vec<Sample> {
        self.kept
    }
}

/// The plotted (and reported) quantities of a sample: joint values, allowed joint errors per
/// method, row and all rows at once, the condition number, and for a timed trajectory the
/// components and magnitudes of the tool's velocity, angular velocity, acceleration and angular
/// acceleration; with geometric errors the pose-error figure's bounds and components, and when
/// timed too the motion-error figure's components of the velocity and acceleration errors
/// (signed, worst case, RSS); with certification the whole-box curves; with `dynamics:` the torque
/// figure's curves; `None` where undefined.
fn quantities(s: &Sample) -> impl Iterator<Item = Option<f64>> + '_ {
    let q = s.q.iter().map(|&v| Some(v));
    let tol = s.tolerances.iter().flat_map(|t| {
        t.axes
            .iter()
            .flat_map(|a| a.joints.iter())
            .chain(&t.combined)
            .map(|j| j.value())
    });
    let cond = s
        .tolerances
        .first()
        .map(|t| t.conditioning.condition_number);
    // The motion figure's curves: each component and the magnitude of the four vectors.
    let motion = s.motion.iter().flat_map(|m| {
        let tool = &m.tool;
        [
            tool.velocity,
            tool.angular_velocity,
            tool.acceleration,
            tool.angular_acceleration,
        ]
        .into_iter()
        .flat_map(|v| {
            let norm = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            [v[0], v[1], v[2], norm].map(Some)
        })
    });
    // The pose-error figure's curves: the bounds |d| and |delta| (worst case, 3 sigma, exact)
    // and the signed first-order components dx .. drz.
    let geometric = s.geometric.iter().flat_map(|g| {
        let bounds = [
            g.worst_case.position_norm,
            g.worst_case.orientation_norm,
            g.three_sigma_norms[0],
            g.three_sigma_norms[1],
            g.exact.position().norm(),
            g.exact.orientation().norm(),
        ];
        bounds
            .into_iter()
            .chain(g.linear.0.iter().copied())
            .map(Some)
    });
    // The motion-error figure's curves (a timed trajectory with geometric errors): each
    // component of the velocity and acceleration errors, signed, worst case and RSS (the bands
    // are drawn at plus and minus these).
    let motion_errors = s.motion_errors.iter().flat_map(|m| {
        [
            &m.velocity,
            &m.velocity_worst_case,
            &m.velocity_rss,
            &m.acceleration,
            &m.acceleration_worst_case,
            &m.acceleration_rss,
        ]
        .into_iter()
        .flat_map(|p| p.linear.iter().chain(&p.angular).copied().map(Some))
    });
    // With certification, the figure's dotted curves (each row's and all rows' whole-box
    // tolerance of each joint) and the note's all-rows first-order scale.
    // A sample without a certificate has as many quantities, all undefined.
    let per_method = (s.tolerances.first().map_or(0, |t| t.axes.len()) + 1) * s.q.len() + 1;
    let certified = s.certified.iter().flat_map(move |c| {
        let values: Vec<Option<f64>> = match c {
            Some(c) => c
                .axes
                .iter()
                .chain([&c.all])
                .flat_map(|scales| c.shape.iter().map(|w| Some(scales.sampled * w)))
                .chain([Some(c.all.first_order)])
                .collect(),
            None => vec![None; per_method],
        };
        values
    });
    // The torque figure's curves: per joint the nominal torque and, with parameter errors, the
    // band `tau +/- worst case` and `tau + dtau`.
    let torques = s.torques.iter().flat_map(|st| {
        (0..st.tau.len()).flat_map(move |i| {
            let tau = st.tau[i];
            let band = st.errors.as_ref().map(|e| {
                [
                    tau + e.worst_case[i],
                    tau - e.worst_case[i],
                    tau + e.linear[i],
                ]
            });
            std::iter::once(tau)
                .chain(band.into_iter().flatten())
                .map(Some)
        })
    });
    q.chain(tol)
        .chain(cond)
        .chain(motion)
        .chain(geometric)
        .chain(motion_errors)
        .chain(certified)
        .chain(torques)
}

/// Within `chunk`, the indices of the first minimum and the last maximum of every quantity.
fn extremes(chunk: &[Sample]) -> Vec<usize> {
    let Some(first) = chunk.first() else {
        return Vec::new();
    };
    let m = quantities(first).count();
    // (index, value) of the minimum and the maximum of each quantity.
    let mut lo: Vec<Option<(usize, f64)>> = vec![None; m];
    let mut hi: Vec<Option<(usize, f64)>> = vec![None; m];
    for (k, s) in chunk.iter().enumerate() {
        for (i, v) in quantities(s).enumerate().take(m) {
            let Some(v) = v.filter(|v| !v.is_nan()) else {
                continue;
            };
            if lo[i].is_none_or(|(_, l)| v < l) {
                lo[i] = Some((k, v));
            }
            if hi[i].is_none_or(|(_, h)| v >= h) {
                hi[i] = Some((k, v));
            }
        }
    }
    lo.into_iter().chain(hi).flatten().map(|(k, _)| k).collect()
}
