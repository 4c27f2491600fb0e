//! The evaluation of an expression as written in a document: parsed, checked for the names
//! Python xacro refuses, and evaluated.

use super::EvalError;
use super::eval::eval;
use super::host::Host;
use super::parser::{Expr, parse};
use super::value::Value;

/// Rejects names starting with `__`, as Python xacro's `safe_eval` does.
fn check_names(expr: &Expr) -> Result<(), EvalError> {
    if let Expr::Name(n) | Expr::Attr(_, n) = expr
        && n.starts_with("__")
    {
        return Err(EvalError::Syntax(format!("use of invalid name '{n}'")));
    }
    let all = |items: &[Expr]| items.iter().try_for_each(check_names);
    match expr {
        Expr::List(items) | Expr::Tuple(items) => all(items),
        Expr::Dict(entries) => entries
            .iter()
            .try_for_each(|(k, v)| check_names(k).and(check_names(v))),
        Expr::Unary(_, a) | Expr::Attr(a, _) => check_names(a),
        Expr::Binary(_, a, b) | Expr::And(a, b) | Expr::Or(a, b) | Expr::Index(a, b) => {
            check_names(a).and(check_names(b))
        }
        Expr::Compare(a, rest) => {
            check_names(a).and(rest.iter().try_for_each(|(_, e)| check_names(e)))
        }
        Expr::IfElse { cond, then, other } => check_names(cond)
            .and(check_names(then))
            .and(check_names(other)),
        Expr::Slice(a, parts) => {
            check_names(a).and(parts.iter().flatten().try_for_each(|p| check_names(p)))
        }
        Expr::Call(f, args, kwargs) => check_names(f)
            .and(all(args))
            .and(kwargs.iter().try_for_each(|(_, e)| check_names(e))),
        _ => Ok(()),
    }
}

/// Evaluates `src` as a Python expression against `host`, refusing names that start with `__`
/// (Python xacro's `safe_eval`).
pub(crate) fn safe_eval(src: &str, host: &mut dyn Host) -> Result<Value, EvalError> {
    let expr = parse(src.trim())?;
    check_names(&expr)?;
    eval(&expr, host)
}
