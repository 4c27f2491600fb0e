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
/// (smallest), so the first sample stays on a tie (as [`turning`] decides).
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

/// The turning values of `values` (one per sample), sampled at path parameters `u` and, for a
/// timed path, times `t` (both as long as `values`). Non-finite values are skipped; `None` when
/// no value is finite.
///
/// # Example
/// ```
/// use chainacc::analysis::turning::turning;
/// let v = [0.0, 2.0, -1.0, 2.0];
/// let u = [0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0];
/// let t = [0.0, 0.5, 1.0, 1.5];
/// let r = turning("dx", "m", &v, &u, Some(&t)).unwrap();
/// assert_eq!((r.max.value, r.max.sample, r.max.t), (2.0, 1, Some(0.5)));
/// assert_eq!((r.min.value, r.min.sample, r.min.u), (-1.0, 2, 2.0 / 3.0));
/// assert!(turning("dx", "m", &[f64::NAN], &[0.0], None).is_none());
/// ```
pub fn turning(
    name: &str,
    unit: &'static str,
    values: &[f64],
    u: &[f64],
    t: Option<&[f64]>,
) -> Option<Turning> {
    debug_assert_eq!(values.len(), u.len());
    let at = |k: usize| Extreme {
        value: values[k],
        sample: k,
        u: u[k],
        t: t.map(|t| t[k]),
    };
    let mut finite = (0..values.len()).filter(|&k| values[k].is_finite());
    let first = finite.next()?;
    let (mut hi, mut lo) = (first, first);
    for k in finite {
        if values[k] > values[hi] {
            hi = k;
        }
        if values[k] < values[lo] {
            lo = k;
        }
    }
    Some(Turning {
        name: name.to_string(),
        unit,
        max: at(hi),
        min: at(lo),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ties_keep_the_first_sample_and_nan_is_skipped() {
        let v = [f64::NAN, 1.0, 1.0, 0.5, 0.5];
        let u = [0.0, 0.25, 0.5, 0.75, 1.0];
        let r = turning("q", "rad", &v, &u, None).unwrap();
        assert_eq!((r.max.sample, r.min.sample), (1, 3));
        assert_eq!(r.max.t, None);
    }
}
