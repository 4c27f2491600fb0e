//! `chainacc dynamics --allowed-torque T1,T2,..`: the allowed errors of the inertial (MD-type)
//! parameters for allowed torque errors per joint, by equal errors and by equal effects (the
//! seed's inverse model, [`chainacc::dynamics::inverse`]); the computation is the library's
//! [`chainacc::dynamics::allowed_inertial`], shared with analyze.

use anyhow::Result;
use chainacc::dynamics::allowed_inertial::{AllowedInertialReport, allowed_inertial_at};
use chainacc::dynamics::error_set::ErrorSet;
use chainacc::dynamics::{Model, Workspace};
use chainacc::model::Chain;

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

/// The allowed inertial-parameter errors at `state` for `allowed`, by both methods, over the
/// inertial parameters of `errors` (a `--params` file) when given, else over every nonzero
/// inertial parameter of the moving links ([`allowed_inertial_at`]).
pub(crate) fn allowed_inertial(
    chain: &Chain,
    model: &Model,
    ws: &mut Workspace,
    state: [&[f64]; 3],
    allowed: &[f64],
    errors: Option<&ErrorSet>,
) -> Result<AllowedInertialReport> {
    allowed_inertial_at(chain, model, ws, state, allowed, errors)
        .map_err(|e| anyhow::anyhow!("--allowed-torque: {e}"))
}
