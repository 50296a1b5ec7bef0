//! Stage 4: the initial route (paper §4.1): Dijkstra's shortest path from S to T over the
//! midpoints of the free Maklink lines, as a [`Corridor`] — the lines crossed in order, and the
//! waypoints on them — plus alternative corridors for the optimizer: the shortest route of
//! each of the k shortest homotopy classes ([`homotopy`], used by the pipeline), or Yen's k
//! shortest routes (which mostly differ from the Dijkstra route by a line or two).
//!
//! Costs are Euclidean lengths counted in whole nanometres, so path costs are exact integers
//! (the graph algorithms need a totally ordered cost) while lengths stay far below 1 nm off.

use std::collections::HashSet;

pub mod homotopy;
pub use homotopy::homotopy_routes;

use crate::geometry::Point;
use crate::maklink::{EndCells, Maklink};

/// A node of the route graph.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Node {
    Start,
    Goal,
    /// The midpoint of free Maklink line i.
    Line(usize),
}

/// A route through the free space: S, the midpoints W1..Wd of the lines L1..Ld it crosses, T.
#[derive(Debug, Clone, PartialEq)]
pub struct Corridor {
    /// Indices of the lines L1..Ld, in order.
    pub lines: Vec<usize>,
    /// W0 = S, W1..Wd (midpoints), Wd+1 = T.
    pub waypoints: Vec<Point>,
    /// Length of the waypoint polyline, m.
    pub length: f64,
}

/// Why no route could be asked for.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RouteError {
    #[error(
        "{what} ({x}, {y}) is not in the free space of the configuration space (inside an inflated obstacle polygon or outside the workspace)"
    )]
    NotFree { what: &'static str, x: f64, y: f64 },
}

/// Yen's routes asked for per corridor wanted (duplicates after [`proper_corridor`] are dropped).
const YEN_CANDIDATES_PER_CORRIDOR: usize = 4;

/// A length as a route cost: whole nanometres, rounded half away from zero.
fn cost(d: f64) -> u64 {
    // `(d * 1e9).round() as u64` to the bit, without the libm call `round` is on baseline
    // x86-64: below 2⁵³ the truncation and the remainder are exact, above it x is whole.
    let x = d * 1e9;
    let whole = x as u64;
    if x - whole as f64 >= 0.5 {
        whole.saturating_add(1)
    } else {
        whole
    }
}

/// The graph of one query: line adjacency plus the lines S and T see.
struct QueryGraph<'a> {
    maklink: &'a Maklink,
    start: Point,
    goal: Point,
    start_lines: Vec<usize>,
    goal_lines: HashSet<usize>,
    direct: bool,
}

impl<'a> QueryGraph<'a> {
    fn new(maklink: &'a Maklink, ends: &EndCells) -> Result<Self, RouteError> {
        let (start, goal) = (ends.start(), ends.goal());
        let s_cells = ends.at(maklink, start);
        let t_cells = ends.at(maklink, goal);
        for (cells, what, p) in [(&s_cells, "start", start), (&t_cells, "goal", goal)] {
            if cells.is_empty() {
                return Err(RouteError::NotFree {
                    what,
                    x: p.x,
                    y: p.y,
                });
            }
        }
        let lines_of = |cells: &[usize]| -> Vec<usize> {
            let mut v: Vec<usize> = cells
                .iter()
                .flat_map(|&c| maklink.cells.get(c).lines())
                .collect();
            v.sort_unstable();
            v.dedup();
            v
        };
        let direct = s_cells.iter().any(|c| t_cells.contains(c));
        Ok(Self {
            maklink,
            start,
            goal,
            start_lines: lines_of(&s_cells),
            goal_lines: lines_of(&t_cells).into_iter().collect(),
            direct,
        })
    }

    /// The lines adjacent to line `i`.
    fn adjacent(&self, i: usize) -> impl ExactSizeIterator<Item = usize> + 'a {
        self.maklink.adjacency.of(i)
    }

    fn position(&self, n: Node) -> Point {
        match n {
            Node::Start => self.start,
            Node::Goal => self.goal,
            Node::Line(i) => self.maklink.lines[i].midpoint(),
        }
    }

    fn successors(&self, n: &Node) -> Vec<(Node, u64)> {
        let mut out = Vec::new();
        self.for_each_successor(*n, |m, c| out.push((m, c)));
        out
    }

    /// Calls `f(next, cost)` for each successor of `n`: the lines of its cell (or of the
    /// start's cells), then T where T is in reach; a node listed twice in a row counts once.
    /// Without collecting them, for the class search's many expansions.
    fn for_each_successor(&self, n: Node, mut f: impl FnMut(Node, u64)) {
        let from = self.position(n);
        let mut last = None;
        let mut emit = |m: Node| {
            if last != Some(m) {
                last = Some(m);
                f(m, cost(from.distance(self.position(m))));
            }
        };
        match n {
            Node::Start => {
                self.start_lines.iter().for_each(|&i| emit(Node::Line(i)));
                if self.direct {
                    emit(Node::Goal);
                }
            }
            Node::Line(i) => {
                self.adjacent(i).for_each(|j| emit(Node::Line(j)));
                if self.goal_lines.contains(&i) {
                    emit(Node::Goal);
                }
            }
            Node::Goal => {}
        }
    }

    fn corridor(&self, nodes: &[Node]) -> Corridor {
        let waypoints: Vec<Point> = nodes.iter().map(|&n| self.position(n)).collect();
        let lines = nodes
            .iter()
            .filter_map(|n| match n {
                Node::Line(i) => Some(*i),
                _ => None,
            })
            .collect();
        let length = waypoints.windows(2).map(|w| w[0].distance(w[1])).sum();
        Corridor {
            lines,
            waypoints,
            length,
        }
    }
}

/// The Dijkstra route from `start` to `goal` (found by A*); `Ok(None)` when they are not
/// connected.
pub fn shortest_route(
    maklink: &Maklink,
    start: Point,
    goal: Point,
) -> Result<Option<Corridor>, RouteError> {
    let ends = maklink.end_cells(start, goal);
    let g = QueryGraph::new(maklink, &ends)?;
    // A* with the straight distance to the goal (less a nanometre for the costs' rounding) as
    // its lower bound: Dijkstra's route, expanding only what can still be on it.
    let found = pathfinding::directed::astar::astar(
        &Node::Start,
        |n| g.successors(n),
        |&n| (g.position(n).distance(goal) * 1e9).floor().max(1.0) as u64 - 1,
        |n| *n == Node::Goal,
    );
    Ok(found.map(|(nodes, _)| g.corridor(&nodes)))
}

/// Up to `k` shortest distinct corridors (Yen's loop-free routes, each made proper by
/// [`proper_corridor`], duplicates dropped), shortest first.
pub fn k_best_routes(
    maklink: &Maklink,
    start: Point,
    goal: Point,
    k: usize,
) -> Result<Vec<Corridor>, RouteError> {
    let ends = maklink.end_cells(start, goal);
    let g = QueryGraph::new(maklink, &ends)?;
    // Several of Yen's routes often make the same proper corridor: ask for more candidates.
    let found = pathfinding::directed::yen::yen(
        &Node::Start,
        |n| g.successors(n),
        |n| *n == Node::Goal,
        k.saturating_mul(YEN_CANDIDATES_PER_CORRIDOR),
    );
    let mut out: Vec<Corridor> = Vec::with_capacity(k);
    for (nodes, _) in &found {
        let c = g.corridor(nodes);
        let c = proper_corridor_in(maklink, &c, &ends).unwrap_or(c);
        if !out.iter().any(|o| o.lines == c.lines) {
            out.push(c);
        }
    }
    out.sort_by(|a, b| a.length.total_cmp(&b.length));
    out.truncate(k);
    Ok(out)
}

/// The corridor with the lines it only touches removed (entered and left from the same cell)
/// and back-and-forth crossings cancelled, so that it crosses each remaining line from one cell
/// into the other, from S's cell to T's — the shape the funnel needs. A route found by Dijkstra
/// is already proper; Yen's detours may not be. `None` if it cannot be made proper.
pub fn proper_corridor(maklink: &Maklink, corridor: &Corridor) -> Option<Corridor> {
    let start = *corridor.waypoints.first()?;
    let goal = *corridor.waypoints.last()?;
    proper_corridor_in(maklink, corridor, &maklink.end_cells(start, goal))
}

/// [`proper_corridor`] with the query's end cells looked up already.
pub(crate) fn proper_corridor_in(
    maklink: &Maklink,
    corridor: &Corridor,
    ends: &EndCells,
) -> Option<Corridor> {
    let start = *corridor.waypoints.first()?;
    let goal = *corridor.waypoints.last()?;
    let t_cells = ends.at(maklink, goal);
    let Some(&first) = corridor.lines.first() else {
        return Some(corridor.clone());
    };
    let s_cells = ends.at(maklink, start);
    let mut cell = *maklink.lines[first]
        .cells
        .iter()
        .find(|c| s_cells.contains(c))?;
    // Crossed lines with the cell each was entered from.
    let mut stack: Vec<(usize, usize)> = Vec::new();
    for &line in &corridor.lines {
        loop {
            let cells = maklink.lines[line].cells;
            if cells.contains(&cell) {
                if stack.last().is_some_and(|&(l, _)| l == line) {
                    let (_, before) = stack.pop()?;
                    cell = before;
                } else {
                    stack.push((line, cell));
                    cell = if cells[0] == cell { cells[1] } else { cells[0] };
                }
                break;
            }
            // The previous line was only touched: undo its crossing and try again.
            let (_, before) = stack.pop()?;
            cell = before;
        }
    }
    while !t_cells.contains(&cell) {
        let (_, before) = stack.pop()?;
        cell = before;
    }
    let lines: Vec<usize> = stack.iter().map(|&(l, _)| l).collect();
    let mut waypoints = Vec::with_capacity(lines.len() + 2);
    waypoints.push(start);
    waypoints.extend(lines.iter().map(|&l| maklink.lines[l].midpoint()));
    waypoints.push(goal);
    let length = waypoints.windows(2).map(|w| w[0].distance(w[1])).sum();
    Some(Corridor {
        lines,
        waypoints,
        length,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn room() -> Maklink {
        crate::maklink::fixtures::two_boxes()
    }

    #[test]
    fn costs_round_half_away_from_zero_like_round() {
        let mut x = 0x2545_f491_4f6c_dd1du64;
        let mut samples = vec![
            0.0,
            0.5e-9,
            1.5e-9,
            2.5e-9,
            1e-12,
            0.4999999999e-9,
            1e7,
            1e12,
        ];
        for _ in 0..100_000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            // Lengths from 1e-12 m to 1e6 m, and halves exactly.
            let e = (x % 19) as i32 - 12;
            samples.push((x >> 11) as f64 / (1u64 << 53) as f64 * 10f64.powi(e));
            samples.push(((x >> 40) as f64 + 0.5) * 1e-9);
        }
        for d in samples {
            assert_eq!(cost(d), (d * 1e9).round() as u64, "{d:e}");
        }
        assert_eq!(cost(f64::NAN), 0);
        assert_eq!(cost(f64::INFINITY), u64::MAX);
    }

    #[test]
    fn route_crosses_lines_between_start_and_goal() {
        let m = room();
        let c = shortest_route(&m, Point::new(1.0, 3.0), Point::new(9.0, 3.0))
            .unwrap()
            .expect("connected");
        assert_eq!(c.waypoints.first(), Some(&Point::new(1.0, 3.0)));
        assert_eq!(c.waypoints.last(), Some(&Point::new(9.0, 3.0)));
        assert_eq!(c.waypoints.len(), c.lines.len() + 2);
        assert!(c.length >= 8.0);
    }

    #[test]
    fn same_cell_is_a_straight_route_and_k_best_are_sorted() {
        let m = room();
        let c = shortest_route(&m, Point::new(0.5, 0.5), Point::new(0.5, 5.5))
            .unwrap()
            .unwrap();
        assert!(c.lines.is_empty());
        assert!((c.length - 5.0).abs() < 1e-12);
        let k = k_best_routes(&m, Point::new(1.0, 3.0), Point::new(9.0, 3.0), 4).unwrap();
        assert!(k.len() >= 2);
        assert!(k.windows(2).all(|w| w[0].length <= w[1].length + 1e-9));
    }

    #[test]
    fn points_in_obstacles_are_refused() {
        let m = room();
        let e = shortest_route(&m, Point::new(3.0, 3.0), Point::new(9.0, 3.0)).unwrap_err();
        assert!(e.to_string().contains("start (3, 3)"), "{e}");
    }
}
