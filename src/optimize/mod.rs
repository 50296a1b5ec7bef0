//! Stage 5: waypoint optimisation along the Maklink lines (paper §4.2–4.3): the path objective
//! of Eqs. (8)–(9) ([`path_objective`]), the seagull optimisers ([`seagull`]: SOA and iSOA), and
//! the exact answer they are measured against, the corridor optimum ([`funnel`]).

pub mod corridors;
pub mod funnel;
pub mod mutation;
pub mod objective;
pub mod path_objective;
pub mod seagull;

pub use corridors::{
    CorridorRun, Optimized, Optimizer, PrunedCorridor, optimize_corridors, optimize_shortest,
    optimize_shortest_given,
};
pub use funnel::{CorridorOptimum, corridor_optimum, corridor_optimum_in, path_length, waypoints};
pub use objective::Objective;
pub use path_objective::{PathLength, PathObjective};
