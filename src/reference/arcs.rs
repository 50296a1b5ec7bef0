//! The two polygonal approximations of the rounded configuration-space obstacle
//! C = {p : dist(p, O) < R} (O the pixel squares), as the bend points a shortest path may use.
//!
//! Every convex corner of O is a pixel corner whose outward normals span one axis quadrant, and
//! every edge is axis-parallel. So with one convex polygon D for all corners, whose edges or
//! vertices sit at the axis directions, O ⊕ D is exactly "edges offset by R, plus a polygonal
//! fan at every convex corner", and its corners are the points `v + d` for the convex corners
//! v of O and the vertices d of D in v's normal quadrant (the normal cone of `v + d` is that of
//! d within the quadrant). With `m` steps per quarter, φ = (π/2)/m:
//!
//! * **Enclosing** (upper bound): D circumscribes the disc, vertices at angles (k + ½)φ and
//!   distance R⁺/cos(φ/2), edges tangent at the axis directions; R⁺ = R + [`MARGIN`].
//!   O ⊕ D ⊇ C, so its free space lies in the true one. A shortest path in it bends only at
//!   those corners and keeps clearance ≥ R⁺ along its segments, so the graph of these corners
//!   whose edges are tested against the *true* model (clearance ≥ R + MARGIN/2, exact crack
//!   distances) contains it, and every path of that graph is collision-free.
//! * **Inscribed** (lower bound): D is inscribed, vertices at angles kφ (the axis directions
//!   included) and distance exactly R. int(O ⊕ D) ⊆ C, so its free space contains the true
//!   one and its shortest path is no longer than the true optimum. It contains the open disc
//!   of radius R·cos(φ/2), so every segment of that path keeps clearance ≥ R·cos(φ/2); a graph
//!   whose edges only need that (less [`TOLERANCE`] for round-off) is a relaxation of it and
//!   its shortest path is a lower bound as well. The wall keeps R − TOLERANCE (D's support at
//!   the axis directions is exactly R).

use std::f64::consts::FRAC_PI_2;

use super::pixel_cspace::PixelObstacles;
use crate::geometry::{Point, cross};

/// Growth of the enclosing approximation beyond R, m: ≫ the f64 round-off of coordinates of
/// maps up to kilometres (~1e-13 m), ≪ any length that matters (1e-4 m). Half of it is the
/// slack between where the enclosing corners are and what their edges are tested against.
pub const MARGIN: f64 = 1e-7;

/// Round-off allowance of the inscribed side's tests, m (they may only be too permissive).
pub const TOLERANCE: f64 = 1e-9;

/// Which approximation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    Enclosing,
    Inscribed,
}

/// The corners of one approximation that lie in its free space, with their normal cones.
#[derive(Debug, Clone)]
pub struct ArcNodes {
    pub side: Side,
    pub points: Vec<Point>,
    /// Per point: the unit outward normals bounding its normal cone (counter-clockwise, ≤ φ
    /// apart). A segment through the point can be part of a taut path only if one of its two
    /// normals lies in the cone (it touches the obstacle there without entering it).
    pub cones: Vec<(Point, Point)>,
    /// Per point: its cone's class, the index of D's vertex (inscribed) or of the pair of D's
    /// edges (enclosing) it comes from, modulo half a turn (2m classes). A line tangent at two
    /// points has its normal (mod π) in both cones, so their classes are equal or adjacent.
    pub class: Vec<usize>,
    /// The points of each class.
    pub by_class: Vec<Vec<usize>>,
    /// The clearance a segment of this graph must keep from the pixel squares, m.
    pub accept: f64,
    /// The clearance it must keep from the wall, m.
    pub wall: f64,
}

fn unit(angle: f64) -> Point {
    Point::new(angle.cos(), angle.sin())
}

impl ArcNodes {
    /// The free corners of the `side` approximation of radius `r` with `steps` per quarter turn.
    pub fn new(obstacles: &PixelObstacles, r: f64, steps: usize, side: Side) -> Self {
        let m = steps.max(1);
        let phi = FRAC_PI_2 / m as f64;
        let (accept, wall) = match side {
            Side::Enclosing => (r + MARGIN / 2.0, r + MARGIN / 2.0),
            Side::Inscribed => (r * (phi / 2.0).cos() - TOLERANCE, r - TOLERANCE),
        };
        // Per corner the candidate offsets (direction angle, cone start, cone end), relative to
        // the quadrant's first axis direction.
        let (reach, offsets): (f64, Vec<(f64, f64, f64)>) = match side {
            Side::Enclosing => (
                (r + MARGIN) / (phi / 2.0).cos(),
                (0..m)
                    .map(|k| ((k as f64 + 0.5) * phi, k as f64 * phi, (k + 1) as f64 * phi))
                    .collect(),
            ),
            Side::Inscribed => (
                r,
                (0..=m)
                    .map(|k| {
                        let a = k as f64 * phi;
                        (a, (a - phi / 2.0).max(0.0), (a + phi / 2.0).min(FRAC_PI_2))
                    })
                    .collect(),
            ),
        };
        let dirs: Vec<[(Point, Point, Point); 4]> = offsets
            .iter()
            .map(|&(a, c0, c1)| {
                std::array::from_fn(|q| {
                    let base = q as f64 * FRAC_PI_2;
                    (unit(base + a) * reach, unit(base + c0), unit(base + c1))
                })
            })
            .collect();
        let mut points = Vec::new();
        let mut cones = Vec::new();
        let mut class = Vec::new();
        let mut by_class = vec![Vec::new(); 2 * m];
        for c in obstacles.corners() {
            for (k, d) in dirs.iter().enumerate() {
                let (off, c0, c1) = d[c.quadrant as usize];
                let p = c.p + off;
                if obstacles.inside_walls(p, wall) && obstacles.point_clearance(p) >= accept {
                    let j = (c.quadrant as usize * m + k) % (2 * m);
                    by_class[j].push(points.len());
                    points.push(p);
                    cones.push((c0, c1));
                    class.push(j);
                }
            }
        }
        Self {
            side,
            points,
            cones,
            class,
            by_class,
            accept,
            wall,
        }
    }

    /// Whether a segment through point `k` with direction `d` touches the approximation there
    /// without entering it (a normal of the segment lies in the cone, to a round-off margin).
    pub fn tangent(&self, k: usize, d: Point) -> bool {
        let (c0, c1) = self.cones[k];
        let n = Point::new(-d.y, d.x);
        let t = 1e-9 * n.length();
        let (s0, s1, mid) = (cross(c0, n), cross(n, c1), n.dot(c0 + c1));
        (s0 >= -t && s1 >= -t && mid > 0.0) || (s0 <= t && s1 <= t && mid < 0.0)
    }

    /// The points that may be tangent on one line with point `k`: its class and the two
    /// adjacent ones.
    pub fn tangent_candidates(&self, k: usize) -> impl Iterator<Item = usize> + '_ {
        let c = self.by_class.len();
        let j = self.class[k];
        [(j + c - 1) % c, j, (j + 1) % c]
            .into_iter()
            .take(c.min(3))
            .flat_map(move |i| self.by_class[i].iter().copied())
    }

    pub fn len(&self) -> usize {
        self.points.len()
    }

    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::OccupancyMap;
    use std::path::Path;

    fn block() -> OccupancyMap {
        // 12 × 12 m, one 2 × 2 m block at [5, 7]².
        let occ = (0..144)
            .map(|i| {
                let (r, c) = (i / 12, i % 12);
                (5..7).contains(&r) && (5..7).contains(&c)
            })
            .collect();
        OccupancyMap::new(Path::new("block"), 12, 12, 1.0, Point::ZERO, occ).unwrap()
    }

    #[test]
    fn enclosing_corners_circumscribe_and_inscribed_ones_sit_on_the_circle() {
        let obs = PixelObstacles::new(&block(), 3.0);
        let up = ArcNodes::new(&obs, 1.0, 4, Side::Enclosing);
        let low = ArcNodes::new(&obs, 1.0, 4, Side::Inscribed);
        assert_eq!((up.len(), low.len()), (16, 20));
        let phi = FRAC_PI_2 / 4.0;
        for &p in &up.points {
            let d = obs.point_clearance(p);
            assert!(
                (d - (1.0 + MARGIN) / (phi / 2.0).cos()).abs() < 1e-12,
                "{d}"
            );
        }
        for &p in &low.points {
            assert!((obs.point_clearance(p) - 1.0).abs() < 1e-12);
        }
        // The tangent along the block's top side passes the first enclosing corner.
        let k = up
            .points
            .iter()
            .position(|p| {
                (p.x - 7.0 - (phi / 2.0).tan() * (1.0 + MARGIN)).abs() < 1e-9 && p.y > 7.0
            })
            .unwrap();
        assert!(up.tangent(k, Point::new(1.0, 0.0)));
        assert!(!up.tangent(k, Point::new(0.0, 1.0)));
    }
}
