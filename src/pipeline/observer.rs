//! Listening to a run: [`super::plan`] hands each stage's result to an [`Observer`] as soon as
//! the stage is done, so the method runs once and a recording (or anything else) listens. An
//! observer's own time is never counted in the stage times.

use crate::optimize::Optimized;
use crate::route::Corridor;
use crate::smooth::SmoothParams;

use super::Smoothed;

/// The pipeline's stages, numbered as the recording's `stage` timeline (design.md §6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Stage {
    Map = 0,
    Contours = 1,
    Polygons = 2,
    Maklink = 3,
    Route = 4,
    Optimize = 5,
    Trajectory = 6,
    /// A replan run: the added obstacles and the updated Maklink model.
    Replan = 7,
    /// A replan run: the new routes.
    Rerouted = 8,
    /// Stage 5b: the optimised path made taut against the pixels (between stages 5 and 6 in
    /// the pipeline; numbered 9 so that design.md §6's numbers stay as they are).
    Tighten = 9,
}

impl Stage {
    /// The value on the `stage` timeline.
    pub fn index(self) -> i64 {
        self as i64
    }

    /// What the stage does, for a progress line ("stage 4: …").
    pub fn describe(self) -> &'static str {
        match self {
            Stage::Map => "stage 0: the map",
            Stage::Contours => "stage 1: tracing the obstacle contours",
            Stage::Polygons => "stage 2: mDP polygons grown by R",
            Stage::Maklink => "stage 3: Maklink lines and convex cells",
            Stage::Route => "stage 4: routes of distinct homotopy classes",
            Stage::Optimize => "stage 5: optimising the corridors",
            Stage::Trajectory => "stage 6: smoothing and certifying the trajectory",
            Stage::Replan => "replan: inserting the added obstacles",
            Stage::Rerouted => "replan: new routes",
            Stage::Tighten => "stage 5b: tightening against the pixels",
        }
    }
}

/// One finished stage of a query.
#[derive(Debug, Clone, Copy)]
pub enum StageEvent<'a> {
    /// Stage 4: the corridors, the Dijkstra route first.
    Routes { routes: &'a [Corridor], ms: f64 },
    /// Stage 5: the optimiser on every corridor (with its per-iteration history when the
    /// observer asked for it, see [`Observer::wants_history`]).
    Optimized { optimized: &'a Optimized, ms: f64 },
    /// Stage 5b: the optimised path made taut against the exact model.
    Tightened {
        tightened: &'a crate::reference::Tightened,
        ms: f64,
    },
    /// Stage 6: the certified trajectory.
    Smoothed {
        smoothed: &'a Smoothed,
        params: &'a SmoothParams,
        smooth_ms: f64,
        certify_ms: f64,
    },
}

/// Receives the stages of a run.
pub trait Observer {
    /// Whether stage 5 keeps each iteration's population and best path (for a recording:
    /// memory grows with population × iterations; the result is the same either way).
    fn wants_history(&self) -> bool {
        false
    }

    /// Called just before a stage of the query starts (its time does not count either): a
    /// progress display names what is running.
    fn starting(&mut self, _stage: Stage) {}

    fn observe(&mut self, event: StageEvent<'_>);
}

/// An observer that ignores everything.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoObserver;

impl Observer for NoObserver {
    fn observe(&mut self, _: StageEvent<'_>) {}
}
