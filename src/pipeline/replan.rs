//! Stages 3–6 again after obstacles appear (paper §6.2, Scenario 3): the Maklink model is
//! updated locally (only the cells the grown obstacles touch are decomposed again), the
//! corridors are searched again and, when asked, optimised, smoothed and certified on the
//! updated map.

use std::time::Instant;

use crate::approx::InflateParams;
use crate::geometry::{EPS, Point, Polygon, distance_segment_polygon, ring_is_simple, signed_area};
use crate::maklink::{Maklink, UpdateStats};
use crate::map::{DistanceField, OccupancyMap, Query};
use crate::optimize::Optimized;
use crate::route::Corridor;

use super::plan::{ms, smooth_certified};
use super::{MethodConfig, PlanError, PrepareError, Prepared, Smoothed};

/// The replanned model and routes (and, with an updated map, the new trajectory).
#[derive(Debug, Clone)]
pub struct Replanned {
    /// The added obstacles as given (counter-clockwise).
    pub added: Vec<Polygon>,
    /// The updated decomposition (local update).
    pub maklink: Maklink,
    pub stats: UpdateStats,
    pub routes: Vec<Corridor>,
    /// Stage 5 on the new routes (with an updated map to certify on).
    pub optimized: Option<Optimized>,
    /// Stage 6 on the new best path, certified on the updated map.
    pub smoothed: Option<Smoothed>,
    pub timing: ReplanTiming,
}

/// Replanning times, ms: the local update (growing the new obstacles by R and re-decomposing
/// the cells they touch), a full rebuild of the configuration space and decomposition for
/// comparison (0 when not asked for), the new route search, and stages 5–6 on the new routes.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct ReplanTiming {
    pub local_update: f64,
    pub full_rebuild: f64,
    pub route: f64,
    #[serde(skip)]
    pub optimize: f64,
    /// Stage 5b against the updated pixels (0 when it did not run).
    #[serde(skip)]
    pub tighten: f64,
    #[serde(skip)]
    pub smooth: f64,
    #[serde(skip)]
    pub certify: f64,
}

impl ReplanTiming {
    /// The method's time to answer after the obstacles appear: the local update and the
    /// query's stages, stage 5b included as in [`super::QueryTiming::total`]; the full rebuild
    /// (timed only for comparison) is not part of it.
    pub fn method_total(&self) -> f64 {
        self.local_update + self.route + self.optimize + self.tighten + self.smooth + self.certify
    }
}

/// The map the new trajectory is certified on: the original map with the added obstacles
/// drawn in, and its distance field.
#[derive(Debug, Clone, Copy)]
pub struct UpdatedMap<'a> {
    pub map: &'a OccupancyMap,
    pub field: &'a DistanceField,
    /// Its exact model, to tighten the new path against (stage 5b; `None`: not tightened).
    pub exact: Option<&'a crate::reference::ExactReference>,
}

/// What to replan.
#[derive(Debug, Clone, Copy)]
pub struct ReplanRequest<'a> {
    /// The query (none: only the model is updated).
    pub query: Option<Query>,
    /// Obstacles appearing after the first plan: world polygons, at least 3 points each.
    pub added: &'a [Vec<Point>],
    /// Also time a full rebuild of the configuration space and decomposition, for comparison.
    pub time_full_rebuild: bool,
    /// Optimise, smooth and certify the new routes on this map.
    pub updated: Option<UpdatedMap<'a>>,
}

/// Why an added obstacle cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ReplanError {
    #[error("added obstacle {0} is not a simple polygon with at least 3 distinct points")]
    BadObstacle(usize),
    #[error(transparent)]
    Plan(#[from] PlanError),
}

impl From<PrepareError> for ReplanError {
    fn from(e: PrepareError) -> Self {
        ReplanError::Plan(PlanError::Prepare(e))
    }
}

/// Inserts the added obstacles into `prepared`'s decomposition by local update, and plans the
/// query's corridors again (then stages 5–6 when `request.updated` is given).
pub fn replan(
    prepared: &Prepared,
    map_bounds: crate::geometry::Rect,
    request: &ReplanRequest<'_>,
    config: &MethodConfig,
) -> Result<Replanned, ReplanError> {
    let mut polys = Vec::with_capacity(request.added.len());
    for (i, ring) in request.added.iter().enumerate() {
        let mut ring = ring.clone();
        if signed_area(&ring) < 0.0 {
            ring.reverse();
        }
        if !ring_is_simple(&ring, EPS) {
            return Err(ReplanError::BadObstacle(i));
        }
        polys.push(Polygon::new(ring, vec![]));
    }
    let r = prepared.cspace.robot_radius;
    let params = InflateParams::new(r);
    let mut timing = ReplanTiming::default();

    let t = Instant::now();
    let grown = crate::approx::inflate(&polys, map_bounds, &params).map_err(PrepareError::from)?;
    let mut maklink = prepared.maklink.clone();
    let mut stats = UpdateStats::default();
    for o in &grown.obstacles {
        let (m, s) = maklink
            .insert_obstacle(&o.polygon, &prepared.cspace.workspace)
            .map_err(PrepareError::from)?;
        maklink = m;
        stats.cancelled_cells += s.cancelled_cells;
        stats.cancelled_lines += s.cancelled_lines;
        stats.new_cells += s.new_cells;
        stats.new_lines += s.new_lines;
    }
    timing.local_update = ms(t);

    if request.time_full_rebuild {
        let t = Instant::now();
        let mut all: Vec<Polygon> = prepared.approx.iter().map(|a| a.mdp.clone()).collect();
        all.extend(polys.iter().cloned());
        let fans = (prepared.refinement.as_ref())
            .map(|r| r.fans.clone())
            .unwrap_or_default();
        let rebuilt = crate::approx::inflate_joined(&all, &fans, map_bounds, &params)
            .map_err(PrepareError::from)?;
        crate::maklink::decompose(&rebuilt).map_err(PrepareError::from)?;
        timing.full_rebuild = ms(t);
    }

    let t = Instant::now();
    let routes = match request.query {
        Some(q) => super::plan::corridors(&maklink, q, config).map_err(PlanError::from)?,
        None => Vec::new(),
    };
    timing.route = ms(t);

    let (mut optimized, mut smoothed) = (None, None);
    if let (Some(updated), false) = (request.updated, routes.is_empty()) {
        let t = Instant::now();
        let o = crate::optimize::optimize_shortest(
            &maklink,
            &routes,
            &config.optimizer,
            config.seed,
            false,
        );
        timing.optimize = ms(t);
        let best = &o.runs[o.best];
        let tightened = match (updated.exact, config.paper) {
            (Some(exact), false) => {
                let t = Instant::now();
                let tightened = crate::reference::tighten(exact, &best.points);
                timing.tighten = ms(t);
                tightened
            }
            _ => None,
        };
        // The smoother keeps out of the configuration space and out of the added obstacles
        // grown by R; a tightened path is checked against the updated pixels themselves.
        let (s, smooth, certify) = match &tightened {
            Some(t) => smooth_certified(
                updated.map,
                Some(updated.field),
                r,
                &t.points,
                &config.smooth,
                super::PixelFreeSpace::new(updated.map, updated.field, r),
            ),
            None => smooth_certified(
                updated.map,
                Some(updated.field),
                r,
                &best.points,
                &config.smooth,
                |a, b| {
                    prepared.free.segment_is_free(a, b)
                        && polys.iter().all(|p| distance_segment_polygon(a, b, p) >= r)
                },
            ),
        };
        timing.smooth = smooth;
        timing.certify = certify;
        optimized = Some(o);
        smoothed = Some(s);
    }
    Ok(Replanned {
        added: polys,
        maklink,
        stats,
        routes,
        optimized,
        smoothed,
        timing,
    })
}
