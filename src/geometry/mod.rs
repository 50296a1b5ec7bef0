//! Geometric primitives and predicates shared by every stage.
//!
//! Conventions (design.md §1): world metres, x right, y up. A ring is a closed polygon boundary
//! stored without repeating its first point. Obstacle rings keep the obstacle on their *left*:
//! an obstacle's outer boundary runs counter-clockwise (positive area), a hole clockwise. With
//! that rule "outward" is always the right-hand normal, for outer boundaries and holes alike.
//!
//! Tolerances are explicit parameters, named in [`tol`]; [`EPS`] is the default for "on the
//! boundary" tests.

mod box_sweep;
mod free_space;
mod predicates;
mod ring;
mod segment_grid;
pub mod tol;

pub use box_sweep::{overlapping_pairs, overlapping_pairs_between};
pub use free_space::{Corner, FreeSpaceIndex};
pub use predicates::{
    SegmentIntersection, clip_segment, cross, distance_point_segment, distance_segment_polygon,
    line_intersection, orient, segment_intersection, segments_cross,
};
pub use ring::{
    Containment, RingStripes, clip_ring_to_rect, convex_hull, farthest_pair, interior_point,
    point_in_ring, region_within, remove_collinear, ring_is_simple, ring_perimeter, signed_area,
};
pub use segment_grid::SegmentGrid;

/// A point or vector in world metres.
pub type Point = glam::DVec2;

/// Default geometric tolerance in metres: far below any map resolution, far above f64 round-off
/// on maps of a few kilometres.
pub const EPS: f64 = tol::TOUCH;

/// An axis-aligned rectangle, e.g. the workspace `[0, W] × [0, H]` of a map.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rect {
    pub min: Point,
    pub max: Point,
}

impl Rect {
    pub fn new(min: Point, max: Point) -> Self {
        Self { min, max }
    }

    pub fn width(&self) -> f64 {
        self.max.x - self.min.x
    }

    pub fn height(&self) -> f64 {
        self.max.y - self.min.y
    }

    pub fn area(&self) -> f64 {
        self.width().max(0.0) * self.height().max(0.0)
    }

    /// True when `p` lies in the closed rectangle.
    pub fn contains(&self, p: Point) -> bool {
        p.x >= self.min.x && p.x <= self.max.x && p.y >= self.min.y && p.y <= self.max.y
    }

    /// The rectangle shrunk by `d` on every side (the robot centre's workspace for radius `d`).
    /// Returns `None` when nothing is left.
    pub fn shrunk(&self, d: f64) -> Option<Rect> {
        let r = Rect::new(self.min + Point::splat(d), self.max - Point::splat(d));
        (r.width() > 0.0 && r.height() > 0.0).then_some(r)
    }

    /// The four corners, counter-clockwise from `min`.
    pub fn ring(&self) -> Vec<Point> {
        vec![
            self.min,
            Point::new(self.max.x, self.min.y),
            self.max,
            Point::new(self.min.x, self.max.y),
        ]
    }

    /// Euclidean distance from `p` to the rectangle's boundary when `p` is inside it (the
    /// clearance to a wall), or 0 outside.
    pub fn inner_distance(&self, p: Point) -> f64 {
        if !self.contains(p) {
            return 0.0;
        }
        (p.x - self.min.x)
            .min(self.max.x - p.x)
            .min(p.y - self.min.y)
            .min(self.max.y - p.y)
    }
}

/// A polygon with holes: the region inside `exterior` and outside every hole. The exterior runs
/// counter-clockwise, holes clockwise (the region on the left of every ring).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Polygon {
    pub exterior: Vec<Point>,
    pub holes: Vec<Vec<Point>>,
}

impl Polygon {
    pub fn new(exterior: Vec<Point>, holes: Vec<Vec<Point>>) -> Self {
        Self { exterior, holes }
    }

    /// Area of the region (exterior minus holes), ≥ 0 for a well-oriented polygon.
    pub fn area(&self) -> f64 {
        signed_area(&self.exterior) + self.holes.iter().map(|h| signed_area(h)).sum::<f64>()
    }

    /// Number of vertices over all rings.
    pub fn vertex_count(&self) -> usize {
        self.exterior.len() + self.holes.iter().map(Vec::len).sum::<usize>()
    }

    /// Where `p` lies relative to the region, with boundary tolerance `tol`.
    pub fn containment(&self, p: Point, tol: f64) -> Containment {
        match point_in_ring(p, &self.exterior, tol) {
            Containment::Outside => Containment::Outside,
            Containment::Boundary => Containment::Boundary,
            Containment::Inside => {
                for hole in &self.holes {
                    match point_in_ring(p, hole, tol) {
                        Containment::Inside => return Containment::Outside,
                        Containment::Boundary => return Containment::Boundary,
                        Containment::Outside => {}
                    }
                }
                Containment::Inside
            }
        }
    }

    /// Every edge of every ring, as `(start, end)` pairs.
    pub fn edges(&self) -> impl Iterator<Item = (Point, Point)> + '_ {
        std::iter::once(&self.exterior)
            .chain(self.holes.iter())
            .flat_map(|ring| ring_edges(ring))
    }

    /// Axis-aligned bounding box of the exterior.
    pub fn bounding_box(&self) -> Option<Rect> {
        bounding_box(&self.exterior)
    }
}

/// ⌊x⌋ as an index below `len` (≥ 1): 0 for x < 1 or NaN, `len` − 1 from x ≥ `len` − 1 on.
/// It equals `x.floor().clamp(0.0, (len - 1) as f64) as usize` for every x, without the libm
/// call `floor` is on baseline x86-64: x is clamped first (`max` takes NaN to 0), so that the
/// cast only truncates (floor for x ≥ 0) and a signed conversion is enough.
#[inline]
pub fn floor_index(x: f64, len: usize) -> usize {
    let top = len.saturating_sub(1);
    // The last `min`: `top as f64` may round up past `top` for len > 2^53.
    (x.max(0.0).min(top as f64) as i64 as usize).min(top)
}

/// The length of a polyline, m (the sum of its segments, in order).
pub fn polyline_length(points: &[Point]) -> f64 {
    // `+ 0.0`: an empty sum is −0.
    points.windows(2).map(|w| w[0].distance(w[1])).sum::<f64>() + 0.0
}

/// The closed ring's edges `(p[i], p[i+1])`, wrapping around.
pub fn ring_edges(ring: &[Point]) -> impl Iterator<Item = (Point, Point)> + '_ {
    let n = ring.len();
    (0..n).map(move |i| (ring[i], ring[(i + 1) % n]))
}

/// Axis-aligned bounding box of a point set; `None` when empty.
pub fn bounding_box<'a>(points: impl IntoIterator<Item = &'a Point>) -> Option<Rect> {
    let mut points = points.into_iter();
    let first = *points.next()?;
    let (min, max) = points.fold((first, first), |(lo, hi), &p| (lo.min(p), hi.max(p)));
    Some(Rect::new(min, max))
}

/// Converts rings to and from `geo` types, for the boolean operations `geo` provides.
pub(crate) mod geo_bridge {
    use super::{Point, Polygon, signed_area};

    pub fn to_geo(poly: &Polygon) -> geo::Polygon<f64> {
        geo::Polygon::new(
            ring_to_line_string(&poly.exterior),
            poly.holes.iter().map(|h| ring_to_line_string(h)).collect(),
        )
    }

    pub fn ring_to_geo(ring: &[Point]) -> geo::Polygon<f64> {
        geo::Polygon::new(ring_to_line_string(ring), vec![])
    }

    fn ring_to_line_string(ring: &[Point]) -> geo::LineString<f64> {
        let mut coords: Vec<geo::Coord<f64>> =
            ring.iter().map(|p| geo::Coord { x: p.x, y: p.y }).collect();
        if let Some(&first) = coords.first() {
            coords.push(first);
        }
        geo::LineString::new(coords)
    }

    fn from_line_string(ls: &geo::LineString<f64>) -> Vec<Point> {
        let mut pts: Vec<Point> = ls.coords().map(|c| Point::new(c.x, c.y)).collect();
        if pts.len() > 1 && pts.first() == pts.last() {
            pts.pop();
        }
        pts
    }

    /// Converts back, enforcing our orientation (exterior CCW, holes CW).
    pub fn from_geo(poly: &geo::Polygon<f64>) -> Polygon {
        let mut exterior = from_line_string(poly.exterior());
        if signed_area(&exterior) < 0.0 {
            exterior.reverse();
        }
        let holes = poly
            .interiors()
            .iter()
            .map(|ls| {
                let mut h = from_line_string(ls);
                if signed_area(&h) > 0.0 {
                    h.reverse();
                }
                h
            })
            .collect();
        Polygon::new(exterior, holes)
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn floor_index_is_the_clamped_floor() {
        let mut x = 0x1234_5678_9abc_def1u64;
        let mut values = vec![
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            -0.0,
            -0.5,
            -1.0,
            0.0,
            0.999_999,
            1.0,
            6.999_999_999,
            7.0,
            9.5,
            1e300,
            -1e300,
        ];
        for _ in 0..10_000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            values.push(((x >> 11) as f64 / (1u64 << 53) as f64 - 0.3) * 20.0);
        }
        for len in [1usize, 2, 8, 1000] {
            for &v in &values {
                let slow = v.floor().clamp(0.0, (len - 1) as f64) as usize;
                assert_eq!(super::floor_index(v, len), slow, "{v} {len}");
            }
        }
    }

    use super::*;

    #[test]
    fn rect_shrinks_and_measures_wall_distance() {
        let r = Rect::new(Point::ZERO, Point::new(10.0, 4.0));
        let s = r.shrunk(1.0).unwrap();
        assert_eq!(s.min, Point::new(1.0, 1.0));
        assert_eq!(s.max, Point::new(9.0, 3.0));
        assert!(r.shrunk(2.0).is_none());
        assert_eq!(r.inner_distance(Point::new(5.0, 1.5)), 1.5);
        assert_eq!(r.inner_distance(Point::new(-1.0, 1.5)), 0.0);
    }

    #[test]
    fn polygon_with_hole_has_area_and_containment() {
        let outer = Rect::new(Point::ZERO, Point::new(4.0, 4.0)).ring();
        let mut hole = Rect::new(Point::new(1.0, 1.0), Point::new(2.0, 2.0)).ring();
        hole.reverse();
        let p = Polygon::new(outer, vec![hole]);
        assert!((p.area() - 15.0).abs() < 1e-12);
        assert_eq!(
            p.containment(Point::new(1.5, 1.5), EPS),
            Containment::Outside
        );
        assert_eq!(
            p.containment(Point::new(3.0, 3.0), EPS),
            Containment::Inside
        );
        assert_eq!(
            p.containment(Point::new(1.0, 1.5), EPS),
            Containment::Boundary
        );
    }
}
