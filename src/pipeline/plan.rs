//! The per-query half of the method on a [`Prepared`] map: homotopy corridors (stage 4), the
//! optimiser on each (stage 5), the curvature-bounded Bezier trajectory (stage 6) and its
//! clearance certificate against the pixels.

use std::time::Instant;

use crate::certify::Certificate;
use crate::geometry::Point;
use crate::map::{DistanceField, OccupancyMap, Query};
use crate::optimize::Optimized;
use crate::route::{Corridor, RouteError};
use crate::smooth::{FreeSpace, SmoothParams, Trajectory};

use super::{ConfigError, MethodConfig, Observer, Prepared, Stage, StageEvent};

/// A trajectory and its certificate.
#[derive(Debug, Clone)]
pub struct Smoothed {
    pub trajectory: Trajectory,
    pub certificate: Certificate,
}

/// The free space of a tightened path (which leaves the method's configuration space): the
/// segments keeping `need` from the pixels themselves, tested with the map's distance field.
#[derive(Debug, Clone, Copy)]
pub struct PixelFreeSpace<'a> {
    pub map: &'a OccupancyMap,
    pub field: &'a DistanceField,
    pub need: f64,
}

impl<'a> PixelFreeSpace<'a> {
    /// A robot of radius `r`, kept a hair more than r away ([`crate::geometry::tol::SAME_POINT`]).
    pub fn new(map: &'a OccupancyMap, field: &'a DistanceField, r: f64) -> Self {
        Self {
            map,
            field,
            need: r + crate::geometry::tol::SAME_POINT,
        }
    }
}

impl FreeSpace for PixelFreeSpace<'_> {
    fn segment_is_free(&self, a: Point, b: Point) -> bool {
        self.map.segment_is_clear(self.field, a, b, self.need)
    }

    fn polyline_is_free(&self, points: &[Point]) -> bool {
        self.map.polyline_is_clear(self.field, points, self.need)
    }
}

/// Per-query times of the method, ms.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct QueryTiming {
    pub route: f64,
    pub optimize: f64,
    /// Stage 5b: exactly 0 when it did not run (`paper`, or no exact model as for R = 0).
    pub tighten: f64,
    pub smooth: f64,
    pub certify: f64,
}

impl QueryTiming {
    /// The method's time for the query: every stage from the corridors to the certificate,
    /// stage 5b included (the yardsticks of [`super::evaluate`] are never in it).
    pub fn total(&self) -> f64 {
        self.route + self.optimize + self.tighten + self.smooth + self.certify
    }
}

/// The method's answer to one query.
#[derive(Debug, Clone)]
pub struct MethodRun {
    pub query: Query,
    /// The corridors of distinct homotopy classes, the Dijkstra route first (never empty).
    pub routes: Vec<Corridor>,
    pub optimized: Optimized,
    /// Stage 5b: the optimised path made taut against the pixel model (`None` with `paper`).
    pub tightened: Option<crate::reference::Tightened>,
    /// The certified (or not) trajectory of the shortest optimised (then tightened) path.
    pub smoothed: Smoothed,
    pub timing: QueryTiming,
}

impl MethodRun {
    /// The optimiser's best run (the one that was smoothed).
    pub fn best(&self) -> &crate::optimize::CorridorRun {
        &self.optimized.runs[self.optimized.best]
    }
}

/// Why a query has no answer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    #[error(transparent)]
    Config(#[from] ConfigError),
    #[error(transparent)]
    Prepare(#[from] super::PrepareError),
    /// The start or goal is not in the configuration space's free space.
    #[error(transparent)]
    Route(#[from] RouteError),
    /// Start and goal are in different components of the free space.
    #[error("no path: the start and goal are in different components of the free space")]
    NoPath { route_ms: f64 },
}

/// Plans `query` on `prepared` with `config`, telling `observer` each stage.
///
/// ```
/// use gullpath::geometry::Point;
/// use gullpath::map::{OccupancyMap, Query};
/// use gullpath::pipeline::{MethodConfig, NoObserver, plan, prepare};
/// let map = OccupancyMap::from_fn(100, 60, 0.1, |c, r| (40..60).contains(&c) && (10..50).contains(&r));
/// let config = MethodConfig::new(0.3);
/// let prepared = prepare(&map, config.epsilon_m(), config.robot_radius).unwrap();
/// let query = Query { start: Point::new(1.0, 3.0), goal: Point::new(9.0, 3.0) };
/// let run = plan(&prepared, &map, query, &config, &mut NoObserver).unwrap();
/// assert!(run.smoothed.certificate.certified);
/// // Around the 2 m × 4 m block: longer than the straight 8 m, shorter than 8 + 2·2 m.
/// let length = run.smoothed.trajectory.length();
/// assert!(length > 8.0 && length < 12.0, "{length}");
/// ```
pub fn plan(
    prepared: &Prepared,
    map: &OccupancyMap,
    query: Query,
    config: &MethodConfig,
    observer: &mut dyn Observer,
) -> Result<MethodRun, PlanError> {
    config.validate()?;
    let r = prepared.cspace.robot_radius;
    if r != config.robot_radius {
        return Err(ConfigError::RadiusMismatch {
            prepared: r,
            config: config.robot_radius,
        }
        .into());
    }
    observer.starting(Stage::Route);
    let t = Instant::now();
    let maklink = &prepared.maklink;
    let ends = maklink.end_cells(query.start, query.goal);
    let (routes, ranked): (Vec<Corridor>, Vec<_>) = ranked_corridors(maklink, &ends, config)?
        .into_iter()
        .unzip();
    let route = ms(t);
    if routes.is_empty() {
        return Err(PlanError::NoPath { route_ms: route });
    }
    observer.observe(StageEvent::Routes {
        routes: &routes,
        ms: route,
    });

    observer.starting(Stage::Optimize);
    let t = Instant::now();
    // The corridors the route stage did not rank get their optimum here.
    let optima = ranked
        .into_iter()
        .zip(&routes)
        .map(|(optimum, c)| {
            optimum.unwrap_or_else(|| crate::optimize::corridor_optimum_in(maklink, c, &ends))
        })
        .collect();
    let optimized = crate::optimize::optimize_shortest_given(
        maklink,
        &routes,
        optima,
        &config.optimizer,
        config.seed,
        observer.wants_history(),
    );
    let optimize = ms(t);
    observer.observe(StageEvent::Optimized {
        optimized: &optimized,
        ms: optimize,
    });

    let best = &optimized.runs[optimized.best];
    // Timed only when it runs: a stage that did not run has no time (and no `tighten` in the
    // JSON), as with the paper's pipeline.
    let (tightened, tighten) = match (&prepared.exact, config.paper) {
        (Some(exact), false) => {
            observer.starting(Stage::Tighten);
            let t = Instant::now();
            let tightened = crate::reference::tighten(exact, &best.points);
            (tightened, ms(t))
        }
        _ => (None, 0.0),
    };
    if let Some(tt) = &tightened {
        observer.observe(StageEvent::Tightened {
            tightened: tt,
            ms: tighten,
        });
    }
    // The tightened path leaves the method's configuration space (it uses the redundant
    // area), so its smoothing is checked against the pixels themselves.
    let field = Some(&prepared.field);
    observer.starting(Stage::Trajectory);
    let (smoothed, smooth, certify) = match &tightened {
        Some(tt) => smooth_certified(
            map,
            field,
            r,
            &tt.points,
            &config.smooth,
            PixelFreeSpace::new(map, &prepared.field, r),
        ),
        None => smooth_certified(map, field, r, &best.points, &config.smooth, |a, b| {
            prepared.free.segment_is_free(a, b)
        }),
    };
    observer.observe(StageEvent::Smoothed {
        smoothed: &smoothed,
        params: &config.smooth,
        smooth_ms: smooth,
        certify_ms: certify,
    });
    Ok(MethodRun {
        query,
        routes,
        optimized,
        tightened,
        smoothed,
        timing: QueryTiming {
            route,
            optimize,
            tighten,
            smooth,
            certify,
        },
    })
}

/// Stage 4: the corridors to optimise — the paper's k shortest homotopy classes by midpoint
/// route, or by default the Dijkstra route's class and the `corridors − 1` others with the
/// shortest corridor optimum among twice as many classes
/// ([`MethodConfig::CANDIDATES_PER_CORRIDOR`]). The Dijkstra route stays first.
pub fn corridors(
    maklink: &crate::maklink::Maklink,
    query: Query,
    config: &MethodConfig,
) -> Result<Vec<Corridor>, RouteError> {
    let ends = maklink.end_cells(query.start, query.goal);
    let ranked = ranked_corridors(maklink, &ends, config)?;
    Ok(ranked.into_iter().map(|(c, _)| c).collect())
}

/// [`corridors`], each with the exact optimum the ranking computed for it (none for the
/// Dijkstra route, nor when nothing was ranked).
fn ranked_corridors(
    maklink: &crate::maklink::Maklink,
    ends: &crate::maklink::EndCells,
    config: &MethodConfig,
) -> Result<Vec<(Corridor, Option<crate::optimize::CorridorOptimum>)>, RouteError> {
    let k = config.corridors;
    let unranked = |found: Vec<Corridor>| found.into_iter().map(|c| (c, None)).collect();
    if config.paper {
        return crate::route::homotopy::homotopy_routes_in(maklink, ends, k).map(unranked);
    }
    let searched = k.saturating_mul(MethodConfig::CANDIDATES_PER_CORRIDOR);
    let mut found = crate::route::homotopy::homotopy_routes_in(maklink, ends, searched)?;
    if found.len() <= k {
        return Ok(unranked(found));
    }
    let rest = found.split_off(1);
    let mut ranked: Vec<(Corridor, crate::optimize::CorridorOptimum)> = rest
        .into_iter()
        .map(|c| {
            let optimum = crate::optimize::corridor_optimum_in(maklink, &c, ends);
            (c, optimum)
        })
        .collect();
    // Stable: equal optima keep the search's order.
    ranked.sort_by(|a, b| a.1.length.total_cmp(&b.1.length));
    let mut out: Vec<_> = unranked(found);
    out.extend(ranked.into_iter().take(k - 1).map(|(c, o)| (c, Some(o))));
    Ok(out)
}

/// Stage 6: smooths `path` with the free-space test `free` for the smoother's safety checks,
/// certifies the result against `map` for robot radius `r` (with the map's distance field
/// when there is one: same verdict, faster), and replaces every piece the certifier
/// rejects by its straight segment (then certifies again). Returns the smoothing and the
/// certification times, ms.
pub fn smooth_certified(
    map: &OccupancyMap,
    field: Option<&DistanceField>,
    r: f64,
    path: &[Point],
    params: &SmoothParams,
    free: impl FreeSpace,
) -> (Smoothed, f64, f64) {
    let t0 = Instant::now();
    let mut trajectory = crate::smooth::smooth(path, params, free);
    let smooth = ms(t0);
    let t1 = Instant::now();
    let check = |t: &Trajectory| match field {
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
    (
        Smoothed {
            trajectory,
            certificate,
        },
        smooth,
        ms(t1),
    )
}

/// The certificate of a polyline (a baseline's path) for robot radius `r` on `map`, with the
/// map's distance field: the same check the method's trajectory passes.
pub fn certify_polyline(
    points: &[Point],
    map: &OccupancyMap,
    field: &DistanceField,
    r: f64,
) -> Certificate {
    crate::certify::certify_with_field(&Trajectory::polyline(points), map, field, r)
}

/// Milliseconds since `t`.
pub(crate) fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}
