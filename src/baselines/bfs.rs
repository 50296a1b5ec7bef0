//! Breadth-first search on the 8-connected grid (no corner cutting): the path with the fewest
//! moves, which is not the shortest in metres (a diagonal move counts as one); its length is
//! reported in metres all the same.

use std::collections::VecDeque;

use super::grid::{Cell, Grid};
use super::grid_path::{GridSearch, trace};

pub fn bfs(grid: &Grid, start: Cell, goal: Cell) -> GridSearch {
    let n = grid.len();
    let mut out = GridSearch::default();
    if grid.is_blocked(start) || grid.is_blocked(goal) {
        return out;
    }
    let mut parent = vec![usize::MAX; n];
    let mut seen = vec![false; n];
    let s = grid.index(start);
    seen[s] = true;
    let mut queue = VecDeque::from([s]);
    while let Some(u) = queue.pop_front() {
        out.expansions += 1;
        let cu = grid.cell_at(u);
        out.visited.push(cu);
        if cu == goal {
            let cells = trace(&parent, grid, u);
            out.cost = cells
                .windows(2)
                .map(|w| {
                    if w[0].0 != w[1].0 && w[0].1 != w[1].1 {
                        std::f64::consts::SQRT_2
                    } else {
                        1.0
                    }
                })
                .sum();
            out.cells = Some(cells);
            return out;
        }
        for (c, _) in grid.neighbours(cu) {
            let v = grid.index(c);
            if !seen[v] {
                seen[v] = true;
                parent[v] = u;
                queue.push_back(v);
            }
        }
    }
    out
}
