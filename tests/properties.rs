//! Property tests for the geometric invariants of stages 1–2 on random obstacle maps:
//! contours are simple rings without repeated points, mDP polygons are simple and enclose every
//! contour point (and the contour region), and inflated polygons keep the robot radius; Maklink
//! lines and cells are valid, also after a local update; optimized paths stay free.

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
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(48)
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
    let stroke = (
        prop::collection::vec((0.0..12.0f64, 0.0..9.0f64), 2..7),
        0.1..0.6f64,
    );
    prop::collection::vec(stroke, 1..4)
}

/// Every obstacle's mDP polygon is simple and contains its contour region; every kept hole is
/// simple and lies within one of the obstacle's traced holes (free space only shrinks).
fn check_mdp(m: &OccupancyMap, eps: f64) -> Result<(), TestCaseError> {
    for o in trace_contours(m) {
        let a = approximate_obstacle(&o, eps, &m.bounds()).unwrap();
        prop_assert!(
            ring_is_simple(&a.mdp.exterior, EPS),
            "not simple at ε {}",
            eps
        );
        prop_assert!(
            region_within(&o.outer, &a.mdp.exterior, EPS),
            "{:?} misses the contour",
            a.construction
        );
        for hole in &a.mdp.holes {
            prop_assert!(ring_is_simple(hole, EPS));
            prop_assert!(o.holes.iter().any(|h| region_within(hole, h, EPS)));
        }
    }
    Ok(())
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
        check_mdp(&blob_map(&b), eps)?;
    }

    #[test]
    fn mdp_encloses_thin_bent_obstacles(st in strokes(), eps in 0.05..3.0f64) {
        check_mdp(&stroke_map(&st), eps)?;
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

/// Random polygon sets for the Maklink decomposition: boxes, triangles and L shapes (concave),
/// some touching or overlapping (merged by the union), some nearly collinear, some on the walls.
fn polygon_set() -> impl Strategy<Value = Vec<Polygon>> {
    let shape = (
        0u8..3,
        0.0..20.0f64,
        0.0..12.0f64,
        0.3..4.0f64,
        0.3..4.0f64,
        -0.2..0.2f64,
    );
    prop::collection::vec(shape, 0..14).prop_map(|shapes| {
        shapes
            .into_iter()
            .map(|(kind, x, y, w, h, skew)| {
                let p = |dx: f64, dy: f64| Point::new(x + dx + skew * dy, y + dy);
                let ring = match kind {
                    0 => vec![p(0., 0.), p(w, 0.), p(w, h), p(0., h)],
                    1 => vec![p(0., 0.), p(w, 0.), p(w * 0.5, h)],
                    _ => vec![
                        p(0., 0.),
                        p(w, 0.),
                        p(w, h * 0.3),
                        p(w * 0.3, h * 0.3),
                        p(w * 0.3, h),
                        p(0., h),
                    ],
                };
                Polygon::new(ring, vec![])
            })
            .collect()
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    #[test]
    fn maklink_cells_are_convex_and_tile_and_lines_are_free(polys in polygon_set(), r in 0.0..0.4f64) {
        use gullpath::geometry::{Rect, segments_cross};
        let ws = Rect::new(Point::ZERO, Point::new(24.0, 16.0));
        let cs = inflate(&polys, ws, &InflateParams::new(r)).unwrap();
        let m = match gullpath::maklink::decompose(&cs) {
            Ok(m) => m,
            Err(gullpath::maklink::MaklinkError::NoFreeSpace) => return Ok(()),
            Err(e) => return Err(TestCaseError::fail(e.to_string())),
        };
        prop_assert!(m.check(1e-9, 1e-6).is_ok(), "{:?}", m.check(1e-9, 1e-6));
        let edges: Vec<(Point, Point)> = cs
            .free
            .iter()
            .flat_map(|p| p.edges().collect::<Vec<_>>())
            .collect();
        for (i, l) in m.lines.iter().enumerate() {
            for o in &m.lines[i + 1..] {
                prop_assert!(!segments_cross(l.a, l.b, o.a, o.b, 1e-9), "lines cross");
            }
            for &(c, d) in &edges {
                prop_assert!(!segments_cross(l.a, l.b, c, d, 1e-9), "line crosses an obstacle edge");
            }
            // The line runs through free space: its midpoint is in a free component.
            let mid = l.midpoint();
            let free = cs
                .free
                .iter()
                .any(|p| p.containment(mid, 1e-9) != gullpath::geometry::Containment::Outside);
            prop_assert!(free, "line midpoint outside the free space");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    #[test]
    fn local_update_gives_a_valid_decomposition(
        polys in polygon_set(),
        (x, y, w, h) in (1.0..22.0f64, 1.0..14.0f64, 0.2..3.0f64, 0.2..3.0f64),
    ) {
        use gullpath::geometry::{Rect, segments_cross};
        let ws = Rect::new(Point::ZERO, Point::new(24.0, 16.0));
        let cs = inflate(&polys, ws, &InflateParams::new(0.0)).unwrap();
        let Ok(before) = gullpath::maklink::decompose(&cs) else { return Ok(()) };
        let extra = Polygon::new(Rect::new(Point::new(x, y), Point::new(x + w, y + h)).ring(), vec![]);
        let (after, _) = before.insert_obstacle(&extra, &cs.workspace).unwrap();
        prop_assert!(after.check(1e-9, 1e-6).is_ok(), "{:?}", after.check(1e-9, 1e-6));
        for (i, l) in after.lines.iter().enumerate() {
            for o in &after.lines[i + 1..] {
                prop_assert!(!segments_cross(l.a, l.b, o.a, o.b, 1e-9), "lines cross: {:?}-{:?} and {:?}-{:?}", l.a, l.b, o.a, o.b);
            }
            // The boolean operations snap coordinates to ~1e-7 m (absorbed by the 1e-6 m margin
            // of the inflation in real use), so the added obstacle is checked to 1e-6 m.
            for (c, d) in extra.edges() {
                prop_assert!(!segments_cross(l.a, l.b, c, d, 1e-6), "line crosses the added obstacle");
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    /// Stage 5 on random fields: the homotopy-distinct corridors have distinct crossing
    /// signatures; iSOA never beats the exact corridor optimum (which is exact: no descent from
    /// random starts beats it); every optimized path stays in the free space (no segment
    /// crosses a free-space boundary edge, every segment midpoint is free).
    #[test]
    fn optimized_paths_stay_free_and_never_beat_the_exact_optimum(
        polys in polygon_set(),
        r in 0.0..0.4f64,
        (sx, sy, tx, ty) in (0.5..23.5f64, 0.5..15.5f64, 0.5..23.5f64, 0.5..15.5f64),
        seed in 0u64..1000,
    ) {
        use gullpath::geometry::{Containment, Rect, segments_cross};
        use gullpath::optimize::seagull::SeagullParams;
        use gullpath::optimize::funnel::coordinate_descent;
        use gullpath::optimize::{Optimizer, optimize_corridors};
        use gullpath::route::{homotopy::signature, homotopy_routes};
        let ws = Rect::new(Point::ZERO, Point::new(24.0, 16.0));
        let cs = inflate(&polys, ws, &InflateParams::new(r)).unwrap();
        let Ok(m) = gullpath::maklink::decompose(&cs) else { return Ok(()) };
        let (s, t) = (Point::new(sx, sy), Point::new(tx, ty));
        let Ok(routes) = homotopy_routes(&m, s, t, 4) else { return Ok(()) };
        let sigs: Vec<_> = routes.iter().map(|c| signature(&m, &c.waypoints)).collect();
        for (i, a) in sigs.iter().enumerate() {
            for b in &sigs[i + 1..] {
                prop_assert_ne!(a, b, "two corridors in one class");
            }
        }
        let edges: Vec<(Point, Point)> = cs
            .free
            .iter()
            .flat_map(|p| p.edges().collect::<Vec<_>>())
            .collect();
        let exact = optimize_corridors(&m, &routes, &Optimizer::Exact, seed, false);
        let isoa = optimize_corridors(&m, &routes, &Optimizer::Isoa(SeagullParams::isoa()), seed, false);
        for ((e, i), c) in exact.runs.iter().zip(&isoa.runs).zip(&routes) {
            prop_assert!(i.length >= e.length - 1e-9, "iSOA {} below the exact {}", i.length, e.length);
            for start in [0.0, 0.5, 1.0] {
                let cd = coordinate_descent(&m, c, vec![start; c.lines.len()]);
                prop_assert!(cd.length >= e.length - 1e-7, "descent {} beats the exact {}", cd.length, e.length);
            }
            for path in [&e.points, &i.points] {
                for w in path.windows(2) {
                    for &(a, b) in &edges {
                        prop_assert!(!segments_cross(w[0], w[1], a, b, 1e-9), "segment crosses an obstacle edge");
                    }
                    let mid = (w[0] + w[1]) / 2.0;
                    let free = cs.free.iter().any(|p| p.containment(mid, 1e-7) != Containment::Outside);
                    prop_assert!(free, "segment midpoint {mid:?} is not free");
                }
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    /// Stage 6 on random polylines (open space): curved pieces keep κ ≤ κ_max, curved
    /// neighbours meet with one tangent (jump < 1e-6 rad), the curve passes through every
    /// waypoint with the asked headings, and only curvature or reversal make a piece straight.
    #[test]
    fn smoothed_polylines_keep_the_bound_and_g1_joints(
        pts in prop::collection::vec((0.0..30.0f64, 0.0..30.0f64), 2..12),
        kappa in 0.2..6.0f64,
        headings in (prop::option::of(-4.0..4.0f64), prop::option::of(-4.0..4.0f64)),
    ) {
        use gullpath::geometry::cross;
        use gullpath::smooth::{FallbackReason, SmoothParams, smooth};
        let path: Vec<Point> = pts.iter().map(|&(x, y)| Point::new(x, y)).collect();
        let mut params = SmoothParams::new(kappa);
        (params.start_heading, params.goal_heading) = headings;
        let t = smooth(&path, &params, |_, _| true);
        prop_assert_eq!(t.pieces.len(), t.waypoints.len().saturating_sub(1));
        let angle = |a: Point, b: Point| cross(a, b).atan2(a.dot(b)).abs();
        for (k, p) in t.pieces.iter().enumerate() {
            prop_assert_eq!(p.curve.control[0], t.waypoints[k]);
            prop_assert_eq!(p.curve.control[3], t.waypoints[k + 1]);
            match p.fallback {
                None => prop_assert!(p.max_curvature <= kappa + 1e-12, "piece {} κ {}", k, p.max_curvature),
                Some(r) => prop_assert!(matches!(r, FallbackReason::Curvature | FallbackReason::Reversal)),
            }
        }
        for w in t.pieces.windows(2) {
            if w[0].fallback.is_none() && w[1].fallback.is_none() {
                prop_assert!(angle(w[0].curve.velocity(1.0), w[1].curve.velocity(0.0)) < 1e-6);
            }
        }
        let heading = |a: f64| Point::new(a.cos(), a.sin());
        if let (Some(h), Some(first)) = (headings.0, t.pieces.first())
            && first.fallback.is_none()
        {
            prop_assert!(angle(first.curve.velocity(0.0), heading(h)) < 1e-9);
        }
        if let (Some(h), Some(last)) = (headings.1, t.pieces.last())
            && last.fallback.is_none()
        {
            prop_assert!(angle(last.curve.velocity(1.0), heading(h)) < 1e-9);
        }
    }

    /// Stage 6 among random obstacles: the visibility-graph path between random points, smoothed
    /// with the free-space check, stays in the free space at every 1 cm sample.
    #[test]
    fn smoothed_paths_stay_in_the_free_space(
        polys in polygon_set(),
        r in 0.0..0.4f64,
        (sx, sy, tx, ty) in (0.5..23.5f64, 0.5..15.5f64, 0.5..23.5f64, 0.5..15.5f64),
        kappa in 0.5..6.0f64,
    ) {
        use gullpath::baselines::VisibilityGraph;
        use gullpath::geometry::{Containment, Rect};
        use gullpath::smooth::{SmoothParams, smooth};
        let ws = Rect::new(Point::ZERO, Point::new(24.0, 16.0));
        let cs = inflate(&polys, ws, &InflateParams::new(r)).unwrap();
        let vg = VisibilityGraph::new(&cs.free, &cs.workspace);
        let (s, t) = (Point::new(sx, sy), Point::new(tx, ty));
        let free = |p: Point| cs.free.iter().any(|f| f.containment(p, 1e-7) != Containment::Outside);
        if !free(s) || !free(t) {
            return Ok(());
        }
        let Some(path) = vg.shortest_path(s, t) else { return Ok(()) };
        let traj = smooth(&path.points, &SmoothParams::new(kappa), |a, b| vg.segment_is_free(a, b));
        for p in traj.sample(0.01) {
            prop_assert!(free(p), "{:?} left the free space", p);
        }
    }
}
