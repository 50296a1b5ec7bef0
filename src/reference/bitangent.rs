//! Shortest path through the corners of one approximation ([`ArcNodes`]): A* over the
//! *bitangent* visibility graph, with edges checked lazily.
//!
//! A shortest path among polygons is taut: at each bend it wraps around the corner, so its two
//! segments there touch the obstacle without entering it, i.e. a normal of each segment lies in
//! the corner's normal cone. Only such "tangent at both ends" corner pairs can be consecutive
//! on a shortest path (start and goal need no tangency), which leaves a few percent of all
//! pairs. Whether a candidate segment is actually free is the expensive part; it is decided
//! only when the search pops it (lazy A*: queue entries are edges u → v with key
//! g(u) + |uv| + |v − goal|; a popped edge is checked, and v is closed by the first valid one).
//! Each edge is checked at most once, and the result is the exact shortest path of the graph,
//! because the costs are exact Euclidean lengths and the heuristic is consistent.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use super::arcs::{ArcNodes, Normal, Side, from_total_key, total_key};
use super::pixel_cspace::{Blocker, PixelObstacles};
use crate::baselines::Budget;
use crate::geometry::Point;

/// Takes one segment check off `left` (the work a search may still do); `Err` when none is
/// left.
fn take_check(left: &mut Budget) -> Result<(), Exhausted> {
    left.checks = left.checks.checked_sub(1).ok_or(Exhausted)?;
    Ok(())
}

/// Takes `n` queued edges off `left` (all that is left when that is fewer, then `Err`).
fn take_queued(left: &mut Budget, n: usize) -> Result<(), Exhausted> {
    let rest = left.queued.checked_sub(n);
    left.queued = rest.unwrap_or(0);
    rest.map(|_| ()).ok_or(Exhausted)
}

/// A search stopped because the work it was left ran out.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Exhausted;

/// A path of the graph and its length.
#[derive(Debug, Clone, PartialEq)]
pub struct GraphPath {
    pub points: Vec<Point>,
    pub length: f64,
    /// Candidate edges whose segment was checked (a measure of the work done).
    pub checked_edges: usize,
}

/// A queued candidate edge parent → node of a lazy A* (also the configuration-space
/// optimum's, `baselines::visibility_graph`). The key and g are kept as their
/// [`total_key`]s, so that the heap compares integers; the order is `total_cmp`'s.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Entry {
    key_rank: i64,
    g_rank: i64,
    pub(crate) node: usize,
    pub(crate) parent: usize,
}

impl Entry {
    pub(crate) fn new(key: f64, g: f64, node: usize, parent: usize) -> Self {
        Self {
            key_rank: total_key(key),
            g_rank: total_key(g),
            node,
            parent,
        }
    }

    /// The path length to `node` through `parent`.
    pub(crate) fn g(&self) -> f64 {
        from_total_key(self.g_rank)
    }
}

impl PartialEq for Entry {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}
impl Eq for Entry {}
impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Entry {
    /// Smallest key first (`BinaryHeap` is a max-heap), ties by larger g (deeper first).
    fn cmp(&self, other: &Self) -> Ordering {
        other
            .key_rank
            .cmp(&self.key_rank)
            .then(self.g_rank.cmp(&other.g_rank))
            .then(other.node.cmp(&self.node))
    }
}

const NONE: usize = usize::MAX;

/// Blockers kept per corner, at most (the most recent replace the oldest).
const BLOCKERS_PER_NODE: usize = 8;

/// The obstacles that blocked a search's segments, kept per end corner: a candidate segment
/// is first tested against those of its two ends ([`PixelObstacles::blocks`], a few
/// distances), and walked only when none blocks it. The lazy search pops many long
/// candidates from one corner into the same clutter (on a noisy map, 93 % of its checks were
/// blocked, 67 m long on average), and the first obstacle near that corner blocks most of
/// them; the verdicts are those of [`PixelObstacles::segment_clear`].
#[derive(Default)]
struct Blockers {
    by_node: hashbrown::HashMap<usize, (Vec<Blocker>, usize)>,
}

impl Blockers {
    fn segment_clear(
        &mut self,
        obstacles: &PixelObstacles,
        u: usize,
        v: usize,
        pos: impl Fn(usize) -> Point,
        nodes: &ArcNodes,
    ) -> bool {
        let (a, b) = (pos(u), pos(v));
        let known = |k: usize| self.by_node.get(&k).map_or(&[][..], |(list, _)| &list[..]);
        if known(u)
            .iter()
            .chain(known(v))
            .any(|blocker| obstacles.blocks(blocker, a, b, nodes.accept))
        {
            return false;
        }
        match obstacles.segment_blocker(a, b, nodes.accept, nodes.wall) {
            Ok(()) => true,
            Err(None) => false,
            Err(Some(blocker)) => {
                for k in [u, v] {
                    let (list, next) = self.by_node.entry(k).or_default();
                    if list.len() < BLOCKERS_PER_NODE {
                        list.push(blocker);
                    } else {
                        list[*next] = blocker;
                        *next = (*next + 1) % BLOCKERS_PER_NODE;
                    }
                }
                false
            }
        }
    }
}

/// The shortest path from `start` to `goal` whose bends are corners of `nodes` and whose
/// segments keep `nodes.accept` from the pixel squares and `nodes.wall` from the wall; `None`
/// when the graph does not connect them. Start and goal are taken as given (the caller
/// checks their clearance).
pub fn shortest_path(
    obstacles: &PixelObstacles,
    nodes: &ArcNodes,
    start: Point,
    goal: Point,
) -> Option<GraphPath> {
    let mut unlimited = Budget::UNLIMITED;
    search(obstacles, nodes, start, goal, None, &mut unlimited).unwrap_or(None)
}

/// [`shortest_path`] with at most the work `left` (what it does is taken off): `Err` when
/// that runs out first.
pub fn shortest_path_within(
    obstacles: &PixelObstacles,
    nodes: &ArcNodes,
    start: Point,
    goal: Point,
    left: &mut Budget,
) -> Result<Option<GraphPath>, Exhausted> {
    search(obstacles, nodes, start, goal, None, left)
}

/// [`shortest_path`] with bends only at the points `subset` (`mask[k]` true exactly for the
/// `k` in it): a path of the restricted graph, so an upper bound when `nodes` is enclosing.
pub fn shortest_path_among(
    obstacles: &PixelObstacles,
    nodes: &ArcNodes,
    start: Point,
    goal: Point,
    subset: &[usize],
    mask: &[bool],
) -> Option<GraphPath> {
    debug_assert_eq!(mask.len(), nodes.len());
    let mut unlimited = Budget::UNLIMITED;
    search(
        obstacles,
        nodes,
        start,
        goal,
        Some((subset, mask)),
        &mut unlimited,
    )
    .unwrap_or(None)
}

fn search(
    obstacles: &PixelObstacles,
    nodes: &ArcNodes,
    start: Point,
    goal: Point,
    subset: Option<(&[usize], &[bool])>,
    left: &mut Budget,
) -> Result<Option<GraphPath>, Exhausted> {
    let n = nodes.len();
    let (s, t) = (n, n + 1);
    let pos = |k: usize| -> Point {
        match k {
            k if k == s => start,
            k if k == t => goal,
            k => nodes.points[k],
        }
    };
    let mut closed_g = vec![f64::NAN; n + 2];
    let mut parent = vec![NONE; n + 2];
    let mut heap = BinaryHeap::new();
    heap.push(Entry::new(start.distance(goal), 0.0, s, NONE));
    // A subset is searched with wedge indexes of its own.
    let mut local = subset.map(|(list, _)| nodes.index_of(list));
    let taut = nodes.side == Side::Enclosing;
    let mut checked = 0usize;
    let mut blockers = Blockers::default();
    while let Some(e) = heap.pop() {
        if !closed_g[e.node].is_nan() {
            continue;
        }
        if e.parent != NONE {
            checked += 1;
            take_check(left)?;
            if !blockers.segment_clear(obstacles, e.parent, e.node, pos, nodes) {
                continue;
            }
        }
        closed_g[e.node] = e.g();
        parent[e.node] = e.parent;
        if e.node == t {
            let mut points = vec![goal];
            let mut k = t;
            while parent[k] != NONE {
                k = parent[k];
                points.push(pos(k));
            }
            points.reverse();
            let length = points.windows(2).map(|w| w[0].distance(w[1])).sum();
            return Ok(Some(GraphPath {
                points,
                length,
                checked_edges: checked,
            }));
        }
        let u = e.node;
        let p = pos(u);
        // Upper side: only taut continuations (the turn at u goes round u's obstacle, whose
        // outward normal `out` then points to the outside of the turn). Pruning edges only
        // removes paths, and every path left is checked, so the result stays collision-free.
        let taut = (taut && u < n).then(|| {
            let (c0, c1) = nodes.cone(u);
            (p - pos(e.parent), c0 + c1)
        });
        let mut queued = 0usize;
        let mut push = |v: usize, q: Point| {
            if let Some((d_in, out)) = taut {
                let d_out = q - p;
                let turn = d_in.perp_dot(d_out);
                if turn * d_out.perp_dot(out) > 0.0
                    && turn.abs() > 1e-9 * d_in.length() * d_out.length()
                {
                    return;
                }
            }
            let g = e.g() + p.distance(q);
            queued += 1;
            heap.push(Entry::new(g + q.distance(goal), g, v, u));
        };
        // The last bend of a taut path is tangent to the segment to the goal, like every
        // other bend (so this prunes no shortest path of either approximation).
        if closed_g[t].is_nan() && (u == s || nodes.tangent(u, goal - p)) {
            push(t, goal);
        }
        let mut visit = |v: usize| {
            if v == u || !closed_g[v].is_nan() || subset.is_some_and(|(_, m)| !m[v]) {
                return;
            }
            let q = nodes.points[v];
            let d = q - p;
            let normal = Normal::of(d);
            if nodes.tangent_normal(v, normal) && (u == s || nodes.tangent_normal(u, normal)) {
                push(v, q);
            }
        };
        match (u == s, &mut local) {
            (true, Some(_)) => subset.unwrap().0.iter().copied().for_each(&mut visit),
            (true, None) => (0..n).for_each(&mut visit),
            (false, Some(local)) => nodes.for_each_tangent_candidate_among(local, u, &mut visit),
            (false, None) => nodes.for_each_tangent_candidate(u, &mut visit),
        }
        take_queued(left, queued)?;
    }
    Ok(None)
}
