//! The xacro directives other than macros: `property`, `arg`, `include`,
//! `if`/`unless`, `element`, `attribute` and `insert_block`.

use std::path::{Path, PathBuf};
use std::rc::Rc;

use super::dom::{self, Element, Loc, Node};
use super::error::{ErrorKind, XacroError};
use super::expand::{Expander, Frame};
use super::expr::host::Scope;
use super::expr::names::global;
use super::expr::value::Value;
use super::scope::{Entry, MacroEntry};
use super::text::{boolean_value, eval_literal};

/// Deepest include nesting accepted.
const MAX_INCLUDE_DEPTH: usize = 100;

/// Whether `name` is a Python identifier (and not a keyword).
pub(crate) fn is_identifier(name: &str) -> bool {
    const KEYWORDS: [&str; 35] = [
        "False", "None", "True", "and", "as", "assert", "async", "await", "break", "class",
        "continue", "def", "del", "elif", "else", "except", "finally", "for", "from", "global",
        "if", "import", "in", "is", "lambda", "nonlocal", "not", "or", "pass", "raise", "return",
        "try", "while", "with", "yield",
    ];
    let mut chars = name.chars();
    chars.next().is_some_and(|c| c == '_' || c.is_alphabetic())
        && chars.all(|c| c == '_' || c.is_alphanumeric())
        && !KEYWORDS.contains(&name)
}

impl Expander<'_> {
    /// A required attribute of a directive.
    pub(crate) fn required<'e>(&self, e: &'e Element, name: &str) -> Result<&'e str, XacroError> {
        e.attr(name).ok_or_else(|| {
            self.error_at(
                &e.loc,
                ErrorKind::Directive(format!("{}: missing attribute '{name}'", e.name)),
            )
        })
    }

    /// Warns about attributes a directive does not know.
    pub(crate) fn check_attrs(&mut self, e: &Element, allowed: &[&str]) {
        let extra: Vec<&str> = e
            .attrs
            .iter()
            .map(|a| a.name.as_str())
            .filter(|n| !allowed.contains(n) && !n.starts_with("xmlns"))
            .collect();
        if !extra.is_empty() {
            let msg = format!("{}: unknown attribute(s): {}", e.name, extra.join(", "));
            self.warn(&e.loc, msg);
        }
    }

    fn attr_loc(e: &Element, name: &str) -> Loc {
        let line = e.attr_node(name).map_or(e.loc.line, |a| a.line);
        Loc {
            file: e.loc.file.clone(),
            line,
        }
    }

    fn eval_attr(&mut self, e: &Element, name: &str, syms: usize) -> Result<Value, XacroError> {
        let text = self.required(e, name)?.to_string();
        self.eval_text(&text, syms, &Self::attr_loc(e, name))
    }

    fn bool_attr(
        &mut self,
        e: &Element,
        name: &str,
        default: bool,
        syms: usize,
    ) -> Result<bool, XacroError> {
        let Some(text) = e.attr(name).map(str::to_string) else {
            return Ok(default);
        };
        let loc = Self::attr_loc(e, name);
        let v = self.eval_text(&text, syms, &loc)?;
        boolean_value(&v).ok_or_else(|| {
            let kind = ErrorKind::Directive(format!(
                "{}: {name}=\"{text}\" evaluated to '{}', which is not a boolean",
                e.name,
                v.to_py_str()
            ));
            self.error_at(&loc, kind)
        })
    }

    /// Python xacro's `_setitem`: store a value, converting literals, lazily
    /// if requested.
    fn store(&mut self, table: usize, name: &str, value: Value, lazy: bool, loc: &Loc) {
        if global(name, Scope::Xacro).is_some() {
            self.warn(loc, format!("redefining global symbol: {name}"));
        }
        let value = eval_literal(value);
        let entry = match value {
            Value::Str(s) if lazy => Entry::Lazy {
                text: s.to_string(),
                loc: loc.clone(),
            },
            other => Entry::Value(other),
        };
        self.scopes.set(table, name, entry);
    }

    /// `<xacro:property>`.
    pub(crate) fn property(&mut self, e: &Element, syms: usize) -> Result<(), XacroError> {
        self.check_attrs(
            e,
            &["name", "value", "default", "remove", "scope", "lazy_eval"],
        );
        let name = self.eval_attr(e, "name", syms)?.to_py_str();
        let directive = |msg: String| self.error_at(&e.loc, ErrorKind::Directive(msg));
        if !is_identifier(&name) {
            return Err(directive(format!(
                "property names must be valid Python identifiers: '{name}'"
            )));
        }
        if name.starts_with("__") {
            return Err(directive(format!(
                "property names must not start with '__': '{name}'"
            )));
        }
        let remove = self.bool_attr(e, "remove", false, syms)?;
        let (value, default) = (e.attr("value"), e.attr("default"));
        if usize::from(value.is_some()) + usize::from(default.is_some()) + usize::from(remove) > 1 {
            let msg = format!(
                "property attributes default, value and remove are mutually exclusive: {name}"
            );
            return Err(self.error_at(&e.loc, ErrorKind::Directive(msg)));
        }
        if remove {
            self.scopes.remove(syms, &name);
            return Ok(());
        }
        let scope = e.attr("scope");
        let mut text_attr = "value";
        let mut value = value;
        if let Some(d) = default {
            if scope.is_some() {
                self.warn(
                    &e.loc,
                    format!("{name}: default property value can only be defined on local scope"),
                );
            }
            if self.scopes.find(syms, &name).is_some() || global(&name, Scope::Xacro).is_some() {
                return Ok(());
            }
            value = Some(d);
            text_attr = "default";
        }
        let mut lazy = self.bool_attr(e, "lazy_eval", true, syms)?;
        let target = match scope {
            Some("global") => {
                lazy = false;
                self.scopes.top(syms)
            }
            Some("parent") => {
                let Some(mut target) = self.scopes.parent(syms) else {
                    self.warn(&e.loc, format!("{name}: no parent scope at global scope"));
                    return Ok(());
                };
                lazy = false;
                if !self.scopes.is_namespace(syms) {
                    while self.scopes.is_namespace(target) {
                        match self.scopes.parent(target) {
                            Some(p) => target = p,
                            None => break,
                        }
                    }
                }
                target
            }
            _ => syms,
        };
        let loc = Self::attr_loc(e, text_attr);
        match value {
            None => {
                let key = format!("**{name}");
                self.scopes
                    .set(target, &key, Entry::Block(Rc::new(e.clone())));
            }
            Some(text) if !lazy => {
                let v = self.eval_text(text, syms, &loc)?;
                self.store(target, &name, v, false, &loc);
            }
            Some(text) => self.store(target, &name, Value::str(text), true, &loc),
        }
        Ok(())
    }

    /// `<xacro:arg name default>`: defaults for args not given by the caller.
    pub(crate) fn arg(
        &mut self,
        e: &Element,
        syms: usize,
        out: &mut Frame,
        has_next: bool,
    ) -> Result<(), XacroError> {
        self.check_attrs(e, &["name", "default"]);
        let name = self.required(e, "name")?.to_string();
        let default = self.required(e, "default")?.to_string();
        self.args_seen.borrow_mut().insert(name.clone());
        if !self.args.contains_key(&name) {
            let v = self
                .eval_text(&default, syms, &Self::attr_loc(e, "default"))?
                .to_py_str();
            self.args.insert(name, v);
        }
        let token = self.remove_previous_comments(out, has_next);
        self.settle_barrier(out, token);
        Ok(())
    }

    /// `<xacro:if value>` and `<xacro:unless value>`.
    pub(crate) fn conditional(
        &mut self,
        e: &Element,
        syms: usize,
        macros: usize,
        out: &mut Frame,
        has_next: bool,
    ) -> Result<(), XacroError> {
        let token = self.remove_previous_comments(out, has_next);
        self.check_attrs(e, &["value"]);
        let cond = self.required(e, "value")?.to_string();
        let loc = Self::attr_loc(e, "value");
        let v = self.eval_text(&cond, syms, &loc)?;
        let tag = e.name.trim_start_matches("xacro:").to_string();
        let keep = boolean_value(&v).ok_or_else(|| {
            self.error_at(
                &loc,
                ErrorKind::Condition {
                    tag: tag.clone(),
                    cond: cond.clone(),
                    value: v.to_py_str(),
                },
            )
        })?;
        if keep != (tag == "unless") {
            let mut frame = self.frame();
            self.eval_children(e, syms, macros, &mut frame)?;
            self.splice(out, frame);
        }
        self.settle_barrier(out, token);
        Ok(())
    }

    /// `<xacro:element xacro:name=...>`: an element with a computed name.
    pub(crate) fn element(
        &mut self,
        e: &Element,
        syms: usize,
        macros: usize,
        out: &mut Frame,
        has_next: bool,
    ) -> Result<(), XacroError> {
        let name = self.eval_attr(e, "xacro:name", syms)?.to_py_str();
        if name.is_empty() {
            return Err(self.error_at(
                &e.loc,
                ErrorKind::Directive("xacro:element: empty name".into()),
            ));
        }
        let mut renamed = e.clone();
        renamed.attrs.retain(|a| a.name != "xacro:name");
        renamed.name = name;
        self.eval_node(&renamed, syms, macros, out, has_next)
    }

    /// `<xacro:attribute name value>`: sets an attribute of the enclosing element.
    pub(crate) fn attribute(
        &mut self,
        e: &Element,
        syms: usize,
        out: &mut Frame,
    ) -> Result<(), XacroError> {
        let name = self.eval_attr(e, "name", syms)?.to_py_str();
        let value = self.eval_attr(e, "value", syms)?.to_py_str();
        if name.is_empty() {
            return Err(self.error_at(
                &e.loc,
                ErrorKind::Directive("xacro:attribute: empty name".into()),
            ));
        }
        out.attrs.push((name, value));
        Ok(())
    }

    /// `<xacro:insert_block name>`.
    pub(crate) fn insert_block(
        &mut self,
        e: &Element,
        syms: usize,
        macros: usize,
        out: &mut Frame,
    ) -> Result<(), XacroError> {
        self.check_attrs(e, &["name"]);
        let name = self.required(e, "name")?;
        let lookup = |ex: &Self, key: &str| match ex.scopes.find(syms, key) {
            Some(t) => match ex.scopes.get_local(t, key) {
                Some(Entry::Block(b)) => Some(b.clone()),
                _ => None,
            },
            None => None,
        };
        if let Some(block) = lookup(self, &format!("**{name}")) {
            let frame = self.eval_content(&block, syms, macros)?;
            self.splice(out, frame);
        } else if let Some(block) = lookup(self, &format!("*{name}")) {
            let elem = self.eval_element(&block, syms, macros)?;
            out.nodes.push(Node::Element(elem));
        } else {
            let msg = format!("undefined block '{name}'");
            return Err(self.error_at(&e.loc, ErrorKind::Directive(msg)));
        }
        Ok(())
    }

    /// `<xacro:include filename [ns] [optional]>`.
    pub(crate) fn include(
        &mut self,
        e: &Element,
        syms: usize,
        macros: usize,
        out: &mut Frame,
        has_next: bool,
    ) -> Result<(), XacroError> {
        self.check_attrs(e, &["filename", "ns", "optional"]);
        let spec = self.eval_attr(e, "filename", syms)?.to_py_str();
        let (ns_syms, ns_macros) = match e.attr("ns") {
            Some(ns_text) => {
                let ns = self
                    .eval_text(ns_text, syms, &Self::attr_loc(e, "ns"))?
                    .to_py_str();
                let mt = self.macros.push(None);
                self.macros.set(macros, &ns, MacroEntry::Namespace(mt));
                let st = self.scopes.push(Some(syms), true);
                self.scopes
                    .set(syms, &ns, Entry::Value(Value::Namespace(st)));
                (st, mt)
            }
            None => (syms, macros),
        };
        let optional = self.bool_attr(e, "optional", false, syms)?;
        if e.children.iter().any(|c| matches!(c, Node::Element(_))) {
            self.warn(
                &e.loc,
                "child elements of a <xacro:include> tag are ignored",
            );
        }
        let mut frames = Vec::new();
        for path in self.include_files(&spec, e)? {
            let text = match std::fs::read_to_string(&path) {
                Ok(t) => t,
                Err(_) if optional => continue,
                Err(err) => {
                    let kind = ErrorKind::Include {
                        filename: spec.clone(),
                        path,
                        reason: err.to_string(),
                    };
                    return Err(self.error_at(&e.loc, kind));
                }
            };
            if self.filestack.len() > MAX_INCLUDE_DEPTH {
                let msg = format!(
                    "includes nested deeper than {MAX_INCLUDE_DEPTH} (recursive include of '{spec}'?)"
                );
                return Err(self.error_at(&e.loc, ErrorKind::RecursionLimit(msg)));
            }
            self.included.push(path.clone());
            let file = Rc::new(path);
            let doc = dom::parse(&text, file.clone()).map_err(|p| {
                XacroError::at(ErrorKind::Xml(p.message), &file, p.line, &self.root_dir)
            })?;
            self.filestack.push(file);
            let result = self.eval_content(&doc.root, ns_syms, ns_macros);
            self.filestack.pop();
            frames.push(result?);
            Self::lift_namespaces(&doc.root, out);
        }
        let token = self.remove_previous_comments(out, has_next);
        for frame in frames {
            self.splice(out, frame);
        }
        self.settle_barrier(out, token);
        Ok(())
    }

    /// The files an include names: one path, or the sorted matches of a
    /// `*`/`?` pattern in its last component.
    fn include_files(&mut self, spec: &str, e: &Element) -> Result<Vec<PathBuf>, XacroError> {
        let path = self.abs_filename(spec);
        let pattern = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
        if !pattern.contains(['*', '?']) {
            return Ok(vec![path]);
        }
        let dir = path.parent().map(PathBuf::from).unwrap_or_default();
        // a file in the current folder has the parent "", which read_dir does not take
        let listed = if dir.as_os_str().is_empty() {
            Path::new(".")
        } else {
            dir.as_path()
        };
        let mut found: Vec<PathBuf> = std::fs::read_dir(listed)
            .map(|rd| {
                rd.filter_map(Result::ok)
                    .filter_map(|d| d.path().file_name().map(|n| dir.join(n)))
                    .collect()
            })
            .unwrap_or_default();
        found.retain(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| glob_match(pattern, n))
        });
        found.sort();
        if found.is_empty() {
            self.warn(
                &e.loc,
                format!("include tag's filename spec \"{spec}\" matched no files"),
            );
        }
        Ok(found)
    }
}

/// Matches `name` against a pattern with `*` and `?` wildcards.
fn glob_match(pattern: &str, name: &str) -> bool {
    let p: Vec<char> = pattern.chars().collect();
    let n: Vec<char> = name.chars().collect();
    let (mut pi, mut ni, mut star, mut mark) = (0, 0, None, 0);
    while ni < n.len() {
        if pi < p.len() && (p[pi] == '?' || p[pi] == n[ni]) {
            pi += 1;
            ni += 1;
        } else if pi < p.len() && p[pi] == '*' {
            star = Some(pi);
            mark = ni;
            pi += 1;
        } else if let Some(s) = star {
            pi = s + 1;
            mark += 1;
            ni = mark;
        } else {
            return false;
        }
    }
    p[pi..].iter().all(|c| *c == '*')
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identifiers_and_globs() {
        assert!(is_identifier("shoulder_x"));
        assert!(!is_identifier("1x"));
        assert!(!is_identifier("if"));
        assert!(!is_identifier("a-b"));
        assert!(glob_match("*.xacro", "arm.xacro"));
        assert!(glob_match("a?c*", "abcdef"));
        assert!(!glob_match("*.xacro", "arm.urdf"));
    }
}
