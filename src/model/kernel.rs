//! The chain compiled for fast evaluation: each moving joint specialised at load time by what its
//! URDF frames look like.
//!
//! The product of exponentials ([`crate::kinematics::fk`]) is the model. Its value equals the
//! chain of URDF frames `T = prod_i (O_i motion_i(theta_i)) * tip * tool`, and in the joint's own
//! frame a joint's motion is sparse: most URDF axes are a unit axis of their joint frame, so a
//! revolute joint costs one sine and cosine and turns two columns of the frame, a prismatic one
//! adds a multiple of one column. Most URDF origins have no rotation, or a rotation about one
//! unit axis. A [`Kernel`] records, per motion, which case holds, detected exactly (entries that
//! are exactly 0 or 1), so that a specialised product skips only terms that are exact zeros.
//! [`crate::kinematics::fused`] evaluates it.

use crate::model::joint::{JointKind, Motion};
use crate::model::screw::Pose;
use nalgebra::Matrix3;

/// The most coordinates a [`Kernel`] handles: its results live in fixed-size arrays.
pub const MAX_COORDINATES: usize = 8;

/// A rotation of a URDF origin (or of the tip and tool), by its structure.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum OriginRotation {
    /// Exactly the identity.
    Identity,
    /// A rotation about the unit axis `axis` (0 = x, 1 = y, 2 = z) with the matrix entries
    /// `cos` and `sin` (the other entries exactly 0 and 1).
    About {
        /// 0, 1 or 2.
        axis: usize,
        /// The cosine of the angle.
        cos: f64,
        /// The sine of the angle.
        sin: f64,
    },
    /// Any other rotation: the columns of its matrix.
    General([[f64; 3]; 3]),
}

impl OriginRotation {
    /// The structure of the rotation matrix `r`.
    pub fn of(r: &Matrix3<f64>) -> Self {
        if *r == Matrix3::identity() {
            return Self::Identity;
        }
        for axis in 0..3 {
            let (i, j) = ((axis + 1) % 3, (axis + 2) % 3);
            let unit_row_and_column = (0..3).all(|m| {
                let e = if m == axis { 1.0 } else { 0.0 };
                r[(axis, m)] == e && r[(m, axis)] == e
            });
            if unit_row_and_column && r[(i, i)] == r[(j, j)] && r[(i, j)] == -r[(j, i)] {
                return Self::About {
                    axis,
                    cos: r[(i, i)],
                    sin: r[(j, i)],
                };
            }
        }
        let c = |k: usize| [r[(0, k)], r[(1, k)], r[(2, k)]];
        Self::General([c(0), c(1), c(2)])
    }
}

/// How a joint moves in its own frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum JointMotion {
    /// Rotation about `sign` times the unit axis `axis` (0 = x, 1 = y, 2 = z) of the joint frame.
    RevoluteUnit {
        /// 0, 1 or 2.
        axis: usize,
        /// +1 or -1.
        sign: f64,
    },
    /// Rotation about the unit axis `a` of the joint frame.
    RevoluteGeneral {
        /// The unit axis in the joint frame.
        a: [f64; 3],
    },
    /// Translation along `sign` times the unit axis `axis` of the joint frame.
    PrismaticUnit {
        /// 0, 1 or 2.
        axis: usize,
        /// +1 or -1.
        sign: f64,
    },
    /// Translation along the unit direction `a` of the joint frame.
    PrismaticGeneral {
        /// The unit direction in the joint frame.
        a: [f64; 3],
    },
}

/// One motion (moving URDF joint on the path), specialised.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointKernel {
    /// The rotation of the joint's folded origin (in the previous joint's frame).
    pub rotation: OriginRotation,
    /// The translation of the folded origin (m).
    pub translation: [f64; 3],
    /// How the joint moves.
    pub motion: JointMotion,
    /// The driving coordinate.
    pub coordinate: usize,
    /// `m` of `theta = m q + o`.
    pub multiplier: f64,
    /// `o` of `theta = m q + o`.
    pub offset: f64,
    /// `theta = q` exactly (no mimic): the kernels skip `m q + o`.
    pub own: bool,
}

/// A chain compiled for the fused kernels; built by [`crate::Chain`] when it is assembled.
#[derive(Debug, Clone, PartialEq)]
pub struct Kernel {
    /// The motions, base to tip.
    pub joints: Vec<JointKernel>,
    /// The rotation of `tip_offset * tool`.
    pub tip_rotation: OriginRotation,
    /// The translation of `tip_offset * tool` (m, in the last joint's frame).
    pub tip_translation: [f64; 3],
    /// The number of coordinates (at most [`MAX_COORDINATES`]).
    pub dof: usize,
    /// Whether some motion is not its own coordinate (columns are then sums).
    pub mimic: bool,
}

impl Kernel {
    /// The kernel of a chain of `dof` coordinates with the motions `motions` (base to tip) and
    /// the tip frame `tip` (`tip_offset * tool`, in the last joint's frame); `mimic` when some
    /// motion is not its own coordinate ([`crate::Chain::has_mimic`]). `None` when there are more
    /// than [`MAX_COORDINATES`] coordinates.
    pub fn new(motions: &[Motion], dof: usize, tip: &Pose, mimic: bool) -> Option<Self> {
        if dof > MAX_COORDINATES {
            return None;
        }
        let joints = motions
            .iter()
            .map(|m| {
                let j = &m.joint;
                let a = j.axis_local;
                let unit = (0..3).find(|&k| a[k].abs() == 1.0);
                let prismatic = j.kind == JointKind::Prismatic;
                let motion = match (unit, prismatic) {
                    (Some(axis), false) => JointMotion::RevoluteUnit {
                        axis,
                        sign: a[axis],
                    },
                    (Some(axis), true) => JointMotion::PrismaticUnit {
                        axis,
                        sign: a[axis],
                    },
                    (None, false) => JointMotion::RevoluteGeneral { a: [a.x, a.y, a.z] },
                    (None, true) => JointMotion::PrismaticGeneral { a: [a.x, a.y, a.z] },
                };
                let t = j.origin.translation.vector;
                let own = m.multiplier == 1.0 && m.offset == 0.0;
                JointKernel {
                    rotation: OriginRotation::of(j.origin.rotation.matrix()),
                    translation: [t.x, t.y, t.z],
                    motion,
                    coordinate: m.coordinate,
                    multiplier: m.multiplier,
                    offset: m.offset,
                    own,
                }
            })
            .collect();
        let t = tip.translation.vector;
        Some(Self {
            joints,
            tip_rotation: OriginRotation::of(tip.rotation.matrix()),
            tip_translation: [t.x, t.y, t.z],
            dof,
            mimic,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::screw::rotation_from_rpy;

    #[test]
    fn origin_rotations_are_classified_exactly() {
        assert_eq!(
            OriginRotation::of(rotation_from_rpy(0.0, 0.0, 0.0).matrix()),
            OriginRotation::Identity
        );
        for (rpy, axis) in [
            ([0.3, 0.0, 0.0], 0),
            ([0.0, 1.2, 0.0], 1),
            ([0.0, 0.0, -3.0], 2),
        ] {
            match OriginRotation::of(rotation_from_rpy(rpy[0], rpy[1], rpy[2]).matrix()) {
                OriginRotation::About { axis: a, .. } => assert_eq!(a, axis, "{rpy:?}"),
                other => panic!("{rpy:?}: {other:?}"),
            }
        }
        assert!(matches!(
            OriginRotation::of(rotation_from_rpy(0.1, 0.2, 0.0).matrix()),
            OriginRotation::General(_)
        ));
    }
}
