//! The xacro tests' helpers: the test data of `tests/data/xacro` (the UR and Franka packages, the
//! reference expansions). The expander's own tests (`crates/xacro/tests/`) have their copy of
//! these few names with the expansion and comparison helpers.

use std::path::PathBuf;

/// Every UR type of `ur_description`.
pub(crate) const UR_TYPES: [&str; 9] = [
    "ur3", "ur3e", "ur5", "ur5e", "ur10", "ur10e", "ur16e", "ur20", "ur30",
];
/// Every Franka arm of `franka_description`.
pub(crate) const FRANKA_ARMS: [&str; 3] = ["fr3", "fp3", "fer"];

/// `tests/data/xacro`.
pub(crate) fn data_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/xacro")
}

/// The args as owned pairs.
pub(crate) fn owned(args: &[(&str, &str)]) -> Vec<(String, String)> {
    args.iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect()
}

/// The two test packages and their folders.
pub(crate) fn test_packages() -> Vec<(String, PathBuf)> {
    let data = data_dir();
    vec![
        ("ur_description".into(), data.join("ur_description")),
        ("franka_description".into(), data.join("franka_description")),
    ]
}

/// A reference variant: its name in `expected/`, the file below [`data_dir`] and the args.
pub(crate) type Variant = (
    &'static str,
    &'static str,
    &'static [(&'static str, &'static str)],
);

/// The further variants of `expected/`: safety controllers and a prefix, self-collision links
/// and ros2_control, another end effector, two arms from one file.
pub(crate) const VARIANTS: [Variant; 4] = [
    (
        "extra_ur10e_safety_prefix",
        "ur_description/urdf/ur.urdf.xacro",
        &[
            ("ur_type", "ur10e"),
            ("name", "ur"),
            ("safety_limits", "true"),
            ("tf_prefix", "left_"),
        ],
    ),
    (
        "extra_fr3_sc_ros2_control",
        "franka_description/robots/fr3/fr3.urdf.xacro",
        &[("with_sc", "true"), ("ros2_control", "true")],
    ),
    (
        "extra_fp3_cobot_pump",
        "franka_description/robots/fp3/fp3.urdf.xacro",
        &[("ee_id", "cobot_pump")],
    ),
    (
        "extra_multi_arm",
        "franka_description/robots/multi_arm/multi_arm.urdf.xacro",
        &[],
    ),
];

/// The reference output without the banner comment Python xacro adds.
pub(crate) fn without_banner(urdf: &str) -> String {
    urdf.lines()
        .filter(|l| !(l.starts_with("<!-- |") || l.starts_with("<!-- ====")))
        .collect::<Vec<_>>()
        .join("\n")
}
