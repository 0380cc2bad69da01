//! Files and records of the servo side ([`crate::servo`]):
//!
//! * the re-planning specification of `tangent replan` (one JSON file):
//!   `{"w0": [..], "z0": [..], "rbar": r, "rate_hz": 1000, "disturbance":
//!   null | {"kind": "pulse", "t": .., "duration": .., "acceleration": [..]}
//!   | {"kind": "noise", "sigma": .., "seed": ..}, "actuator_gain": 1.0,
//!   "tolerance": {"position": 1e-6, "velocity": 1e-6}, "max_time": ..}`
//!   (`disturbance`, `actuator_gain`, `tolerance` and `max_time` optional);
//! * `tangent lqr` lines: `{"A": [[..]], "B": [[..]], "Q": [[..]], "R":
//!   [[..]], "alpha": a, "beta": b}` (rows of numbers; `alpha` 1 and `beta`
//!   0 by default) and its results `{"K", "P", "eigenvalues", "riccati_residual"}`;
//! * `tangent fixed-modes` lines: `{"A": [[[coefficients, highest degree
//!   first], ..], ..], "B1": .., "B2": ..}`, each `B` a matrix of
//!   polynomials or, for one input, a column of them; results
//!   `{"fixed_modes", "conditions", "open_loop"}`.
//!
//! Every line may carry an `"id"`, echoed back; a bad line is an error
//! record and the others go on.

use super::{object, FileError, Finite, Id, RecordError};
use crate::servo::fixed_modes::{Conditions, FixedModeError, FixedModes, PolyMatrix};
use crate::servo::lqr::{Design, DiskLqr};
use crate::servo::replan::{Disturbance, ReplanSpec, Tolerance};
use nalgebra::{Complex, DMatrix};
use serde::{Deserialize, Serialize};
use std::path::Path;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SpecFile {
    w0: Vec<f64>,
    z0: Vec<f64>,
    rbar: f64,
    rate_hz: f64,
    #[serde(default)]
    disturbance: Option<Disturbance>,
    #[serde(default = "one")]
    actuator_gain: f64,
    #[serde(default)]
    tolerance: Option<Tolerance>,
    #[serde(default)]
    max_time: Option<f64>,
}

fn one() -> f64 {
    1.0
}

/// Reads a `tangent replan` specification (its ranges are checked by
/// [`ReplanSpec::validate`] when it runs).
pub fn read_replan(path: &Path) -> Result<ReplanSpec, FileError> {
    let text = std::fs::read(path).map_err(|source| FileError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let f: SpecFile = serde_json::from_slice(&text).map_err(|e| FileError::Json {
        path: path.to_path_buf(),
        line: e.line(),
        column: e.column(),
        message: e.to_string(),
    })?;
    Ok(ReplanSpec {
        w0: f.w0,
        z0: f.z0,
        rbar: f.rbar,
        rate_hz: f.rate_hz,
        disturbance: f.disturbance,
        actuator_gain: f.actuator_gain,
        tolerance: f.tolerance.unwrap_or_default(),
        max_time: f.max_time,
    })
}

/// A line's fields as a typed record (unknown fields refused), and its id.
fn typed<'a, T: Deserialize<'a>>(
    line: &'a str,
) -> Result<(T, Option<Id>), (Option<Id>, RecordError)> {
    let (_, id) = object(line).map_err(|e| (None, e))?;
    let record = serde_json::from_str::<T>(line).map_err(|e| {
        (
            id.clone(),
            RecordError::InvalidField {
                field: "record",
                message: e.to_string(),
            },
        )
    })?;
    Ok((record, id))
}

/// A matrix from rows of numbers.
fn matrix(field: &'static str, rows: &[Vec<f64>]) -> Result<DMatrix<f64>, RecordError> {
    let r = rows.len();
    let c = rows.first().map_or(0, Vec::len);
    if let Some((i, row)) = rows.iter().enumerate().find(|(_, row)| row.len() != c) {
        return Err(RecordError::InvalidField {
            field,
            message: format!("row {i} has {} numbers, row 0 has {c}", row.len()),
        });
    }
    Ok(DMatrix::from_fn(r, c, |i, j| rows[i][j]))
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LqrLine {
    #[serde(rename = "A")]
    a: Vec<Vec<f64>>,
    #[serde(rename = "B")]
    b: Vec<Vec<f64>>,
    #[serde(rename = "Q")]
    q: Vec<Vec<f64>>,
    #[serde(rename = "R")]
    r: Vec<Vec<f64>>,
    #[serde(default = "one")]
    alpha: f64,
    #[serde(default)]
    beta: f64,
    #[serde(default, rename = "id")]
    _id: Option<serde::de::IgnoredAny>,
}

/// Parses a `tangent lqr` line into a design problem.
pub fn parse_lqr(line: &str) -> Result<(DiskLqr, Option<Id>), (Option<Id>, RecordError)> {
    let (l, id) = typed::<LqrLine>(line)?;
    let m = |field, rows: &[Vec<f64>]| matrix(field, rows).map_err(|e| (id.clone(), e));
    Ok((
        DiskLqr {
            a: m("A", &l.a)?,
            b: m("B", &l.b)?,
            q: m("Q", &l.q)?,
            r: m("R", &l.r)?,
            alpha: l.alpha,
            beta: l.beta,
        },
        id,
    ))
}

fn rows(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
        .collect()
}

fn pairs(z: &[Complex<f64>]) -> Vec<[f64; 2]> {
    z.iter().map(|z| [z.re, z.im]).collect()
}

/// A `tangent lqr` result line.
#[derive(Debug, Clone, Serialize)]
pub struct LqrRecord {
    /// The caller's identifier.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub id: Option<Id>,
    /// The input line's number.
    pub line: usize,
    /// The gain (`u = -K x`).
    #[serde(rename = "K")]
    pub k: Vec<Vec<f64>>,
    /// The Riccati solution of the transformed system.
    #[serde(rename = "P")]
    pub p: Vec<Vec<f64>>,
    /// Closed-loop eigenvalues `[re, im]`.
    pub eigenvalues: Vec<[f64; 2]>,
    /// Relative Riccati residual.
    pub riccati_residual: f64,
    /// Doubling steps.
    pub iterations: usize,
}

impl LqrRecord {
    /// The record of a design.
    pub fn new(id: Option<Id>, line: usize, d: &Design) -> Self {
        LqrRecord {
            id,
            line,
            k: rows(&d.k),
            p: rows(&d.p),
            eigenvalues: pairs(&d.eigenvalues),
            riccati_residual: d.riccati_residual,
            iterations: d.iterations,
        }
    }
}

impl Finite for LqrRecord {
    fn non_finite(&self) -> Option<&'static str> {
        let bad = |v: &Vec<Vec<f64>>| v.iter().flatten().any(|x| !x.is_finite());
        if bad(&self.k) {
            Some("K")
        } else if bad(&self.p) {
            Some("P")
        } else if self.eigenvalues.iter().flatten().any(|x| !x.is_finite()) {
            Some("eigenvalues")
        } else if !self.riccati_residual.is_finite() {
            Some("riccati_residual")
        } else {
            None
        }
    }
}

/// A polynomial matrix as given: rows of entries, or one column of entries.
#[derive(Deserialize)]
#[serde(untagged)]
enum PolyRows {
    Matrix(Vec<Vec<Vec<f64>>>),
    Column(Vec<Vec<f64>>),
}

impl PolyRows {
    fn into_rows(self) -> Vec<Vec<Vec<f64>>> {
        match self {
            PolyRows::Matrix(m) => m,
            PolyRows::Column(c) => c.into_iter().map(|p| vec![p]).collect(),
        }
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FixedModesLine {
    #[serde(rename = "A")]
    a: Vec<Vec<Vec<f64>>>,
    #[serde(rename = "B1")]
    b1: PolyRows,
    #[serde(rename = "B2")]
    b2: PolyRows,
    #[serde(default, rename = "id")]
    _id: Option<serde::de::IgnoredAny>,
}

/// The matrices of a `tangent fixed-modes` line (shapes checked by
/// [`crate::servo::fixed_modes::TwoAgents::new`]).
pub type FixedModesInput = (PolyMatrix, PolyMatrix, PolyMatrix);

/// A parsed `tangent fixed-modes` line: its matrices (or why they are not
/// polynomial matrices the test takes), and its id.
pub type ParsedFixedModes = (Result<FixedModesInput, FixedModeError>, Option<Id>);

/// Parses a `tangent fixed-modes` line; a line that is not such a record is
/// a record error, a matrix the test refuses is the test's error.
pub fn parse_fixed_modes(line: &str) -> Result<ParsedFixedModes, (Option<Id>, RecordError)> {
    let (l, id) = typed::<FixedModesLine>(line)?;
    let built = (|| {
        Ok((
            PolyMatrix::from_rows("A", &l.a)?,
            PolyMatrix::from_rows("B1", &l.b1.into_rows())?,
            PolyMatrix::from_rows("B2", &l.b2.into_rows())?,
        ))
    })();
    Ok((built, id))
}

/// A `tangent fixed-modes` result line.
#[derive(Debug, Clone, Serialize)]
pub struct FixedModesRecord {
    /// The caller's identifier.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub id: Option<Id>,
    /// The input line's number.
    pub line: usize,
    /// The decentralized fixed modes `[re, im]`.
    pub fixed_modes: Vec<[f64; 2]>,
    /// Corollary 4.2's conditions.
    pub conditions: Conditions,
    /// The roots of `det A(s)` `[re, im]`.
    pub open_loop: Vec<[f64; 2]>,
}

impl FixedModesRecord {
    /// The record of a result.
    pub fn new(id: Option<Id>, line: usize, r: &FixedModes) -> Self {
        FixedModesRecord {
            id,
            line,
            fixed_modes: pairs(&r.modes),
            conditions: r.conditions,
            open_loop: pairs(&r.open_loop),
        }
    }
}

impl Finite for FixedModesRecord {
    fn non_finite(&self) -> Option<&'static str> {
        if self.fixed_modes.iter().flatten().any(|x| !x.is_finite()) {
            Some("fixed_modes")
        } else if self.open_loop.iter().flatten().any(|x| !x.is_finite()) {
            Some("open_loop")
        } else {
            None
        }
    }
}
