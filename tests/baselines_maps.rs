//! The baselines on the generated maps (R = 0.5 m): every path keeps the robot radius from
//! every obstacle pixel square (exact segment clearance); the three optimal grid planners agree;
//! no sampling-planner path is shorter than the map's `lower_bound_m` (which would mean a
//! collision); BIT* is shorter than RRT on average; D* Lite's repair after an added obstacle
//! equals A* on the updated grid with fewer expansions than planning again. Moving AI: the
//! optimal grid planners match the `.scen` optima on the first lines of each benchmark.

use std::path::Path;

use gullpath::baselines::movingai_check::{check, parse_scen};
use gullpath::baselines::planner::{dstar_replan, run};
use gullpath::baselines::{Baseline, Grid, Limits};
use gullpath::geometry::{Point, Polygon};
use gullpath::map::{LoadOptions, OccupancyMap, Scenario};

fn scenario(k: usize) -> (Scenario, OccupancyMap, serde_json::Value) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/generated");
    let s = Scenario::load(&dir.join(format!("map_s{k}.toml"))).unwrap();
    let m = s.load_map(&s.load_options()).unwrap();
    let j = serde_json::from_slice(&std::fs::read(dir.join(format!("map_s{k}.json"))).unwrap())
        .unwrap();
    (s, m, j)
}

fn clearance(map: &OccupancyMap, path: &[Point], r: f64) -> f64 {
    path.windows(2)
        .map(|w| map.segment_clearance(w[0], w[1], r + 1.0))
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn grid_planners_are_collision_free_and_agree() {
    let limits = Limits::default();
    for k in 1..=3 {
        let (s, map, _) = scenario(k);
        let r = s.robot_radius;
        for (qi, q) in s.queries.iter().enumerate() {
            let mut lengths = Vec::new();
            for b in [
                Baseline::Astar,
                Baseline::BidirAstar,
                Baseline::DstarLite,
                Baseline::Bfs,
            ] {
                let out = run(b, &map, r, *q, 1, &limits);
                let path = out
                    .path
                    .unwrap_or_else(|| panic!("map {k} q {qi}: {b:?} found none"));
                assert_eq!(path.first(), Some(&q.start));
                assert_eq!(path.last(), Some(&q.goal));
                let c = clearance(&map, &path, r);
                assert!(c >= r, "map {k} q {qi}: {b:?} clearance {c}");
                lengths.push(out.length);
            }
            assert!(
                (lengths[0] - lengths[1]).abs() < 1e-9 && (lengths[0] - lengths[2]).abs() < 1e-9
            );
            assert!(
                lengths[3] >= lengths[0] - 1e-9,
                "BFS is not shorter than A*"
            );
        }
    }
}

#[test]
fn sampling_planners_are_collision_free_and_bitstar_beats_rrt() {
    let limits = Limits::default();
    let (mut rrt_sum, mut bit_sum, mut pairs) = (0.0, 0.0, 0);
    for k in 1..=3 {
        let (s, map, json) = scenario(k);
        let r = s.robot_radius;
        for (qi, q) in s
            .queries
            .iter()
            .enumerate()
            .take(if k == 1 { 5 } else { 2 })
        {
            let lower = json["queries"][qi]["lower_bound_m"].as_f64().unwrap();
            let mut found = [None, None];
            for (i, b) in [Baseline::Rrt, Baseline::Bitstar].into_iter().enumerate() {
                let out = run(b, &map, r, *q, 7, &limits);
                if let Some(path) = &out.path {
                    let c = clearance(&map, path, r);
                    assert!(c >= r, "map {k} q {qi}: {b:?} clearance {c}");
                    assert!(
                        out.length >= lower - 1e-9,
                        "map {k} q {qi}: {b:?} below the lower bound"
                    );
                    found[i] = Some(out.length);
                }
            }
            if let [Some(a), Some(b)] = found {
                rrt_sum += a;
                bit_sum += b;
                pairs += 1;
            }
        }
    }
    assert!(pairs >= 5, "{pairs} queries solved by both");
    assert!(
        bit_sum < rrt_sum,
        "BIT* {bit_sum} vs RRT {rrt_sum} over {pairs}"
    );
}

#[test]
fn dstar_lite_repairs_after_an_added_obstacle() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/generated/map_s2_added.toml");
    let s = Scenario::load(&path).unwrap();
    let map = s.load_map(&s.load_options()).unwrap();
    let q = &s.queries[0];
    let added: Vec<Polygon> = s
        .added_obstacles
        .iter()
        .map(|ring| Polygon::new(ring.clone(), vec![]))
        .collect();
    let limits = Limits::default();
    let d = dstar_replan(&map, s.robot_radius, *q, &added, &limits).unwrap();
    assert!(d.blocked_cells > 0);
    let first = d.first.path.as_ref().unwrap();
    let repaired = d.replanned.path.as_ref().unwrap();
    assert_ne!(first, repaired, "the obstacle is on the first path");
    // A* from scratch on the grid with the obstacle.
    let mut grid = Grid::from_map(&map, limits.cell, s.robot_radius);
    for p in &added {
        grid.block_polygon(p, s.robot_radius);
    }
    let scratch = gullpath::baselines::planner::run_on_grid(Baseline::Astar, &grid, *q);
    assert!((scratch.length - d.replanned.length).abs() < 1e-9);
    let c = clearance(&map, repaired, s.robot_radius);
    assert!(c >= s.robot_radius);
    // An obstacle discovered near the robot (10 % along its path), as D* Lite is meant for: the
    // repair expands fewer cells than a new search, at 1 m and at 0.1 m cells. (An obstacle far
    // down the path, like the scenario's, can cost the repair more than a new search.)
    for cell in [1.0, 0.1] {
        let limits = Limits {
            cell,
            ..Limits::default()
        };
        let first = dstar_replan(&map, s.robot_radius, *q, &[], &limits).unwrap();
        let path = first.first.path.unwrap();
        let p = path[(path.len() - 1) / 10];
        let near = Polygon::new(
            gullpath::geometry::Rect::new(p - Point::splat(0.8), p + Point::splat(0.8)).ring(),
            vec![],
        );
        let d = dstar_replan(
            &map,
            s.robot_radius,
            *q,
            std::slice::from_ref(&near),
            &limits,
        )
        .unwrap();
        let mut grid = Grid::from_map(&map, cell, s.robot_radius);
        grid.block_polygon(&near, s.robot_radius);
        let scratch = gullpath::baselines::planner::run_on_grid(Baseline::DstarLite, &grid, *q);
        assert!(
            (scratch.length - d.replanned.length).abs() < 1e-9,
            "cell {cell}"
        );
        assert!(
            d.replanned.work < scratch.work,
            "cell {cell}: repair {} vs from scratch {} expansions",
            d.replanned.work,
            scratch.work
        );
    }
}

#[test]
fn moving_ai_optima_are_matched() {
    for name in ["den312d", "AR0011SR", "Berlin_0_256", "64room_000"] {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/movingai");
        let map = Scenario::for_map(&dir.join(format!("{name}.map")))
            .load_map(&LoadOptions {
                resolution: Some(1.0),
                ..LoadOptions::default()
            })
            .unwrap();
        let text = std::fs::read_to_string(dir.join(format!("{name}.map.scen"))).unwrap();
        let mut lines = parse_scen(&text).unwrap();
        lines.truncate(40);
        let grid = Grid::from_pixels(&map);
        for c in check(&grid, &lines) {
            assert_eq!(c.lines, 40);
            if c.optimal {
                assert_eq!(c.mismatches, 0, "{name}: {c:?}");
                let tol = lines.iter().map(|l| l.tolerance).fold(0.0, f64::max);
                assert!(c.worst_difference <= tol, "{name}: {c:?}");
            }
        }
    }
}
