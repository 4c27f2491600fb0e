//! The YAML config of `chainacc analyze`: the robot, display units, allowed errors, points and
//! trajectories.
//!
//! Unknown keys are rejected; syntax and type errors carry the file's line and column. Numbers
//! are SI (m, rad) unless written with a unit, e.g. `"7.5 mm"` or `"15 deg"` (see
//! [`crate::units::Quantity`]). The URDF path is relative to the config file. See `configs/rrr.yaml`
//! for a commented example and the guide's config chapter (`docs/src/config.md`) for every key.
//!
//! - [`schema`]: the sections and keys.
//! - `resolve`: the config turned into the chain and one validated, SI-unit
//!   [`crate::analysis::Settings`] ([`LoadedConfig::resolve`]).
//! - [`input`]: the parser of quantities the config and the command line share.
//! - [`init`]: a commented starter config for a URDF (`chainacc init`).
//! - [`params_file`]: parameter files and the `geometric_errors:` section (geometric, joint and
//!   rate errors), read into validated SI values for [`crate::errors`].
//! - [`inertial_file`]: MD-type and mixed error files and the `dynamics: errors:` section, read
//!   into validated SI values for [`crate::dynamics`].

use crate::analysis::{Analysis, Settings};
use crate::error::{Error, Result};
use crate::model::Chain;
use crate::tolerance::Allowed;
use crate::units::AngleUnit;

pub mod dynamics;
pub mod inertial_file;
pub mod init;
pub mod input;
pub mod params_file;
pub mod rates_input;
mod resolve;
pub mod schema;

pub use schema::*;
use std::path::{Path, PathBuf};

/// Where a config's text came from: a file, or the copy built into the binary.
#[derive(Debug, Clone)]
pub enum Source {
    /// A file on disk; the URDF path is resolved against its folder.
    File(PathBuf),
    /// The bundled R-R-R config with its URDF, embedded in the binary.
    Bundled,
}

/// The bundled default config (`configs/rrr.yaml`).
pub const BUNDLED_CONFIG: &str = include_str!("../../configs/rrr.yaml");
/// The bundled R-R-R robot (`robots/rrr.urdf`).
pub const BUNDLED_URDF: &str = include_str!("../../robots/rrr.urdf");
/// The name under which the bundled config reports errors.
pub const BUNDLED_NAME: &str = "configs/rrr.yaml (bundled)";

/// A parsed config with its origin.
#[derive(Debug, Clone)]
pub struct LoadedConfig {
    /// The parsed keys.
    pub config: Config,
    /// Where it came from.
    pub source: Source,
    /// The config text as read (echoed in reports).
    pub text: String,
}

impl LoadedConfig {
    /// Reads and parses a config file.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let text = crate::error::read_text(path)?;
        Self::parse(text, Source::File(path.to_path_buf()))
    }

    /// The bundled R-R-R config.
    pub fn bundled() -> Result<Self> {
        Self::parse(BUNDLED_CONFIG.to_string(), Source::Bundled)
    }

    /// Parses config text.
    ///
    /// # Errors
    /// [`Error::Config`] for an empty text, a YAML syntax or type error, or an unknown key; the
    /// message starts with the config's name, line and column.
    ///
    /// # Example
    /// The URDF path is resolved against the folder of the config's path:
    /// ```
    /// use chainacc::config::{LoadedConfig, Source};
    /// let yaml = "robot: { urdf: ../robots/rrr.urdf }\nallowed: { x: 7.5 mm, y: 7.5 mm, z: 12.5 mm }\n";
    /// let cfg = LoadedConfig::parse(yaml.into(), Source::File("configs/x.yaml".into())).unwrap();
    /// approx::assert_relative_eq!(cfg.allowed().unwrap().values()[2], 0.0125);
    /// assert_eq!(cfg.load_chain().unwrap().dof(), 3);
    /// // Unknown keys are rejected, with the line and column and a hint.
    /// let err = LoadedConfig::parse("robt: {}\n".into(), Source::File("configs/x.yaml".into())).unwrap_err();
    /// assert!(err.to_string().starts_with("configs/x.yaml:1:1: unknown field `robt`"));
    /// assert!(err.to_string().ends_with("did you mean `robot`?"));
    /// ```
    pub fn parse(text: String, source: Source) -> Result<Self> {
        let name = source_name(&source);
        if text.trim().is_empty() {
            return Err(Error::Config {
                origin: name,
                message: "the config is empty; see configs/rrr.yaml for an example".into(),
            });
        }
        if let Some(message) = not_yaml(&text, &source) {
            return Err(Error::Config {
                origin: name,
                message,
            });
        }
        let config: Config = serde_yaml::from_str(&text).map_err(|e| {
            let origin = match e.location() {
                Some(l) => format!("{name}:{}:{}", l.line(), l.column()),
                None => name.clone(),
            };
            let mut message = strip_location(&e.to_string());
            if let Some(hint) = crate::suggest::for_serde_message(&message) {
                message = format!("{message}; {hint}");
            }
            Error::Config { origin, message }
        })?;
        Ok(Self {
            config,
            source,
            text,
        })
    }

    /// The name of the config in messages.
    pub fn name(&self) -> String {
        source_name(&self.source)
    }

    /// An error about a key of this config.
    pub fn error(&self, message: impl Into<String>) -> Error {
        Error::Config {
            origin: self.name(),
            message: message.into(),
        }
    }

    /// Loads the chain the `robot:` section names.
    ///
    /// # Errors
    /// [`Error::Config`] for a tool with bad units or a URDF file that does not exist; any error of
    /// [`crate::urdf::load_chain`].
    ///
    /// # Example
    /// ```
    /// use chainacc::config::{LoadedConfig, Source};
    /// let chain = LoadedConfig::bundled().unwrap().load_chain().unwrap();
    /// assert_eq!((chain.tip_link(), chain.type_string().as_str()), ("link3", "R-R-R"));
    /// // The config's tool point P at q = 0.
    /// approx::assert_relative_eq!(chain.home().translation.vector, nalgebra::Vector3::new(0.15, 1.6, 1.4), epsilon = 1e-12);
    /// let yaml = "robot: { urdf: missing.urdf }\nallowed: { x: 0.01, y: 0.01, z: 0.01 }\n";
    /// let cfg = LoadedConfig::parse(yaml.into(), Source::File("configs/x.yaml".into())).unwrap();
    /// assert!(cfg.load_chain().unwrap_err().to_string().contains("'missing.urdf' does not exist"));
    /// ```
    pub fn load_chain(&self) -> Result<Chain> {
        let r = &self.config.robot;
        let tool = match &r.tool {
            None => None,
            Some(t) => Some(
                input::tool(&t.xyz, t.rpy.as_ref(), AngleUnit::Rad, "robot.tool")
                    .map_err(|e| self.error(e.to_string()))?,
            ),
        };
        let spec = crate::urdf::ChainSpec {
            base: r.base.clone(),
            tip: r.tip.clone(),
            tool,
        };
        match &self.source {
            Source::Bundled => {
                crate::urdf::chain_from_str(BUNDLED_URDF, "robots/rrr.urdf (bundled)", &spec)
            }
            Source::File(p) => {
                let dir = p.parent().unwrap_or(Path::new("."));
                let urdf = dir.join(&r.urdf);
                if !urdf.exists() {
                    return Err(self.error(format!(
                        "robot.urdf: '{}' does not exist (resolved against the config's folder as {})",
                        r.urdf,
                        urdf.display()
                    )));
                }
                let description = crate::urdf::Description::read(urdf, &self.xacro_settings(dir)?)?;
                description.chain(&spec)
            }
        }
    }

    /// How the `robot.urdf` file is expanded when it is xacro: `robot.xacro_args`, and
    /// `robot.package_paths` resolved against the config's folder `dir`.
    ///
    /// # Errors
    /// [`Error::Config`] for a package folder that does not exist.
    fn xacro_settings(&self, dir: &Path) -> Result<crate::urdf::XacroSettings> {
        let r = &self.config.robot;
        let mut package_paths = Vec::new();
        for (name, rel) in &r.package_paths {
            let path = dir.join(rel);
            if !path.is_dir() {
                return Err(self.error(format!(
                    "robot.package_paths.{name}: '{rel}' is not a folder (resolved against the \
                     config's folder as {})",
                    path.display()
                )));
            }
            package_paths.push((name.clone(), path));
        }
        Ok(crate::urdf::XacroSettings {
            args: r
                .xacro_args
                .iter()
                .map(|(k, v)| (k.clone(), v.to_string()))
                .collect(),
            package_paths,
            hermetic: false,
        })
    }

    /// The allowed errors (m, rad).
    ///
    /// # Errors
    /// [`Error::Config`] for no row, a quantity of the wrong dimension, or a value that is not
    /// positive.
    pub fn allowed(&self) -> Result<Allowed> {
        input::allowed(&self.config.allowed.rows(), AngleUnit::Rad, "allowed")
            .map_err(|e| self.error(e.to_string()))
    }

    /// The chain and the validated, SI-unit settings of the analysis.
    ///
    /// # Errors
    /// [`Error::Config`] naming the key at fault, or the URDF's own errors.
    pub fn resolve(&self) -> Result<(Chain, Settings)> {
        let chain = self.load_chain()?;
        let settings = resolve::settings(self, &chain)?;
        settings
            .check(&chain)
            .map_err(|e| self.error(e.to_string()))?;
        Ok((chain, settings))
    }

    /// Resolves the config and runs the analysis ([`crate::analysis::run`]).
    ///
    /// # Errors
    /// As [`LoadedConfig::resolve`], and the analysis' errors, prefixed with the config's name.
    ///
    /// # Example
    /// ```
    /// let cfg = chainacc::config::LoadedConfig::bundled().unwrap();
    /// let a = cfg.analyze().unwrap();
    /// assert_eq!(a.points[0].branches.len(), 4);
    /// ```
    pub fn analyze(&self) -> Result<Analysis> {
        let (chain, settings) = self.resolve()?;
        crate::analysis::run(&chain, &settings).map_err(|e| self.error(e.to_string()))
    }
}

/// What to say when the text is XML rather than a YAML config (a URDF given to `analyze`).
fn not_yaml(text: &str, source: &Source) -> Option<String> {
    let t = text.trim_start_matches('\u{feff}').trim_start();
    if !t.starts_with('<') {
        return None;
    }
    let path = match source {
        Source::File(p) => p.display().to_string(),
        Source::Bundled => "robot.urdf".into(),
    };
    let stem = match source {
        Source::File(p) => p.file_stem().map(|s| s.to_string_lossy().into_owned()),
        Source::Bundled => None,
    };
    let yaml = format!("{}.yaml", stem.as_deref().unwrap_or("robot"));
    Some(if t.contains("<robot") {
        format!(
            "this is a URDF, not a YAML config; write a config for it with \
             `chainacc init {path} > {yaml}`, then run `chainacc analyze {yaml}`"
        )
    } else {
        "this is XML, not a YAML config; see configs/rrr.yaml for an example (a URDF goes \
         under `robot: { urdf: ... }`, or through `chainacc init`)"
            .into()
    })
}

fn source_name(source: &Source) -> String {
    match source {
        Source::File(p) => p.display().to_string(),
        Source::Bundled => BUNDLED_NAME.to_string(),
    }
}

/// serde_yaml appends " at line L column C"; the location goes in front instead.
fn strip_location(msg: &str) -> String {
    let one = crate::error::collapse_whitespace(msg);
    match one.rfind(" at line ") {
        Some(i) => one[..i].to_string(),
        None => one,
    }
}
