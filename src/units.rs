//! Units at the edges: parsing quantities such as `"7.5 mm"`, `"15 deg"` or `"0.5 m/s^2"`, and
//! display units.
//!
//! Inside chainacc everything is in metres, radians and seconds (speeds in m/s and rad/s,
//! accelerations in m/s^2 and rad/s^2). A bare number given by a user is taken in those SI units;
//! a number followed by a unit is converted. Display units only change how results
//! are printed, and every printed column names its unit.

use crate::error::{Error, Result};
use crate::model::JointKind;

/// What a quantity measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dimension {
    /// A length (SI unit m).
    Length,
    /// An angle (SI unit rad).
    Angle,
    /// A time (SI unit s).
    Time,
    /// A linear speed (SI unit m/s).
    Speed,
    /// An angular speed (SI unit rad/s).
    AngularSpeed,
    /// A linear acceleration (SI unit m/s^2).
    Acceleration,
    /// An angular acceleration (SI unit rad/s^2).
    AngularAcceleration,
    /// A torque (SI unit N m).
    Torque,
    /// A force (SI unit N).
    Force,
}

impl Dimension {
    /// The dimension of a joint value of this kind.
    pub fn of_joint(kind: JointKind) -> Self {
        if kind.is_rotational() {
            Dimension::Angle
        } else {
            Dimension::Length
        }
    }

    /// The dimension of a joint rate of this kind (rad/s or m/s).
    pub fn of_joint_rate(kind: JointKind) -> Self {
        if kind.is_rotational() {
            Dimension::AngularSpeed
        } else {
            Dimension::Speed
        }
    }

    /// The dimension of a joint acceleration of this kind (rad/s^2 or m/s^2).
    pub fn of_joint_acceleration(kind: JointKind) -> Self {
        if kind.is_rotational() {
            Dimension::AngularAcceleration
        } else {
            Dimension::Acceleration
        }
    }

    /// The dimension of a joint's effort (torque or force) of this kind: N m for a rotational
    /// joint, N for a prismatic one.
    pub fn of_joint_effort(kind: JointKind) -> Self {
        if kind.is_rotational() {
            Dimension::Torque
        } else {
            Dimension::Force
        }
    }

    fn name(self) -> &'static str {
        match self {
            Dimension::Length => "a length",
            Dimension::Angle => "an angle",
            Dimension::Time => "a time",
            Dimension::Speed => "a speed (m/s)",
            Dimension::AngularSpeed => "an angular speed (rad/s)",
            Dimension::Acceleration => "an acceleration (m/s^2)",
            Dimension::AngularAcceleration => "an angular acceleration (rad/s^2)",
            Dimension::Torque => "a torque (N m)",
            Dimension::Force => "a force (N)",
        }
    }
}

const DEG: f64 = std::f64::consts::PI / 180.0;

/// The units a quantity may carry: name, dimension and factor to SI. A torque is written `N m`,
/// `N*m` or `Nm` (`mN m` for millinewton metres), a force `N` or `mN`.
const UNITS: [(&str, Dimension, f64); 23] = [
    ("m", Dimension::Length, 1.0),
    ("cm", Dimension::Length, 1e-2),
    ("mm", Dimension::Length, 1e-3),
    ("um", Dimension::Length, 1e-6),
    ("rad", Dimension::Angle, 1.0),
    ("mrad", Dimension::Angle, 1e-3),
    ("deg", Dimension::Angle, DEG),
    ("arcsec", Dimension::Angle, DEG / 3600.0),
    ("s", Dimension::Time, 1.0),
    ("m/s", Dimension::Speed, 1.0),
    ("mm/s", Dimension::Speed, 1e-3),
    ("m/s^2", Dimension::Acceleration, 1.0),
    ("mm/s^2", Dimension::Acceleration, 1e-3),
    ("rad/s", Dimension::AngularSpeed, 1.0),
    ("deg/s", Dimension::AngularSpeed, DEG),
    ("rad/s^2", Dimension::AngularAcceleration, 1.0),
    ("deg/s^2", Dimension::AngularAcceleration, DEG),
    ("N m", Dimension::Torque, 1.0),
    ("N*m", Dimension::Torque, 1.0),
    ("Nm", Dimension::Torque, 1.0),
    ("mN m", Dimension::Torque, 1e-3),
    ("N", Dimension::Force, 1.0),
    ("mN", Dimension::Force, 1e-3),
];

/// A number with an optional unit, as written by a user.
#[derive(Debug, Clone, PartialEq)]
pub struct Quantity {
    /// The number as written.
    pub value: f64,
    /// The unit as written (`None`: SI).
    pub unit: Option<&'static str>,
}

impl Quantity {
    /// Parses `"1.5"`, `"7.5 mm"`, `"7.5mm"`, `"-79 deg"`.
    ///
    /// # Example
    /// ```
    /// use chainacc::units::{Dimension, Quantity};
    /// let q = Quantity::parse("7.5 mm").unwrap();
    /// assert_eq!(q.to_si(Dimension::Length, "allowed.x").unwrap(), 0.0075);
    /// assert!(Quantity::parse("7.5 mm").unwrap().to_si(Dimension::Angle, "seed").is_err());
    /// // Torques and forces, for allowed joint efforts.
    /// for t in ["2.5 N m", "2.5N*m", "2.5 Nm", "2500 mN m", "2.5"] {
    ///     assert_eq!(Quantity::parse(t).unwrap().to_si(Dimension::Torque, "t").unwrap(), 2.5, "{t}");
    /// }
    /// let err = Quantity::parse("2.5 N").unwrap().to_si(Dimension::Torque, "t").unwrap_err();
    /// assert_eq!(err.to_string(), "t: '2.5 N' is not a torque (N m)");
    /// ```
    pub fn parse(text: &str) -> std::result::Result<Self, String> {
        let t = text.trim();
        let split = t
            .char_indices()
            .find(|(_, c)| c.is_alphabetic() && *c != 'e' && *c != 'E')
            .map(|(i, _)| i)
            .unwrap_or(t.len());
        // "1e-3m" keeps its exponent; a unit starts at the first letter that is not an exponent.
        let (num, unit) = t.split_at(split);
        let value: f64 = num.trim().parse().map_err(|_| {
            format!("'{text}' is not a number with an optional unit (like 7.5 mm or 15 deg)")
        })?;
        // `N  m` is `N m`: runs of spaces inside a unit count as one.
        let unit = unit.split_whitespace().collect::<Vec<_>>().join(" ");
        let unit = unit.as_str();
        if unit.is_empty() {
            return Ok(Self { value, unit: None });
        }
        let u = UNITS.iter().find(|(n, _, _)| *n == unit).ok_or_else(|| {
            let hint = match unit_suggestion(unit) {
                Some(s) => format!("did you mean '{s}'? "),
                None => String::new(),
            };
            format!(
                "unknown unit '{unit}' in '{text}'; {hint}known units: {}",
                UNITS.iter().map(|u| u.0).collect::<Vec<_>>().join(", ")
            )
        })?;
        Ok(Self {
            value,
            unit: Some(u.0),
        })
    }

    /// The value in SI units (m, rad, s, m/s, ...), checking that the unit has the expected
    /// dimension and that the value is finite. `what` names the quantity in the error message.
    pub fn to_si(&self, dim: Dimension, what: &str) -> Result<f64> {
        let factor = match self.unit {
            None => 1.0,
            Some(u) => {
                let (_, d, f) = UNITS
                    .iter()
                    .find(|(n, _, _)| *n == u)
                    .copied()
                    .unwrap_or(("", dim, 1.0));
                if d != dim {
                    return Err(Error::InvalidInput(format!(
                        "{what}: '{}' is not {}",
                        self,
                        dim.name()
                    )));
                }
                f
            }
        };
        let v = self.value * factor;
        if v.is_finite() {
            Ok(v)
        } else {
            Err(Error::InvalidInput(format!("{what}: {self} is not finite")))
        }
    }

    /// An angle in rad: a bare number in `bare` units (degrees on a command line with `--deg`), a
    /// number with a unit converted as [`Quantity::to_si`] does.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] starting with `what`, for a unit that is not an angle or a value
    /// that is not finite.
    ///
    /// # Example
    /// ```
    /// use chainacc::units::{AngleUnit, Quantity};
    /// let q = Quantity::parse("90").unwrap();
    /// approx::assert_relative_eq!(q.angle(AngleUnit::Deg, "x").unwrap(), std::f64::consts::FRAC_PI_2);
    /// assert_eq!(q.angle(AngleUnit::Rad, "x").unwrap(), 90.0);
    /// ```
    pub fn angle(&self, bare: AngleUnit, what: &str) -> Result<f64> {
        if self.unit.is_none() && bare == AngleUnit::Deg {
            let v = self.value.to_radians();
            if v.is_finite() {
                Ok(v)
            } else {
                Err(Error::InvalidInput(format!("{what}: {self} is not finite")))
            }
        } else {
            self.to_si(Dimension::Angle, what)
        }
    }
}

impl std::fmt::Display for Quantity {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.unit {
            Some(u) => write!(f, "{} {u}", self.value),
            None => write!(f, "{}", self.value),
        }
    }
}

impl<'de> serde::Deserialize<'de> for Quantity {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        d.deserialize_any(QuantityVisitor)
    }
}

/// Reads a [`Quantity`] from a number (SI) or a string with a unit; shared with values that may
/// also be lists ([`crate::config::schema::PerJoint`]).
pub(crate) struct QuantityVisitor;

impl serde::de::Visitor<'_> for QuantityVisitor {
    type Value = Quantity;
    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("a number (m or rad) or a string with a unit, like \"7.5 mm\" or \"15 deg\"")
    }
    fn visit_f64<E: serde::de::Error>(self, v: f64) -> std::result::Result<Quantity, E> {
        Ok(Quantity {
            value: v,
            unit: None,
        })
    }
    fn visit_i64<E: serde::de::Error>(self, v: i64) -> std::result::Result<Quantity, E> {
        Ok(Quantity {
            value: v as f64,
            unit: None,
        })
    }
    fn visit_u64<E: serde::de::Error>(self, v: u64) -> std::result::Result<Quantity, E> {
        Ok(Quantity {
            value: v as f64,
            unit: None,
        })
    }
    // YAML integers beyond 64 bits (`123456789012345678901234567890`) are numbers too.
    fn visit_i128<E: serde::de::Error>(self, v: i128) -> std::result::Result<Quantity, E> {
        Ok(Quantity {
            value: v as f64,
            unit: None,
        })
    }
    fn visit_u128<E: serde::de::Error>(self, v: u128) -> std::result::Result<Quantity, E> {
        Ok(Quantity {
            value: v as f64,
            unit: None,
        })
    }
    fn visit_str<E: serde::de::Error>(self, v: &str) -> std::result::Result<Quantity, E> {
        Quantity::parse(v).map_err(E::custom)
    }
}

/// The known unit an unknown one was probably meant to be: the closest by edit distance
/// ([`crate::suggest::closest`]), or a unit the word starts with (`degrees`, `radians`); `um` for
/// `µm` (micro sign or Greek mu).
fn unit_suggestion(unit: &str) -> Option<&'static str> {
    let ascii = unit.replace(['\u{b5}', '\u{3bc}'], "u");
    if let Some(u) = UNITS.iter().map(|u| u.0).find(|n| *n == ascii) {
        return Some(u);
    }
    crate::suggest::closest(unit, UNITS.iter().map(|u| u.0)).or_else(|| {
        let lower = unit.to_lowercase();
        UNITS
            .iter()
            .map(|u| u.0)
            .find(|n| n.len() >= 3 && lower.starts_with(n))
    })
}

/// Parses a comma-separated list of quantities, e.g. `"-0.25,1.5,1.5"` or `"15deg,37deg,-79deg"`.
pub fn parse_list(text: &str) -> std::result::Result<Vec<Quantity>, String> {
    text.split(',').map(Quantity::parse).collect()
}

/// How angles are displayed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum AngleUnit {
    /// Degrees.
    #[default]
    Deg,
    /// Radians.
    Rad,
}

/// How lengths are displayed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum LengthUnit {
    /// Metres.
    #[default]
    M,
    /// Millimetres.
    Mm,
}

/// Display units for a report.
///
/// # Example
/// ```
/// use chainacc::{JointKind, units::{AngleUnit, DisplayUnits, LengthUnit}};
/// let u = DisplayUnits { angle: AngleUnit::Deg, length: LengthUnit::Mm };
/// approx::assert_relative_eq!(u.length(0.0075), 7.5);
/// approx::assert_relative_eq!(u.angle(std::f64::consts::PI), 180.0);
/// assert_eq!(u.joint(JointKind::Prismatic, 0.25), 250.0);
/// assert_eq!((u.length_label(), u.joint_label(JointKind::Revolute)), ("mm", "deg"));
/// // The default is deg and m.
/// assert_eq!(DisplayUnits::default().length(0.0075), 0.0075);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields)]
pub struct DisplayUnits {
    /// Unit of angles and of rotational joint values (default deg).
    #[serde(default)]
    pub angle: AngleUnit,
    /// Unit of lengths and of prismatic joint values (default m).
    #[serde(default)]
    pub length: LengthUnit,
}

impl DisplayUnits {
    /// The label of a length.
    pub fn length_label(&self) -> &'static str {
        match self.length {
            LengthUnit::M => "m",
            LengthUnit::Mm => "mm",
        }
    }

    /// The label of an angle.
    pub fn angle_label(&self) -> &'static str {
        match self.angle {
            AngleUnit::Deg => "deg",
            AngleUnit::Rad => "rad",
        }
    }

    /// A length in m converted to the display unit.
    pub fn length(&self, m: f64) -> f64 {
        match self.length {
            LengthUnit::M => m,
            LengthUnit::Mm => m * 1e3,
        }
    }

    /// An angle in rad converted to the display unit.
    pub fn angle(&self, rad: f64) -> f64 {
        match self.angle {
            AngleUnit::Deg => rad.to_degrees(),
            AngleUnit::Rad => rad,
        }
    }

    /// A joint value (rad or m, by kind) converted to the display unit.
    pub fn joint(&self, kind: JointKind, v: f64) -> f64 {
        if kind.is_rotational() {
            self.angle(v)
        } else {
            self.length(v)
        }
    }

    /// The label of a joint value's display unit.
    pub fn joint_label(&self, kind: JointKind) -> &'static str {
        if kind.is_rotational() {
            self.angle_label()
        } else {
            self.length_label()
        }
    }

    /// The label of a linear speed: `m/s` or `mm/s` (values convert like lengths).
    pub fn speed_label(&self) -> &'static str {
        match self.length {
            LengthUnit::M => "m/s",
            LengthUnit::Mm => "mm/s",
        }
    }

    /// The label of a linear acceleration: `m/s^2` or `mm/s^2` (values convert like lengths).
    pub fn acceleration_label(&self) -> &'static str {
        match self.length {
            LengthUnit::M => "m/s^2",
            LengthUnit::Mm => "mm/s^2",
        }
    }

    /// The label of an angular speed: `deg/s` or `rad/s` (values convert like angles).
    pub fn angular_speed_label(&self) -> &'static str {
        match self.angle {
            AngleUnit::Deg => "deg/s",
            AngleUnit::Rad => "rad/s",
        }
    }

    /// The label of an angular acceleration: `deg/s^2` or `rad/s^2` (values convert like angles).
    pub fn angular_acceleration_label(&self) -> &'static str {
        match self.angle {
            AngleUnit::Deg => "deg/s^2",
            AngleUnit::Rad => "rad/s^2",
        }
    }

    /// The label of a rate (`order` 1) or an acceleration (`order` 2) of an angle (`angular`) or
    /// of a length: `deg/s`, `m/s^2`, ...
    pub fn rate_label(&self, angular: bool, order: u8) -> &'static str {
        match (angular, order) {
            (true, 1) => self.angular_speed_label(),
            (true, _) => self.angular_acceleration_label(),
            (false, 1) => self.speed_label(),
            (false, _) => self.acceleration_label(),
        }
    }

    /// The label of a joint rate's display unit (`deg/s`, `m/s`, ...); values convert like
    /// [`DisplayUnits::joint`].
    pub fn joint_rate_label(&self, kind: JointKind) -> &'static str {
        if kind.is_rotational() {
            self.angular_speed_label()
        } else {
            self.speed_label()
        }
    }

    /// The label of a joint acceleration's display unit (`deg/s^2`, `m/s^2`, ...); values
    /// convert like [`DisplayUnits::joint`].
    pub fn joint_acceleration_label(&self, kind: JointKind) -> &'static str {
        if kind.is_rotational() {
            self.angular_acceleration_label()
        } else {
            self.acceleration_label()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_units() {
        let q = Quantity::parse("7.5 mm").unwrap();
        assert!((q.to_si(Dimension::Length, "x").unwrap() - 0.0075).abs() < 1e-18);
        let q = Quantity::parse("-79deg").unwrap();
        assert!((q.to_si(Dimension::Angle, "x").unwrap() + 79f64.to_radians()).abs() < 1e-15);
        let q = Quantity::parse("1e-3").unwrap();
        assert_eq!(q.to_si(Dimension::Length, "x").unwrap(), 1e-3);
        let q = Quantity::parse("2.5e-1 m").unwrap();
        assert_eq!(q.to_si(Dimension::Length, "x").unwrap(), 0.25);
        assert!(Quantity::parse("7.5 furlong").is_err());
        let hint = |t: &str| Quantity::parse(t).unwrap_err();
        assert!(
            hint("7.5 mmm").contains("did you mean 'mm'?"),
            "{}",
            hint("7.5 mmm")
        );
        assert!(hint("15 degs").contains("did you mean 'deg'?"));
        assert!(hint("15 degrees").contains("did you mean 'deg'?"));
        assert!(hint("1 radians").contains("did you mean 'rad'?"));
        assert!(hint("3 µm").contains("did you mean 'um'?"));
        assert!(hint("3 \u{3bc}m").contains("did you mean 'um'?"));
        assert!(hint("3 MM").contains("did you mean 'mm'?"));
        assert!(!hint("7.5 furlong").contains("did you mean"));
        assert!(Quantity::parse("abc").is_err());
        assert!(
            Quantity::parse("15 deg")
                .unwrap()
                .to_si(Dimension::Length, "x")
                .is_err()
        );
    }

    #[test]
    fn parses_rates_and_times() {
        let si = |t: &str, d: Dimension| Quantity::parse(t).unwrap().to_si(d, "x").unwrap();
        assert_eq!(si("2 s", Dimension::Time), 2.0);
        assert_eq!(si("0.1 m/s", Dimension::Speed), 0.1);
        assert_eq!(si("250 mm/s", Dimension::Speed), 0.25);
        assert_eq!(si("0.5 m/s^2", Dimension::Acceleration), 0.5);
        assert_eq!(si("1.5 rad/s", Dimension::AngularSpeed), 1.5);
        assert!(
            (si("90 deg/s", Dimension::AngularSpeed) - std::f64::consts::FRAC_PI_2).abs() < 1e-15
        );
        assert!(
            (si("180deg/s^2", Dimension::AngularAcceleration) - std::f64::consts::PI).abs() < 1e-15
        );
        assert_eq!(si("1e-1 s", Dimension::Time), 0.1);
        // A speed is not an acceleration, nor a time.
        let e = Quantity::parse("0.1 m/s")
            .unwrap()
            .to_si(Dimension::Acceleration, "timing.acceleration");
        assert_eq!(
            e.unwrap_err().to_string(),
            "timing.acceleration: '0.1 m/s' is not an acceleration (m/s^2)"
        );
        assert!(
            Quantity::parse("2 m/s")
                .unwrap()
                .to_si(Dimension::Time, "x")
                .is_err()
        );
        let hint = Quantity::parse("0.5 m/s2").unwrap_err();
        assert!(hint.contains("did you mean 'm/s"), "{hint}");
    }

    #[test]
    fn reads_integers_of_any_size() {
        let v: Vec<Quantity> =
            serde_yaml::from_str("[1, -2, 123456789012345678901234567890, -123456789012345678901]")
                .unwrap();
        assert_eq!(v[2].value, 1.2345678901234568e29);
        assert_eq!(v[3].value, -1.2345678901234568e20);
    }
}
