//! `chainacc analyze`: run a config from end to end.
//!
//! For every point: every IK branch, the chosen branch's allowed joint errors by each configured
//! method, and the corner tables (the paper's Tables 1-3). For every trajectory: warm-started IK at
//! each sample and the allowed joint errors along the path (the paper's Figs. 5-10). The result
//! is a plain data structure; [`crate::report`] turns it into text, CSV and JSON.

use crate::chain::Chain;
use crate::config::{LoadedConfig, TrajectoryConfig};
use crate::error::{Error, Result};
use crate::ik::{self, IkOptions, IkSolution, Target};
use crate::jacobian;
use crate::tolerance::{self, Allowed, Method, Tolerances};
use crate::trajectory::{self, BranchChoice, PathPoint, PathSpec};
use crate::units::DisplayUnits;
use crate::verify::{self, CornerTable};
use nalgebra::Vector3;
use rayon::prelude::*;

/// A joint step between consecutive samples above this (rad or m) is reported as a possible
/// branch switch or near-singular passage.
pub const LARGE_STEP: f64 = 0.35;

/// Everything `analyze` computed.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Analysis {
    /// The chain analysed.
    pub chain: ChainSummary,
    /// Allowed |dx|, |dy|, |dz| (m).
    pub allowed: Allowed,
    /// Display units of the report.
    pub display: DisplayUnits,
    /// The methods applied.
    pub methods: Vec<Method>,
    /// Per-joint scale factors of equal errors, when given.
    pub joint_scale: Option<Vec<f64>>,
    /// Point analyses, in config order.
    pub points: Vec<PointAnalysis>,
    /// Trajectory analyses, in config order.
    pub trajectories: Vec<TrajectoryAnalysis>,
}

/// What the report says about the chain.
#[derive(Debug, Clone, serde::Serialize)]
pub struct ChainSummary {
    /// Robot name from the URDF.
    pub robot: String,
    /// Base link.
    pub base_link: String,
    /// Tip link.
    pub tip_link: String,
    /// Joint types, e.g. `R-R-R`.
    pub types: String,
    /// Joint names, base to tip.
    pub joints: Vec<String>,
    /// Joint value units (`rad` or `m`), base to tip.
    pub units: Vec<&'static str>,
    /// The tool point in the tip frame (m).
    pub tool_point: [f64; 3],
}

impl ChainSummary {
    /// The summary of `chain`.
    pub fn of(chain: &Chain) -> Self {
        let t = chain.tool.translation.vector;
        Self {
            robot: chain.robot_name.clone(),
            base_link: chain.base_link.clone(),
            tip_link: chain.tip_link.clone(),
            types: chain.type_string(),
            joints: chain.joints.iter().map(|j| j.name.clone()).collect(),
            units: chain.joints.iter().map(|j| j.kind.si_unit()).collect(),
            tool_point: [t.x, t.y, t.z],
        }
    }
}

/// The results of one method at one configuration.
#[derive(Debug, Clone, serde::Serialize)]
pub struct MethodResult {
    /// Allowed joint errors per axis and combined.
    pub tolerances: Tolerances,
    /// Corner tables per axis with that axis's joint errors (Tables 1-3). Joints a method leaves
    /// unconstrained are held at their nominal value.
    pub corners: Vec<CornerTable>,
    /// Corner tables of x, y and z with the combined (all axes at once) joint errors.
    pub combined_corners: Vec<CornerTable>,
}

/// One analysed point.
#[derive(Debug, Clone, serde::Serialize)]
pub struct PointAnalysis {
    /// Its name.
    pub name: String,
    /// The tool point target (m).
    pub position: [f64; 3],
    /// Every branch found, sorted.
    pub branches: Vec<IkSolution>,
    /// Index into `branches` of the analysed one.
    pub chosen: usize,
    /// One entry per method.
    pub results: Vec<MethodResult>,
}

/// One sample of a trajectory.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Sample {
    /// Path parameter in `[0, 1]`.
    pub u: f64,
    /// Tool-point path length from the start (m).
    pub s: f64,
    /// Tool point (m).
    pub position: [f64; 3],
    /// Joint values (rad or m).
    pub q: Vec<f64>,
    /// Whether `q` is inside the joint limits.
    pub within_limits: bool,
    /// One entry per method.
    pub tolerances: Vec<Tolerances>,
}

/// One analysed trajectory.
#[derive(Debug, Clone, serde::Serialize)]
pub struct TrajectoryAnalysis {
    /// Its name.
    pub name: String,
    /// `line`, `waypoints` or `joint_path`.
    pub kind: &'static str,
    /// The samples, in path order.
    pub samples: Vec<Sample>,
    /// The largest change of one joint between consecutive samples (rad or m).
    pub largest_step: f64,
    /// Things the user should know (possible branch switch, samples outside the joint limits).
    pub warnings: Vec<String>,
}

/// Runs the whole config.
///
/// # Errors
/// Any config, URDF, IK or tolerance error, naming the point or trajectory it concerns.
///
/// # Example
/// ```
/// let cfg = chainacc::config::LoadedConfig::bundled().unwrap();
/// let a = chainacc::analyze::run(&cfg).unwrap();
/// assert_eq!(a.points[0].branches.len(), 4);
/// assert_eq!(a.trajectories.len(), 3);
/// println!("{}", chainacc::report::summary(&a, &cfg.name()));
/// ```
pub fn run(cfg: &LoadedConfig) -> Result<Analysis> {
    let chain = cfg.load_chain()?;
    let c = &cfg.config;
    let allowed = cfg.allowed()?;
    if c.methods.is_empty() {
        return Err(cfg.error("methods: give at least one of equal-errors, equal-effects"));
    }
    if c.points.is_empty() && c.trajectories.is_empty() {
        return Err(cfg.error(
            "nothing to analyse: give at least one entry under `points:` or `trajectories:`",
        ));
    }
    check_names(cfg)?;
    let options = IkOptions::default();
    let scales = c.joint_scale.as_deref();
    // Fail early, once, on a method that cannot be posed (e.g. equal errors on an R-T mix).
    for &m in &c.methods {
        let jp = jacobian::point(&chain, &vec![0.0; chain.dof()]);
        tolerance::joint_tolerances(&chain, &jp, &allowed, m, scales)
            .map_err(|e| cfg.error(e.to_string()))?;
    }
    let points = c
        .points
        .par_iter()
        .map(|p| {
            let pos = cfg.position(&p.position, &format!("points '{}'.position", p.name))?;
            let choice = choice(
                cfg,
                &chain,
                p.seed.as_deref(),
                p.branch,
                &format!("points '{}'", p.name),
            )?;
            analyse_point(
                &chain,
                &p.name,
                Vector3::from(pos),
                choice,
                &allowed,
                &c.methods,
                scales,
                &options,
            )
            .map_err(|e| cfg.error(format!("point '{}': {e}", p.name)))
        })
        .collect::<Result<Vec<_>>>()?;
    let trajectories = c
        .trajectories
        .par_iter()
        .map(|t| analyse_trajectory(cfg, &chain, t, &allowed, scales, &options))
        .collect::<Result<Vec<_>>>()?;
    Ok(Analysis {
        chain: ChainSummary::of(&chain),
        allowed,
        display: c.display,
        methods: c.methods.clone(),
        joint_scale: c.joint_scale.clone(),
        points,
        trajectories,
    })
}

/// Names become file names: they must be unique and safe.
fn check_names(cfg: &LoadedConfig) -> Result<()> {
    let c = &cfg.config;
    let names = c
        .points
        .iter()
        .map(|p| &p.name)
        .chain(c.trajectories.iter().map(|t| &t.name));
    let mut seen = std::collections::HashSet::new();
    for n in names {
        if n.is_empty()
            || !n
                .chars()
                .all(|ch| ch.is_ascii_alphanumeric() || "-_.".contains(ch))
            || n.starts_with('.')
        {
            return Err(cfg.error(format!(
                "name '{n}': use letters, digits, '-', '_' or '.' (it becomes a file name)"
            )));
        }
        if !seen.insert(n.as_str()) {
            return Err(cfg.error(format!(
                "name '{n}' is used twice among points and trajectories"
            )));
        }
    }
    Ok(())
}

fn choice(
    cfg: &LoadedConfig,
    chain: &Chain,
    seed: Option<&[crate::units::Quantity]>,
    branch: Option<usize>,
    what: &str,
) -> Result<BranchChoice> {
    match (seed, branch) {
        (Some(_), Some(_)) => {
            Err(cfg.error(format!("{what}: give either `seed` or `branch`, not both")))
        }
        (Some(s), None) => Ok(BranchChoice::Seed(cfg.joints(
            chain,
            s,
            &format!("{what}.seed"),
        )?)),
        (None, Some(b)) => Ok(BranchChoice::Index(b)),
        (None, None) => Ok(BranchChoice::Index(0)),
    }
}

/// Every branch at `position`, and the allowed errors and corner tables of the chosen one.
#[allow(clippy::too_many_arguments)]
pub fn analyse_point(
    chain: &Chain,
    name: &str,
    position: Vector3<f64>,
    choice: BranchChoice,
    allowed: &Allowed,
    methods: &[Method],
    scales: Option<&[f64]>,
    options: &IkOptions,
) -> Result<PointAnalysis> {
    let mut branches = ik::solve_all(chain, &Target::Position(position), options)?;
    let chosen = match choice {
        BranchChoice::Index(i) => {
            if i >= branches.len() {
                return Err(Error::InvalidInput(format!(
                    "branch {i} requested but only {} branches exist (0..{})",
                    branches.len(),
                    branches.len() - 1
                )));
            }
            i
        }
        BranchChoice::Seed(seed) => {
            let sol = ik::solve(chain, &Target::Position(position), &seed, options)?;
            match branches
                .iter()
                .position(|b| ik::same_branch(chain, &b.q, &sol.q, 1e-6))
            {
                Some(i) => i,
                None => {
                    branches.push(sol);
                    branches.len() - 1
                }
            }
        }
    };
    let q = branches[chosen].q.clone();
    let results = methods
        .iter()
        .map(|&m| method_result(chain, &q, allowed, m, scales))
        .collect::<Result<Vec<_>>>()?;
    Ok(PointAnalysis {
        name: name.to_string(),
        position: [position.x, position.y, position.z],
        branches,
        chosen,
        results,
    })
}

/// Allowed errors at `q` by `method`, with their corner tables.
pub fn method_result(
    chain: &Chain,
    q: &[f64],
    allowed: &Allowed,
    method: Method,
    scales: Option<&[f64]>,
) -> Result<MethodResult> {
    let jp = jacobian::point(chain, q);
    let tolerances = tolerance::joint_tolerances(chain, &jp, allowed, method, scales)?;
    let dq_of = |t: &[tolerance::JointTolerance]| -> Vec<f64> {
        t.iter().map(|v| v.value().unwrap_or(0.0)).collect()
    };
    let corners = tolerances
        .axes
        .iter()
        .enumerate()
        .map(|(a, ax)| verify::corner_table(chain, q, &dq_of(&ax.joints), a, ax.allowed))
        .collect::<Result<Vec<_>>>()?;
    let combined = dq_of(&tolerances.combined);
    let combined_corners = (0..3)
        .map(|a| verify::corner_table(chain, q, &combined, a, allowed.0[a]))
        .collect::<Result<Vec<_>>>()?;
    Ok(MethodResult {
        tolerances,
        corners,
        combined_corners,
    })
}

fn analyse_trajectory(
    cfg: &LoadedConfig,
    chain: &Chain,
    t: &TrajectoryConfig,
    allowed: &Allowed,
    scales: Option<&[f64]>,
    options: &IkOptions,
) -> Result<TrajectoryAnalysis> {
    let what = format!("trajectory '{}'", t.name);
    let err = |e: Error| cfg.error(format!("{what}: {e}"));
    let given = [
        t.line.is_some(),
        t.waypoints.is_some(),
        t.joint_path.is_some(),
    ];
    if given.iter().filter(|&&g| g).count() != 1 {
        return Err(cfg.error(format!(
            "{what}: give exactly one of `line`, `waypoints` or `joint_path`"
        )));
    }
    let (kind, path) = if let Some(l) = &t.line {
        let a = cfg.position(&l.from, &format!("{what}.line.from"))?;
        let b = cfg.position(&l.to, &format!("{what}.line.to"))?;
        ("line", PathSpec::Cartesian(vec![a.into(), b.into()]))
    } else if let Some(w) = &t.waypoints {
        let pts = w
            .iter()
            .map(|p| {
                cfg.position(p, &format!("{what}.waypoints"))
                    .map(Vector3::from)
            })
            .collect::<Result<Vec<_>>>()?;
        ("waypoints", PathSpec::Cartesian(pts))
    } else {
        let qs = t
            .joint_path
            .iter()
            .flatten()
            .map(|q| cfg.joints(chain, q, &format!("{what}.joint_path")))
            .collect::<Result<Vec<_>>>()?;
        if t.seed.is_some() || t.branch.is_some() {
            return Err(cfg.error(format!("{what}: a joint_path needs no `seed` or `branch`")));
        }
        ("joint_path", PathSpec::Joint(qs))
    };
    let waypoints = trajectory::sample(&path, t.samples).map_err(err)?;
    let (positions, solutions): (Vec<Vector3<f64>>, Vec<IkSolution>) = match &path {
        PathSpec::Cartesian(_) => {
            let targets: Vec<Vector3<f64>> = waypoints
                .iter()
                .map(|w| match &w.at {
                    PathPoint::Position(p) => *p,
                    PathPoint::Joints(_) => Vector3::zeros(),
                })
                .collect();
            let choice = choice(cfg, chain, t.seed.as_deref(), t.branch, &what)?;
            let sols = trajectory::follow(chain, &targets, &choice, options).map_err(err)?;
            (targets, sols)
        }
        PathSpec::Joint(_) => waypoints
            .iter()
            .map(|w| {
                let q = match &w.at {
                    PathPoint::Joints(q) => q.clone(),
                    PathPoint::Position(_) => Vec::new(),
                };
                let p = crate::fk::tool_point(chain, &q);
                let sol = IkSolution {
                    within_limits: chain.within_limits(&q),
                    q,
                    iterations: 0,
                    residual: 0.0,
                };
                (p, sol)
            })
            .unzip(),
    };
    let s = trajectory::arc_length(&positions);
    let samples = waypoints
        .par_iter()
        .zip(&positions)
        .zip(&solutions)
        .zip(&s)
        .map(|(((w, p), sol), &s)| {
            let jp = jacobian::point(chain, &sol.q);
            let tolerances = cfg
                .config
                .methods
                .iter()
                .map(|&m| tolerance::joint_tolerances(chain, &jp, allowed, m, scales))
                .collect::<Result<Vec<_>>>()?;
            Ok(Sample {
                u: w.u,
                s,
                position: [p.x, p.y, p.z],
                q: sol.q.clone(),
                within_limits: sol.within_limits,
                tolerances,
            })
        })
        .collect::<Result<Vec<_>>>()
        .map_err(err)?;
    let qs: Vec<Vec<f64>> = samples.iter().map(|s| s.q.clone()).collect();
    let largest_step = trajectory::largest_step(&qs);
    let mut warnings = Vec::new();
    if kind != "joint_path" && largest_step > LARGE_STEP {
        warnings.push(format!(
            "a joint moves by {largest_step:.3} (rad or m) between two samples: the path may switch branch or pass near a singularity; use more samples"
        ));
    }
    let outside = samples.iter().filter(|s| !s.within_limits).count();
    if outside > 0 {
        warnings.push(format!(
            "{outside} of {} samples are outside the joint limits",
            samples.len()
        ));
    }
    Ok(TrajectoryAnalysis {
        name: t.name.clone(),
        kind,
        samples,
        largest_step,
        warnings,
    })
}
