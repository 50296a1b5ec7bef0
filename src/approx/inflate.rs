//! Configuration space: mDP polygons grown by the robot radius R (paper §6.1), so the robot can
//! be planned for as a point (the Maklink graph's assumption, §2).
//!
//! The grown polygon is the union of the polygon itself, a rectangle of width R on the outer
//! side of every edge, and at every convex corner a fan that *circumscribes* the corner's arc of
//! radius R (tangent lines every ≤ `max_join_angle`; one mitre when the turn is small). So it
//! contains the true disc-swept set (the Minkowski sum with the disc) and exceeds it only at
//! corners, by at most R·(1/cos(max_join_angle/2) − 1). Reflex corners need nothing: the two
//! edge rectangles already cover them. Grown polygons that overlap are merged by the same union,
//! and the merged ones are clipped to the workspace shrunk by R (the robot centre's workspace).

use crate::geometry::geo_bridge::{from_geo, ring_to_geo, to_geo};
use crate::geometry::{
    Containment, EPS, Point, Polygon, Rect, bounding_box, cross, remove_collinear, ring_edges,
};

/// Parameters of the inflation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InflateParams {
    /// Robot radius R, m (≥ 0).
    pub robot_radius: f64,
    /// Largest angle one tangent segment of a corner arc may span, rad.
    pub max_join_angle: f64,
    /// Extra growth, m, absorbing the ~1e-7 m snapping of the boolean union.
    pub margin: f64,
}

impl InflateParams {
    pub fn new(robot_radius: f64) -> Self {
        Self {
            robot_radius,
            max_join_angle: std::f64::consts::FRAC_PI_4,
            margin: crate::geometry::tol::UNION_MARGIN,
        }
    }

    /// How far each polygon is grown: R plus the margin (0 for a point robot).
    pub fn grow(&self) -> f64 {
        if self.robot_radius > 0.0 {
            self.robot_radius + self.margin
        } else {
            0.0
        }
    }

    /// The most the grown polygon exceeds the true disc-swept set (at convex corners), plus
    /// the margin: R·(1/cos(max_join_angle/2) − 1) + margin.
    pub fn corner_excess(&self) -> f64 {
        self.corner_excess_at(self.max_join_angle)
    }

    /// [`Self::corner_excess`] for fans of at most `join_angle` per tangent segment.
    pub fn corner_excess_at(&self, join_angle: f64) -> f64 {
        self.robot_radius * (1.0 / (join_angle / 2.0).cos() - 1.0) + self.margin
    }
}

/// One connected configuration-space obstacle.
#[derive(Debug, Clone, PartialEq)]
pub struct CspaceObstacle {
    /// The merged grown polygon, unclipped: every boundary point is ≥ R from the obstacles.
    pub polygon: Polygon,
    /// Indices of the mDP polygons (obstacles) it contains.
    pub members: Vec<usize>,
    /// `polygon` clipped to the robot centre's workspace; what planners treat as blocked
    /// (besides everything outside the workspace). Clipping may split it into pieces.
    pub clipped: Vec<Polygon>,
}

/// The configuration space of a disc robot.
#[derive(Debug, Clone, PartialEq)]
pub struct Cspace {
    /// The map rectangle shrunk by R (plus the margin): where the robot centre may be.
    pub workspace: Rect,
    pub obstacles: Vec<CspaceObstacle>,
    pub robot_radius: f64,
    /// The free space: `workspace` minus the obstacles, one polygon per connected component
    /// (exterior counter-clockwise, holes clockwise). Planners take the free space from here,
    /// so they all see exactly the same boundary coordinates.
    pub free: Vec<Polygon>,
}

/// Why the configuration space cannot be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InflateError {
    #[error("robot radius must be a finite number ≥ 0 m, got {0}")]
    BadRadius(f64),
    #[error("robot radius {radius} m leaves no room in the {width} × {height} m map")]
    NoRoom {
        radius: f64,
        width: f64,
        height: f64,
    },
}

/// Grows every mDP polygon by the robot radius, merges overlapping ones, and clips them to the
/// workspace shrunk by R. With R = 0 the polygons are only merged and clipped.
pub fn inflate(
    polygons: &[Polygon],
    workspace: Rect,
    params: &InflateParams,
) -> Result<Cspace, InflateError> {
    inflate_joined(polygons, &FineFans::default(), workspace, params)
}

/// Where corner fans are finer than the inflation's `max_join_angle`: at the vertices within
/// `reach` of one of a polygon's `points` (stage 2b's refined stretches), so the corners near a
/// passage exceed the disc-swept set by less, and every other corner keeps its few vertices;
/// finer still near a [`FanSpot`] (a passage less than a pixel wider than 2R).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FineFans {
    /// The finer join angle, rad.
    pub join_angle: f64,
    /// How far from a point a vertex gets it, m.
    pub reach: f64,
    /// Per polygon, the points near which its fans are fine (empty: none).
    pub points: Vec<Vec<Point>>,
    /// Single points near which every polygon's fans are finer still.
    pub spots: Vec<FanSpot>,
}

/// A point near which the corner fans of every polygon take at most `join_angle` per tangent
/// segment: at the vertices within `reach` of `at`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FanSpot {
    pub at: Point,
    pub reach: f64,
    pub join_angle: f64,
}

impl FineFans {
    /// The fine join angle at vertex `v` of polygon `polygon`, if it has one (the finest of
    /// the stretches' and the spots' that reach it).
    pub fn at(&self, polygon: usize, v: Point) -> Option<f64> {
        let r2 = self.reach * self.reach;
        let stretch = self
            .points
            .get(polygon)
            .is_some_and(|points| points.iter().any(|q| q.distance_squared(v) <= r2))
            .then_some(self.join_angle);
        self.spots
            .iter()
            .filter(|s| s.at.distance_squared(v) <= s.reach * s.reach)
            .map(|s| s.join_angle)
            .chain(stretch)
            .reduce(f64::min)
    }
}

/// [`inflate`] with finer corner fans where `fans` says (stage 2b).
pub fn inflate_joined(
    polygons: &[Polygon],
    fans: &FineFans,
    workspace: Rect,
    params: &InflateParams,
) -> Result<Cspace, InflateError> {
    let r = params.robot_radius;
    if !(r.is_finite() && r >= 0.0) {
        return Err(InflateError::BadRadius(r));
    }
    // The walls keep the same margin as the obstacles, so round-off cannot bring the free
    // space closer than R to either.
    let grow = params.grow();
    let inner = workspace.shrunk(grow).ok_or(InflateError::NoRoom {
        radius: r,
        width: workspace.width(),
        height: workspace.height(),
    })?;
    let mut pieces: Vec<geo::Polygon<f64>> = Vec::new();
    let mut rings: Vec<Vec<Point>> = Vec::new();
    for (k, poly) in polygons.iter().enumerate() {
        pieces.push(to_geo(poly));
        if grow > 0.0 {
            rings.clear();
            let join = |v: Point| fans.at(k, v).unwrap_or(params.max_join_angle);
            for ring in std::iter::once(&poly.exterior).chain(&poly.holes) {
                swept_pieces(ring, grow, &join, &mut rings);
            }
            pieces.extend(rings.iter().map(|r| ring_to_geo(r)));
        }
    }
    let merged = geo::unary_union(&pieces);
    let inner_geo = to_geo(&Polygon::new(inner.ring(), vec![]));
    // Each polygon by the x of its first vertex, so an obstacle tests only the polygons whose
    // first vertex is in its box (not all of them: that was quadratic on speckled maps).
    let mut firsts: Vec<(f64, usize)> = polygons
        .iter()
        .enumerate()
        .filter_map(|(k, p)| p.exterior.first().map(|v| (v.x, k)))
        .collect();
    firsts.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut obstacles: Vec<CspaceObstacle> = merged
        .0
        .iter()
        .map(|g| {
            let polygon = tidy(from_geo(g));
            let bounds = bounding_box(&polygon.exterior);
            // Only an obstacle reaching the workspace's shrunk border needs clipping.
            let inside = bounds.is_some_and(|b| {
                b.min.x > inner.min.x
                    && b.min.y > inner.min.y
                    && b.max.x < inner.max.x
                    && b.max.y < inner.max.y
            });
            let clipped = if inside {
                vec![polygon.clone()]
            } else {
                geo::BooleanOps::intersection(g, &inner_geo)
                    .0
                    .iter()
                    .map(|c| tidy(from_geo(c)))
                    .filter(|c| c.area() > EPS)
                    .collect()
            };
            let mut members: Vec<usize> = match bounds {
                Some(b) => {
                    let lo = firsts.partition_point(|f| f.0 < b.min.x - 1e-6);
                    firsts[lo..]
                        .iter()
                        .take_while(|f| f.0 <= b.max.x + 1e-6)
                        .map(|f| f.1)
                        .filter(|&k| {
                            let v = polygons[k].exterior[0];
                            v.y >= b.min.y - 1e-6
                                && v.y <= b.max.y + 1e-6
                                && polygon.containment(v, 1e-6) != Containment::Outside
                        })
                        .collect()
                }
                None => Vec::new(),
            };
            members.sort_unstable();
            CspaceObstacle {
                polygon,
                members,
                clipped,
            }
        })
        .collect();
    obstacles.sort_by_key(|o| o.members.first().copied().unwrap_or(usize::MAX));
    let free = geo::BooleanOps::difference(&inner_geo, &merged)
        .0
        .iter()
        .map(|g| tidy(from_geo(g)))
        .filter(|p| p.area() > EPS)
        .collect();
    Ok(Cspace {
        workspace: inner,
        obstacles,
        robot_radius: r,
        free,
    })
}

/// Drops collinear and repeated vertices the union leaves behind.
fn tidy(p: Polygon) -> Polygon {
    Polygon::new(
        remove_collinear(&p.exterior, EPS),
        p.holes.iter().map(|h| remove_collinear(h, EPS)).collect(),
    )
}

/// The pieces whose union with the ring's region is its region grown by `r`: an outer
/// rectangle per edge and a circumscribing fan per convex corner (all counter-clockwise).
pub(super) fn swept_pieces(
    ring: &[Point],
    r: f64,
    max_join_angle: &dyn Fn(Point) -> f64,
    out: &mut Vec<Vec<Point>>,
) {
    let n = ring.len();
    for (a, b) in ring_edges(ring) {
        let t = (b - a).normalize_or_zero();
        let normal = Point::new(t.y, -t.x) * r;
        out.push(vec![a, a + normal, b + normal, b]);
    }
    for k in 0..n {
        let (p, v, q) = (ring[(k + n - 1) % n], ring[k], ring[(k + 1) % n]);
        let (t0, t1) = ((v - p).normalize_or_zero(), (q - v).normalize_or_zero());
        if cross(t0, t1) <= 0.0 && t0.dot(t1) > -1.0 + 1e-12 {
            continue; // reflex or straight: covered by the edge rectangles
        }
        out.push(corner_fan(v, t0, t1, r, max_join_angle(v)));
    }
}

/// The fan at a convex corner `v` (incoming direction `t0`, outgoing `t1`): `v`, then the
/// vertices of tangent lines to the circle of radius `r` from the outward normal of `t0` to
/// that of `t1`, each spanning at most `max_join_angle`.
fn corner_fan(v: Point, t0: Point, t1: Point, r: f64, max_join_angle: f64) -> Vec<Point> {
    let (n0, n1) = (Point::new(t0.y, -t0.x), Point::new(t1.y, -t1.x));
    let start = n0.y.atan2(n0.x);
    let mut turn = n1.y.atan2(n1.x) - start;
    while turn <= 0.0 {
        turn += std::f64::consts::TAU;
    }
    let steps = (turn / max_join_angle).ceil().max(1.0) as usize;
    let phi = turn / steps as f64;
    let reach = r / (phi / 2.0).cos();
    let mut fan = Vec::with_capacity(steps + 3);
    fan.push(v);
    fan.push(v + n0 * r);
    for j in 0..steps {
        let a = start + (j as f64 + 0.5) * phi;
        fan.push(v + Point::new(a.cos(), a.sin()) * reach);
    }
    fan.push(v + n1 * r);
    fan
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::distance_point_segment;

    fn square(x: f64, y: f64, s: f64) -> Polygon {
        Polygon::new(
            Rect::new(Point::new(x, y), Point::new(x + s, y + s)).ring(),
            vec![],
        )
    }

    fn distance_to_polygon(p: Point, poly: &Polygon) -> f64 {
        if poly.containment(p, 0.0) != Containment::Outside {
            return 0.0;
        }
        poly.edges()
            .map(|(a, b)| distance_point_segment(p, a, b))
            .fold(f64::MAX, f64::min)
    }

    #[test]
    fn grown_square_keeps_the_radius_everywhere() {
        let ws = Rect::new(Point::ZERO, Point::new(20.0, 20.0));
        let sq = square(5.0, 5.0, 2.0);
        let cs = inflate(std::slice::from_ref(&sq), ws, &InflateParams::new(0.5)).unwrap();
        assert_eq!(cs.obstacles.len(), 1);
        let grown = &cs.obstacles[0].polygon;
        for (a, b) in grown.edges() {
            for s in 0..=20 {
                let p = a + (b - a) * (s as f64 / 20.0);
                assert!(distance_to_polygon(p, &sq) >= 0.5, "{p:?}");
            }
        }
        // Along the edges the offset is exact (to the margin).
        assert!((grown.bounding_box().unwrap().min.x - 4.5).abs() < 1e-5);
    }

    #[test]
    fn overlapping_obstacles_merge_and_clip_to_the_shrunk_workspace() {
        let ws = Rect::new(Point::ZERO, Point::new(20.0, 10.0));
        let polys = [
            square(2.0, 2.0, 2.0),
            square(4.6, 2.0, 2.0),
            square(0.0, 7.0, 1.0),
        ];
        let cs = inflate(&polys, ws, &InflateParams::new(0.5)).unwrap();
        assert_eq!(cs.obstacles.len(), 2);
        assert_eq!(cs.obstacles[0].members, vec![0, 1]);
        let corner = &cs.obstacles[1];
        assert_eq!(corner.members, vec![2]);
        let clip = corner.clipped[0].bounding_box().unwrap();
        assert!((clip.min.x - 0.5).abs() < 1e-6, "{clip:?}");
        let m = 0.5 + InflateParams::new(0.5).margin;
        assert_eq!(
            cs.workspace,
            Rect::new(Point::splat(m), Point::new(20.0 - m, 10.0 - m))
        );
    }

    #[test]
    fn bad_radius_is_rejected() {
        let ws = Rect::new(Point::ZERO, Point::new(2.0, 2.0));
        assert!(inflate(&[], ws, &InflateParams::new(-1.0)).is_err());
        assert!(inflate(&[], ws, &InflateParams::new(f64::NAN)).is_err());
        assert!(matches!(
            inflate(&[], ws, &InflateParams::new(1.0)),
            Err(InflateError::NoRoom { .. })
        ));
    }
}
