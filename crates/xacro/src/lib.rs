//! A native expander for [xacro](https://wiki.ros.org/xacro), the ROS XML
//! macro language for URDF robot descriptions.
//!
//! It follows the in-order processing of the Python `xacro` package (2.x):
//! properties (lazy by default, `scope="parent"|"global"`, property blocks),
//! `<xacro:arg>` and `name:=value` args, macros with defaults, `^`
//! forwarding, `*block`/`**block` parameters and `<xacro:insert_block>`,
//! includes (also with `ns=`), `if`/`unless`, `element`, `attribute`,
//! `${...}` Python expressions, `$(arg|find|env|optenv|dirname|eval ...)`
//! and `xacro.load_yaml`. Numbers are evaluated and printed as Python does
//! (`7/2 == 3.5`, `str(1e-05) == '1e-05'`), so the output is numerically
//! identical to Python xacro's.
//!
//! ```
//! use std::path::Path;
//! use chainacc_xacro::{expand_str, XacroOptions};
//!
//! let text = r#"<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">
//!   <xacro:property name="l" value="0.5"/>
//!   <link name="a"/><link name="b"/>
//!   <joint name="j" type="fixed"><parent link="a"/><child link="b"/>
//!     <origin xyz="0 0 ${l / 2}"/></joint>
//! </robot>"#;
//! let urdf = expand_str(text, Path::new("robot.urdf.xacro"), &XacroOptions::default()).unwrap();
//! assert!(urdf.contains(r#"<origin xyz="0 0 0.25"/>"#));
//! ```
//!
//! The API: [`expand_str`] and [`expand_file`] give the URDF, [`expand_str_full`] and
//! [`expand_file_full`] an [`Expansion`] with the warnings and the files read; [`XacroOptions`]
//! holds the args, the package folders and whether the environment may be used (not by
//! default); a [`XacroError`] is one line, `FILE:LINE: MESSAGE`, with its [`ErrorKind`];
//! [`looks_like_xacro`] tells xacro from plain URDF; [`package_name`] and [`find_package`] say how
//! `$(find)` resolves. What is supported and refused, and how the output compares with Python
//! xacro's: the crate's README.

mod detect;
mod directives;
mod dom;
mod error;
mod expand;
mod expr;
mod find;
mod macros;
mod scope;
mod serialize;
mod subst;
mod text;
mod yaml;

use std::path::{Path, PathBuf};
use std::rc::Rc;

pub use detect::looks_like_xacro;
pub use error::{ErrorKind, XacroError};

/// Stack size of the thread that runs an expansion (deep but bounded
/// recursion: element nesting, macro calls, includes).
const STACK_SIZE: usize = 256 * 1024 * 1024;

/// Options of an expansion.
#[derive(Debug, Clone, Default)]
pub struct XacroOptions {
    /// Command-line style args (`name:=value` as `("name", "value")`); they
    /// override `<xacro:arg>` defaults.
    pub args: Vec<(String, String)>,
    /// Package directories for `$(find NAME)`, consulted first.
    pub package_paths: Vec<(String, PathBuf)>,
    /// Whether `$(find)` may search `ROS_PACKAGE_PATH` and
    /// `AMENT_PREFIX_PATH`, and `$(env)`/`$(optenv)` may read the process
    /// environment. Off by default, so expansions are hermetic.
    pub use_environment: bool,
}

impl XacroOptions {
    /// Adds an arg (`name:=value`).
    pub fn arg(mut self, name: impl Into<String>, value: impl Into<String>) -> Self {
        self.args.push((name.into(), value.into()));
        self
    }

    /// Adds a package directory for `$(find name)`.
    pub fn package(mut self, name: impl Into<String>, dir: impl Into<PathBuf>) -> Self {
        self.package_paths.push((name.into(), dir.into()));
        self
    }
}

/// The result of an expansion with its side information.
#[derive(Debug, Clone, PartialEq)]
pub struct Expansion {
    /// The expanded document as URDF XML text.
    pub urdf: String,
    /// Warnings (what Python xacro prints to stderr: `xacro.warning(...)`,
    /// unknown directive attributes, ...), one line each.
    pub warnings: Vec<String>,
    /// Files read besides the top-level one (includes and YAML files).
    pub included_files: Vec<PathBuf>,
}

/// Runs `f` on a thread with a large stack; a panic becomes an error.
fn run<T: Send>(f: impl FnOnce() -> Result<T, XacroError> + Send) -> Result<T, XacroError> {
    std::thread::scope(|s| {
        let spawned = std::thread::Builder::new()
            .name("xacro".into())
            .stack_size(STACK_SIZE)
            .spawn_scoped(s, f);
        match spawned {
            Ok(handle) => handle.join().unwrap_or_else(|_| {
                Err(XacroError::new(ErrorKind::Directive(
                    "internal error: the xacro expander panicked".into(),
                )))
            }),
            Err(e) => Err(XacroError::new(ErrorKind::Directive(format!(
                "cannot start the expander thread: {e}"
            )))),
        }
    })
}

fn expand_impl(text: &str, origin: &Path, options: &XacroOptions) -> Result<Expansion, XacroError> {
    let root_dir = origin.parent().unwrap_or(Path::new(""));
    let file = Rc::new(origin.to_path_buf());
    let doc = dom::parse(text, file)
        .map_err(|p| XacroError::at(ErrorKind::Xml(p.message), origin, p.line, root_dir))?;
    let mut ex = expand::Expander::new(options, origin);
    let result = ex.eval_element(&doc.root, 0, 0);
    let unused = ex.unused_args();
    let mut root = match result {
        Ok(root) => root,
        // the misspelt arg may be the cause: say so in the error
        Err(e) => return Err(unused.iter().fold(e, |e, u| e.with_note(u))),
    };
    let file = error::display_path(origin, root_dir);
    ex.warnings
        .extend(unused.iter().map(|u| format!("{file}: warning: {u}")));
    if let Some(ns) = doc.root.attr("xacro:targetNamespace") {
        root.set_attr("xmlns", ns.to_string());
    }
    let urdf = serialize::write_document(&doc.before, &root, &doc.after);
    Ok(Expansion {
        urdf,
        warnings: ex.warnings,
        included_files: ex.included,
    })
}

/// Expands xacro `text` as if it were the file `origin` (used for relative
/// includes, `$(dirname)` and error messages; it need not exist).
pub fn expand_str_full(
    text: &str,
    origin: &Path,
    options: &XacroOptions,
) -> Result<Expansion, XacroError> {
    run(|| expand_impl(text, origin, options))
}

/// Expands xacro `text` as if it were the file `origin`; returns the URDF.
pub fn expand_str(text: &str, origin: &Path, options: &XacroOptions) -> Result<String, XacroError> {
    expand_str_full(text, origin, options).map(|e| e.urdf)
}

/// Expands the xacro file at `path`, with warnings and the files it read.
pub fn expand_file_full(path: &Path, options: &XacroOptions) -> Result<Expansion, XacroError> {
    let text = std::fs::read_to_string(path).map_err(|e| {
        XacroError::new(ErrorKind::Io {
            path: path.to_path_buf(),
            reason: e.to_string(),
        })
    })?;
    expand_str_full(&text, path, options)
}

/// Expands the xacro file at `path`; returns the URDF.
pub fn expand_file(path: &Path, options: &XacroOptions) -> Result<String, XacroError> {
    expand_file_full(path, options).map(|e| e.urdf)
}

/// The name in `dir/package.xml`, if that file exists and names its package.
///
/// # Example
/// ```
/// # use std::path::Path;
/// let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/xacro/ur_description");
/// assert_eq!(chainacc_xacro::package_name(&dir).as_deref(), Some("ur_description"));
/// assert_eq!(chainacc_xacro::package_name(Path::new("/nonexistent")), None);
/// ```
pub fn package_name(dir: &Path) -> Option<String> {
    find::package_xml_name(dir)
}

/// Resolves `$(find name)` with the given options (explicit package paths,
/// then, if enabled, `ROS_PACKAGE_PATH` and `AMENT_PREFIX_PATH`).
///
/// # Example
/// ```
/// use chainacc_xacro::{XacroOptions, find_package};
/// let options = XacroOptions::default().package("ur_description", "/opt/ur_description");
/// assert_eq!(
///     find_package("ur_description", &options),
///     Some("/opt/ur_description".into())
/// );
/// assert_eq!(find_package("franka_description", &options), None);
/// ```
pub fn find_package(name: &str, options: &XacroOptions) -> Option<PathBuf> {
    find::PackageResolver::new(options).find(name)
}
