//! BIT* (Batch Informed Trees; Gammell, Srinivasa & Barfoot 2015): batches of samples form an
//! implicit random geometric graph that is searched in order of estimated solution cost, with
//! two queues — vertices to expand (g_T(v) + ĥ(v)) and edges to try (g_T(v) + ĉ(v, x) + ĥ(x)) —
//! so that edges are collision-checked only when they could improve the solution. Once a
//! solution of cost c_best exists, new samples are drawn in the informed ellipse {x :
//! ĝ(x) + ĥ(x) < c_best}, samples and vertices outside it are pruned, and edges between tree
//! vertices rewire the tree. Settings as OMPL's defaults: 100 samples per batch, rewire factor
//! 1.1 on the r-disc radius r = η·2·(1 + 1/d)^{1/d}·(λ(X_f̂)/ζ_d)^{1/d}·(log q / q)^{1/d}; at most
//! 10,000 samples in all. Heuristics are straight-line distances.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use kiddo::{KdTree, SquaredEuclidean};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::grid_path::Priority;
use super::sampling::{Robot, SampledPath, informed, uniform};
use crate::geometry::Point;

/// BIT*'s parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BitStarParams {
    pub batch_size: usize,
    pub rewire_factor: f64,
    pub max_samples: usize,
}

impl Default for BitStarParams {
    fn default() -> Self {
        Self {
            batch_size: 100,
            rewire_factor: 1.1,
            max_samples: super::planner::DEFAULT_MAX_SAMPLES,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum State {
    /// A sample not connected yet.
    Sample,
    /// In the tree.
    Vertex,
    /// Pruned.
    Gone,
}

struct Search {
    start: Point,
    goal: Point,
    pts: Vec<Point>,
    state: Vec<State>,
    parent: Vec<usize>,
    children: Vec<Vec<usize>>,
    g: Vec<f64>,
    /// Vertices present before the current batch (only new ones rewire).
    old: Vec<bool>,
    out: SampledPath,
}

const START: usize = 0;
const GOAL: usize = 1;
const NONE: usize = usize::MAX;

impl Search {
    fn g_hat(&self, i: usize) -> f64 {
        self.pts[i].distance(self.start)
    }
    fn h_hat(&self, i: usize) -> f64 {
        self.pts[i].distance(self.goal)
    }
    fn c_hat(&self, i: usize, j: usize) -> f64 {
        self.pts[i].distance(self.pts[j])
    }
    fn c_best(&self) -> f64 {
        self.g[GOAL]
    }

    fn add(&mut self, p: Point, state: State) -> usize {
        self.pts.push(p);
        self.state.push(state);
        self.parent.push(NONE);
        self.children.push(Vec::new());
        self.g.push(f64::INFINITY);
        self.old.push(false);
        self.pts.len() - 1
    }

    /// Sets g of `i`'s descendants from their parents (after a rewiring lowered g(i)).
    fn propagate(&mut self, i: usize) {
        let mut stack = vec![i];
        while let Some(u) = stack.pop() {
            for k in 0..self.children[u].len() {
                let c = self.children[u][k];
                self.g[c] = self.g[u] + self.c_hat(u, c);
                stack.push(c);
            }
        }
    }

    fn detach(&mut self, i: usize) {
        let p = self.parent[i];
        if p != NONE {
            self.children[p].retain(|&c| c != i);
        }
        self.parent[i] = NONE;
    }

    /// Removes samples that cannot improve the solution and vertices whose estimated cost
    /// exceeds it (their descendants that still could go back to being samples).
    fn prune(&mut self) {
        let c = self.c_best();
        if !c.is_finite() {
            return;
        }
        for i in 2..self.pts.len() {
            let f = self.g_hat(i) + self.h_hat(i);
            match self.state[i] {
                State::Sample if f >= c => self.state[i] = State::Gone,
                State::Vertex if f > c => {
                    let mut stack = vec![i];
                    self.detach(i);
                    while let Some(u) = stack.pop() {
                        stack.extend(std::mem::take(&mut self.children[u]));
                        self.parent[u] = NONE;
                        self.g[u] = f64::INFINITY;
                        let fu = self.g_hat(u) + self.h_hat(u);
                        self.state[u] = if fu < c { State::Sample } else { State::Gone };
                    }
                }
                _ => {}
            }
        }
    }

    /// The r-disc radius for `q` samples and vertices, rewire factor `eta`.
    fn radius(&self, q: usize, area: f64, eta: f64) -> f64 {
        let q = q.max(2) as f64;
        let c = self.c_best();
        let lambda = if c.is_finite() {
            let c_min = self.start.distance(self.goal);
            let ellipse =
                std::f64::consts::PI * (c / 2.0) * ((c * c - c_min * c_min).max(0.0).sqrt() / 2.0);
            ellipse.min(area)
        } else {
            area
        };
        eta * 2.0 * (1.5f64).sqrt() * (lambda / std::f64::consts::PI).sqrt() * (q.ln() / q).sqrt()
    }
}

pub fn bitstar(
    robot: &Robot,
    start: Point,
    goal: Point,
    seed: u64,
    params: &BitStarParams,
) -> SampledPath {
    let Some(area) = robot.workspace() else {
        return SampledPath::default();
    };
    if !robot.point_free(start) || !robot.point_free(goal) {
        return SampledPath::default();
    }
    if super::same_point(start, goal) {
        return SampledPath {
            points: Some(vec![start]),
            ..SampledPath::default()
        };
    }
    let c_min = start.distance(goal);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut s = Search {
        start,
        goal,
        pts: vec![],
        state: vec![],
        parent: vec![],
        children: vec![],
        g: vec![],
        old: vec![],
        out: SampledPath::default(),
    };
    s.add(start, State::Vertex);
    s.add(goal, State::Sample);
    s.g[START] = 0.0;
    let free_area = area.area();
    while s.out.samples < params.max_samples {
        // The straight line is the shortest possible path: once found, nothing can improve it,
        // and the informed ellipse has collapsed onto the segment (all its samples would share
        // a coordinate when start and goal share one, which the k-d tree cannot hold).
        if s.c_best() <= c_min * (1.0 + 1e-9) {
            break;
        }
        // A new batch: prune, sample, and queue every vertex.
        s.prune();
        let mut drawn = 0;
        let mut attempts = 0;
        while drawn < params.batch_size && attempts < params.batch_size * 100 {
            attempts += 1;
            let c = s.c_best();
            let p = if c.is_finite() {
                informed(&mut rng, start, goal, c)
            } else {
                uniform(&mut rng, &area)
            };
            if !area.contains(p) || !robot.point_free(p) {
                continue;
            }
            s.add(p, State::Sample);
            drawn += 1;
        }
        s.out.samples += drawn;
        if drawn == 0 {
            break;
        }
        let q = s.state.iter().filter(|&&x| x != State::Gone).count();
        let r = s.radius(q, free_area, params.rewire_factor);
        let r2 = r * r;
        let mut samples: KdTree<f64, 2> = KdTree::new();
        let mut vertices: KdTree<f64, 2> = KdTree::new();
        for i in 0..s.pts.len() {
            let p = [s.pts[i].x, s.pts[i].y];
            match s.state[i] {
                State::Sample => samples.add(&p, i as u64),
                State::Vertex => vertices.add(&p, i as u64),
                State::Gone => {}
            }
        }
        let mut qv: BinaryHeap<Reverse<(Priority, usize)>> = (0..s.pts.len())
            .filter(|&i| s.state[i] == State::Vertex)
            .map(|i| Reverse((Priority(s.g[i] + s.h_hat(i), 0.0), i)))
            .collect();
        let mut qe: BinaryHeap<Reverse<(Priority, usize, usize)>> = BinaryHeap::new();
        let mut expanded = vec![false; s.pts.len()];
        loop {
            let best_e = qe.peek().map_or(f64::INFINITY, |e| e.0.0.0);
            // Expand vertices while the best vertex could beat the best edge.
            while let Some(&Reverse((kv, v))) = qv.peek() {
                if kv.0 > best_e {
                    break;
                }
                qv.pop();
                if expanded[v] || s.state[v] != State::Vertex {
                    continue;
                }
                expanded[v] = true;
                let c = s.c_best();
                let pv = [s.pts[v].x, s.pts[v].y];
                for n in samples.within_unsorted::<SquaredEuclidean>(&pv, r2) {
                    let x = n.item as usize;
                    if s.state[x] == State::Sample && s.g_hat(v) + s.c_hat(v, x) + s.h_hat(x) < c {
                        let key = s.g[v] + s.c_hat(v, x) + s.h_hat(x);
                        qe.push(Reverse((Priority(key, 0.0), v, x)));
                    }
                }
                if !s.old[v] {
                    for n in vertices.within_unsorted::<SquaredEuclidean>(&pv, r2) {
                        let w = n.item as usize;
                        if w == v || s.parent[v] == w || s.parent[w] == v {
                            continue;
                        }
                        if s.g_hat(v) + s.c_hat(v, w) + s.h_hat(w) < c
                            && s.g[v] + s.c_hat(v, w) < s.g[w]
                        {
                            let key = s.g[v] + s.c_hat(v, w) + s.h_hat(w);
                            qe.push(Reverse((Priority(key, 0.0), v, w)));
                        }
                    }
                }
            }
            let Some(Reverse((_, v, x))) = qe.pop() else {
                break;
            };
            let c = s.c_best();
            let est = s.g[v] + s.c_hat(v, x) + s.h_hat(x);
            if est >= c {
                // No queued edge can improve the solution: the batch is done.
                break;
            }
            if s.g[v] + s.c_hat(v, x) >= s.g[x] {
                continue;
            }
            s.out.edge_checks += 1;
            if !robot.segment_free(s.pts[v], s.pts[x]) {
                continue;
            }
            let cost = s.c_hat(v, x);
            if s.g_hat(v) + cost + s.h_hat(x) >= c || s.g[v] + cost >= s.g[x] {
                continue;
            }
            if s.state[x] == State::Vertex {
                s.detach(x);
            } else {
                s.state[x] = State::Vertex;
                samples.remove(&[s.pts[x].x, s.pts[x].y], x as u64);
                vertices.add(&[s.pts[x].x, s.pts[x].y], x as u64);
            }
            s.parent[x] = v;
            s.children[v].push(x);
            s.g[x] = s.g[v] + cost;
            s.propagate(x);
            expanded[x] = false;
            qv.push(Reverse((Priority(s.g[x] + s.h_hat(x), 0.0), x)));
        }
        for i in 0..s.pts.len() {
            if s.state[i] == State::Vertex {
                s.old[i] = true;
            }
        }
    }
    let mut out = std::mem::take(&mut s.out);
    out.tree = (0..s.pts.len())
        .filter(|&i| s.state[i] == State::Vertex && s.parent[i] != NONE)
        .map(|i| (s.pts[s.parent[i]], s.pts[i]))
        .collect();
    if s.g[GOAL].is_finite() {
        let mut path = vec![];
        let mut at = GOAL;
        while at != NONE {
            path.push(s.pts[at]);
            at = s.parent[at];
        }
        path.reverse();
        out.length = s.g[GOAL];
        out.points = Some(path);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::{LoadOptions, Scenario};

    fn map_s1() -> crate::map::OccupancyMap {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/generated/map_s1.png");
        Scenario::for_map(&path)
            .load_map(&LoadOptions {
                resolution: Some(0.1),
                ..LoadOptions::default()
            })
            .unwrap()
    }

    #[test]
    fn start_and_goal_on_one_axis_line_of_sight() {
        // Issue 15: kiddo panicked "Too many items with the same position on one axis".
        let map = map_s1();
        let robot = Robot { map: &map, r: 0.5 };
        let params = BitStarParams::default();
        for (a, b) in [
            (Point::new(5.05, 3.05), Point::new(30.05, 3.05)),
            (Point::new(3.05, 10.05), Point::new(3.05, 30.05)),
        ] {
            assert!(robot.segment_free(a, b));
            let out = bitstar(&robot, a, b, 7, &params);
            let path = out.points.expect("found");
            assert_eq!(path, vec![a, b]);
            assert_eq!(out.length, a.distance(b));
            // Deterministic.
            assert_eq!(bitstar(&robot, a, b, 7, &params).length, out.length);
        }
    }

    #[test]
    fn start_equal_to_goal_is_a_one_point_path() {
        let map = map_s1();
        let robot = Robot { map: &map, r: 0.5 };
        let a = Point::new(5.05, 3.05);
        for b in [a, a + Point::new(5e-8, 0.0)] {
            let out = bitstar(&robot, a, b, 1, &BitStarParams::default());
            assert_eq!(out.points, Some(vec![a]));
            assert_eq!(out.length, 0.0);
        }
    }
}
