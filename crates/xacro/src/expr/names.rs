//! The built-in names an expression can refer to: Python builtins that xacro exposes, the
//! `math` module, and the functions of the `xacro.` (and, in `$(eval ...)`, `subst.`) namespace;
//! which value each name stands for. What the functions do is in [`super::builtins`] and
//! [`super::math`].

use super::host::Scope;
use super::math;
use super::value::Value;

/// Builtins exposed both globally and under `python.`.
const PY_BUILTINS: &[&str] = &[
    "list",
    "dict",
    "map",
    "len",
    "str",
    "float",
    "int",
    "bool",
    "min",
    "max",
    "round",
    "sorted",
    "range",
    "abs",
    "sum",
    "any",
    "all",
    "tuple",
    "reversed",
    "repr",
    "zip",
    "enumerate",
];

/// Functions of the `xacro.` namespace (the first three are also global).
const XACRO_FUNCS: &[&str] = &[
    "xacro.load_yaml",
    "xacro.abs_filename",
    "xacro.dotify",
    "xacro.arg",
    "xacro.message",
    "xacro.warning",
    "xacro.error",
    "xacro.print_location",
    "xacro.fatal",
    "xacro.tokenize",
];

/// Functions visible only in `$(eval ...)`.
const SUBST_FUNCS: &[&str] = &[
    "subst.arg",
    "subst.env",
    "subst.optenv",
    "subst.find",
    "subst.dirname",
];

fn qualified(table: &[&'static str], prefix: &str, name: &str) -> Option<&'static str> {
    table
        .iter()
        .copied()
        .find(|q| q.strip_prefix(prefix) == Some(name))
}

/// Resolves a global (non-property) name.
pub(crate) fn global(name: &str, scope: Scope) -> Option<Value> {
    if let Some(v) = math::lookup(name) {
        return Some(v);
    }
    match scope {
        Scope::Xacro => match name {
            "math" => Some(Value::Module("math")),
            "xacro" => Some(Value::Module("xacro")),
            "python" => Some(Value::Module("python")),
            "load_yaml" | "abs_filename" | "dotify" => {
                qualified(XACRO_FUNCS, "xacro.", name).map(Value::Func)
            }
            _ => PY_BUILTINS
                .iter()
                .find(|b| **b == name)
                .map(|b| Value::Func(b)),
        },
        Scope::Substitution => match name {
            "true" => Some(Value::Bool(true)),
            "false" => Some(Value::Bool(false)),
            "list" | "dict" | "map" | "str" | "float" | "int" => PY_BUILTINS
                .iter()
                .find(|b| **b == name)
                .map(|b| Value::Func(b)),
            _ => qualified(SUBST_FUNCS, "subst.", name).map(Value::Func),
        },
    }
}

/// Resolves `module.attr` for the built-in modules.
pub(crate) fn module_attr(module: &str, attr: &str) -> Option<Value> {
    match module {
        "math" => math::lookup(attr),
        "xacro" => qualified(XACRO_FUNCS, "xacro.", attr).map(Value::Func),
        "python" => PY_BUILTINS
            .iter()
            .find(|b| **b == attr)
            .map(|b| Value::Func(b)),
        _ => None,
    }
}
