//! The kinematic model: a serial chain of revolute and prismatic joints, built once, immutable.
//!
//! A [`Chain`] holds what the URDF says about the path from a base link to a tip link (names, joint
//! types, limits, the fixed transforms between joints with fixed joints folded in, and the URDF
//! joint origins that were folded, so that an error of any of them can be applied later) and what
//! the product of exponentials needs: the space-frame screw axes `S_i` and the home pose `M` of the
//! tool frame, both at `q = 0`. It also keeps the inertial of every link that moves with the chain
//! ([`crate::model::inertia`]). Computations are free functions over it
//! ([`crate::kinematics::fk`], [`crate::kinematics::jacobian`], [`crate::kinematics::ik`], ...), in
//! the style of Pinocchio's model/data split.
//!
//! Units: metres and radians. Frames: every vector is expressed in the base link's frame unless a
//! name says otherwise (`*_local` means the joint's own frame).

use crate::error::{Error, Result};
use crate::model::inertia::Link;
use crate::model::joint::{Joint, Motion};
use crate::model::kernel::Kernel;
use crate::model::screw::{Pose, Screw};

/// One URDF joint's `<origin>` as the file gives it: the pose of the joint's frame in its parent
/// link's frame (m, rad). A moving joint's [`Joint::origin`] is the product of the origins folded
/// into it: those of the fixed joints before it (back to the previous moving joint) and its own.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Origin {
    /// The URDF joint's name (`tip` for the tip offset of a chain built with [`Chain::new`]).
    pub joint: String,
    /// Whether the URDF joint is fixed (its origin is folded into the next moving joint, or into the
    /// tip offset).
    pub fixed: bool,
    /// The `<origin>`: translation (m) and rotation, in the parent link's frame.
    pub pose: Pose,
}

/// A serial chain between a base link and a tip link, with an optional tool frame on the tip.
///
/// Built by [`crate::urdf::load_chain`] (or [`Chain::new`]); never mutated afterwards. To change the
/// tool, build a new chain with [`Chain::with_tool`]; to change URDF joint origins (an error model),
/// [`Chain::with_origins`]. Fields are read through methods.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Chain {
    robot_name: String,
    base_link: String,
    tip_link: String,
    joints: Vec<Joint>,
    motions: Vec<Motion>,
    tip_offset: Pose,
    tool: Pose,
    screws: Vec<Screw>,
    home: Pose,
    origins: Vec<Vec<Origin>>,
    tip_origins: Vec<Origin>,
    #[serde(skip)]
    links: Vec<Link>,
    #[serde(skip)]
    kernel: Option<Kernel>,
}

impl Chain {
    /// Builds a chain from its joints and fixed transforms, computing the screw axes and `M`.
    ///
    /// Each joint's [`Joint::origin`] counts as one URDF origin (its own), and a `tip_offset` other
    /// than the identity as one fixed origin named `tip`; the chain has no link inertials. The
    /// URDF loader keeps the file's own origins and links instead.
    ///
    /// # Behavior
    /// Every joint axis is normalised; a zero or non-finite axis, a non-finite origin or limits with
    /// `lower > upper` are rejected with an error naming the joint, and so are origins whose lengths
    /// add up beyond the range of `f64` (M and the screw axes would not be finite).
    ///
    /// # Example
    /// A planar R-R arm with two 1 m links, both turning about z:
    /// ```
    /// use chainacc::{Chain, Joint, JointKind, Pose};
    /// use nalgebra::{Translation3, Vector3};
    /// let joint = |name: &str, x: f64| Joint {
    ///     name: name.into(), kind: JointKind::Continuous, limits: None, child_link: format!("{name}_link"),
    ///     origin: Translation3::new(x, 0.0, 0.0).into(), axis_local: Vector3::z(),
    /// };
    /// let tip = Translation3::new(1.0, 0.0, 0.0).into();
    /// let chain = Chain::new("rr", "base", "tip", vec![joint("j1", 0.0), joint("j2", 1.0)], tip, Pose::identity()).unwrap();
    /// approx::assert_relative_eq!(chain.home().translation.vector, Vector3::new(2.0, 0.0, 0.0));
    /// // Joint 2's axis passes through (1, 0, 0): v = -w x q = (0, -1, 0).
    /// approx::assert_relative_eq!(chain.screws()[1].v, Vector3::new(0.0, -1.0, 0.0));
    /// ```
    pub fn new(
        robot_name: impl Into<String>,
        base_link: impl Into<String>,
        tip_link: impl Into<String>,
        joints: Vec<Joint>,
        tip_offset: Pose,
        tool: Pose,
    ) -> Result<Self> {
        let origins = joints
            .iter()
            .map(|j| {
                vec![Origin {
                    joint: j.name.clone(),
                    fixed: false,
                    pose: j.origin,
                }]
            })
            .collect();
        let tip_origins = if tip_offset == Pose::identity() {
            Vec::new()
        } else {
            vec![Origin {
                joint: "tip".into(),
                fixed: true,
                pose: tip_offset,
            }]
        };
        let motions = joints
            .iter()
            .enumerate()
            .map(|(i, j)| Motion::own(j.clone(), i))
            .collect();
        Self::assemble(
            robot_name.into(),
            base_link.into(),
            tip_link.into(),
            joints,
            motions,
            tip_offset,
            tool,
            origins,
            tip_origins,
            Vec::new(),
        )
    }

    /// Builds a chain from URDF data: the coordinates (independent joints), the moving joints on
    /// the path ([`Motion`]s, each with the coordinate that drives it), the URDF origins folded
    /// into each motion (`origins[i]` for motion `i`, in path order, its own last), the fixed
    /// origins after the last moving joint, and the links that move with the chain.
    ///
    /// Each motion's [`Joint::origin`] and the tip offset are recomputed as the products of their
    /// origins, and a coordinate that is a motion of the path gets that motion's origin and axis.
    /// Validation as in [`Chain::new`].
    ///
    /// # Errors
    /// As [`Chain::new`], an error when `origins` does not have one entry per motion or a motion's
    /// coordinate does not exist.
    #[allow(clippy::too_many_arguments)]
    pub fn from_urdf_parts(
        robot_name: impl Into<String>,
        base_link: impl Into<String>,
        tip_link: impl Into<String>,
        mut joints: Vec<Joint>,
        mut motions: Vec<Motion>,
        origins: Vec<Vec<Origin>>,
        tip_origins: Vec<Origin>,
        tool: Pose,
        links: Vec<Link>,
    ) -> Result<Self> {
        if origins.len() != motions.len() {
            return Err(Error::Chain(format!(
                "{} moving joints but {} lists of origins",
                motions.len(),
                origins.len()
            )));
        }
        if let Some(m) = motions.iter().find(|m| m.coordinate >= joints.len()) {
            return Err(Error::Chain(format!(
                "joint '{}' is driven by coordinate {} of {}",
                m.joint.name,
                m.coordinate,
                joints.len()
            )));
        }
        for (m, o) in motions.iter_mut().zip(&origins) {
            m.joint.origin = product(o);
        }
        for j in &mut joints {
            if let Some(m) = motions.iter().find(|m| m.joint.name == j.name) {
                j.origin = m.joint.origin;
                j.axis_local = m.joint.axis_local;
            }
        }
        let tip_offset = product(&tip_origins);
        Self::assemble(
            robot_name.into(),
            base_link.into(),
            tip_link.into(),
            joints,
            motions,
            tip_offset,
            tool,
            origins,
            tip_origins,
            links,
        )
    }

    #[allow(clippy::too_many_arguments)]
    fn assemble(
        robot_name: String,
        base_link: String,
        tip_link: String,
        mut joints: Vec<Joint>,
        mut motions: Vec<Motion>,
        tip_offset: Pose,
        tool: Pose,
        origins: Vec<Vec<Origin>>,
        tip_origins: Vec<Origin>,
        links: Vec<Link>,
    ) -> Result<Self> {
        for j in joints
            .iter_mut()
            .chain(motions.iter_mut().map(|m| &mut m.joint))
        {
            let n = j.axis_local.norm();
            if !n.is_finite() || n < 1e-12 {
                return Err(Error::Chain(format!(
                    "joint '{}': axis ({}, {}, {}) is zero or not finite",
                    j.name, j.axis_local.x, j.axis_local.y, j.axis_local.z
                )));
            }
            j.axis_local /= n;
            if !pose_is_finite(&j.origin) {
                return Err(Error::Chain(format!(
                    "joint '{}': origin is not finite",
                    j.name
                )));
            }
            if let Some(l) = j.limits
                && (l.lower.is_nan() || l.upper.is_nan() || l.lower > l.upper)
            {
                return Err(Error::Chain(format!(
                    "joint '{}': lower limit {} is above upper limit {}",
                    j.name, l.lower, l.upper
                )));
            }
        }
        if !pose_is_finite(&tip_offset) || !pose_is_finite(&tool) {
            return Err(Error::Chain("tip or tool transform is not finite".into()));
        }
        // Finite origins can still add up to infinity (two of 1e308 m), and then M, the screw
        // axes and FK hold inf or NaN. Lengths are squared in norms, so each must stay below
        // about 1e154 m too.
        let reach: f64 = motions
            .iter()
            .map(|m| m.joint.origin.translation.vector.norm())
            .chain([&tip_offset, &tool].map(|p| p.translation.vector.norm()))
            .sum();
        if !reach.is_finite() {
            return Err(Error::Chain(
                "the joint origins, tip and tool are too long to compute with: their lengths add up to more than 1e308 m (or one is beyond 1e154 m)".into(),
            ));
        }
        let mut t = Pose::identity();
        let mut screws = Vec::with_capacity(motions.len());
        for j in motions.iter().map(|m| &m.joint) {
            t *= j.origin;
            let w = t.rotation * j.axis_local;
            screws.push(match j.kind {
                crate::model::JointKind::Prismatic => Screw::prismatic(w),
                _ => Screw::revolute(w, t.translation.vector),
            });
        }
        let home = t * tip_offset * tool;
        let mut chain = Self {
            robot_name,
            base_link,
            tip_link,
            joints,
            motions,
            tip_offset,
            tool,
            screws,
            home,
            origins,
            tip_origins,
            links,
            kernel: None,
        };
        chain.kernel = Kernel::new(
            &chain.motions,
            chain.dof(),
            &(chain.tip_offset * chain.tool),
            chain.has_mimic(),
        );
        Ok(chain)
    }

    /// The same chain with another tool frame (in the tip link's frame).
    ///
    /// # Example
    /// ```
    /// use chainacc::{screw::pose_from_xyz_rpy, urdf};
    /// use nalgebra::Vector3;
    /// let chain = urdf::load_chain("robots/rrr.urdf", &Default::default()).unwrap();
    /// approx::assert_relative_eq!(chain.home().translation.vector, Vector3::new(0.15, 1.6, 1.4), epsilon = 1e-12);
    /// let longer = chain.with_tool(pose_from_xyz_rpy([0.0, 0.0, 0.1], [0.0; 3])).unwrap();
    /// approx::assert_relative_eq!(longer.home().translation.vector, Vector3::new(0.15, 1.6, 1.5), epsilon = 1e-12);
    /// // The joints do not move: only the home pose M changes.
    /// assert_eq!(longer.screws(), chain.screws());
    /// ```
    pub fn with_tool(&self, tool: Pose) -> Result<Self> {
        let mut c = self.clone();
        c.tool = tool;
        Self::assemble(
            c.robot_name,
            c.base_link,
            c.tip_link,
            c.joints,
            c.motions,
            c.tip_offset,
            c.tool,
            c.origins,
            c.tip_origins,
            c.links,
        )
    }

    /// The same chain with other URDF joint origins (same lengths as [`Chain::origins`] and
    /// [`Chain::tip_origins`]): the joints' folded origins, the screw axes and `M` are recomputed.
    /// This is how a geometric error of a joint origin is applied exactly.
    ///
    /// # Errors
    /// When the shapes differ from this chain's, or as [`Chain::new`].
    ///
    /// # Example
    /// ```
    /// use chainacc::urdf;
    /// let chain = urdf::load_chain("robots/rrr.urdf", &Default::default()).unwrap();
    /// let mut origins = chain.origins().to_vec();
    /// // Lengthen the first URDF origin folded into joint 2 by 1 mm along its z.
    /// origins[1][0].pose.translation.vector.z += 0.001;
    /// let longer = chain.with_origins(origins, chain.tip_origins().to_vec()).unwrap();
    /// approx::assert_relative_eq!(longer.home().translation.vector.z, chain.home().translation.vector.z + 0.001, epsilon = 1e-12);
    /// ```
    pub fn with_origins(
        &self,
        origins: Vec<Vec<Origin>>,
        tip_origins: Vec<Origin>,
    ) -> Result<Self> {
        let same = origins.len() == self.origins.len()
            && origins
                .iter()
                .zip(&self.origins)
                .all(|(a, b)| a.len() == b.len())
            && tip_origins.len() == self.tip_origins.len();
        if !same {
            return Err(Error::InvalidInput(
                "with_origins: the origins do not have the chain's shape".into(),
            ));
        }
        Self::from_urdf_parts(
            self.robot_name.clone(),
            self.base_link.clone(),
            self.tip_link.clone(),
            self.joints.clone(),
            self.motions.clone(),
            origins,
            tip_origins,
            self.tool,
            self.links.clone(),
        )
    }

    /// The robot's name from the URDF.
    pub fn robot_name(&self) -> &str {
        &self.robot_name
    }

    /// The base link: every pose and vector is expressed in its frame.
    pub fn base_link(&self) -> &str {
        &self.base_link
    }

    /// The tip link.
    pub fn tip_link(&self) -> &str {
        &self.tip_link
    }

    /// The chain's coordinates, base to tip: its independent moving joints (a mimic joint is not
    /// one; the joint it follows is, even off the path). Joint values `q` have one entry per
    /// coordinate.
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// The moving URDF joints on the path, base to tip, each with its driving coordinate: one per
    /// screw axis. Without mimic joints, motion `i` is coordinate `i`.
    pub fn motions(&self) -> &[Motion] {
        &self.motions
    }

    /// Whether coordinate `c` is an angle whose value matters only modulo 2 pi: a rotational joint
    /// that drives only rotational joints, each by an integer multiple of it (a mimic joint that
    /// follows it by a factor 0.5, or a prismatic one, would not come back after a full turn).
    pub fn is_periodic(&self, c: usize) -> bool {
        self.joints[c].kind.is_rotational()
            && self
                .motions
                .iter()
                .filter(|m| m.coordinate == c)
                .all(|m| m.joint.kind.is_rotational() && m.multiplier.fract() == 0.0)
    }

    /// Whether some motion is not simply its own coordinate (a mimic joint).
    pub fn has_mimic(&self) -> bool {
        self.motions.len() != self.joints.len()
            || self
                .motions
                .iter()
                .enumerate()
                .any(|(i, m)| m.coordinate != i || m.is_mimic(&self.joints[i].name))
    }

    /// Transform from the last moving joint's frame (or the base) to the tip link's frame.
    pub fn tip_offset(&self) -> &Pose {
        &self.tip_offset
    }

    /// Transform from the tip link's frame to the tool frame (identity when no tool is given).
    pub fn tool(&self) -> &Pose {
        &self.tool
    }

    /// Space-frame screw axes `S_i = (w_i, v_i)` at `q = 0`, angular first: one per motion.
    pub fn screws(&self) -> &[Screw] {
        &self.screws
    }

    /// Home pose `M` of the tool frame in the base frame at `q = 0`.
    pub fn home(&self) -> &Pose {
        &self.home
    }

    /// For each motion, the URDF origins folded into its [`Joint::origin`], in path order:
    /// the fixed joints since the previous moving joint (or the base), then its own.
    pub fn origins(&self) -> &[Vec<Origin>] {
        &self.origins
    }

    /// The fixed URDF origins after the last moving joint, folded into [`Chain::tip_offset`].
    pub fn tip_origins(&self) -> &[Origin] {
        &self.tip_origins
    }

    /// The links that move with the chain, with their inertials ([`crate::model::inertia`]).
    /// Empty for a chain built with [`Chain::new`].
    pub fn links(&self) -> &[Link] {
        &self.links
    }

    /// The chain compiled for the fused kernels ([`crate::kinematics::fused`], [`crate::batch`]):
    /// its joints specialised by their URDF frames. `None` for a chain of more than
    /// [`crate::model::kernel::MAX_COORDINATES`] coordinates.
    pub fn kernel(&self) -> Option<&Kernel> {
        self.kernel.as_ref()
    }

    /// The number of moving joints `n`.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// The joint types in the paper's notation, e.g. `"R-R-R"`.
    ///
    /// # Example
    /// ```
    /// use chainacc::urdf;
    /// let rrr = urdf::load_chain("robots/rrr.urdf", &Default::default()).unwrap();
    /// assert_eq!(rrr.type_string(), "R-R-R");
    /// let puma = urdf::load_chain("robots/puma560.urdf", &Default::default()).unwrap();
    /// assert_eq!(puma.type_string(), "R-R-R-R-R-R");
    /// ```
    pub fn type_string(&self) -> String {
        self.joints
            .iter()
            .map(|j| j.kind.letter().to_string())
            .collect::<Vec<_>>()
            .join("-")
    }

    /// `true` when the chain has both rotational and prismatic joints (so joint errors of the two
    /// kinds are in different units).
    pub fn mixes_units(&self) -> bool {
        let r = self.joints.iter().any(|j| j.kind.is_rotational());
        let t = self.joints.iter().any(|j| !j.kind.is_rotational());
        r && t
    }

    /// Checks that `q` has one finite value per joint.
    pub fn check_joints(&self, q: &[f64]) -> Result<()> {
        if q.len() != self.dof() {
            return Err(Error::InvalidInput(format!(
                "expected {} joint values for chain {} -> {}, got {}",
                self.dof(),
                self.base_link,
                self.tip_link,
                q.len()
            )));
        }
        if let Some((i, v)) = q.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(Error::InvalidInput(format!(
                "joint '{}': value {v} is not finite",
                self.joints[i].name
            )));
        }
        Ok(())
    }

    /// `true` when every joint value is inside its limits (joints without limits always are), mimic
    /// joints' values included.
    pub fn within_limits(&self, q: &[f64]) -> bool {
        self.joints
            .iter()
            .zip(q)
            .all(|(j, &v)| j.limits.is_none_or(|l| l.contains(v)))
            && self
                .motions
                .iter()
                .all(|m| m.joint.limits.is_none_or(|l| l.contains(m.value(q))))
    }
}

/// The product of the origins' poses, in order (the identity for none).
fn product(origins: &[Origin]) -> Pose {
    origins.iter().fold(Pose::identity(), |t, o| t * o.pose)
}

fn pose_is_finite(p: &Pose) -> bool {
    p.translation.vector.iter().all(|v| v.is_finite())
        && p.rotation.matrix().iter().all(|v| v.is_finite())
}
