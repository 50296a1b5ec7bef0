//! The stages that exist so far, run in order with their timings: map → contours → DP/mDP →
//! configuration space ([`prepare`]), then the Maklink model and the routes ([`plan_routes`]),
//! then the waypoint optimisation ([`optimize`]).
//! Pure: no I/O besides what the caller already loaded.

use std::time::Instant;

use crate::approx::{
    ApproxError, ApproxObstacle, Cspace, InflateError, InflateParams, approximate, inflate,
};
use crate::geometry::Point;
use crate::maklink::{Maklink, MaklinkError, decompose};
use crate::map::{OccupancyMap, TracedObstacle, trace_contours};
use crate::route::{Corridor, RouteError, homotopy_routes};

/// Wall-clock time per stage, ms.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct Timing {
    pub load: f64,
    pub contours: f64,
    pub approx: f64,
    pub inflate: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub maklink: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub route: Option<f64>,
    /// Stage 5: the optimiser on every corridor.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub optimize: Option<f64>,
    /// Stage 6: the Bezier smoother.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub smooth: Option<f64>,
    /// The clearance certification of the trajectory against the map.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub certify: Option<f64>,
    /// A baseline planner (`--planner`): building its grid (once per map), ms.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub prepare: Option<f64>,
    /// A baseline planner: planning the query, ms.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub plan: Option<f64>,
    /// The exact corridor optima and the visibility-graph reference (not part of the method).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reference: Option<f64>,
    pub total: f64,
}

/// Everything computed from one map for one (ε, R).
#[derive(Debug, Clone)]
pub struct Prepared {
    pub obstacles: Vec<TracedObstacle>,
    pub approx: Vec<ApproxObstacle>,
    pub cspace: Cspace,
    pub epsilon: f64,
    pub timing: Timing,
}

/// Why preparing a map failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PrepareError {
    #[error(transparent)]
    Approx(#[from] ApproxError),
    #[error(transparent)]
    Inflate(#[from] InflateError),
    #[error(transparent)]
    Maklink(#[from] MaklinkError),
}

/// Stages 3–4 for one query: the Maklink model and the routes.
#[derive(Debug, Clone)]
pub struct Planned {
    pub maklink: Maklink,
    /// The query and its routes, shortest first (the first is the Dijkstra route); empty when
    /// start and goal are not connected.
    pub query: Option<(Point, Point)>,
    pub routes: Vec<Corridor>,
    /// The exact optimum of Eq. (9) for each route.
    pub optima: Vec<crate::optimize::CorridorOptimum>,
    /// The global reference: the shortest path in the same free space.
    pub reference: Option<crate::baselines::ShortestPath>,
}

/// Builds the Maklink model of `prepared` (adding its time to the timing) and, with a query,
/// the shortest routes of the `k` shortest homotopy classes (at least the Dijkstra route).
pub fn plan_routes(
    prepared: &mut Prepared,
    query: Option<(Point, Point)>,
    k: usize,
) -> Result<Planned, PlanError> {
    let t0 = Instant::now();
    let maklink = decompose(&prepared.cspace).map_err(PrepareError::from)?;
    let t1 = Instant::now();
    let routes = match query {
        Some((s, g)) => homotopy_routes(&maklink, s, g, k.max(1))?,
        None => Vec::new(),
    };
    let t2 = Instant::now();
    let optima = routes
        .iter()
        .map(|c| crate::optimize::corridor_optimum(&maklink, c))
        .collect();
    let reference = query.and_then(|(s, g)| {
        crate::baselines::VisibilityGraph::new(&prepared.cspace.free, &prepared.cspace.workspace)
            .shortest_path(s, g)
    });
    let t3 = Instant::now();
    let ms = |a: Instant, b: Instant| (b - a).as_secs_f64() * 1e3;
    prepared.timing.maklink = Some(ms(t0, t1));
    prepared.timing.total += ms(t0, t1);
    if query.is_some() {
        prepared.timing.route = Some(ms(t1, t2));
        prepared.timing.reference = Some(ms(t2, t3));
        prepared.timing.total += ms(t1, t2);
    }
    Ok(Planned {
        maklink,
        query,
        routes,
        optima,
        reference,
    })
}

/// Stage 5: `optimizer` on each of `planned`'s corridors, adding its time to the timing. (For
/// the recording, run [`crate::optimize::optimize_corridors`] again with its history: the same
/// seed gives the same result, and the history's cost stays out of the timing.)
pub fn optimize(
    prepared: &mut Prepared,
    planned: &Planned,
    optimizer: &crate::optimize::Optimizer,
    seed: u64,
) -> crate::optimize::Optimized {
    let t = Instant::now();
    let out = crate::optimize::optimize_corridors(
        &planned.maklink,
        &planned.routes,
        optimizer,
        seed,
        false,
    );
    let ms = t.elapsed().as_secs_f64() * 1e3;
    prepared.timing.optimize = Some(ms);
    prepared.timing.total += ms;
    out
}

/// Stage 6 and the certification.
#[derive(Debug, Clone)]
pub struct Smoothed {
    pub trajectory: crate::smooth::Trajectory,
    pub certificate: crate::certify::Certificate,
}

/// Stage 6: smooths `path` (the optimized polyline) within `prepared`'s free space, certifies
/// the result against `map` for the robot radius, and replaces every piece the certifier
/// rejects by its straight segment (then certifies again); adds both times to the timing.
pub fn smooth_and_certify(
    prepared: &mut Prepared,
    map: &OccupancyMap,
    path: &[Point],
    params: &crate::smooth::SmoothParams,
) -> Smoothed {
    let (smoothed, times) = smooth_certified(&prepared.cspace, map, None, path, params);
    prepared.timing.smooth = Some(times.smooth);
    prepared.timing.certify = Some(times.certify);
    prepared.timing.total += times.smooth + times.certify;
    smoothed
}

/// The times of [`smooth_certified`], ms.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct SmoothTimes {
    pub smooth: f64,
    pub certify: f64,
}

/// [`smooth_and_certify`] without the bookkeeping: shares nothing mutable, so queries on one
/// prepared map can run in parallel (`gullpath bench`).
pub fn smooth_certified(
    cspace: &Cspace,
    map: &OccupancyMap,
    field: Option<&crate::map::DistanceField>,
    path: &[Point],
    params: &crate::smooth::SmoothParams,
) -> (Smoothed, SmoothTimes) {
    let t = Instant::now();
    let free = crate::baselines::VisibilityGraph::new(&cspace.free, &cspace.workspace);
    let index_ms = t.elapsed().as_secs_f64() * 1e3;
    let (smoothed, mut times) =
        smooth_certified_with(map, field, cspace.robot_radius, path, params, |a, b| {
            free.segment_is_free(a, b)
        });
    times.smooth += index_ms;
    (smoothed, times)
}

/// Stage 6 with a caller's free-space test `is_free(a, b)` for the smoother's safety checks
/// (e.g. the configuration space minus obstacles added later), certified against `map` for
/// robot radius `r` (with the map's distance field when there is one: same verdict, faster);
/// rejected pieces fall back to straight segments.
pub fn smooth_certified_with(
    map: &OccupancyMap,
    field: Option<&crate::map::DistanceField>,
    r: f64,
    path: &[Point],
    params: &crate::smooth::SmoothParams,
    is_free: impl Fn(Point, Point) -> bool,
) -> (Smoothed, SmoothTimes) {
    let t0 = Instant::now();
    let mut trajectory = crate::smooth::smooth(path, params, is_free);
    let t1 = Instant::now();
    let check = |t: &crate::smooth::Trajectory| match field {
        Some(f) => crate::certify::certify_with_field(t, map, f, r),
        None => crate::certify::certify(t, map, r),
    };
    let mut certificate = check(&trajectory);
    if !certificate.violating_pieces.is_empty() {
        for &k in &certificate.violating_pieces {
            trajectory.fall_back(k, crate::smooth::FallbackReason::Certification);
        }
        certificate = check(&trajectory);
    }
    let t2 = Instant::now();
    let ms = |a: Instant, b: Instant| (b - a).as_secs_f64() * 1e3;
    (
        Smoothed {
            trajectory,
            certificate,
        },
        SmoothTimes {
            smooth: ms(t0, t1),
            certify: ms(t1, t2),
        },
    )
}

/// Why stages 3–4 failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    #[error(transparent)]
    Prepare(#[from] PrepareError),
    #[error(transparent)]
    Route(#[from] RouteError),
}

/// Traces, approximates (tolerance `epsilon`, m) and inflates (robot radius `robot_radius`, m).
pub fn prepare(
    map: &OccupancyMap,
    epsilon: f64,
    robot_radius: f64,
) -> Result<Prepared, PrepareError> {
    crate::approx::check_epsilon(epsilon)?;
    let params = InflateParams::new(robot_radius);
    let t0 = Instant::now();
    let obstacles = trace_contours(map);
    let t1 = Instant::now();
    let approx = approximate(&obstacles, epsilon, &map.bounds())?;
    let t2 = Instant::now();
    let mdp: Vec<_> = approx.iter().map(|a| a.mdp.clone()).collect();
    let cspace = inflate(&mdp, map.bounds(), &params)?;
    let t3 = Instant::now();
    let ms = |a: Instant, b: Instant| (b - a).as_secs_f64() * 1e3;
    Ok(Prepared {
        obstacles,
        approx,
        cspace,
        epsilon,
        timing: Timing {
            load: 0.0,
            contours: ms(t0, t1),
            approx: ms(t1, t2),
            inflate: ms(t2, t3),
            maklink: None,
            route: None,
            optimize: None,
            smooth: None,
            certify: None,
            prepare: None,
            plan: None,
            reference: None,
            total: ms(t0, t3),
        },
    })
}

/// Stage 3–4 again after obstacles appear (paper §6.2, Scenario 3).
#[derive(Debug, Clone)]
pub struct Replanned {
    /// The added obstacles as given (counter-clockwise).
    pub added: Vec<crate::geometry::Polygon>,
    /// The updated decomposition (local update).
    pub maklink: Maklink,
    pub stats: crate::maklink::UpdateStats,
    pub routes: Vec<Corridor>,
    pub timing: ReplanTiming,
}

/// Replanning times, ms: the local update (growing the new obstacles by R and re-decomposing
/// the cells they touch), a full rebuild of the configuration space and decomposition for
/// comparison, and the new route search.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct ReplanTiming {
    pub local_update: f64,
    pub full_rebuild: f64,
    pub route: f64,
}

/// Why an added obstacle cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ReplanError {
    #[error("added obstacle {0} is not a simple polygon with at least 3 distinct points")]
    BadObstacle(usize),
    #[error(transparent)]
    Plan(#[from] PlanError),
}

/// Inserts `added` obstacles (world polygons) into `planned`'s decomposition by local update,
/// times a full rebuild for comparison, and plans the `k` corridors again.
pub fn replan(
    prepared: &Prepared,
    planned: &Planned,
    map_bounds: crate::geometry::Rect,
    added: &[Vec<Point>],
    k: usize,
) -> Result<Replanned, ReplanError> {
    use crate::geometry::{EPS, Polygon, ring_is_simple, signed_area};
    let mut polys = Vec::with_capacity(added.len());
    for (i, ring) in added.iter().enumerate() {
        let mut ring = ring.clone();
        if signed_area(&ring) < 0.0 {
            ring.reverse();
        }
        if !ring_is_simple(&ring, EPS) {
            return Err(ReplanError::BadObstacle(i));
        }
        polys.push(Polygon::new(ring, vec![]));
    }
    let params = InflateParams::new(prepared.cspace.robot_radius);
    let ms = |a: Instant| a.elapsed().as_secs_f64() * 1e3;

    let t = Instant::now();
    let grown = inflate(&polys, map_bounds, &params)
        .map_err(PrepareError::from)
        .map_err(PlanError::from)?;
    let mut maklink = planned.maklink.clone();
    let mut stats = crate::maklink::UpdateStats::default();
    for o in &grown.obstacles {
        let (m, s) = maklink
            .insert_obstacle(&o.polygon, &prepared.cspace.workspace)
            .map_err(PrepareError::from)
            .map_err(PlanError::from)?;
        maklink = m;
        stats.cancelled_cells += s.cancelled_cells;
        stats.cancelled_lines += s.cancelled_lines;
        stats.new_cells += s.new_cells;
        stats.new_lines += s.new_lines;
    }
    let local_update = ms(t);

    let t = Instant::now();
    let mut all: Vec<Polygon> = prepared.approx.iter().map(|a| a.mdp.clone()).collect();
    all.extend(polys.iter().cloned());
    let rebuilt = inflate(&all, map_bounds, &params)
        .map_err(PrepareError::from)
        .map_err(PlanError::from)?;
    decompose(&rebuilt)
        .map_err(PrepareError::from)
        .map_err(PlanError::from)?;
    let full_rebuild = ms(t);

    let t = Instant::now();
    let routes = match planned.query {
        Some((s, g)) => homotopy_routes(&maklink, s, g, k.max(1)).map_err(PlanError::from)?,
        None => Vec::new(),
    };
    let route = ms(t);
    Ok(Replanned {
        added: polys,
        maklink,
        stats,
        routes,
        timing: ReplanTiming {
            local_update,
            full_rebuild,
            route,
        },
    })
}
