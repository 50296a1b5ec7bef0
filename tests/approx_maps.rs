//! End to end on the project's generated maps (1100×700 px at 0.1 m/px, ~10 irregular
//! obstacles): enclosure by mDP, clearance of the configuration space, and the shape of
//! Tables 1–2.

use std::path::Path;

use gullpath::approx::{Construction, totals};
use gullpath::geometry::{
    Containment, EPS, Point, Polygon, region_within, ring_edges, ring_is_simple,
};
use gullpath::map::{LoadOptions, OccupancyMap, load_map};
use gullpath::pipeline::{PrepareOptions, prepare, prepare_with};

fn map(k: usize) -> OccupancyMap {
    let path = format!("{}/maps/generated/map_s{k}.png", env!("CARGO_MANIFEST_DIR"));
    load_map(Path::new(&path), &LoadOptions::default()).expect("generated map loads")
}

/// Every occupied pixel square lies in (or on) one of the polygons: its four corners and its
/// centre are inside the same polygon, and the polygon's boundary does not enter the square.
fn squares_covered(map: &OccupancyMap, polys: &[Polygon]) -> Result<(), String> {
    let boxes: Vec<_> = polys.iter().map(|p| p.bounding_box().unwrap()).collect();
    for row in 0..map.height() {
        for col in 0..map.width() {
            if !map.is_occupied(row as isize, col as isize) {
                continue;
            }
            let sq = map.pixel_square(row, col);
            let pts = [
                sq.min,
                sq.max,
                Point::new(sq.min.x, sq.max.y),
                Point::new(sq.max.x, sq.min.y),
                (sq.min + sq.max) / 2.0,
            ];
            let covered = polys.iter().zip(&boxes).any(|(p, b)| {
                b.contains(sq.min)
                    && b.contains(sq.max)
                    && pts
                        .iter()
                        .all(|&q| p.containment(q, 1e-9) != Containment::Outside)
                    && region_within(&sq.ring(), &p.exterior, 1e-9)
            });
            if !covered {
                return Err(format!(
                    "pixel ({row}, {col}) at {:?} is not covered",
                    sq.min
                ));
            }
        }
    }
    Ok(())
}

#[test]
fn mdp_polygons_enclose_every_obstacle_pixel() {
    for k in 1..=3 {
        let m = map(k);
        for eps in [0.2, 1.0, 3.0] {
            let p = prepare(&m, eps, 0.5).unwrap();
            for (a, t) in p.approx.iter().zip(&p.obstacles) {
                assert!(
                    ring_is_simple(&a.mdp.exterior, EPS),
                    "map {k} ε {eps}: not simple"
                );
                assert!(
                    region_within(&t.outer, &a.mdp.exterior, EPS),
                    "map {k} ε {eps}: contour pokes out"
                );
            }
            let polys: Vec<Polygon> = p.approx.iter().map(|a| a.mdp.clone()).collect();
            squares_covered(&m, &polys).unwrap_or_else(|e| panic!("map {k} ε {eps}: {e}"));
        }
    }
}

#[test]
fn configuration_space_keeps_the_radius_from_every_obstacle_square() {
    let r = 0.5;
    for k in 1..=3 {
        let m = map(k);
        for eps in [0.3, 2.5] {
            let p = prepare(&m, eps, r).unwrap();
            let mut samples = 0;
            for o in &p.cspace.obstacles {
                for ring in std::iter::once(&o.polygon.exterior).chain(&o.polygon.holes) {
                    for (a, b) in ring_edges(ring) {
                        let n = ((b - a).length() / 0.1).ceil().max(1.0) as usize;
                        for s in 0..n {
                            let q = a + (b - a) * (s as f64 / n as f64);
                            let d = m.distance_to_occupied(q, r + 0.1);
                            assert!(
                                d >= r,
                                "map {k} ε {eps}: boundary point {q:?} is {d} m from an obstacle"
                            );
                            samples += 1;
                        }
                    }
                }
            }
            assert!(samples > 1000);
            if eps == 0.3 {
                // Every obstacle square is inside the configuration-space obstacles too.
                let polys: Vec<Polygon> = p
                    .cspace
                    .obstacles
                    .iter()
                    .map(|o| o.polygon.clone())
                    .collect();
                squares_covered(&m, &polys).unwrap_or_else(|e| panic!("map {k} c-space: {e}"));
            }
        }
    }
}

/// The paper's pipeline (one ε for every obstacle): what Tables 1–2 sweep.
fn paper() -> PrepareOptions {
    PrepareOptions {
        paper: true,
        ..PrepareOptions::default()
    }
}

#[test]
fn vertices_fall_and_redundant_area_rises_with_epsilon() {
    for k in 1..=3 {
        let m = map(k);
        let rows: Vec<(usize, f64)> = [0.2, 0.5, 1.0, 2.0, 3.0]
            .iter()
            .map(|&eps| totals(&prepare_with(&m, eps, 0.5, &paper()).unwrap().approx))
            .collect();
        for w in rows.windows(2) {
            assert!(w[1].0 < w[0].0, "map {k}: vertex counts {rows:?}");
            assert!(w[1].1 > w[0].1, "map {k}: redundant area {rows:?}");
        }
    }
}

#[test]
fn classic_dp_does_not_always_enclose_but_mdp_does() {
    let m = map(1);
    let p = prepare(&m, 1.0, 0.5).unwrap();
    let dp_fails = p
        .approx
        .iter()
        .zip(&p.obstacles)
        .filter(|(a, t)| !region_within(&t.outer, &a.dp, EPS))
        .count();
    assert!(dp_fails > 0, "expected some DP polygon to cut its obstacle");
    // Where mDP is the paper's construction (no edge removed), it never has fewer vertices.
    for a in &p.approx {
        if a.construction == Construction::ShiftedEdges {
            assert!(a.dp_vertices() <= a.mdp_vertices());
        }
    }
}

#[test]
fn border_obstacles_merge_with_the_wall() {
    let path = format!("{}/maps/ros/tb3_sandbox.yaml", env!("CARGO_MANIFEST_DIR"));
    let m = load_map(Path::new(&path), &LoadOptions::default()).unwrap();
    let p = prepare(&m, 0.2, 0.1).unwrap();
    // Unknown space surrounds the arena and touches the border: its polygon reaches the wall.
    let ws = p.cspace.workspace;
    let touches_wall = p
        .cspace
        .obstacles
        .iter()
        .flat_map(|o| o.clipped())
        .any(|c| {
            c.exterior
                .iter()
                .any(|q| (q.x - ws.min.x).abs() < 1e-6 || (q.y - ws.max.y).abs() < 1e-6)
        });
    assert!(touches_wall);
    let grown =
        gullpath::geometry::Rect::new(ws.min - Point::splat(1e-6), ws.max + Point::splat(1e-6));
    for c in p.cspace.obstacles.iter().flat_map(|o| o.clipped()) {
        assert!(
            c.exterior.iter().all(|&q| grown.contains(q)),
            "clipped piece leaves the workspace"
        );
    }
}
