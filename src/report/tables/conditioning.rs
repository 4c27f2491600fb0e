//! The lines about the conditioning of the tool point's Jacobian: its condition number and
//! singular values, the near-singular warning, and the worst conditioning along a trajectory.

use super::{Ctx, sum_unit};
use crate::analysis::TrajectoryAnalysis;
use crate::tolerance::{Conditioning, NEAR_SINGULAR_CONDITION};

use crate::report::number::{condition as condition_text, fixed, magnitude as magnitude_text};

fn direction_text(d: &[f64; 3]) -> String {
    format!(
        "({}, {}, {})",
        fixed(d[0], 6),
        fixed(d[1], 6),
        fixed(d[2], 6)
    )
}

/// `Jacobian condition number 5.82 (singular values 1.723835, 1.517915, 0.296266 m/rad)`, or
/// `undefined, rank 2 of 3` in place of the number.
pub(crate) fn conditioning_line(c: &Ctx, k: &Conditioning) -> String {
    conditioning_line_of(c, k, false)
}

/// [`conditioning_line`] of the tool point's Jacobian, or of the angular rows (`angular`).
pub(crate) fn conditioning_line_of(c: &Ctx, k: &Conditioning, angular: bool) -> String {
    let what = if angular {
        "Angular Jacobian"
    } else {
        "Jacobian"
    };
    let number = match k.condition_number {
        Some(v) => condition_text(v),
        None => format!("undefined, rank {} of 3", k.rank),
    };
    format!(
        "{what} condition number {number} (singular values {} {})",
        k.singular_values
            .iter()
            .map(|&v| magnitude_text(v))
            .collect::<Vec<_>>()
            .join(", "),
        sum_unit(c, angular)
    )
}

/// The near-singular warning, one string per line; empty when the configuration is not near
/// singular.
pub(crate) fn singular_warning(k: &Conditioning) -> Vec<String> {
    if !k.near_singular {
        return Vec::new();
    }
    let first = match k.condition_number {
        None => format!(
            "warning: NEAR SINGULAR (rank {} of 3): the tool point cannot move along {} (base frame, \
             to first order).",
            k.rank,
            k.immobile_directions
                .iter()
                .map(direction_text)
                .collect::<Vec<_>>()
                .join(" nor along ")
        ),
        Some(v) => format!(
            "warning: NEAR SINGULAR: Jacobian condition number {} is above {}: the tool point \
             barely moves along {} (base frame).",
            condition_text(v),
            NEAR_SINGULAR_CONDITION,
            direction_text(&k.weakest_direction)
        ),
    };
    vec![
        first,
        "The allowed joint errors are the first-order rule's and stay finite, but the inverse \
         problem is ill-conditioned: along that direction the tool point moves at second order at \
         most, which first order does not see; rely on the corner check and the whole-box \
         (certified) values."
            .into(),
    ]
}

/// The largest Jacobian condition number along a trajectory and where; `None` without samples.
pub(crate) fn path_conditioning_line(c: &Ctx, t: &TrajectoryAnalysis) -> Option<String> {
    // Over every sample, also those a streamed trajectory does not keep.
    let k = &t.conditioning;
    let largest = k.largest.map(|(v, s)| {
        format!(
            "largest {} at s = {} {}",
            condition_text(v),
            c.len(s),
            c.lu()
        )
    });
    match (k.first_rank_deficient_s, largest) {
        (None, None) => None,
        (None, Some(l)) => Some(format!("Jacobian condition number along the path: {l}")),
        (Some(s), l) => Some(format!(
            "Jacobian condition number along the path: undefined (rank below 3) at {} of {} \
             samples, the first at s = {} {}{}",
            k.rank_deficient,
            k.samples,
            c.len(s),
            c.lu(),
            l.map_or(String::new(), |l| format!("; elsewhere {l}"))
        )),
    }
}
