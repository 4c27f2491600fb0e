//! `looks_like_xacro` on real files.

use crate::common;

use std::path::Path;

use chainacc_xacro::looks_like_xacro;
use common::data_dir;

fn files_with(dir: &Path, ext: &str, out: &mut Vec<std::path::PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            files_with(&path, ext, out);
        } else if path.to_string_lossy().ends_with(ext) {
            out.push(path);
        }
    }
}

#[test]
fn plain_urdf_with_xacro_in_comments_is_not_xacro() {
    let text =
        std::fs::read_to_string(data_dir().join("plain/generated_with_comments.urdf")).unwrap();
    assert!(text.contains("<xacro:include") && text.contains("${prefix}"));
    assert!(!looks_like_xacro(&text));
    // xacro's own output keeps comments with ${...} (the Franka descriptions)
    let mut expected = Vec::new();
    files_with(&data_dir().join("expected"), ".urdf", &mut expected);
    assert!(expected.len() >= 15);
    let with_dollar = expected
        .iter()
        .filter(|p| std::fs::read_to_string(p).unwrap().contains("${"))
        .count();
    assert!(with_dollar >= 6);
    for path in expected {
        assert!(
            !looks_like_xacro(&std::fs::read_to_string(&path).unwrap()),
            "{}",
            path.display()
        );
    }
}

#[test]
fn xacro_files_are_xacro() {
    let mut files = Vec::new();
    files_with(&data_dir(), ".xacro", &mut files);
    assert!(files.len() >= 20);
    for path in files {
        assert!(
            looks_like_xacro(&std::fs::read_to_string(&path).unwrap()),
            "{}",
            path.display()
        );
    }
}
