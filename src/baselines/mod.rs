//! Planners to compare the paper's method against. For now the global reference: the exact
//! shortest path among the configuration-space obstacles ([`visibility_graph`]). The grid and
//! sampling planners of the paper's Table 3 come with their issue.

pub mod visibility_graph;

pub use visibility_graph::{ShortestPath, VisibilityGraph};
