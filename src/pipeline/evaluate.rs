//! Evaluation, not the method: the yardsticks a run is measured against. Computed apart from
//! [`super::plan`] and never in its timing.

use std::time::Instant;

use crate::baselines::{ShortestPath, VisibilityGraph};
use crate::map::Query;
use crate::optimize::CorridorOptimum;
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
    /// Time of all of it, ms.
    pub ms: f64,
}

/// The corridor optima of `routes` and the configuration-space optimum of `query`.
pub fn evaluate(prepared: &Prepared, query: Query, routes: &[Corridor]) -> Evaluation {
    let t = Instant::now();
    let corridor_optima = routes
        .iter()
        .map(|c| crate::optimize::corridor_optimum(&prepared.maklink, c))
        .collect();
    let cspace_optimum = cspace_optimum(prepared, query);
    Evaluation {
        corridor_optima,
        cspace_optimum,
        ms: super::plan::ms(t),
    }
}

/// The shortest path from start to goal in `prepared`'s configuration space.
pub fn cspace_optimum(prepared: &Prepared, query: Query) -> Option<ShortestPath> {
    VisibilityGraph::new(&prepared.cspace.free, &prepared.cspace.workspace)
        .shortest_path(query.start, query.goal)
}

/// How much longer `length` is than `reference`, in per cent: (length / reference − 1) × 100.
pub fn gap_percent(length: f64, reference: f64) -> f64 {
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
