//! The constraints of an allocation problem: one [`Row`] `sum_j |A_aj| dq_j <= da_a` per limited
//! quantity, built from the tool-point or tool Jacobian or row by row, and which joints appear in
//! any row.

use crate::error::{Error, Result};
use crate::tolerance::share::{ZERO_SENSITIVITY, rounded_to_zero};
use crate::tolerance::spec::{Allowed, Row as Limit};
use nalgebra::{Matrix3xX, Matrix6xX};

/// One constraint row: `sum_j coeffs_j dq_j <= allowed`.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Row {
    /// A name for reports: `"x"`, `"y"`, `"z"` for the tool point, `"rx"`, `"ry"`, `"rz"` for
    /// orientation rows, or the caller's.
    pub name: String,
    /// `|d(row quantity) / d q_j|` per joint, non-negative (row unit per joint unit).
    pub coeffs: Vec<f64>,
    /// The allowed value of the row quantity (its unit: m for the tool point rows, rad for
    /// orientation rows), positive.
    pub allowed: f64,
}

impl Row {
    /// `sum_j coeffs_j dq_j` over the joints that have a value (unconstrained joints are skipped).
    pub fn effect(&self, dq: &[Option<f64>]) -> f64 {
        self.coeffs
            .iter()
            .zip(dq)
            .filter_map(|(c, d)| d.map(|d| c * d))
            .sum()
    }
}

/// The linear constraints `sum_j |A_aj| dq_j <= da_a` of an allocation problem, one [`Row`] each.
///
/// Built from the tool-point Jacobian with [`Constraints::from_point_jacobian`], extended with
/// [`Constraints::with_rows`] or [`Constraints::with_orientation`]. Coefficients are stored as
/// absolute values, so signed Jacobian rows may be passed.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Constraints {
    dof: usize,
    rows: Vec<Row>,
}

impl Constraints {
    /// Rows `x`, `y`, `z` from the 3 x n tool-point Jacobian `jp` (row `a` = `d a / d q_j`, base
    /// frame) and the allowed errors `da` of x, y, z (m).
    ///
    /// # Errors
    /// [`Error::InvalidInput`] for a Jacobian with no columns or non-finite entries, or an allowed
    /// error that is not positive and finite.
    ///
    /// # Example
    /// ```
    /// use chainacc::{tolerance::allocation, kinematics::jacobian, urdf};
    /// let chain = urdf::load_chain("robots/rrr.urdf", &Default::default()).unwrap();
    /// let jp = jacobian::point(&chain, &[0.26, 0.64, -1.37]);
    /// let c = allocation::Constraints::from_point_jacobian(&jp, [0.0075, 0.0075, 0.0125]).unwrap();
    /// let opt = allocation::optimal(&c).unwrap();
    /// let eq = allocation::equal_errors(&c).unwrap();
    /// assert!(opt.log_volume >= eq.log_volume);
    /// assert!(opt.slacks.iter().all(|s| *s >= 0.0));
    /// ```
    pub fn from_point_jacobian(jp: &Matrix3xX<f64>, da: [f64; 3]) -> Result<Self> {
        let n = jp.ncols();
        if n == 0 {
            return Err(Error::InvalidInput(
                "the Jacobian has no columns: a chain without joints has nothing to allocate"
                    .into(),
            ));
        }
        let mut c = Constraints {
            dof: n,
            rows: Vec::new(),
        };
        for (a, row) in Limit::POSITION.iter().enumerate() {
            let coeffs: Vec<f64> = (0..n).map(|j| rounded_to_zero(jp[(a, j)])).collect();
            c = c.with_row(row.name(), coeffs, da[a])?;
        }
        Ok(c)
    }

    /// One row per limited row of `allowed` (named `x` .. `rz`), from the 6 x n tool Jacobian `jt`
    /// ([`crate::kinematics::jacobian::tool`]).
    ///
    /// # Errors
    /// [`Error::InvalidInput`] for a Jacobian with no columns or non-finite entries.
    ///
    /// # Example
    /// ```
    /// use chainacc::{jacobian, tolerance::{allocation::Constraints, Allowed, Row}, urdf};
    /// let chain = urdf::load_chain("robots/rrr.urdf", &Default::default()).unwrap();
    /// let jt = jacobian::tool(&chain, &[0.26, 0.64, -1.37]);
    /// let allowed = Allowed::from_rows([(Row::X, 0.0075), (Row::Rz, 0.01)]).unwrap();
    /// let c = Constraints::from_tool_jacobian(&jt, &allowed).unwrap();
    /// assert_eq!(c.rows().iter().map(|r| r.name.as_str()).collect::<Vec<_>>(), ["x", "rz"]);
    /// ```
    pub fn from_tool_jacobian(jt: &Matrix6xX<f64>, allowed: &Allowed) -> Result<Self> {
        let mut c = Self::empty(jt.ncols())?;
        for (row, da) in allowed.iter() {
            let coeffs: Vec<f64> = (0..jt.ncols())
                .map(|j| rounded_to_zero(jt[(row.index(), j)]))
                .collect();
            c = c.with_row(row.name(), coeffs, da)?;
        }
        Ok(c)
    }

    /// Constraints on `dof` joints with no rows yet (add them with [`Constraints::with_row`]).
    ///
    /// # Errors
    /// [`Error::InvalidInput`] for `dof == 0`.
    pub fn empty(dof: usize) -> Result<Self> {
        if dof == 0 {
            return Err(Error::InvalidInput(
                "an allocation needs at least one joint".into(),
            ));
        }
        Ok(Constraints {
            dof,
            rows: Vec::new(),
        })
    }

    /// These constraints plus the row `sum_j |coeffs_j| dq_j <= allowed`.
    ///
    /// # Errors
    /// [`Error::InvalidInput`] for a length other than the number of joints, a non-finite
    /// coefficient, or an `allowed` that is not positive and finite.
    pub fn with_row(
        mut self,
        name: impl Into<String>,
        coeffs: Vec<f64>,
        allowed: f64,
    ) -> Result<Self> {
        let name = name.into();
        if coeffs.len() != self.dof {
            return Err(Error::InvalidInput(format!(
                "constraint row '{name}' has {} coefficients for {} joints",
                coeffs.len(),
                self.dof
            )));
        }
        if let Some((j, v)) = coeffs.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(Error::InvalidInput(format!(
                "constraint row '{name}': coefficient of joint {} is {v}, not a finite number",
                j + 1
            )));
        }
        if !(allowed.is_finite() && allowed > 0.0) {
            return Err(Error::InvalidInput(format!(
                "constraint row '{name}': the allowed value must be positive and finite, got {allowed}"
            )));
        }
        self.rows.push(Row {
            name,
            coeffs: coeffs.into_iter().map(f64::abs).collect(),
            allowed,
        });
        Ok(self)
    }

    /// These constraints plus several rows `(name, coefficients per joint, allowed)`.
    ///
    /// # Errors
    /// As [`Constraints::with_row`], for the first row at fault.
    pub fn with_rows<I, S>(self, rows: I) -> Result<Self>
    where
        I: IntoIterator<Item = (S, Vec<f64>, f64)>,
        S: Into<String>,
    {
        rows.into_iter()
            .try_fold(self, |c, (name, coeffs, allowed)| {
                c.with_row(name, coeffs, allowed)
            })
    }

    /// These constraints plus rows `rx`, `ry`, `rz` that bound the first-order orientation error of
    /// the tool about the base axes: `sum_j |w_aj| dq_j <= allowed_a` (rad).
    ///
    /// `jw` is the 3 x n angular part of the space Jacobian (rows 0-2 of
    /// [`crate::kinematics::jacobian::space`]); its column `j` is the base-frame rotation axis of a revolute
    /// joint (rad per rad) and zero for a prismatic one.
    ///
    /// # Errors
    /// As [`Constraints::with_row`].
    pub fn with_orientation(self, jw: &Matrix3xX<f64>, allowed: [f64; 3]) -> Result<Self> {
        if jw.ncols() != self.dof {
            return Err(Error::InvalidInput(format!(
                "orientation Jacobian has {} columns for {} joints",
                jw.ncols(),
                self.dof
            )));
        }
        let rows = Limit::ORIENTATION
            .iter()
            .enumerate()
            .map(|(a, row)| {
                (
                    row.name(),
                    (0..self.dof).map(|j| jw[(a, j)]).collect(),
                    allowed[a],
                )
            })
            .collect::<Vec<_>>();
        self.with_rows(rows)
    }

    /// The rows.
    pub fn rows(&self) -> &[Row] {
        &self.rows
    }

    /// The number of joints `n`.
    pub fn dof(&self) -> usize {
        self.dof
    }

    /// For each joint, whether it appears in some row (a coefficient above
    /// [`ZERO_SENSITIVITY`] times the largest, each coefficient divided by its row's allowed
    /// value). Joints that appear in no row are unconstrained. (Rows built from a Jacobian have
    /// their rounding-level coefficients, at most [`crate::tolerance::ZERO_SENSITIVITY_FLOOR`],
    /// set to zero by [`crate::tolerance::share::rounded_to_zero`].)
    pub fn constrained(&self) -> Vec<bool> {
        let norm = |r: &Row, j: usize| r.coeffs[j] / r.allowed;
        let largest = self
            .rows
            .iter()
            .flat_map(|r| (0..self.dof).map(move |j| norm(r, j)))
            .fold(0.0f64, f64::max);
        let zero = ZERO_SENSITIVITY * largest;
        (0..self.dof)
            .map(|j| largest > 0.0 && self.rows.iter().any(|r| norm(r, j) > zero))
            .collect()
    }

    /// `allowed_a - sum_j |A_aj| dq_j` for each row (the row's unit); negative when a row is
    /// violated. Unconstrained joints (`None`) are skipped.
    pub fn slacks(&self, dq: &[Option<f64>]) -> Vec<f64> {
        self.rows.iter().map(|r| r.allowed - r.effect(dq)).collect()
    }

    pub(super) fn check_weights(&self, weights: &[f64]) -> Result<()> {
        if weights.len() != self.dof {
            return Err(Error::InvalidInput(format!(
                "{} weights for {} joints",
                weights.len(),
                self.dof
            )));
        }
        if let Some((j, w)) = weights
            .iter()
            .enumerate()
            .find(|(_, w)| !(w.is_finite() && **w > 0.0))
        {
            return Err(Error::InvalidInput(format!(
                "the weight of joint {} must be positive and finite, got {w}",
                j + 1
            )));
        }
        Ok(())
    }
}
