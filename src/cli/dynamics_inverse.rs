//! `chainacc dynamics --allowed-torque T1,T2,..`: the allowed errors of the inertial (MD-type)
//! parameters for allowed torque errors per joint, by equal errors and by equal effects (the
//! seed's inverse model, [`chainacc::dynamics::inverse`]).

use anyhow::{Result, bail};
use chainacc::dynamics::error_set::ErrorSet;
use chainacc::dynamics::inertial_errors::torque_sensitivity;
use chainacc::dynamics::inverse::{
    AllowedInertialErrors, allowed_inertial_errors, relative_scales,
};
use chainacc::dynamics::parameters::{InertiaEntry, InertialParameter, InertialQuantity};
use chainacc::dynamics::{Model, Workspace};
use chainacc::model::Chain;
use chainacc::report::dynamics::AllowedInertialReport;
use chainacc::tolerance::Method;

/// The allowed torque errors of `--allowed-torque`: one positive value per joint, N m for a
/// rotational joint and N for a prismatic one, bare numbers SI
/// ([`chainacc::config::input::allowed_efforts`]).
pub(crate) fn parse_allowed_torque(text: &str, chain: &Chain) -> Result<Vec<f64>> {
    Ok(chainacc::config::input::allowed_efforts(
        chain,
        text,
        "--allowed-torque",
    )?)
}

/// Whether the nominal value of `p` is 0 up to round-off (the products of inertia of a URDF
/// inertia rotated into the link frame): 1e-12 m for a centre of mass, 1e-12 times the link's
/// largest principal entry for an inertia entry.
fn negligible(chain: &Chain, p: &InertialParameter) -> bool {
    let v = p.nominal(chain).abs();
    match p.quantity {
        InertialQuantity::Mass => v == 0.0,
        InertialQuantity::Com(_) => v <= 1e-12,
        InertialQuantity::Inertia(_) => {
            let inertial = chain.links()[p.link].inertial.as_ref();
            let largest = [InertiaEntry::Ixx, InertiaEntry::Iyy, InertiaEntry::Izz]
                .map(|e| InertialQuantity::Inertia(e).of(inertial).abs())
                .into_iter()
                .fold(0.0, f64::max);
            v <= 1e-12 * largest
        }
    }
}

/// The allowed inertial-parameter errors at `state` for `allowed`, by both methods: over the
/// inertial parameters of `errors` (a `--params` file) when given, else over every inertial
/// parameter of the moving links; either way without those whose nominal value is 0
/// ([`negligible`]): equal errors are equal relative errors (scaled by the nominal values), and
/// a parameter of nominal value 0 has none.
pub(crate) fn allowed_inertial(
    chain: &Chain,
    model: &Model,
    ws: &mut Workspace,
    state: [&[f64]; 3],
    allowed: &[f64],
    errors: Option<&ErrorSet>,
) -> Result<AllowedInertialReport> {
    let candidates: Vec<InertialParameter> = match errors {
        Some(e) => {
            let mut ps: Vec<InertialParameter> = Vec::new();
            for p in e.inertial.iter().map(|e| &e.parameter) {
                if !ps.contains(p) {
                    ps.push(p.clone());
                }
            }
            ps
        }
        None => InertialParameter::all(chain),
    };
    let (parameters, zero): (Vec<_>, Vec<_>) =
        candidates.into_iter().partition(|p| !negligible(chain, p));
    let left_out: Vec<String> = zero.iter().map(InertialParameter::name).collect();
    if parameters.is_empty() {
        bail!(
            "--allowed-torque: no inertial parameter with a nonzero nominal value to allow errors \
             of{}",
            if errors.is_some() {
                " in the --params file (name some like `link3.mass: 1%`)"
            } else {
                ""
            }
        );
    }
    let scales = relative_scales(chain, &parameters)?;
    let s = torque_sensitivity(chain, model, ws, state, &parameters);
    let methods: Vec<AllowedInertialErrors> = [Method::EqualErrors, Method::EqualEffects]
        .into_iter()
        .map(|m| allowed_inertial_errors(&s, &parameters, allowed, m, Some(&scales)))
        .collect::<chainacc::error::Result<_>>()?;
    Ok(AllowedInertialReport {
        nominal: parameters.iter().map(|p| p.nominal(chain)).collect(),
        left_out,
        methods,
    })
}
