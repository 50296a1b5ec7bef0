//! A* on the grid (Hart, Nilsson & Raphael 1968) with the octile heuristic, which is exact on an
//! empty 8-connected grid and consistent, so the first time the goal is expanded its cost is
//! optimal. Ties in f are broken towards larger g (deeper nodes first).

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use super::grid::{Cell, Grid};
use super::grid_path::{GridSearch, Priority, trace};

/// The shortest 8-connected path from `start` to `goal` (cells), without corner cutting.
pub fn astar(grid: &Grid, start: Cell, goal: Cell) -> GridSearch {
    let n = grid.len();
    let mut out = GridSearch::default();
    if grid.is_blocked(start) || grid.is_blocked(goal) {
        return out;
    }
    let mut g = vec![f64::INFINITY; n];
    let mut parent = vec![usize::MAX; n];
    let mut closed = vec![false; n];
    let s = grid.index(start);
    g[s] = 0.0;
    let mut open = BinaryHeap::new();
    open.push(Reverse((Priority(Grid::octile(start, goal), 0.0), s)));
    while let Some(Reverse((_, u))) = open.pop() {
        if closed[u] {
            continue;
        }
        closed[u] = true;
        out.expansions += 1;
        let cu = grid.cell_at(u);
        out.visited.push(cu);
        if cu == goal {
            out.cells = Some(trace(&parent, grid, u));
            out.cost = g[u];
            return out;
        }
        for (c, step) in grid.neighbours(cu) {
            let v = grid.index(c);
            let nv = g[u] + step;
            if !closed[v] && nv < g[v] {
                g[v] = nv;
                parent[v] = u;
                open.push(Reverse((Priority(nv + Grid::octile(c, goal), -nv), v)));
            }
        }
    }
    out
}
