//! The single commands: `info`, `errors`, `identify`, `fk`, `ik`, `tolerance`, `dynamics`.

use super::args::*;
use anyhow::{Context, Result, bail};
use chainacc::analysis;
use chainacc::analysis::geometric::{GeometricOptions, geometric_at};
use chainacc::config::input;
use chainacc::errors::{ErrorModel, ErrorType};
use chainacc::kinematics::fk;
use chainacc::kinematics::ik::{self, IkOptions, Target};
use chainacc::report::errors as errors_report;
use chainacc::report::{self, commands};
use nalgebra::Vector3;

pub(crate) fn info(args: &ChainArgs, dh: bool) -> Result<()> {
    let chain = args.load()?;
    if args.json {
        let mut v = commands::chain_json(&chain);
        if dh {
            v["dh"] = errors_report::dh_json(&chain);
        }
        return print_json(&v);
    }
    out!("{}", commands::chain_text(&chain, &args.units()));
    if dh {
        out!("{}", errors_report::dh_text(&chain, args.deg));
    }
    Ok(())
}

pub(crate) fn errors_cmd(args: &ChainArgs, e: &ErrorsArgs) -> Result<()> {
    let chain = args.load()?;
    let model = ErrorModel::new(&chain)?;
    let q = args.joints(&chain, &e.joints, "--joints")?;
    let (set, rates) =
        chainacc::config::params_file::load_with_rates(&chain, model.catalogue(), &e.params)?;
    let lists = |t: &Option<String>, flag| t.as_deref().map(|a| input::list(a, flag)).transpose();
    let (position, rotation) = (
        lists(&e.allowed, "--allowed")?,
        lists(&e.allowed_rot, "--allowed-rot")?,
    );
    let allowed = if position.is_some() || rotation.is_some() {
        Some(input::allowed_flags(
            position.as_deref(),
            rotation.as_deref(),
            args.bare_angle(),
        )?)
    } else {
        None
    };
    let measured = match &e.measured {
        Some(m) => Some(input::pose_error(
            &input::list(m, "--measured")?,
            args.bare_angle(),
            "--measured",
        )?),
        None => None,
    };
    let opts = GeometricOptions {
        allowed,
        probability: e.probability,
        samples: e.samples,
        seed: 1,
        measured,
    };
    let motion = super::motion_cmd::motion_errors(&chain, &model, &set, &rates, &q, e)?;
    if set.is_empty() {
        // Only rate errors: the pose is exact.
        let m = motion.ok_or_else(|| {
            chainacc::Error::InvalidInput(
                "--params: the file holds only joint-rate errors (J.qd, J.qdd); give --vel".into(),
            )
        })?;
        return super::motion_cmd::print(&chain, args, None, &m);
    }
    let g = geometric_at(&model, &set, &q, &opts)?;
    if let Some(m) = motion {
        return super::motion_cmd::print(&chain, args, Some(&g), &m);
    }
    if args.json {
        return print_json(&errors_report::errors_json(&chain, &g));
    }
    let u = errors_report::ErrorUnits { deg: args.deg };
    out!("{}", errors_report::errors_text(&chain, u, &g));
    Ok(())
}

pub(crate) fn identify_cmd(
    args: &ChainArgs,
    model: ModelArg,
    samples: usize,
    seed: u64,
) -> Result<()> {
    let chain = args.load()?;
    let (kind, name) = match model {
        ModelArg::Me => (ErrorType::Me, "ME (screw axes)"),
        ModelArg::Gp => (ErrorType::Gp, "GP (joint origins and tool)"),
        ModelArg::Dh => (ErrorType::Dh, "DH (modified DH and tool)"),
        ModelArg::Inertial => return identify_inertial(args, &chain, samples, seed),
    };
    let m = ErrorModel::new(&chain)?;
    let id = chainacc::errors::identify::identify_model(&m, kind, samples, seed)?;
    if args.json {
        return print_json(&errors_report::identify_json(
            &chain,
            kind.name(),
            seed,
            &id,
        ));
    }
    out!("{}", errors_report::identify_text(&chain, name, seed, &id));
    Ok(())
}

/// `chainacc identify URDF --model inertial`: the base inertial parameters (item 3 of the
/// dynamics issue), from the regressor stacked over `samples` random states.
fn identify_inertial(
    args: &ChainArgs,
    chain: &chainacc::Chain,
    samples: usize,
    seed: u64,
) -> Result<()> {
    use chainacc::dynamics::{self, identify};
    let model = dynamics::Model::new(chain).with_context(|| args.urdf.display().to_string())?;
    let opts = identify::IdentifyOptions {
        samples,
        seed,
        ..Default::default()
    };
    let ids = identify::base_parameters(chain, &model, &opts)?;
    if args.json {
        let mut v = serde_json::to_value(&ids)?;
        v["robot"] = chain.robot_name().into();
        v["model"] = "inertial".into();
        v["seed"] = seed.into();
        return print_json(&v);
    }
    out!("{}", report::dynamics::base_parameters_text(&ids));
    Ok(())
}

pub(crate) fn fk_cmd(args: &ChainArgs, joints: &str) -> Result<()> {
    let chain = args.load()?;
    let q = args.joints(&chain, joints, "--joints")?;
    let t = fk::tool_pose(&chain, &q);
    if args.json {
        return print_json(&commands::pose_json(&q, &t));
    }
    out!(
        "{}",
        commands::pose_text("tool pose in the base frame", &t, &args.units())
    );
    Ok(())
}

pub(crate) fn ik_target(args: &ChainArgs, target: &str, rpy: Option<&str>) -> Result<Target> {
    let p = vec3(target, "--target")?;
    Ok(match rpy {
        None => Target::Position(p),
        Some(r) => {
            let v = input::list(r, "--rpy")?;
            if v.len() != 3 {
                bail!("--rpy takes roll,pitch,yaw, got {} values", v.len());
            }
            let a = input::angles(
                &[v[0].clone(), v[1].clone(), v[2].clone()],
                args.bare_angle(),
                "--rpy",
            )?;
            Target::Pose(chainacc::screw::pose_from_xyz_rpy([p.x, p.y, p.z], a))
        }
    })
}

pub(crate) fn ik_cmd(
    args: &ChainArgs,
    target: &str,
    rpy: Option<&str>,
    all: bool,
    seed: Option<&str>,
) -> Result<()> {
    let chain = args.load()?;
    let t = ik_target(args, target, rpy)?;
    let opts = IkOptions::default();
    let seed = seed.map(|s| args.joints(&chain, s, "--seed")).transpose()?;
    let sols = if all {
        ik::solve_all(&chain, &t, &opts)?
    } else {
        vec![ik::solve_or_search(&chain, &t, seed.as_deref(), &opts)?]
    };
    if args.json {
        return print_json(&commands::ik_json(&chain, &t, &sols, all));
    }
    out!(
        "{}",
        commands::ik_text(&chain, &args.units(), &t, &sols, all)
    );
    Ok(())
}

pub(crate) fn tolerance_cmd(args: &ChainArgs, t: &ToleranceArgs) -> Result<()> {
    let (target, joints, all, seed) = (
        t.target.as_deref(),
        t.joints.as_deref(),
        t.all,
        t.seed.as_deref(),
    );
    let chain = args.load()?;
    let (allowed, method, scales) = t.limits.resolve(args.bare_angle())?;
    for w in analysis::settings::unit_warnings(&chain, &allowed) {
        eprintln!("chainacc: warning: {w}");
    }
    let opts = IkOptions {
        max_distance: ik::distance_for_allowed(allowed.smallest_position()),
        ..IkOptions::default()
    };
    let given;
    let branches;
    let configs = match (target, joints) {
        (_, Some(j)) => {
            if all {
                bail!("--all goes with --target (every IK branch), not with --joints");
            }
            given = ik::IkSolution::given(&chain, args.joints(&chain, j, "--joints")?);
            commands::Configurations::Given(&given)
        }
        (Some(t), None) => {
            let t = Target::Position(vec3(t, "--target")?);
            let seed = seed.map(|s| args.joints(&chain, s, "--seed")).transpose()?;
            branches = analysis::branches::at_target(&chain, &t, seed.as_deref(), all, &opts)?;
            commands::Configurations::Target {
                branches: &branches,
                every: all,
                seeded: seed.is_some(),
            }
        }
        (None, None) => bail!("give --target x,y,z or --joints"),
    };
    let results = configs
        .list()
        .into_iter()
        .map(|(_, c)| {
            analysis::method_result(&chain, &c.q, &allowed, method, scales.as_deref(), t.certify)
        })
        .collect::<chainacc::Result<Vec<_>>>()?;
    if args.json {
        return print_json(&commands::tolerance_json(
            &chain, method, &configs, &results,
        ));
    }
    out!(
        "{}",
        commands::tolerance_text(&chain, &args.units(), &allowed, method, &configs, &results)
    );
    Ok(())
}

pub(crate) fn dynamics_cmd(args: &ChainArgs, d: &DynamicsArgs) -> Result<()> {
    use chainacc::dynamics::{self, error_set};
    let chain = args.load()?;
    let n = chain.dof();
    let q = args.joints(&chain, &d.joints, "--joints")?;
    let rates = |text: &Option<String>, flag: &str| match text {
        Some(t) => args.joints(&chain, t, flag),
        None => Ok(vec![0.0; n]),
    };
    let (qd, qdd) = (rates(&d.vel, "--vel")?, rates(&d.acc, "--acc")?);
    let mut model =
        dynamics::Model::new(&chain).with_context(|| args.urdf.display().to_string())?;
    if let Some(g) = &d.gravity {
        let v: Vec<f64> = g
            .split(',')
            .map(|x| {
                x.trim()
                    .parse::<f64>()
                    .with_context(|| format!("--gravity: '{x}' is not a number (m/s^2)"))
            })
            .collect::<Result<_>>()?;
        if v.len() != 3 {
            bail!(
                "--gravity takes gx,gy,gz (m/s^2, base frame), got {} values",
                v.len()
            );
        }
        model = model.with_gravity(Vector3::new(v[0], v[1], v[2]))?;
    }
    let mut ws = dynamics::Workspace::new(&model);
    let terms = dynamics::terms(&model, &mut ws, &q, &qd, &qdd)?;
    let allowed = d
        .allowed_torque
        .as_deref()
        .map(|t| super::dynamics_inverse::parse_allowed_torque(t, &chain))
        .transpose()?;
    let state = [q.as_slice(), qd.as_slice(), qdd.as_slice()];
    let set = d
        .params
        .as_ref()
        .map(|p| chainacc::config::inertial_file::read_error_set(p, &chain))
        .transpose()?;
    let errors = match &set {
        None => None,
        Some(e) => Some(error_set::torque_errors(&chain, &model, &mut ws, state, e)?),
    };
    let inverse = match &allowed {
        None => None,
        Some(a) => Some(super::dynamics_inverse::allowed_inertial(
            &chain,
            &model,
            &mut ws,
            state,
            a,
            set.as_ref(),
        )?),
    };
    if args.json {
        let mut v = report::dynamics::dynamics_json(&chain, &terms, errors.as_ref());
        if let Some(r) = &inverse {
            v["allowed_inertial_errors"] = report::dynamics::allowed_inertial_report_json(r);
        }
        return print_json(&v);
    }
    out!(
        "{}",
        report::dynamics::dynamics_text(&chain, &args.units(), &terms, errors.as_ref())
    );
    if let Some(r) = &inverse {
        out!(
            "{}",
            report::dynamics::allowed_inertial_report_text(&chain, r)
        );
    }
    Ok(())
}
