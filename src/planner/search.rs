//! The detour search: when the direct move collides, the fastest
//! collision-free path through one or two via points that the search finds
//! within its budget.
//!
//! Every leg is an exact minimum-time solve ([`plan_leg`]) that starts and
//! ends at rest at its via point (the constrained solver with passing
//! velocities has not landed; the report says `stops_at_via`), followed in
//! joint space, checked against the joint limits and the scene, and the
//! legs joined are checked again as one path.
//!
//! Candidates come in a fixed order, so the search is deterministic for a
//! given seed as long as it ends on [`SearchOptions::max_candidates`] rather
//! than on the time budget:
//! 1. one via point around the direct move's first contact: the tip's
//!    position then, pushed away from the obstacle, up, and both, by 1/4,
//!    1/2 and 3/4 of the move's length (at least 0.1 m);
//! 2. two via points: the start and the goal, lifted the same ways;
//! 3. random one- and two-via paths, via points uniform in the ball around
//!    the move's midpoint that reaches the start and goal plus the move's
//!    length (splitmix64 with [`SearchOptions::seed`]).
//!
//! The search guarantees that what it returns is collision-free and within
//! the limits (both checked on the final trajectory); it does not guarantee
//! to find a path when one exists, nor that the path found is the fastest
//! possible.

use super::leg::{plan_leg, LegOutcome, Rbar};
use super::{MoveRequest, PlannedPath, Planner, PlannerError};
use crate::collision::{Other, PathReport};
use crate::error::RobotError;
use crate::rng::SplitMix64;
use crate::robot::motion::{follow, Orientation};
use nalgebra::Vector3;
use std::time::Instant;

/// Options of the detour search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchOptions {
    /// Search when the direct move collides.
    pub enabled: bool,
    /// Time budget (ms).
    pub budget_ms: f64,
    /// Seed of the random candidates.
    pub seed: u64,
    /// Most candidates evaluated.
    pub max_candidates: usize,
}

impl Default for SearchOptions {
    fn default() -> Self {
        SearchOptions {
            enabled: true,
            budget_ms: 1000.0,
            seed: 1,
            max_candidates: 200,
        }
    }
}

/// Progress of a running search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchProgress {
    /// Candidates evaluated so far.
    pub candidates: usize,
    /// Time spent (ms).
    pub elapsed_ms: f64,
    /// Duration of the best path so far (s).
    pub best_t: Option<f64>,
}

/// What the search did.
#[derive(Debug, Clone, PartialEq)]
pub struct SearchReport {
    /// Candidates evaluated.
    pub candidates: usize,
    /// Candidates that were collision-free and within limits.
    pub feasible: usize,
    /// Time spent (ms).
    pub elapsed_ms: f64,
    /// The family of the returned path (`"around_contact"`,
    /// `"lifted_ends"`, `"random"`), `None` when none was found.
    pub found_by: Option<&'static str>,
    /// `true` when the time budget ended the search.
    pub budget_exhausted: bool,
    /// The legs start and end at rest at every via point.
    pub stops_at_via: bool,
}

/// A candidate: its via points and its family.
struct Candidate {
    via: Vec<Vector3<f64>>,
    family: &'static str,
}

/// A unit vector uniform on the sphere.
fn random_direction(rng: &mut SplitMix64) -> Vector3<f64> {
    let z = rng.uniform(-1.0, 1.0);
    let phi = rng.uniform(0.0, std::f64::consts::TAU);
    let r = (1.0 - z * z).max(0.0).sqrt();
    Vector3::new(r * phi.cos(), r * phi.sin(), z)
}

pub(crate) fn search(
    planner: &Planner,
    request: &MoveRequest,
    direct_contact: Option<&PathReport>,
    direct: Option<&PlannedPath>,
    progress: &mut dyn FnMut(&SearchProgress),
) -> Result<(Option<PlannedPath>, SearchReport), PlannerError> {
    let clock = Instant::now();
    let options = request.search;
    let start = planner.chain().fk(&request.q0)?.translation.vector;
    let goal = request.goal;
    let length = (goal - start).norm().max(0.1);
    // Where the direct move touches, and which way is away from it.
    let contact = direct_contact.and_then(|r| r.first_contact.as_ref());
    let anchor = match (contact, direct) {
        (Some(c), Some(p)) => p
            .tip
            .iter()
            .min_by(|a, b| (a.t - c.t).abs().total_cmp(&(b.t - c.t).abs()))
            .map_or(0.5 * (start + goal), |s| s.position),
        _ => 0.5 * (start + goal),
    };
    let away = contact
        .and_then(|c| match &c.with {
            Other::Obstacle(name) => planner.scene().obstacles().iter().find(|o| &o.name == name),
            Other::Link(_) => None,
        })
        .map(|o| match &o.shape {
            crate::collision::ObstacleShape::HalfSpace { normal, .. } => normal.into_inner(),
            _ => anchor - o.pose.translation.vector,
        })
        .and_then(|d| d.try_normalize(1e-12))
        .unwrap_or_else(Vector3::z);
    let up = Vector3::z();
    let dirs: Vec<Vector3<f64>> = [away, up, (away + up).try_normalize(1e-12).unwrap_or(up)]
        .into_iter()
        .fold(Vec::new(), |mut v, d| {
            if !v.iter().any(|e: &Vector3<f64>| (e - d).norm() < 1e-9) {
                v.push(d);
            }
            v
        });
    let mut structured = Vec::new();
    for scale in [0.25, 0.5, 0.75] {
        for d in &dirs {
            structured.push(Candidate {
                via: vec![anchor + d * (scale * length).max(0.1)],
                family: "around_contact",
            });
        }
    }
    for scale in [0.25, 0.5, 0.75] {
        for d in &dirs {
            let lift = d * (scale * length).max(0.1);
            structured.push(Candidate {
                via: vec![start + lift, goal + lift],
                family: "lifted_ends",
            });
        }
    }
    let mut rng = SplitMix64::new(options.seed);
    let centre = 0.5 * (start + goal);
    let radius = 0.5 * (goal - start).norm() + length;
    let mut random = move || {
        let count = 1 + (rng.next_u64() % 2) as usize;
        let via = (0..count)
            .map(|_| {
                let r = radius * rng.uniform(0.0, 1.0).cbrt();
                centre + random_direction(&mut rng) * r
            })
            .collect();
        Candidate {
            via,
            family: "random",
        }
    };
    let mut report = SearchReport {
        candidates: 0,
        feasible: 0,
        elapsed_ms: 0.0,
        found_by: None,
        budget_exhausted: false,
        stops_at_via: true,
    };
    let mut best: Option<PlannedPath> = None;
    let mut structured = structured.into_iter();
    while report.candidates < options.max_candidates {
        let elapsed = clock.elapsed().as_secs_f64() * 1e3;
        if elapsed >= options.budget_ms {
            report.budget_exhausted = true;
            break;
        }
        let candidate = structured.next().unwrap_or_else(&mut random);
        report.candidates += 1;
        let bound = best.as_ref().map_or(f64::INFINITY, PlannedPath::t_final);
        if let Some(path) = evaluate(planner, request, &candidate.via, bound)? {
            report.feasible += 1;
            if path.t_final() < bound {
                report.found_by = Some(candidate.family);
                best = Some(path);
            }
        }
        progress(&SearchProgress {
            candidates: report.candidates,
            elapsed_ms: clock.elapsed().as_secs_f64() * 1e3,
            best_t: best.as_ref().map(PlannedPath::t_final),
        });
    }
    report.elapsed_ms = clock.elapsed().as_secs_f64() * 1e3;
    Ok((best, report))
}

/// Samples per leg of the screening pass.
const SCREEN_SAMPLES: f64 = 100.0;

/// The screening pass: each leg from rest followed coarsely (its joint path
/// does not depend on `rbar`) and checked against the scene. `false` when
/// a leg cannot be followed or touches anything; a leg from a moving start
/// under an automatic bound is not screened (its path depends on the bound
/// still to be found).
fn screen(
    planner: &Planner,
    request: &MoveRequest,
    via: &[Vector3<f64>],
) -> Result<bool, PlannerError> {
    let chain = planner.chain();
    let mut q = request.q0.clone();
    let mut v = request.v0;
    for (k, p) in via.iter().chain(std::iter::once(&request.goal)).enumerate() {
        let r = match request.rbar {
            Rbar::Fixed(r) => r,
            Rbar::Auto | Rbar::AtMost(_) if v == Vector3::zeros() => 1.0,
            Rbar::Auto | Rbar::AtMost(_) => return Ok(true),
        };
        let start = chain.fk(&q)?.translation.vector;
        let plan = crate::solve(&(start - p), &v, r).map_err(RobotError::from)?;
        let rate = SCREEN_SAMPLES / plan.t_final().max(1e-9);
        let orientation = leg_orientation(request.orientation, k == via.len());
        let traj = match follow(chain, &plan, p, &q, orientation, rate) {
            Ok(t) => t,
            Err(RobotError::TrackingLost { .. }) => return Ok(false),
            Err(e) => return Err(e.into()),
        };
        if !planner.check(&traj, request.padding)?.is_clear() {
            return Ok(false);
        }
        q = traj.q_at(traj.len() - 1).to_vec();
        v = Vector3::zeros();
    }
    Ok(true)
}

/// The orientation law of a leg: the requested one on the last leg, held
/// on the others (free stays free).
fn leg_orientation(requested: Orientation, last: bool) -> Orientation {
    match requested {
        Orientation::Free => Orientation::Free,
        o if last => o,
        _ => Orientation::Hold,
    }
}

/// Plans the legs through `via` to the goal; `Some` when the joined path
/// is collision-free, within the limits and faster than `bound` (s).
fn evaluate(
    planner: &Planner,
    request: &MoveRequest,
    via: &[Vector3<f64>],
    bound: f64,
) -> Result<Option<PlannedPath>, PlannerError> {
    if !screen(planner, request, via)? {
        return Ok(None);
    }
    let mut q = request.q0.clone();
    let mut v = request.v0;
    let mut legs = Vec::with_capacity(via.len() + 1);
    let mut total = 0.0;
    for (k, p) in via.iter().chain(std::iter::once(&request.goal)).enumerate() {
        let orientation = leg_orientation(request.orientation, k == via.len());
        let leg = match plan_leg(
            planner.chain(),
            &q,
            &v,
            p,
            orientation,
            request.rbar,
            request.rate_hz,
        )? {
            LegOutcome::Planned(leg) => leg,
            LegOutcome::Unreachable(_) | LegOutcome::NoFeasibleRbar(_) => return Ok(None),
        };
        total += leg.plan.t_final();
        if !leg.limits.ok() || total >= bound {
            return Ok(None);
        }
        q = leg.trajectory.q_at(leg.trajectory.len() - 1).to_vec();
        v = Vector3::zeros();
        legs.push(*leg);
    }
    let path = planner.join(legs, request.padding)?;
    Ok(path.ok().then_some(path))
}
