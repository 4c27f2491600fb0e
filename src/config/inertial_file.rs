//! The files of dynamic errors, read at the entry: MD-type errors (`link3.mass: 1%`,
//! [`errors_from_yaml`]) and MD-type and geometric errors in one mapping (a config's `dynamics:
//! errors:` or a `--params` file, [`error_set_from_yaml`]), handed to [`crate::dynamics`] as
//! validated, SI-unit [`InertialError`]s and [`ErrorSet`]s. The names and values are those of
//! [`crate::dynamics::parameters`]; the geometric entries go through
//! [`super::params_file`].

use super::params_file::{from_mapping, line_of};
use crate::dynamics::error_set::{ErrorSet, is_inertial_name};
use crate::dynamics::parameters::{ErrorValue, InertialError, InertialParameter};
use crate::error::{Error, Result};
use crate::errors::ErrorModel;
use crate::errors::params::ParameterSet;
use crate::model::Chain;
use serde_yaml::{Mapping, Value};

/// The errors of a YAML mapping from parameter name to error (`link3.mass: 1%`), read from
/// `text`; `origin` (the file name) starts every message.
///
/// # Errors
/// [`Error::Config`] naming the file and the key: not a mapping, a key that is not a parameter
/// (with "did you mean"), a value that is not a number or a string with a unit.
///
/// # Example
/// ```
/// use chainacc::{config::inertial_file::errors_from_yaml, urdf};
/// let chain = urdf::load_chain("robots/puma560.urdf", &Default::default()).unwrap();
/// let e = errors_from_yaml("link2.mass: 1%\nlink3.com.x: -2 mm\n", "errors.yaml", &chain).unwrap();
/// approx::assert_relative_eq!(e[0].value, 0.174);
/// approx::assert_relative_eq!(e[1].value, -0.002);
/// ```
pub fn errors_from_yaml(text: &str, origin: &str, chain: &Chain) -> Result<Vec<InertialError>> {
    let config = |message: String| Error::Config {
        origin: origin.to_string(),
        message,
    };
    let value: Value = serde_yaml::from_str(text).map_err(|e| config(e.to_string()))?;
    let Value::Mapping(map) = value else {
        return Err(config(
            "expected a mapping from parameter name to error, like `link3.mass: 1%`".into(),
        ));
    };
    errors_located(&map, origin, Some(text), chain)
}

/// The errors of a YAML mapping from parameter name to error (`link3.mass: 1%`), as
/// [`errors_from_yaml`] reads them once parsed: the Python bindings' dicts come this way.
///
/// # Errors
/// As [`errors_from_yaml`], every message starting with `origin`.
///
/// # Example
/// ```
/// use chainacc::{config::inertial_file::errors_from_mapping, urdf};
/// let chain = urdf::load_chain("robots/puma560.urdf", &Default::default()).unwrap();
/// let mut m = serde_yaml::Mapping::new();
/// m.insert("link2.mass".into(), "1%".into());
/// let e = errors_from_mapping(&m, "params", &chain).unwrap();
/// approx::assert_relative_eq!(e[0].value, 0.174);
/// ```
pub fn errors_from_mapping(
    map: &Mapping,
    origin: &str,
    chain: &Chain,
) -> Result<Vec<InertialError>> {
    errors_located(map, origin, None, chain)
}

/// [`errors_from_mapping`]; with the mapping's `text`, a message about a key starts with
/// `origin:line` (the key's line).
pub(crate) fn errors_located(
    map: &Mapping,
    origin: &str,
    text: Option<&str>,
    chain: &Chain,
) -> Result<Vec<InertialError>> {
    let config = |message: String| Error::Config {
        origin: origin.to_string(),
        message,
    };
    // A message about key `name`, at its line when `text` holds it.
    let at = |name: &str, message: String| Error::Config {
        origin: match text.and_then(|t| line_of(t, name)) {
            Some(l) => format!("{origin}:{l}"),
            None => origin.to_string(),
        },
        message,
    };
    if map.is_empty() {
        return Err(config(
            "no parameters: give at least one, like `link3.mass: 1%`".into(),
        ));
    }
    let mut out = Vec::with_capacity(map.len());
    for (k, v) in map {
        let Some(name) = k.as_str() else {
            return Err(config(format!("key {k:?} is not a parameter name")));
        };
        let parameter =
            InertialParameter::parse(chain, name).map_err(|e| at(name, e.to_string()))?;
        let value = match v {
            Value::Number(n) => n.to_string(),
            Value::String(s) => s.clone(),
            _ => {
                return Err(at(
                    name,
                    format!("{name}: expected a number or a string such as \"1%\" or \"2 mm\""),
                ));
            }
        };
        let q = parameter.quantity;
        let e = ErrorValue::parse(&value, q, name)
            .and_then(|e| e.absolute(parameter.nominal(chain), q.unit(), name))
            .map_err(|e| at(name, e.to_string()))?;
        out.push(InertialError {
            parameter,
            value: e,
        });
    }
    Ok(out)
}

/// [`errors_from_yaml`] of a file.
pub fn read_errors_file(path: &std::path::Path, chain: &Chain) -> Result<Vec<InertialError>> {
    let text = crate::error::read_text(path)?;
    errors_from_yaml(&text, &path.display().to_string(), chain)
}

/// The MD-type and geometric errors ([`ErrorSet`]) of a YAML mapping `text` (a `--params`
/// file); `origin` names it in messages.
///
/// # Errors
/// [`Error::Config`] naming the file and the key: not a mapping, empty, an unknown name (with
/// "did you mean"), a bad value, a standard deviation (`{sigma: ..}`: torque errors take
/// signed errors or bounds).
///
/// # Example
/// ```
/// use chainacc::{config::inertial_file::error_set_from_yaml, urdf};
/// let chain = urdf::load_chain("robots/puma560.urdf", &Default::default()).unwrap();
/// let e = error_set_from_yaml("link2.mass: 1%\njoint2.origin.z: 0.5 mm\n", "e.yaml", &chain).unwrap();
/// assert_eq!(e.names(), ["link2.mass", "joint2.origin.z"]);
/// ```
pub fn error_set_from_yaml(text: &str, origin: &str, chain: &Chain) -> Result<ErrorSet> {
    let config = |message: String| Error::Config {
        origin: origin.to_string(),
        message,
    };
    let value: Value = serde_yaml::from_str(text).map_err(|e| config(e.to_string()))?;
    let Value::Mapping(map) = value else {
        return Err(config(
            "expected a mapping from parameter name to error, like `link3.mass: 1%` or \
             `joint2.origin.z: 0.5 mm`"
                .into(),
        ));
    };
    if map.is_empty() {
        return Err(config(
            "no parameters: give at least one, like `link3.mass: 1%`".into(),
        ));
    }
    error_set_from_mapping(&map, origin, Some(text), chain)
}

/// [`error_set_from_yaml`] of a file.
///
/// # Errors
/// [`Error::Io`] for a file that cannot be read; as [`error_set_from_yaml`].
pub fn read_error_set(path: &std::path::Path, chain: &Chain) -> Result<ErrorSet> {
    let text = crate::error::read_text(path)?;
    error_set_from_yaml(&text, &path.display().to_string(), chain)
}

/// The errors of a parsed mapping (maybe empty); `text`, when given, locates a key's line.
///
/// # Errors
/// As [`error_set_from_yaml`].
pub fn error_set_from_mapping(
    map: &Mapping,
    origin: &str,
    text: Option<&str>,
    chain: &Chain,
) -> Result<ErrorSet> {
    let model = ErrorModel::new(chain)?;
    // MD-type: an inertial suffix, or a name the geometric catalogue does not know that
    // starts with a link's name (so a misspelled `link3.mas` gets the inertial "did you mean").
    let inertial = |name: &str| {
        let link = name.split('.').next().unwrap_or("");
        is_inertial_name(name)
            || (model.catalogue().index(name).is_err()
                && chain.links().iter().any(|l| l.name == link))
    };
    let (mut md, mut geo) = (Mapping::new(), Mapping::new());
    for (k, v) in map {
        let is_md = k.as_str().is_some_and(inertial);
        if is_md { &mut md } else { &mut geo }.insert(k.clone(), v.clone());
    }
    // `origin:line` of a key, when `text` holds it.
    let at = |key: &str| match text.and_then(|t| line_of(t, key)) {
        Some(l) => format!("{origin}:{l}"),
        None => origin.to_string(),
    };
    let inertial = if md.is_empty() {
        Vec::new()
    } else {
        errors_located(&md, origin, text, chain)?
    };
    let geometric = if geo.is_empty() {
        ParameterSet::with_values(model.catalogue(), Vec::new(), Vec::new())?
    } else {
        from_mapping(model.catalogue(), &geo, origin, text)?
    };
    if let Some(k) = geometric.sigmas.iter().position(Option::is_some) {
        let name = &model.catalogue().get(geometric.indices[k]).name;
        return Err(Error::Config {
            origin: at(name),
            message: format!(
                "{name}: torque errors take a signed error or a bound (like 0.5 mm), not a \
                 standard deviation"
            ),
        });
    }
    Ok(ErrorSet {
        inertial,
        model,
        geometric,
    })
}
