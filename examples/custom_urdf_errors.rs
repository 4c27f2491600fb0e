//! Geometric errors of your own robot: a two-link planar arm written here as URDF text, errors of
//! its geometry (a joint origin, an axis direction) and of a joint value, and the tool point's pose
//! error they cause by the direct model of Negrean and Crisan (eq. 56-57): the first-order error
//! `E e`, the exact error of the actual chain, the worst case `sum_j |E_ij| |e_j|`, and each
//! error's share of the variance of the position error.
//!
//! Run from anywhere: `cargo run --release --example custom_urdf_errors`.

use chainacc::config;
use chainacc::errors::{self, ErrorModel};
use chainacc::urdf::{ChainSpec, chain_from_str};
use std::io::Write;

/// A planar R-R arm in the base's x-y plane: links of 0.4 m and 0.3 m, the tool point at the tip.
const ARM: &str = r#"<robot name="planar_rr">
  <link name="base"/>
  <link name="upper"/>
  <link name="fore"/>
  <link name="tip"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="upper"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="10" velocity="1"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="upper"/><child link="fore"/>
    <origin xyz="0.4 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="10" velocity="1"/>
  </joint>
  <joint name="flange" type="fixed">
    <parent link="fore"/><child link="tip"/>
    <origin xyz="0.3 0 0"/>
  </joint>
</robot>"#;

/// The errors, as in a parameter file of `chainacc errors --params` (a unit converts to SI).
const ERRORS: &str = "
elbow.origin.x: 0.2 mm        # the upper link is 0.2 mm too long
elbow.axis.kx: 1 mrad         # the elbow axis tilts by 1 mrad about y
shoulder.q: 0.01 deg          # the shoulder's zero is off by 0.01 deg
";

/// Writes the example's output to `out`.
pub fn run(out: &mut dyn Write) -> Result<(), Box<dyn std::error::Error>> {
    let chain = chain_from_str(ARM, "planar_rr.urdf", &ChainSpec::default())?;
    let model = ErrorModel::new(&chain)?;
    let set = config::params_file::parse(model.catalogue(), ERRORS, "errors.yaml")?;
    let q = [30f64.to_radians(), 60f64.to_radians()];
    let d = errors::direct(&model, &set, &q)?;

    writeln!(
        out,
        "{} at q = (30, 60) deg, {} error parameters",
        chain.type_string(),
        set.len()
    )?;
    let mm = |v: nalgebra::Vector3<f64>| {
        format!(
            "({:9.6}, {:9.6}, {:9.6}) mm",
            1e3 * v.x,
            1e3 * v.y,
            1e3 * v.z
        )
    };
    writeln!(out, "  first order E e: {}", mm(d.linear.position()))?;
    writeln!(out, "  exact:           {}", mm(d.exact.position()))?;
    writeln!(
        out,
        "  worst case:      {}",
        mm(d.worst_case.rows.position())
    )?;
    writeln!(out, "  |d| <= {:.6} mm", 1e3 * d.worst_case.position_norm)?;
    writeln!(out, "shares of the variance of |d|:")?;
    for s in &d.contributions.position {
        writeln!(out, "  {:<16} {:5.1} %", s.parameter, 100.0 * s.share)?;
    }
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    run(&mut std::io::stdout().lock())
}
