//! The Python expression subset evaluated inside `${...}` and `$(eval ...)`.
//!
//! [`parser::parse`] builds an [`parser::Expr`] tree, [`eval::eval`] walks it
//! against a [`host::Host`] that resolves property names and the functions
//! that need the environment (`xacro.load_yaml`, ...). Values follow Python's
//! semantics: `int` vs `float`, true division, floor division and modulo
//! rounding towards negative infinity, `str()` of floats as the shortest
//! round-trip repr (`0.1`, `1e-05`).

pub(crate) mod ast;
pub(crate) mod builtins;
pub(crate) mod eval;
pub(crate) mod format;
pub(crate) mod host;
pub(crate) mod lexer;
pub(crate) mod math;
pub(crate) mod methods;
pub(crate) mod names;
pub(crate) mod ops;
pub(crate) mod parser;
pub(crate) mod repr;
pub(crate) mod safe;
pub(crate) mod value;

#[cfg(test)]
mod tests;

use super::error::XacroError;

/// An error raised while parsing or evaluating an expression.
#[derive(Debug, Clone, thiserror::Error)]
pub(crate) enum EvalError {
    /// The expression is not valid Python (or uses unsupported syntax).
    #[error("invalid syntax: {0}")]
    Syntax(String),
    /// A name is neither a property nor a built-in.
    #[error("name '{0}' is not defined")]
    Undefined(String),
    /// Python `TypeError`.
    #[error("TypeError: {0}")]
    Type(String),
    /// Python `ValueError` (also used for integer overflow).
    #[error("ValueError: {0}")]
    Value(String),
    /// Python `ZeroDivisionError`.
    #[error("ZeroDivisionError: {0}")]
    ZeroDivision(String),
    /// Python `KeyError`.
    #[error("KeyError: {0}")]
    Key(String),
    /// Python `IndexError`.
    #[error("IndexError: {0}")]
    Index(String),
    /// Python `AttributeError`.
    #[error("AttributeError: {0}")]
    Attribute(String),
    /// An error from the environment that already has its final form
    /// (undefined arg, missing YAML file, error inside a lazily evaluated
    /// property, `xacro.fatal`, ...).
    #[error("{0}")]
    Host(XacroError),
}
