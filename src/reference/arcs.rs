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
use std::sync::OnceLock;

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
    /// Per point: which corner offset it is (quadrant · `offsets` + offset), which fixes its
    /// cone and its class ([`ArcNodes::cone`], [`ArcNodes::class`]); 4 B, not the 40 B of a
    /// cone and a class per point (a noisy 8000 × 8000 px map has millions of points).
    kind: Vec<u32>,
    /// Offsets per quadrant (m, or m + 1 when both ends of the quarter turn are points).
    offsets: usize,
    /// Per kind: the cone's bounding normals.
    cone_of_kind: Vec<(Point, Point)>,
    /// The points of each class (u32: see `kind`).
    pub by_class: Vec<Vec<u32>>,
    /// Per class: its points in a wedge-query index (see [`ClassIndex`]), built at the first
    /// map-wide search: tightening searches a tube's points only and never needs it, and at
    /// 8000 × 8000 px of speckle it is 62 MB.
    index: OnceLock<Vec<ClassIndex>>,
    /// Polygon step φ, rad.
    pub phi: f64,
    /// The clearance a segment of this graph must keep from the pixel squares, m.
    pub accept: f64,
    /// The clearance it must keep from the wall, m.
    pub wall: f64,
}

/// Some points of an [`ArcNodes`] (a search's subset) by class, with wedge indexes of their
/// own ([`ArcNodes::index_of`]).
pub struct LocalIndex {
    /// Per class, its points in the subset, in subset order.
    members: Vec<Vec<usize>>,
    /// Per class, a wedge index of `members` by position (none with fewer than 4 classes).
    index: Option<Vec<ClassIndex>>,
    /// Scratch for one query's positions.
    found: Vec<u32>,
}

/// A segment direction's normal as [`ArcNodes::tangent`] tests it: `n` = d turned by +90°,
/// and the round-off margin `t` = 10⁻⁹·|n|.
#[derive(Debug, Clone, Copy)]
pub struct Normal {
    n: Point,
    t: f64,
}

impl Normal {
    #[inline]
    pub fn of(d: Point) -> Self {
        let n = Point::new(-d.y, d.x);
        Self {
            n,
            t: 1e-9 * n.length(),
        }
    }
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
        let mut kind = Vec::new();
        let mut by_class = vec![Vec::new(); 2 * m];
        let id = |k: usize| u32::try_from(k).expect("over 2^32 arc nodes");
        for c in obstacles.corners() {
            for (k, d) in dirs.iter().enumerate() {
                let (off, _, _) = d[c.quadrant as usize];
                let p = c.p + off;
                if obstacles.inside_walls(p, wall) && obstacles.clearance_at_least(p, accept) {
                    by_class[(c.quadrant as usize * m + k) % (2 * m)].push(id(points.len()));
                    points.push(p);
                    kind.push(id(c.quadrant as usize * dirs.len() + k));
                }
            }
        }
        // Kept for the model's lifetime: no slack from growing (millions of points at 8000²).
        points.shrink_to_fit();
        kind.shrink_to_fit();
        by_class.iter_mut().for_each(Vec::shrink_to_fit);
        let offsets = dirs.len();
        let cone_of_kind = (0..4 * offsets)
            .map(|which| {
                let (_, c0, c1) = dirs[which % offsets][which / offsets];
                (c0, c1)
            })
            .collect();
        Self {
            side,
            points,
            kind,
            offsets,
            cone_of_kind,
            by_class,
            index: OnceLock::new(),
            phi,
            accept,
            wall,
        }
    }

    /// Calls `visit(v)` for every point `v` that may be tangent on one line with point `k`
    /// (a superset of the `v` among [`ArcNodes::tangent_candidates`] for which
    /// `tangent(v, d) && tangent(k, d)` holds, d = v − k): in k's class, the points in the
    /// double wedge of k's line directions; in the two adjacent classes, those along the one
    /// direction both windows share. Each point is visited at most once.
    pub fn for_each_tangent_candidate(&self, k: usize, mut visit: impl FnMut(usize)) {
        if self.by_class.len() < 4 {
            self.tangent_candidates(k).for_each(visit);
            return;
        }
        let (index, p) = (self.index(), self.points[k]);
        for (i, lo, hi) in self.wedges(k) {
            index[i].query(p, lo, hi, &mut visit);
        }
    }

    /// The points `subset` by class, each class with a wedge index of its own (for
    /// [`ArcNodes::for_each_tangent_candidate_among`]).
    pub fn index_of(&self, subset: &[usize]) -> LocalIndex {
        let mut members = vec![Vec::new(); self.by_class.len()];
        for &k in subset {
            members[self.class(k)].push(k);
        }
        // With fewer than 4 classes the classes are scanned whole.
        let index = (self.by_class.len() >= 4).then(|| {
            members
                .iter()
                .enumerate()
                .map(|(j, list)| {
                    // Indexed by position in the class's list, so that a query's answer can
                    // be visited in list order.
                    let points: Vec<Point> = list.iter().map(|&k| self.points[k]).collect();
                    let ranks: Vec<u32> = (0..list.len() as u32).collect();
                    ClassIndex::new(self.class_centre(j), &points, &ranks)
                })
                .collect()
        });
        LocalIndex {
            members,
            index,
            found: Vec::new(),
        }
    }

    /// Calls `visit(v)` for the points `v` of `local` in the classes of point `k` and its two
    /// neighbours, in that order and in each in `subset` order ([`ArcNodes::index_of`]): all of
    /// them with fewer than 4 classes, else those the wedges of
    /// [`ArcNodes::for_each_tangent_candidate`] find (the same superset of the tangent ones,
    /// visited in the same order as a scan of the whole classes would).
    pub fn for_each_tangent_candidate_among(
        &self,
        local: &mut LocalIndex,
        k: usize,
        mut visit: impl FnMut(usize),
    ) {
        let wedges = self.wedges(k);
        let Some(index) = &local.index else {
            let c = self.by_class.len();
            for (i, _, _) in wedges.into_iter().take(c.min(3)) {
                local.members[i].iter().copied().for_each(&mut visit);
            }
            return;
        };
        let p = self.points[k];
        for (i, lo, hi) in wedges {
            local.found.clear();
            index[i].query(p, lo, hi, &mut |r| local.found.push(r as u32));
            local.found.sort_unstable();
            for &r in &local.found {
                visit(local.members[i][r as usize]);
            }
        }
    }

    /// The wedges point `k`'s tangent partners lie in: (class, window of the line's angle
    /// relative to that class's centre) for k's class and its two neighbours.
    fn wedges(&self, k: usize) -> [(usize, f64, f64); 3] {
        let c = self.by_class.len();
        let j = self.class(k);
        let h = self.phi / 2.0;
        [((j + c - 1) % c, h, h), (j, -h, h), ((j + 1) % c, -h, -h)]
    }

    /// The direction ψ_j (mod π) at the centre of class j's normal window (half-width φ/2).
    fn class_centre(&self, j: usize) -> f64 {
        match self.side {
            Side::Enclosing => (j as f64 + 0.5) * self.phi,
            Side::Inscribed => j as f64 * self.phi,
        }
    }

    /// The classes' wedge-query indexes (built on the first call).
    fn index(&self) -> &[ClassIndex] {
        self.index.get_or_init(|| {
            (0..self.by_class.len())
                .map(|j| ClassIndex::new(self.class_centre(j), &self.points, &self.by_class[j]))
                .collect()
        })
    }

    /// Whether a segment through point `k` with direction `d` touches the approximation there
    /// without entering it (a normal of the segment lies in the cone, to a round-off margin).
    pub fn tangent(&self, k: usize, d: Point) -> bool {
        self.tangent_normal(k, Normal::of(d))
    }

    /// [`ArcNodes::tangent`] for a precomputed [`Normal`] (one segment tested at both ends).
    #[inline]
    pub fn tangent_normal(&self, k: usize, normal: Normal) -> bool {
        let (c0, c1) = self.cone(k);
        let Normal { n, t } = normal;
        let (s0, s1, mid) = (cross(c0, n), cross(n, c1), n.dot(c0 + c1));
        (s0 >= -t && s1 >= -t && mid > 0.0) || (s0 <= t && s1 <= t && mid < 0.0)
    }

    /// The points that may be tangent on one line with point `k`: its class and the two
    /// adjacent ones.
    pub fn tangent_candidates(&self, k: usize) -> impl Iterator<Item = usize> + '_ {
        let c = self.by_class.len();
        let j = self.class(k);
        [(j + c - 1) % c, j, (j + 1) % c]
            .into_iter()
            .take(c.min(3))
            .flat_map(move |i| self.by_class[i].iter().map(|&v| v as usize))
    }

    /// Point `k`'s normal cone: the unit outward normals bounding it (counter-clockwise, ≤ φ
    /// apart). A segment through the point can be part of a taut path only if one of its two
    /// normals lies in the cone (it touches the obstacle there without entering it).
    pub fn cone(&self, k: usize) -> (Point, Point) {
        self.cone_of_kind[self.kind[k] as usize]
    }

    /// Point `k`'s class: the index of D's vertex (inscribed) or of the pair of D's edges
    /// (enclosing) it comes from, modulo half a turn (2m classes). A line tangent at two
    /// points has its normal (mod π) in both cones, so their classes are equal or adjacent.
    pub fn class(&self, k: usize) -> usize {
        let kind = self.kind[k] as usize;
        let (quadrant, offset) = (kind / self.offsets, kind % self.offsets);
        let m = self.by_class.len() / 2;
        (quadrant * m + offset) % (2 * m)
    }

    pub fn len(&self) -> usize {
        self.points.len()
    }

    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }
}

/// The integer whose order is that of [`f64::total_cmp`] (its definition: the bits, with
/// the magnitude bits flipped for negative numbers), so sorting by it sorts as `total_cmp`.
pub(crate) fn total_key(x: f64) -> i64 {
    let bits = x.to_bits() as i64;
    bits ^ (((bits >> 63) as u64) >> 1) as i64
}

/// The number of a [`total_key`] (the sign bit, which picks the flip, is kept).
pub(crate) fn from_total_key(key: i64) -> f64 {
    f64::from_bits((key ^ (((key >> 63) as u64) >> 1) as i64) as u64)
}

/// The points of one class bucketed for double-wedge queries from an apex. In the frame
/// (a, b) = (t·p, w·p) of the class, t the line direction at the window's centre and w = t
/// turned by +90°, a line through the apex at angle θ from t is Δb = tan θ · Δa. The points are
/// sorted by a into buckets, each sorted by b; a query bounds Δb per bucket by the bucket's Δa
/// range and binary-searches it. It is a conservative prefilter: the caller keeps the exact
/// tangency test.
#[derive(Debug, Clone)]
pub struct ClassIndex {
    t: Point,
    w: Point,
    buckets: Vec<Bucket>,
}

#[derive(Debug, Clone)]
struct Bucket {
    a_lo: f64,
    a_hi: f64,
    /// (b, point index), sorted by b.
    entries: Vec<(f64, u32)>,
}

/// Angular slack of the prefilter, rad (≫ the 1e-9 of [`ArcNodes::tangent`]).
const WEDGE_SLACK: f64 = 1e-6;

impl ClassIndex {
    /// Indexes `members` (indices into `points`) for the class whose normal window is centred
    /// at angle `psi`.
    fn new(psi: f64, points: &[Point], members: &[u32]) -> Self {
        let t = unit(psi + FRAC_PI_2);
        let w = Point::new(-t.y, t.x);
        // Sorted by the integer keys of `total_cmp` (a stable sort, so ties stay in input
        // order): the comparisons are of integers.
        let mut by_a: Vec<(i64, u32)> = members
            .iter()
            .map(|&i| (total_key(t.dot(points[i as usize])), i))
            .collect();
        by_a.sort_by_key(|&(a, _)| a);
        let size = ((by_a.len() as f64).sqrt().ceil() as usize).max(8);
        let buckets = by_a
            .chunks(size)
            .map(|chunk| {
                let mut entries: Vec<(i64, u32)> = chunk
                    .iter()
                    .map(|&(_, i)| (total_key(w.dot(points[i as usize])), i))
                    .collect();
                entries.sort_by_key(|&(b, _)| b);
                Bucket {
                    a_lo: from_total_key(chunk[0].0),
                    a_hi: from_total_key(chunk[chunk.len() - 1].0),
                    entries: entries
                        .into_iter()
                        .map(|(b, i)| (from_total_key(b), i))
                        .collect(),
                }
            })
            .collect();
        Self { t, w, buckets }
    }

    /// Calls `visit` for (at least) the points v with v − p at an angle in [lo, hi] (mod π)
    /// from the class's centre direction, to [`WEDGE_SLACK`].
    fn query(&self, p: Point, lo: f64, hi: f64, visit: &mut impl FnMut(usize)) {
        let (k0, k1) = ((lo - WEDGE_SLACK).tan(), (hi + WEDGE_SLACK).tan());
        let (a, b) = (self.t.dot(p), self.w.dot(p));
        for bucket in &self.buckets {
            let (d0, d1) = (bucket.a_lo - a, bucket.a_hi - a);
            let products = [k0 * d0, k0 * d1, k1 * d0, k1 * d1];
            let slack = 1e-9 * (1.0 + d0.abs().max(d1.abs()));
            let b_lo = b + products.iter().copied().fold(f64::INFINITY, f64::min) - slack;
            let b_hi = b + products.iter().copied().fold(f64::NEG_INFINITY, f64::max) + slack;
            let e = &bucket.entries;
            let first = e.partition_point(|x| x.0 < b_lo);
            for &(bv, i) in &e[first..] {
                if bv > b_hi {
                    break;
                }
                visit(i as usize);
            }
        }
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

    /// The wedge index finds every tangent pair the scan over the three classes finds.
    #[test]
    fn the_wedge_index_misses_no_tangent_pair() {
        // Pseudo-random pixels on a 40 × 30 map at 0.25 m/px.
        let (w, h) = (40usize, 30usize);
        let mut x = 7u64;
        let occ = (0..w * h)
            .map(|_| {
                x = x
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (x >> 33).is_multiple_of(9)
            })
            .collect();
        let map = OccupancyMap::new(Path::new("noise"), w, h, 0.25, Point::ZERO, occ).unwrap();
        for steps in [2, 3, 4, 7] {
            for side in [Side::Enclosing, Side::Inscribed] {
                let obs = PixelObstacles::new(&map, 1.0);
                let nodes = ArcNodes::new(&obs, 0.3, steps, side);
                assert!(nodes.len() > 50);
                let mut pairs = 0;
                for u in 0..nodes.len() {
                    let pair = |v: usize| {
                        let d = nodes.points[v] - nodes.points[u];
                        v != u && nodes.tangent(v, d) && nodes.tangent(u, d)
                    };
                    let mut scan: Vec<usize> =
                        nodes.tangent_candidates(u).filter(|&v| pair(v)).collect();
                    let mut found = Vec::new();
                    nodes.for_each_tangent_candidate(u, |v| {
                        if pair(v) {
                            found.push(v)
                        }
                    });
                    scan.sort_unstable();
                    found.sort_unstable();
                    assert_eq!(scan, found, "steps {steps} {side:?} point {u}");
                    pairs += found.len();
                }
                assert!(pairs > nodes.len(), "{pairs}");
            }
        }
    }

    /// Among a subset, the local wedge indexes visit the tangent pairs that a scan of the
    /// subset's three classes finds, in the scan's order (a search's answer depends on it).
    #[test]
    fn a_subsets_wedge_indexes_visit_the_tangent_pairs_in_scan_order() {
        use rand::seq::SliceRandom;
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let map = crate::map::speckle::speckle(60, 0.1, 0.08, 6);
        let obs = PixelObstacles::new(&map, 1.0);
        for steps in [1, 2, 4] {
            let nodes = ArcNodes::new(&obs, 0.15, steps, Side::Enclosing);
            let mut subset: Vec<usize> =
                (0..nodes.len()).filter(|_| rng.random_bool(0.6)).collect();
            subset.shuffle(&mut rng);
            let mut local = nodes.index_of(&subset);
            let c = nodes.by_class.len();
            let mut pairs = 0;
            for &u in &subset {
                let pair = |v: usize| {
                    let d = nodes.points[v] - nodes.points[u];
                    v != u && nodes.tangent(v, d) && nodes.tangent(u, d)
                };
                let j = nodes.class(u);
                let classes: Vec<usize> = [(j + c - 1) % c, j, (j + 1) % c]
                    .into_iter()
                    .take(c.min(3))
                    .collect();
                let nodes = &nodes;
                let scan: Vec<usize> = classes
                    .iter()
                    .flat_map(|&i| subset.iter().copied().filter(move |&v| nodes.class(v) == i))
                    .filter(|&v| pair(v))
                    .collect();
                let mut found = Vec::new();
                nodes.for_each_tangent_candidate_among(&mut local, u, |v| {
                    if pair(v) {
                        found.push(v)
                    }
                });
                assert_eq!(scan, found, "steps {steps} point {u}");
                pairs += found.len();
            }
            assert!(pairs > subset.len(), "{pairs}");
        }
    }

    /// The integer keys order numbers as `total_cmp` does and give them back bit for bit.
    #[test]
    fn total_keys_sort_as_total_cmp() {
        let mut x = 3u64;
        let mut values = vec![
            0.0,
            -0.0,
            1.0,
            -1.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            -f64::NAN,
            f64::MIN_POSITIVE / 2.0,
            -f64::MIN_POSITIVE / 2.0,
            f64::MAX,
            f64::MIN,
        ];
        values.extend((0..200).map(|_| {
            x = x
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            f64::from_bits(x)
        }));
        for &a in &values {
            assert_eq!(from_total_key(total_key(a)).to_bits(), a.to_bits());
            for &b in &values {
                assert_eq!(total_key(a).cmp(&total_key(b)), a.total_cmp(&b), "{a} {b}");
            }
        }
    }
}
