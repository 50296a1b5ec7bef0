//! Stage 5: waypoint optimisation along the Maklink lines (paper §4.2–4.3): the seagull
//! optimisers ([`seagull`]: SOA and iSOA, first version, not yet tuned or wired into `plan`)
//! and the exact answer they are measured against, the corridor optimum ([`funnel`]).

pub mod funnel;
pub mod seagull;

pub use funnel::{CorridorOptimum, corridor_optimum, path_length, waypoints};
