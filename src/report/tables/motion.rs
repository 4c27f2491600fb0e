//! The text about a timed trajectory, shared by the terminal summary and the HTML report: what
//! timing was asked for, how long it takes and the largest tool speed and acceleration.

use super::Ctx;
use crate::analysis::{Peak, TimingSummary, TrajectoryAnalysis};
use crate::kinematics::timing::TimingRule;

/// What was asked: `duration 2 s`, `tool limits 0.25 m/s, 0.5 m/s^2`, `joint limits 20 deg/s`.
fn rule_text(c: &Ctx, timing: &TimingSummary) -> String {
    let u = &c.u;
    let tool = |v: Option<f64>, label: &str| v.map(|v| format!("{} {label}", short(c.len(v))));
    let joint = |v: &Option<Vec<f64>>, order: u8| {
        v.as_ref().map(|v| {
            let text = |j: usize| {
                let label = u.rate_label(c.rot[j], order);
                format!("{} {label}", short(c.q(j, v[j])))
            };
            let all: Vec<String> = (0..v.len()).map(text).collect();
            if all.windows(2).all(|w| w[0] == w[1]) {
                all[0].clone()
            } else {
                format!("[{}]", all.join(", "))
            }
        })
    };
    let limits =
        |parts: [Option<String>; 2]| parts.into_iter().flatten().collect::<Vec<_>>().join(", ");
    match &timing.spec.rule {
        TimingRule::Duration(t) => {
            format!("duration {} s", short(crate::report::number::fixed(*t, 6)))
        }
        TimingRule::ToolLimits {
            speed,
            acceleration,
        } => format!(
            "tool limits {}",
            limits([
                tool(*speed, u.speed_label()),
                tool(*acceleration, u.acceleration_label())
            ])
        ),
        TimingRule::JointLimits {
            speed,
            acceleration,
        } => format!(
            "joint limits {}",
            limits([joint(speed, 1), joint(acceleration, 2)])
        ),
    }
}

/// A number without trailing zeros (`2`, `0.25`).
fn short(s: String) -> String {
    crate::report::number::trimmed(&s)
}

/// `AB: 2.000000 s, quintic profile (duration 2 s); speed up to 0.468750 m/s at t = 1.000000 s,
/// acceleration up to 0.721688 m/s^2 at t = 0.400000 s`: one line about a timed trajectory, or
/// `None` for an untimed one.
pub(crate) fn timing_line(c: &Ctx, t: &TrajectoryAnalysis) -> Option<String> {
    let timing = t.timing.as_ref()?;
    let legs = match timing.legs.len() {
        1 => String::new(),
        n => format!(", {n} legs each rest to rest"),
    };
    let peak = |p: &Peak, label: &str| format!("{} {label} at t = {:.6} s", c.len(p.value), p.t);
    Some(format!(
        "{}: {:.6} s, {} profile ({}{legs}); speed up to {}, acceleration up to {}",
        t.name,
        timing.duration,
        timing.spec.profile.name(),
        rule_text(c, timing),
        peak(&timing.peaks.speed, c.u.speed_label()),
        peak(&timing.peaks.acceleration, c.u.acceleration_label()),
    ))
}
