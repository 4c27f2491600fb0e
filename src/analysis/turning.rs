//! Turning values (Negrean & Crisan, eq. 58): the largest and the smallest value of each error
//! component along a trajectory, and where they occur.
//!
//! Every error of the motion (pose, velocity, acceleration, torque) is sampled along the path;
//! its turning values are the extremes over the samples, each with the sample index, the path
//! parameter `u` (0 at the start, 1 at the end) and, for a timed trajectory, the time. Shared by
//! the kinematic and the dynamic errors, so that every report prints them the same way.

use serde::Serialize;

/// One extreme of a quantity along a trajectory.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Extreme {
    /// The value (SI units of its quantity).
    pub value: f64,
    /// The sample where it occurs (the first one, on a tie).
    pub sample: usize,
    /// The path parameter of that sample (0 .. 1).
    pub u: f64,
    /// The time of that sample (s), for a timed trajectory.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub t: Option<f64>,
}

/// Takes `here` into the largest and smallest values so far of a quantity (`slot`, `(max, min)`)
/// along a path walked in order: a strictly larger (smaller) value replaces the largest
/// (smallest), so the first sample stays on a tie.
pub(crate) fn track(slot: &mut Option<(Extreme, Extreme)>, here: Extreme) {
    match slot {
        None => *slot = Some((here, here)),
        Some((hi, lo)) => {
            if here.value > hi.value {
                *hi = here;
            }
            if here.value < lo.value {
                *lo = here;
            }
        }
    }
}

/// The samples holding the extremes so far of `slots` (see [`track`]): the samples to keep.
pub(crate) fn extreme_samples(slots: &[Option<(Extreme, Extreme)>]) -> Vec<usize> {
    slots
        .iter()
        .flatten()
        .flat_map(|(hi, lo)| [hi.sample, lo.sample])
        .collect()
}

/// The turning values of one named quantity: its maximum and its minimum along the path.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Turning {
    /// The quantity, e.g. `dx` or `joint2.tau`.
    pub name: String,
    /// Its SI unit, e.g. `m`, `rad/s`, `N m`.
    pub unit: &'static str,
    /// The largest value.
    pub max: Extreme,
    /// The smallest value.
    pub min: Extreme,
}

/// The first largest and the first smallest of `values` with their samples (finite values only;
/// `None` when none is finite): a plain scan, the reference of the running reductions' tests.
#[cfg(test)]
pub(crate) fn first_extremes(values: &[f64]) -> Option<(usize, usize)> {
    let finite: Vec<usize> = (0..values.len())
        .filter(|&k| values[k].is_finite())
        .collect();
    let hi = finite
        .iter()
        .copied()
        .find(|&k| finite.iter().all(|&i| values[i] <= values[k]))?;
    let lo = finite
        .iter()
        .copied()
        .find(|&k| finite.iter().all(|&i| values[i] >= values[k]))?;
    Some((hi, lo))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Along a path walked in order, `track` keeps the first sample of a tie and skips nothing
    /// it is given: the extremes a plain scan finds, ties and a NaN-free path included.
    #[test]
    fn track_keeps_the_first_sample_of_a_tie() {
        let v = [0.5, 1.0, 1.0, -2.0, 0.5, -2.0, 1.0];
        let mut slot = None;
        for (k, &value) in v.iter().enumerate() {
            let here = Extreme {
                value,
                sample: k,
                u: k as f64 / 6.0,
                t: None,
            };
            track(&mut slot, here);
        }
        let (hi, lo) = slot.unwrap();
        assert_eq!(
            (hi.sample, hi.value, lo.sample, lo.value),
            (1, 1.0, 3, -2.0)
        );
        assert_eq!(first_extremes(&v), Some((1, 3)));
        assert_eq!(extreme_samples(&[slot, None]), [1, 3]);
        assert_eq!(
            first_extremes(&[f64::NAN, 2.0, f64::INFINITY]),
            Some((1, 1))
        );
        assert_eq!(first_extremes(&[f64::NAN]), None);
    }
}
