//! Stage 5: waypoint optimisation along the Maklink lines (paper §4.2–4.3). For now the exact
//! answer the bio-inspired optimisers are measured against: the corridor optimum
//! ([`funnel`]). SOA and iSOA come with their issue.

pub mod funnel;

pub use funnel::{CorridorOptimum, corridor_optimum, path_length, waypoints};
