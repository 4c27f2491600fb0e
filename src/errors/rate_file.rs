//! The names of the joint-rate and joint-acceleration errors: `J.qd` (rad/s or m/s) and `J.qdd`
//! (rad/s^2 or m/s^2) for a joint `J` of the chain, beside the geometric ones. Parameter files
//! giving them are read at the entry, [`crate::config::params_file`].

use crate::error::{Error, Result};
use crate::model::Chain;

/// Which derivative a rate parameter names.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Order {
    /// `J.qd`.
    Rate,
    /// `J.qdd`.
    Acceleration,
}

/// The coordinate and order of a rate parameter name (`J.qd`, `J.qdd`), `None` for other names.
///
/// # Errors
/// [`Error::InvalidInput`] for a name ending in `.qd` or `.qdd` whose joint is not a joint of the
/// chain, with a "did you mean".
pub fn rate_parameter(chain: &Chain, name: &str) -> Result<Option<(usize, Order)>> {
    let (joint, order) = if let Some(j) = name.strip_suffix(".qdd") {
        (j, Order::Acceleration)
    } else if let Some(j) = name.strip_suffix(".qd") {
        (j, Order::Rate)
    } else {
        return Ok(None);
    };
    if let Some(c) = chain.joints().iter().position(|j| j.name == joint) {
        return Ok(Some((c, order)));
    }
    let hint = crate::suggest::closest(joint, chain.joints().iter().map(|j| j.name.as_str()))
        .map_or(String::new(), |s| format!("; did you mean '{s}'?"));
    Err(Error::InvalidInput(format!(
        "unknown error parameter '{name}': '{joint}' is not a joint of the chain{hint}"
    )))
}
