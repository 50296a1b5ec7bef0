//! Stage 2b: a configuration space that never closes what the pixels leave open (issue 13).
//!
//! At the paper's ε (= robot diameter) the mDP polygons give away free space; grown by R they
//! can close a passage between two obstacles (or an obstacle and the wall) that is open in the
//! pixel model, or swallow a start that is free. Giving away free space is the method's
//! trade-off; changing the free space's topology is not. The test works on the pixel centres:
//!
//! - *free* centres: true clearance to the occupied squares and the wall ≥ T = R + f + e,
//!   f = 0.05 px the finest DP tolerance and e ≤ 0.44 px the corner excess of the fans at
//!   the refined stretches' vertices (R·(1/cos(φ/2) − 1): the inflation's 45° while R ≤ 5.3
//!   px, finer for larger robots; everywhere else the fans keep 45°). T < R + ½ px, so a passage one pixel wider than 2R whose centre
//!   line runs through pixel centres (walls along the pixel grid) is found, and most narrower
//!   ones; a diagonal passage needs about √2/2 px more for its free centres to stay
//!   8-connected;
//! - *swallowed* centres: free ones inside a grown mDP polygon (each polygon, its edge
//!   rectangles and corner fans rasterised on their own: the union is built once, after);
//! - each 8-connected blob of swallowed centres is put back in turn: if that changes the
//!   number of components of the kept free centres, or their Euler number (components − holes,
//!   counted on 2 × 2 windows, Gray 1971), the blob closed a passage (or filled a pocket), and
//!   the obstacles whose grown mDP polygon covers it get the fine tolerance f, on the stretch
//!   of outline near the blob (per contour point; the rest keeps the map's ε and its few
//!   vertices), and the fine fans.
//!
//! Rounds repeat until no blob changes the topology (the stretch doubles each time an obstacle
//! blocks again); a round after the first tests only the blobs near vertices that moved.
//! Query points with clearance ≥ R (`keep_free`) are checked the same way: one inside an
//! obstacle refines it there. So are the bottlenecks of passages less than about a pixel
//! wider than 2R, which no pixel centre shows (saddles.rs): a covered one refines the outline
//! near it to a quarter of its slack (clearance − R) and gets fans fine enough for another
//! quarter, once. Blobs that only widen an obstacle (the redundant area along its
//! side) are kept: they are the paper's trade-off of vertices against area.

use super::inflate::{FanSpot, FineFans, swept_pieces};
use super::saddles::{Ridges, Saddle, sub_pixel_saddles};
use super::{
    ApproxError, ApproxObstacle, InflateParams, PointTolerances, approximate_obstacle_with,
};
use crate::geometry::{
    Point, Polygon, Rect, SegmentGrid, bounding_box, distance_point_segment,
    distance_segment_polygon,
};
use crate::map::{DistanceField, OccupancyMap, TracedObstacle};

/// What the refinement changed.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct Refinement {
    /// Rounds of re-approximation (0: nothing was swallowed).
    pub rounds: usize,
    /// The obstacles approximated again, with their finest ε.
    pub obstacles: Vec<RefinedObstacle>,
    /// Swallowed centres still covered when nothing more can be refined (0 when the topology
    /// is kept).
    pub unresolved: usize,
    /// Pixel centres found swallowed in the first round.
    pub swallowed: usize,
    /// The largest join angle of the corner fans near the refined stretches, rad (elsewhere
    /// the inflation's): those corners exceed the disc-swept set by at most 0.44 px.
    pub join_angle: f64,
    /// Bottlenecks of passages less than about a pixel wider than 2R, where no pixel centre
    /// passes the test: saddles of the true clearance, with clearance ≥ R + the finest slack
    /// the fans can keep (saddles.rs).
    pub sub_pixel_saddles: usize,
    /// Those found covered by a grown polygon and refined (fine outline and fans near them).
    pub sub_pixel_refined: usize,
    /// Those still covered after it: covered by the traced outline itself (a pixel the tracer
    /// adds where two obstacle pixels touch at a corner, or a fallback union's growth).
    pub sub_pixel_unresolved: usize,
    /// Where the fans are fine: the configuration space is to be grown with them
    /// ([`super::inflate_joined`]).
    #[serde(skip)]
    pub fans: FineFans,
}

/// One obstacle whose outline was approximated more finely near a closed passage.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct RefinedObstacle {
    /// Index into the traced obstacles.
    pub obstacle: usize,
    /// Its finest ε, m (the map's ε elsewhere on its outline).
    pub epsilon: f64,
    /// Contour points whose tolerance was lowered (of the obstacle's `contour_points`).
    pub refined_points: usize,
}

/// Why refining failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RefineError {
    #[error(transparent)]
    Approx(#[from] ApproxError),
}

/// Most rounds; each doubles the stretch of outline refined around a blocking point.
const MAX_ROUNDS: usize = 3;
/// The most a corner fan near a refined stretch may exceed the disc-swept set, in pixels.
const FAN_EXCESS_PX: f64 = 0.44;
/// The tolerance near a closed passage, in pixels: the outline is followed to within this
/// (and the inflation's corner excess), so any passage whose centre line keeps R plus that
/// much clearance stays open.
const FINE_PX: f64 = 0.05;
/// The finest join angle of the fans near a witness (1°): a slack below what it keeps is not
/// kept open.
const MIN_SPOT_JOIN: f64 = std::f64::consts::PI / 180.0;

/// The pixel test of the refinement: the clearance a free centre must have, and the join
/// angle of the fine fans that make it enough.
struct PixelTest {
    fine_join: f64,
    threshold: f64,
}

impl PixelTest {
    fn new(params: &InflateParams, res: f64) -> Self {
        let r = params.robot_radius;
        // The fans near refined stretches exceed the disc-swept set by ≤ 0.44 px:
        // R·(1/cos(φ/2) − 1) ≤ 0.44·res (the inflation's 45° where that already holds, R ≤
        // 5.3 px). The test threshold R + f + that excess is then below R + res/2, the centre
        // clearance of a passage one pixel wider than 2R.
        let max_excess = FAN_EXCESS_PX * res;
        let fine_join =
            if params.corner_excess_at(params.max_join_angle) - params.margin <= max_excess {
                params.max_join_angle
            } else {
                (2.0 * (1.0 / (1.0 + max_excess / r)).acos()).min(params.max_join_angle)
            };
        let threshold = r + res * FINE_PX + params.corner_excess_at(fine_join) + 1e-6;
        Self {
            fine_join,
            threshold,
        }
    }
}

/// How far from the occupied centres, px, [`refine`] reads the distance field: a field
/// [`DistanceField::capped`] at this or more serves it.
pub fn field_reach_px(params: &InflateParams, res: f64) -> u32 {
    Grid::surely_free(PixelTest::new(params, res).threshold, res)
        .ceil()
        .sqrt()
        .ceil() as u32
        + 1
}

/// Refines the mDP polygons `approx` in place, before they are grown, until no blob of free
/// pixel centres swallowed by their growth with `params` changes the free space's topology
/// (module docs), and none of `keep_free` (clearance ≥ R) lies inside a grown polygon. Each
/// blocking point lowers the DP tolerance to [`FINE_PX`] pixels on the stretch of its
/// obstacles' outlines within reach of it (R + 2ε + a pixel, doubled each time the same
/// obstacle blocks again), so the rest of each outline keeps the map's ε.
///
/// The growth is the one [`super::inflate`] builds (each polygon, an outer rectangle per edge
/// and a circumscribing fan per convex corner), rasterised polygon by polygon onto the free
/// centres: its union with the other polygons is never formed here, so the configuration
/// space is built once, after the refinement.
pub fn refine(
    map: &OccupancyMap,
    field: &DistanceField,
    obstacles: &[TracedObstacle],
    approx: &mut [ApproxObstacle],
    epsilon: f64,
    params: &InflateParams,
    keep_free: &[Point],
) -> Result<Refinement, RefineError> {
    let r = params.robot_radius;
    let res = map.resolution();
    let fine = res * FINE_PX;
    let excess = params.corner_excess();
    let PixelTest {
        fine_join,
        threshold,
    } = PixelTest::new(params, res);
    // Fine fans at the vertices near a fine contour point: the stretch's own vertices and the
    // ones where it meets the coarse outline (an mDP vertex is within ε of its contour).
    let mut fans = FineFans::new(fine_join, epsilon + res, approx.len());
    assert!(
        field.exact_below() >= Grid::surely_free(threshold, res).ceil(),
        "stage 2b needs the distance field exact up to {} px",
        field_reach_px(params, res)
    );
    // Each mDP polygon's box grown by the growth's reach: a point outside is not covered.
    let reach = params.grow() / (params.max_join_angle / 2.0).cos() + 1e-6;
    let mut boxes: Vec<Option<Rect>> = approx.iter().map(|a| grown_box(&a.mdp, reach)).collect();
    // The grid's verdicts are needed within two cells of a covered centre (a blob, its rim
    // and their 2 × 2 windows), so only within the boxes, with a margin that also holds the
    // refined polygons (they stay within a fine tolerance of the same contours).
    let pad = Point::splat(4.0 * res);
    let regions: Vec<Rect> = boxes
        .iter()
        .flatten()
        .map(|b| Rect::new(b.min - pad, b.max + pad))
        .collect();
    let mut near = Vec::new();
    let mut grid = Grid::new(
        map,
        field,
        threshold,
        (r - res).max(0.0),
        &regions,
        &mut near,
    );
    // Witnesses: points free in the true model that no grown polygon may cover, the query
    // points with clearance ≥ R and the bottlenecks of passages too narrow for the pixel test
    // (saddles.rs). A covered one refines the outlines near it, and gets corner fans fine
    // enough for its slack (clearance − R) when that is at least `min_slack`.
    let min_slack = 4.0 * params.corner_excess_at(MIN_SPOT_JOIN) + 1e-6;
    let mut witnesses: Vec<Saddle> = keep_free
        .iter()
        .filter(|&&p| map.bounds().contains(p))
        .map(|&p| Saddle {
            point: p,
            clearance: map.clearance(p, threshold + res),
        })
        .filter(|w| w.clearance >= r)
        .collect();
    let queries = witnesses.len();
    witnesses.extend(sub_pixel_saddles(map, &near, r + min_slack, threshold));
    let mut spotted = vec![false; witnesses.len()];
    let mut tolerances: Vec<Option<PointTolerances>> = vec![None; approx.len()];
    // How many times each obstacle was refined (its reach doubles each time).
    let mut times = vec![0u32; approx.len()];
    let base_reach = r + excess + 2.0 * epsilon + res;
    let mut pieces = Vec::new();
    let mut out = Refinement {
        join_angle: fine_join,
        sub_pixel_saddles: witnesses.len() - queries,
        ..Refinement::default()
    };
    // Blocking points of blobs no change has reached since they were found.
    let mut carried: Vec<Blocking> = Vec::new();
    // The cells whose cover may have changed since the last round (`None`: all).
    let mut dirty: Option<Rect> = None;
    for round in 0..=MAX_ROUNDS {
        let index = BoxIndex::new(&boxes, &map.bounds());
        grid.cover(approx, params, &fans, &boxes, dirty, &mut pieces);
        let mut blocking = grid.blocking(dirty.is_some(), &mut carried);
        if round == 0 {
            out.swallowed = grid.covered.len();
        }
        blocking.extend(carried.iter().copied());
        carried = blocking.clone();
        grid.clear_dirty();
        // Each with the tolerance its stretch needs, and whether it just got its fine fans
        // (a change of its own).
        let mut blocked: Vec<(Point, usize, Rect, f64, bool)> = blocking
            .iter()
            .map(|b| (b.point, b.owner, b.extent, fine, false))
            .collect();
        let mut moved = Vec::new();
        let mut still_covered = 0;
        for (k, w) in witnesses.iter().enumerate() {
            let p = w.point;
            let covering = index
                .containing(p, &boxes)
                .find(|&m| grown_contains(&approx[m].mdp, params, &fans, m, p, reach, &mut pieces));
            let Some(m) = covering else { continue };
            let slack = w.clearance - r;
            let saddle = k >= queries;
            let fresh = !spotted[k] && slack >= min_slack && round < MAX_ROUNDS;
            if saddle && !fresh {
                // A saddle gets one attempt: what still covers it is the traced outline itself
                // (a pixel the tracer added at a diagonal touch, or a fallback union).
                still_covered += 1;
                continue;
            }
            if fresh {
                // The outline near p is followed to within a quarter of the slack (the mDP
                // edge may end up twice that outside the contour), the fans at the vertices
                // whose fan could reach p exceed the disc by at most another quarter.
                let budget = slack / 4.0 - params.margin;
                let join = (2.0 * (1.0 / (1.0 + budget / r.max(1e-12))).acos()).min(fine_join);
                let spot = FanSpot {
                    at: p,
                    reach: reach + res,
                    join_angle: join,
                };
                let pad = Point::splat(spot.reach + reach + res);
                moved.push(Rect::new(p - pad, p + pad));
                fans.spots.push(spot);
                spotted[k] = true;
                out.sub_pixel_refined += usize::from(saddle);
            }
            blocked.push((p, m, Rect::new(p, p), fine.min(slack / 4.0), fresh));
        }
        out.sub_pixel_unresolved = still_covered;
        if round == MAX_ROUNDS {
            out.unresolved = blocked.len();
            break;
        }
        // Lower the tolerance near each blocking point on the obstacles whose grown mDP
        // polygon reaches it.
        let mut changed = vec![false; approx.len()];
        let mut unresolved = 0;
        for &(p, owner, extent, tolerance, fresh) in &blocked {
            let mut found = fresh;
            let mut near: Vec<usize> = index
                .containing(p, &boxes)
                .filter(|&m| {
                    m != owner && distance_segment_polygon(p, p, &approx[m].mdp) < r + excess + 1e-6
                })
                .chain(std::iter::once(owner))
                .collect();
            near.sort_unstable();
            near.dedup();
            for m in near {
                let reach = base_reach * f64::from(1u32 << times[m].min(20));
                let tol = tolerances[m]
                    .get_or_insert_with(|| PointTolerances::uniform(&obstacles[m], epsilon));
                let o = &obstacles[m];
                let rings = std::iter::once((&o.outer, &mut tol.outer))
                    .chain(o.holes.iter().zip(tol.holes.iter_mut()));
                for (ring, t) in rings {
                    for (q, e) in ring.iter().zip(t.iter_mut()) {
                        if *e > tolerance && distance_to_rect(*q, &extent) <= reach {
                            *e = tolerance;
                            changed[m] = true;
                            found = true;
                        }
                    }
                }
            }
            unresolved += usize::from(!found);
        }
        out.unresolved = unresolved;
        if !changed.contains(&true) && moved.is_empty() {
            break;
        }
        out.rounds = round + 1;
        // Re-approximate the changed obstacles; the cells near the vertices that moved (and
        // near the new fan spots) are the only ones whose cover can change.
        for m in (0..approx.len()).filter(|&m| changed[m]) {
            times[m] += 1;
            if let Some(tol) = &tolerances[m] {
                let before = std::mem::replace(
                    &mut approx[m],
                    approximate_obstacle_with(&obstacles[m], tol, &map.bounds())?,
                );
                // Finer fans near the new fine points: the cover may change around each of
                // the polygon's vertices there.
                let o = &obstacles[m];
                fans.set_points(
                    m,
                    std::iter::once((&o.outer, &tol.outer))
                        .chain(o.holes.iter().zip(&tol.holes))
                        .flat_map(|(ring, t)| ring.iter().zip(t).filter(|(_, e)| **e <= fine))
                        .map(|(q, _)| *q)
                        .collect(),
                );
                let pad = Point::splat(reach + res);
                let rings = std::iter::once(&before.mdp.exterior).chain(&before.mdp.holes);
                moved.extend(
                    rings
                        .flatten()
                        .filter(|&&v| fans.at(m, v).is_some())
                        .map(|&v| Rect::new(v - pad, v + pad)),
                );
                moved_vertices(&before.mdp, &approx[m].mdp, reach + res, &mut moved);
                boxes[m] = grown_box(&approx[m].mdp, reach);
            }
        }
        dirty = Some(grid.mark_dirty(&moved));
    }
    out.fans = fans;
    out.obstacles = tolerances
        .iter()
        .enumerate()
        .filter_map(|(obstacle, t)| {
            let t = t.as_ref()?;
            let refined_points = t
                .outer
                .iter()
                .chain(t.holes.iter().flatten())
                .filter(|&&e| e < epsilon)
                .count();
            Some(RefinedObstacle {
                obstacle,
                epsilon: t.finest(),
                refined_points,
            })
        })
        .collect();
    Ok(out)
}

/// The grown boxes bucketed on a grid, so a point's covering candidates are found without
/// testing every obstacle (noisy maps have tens of thousands).
struct BoxIndex {
    /// Each box as the segment between its corners (the grid buckets a segment by its box).
    grid: SegmentGrid,
    /// The obstacle of each segment.
    ids: Vec<usize>,
}

impl BoxIndex {
    fn new(boxes: &[Option<Rect>], area: &Rect) -> Self {
        let (ids, segments): (Vec<usize>, Vec<(Point, Point)>) = boxes
            .iter()
            .enumerate()
            .filter_map(|(m, b)| b.map(|b| (m, (b.min, b.max))))
            .unzip();
        Self {
            grid: SegmentGrid::new(segments, area),
            ids,
        }
    }

    /// The obstacles whose box contains `p`, ascending.
    fn containing<'a>(
        &'a self,
        p: Point,
        boxes: &'a [Option<Rect>],
    ) -> impl Iterator<Item = usize> + 'a {
        let mut found = Vec::new();
        self.grid.any_near(p, p, |k| {
            let m = self.ids[k];
            if boxes[m].is_some_and(|b| b.contains(p)) {
                found.push(m);
            }
            false
        });
        found.sort_unstable();
        found.dedup();
        found.into_iter()
    }
}

/// The bounding box of `poly` grown by `reach` on every side.
fn grown_box(poly: &Polygon, reach: f64) -> Option<Rect> {
    let b = bounding_box(&poly.exterior)?;
    Some(Rect::new(
        b.min - Point::splat(reach),
        b.max + Point::splat(reach),
    ))
}

/// A swallowed blob that changes the topology: a cell and its point, a covering polygon, and
/// the blob's extent.
#[derive(Debug, Clone, Copy)]
struct Blocking {
    cell: usize,
    point: Point,
    owner: usize,
    /// The box around the blob's cell centres.
    extent: Rect,
}

/// The distance from `p` to the closed rectangle `r`.
fn distance_to_rect(p: Point, r: &Rect) -> f64 {
    (r.min - p).max(p - r.max).max(Point::ZERO).length()
}

/// The boxes, grown by `reach`, around every vertex of `before` or `after` that the other
/// lacks, with its two edges: outside them the two grown polygons are the same.
fn moved_vertices(before: &Polygon, after: &Polygon, reach: f64, out: &mut Vec<Rect>) {
    use std::collections::HashSet;
    let key = |p: &Point| (p.x.to_bits(), p.y.to_bits());
    let rings = |poly: &Polygon| -> HashSet<(u64, u64)> {
        std::iter::once(&poly.exterior)
            .chain(&poly.holes)
            .flatten()
            .map(key)
            .collect()
    };
    let (set_before, set_after) = (rings(before), rings(after));
    for (poly, other) in [(before, &set_after), (after, &set_before)] {
        for ring in std::iter::once(&poly.exterior).chain(&poly.holes) {
            let n = ring.len();
            for (k, v) in ring.iter().enumerate() {
                if other.contains(&key(v)) {
                    continue;
                }
                let (p, q) = (ring[(k + n - 1) % n], ring[(k + 1) % n]);
                let lo = v.min(p).min(q) - Point::splat(reach);
                let hi = v.max(p).max(q) + Point::splat(reach);
                out.push(Rect::new(lo, hi));
            }
        }
    }
}

/// The pieces whose union is `poly` grown as [`super::inflate`] grows it, into `out`
/// (`poly`'s own rings first, as one even-odd shape, then one ring per piece).
fn grown_pieces(
    poly: &Polygon,
    params: &InflateParams,
    fans: &FineFans,
    m: usize,
    out: &mut Vec<Vec<Point>>,
) {
    out.clear();
    let grow = params.grow();
    if grow > 0.0 {
        let join = |v: Point| fans.at(m, v).unwrap_or(params.max_join_angle);
        for ring in std::iter::once(&poly.exterior).chain(&poly.holes) {
            swept_pieces(ring, grow, &join, out);
        }
    }
}

/// Whether `p` is inside `poly` grown as [`super::inflate`] grows it: inside `poly`, or in a
/// piece of an edge or corner within `reach` (the growth's farthest) of p. Only those pieces
/// are built, so a long outline costs one pass over its vertices.
fn grown_contains(
    poly: &Polygon,
    params: &InflateParams,
    fans: &FineFans,
    m: usize,
    p: Point,
    reach: f64,
    pieces: &mut Vec<Vec<Point>>,
) -> bool {
    if contains(poly, p) {
        return true;
    }
    let grow = params.grow();
    if grow <= 0.0 {
        return false;
    }
    let join = |v: Point| fans.at(m, v).unwrap_or(params.max_join_angle);
    for ring in std::iter::once(&poly.exterior).chain(&poly.holes) {
        let n = ring.len();
        for k in 0..n {
            let (v, q) = (ring[k], ring[(k + 1) % n]);
            if distance_point_segment(p, v, q) > reach {
                continue;
            }
            // The edge v → q with its two corners: the pieces of the window (prev, v, q, next)
            // that belong to this edge.
            let window = [ring[(k + n - 1) % n], v, q, ring[(k + 2) % n]];
            pieces.clear();
            swept_pieces(&window, grow, &join, pieces);
            // swept_pieces on the closed window: edge 1 (v → q) is piece 1; the corners at v
            // and q are the fans of window vertices 1 and 2, when convex.
            let corner_of = |piece: &Vec<Point>| piece.first().is_some_and(|&c| c == v || c == q);
            if pieces
                .iter()
                .enumerate()
                .filter(|(i, piece)| *i == 1 || (*i >= 4 && corner_of(piece)))
                .any(|(_, piece)| contains(&Polygon::new(piece.clone(), vec![]), p))
            {
                return true;
            }
        }
    }
    false
}

/// Per-cell flags of [`Grid`]: one byte a cell, so a round touches no other per-pixel memory.
mod flag {
    /// Clearance ≥ the threshold.
    pub const FREE: u8 = 1;
    /// Free and inside a grown mDP polygon this round.
    pub const COVERED: u8 = 2;
    /// Already put in a blob this round.
    pub const VISITED: u8 = 4;
    /// In the blob being tested.
    pub const IN_BLOB: u8 = 8;
    /// Top-left cell of a 2 × 2 window already counted for the blob being tested.
    pub const SEEN: u8 = 16;
    /// Reached by the blob's 4-connected pass.
    pub const FOUR: u8 = 32;
}

/// Blocking blobs per round whose owners are found by scanning the covered cells; past them
/// the covered cells are sorted once and searched.
const SCANNED_BLOCKING: usize = 16;

/// Centres tested at once on the fast path of [`Grid::new`].
const CHUNK: usize = 16;

/// Side of the square tiles, in cells, by which the cells near moved vertices are tracked.
const TILE: usize = 8;

/// The pixel centres of a map with their clearance verdict, padded by one cell of "not free"
/// on every side so that the 8 neighbours of a cell are constant index offsets, and the
/// per-round marks of the refinement (cleared by walking the marked cells, never the grid).
struct Grid {
    w: usize,
    h: usize,
    res: f64,
    origin: Point,
    /// [`flag`]s, row-major from the top row, (w + 2) × (h + 2) with the pad.
    cells: Vec<u8>,
    /// The runs of free centres of each row, as inclusive (first, last) columns; row `r`'s
    /// are `runs[row_start[r]..row_start[r + 1]]`.
    runs: Vec<(u32, u32)>,
    row_start: Vec<usize>,
    /// Index offsets of the 8 neighbours.
    offsets: [isize; 8],
    /// The covered cells this round, each with 1 + the index of the first grown polygon
    /// covering it.
    covered: Vec<(usize, u32)>,
    /// Per tile of TILE × TILE padded cells: near a vertex that moved in the last
    /// re-approximation (the only cells whose cover may have changed).
    dirty: Vec<bool>,
    /// The dirty tiles.
    dirty_tiles: Vec<usize>,
    /// Summed-area table of `dirty`, (tiles per row + 1) × (tile rows + 1).
    dirty_sum: Vec<u32>,
    /// Tiles per row.
    tiles_w: usize,
}

impl Grid {
    /// The squared centre distance, px², from which on a centre surely has clearance
    /// ≥ `threshold` (see [`Grid::new`]).
    fn surely_free(threshold: f64, res: f64) -> f64 {
        (threshold / res + std::f64::consts::FRAC_1_SQRT_2).powi(2)
    }

    /// The grid of `map`'s free centres (clearance ≥ `threshold`) inside the regions
    /// `within` (elsewhere no centre is free: the refinement looks only near the grown
    /// polygons); the centres there that are not free but may have clearance ≥ `band`
    /// (estimated from the field) and are ridge cells (those near a sub-pixel passage's
    /// bottleneck) go to `near` as (row, col).
    fn new(
        map: &OccupancyMap,
        field: &DistanceField,
        threshold: f64,
        band: f64,
        within: &[Rect],
        near: &mut Vec<(u32, u32)>,
    ) -> Grid {
        let (w, h, res, origin) = (map.width(), map.height(), map.resolution(), map.origin());
        let stride = w + 2;
        let mut cells = vec![0u8; stride * (h + 2)];
        let bounds = map.bounds();
        // With d the distance to the nearest occupied centre, the nearest occupied square is
        // between d − res/√2 (half a diagonal) and d − res/2 away: that centre's own square is
        // hypot(max(|dx| − ½, 0), max(|dy| − ½, 0)) ≤ hypot(dx, dy) − ½ pixels away. Only the
        // thin band between the two needs the exact clearance; the field is compared squared,
        // in pixels².
        let t = threshold / res;
        let surely_free = Self::surely_free(threshold, res);
        let never_free = (t + 0.5 - 1e-9).max(0.0).powi(2);
        let band_d2 = (band / res + 0.5).max(0.0).powi(2);
        // The field's squared distances are whole numbers: d2 ≥ surely_free ⟺ d2 ≥ its ceiling.
        let surely_free_u = surely_free.ceil().min(f64::from(u32::MAX)) as u32;
        // Below both `never_free` and `band_d2` a centre is neither free nor a ridge
        // candidate: d2 < dull_u ⟺ d2 < both (whole numbers).
        let dull_u = never_free.min(band_d2).ceil().min(f64::from(u32::MAX)) as u32;
        // In the band, the squares that can be nearer than t: occupied centres at an offset
        // (dx, dy) with dx² + dy² below `surely_free` (farther ones are ≥ t away) and both
        // non-zero (on an axis the square is √(dx² + dy²) − ½ ≥ t away), whose square is
        // (|dx| − ½)² + (|dy| − ½)² < t² away; those nearer than the nearest centre d are
        // not occupied. Sorted by dx² + dy², so a centre checks only those at ≥ d.
        let k = (t + 1.0).ceil() as i32;
        let mut danger: Vec<(f64, isize, isize)> = (-k..=k)
            .flat_map(|dy| (-k..=k).map(move |dx| (dx, dy)))
            .filter(|&(dx, dy)| dx != 0 && dy != 0)
            .filter_map(|(dx, dy)| {
                let q = f64::from(dx * dx + dy * dy);
                let e = (f64::from(dx.abs()) - 0.5).powi(2) + (f64::from(dy.abs()) - 0.5).powi(2);
                (q < surely_free && e < t * t).then_some((q, dy as isize, dx as isize))
            })
            .collect();
        danger.sort_by(|a, b| a.0.total_cmp(&b.0));
        let exactly_free = |row: usize, col: usize, d2: f64| {
            let first = danger.partition_point(|&(q, _, _)| q < d2);
            !danger[first..]
                .iter()
                .any(|&(_, dr, dc)| map.is_occupied(row as isize + dr, col as isize + dc))
        };
        // The columns whose centre is ≥ `reach` from the side walls.
        let columns = |reach: f64| {
            let lo = ((bounds.min.x + reach - origin.x) / res - 0.5)
                .ceil()
                .max(0.0) as usize;
            let hi = ((bounds.max.x - reach - origin.x) / res - 0.5).floor();
            let end = if hi < 0.0 {
                0
            } else {
                (hi as usize + 1).min(w)
            };
            lo..end.max(lo)
        };
        let (free_cols, band_cols) = (columns(threshold), columns(band));
        let mut runs = Vec::new();
        let mut row_buf = Vec::new();
        let mut row_start = Vec::with_capacity(h + 1);
        // Candidates for the ridge test, (row, col), tested once the pass has read the field
        // two rows below them (so the rows it reads are still in cache).
        let ridges = Ridges::new(map, field);
        let mut pending: std::collections::VecDeque<(u32, u32)> = Default::default();
        let mut flush = |pending: &mut std::collections::VecDeque<(u32, u32)>, upto: usize| {
            while let Some(&(r, c)) = pending.front() {
                if r as usize + 3 > upto {
                    break;
                }
                pending.pop_front();
                if ridges.is_ridge(r as usize, c as usize) {
                    near.push((r, c));
                }
            }
        };
        // The regions' cells, (first row, last row, first column, last column), by first row:
        // a sweep keeps those on the current row.
        let top = origin.y + h as f64 * res;
        let mut regions: Vec<(usize, usize, usize, usize)> = within
            .iter()
            .filter_map(|r| {
                let row_lo = ((top - r.max.y) / res - 0.5).ceil().max(0.0);
                let row_hi = ((top - r.min.y) / res - 0.5).floor().min(h as f64 - 1.0);
                let col_lo = ((r.min.x - origin.x) / res - 0.5).ceil().max(0.0);
                let col_hi = ((r.max.x - origin.x) / res - 0.5)
                    .floor()
                    .min(w as f64 - 1.0);
                (row_hi >= row_lo && col_hi >= col_lo).then_some((
                    row_lo as usize,
                    row_hi as usize,
                    col_lo as usize,
                    col_hi as usize,
                ))
            })
            .collect();
        regions.sort_unstable();
        let (mut next, mut active, mut spans) = (0, Vec::new(), Vec::new());
        for row in 0..h {
            flush(&mut pending, row);
            row_start.push(runs.len());
            while next < regions.len() && regions[next].0 <= row {
                active.push(regions[next]);
                next += 1;
            }
            active.retain(|a| a.1 >= row);
            let y = origin.y + (h - row) as f64 * res - res / 2.0;
            let wall = (y - bounds.min.y).min(bounds.max.y - y);
            if wall < band || active.is_empty() {
                continue;
            }
            // This row's columns inside a region (merged) and off the walls.
            spans.clear();
            spans.extend(active.iter().map(|a| (a.2, a.3 + 1)));
            spans.sort_unstable();
            let mut merged: Vec<(usize, usize)> = Vec::with_capacity(spans.len());
            for &(lo, hi) in &spans {
                match merged.last_mut() {
                    Some(last) if lo <= last.1 => last.1 = last.1.max(hi),
                    _ => merged.push((lo, hi)),
                }
            }
            let row_free = wall >= threshold;
            let base = (row + 1) * stride + 1;
            let d2s = field.squared_row(row, &mut row_buf);
            for &(lo, hi) in &merged {
                let (start, end) = (lo.max(band_cols.start), hi.min(band_cols.end));
                let mut run: Option<u32> = None;
                let mut col = start;
                while col < end {
                    // Most centres are far from every obstacle: whole chunks of surely free
                    // ones are flagged at once (a compare that vectorises, then a fill).
                    if row_free && col >= free_cols.start && col + CHUNK <= free_cols.end.min(end) {
                        let chunk = &d2s[col..col + CHUNK];
                        if chunk
                            .iter()
                            .fold(true, |all, &d| all & (d >= surely_free_u))
                        {
                            cells[base + col..base + col + CHUNK].fill(flag::FREE);
                            run.get_or_insert(col as u32);
                            col += CHUNK;
                            continue;
                        }
                    }
                    // Inside and next to the obstacles, whole chunks are neither free nor
                    // in the ridge band: they end the run and are skipped.
                    if col + CHUNK <= end {
                        let chunk = &d2s[col..col + CHUNK];
                        if chunk.iter().fold(true, |all, &d| all & (d < dull_u)) {
                            if let Some(first) = run.take() {
                                runs.push((first, col as u32 - 1));
                            }
                            col += CHUNK;
                            continue;
                        }
                    }
                    // u32::MAX (nothing occupied) is far beyond every threshold.
                    let d2 = f64::from(d2s[col]);
                    let free = d2 >= surely_free && row_free && free_cols.contains(&col)
                        || (d2 >= never_free
                            && d2 < surely_free
                            && row_free
                            && free_cols.contains(&col)
                            && exactly_free(row, col, d2));
                    if free {
                        cells[base + col] = flag::FREE;
                        run.get_or_insert(col as u32);
                    } else {
                        if d2 >= band_d2 {
                            pending.push_back((row as u32, col as u32));
                        }
                        if let Some(first) = run.take() {
                            runs.push((first, col as u32 - 1));
                        }
                    }
                    col += 1;
                }
                if let Some(first) = run {
                    runs.push((first, end as u32 - 1));
                }
            }
        }
        flush(&mut pending, usize::MAX);
        row_start.push(runs.len());
        let s = stride as isize;
        Grid {
            w,
            h,
            res,
            origin,
            cells,
            runs,
            row_start,
            offsets: [-s - 1, -s, -s + 1, -1, 1, s - 1, s, s + 1],
            covered: Vec::new(),
            dirty: vec![false; stride.div_ceil(TILE) * (h + 2).div_ceil(TILE)],
            dirty_tiles: Vec::new(),
            dirty_sum: Vec::new(),
            tiles_w: stride.div_ceil(TILE),
        }
    }

    /// Whether padded cell `i` is in a dirty tile.
    fn is_dirty(&self, i: usize) -> bool {
        let stride = self.w + 2;
        self.dirty[(i / stride / TILE) * self.tiles_w + (i % stride) / TILE]
    }

    /// The padded index of pixel (row, col).
    fn index(&self, row: usize, col: usize) -> usize {
        (row + 1) * (self.w + 2) + col + 1
    }

    /// The world position of the centre of the cell with padded index `i`.
    fn centre(&self, i: usize) -> Point {
        let (row, col) = (i / (self.w + 2) - 1, i % (self.w + 2) - 1);
        Point::new(
            self.origin.x + (col as f64 + 0.5) * self.res,
            self.origin.y + (self.h - row) as f64 * self.res - self.res / 2.0,
        )
    }

    fn has(&self, i: usize, f: u8) -> bool {
        self.cells[i] & f != 0
    }

    /// Whether cell `i` is free and not covered.
    fn kept(&self, i: usize) -> bool {
        self.cells[i] & (flag::FREE | flag::COVERED) == flag::FREE
    }

    /// Marks free cell `i` as covered by polygon `tag − 1`, unless it already is.
    fn mark(&mut self, i: usize, tag: u32) {
        if self.cells[i] & (flag::FREE | flag::COVERED) == flag::FREE {
            self.cells[i] |= flag::COVERED;
            self.covered.push((i, tag));
        }
    }

    /// Marks the tiles holding cells of `rects` dirty; returns the box around the rects.
    fn mark_dirty(&mut self, rects: &[Rect]) -> Rect {
        let mut all = Rect::new(Point::splat(f64::INFINITY), Point::splat(f64::NEG_INFINITY));
        for rect in rects {
            all = Rect::new(all.min.min(rect.min), all.max.max(rect.max));
            let Some((rows, cols)) = self.cells_in(rect) else {
                continue;
            };
            // Padded row and column = pixel row and column + 1.
            for tr in (rows.start() + 1) / TILE..=(rows.end() + 1) / TILE {
                for tc in (cols.start() + 1) / TILE..=(cols.end() + 1) / TILE {
                    let t = tr * self.tiles_w + tc;
                    if !self.dirty[t] {
                        self.dirty[t] = true;
                        self.dirty_tiles.push(t);
                    }
                }
            }
        }
        // Summed-area table of the dirty tiles, for `touches_dirty`.
        let tw = self.tiles_w;
        let th = self.dirty.len() / tw;
        self.dirty_sum.clear();
        self.dirty_sum.resize((tw + 1) * (th + 1), 0);
        for tr in 0..th {
            for tc in 0..tw {
                let here = u32::from(self.dirty[tr * tw + tc]);
                self.dirty_sum[(tr + 1) * (tw + 1) + tc + 1] = here
                    + self.dirty_sum[tr * (tw + 1) + tc + 1]
                    + self.dirty_sum[(tr + 1) * (tw + 1) + tc]
                    - self.dirty_sum[tr * (tw + 1) + tc];
            }
        }
        all
    }

    /// Whether a cell whose centre lies in `rect` may be in a dirty tile (whole tiles are
    /// tested), from the summed-area table `mark_dirty` left.
    fn touches_dirty(&self, rect: &Rect) -> bool {
        let Some((rows, cols)) = self.cells_in(rect) else {
            return false;
        };
        let tw = self.tiles_w + 1;
        let th = self.dirty_sum.len() / tw;
        if th == 0 {
            return false;
        }
        let (r0, r1) = (
            (rows.start() + 1) / TILE,
            ((rows.end() + 1) / TILE + 1).min(th - 1),
        );
        let (c0, c1) = (
            (cols.start() + 1) / TILE,
            ((cols.end() + 1) / TILE + 1).min(tw - 1),
        );
        let sum = |r: usize, c: usize| i64::from(self.dirty_sum[r * tw + c]);
        sum(r1, c1) - sum(r0, c1) - sum(r1, c0) + sum(r0, c0) > 0
    }

    fn clear_dirty(&mut self) {
        for k in 0..self.dirty_tiles.len() {
            let t = self.dirty_tiles[k];
            self.dirty[t] = false;
        }
        self.dirty_tiles.clear();
    }

    /// The rows and columns whose centres lie in `rect` (`None` if there are none).
    fn cells_in(
        &self,
        rect: &Rect,
    ) -> Option<(
        std::ops::RangeInclusive<usize>,
        std::ops::RangeInclusive<usize>,
    )> {
        let (res, o) = (self.res, self.origin);
        let top = o.y + self.h as f64 * res;
        // Centre of (row, col): (o.x + (col + ½)·res, top − (row + ½)·res).
        let row_lo = ((top - rect.max.y) / res - 0.5).ceil().max(0.0);
        let row_hi = ((top - rect.min.y) / res - 0.5)
            .floor()
            .min(self.h as f64 - 1.0);
        let col_lo = ((rect.min.x - o.x) / res - 0.5).ceil().max(0.0);
        let col_hi = ((rect.max.x - o.x) / res - 0.5)
            .floor()
            .min(self.w as f64 - 1.0);
        (row_hi >= row_lo && col_hi >= col_lo).then_some((
            row_lo as usize..=row_hi as usize,
            col_lo as usize..=col_hi as usize,
        ))
    }

    /// Marks every free centre inside a grown mDP polygon with its owner. With `dirty`, only
    /// the `DIRTY` cells (inside that box) are marked again: elsewhere nothing moved.
    fn cover(
        &mut self,
        approx: &[ApproxObstacle],
        params: &InflateParams,
        fans: &FineFans,
        boxes: &[Option<Rect>],
        dirty: Option<Rect>,
        pieces: &mut Vec<Vec<Point>>,
    ) {
        let mut covered = std::mem::take(&mut self.covered);
        covered.retain(|&(i, _)| {
            let clear = dirty.is_none() || self.is_dirty(i);
            if clear {
                self.cells[i] &= !flag::COVERED;
            }
            !clear
        });
        self.covered = covered;
        let only_dirty = dirty.is_some();
        let mut xs = Vec::new();
        let mut edges = Vec::new();
        for (m, a) in approx.iter().enumerate() {
            if !boxes[m].is_some_and(|b| !only_dirty || self.touches_dirty(&b)) {
                continue;
            }
            let tag = m as u32 + 1;
            self.fill_polygon(&a.mdp, dirty, tag, only_dirty, &mut xs, &mut edges);
            grown_pieces(&a.mdp, params, fans, m, pieces);
            for ring in pieces.iter() {
                if bounding_box(ring).is_some_and(|b| !only_dirty || self.touches_dirty(&b)) {
                    self.rasterise(ring, tag, only_dirty, &mut xs);
                }
            }
        }
    }

    /// Marks the free centres inside `poly` (even-odd over its rings), in the rows of
    /// `rows_of` if given: an active-edge scan, so each row costs only the edges it crosses.
    fn fill_polygon(
        &mut self,
        poly: &Polygon,
        rows_of: Option<Rect>,
        tag: u32,
        only_dirty: bool,
        xs: &mut Vec<f64>,
        edges: &mut Vec<(Point, Point)>,
    ) {
        let Some(bb) = bounding_box(&poly.exterior) else {
            return;
        };
        let bb = match rows_of {
            Some(d) => Rect::new(
                Point::new(bb.min.x, bb.min.y.max(d.min.y)),
                Point::new(bb.max.x, bb.max.y.min(d.max.y)),
            ),
            None => bb,
        };
        let Some((rows, _)) = self.cells_in(&Rect::new(
            Point::new(self.origin.x, bb.min.y),
            Point::new(self.origin.x + self.w as f64 * self.res, bb.max.y),
        )) else {
            return;
        };
        edges.clear();
        edges.extend(
            std::iter::once(&poly.exterior)
                .chain(&poly.holes)
                .flat_map(|r| crate::geometry::ring_edges(r))
                .filter(|(a, b)| a.y != b.y),
        );
        // Rows run downward (y decreasing): an edge enters when y drops below its top.
        edges.sort_by(|p, q| p.0.y.max(p.1.y).total_cmp(&q.0.y.max(q.1.y)).reverse());
        let top = self.origin.y + self.h as f64 * self.res;
        let mut next = 0;
        let mut active: Vec<(Point, Point)> = Vec::new();
        for row in rows {
            let y = top - (row as f64 + 0.5) * self.res;
            while next < edges.len() && edges[next].0.y.max(edges[next].1.y) > y {
                active.push(edges[next]);
                next += 1;
            }
            active.retain(|(a, b)| a.y.min(b.y) <= y);
            xs.clear();
            for &(a, b) in &active {
                if (a.y <= y) != (b.y <= y) {
                    xs.push(a.x + (y - a.y) / (b.y - a.y) * (b.x - a.x));
                }
            }
            self.mark_row(row, xs, tag, only_dirty);
        }
    }

    /// Marks the free centres inside the small ring `ring` (even-odd) with `tag`.
    fn rasterise(&mut self, ring: &[Point], tag: u32, only_dirty: bool, xs: &mut Vec<f64>) {
        let Some(bb) = bounding_box(ring) else {
            return;
        };
        let Some((rows, _)) = self.cells_in(&Rect::new(
            Point::new(self.origin.x, bb.min.y),
            Point::new(self.origin.x + self.w as f64 * self.res, bb.max.y),
        )) else {
            return;
        };
        let top = self.origin.y + self.h as f64 * self.res;
        for row in rows {
            let y = top - (row as f64 + 0.5) * self.res;
            xs.clear();
            for (a, b) in crate::geometry::ring_edges(ring) {
                if (a.y <= y) != (b.y <= y) {
                    xs.push(a.x + (y - a.y) / (b.y - a.y) * (b.x - a.x));
                }
            }
            self.mark_row(row, xs, tag, only_dirty);
        }
    }

    /// Marks the free centres of `row` between the pairs of sorted crossings `xs`.
    fn mark_row(&mut self, row: usize, xs: &mut [f64], tag: u32, only_dirty: bool) {
        xs.sort_by(f64::total_cmp);
        let (res, ox) = (self.res, self.origin.x);
        let (lo, hi) = (self.row_start[row], self.row_start[row + 1]);
        for pair in xs.chunks_exact(2) {
            let c0 = ((pair[0] - ox) / res - 0.5).ceil().max(0.0);
            let c1 = ((pair[1] - ox) / res - 0.5).floor();
            if c1 < c0 {
                continue;
            }
            let (c0, c1) = (c0 as u32, (c1.min(self.w as f64 - 1.0)) as u32);
            // The free runs overlapping [c0, c1].
            let first = lo + self.runs[lo..hi].partition_point(|&(_, last)| last < c0);
            for k in first..hi {
                let (s, e) = self.runs[k];
                if s > c1 {
                    break;
                }
                for col in s.max(c0)..=e.min(c1) {
                    let i = self.index(row, col as usize);
                    if !only_dirty || self.is_dirty(i) {
                        self.mark(i, tag);
                    }
                }
            }
        }
    }

    /// One point of every blob of covered free centres (per covering polygon) whose return
    /// would change the topology of the kept free centres.
    ///
    /// Putting a blob B back keeps the topology iff it touches exactly one kept component
    /// (ΔC = 0) and changes no hole (ΔH = 0). The Euler number χ = C − H changes by
    /// Δχ = ΔC − ΔH, with ΔC = 1 − k ≤ 0 when B touches k ≥ 1 components. A hole can only
    /// vanish if a whole 4-connected background component lies in B; when none does, ΔH ≥ 0,
    /// so Δχ = 0 forces ΔC = ΔH = 0. Hence B blocks iff it touches no kept centre, Δχ ≠ 0, or
    /// one of its 4-connected parts has no background neighbour outside B: all local tests,
    /// with no labelling of the whole grid.
    ///
    /// With `only_dirty`, only the blobs with a cell in a dirty tile are tested (the others are as
    /// they were), and the `carried` blockings of blobs tested again are dropped (they are
    /// found again if they still block).
    fn blocking(&mut self, only_dirty: bool, carried: &mut Vec<Blocking>) -> Vec<Blocking> {
        let mut out = Vec::new();
        let mut stack = Vec::new();
        let mut blob = Vec::new();
        let mut rim = Vec::new();
        let offsets = self.offsets;
        // The covered cells by index, for the owners of blocking blobs once there are many
        // (the first few scan the covered cells: cheaper than sorting them).
        let mut by_cell: Vec<(usize, u32)> = Vec::new();
        let mut blocked = 0;
        for k in 0..self.covered.len() {
            let s = self.covered[k].0;
            if self.has(s, flag::VISITED) || (only_dirty && !self.is_dirty(s)) {
                continue;
            }
            blob.clear();
            rim.clear();
            self.cells[s] |= flag::VISITED | flag::IN_BLOB;
            stack.push(s);
            let mut touches_kept = false;
            while let Some(i) = stack.pop() {
                blob.push(i);
                let mut on_rim = false;
                for j in offsets.iter().map(|&o| (i as isize + o) as usize) {
                    if self.has(j, flag::COVERED) {
                        if !self.has(j, flag::VISITED) {
                            self.cells[j] |= flag::VISITED | flag::IN_BLOB;
                            stack.push(j);
                        }
                    } else {
                        on_rim = true;
                        touches_kept |= self.has(j, flag::FREE);
                    }
                }
                if on_rim {
                    rim.push(i);
                }
            }
            let blocks = !touches_kept
                || self.euler_change(&rim) != 0
                || self.encloses_background(&blob, &mut stack);
            if blocks {
                // One point per covering polygon of the blob (its cells are still IN_BLOB):
                // its first cell.
                blocked += 1;
                if blocked > SCANNED_BLOCKING && by_cell.is_empty() {
                    by_cell.clone_from(&self.covered);
                    by_cell.sort_unstable();
                }
                let mut owners: Vec<(u32, usize)> = if by_cell.is_empty() {
                    self.covered
                        .iter()
                        .filter(|&&(i, _)| self.has(i, flag::IN_BLOB))
                        .map(|&(i, tag)| (tag, i))
                        .collect()
                } else {
                    blob.iter()
                        .filter_map(|&i| {
                            let k = by_cell.binary_search_by_key(&i, |c| c.0).ok()?;
                            Some((by_cell[k].1, i))
                        })
                        .collect()
                };
                owners.sort_unstable();
                owners.dedup_by_key(|o| o.0);
                let (first, last) = (self.centre(blob[0]), self.centre(blob[blob.len() - 1]));
                let extent = blob.iter().fold(Rect::new(first, last), |r, &i| {
                    let c = self.centre(i);
                    Rect::new(r.min.min(c), r.max.max(c))
                });
                out.extend(owners.into_iter().map(|(tag, cell)| Blocking {
                    cell,
                    point: self.centre(cell),
                    owner: tag as usize - 1,
                    extent,
                }));
            }
            for &i in &blob {
                self.cells[i] &= !(flag::IN_BLOB | flag::FOUR);
            }
        }
        carried.retain(|b| !self.has(b.cell, flag::VISITED) && !self.is_dirty(b.cell));
        for k in 0..self.covered.len() {
            let i = self.covered[k].0;
            self.cells[i] &= !flag::VISITED;
        }
        out
    }

    /// Whether a 4-connected part of the blob (its cells flagged `IN_BLOB`) has no
    /// 4-neighbour that is neither kept nor in the blob: then that part is a whole background
    /// component (a hole or a pocket).
    fn encloses_background(&mut self, blob: &[usize], stack: &mut Vec<usize>) -> bool {
        let s = (self.w + 2) as isize;
        let four = [-s, -1, 1, s];
        for &seed in blob {
            if self.has(seed, flag::FOUR) {
                continue;
            }
            self.cells[seed] |= flag::FOUR;
            stack.clear();
            stack.push(seed);
            let mut open = false;
            while let Some(i) = stack.pop() {
                for o in four {
                    let j = (i as isize + o) as usize;
                    if self.has(j, flag::IN_BLOB) {
                        if !self.has(j, flag::FOUR) {
                            self.cells[j] |= flag::FOUR;
                            stack.push(j);
                        }
                    } else if !self.kept(j) {
                        open = true;
                    }
                }
            }
            if !open {
                return true;
            }
        }
        false
    }

    /// 4 × the change of the Euler number (8-connected foreground: (n1 − n3 − 2·nD)/4 over the
    /// 2 × 2 windows) when the blob's cells (flagged `IN_BLOB`) join the kept ones; each
    /// window is counted once (flagged `SEEN` by its top-left cell, cleared at the end).
    /// A window of blob cells only counts 0 before (none kept) and after (all four), and
    /// every other window holding a blob cell holds a cell outside the blob, which is an 8-
    /// neighbour of it: so only the windows of the blob's `rim` (cells with a neighbour
    /// outside the blob) are counted.
    fn euler_change(&mut self, rim: &[usize]) -> i64 {
        // Padded indices: row and column 0 and the last ones are the pad (never kept).
        let stride = self.w + 2;
        // Per 2 × 2 window, 4 × its Euler contribution by its 4-bit foreground mask (bit k:
        // cell k of top-left, top-right, bottom-left, bottom-right): 1 for one cell, −1 for
        // three, −2 for a diagonal pair.
        const CONTRIBUTION: [i8; 16] = {
            let mut t = [0i8; 16];
            let mut m = 0;
            while m < 16 {
                t[m] = match (m as u32).count_ones() {
                    1 => 1,
                    3 => -1,
                    2 if m == 0b1001 || m == 0b0110 => -2,
                    _ => 0,
                };
                m += 1;
            }
            t
        };
        // Per cell: bit 0 kept now, bit 1 kept once the blob is back.
        let state = |c: u8| -> usize {
            let kept = usize::from(c & (flag::FREE | flag::COVERED) == flag::FREE);
            kept | ((kept | usize::from(c & flag::IN_BLOB != 0)) << 1)
        };
        let mut change = 0;
        let mut windows = Vec::with_capacity(rim.len() * 2);
        for &i in rim {
            for w in [i - stride - 1, i - stride, i - 1, i] {
                if self.cells[w] & flag::SEEN == 0 {
                    self.cells[w] |= flag::SEEN;
                    windows.push(w);
                    let q = [w, w + 1, w + stride, w + stride + 1].map(|j| state(self.cells[j]));
                    let (before, after) = q.iter().enumerate().fold((0, 0), |(b, a), (k, &s)| {
                        (b | (s & 1) << k, a | (s >> 1) << k)
                    });
                    change += i64::from(CONTRIBUTION[after]) - i64::from(CONTRIBUTION[before]);
                }
            }
        }
        for w in windows {
            self.cells[w] &= !flag::SEEN;
        }
        change
    }
}

/// The x intervals where the horizontal line at `y` is inside `poly` (even-odd over the
/// exterior and the holes).
fn scanline(poly: &Polygon, y: f64) -> Vec<(f64, f64)> {
    let mut xs: Vec<f64> = Vec::new();
    for ring in std::iter::once(&poly.exterior).chain(&poly.holes) {
        for (a, b) in crate::geometry::ring_edges(ring) {
            if (a.y <= y) != (b.y <= y) {
                xs.push(a.x + (y - a.y) / (b.y - a.y) * (b.x - a.x));
            }
        }
    }
    xs.sort_by(f64::total_cmp);
    xs.chunks_exact(2).map(|c| (c[0], c[1])).collect()
}

/// Whether `p` is inside `poly` (even-odd, exterior and holes).
fn contains(poly: &Polygon, p: Point) -> bool {
    scanline(poly, p.y)
        .iter()
        .any(|&(x0, x1)| p.x >= x0 && p.x <= x1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::approx::inflate;
    use crate::map::trace_contours;

    /// A field capped at [`field_reach_px`] is exact wherever the pixel test reads it, for
    /// robots from none to 60 px at any resolution.
    #[test]
    fn the_field_reach_covers_the_pixel_test() {
        for res in [0.01, 0.05, 0.1, 0.25] {
            for i in 0..=240 {
                let params = InflateParams::new(f64::from(i) * 0.25 * res);
                let reach = f64::from(field_reach_px(&params, res));
                let threshold = PixelTest::new(&params, res).threshold;
                assert!(
                    reach * reach >= Grid::surely_free(threshold, res).ceil(),
                    "{res} {i}"
                );
                assert!(
                    reach * res <= threshold + 3.0 * res,
                    "{res} {i}: {reach} px"
                );
            }
        }
    }

    /// Two 1 m blocks 1.3 m apart (0.1 m/px) in a 10 m × 6 m room: open for R = 0.5 in the
    /// pixel model (1.3 > 2R + 1 px), closed by mDP at ε = 1.
    fn two_blocks() -> OccupancyMap {
        OccupancyMap::from_fn(100, 60, 0.1, |c, r| {
            (20..30).contains(&r) && ((30..40).contains(&c) || (53..63).contains(&c))
        })
    }

    #[test]
    fn a_passage_closed_at_the_papers_epsilon_is_reopened() {
        let map = two_blocks();
        let field = DistanceField::new(&map);
        let params = InflateParams::new(0.5);
        let obstacles = trace_contours(&map);
        let eps = 1.0;
        let mut approx = super::super::approximate(&obstacles, eps, &map.bounds()).unwrap();
        let grown = |approx: &[ApproxObstacle]| {
            let mdp: Vec<Polygon> = approx.iter().map(|a| a.mdp.clone()).collect();
            inflate(&mdp, map.bounds(), &params).unwrap()
        };
        let gap = Point::new(4.65, 3.5);
        let closed = grown(&approx)
            .obstacles
            .iter()
            .any(|o| contains(&o.polygon, gap));
        let out = refine(&map, &field, &obstacles, &mut approx, eps, &params, &[]).unwrap();
        assert!(closed, "the test needs ε = 1 to close the gap");
        assert!(out.rounds >= 1 && !out.obstacles.is_empty(), "{out:?}");
        assert!(out.swallowed > 0, "{out:?}");
        // Each refined obstacle says how much of its outline got the fine tolerance.
        for o in &out.obstacles {
            let points = obstacles[o.obstacle].contour_points();
            assert!(
                o.refined_points > 0 && o.refined_points <= points,
                "{o:?} of {points}"
            );
            assert!(o.epsilon < eps);
        }
        assert_eq!(out.unresolved, 0);
        let cspace = grown(&approx);
        assert!(cspace.obstacles.iter().all(|o| !contains(&o.polygon, gap)));
        assert_eq!(cspace.obstacles.len(), 2, "the two blocks are apart again");
        // Refining again changes nothing.
        let again = refine(&map, &field, &obstacles, &mut approx, eps, &params, &[]).unwrap();
        assert_eq!(again.rounds, 0);
    }

    #[test]
    fn a_passage_one_pixel_wider_than_the_robot_is_found_for_a_large_robot() {
        // R = 0.8 m at 0.1 m/px: the inflation's 45° fans exceed the disc-swept set by 66 mm,
        // more than half a pixel. Two 1 m blocks 2R + 1 px apart: the centre line's clearance
        // is R + 50 mm. A test threshold with that excess (R + 71 mm) would not see the
        // passage; with the fans of ≤ 0.44 px at the refined stretches (R + 49 mm) it does.
        let map = OccupancyMap::from_fn(100, 70, 0.1, |c, r| {
            (30..40).contains(&r) && ((30..40).contains(&c) || (57..67).contains(&c))
        });
        let field = DistanceField::new(&map);
        let params = InflateParams::new(0.8);
        assert!(params.corner_excess() > 0.05);
        let obstacles = trace_contours(&map);
        let eps = 1.6;
        let mut approx = super::super::approximate(&obstacles, eps, &map.bounds()).unwrap();
        let gap = Point::new(4.85, 3.5);
        let paper = {
            let mdp: Vec<Polygon> = approx.iter().map(|a| a.mdp.clone()).collect();
            inflate(&mdp, map.bounds(), &params).unwrap()
        };
        assert!(
            paper.obstacles.iter().any(|o| contains(&o.polygon, gap)),
            "the test needs ε = 2R to close the gap"
        );
        let out = refine(&map, &field, &obstacles, &mut approx, eps, &params, &[]).unwrap();
        assert_eq!(out.unresolved, 0, "{out:?}");
        assert_eq!(out.obstacles.len(), 2, "{out:?}");
        assert!(params.corner_excess_at(out.join_angle) <= 0.044 + params.margin + 1e-12);
        let mdp: Vec<Polygon> = approx.iter().map(|a| a.mdp.clone()).collect();
        let cspace = crate::approx::inflate_joined(&mdp, &out.fans, map.bounds(), &params).unwrap();
        assert_eq!(cspace.obstacles.len(), 2, "the passage is open");
        assert!(cspace.obstacles.iter().all(|o| !contains(&o.polygon, gap)));
    }

    #[test]
    fn the_rasterised_growth_is_the_configuration_space() {
        // Every free centre the grid marks as covered is inside the c-space built by
        // `inflate`, and every free centre inside it is marked (up to centres within 1e-6 m
        // of its boundary).
        let map = two_blocks();
        let field = DistanceField::new(&map);
        let params = InflateParams::new(0.5);
        let obstacles = trace_contours(&map);
        let approx = super::super::approximate(&obstacles, 1.0, &map.bounds()).unwrap();
        let mdp: Vec<Polygon> = approx.iter().map(|a| a.mdp.clone()).collect();
        let cspace = inflate(&mdp, map.bounds(), &params).unwrap();
        let mut grid = Grid::new(&map, &field, 0.5, 0.5, &[map.bounds()], &mut Vec::new());
        let boxes: Vec<Option<Rect>> = approx.iter().map(|a| grown_box(&a.mdp, 1.0)).collect();
        grid.cover(
            &approx,
            &params,
            &FineFans::default(),
            &boxes,
            None,
            &mut Vec::new(),
        );
        let (mut inside, mut marked) = (0, 0);
        for row in 0..map.height() {
            for col in 0..map.width() {
                let i = grid.index(row, col);
                if !grid.has(i, flag::FREE) {
                    continue;
                }
                let p = grid.centre(i);
                let within = cspace.obstacles.iter().any(|o| contains(&o.polygon, p));
                let near_edge = cspace.obstacles.iter().any(|o| {
                    o.polygon
                        .edges()
                        .any(|(a, b)| crate::geometry::distance_point_segment(p, a, b) < 1e-6)
                });
                inside += usize::from(within);
                let covered = grid.has(i, flag::COVERED);
                marked += usize::from(covered);
                assert!(
                    near_edge || within == covered,
                    "{p:?}: inside {within}, marked {covered}"
                );
            }
        }
        assert!(inside > 0 && marked > 0, "{inside} {marked}");
    }

    #[test]
    fn a_ring_of_covered_centres_around_a_pocket_blocks() {
        // A free pocket enclosed by a covered ring: putting the ring back joins the pocket
        // to the outside, so the ring blocks (the Euler test alone would see it too; the
        // pocket's own cells are kept).
        let map = OccupancyMap::from_fn(20, 20, 1.0, |_, _| false);
        let field = DistanceField::new(&map);
        let mut grid = Grid::new(&map, &field, 0.0, 0.0, &[map.bounds()], &mut Vec::new());
        for row in 5..15 {
            for col in 5..15 {
                let ring = !(7..13).contains(&row) || !(7..13).contains(&col);
                if ring {
                    let i = grid.index(row, col);
                    grid.mark(i, 1);
                }
            }
        }
        assert!(!grid.blocking(false, &mut Vec::new()).is_empty());
        // A covered strip along an obstacle only widens it: no block.
        let mut grid = Grid::new(&map, &field, 0.0, 0.0, &[map.bounds()], &mut Vec::new());
        for row in 5..15 {
            for col in 3..8 {
                let i = grid.index(row, col);
                if col < 5 {
                    grid.cells[i] = 0;
                } else {
                    grid.mark(i, 1);
                }
            }
        }
        assert!(grid.blocking(false, &mut Vec::new()).is_empty());
        // The same strip away from any obstacle is a hole of the kept centres: it blocks.
        for row in 5..15 {
            for col in 3..5 {
                let i = grid.index(row, col);
                grid.cells[i] = flag::FREE;
            }
        }
        assert!(!grid.blocking(false, &mut Vec::new()).is_empty());
    }

    #[test]
    fn free_centres_are_those_with_the_threshold_clearance_in_the_pixel_model() {
        // Speckle (1 pixel in 17, or 90) at 0.1 m/px: the band between "surely free" and
        // "never free" of the field is decided by the occupied squares near each centre.
        // 0.165, 0.22, 0.3 and 0.44 m put offsets (1, 2), (2, 2), (2, 3) and (3, 4) in the band.
        let cases = [
            (17, 0.0),
            (17, 0.05),
            (17, 0.165),
            (17, 0.22),
            (17, 0.26),
            (40, 0.3),
            (90, 0.44),
        ];
        for (density, threshold) in cases {
            let map = OccupancyMap::from_fn(120, 90, 0.1, |c, r| {
                let x = ((r * 120 + c) as u64 + 7)
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (x >> 33).is_multiple_of(density)
            });
            let field = DistanceField::new(&map);
            let grid = Grid::new(
                &map,
                &field,
                threshold,
                threshold,
                &[map.bounds()],
                &mut Vec::new(),
            );
            let mut free = 0;
            for row in 0..map.height() {
                for col in 0..map.width() {
                    let i = grid.index(row, col);
                    let c = grid.centre(i);
                    let clearance = map.clearance(c, threshold + 1.0);
                    if (clearance - threshold).abs() < 1e-9 {
                        continue;
                    }
                    assert_eq!(
                        grid.has(i, flag::FREE),
                        clearance >= threshold,
                        "({row}, {col}) at {threshold} m: clearance {clearance}"
                    );
                    free += usize::from(clearance >= threshold);
                }
            }
            assert!(free > 0, "{threshold}");
        }
    }

    #[test]
    fn scanlines_follow_holes() {
        let outer = crate::geometry::Rect::new(Point::ZERO, Point::new(4.0, 4.0)).ring();
        let mut hole =
            crate::geometry::Rect::new(Point::new(1.0, 1.0), Point::new(3.0, 3.0)).ring();
        hole.reverse();
        let p = Polygon::new(outer, vec![hole]);
        assert_eq!(scanline(&p, 2.0), vec![(0.0, 1.0), (3.0, 4.0)]);
        assert!(contains(&p, Point::new(0.5, 2.0)) && !contains(&p, Point::new(2.0, 2.0)));
    }
}
