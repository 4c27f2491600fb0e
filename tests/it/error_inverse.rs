//! The inverse models: identification over random configurations, minimum-norm parameter errors,
//! allowed parameter errors, and statistical tolerances checked by Monte Carlo (the existing
//! joint-error yield and the exact model's own).

use chainacc::errors::identify::{identify, random_configurations};
use chainacc::errors::inverse::{Share, allowed_errors, min_norm};
use chainacc::errors::statistical::{monte_carlo, statistical};
use chainacc::errors::{ErrorModel, ErrorType, ParameterSet};
use chainacc::tolerance::Method;
use chainacc::tolerance::yield_mc::{Distribution, YieldOptions, yield_estimate};
use chainacc::tolerance::{Allowed, Row};
use nalgebra::DVector;

use crate::common;
use common::fixtures::{rrr_tool_chain as rrr_tool, ur5};

fn set_of(model: &ErrorModel, names: &[&str]) -> ParameterSet {
    let cat = model.catalogue();
    let idx = names.iter().map(|n| cat.index(n).unwrap()).collect();
    ParameterSet::with_values(cat, idx, vec![0.0; names.len()]).unwrap()
}

#[test]
fn rrr_me_rank_is_fifteen_of_twenty_one_with_the_along_axis_directions_named() {
    let chain = rrr_tool();
    let model = ErrorModel::new(&chain).unwrap();
    let idx = model.catalogue().model(ErrorType::Me);
    let set = ParameterSet::with_values(model.catalogue(), idx, vec![0.0; 21]).unwrap();
    let id = identify(&model, &set, &random_configurations(&chain, 50, 1)).unwrap();
    assert_eq!((id.rank, id.parameters.len()), (15, 21));
    assert_eq!(
        id.no_effect,
        [
            "joint1.axis.pz",
            "joint1.axis.kz",
            "joint2.axis.px",
            "joint2.axis.kx",
            "joint3.axis.px",
            "joint3.axis.kx"
        ]
    );
    assert_eq!(id.combinations.len(), 6);
    assert!(
        id.combinations[0]
            .text
            .starts_with("moving the axis point of joint1 along its own axis")
    );
    assert!(
        id.combinations[1]
            .text
            .starts_with("changing the axis direction of joint1 along itself")
    );
    // The same with other seeds and more samples.
    let again = identify(&model, &set, &random_configurations(&chain, 200, 9)).unwrap();
    assert_eq!(again.rank, 15);
}

#[test]
fn a_tilted_axis_point_moved_along_its_axis_is_found_as_a_combination() {
    // The UR5's wrist_2 axis is -z, wrist_1 is y: the along-axis components are zero columns; all
    // other axis points move the tool. The rank of its ME model: 6 joints x 4 + 6 offsets.
    let (chain, _) = ur5();
    let model = ErrorModel::new(&chain).unwrap();
    let idx = model.catalogue().model(ErrorType::Me);
    let n = idx.len();
    let set = ParameterSet::with_values(model.catalogue(), idx, vec![0.0; n]).unwrap();
    let id = identify(&model, &set, &random_configurations(&chain, 60, 2)).unwrap();
    assert_eq!(n, 42);
    assert!(id.rank <= 30, "rank {}", id.rank);
    let along = id
        .combinations
        .iter()
        .filter(|c| c.text.contains("along its own axis") || c.text.contains("along itself"))
        .count();
    assert_eq!(
        along,
        12,
        "{:#?}",
        id.combinations.iter().map(|c| &c.text).collect::<Vec<_>>()
    );
}

#[test]
fn two_parameters_that_move_the_tool_the_same_way_are_named_together() {
    let chain = rrr_tool();
    let model = ErrorModel::new(&chain).unwrap();
    let set = set_of(&model, &["joint1.q", "joint1.origin.rz", "joint2.origin.y"]);
    let id = identify(&model, &set, &random_configurations(&chain, 30, 4)).unwrap();
    assert_eq!(id.rank, 2);
    assert_eq!(id.combinations.len(), 1);
    assert_eq!(
        id.combinations[0].text,
        "joint1.q and joint1.origin.rz move the tool the same way: 1 mrad of joint1.q does what 1 mrad of joint1.origin.rz does"
    );
}

#[test]
fn minimum_norm_errors_explain_the_measured_pose_error() {
    let (chain, q) = ur5();
    let model = ErrorModel::new(&chain).unwrap();
    // Six independent parameters: E is square and invertible, the solution is the truth.
    let names = [
        "shoulder_pan_joint.q",
        "elbow_joint.origin.z",
        "wrist_1_joint.origin.x",
        "wrist_2_joint.q",
        "tool.rx",
        "tool.z",
    ];
    let set = set_of(&model, &names);
    let e = model.transfer(&set, &q);
    let truth = DVector::from_vec(vec![1e-4, -2e-4, 3e-4, 5e-5, -1e-4, 2e-4]);
    let y = nalgebra::Vector6::from_iterator((&e * &truth).iter().copied());
    let m = min_norm(&e, &y, None, 1.0).unwrap();
    assert_eq!(m.rank, 6);
    for (a, b) in m.errors.iter().zip(truth.iter()) {
        assert!((a - b).abs() < 1e-12, "{a} vs {b}");
    }
    assert!(m.residual.0.amax() < 1e-15);
    assert!(m.condition_number.unwrap() > 1.0);
    // Two parameters with the same effect share it equally (the smallest errors).
    let set = set_of(&model, &["wrist_3_joint.q", "tool.rz"]);
    let e = model.transfer(&set, &q);
    let y = e.column(0).into_owned() * 2e-3;
    let m = min_norm(&e, &y, None, 1.0).unwrap();
    assert_eq!(m.rank, 1);
    assert!(
        (m.errors[0] - 1e-3).abs() < 1e-12 && (m.errors[1] - 1e-3).abs() < 1e-12,
        "{:?}",
        m.errors
    );
}

#[test]
fn allowed_parameter_errors_hold_every_row_and_the_optimum_has_the_largest_box() {
    let chain = rrr_tool();
    let model = ErrorModel::new(&chain).unwrap();
    let names = [
        "joint1.origin.x",
        "joint2.origin.y",
        "joint2.origin.z",
        "joint3.origin.y",
        "tool.x",
        "tool.z",
    ];
    let set = set_of(&model, &names);
    let e = model.transfer(&set, &[0.26, 0.64, -1.37]);
    let allowed = Allowed::new(0.5e-3, 0.5e-3, 1e-3).unwrap();
    let units = set.units(model.catalogue());
    let mut volumes = Vec::new();
    for share in [Share::EQUAL_ERRORS, Share::EQUAL_EFFECTS, Share::Optimal] {
        let a = allowed_errors(&e, &units, &allowed, share, None).unwrap();
        assert!(
            a.slacks.iter().all(|s| *s >= -1e-15),
            "{share:?}: {:?}",
            a.slacks
        );
        volumes.push(a.log_volume);
    }
    assert!(
        volumes[2] >= volumes[0] && volumes[2] >= volumes[1] - 1e-9,
        "{volumes:?}"
    );
    // Equal errors over lengths and angles needs weights.
    let mixed = set_of(&model, &["joint1.q", "tool.x"]);
    let e = model.transfer(&mixed, &[0.26, 0.64, -1.37]);
    let err = allowed_errors(
        &e,
        &mixed.units(model.catalogue()),
        &allowed,
        Share::EQUAL_ERRORS,
        None,
    )
    .unwrap_err();
    assert!(err.to_string().contains("would add m and rad"));
    assert!(
        allowed_errors(
            &e,
            &mixed.units(model.catalogue()),
            &allowed,
            Share::EQUAL_ERRORS,
            Some(&[1.0, 0.5])
        )
        .is_ok()
    );
}

#[test]
fn statistical_joint_tolerances_are_checked_by_the_existing_monte_carlo_yield() {
    let chain = rrr_tool();
    let q = [0.26, 0.64, -1.37];
    let model = ErrorModel::new(&chain).unwrap();
    let set = set_of(&model, &["joint1.q", "joint2.q", "joint3.q"]);
    let e = model.transfer(&set, &q);
    let allowed = Allowed::new(0.0075, 0.0075, 0.0125).unwrap();
    let units = set.units(model.catalogue());
    let s = statistical(
        &e,
        &units,
        &allowed,
        0.9973,
        Method::EqualErrors,
        None,
        true,
    )
    .unwrap();
    assert!(s.joint_probability_bound >= 0.9973 - 1e-12);
    // With three joints and three rows at once, 3 sigma is about the worst-case tolerance here
    // (each row is held at 3.3 sigma for 99.73 % of all three at once).
    assert!(s.ratio > 0.9 && s.ratio < 1.8, "{}", s.ratio);
    let sigma: Vec<f64> = s.sigma.iter().map(|v| v.unwrap()).collect();
    let opts = YieldOptions {
        samples: 200_000,
        seed: 5,
        distribution: Distribution::Normal {
            sigma: sigma.clone(),
        },
    };
    let r = yield_estimate(&chain, &q, &[0.0; 3], &allowed, &opts);
    let se = r.standard_error(r.within_all);
    assert!(
        r.within_all >= 0.9973 - 4.0 * se,
        "yield {} (se {se})",
        r.within_all
    );
    // The exact-model Monte Carlo agrees with it.
    let mc = monte_carlo(&model, &set, &q, &sigma, &allowed, 200_000, 5).unwrap();
    assert!(
        (mc.within_all - r.within_all).abs() < 5.0 * se + 5.0 * mc.standard_error,
        "{} vs {}",
        mc.within_all,
        r.within_all
    );
}

#[test]
fn statistical_geometric_tolerances_per_row_hit_the_probability() {
    let (chain, q) = ur5();
    let model = ErrorModel::new(&chain).unwrap();
    let names = [
        "shoulder_lift_joint.origin.y",
        "elbow_joint.origin.z",
        "wrist_1_joint.origin.z",
        "wrist_2_joint.origin.y",
        "tool.ry",
        "elbow_joint.axis.ky",
    ];
    let set = set_of(&model, &names);
    let e = model.transfer(&set, &q);
    let units = set.units(model.catalogue());
    // One row: its probability is exactly the target to first order.
    let one = Allowed::from_rows([(Row::Z, 0.2e-3)]).unwrap();
    let s = statistical(&e, &units, &one, 0.9973, Method::EqualEffects, None, false).unwrap();
    approx::assert_relative_eq!(s.rows[0].probability, 0.9973, epsilon = 1e-9);
    approx::assert_relative_eq!(s.z, 3.0, epsilon = 1e-3);
    let sigma: Vec<f64> = s.sigma.iter().map(|v| v.unwrap_or(0.0)).collect();
    let mc = monte_carlo(&model, &set, &q, &sigma, &one, 100_000, 11).unwrap();
    assert!(
        (mc.within_all - 0.9973).abs() < 5.0 * mc.standard_error + 1e-4,
        "{}",
        mc.within_all
    );
    // Several rows jointly: at least the target (Sidak).
    let all = Allowed::new(0.2e-3, 0.2e-3, 0.2e-3).unwrap();
    let s = statistical(&e, &units, &all, 0.99, Method::EqualEffects, None, true).unwrap();
    let sigma: Vec<f64> = s.sigma.iter().map(|v| v.unwrap_or(0.0)).collect();
    let mc = monte_carlo(&model, &set, &q, &sigma, &all, 100_000, 12).unwrap();
    assert!(
        mc.within_all >= 0.99 - 4.0 * mc.standard_error,
        "{}",
        mc.within_all
    );
    assert!(s.joint_probability_bound >= 0.99 - 1e-12);
    // With six parameters statistical tolerances are clearly larger than worst-case ones.
    assert!(s.ratio > 1.3, "{}", s.ratio);
}
