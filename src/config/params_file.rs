//! Parameter files and the config's `geometric_errors:` section: a YAML mapping from parameter
//! name to its error, read here at the entry and handed to [`crate::errors`] as a validated,
//! SI-unit [`ParameterSet`] (and [`RateErrors`]).
//!
//! ```yaml
//! joint2.origin.z: 0.5 mm              # a signed value (bare numbers are SI: m, rad)
//! joint3.axis.kx: 0.2 mrad             # a direction change accepts angle units (or a bare number)
//! joint1.q: { sigma: 0.01 deg }        # a standard deviation
//! tool.z: { value: -0.1 mm, sigma: 0.05 mm }
//! ```
//!
//! A signed value is used as given by the linear, second-order and exact models and as a bound by
//! the worst case; a standard deviation by the statistical figures. Entries keep the file's
//! order.
//!
//! Beside them a file may give joint-rate and joint-acceleration errors, `J.qd` (rad/s or m/s)
//! and `J.qdd` (rad/s^2 or m/s^2) for a joint `J` of the chain
//! ([`crate::errors::rate_file::rate_parameter`]; [`parse_with_rates`], [`load_with_rates`]):
//!
//! ```yaml
//! joint2.origin.z: 0.5 mm
//! joint1.qd: 0.01 deg/s        # a bare number is SI (rad/s, or m/s for a prismatic joint)
//! joint1.qdd: 0.1 deg/s^2
//! ```
//!
//! Like every other value, a rate error is signed: the linear and exact models use it as given,
//! the worst case as a bound.

use crate::error::{Error, Result};
use crate::errors::motion::RateErrors;
use crate::errors::params::{Catalogue, ParamUnit, ParameterSet};
use crate::errors::rate_file::{Order, rate_parameter};
use crate::model::Chain;
use crate::units::{Dimension, Quantity};
use serde_yaml::{Mapping, Value};

/// Reads a parameter file.
///
/// # Errors
/// [`Error::Io`] for a file that cannot be read, [`Error::Config`] (naming the file, and the line
/// where it is known) for text that is not YAML, not a mapping, or holds an unknown name (with a
/// "did you mean"), a value of the wrong unit, or a bad `sigma`.
pub fn load(cat: &Catalogue, path: &std::path::Path) -> Result<ParameterSet> {
    let text = crate::error::read_text(path)?;
    parse(cat, &text, &path.display().to_string())
}

/// Parses the text of a parameter file; `origin` names it in messages.
///
/// # Example
/// ```
/// use chainacc::{config::params_file as file, errors::Catalogue, urdf};
/// let chain = urdf::load_chain("robots/rrr.urdf", &Default::default()).unwrap();
/// let cat = Catalogue::new(&chain).unwrap();
/// let set = file::parse(&cat, "joint2.origin.z: 0.5 mm\njoint1.q: {sigma: 0.01 deg}\n", "p.yaml").unwrap();
/// assert_eq!(set.values, [0.0005, 0.0]);
/// let err = file::parse(&cat, "joint2.orgin.z: 0.5 mm\n", "p.yaml").unwrap_err();
/// assert_eq!(err.to_string(), "p.yaml:1: unknown error parameter 'joint2.orgin.z'; did you mean 'joint2.origin.z'?");
/// ```
pub fn parse(cat: &Catalogue, text: &str, origin: &str) -> Result<ParameterSet> {
    let value: Value = serde_yaml::from_str(text).map_err(|e| {
        let at = match e.location() {
            Some(l) => format!("{origin}:{}:{}", l.line(), l.column()),
            None => origin.to_string(),
        };
        let msg = e.to_string();
        let msg = msg.split(" at line ").next().unwrap_or(&msg).to_string();
        Error::Config {
            origin: at,
            message: format!("not YAML: {msg}"),
        }
    })?;
    match value {
        Value::Mapping(m) => from_mapping(cat, &m, origin, Some(text)),
        Value::Null => Err(Error::Config {
            origin: origin.to_string(),
            message: "no error parameters: write one per line, like `joint2.origin.z: 0.5 mm`"
                .into(),
        }),
        _ => Err(Error::Config {
            origin: origin.to_string(),
            message: "must be a mapping from parameter names to errors, like \
                      `joint2.origin.z: 0.5 mm`"
                .into(),
        }),
    }
}

/// A parameter set from a YAML mapping (a parameter file, or the config's `geometric_errors:`).
/// `text`, when given, is searched for the line of an entry at fault.
///
/// # Errors
/// As [`parse`].
pub fn from_mapping(
    cat: &Catalogue,
    m: &Mapping,
    origin: &str,
    text: Option<&str>,
) -> Result<ParameterSet> {
    let at = |key: &str| match text.and_then(|t| line_of(t, key)) {
        Some(l) => format!("{origin}:{l}"),
        None => origin.to_string(),
    };
    let (mut indices, mut values, mut sigmas) = (Vec::new(), Vec::new(), Vec::new());
    for (k, v) in m {
        let Value::String(name) = k else {
            return Err(Error::Config {
                origin: origin.to_string(),
                message: format!(
                    "{}: a parameter name must be text, like joint2.origin.z",
                    yaml_text(k)
                ),
            });
        };
        let fail = |e: Error| Error::Config {
            origin: at(name),
            message: e.to_string(),
        };
        let index = cat.index(name).map_err(fail)?;
        let unit = cat.get(index).unit;
        if indices.contains(&index) {
            return Err(fail(Error::InvalidInput(format!(
                "parameter '{name}' is given twice"
            ))));
        }
        let (value, sigma) = entry(name, unit, v).map_err(fail)?;
        indices.push(index);
        values.push(value);
        sigmas.push(sigma);
    }
    if indices.is_empty() {
        return Err(Error::Config {
            origin: origin.to_string(),
            message: "no error parameters: write one per line, like `joint2.origin.z: 0.5 mm`"
                .into(),
        });
    }
    ParameterSet::new(cat, indices, values, sigmas).map_err(|e| Error::Config {
        origin: origin.to_string(),
        message: e.to_string(),
    })
}

/// One entry: a quantity (the value) or `{value, sigma}`.
fn entry(name: &str, unit: ParamUnit, v: &Value) -> Result<(f64, Option<f64>)> {
    match v {
        Value::Mapping(m) => {
            let (mut value, mut sigma) = (0.0, None);
            for (k, x) in m {
                match k.as_str() {
                    Some("value") => value = quantity(name, unit, x)?,
                    Some("sigma") => {
                        let s = quantity(&format!("{name}.sigma"), unit, x)?;
                        if s < 0.0 {
                            return Err(Error::InvalidInput(format!(
                                "{name}: sigma must be >= 0, got {s}"
                            )));
                        }
                        sigma = Some(s);
                    }
                    other => {
                        let word = other.map_or_else(|| yaml_text(k), str::to_string);
                        let hint = crate::suggest::closest(&word, ["value", "sigma"])
                            .map_or(String::new(), |s| format!("; did you mean '{s}'?"));
                        return Err(Error::InvalidInput(format!(
                            "{name}: unknown key '{word}', expected `value` or `sigma`{hint}"
                        )));
                    }
                }
            }
            Ok((value, sigma))
        }
        _ => Ok((quantity(name, unit, v)?, None)),
    }
}

/// A number (SI) or a string with a unit, in the parameter's dimension (SI value).
fn quantity(name: &str, unit: ParamUnit, v: &Value) -> Result<f64> {
    let q = match v {
        Value::Number(n) => Quantity {
            value: n.as_f64().unwrap_or(f64::NAN),
            unit: None,
        },
        Value::String(s) => {
            Quantity::parse(s).map_err(|e| Error::InvalidInput(format!("{name}: {e}")))?
        }
        other => {
            return Err(Error::InvalidInput(format!(
                "{name}: expected a number or a quantity like \"0.5 mm\", got {}",
                yaml_text(other)
            )));
        }
    };
    let dim = if unit.is_length() {
        Dimension::Length
    } else {
        Dimension::Angle
    };
    q.to_si(dim, name)
}

fn yaml_text(v: &Value) -> String {
    serde_yaml::to_string(v)
        .map(|s| s.trim().to_string())
        .unwrap_or_else(|_| "?".into())
}

/// The 1-based line whose first word is `key:` (quoted or not).
pub(crate) fn line_of(text: &str, key: &str) -> Option<usize> {
    text.lines()
        .position(|l| {
            let t = l.trim_start().trim_start_matches(['"', '\'']);
            t.strip_prefix(key).is_some_and(|rest| {
                rest.trim_start_matches(['"', '\''])
                    .trim_start()
                    .starts_with(':')
            })
        })
        .map(|i| i + 1)
}

/// Splits a mapping into its geometric entries and the rate errors (`J.qd`, `J.qdd`).
///
/// # Errors
/// [`Error::Config`] naming `origin` for an unknown joint, a value of the wrong unit or a rate
/// given twice.
pub fn split_rates(chain: &Chain, m: &Mapping, origin: &str) -> Result<(Mapping, RateErrors)> {
    let mut rest = Mapping::new();
    let mut rates = RateErrors::zeros(chain.dof());
    let mut seen = std::collections::HashSet::new();
    for (k, v) in m {
        let name = k.as_str().unwrap_or("");
        let fail = |e: Error| Error::Config {
            origin: origin.to_string(),
            message: e.to_string(),
        };
        let Some((c, order)) = rate_parameter(chain, name).map_err(fail)? else {
            rest.insert(k.clone(), v.clone());
            continue;
        };
        if !seen.insert(name.to_string()) {
            return Err(fail(Error::InvalidInput(format!(
                "parameter '{name}' is given twice"
            ))));
        }
        let kind = chain.joints()[c].kind;
        let dim = match order {
            Order::Rate => Dimension::of_joint_rate(kind),
            Order::Acceleration => Dimension::of_joint_acceleration(kind),
        };
        let value = match v {
            Value::Number(n) => n.as_f64().unwrap_or(f64::NAN),
            Value::String(s) => Quantity::parse(s)
                .map_err(|e| fail(Error::InvalidInput(format!("{name}: {e}"))))?
                .to_si(dim, name)
                .map_err(fail)?,
            _ => {
                return Err(fail(Error::InvalidInput(format!(
                    "{name}: expected a number or a quantity like \"0.01 deg/s\""
                ))));
            }
        };
        if !value.is_finite() {
            return Err(fail(Error::InvalidInput(format!(
                "{name}: {value} is not finite"
            ))));
        }
        match order {
            Order::Rate => rates.qd[c] = value,
            Order::Acceleration => rates.qdd[c] = value,
        }
    }
    Ok((rest, rates))
}

/// Parses a parameter file with geometric and rate errors; `origin` names it in messages.
///
/// # Errors
/// As [`load`], and [`split_rates`]'s; a file with neither kind of error.
///
/// # Example
/// ```
/// use chainacc::{config::params_file, errors::Catalogue, urdf};
/// let chain = urdf::load_chain("robots/rrr.urdf", &Default::default()).unwrap();
/// let cat = Catalogue::new(&chain).unwrap();
/// let (set, rates) = params_file::parse_with_rates(&chain, &cat, "joint2.origin.z: 0.5 mm\njoint1.qd: 0.1 rad/s\n", "p.yaml").unwrap();
/// assert_eq!(set.values, [0.0005]);
/// assert_eq!(rates.qd, [0.1, 0.0, 0.0]);
/// ```
pub fn parse_with_rates(
    chain: &Chain,
    cat: &Catalogue,
    text: &str,
    origin: &str,
) -> Result<(ParameterSet, RateErrors)> {
    let Ok(Value::Mapping(m)) = serde_yaml::from_str::<Value>(text) else {
        return parse(cat, text, origin).map(|s| (s, RateErrors::zeros(chain.dof())));
    };
    let (rest, rates) = split_rates(chain, &m, origin)?;
    if rest.is_empty() && !m.is_empty() {
        return Ok((ParameterSet::with_values(cat, vec![], vec![])?, rates));
    }
    Ok((from_mapping(cat, &rest, origin, Some(text))?, rates))
}

/// [`parse_with_rates`] of a file.
///
/// # Errors
/// [`Error::Io`] for a file that cannot be read; as [`parse_with_rates`].
pub fn load_with_rates(
    chain: &Chain,
    cat: &Catalogue,
    path: &std::path::Path,
) -> Result<(ParameterSet, RateErrors)> {
    let text = crate::error::read_text(path)?;
    parse_with_rates(chain, cat, &text, &path.display().to_string())
}
