//! The convex free cells, packed: every cell's ring and line list live in two shared arrays
//! indexed by per-cell offsets. A noisy 8000 × 8000 px map has 1.4 M cells; a `Vec` pair per
//! cell (headers, allocator slack, 8-byte line numbers) cost more than the points themselves.

use super::Cell;
use crate::geometry::Point;

/// All cells of a decomposition, in cell order.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Cells {
    /// Cell k's ring is `points[ring_start[k]..ring_start[k + 1]]`.
    ring_start: Vec<u32>,
    points: Vec<Point>,
    /// Cell k's lines are `lines[line_start[k]..line_start[k + 1]]`.
    line_start: Vec<u32>,
    lines: Vec<u32>,
}

/// One cell of [`Cells`], borrowed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CellRef<'a> {
    /// Counter-clockwise; may contain collinear vertices (line ends on its sides).
    pub ring: &'a [Point],
    line_ids: &'a [u32],
}

impl<'a> CellRef<'a> {
    /// Indices of the lines on its boundary.
    pub fn lines(self) -> impl ExactSizeIterator<Item = usize> + 'a {
        self.line_ids.iter().map(|&l| l as usize)
    }

    /// The owned cell.
    pub fn to_cell(&self) -> Cell {
        Cell {
            ring: self.ring.to_vec(),
            lines: self.lines().collect(),
        }
    }
}

/// A `u32` offset or line number.
///
/// # Panics
/// Beyond 2³² points or lines (the line numbers of [`super::Adjacency`] have the same bound).
fn id(k: usize) -> u32 {
    u32::try_from(k).expect("over 2^32 Maklink cell points or lines")
}

impl Cells {
    /// Packs cells given as (ring, lines) pairs.
    pub fn from_parts<R, L>(cells: impl IntoIterator<Item = (R, L)>) -> Self
    where
        R: IntoIterator<Item = Point>,
        L: IntoIterator<Item = usize>,
    {
        let mut out = Cells {
            ring_start: vec![0],
            line_start: vec![0],
            ..Cells::default()
        };
        for (ring, lines) in cells {
            out.points.extend(ring);
            out.lines.extend(lines.into_iter().map(id));
            out.ring_start.push(id(out.points.len()));
            out.line_start.push(id(out.lines.len()));
        }
        out.points.shrink_to_fit();
        out.lines.shrink_to_fit();
        out
    }

    /// Cells of the given rings whose lines are given by the two cells each line separates
    /// (the i-th item of `line_cells` for line i, read twice: to count, then to fill): each
    /// cell lists its lines in line order.
    ///
    /// `rings` is read twice too: the points are sized first, so the array is never grown by
    /// doubling (old and new copies at once: 190 MB instead of 110 on a noisy 8000² map).
    pub fn from_rings<R: IntoIterator<Item = Point>>(
        rings: impl Iterator<Item = R> + Clone,
        line_cells: impl Iterator<Item = [usize; 2]> + Clone,
    ) -> Self {
        let (count, points) = rings
            .clone()
            .fold((0, 0), |(n, p), r| (n + 1, p + r.into_iter().count()));
        let mut out = Cells {
            ring_start: Vec::with_capacity(count + 1),
            points: Vec::with_capacity(points),
            ..Cells::default()
        };
        out.ring_start.push(0);
        for ring in rings {
            out.points.extend(ring);
            out.ring_start.push(id(out.points.len()));
        }
        let n = out.len();
        // Counted, then filled in line order.
        let mut start = vec![0u32; n + 1];
        for cs in line_cells.clone() {
            for c in cs {
                start[c + 1] += 1;
            }
        }
        for k in 0..n {
            start[k + 1] = start[k]
                .checked_add(start[k + 1])
                .expect("over 2^32 Maklink cell lines");
        }
        let mut fill: Vec<u32> = start[..n].to_vec();
        out.lines = vec![0; start[n] as usize];
        for (i, cs) in line_cells.enumerate() {
            for c in cs {
                out.lines[fill[c] as usize] = id(i);
                fill[c] += 1;
            }
        }
        out.line_start = start;
        out
    }

    /// Packs owned cells.
    pub fn from_cells(cells: &[Cell]) -> Self {
        Self::from_parts(
            cells
                .iter()
                .map(|c| (c.ring.iter().copied(), c.lines.iter().copied())),
        )
    }

    pub fn len(&self) -> usize {
        self.ring_start.len().saturating_sub(1)
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Cell `k`.
    ///
    /// # Panics
    /// If `k` is not below [`Cells::len`].
    pub fn get(&self, k: usize) -> CellRef<'_> {
        let ring = self.ring_start[k] as usize..self.ring_start[k + 1] as usize;
        let lines = self.line_start[k] as usize..self.line_start[k + 1] as usize;
        CellRef {
            ring: &self.points[ring],
            line_ids: &self.lines[lines],
        }
    }

    /// The cells in order.
    pub fn iter(&self) -> impl ExactSizeIterator<Item = CellRef<'_>> + '_ {
        (0..self.len()).map(|k| self.get(k))
    }

    /// The owned cells.
    pub fn to_vec(&self) -> Vec<Cell> {
        self.iter().map(|c| c.to_cell()).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn packed_cells_give_back_what_was_packed() {
        let cells = vec![
            Cell {
                ring: vec![Point::ZERO, Point::new(1.0, 0.0), Point::new(0.0, 1.0)],
                lines: vec![3, 1],
            },
            Cell {
                ring: vec![Point::new(1.0, 0.0), Point::ONE, Point::new(0.0, 1.0)],
                lines: vec![],
            },
        ];
        let packed = Cells::from_cells(&cells);
        assert_eq!(packed.len(), 2);
        assert_eq!(packed.to_vec(), cells);
        assert_eq!(packed.get(0).lines().collect::<Vec<_>>(), vec![3, 1]);
        assert_eq!(packed.get(1).ring, &cells[1].ring[..]);
        assert!(Cells::default().is_empty() && Cells::from_cells(&[]).is_empty());
        // Lines 0 and 1 separate cells 1|0 and 0|1, line 2 cells 1|1 (listed twice).
        let by_lines = Cells::from_rings(
            cells.iter().map(|c| c.ring.iter().copied()),
            [[1, 0], [0, 1], [1, 1]].into_iter(),
        );
        assert_eq!(by_lines.get(0).lines().collect::<Vec<_>>(), vec![0, 1]);
        assert_eq!(
            by_lines.get(1).lines().collect::<Vec<_>>(),
            vec![0, 1, 2, 2]
        );
        assert_eq!(by_lines.get(1).ring, &cells[1].ring[..]);
    }
}
