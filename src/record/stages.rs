//! The method's stages as entities: map, contours, polygons, Maklink model, routes and their
//! yardsticks, the optimiser's iterations, the trajectory, and a replan's update.

use rerun::RecordingStream;

use super::{
    closed_strip, color, entity, log_text, path_strip, polygon_strips, set_stage, strips, timeline,
    xy32,
};
use crate::approx::ApproxObstacle;
use crate::geometry::Point;
use crate::maklink::Maklink;
use crate::map::{OccupancyMap, Query, TracedObstacle};
use crate::palette::*;
use crate::pipeline::{Evaluation, Observer, Prepared, Replanned, Stage, StageEvent};
use crate::route::Corridor;

/// Stage 0: the y-flip of `world`, and the map image under the geometry. Both are static:
/// every stage's view draws the map, whichever timeline the time panel is on.
pub fn log_map(rec: &RecordingStream, map: &OccupancyMap) -> rerun::RecordingStreamResult<()> {
    set_stage(rec, Stage::Map);
    rec.log_static(
        entity::WORLD,
        &rerun::Transform3D::from_scale([1.0, -1.0, 1.0]),
    )?;
    let res = map.resolution() as f32;
    let o = map.origin();
    rec.log_static(
        entity::MAP,
        &rerun::Transform3D::from_translation_scale(
            [o.x as f32, (o.y + map.height_m()) as f32, 0.0],
            [res, -res, 1.0],
        ),
    )?;
    let occ = map.occupancy();
    let pixels: Vec<u8> = (0..map.height())
        .flat_map(|r| (0..map.width()).map(move |c| occ.get(r, c)))
        .map(|occ| if occ { OBSTACLE_GREY } else { 255 })
        .collect();
    rec.log_static(
        entity::MAP,
        &rerun::Image::from_l8(pixels, [map.width() as u32, map.height() as u32])
            .with_draw_order(-10.0),
    )
}

/// Stage 1: each obstacle's traced contour rings at `world/contours/{k}`.
pub fn log_contours(
    rec: &RecordingStream,
    obstacles: &[TracedObstacle],
) -> rerun::RecordingStreamResult<()> {
    set_stage(rec, Stage::Contours);
    for (k, o) in obstacles.iter().enumerate() {
        let rings = std::iter::once(&o.outer)
            .chain(&o.holes)
            .map(|r| closed_strip(r))
            .collect();
        rec.log(
            format!("{}/{k}", entity::CONTOURS),
            &strips(rings, CONTOUR_RECORDING, 1.0),
        )?;
    }
    Ok(())
}

/// DP and mDP polygons at `world/dp/{k}` and `world/mdp/{k}` on the current time.
pub fn log_approximations(
    rec: &RecordingStream,
    approx: &[ApproxObstacle],
) -> rerun::RecordingStreamResult<()> {
    for (k, a) in approx.iter().enumerate() {
        rec.log(
            format!("{}/{k}", entity::DP),
            &strips(vec![closed_strip(&a.dp)], DP, 1.0),
        )?;
        rec.log(
            format!("{}/{k}", entity::MDP),
            &strips(polygon_strips(&a.mdp), MDP, 1.5),
        )?;
    }
    Ok(())
}

/// Stage 2: DP, mDP and configuration-space polygons, and the robot centre's workspace.
pub fn log_polygons(
    rec: &RecordingStream,
    prepared: &Prepared,
) -> rerun::RecordingStreamResult<()> {
    set_stage(rec, Stage::Polygons);
    log_approximations(rec, &prepared.approx)?;
    for (k, o) in prepared.cspace.obstacles.iter().enumerate() {
        rec.log(
            format!("{}/{k}", entity::CSPACE),
            &strips(polygon_strips(&o.polygon), CSPACE, 1.5),
        )?;
    }
    if let Some(r) = &prepared.refinement {
        rec.log(
            entity::REFINED,
            &rerun::Points2D::new(r.fans.points().map(|&p| xy32(p)))
                .with_colors([color(REFINED)])
                .with_radii([rerun::Radius::new_ui_points(2.0)]),
        )?;
        rec.log(
            entity::SADDLES,
            &rerun::Points2D::new(r.fans.spots.iter().map(|s| xy32(s.at)))
                .with_colors([color(REFINED)])
                .with_radii([rerun::Radius::new_ui_points(5.0)]),
        )?;
    }
    let ws = prepared.cspace.workspace;
    rec.log(
        entity::CSPACE_WORKSPACE,
        &strips(vec![closed_strip(&ws.ring())], WORKSPACE, 1.0),
    )
}

/// The start and goal of a query (static, like the map: every view draws them).
pub fn log_query(rec: &RecordingStream, query: Query) -> rerun::RecordingStreamResult<()> {
    for (path, p, rgb, label) in [
        (entity::START, query.start, [0, 160, 0], "S"),
        (entity::GOAL, query.goal, [220, 0, 0], "T"),
    ] {
        rec.log_static(
            path,
            &rerun::Points2D::new([[p.x as f32, p.y as f32]])
                .with_colors([color(rgb)])
                .with_radii([rerun::Radius::new_ui_points(6.0)])
                .with_labels([label]),
        )?;
    }
    Ok(())
}

/// Stages 0–2 of a prepared map, each with a log line of counts and timings.
pub fn log_prepared(
    rec: &RecordingStream,
    map: &OccupancyMap,
    prepared: &Prepared,
    load_ms: f64,
) -> rerun::RecordingStreamResult<()> {
    let t = &prepared.timing;
    log_map(rec, map)?;
    log_text(
        rec,
        &format!(
            "stage 0 map: {}×{} px at {} m/px ({:.1} × {:.1} m), {} obstacle pixels, loaded in {:.2} ms",
            map.width(),
            map.height(),
            map.resolution(),
            map.width_m(),
            map.height_m(),
            map.occupied_count(),
            load_ms
        ),
    )?;
    log_contours(rec, &prepared.obstacles)?;
    let points: usize = prepared.obstacles.iter().map(|o| o.contour_points()).sum();
    let holes: usize = prepared.obstacles.iter().map(|o| o.holes.len()).sum();
    log_text(
        rec,
        &format!(
            "stage 1 contours: {} obstacles, {holes} holes, {points} contour points in {:.2} ms",
            prepared.obstacles.len(),
            t.contours
        ),
    )?;
    log_polygons(rec, prepared)?;
    let (mdp, ratio) = crate::approx::totals(&prepared.approx);
    let dp: usize = prepared.approx.iter().map(|a| a.dp_vertices()).sum();
    let cs = &prepared.cspace;
    log_text(
        rec,
        &format!(
            "stage 2 polygons: ε = {} m: DP {dp} vertices, mDP {mdp} vertices, redundant area {:.2} % ({:.2} ms); \
             R = {} m: {} c-space obstacles, {} vertices ({:.2} ms)",
            prepared.epsilon,
            ratio * 100.0,
            t.approx,
            cs.robot_radius,
            cs.obstacles.len(),
            cs.obstacles
                .iter()
                .map(|o| o.polygon.vertex_count())
                .sum::<usize>(),
            t.inflate
        ),
    )?;
    if let Some(r) = &prepared.refinement {
        log_text(
            rec,
            &format!(
                "stage 2b refinement: {} obstacles refined in {} rounds ({} contour points), {} free centres swallowed at first, {} unresolved; \
                 {} sub-pixel passages ({} refined, {} still covered by the traced outline) ({:.2} ms)",
                r.obstacles.len(),
                r.rounds,
                r.obstacles.iter().map(|o| o.refined_points).sum::<usize>(),
                r.swallowed,
                r.unresolved,
                r.sub_pixel_saddles,
                r.sub_pixel_refined,
                r.sub_pixel_unresolved,
                t.refine
            ),
        )?;
    }
    let m = &prepared.maklink;
    log_maklink(rec, m)?;
    log_text(
        rec,
        &format!(
            "stage 3 maklink: {} free lines, {} convex cells, {} graph edges, free area {:.1} m² ({:.2} ms; free-space index and distance field {:.2} ms)",
            m.lines.len(),
            m.cells.len(),
            m.edge_count(),
            m.free_area(),
            t.maklink,
            t.index
        ),
    )
}

/// Stage 3: the free Maklink lines, the convex cells, and the midpoint graph.
pub fn log_maklink(rec: &RecordingStream, m: &Maklink) -> rerun::RecordingStreamResult<()> {
    set_stage(rec, Stage::Maklink);
    draw_maklink(rec, m)
}

/// The Maklink entities on the current time.
fn draw_maklink(rec: &RecordingStream, m: &Maklink) -> rerun::RecordingStreamResult<()> {
    let lines: Vec<Vec<[f32; 2]>> = m.lines.iter().map(|l| vec![xy32(l.a), xy32(l.b)]).collect();
    rec.log(entity::MAKLINK_LINES, &strips(lines, LINES, 1.0))?;
    let cells: Vec<Vec<[f32; 2]>> = m.cells.iter().map(|c| closed_strip(c.ring)).collect();
    rec.log(entity::MAKLINK_CELLS, &strips(cells, CELLS, 0.5))?;
    let edges: Vec<Vec<[f32; 2]>> = m
        .edges()
        .map(|(i, j, _)| vec![xy32(m.lines[i].midpoint()), xy32(m.lines[j].midpoint())])
        .collect();
    rec.log(entity::MAKLINK_GRAPH, &strips(edges, GRAPH, 0.7))?;
    rec.log(
        format!("{}/nodes", entity::MAKLINK_GRAPH),
        &rerun::Points2D::new(m.lines.iter().map(|l| xy32(l.midpoint())))
            .with_colors([color(GRAPH)])
            .with_radii([rerun::Radius::new_ui_points(2.5)]),
    )
}

/// Stage 4: the Dijkstra route and the next best corridors.
pub fn log_routes(rec: &RecordingStream, routes: &[Corridor]) -> rerun::RecordingStreamResult<()> {
    set_stage(rec, Stage::Route);
    draw_routes(rec, routes)
}

/// The route entities on the current time (cleared when there is no route).
fn draw_routes(rec: &RecordingStream, routes: &[Corridor]) -> rerun::RecordingStreamResult<()> {
    if routes.is_empty() {
        rec.log(entity::ROUTE, &rerun::Clear::recursive())?;
    }
    if let Some(best) = routes.first() {
        let strip: Vec<[f32; 2]> = best.waypoints.iter().map(|&p| xy32(p)).collect();
        rec.log(entity::ROUTE, &strips(vec![strip], ROUTE, 2.0))?;
    }
    if routes.len() <= 1 {
        rec.log(entity::ROUTE_ALTERNATIVES, &rerun::Clear::flat())?;
    } else {
        let alts: Vec<Vec<[f32; 2]>> = routes[1..]
            .iter()
            .map(|c| c.waypoints.iter().map(|&p| xy32(p)).collect())
            .collect();
        rec.log(entity::ROUTE_ALTERNATIVES, &strips(alts, ALTERNATIVE, 1.2))?;
    }
    Ok(())
}

/// Stage 4's log line for the routes found in `ms`.
fn log_routes_text(
    rec: &RecordingStream,
    routes: &[Corridor],
    ms: f64,
) -> rerun::RecordingStreamResult<()> {
    let text = match routes.first() {
        Some(best) => format!(
            "stage 4 route: {:.3} m across {} lines; {} alternatives up to {:.3} m ({:.2} ms)",
            best.length,
            best.lines.len(),
            routes.len() - 1,
            routes.last().map_or(0.0, |c| c.length),
            ms
        ),
        None => "stage 4 route: start and goal are not connected (no path)".to_string(),
    };
    log_text(rec, &text)
}

/// Stage 5b: the optimised path made taut against the pixel model.
pub fn log_tightened(
    rec: &RecordingStream,
    t: &crate::reference::Tightened,
    ms: f64,
) -> rerun::RecordingStreamResult<()> {
    set_stage(rec, Stage::Tighten);
    rec.log(
        entity::TIGHTENED,
        &strips(vec![path_strip(&t.points)], TIGHTENED, 2.0),
    )?;
    log_text(
        rec,
        &format!(
            "stage 5b tighten: {:.3} m, taut against the occupied pixel squares in the optimised path's sleeve ({ms:.3} ms)",
            t.length_m
        ),
    )
}

/// Stage 4 when start and goal are not connected.
pub fn log_no_path(rec: &RecordingStream) -> rerun::RecordingStreamResult<()> {
    on_every_timeline(rec);
    log_routes(rec, &[])?;
    log_routes_text(rec, &[], 0.0)?;
    rec.reset_time();
    Ok(())
}

/// Stage 4's yardsticks: the Dijkstra corridor's exact optimum and the configuration-space
/// optimum, with a log line comparing them.
pub fn log_evaluation(rec: &RecordingStream, e: &Evaluation) -> rerun::RecordingStreamResult<()> {
    on_every_timeline(rec);
    set_stage(rec, Stage::Route);
    if let Some(o) = e.corridor_optima.first() {
        rec.log(
            entity::ROUTE_OPTIMUM,
            &strips(vec![path_strip(&o.points)], CORRIDOR_OPTIMUM, 1.5),
        )?;
    }
    if let Some(b) = e.bracket() {
        rec.log(
            entity::EXACT_REFERENCE,
            &strips(vec![path_strip(&b.points)], EXACT, 1.0),
        )?;
        log_text(
            rec,
            &format!(
                "stage 4 exact reference (pixel model): the true optimum is in [{:.3}, {:.3}] m",
                b.lower_m, b.upper_m
            ),
        )?;
    }
    if let Some(r) = &e.cspace_optimum {
        rec.log(
            entity::REFERENCE,
            &strips(vec![path_strip(&r.points)], REFERENCE, 1.0),
        )?;
    }
    if let (Some(o), Some(r)) = (e.corridor_optima.first(), &e.cspace_optimum) {
        log_text(
            rec,
            &format!(
                "stage 4 reference: corridor optimum {:.3} m, visibility-graph optimum {:.3} m (gap {:.3} %)",
                o.length,
                r.length,
                crate::pipeline::gap_percent(o.length, r.length)
            ),
        )?;
    }
    rec.reset_time();
    Ok(())
}

/// Puts what follows at 0 of the `iteration` and `arc_length_mm` timelines as well, so that
/// it is drawn whichever of them the time panel is on (an entity logged only on `stage` is not
/// drawn on another timeline).
fn on_every_timeline(rec: &RecordingStream) {
    rec.set_time_sequence(timeline::ITERATION, 0);
    rec.set_time_sequence(timeline::ARC_LENGTH, 0);
}

/// Writes a plan recording as the pipeline runs: [`PlanRecorder::start`] logs the prepared map
/// (stages 0–3), then, as the pipeline's [`Observer`], each stage of the query as it ends.
/// The first logging error is kept and returned by [`PlanRecorder::finish`].
pub struct PlanRecorder<'a> {
    rec: &'a RecordingStream,
    error: Option<rerun::RecordingStreamError>,
    /// The optimiser's last iteration (where the trajectory goes on the `iteration` timeline).
    last_iteration: i64,
}

impl<'a> PlanRecorder<'a> {
    pub fn new(rec: &'a RecordingStream) -> Self {
        Self {
            rec,
            error: None,
            last_iteration: 0,
        }
    }

    /// The blueprint for a recording of `kind`, then stages 0–3 of `prepared` and the query's
    /// start and goal, at 0 of the `iteration` and `arc_length_mm` timelines too (so that they
    /// stay in view while either steps: through the optimiser, along the trajectory).
    pub fn start(
        &self,
        map: &OccupancyMap,
        prepared: &Prepared,
        load_ms: f64,
        query: Option<Query>,
        kind: super::Kind<'_>,
    ) -> rerun::RecordingStreamResult<()> {
        super::send_blueprint(self.rec, kind, Some(&super::Counts::of(prepared)))?;
        on_every_timeline(self.rec);
        log_prepared(self.rec, map, prepared, load_ms)?;
        if let Some(q) = query {
            log_query(self.rec, q)?;
        }
        Ok(())
    }

    /// The stream, for what follows the run; or the first error while it ran.
    pub fn finish(self) -> rerun::RecordingStreamResult<&'a RecordingStream> {
        match self.error {
            Some(e) => Err(e),
            None => Ok(self.rec),
        }
    }
}

impl Observer for PlanRecorder<'_> {
    fn wants_history(&self) -> bool {
        true
    }

    fn observe(&mut self, event: StageEvent<'_>) {
        if self.error.is_some() {
            return;
        }
        let rec = self.rec;
        let result = match event {
            StageEvent::Routes { routes, ms } => {
                log_routes(rec, routes).and_then(|()| log_routes_text(rec, routes, ms))
            }
            StageEvent::Optimized { optimized, ms } => {
                if let Some(best) = optimized.best_run() {
                    self.last_iteration = best.best_per_iteration.len().saturating_sub(1) as i64;
                }
                log_optimized(rec, optimized, ms)
            }
            StageEvent::Tightened { tightened, ms } => {
                rec.set_time_sequence(timeline::ITERATION, self.last_iteration);
                log_tightened(rec, tightened, ms)
            }
            StageEvent::Smoothed {
                smoothed,
                params,
                smooth_ms,
                certify_ms,
            } => {
                rec.set_time_sequence(timeline::ITERATION, self.last_iteration);
                log_trajectory(rec, smoothed, params.max_curvature, (smooth_ms, certify_ms))
            }
        };
        if let Err(e) = result {
            self.error = Some(e);
        }
    }
}

/// A replan run: the added obstacles and the updated model at stage 7, the new routes at 8.
pub fn log_replanned(rec: &RecordingStream, r: &Replanned) -> rerun::RecordingStreamResult<()> {
    set_stage(rec, Stage::Replan);
    let rings: Vec<Vec<[f32; 2]>> = r.added.iter().map(|p| closed_strip(&p.exterior)).collect();
    rec.log(entity::ADDED_OBSTACLES, &strips(rings, [200, 0, 0], 2.0))?;
    draw_maklink(rec, &r.maklink)?;
    log_text(
        rec,
        &format!(
            "stage 7 replan: {} obstacles added; {} cells and {} lines cancelled, {} cells and {} lines new; \
             local update {:.3} ms vs full rebuild {:.3} ms",
            r.added.len(),
            r.stats.cancelled_cells,
            r.stats.cancelled_lines,
            r.stats.new_cells,
            r.stats.new_lines,
            r.timing.local_update,
            r.timing.full_rebuild
        ),
    )?;
    set_stage(rec, Stage::Rerouted);
    draw_routes(rec, &r.routes)?;
    log_text(
        rec,
        &match r.routes.first() {
            Some(c) => format!(
                "stage 8 new route: {:.3} m across {} lines ({:.3} ms)",
                c.length,
                c.lines.len(),
                r.timing.route
            ),
            None => "stage 8 new route: none, the added obstacles cut start from goal".to_string(),
        },
    )
}

/// Stage 5: on the `iteration` timeline, the winning corridor's population (each agent's path
/// as a faint line strip), its best path and the best length (the convergence curve of the
/// paper's Figs. 12(c)/13(d)) against the exact corridor optimum; then the final
/// `world/optimized` path. `o` must carry its history ([`crate::optimize::optimize_shortest`]
/// with `history`); `ms` is the timed run's duration.
pub fn log_optimized(
    rec: &RecordingStream,
    o: &crate::optimize::Optimized,
    ms: f64,
) -> rerun::RecordingStreamResult<()> {
    let Some(best) = o.best_run() else {
        return Ok(());
    };
    set_stage(rec, Stage::Optimize);
    // The iterations are not on `arc_length_mm` (the final path is, below).
    rec.disable_timeline(timeline::ARC_LENGTH);
    for (i, value) in best.best_per_iteration.iter().enumerate() {
        rec.set_time_sequence(timeline::ITERATION, i as i64);
        if let Some(agents) = best.population.get(i) {
            let agents: Vec<Vec<[f32; 2]>> = agents.iter().map(|a| path_strip(a)).collect();
            rec.log(
                entity::OPTIMIZE_POPULATION,
                &strips(agents, POPULATION, 0.5),
            )?;
        }
        if let Some(path) = best.best_path.get(i) {
            rec.log(
                entity::OPTIMIZE_BEST,
                &strips(vec![path_strip(path)], BEST, 1.5),
            )?;
        }
        rec.log(entity::PLOT_BEST_LENGTH, &rerun::Scalars::single(*value))?;
        rec.log(
            entity::PLOT_CORRIDOR_OPTIMUM,
            &rerun::Scalars::single(best.corridor_optimum),
        )?;
    }
    // The final path at the last iteration (and at stage 5 on the `stage` timeline, at 0 on
    // `arc_length_mm`).
    rec.set_time_sequence(timeline::ARC_LENGTH, 0);
    rec.log(
        entity::OPTIMIZED,
        &strips(vec![path_strip(&best.points)], OPTIMIZED, 2.0),
    )?;
    let per_corridor: Vec<String> = o
        .runs
        .iter()
        .map(|r| {
            format!(
                "{}: {:.3} m (exact {:.3} m)",
                r.corridor, r.length, r.corridor_optimum
            )
        })
        .chain(o.pruned.iter().map(|p| {
            format!(
                "{}: not optimised (exact {:.3} m ≥ {:.3} m in hand)",
                p.corridor, p.corridor_optimum, p.bound
            )
        }))
        .collect();
    log_text(
        rec,
        &format!(
            "stage 5 optimize ({}, seed {}): {:.3} m on corridor {}, {:+.3} % vs its exact optimum {:.3} m; {} evaluations ({:.2} ms); corridors {}",
            o.optimizer.name(),
            o.seed,
            best.length,
            best.corridor,
            crate::pipeline::gap_percent(best.length, best.corridor_optimum),
            best.corridor_optimum,
            o.runs.iter().map(|r| r.evaluations).sum::<usize>(),
            ms,
            per_corridor.join(", ")
        ),
    )?;
    log_text(
        rec,
        "stage 5: switch the time panel to the `iteration` timeline to watch the population (grey) and the best path (red) converge",
    )?;
    rec.reset_time();
    Ok(())
}

/// Stage 6: the trajectory, its control points and polygons, Algorithm 3's bounding
/// polylines, the pieces kept straight, the certifier's closest point, and the curvature
/// against arc length (on the `arc_length_mm` timeline) under κ_max. The geometry is at 0 of
/// `arc_length_mm` (and on the caller's `iteration`, if set), so it stays drawn while the time
/// panel steps along the curvature plot.
pub fn log_trajectory(
    rec: &RecordingStream,
    sm: &crate::pipeline::Smoothed,
    max_curvature: f64,
    (smooth_ms, certify_ms): (f64, f64),
) -> rerun::RecordingStreamResult<()> {
    let t = &sm.trajectory;
    set_stage(rec, Stage::Trajectory);
    rec.set_time_sequence(timeline::ARC_LENGTH, 0);
    let dense = t.sample(crate::smooth::TRAJECTORY_SPACING);
    rec.log(
        entity::TRAJECTORY,
        &strips(vec![path_strip(&dense)], TRAJECTORY, 2.0),
    )?;
    let controls: Vec<[f32; 2]> = t
        .pieces
        .iter()
        .filter(|p| p.arm.is_some())
        .flat_map(|p| [p.curve.control[1], p.curve.control[2]])
        .map(xy32)
        .collect();
    let polygons: Vec<Vec<[f32; 2]>> = t
        .pieces
        .iter()
        .filter(|p| p.arm.is_some())
        .map(|p| path_strip(&p.curve.control))
        .collect();
    rec.log(
        entity::TRAJECTORY_CONTROL_POINTS,
        &rerun::Points2D::new(controls)
            .with_colors([color(CONTROL)])
            .with_radii([rerun::Radius::new_ui_points(2.5)]),
    )?;
    rec.log(
        format!("{}/polygons", entity::TRAJECTORY_CONTROL_POINTS),
        &strips(polygons, CONTROL, 0.5),
    )?;
    let bounds: Vec<Vec<[f32; 2]>> = t
        .pieces
        .iter()
        .filter(|p| !p.bounds.is_empty())
        .map(|p| path_strip(&p.bounds))
        .collect();
    rec.log(entity::TRAJECTORY_BOUNDS, &strips(bounds, BOUNDS, 0.75))?;
    let fallbacks: Vec<Vec<[f32; 2]>> = t
        .pieces
        .iter()
        .filter(|p| p.fallback.is_some())
        .map(|p| path_strip(&[p.curve.control[0], p.curve.control[3]]))
        .collect();
    rec.log(
        entity::TRAJECTORY_FALLBACKS,
        &strips(fallbacks, FALLBACK, 2.5),
    )?;
    let c = &sm.certificate;
    let worst = Point::new(c.worst_point[0], c.worst_point[1]);
    rec.log(
        entity::TRAJECTORY_WORST,
        &rerun::Points2D::new([xy32(worst)])
            .with_colors([color(FALLBACK)])
            .with_radii([rerun::Radius::new_ui_points(5.0)])
            .with_labels([format!("min clearance {:.3} m", c.min_clearance_m)]),
    )?;
    let reasons: Vec<String> = t
        .pieces
        .iter()
        .enumerate()
        .filter_map(|(i, p)| p.fallback.map(|r| format!("{i} ({r:?})")))
        .collect();
    log_text(
        rec,
        &format!(
            "stage 6 trajectory: {} pieces, {:.3} m, max curvature {:.3} /m (limit {max_curvature} /m), {} straight fallbacks{}; certified {} with min clearance {:.4} m over {} samples ≤ {:.3} m apart ({:.2} ms smoothing, {:.2} ms certification). Curvature: `arc_length_mm` timeline",
            t.pieces.len(),
            t.length(),
            t.max_curvature(),
            reasons.len(),
            if reasons.is_empty() {
                String::new()
            } else {
                format!(" [{}]", reasons.join(", "))
            },
            if c.certified { "yes" } else { "NO" },
            c.min_clearance_m,
            c.samples,
            c.spacing_m,
            smooth_ms,
            certify_ms
        ),
    )?;
    // Curvature against arc length, 32 samples per piece (not on `iteration`).
    rec.disable_timeline(timeline::ITERATION);
    let mut s = 0.0;
    for p in &t.pieces {
        let n = 32;
        let mut prev = p.curve.point(0.0);
        for i in 0..=n {
            let u = i as f64 / n as f64;
            let q = p.curve.point(u);
            s += prev.distance(q);
            prev = q;
            rec.set_time_sequence(timeline::ARC_LENGTH, (s * 1000.0).round() as i64);
            let k = if p.arm.is_some() {
                p.curve.curvature(u)
            } else {
                0.0
            };
            rec.log(entity::PLOT_CURVATURE, &rerun::Scalars::single(k))?;
            rec.log(
                entity::PLOT_CURVATURE_LIMIT,
                &rerun::Scalars::single(max_curvature),
            )?;
        }
    }
    rec.reset_time();
    Ok(())
}

/// Another optimiser's run on the same corridor, for comparison: its convergence curve as
/// `plots/optimize/compare/{name}` on the `iteration` timeline and its final path as
/// `world/optimize/compare/{name}`.
pub fn log_comparison(
    rec: &RecordingStream,
    name: &str,
    o: &crate::optimize::Optimized,
) -> rerun::RecordingStreamResult<()> {
    let Some(run) = o.best_run() else {
        return Ok(());
    };
    let curve = format!("{}/{name}", entity::PLOT_COMPARE);
    set_stage(rec, Stage::Optimize);
    for (i, value) in run.best_per_iteration.iter().enumerate() {
        rec.set_time_sequence(timeline::ITERATION, i as i64);
        rec.log(curve.as_str(), &rerun::Scalars::single(*value))?;
    }
    rec.log(
        format!("{}/{name}", entity::OPTIMIZE_COMPARE),
        &strips(vec![path_strip(&run.points)], COMPARE, 1.0),
    )?;
    log_text(
        rec,
        &format!(
            "stage 5 comparison: {name} with its default parameters on corridor {}: {:.3} m ({:+.3} % vs the exact optimum), {} evaluations",
            run.corridor,
            run.length,
            crate::pipeline::gap_percent(run.length, run.corridor_optimum),
            run.evaluations
        ),
    )?;
    rec.reset_time();
    Ok(())
}
