//! The global reference: the exact Euclidean shortest path through the free space of the
//! configuration space (visibility graph + A*). Every other planner's length is compared
//! against it; a path shorter than it on the same obstacles would have to cut an obstacle.
//!
//! Shortest paths among polygons bend only at obstacle corners that are reflex for the free
//! space (Lozano-Pérez & Wesley 1979), so those corners, S and T are the nodes. Two nodes see
//! each other when the segment between them leaves each corner into free space, crosses no
//! boundary edge, and passes any corner it touches on the free side; edges come from a
//! [`crate::geometry::SegmentGrid`] walked along the segment.

use crate::geometry::{FreeSpaceIndex, Point, Polygon, Rect};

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
        if super::same_point(start, goal) {
            return Some(ShortestPath {
                points: vec![start],
                length: 0.0,
            });
        }
        #[derive(Clone, Copy, PartialEq, Eq, Hash)]
        enum Node {
            Start,
            Goal,
            Corner(usize),
        }
        let pos = |n: Node| match n {
            Node::Start => (start, None),
            Node::Goal => (goal, None),
            Node::Corner(c) => (self.index.corner(c).p, Some(c)),
        };
        let nm = |d: f64| (d * 1e9).round() as u64;
        let successors = |n: &Node| -> Vec<(Node, u64)> {
            let from = pos(*n);
            let mut out: Vec<(Node, u64)> = self
                .index
                .reflex()
                .iter()
                .map(|&c| Node::Corner(c))
                .filter(|m| m != n)
                .filter(|&m| self.index.visible(from, pos(m)))
                .map(|m| (m, nm(from.0.distance(pos(m).0))))
                .collect();
            if *n != Node::Goal && self.index.visible(from, pos(Node::Goal)) {
                out.push((Node::Goal, nm(from.0.distance(goal))));
            }
            out
        };
        let (nodes, _) = pathfinding::directed::astar::astar(
            &Node::Start,
            successors,
            |n| nm(pos(*n).0.distance(goal)),
            |n| *n == Node::Goal,
        )?;
        let points: Vec<Point> = nodes.iter().map(|&n| pos(n).0).collect();
        let length = points.windows(2).map(|w| w[0].distance(w[1])).sum();
        Some(ShortestPath { points, length })
    }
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
