//! `$(...)` substitution args: `arg`, `find`, `env`, `optenv`, `dirname`,
//! `cwd` and `$(eval ...)` (roslaunch's `substitution_args` as used by xacro).

use super::dom::Loc;
use super::error::{ErrorKind, XacroError};
use super::expand::Expander;
use super::expr::EvalError;
use super::expr::builtins::{parse_float, parse_int};
use super::expr::host::{Host, Scope};
use super::expr::names::global;
use super::expr::safe::safe_eval;
use super::expr::value::Value;

const VALID: [&str; 5] = ["find", "env", "optenv", "dirname", "arg"];

/// The state machine of roslaunch's `_collect_args`: the contents of every
/// `$(...)` in `s`.
fn collect_args(s: &str) -> Result<Vec<String>, String> {
    #[derive(PartialEq)]
    enum St {
        Out,
        Dollar,
        Lp,
        In,
    }
    let mut state = St::Out;
    let mut buf = String::new();
    let mut args = Vec::new();
    for c in s.chars() {
        match c {
            '$' => match state {
                St::Out | St::Dollar => state = St::Dollar,
                _ => {
                    return Err(format!(
                        "Dollar signs \"$\" cannot be inside of substitution args [{s}]"
                    ));
                }
            },
            '(' => match state {
                St::Dollar => state = St::Lp,
                St::Out => {}
                _ => {
                    return Err(format!(
                        "Invalid left parenthesis \"(\" in substitution args [{s}]"
                    ));
                }
            },
            ')' => {
                if state == St::In {
                    args.push(std::mem::take(&mut buf));
                }
                state = St::Out;
            }
            _ if state == St::Dollar => state = St::Out,
            _ if state == St::Lp => state = St::In,
            _ => {}
        }
        if state == St::In {
            buf.push(c);
        }
    }
    Ok(args)
}

/// roslaunch's `convert_value(value, 'auto')`.
fn convert_auto(v: &str) -> Value {
    let num = if v.contains('.') {
        parse_float(v).map(Value::Float)
    } else {
        parse_int(v, 10).map(Value::Int)
    };
    if let Some(n) = num {
        return n;
    }
    match v.to_lowercase().as_str() {
        "true" => Value::Bool(true),
        "false" => Value::Bool(false),
        _ => Value::str(v),
    }
}

impl Expander<'_> {
    fn env_var(&self, name: &str) -> Option<String> {
        if self.opts.use_environment {
            std::env::var(name).ok()
        } else {
            None
        }
    }

    fn dirname(&self) -> String {
        let file = self.current_file();
        let dir = file
            .parent()
            .map(std::path::Path::to_path_buf)
            .unwrap_or_default();
        std::path::absolute(&dir)
            .unwrap_or(dir)
            .display()
            .to_string()
    }

    fn find_package(&mut self, pkg: &str) -> Result<String, ErrorKind> {
        match self.packages.find(pkg) {
            Some(dir) => Ok(dir.display().to_string()),
            None => Err(ErrorKind::PackageNotFound {
                package: pkg.to_string(),
            }),
        }
    }

    fn command(&mut self, a: &str, written: &str) -> Result<Option<String>, ErrorKind> {
        let parts: Vec<&str> = a.split(' ').filter(|p| !p.is_empty()).collect();
        let Some((&cmd, args)) = parts.split_first() else {
            return Err(ErrorKind::Substitution(format!(
                "empty substitution $({a})"
            )));
        };
        let one = || -> Result<&str, ErrorKind> {
            match args {
                [x] => Ok(x),
                _ => Err(ErrorKind::Substitution(format!(
                    "$({cmd} ...) takes exactly one argument [{a}]"
                ))),
            }
        };
        Ok(Some(match cmd {
            "arg" => {
                let name = one()?;
                match self.arg_value(name) {
                    Some(v) => v.clone(),
                    None => return Err(self.undefined_arg(name, written)),
                }
            }
            "find" => self.find_package(one()?)?,
            "env" => {
                let name = one()?;
                self.env_var(name).ok_or_else(|| {
                    ErrorKind::Substitution(format!("environment variable '{name}' is not set"))
                })?
            }
            "optenv" => {
                let Some((name, default)) = args.split_first() else {
                    return Err(ErrorKind::Substitution(format!(
                        "$(optenv var) needs a variable [{a}]"
                    )));
                };
                self.env_var(name).unwrap_or_else(|| default.join(" "))
            }
            "dirname" => self.dirname(),
            other => {
                return Err(ErrorKind::Substitution(format!(
                    "unknown substitution command '{other}' in $({a}); valid commands are {}",
                    VALID.join(", ")
                )));
            }
        }))
    }

    /// Resolves one `$(...)` substitution (after `${}` inside it were
    /// evaluated); `written` is the original text for messages.
    pub(crate) fn substitute(
        &mut self,
        s: &str,
        written: &str,
        loc: &Loc,
    ) -> Result<String, XacroError> {
        if s == "$(cwd)" {
            let cwd = std::env::current_dir().unwrap_or_default();
            return Ok(cwd.display().to_string());
        }
        if let Some(expr) = s.strip_prefix("$(eval ").and_then(|r| r.strip_suffix(')')) {
            return self.eval_substitution(expr, written, loc);
        }
        let mut resolved = s.to_string();
        for find_only in [false, true] {
            let args = collect_args(&resolved)
                .map_err(|m| self.error_at(loc, ErrorKind::Substitution(m)))?;
            for a in args {
                let cmd = a.split(' ').find(|p| !p.is_empty()).unwrap_or("");
                if find_only && cmd != "find" {
                    continue;
                }
                if let Some(v) = self
                    .command(&a, written)
                    .map_err(|k| self.error_at(loc, k))?
                {
                    resolved = resolved.replace(&format!("$({a})"), &v);
                }
            }
        }
        Ok(resolved)
    }

    fn eval_substitution(
        &mut self,
        expr: &str,
        written: &str,
        loc: &Loc,
    ) -> Result<String, XacroError> {
        let fail = |ex: &Self, message: String| {
            ex.error_at(
                loc,
                ErrorKind::Expression {
                    expr: written.to_string(),
                    message,
                },
            )
        };
        if expr.contains("__") {
            return Err(fail(
                self,
                "$(eval ...) may not contain double underscore expressions".into(),
            ));
        }
        let mut host = SubstHost { ex: self };
        match safe_eval(expr, &mut host) {
            Ok(v) => Ok(v.to_py_str()),
            Err(EvalError::Host(e)) if e.file().is_some() => Err(e),
            Err(EvalError::Host(e)) => Err(self.error_at(loc, e.into_kind())),
            Err(EvalError::Undefined(name)) => {
                Err(self.error_at(loc, self.undefined_arg(&name, written)))
            }
            Err(e) => Err(fail(self, e.to_string())),
        }
    }
}

/// Name resolution for `$(eval ...)`: functions first, then args.
struct SubstHost<'e, 'o> {
    ex: &'e mut Expander<'o>,
}

impl Host for SubstHost<'_, '_> {
    fn lookup(&mut self, name: &str) -> Result<Option<Value>, EvalError> {
        if global(name, Scope::Substitution).is_some() {
            return Ok(None);
        }
        Ok(self.ex.arg_value(name).map(|v| convert_auto(v)))
    }

    fn namespace_get(&mut self, _ns: usize, _name: &str) -> Result<Option<Value>, EvalError> {
        Ok(None)
    }

    fn call(
        &mut self,
        func: &'static str,
        args: &[Value],
        _kwargs: &[(String, Value)],
    ) -> Result<Option<Value>, EvalError> {
        let host = |k: ErrorKind| EvalError::Host(XacroError::new(k));
        let name = match args.first() {
            Some(Value::Str(s)) => s.to_string(),
            _ if func == "subst.dirname" => String::new(),
            _ => return Err(EvalError::Type(format!("{}() takes a string", &func[6..]))),
        };
        Ok(Some(match func {
            "subst.arg" => match self.ex.arg_value(&name) {
                Some(v) => convert_auto(v),
                None => {
                    return Err(host(
                        self.ex.undefined_arg(&name, &format!("arg('{name}')")),
                    ));
                }
            },
            "subst.find" => Value::str(self.ex.find_package(&name).map_err(host)?),
            "subst.env" => Value::str(self.ex.env_var(&name).ok_or_else(|| {
                host(ErrorKind::Substitution(format!(
                    "environment variable '{name}' is not set"
                )))
            })?),
            "subst.optenv" => {
                let default = args.get(1).map(Value::to_py_str).unwrap_or_default();
                Value::str(self.ex.env_var(&name).unwrap_or(default))
            }
            "subst.dirname" => Value::str(self.ex.dirname()),
            _ => return Ok(None),
        }))
    }

    fn scope(&self) -> Scope {
        Scope::Substitution
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn collects_args_like_roslaunch() {
        assert_eq!(
            collect_args("$(find a)/x/$(arg b)").unwrap(),
            vec!["find a", "arg b"]
        );
        assert_eq!(
            collect_args("no args ( here )").unwrap(),
            Vec::<String>::new()
        );
        assert!(collect_args("$(arg $(x))").is_err());
        assert!(matches!(convert_auto("1.5"), Value::Float(_)));
        assert!(matches!(convert_auto("3"), Value::Int(3)));
        assert!(matches!(convert_auto("TRUE"), Value::Bool(true)));
        assert!(matches!(convert_auto("1e3"), Value::Str(_)));
    }
}
