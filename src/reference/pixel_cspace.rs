//! The obstacle model of design.md §1, read straight from the pixels: the boundary of the union
//! of occupied pixel squares as maximal axis-parallel crack segments (collinear pixel edges
//! merged), its convex corners with their outward normal quadrants, and exact Euclidean
//! clearance queries for points and segments against it and the border wall.
//!
//! The contour tracer (`map::contours`) closes diagonal "saddles" by counting a free pixel as
//! obstacle, which is right for simple rings but enlarges the obstacle set; an inscribed
//! approximation built on it would no longer lie inside the true configuration-space obstacle,
//! and the lower bound would not be one. So this module takes the crack edges and corners from
//! the occupancy itself: a saddle corner simply counts as two convex corners (one per pixel).
//!
//! Only *convex* corners matter for shortest paths: the disc-grown obstacle is the union of
//! the edges offset by R and the discs of radius R around convex corners (a reflex corner's disc
//! is covered by its two edges' offsets), so staircase boundaries contribute one arc per outer
//! step corner and nothing at the inner ones.

use crate::geometry::{Point, Rect, SegmentGrid, distance_point_segment, segments_cross};
use crate::map::{Occupancy, OccupancyMap};

/// A convex corner of the obstacle set: its outward normals run counter-clockwise from the
/// axis direction `quadrant · π/2` through a quarter turn (0: east to north, the top-right
/// corner of a pixel; 1: north to west; 2: west to south; 3: south to east).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConvexCorner {
    pub p: Point,
    pub quadrant: u8,
}

/// The pixel obstacles of one map with a spatial index of their boundary.
#[derive(Debug, Clone)]
pub struct PixelObstacles {
    map: OccupancyMap,
    /// Maximal crack segments between occupied and free pixels (pixels outside the image are
    /// free here; the wall is handled by `bounds`).
    edges: Vec<(Point, Point)>,
    /// The edges bucketed by their bounding boxes grown by `reach`.
    grid: SegmentGrid,
    /// Clearances up to this are exact; larger ones are reported as "at least `reach`".
    reach: f64,
    /// A length far above the round-off of coordinates and distances on this map, far below
    /// any clearance margin that matters ([`PixelObstacles::clearance_at_least`]).
    slack: f64,
    corners: Vec<ConvexCorner>,
}

impl PixelObstacles {
    /// Extracts the crack edges and convex corners of `map` and indexes the edges so that
    /// clearance queries up to `reach` metres are exact.
    pub fn new(map: &OccupancyMap, reach: f64) -> Self {
        let (mut edges, mut corners) =
            cracks_and_corners(map.occupancy(), |col, row_line| map.corner(col, row_line));
        // Kept for the model's lifetime: no slack from growing (millions at 8000²).
        edges.shrink_to_fit();
        corners.shrink_to_fit();
        let bounds = map.bounds();
        let area = Rect::new(
            bounds.min - Point::splat(reach),
            bounds.max + Point::splat(reach),
        );
        // The grown boxes only place the edges in buckets; the queries read `edges`.
        let grid = SegmentGrid::buckets_only(
            edges.len(),
            |k| {
                let (a, b) = edges[k];
                (
                    a.min(b) - Point::splat(reach),
                    a.max(b) + Point::splat(reach),
                )
            },
            &area,
        );
        let size = bounds.min.abs().max(bounds.max.abs()).max_element();
        Self {
            map: map.clone(),
            grid,
            edges,
            reach,
            slack: 1e-9 * (1.0 + size + reach),
            corners,
        }
    }

    pub fn map(&self) -> &OccupancyMap {
        &self.map
    }

    pub fn corners(&self) -> &[ConvexCorner] {
        &self.corners
    }

    pub fn edge_count(&self) -> usize {
        self.edges.len()
    }

    /// The distance from `p` to the occupied squares, exact below `reach` (else `reach`);
    /// 0 inside one. The wall is not included (see [`PixelObstacles::inside_walls`]).
    pub fn point_clearance(&self, p: Point) -> f64 {
        if let Some((row, col)) = self.map.pixel_at(p)
            && self.map.is_occupied(row as isize, col as isize)
        {
            return 0.0;
        }
        let mut best = self.reach;
        self.grid.any_near(p, p, |k| {
            let (a, b) = self.edges[k];
            best = best.min(distance_point_segment(p, a, b));
            false
        });
        best
    }

    /// Whether `point_clearance(p) >= d`, the same answer, but mostly from the pixels around
    /// `p` instead of the edge index (the candidate corners of [`super::arcs::ArcNodes`] are
    /// tested this way).
    ///
    /// `point_clearance` is 0 in an occupied pixel, else its edges' smallest distance capped at
    /// `reach`; the edges make up the boundary of the union of occupied squares. So when every
    /// square is farther than d + `slack`, p's own pixel is free and every edge is farther than
    /// d, also as `distance_point_segment` computes it; when one square is nearer than
    /// d − `slack`, either p's pixel is occupied or an edge is nearer than d, and its grown box
    /// holds p, so `point_clearance` finds it. The round-off of both (≪ `slack`) cannot turn
    /// either answer. In between, the exact test: as in `point_clearance`, whose minimum is ≥ d
    /// iff `reach` and every distance are.
    pub fn clearance_at_least(&self, p: Point, d: f64) -> bool {
        if d.is_nan() || d > self.reach {
            return false;
        }
        match self.squares_near(p, d) {
            Some(Near::None) => true,
            Some(Near::Within) => false,
            Some(Near::Unsure) | None => {
                if let Some((row, col)) = self.map.pixel_at(p)
                    && self.map.is_occupied(row as isize, col as isize)
                {
                    return 0.0 >= d;
                }
                !self.grid.any_near(p, p, |k| {
                    let (a, b) = self.edges[k];
                    distance_point_segment(p, a, b) < d
                })
            }
        }
    }

    /// Whether an occupied pixel square comes within d − `slack` of `p`, none within
    /// d + `slack`, or neither, row by row in pixel units; `None` when the disc spans too many
    /// rows for this to beat the edge index.
    fn squares_near(&self, p: Point, d: f64) -> Option<Near> {
        /// Above this many rows the edge index is cheaper.
        const MAX_ROWS: f64 = 32.0;
        let map = &self.map;
        let res = map.resolution();
        let (outer, inner) = ((d + self.slack) / res, (d - self.slack) / res);
        if 2.0 * outer > MAX_ROWS {
            return None;
        }
        let q = (p - map.origin()) / res;
        let (w, h) = (map.width() as f64, map.height() as f64);
        if q.x + outer < 0.0 || q.y + outer < 0.0 {
            return Some(Near::None);
        }
        // The columns whose squares in a row `gap` away from p come within `radius` of it
        // (none when the row is farther, or the range is off the map). Casts to i64 of values
        // ≥ 0 round down; they are cheaper than `floor` and casts to usize.
        let columns = |radius: f64, gap: f64| {
            if gap > radius {
                return None;
            }
            let half = (radius * radius - gap * gap).sqrt();
            let (lo, hi) = (q.x - half, q.x + half);
            (hi >= 0.0 && lo < w)
                .then(|| (lo.max(0.0) as i64 as usize, hi.min(w - 1.0) as i64 as usize))
        };
        // The columns of the disc's bounding box: a row with none of them occupied needs none
        // of the disc's arithmetic.
        let Some((box_first, box_last)) = columns(outer, 0.0) else {
            return Some(Near::None);
        };
        // Rows counted from the bottom: row j spans j ≤ y ≤ j + 1 (pixel row h − 1 − j).
        let (j_lo, j_hi) = (
            (q.y - outer).max(0.0) as i64,
            (q.y + outer).min(h - 1.0) as i64,
        );
        let occ = map.occupancy();
        let mut unsure = false;
        for j in j_lo..=j_hi {
            let row = map.height() - 1 - j as usize;
            let any_in_row = |first, last| occ.ones_in_row(row, first, last).next().is_some();
            if !any_in_row(box_first, box_last) {
                continue;
            }
            let y = j as f64;
            let gap = (y - q.y).max(q.y - (y + 1.0)).max(0.0);
            if let Some((first, last)) = columns(outer, gap)
                && any_in_row(first, last)
            {
                if let Some((first, last)) = columns(inner, gap)
                    && any_in_row(first, last)
                {
                    return Some(Near::Within);
                }
                unsure = true;
            }
        }
        Some(if unsure { Near::Unsure } else { Near::None })
    }

    /// Whether `p` keeps at least `r` from the border wall.
    pub fn inside_walls(&self, p: Point, r: f64) -> bool {
        self.map.bounds().inner_distance(p) >= r
    }

    /// Whether every point of the segment a → b keeps at least `r` (≤ `reach`) from the
    /// occupied squares and at least `wall` from the border wall. Both ends must be outside
    /// the squares (clearance > 0), so that a segment reaching into an obstacle has to cross a
    /// crack edge.
    pub fn segment_clear(&self, a: Point, b: Point, r: f64, wall: f64) -> bool {
        self.segment_blocker(a, b, r, wall) == Ok(())
    }

    /// [`Self::segment_clear`], saying what blocks the segment: `Err(Some(blocker))` for an
    /// occupied square it passes through or a crack edge nearer than `r`, `Err(None)` for the
    /// wall. A search keeps the blockers it finds and asks [`Self::blocks`] first for the
    /// next segments from the same corner: most candidates of a lazy search are long
    /// segments into clutter, and the first obstacle near their common end blocks most of
    /// them.
    pub fn segment_blocker(
        &self,
        a: Point,
        b: Point,
        r: f64,
        wall: f64,
    ) -> Result<(), Option<Blocker>> {
        debug_assert!(r <= self.reach);
        // The free rectangle is convex: both ends inside keep the whole segment inside.
        if !self.inside_walls(a, wall) || !self.inside_walls(b, wall) {
            return Err(None);
        }
        let d = b - a;
        let len = d.length();
        // A cheap exact rejection first: a point inside an occupied square has clearance 0.
        // Samples every max(r, 2 px) catch a segment crossing any obstacle at least that thick
        // (most blocked candidates cross a blob); the rest is decided by the exact test below.
        let spacing = r.max(2.0 * self.map.resolution());
        let samples = (len / spacing) as usize;
        for i in 1..=samples {
            let p = a + d * (i as f64 / (samples + 1) as f64);
            if let Some((row, col)) = self.map.pixel_at(p)
                && self.map.is_occupied(row as isize, col as isize)
            {
                return Err(Some(Blocker::Square(self.map.pixel_square(row, col))));
            }
        }
        let near = NearSegment::new(a, b, r);
        let mut found = None;
        self.grid.any_near(a, b, |k| {
            let hit = near.edge(self.edges[k]);
            if hit {
                found = Some(Blocker::Edge(k as u32));
            }
            hit
        });
        found.map_or(Ok(()), |blocker| Err(Some(blocker)))
    }

    /// Whether `blocker` (found by [`Self::segment_blocker`] for another segment) comes nearer
    /// than `r` to the segment a → b: then [`Self::segment_clear`] says no for it as well (a
    /// square nearer than r has a crack edge of its obstacle nearer than r), and the check
    /// costs a few distances instead of a walk along the segment.
    pub fn blocks(&self, blocker: &Blocker, a: Point, b: Point, r: f64) -> bool {
        let near = NearSegment::new(a, b, r);
        match *blocker {
            Blocker::Edge(k) => near.edge(self.edges[k as usize]),
            Blocker::Square(sq) => {
                let [p, q, s, t] = [
                    sq.min,
                    Point::new(sq.max.x, sq.min.y),
                    sq.max,
                    Point::new(sq.min.x, sq.max.y),
                ];
                [(p, q), (q, s), (s, t), (t, p)]
                    .into_iter()
                    .any(|edge| near.edge(edge))
            }
        }
    }
}

/// What blocks a segment ([`PixelObstacles::segment_blocker`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Blocker {
    /// An occupied pixel square the segment passes through.
    Square(Rect),
    /// A crack edge (its index) nearer than r.
    Edge(u32),
}

/// The test "is this axis-parallel edge nearer than r to the segment a → b" of
/// [`PixelObstacles::segment_clear`], with what it needs of the segment computed once.
struct NearSegment {
    a: Point,
    b: Point,
    d: Point,
    len: f64,
    r: f64,
    lo: Point,
    hi: Point,
}

impl NearSegment {
    fn new(a: Point, b: Point, r: f64) -> Self {
        let d = b - a;
        Self {
            a,
            b,
            d,
            len: d.length(),
            r,
            lo: a.min(b) - Point::splat(r),
            hi: a.max(b) + Point::splat(r),
        }
    }

    fn edge(&self, (p, q): (Point, Point)) -> bool {
        let (lo, hi, r) = (self.lo, self.hi, self.r);
        // Axis-parallel edges: a cheap box test first, then the distance to the line.
        if p.x.max(q.x) < lo.x || p.x.min(q.x) > hi.x || p.y.max(q.y) < lo.y || p.y.min(q.y) > hi.y
        {
            return false;
        }
        if self.len > 0.0 {
            let (a, d, len) = (self.a, self.d, self.len);
            let (sp, sq) = (d.perp_dot(p - a) / len, d.perp_dot(q - a) / len);
            if (sp >= r && sq >= r) || (sp <= -r && sq <= -r) {
                return false;
            }
        }
        segment_distance(self.a, self.b, p, q) < r
    }
}

/// The distance between two closed segments.
fn segment_distance(a: Point, b: Point, p: Point, q: Point) -> f64 {
    if segments_cross(a, b, p, q, 0.0) {
        return 0.0;
    }
    distance_point_segment(a, p, q)
        .min(distance_point_segment(b, p, q))
        .min(distance_point_segment(p, a, b))
        .min(distance_point_segment(q, a, b))
}

/// What the pixels say about a distance d from a point to the occupied squares
/// ([`PixelObstacles::squares_near`]).
enum Near {
    /// None within d + slack.
    None,
    /// One within d − slack.
    Within,
    /// Neither.
    Unsure,
}

/// The maximal crack edges and the convex corners of the pixels `occ`, with the point of
/// column line `col` on row line `row_line` at `corner(col, row_line)`
/// ([`OccupancyMap::corner`]), swept row line by row line
/// (0..=h) a word of 64 column lines at a time. The order is that of a sweep pixel by pixel:
/// per row line, its horizontal edges by column, then the vertical edges ending on it by
/// column; the corners by row line, column and quadrant. The downstream indices and searches
/// keep this order, so their ties are broken as before.
///
/// Row line ry lies between pixel rows ry − 1 (`above`) and ry (`below`), the rows outside the
/// map free. Bit cx of a row's words stands for column line cx (0..=w): for `above` and
/// `below` the pixel right of it (column cx), for `above_left` and `below_left` the pixel left
/// of it (column cx − 1); so a pixel row's vertical cracks are `below ^ below_left`, a row
/// line's horizontal ones `above ^ below`, and a corner's 2 × 2 pixels are the four words' bits.
fn cracks_and_corners(
    occ: &Occupancy,
    corner: impl Fn(usize, usize) -> Point,
) -> (Vec<(Point, Point)>, Vec<ConvexCorner>) {
    let (w, h) = (occ.width(), occ.height());
    // w + 1 column lines: a word more than a row's when the width is a multiple of 64.
    let n = (w + 1).div_ceil(64);
    let zeros = || vec![0u64; n];
    let (mut above, mut above_left, mut below, mut below_left) =
        (zeros(), zeros(), zeros(), zeros());
    // The vertical cracks of the previous pixel row and of this one, and where the run on each
    // column line started (meaningful while its bit is set in `vertical_prev`).
    let (mut vertical_prev, mut vertical) = (zeros(), zeros());
    let mut run_start = vec![0usize; w + 1];
    let mut edges = Vec::new();
    let mut corners = Vec::new();
    for ry in 0..=h {
        std::mem::swap(&mut above, &mut below);
        std::mem::swap(&mut above_left, &mut below_left);
        below.fill(0);
        if ry < h {
            below[..occ.stride()].copy_from_slice(occ.row_words(ry));
        }
        // Shifted by one column (the top bit of the last word is past the width: no carry out).
        let mut carry = 0;
        for (left, &word) in below_left.iter_mut().zip(&below) {
            *left = word << 1 | carry;
            carry = word >> 63;
        }
        // Horizontal cracks: a run of set bits of `above ^ below` from c0 to c − 1 is the edge
        // from column line c0 to c; its ends are where the bit differs from the one before.
        let (mut open, mut carry) = (None, 0);
        for (k, (&a, &b)) in above.iter().zip(&below).enumerate() {
            let crack = a ^ b;
            let mut toggles = crack ^ (crack << 1 | carry);
            carry = crack >> 63;
            while toggles != 0 {
                let c = k * 64 + toggles.trailing_zeros() as usize;
                toggles &= toggles - 1;
                match open.take() {
                    None => open = Some(c),
                    Some(c0) => edges.push((corner(c0, ry), corner(c, ry))),
                }
            }
        }
        // Vertical cracks of pixel row ry (none below the map): a column line's run ends on
        // this row line where the previous row had a crack and this one has none.
        for (k, (vert, &prev)) in vertical.iter_mut().zip(&vertical_prev).enumerate() {
            *vert = below[k] ^ below_left[k];
            let (mut ends, mut starts) = (prev & !*vert, *vert & !prev);
            while ends != 0 {
                let cx = k * 64 + ends.trailing_zeros() as usize;
                ends &= ends - 1;
                edges.push((corner(cx, run_start[cx]), corner(cx, ry)));
            }
            while starts != 0 {
                let cx = k * 64 + starts.trailing_zeros() as usize;
                starts &= starts - 1;
                run_start[cx] = ry;
            }
        }
        std::mem::swap(&mut vertical, &mut vertical_prev);
        // A pixel's corner is convex when both pixels beside it at that corner are free; the
        // quadrants as in `ConvexCorner` (0: the corner's bottom-left pixel, 1: bottom-right,
        // 2: top-right, 3: top-left).
        for k in 0..n {
            let (tl, tr, bl, br) = (above_left[k], above[k], below_left[k], below[k]);
            let convex = [
                bl & !tl & !br,
                br & !tr & !bl,
                tr & !tl & !br,
                tl & !tr & !bl,
            ];
            let mut any = convex[0] | convex[1] | convex[2] | convex[3];
            while any != 0 {
                let bit = any.trailing_zeros();
                any &= any - 1;
                let p = corner(k * 64 + bit as usize, ry);
                for (quadrant, bits) in (0u8..).zip(convex) {
                    if bits >> bit & 1 == 1 {
                        corners.push(ConvexCorner { p, quadrant });
                    }
                }
            }
        }
    }
    (edges, corners)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    /// The sweep pixel by pixel over boolean rows that `cracks_and_corners` replaced, kept
    /// as its reference.
    fn cracks_and_corners_per_pixel(
        occ: &Occupancy,
        corner: impl Fn(usize, usize) -> Point,
    ) -> (Vec<(Point, Point)>, Vec<ConvexCorner>) {
        let (w, h) = (occ.width(), occ.height());
        // The map's rows one at a time, padded by one free pixel on every side: pixel (r, c)
        // is `row[c + 1]`, and the rows above the top and below the bottom are free, so there
        // are no bounds checks below. Row line ry (0..=h) lies between pixel rows ry − 1
        // (`above`) and ry (`below`); column line cx (0..=w) between padded columns cx and
        // cx + 1.
        let (mut above, mut below) = (Vec::with_capacity(w + 2), Vec::with_capacity(w + 2));
        // Row line ry's two rows: the one below the last line is the one above this one.
        let rows_of_line = |ry: usize, above: &mut Vec<bool>, below: &mut Vec<bool>| {
            if ry == 0 {
                occ.padded_row(-1, above);
            } else {
                std::mem::swap(above, below);
            }
            occ.padded_row(ry as isize, below);
        };
        let mut edges = Vec::new();
        // Horizontal cracks on row line `ry`, and vertical ones on every column line, both
        // swept row by row (a run per column line for the vertical ones).
        let mut vertical_run: Vec<Option<usize>> = vec![None; w + 1];
        for ry in 0..=h {
            rows_of_line(ry, &mut above, &mut below);
            let mut run: Option<usize> = None;
            for c in 0..=w {
                let crack = c < w && above[c + 1] != below[c + 1];
                match (crack, run) {
                    (true, None) => run = Some(c),
                    (false, Some(c0)) => {
                        edges.push((corner(c0, ry), corner(c, ry)));
                        run = None;
                    }
                    _ => {}
                }
            }
            // Pixel row ry (below the row line), if any: its vertical cracks.
            for (cx, slot) in vertical_run.iter_mut().enumerate() {
                let crack = ry < h && below[cx] != below[cx + 1];
                match (crack, *slot) {
                    (true, None) => *slot = Some(ry),
                    (false, Some(r0)) => {
                        edges.push((corner(cx, r0), corner(cx, ry)));
                        *slot = None;
                    }
                    _ => {}
                }
            }
        }
        let mut corners = Vec::new();
        for ry in 0..=h {
            rows_of_line(ry, &mut above, &mut below);
            for cx in 0..=w {
                let (tl, tr, bl, br) = (above[cx], above[cx + 1], below[cx], below[cx + 1]);
                if tl == tr && bl == br && tl == bl {
                    continue;
                }
                let p = corner(cx, ry);
                // A pixel's corner is convex when both pixels beside it at that corner are free.
                for (own, side_a, side_b, quadrant) in [
                    (bl, tl, br, 0u8),
                    (br, tr, bl, 1),
                    (tr, tl, br, 2),
                    (tl, tr, bl, 3),
                ] {
                    if own && !side_a && !side_b {
                        corners.push(ConvexCorner { p, quadrant });
                    }
                }
            }
        }
        (edges, corners)
    }

    /// Rows of `#` (obstacle) and `.`, resolution 1, origin 0.
    pub(crate) fn ascii(rows: &[&str]) -> OccupancyMap {
        let occ = rows
            .iter()
            .flat_map(|r| r.chars().map(|c| c == '#'))
            .collect();
        OccupancyMap::new(
            Path::new("ascii"),
            rows[0].len(),
            rows.len(),
            1.0,
            Point::ZERO,
            occ,
        )
        .unwrap()
    }

    #[test]
    fn a_block_has_four_merged_edges_and_four_convex_corners() {
        let m = ascii(&["....", ".##.", ".##.", "...."]);
        let o = PixelObstacles::new(&m, 2.0);
        assert_eq!(o.edge_count(), 4);
        let mut q: Vec<u8> = o.corners().iter().map(|c| c.quadrant).collect();
        q.sort_unstable();
        assert_eq!(q, vec![0, 1, 2, 3]);
        let tr = o.corners().iter().find(|c| c.quadrant == 0).unwrap();
        assert_eq!(tr.p, Point::new(3.0, 3.0));
    }

    #[test]
    fn a_staircase_keeps_only_outer_corners_and_a_saddle_counts_twice() {
        // L shape: the inner corner is reflex and not listed.
        let m = ascii(&["....", ".#..", ".##.", "...."]);
        assert_eq!(PixelObstacles::new(&m, 2.0).corners().len(), 5);
        let m = ascii(&["....", ".#..", "..#.", "...."]);
        let o = PixelObstacles::new(&m, 2.0);
        assert_eq!(o.corners().len(), 8);
        assert_eq!(
            o.corners()
                .iter()
                .filter(|c| c.p == Point::new(2.0, 2.0))
                .count(),
            2
        );
    }

    #[test]
    fn clearances_are_exact() {
        let m = ascii(&["......", "......", "..##..", "......", "......"]);
        let o = PixelObstacles::new(&m, 3.0);
        // Block [2, 4] × [2, 3].
        assert!((o.point_clearance(Point::new(5.0, 4.0)) - 2f64.sqrt()).abs() < 1e-12);
        assert_eq!(o.point_clearance(Point::new(2.5, 2.5)), 0.0);
        assert!(o.segment_clear(Point::new(1.0, 3.5), Point::new(5.0, 3.5), 0.5, 0.5));
        assert!(!o.segment_clear(Point::new(1.0, 3.4), Point::new(5.0, 3.4), 0.5, 0.5));
        assert!(!o.segment_clear(Point::new(3.0, 4.5), Point::new(3.0, 0.5), 0.1, 0.1));
        // The wall counts.
        assert!(!o.segment_clear(Point::new(0.4, 4.5), Point::new(1.0, 4.5), 0.5, 0.5));
    }

    /// The word sweep gives the per-pixel sweep's edges and corners, in the same order, on
    /// seeded random maps: speckle of several densities, solid rectangles (some over the
    /// border), the block pattern, full and empty maps, widths around multiples of 64 and
    /// single rows and columns.
    #[test]
    fn the_word_sweep_finds_the_per_pixel_sweeps_edges_and_corners_in_order() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let sizes = [
            (1, 1),
            (1, 9),
            (9, 1),
            (1, 200),
            (200, 1),
            (2, 2),
            (63, 5),
            (64, 7),
            (65, 9),
            (127, 3),
            (128, 4),
            (129, 40),
            (191, 17),
            (200, 130),
        ];
        let mut checked = 0;
        for (w, h) in sizes {
            let mut maps: Vec<Vec<bool>> = vec![vec![false; w * h], vec![true; w * h]];
            for density in [0.02, 0.3, 0.5, 0.8, 0.97] {
                maps.push((0..w * h).map(|_| rng.random_bool(density)).collect());
            }
            for rects in [1, 4, 20] {
                let mut cells = vec![false; w * h];
                for _ in 0..rects {
                    // Anywhere, often over the border.
                    let (c0, r0) = (rng.random_range(0..w), rng.random_range(0..h));
                    let (c1, r1) = (
                        (c0 + rng.random_range(1..=w)).min(w),
                        (r0 + rng.random_range(1..=h)).min(h),
                    );
                    for r in r0..r1 {
                        cells[r * w + c0..r * w + c1].fill(true);
                    }
                }
                maps.push(cells);
            }
            // A frame on the border, and the block pattern.
            maps.push(
                (0..w * h)
                    .map(|i| i / w == 0 || i / w == h - 1 || i % w == 0 || i % w == w - 1)
                    .collect(),
            );
            maps.push(
                (0..w * h)
                    .map(|i| {
                        let (r, c) = (i / w, i % w);
                        (c / 13 + r / 17) % 3 == 0 && (c % 13 > 2 || r % 17 > 4)
                    })
                    .collect(),
            );
            for cells in maps {
                let occ = Occupancy::from_bools(w, h, &cells);
                // Corners as a map at 0.05 m/px off the origin would place them.
                let corner = |col: usize, row_line: usize| {
                    Point::new(-3.7, 12.1)
                        + Point::new(col as f64 * 0.05, (h - row_line) as f64 * 0.05)
                };
                let want = cracks_and_corners_per_pixel(&occ, corner);
                let got = cracks_and_corners(&occ, corner);
                assert_eq!(got.0, want.0, "edges of {w} × {h}");
                assert_eq!(got.1, want.1, "corners of {w} × {h}");
                checked += want.0.len();
            }
        }
        assert!(checked > 10_000, "{checked}");
    }

    /// `clearance_at_least` answers `point_clearance(p) >= d` on random points (half of them
    /// on pixel edges and corners) of speckle and block maps, for d at, just around and far from the clearance (ties included), above
    /// `reach` and inside obstacles.
    #[test]
    fn clearance_at_least_answers_as_the_clearance_does() {
        use crate::map::speckle::{block_pattern, speckle};
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        // Also off the origin at an odd resolution.
        let cells: Vec<bool> = (0..80 * 60).map(|_| rng.random_bool(0.05)).collect();
        let shifted = OccupancyMap::new(
            Path::new("shifted"),
            80,
            60,
            0.07,
            Point::new(-3.7, 12.1),
            cells,
        )
        .unwrap();
        let maps = [
            speckle(90, 0.05, 0.01, 1),
            speckle(70, 0.1, 0.1, 2),
            block_pattern(150, 90, 0.05),
            shifted,
        ];
        let (mut shortcut, mut total) = (0, 0);
        for map in maps {
            let reach = 0.31;
            let o = PixelObstacles::new(&map, reach);
            let b = map.bounds();
            let half = map.resolution() / 2.0;
            for i in 0..4000 {
                let mut p = Point::new(
                    rng.random_range(b.min.x..b.max.x),
                    rng.random_range(b.min.y..b.max.y),
                );
                // Every other point on the half-pixel lattice: on pixel edges and corners.
                if i % 2 == 1 {
                    p = b.min + ((p - b.min) / half).round() * half;
                }
                let c = o.point_clearance(p);
                let ds = [
                    c,
                    c.next_up(),
                    c.next_down(),
                    c + 1e-6,
                    c - 1e-6,
                    rng.random_range(0.0..0.4),
                    reach,
                    reach.next_up(),
                    0.0,
                ];
                for d in ds {
                    assert_eq!(o.clearance_at_least(p, d), c >= d, "{p} {d} {c}");
                    total += 1;
                    shortcut +=
                        usize::from(!matches!(o.squares_near(p, d), Some(Near::Unsure) | None));
                }
            }
        }
        // The pixels decide most.
        assert!(shortcut > total / 2, "{shortcut} of {total}");
    }

    #[test]
    fn a_kept_blocker_blocks_only_segments_the_full_test_rejects() {
        use crate::map::speckle::speckle;
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
        let (mut reused, mut blocked) = (0, 0);
        for map in [speckle(120, 0.05, 0.004, 3), speckle(80, 0.1, 0.05, 4)] {
            let r = 0.05;
            let o = PixelObstacles::new(&map, 0.2);
            let b = map.bounds();
            let mut free_point = || loop {
                let p = Point::new(
                    rng.random_range(b.min.x..b.max.x),
                    rng.random_range(b.min.y..b.max.y),
                );
                if o.point_clearance(p) > 0.0 {
                    return p;
                }
            };
            for _ in 0..300 {
                // Segments from one corner into the clutter, as a search tries them.
                let a = free_point();
                let mut kept = Vec::new();
                for _ in 0..20 {
                    let z = free_point();
                    let clear = o.segment_clear(a, z, r, r);
                    // The verdict is that of the exact clearance (pixel squares and wall).
                    assert_eq!(clear, map.segment_clearance(a, z, 1.0) >= r, "{a} {z}");
                    if kept.iter().any(|k| o.blocks(k, a, z, r)) {
                        assert!(!clear, "{a} {z}: a kept blocker blocks a clear segment");
                        reused += 1;
                    }
                    match o.segment_blocker(a, z, r, r) {
                        Ok(()) => assert!(clear),
                        Err(found) => {
                            assert!(!clear);
                            blocked += 1;
                            if let Some(k) = found {
                                // What it found blocks the segment it was found for.
                                assert!(o.blocks(&k, a, z, r), "{a} {z} {k:?}");
                                kept.push(k);
                            }
                        }
                    }
                }
            }
        }
        // The kept blockers decide a good share of the blocked segments.
        assert!(reused > blocked / 4, "{reused} of {blocked}");
    }
}
