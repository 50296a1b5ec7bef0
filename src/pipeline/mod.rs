//! The paper's method as one library call per half:
//!
//! - [`prepare`] (per map, for one ε and R): contours → DP/mDP polygons → configuration space →
//!   Maklink decomposition, plus the indexes the queries use → [`Prepared`];
//! - [`plan`] (per query): homotopy corridors → optimiser → Bezier trajectory → certificate →
//!   [`MethodRun`], each stage told to an [`Observer`] (a recording listens there);
//! - [`replan`] after obstacles appear (paper §6.2, Scenario 3) → [`Replanned`];
//! - [`evaluate`]: the yardsticks (corridor optima, configuration-space optimum), apart from
//!   the method and its timing.
//!
//! Pure: no I/O besides what the caller already loaded. Every command (plan, replan, render,
//! compare, bench) goes through these functions.

mod config;
mod evaluate;
mod observer;
mod plan;
mod prepare;
mod replan;

pub use config::{ConfigError, MethodConfig};
pub use evaluate::{
    CSPACE_BUDGET, EXACT_BUDGET, Evaluation, cspace_optimum, evaluate, evaluate_corridors,
    gap_percent, optimizer_comparison, optimizer_on,
};
pub use observer::{NoObserver, Observer, Stage, StageEvent};
pub use plan::{
    MethodRun, PixelFreeSpace, PlanError, QueryTiming, Smoothed, certify_polyline, corridors, plan,
    smooth_certified,
};
pub use prepare::{
    PrepareError, PrepareOptions, PrepareStep, PrepareTiming, Prepared, StageTotals, prepare,
    prepare_observed, prepare_with,
};
pub use replan::{ReplanError, ReplanRequest, ReplanTiming, Replanned, UpdatedMap, replan};

/// Wall-clock time per stage of one run, ms, as `timing_ms` of the JSON (design.md §5).
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct Timing {
    pub load: f64,
    pub contours: f64,
    pub approx: f64,
    pub inflate: f64,
    /// Stage 2b: the mDP polygons approximated again where they closed a passage.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub refine: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub maklink: Option<f64>,
    /// The free-space index and the certifier's distance field (per map, part of the
    /// preparation).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub index: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub route: Option<f64>,
    /// Stage 5: the optimiser on every corridor.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub optimize: Option<f64>,
    /// Stage 5b: the optimised path made taut against the pixel model.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tighten: Option<f64>,
    /// Stage 6: the Bezier smoother.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub smooth: Option<f64>,
    /// The clearance certification of the trajectory against the map.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub certify: Option<f64>,
    /// A baseline planner (`--planner`): building its grid (once per map), ms.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub prepare: Option<f64>,
    /// A baseline planner: planning the query, ms.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub plan: Option<f64>,
    /// The yardsticks ([`evaluate`]; not part of the method, not in `total`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reference: Option<f64>,
    /// Everything the method (or the baseline) spent, load included.
    pub total: f64,
}

impl Timing {
    /// The method's times: loading, the per-map preparation and (when there was one) the
    /// query. `total` is their sum with [`QueryTiming::total`]: stage 5b (`tighten`) is a
    /// method stage and counted, listed when it ran; the references are evaluation and never
    /// here (a caller sets `reference` apart, outside `total`).
    pub fn method(load: f64, prepared: &PrepareTiming, query: Option<&QueryTiming>) -> Timing {
        let q = query.copied();
        Timing {
            load,
            contours: prepared.contours,
            approx: prepared.approx,
            inflate: prepared.inflate,
            refine: Some(prepared.refine).filter(|&t| t > 0.0),
            maklink: Some(prepared.maklink),
            index: Some(prepared.index),
            route: q.map(|q| q.route),
            optimize: q.map(|q| q.optimize),
            tighten: q.map(|q| q.tighten).filter(|&t| t > 0.0),
            smooth: q.map(|q| q.smooth),
            certify: q.map(|q| q.certify),
            prepare: None,
            plan: None,
            reference: None,
            total: load + prepared.total() + q.map_or(0.0, |q| q.total()),
        }
    }
}
