//! Python arithmetic: int/float promotion, true and floor division, modulo,
//! powers, sequence concatenation and repetition.

use std::rc::Rc;

use super::EvalError;
use super::format::percent_format;
use super::parser::{BinOp, UnOp};
use super::value::{Num, Value};

/// Largest sequence a `*` repetition may build.
const MAX_REPEAT_LEN: usize = 1_000_000;

fn overflow() -> EvalError {
    EvalError::Value("integer overflow (values beyond 64 bits are not supported)".into())
}

fn zero_div(what: &str) -> EvalError {
    EvalError::ZeroDivision(what.into())
}

fn unsupported(op: BinOp, a: &Value, b: &Value) -> EvalError {
    let sym = match op {
        BinOp::Add => "+",
        BinOp::Sub => "-",
        BinOp::Mul => "*",
        BinOp::Div => "/",
        BinOp::FloorDiv => "//",
        BinOp::Mod => "%",
        BinOp::Pow => "** or pow()",
        BinOp::BitAnd => "&",
        BinOp::BitOr => "|",
        BinOp::BitXor => "^",
        BinOp::Shl => "<<",
        BinOp::Shr => ">>",
    };
    if op == BinOp::Add && matches!(a, Value::Str(_)) {
        return EvalError::Type(format!(
            "can only concatenate str (not \"{}\") to str",
            b.type_name()
        ));
    }
    EvalError::Type(format!(
        "unsupported operand type(s) for {sym}: '{}' and '{}'",
        a.type_name(),
        b.type_name()
    ))
}

/// Python float floor division (CPython's `float_floor_div`).
fn float_floordiv(x: f64, y: f64) -> Result<f64, EvalError> {
    if y == 0.0 {
        return Err(zero_div("float floor division by zero"));
    }
    let m = x % y;
    let mut div = (x - m) / y;
    if m != 0.0 && ((y < 0.0) != (m < 0.0)) {
        div -= 1.0;
    }
    if div == 0.0 {
        return Ok(0.0f64.copysign(x / y));
    }
    let mut floor = div.floor();
    if div - floor > 0.5 {
        floor += 1.0;
    }
    Ok(floor)
}

/// Python float modulo (result has the sign of the divisor).
fn float_mod(x: f64, y: f64) -> Result<f64, EvalError> {
    if y == 0.0 {
        return Err(zero_div("float modulo"));
    }
    let m = x % y;
    Ok(if m != 0.0 {
        if (y < 0.0) != (m < 0.0) { m + y } else { m }
    } else {
        0.0f64.copysign(y)
    })
}

fn int_floordiv(a: i64, b: i64) -> Result<i64, EvalError> {
    if b == 0 {
        return Err(zero_div("integer division or modulo by zero"));
    }
    let q = a.checked_div(b).ok_or_else(overflow)?;
    Ok(if a % b != 0 && ((a < 0) != (b < 0)) {
        q - 1
    } else {
        q
    })
}

fn int_mod(a: i64, b: i64) -> Result<i64, EvalError> {
    if b == 0 {
        return Err(zero_div("integer division or modulo by zero"));
    }
    let r = a.checked_rem(b).unwrap_or(0);
    Ok(if r != 0 && ((r < 0) != (b < 0)) {
        r + b
    } else {
        r
    })
}

/// Python's `x ** y` for numbers.
pub(crate) fn power(a: Num, b: Num) -> Result<Value, EvalError> {
    if let (Num::Int(x), Num::Int(y)) = (a, b)
        && y >= 0
    {
        let exp = u32::try_from(y).map_err(|_| overflow())?;
        return x.checked_pow(exp).map(Value::Int).ok_or_else(overflow);
    }
    let (x, y) = (a.to_f64(), b.to_f64());
    if x == 0.0 && y < 0.0 {
        return Err(zero_div("0.0 cannot be raised to a negative power"));
    }
    if x < 0.0 && y.fract() != 0.0 && y.is_finite() {
        return Err(EvalError::Value(
            "negative number cannot be raised to a fractional power (complex result)".into(),
        ));
    }
    let r = x.powf(y);
    if r.is_infinite() && x.is_finite() && y.is_finite() {
        return Err(EvalError::Value("numerical result out of range".into()));
    }
    Ok(Value::Float(r))
}

fn repeat<T: Clone>(items: &[T], n: i64) -> Result<Vec<T>, EvalError> {
    let n = usize::try_from(n.max(0)).unwrap_or(0);
    if items.len().saturating_mul(n) > MAX_REPEAT_LEN {
        return Err(EvalError::Value("repeated sequence too large".into()));
    }
    Ok((0..n).flat_map(|_| items.iter().cloned()).collect())
}

fn arith(op: BinOp, x: Num, y: Num) -> Result<Value, EvalError> {
    use Num::{Float as F, Int as I};
    Ok(match (op, x, y) {
        (BinOp::Add, I(a), I(b)) => Value::Int(a.checked_add(b).ok_or_else(overflow)?),
        (BinOp::Sub, I(a), I(b)) => Value::Int(a.checked_sub(b).ok_or_else(overflow)?),
        (BinOp::Mul, I(a), I(b)) => Value::Int(a.checked_mul(b).ok_or_else(overflow)?),
        (BinOp::FloorDiv, I(a), I(b)) => Value::Int(int_floordiv(a, b)?),
        (BinOp::Mod, I(a), I(b)) => Value::Int(int_mod(a, b)?),
        (BinOp::Add, a, b) => Value::Float(a.to_f64() + b.to_f64()),
        (BinOp::Sub, a, b) => Value::Float(a.to_f64() - b.to_f64()),
        (BinOp::Mul, a, b) => Value::Float(a.to_f64() * b.to_f64()),
        (BinOp::Div, a, b) => {
            if b.to_f64() == 0.0 {
                return Err(zero_div("division by zero"));
            }
            Value::Float(a.to_f64() / b.to_f64())
        }
        (BinOp::FloorDiv, a, b) => Value::Float(float_floordiv(a.to_f64(), b.to_f64())?),
        (BinOp::Mod, a, b) => Value::Float(float_mod(a.to_f64(), b.to_f64())?),
        (BinOp::Pow, a, b) => power(a, b)?,
        (_, F(_), _) | (_, _, F(_)) => {
            return Err(EvalError::Type("bitwise operators need integers".into()));
        }
        (BinOp::BitAnd, I(a), I(b)) => Value::Int(a & b),
        (BinOp::BitOr, I(a), I(b)) => Value::Int(a | b),
        (BinOp::BitXor, I(a), I(b)) => Value::Int(a ^ b),
        (BinOp::Shl | BinOp::Shr, I(_), I(b)) if b < 0 => {
            return Err(EvalError::Value("negative shift count".into()));
        }
        (BinOp::Shl, I(a), I(b)) => {
            let r = u32::try_from(b)
                .ok()
                .and_then(|s| a.checked_shl(s))
                .ok_or_else(overflow)?;
            if r >> b != a {
                return Err(overflow());
            }
            Value::Int(r)
        }
        (BinOp::Shr, I(a), I(b)) => Value::Int(a >> b.min(63)),
    })
}

/// Evaluates a binary operator on two values.
pub(crate) fn binary(op: BinOp, a: &Value, b: &Value) -> Result<Value, EvalError> {
    if let (Value::Bool(x), Value::Bool(y)) = (a, b) {
        match op {
            BinOp::BitAnd => return Ok(Value::Bool(x & y)),
            BinOp::BitOr => return Ok(Value::Bool(x | y)),
            BinOp::BitXor => return Ok(Value::Bool(x ^ y)),
            _ => {}
        }
    }
    if let (Some(x), Some(y)) = (a.as_num(), b.as_num()) {
        return arith(op, x, y);
    }
    match (op, a, b) {
        (BinOp::Add, Value::Str(x), Value::Str(y)) => Ok(Value::str(format!("{x}{y}"))),
        (BinOp::Add, Value::List(x), Value::List(y)) => Ok(Value::List(Rc::new(
            x.iter().chain(y.iter()).cloned().collect(),
        ))),
        (BinOp::Add, Value::Tuple(x), Value::Tuple(y)) => Ok(Value::Tuple(Rc::new(
            x.iter().chain(y.iter()).cloned().collect(),
        ))),
        (BinOp::Mul, Value::Str(s), n) | (BinOp::Mul, n, Value::Str(s))
            if matches!(n, Value::Int(_) | Value::Bool(_)) =>
        {
            let n = n.as_index()?;
            let chars: Vec<char> = s.chars().collect();
            Ok(Value::str(
                repeat(&chars, n)?.into_iter().collect::<String>(),
            ))
        }
        (BinOp::Mul, Value::List(l), n) | (BinOp::Mul, n, Value::List(l))
            if matches!(n, Value::Int(_) | Value::Bool(_)) =>
        {
            Ok(Value::List(Rc::new(repeat(l, n.as_index()?)?)))
        }
        (BinOp::Mul, Value::Tuple(l), n) | (BinOp::Mul, n, Value::Tuple(l))
            if matches!(n, Value::Int(_) | Value::Bool(_)) =>
        {
            Ok(Value::Tuple(Rc::new(repeat(l, n.as_index()?)?)))
        }
        (BinOp::Mod, Value::Str(fmt), args) => Ok(Value::str(percent_format(fmt, args)?)),
        _ => Err(unsupported(op, a, b)),
    }
}

/// Evaluates a unary operator (`not` is handled by the evaluator).
pub(crate) fn unary(op: UnOp, v: &Value) -> Result<Value, EvalError> {
    let bad = || {
        EvalError::Type(format!(
            "bad operand type for unary operator: '{}'",
            v.type_name()
        ))
    };
    match (op, v.as_num()) {
        (UnOp::Not, _) => Ok(Value::Bool(!v.truthy())),
        (UnOp::Neg, Some(Num::Int(i))) => i.checked_neg().map(Value::Int).ok_or_else(overflow),
        (UnOp::Neg, Some(Num::Float(f))) => Ok(Value::Float(-f)),
        (UnOp::Pos, Some(Num::Int(i))) => Ok(Value::Int(i)),
        (UnOp::Pos, Some(Num::Float(f))) => Ok(Value::Float(f)),
        (UnOp::Invert, Some(Num::Int(i))) => Ok(Value::Int(!i)),
        _ => Err(bad()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn b(op: BinOp, x: Value, y: Value) -> String {
        match binary(op, &x, &y) {
            Ok(v) => v.to_py_str(),
            Err(e) => format!("error: {e}"),
        }
    }

    #[test]
    fn python_division_semantics() {
        assert_eq!(b(BinOp::Div, Value::Int(7), Value::Int(2)), "3.5");
        assert_eq!(b(BinOp::FloorDiv, Value::Int(7), Value::Int(2)), "3");
        assert_eq!(b(BinOp::FloorDiv, Value::Int(-7), Value::Int(2)), "-4");
        assert_eq!(b(BinOp::Mod, Value::Int(-7), Value::Int(2)), "1");
        assert_eq!(b(BinOp::Mod, Value::Int(7), Value::Int(-2)), "-1");
        assert_eq!(
            b(BinOp::FloorDiv, Value::Float(-7.0), Value::Int(2)),
            "-4.0"
        );
        assert_eq!(b(BinOp::Mod, Value::Float(-7.5), Value::Int(2)), "0.5");
        assert_eq!(b(BinOp::Div, Value::Int(4), Value::Int(2)), "2.0");
        assert!(b(BinOp::Div, Value::Int(1), Value::Int(0)).starts_with("error"));
        assert!(b(BinOp::FloorDiv, Value::Int(i64::MIN), Value::Int(-1)).starts_with("error"));
    }

    #[test]
    fn powers_and_overflow() {
        assert_eq!(b(BinOp::Pow, Value::Int(2), Value::Int(-1)), "0.5");
        assert_eq!(b(BinOp::Pow, Value::Int(2), Value::Int(10)), "1024");
        assert_eq!(b(BinOp::Pow, Value::Float(2.0), Value::Int(2)), "4.0");
        assert!(b(BinOp::Pow, Value::Int(10), Value::Int(100)).starts_with("error"));
        assert!(b(BinOp::Pow, Value::Int(0), Value::Int(-1)).starts_with("error"));
        assert!(b(BinOp::Pow, Value::Float(-8.0), Value::Float(0.5)).starts_with("error"));
        assert!(b(BinOp::Mul, Value::Int(i64::MAX), Value::Int(2)).starts_with("error"));
        assert!(b(BinOp::Shl, Value::Int(1), Value::Int(70)).starts_with("error"));
    }

    #[test]
    fn sequences() {
        assert_eq!(b(BinOp::Add, Value::str("a"), Value::str("b")), "ab");
        assert_eq!(b(BinOp::Mul, Value::str("ab"), Value::Int(2)), "abab");
        assert_eq!(b(BinOp::Mul, Value::Int(-1), Value::str("ab")), "");
        assert!(b(BinOp::Add, Value::str("a"), Value::Int(1)).contains("concatenate"));
        assert!(b(BinOp::Mul, Value::str("ab"), Value::Int(1 << 40)).starts_with("error"));
        assert_eq!(b(BinOp::Add, Value::Bool(true), Value::Int(1)), "2");
    }
}
