//! JSON-lines records of the command-line tool (the contract outside tools
//! use): one problem a line in, one result or error record a line out.
//!
//! In: `{"w0":[..],"z0":[..],"rbar":r}` with n = 1..3 and an optional `"id"`
//! (any JSON value, echoed back). Out: `{"id":..,"T":..,"r0":[..],"case":..,
//! "c":[c1,c2,c3,c4],"iterations":..}` or `{"id":..,"error":{"kind":..,"message":..}}`.

pub mod plan;
pub mod scene;

use crate::dynamic::AnySolution;
use crate::solver::Case;
use serde::Serialize;
use serde_json::Value;

/// One parsed problem line.
#[derive(Debug, Clone, PartialEq)]
pub struct ProblemRecord {
    /// The caller's identifier, echoed back.
    pub id: Option<Value>,
    /// Position relative to the goal.
    pub w0: Vec<f64>,
    /// Velocity.
    pub z0: Vec<f64>,
    /// Acceleration bound.
    pub rbar: f64,
}

/// Why a line could not be read as a problem.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RecordError {
    /// Not valid JSON (or a number outside f64).
    #[error("invalid JSON: {0}")]
    InvalidJson(String),
    /// Valid JSON but not an object.
    #[error("expected a JSON object")]
    NotAnObject,
    /// A required field is absent.
    #[error("missing field \"{0}\"")]
    MissingField(&'static str),
    /// A field has the wrong type.
    #[error("field \"{field}\": {message}")]
    InvalidField {
        /// The field's name.
        field: &'static str,
        /// What is wrong with it.
        message: String,
    },
}

impl RecordError {
    /// Machine-readable kind for the error record.
    pub fn kind(&self) -> &'static str {
        match self {
            RecordError::InvalidJson(_) => "invalid_json",
            RecordError::NotAnObject => "not_an_object",
            RecordError::MissingField(_) => "missing_field",
            RecordError::InvalidField { .. } => "invalid_field",
        }
    }
}

fn number_array(
    obj: &serde_json::Map<String, Value>,
    field: &'static str,
) -> Result<Vec<f64>, RecordError> {
    let v = obj.get(field).ok_or(RecordError::MissingField(field))?;
    let arr = v.as_array().ok_or_else(|| RecordError::InvalidField {
        field,
        message: "expected an array of numbers".into(),
    })?;
    arr.iter()
        .enumerate()
        .map(|(i, x)| {
            x.as_f64().ok_or_else(|| RecordError::InvalidField {
                field,
                message: format!("element {i} is not a number: {x}"),
            })
        })
        .collect()
}

/// Parses one problem line; on failure also returns the `id` if one could be read.
pub fn parse_problem(line: &str) -> Result<ProblemRecord, (Option<Value>, RecordError)> {
    let value: Value =
        serde_json::from_str(line).map_err(|e| (None, RecordError::InvalidJson(e.to_string())))?;
    let obj = value.as_object().ok_or((None, RecordError::NotAnObject))?;
    let id = obj.get("id").cloned();
    let fail = |e| (id.clone(), e);
    let w0 = number_array(obj, "w0").map_err(fail)?;
    let z0 = number_array(obj, "z0").map_err(fail)?;
    let rbar = obj
        .get("rbar")
        .ok_or(RecordError::MissingField("rbar"))
        .and_then(|v| {
            v.as_f64().ok_or_else(|| RecordError::InvalidField {
                field: "rbar",
                message: format!("not a number: {v}"),
            })
        })
        .map_err(fail)?;
    Ok(ProblemRecord { id, w0, z0, rbar })
}

/// A solved line.
#[derive(Debug, Clone, Serialize)]
pub struct SolutionRecord {
    /// The caller's identifier.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub id: Option<Value>,
    /// Minimum time (s).
    #[serde(rename = "T")]
    pub t: f64,
    /// Optimal acceleration at t = 0, in the input's coordinates (norm rbar).
    pub r0: Vec<f64>,
    /// `"rest"`, `"bang_bang"` or `"planar"`.
    pub case: &'static str,
    /// The paper's constants c1..c4 (plane coordinates).
    pub c: [f64; 4],
    /// Newton iterations (planar case only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub iterations: Option<usize>,
}

impl SolutionRecord {
    /// The record of a solution.
    pub fn new(id: Option<Value>, s: &AnySolution) -> Self {
        let (case, iterations) = match s.case() {
            Case::Rest => ("rest", None),
            Case::BangBang(_) => ("bang_bang", None),
            Case::Planar { iterations, .. } => ("planar", Some(iterations)),
        };
        SolutionRecord {
            id,
            t: s.t_final(),
            r0: s.acceleration(0.0),
            case,
            c: s.paper_constants(),
            iterations,
        }
    }
}

/// The body of an error record.
#[derive(Debug, Clone, Serialize)]
pub struct ErrorBody {
    /// Machine-readable kind.
    pub kind: &'static str,
    /// One-line human-readable message.
    pub message: String,
}

/// A line that could not be solved.
#[derive(Debug, Clone, Serialize)]
pub struct ErrorRecord {
    /// The caller's identifier, if it could be read.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub id: Option<Value>,
    /// What went wrong.
    pub error: ErrorBody,
}

/// A sampled state of a trajectory.
#[derive(Debug, Clone, Serialize)]
pub struct SampleRecord {
    /// Time (s).
    pub t: f64,
    /// Position relative to the goal.
    pub position: Vec<f64>,
    /// Velocity.
    pub velocity: Vec<f64>,
    /// Acceleration.
    pub acceleration: Vec<f64>,
}

/// Reads an optional array of numbers; `Ok(None)` when the field is absent.
fn optional_array(
    obj: &serde_json::Map<String, Value>,
    field: &'static str,
) -> Result<Option<Vec<f64>>, RecordError> {
    if obj.contains_key(field) {
        number_array(obj, field).map(Some)
    } else {
        Ok(None)
    }
}

/// Parses a line as a JSON object and returns it with its `id`.
fn object(line: &str) -> Result<(serde_json::Map<String, Value>, Option<Value>), RecordError> {
    let value: Value =
        serde_json::from_str(line).map_err(|e| RecordError::InvalidJson(e.to_string()))?;
    match value {
        Value::Object(obj) => {
            let id = obj.get("id").cloned();
            Ok((obj, id))
        }
        _ => Err(RecordError::NotAnObject),
    }
}

/// A `tangent fk` input line: `{"q":[..]}` with an optional `"id"`.
#[derive(Debug, Clone, PartialEq)]
pub struct FkRecord {
    /// The caller's identifier, echoed back.
    pub id: Option<Value>,
    /// Joint positions.
    pub q: Vec<f64>,
}

/// Parses a `tangent fk` line.
pub fn parse_fk(line: &str) -> Result<FkRecord, (Option<Value>, RecordError)> {
    let (obj, id) = object(line).map_err(|e| (None, e))?;
    let q = number_array(&obj, "q").map_err(|e| (id.clone(), e))?;
    Ok(FkRecord { id, q })
}

/// A `tangent ik` input line: `{"position":[x,y,z]}` with optional
/// `"orientation":[qx,qy,qz,qw]` (held if given, free if not), `"seed":[..]`
/// and `"id"`.
#[derive(Debug, Clone, PartialEq)]
pub struct IkRecord {
    /// The caller's identifier, echoed back.
    pub id: Option<Value>,
    /// Target position.
    pub position: Vec<f64>,
    /// Target orientation as a quaternion (x, y, z, w), if any.
    pub orientation: Option<Vec<f64>>,
    /// Start configuration, if any.
    pub seed: Option<Vec<f64>>,
}

/// Parses a `tangent ik` line.
pub fn parse_ik(line: &str) -> Result<IkRecord, (Option<Value>, RecordError)> {
    let (obj, id) = object(line).map_err(|e| (None, e))?;
    let fail = |e| (id.clone(), e);
    let position = number_array(&obj, "position").map_err(fail)?;
    let orientation = optional_array(&obj, "orientation").map_err(fail)?;
    let seed = optional_array(&obj, "seed").map_err(fail)?;
    Ok(IkRecord {
        id,
        position,
        orientation,
        seed,
    })
}

/// A pose output line of `tangent fk`.
#[derive(Debug, Clone, Serialize)]
pub struct PoseRecord {
    /// The caller's identifier.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub id: Option<Value>,
    /// Tip position (m, base frame).
    pub position: [f64; 3],
    /// Tip orientation as a unit quaternion (x, y, z, w).
    pub orientation: [f64; 4],
}

/// A joint-solution output line of `tangent ik`.
#[derive(Debug, Clone, Serialize)]
pub struct JointsRecord {
    /// The caller's identifier.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub id: Option<Value>,
    /// Joint positions.
    pub q: Vec<f64>,
    /// `"converged"` or `"not_converged"`.
    pub status: &'static str,
    /// Remaining position error (m).
    pub position_error: f64,
    /// Remaining orientation error (rad).
    pub orientation_error: f64,
    /// Iterations used.
    pub iterations: usize,
}

/// A record as one JSON line; if it cannot be serialized (it always can:
/// no record has maps with non-string keys), an `internal` error record.
pub fn record_line<T: Serialize>(record: &T) -> String {
    serde_json::to_string(record).unwrap_or_else(|e| error_line(None, "internal", e.to_string()))
}

/// The one-line error record for any error with a kind.
pub fn error_line(id: Option<Value>, kind: &'static str, message: String) -> String {
    serde_json::to_string(&ErrorRecord {
        id,
        error: ErrorBody { kind, message },
    })
    .unwrap_or_else(|e| format!("{{\"error\":{{\"kind\":\"internal\",\"message\":\"{e}\"}}}}"))
}

/// Why a JSON file (scene, plan) could not be used.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum FileError {
    /// The file could not be read.
    #[error("cannot read {path}: {source}")]
    Io {
        /// The file.
        path: std::path::PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The file is not valid JSON.
    #[error("{path}: invalid JSON at line {line}, column {column}: {message}")]
    Json {
        /// The file.
        path: std::path::PathBuf,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The parser's message.
        message: String,
    },
    /// A field is missing, of the wrong type or out of range.
    #[error("{path}: {field}: {message}")]
    Invalid {
        /// The file.
        path: std::path::PathBuf,
        /// Where in the file, e.g. `obstacles[2] (`post`).radius`.
        field: String,
        /// What is wrong.
        message: String,
    },
    /// The collision layer rejected what the file describes (a mesh that
    /// cannot be read, say).
    #[error("{path}: {source}")]
    Collision {
        /// The file.
        path: std::path::PathBuf,
        /// The collision error.
        source: crate::collision::CollisionError,
    },
    /// The robot, SRDF or chain the file names could not be loaded.
    #[error("{path}: {source}")]
    Planner {
        /// The file.
        path: std::path::PathBuf,
        /// The error.
        source: crate::planner::PlannerError,
    },
}

impl FileError {
    /// A short machine-readable name of the error kind.
    pub fn kind(&self) -> &'static str {
        match self {
            FileError::Io { .. } => "io",
            FileError::Json { .. } => "invalid_json",
            FileError::Invalid { .. } => "invalid_field",
            FileError::Collision { source, .. } => source.kind(),
            FileError::Planner { source, .. } => source.kind(),
        }
    }
}

/// Reads a whole JSON file.
pub(crate) fn read_json(path: &std::path::Path) -> Result<Value, FileError> {
    let text = std::fs::read(path).map_err(|source| FileError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    serde_json::from_slice(&text).map_err(|e| FileError::Json {
        path: path.to_path_buf(),
        line: e.line(),
        column: e.column(),
        message: e.to_string(),
    })
}
