//! What the sampling planners share: the robot's collision checks against the obstacle model
//! with its radius (exact clearance to the pixel squares and the wall, not a grid), uniform and
//! informed sampling, and their result.

use rand::Rng;
use rand_chacha::ChaCha8Rng;

use crate::geometry::{Point, Rect};
use crate::map::OccupancyMap;

/// A disc robot of radius `r` on `map`.
#[derive(Debug, Clone, Copy)]
pub struct Robot<'a> {
    pub map: &'a OccupancyMap,
    pub r: f64,
}

impl Robot<'_> {
    /// The region the robot centre may sample: the map shrunk by R (`None` when narrower than
    /// 1 µm: such a strip cannot be sampled at distinct points, which the k-d trees need).
    pub fn workspace(&self) -> Option<Rect> {
        self.map
            .bounds()
            .shrunk(self.r)
            .filter(|r| r.width() >= 1e-6 && r.height() >= 1e-6)
    }

    pub fn point_free(&self, p: Point) -> bool {
        self.map.clearance(p, self.r) >= self.r
    }

    pub fn segment_free(&self, a: Point, b: Point) -> bool {
        self.map.segment_clearance(a, b, self.r) >= self.r
    }
}

/// A sampling planner's result.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SampledPath {
    /// start … goal, if found.
    pub points: Option<Vec<Point>>,
    pub length: f64,
    /// Samples drawn (RRT: iterations).
    pub samples: usize,
    /// Collision-checked edges.
    pub edge_checks: usize,
    /// The tree's edges (the planner's "search range").
    pub tree: Vec<(Point, Point)>,
}

/// A uniform point of `area`.
pub fn uniform(rng: &mut ChaCha8Rng, area: &Rect) -> Point {
    Point::new(
        rng.random_range(area.min.x..=area.max.x),
        rng.random_range(area.min.y..=area.max.y),
    )
}

/// A uniform point of the ellipse with foci `a`, `b` and transverse diameter `c` (> |a − b|):
/// the informed set of paths shorter than `c` (Gammell et al. 2014).
pub fn informed(rng: &mut ChaCha8Rng, a: Point, b: Point, c: f64) -> Point {
    let centre = (a + b) / 2.0;
    let d = b - a;
    let c_min = d.length();
    let (major, minor) = (c / 2.0, (c * c - c_min * c_min).max(0.0).sqrt() / 2.0);
    // A uniform point of the unit disc, stretched and rotated onto the ellipse.
    let (rho, theta) = (
        rng.random::<f64>().sqrt(),
        rng.random::<f64>() * std::f64::consts::TAU,
    );
    let (x, y) = (rho * theta.cos() * major, rho * theta.sin() * minor);
    let u = if c_min > 0.0 { d / c_min } else { Point::X };
    centre + u * x + Point::new(-u.y, u.x) * y
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn informed_samples_lie_in_the_ellipse() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let (a, b) = (Point::new(1.0, 2.0), Point::new(7.0, -1.0));
        let c = a.distance(b) * 1.3;
        for _ in 0..1000 {
            let p = informed(&mut rng, a, b, c);
            assert!(p.distance(a) + p.distance(b) <= c + 1e-9);
        }
    }
}
