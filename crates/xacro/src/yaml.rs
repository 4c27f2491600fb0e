//! `xacro.load_yaml`: YAML documents as expression values.
//!
//! Mappings become dictionaries that also allow attribute access
//! (`config.kinematics.shoulder`), like xacro's `YamlDictWrapper`. The unit
//! tags xacro registers are supported: `!radians`, `!degrees`, `!meters`,
//! `!millimeters`, `!foot`, `!inches` (the tagged scalar may be an
//! expression such as `pi/2`).
//!
//! Scalars follow `serde_yaml` (YAML 1.2 core schema) where PyYAML uses YAML
//! 1.1: `yes`/`no`/`on`/`off` stay strings, and `1e-3` is a float here but a
//! string in PyYAML (numerically the same in the expanded URDF). As in
//! PyYAML, a repeated mapping key keeps its last value, and `<<` merge keys
//! are applied.

use std::path::Path;
use std::rc::Rc;

use serde::de::{
    self, Deserialize, Deserializer, EnumAccess, MapAccess, SeqAccess, VariantAccess, Visitor,
};

use super::error::ErrorKind;
use super::expr::EvalError;
use super::expr::host::{Host, Scope};
use super::expr::safe::safe_eval;
use super::expr::value::{Dict, Value};

/// Unit tags and their factors to SI base units.
const UNITS: [(&str, f64); 6] = [
    ("radians", 1.0),
    ("degrees", std::f64::consts::PI / 180.0),
    ("meters", 1.0),
    ("millimeters", 0.001),
    ("foot", 0.3048),
    ("inches", 0.0254),
];

/// Deepest nesting of YAML collections accepted.
const MAX_DEPTH: usize = 200;

/// Evaluates unit-tag expressions with the global symbols only.
struct GlobalsOnly;

impl Host for GlobalsOnly {
    fn lookup(&mut self, _name: &str) -> Result<Option<Value>, EvalError> {
        Ok(None)
    }
    fn namespace_get(&mut self, _ns: usize, _name: &str) -> Result<Option<Value>, EvalError> {
        Ok(None)
    }
    fn call(
        &mut self,
        _: &'static str,
        _: &[Value],
        _: &[(String, Value)],
    ) -> Result<Option<Value>, EvalError> {
        Ok(None)
    }
    fn scope(&self) -> Scope {
        Scope::Xacro
    }
}

/// A YAML node as the deserializer delivers it (duplicate keys kept).
enum Yaml {
    Null,
    Bool(bool),
    Int(i64),
    Float(f64),
    Str(String),
    Seq(Vec<Yaml>),
    Map(Vec<(Yaml, Yaml)>),
    /// A local tag (`!degrees`) and its scalar text.
    Tagged(String, String),
}

struct YamlVisitor;

impl<'de> Visitor<'de> for YamlVisitor {
    type Value = Yaml;

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("a YAML value")
    }
    fn visit_bool<E: de::Error>(self, v: bool) -> Result<Yaml, E> {
        Ok(Yaml::Bool(v))
    }
    fn visit_i64<E: de::Error>(self, v: i64) -> Result<Yaml, E> {
        Ok(Yaml::Int(v))
    }
    fn visit_u64<E: de::Error>(self, v: u64) -> Result<Yaml, E> {
        Ok(i64::try_from(v).map_or(Yaml::Float(v as f64), Yaml::Int))
    }
    fn visit_i128<E: de::Error>(self, v: i128) -> Result<Yaml, E> {
        Ok(i64::try_from(v).map_or(Yaml::Float(v as f64), Yaml::Int))
    }
    fn visit_u128<E: de::Error>(self, v: u128) -> Result<Yaml, E> {
        Ok(i64::try_from(v).map_or(Yaml::Float(v as f64), Yaml::Int))
    }
    fn visit_f64<E: de::Error>(self, v: f64) -> Result<Yaml, E> {
        Ok(Yaml::Float(v))
    }
    fn visit_str<E: de::Error>(self, v: &str) -> Result<Yaml, E> {
        Ok(Yaml::Str(v.to_string()))
    }
    fn visit_string<E: de::Error>(self, v: String) -> Result<Yaml, E> {
        Ok(Yaml::Str(v))
    }
    fn visit_unit<E: de::Error>(self) -> Result<Yaml, E> {
        Ok(Yaml::Null)
    }
    fn visit_none<E: de::Error>(self) -> Result<Yaml, E> {
        Ok(Yaml::Null)
    }
    fn visit_some<D: Deserializer<'de>>(self, d: D) -> Result<Yaml, D::Error> {
        Yaml::deserialize(d)
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Yaml, A::Error> {
        let mut items = Vec::new();
        while let Some(item) = seq.next_element()? {
            items.push(item);
        }
        Ok(Yaml::Seq(items))
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Yaml, A::Error> {
        let mut entries = Vec::new();
        while let Some(entry) = map.next_entry()? {
            entries.push(entry);
        }
        Ok(Yaml::Map(entries))
    }
    fn visit_enum<A: EnumAccess<'de>>(self, data: A) -> Result<Yaml, A::Error> {
        let (tag, variant): (String, _) = data.variant()?;
        let text: String = variant.newtype_variant()?;
        Ok(Yaml::Tagged(tag, text))
    }
}

impl<'de> Deserialize<'de> for Yaml {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(YamlVisitor)
    }
}

/// Inserts the entries of a `<<` merge source that are not set yet.
fn merge_into(d: &mut Dict, source: Value) {
    match source {
        Value::Dict(src) => {
            for (k, v) in src.entries.iter() {
                if d.get(k).is_none() {
                    d.entries.push((k.clone(), v.clone()));
                }
            }
        }
        Value::List(items) => items.iter().for_each(|i| merge_into(d, i.clone())),
        _ => {}
    }
}

fn convert(v: &Yaml, path: &Path, depth: usize) -> Result<Value, ErrorKind> {
    let bad = |message: String| ErrorKind::Yaml {
        path: path.to_path_buf(),
        message,
    };
    if depth > MAX_DEPTH {
        return Err(bad("nested too deeply".into()));
    }
    Ok(match v {
        Yaml::Null => Value::None,
        Yaml::Bool(b) => Value::Bool(*b),
        Yaml::Int(i) => Value::Int(*i),
        Yaml::Float(f) => Value::Float(*f),
        Yaml::Str(s) => Value::str(s.as_str()),
        Yaml::Seq(items) => Value::List(Rc::new(
            items
                .iter()
                .map(|i| convert(i, path, depth + 1))
                .collect::<Result<_, _>>()?,
        )),
        Yaml::Map(map) => {
            // like PyYAML: merged entries first, then the mapping's own (last one wins)
            let mut d = Dict {
                entries: Vec::with_capacity(map.len()),
                dotted: true,
            };
            let mut own = Vec::with_capacity(map.len());
            for (k, val) in map {
                let key = convert(k, path, depth + 1)?;
                let value = convert(val, path, depth + 1)?;
                if matches!(&key, Value::Str(s) if &**s == "<<") {
                    merge_into(&mut d, value);
                } else {
                    own.push((key, value));
                }
            }
            for (k, v) in own {
                d.insert(k, v);
            }
            Value::Dict(Rc::new(d))
        }
        Yaml::Tagged(tag, text) => {
            let Some((_, factor)) = UNITS.iter().find(|(u, _)| u == tag) else {
                return Err(bad(format!(
                    "could not determine a constructor for the tag '!{tag}'"
                )));
            };
            let value = safe_eval(text, &mut GlobalsOnly)
                .map_err(|e| bad(format!("invalid expression '{text}' after !{tag}: {e}")))?;
            let x = match &value {
                Value::Str(s) => super::expr::builtins::parse_float(s),
                other => other.as_f64(),
            }
            .ok_or_else(|| bad(format!("'{text}' after !{tag} is not a number")))?;
            Value::Float(x * factor)
        }
    })
}

/// Parses YAML `text` (read from `path`) into a value.
pub(crate) fn load(text: &str, path: &Path) -> Result<Value, ErrorKind> {
    if text.trim().is_empty() {
        return Ok(Value::None);
    }
    let doc: Yaml = serde_yaml::from_str(text).map_err(|e| ErrorKind::Yaml {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    convert(&doc, path, 0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn loads_nested_maps_and_units() {
        let v = load(
            "kinematics:\n  shoulder: {x: 0, z: 0.1625}\nlim: !degrees 180.0\nr: !radians pi/2\nmm: !millimeters 5\nl: [1, 'a']\n",
            Path::new("k.yaml"),
        )
        .unwrap();
        let Value::Dict(d) = &v else { panic!() };
        assert!(d.dotted);
        let lim = d.get(&Value::str("lim")).unwrap();
        assert_eq!(lim.as_f64(), Some(std::f64::consts::PI));
        assert_eq!(
            d.get(&Value::str("r")).unwrap().as_f64(),
            Some(std::f64::consts::FRAC_PI_2)
        );
        assert_eq!(d.get(&Value::str("mm")).unwrap().as_f64(), Some(0.005));
        assert_eq!(d.get(&Value::str("l")).unwrap().to_py_str(), "[1, 'a']");
    }

    #[test]
    fn rejects_bad_yaml() {
        assert!(load("a: [1,", Path::new("x.yaml")).is_err());
        assert!(load("a: !unknown 1", Path::new("x.yaml")).is_err());
        assert!(load("a: !degrees foo", Path::new("x.yaml")).is_err());
        assert!(matches!(load("", Path::new("x.yaml")), Ok(Value::None)));
        assert!(load("a: !degrees [1]", Path::new("x.yaml")).is_err());
    }

    #[test]
    fn duplicate_keys_keep_the_last_value_and_merges_apply() {
        let v = load(
            "a: 1\na: 2\nbase: &b {x: 1, y: 2}\nd:\n  <<: *b\n  y: 3\n",
            Path::new("x.yaml"),
        )
        .unwrap();
        let Value::Dict(d) = &v else { panic!() };
        assert_eq!(d.get(&Value::str("a")).unwrap().to_py_str(), "2");
        assert_eq!(
            d.get(&Value::str("d")).unwrap().to_py_str(),
            "{'x': 1, 'y': 3}"
        );
    }
}
