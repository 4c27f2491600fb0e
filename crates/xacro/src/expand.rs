//! The expansion driver: walks the document in order (like Python xacro's
//! `eval_all`), evaluating attributes and text, and dispatching xacro
//! directives and macro calls.

use std::cell::RefCell;
use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};
use std::rc::Rc;

use super::XacroOptions;
use super::dom::{Attr, Element, Loc, Node};
use super::error::{ErrorKind, XacroError};
use super::find::PackageResolver;
use super::scope::{MacroScopes, Scopes};

/// Deepest nesting of elements, macro calls, includes and block insertions.
const MAX_DEPTH: usize = 1500;

/// Most elements an expansion may produce (runaway macro expansion).
const MAX_ELEMENTS: usize = 1_000_000;

/// Output being built for the children of one element or directive.
pub(crate) struct Frame {
    pub id: u64,
    pub nodes: Vec<Node>,
    /// Attributes set by `<xacro:attribute>` on the enclosing element.
    pub attrs: Vec<(String, String)>,
    /// `xmlns:*` declarations lifted from included files and macro bodies.
    pub ns_attrs: Vec<(String, String)>,
}

/// Emulates the marker node Python xacro inserts after a directive to stop
/// later directives from removing comments further back.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Barrier {
    None,
    /// Before `nodes[index]` of frame `frame`.
    At {
        frame: u64,
        index: usize,
    },
    /// After the content of the directive being processed (resolved when its
    /// content has been appended).
    Pending {
        frame: u64,
        token: u64,
    },
}

/// A macro call in progress (for error messages).
pub(crate) struct Call {
    pub name: String,
    pub loc: Loc,
}

/// The state of one expansion.
pub(crate) struct Expander<'o> {
    pub opts: &'o XacroOptions,
    /// Directory of the top-level document; error locations are shown
    /// relative to it.
    pub root_dir: PathBuf,
    pub scopes: Scopes,
    pub macros: MacroScopes,
    /// Substitution args (`name:=value` and `<xacro:arg>` defaults).
    pub args: HashMap<String, String>,
    /// Names of the args the document declares (`<xacro:arg>`) or reads.
    pub args_seen: RefCell<HashSet<String>>,
    /// Files being processed (includes), innermost last.
    pub filestack: Vec<Rc<PathBuf>>,
    pub calls: Vec<Call>,
    pub depth: usize,
    /// Elements produced so far.
    pub elements: usize,
    pub warnings: Vec<String>,
    /// Lazy properties being evaluated (cycle detection).
    pub resolving: Vec<(usize, String)>,
    pub barrier: Barrier,
    next_id: u64,
    pub packages: PackageResolver,
    pub included: Vec<PathBuf>,
}

impl<'o> Expander<'o> {
    /// A fresh expander for a document at `file`.
    pub(crate) fn new(opts: &'o XacroOptions, file: &Path) -> Self {
        let root_dir = file.parent().map(Path::to_path_buf).unwrap_or_default();
        Expander {
            opts,
            root_dir,
            scopes: Scopes::new(),
            macros: MacroScopes::new(),
            args: opts.args.iter().cloned().collect(),
            args_seen: RefCell::default(),
            filestack: vec![Rc::new(file.to_path_buf())],
            calls: Vec::new(),
            depth: 0,
            elements: 0,
            warnings: Vec::new(),
            resolving: Vec::new(),
            barrier: Barrier::None,
            next_id: 0,
            packages: PackageResolver::new(opts),
            included: Vec::new(),
        }
    }

    /// The value of arg `name`, noting that the document reads it.
    pub(crate) fn arg_value(&self, name: &str) -> Option<&String> {
        self.args_seen.borrow_mut().insert(name.to_string());
        self.args.get(name)
    }

    /// The caller's args that the document has not declared or read, as messages (a misspelt
    /// name would otherwise leave its default in place without a word).
    pub(crate) fn unused_args(&self) -> Vec<String> {
        let seen = self.args_seen.borrow();
        let mut out = Vec::new();
        for (name, _) in &self.opts.args {
            if seen.contains(name) {
                continue;
            }
            let hint = match super::error::suggest(name, seen.iter().map(String::as_str)) {
                Some(s) => format!("; did you mean '{s}'?"),
                None => String::new(),
            };
            out.push(format!(
                "arg '{name}' is given but the document neither declares nor reads it{hint}"
            ));
        }
        out
    }

    /// A new, empty output frame.
    pub(crate) fn frame(&mut self) -> Frame {
        self.next_id += 1;
        Frame {
            id: self.next_id,
            nodes: Vec::new(),
            attrs: Vec::new(),
            ns_attrs: Vec::new(),
        }
    }

    /// An error at `loc`, with the current macro call chain.
    pub(crate) fn error_at(&self, loc: &Loc, kind: ErrorKind) -> XacroError {
        XacroError::at(kind, &loc.file, loc.line, &self.root_dir).with_trail(self.trail())
    }

    fn trail(&self) -> String {
        if self.calls.is_empty() {
            return String::new();
        }
        let parts: Vec<String> = self
            .calls
            .iter()
            .rev()
            .take(4)
            .map(|c| {
                let file = super::error::display_path(&c.loc.file, &self.root_dir);
                format!("'{}' called at {file}:{}", c.name, c.loc.line)
            })
            .collect();
        let more = if self.calls.len() > 4 { ", ..." } else { "" };
        format!(" [in macro {}{more}]", parts.join(" <- "))
    }

    /// Records a warning (Python xacro prints these to stderr).
    pub(crate) fn warn(&mut self, loc: &Loc, msg: impl std::fmt::Display) {
        let file = super::error::display_path(&loc.file, &self.root_dir);
        self.warnings
            .push(format!("{file}:{}: warning: {msg}", loc.line));
    }

    /// Appends `child`'s nodes to `out` (content-only replacement), moving
    /// the comment barrier along.
    pub(crate) fn splice(&mut self, out: &mut Frame, child: Frame) {
        if let Barrier::At { frame, index } = self.barrier
            && frame == child.id
        {
            self.barrier = Barrier::At {
                frame: out.id,
                index: out.nodes.len() + index,
            };
        }
        out.nodes.extend(child.nodes);
    }

    /// Python xacro's `remove_previous_comments`: drops the comments directly
    /// before a directive. Returns a token to pass to [`Self::settle_barrier`].
    pub(crate) fn remove_previous_comments(
        &mut self,
        out: &mut Frame,
        has_next: bool,
    ) -> Option<u64> {
        let at_barrier = |b: Barrier, pos: usize| {
            b == Barrier::At {
                frame: out.id,
                index: pos,
            }
        };
        let mut pos = out.nodes.len();
        loop {
            if pos == 0 && !at_barrier(self.barrier, 0) {
                return None;
            }
            let mut barrier_prev = at_barrier(self.barrier, pos);
            if !barrier_prev
                && let Node::Text(t, _) = &out.nodes[pos - 1]
                && t.trim().is_empty()
                && t.matches('\n').count() <= 1
            {
                pos -= 1;
                barrier_prev = at_barrier(self.barrier, pos);
            }
            if !barrier_prev && pos > 0 && matches!(out.nodes[pos - 1], Node::Comment(_)) {
                out.nodes.remove(pos - 1);
                pos -= 1;
                continue;
            }
            if !has_next {
                return None;
            }
            self.next_id += 1;
            self.barrier = Barrier::Pending {
                frame: out.id,
                token: self.next_id,
            };
            return Some(self.next_id);
        }
    }

    /// Places a pending barrier after the directive's content.
    pub(crate) fn settle_barrier(&mut self, out: &Frame, token: Option<u64>) {
        if let Some(token) = token
            && self.barrier
                == (Barrier::Pending {
                    frame: out.id,
                    token,
                })
        {
            self.barrier = Barrier::At {
                frame: out.id,
                index: out.nodes.len(),
            };
        }
    }

    fn enter(&mut self, loc: &Loc) -> Result<(), XacroError> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return Err(self.error_at(
                loc,
                ErrorKind::RecursionLimit(format!("nesting deeper than {MAX_DEPTH} levels")),
            ));
        }
        Ok(())
    }

    /// Processes the children of `parent` in the given scopes, appending the
    /// result to `out`.
    pub(crate) fn eval_children(
        &mut self,
        parent: &Element,
        syms: usize,
        macros: usize,
        out: &mut Frame,
    ) -> Result<(), XacroError> {
        let mut eval_comments = false;
        let n = parent.children.len();
        for (i, node) in parent.children.iter().enumerate() {
            match node {
                Node::Element(e) => {
                    eval_comments = false;
                    self.enter(&e.loc)?;
                    let r = self.eval_node(e, syms, macros, out, i + 1 < n);
                    self.depth -= 1;
                    r?;
                }
                Node::Text(t, loc) => {
                    let text = self.eval_text(t, syms, loc)?.to_py_str();
                    if !text.trim().is_empty() {
                        eval_comments = false;
                    }
                    out.nodes.push(Node::Text(text, loc.clone()));
                }
                Node::Comment(c) if c.contains("xacro:eval-comments") => {
                    eval_comments = !c.contains("xacro:eval-comments:off");
                }
                Node::Comment(c) if eval_comments => {
                    let text = self.eval_text(c, syms, &parent.loc)?.to_py_str();
                    out.nodes.push(Node::Comment(text));
                }
                other => out.nodes.push(other.clone()),
            }
        }
        Ok(())
    }

    /// Dispatches one element: a xacro directive, a macro call or a plain
    /// element.
    pub(crate) fn eval_node(
        &mut self,
        e: &Element,
        syms: usize,
        macros: usize,
        out: &mut Frame,
        has_next: bool,
    ) -> Result<(), XacroError> {
        match e.name.as_str() {
            "xacro:insert_block" => self.insert_block(e, syms, macros, out),
            "xacro:include" => self.include(e, syms, macros, out, has_next),
            "xacro:property" => {
                let token = self.remove_previous_comments(out, has_next);
                self.property(e, syms)?;
                self.settle_barrier(out, token);
                Ok(())
            }
            "xacro:macro" => {
                let token = self.remove_previous_comments(out, has_next);
                self.define_macro(e, macros)?;
                self.settle_barrier(out, token);
                Ok(())
            }
            "xacro:arg" => self.arg(e, syms, out, has_next),
            "xacro:element" => self.element(e, syms, macros, out, has_next),
            "xacro:attribute" => self.attribute(e, syms, out),
            "xacro:if" | "xacro:unless" => self.conditional(e, syms, macros, out, has_next),
            name if name.starts_with("xacro:") => self.call_macro(e, syms, macros, out, has_next),
            _ => {
                let elem = self.eval_element(e, syms, macros)?;
                out.nodes.push(Node::Element(elem));
                Ok(())
            }
        }
    }

    /// Evaluates the attributes of `e` (dropping `xacro:*` ones and the
    /// xacro namespace declaration).
    pub(crate) fn eval_attrs(&mut self, e: &Element, syms: usize) -> Result<Vec<Attr>, XacroError> {
        let mut attrs = Vec::with_capacity(e.attrs.len());
        for a in &e.attrs {
            if a.name.starts_with("xacro:") || a.name == "xmlns:xacro" {
                continue;
            }
            let loc = Loc {
                file: e.loc.file.clone(),
                line: a.line,
            };
            let value = self.eval_text(&a.value, syms, &loc)?.to_py_str();
            attrs.push(Attr {
                name: a.name.clone(),
                value,
                line: a.line,
            });
        }
        Ok(attrs)
    }

    /// Expands a plain element: its attributes and its children.
    pub(crate) fn eval_element(
        &mut self,
        e: &Element,
        syms: usize,
        macros: usize,
    ) -> Result<Element, XacroError> {
        self.elements += 1;
        if self.elements > MAX_ELEMENTS {
            let msg =
                format!("the expansion exceeds {MAX_ELEMENTS} elements (runaway macro expansion?)");
            return Err(self.error_at(&e.loc, ErrorKind::RecursionLimit(msg)));
        }
        let attrs = self.eval_attrs(e, syms)?;
        let mut frame = self.frame();
        self.eval_children(e, syms, macros, &mut frame)?;
        let mut out = Element {
            name: e.name.clone(),
            attrs,
            children: frame.nodes,
            loc: e.loc.clone(),
        };
        for (name, value) in frame.attrs {
            out.set_attr(&name, value);
        }
        for (name, value) in frame.ns_attrs {
            match out.attr(&name) {
                None => out.set_attr(&name, value),
                Some(old) if old != value => {
                    let msg = format!("inconsistent namespace redefinitions for {name}");
                    self.warn(&e.loc, msg);
                }
                Some(_) => {}
            }
        }
        Ok(out)
    }

    /// Expands `e` like a plain element but returns its children as a frame,
    /// to be spliced in place of a directive (`**block`s, included files).
    pub(crate) fn eval_content(
        &mut self,
        e: &Element,
        syms: usize,
        macros: usize,
    ) -> Result<Frame, XacroError> {
        self.eval_attrs(e, syms)?;
        let mut frame = self.frame();
        self.eval_children(e, syms, macros, &mut frame)?;
        Ok(frame)
    }

    /// Lifts the `xmlns:*` declarations of `e` (an included root or a macro
    /// body) to the element that receives its content.
    pub(crate) fn lift_namespaces(e: &Element, out: &mut Frame) {
        for a in &e.attrs {
            if a.name.starts_with("xmlns:") && a.name != "xmlns:xacro" {
                out.ns_attrs.push((a.name.clone(), a.value.clone()));
            }
        }
    }
}
