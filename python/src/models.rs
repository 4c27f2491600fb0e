//! The geometric-error direct model and the dynamics of a chain at one state, as the command
//! line's `chainacc errors --json` and `chainacc dynamics --json` compute and print them.
//!
//! Each result is the command's JSON (without its `schema_version`) as Python objects, with the
//! numeric vectors and matrices named in [`ERROR_ARRAYS`] and [`DYNAMICS_ARRAYS`] as NumPy arrays.
//! Parameter errors come from a dict (`{"joint2.origin.z": "0.5 mm"}`, read as the YAML file
//! would be, messages naming `params`) or from the path of a YAML file (messages naming the
//! file, as the command line's).

use crate::convert::{self, json_to_py};
use crate::errors::{OrRaise, invalid};
use chainacc::analysis::geometric::{GeometricOptions, geometric_at};
use chainacc::config::{inertial_file, params_file as file};
use chainacc::dynamics::{self, inertial_errors, parameters};
use chainacc::errors::{ErrorModel, ParameterSet};
use chainacc::tolerance::Allowed;
use numpy::IntoPyArray;
use numpy::ndarray::Array2;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyMapping, PyString};
use serde_json::Value;
use std::path::{Path, PathBuf};

/// The keys of `errors`' result whose values become NumPy arrays.
const ERROR_ARRAYS: &[&str] = &[
    "q",
    "values",
    "transfer",
    "position_error",
    "orientation_error",
    "sigma_norms",
];

/// The keys of `dynamics`' result whose values become NumPy arrays.
const DYNAMICS_ARRAYS: &[&str] = &[
    "gravity",
    "q",
    "qd",
    "qdd",
    "tau",
    "inertia_torque",
    "coriolis",
    "gravity_torque",
    "mass_matrix",
    "coriolis_matrix",
    "sensitivity",
    "linear",
    "exact",
    "worst_case",
    "rss",
];

/// What `errors` computes besides the direct model (the command line's flags).
pub struct ErrorsRequest<'a, 'py> {
    pub params: &'a Bound<'py, PyAny>,
    pub allowed: Option<&'a Bound<'py, PyAny>>,
    pub probability: f64,
    pub samples: usize,
    pub measured: Option<&'a Bound<'py, PyAny>>,
}

/// `chainacc errors --json` at `q`.
pub fn errors<'py>(
    py: Python<'py>,
    chain: &chainacc::Chain,
    q: Vec<f64>,
    r: &ErrorsRequest<'_, 'py>,
) -> PyResult<Bound<'py, PyAny>> {
    let model = ErrorModel::new(chain).or_raise()?;
    let set = geometric_set(&model, r.params)?;
    let allowed: Option<Allowed> = r.allowed.map(convert::allowed).transpose()?;
    let measured = r.measured.map(measured_error).transpose()?;
    let opts = GeometricOptions {
        allowed,
        probability: r.probability,
        samples: r.samples,
        seed: 1,
        measured,
    };
    let g = py
        .detach(|| geometric_at(&model, &set, &q, &opts))
        .or_raise()?;
    let json = chainacc::report::errors::errors_json(chain, &g);
    with_arrays(py, &json, ERROR_ARRAYS)
}

/// The joint state and the settings of `dynamics`.
pub struct DynamicsRequest<'a, 'py> {
    pub state: [Vec<f64>; 3],
    pub gravity: Option<&'a Bound<'py, PyAny>>,
    pub params: Option<&'a Bound<'py, PyAny>>,
}

/// `chainacc dynamics --json` at `(q, qd, qdd)`; `source` names the chain's file in the messages
/// of a chain without dynamics, as the command line does.
pub fn dynamics<'py>(
    py: Python<'py>,
    chain: &chainacc::Chain,
    source: &Path,
    r: &DynamicsRequest<'_, 'py>,
) -> PyResult<Bound<'py, PyAny>> {
    let mut model = dynamics::Model::new(chain).map_err(|e| {
        invalid(chainacc::error::collapse_whitespace(&format!(
            "{}: {e}",
            source.display()
        )))
    })?;
    if let Some(g) = r.gravity {
        let v = convert::vector(g, "gravity")?;
        if v.len() != 3 {
            return Err(invalid(format!(
                "gravity takes gx,gy,gz (m/s^2, base frame), got {} values",
                v.len()
            )));
        }
        model = model
            .with_gravity(nalgebra::Vector3::new(v[0], v[1], v[2]))
            .or_raise()?;
    }
    let errors = r.params.map(|p| inertial_set(chain, p)).transpose()?;
    let [q, qd, qdd] = &r.state;
    let (terms, torque) = py
        .detach(|| -> chainacc::Result<_> {
            let mut ws = dynamics::Workspace::new(&model);
            let terms = dynamics::terms(&model, &mut ws, q, qd, qdd)?;
            let torque = errors
                .as_ref()
                .map(|e| inertial_errors::torque_errors(chain, &model, &mut ws, [q, qd, qdd], e))
                .transpose()?;
            Ok((terms, torque))
        })
        .or_raise()?;
    let json = chainacc::report::dynamics::dynamics_json(chain, &terms, torque.as_ref());
    with_arrays(py, &json, DYNAMICS_ARRAYS)
}

/// A dict of parameter errors as a YAML mapping, or the path of a YAML file.
enum Source {
    Mapping(serde_yaml::Mapping),
    File(PathBuf),
}

const PARAMS_HINT: &str = "params: expected a dict of parameter errors (name -> a number in SI \
     units, a string with a unit such as \"0.5 mm\", or {\"sigma\": ...}) or the path of a YAML \
     parameter file";

fn source(params: &Bound<'_, PyAny>) -> PyResult<Source> {
    if let Ok(map) = params.cast::<PyMapping>() {
        return match yaml_of(map.as_any(), "params")? {
            serde_yaml::Value::Mapping(m) => Ok(Source::Mapping(m)),
            _ => Err(invalid(PARAMS_HINT)),
        };
    }
    if params.is_instance_of::<PyString>() || params.hasattr("__fspath__")? {
        return params
            .extract::<PathBuf>()
            .map(Source::File)
            .map_err(|_| invalid(PARAMS_HINT));
    }
    Err(invalid(PARAMS_HINT))
}

/// The geometric parameter set of `params`.
fn geometric_set(model: &ErrorModel, params: &Bound<'_, PyAny>) -> PyResult<ParameterSet> {
    match source(params)? {
        Source::Mapping(m) => file::from_mapping(model.catalogue(), &m, "params", None).or_raise(),
        Source::File(p) => file::load(model.catalogue(), &p).or_raise(),
    }
}

/// The inertial-parameter errors of `params`.
fn inertial_set(
    chain: &chainacc::Chain,
    params: &Bound<'_, PyAny>,
) -> PyResult<Vec<parameters::InertialError>> {
    match source(params)? {
        Source::Mapping(m) => inertial_file::errors_from_mapping(&m, "params", chain).or_raise(),
        Source::File(p) => inertial_file::read_errors_file(&p, chain).or_raise(),
    }
}

/// A measured pose error: (dx, dy, dz) or (dx, dy, dz, drx, dry, drz), m and rad.
fn measured_error(obj: &Bound<'_, PyAny>) -> PyResult<nalgebra::Vector6<f64>> {
    let v = convert::vector(obj, "measured")?;
    if v.len() != 3 && v.len() != 6 {
        return Err(invalid(format!(
            "measured: give dx,dy,dz or dx,dy,dz,drx,dry,drz, got {} values",
            v.len()
        )));
    }
    convert::finite(&v, "measured")?;
    let mut out = nalgebra::Vector6::zeros();
    out.as_mut_slice()[..v.len()].copy_from_slice(&v);
    Ok(out)
}

/// A Python value as YAML: None, booleans, numbers, strings, dicts with string keys, lists.
fn yaml_of(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<serde_yaml::Value> {
    use serde_yaml::Value as Y;
    if obj.is_none() {
        return Ok(Y::Null);
    }
    if obj.is_instance_of::<PyBool>() {
        return Ok(Y::Bool(obj.extract()?));
    }
    if obj.is_instance_of::<PyInt>() {
        if let Ok(i) = obj.extract::<i64>() {
            return Ok(Y::Number(i.into()));
        }
        return Ok(Y::Number(obj.extract::<f64>()?.into()));
    }
    if obj.is_instance_of::<PyFloat>() {
        return Ok(Y::Number(obj.extract::<f64>()?.into()));
    }
    if let Ok(s) = obj.cast::<PyString>() {
        return Ok(Y::String(s.extract::<String>()?));
    }
    if let Ok(map) = obj.cast::<PyMapping>() {
        let mut m = serde_yaml::Mapping::new();
        for item in map.items()?.iter() {
            let (k, v): (Bound<'_, PyAny>, Bound<'_, PyAny>) = item.extract()?;
            let Ok(key) = k.cast::<PyString>() else {
                return Err(invalid(format!(
                    "{what}: a key is not a parameter name: {k}"
                )));
            };
            let key: String = key.extract()?;
            let value = yaml_of(&v, &format!("{what}.{key}"))?;
            m.insert(Y::String(key), value);
        }
        return Ok(Y::Mapping(m));
    }
    // NumPy scalars and other numbers.
    if let Ok(x) = obj.extract::<f64>() {
        return Ok(Y::Number(x.into()));
    }
    Err(invalid(format!(
        "{what}: expected a number, a string with a unit or a dict, got {}",
        obj.repr()?
    )))
}

/// The JSON value as Python objects, the values of `arrays` keys that are numbers (a vector) or
/// rows of numbers of one length (a matrix) as NumPy arrays.
fn with_arrays<'py>(py: Python<'py>, v: &Value, arrays: &[&str]) -> PyResult<Bound<'py, PyAny>> {
    match v {
        Value::Object(map) => {
            let dict = PyDict::new(py);
            for (k, item) in map {
                let value = match arrays.contains(&k.as_str()).then(|| numeric(item)) {
                    Some(Some(a)) => a.into_pyarray(py).into_any(),
                    _ => with_arrays(py, item, arrays)?,
                };
                dict.set_item(k, value)?;
            }
            Ok(dict.into_any())
        }
        Value::Array(items) => {
            let list = pyo3::types::PyList::empty(py);
            for item in items {
                list.append(with_arrays(py, item, arrays)?)?;
            }
            Ok(list.into_any())
        }
        _ => json_to_py(py, v),
    }
}

/// A vector (as a 1-d array: one row) or a rectangular matrix of numbers, as a 1-d or 2-d array.
fn numeric(v: &Value) -> Option<numpy::ndarray::ArrayD<f64>> {
    let items = v.as_array()?;
    if let Some(x) = items
        .iter()
        .map(Value::as_f64)
        .collect::<Option<Vec<f64>>>()
    {
        return Some(numpy::ndarray::Array1::from(x).into_dyn());
    }
    let rows: Vec<Vec<f64>> = items
        .iter()
        .map(|r| r.as_array()?.iter().map(Value::as_f64).collect())
        .collect::<Option<_>>()?;
    let cols = rows.first().map_or(0, Vec::len);
    if rows.iter().any(|r| r.len() != cols) {
        return None;
    }
    let flat: Vec<f64> = rows.into_iter().flatten().collect();
    Array2::from_shape_vec((items.len(), cols), flat)
        .ok()
        .map(|a| a.into_dyn())
}
