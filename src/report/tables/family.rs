//! A continuous family of IK solutions (more joints than the target constrains): which of the
//! distinct members the multi-start found are shown, and what to say about the family.

use crate::kinematics::ik::wrap;

/// How many members of a family the text and HTML show.
pub(crate) const FAMILY_ROWS: usize = 6;

/// Up to `count` indices into `qs`, spread over the family by farthest-point selection (each next
/// one the farthest in joint space from those already taken, angles compared modulo 2 pi),
/// starting from `keep` (always included); sorted.
pub(crate) fn spread(rot: &[bool], qs: &[&[f64]], keep: &[usize], count: usize) -> Vec<usize> {
    let distance = |a: &[f64], b: &[f64]| -> f64 {
        a.iter()
            .zip(b)
            .zip(rot)
            .map(|((x, y), &r)| {
                let d = if r { wrap(x - y) } else { x - y };
                d * d
            })
            .sum::<f64>()
    };
    let mut taken: Vec<usize> = Vec::new();
    for &k in keep {
        if k < qs.len() && !taken.contains(&k) {
            taken.push(k);
        }
    }
    if taken.is_empty() && !qs.is_empty() {
        taken.push(0);
    }
    let mut nearest: Vec<f64> = (0..qs.len())
        .map(|i| {
            taken
                .iter()
                .map(|&t| distance(qs[i], qs[t]))
                .fold(f64::INFINITY, f64::min)
        })
        .collect();
    while taken.len() < count.min(qs.len()) {
        let Some((next, _)) = nearest
            .iter()
            .enumerate()
            .filter(|(i, _)| !taken.contains(i))
            .max_by(|a, b| a.1.total_cmp(b.1).then(b.0.cmp(&a.0)))
        else {
            break;
        };
        taken.push(next);
        for (i, d) in nearest.iter_mut().enumerate() {
            *d = d.min(distance(qs[i], qs[next]));
        }
    }
    taken.sort_unstable();
    taken
}

/// The sentence about a family: its dimension, how many members were found and shown, and what to
/// do instead (`advice`, e.g. "give one configuration with --joints").
pub(crate) fn family_note(
    joints: usize,
    equations: usize,
    dimension: usize,
    found: usize,
    shown: usize,
    advice: &str,
) -> String {
    let why = if joints - dimension == equations {
        format!("{joints} joints for {equations} equations")
    } else {
        format!(
            "{joints} joints, but the Jacobian of the {equations} equations has rank {} only: some \
             joint motions do not move the tool",
            joints - dimension
        )
    };
    format!(
        "The solutions form a continuous family of dimension {dimension} ({why}): the multi-start \
         found {found} distinct members of it, not {found} branches; {shown} spread-out ones are \
         shown (farthest-point selection). {advice}"
    )
}

/// The branches of a point that the text and HTML show: of a continuous family a few spread-out
/// members with the analysed one and the best one; otherwise every branch (`None`).
pub(crate) fn point_picks(
    c: &super::Ctx,
    p: &crate::analysis::PointAnalysis,
) -> Option<Vec<usize>> {
    if p.family_dimension == 0 {
        return None;
    }
    let qs: Vec<&[f64]> = p.branches.iter().map(|b| b.q.as_slice()).collect();
    let keep: Vec<usize> = std::iter::once(p.chosen).chain(p.best_branch).collect();
    Some(spread(&c.rot, &qs, &keep, FAMILY_ROWS))
}

/// The notes under a point's branch table: what the family is (when the branches are a
/// continuous family) and how far the target is from the point reached (when it is only
/// approached).
pub(crate) fn point_notes(c: &super::Ctx, p: &crate::analysis::PointAnalysis) -> Vec<String> {
    let mut notes = Vec::new();
    if let Some(picks) = point_picks(c, p) {
        notes.push(family_note(
            c.n(),
            3,
            p.family_dimension,
            p.branches.len(),
            picks.len(),
            "Every member is in summary.json; the point's `seed:` picks the member IK reaches \
             from it (or `branch: N` one of the list).",
        ));
    }
    if let Some(s) = &p.shortfall {
        notes.push(shortfall_text(s));
    }
    notes
}

/// `the target is 5.0e-7 m from the closest point the chain reaches; it cannot move along (...)`.
pub(crate) fn shortfall_text(s: &crate::analysis::Shortfall) -> String {
    // No "-0.000000" for a component below the printed digits.
    let d = |v: f64| crate::report::number::fixed_no_minus_zero(v, 6);
    format!(
        "The target is {:.1e} m from the closest point the chain reaches; it cannot move along \
         ({}, {}, {}) (base frame, to first order). The allowed errors are those of the point \
         reached.",
        s.distance_m,
        d(s.direction[0]),
        d(s.direction[1]),
        d(s.direction[2])
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spread_starts_from_kept_and_goes_far() {
        let qs: Vec<Vec<f64>> = (0..10).map(|i| vec![0.1 * i as f64, 0.0]).collect();
        let refs: Vec<&[f64]> = qs.iter().map(|q| q.as_slice()).collect();
        assert_eq!(spread(&[true, true], &refs, &[3], 3), [0, 3, 9]);
        assert_eq!(spread(&[true, true], &refs, &[], 2), [0, 9]);
        assert_eq!(spread(&[true, true], &refs, &[2, 2], 1), [2]);
        assert_eq!(spread(&[true, true], &refs, &[], 20).len(), 10);
    }
}
