//! JSON-lines records of the command-line tool (the contract outside tools
//! use): one problem a line in, one result or error record a line out.
//!
//! In: `{"w0":[..],"z0":[..],"rbar":r}` with n = 1..3 and an optional `"id"`
//! (any JSON value, echoed back as the very text it was given). Out:
//! `{"id":..,"line":N,"T":..,"r0":[..],"case":..,"c":[c1,c2,c3,c4],
//! "iterations":..}` or
//! `{"id":..,"line":N,"error":{"kind":..,"message":..}}`, where `line` is the
//! input line's number (1-based, blank lines counted).

pub mod plan;
pub mod ros;
pub mod scene;
pub mod servo;

use crate::dynamic::AnySolution;
use crate::solver::Case;
use serde::Serialize;
use serde_json::value::RawValue;
use serde_json::Value;
use std::borrow::Cow;

/// A caller's `"id"`: its JSON text exactly as given (any JSON type; big
/// integers and out-of-range numbers are not rounded).
pub type Id = Box<RawValue>;

/// One parsed problem line.
#[derive(Debug, Clone)]
pub struct ProblemRecord {
    /// The caller's identifier, echoed back.
    pub id: Option<Id>,
    /// Position relative to the goal.
    pub w0: Vec<f64>,
    /// Velocity.
    pub z0: Vec<f64>,
    /// Acceleration bound.
    pub rbar: f64,
}

/// Why a line could not be read as a record.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RecordError {
    /// Not valid JSON.
    #[error("invalid JSON: {0}")]
    InvalidJson(String),
    /// Valid JSON but not an object.
    #[error("expected a JSON object")]
    NotAnObject,
    /// A required field is absent.
    #[error("missing field \"{0}\"")]
    MissingField(&'static str),
    /// A field has the wrong type, or a number outside f64.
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

/// A line's top-level fields, each as its raw JSON text, in order (the last
/// one wins when a key repeats). Keys are borrowed from the line unless
/// they hold escapes; lookups are linear (records have a handful of keys).
struct Fields<'a> {
    pairs: Vec<(Cow<'a, str>, &'a RawValue)>,
}

impl<'a> Fields<'a> {
    fn get(&self, key: &str) -> Option<&&'a RawValue> {
        self.pairs
            .iter()
            .rev()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v)
    }

    fn contains_key(&self, key: &str) -> bool {
        self.get(key).is_some()
    }
}

/// A key borrowed from the input when it can be.
struct Key<'a>(Cow<'a, str>);

impl<'de> serde::Deserialize<'de> for Key<'de> {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> serde::de::Visitor<'de> for V {
            type Value = Key<'de>;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("a string key")
            }
            fn visit_borrowed_str<E>(self, v: &'de str) -> Result<Key<'de>, E> {
                Ok(Key(Cow::Borrowed(v)))
            }
            fn visit_str<E>(self, v: &str) -> Result<Key<'de>, E> {
                Ok(Key(Cow::Owned(v.to_string())))
            }
        }
        d.deserialize_str(V)
    }
}

impl<'de> serde::Deserialize<'de> for Fields<'de> {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> serde::de::Visitor<'de> for V {
            type Value = Fields<'de>;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("a JSON object")
            }
            fn visit_map<M: serde::de::MapAccess<'de>>(
                self,
                mut map: M,
            ) -> Result<Fields<'de>, M::Error> {
                let mut pairs = Vec::with_capacity(4);
                while let Some((Key(k), v)) = map.next_entry::<Key<'de>, &'de RawValue>()? {
                    pairs.push((k, v));
                }
                Ok(Fields { pairs })
            }
        }
        d.deserialize_map(V)
    }
}

/// Parses a line as a JSON object and returns its fields and its `id`.
fn object(line: &str) -> Result<(Fields<'_>, Option<Id>), RecordError> {
    match serde_json::from_str::<Fields<'_>>(line) {
        Ok(fields) => {
            let id = fields.get("id").map(|v| (*v).to_owned());
            Ok((fields, id))
        }
        Err(e) => match serde_json::from_str::<serde::de::IgnoredAny>(line) {
            // Valid JSON, just not an object.
            Ok(_) => Err(RecordError::NotAnObject),
            Err(_) => Err(RecordError::InvalidJson(e.to_string())),
        },
    }
}

/// The value of field `field`, parsed (numbers outside f64 are an error).
fn value(fields: &Fields<'_>, field: &'static str) -> Result<Option<Value>, RecordError> {
    match fields.get(field) {
        None => Ok(None),
        Some(raw) => {
            serde_json::from_str(raw.get())
                .map(Some)
                .map_err(|e| RecordError::InvalidField {
                    field,
                    message: e.to_string(),
                })
        }
    }
}

fn number_array(fields: &Fields<'_>, field: &'static str) -> Result<Vec<f64>, RecordError> {
    // The common case straight into numbers; the detailed path only to word
    // an error.
    if let Some(Ok(v)) = fields
        .get(field)
        .map(|raw| serde_json::from_str::<Vec<f64>>(raw.get()))
    {
        return Ok(v);
    }
    let v = value(fields, field)?.ok_or(RecordError::MissingField(field))?;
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

/// Reads an optional array of numbers; `Ok(None)` when the field is absent.
fn optional_array(
    fields: &Fields<'_>,
    field: &'static str,
) -> Result<Option<Vec<f64>>, RecordError> {
    if fields.contains_key(field) {
        number_array(fields, field).map(Some)
    } else {
        Ok(None)
    }
}

/// Parses one problem line; on failure also returns the `id` if one could be read.
pub fn parse_problem(line: &str) -> Result<ProblemRecord, (Option<Id>, RecordError)> {
    let (fields, id) = object(line).map_err(|e| (None, e))?;
    let fail = |e| (id.clone(), e);
    let w0 = number_array(&fields, "w0").map_err(fail)?;
    let z0 = number_array(&fields, "z0").map_err(fail)?;
    let rbar = value(&fields, "rbar")
        .and_then(|v| {
            let v = v.ok_or(RecordError::MissingField("rbar"))?;
            v.as_f64().ok_or_else(|| RecordError::InvalidField {
                field: "rbar",
                message: format!("not a number: {v}"),
            })
        })
        .map_err(fail)?;
    Ok(ProblemRecord { id, w0, z0, rbar })
}

/// The control law `r(t) = rbar (a + b t) / |a + b t|` in the input's
/// coordinates (what `tangent verify` checks).
#[derive(Debug, Clone, Serialize)]
pub struct LawRecord {
    /// Direction at t = 0 (any scale).
    pub a: Vec<f64>,
    /// Its rate.
    pub b: Vec<f64>,
}

/// A solved line.
#[derive(Debug, Clone, Serialize)]
pub struct SolutionRecord {
    /// The caller's identifier.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub id: Option<Id>,
    /// The input line's number.
    pub line: usize,
    /// Minimum time (s).
    #[serde(rename = "T")]
    pub t: f64,
    /// The law, in the input's coordinates.
    pub law: LawRecord,
    /// The data, echoed, so that the record can be piped into `tangent verify`.
    pub w0: Vec<f64>,
    /// Initial velocity, echoed.
    pub z0: Vec<f64>,
    /// Acceleration bound, echoed.
    pub rbar: f64,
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
    /// The record of a solution of `problem`.
    pub fn new(id: Option<Id>, line: usize, problem: &ProblemRecord, s: &AnySolution) -> Self {
        let (case, iterations) = match s.case() {
            Case::Rest => ("rest", None),
            Case::BangBang(_) => ("bang_bang", None),
            Case::Planar { iterations, .. } => ("planar", Some(iterations)),
        };
        let (a, b) = s.law_coefficients();
        SolutionRecord {
            id,
            line,
            t: s.t_final(),
            law: LawRecord { a, b },
            w0: problem.w0.clone(),
            z0: problem.z0.clone(),
            rbar: problem.rbar,
            r0: s.acceleration(0.0),
            case,
            c: s.paper_constants(),
            iterations,
        }
    }
}

/// A record whose numbers can be checked: a record with a non-finite number
/// is never written as a result.
pub trait Finite {
    /// The name of the first non-finite number, if any.
    fn non_finite(&self) -> Option<&'static str>;
}

fn first_bad(fields: &[(&'static str, &[f64])]) -> Option<&'static str> {
    fields
        .iter()
        .find(|(_, v)| v.iter().any(|x| !x.is_finite()))
        .map(|(name, _)| *name)
}

impl Finite for SolutionRecord {
    fn non_finite(&self) -> Option<&'static str> {
        first_bad(&[
            ("T", &[self.t]),
            ("r0", &self.r0),
            ("c", &self.c),
            ("law.a", &self.law.a),
            ("law.b", &self.law.b),
        ])
    }
}

/// One `tangent verify` input line: a problem, a claimed `T` and a law.
#[derive(Debug, Clone)]
pub struct ClaimRecord {
    /// The caller's identifier, echoed back.
    pub id: Option<Id>,
    /// Position relative to the goal.
    pub w0: Vec<f64>,
    /// Velocity.
    pub z0: Vec<f64>,
    /// Acceleration bound.
    pub rbar: f64,
    /// Claimed minimum time.
    pub t: f64,
    /// The law's `a`.
    pub a: Vec<f64>,
    /// The law's `b`.
    pub b: Vec<f64>,
}

/// Parses a `tangent verify` line:
/// `{"w0":[..],"z0":[..],"rbar":r,"T":t,"law":{"a":[..],"b":[..]}}`.
pub fn parse_claim(line: &str) -> Result<ClaimRecord, (Option<Id>, RecordError)> {
    let p = parse_problem(line)?;
    let (fields, _) = object(line).map_err(|e| (p.id.clone(), e))?;
    let fail = |e| (p.id.clone(), e);
    let number = |field: &'static str| -> Result<f64, RecordError> {
        let v = value(&fields, field)?.ok_or(RecordError::MissingField(field))?;
        v.as_f64().ok_or_else(|| RecordError::InvalidField {
            field,
            message: format!("not a number: {v}"),
        })
    };
    let t = number("T").map_err(fail)?;
    let law = value(&fields, "law")
        .map_err(fail)?
        .ok_or((p.id.clone(), RecordError::MissingField("law")))?;
    let part = |name: &'static str| -> Result<Vec<f64>, RecordError> {
        let arr =
            law.get(name)
                .and_then(Value::as_array)
                .ok_or_else(|| RecordError::InvalidField {
                    field: "law",
                    message: format!("expected {{\"a\": [..], \"b\": [..]}}, no array \"{name}\""),
                })?;
        arr.iter()
            .enumerate()
            .map(|(i, x)| {
                x.as_f64().ok_or_else(|| RecordError::InvalidField {
                    field: "law",
                    message: format!("{name}[{i}] is not a number: {x}"),
                })
            })
            .collect()
    };
    let a = part("a").map_err(fail)?;
    let b = part("b").map_err(fail)?;
    Ok(ClaimRecord {
        id: p.id,
        w0: p.w0,
        z0: p.z0,
        rbar: p.rbar,
        t,
        a,
        b,
    })
}

/// A `tangent verify` output line.
#[derive(Debug, Clone, Serialize)]
pub struct CertificateRecord {
    /// The caller's identifier.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub id: Option<Id>,
    /// The input line's number.
    pub line: usize,
    /// Every check holds.
    pub ok: bool,
    /// The checks by name: `{"value": .., "limit": .., "ok": ..}` (a value
    /// that could not be computed is `null`, and its check fails).
    pub checks: serde_json::Map<String, Value>,
}

/// The body of an error record.
#[derive(Debug, Clone, Serialize)]
pub struct ErrorBody {
    /// Machine-readable kind.
    pub kind: &'static str,
    /// One-line human-readable message.
    pub message: String,
}

/// A line that could not be answered.
#[derive(Debug, Clone, Serialize)]
pub struct ErrorRecord {
    /// The caller's identifier, if it could be read.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub id: Option<Id>,
    /// The input line's number.
    pub line: usize,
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

impl Finite for SampleRecord {
    fn non_finite(&self) -> Option<&'static str> {
        first_bad(&[
            ("t", &[self.t]),
            ("position", &self.position),
            ("velocity", &self.velocity),
            ("acceleration", &self.acceleration),
        ])
    }
}

/// A `tangent fk` input line: `{"q":[..]}` with an optional `"id"`.
#[derive(Debug, Clone)]
pub struct FkRecord {
    /// The caller's identifier, echoed back.
    pub id: Option<Id>,
    /// Joint positions.
    pub q: Vec<f64>,
}

/// Parses a `tangent fk` line.
pub fn parse_fk(line: &str) -> Result<FkRecord, (Option<Id>, RecordError)> {
    let (fields, id) = object(line).map_err(|e| (None, e))?;
    let q = number_array(&fields, "q").map_err(|e| (id.clone(), e))?;
    Ok(FkRecord { id, q })
}

/// A `tangent ik` input line: `{"position":[x,y,z]}` with optional
/// `"orientation":[qx,qy,qz,qw]` (held if given, free if not), `"seed":[..]`
/// and `"id"`.
#[derive(Debug, Clone)]
pub struct IkRecord {
    /// The caller's identifier, echoed back.
    pub id: Option<Id>,
    /// Target position.
    pub position: Vec<f64>,
    /// Target orientation as a quaternion (x, y, z, w), if any.
    pub orientation: Option<Vec<f64>>,
    /// Start configuration, if any.
    pub seed: Option<Vec<f64>>,
}

/// Parses a `tangent ik` line.
pub fn parse_ik(line: &str) -> Result<IkRecord, (Option<Id>, RecordError)> {
    let (fields, id) = object(line).map_err(|e| (None, e))?;
    let fail = |e| (id.clone(), e);
    let position = number_array(&fields, "position").map_err(fail)?;
    let orientation = optional_array(&fields, "orientation").map_err(fail)?;
    let seed = optional_array(&fields, "seed").map_err(fail)?;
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
    pub id: Option<Id>,
    /// The input line's number.
    pub line: usize,
    /// Tip position (m, base frame).
    pub position: [f64; 3],
    /// Tip orientation as a unit quaternion (x, y, z, w).
    pub orientation: [f64; 4],
}

impl Finite for PoseRecord {
    fn non_finite(&self) -> Option<&'static str> {
        first_bad(&[
            ("position", &self.position),
            ("orientation", &self.orientation),
        ])
    }
}

/// A joint-solution output line of `tangent ik`.
#[derive(Debug, Clone, Serialize)]
pub struct JointsRecord {
    /// The caller's identifier.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub id: Option<Id>,
    /// The input line's number.
    pub line: usize,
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

impl Finite for JointsRecord {
    fn non_finite(&self) -> Option<&'static str> {
        first_bad(&[
            ("q", &self.q),
            ("position_error", &[self.position_error]),
            ("orientation_error", &[self.orientation_error]),
        ])
    }
}

/// A result record as one JSON line, or a `non_finite_result` error record
/// when one of its numbers is NaN or infinite (JSON has no such numbers,
/// and a `null` in a result would be silent). `Err` carries the error line.
pub fn result_line<T: Serialize + Finite>(
    record: &T,
    id: Option<Id>,
    line: usize,
) -> Result<String, String> {
    if let Some(field) = record.non_finite() {
        return Err(error_line(
            id,
            line,
            "non_finite_result",
            format!("the result's \"{field}\" is not finite in f64 (the input is too large or too small to solve)"),
        ));
    }
    serde_json::to_string(record).map_err(|e| error_line(id, line, "internal", e.to_string()))
}

/// The one-line error record for any error with a kind.
pub fn error_line(id: Option<Id>, line: usize, kind: &'static str, message: String) -> String {
    serde_json::to_string(&ErrorRecord {
        id,
        line,
        error: ErrorBody { kind, message },
    })
    .unwrap_or_else(|e| {
        format!(
            "{{\"line\":{line},\"error\":{{\"kind\":\"internal\",\"message\":{:?}}}}}",
            e.to_string()
        )
    })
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
