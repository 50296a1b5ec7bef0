//! Stage 2b: a configuration space that never closes what the pixels leave open (issue 13).
//!
//! At the paper's ε (= robot diameter) the mDP polygons give away free space; grown by R they
//! can close a passage between two obstacles (or an obstacle and the wall) that is open in the
//! pixel model, or swallow a start that is free. Giving away free space is the method's
//! trade-off; changing the free space's topology is not. The test works on the pixel centres:
//!
//! - *free* centres: true clearance to the occupied squares and the wall ≥ T = R + f + the
//!   inflation's corner excess R·(1/cos(α/2) − 1) (+ margins), f = 0.05 px the finest DP
//!   tolerance. A passage whose centre line passes a pixel centre with that clearance is
//!   found: every passage at least one pixel wider than 2R + 2f, and most narrower ones;
//! - *swallowed* centres: free ones inside a configuration-space obstacle;
//! - each 8-connected blob of swallowed centres is put back in turn: if that changes the
//!   number of components of the kept free centres, or their Euler number (components − holes,
//!   counted on 2 × 2 windows, Gray 1971), the blob closed a passage (or filled a pocket), and
//!   the obstacles whose grown mDP polygon covers it get the fine tolerance f on the stretch of
//!   outline near it (per contour point; the rest keeps the map's ε and its few vertices).
//!
//! Rounds repeat until no blob changes the topology (the stretch doubles each time an obstacle
//! blocks again). Query points with clearance ≥ R (`keep_free`) are checked the same way: one
//! inside an obstacle refines it there. Blobs that only widen an obstacle (the redundant area
//! along its side) are kept: they are
//! the paper's trade-off of vertices against area.

use super::{
    ApproxError, ApproxObstacle, Cspace, InflateError, InflateParams, PointTolerances,
    approximate_obstacle_with, inflate,
};
use crate::geometry::{Point, Polygon, distance_segment_polygon};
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
    #[error(transparent)]
    Inflate(#[from] InflateError),
}

/// Most rounds; each doubles the stretch of outline refined around a blocking point.
const MAX_ROUNDS: usize = 3;
/// The tolerance near a closed passage, in pixels: the outline is followed to within this
/// (and the inflation's corner excess), so any passage whose centre line keeps R plus that
/// much clearance stays open.
const FINE_PX: f64 = 0.05;

/// Refines `approx` (and `cspace`, grown with `params`) in place until no blob of swallowed
/// free pixel centres changes the free space's topology (module docs), and none of
/// `keep_free` (clearance ≥ R) lies inside a configuration-space obstacle. Each blocking
/// point lowers the DP tolerance to [`FINE_PX`] pixels on the stretch of its obstacles'
/// outlines within reach of it (R + 2ε + a pixel, doubled each time the same obstacle blocks
/// again), so the rest of each outline keeps the map's ε.
#[allow(clippy::too_many_arguments)]
pub fn refine(
    map: &OccupancyMap,
    field: &DistanceField,
    obstacles: &[TracedObstacle],
    approx: &mut [ApproxObstacle],
    cspace: &mut Cspace,
    epsilon: f64,
    params: &InflateParams,
    keep_free: &[Point],
) -> Result<Refinement, RefineError> {
    let r = params.robot_radius;
    let res = map.resolution();
    let fine = res * FINE_PX;
    let excess = r * (1.0 / (params.max_join_angle / 2.0).cos() - 1.0) + params.margin;
    let grid = Grid::new(map, field, r + fine + excess + 1e-6);
    let keep: Vec<Point> = keep_free
        .iter()
        .copied()
        .filter(|&p| map.bounds().contains(p) && map.clearance(p, r + res) >= r)
        .collect();
    let mut tolerances: Vec<Option<PointTolerances>> = vec![None; approx.len()];
    // How many times each obstacle was refined (its reach doubles each time).
    let mut times = vec![0u32; approx.len()];
    let base_reach = r + excess + 2.0 * epsilon + res;
    let mut out = Refinement::default();
    for round in 0..=MAX_ROUNDS {
        let cover = grid.cover(cspace);
        let mut blocked: Vec<(Point, usize)> = grid.blocking(&cover);
        if round == 0 {
            out.swallowed = blocked.len();
        }
        for &p in &keep {
            if let Some(k) = cspace
                .obstacles
                .iter()
                .position(|o| contains(&o.polygon, p))
            {
                blocked.push((p, k));
            }
        }
        if round == MAX_ROUNDS {
            out.unresolved = blocked.len();
            break;
        }
        // Lower the tolerance near each blocking point on the obstacles whose grown mDP
        // polygon covers it.
        let mut changed = vec![false; approx.len()];
        let mut unresolved = 0;
        for &(p, k) in &blocked {
            let mut found = false;
            for &m in &cspace.obstacles[k].members {
                if distance_segment_polygon(p, p, &approx[m].mdp) >= r + excess + 1e-6 {
                    continue;
                }
                let reach = base_reach * f64::from(1u32 << times[m].min(20));
                let tol = tolerances[m]
                    .get_or_insert_with(|| PointTolerances::uniform(&obstacles[m], epsilon));
                let o = &obstacles[m];
                let rings = std::iter::once((&o.outer, &mut tol.outer))
                    .chain(o.holes.iter().zip(tol.holes.iter_mut()));
                for (ring, t) in rings {
                    for (q, e) in ring.iter().zip(t.iter_mut()) {
                        if *e > fine && q.distance(p) <= reach {
                            *e = fine;
                            changed[m] = true;
                            found = true;
                        }
                    }
                }
            }
            unresolved += usize::from(!found);
        }
        out.unresolved = unresolved;
        if !changed.contains(&true) {
            break;
        }
        out.rounds = round + 1;
        for m in (0..approx.len()).filter(|&m| changed[m]) {
            times[m] += 1;
            if let Some(tol) = &tolerances[m] {
                approx[m] = approximate_obstacle_with(&obstacles[m], tol, &map.bounds())?;
            }
        }
        let mdp: Vec<Polygon> = approx.iter().map(|a| a.mdp.clone()).collect();
        *cspace = inflate(&mdp, map.bounds(), params)?;
    }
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

/// The pixel centres of a map with their clearance verdict, padded by one cell of "not free"
/// on every side so that the 8 neighbours of a cell are constant index offsets.
struct Grid {
    w: usize,
    h: usize,
    res: f64,
    origin: Point,
    /// Clearance ≥ the threshold, row-major from the top row, (w + 2) × (h + 2) with the pad.
    free: Vec<bool>,
    /// Index offsets of the 8 neighbours.
    offsets: [isize; 8],
}

const NONE: u32 = u32::MAX;

impl Grid {
    fn new(map: &OccupancyMap, field: &DistanceField, threshold: f64) -> Grid {
        let (w, h, res, origin) = (map.width(), map.height(), map.resolution(), map.origin());
        let stride = w + 2;
        let mut free = vec![false; stride * (h + 2)];
        let bounds = map.bounds();
        // With d the distance to the nearest occupied centre, the nearest occupied square is
        // between d − res/√2 (half a diagonal) and d − res/2 away: that centre's own square is
        // hypot(max(|dx| − ½, 0), max(|dy| − ½, 0)) ≤ hypot(dx, dy) − ½ pixels away. Only the
        // thin band between the two needs the exact clearance; the field is compared squared,
        // in pixels².
        let t = threshold / res;
        let surely_free = (t + std::f64::consts::FRAC_1_SQRT_2).powi(2);
        let never_free = (t + 0.5 - 1e-9).max(0.0).powi(2);
        for row in 0..h {
            let y = origin.y + (h - row) as f64 * res - res / 2.0;
            let wall_y = (y - bounds.min.y).min(bounds.max.y - y);
            for col in 0..w {
                let x = origin.x + (col as f64 + 0.5) * res;
                if wall_y.min(x - bounds.min.x).min(bounds.max.x - x) < threshold {
                    continue;
                }
                let d2 = field.squared_centre_distance(row, col);
                free[(row + 1) * stride + col + 1] = d2 >= surely_free
                    || (d2 >= never_free
                        && map.clearance(Point::new(x, y), threshold + res) >= threshold);
            }
        }
        let s = stride as isize;
        Grid {
            w,
            h,
            res,
            origin,
            free,
            offsets: [-s - 1, -s, -s + 1, -1, 1, s - 1, s, s + 1],
        }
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

    /// For each free centre inside a configuration-space obstacle, that obstacle's index
    /// (`NONE` elsewhere).
    fn cover(&self, cspace: &Cspace) -> Vec<u32> {
        let (w, h, res, origin) = (self.w, self.h, self.res, self.origin);
        let mut cover = vec![NONE; self.free.len()];
        let top = origin.y + h as f64 * res;
        for (k, o) in cspace.obstacles.iter().enumerate() {
            let Some(bb) = crate::geometry::bounding_box(&o.polygon.exterior) else {
                continue;
            };
            let row_lo = ((top - bb.max.y) / res).floor().max(0.0) as usize;
            let row_hi = (((top - bb.min.y) / res).ceil().max(0.0) as usize).min(h);
            for row in row_lo..row_hi {
                let y = top - (row as f64 + 0.5) * res;
                for (x0, x1) in scanline(&o.polygon, y) {
                    let c0 = ((x0 - origin.x) / res - 0.5).ceil().max(0.0);
                    let c1 = ((x1 - origin.x) / res - 0.5).floor();
                    if c1 < c0 || c1 < 0.0 {
                        continue;
                    }
                    for col in c0 as usize..=(c1 as usize).min(w - 1) {
                        let i = self.index(row, col);
                        if self.free[i] {
                            cover[i] = k as u32;
                        }
                    }
                }
            }
        }
        cover
    }

    /// The 8 neighbours of the (unpadded) cell `i`: the pad keeps them in range.
    fn neighbours(&self, i: usize) -> impl Iterator<Item = usize> + '_ {
        self.offsets.iter().map(move |&o| (i as isize + o) as usize)
    }

    /// One point of every blob of swallowed centres (per covering obstacle) whose return
    /// would change the topology of the kept free centres.
    fn blocking(&self, cover: &[u32]) -> Vec<(Point, usize)> {
        let n = self.free.len();
        if cover.iter().all(|&c| c == NONE) {
            return Vec::new();
        }
        let kept: Vec<bool> = self
            .free
            .iter()
            .zip(cover)
            .map(|(&f, &c)| f && c == NONE)
            .collect();
        let comp = self.components(&kept);
        let mut stack = Vec::new();
        // Each blob of swallowed centres, put back on its own (`blob_id` marks its cells).
        let mut blob_id = vec![NONE; n];
        let mut out = Vec::new();
        let mut blob = Vec::new();
        // The 2 × 2 windows (by their top-left cell) already counted for the current blob.
        let mut seen = vec![NONE; n];
        let mut id = 0u32;
        for s in 0..n {
            if cover[s] == NONE || blob_id[s] != NONE {
                continue;
            }
            blob.clear();
            blob_id[s] = id;
            stack.push(s);
            // The kept components the blob touches: the first, and whether there is another.
            let (mut first, mut several) = (NONE, false);
            while let Some(i) = stack.pop() {
                blob.push(i);
                for j in self.neighbours(i) {
                    if cover[j] != NONE {
                        if blob_id[j] == NONE {
                            blob_id[j] = id;
                            stack.push(j);
                        }
                    } else if kept[j] {
                        if first == NONE {
                            first = comp[j];
                        } else {
                            several |= comp[j] != first;
                        }
                    }
                }
            }
            let this = id;
            if first == NONE
                || several
                || self.euler_change(&blob, &kept, &blob_id, &mut seen, this) != 0
            {
                // One point per covering obstacle of the blob.
                let mut obstacles: Vec<u32> = blob.iter().map(|&i| cover[i]).collect();
                obstacles.sort_unstable();
                obstacles.dedup();
                for k in obstacles {
                    let i = blob.iter().copied().find(|&i| cover[i] == k).unwrap_or(s);
                    out.push((self.centre(i), k as usize));
                }
            }
            id += 1;
        }
        out
    }

    /// The 8-connected components of the `kept` cells, as a component id per padded cell
    /// (`NONE` elsewhere): runs of kept cells per row, joined with the runs of the row above
    /// that touch them (union–find).
    fn components(&self, kept: &[bool]) -> Vec<u32> {
        let stride = self.w + 2;
        let mut run_of = vec![NONE; self.free.len()];
        let mut parent: Vec<u32> = Vec::new();
        fn find(parent: &mut [u32], mut x: u32) -> u32 {
            while parent[x as usize] != x {
                parent[x as usize] = parent[parent[x as usize] as usize];
                x = parent[x as usize];
            }
            x
        }
        // (start, end) columns (padded, inclusive) and id of the previous row's runs.
        let mut above: Vec<(usize, usize, u32)> = Vec::new();
        let mut this: Vec<(usize, usize, u32)> = Vec::new();
        for row in 1..=self.h {
            this.clear();
            let base = row * stride;
            let mut col = 1;
            while col <= self.w {
                if !kept[base + col] {
                    col += 1;
                    continue;
                }
                let start = col;
                while col <= self.w && kept[base + col] {
                    col += 1;
                }
                let id = parent.len() as u32;
                parent.push(id);
                run_of[base + start..base + col].fill(id);
                this.push((start, col - 1, id));
            }
            // Join each run with the runs above that overlap it, diagonals included.
            let mut k = 0;
            for &(s, e, id) in &this {
                while k < above.len() && above[k].1 + 1 < s {
                    k += 1;
                }
                let mut j = k;
                while j < above.len() && above[j].0 <= e + 1 {
                    let (a, b) = (find(&mut parent, id), find(&mut parent, above[j].2));
                    if a != b {
                        parent[a.max(b) as usize] = a.min(b);
                    }
                    j += 1;
                }
            }
            std::mem::swap(&mut above, &mut this);
        }
        // Each run's root once, then every cell by table lookup.
        let roots: Vec<u32> = (0..parent.len() as u32)
            .map(|x| find(&mut parent, x))
            .collect();
        for c in run_of.iter_mut().filter(|c| **c != NONE) {
            *c = roots[*c as usize];
        }
        run_of
    }

    /// 4 × the change of the Euler number (8-connected foreground: (n1 − n3 − 2·nD)/4 over the
    /// 2 × 2 windows) when the `blob` cells join the `kept` ones. `seen` marks the windows
    /// already counted for blob `id` (each window once, without sorting).
    fn euler_change(
        &self,
        blob: &[usize],
        kept: &[bool],
        blob_id: &[u32],
        seen: &mut [u32],
        id: u32,
    ) -> i64 {
        // Padded indices: row and column 0 and the last ones are the pad (never kept).
        let stride = self.w + 2;
        let cell =
            |i: usize, with_blob: bool| -> bool { kept[i] || (with_blob && blob_id[i] == id) };
        let window = |i: usize, with_blob: bool| -> i64 {
            let q = [
                cell(i, with_blob),
                cell(i + 1, with_blob),
                cell(i + stride, with_blob),
                cell(i + stride + 1, with_blob),
            ];
            match q.iter().filter(|&&b| b).count() {
                1 => 1,
                3 => -1,
                2 if q[0] == q[3] => -2,
                _ => 0,
            }
        };
        let mut change = 0;
        for &i in blob {
            for w in [i - stride - 1, i - stride, i - 1, i] {
                if seen[w] != id {
                    seen[w] = id;
                    change += window(w, true) - window(w, false);
                }
            }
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
    use crate::map::trace_contours;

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
        let mdp: Vec<Polygon> = approx.iter().map(|a| a.mdp.clone()).collect();
        let mut cspace = inflate(&mdp, map.bounds(), &params).unwrap();
        let gap = Point::new(4.65, 3.5);
        let closed = cspace.obstacles.iter().any(|o| contains(&o.polygon, gap));
        let out = refine(
            &map,
            &field,
            &obstacles,
            &mut approx,
            &mut cspace,
            eps,
            &params,
            &[],
        )
        .unwrap();
        assert!(closed, "the test needs ε = 1 to close the gap");
        assert!(out.rounds >= 1 && !out.obstacles.is_empty(), "{out:?}");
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
        assert!(cspace.obstacles.iter().all(|o| !contains(&o.polygon, gap)));
        // Refining again changes nothing.
        let again = refine(
            &map,
            &field,
            &obstacles,
            &mut approx,
            &mut cspace,
            eps,
            &params,
            &[],
        )
        .unwrap();
        assert_eq!(again.rounds, 0);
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
