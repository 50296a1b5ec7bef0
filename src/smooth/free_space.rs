//! The smoother's free-space test: whether a segment, or every segment of a polyline, stays in
//! the free configuration space. Any `Fn(Point, Point) -> bool` is one (tested segment by
//! segment); a test that can answer a whole polyline at once says so in
//! [`FreeSpace::polyline_is_free`].

use crate::geometry::Point;

/// Where the smoother may put a curve (R already included).
pub trait FreeSpace {
    /// Whether the segment a → b stays in the free space.
    fn segment_is_free(&self, a: Point, b: Point) -> bool;

    /// Whether every segment of `points` does: the verdict of
    /// [`FreeSpace::segment_is_free`] on each (true for fewer than two points).
    fn polyline_is_free(&self, points: &[Point]) -> bool {
        points.windows(2).all(|w| self.segment_is_free(w[0], w[1]))
    }
}

impl<F: Fn(Point, Point) -> bool> FreeSpace for F {
    fn segment_is_free(&self, a: Point, b: Point) -> bool {
        self(a, b)
    }
}
