//! The names and values of the MD-type (mass distribution) error parameters: the mass, centre of
//! mass and inertia of each link that moves with the chain (the seed's `E_MDQ`, eq. 28).
//!
//! # Names
//! - `L.mass` (kg): the mass of link `L` alone changes; its centre of mass and its inertia about
//!   the centre of mass stay.
//! - `L.com.x`, `L.com.y`, `L.com.z` (m): the centre of mass moves along the link frame's axes;
//!   mass and inertia about the centre of mass stay.
//! - `L.inertia.ixx`, `iyy`, `izz`, `ixy`, `ixz`, `iyz` (kg m^2): the entries of the inertia
//!   tensor about the centre of mass, link-frame axes (URDF's `ixy` is the tensor entry, so an
//!   `ixy` error changes both symmetric entries).
//!
//! `L` is any link of [`crate::Chain::links`] (a link without `<inertial>` counts as mass 0 at
//! its origin: an absolute `L.mass` error adds a point mass there).
//!
//! # Values
//! A number in SI units, or with a unit (`0.2 kg`, `150 g`, `2 mm`, `0.001 kg m^2`), or relative
//! to the nominal value, `1%` (refused for a nominal value of 0, which would make it 0). Values are
//! signed: the linear and exact models use them as given, the worst case as bounds.

use crate::error::{Error, Result};
use crate::model::{Chain, Inertial};
use crate::units::{Dimension, Quantity};
use nalgebra::{Matrix3, Vector3};

/// One entry of an inertia tensor.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum InertiaEntry {
    /// `ixx`.
    Ixx,
    /// `iyy`.
    Iyy,
    /// `izz`.
    Izz,
    /// `ixy` (both symmetric entries).
    Ixy,
    /// `ixz` (both symmetric entries).
    Ixz,
    /// `iyz` (both symmetric entries).
    Iyz,
}

impl InertiaEntry {
    /// Every entry, in the order of their names.
    pub const ALL: [InertiaEntry; 6] = [
        InertiaEntry::Ixx,
        InertiaEntry::Iyy,
        InertiaEntry::Izz,
        InertiaEntry::Ixy,
        InertiaEntry::Ixz,
        InertiaEntry::Iyz,
    ];

    /// `ixx` .. `iyz`.
    pub fn name(self) -> &'static str {
        ["ixx", "iyy", "izz", "ixy", "ixz", "iyz"][self as usize]
    }

    /// The row and column of the entry (the upper one for a product of inertia).
    pub fn index(self) -> (usize, usize) {
        [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)][self as usize]
    }

    /// The tensor with 1 at this entry (and its symmetric one).
    pub fn unit(self) -> Matrix3<f64> {
        let (r, c) = self.index();
        let mut m = Matrix3::zeros();
        m[(r, c)] = 1.0;
        m[(c, r)] = 1.0;
        m
    }
}

/// What an MD-type parameter changes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum InertialQuantity {
    /// The mass (kg).
    Mass,
    /// One coordinate (0, 1, 2 for x, y, z) of the centre of mass, link frame (m).
    Com(usize),
    /// One entry of the inertia about the centre of mass, link axes (kg m^2).
    Inertia(InertiaEntry),
}

impl InertialQuantity {
    /// Every quantity, in the order of [`Self::suffix`]: mass, com x y z, inertia ixx .. iyz.
    pub fn all() -> impl Iterator<Item = InertialQuantity> {
        [Self::Mass, Self::Com(0), Self::Com(1), Self::Com(2)]
            .into_iter()
            .chain(InertiaEntry::ALL.map(Self::Inertia))
    }

    /// The name after the link's: `mass`, `com.x`, `inertia.ixx`, ...
    pub fn suffix(self) -> String {
        match self {
            Self::Mass => "mass".into(),
            Self::Com(k) => format!("com.{}", ["x", "y", "z"][k]),
            Self::Inertia(e) => format!("inertia.{}", e.name()),
        }
    }

    /// The SI unit: `kg`, `m` or `kg m^2`.
    pub fn unit(self) -> &'static str {
        match self {
            Self::Mass => "kg",
            Self::Com(_) => "m",
            Self::Inertia(_) => "kg m^2",
        }
    }

    /// This quantity of an inertial (`None`: all zero).
    pub fn of(self, i: Option<&Inertial>) -> f64 {
        let Some(i) = i else { return 0.0 };
        match self {
            Self::Mass => i.mass,
            Self::Com(k) => i.com[k],
            Self::Inertia(e) => i.inertia[e.index()],
        }
    }

    /// The inertial with this quantity changed by `d` (a link without inertial starts from zero).
    pub fn apply(self, i: Option<Inertial>, d: f64) -> Inertial {
        let mut i = i.unwrap_or(Inertial {
            mass: 0.0,
            com: Vector3::zeros(),
            inertia: Matrix3::zeros(),
        });
        match self {
            Self::Mass => i.mass += d,
            Self::Com(k) => i.com[k] += d,
            Self::Inertia(e) => i.inertia += e.unit() * d,
        }
        i
    }
}

/// An MD-type parameter: one quantity of one moving link.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct InertialParameter {
    /// The link's index in [`Chain::links`].
    pub link: usize,
    /// The link's name.
    pub link_name: String,
    /// What changes.
    pub quantity: InertialQuantity,
}

impl InertialParameter {
    /// `L.mass`, `L.com.x`, `L.inertia.ixx`, ...
    pub fn name(&self) -> String {
        format!("{}.{}", self.link_name, self.quantity.suffix())
    }

    /// The nominal value in `chain` (SI; 0 for a link without inertial).
    pub fn nominal(&self, chain: &Chain) -> f64 {
        self.quantity.of(chain.links()[self.link].inertial.as_ref())
    }

    /// Every parameter of every moving link that has an inertial, link by link.
    pub fn all(chain: &Chain) -> Vec<Self> {
        chain
            .links()
            .iter()
            .enumerate()
            .filter(|(_, l)| l.inertial.is_some())
            .flat_map(|(k, l)| {
                InertialQuantity::all().map(move |quantity| Self {
                    link: k,
                    link_name: l.name.clone(),
                    quantity,
                })
            })
            .collect()
    }

    /// The parameter named `name` on `chain`.
    ///
    /// # Errors
    /// [`Error::Dynamics`] naming the parameter, with a "did you mean" for a misspelt link or
    /// quantity, or saying that the link does not move with the chain.
    ///
    /// # Example
    /// ```
    /// use chainacc::{dynamics::parameters::InertialParameter, urdf};
    /// let chain = urdf::load_chain("robots/puma560.urdf", &Default::default()).unwrap();
    /// assert_eq!(InertialParameter::parse(&chain, "link3.com.z").unwrap().name(), "link3.com.z");
    /// let e = InertialParameter::parse(&chain, "link3.mas").unwrap_err().to_string();
    /// assert!(e.contains("did you mean 'link3.mass'?"), "{e}");
    /// ```
    pub fn parse(chain: &Chain, name: &str) -> Result<Self> {
        let links = chain.links();
        for quantity in InertialQuantity::all() {
            let Some(link_name) = name.strip_suffix(&format!(".{}", quantity.suffix())) else {
                continue;
            };
            if let Some(k) = links.iter().position(|l| l.name == link_name) {
                return Ok(Self {
                    link: k,
                    link_name: link_name.to_string(),
                    quantity,
                });
            }
            let hint = crate::suggest::closest(link_name, links.iter().map(|l| l.name.as_str()))
                .map(|s| format!("; did you mean '{s}.{}'?", quantity.suffix()))
                .unwrap_or_default();
            return Err(Error::Dynamics(format!(
                "parameter '{name}': no link '{link_name}' moves with the chain {} -> {} (links \
                 fixed to the base do not move){hint}",
                chain.base_link(),
                chain.tip_link()
            )));
        }
        let candidates: Vec<String> = links
            .iter()
            .flat_map(|l| {
                InertialQuantity::all().map(move |q| format!("{}.{}", l.name, q.suffix()))
            })
            .collect();
        let hint = crate::suggest::closest(name, candidates.iter().map(String::as_str))
            .map(|s| format!("; did you mean '{s}'?"))
            .unwrap_or_default();
        Err(Error::Dynamics(format!(
            "unknown inertial parameter '{name}': expected LINK.mass, LINK.com.x|y|z or \
             LINK.inertia.ixx|iyy|izz|ixy|ixz|iyz{hint}"
        )))
    }
}

/// An error value as written: absolute (SI) or relative to the nominal value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ErrorValue {
    /// An absolute error (kg, m or kg m^2).
    Absolute(f64),
    /// A fraction of the nominal value (`1%` is 0.01).
    Relative(f64),
}

impl ErrorValue {
    /// Parses `0.2`, `0.2 kg`, `150 g`, `2 mm`, `0.001 kg m^2` or `1%` for `quantity`; `what` names
    /// the value in messages.
    ///
    /// # Example
    /// ```
    /// use chainacc::dynamics::parameters::{ErrorValue, InertialQuantity};
    /// assert_eq!(ErrorValue::parse("1%", InertialQuantity::Mass, "x").unwrap(), ErrorValue::Relative(0.01));
    /// assert_eq!(ErrorValue::parse("150 g", InertialQuantity::Mass, "x").unwrap(), ErrorValue::Absolute(0.15));
    /// assert_eq!(ErrorValue::parse("2mm", InertialQuantity::Com(0), "x").unwrap(), ErrorValue::Absolute(0.002));
    /// assert!(ErrorValue::parse("2 mm", InertialQuantity::Mass, "link3.mass").is_err());
    /// ```
    pub fn parse(text: &str, quantity: InertialQuantity, what: &str) -> Result<Self> {
        let t = text.trim();
        let bad = |m: String| Error::Dynamics(format!("{what}: {m}"));
        let number = |s: &str| {
            s.trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| bad(format!("'{text}' is not a finite number")))
        };
        if let Some(p) = t.strip_suffix('%') {
            return Ok(Self::Relative(number(p)? / 100.0));
        }
        let split = t
            .char_indices()
            .find(|(_, c)| c.is_alphabetic() && *c != 'e' && *c != 'E')
            .map_or(t.len(), |(i, _)| i);
        let (num, unit) = t.split_at(split);
        let unit: String = unit.split_whitespace().collect::<Vec<_>>().join(" ");
        let factor = match (quantity, unit.as_str()) {
            (_, "") => 1.0,
            (InertialQuantity::Mass, "kg") => 1.0,
            (InertialQuantity::Mass, "g") => 1e-3,
            (InertialQuantity::Inertia(_), "kg m^2" | "kg*m^2" | "kg m2" | "kgm^2") => 1.0,
            (InertialQuantity::Inertia(_), "g cm^2" | "g*cm^2") => 1e-7,
            (InertialQuantity::Com(_), "m" | "cm" | "mm" | "um") => {
                let q = Quantity::parse(t).map_err(bad)?;
                return Ok(Self::Absolute(q.to_si(Dimension::Length, what)?));
            }
            (q, u) => {
                let known = match q {
                    InertialQuantity::Mass => "kg, g",
                    InertialQuantity::Com(_) => "m, cm, mm, um",
                    InertialQuantity::Inertia(_) => "kg m^2, g cm^2",
                };
                return Err(bad(format!(
                    "unit '{u}' in '{text}' is not one of {known} (or a relative error such as 1%)"
                )));
            }
        };
        Ok(Self::Absolute(number(num)? * factor))
    }

    /// The absolute error (SI) for the nominal value `nominal`.
    ///
    /// # Errors
    /// A relative error of a nominal value of zero (`what` names it).
    pub fn absolute(self, nominal: f64, unit: &str, what: &str) -> Result<f64> {
        match self {
            Self::Absolute(v) => Ok(v),
            Self::Relative(_) if nominal == 0.0 => Err(Error::Dynamics(format!(
                "{what}: a relative error of the nominal value 0 is 0; give it in {unit}"
            ))),
            Self::Relative(r) => Ok(r * nominal.abs()),
        }
    }
}

/// An MD-type error: a parameter and its signed error (SI).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct InertialError {
    /// The parameter.
    pub parameter: InertialParameter,
    /// The error (kg, m or kg m^2), signed.
    pub value: f64,
}
