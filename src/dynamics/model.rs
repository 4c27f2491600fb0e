//! The dynamic model of a chain: its moving bodies with their merged inertials, and gravity.
//!
//! Body `i` is everything that moves with motion `i` (the `i`-th moving URDF joint on the path,
//! [`crate::model::Motion`]): the joint's child link and every link rigidly attached to it, through
//! fixed joints or through joints off the chain locked at 0 ([`Chain::links`]). Its frame is the
//! joint's frame (the child link's frame), at `q`
//!
//! ```text
//!     T_i(q) = exp([S_1] th_1) ... exp([S_i] th_i) M_i
//! ```
//!
//! with `M_i` the joint frame at home (the product of the origins folded into motions `1..=i`) and
//! `th_j = m q_c + o` the joint values. The links' inertials are merged into the body frame by the
//! parallel-axis theorem, as one [`SpatialInertia`] (the seed's pseudo-inertia `I_ps` of body `i`,
//! eq. 28-32). Links on the base's body do not move and do not count.

use super::local::LocalChain;
use super::spatial::SpatialInertia;
use crate::error::{Error, Result};
use crate::model::screw::{Pose, Screw};
use crate::model::{Body, Chain, Inertial};
use nalgebra::Vector3;

/// Standard gravity in the base frame, `(0, 0, -9.81)` m/s^2: the base's z axis points up.
pub const DEFAULT_GRAVITY: Vector3<f64> = Vector3::new(0.0, 0.0, -9.81);

/// What drives one motion: `th = m q_c + o` (see [`crate::model::Motion`]).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Drive {
    /// The coordinate `c` (index into [`Chain::joints`]).
    pub coordinate: usize,
    /// The multiplier `m`.
    pub multiplier: f64,
    /// The offset `o` (rad or m).
    pub offset: f64,
}

/// One moving body: its joint, its links and its merged inertia in the body frame.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MovingBody {
    /// The URDF joint that moves it (motion `i`).
    pub joint: String,
    /// The links that move with it, the joint's child link first.
    pub links: Vec<String>,
    /// The merged inertia about the body frame's origin, body axes.
    pub inertia: SpatialInertia,
}

/// The dynamic model: the chain's screw axes and body frames, the moving bodies, gravity.
///
/// Built once from a [`Chain`] with [`Model::new`]; the kernels ([`super::rnea`], [`super::crba`],
/// [`super::regressor`]) take it with a [`super::Workspace`] and never change it.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Model {
    screws: Vec<Screw>,
    homes: Vec<Pose>,
    drives: Vec<Drive>,
    bodies: Vec<MovingBody>,
    gravity: Vector3<f64>,
    dof: usize,
    coordinate_names: Vec<String>,
    /// The motions and inertias compiled for the inverse dynamics ([`super::local`]), kept in
    /// step with the screws, homes and bodies by every constructor.
    #[serde(skip)]
    local: LocalChain,
}

impl Model {
    /// The dynamic model of `chain`, gravity [`DEFAULT_GRAVITY`].
    ///
    /// # Errors
    /// [`Error::Dynamics`] when a body has no mass and no inertia at all (none of its links has
    /// an `<inertial>`), naming the joint and its links: its dynamics would be undefined. A link
    /// without an inertial on a body that has mass (a `tool0` frame) is fine.
    ///
    /// # Example
    /// ```
    /// use chainacc::{dynamics, urdf};
    /// let chain = urdf::load_chain("robots/puma560.urdf", &Default::default()).unwrap();
    /// let model = dynamics::Model::new(&chain).unwrap();
    /// assert_eq!(model.bodies()[1].links, ["link2"]);
    /// approx::assert_relative_eq!(model.bodies()[1].inertia.mass, 17.4);
    /// ```
    pub fn new(chain: &Chain) -> Result<Self> {
        let inertials: Vec<Option<Inertial>> = chain.links().iter().map(|l| l.inertial).collect();
        let model = Self::with_link_inertials(chain, &inertials)?;
        if let Some(b) = model.bodies.iter().find(|b| b.inertia.is_zero()) {
            return Err(Error::Dynamics(format!(
                "robot '{}': the body moved by joint '{}' (links {}) has no mass and no inertia: \
                 none of its links has an <inertial>, which dynamics needs",
                chain.robot_name(),
                b.joint,
                b.links
                    .iter()
                    .map(|l| format!("'{l}'"))
                    .collect::<Vec<_>>()
                    .join(", ")
            )));
        }
        Ok(model)
    }

    /// The model of `chain` with other link inertials: `inertials[k]` for the link
    /// `chain.links()[k]` (`None`: no mass). Massless bodies are not refused here; this is how an
    /// inertial error is applied exactly.
    ///
    /// # Errors
    /// When `inertials` does not have one entry per link, or one is not finite or has a negative
    /// mass (naming the link).
    pub fn with_link_inertials(chain: &Chain, inertials: &[Option<Inertial>]) -> Result<Self> {
        let links = chain.links();
        if inertials.len() != links.len() {
            return Err(Error::InvalidInput(format!(
                "{} link inertials for the {} links of the chain",
                inertials.len(),
                links.len()
            )));
        }
        let mut bodies: Vec<MovingBody> = chain
            .motions()
            .iter()
            .map(|m| MovingBody {
                joint: m.joint.name.clone(),
                links: Vec::new(),
                inertia: SpatialInertia::zero(),
            })
            .collect();
        for (link, inertial) in links.iter().zip(inertials) {
            let Body::Joint(b) = link.body;
            let body = &mut bodies[b];
            body.links.push(link.name.clone());
            if let Some(i) = inertial {
                let finite = i.mass.is_finite()
                    && i.com.iter().all(|v| v.is_finite())
                    && i.inertia.iter().all(|v| v.is_finite());
                if !finite {
                    return Err(Error::Dynamics(format!(
                        "link '{}': its inertial is not finite",
                        link.name
                    )));
                }
                if i.mass < 0.0 {
                    return Err(Error::Dynamics(format!(
                        "link '{}': its mass {} kg is negative",
                        link.name, i.mass
                    )));
                }
                body.inertia += SpatialInertia::from_inertial(i).transformed(&link.pose);
            }
        }
        let mut homes = Vec::with_capacity(chain.motions().len());
        let mut t = Pose::identity();
        for m in chain.motions() {
            t *= m.joint.origin;
            homes.push(t);
        }
        let drives: Vec<Drive> = chain
            .motions()
            .iter()
            .map(|m| Drive {
                coordinate: m.coordinate,
                multiplier: m.multiplier,
                offset: m.offset,
            })
            .collect();
        let inertias = bodies.iter().map(|b| b.inertia).collect();
        let local = match chain.kernel() {
            Some(kernel) => LocalChain::from_kernel(kernel, inertias),
            None => LocalChain::from_screws(chain.screws(), &homes, drive_parts(&drives), inertias),
        };
        Ok(Self {
            screws: chain.screws().to_vec(),
            homes,
            drives,
            bodies,
            gravity: DEFAULT_GRAVITY,
            dof: chain.dof(),
            coordinate_names: chain.joints().iter().map(|j| j.name.clone()).collect(),
            local,
        })
    }

    /// The same model with the body inertias `inertias` (one per body, body frames): how the
    /// regressor's parameters are applied.
    ///
    /// # Errors
    /// When `inertias` does not have one entry per body.
    pub fn with_body_inertias(&self, inertias: &[SpatialInertia]) -> Result<Self> {
        if inertias.len() != self.bodies.len() {
            return Err(Error::InvalidInput(format!(
                "{} body inertias for the {} bodies of the chain",
                inertias.len(),
                self.bodies.len()
            )));
        }
        let mut m = self.clone();
        for (b, i) in m.bodies.iter_mut().zip(inertias) {
            b.inertia = *i;
        }
        m.local = self.local.with_inertias(inertias.to_vec());
        Ok(m)
    }

    /// The same model with other screw axes `S'_i` and body frames at home `M'_i` (the bodies'
    /// inertias stay in their body frames): how the geometric and joint errors of
    /// [`crate::errors`] are applied exactly ([`super::geometric_errors`]). Lengths are the
    /// caller's to keep (one per motion).
    pub(crate) fn with_geometry(&self, screws: Vec<Screw>, homes: Vec<Pose>) -> Self {
        debug_assert!(screws.len() == self.screws.len() && homes.len() == self.homes.len());
        let inertias = self.bodies.iter().map(|b| b.inertia).collect();
        let local = LocalChain::from_screws(&screws, &homes, drive_parts(&self.drives), inertias);
        Self {
            screws,
            homes,
            local,
            ..self.clone()
        }
    }

    /// The same model with the gravity vector `g` (m/s^2, base frame).
    ///
    /// # Errors
    /// When `g` is not finite.
    pub fn with_gravity(mut self, g: Vector3<f64>) -> Result<Self> {
        if !g.iter().all(|v| v.is_finite()) {
            return Err(Error::InvalidInput(format!(
                "gravity ({}, {}, {}) is not finite",
                g.x, g.y, g.z
            )));
        }
        self.gravity = g;
        Ok(self)
    }

    /// The motions and inertias compiled for the inverse dynamics.
    pub(crate) fn local(&self) -> &LocalChain {
        &self.local
    }

    /// The gravity vector (m/s^2, base frame).
    pub fn gravity(&self) -> Vector3<f64> {
        self.gravity
    }

    /// The moving bodies, one per motion, base to tip.
    pub fn bodies(&self) -> &[MovingBody] {
        &self.bodies
    }

    /// The number of coordinates `n` (entries of `q`, `q'`, `q''`, `tau`).
    pub fn dof(&self) -> usize {
        self.dof
    }

    /// The coordinates' names ([`Chain::joints`]).
    pub fn coordinate_names(&self) -> &[String] {
        &self.coordinate_names
    }

    /// The number of motions (bodies).
    pub fn motions(&self) -> usize {
        self.drives.len()
    }

    /// The space-frame screw axis of every motion at `q = 0`, angular first.
    pub fn screws(&self) -> &[Screw] {
        &self.screws
    }

    /// The body frames at `q = 0` in the base frame, `M_i`.
    pub fn homes(&self) -> &[Pose] {
        &self.homes
    }

    /// What drives every motion.
    pub fn drives(&self) -> &[Drive] {
        &self.drives
    }

    /// The ten inertial parameters of every body, body by body ([`SpatialInertia::to_parameters`]):
    /// the vector `pi` of `tau = Y pi`.
    pub fn parameters(&self) -> Vec<f64> {
        self.bodies
            .iter()
            .flat_map(|b| b.inertia.to_parameters())
            .collect()
    }

    /// Checks that `q`, `qd`, `qdd` (any of them given) have one finite value per coordinate;
    /// `what` names each in the message (`--vel`, ...).
    pub fn check(&self, values: &[(&str, &[f64])]) -> Result<()> {
        for (what, v) in values {
            if v.len() != self.dof {
                return Err(Error::InvalidInput(format!(
                    "{what}: expected {} values (one per joint), got {}",
                    self.dof,
                    v.len()
                )));
            }
            if let Some((i, x)) = v.iter().enumerate().find(|(_, x)| !x.is_finite()) {
                return Err(Error::InvalidInput(format!(
                    "{what}: the value {x} of joint '{}' is not finite",
                    self.coordinate_names[i]
                )));
            }
        }
        Ok(())
    }
}

/// `(coordinate, multiplier, offset)` of every drive, for [`LocalChain::from_screws`].
fn drive_parts(drives: &[Drive]) -> impl Iterator<Item = (usize, f64, f64)> + '_ {
    drives
        .iter()
        .map(|d| (d.coordinate, d.multiplier, d.offset))
}
