//! Which convex cells contain a point, without testing every cell: the cells' bounding boxes
//! on a uniform grid ([`SegmentGrid`], each box bucketed as the segment between its corners).
//! The route and the corridor optimum ask this for every query's start and goal, and noisy
//! maps have hundreds of thousands of cells.

use super::Cells;
use crate::geometry::{Containment, Point, Rect, SegmentGrid, bounding_box, point_in_ring};

/// The cells' boxes, grown by [`CellIndex::PAD`], on a grid. The grid keeps only its
/// buckets: a box is computed again from its cell's ring when a query needs it (a few
/// points), not kept (1.4 M cells on a noisy 8000 × 8000 px map).
#[derive(Debug, Clone)]
pub struct CellIndex {
    grid: SegmentGrid,
    /// The number of cells indexed.
    cells: usize,
}

impl CellIndex {
    /// How far beyond its box a point may lie and still be found in a cell: queries with a
    /// larger tolerance test every cell.
    pub const PAD: f64 = 1e-6;

    pub fn new(cells: &Cells) -> Self {
        let area = cells
            .iter()
            .map(|c| Self::padded_box(c.ring))
            .fold(None, |acc: Option<Rect>, (lo, hi)| {
                Some(match acc {
                    None => Rect::new(lo, hi),
                    Some(r) => Rect::new(r.min.min(lo), r.max.max(hi)),
                })
            })
            .unwrap_or(Rect::new(Point::ZERO, Point::ONE));
        let grid =
            SegmentGrid::buckets_only(cells.len(), |k| Self::padded_box(cells.get(k).ring), &area);
        Self {
            grid,
            cells: cells.len(),
        }
    }

    /// A cell's box grown by [`Self::PAD`], as (min, max) corners.
    fn padded_box(ring: &[Point]) -> (Point, Point) {
        let b = bounding_box(ring).unwrap_or(Rect::new(Point::ZERO, Point::ZERO));
        (
            b.min - Point::splat(Self::PAD),
            b.max + Point::splat(Self::PAD),
        )
    }

    /// The indices of the cells of `cells` (the ones indexed) whose ring contains `p` within
    /// `tol` (inside or on the boundary), ascending.
    pub fn cells_at(&self, cells: &Cells, p: Point, tol: f64) -> Vec<usize> {
        let inside = |k: usize| point_in_ring(p, cells.get(k).ring, tol) != Containment::Outside;
        if tol > Self::PAD || self.cells != cells.len() {
            return (0..cells.len()).filter(|&k| inside(k)).collect();
        }
        let mut found = Vec::new();
        self.grid.any_near(p, p, |k| {
            let (lo, hi) = Self::padded_box(cells.get(k).ring);
            if p.x >= lo.x && p.y >= lo.y && p.x <= hi.x && p.y <= hi.y && inside(k) {
                found.push(k);
            }
            false
        });
        found.sort_unstable();
        found.dedup();
        found
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_index_finds_what_testing_every_cell_finds() {
        // A 12 m × 12 m speckle map: a few hundred cells of every shape.
        let map = crate::map::speckle::speckle(120, 0.1, 0.004, 5);
        let m = crate::pipeline::prepare(&map, 0.1, 0.05).unwrap().maklink;
        assert!(m.cells.len() > 100, "{}", m.cells.len());
        let index = CellIndex::new(&m.cells);
        let mut points: Vec<Point> = (0..=120)
            .flat_map(|i| (0..=120).map(move |j| Point::new(i as f64 * 0.1, j as f64 * 0.1)))
            .collect();
        // Cell corners and line midpoints: on several cells' boundaries at once.
        points.extend(m.cells.iter().flat_map(|c| c.ring.iter().copied()));
        points.extend(m.lines.iter().map(|l| l.midpoint()));
        let mut shared = 0;
        for p in points {
            for tol in [1e-9, 1e-7] {
                let all: Vec<usize> = (0..m.cells.len())
                    .filter(|&k| point_in_ring(p, m.cells.get(k).ring, tol) != Containment::Outside)
                    .collect();
                assert_eq!(index.cells_at(&m.cells, p, tol), all, "{p:?}");
                shared += usize::from(all.len() > 1);
            }
        }
        assert!(shared > 50, "{shared}");
    }
}
