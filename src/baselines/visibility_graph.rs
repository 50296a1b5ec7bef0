//! The global reference: the exact Euclidean shortest path through the free space of the
//! configuration space (visibility graph + A*). Every other planner's length is compared
//! against it; a path shorter than it on the same obstacles would have to cut an obstacle.
//!
//! Shortest paths among polygons bend only at obstacle corners that are reflex for the free
//! space (Lozano-Pérez & Wesley 1979), so those corners, S and T are the nodes. Two nodes see
//! each other when the segment between them leaves each corner into free space, crosses no
//! boundary edge, and passes any corner it touches on the free side; edges come from a
//! [`crate::geometry::SegmentGrid`] walked along the segment.

use std::collections::BinaryHeap;

use crate::geometry::{FreeSpaceIndex, Point, Polygon, Rect, cross};
use crate::reference::bitangent::Entry;

/// The shortest path and its length.
#[derive(Debug, Clone, PartialEq)]
pub struct ShortestPath {
    pub points: Vec<Point>,
    pub length: f64,
}

/// The visibility graph of a free space: its [`FreeSpaceIndex`] with the reflex corners as
/// nodes.
pub struct VisibilityGraph {
    index: FreeSpaceIndex,
}

impl VisibilityGraph {
    /// Indexes the free space (polygons with holes, the free region on the left of each ring).
    pub fn new(free: &[Polygon], area: &Rect) -> Self {
        Self {
            index: FreeSpaceIndex::new(free, area),
        }
    }

    /// Whether the segment a → b stays in the closed free space.
    pub fn segment_is_free(&self, a: Point, b: Point) -> bool {
        self.index.segment_is_free(a, b)
    }

    /// The shortest path from `start` to `goal` (both in the free space), or `None` when they
    /// are not connected.
    pub fn shortest_path(&self, start: Point, goal: Point) -> Option<ShortestPath> {
        self.shortest_path_within(start, goal, &Budget::UNLIMITED)
            .ok()
            .flatten()
    }

    /// [`Self::shortest_path`], giving up once `budget` is spent: `Err` then says how far it
    /// got. A shortest path among polygons is taut, so each of its segments is tangent to the
    /// obstacle at both its corner ends (the two boundary edges at a corner lie on one side of
    /// the segment's line); only such *bitangent* candidates are queued (a few per cent of
    /// all pairs), and a candidate's visibility, the expensive part, is checked only when the
    /// search pops it (lazy A*: key g(u) + |uv| + |v − goal|, consistent, so the first valid
    /// edge that reaches a node is its shortest).
    pub fn shortest_path_within(
        &self,
        start: Point,
        goal: Point,
        budget: &Budget,
    ) -> Result<Option<ShortestPath>, BudgetSpent> {
        if super::same_point(start, goal) {
            return Ok(Some(ShortestPath {
                points: vec![start],
                length: 0.0,
            }));
        }
        // Nodes: 0 = start, 1 = goal, 2 + k = reflex corner k.
        let reflex = self.index.reflex();
        let n = reflex.len() + 2;
        let pos = |v: usize| match v {
            0 => (start, None),
            1 => (goal, None),
            _ => {
                let c = reflex[v - 2] as usize;
                (self.index.corner(c).p, Some(c))
            }
        };
        // Whether the line through node v along d is tangent there (always at start and goal).
        let tangent = |v: usize, d: Point| {
            v < 2 || {
                let c = self.index.corner(reflex[v - 2] as usize);
                let (a, b) = (cross(d, c.prev - c.p), cross(d, c.next - c.p));
                !(a > 0.0 && b < 0.0 || a < 0.0 && b > 0.0)
            }
        };
        let mut closed = vec![false; n];
        let mut parent = vec![usize::MAX; n];
        let mut heap = BinaryHeap::from([Entry::new(start.distance(goal), 0.0, 0, usize::MAX)]);
        let (mut checks, mut queued) = (0usize, 1usize);
        while let Some(e) = heap.pop() {
            if closed[e.node] {
                continue;
            }
            if e.parent != usize::MAX {
                checks += 1;
                if checks > budget.checks {
                    return Err(BudgetSpent { checks, queued });
                }
                if !self.index.visible(pos(e.parent), pos(e.node)) {
                    continue;
                }
            }
            closed[e.node] = true;
            parent[e.node] = e.parent;
            if e.node == 1 {
                let mut nodes = vec![1];
                while let Some(&v) = nodes.last().filter(|&&v| parent[v] != usize::MAX) {
                    nodes.push(parent[v]);
                }
                let points: Vec<Point> = nodes.iter().rev().map(|&v| pos(v).0).collect();
                let length = points.windows(2).map(|w| w[0].distance(w[1])).sum();
                return Ok(Some(ShortestPath { points, length }));
            }
            let from = pos(e.node).0;
            for (m, _) in closed.iter().enumerate().skip(1).filter(|(_, c)| !**c) {
                let to = pos(m).0;
                let d = to - from;
                if !(tangent(e.node, d) && tangent(m, d)) {
                    continue;
                }
                let g = e.g() + from.distance(to);
                heap.push(Entry::new(g + to.distance(goal), g, m, e.node));
                queued += 1;
            }
            if queued > budget.queued {
                return Err(BudgetSpent { checks, queued });
            }
        }
        Ok(None)
    }
}

/// The most work a search may do: segments checked for visibility, and candidate edges
/// queued (its memory, 32 bytes each).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Budget {
    pub checks: usize,
    pub queued: usize,
}

impl Budget {
    pub const UNLIMITED: Budget = Budget {
        checks: usize::MAX,
        queued: usize::MAX,
    };
}

/// A search stopped by its [`Budget`], with the work done.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error(
    "not computed: the configuration-space search gave up after {checks} visibility checks and {queued} queued edges (far more work than the plan; --reference off skips it)"
)]
pub struct BudgetSpent {
    pub checks: usize,
    pub queued: usize,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn room_with(obstacles: Vec<Vec<Point>>) -> (Vec<Polygon>, Rect) {
        let area = Rect::new(Point::ZERO, Point::new(10.0, 6.0));
        let holes = obstacles
            .into_iter()
            .map(|mut r| {
                r.reverse();
                r
            })
            .collect();
        (vec![Polygon::new(area.ring(), holes)], area)
    }

    fn square(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<Point> {
        Rect::new(Point::new(x0, y0), Point::new(x1, y1)).ring()
    }

    /// The plain visibility graph: every reflex corner a successor of every node, each edge
    /// checked when generated (what the bitangent search replaced).
    fn eager(g: &VisibilityGraph, start: Point, goal: Point) -> Option<f64> {
        let reflex = g.index.reflex();
        let pos = |v: usize| match v {
            0 => (start, None),
            1 => (goal, None),
            _ => {
                let c = reflex[v - 2] as usize;
                (g.index.corner(c).p, Some(c))
            }
        };
        let nm = |d: f64| (d * 1e9).round() as u64;
        let (_, cost) = pathfinding::directed::astar::astar(
            &0usize,
            |&v| {
                (1..reflex.len() + 2)
                    .filter(|&m| m != v && g.index.visible(pos(v), pos(m)))
                    .map(|m| (m, nm(pos(v).0.distance(pos(m).0))))
                    .collect::<Vec<_>>()
            },
            |&v| nm(pos(v).0.distance(goal)),
            |&v| v == 1,
        )?;
        Some(cost as f64 * 1e-9)
    }

    #[test]
    fn bitangent_search_matches_the_plain_visibility_graph() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        for _ in 0..40 {
            // Up to 8 disjoint random boxes, a start and a goal outside them.
            let mut boxes: Vec<Rect> = Vec::new();
            for _ in 0..rng.random_range(1..=8) {
                let (x, y) = (rng.random_range(0.5..8.5), rng.random_range(0.5..4.5));
                let b = Rect::new(
                    Point::new(x, y),
                    Point::new(
                        x + rng.random_range(0.2..1.5),
                        y + rng.random_range(0.2..1.5),
                    ),
                );
                let apart = |o: &Rect| {
                    b.max.x + 0.1 < o.min.x
                        || o.max.x + 0.1 < b.min.x
                        || b.max.y + 0.1 < o.min.y
                        || o.max.y + 0.1 < b.min.y
                };
                if b.max.x < 9.9 && b.max.y < 5.9 && boxes.iter().all(apart) {
                    boxes.push(b);
                }
            }
            let (free, area) = room_with(boxes.iter().map(Rect::ring).collect());
            let g = VisibilityGraph::new(&free, &area);
            let mut point = || loop {
                let p = Point::new(rng.random_range(0.1..9.9), rng.random_range(0.1..5.9));
                if boxes.iter().all(|b| !b.contains(p)) {
                    return p;
                }
            };
            let (s, t) = (point(), point());
            let fast = g.shortest_path(s, t).map(|p| p.length);
            let plain = eager(&g, s, t);
            match (fast, plain) {
                (Some(a), Some(b)) => assert!((a - b).abs() < 1e-6, "{a} vs {b} ({s:?} → {t:?})"),
                (a, b) => assert_eq!(a.is_some(), b.is_some(), "{s:?} → {t:?}"),
            }
        }
    }

    #[test]
    fn a_search_over_its_budget_says_so() {
        let (free, area) = room_with(vec![square(4.0, 1.0, 6.0, 5.0)]);
        let g = VisibilityGraph::new(&free, &area);
        let (s, t) = (Point::new(1.0, 3.0), Point::new(9.0, 3.0));
        let tight = Budget {
            checks: 1,
            queued: usize::MAX,
        };
        let spent = g.shortest_path_within(s, t, &tight).unwrap_err();
        assert!(spent.to_string().contains("gave up"), "{spent}");
        assert!(
            g.shortest_path_within(s, t, &Budget::UNLIMITED)
                .unwrap()
                .is_some()
        );
    }

    #[test]
    fn straight_line_when_nothing_is_in_the_way() {
        let (free, area) = room_with(vec![square(4.0, 4.0, 6.0, 5.0)]);
        let g = VisibilityGraph::new(&free, &area);
        let p = g
            .shortest_path(Point::new(1.0, 1.0), Point::new(9.0, 1.0))
            .unwrap();
        assert_eq!(p.points.len(), 2);
        assert!((p.length - 8.0).abs() < 1e-12);
        // Start = goal (or 1e-7 m apart): the one-point path.
        let a = Point::new(1.0, 1.0);
        for b in [a, a + Point::new(1e-7, 0.0)] {
            let p = g.shortest_path(a, b).unwrap();
            assert_eq!((p.points, p.length), (vec![a], 0.0));
        }
    }

    #[test]
    fn around_a_box_over_its_two_corners() {
        // Box [4, 6] × [1, 5]; from (1, 3) to (9, 3) the shortest way passes (4, 5) and (6, 5)
        // (or the two bottom corners (4, 1), (6, 1): the same length by symmetry).
        let (free, area) = room_with(vec![square(4.0, 1.0, 6.0, 5.0)]);
        let g = VisibilityGraph::new(&free, &area);
        let p = g
            .shortest_path(Point::new(1.0, 3.0), Point::new(9.0, 3.0))
            .unwrap();
        let expected = 2.0 * (3.0f64 * 3.0 + 2.0 * 2.0).sqrt() + 2.0;
        assert!(
            (p.length - expected).abs() < 1e-9,
            "{} vs {expected}",
            p.length
        );
        assert_eq!(p.points.len(), 4);
    }

    #[test]
    fn separate_components_have_no_path() {
        let area = Rect::new(Point::ZERO, Point::new(10.0, 6.0));
        let left = Polygon::new(square(0.0, 0.0, 4.0, 6.0), vec![]);
        let right = Polygon::new(square(5.0, 0.0, 10.0, 6.0), vec![]);
        let g = VisibilityGraph::new(&[left, right], &area);
        assert!(
            g.shortest_path(Point::new(1.0, 3.0), Point::new(9.0, 3.0))
                .is_none()
        );
    }

    #[test]
    fn grazing_along_a_side_is_allowed() {
        let (free, area) = room_with(vec![square(4.0, 2.0, 6.0, 4.0)]);
        let g = VisibilityGraph::new(&free, &area);
        let p = g
            .shortest_path(Point::new(1.0, 4.0), Point::new(9.0, 4.0))
            .unwrap();
        assert!((p.length - 8.0).abs() < 1e-9, "{:?}", p.points);
        // Through the box's diagonal is not.
        let p = g
            .shortest_path(Point::new(3.0, 1.0), Point::new(7.0, 5.0))
            .unwrap();
        assert!(p.length > 32f64.sqrt() + 1e-6, "{:?}", p.points);
    }
}
