//! `$(find PKG)`: locating ROS package directories.
//!
//! Order: the caller's explicit `NAME=DIR` pairs, then `ROS_PACKAGE_PATH`
//! (a listed directory that is the package itself by its `package.xml`, that
//! holds a folder named after the package, or — searched a few levels deep —
//! holds the package's `package.xml`), then `AMENT_PREFIX_PATH`
//! (`<prefix>/share/<pkg>`). The environment is consulted only when
//! [`XacroOptions::use_environment`](super::XacroOptions) is set.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use super::XacroOptions;

/// How deep below a `ROS_PACKAGE_PATH` entry packages are searched.
const CRAWL_DEPTH: usize = 3;

/// The `<name>` in a `package.xml`, if the file exists and parses.
pub(crate) fn package_xml_name(dir: &Path) -> Option<String> {
    let text = std::fs::read_to_string(dir.join("package.xml")).ok()?;
    let doc = roxmltree::Document::parse_with_options(
        &text,
        roxmltree::ParsingOptions {
            allow_dtd: true,
            ..Default::default()
        },
    )
    .ok()?;
    let name = doc
        .root_element()
        .children()
        .find(|n| n.has_tag_name("name"))?;
    Some(name.text()?.trim().to_string())
}

fn crawl(dir: &Path, pkg: &str, depth: usize) -> Option<PathBuf> {
    if depth > CRAWL_DEPTH {
        return None;
    }
    let mut subdirs: Vec<PathBuf> = std::fs::read_dir(dir)
        .ok()?
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.is_dir())
        .filter(|p| {
            !p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with('.'))
        })
        .collect();
    subdirs.sort();
    for sub in &subdirs {
        if ["CATKIN_IGNORE", "COLCON_IGNORE", "AMENT_IGNORE"]
            .iter()
            .any(|f| sub.join(f).exists())
        {
            continue;
        }
        if sub.join("package.xml").is_file() {
            if package_xml_name(sub).as_deref() == Some(pkg) {
                return Some(sub.clone());
            }
            continue; // packages do not nest
        }
        if let Some(found) = crawl(sub, pkg, depth + 1) {
            return Some(found);
        }
    }
    None
}

/// Looks `pkg` up in the directories of a `ROS_PACKAGE_PATH`-style list.
pub(crate) fn search_ros_package_path(paths: &[PathBuf], pkg: &str) -> Option<PathBuf> {
    for dir in paths {
        if package_xml_name(dir).as_deref() == Some(pkg) {
            return Some(dir.clone());
        }
        let candidate = dir.join(pkg);
        if candidate.is_dir() {
            return Some(candidate);
        }
    }
    paths.iter().find_map(|dir| crawl(dir, pkg, 1))
}

/// Looks `pkg` up below the prefixes of an `AMENT_PREFIX_PATH`-style list.
pub(crate) fn search_ament_prefix_path(prefixes: &[PathBuf], pkg: &str) -> Option<PathBuf> {
    prefixes
        .iter()
        .map(|p| p.join("share").join(pkg))
        .find(|d| d.is_dir())
}

/// Resolves package names, caching the answers.
#[derive(Debug)]
pub(crate) struct PackageResolver {
    explicit: Vec<(String, PathBuf)>,
    use_environment: bool,
    cache: HashMap<String, Option<PathBuf>>,
}

impl PackageResolver {
    /// A resolver for the given options.
    pub(crate) fn new(opts: &XacroOptions) -> Self {
        PackageResolver {
            // relative directories would otherwise be joined to the including file's directory
            explicit: opts
                .package_paths
                .iter()
                .map(|(n, d)| {
                    (
                        n.clone(),
                        std::path::absolute(d).unwrap_or_else(|_| d.clone()),
                    )
                })
                .collect(),
            use_environment: opts.use_environment,
            cache: HashMap::new(),
        }
    }

    /// The directory of package `pkg`.
    pub(crate) fn find(&mut self, pkg: &str) -> Option<PathBuf> {
        if let Some(hit) = self.cache.get(pkg) {
            return hit.clone();
        }
        let found = self.lookup(pkg);
        self.cache.insert(pkg.to_string(), found.clone());
        found
    }

    fn lookup(&self, pkg: &str) -> Option<PathBuf> {
        if let Some((_, dir)) = self.explicit.iter().find(|(name, _)| name == pkg) {
            return Some(dir.clone());
        }
        if !self.use_environment {
            return None;
        }
        let list = |var: &str| -> Vec<PathBuf> {
            std::env::var_os(var)
                .map(|v| {
                    std::env::split_paths(&v)
                        .filter(|p| !p.as_os_str().is_empty())
                        .collect()
                })
                .unwrap_or_default()
        };
        search_ros_package_path(&list("ROS_PACKAGE_PATH"), pkg)
            .or_else(|| search_ament_prefix_path(&list("AMENT_PREFIX_PATH"), pkg))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn explicit_paths_win_and_environment_is_optional() {
        let opts = XacroOptions {
            package_paths: vec![("pkg".into(), PathBuf::from("/somewhere/pkg"))],
            ..Default::default()
        };
        let mut r = PackageResolver::new(&opts);
        assert_eq!(r.find("pkg"), Some(PathBuf::from("/somewhere/pkg")));
        assert_eq!(r.find("definitely_not_a_package_xyz"), None);
    }

    #[test]
    fn searches_package_and_prefix_paths() {
        let tmp = std::env::temp_dir().join(format!("xacro_find_{}", std::process::id()));
        let pkg = tmp.join("src/group/my_pkg_dir");
        std::fs::create_dir_all(&pkg).unwrap();
        std::fs::write(
            pkg.join("package.xml"),
            "<package><name>my_pkg</name></package>",
        )
        .unwrap();
        std::fs::create_dir_all(tmp.join("install/share/other_pkg")).unwrap();
        let ros = [tmp.join("src")];
        assert_eq!(search_ros_package_path(&ros, "my_pkg"), Some(pkg.clone()));
        assert_eq!(
            search_ros_package_path(std::slice::from_ref(&pkg), "my_pkg"),
            Some(pkg.clone())
        );
        assert_eq!(
            search_ros_package_path(&ros, "group"),
            Some(tmp.join("src/group"))
        );
        let prefixes = [tmp.join("install")];
        assert_eq!(
            search_ament_prefix_path(&prefixes, "other_pkg"),
            Some(tmp.join("install/share/other_pkg"))
        );
        assert_eq!(search_ament_prefix_path(&prefixes, "my_pkg"), None);
        let _ = std::fs::remove_dir_all(&tmp);
    }
}
