//! What a grid search returns, and the world path built from it: the exact start, the cell
//! centres, the exact goal. The joins stay in the start and goal cells, which are free, so the
//! whole path keeps the grid's clearance.

use super::grid::{Cell, Grid};
use crate::geometry::Point;

/// A grid search's result.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct GridSearch {
    /// The cells from the start's to the goal's, if found.
    pub cells: Option<Vec<Cell>>,
    /// Its length in cells (1 per orthogonal, √2 per diagonal step).
    pub cost: f64,
    /// Cells expanded (taken off the open list).
    pub expansions: usize,
    /// The expanded cells, in order (the paper's "search range").
    pub visited: Vec<Cell>,
}

impl GridSearch {
    /// start, the cell centres, goal (metres); `None` without a path.
    pub fn world_path(&self, grid: &Grid, start: Point, goal: Point) -> Option<Vec<Point>> {
        let cells = self.cells.as_ref()?;
        let mut out = Vec::with_capacity(cells.len() + 2);
        out.push(start);
        out.extend(cells.iter().map(|&c| grid.centre(c)));
        out.push(goal);
        Some(out)
    }
}

/// A float priority for the binary heaps of the searches (smallest first when reversed).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Priority(pub f64, pub f64);

impl Eq for Priority {}

impl PartialOrd for Priority {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Priority {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&other.0).then(self.1.total_cmp(&other.1))
    }
}

/// Walks parent links from `goal` back to a cell without a parent.
pub fn trace(parents: &[usize], grid: &Grid, goal: usize) -> Vec<Cell> {
    let mut out = vec![grid.cell_at(goal)];
    let mut at = goal;
    while parents[at] != usize::MAX {
        at = parents[at];
        out.push(grid.cell_at(at));
    }
    out.reverse();
    out
}
