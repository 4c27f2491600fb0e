//! proptest strategies for random chains: joint kinds, axes and joint origins.

use chainacc::JointKind;
use proptest::prelude::*;
use std::f64::consts::PI;

/// A moving joint's kind: revolute, continuous or prismatic.
pub(crate) fn joint_kind() -> impl Strategy<Value = JointKind> {
    prop_oneof![
        Just(JointKind::Revolute),
        Just(JointKind::Continuous),
        Just(JointKind::Prismatic)
    ]
}

/// A direction whose norm is bounded away from zero (Chain::new normalises it).
pub(crate) fn axis() -> impl Strategy<Value = [f64; 3]> {
    prop::array::uniform3(-1.0f64..1.0).prop_filter("axis too short", |a| {
        (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt() > 0.1
    })
}

/// An origin's `xyz`, in [-0.5, 0.5] m.
pub(crate) fn xyz() -> impl Strategy<Value = [f64; 3]> {
    prop::array::uniform3(-0.5f64..0.5)
}

/// An origin's `rpy`, in [-pi, pi].
pub(crate) fn rpy() -> impl Strategy<Value = [f64; 3]> {
    prop::array::uniform3(-PI..PI)
}
