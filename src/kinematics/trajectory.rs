//! Trajectories of the tool point (segments, polylines) or of the joints, sampled evenly, with
//! warm-started inverse kinematics so that a whole path stays on one branch.
//!
//! The paper moves the tool point along segments parallel to the base axes (AB parallel to Ox, CD
//! to Oy, DE to Oz, its Fig. 4) and solves the inverse problem at every point (Figs. 5-10).

use crate::error::{Error, Result};
use crate::kinematics::ik::{self, IkOptions, Target};
use crate::model::Chain;
use nalgebra::Vector3;

/// A path to sample.
#[derive(Debug, Clone, PartialEq)]
pub enum PathSpec {
    /// A polyline of the tool point through these points (m, base frame); two points make a segment.
    Cartesian(Vec<Vector3<f64>>),
    /// A polyline in joint space through these configurations (rad or m).
    Joint(Vec<Vec<f64>>),
}

/// One sample of a path before IK: where it is along the path and what it asks for.
#[derive(Debug, Clone, PartialEq)]
pub struct Waypoint {
    /// Path parameter in `[0, 1]`: the fraction of the path's length (Cartesian length for a tool
    /// path, joint-space length for a joint path).
    pub u: f64,
    /// The tool point target (Cartesian paths) or the joint values (joint paths).
    pub at: PathPoint,
}

/// What a sample prescribes.
#[derive(Debug, Clone, PartialEq)]
pub enum PathPoint {
    /// A tool point position (m).
    Position(Vector3<f64>),
    /// A joint configuration.
    Joints(Vec<f64>),
}

/// The legs of a path: its points, their cumulative lengths along the path (Cartesian length for
/// a tool path, joint-space length for a joint path), and the position at any path length.
///
/// # Example
/// ```
/// use chainacc::kinematics::trajectory::{PathGeometry, PathPoint, PathSpec};
/// use nalgebra::Vector3;
/// let path = PathSpec::Cartesian(vec![Vector3::zeros(), Vector3::new(0.5, 0.0, 0.0), Vector3::new(0.5, 0.25, 0.0)]);
/// let g = PathGeometry::new(&path).unwrap();
/// assert_eq!((g.legs(), g.total()), (2, 0.75));
/// assert_eq!(g.leg_of(0.5), 0); // a waypoint belongs to the leg that arrives there
/// assert_eq!(g.direction(1), [0.0, 1.0, 0.0]);
/// assert_eq!(g.point_at(0.625), PathPoint::Position(Vector3::new(0.5, 0.125, 0.0)));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct PathGeometry {
    points: Vec<Vec<f64>>,
    cumulative: Vec<f64>,
    cartesian: bool,
}

impl PathGeometry {
    /// The geometry of `path`.
    ///
    /// # Errors
    /// Fewer than 2 path points, or a path of zero (or non-finite) length.
    pub fn new(path: &PathSpec) -> Result<Self> {
        let (points, cartesian): (Vec<Vec<f64>>, bool) = match path {
            PathSpec::Cartesian(p) => (p.iter().map(|v| v.as_slice().to_vec()).collect(), true),
            PathSpec::Joint(q) => (q.clone(), false),
        };
        if points.len() < 2 {
            return Err(Error::InvalidInput(format!(
                "a path needs at least 2 points, got {}",
                points.len()
            )));
        }
        let mut cumulative = vec![0.0];
        for w in points.windows(2) {
            let last = *cumulative.last().unwrap_or(&0.0);
            cumulative.push(last + distance(&w[0], &w[1]));
        }
        let total = *cumulative.last().unwrap_or(&0.0);
        if !(total > 0.0 && total.is_finite()) {
            return Err(Error::InvalidInput(
                "the path has zero (or non-finite) length".into(),
            ));
        }
        Ok(Self {
            points,
            cumulative,
            cartesian,
        })
    }

    /// Whether it is a path of the tool point (else of the joints).
    pub fn is_cartesian(&self) -> bool {
        self.cartesian
    }

    /// The path's length.
    pub fn total(&self) -> f64 {
        self.cumulative[self.cumulative.len() - 1]
    }

    /// The number of legs (straight pieces between consecutive points).
    pub fn legs(&self) -> usize {
        self.points.len() - 1
    }

    /// Where leg `k` starts along the path.
    pub fn leg_start(&self, k: usize) -> f64 {
        self.cumulative[k]
    }

    /// Where leg `k` ends along the path.
    pub fn leg_end(&self, k: usize) -> f64 {
        self.cumulative[k + 1]
    }

    /// The length of leg `k`.
    pub fn leg_length(&self, k: usize) -> f64 {
        self.cumulative[k + 1] - self.cumulative[k]
    }

    /// The leg that path length `s` lies on: the first whose end is at or beyond `s`, so that a
    /// waypoint belongs to the leg arriving there.
    pub fn leg_of(&self, s: f64) -> usize {
        let mut seg = 0;
        while seg + 2 < self.cumulative.len() && s > self.cumulative[seg + 1] {
            seg += 1;
        }
        seg
    }

    /// The unit direction of leg `k` (zeros for a leg of zero length).
    pub fn direction(&self, k: usize) -> Vec<f64> {
        let len = self.leg_length(k);
        self.points[k]
            .iter()
            .zip(&self.points[k + 1])
            .map(|(a, b)| if len > 0.0 { (b - a) / len } else { 0.0 })
            .collect()
    }

    /// The path's point at length `s` (clamped to the path).
    pub fn point_at(&self, s: f64) -> PathPoint {
        self.point_on(self.leg_of(s), s)
    }

    /// The point at length `s` interpolated on leg `seg`.
    fn point_on(&self, seg: usize, s: f64) -> PathPoint {
        let len = self.cumulative[seg + 1] - self.cumulative[seg];
        let f = if len > 0.0 {
            ((s - self.cumulative[seg]) / len).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let p: Vec<f64> = self.points[seg]
            .iter()
            .zip(&self.points[seg + 1])
            .map(|(a, b)| a + (b - a) * f)
            .collect();
        if self.cartesian {
            PathPoint::Position(Vector3::new(p[0], p[1], p[2]))
        } else {
            PathPoint::Joints(p)
        }
    }
}

fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

/// `samples` points evenly spaced by length along the path, both ends included.
///
/// # Errors
/// Fewer than 2 samples, fewer than 2 path points,
/// points of the wrong length, or a path of zero length.
///
/// # Example
/// ```
/// use chainacc::kinematics::trajectory::{PathPoint, PathSpec, sample};
/// use nalgebra::Vector3;
/// let ab = PathSpec::Cartesian(vec![Vector3::new(-0.5, 1.5, 1.5), Vector3::new(0.0, 1.5, 1.5)]);
/// let w = sample(&ab, 11).unwrap();
/// assert_eq!(w.len(), 11);
/// assert_eq!(w[5].at, PathPoint::Position(Vector3::new(-0.25, 1.5, 1.5)));
/// ```
pub fn sample(path: &PathSpec, samples: usize) -> Result<Vec<Waypoint>> {
    sample_range(path, samples, 0..samples)
}

/// The samples `range` of the `samples` points of [`sample`] (the same values: a long path is
/// sampled block by block).
///
/// # Errors
/// Those of [`sample`]; a range beyond `samples`.
///
/// # Example
/// ```
/// use chainacc::kinematics::trajectory::{PathSpec, sample, sample_range};
/// use nalgebra::Vector3;
/// let ab = PathSpec::Cartesian(vec![Vector3::new(0.0, 0.0, 0.0), Vector3::new(1.0, 0.0, 0.0), Vector3::new(1.0, 1.0, 0.0)]);
/// assert_eq!(sample_range(&ab, 101, 40..70).unwrap(), sample(&ab, 101).unwrap()[40..70]);
/// ```
pub fn sample_range(
    path: &PathSpec,
    samples: usize,
    range: std::ops::Range<usize>,
) -> Result<Vec<Waypoint>> {
    if samples < 2 {
        return Err(Error::InvalidInput(format!(
            "samples must be at least 2, got {samples}"
        )));
    }
    if range.end > samples {
        return Err(Error::InvalidInput(format!(
            "samples {}..{} of {samples}",
            range.start, range.end
        )));
    }
    let geometry = PathGeometry::new(path)?;
    let total = geometry.total();
    let mut out = Vec::with_capacity(range.len());
    let mut seg = 0;
    for k in range {
        let u = k as f64 / (samples - 1) as f64;
        let s = u * total;
        while seg + 2 < geometry.cumulative.len() && s > geometry.cumulative[seg + 1] {
            seg += 1;
        }
        out.push(Waypoint {
            u,
            at: geometry.point_on(seg, s),
        });
    }
    Ok(out)
}

/// How the first sample's IK branch is chosen.
#[derive(Debug, Clone, PartialEq)]
pub enum BranchChoice {
    /// Newton-Raphson from this configuration.
    Seed(Vec<f64>),
    /// This index into [`ik::solve_all`]'s sorted list.
    Index(usize),
}

/// The configuration of the first sample by `choice`: its IK solution and, for
/// [`BranchChoice::Index`], how many branches there were.
pub fn first_solution(
    chain: &Chain,
    target: &Vector3<f64>,
    choice: &BranchChoice,
    options: &IkOptions,
) -> Result<ik::IkSolution> {
    let t = Target::Position(*target);
    match choice {
        BranchChoice::Seed(seed) => ik::solve(chain, &t, seed, options),
        BranchChoice::Index(i) => {
            let all = ik::solve_all(chain, &t, options)?;
            let n = all.len();
            all.into_iter().nth(*i).ok_or_else(|| {
                Error::InvalidInput(format!(
                    "branch {i} requested but only {n} branches exist (0..{})",
                    n - 1
                ))
            })
        }
    }
}

/// Inverse kinematics along tool-point targets, each sample warm-started from the previous one.
///
/// # Errors
/// When a sample does not converge: the sample's index and position, and the IK error.
///
/// # Example
/// ```
/// use chainacc::kinematics::trajectory::{BranchChoice, follow};
/// use chainacc::urdf;
/// use nalgebra::Vector3;
/// let chain = urdf::load_chain("robots/rrr.urdf", &Default::default()).unwrap();
/// let targets: Vec<_> = (0..=10).map(|k| Vector3::new(-0.5 + 0.05 * k as f64, 1.5, 1.5)).collect();
/// let seed = BranchChoice::Seed(vec![0.26, 0.64, -1.37]);
/// let sols = follow(&chain, &targets, &seed, &Default::default()).unwrap();
/// assert!(chainacc::kinematics::trajectory::largest_step(&sols.iter().map(|s| s.q.clone()).collect::<Vec<_>>()) < 0.1);
/// ```
pub fn follow(
    chain: &Chain,
    targets: &[Vector3<f64>],
    choice: &BranchChoice,
    options: &IkOptions,
) -> Result<Vec<ik::IkSolution>> {
    follow_from(chain, targets, None, 0, choice, options)
}

/// As [`follow`], for the block of a long path that starts at sample `first`: warm-started from
/// `prev` (the solution of sample `first - 1`), or from `choice` when `prev` is `None`. Following
/// a path block by block gives exactly the solutions of [`follow`] on the whole path.
///
/// # Errors
/// As [`follow`]; the message names the sample by its index in the whole path.
pub fn follow_from(
    chain: &Chain,
    targets: &[Vector3<f64>],
    prev: Option<&ik::IkSolution>,
    first: usize,
    choice: &BranchChoice,
    options: &IkOptions,
) -> Result<Vec<ik::IkSolution>> {
    let mut out: Vec<ik::IkSolution> = Vec::with_capacity(targets.len());
    for (k, p) in targets.iter().enumerate() {
        let last = out.last().or(if k == 0 { prev } else { None });
        let sol = match last {
            None => first_solution(chain, p, choice, options),
            Some(prev) => ik::solve(chain, &Target::Position(*p), &prev.q, options),
        }
        .map_err(|e| {
            Error::InvalidInput(format!(
                "sample {} at ({:.6}, {:.6}, {:.6}) m: {e}",
                first + k,
                p.x,
                p.y,
                p.z
            ))
        })?;
        let sol = match last {
            Some(prev) => keep_continuous(chain, sol, &prev.q),
            None => sol,
        };
        out.push(sol);
    }
    Ok(out)
}

/// Shifts rotational joints by multiples of 2 pi so that the path is continuous (no jump of
/// 360 deg at the +/-180 deg seam), as long as the joint limits allow it.
fn keep_continuous(chain: &Chain, mut sol: ik::IkSolution, prev: &[f64]) -> ik::IkSolution {
    let tau = 2.0 * std::f64::consts::PI;
    for (c, ((j, v), p)) in chain
        .joints()
        .iter()
        .zip(sol.q.iter_mut())
        .zip(prev)
        .enumerate()
    {
        if chain.is_periodic(c) {
            let shifted = *v - tau * ((*v - p) / tau).round();
            if j.limits.is_none_or(|l| l.contains(shifted)) {
                *v = shifted;
            }
        }
    }
    sol.within_limits = chain.within_limits(&sol.q);
    sol
}

/// The largest change of any joint between consecutive configurations (rad or m).
pub fn largest_step(qs: &[Vec<f64>]) -> f64 {
    qs.windows(2)
        .flat_map(|w| w[0].iter().zip(&w[1]).map(|(a, b)| (a - b).abs()))
        .fold(0.0, f64::max)
}

/// The tool point's cumulative path length at each configuration (m).
pub fn arc_length(points: &[Vector3<f64>]) -> Vec<f64> {
    let mut s = vec![0.0; points.len()];
    for k in 1..points.len() {
        s[k] = s[k - 1] + (points[k] - points[k - 1]).norm();
    }
    s
}
