//! The plan file: one JSON object naming the robot, the scene and the move.
//!
//! ```json
//! {"robot": "robots/ur5e/ur5e.urdf", "base": "base_link", "tip": "tool0",
//!  "srdf": "robots/ur5e/ur5e.srdf", "scene": "scene.json",
//!  "start": {"q": [0.3, -1.6, 1.8, -1.8, -1.57, 0]},
//!  "goal": {"position": [0.3, 0.4, 0.4], "orientation": [0, 0, 0, 1]},
//!  "rbar": "auto", "rate_hz": 1000, "padding": 0.0,
//!  "search": {"enabled": true, "budget_ms": 1000, "seed": 1}}
//! ```
//!
//! Paths are relative to the plan file's folder unless absolute. Optional:
//! `base` (the model's root), `tip` (its deepest leaf), `srdf` (absent: the
//! URDF's name with `.srdf` beside it, when that file exists; `null`: none),
//! `scene` (a file name or an inline scene object; absent: no obstacles),
//! `start.velocity` (tip velocity, m/s; default rest), `goal.orientation`
//! (absent: held; `"free"`: not constrained), `rbar` (default `"auto"`),
//! `rate_hz` (default 1000), `padding` (default 0), `search` and each of its
//! fields (`max_candidates` too), `packages` (`{"NAME": "DIR"}` for
//! `package://` mesh paths), `missing_meshes` (`"error"`, the default, or
//! `"skip"`: drop a collision element whose mesh is not found, with a
//! warning), `mesh_mode` (`"convex_hull"` or `"trimesh"`), `joint_accel`
//! (rad/s^2: one number for every joint or one per joint, replacing the
//! URDF's acceleration limits), `rbar_max` (with `"rbar": "auto"`: the
//! largest bound chosen, m/s^2, and the tip's bound when re-timing) and
//! `timing` (`"optimal"`, the default: each leg re-timed along its path
//! within the joint limits; `"law"`: the bilinear tangent law's own).
//! Unknown fields are errors.

use super::scene::{finite_numbers, obstacles_from_value, unit_quaternion};
use super::FileError;
use crate::collision::{MeshMode, ModelOptions, Scene, Srdf};
use crate::planner::{MoveRequest, Planner, Rbar, SearchOptions};
use crate::robot::motion::Orientation;
use crate::robot::{LoadOptions, MissingMeshes, Robot};
use crate::timing::TimingMode;
use nalgebra::Vector3;
use serde_json::{Map, Value};
use std::path::{Path, PathBuf};

/// A plan file, read and checked.
#[derive(Debug, Clone)]
pub struct PlanFile {
    /// The file itself.
    pub path: PathBuf,
    /// The URDF (resolved).
    pub robot: PathBuf,
    /// Base link, if given.
    pub base: Option<String>,
    /// Tip link, if given.
    pub tip: Option<String>,
    /// The SRDF to load (resolved), if any.
    pub srdf: Option<PathBuf>,
    /// The scene's obstacles (mesh paths resolved).
    pub scene: Scene,
    /// Package directories for `package://` paths.
    pub packages: Vec<(String, PathBuf)>,
    /// What a collision mesh that is not found does.
    pub missing_meshes: MissingMeshes,
    /// How meshes become shapes.
    pub mesh_mode: MeshMode,
    /// Joint acceleration limits replacing the URDF's (one, or one per
    /// joint), if given.
    pub joint_accel: Option<Vec<f64>>,
    /// The move.
    pub request: MoveRequest,
}

const FIELDS: &[&str] = &[
    "robot",
    "base",
    "tip",
    "srdf",
    "scene",
    "start",
    "goal",
    "rbar",
    "rate_hz",
    "padding",
    "search",
    "packages",
    "missing_meshes",
    "mesh_mode",
    "joint_accel",
    "rbar_max",
    "timing",
];

/// The fields of a plan file that describe the move (the rest describe
/// the planner: robot, chain, SRDF, scene, loading, joint limits).
pub const MOVE_FIELDS: [&str; 8] = [
    "start", "goal", "rbar", "rbar_max", "timing", "rate_hz", "padding", "search",
];

/// The plan file `plan` with its move fields replaced by those of `m` (a
/// JSON object of move fields only; a fixed `rbar` drops the file's
/// `rbar_max`). `Err` names a field of `m` that is not a move field.
pub fn with_move(plan: &Value, m: &Value) -> Result<Value, String> {
    let obj = m
        .as_object()
        .ok_or_else(|| "the move must be a JSON object".to_string())?;
    let mut out = plan.clone();
    let target = out
        .as_object_mut()
        .ok_or_else(|| "the plan must be a JSON object".to_string())?;
    for (k, v) in obj {
        if !MOVE_FIELDS.contains(&k.as_str()) {
            return Err(format!(
                "`{k}` is not a move field (one of {})",
                MOVE_FIELDS.join(", ")
            ));
        }
        target.insert(k.clone(), v.clone());
    }
    if obj.contains_key("rbar") && !obj.contains_key("rbar_max") {
        target.remove("rbar_max");
    }
    Ok(out)
}

impl PlanFile {
    /// Reads and checks a plan file (the robot is not loaded yet).
    pub fn read(path: &Path) -> Result<PlanFile, FileError> {
        let value = super::read_json(path)?;
        PlanFile::from_value(&value, path)
    }

    /// A plan from its JSON value; `path` is the file (its folder is where
    /// relative paths start).
    pub fn from_value(value: &Value, path: &Path) -> Result<PlanFile, FileError> {
        let dir = path.parent().unwrap_or_else(|| Path::new("."));
        let p = Fields {
            path,
            obj: value.as_object().ok_or_else(|| FileError::Invalid {
                path: path.to_path_buf(),
                field: "plan".into(),
                message: "expected a JSON object".into(),
            })?,
            prefix: "",
        };
        p.only(FIELDS)?;
        let resolve = |s: String| {
            let p = PathBuf::from(s);
            if p.is_absolute() {
                p
            } else {
                dir.join(p)
            }
        };
        let robot = resolve(p.string("robot")?);
        let base = p.opt_string("base")?;
        let tip = p.opt_string("tip")?;
        let srdf = match p.obj.get("srdf") {
            None => Some(robot.with_extension("srdf")).filter(|s| s.is_file()),
            Some(Value::Null) => None,
            Some(Value::String(s)) => Some(resolve(s.clone())),
            Some(_) => return Err(p.bad("srdf", "expected a file name or null".into())),
        };
        let mesh_mode = match p.opt_string("mesh_mode")?.as_deref() {
            None | Some("convex_hull") => MeshMode::ConvexHull,
            Some("trimesh") => MeshMode::TriMesh,
            Some(other) => {
                return Err(p.bad(
                    "mesh_mode",
                    format!("`{other}` is neither \"convex_hull\" nor \"trimesh\""),
                ))
            }
        };
        let scene = match p.obj.get("scene") {
            None | Some(Value::Null) => Scene::empty(),
            Some(Value::String(s)) => super::scene::read_scene(&resolve(s.clone()), mesh_mode)?,
            Some(v @ Value::Object(_)) => {
                let obstacles = obstacles_from_value(v, dir, path)?;
                Scene::new(obstacles, mesh_mode).map_err(|e| FileError::Collision {
                    path: path.to_path_buf(),
                    source: e,
                })?
            }
            Some(_) => return Err(p.bad("scene", "expected a file name or a scene object".into())),
        };
        let packages = match p.obj.get("packages") {
            None => Vec::new(),
            Some(Value::Object(m)) => m
                .iter()
                .map(|(k, v)| match v.as_str() {
                    Some(d) => Ok((k.clone(), resolve(d.to_string()))),
                    None => Err(p.bad(
                        "packages",
                        format!("package `{k}`: expected a directory name"),
                    )),
                })
                .collect::<Result<_, _>>()?,
            Some(_) => {
                return Err(p.bad("packages", "expected an object {\"NAME\": \"DIR\"}".into()))
            }
        };
        let missing_meshes = match p.opt_string("missing_meshes")?.as_deref() {
            None | Some("error") => MissingMeshes::Error,
            Some("skip") => MissingMeshes::Skip,
            Some(other) => {
                return Err(p.bad(
                    "missing_meshes",
                    format!("`{other}` is neither \"error\" nor \"skip\""),
                ))
            }
        };
        let start = p.object("start")?;
        start.only(&["q", "velocity"])?;
        let q0 = start.numbers("q", None)?;
        let v0 = if start.obj.contains_key("velocity") {
            start.vec3("velocity")?
        } else {
            Vector3::zeros()
        };
        let goal = p.object("goal")?;
        goal.only(&["position", "orientation"])?;
        let position = goal.vec3("position")?;
        let orientation = match goal.obj.get("orientation") {
            None => Orientation::Hold,
            Some(Value::String(s)) if s == "free" => Orientation::Free,
            Some(_) => Orientation::Slerp(
                unit_quaternion(&goal.numbers("orientation", Some(4))?)
                    .map_err(|m| goal.bad("orientation", m))?,
            ),
        };
        let rbar = match (p.obj.get("rbar"), p.obj.contains_key("rbar_max")) {
            (None, false) => Rbar::Auto,
            (Some(Value::String(s)), false) if s == "auto" => Rbar::Auto,
            (None, true) => Rbar::AtMost(p.positive("rbar_max")?),
            (Some(Value::String(s)), true) if s == "auto" => Rbar::AtMost(p.positive("rbar_max")?),
            (Some(_), true) => {
                return Err(p.bad(
                    "rbar_max",
                    "caps \"rbar\": \"auto\"; it cannot go with a fixed rbar".into(),
                ))
            }
            (Some(_), false) => Rbar::Fixed(p.positive("rbar")?),
        };
        let joint_accel = match p.obj.get("joint_accel") {
            None => None,
            Some(Value::Number(_)) => Some(vec![p.positive("joint_accel")?]),
            Some(_) => Some(p.numbers("joint_accel", None)?),
        };
        let timing = if p.obj.contains_key("timing") {
            let t = p.string("timing")?;
            TimingMode::parse(&t).ok_or_else(|| {
                p.bad(
                    "timing",
                    format!("expected \"law\" or \"optimal\", got {t:?}"),
                )
            })?
        } else {
            TimingMode::Optimal
        };
        let rate_hz = if p.obj.contains_key("rate_hz") {
            p.positive("rate_hz")?
        } else {
            1000.0
        };
        let padding = if p.obj.contains_key("padding") {
            let v = p.number("padding")?;
            if v < 0.0 {
                return Err(p.bad("padding", format!("must be non-negative, got {v}")));
            }
            v
        } else {
            0.0
        };
        let mut search = SearchOptions::default();
        if p.obj.contains_key("search") {
            let s = p.object("search")?;
            s.only(&["enabled", "budget_ms", "seed", "max_candidates"])?;
            if let Some(v) = s.obj.get("enabled") {
                search.enabled = v
                    .as_bool()
                    .ok_or_else(|| s.bad("enabled", "expected true or false".into()))?;
            }
            if s.obj.contains_key("budget_ms") {
                search.budget_ms = s.positive("budget_ms")?;
            }
            if s.obj.contains_key("seed") {
                search.seed = s.count("seed")?;
            }
            if s.obj.contains_key("max_candidates") {
                search.max_candidates = s.count("max_candidates")? as usize;
            }
        }
        Ok(PlanFile {
            path: path.to_path_buf(),
            robot,
            base,
            tip,
            srdf,
            scene,
            packages,
            missing_meshes,
            mesh_mode,
            joint_accel,
            request: MoveRequest {
                q0,
                v0,
                goal: position,
                orientation,
                rbar,
                timing,
                rate_hz,
                padding,
                search,
            },
        })
    }

    /// Loads the robot and the SRDF and builds the planner.
    pub fn planner(&self) -> Result<Planner, FileError> {
        let load = LoadOptions {
            packages: self.packages.clone(),
            missing_meshes: self.missing_meshes,
            ..LoadOptions::default()
        };
        let at = |e: crate::planner::PlannerError| FileError::Planner {
            path: self.path.clone(),
            source: e,
        };
        let robot = Robot::from_file_with(&self.robot, &load)
            .map_err(|e| at(crate::RobotError::from(e).into()))?;
        let base = self
            .base
            .clone()
            .unwrap_or_else(|| robot.root_name().to_string());
        let tip = match &self.tip {
            Some(t) => t.clone(),
            None => robot.default_tip().map_err(|e| at(e.into()))?.to_string(),
        };
        let mut chain = robot.chain(&base, &tip).map_err(|e| at(e.into()))?;
        if let Some(limits) = &self.joint_accel {
            chain
                .set_acceleration_limits(limits)
                .map_err(|e| FileError::Invalid {
                    path: self.path.clone(),
                    field: "joint_accel".into(),
                    message: e.to_string(),
                })?;
        }
        let srdf = match &self.srdf {
            Some(p) => Some(Srdf::from_file(p).map_err(|e| at(e.into()))?),
            None => None,
        };
        let options = ModelOptions {
            mesh_mode: self.mesh_mode,
        };
        Planner::new(robot, chain, srdf.as_ref(), self.scene.clone(), &options).map_err(at)
    }
}

/// An object of the plan file, for field errors that name their place.
struct Fields<'a> {
    path: &'a Path,
    obj: &'a Map<String, Value>,
    prefix: &'static str,
}

impl<'a> Fields<'a> {
    fn bad(&self, field: &str, message: String) -> FileError {
        FileError::Invalid {
            path: self.path.to_path_buf(),
            field: format!("{}{field}", self.prefix),
            message,
        }
    }

    fn only(&self, fields: &[&str]) -> Result<(), FileError> {
        match self.obj.keys().find(|k| !fields.contains(&k.as_str())) {
            Some(k) => Err(self.bad(k, "unknown field".into())),
            None => Ok(()),
        }
    }

    fn get(&self, field: &str) -> Result<&'a Value, FileError> {
        self.obj
            .get(field)
            .ok_or_else(|| self.bad(field, "missing".into()))
    }

    fn object(&self, field: &'static str) -> Result<Fields<'a>, FileError> {
        let obj = self
            .get(field)?
            .as_object()
            .ok_or_else(|| self.bad(field, "expected an object".into()))?;
        let prefix = match field {
            "start" => "start.",
            "goal" => "goal.",
            _ => "search.",
        };
        Ok(Fields {
            path: self.path,
            obj,
            prefix,
        })
    }

    fn string(&self, field: &str) -> Result<String, FileError> {
        self.get(field)?
            .as_str()
            .map(str::to_string)
            .ok_or_else(|| self.bad(field, "expected a string".into()))
    }

    fn opt_string(&self, field: &str) -> Result<Option<String>, FileError> {
        match self.obj.get(field) {
            None | Some(Value::Null) => Ok(None),
            Some(_) => self.string(field).map(Some),
        }
    }

    fn number(&self, field: &str) -> Result<f64, FileError> {
        match self.get(field)?.as_f64() {
            Some(v) if v.is_finite() => Ok(v),
            _ => Err(self.bad(field, "expected a finite number".into())),
        }
    }

    fn positive(&self, field: &str) -> Result<f64, FileError> {
        let v = self.number(field)?;
        if v > 0.0 {
            Ok(v)
        } else {
            Err(self.bad(field, format!("must be positive, got {v}")))
        }
    }

    fn count(&self, field: &str) -> Result<u64, FileError> {
        self.get(field)?
            .as_u64()
            .ok_or_else(|| self.bad(field, "expected a non-negative integer".into()))
    }

    fn numbers(&self, field: &str, n: Option<usize>) -> Result<Vec<f64>, FileError> {
        let arr = self
            .get(field)?
            .as_array()
            .ok_or_else(|| self.bad(field, "expected an array of numbers".into()))?;
        if let Some(n) = n {
            if arr.len() != n {
                return Err(self.bad(field, format!("expected {n} numbers, got {}", arr.len())));
            }
        }
        finite_numbers(arr).map_err(|m| self.bad(field, m))
    }

    fn vec3(&self, field: &str) -> Result<Vector3<f64>, FileError> {
        let v = self.numbers(field, Some(3))?;
        Ok(Vector3::new(v[0], v[1], v[2]))
    }
}
