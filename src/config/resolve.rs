//! The config turned into one SI-unit [`Settings`] value: every quantity converted and every
//! structural choice (a seed or a branch, exactly one kind of path) decided here, once.

use super::{LoadedConfig, PerJoint, TimingConfig, TrajectoryConfig, input};
use crate::analysis::{GeometricSettings, PathKind, PointSpec, Settings, TrajectorySpec};
use crate::config::DistributionName;
use crate::error::Result;
use crate::errors::rate_inverse::Level;
use crate::kinematics::ik::IkOptions;
use crate::kinematics::timing::{TimingRule, TimingSpec};
use crate::kinematics::trajectory::{BranchChoice, PathSpec};
use crate::model::Chain;
use crate::tolerance::yield_mc::{Distribution, YieldOptions};
use crate::units::{AngleUnit, Dimension, Quantity};

/// The settings of `cfg` for `chain` (validated further by [`Settings::check`]).
pub(super) fn settings(cfg: &LoadedConfig, chain: &Chain) -> Result<Settings> {
    let c = &cfg.config;
    let allowed = cfg.allowed()?;
    let points = c
        .points
        .iter()
        .map(|p| {
            let what = format!("points '{}'", p.name);
            Ok(PointSpec {
                name: p.name.clone(),
                position: input::point(&p.position, &format!("{what}.position"))
                    .map_err(|e| cfg.error(e.to_string()))?,
                choice: choice(cfg, chain, p.seed.as_deref(), p.branch, &what)?,
                all_branches: p.all_branches,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    let trajectories = c
        .trajectories
        .iter()
        .map(|t| trajectory(cfg, chain, t))
        .collect::<Result<Vec<_>>>()?;
    Ok(Settings {
        allowed: allowed.clone(),
        methods: c.methods.clone(),
        scales: c.joint_scale.clone(),
        ik: IkOptions {
            max_distance: crate::kinematics::ik::distance_for_allowed(allowed.smallest_position()),
            ..IkOptions::default()
        },
        certify: c.certify,
        allocation: c.allocation.as_ref().map(|a| a.weights.clone()),
        monte_carlo: monte_carlo(cfg, chain)?,
        geometric: geometric(cfg, chain)?,
        display: c.display,
        points,
        trajectories,
        dynamics: super::dynamics::resolve(cfg, chain)?,
    })
}

/// A joint vector of the chain, bare angles in rad.
fn joints(cfg: &LoadedConfig, chain: &Chain, values: &[Quantity], what: &str) -> Result<Vec<f64>> {
    input::joint_values(chain, values, AngleUnit::Rad, what).map_err(|e| cfg.error(e.to_string()))
}

fn choice(
    cfg: &LoadedConfig,
    chain: &Chain,
    seed: Option<&[Quantity]>,
    branch: Option<usize>,
    what: &str,
) -> Result<BranchChoice> {
    match (seed, branch) {
        (Some(_), Some(_)) => {
            Err(cfg.error(format!("{what}: give either `seed` or `branch`, not both")))
        }
        (Some(s), None) => Ok(BranchChoice::Seed(joints(
            cfg,
            chain,
            s,
            &format!("{what}.seed"),
        )?)),
        (None, Some(b)) => Ok(BranchChoice::Index(b)),
        (None, None) => Ok(BranchChoice::Index(0)),
    }
}

fn trajectory(cfg: &LoadedConfig, chain: &Chain, t: &TrajectoryConfig) -> Result<TrajectorySpec> {
    let what = format!("trajectory '{}'", t.name);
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
    let position = |p: &[Quantity; 3], key: &str| {
        input::point(p, &format!("{what}.{key}")).map_err(|e| cfg.error(e.to_string()))
    };
    let (kind, path) = if let Some(l) = &t.line {
        let path = vec![position(&l.from, "line.from")?, position(&l.to, "line.to")?];
        (PathKind::Line, PathSpec::Cartesian(path))
    } else if let Some(w) = &t.waypoints {
        let pts = w
            .iter()
            .map(|p| position(p, "waypoints"))
            .collect::<Result<Vec<_>>>()?;
        (PathKind::Waypoints, PathSpec::Cartesian(pts))
    } else {
        let qs = t
            .joint_path
            .iter()
            .flatten()
            .map(|q| joints(cfg, chain, q, &format!("{what}.joint_path")))
            .collect::<Result<Vec<_>>>()?;
        if t.seed.is_some() || t.branch.is_some() {
            return Err(cfg.error(format!("{what}: a joint_path needs no `seed` or `branch`")));
        }
        (PathKind::JointPath, PathSpec::Joint(qs))
    };
    let choice = match kind {
        PathKind::JointPath => BranchChoice::Index(0),
        _ => choice(cfg, chain, t.seed.as_deref(), t.branch, &what)?,
    };
    Ok(TrajectorySpec {
        name: t.name.clone(),
        kind,
        path,
        samples: t.samples,
        choice,
        all_branches: t.all_branches,
        timing: t
            .timing
            .as_ref()
            .map(|c| timing(cfg, chain, c, &format!("{what}.timing")))
            .transpose()?,
    })
}

/// The `geometric_errors:` section: the chain's error model and the parameter set (names and
/// units checked, errors naming the config's line).
fn geometric(cfg: &LoadedConfig, chain: &Chain) -> Result<Option<GeometricSettings>> {
    let Some(g) = &cfg.config.geometric_errors else {
        return Ok(None);
    };
    let model = crate::errors::ErrorModel::new(chain)?;
    let (rest, rates) = super::params_file::split_rates(chain, &g.parameters, &cfg.name())
        .map_err(|e| match e {
            crate::Error::Config { origin, message } => crate::Error::Config {
                origin,
                message: format!("geometric_errors.parameters: {message}"),
            },
            e => e,
        })?;
    let set = if rest.is_empty() && !g.parameters.is_empty() {
        crate::errors::ParameterSet::with_values(model.catalogue(), vec![], vec![])
    } else {
        super::params_file::from_mapping(model.catalogue(), &rest, &cfg.name(), Some(&cfg.text))
    }
    .map_err(|e| match e {
        crate::Error::Config { origin, message } => crate::Error::Config {
            origin,
            message: format!("geometric_errors.parameters: {message}"),
        },
        e => e,
    })?;
    Ok(Some(GeometricSettings {
        model,
        set,
        probability: g
            .probability
            .unwrap_or(crate::analysis::geometric::DEFAULT_PROBABILITY),
        samples: g.samples,
        seed: g.seed,
        rates,
        allowed_velocity: allowed_motion(cfg, g.allowed_velocity.as_ref(), Level::Velocity)?,
        allowed_acceleration: allowed_motion(
            cfg,
            g.allowed_acceleration.as_ref(),
            Level::Acceleration,
        )?,
    }))
}

/// `geometric_errors.allowed_velocity` or `.allowed_acceleration` in SI units.
fn allowed_motion(
    cfg: &LoadedConfig,
    a: Option<&super::AllowedConfig>,
    level: Level,
) -> Result<Option<crate::tolerance::Allowed>> {
    let Some(a) = a else { return Ok(None) };
    let what = format!("geometric_errors.allowed_{}", level.name());
    let rows = a.rows();
    if rows.is_empty() {
        return Err(cfg.error(format!("{what}: give at least one of x, y, z, rx, ry, rz")));
    }
    super::rates_input::allowed_rows(&rows, level, &what)
        .map(Some)
        .map_err(|e| cfg.error(e.to_string()))
}

/// A trajectory's `timing:` in SI units: exactly one of a duration, tool limits or joint limits.
fn timing(cfg: &LoadedConfig, chain: &Chain, c: &TimingConfig, what: &str) -> Result<TimingSpec> {
    let tool = c.speed.is_some() || c.acceleration.is_some();
    let joint = c.joint_speed.is_some() || c.joint_acceleration.is_some();
    let si = |q: &Option<Quantity>, dim: Dimension, key: &str| {
        q.as_ref()
            .map(|q| q.to_si(dim, &format!("{what}.{key}")))
            .transpose()
            .map_err(|e| cfg.error(e.to_string()))
    };
    let rule = match (&c.duration, tool, joint) {
        (Some(_), false, false) => {
            TimingRule::Duration(si(&c.duration, Dimension::Time, "duration")?.unwrap_or(0.0))
        }
        (None, true, false) => TimingRule::ToolLimits {
            speed: si(&c.speed, Dimension::Speed, "speed")?,
            acceleration: si(&c.acceleration, Dimension::Acceleration, "acceleration")?,
        },
        (None, false, true) => TimingRule::JointLimits {
            speed: per_joint(
                cfg,
                chain,
                c.joint_speed.as_ref(),
                Dimension::of_joint_rate,
                &format!("{what}.joint_speed"),
            )?,
            acceleration: per_joint(
                cfg,
                chain,
                c.joint_acceleration.as_ref(),
                Dimension::of_joint_acceleration,
                &format!("{what}.joint_acceleration"),
            )?,
        },
        _ => {
            return Err(cfg.error(format!(
                "{what}: give exactly one of `duration`, the tool point's `speed`/`acceleration` \
                 or the joints' `joint_speed`/`joint_acceleration`"
            )));
        }
    };
    Ok(TimingSpec {
        profile: c.profile,
        rule,
    })
}

/// One value per joint in SI units, each of the dimension `dim` gives its kind: a single value
/// applies to every joint.
fn per_joint(
    cfg: &LoadedConfig,
    chain: &Chain,
    values: Option<&PerJoint>,
    dim: fn(crate::model::JointKind) -> Dimension,
    what: &str,
) -> Result<Option<Vec<f64>>> {
    let Some(values) = values else {
        return Ok(None);
    };
    let list: Vec<&Quantity> = match values {
        PerJoint::All(q) => vec![q; chain.dof()],
        PerJoint::Each(qs) => {
            if qs.len() != chain.dof() {
                return Err(cfg.error(format!(
                    "{what}: {} values given for a chain of {} joints; give one for all or one per joint",
                    qs.len(),
                    chain.dof()
                )));
            }
            qs.iter().collect()
        }
    };
    chain
        .joints()
        .iter()
        .zip(list)
        .map(|(j, q)| {
            q.to_si(dim(j.kind), &format!("{what} (joint '{}')", j.name))
                .map_err(|e| cfg.error(e.to_string()))
        })
        .collect::<Result<Vec<_>>>()
        .map(Some)
}

/// The Monte Carlo options of the config, with `sigma` in SI units.
fn monte_carlo(cfg: &LoadedConfig, chain: &Chain) -> Result<Option<YieldOptions>> {
    let Some(m) = &cfg.config.monte_carlo else {
        return Ok(None);
    };
    let distribution = match (m.distribution, &m.sigma) {
        (DistributionName::Normal, Some(s)) => Distribution::Normal {
            sigma: joints(cfg, chain, s, "monte_carlo.sigma")?,
        },
        (DistributionName::Normal, None) => {
            return Err(
                cfg.error("monte_carlo: distribution normal needs `sigma:` (one per joint)")
            );
        }
        (_, Some(_)) => return Err(cfg.error("monte_carlo.sigma goes with `distribution: normal`")),
        (DistributionName::Uniform, None) => Distribution::Uniform,
        (DistributionName::Corners, None) => Distribution::Corners,
    };
    Ok(Some(YieldOptions {
        samples: m.samples,
        seed: m.seed,
        distribution,
    }))
}
