//! SVG figures, drawn with plotters' SVG backend (no fonts are read: the
//! browser renders the text).
//!
//! * [`plane_figure`]: the paper's Fig. 1 for any solve, the minimum-time
//!   path in the plane of the motion with the control's direction marked
//!   every so often ([`Marks`]);
//! * [`plan_figure`]: a planned move, the tip's position, velocity and
//!   acceleration against the bound, the joints against their limits, and
//!   the clearance along the path ([`PlanPlot`]).
//!
//! Each returns the SVG document as a string; `tangent plot` writes them.

mod plan;

pub use plan::{plan_figure, planned_figure, PlanFigure, PlanPlot, CLEARANCE_POINTS};

use crate::dynamic::AnySolution;
use crate::solver::Solution;
use nalgebra::SVector;
use plotters::coord::Shift;
use plotters::prelude::*;
use thiserror::Error;

/// Why a figure could not be drawn.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum PlotError {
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
    /// There is nothing to draw (no samples).
    #[error("nothing to plot: {0}")]
    Empty(&'static str),
    /// The drawing backend failed (a bug: please report it).
    #[error("drawing failed: {0}")]
    Draw(String),
}

/// Most marks (control arrows) [`plane_figure`] draws.
pub const MAX_MARKS: usize = 10_000;

/// Where [`plane_figure`] marks the control's direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Marks {
    /// At `t = 0, dt, 2 dt, ...` up to `T` (the paper: every 0.5 s).
    Every(f64),
    /// At this many instants evenly spread over `[0, T]`, both ends included.
    Count(usize),
}

impl Marks {
    /// The marked instants for a move of `t_final` seconds.
    pub fn times(self, t_final: f64) -> Result<Vec<f64>, PlotError> {
        match self {
            Marks::Every(dt) => {
                if !(dt > 0.0 && dt.is_finite()) {
                    return Err(PlotError::InvalidOption {
                        field: "every",
                        expected: "a positive finite interval (s)",
                        value: dt,
                    });
                }
                let n = (t_final / dt).floor();
                if !(n < MAX_MARKS as f64) {
                    return Err(PlotError::InvalidOption {
                        field: "every",
                        expected: "at most 10000 marks over the move",
                        value: dt,
                    });
                }
                Ok((0..=n as usize).map(|k| k as f64 * dt).collect())
            }
            Marks::Count(n) => {
                if n == 0 || n > MAX_MARKS {
                    return Err(PlotError::InvalidOption {
                        field: "marks",
                        expected: "1 to 10000",
                        value: n as f64,
                    });
                }
                if n == 1 {
                    return Ok(vec![0.0]);
                }
                Ok((0..n)
                    .map(|k| t_final * k as f64 / (n - 1) as f64)
                    .collect())
            }
        }
    }
}

/// A mark of [`plane_figure`]: where, and the control's unit direction.
type Arrow = ((f64, f64), (f64, f64));

/// Points of the path drawn by [`plane_figure`].
const PATH_POINTS: usize = 600;

/// Figure size (pixels) of [`plane_figure`].
const PLANE_SIZE: (u32, u32) = (720, 640);

/// The paper's Fig. 1 for `sol`: the path from the start to the goal (the
/// origin) with the control's direction (unit arrows) at `marks`. In two
/// dimensions the axes are the input's; in one or three they are the
/// plane's orthonormal basis `b1` (along `w0`), `b2` ([`crate::plane`]).
/// Both axes have the same scale.
pub fn plane_figure<const N: usize>(sol: &Solution<N>, marks: Marks) -> Result<String, PlotError> {
    let t_final = sol.t_final();
    let marked = marks.times(t_final)?;
    let at = |v: &SVector<f64, N>| -> (f64, f64) {
        if N == 2 {
            (v[0], v[1])
        } else {
            let c = sol.plane.project(v);
            (c[0], c[1])
        }
    };
    let path: Vec<(f64, f64)> = (0..=PATH_POINTS)
        .map(|k| at(&sol.state(t_final * k as f64 / PATH_POINTS as f64).position))
        .collect();
    let arrows: Vec<Arrow> = marked
        .iter()
        .map(|&t| {
            let s = sol.state(t);
            let a = at(&s.acceleration);
            let norm = a.0.hypot(a.1);
            let dir = if norm > 0.0 {
                (a.0 / norm, a.1 / norm)
            } else {
                (0.0, 0.0)
            };
            (at(&s.position), dir)
        })
        .collect();
    let (axis_x, axis_y) = if N == 2 {
        ("x1 (relative to the goal)", "x2")
    } else {
        ("b1 (along w0)", "b2")
    };
    let every = match marks {
        Marks::Every(dt) => format!("every {dt} s"),
        Marks::Count(n) => format!("at {n} instants"),
    };
    let title = format!(
        "Minimum-time path, control direction {every} (T = {t_final:.4} s, rbar = {})",
        sol.rbar()
    );
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, PLANE_SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(draw)?;
        let body = root.titled(&title, ("sans-serif", 17)).map_err(draw)?;
        draw_plane(&body, &path, &arrows, (axis_x, axis_y))?;
        root.present().map_err(draw)?;
    }
    Ok(svg)
}

/// [`plane_figure`] for a solution of any dimension.
pub fn plane_figure_any(sol: &AnySolution, marks: Marks) -> Result<String, PlotError> {
    match sol {
        AnySolution::D1(s) => plane_figure(s, marks),
        AnySolution::D2(s) => plane_figure(s, marks),
        AnySolution::D3(s) => plane_figure(s, marks),
    }
}

/// Margin, label areas (pixels).
const MARGIN: u32 = 12;
const X_LABELS: u32 = 42;
const Y_LABELS: u32 = 72;

/// The path, its arrows, the start and the goal, on equal axes.
fn draw_plane(
    area: &DrawingArea<SVGBackend, Shift>,
    path: &[(f64, f64)],
    arrows: &[Arrow],
    labels: (&str, &str),
) -> Result<(), PlotError> {
    let (w, h) = area.dim_in_pixel();
    let plot_w = f64::from(w.saturating_sub(2 * MARGIN + Y_LABELS).max(1));
    let plot_h = f64::from(h.saturating_sub(2 * MARGIN + X_LABELS).max(1));
    let points = path.iter().copied().chain([(0.0, 0.0)]);
    let (x, y) = equal_ranges(points, plot_w / plot_h);
    let arrow = 0.07 * (x.1 - x.0).max(y.1 - y.0);
    let mut chart = ChartBuilder::on(area)
        .margin(MARGIN)
        .x_label_area_size(X_LABELS)
        .y_label_area_size(Y_LABELS)
        .build_cartesian_2d(x.0..x.1, y.0..y.1)
        .map_err(draw)?;
    chart
        .configure_mesh()
        .x_desc(labels.0)
        .y_desc(labels.1)
        .light_line_style(WHITE.mix(0.0))
        .draw()
        .map_err(draw)?;
    chart
        .draw_series(LineSeries::new(path.iter().copied(), BLUE.stroke_width(2)))
        .map_err(draw)?
        .label("path")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE.stroke_width(2)));
    let red = RED.stroke_width(2);
    chart
        .draw_series(
            arrows.iter().map(|&(p, d)| {
                PathElement::new(vec![p, (p.0 + arrow * d.0, p.1 + arrow * d.1)], red)
            }),
        )
        .map_err(draw)?
        .label("control direction")
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], red));
    // Arrow heads: two strokes at +-150 degrees from the direction.
    let head = 0.3 * arrow;
    chart
        .draw_series(
            arrows
                .iter()
                .filter(|(_, d)| d.0 != 0.0 || d.1 != 0.0)
                .map(|&(p, d)| {
                    let tip = (p.0 + arrow * d.0, p.1 + arrow * d.1);
                    let (c, s) = (150f64.to_radians().cos(), 150f64.to_radians().sin());
                    let l = (
                        tip.0 + head * (c * d.0 - s * d.1),
                        tip.1 + head * (s * d.0 + c * d.1),
                    );
                    let r = (
                        tip.0 + head * (c * d.0 + s * d.1),
                        tip.1 + head * (-s * d.0 + c * d.1),
                    );
                    PathElement::new(vec![l, tip, r], red)
                }),
        )
        .map_err(draw)?;
    chart
        .draw_series(std::iter::once(Circle::new(path[0], 5, BLACK.filled())))
        .map_err(draw)?
        .label("start")
        .legend(|(x, y)| Circle::new((x + 10, y), 5, BLACK.filled()));
    chart
        .draw_series(std::iter::once(Cross::new(
            (0.0, 0.0),
            7,
            BLACK.stroke_width(2),
        )))
        .map_err(draw)?
        .label("goal")
        .legend(|(x, y)| Cross::new((x + 10, y), 6, BLACK.stroke_width(2)));
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(draw)?;
    Ok(())
}

/// Ranges holding every finite point, padded, with the width-to-height
/// ratio `aspect` so that both axes have the same scale.
fn equal_ranges(points: impl Iterator<Item = (f64, f64)>, aspect: f64) -> ((f64, f64), (f64, f64)) {
    let (x, y) = bounds(points);
    let (cx, cy) = (0.5 * x.0 + 0.5 * x.1, 0.5 * y.0 + 0.5 * y.1);
    let mut half_w = 0.55 * (x.1 - x.0);
    let mut half_h = 0.55 * (y.1 - y.0);
    if !(half_w > 0.0 || half_h > 0.0) {
        half_w = cx.abs().max(cy.abs()).max(f64::MIN_POSITIVE) * 0.5 + 1.0;
        half_h = half_w;
    }
    if half_w < half_h * aspect {
        half_w = half_h * aspect;
    } else {
        half_h = half_w / aspect;
    }
    ((cx - half_w, cx + half_w), (cy - half_h, cy + half_h))
}

/// The bounding box of the finite points (`(0, 0)` when there are none).
fn bounds(points: impl Iterator<Item = (f64, f64)>) -> ((f64, f64), (f64, f64)) {
    let mut x = (f64::INFINITY, f64::NEG_INFINITY);
    let mut y = x;
    for (a, b) in points.filter(|(a, b)| a.is_finite() && b.is_finite()) {
        x = (x.0.min(a), x.1.max(a));
        y = (y.0.min(b), y.1.max(b));
    }
    if x.0 > x.1 {
        ((0.0, 0.0), (0.0, 0.0))
    } else {
        (x, y)
    }
}

/// A range around `[lo, hi]` with 5% room, never empty.
fn padded(lo: f64, hi: f64) -> (f64, f64) {
    if !(lo <= hi) {
        return (-1.0, 1.0);
    }
    let span = hi - lo;
    if span > 0.0 && span.is_finite() {
        (lo - 0.05 * span, hi + 0.05 * span)
    } else {
        let r = lo.abs().max(hi.abs());
        let r = if r > 0.0 && r.is_finite() {
            0.1 * r
        } else {
            1.0
        };
        (lo - r, hi + r)
    }
}

/// A drawing error as a [`PlotError`].
fn draw<E: std::error::Error + Send + Sync>(e: DrawingAreaErrorKind<E>) -> PlotError {
    PlotError::Draw(e.to_string())
}
