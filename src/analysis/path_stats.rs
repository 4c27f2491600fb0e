//! What the warnings and the conditioning line of a trajectory say, gathered sample by sample in
//! path order (a running reduction: they cover every sample, kept or not).

pub use crate::analysis::result::PathConditioning;

use crate::analysis::point::shortfall;
use crate::analysis::result::{Sample, Shortfall};
use crate::analysis::settings::PathKind;
use crate::model::Chain;
use crate::tolerance::NEAR_SINGULAR_CONDITION;
use nalgebra::Vector3;
use rayon::prelude::*;

/// A joint step between consecutive samples above this (rad or m) is reported as a possible
/// branch switch or near-singular passage.
pub const LARGE_STEP: f64 = 0.35;

/// The reductions of a trajectory's samples that its warnings and conditioning line need.
#[derive(Debug, Clone, Default)]
pub struct PathStats {
    /// The largest change of one joint between consecutive samples (rad or m).
    pub largest_step: f64,
    prev_q: Option<Vec<f64>>,
    short: usize,
    worst_short: Option<(usize, Shortfall)>,
    outside: usize,
    near_singular: usize,
    first_near_singular: Option<(usize, f64)>,
    first_rank_deficient: Option<usize>,
    /// The conditioning along the path.
    pub conditioning: PathConditioning,
}

impl PathStats {
    /// Adds the next samples (in path order; `samples[0]` follows the last sample added). The
    /// shortfalls (tool-point paths only) are computed in parallel.
    pub fn add(&mut self, chain: &Chain, kind: PathKind, samples: &[Sample]) {
        let short: Vec<Option<Shortfall>> = if kind == PathKind::JointPath {
            Vec::new()
        } else {
            samples
                .par_iter()
                .map(|s| shortfall(chain, &Vector3::from(s.position), &s.q))
                .collect()
        };
        for (i, s) in samples.iter().enumerate() {
            let k = self.conditioning.samples;
            let prev = match i {
                0 => self.prev_q.as_deref(),
                _ => Some(samples[i - 1].q.as_slice()),
            };
            if let Some(prev) = prev {
                self.largest_step = prev
                    .iter()
                    .zip(&s.q)
                    .map(|(a, b)| (a - b).abs())
                    .fold(self.largest_step, f64::max);
            }
            if let Some(Some(sh)) = short.get(i) {
                self.short += 1;
                if self.worst_short.is_none_or(|(_, w)| {
                    sh.distance_m.total_cmp(&w.distance_m) != std::cmp::Ordering::Less
                }) {
                    self.worst_short = Some((k, *sh));
                }
            }
            if !s.within_limits {
                self.outside += 1;
            }
            if let Some(t) = s.tolerances.first() {
                let c = &mut self.conditioning;
                match t.conditioning.condition_number {
                    None => {
                        c.rank_deficient += 1;
                        if c.first_rank_deficient_s.is_none() {
                            c.first_rank_deficient_s = Some(s.s);
                            self.first_rank_deficient = Some(k);
                        }
                    }
                    Some(v) => {
                        if c.largest
                            .is_none_or(|(l, _)| v.total_cmp(&l) != std::cmp::Ordering::Less)
                        {
                            c.largest = Some((v, s.s));
                            c.largest_sample = Some(k);
                        }
                    }
                }
                if t.conditioning.near_singular {
                    self.near_singular += 1;
                    if self.first_near_singular.is_none() {
                        self.first_near_singular = Some((k, s.u));
                    }
                }
            }
            self.conditioning.samples += 1;
        }
        if let Some(last) = samples.last() {
            self.prev_q = Some(last.q.clone());
        }
    }

    /// The sample indices the warnings and the conditioning line name (the worst shortfall, the
    /// first near-singular and rank-deficient samples, the largest condition number).
    pub fn named_samples(&self) -> Vec<usize> {
        [
            self.worst_short.map(|(k, _)| k),
            self.first_near_singular.map(|(k, _)| k),
            self.first_rank_deficient,
            self.conditioning.largest_sample,
        ]
        .into_iter()
        .flatten()
        .collect()
    }

    /// What the user should know about a sampled path: a large joint step (a possible branch
    /// switch), samples outside the joint limits, near-singular samples.
    pub fn warnings(&self, kind: PathKind) -> Vec<String> {
        let total = self.conditioning.samples;
        let mut warnings = Vec::new();
        if let Some((_, worst)) = self.worst_short.filter(|_| kind != PathKind::JointPath) {
            warnings.push(format!(
                "{} of {} samples only approach their target: up to {:.1e} m from it (where the \
                 tool point cannot move along ({:.6}, {:.6}, {:.6}), base frame); the allowed \
                 errors are those of the points reached",
                self.short,
                total,
                worst.distance_m,
                worst.direction[0],
                worst.direction[1],
                worst.direction[2]
            ));
        }
        let largest_step = self.largest_step;
        if kind != PathKind::JointPath && largest_step > LARGE_STEP {
            warnings.push(format!(
                "a joint moves by {largest_step:.3} (rad or m) between two samples: the path may switch branch or pass near a singularity; use more samples"
            ));
        }
        if self.outside > 0 {
            warnings.push(format!(
                "{} of {total} samples are outside the joint limits",
                self.outside
            ));
        }
        if let Some((first, u)) = self.first_near_singular {
            warnings.push(format!(
                "NEAR SINGULAR: {} of {} samples are near a singular configuration (Jacobian condition \
                 number above {}, or rank below 3), the first is sample {first} (u = {:.4}): the allowed \
                 joint errors there stay finite, but the inverse problem is ill-conditioned",
                self.near_singular, total, NEAR_SINGULAR_CONDITION, u
            ));
        }
        warnings
    }
}
