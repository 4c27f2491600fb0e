//! Python's `math` module (the part robot descriptions use).

use super::EvalError;
use super::value::{Num, Value};

/// One-argument float functions.
type UnaryFn = fn(f64) -> f64;

const UNARY: &[(&str, UnaryFn)] = &[
    ("sin", f64::sin),
    ("cos", f64::cos),
    ("tan", f64::tan),
    ("asin", f64::asin),
    ("acos", f64::acos),
    ("atan", f64::atan),
    ("sinh", f64::sinh),
    ("cosh", f64::cosh),
    ("tanh", f64::tanh),
    ("asinh", f64::asinh),
    ("acosh", f64::acosh),
    ("atanh", f64::atanh),
    ("sqrt", f64::sqrt),
    ("exp", f64::exp),
    ("expm1", f64::exp_m1),
    ("log10", f64::log10),
    ("log2", f64::log2),
    ("log1p", f64::ln_1p),
    ("fabs", f64::abs),
    ("degrees", f64::to_degrees),
    ("radians", f64::to_radians),
];

/// All other functions of the module (handled in [`call`]).
const OTHER: &[&str] = &[
    "floor",
    "ceil",
    "trunc",
    "log",
    "atan2",
    "pow",
    "hypot",
    "copysign",
    "fmod",
    "isnan",
    "isinf",
    "isfinite",
    "isclose",
    "factorial",
    "gcd",
    "modf",
];

/// Qualified names (`math.sin`) of every function, so values can hold a
/// `&'static str`.
const QUALIFIED: &[&str] = &[
    "math.sin",
    "math.cos",
    "math.tan",
    "math.asin",
    "math.acos",
    "math.atan",
    "math.sinh",
    "math.cosh",
    "math.tanh",
    "math.asinh",
    "math.acosh",
    "math.atanh",
    "math.sqrt",
    "math.exp",
    "math.expm1",
    "math.log10",
    "math.log2",
    "math.log1p",
    "math.fabs",
    "math.degrees",
    "math.radians",
    "math.floor",
    "math.ceil",
    "math.trunc",
    "math.log",
    "math.atan2",
    "math.pow",
    "math.hypot",
    "math.copysign",
    "math.fmod",
    "math.isnan",
    "math.isinf",
    "math.isfinite",
    "math.isclose",
    "math.factorial",
    "math.gcd",
    "math.modf",
];

/// Looks up a `math` constant or function by its bare name.
pub(crate) fn lookup(name: &str) -> Option<Value> {
    let constant = match name {
        "pi" => Some(std::f64::consts::PI),
        "e" => Some(std::f64::consts::E),
        "tau" => Some(std::f64::consts::TAU),
        "inf" => Some(f64::INFINITY),
        "nan" => Some(f64::NAN),
        _ => None,
    };
    if let Some(c) = constant {
        return Some(Value::Float(c));
    }
    QUALIFIED
        .iter()
        .find(|q| q.strip_prefix("math.") == Some(name))
        .map(|q| Value::Func(q))
}

fn domain() -> EvalError {
    EvalError::Value("math domain error".into())
}

fn range() -> EvalError {
    EvalError::Value("math range error".into())
}

/// Converts an integral float to an int, as `math.floor` and `int()` do.
pub(crate) fn float_to_int(f: f64) -> Result<Value, EvalError> {
    if f.is_nan() {
        return Err(EvalError::Value(
            "cannot convert float NaN to integer".into(),
        ));
    }
    if !(-9.223_372_036_854_775e18..9.223_372_036_854_775e18).contains(&f) {
        return Err(EvalError::Value(
            "integer too large (beyond 64 bits)".into(),
        ));
    }
    Ok(Value::Int(f as i64))
}

fn num(name: &str, v: &Value) -> Result<Num, EvalError> {
    v.as_num().ok_or_else(|| {
        EvalError::Type(format!(
            "math.{name}() must be a real number, not {}",
            v.type_name()
        ))
    })
}

fn float_arg(name: &str, args: &[Value], i: usize) -> Result<f64, EvalError> {
    let v = args
        .get(i)
        .ok_or_else(|| EvalError::Type(format!("math.{name}() missing argument {}", i + 1)))?;
    Ok(num(name, v)?.to_f64())
}

fn checked(x: f64, r: f64) -> Result<f64, EvalError> {
    if r.is_nan() && !x.is_nan() {
        Err(domain())
    } else if r.is_infinite() && x.is_finite() {
        Err(range())
    } else {
        Ok(r)
    }
}

/// Checks that `math.<name>()` got exactly `n` arguments.
fn expect(name: &str, args: &[Value], n: usize) -> Result<(), EvalError> {
    if args.len() == n {
        Ok(())
    } else {
        Err(EvalError::Type(format!(
            "math.{name}() takes {n} argument(s) ({} given)",
            args.len()
        )))
    }
}

/// A one-argument float function from [`UNARY`], with Python's domain and
/// range errors.
fn call_unary(name: &str, f: UnaryFn, args: &[Value]) -> Result<Value, EvalError> {
    expect(name, args, 1)?;
    let x = float_arg(name, args, 0)?;
    let r = f(x);
    // log of zero is a domain error in Python, not -inf
    if (name.starts_with("log") && x == 0.0 && name != "log1p") || (name == "log1p" && x == -1.0) {
        return Err(domain());
    }
    if name == "atanh" && x.abs() == 1.0 {
        return Err(domain());
    }
    checked(x, r).map(Value::Float)
}

/// `math.floor`, `math.ceil` and `math.trunc`: ints pass through, floats
/// become ints.
fn round_to_int(name: &str, args: &[Value]) -> Result<Value, EvalError> {
    expect(name, args, 1)?;
    match num(name, &args[0])? {
        Num::Int(i) => Ok(Value::Int(i)),
        Num::Float(f) => float_to_int(match name {
            "floor" => f.floor(),
            "ceil" => f.ceil(),
            _ => f.trunc(),
        }),
    }
}

/// `math.log(x)` and `math.log(x, base)`.
fn log(args: &[Value]) -> Result<Value, EvalError> {
    let name = "log";
    if args.is_empty() || args.len() > 2 {
        return Err(EvalError::Type("math.log() takes 1 or 2 arguments".into()));
    }
    let x = float_arg(name, args, 0)?;
    if x <= 0.0 {
        return Err(domain());
    }
    let r = match args.get(1) {
        Some(b) => {
            let b = num(name, b)?.to_f64();
            if b <= 0.0 || b == 1.0 {
                return Err(if b == 1.0 {
                    EvalError::ZeroDivision("float division by zero".into())
                } else {
                    domain()
                });
            }
            x.ln() / b.ln()
        }
        None => x.ln(),
    };
    Ok(Value::Float(r))
}

/// `math.pow(x, y)`, with Python's domain and range errors.
fn pow(x: f64, y: f64) -> Result<f64, EvalError> {
    if x == 0.0 && y < 0.0 {
        return Err(domain());
    }
    if x < 0.0 && y.fract() != 0.0 && y.is_finite() {
        return Err(domain());
    }
    let r = x.powf(y);
    if r.is_infinite() && x.is_finite() && y.is_finite() {
        return Err(range());
    }
    Ok(r)
}

/// The two-argument float functions: `atan2`, `pow`, `copysign`, `fmod`.
fn call_binary(name: &str, args: &[Value]) -> Result<Value, EvalError> {
    expect(name, args, 2)?;
    let (x, y) = (float_arg(name, args, 0)?, float_arg(name, args, 1)?);
    let r = match name {
        // math.atan2(y, x): the first argument is the ordinate
        "atan2" => x.atan2(y),
        "copysign" => x.copysign(y),
        "fmod" if y == 0.0 && !x.is_nan() => return Err(domain()),
        "fmod" => x % y,
        _ => pow(x, y)?,
    };
    Ok(Value::Float(r))
}

/// `math.hypot(*coordinates)`.
fn hypot(args: &[Value]) -> Result<Value, EvalError> {
    let mut acc = 0.0f64;
    for i in 0..args.len() {
        acc = acc.hypot(float_arg("hypot", args, i)?);
    }
    Ok(Value::Float(acc))
}

/// The float tests and splits: `isnan`, `isinf`, `isfinite`, `isclose`,
/// `modf`.
fn call_float_test(name: &str, args: &[Value]) -> Result<Value, EvalError> {
    match name {
        "isclose" => {
            expect(name, args, 2)?;
            let (a, b) = (float_arg(name, args, 0)?, float_arg(name, args, 1)?);
            Ok(Value::Bool(
                a == b || (a - b).abs() <= 1e-9 * a.abs().max(b.abs()),
            ))
        }
        "modf" => {
            expect(name, args, 1)?;
            let x = float_arg(name, args, 0)?;
            Ok(Value::Tuple(std::rc::Rc::new(vec![
                Value::Float(x.fract()),
                Value::Float(x.trunc()),
            ])))
        }
        _ => {
            expect(name, args, 1)?;
            let x = float_arg(name, args, 0)?;
            Ok(Value::Bool(match name {
                "isnan" => x.is_nan(),
                "isinf" => x.is_infinite(),
                _ => x.is_finite(),
            }))
        }
    }
}

/// `math.factorial(n)`.
fn factorial(args: &[Value]) -> Result<Value, EvalError> {
    expect("factorial", args, 1)?;
    let n = args[0].as_index()?;
    if n < 0 {
        return Err(EvalError::Value(
            "factorial() not defined for negative values".into(),
        ));
    }
    (1..=n)
        .try_fold(1i64, |acc, k| acc.checked_mul(k))
        .map(Value::Int)
        .ok_or_else(|| EvalError::Value("integer overflow".into()))
}

/// `math.gcd(*integers)`.
fn gcd(args: &[Value]) -> Result<Value, EvalError> {
    let mut g: i64 = 0;
    for a in args {
        let mut x = a.as_index()?.unsigned_abs();
        let mut y = g.unsigned_abs();
        while y != 0 {
            (x, y) = (y, x % y);
        }
        g = i64::try_from(x).map_err(|_| EvalError::Value("integer overflow".into()))?;
    }
    Ok(Value::Int(g))
}

/// Calls `math.<name>`.
pub(crate) fn call(name: &str, args: &[Value]) -> Result<Value, EvalError> {
    if let Some((_, f)) = UNARY.iter().find(|(n, _)| *n == name) {
        return call_unary(name, *f, args);
    }
    match name {
        "floor" | "ceil" | "trunc" => round_to_int(name, args),
        "log" => log(args),
        "atan2" | "pow" | "copysign" | "fmod" => call_binary(name, args),
        "hypot" => hypot(args),
        "isnan" | "isinf" | "isfinite" | "isclose" | "modf" => call_float_test(name, args),
        "factorial" => factorial(args),
        "gcd" => gcd(args),
        _ if OTHER.contains(&name) => Err(EvalError::Type(format!("math.{name}: bad arguments"))),
        _ => Err(EvalError::Attribute(format!(
            "module 'math' has no attribute '{name}'"
        ))),
    }
}
