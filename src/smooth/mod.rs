//! Stage 6: the curvature-bounded cubic Bezier trajectory through the optimized waypoints
//! (paper §5, Algorithm 3).

pub mod bezier;
pub mod bounding_polyline;
pub mod free_space;
pub mod golden;
pub mod smoother;

pub use bezier::CubicBezier;
pub use free_space::FreeSpace;
pub use smoother::{FallbackReason, Piece, SmoothParams, Trajectory, smooth};

/// Largest spacing of a trajectory's dense polyline in outputs (JSON `trajectory.points`,
/// recordings), m (design.md §5).
pub const TRAJECTORY_SPACING: f64 = 0.1;
