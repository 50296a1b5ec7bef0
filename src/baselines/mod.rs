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

pub use grid::Grid;
pub use grid_path::GridSearch;
pub use planner::{Baseline, BaselineRun, Limits, Visited};
pub use visibility_graph::{ShortestPath, VisibilityGraph};
