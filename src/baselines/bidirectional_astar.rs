//! Bidirectional A* (Pohl 1971): A* from the start towards the goal and from the goal towards
//! the start, alternating by the smaller open list top, both with the octile heuristic. μ is
//! the best start–goal cost seen where the two searches meet; the search stops when either
//! open list's smallest f reaches μ — with consistent heuristics every f is a lower bound on
//! the paths through its node, so no path shorter than μ remains (optimal).

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use super::grid::{Cell, Grid};
use super::grid_path::{GridSearch, Priority, trace};

struct Side {
    g: Vec<f64>,
    parent: Vec<usize>,
    closed: Vec<bool>,
    open: BinaryHeap<Reverse<(Priority, usize)>>,
    target: Cell,
}

impl Side {
    fn new(n: usize, from: usize, from_cell: Cell, target: Cell) -> Self {
        let mut g = vec![f64::INFINITY; n];
        g[from] = 0.0;
        let mut open = BinaryHeap::new();
        open.push(Reverse((
            Priority(Grid::octile(from_cell, target), 0.0),
            from,
        )));
        Self {
            g,
            parent: vec![usize::MAX; n],
            closed: vec![false; n],
            open,
            target,
        }
    }

    /// The smallest f on the open list (∞ when empty), dropping stale entries.
    fn top(&mut self) -> f64 {
        while let Some(Reverse((p, u))) = self.open.peek().copied() {
            if self.closed[u] {
                self.open.pop();
            } else {
                return p.0;
            }
        }
        f64::INFINITY
    }
}

pub fn bidirectional_astar(grid: &Grid, start: Cell, goal: Cell) -> GridSearch {
    let n = grid.len();
    let mut out = GridSearch::default();
    if grid.is_blocked(start) || grid.is_blocked(goal) {
        return out;
    }
    let (s, t) = (grid.index(start), grid.index(goal));
    let mut sides = [Side::new(n, s, start, goal), Side::new(n, t, goal, start)];
    let mut mu = if s == t { 0.0 } else { f64::INFINITY };
    let mut meet = if s == t { Some(s) } else { None };
    loop {
        let (f0, f1) = (sides[0].top(), sides[1].top());
        if f0.min(f1) >= mu || (f0.is_infinite() && f1.is_infinite()) {
            break;
        }
        let k = usize::from(f1 < f0);
        let Some(Reverse((_, u))) = sides[k].open.pop() else {
            break;
        };
        sides[k].closed[u] = true;
        out.expansions += 1;
        let cu = grid.cell_at(u);
        out.visited.push(cu);
        let target = sides[k].target;
        for (c, step) in grid.neighbours(cu) {
            let v = grid.index(c);
            let nv = sides[k].g[u] + step;
            if nv < sides[k].g[v] {
                sides[k].g[v] = nv;
                sides[k].parent[v] = u;
                sides[k].closed[v] = false;
                sides[k]
                    .open
                    .push(Reverse((Priority(nv + Grid::octile(c, target), -nv), v)));
            }
            let through = sides[k].g[v] + sides[1 - k].g[v];
            if through < mu {
                mu = through;
                meet = Some(v);
            }
        }
    }
    if let Some(m) = meet.filter(|_| mu.is_finite()) {
        let mut cells = trace(&sides[0].parent, grid, m);
        let back = trace(&sides[1].parent, grid, m);
        cells.extend(back.into_iter().rev().skip(1));
        out.cells = Some(cells);
        out.cost = mu;
    }
    out
}
