//! An estimate of the tip's reachable set, from joint-space samples.
//!
//! [`Workspace::estimate`] draws joint configurations uniformly within the
//! limits (splitmix64, seeded), records the tip positions in an occupancy
//! grid, and finds a conservative inner ball: with `d` the distance from a
//! cell's centre to the nearest centre of an empty cell (an exact Euclidean
//! distance transform), the ball of radius `(d - sqrt(k)/2 - 1) h` about that
//! centre (cell size `h`, grid dimension `k`) meets only occupied cells all
//! of whose neighbours are occupied too. Voids thinner than a cell escape
//! any grid, so the largest such ball is then certified by inverse
//! kinematics: random points in it are solved, each failure shrinks the
//! ball to exclude the point (the best centre is chosen again), until a
//! whole round succeeds. The result is the planner's workspace constraint
//! ([`Workspace::contains`]); the tests check it again with fresh points.
//!
//! Random points rarely land in a thin void, so the voids a serial arm has
//! by construction are found by optimisation instead ([`Voids`]): the tip's
//! least distance from the first joint's axis (a cylinder round it is
//! unreachable: 26.85 mm for the classic UR5) and from the shell's centre
//! (the point of the first axis nearest the second). The ball is kept clear
//! of both before it is certified, and the certification's points are
//! concentrated where voids and the boundary are: the ball's points nearest
//! the axis and the shell's centre, 26 points on its surface, points in its
//! outer shell, and uniform points ([`Certification`] says how many of
//! each).
//!
//! A planar chain's tip positions span a plane; the grid is then 2-D in that
//! plane and the inner region is a disc in it.

use super::chain::Chain;
use super::ik::{self, sample_range, IkOptions, IkStatus, Target};
use crate::error::RobotError;
use crate::rng::SplitMix64;
use nalgebra::{Matrix3, SymmetricEigen, Vector3};

/// Options of [`Workspace::estimate`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorkspaceOptions {
    /// Joint-space samples.
    pub samples: usize,
    /// Grid cells along the longest side of the samples' bounding box; 0
    /// (the default) chooses it from the samples ([`auto_resolution`]) so
    /// that the grid is filled wherever the tip reaches.
    pub resolution: usize,
    /// Seed of the sample generator.
    pub seed: u64,
    /// Random points per certification round of the inner ball.
    pub certify_points: usize,
    /// Largest number of certification rounds; when none succeeds (or with
    /// 0 rounds) the ball is not certified and its radius is reported as 0.
    pub certify_rounds: usize,
}

impl Default for WorkspaceOptions {
    fn default() -> Self {
        WorkspaceOptions {
            samples: 1_000_000,
            resolution: 0,
            seed: 1,
            certify_points: 256,
            certify_rounds: 40,
        }
    }
}

/// The voids a serial arm with a revolute first joint has by construction,
/// found by multi-start Levenberg-Marquardt over the joint space (seeded by
/// the samples nearest each void). A local minimum can only overstate a
/// least distance, so excluding these radii is conservative either way.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Voids {
    /// A point of the first joint's axis (base frame).
    pub axis_point: Vector3<f64>,
    /// The first joint's unit axis (base frame).
    pub axis_direction: Vector3<f64>,
    /// The tip's least distance from that axis (m): the cylinder of this
    /// radius round it is unreachable.
    pub axis_radius: f64,
    /// The shell's centre: the point of the first axis nearest the second
    /// joint's axis (the shoulder), or `axis_point` when they are parallel.
    pub shell_center: Vector3<f64>,
    /// The tip's least distance from the shell's centre (m): the ball of
    /// this radius about it is unreachable.
    pub inner_radius: f64,
}

impl Voids {
    /// The largest radius of a ball about `c` that stays out of every void
    /// of positive radius (by [`VOID_MARGIN`] times `scale`); infinite when
    /// the tip reaches both the axis and the shell's centre.
    fn clearance(&self, c: &Vector3<f64>, scale: f64) -> f64 {
        let margin = VOID_MARGIN * scale;
        let mut r = f64::INFINITY;
        if self.axis_radius > margin {
            let off = across(c - self.axis_point, &self.axis_direction);
            r = r.min(off.norm() - self.axis_radius - margin);
        }
        if self.inner_radius > margin {
            r = r.min((c - self.shell_center).norm() - self.inner_radius - margin);
        }
        r
    }
}

/// How the inner ball was certified: points that inverse kinematics
/// reached, by where they were drawn (all in the final ball).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Certification {
    /// The ball's points nearest the voids (the first axis, the shell's
    /// centre) and on its surface in 26 directions.
    pub probes: usize,
    /// Uniform in the ball's outer shell (the outer tenth of its radius).
    pub near_surface: usize,
    /// Uniform in the ball.
    pub uniform: usize,
}

impl Certification {
    /// All points reached.
    pub fn total(&self) -> usize {
        self.probes + self.near_surface + self.uniform
    }
}

/// The estimated workspace of a chain's tip (base frame).
#[derive(Debug, Clone)]
pub struct Workspace {
    /// Samples drawn.
    pub samples: usize,
    /// Smallest corner of the samples' bounding box.
    pub min: Vector3<f64>,
    /// Largest corner of the samples' bounding box.
    pub max: Vector3<f64>,
    /// Largest distance of a sample from the first joint's origin.
    pub max_reach: f64,
    /// Centre of the conservative inner ball.
    pub center: Vector3<f64>,
    /// Radius of the inner ball (0 if the grid has no interior).
    pub radius: f64,
    /// For a planar workspace, the plane's unit normal (the ball is then a
    /// disc in the plane through `center`).
    pub normal: Option<Vector3<f64>>,
    /// Fraction of the samples inside the inner ball.
    pub coverage: f64,
    /// Points of the final ball that inverse kinematics reached (all that
    /// were tried in the last round; 0 when no round succeeded).
    pub certified_points: usize,
    /// Where those points were drawn.
    pub certification: Certification,
    /// The arm's voids by construction (excluded from the ball), when the
    /// first joint is revolute.
    pub voids: Option<Voids>,
    /// Points found unreachable while certifying (each shrank the ball).
    pub unreachable_points: usize,
    /// Grid cell size (m).
    pub cell: f64,
    grid: Grid,
}

#[derive(Debug, Clone)]
struct Grid {
    /// Grid axes (orthonormal rows) and origin of cell (0, 0, 0)'s corner.
    axes: Matrix3<f64>,
    origin: Vector3<f64>,
    dims: [usize; 3],
    occupied: Vec<bool>,
}

impl Grid {
    fn index(&self, c: [usize; 3]) -> usize {
        (c[2] * self.dims[1] + c[1]) * self.dims[0] + c[0]
    }

    /// The cell holding `p`, or `None` outside the grid.
    fn cell_of(&self, p: &Vector3<f64>, h: f64) -> Option<[usize; 3]> {
        let local = self.axes * (p - self.origin);
        let mut c = [0usize; 3];
        for k in 0..3 {
            let f = if self.dims[k] == 1 {
                0.0
            } else {
                (local[k] / h).floor()
            };
            if !(f >= 0.0 && f < self.dims[k] as f64) {
                return None;
            }
            c[k] = f as usize;
        }
        Some(c)
    }

    fn center(&self, c: [usize; 3], h: f64) -> Vector3<f64> {
        let mut local = Vector3::zeros();
        for k in 0..3 {
            if self.dims[k] > 1 {
                local[k] = (c[k] as f64 + 0.5) * h;
            }
        }
        self.origin + self.axes.transpose() * local
    }
}

use crate::tolerances::PLANAR_SPREAD;

/// Most joint-space samples an estimate takes (each holds a 24-byte tip
/// position: 240 MB at the most).
pub const MAX_SAMPLES: usize = 10_000_000;

impl Workspace {
    /// Samples the chain's joint space and builds the estimate (at most
    /// [`MAX_SAMPLES`] samples).
    pub fn estimate(chain: &Chain, options: &WorkspaceOptions) -> Result<Workspace, RobotError> {
        if options.samples > MAX_SAMPLES {
            return Err(RobotError::InvalidValue {
                field: "samples",
                index: 0,
                value: options.samples as f64,
            });
        }
        if options.samples == 0 || (options.resolution < 4 && options.resolution != 0) {
            return Err(RobotError::InvalidValue {
                field: if options.samples == 0 {
                    "samples"
                } else {
                    "resolution"
                },
                index: 0,
                value: options.samples.min(options.resolution) as f64,
            });
        }
        let mut rng = SplitMix64::new(options.seed);
        let mut k = chain.kinematics();
        let mut q = vec![0.0; chain.dof()];
        let ranges: Vec<(f64, f64)> = chain
            .joints()
            .iter()
            .map(|j| sample_range(j.limits, chain.length_scale()))
            .collect();
        let mut points = Vec::with_capacity(options.samples);
        let targets = void_targets(chain);
        let mut seeds: Vec<Seeds> = targets.iter().map(|_| Seeds::default()).collect();
        for _ in 0..options.samples {
            for (v, &(lo, hi)) in q.iter_mut().zip(&ranges) {
                *v = rng.uniform(lo, hi);
            }
            chain.kinematics_into(&q, &mut k);
            let p = k.position();
            for (t, s) in targets.iter().zip(seeds.iter_mut()) {
                s.offer(t.residual(&p).norm_squared(), &q);
            }
            points.push(p);
        }
        let voids = (targets.len() == 2).then(|| {
            let least = |t: &VoidTarget, s: &Seeds| {
                s.best
                    .iter()
                    .map(|(_, q0)| least_distance(chain, t, q0, &ranges))
                    .fold(f64::INFINITY, f64::min)
            };
            Voids {
                axis_point: targets[0].point,
                axis_direction: targets[0].direction.unwrap_or_else(Vector3::z),
                axis_radius: least(&targets[0], &seeds[0]),
                shell_center: targets[1].point,
                inner_radius: least(&targets[1], &seeds[1]),
            }
        });
        let first = if chain.dof() > 0 {
            chain.kinematics_into(&vec![0.0; chain.dof()], &mut k);
            k.origins[0]
        } else {
            Vector3::zeros()
        };
        let n = points.len() as f64;
        let mean = points.iter().sum::<Vector3<f64>>() / n;
        let cov = points
            .iter()
            .map(|p| (p - mean) * (p - mean).transpose())
            .sum::<Matrix3<f64>>()
            / n;
        let eig = SymmetricEigen::new(cov);
        let (imin, imax) = {
            let e = eig.eigenvalues;
            let mut order = [0usize, 1, 2];
            order.sort_by(|&a, &b| e[a].total_cmp(&e[b]));
            (order[0], order[2])
        };
        let planar = eig.eigenvalues[imin] <= PLANAR_SPREAD * PLANAR_SPREAD * eig.eigenvalues[imax];
        let axes = if planar {
            // Rows: two in-plane directions, then the normal.
            let nrm = eig.eigenvectors.column(imin).into_owned();
            let u = eig.eigenvectors.column(imax).into_owned();
            let v = nrm.cross(&u);
            Matrix3::from_rows(&[u.transpose(), v.transpose(), nrm.transpose()])
        } else {
            Matrix3::identity()
        };
        let kdim = if planar { 2 } else { 3 };
        let resolution = match options.resolution {
            0 => auto_resolution(options.samples, kdim),
            r => r,
        };
        let local: Vec<Vector3<f64>> = points.iter().map(|p| axes * p).collect();
        let (mut lmin, lmax) = bounds(&local);
        let extent = (lmax - lmin).max();
        let h = if extent > 0.0 {
            extent / resolution as f64
        } else {
            1.0
        };
        let mut dims = [1usize; 3];
        for d in dims.iter_mut().take(kdim).enumerate() {
            let (i, d) = d;
            *d = (((lmax[i] - lmin[i]) / h).floor() as usize + 1).max(1);
        }
        if planar {
            lmin[2] = local.iter().map(|p| p[2]).sum::<f64>() / n;
        }
        let origin = axes.transpose() * lmin;
        let mut grid = Grid {
            axes,
            origin,
            dims,
            occupied: vec![false; dims[0] * dims[1] * dims[2]],
        };
        for p in &points {
            if let Some(c) = grid.cell_of(p, h) {
                let i = grid.index(c);
                grid.occupied[i] = true;
            }
        }
        // Sub-cell voids (the UR arms cannot bring the flange within
        // d4 - d6 = 3.4 cm of the base axis) hide from any grid, so the
        // ball is certified by inverse kinematics on points in it: the
        // ball's point nearest the first joint's axis (where such voids
        // lie) and 26 points on its surface, then random points; a point
        // that fails shrinks the ball, and the search goes on until a round
        // of points all succeed.
        let mut candidates = cell_balls(&grid, h, kdim);
        if let Some(v) = &voids {
            // Keep every ball clear of the voids (a relative margin for the
            // rounding of the least distances).
            for (c, r) in candidates.iter_mut() {
                *r = r.min(v.clearance(c, chain.length_scale()));
            }
            candidates.retain(|&(_, r)| r > 0.0);
        }
        let normal = planar.then(|| axes.row(2).transpose());
        let mut unreachable = Vec::new();
        let mut certification = Certification::default();
        let (mut center, mut radius) = best_ball(&candidates, &unreachable);
        let ik_options = IkOptions {
            restarts: 20,
            ..IkOptions::default()
        };
        for _round in 0..options.certify_rounds {
            let mut failed = false;
            let mut reached = Certification::default();
            let probes = probe_points(&center, radius, &targets, normal.as_ref());
            let shell: Vec<_> = (0..options.certify_points)
                .map(|_| {
                    let d = random_in_ball(&mut rng, normal.as_ref());
                    // Radially into the outer tenth, keeping the direction.
                    let n = d.norm().max(f64::MIN_POSITIVE);
                    center + d * (radius * (0.9 + 0.1 * n) / n)
                })
                .collect();
            let uniform: Vec<_> = (0..options.certify_points)
                .map(|_| center + random_in_ball(&mut rng, normal.as_ref()) * radius)
                .collect();
            for (kind, p) in probes
                .into_iter()
                .map(|p| (0, p))
                .chain(shell.into_iter().map(|p| (1, p)))
                .chain(uniform.into_iter().map(|p| (2, p)))
            {
                let sol = ik::solve(chain, &Target::Position(p), None, &ik_options)?;
                if sol.status == IkStatus::Converged {
                    match kind {
                        0 => reached.probes += 1,
                        1 => reached.near_surface += 1,
                        _ => reached.uniform += 1,
                    }
                } else {
                    unreachable.push(p);
                    failed = true;
                }
            }
            if !failed {
                certification = reached;
                break;
            }
            (center, radius) = best_ball(&candidates, &unreachable);
        }
        let certified = certification.total();
        if certified == 0 {
            radius = 0.0;
        }
        let inside = points
            .iter()
            .filter(|p| in_ball(p, &center, radius))
            .count();
        let (min, max) = bounds(&points);
        let max_reach = points
            .iter()
            .map(|p| (p - first).norm())
            .fold(0.0, f64::max);
        Ok(Workspace {
            samples: options.samples,
            min,
            max,
            max_reach,
            center,
            radius,
            normal,
            coverage: inside as f64 / n,
            certified_points: certified,
            certification,
            voids,
            unreachable_points: unreachable.len(),
            cell: h,
            grid,
        })
    }

    /// `true` if `p` is in the conservative inner region (the ball, or for a
    /// planar workspace the disc within [`PLANE_TOLERANCE`] of the plane).
    pub fn contains(&self, p: &Vector3<f64>) -> bool {
        if let Some(nrm) = self.normal {
            if !((p - self.center).dot(&nrm).abs() <= PLANE_TOLERANCE) {
                return false;
            }
        }
        in_ball(p, &self.center, self.radius)
    }

    /// `true` if a sample fell in the grid cell of `p` (a coarse, not
    /// conservative, test of reachability).
    pub fn sampled(&self, p: &Vector3<f64>) -> bool {
        if let Some(nrm) = self.normal {
            if !((p - self.center).dot(&nrm).abs() <= PLANE_TOLERANCE) {
                return false;
            }
        }
        self.grid
            .cell_of(p, self.cell)
            .is_some_and(|c| self.grid.occupied[self.grid.index(c)])
    }
}

/// Re-exported from [`crate::tolerances`].
pub use crate::tolerances::PLANE_TOLERANCE;

/// The corners of the bounding box of `points`.
fn bounds(points: &[Vector3<f64>]) -> (Vector3<f64>, Vector3<f64>) {
    points.iter().fold(
        (
            Vector3::repeat(f64::INFINITY),
            Vector3::repeat(f64::NEG_INFINITY),
        ),
        |(lo, hi), p| (lo.inf(p), hi.sup(p)),
    )
}

/// A uniform point in the unit ball (or the unit disc normal to `normal`).
fn random_in_ball(rng: &mut SplitMix64, normal: Option<&Vector3<f64>>) -> Vector3<f64> {
    loop {
        let mut d = Vector3::new(
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
        );
        if let Some(n) = normal {
            d -= n * n.dot(&d);
        }
        if d.norm_squared() < 1.0 {
            return d;
        }
    }
}

fn in_ball(p: &Vector3<f64>, c: &Vector3<f64>, r: f64) -> bool {
    (p - c).norm() < r
}

/// For every occupied cell, its centre and the radius of the largest ball
/// about it that meets only occupied cells with occupied neighbours.
fn cell_balls(grid: &Grid, h: f64, kdim: usize) -> Vec<(Vector3<f64>, f64)> {
    // Pad with one empty cell on each side of the grid's real axes, so the
    // outside counts as empty.
    let mut pd = grid.dims;
    for d in pd.iter_mut().take(kdim) {
        *d += 2;
    }
    let pad = |c: usize, k: usize| if k < kdim { c + 1 } else { c };
    let idx = |c: [usize; 3]| (c[2] * pd[1] + c[1]) * pd[0] + c[0];
    let big = 1e30;
    let mut f = vec![0.0f64; pd[0] * pd[1] * pd[2]];
    for z in 0..grid.dims[2] {
        for y in 0..grid.dims[1] {
            for x in 0..grid.dims[0] {
                if grid.occupied[grid.index([x, y, z])] {
                    f[idx([pad(x, 0), pad(y, 1), pad(z, 2)])] = big;
                }
            }
        }
    }
    // Squared distance transform, one axis at a time.
    for axis in 0..kdim {
        let len = pd[axis];
        let mut line = vec![0.0; len];
        let mut out = vec![0.0; len];
        let others: Vec<usize> = (0..3).filter(|&k| k != axis).collect();
        for a in 0..pd[others[0]] {
            for b in 0..pd[others[1]] {
                let at = |i: usize| {
                    let mut c = [0usize; 3];
                    c[axis] = i;
                    c[others[0]] = a;
                    c[others[1]] = b;
                    idx(c)
                };
                for (i, v) in line.iter_mut().enumerate() {
                    *v = f[at(i)];
                }
                distance_1d(&line, &mut out);
                for (i, v) in out.iter().enumerate() {
                    f[at(i)] = *v;
                }
            }
        }
    }
    let margin = (kdim as f64).sqrt() / 2.0 + 1.0;
    let mut out = Vec::new();
    for z in 0..grid.dims[2] {
        for y in 0..grid.dims[1] {
            for x in 0..grid.dims[0] {
                let d = f[idx([pad(x, 0), pad(y, 1), pad(z, 2)])].sqrt();
                let r = (d - margin) * h;
                if r > 0.0 {
                    out.push((grid.center([x, y, z], h), r));
                }
            }
        }
    }
    out
}

/// The largest ball among `candidates` once each is shrunk to exclude the
/// `unreachable` points; `(centre, 0)` if none is left.
fn best_ball(
    candidates: &[(Vector3<f64>, f64)],
    unreachable: &[Vector3<f64>],
) -> (Vector3<f64>, f64) {
    candidates
        .iter()
        .map(|&(c, r)| {
            let r = unreachable
                .iter()
                .fold(r, |r, f| r.min((f - c).norm() * CERTIFY_SHRINK));
            (c, r)
        })
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap_or((Vector3::zeros(), 0.0))
}

/// Points of the ball (or disc, in the plane of `normal`) where sub-cell
/// voids lie: its point nearest each of `voids` and 26 points on the
/// surface (directions of a cube's faces, edges and corners), each just
/// inside.
fn probe_points(
    center: &Vector3<f64>,
    radius: f64,
    voids: &[VoidTarget],
    normal: Option<&Vector3<f64>>,
) -> Vec<Vector3<f64>> {
    let inside = 0.999 * radius;
    let flat = |d: Vector3<f64>| match normal {
        Some(n) => d - n * n.dot(&d),
        None => d,
    };
    let mut out = Vec::with_capacity(26 + voids.len());
    for v in voids {
        // Towards the void's point nearest the centre.
        let to_void = flat(-v.residual(center));
        let d = to_void.norm();
        if d > 0.0 {
            out.push(center + to_void * (d.min(inside) / d));
        }
    }
    for i in -1i32..=1 {
        for j in -1i32..=1 {
            for k in -1i32..=1 {
                if (i, j, k) == (0, 0, 0) {
                    continue;
                }
                let d = flat(Vector3::new(i as f64, j as f64, k as f64));
                let n = d.norm();
                if n > 1e-9 {
                    out.push(center + d * (inside / n));
                }
            }
        }
    }
    out
}

/// Samples per grid cell of the bounding box that fill the grid where the
/// tip reaches (measured: the Panda's and the classic UR5's inner radius
/// settles once the grid has about this many samples per cell).
pub const SAMPLES_PER_CELL: f64 = 20.0;

/// Largest automatic resolution (cells along the longest side).
pub const MAX_RESOLUTION: usize = 60;

/// The grid resolution for `samples` joint-space samples on a grid of
/// dimension `kdim` (3, or 2 for a planar workspace): `(samples /`
/// [`SAMPLES_PER_CELL`]`)^(1/kdim)` cells along the longest side, 4 to
/// [`MAX_RESOLUTION`].
pub fn auto_resolution(samples: usize, kdim: usize) -> usize {
    let r = (samples as f64 / SAMPLES_PER_CELL).powf(1.0 / kdim as f64);
    (r.floor() as usize).clamp(4, MAX_RESOLUTION)
}

/// Balls keep this far (relative to the chain's length scale) from the
/// voids' surfaces: the rounding of the least distances, with room to spare.
const VOID_MARGIN: f64 = 1e-6;

/// Samples kept per void as starts of the least-distance search.
const VOID_SEEDS: usize = 8;

/// A void's centre: the line `point + t direction`, or the point alone.
struct VoidTarget {
    point: Vector3<f64>,
    direction: Option<Vector3<f64>>,
}

impl VoidTarget {
    /// The tip's offset from the void's centre (across the line for a line).
    fn residual(&self, p: &Vector3<f64>) -> Vector3<f64> {
        let d = p - self.point;
        match &self.direction {
            Some(u) => across(d, u),
            None => d,
        }
    }
}

/// The part of `d` across the unit direction `u`.
fn across(d: Vector3<f64>, u: &Vector3<f64>) -> Vector3<f64> {
    d - u * u.dot(&d)
}

/// The first joint's axis and the shell's centre on it (the point nearest
/// the second joint's axis), both at the first joint's zero; empty unless
/// the first joint is revolute.
fn void_targets(chain: &Chain) -> Vec<VoidTarget> {
    if chain.joints().first().is_none_or(|j| j.is_prismatic()) {
        return Vec::new();
    }
    let mut k = chain.kinematics();
    chain.kinematics_into(&vec![0.0; chain.dof()], &mut k);
    let (a, u) = (k.origins[0], k.axes[0].normalize());
    let center = match chain.joints().get(1) {
        Some(second) if !second.is_prismatic() => {
            let (b, v) = (k.origins[1], k.axes[1].normalize());
            // Closest points of the two lines: the parameter on the first.
            let w = a - b;
            let (uv, uw, vw) = (u.dot(&v), u.dot(&w), v.dot(&w));
            let den = 1.0 - uv * uv;
            if den > 1e-12 {
                a + u * ((uv * vw - uw) / den)
            } else {
                a
            }
        }
        _ => a,
    };
    vec![
        VoidTarget {
            point: a,
            direction: Some(u),
        },
        VoidTarget {
            point: center,
            direction: None,
        },
    ]
}

/// The [`VOID_SEEDS`] configurations with the smallest squared residual.
#[derive(Default)]
struct Seeds {
    best: Vec<(f64, Vec<f64>)>,
}

impl Seeds {
    fn offer(&mut self, f: f64, q: &[f64]) {
        if self.best.len() < VOID_SEEDS {
            self.best.push((f, q.to_vec()));
        } else if let Some(worst) = self
            .best
            .iter_mut()
            .max_by(|a, b| a.0.total_cmp(&b.0))
            .filter(|w| f < w.0)
        {
            worst.0 = f;
            worst.1.copy_from_slice(q);
        }
    }
}

/// The tip's least distance from `target`, by Levenberg-Marquardt on the
/// residual from `q0`, the joints kept within `ranges`.
fn least_distance(chain: &Chain, target: &VoidTarget, q0: &[f64], ranges: &[(f64, f64)]) -> f64 {
    use nalgebra::{DMatrix, DVector};
    let n = chain.dof();
    let mut k = chain.kinematics();
    let mut q = q0.to_vec();
    let mut jac = nalgebra::Matrix6xX::<f64>::zeros(n);
    let eval = |q: &[f64], k: &mut super::chain::Kinematics| {
        chain.kinematics_into(q, k);
        target.residual(&k.position())
    };
    let mut r = eval(&q, &mut k);
    let mut lambda: f64 = 1e-3;
    for _ in 0..200 {
        k.jacobian_into(&mut jac);
        let jp = jac.fixed_rows::<3>(0).into_owned();
        // The residual's Jacobian: the position Jacobian, projected across
        // the line for a line.
        let jr = match target.direction {
            Some(u) => (Matrix3::identity() - u * u.transpose()) * &jp,
            None => jp,
        };
        let g: DVector<f64> = jr.transpose() * r;
        let h: DMatrix<f64> = jr.transpose() * &jr;
        let mut improved = false;
        while lambda < 1e12 {
            let mut a = h.clone();
            for i in 0..n {
                a[(i, i)] += lambda * (1.0 + h[(i, i)]);
            }
            let Some(step) = a.cholesky().map(|c| c.solve(&(-&g))) else {
                lambda *= 10.0;
                continue;
            };
            let trial: Vec<f64> = q
                .iter()
                .zip(step.iter())
                .zip(ranges)
                .map(|((v, d), &(lo, hi))| (v + d).clamp(lo, hi))
                .collect();
            let rt = eval(&trial, &mut k);
            if rt.norm_squared() < r.norm_squared() {
                let gain = r.norm_squared() - rt.norm_squared();
                q = trial;
                r = rt;
                lambda = (lambda / 10.0).max(1e-12);
                improved = gain > 1e-30 * (1.0 + r.norm_squared());
                // `k` was last evaluated at this trial, now `q`: it holds
                // the next Jacobian's frames.
                break;
            }
            lambda *= 10.0;
        }
        if !improved {
            break;
        }
    }
    r.norm()
}

/// A ball is shrunk to this fraction of its distance to a point that
/// inverse kinematics could not reach.
const CERTIFY_SHRINK: f64 = 0.98;

/// Felzenszwalb & Huttenlocher's 1-D squared distance transform of the
/// sampled function `f` (lower envelope of parabolas).
fn distance_1d(f: &[f64], out: &mut [f64]) {
    let n = f.len();
    let mut v = vec![0usize; n];
    let mut z = vec![0.0f64; n + 1];
    let mut k = 0usize;
    z[0] = f64::NEG_INFINITY;
    z[1] = f64::INFINITY;
    for q in 1..n {
        loop {
            let p = v[k];
            let s = ((f[q] + (q * q) as f64) - (f[p] + (p * p) as f64)) / (2.0 * (q - p) as f64);
            if s <= z[k] && k > 0 {
                k -= 1;
            } else {
                k += 1;
                v[k] = q;
                z[k] = s;
                z[k + 1] = f64::INFINITY;
                break;
            }
        }
    }
    k = 0;
    for (q, o) in out.iter_mut().enumerate() {
        while z[k + 1] < q as f64 {
            k += 1;
        }
        let d = q as f64 - v[k] as f64;
        *o = d * d + f[v[k]];
    }
}
