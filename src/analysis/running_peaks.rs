//! The largest magnitudes of the tool's motion along a timed trajectory ([`MotionPeaks`]: speed,
//! acceleration, angular speed and angular acceleration), gathered as its samples arrive block
//! by block in path order: for each, the largest value and the first sample within a billionth of
//! it (on a plateau, a trapezoid's cruise, where the plateau starts).

use crate::analysis::result::{MotionPeaks, Peak, Sample};
use crate::kinematics::motion::ToolMotion;

/// The tool motion's magnitudes that [`MotionPeaks`] reports, in its field order.
const PEAK_QUANTITIES: [fn(&ToolMotion) -> f64; 4] = [
    ToolMotion::speed,
    ToolMotion::acceleration_norm,
    ToolMotion::angular_speed,
    ToolMotion::angular_acceleration_norm,
];

/// The [`MotionPeaks`] of a trajectory whose samples arrive block by block, in path order: for
/// each magnitude its largest value over the samples, and the first sample within a billionth of
/// it.
#[derive(Debug, Clone, Default)]
pub struct RunningPeaks {
    /// Per magnitude, in the order of [`MotionPeaks`].
    peaks: [RunningPeak; 4],
}

/// One peak as a running reduction. The peak names the first sample within a billionth of the
/// overall largest value; that sample is larger than every sample before it (a strict running
/// maximum, a "record"). So the candidates are the records, and a record below the
/// threshold of the largest value so far can never be named (the threshold only grows): only
/// the records near the top are kept, a handful.
#[derive(Debug, Clone)]
struct RunningPeak {
    top: f64,
    /// (sample, value, t) of the records not yet ruled out, in path order.
    records: Vec<(usize, f64, f64)>,
}

impl Default for RunningPeak {
    fn default() -> Self {
        Self {
            top: f64::NEG_INFINITY,
            records: Vec::new(),
        }
    }
}

/// The threshold of a peak: within a billionth of `top`.
fn threshold(top: f64) -> f64 {
    top - 1e-9 * top.abs()
}

impl RunningPeak {
    fn add(&mut self, sample: usize, v: f64, t: f64) {
        if v > self.top || (self.records.is_empty() && v >= self.top) {
            self.top = v;
            self.records.push((sample, v, t));
            // Twice the band, to stay clear of rounding in the threshold.
            let keep = threshold(threshold(v));
            self.records.retain(|&(_, r, _)| r >= keep);
        }
    }

    fn peak(&self) -> Peak {
        let thr = threshold(self.top);
        self.records.iter().find(|&&(_, v, _)| v >= thr).map_or(
            Peak {
                value: self.top,
                sample: 0,
                t: 0.0,
            },
            |&(sample, _, t)| Peak {
                value: self.top,
                sample,
                t,
            },
        )
    }
}

impl RunningPeaks {
    /// Adds the next samples (in path order; those without a motion, untimed, are skipped).
    pub fn add(&mut self, samples: &[Sample]) {
        for s in samples {
            let Some(m) = s.motion.as_deref() else {
                continue;
            };
            for (p, f) in self.peaks.iter_mut().zip(PEAK_QUANTITIES) {
                p.add(s.index, f(&m.tool), m.t);
            }
        }
    }

    /// The samples that a peak may still name (to keep).
    pub fn candidates(&self) -> impl Iterator<Item = usize> + '_ {
        self.peaks
            .iter()
            .flat_map(|p| p.records.iter().map(|&(k, _, _)| k))
    }

    /// The peaks of every sample added.
    pub fn peaks(&self) -> MotionPeaks {
        let [speed, acceleration, angular_speed, angular_acceleration] =
            self.peaks.each_ref().map(RunningPeak::peak);
        MotionPeaks {
            speed,
            acceleration,
            angular_speed,
            angular_acceleration,
        }
    }
}
