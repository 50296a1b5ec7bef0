//! Stage 5 end to end on the generated maps (R = 0.5 m), as `gullpath plan` runs it (the
//! default corridors and optimiser parameters): iSOA gets within 0.5 % of the exact optimum of
//! the Dijkstra corridor in at least 95 % of the seeded runs of every query and beats SOA on
//! average; the best of the corridors is within 1 % of the visibility-graph optimum and never
//! shorter; every optimized segment keeps the robot radius from every obstacle pixel square.
//! (The full measurement, 50 seeds per query, is `examples/optimizer_ablation.rs`.)

use std::path::Path;

use gullpath::geometry::Point;
use gullpath::map::Query;
use gullpath::map::{OccupancyMap, Scenario};
use gullpath::optimize::seagull::SeagullParams;
use gullpath::optimize::{Optimizer, optimize_corridors};
use gullpath::pipeline::{PrepareOptions, evaluate, prepare, prepare_with};
use gullpath::route::homotopy_routes;

/// `gullpath plan`'s default number of corridors.
const CORRIDORS: usize = 4;
const SEEDS: u64 = 20;

fn scenario(k: usize) -> (Scenario, OccupancyMap) {
    let path = format!(
        "{}/maps/generated/map_s{k}.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let s = Scenario::load(Path::new(&path)).unwrap();
    let m = s.load_map(&s.load_options()).unwrap();
    (s, m)
}

/// Samples the segment every res/10 and checks the exact clearance to the obstacle squares.
fn keeps_clearance(map: &OccupancyMap, a: Point, b: Point, r: f64) -> Result<(), String> {
    let step = map.resolution() / 10.0;
    let n = ((b - a).length() / step).ceil().max(1.0) as usize;
    for s in 0..=n {
        let p = a + (b - a) * (s as f64 / n as f64);
        let d = map.clearance(p, r + 0.1);
        if d < r {
            return Err(format!("{p:?} on {a:?}–{b:?} has clearance {d} < {r}"));
        }
    }
    Ok(())
}

#[test]
fn isoa_meets_the_exact_optima_on_the_generated_maps() {
    let isoa = Optimizer::Isoa(SeagullParams::isoa());
    let soa = Optimizer::Soa(SeagullParams::soa());
    let (mut isoa_gaps, mut soa_gaps) = (Vec::new(), Vec::new());
    let mut queries = 0;
    for k in 1..=3 {
        let (s, map) = scenario(k);
        let r = s.robot_radius;
        // The paper's configuration space (no refinement): the optimiser's own test.
        let paper = PrepareOptions {
            paper: true,
            ..PrepareOptions::default()
        };
        let prepared = prepare_with(&map, s.epsilon.resolve(r), r, &paper).unwrap();
        for (qi, q) in s.queries.iter().enumerate() {
            queries += 1;
            let routes = homotopy_routes(&prepared.maklink, q.start, q.goal, CORRIDORS).unwrap();
            let p = evaluate(
                &prepared,
                Query {
                    start: q.start,
                    goal: q.goal,
                },
                &routes,
            );
            let vis = p.cspace_optimum.as_ref().expect("a reference path").length;
            let mut within = 0;
            for seed in 0..SEEDS {
                let o = optimize_corridors(&prepared.maklink, &routes, &isoa, seed, false);
                let dijkstra = &o.runs[0];
                let gap = dijkstra.length / dijkstra.corridor_optimum - 1.0;
                assert!(gap >= -1e-12, "map {k} query {qi}: below the exact optimum");
                within += usize::from(gap <= 0.005);
                isoa_gaps.push(gap);
                let best = o.best_run().unwrap();
                assert!(
                    best.length >= vis * (1.0 - 1e-9),
                    "map {k} query {qi} seed {seed}: {} m is shorter than the visibility optimum {vis} m",
                    best.length
                );
                assert!(
                    best.length <= vis * 1.01,
                    "map {k} query {qi} seed {seed}: {} m is more than 1 % over {vis} m",
                    best.length
                );
                if seed < 3 {
                    for w in best.points.windows(2) {
                        keeps_clearance(&map, w[0], w[1], r)
                            .unwrap_or_else(|e| panic!("map {k} query {qi}: {e}"));
                    }
                }
            }
            assert!(
                within * 100 >= 95 * SEEDS as usize,
                "map {k} query {qi}: only {within} of {SEEDS} runs within 0.5 %"
            );
            for seed in 0..3 {
                let o = optimize_corridors(&prepared.maklink, &routes[..1], &soa, seed, false);
                soa_gaps.push(o.runs[0].length / o.runs[0].corridor_optimum - 1.0);
            }
        }
    }
    assert_eq!(queries, 15);
    let mean = |g: &[f64]| g.iter().sum::<f64>() / g.len() as f64;
    assert!(
        mean(&isoa_gaps) < mean(&soa_gaps),
        "iSOA mean gap {} vs SOA {}",
        mean(&isoa_gaps),
        mean(&soa_gaps)
    );
}

#[test]
fn the_exact_optimizer_is_the_best_corridor_optimum_and_seeds_repeat() {
    let (s, map) = scenario(2);
    let r = s.robot_radius;
    let prepared = prepare(&map, s.epsilon.resolve(r), r).unwrap();
    let q = &s.queries[4];
    let routes = homotopy_routes(&prepared.maklink, q.start, q.goal, CORRIDORS).unwrap();
    let p = evaluate(
        &prepared,
        Query {
            start: q.start,
            goal: q.goal,
        },
        &routes,
    );
    let exact = optimize_corridors(&prepared.maklink, &routes, &Optimizer::Exact, 1, false);
    let best = exact.best_run().unwrap();
    let min = p
        .corridor_optima
        .iter()
        .map(|o| o.length)
        .fold(f64::MAX, f64::min);
    assert_eq!(best.length, min);
    // This query's shortest class is not the Dijkstra route's.
    assert_ne!(best.corridor, 0);
    let vis = p.cspace_optimum.as_ref().unwrap().length;
    assert!(best.length <= vis * 1.001, "{} vs {vis}", best.length);
    let isoa = Optimizer::Isoa(SeagullParams::isoa());
    let a = optimize_corridors(&prepared.maklink, &routes, &isoa, 7, false);
    let b = optimize_corridors(&prepared.maklink, &routes, &isoa, 7, false);
    assert_eq!(a, b, "same seed, same result");
    let c = optimize_corridors(&prepared.maklink, &routes, &isoa, 8, false);
    assert_ne!(
        a.runs[0].gammas, c.runs[0].gammas,
        "another seed, another run"
    );
}
