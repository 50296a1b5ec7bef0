//! Evaluation, not the method: the yardsticks a run is measured against. Computed apart from
//! [`super::plan`] and never in its timing. The truth is the exact bracket in the pixel model
//! ([`crate::reference::ExactReference`]: lower ≤ true optimum ≤ upper); the
//! configuration-space optimum is the method's own optimum inside its grown mDP polygons.

use std::time::Instant;

use crate::baselines::{Budget, BudgetSpent, ShortestPath, VisibilityGraph};
use crate::map::Query;
use crate::optimize::CorridorOptimum;
use crate::reference::{ExactBracket, ExactReference, QueryError};
use crate::route::Corridor;

use super::Prepared;

/// The yardsticks of one query.
#[derive(Debug, Clone)]
pub struct Evaluation {
    /// The exact optimum of Eq. (9) over each corridor (what the optimiser aims at).
    pub corridor_optima: Vec<CorridorOptimum>,
    /// The shortest path in the method's configuration space (the grown mDP polygons): the
    /// method's own optimum, not the truth of the pixels.
    pub cspace_optimum: Option<ShortestPath>,
    /// Why there is no configuration-space optimum although one was asked for: its search
    /// gave up at [`CSPACE_BUDGET`] (far more work than the plan).
    pub cspace_unavailable: Option<String>,
    /// The exact bracket of the true optimum in the pixel model (design.md §1), when an exact
    /// reference was given ([`Evaluation::with_exact`]); the error says why there is none.
    pub exact: Option<Result<ExactBracket, QueryError>>,
    /// Time of the corridor optima and the configuration-space optimum, ms.
    pub ms: f64,
    /// Time of the exact bracket's query, ms.
    pub exact_ms: f64,
}

impl Evaluation {
    /// Adds the exact bracket of `query` from `reference`.
    pub fn with_exact(mut self, reference: &ExactReference, query: Query) -> Self {
        let t = Instant::now();
        self.exact = Some(reference.query_within(query.start, query.goal, EXACT_BUDGET));
        self.exact_ms = super::plan::ms(t);
        self
    }

    /// The exact bracket, if there is one.
    pub fn bracket(&self) -> Option<&ExactBracket> {
        self.exact.as_ref().and_then(|e| e.as_ref().ok())
    }

    /// The yardstick every gap is measured against: the exact upper bound (a certified path,
    /// so no planner can be shorter than it by more than the bracket's width).
    pub fn exact_upper_m(&self) -> Option<f64> {
        self.bracket().map(|b| b.upper_m)
    }
}

/// The corridor optima of `routes` and the configuration-space optimum of `query`.
pub fn evaluate(prepared: &Prepared, query: Query, routes: &[Corridor]) -> Evaluation {
    let t = Instant::now();
    let mut e = evaluate_corridors(prepared, routes);
    match cspace_optimum(prepared, query) {
        Ok(optimum) => e.cspace_optimum = optimum,
        Err(spent) => e.cspace_unavailable = Some(spent.to_string()),
    }
    e.ms = super::plan::ms(t);
    e
}

/// Only the corridor optima of `routes`.
pub fn evaluate_corridors(prepared: &Prepared, routes: &[Corridor]) -> Evaluation {
    let t = Instant::now();
    let corridor_optima = routes
        .iter()
        .map(|c| crate::optimize::corridor_optimum(&prepared.maklink, c))
        .collect();
    let cspace_optimum = None;
    Evaluation {
        corridor_optima,
        cspace_optimum,
        cspace_unavailable: None,
        exact: None,
        ms: super::plan::ms(t),
        exact_ms: 0.0,
    }
}

/// The most work the configuration-space optimum may take: about 2 s and 256 MB of queued
/// edges on this project's 2-core machine (a 2000² px speckle map needs 52 k checks and
/// 6.4 M edges; scenarios 1–3 a few hundred of each). Beyond it the reference says so
/// instead of running for minutes.
pub const CSPACE_BUDGET: Budget = Budget {
    checks: 2_000_000,
    queued: 8_000_000,
};

/// The most work the exact bracket's searches may take, over all the levels it tries (as
/// [`CSPACE_BUDGET`]: a few seconds here; scenarios 1–3 need at most a few thousand checks).
pub const EXACT_BUDGET: Budget = Budget {
    checks: 2_000_000,
    queued: 8_000_000,
};

/// The shortest path from start to goal in `prepared`'s configuration space (`Ok(None)`:
/// not connected), within [`CSPACE_BUDGET`].
pub fn cspace_optimum(
    prepared: &Prepared,
    query: Query,
) -> Result<Option<ShortestPath>, BudgetSpent> {
    VisibilityGraph::new(&prepared.cspace.free, &prepared.cspace.workspace).shortest_path_within(
        query.start,
        query.goal,
        &CSPACE_BUDGET,
    )
}

/// How much longer `length` is than `reference`, in per cent: (length / reference − 1) × 100.
pub fn gap_percent(length: f64, reference: f64) -> f64 {
    let zero = crate::baselines::SAME_POINT_M;
    if reference < zero {
        // A query whose start is its goal: a path of length 0 is optimal.
        return if length < zero { 0.0 } else { f64::INFINITY };
    }
    (length / reference - 1.0) * 100.0
}

/// For comparison beside a seagull run: the other seagull optimiser (SOA for an iSOA run and
/// vice versa) with its default parameters and the same seed, on the winning corridor. `None`
/// for the exact optimiser.
pub fn optimizer_comparison(
    prepared: &Prepared,
    run: &super::MethodRun,
) -> Option<(&'static str, crate::optimize::Optimized)> {
    use crate::optimize::{Optimizer, seagull::SeagullParams};
    let other = match run.optimized.optimizer {
        Optimizer::Isoa(_) => Optimizer::Soa(SeagullParams::soa()),
        Optimizer::Soa(_) => Optimizer::Isoa(SeagullParams::isoa()),
        Optimizer::Exact => return None,
    };
    let k = run.best().corridor;
    let o = optimizer_on(prepared, &run.routes[k..=k], &other, run.optimized.seed);
    Some((other.name(), o))
}

/// Another optimiser on some of a run's corridors (e.g. SOA beside iSOA on the Dijkstra
/// corridor, for the convergence figure); untimed. Corridor k draws from stream k of the seed,
/// so a run on `routes[..1]` is the run the full call made on corridor 0.
pub fn optimizer_on(
    prepared: &Prepared,
    routes: &[Corridor],
    optimizer: &crate::optimize::Optimizer,
    seed: u64,
) -> crate::optimize::Optimized {
    crate::optimize::optimize_corridors(&prepared.maklink, routes, optimizer, seed, false)
}
