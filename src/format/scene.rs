//! The scene file: JSON obstacles in the chain's base frame.
//!
//! ```json
//! {"obstacles": [
//!   {"name": "table", "shape": "box", "size": [1.2, 0.8, 0.05], "position": [0.5, 0, -0.03]},
//!   {"name": "ball", "shape": "sphere", "radius": 0.1, "position": [0.4, 0.2, 0.3]},
//!   {"name": "post", "shape": "cylinder", "radius": 0.03, "length": 0.6, "position": [0.3, -0.3, 0.3], "orientation": [0, 0, 0, 1]},
//!   {"name": "bar", "shape": "capsule", "radius": 0.02, "length": 0.4, "position": [0.2, 0.3, 0.5]},
//!   {"name": "floor", "shape": "halfspace", "normal": [0, 0, 1], "offset": -0.05},
//!   {"name": "fixture", "shape": "mesh", "path": "fixture.stl", "scale": [1, 1, 1], "position": [0.6, 0, 0]}
//! ]}
//! ```
//!
//! Positions in metres, orientations as unit quaternions `[qx, qy, qz, qw]`
//! (default identity; the norm must be 1 within 1e-6). Cylinders and
//! capsules lie along their local z axis; a cylinder's `length` is its full
//! length, a capsule's the length of its cylindrical part (the distance
//! between its cap centres), as in URDF and SDF. A half-space is the set
//! `normal . x <= offset` (normal nonzero, normalised with the offset) and
//! takes no position or orientation. Mesh paths are relative to the scene
//! file's folder. `name` is optional (an unnamed obstacle is called
//! `obstacle[i]`) and must be unique. Unknown fields are errors, so a typo
//! never silently drops a size.

use super::FileError;
use crate::collision::{MeshMode, Obstacle, ObstacleShape, Scene};
use crate::robot::Shape;
use nalgebra::{Isometry3, Quaternion, Translation3, Unit, UnitQuaternion, Vector3};
use serde_json::{Map, Value};
use std::path::{Path, PathBuf};

/// Re-exported from [`crate::tolerances`].
pub use crate::tolerances::QUATERNION_NORM_TOLERANCE;

/// Reads a scene file and prepares it.
pub fn read_scene(path: &Path, mesh_mode: MeshMode) -> Result<Scene, FileError> {
    let value = super::read_json(path)?;
    let dir = path.parent().unwrap_or_else(|| Path::new("."));
    scene_from_value(&value, dir, path, mesh_mode)
}

/// A scene from its JSON value; `dir` is where mesh paths start, `shown`
/// the file named in errors.
pub fn scene_from_value(
    value: &Value,
    dir: &Path,
    shown: &Path,
    mesh_mode: MeshMode,
) -> Result<Scene, FileError> {
    let obstacles = obstacles_from_value(value, dir, shown)?;
    Scene::new(obstacles, mesh_mode).map_err(|e| FileError::Collision {
        path: shown.to_path_buf(),
        source: e,
    })
}

/// The obstacles of a scene value, checked field by field.
pub fn obstacles_from_value(
    value: &Value,
    dir: &Path,
    shown: &Path,
) -> Result<Vec<Obstacle>, FileError> {
    let invalid = |field: String, message: String| FileError::Invalid {
        path: shown.to_path_buf(),
        field,
        message,
    };
    let top = value.as_object().ok_or_else(|| {
        invalid(
            "scene".into(),
            "expected a JSON object {\"obstacles\": [..]}".into(),
        )
    })?;
    if let Some(k) = top.keys().find(|k| k.as_str() != "obstacles") {
        return Err(invalid(
            k.clone(),
            "unknown field (a scene has only \"obstacles\")".into(),
        ));
    }
    let list = match top.get("obstacles") {
        None => return Err(invalid("obstacles".into(), "missing".into())),
        Some(Value::Array(a)) => a,
        Some(_) => return Err(invalid("obstacles".into(), "expected an array".into())),
    };
    let mut out: Vec<Obstacle> = Vec::with_capacity(list.len());
    for (index, entry) in list.iter().enumerate() {
        let Some(obj) = entry.as_object() else {
            return Err(invalid(
                format!("obstacles[{index}]"),
                "expected an object".into(),
            ));
        };
        let name = match obj.get("name") {
            None => format!("obstacle[{index}]"),
            Some(Value::String(s)) if !s.is_empty() => s.clone(),
            Some(_) => {
                return Err(invalid(
                    format!("obstacles[{index}].name"),
                    "expected a non-empty string".into(),
                ))
            }
        };
        let o = Entry {
            obj,
            index,
            name: &name,
            shown,
        };
        if out.iter().any(|p| p.name == name) {
            return Err(o.bad("name", format!("duplicate name `{name}`")));
        }
        let kind = o.string("shape")?;
        let allowed: &[&str] = match kind.as_str() {
            "box" => &["size"],
            "sphere" => &["radius"],
            "cylinder" | "capsule" => &["radius", "length"],
            "halfspace" => &["normal", "offset"],
            "mesh" => &["path", "scale"],
            other => {
                return Err(o.bad(
                    "shape",
                    format!(
                        "unknown shape `{other}` (box, sphere, cylinder, capsule, halfspace, mesh)"
                    ),
                ))
            }
        };
        let placed = kind != "halfspace";
        for k in obj.keys() {
            let common = ["name", "shape"].contains(&k.as_str())
                || (placed && ["position", "orientation"].contains(&k.as_str()));
            if !common && !allowed.contains(&k.as_str()) {
                return Err(o.bad_field(k, format!("not a field of a {kind}")));
            }
        }
        let shape = match kind.as_str() {
            "box" => ObstacleShape::Solid(Shape::Box {
                size: o.positive_vec3("size")?,
            }),
            "sphere" => ObstacleShape::Solid(Shape::Sphere {
                radius: o.positive("radius")?,
            }),
            "cylinder" => ObstacleShape::Solid(Shape::Cylinder {
                radius: o.positive("radius")?,
                length: o.positive("length")?,
            }),
            "capsule" => ObstacleShape::Solid(Shape::Capsule {
                radius: o.positive("radius")?,
                length: o.positive("length")?,
            }),
            "halfspace" => {
                let n = o.vec3("normal")?;
                let norm = n.norm();
                if !(norm > 0.0) {
                    return Err(o.bad("normal", "must be nonzero".into()));
                }
                ObstacleShape::HalfSpace {
                    normal: Unit::new_normalize(n),
                    offset: o.number("offset")? / norm,
                }
            }
            _ => {
                let rel = PathBuf::from(o.string("path")?);
                let path = if rel.is_absolute() {
                    rel
                } else {
                    dir.join(rel)
                };
                if !path.is_file() {
                    return Err(o.bad("path", format!("cannot read mesh {}", path.display())));
                }
                let scale = if obj.contains_key("scale") {
                    o.positive_vec3("scale")?
                } else {
                    Vector3::new(1.0, 1.0, 1.0)
                };
                ObstacleShape::Solid(Shape::Mesh { path, scale })
            }
        };
        let position = if obj.contains_key("position") {
            o.vec3("position")?
        } else {
            Vector3::zeros()
        };
        let rotation = if obj.contains_key("orientation") {
            o.quaternion("orientation")?
        } else {
            UnitQuaternion::identity()
        };
        out.push(Obstacle {
            name: name.clone(),
            shape,
            pose: Isometry3::from_parts(Translation3::from(position), rotation),
        });
    }
    Ok(out)
}

/// One obstacle's object, for field errors that name it.
struct Entry<'a> {
    obj: &'a Map<String, Value>,
    index: usize,
    name: &'a str,
    shown: &'a Path,
}

impl Entry<'_> {
    fn bad_field(&self, field: &str, message: String) -> FileError {
        FileError::Invalid {
            path: self.shown.to_path_buf(),
            field: format!("obstacles[{}] (`{}`).{field}", self.index, self.name),
            message,
        }
    }

    fn bad(&self, field: &'static str, message: String) -> FileError {
        self.bad_field(field, message)
    }

    fn get(&self, field: &'static str) -> Result<&Value, FileError> {
        self.obj
            .get(field)
            .ok_or_else(|| self.bad(field, "missing".into()))
    }

    fn string(&self, field: &'static str) -> Result<String, FileError> {
        self.get(field)?
            .as_str()
            .map(str::to_string)
            .ok_or_else(|| self.bad(field, "expected a string".into()))
    }

    fn number(&self, field: &'static str) -> Result<f64, FileError> {
        let v = self
            .get(field)?
            .as_f64()
            .ok_or_else(|| self.bad(field, "expected a number".into()))?;
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.bad(field, format!("not finite: {v}")))
        }
    }

    fn positive(&self, field: &'static str) -> Result<f64, FileError> {
        let v = self.number(field)?;
        if v > 0.0 {
            Ok(v)
        } else {
            Err(self.bad(field, format!("must be positive, got {v}")))
        }
    }

    fn numbers(&self, field: &'static str, n: usize) -> Result<Vec<f64>, FileError> {
        let arr = self
            .get(field)?
            .as_array()
            .filter(|a| a.len() == n)
            .ok_or_else(|| self.bad(field, format!("expected an array of {n} numbers")))?;
        finite_numbers(arr).map_err(|m| self.bad(field, m))
    }

    fn vec3(&self, field: &'static str) -> Result<Vector3<f64>, FileError> {
        let v = self.numbers(field, 3)?;
        Ok(Vector3::new(v[0], v[1], v[2]))
    }

    fn positive_vec3(&self, field: &'static str) -> Result<Vector3<f64>, FileError> {
        let v = self.vec3(field)?;
        match v.iter().find(|x| !(**x > 0.0)) {
            Some(x) => Err(self.bad(field, format!("every element must be positive, got {x}"))),
            None => Ok(v),
        }
    }

    fn quaternion(&self, field: &'static str) -> Result<UnitQuaternion<f64>, FileError> {
        let v = self.numbers(field, 4)?;
        unit_quaternion(&v).map_err(|m| self.bad(field, m))
    }
}

/// The elements of a JSON array as finite numbers, or which one is not.
pub(super) fn finite_numbers(arr: &[Value]) -> Result<Vec<f64>, String> {
    arr.iter()
        .enumerate()
        .map(|(i, x)| match x.as_f64() {
            Some(v) if v.is_finite() => Ok(v),
            _ => Err(format!("element {i} is not a finite number: {x}")),
        })
        .collect()
}

/// A unit quaternion from `[x, y, z, w]` whose norm is 1 within
/// [`QUATERNION_NORM_TOLERANCE`].
pub fn unit_quaternion(v: &[f64]) -> Result<UnitQuaternion<f64>, String> {
    let [x, y, z, w] = v else {
        return Err(format!("expected 4 numbers [x, y, z, w], got {}", v.len()));
    };
    let q = Quaternion::new(*w, *x, *y, *z);
    let n = q.norm();
    if !((n - 1.0).abs() <= QUATERNION_NORM_TOLERANCE) {
        return Err(format!("not a unit quaternion (norm {n})"));
    }
    Ok(UnitQuaternion::from_quaternion(q))
}
