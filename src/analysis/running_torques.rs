//! The turning values (the seed's eq. 41) of the torques along a timed trajectory with
//! `dynamics:`, gathered as its samples arrive block by block: per joint the torque `tau`, and
//! with parameter errors its linear and worst-case errors and the joint-acceleration error, then
//! the tool's acceleration error `dax`, `day`, `daz` ([`crate::analysis::turning`]).

use crate::analysis::result::{Sample, StateTorques, torque_unit};
use crate::analysis::turning::{Extreme, Turning, extreme_samples, track};
use crate::model::Chain;

/// A turning quantity of the torques (see [`crate::analysis::result::TrajectoryTorques::turning`]).
#[derive(Debug, Clone, Copy)]
enum Quantity {
    /// The nominal torque of joint `i`.
    Tau(usize),
    /// Its linear error.
    Dtau(usize),
    /// Its worst-case error.
    Worst(usize),
    /// The joint-acceleration error of joint `i`.
    Dqdd(usize),
    /// Component `k` (x, y, z) of the tool acceleration error.
    Tool(usize),
}

impl Quantity {
    /// Its value at state `s` (`None` without parameter errors, except the nominal torque).
    fn of(self, s: &StateTorques) -> Option<f64> {
        match self {
            Self::Tau(i) => Some(s.tau[i]),
            Self::Dtau(i) => s.errors.as_ref().map(|e| e.linear[i]),
            Self::Worst(i) => s.errors.as_ref().map(|e| e.worst_case[i]),
            Self::Dqdd(i) => s.joint_acceleration_error.as_ref().map(|a| a[i]),
            Self::Tool(k) => s.tool_acceleration_error.map(|a| a[k]),
        }
    }
}

/// The turning quantities of `chain`'s torques, in their report order: per joint `tau`, `dtau`,
/// `dtau_worst`, `dqdd`, then the tool's `dax`, `day`, `daz`; with their names and SI units.
fn quantities(chain: &Chain) -> Vec<(String, &'static str, Quantity)> {
    let mut out = Vec::new();
    for (i, j) in chain.joints().iter().enumerate() {
        let unit = torque_unit(chain, i);
        let rate = if j.kind.is_rotational() {
            "rad/s^2"
        } else {
            "m/s^2"
        };
        out.push((format!("{}.tau", j.name), unit, Quantity::Tau(i)));
        out.push((format!("{}.dtau", j.name), unit, Quantity::Dtau(i)));
        out.push((format!("{}.dtau_worst", j.name), unit, Quantity::Worst(i)));
        out.push((format!("{}.dqdd", j.name), rate, Quantity::Dqdd(i)));
    }
    for (k, name) in ["dax", "day", "daz"].iter().enumerate() {
        out.push((name.to_string(), "m/s^2", Quantity::Tool(k)));
    }
    out
}

/// The turning values of the torques of a timed trajectory, as a running reduction over its
/// blocks in path order: per quantity the largest and the smallest value over the samples
/// (non-finite values skipped, the first sample kept on a tie, a quantity some sample lacks left
/// out), each extreme naming its sample by [`Sample::index`].
#[derive(Debug, Clone)]
pub struct RunningTorqueTurning {
    /// Name, unit and quantity, in report order.
    quantities: Vec<(String, &'static str, Quantity)>,
    /// Per quantity, `(max, min)` once a finite value was seen.
    extremes: Vec<Option<(Extreme, Extreme)>>,
    /// Per quantity, whether a sample lacked it.
    missing: Vec<bool>,
}

impl RunningTorqueTurning {
    /// No sample seen yet, for the torques of `chain`.
    pub fn new(chain: &Chain) -> Self {
        let quantities = quantities(chain);
        let m = quantities.len();
        Self {
            quantities,
            extremes: vec![None; m],
            missing: vec![false; m],
        }
    }

    /// Takes in the next samples (in path order, after those seen before): those with a motion
    /// and torques ([`Sample::torques`]).
    pub fn add(&mut self, samples: &[Sample]) {
        for s in samples {
            let (Some(m), Some(st)) = (&s.motion, &s.torques) else {
                continue;
            };
            for ((_, _, q), (slot, missing)) in self
                .quantities
                .iter()
                .zip(self.extremes.iter_mut().zip(&mut self.missing))
            {
                let Some(value) = q.of(st) else {
                    *missing = true;
                    continue;
                };
                if !value.is_finite() {
                    continue;
                }
                let here = Extreme {
                    value,
                    sample: s.index,
                    u: s.u,
                    t: Some(m.t),
                };
                track(slot, here);
            }
        }
    }

    /// The samples holding an extreme so far (to be kept).
    pub fn candidates(&self) -> Vec<usize> {
        extreme_samples(&self.extremes)
    }

    /// The turning values of every sample added, in report order (per joint `tau`, `dtau`,
    /// `dtau_worst`, `dqdd`, then the tool's `dax`, `day`, `daz`).
    pub fn turning(&self) -> Vec<Turning> {
        self.quantities
            .iter()
            .zip(self.extremes.iter().zip(&self.missing))
            .filter_map(|((name, unit, _), (e, &missing))| {
                let (max, min) = e.filter(|_| !missing)?;
                Some(Turning {
                    name: name.clone(),
                    unit,
                    max,
                    min,
                })
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::running_errors::doubled_and_walked_back;
    use crate::analysis::turning::first_extremes;
    use crate::config::{LoadedConfig, Source};

    /// Whatever the blocks, the turning values of the torques are the first largest and smallest
    /// value of each quantity that a plain scan of every state finds, ties included: the samples
    /// of a short timed R-R-R line with the bundled parameter errors, each repeated (equal values
    /// at two samples) and the path walked back. The analysis of the single path names the same
    /// extremes at half the sample.
    #[test]
    fn running_torque_turning_values_are_the_first_extremes_of_a_plain_scan() {
        let text =
            std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/configs/rrr.yaml"))
                .unwrap();
        let section = &text[text.find("\ndynamics:").unwrap() + 1..];
        let yaml = format!(
            "robot: {{ urdf: {}/robots/rrr.urdf }}\n\
             allowed: {{ x: 7.5 mm, y: 7.5 mm, z: 12.5 mm }}\n\
             trajectories:\n  - name: AB\n    line: {{ from: [-0.5, 1.5, 1.5], to: [0.0, 1.6, 1.4] }}\n    \
             samples: 9\n    seed: [0.26, 0.64, -1.37]\n    timing: {{ duration: 2 s, profile: quintic }}\n{section}",
            env!("CARGO_MANIFEST_DIR"),
        );
        let cfg = LoadedConfig::parse(yaml, Source::File("x.yaml".into())).unwrap();
        let (chain, _) = cfg.resolve().unwrap();
        let a = cfg.analyze().unwrap();
        let tt = &a.dynamics.as_ref().unwrap().trajectories[0];
        assert_eq!(tt.samples, (0..9).collect::<Vec<_>>());
        let one: Vec<Sample> = a.trajectories[0]
            .samples
            .iter()
            .zip(&tt.states)
            .map(|(s, st)| Sample {
                torques: Some(Box::new(st.clone())),
                ..s.clone()
            })
            .collect();
        let samples = doubled_and_walked_back(&one);
        let expected: Vec<Turning> = quantities(&chain)
            .into_iter()
            .filter_map(|(name, unit, q)| {
                let v: Vec<f64> = samples
                    .iter()
                    .map(|s| q.of(s.torques.as_ref().unwrap()))
                    .collect::<Option<_>>()?;
                let (hi, lo) = first_extremes(&v)?;
                let at = |i: usize| Extreme {
                    value: v[i],
                    sample: i,
                    u: samples[i].u,
                    t: samples[i].motion.as_ref().map(|m| m.t),
                };
                Some(Turning {
                    name,
                    unit,
                    max: at(hi),
                    min: at(lo),
                })
            })
            .collect();
        assert_eq!(expected.len(), 3 * 4 + 3);
        let doubled: Vec<Turning> = tt
            .turning
            .iter()
            .map(|r| {
                let mut r = r.clone();
                r.max.sample *= 2;
                r.min.sample *= 2;
                r
            })
            .collect();
        assert_eq!(expected, doubled);
        for block in [1, 2, 3, 5, samples.len()] {
            let mut running = RunningTorqueTurning::new(&chain);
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
