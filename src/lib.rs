//! gullpath: graph-based robot optimal path planning after "Graph-based robot optimal path
//! planning with bio-inspired algorithms" — map image → obstacle contours → mDP polygons →
//! configuration space → (later stages: Maklink graph, Dijkstra, iSOA, Bezier smoothing).
//!
//! Each stage is a module with a pure entry function; [`record`] turns results into Rerun
//! entities, [`report`] into the JSON of design.md §5, [`cli`] is the command line.

pub mod approx;
pub mod baselines;
pub mod bench;
pub mod certify;
pub mod cli;
pub mod geometry;
pub mod maklink;
pub mod map;
pub mod optimize;
pub mod output;
pub mod palette;
pub mod pipeline;
pub mod planner;
pub mod record;
pub mod reference;
pub mod render;
pub mod report;
pub mod route;
pub mod smooth;
pub mod units;
