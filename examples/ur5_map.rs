//! A workspace map of the UR5: the allowed joint errors (all three tool-point rows at once, equal
//! errors, eq. 16) for +/-0.5 mm along the base axes, over a grid of the shoulder-lift and elbow
//! joints, the other joints held at a working pose, with the statistics `chainacc map` prints.
//!
//! Run from the repository root: `cargo run --release --example ur5_map`.

use chainacc::batch::map::{self, Domain, GridAxis, MapSpec, SummaryBuilder};
use chainacc::tolerance::{Allowed, Method};
use chainacc::{Chain, ChainSpec, load_chain};
use std::f64::consts::PI;
use std::io::Write;

/// Writes the example's output to `out`.
pub fn run(out: &mut dyn Write) -> Result<(), Box<dyn std::error::Error>> {
    // The UR5 of robots/ (from example-robot-data), from base_link to the flange frame tool0.
    let spec = ChainSpec {
        base: Some("base_link".into()),
        tip: Some("tool0".into()),
        tool: None,
    };
    let chain = load_chain("robots/ur5.urdf", &spec)?;

    // Shoulder lift (coordinate 1) and elbow (coordinate 2) on a 61 x 61 grid over -pi .. 0 and
    // -pi .. pi rad; the base, the wrist 1, 2 and 3 joints held at (0, -pi/2, -pi/2, 0) rad.
    let grid = |lo: f64, hi: f64| GridAxis { lo, hi, count: 61 };
    let domain = Domain::Joints {
        base: vec![0.0, -PI / 2.0, PI / 2.0, -PI / 2.0, -PI / 2.0, 0.0],
        axes: vec![(1, grid(-PI, 0.0)), (2, grid(-PI, PI))],
    };
    let allowed = Allowed::new(0.5e-3, 0.5e-3, 0.5e-3)?; // m
    writeln!(
        out,
        "UR5 map, {} cells, +/-0.5 mm along x, y, z:",
        domain.cells()
    )?;
    for method in [Method::EqualErrors, Method::EqualEffects] {
        let spec = MapSpec {
            domain: domain.clone(),
            allowed: allowed.clone(),
            method,
            scales: None,
            ik: Default::default(),
        };
        summarise(&chain, &spec, out)?;
    }
    Ok(())
}

/// Maps `spec` and writes its statistics: per joint the smallest, median and largest allowed
/// error over the cells (deg), and the tightest cell.
fn summarise(
    chain: &Chain,
    spec: &MapSpec,
    out: &mut dyn Write,
) -> Result<(), Box<dyn std::error::Error>> {
    // The cells come in blocks, in cell order; keep the statistics and the tightest cell.
    let names = chain
        .joints()
        .iter()
        .map(|j| (j.name.clone(), "rad".to_string()))
        .collect();
    let mut stats = SummaryBuilder::new(names);
    let mut tightest: Option<(f64, [f64; 2])> = None;
    map::compute(chain, spec, 0..spec.domain.cells(), &mut |block| {
        for c in block {
            stats.add(c);
            if let Some(v) = c.smallest(chain.dof())
                && tightest.is_none_or(|(t, _)| v < t)
            {
                tightest = Some((v, [c.q[1], c.q[2]]));
            }
        }
        Ok(())
    })?;
    let s = stats.finish();
    writeln!(
        out,
        "{} ({} cells near singular):",
        spec.method.name(),
        s.singular
    )?;
    writeln!(
        out,
        "  joint                 min [deg]  median [deg]  max [deg]"
    )?;
    let deg = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{:.6}", v.to_degrees()));
    for j in &s.joints {
        writeln!(
            out,
            "  {:<20} {:>10} {:>13} {:>10}",
            j.joint,
            deg(j.min),
            deg(j.median),
            deg(j.max)
        )?;
    }
    if let Some((v, [q2, q3])) = tightest {
        writeln!(
            out,
            "  tightest cell: {:.6} deg at shoulder lift {:.1} deg, elbow {:.1} deg",
            v.to_degrees(),
            q2.to_degrees(),
            q3.to_degrees()
        )?;
    }
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    run(&mut std::io::stdout().lock())
}
