//! Fuzzing with random chains written as URDF text (see `tests/common/fuzz/` for the machinery
//! and what is checked).
//!
//! * **Random chains as URDF text** (`random_chains_through_urdf_text`): 1-8 joints of random
//!   kind, axes, offsets and limits, with fixed joints and side branches in between, written with
//!   random number formats, quotes, spacing, element order and (some) names full of spaces, quotes,
//!   `<`, `&` and newlines; the loaded chain must be the chain built directly, then the checks of
//!   every chain that loads, and `chainacc init`'s starter config must parse and analyse (or fail
//!   in one line).
//! * `replay_saved_inputs` replays the saved random chains' texts (`random-chain-*`) named in
//!   `CHAINACC_FUZZ_REPLAY`, through every check of a URDF text on every seed robot.

use crate::common;

use chainacc::ik::{self, IkOptions, Target};
use chainacc::screw::{Pose, pose_from_xyz_rpy};
use chainacc::urdf::{self, ChainSpec};
use chainacc::{Chain, Joint, JointKind, Limits, fk, jacobian};
use common::compare::h;
use common::fuzz::checks::{Depth, check_kinematics, joint_values};
use common::fuzz::load::{allowed_errors, check_starter, replay_urdf_text};
use common::fuzz::strict::{Verdict, compare_with_strict};
use common::fuzz::{Counters, Kind, guarded, replay, run_fuzz};
use common::strategies::{axis, joint_kind, rpy, xyz};
use nalgebra::Vector3;
use proptest::prelude::*;
use std::f64::consts::PI;
use std::fmt::Write as _;

#[derive(Debug, Clone)]
struct RandomJoint {
    kind: JointKind,
    axis: [f64; 3],
    xyz: [f64; 3],
    rpy: [f64; 3],
    limits: (f64, f64),
    /// Fixed joints between the previous link and this joint (each an xyz, rpy).
    fixed_before: Vec<([f64; 3], [f64; 3])>,
    /// A side branch (a leaf link) hangs off this joint's parent link.
    side_branch: bool,
}

#[derive(Debug, Clone)]
struct RandomChain {
    joints: Vec<RandomJoint>,
    tip_fixed: Vec<([f64; 3], [f64; 3])>,
    tool: Option<([f64; 3], [f64; 3])>,
    world_root: bool,
    style: Style,
    u: Vec<f64>,
    allowed: [f64; 3],
    certify: bool,
    init: bool,
}

/// How the URDF text is written.
#[derive(Debug, Clone, Copy)]
struct Style {
    scientific: bool,
    single_quotes: bool,
    separator: &'static str,
    links_last: bool,
    axis_first: bool,
    fancy_names: bool,
}

fn random_joint() -> impl Strategy<Value = RandomJoint> {
    (
        joint_kind(),
        axis(),
        xyz(),
        rpy(),
        (-PI..0.0f64, 0.0..PI),
        prop::collection::vec((xyz(), rpy()), 0..3),
        prop::bool::weighted(0.2),
    )
        .prop_map(
            |(kind, axis, xyz, rpy, (lo, hi), fixed_before, side_branch)| {
                let limits = if kind == JointKind::Prismatic {
                    (lo / PI, hi / PI)
                } else {
                    (lo, hi)
                };
                RandomJoint {
                    kind,
                    axis,
                    xyz,
                    rpy,
                    limits,
                    fixed_before,
                    side_branch,
                }
            },
        )
}

fn random_chain() -> impl Strategy<Value = RandomChain> {
    (
        prop::collection::vec(random_joint(), 1..=8),
        prop::collection::vec((xyz(), rpy()), 0..3),
        prop::option::of((xyz(), rpy())),
        any::<bool>(),
        (
            any::<bool>(),
            any::<bool>(),
            prop::sample::select(&[" ", "  ", "\t", "\n  ", " \r\n "][..]),
            any::<bool>(),
            any::<bool>(),
            prop::bool::weighted(0.3),
        ),
        prop::collection::vec(-1.0f64..1.0, 16),
        allowed_errors(),
        (prop::bool::weighted(0.15), prop::bool::weighted(0.1)),
    )
        .prop_map(
            |(
                joints,
                tip_fixed,
                tool,
                world_root,
                (scientific, single_quotes, separator, links_last, axis_first, fancy_names),
                u,
                allowed,
                (certify, init),
            )| {
                RandomChain {
                    joints,
                    tip_fixed,
                    tool,
                    world_root,
                    style: Style {
                        scientific,
                        single_quotes,
                        separator,
                        links_last,
                        axis_first,
                        fancy_names,
                    },
                    u,
                    allowed,
                    certify,
                    init,
                }
            },
        )
}

impl RandomChain {
    /// The URDF text, and the base and tip link names.
    fn urdf(&self) -> (String, &'static str, String) {
        let s = self.style;
        let q = if s.single_quotes { '\'' } else { '"' };
        let num = |v: f64| {
            if s.scientific {
                format!("{v:e}")
            } else {
                format!("{v}")
            }
        };
        let v3 = |v: &[f64; 3]| {
            v.iter()
                .map(|x| num(*x))
                .collect::<Vec<_>>()
                .join(s.separator)
        };
        let mut links: Vec<String> = vec!["base".into()];
        let mut joints = String::new();
        let fixed_joint = |joints: &mut String,
                           links: &mut Vec<String>,
                           parent: &str,
                           (xyz, rpy): &([f64; 3], [f64; 3])|
         -> String {
            let child = format!("f{}", links.len());
            let _ = write!(
                joints,
                "  <joint name={q}fj{}{q} type={q}fixed{q}>\n    <parent link={q}{parent}{q}/>\n    <child link={q}{child}{q}/>\n    <origin xyz={q}{}{q} rpy={q}{}{q}/>\n  </joint>\n",
                links.len(),
                v3(xyz),
                v3(rpy)
            );
            links.push(child.clone());
            child
        };
        let mut parent = "base".to_string();
        let mut tip = parent.clone();
        for (i, j) in self.joints.iter().enumerate() {
            for f in &j.fixed_before {
                parent = fixed_joint(&mut joints, &mut links, &parent, f);
            }
            if j.side_branch {
                let leaf = format!("side{i}");
                let _ = write!(
                    joints,
                    "  <joint name={q}side_joint{i}{q} type={q}revolute{q}>\n    <parent link={q}{parent}{q}/>\n    <child link={q}{leaf}{q}/>\n    <axis xyz={q}0 0 1{q}/>\n    <limit lower={q}-1{q} upper={q}1{q} effort={q}1{q} velocity={q}1{q}/>\n  </joint>\n"
                );
                links.push(leaf);
            }
            let (child, child_name) = self.name(&format!("l{i}"));
            let (joint, _) = self.name(&format!("j{i}"));
            let ty = match j.kind {
                JointKind::Revolute => "revolute",
                JointKind::Continuous => "continuous",
                JointKind::Prismatic => "prismatic",
            };
            let origin = format!(
                "<origin xyz={q}{}{q} rpy={q}{}{q}/>",
                v3(&j.xyz),
                v3(&j.rpy)
            );
            let axis = format!("<axis xyz={q}{}{q}/>", v3(&j.axis));
            let (a, b) = if s.axis_first {
                (&axis, &origin)
            } else {
                (&origin, &axis)
            };
            let limit = if j.kind == JointKind::Continuous {
                String::new()
            } else {
                format!(
                    "\n    <limit lower={q}{}{q} upper={q}{}{q} effort={q}10{q} velocity={q}1{q}/>",
                    num(j.limits.0),
                    num(j.limits.1)
                )
            };
            let _ = write!(
                joints,
                "  <joint name={q}{joint}{q} type={q}{ty}{q}>\n    {a}\n    <parent link={q}{parent}{q}/>\n    <child link={q}{child}{q}/>\n    {b}{limit}\n  </joint>\n"
            );
            links.push(child.clone());
            parent = child;
            tip = child_name;
        }
        for f in &self.tip_fixed {
            parent = fixed_joint(&mut joints, &mut links, &parent, f);
            tip = parent.clone();
        }
        if self.world_root {
            let _ = write!(
                joints,
                "  <joint name={q}world_joint{q} type={q}fixed{q}>\n    <parent link={q}world{q}/>\n    <child link={q}base{q}/>\n  </joint>\n"
            );
            links.push("world".into());
        }
        let link_text: String = links
            .iter()
            .map(|l| format!("  <link name={q}{l}{q}/>\n"))
            .collect();
        let body = if s.links_last {
            format!("{joints}{link_text}")
        } else {
            format!("{link_text}{joints}")
        };
        let root = if self.world_root { "world" } else { "base" };
        (
            format!("<?xml version=\"1.0\"?>\n<robot name={q}random{q}>\n{body}</robot>\n"),
            root,
            tip,
        )
    }

    /// A joint or link name as XML attribute text and as read back: plain, or with the
    /// characters names can hold but text formats trip on (spaces, a colon, quotes, `<`, `&`,
    /// a newline as `&#10;`, non-ASCII).
    fn name(&self, plain: &str) -> (String, String) {
        if self.style.fancy_names {
            (
                format!("{plain} \u{ab}\u{fc}\u{bb}: #&amp;&lt;&quot;&apos;&#10;x"),
                format!("{plain} \u{ab}\u{fc}\u{bb}: #&<\"'\nx"),
            )
        } else {
            (plain.to_string(), plain.to_string())
        }
    }

    /// The same chain built directly, without the URDF.
    fn direct(&self, base: &str, tip: &str) -> Chain {
        let fold = |acc: Pose, fixed: &[([f64; 3], [f64; 3])]| {
            fixed
                .iter()
                .fold(acc, |t, (x, r)| t * pose_from_xyz_rpy(*x, *r))
        };
        let joints = self
            .joints
            .iter()
            .enumerate()
            .map(|(i, j)| Joint {
                name: self.name(&format!("j{i}")).1,
                kind: j.kind,
                limits: match j.kind {
                    JointKind::Continuous => None,
                    _ => Some(Limits {
                        lower: j.limits.0,
                        upper: j.limits.1,
                    }),
                },
                child_link: self.name(&format!("l{i}")).1,
                origin: fold(Pose::identity(), &j.fixed_before) * pose_from_xyz_rpy(j.xyz, j.rpy),
                axis_local: Vector3::from(j.axis),
            })
            .collect();
        let tool = self
            .tool
            .map(|(x, r)| pose_from_xyz_rpy(x, r))
            .unwrap_or_else(Pose::identity);
        Chain::new(
            "random",
            base,
            tip,
            joints,
            fold(Pose::identity(), &self.tip_fixed),
            tool,
        )
        .expect("a valid random chain")
    }
}

#[test]
fn random_chains_through_urdf_text() {
    let counters = Counters::default();
    run_fuzz(
        "random_chains_through_urdf_text",
        2000,
        random_chain(),
        &counters,
        |case| {
            let (text, root, tip) = case.urdf();
            guarded("random-chain", &text, || {
                let spec = ChainSpec {
                    base: None,
                    tip: Some(tip.clone()),
                    tool: case.tool.map(|(x, r)| pose_from_xyz_rpy(x, r)),
                };
                let chain = urdf::chain_from_str(&text, "random.urdf", &spec)
                    .map_err(|e| format!("a valid random chain does not load: {e}"))?;
                counters.bump("loaded");
                let direct = case.direct(root, &tip);
                if chain.base_link() != root || chain.tip_link() != tip {
                    return Err(format!(
                        "chain {} -> {}",
                        chain.base_link(),
                        chain.tip_link()
                    ));
                }
                let names: Vec<_> = chain
                    .joints()
                    .iter()
                    .map(|j| (&j.name, j.kind, j.limits))
                    .collect();
                let expected: Vec<_> = direct
                    .joints()
                    .iter()
                    .map(|j| (&j.name, j.kind, j.limits))
                    .collect();
                if names != expected {
                    return Err(format!("joints {names:?}, expected {expected:?}"));
                }
                for (i, (a, b)) in chain.screws().iter().zip(direct.screws()).enumerate() {
                    let d = (a.to_vector() - b.to_vector()).abs().max();
                    if d > 1e-12 {
                        return Err(format!(
                            "screw {i} differs from the direct chain's by {d:e}"
                        ));
                    }
                }
                let q = joint_values(&chain, &case.u);
                let d = (h(&fk::tool_pose(&chain, &q)) - h(&fk::tool_pose(&direct, &q)))
                    .abs()
                    .max();
                if d > 1e-12 {
                    return Err(format!("FK differs from the direct chain's by {d:e}"));
                }
                if spec.tool.is_none() {
                    match compare_with_strict(&text, &chain, &q)? {
                        Verdict::Agrees => counters.bump("strict_reader_agrees"),
                        Verdict::Refused(_, why) => {
                            return Err(format!("the strict reader refuses a valid chain: {why}"));
                        }
                    }
                }
                let depth = Depth {
                    ik: true,
                    certify: case.certify,
                };
                let r = check_kinematics(&chain, &q, &case.u, case.allowed, depth)?;
                if r.ik_branches {
                    counters.bump("ik_branches");
                }
                if r.certified {
                    counters.bump("certified");
                }
                // `chainacc init` on the URDF file: a starter config that parses and analyses (or
                // fails with a one-line error: a random chain may not reach the 5 cm segment).
                if case.init {
                    let dir = tempfile::tempdir().map_err(|e| e.to_string())?;
                    let file = dir.path().join("random.urdf");
                    std::fs::write(&file, &text).map_err(|e| e.to_string())?;
                    let plain = urdf::chain_from_str(
                        &text,
                        "random.urdf",
                        &ChainSpec {
                            tool: None,
                            ..spec.clone()
                        },
                    )
                    .map_err(|e| e.to_string())?;
                    if check_starter(&plain, Some(&file), None, case.style.fancy_names)? {
                        counters.bump("starter_analysed");
                    }
                }
                // IK finds the branch the target came from, when the point Jacobian is well
                // conditioned there and the chain is square (3 joints: isolated branches).
                if chain.dof() == 3 && chain.within_limits(&q) {
                    let jp = jacobian::point(&chain, &q);
                    let sv = nalgebra::DMatrix::from_fn(3, 3, |i, j| jp[(i, j)]).singular_values();
                    if sv.min() > 0.05 {
                        let x = fk::tool_point(&chain, &q);
                        let sols =
                            ik::solve_all(&chain, &Target::Position(x), &IkOptions::default())
                                .map_err(|e| format!("solve_all at a regular point: {e}"))?;
                        if !sols.iter().any(|s| ik::same_branch(&chain, &s.q, &q, 1e-6)) {
                            return Err(format!(
                                "no IK branch is q = {q:?}; found {:?}",
                                sols.iter().map(|s| &s.q).collect::<Vec<_>>()
                            ));
                        }
                        counters.bump("branch_found");
                    }
                }
                Ok(())
            })
        },
    );
}

/// Replays the saved random chains' texts: `CHAINACC_FUZZ_REPLAY=file[,file...]`
/// (`random-chain-*`), with every check of a URDF text on every seed robot. Ignored unless asked for
/// (`--ignored`); it then fails without the variable.
#[test]
#[ignore = "replays saved inputs: CHAINACC_FUZZ_REPLAY=file,... cargo test --release -- --ignored replay_saved_inputs"]
fn replay_saved_inputs() {
    replay(Kind::RandomChain, replay_urdf_text);
}
