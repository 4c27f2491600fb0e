//! Ursu-Fischer's R-R-R example (Acta Technica Napocensis 59(III), 2016) end to end: load the
//! robot, solve the inverse geometric problem at P0, share the allowed errors among the joints by
//! the paper's eq. 16 (equal errors), and check them at the corners of the joint-error box (the
//! paper's Tables 1-3).
//!
//! Run from the repository root: `cargo run --release --example paper_rrr`.

use chainacc::tolerance::{self, Allowed, Method, verify};
use chainacc::{ik, jacobian, load_chain};
use std::io::Write;

/// Writes the example's output to `out`.
pub fn run(out: &mut dyn Write) -> Result<(), Box<dyn std::error::Error>> {
    // The paper's robot: L1 = L2 = 1 m; the URDF's tip link is the point P, (0.15, 0.60, 0.40) m
    // in frame 3.
    let chain = load_chain("robots/rrr.urdf", &Default::default())?;

    // Inverse geometric problem at P0 (m, base frame): every branch.
    let target = ik::Target::Position(nalgebra::Vector3::new(-0.25, 1.50, 1.50));
    let branches = ik::solve_all(&chain, &target, &Default::default())?;
    writeln!(
        out,
        "IK at P0 = (-0.25, 1.50, 1.50) m: {} branches",
        branches.len()
    )?;
    for (k, b) in branches.iter().enumerate() {
        let deg: Vec<String> =
            b.q.iter()
                .map(|q| format!("{:12.6}", q.to_degrees()))
                .collect();
        writeln!(out, "  branch {k}:{} deg", deg.join(""))?;
    }
    // The paper's branch, (15.123, 36.940, -78.679) deg.
    let q = &branches[3].q;

    // Eq. 16: every joint gets |da| / sum_j |da/dq_j| (m over m/rad).
    let allowed = Allowed::new(0.0075, 0.0075, 0.0125)?;
    let jt = jacobian::tool(&chain, q);
    let t = tolerance::joint_tolerances(&chain, &jt, &allowed, Method::EqualErrors, None)?;
    writeln!(
        out,
        "allowed joint errors by equal errors (eq. 16), branch 3:"
    )?;
    for axis in &t.axes {
        let dq = axis.joints[0].value().ok_or("unconstrained")?;
        writeln!(
            out,
            "  {}: |da| = {:.4} m, sum |da/dq| = {:.7} m/rad, dq = {:.7} deg",
            axis.axis.name(),
            axis.allowed,
            axis.sum,
            dq.to_degrees()
        )?;
    }

    // Tables 1-3: each joint +/- the axis's allowed error, the eight corners by exact FK.
    for axis in &t.axes {
        let dq: Vec<f64> = axis
            .joints
            .iter()
            .map(|j| j.value().unwrap_or(0.0))
            .collect();
        let table = verify::corner_table(&chain, q, &dq, axis.axis, axis.allowed)?;
        writeln!(
            out,
            "corners of {} (limits {:.6} .. {:.6} m): {} outside",
            axis.axis.name(),
            table.lower,
            table.upper,
            table.outside
        )?;
        for c in &table.corners {
            let signs: Vec<&str> = c
                .signs
                .iter()
                .map(|&s| if s < 0 { "-" } else { "+" })
                .collect();
            let verdict = if c.inside {
                "inside".to_string()
            } else {
                format!("OUTSIDE by {:.1e} m", c.excess)
            };
            writeln!(out, "  {}  {:.6} m  {verdict}", signs.join(","), c.value)?;
        }
    }
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    run(&mut std::io::stdout().lock())
}
