//! One stage of the reachability analysis: a convex set in the plane of
//! `(u, x)` (`u = s''` over the stage, `x = s'^2` at its start) cut out by
//! half-planes `a u + b x <= c` and second-order cones `|A u + B x| <= r`,
//! and the two questions the passes ask of it: the largest `x` in the set
//! (backward pass) and, for a given `x`, the interval of `u` (forward pass).
//!
//! Two solvers answer the first question. [`Stage::max_x`] is closed form:
//! when every cone is degenerate (`A` parallel to `B`, as on a straight tip
//! path, where the cone is a strip and becomes two half-planes), the set is
//! a polygon and its projection onto `x` is exact Fourier-Motzkin
//! elimination, every pair of a lower and an upper bound on `u`; otherwise
//! the projection `{x : u-interval non-empty}` is an interval containing 0
//! (`(u, x) = (0, 0)` is in every stage's set), found by bisection to the
//! last bit on the forward pass's interval test. [`Stage::max_x_conic`]
//! hands the same set to Clarabel as a two-variable SOCP: the reference the
//! tests hold the closed form to, and an option of the re-timing. The
//! closed form is why it is the default: on a stage of six joints at both
//! ends (the benchmark `timing`) it takes 0.45 us without cones and 5 us
//! with two (bisection), against 130 us for Clarabel.

use crate::tolerances;
use nalgebra::Vector3;

/// What a constraint of a stage stands for, to report which one binds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Constraint {
    /// A joint's velocity limit (joint index).
    JointVelocity(usize),
    /// A joint's acceleration limit (joint index).
    JointAcceleration(usize),
    /// The Cartesian bound `|x''| <= rbar` on the tip.
    TipAcceleration,
    /// The stage's end must stay in the next stage's controllable set: the
    /// motion slows for a constraint further on.
    Ahead,
    /// `s'^2 >= 0`, or nothing at all (coasting: no constraint is active).
    Free,
}

impl Constraint {
    /// A short name: `joint_velocity`, `joint_acceleration`,
    /// `tip_acceleration`, `ahead`, `free`.
    pub fn kind(self) -> &'static str {
        match self {
            Constraint::JointVelocity(_) => "joint_velocity",
            Constraint::JointAcceleration(_) => "joint_acceleration",
            Constraint::TipAcceleration => "tip_acceleration",
            Constraint::Ahead => "ahead",
            Constraint::Free => "free",
        }
    }

    /// The joint index, for a joint limit.
    pub fn joint(self) -> Option<usize> {
        match self {
            Constraint::JointVelocity(j) | Constraint::JointAcceleration(j) => Some(j),
            _ => None,
        }
    }
}

/// A half-plane `a u + b x <= c`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Row {
    /// Coefficient of `u`.
    pub a: f64,
    /// Coefficient of `x`.
    pub b: f64,
    /// Right-hand side.
    pub c: f64,
    /// What it stands for.
    pub tag: Constraint,
}

/// A cone `|A u + B x| <= r`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cone {
    /// Coefficient of `u`.
    pub a: Vector3<f64>,
    /// Coefficient of `x`.
    pub b: Vector3<f64>,
    /// Radius.
    pub r: f64,
    /// What it stands for.
    pub tag: Constraint,
}

/// The interval of `u` at one `x`, with the constraints at its ends.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    /// Smallest `u`.
    pub lo: f64,
    /// Largest `u`.
    pub hi: f64,
    /// The constraint that sets `lo`.
    pub lo_tag: Constraint,
    /// The constraint that sets `hi`.
    pub hi_tag: Constraint,
}

impl Interval {
    /// `true` when `lo <= hi` to rounding of the two.
    pub fn is_nonempty(&self) -> bool {
        let slack = tolerances::STAGE_EMPTY * self.lo.abs().max(self.hi.abs());
        self.lo < f64::INFINITY
            && self.hi > f64::NEG_INFINITY
            && self.lo <= self.hi + if slack.is_finite() { slack } else { 0.0 }
    }
}

/// A stage's constraints (buffers reused from stage to stage).
#[derive(Debug, Clone, Default)]
pub struct Stage {
    /// The half-planes.
    pub rows: Vec<Row>,
    /// The cones that are not degenerate.
    pub cones: Vec<Cone>,
}

impl Stage {
    /// Empties the stage for reuse.
    pub fn clear(&mut self) {
        self.rows.clear();
        self.cones.clear();
    }

    /// Adds `a u + b x <= c`; an infinite `c` adds nothing.
    pub fn row(&mut self, a: f64, b: f64, c: f64, tag: Constraint) {
        if c < f64::INFINITY {
            self.rows.push(Row { a, b, c, tag });
        }
    }

    /// Adds `|a u + b x| <= c` for scalars (two half-planes).
    pub fn strip(&mut self, a: f64, b: f64, c: f64, tag: Constraint) {
        self.row(a, b, c, tag);
        self.row(-a, -b, c, tag);
    }

    /// Adds `|A u + B x| <= r`, as two half-planes when `A` and `B` are
    /// parallel to within [`tolerances::CONE_PARALLEL`] (the cone is then
    /// a strip; the part of `B` across `A` that is dropped changes the norm
    /// by a relative `CONE_PARALLEL^2 / 2`); an infinite `r` adds nothing.
    pub fn cone(&mut self, a: Vector3<f64>, b: Vector3<f64>, r: f64, tag: Constraint) {
        if r == f64::INFINITY {
            return;
        }
        let (na, nb) = (a.norm(), b.norm());
        if na == 0.0 {
            self.strip(0.0, nb, r, tag);
        } else if nb == 0.0 {
            self.strip(na, 0.0, r, tag);
        } else if a.cross(&b).norm() <= tolerances::CONE_PARALLEL * na * nb {
            // B = lambda A: |A| |u + lambda x| <= r.
            self.strip(na, a.dot(&b) / na, r, tag);
        } else {
            self.cones.push(Cone { a, b, r, tag });
        }
    }

    /// The interval of `u` at `x` (possibly empty: `lo > hi`; `lo` is
    /// `+inf` when a constraint on `x` alone fails).
    pub fn interval(&self, x: f64) -> Interval {
        let mut out = Interval {
            lo: f64::NEG_INFINITY,
            hi: f64::INFINITY,
            lo_tag: Constraint::Free,
            hi_tag: Constraint::Free,
        };
        for r in &self.rows {
            let rhs = r.c - r.b * x;
            if r.a > 0.0 {
                let v = rhs / r.a;
                if v < out.hi {
                    out.hi = v;
                    out.hi_tag = r.tag;
                }
            } else if r.a < 0.0 {
                let v = rhs / r.a;
                if v > out.lo {
                    out.lo = v;
                    out.lo_tag = r.tag;
                }
            } else if rhs < -tolerances::STAGE_EMPTY * r.c.abs().max((r.b * x).abs()) {
                out.lo = f64::INFINITY;
                out.lo_tag = r.tag;
            }
        }
        for c in &self.cones {
            // |A|^2 u^2 + 2 (A.Bx) u + |Bx|^2 - r^2 <= 0.
            let aa = c.a.norm_squared();
            let bx = c.b * x;
            let half = c.a.dot(&bx);
            let centre = -half / aa;
            // Residual norm at the centre: the part of B x across A.
            let across = (bx + c.a * centre).norm();
            if across > c.r {
                out.lo = f64::INFINITY;
                out.lo_tag = c.tag;
                continue;
            }
            let w = ((c.r - across) * (c.r + across)).sqrt() / aa.sqrt();
            if centre + w < out.hi {
                out.hi = centre + w;
                out.hi_tag = c.tag;
            }
            if centre - w > out.lo {
                out.lo = centre - w;
                out.lo_tag = c.tag;
            }
        }
        out
    }

    /// The largest `x >= 0` in the stage's set, with the constraint that
    /// bounds it, or `None` when it is unbounded. Closed form (see the
    /// module's docs). `(0, 0)` must be in the set.
    pub fn max_x(&self) -> Option<(f64, Constraint)> {
        let polygon = self.max_x_polygon();
        if self.cones.is_empty() {
            return polygon;
        }
        let (hi, tag) = polygon.unwrap_or((f64::INFINITY, Constraint::Free));
        // Bisection on [0, top]: the cones bound x (|x| <= r |A| / |A x B|).
        let top = self
            .cones
            .iter()
            .map(|c| c.r * c.a.norm() / c.a.cross(&c.b).norm())
            .fold(hi, f64::min);
        if self.interval(top).is_nonempty() {
            let found = if top == hi {
                tag
            } else {
                binding(self.interval(top))
            };
            return Some((top, found));
        }
        let (mut lo, mut up) = (0.0f64, top);
        for _ in 0..tolerances::STAGE_BISECTION {
            let mid = 0.5 * (lo + up);
            if mid <= lo || mid >= up {
                break;
            }
            if self.interval(mid).is_nonempty() {
                lo = mid;
            } else {
                up = mid;
            }
        }
        Some((lo, binding(self.interval(up))))
    }

    /// The largest `x` allowed by the half-planes alone: Fourier-Motzkin
    /// elimination of `u`. `None` when unbounded.
    fn max_x_polygon(&self) -> Option<(f64, Constraint)> {
        let mut hi = f64::INFINITY;
        let mut tag = Constraint::Free;
        let mut bound = |v: f64, t: Constraint| {
            if v < hi {
                hi = v;
                tag = t;
            }
        };
        for (i, m) in self.rows.iter().enumerate() {
            if m.a == 0.0 {
                if m.b > 0.0 {
                    bound(m.c / m.b, m.tag);
                }
                continue;
            }
            if m.a < 0.0 {
                continue;
            }
            // m bounds u above; pair it with every row that bounds u below:
            // x (a_m b_k - a_k b_m) <= a_m c_k - a_k c_m.
            for (k, l) in self.rows.iter().enumerate() {
                if l.a >= 0.0 || k == i {
                    continue;
                }
                let d = m.a * l.b - l.a * m.b;
                if d > 0.0 {
                    let e = m.a * l.c - l.a * m.c;
                    // The lower bound on u is what pins x: report it unless
                    // it is the next stage's set, whose own cause is there.
                    let t = if l.tag == Constraint::Ahead || l.tag == Constraint::Free {
                        m.tag
                    } else {
                        l.tag
                    };
                    bound(e / d, t);
                }
            }
        }
        (hi < f64::INFINITY).then_some((hi, tag))
    }

    /// [`Stage::max_x`] by Clarabel: maximise `x` over the same set as an
    /// SOCP. `None` when Clarabel does not report it solved.
    pub fn max_x_conic(&self) -> Option<f64> {
        use clarabel::algebra::CscMatrix;
        use clarabel::solver::{
            DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
        };
        let (mut ri, mut ci, mut v, mut b) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        let mut push = |row: usize, col: usize, val: f64| {
            if val != 0.0 {
                ri.push(row);
                ci.push(col);
                v.push(val);
            }
        };
        for (i, r) in self.rows.iter().enumerate() {
            push(i, 0, r.a);
            push(i, 1, r.b);
            b.push(r.c);
        }
        let mut cones = vec![SupportedConeT::NonnegativeConeT(self.rows.len())];
        for c in &self.cones {
            // slack = (r, -(A u + B x)) in the second-order cone.
            let row = b.len();
            b.push(c.r);
            for k in 0..3 {
                push(row + 1 + k, 0, c.a[k]);
                push(row + 1 + k, 1, c.b[k]);
                b.push(0.0);
            }
            cones.push(SupportedConeT::SecondOrderConeT(4));
        }
        let amat = CscMatrix::new_from_triplets(b.len(), 2, ri, ci, v);
        let p = CscMatrix::zeros((2, 2));
        let q = [0.0, -1.0];
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .tol_gap_abs(1e-12)
            .tol_gap_rel(1e-12)
            .tol_feas(1e-12)
            .build()
            .ok()?;
        let mut solver = DefaultSolver::new(&p, &q, &amat, &b, &cones, settings).ok()?;
        solver.solve();
        matches!(
            solver.solution.status,
            SolverStatus::Solved | SolverStatus::AlmostSolved
        )
        .then(|| solver.solution.x[1])
    }
}

/// The constraint that pins an interval shut: its lower end unless that is
/// the next stage's set.
fn binding(i: Interval) -> Constraint {
    match i.lo_tag {
        Constraint::Ahead | Constraint::Free => i.hi_tag,
        t => t,
    }
}
