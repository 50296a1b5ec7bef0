//! Operations on closed rings (polygon boundaries stored without a repeated first point).

use super::predicates::{
    SegmentIntersection, distance_point_segment, orient, segment_intersection, segments_cross,
};
use super::{Point, Rect, ring_edges};

/// Signed area by the shoelace formula: positive for counter-clockwise rings.
pub fn signed_area(ring: &[Point]) -> f64 {
    let n = ring.len();
    if n < 3 {
        return 0.0;
    }
    // Shift to the first point to cut round-off on maps far from the origin.
    let o = ring[0];
    let mut twice = 0.0;
    for i in 1..n - 1 {
        twice += orient(o, ring[i], ring[i + 1]);
    }
    twice / 2.0
}

/// Length of the closed ring.
pub fn ring_perimeter(ring: &[Point]) -> f64 {
    ring_edges(ring).map(|(a, b)| a.distance(b)).sum()
}

/// Where a point lies relative to a ring's enclosed region.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Containment {
    Inside,
    /// Within the tolerance of an edge.
    Boundary,
    Outside,
}

/// Point-in-ring test (crossing number), orientation-independent; points within `tol` of an
/// edge are [`Containment::Boundary`].
pub fn point_in_ring(p: Point, ring: &[Point], tol: f64) -> Containment {
    classify(p, tol, ring_edges(ring))
}

/// The crossing-number test over `edges`: [`Containment::Boundary`] if one is within `tol`
/// of `p`, else inside iff an odd number of them cross the ray to the right of `p`.
fn classify(p: Point, tol: f64, edges: impl Iterator<Item = (Point, Point)>) -> Containment {
    let mut inside = false;
    for (a, b) in edges {
        let near = p.x >= a.x.min(b.x) - tol
            && p.x <= a.x.max(b.x) + tol
            && p.y >= a.y.min(b.y) - tol
            && p.y <= a.y.max(b.y) + tol;
        if near && distance_point_segment(p, a, b) <= tol {
            return Containment::Boundary;
        }
        if (a.y > p.y) != (b.y > p.y) {
            let x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
            if x > p.x {
                inside = !inside;
            }
        }
    }
    if inside {
        Containment::Inside
    } else {
        Containment::Outside
    }
}

/// A ring's edges bucketed by horizontal stripes, for [`point_in_ring`] on many points: a
/// point meets only the edges of its own stripe, which hold every edge that spans its y or
/// comes within the tolerance of it.
pub struct RingStripes<'a> {
    ring: &'a [Point],
    min_y: f64,
    height: f64,
    tol: f64,
    /// Edge start indices per stripe, in ring order.
    stripes: Vec<Vec<usize>>,
}

impl<'a> RingStripes<'a> {
    /// Indexes `ring` for queries with tolerance `tol`.
    pub fn new(ring: &'a [Point], tol: f64) -> Self {
        let n = ring.len();
        let (min_y, max_y) = ring
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(p.y), hi.max(p.y))
            });
        let count = ((n as f64).sqrt().ceil() as usize).clamp(1, 4096);
        let height = ((max_y - min_y) / count as f64).max(f64::MIN_POSITIVE);
        let mut stripes = vec![Vec::new(); count];
        if n > 0 {
            for (k, (a, b)) in ring_edges(ring).enumerate() {
                let lo = ((a.y.min(b.y) - tol - min_y) / height).floor().max(0.0) as usize;
                let hi = ((a.y.max(b.y) + tol - min_y) / height).floor().max(0.0) as usize;
                for stripe in &mut stripes[lo.min(count - 1)..=hi.min(count - 1)] {
                    stripe.push(k);
                }
            }
        }
        Self {
            ring,
            min_y,
            height,
            tol,
            stripes,
        }
    }

    /// [`point_in_ring`]`(p, ring, tol)`, looking only at `p`'s stripe (the nearest one when
    /// `p` is outside the ring's y range: no edge crosses its ray there, only nearness counts).
    pub fn containment(&self, p: Point) -> Containment {
        let n = self.ring.len();
        if n == 0 {
            return Containment::Outside;
        }
        let last = (self.stripes.len() - 1) as f64;
        // A NaN y clamps to NaN, which casts to stripe 0.
        let stripe = ((p.y - self.min_y) / self.height).floor().clamp(0.0, last) as usize;
        let edges = self.stripes[stripe].iter();
        classify(
            p,
            self.tol,
            edges.map(|&k| (self.ring[k], self.ring[(k + 1) % n])),
        )
    }
}

/// True when the ring is a simple polygon: at least three vertices, non-zero area, and no two
/// edges meet except consecutive ones at their shared vertex (within `tol`).
pub fn ring_is_simple(ring: &[Point], tol: f64) -> bool {
    let n = ring.len();
    if n < 3 || signed_area(ring).abs() <= tol * tol {
        return false;
    }
    let edges: Vec<(Point, Point)> = ring_edges(ring).collect();
    if edges.iter().any(|&(a, b)| a.distance(b) <= tol) {
        return false;
    }
    // Only edges whose boxes overlap can meet (within `tol`).
    !super::overlapping_pairs(&edges, tol, |i, j| {
        let ((a, b), (c, d)) = (edges[i], edges[j]);
        let adjacent_after = j == i + 1;
        let adjacent_before = i == 0 && j == n - 1;
        match segment_intersection(a, b, c, d, tol) {
            None => false,
            Some(SegmentIntersection::Overlap(..)) => true,
            Some(SegmentIntersection::Point(x)) => {
                let shared = if adjacent_after {
                    Some(b)
                } else if adjacent_before {
                    Some(a)
                } else {
                    None
                };
                !matches!(shared, Some(v) if x.distance(v) <= tol)
            }
        }
    })
}

/// True when the region of ring `inner` lies within the region of ring `outer` (closed sets,
/// either orientation): every vertex of `inner` is inside or on `outer`, and no edge of one
/// crosses an edge of the other. For simple rings that is exactly region containment.
pub fn region_within(inner: &[Point], outer: &[Point], tol: f64) -> bool {
    let stripes = RingStripes::new(outer, tol);
    if inner
        .iter()
        .any(|&p| stripes.containment(p) == Containment::Outside)
    {
        return false;
    }
    let inner_edges: Vec<(Point, Point)> = ring_edges(inner).collect();
    let outer_edges: Vec<(Point, Point)> = ring_edges(outer).collect();
    !super::overlapping_pairs_between(&inner_edges, &outer_edges, tol, |i, j| {
        let ((a, b), (c, d)) = (inner_edges[i], outer_edges[j]);
        segments_cross(a, b, c, d, tol)
    })
}

/// The ring clipped to an axis-aligned rectangle (Sutherland–Hodgman). For a simple ring the
/// result may contain zero-width slivers along the rectangle's sides, but its signed area is
/// exactly that of the intersection, which is what it is used for.
pub fn clip_ring_to_rect(ring: &[Point], rect: &Rect) -> Vec<Point> {
    // (normal axis, sign, bound): keep points with sign·coord ≤ sign·bound.
    let planes = [
        (0, -1.0, rect.min.x),
        (0, 1.0, rect.max.x),
        (1, -1.0, rect.min.y),
        (1, 1.0, rect.max.y),
    ];
    let mut pts = ring.to_vec();
    for (axis, sign, bound) in planes {
        if pts.is_empty() {
            break;
        }
        let inside = |p: &Point| sign * p[axis] <= sign * bound;
        let mut out = Vec::with_capacity(pts.len() + 4);
        for i in 0..pts.len() {
            let (a, b) = (pts[i], pts[(i + 1) % pts.len()]);
            let cut = |a: Point, b: Point| {
                let t = (bound - a[axis]) / (b[axis] - a[axis]);
                a + (b - a) * t
            };
            match (inside(&a), inside(&b)) {
                (true, true) => out.push(b),
                (true, false) => out.push(cut(a, b)),
                (false, true) => {
                    out.push(cut(a, b));
                    out.push(b);
                }
                (false, false) => {}
            }
        }
        pts = out;
    }
    pts
}

/// Convex hull (Andrew's monotone chain), counter-clockwise, without collinear points.
pub fn convex_hull(points: &[Point]) -> Vec<Point> {
    let mut pts: Vec<Point> = points.to_vec();
    pts.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    pts.dedup();
    if pts.len() < 3 {
        return pts;
    }
    let mut hull: Vec<Point> = Vec::with_capacity(2 * pts.len());
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &Point>> = if pass == 0 {
            Box::new(pts.iter())
        } else {
            Box::new(pts.iter().rev())
        };
        for &p in iter {
            while hull.len() >= start + 2
                && orient(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0
            {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    hull
}

/// Indices `(i, j)`, `i < j`, of two points of `points` farthest apart (the set's diameter):
/// the start of the Douglas–Peucker split on closed curves (paper §3). The search runs over the
/// convex hull only, so it costs O(n log n + h²).
pub fn farthest_pair(points: &[Point]) -> Option<(usize, usize)> {
    if points.len() < 2 {
        return None;
    }
    let hull = convex_hull(points);
    let mut best = (hull[0], hull[hull.len().min(2) - 1], -1.0);
    for (k, &a) in hull.iter().enumerate() {
        for &b in &hull[k + 1..] {
            let d = a.distance_squared(b);
            if d > best.2 {
                best = (a, b, d);
            }
        }
    }
    let i = points.iter().position(|&p| p == best.0)?;
    let j = points.iter().position(|&p| p == best.1)?;
    Some((i.min(j), i.max(j)))
}

/// Removes vertices that repeat their predecessor or lie on the segment joining their
/// neighbours (within `tol`); the region is unchanged. Never goes below three vertices.
pub fn remove_collinear(ring: &[Point], tol: f64) -> Vec<Point> {
    let mut pts = ring.to_vec();
    loop {
        let n = pts.len();
        if n <= 3 {
            return pts;
        }
        let redundant = (0..n).find(|&i| {
            let (a, b, c) = (pts[(i + n - 1) % n], pts[i], pts[(i + 1) % n]);
            b.distance(a) <= tol || distance_point_segment(b, a, c) <= tol
        });
        match redundant {
            Some(i) => {
                pts.remove(i);
            }
            None => return pts,
        }
    }
}

/// A point strictly inside a simple ring's region (for a representative point of an obstacle):
/// the middle of the widest inside interval of a horizontal scan line between two vertex
/// heights. `None` for a ring without area.
pub fn interior_point(ring: &[Point]) -> Option<Point> {
    let mut ys: Vec<f64> = ring.iter().map(|p| p.y).collect();
    ys.sort_by(f64::total_cmp);
    ys.dedup();
    if ys.len() < 2 {
        return None;
    }
    let mid = ys.len() / 2;
    let y = (ys[mid - 1] + ys[mid]) / 2.0;
    let mut xs: Vec<f64> = ring_edges(ring)
        .filter(|(a, b)| (a.y > y) != (b.y > y))
        .map(|(a, b)| a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y))
        .collect();
    xs.sort_by(f64::total_cmp);
    xs.chunks_exact(2)
        .max_by(|a, b| (a[1] - a[0]).total_cmp(&(b[1] - b[0])))
        .filter(|w| w[1] > w[0])
        .map(|w| Point::new((w[0] + w[1]) / 2.0, y))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> Vec<Point> {
        vec![
            Point::new(0., 0.),
            Point::new(1., 0.),
            Point::new(1., 1.),
            Point::new(0., 1.),
        ]
    }

    #[test]
    fn area_sign_follows_orientation() {
        let mut s = square();
        assert_eq!(signed_area(&s), 1.0);
        s.reverse();
        assert_eq!(signed_area(&s), -1.0);
    }

    #[test]
    fn bow_tie_is_not_simple() {
        let bow = vec![
            Point::new(0., 0.),
            Point::new(1., 1.),
            Point::new(1., 0.),
            Point::new(0., 1.),
        ];
        assert!(!ring_is_simple(&bow, 1e-9));
        assert!(ring_is_simple(&square(), 1e-9));
    }

    #[test]
    fn ring_touching_itself_is_not_simple() {
        // Two squares sharing the corner (1, 1).
        let ring = vec![
            Point::new(0., 0.),
            Point::new(1., 0.),
            Point::new(1., 1.),
            Point::new(2., 1.),
            Point::new(2., 2.),
            Point::new(1., 2.),
            Point::new(1., 1.),
            Point::new(0., 1.),
        ];
        assert!(!ring_is_simple(&ring, 1e-9));
    }

    #[test]
    fn stripes_agree_with_point_in_ring() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        // A star-shaped ring with 40 spikes, probed inside, outside, on edges and at vertices.
        let ring: Vec<Point> = (0..80)
            .map(|k| {
                let a = k as f64 * std::f64::consts::TAU / 80.0;
                let r = if k % 2 == 0 { 5.0 } else { 3.0 };
                Point::new(r * a.cos(), r * a.sin())
            })
            .collect();
        let stripes = RingStripes::new(&ring, 1e-9);
        let mut probes: Vec<Point> = (0..2000)
            .map(|_| Point::new(rng.random_range(-6.0..6.0), rng.random_range(-6.0..6.0)))
            .collect();
        probes.extend(ring.iter().copied());
        probes.extend(ring_edges(&ring).map(|(a, b)| (a + b) / 2.0));
        for p in probes {
            assert_eq!(
                stripes.containment(p),
                point_in_ring(p, &ring, 1e-9),
                "{p:?}"
            );
        }
    }

    #[test]
    fn point_in_ring_sees_inside_boundary_outside() {
        let s = square();
        assert_eq!(
            point_in_ring(Point::new(0.5, 0.5), &s, 1e-9),
            Containment::Inside
        );
        assert_eq!(
            point_in_ring(Point::new(1.0, 0.5), &s, 1e-9),
            Containment::Boundary
        );
        assert_eq!(
            point_in_ring(Point::new(1.5, 0.5), &s, 1e-9),
            Containment::Outside
        );
    }

    #[test]
    fn region_within_sees_nesting_and_crossing() {
        let big = vec![
            Point::new(-1., -1.),
            Point::new(2., -1.),
            Point::new(2., 2.),
            Point::new(-1., 2.),
        ];
        assert!(region_within(&square(), &big, 1e-9));
        assert!(!region_within(&big, &square(), 1e-9));
        assert!(region_within(&square(), &square(), 1e-9));
        // A notch cutting across the square with every square corner still inside.
        let notched = vec![
            Point::new(-1., -1.),
            Point::new(0.4, -1.),
            Point::new(0.4, 3.),
            Point::new(0.6, 3.),
            Point::new(0.6, -1.),
            Point::new(2., -1.),
            Point::new(2., 4.),
            Point::new(-1., 4.),
        ];
        assert!(!region_within(&square(), &notched, 1e-9));
    }

    #[test]
    fn clipping_keeps_the_area_inside() {
        let rect = Rect::new(Point::new(0.5, 0.0), Point::new(3.0, 0.5));
        let clipped = clip_ring_to_rect(&square(), &rect);
        assert!((signed_area(&clipped) - 0.25).abs() < 1e-12);
    }

    #[test]
    fn hull_and_diameter() {
        let pts = vec![
            Point::new(0., 0.),
            Point::new(2., 0.5),
            Point::new(4., 0.),
            Point::new(2., 1.),
            Point::new(2., 0.2),
        ];
        assert_eq!(convex_hull(&pts).len(), 3);
        assert_eq!(farthest_pair(&pts), Some((0, 2)));
    }

    #[test]
    fn collinear_vertices_are_removed() {
        let ring = vec![
            Point::new(0., 0.),
            Point::new(0.5, 0.),
            Point::new(1., 0.),
            Point::new(1., 1.),
            Point::new(0., 1.),
            Point::new(0., 0.5),
        ];
        assert_eq!(remove_collinear(&ring, 1e-9).len(), 4);
    }

    #[test]
    fn interior_points_lie_inside() {
        let u = vec![
            Point::new(0.0, 0.0),
            Point::new(3.0, 0.0),
            Point::new(3.0, 3.0),
            Point::new(2.0, 3.0),
            Point::new(2.0, 1.0),
            Point::new(1.0, 1.0),
            Point::new(1.0, 3.0),
            Point::new(0.0, 3.0),
        ];
        let p = interior_point(&u).unwrap();
        assert_eq!(point_in_ring(p, &u, 1e-9), Containment::Inside, "{p:?}");
        let mut cw = u.clone();
        cw.reverse();
        assert_eq!(
            point_in_ring(interior_point(&cw).unwrap(), &u, 1e-9),
            Containment::Inside
        );
        assert!(interior_point(&[Point::ZERO, Point::new(1.0, 0.0)]).is_none());
    }
}
