//! The built-in functions: Python builtins that xacro exposes and the pure functions of the
//! `xacro` namespace (their names are in [`super::names`]), and [`call`], which calls any callable
//! value.

use std::rc::Rc;

use super::host::Host;
use super::methods::{call_method, iterate};
use super::value::{Dict, Num, Value, py_cmp};
use super::{EvalError, math};

fn arity(name: &str, args: &[Value], min: usize, max: usize) -> Result<(), EvalError> {
    if args.len() < min || args.len() > max {
        return Err(EvalError::Type(format!(
            "{name}() takes {} arguments ({} given)",
            if min == max {
                min.to_string()
            } else {
                format!("{min} to {max}")
            },
            args.len()
        )));
    }
    Ok(())
}

fn kwarg<'a>(kwargs: &'a [(String, Value)], name: &str) -> Option<&'a Value> {
    kwargs.iter().find(|(k, _)| k == name).map(|(_, v)| v)
}

/// Parses a string the way Python's `float()` does.
pub(crate) fn parse_float(s: &str) -> Option<f64> {
    let t = s.trim();
    let ok = !t.is_empty()
        && t.chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '.' | '+' | '-'))
        && !t.contains("0x");
    if ok { t.parse::<f64>().ok() } else { None }
}

/// Parses a string the way Python's `int()` does (base 10 by default).
pub(crate) fn parse_int(s: &str, base: u32) -> Option<i64> {
    let t = s.trim();
    let (neg, digits) = match t.strip_prefix('-') {
        Some(rest) => (true, rest),
        None => (false, t.strip_prefix('+').unwrap_or(t)),
    };
    let digits = match base {
        16 => digits
            .strip_prefix("0x")
            .or(digits.strip_prefix("0X"))
            .unwrap_or(digits),
        8 => digits
            .strip_prefix("0o")
            .or(digits.strip_prefix("0O"))
            .unwrap_or(digits),
        2 => digits
            .strip_prefix("0b")
            .or(digits.strip_prefix("0B"))
            .unwrap_or(digits),
        _ => digits,
    };
    if digits.is_empty()
        || digits.starts_with('_')
        || digits.ends_with('_')
        || digits.contains("__")
        || !digits.chars().all(|c| c == '_' || c.is_digit(base))
    {
        return None;
    }
    let clean: String = digits.chars().filter(|c| *c != '_').collect();
    let v = i64::from_str_radix(&clean, base).ok()?;
    if neg { v.checked_neg() } else { Some(v) }
}

fn to_float(v: &Value) -> Result<Value, EvalError> {
    match v {
        Value::Str(s) => parse_float(s)
            .map(Value::Float)
            .ok_or_else(|| EvalError::Value(format!("could not convert string to float: '{s}'"))),
        other => other.as_f64().map(Value::Float).ok_or_else(|| {
            EvalError::Type(format!(
                "float() argument must be a string or a real number, not '{}'",
                other.type_name()
            ))
        }),
    }
}

fn to_int(v: &Value, base: Option<&Value>) -> Result<Value, EvalError> {
    match (v, base) {
        (Value::Str(s), b) => {
            let base = match b {
                Some(b) => u32::try_from(b.as_index()?)
                    .ok()
                    .filter(|b| (2..=36).contains(b)),
                None => Some(10),
            }
            .ok_or_else(|| EvalError::Value("int() base must be >= 2 and <= 36".into()))?;
            parse_int(s, base).map(Value::Int).ok_or_else(|| {
                EvalError::Value(format!("invalid literal for int() with base {base}: '{s}'"))
            })
        }
        (_, Some(_)) => Err(EvalError::Type(
            "int() can't convert non-string with explicit base".into(),
        )),
        (other, None) => match other.as_num() {
            Some(Num::Int(i)) => Ok(Value::Int(i)),
            Some(Num::Float(f)) => math::float_to_int(f.trunc()),
            None => Err(EvalError::Type(format!(
                "int() argument must be a string or a number, not '{}'",
                other.type_name()
            ))),
        },
    }
}

fn round(args: &[Value]) -> Result<Value, EvalError> {
    arity("round", args, 1, 2)?;
    let digits = match args.get(1) {
        None | Some(Value::None) => None,
        Some(d) => Some(d.as_index()?),
    };
    match (args[0].as_num(), digits) {
        (Some(Num::Int(i)), _) => Ok(Value::Int(i)),
        (Some(Num::Float(f)), None) => math::float_to_int(f.round_ties_even()),
        (Some(Num::Float(f)), Some(_)) if !f.is_finite() => Ok(Value::Float(f)),
        (Some(Num::Float(f)), Some(n)) if n >= 0 => {
            let text = format!("{:.*}", usize::try_from(n.min(340)).unwrap_or(0), f);
            Ok(Value::Float(text.parse().unwrap_or(f)))
        }
        (Some(Num::Float(f)), Some(n)) => {
            let scale = 10f64.powi(i32::try_from(-n).unwrap_or(400));
            Ok(Value::Float((f / scale).round_ties_even() * scale))
        }
        (None, _) => Err(EvalError::Type(format!(
            "type {} doesn't define __round__ method",
            args[0].type_name()
        ))),
    }
}

fn min_max(name: &str, args: &[Value], want_max: bool) -> Result<Value, EvalError> {
    let items = if args.len() == 1 {
        iterate(&args[0])?
    } else {
        args.to_vec()
    };
    let mut best: Option<Value> = None;
    for item in items {
        best = Some(match best {
            None => item,
            Some(b) => {
                let ord = py_cmp(&item, &b, if want_max { ">" } else { "<" })?;
                let better = if want_max {
                    ord == Some(std::cmp::Ordering::Greater)
                } else {
                    ord == Some(std::cmp::Ordering::Less)
                };
                if better { item } else { b }
            }
        });
    }
    best.ok_or_else(|| EvalError::Value(format!("{name}() arg is an empty sequence")))
}

fn list(items: Vec<Value>) -> Value {
    Value::List(Rc::new(items))
}

fn make_range(args: &[Value]) -> Result<Value, EvalError> {
    arity("range", args, 1, 3)?;
    let n: Vec<i64> = args.iter().map(Value::as_index).collect::<Result<_, _>>()?;
    let (start, stop, step) = match n.as_slice() {
        [stop] => (0, *stop, 1),
        [start, stop] => (*start, *stop, 1),
        [start, stop, step] => (*start, *stop, *step),
        _ => return Err(EvalError::Type("range() expects 1 to 3 arguments".into())),
    };
    if step == 0 {
        return Err(EvalError::Value("range() arg 3 must not be zero".into()));
    }
    let len = if step > 0 {
        (i128::from(stop) - i128::from(start) + i128::from(step) - 1) / i128::from(step)
    } else {
        (i128::from(start) - i128::from(stop) - i128::from(step) - 1) / -i128::from(step)
    };
    if len > 1_000_000 {
        return Err(EvalError::Value("range too large".into()));
    }
    let items =
        (0..len.max(0)).map(|k| Value::Int((i128::from(start) + k * i128::from(step)) as i64));
    Ok(list(items.collect()))
}

fn dotify(v: &Value) -> Value {
    match v {
        Value::Dict(d) => Value::Dict(Rc::new(Dict {
            entries: d
                .entries
                .iter()
                .map(|(k, v)| (k.clone(), dotify(v)))
                .collect(),
            dotted: true,
        })),
        Value::List(items) => list(items.iter().map(dotify).collect()),
        other => other.clone(),
    }
}

fn tokenize(args: &[Value], kwargs: &[(String, Value)]) -> Result<Value, EvalError> {
    arity("tokenize", args, 1, 3)?;
    let Value::Str(s) = &args[0] else {
        return Err(EvalError::Type("tokenize() expects a string".into()));
    };
    let sep = match args.get(1).or(kwarg(kwargs, "sep")) {
        Some(Value::Str(sep)) => sep.to_string(),
        _ => ",; ".to_string(),
    };
    let skip_empty = args
        .get(2)
        .or(kwarg(kwargs, "skip_empty"))
        .is_none_or(Value::truthy);
    let parts = s
        .split(|c| sep.contains(c))
        .filter(|p| !skip_empty || !p.is_empty())
        .map(Value::str)
        .collect();
    Ok(list(parts))
}

/// The error for a name that is not a callable builtin.
fn unavailable(name: &str) -> EvalError {
    EvalError::Type(format!("function '{name}' is not available here"))
}

/// The single argument of a one-argument builtin.
fn one(name: &str, args: &[Value]) -> Result<Value, EvalError> {
    arity(name, args, 1, 1)?;
    Ok(args[0].clone())
}

/// Type conversions and inspection: `len`, `str`, `repr`, `float`, `int`,
/// `bool`, `xacro.dotify`.
fn call_conversion(
    name: &str,
    args: &[Value],
    kwargs: &[(String, Value)],
) -> Result<Value, EvalError> {
    match name {
        "len" => match one(name, args)? {
            Value::Str(s) => Ok(Value::Int(s.chars().count() as i64)),
            Value::List(l) | Value::Tuple(l) => Ok(Value::Int(l.len() as i64)),
            Value::Dict(d) => Ok(Value::Int(d.entries.len() as i64)),
            other => Err(EvalError::Type(format!(
                "object of type '{}' has no len()",
                other.type_name()
            ))),
        },
        "str" if args.is_empty() => Ok(Value::str("")),
        "str" => Ok(Value::str(one(name, args)?.to_py_str())),
        "repr" => Ok(Value::str(one(name, args)?.repr())),
        "float" if args.is_empty() => Ok(Value::Float(0.0)),
        "float" => to_float(&one(name, args)?),
        "int" if args.is_empty() => Ok(Value::Int(0)),
        "int" => {
            arity(name, args, 1, 2)?;
            to_int(&args[0], args.get(1).or(kwarg(kwargs, "base")))
        }
        "bool" if args.is_empty() => Ok(Value::Bool(false)),
        "bool" => Ok(Value::Bool(one(name, args)?.truthy())),
        "xacro.dotify" => Ok(dotify(&one(name, args)?)),
        other => Err(unavailable(other)),
    }
}

/// Numeric reductions: `abs`, `min`, `max`, `round`, `sum`, `any`, `all`.
fn call_numeric(name: &str, args: &[Value]) -> Result<Value, EvalError> {
    match name {
        "abs" => match one(name, args)?.as_num() {
            Some(Num::Int(i)) => i
                .checked_abs()
                .map(Value::Int)
                .ok_or_else(|| EvalError::Value("integer overflow".into())),
            Some(Num::Float(f)) => Ok(Value::Float(f.abs())),
            None => Err(EvalError::Type(format!(
                "bad operand type for abs(): '{}'",
                args[0].type_name()
            ))),
        },
        "min" | "max" if args.is_empty() => Err(EvalError::Type(format!(
            "{name} expected at least 1 argument"
        ))),
        "min" => min_max(name, args, false),
        "max" => min_max(name, args, true),
        "round" => round(args),
        "sum" => {
            arity(name, args, 1, 2)?;
            let mut acc = args.get(1).cloned().unwrap_or(Value::Int(0));
            for item in iterate(&args[0])? {
                acc = super::ops::binary(super::parser::BinOp::Add, &acc, &item)?;
            }
            Ok(acc)
        }
        "any" => Ok(Value::Bool(
            iterate(&one(name, args)?)?.iter().any(Value::truthy),
        )),
        "all" => Ok(Value::Bool(
            iterate(&one(name, args)?)?.iter().all(Value::truthy),
        )),
        other => Err(unavailable(other)),
    }
}

/// `sorted(iterable, reverse=...)`.
fn sorted(args: &[Value], kwargs: &[(String, Value)]) -> Result<Value, EvalError> {
    let mut items = iterate(&one("sorted", args)?)?;
    let mut err = None;
    items.sort_by(|a, b| match py_cmp(a, b, "<") {
        Ok(o) => o.unwrap_or(std::cmp::Ordering::Equal),
        Err(e) => {
            err.get_or_insert(e);
            std::cmp::Ordering::Equal
        }
    });
    if let Some(e) = err {
        return Err(e);
    }
    if kwarg(kwargs, "reverse").is_some_and(Value::truthy) {
        items.reverse();
    }
    Ok(list(items))
}

/// `dict()`, `dict(mapping)`, `dict(pairs)`, plus keyword entries.
fn make_dict(args: &[Value], kwargs: &[(String, Value)]) -> Result<Value, EvalError> {
    let mut d = Dict::default();
    if let Some(src) = args.first() {
        match src {
            Value::Dict(other) => d.entries = other.entries.clone(),
            other => {
                for pair in iterate(other)? {
                    match iterate(&pair)?.as_slice() {
                        [k, v] => d.insert(k.clone(), v.clone()),
                        _ => {
                            return Err(EvalError::Value(
                                "dictionary update sequence element has wrong length".into(),
                            ));
                        }
                    }
                }
            }
        }
    }
    for (k, v) in kwargs {
        d.insert(Value::str(k.as_str()), v.clone());
    }
    Ok(Value::Dict(Rc::new(d)))
}

/// `map(func, *iterables)`: calls `func` through `host`.
fn map_builtin(args: &[Value], host: &mut dyn Host) -> Result<Value, EvalError> {
    arity("map", args, 2, 8)?;
    let seqs: Vec<Vec<Value>> = args[1..].iter().map(iterate).collect::<Result<_, _>>()?;
    let n = seqs.iter().map(Vec::len).min().unwrap_or(0);
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let row: Vec<Value> = seqs.iter().map(|s| s[i].clone()).collect();
        out.push(call(&args[0], &row, &[], host)?);
    }
    Ok(list(out))
}

/// Sequence builders: `list`, `tuple`, `reversed`, `sorted`, `range`, `zip`,
/// `enumerate`, `map`.
fn call_sequence(
    name: &str,
    args: &[Value],
    kwargs: &[(String, Value)],
    host: &mut dyn Host,
) -> Result<Value, EvalError> {
    match name {
        "list" if args.is_empty() => Ok(list(Vec::new())),
        "list" => Ok(list(iterate(&one(name, args)?)?)),
        "tuple" if args.is_empty() => Ok(Value::Tuple(Rc::new(Vec::new()))),
        "tuple" => Ok(Value::Tuple(Rc::new(iterate(&one(name, args)?)?))),
        "reversed" => {
            let mut items = iterate(&one(name, args)?)?;
            items.reverse();
            Ok(list(items))
        }
        "sorted" => sorted(args, kwargs),
        "range" => make_range(args),
        "zip" => {
            let seqs: Vec<Vec<Value>> = args.iter().map(iterate).collect::<Result<_, _>>()?;
            let n = seqs.iter().map(Vec::len).min().unwrap_or(0);
            let rows =
                (0..n).map(|i| Value::Tuple(Rc::new(seqs.iter().map(|s| s[i].clone()).collect())));
            Ok(list(rows.collect()))
        }
        "enumerate" => {
            let items = iterate(&one(name, args)?)?;
            let rows = items.into_iter().enumerate();
            Ok(list(
                rows.map(|(i, v)| Value::Tuple(Rc::new(vec![Value::Int(i as i64), v])))
                    .collect(),
            ))
        }
        "map" => map_builtin(args, host),
        other => Err(unavailable(other)),
    }
}

/// Calls a pure built-in function.
pub(crate) fn call_builtin(
    name: &str,
    args: &[Value],
    kwargs: &[(String, Value)],
    host: &mut dyn Host,
) -> Result<Value, EvalError> {
    if let Some(f) = name.strip_prefix("math.") {
        return math::call(f, args);
    }
    match name {
        "len" | "str" | "repr" | "float" | "int" | "bool" | "xacro.dotify" => {
            call_conversion(name, args, kwargs)
        }
        "abs" | "min" | "max" | "round" | "sum" | "any" | "all" => call_numeric(name, args),
        "list" | "tuple" | "reversed" | "sorted" | "range" | "zip" | "enumerate" | "map" => {
            call_sequence(name, args, kwargs, host)
        }
        "dict" => make_dict(args, kwargs),
        "xacro.tokenize" => tokenize(args, kwargs),
        other => Err(unavailable(other)),
    }
}

/// Calls a callable value.
pub(crate) fn call(
    callee: &Value,
    args: &[Value],
    kwargs: &[(String, Value)],
    host: &mut dyn Host,
) -> Result<Value, EvalError> {
    match callee {
        Value::Func(name) => {
            if let Some(v) = host.call(name, args, kwargs)? {
                return Ok(v);
            }
            call_builtin(name, args, kwargs, host)
        }
        Value::Method(recv, name) => call_method(recv, name, args, kwargs),
        other => Err(EvalError::Type(format!(
            "'{}' object is not callable",
            other.type_name()
        ))),
    }
}
