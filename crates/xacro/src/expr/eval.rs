//! Tree-walking interpreter for parsed expressions.

use std::rc::Rc;

use super::builtins::call;
use super::host::Host;
use super::methods::{self, get_attr, slice};
use super::names::global;
use super::parser::{CmpOp, Expr, UnOp};
use super::value::{Dict, Value, py_cmp, py_eq};
use super::{EvalError, ops};

/// Evaluates `expr`.
pub(crate) fn eval(expr: &Expr, host: &mut dyn Host) -> Result<Value, EvalError> {
    match expr {
        Expr::None => Ok(Value::None),
        Expr::Bool(b) => Ok(Value::Bool(*b)),
        Expr::Int(i) => Ok(Value::Int(*i)),
        Expr::Float(f) => Ok(Value::Float(*f)),
        Expr::Str(s) => Ok(Value::str(s.as_str())),
        Expr::Name(name) => lookup(name, host),
        Expr::List(items) => Ok(Value::List(Rc::new(eval_all(items, host)?))),
        Expr::Tuple(items) => Ok(Value::Tuple(Rc::new(eval_all(items, host)?))),
        Expr::Dict(entries) => {
            let mut d = Dict::default();
            for (k, v) in entries {
                let key = eval(k, host)?;
                check_hashable(&key)?;
                let value = eval(v, host)?;
                d.insert(key, value);
            }
            Ok(Value::Dict(Rc::new(d)))
        }
        Expr::Unary(UnOp::Not, inner) => Ok(Value::Bool(!eval(inner, host)?.truthy())),
        Expr::Unary(op, inner) => ops::unary(*op, &eval(inner, host)?),
        Expr::Binary(op, a, b) => {
            let x = eval(a, host)?;
            let y = eval(b, host)?;
            ops::binary(*op, &x, &y)
        }
        Expr::And(a, b) => {
            let x = eval(a, host)?;
            if x.truthy() { eval(b, host) } else { Ok(x) }
        }
        Expr::Or(a, b) => {
            let x = eval(a, host)?;
            if x.truthy() { Ok(x) } else { eval(b, host) }
        }
        Expr::IfElse { cond, then, other } => {
            if eval(cond, host)?.truthy() {
                eval(then, host)
            } else {
                eval(other, host)
            }
        }
        Expr::Compare(first, rest) => {
            let mut left = eval(first, host)?;
            for (op, e) in rest {
                let right = eval(e, host)?;
                if !compare(*op, &left, &right, host)? {
                    return Ok(Value::Bool(false));
                }
                left = right;
            }
            Ok(Value::Bool(true))
        }
        Expr::Attr(target, name) => {
            let value = eval(target, host)?;
            get_attr(&value, name, host)
        }
        Expr::Index(target, index) => {
            let value = eval(target, host)?;
            let index = eval(index, host)?;
            methods::index(&value, &index)
        }
        Expr::Slice(target, parts) => {
            let value = eval(target, host)?;
            let mut bounds = [None, None, None];
            for (slot, part) in bounds.iter_mut().zip(parts.iter()) {
                if let Some(p) = part {
                    match eval(p, host)? {
                        Value::None => {}
                        v => *slot = Some(v.as_index()?),
                    }
                }
            }
            slice(&value, bounds)
        }
        Expr::Call(func, args, kwargs) => {
            let callee = eval(func, host)?;
            let args = eval_all(args, host)?;
            let mut kw = Vec::with_capacity(kwargs.len());
            for (k, v) in kwargs {
                kw.push((k.clone(), eval(v, host)?));
            }
            call(&callee, &args, &kw, host)
        }
    }
}

fn eval_all(items: &[Expr], host: &mut dyn Host) -> Result<Vec<Value>, EvalError> {
    items.iter().map(|e| eval(e, host)).collect()
}

fn lookup(name: &str, host: &mut dyn Host) -> Result<Value, EvalError> {
    if let Some(v) = host.lookup(name)? {
        return Ok(v);
    }
    global(name, host.scope()).ok_or_else(|| EvalError::Undefined(name.to_string()))
}

fn check_hashable(key: &Value) -> Result<(), EvalError> {
    match key {
        Value::List(_) | Value::Dict(_) => Err(EvalError::Type(format!(
            "unhashable type: '{}'",
            key.type_name()
        ))),
        _ => Ok(()),
    }
}

fn contains(container: &Value, item: &Value, host: &mut dyn Host) -> Result<bool, EvalError> {
    match container {
        Value::Str(s) => match item {
            Value::Str(sub) => Ok(s.contains(&**sub)),
            _ => Err(EvalError::Type(format!(
                "'in <string>' requires string as left operand, not {}",
                item.type_name()
            ))),
        },
        Value::List(items) | Value::Tuple(items) => Ok(items.iter().any(|v| py_eq(v, item))),
        Value::Dict(d) => Ok(d.get(item).is_some()),
        Value::Namespace(ns) => match item {
            Value::Str(name) => Ok(host.namespace_get(*ns, name)?.is_some()),
            _ => Ok(false),
        },
        other => Err(EvalError::Type(format!(
            "argument of type '{}' is not iterable",
            other.type_name()
        ))),
    }
}

fn identical(a: &Value, b: &Value) -> bool {
    match (a, b) {
        (Value::None, Value::None) => true,
        (Value::Bool(x), Value::Bool(y)) => x == y,
        (Value::Int(x), Value::Int(y)) => x == y,
        (Value::Str(x), Value::Str(y)) => Rc::ptr_eq(x, y) || x == y,
        (Value::List(x), Value::List(y)) | (Value::Tuple(x), Value::Tuple(y)) => Rc::ptr_eq(x, y),
        (Value::Dict(x), Value::Dict(y)) => Rc::ptr_eq(x, y),
        (Value::Namespace(x), Value::Namespace(y)) => x == y,
        (Value::Func(x), Value::Func(y)) | (Value::Module(x), Value::Module(y)) => x == y,
        _ => false,
    }
}

fn compare(op: CmpOp, a: &Value, b: &Value, host: &mut dyn Host) -> Result<bool, EvalError> {
    use std::cmp::Ordering::{Equal, Greater, Less};
    Ok(match op {
        CmpOp::Eq => py_eq(a, b),
        CmpOp::Ne => !py_eq(a, b),
        CmpOp::In => contains(b, a, host)?,
        CmpOp::NotIn => !contains(b, a, host)?,
        CmpOp::Is => identical(a, b),
        CmpOp::IsNot => !identical(a, b),
        CmpOp::Lt => py_cmp(a, b, "<")? == Some(Less),
        CmpOp::Le => matches!(py_cmp(a, b, "<=")?, Some(Less | Equal)),
        CmpOp::Gt => py_cmp(a, b, ">")? == Some(Greater),
        CmpOp::Ge => matches!(py_cmp(a, b, ">=")?, Some(Greater | Equal)),
    })
}
