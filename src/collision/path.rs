//! A path check that cannot miss a contact between samples: conservative
//! advancement along the joint trajectory.
//!
//! **What is certified.** The robot executes an interpolation of the
//! sampled reference; the check certifies the cubic Hermite interpolant of
//! `(q, q')` on every sample interval (what servo interpolators do), which
//! passes exactly through every sample. Between two checked instants no
//! point of a body can move farther than the bound below, so a step shorter
//! than the clearance cannot reach an obstacle.
//!
//! **The bound.** A point of a body in chain frame `f` moves at most
//! `sum_{j < f} L_j |q_j'|` (`L_j`: the joint offsets from joint `j` to the
//! body's frame plus the body's radius about that frame; 1 for a prismatic
//! joint), so over `[t_a, t_b]` it moves at most `sum_j L_j V_j(t_a, t_b)`
//! with `V_j` the total variation of `q_j`, computed exactly for the cubic
//! pieces (and summed in prefix sums over whole intervals). For a pair of
//! bodies only the joints between them count.
//!
//! **The advance.** For each body against the scene and each
//! self-collision pair: measure the exact clearance `d` (parry's distance
//! query after a BVH best-first search), step to the latest time at which
//! the bound stays within [`ADVANCE_FRACTION`](crate::tolerances::ADVANCE_FRACTION)
//! times `d - padding`, repeat. A clearance at or below `padding +`
//! [`CONTACT_DISTANCE`](crate::tolerances::CONTACT_DISTANCE) is a contact;
//! the time reported is the first checked instant at which it holds, and
//! the path is certified clear of contact before it.
//!
//! Bodies that no chain joint moves (frame 0: the base, a pedestal) are not
//! checked against the scene: they cannot move, so a scene that touches
//! them (a robot bolted to a table) is not a contact of the path.

use super::error::CollisionError;
use super::model::CollisionModel;
use super::scene::Scene;
use crate::robot::motion::JointTrajectory;
use crate::robot::{Chain, Kinematics};
use crate::tolerances;
use parry3d_f64::math::Pose;

/// Options of [`check_path`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathCheckOptions {
    /// Anything closer than this (m) is a contact.
    pub padding: f64,
    /// Check self-collision pairs as well as the scene.
    pub self_collision: bool,
    /// See [`tolerances::ADVANCE_FRACTION`].
    pub advance_fraction: f64,
}

impl Default for PathCheckOptions {
    fn default() -> Self {
        PathCheckOptions {
            padding: 0.0,
            self_collision: true,
            advance_fraction: tolerances::ADVANCE_FRACTION,
        }
    }
}

/// What a body was measured against.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Other {
    /// A scene obstacle, by name.
    Obstacle(String),
    /// Another link of the robot.
    Link(String),
}

impl Other {
    /// The obstacle's or link's name.
    pub fn name(&self) -> &str {
        match self {
            Other::Obstacle(n) | Other::Link(n) => n,
        }
    }

    /// `"obstacle"` or `"link"`.
    pub fn kind(&self) -> &'static str {
        match self {
            Other::Obstacle(_) => "obstacle",
            Other::Link(_) => "link",
        }
    }
}

/// The first contact along a path.
#[derive(Debug, Clone, PartialEq)]
pub struct Contact {
    /// Time (s): the path is certified clear before it.
    pub t: f64,
    /// The robot link.
    pub link: String,
    /// What it touches.
    pub with: Other,
    /// How far the pair intrudes into the padding (m): `padding -
    /// distance` while apart, `padding +` penetration depth when the shapes
    /// overlap; the largest over the contact instant and the samples that
    /// follow while the contact lasts.
    pub depth: f64,
}

/// The smallest clearance found along a path.
#[derive(Debug, Clone, PartialEq)]
pub struct Clearance {
    /// Smallest exact distance at a checked instant (m).
    pub min: f64,
    /// Its time (s).
    pub t: f64,
    /// The link.
    pub link: String,
    /// The nearest obstacle or link.
    pub with: Other,
    /// Certified lower bound on the distance over the whole path (m), from
    /// the advancement's steps (see [`tolerances::ADVANCE_FRACTION`]).
    pub lower_bound: f64,
}

/// The outcome of a path check.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum PathStatus {
    /// No contact anywhere on the path.
    Clear,
    /// A contact: see [`PathReport::first_contact`].
    Contact,
}

impl PathStatus {
    /// `"clear"` or `"contact"`.
    pub fn name(self) -> &'static str {
        match self {
            PathStatus::Clear => "clear",
            PathStatus::Contact => "contact",
        }
    }
}

/// The result of [`check_path`].
#[derive(Debug, Clone, PartialEq)]
pub struct PathReport {
    /// Clear or in contact.
    pub status: PathStatus,
    /// The earliest contact, if any.
    pub first_contact: Option<Contact>,
    /// The smallest clearance at the checked instants (up to the first
    /// contact); `None` when nothing was checked (no scene, no pairs).
    pub clearance: Option<Clearance>,
    /// Exact distance evaluations made.
    pub queries: usize,
}

impl PathReport {
    /// `true` when the path is clear.
    pub fn is_clear(&self) -> bool {
        self.status == PathStatus::Clear
    }
}

/// The cubic Hermite interpolant of a joint trajectory, with prefix sums of
/// each joint's total variation.
pub struct HermitePath<'a> {
    t: &'a [f64],
    q: &'a [f64],
    qd: &'a [f64],
    n: usize,
    /// `cum[i * n + j]`: total variation of joint `j` over `[t_0, t_i]`.
    cum: Vec<f64>,
    /// `monotone[i * n + j]`: joint `j` keeps its direction on interval `i`.
    monotone: Vec<bool>,
}

impl<'a> HermitePath<'a> {
    /// The interpolant of `traj`; fails if it has no samples, times that do
    /// not increase, or non-finite values.
    pub fn new(traj: &'a JointTrajectory) -> Result<HermitePath<'a>, CollisionError> {
        let n = traj.dof();
        if traj.is_empty() || traj.q.len() != traj.len() * n || traj.qd.len() != traj.len() * n {
            return Err(CollisionError::Trajectory(
                "no samples, or sizes that do not match".into(),
            ));
        }
        if let Some(i) = traj.times.windows(2).position(|w| !(w[1] > w[0])) {
            return Err(CollisionError::Trajectory(format!(
                "time {} does not increase",
                i + 1
            )));
        }
        if !traj
            .times
            .iter()
            .chain(&traj.q)
            .chain(&traj.qd)
            .all(|v| v.is_finite())
        {
            return Err(CollisionError::Trajectory("non-finite value".into()));
        }
        let mut path = HermitePath {
            t: &traj.times,
            q: &traj.q,
            qd: &traj.qd,
            n,
            cum: vec![0.0; traj.len() * n],
            monotone: vec![false; traj.len() * n],
        };
        for i in 0..traj.len() - 1 {
            for j in 0..n {
                let monotone = path.is_monotone(i, j);
                path.monotone[i * n + j] = monotone;
                let v = if monotone {
                    (path.q[(i + 1) * n + j] - path.q[i * n + j]).abs()
                } else {
                    path.variation(i, j, 0.0, 1.0)
                };
                path.cum[(i + 1) * n + j] = path.cum[i * n + j] + v;
            }
        }
        Ok(path)
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// `true` if there are no samples (never, once built).
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// Time at `s` in `[0, 1]` of interval `i`.
    #[inline]
    pub fn time(&self, i: usize, s: f64) -> f64 {
        if i + 1 >= self.t.len() {
            return self.t[self.t.len() - 1];
        }
        self.t[i] + s * (self.t[i + 1] - self.t[i])
    }

    /// The cubic `a + b s + c s^2 + d s^3` of joint `j` on interval `i`.
    #[inline]
    fn cubic(&self, i: usize, j: usize) -> [f64; 4] {
        let n = self.n;
        let h = self.t[i + 1] - self.t[i];
        let (q0, q1) = (self.q[i * n + j], self.q[(i + 1) * n + j]);
        let (m0, m1) = (h * self.qd[i * n + j], h * self.qd[(i + 1) * n + j]);
        [
            q0,
            m0,
            3.0 * (q1 - q0) - 2.0 * m0 - m1,
            2.0 * (q0 - q1) + m0 + m1,
        ]
    }

    /// Joint positions at `s` of interval `i` into `out`.
    pub fn positions_into(&self, i: usize, s: f64, out: &mut [f64]) {
        if i + 1 >= self.t.len() {
            out.copy_from_slice(&self.q[i * self.n..(i + 1) * self.n]);
            return;
        }
        for (j, o) in out.iter_mut().enumerate() {
            let [a, b, c, d] = self.cubic(i, j);
            *o = a + s * (b + s * (c + s * d));
        }
    }

    /// `true` when joint `j`'s rate keeps its sign on interval `i` (decided
    /// from the rate at both ends and at the quadratic's vertex): its
    /// variation there is then a difference of two positions.
    #[inline]
    fn is_monotone(&self, i: usize, j: usize) -> bool {
        let [_, b, c, d] = self.cubic(i, j);
        // q_s = b + 2 c s + 3 d s^2.
        let (qa, qb) = (3.0 * d, 2.0 * c);
        let end = b + qb + qa;
        if b * end < 0.0 {
            return false;
        }
        let vertex = if qa != 0.0 { -qb / (2.0 * qa) } else { -1.0 };
        !(vertex > 0.0 && vertex < 1.0) || (b + vertex * (qb + vertex * qa)) * (b + end) >= 0.0
    }

    /// Total variation of joint `j` on interval `i` between `s0 <= s1`.
    fn variation(&self, i: usize, j: usize, s0: f64, s1: f64) -> f64 {
        let [a, b, c, d] = self.cubic(i, j);
        let f = |s: f64| a + s * (b + s * (c + s * d));
        if self.monotone.get(i * self.n + j).copied().unwrap_or(false) {
            return (f(s1) - f(s0)).abs();
        }
        // Roots of q_s = b + 2 c s + 3 d s^2 inside (s0, s1).
        let mut cuts = [s0, s1, s1, s1];
        let mut k = 1;
        let (qa, qb, qc) = (3.0 * d, 2.0 * c, b);
        let mut push = |r: f64| {
            if r > s0 && r < s1 {
                cuts[k] = r;
                k += 1;
            }
        };
        if qa.abs() <= 1e-300 {
            if qb != 0.0 {
                push(-qc / qb);
            }
        } else {
            let disc = qb * qb - 4.0 * qa * qc;
            if disc > 0.0 {
                let sq = disc.sqrt();
                let t = -0.5 * (qb + qb.signum() * sq);
                let (r1, r2) = (t / qa, if t != 0.0 { qc / t } else { -qb / qa });
                let (lo, hi) = if r1 < r2 { (r1, r2) } else { (r2, r1) };
                push(lo);
                push(hi);
            }
        }
        cuts[k] = s1;
        let mut total = 0.0;
        let mut prev = f(cuts[0]);
        for &c in &cuts[1..=k] {
            let v = f(c);
            total += (v - prev).abs();
            prev = v;
        }
        total
    }

    /// `sum_j coef_j V_j` over `[s, u]` of interval `i`.
    fn bound_within(&self, coef: &[(usize, f64)], i: usize, s: f64, u: f64) -> f64 {
        coef.iter()
            .map(|&(j, c)| c * self.variation(i, j, s, u))
            .sum()
    }

    /// `sum_j coef_j V_j` from the start of interval `k0` to that of `k`.
    fn bound_between(&self, coef: &[(usize, f64)], k0: usize, k: usize) -> f64 {
        let n = self.n;
        coef.iter()
            .map(|&(j, c)| c * (self.cum[k * n + j] - self.cum[k0 * n + j]))
            .sum()
    }

    /// The latest `(k, u)` after `(i, s)` with `bound <= budget`, or `None`
    /// when the whole rest of the path fits.
    fn advance(
        &self,
        coef: &[(usize, f64)],
        i: usize,
        s: f64,
        budget: f64,
    ) -> Option<(usize, f64)> {
        let last = self.len() - 1;
        if i >= last {
            return None;
        }
        // The rest of interval i, then whole intervals up to boundary k.
        let head = self.bound_within(coef, i, s, 1.0);
        if head > budget {
            let u = self.bisect(|u| self.bound_within(coef, i, s, u) <= budget, s);
            return Some((i, u));
        }
        if head + self.bound_between(coef, i + 1, last) <= budget {
            return None;
        }
        let (mut lo, mut hi) = (i + 1, last);
        while hi - lo > 1 {
            let mid = (lo + hi) / 2;
            if head + self.bound_between(coef, i + 1, mid) <= budget {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let rest = budget - head - self.bound_between(coef, i + 1, lo);
        let u = self.bisect(|u| self.bound_within(coef, lo, 0.0, u) <= rest, 0.0);
        Some((lo, u))
    }

    /// The largest `u` in `[from, 1]` with `fits(u)`, given `fits(from)`.
    fn bisect(&self, fits: impl Fn(f64) -> bool, from: f64) -> f64 {
        let (mut lo, mut hi) = (from, 1.0);
        // To 1e-9 of the interval, or to the last bit when the step is
        // smaller than that (close to a contact).
        for _ in 0..64 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi || (hi - lo < 1e-9 && lo > from) {
                break;
            }
            if fits(mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        lo
    }
}

/// What one advancement measures: a body against the scene, or a pair.
#[derive(Debug, Clone, Copy)]
enum Target {
    Scene,
    Body(usize),
}

struct Group {
    body: usize,
    target: Target,
    /// (joint, lever) for the joints that move `body` relative to the target.
    coef: Vec<(usize, f64)>,
}

/// Reusable buffers for distance evaluations.
struct Scratch {
    k: Kinematics,
    q: Vec<f64>,
    a: Vec<Pose>,
    b: Vec<Pose>,
}

/// The nearest thing to one group's body at the configuration in `k`:
/// `(distance, what)`.
fn measure(
    model: &CollisionModel,
    scene: &Scene,
    g: &Group,
    sc: &mut Scratch,
) -> Option<(f64, Other)> {
    model.part_poses(&sc.k, g.body, &mut sc.a);
    match g.target {
        Target::Scene => {
            let aabb = model.aabb(g.body, &sc.a);
            scene
                .closest(&model.bodies()[g.body].parts, &sc.a, &aabb)
                .map(|(d, i)| (d, Other::Obstacle(scene.obstacles()[i].name.clone())))
        }
        Target::Body(o) => {
            model.part_poses(&sc.k, o, &mut sc.b);
            let d = model.pair_distance(g.body, &sc.a, o, &sc.b);
            Some((d, Other::Link(model.bodies()[o].link.clone())))
        }
    }
}

/// Intrusion into the padding of one group's body and `with` at the
/// configuration in `k`.
fn intrusion(
    model: &CollisionModel,
    scene: &Scene,
    g: &Group,
    with: &Other,
    padding: f64,
    sc: &mut Scratch,
) -> f64 {
    model.part_poses(&sc.k, g.body, &mut sc.a);
    let (distance, depth) = match g.target {
        Target::Scene => {
            let Some(i) = scene.obstacles().iter().position(|o| o.name == with.name()) else {
                return 0.0;
            };
            let parts = &model.bodies()[g.body].parts;
            let d = parts
                .iter()
                .zip(&sc.a)
                .map(|(p, pose)| scene.distance_to(i, pose, &p.shape))
                .fold(f64::INFINITY, f64::min);
            let depth = parts
                .iter()
                .zip(&sc.a)
                .map(|(p, pose)| scene.depth_in(i, pose, &p.shape))
                .fold(0.0, f64::max);
            (d, depth)
        }
        Target::Body(o) => {
            model.part_poses(&sc.k, o, &mut sc.b);
            (
                model.pair_distance(g.body, &sc.a, o, &sc.b),
                model.pair_depth(g.body, &sc.a, o, &sc.b),
            )
        }
    };
    if distance > 0.0 {
        padding - distance
    } else {
        padding + depth
    }
}

/// Checks the path of `traj` (joint trajectory of `chain`) against `scene`
/// and, unless disabled, the model's self-collision pairs.
pub fn check_path(
    model: &CollisionModel,
    scene: &Scene,
    chain: &Chain,
    traj: &JointTrajectory,
    options: &PathCheckOptions,
) -> Result<PathReport, CollisionError> {
    if !(options.padding >= 0.0 && options.padding.is_finite()) {
        return Err(CollisionError::InvalidValue {
            field: "padding",
            value: options.padding,
        });
    }
    let f = options.advance_fraction;
    if !(f > 0.0 && f <= 1.0) {
        return Err(CollisionError::InvalidValue {
            field: "advance_fraction",
            value: f,
        });
    }
    if traj.dof() != chain.dof() {
        return Err(CollisionError::Trajectory(format!(
            "{} joints, the chain has {}",
            traj.dof(),
            chain.dof()
        )));
    }
    let path = HermitePath::new(traj)?;
    let groups = groups(model, scene, options.self_collision);
    let mut sc = Scratch {
        k: chain.kinematics(),
        q: vec![0.0; chain.dof()],
        a: Vec::new(),
        b: Vec::new(),
    };
    let mut queries = 0;
    let mut first: Option<(f64, usize, usize, f64, Other)> = None; // (t, group, i, s, with)
    let mut clearance: Option<Clearance> = None;
    let mut lower_all = f64::INFINITY;
    for (gi, g) in groups.iter().enumerate() {
        let (mut i, mut s) = (0usize, 0.0f64);
        let mut lower = f64::INFINITY;
        for step in 0.. {
            if step == tolerances::MAX_ADVANCE_STEPS {
                return Err(CollisionError::NoProgress {
                    t: path.time(i, s),
                    link: model.bodies()[g.body].link.clone(),
                });
            }
            let t = path.time(i, s);
            if first.as_ref().is_some_and(|c| t >= c.0) {
                break;
            }
            path.positions_into(i, s, &mut sc.q);
            chain.kinematics_into(&sc.q, &mut sc.k);
            let Some((d, with)) = measure(model, scene, g, &mut sc) else {
                break;
            };
            queries += 1;
            if clearance.as_ref().is_none_or(|c| d < c.min) {
                clearance = Some(Clearance {
                    min: d,
                    t,
                    link: model.bodies()[g.body].link.clone(),
                    with: with.clone(),
                    lower_bound: 0.0,
                });
            }
            let free = d - options.padding;
            if free <= tolerances::CONTACT_DISTANCE {
                first = Some((t, gi, i, s, with));
                lower = lower.min(d);
                break;
            }
            let budget = f * free;
            lower = lower.min(d - budget);
            match path.advance(&g.coef, i, s, budget) {
                None => break,
                Some((k, u)) => {
                    if (k, u) == (i, s) {
                        return Err(CollisionError::NoProgress {
                            t,
                            link: model.bodies()[g.body].link.clone(),
                        });
                    }
                    (i, s) = (k, u);
                }
            }
        }
        lower_all = lower_all.min(lower);
    }
    let first_contact = first.map(|(t, gi, i, s, with)| {
        let g = &groups[gi];
        let mut depth: f64 = f64::NEG_INFINITY;
        // The contact instant, then the samples after it while it lasts.
        let at = |sc: &mut Scratch, i: usize, s: f64| {
            path.positions_into(i, s, &mut sc.q);
            chain.kinematics_into(&sc.q, &mut sc.k);
            intrusion(model, scene, g, &with, options.padding, sc)
        };
        depth = depth.max(at(&mut sc, i, s));
        for k in i + 1..path.len() {
            let e = at(&mut sc, k, 0.0);
            if e < 0.0 {
                break;
            }
            depth = depth.max(e);
        }
        Contact {
            t,
            link: model.bodies()[g.body].link.clone(),
            with,
            depth: depth.max(0.0),
        }
    });
    if let Some(c) = clearance.as_mut() {
        c.lower_bound = lower_all.max(0.0).min(c.min);
    }
    Ok(PathReport {
        status: if first_contact.is_some() {
            PathStatus::Contact
        } else {
            PathStatus::Clear
        },
        first_contact,
        clearance,
        queries,
    })
}

/// The advancement groups: every moving body against the scene, then the
/// self-collision pairs.
fn groups(model: &CollisionModel, scene: &Scene, self_collision: bool) -> Vec<Group> {
    let bodies = model.bodies();
    let coef = |body: usize, from: usize| -> Vec<(usize, f64)> {
        let b = &bodies[body];
        (from..b.frame)
            .map(|j| {
                let l = if model.is_prismatic(j) {
                    1.0
                } else {
                    model.lever(j, b.frame, b.radius)
                };
                (j, l)
            })
            .collect()
    };
    let mut out = Vec::new();
    if !scene.is_empty() {
        for (i, b) in bodies.iter().enumerate() {
            if b.frame > 0 {
                out.push(Group {
                    body: i,
                    target: Target::Scene,
                    coef: coef(i, 0),
                });
            }
        }
    }
    if self_collision {
        for &(a, b) in model.pairs() {
            let (a, b) = if bodies[a].frame < bodies[b].frame {
                (a, b)
            } else {
                (b, a)
            };
            out.push(Group {
                body: b,
                target: Target::Body(a),
                coef: coef(b, bodies[a].frame),
            });
        }
    }
    out
}

/// The smallest clearance at one configuration (already in `k`): every
/// moving body against the scene and, if asked, every self-collision pair.
/// `None` when there is nothing to measure.
pub fn configuration_clearance(
    model: &CollisionModel,
    scene: &Scene,
    k: &Kinematics,
    self_collision: bool,
) -> Option<(f64, String, Other)> {
    let groups = groups(model, scene, self_collision);
    let mut sc = Scratch {
        k: k.clone(),
        q: Vec::new(),
        a: Vec::new(),
        b: Vec::new(),
    };
    nearest(model, scene, &groups, &mut sc)
        .map(|(d, b, with)| (d, model.bodies()[b].link.clone(), with))
}

/// The nearest group at the configuration in `sc.k`: `(distance, body, what)`.
fn nearest(
    model: &CollisionModel,
    scene: &Scene,
    groups: &[Group],
    sc: &mut Scratch,
) -> Option<(f64, usize, Other)> {
    let mut best: Option<(f64, usize, Other)> = None;
    for g in groups {
        if let Some((d, with)) = measure(model, scene, g, sc) {
            if best.as_ref().is_none_or(|b| d < b.0) {
                best = Some((d, g.body, with));
            }
        }
    }
    best
}

/// The smallest clearance at samples of `trajectory`, as
/// [`configuration_clearance`] measures it: `(t, distance)` at every
/// `stride`-th sample and the last, with `stride` the smallest that keeps
/// the count at most `max_points` (at least 2). Empty when there is nothing
/// to measure. For plots: between samples only [`check_path`] bounds it.
pub fn clearance_profile(
    model: &CollisionModel,
    scene: &Scene,
    chain: &Chain,
    trajectory: &JointTrajectory,
    self_collision: bool,
    max_points: usize,
) -> Vec<(f64, f64)> {
    let n = trajectory.len();
    if n == 0 {
        return Vec::new();
    }
    let stride = n.div_ceil(max_points.max(2) - 1).max(1);
    let groups = groups(model, scene, self_collision);
    let mut sc = Scratch {
        k: chain.kinematics(),
        q: Vec::new(),
        a: Vec::new(),
        b: Vec::new(),
    };
    let mut out = Vec::with_capacity(n / stride + 2);
    let picks = (0..n)
        .step_by(stride)
        .chain(((n - 1) % stride != 0).then_some(n - 1));
    for i in picks {
        chain.kinematics_into(trajectory.q_at(i), &mut sc.k);
        match nearest(model, scene, &groups, &mut sc) {
            Some((d, _, _)) => out.push((trajectory.times[i], d)),
            None => return Vec::new(),
        }
    }
    out
}
