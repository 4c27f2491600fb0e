//! The error type of the xacro expander.

use std::path::{Path, PathBuf};

fn did_you_mean(suggestion: &Option<String>) -> String {
    match suggestion {
        Some(s) => format!("; did you mean '{s}'?"),
        None => String::new(),
    }
}

/// What went wrong, without the location (see [`XacroError`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ErrorKind {
    /// An expression refers to a property that is not defined.
    #[error("undefined property '{name}' in '{expr}'{}", did_you_mean(.suggestion))]
    UndefinedProperty {
        /// The undefined name.
        name: String,
        /// The expression, as written (`${...}`).
        expr: String,
        /// A defined name with a similar spelling.
        suggestion: Option<String>,
    },
    /// A `<xacro:NAME>` element names no macro (and no xacro directive).
    #[error("no macro named '{name}'{}", did_you_mean(.suggestion))]
    UnknownMacro {
        /// The macro name as called (without `xacro:`).
        name: String,
        /// A defined macro with a similar name.
        suggestion: Option<String>,
    },
    /// `$(arg NAME)` or `xacro.arg(NAME)` without a value or default.
    #[error("undefined arg '{name}' in '{expr}'{}; give {name}:=VALUE", did_you_mean(.suggestion))]
    UndefinedArg {
        /// The arg name.
        name: String,
        /// The substitution, as written.
        expr: String,
        /// A defined arg with a similar name.
        suggestion: Option<String>,
    },
    /// `$(find PKG)` could not resolve the package.
    #[error(
        "$(find {package}): package not found; give --package-path {package}=DIR or set ROS_PACKAGE_PATH"
    )]
    PackageNotFound {
        /// The package name.
        package: String,
    },
    /// An expression could not be parsed or evaluated.
    #[error("cannot evaluate '{expr}': {message}")]
    Expression {
        /// The expression, as written.
        expr: String,
        /// Why (Python-style message).
        message: String,
    },
    /// A `<xacro:include>` failed.
    #[error("cannot include '{filename}' (resolved to '{}'): {reason}", .path.display())]
    Include {
        /// The filename attribute after substitution.
        filename: String,
        /// The resolved path.
        path: PathBuf,
        /// Why it failed.
        reason: String,
    },
    /// A file could not be read.
    #[error("cannot read '{}': {reason}", .path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating-system error.
        reason: String,
    },
    /// The document is not well-formed XML.
    #[error("XML parse error: {0}")]
    Xml(String),
    /// A YAML file loaded by `xacro.load_yaml` is invalid.
    #[error("invalid YAML in '{}': {message}", .path.display())]
    Yaml {
        /// The YAML file.
        path: PathBuf,
        /// The parser's message.
        message: String,
    },
    /// A macro definition or call is invalid (unknown or missing parameter,
    /// missing block, ...).
    #[error("{0}")]
    Macro(String),
    /// A xacro directive is malformed (missing attribute, bad name, ...).
    #[error("{0}")]
    Directive(String),
    /// An `if`/`unless` condition is not a boolean.
    #[error("xacro:{tag} value '{cond}' evaluated to '{value}', which is not a boolean")]
    Condition {
        /// `if` or `unless`.
        tag: String,
        /// The condition as written.
        cond: String,
        /// What it evaluated to.
        value: String,
    },
    /// Recursion (macro calls, includes, property references) went too deep.
    #[error("{0}")]
    RecursionLimit(String),
    /// `xacro.fatal(...)` was called.
    #[error("xacro.fatal: {0}")]
    Fatal(String),
    /// A `$(...)` substitution is invalid (unknown command, unset variable).
    #[error("{0}")]
    Substitution(String),
}

/// An error from expanding a xacro document.
///
/// Its `Display` is one line (control characters escaped, a newline as `\n`):
/// `FILE:LINE: MESSAGE`, where `FILE` is relative
/// to the directory of the top-level document when it lies below it, and the
/// message names the offending property, macro, arg or expression. When the
/// error happened inside macro calls, the chain of calls follows in brackets.
#[derive(Debug, Clone, PartialEq)]
pub struct XacroError(Box<Inner>);

#[derive(Debug, Clone, PartialEq)]
struct Inner {
    file: Option<PathBuf>,
    line: Option<u32>,
    kind: ErrorKind,
    prefix: String,
    trail: String,
}

impl std::fmt::Display for XacroError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&one_line(&format!(
            "{}{}{}",
            self.0.prefix, self.0.kind, self.0.trail
        )))
    }
}

/// The text with its control characters escaped (a newline as `\n`): an expression quoted from
/// text content may span lines, and a message stays on one line.
fn one_line(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_control() {
                c.escape_debug().to_string()
            } else {
                c.to_string()
            }
        })
        .collect()
}

impl std::error::Error for XacroError {}

impl XacroError {
    /// An error without location.
    pub(crate) fn new(kind: ErrorKind) -> Self {
        XacroError(Box::new(Inner {
            file: None,
            line: None,
            kind,
            prefix: String::new(),
            trail: String::new(),
        }))
    }

    /// An error at `file:line`, with `file` displayed relative to `root`.
    pub(crate) fn at(kind: ErrorKind, file: &Path, line: u32, root: &Path) -> Self {
        let prefix = format!("{}:{line}: ", display_path(file, root));
        XacroError(Box::new(Inner {
            file: Some(file.to_path_buf()),
            line: Some(line),
            kind,
            prefix,
            trail: String::new(),
        }))
    }

    /// Appends the macro call chain (innermost first).
    pub(crate) fn with_trail(mut self, trail: String) -> Self {
        self.0.trail = trail;
        self
    }

    /// Appends a note after the macro call chain.
    pub(crate) fn with_note(mut self, note: &str) -> Self {
        self.0.trail.push_str(" (note: ");
        self.0.trail.push_str(note);
        self.0.trail.push(')');
        self
    }

    /// The file in which the error was detected, if known.
    pub fn file(&self) -> Option<&Path> {
        self.0.file.as_deref()
    }

    /// The 1-based line in [`Self::file`], if known.
    pub fn line(&self) -> Option<u32> {
        self.0.line
    }

    /// What went wrong.
    pub fn kind(&self) -> &ErrorKind {
        &self.0.kind
    }

    /// The message without the location: what went wrong, then the macro
    /// call chain in brackets when there is one.
    pub fn message(&self) -> String {
        one_line(&format!("{}{}", self.0.kind, self.0.trail))
    }

    /// Takes the error apart into its kind.
    pub fn into_kind(self) -> ErrorKind {
        self.0.kind
    }
}

/// `path` relative to `root` when below it, else as is.
pub(crate) fn display_path(path: &Path, root: &Path) -> String {
    let abs = |p: &Path| {
        let p = if p.as_os_str().is_empty() {
            Path::new(".")
        } else {
            p
        };
        std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf())
    };
    match abs(path).strip_prefix(abs(root)) {
        Ok(rel) if !rel.as_os_str().is_empty() => rel.display().to_string(),
        _ => path.display().to_string(),
    }
}

/// The candidate closest to `name` by Levenshtein distance ([`strsim::levenshtein`], in
/// `char`s), if it is close enough to be a likely typo: at most a third of the name's length
/// away (1 to 4 edits); ties go to the candidate first in sort order.
pub(crate) fn suggest<'a>(
    name: &str,
    candidates: impl IntoIterator<Item = &'a str>,
) -> Option<String> {
    let limit = (name.chars().count() / 3).clamp(1, 4);
    candidates
        .into_iter()
        .filter(|c| *c != name && !c.starts_with('*'))
        .map(|c| (strsim::levenshtein(name, c), c))
        .filter(|(d, _)| *d <= limit)
        .min()
        .map(|(_, c)| c.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suggestions() {
        assert_eq!(
            suggest("ur_robt", ["ur_robot", "cylinder_inertial"]),
            Some("ur_robot".into())
        );
        assert_eq!(suggest("xyz", ["completely_different"]), None);
        // a third of the length: 1 edit for "arm_l", 2 for "shoulder"
        assert_eq!(suggest("arm_l", ["arm_len"]), None);
        assert_eq!(suggest("shouldr", ["shoulder"]), Some("shoulder".into()));
        assert_eq!(suggest("shulr_o", ["shoulder_o"]), None);
        // a tie goes to the first in sort order; the name itself and `*block` params never
        assert_eq!(suggest("ab_c", ["ab_d", "ab_b"]), Some("ab_b".into()));
        assert_eq!(suggest("blk", ["blk", "*blk_"]), None);
    }

    #[test]
    fn display_is_one_line_with_location() {
        let e = XacroError::at(
            ErrorKind::UnknownMacro {
                name: "ur_robt".into(),
                suggestion: Some("ur_robot".into()),
            },
            Path::new("/a/robot.urdf.xacro"),
            5,
            Path::new("/a"),
        );
        assert_eq!(
            e.to_string(),
            "robot.urdf.xacro:5: no macro named 'ur_robt'; did you mean 'ur_robot'?"
        );
        assert_eq!(
            display_path(Path::new("robot.xacro"), Path::new("")),
            "robot.xacro"
        );
        assert_eq!(
            display_path(Path::new("a/inc/x.xacro"), Path::new("a")),
            "inc/x.xacro"
        );
        assert_eq!(
            display_path(Path::new("/elsewhere/x.xacro"), Path::new("a")),
            "/elsewhere/x.xacro"
        );
    }
}
