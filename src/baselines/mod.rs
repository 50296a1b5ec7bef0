//! Planners to compare the paper's method against (§6.2, Table 3): grid planners on an
//! occupancy grid ([`grid`]: A*, bidirectional A*, D* Lite, BFS), sampling planners in the
//! continuous space (RRT, BIT*), and the global reference: the exact shortest path among the
//! configuration-space obstacles ([`visibility_graph`]).

pub mod astar;
pub mod bfs;
pub mod bidirectional_astar;
pub mod bitstar;
pub mod dstar_lite;
pub mod grid;
pub mod grid_path;
pub mod movingai_check;
pub mod planner;
pub mod rrt;
pub mod sampling;
pub mod visibility_graph;

/// Start and goal closer than this (m) are the same point: the answer is the one-point path
/// `[start]` of length 0, valid wherever the start itself is (every baseline).
pub const SAME_POINT_M: f64 = 1e-6;

/// Whether `a` and `b` are the same point for a query: within [`SAME_POINT_M`], plus the
/// rounding of subtracting their coordinates (so "1e-7 m apart" counts at any map position).
pub fn same_point(a: crate::geometry::Point, b: crate::geometry::Point) -> bool {
    let rounding = 4.0 * f64::EPSILON * a.abs().max(b.abs()).max_element();
    a.distance(b) <= SAME_POINT_M + rounding
}

pub use grid::Grid;
pub use grid_path::GridSearch;
pub use planner::{Baseline, BaselineRun, Limits, Visited};
pub use visibility_graph::{Budget, BudgetSpent, ShortestPath, VisibilityGraph};
