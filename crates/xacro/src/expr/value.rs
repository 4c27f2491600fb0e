//! Runtime values of the expression language, with Python's `str()`,
//! `repr()`, truthiness and equality.

use std::cmp::Ordering;
use std::rc::Rc;

use super::EvalError;
use super::repr::float_repr;

/// A Python-like dictionary that keeps insertion order.
#[derive(Debug, Clone, Default)]
pub(crate) struct Dict {
    /// Key/value pairs in insertion order.
    pub entries: Vec<(Value, Value)>,
    /// Whether keys are also reachable as attributes (`d.key`), like xacro's
    /// `YamlDictWrapper` (results of `load_yaml` and `dotify`).
    pub dotted: bool,
}

impl Dict {
    /// Value stored under `key` (Python equality, so `1 == 1.0 == True`).
    pub(crate) fn get(&self, key: &Value) -> Option<&Value> {
        self.entries
            .iter()
            .find(|(k, _)| py_eq(k, key))
            .map(|(_, v)| v)
    }

    /// Inserts or replaces `key`.
    pub(crate) fn insert(&mut self, key: Value, value: Value) {
        match self.entries.iter_mut().find(|(k, _)| py_eq(k, &key)) {
            Some(slot) => slot.1 = value,
            None => self.entries.push((key, value)),
        }
    }
}

/// A value produced by evaluating an expression.
#[derive(Debug, Clone)]
pub(crate) enum Value {
    None,
    Bool(bool),
    Int(i64),
    Float(f64),
    Str(Rc<str>),
    List(Rc<Vec<Value>>),
    Tuple(Rc<Vec<Value>>),
    Dict(Rc<Dict>),
    /// A property namespace created by `<xacro:include ns="...">` (scope id).
    Namespace(usize),
    /// A built-in function, by its qualified name (`len`, `math.sin`, ...).
    Func(&'static str),
    /// A method bound to its receiver (`'a b'.split`).
    Method(Rc<Value>, Rc<str>),
    /// A module-like namespace of built-ins (`math`, `xacro`, `python`).
    Module(&'static str),
}

impl Value {
    /// Creates a string value.
    pub(crate) fn str(s: impl Into<Rc<str>>) -> Value {
        Value::Str(s.into())
    }

    /// Python's type name, for error messages.
    pub(crate) fn type_name(&self) -> &'static str {
        match self {
            Value::None => "NoneType",
            Value::Bool(_) => "bool",
            Value::Int(_) => "int",
            Value::Float(_) => "float",
            Value::Str(_) => "str",
            Value::List(_) => "list",
            Value::Tuple(_) => "tuple",
            Value::Dict(_) => "dict",
            Value::Namespace(_) => "NameSpace",
            Value::Func(_) | Value::Method(..) => "builtin_function_or_method",
            Value::Module(_) => "module",
        }
    }

    /// Python truthiness.
    pub(crate) fn truthy(&self) -> bool {
        match self {
            Value::None => false,
            Value::Bool(b) => *b,
            Value::Int(i) => *i != 0,
            Value::Float(f) => *f != 0.0,
            Value::Str(s) => !s.is_empty(),
            Value::List(l) | Value::Tuple(l) => !l.is_empty(),
            Value::Dict(d) => !d.entries.is_empty(),
            _ => true,
        }
    }

    /// Python's `str(value)`.
    pub(crate) fn to_py_str(&self) -> String {
        match self {
            Value::Str(s) => s.to_string(),
            other => other.repr(),
        }
    }

    /// Python's `repr(value)`.
    pub(crate) fn repr(&self) -> String {
        match self {
            Value::None => "None".into(),
            Value::Bool(true) => "True".into(),
            Value::Bool(false) => "False".into(),
            Value::Int(i) => i.to_string(),
            Value::Float(f) => float_repr(*f),
            Value::Str(s) => str_repr(s),
            Value::List(items) => {
                format!(
                    "[{}]",
                    items.iter().map(Value::repr).collect::<Vec<_>>().join(", ")
                )
            }
            Value::Tuple(items) if items.len() == 1 => format!("({},)", items[0].repr()),
            Value::Tuple(items) => {
                format!(
                    "({})",
                    items.iter().map(Value::repr).collect::<Vec<_>>().join(", ")
                )
            }
            Value::Dict(d) => {
                let parts: Vec<String> = d
                    .entries
                    .iter()
                    .map(|(k, v)| format!("{}: {}", k.repr(), v.repr()))
                    .collect();
                format!("{{{}}}", parts.join(", "))
            }
            Value::Namespace(_) => "<xacro namespace>".into(),
            Value::Func(name) => format!("<built-in function {name}>"),
            Value::Method(_, name) => format!("<built-in method {name}>"),
            Value::Module(name) => format!("<module '{name}'>"),
        }
    }

    /// The value as a number, if it is one (`bool` counts as `int`).
    pub(crate) fn as_num(&self) -> Option<Num> {
        match self {
            Value::Bool(b) => Some(Num::Int(i64::from(*b))),
            Value::Int(i) => Some(Num::Int(*i)),
            Value::Float(f) => Some(Num::Float(*f)),
            _ => None,
        }
    }

    /// The value as an `f64`, if it is a number.
    pub(crate) fn as_f64(&self) -> Option<f64> {
        self.as_num().map(Num::to_f64)
    }

    /// The value as an integer index (ints and bools only).
    pub(crate) fn as_index(&self) -> Result<i64, EvalError> {
        match self.as_num() {
            Some(Num::Int(i)) => Ok(i),
            _ => Err(EvalError::Type(format!(
                "indices must be integers, not {}",
                self.type_name()
            ))),
        }
    }
}

/// A numeric value: Python `int` (here 64-bit) or `float`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Num {
    Int(i64),
    Float(f64),
}

impl Num {
    /// Converts to `f64`.
    pub(crate) fn to_f64(self) -> f64 {
        match self {
            Num::Int(i) => i as f64,
            Num::Float(f) => f,
        }
    }
}

/// Python's `repr()` of a string.
pub(crate) fn str_repr(s: &str) -> String {
    let quote = if s.contains('\'') && !s.contains('"') {
        '"'
    } else {
        '\''
    };
    let mut out = String::with_capacity(s.len() + 2);
    out.push(quote);
    for c in s.chars() {
        match c {
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            c if c == quote => {
                out.push('\\');
                out.push(c);
            }
            c if (c as u32) < 0x20 || c as u32 == 0x7f => {
                out.push_str(&format!("\\x{:02x}", c as u32))
            }
            c => out.push(c),
        }
    }
    out.push(quote);
    out
}

/// Compares an integer and a float exactly, as Python does.
fn cmp_int_float(i: i64, f: f64) -> Option<Ordering> {
    if f.is_nan() {
        return None;
    }
    if f >= 9.3e18 {
        return Some(Ordering::Less);
    }
    if f <= -9.3e18 {
        return Some(Ordering::Greater);
    }
    let t = f.trunc();
    match i.cmp(&(t as i64)) {
        Ordering::Equal => 0.0f64.partial_cmp(&(f - t)),
        other => Some(other),
    }
}

/// Numeric comparison with Python semantics.
pub(crate) fn num_cmp(a: Num, b: Num) -> Option<Ordering> {
    match (a, b) {
        (Num::Int(x), Num::Int(y)) => Some(x.cmp(&y)),
        (Num::Float(x), Num::Float(y)) => x.partial_cmp(&y),
        (Num::Int(x), Num::Float(y)) => cmp_int_float(x, y),
        (Num::Float(x), Num::Int(y)) => cmp_int_float(y, x).map(Ordering::reverse),
    }
}

/// Python `==`.
pub(crate) fn py_eq(a: &Value, b: &Value) -> bool {
    if let (Some(x), Some(y)) = (a.as_num(), b.as_num()) {
        return num_cmp(x, y) == Some(Ordering::Equal);
    }
    match (a, b) {
        (Value::None, Value::None) => true,
        (Value::Str(x), Value::Str(y)) => x == y,
        (Value::List(x), Value::List(y)) | (Value::Tuple(x), Value::Tuple(y)) => {
            x.len() == y.len() && x.iter().zip(y.iter()).all(|(p, q)| py_eq(p, q))
        }
        (Value::Dict(x), Value::Dict(y)) => {
            x.entries.len() == y.entries.len()
                && x.entries
                    .iter()
                    .all(|(k, v)| y.get(k).is_some_and(|w| py_eq(v, w)))
        }
        (Value::Namespace(x), Value::Namespace(y)) => x == y,
        (Value::Func(x), Value::Func(y)) | (Value::Module(x), Value::Module(y)) => x == y,
        _ => false,
    }
}

/// Python ordering (`<` etc.); `Ok(None)` for unordered floats (NaN).
pub(crate) fn py_cmp(a: &Value, b: &Value, op: &str) -> Result<Option<Ordering>, EvalError> {
    if let (Some(x), Some(y)) = (a.as_num(), b.as_num()) {
        return Ok(num_cmp(x, y));
    }
    match (a, b) {
        (Value::Str(x), Value::Str(y)) => Ok(Some(x.cmp(y))),
        (Value::List(x), Value::List(y)) | (Value::Tuple(x), Value::Tuple(y)) => {
            for (p, q) in x.iter().zip(y.iter()) {
                if !py_eq(p, q) {
                    return py_cmp(p, q, op);
                }
            }
            Ok(Some(x.len().cmp(&y.len())))
        }
        _ => Err(EvalError::Type(format!(
            "'{op}' not supported between instances of '{}' and '{}'",
            a.type_name(),
            b.type_name()
        ))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn str_and_repr_match_python() {
        assert_eq!(Value::Float(0.1).to_py_str(), "0.1");
        assert_eq!(Value::Float(1e-5).to_py_str(), "1e-05");
        assert_eq!(Value::Float(2.0).to_py_str(), "2.0");
        assert_eq!(Value::Int(2).to_py_str(), "2");
        assert_eq!(Value::Bool(true).to_py_str(), "True");
        assert_eq!(Value::None.to_py_str(), "None");
        let list = Value::List(Rc::new(vec![
            Value::Int(1),
            Value::str("a'b"),
            Value::Float(0.5),
        ]));
        assert_eq!(list.to_py_str(), "[1, \"a'b\", 0.5]");
        let tuple = Value::Tuple(Rc::new(vec![Value::str("x")]));
        assert_eq!(tuple.to_py_str(), "('x',)");
    }

    #[test]
    fn equality_and_ordering_cross_numeric_types() {
        assert!(py_eq(&Value::Int(1), &Value::Float(1.0)));
        assert!(py_eq(&Value::Bool(true), &Value::Int(1)));
        assert!(!py_eq(&Value::str("1"), &Value::Int(1)));
        assert_eq!(
            py_cmp(&Value::Int(2), &Value::Float(2.5), "<").unwrap(),
            Some(Ordering::Less)
        );
        assert!(py_cmp(&Value::str("a"), &Value::Int(1), "<").is_err());
    }
}
