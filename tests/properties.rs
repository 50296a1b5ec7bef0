//! Property tests for the geometric invariants of stages 1–2 on random obstacle maps:
//! contours are simple rings without repeated points, mDP polygons are simple and enclose every
//! contour point (and the contour region), and inflated polygons keep the robot radius.

use std::path::Path;

use gullpath::approx::{InflateParams, approximate_obstacle, inflate};
use gullpath::geometry::{EPS, Point, Polygon, region_within, ring_edges, ring_is_simple};
use gullpath::map::{OccupancyMap, trace_contours};
use proptest::prelude::*;

/// A random map: a few wobbly blobs (some touching the border, some overlapping) on a
/// 48×36 grid at 0.25 m/px.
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

/// 48 cases per property unless `PROPTEST_CASES` asks for more (e.g. a long local run).
fn cases() -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(48)
}

fn blobs() -> impl Strategy<Value = Vec<(f64, f64, f64, f64, f64)>> {
    prop::collection::vec(
        (
            0.0..12.0f64,
            0.0..9.0f64,
            0.3..3.5f64,
            0.0..0.6f64,
            0.0..6.3f64,
        ),
        1..6,
    )
}

/// A random map of thick polylines (thin, bent obstacles: hooks, slivers, narrow notches),
/// on the same grid as [`blob_map`].
fn stroke_map(strokes: &[(Vec<(f64, f64)>, f64)]) -> OccupancyMap {
    let (w, h, res) = (48usize, 36usize, 0.25);
    let mut occ = vec![false; w * h];
    for row in 0..h {
        for col in 0..w {
            let p = Point::new((col as f64 + 0.5) * res, ((h - row) as f64 - 0.5) * res);
            occ[row * w + col] = strokes.iter().any(|(pts, width)| {
                pts.windows(2).any(|s| {
                    let (a, b) = (Point::new(s[0].0, s[0].1), Point::new(s[1].0, s[1].1));
                    gullpath::geometry::distance_point_segment(p, a, b) < *width
                })
            });
        }
    }
    OccupancyMap::new(Path::new("strokes"), w, h, res, Point::ZERO, occ).unwrap()
}

fn strokes() -> impl Strategy<Value = Vec<(Vec<(f64, f64)>, f64)>> {
    let stroke = (prop::collection::vec((0.0..12.0f64, 0.0..9.0f64), 2..7), 0.1..0.6f64);
    prop::collection::vec(stroke, 1..4)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    #[test]
    fn contours_are_simple_rings_without_repeats(b in blobs()) {
        let m = blob_map(&b);
        for o in trace_contours(&m) {
            for ring in std::iter::once(&o.outer).chain(&o.holes) {
                prop_assert!(ring_is_simple(ring, EPS));
                let mut pts: Vec<(i64, i64)> = ring.iter().map(|p| ((p.x * 1e6) as i64, (p.y * 1e6) as i64)).collect();
                pts.sort_unstable();
                pts.dedup();
                prop_assert_eq!(pts.len(), ring.len());
            }
        }
    }

    #[test]
    fn mdp_is_simple_and_encloses_every_contour_point(b in blobs(), eps in 0.05..3.0f64) {
        let m = blob_map(&b);
        for o in trace_contours(&m) {
            let a = approximate_obstacle(&o, eps, &m.bounds()).unwrap();
            prop_assert!(ring_is_simple(&a.mdp.exterior, EPS), "not simple at ε {}", eps);
            prop_assert!(region_within(&o.outer, &a.mdp.exterior, EPS), "{:?} misses the contour", a.construction);
            for hole in &a.mdp.holes {
                prop_assert!(ring_is_simple(hole, EPS));
                // A kept hole lies within one of the obstacle's traced holes (free space only shrinks).
                prop_assert!(o.holes.iter().any(|h| region_within(hole, h, EPS)));
            }
        }
    }

    #[test]
    fn mdp_encloses_thin_bent_obstacles(st in strokes(), eps in 0.05..3.0f64) {
        let m = stroke_map(&st);
        for o in trace_contours(&m) {
            let a = approximate_obstacle(&o, eps, &m.bounds()).unwrap();
            prop_assert!(ring_is_simple(&a.mdp.exterior, EPS), "not simple at ε {}", eps);
            prop_assert!(region_within(&o.outer, &a.mdp.exterior, EPS), "{:?} misses the contour", a.construction);
            for hole in &a.mdp.holes {
                prop_assert!(o.holes.iter().any(|h| region_within(hole, h, EPS)));
            }
        }
    }

    #[test]
    fn inflated_polygons_keep_the_radius(b in blobs(), eps in 0.1..2.0f64, r in 0.05..1.0f64) {
        let m = blob_map(&b);
        let polys: Vec<Polygon> = trace_contours(&m)
            .iter()
            .map(|o| approximate_obstacle(o, eps, &m.bounds()).unwrap().mdp)
            .collect();
        let cs = inflate(&polys, m.bounds(), &InflateParams::new(r)).unwrap();
        for o in &cs.obstacles {
            for ring in std::iter::once(&o.polygon.exterior).chain(&o.polygon.holes) {
                for (a, q) in ring_edges(ring) {
                    for s in 0..8 {
                        let p = a + (q - a) * (s as f64 / 8.0);
                        let d = m.distance_to_occupied(p, r + 0.5);
                        prop_assert!(d >= r, "{:?} is {} m from an obstacle, R = {}", p, d, r);
                    }
                }
            }
        }
        // Every mDP polygon is inside the c-space obstacles.
        for p in &polys {
            prop_assert!(cs.obstacles.iter().any(|o| region_within(&p.exterior, &o.polygon.exterior, 1e-6)));
        }
    }
}
