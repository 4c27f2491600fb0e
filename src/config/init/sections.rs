//! The sections of the starter config, one function each, in the order they are written: the
//! header comment, `robot` (with the tip link and the tool), `display`, `allowed`, `methods`,
//! `points` and `trajectories`. Each appends its lines to the text.

use super::choose::{rounded, segment};
use super::yaml::{comment_lines, joint_values, keyed, num, position, yaml_str};
use super::{ALLOWED, Home, SAMPLES, SEGMENT, StarterOptions};
use crate::model::Chain;
use std::fmt::Write as _;

const AXES: [&str; 3] = ["x", "y", "z"];

/// The comment at the top: the robot, its chain, and how to run and edit the file.
pub(super) fn header(o: &mut String, chain: &Chain) {
    comment_lines(
        o,
        0,
        &format!(
            "Starter config for robot '{}' ({}, {} joints), chain {} -> {}, written by \
             `chainacc init`. Run it with `chainacc analyze THIS_FILE --out results/`, then edit the \
             point, the trajectory and the allowed errors to suit the task (docs/src/config.md lists every key).",
            chain.robot_name(),
            chain.type_string(),
            chain.dof(),
            chain.base_link(),
            chain.tip_link()
        ),
    );
    let _ = writeln!(o, "#");
    comment_lines(
        o,
        0,
        "Numbers are SI (m, rad) unless they carry a unit: \"0.5 mm\", \"30 deg\".",
    );
}

/// `robot:`: the URDF as written, the base link, the tip link and the tool.
pub(super) fn robot(
    o: &mut String,
    chain: &Chain,
    urdf_path_as_written: &str,
    options: &StarterOptions,
) {
    keyed(o, "robot:", "which URDF, which chain in it, and the tool");
    if std::path::Path::new(urdf_path_as_written).is_absolute() {
        comment_lines(
            o,
            2,
            "An absolute path, so this file can be saved anywhere.",
        );
    } else {
        comment_lines(
            o,
            2,
            "Relative to this config file's folder. Written as given to `chainacc init`, so it \
             resolves when this file is saved in the folder init ran in; edit it if you save the \
             file elsewhere.",
        );
    }
    keyed(
        o,
        &format!("  urdf: {}", yaml_str(urdf_path_as_written)),
        "the robot (its meshes are never opened)",
    );
    super::xacro_keys::write(o, options);
    keyed(
        o,
        &format!("  base: {}", yaml_str(chain.base_link())),
        if options.base_given {
            "base link, as given; positions are in its frame"
        } else {
            "the URDF's root link (the default); positions are in its frame"
        },
    );
    tip(o, chain, options);
    tool(o, chain);
}

/// `robot.tip`, and when it was guessed among several leaves, why and what the others are.
fn tip(o: &mut String, chain: &Chain, options: &StarterOptions) {
    let tip = format!("  tip: {}", yaml_str(chain.tip_link()));
    match options.tip_guess {
        None => keyed(o, &tip, "tip link, as given"),
        Some(g) if g.leaves.len() == 1 => keyed(o, &tip, "the only leaf link (the default)"),
        Some(g) => {
            let moving = g.chosen().map_or(chain.dof(), |l| l.moving_joints);
            let inside = g.leaves.iter().filter(|l| !l.is_leaf).count();
            let leaves = g.leaves.len() - inside;
            let kinds = match inside {
                0 => format!("{leaves} leaf links"),
                _ => format!(
                    "{} candidate tips ({leaves} leaf link{} and {inside} link{} inside the tree \
                     named like a tool or holding a hand)",
                    g.leaves.len(),
                    if leaves == 1 { "" } else { "s" },
                    if inside == 1 { "" } else { "s" }
                ),
            };
            comment_lines(
                o,
                2,
                &format!(
                    "Guessed: the URDF has {kinds} below '{}'; this one ends the longest chain of \
                     moving joints ({moving}) that is not a gripper's or a hand's finger (ties go \
                     to a name like tool, tcp, flange or end effector, then gripper or hand, then \
                     to the deepest link). To analyse another, put its name here (or run init \
                     with --tip). The others:",
                    g.base
                ),
            );
            for l in g.alternatives() {
                let what = match &l.problem {
                    None => format!(
                        "{}: {} moving joint{}{}{}",
                        l.link,
                        l.moving_joints,
                        if l.moving_joints == 1 { "" } else { "s" },
                        if l.finger { ", a finger" } else { "" },
                        if l.is_leaf { "" } else { ", inside the tree" }
                    ),
                    Some(p) => format!("{}: cannot be a tip: {p}", l.link),
                };
                comment_lines(o, 2, &format!("  {what}"));
            }
            keyed(o, &tip, "tip link (guessed, see above)");
        }
    }
}

/// `robot.tool`: the chain's tool frame, or a commented-out example when it has none.
fn tool(o: &mut String, chain: &Chain) {
    let t = chain.tool().translation.vector;
    let (roll, pitch, yaw) = chain.tool().rotation.euler_angles();
    let has_rotation = [roll, pitch, yaw].iter().any(|a| a.abs() > 1e-12);
    if t.norm() > 0.0 || has_rotation {
        keyed(o, "  tool:", "the tool frame in the tip link's frame");
        keyed(
            o,
            &format!("    xyz: {}", position([t.x, t.y, t.z])),
            "m: the tool point, analysed below",
        );
        if has_rotation {
            keyed(
                o,
                &format!(
                    "    rpy: [\"{} deg\", \"{} deg\", \"{} deg\"]",
                    num(roll.to_degrees(), 9),
                    num(pitch.to_degrees(), 9),
                    num(yaw.to_degrees(), 9)
                ),
                "URDF convention (fixed axes X, Y, Z)",
            );
        }
    } else {
        keyed(
            o,
            "  # tool:",
            "optional: the tool frame in the tip link's frame",
        );
        keyed(
            o,
            "  #   xyz: [0, 0, 0.1]",
            "m; without a tool, the tip link's origin",
        );
        keyed(
            o,
            "  #   rpy: [0, 0, 0]",
            "rad, URDF convention (fixed axes X, Y, Z); optional",
        );
    }
}

/// `display:`: degrees and millimetres.
pub(super) fn display(o: &mut String) {
    keyed(o, "display:", "units of the printed results and CSV files");
    keyed(o, "  angle: deg", "deg or rad");
    keyed(o, "  length: mm", "m or mm");
}

/// `allowed:`: [`ALLOWED`] along each base axis.
pub(super) fn allowed(o: &mut String) {
    keyed(
        o,
        "allowed:",
        "allowed |error| of the tool point along the base axes",
    );
    let a = num(ALLOWED * 1e3, 6);
    for axis in AXES {
        keyed(
            o,
            &format!("  {axis}: {a} mm"),
            &format!("allowed |d{axis}|"),
        );
    }
}

/// `methods:`: equal errors, or equal effects for a chain that mixes revolute and prismatic
/// joints.
pub(super) fn methods(o: &mut String, chain: &Chain) {
    if chain.mixes_units() {
        comment_lines(
            o,
            0,
            &format!(
                "How the allowed error is shared among the joints. The chain mixes revolute and \
                 prismatic joints ({}): equal errors would add radians to metres, so this uses \
                 equal-effects (each joint the same share of the error). For the paper's \
                 equal-errors (eq. 16), add per-joint factors c_j (dq_j = c_j t), e.g. \
                 `joint_scale: [1, ..., 0.01]`, and put equal-errors in the list.",
                chain.type_string()
            ),
        );
        keyed(o, "methods: [equal-effects]", "equal-errors, equal-effects");
    } else {
        comment_lines(
            o,
            0,
            "How the allowed error is shared among the joints: equal-errors (the paper's eq. 16, \
             every joint the same error) and/or equal-effects (each joint the same share of the error).",
        );
        keyed(o, "methods: [equal-errors]", "equal-errors, equal-effects");
    }
}

/// The `seed:` line of the point and of the trajectory: `home`'s joint values.
fn seed(chain: &Chain, home: &Home) -> String {
    format!("    seed: {}", joint_values(chain, &home.q))
}

/// `points:`: the tool point at `home`, why it was chosen (or a warning), and its seed.
pub(super) fn points(o: &mut String, chain: &Chain, home: &Home) {
    keyed(
        o,
        "points:",
        "every IK branch, the allowed joint errors, the corner check",
    );
    keyed(
        o,
        "  - name: P0",
        "letters, digits, - _ . (names the file P0_corners.csv)",
    );
    let sv = &home.singular_values;
    let mut about = format!("The tool point at {}", home.label);
    if home.trouble.is_none() {
        about.push_str(", inside the joint limits and away from singularities");
    }
    if let (Some(max), Some(min)) = (sv.first(), sv.last()) {
        let _ = write!(
            about,
            " (singular values of the tool-point Jacobian {min:.3} .. {max:.3} m/rad or m/m)"
        );
    }
    about.push('.');
    if home.trouble.is_none() {
        for r in &home.rejected {
            let _ = write!(about, " Passed over: {r}.");
        }
    }
    comment_lines(o, 4, &about);
    if let Some(t) = &home.trouble {
        comment_lines(
            o,
            4,
            &format!(
                "WARNING: none of the candidate configurations (q = 0, the middle of the joint \
                 ranges, and four turns about it) passed every check. This one, the best of them: \
                 {t}. Choose the point and the seed by hand (`chainacc fk` and `chainacc ik \
                 --all` help)."
            ),
        );
    }
    keyed(
        o,
        &format!("    position: {}", position(home.point)),
        "m, in the base frame",
    );
    let names: Vec<&str> = chain.joints().iter().map(|j| j.name.as_str()).collect();
    comment_lines(o, 4, &format!("Joints: {}.", names.join(", ")));
    keyed(
        o,
        &seed(chain, home),
        "start of Newton-Raphson: picks the IK branch",
    );
    keyed(
        o,
        "    # branch: 0",
        "or an index into the sorted list of branches",
    );
}

/// `trajectories:`: a segment through the point along `home.axis`, or a path in joint space when
/// no segment can be followed.
pub(super) fn trajectories(o: &mut String, chain: &Chain, home: &Home) {
    keyed(
        o,
        "trajectories:",
        "warm-started IK and the allowed errors at every sample",
    );
    match home.axis {
        Some(axis) => segment_trajectory(o, chain, home, axis),
        None => joint_path_trajectory(o, chain, home),
    }
}

/// A [`SEGMENT`] long line along base axis `axis` through the point, from P0's branch.
fn segment_trajectory(o: &mut String, chain: &Chain, home: &Home, axis: usize) {
    let (a, b) = segment(home.point, axis);
    let name = format!("P0{}", AXES[axis]);
    keyed(
        o,
        &format!("  - name: {name}"),
        &format!("names the file {name}.csv"),
    );
    let mut about = format!(
        "A {} mm segment along {} through P0",
        num(SEGMENT * 1e3, 3),
        AXES[axis]
    );
    if axis > 0 {
        let _ = write!(
            about,
            " (along {} the chain cannot follow a segment cleanly)",
            AXES[..axis].join(" or ")
        );
    }
    about.push_str(
        "; or give `waypoints: [[x, y, z], ...]` (a polyline), or `joint_path: [[...], ...]` \
         (a path in joint space).",
    );
    comment_lines(o, 4, &about);
    keyed(
        o,
        &format!("    line: {{ from: {}, to: {} }}", position(a), position(b)),
        "m, in the base frame",
    );
    keyed(
        o,
        &format!("    samples: {SAMPLES}"),
        "evenly spaced, ends included",
    );
    keyed(
        o,
        &seed(chain, home),
        "IK start at the first sample: P0's branch",
    );
}

/// No segment works: a path in joint space about the configuration always does.
fn joint_path_trajectory(o: &mut String, chain: &Chain, home: &Home) {
    let step = |j: &crate::model::Joint| if j.kind.is_rotational() { 0.05 } else { 0.005 };
    let about = |sign: f64| -> Vec<f64> {
        chain
            .joints()
            .iter()
            .zip(&home.q)
            .map(|(j, q)| q + sign * step(j))
            .collect()
    };
    let (lo, hi) = (about(-1.0), about(1.0));
    keyed(o, "  - name: P0q", "names the file P0q.csv");
    comment_lines(
        o,
        4,
        "No 50 mm segment along x, y or z through P0 could be followed cleanly, so this \
         path is in joint space: every joint from -0.05 rad (or -5 mm) to +0.05 rad (or \
         +5 mm) about P0's seed. No IK is needed.",
    );
    keyed(
        o,
        &format!(
            "    joint_path: [{}, {}]",
            joint_values(chain, &rounded(chain, &lo)),
            joint_values(chain, &rounded(chain, &hi))
        ),
        "joint values",
    );
    keyed(
        o,
        &format!("    samples: {SAMPLES}"),
        "evenly spaced, ends included",
    );
}
