//! A plan as one self-contained HTML page: the robot's collision shapes at
//! every frame, the scene, the tip's path, the goal and via points, and the
//! first contact (or the closest approach) marked, drawn by a small
//! canvas renderer (`viewer.js`, part of the page) with a time slider and
//! a play button. Nothing is fetched when the page is viewed.
//!
//! The page's data is one JSON object ([`view_data`]) in a
//! `<script type="application/json" id="tangent-data">` element:
//!
//! * `times` (s) and `frames`: per time, the pose of every chain frame
//!   (`dof` blocks of 12 numbers: the rotation row by row, then the
//!   translation), from forward kinematics of the planned joint positions;
//! * `bodies`: each link's triangles in its chain frame (`frame` 0 is the
//!   base) and `obstacles`: each obstacle's triangles in the base frame
//!   (`positions` flat `x, y, z`, `indices` flat triples);
//! * `tip`: the planned tip position at each time; `tip_offset`: the last
//!   chain frame to the tip (12 numbers); `path`: the tip's path, densely;
//! * `start`, `goal`, `via`, `status`, `method`, `T`, and `mark`: the first
//!   contact (`depth`) or the closest approach (`distance`) of the shown
//!   path, with its time, link and what it touches, or `null`.

use crate::collision::{Other, PathReport};
use crate::planner::{MoveRequest, PathSample, PlanResult, Planner};
use nalgebra::{IsometryMatrix3, Vector3};
use serde_json::{json, Value};
use thiserror::Error;

/// Why a view could not be made.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ViewError {
    /// An option is out of its range.
    #[error("{field} must be {expected}, got {value}")]
    InvalidOption {
        /// The option.
        field: &'static str,
        /// What it must be.
        expected: &'static str,
        /// The offending value.
        value: f64,
    },
    /// The request's start is not a configuration of the chain.
    #[error("{0}")]
    Start(String),
}

/// Options of [`view_data`] and [`plan_html`].
#[derive(Debug, Clone, PartialEq)]
pub struct ViewOptions {
    /// The page's title.
    pub title: String,
    /// Frames over the move (2 to 10000), evenly spaced in time.
    pub frames: usize,
    /// Points of the drawn tip path (2 to 100000).
    pub path_points: usize,
}

impl Default for ViewOptions {
    fn default() -> Self {
        ViewOptions {
            title: "tangent plan".into(),
            frames: 240,
            path_points: 2000,
        }
    }
}

/// The page's renderer.
const VIEWER_JS: &str = include_str!("viewer.js");
/// The page around it.
const VIEWER_HTML: &str = include_str!("viewer.html");

/// Half side of a half-space's drawn square, in chain length scales.
const HALF_SPACE_EXTENT: f64 = 1.5;

/// The page of `result` (planned from `request` by `planner`): the data of
/// [`view_data`] inside the viewer. When the plan has no path (an
/// unreachable goal, say) the page shows the start configuration.
pub fn plan_html(
    planner: &Planner,
    request: &MoveRequest,
    result: &PlanResult,
    options: &ViewOptions,
) -> Result<String, ViewError> {
    let data = view_data(planner, request, result, options)?;
    // `<` never occurs outside JSON strings; escaped inside them it cannot
    // close the script element.
    let data = data.to_string().replace('<', "\\u003c");
    let title = escape_html(&options.title);
    Ok(fill(
        VIEWER_HTML,
        &[
            ("{{TITLE}}", &title),
            ("{{DATA}}", &data),
            ("{{SCRIPT}}", VIEWER_JS),
        ],
    ))
}

/// `template` with each key replaced by its value, in one pass: a value is
/// never scanned for keys.
fn fill(template: &str, values: &[(&str, &str)]) -> String {
    let mut out =
        String::with_capacity(template.len() + values.iter().map(|v| v.1.len()).sum::<usize>());
    let mut rest = template;
    while let Some((at, key, value)) = values
        .iter()
        .filter_map(|&(k, v)| rest.find(k).map(|i| (i, k, v)))
        .min_by_key(|m| m.0)
    {
        out.push_str(&rest[..at]);
        out.push_str(value);
        rest = &rest[at + key.len()..];
    }
    out.push_str(rest);
    out
}

/// The data the page draws (see the module documentation).
pub fn view_data(
    planner: &Planner,
    request: &MoveRequest,
    result: &PlanResult,
    options: &ViewOptions,
) -> Result<Value, ViewError> {
    if !(2..=10_000).contains(&options.frames) {
        return Err(ViewError::InvalidOption {
            field: "frames",
            expected: "2 to 10000",
            value: options.frames as f64,
        });
    }
    if !(2..=100_000).contains(&options.path_points) {
        return Err(ViewError::InvalidOption {
            field: "path_points",
            expected: "2 to 100000",
            value: options.path_points as f64,
        });
    }
    let chain = planner.chain();
    let model = planner.model();
    let scene = planner.scene();
    chain
        .check_joints("q0", &request.q0)
        .map_err(|e| ViewError::Start(e.to_string()))?;
    let mut k = chain.kinematics();
    let frame = |q: &[f64], k: &mut crate::robot::Kinematics| -> Vec<f32> {
        chain.kinematics_into(q, k);
        k.frames.iter().flat_map(pose12).collect()
    };
    let (mut times, mut frames, mut tip, mut path_points) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    match &result.path {
        Some(path) => {
            let tf = path.t_final();
            let mut s = PathSample::new(chain.dof());
            for i in 0..options.frames {
                let t = tf * i as f64 / (options.frames - 1) as f64;
                path.at(t, &mut s);
                times.push(t);
                frames.push(frame(&s.q, &mut k));
                tip.push(s.tip[0].as_slice().to_vec());
            }
            for i in 0..options.path_points {
                path.at(tf * i as f64 / (options.path_points - 1) as f64, &mut s);
                path_points.extend(s.tip[0].iter().map(|&v| v as f32));
            }
        }
        None => {
            let f = frame(&request.q0, &mut k);
            let p = k.tip.translation.vector;
            times.push(0.0);
            frames.push(f);
            tip.push(p.as_slice().to_vec());
            path_points.extend(p.iter().map(|&v| v as f32));
        }
    }
    let bodies: Vec<Value> = model
        .bodies()
        .iter()
        .enumerate()
        .map(|(b, body)| {
            let t = model.body_triangles(b);
            json!({
                "link": body.link,
                "frame": body.frame,
                "positions": flat_points(&t.vertices),
                "indices": t.indices.iter().flatten().collect::<Vec<_>>(),
            })
        })
        .collect();
    let extent = HALF_SPACE_EXTENT * chain.length_scale().max(0.1);
    let obstacles: Vec<Value> = scene
        .obstacles()
        .iter()
        .enumerate()
        .map(|(i, o)| {
            let t = scene.triangles(i, &Vector3::zeros(), extent);
            let kind = match o.shape {
                crate::collision::ObstacleShape::HalfSpace { .. } => "half_space",
                _ => "solid",
            };
            json!({
                "name": o.name,
                "kind": kind,
                "positions": flat_points(&t.vertices),
                "indices": t.indices.iter().flatten().collect::<Vec<_>>(),
            })
        })
        .collect();
    let path = result.path.as_ref();
    Ok(json!({
        "title": options.title,
        "status": result.status.name(),
        "method": result.method.name(),
        "reason": result.reason,
        "T": path.map_or(0.0, |p| p.t_final()),
        "dof": chain.dof(),
        "joint_names": chain.joints().iter().map(|j| j.name.as_str()).collect::<Vec<_>>(),
        "times": times,
        "frames": frames,
        "tip": tip,
        "tip_offset": pose12(chain.tip_offset()),
        "path": path_points,
        "start": tip.first(),
        "goal": request.goal.as_slice(),
        "via": path.map_or(Vec::new(), |p| p.via().iter().map(|v| v.as_slice().to_vec()).collect()),
        "bodies": bodies,
        "obstacles": obstacles,
        "mark": path.and_then(|p| mark(&p.collision)),
    }))
}

/// The mark of a path check: its first contact, else its closest approach.
fn mark(report: &PathReport) -> Option<Value> {
    let other = |o: &Other| json!({"name": o.name(), "kind": o.kind()});
    if let Some(c) = &report.first_contact {
        return Some(json!({
            "kind": "first_contact", "t": c.t, "link": c.link, "with": other(&c.with),
            "depth": c.depth,
        }));
    }
    report.clearance.as_ref().map(|c| {
        json!({
            "kind": "closest_approach", "t": c.t, "link": c.link, "with": other(&c.with),
            "distance": c.min,
        })
    })
}

/// A pose as 12 numbers: rotation row by row, then translation.
fn pose12(m: &IsometryMatrix3<f64>) -> Vec<f32> {
    let r = m.rotation.matrix();
    let t = m.translation.vector;
    let mut out = Vec::with_capacity(12);
    for i in 0..3 {
        out.extend((0..3).map(|j| r[(i, j)] as f32));
    }
    out.extend(t.iter().map(|&v| v as f32));
    out
}

/// Points as flat `x, y, z` (single precision is plenty for drawing).
fn flat_points(points: &[nalgebra::Point3<f64>]) -> Vec<f32> {
    points
        .iter()
        .flat_map(|p| [p.x as f32, p.y as f32, p.z as f32])
        .collect()
}

/// Text safe inside HTML elements.
fn escape_html(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}
