//! Attribute access, subscripts, slices and the methods of `str`, `dict` and
//! `list`.

use std::rc::Rc;

use super::EvalError;
use super::format::str_format;
use super::host::Host;
use super::names::module_attr;
use super::value::{Value, py_eq};

const STR_METHODS: &[&str] = &[
    "split",
    "rsplit",
    "strip",
    "lstrip",
    "rstrip",
    "lower",
    "upper",
    "capitalize",
    "title",
    "replace",
    "startswith",
    "endswith",
    "join",
    "find",
    "rfind",
    "index",
    "count",
    "format",
    "isdigit",
    "isalpha",
    "isalnum",
    "isspace",
    "zfill",
    "splitlines",
    "ljust",
    "rjust",
];
const DICT_METHODS: &[&str] = &["keys", "values", "items", "get", "copy"];
const LIST_METHODS: &[&str] = &["index", "count", "copy"];

/// The items of an iterable value (dicts yield their keys).
pub(crate) fn iterate(v: &Value) -> Result<Vec<Value>, EvalError> {
    match v {
        Value::Str(s) => Ok(s.chars().map(|c| Value::str(c.to_string())).collect()),
        Value::List(items) | Value::Tuple(items) => Ok(items.to_vec()),
        Value::Dict(d) => Ok(d.entries.iter().map(|(k, _)| k.clone()).collect()),
        other => Err(EvalError::Type(format!(
            "'{}' object is not iterable",
            other.type_name()
        ))),
    }
}

fn no_attr(v: &Value, name: &str) -> EvalError {
    EvalError::Attribute(format!(
        "'{}' object has no attribute '{name}'",
        v.type_name()
    ))
}

/// `value.name`.
pub(crate) fn get_attr(value: &Value, name: &str, host: &mut dyn Host) -> Result<Value, EvalError> {
    let method = |table: &[&str]| {
        table
            .contains(&name)
            .then(|| Value::Method(Rc::new(value.clone()), Rc::from(name)))
    };
    match value {
        Value::Module(m) => module_attr(m, name)
            .ok_or_else(|| EvalError::Attribute(format!("module '{m}' has no attribute '{name}'"))),
        Value::Namespace(ns) => host
            .namespace_get(*ns, name)?
            .ok_or_else(|| EvalError::Undefined(name.to_string())),
        Value::Dict(d) => {
            if let Some(m) = method(DICT_METHODS) {
                return Ok(m);
            }
            if !d.dotted {
                return Err(no_attr(value, name));
            }
            d.get(&Value::str(name)).cloned().ok_or_else(|| {
                EvalError::Attribute(format!("The yaml dictionary has no key '{name}'"))
            })
        }
        Value::Str(_) => method(STR_METHODS).ok_or_else(|| no_attr(value, name)),
        Value::List(_) | Value::Tuple(_) => {
            method(LIST_METHODS).ok_or_else(|| no_attr(value, name))
        }
        Value::Float(f) if name == "real" => Ok(Value::Float(*f)),
        Value::Float(_) if name == "imag" => Ok(Value::Float(0.0)),
        _ => Err(no_attr(value, name)),
    }
}

fn wrap_index(i: i64, len: usize) -> Option<usize> {
    let len = i64::try_from(len).ok()?;
    let j = if i < 0 { i + len } else { i };
    if (0..len).contains(&j) {
        usize::try_from(j).ok()
    } else {
        None
    }
}

/// `value[index]`.
pub(crate) fn index(value: &Value, idx: &Value) -> Result<Value, EvalError> {
    match value {
        Value::List(items) | Value::Tuple(items) => {
            let i = idx.as_index()?;
            wrap_index(i, items.len())
                .map(|j| items[j].clone())
                .ok_or_else(|| {
                    EvalError::Index(format!("{} index out of range", value.type_name()))
                })
        }
        Value::Str(s) => {
            let chars: Vec<char> = s.chars().collect();
            let i = idx.as_index()?;
            wrap_index(i, chars.len())
                .map(|j| Value::str(chars[j].to_string()))
                .ok_or_else(|| EvalError::Index("string index out of range".into()))
        }
        Value::Dict(d) => d
            .get(idx)
            .cloned()
            .ok_or_else(|| EvalError::Key(idx.repr())),
        other => Err(EvalError::Type(format!(
            "'{}' object is not subscriptable",
            other.type_name()
        ))),
    }
}

/// Python's slice index adjustment: the selected positions.
fn slice_positions(len: usize, bounds: [Option<i64>; 3]) -> Result<Vec<usize>, EvalError> {
    let len = i64::try_from(len).unwrap_or(i64::MAX);
    let step = bounds[2].unwrap_or(1);
    if step == 0 {
        return Err(EvalError::Value("slice step cannot be zero".into()));
    }
    let clamp = |v: Option<i64>, default: i64| -> i64 {
        match v {
            None => default,
            Some(i) if i < 0 => {
                let j = i.saturating_add(len);
                if j < 0 {
                    if step < 0 { -1 } else { 0 }
                } else {
                    j
                }
            }
            Some(i) if i >= len => {
                if step < 0 {
                    len - 1
                } else {
                    len
                }
            }
            Some(i) => i,
        }
    };
    let (start, stop) = if step > 0 {
        (clamp(bounds[0], 0), clamp(bounds[1], len))
    } else {
        (clamp(bounds[0], len - 1), clamp(bounds[1], -1))
    };
    let mut out = Vec::new();
    let mut i = start;
    while (step > 0 && i < stop) || (step < 0 && i > stop) {
        out.push(usize::try_from(i).unwrap_or(0));
        i = match i.checked_add(step) {
            Some(n) => n,
            None => break,
        };
    }
    Ok(out)
}

/// `value[start:stop:step]`.
pub(crate) fn slice(value: &Value, bounds: [Option<i64>; 3]) -> Result<Value, EvalError> {
    match value {
        Value::List(items) => {
            let pos = slice_positions(items.len(), bounds)?;
            Ok(Value::List(Rc::new(
                pos.iter().map(|&i| items[i].clone()).collect(),
            )))
        }
        Value::Tuple(items) => {
            let pos = slice_positions(items.len(), bounds)?;
            Ok(Value::Tuple(Rc::new(
                pos.iter().map(|&i| items[i].clone()).collect(),
            )))
        }
        Value::Str(s) => {
            let chars: Vec<char> = s.chars().collect();
            let pos = slice_positions(chars.len(), bounds)?;
            Ok(Value::str(
                pos.iter().map(|&i| chars[i]).collect::<String>(),
            ))
        }
        other => Err(EvalError::Type(format!(
            "'{}' object is not subscriptable",
            other.type_name()
        ))),
    }
}

fn str_arg<'a>(args: &'a [Value], i: usize, method: &str) -> Result<Option<&'a str>, EvalError> {
    match args.get(i) {
        None | Some(Value::None) => Ok(None),
        Some(Value::Str(s)) => Ok(Some(s)),
        Some(other) => Err(EvalError::Type(format!(
            "{method}() argument must be str, not {}",
            other.type_name()
        ))),
    }
}

fn strs(items: impl Iterator<Item = String>) -> Value {
    Value::List(Rc::new(items.map(Value::str).collect()))
}

fn split(s: &str, sep: Option<&str>, max: i64, from_right: bool) -> Result<Value, EvalError> {
    let max = usize::try_from(max).unwrap_or(usize::MAX);
    match sep {
        Some("") => Err(EvalError::Value("empty separator".into())),
        Some(sep) if from_right => {
            let mut parts: Vec<String> = s
                .rsplitn(max.saturating_add(1), sep)
                .map(String::from)
                .collect();
            parts.reverse();
            Ok(strs(parts.into_iter()))
        }
        Some(sep) => Ok(strs(s.splitn(max.saturating_add(1), sep).map(String::from))),
        None => {
            let words: Vec<&str> = s.split_whitespace().collect();
            if words.len() <= max {
                return Ok(strs(words.into_iter().map(String::from)));
            }
            // limited whitespace split: keep the remainder (trimmed on the split side)
            let mut rest = if from_right {
                s.trim_end()
            } else {
                s.trim_start()
            };
            let mut parts = Vec::new();
            for _ in 0..max {
                let found = if from_right {
                    rest.rfind(char::is_whitespace)
                } else {
                    rest.find(char::is_whitespace)
                };
                let Some(p) = found else { break };
                if from_right {
                    parts.push(rest[p..].trim().to_string());
                    rest = rest[..p].trim_end();
                } else {
                    parts.push(rest[..p].to_string());
                    rest = rest[p..].trim_start();
                }
            }
            parts.push(rest.to_string());
            if from_right {
                parts.reverse();
            }
            Ok(strs(parts.into_iter()))
        }
    }
}

/// The error for a method `str` does not have.
fn no_str_attr(name: &str) -> EvalError {
    EvalError::Attribute(format!("'str' object has no attribute '{name}'"))
}

/// The integer argument at `i` (`default` when absent).
fn int_arg(args: &[Value], i: usize, default: i64) -> Result<i64, EvalError> {
    args.get(i).map_or(Ok(default), Value::as_index)
}

/// `strip`, `lstrip`, `rstrip` (any other name ending in `strip` still has
/// its argument checked before it is reported as missing).
fn str_strip(s: &str, name: &str, args: &[Value]) -> Result<Value, EvalError> {
    let chars_arg = str_arg(args, 0, name)?;
    let strip_set = |c: char| chars_arg.map_or(c.is_whitespace(), |set| set.contains(c));
    match name {
        "strip" => Ok(Value::str(s.trim_matches(strip_set))),
        "lstrip" => Ok(Value::str(s.trim_start_matches(strip_set))),
        "rstrip" => Ok(Value::str(s.trim_end_matches(strip_set))),
        _ => Err(no_str_attr(name)),
    }
}

/// Case changes: `lower`, `upper`, `capitalize`, `title`.
fn str_case(s: &str, name: &str) -> Result<Value, EvalError> {
    match name {
        "lower" => Ok(Value::str(s.to_lowercase())),
        "upper" => Ok(Value::str(s.to_uppercase())),
        "capitalize" => {
            let mut c = s.chars();
            Ok(Value::str(match c.next() {
                Some(f) => f.to_uppercase().collect::<String>() + &c.as_str().to_lowercase(),
                None => String::new(),
            }))
        }
        "title" => {
            let mut out = String::new();
            let mut prev_alpha = false;
            for c in s.chars() {
                if prev_alpha {
                    out.extend(c.to_lowercase())
                } else {
                    out.extend(c.to_uppercase())
                }
                prev_alpha = c.is_alphabetic();
            }
            Ok(Value::str(out))
        }
        _ => Err(no_str_attr(name)),
    }
}

/// Padding to a width: `zfill`, `ljust`, `rjust`.
fn str_pad(s: &str, name: &str, args: &[Value]) -> Result<Value, EvalError> {
    let width = usize::try_from(int_arg(args, 0, 0)?)
        .unwrap_or(0)
        .min(100_000);
    let len = s.chars().count();
    let pad = width.saturating_sub(len);
    let fill = match str_arg(args, 1, name)? {
        Some(f) if f.chars().count() == 1 => f.to_string(),
        Some(_) => {
            return Err(EvalError::Type(
                "fill character must be one character".into(),
            ));
        }
        None => " ".to_string(),
    };
    Ok(Value::str(match name {
        "zfill" => {
            let (sign, digits) = match s.strip_prefix(['-', '+']) {
                Some(rest) => (&s[..1], rest),
                None => ("", s),
            };
            format!("{sign}{}{digits}", "0".repeat(pad))
        }
        "ljust" => format!("{s}{}", fill.repeat(pad)),
        _ => format!("{}{s}", fill.repeat(pad)),
    }))
}

/// Searches and tests: `startswith`, `endswith`, `find`, `rfind`, `index`,
/// `count`, `isdigit`, `isalpha`, `isalnum`, `isspace`.
fn str_search(s: &str, name: &str, args: &[Value]) -> Result<Value, EvalError> {
    match name {
        "startswith" | "endswith" => {
            let candidates = match args.first() {
                Some(Value::Tuple(items)) => items.to_vec(),
                Some(v) => vec![v.clone()],
                None => {
                    return Err(EvalError::Type(format!(
                        "{name}() takes at least 1 argument"
                    )));
                }
            };
            let mut hit = false;
            for c in candidates {
                let Value::Str(p) = c else {
                    return Err(EvalError::Type(format!("{name}() argument must be str")));
                };
                hit |= if name == "startswith" {
                    s.starts_with(&*p)
                } else {
                    s.ends_with(&*p)
                };
            }
            Ok(Value::Bool(hit))
        }
        "find" | "rfind" | "index" | "count" => {
            let Some(sub) = str_arg(args, 0, name)? else {
                return Err(EvalError::Type(format!("{name}() takes a string argument")));
            };
            if name == "count" {
                let n = if sub.is_empty() {
                    s.chars().count() + 1
                } else {
                    s.matches(sub).count()
                };
                return Ok(Value::Int(n as i64));
            }
            let byte_pos = if name == "rfind" {
                s.rfind(sub)
            } else {
                s.find(sub)
            };
            match byte_pos {
                Some(b) => Ok(Value::Int(s[..b].chars().count() as i64)),
                None if name == "index" => Err(EvalError::Value("substring not found".into())),
                None => Ok(Value::Int(-1)),
            }
        }
        "isdigit" => Ok(Value::Bool(
            !s.is_empty() && s.chars().all(|c| c.is_ascii_digit()),
        )),
        "isalpha" => Ok(Value::Bool(
            !s.is_empty() && s.chars().all(char::is_alphabetic),
        )),
        "isalnum" => Ok(Value::Bool(
            !s.is_empty() && s.chars().all(char::is_alphanumeric),
        )),
        "isspace" => Ok(Value::Bool(
            !s.is_empty() && s.chars().all(char::is_whitespace),
        )),
        _ => Err(no_str_attr(name)),
    }
}

/// Splitting, joining, replacing and formatting: `split`, `rsplit`,
/// `splitlines`, `join`, `replace`, `format`.
fn str_split_join(
    s: &str,
    name: &str,
    args: &[Value],
    kwargs: &[(String, Value)],
) -> Result<Value, EvalError> {
    match name {
        "split" | "rsplit" => {
            let sep = str_arg(args, 0, name)?;
            let max = match kwargs.iter().find(|(k, _)| k == "maxsplit") {
                Some((_, v)) => v.as_index()?,
                None => int_arg(args, 1, -1)?,
            };
            split(s, sep, max, name == "rsplit")
        }
        "splitlines" => Ok(strs(s.lines().map(String::from))),
        "join" => {
            let items = iterate(
                args.first()
                    .ok_or_else(|| EvalError::Type("join() takes 1 argument".into()))?,
            )?;
            let mut parts = Vec::with_capacity(items.len());
            for item in items {
                match item {
                    Value::Str(p) => parts.push(p.to_string()),
                    other => {
                        return Err(EvalError::Type(format!(
                            "sequence item: expected str instance, {} found",
                            other.type_name()
                        )));
                    }
                }
            }
            Ok(Value::str(parts.join(s)))
        }
        "replace" => {
            let (Some(old), Some(new)) = (str_arg(args, 0, name)?, str_arg(args, 1, name)?) else {
                return Err(EvalError::Type("replace() expects two strings".into()));
            };
            let count = int_arg(args, 2, -1)?;
            Ok(Value::str(match usize::try_from(count) {
                Ok(n) => s.replacen(old, new, n),
                Err(_) => s.replace(old, new),
            }))
        }
        "format" => Ok(Value::str(str_format(s, args, kwargs)?)),
        _ => Err(no_str_attr(name)),
    }
}

/// Calls the `str` method `name` on `s`.
fn str_method(
    s: &str,
    name: &str,
    args: &[Value],
    kwargs: &[(String, Value)],
) -> Result<Value, EvalError> {
    match name {
        "lower" | "upper" | "capitalize" | "title" => str_case(s, name),
        "zfill" | "ljust" | "rjust" => str_pad(s, name, args),
        "startswith" | "endswith" | "find" | "rfind" | "index" | "count" | "isdigit"
        | "isalpha" | "isalnum" | "isspace" => str_search(s, name, args),
        "split" | "rsplit" | "splitlines" | "join" | "replace" | "format" => {
            str_split_join(s, name, args, kwargs)
        }
        _ if name.ends_with("strip") => str_strip(s, name, args),
        _ => Err(no_str_attr(name)),
    }
}

/// Calls a bound method.
pub(crate) fn call_method(
    recv: &Value,
    name: &str,
    args: &[Value],
    kwargs: &[(String, Value)],
) -> Result<Value, EvalError> {
    match recv {
        Value::Str(s) => str_method(s, name, args, kwargs),
        Value::Dict(d) => match name {
            "keys" => Ok(Value::List(Rc::new(
                d.entries.iter().map(|(k, _)| k.clone()).collect(),
            ))),
            "values" => Ok(Value::List(Rc::new(
                d.entries.iter().map(|(_, v)| v.clone()).collect(),
            ))),
            "items" => Ok(Value::List(Rc::new(
                d.entries
                    .iter()
                    .map(|(k, v)| Value::Tuple(Rc::new(vec![k.clone(), v.clone()])))
                    .collect(),
            ))),
            "get" => {
                let key = args
                    .first()
                    .ok_or_else(|| EvalError::Type("get() takes a key".into()))?;
                Ok(d.get(key)
                    .cloned()
                    .unwrap_or_else(|| args.get(1).cloned().unwrap_or(Value::None)))
            }
            "copy" => Ok(Value::Dict(Rc::new((**d).clone()))),
            _ => Err(no_attr(recv, name)),
        },
        Value::List(items) | Value::Tuple(items) => match name {
            "index" => {
                let x = args
                    .first()
                    .ok_or_else(|| EvalError::Type("index() takes 1 argument".into()))?;
                items
                    .iter()
                    .position(|v| py_eq(v, x))
                    .map(|i| Value::Int(i as i64))
                    .ok_or_else(|| EvalError::Value(format!("{} is not in list", x.repr())))
            }
            "count" => {
                let x = args
                    .first()
                    .ok_or_else(|| EvalError::Type("count() takes 1 argument".into()))?;
                Ok(Value::Int(
                    items.iter().filter(|v| py_eq(v, x)).count() as i64
                ))
            }
            "copy" => Ok(recv.clone()),
            _ => Err(no_attr(recv, name)),
        },
        _ => Err(no_attr(recv, name)),
    }
}
