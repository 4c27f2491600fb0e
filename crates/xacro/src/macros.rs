//! Macro definitions (`<xacro:macro name params>`) and calls
//! (`<xacro:NAME ...>`, `<xacro:call macro=...>`).

use std::collections::HashMap;
use std::rc::Rc;

use super::dom::{Element, Loc, Node};
use super::error::{ErrorKind, XacroError, suggest};
use super::expand::{Call, Expander, Frame};
use super::expr::value::Value;
use super::scope::{Entry, Macro, MacroEntry};
use super::text::eval_literal;

/// Deepest nesting of macro calls (a macro calling itself ends here).
const MAX_CALL_DEPTH: usize = 200;

/// Length of a macro parameter default at the start of `s`, if the default
/// is followed by whitespace or the end (Python xacro's `default_value`
/// regular expression).
fn default_len(s: &str) -> Option<usize> {
    let ends_ok = |at: usize| at == s.len() || s[at..].starts_with(char::is_whitespace);
    for (open, close) in [("${", '}'), ("$(", ')')] {
        if s.starts_with(open) {
            let mut from = open.len();
            while let Some(p) = s[from..].find(close) {
                let end = from + p + 1;
                if ends_ok(end) {
                    return Some(end);
                }
                from = end;
            }
        }
    }
    let mut i = 0;
    while i < s.len() {
        let rest = &s[i..];
        if let Some(q) = rest.chars().next().filter(|c| *c == '\'' || *c == '"') {
            match rest[1..].find(q) {
                Some(p) => i += p + 2,
                None => break,
            }
        } else {
            let run = rest
                .find(|c: char| c.is_whitespace() || c == '\'' || c == '"')
                .unwrap_or(rest.len());
            if run == 0 {
                break;
            }
            i += run;
        }
    }
    if ends_ok(i) { Some(i) } else { None }
}

/// One parameter of a macro's `params`: `(name, default, rest)` where the
/// default is `(forward with ^, default text)`.
type ParamSpec<'a> = (String, Option<(bool, Option<String>)>, &'a str);

/// Parses the first parameter spec of `s` (`name`, `name:=default`,
/// `name=default`, `name:=^`, `name:=^|default`, `*block`, `**block`).
pub(crate) fn parse_macro_arg(s: &str) -> ParamSpec<'_> {
    let t = s.trim_start();
    let name_end = t
        .find(|c: char| c.is_whitespace() || c == ':' || c == '=')
        .unwrap_or(t.len());
    let after = t[name_end..].trim_start();
    let assign = after.strip_prefix(":=").or_else(|| after.strip_prefix('='));
    if let Some(value) = assign.filter(|_| name_end > 0) {
        let value = value.trim_start();
        let (forward, value) = match value.strip_prefix('^') {
            Some(v) => (true, v.strip_prefix('|').unwrap_or(v)),
            None => (false, value),
        };
        if let Some(len) = default_len(value) {
            let default = (len > 0).then(|| value[..len].to_string());
            return (
                t[..name_end].to_string(),
                Some((forward, default)),
                value[len..].trim_start(),
            );
        }
    }
    let end = t.find(char::is_whitespace).unwrap_or(t.len());
    (t[..end].to_string(), None, t[end..].trim_start())
}

impl Expander<'_> {
    /// `<xacro:macro name params>`.
    pub(crate) fn define_macro(&mut self, e: &Element, macros: usize) -> Result<(), XacroError> {
        self.check_attrs(e, &["name", "params"]);
        let mut name = self.required(e, "name")?.to_string();
        let bad = |msg: String| self.error_at(&e.loc, ErrorKind::Directive(msg));
        if name == "call" {
            return Err(bad("invalid use of macro name 'call'".into()));
        }
        if name.contains('.') {
            return Err(bad(format!(
                "macro names must not contain '.' (reserved for namespaces): {name}"
            )));
        }
        if let Some(stripped) = name.strip_prefix("xacro:") {
            self.warn(
                &e.loc,
                format!("macro names must not contain prefix 'xacro:': {name}"),
            );
            name = stripped.to_string();
        }
        let mut params = Vec::new();
        let mut defaults = HashMap::new();
        let mut rest = e.attr("params").unwrap_or("");
        while !rest.trim().is_empty() {
            let (param, default, tail) = parse_macro_arg(rest);
            if let Some(d) = default {
                defaults.insert(param.clone(), d);
            }
            params.push(param);
            rest = tail;
        }
        let body = Rc::new(e.clone());
        self.macros.set(
            macros,
            &name,
            MacroEntry::Macro(Rc::new(Macro {
                name: name.clone(),
                params,
                defaults,
                body,
            })),
        );
        Ok(())
    }

    /// Finds a macro by (possibly namespaced) name: `(macro table, property
    /// table, macro)` to evaluate it in.
    fn resolve_macro(
        &mut self,
        full: &str,
        macros: usize,
        syms: usize,
    ) -> Option<(usize, usize, Rc<Macro>)> {
        if let Some(MacroEntry::Macro(m)) = self.macros.get(macros, full) {
            return Some((macros, syms, m));
        }
        let parts: Vec<&str> = full.split('.').collect();
        let (last, namespaces) = parts.split_last()?;
        if namespaces.is_empty() {
            return None;
        }
        let (mut mt, mut st) = (macros, syms);
        for ns in namespaces {
            mt = match self.macros.get(mt, ns)? {
                MacroEntry::Namespace(id) => id,
                MacroEntry::Macro(_) => return None,
            };
            st = match self.lookup(st, ns).ok()?? {
                Value::Namespace(id) => id,
                _ => return None,
            };
        }
        match self.macros.get(mt, last)? {
            MacroEntry::Macro(m) => Some((mt, st, m)),
            MacroEntry::Namespace(_) => None,
        }
    }

    /// A macro error located at the call `node`.
    fn macro_error(&self, node: &Element, msg: String) -> XacroError {
        self.error_at(&node.loc, ErrorKind::Macro(msg))
    }

    /// The macro name a call refers to (evaluating `macro=` for
    /// `<xacro:call>`), and the attribute that named it, if any.
    fn macro_call_name(
        &mut self,
        node: &Element,
        syms: usize,
    ) -> Result<(String, Option<&'static str>), XacroError> {
        let name = node.name["xacro:".len()..].to_string();
        if name != "call" {
            return Ok((name, None));
        }
        let text = self.required(node, "macro")?.to_string();
        let loc = Loc {
            file: node.loc.file.clone(),
            line: node.attr_node("macro").map_or(node.loc.line, |a| a.line),
        };
        let name = self.eval_text(&text, syms, &loc)?.to_py_str();
        Ok((name, Some("macro")))
    }

    /// Binds the call's attributes (evaluated in the caller's scope `syms`)
    /// to the parameters they name, removing those from `params`.
    fn bind_attr_params(
        &mut self,
        node: &Element,
        m: &Macro,
        params: &mut Vec<String>,
        skip_attr: Option<&str>,
        syms: usize,
        local_syms: usize,
    ) -> Result<(), XacroError> {
        for a in &node.attrs {
            if Some(a.name.as_str()) == skip_attr || a.name.starts_with("xmlns") {
                continue;
            }
            let Some(pos) = params.iter().position(|p| *p == a.name) else {
                let hint = suggest(&a.name, m.params.iter().map(String::as_str))
                    .map_or(String::new(), |s| format!("; did you mean '{s}'?"));
                return Err(self.macro_error(
                    node,
                    format!("macro '{}': unknown parameter '{}'{hint}", m.name, a.name),
                ));
            };
            params.remove(pos);
            let loc = Loc {
                file: node.loc.file.clone(),
                line: a.line,
            };
            let v = self.eval_text(&a.value, syms, &loc)?;
            self.scopes
                .set(local_syms, &a.name, Entry::Value(eval_literal(v)));
        }
        Ok(())
    }

    /// Binds the block parameters (`*name`) to the call's child elements,
    /// evaluated in the caller's scope, and removes them from `params`.
    fn bind_block_params(
        &mut self,
        node: &Element,
        m: &Macro,
        params: &mut Vec<String>,
        (syms, macros): (usize, usize),
        local_syms: usize,
    ) -> Result<(), XacroError> {
        let mut blocks = self.frame();
        self.eval_children(node, syms, macros, &mut blocks)?;
        let mut elements = blocks.nodes.into_iter().filter_map(|n| match n {
            Node::Element(e) => Some(e),
            _ => None,
        });
        for param in params.iter().filter(|p| p.starts_with('*')) {
            let Some(block) = elements.next() else {
                return Err(self.macro_error(
                    node,
                    format!("macro '{}': not enough blocks (missing '{param}')", m.name),
                ));
            };
            self.scopes
                .set(local_syms, param, Entry::Block(Rc::new(block)));
        }
        if let Some(extra) = elements.next() {
            return Err(self.macro_error(
                node,
                format!("macro '{}': unused block '{}'", m.name, extra.name),
            ));
        }
        params.retain(|p| !p.starts_with('*'));
        Ok(())
    }

    /// The value of a forwarded parameter (`name:=^` or `name:=^|default`):
    /// the caller's property, else a global name, else the default.
    fn forwarded_param(
        &mut self,
        node: &Element,
        m: &Macro,
        param: &str,
        default: Option<&str>,
        syms: usize,
    ) -> Result<Value, XacroError> {
        match self.lookup(syms, param) {
            Ok(Some(v)) => Ok(v),
            Ok(None) => match super::expr::names::global(param, super::expr::host::Scope::Xacro) {
                Some(v) => Ok(v),
                None => match default {
                    Some(d) => self.eval_text(d, syms, &node.loc),
                    None => {
                        let msg = format!(
                            "macro '{}': undefined property to forward: '{param}'",
                            m.name
                        );
                        Err(self.macro_error(node, msg))
                    }
                },
            },
            Err(e) => Err(self.locate(e, &format!("{param}:=^"), syms, &node.loc)),
        }
    }

    /// Binds the parameters the call left unset to their forwarded or
    /// default values; any without one is reported as missing.
    fn bind_default_params(
        &mut self,
        node: &Element,
        m: &Macro,
        params: Vec<String>,
        syms: usize,
        local_syms: usize,
    ) -> Result<(), XacroError> {
        let mut missing = Vec::new();
        for param in params {
            let v = match m.defaults.get(&param) {
                Some((true, default)) => {
                    self.forwarded_param(node, m, &param, default.as_deref(), syms)?
                }
                Some((false, Some(d))) => {
                    let line = m
                        .body
                        .attr_node("params")
                        .map_or(m.body.loc.line, |a| a.line);
                    let loc = Loc {
                        file: m.body.loc.file.clone(),
                        line,
                    };
                    self.eval_text(d, syms, &loc)?
                }
                _ => {
                    missing.push(param);
                    continue;
                }
            };
            self.scopes
                .set(local_syms, &param, Entry::Value(eval_literal(v)));
        }
        if missing.is_empty() {
            return Ok(());
        }
        let list = missing
            .iter()
            .map(|p| format!("'{p}'"))
            .collect::<Vec<_>>()
            .join(", ");
        Err(self.macro_error(
            node,
            format!("macro '{}': missing parameter(s) {list}", m.name),
        ))
    }

    /// A macro call `<xacro:NAME attrs>blocks</xacro:NAME>`.
    pub(crate) fn call_macro(
        &mut self,
        node: &Element,
        syms: usize,
        macros: usize,
        out: &mut Frame,
        has_next: bool,
    ) -> Result<(), XacroError> {
        let (name, skip_attr) = self.macro_call_name(node, syms)?;
        let Some((scoped_macros, scoped_syms, m)) = self.resolve_macro(&name, macros, syms) else {
            let names = self.macros.visible_names(macros);
            let suggestion = suggest(&name, names.iter().map(String::as_str));
            return Err(self.error_at(&node.loc, ErrorKind::UnknownMacro { name, suggestion }));
        };
        if self.calls.len() >= MAX_CALL_DEPTH {
            let msg = format!(
                "macro calls nested deeper than {MAX_CALL_DEPTH} (recursive macro '{name}'?)"
            );
            return Err(self.error_at(&node.loc, ErrorKind::RecursionLimit(msg)));
        }
        let local_syms = self.scopes.push(Some(scoped_syms), false);
        let local_macros = self.macros.push(Some(scoped_macros));
        let mut params = m.params.clone();
        self.bind_attr_params(node, &m, &mut params, skip_attr, syms, local_syms)?;
        self.bind_block_params(node, &m, &mut params, (syms, macros), local_syms)?;
        self.bind_default_params(node, &m, params, syms, local_syms)?;

        self.calls.push(Call {
            name: m.name.clone(),
            loc: node.loc.clone(),
        });
        let mut body = self.frame();
        let result = self.eval_children(&m.body, local_syms, local_macros, &mut body);
        self.calls.pop();
        result?;
        let token = self.remove_previous_comments(out, has_next);
        Self::lift_namespaces(&m.body, out);
        self.splice(out, body);
        self.settle_barrier(out, token);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    type Param = (String, Option<(bool, Option<String>)>);

    fn all(params: &str) -> Vec<Param> {
        let mut rest = params;
        let mut out = Vec::new();
        while !rest.trim().is_empty() {
            let (p, d, r) = parse_macro_arg(rest);
            out.push((p, d));
            rest = r;
        }
        out
    }

    #[test]
    fn parses_params_like_xacro() {
        let s = |x: &str| Some(x.to_string());
        assert_eq!(
            all(" name  *origin a:=1 b:=^ c:=^|x d:='0 0 0' e=${f} g:=${1 + 2} **blk h:="),
            vec![
                ("name".into(), None),
                ("*origin".into(), None),
                ("a".into(), Some((false, s("1")))),
                ("b".into(), Some((true, None))),
                ("c".into(), Some((true, s("x")))),
                ("d".into(), Some((false, s("'0 0 0'")))),
                ("e".into(), Some((false, s("${f}")))),
                ("g".into(), Some((false, s("${1 + 2}")))),
                ("**blk".into(), None),
                ("h".into(), Some((false, None))),
            ]
        );
    }
}
