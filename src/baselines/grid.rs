//! The occupancy grid the grid planners search (paper §6.2: 1 m cells): a cell is blocked when
//! any part of it lies within the robot radius of an obstacle pixel square or of the map
//! border (design.md §1's obstacle model), so that every point of a free cell is a valid robot
//! position. Moves are 8-connected without corner cutting: a diagonal step needs both cells it
//! passes between free, so a segment between free neighbours' centres stays in free cells.

use crate::geometry::Point;
use crate::map::OccupancyMap;

/// A grid cell (column, row from the bottom).
pub type Cell = (usize, usize);

/// Blocked / free cells of a given size over a map.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    pub width: usize,
    pub height: usize,
    /// Cell side, m.
    pub cell: f64,
    /// World position of the bottom-left corner of cell (0, 0).
    pub origin: Point,
    blocked: Vec<bool>,
}

/// The 8 moves: (dx, dy, length in cells).
pub const MOVES: [(isize, isize, f64); 8] = [
    (1, 0, 1.0),
    (-1, 0, 1.0),
    (0, 1, 1.0),
    (0, -1, 1.0),
    (1, 1, std::f64::consts::SQRT_2),
    (1, -1, std::f64::consts::SQRT_2),
    (-1, 1, std::f64::consts::SQRT_2),
    (-1, -1, std::f64::consts::SQRT_2),
];

impl Grid {
    /// The grid of `cell`-sized squares over `map` for a robot of radius `r`.
    pub fn from_map(map: &OccupancyMap, cell: f64, r: f64) -> Grid {
        let bounds = map.bounds();
        let width = (bounds.width() / cell).ceil().max(1.0) as usize;
        let height = (bounds.height() / cell).ceil().max(1.0) as usize;
        let mut g = Grid {
            width,
            height,
            cell,
            origin: bounds.min,
            blocked: vec![false; width * height],
        };
        // The border wall (and the part of a cell outside the map).
        for y in 0..height {
            for x in 0..width {
                let (lo, hi) = g.square((x, y));
                let inner = (lo.x - bounds.min.x)
                    .min(bounds.max.x - hi.x)
                    .min(lo.y - bounds.min.y)
                    .min(bounds.max.y - hi.y);
                if inner < r {
                    g.blocked[y * width + x] = true;
                }
            }
        }
        // Obstacle squares: a cell within R of one is blocked. Only boundary pixels (with a free
        // 4-neighbour) can be nearest to a cell outside the obstacle; cells overlapping an
        // obstacle are blocked by the pixels themselves.
        let res = map.resolution();
        let (mw, mh) = (map.width(), map.height());
        for row in 0..mh {
            for col in 0..mw {
                let (ri, ci) = (row as isize, col as isize);
                if !map.is_occupied(ri, ci) {
                    continue;
                }
                // Outside the image counts as free here: pixels on the image edge are boundary.
                let boundary = [(0isize, 1isize), (0, -1), (1, 0), (-1, 0)]
                    .iter()
                    .any(|&(dr, dc)| !map.is_occupied(ri + dr, ci + dc));
                let from_bottom = mh - 1 - row;
                let plo = map.origin() + Point::new(col as f64, from_bottom as f64) * res;
                let phi = plo + Point::splat(res);
                let reach = if boundary { r } else { 0.0 };
                g.block_near(plo, phi, reach);
            }
        }
        g
    }

    /// A grid with one cell per map pixel and no inflation (Moving AI benchmarks, R = 0).
    pub fn from_pixels(map: &OccupancyMap) -> Grid {
        let (w, h) = (map.width(), map.height());
        let mut blocked = vec![false; w * h];
        for row in 0..h {
            for col in 0..w {
                blocked[(h - 1 - row) * w + col] = map.is_occupied(row as isize, col as isize);
            }
        }
        Grid {
            width: w,
            height: h,
            cell: map.resolution(),
            origin: map.origin(),
            blocked,
        }
    }

    /// Blocks the cells whose squares come closer than `reach` to the square [lo, hi] (or
    /// overlap it).
    fn block_near(&mut self, lo: Point, hi: Point, reach: f64) {
        let c = self.cell;
        let to_cell = |v: f64, o: f64| ((v - o) / c).floor();
        let x0 = to_cell(lo.x - reach, self.origin.x).max(0.0) as usize;
        let y0 = to_cell(lo.y - reach, self.origin.y).max(0.0) as usize;
        let x1 = (to_cell(hi.x + reach, self.origin.x) as isize).min(self.width as isize - 1);
        let y1 = (to_cell(hi.y + reach, self.origin.y) as isize).min(self.height as isize - 1);
        if x1 < 0 || y1 < 0 {
            return;
        }
        for y in y0..=y1 as usize {
            for x in x0..=x1 as usize {
                let (clo, chi) = self.square((x, y));
                let gx = (clo.x - hi.x).max(lo.x - chi.x).max(0.0);
                let gy = (clo.y - hi.y).max(lo.y - chi.y).max(0.0);
                let overlap = clo.x < hi.x && lo.x < chi.x && clo.y < hi.y && lo.y < chi.y;
                if overlap || (gx * gx + gy * gy).sqrt() < reach {
                    self.blocked[y * self.width + x] = true;
                }
            }
        }
    }

    /// Blocks the cells within `r` of `polygon` (an obstacle discovered later).
    pub fn block_polygon(&mut self, polygon: &crate::geometry::Polygon, r: f64) -> Vec<Cell> {
        let mut changed = Vec::new();
        let Some(bb) = polygon.bounding_box() else {
            return changed;
        };
        let c = self.cell;
        let x0 = (((bb.min.x - r - self.origin.x) / c).floor().max(0.0)) as usize;
        let y0 = (((bb.min.y - r - self.origin.y) / c).floor().max(0.0)) as usize;
        let x1 = ((((bb.max.x + r - self.origin.x) / c).floor()) as usize).min(self.width - 1);
        let y1 = ((((bb.max.y + r - self.origin.y) / c).floor()) as usize).min(self.height - 1);
        for y in y0..=y1 {
            for x in x0..=x1 {
                if self.is_blocked((x, y)) {
                    continue;
                }
                let (lo, hi) = self.square((x, y));
                let ring = crate::geometry::Rect::new(lo, hi).ring();
                let near = square_polygon_distance(&ring, polygon) < r
                    || polygon.containment(lo, 0.0) != crate::geometry::Containment::Outside;
                if near {
                    self.blocked[y * self.width + x] = true;
                    changed.push((x, y));
                }
            }
        }
        changed
    }

    /// Blocks one cell; whether it was free.
    pub fn block(&mut self, c: Cell) -> bool {
        let i = self.index(c);
        !std::mem::replace(&mut self.blocked[i], true)
    }

    /// The square of a cell: (bottom-left, top-right).
    pub fn square(&self, (x, y): Cell) -> (Point, Point) {
        let lo = self.origin + Point::new(x as f64, y as f64) * self.cell;
        (lo, lo + Point::splat(self.cell))
    }

    pub fn centre(&self, (x, y): Cell) -> Point {
        self.origin + Point::new(x as f64 + 0.5, y as f64 + 0.5) * self.cell
    }

    /// The cell containing `p`, if inside the grid.
    pub fn cell_of(&self, p: Point) -> Option<Cell> {
        let q = (p - self.origin) / self.cell;
        (q.x >= 0.0 && q.y >= 0.0 && (q.x as usize) < self.width && (q.y as usize) < self.height)
            .then_some((q.x as usize, q.y as usize))
    }

    pub fn is_blocked(&self, (x, y): Cell) -> bool {
        self.blocked[y * self.width + x]
    }

    pub fn index(&self, (x, y): Cell) -> usize {
        y * self.width + x
    }

    pub fn cell_at(&self, index: usize) -> Cell {
        (index % self.width, index / self.width)
    }

    pub fn len(&self) -> usize {
        self.blocked.len()
    }

    pub fn is_empty(&self) -> bool {
        self.blocked.is_empty()
    }

    pub fn blocked_count(&self) -> usize {
        self.blocked.iter().filter(|&&b| b).count()
    }

    /// The free neighbours of `c` with the step length in cells (8-connected, no corner
    /// cutting).
    pub fn neighbours(&self, c: Cell) -> impl Iterator<Item = (Cell, f64)> + '_ {
        let free = move |x: isize, y: isize| {
            x >= 0
                && y >= 0
                && (x as usize) < self.width
                && (y as usize) < self.height
                && !self.is_blocked((x as usize, y as usize))
        };
        let (x, y) = (c.0 as isize, c.1 as isize);
        MOVES.iter().filter_map(move |&(dx, dy, len)| {
            let ok = free(x + dx, y + dy)
                && (dx == 0 || dy == 0 || (free(x + dx, y) && free(x, y + dy)));
            ok.then(|| (((x + dx) as usize, (y + dy) as usize), len))
        })
    }

    /// The octile distance between two cells, in cells (the exact 8-connected distance on an
    /// empty grid).
    pub fn octile(a: Cell, b: Cell) -> f64 {
        let dx = a.0.abs_diff(b.0) as f64;
        let dy = a.1.abs_diff(b.1) as f64;
        (std::f64::consts::SQRT_2 - 1.0) * dx.min(dy) + dx.max(dy)
    }
}

/// Distance from a closed square ring to a polygon (0 if they meet).
fn square_polygon_distance(square: &[Point], polygon: &crate::geometry::Polygon) -> f64 {
    use crate::geometry::{distance_point_segment, ring_edges, segments_cross};
    let mut best = f64::INFINITY;
    for (a, b) in ring_edges(square) {
        for (c, d) in polygon.edges() {
            if segments_cross(a, b, c, d, 0.0) {
                return 0.0;
            }
            best = best
                .min(distance_point_segment(a, c, d))
                .min(distance_point_segment(c, a, b));
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    fn map(rows: &[&str], res: f64) -> OccupancyMap {
        let h = rows.len();
        let w = rows[0].len();
        let occupied = rows
            .iter()
            .flat_map(|r| r.chars().map(|c| c == '#'))
            .collect();
        OccupancyMap::new(std::path::Path::new("t"), w, h, res, Point::ZERO, occupied).unwrap()
    }

    #[test]
    fn cells_near_obstacles_and_walls_are_blocked_exactly() {
        // 20 × 20 pixels of 0.1 m with one obstacle pixel at column 10, row 9 (x, y ∈
        // [1.0, 1.1]); cells of 0.1 m, R = 0.15.
        let mut rows = vec!["...................."; 20];
        rows[9] = "..........#.........";
        let g = Grid::from_map(&map(&rows, 0.1), 0.1, 0.15);
        assert!(g.is_blocked((10, 10)), "the obstacle's own cell");
        assert!(g.is_blocked((11, 10)) && g.is_blocked((9, 11)), "touching");
        assert!(g.is_blocked((12, 10)), "gap 0.1 < 0.15");
        assert!(!g.is_blocked((13, 10)), "gap 0.2");
        // Diagonal: gap (0.1, 0.1) → 0.141 < 0.15 blocked; (0.2, 0.1) → 0.224 free.
        assert!(g.is_blocked((12, 12)));
        assert!(!g.is_blocked((13, 12)));
        // Walls: a cell is blocked when it comes within 0.15 of the border.
        assert!(g.is_blocked((0, 5)) && g.is_blocked((1, 5)) && !g.is_blocked((2, 5)));
        assert!(g.is_blocked((19, 5)) && g.is_blocked((18, 5)) && !g.is_blocked((17, 5)));
    }

    #[test]
    fn no_corner_cutting() {
        let rows = ["...", ".#.", "..."];
        let g = Grid::from_pixels(&map(&rows, 1.0));
        // From (0, 0) (bottom-left): the diagonal to (1, 1) is the obstacle, (0, 1)/(1, 0) free.
        let n: Vec<Cell> = g.neighbours((0, 0)).map(|(c, _)| c).collect();
        assert_eq!(n, vec![(1, 0), (0, 1)]);
        // From (1, 0): the diagonals to (0, 1) and (2, 1) pass the obstacle's corner.
        let n: Vec<Cell> = g.neighbours((1, 0)).map(|(c, _)| c).collect();
        assert_eq!(n, vec![(2, 0), (0, 0)]);
        assert!((Grid::octile((0, 0), (3, 1)) - (2.0 + std::f64::consts::SQRT_2)).abs() < 1e-12);
    }
}
