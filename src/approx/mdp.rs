//! The paper's modified Douglas–Peucker algorithm (mDP, §3, Algorithm 1, Fig. 4): a polygon
//! with few vertices that **encloses every contour point**, so a path that avoids the polygon
//! avoids the obstacle.
//!
//! 1. Classic DP (see [`super::douglas_peucker`]) picks the vertices.
//! 2. Each simplified edge is shifted outward (to the right of the obstacle-on-the-left ring)
//!    by the largest outward deviation of the contour points it replaced — the tightest shift
//!    that puts all of them on the inner side. (The paper shifts by the largest deviation
//!    d_max ≤ ε either way; deviations on the inner side need no shift.)
//! 3. Consecutive shifted edges are intersected to give the vertices.
//!
//! What the paper leaves open, and how it is handled so the result is always a simple ring that
//! contains the contour region:
//! - **Nearly parallel neighbours**: their intersection runs off far away; beyond
//!   [`MdpParams::mitre_limit`] × the larger offset the corner is bevelled between the two
//!   shifted lines.
//! - **Points that still poke out** (a contour that overshoots a corner, a bevel): the shifted
//!   edge nearest to each such point is pushed out to include it, a few rounds at most.
//! - **Concave stretches, thin spikes, edges that flip**: if the shifted ring is still not
//!   simple or not enclosing, the result is the outer boundary of the union of the shifted ring
//!   and the contour itself (grown by [`MdpParams::union_growth`] to absorb the union's
//!   round-off).
//! - **Tiny or thin obstacles** whose DP keeps only two points: the oriented bounding box along
//!   the two farthest points (a box at minimum).
//!
//! Holes (free regions inside an obstacle) run through the same steps with the ring clockwise,
//! so their edges shift into the hole and the free region only shrinks. A hole whose shrunken
//! polygon is not valid is filled (dropped), which keeps the result conservative.

use super::douglas_peucker::{
    Tolerance, douglas_peucker_closed_simple_with, douglas_peucker_closed_with, make_simple,
};
use crate::geometry::{
    Containment, EPS, Point, cross, distance_point_segment, farthest_pair, line_intersection,
    point_in_ring, region_within, remove_collinear, ring_edges, ring_is_simple, segments_cross,
    signed_area,
};

/// A shifted corner is bevelled when its mitre reaches farther than this many times the larger
/// of its two edge offsets.
pub const MITRE_LIMIT: f64 = 4.0;
/// Extra outward shift of every edge, m, so contour points on a shifted line are strictly
/// inside and neither boundary touches nor the ~1e-7 m snapping of boolean operations can
/// put one outside.
pub const SAFETY: f64 = 1e-6;
/// Growth of the contour before the fallback union, m: larger than the ~1e-7 m snapping of the
/// boolean operations on maps up to a few kilometres.
pub const UNION_GROWTH: f64 = crate::geometry::tol::UNION_MARGIN;
/// Rounds of pushing edges out before falling back to the union.
pub const REPAIR_ROUNDS: usize = 8;

/// The constants of the mDP construction that the paper leaves open (see the module docs), in
/// one value. [`MdpParams::default`] is what every stage uses; the fields exist so a study (or
/// a test) can vary one of them without editing the algorithm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MdpParams {
    /// A shifted corner is bevelled when its mitre reaches farther than this many times the
    /// larger of its two edge offsets ([`MITRE_LIMIT`] = 4).
    pub mitre_limit: f64,
    /// Extra outward shift of every edge (and of the fallback box's sides), m, so contour
    /// points on a shifted line are strictly inside ([`SAFETY`] = 1e-6 m).
    pub safety: f64,
    /// Growth of the contour before the fallback union, m ([`UNION_GROWTH`]).
    pub union_growth: f64,
    /// Rounds of pushing edges out to cover stray points before the ring's self-intersections
    /// are resolved or the union is taken ([`REPAIR_ROUNDS`] = 8).
    pub repair_rounds: usize,
}

impl Default for MdpParams {
    fn default() -> Self {
        Self {
            mitre_limit: MITRE_LIMIT,
            safety: SAFETY,
            union_growth: UNION_GROWTH,
            repair_rounds: REPAIR_ROUNDS,
        }
    }
}

/// How the mDP ring was obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Construction {
    /// The shifted DP edges, intersected (the paper's construction).
    ShiftedEdges,
    /// The shifted edges after `rounds` rounds of repair: short edges swallowed by their
    /// neighbours' shifts removed, edges pushed out to cover stray points.
    Repaired { rounds: usize },
    /// The shifted ring with its self-intersections resolved (e.g. both sides of a narrow
    /// notch shifted across each other: the notch is filled).
    Resolved,
    /// The union of the shifted ring and the contour.
    Union,
    /// The oriented bounding box (DP kept fewer than three points).
    Box,
}

/// The mDP ring of one contour ring, in the contour's orientation.
#[derive(Debug, Clone, PartialEq)]
pub struct MdpRing {
    pub ring: Vec<Point>,
    /// Indices of the contour points the (simple-ring) DP kept: the vertices the shifted edges
    /// start from.
    pub dp: Vec<usize>,
    pub construction: Construction,
}

/// The mDP ring of an obstacle's outer contour (counter-clockwise, obstacle on the left).
/// `epsilon` > 0 is the DP tolerance in metres. The result is simple and contains the region
/// of `contour`.
pub fn mdp_outer(contour: &[Point], epsilon: f64) -> MdpRing {
    mdp_outer_with(contour, Tolerance::Uniform(epsilon))
}

/// [`mdp_outer`] with a per-point DP tolerance (stage 2b's local refinement).
pub fn mdp_outer_with(contour: &[Point], epsilon: Tolerance<'_>) -> MdpRing {
    mdp_outer_with_params(contour, epsilon, &MdpParams::default())
}

/// [`mdp_outer_with`] with the construction's constants given.
pub fn mdp_outer_with_params(
    contour: &[Point],
    epsilon: Tolerance<'_>,
    params: &MdpParams,
) -> MdpRing {
    mdp_outer_from_dp(
        contour,
        douglas_peucker_closed_with(contour, epsilon),
        params,
    )
}

/// [`mdp_outer_with_params`] from the contour's plain closed DP (`douglas_peucker_closed_with`),
/// for a caller that keeps that too.
pub fn mdp_outer_from_dp(contour: &[Point], plain_dp: Vec<usize>, params: &MdpParams) -> MdpRing {
    let dp = make_simple(contour, plain_dp);
    if dp.len() < 3 {
        return MdpRing {
            ring: oriented_box(contour, params.safety),
            dp,
            construction: Construction::Box,
        };
    }
    match shifted_ring(contour, &dp, params) {
        Ok(m) => m,
        Err(ring) => MdpRing {
            ring: union_with_contour(&ring, contour, params.union_growth),
            dp,
            construction: Construction::Union,
        },
    }
}

/// The mDP ring of a hole contour (clockwise, obstacle on the left): the edges shift into the
/// hole, so the free region only shrinks. `None` when no valid shrunken hole is found (then the
/// hole is filled).
pub fn mdp_hole(contour: &[Point], epsilon: f64) -> Option<MdpRing> {
    mdp_hole_with(contour, Tolerance::Uniform(epsilon))
}

/// [`mdp_hole`] with a per-point DP tolerance.
pub fn mdp_hole_with(contour: &[Point], epsilon: Tolerance<'_>) -> Option<MdpRing> {
    mdp_hole_with_params(contour, epsilon, &MdpParams::default())
}

/// [`mdp_hole_with`] with the construction's constants given.
pub fn mdp_hole_with_params(
    contour: &[Point],
    epsilon: Tolerance<'_>,
    params: &MdpParams,
) -> Option<MdpRing> {
    let dp = douglas_peucker_closed_simple_with(contour, epsilon);
    if dp.len() < 3 {
        return None;
    }
    // A hole ring that is not simple or leaves the traced hole anywhere would give the robot
    // free space inside the obstacle: fill the hole instead (free space only shrinks).
    shifted_ring(contour, &dp, params)
        .ok()
        .filter(|m| ring_is_simple(&m.ring, EPS) && keeps_contour(&m.ring, contour, false))
}

/// Steps 2–3 with the repairs, for a ring of either orientation; `Err` carries the last shifted
/// ring when none of them gives a valid result.
fn shifted_ring(
    contour: &[Point],
    dp: &[usize],
    params: &MdpParams,
) -> Result<MdpRing, Vec<Point>> {
    let outer = signed_area(contour) > 0.0;
    let mut edges = shifted_edges(contour, dp, params.safety);
    for round in 0..=params.repair_rounds {
        let (ring, sources) = intersect_edges(&edges, params.mitre_limit);
        if collapse_flipped(&mut edges, &ring, &sources) {
            continue;
        }
        if !(ring_is_simple(&ring, EPS) && (signed_area(&ring) > 0.0) == outer) {
            break;
        }
        let strays = stray_points(contour, &ring, outer);
        if strays.is_empty() {
            let construction = if round == 0 {
                Construction::ShiftedEdges
            } else {
                Construction::Repaired { rounds: round }
            };
            return Ok(MdpRing {
                ring,
                dp: dp.to_vec(),
                construction,
            });
        }
        push_edges(&mut edges, &ring, &sources, &strays, params.safety);
    }
    let (ring, _) = intersect_edges(&edges, params.mitre_limit);
    match resolve_self_intersections(&ring, contour, outer) {
        Some(resolved) => Ok(MdpRing {
            ring: resolved,
            dp: dp.to_vec(),
            construction: Construction::Resolved,
        }),
        None => Err(ring),
    }
}

/// Whether `ring` (same orientation as `contour`) keeps the contour region on its obstacle
/// side: an outer ring contains it, a hole ring lies within it.
fn keeps_contour(ring: &[Point], contour: &[Point], outer: bool) -> bool {
    if outer {
        region_within(contour, ring, EPS)
    } else {
        region_within(ring, contour, EPS)
    }
}

/// A simplified edge on its shifted line `n·x = n·a + offset`.
#[derive(Debug, Clone, Copy)]
struct ShiftedEdge {
    /// The DP vertex the edge starts at.
    a: Point,
    /// Unit direction.
    t: Point,
    /// Unit outward normal (right of `t`).
    n: Point,
    offset: f64,
    /// Offset of the bevel line at the corner where this edge starts (used only when that
    /// corner is sharp and convex and its mitre too long), along the corner's bisector.
    bevel: f64,
    /// False once the edge has been swallowed by its neighbours' shifted lines.
    active: bool,
}

impl ShiftedEdge {
    fn base(&self) -> Point {
        self.a + self.n * self.offset
    }
    /// Grows the offset so `p` is on the inner side, by `safety` more.
    fn include(&mut self, p: Point, safety: f64) {
        self.offset = self.offset.max(self.n.dot(p - self.a) + safety);
    }
}

/// Which shifted edge an output edge lies on.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Source {
    Line(usize),
    /// The bevel line at the sharp corner between edges `prev` and `k` (where k starts).
    Bevel {
        prev: usize,
        k: usize,
    },
    /// The step between nearly parallel edges `prev` and `k` at the DP vertex where k starts.
    Step {
        prev: usize,
        k: usize,
    },
}

/// The DP edges, each shifted out by its largest outward deviation plus `safety`.
fn shifted_edges(contour: &[Point], dp: &[usize], safety: f64) -> Vec<ShiftedEdge> {
    let n = contour.len();
    let m = dp.len();
    (0..m)
        .map(|k| {
            let (i, j) = (dp[k], dp[(k + 1) % m]);
            let (a, b) = (contour[i], contour[j]);
            let t = (b - a).normalize();
            let normal = Point::new(t.y, -t.x);
            let span = (j + n - i) % n;
            let deviation = (0..=span)
                .map(|s| normal.dot(contour[(i + s) % n] - a))
                .fold(0.0, f64::max);
            ShiftedEdge {
                a,
                t,
                n: normal,
                offset: deviation + safety,
                bevel: 0.0,
                active: true,
            }
        })
        .collect()
}

/// Intersects consecutive shifted lines; returns the ring and, per output vertex, the source of
/// the output edge that starts there.
///
/// A corner whose mitre reaches farther than `mitre_limit` × the larger offset is capped:
/// - sharp and convex (turn > 90°): by a bevel line across the corner's bisector, at least as
///   far out as the larger offset (and pushed farther by stray points, see [`push_edges`]);
/// - nearly straight (the lines are almost parallel but offset differently): by a step between
///   the two lines at the DP vertex;
/// - sharp and reflex: not capped, the mitre fills the notch, which only adds area.
fn intersect_edges(edges: &[ShiftedEdge], mitre_limit: f64) -> (Vec<Point>, Vec<Source>) {
    let live: Vec<usize> = (0..edges.len()).filter(|&k| edges[k].active).collect();
    let m = live.len();
    let mut ring = Vec::with_capacity(m + 4);
    let mut sources = Vec::with_capacity(m + 4);
    for (i, &k) in live.iter().enumerate() {
        let (prev, cur) = (&edges[live[(i + m - 1) % m]], &edges[k]);
        let v = cur.a;
        let turn = cross(prev.t, cur.t).atan2(prev.t.dot(cur.t));
        let limit = mitre_limit * prev.offset.max(cur.offset) + EPS;
        let mitre = line_intersection(prev.base(), prev.t, cur.base(), cur.t);
        if let Some(u) = mitre
            && (u.distance(v) <= limit || turn < -std::f64::consts::FRAC_PI_2)
        {
            ring.push(u);
            sources.push(Source::Line(k));
            continue;
        }
        if turn > std::f64::consts::FRAC_PI_2 {
            // Bevel line b·x = b·v + depth, b the bisector of the two normals.
            let b = (prev.n + cur.n).normalize_or_zero();
            let depth = cur.bevel.max(prev.offset).max(cur.offset);
            let along = Point::new(-b.y, b.x);
            let base = v + b * depth;
            let q1 = line_intersection(prev.base(), prev.t, base, along);
            let q2 = line_intersection(base, along, cur.base(), cur.t);
            if let (Some(q1), Some(q2)) = (q1, q2) {
                let beyond_mitre = mitre.is_some_and(|u| b.dot(u - v) <= depth);
                if !beyond_mitre {
                    ring.push(q1);
                    sources.push(Source::Bevel {
                        prev: live[(i + m - 1) % m],
                        k,
                    });
                    ring.push(q2);
                    sources.push(Source::Line(k));
                    continue;
                }
            }
            if let Some(u) = mitre {
                ring.push(u);
                sources.push(Source::Line(k));
                continue;
            }
        }
        // A step between (nearly) parallel lines, at the DP vertex.
        let (p1, p2) = (v + prev.n * prev.offset, v + cur.n * cur.offset);
        if p1.distance(p2) > EPS {
            ring.push(p1);
            sources.push(Source::Step {
                prev: live[(i + m - 1) % m],
                k,
            });
        }
        ring.push(p2);
        sources.push(Source::Line(k));
    }
    (ring, sources)
}

/// Deactivates the edges whose output segment runs against their own direction — short edges
/// in a notch, swallowed by their neighbours' shifts (the neighbours' lines then cover them).
/// Returns whether any was removed; keeps at least three edges.
fn collapse_flipped(edges: &mut [ShiftedEdge], ring: &[Point], sources: &[Source]) -> bool {
    let r = ring.len();
    let mut live = edges.iter().filter(|e| e.active).count();
    let mut changed = false;
    for (i, source) in sources.iter().enumerate() {
        if let Source::Line(k) = *source {
            let along = (ring[(i + 1) % r] - ring[i]).dot(edges[k].t);
            if along < -EPS && live > 3 {
                edges[k].active = false;
                live -= 1;
                changed = true;
            }
        }
    }
    changed
}

/// A contour point the ring does not contain, and the ring edge to push out for it (`None`:
/// the nearest one).
type Stray = (Point, Option<usize>);

/// Contour points on the free side of the ring; or, when there are none but a contour edge still
/// crosses the ring (it leaves and re-enters), the crossing points: each ring edge crossed must
/// move out past the edge's other crossings, where the contour is farthest outside it.
fn stray_points(contour: &[Point], ring: &[Point], outer: bool) -> Vec<Stray> {
    // Outside an outer ring, or inside a hole ring, is the free side.
    let free_side = if outer {
        Containment::Outside
    } else {
        Containment::Inside
    };
    let stripes = crate::geometry::RingStripes::new(ring, EPS);
    let mut strays: Vec<Stray> = contour
        .iter()
        .filter(|&&p| stripes.containment(p) == free_side)
        .map(|&p| (p, None))
        .collect();
    if strays.is_empty() {
        // The crossings of each contour edge with the ring's edges, in ring order (only edges
        // whose boxes overlap can cross).
        let contour_edges: Vec<(Point, Point)> = ring_edges(contour).collect();
        let ring_edge_list: Vec<(Point, Point)> = ring_edges(ring).collect();
        let mut pairs: Vec<(usize, usize)> = Vec::new();
        crate::geometry::overlapping_pairs_between(&contour_edges, &ring_edge_list, EPS, |i, e| {
            let ((a, b), (c, d)) = (contour_edges[i], ring_edge_list[e]);
            if segments_cross(a, b, c, d, EPS) {
                pairs.push((i, e));
            }
            false
        });
        pairs.sort_unstable();
        for group in pairs.chunk_by(|x, y| x.0 == y.0) {
            let (a, b) = contour_edges[group[0].0];
            let hits: Vec<(usize, Point)> = group
                .iter()
                .filter_map(|&(_, e)| {
                    let (c, d) = ring_edge_list[e];
                    line_intersection(a, b - a, c, d - c).map(|x| (e, x))
                })
                .collect();
            for &(e, _) in &hits {
                strays.extend(hits.iter().map(|&(_, x)| (x, Some(e))));
            }
        }
    }
    strays
}

/// Pushes out the shifted edge nearest to each stray point so the point ends up on its inner
/// side (by `safety` more); when the nearest boundary point is a corner, both edges meeting
/// there are pushed.
fn push_edges(
    edges: &mut [ShiftedEdge],
    ring: &[Point],
    sources: &[Source],
    strays: &[Stray],
    safety: f64,
) {
    let r = ring.len();
    let mut include = |source: Source, p: Point| match source {
        Source::Line(k) => edges[k].include(p, safety),
        Source::Bevel { prev, k } => {
            let prev = edges[prev];
            let e = &mut edges[k];
            let b = (prev.n + e.n).normalize_or_zero();
            e.bevel = e.bevel.max(prev.offset).max(b.dot(p - e.a) + safety);
        }
        Source::Step { prev, k } => {
            edges[k].include(p, safety);
            edges[prev].include(p, safety);
        }
    };
    for &(p, edge) in strays {
        if let Some(e) = edge {
            include(sources[e], p);
            continue;
        }
        let nearest = ring_edges(ring)
            .enumerate()
            .map(|(e, (a, b))| (e, distance_point_segment(p, a, b)))
            .min_by(|x, y| x.1.total_cmp(&y.1));
        let Some((e, dist)) = nearest else { continue };
        include(sources[e], p);
        let (a, b) = (ring[e], ring[(e + 1) % r]);
        if (p.distance(a) - dist).abs() <= EPS {
            include(sources[(e + r - 1) % r], p);
        } else if (p.distance(b) - dist).abs() <= EPS {
            include(sources[(e + 1) % r], p);
        }
    }
}

/// The boundary of the region the self-intersecting `shifted` ring winds around (the largest
/// piece), in the contour's orientation, if it is simple and keeps the contour region on its
/// obstacle side.
fn resolve_self_intersections(
    shifted: &[Point],
    contour: &[Point],
    outer: bool,
) -> Option<Vec<Point>> {
    use crate::geometry::geo_bridge::{from_geo, ring_to_geo};
    let union = geo::unary_union(&[ring_to_geo(shifted)]);
    let piece = union
        .0
        .iter()
        .map(from_geo)
        .max_by(|a, b| a.area().total_cmp(&b.area()))?;
    let mut ring = remove_collinear(&piece.exterior, EPS);
    if !outer {
        ring.reverse();
    }
    (ring_is_simple(&ring, EPS) && keeps_contour(&ring, contour, outer)).then_some(ring)
}

/// Outer boundary of the union of `shifted` (self-intersections resolved by positive winding)
/// and `contour` grown by `growth`: simple, and contains the contour region.
fn union_with_contour(shifted: &[Point], contour: &[Point], growth: f64) -> Vec<Point> {
    use crate::geometry::geo_bridge::{from_geo, ring_to_geo};
    let grown = grow_ring(contour, growth);
    let mut pieces = vec![ring_to_geo(&grown)];
    if shifted.len() >= 3 {
        pieces.push(ring_to_geo(shifted));
    }
    let union = geo::unary_union(&pieces);
    let probe = contour[0];
    let best = union
        .0
        .iter()
        .map(from_geo)
        .find(|p| point_in_ring(probe, &p.exterior, EPS) != Containment::Outside);
    match best {
        Some(poly) => remove_collinear(&poly.exterior, EPS),
        None => grown,
    }
}

/// The ring offset outward by a small `d` with mitre corners (valid while `d` is far below the
/// edge lengths, as for pixel contours).
fn grow_ring(ring: &[Point], d: f64) -> Vec<Point> {
    let m = ring.len();
    (0..m)
        .map(|k| {
            let (p, v, q) = (ring[(k + m - 1) % m], ring[k], ring[(k + 1) % m]);
            let (t0, t1) = ((v - p).normalize(), (q - v).normalize());
            let (n0, n1) = (Point::new(t0.y, -t0.x), Point::new(t1.y, -t1.x));
            line_intersection(v + n0 * d, t0, v + n1 * d, t1).unwrap_or(v + n0 * d)
        })
        .collect()
}

/// The smallest box aligned with the contour's two farthest points that contains it,
/// counter-clockwise, its sides `safety` beyond the farthest points.
fn oriented_box(contour: &[Point], safety: f64) -> Vec<Point> {
    let (i, j) = farthest_pair(contour).unwrap_or((0, 0));
    let axis = contour[j] - contour[i];
    let t = if axis.length() > 0.0 {
        axis.normalize()
    } else {
        Point::X
    };
    let n = Point::new(-t.y, t.x);
    let o = contour[i];
    let (mut s0, mut s1, mut h0, mut h1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for &p in contour {
        let (s, h) = (t.dot(p - o), n.dot(p - o));
        s0 = s0.min(s);
        s1 = s1.max(s);
        h0 = h0.min(h);
        h1 = h1.max(h);
    }
    let (s0, s1, h0, h1) = (s0 - safety, s1 + safety, h0 - safety, h1 + safety);
    let corner = |s: f64, h: f64| o + t * s + n * h;
    let ring = vec![
        corner(s0, h0),
        corner(s1, h0),
        corner(s1, h1),
        corner(s0, h1),
    ];
    debug_assert!(cross(t, n) > 0.0);
    ring
}

#[cfg(test)]
mod tests {
    use super::*;

    fn encloses(poly: &[Point], contour: &[Point]) -> bool {
        region_within(contour, poly, 1e-9)
    }

    /// A wavy closed curve (counter-clockwise) traced as a pixel-like staircase.
    fn blob(n: usize, wobble: f64) -> Vec<Point> {
        (0..n)
            .map(|k| {
                let a = k as f64 / n as f64 * std::f64::consts::TAU;
                let r = 5.0 + wobble * (5.0 * a).sin() + 0.3 * (11.0 * a).cos();
                Point::new(r * a.cos(), r * a.sin())
            })
            .collect()
    }

    #[test]
    fn mdp_encloses_and_dp_does_not() {
        let c = blob(200, 1.0);
        let dp: Vec<Point> = super::super::douglas_peucker_closed(&c, 0.5)
            .into_iter()
            .map(|k| c[k])
            .collect();
        assert!(!encloses(&dp, &c), "classic DP cuts the contour");
        let m = mdp_outer(&c, 0.5);
        assert!(ring_is_simple(&m.ring, EPS));
        assert!(encloses(&m.ring, &c));
        assert!(m.ring.len() >= dp.len());
    }

    #[test]
    fn default_params_are_the_plain_call_and_other_settings_still_enclose() {
        let c = blob(200, 1.0);
        let tol = Tolerance::Uniform(0.5);
        assert_eq!(
            mdp_outer_with_params(&c, tol, &MdpParams::default()),
            mdp_outer(&c, 0.5)
        );
        for params in [
            MdpParams {
                repair_rounds: 0,
                ..MdpParams::default()
            },
            MdpParams {
                mitre_limit: 1.5,
                safety: 1e-4,
                ..MdpParams::default()
            },
        ] {
            let m = mdp_outer_with_params(&c, tol, &params);
            assert!(ring_is_simple(&m.ring, EPS), "{params:?}");
            assert!(encloses(&m.ring, &c), "{params:?}");
        }
    }

    #[test]
    fn two_point_dp_gives_a_box() {
        let c = vec![
            Point::new(0., 0.),
            Point::new(4., 0.),
            Point::new(4., 0.2),
            Point::new(0., 0.2),
        ];
        let m = mdp_outer(&c, 1.0);
        assert_eq!(m.construction, Construction::Box);
        assert_eq!(m.ring.len(), 4);
        assert!(encloses(&m.ring, &c));
    }

    #[test]
    fn concave_u_shape_is_enclosed() {
        // A U opening upwards, counter-clockwise.
        let c = vec![
            Point::new(0., 0.),
            Point::new(6., 0.),
            Point::new(6., 6.),
            Point::new(5., 6.),
            Point::new(5., 1.),
            Point::new(1., 1.),
            Point::new(1., 6.),
            Point::new(0., 6.),
        ];
        for eps in [0.1, 0.5, 0.9, 2.0, 5.0] {
            let m = mdp_outer(&c, eps);
            assert!(ring_is_simple(&m.ring, EPS), "eps {eps}");
            assert!(encloses(&m.ring, &c), "eps {eps}: {:?}", m.construction);
        }
    }

    #[test]
    fn hole_shrinks_into_the_free_region() {
        let mut hole = blob(120, 0.5);
        hole.reverse(); // clockwise: obstacle around it
        let m = mdp_hole(&hole, 0.3).expect("a roomy hole survives");
        assert!(signed_area(&m.ring) < 0.0);
        assert!(region_within(&m.ring, &hole, 1e-9));
        assert!(signed_area(&m.ring).abs() < signed_area(&hole).abs());
    }

    #[test]
    fn tiny_hole_is_filled() {
        let hole = vec![
            Point::new(0., 0.),
            Point::new(0., 0.1),
            Point::new(0.1, 0.1),
            Point::new(0.1, 0.),
        ];
        assert!(mdp_hole(&hole, 1.0).is_none());
    }
}
