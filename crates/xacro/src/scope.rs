//! Property and macro tables with xacro's scoping rules.
//!
//! Like Python xacro, scopes are dynamic: a macro body is evaluated in a new
//! table whose parent is the *caller's* table, so `scope="parent"` writes into
//! the caller and `p:=^` reads from it. Tables live in an arena and are
//! referred to by index; table 0 is the document's top level.

use std::collections::HashMap;
use std::rc::Rc;

use super::dom::{Element, Loc};
use super::expr::value::Value;

/// A property value.
#[derive(Debug, Clone)]
pub(crate) enum Entry {
    /// An evaluated value.
    Value(Value),
    /// Text to be evaluated at first use (lazy evaluation), in the table that
    /// holds it.
    Lazy { text: String, loc: Loc },
    /// A block: a property with content (`**name`) or a macro block
    /// parameter (`*name` / `**name`).
    Block(Rc<Element>),
}

#[derive(Debug, Default)]
struct Table {
    parent: Option<usize>,
    vars: HashMap<String, Entry>,
    namespace: bool,
}

/// The arena of property tables.
#[derive(Debug)]
pub(crate) struct Scopes {
    tables: Vec<Table>,
}

impl Scopes {
    /// An arena holding only the top-level table (index 0).
    pub(crate) fn new() -> Self {
        Scopes {
            tables: vec![Table::default()],
        }
    }

    /// Creates a table below `parent`; `namespace` marks tables made by
    /// `<xacro:include ns=...>`.
    pub(crate) fn push(&mut self, parent: Option<usize>, namespace: bool) -> usize {
        self.tables.push(Table {
            parent,
            vars: HashMap::new(),
            namespace,
        });
        self.tables.len() - 1
    }

    /// The parent table.
    pub(crate) fn parent(&self, t: usize) -> Option<usize> {
        self.tables.get(t).and_then(|t| t.parent)
    }

    /// Whether `t` is a namespace table.
    pub(crate) fn is_namespace(&self, t: usize) -> bool {
        self.tables.get(t).is_some_and(|t| t.namespace)
    }

    /// The outermost table above `t` (Python's `Table.top()`).
    pub(crate) fn top(&self, mut t: usize) -> usize {
        while let Some(p) = self.parent(t) {
            t = p;
        }
        t
    }

    /// The table that holds `name`, searching from `t` outwards.
    pub(crate) fn find(&self, mut t: usize, name: &str) -> Option<usize> {
        loop {
            let table = self.tables.get(t)?;
            if table.vars.contains_key(name) {
                return Some(t);
            }
            t = table.parent?;
        }
    }

    /// The entry for `name` in table `t` itself.
    pub(crate) fn get_local(&self, t: usize, name: &str) -> Option<&Entry> {
        self.tables.get(t).and_then(|t| t.vars.get(name))
    }

    /// Stores `name` in table `t`.
    pub(crate) fn set(&mut self, t: usize, name: &str, entry: Entry) {
        if let Some(table) = self.tables.get_mut(t) {
            table.vars.insert(name.to_string(), entry);
        }
    }

    /// Removes `name` from `t` and all tables above it.
    pub(crate) fn remove(&mut self, mut t: usize, name: &str) {
        loop {
            let Some(table) = self.tables.get_mut(t) else {
                return;
            };
            table.vars.remove(name);
            match table.parent {
                Some(p) => t = p,
                None => return,
            }
        }
    }

    /// All names visible from `t` (for suggestions).
    pub(crate) fn visible_names(&self, mut t: usize) -> Vec<String> {
        let mut names = Vec::new();
        while let Some(table) = self.tables.get(t) {
            names.extend(table.vars.keys().cloned());
            match table.parent {
                Some(p) => t = p,
                None => break,
            }
        }
        names.sort();
        names.dedup();
        names
    }
}

/// A macro definition.
#[derive(Debug)]
pub(crate) struct Macro {
    /// The name it was defined with.
    pub name: String,
    /// Parameter names in order, block parameters with their `*`/`**`.
    pub params: Vec<String>,
    /// Defaults: (forward from the caller's scope (`^`), default text).
    pub defaults: HashMap<String, (bool, Option<String>)>,
    /// The `<xacro:macro>` element.
    pub body: Rc<Element>,
}

/// An entry in a macro table.
#[derive(Debug, Clone)]
pub(crate) enum MacroEntry {
    Macro(Rc<Macro>),
    /// A namespace created by `<xacro:include ns=...>` (its macro table).
    Namespace(usize),
}

#[derive(Debug, Default)]
struct MacroTable {
    parent: Option<usize>,
    entries: HashMap<String, MacroEntry>,
}

/// The arena of macro tables; table 0 is the document's top level.
#[derive(Debug)]
pub(crate) struct MacroScopes {
    tables: Vec<MacroTable>,
}

impl MacroScopes {
    /// An arena holding only the top-level table.
    pub(crate) fn new() -> Self {
        MacroScopes {
            tables: vec![MacroTable::default()],
        }
    }

    /// Creates a table below `parent`.
    pub(crate) fn push(&mut self, parent: Option<usize>) -> usize {
        self.tables.push(MacroTable {
            parent,
            entries: HashMap::new(),
        });
        self.tables.len() - 1
    }

    /// Looks `name` up from `t` outwards.
    pub(crate) fn get(&self, mut t: usize, name: &str) -> Option<MacroEntry> {
        loop {
            let table = self.tables.get(t)?;
            if let Some(e) = table.entries.get(name) {
                return Some(e.clone());
            }
            t = table.parent?;
        }
    }

    /// Defines `name` in `t` itself.
    pub(crate) fn set(&mut self, t: usize, name: &str, entry: MacroEntry) {
        if let Some(table) = self.tables.get_mut(t) {
            table.entries.insert(name.to_string(), entry);
        }
    }

    /// All macro names visible from `t`, namespaced ones as `ns.name`.
    pub(crate) fn visible_names(&self, t: usize) -> Vec<String> {
        let mut names = Vec::new();
        self.collect(t, "", &mut names, 0);
        names.sort();
        names.dedup();
        names
    }

    fn collect(&self, mut t: usize, prefix: &str, names: &mut Vec<String>, depth: usize) {
        if depth > 8 {
            return;
        }
        while let Some(table) = self.tables.get(t) {
            for (name, entry) in &table.entries {
                match entry {
                    MacroEntry::Macro(_) => names.push(format!("{prefix}{name}")),
                    MacroEntry::Namespace(ns) => {
                        self.collect(*ns, &format!("{prefix}{name}."), names, depth + 1)
                    }
                }
            }
            match table.parent {
                Some(p) => t = p,
                None => break,
            }
        }
    }
}
