//! Stage 5 for one query: the chosen optimiser on each of the K corridors from the route stage,
//! keeping the shortest result, so the answer is not locked to the homotopy class of the
//! Dijkstra midpoint route (the paper optimises only that one).

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::path_objective::PathObjective;
use super::seagull::{SeagullParams, minimize_with};
use crate::geometry::Point;
use crate::maklink::Maklink;
use crate::route::Corridor;

/// Which optimiser moves the waypoints.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Optimizer {
    /// The paper's improved seagull optimisation (§4.2).
    Isoa(SeagullParams),
    /// The original seagull optimisation (Dhiman & Kumar 2019).
    Soa(SeagullParams),
    /// The exact corridor optimum (string pulling, [`super::funnel`]).
    Exact,
}

impl Optimizer {
    /// The name used on the command line and in the JSON.
    pub fn name(&self) -> &'static str {
        match self {
            Optimizer::Isoa(_) => "isoa",
            Optimizer::Soa(_) => "soa",
            Optimizer::Exact => "exact",
        }
    }
}

/// The optimiser's result on one corridor.
#[derive(Debug, Clone, PartialEq)]
pub struct CorridorRun {
    /// Index into the route stage's corridors (0 = the Dijkstra route).
    pub corridor: usize,
    /// γ_i for each line, 0 at the line's end `a` (as [`super::CorridorOptimum::gammas`]).
    pub gammas: Vec<f64>,
    /// S, W_1 … W_d, T.
    pub points: Vec<Point>,
    pub length: f64,
    /// The exact optimum of the same corridor, m.
    pub corridor_optimum: f64,
    /// Objective evaluations used (0 for the exact optimiser).
    pub evaluations: usize,
    /// Improvements of the best by seagull moves and by mutants (see [`super::seagull::Optimum`]).
    pub swarm_improvements: usize,
    pub mutation_improvements: usize,
    /// The best length after each iteration (empty for the exact optimiser).
    pub best_per_iteration: Vec<f64>,
    /// Each iteration's population as paths (only when history was asked for).
    pub population: Vec<Vec<Vec<Point>>>,
    /// Each iteration's best path (only when history was asked for).
    pub best_path: Vec<Vec<Point>>,
}

/// Stage 5's result: one run per corridor optimised, and the shortest.
#[derive(Debug, Clone, PartialEq)]
pub struct Optimized {
    pub optimizer: Optimizer,
    pub seed: u64,
    /// The runs, in corridor order (`CorridorRun::corridor`).
    pub runs: Vec<CorridorRun>,
    /// Index into `runs` of the shortest result.
    pub best: usize,
    /// Corridors not optimised because their exact optimum was already no shorter than a
    /// result in hand ([`optimize_shortest`]); empty from [`optimize_corridors`].
    pub pruned: Vec<PrunedCorridor>,
}

/// A corridor [`optimize_shortest`] left out, and why: no optimiser can return a path shorter
/// than a corridor's exact optimum, and that was already ≥ the best length found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PrunedCorridor {
    /// Index into the route stage's corridors.
    pub corridor: usize,
    /// Its exact optimum, m.
    pub corridor_optimum: f64,
    /// The best length in hand when it was left out, m.
    pub bound: f64,
}

impl Optimized {
    /// The shortest run, if there was a corridor.
    pub fn best_run(&self) -> Option<&CorridorRun> {
        self.runs.get(self.best)
    }
}

/// Runs `optimizer` on every corridor (corridor k draws from stream k of the ChaCha8 generator
/// seeded with `seed`, so adding corridors never changes the earlier runs). With `history`,
/// each run keeps its population and best path per iteration for the recording.
pub fn optimize_corridors(
    maklink: &Maklink,
    corridors: &[Corridor],
    optimizer: &Optimizer,
    seed: u64,
    history: bool,
) -> Optimized {
    let runs: Vec<CorridorRun> = corridors
        .iter()
        .enumerate()
        .map(|(k, c)| {
            let exact = super::corridor_optimum(maklink, c);
            run_one(maklink, c, exact, k, optimizer, seed, history)
        })
        .collect();
    finish(*optimizer, seed, runs, Vec::new())
}

/// Stage 5 as the pipeline runs it: the shortest run of [`optimize_corridors`] (bit for bit,
/// unless a corridor left out would have tied it exactly), with less work. The corridors are
/// taken in order of their exact optimum (the funnel, microseconds), and one is optimised
/// only while its exact optimum is below the best length found so far: an optimiser never
/// returns a path shorter than its corridor's optimum, so a corridor left out could not have
/// won (corridor k still draws from stream k, so a corridor that runs gives the run
/// [`optimize_corridors`] would give).
pub fn optimize_shortest(
    maklink: &Maklink,
    corridors: &[Corridor],
    optimizer: &Optimizer,
    seed: u64,
    history: bool,
) -> Optimized {
    let optima = corridors
        .iter()
        .map(|c| super::corridor_optimum(maklink, c))
        .collect();
    optimize_shortest_given(maklink, corridors, optima, optimizer, seed, history)
}

/// [`optimize_shortest`] with each corridor's exact optimum given (`optima[k]` that of
/// `corridors[k]`, as [`super::corridor_optimum`] gives it): the route stage has already
/// computed most of them to rank the corridors.
pub fn optimize_shortest_given(
    maklink: &Maklink,
    corridors: &[Corridor],
    optima: Vec<super::CorridorOptimum>,
    optimizer: &Optimizer,
    seed: u64,
    history: bool,
) -> Optimized {
    assert_eq!(optima.len(), corridors.len(), "one optimum per corridor");
    let mut exact: Vec<(usize, super::CorridorOptimum)> = optima.into_iter().enumerate().collect();
    exact.sort_by(|a, b| a.1.length.total_cmp(&b.1.length).then(a.0.cmp(&b.0)));
    let (mut runs, mut pruned) = (Vec::new(), Vec::new());
    let mut bound = f64::INFINITY;
    for (k, optimum) in exact {
        if optimum.length >= bound {
            pruned.push(PrunedCorridor {
                corridor: k,
                corridor_optimum: optimum.length,
                bound,
            });
            continue;
        }
        let run = run_one(maklink, &corridors[k], optimum, k, optimizer, seed, history);
        bound = bound.min(run.length);
        runs.push(run);
    }
    runs.sort_by_key(|r| r.corridor);
    pruned.sort_by_key(|p| p.corridor);
    finish(*optimizer, seed, runs, pruned)
}

/// The shortest run (the first of equals, in corridor order).
fn finish(
    optimizer: Optimizer,
    seed: u64,
    runs: Vec<CorridorRun>,
    pruned: Vec<PrunedCorridor>,
) -> Optimized {
    let best = (0..runs.len())
        .min_by(|&a, &b| runs[a].length.total_cmp(&runs[b].length))
        .unwrap_or(0);
    Optimized {
        optimizer,
        seed,
        runs,
        best,
        pruned,
    }
}

fn run_one(
    maklink: &Maklink,
    corridor: &Corridor,
    exact: super::CorridorOptimum,
    k: usize,
    optimizer: &Optimizer,
    seed: u64,
    history: bool,
) -> CorridorRun {
    let params = match optimizer {
        Optimizer::Exact => {
            return CorridorRun {
                corridor: k,
                length: exact.length,
                corridor_optimum: exact.length,
                gammas: exact.gammas,
                points: exact.points,
                evaluations: 0,
                swarm_improvements: 0,
                mutation_improvements: 0,
                best_per_iteration: vec![],
                population: vec![],
                best_path: vec![],
            };
        }
        Optimizer::Isoa(p) | Optimizer::Soa(p) => p,
    };
    let f = PathObjective::new(maklink, corridor);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(k as u64);
    let mut best_per_iteration = Vec::with_capacity(params.iterations);
    let (mut population, mut best_path) = (Vec::new(), Vec::new());
    let o = minimize_with(
        f.dim(),
        &mut super::PathLength::new(&f),
        params,
        &mut rng,
        |it| {
            best_per_iteration.push(it.best_value);
            if history {
                population.push(it.population.iter().map(|g| f.points(g)).collect());
                best_path.push(f.points(it.best));
            }
        },
    );
    let points = f.points(&o.best);
    CorridorRun {
        corridor: k,
        gammas: f.line_gammas(&o.best),
        length: super::path_length(&points),
        points,
        corridor_optimum: exact.length,
        evaluations: o.evaluations,
        swarm_improvements: o.swarm_improvements,
        mutation_improvements: o.mutation_improvements,
        best_per_iteration,
        population,
        best_path,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::route::k_best_routes;

    fn room() -> (Maklink, Vec<Corridor>) {
        let boxes = crate::maklink::fixtures::staggered_boxes();
        let m = crate::maklink::fixtures::room(12.0, 8.0, &boxes);
        let c = k_best_routes(&m, Point::new(1.0, 1.0), Point::new(11.0, 7.0), 3).unwrap();
        (m, c)
    }

    #[test]
    fn every_optimizer_keeps_the_shortest_and_never_beats_the_exact_optimum() {
        let (m, corridors) = room();
        assert!(corridors.len() >= 2);
        for opt in [
            Optimizer::Exact,
            Optimizer::Isoa(SeagullParams::isoa()),
            Optimizer::Soa(SeagullParams::soa()),
        ] {
            let o = optimize_corridors(&m, &corridors, &opt, 1, true);
            assert_eq!(o.runs.len(), corridors.len());
            let best = o.best_run().unwrap();
            for r in &o.runs {
                assert!(best.length <= r.length);
                assert!(r.length >= r.corridor_optimum - 1e-9, "{opt:?}: {r:?}");
                assert!(r.length <= corridors[r.corridor].length + 1e-9 || opt.name() == "soa");
                assert!((crate::optimize::path_length(&r.points) - r.length).abs() < 1e-12);
                let again = crate::optimize::waypoints(&m, &corridors[r.corridor], &r.gammas);
                assert!(
                    again
                        .iter()
                        .zip(&r.points)
                        .all(|(a, b)| a.distance(*b) < 1e-12),
                    "γ are in the lines' own orientation"
                );
            }
            if opt != Optimizer::Exact {
                let r = &o.runs[0];
                assert_eq!(r.best_per_iteration.len(), SeagullParams::isoa().iterations);
                assert_eq!(r.population.len(), r.best_per_iteration.len());
                assert!(r.best_per_iteration.windows(2).all(|w| w[1] <= w[0]));
            }
            // iSOA gets within 0.5 % of the exact optimum on this small room.
            if opt.name() == "isoa" {
                assert!(best.length <= best.corridor_optimum * 1.005, "{best:?}");
            }
            // Same seed, same result.
            assert_eq!(o, optimize_corridors(&m, &corridors, &opt, 1, true));
        }
    }

    #[test]
    fn leaving_out_corridors_keeps_the_shortest_run() {
        let (m, corridors) = room();
        for opt in [
            Optimizer::Exact,
            Optimizer::Isoa(SeagullParams::isoa()),
            Optimizer::Soa(SeagullParams::soa()),
        ] {
            let all = optimize_corridors(&m, &corridors, &opt, 3, false);
            let some = optimize_shortest(&m, &corridors, &opt, 3, false);
            assert_eq!(some.best_run(), all.best_run(), "{opt:?}");
            // Every corridor either ran (as it runs alone) or was left out for a reason.
            assert_eq!(some.runs.len() + some.pruned.len(), corridors.len());
            for r in &some.runs {
                assert_eq!(Some(r), all.runs.iter().find(|a| a.corridor == r.corridor));
            }
            for p in &some.pruned {
                assert!(p.corridor_optimum >= p.bound);
                assert!(p.bound >= some.best_run().unwrap().length);
                assert!(some.runs.iter().all(|r| r.corridor != p.corridor));
            }
        }
        // The exact optimiser needs only the corridor with the shortest optimum.
        let exact = optimize_shortest(&m, &corridors, &Optimizer::Exact, 3, false);
        assert_eq!(exact.runs.len(), 1);
    }
}
