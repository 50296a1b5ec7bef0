//! Rerun recordings of the pipeline (design.md §6): the only module that talks to Rerun.
//!
//! All geometry is logged in world metres under `world/`. The 2D view draws y downwards, so
//! `world` carries a static transform that flips y: the map then appears upright, and the map
//! image (in pixels) carries its own transform (scale = resolution, translation = origin) so it
//! lies exactly under the geometry. Stepping the `stage` timeline reveals the pipeline stage by
//! stage: 0 map, 1 contours, 2 polygons (DP, mDP, configuration space).

use std::path::{Path, PathBuf};

use rerun::{RecordingStream, RecordingStreamBuilder};

use crate::approx::ApproxObstacle;
use crate::geometry::{Point, Polygon};
use crate::maklink::Maklink;
use crate::map::{OccupancyMap, TracedObstacle};
use crate::pipeline::{Planned, Prepared, Replanned};
use crate::route::Corridor;

/// Entity paths of design.md §6, defined once.
pub mod entity {
    pub const WORLD: &str = "world";
    pub const MAP: &str = "world/map";
    pub const CONTOURS: &str = "world/contours";
    pub const DP: &str = "world/dp";
    pub const MDP: &str = "world/mdp";
    pub const CSPACE: &str = "world/cspace";
    pub const CSPACE_WORKSPACE: &str = "world/cspace/workspace";
    pub const MAKLINK_LINES: &str = "world/maklink/lines";
    pub const MAKLINK_CELLS: &str = "world/maklink/cells";
    pub const MAKLINK_GRAPH: &str = "world/maklink/graph";
    pub const ROUTE: &str = "world/route";
    pub const ROUTE_ALTERNATIVES: &str = "world/route/alternatives";
    /// The exact optimum of Eq. (9) over the Dijkstra corridor (what iSOA aims at).
    pub const ROUTE_OPTIMUM: &str = "world/route/corridor_optimum";
    /// The global reference: the shortest path in the same free space.
    pub const REFERENCE: &str = "world/reference";
    pub const OPTIMIZE_POPULATION: &str = "world/optimize/population";
    pub const OPTIMIZE_BEST: &str = "world/optimize/best";
    pub const OPTIMIZED: &str = "world/optimized";
    /// Another optimiser's final path on the same corridor, for comparison.
    pub const OPTIMIZE_COMPARE: &str = "world/optimize/compare";
    /// Another optimiser's convergence curve on the same corridor.
    pub const PLOT_COMPARE: &str = "plots/optimize/compare";
    pub const PLOT_BEST_LENGTH: &str = "plots/optimize/best_length";
    /// The exact corridor optimum of the winning corridor, as a flat line under the curve.
    pub const PLOT_CORRIDOR_OPTIMUM: &str = "plots/optimize/corridor_optimum";
    pub const TRAJECTORY: &str = "world/trajectory";
    pub const TRAJECTORY_CONTROL_POINTS: &str = "world/trajectory/control_points";
    pub const TRAJECTORY_BOUNDS: &str = "world/trajectory/bounds";
    /// Pieces kept as straight segments.
    pub const TRAJECTORY_FALLBACKS: &str = "world/trajectory/fallbacks";
    /// The certifier's closest point to an obstacle.
    pub const TRAJECTORY_WORST: &str = "world/trajectory/min_clearance";
    pub const PLOT_CURVATURE: &str = "plots/trajectory/curvature";
    pub const PLOT_CURVATURE_LIMIT: &str = "plots/trajectory/curvature_limit";
    pub const ADDED_OBSTACLES: &str = "world/added_obstacles";
    pub const START: &str = "world/start";
    pub const GOAL: &str = "world/goal";
    pub const LOG: &str = "log";
}

/// Timelines.
pub mod timeline {
    /// 0 map, 1 contours, 2 polygons, 3 maklink, 4 route, 5 optimize, 6 trajectory; a replan
    /// run adds 7 (the Maklink model after the added obstacles) and 8 (the new route).
    pub const STAGE: &str = "stage";
    /// Optimiser iteration (stage 5): populations and the convergence curve.
    pub const ITERATION: &str = "iteration";
    /// Arc length along the trajectory in millimetres (stage 6's curvature plot).
    pub const ARC_LENGTH: &str = "arc_length_mm";
    /// Index of the ε value in an `approx` sweep.
    pub const EPSILON_STEP: &str = "epsilon_step";
}

/// Why a recording could not be written.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    #[error("cannot write recording {path}: {reason}")]
    Write { path: PathBuf, reason: String },
}

/// A recording being written to a temporary file, renamed into place by [`Recording::finish`].
pub struct Recording {
    stream: RecordingStream,
    files: Option<(tempfile::TempPath, PathBuf)>,
}

impl Recording {
    /// Starts a recording that will end up at `path`.
    pub fn create(path: &Path) -> Result<Recording, RecordError> {
        let err = |reason: String| RecordError::Write {
            path: path.to_path_buf(),
            reason,
        };
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        std::fs::create_dir_all(dir).map_err(|e| err(e.to_string()))?;
        let tmp = tempfile::Builder::new()
            .prefix(".gullpath-")
            .suffix(".rrd.part")
            .tempfile_in(dir)
            .map_err(|e| err(e.to_string()))?
            .into_temp_path();
        let stream = RecordingStreamBuilder::new("gullpath")
            .save(&tmp)
            .map_err(|e| err(e.to_string()))?;
        Ok(Recording {
            stream,
            files: Some((tmp, path.to_path_buf())),
        })
    }

    /// A recording that discards everything (for callers that do not record).
    pub fn disabled() -> Recording {
        Recording {
            stream: RecordingStream::disabled(),
            files: None,
        }
    }

    pub fn stream(&self) -> &RecordingStream {
        &self.stream
    }

    /// Flushes and moves the file into place.
    pub fn finish(self) -> Result<(), RecordError> {
        let Some((tmp, path)) = self.files else {
            return Ok(());
        };
        let err = |reason: String| RecordError::Write {
            path: path.clone(),
            reason,
        };
        self.stream
            .flush_blocking()
            .map_err(|e| err(e.to_string()))?;
        drop(self.stream);
        tmp.persist(&path).map_err(|e| err(e.error.to_string()))?;
        crate::report::make_readable(&path).map_err(|e| err(e.to_string()))
    }
}

const OBSTACLE_GREY: u8 = 70;
const CONTOUR: [u8; 3] = [40, 40, 40];
const DP: [u8; 3] = [170, 60, 200];
const MDP: [u8; 3] = [0, 170, 220];
const CSPACE: [u8; 3] = [240, 140, 20];
const WORKSPACE: [u8; 3] = [150, 150, 150];
const LINES: [u8; 3] = [40, 170, 60];
const CELLS: [u8; 3] = [190, 210, 190];
const GRAPH: [u8; 3] = [90, 120, 230];
const ROUTE: [u8; 3] = [20, 60, 220];
const ALTERNATIVE: [u8; 3] = [120, 200, 120];
const CORRIDOR_OPTIMUM: [u8; 3] = [150, 40, 160];
const REFERENCE: [u8; 3] = [230, 120, 0];
const POPULATION: [u8; 3] = [150, 150, 150];
const BEST: [u8; 3] = [220, 30, 60];
const OPTIMIZED: [u8; 3] = [200, 0, 40];
const COMPARE: [u8; 3] = [120, 60, 0];
const TRAJECTORY: [u8; 3] = [0, 150, 60];
const CONTROL: [u8; 3] = [110, 110, 220];
const BOUNDS: [u8; 3] = [200, 160, 0];
const FALLBACK: [u8; 3] = [255, 0, 0];

fn color([r, g, b]: [u8; 3]) -> rerun::Color {
    rerun::Color::from_rgb(r, g, b)
}

fn closed_strip(ring: &[Point]) -> Vec<[f32; 2]> {
    ring.iter()
        .chain(ring.first())
        .map(|p| [p.x as f32, p.y as f32])
        .collect()
}

fn polygon_strips(p: &Polygon) -> Vec<Vec<[f32; 2]>> {
    std::iter::once(&p.exterior)
        .chain(&p.holes)
        .map(|r| closed_strip(r))
        .collect()
}

fn strips(rings: Vec<Vec<[f32; 2]>>, rgb: [u8; 3], radius: f32) -> rerun::LineStrips2D {
    rerun::LineStrips2D::new(rings)
        .with_colors([color(rgb)])
        .with_radii([rerun::Radius::new_ui_points(radius)])
}

/// Logs a line to `log` on the current time.
pub fn log_text(rec: &RecordingStream, text: &str) -> rerun::RecordingStreamResult<()> {
    rec.log(
        entity::LOG,
        &rerun::TextLog::new(text).with_level(rerun::TextLogLevel::INFO),
    )
}

/// Stage 0: the y-flip of `world`, and the map image under the geometry.
pub fn log_map(rec: &RecordingStream, map: &OccupancyMap) -> rerun::RecordingStreamResult<()> {
    rec.set_time_sequence(timeline::STAGE, 0);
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
    let pixels: Vec<u8> = map
        .occupancy()
        .iter()
        .map(|&occ| if occ { OBSTACLE_GREY } else { 255 })
        .collect();
    rec.log(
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
    rec.set_time_sequence(timeline::STAGE, 1);
    for (k, o) in obstacles.iter().enumerate() {
        let rings = std::iter::once(&o.outer)
            .chain(&o.holes)
            .map(|r| closed_strip(r))
            .collect();
        rec.log(
            format!("{}/{k}", entity::CONTOURS),
            &strips(rings, CONTOUR, 0.5),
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
    rec.set_time_sequence(timeline::STAGE, 2);
    log_approximations(rec, &prepared.approx)?;
    for (k, o) in prepared.cspace.obstacles.iter().enumerate() {
        rec.log(
            format!("{}/{k}", entity::CSPACE),
            &strips(polygon_strips(&o.polygon), CSPACE, 1.5),
        )?;
    }
    let ws = prepared.cspace.workspace;
    rec.log(
        entity::CSPACE_WORKSPACE,
        &strips(vec![closed_strip(&ws.ring())], WORKSPACE, 1.0),
    )
}

/// The start and goal of a query.
pub fn log_query(
    rec: &RecordingStream,
    start: Point,
    goal: Point,
) -> rerun::RecordingStreamResult<()> {
    for (path, p, rgb, label) in [
        (entity::START, start, [0, 160, 0], "S"),
        (entity::GOAL, goal, [220, 0, 0], "T"),
    ] {
        rec.log(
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
            t.load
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
    )
}

fn xy32(p: Point) -> [f32; 2] {
    [p.x as f32, p.y as f32]
}

/// Stage 3: the free Maklink lines, the convex cells, and the midpoint graph.
pub fn log_maklink(rec: &RecordingStream, m: &Maklink) -> rerun::RecordingStreamResult<()> {
    rec.set_time_sequence(timeline::STAGE, 3);
    draw_maklink(rec, m)
}

/// The Maklink entities on the current time.
fn draw_maklink(rec: &RecordingStream, m: &Maklink) -> rerun::RecordingStreamResult<()> {
    let lines: Vec<Vec<[f32; 2]>> = m.lines.iter().map(|l| vec![xy32(l.a), xy32(l.b)]).collect();
    rec.log(entity::MAKLINK_LINES, &strips(lines, LINES, 1.0))?;
    let cells: Vec<Vec<[f32; 2]>> = m.cells.iter().map(|c| closed_strip(&c.ring)).collect();
    rec.log(entity::MAKLINK_CELLS, &strips(cells, CELLS, 0.5))?;
    let edges: Vec<Vec<[f32; 2]>> = m
        .edges
        .iter()
        .map(|&(i, j, _)| vec![xy32(m.lines[i].midpoint()), xy32(m.lines[j].midpoint())])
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
    rec.set_time_sequence(timeline::STAGE, 4);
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

/// Stages 3–4 with their log lines.
pub fn log_planned(
    rec: &RecordingStream,
    prepared: &Prepared,
    planned: &Planned,
) -> rerun::RecordingStreamResult<()> {
    let m = &planned.maklink;
    log_maklink(rec, m)?;
    log_text(
        rec,
        &format!(
            "stage 3 maklink: {} free lines, {} convex cells, {} graph edges, free area {:.1} m² ({:.2} ms)",
            m.lines.len(),
            m.cells.len(),
            m.edges.len(),
            m.free_area(),
            prepared.timing.maklink.unwrap_or(0.0)
        ),
    )?;
    if planned.query.is_some() {
        log_routes(rec, &planned.routes)?;
        if let Some(o) = planned.optima.first() {
            let strip: Vec<[f32; 2]> = o.points.iter().map(|&p| xy32(p)).collect();
            rec.log(
                entity::ROUTE_OPTIMUM,
                &strips(vec![strip], CORRIDOR_OPTIMUM, 1.5),
            )?;
        }
        if let Some(r) = &planned.reference {
            let strip: Vec<[f32; 2]> = r.points.iter().map(|&p| xy32(p)).collect();
            rec.log(entity::REFERENCE, &strips(vec![strip], REFERENCE, 1.0))?;
        }
        let text = match planned.routes.first() {
            Some(best) => format!(
                "stage 4 route: {:.3} m across {} lines; {} alternatives up to {:.3} m ({:.2} ms)",
                best.length,
                best.lines.len(),
                planned.routes.len() - 1,
                planned.routes.last().map_or(0.0, |c| c.length),
                prepared.timing.route.unwrap_or(0.0)
            ),
            None => "stage 4 route: start and goal are not connected (no path)".to_string(),
        };
        log_text(rec, &text)?;
        if let (Some(o), Some(r)) = (planned.optima.first(), &planned.reference) {
            log_text(
                rec,
                &format!(
                    "stage 4 reference: corridor optimum {:.3} m, visibility-graph optimum {:.3} m (gap {:.3} %)",
                    o.length,
                    r.length,
                    (o.length / r.length - 1.0) * 100.0
                ),
            )?;
        }
    }
    Ok(())
}

/// A replan run: the added obstacles and the updated model at stage 7, the new routes at 8.
pub fn log_replanned(rec: &RecordingStream, r: &Replanned) -> rerun::RecordingStreamResult<()> {
    rec.set_time_sequence(timeline::STAGE, 7);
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
    rec.set_time_sequence(timeline::STAGE, 8);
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

/// The blueprint stored in every recording: the map view beside the log.
fn path_strip(points: &[Point]) -> Vec<[f32; 2]> {
    points.iter().map(|&p| xy32(p)).collect()
}

/// Stage 5: on the `iteration` timeline, the winning corridor's population (each agent's path
/// as a faint line strip), its best path and the best length (the convergence curve of the
/// paper's Figs. 12(c)/13(d)) against the exact corridor optimum; then the final
/// `world/optimized` path. `o` must carry its history ([`crate::optimize::optimize_corridors`]
/// with `history`); `ms` is the timed run's duration.
pub fn log_optimized(
    rec: &RecordingStream,
    o: &crate::optimize::Optimized,
    ms: f64,
) -> rerun::RecordingStreamResult<()> {
    let Some(best) = o.best_run() else {
        return Ok(());
    };
    rec.set_time_sequence(timeline::STAGE, 5);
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
    // The final path at the last iteration (and at stage 5 on the `stage` timeline).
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
        .collect();
    log_text(
        rec,
        &format!(
            "stage 5 optimize ({}, seed {}): {:.3} m on corridor {}, {:+.3} % vs its exact optimum {:.3} m; {} evaluations ({:.2} ms); corridors {}",
            o.optimizer.name(),
            o.seed,
            best.length,
            best.corridor,
            (best.length / best.corridor_optimum - 1.0) * 100.0,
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

/// Starts a `plan` recording: the blueprint, and iteration 0 on the `iteration` timeline for
/// everything before stage 5, so that the map, polygons, Maklink model and route stay in view
/// while the `iteration` timeline steps through the optimiser.
pub fn start_plan(rec: &RecordingStream) -> rerun::RecordingStreamResult<()> {
    send_blueprint(rec)?;
    rec.set_time_sequence(timeline::ITERATION, 0);
    Ok(())
}

/// Stage 6: the trajectory, its control points and polygons, Algorithm 3's bounding
/// polylines, the pieces kept straight, the certifier's closest point, and the curvature
/// against arc length (on the `arc_length_mm` timeline) under κ_max.
pub fn log_trajectory(
    rec: &RecordingStream,
    sm: &crate::pipeline::Smoothed,
    max_curvature: f64,
    (smooth_ms, certify_ms): (f64, f64),
) -> rerun::RecordingStreamResult<()> {
    let t = &sm.trajectory;
    rec.set_time_sequence(timeline::STAGE, 6);
    let dense = t.sample(crate::report::TRAJECTORY_SPACING);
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
    // Curvature against arc length, 32 samples per piece.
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

/// A baseline planner's run at stage 6: `world/baselines/{name}/path` (dark, on top) and
/// `world/baselines/{name}/visited` (expanded cells as squares, or the tree's edges, in the
/// planner's own translucent colour).
pub fn log_baseline(
    rec: &RecordingStream,
    run: &crate::baselines::BaselineRun,
) -> rerun::RecordingStreamResult<()> {
    let name = run.baseline.name();
    let rgb = baseline_colour(run.baseline);
    rec.set_time_sequence(timeline::STAGE, 6);
    log_visited(
        rec,
        &format!("world/baselines/{name}/visited"),
        &run.visited,
        rgb,
        0.4,
    )?;
    if let Some(path) = &run.path {
        rec.log(
            format!("world/baselines/{name}/path"),
            &strips(vec![path_strip(path)], [20, 20, 20], 3.0),
        )?;
    }
    log_text(
        rec,
        &format!(
            "baseline {name}: {} in {:.2} ms (+{:.2} ms preparing), {} {}",
            run.path
                .as_ref()
                .map_or("no path".to_string(), |_| format!("{:.3} m", run.length)),
            run.plan_ms,
            run.prepare_ms,
            run.work,
            if run.baseline.on_grid() {
                "expansions"
            } else {
                "samples"
            }
        ),
    )?;
    rec.reset_time();
    Ok(())
}

/// D* Lite's repair at stage 8 (after the added obstacles, as `replan` logs them at 7):
/// `world/added_obstacles`, `world/baselines/dstar-lite/replanned` and its `visited` cells.
pub fn log_baseline_replan(
    rec: &RecordingStream,
    d: &crate::baselines::planner::DstarReplan,
    added: &[Polygon],
) -> rerun::RecordingStreamResult<()> {
    let rgb = baseline_colour(crate::baselines::Baseline::DstarLite);
    rec.set_time_sequence(timeline::STAGE, 7);
    let rings: Vec<Vec<[f32; 2]>> = added.iter().map(|p| closed_strip(&p.exterior)).collect();
    rec.log(entity::ADDED_OBSTACLES, &strips(rings, [200, 0, 0], 2.0))?;
    rec.set_time_sequence(timeline::STAGE, 8);
    if let Some(path) = &d.replanned.path {
        rec.log(
            "world/baselines/dstar-lite/replanned",
            &strips(vec![path_strip(path)], rgb, 2.5),
        )?;
    }
    if let crate::baselines::Visited::Cells { centres, cell } = &d.replanned.visited {
        let pts: Vec<[f32; 2]> = centres.iter().map(|&p| xy32(p)).collect();
        rec.log(
            "world/baselines/dstar-lite/replanned/visited",
            &rerun::Points2D::new(pts)
                .with_colors([rerun::Color::from_unmultiplied_rgba(255, 0, 0, 70)])
                .with_radii([rerun::Radius::new_scene_units(*cell as f32 / 2.0)]),
        )?;
    }
    log_text(
        rec,
        &format!(
            "replan dstar-lite: {} cells blocked; repair {:.3} ms ({} expansions) vs A* {:.3} ms, D* Lite {:.3} ms from scratch",
            d.blocked_cells, d.replan_ms, d.replanned.work, d.astar_scratch_ms, d.dstar_scratch_ms
        ),
    )?;
    rec.reset_time();
    Ok(())
}

/// A planner's search range at `entity`: expanded cells as translucent squares, or tree
/// edges (or corridor lines) as translucent strips `radius` UI points wide.
fn log_visited(
    rec: &RecordingStream,
    entity: &str,
    visited: &crate::baselines::Visited,
    rgb: [u8; 3],
    radius: f32,
) -> rerun::RecordingStreamResult<()> {
    match visited {
        crate::baselines::Visited::Cells { centres, cell } => {
            let pts: Vec<[f32; 2]> = centres.iter().map(|&p| xy32(p)).collect();
            rec.log(
                entity,
                &rerun::Points2D::new(pts)
                    .with_colors([rerun::Color::from_unmultiplied_rgba(
                        rgb[0], rgb[1], rgb[2], 60,
                    )])
                    .with_radii([rerun::Radius::new_scene_units(*cell as f32 / 2.0)]),
            )
        }
        crate::baselines::Visited::Tree(edges) => {
            let strips: Vec<Vec<[f32; 2]>> =
                edges.iter().map(|&(a, b)| vec![xy32(a), xy32(b)]).collect();
            rec.log(entity, &strips_rgba(strips, rgb, radius))
        }
    }
}

/// Each planner's own colour (`compare`, the bench's bar charts): a baseline's from
/// [`baseline_colour`], the method's by optimiser; another cell side or ε than the default
/// in a darker shade of the same colour.
pub fn planner_colour(spec: &crate::bench::PlannerSpec) -> [u8; 3] {
    use crate::bench::{MethodOptimizer, PlannerSpec, planner_spec::DEFAULT_CELL};
    let (rgb, variant) = match *spec {
        PlannerSpec::Method { optimizer, epsilon } => (
            match optimizer {
                MethodOptimizer::Isoa => OPTIMIZED,
                MethodOptimizer::Soa => [150, 90, 20],
                MethodOptimizer::Exact => [150, 40, 160],
            },
            epsilon.is_some(),
        ),
        PlannerSpec::Grid { baseline, cell } => (baseline_colour(baseline), cell != DEFAULT_CELL),
        PlannerSpec::Sampling(baseline) => (baseline_colour(baseline), false),
    };
    if variant { rgb.map(|c| c / 2) } else { rgb }
}

/// Each baseline's own colour.
pub fn baseline_colour(b: crate::baselines::Baseline) -> [u8; 3] {
    use crate::baselines::Baseline::*;
    match b {
        Astar => [230, 80, 20],
        BidirAstar => [200, 40, 160],
        DstarLite => [30, 160, 200],
        Bfs => [120, 120, 0],
        Rrt => [90, 60, 200],
        Bitstar => [0, 140, 80],
    }
}

fn strips_rgba(rings: Vec<Vec<[f32; 2]>>, rgb: [u8; 3], radius: f32) -> rerun::LineStrips2D {
    rerun::LineStrips2D::new(rings)
        .with_colors([rerun::Color::from_unmultiplied_rgba(
            rgb[0], rgb[1], rgb[2], 45,
        )])
        .with_radii([rerun::Radius::new_ui_points(radius)])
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
    rec.set_time_sequence(timeline::STAGE, 5);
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
            (run.length / run.corridor_optimum - 1.0) * 100.0,
            run.evaluations
        ),
    )?;
    rec.reset_time();
    Ok(())
}

/// One planner's answer in a `gullpath compare` recording.
pub struct PlannerRun<'a> {
    /// The planner's name (`isoa`, `astar@0.1`, …).
    pub name: &'a str,
    pub rgb: [u8; 3],
    /// Start … goal, if found.
    pub path: Option<&'a [Point]>,
    /// What it searched: grid cells, tree edges, or (the method) its corridors' Maklink lines.
    pub visited: &'a crate::baselines::Visited,
    /// A line for the log and the summary table.
    pub summary: String,
}

/// The entity under which `compare` logs a planner: `world/planners/{name}` with `@` and `.`
/// spelled `_` (so `astar@0.1` is `world/planners/astar_0_1`).
pub fn planner_entity(name: &str) -> String {
    let part: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect();
    format!("world/planners/{part}")
}

/// A planner's run for `compare`: `…/path` in its colour (on top), `…/visited` translucent.
pub fn log_planner_run(
    rec: &RecordingStream,
    run: &PlannerRun,
) -> rerun::RecordingStreamResult<()> {
    let base = planner_entity(run.name);
    let rgb = run.rgb;
    log_visited(rec, &format!("{base}/visited"), run.visited, rgb, 0.6)?;
    if let Some(path) = run.path {
        rec.log(
            format!("{base}/path"),
            &strips(vec![path_strip(path)], rgb, 2.5).with_labels([run.name]),
        )?;
    }
    log_text(rec, &run.summary)
}

/// The `compare` blueprint: every planner's own view of the same map side by side (a grid),
/// one view with all the paths together, and the summary table and log.
pub fn send_compare_blueprint(
    rec: &RecordingStream,
    names: &[&str],
) -> rerun::RecordingStreamResult<()> {
    use rerun::blueprint::{
        Blueprint, BlueprintActivation, Grid, Horizontal, Spatial2DView, TextDocumentView,
        TextLogView, Vertical,
    };
    let context = [
        "/world",
        "/world/map",
        "/world/cspace/**",
        "/world/start",
        "/world/goal",
    ];
    let views: Vec<_> = names
        .iter()
        .map(|n| {
            let own = format!("{}/**", planner_entity(n));
            let mut contents: Vec<String> = context.iter().map(|s| s.to_string()).collect();
            contents.push(format!("/{own}"));
            Spatial2DView::new(*n)
                .with_origin("/")
                .with_contents(contents)
                .into()
        })
        .collect();
    let mut all: Vec<String> = context.iter().map(|s| s.to_string()).collect();
    all.extend(names.iter().map(|n| format!("/{}/path", planner_entity(n))));
    Blueprint::new(
        Horizontal::new([
            Grid::new(views).into(),
            Vertical::new([
                Spatial2DView::new("all paths")
                    .with_origin("/")
                    .with_contents(all)
                    .into(),
                TextDocumentView::new("summary")
                    .with_origin("/summary")
                    .into(),
                TextLogView::new("log").with_origin("/log").into(),
            ])
            .with_row_shares([2.0, 1.0, 1.0])
            .into(),
        ])
        .with_column_shares([3.0, 1.2]),
    )
    .send(rec, BlueprintActivation::default())
}

pub fn send_blueprint(rec: &RecordingStream) -> rerun::RecordingStreamResult<()> {
    use rerun::blueprint::{
        Blueprint, BlueprintActivation, Horizontal, Spatial2DView, TextLogView, TimeSeriesView,
        Vertical,
    };
    Blueprint::new(
        Horizontal::new([
            Spatial2DView::new("map")
                .with_origin("/")
                .with_contents(["/world/**"])
                .into(),
            Vertical::new([
                TimeSeriesView::new("convergence (m)")
                    .with_origin("/plots/optimize")
                    .into(),
                TimeSeriesView::new("curvature (1/m)")
                    .with_origin("/plots/trajectory")
                    .into(),
                TextLogView::new("log").with_origin("/log").into(),
            ])
            .with_row_shares([1.0, 1.0, 1.0])
            .into(),
        ])
        .with_column_shares([3.0, 1.0]),
    )
    .with_time_panel(rerun::blueprint::TimePanel::new().with_timeline(timeline::STAGE))
    .send(rec, BlueprintActivation::default())
}
