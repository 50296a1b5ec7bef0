//! D* Lite (Koenig & Likhachev 2002, the optimised version of their Fig. 4) on the grid: a
//! backward search from the goal that keeps g and rhs values, so that when cells become
//! blocked only the affected part of the search is repaired. Keys are
//! [min(g, rhs) + h(start, s) + k_m; min(g, rhs)] with the octile heuristic; k_m stays 0 here
//! because the robot has not moved when the obstacle appears (the paper's Scenario 3).
//!
//! Costs are integers (1 = 1e-9 cell; a diagonal step is round(√2·1e9)), with the octile
//! heuristic in the same units, so that keys tie exactly where they should: with floats, sums
//! of √2 taken in different orders differ in the last bits and can end a repair early.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use super::grid::{Cell, Grid};
use super::grid_path::GridSearch;

/// A cost in 1e-9 cells.
type Cost = u64;
const INF: Cost = Cost::MAX;
const ORTH: Cost = 1_000_000_000;
const DIAG: Cost = 1_414_213_562;
/// (k1, k2).
type Key = (Cost, Cost);

fn step_cost(len: f64) -> Cost {
    if len > 1.0 { DIAG } else { ORTH }
}

fn octile(a: Cell, b: Cell) -> Cost {
    let dx = a.0.abs_diff(b.0) as Cost;
    let dy = a.1.abs_diff(b.1) as Cost;
    DIAG * dx.min(dy) + ORTH * (dx.max(dy) - dx.min(dy))
}

fn add(a: Cost, b: Cost) -> Cost {
    a.saturating_add(b)
}

/// A D* Lite search that can be repaired after cells become blocked.
#[derive(Debug, Clone)]
pub struct DStarLite {
    pub grid: Grid,
    start: Cell,
    goal: Cell,
    g: Vec<Cost>,
    rhs: Vec<Cost>,
    km: Cost,
    open: BinaryHeap<Reverse<(Key, usize)>>,
    /// The key each cell is queued with (stale heap entries are skipped).
    queued: Vec<Option<Key>>,
    /// Cells expanded since the last call, in order.
    visited: Vec<Cell>,
}

impl DStarLite {
    /// Initialises the search (nothing is expanded yet).
    pub fn new(grid: Grid, start: Cell, goal: Cell) -> Self {
        let n = grid.len();
        let mut d = Self {
            grid,
            start,
            goal,
            g: vec![INF; n],
            rhs: vec![INF; n],
            km: 0,
            open: BinaryHeap::new(),
            queued: vec![None; n],
            visited: Vec::new(),
        };
        let t = d.grid.index(goal);
        d.rhs[t] = 0;
        let k = d.key(t);
        d.push(t, k);
        d
    }

    fn key(&self, s: usize) -> Key {
        let m = self.g[s].min(self.rhs[s]);
        (
            add(add(m, octile(self.start, self.grid.cell_at(s))), self.km),
            m,
        )
    }

    fn push(&mut self, s: usize, k: Key) {
        self.queued[s] = Some(k);
        self.open.push(Reverse((k, s)));
    }

    fn top(&mut self) -> Option<(Key, usize)> {
        while let Some(&Reverse((k, s))) = self.open.peek() {
            if self.queued[s] == Some(k) {
                return Some((k, s));
            }
            self.open.pop();
        }
        None
    }

    fn update_vertex(&mut self, u: usize) {
        let cu = self.grid.cell_at(u);
        if cu != self.goal {
            self.rhs[u] = if self.grid.is_blocked(cu) {
                INF
            } else {
                self.grid
                    .neighbours(cu)
                    .map(|(c, step)| add(step_cost(step), self.g[self.grid.index(c)]))
                    .min()
                    .unwrap_or(INF)
            };
        }
        self.queued[u] = None;
        if self.g[u] != self.rhs[u] {
            let k = self.key(u);
            self.push(u, k);
        }
    }

    /// Every cell in the 3 × 3 block around `c` (the cells whose edges a change of `c` affects).
    fn around(&self, c: Cell) -> impl Iterator<Item = usize> + use<> {
        let (w, h) = (self.grid.width, self.grid.height);
        let (x0, x1) = (c.0.saturating_sub(1), (c.0 + 1).min(w - 1));
        let (y0, y1) = (c.1.saturating_sub(1), (c.1 + 1).min(h - 1));
        (y0..=y1).flat_map(move |y| (x0..=x1).map(move |x| y * w + x))
    }

    fn compute_shortest_path(&mut self) -> usize {
        let s = self.grid.index(self.start);
        let mut expansions = 0;
        while let Some((k_old, u)) = self.top() {
            let start_key = self.key(s);
            if k_old >= start_key && self.rhs[s] <= self.g[s] {
                break;
            }
            let k_new = self.key(u);
            if k_old < k_new {
                self.push(u, k_new);
                continue;
            }
            self.open.pop();
            self.queued[u] = None;
            expansions += 1;
            self.visited.push(self.grid.cell_at(u));
            let cu = self.grid.cell_at(u);
            if self.g[u] > self.rhs[u] {
                self.g[u] = self.rhs[u];
            } else {
                self.g[u] = INF;
                self.update_vertex(u);
            }
            for v in self.around(cu) {
                if v != u {
                    self.update_vertex(v);
                }
            }
        }
        expansions
    }

    /// Plans (or repairs the plan) and returns the path from the start.
    pub fn plan(&mut self) -> GridSearch {
        self.visited.clear();
        let expansions = self.compute_shortest_path();
        let mut out = GridSearch {
            expansions,
            visited: std::mem::take(&mut self.visited),
            ..GridSearch::default()
        };
        let s = self.grid.index(self.start);
        // The start itself need not be expanded: its rhs is the cost of the best path.
        if self.rhs[s].min(self.g[s]) == INF || self.grid.is_blocked(self.start) {
            return out;
        }
        // Greedy descent on c(u, v) + g(v) from the start.
        let mut cells = vec![self.start];
        let mut at = self.start;
        let mut cost = 0.0;
        while at != self.goal && cells.len() <= self.grid.len() {
            let next = self
                .grid
                .neighbours(at)
                .map(|(c, step)| (c, step, add(step_cost(step), self.g[self.grid.index(c)])))
                .min_by_key(|n| n.2);
            let Some((c, step, _)) = next.filter(|n| n.2 != INF) else {
                return out;
            };
            cost += step;
            cells.push(c);
            at = c;
        }
        if at == self.goal {
            out.cells = Some(cells);
            out.cost = cost;
        }
        out
    }

    /// Blocks `cells` (already blocked in `self.grid` by the caller or not) and marks the
    /// vertices around them for repair; the next [`DStarLite::plan`] repairs the search.
    pub fn cells_blocked(&mut self, cells: &[Cell]) {
        for &c in cells {
            for v in self.around(c) {
                self.update_vertex(v);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::baselines::astar::astar;
    use crate::geometry::Point;
    use crate::map::OccupancyMap;

    fn grid(rows: &[&str]) -> Grid {
        let (h, w) = (rows.len(), rows[0].len());
        let occupied = rows
            .iter()
            .flat_map(|r| r.chars().map(|c| c == '#'))
            .collect();
        let m =
            OccupancyMap::new(std::path::Path::new("t"), w, h, 1.0, Point::ZERO, occupied).unwrap();
        Grid::from_pixels(&m)
    }

    #[test]
    fn matches_astar_and_repairs_after_a_new_obstacle() {
        let rows = [
            "..........",
            "..######..",
            "..#....#..",
            "..#.##.#..",
            "....#.....",
            "..........",
        ];
        let g = grid(&rows);
        let (s, t) = ((0, 0), (9, 5));
        let mut d = DStarLite::new(g.clone(), s, t);
        let first = d.plan();
        let a = astar(&g, s, t);
        assert!(
            (first.cost - a.cost).abs() < 1e-9,
            "{} vs {}",
            first.cost,
            a.cost
        );
        // Block a cell on the path; the repaired plan equals A* on the new grid.
        let path = first.cells.unwrap();
        let c = path[path.len() / 2];
        let mut g2 = g.clone();
        assert!(g2.block(c));
        assert!(d.grid.block(c));
        d.cells_blocked(&[c]);
        let repaired = d.plan();
        let a2 = astar(&g2, s, t);
        assert!(
            (repaired.cost - a2.cost).abs() < 1e-9,
            "{} vs {}",
            repaired.cost,
            a2.cost
        );
        assert!(repaired.expansions < first.expansions + 1000);
        assert!(!repaired.cells.unwrap().contains(&c));
    }
}
