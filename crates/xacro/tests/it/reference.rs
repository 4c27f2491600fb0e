//! Real robot descriptions against the Python xacro reference expansions in
//! the repository's `tests/data/xacro/expected/` (regenerate with
//! `tests/reference/expand_reference.sh`).

use crate::common;

use chainacc_xacro::{expand_file, expand_file_full};
use common::{
    FRANKA_ARMS, UR_TYPES, VARIANTS, assert_same_model, assert_same_tree, data_dir, options,
    without_banner,
};

fn expected(name: &str) -> String {
    let path = data_dir().join("expected").join(format!("{name}.urdf"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn check(name: &str, got: &str) {
    let want = expected(name);
    assert_same_model(got, &want, name);
    assert_same_tree(got, &want, name);
    // the layout follows Python xacro too: identical text apart from the banner
    assert_eq!(
        without_banner(got).trim_end(),
        without_banner(&want).trim_end(),
        "{name}: text"
    );
}

#[test]
fn universal_robots_match_python_xacro() {
    let file = data_dir().join("ur_description/urdf/ur.urdf.xacro");
    for ur_type in UR_TYPES {
        let opts = options(&[("ur_type", ur_type), ("name", "ur")]);
        let got = expand_file(&file, &opts).unwrap_or_else(|e| panic!("{ur_type}: {e}"));
        check(ur_type, &got);
        let model = common::model(&got);
        assert_eq!(model.joints.len(), 12, "{ur_type}");
        assert_eq!(model.joints["shoulder_pan_joint"].kind, "revolute");
    }
}

#[test]
fn franka_arms_match_python_xacro() {
    for arm in FRANKA_ARMS {
        let file = data_dir().join(format!("franka_description/robots/{arm}/{arm}.urdf.xacro"));
        for (hand, suffix) in [("true", "hand"), ("false", "nohand")] {
            let name = format!("{arm}_{suffix}");
            let expansion = expand_file_full(&file, &options(&[("hand", hand)]))
                .unwrap_or_else(|e| panic!("{name}: {e}"));
            assert!(
                expansion.warnings.is_empty(),
                "{name}: {:?}",
                expansion.warnings
            );
            check(&name, &expansion.urdf);
            let model = common::model(&expansion.urdf);
            assert_eq!(
                model.joints.contains_key(&format!("{arm}_finger_joint1")),
                hand == "true"
            );
        }
    }
}

#[test]
fn further_variants_match_python_xacro() {
    for (name, file, args) in VARIANTS {
        let got = expand_file(&data_dir().join(file), &options(args))
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        check(name, &got);
    }
}

#[test]
fn ur_kinematics_come_from_the_yaml_files() {
    // the joint origins are the values of config/<type>/default_kinematics.yaml
    let file = data_dir().join("ur_description/urdf/ur.urdf.xacro");
    let got = expand_file(&file, &options(&[("ur_type", "ur10e"), ("name", "ur")])).unwrap();
    let model = common::model(&got);
    let lift = &model.joints["shoulder_lift_joint"];
    // the YAML value (1.570796327), not pi/2
    assert_eq!(
        lift.rpy,
        vec!["1.570796327".parse::<f64>().unwrap(), 0.0, 0.0]
    );
    let wrist3 = &model.joints["wrist_3_joint"];
    assert_eq!(wrist3.kind, "revolute");
    assert_eq!(
        model.joints["shoulder_pan_joint"].limit["upper"],
        2.0 * std::f64::consts::PI
    );
}

#[test]
fn included_files_are_reported() {
    let file = data_dir().join("ur_description/urdf/ur.urdf.xacro");
    let e = expand_file_full(&file, &options(&[("ur_type", "ur5e"), ("name", "ur")])).unwrap();
    let names: Vec<String> = e
        .included_files
        .iter()
        .filter_map(|p| p.file_name().map(|n| n.to_string_lossy().into_owned()))
        .collect();
    for want in [
        "ur_macro.xacro",
        "ur_common.xacro",
        "default_kinematics.yaml",
        "joint_limits.yaml",
    ] {
        assert!(names.iter().any(|n| n == want), "{want} not in {names:?}");
    }
}
