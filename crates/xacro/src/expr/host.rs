//! What an expression sees of its environment: the [`Host`] that resolves property names and
//! runs the functions that need the environment, and the [`Scope`] of built-in names.

use super::EvalError;
use super::value::Value;

/// Which set of global names an expression sees.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Scope {
    /// `${...}` in xacro documents.
    Xacro,
    /// `$(eval ...)`, which sees the roslaunch substitution functions.
    Substitution,
}

/// What the interpreter needs from its environment.
pub(crate) trait Host {
    /// Looks a name up in the property scopes; `Ok(None)` when undefined, so
    /// that built-ins are tried next.
    fn lookup(&mut self, name: &str) -> Result<Option<Value>, EvalError>;
    /// Looks a name up inside a property namespace (`ns.name`).
    fn namespace_get(&mut self, ns: usize, name: &str) -> Result<Option<Value>, EvalError>;
    /// Calls a function that needs the environment (`xacro.load_yaml`, ...);
    /// `Ok(None)` when `func` is not such a function.
    fn call(
        &mut self,
        func: &'static str,
        args: &[Value],
        kwargs: &[(String, Value)],
    ) -> Result<Option<Value>, EvalError>;
    /// Which set of built-in names is visible.
    fn scope(&self) -> Scope;
}
