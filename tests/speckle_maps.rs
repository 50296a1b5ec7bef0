//! Issue 14: on noisy maps (0.4 % single-pixel speckle, R = 0.05 m at 0.05 m/px, ε auto) the
//! default plan finds a certified path whenever one exists in the pixel model. The witness
//! that one exists is a grid A* path on 0.05 m cells that the clearance certifier accepts
//! (a sufficient condition, cheap enough at 2000² px; the exact reference takes minutes
//! there). Before the class search was bounded and always kept the Dijkstra route, the
//! 1000² map's first query ended in "no path" after 11 s in the route stage.

use gullpath::baselines::planner::{Baseline, Limits, run};
use gullpath::geometry::Point;
use gullpath::map::{OccupancyMap, Query, speckle::speckle};
use gullpath::pipeline::{MethodConfig, NoObserver, certify_polyline, plan};
use rand::{Rng, SeedableRng};

const R: f64 = 0.05;

/// `n` queries with clearance ≥ 2R at both ends, at least half the map's side apart (seeded).
fn queries(map: &OccupancyMap, n: usize, seed: u64) -> Vec<Query> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let b = map.bounds();
    let side = b.max.x - b.min.x;
    let mut point = || loop {
        let p = Point::new(
            rng.random_range(b.min.x + 0.5..b.max.x - 0.5),
            rng.random_range(b.min.y + 0.5..b.max.y - 0.5),
        );
        if map.clearance(p, 3.0 * R) >= 2.0 * R {
            return p;
        }
    };
    let mut out = Vec::new();
    while out.len() < n {
        let (start, goal) = (point(), point());
        if start.distance(goal) >= side / 2.0 {
            out.push(Query { start, goal });
        }
    }
    out
}

fn finds_a_certified_path_whenever_the_grid_does(size: usize, seed: u64) {
    let map = speckle(size, 0.05, 0.004, 1);
    let config = MethodConfig::new(R);
    let prepared = config.prepare(&map).expect("the speckle map prepares");
    let limits = Limits {
        cell: 0.05,
        ..Limits::default()
    };
    let mut witnessed = 0;
    for (k, query) in queries(&map, 3, seed).into_iter().enumerate() {
        let grid = run(Baseline::Astar, &map, R, query, seed, &limits);
        let exists = grid
            .path
            .as_deref()
            .is_some_and(|p| certify_polyline(p, &map, &prepared.field, R).certified);
        let method = plan(&prepared, &map, query, &config, &mut NoObserver);
        if !exists {
            continue;
        }
        witnessed += 1;
        let run = method.unwrap_or_else(|e| panic!("{size}² query {k} {query:?}: {e}"));
        let certificate = &run.smoothed.certificate;
        assert!(certificate.certified, "{size}² query {k}: {certificate:?}");
        let length = run.smoothed.trajectory.length();
        // Never longer than the grid's 8-connected path by more than its own slack, and never
        // shorter than the straight line.
        assert!(
            length >= query.start.distance(query.goal) - 1e-9 && length <= grid.length * 1.01,
            "{size}² query {k}: method {length} m, grid {} m",
            grid.length
        );
    }
    assert!(
        witnessed >= 2,
        "{size}²: only {witnessed} queries have a grid path"
    );
}

#[test]
fn speckle_1000_finds_every_path_the_grid_finds() {
    finds_a_certified_path_whenever_the_grid_does(1000, 7);
}

#[test]
fn speckle_2000_finds_every_path_the_grid_finds() {
    finds_a_certified_path_whenever_the_grid_does(2000, 8);
}
