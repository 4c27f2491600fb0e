//! The motion-error figure of a timed trajectory with geometric errors
//! ([`motion_error_figure`]): the first-order errors of the tool's velocity and acceleration (the
//! seed's eq. 57) against time, a 2 x 2 grid like the motion figure, each panel with the x, y and
//! z components of the error (solid) inside their worst-case bands `+-sum_j |E_ij| |e_j|`
//! (dotted, same colour) and their RSS bands `+-sqrt(sum_j (E_ij e_j)^2)` (dashed, same colour).
//! The turning values (eq. 58) of every component are marked on its curve (maximum: upward
//! triangle, minimum: downward), from the trajectory's turning values (the `_turning.csv` and the
//! JSON); the panel's note gives the maximum of the largest band and where it occurs.

use super::figure::WIDTH;
use super::figure::{Figure, Panel, Series, joint_color, turning_markers};
use super::motion::MOTION_HEIGHT;
use crate::analysis::motion_errors::Part;
use crate::analysis::trajectory_errors::SampleMotionErrors;
use crate::analysis::{Analysis, TrajectoryAnalysis};

/// One panel: title, angular or not, order, and the error and its band.
struct Quantity {
    title: &'static str,
    angular: bool,
    order: u8,
    /// The turning quantity of its band (a name of
    /// [`crate::analysis::trajectory_errors::QUANTITIES`]).
    band: &'static str,
    /// The prefix of its components' turning quantities (`dv` for `dvx .. dvz`).
    prefix: &'static str,
    /// The signed error, its worst case and its RSS.
    get: fn(&SampleMotionErrors) -> (Part, Part, Part),
    angular_part: bool,
}

const QUANTITIES: [Quantity; 4] = [
    Quantity {
        title: "velocity error of the tool point",
        angular: false,
        order: 1,
        band: "worst |dv|",
        prefix: "dv",
        get: |m| (m.velocity, m.velocity_worst_case, m.velocity_rss),
        angular_part: false,
    },
    Quantity {
        title: "angular velocity error",
        angular: true,
        order: 1,
        band: "worst |dw|",
        prefix: "dw",
        get: |m| (m.velocity, m.velocity_worst_case, m.velocity_rss),
        angular_part: true,
    },
    Quantity {
        title: "acceleration error of the tool point",
        angular: false,
        order: 2,
        band: "worst |da|",
        prefix: "da",
        get: |m| {
            (
                m.acceleration,
                m.acceleration_worst_case,
                m.acceleration_rss,
            )
        },
        angular_part: false,
    },
    Quantity {
        title: "angular acceleration error",
        angular: true,
        order: 2,
        band: "worst |dalpha|",
        prefix: "dalpha",
        get: |m| {
            (
                m.acceleration,
                m.acceleration_worst_case,
                m.acceleration_rss,
            )
        },
        angular_part: true,
    },
];

/// The figure; `None` for a trajectory without motion errors (untimed, or no
/// `geometric_errors:`).
pub fn motion_error_figure(a: &Analysis, t: &TrajectoryAnalysis) -> Option<Figure> {
    // The time of the sample of index `k` (a turning value's; kept, when streamed).
    let time = |k: usize| {
        t.sample(k)
            .and_then(|s| s.motion.as_ref())
            .map_or(f64::NAN, |m| m.t)
    };
    let points: Vec<(f64, &SampleMotionErrors)> = t
        .samples
        .iter()
        .filter_map(|s| Some((s.motion.as_ref()?.t, s.motion_errors.as_deref()?)))
        .collect();
    if points.is_empty() {
        return None;
    }
    let u = &a.display;
    let panels = QUANTITIES
        .iter()
        .map(|qty| {
            let unit = u.rate_label(qty.angular, qty.order);
            let show = |v: f64| if qty.angular { u.angle(v) } else { u.length(v) };
            let pick = |p: &Part| {
                if qty.angular_part {
                    p.angular
                } else {
                    p.linear
                }
            };
            let mut series = Vec::new();
            let mut markers = Vec::new();
            for i in 0..3 {
                let axis = ["x", "y", "z"][i];
                let curve = |f: &dyn Fn(&SampleMotionErrors) -> f64| -> Vec<(f64, Option<f64>)> {
                    points.iter().map(|(t, m)| (*t, Some(show(f(m))))).collect()
                };
                series.push(Series {
                    name: axis.to_string(),
                    color: joint_color(i),
                    dash: super::Dash::Solid,
                    right_axis: false,
                    points: curve(&|m| pick(&(qty.get)(m).0)[i]),
                });
                for sign in [1.0, -1.0] {
                    series.push(Series {
                        name: format!("{axis} worst-case band"),
                        color: joint_color(i),
                        dash: super::Dash::Dotted,
                        right_axis: false,
                        points: curve(&|m| sign * pick(&(qty.get)(m).1)[i]),
                    });
                }
                for sign in [1.0, -1.0] {
                    series.push(Series {
                        name: format!("{axis} RSS band"),
                        color: joint_color(i),
                        dash: super::Dash::Dashed,
                        right_axis: false,
                        points: curve(&|m| sign * pick(&(qty.get)(m).2)[i]),
                    });
                }
                let name = format!("{}{axis}", qty.prefix);
                if let Some(r) = t.turning.iter().find(|r| r.name == name) {
                    markers.extend(turning_markers(r, joint_color(i), time, show));
                }
            }
            let note = t.turning.iter().find(|r| r.name == qty.band).and_then(|r| {
                Some(format!(
                    "worst-case magnitude up to {} {unit} at t = {} s",
                    crate::report::number::sci(show(r.max.value), 2),
                    crate::report::number::fixed(r.max.t?, 2)
                ))
            });
            Panel {
                title: qty.title.to_string(),
                y_label: format!("[{unit}]"),
                y2_label: None,
                y_from_zero: false,
                note,
                series,
                markers,
                categories: Vec::new(),
            }
        })
        .collect();
    Some(Figure {
        title: format!(
            "{}: velocity and acceleration errors, worst-case and RSS bands",
            t.name
        ),
        x_label: "t [s]".into(),
        width: WIDTH,
        height: MOTION_HEIGHT,
        columns: 2,
        panels,
    })
}
