//! The cubic Bezier path smoother of §5 (Algorithm 3, Figs. 6–7): one cubic Bezier per segment
//! S_n → S_n+1 of the optimized polyline, through every waypoint, with G1 joints and a bounded
//! curvature.
//!
//! - T0 = S_n, T3 = S_n+1. T1 lies on the direction that splits the turn β_n at S_n in half,
//!   T2 on the one at S_n+1 (the paper rotates the segment by β/2 — a proper rotation; its
//!   Eq. 10 has a typo, design.md §8). Consecutive pieces share that direction at their joint,
//!   so the trajectory is G1. At the start and goal the direction is the given heading, or the
//!   first / last segment's.
//! - Both control points sit at the distance s·L from their ends (L the segment's length). The
//!   golden-section search finds the smallest s ∈ (0, 1/2] (the paper's starting candidate is
//!   the segment's midpoint, s = 1/2) whose curve keeps its curvature ≤ κ_max: the shortest
//!   such curve, as shorter arms bring it closer to the straight segment. Curvature is
//!   estimated as the paper does, by three-point circles on the sampled curve (Eq. 12), and
//!   verified with the analytic curvature; both must stay ≤ κ_max.
//! - Safety: the piece's bounding polyline (Algorithm 3) and a dense polyline along the curve
//!   must stay in the free space (`free`, the configuration space: R already included).
//! - A piece with no such curve (too sharp a turn for κ_max over too short a segment, a
//!   reversal, or no safe curve) keeps its straight segment — a *fallback*, reported.

use super::bezier::{CubicBezier, three_point_curvature};
use super::bounding_polyline::bounding_polyline;
use super::free_space::FreeSpace;
use super::golden::smallest_feasible;
use crate::geometry::{Point, cross};

/// What the smoother is asked for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SmoothParams {
    /// κ_max, 1/m.
    pub max_curvature: f64,
    /// The robot's heading at the start, rad (x axis = 0, counter-clockwise).
    pub start_heading: Option<f64>,
    /// The heading at the goal, rad.
    pub goal_heading: Option<f64>,
    /// Spacing of the dense polyline checked against the free space, m.
    pub check_spacing: f64,
}

impl SmoothParams {
    /// The default curvature bound: 2.5 /m (a turning radius of 0.4 m).
    pub const DEFAULT_MAX_CURVATURE: f64 = 2.5;

    pub fn new(max_curvature: f64) -> Self {
        Self {
            max_curvature,
            start_heading: None,
            goal_heading: None,
            check_spacing: 0.05,
        }
    }
}

/// Why a piece kept its straight segment.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FallbackReason {
    /// No arm length keeps the curvature ≤ κ_max.
    Curvature,
    /// The curve that meets κ_max leaves the free space.
    Collision,
    /// The path turns back on itself at an end (β = 180°).
    Reversal,
    /// The certifier found the curve closer than R to an obstacle pixel.
    Certification,
}

/// One piece of the trajectory.
#[derive(Debug, Clone, PartialEq)]
pub struct Piece {
    pub curve: CubicBezier,
    /// The arm length factor s (control points at s·L from the ends); `None` for a straight
    /// piece (a straight segment, or a fallback).
    pub arm: Option<f64>,
    pub fallback: Option<FallbackReason>,
    /// Algorithm 3's bounding polyline (empty for straight pieces).
    pub bounds: Vec<Point>,
    /// The analytic maximum curvature, 1/m.
    pub max_curvature: f64,
    /// The paper's three-point estimate of it, 1/m.
    pub estimated_curvature: f64,
}

/// The smoothed trajectory.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    pub pieces: Vec<Piece>,
    /// The waypoints it passes through: the input polyline without repeated points and
    /// without the ones where it goes straight on.
    pub waypoints: Vec<Point>,
}

impl Trajectory {
    /// The arc length, m.
    pub fn length(&self) -> f64 {
        // `+ 0.0`: an empty sum is −0, printed "-0.000".
        self.pieces.iter().map(|p| p.curve.length()).sum::<f64>() + 0.0
    }

    /// The largest analytic curvature over the curved pieces, 1/m (straight pieces have
    /// none; a fallback's corners are kinks, reported as fallbacks instead).
    pub fn max_curvature(&self) -> f64 {
        self.pieces
            .iter()
            .map(|p| p.max_curvature)
            .fold(0.0, f64::max)
    }

    /// The indices of the pieces that kept their straight segment.
    pub fn fallbacks(&self) -> Vec<usize> {
        (0..self.pieces.len())
            .filter(|&i| self.pieces[i].fallback.is_some())
            .collect()
    }

    /// Points along the trajectory at most `spacing` apart, start to goal.
    pub fn sample(&self, spacing: f64) -> Vec<Point> {
        let mut out: Vec<Point> = Vec::new();
        for p in &self.pieces {
            let pts = p.curve.sample(spacing);
            let skip = usize::from(!out.is_empty());
            out.extend(pts.into_iter().skip(skip));
        }
        if out.is_empty() {
            out.extend(self.waypoints.first().copied());
        }
        out
    }

    /// A polyline as a trajectory of straight pieces (the baselines' paths, for the certifier).
    pub fn polyline(points: &[Point]) -> Trajectory {
        let waypoints = dedup_keeping_ends(points);
        let pieces = waypoints
            .windows(2)
            .map(|w| straight(w[0], w[1], None))
            .collect();
        Trajectory { pieces, waypoints }
    }

    /// Replaces piece `i` by its straight segment, for `reason`.
    pub fn fall_back(&mut self, i: usize, reason: FallbackReason) {
        let (a, b) = (self.waypoints[i], self.waypoints[i + 1]);
        self.pieces[i] = straight(a, b, Some(reason));
    }
}

/// Analytic curvature samples per piece (the maximum over t = k/256).
const CURVATURE_SAMPLES: usize = 256;
/// Points per piece for the three-point estimate.
const ESTIMATE_SAMPLES: usize = 64;
/// Arm factors tried before the golden-section search, largest first.
const ARM_GRID: [f64; 10] = [0.5, 0.45, 0.4, 0.35, 0.3, 0.25, 0.2, 0.15, 0.1, 0.05];

/// Smooths `path` (start to goal); `free` tells whether a segment (or a polyline) stays in
/// the free configuration space.
///
/// ```
/// use gullpath::geometry::Point;
/// use gullpath::smooth::{SmoothParams, smooth};
/// // A right-angle turn in open space: two curved pieces that pass through the corner
/// // waypoint with one tangent there, curvature within the bound, a little longer than the
/// // polyline (Algorithm 3 interpolates the waypoints).
/// let path = [Point::new(0.0, 0.0), Point::new(5.0, 0.0), Point::new(5.0, 5.0)];
/// let params = SmoothParams::new(2.5);
/// let t = smooth(&path, &params, |_, _| true);
/// assert_eq!(t.pieces.len(), 2);
/// assert!(t.fallbacks().is_empty());
/// assert!(t.max_curvature() <= 2.5 + 1e-9);
/// assert!(t.length() > 10.0 && t.length() < 10.5, "{}", t.length());
/// ```
pub fn smooth(path: &[Point], params: &SmoothParams, free: impl FreeSpace) -> Trajectory {
    let waypoints = simplify(path, &free);
    let n = waypoints.len();
    if n < 2 {
        return Trajectory {
            pieces: vec![],
            waypoints,
        };
    }
    let dirs: Vec<Point> = waypoints
        .windows(2)
        .map(|w| (w[1] - w[0]).normalize())
        .collect();
    let heading = |a: f64| Point::new(a.cos(), a.sin());
    // The tangent direction at each waypoint (None: the path reverses there).
    let tangents: Vec<Option<Point>> = (0..n)
        .map(|k| {
            if k == 0 {
                Some(params.start_heading.map_or(dirs[0], heading))
            } else if k == n - 1 {
                Some(params.goal_heading.map_or(dirs[n - 2], heading))
            } else {
                let b = dirs[k - 1] + dirs[k];
                (b.length() > 1e-9).then(|| b.normalize())
            }
        })
        .collect();
    let pieces = (0..n - 1)
        .map(|k| {
            let (a, b) = (waypoints[k], waypoints[k + 1]);
            match (tangents[k], tangents[k + 1]) {
                (Some(ta), Some(tb)) => piece(a, b, ta, tb, params, &free),
                _ => straight(a, b, Some(FallbackReason::Reversal)),
            }
        })
        .collect();
    Trajectory { pieces, waypoints }
}

/// Waypoints closer than this are one (m).
const SAME_POINT: f64 = crate::geometry::tol::SAME_POINT;
/// Waypoints where the path turns by less than this are dropped when the shortcut is free (rad).
const STRAIGHT_TURN: f64 = 1e-3;

/// The path without repeated points and without the waypoints where it goes (almost) straight
/// on — the optimiser leaves one on every Maklink line it crosses — so that pieces are not
/// split needlessly; a waypoint is only dropped when the segment replacing it is free.
fn simplify(path: &[Point], free: &impl FreeSpace) -> Vec<Point> {
    let mut out = dedup_keeping_ends(path);
    let mut k = 1;
    while k + 1 < out.len() {
        let (a, b, c) = (out[k - 1], out[k], out[k + 1]);
        let turn = cross(b - a, c - b).atan2((b - a).dot(c - b)).abs();
        if turn < STRAIGHT_TURN && free.segment_is_free(a, c) {
            out.remove(k);
        } else {
            k += 1;
        }
    }
    out
}

/// The points without repeats (closer than [`SAME_POINT`]), ending exactly at the last one.
fn dedup_keeping_ends(path: &[Point]) -> Vec<Point> {
    let mut out: Vec<Point> = Vec::with_capacity(path.len());
    for &p in path {
        if out.last().is_none_or(|q| q.distance(p) > SAME_POINT) {
            out.push(p);
        }
    }
    if let (Some(last), Some(&end)) = (out.last_mut(), path.last()) {
        *last = end;
    }
    out
}

/// The straight segment a → b as a Bezier piece (arms of L/3: uniform speed).
fn straight(a: Point, b: Point, fallback: Option<FallbackReason>) -> Piece {
    Piece {
        curve: CubicBezier::new(a, a + (b - a) / 3.0, b - (b - a) / 3.0, b),
        arm: None,
        fallback,
        bounds: vec![],
        max_curvature: 0.0,
        estimated_curvature: 0.0,
    }
}

fn curve(a: Point, b: Point, ta: Point, tb: Point, s: f64) -> CubicBezier {
    let l = a.distance(b);
    CubicBezier::new(a, a + ta * (s * l), b - tb * (s * l), b)
}

/// The largest three-point curvature on `n` + 1 evenly spaced points of the curve.
fn estimated_max_curvature(c: &CubicBezier, n: usize) -> f64 {
    let pts: Vec<Point> = (0..=n).map(|i| c.point(i as f64 / n as f64)).collect();
    pts.windows(3)
        .map(|w| three_point_curvature(w[0], w[1], w[2]))
        .fold(0.0, f64::max)
}

/// Whether `estimated_max_curvature(c, n) <= kappa`, stopping at the first point over it.
fn estimate_within(c: &CubicBezier, n: usize, kappa: f64) -> bool {
    if kappa.is_nan() || kappa < 0.0 {
        return false;
    }
    let point = |i: usize| c.point(i as f64 / n as f64);
    if n < 2 {
        return true;
    }
    // Blocks of `BLOCK` triples with no exit inside a block, so that the points and the
    // tests vectorise; each block starts with the last two points of the one before.
    const BLOCK: usize = 8;
    let mut pts = [Point::ZERO; BLOCK + 2];
    (pts[0], pts[1]) = (point(0), point(1));
    let mut i = 2;
    while i <= n {
        let m = (n + 1 - i).min(BLOCK);
        for j in 0..m {
            pts[j + 2] = point(i + j);
        }
        if (0..m).fold(false, |any, j| {
            any | three_point_over(pts[j], pts[j + 1], pts[j + 2], kappa)
        }) {
            return false;
        }
        (pts[0], pts[1]) = (pts[m], pts[m + 1]);
        i += m;
    }
    true
}

/// `three_point_curvature(a1, a2, a3) > kappa` (to rounding) without its square root and
/// division: 2·|G × Z| / |D| > κ ⇔ 4·(G × Z)² > κ²·|D|² (the rare tiny |D| asks the function).
fn three_point_over(a1: Point, a2: Point, a3: Point, kappa: f64) -> bool {
    let (g, z) = (a1 - a2, a3 - a2);
    let (ug, uz) = (g.length_squared(), z.length_squared());
    let d2 = Point::new(ug * z.x - uz * g.x, ug * z.y - uz * g.y).length_squared();
    if d2 < 1e-300 {
        return three_point_curvature(a1, a2, a3) > kappa;
    }
    let c = cross(g, z);
    4.0 * c * c > kappa * kappa * d2
}

fn piece(
    a: Point,
    b: Point,
    ta: Point,
    tb: Point,
    params: &SmoothParams,
    free: &impl FreeSpace,
) -> Piece {
    let u = (b - a).normalize();
    // Both ends along the segment: it is straight.
    if cross(u, ta).abs() < 1e-12
        && cross(u, tb).abs() < 1e-12
        && u.dot(ta) > 0.0
        && u.dot(tb) > 0.0
    {
        return straight(a, b, None);
    }
    let kappa = params.max_curvature;
    // `max_curvature(..) <= κ && estimated_max_curvature(..) <= κ`, stopping at the first
    // sample over κ (most arms tried fail). The analytic test goes first: it rejects most of
    // the arms the estimate would pass (scenario 1 q0: the estimate then runs for 41 of the
    // 117 arms tried, where the analytic test ran for 100), and both tests are pure, so the
    // order changes no verdict.
    let fits = |s: f64| {
        let c = curve(a, b, ta, tb, s);
        c.curvature_within(CURVATURE_SAMPLES, kappa) && estimate_within(&c, ESTIMATE_SAMPLES, kappa)
    };
    // The smallest arm on the grid that fits, then the golden-section search below it.
    let Some(g) = ARM_GRID.iter().rposition(|&s| fits(s)) else {
        return straight(a, b, Some(FallbackReason::Curvature));
    };
    let lower = ARM_GRID.get(g + 1).copied().unwrap_or(0.0);
    let s = smallest_feasible(lower, ARM_GRID[g], 1e-4, fits);
    let c = curve(a, b, ta, tb, s);
    let bounds = bounding_polyline(&c);
    let dense = c.sample(params.check_spacing);
    let safe = bounds.windows(2).all(|w| free.segment_is_free(w[0], w[1]))
        && free.polyline_is_free(&dense);
    if !safe {
        return straight(a, b, Some(FallbackReason::Collision));
    }
    Piece {
        max_curvature: c.max_curvature(CURVATURE_SAMPLES),
        estimated_curvature: estimated_max_curvature(&c, ESTIMATE_SAMPLES),
        curve: c,
        arm: Some(s),
        fallback: None,
        bounds,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn angle_between(a: Point, b: Point) -> f64 {
        cross(a, b).atan2(a.dot(b)).abs()
    }

    #[test]
    fn early_exits_give_the_full_maxima_verdicts() {
        let (a, b) = (Point::ZERO, Point::new(3.0, 1.0));
        for (ta, tb) in [
            (Point::new(1.0, 0.0), Point::new(0.0, 1.0)),
            (Point::new(0.6, 0.8), Point::new(0.8, -0.6)),
            (Point::new(-0.6, 0.8), Point::new(1.0, 0.0)),
        ] {
            for s in [0.02, 0.05, 0.1, 0.2, 0.33, 0.5] {
                let c = curve(a, b, ta, tb, s);
                for kappa in [-1.0, 0.0, 0.3, 1.0, 2.5, 10.0, 100.0, f64::NAN] {
                    assert_eq!(
                        estimate_within(&c, ESTIMATE_SAMPLES, kappa),
                        estimated_max_curvature(&c, ESTIMATE_SAMPLES) <= kappa
                    );
                    assert_eq!(
                        c.curvature_within(CURVATURE_SAMPLES, kappa),
                        c.max_curvature(CURVATURE_SAMPLES) <= kappa
                    );
                }
            }
        }
    }

    #[test]
    fn the_squared_three_point_test_gives_the_estimates_verdict() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(12);
        let mut point = || Point::new(rng.random_range(-2.0..2.0), rng.random_range(-2.0..2.0));
        for _ in 0..5000 {
            let (a, b, c) = (point(), point(), point());
            let k = three_point_curvature(a, b, c);
            for kappa in [0.0, k * 0.999, k * 1.001, f64::INFINITY] {
                assert_eq!(
                    three_point_over(a, b, c, kappa),
                    k > kappa,
                    "{a} {b} {c} {kappa}"
                );
            }
        }
        // Collinear and repeated points: curvature 0, over no bound.
        let p = Point::new(1.0, 2.0);
        assert!(!three_point_over(p, p, p, 0.0));
        assert!(!three_point_over(Point::ZERO, p, p * 2.0, 0.0));
    }

    #[test]
    fn a_right_angle_turn_is_g1_and_within_the_bound() {
        let path = [Point::ZERO, Point::new(10.0, 0.0), Point::new(10.0, 10.0)];
        let t = smooth(&path, &SmoothParams::new(1.0), |_, _| true);
        assert_eq!(t.pieces.len(), 2);
        assert!(t.fallbacks().is_empty());
        assert!(t.max_curvature() <= 1.0 + 1e-12, "{}", t.max_curvature());
        // G1 at the joint: both tangents along the 45° bisector.
        let out = t.pieces[0].curve.velocity(1.0);
        let inn = t.pieces[1].curve.velocity(0.0);
        assert!(angle_between(out, inn) < 1e-12);
        assert!(angle_between(out, Point::new(1.0, 1.0)) < 1e-12);
        // Longer than the polyline (the curve bulges out of the turn), but not by much.
        let length = t.length();
        assert!(length > 20.0 && length < 20.5, "{length}");
        // The bound is tight: a stricter κ_max needs longer arms.
        let strict = smooth(&path, &SmoothParams::new(0.5), |_, _| true);
        assert!(strict.pieces[0].arm.unwrap() > t.pieces[0].arm.unwrap());
    }

    #[test]
    fn too_sharp_for_the_bound_falls_back_to_the_segment() {
        // A 90° turn between 0.2 m segments cannot stay below 1 /m.
        let path = [Point::ZERO, Point::new(0.2, 0.0), Point::new(0.2, 0.2)];
        let t = smooth(&path, &SmoothParams::new(1.0), |_, _| true);
        assert_eq!(t.fallbacks(), vec![0, 1]);
        assert_eq!(t.pieces[0].fallback, Some(FallbackReason::Curvature));
        // A reversal has no tangent.
        let back = [Point::ZERO, Point::new(1.0, 0.0), Point::ZERO];
        let t = smooth(&back, &SmoothParams::new(1.0), |_, _| true);
        assert_eq!(t.pieces[0].fallback, Some(FallbackReason::Reversal));
    }

    #[test]
    fn unsafe_curves_fall_back_and_headings_are_kept() {
        let path = [Point::ZERO, Point::new(10.0, 0.0), Point::new(10.0, 10.0)];
        // Nothing off the segments is free.
        let on_path = |p: Point, q: Point| p.y.abs() < 1e-9 && q.y.abs() < 1e-9;
        let t = smooth(&path, &SmoothParams::new(1.0), on_path);
        assert_eq!(t.pieces[0].fallback, Some(FallbackReason::Collision));
        let mut p = SmoothParams::new(1.0);
        p.start_heading = Some(std::f64::consts::FRAC_PI_4);
        p.goal_heading = Some(std::f64::consts::PI * 0.6);
        let t = smooth(&path, &p, |_, _| true);
        assert!(t.fallbacks().is_empty(), "{:?}", t.pieces);
        let heading = |a: f64| Point::new(a.cos(), a.sin());
        let start = t.pieces[0].curve.velocity(0.0);
        assert!(angle_between(start, heading(std::f64::consts::FRAC_PI_4)) < 1e-12);
        let goal = t.pieces[1].curve.velocity(1.0);
        assert!(angle_between(goal, heading(std::f64::consts::PI * 0.6)) < 1e-12);
        // Straight paths stay straight.
        let line = [Point::ZERO, Point::new(1.0, 1.0), Point::new(2.0, 2.0)];
        let t = smooth(&line, &SmoothParams::new(1.0), |_, _| true);
        assert!(
            t.pieces
                .iter()
                .all(|p| p.arm.is_none() && p.fallback.is_none())
        );
        assert!((t.length() - 8f64.sqrt()).abs() < 1e-9);
    }
}
