//! The Python extension module `tangent` (pyo3, abi3; built by maturin
//! from `pyproject.toml`, type stubs in `tangent.pyi`):
//! `tangent.solve(w0, z0, rbar)` returning a `Solution` (`.T`,
//! `.state(t)`, `.sample(rate)`), `tangent.Planner` (from a plan file or
//! its JSON text) whose `.plan(move)` returns a `Plan` (`.status`,
//! `.reason`, `.T`, `.T_law`, `.at(t)`, `.sample(rate)`; `Planner.figure`
//! and `Planner.view` draw it as SVG and HTML), samples as NumPy
//! arrays, and the typed errors as exceptions: `tangent.InputError` (the
//! input was rejected), subclasses of `tangent.TangentError`. Planning
//! releases the GIL.

use crate::format::plan::{with_move, PlanFile};
use crate::planner::{uniform_times, PathSample, PlanResult, Planner as RustPlanner};
use crate::AnySolution;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

pyo3::create_exception!(
    tangent,
    TangentError,
    PyException,
    "Base class of tangent's errors."
);
pyo3::create_exception!(
    tangent,
    InputError,
    TangentError,
    "The input was rejected: bad numbers, files, URDF, scene or request."
);

fn input(e: impl std::fmt::Display) -> PyErr {
    InputError::new_err(e.to_string())
}

/// `rows x width` values as a NumPy array of that shape.
fn array<'py>(
    py: Python<'py>,
    data: Vec<f64>,
    rows: usize,
    width: usize,
) -> PyResult<Bound<'py, PyAny>> {
    let np = py.import("numpy")?;
    np.call_method1("asarray", (data,))?
        .call_method1("reshape", (rows, width))
}

fn times(tf: f64, rate: f64) -> PyResult<Vec<f64>> {
    uniform_times(tf, rate).ok_or_else(|| {
        input(format!(
            "rate must be positive and finite and give at most 1e9 samples over {tf} s, got {rate}"
        ))
    })
}

/// A solved minimum-time problem.
#[pyclass(module = "tangent", frozen)]
struct Solution {
    inner: AnySolution,
}

#[pymethods]
impl Solution {
    /// The minimum time (s).
    #[getter(T)]
    fn t_final(&self) -> f64 {
        self.inner.t_final()
    }

    /// The dimension n.
    #[getter]
    fn dim(&self) -> usize {
        self.inner.dim()
    }

    /// `(position, velocity, acceleration)` at time `t` (clamped to
    /// `[0, T]`), each a list of n floats; positions relative to the goal.
    fn state(&self, t: f64) -> PyResult<(Vec<f64>, Vec<f64>, Vec<f64>)> {
        if !t.is_finite() {
            return Err(input(format!("t must be finite, got {t}")));
        }
        let [p, v, a] = self.inner.state(t);
        Ok((p, v, a))
    }

    /// Samples every `1 / rate` s and at `T`: a dict of NumPy arrays `t`
    /// (rows), `position`, `velocity`, `acceleration` (rows x n).
    fn sample<'py>(&self, py: Python<'py>, rate: f64) -> PyResult<Bound<'py, PyDict>> {
        let ts = times(self.inner.t_final(), rate)?;
        let n = self.inner.dim();
        let mut cols = [Vec::new(), Vec::new(), Vec::new()];
        let mut buf = [0.0; 9];
        for &t in &ts {
            let (p, rest) = buf.split_at_mut(3);
            let (v, a) = rest.split_at_mut(3);
            self.inner.state_into(t, [p, v, a]);
            for (k, c) in cols.iter_mut().enumerate() {
                c.extend_from_slice(&buf[3 * k..3 * k + n]);
            }
        }
        let d = PyDict::new(py);
        let rows = ts.len();
        d.set_item(
            "t",
            array(py, ts, rows, 1)?.call_method1("reshape", (rows,))?,
        )?;
        for (name, c) in ["position", "velocity", "acceleration"]
            .into_iter()
            .zip(cols)
        {
            d.set_item(name, array(py, c, rows, n)?)?;
        }
        Ok(d)
    }

    /// The paper's Fig. 1 for this solve as SVG text: the path in the plane
    /// with the control's direction every `every` seconds (default 0.5),
    /// or at `marks` instants over `[0, T]`.
    #[pyo3(signature = (every = None, marks = None))]
    fn figure(&self, every: Option<f64>, marks: Option<usize>) -> PyResult<String> {
        let marks = match (every, marks) {
            (Some(_), Some(_)) => return Err(input("give `every` or `marks`, not both")),
            (_, Some(n)) => crate::plot::Marks::Count(n),
            (every, None) => crate::plot::Marks::Every(every.unwrap_or(0.5)),
        };
        crate::plot::plane_figure_any(&self.inner, marks).map_err(input)
    }

    fn __repr__(&self) -> String {
        format!(
            "Solution(T={}, n={})",
            self.inner.t_final(),
            self.inner.dim()
        )
    }
}

/// Solves the minimum-time problem from position `w0` (relative to the
/// goal) and velocity `z0` (sequences of 1 to 3 floats) under
/// `|a| <= rbar`.
#[pyfunction]
fn solve(w0: Vec<f64>, z0: Vec<f64>, rbar: f64) -> PyResult<Solution> {
    crate::solve_slice(&w0, &z0, rbar)
        .map(|inner| Solution { inner })
        .map_err(input)
}

/// A planner: robot, chain, collision model and scene, from a plan file.
#[pyclass(module = "tangent", frozen)]
struct Planner {
    planner: RustPlanner,
    plan: serde_json::Value,
    path: PathBuf,
}

#[pymethods]
impl Planner {
    /// A planner from the plan file at `path` (its move is the default).
    #[new]
    fn new(py: Python<'_>, path: PathBuf) -> PyResult<Planner> {
        let value = crate::format::read_json(&path).map_err(input)?;
        py.detach(|| make(value, path))
    }

    /// A planner from a plan file's JSON text; relative paths start at
    /// `base_dir`.
    #[staticmethod]
    #[pyo3(signature = (text, base_dir = "."))]
    fn from_json(py: Python<'_>, text: &str, base_dir: &str) -> PyResult<Planner> {
        let value: serde_json::Value =
            serde_json::from_str(text).map_err(|e| input(format!("invalid JSON: {e}")))?;
        let path = PathBuf::from(base_dir).join("<json>");
        py.detach(|| make(value, path))
    }

    /// The chain's joint names, base to tip.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.planner
            .chain()
            .joints()
            .iter()
            .map(|j| j.name.clone())
            .collect()
    }

    /// Plans a move: `move` is a dict of plan-file move fields (`start`,
    /// `goal`, `rbar`, `rbar_max`, `timing`, `rate_hz`, `padding`,
    /// `search`) replacing the file's; `None`: the file's move.
    #[pyo3(signature = (r#move = None))]
    fn plan(&self, py: Python<'_>, r#move: Option<&Bound<'_, PyDict>>) -> PyResult<Plan> {
        let value = match r#move {
            None => self.plan.clone(),
            Some(d) => {
                let json = py.import("json")?;
                let text: String = json.call_method1("dumps", (d,))?.extract()?;
                let m: serde_json::Value = serde_json::from_str(&text).map_err(input)?;
                with_move(&self.plan, &m).map_err(input)?
            }
        };
        let file = PlanFile::from_value(&value, &self.path).map_err(input)?;
        let result = py
            .detach(|| self.planner.plan(&file.request))
            .map_err(input)?;
        Ok(Plan {
            result,
            names: self.joint_names(),
            timing: file.request.timing.name(),
            request: file.request,
        })
    }

    /// The figure of `plan` (planned by this planner) as SVG text: the tip
    /// against its bound, the joints against their limits, the clearance.
    fn figure(&self, py: Python<'_>, plan: &Plan) -> PyResult<String> {
        let path = plan.path()?;
        let title = format!(
            "{} ({}), T = {:.4} s",
            plan.result.status.name(),
            plan.result.method.name(),
            path.t_final()
        );
        py.detach(|| crate::plot::planned_figure(&self.planner, path, plan.request.padding, &title))
            .map(|f| f.svg)
            .map_err(input)
    }

    /// `plan` (planned by this planner) as one self-contained HTML page to
    /// open in a browser (the robot moving, the scene, the tip's path, the
    /// first contact or closest approach), with `frames` frames.
    #[pyo3(signature = (plan, frames = 240, title = "tangent plan"))]
    fn view(&self, py: Python<'_>, plan: &Plan, frames: usize, title: &str) -> PyResult<String> {
        let options = crate::view::ViewOptions {
            title: title.to_string(),
            frames,
            ..crate::view::ViewOptions::default()
        };
        py.detach(|| crate::view::plan_html(&self.planner, &plan.request, &plan.result, &options))
            .map_err(input)
    }
}

fn make(value: serde_json::Value, path: PathBuf) -> PyResult<Planner> {
    let file = PlanFile::from_value(&value, &path).map_err(input)?;
    let planner = file.planner().map_err(input)?;
    Ok(Planner {
        planner,
        plan: value,
        path,
    })
}

/// A plan's result.
#[pyclass(module = "tangent", frozen)]
struct Plan {
    result: PlanResult,
    names: Vec<String>,
    timing: &'static str,
    request: crate::planner::MoveRequest,
}

impl Plan {
    fn path(&self) -> PyResult<&crate::planner::PlannedPath> {
        self.result.path.as_ref().ok_or_else(|| {
            TangentError::new_err(format!(
                "the plan has no path: {}",
                self.result.reason.as_deref().unwrap_or("none")
            ))
        })
    }
}

#[pymethods]
impl Plan {
    /// `"ok"`, `"collision"`, `"limits"` or `"unreachable"`.
    #[getter]
    fn status(&self) -> &'static str {
        self.result.status.name()
    }

    /// Why the plan is not ok (`None` when it is).
    #[getter]
    fn reason(&self) -> Option<String> {
        self.result.reason.clone()
    }

    /// `"optimal"` or `"law"`.
    #[getter]
    fn timing(&self) -> &'static str {
        self.timing
    }

    /// The path's duration (s), `None` without a path.
    #[getter(T)]
    fn t_final(&self) -> Option<f64> {
        self.result.path.as_ref().map(|p| p.t_final())
    }

    /// The law's duration over the same legs (s).
    #[getter(T_law)]
    fn t_law(&self) -> Option<f64> {
        self.result
            .path
            .as_ref()
            .map(|p| p.legs.iter().map(|l| l.plan.t_final()).sum())
    }

    /// The via points of a detour (base frame).
    #[getter]
    fn via(&self) -> Vec<[f64; 3]> {
        self.result.path.as_ref().map_or(Vec::new(), |p| {
            p.via().iter().map(|v| [v.x, v.y, v.z]).collect()
        })
    }

    /// The joint names, base to tip.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.names.clone()
    }

    /// The path at time `t`: a dict `t`, `position`, `velocity`,
    /// `acceleration` (tip, lists of 3) and `q`, `qd`, `qdd` (lists).
    fn at<'py>(&self, py: Python<'py>, t: f64) -> PyResult<Bound<'py, PyDict>> {
        if !t.is_finite() {
            return Err(input(format!("t must be finite, got {t}")));
        }
        let path = self.path()?;
        let mut s = PathSample::new(self.names.len());
        path.at(t, &mut s);
        let d = PyDict::new(py);
        d.set_item("t", s.t)?;
        for (k, name) in ["position", "velocity", "acceleration"].iter().enumerate() {
            d.set_item(*name, s.tip[k].as_slice().to_vec())?;
        }
        d.set_item("q", s.q)?;
        d.set_item("qd", s.qd)?;
        d.set_item("qdd", s.qdd)?;
        Ok(d)
    }

    /// Samples every `1 / rate` s and at `T`: a dict of NumPy arrays `t`,
    /// `position`, `velocity`, `acceleration` (rows x 3), `q`, `qd`, `qdd`
    /// (rows x joints).
    fn sample<'py>(&self, py: Python<'py>, rate: f64) -> PyResult<Bound<'py, PyDict>> {
        let path = self.path()?;
        let ts = times(path.t_final(), rate)?;
        let n = self.names.len();
        let mut s = PathSample::new(n);
        let mut cols: [Vec<f64>; 6] = Default::default();
        for &t in &ts {
            path.at(t, &mut s);
            for (c, v) in cols.iter_mut().zip(&s.tip) {
                c.extend_from_slice(v.as_slice());
            }
            cols[3].extend_from_slice(&s.q);
            cols[4].extend_from_slice(&s.qd);
            cols[5].extend_from_slice(&s.qdd);
        }
        let rows = ts.len();
        let d = PyDict::new(py);
        d.set_item(
            "t",
            array(py, ts, rows, 1)?.call_method1("reshape", (rows,))?,
        )?;
        let names = ["position", "velocity", "acceleration", "q", "qd", "qdd"];
        for (k, (name, c)) in names.into_iter().zip(cols).enumerate() {
            d.set_item(name, array(py, c, rows, if k < 3 { 3 } else { n })?)?;
        }
        Ok(d)
    }

    fn __repr__(&self) -> String {
        let t = self.t_final().map_or("None".to_string(), |t| t.to_string());
        format!(
            "Plan(status={:?}, T={t}, timing={:?})",
            self.status(),
            self.timing
        )
    }
}

/// The module.
#[pymodule]
fn tangent(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(solve, m)?)?;
    m.add_class::<Solution>()?;
    m.add_class::<Planner>()?;
    m.add_class::<Plan>()?;
    m.add("TangentError", m.py().get_type::<TangentError>())?;
    m.add("InputError", m.py().get_type::<InputError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
