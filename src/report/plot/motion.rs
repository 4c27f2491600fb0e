//! The motion figure of a timed trajectory ([`motion_figure`]): the tool's velocity and
//! acceleration against time, a 2 x 2 grid of panels (the tool point's velocity and acceleration
//! on the left, the angular ones on the right), each with the x, y and z components (base axes)
//! and the magnitude.
//!
//! Error bands of the velocity and acceleration (the seed's eq. 57) belong in these panels, as
//! further series around the nominal ones; the turning values as marked points.

use super::figure::WIDTH;
use super::figure::{Figure, Panel, SHARED_COLOR, Series, joint_color};
use crate::analysis::{Analysis, SampleMotion, TrajectoryAnalysis};
use crate::kinematics::motion::ToolMotion;

/// Height of the motion figure (px).
pub const MOTION_HEIGHT: u32 = 800;

/// One quantity of [`ToolMotion`]: its panel title, whether it is angular, and how to read it.
struct Quantity {
    title: &'static str,
    angular: bool,
    /// 1: a velocity, 2: an acceleration.
    order: u8,
    get: fn(&ToolMotion) -> [f64; 3],
}

const QUANTITIES: [Quantity; 4] = [
    Quantity {
        title: "velocity of the tool point",
        angular: false,
        order: 1,
        get: |m| m.velocity,
    },
    Quantity {
        title: "angular velocity",
        angular: true,
        order: 1,
        get: |m| m.angular_velocity,
    },
    Quantity {
        title: "acceleration of the tool point (d2p/dt2)",
        angular: false,
        order: 2,
        get: |m| m.acceleration,
    },
    Quantity {
        title: "angular acceleration",
        angular: true,
        order: 2,
        get: |m| m.angular_acceleration,
    },
];

/// The tool's velocity and acceleration against time along a timed trajectory; `None` for an
/// untimed one.
pub fn motion_figure(a: &Analysis, t: &TrajectoryAnalysis) -> Option<Figure> {
    let timing = t.timing.as_ref()?;
    let motions: Vec<&SampleMotion> = t
        .samples
        .iter()
        .filter_map(|s| s.motion.as_deref())
        .collect();
    let u = &a.display;
    let panels = QUANTITIES
        .iter()
        .map(|qty| {
            let unit = u.rate_label(qty.angular, qty.order);
            let show = |v: f64| if qty.angular { u.angle(v) } else { u.length(v) };
            let curve = |f: &dyn Fn([f64; 3]) -> f64| -> Vec<(f64, Option<f64>)> {
                motions
                    .iter()
                    .map(|m| (m.t, Some(show(f((qty.get)(&m.tool))))))
                    .collect()
            };
            let mut series: Vec<Series> = (0..3)
                .map(|i| Series {
                    name: ["x", "y", "z"][i].to_string(),
                    color: joint_color(i),
                    dash: super::Dash::Solid,
                    right_axis: false,
                    points: curve(&|v| v[i]),
                })
                .collect();
            series.push(Series {
                name: "magnitude".into(),
                color: SHARED_COLOR,
                dash: super::Dash::Dashed,
                right_axis: false,
                points: curve(&|v| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()),
            });
            Panel {
                title: qty.title.to_string(),
                y_label: format!("[{unit}]"),
                y2_label: None,
                y_from_zero: false,
                note: None,
                series,
                markers: Vec::new(),
                categories: Vec::new(),
            }
        })
        .collect();
    Some(Figure {
        title: format!(
            "{}: tool velocity and acceleration, base axes ({} profile, {:.3} s)",
            t.name,
            timing.spec.profile.name(),
            timing.duration
        ),
        x_label: "t [s]".into(),
        width: WIDTH,
        height: MOTION_HEIGHT,
        columns: 2,
        panels,
    })
}
