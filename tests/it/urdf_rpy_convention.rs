//! Regression test for the classic URDF trap: `rpy` is fixed-axis X, then Y, then Z, so
//! `R = Rz(yaw) Ry(pitch) Rx(roll)`. Composing it as intrinsic X-Y-Z (`Rx Ry Rz`) agrees only when at
//! most one angle is non-zero, so the angles here are all non-zero and the test checks that the two
//! products really differ.

use chainacc::urdf::{ChainSpec, chain_from_str};
use chainacc::{fk, screw};
use nalgebra::{Matrix3, Vector3};

use crate::common;
use common::compare::max_abs_diff;

const ROLL: f64 = 0.3;
const PITCH: f64 = -0.7;
const YAW: f64 = 1.1;

fn rx(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}

fn ry(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
}

fn rz(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

/// A fixed joint with all three rpy angles non-zero, then a revolute joint about z, then the tip.
fn urdf_text() -> String {
    format!(
        r#"<?xml version="1.0"?>
<robot name="rpy_trap">
  <link name="base"/>
  <link name="mount"/>
  <link name="arm"/>
  <joint name="mount_joint" type="fixed">
    <parent link="base"/>
    <child link="mount"/>
    <origin xyz="0.1 -0.2 0.3" rpy="{ROLL} {PITCH} {YAW}"/>
  </joint>
  <joint name="turn" type="revolute">
    <parent link="mount"/>
    <child link="arm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/>
  </joint>
</robot>
"#
    )
}

#[test]
fn fixed_joint_rpy_is_rz_ry_rx() {
    let chain = chain_from_str(&urdf_text(), "rpy_trap.urdf", &ChainSpec::default()).unwrap();
    assert_eq!(chain.dof(), 1);
    let expected = rz(YAW) * ry(PITCH) * rx(ROLL);
    let intrinsic_xyz = rx(ROLL) * ry(PITCH) * rz(YAW);
    // The trap is real for these angles: the two conventions differ by far more than rounding.
    assert!(
        max_abs_diff(&expected, &intrinsic_xyz) > 0.1,
        "the angles do not separate the two conventions"
    );

    let home = fk::tool_pose(&chain, &[0.0]);
    let r = home.rotation.matrix();
    assert!(
        max_abs_diff(r, &expected) < 1e-14,
        "home rotation {r} is not Rz Ry Rx {expected}"
    );
    assert!(
        max_abs_diff(r, &intrinsic_xyz) > 0.1,
        "home rotation equals the intrinsic X-Y-Z product"
    );
    let dp = (home.translation.vector - Vector3::new(0.1, -0.2, 0.3))
        .abs()
        .max();
    assert!(dp < 1e-15, "home position off by {dp:e}");

    // The revolute joint turns about the rotated z axis: R(q) = Rz Ry Rx Rz(q), by PoE and by
    // frame chaining alike.
    let q = 0.8;
    let turned = expected * rz(q);
    for (name, pose) in [
        ("product of exponentials", fk::tool_pose(&chain, &[q])),
        ("frame chaining", fk::frame_chaining(&chain, &[q])),
    ] {
        let d = max_abs_diff(pose.rotation.matrix(), &turned);
        assert!(d < 1e-14, "{name}: rotation at q = {q} off by {d:e}");
    }
    // The joint's screw axis is the third column of the mount rotation.
    let w = chain.screws()[0].w;
    let dw = (w - expected.column(2)).abs().max();
    assert!(dw < 1e-15, "joint axis {w} is not the mount's z axis");
}

#[test]
fn rotation_from_rpy_is_rz_ry_rx() {
    let expected = rz(YAW) * ry(PITCH) * rx(ROLL);
    let r = screw::rotation_from_rpy(ROLL, PITCH, YAW);
    assert!(
        max_abs_diff(r.matrix(), &expected) < 1e-15,
        "rotation_from_rpy {r} is not Rz Ry Rx"
    );
    assert!(max_abs_diff(r.matrix(), &(rx(ROLL) * ry(PITCH) * rz(YAW))) > 0.1);

    // With one angle non-zero every convention agrees, which is why the trap hides.
    for (roll, pitch, yaw, single) in [
        (ROLL, 0.0, 0.0, rx(ROLL)),
        (0.0, PITCH, 0.0, ry(PITCH)),
        (0.0, 0.0, YAW, rz(YAW)),
    ] {
        let r = screw::rotation_from_rpy(roll, pitch, yaw);
        assert!(max_abs_diff(r.matrix(), &single) < 1e-15);
    }

    // pose_from_xyz_rpy uses the same rotation.
    let t = screw::pose_from_xyz_rpy([1.0, 2.0, 3.0], [ROLL, PITCH, YAW]);
    assert!(max_abs_diff(t.rotation.matrix(), &expected) < 1e-15);
    assert_eq!(t.translation.vector, Vector3::new(1.0, 2.0, 3.0));
}
