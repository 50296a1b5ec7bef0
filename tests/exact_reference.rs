//! The exact reference (src/reference) against the third-party numbers of
//! maps/generated/map_s{1,2,3}.json (R = 0.5 m, 0.1 m/px). For every query the bracket is at
//! most 0.2 % wide and its path is collision-free in the pixel-square model, by the sampling
//! certifier and by the exact segment clearance.
//!
//! **The published `shortest_length_m` is not the optimum of that model.** On all 15 queries
//! a certified path (clearance ≥ R + 1e-7 m by both checks) is 6 mm – 64 mm *shorter* than it,
//! about 0.018 m per radian the path turns (as if the radius were ~2 cm larger, or the arcs
//! coarsely circumscribed). The published pair is consistent with a looser bracket:
//! `lower_bound_m ≤ exact_lower ≤ exact_upper ≤ shortest_length_m`, which is what is asserted
//! here (to the JSON's 1e-4 m rounding). Issue 13 asked for `exact_upper ≥ shortest − 1e-4`;
//! that cannot hold without an invalid path, so it is reported instead of asserted.

use std::path::Path;

use gullpath::certify::certify;
use gullpath::geometry::Point;
use gullpath::map::{OccupancyMap, Scenario};
use gullpath::reference::ExactReference;
use gullpath::smooth::Trajectory;

fn scenario(k: usize) -> (Scenario, OccupancyMap, serde_json::Value) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/generated");
    let s = Scenario::load(&dir.join(format!("map_s{k}.toml"))).expect("scenario loads");
    let m = s.load_map(&s.load_options()).expect("map loads");
    let j = serde_json::from_slice(&std::fs::read(dir.join(format!("map_s{k}.json"))).unwrap())
        .expect("json parses");
    (s, m, j)
}

fn point(v: &serde_json::Value) -> Point {
    Point::new(v[0].as_f64().unwrap(), v[1].as_f64().unwrap())
}

#[test]
fn brackets_hold_the_published_optima_and_paths_are_certified() {
    let mut worst_gap = 0.0f64;
    let mut worst_width = 0.0f64;
    let mut failures = Vec::new();
    for k in 1..=3 {
        let (s, map, json) = scenario(k);
        let r = s.robot_radius;
        assert_eq!(r, json["robot_radius"].as_f64().unwrap());
        let reference = ExactReference::new(&map, r).expect("reference builds");
        eprintln!(
            "map_s{k}: (upper corners, lower corners, crack edges, convex corners) = {:?}",
            reference.sizes()
        );
        let queries = json["queries"].as_array().unwrap();
        assert_eq!(queries.len(), 5);
        for (qi, q) in queries.iter().enumerate() {
            let (start, goal) = (point(&q["start"]), point(&q["goal"]));
            assert_eq!((start, goal), (s.queries[qi].start, s.queries[qi].goal));
            let shortest = q["shortest_length_m"].as_f64().unwrap();
            let b = reference
                .query(start, goal)
                .unwrap_or_else(|e| panic!("map_s{k} query {qi}: {e}"));
            let tag = format!(
                "map_s{k} q{qi}: [{}, {}] vs {shortest}",
                b.lower_m, b.upper_m
            );
            let length: f64 = b.points.windows(2).map(|w| w[0].distance(w[1])).sum();
            let c = certify(&Trajectory::polyline(&b.points), &map, r);
            // An independent exact check: every segment's distance to every pixel square.
            let exact_clearance = b
                .points
                .windows(2)
                .map(|w| map.segment_clearance(w[0], w[1], r + 1.0))
                .fold(f64::INFINITY, f64::min);
            let turning: f64 = b
                .points
                .windows(3)
                .map(|w| {
                    let (u, v) = (w[1] - w[0], w[2] - w[1]);
                    u.perp_dot(v).atan2(u.dot(v)).abs()
                })
                .sum();
            eprintln!(
                "{tag}: width {:.3e} m ({:.4} %), upper - shortest {:+.2e}, turning {turning:.3} rad, \
                 (shortest - upper)/turning {:.4} m, clearance {:.9} (exact {:.9}), {} checked",
                b.width_m(),
                100.0 * b.rel_width(),
                b.upper_m - shortest,
                (shortest - b.upper_m) / turning,
                c.min_clearance_m,
                exact_clearance,
                b.checked_edges
            );
            let published_lower = q["lower_bound_m"].as_f64().unwrap();
            let ok = published_lower <= b.lower_m + 1e-4
                && b.lower_m <= b.upper_m
                && b.upper_m <= shortest + 1e-4
                && b.rel_width() <= 0.002
                && (b.points[0], *b.points.last().unwrap()) == (start, goal)
                && (length - b.upper_m).abs() < 1e-9
                && c.certified
                && exact_clearance >= r;
            if !ok {
                failures.push(tag);
            }
            worst_gap = worst_gap.max((b.upper_m - shortest).abs());
            worst_width = worst_width.max(b.rel_width());
        }
    }
    eprintln!("max |upper - shortest| = {worst_gap:.3e} m, max rel width = {worst_width:.3e}");
    assert!(failures.is_empty(), "{failures:#?}");
}

/// A random map of wobbly blobs on a 48×36 grid at 0.25 m/px (as in tests/properties.rs).
fn blob_map(blobs: &[(f64, f64, f64, f64, f64)]) -> OccupancyMap {
    let (w, h, res) = (48usize, 36usize, 0.25);
    let mut occ = vec![false; w * h];
    for row in 0..h {
        for col in 0..w {
            let p = Point::new((col as f64 + 0.5) * res, ((h - row) as f64 - 0.5) * res);
            occ[row * w + col] = blobs.iter().any(|&(cx, cy, r, wobble, phase)| {
                let d = p - Point::new(cx, cy);
                let a = d.y.atan2(d.x);
                d.length()
                    < r * (1.0 + wobble * (3.0 * a + phase).sin() + 0.3 * wobble * (7.0 * a).cos())
            });
        }
    }
    OccupancyMap::new(Path::new("blobs"), w, h, res, Point::ZERO, occ).unwrap()
}

/// Finer arcs only tighten the bracket: every lower bound stays below every upper bound, and
/// the brackets nest towards one value.
#[test]
fn brackets_of_different_segmentations_are_consistent() {
    use gullpath::reference::ReferenceParams;
    let (s, map, _) = scenario(2);
    let q = s.queries[3];
    let brackets: Vec<_> = [2usize, 4, 8, 17, 34]
        .iter()
        .map(|&m| {
            let params = ReferenceParams {
                steps: Some(m),
                ..ReferenceParams::default()
            };
            let b = ExactReference::with_params(&map, s.robot_radius, &params)
                .unwrap()
                .query(q.start, q.goal)
                .unwrap();
            eprintln!(
                "m = {m}: [{}, {}], width {:.3e}",
                b.lower_m,
                b.upper_m,
                b.width_m()
            );
            b
        })
        .collect();
    let best_upper = brackets
        .iter()
        .map(|b| b.upper_m)
        .fold(f64::INFINITY, f64::min);
    let best_lower = brackets.iter().map(|b| b.lower_m).fold(0.0, f64::max);
    assert!(best_lower <= best_upper);
    for w in brackets.windows(2) {
        assert!(w[1].width_m() <= w[0].width_m() + 1e-9);
    }
}

mod properties {
    use super::*;
    use gullpath::reference::{QueryError, ReferenceParams};
    use proptest::prelude::*;

    fn blobs() -> impl Strategy<Value = Vec<(f64, f64, f64, f64, f64)>> {
        prop::collection::vec(
            (
                0.0..12.0f64,
                0.0..9.0f64,
                0.3..2.5f64,
                0.0..0.6f64,
                0.0..6.3f64,
            ),
            1..6,
        )
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(
            std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(48)
        ))]

        #[test]
        fn lower_never_exceeds_upper_and_the_upper_path_is_certified(
            b in blobs(),
            r in 0.1..0.8f64,
            steps in prop::option::of(1usize..8),
            ends in prop::collection::vec((0.0..12.0f64, 0.0..9.0f64), 8),
        ) {
            let map = blob_map(&b);
            let params = ReferenceParams { steps, ..ReferenceParams::default() };
            let Ok(reference) = ExactReference::with_params(&map, r, &params) else {
                return Ok(());
            };
            let free: Vec<Point> = ends
                .iter()
                .map(|&(x, y)| Point::new(x, y))
                .filter(|&p| map.clearance(p, r + 1.0) >= r)
                .collect();
            for pair in free.windows(2) {
                match reference.query(pair[0], pair[1]) {
                    Ok(bracket) => {
                        prop_assert!(bracket.lower_m <= bracket.upper_m, "{bracket:?}");
                        // No path can be shorter than the straight line.
                        prop_assert!(bracket.upper_m >= pair[0].distance(pair[1]) - 1e-9);
                        let c = certify(&Trajectory::polyline(&bracket.points), &map, r);
                        prop_assert!(c.certified, "{bracket:?} {c:?}");
                    }
                    Err(QueryError::Disconnected | QueryError::UpperUnavailable { .. }) => {}
                    Err(e) => prop_assert!(false, "{e}"),
                }
            }
        }
    }
}

/// Tightening (issue 13 item 3) of the method's optimized path on the generated queries and
/// scenarios 1–3: never longer than the input, never below the exact lower bound, certified
/// collision-free (sampling certifier with the distance field, and the exact segment
/// clearance), and equal to the exact upper bound (to 0.5 %) wherever the method's route is in
/// the optimum's homotopy class. On 2 of the 26 queries it is not (map_s2 q3: +32 %, map_s3
/// q1: +6 %; the mDP configuration space at ε = 2R closes the optimum's passage, issue 13
/// item 2), and tightening keeps the class by design, so 24/26 = 92 % are within 0.5 %:
/// asserted ≥ 90 %.
#[test]
fn tightening_is_certified_and_close_to_the_exact_upper() {
    use gullpath::map::DistanceField;
    use gullpath::pipeline::{MethodConfig, NoObserver, certify_polyline, plan, prepare};
    use gullpath::reference::tighten;
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("maps");
    let files: Vec<_> = (1..=3)
        .map(|k| root.join(format!("generated/map_s{k}.toml")))
        .chain((1..=3).map(|k| root.join(format!("scenario{k}.toml"))))
        .collect();
    let mut ratios = Vec::new();
    let mut failures = Vec::new();
    for file in &files {
        let s = Scenario::load(file).expect("scenario loads");
        let map = s.load_map(&s.load_options()).expect("map loads");
        let r = s.robot_radius;
        let eps = s.epsilon.resolve(r);
        let field = DistanceField::new(&map);
        let reference = ExactReference::new(&map, r).expect("reference builds");
        let prepared = prepare(&map, eps, r).expect("prepares");
        let mut config = MethodConfig::new(r);
        config.epsilon = s.epsilon;
        for (qi, &q) in s.queries.iter().enumerate() {
            let run = plan(&prepared, &map, q, &config, &mut NoObserver).expect("plans");
            let input = run.best().points.clone();
            let input_len: f64 = input.windows(2).map(|w| w[0].distance(w[1])).sum();
            let b = reference.query(q.start, q.goal).expect("bracket");
            let t = tighten(&reference, &input).expect("tightens");
            let length: f64 = t.points.windows(2).map(|w| w[0].distance(w[1])).sum();
            let certified = certify_polyline(&t.points, &map, &field, r).certified;
            let exact = t
                .points
                .windows(2)
                .map(|w| map.segment_clearance(w[0], w[1], r + 1.0))
                .fold(f64::INFINITY, f64::min);
            let ratio = t.length_m / b.upper_m;
            let tag = format!(
                "{} q{qi}: input {input_len:.4}, tightened {:.4}, bracket [{:.4}, {:.4}], \
                 ratio {ratio:.5}, clearance {exact:.9}",
                s.name, t.length_m, b.lower_m, b.upper_m
            );
            eprintln!("{tag}");
            let ok = t.length_m <= input_len + 1e-9
                && t.length_m >= b.lower_m - 1e-9
                && (length - t.length_m).abs() < 1e-9
                && (t.points[0], *t.points.last().unwrap()) == (q.start, q.goal)
                && certified
                && exact >= r;
            if !ok {
                failures.push(tag);
            }
            ratios.push(ratio);
        }
    }
    let n = ratios.len();
    let close = ratios.iter().filter(|&&x| x <= 1.005).count();
    let mean = ratios.iter().sum::<f64>() / n as f64;
    let worst = ratios.iter().copied().fold(0.0, f64::max);
    eprintln!("tightened / upper: mean {mean:.5}, worst {worst:.5}, {close}/{n} within 0.5 %");
    assert!(failures.is_empty(), "{failures:#?}");
    assert!(close as f64 >= 0.90 * n as f64, "{close}/{n}");
}

/// Scenario 3 after its obstacles appear: the optimum's homotopy class is the 6th by
/// midpoint-route length, outside the K = 4 the paper optimises. Ranked by their funnel
/// optimum (the default), the method reaches the exact optimum; the paper's order does not.
#[test]
fn corridors_ranked_by_funnel_reach_scenario_3s_updated_optimum() {
    use gullpath::geometry::Polygon;
    use gullpath::pipeline::{MethodConfig, NoObserver, plan, prepare};
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/scenario3.toml");
    let s = Scenario::load(&file).expect("scenario loads");
    let added: Vec<Polygon> = s
        .added_obstacles
        .iter()
        .map(|ring| Polygon::new(ring.clone(), vec![]))
        .collect();
    let map = s
        .load_map(&s.load_options())
        .expect("map loads")
        .with_polygons(&added);
    let r = s.robot_radius;
    let q = s.queries[0];
    let exact = ExactReference::new(&map, r)
        .expect("reference builds")
        .query(q.start, q.goal)
        .expect("a path");
    let prepared = prepare(&map, s.epsilon.resolve(r), r).expect("prepares");
    let mut config = MethodConfig::new(r);
    config.epsilon = s.epsilon;
    let run = plan(&prepared, &map, q, &config, &mut NoObserver).expect("a path");
    assert!(run.smoothed.certificate.certified);
    let length = run.smoothed.trajectory.length();
    assert!(
        length >= exact.lower_m - 1e-9,
        "{length} below {}",
        exact.lower_m
    );
    assert!(
        length <= 1.001 * exact.upper_m,
        "{length} vs exact {}",
        exact.upper_m
    );
    // The paper's midpoint order misses the class: its best corridor is > 1 % longer.
    let midpoint =
        gullpath::route::homotopy_routes(&prepared.maklink, q.start, q.goal, 4).expect("routes");
    let best_midpoint = midpoint
        .iter()
        .map(|c| gullpath::optimize::funnel::corridor_optimum(&prepared.maklink, c).length)
        .fold(f64::INFINITY, f64::min);
    assert!(best_midpoint > 1.01 * exact.upper_m, "{best_midpoint}");
}
