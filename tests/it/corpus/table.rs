//! The table of what chainacc does with each file of the corpus
//! (`tests/data/corpus/expected.txt`): reading it, comparing it with what happened, recording it.

use crate::common::fixtures::repo;
use std::collections::BTreeMap;
use std::path::PathBuf;

/// `tests/data/corpus/expected.txt`.
pub(super) fn table_path() -> PathBuf {
    repo("tests/data/corpus/expected.txt")
}

/// The reasons of a refusal (or a failed analysis) as the table writes them: the part of the
/// message that says why. A message that holds none is written whole (and then needs a reason of
/// its own, and a line in the README).
pub(super) const REASONS: &[&str] = &[
    "the file is empty",
    "the robot has no <link>",
    "which does not exist",
    "does not exist",
    "which is itself a mimic joint",
    "has no child joints",
    "has no moving joint",
    "has no <limit> (or an all-zero one)",
    "is floating",
    "is planar",
    "is spherical",
    "inverse kinematics did not converge",
];

/// One line of the table: `file | what | outcome | detail`.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
pub(super) struct Line {
    pub file: String,
    /// `init`, or `leaf NAME`.
    pub what: String,
    /// `loads` (init only), `refused` or `analyze fails` (init only).
    pub outcome: String,
    /// For `loads`: the tip and the joint types; otherwise the reason (a part of the message).
    pub detail: String,
}

impl Line {
    pub(super) fn text(&self) -> String {
        format!(
            "{} | {} | {} | {}",
            self.file, self.what, self.outcome, self.detail
        )
    }

    /// Whether an observed line (with the whole message as its detail) is this expected one.
    pub(super) fn matches(&self, observed: &Line) -> bool {
        (&self.file, &self.what, &self.outcome)
            == (&observed.file, &observed.what, &observed.outcome)
            && if self.outcome == "loads" {
                self.detail == observed.detail
            } else {
                observed.detail.contains(&self.detail)
            }
    }
}

/// The reason the table writes for a message.
pub(super) fn reason_of(message: &str) -> String {
    REASONS
        .iter()
        .find(|r| message.contains(*r))
        .map_or_else(|| message.to_string(), |r| r.to_string())
}

/// The lines of the table (comments and empty lines skipped).
pub(super) fn read_table() -> Vec<Line> {
    let text = std::fs::read_to_string(table_path()).expect("tests/data/corpus/expected.txt");
    let mut lines = Vec::new();
    for (i, l) in text.lines().enumerate() {
        if l.trim().is_empty() || l.starts_with('#') {
            continue;
        }
        let parts: Vec<&str> = l.split(" | ").collect();
        assert_eq!(parts.len(), 4, "expected.txt:{}: not 4 fields: {l}", i + 1);
        lines.push(Line {
            file: parts[0].into(),
            what: parts[1].into(),
            outcome: parts[2].into(),
            detail: parts[3].into(),
        });
    }
    lines
}

/// Every observed line against the table: the lines missing from it, the lines it has that did
/// not happen.
pub(super) fn compare(expected: &[Line], observed: &[Line]) -> Vec<String> {
    let mut problems = Vec::new();
    for ob in observed {
        if !expected.iter().any(|e| e.matches(ob)) {
            let hint = Line {
                detail: if ob.outcome == "loads" {
                    ob.detail.clone()
                } else {
                    reason_of(&ob.detail)
                },
                ..ob.clone()
            };
            problems.push(format!(
                "not in the table: {}\n    (message: {})",
                hint.text(),
                ob.detail
            ));
        }
    }
    for e in expected {
        let happened = observed.iter().any(|ob| e.matches(ob));
        let leaf_loads = e.what.starts_with("leaf ")
            && !observed
                .iter()
                .any(|ob| (&ob.file, &ob.what) == (&e.file, &e.what));
        if leaf_loads {
            problems.push(format!("in the table but the leaf loads: {}", e.text()));
        } else if !happened {
            problems.push(format!("in the table but did not happen: {}", e.text()));
        }
    }
    problems
}

/// The comment at the top of the table.
const TABLE_HEADER: &str = "\
# What chainacc does with each file of the example-robot-data corpus (tests/corpus.rs checks it
# through the real binary). Fields are separated by ' | ':
#
#   FILE | init | loads | TIP (TYPES)       `chainacc init FILE` guesses the tip TIP (a chain of
#                                           TYPES) and `chainacc analyze` runs its config
#   FILE | init | refused | REASON          `chainacc init FILE` refuses the file, saying REASON
#   FILE | init | analyze fails | REASON    init writes a config that `analyze` then fails on
#   FILE | leaf NAME | refused | REASON     `chainacc info FILE --tip NAME` refuses the chain to
#                                           the leaf link NAME, saying REASON
#
# Every leaf link not listed loads. REASON is a part of the message; every REASON of a refusal
# is explained in the README's \"What chainacc refuses, and why\".
#
# Known to change:
# - 'a mimic joint': these leaves load once mimic joints are supported (issue 9, item 3);
# - 'inverse kinematics did not converge': init's point is off the plane of a planar arm, or
#   the IK tolerance is not reached there (issue 9, item 7);
# - the tips init guesses (issue 9, item 8).
# Re-record with `CHAINACC_CORPUS_RECORD=1 cargo test --release --test corpus` and review the diff.
";

/// Writes the table from the observed lines of every file (by file name).
pub(super) fn record(observed: &BTreeMap<String, Vec<Line>>) {
    let mut out = String::from(TABLE_HEADER);
    for (file, lines) in observed {
        out.push('\n');
        let mut lines: Vec<Line> = lines
            .iter()
            .map(|l| Line {
                detail: if l.outcome == "loads" {
                    l.detail.clone()
                } else {
                    reason_of(&l.detail)
                },
                ..l.clone()
            })
            .collect();
        // The init line first, then the refused leaves by reason.
        lines.sort_by_key(|l| (l.what != "init", l.detail.clone(), l.what.clone()));
        for l in lines {
            debug_assert_eq!(&l.file, file);
            out.push_str(&l.text());
            out.push('\n');
        }
    }
    std::fs::write(table_path(), out).unwrap();
    eprintln!("recorded {}", table_path().display());
}

/// The guide's chapter "What chainacc refuses, and why" (`docs/src/refuses.md`).
pub(super) fn readme_refusals() -> String {
    std::fs::read_to_string(repo("docs/src/refuses.md"))
        .expect("the guide's chapter \"What chainacc refuses, and why\" (docs/src/refuses.md)")
}
