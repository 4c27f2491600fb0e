//! Evaluation of text with `${...}` expressions and `$(...)` substitutions
//! (Python xacro's `eval_text`), property lookup with lazy evaluation, and the
//! literal conversions xacro applies to property values.

use std::rc::Rc;

use super::dom::Loc;
use super::error::{ErrorKind, XacroError, suggest};
use super::expand::Expander;
use super::expr::EvalError;
use super::expr::builtins::{parse_float, parse_int};
use super::expr::host::{Host, Scope};
use super::expr::safe::safe_eval;
use super::expr::value::Value;
use super::scope::Entry;

/// Deepest chain of lazily evaluated properties.
const MAX_LAZY_DEPTH: usize = 400;

/// A piece of text: literal text, `${expr}`, `$(ext)` or an escaped `$$`.
#[derive(Debug, PartialEq)]
pub(crate) enum Piece<'a> {
    Text(&'a str),
    Expr { inner: &'a str, offset: usize },
    Ext { inner: &'a str, offset: usize },
}

/// Splits text like xacro's lexer: `$$+{`/`$$+(` (one `$` dropped),
/// `${...}` up to the first `}`, `$(...)` up to the first `)`, other text.
pub(crate) fn lex(text: &str) -> Result<Vec<Piece<'_>>, String> {
    let mut pieces = Vec::new();
    let mut i = 0;
    let b = text.as_bytes();
    while i < b.len() {
        if b[i] != b'$' {
            let end = text[i..].find('$').map_or(text.len(), |p| i + p);
            pieces.push(Piece::Text(&text[i..end]));
            i = end;
            continue;
        }
        let dollars = text[i..].bytes().take_while(|c| *c == b'$').count();
        let after = b.get(i + dollars).copied();
        if dollars >= 2 && matches!(after, Some(b'{') | Some(b'(')) {
            pieces.push(Piece::Text(&text[i + 1..i + dollars + 1]));
            i += dollars + 1;
            continue;
        }
        match (dollars, after) {
            (1, Some(open @ (b'{' | b'('))) => {
                let close = if open == b'{' { '}' } else { ')' };
                let Some(len) = text[i + 2..].find(close) else {
                    return Err(format!("invalid expression: {}", &text[i..]));
                };
                let inner = &text[i + 2..i + 2 + len];
                pieces.push(if open == b'{' {
                    Piece::Expr { inner, offset: i }
                } else {
                    Piece::Ext { inner, offset: i }
                });
                i += len + 3;
            }
            (1, _) => {
                // `$` followed by ordinary text, or a lone `$` at the end
                let end = text[i + 1..]
                    .find(['$', '{', '('])
                    .map_or(text.len(), |p| i + 1 + p);
                if end == i + 1 && end < text.len() {
                    return Err(format!("invalid expression: {}", &text[i..]));
                }
                pieces.push(Piece::Text(&text[i..end]));
                i = end;
            }
            _ => return Err(format!("invalid expression: {}", &text[i..])),
        }
    }
    Ok(pieces)
}

/// Python xacro's `Table._eval_literal`: unquote `'text'`, turn numbers and
/// booleans written as text into values.
pub(crate) fn eval_literal(v: Value) -> Value {
    let Value::Str(s) = &v else { return v };
    if s.len() >= 2 && s.starts_with('\'') && s.ends_with('\'') {
        return Value::str(&s[1..s.len() - 1]);
    }
    if s.contains('_') {
        return v;
    }
    if let Some(i) = parse_int(s, 10) {
        return Value::Int(i);
    }
    if let Some(f) = parse_float(s) {
        return Value::Float(f);
    }
    match &**s {
        "true" | "True" => Value::Bool(true),
        "false" | "False" => Value::Bool(false),
        _ => v,
    }
}

/// Python xacro's `get_boolean_value`, `None` when not a boolean.
pub(crate) fn boolean_value(v: &Value) -> Option<bool> {
    match v {
        Value::Str(s) => match &**s {
            "true" | "True" => Some(true),
            "false" | "False" => Some(false),
            other => parse_int(other, 10).map(|i| i != 0),
        },
        other => Some(other.truthy()),
    }
}

/// Where in `text` (starting at `loc`) byte `offset` lies.
fn loc_at(loc: &Loc, text: &str, offset: usize) -> Loc {
    let lines = text.get(..offset).map_or(0, |t| t.matches('\n').count());
    Loc {
        file: loc.file.clone(),
        line: loc.line + lines as u32,
    }
}

/// The expression host for `${...}`: property lookup in one table.
pub(crate) struct ExprHost<'e, 'o> {
    pub ex: &'e mut Expander<'o>,
    pub table: usize,
    pub loc: Loc,
}

impl Host for ExprHost<'_, '_> {
    fn lookup(&mut self, name: &str) -> Result<Option<Value>, EvalError> {
        self.ex.lookup(self.table, name)
    }

    fn namespace_get(&mut self, ns: usize, name: &str) -> Result<Option<Value>, EvalError> {
        self.ex.lookup(ns, name)
    }

    fn call(
        &mut self,
        func: &'static str,
        args: &[Value],
        kwargs: &[(String, Value)],
    ) -> Result<Option<Value>, EvalError> {
        let loc = self.loc.clone();
        self.ex.call_host(func, args, kwargs, &loc)
    }

    fn scope(&self) -> Scope {
        Scope::Xacro
    }
}

impl Expander<'_> {
    /// Looks a property up from table `t`, evaluating lazy values.
    pub(crate) fn lookup(&mut self, t: usize, name: &str) -> Result<Option<Value>, EvalError> {
        let Some(holder) = self.scopes.find(t, name) else {
            return Ok(None);
        };
        match self.scopes.get_local(holder, name).cloned() {
            None => Ok(None),
            Some(Entry::Value(v)) => Ok(Some(v)),
            Some(Entry::Block(_)) => Err(EvalError::Type(format!(
                "'{name}' is a block; insert it with <xacro:insert_block name=\"{}\"/>",
                name.trim_start_matches('*')
            ))),
            Some(Entry::Lazy { text, loc }) => {
                let key = (holder, name.to_string());
                if self.resolving.contains(&key) || self.resolving.len() >= MAX_LAZY_DEPTH {
                    let mut chain: Vec<&str> =
                        self.resolving.iter().map(|(_, n)| n.as_str()).collect();
                    chain.push(name);
                    let msg = format!(
                        "circular or too deep property definition: {}; consider lazy_eval=\"false\"",
                        chain.join(" -> ")
                    );
                    return Err(EvalError::Host(
                        self.error_at(&loc, ErrorKind::RecursionLimit(msg)),
                    ));
                }
                self.resolving.push(key);
                let result = self.eval_text(&text, holder, &loc);
                self.resolving.pop();
                let v = eval_literal(result.map_err(EvalError::Host)?);
                self.scopes.set(holder, name, Entry::Value(v.clone()));
                Ok(Some(v))
            }
        }
    }

    /// Turns an expression error into a located error.
    pub(crate) fn locate(
        &self,
        err: EvalError,
        written: &str,
        table: usize,
        loc: &Loc,
    ) -> XacroError {
        match err {
            EvalError::Host(e) if e.file().is_some() => e,
            EvalError::Host(e) => self.error_at(loc, e.into_kind()),
            EvalError::Undefined(name) => {
                let names = self.scopes.visible_names(table);
                let suggestion = suggest(&name, names.iter().map(String::as_str));
                self.error_at(
                    loc,
                    ErrorKind::UndefinedProperty {
                        name,
                        expr: written.into(),
                        suggestion,
                    },
                )
            }
            other => self.error_at(
                loc,
                ErrorKind::Expression {
                    expr: written.into(),
                    message: other.to_string(),
                },
            ),
        }
    }

    /// Evaluates text in table `t`: a single piece keeps its type, several
    /// pieces are joined with Python's `str()`.
    pub(crate) fn eval_text(
        &mut self,
        text: &str,
        t: usize,
        loc: &Loc,
    ) -> Result<Value, XacroError> {
        if !text.contains('$') {
            return Ok(Value::str(text));
        }
        let pieces = lex(text).map_err(|message| {
            self.error_at(
                loc,
                ErrorKind::Expression {
                    expr: text.into(),
                    message,
                },
            )
        })?;
        let mut results = Vec::with_capacity(pieces.len());
        for piece in pieces {
            match piece {
                Piece::Text(s) => results.push(Value::str(s)),
                Piece::Expr { inner, offset } => {
                    let here = loc_at(loc, text, offset);
                    let written = format!("${{{inner}}}");
                    let src = self.eval_text(inner, t, &here)?.to_py_str();
                    let mut host = ExprHost {
                        ex: self,
                        table: t,
                        loc: here.clone(),
                    };
                    let value = safe_eval(&src, &mut host)
                        .map_err(|e| self.locate(e, &written, t, &here))?;
                    results.push(value);
                }
                Piece::Ext { inner, offset } => {
                    let here = loc_at(loc, text, offset);
                    let written = format!("$({inner})");
                    let resolved = self.eval_text(inner, t, &here)?.to_py_str();
                    let value = self.substitute(&format!("$({resolved})"), &written, &here)?;
                    results.push(Value::str(value));
                }
            }
        }
        if results.len() == 1 {
            return Ok(results.pop().unwrap_or(Value::None));
        }
        Ok(Value::str(
            results.iter().map(Value::to_py_str).collect::<String>(),
        ))
    }

    /// Host functions of the `xacro` namespace.
    pub(crate) fn call_host(
        &mut self,
        func: &str,
        args: &[Value],
        kwargs: &[(String, Value)],
        loc: &Loc,
    ) -> Result<Option<Value>, EvalError> {
        let joined = || {
            args.iter()
                .map(Value::to_py_str)
                .collect::<Vec<_>>()
                .join(" ")
        };
        let host_err = |kind: ErrorKind| EvalError::Host(XacroError::new(kind));
        match func {
            "xacro.load_yaml" => {
                let [Value::Str(name)] = args else {
                    return Err(EvalError::Type("load_yaml() takes one file name".into()));
                };
                let path = self.abs_filename(name);
                self.included.push(path.clone());
                let text = std::fs::read_to_string(&path).map_err(|e| {
                    host_err(ErrorKind::Io {
                        path: path.clone(),
                        reason: e.to_string(),
                    })
                })?;
                super::yaml::load(&text, &path).map(Some).map_err(host_err)
            }
            "xacro.abs_filename" => match args {
                [Value::Str(name)] => Ok(Some(Value::str(
                    self.abs_filename(name).display().to_string(),
                ))),
                _ => Err(EvalError::Type("abs_filename() takes one file name".into())),
            },
            "xacro.arg" => {
                let [Value::Str(name)] = args else {
                    return Err(EvalError::Type("arg() takes one name".into()));
                };
                match self.arg_value(name) {
                    Some(v) => Ok(Some(Value::str(v.as_str()))),
                    None => Err(host_err(
                        self.undefined_arg(name, &format!("xacro.arg('{name}')")),
                    )),
                }
            }
            "xacro.message" | "xacro.warning" | "xacro.error" | "xacro.print_location" => {
                let level = func.trim_start_matches("xacro.");
                if level != "print_location" || !args.is_empty() {
                    self.warn(loc, format!("{level}: {}", joined()));
                }
                let _ = kwargs;
                Ok(Some(Value::str("")))
            }
            "xacro.fatal" => Err(host_err(ErrorKind::Fatal(joined()))),
            _ => Ok(None),
        }
    }

    /// Resolves `name` relative to the directory of the current file.
    pub(crate) fn abs_filename(&self, name: &str) -> std::path::PathBuf {
        let p = std::path::Path::new(name);
        if p.is_absolute() {
            return p.to_path_buf();
        }
        let base = self
            .filestack
            .last()
            .and_then(|f| f.parent().map(|d| d.to_path_buf()));
        base.unwrap_or_default().join(p)
    }

    /// The error for an undefined arg.
    pub(crate) fn undefined_arg(&self, name: &str, written: &str) -> ErrorKind {
        let suggestion = suggest(name, self.args.keys().map(String::as_str));
        ErrorKind::UndefinedArg {
            name: name.into(),
            expr: written.into(),
            suggestion,
        }
    }

    /// The current file.
    pub(crate) fn current_file(&self) -> Rc<std::path::PathBuf> {
        self.filestack.last().cloned().unwrap_or_default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lexes_like_xacro() {
        assert_eq!(
            lex("a${b}c$(d)$${e}$x$").unwrap(),
            vec![
                Piece::Text("a"),
                Piece::Expr {
                    inner: "b",
                    offset: 1
                },
                Piece::Text("c"),
                Piece::Ext {
                    inner: "d",
                    offset: 6
                },
                Piece::Text("${"),
                Piece::Text("e}"),
                Piece::Text("$x"),
                Piece::Text("$"),
            ]
        );
        assert!(lex("${unclosed").is_err());
        assert!(lex("$$x").is_err());
    }

    #[test]
    fn literals() {
        assert!(matches!(eval_literal(Value::str("12")), Value::Int(12)));
        assert!(matches!(eval_literal(Value::str("0.5")), Value::Float(f) if f == 0.5));
        assert!(matches!(
            eval_literal(Value::str("True")),
            Value::Bool(true)
        ));
        assert!(matches!(eval_literal(Value::str("1_000")), Value::Str(_)));
        assert_eq!(eval_literal(Value::str("'x y'")).to_py_str(), "x y");
        assert_eq!(boolean_value(&Value::str("1")), Some(true));
        assert_eq!(boolean_value(&Value::str("1.0")), None);
        assert_eq!(boolean_value(&Value::Float(0.0)), Some(false));
    }
}
