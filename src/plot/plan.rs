//! The figure of a planned move: seven panels against time.

use super::{draw, padded, PlotError};
use crate::planner::{PlannedPath, Planner, TipSample};
use crate::robot::{ChainJoint, JointTrajectory};
use plotters::coord::Shift;
use plotters::prelude::*;

/// What [`plan_figure`] draws: a planned move's samples and its bounds.
#[derive(Debug, Clone, Copy)]
pub struct PlanPlot<'a> {
    /// The title.
    pub title: &'a str,
    /// The tip's samples (base frame).
    pub tip: &'a [TipSample],
    /// The tip's acceleration bound per leg: `(end time of the leg, bound)`,
    /// in order (a bound far above the samples is named, not drawn).
    pub rbar: &'a [(f64, f64)],
    /// The joint trajectory.
    pub trajectory: &'a JointTrajectory,
    /// The chain's joints, for their limits (same order as the trajectory).
    pub joints: &'a [ChainJoint],
    /// Minimum clearance along the path: `(t, distance)`, in time order
    /// (empty: no clearance panel).
    pub clearance: &'a [(f64, f64)],
    /// The distance under which the path check counts a contact (m).
    pub padding: f64,
}

/// A tip bound above this many times the largest sampled `|a|` is named
/// in the legend rather than drawn (it would flatten the curves).
const OFF_SCALE: f64 = 3.0;

/// Figure size (pixels) of [`plan_figure`], and the widths of the tip's
/// column and the joints' (the joints' key takes the rest).
const PLAN_SIZE: (u32, u32) = (1320, 1320);
const TIP_WIDTH: u32 = 600;
const JOINT_WIDTH: u32 = 560;

/// Colours of the tip's components and of the joints (Tableau 10).
const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// One curve of a panel.
struct Curve {
    label: String,
    color: RGBColor,
    dashed: bool,
    points: Vec<(f64, f64)>,
}

impl Curve {
    fn solid(label: impl Into<String>, color: RGBColor, points: Vec<(f64, f64)>) -> Curve {
        Curve {
            label: label.into(),
            color,
            dashed: false,
            points,
        }
    }

    fn dashed(label: impl Into<String>, color: RGBColor, points: Vec<(f64, f64)>) -> Curve {
        Curve {
            dashed: true,
            ..Curve::solid(label, color, points)
        }
    }
}

/// The figure of a planned move: the tip's position, velocity (with the
/// speed) and acceleration (with its norm and the bound `rbar`) on the
/// left; on the right each joint's position, velocity and acceleration as
/// a share of its limit (`+-1` is the limit; position: `-1` lower, `+1`
/// upper; joints without that limit are left out); below, the clearance
/// along the path with the padding and its smallest value marked.
pub fn plan_figure(p: &PlanPlot) -> Result<String, PlotError> {
    if p.tip.is_empty() || p.trajectory.is_empty() {
        return Err(PlotError::Empty("the plan has no samples"));
    }
    if !(p.padding >= 0.0 && p.padding.is_finite()) {
        return Err(PlotError::InvalidOption {
            field: "padding",
            expected: "a finite distance >= 0 (m)",
            value: p.padding,
        });
    }
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, PLAN_SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(draw)?;
        let body = root.titled(p.title, ("sans-serif", 20)).map_err(draw)?;
        let (_, h) = body.dim_in_pixel();
        let (top, bottom) = body.split_vertically(h * 3 / 4);
        let (left, right) = top.split_horizontally(TIP_WIDTH);
        let (right, key) = right.split_horizontally(JOINT_WIDTH);
        let tip = left.split_evenly((3, 1));
        let joints = right.split_evenly((3, 1));
        tip_panels(&tip, p)?;
        joint_panels(&joints, p)?;
        joint_key(&key, p)?;
        clearance_panel(&bottom, p)?;
        root.present().map_err(draw)?;
    }
    Ok(svg)
}

/// Position, velocity and acceleration of the tip.
fn tip_panels(areas: &[DrawingArea<SVGBackend, Shift>], p: &PlanPlot) -> Result<(), PlotError> {
    let axes = ["x", "y", "z"];
    let component = |f: &dyn Fn(&TipSample) -> nalgebra::Vector3<f64>,
                     i: usize|
     -> Vec<(f64, f64)> { p.tip.iter().map(|s| (s.t, f(s)[i])).collect() };
    let norm = |f: &dyn Fn(&TipSample) -> nalgebra::Vector3<f64>| -> Vec<(f64, f64)> {
        p.tip.iter().map(|s| (s.t, f(s).norm())).collect()
    };
    let position = |s: &TipSample| s.position;
    let velocity = |s: &TipSample| s.velocity;
    let acceleration = |s: &TipSample| s.acceleration;
    let mut curves: Vec<Curve> = (0..3)
        .map(|i| Curve::solid(axes[i], PALETTE[i], component(&position, i)))
        .collect();
    panel(&areas[0], "tip position (base frame)", "m", curves)?;
    curves = (0..3)
        .map(|i| Curve::solid(axes[i], PALETTE[i], component(&velocity, i)))
        .collect();
    curves.push(Curve::solid("speed", BLACK, norm(&velocity)));
    panel(&areas[1], "tip velocity", "m/s", curves)?;
    curves = (0..3)
        .map(|i| Curve::solid(axes[i], PALETTE[i], component(&acceleration, i)))
        .collect();
    curves.push(Curve::solid("|a|", BLACK, norm(&acceleration)));
    let peak = p
        .tip
        .iter()
        .map(|s| s.acceleration.norm())
        .fold(0.0, f64::max);
    let mut bound = Vec::with_capacity(2 * p.rbar.len());
    let mut off_scale = Vec::new();
    let mut start = p.tip[0].t;
    for &(end, rbar) in p.rbar {
        if rbar <= OFF_SCALE * peak.max(f64::MIN_POSITIVE) {
            bound.extend([(start, rbar), (end, rbar)]);
        } else {
            off_scale.push(rbar);
        }
        start = end;
    }
    if !bound.is_empty() {
        curves.push(Curve::dashed("bound", PALETTE[3], bound));
    }
    off_scale.dedup();
    if !off_scale.is_empty() {
        let list: Vec<String> = off_scale.iter().map(|r| format!("{r}")).collect();
        curves.push(Curve::dashed(
            format!("bound {} m/s^2 (off the scale)", list.join(", ")),
            PALETTE[3],
            Vec::new(),
        ));
    }
    panel(&areas[2], "tip acceleration and its bound", "m/s^2", curves)
}

/// Points of the clearance curve in [`planned_figure`].
pub const CLEARANCE_POINTS: usize = 600;

/// A figure of [`planned_figure`] and the clearance profile it draws.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanFigure {
    /// The SVG document.
    pub svg: String,
    /// `(t, distance)` at the samples drawn.
    pub clearance: Vec<(f64, f64)>,
}

/// [`plan_figure`] of a path `planner` planned: each leg's tip bound
/// ([`Leg::tip_bound`](crate::planner::Leg::tip_bound)), the chain's
/// limits, and the clearance at up to [`CLEARANCE_POINTS`] samples
/// ([`Planner::clearance_profile`]).
pub fn planned_figure(
    planner: &Planner,
    path: &PlannedPath,
    padding: f64,
    title: &str,
) -> Result<PlanFigure, PlotError> {
    let mut end = 0.0;
    let rbar: Vec<(f64, f64)> = path
        .legs
        .iter()
        .map(|l| {
            end += l.t_final();
            (end, l.tip_bound())
        })
        .collect();
    let clearance = planner.clearance_profile(&path.trajectory, CLEARANCE_POINTS);
    let svg = plan_figure(&PlanPlot {
        title,
        tip: &path.tip,
        rbar: &rbar,
        trajectory: &path.trajectory,
        joints: planner.chain().joints(),
        clearance: &clearance,
        padding,
    })?;
    Ok(PlanFigure { svg, clearance })
}

/// Sample `i`, joint `j` as a share of its limit (`None`: no limit).
type Share<'a> = dyn Fn(usize, usize) -> Option<f64> + 'a;

/// The joints as shares of their limits.
fn joint_panels(areas: &[DrawingArea<SVGBackend, Shift>], p: &PlanPlot) -> Result<(), PlotError> {
    let traj = p.trajectory;
    let dof = traj.dof().min(p.joints.len());
    let kinds: [(&str, &Share); 3] = [
        ("joint position, share of range", &|i, j| {
            let l = &p.joints[j].limits;
            let half = 0.5 * (l.upper - l.lower);
            (half > 0.0 && half.is_finite())
                .then(|| (traj.q_at(i)[j] - 0.5 * (l.upper + l.lower)) / half)
        }),
        ("joint velocity, share of limit", &|i, j| {
            let v = p.joints[j].limits.velocity;
            (v > 0.0 && v.is_finite()).then(|| traj.qd_at(i)[j] / v)
        }),
        ("joint acceleration, share of limit", &|i, j| {
            let a = p.joints[j].limits.acceleration;
            (a > 0.0 && a.is_finite()).then(|| traj.qdd_at(i)[j] / a)
        }),
    ];
    for (area, (title, share)) in areas.iter().zip(kinds) {
        let mut curves = Vec::new();
        let mut left_out = Vec::new();
        for j in 0..dof {
            let points: Option<Vec<(f64, f64)>> = (0..traj.len())
                .map(|i| share(i, j).map(|s| (traj.times[i], s)))
                .collect();
            match points {
                Some(points) => curves.push(Curve::solid("", PALETTE[j % PALETTE.len()], points)),
                None => left_out.push(p.joints[j].name.as_str()),
            }
        }
        let (t0, t1) = (traj.times[0], traj.times[traj.len() - 1]);
        for level in [-1.0, 1.0] {
            curves.push(Curve::dashed("", BLACK, vec![(t0, level), (t1, level)]));
        }
        let title = if left_out.is_empty() {
            title.to_string()
        } else {
            format!("{title} (no limit: {})", left_out.join(", "))
        };
        panel(area, &title, "share", curves)?;
    }
    Ok(())
}

/// The joints' colours, once for the three joint panels.
fn joint_key(area: &DrawingArea<SVGBackend, Shift>, p: &PlanPlot) -> Result<(), PlotError> {
    let font = ("sans-serif", 12).into_font();
    let mut y = 48;
    let mut entry = |style: ShapeStyle, dashed: bool, text: &str| -> Result<(), PlotError> {
        if dashed {
            for x in [4, 14, 24] {
                area.draw(&PathElement::new(vec![(x, y), (x + 6, y)], style))
                    .map_err(draw)?;
            }
        } else {
            area.draw(&PathElement::new(vec![(4, y), (30, y)], style))
                .map_err(draw)?;
        }
        area.draw(&Text::new(text.to_string(), (36, y - 6), font.clone()))
            .map_err(draw)?;
        y += 20;
        Ok(())
    };
    for (j, joint) in p.joints.iter().enumerate().take(p.trajectory.dof()) {
        entry(
            PALETTE[j % PALETTE.len()].stroke_width(2),
            false,
            &joint.name,
        )?;
    }
    entry(BLACK.stroke_width(1), true, "limit (+-1)")
}

/// The clearance along the path.
fn clearance_panel(area: &DrawingArea<SVGBackend, Shift>, p: &PlanPlot) -> Result<(), PlotError> {
    if p.clearance.is_empty() {
        return Ok(());
    }
    let (t0, t1) = (p.clearance[0].0, p.clearance[p.clearance.len() - 1].0);
    let mut curves = vec![Curve::solid(
        "minimum distance",
        PALETTE[0],
        p.clearance.to_vec(),
    )];
    curves.push(Curve::dashed(
        format!("padding {} m", p.padding),
        PALETTE[3],
        vec![(t0, p.padding), (t1, p.padding)],
    ));
    let min = p
        .clearance
        .iter()
        .copied()
        .filter(|c| c.1.is_finite())
        .min_by(|a, b| a.1.total_cmp(&b.1));
    if let Some(m) = min {
        curves.push(Curve {
            label: format!("closest {:.4} m at t = {:.4} s", m.1, m.0),
            color: PALETTE[3],
            dashed: false,
            points: vec![m],
        });
    }
    panel(
        area,
        "clearance along the path (robot to scene and to itself)",
        "m",
        curves,
    )
}

/// One panel: curves against time, a legend; a curve of one point is a
/// marker.
fn panel(
    area: &DrawingArea<SVGBackend, Shift>,
    title: &str,
    unit: &str,
    curves: Vec<Curve>,
) -> Result<(), PlotError> {
    let finite = curves
        .iter()
        .flat_map(|c| c.points.iter())
        .filter(|(t, v)| t.is_finite() && v.is_finite());
    let (mut t, mut v) = (
        (f64::INFINITY, f64::NEG_INFINITY),
        (f64::INFINITY, f64::NEG_INFINITY),
    );
    for &(a, b) in finite {
        t = (t.0.min(a), t.1.max(a));
        v = (v.0.min(b), v.1.max(b));
    }
    if t.0 > t.1 {
        return Ok(());
    }
    if !(t.1 > t.0) {
        t.1 = t.0 + 1.0;
    }
    let v = padded(v.0, v.1);
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 15))
        .margin(8)
        .x_label_area_size(34)
        .y_label_area_size(64)
        .build_cartesian_2d(t.0..t.1, v.0..v.1)
        .map_err(draw)?;
    chart
        .configure_mesh()
        .x_desc("t (s)")
        .y_desc(unit)
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(draw)?;
    let labelled = curves.iter().any(|c| !c.label.is_empty());
    for c in curves {
        let style = c.color.stroke_width(if c.dashed { 1 } else { 2 });
        let single = c.points.len() == 1;
        let points = c
            .points
            .into_iter()
            .filter(|(t, v)| t.is_finite() && v.is_finite());
        let color = c.color;
        let drawn = if single {
            chart
                .draw_series(points.map(|q| Circle::new(q, 5, color.filled())))
                .map_err(draw)?
        } else if c.dashed {
            chart
                .draw_series(DashedLineSeries::new(points, 6, 4, style))
                .map_err(draw)?
        } else {
            chart
                .draw_series(LineSeries::new(points, style))
                .map_err(draw)?
        };
        if !c.label.is_empty() {
            drawn
                .label(c.label)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], style));
        }
    }
    if !labelled {
        return Ok(());
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(180, 180, 180))
        .label_font(("sans-serif", 12))
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(draw)?;
    Ok(())
}
