//! Reading user quantities into SI values: joint vectors, positions, tool frames and allowed
//! errors. One parser for the config file and the command line, so that both accept the same
//! words and say the same things about them.
//!
//! A bare number is SI (m, rad) unless the caller says that bare angles are degrees (the command
//! line's `--deg`); a number with a unit is converted ([`crate::units::Quantity`]).

use crate::error::{Error, Result};
use crate::model::screw::pose_from_xyz_rpy;
use crate::model::{Chain, Pose};
use crate::tolerance::{Allowed, Row};
use crate::units::{AngleUnit, Dimension, Quantity, parse_list};
use nalgebra::Vector3;

/// A comma-separated list of quantities (`"-0.25,1.5,1.5"`, `"15deg,37deg,-79deg"`), with a
/// unit on every value or on none ([`same_units`]).
///
/// # Errors
/// [`Error::InvalidInput`] starting with `what`, for a word that is not a number with a unit, or
/// a unit on some values only.
///
/// # Example
/// ```
/// use chainacc::config::input;
/// assert_eq!(input::list("15deg,37deg,-79deg", "--joints").unwrap().len(), 3);
/// let err = input::list("10,20,30deg", "--joints").unwrap_err().to_string();
/// assert!(err.starts_with("--joints: a unit on some values only"), "{err}");
/// ```
pub fn list(text: &str, what: &str) -> Result<Vec<Quantity>> {
    let values = list_of_any_units(text, what)?;
    same_units(&values, text, what)?;
    Ok(values)
}

fn list_of_any_units(text: &str, what: &str) -> Result<Vec<Quantity>> {
    parse_list(text).map_err(|e| Error::InvalidInput(format!("{what}: {e}")))
}

/// Checks that every value of a list carries a unit, or none does: `10,20,30deg` would read 10 and
/// 20 in the bare unit (rad) and 30 in degrees. A bare 0 goes with any unit.
///
/// # Errors
/// [`Error::InvalidInput`] starting with `what` and quoting `text`.
pub fn same_units(values: &[Quantity], text: &str, what: &str) -> Result<()> {
    let with = values.iter().filter(|q| q.unit.is_some()).count();
    let bare = values
        .iter()
        .filter(|q| q.unit.is_none() && q.value != 0.0)
        .count();
    if with > 0 && bare > 0 {
        return Err(Error::InvalidInput(format!(
            "{what}: a unit on some values only ('{}'): the bare ones would be read in SI units (m, \
             rad; deg with --deg) and the others in theirs; give every value a unit, or none",
            text.trim()
        )));
    }
    Ok(())
}

/// An angle in rad: bare numbers in `bare` units ([`Quantity::angle`]).
pub fn angle(q: &Quantity, bare: AngleUnit, what: &str) -> Result<f64> {
    q.angle(bare, what)
}

/// A joint vector of `chain` (rad or m by each joint's kind): one value per joint.
///
/// # Errors
/// [`Error::InvalidInput`] starting with `what`: the wrong number of values (naming the joints), or
/// a value of the wrong dimension or not finite (naming the joint).
///
/// # Example
/// ```
/// use chainacc::{config::input, units::{AngleUnit, parse_list}, urdf};
/// let chain = urdf::load_chain("robots/rrr.urdf", &Default::default()).unwrap();
/// let q = input::joint_values(&chain, &parse_list("15,37,-79").unwrap(), AngleUnit::Deg, "--joints").unwrap();
/// approx::assert_relative_eq!(q[0], 15f64.to_radians());
/// let err = input::joint_values(&chain, &parse_list("1,2").unwrap(), AngleUnit::Rad, "--joints").unwrap_err();
/// assert!(err.to_string().starts_with("--joints: 2 values given for a chain of 3 joints"));
/// ```
pub fn joint_values(
    chain: &Chain,
    values: &[Quantity],
    bare: AngleUnit,
    what: &str,
) -> Result<Vec<f64>> {
    if values.len() != chain.dof() {
        return Err(Error::InvalidInput(format!(
            "{what}: {} values given for a chain of {} joints ({})",
            values.len(),
            chain.dof(),
            joint_names(chain)
        )));
    }
    chain
        .joints()
        .iter()
        .zip(values)
        .map(|(j, v)| {
            let what = format!("{what} (joint '{}')", j.name);
            if j.kind.is_rotational() {
                angle(v, bare, &what)
            } else {
                v.to_si(Dimension::Length, &what)
            }
        })
        .collect()
}

/// Allowed joint efforts from a comma-separated list, one per joint: a torque for a rotational
/// joint (N m; `N m`, `N*m`, `Nm`, `mN m`), a force for a prismatic one (N; `N`, `mN`); a bare
/// number is SI (N m or N), as for every other quantity. Units may differ between values (a chain
/// may mix both kinds) and a bare value is SI whatever the others carry.
///
/// # Errors
/// [`Error::InvalidInput`] starting with `what`: a word that is not a number with a unit, the
/// wrong number of values (naming the joints), or a value of the wrong dimension, not finite or
/// not positive (naming the joint).
///
/// # Example
/// ```
/// use chainacc::{config::input, urdf};
/// let chain = urdf::load_chain("robots/rrr.urdf", &Default::default()).unwrap();
/// let t = input::allowed_efforts(&chain, "2 N m, 1500 mN m, 0.5", "--allowed-torque").unwrap();
/// assert_eq!(t, [2.0, 1.5, 0.5]);
/// let err = input::allowed_efforts(&chain, "2 N, 1, 1", "--allowed-torque").unwrap_err();
/// assert_eq!(
///     err.to_string(),
///     "--allowed-torque (joint 'joint1'): '2 N' is not a torque (N m)"
/// );
/// ```
pub fn allowed_efforts(chain: &Chain, text: &str, what: &str) -> Result<Vec<f64>> {
    allowed_efforts_of(chain, &list_of_any_units(text, what)?, what)
}

/// [`allowed_efforts`] from values already read (a config's list).
///
/// # Errors
/// As [`allowed_efforts`].
pub fn allowed_efforts_of(chain: &Chain, values: &[Quantity], what: &str) -> Result<Vec<f64>> {
    if values.len() != chain.dof() {
        return Err(Error::InvalidInput(format!(
            "{what}: {} values given for a chain of {} joints ({}); one per joint, N m for a \
             rotational joint, N for a prismatic one",
            values.len(),
            chain.dof(),
            joint_names(chain)
        )));
    }
    chain
        .joints()
        .iter()
        .zip(values)
        .map(|(j, q)| {
            let what = format!("{what} (joint '{}')", j.name);
            let v = q.to_si(Dimension::of_joint_effort(j.kind), &what)?;
            if v > 0.0 {
                Ok(v)
            } else {
                Err(Error::InvalidInput(format!("{what}: {q} is not positive")))
            }
        })
        .collect()
}

fn joint_names(chain: &Chain) -> String {
    chain
        .joints()
        .iter()
        .map(|j| j.name.as_str())
        .collect::<Vec<_>>()
        .join(", ")
}

/// Three lengths (m).
///
/// # Errors
/// [`Error::InvalidInput`] starting with `what`.
pub fn lengths(values: &[Quantity; 3], what: &str) -> Result<[f64; 3]> {
    Ok([
        values[0].to_si(Dimension::Length, what)?,
        values[1].to_si(Dimension::Length, what)?,
        values[2].to_si(Dimension::Length, what)?,
    ])
}

/// Three angles (rad).
///
/// # Errors
/// [`Error::InvalidInput`] starting with `what`.
pub fn angles(values: &[Quantity; 3], bare: AngleUnit, what: &str) -> Result<[f64; 3]> {
    Ok([
        angle(&values[0], bare, what)?,
        angle(&values[1], bare, what)?,
        angle(&values[2], bare, what)?,
    ])
}

/// A point `x,y,z` (m) from exactly three values.
///
/// # Errors
/// [`Error::InvalidInput`] starting with `what` for another count or a value that is not a length.
pub fn point(values: &[Quantity], what: &str) -> Result<Vector3<f64>> {
    let v = three(values, what, "x,y,z")?;
    Ok(lengths(&v, what)?.into())
}

fn three(values: &[Quantity], what: &str, names: &str) -> Result<[Quantity; 3]> {
    match values {
        [a, b, c] => Ok([a.clone(), b.clone(), c.clone()]),
        _ => Err(Error::InvalidInput(format!(
            "{what} takes three comma-separated values {names}, got {}",
            values.len()
        ))),
    }
}

/// A tool frame in the tip frame: `xyz` (m) and `rpy` (URDF convention; bare angles in `bare`
/// units), or the identity rotation without `rpy`.
///
/// # Errors
/// [`Error::InvalidInput`] starting with `what`.
pub fn tool(
    xyz: &[Quantity; 3],
    rpy: Option<&[Quantity; 3]>,
    bare: AngleUnit,
    what: &str,
) -> Result<Pose> {
    let p = lengths(xyz, what)?;
    let r = match rpy {
        Some(a) => angles(a, bare, what)?,
        None => [0.0; 3],
    };
    Ok(pose_from_xyz_rpy(p, r))
}

/// A tool frame from a flat list: `x,y,z` or `x,y,z,roll,pitch,yaw` (the command line's `--tool`).
///
/// # Errors
/// [`Error::InvalidInput`] starting with `what` for another count or a bad value.
pub fn tool_list(values: &[Quantity], bare: AngleUnit, what: &str) -> Result<Pose> {
    match values.len() {
        3 | 6 => {
            let xyz = three(&values[..3], what, "x,y,z")?;
            let rpy = if values.len() == 6 {
                Some(three(&values[3..], what, "roll,pitch,yaw")?)
            } else {
                None
            };
            tool(&xyz, rpy.as_ref(), bare, what)
        }
        n => Err(Error::InvalidInput(format!(
            "{what} takes x,y,z or x,y,z,roll,pitch,yaw, got {n} values"
        ))),
    }
}

/// A tool frame from the text of `--tool`: `x,y,z` or `x,y,z,roll,pitch,yaw` ([`tool_list`]), with
/// a unit on every value of a part (position, angles) or on none.
///
/// # Errors
/// [`Error::InvalidInput`] starting with `what`.
pub fn tool_text(text: &str, bare: AngleUnit, what: &str) -> Result<Pose> {
    let values = list_of_any_units(text, what)?;
    let parts: Vec<String> = text.split(',').map(str::to_string).collect();
    for range in [0..values.len().min(3), values.len().min(3)..values.len()] {
        let part = parts[range.clone()].join(",");
        same_units(&values[range], &part, what)?;
    }
    tool_list(&values, bare, what)
}

/// Allowed errors from quantities per row: lengths for x, y, z, angles for rx, ry, rz.
///
/// # Errors
/// [`Error::InvalidInput`] starting with `what`: a value of the wrong dimension, or one that is
/// not positive and finite.
pub fn allowed(rows: &[(Row, &Quantity)], bare: AngleUnit, what: &str) -> Result<Allowed> {
    let values = rows
        .iter()
        .map(|&(r, q)| {
            let what = format!("{what}.{r}");
            let v = if r.is_angular() {
                angle(q, bare, &what)?
            } else {
                q.to_si(Dimension::Length, &what)?
            };
            Ok((r, v))
        })
        .collect::<Result<Vec<_>>>()?;
    Allowed::from_rows(values).map_err(|e| Error::InvalidInput(format!("{what}: {e}")))
}

/// Allowed errors from the command line: `--allowed dx,dy,dz` and `--allowed-rot drx,dry,drz`
/// (either or both).
///
/// # Errors
/// [`Error::InvalidInput`] naming the flag.
pub fn allowed_flags(
    position: Option<&[Quantity]>,
    rotation: Option<&[Quantity]>,
    bare: AngleUnit,
) -> Result<Allowed> {
    let mut rows: Vec<(Row, f64)> = Vec::new();
    if let Some(p) = position {
        let v = three(p, "--allowed", "x,y,z")?;
        for (r, q) in Row::POSITION.into_iter().zip(&v) {
            rows.push((r, q.to_si(Dimension::Length, "--allowed")?));
        }
    }
    if let Some(a) = rotation {
        let v = three(a, "--allowed-rot", "rx,ry,rz")?;
        for (r, q) in Row::ORIENTATION.into_iter().zip(&v) {
            rows.push((r, angle(q, bare, "--allowed-rot")?));
        }
    }
    Allowed::from_rows(rows)
}

/// A pose error `dx,dy,dz[,drx,dry,drz]`: three lengths (m) and optionally three angles (bare in
/// `bare` units), as `[d; delta]` (m, rad).
///
/// # Errors
/// [`Error::InvalidInput`] starting with `what`, for another count or a value of the wrong
/// dimension.
pub fn pose_error(
    values: &[Quantity],
    bare: AngleUnit,
    what: &str,
) -> Result<nalgebra::Vector6<f64>> {
    if values.len() != 3 && values.len() != 6 {
        return Err(Error::InvalidInput(format!(
            "{what}: give dx,dy,dz or dx,dy,dz,drx,dry,drz, got {} values",
            values.len()
        )));
    }
    let mut out = nalgebra::Vector6::zeros();
    for (i, q) in values.iter().enumerate() {
        out[i] = if i < 3 {
            q.to_si(Dimension::Length, what)?
        } else {
            angle(q, bare, what)?
        };
    }
    Ok(out)
}
