//! Named geometric tolerances, in metres, shared by the stages. Each is far below any map
//! resolution (≥ 1 mm here) and far above f64 round-off on maps of a few kilometres.

/// "On the boundary": a point within this distance of a segment or ring touches it.
pub const TOUCH: f64 = 1e-9;

/// Points closer than this are the same point (snapping of boolean unions and of the Maklink
/// local update, the smoother's coincident waypoints).
pub const SAME_POINT: f64 = 1e-6;

/// Growth added to every grown or approximated polygon so that the ~1e-7 m snapping of the
/// boolean union can never bring a boundary inside the clearance it promises.
pub const UNION_MARGIN: f64 = 1e-6;

/// A Maklink free line that ends within this distance of a wall is taken to end on it.
pub const WALL: f64 = 1e-6;
