//! The free-space queries of stage 6 (smoother) and the certifier: gullpath's indexes against
//! parry2d's BVH (design.md §7 names parry; issue 14 asks for the measurement). The workloads
//! are the calls the method really makes, recorded from the default plan of every query on
//! scenarios 1–2 and the ROS depot:
//!
//! - `segment_free`: "does a → b stay in the c-space free space?" — the smoother's test on the
//!   optimised path (the paper's pipeline, replanning) and the visibility reference's.
//!   gullpath: [`FreeSpaceIndex::segment_is_free`] (boundary edges in a [`SegmentGrid`] walked
//!   along the segment). parry: the same boundary as one `Polyline`; `bvh_exact` asks its BVH
//!   for the edges whose boxes meet the segment's box and runs gullpath's exact test on them
//!   (touching allowed, corners passed on the free side: the same verdicts); `native` is
//!   parry's own `intersection_test(Segment, Polyline)`, where touching counts as a hit, so it
//!   rejects the segments that graze corners (its verdicts are counted, not used).
//! - `segment_clear`: "is a → b at least R from the pixels?" — the smoother's test on the
//!   tightened path (the default method). gullpath: `OccupancyMap::segment_clearance` (the map's
//!   own grid). parry: `intersection_test(Capsule(a, b, R + 1 µm), Polyline)` over the traced
//!   pixel contours and the border.
//! - `certify`: the certificate of the smoothed trajectory. gullpath: `certify_with_field`
//!   (samples ≤ res/4 apart, the distance field's bounds, exact distances where they matter).
//!   parry: the same samples, each one's distance to the contour polyline.
//!
//! Before timing, every parry verdict and distance is compared with gullpath's; disagreements
//! are printed (the contours close diagonal saddles, so parry sees those pixels as occupied).

use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use gullpath::geometry::{
    Corner, FreeSpaceIndex, Point, Polygon, distance_point_segment, segments_cross, tol,
};
use gullpath::map::{OccupancyMap, Scenario};
use gullpath::pipeline::{MethodConfig, NoObserver, Prepared, plan};
use gullpath::smooth::{Trajectory, smooth};
use parry2d_f64::bounding_volume::Aabb;
use parry2d_f64::math::Pose;
use parry2d_f64::query::{PointQuery, intersection_test};
use parry2d_f64::shape::{Capsule, Polyline, Segment};

/// Scenarios whose queries make the workloads, relative to `maps/`.
const SCENARIOS: [&str; 3] = ["scenario1.toml", "scenario2.toml", "ros/depot.toml"];

/// A closed ring's edges into a parry polyline's vertices and index pairs.
fn push_ring(ring: &[Point], vertices: &mut Vec<Point>, indices: &mut Vec<[u32; 2]>) {
    let base = vertices.len() as u32;
    let n = ring.len() as u32;
    vertices.extend_from_slice(ring);
    indices.extend((0..n).map(|k| [base + k, base + (k + 1) % n]));
}

/// The c-space free space's boundary for parry, with each edge's two corners (free space on
/// the left of prev → p → next) for the exact test.
struct ParryFree {
    polyline: Polyline,
    corners: Vec<Corner>,
}

impl ParryFree {
    fn new(free: &[Polygon]) -> Self {
        let (mut vertices, mut indices, mut corners) = (Vec::new(), Vec::new(), Vec::new());
        for ring in free
            .iter()
            .flat_map(|p| std::iter::once(&p.exterior).chain(&p.holes))
        {
            let n = ring.len();
            corners.extend((0..n).map(|k| Corner {
                p: ring[k],
                prev: ring[(k + n - 1) % n],
                next: ring[(k + 1) % n],
            }));
            push_ring(ring, &mut vertices, &mut indices);
        }
        Self {
            polyline: Polyline::new(vertices, Some(indices)),
            corners,
        }
    }

    /// `FreeSpaceIndex::segment_is_free` with parry's BVH as the index: the same exact test
    /// on the edges whose boxes meet the segment's box.
    fn segment_is_free(&self, p: Point, q: Point) -> bool {
        const TOL: f64 = tol::TOUCH;
        if p.distance(q) <= TOL {
            return true;
        }
        let d = q - p;
        let len = d.length();
        let aabb = Aabb::new(p.min(q) - Point::splat(TOL), p.max(q) + Point::splat(TOL));
        let indices = self.polyline.indices();
        let vertices = self.polyline.vertices();
        let blocked = self.polyline.bvh().intersect_aabb(&aabb).any(|k| {
            let [ia, ib] = indices[k as usize];
            let (a, b) = (vertices[ia as usize], vertices[ib as usize]);
            if segments_cross(p, q, a, b, TOL) {
                return true;
            }
            [ia, ib].into_iter().any(|c| {
                let c = &self.corners[c as usize];
                let t = (c.p - p).dot(d) / (len * len);
                t > TOL / len
                    && t < 1.0 - TOL / len
                    && distance_point_segment(c.p, p, q) <= TOL
                    && !(c.admits(d) && c.admits(-d))
            })
        });
        !blocked
    }

    /// parry's own test: does the closed segment meet the boundary at all?
    fn native_hits(&self, p: Point, q: Point) -> bool {
        intersection_test(
            &Pose::IDENTITY,
            &Segment::new(p, q),
            &Pose::IDENTITY,
            &self.polyline,
        )
        .unwrap_or(true)
    }
}

/// The pixel obstacles' traced contours and the map border as one parry polyline.
fn pixel_polyline(prepared: &Prepared, map: &OccupancyMap) -> Polyline {
    let (mut vertices, mut indices) = (Vec::new(), Vec::new());
    for o in &prepared.obstacles {
        push_ring(&o.outer, &mut vertices, &mut indices);
        for h in &o.holes {
            push_ring(h, &mut vertices, &mut indices);
        }
    }
    push_ring(&map.bounds().ring(), &mut vertices, &mut indices);
    Polyline::new(vertices, Some(indices))
}

/// Whether the capsule of radius `r` around a → b stays off `polyline` (parry's version of
/// `segment_clearance(a, b, ·) ≥ r`).
fn capsule_is_clear(polyline: &Polyline, a: Point, b: Point, r: f64) -> bool {
    !intersection_test(
        &Pose::IDENTITY,
        &Capsule::new(a, b, r),
        &Pose::IDENTITY,
        polyline,
    )
    .unwrap_or(false)
}

/// The certifier's samples of `t` (as `certify` takes them: each piece ≤ `spacing` apart).
fn samples(t: &Trajectory, spacing: f64) -> Vec<Point> {
    t.pieces
        .iter()
        .flat_map(|p| p.curve.sample(spacing))
        .collect()
}

/// parry's certificate: the smallest sample distance to the contours (and the violations).
fn parry_certify(polyline: &Polyline, t: &Trajectory, spacing: f64, r: f64) -> (f64, usize) {
    samples(t, spacing)
        .into_iter()
        .map(|p| polyline.distance_to_local_point(p, false))
        .fold((f64::INFINITY, 0), |(m, v), d| {
            (m.min(d), v + usize::from(d < r))
        })
}

/// One map's recorded workloads and both sides' structures.
struct Workload {
    name: String,
    map: OccupancyMap,
    prepared: Prepared,
    r: f64,
    parry_free: ParryFree,
    pixels: Polyline,
    /// The smoother's c-space tests on the optimised paths.
    free_segments: Vec<(Point, Point)>,
    /// Long segments between reflex corners, as the visibility reference asks (not the
    /// smoother's; there to see whether parry's box-overlap filter holds up on long segments).
    long_segments: Vec<(Point, Point)>,
    /// The smoother's pixel-clearance tests on the tightened paths.
    clear_segments: Vec<(Point, Point)>,
    trajectories: Vec<Trajectory>,
}

fn workload(path: &std::path::Path) -> Workload {
    let s = Scenario::load(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let map = s
        .load_map(&s.load_options())
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut config = MethodConfig::new(s.robot_radius);
    config.epsilon = s.epsilon;
    let prepared = config
        .prepare(&map)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let r = config.robot_radius;
    let res = map.resolution();
    let (free_segments, clear_segments) = (
        std::cell::RefCell::new(Vec::new()),
        std::cell::RefCell::new(Vec::new()),
    );
    let mut trajectories = Vec::new();
    for &q in &s.queries {
        let run = plan(&prepared, &map, q, &config, &mut NoObserver)
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        smooth(&run.best().points, &config.smooth, |a, b| {
            free_segments.borrow_mut().push((a, b));
            prepared.free.segment_is_free(a, b)
        });
        if let Some(t) = &run.tightened {
            smooth(&t.points, &config.smooth, |a, b| {
                clear_segments.borrow_mut().push((a, b));
                map.segment_clearance(a, b, r + res) >= r + tol::SAME_POINT
            });
        }
        trajectories.push(run.smoothed.trajectory);
    }
    let reflex: Vec<Point> = prepared
        .free
        .reflex()
        .iter()
        .map(|&c| prepared.free.corner(c as usize).p)
        .collect();
    // Every pair of reflex corners, thinned to about 3,000 by a fixed stride.
    let pairs = reflex.len() * reflex.len().saturating_sub(1) / 2;
    let stride = (pairs / 3000).max(1);
    let long_segments = (0..reflex.len())
        .flat_map(|i| (i + 1..reflex.len()).map(move |j| (i, j)))
        .step_by(stride)
        .map(|(i, j)| (reflex[i], reflex[j]))
        .collect();
    Workload {
        name: s.name.clone(),
        long_segments,
        parry_free: ParryFree::new(&prepared.cspace.free),
        pixels: pixel_polyline(&prepared, &map),
        map,
        prepared,
        r,
        free_segments: free_segments.into_inner(),
        clear_segments: clear_segments.into_inner(),
        trajectories,
    }
}

/// Compares parry's answers with gullpath's and prints the workload's size and any
/// disagreement.
fn check(w: &Workload) {
    let free: &FreeSpaceIndex = &w.prepared.free;
    let bvh_diff = w
        .free_segments
        .iter()
        .filter(|&&(a, b)| free.segment_is_free(a, b) != w.parry_free.segment_is_free(a, b))
        .count();
    let native_diff = w
        .free_segments
        .iter()
        .filter(|&&(a, b)| free.segment_is_free(a, b) == w.parry_free.native_hits(a, b))
        .count();
    let long_diff = w
        .long_segments
        .iter()
        .filter(|&&(a, b)| free.segment_is_free(a, b) != w.parry_free.segment_is_free(a, b))
        .count();
    let res = w.map.resolution();
    let r = w.r + tol::SAME_POINT;
    let clear_diff = w
        .clear_segments
        .iter()
        .filter(|&&(a, b)| {
            (w.map.segment_clearance(a, b, w.r + res) >= r) != capsule_is_clear(&w.pixels, a, b, r)
        })
        .count();
    let spacing = res / 4.0;
    let cert_diff: f64 = w
        .trajectories
        .iter()
        .map(|t| {
            let g = gullpath::certify::certify_with_field(t, &w.map, &w.prepared.field, w.r);
            (g.min_clearance_m - parry_certify(&w.pixels, t, spacing, w.r).0).abs()
        })
        .fold(0.0, f64::max);
    let n_samples: usize = w
        .trajectories
        .iter()
        .map(|t| samples(t, spacing).len())
        .sum();
    eprintln!(
        "freespace {}: {} c-space segments (parry BVH+exact differs on {bvh_diff}, parry native on {native_diff}), \
         {} long c-space segments (BVH+exact differs on {long_diff}), \
         {} pixel-clearance segments (capsule differs on {clear_diff}), {} trajectories / {n_samples} samples \
         (min clearance differs by ≤ {cert_diff:.1e} m); {} c-space edges, {} contour edges",
        w.name,
        w.free_segments.len(),
        w.long_segments.len(),
        w.clear_segments.len(),
        w.trajectories.len(),
        w.parry_free.polyline.num_segments(),
        w.pixels.num_segments(),
    );
}

fn freespace(c: &mut Criterion) {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("maps");
    let workloads: Vec<Workload> = SCENARIOS.iter().map(|s| workload(&dir.join(s))).collect();
    workloads.iter().for_each(check);

    let mut group = c.benchmark_group("segment_free");
    for w in &workloads {
        let segs = &w.free_segments;
        group.bench_function(format!("{}/segment_grid", w.name), |b| {
            b.iter(|| {
                segs.iter()
                    .filter(|&&(p, q)| w.prepared.free.segment_is_free(p, q))
                    .count()
            })
        });
        group.bench_function(format!("{}/parry_bvh_exact", w.name), |b| {
            b.iter(|| {
                segs.iter()
                    .filter(|&&(p, q)| w.parry_free.segment_is_free(p, q))
                    .count()
            })
        });
        group.bench_function(format!("{}/parry_native", w.name), |b| {
            b.iter(|| {
                segs.iter()
                    .filter(|&&(p, q)| !w.parry_free.native_hits(p, q))
                    .count()
            })
        });
    }
    group.finish();

    let mut group = c.benchmark_group("segment_free_long");
    for w in &workloads {
        let segs = &w.long_segments;
        group.bench_function(format!("{}/segment_grid", w.name), |b| {
            b.iter(|| {
                segs.iter()
                    .filter(|&&(p, q)| w.prepared.free.segment_is_free(p, q))
                    .count()
            })
        });
        group.bench_function(format!("{}/parry_bvh_exact", w.name), |b| {
            b.iter(|| {
                segs.iter()
                    .filter(|&&(p, q)| w.parry_free.segment_is_free(p, q))
                    .count()
            })
        });
    }
    group.finish();

    let mut group = c.benchmark_group("segment_clear");
    for w in &workloads {
        let (segs, res) = (&w.clear_segments, w.map.resolution());
        let r = w.r + tol::SAME_POINT;
        group.bench_function(format!("{}/pixel_grid", w.name), |b| {
            b.iter(|| {
                segs.iter()
                    .filter(|&&(p, q)| w.map.segment_clearance(p, q, w.r + res) >= r)
                    .count()
            })
        });
        group.bench_function(format!("{}/parry_capsule", w.name), |b| {
            b.iter(|| {
                segs.iter()
                    .filter(|&&(p, q)| capsule_is_clear(&w.pixels, p, q, r))
                    .count()
            })
        });
    }
    group.finish();

    let mut group = c.benchmark_group("certify");
    for w in &workloads {
        let spacing = w.map.resolution() / 4.0;
        group.bench_function(format!("{}/distance_field", w.name), |b| {
            b.iter(|| {
                w.trajectories
                    .iter()
                    .map(|t| {
                        gullpath::certify::certify_with_field(t, &w.map, &w.prepared.field, w.r)
                            .min_clearance_m
                    })
                    .fold(f64::INFINITY, f64::min)
            })
        });
        group.bench_function(format!("{}/parry_point_distance", w.name), |b| {
            b.iter(|| {
                w.trajectories
                    .iter()
                    .map(|t| parry_certify(&w.pixels, t, spacing, w.r).0)
                    .fold(f64::INFINITY, f64::min)
            })
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(20)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(2));
    targets = freespace
}
criterion_main!(benches);
