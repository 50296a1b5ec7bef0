//! Clearance certification of a trajectory against the map itself (design.md §1): the robot
//! centre is sampled along every piece at most res/4 apart, and each sample's exact Euclidean
//! distance to the nearest occupied pixel square or the border wall is computed. The map's
//! own grid is the spatial index: only the pixels within the current minimum of a sample are
//! examined, so a sample far from everything costs little and the minimum stays exact.
//! A trajectory is certified when no sample comes closer than the robot radius.

use crate::geometry::{Point, bounding_box};
use crate::map::{DistanceField, OccupancyMap};
use crate::smooth::Trajectory;

/// The verdict on one trajectory.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Certificate {
    /// The smallest clearance over all samples, m.
    pub min_clearance_m: f64,
    /// Where it occurs.
    pub worst_point: [f64; 2],
    pub samples: usize,
    /// The largest distance between consecutive samples, m (≤ res/4).
    pub spacing_m: f64,
    /// Samples closer than the robot radius.
    pub violations: usize,
    /// The pieces with at least one violation.
    pub violating_pieces: Vec<usize>,
    pub robot_radius: f64,
    pub certified: bool,
}

/// Searched radius beyond R before the minimum is known (then widened until it is exact).
const FIRST_REACH: f64 = 1.0;

/// The robot centre's samples along every piece, at most `spacing` apart, each with its
/// piece; and the largest gap between consecutive samples.
fn sample_pieces(trajectory: &Trajectory, spacing: f64) -> (Vec<(Point, usize)>, f64) {
    let per_piece: Vec<Vec<Point>> = trajectory
        .pieces
        .iter()
        .map(|piece| piece.curve.sample(spacing))
        .collect();
    let mut samples = Vec::with_capacity(per_piece.iter().map(Vec::len).sum());
    let mut max_gap = 0.0f64;
    for (k, pts) in per_piece.into_iter().enumerate() {
        max_gap = pts
            .windows(2)
            .map(|w| w[0].distance(w[1]))
            .fold(max_gap, f64::max);
        samples.extend(pts.into_iter().map(|p| (p, k)));
    }
    (samples, max_gap)
}

/// Consecutive samples bounded together in [`certify_with_field`]'s first pass.
const BLOCK: usize = 16;

/// The running verdict over the samples: the exact minimum and where, and the violations.
struct Tally {
    min: f64,
    worst: usize,
    violations: usize,
    bad: Vec<bool>,
}

impl Tally {
    fn new(pieces: usize) -> Tally {
        Tally {
            min: f64::INFINITY,
            worst: 0,
            violations: 0,
            bad: vec![false; pieces],
        }
    }

    /// Sample `i` of piece `k` is `d` from the obstacles (ties go to the earlier sample).
    fn add(&mut self, i: usize, k: usize, d: f64, robot_radius: f64) {
        if d < robot_radius {
            self.violations += 1;
            self.bad[k] = true;
        }
        if d < self.min || (d == self.min && i < self.worst) {
            self.min = d;
            self.worst = i;
        }
    }

    fn certificate(
        self,
        samples: &[(Point, usize)],
        spacing_m: f64,
        robot_radius: f64,
    ) -> Certificate {
        let worst = samples.get(self.worst).map_or(Point::ZERO, |s| s.0);
        Certificate {
            min_clearance_m: if samples.is_empty() { 0.0 } else { self.min },
            worst_point: [worst.x, worst.y],
            samples: samples.len(),
            spacing_m,
            violations: self.violations,
            violating_pieces: (0..self.bad.len()).filter(|&k| self.bad[k]).collect(),
            robot_radius,
            certified: !samples.is_empty() && self.violations == 0,
        }
    }
}

/// Certifies `trajectory` for a disc of radius `robot_radius` on `map`.
///
/// ```
/// use gullpath::certify::certify;
/// use gullpath::geometry::Point;
/// use gullpath::map::OccupancyMap;
/// use gullpath::smooth::Trajectory;
/// // A 10 m × 6 m room (0.1 m/px) with a block at x ∈ [4, 6] m, y ∈ [2, 4] m.
/// let map = OccupancyMap::from_fn(100, 60, 0.1, |c, r| (40..60).contains(&c) && (20..40).contains(&r));
/// let above = Trajectory::polyline(&[Point::new(1.0, 5.0), Point::new(9.0, 5.0)]);
/// let c = certify(&above, &map, 0.5);
/// assert!(c.certified && (c.min_clearance_m - 1.0).abs() < 1e-9);
/// // 0.5 m over the block's top edge: too close for a 0.6 m robot.
/// let grazing = Trajectory::polyline(&[Point::new(1.0, 4.5), Point::new(9.0, 4.5)]);
/// assert!(!certify(&grazing, &map, 0.6).certified);
/// ```
pub fn certify(trajectory: &Trajectory, map: &OccupancyMap, robot_radius: f64) -> Certificate {
    if let Some(p) = single_point(trajectory) {
        return certify_point(p, map, robot_radius);
    }
    let (samples, max_gap) = sample_pieces(trajectory, map.resolution() / 4.0);
    let mut cap = robot_radius + FIRST_REACH;
    let mut tally = Tally::new(trajectory.pieces.len());
    for (i, &(p, k)) in samples.iter().enumerate() {
        // Below the running minimum only matters; a violation needs < R.
        let d = map.clearance(p, cap.min(tally.min).max(robot_radius));
        tally.add(i, k, d, robot_radius);
    }
    // Nothing within the first reach: widen until the minimum is exact (or the whole map).
    while !samples.is_empty() && tally.min >= cap && cap < map.width_m() + map.height_m() {
        cap *= 2.0;
        let mut wider = Tally::new(trajectory.pieces.len());
        for (i, &(p, k)) in samples.iter().enumerate() {
            wider.add(i, k, map.clearance(p, cap), robot_radius);
        }
        tally = wider;
    }
    tally.certificate(&samples, max_gap, robot_radius)
}

/// The one point of a trajectory without pieces (a query whose start is its goal).
fn single_point(trajectory: &Trajectory) -> Option<Point> {
    match (
        trajectory.pieces.is_empty(),
        trajectory.waypoints.as_slice(),
    ) {
        (true, [p, ..]) => Some(*p),
        _ => None,
    }
}

/// Certifies the one-point path `[p]` (a query whose start is its goal): one sample, `p`, with
/// its exact clearance; certified when it is at least `robot_radius`.
pub fn certify_point(p: Point, map: &OccupancyMap, robot_radius: f64) -> Certificate {
    let mut cap = robot_radius + FIRST_REACH;
    let mut d = map.clearance(p, cap);
    while d >= cap && cap < map.width_m() + map.height_m() {
        cap *= 2.0;
        d = map.clearance(p, cap);
    }
    Certificate {
        min_clearance_m: d,
        worst_point: [p.x, p.y],
        samples: 1,
        spacing_m: 0.0,
        violations: usize::from(d < robot_radius),
        violating_pieces: vec![],
        robot_radius,
        certified: d >= robot_radius,
    }
}

/// [`certify`] with a precomputed [`DistanceField`] of the map (build it once per map): the
/// same certificate, but the exact distance is computed only for the samples whose lower bound
/// could still be the minimum or a violation (first bounded a block of samples at a time).
pub fn certify_with_field(
    trajectory: &Trajectory,
    map: &OccupancyMap,
    field: &DistanceField,
    robot_radius: f64,
) -> Certificate {
    if let Some(p) = single_point(trajectory) {
        return certify_point(p, map, robot_radius);
    }
    let (samples, max_gap) = sample_pieces(trajectory, map.resolution() / 4.0);
    let bounds = map.bounds();
    let wall = |p: Point| bounds.inner_distance(p).max(0.0);
    let lower = |p: Point| field.lower_bound(p).min(wall(p));
    // The tighter bound, for the samples the first leaves in doubt.
    let near_lower = |p: Point| field.near_lower_bound(p).min(wall(p));
    let exact =
        |p: Point| map.clearance(p, field.upper_bound(p).min(map.width_m() + map.height_m()));
    // First one bound per block of samples: most blocks are far from every obstacle, and
    // their samples need no bound of their own.
    let block = |b: usize| b * BLOCK..((b + 1) * BLOCK).min(samples.len());
    let block_lower: Vec<f64> = (0..samples.len().div_ceil(BLOCK))
        .map(|b| {
            // (Blocks are never empty.) The wall's distance over a box inside the map is
            // smallest at a corner.
            bounding_box(samples[block(b)].iter().map(|s| &s.0)).map_or(f64::NEG_INFINITY, |b| {
                let wall = bounds
                    .inner_distance(b.min)
                    .min(bounds.inner_distance(b.max));
                field.box_lower_bound(&b).min(wall)
            })
        })
        .collect();
    // The clearance of any sample bounds the minimum; the one of the smallest lower bound in
    // the block of the smallest bound is a close one.
    let first = (0..block_lower.len())
        .min_by(|&a, &b| block_lower[a].total_cmp(&block_lower[b]))
        .and_then(|b| {
            block(b).min_by(|&i, &j| lower(samples[i].0).total_cmp(&lower(samples[j].0)))
        });
    let reach = first.map_or(f64::INFINITY, |i| exact(samples[i].0));
    // Only a clearance up to the threshold counts (a new minimum, a tie, a violation): a block
    // or a sample whose lower bound is above it is skipped. The threshold only falls, so every
    // sample at the final minimum (or below R) is measured exactly.
    let threshold = |tally: &Tally| tally.min.min(reach).max(robot_radius);
    let mut tally = Tally::new(trajectory.pieces.len());
    for (b, &block_bound) in block_lower.iter().enumerate() {
        if block_bound > threshold(&tally) {
            continue;
        }
        for i in block(b) {
            let (p, k) = samples[i];
            let threshold = threshold(&tally);
            if lower(p) > threshold || near_lower(p) > threshold {
                continue;
            }
            // The scan is capped just above the threshold, and a capped answer (the true
            // value is above it) is left out. A smaller cap is a smaller disc of pixels.
            let cap = threshold.next_up();
            let upper = field.upper_bound(p).min(map.width_m() + map.height_m());
            if upper < cap {
                tally.add(i, k, map.clearance(p, upper), robot_radius);
            } else {
                let d = map.clearance(p, cap);
                if d < cap {
                    tally.add(i, k, d, robot_radius);
                }
            }
        }
    }
    tally.certificate(&samples, max_gap, robot_radius)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Point;
    use crate::smooth::{SmoothParams, smooth};

    /// A 10 × 10 m map at 0.1 m/px with one 2 × 2 m block in the middle.
    fn block() -> OccupancyMap {
        let (w, h) = (100, 100);
        let occupied: Vec<bool> = (0..w * h)
            .map(|i| {
                let (r, c) = (i / w, i % w);
                (40..60).contains(&r) && (40..60).contains(&c)
            })
            .collect();
        OccupancyMap::new(
            std::path::Path::new("block"),
            w,
            h,
            0.1,
            Point::ZERO,
            occupied,
        )
        .unwrap()
    }

    #[test]
    fn clearance_is_exact_and_violations_are_found() {
        let map = block();
        // Along y = 3.45 under the block (which spans y ∈ [4, 6]): clearance 0.55.
        let path = [Point::new(2.0, 3.45), Point::new(8.0, 3.45)];
        let t = smooth(&path, &SmoothParams::new(1.0), |_, _| true);
        let c = certify(&t, &map, 0.5);
        assert!((c.min_clearance_m - 0.55).abs() < 1e-9, "{c:?}");
        assert!(c.certified && c.spacing_m <= 0.025 + 1e-12);
        let c = certify(&t, &map, 0.6);
        assert!(!c.certified && c.violations > 0);
        assert_eq!(c.violating_pieces, vec![0]);
        // Far from everything, the minimum is still exact (the wall at 1 m is nearest).
        let far = [Point::new(1.0, 1.0), Point::new(1.0, 2.0)];
        let c = certify(
            &smooth(&far, &SmoothParams::new(1.0), |_, _| true),
            &map,
            0.1,
        );
        assert!((c.min_clearance_m - 1.0).abs() < 1e-12, "{c:?}");
    }

    #[test]
    fn the_distance_field_gives_the_same_certificate() {
        let map = block();
        let field = DistanceField::new(&map);
        // Capped in bytes (prepare does so on large maps): the same certificate too.
        let capped = DistanceField::capped(&map, 254);
        let paths: [&[Point]; 4] = [
            &[Point::new(2.0, 3.45), Point::new(8.0, 3.45)],
            &[
                Point::new(1.0, 1.0),
                Point::new(3.5, 5.0),
                Point::new(5.0, 7.0),
            ],
            &[Point::new(0.5, 9.5), Point::new(9.5, 0.5)],
            &[
                Point::new(3.0, 3.0),
                Point::new(7.0, 3.3),
                Point::new(6.5, 6.8),
                Point::new(2.0, 8.0),
            ],
        ];
        for path in paths {
            for curved in [false, true] {
                let t = if curved {
                    smooth(path, &SmoothParams::new(2.0), |_, _| true)
                } else {
                    Trajectory::polyline(path)
                };
                for r in [0.05, 0.3, 0.55, 0.9] {
                    let plain = certify(&t, &map, r);
                    let fast = certify_with_field(&t, &map, &field, r);
                    let bytes = certify_with_field(&t, &map, &capped, r);
                    assert_eq!(
                        (bytes.min_clearance_m, bytes.violations, bytes.samples),
                        (fast.min_clearance_m, fast.violations, fast.samples)
                    );
                    assert_eq!(plain.min_clearance_m, fast.min_clearance_m, "{path:?} {r}");
                    assert_eq!(plain.violations, fast.violations, "{path:?} {r}");
                    assert_eq!(plain.violating_pieces, fast.violating_pieces);
                    assert_eq!(
                        (plain.samples, plain.certified),
                        (fast.samples, fast.certified)
                    );
                }
            }
        }
    }

    #[test]
    fn the_field_gives_the_plain_certificate_on_random_maps_and_trajectories() {
        use rand::{Rng, SeedableRng};
        // Solid blocks and speckle, 6 m × 6 m at 0.05 m/px; curved and straight trajectories
        // through them, radii from grazing to violating: every field of the certificate is the
        // plain certifier's (the block bounds and the skipped samples change nothing).
        let blocks = crate::map::speckle::block_pattern(120, 120, 0.05);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(21);
        let (mut certified, mut violated) = (0, 0);
        for map in [blocks, crate::map::speckle::speckle(120, 0.05, 0.01, 4)] {
            let field = DistanceField::new(&map);
            for _ in 0..60 {
                let n = rng.random_range(2..6);
                // A third on the half-pixel lattice, axis-parallel like a grid planner's path
                // (its samples then sit at exact half-pixel distances from squares).
                let lattice = rng.random_bool(1.0 / 3.0);
                let mut path: Vec<Point> = (0..n)
                    .map(|_| Point::new(rng.random_range(0.1..5.9), rng.random_range(0.1..5.9)))
                    .collect();
                if lattice {
                    let snap = |v: f64| (v / 0.025).round() * 0.025;
                    for k in 1..path.len() {
                        let prev = path[k - 1];
                        path[k] = if k % 2 == 0 {
                            Point::new(snap(prev.x), snap(path[k].y))
                        } else {
                            Point::new(snap(path[k].x), snap(prev.y))
                        };
                    }
                    path[0] = Point::new(snap(path[0].x), snap(path[0].y));
                }
                let t = if rng.random_bool(0.5) {
                    smooth(&path, &SmoothParams::new(3.0), |_, _| true)
                } else {
                    Trajectory::polyline(&path)
                };
                for r in [0.0, 0.02, 0.05, 0.1, 0.2] {
                    let plain = certify(&t, &map, r);
                    let fast = certify_with_field(&t, &map, &field, r);
                    assert_eq!(plain, fast, "{path:?} {r}");
                    certified += usize::from(fast.certified);
                    violated += usize::from(fast.violations > 0);
                }
            }
        }
        assert!(certified > 20 && violated > 200, "{certified} {violated}");
    }
}
