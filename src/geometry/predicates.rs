//! Point, line and segment predicates, robust to collinear and touching cases with an explicit
//! tolerance.

use super::Point;

/// The 2D cross product `a.x·b.y − a.y·b.x`.
pub fn cross(a: Point, b: Point) -> f64 {
    a.perp_dot(b)
}

/// Twice the signed area of triangle `abc`: > 0 when `c` is left of `a → b`.
pub fn orient(a: Point, b: Point, c: Point) -> f64 {
    cross(b - a, c - a)
}

/// Distance from `p` to the closed segment `ab` (a point when `a == b`).
pub fn distance_point_segment(p: Point, a: Point, b: Point) -> f64 {
    let ab = b - a;
    let len2 = ab.length_squared();
    if len2 == 0.0 {
        return p.distance(a);
    }
    let t = ((p - a).dot(ab) / len2).clamp(0.0, 1.0);
    p.distance(a + ab * t)
}

/// Distance from the closed segment `ab` to the closed polygon region `poly` (0 when the
/// segment touches, crosses or lies inside it).
pub fn distance_segment_polygon(a: Point, b: Point, poly: &super::Polygon) -> f64 {
    if poly.containment(a, 0.0) != super::Containment::Outside {
        return 0.0;
    }
    let mut best = f64::INFINITY;
    for (c, d) in poly.edges() {
        if segments_cross(a, b, c, d, 0.0) {
            return 0.0;
        }
        best = best
            .min(distance_point_segment(a, c, d))
            .min(distance_point_segment(b, c, d))
            .min(distance_point_segment(c, a, b))
            .min(distance_point_segment(d, a, b));
    }
    best
}

/// The part of segment `a → b` inside the closed rectangle `r` (Liang–Barsky), or `None`.
pub fn clip_segment(a: Point, b: Point, r: super::Rect) -> Option<(Point, Point)> {
    let d = b - a;
    let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
    for (p, q) in [
        (-d.x, a.x - r.min.x),
        (d.x, r.max.x - a.x),
        (-d.y, a.y - r.min.y),
        (d.y, r.max.y - a.y),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    (t0 <= t1).then(|| (a + d * t0, a + d * t1))
}

/// Intersection of the infinite lines `p + s·d` and `q + t·e`; `None` when they are parallel
/// (|sin angle| below 1e-12).
pub fn line_intersection(p: Point, d: Point, q: Point, e: Point) -> Option<Point> {
    let denom = cross(d, e);
    if denom.abs() <= 1e-12 * d.length() * e.length() {
        return None;
    }
    let s = cross(q - p, e) / denom;
    Some(p + d * s)
}

/// True when segments `ab` and `cd` cross at a single point interior to both (each one's end
/// points strictly on opposite sides of the other's line, beyond `tol`). Touching, overlapping
/// and end-point contacts are not crossings.
pub fn segments_cross(a: Point, b: Point, c: Point, d: Point, tol: f64) -> bool {
    let side = |p: Point, q: Point, r: Point| {
        let len = (q - p).length();
        let o = if len > 0.0 {
            orient(p, q, r) / len
        } else {
            0.0
        };
        if o > tol {
            1
        } else if o < -tol {
            -1
        } else {
            0
        }
    };
    let (s1, s2) = (side(a, b, c), side(a, b, d));
    let (s3, s4) = (side(c, d, a), side(c, d, b));
    s1 * s2 < 0 && s3 * s4 < 0
}

/// How two closed segments meet.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SegmentIntersection {
    /// They meet in one point: a proper crossing or a touch at an end point.
    Point(Point),
    /// They are collinear and overlap along a stretch from the first point to the second.
    Overlap(Point, Point),
}

/// Where closed segments `ab` and `cd` meet, with points within `tol` of a segment counted as on
/// it; `None` when they are apart.
pub fn segment_intersection(
    a: Point,
    b: Point,
    c: Point,
    d: Point,
    tol: f64,
) -> Option<SegmentIntersection> {
    // Every point reported below is within `tol` of both segments, so boxes more than 2·tol
    // apart cannot meet: a cheap early out that changes no answer.
    let reach = 2.0 * tol;
    if a.x.min(b.x) > c.x.max(d.x) + reach
        || c.x.min(d.x) > a.x.max(b.x) + reach
        || a.y.min(b.y) > c.y.max(d.y) + reach
        || c.y.min(d.y) > a.y.max(b.y) + reach
    {
        return None;
    }
    let r = b - a;
    let s = d - c;
    let denom = cross(r, s);
    let rl = r.length();
    let sl = s.length();
    if denom.abs() > tol * (rl + sl).max(1.0) * 1e-3 {
        let t = cross(c - a, s) / denom;
        let u = cross(c - a, r) / denom;
        let tt = if rl > 0.0 { tol / rl } else { 0.0 };
        let tu = if sl > 0.0 { tol / sl } else { 0.0 };
        if t >= -tt && t <= 1.0 + tt && u >= -tu && u <= 1.0 + tu {
            return Some(SegmentIntersection::Point(a + r * t.clamp(0.0, 1.0)));
        }
        // Nearly parallel but not overlapping: fall through to the distance checks below so a
        // touch at an end point within `tol` is still reported.
    }
    // Parallel (or nearly): overlap or touching end points.
    let touching: Vec<Point> = [
        (a, distance_point_segment(a, c, d)),
        (b, distance_point_segment(b, c, d)),
        (c, distance_point_segment(c, a, b)),
        (d, distance_point_segment(d, a, b)),
    ]
    .into_iter()
    .filter(|&(_, dist)| dist <= tol)
    .map(|(p, _)| p)
    .collect();
    match touching.as_slice() {
        [] => None,
        [p] => Some(SegmentIntersection::Point(*p)),
        pts => {
            // Collinear overlap: the two extreme points along the common direction.
            let dir = if rl > 0.0 {
                r / rl
            } else {
                s / sl.max(f64::MIN_POSITIVE)
            };
            let key = |p: &Point| p.dot(dir);
            let lo = pts.iter().copied().min_by(|p, q| key(p).total_cmp(&key(q)));
            let hi = pts.iter().copied().max_by(|p, q| key(p).total_cmp(&key(q)));
            match (lo, hi) {
                (Some(lo), Some(hi)) if lo.distance(hi) > tol => {
                    Some(SegmentIntersection::Overlap(lo, hi))
                }
                (Some(lo), _) => Some(SegmentIntersection::Point(lo)),
                _ => None,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(x: f64, y: f64) -> Point {
        Point::new(x, y)
    }

    #[test]
    fn crossing_segments_meet_in_one_point() {
        let hit = segment_intersection(p(0., 0.), p(2., 2.), p(0., 2.), p(2., 0.), 1e-9);
        assert_eq!(hit, Some(SegmentIntersection::Point(p(1., 1.))));
    }

    #[test]
    fn touching_and_disjoint_segments() {
        let touch = segment_intersection(p(0., 0.), p(1., 0.), p(1., 0.), p(1., 1.), 1e-9);
        assert_eq!(touch, Some(SegmentIntersection::Point(p(1., 0.))));
        assert_eq!(
            segment_intersection(p(0., 0.), p(1., 0.), p(0., 1.), p(1., 1.), 1e-9),
            None
        );
        // Nearly parallel, apart.
        assert_eq!(
            segment_intersection(p(0., 0.), p(10., 0.), p(0., 1e-3), p(10., 2e-3), 1e-9),
            None
        );
    }

    #[test]
    fn collinear_overlap_is_reported() {
        let hit = segment_intersection(p(0., 0.), p(2., 0.), p(1., 0.), p(3., 0.), 1e-9);
        assert_eq!(
            hit,
            Some(SegmentIntersection::Overlap(p(1., 0.), p(2., 0.)))
        );
    }

    #[test]
    fn proper_crossings_exclude_touches() {
        assert!(segments_cross(
            p(0., 0.),
            p(2., 2.),
            p(0., 2.),
            p(2., 0.),
            1e-9
        ));
        assert!(!segments_cross(
            p(0., 0.),
            p(1., 0.),
            p(1., 0.),
            p(1., 1.),
            1e-9
        ));
        assert!(!segments_cross(
            p(0., 0.),
            p(2., 0.),
            p(1., 0.),
            p(1., 1.),
            1e-9
        ));
        assert!(!segments_cross(
            p(0., 0.),
            p(2., 0.),
            p(1., 0.),
            p(3., 0.),
            1e-9
        ));
    }

    #[test]
    fn lines_intersect_unless_parallel() {
        let x = line_intersection(p(0., 0.), p(1., 0.), p(3., -1.), p(0., 1.)).unwrap();
        assert!((x - p(3., 0.)).length() < 1e-12);
        assert!(line_intersection(p(0., 0.), p(1., 0.), p(0., 1.), p(2., 0.)).is_none());
    }

    #[test]
    fn distance_to_segment_clamps_to_end_points() {
        assert_eq!(distance_point_segment(p(3., 4.), p(0., 0.), p(0., 0.)), 5.0);
        assert_eq!(
            distance_point_segment(p(-3., 4.), p(0., 0.), p(2., 0.)),
            5.0
        );
        assert_eq!(distance_point_segment(p(1., 2.), p(0., 0.), p(2., 0.)), 2.0);
    }
}
