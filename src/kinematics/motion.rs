//! Motion along a timed path: the joints' rates and accelerations, and the nominal motion of the
//! tool (the seed's direct kinematics of velocities and accelerations, Negrean & Crisan eq. 35,
//! with the Jacobian and its time derivative of eq. 26-32).
//!
//! # Joint motion
//! A path is geometry ([`PathGeometry`]) plus a timing ([`crate::kinematics::timing::Timing`]): `s(t)`, `s'`, `s''`. The
//! joints follow `q(s(t))`, so `q' = q_s s'` and `q'' = q_s s'' + q_ss s'^2`, where `q_s = dq/ds`
//! and `q_ss = d2q/ds2` depend on the path only ([`PathDerivatives`]):
//! - a **joint path** is straight in joint space on each leg: `q_s` is the leg's unit direction
//!   and `q_ss = 0`, exactly;
//! - a **tool-point path** moves the tool point along the leg's unit direction `d`:
//!   `J_p q_s = d` and, differentiating, `J_p q_ss + (dJ_p/ds) q_s = 0`, with `J_p` the 3 x n
//!   tool-point Jacobian and `dJ_p/ds` its derivative along `q_s`
//!   ([`jacobian::point_dot`]). `q_s = J_p^+ d`, the minimum-norm rate (`J_p^+` the
//!   pseudo-inverse; the inverse for three joints).
//!
//! For a **redundant** chain (more than three joints for the three coordinates of the tool point)
//! the configuration along the path is then the integral curve of `dq/ds = J_p^+ d`, the
//! minimum-norm (resolved-rate) path from the first sample ([`minimum_norm_path`]), so that `q'`
//! really is the derivative of `q`; its second derivative is
//! `q_ss = -J_p^+ (dJ_p/ds) q_s + (I - J_p^+ J_p) (dJ_p/ds)^T (J_p^+)^T q_s`: the minimum-norm
//! part plus the null-space part that keeps `q_s` minimum-norm along the path (from the derivative
//! of `J^+ = J^T (J J^T)^-1`). With three joints or fewer the configuration is the IK solution of
//! every sample, and the null-space part vanishes.
//!
//! # Tool motion
//! [`tool_motion`]: with the tool Jacobian `J_t` (rows `[v; w]`) and its time derivative
//! ([`jacobian::tool_dot`]), the velocity `[v; w] = J_t q'` and the classical acceleration
//! `[d2p/dt2; dw/dt] = J_t q'' + (dJ_t/dt) q'`, base axes.
//!
//! The timing of a path from limits on these rates is [`crate::kinematics::schedule`].

use crate::error::{Error, Result};
use crate::kinematics::conditioning::zero_singular_value;
use crate::kinematics::ik::{self, IkOptions, IkSolution, Target};
use crate::kinematics::jacobian;
use crate::kinematics::trajectory::{PathGeometry, PathPoint};
use crate::model::Chain;
use nalgebra::{DMatrix, DVector, Matrix3xX, Vector3};

/// The path length of one integration step of [`minimum_norm_path`] (m): its fourth-order
/// Runge-Kutta error is then far below the 1e-12 m of inverse kinematics on arms of any usual
/// size.
pub const FLOW_STEP: f64 = 1e-3;

/// Whether tool-point paths of `chain` are followed on the minimum-norm path
/// ([`minimum_norm_path`]) when they are timed: chains of more than three joints.
pub fn uses_minimum_norm(chain: &Chain) -> bool {
    chain.dof() > 3
}

/// The minimum-norm inverse (pseudo-inverse, n x 3) of the tool-point Jacobian, from its SVD;
/// singular values at or below [`zero_singular_value`] of the largest
/// ([`crate::kinematics::conditioning::IMMOBILE_TOLERANCE`] times it, and at least the absolute
/// [`crate::kinematics::conditioning::SINGULAR_VALUE_FLOOR`]) count as zero, as for
/// [`crate::kinematics::conditioning::rank`].
pub fn pseudo_inverse(jp: &Matrix3xX<f64>) -> DMatrix<f64> {
    let m = DMatrix::from_column_slice(3, jp.ncols(), jp.as_slice());
    let svd = m.svd(true, true);
    let largest = svd.singular_values.iter().fold(0.0f64, |a, &b| a.max(b));
    svd.pseudo_inverse(zero_singular_value(largest))
        .unwrap_or_else(|_| DMatrix::zeros(jp.ncols(), 3))
}

/// The derivatives of the joints with respect to the path parameter at one point of a path:
/// `q_s = dq/ds` and `q_ss = d2q/ds2` (rad or m per path unit, and per path unit squared).
#[derive(Debug, Clone, PartialEq)]
pub struct PathDerivatives {
    /// `dq/ds`.
    pub q_s: Vec<f64>,
    /// `d2q/ds2`.
    pub q_ss: Vec<f64>,
}

impl PathDerivatives {
    /// On a leg of a joint path with unit direction `direction`: `q_s = direction`, `q_ss = 0`.
    pub fn joint(direction: &[f64]) -> Self {
        Self {
            q_s: direction.to_vec(),
            q_ss: vec![0.0; direction.len()],
        }
    }

    /// At configuration `q` of a tool-point path whose tool point moves along the unit vector
    /// `d` (base frame): `q_s = J_p^+ d` and `q_ss` as in the [module docs](self).
    ///
    /// # Example
    /// ```
    /// use chainacc::kinematics::{jacobian, motion::PathDerivatives};
    /// let chain = chainacc::load_chain("robots/rrr.urdf", &Default::default()).unwrap();
    /// let q = [0.26, 0.64, -1.37];
    /// let d = nalgebra::Vector3::new(1.0, 0.0, 0.0);
    /// let der = PathDerivatives::cartesian(&chain, &q, &d);
    /// let jp = jacobian::point(&chain, &q);
    /// approx::assert_relative_eq!(jp * nalgebra::DVector::from_vec(der.q_s.clone()), d, epsilon = 1e-14);
    /// ```
    pub fn cartesian(chain: &Chain, q: &[f64], d: &Vector3<f64>) -> Self {
        let jp = jacobian::point(chain, q);
        let pinv = pseudo_inverse(&jp);
        let q_s = &pinv * d;
        let jpd = dmatrix(&jacobian::point_dot(chain, q, q_s.as_slice()));
        let jp = dmatrix(&jp);
        let n = chain.dof();
        let null = DMatrix::identity(n, n) - &pinv * &jp;
        let q_ss = -(&pinv * (&jpd * &q_s)) + null * (jpd.transpose() * (pinv.transpose() * &q_s));
        Self {
            q_s: q_s.as_slice().to_vec(),
            q_ss: q_ss.as_slice().to_vec(),
        }
    }

    /// The joint rates and accelerations for the path rates `sd = ds/dt` and `sdd = d2s/dt2`:
    /// `(q_s sd, q_s sdd + q_ss sd^2)`.
    pub fn rates(&self, sd: f64, sdd: f64) -> (Vec<f64>, Vec<f64>) {
        let qd = self.q_s.iter().map(|v| v * sd).collect();
        let qdd = self
            .q_s
            .iter()
            .zip(&self.q_ss)
            .map(|(a, b)| a * sdd + b * sd * sd)
            .collect();
        (qd, qdd)
    }

    /// The tool point's derivatives along the path at `q`: `p_s = J_p q_s` and
    /// `p_ss = J_p q_ss + (dJ_p/ds) q_s` (base frame).
    pub fn tool_point(&self, chain: &Chain, q: &[f64]) -> (Vector3<f64>, Vector3<f64>) {
        let jp = jacobian::point(chain, q);
        let jpd = jacobian::point_dot(chain, q, &self.q_s);
        let q_s = DVector::from_column_slice(&self.q_s);
        let q_ss = DVector::from_column_slice(&self.q_ss);
        let p_s = &jp * &q_s;
        let p_ss = &jp * q_ss + jpd * q_s;
        (
            Vector3::new(p_s[0], p_s[1], p_s[2]),
            Vector3::new(p_ss[0], p_ss[1], p_ss[2]),
        )
    }
}

fn dmatrix(m: &Matrix3xX<f64>) -> DMatrix<f64> {
    DMatrix::from_column_slice(3, m.ncols(), m.as_slice())
}

/// The nominal motion of the tool at one instant, base axes (the seed's `M_XVQE` row, eq. 35).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ToolMotion {
    /// Velocity of the tool point `dp/dt` (m/s).
    pub velocity: [f64; 3],
    /// Angular velocity of the tool frame (rad/s).
    pub angular_velocity: [f64; 3],
    /// Classical linear acceleration of the tool point `d2p/dt2` (m/s^2).
    pub acceleration: [f64; 3],
    /// Angular acceleration of the tool frame (rad/s^2).
    pub angular_acceleration: [f64; 3],
}

impl ToolMotion {
    /// The tool point's speed `|dp/dt|` (m/s).
    pub fn speed(&self) -> f64 {
        norm(&self.velocity)
    }

    /// The magnitude of the tool point's acceleration (m/s^2).
    pub fn acceleration_norm(&self) -> f64 {
        norm(&self.acceleration)
    }

    /// The magnitude of the angular velocity (rad/s).
    pub fn angular_speed(&self) -> f64 {
        norm(&self.angular_velocity)
    }

    /// The magnitude of the angular acceleration (rad/s^2).
    pub fn angular_acceleration_norm(&self) -> f64 {
        norm(&self.angular_acceleration)
    }

    /// Whether every component and every magnitude is finite.
    pub fn is_finite(&self) -> bool {
        [
            self.speed(),
            self.angular_speed(),
            self.acceleration_norm(),
            self.angular_acceleration_norm(),
        ]
        .iter()
        .all(|v| v.is_finite())
    }
}

fn norm(v: &[f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

/// The tool's velocity and classical acceleration at `q` with joint rates `qd` and accelerations
/// `qdd`: `[v; w] = J_t qd` and `[d2p/dt2; dw/dt] = J_t qdd + (dJ_t/dt) qd` (eq. 35, with the
/// Jacobian derivative of eq. 28-32, [`jacobian::tool_dot`]).
///
/// # Example
/// ```
/// use chainacc::kinematics::motion::tool_motion;
/// let chain = chainacc::load_chain("robots/rrr.urdf", &Default::default()).unwrap();
/// // Joint 1 alone at 1 rad/s: the tool point turns about the base z axis.
/// let m = tool_motion(&chain, &[0.0, 0.0, 0.0], &[1.0, 0.0, 0.0], &[0.0; 3]);
/// assert_eq!(m.angular_velocity, [0.0, 0.0, 1.0]);
/// let p = chainacc::fk::tool_point(&chain, &[0.0; 3]);
/// // Centripetal: -(x, y, 0) w^2.
/// approx::assert_relative_eq!(m.acceleration[0], -p.x, epsilon = 1e-15);
/// approx::assert_relative_eq!(m.acceleration[1], -p.y, epsilon = 1e-15);
/// ```
pub fn tool_motion(chain: &Chain, q: &[f64], qd: &[f64], qdd: &[f64]) -> ToolMotion {
    let jt = jacobian::tool(chain, q);
    let jtd = jacobian::tool_dot(chain, q, qd);
    let qd = DVector::from_column_slice(qd);
    let v = &jt * &qd;
    let a = &jt * DVector::from_column_slice(qdd) + &jtd * &qd;
    ToolMotion {
        velocity: [v[0], v[1], v[2]],
        angular_velocity: [v[3], v[4], v[5]],
        acceleration: [a[0], a[1], a[2]],
        angular_acceleration: [a[3], a[4], a[5]],
    }
}

/// The minimum-norm (resolved-rate) path of a tool-point path: from `start` (a configuration at
/// path length `stations[0]`), the integral curve of `dq/ds = J_p^+ d` (`d` the unit direction of
/// the leg it is on), by fourth-order Runge-Kutta steps of at most [`FLOW_STEP`] that never cross
/// a waypoint; at each station the configuration is then brought back onto the path by
/// minimum-norm Newton steps `dq = J_p^+ (p_target - p)` until the residual stops decreasing.
///
/// Stations must be increasing. The result has one solution per station (`iterations` = the Newton
/// steps at that station).
///
/// # Errors
/// [`Error::InvalidInput`] for a joint path or stations that decrease; when a station ends more
/// than `options.tolerance` from the path (near a singular configuration) or a value is not
/// finite, naming the station and its distance.
pub fn minimum_norm_path(
    chain: &Chain,
    geometry: &PathGeometry,
    stations: &[f64],
    start: &[f64],
    options: &IkOptions,
) -> Result<Vec<IkSolution>> {
    let from = stations.first().copied().unwrap_or(0.0);
    minimum_norm_path_from(chain, geometry, (0, from), stations, start, options)
}

/// The minimum-norm path of [`minimum_norm_path`] continued: from `start`, the configuration at
/// path length `from.1` (m; the last station of an earlier call, or the first station), through
/// `stations` (numbered from `from.0` in the errors). Continuing from the last solution of a call
/// on the stations before gives, bit for bit, what one call on all of them gives (a long path is
/// integrated block by block, [`crate::analysis::stream`]).
///
/// # Errors
/// As [`minimum_norm_path`]; a first station before `from.1`.
pub fn minimum_norm_path_from(
    chain: &Chain,
    geometry: &PathGeometry,
    from: (usize, f64),
    stations: &[f64],
    start: &[f64],
    options: &IkOptions,
) -> Result<Vec<IkSolution>> {
    let (first, from) = from;
    let not_cartesian = || {
        Error::InvalidInput(
            "the minimum-norm path follows a tool-point path, not a joint path".into(),
        )
    };
    if !geometry.is_cartesian() {
        return Err(not_cartesian());
    }
    let mut q = start.to_vec();
    let mut s = from;
    let mut out = Vec::with_capacity(stations.len());
    for (k, &target) in stations.iter().enumerate() {
        let k = first + k;
        if target < s {
            return Err(Error::InvalidInput(format!(
                "station {k} at s = {target} comes before the previous one"
            )));
        }
        while s < target {
            let leg = leg_leaving(geometry, s);
            let end = target.min(geometry.leg_end(leg));
            let d = geometry.direction(leg);
            let d = Vector3::new(d[0], d[1], d[2]);
            let steps = ((end - s) / FLOW_STEP).ceil().max(1.0) as usize;
            let h = (end - s) / steps as f64;
            for _ in 0..steps {
                rk4_step(chain, &mut q, &d, h);
            }
            s = if end > s { end } else { target };
        }
        let PathPoint::Position(p) = geometry.point_at(target) else {
            return Err(not_cartesian());
        };
        let (iterations, residual) = project(chain, &mut q, &p);
        if residual.is_nan() || residual > options.tolerance || q.iter().any(|v| !v.is_finite()) {
            return Err(Error::InvalidInput(format!(
                "station {k} at s = {target:.6}: the minimum-norm path ends {residual:.3e} m from \
                 the path (near a singular configuration?)"
            )));
        }
        out.push(IkSolution {
            within_limits: chain.within_limits(&q),
            q: q.clone(),
            iterations,
            residual,
        });
    }
    Ok(out)
}

/// The leg that the path leaves `s` along: the last one starting at or before `s`.
fn leg_leaving(geometry: &PathGeometry, s: f64) -> usize {
    let mut leg = 0;
    while leg + 1 < geometry.legs() && s >= geometry.leg_start(leg + 1) {
        leg += 1;
    }
    leg
}

/// `dq/ds = J_p^+(q) d`.
fn flow(chain: &Chain, q: &[f64], d: &Vector3<f64>) -> DVector<f64> {
    pseudo_inverse(&jacobian::point(chain, q)) * d
}

/// One classical Runge-Kutta step of [`flow`] over path length `h`.
fn rk4_step(chain: &Chain, q: &mut [f64], d: &Vector3<f64>, h: f64) {
    let q0 = DVector::from_column_slice(q);
    let k1 = flow(chain, q0.as_slice(), d);
    let k2 = flow(chain, (&q0 + &k1 * (0.5 * h)).as_slice(), d);
    let k3 = flow(chain, (&q0 + &k2 * (0.5 * h)).as_slice(), d);
    let k4 = flow(chain, (&q0 + &k3 * h).as_slice(), d);
    let next = q0 + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
    q.copy_from_slice(next.as_slice());
}

/// Minimum-norm Newton steps onto the tool point `p` until the residual stops decreasing;
/// returns the steps taken and the residual (m).
fn project(chain: &Chain, q: &mut [f64], p: &Vector3<f64>) -> (usize, f64) {
    let residual_at = |q: &[f64]| (p - crate::kinematics::fk::tool_point(chain, q)).norm();
    let mut best = residual_at(q);
    let mut steps = 0;
    for _ in 0..20 {
        if best == 0.0 || best.is_nan() {
            break;
        }
        let e = p - crate::kinematics::fk::tool_point(chain, q);
        let dq = pseudo_inverse(&jacobian::point(chain, q)) * e;
        let next: Vec<f64> = q.iter().zip(dq.iter()).map(|(a, b)| a + b).collect();
        let r = residual_at(&next);
        if r.is_nan() || r >= best {
            break;
        }
        q.copy_from_slice(&next);
        best = r;
        steps += 1;
    }
    (steps, best)
}

/// The configurations of a tool-point path at increasing path lengths `stations`, from `start` at
/// `stations[0]`: the minimum-norm path for a redundant chain ([`uses_minimum_norm`]), else
/// Newton-Raphson at each station warm-started from the previous one.
///
/// # Errors
/// As [`minimum_norm_path`] and [`ik::solve`], naming the station.
pub fn walk(
    chain: &Chain,
    geometry: &PathGeometry,
    stations: &[f64],
    start: &[f64],
    options: &IkOptions,
) -> Result<Vec<Vec<f64>>> {
    if uses_minimum_norm(chain) {
        return Ok(
            minimum_norm_path(chain, geometry, stations, start, options)?
                .into_iter()
                .map(|s| s.q)
                .collect(),
        );
    }
    let mut q = start.to_vec();
    let mut out = Vec::with_capacity(stations.len());
    for &s in stations {
        if let PathPoint::Position(p) = geometry.point_at(s) {
            q = ik::solve(chain, &Target::Position(p), &q, options)
                .map_err(|e| Error::InvalidInput(format!("at s = {s:.6}: {e}")))?
                .q;
        }
        out.push(q.clone());
    }
    Ok(out)
}
