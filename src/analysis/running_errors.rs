//! The reductions over the samples of a trajectory with `geometric_errors:`, gathered block by
//! block in path order:
//!
//! - its turning values (eq. 58, [`RunningTurning`]): per quantity of
//!   [`super::trajectory_errors::QUANTITIES`] (on a timed trajectory the velocity and
//!   acceleration errors too) the largest and the smallest value over the samples (non-finite
//!   values skipped, the first sample kept on a tie);
//! - on a timed one, the smallest allowed joint-rate (joint-acceleration) errors per level, rule
//!   and joint ([`RunningRates`], the first sample kept on a tie).
//!
//! Each extreme names its sample by [`Sample::index`].

use crate::analysis::result::{JointMinimum, RateMinimum, Sample};
use crate::analysis::trajectory_errors::{QUANTITIES, quantity};
use crate::analysis::turning::{Extreme, Turning, extreme_samples, track};
use crate::errors::rate_inverse::Level;
use crate::tolerance::Method;

/// The largest and the smallest value of each turning quantity over the samples seen so far.
#[derive(Debug, Clone)]
pub struct RunningTurning {
    /// Per quantity of [`QUANTITIES`], `(max, min)` once a finite value was seen.
    extremes: Vec<Option<(Extreme, Extreme)>>,
    /// Whether every sample seen has a time (a timed trajectory): else no extreme has one.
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
                track(slot, here);
            }
        }
    }

    /// The samples holding an extreme so far (to be kept).
    pub fn candidates(&self) -> Vec<usize> {
        extreme_samples(&self.extremes)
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

/// The levels and rules of the rate minima, in the order [`RunningRates::minima`] lists them.
const RULES: [(Level, Method); 4] = [
    (Level::Velocity, Method::EqualErrors),
    (Level::Velocity, Method::EqualEffects),
    (Level::Acceleration, Method::EqualErrors),
    (Level::Acceleration, Method::EqualEffects),
];

/// The smallest allowed joint-rate (joint-acceleration) errors over the samples seen so far, per
/// level, rule and joint: of each timed sample with [`Sample::allowed_rates`], the all-rows
/// allowed error of each joint (a strictly smaller value replaces the one before: the first
/// sample stays on a tie), and the samples where the rule could not be applied.
#[derive(Debug, Clone, Default)]
pub struct RunningRates {
    /// Per rule of [`RULES`], its minima and whether any sample asked for it (a result or a
    /// note); empty until a sample is seen (the joints are counted from the first).
    rules: Vec<(RateMinimum, bool)>,
    /// Whether a sample had allowed rates.
    any: bool,
}

impl RunningRates {
    /// Takes in the next samples (in path order, after those seen before).
    pub fn add(&mut self, samples: &[Sample]) {
        if self.rules.is_empty()
            && let Some(first) = samples.first()
        {
            let dof = first.q.len();
            self.rules = RULES
                .iter()
                .map(|&(level, method)| {
                    let r = RateMinimum {
                        level,
                        method,
                        joints: vec![None; dof],
                        failed_samples: Vec::new(),
                    };
                    (r, false)
                })
                .collect();
        }
        // The notes of a rule that could not be applied start with its level and rule.
        let prefixes: Vec<String> = RULES
            .iter()
            .map(|(level, method)| format!("{} {}:", level.name(), method.title()))
            .collect();
        for s in samples {
            let (Some(a), Some(m)) = (&s.allowed_rates, &s.motion) else {
                continue;
            };
            self.any = true;
            for ((r, asked), prefix) in self.rules.iter_mut().zip(&prefixes) {
                let list = match r.level {
                    Level::Velocity => &a.velocity,
                    Level::Acceleration => &a.acceleration,
                };
                if a.notes.iter().any(|n| n.starts_with(prefix.as_str())) {
                    *asked = true;
                    r.failed_samples.push(s.index);
                    continue;
                }
                let Some(t) = list.iter().find(|t| t.tolerances.method == r.method) else {
                    continue;
                };
                *asked = true;
                for (slot, jt) in r.joints.iter_mut().zip(&t.tolerances.combined) {
                    let Some(v) = jt.value() else { continue };
                    if slot.is_none_or(|b| v < b.value) {
                        *slot = Some(JointMinimum {
                            value: v,
                            sample: s.index,
                            u: s.u,
                            t: m.t,
                        });
                    }
                }
            }
        }
    }

    /// The samples holding a minimum so far (to be kept).
    pub fn candidates(&self) -> Vec<usize> {
        self.rules
            .iter()
            .flat_map(|(r, _)| r.joints.iter().flatten().map(|j| j.sample))
            .collect()
    }

    /// The minima of every rule some sample asked for, in the order of [`RULES`] (velocity, then
    /// acceleration; equal errors, then equal effects); empty when no sample had allowed rates.
    pub fn minima(&self) -> Vec<RateMinimum> {
        if !self.any {
            return Vec::new();
        }
        self.rules
            .iter()
            .filter(|(_, asked)| *asked)
            .map(|(r, _)| r.clone())
            .collect()
    }
}

/// The path of `one` forth with each sample twice, then back, renumbered: every value at two or
/// more samples (the ties the running reductions' tests need).
#[cfg(test)]
pub(crate) fn doubled_and_walked_back(one: &[Sample]) -> Vec<Sample> {
    let mut samples: Vec<Sample> = one
        .iter()
        .flat_map(|s| [s.clone(), s.clone()])
        .chain(one.iter().rev().cloned())
        .collect();
    for (k, s) in samples.iter_mut().enumerate() {
        s.index = k;
    }
    samples
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::turning::first_extremes;
    use crate::config::{LoadedConfig, Source};

    /// Whatever the blocks, the turning values are the first largest and smallest value of each
    /// quantity that a plain scan of every sample finds, ties included: the samples of a short
    /// R-R-R line with geometric errors, each repeated (equal values at two samples) and the path
    /// walked back. The analysis of the single path names the same extremes at half the sample.
    #[test]
    fn running_turning_values_are_the_first_extremes_of_a_plain_scan() {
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
        let samples = doubled_and_walked_back(one);
        // The plain scan: per quantity with a finite value, its first largest and smallest.
        let expected: Vec<Turning> = QUANTITIES
            .iter()
            .enumerate()
            .filter_map(|(k, (name, unit))| {
                let v: Vec<f64> = samples.iter().map(|s| quantity(s, k)).collect();
                let (hi, lo) = first_extremes(&v)?;
                let at = |i: usize| Extreme {
                    value: v[i],
                    sample: i,
                    u: samples[i].u,
                    t: None,
                };
                Some(Turning {
                    name: (*name).to_string(),
                    unit,
                    max: at(hi),
                    min: at(lo),
                })
            })
            .collect();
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

#[cfg(test)]
mod rate_tests {
    use super::*;
    use crate::config::{LoadedConfig, Source};

    /// Block by block, the rate minima equal those of one pass over every sample, ties included:
    /// a short timed R-R-R line with allowed velocity and acceleration errors (the latter so small
    /// that at some samples the held errors alone use it up), each sample repeated and the path
    /// walked back. Each minimum is no larger than the value of its joint at any sample, equals
    /// the value at the sample it names, and (first on a tie) is at twice the sample of the
    /// single path's minimum.
    #[test]
    fn running_rate_minima_equal_one_pass_ties_included() {
        let yaml = format!(
            "robot: {{ urdf: {}/robots/rrr.urdf }}\n\
             allowed: {{ x: 7.5 mm, y: 7.5 mm, z: 12.5 mm }}\n\
             geometric_errors: {{ parameters: {{ joint2.origin.z: 0.05 mm, tool.x: 0.05 mm, \
             joint1.q: {{ sigma: 0.005 deg }} }}, \
             allowed_velocity: {{ x: 20 mm/s, y: 20 mm/s, z: 20 mm/s }}, \
             allowed_acceleration: {{ x: 0.5 mm/s^2, y: 0.5 mm/s^2, z: 0.5 mm/s^2 }} }}\n\
             trajectories:\n  - name: AB\n    line: {{ from: [-0.5, 1.5, 1.5], to: [0.0, 1.6, 1.4] }}\n    \
             samples: 11\n    seed: [0.26, 0.64, -1.37]\n    \
             timing: {{ duration: 2 s, profile: quintic }}\n",
            env!("CARGO_MANIFEST_DIR"),
        );
        let cfg = LoadedConfig::parse(yaml, Source::File("x.yaml".into())).unwrap();
        let a = cfg.analyze().unwrap();
        let single = &a.trajectories[0];
        let one = &single.samples;
        assert_eq!(single.rate_minima.len(), 4);
        let failed: usize = single
            .rate_minima
            .iter()
            .map(|r| r.failed_samples.len())
            .sum();
        assert!(failed > 0 && failed < 2 * one.len(), "{failed}");
        let samples = doubled_and_walked_back(one);
        let mut whole = RunningRates::default();
        whole.add(&samples);
        let expected = whole.minima();
        assert_eq!(expected.len(), 4);
        for (r, r1) in expected.iter().zip(&single.rate_minima) {
            assert_eq!((r.level, r.method), (r1.level, r1.method));
            for (j, (m, m1)) in r.joints.iter().zip(&r1.joints).enumerate() {
                let (m, m1) = (m.unwrap(), m1.unwrap());
                assert_eq!(
                    (m.value, m.sample, m.u, m.t),
                    (m1.value, 2 * m1.sample, m1.u, m1.t)
                );
                // The value of joint j by this rule at each sample (None where it failed).
                let value = |s: &Sample| {
                    let a = s.allowed_rates.as_ref()?;
                    let list = match r.level {
                        Level::Velocity => &a.velocity,
                        Level::Acceleration => &a.acceleration,
                    };
                    let t = list.iter().find(|t| t.tolerances.method == r.method)?;
                    t.tolerances.combined[j].value()
                };
                assert!(samples.iter().filter_map(value).all(|v| v >= m.value));
                assert_eq!(value(&samples[m.sample]), Some(m.value));
            }
            // The failed samples of the doubled path: each failed sample twice, then walked back.
            let mut twice: Vec<usize> = r1
                .failed_samples
                .iter()
                .flat_map(|&i| [2 * i, 2 * i + 1])
                .collect();
            twice.extend(
                r1.failed_samples
                    .iter()
                    .rev()
                    .map(|&i| 3 * one.len() - 1 - i),
            );
            assert_eq!(r.failed_samples, twice);
        }
        for block in [1, 2, 3, 5, samples.len()] {
            let mut running = RunningRates::default();
            for chunk in samples.chunks(block) {
                running.add(chunk);
            }
            assert_eq!(running.minima(), expected, "blocks of {block}");
            for r in &expected {
                for m in r.joints.iter().flatten() {
                    assert!(running.candidates().contains(&m.sample));
                }
            }
        }
    }
}
