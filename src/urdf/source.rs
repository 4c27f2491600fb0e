//! Reading a robot description file: plain URDF, or xacro expanded by [`chainacc_xacro`].
//!
//! A file is xacro when its name ends in `.xacro` (`robot.urdf.xacro`) or when its text uses xacro
//! ([`xacro::looks_like_xacro`]: `<xacro:...>` elements or `${...}`/`$(...)` in attribute
//! values, comments left out). Messages about the URDF that an expansion produced name the xacro file as
//! `FILE (xacro output)`; their line numbers are lines of `chainacc xacro FILE ARGS...`.

use super::{ChainSpec, TipGuess, chain_from_str, guess_tip};
use crate::error::{Error, Result};
use crate::model::Chain;
use chainacc_xacro::{self as xacro, XacroError, XacroOptions};
use std::path::{Path, PathBuf};

/// How xacro files are expanded: their args and where their packages are.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct XacroSettings {
    /// `NAME:=VALUE` args, in order; they override the `<xacro:arg>` defaults.
    pub args: Vec<(String, String)>,
    /// `NAME=DIR`: the folder of package `NAME` for `$(find NAME)`, looked up before the
    /// environment.
    pub package_paths: Vec<(String, PathBuf)>,
    /// Leave the environment out: `$(find)` does not search `ROS_PACKAGE_PATH` and
    /// `AMENT_PREFIX_PATH`, and `$(env)`/`$(optenv)` see no variables. Default `false`.
    pub hermetic: bool,
}

impl XacroSettings {
    /// The expander's options for the file at `path`: the package folders given, then the
    /// package the file lies in.
    fn options(&self, path: &Path) -> XacroOptions {
        let mut package_paths = self.package_paths.clone();
        if let Some(own) = enclosing_package(path)
            && !package_paths.iter().any(|(n, _)| *n == own.0)
        {
            package_paths.push(own);
        }
        XacroOptions {
            args: self.args.clone(),
            package_paths,
            use_environment: !self.hermetic,
        }
    }

    /// Whether nothing is set (no args, no package paths).
    pub fn is_empty(&self) -> bool {
        self.args.is_empty() && self.package_paths.is_empty()
    }
}

/// The ROS package a file lies in: the nearest folder above it with a `package.xml`, and the
/// package's name there.
fn enclosing_package(path: &Path) -> Option<(String, PathBuf)> {
    let abs = std::path::absolute(path).ok()?;
    let dir = abs
        .ancestors()
        .skip(1)
        .find(|d| d.join("package.xml").is_file())?;
    Some((xacro::package_name(dir)?, dir.to_path_buf()))
}

/// Reads a `NAME:=VALUE` xacro arg.
///
/// # Example
/// ```
/// use chainacc::urdf::source::parse_xacro_arg;
/// assert_eq!(parse_xacro_arg("ur_type:=ur5e").unwrap(), ("ur_type".into(), "ur5e".into()));
/// assert!(parse_xacro_arg("ur_type=ur5e").is_err());
/// ```
///
/// # Errors
/// [`Error::InvalidInput`] without `:=` or with an empty name.
pub fn parse_xacro_arg(text: &str) -> Result<(String, String)> {
    match text.split_once(":=") {
        Some((name, value)) if !name.trim().is_empty() => {
            Ok((name.trim().to_string(), value.to_string()))
        }
        _ => Err(Error::InvalidInput(format!(
            "'{text}' is not a xacro arg: write NAME:=VALUE, e.g. ur_type:=ur5e"
        ))),
    }
}

/// Reads a `--package-path NAME=DIR` value.
///
/// # Errors
/// [`Error::InvalidInput`] without `=`, or with an empty name or folder.
pub fn parse_package_path(text: &str) -> Result<(String, PathBuf)> {
    match text.split_once('=') {
        Some((name, dir)) if !name.trim().is_empty() && !dir.is_empty() => {
            Ok((name.trim().to_string(), PathBuf::from(dir)))
        }
        _ => Err(Error::InvalidInput(format!(
            "--package-path '{text}': write NAME=DIR, e.g. ur_description=./ur_description"
        ))),
    }
}

/// Whether the file at `path` with this text is xacro: by its name (`*.xacro`) or its content.
pub fn is_xacro(path: &Path, text: &str) -> bool {
    let by_name = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("xacro"));
    by_name || xacro::looks_like_xacro(text)
}

/// A robot description as read: its URDF text (the expansion of a xacro file), and how messages
/// name it.
#[derive(Debug, Clone)]
pub struct Description {
    /// The file read.
    pub path: PathBuf,
    /// The URDF text.
    pub urdf: String,
    /// Whether the file was xacro (and `urdf` its expansion).
    pub expanded: bool,
    /// The expander's warnings (what Python xacro prints on stderr), one line each.
    pub warnings: Vec<String>,
}

impl Description {
    /// Reads the file at `path`; a xacro file is expanded with `settings`.
    ///
    /// # Errors
    /// [`Error::Io`] when the file cannot be read, [`Error::Xacro`] naming the xacro file, line
    /// and the undefined property, macro or arg, and [`Error::Urdf`] for xacro args given with a
    /// plain URDF file.
    ///
    /// # Example
    /// ```
    /// use chainacc::urdf::source::{Description, XacroSettings};
    /// let d = Description::read("robots/rrr.urdf", &XacroSettings::default()).unwrap();
    /// assert!(!d.expanded);
    /// assert_eq!(d.chain(&Default::default()).unwrap().type_string(), "R-R-R");
    /// ```
    pub fn read(path: impl AsRef<Path>, settings: &XacroSettings) -> Result<Self> {
        let path = path.as_ref();
        let text = crate::error::read_text(path)?;
        Self::from_text(text, path, settings)
    }

    /// The description in `text`, read as if from the file `path` (xacro includes and
    /// `$(dirname)` are resolved against its folder).
    ///
    /// # Errors
    /// As [`Description::read`].
    pub fn from_text(text: String, path: &Path, settings: &XacroSettings) -> Result<Self> {
        if !is_xacro(path, &text) {
            if let Some((name, _)) = settings.args.first() {
                return Err(Error::Urdf {
                    origin: path.display().to_string(),
                    message: format!(
                        "xacro arg {name}:=... given, but this is plain URDF, not xacro"
                    ),
                });
            }
            return Ok(Self {
                path: path.to_path_buf(),
                urdf: text,
                expanded: false,
                warnings: Vec::new(),
            });
        }
        let expansion = xacro::expand_str_full(&text, path, &settings.options(path))
            .map_err(|e| xacro_error(e, path))?;
        Ok(Self {
            path: path.to_path_buf(),
            urdf: without_comments(&expansion.urdf),
            expanded: true,
            warnings: expansion.warnings,
        })
    }

    /// The name of the URDF text in messages: the file, or `FILE (xacro output)` for an
    /// expansion.
    pub fn origin(&self) -> String {
        if self.expanded {
            format!("{} (xacro output)", self.path.display())
        } else {
            self.path.display().to_string()
        }
    }

    /// The chain that `spec` selects ([`chain_from_str`]).
    ///
    /// # Errors
    /// As [`chain_from_str`], naming [`Description::origin`].
    pub fn chain(&self, spec: &ChainSpec) -> Result<Chain> {
        chain_from_str(&self.urdf, &self.origin(), spec)
    }

    /// The tip [`guess_tip`] chooses below `base`.
    ///
    /// # Errors
    /// As [`guess_tip`].
    pub fn guess_tip(&self, base: Option<&str>) -> Result<TipGuess> {
        guess_tip(&self.urdf, &self.origin(), base)
    }
}

/// Expands the xacro file at `path` (what `chainacc xacro` prints), with the expander's warnings.
///
/// # Errors
/// [`Error::Io`] when the file cannot be read, else as [`Description::read`].
pub fn expand_xacro_file(path: &Path, settings: &XacroSettings) -> Result<(String, Vec<String>)> {
    let text = crate::error::read_text(path)?;
    xacro::expand_str_full(&text, path, &settings.options(path))
        .map(|e| (e.urdf, e.warnings))
        .map_err(|e| xacro_error(e, path))
}

/// The expander's error as chainacc's: the file as opened and the line, then the message.
fn xacro_error(e: XacroError, top: &Path) -> Error {
    let origin = match (e.file(), e.line()) {
        (Some(f), Some(l)) => format!("{}:{l}", f.display()),
        (Some(f), None) => f.display().to_string(),
        (None, _) => top.display().to_string(),
    };
    Error::Xacro {
        origin,
        message: e.message(),
    }
}

/// The expanded URDF with its comments blanked out (their line breaks kept, so lines still match
/// `chainacc xacro`'s output): xacro keeps the source's comments, and one that quotes xacro
/// syntax must not make the URDF reader take the expansion for xacro.
fn without_comments(urdf: &str) -> String {
    let mut out = String::with_capacity(urdf.len());
    let mut rest = urdf;
    while let Some(start) = rest.find("<!--") {
        out.push_str(&rest[..start]);
        let body = &rest[start..];
        let end = body.find("-->").map_or(body.len(), |p| p + 3);
        out.extend(body[..end].chars().filter(|&c| c == '\n'));
        rest = &body[end..];
    }
    out.push_str(rest);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn comments_are_blanked_keeping_lines() {
        let text = "<robot>\n<!-- a\n<xacro:b/> -->\n<link name=\"x\"/><!--c-->\n</robot>";
        assert_eq!(
            without_comments(text),
            "<robot>\n\n\n<link name=\"x\"/>\n</robot>"
        );
        assert_eq!(without_comments("<a/><!-- open"), "<a/>");
    }

    #[test]
    fn args_and_package_paths_parse() {
        assert_eq!(
            parse_xacro_arg(" name:=a:=b").unwrap(),
            ("name".into(), "a:=b".into())
        );
        assert_eq!(parse_xacro_arg("x:=").unwrap(), ("x".into(), String::new()));
        assert!(parse_xacro_arg(":=1").is_err());
        assert_eq!(
            parse_package_path("ur_description=../ur").unwrap(),
            ("ur_description".into(), PathBuf::from("../ur"))
        );
        for bad in ["ur_description", "=dir", "name="] {
            assert!(parse_package_path(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn xacro_is_told_by_name_or_content() {
        assert!(is_xacro(Path::new("r.urdf.XACRO"), "<robot/>"));
        assert!(is_xacro(
            Path::new("r.urdf"),
            "<robot><link name=\"${p}\"/></robot>"
        ));
        assert!(!is_xacro(
            Path::new("r.urdf"),
            "<robot><!-- ${p} --><link name=\"a\"/></robot>"
        ));
    }
}
