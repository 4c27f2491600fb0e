//! "Did you mean ...?" for misspelt keys, enum values, units and link names.
//!
//! A suggestion is the candidate closest to the word by Levenshtein distance (case-insensitive,
//! counted in `char`s: [`strsim::levenshtein`], which the xacro expander uses too), at most 2
//! edits away and fewer edits than half the word's length, so that a one-letter key is never
//! "corrected" into another one-letter key. Ties go to the first candidate in the list.

/// The candidate closest to `word`, if one is close enough (see the module docs).
///
/// # Example
/// ```
/// use chainacc::suggest::closest;
/// assert_eq!(closest("positon", ["name", "position", "seed"]), Some("position"));
/// assert_eq!(closest("colour", ["name", "position", "seed"]), None);
/// assert_eq!(closest("w", ["x", "y", "z"]), None);
/// ```
pub fn closest<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let lower = word.to_lowercase();
    let limit = 2.min(word.chars().count() / 2);
    let mut best: Option<(usize, &str)> = None;
    for c in candidates {
        if c == word {
            continue;
        }
        let d = strsim::levenshtein(&lower, &c.to_lowercase());
        let close = d <= limit || (d == 0 && !c.is_empty());
        if close && best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, c));
        }
    }
    best.map(|(_, c)| c)
}

/// For serde's "unknown field `positon`, expected one of `name`, `position`, ..." (also
/// "unknown variant ...", and the "expected `x`" and "expected `a` or `b`" forms): the closest
/// expected name, as "did you mean `position`?".
///
/// # Example
/// ```
/// let msg = "points[0]: unknown field `positon`, expected one of `name`, `position`, `seed`";
/// assert_eq!(
///     chainacc::suggest::for_serde_message(msg).as_deref(),
///     Some("did you mean `position`?")
/// );
/// ```
pub fn for_serde_message(message: &str) -> Option<String> {
    let start = ["unknown field `", "unknown variant `"]
        .iter()
        .find_map(|p| message.find(p).map(|i| i + p.len()))?;
    let rest = &message[start..];
    let end = rest.find('`')?;
    let word = &rest[..end];
    let expected = &rest[end..];
    let expected = &expected[expected.find(", expected ")? + ", expected ".len()..];
    // The names are the backticked tokens: `a`, `b` ... (odd pieces of a split on '`').
    let names = expected.split('`').skip(1).step_by(2);
    closest(word, names).map(|c| format!("did you mean `{c}`?"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distances_are_counted_in_chars() {
        // strsim's distance, checked by hand: one edit per changed, dropped or added `char`
        let d = strsim::levenshtein;
        assert_eq!(d("", ""), 0);
        assert_eq!(d("abc", ""), 3);
        assert_eq!(d("", "abc"), 3);
        assert_eq!(d("kitten", "sitting"), 3);
        assert_eq!(d("flaw", "lawn"), 2);
        assert_eq!(d("µm", "um"), 1);
        assert_eq!(d("joint_scale", "joint_scael"), 2);
    }

    #[test]
    fn closest_is_close_enough() {
        assert_eq!(closest("sed", ["seed", "name"]), Some("seed"));
        assert_eq!(closest("tp", ["tip", "tool"]), Some("tip"));
        assert_eq!(closest("Position", ["position"]), Some("position"));
        assert_eq!(closest("MM", ["m", "mm"]), Some("mm"));
        assert_eq!(
            closest("trajectorys", ["points", "trajectories"]),
            Some("trajectories")
        );
        assert_eq!(closest("colour", ["robot", "display", "allowed"]), None);
        assert_eq!(closest("abcdef", ["uvwxyz"]), None);
    }

    #[test]
    fn serde_forms() {
        let s = |m: &str| for_serde_message(m);
        assert_eq!(
            s("unknown field `lenght`, expected `angle` or `length`").as_deref(),
            Some("did you mean `length`?")
        );
        assert_eq!(
            s("unknown field `xx`, expected `x`").as_deref(),
            Some("did you mean `x`?")
        );
        assert_eq!(
            s("methods[0]: unknown variant `equal-error`, expected `equal-errors` or `equal-effects`")
                .as_deref(),
            Some("did you mean `equal-errors`?")
        );
        assert_eq!(
            s("unknown field `colour`, expected one of `robot`, `display`"),
            None
        );
        assert_eq!(s("unknown field `a`, there are no fields"), None);
        assert_eq!(s("invalid type: string \"many\", expected usize"), None);
    }
}
