//! The turning values (eq. 58) of a streamed trajectory with `geometric_errors:`, as a running
//! reduction over its blocks ([`RunningTurning`]): the same quantities
//! ([`super::trajectory_errors::QUANTITIES`]) and the same rules as
//! [`super::trajectory_errors::turning_values`] over every sample at once (non-finite values
//! skipped, the first sample kept on a tie), each extreme naming its sample by
//! [`Sample::index`].

use crate::analysis::result::Sample;
use crate::analysis::trajectory_errors::{QUANTITIES, quantity};
use crate::analysis::turning::{Extreme, Turning};

/// The largest and the smallest value of each turning quantity over the samples seen so far.
#[derive(Debug, Clone)]
pub struct RunningTurning {
    /// Per quantity of [`QUANTITIES`], `(max, min)` once a finite value was seen.
    extremes: Vec<Option<(Extreme, Extreme)>>,
    /// Whether every sample seen has a time (a timed trajectory): else no extreme has one, as in
    /// [`super::trajectory_errors::turning_values`].
    all_timed: bool,
}

impl Default for RunningTurning {
    fn default() -> Self {
        Self {
            extremes: vec![None; QUANTITIES.len()],
            all_timed: true,
        }
    }
}

impl RunningTurning {
    /// Takes in the next samples (in path order, after those seen before).
    pub fn add(&mut self, samples: &[Sample]) {
        for s in samples {
            let t = s.motion.as_ref().map(|m| m.t);
            self.all_timed &= t.is_some();
            for (k, slot) in self.extremes.iter_mut().enumerate() {
                let value = quantity(s, k);
                if !value.is_finite() {
                    continue;
                }
                let here = Extreme {
                    value,
                    sample: s.index,
                    u: s.u,
                    t,
                };
                match slot {
                    None => *slot = Some((here, here)),
                    Some((hi, lo)) => {
                        // Strictly larger (smaller): the first sample stays on a tie.
                        if value > hi.value {
                            *hi = here;
                        }
                        if value < lo.value {
                            *lo = here;
                        }
                    }
                }
            }
        }
    }

    /// The samples holding an extreme so far (to be kept).
    pub fn candidates(&self) -> Vec<usize> {
        self.extremes
            .iter()
            .flatten()
            .flat_map(|(hi, lo)| [hi.sample, lo.sample])
            .collect()
    }

    /// The turning values of every quantity with a finite value, in the order of [`QUANTITIES`].
    pub fn turning(&self) -> Vec<Turning> {
        let timed = |mut e: Extreme| {
            if !self.all_timed {
                e.t = None;
            }
            e
        };
        QUANTITIES
            .iter()
            .zip(&self.extremes)
            .filter_map(|((name, unit), e)| {
                let (hi, lo) = (*e)?;
                Some(Turning {
                    name: (*name).to_string(),
                    unit,
                    max: timed(hi),
                    min: timed(lo),
                })
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::trajectory_errors::turning_values;
    use crate::config::{LoadedConfig, Source};

    /// Block by block, the turning values equal those of one scan of every sample
    /// ([`turning_values`]), ties included: the samples of a short R-R-R line with geometric
    /// errors, each repeated (equal values at two samples) and the path walked back.
    #[test]
    fn running_turning_values_equal_one_scan_ties_included() {
        let yaml = format!(
            "robot: {{ urdf: {}/robots/rrr.urdf }}\n\
             allowed: {{ x: 7.5 mm, y: 7.5 mm, z: 12.5 mm }}\n\
             geometric_errors: {{ parameters: {{ joint2.origin.z: 0.05 mm, tool.x: 0.05 mm, \
             joint3.axis.kz: 0.1 mrad, joint1.q: {{ sigma: 0.005 deg }} }} }}\n\
             trajectories:\n  - name: AB\n    line: {{ from: [-0.5, 1.5, 1.5], to: [0.0, 1.6, 1.4] }}\n    \
             samples: 9\n    seed: [0.26, 0.64, -1.37]\n",
            env!("CARGO_MANIFEST_DIR"),
        );
        let cfg = LoadedConfig::parse(yaml, Source::File("x.yaml".into())).unwrap();
        let a = cfg.analyze().unwrap();
        let one = &a.trajectories[0].samples;
        // Forth with each sample twice, then back: every value at two or more samples.
        let mut samples: Vec<Sample> = one
            .iter()
            .flat_map(|s| [s.clone(), s.clone()])
            .chain(one.iter().rev().cloned())
            .collect();
        for (k, s) in samples.iter_mut().enumerate() {
            s.index = k;
        }
        let expected = turning_values(&samples);
        assert_eq!(expected.len(), 8);
        assert_eq!(
            expected,
            a.trajectories[0]
                .turning
                .iter()
                .map(|r| {
                    // The doubled path's first extreme is at twice the sample of the single one.
                    let mut r = r.clone();
                    r.max.sample *= 2;
                    r.min.sample *= 2;
                    r
                })
                .collect::<Vec<_>>()
        );
        for block in [1, 2, 3, 5, samples.len()] {
            let mut running = RunningTurning::default();
            for chunk in samples.chunks(block) {
                running.add(chunk);
            }
            assert_eq!(running.turning(), expected, "blocks of {block}");
            for r in &expected {
                assert!(running.candidates().contains(&r.max.sample));
                assert!(running.candidates().contains(&r.min.sample));
            }
        }
    }
}
