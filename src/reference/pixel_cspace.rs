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
use crate::map::OccupancyMap;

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
    corners: Vec<ConvexCorner>,
}

impl PixelObstacles {
    /// Extracts the crack edges and convex corners of `map` and indexes the edges so that
    /// clearance queries up to `reach` metres are exact.
    pub fn new(map: &OccupancyMap, reach: f64) -> Self {
        let (w, h) = (map.width(), map.height());
        let occ = map.occupancy();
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
                        edges.push((map.corner(c0, ry), map.corner(c, ry)));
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
                        edges.push((map.corner(cx, r0), map.corner(cx, ry)));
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
                let p = map.corner(cx, ry);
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
        Self {
            map: map.clone(),
            grid,
            edges,
            reach,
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

    /// Whether `p` keeps at least `r` from the border wall.
    pub fn inside_walls(&self, p: Point, r: f64) -> bool {
        self.map.bounds().inner_distance(p) >= r
    }

    /// Whether every point of the segment a → b keeps at least `r` (≤ `reach`) from the
    /// occupied squares and at least `wall` from the border wall. Both ends must be outside
    /// the squares (clearance > 0), so that a segment reaching into an obstacle has to cross a
    /// crack edge.
    pub fn segment_clear(&self, a: Point, b: Point, r: f64, wall: f64) -> bool {
        debug_assert!(r <= self.reach);
        // The free rectangle is convex: both ends inside keep the whole segment inside.
        if !self.inside_walls(a, wall) || !self.inside_walls(b, wall) {
            return false;
        }
        let (lo, hi) = (a.min(b) - Point::splat(r), a.max(b) + Point::splat(r));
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
                return false;
            }
        }
        let blocked = self.grid.any_near(a, b, |k| {
            let (p, q) = self.edges[k];
            // Axis-parallel edges: a cheap box test first, then the distance to the line.
            if p.x.max(q.x) < lo.x
                || p.x.min(q.x) > hi.x
                || p.y.max(q.y) < lo.y
                || p.y.min(q.y) > hi.y
            {
                return false;
            }
            if len > 0.0 {
                let (sp, sq) = (d.perp_dot(p - a) / len, d.perp_dot(q - a) / len);
                if (sp >= r && sq >= r) || (sp <= -r && sq <= -r) {
                    return false;
                }
            }
            segment_distance(a, b, p, q) < r
        });
        !blocked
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

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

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
}
