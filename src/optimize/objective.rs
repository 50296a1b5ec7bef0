//! What the seagull optimisers minimise: a function of x ∈ [0, 1]^d, and — for the mutation
//! operator, which moves a few coordinates of the best point at a time — a cheaper value for a
//! point that differs from a base point only in a range of coordinates.

use std::ops::Range;

/// An objective for [`super::seagull::minimize_with`].
pub trait Objective {
    /// f(x).
    fn value(&mut self, x: &[f64]) -> f64;

    /// Makes `x` the base point of [`Objective::value_near`].
    fn set_base(&mut self, _x: &[f64]) {}

    /// f(x) for an `x` equal to the last base point outside `changed`, to rounding (it may
    /// differ from [`Objective::value`] in the last bits: a caller that keeps the point takes
    /// its `value`). By default `value(x)`.
    fn value_near(&mut self, x: &[f64], _changed: Range<usize>) -> f64 {
        self.value(x)
    }
}

/// Any function of x is an objective without the shortcut.
impl<F: FnMut(&[f64]) -> f64> Objective for F {
    fn value(&mut self, x: &[f64]) -> f64 {
        self(x)
    }
}
