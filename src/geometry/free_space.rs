//! The free space of a configuration space as an index for segment queries: "does the segment
//! a → b stay in the closed free space?" Boundary edges sit in a [`SegmentGrid`] walked along
//! the segment; a segment may touch the boundary, never cross it or pass a corner on the
//! obstacle side. Used by the smoother (stage 6) and by the visibility-graph reference.

use super::{Point, Polygon, Rect, SegmentGrid, cross, distance_point_segment, segments_cross};

/// A boundary vertex with its ring neighbours (free space on the left of prev → v → next).
#[derive(Debug, Clone, Copy)]
pub struct Corner {
    pub p: Point,
    pub prev: Point,
    pub next: Point,
}

impl Corner {
    /// Whether direction `d` from the corner points into the free side (closed wedge from the
    /// outgoing edge counter-clockwise to the incoming one).
    pub fn admits(&self, d: Point) -> bool {
        let angle = |from: Point, to: Point| {
            let a = cross(from, to).atan2(from.dot(to));
            if a < 0.0 {
                a + std::f64::consts::TAU
            } else {
                a
            }
        };
        let out = self.next - self.p;
        let back = self.prev - self.p;
        angle(out, d) <= angle(out, back) + 1e-12
    }
}

#[derive(Debug, Clone)]
/// The visibility structure of a free space: its boundary corners and edges in a
/// [`SegmentGrid`]. The smoother's safety checks and the visibility-graph reference both ask it.
pub struct FreeSpaceIndex {
    /// The boundary vertices, ring after ring; corner k is vertex k.
    points: Vec<Point>,
    /// Each vertex's neighbours in its ring (4 B each, not a [`Corner`]'s 48: a noisy
    /// 8000 × 8000 px map has millions of them).
    prev: Vec<u32>,
    next: Vec<u32>,
    /// Boundary edge k runs from vertex k to vertex `next[k]`; the grid keeps only its
    /// buckets (the edges' ends are `points`, not a second copy).
    grid: SegmentGrid,
    /// Indices of the corners reflex for the free space (the graph's fixed nodes).
    reflex: Vec<u32>,
}

/// How close counts as touching, m (see [`super::tol::TOUCH`]).
const TOL: f64 = super::tol::TOUCH;

impl FreeSpaceIndex {
    /// Indexes the free space (polygons with holes, the free region on the left of each ring).
    pub fn new(free: &[Polygon], area: &Rect) -> Self {
        let rings = || {
            free.iter()
                .flat_map(|p| std::iter::once(&p.exterior).chain(&p.holes))
        };
        let total: usize = rings().map(Vec::len).sum();
        let mut points = Vec::with_capacity(total);
        let (mut prev, mut next) = (Vec::with_capacity(total), Vec::with_capacity(total));
        let id = |k: usize| u32::try_from(k).expect("over 2^32 free-space vertices");
        for ring in rings() {
            let n = ring.len();
            let base = points.len();
            points.extend_from_slice(ring);
            for k in 0..n {
                prev.push(id(base + (k + n - 1) % n));
                next.push(id(base + (k + 1) % n));
            }
        }
        let grid = SegmentGrid::buckets_only(
            points.len(),
            |k| (points[k], points[next[k] as usize]),
            area,
        );
        let mut index = Self {
            points,
            prev,
            next,
            grid,
            reflex: Vec::new(),
        };
        index.reflex = (0..index.points.len())
            .filter(|&k| {
                let c = index.corner(k);
                cross(c.p - c.prev, c.next - c.p) < 0.0
            })
            .map(id)
            .collect();
        index
    }

    /// Whether the segment between two points (each a corner index or a free point) stays in
    /// the closed free space.
    pub fn visible(
        &self,
        (p, pc): (Point, Option<usize>),
        (q, qc): (Point, Option<usize>),
    ) -> bool {
        if p.distance(q) <= TOL {
            return true;
        }
        if pc.is_some_and(|c| !self.corner(c).admits(q - p))
            || qc.is_some_and(|c| !self.corner(c).admits(p - q))
        {
            return false;
        }
        let d = q - p;
        let len = d.length();
        let blocked = self.grid.any_near(p, q, |k| {
            let (a, b) = (self.points[k], self.points[self.next[k] as usize]);
            if segments_cross(p, q, a, b, TOL) {
                return true;
            }
            // A corner touched in the segment's interior must be passed on the free side.
            [k, self.next[k] as usize].into_iter().any(|c| {
                let v = self.points[c];
                let t = (v - p).dot(d) / (len * len);
                t > TOL / len
                    && t < 1.0 - TOL / len
                    && distance_point_segment(v, p, q) <= TOL
                    && !(self.corner(c).admits(d) && self.corner(c).admits(-d))
            })
        });
        !blocked
    }

    /// Whether the segment a → b stays in the closed free space (it may touch the boundary,
    /// never cross it or pass a corner on the obstacle side).
    pub fn segment_is_free(&self, a: Point, b: Point) -> bool {
        self.visible((a, None), (b, None))
    }

    /// The corner with index `c`.
    pub fn corner(&self, c: usize) -> Corner {
        Corner {
            p: self.points[c],
            prev: self.points[self.prev[c] as usize],
            next: self.points[self.next[c] as usize],
        }
    }

    /// Indices of the corners reflex for the free space: where shortest paths may bend.
    pub fn reflex(&self) -> &[u32] {
        &self.reflex
    }
}
