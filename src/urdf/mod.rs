//! Loading a [`Chain`] from a URDF file, with the validation urdf-rs leaves out.
//!
//! roxmltree parses the XML and the elements chainacc uses are checked and handed to urdf-rs as a
//! minimal URDF (visuals, collisions, materials, `<gazebo>`, `<transmission>` and other elements
//! are skipped unread); this module then checks the model and names the joint or link at fault
//! (with its line in the file): duplicate names, a joint whose parent or child link is missing, a
//! link with two parents, a zero or non-finite axis or origin, a word that is not a number in an
//! `xyz` or `rpy` (which urdf-rs would skip), a revolute or prismatic joint without `<limit>`
//! (which urdf-rs would lock at 0), `lower > upper`, and on the chosen
//! path a floating, planar, spherical or mimic joint. Mesh files and `package://` URIs are never
//! opened.
//!
//! - `parse`: the text checks (empty, not XML, not a URDF, xacro), then urdf-rs.
//! - `xml`: roxmltree, line numbers, undeclared namespace prefixes.
//! - `minimal`: the elements chainacc uses, checked and written as a minimal URDF for urdf-rs.
//! - `tree`: the link tree, roots, leaves and paths.
//! - `build`: the chain along a path: fixed joints folded, origins and link inertials kept.
//! - `tip`: guessing a tip link when none is given.
//! - `locate`: pointing messages at the line of an element.
//! - [`source`]: reading a description file, plain URDF or xacro (expanded natively by the
//!   workspace crate [`chainacc_xacro`]).

mod build;
mod locate;
mod minimal;
mod parse;
pub mod source;
mod tip;
mod tree;
mod xml;

use crate::error::Result;
use crate::model::Chain;
use crate::model::screw::Pose;
use locate::Located;
use std::path::Path;
use tree::Tree;

pub use parse::parse_robot;
pub use source::{Description, XacroSettings};
pub use tip::{Leaf, TipGuess, guess_tip, guess_tip_in_file};

/// Which part of the URDF tree becomes the chain, and the tool on its tip.
#[derive(Debug, Clone, Default)]
pub struct ChainSpec {
    /// The base link; `None` takes the tree's root link.
    pub base: Option<String>,
    /// The tip link; `None` takes the only leaf below the base (several leaves: an error that
    /// lists them).
    pub tip: Option<String>,
    /// The tool frame in the tip link's frame; `None` is the tip frame itself.
    pub tool: Option<Pose>,
}

/// Reads a URDF file and builds the chain that `spec` selects.
///
/// A xacro file (`*.xacro`, or xacro by its content) is expanded first, with its default args and
/// `$(find)` through `ROS_PACKAGE_PATH` and `AMENT_PREFIX_PATH`; [`Description::read`] takes args
/// and package folders.
///
/// # Errors
/// A one-line [`Error`] naming the file and, where it applies, the line, joint or link.
///
/// # Example
/// ```
/// let chain = chainacc::urdf::load_chain("robots/rrr.urdf", &Default::default()).unwrap();
/// assert_eq!(chain.type_string(), "R-R-R");
/// ```
pub fn load_chain(path: impl AsRef<Path>, spec: &ChainSpec) -> Result<Chain> {
    Description::read(path, &XacroSettings::default())?.chain(spec)
}

/// Builds the chain from URDF text; `origin` names the text in messages (a file name).
///
/// # Example
/// ```
/// use chainacc::urdf::{ChainSpec, chain_from_str};
/// let text = r#"<robot name="slider">
///   <link name="base"/><link name="carriage"/>
///   <joint name="x" type="prismatic">
///     <parent link="base"/><child link="carriage"/>
///     <axis xyz="2 0 0"/><limit lower="0" upper="0.5" effort="1" velocity="1"/>
///   </joint>
/// </robot>"#;
/// let chain = chain_from_str(text, "slider.urdf", &ChainSpec::default()).unwrap();
/// assert_eq!(chain.type_string(), "T");
/// // The axis is normalised: the screw axis is (0, 0, 0; 1, 0, 0).
/// assert_eq!(chain.screws()[0].v, nalgebra::Vector3::x());
/// ```
pub fn chain_from_str(text: &str, origin: &str, spec: &ChainSpec) -> Result<Chain> {
    let robot = parse_robot(text, origin)?;
    let doc = Located { text, origin };
    let tree = Tree::new(&robot, &doc)?;
    let base = match &spec.base {
        Some(b) => tree.link_index(b, &doc)?,
        None => tree.root(&doc)?,
    };
    let tip = match &spec.tip {
        Some(t) => tree.link_index(t, &doc)?,
        None => tree.only_leaf_below(base, &doc)?,
    };
    let path = tree.path(base, tip, &doc)?;
    build::build_chain(
        &tree,
        &path,
        base,
        tip,
        spec.tool.unwrap_or_else(Pose::identity),
        &doc,
    )
}
