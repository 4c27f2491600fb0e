//! The flags shared by the commands: the chain, xacro args, tolerance, errors and dynamics
//! options, and how they become a chain and joint values.

use anyhow::{Context, Result};
use chainacc::Chain;
use chainacc::config::input;
use chainacc::tolerance::Method;
use chainacc::units::{AngleUnit, DisplayUnits, LengthUnit};
use chainacc::urdf::{ChainSpec, Description, XacroSettings, source};
use clap::{Args, ValueEnum};
use nalgebra::Vector3;
use std::path::PathBuf;

/// The args of a xacro description.
#[derive(Args)]
pub(crate) struct XacroArgs {
    /// Xacro args of a xacro file, NAME:=VALUE (e.g. ur_type:=ur5e name:=ur).
    #[arg(value_name = "NAME:=VALUE", value_parser = xacro_arg)]
    pub(crate) xacro_args: Vec<(String, String)>,
    /// The folder of ROS package NAME for xacro's $(find NAME) (repeatable); ROS_PACKAGE_PATH and
    /// AMENT_PREFIX_PATH are searched after these.
    #[arg(long = "package-path", value_name = "NAME=DIR", value_parser = package_path)]
    pub(crate) package_paths: Vec<(String, PathBuf)>,
}

pub(crate) fn xacro_arg(text: &str) -> std::result::Result<(String, String), String> {
    source::parse_xacro_arg(text).map_err(|e| e.to_string())
}

pub(crate) fn package_path(text: &str) -> std::result::Result<(String, PathBuf), String> {
    source::parse_package_path(text).map_err(|e| e.to_string())
}

impl XacroArgs {
    pub(crate) fn settings(&self) -> XacroSettings {
        XacroSettings {
            args: self.xacro_args.clone(),
            package_paths: self.package_paths.clone(),
            hermetic: false,
        }
    }

    /// Reads the description file, expanding xacro; the expander's warnings go to stderr.
    pub(crate) fn read(&self, path: &std::path::Path) -> Result<Description> {
        let description = Description::read(path, &self.settings())?;
        warn_all(&description.warnings);
        Ok(description)
    }
}

/// Prints the expander's warnings (`FILE:LINE: warning: ...`) on stderr.
pub(crate) fn warn_all(warnings: &[String]) {
    for w in warnings {
        eprintln!("chainacc: {w}");
    }
}

/// The limit flags of `tolerance` and `map`: the allowed tool errors and how they are shared.
#[derive(Args)]
pub(crate) struct LimitArgs {
    /// Allowed |dx|,|dy|,|dz| of the tool point (m, or with units such as 7.5mm).
    #[arg(
        long,
        allow_hyphen_values = true,
        required_unless_present = "allowed_rot"
    )]
    pub(crate) allowed: Option<String>,
    /// Allowed rotation errors |drx|,|dry|,|drz| of the tool frame about the base axes (rad; deg
    /// with --deg; or with units such as 0.05deg).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) allowed_rot: Option<String>,
    /// How the allowed error is shared among the joints.
    #[arg(long, value_enum, default_value_t = MethodArg::EqualErrors)]
    pub(crate) method: MethodArg,
    /// Per-joint scale factors for equal errors (needed when R and T joints mix).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) scale: Option<String>,
}

impl LimitArgs {
    /// The allowed errors (SI), the method and the per-joint scale factors the flags give; bare
    /// angles of `--allowed-rot` in `bare_angle`.
    pub(crate) fn resolve(
        &self,
        bare_angle: AngleUnit,
    ) -> Result<(chainacc::tolerance::Allowed, Method, Option<Vec<f64>>)> {
        let list =
            |t: &Option<String>, flag| t.as_deref().map(|a| input::list(a, flag)).transpose();
        let allowed = input::allowed_flags(
            list(&self.allowed, "--allowed")?.as_deref(),
            list(&self.allowed_rot, "--allowed-rot")?.as_deref(),
            bare_angle,
        )?;
        let scales = self
            .scale
            .as_deref()
            .map(|s| {
                s.split(',')
                    .map(|v| {
                        v.trim()
                            .parse::<f64>()
                            .with_context(|| format!("--scale: '{v}' is not a number"))
                    })
                    .collect::<Result<Vec<_>>>()
            })
            .transpose()?;
        Ok((allowed, Method::from(self.method), scales))
    }
}

#[derive(Args)]
pub(crate) struct ToleranceArgs {
    /// Tool point target x,y,z (m); the configuration comes from IK.
    #[arg(
        long,
        allow_hyphen_values = true,
        conflicts_with = "joints",
        required_unless_present = "joints"
    )]
    pub(crate) target: Option<String>,
    /// The configuration itself, instead of --target.
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) joints: Option<String>,
    #[command(flatten)]
    pub(crate) limits: LimitArgs,
    /// With --target: every IK branch.
    #[arg(long)]
    pub(crate) all: bool,
    /// With --target: starting configuration of IK.
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) seed: Option<String>,
    /// Also find the tolerances that really hold over the whole joint-error box (bisection on the
    /// worst case), beside the first-order ones.
    #[arg(long)]
    pub(crate) certify: bool,
}

#[derive(Args)]
pub(crate) struct DynamicsArgs {
    /// Joint values, comma-separated (rad and m; deg with --deg; or with units, e.g. 15deg).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) joints: String,
    /// Joint rates (rad/s and m/s; deg/s with --deg); default all zero.
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) vel: Option<String>,
    /// Joint accelerations (rad/s^2 and m/s^2; deg/s^2 with --deg); default all zero.
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) acc: Option<String>,
    /// Gravity gx,gy,gz in the base frame (m/s^2); default 0,0,-9.81.
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) gravity: Option<String>,
    /// A YAML file of parameter errors: inertial (`link3.mass: 1%`, `link3.com.x: 2 mm`,
    /// `link3.inertia.ixx: 0.001`) and geometric or joint ones (`joint2.q: 0.01 deg`,
    /// `joint2.origin.z: 0.5 mm`, `joint3.axis.kx: 0.001`): adds the torque errors they cause.
    #[arg(long)]
    pub(crate) params: Option<PathBuf>,
    /// Allowed torque errors T1,T2,.. one per joint: N m for revolute joints (`2.5Nm`, `2.5 N m`,
    /// `2.5N*m`, `2500mN m`), N for prismatic ones (`40N`, `40 N`, `500mN`), bare numbers SI:
    /// adds the allowed inertial-parameter errors by equal errors (the same relative error of
    /// every parameter) and by equal effects, over the inertial parameters of --params if given,
    /// else over every nonzero inertial parameter of the moving links.
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) allowed_torque: Option<String>,
}

#[derive(Args)]
pub(crate) struct ErrorsArgs {
    /// The configuration (rad and m; deg with --deg; or with units).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) joints: String,
    /// YAML file of parameter errors: `joint2.origin.z: 0.5 mm`, `joint1.q: {sigma: 0.01 deg}`.
    #[arg(long)]
    pub(crate) params: PathBuf,
    /// Allowed |dx|,|dy|,|dz| of the tool point (m, or with units): adds the allowed parameter
    /// errors and statistical tolerances.
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) allowed: Option<String>,
    /// Allowed rotation errors |drx|,|dry|,|drz| (rad; deg with --deg; or with units).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) allowed_rot: Option<String>,
    /// Probability of the statistical tolerances, all limited rows at once.
    #[arg(long, default_value_t = chainacc::analysis::geometric::DEFAULT_PROBABILITY)]
    pub(crate) probability: f64,
    /// Monte Carlo samples to check the statistical tolerances (0: no check).
    #[arg(long, default_value_t = 0)]
    pub(crate) samples: usize,
    /// A measured pose error dx,dy,dz[,drx,dry,drz] (m and rad, or with units) to explain by the
    /// minimum-norm parameter errors.
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) measured: Option<String>,
    /// Joint rates (rad/s and m/s, or with units like 10 deg/s): adds the velocity and
    /// acceleration errors (eq. 57), from the file's errors including `J.qd` and `J.qdd`.
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) vel: Option<String>,
    /// Joint accelerations (rad/s^2 and m/s^2, or with units; default 0 with --vel).
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) acc: Option<String>,
    /// Allowed velocity errors x,y,z[,rx,ry,rz] of the tool (m/s, rad/s, or with units): adds the
    /// allowed joint-rate errors, the file's other errors held.
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) allowed_vel: Option<String>,
    /// Allowed acceleration errors x,y,z[,rx,ry,rz] (m/s^2, rad/s^2, or with units): adds the
    /// allowed joint-acceleration errors.
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) allowed_acc: Option<String>,
}

#[derive(Clone, Copy, ValueEnum)]
pub(crate) enum ModelArg {
    Me,
    Gp,
    Dh,
    /// The inertial parameters (ten per body): which ones the joint torques can tell apart.
    Inertial,
}

#[derive(Args)]
pub(crate) struct ChainArgs {
    /// The URDF or xacro file.
    pub(crate) urdf: PathBuf,
    #[command(flatten)]
    pub(crate) xacro: XacroArgs,
    /// Base link (default: the root link).
    #[arg(long)]
    pub(crate) base: Option<String>,
    /// Tip link (default: the only leaf link).
    #[arg(long)]
    pub(crate) tip: Option<String>,
    /// Tool point x,y,z (m) or frame x,y,z,roll,pitch,yaw (m, rad; deg with --deg) in the tip frame.
    #[arg(long, allow_hyphen_values = true)]
    pub(crate) tool: Option<String>,
    /// Angles in degrees, in and out (default radians).
    #[arg(long)]
    pub(crate) deg: bool,
    /// Machine-readable JSON on stdout (SI units).
    #[arg(long)]
    pub(crate) json: bool,
}

#[derive(Clone, Copy, ValueEnum)]
pub(crate) enum MethodArg {
    EqualErrors,
    EqualEffects,
}

impl From<MethodArg> for Method {
    fn from(m: MethodArg) -> Self {
        match m {
            MethodArg::EqualErrors => Method::EqualErrors,
            MethodArg::EqualEffects => Method::EqualEffects,
        }
    }
}

impl ChainArgs {
    pub(crate) fn units(&self) -> DisplayUnits {
        DisplayUnits {
            angle: self.bare_angle(),
            length: LengthUnit::M,
        }
    }

    /// How bare angles are read and printed: degrees with `--deg`, else radians.
    pub(crate) fn bare_angle(&self) -> AngleUnit {
        if self.deg {
            AngleUnit::Deg
        } else {
            AngleUnit::Rad
        }
    }

    pub(crate) fn load(&self) -> Result<Chain> {
        self.load_from(&self.xacro.read(&self.urdf)?)
    }

    pub(crate) fn load_from(&self, description: &Description) -> Result<Chain> {
        let tool = match &self.tool {
            None => None,
            Some(t) => Some(input::tool_text(t, self.bare_angle(), "--tool")?),
        };
        let spec = ChainSpec {
            base: self.base.clone(),
            tip: self.tip.clone(),
            tool,
        };
        Ok(description.chain(&spec)?)
    }

    pub(crate) fn joints(&self, chain: &Chain, text: &str, flag: &str) -> Result<Vec<f64>> {
        let v = input::list(text, flag)?;
        Ok(input::joint_values(chain, &v, self.bare_angle(), flag)?)
    }
}

pub(crate) fn vec3(text: &str, flag: &str) -> Result<Vector3<f64>> {
    Ok(input::point(&input::list(text, flag)?, flag)?)
}

/// Prints a `--json` output, with its `schema_version`.
pub(crate) fn print_json(v: &serde_json::Value) -> Result<()> {
    let v = chainacc::report::with_schema_version(v.clone());
    outln!("{}", serde_json::to_string_pretty(&v)?);
    Ok(())
}
