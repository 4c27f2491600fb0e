//! String formatting as Python does it: `'%5.2f' % x` and `'{:.3f}'.format(x)` (the `repr` of a
//! float is in [`super::repr`]).

use super::EvalError;
use super::repr::float_repr;
use super::value::{Num, Value};

/// A parsed conversion spec: flags, width, precision and type character.
#[derive(Default)]
struct Spec {
    left: bool,
    plus: bool,
    space: bool,
    zero: bool,
    alt: bool,
    fill: Option<char>,
    align: Option<char>,
    width: usize,
    precision: Option<usize>,
    kind: char,
}

/// Formats `x` in exponent notation with `prec` digits after the point and
/// Python's two-digit exponent (`1.50e-05`).
fn fmt_exp(x: f64, prec: usize, upper: bool) -> String {
    let s = format!("{:.*e}", prec, x);
    let (mantissa, exp) = s.split_once('e').unwrap_or((s.as_str(), "0"));
    let exp: i32 = exp.parse().unwrap_or(0);
    let e = if upper { 'E' } else { 'e' };
    let esign = if exp < 0 { '-' } else { '+' };
    format!("{mantissa}{e}{esign}{:02}", exp.unsigned_abs())
}

/// Python's `%g` formatting.
fn fmt_general(x: f64, prec: usize, alt: bool, upper: bool) -> String {
    let p = prec.max(1);
    if x == 0.0 {
        return if alt {
            format!("{:.*}", p - 1, x)
        } else {
            format!("{x:.0}")
        };
    }
    let rounded = format!("{:.*e}", p - 1, x);
    let exp: i32 = rounded
        .split_once('e')
        .and_then(|(_, e)| e.parse().ok())
        .unwrap_or(0);
    let mut s = if exp >= -4 && exp < p as i32 {
        format!("{:.*}", (p as i32 - 1 - exp).max(0) as usize, x)
    } else {
        fmt_exp(x, p - 1, upper)
    };
    if !alt {
        let (mantissa, tail) = match s.find(['e', 'E']) {
            Some(i) => (s[..i].to_string(), s[i..].to_string()),
            None => (s.clone(), String::new()),
        };
        let mantissa = if mantissa.contains('.') {
            mantissa
                .trim_end_matches('0')
                .trim_end_matches('.')
                .to_string()
        } else {
            mantissa
        };
        s = mantissa + &tail;
    }
    s
}

fn format_number(value: &Value, spec: &Spec) -> Result<String, EvalError> {
    let num = value.as_num().ok_or_else(|| {
        EvalError::Type(format!(
            "a real number is required, not {}",
            value.type_name()
        ))
    })?;
    let body = match spec.kind {
        'd' | 'i' | 'x' | 'X' | 'o' | 'b' => {
            let i = match num {
                Num::Int(i) => i,
                Num::Float(f) if f.is_finite() => f.trunc() as i64,
                Num::Float(_) => {
                    return Err(EvalError::Value("cannot convert float to integer".into()));
                }
            };
            let mag = i.unsigned_abs();
            let digits = match spec.kind {
                'x' => format!("{}{mag:x}", if spec.alt { "0x" } else { "" }),
                'X' => format!("{}{mag:X}", if spec.alt { "0X" } else { "" }),
                'o' => format!("{}{mag:o}", if spec.alt { "0o" } else { "" }),
                'b' => format!("{}{mag:b}", if spec.alt { "0b" } else { "" }),
                _ => mag.to_string(),
            };
            return Ok(signed(i < 0, digits, spec));
        }
        _ => num.to_f64(),
    };
    let x = body;
    let prec = spec.precision.unwrap_or(6);
    let digits = if !x.is_finite() {
        let s = if x.is_nan() { "nan" } else { "inf" };
        if spec.kind.is_ascii_uppercase() {
            s.to_uppercase()
        } else {
            s.to_string()
        }
    } else {
        match spec.kind {
            'f' | 'F' | '%' => {
                let v = if spec.kind == '%' {
                    x.abs() * 100.0
                } else {
                    x.abs()
                };
                let s = format!("{:.*}", prec, v);
                let s = if spec.alt && prec == 0 { s + "." } else { s };
                if spec.kind == '%' { s + "%" } else { s }
            }
            'e' | 'E' => fmt_exp(x.abs(), prec, spec.kind == 'E'),
            'g' | 'G' => fmt_general(x.abs(), prec, spec.alt, spec.kind == 'G'),
            _ => float_repr(x.abs()),
        }
    };
    Ok(signed(
        x.is_sign_negative() && !(x == 0.0 && spec.kind == '%'),
        digits,
        spec,
    ))
}

fn signed(negative: bool, digits: String, spec: &Spec) -> String {
    let sign = if negative {
        "-"
    } else if spec.plus {
        "+"
    } else if spec.space {
        " "
    } else {
        ""
    };
    if spec.zero && !spec.left && spec.align.is_none() {
        let pad = spec
            .width
            .saturating_sub(sign.len() + digits.chars().count());
        return format!("{sign}{}{digits}", "0".repeat(pad));
    }
    format!("{sign}{digits}")
}

fn pad(s: String, spec: &Spec, default_right: bool) -> String {
    let len = s.chars().count();
    if len >= spec.width {
        return s;
    }
    let n = spec.width - len;
    let fill = spec.fill.unwrap_or(' ').to_string();
    let align = spec.align.unwrap_or(if spec.left {
        '<'
    } else if default_right {
        '>'
    } else {
        '<'
    });
    match align {
        '>' => fill.repeat(n) + &s,
        '^' => fill.repeat(n / 2) + &s + &fill.repeat(n - n / 2),
        _ => s + &fill.repeat(n),
    }
}

fn render(value: &Value, spec: &Spec) -> Result<String, EvalError> {
    match spec.kind {
        's' => Ok(pad(
            truncate(value.to_py_str(), spec.precision),
            spec,
            false,
        )),
        'r' | 'a' => Ok(pad(truncate(value.repr(), spec.precision), spec, false)),
        'c' => match value {
            Value::Str(s) if s.chars().count() == 1 => Ok(pad(s.to_string(), spec, false)),
            _ => match value.as_num() {
                Some(Num::Int(i)) => u32::try_from(i)
                    .ok()
                    .and_then(char::from_u32)
                    .map(|c| pad(c.to_string(), spec, false))
                    .ok_or_else(|| EvalError::Value("%c arg not in range".into())),
                _ => Err(EvalError::Type("%c requires int or char".into())),
            },
        },
        _ => Ok(pad(format_number(value, spec)?, spec, true)),
    }
}

fn truncate(s: String, precision: Option<usize>) -> String {
    match precision {
        Some(p) => s.chars().take(p).collect(),
        None => s,
    }
}

/// Python's `format % args` (printf-style string formatting).
pub(crate) fn percent_format(fmt: &str, args: &Value) -> Result<String, EvalError> {
    let positional: Vec<Value> = match args {
        Value::Tuple(items) => items.to_vec(),
        other => vec![other.clone()],
    };
    let mut next = 0;
    let mut out = String::new();
    let chars: Vec<char> = fmt.chars().collect();
    let mut i = 0;
    let bad = || EvalError::Value("unsupported format character in '%' format".into());
    while i < chars.len() {
        if chars[i] != '%' {
            out.push(chars[i]);
            i += 1;
            continue;
        }
        i += 1;
        let mut key = None;
        if chars.get(i) == Some(&'(') {
            let end = chars[i..].iter().position(|c| *c == ')').ok_or_else(bad)? + i;
            key = Some(chars[i + 1..end].iter().collect::<String>());
            i = end + 1;
        }
        let mut spec = Spec::default();
        while let Some(&c) = chars.get(i) {
            match c {
                '-' => spec.left = true,
                '+' => spec.plus = true,
                ' ' => spec.space = true,
                '0' => spec.zero = true,
                '#' => spec.alt = true,
                _ => break,
            }
            i += 1;
        }
        while let Some(d) = chars.get(i).and_then(|c| c.to_digit(10)) {
            spec.width = (spec.width * 10 + d as usize).min(10_000);
            i += 1;
        }
        if chars.get(i) == Some(&'.') {
            i += 1;
            let mut p = 0;
            while let Some(d) = chars.get(i).and_then(|c| c.to_digit(10)) {
                p = (p * 10 + d as usize).min(1_000);
                i += 1;
            }
            spec.precision = Some(p);
        }
        spec.kind = *chars.get(i).ok_or_else(bad)?;
        i += 1;
        if spec.kind == '%' {
            out.push('%');
            continue;
        }
        if !"sradifFeEgGxXoc".contains(spec.kind) {
            return Err(bad());
        }
        let value = match (&key, args) {
            (Some(k), Value::Dict(d)) => d
                .get(&Value::str(k.as_str()))
                .cloned()
                .ok_or_else(|| EvalError::Key(format!("'{k}'")))?,
            (Some(_), _) => return Err(EvalError::Type("format requires a mapping".into())),
            (None, _) => {
                let v = positional.get(next).cloned().ok_or_else(|| {
                    EvalError::Type("not enough arguments for format string".into())
                })?;
                next += 1;
                v
            }
        };
        out.push_str(&render(&value, &spec)?);
    }
    if key_free(args) && next < positional.len() {
        return Err(EvalError::Type(
            "not all arguments converted during string formatting".into(),
        ));
    }
    Ok(out)
}

fn key_free(args: &Value) -> bool {
    !matches!(args, Value::Dict(_))
}

/// Parses a `str.format` spec such as `>8.3f`.
fn parse_format_spec(spec_text: &str) -> Result<Spec, EvalError> {
    let chars: Vec<char> = spec_text.chars().collect();
    let mut spec = Spec::default();
    let mut i = 0;
    let is_align = |c: Option<&char>| matches!(c, Some('<') | Some('>') | Some('^') | Some('='));
    if chars.len() >= 2 && is_align(chars.get(1)) {
        spec.fill = Some(chars[0]);
        spec.align = Some(chars[1]);
        i = 2;
    } else if is_align(chars.first()) {
        spec.align = chars.first().copied();
        i = 1;
    }
    if let Some(c @ ('+' | ' ' | '-')) = chars.get(i) {
        spec.plus = *c == '+';
        spec.space = *c == ' ';
        i += 1;
    }
    if chars.get(i) == Some(&'#') {
        spec.alt = true;
        i += 1;
    }
    if chars.get(i) == Some(&'0') {
        spec.zero = true;
        i += 1;
    }
    while let Some(d) = chars.get(i).and_then(|c| c.to_digit(10)) {
        spec.width = (spec.width * 10 + d as usize).min(10_000);
        i += 1;
    }
    if chars.get(i) == Some(&'.') {
        i += 1;
        let mut p = 0;
        while let Some(d) = chars.get(i).and_then(|c| c.to_digit(10)) {
            p = (p * 10 + d as usize).min(1_000);
            i += 1;
        }
        spec.precision = Some(p);
    }
    spec.kind = chars.get(i).copied().unwrap_or('\0');
    if i + 1 < chars.len() || !"\0sdfFeEgGxXob%c".contains(spec.kind) {
        return Err(EvalError::Value(format!(
            "invalid format specifier '{spec_text}'"
        )));
    }
    Ok(spec)
}

/// Python's `template.format(*args, **kwargs)` for the common cases.
pub(crate) fn str_format(
    template: &str,
    args: &[Value],
    kwargs: &[(String, Value)],
) -> Result<String, EvalError> {
    let mut out = String::new();
    let mut auto = 0;
    let mut rest = template;
    while let Some(pos) = rest.find(['{', '}']) {
        out.push_str(&rest[..pos]);
        let tail = &rest[pos..];
        if tail.starts_with("{{") || tail.starts_with("}}") {
            out.push_str(&tail[..1]);
            rest = &tail[2..];
            continue;
        }
        if tail.starts_with('}') {
            return Err(EvalError::Value(
                "single '}' encountered in format string".into(),
            ));
        }
        let end = tail
            .find('}')
            .ok_or_else(|| EvalError::Value("single '{' encountered in format string".into()))?;
        let field = &tail[1..end];
        rest = &tail[end + 1..];
        let (name, spec_text) = field.split_once(':').unwrap_or((field, ""));
        let value = if name.is_empty() {
            auto += 1;
            args.get(auto - 1)
        } else if let Ok(n) = name.parse::<usize>() {
            args.get(n)
        } else {
            kwargs.iter().find(|(k, _)| k == name).map(|(_, v)| v)
        }
        .ok_or_else(|| EvalError::Key(format!("format field '{name}'")))?;
        let mut spec = parse_format_spec(spec_text)?;
        if spec.kind == '\0' {
            spec.kind = if value.as_num().is_some() && spec.precision.is_some() {
                'g'
            } else if matches!(value, Value::Int(_) | Value::Bool(_)) {
                'd'
            } else if matches!(value, Value::Float(_)) {
                'r'
            } else {
                's'
            };
        }
        let text = if spec.kind == 'r' {
            pad(format_number(value, &spec)?, &spec, true)
        } else {
            render(value, &spec)?
        };
        out.push_str(&text);
    }
    out.push_str(rest);
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::rc::Rc;

    #[test]
    fn percent_and_format() {
        let t = Value::Tuple(Rc::new(vec![Value::Int(7), Value::Float(0.5)]));
        assert_eq!(percent_format("%03d/%.2f", &t).unwrap(), "007/0.50");
        assert_eq!(percent_format("%s%%", &Value::str("a")).unwrap(), "a%");
        assert_eq!(percent_format("%g", &Value::Float(1e-5)).unwrap(), "1e-05");
        assert_eq!(percent_format("%g", &Value::Float(0.5)).unwrap(), "0.5");
        assert!(percent_format("%d %d", &Value::Int(1)).is_err());
        let args = [Value::Float(1.23456), Value::str("x")];
        assert_eq!(str_format("{:.3f}-{}", &args, &[]).unwrap(), "1.235-x");
        assert_eq!(str_format("{1}{0}", &args, &[]).unwrap(), "x1.23456");
        assert_eq!(str_format("{:>4}", &[Value::Int(5)], &[]).unwrap(), "   5");
        assert!(str_format("{", &args, &[]).is_err());
        assert!(str_format("{:zz}", &args, &[]).is_err());
    }
}
