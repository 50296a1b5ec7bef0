//! Corridors in distinct homotopy classes: the shortest midpoint route of each of the k
//! shortest classes, so that the optimiser's K corridors go around obstacles in K different
//! ways instead of being K near-copies of the Dijkstra route (Yen's k shortest routes on the
//! midpoint graph mostly differ by a line or two).
//!
//! The class of a route is its *crossing signature*: a vertical ray runs upwards from one point
//! inside each obstacle, and the signature counts, per ray, the route's crossings from left to
//! right minus those from right to left. Two routes between the same points with the same
//! signature are homologous in the plane minus those points — the h-signature of Bhattacharya,
//! Likhachev & Kumar (2012, "Topological constraints in search-based robot path planning"),
//! which tells shortest paths around point-like obstacles apart. The search is Dijkstra's on
//! the midpoint graph augmented with the signature: a state is (node, signature), and the
//! first k states that reach the goal are the k shortest classes (within the limits of
//! [`homotopy_routes`]).
//!
//! On noisy maps (thousands of speckles) a signature has an entry for most obstacles below the
//! route, so the search carries it as a 64-bit sum of one random key per ray and crossing
//! direction (a homomorphism of the signature group, as Zobrist hashing is of positions; two
//! classes merge only on a 2⁻⁶⁴ collision, which can hide a class but never make a wrong
//! route), and runs as A* towards the goal (the straight distance is a lower bound), so it
//! expands only the states that can still be among the k shortest.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use super::{Corridor, Node, QueryGraph, RouteError, proper_corridor_in};
use crate::geometry::{Point, interior_point};
use crate::maklink::EndCells;
use crate::maklink::Maklink;

/// A crossing signature: (ray, net crossings) for the rays crossed a non-zero net number of
/// times, sorted by ray.
type Signature = Vec<(u32, i32)>;

/// Most search states expanded before giving up on finding more classes; the Dijkstra route
/// is then searched for alone.
const MAX_STATES: usize = 200_000;
/// Search states expanded per Maklink line, at most, before giving up on more classes (so the
/// search stays a few times a plain shortest-path search on large maps).
const STATES_PER_LINE: usize = 4;
/// Classes whose midpoint route is longer than this many times the Dijkstra route's are not
/// searched for (on maps with few classes the search would otherwise wind around every
/// free-standing obstacle again and again before giving up).
const MAX_STRETCH: f64 = 3.0;

/// Representative points of the obstacles around which routes can wind: one inside each hole
/// of `free` and inside each of the `added` obstacles, sorted by x. The rays of the crossing
/// signature start at them; [`Maklink::winding_points`] keeps them, computed once per model.
pub fn winding_points(
    free: &[crate::geometry::Polygon],
    added: &[crate::geometry::Polygon],
) -> Vec<Point> {
    let mut reps: Vec<Point> = free
        .iter()
        .flat_map(|f| f.holes.iter())
        .chain(added.iter().map(|p| &p.exterior))
        .filter_map(|ring| interior_point(ring))
        .collect();
    reps.sort_by(|a, b| a.x.total_cmp(&b.x));
    reps
}

/// Calls `cross(k, dir)` for each ray above `reps` (sorted by x) that segment p → q crosses,
/// `dir` = +1 left to right, −1 right to left. The half-open rule (x in (min, max]) counts a
/// crossing at a shared vertex once.
fn crossings(reps: &[Point], p: Point, q: Point, mut cross: impl FnMut(usize, i32)) {
    let (lo, hi, dir) = if p.x < q.x {
        (p.x, q.x, 1)
    } else {
        (q.x, p.x, -1)
    };
    if lo == hi {
        return;
    }
    let first = reps.partition_point(|r| r.x <= lo);
    for (k, r) in reps.iter().enumerate().skip(first) {
        if r.x > hi {
            break;
        }
        let y = p.y + (q.y - p.y) * (r.x - p.x) / (q.x - p.x);
        if y >= r.y {
            cross(k, dir);
        }
    }
}

/// Adds segment p → q's crossings of the rays above `reps` to `sig`.
fn add_crossings(reps: &[Point], p: Point, q: Point, sig: &mut Signature) {
    crossings(reps, p, q, |k, dir| {
        match sig.binary_search_by_key(&(k as u32), |e| e.0) {
            Ok(i) => {
                sig[i].1 += dir;
                if sig[i].1 == 0 {
                    sig.remove(i);
                }
            }
            Err(i) => sig.insert(i, (k as u32, dir)),
        }
    });
}

/// The random key of ray `k` (splitmix64 of its index: fixed, so runs are deterministic).
fn ray_key(k: usize) -> u64 {
    let mut z = (k as u64)
        .wrapping_add(1)
        .wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Adds segment p → q's crossings of the rays above `reps` to the hashed signature `sig`:
/// Σ (net crossings of ray k) · key(k), wrapping.
fn add_hashed_crossings(reps: &[Point], keys: &[u64], p: Point, q: Point, sig: &mut u64) {
    crossings(reps, p, q, |k, dir| {
        *sig = if dir > 0 {
            sig.wrapping_add(keys[k])
        } else {
            sig.wrapping_sub(keys[k])
        };
    });
}

/// The crossing signature of a polyline.
pub fn signature(maklink: &Maklink, points: &[Point]) -> Vec<(u32, i32)> {
    let reps = &maklink.winding_points;
    let mut sig = Signature::new();
    for w in points.windows(2) {
        add_crossings(reps, w[0], w[1], &mut sig);
    }
    sig
}

/// Up to `k` corridors from `start` to `goal`, each the shortest midpoint route of its
/// homotopy class, shortest first (the first is the Dijkstra route's class). Fewer when the
/// free space has fewer classes within the search limits: routes at most 3 × the Dijkstra
/// route's length, and at most 2k + 2 classes expanded per node (the shortest arrivals), so
/// that maps with many free-standing obstacles do not make the search explode.
///
/// ```
/// use gullpath::approx::{InflateParams, inflate};
/// use gullpath::geometry::{Point, Polygon, Rect};
/// use gullpath::maklink::decompose;
/// use gullpath::route::homotopy_routes;
/// let room = Rect::new(Point::ZERO, Point::new(10.0, 6.0));
/// let square = Polygon::new(Rect::new(Point::new(4.0, 2.0), Point::new(6.0, 4.0)).ring(), vec![]);
/// let m = decompose(&inflate(&[square], room, &InflateParams::new(0.3)).unwrap()).unwrap();
/// let routes = homotopy_routes(&m, Point::new(1.0, 3.0), Point::new(9.0, 3.0), 4).unwrap();
/// // Above or below the square: two homotopy classes (more only with loops around it).
/// assert!(routes.len() >= 2);
/// assert!(routes[0].length <= routes[1].length);
/// assert_eq!(routes[0].waypoints.first(), Some(&Point::new(1.0, 3.0)));
/// ```
pub fn homotopy_routes(
    maklink: &Maklink,
    start: Point,
    goal: Point,
    k: usize,
) -> Result<Vec<Corridor>, RouteError> {
    homotopy_routes_in(maklink, &maklink.end_cells(start, goal), k)
}

/// [`homotopy_routes`] with the query's end cells looked up already
/// ([`Maklink::end_cells`]).
pub fn homotopy_routes_in(
    maklink: &Maklink,
    ends: &EndCells,
    k: usize,
) -> Result<Vec<Corridor>, RouteError> {
    let g = QueryGraph::new(maklink, ends)?;
    let to_goal = DistancesToGoal::new(&g);
    let Some(first) = to_goal.route(&g) else {
        // Not connected at all.
        return Ok(Vec::new());
    };
    let reps = &maklink.winding_points;
    let keys: Vec<u64> = (0..reps.len()).map(ray_key).collect();
    let mut states: Vec<(Node, u64, Option<usize>)> = vec![(Node::Start, 0, None)];
    let mut dist: Vec<u64> = vec![0];
    let mut index: hashbrown::HashMap<(Node, u64), usize> = hashbrown::HashMap::new();
    index.insert((Node::Start, 0), 0);
    let mut heap = BinaryHeap::from([Reverse((to_goal.of(Node::Start), 0usize))]);
    let mut out: Vec<Corridor> = Vec::with_capacity(k);
    let mut expanded = 0;
    let limit = (to_goal.of(Node::Start) as f64 * MAX_STRETCH) as u64;
    let budget = MAX_STATES.min(STATES_PER_LINE * maklink.lines.len() + 10_000);
    let per_node = 2 * k + 2;
    let mut popped = vec![0usize; maklink.lines.len() + 2];
    while let Some(Reverse((f, s))) = heap.pop() {
        let (node, sig, _) = states[s];
        let d = dist[s];
        if f > d + to_goal.of(node) {
            continue;
        }
        if f > limit {
            break;
        }
        if node == Node::Goal {
            let mut nodes = vec![node];
            let mut at = states[s].2;
            while let Some(p) = at {
                nodes.push(states[p].0);
                at = states[p].2;
            }
            nodes.reverse();
            let c = g.corridor(&nodes);
            let c = proper_corridor_in(maklink, &c, ends).unwrap_or(c);
            if !out.iter().any(|o| o.lines == c.lines) {
                out.push(c);
            }
            if out.len() >= k {
                break;
            }
            continue;
        }
        // At most a few classes per node are expanded: its shortest arrivals.
        let slot = slot(node);
        if popped[slot] >= per_node {
            continue;
        }
        popped[slot] += 1;
        expanded += 1;
        if expanded > budget {
            break;
        }
        let from = g.position(node);
        g.for_each_successor(node, |next, cost| {
            let rest = to_goal.of(next);
            if rest == u64::MAX {
                return;
            }
            let mut next_sig = sig;
            add_hashed_crossings(reps, &keys, from, g.position(next), &mut next_sig);
            let nd = d + cost;
            match index.entry((next, next_sig)) {
                hashbrown::hash_map::Entry::Occupied(e) => {
                    let t = *e.get();
                    if nd < dist[t] {
                        dist[t] = nd;
                        states[t].2 = Some(s);
                        heap.push(Reverse((nd + rest, t)));
                    }
                }
                hashbrown::hash_map::Entry::Vacant(e) => {
                    let t = states.len();
                    e.insert(t);
                    states.push((next, next_sig, Some(s)));
                    dist.push(nd);
                    heap.push(Reverse((nd + rest, t)));
                }
            }
        });
    }
    // The search finds the Dijkstra route's class first; when its budget ran out before
    // that, the route is the one the distances to the goal give.
    if out.is_empty() {
        out.push(proper_corridor_in(maklink, &first, ends).unwrap_or(first));
    }
    out.sort_by(|a, b| a.length.total_cmp(&b.length));
    Ok(out)
}

/// The index of a node in per-node arrays: S, T, then the lines (the order of [`Node`]).
fn slot(n: Node) -> usize {
    match n {
        Node::Start => 0,
        Node::Goal => 1,
        Node::Line(i) => i + 2,
    }
}

/// The node of a slot ([`slot`]'s inverse).
fn node(k: usize) -> Node {
    match k {
        0 => Node::Start,
        1 => Node::Goal,
        _ => Node::Line(k - 2),
    }
}

/// Every node's shortest distance to the goal on the midpoint graph (Dijkstra's from T over
/// the reversed edges, in the costs' nanometres; `u64::MAX` when T cannot be reached), and
/// its next node on that route. It is the exact lower bound of the class search (A*): the
/// search then expands only states that can still be among the k shortest, and never one
/// that cannot reach T.
struct DistancesToGoal {
    dist: Vec<u64>,
    next: Vec<Option<Node>>,
}

impl DistancesToGoal {
    fn new(g: &QueryGraph) -> Self {
        let n = g.maklink.lines.len() + 2;
        let mut dist = vec![u64::MAX; n];
        let mut next: Vec<Option<Node>> = vec![None; n];
        let mut starts = vec![false; n];
        for &i in &g.start_lines {
            starts[slot(Node::Line(i))] = true;
        }
        let mut goal_lines: Vec<usize> =
            g.goal_lines.iter().map(|&i| slot(Node::Line(i))).collect();
        goal_lines.sort_unstable();
        // Every node's position by slot, so the relaxations read 16 bytes a node.
        let at: Vec<Point> = (0..n).map(|k| g.position(node(k))).collect();
        const START: usize = 0;
        const GOAL: usize = 1;
        dist[GOAL] = 0;
        // Slots order as nodes do (S, T, lines by number), so the pops come in the same order
        // as a heap of (distance, node) would give them.
        let mut heap = BinaryHeap::from([Reverse((0u64, GOAL as u32))]);
        while let Some(Reverse((d, k))) = heap.pop() {
            let k = k as usize;
            if d > dist[k] {
                continue;
            }
            let here = at[k];
            let mut relax = |m: usize| {
                let nd = d + super::cost(at[m].distance(here));
                if nd < dist[m] {
                    dist[m] = nd;
                    next[m] = Some(node(k));
                    heap.push(Reverse((nd, m as u32)));
                }
            };
            // The nodes with an edge into node k.
            match k {
                GOAL => {
                    goal_lines.iter().for_each(|&m| relax(m));
                    if g.direct {
                        relax(START);
                    }
                }
                START => {}
                _ => {
                    g.adjacent(k - 2).for_each(|j| relax(j + 2));
                    if starts[k] {
                        relax(START);
                    }
                }
            }
        }
        Self { dist, next }
    }

    fn of(&self, n: Node) -> u64 {
        self.dist[slot(n)]
    }

    /// The shortest route from S (`None` when T cannot be reached).
    fn route(&self, g: &QueryGraph) -> Option<Corridor> {
        if self.of(Node::Start) == u64::MAX {
            return None;
        }
        let mut nodes = vec![Node::Start];
        while let Some(&n) = nodes.last().filter(|&&n| n != Node::Goal) {
            nodes.push(self.next[slot(n)]?);
        }
        Some(g.corridor(&nodes))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two boxes side by side in a room: from left to right, a route passes each box above or
    /// below (4 classes), and the classes are told apart by their signatures.
    fn room() -> Maklink {
        crate::maklink::fixtures::two_boxes()
    }

    #[test]
    fn two_boxes_give_four_classes_with_distinct_signatures() {
        let m = room();
        let (s, t) = (Point::new(1.0, 3.0), Point::new(9.0, 3.0));
        let routes = homotopy_routes(&m, s, t, 10).unwrap();
        let sigs: Vec<_> = routes.iter().map(|c| signature(&m, &c.waypoints)).collect();
        for (i, a) in sigs.iter().enumerate() {
            for b in &sigs[i + 1..] {
                assert_ne!(a, b, "two corridors of one class");
            }
        }
        // Without winding around a box, there are exactly four ways; with it, more, all longer.
        assert!(routes.len() >= 4, "{} classes", routes.len());
        let simple = |sig: &Vec<(u32, i32)>| sig.iter().all(|&(_, n)| n == 1);
        assert!(sigs[..4].iter().all(simple), "{sigs:?}");
        assert!(routes.windows(2).all(|w| w[0].length <= w[1].length + 1e-9));
        // The first is the Dijkstra route.
        let dijkstra = super::super::shortest_route(&m, s, t).unwrap().unwrap();
        assert!((routes[0].length - dijkstra.length).abs() < 1e-9);
    }

    #[test]
    fn signatures_count_net_crossings() {
        let m = room();
        let reps = &m.winding_points;
        assert_eq!(*reps, winding_points(&m.free, &m.added));
        assert_eq!(reps.len(), 2);
        // Over both boxes left to right: +1 on both rays; back again: cancelled.
        let over = [Point::new(1.0, 5.0), Point::new(9.0, 5.0)];
        assert_eq!(signature(&m, &over), vec![(0, 1), (1, 1)]);
        let there_and_back = [over[0], over[1], over[0]];
        assert!(signature(&m, &there_and_back).is_empty());
        // Below both boxes: no crossings (the rays point up).
        assert!(signature(&m, &[Point::new(1.0, 1.0), Point::new(9.0, 1.0)]).is_empty());
    }
}
