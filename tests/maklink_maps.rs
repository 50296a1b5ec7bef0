//! Stages 3–4 end to end on the generated maps (R = 0.5 m): the Maklink lines and route
//! segments keep the robot radius from every obstacle pixel square, cells are convex and tile
//! the free space, lines never cross each other or an obstacle, and every query has a route.

use std::path::Path;

use gullpath::geometry::{Point, segments_cross};
use gullpath::map::{OccupancyMap, Scenario};
use gullpath::pipeline::prepare;

fn scenario(k: usize) -> (Scenario, OccupancyMap) {
    let path = format!(
        "{}/maps/generated/map_s{k}.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let s = Scenario::load(Path::new(&path)).unwrap();
    let m = s.load_map(&s.load_options()).unwrap();
    (s, m)
}

/// Samples the segment every 5 cm and checks the exact clearance to the obstacle squares.
fn keeps_clearance(map: &OccupancyMap, a: Point, b: Point, r: f64) -> Result<(), String> {
    let n = ((b - a).length() / 0.05).ceil().max(1.0) as usize;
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
fn lines_cells_and_routes_on_the_generated_maps() {
    for k in 1..=3 {
        let (s, map) = scenario(k);
        let r = s.robot_radius;
        let prepared = prepare(&map, s.epsilon.resolve(r), r).unwrap();
        for (qi, q) in s.queries.iter().enumerate() {
            let routes =
                gullpath::route::homotopy_routes(&prepared.maklink, q.start, q.goal, 1).unwrap();

            let m = &prepared.maklink;
            if qi == 0 {
                m.check(1e-9, 1e-6)
                    .unwrap_or_else(|e| panic!("map {k}: {e}"));
                for l in &m.lines {
                    keeps_clearance(&map, l.a, l.b, r)
                        .unwrap_or_else(|e| panic!("map {k} line: {e}"));
                }
                for (i, l) in m.lines.iter().enumerate() {
                    for o in &m.lines[i + 1..] {
                        assert!(
                            !segments_cross(l.a, l.b, o.a, o.b, 1e-9),
                            "map {k}: lines cross"
                        );
                    }
                    for free in prepared.cspace.free.iter() {
                        for (c, d) in free.edges() {
                            assert!(
                                !segments_cross(l.a, l.b, c, d, 1e-9),
                                "map {k}: line {:?}-{:?} through obstacle edge {c:?}-{d:?}",
                                l.a,
                                l.b
                            );
                        }
                    }
                }
            }
            let route = routes
                .first()
                .unwrap_or_else(|| panic!("map {k} query {qi}: no route"));
            for w in route.waypoints.windows(2) {
                keeps_clearance(&map, w[0], w[1], r)
                    .unwrap_or_else(|e| panic!("map {k} query {qi} route: {e}"));
            }
            assert_eq!(route.waypoints.len(), route.lines.len() + 2);
        }
    }
}

/// The visibility-graph reference on the configuration space is never shorter than the exact
/// pixel-model optimum's lower bound (that would mean a collision), and no corridor's exact
/// optimum is shorter than the reference.
#[test]
fn references_are_consistent_with_the_exact_optima() {
    for k in 1..=3 {
        let (s, map) = scenario(k);
        let path = format!(
            "{}/maps/generated/map_s{k}.json",
            env!("CARGO_MANIFEST_DIR")
        );
        let exact: serde_json::Value =
            serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap();
        let r = s.robot_radius;
        let prepared = prepare(&map, s.epsilon.resolve(r), r).unwrap();
        for (qi, q) in s.queries.iter().enumerate() {
            let routes =
                gullpath::route::homotopy_routes(&prepared.maklink, q.start, q.goal, 3).unwrap();
            let planned = gullpath::pipeline::evaluate(
                &prepared,
                gullpath::map::Query {
                    start: q.start,
                    goal: q.goal,
                },
                &routes,
            );
            let reference = planned.cspace_optimum.as_ref().expect("connected").length;
            let lower = exact["queries"][qi]["lower_bound_m"].as_f64().unwrap();
            assert!(
                reference >= lower,
                "map {k} query {qi}: reference {reference} < {lower}"
            );
            for (c, o) in routes.iter().zip(&planned.corridor_optima) {
                assert!(
                    o.length >= reference - 1e-9,
                    "map {k} query {qi}: corridor below reference"
                );
                assert!(o.length <= c.length + 1e-12);
            }
            for w in planned.cspace_optimum.as_ref().unwrap().points.windows(2) {
                keeps_clearance(&map, w[0], w[1], r)
                    .unwrap_or_else(|e| panic!("map {k} query {qi} reference: {e}"));
            }
        }
    }
}
