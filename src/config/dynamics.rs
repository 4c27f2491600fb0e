//! The `dynamics:` section of a config: gravity and the parameter errors whose torque errors are
//! computed at every point and along every timed trajectory ([`crate::analysis::dynamic`]).
//!
//! ```yaml
//! dynamics:
//!   gravity: [0, 0, -9.81]          # m/s^2, base frame (default)
//!   errors:                         # optional: as a `chainacc dynamics --params` file
//!     link2.mass: 2%                # MD-type: L.mass, L.com.x|y|z, L.inertia.ixx..iyz
//!     joint2.origin.z: 0.2 mm       # geometric and joint: J.q, J.axis.*, J.origin.*, J.dh.*
//!   allowed_torque: [2 N m, 1 N m, 0.5 N m]   # optional: one per joint (N for a prismatic one)
//! ```
//!
//! With `allowed_torque`, every point also gets the allowed errors of the inertial parameters
//! (held still there) by equal errors and equal effects: over the MD-type parameters of `errors`
//! when it names some, else over every nonzero inertial parameter of the moving links
//! ([`crate::dynamics::allowed_inertial`], as `chainacc dynamics --allowed-torque`).

use super::LoadedConfig;
use crate::analysis::dynamic::DynamicsSettings;
use crate::error::Result;
use crate::model::Chain;
use serde::Deserialize;

/// The `dynamics:` section.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DynamicsConfig {
    /// Gravity gx, gy, gz in the base frame (m/s^2); default `[0, 0, -9.81]`.
    #[serde(default)]
    pub gravity: Option<[f64; 3]>,
    /// Parameter name to error, as in a `chainacc dynamics --params` file: MD-type
    /// (`link3.mass: 1%`, `link3.com.x: 2 mm`, `link3.inertia.ixx: 0.001`) and geometric or
    /// joint (`joint2.q: 0.01 deg`, `joint2.origin.z: 0.5 mm`) ones, signed or as bounds.
    #[serde(default)]
    pub errors: Option<serde_yaml::Mapping>,
    /// The allowed torque error of each joint (`N m`, `N` for a prismatic joint; bare numbers SI):
    /// the allowed inertial-parameter errors at every point.
    #[serde(default)]
    pub allowed_torque: Option<Vec<crate::units::Quantity>>,
}

/// The validated section: the dynamic model (the chain's inertials; a link without an inertial
/// on a moving body is an error naming it) and the errors.
///
/// # Errors
/// A body without inertials, a non-finite gravity, a bad parameter name or value (naming the
/// config, the section and the key).
pub(super) fn resolve(cfg: &LoadedConfig, chain: &Chain) -> Result<Option<DynamicsSettings>> {
    let Some(d) = &cfg.config.dynamics else {
        return Ok(None);
    };
    let section = |e: crate::Error| cfg.error(format!("dynamics: {e}"));
    let mut model = crate::dynamics::Model::new(chain).map_err(section)?;
    if let Some(g) = d.gravity {
        model = model
            .with_gravity(nalgebra::Vector3::from(g))
            .map_err(section)?;
    }
    let errors = match &d.errors {
        Some(m) if !m.is_empty() => Some(
            super::inertial_file::error_set_from_mapping(
                m,
                &cfg.name(),
                Some(&section_text(&cfg.text)),
                chain,
            )
            .map_err(|e| match e {
                crate::Error::Config { origin, message } => crate::Error::Config {
                    origin,
                    message: format!("dynamics.errors: {message}"),
                },
                e => cfg.error(format!("dynamics.errors: {e}")),
            })?,
        ),
        _ => None,
    };
    let allowed_torque = d
        .allowed_torque
        .as_ref()
        .map(|v| crate::config::input::allowed_efforts_of(chain, v, "dynamics.allowed_torque"))
        .transpose()
        .map_err(|e| cfg.error(e.to_string()))?;
    Ok(Some(DynamicsSettings {
        model,
        errors,
        allowed_torque,
    }))
}

/// `text` with every line outside the top-level `dynamics:` section blanked: the lines keep their
/// numbers, and a key of another section (`geometric_errors:` may name `joint2.origin.z` too) is
/// not taken for one of this section.
fn section_text(text: &str) -> String {
    let mut inside = false;
    text.lines()
        .map(|l| {
            let top = !l.starts_with([' ', '\t', '#']) && !l.trim().is_empty();
            if top {
                inside = l.starts_with("dynamics:");
            }
            if inside { l } else { "" }
        })
        .collect::<Vec<_>>()
        .join("\n")
}
