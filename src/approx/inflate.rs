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
//!
//! The union is local: polygons are grouped by overlapping boxes, and each group is merged on
//! its own (in parallel) on the integer grid one union of everything would use, so a speckled
//! map never holds all its pieces in one boolean operation and the result is the same, bit for
//! bit. The free space is assembled the same way, one border difference and one small one per
//! obstacle.

use crate::geometry::SegmentGrid;
use crate::geometry::geo_bridge::{from_geo, ring_to_geo, to_geo};
use crate::geometry::{
    Containment, EPS, Point, Polygon, Rect, RingStripes, bounding_box, cross, overlapping_pairs,
    overlapping_pairs_between, remove_collinear, ring_edges, signed_area,
};
use rayon::prelude::*;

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
    /// `polygon` clipped to the robot centre's workspace ([`CspaceObstacle::clipped`]);
    /// `None` when the polygon lies inside it (no copy: a speckled map has 250,000 of them).
    clipped: Option<Vec<Polygon>>,
}

impl CspaceObstacle {
    /// `polygon` clipped to the robot centre's workspace; what planners treat as blocked
    /// (besides everything outside the workspace). Clipping may split it into pieces.
    pub fn clipped(&self) -> &[Polygon] {
        match &self.clipped {
            Some(pieces) => pieces,
            None => std::slice::from_ref(&self.polygon),
        }
    }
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
    /// so they all see exactly the same boundary coordinates. Shared with the Maklink model
    /// built from it ([`crate::maklink::Maklink::free`]), not copied.
    pub free: std::sync::Arc<Vec<Polygon>>,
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
/// `reach` of one of a polygon's fine points (stage 2b's refined stretches), so the corners
/// near a passage exceed the disc-swept set by less, and every other corner keeps its few
/// vertices; finer still near a [`FanSpot`] (a passage less than a pixel wider than 2R).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FineFans {
    /// The finer join angle, rad.
    pub join_angle: f64,
    /// How far from a point a vertex gets it, m.
    reach: f64,
    /// Per polygon, the points near which its fans are fine (none: empty).
    points: Vec<FinePoints>,
    /// Single points near which every polygon's fans are finer still.
    pub spots: Vec<FanSpot>,
}

/// One polygon's fine points, bucketed when there are many: [`FineFans::at`] asks for every
/// vertex of the polygon, many times over in stage 2b, and a long refined stretch has
/// thousands of points (2,584 on one obstacle of the Willow Garage map).
#[derive(Debug, Clone, Default)]
struct FinePoints {
    points: Vec<Point>,
    /// Each point's box, grown by the reach (and a hair, for rounding), on a grid; `None`
    /// when the points are few enough to test one by one. Boxed: most polygons have no fine
    /// points at all, and an entry per polygon of a noisy 8000² map (245,000) would otherwise
    /// carry the grid's 112 bytes each.
    grid: Option<Box<SegmentGrid>>,
}

impl PartialEq for FinePoints {
    /// The same points (the grid follows from them).
    fn eq(&self, other: &Self) -> bool {
        self.points == other.points
    }
}

impl FinePoints {
    /// Below this many points, testing each is cheaper than the grid.
    const SCANNED: usize = 32;

    fn new(points: Vec<Point>, reach: f64) -> Self {
        let pad = Point::splat(reach * (1.0 + 1e-9) + 1e-12);
        let grid = (points.len() > Self::SCANNED)
            .then(|| bounding_box(&points))
            .flatten()
            .map(|b| {
                let area = Rect::new(b.min - pad, b.max + pad);
                Box::new(SegmentGrid::buckets_only(
                    points.len(),
                    |k| (points[k] - pad, points[k] + pad),
                    &area,
                ))
            });
        Self { points, grid }
    }

    /// Whether a point is within `reach` of `v` (`r2` = reach²): the points in `v`'s cell of
    /// the grid are a superset of those, and the same test picks them out.
    fn any_within(&self, v: Point, r2: f64) -> bool {
        let near = |q: &Point| q.distance_squared(v) <= r2;
        match &self.grid {
            Some(grid) => grid.any_near(v, v, |k| near(&self.points[k])),
            None => self.points.iter().any(near),
        }
    }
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
    /// No fine fans yet for `polygons` polygons: fine within `reach` of the points given later
    /// ([`Self::set_points`]), at `join_angle`.
    pub fn new(join_angle: f64, reach: f64, polygons: usize) -> Self {
        Self {
            join_angle,
            reach,
            points: vec![FinePoints::default(); polygons],
            spots: Vec::new(),
        }
    }

    /// How far from a fine point a vertex gets the fine join angle, m.
    pub fn reach(&self) -> f64 {
        self.reach
    }

    /// Makes `points` polygon `polygon`'s fine points (replacing any it had).
    pub fn set_points(&mut self, polygon: usize, points: Vec<Point>) {
        self.points[polygon] = FinePoints::new(points, self.reach);
    }

    /// Every polygon's fine points, polygon by polygon.
    pub fn points(&self) -> impl Iterator<Item = &Point> {
        self.points.iter().flat_map(|p| &p.points)
    }

    /// The fine join angle at vertex `v` of polygon `polygon`, if it has one (the finest of
    /// the stretches' and the spots' that reach it).
    pub fn at(&self, polygon: usize, v: Point) -> Option<f64> {
        let r2 = self.reach * self.reach;
        let stretch = self
            .points
            .get(polygon)
            .is_some_and(|points| points.any_within(v, r2))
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
    let inner_geo = to_geo(&Polygon::new(inner.ring(), vec![]));
    let pieces_of = |k: usize, out: &mut Vec<Vec<Point>>| {
        out.clear();
        if grow > 0.0 {
            let join = |v: Point| fans.at(k, v).unwrap_or(params.max_join_angle);
            let poly = &polygons[k];
            for ring in std::iter::once(&poly.exterior).chain(&poly.holes) {
                swept_pieces(ring, grow, &join, out);
            }
        }
    };
    // What each polygon's growth can reach: the box of it and its swept pieces.
    let reach: Vec<Option<Rect>> = polygons
        .par_iter()
        .enumerate()
        .map_init(Vec::new, |rings, (k, poly)| {
            pieces_of(k, rings);
            let outer = bounding_box(&poly.exterior)?;
            Some(
                rings
                    .iter()
                    .flatten()
                    .fold(outer, |b, &p| Rect::new(b.min.min(p), b.max.max(p))),
            )
        })
        .collect();
    let extent = reach
        .iter()
        .flatten()
        .copied()
        .reduce(|a, b| Rect::new(a.min.min(b.min), a.max.max(b.max)));
    let groups = overlapping_groups(&reach, extent.map_or(0.0, group_gap));
    let merge = MergeGroup {
        polygons,
        inner,
        inner_geo: &inner_geo,
        extent,
    };
    let mut merged: Vec<(CspaceObstacle, geo::Polygon<f64>)> = groups
        .par_iter()
        .map_init(Vec::new, |rings, members| {
            merge.run(members, &pieces_of, rings)
        })
        .flatten_iter()
        .collect();
    merged.sort_by_key(|(o, _)| o.members.first().copied().unwrap_or(usize::MAX));
    let free = std::sync::Arc::new(free_space(
        &merged,
        inner,
        &inner_geo,
        extent.map_or(0.0, group_gap),
    ));
    // Collected in place into `merged`'s allocation, which also held the geo polygons.
    let mut obstacles: Vec<CspaceObstacle> = merged.into_iter().map(|(o, _)| o).collect();
    obstacles.shrink_to_fit();
    Ok(Cspace {
        workspace: inner,
        obstacles,
        robot_radius: r,
        free,
    })
}

/// How far apart, m, two polygons' reaches may be and still be merged by one union: 1e-6 m,
/// or 8 steps of the boolean operation's integer grid over `extent` if that is more (the grid
/// has 2^30 steps across the larger side, rounded to a power of two), so two pieces that one
/// union over everything could join after snapping are never in two unions.
fn group_gap(extent: Rect) -> f64 {
    let side = extent.width().max(extent.height());
    (side * 2f64.powi(-26)).max(1e-6)
}

/// The polygons whose reaches overlap (within `gap`), transitively: each group is
/// apart from every other, so the union of all pieces is the union of each group's, and no
/// union ever holds more than one cluster of obstacles (on a speckled map, one speck).
/// Groups and their members are in increasing order; polygons without a reach are in none.
fn overlapping_groups(reach: &[Option<Rect>], gap: f64) -> Vec<Vec<usize>> {
    let (boxes, owner): (Vec<(Point, Point)>, Vec<usize>) = reach
        .iter()
        .enumerate()
        .filter_map(|(k, b)| b.map(|b| ((b.min, b.max), k)))
        .unzip();
    // Union–find over the box sweep's pairs (path halving; the larger root absorbed).
    let mut parent: Vec<usize> = (0..boxes.len()).collect();
    fn root(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    overlapping_pairs(&boxes, gap / 2.0, |i, j| {
        let (a, b) = (root(&mut parent, i), root(&mut parent, j));
        parent[a.max(b)] = a.min(b);
        false
    });
    let mut group_of = vec![usize::MAX; boxes.len()];
    let mut groups: Vec<Vec<usize>> = Vec::new();
    for (i, &k) in owner.iter().enumerate() {
        let r = root(&mut parent, i);
        if group_of[r] == usize::MAX {
            group_of[r] = groups.len();
            groups.push(Vec::new());
        }
        groups[group_of[r]].push(k);
    }
    groups
}

/// The union of one group's pieces, as configuration-space obstacles.
struct MergeGroup<'a> {
    polygons: &'a [Polygon],
    inner: Rect,
    inner_geo: &'a geo::Polygon<f64>,
    /// The box of every polygon's reach: each union snaps to the grid the boolean operation
    /// lays over it, as one union of all pieces would (the same coordinates, only faster).
    extent: Option<Rect>,
}

impl MergeGroup<'_> {
    fn run(
        &self,
        members: &[usize],
        pieces_of: &(dyn Fn(usize, &mut Vec<Vec<Point>>) + Sync),
        rings: &mut Vec<Vec<Point>>,
    ) -> Vec<(CspaceObstacle, geo::Polygon<f64>)> {
        let mut pieces: Vec<geo::Polygon<f64>> = Vec::new();
        for &k in members {
            pieces.push(to_geo(&self.polygons[k]));
            pieces_of(k, rings);
            pieces.extend(rings.iter().map(|r| ring_to_geo(r)));
        }
        // The boolean operation fits its integer grid to the box of its input: single
        // points at the extent's corners (no edges, so nothing else changes) make it the grid
        // of the whole map.
        if let Some(e) = self.extent {
            pieces.extend([ring_to_geo(&[e.min]), ring_to_geo(&[e.max])]);
        }
        let merged = geo::unary_union(&pieces);
        drop(pieces);
        merged
            .0
            .into_iter()
            .map(|g| (self.obstacle(&g, members), g))
            .collect()
    }

    /// One merged polygon, its clipped pieces and the members whose first vertex it holds.
    fn obstacle(&self, g: &geo::Polygon<f64>, members: &[usize]) -> CspaceObstacle {
        let inner = self.inner;
        let polygon = tidy(from_geo(g));
        let bounds = bounding_box(&polygon.exterior);
        // Only an obstacle reaching the workspace's shrunk border needs clipping.
        let clipped = if bounds.is_some_and(|b| strictly_inside(b, inner)) {
            None
        } else {
            Some(
                geo::BooleanOps::intersection(g, self.inner_geo)
                    .0
                    .iter()
                    .map(|c| tidy(from_geo(c)))
                    .filter(|c| c.area() > EPS)
                    .collect(),
            )
        };
        let members = match bounds {
            Some(b) => members
                .iter()
                .copied()
                .filter(|&k| {
                    let v = self.polygons[k].exterior[0];
                    v.x >= b.min.x - 1e-6
                        && v.x <= b.max.x + 1e-6
                        && v.y >= b.min.y - 1e-6
                        && v.y <= b.max.y + 1e-6
                        && polygon.containment(v, 1e-6) != Containment::Outside
                })
                .collect(),
            None => Vec::new(),
        };
        CspaceObstacle {
            polygon,
            members,
            clipped,
        }
    }
}

/// Whether `b` lies within `inner` without touching its sides.
fn strictly_inside(b: Rect, inner: Rect) -> bool {
    b.min.x > inner.min.x && b.min.y > inner.min.y && b.max.x < inner.max.x && b.max.y < inner.max.y
}

/// The free space, `inner` minus the obstacles, one polygon per connected component, as one
/// global difference would give it (the same grid, so the same coordinates and vertex order)
/// but without one: only the obstacles that reach the border are subtracted from `inner`
/// together; every other one is apart from the rest and strictly inside, so it is subtracted
/// alone from a box `gap` around it, which gives its outline as a hole and its own holes as
/// components, and its outline becomes a hole of the one component around it (point location).
fn free_space(
    merged: &[(CspaceObstacle, geo::Polygon<f64>)],
    inner: Rect,
    inner_geo: &geo::Polygon<f64>,
    gap: f64,
) -> Vec<Polygon> {
    use geo::BooleanOps;
    // The grid of the global difference: the box of `inner` and of every merged polygon.
    let grid = merged
        .iter()
        .flat_map(|(_, g)| g.exterior().coords())
        .map(|c| Point::new(c.x, c.y))
        .chain(inner.ring())
        .fold(Rect::new(inner.min, inner.max), |b, p| {
            Rect::new(b.min.min(p), b.max.max(p))
        });
    let on_grid = |mut shapes: Vec<geo::Polygon<f64>>| {
        shapes.extend([ring_to_geo(&[grid.min]), ring_to_geo(&[grid.max])]);
        geo::MultiPolygon::new(shapes)
    };
    let (interior, border): (Vec<_>, Vec<_>) = merged
        .iter()
        .filter(|(o, _)| !o.polygon.exterior.is_empty())
        .partition(|(o, _)| {
            bounding_box(&o.polygon.exterior).is_some_and(|b| strictly_inside(b, inner))
        });
    let border = geo::MultiPolygon::new(border.iter().map(|(_, g)| g.clone()).collect());
    let mut faces: Vec<Polygon> = on_grid(vec![inner_geo.clone()])
        .difference(&border)
        .0
        .iter()
        .map(|g| tidy(from_geo(g)))
        .collect();
    // Each inner obstacle alone: its outline as a hole, and its holes as components.
    let mut alone: Vec<(Option<Vec<Point>>, Vec<Polygon>)> = interior
        .par_iter()
        .map(|(_, g)| {
            let b = bounding_box(&from_line_string_points(g.exterior())).unwrap_or(inner);
            let pad = Point::splat(gap);
            let around = Polygon::new(Rect::new(b.min - pad, b.max + pad).ring(), vec![]);
            let mut outline = None;
            let mut inside = Vec::new();
            for shape in on_grid(vec![to_geo(&around)]).difference(g).0 {
                if shape.interiors().is_empty() {
                    inside.push(tidy(from_geo(&shape)));
                } else {
                    outline = tidy(from_geo(&shape)).holes.into_iter().next();
                }
            }
            (outline, inside)
        })
        .collect();
    let outlines: Vec<Vec<Point>> = alone
        .iter_mut()
        .filter_map(|(outline, inside)| {
            faces.append(inside);
            outline.take()
        })
        .collect();
    // The components around the border are disjoint; the inner obstacles' holes nest in them
    // and in each other, so a point is in the smallest face around it.
    let area: Vec<f64> = faces.iter().map(|f| signed_area(&f.exterior)).collect();
    let probes: Vec<(Point, Point)> = outlines.iter().map(|o| (o[0], o[0])).collect();
    let boxes: Vec<(Point, Point)> = faces
        .iter()
        .map(|f| {
            bounding_box(&f.exterior)
                .map_or((Point::splat(f64::NAN), Point::splat(f64::NAN)), |b| {
                    (b.min, b.max)
                })
        })
        .collect();
    let mut candidates: Vec<Vec<usize>> = vec![Vec::new(); probes.len()];
    overlapping_pairs_between(&probes, &boxes, 0.0, |i, j| {
        candidates[i].push(j);
        false
    });
    let stripes: Vec<std::sync::OnceLock<RingStripes>> = (0..faces.len())
        .map(|_| std::sync::OnceLock::new())
        .collect();
    let home: Vec<Option<usize>> = candidates
        .into_iter()
        .enumerate()
        .map(|(i, mut around)| {
            around.sort_by(|&a, &b| area[a].total_cmp(&area[b]).then(a.cmp(&b)));
            let p = probes[i].0;
            let mut left = around.len();
            around.iter().copied().find(|&f| {
                left -= 1;
                // The last candidate needs no test: the point is in one of them.
                left == 0
                    || stripes[f]
                        .get_or_init(|| RingStripes::new(&faces[f].exterior, 0.0))
                        .containment(p)
                        != Containment::Outside
            })
        })
        .collect();
    drop(stripes);
    for (outline, home) in outlines.into_iter().zip(home) {
        if let Some(f) = home {
            faces[f].holes.push(outline);
        }
    }
    // The global difference lists components and holes by their leftmost vertex (the lowest
    // of those first).
    let leftmost = |ring: &[Point]| {
        ring.iter()
            .map(|p| (p.x, p.y))
            .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)))
            .unwrap_or((f64::INFINITY, f64::INFINITY))
    };
    for f in &mut faces {
        f.holes.sort_by_cached_key(|h| Leftmost(leftmost(h)));
    }
    faces.sort_by_cached_key(|f| Leftmost(leftmost(&f.exterior)));
    faces.retain(|p| p.area() > EPS);
    faces
}

/// A vertex's (x, y), ordered by x, then y ([`f64::total_cmp`]).
#[derive(PartialEq)]
struct Leftmost((f64, f64));

impl Eq for Leftmost {}

impl PartialOrd for Leftmost {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Leftmost {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        let (a, b) = (self.0, other.0);
        a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1))
    }
}

fn from_line_string_points(ls: &geo::LineString<f64>) -> Vec<Point> {
    ls.coords().map(|c| Point::new(c.x, c.y)).collect()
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

    /// The bucketed fine points answer as testing every point does: random vertices, and
    /// vertices exactly `reach` from a point along either axis (where rounding decides).
    #[test]
    fn fine_fans_find_the_points_that_testing_each_finds() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        for (n, reach) in [(10usize, 0.3), (200, 0.15), (3000, 0.05), (3000, 1.7)] {
            let points: Vec<Point> = (0..n)
                .map(|_| Point::new(rng.random::<f64>() * 20.0, rng.random::<f64>() * 9.0))
                .collect();
            let mut fans = FineFans::new(0.1, reach, 2);
            fans.set_points(1, points.clone());
            assert_eq!(fans.points[1].grid.is_some(), n > FinePoints::SCANNED);
            let r2 = reach * reach;
            let mut queries: Vec<Point> = (0..4000)
                .map(|_| {
                    Point::new(
                        rng.random::<f64>() * 22.0 - 1.0,
                        rng.random::<f64>() * 11.0 - 1.0,
                    )
                })
                .collect();
            for q in points.iter().take(300) {
                for d in [
                    Point::new(reach, 0.0),
                    Point::new(0.0, -reach),
                    Point::splat(reach / 2f64.sqrt()),
                ] {
                    queries.extend([*q + d, *q - d]);
                }
            }
            let mut hits = 0;
            for v in queries {
                let scanned = points.iter().any(|q| q.distance_squared(v) <= r2);
                let expect = scanned.then_some(0.1);
                assert_eq!(fans.at(1, v), expect, "{n} points, reach {reach}, at {v}");
                assert_eq!(fans.at(0, v), None);
                hits += usize::from(scanned);
            }
            assert!(hits > 50, "{hits}");
        }
    }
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
        let clip = corner.clipped()[0].bounding_box().unwrap();
        assert!((clip.min.x - 0.5).abs() < 1e-6, "{clip:?}");
        let m = 0.5 + InflateParams::new(0.5).margin;
        assert_eq!(
            cs.workspace,
            Rect::new(Point::splat(m), Point::new(20.0 - m, 10.0 - m))
        );
    }

    /// The construction before the unions were grouped: one union of every piece, one
    /// difference for the free space. The grouped one must give exactly its result.
    fn inflate_globally(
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
                // (Then a copy of the polygon; now no copy, the same `clipped()`.)
                let clipped = (!inside).then(|| {
                    geo::BooleanOps::intersection(g, &inner_geo)
                        .0
                        .iter()
                        .map(|c| tidy(from_geo(c)))
                        .filter(|c| c.area() > EPS)
                        .collect()
                });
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
            .collect::<Vec<_>>()
            .into();
        Ok(Cspace {
            workspace: inner,
            obstacles,
            robot_radius: r,
            free,
        })
    }

    fn assert_same_as_global(polygons: &[Polygon], ws: Rect, params: &InflateParams) -> Cspace {
        let cs = inflate(polygons, ws, params).unwrap();
        let global = inflate_globally(polygons, &FineFans::default(), ws, params).unwrap();
        assert_eq!(cs.obstacles, global.obstacles);
        let brief = |fs: &[Polygon]| -> Vec<String> {
            fs.iter()
                .map(|f| {
                    let mut t = format!("ext {} {:?} |", f.exterior.len(), f.exterior.first());
                    for h in &f.holes {
                        t += &format!(" {} {:?}", h.len(), h.first());
                    }
                    t
                })
                .collect()
        };
        assert_eq!(brief(&cs.free), brief(&global.free));
        assert_eq!(cs.free, global.free);
        for f in cs.free.iter() {
            assert!(signed_area(&f.exterior) > 0.0);
            assert!(f.holes.iter().all(|h| signed_area(h) < 0.0));
        }
        cs
    }

    #[test]
    fn the_free_space_nests_holes_and_splits_at_walls() {
        let ws = Rect::new(Point::ZERO, Point::new(20.0, 10.0));
        let mut hole = Rect::new(Point::new(3.0, 3.0), Point::new(7.0, 7.0)).ring();
        hole.reverse();
        let ring = Polygon::new(
            Rect::new(Point::splat(2.0), Point::splat(8.0)).ring(),
            vec![hole],
        );
        let wall = Polygon::new(
            Rect::new(Point::new(10.0, 0.0), Point::new(11.0, 10.0)).ring(),
            vec![],
        );
        let polys = [
            ring,
            square(4.5, 4.5, 1.0),
            wall,
            square(14.0, 2.0, 1.0),
            square(16.0, 7.0, 0.5),
        ];
        let cs = assert_same_as_global(&polys, ws, &InflateParams::new(0.3));
        // Left of the wall around the ring; inside the ring around the inner square; right of
        // the wall around the two specks.
        assert_eq!(cs.free.len(), 3);
        let mut holes: Vec<usize> = cs.free.iter().map(|f| f.holes.len()).collect();
        holes.sort_unstable();
        assert_eq!(holes, vec![1, 1, 2]);
    }

    #[test]
    fn grouped_unions_give_the_global_free_space() {
        use rand::{Rng, SeedableRng};
        for seed in 0..40 {
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
            let ws = Rect::new(Point::ZERO, Point::new(20.0, 20.0));
            // Squares, rotated n-gons and frames (an n-gon with an n-gon hole).
            let polys: Vec<Polygon> = (0..40)
                .map(|k| {
                    let s = rng.random_range(0.2..2.5);
                    let (x, y) = (rng.random_range(s..20.0 - s), rng.random_range(s..20.0 - s));
                    if k % 3 == 0 {
                        return square(x - s, y - s, s);
                    }
                    let (n, turn) = (rng.random_range(3..9), rng.random_range(0.0..1.0));
                    let gon = |r: f64| -> Vec<Point> {
                        (0..n)
                            .map(|j| {
                                let a = turn + std::f64::consts::TAU * j as f64 / n as f64;
                                Point::new(x + r * a.cos(), y + r * a.sin())
                            })
                            .collect()
                    };
                    let holes = if k % 3 == 2 {
                        let mut h = gon(s / 2.0);
                        h.reverse();
                        vec![h]
                    } else {
                        vec![]
                    };
                    Polygon::new(gon(s), holes)
                })
                .collect();
            let r = rng.random_range(0.0..0.6);
            let cs = assert_same_as_global(&polys, ws, &InflateParams::new(r));
            // Every polygon is a member of exactly one obstacle.
            let mut members: Vec<usize> = cs
                .obstacles
                .iter()
                .flat_map(|o| o.members.clone())
                .collect();
            members.sort_unstable();
            assert_eq!(members, (0..polys.len()).collect::<Vec<_>>(), "seed {seed}");
        }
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
