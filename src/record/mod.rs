//! Rerun recordings of the pipeline (design.md §6): the only module that talks to Rerun.
//!
//! All geometry is logged in world metres under `world/`. The 2D view draws y downwards, so
//! `world` carries a static transform that flips y: the map then appears upright, and the map
//! image (in pixels) carries its own transform (scale = resolution, translation = origin) so it
//! lies exactly under the geometry. Stepping the `stage` timeline reveals the pipeline stage by
//! stage ([`Stage`]). A plan recording is written by a [`PlanRecorder`], the pipeline's
//! observer: the method runs once and the recording listens. `stages` logs the method's
//! stages, `baselines` the baselines and `compare`, `blueprint` the views.

use std::path::{Path, PathBuf};

use rerun::{RecordingStream, RecordingStreamBuilder};

use crate::geometry::{Point, Polygon};
use crate::palette::Rgb;
use crate::pipeline::Stage;

mod baselines;
mod blueprint;
mod info;
mod stages;

pub use baselines::{
    PlannerRun, log_baseline, log_baseline_replan, log_planner_run, planner_entity,
};
pub use blueprint::{
    ComparePlanner, Counts, Kind, TAB_ENV, Tab, send_blueprint, send_compare_blueprint, tabs,
};
pub use info::{BUILD, RunInfo, command_line};
pub use stages::{
    PlanRecorder, log_approximations, log_comparison, log_contours, log_evaluation, log_map,
    log_no_path, log_optimized, log_polygons, log_prepared, log_query, log_replanned, log_routes,
    log_trajectory,
};

/// Entity paths of design.md §6, defined once.
pub mod entity {
    pub const WORLD: &str = "world";
    pub const MAP: &str = "world/map";
    pub const CONTOURS: &str = "world/contours";
    pub const DP: &str = "world/dp";
    pub const MDP: &str = "world/mdp";
    /// Stage 2b: the contour points refined near closed passages.
    pub const REFINED: &str = "world/mdp/refined";
    /// Stage 2b: the bottlenecks of sub-pixel passages kept open.
    pub const SADDLES: &str = "world/mdp/saddles";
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
    /// Stage 5b: the optimised path made taut against the pixel model.
    pub const TIGHTENED: &str = "world/tightened";
    /// Stage 4's exact yardstick: a certified path of the exact bracket's upper length.
    pub const EXACT_REFERENCE: &str = "world/reference/exact";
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
    /// What produced the recording (a Markdown table of its properties, static).
    pub const CONFIGURATION: &str = "configuration";
}

/// Timelines.
pub mod timeline {
    /// The pipeline stage, numbered by [`crate::pipeline::Stage`]: 0 map, 1 contours,
    /// 2 polygons, 3 maklink, 4 route, 5 optimize, 6 trajectory; a replan run adds 7 (the
    /// Maklink model after the added obstacles) and 8 (the new route).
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
    #[error(transparent)]
    Output(crate::output::OutputError),
}

/// A recording on its way to a claimed output ([`crate::output::OutputTarget`]): a regular
/// file is streamed to a temporary file beside it and renamed into place by
/// [`Recording::finish`]; a device, FIFO or stdout gets the whole recording at the end.
pub struct Recording {
    stream: RecordingStream,
    sink: Sink,
}

enum Sink {
    None,
    File(crate::output::OutputStream),
    Memory(rerun::sink::MemorySinkStorage, crate::output::OutputTarget),
}

impl Recording {
    /// Starts a recording that will end up at `target`.
    pub fn create(target: &crate::output::OutputTarget) -> Result<Recording, RecordError> {
        let err = |reason: String| RecordError::Write {
            path: target.path().to_path_buf(),
            reason,
        };
        let builder = RecordingStreamBuilder::new("gullpath");
        if target.is_direct() || target.is_stdout() {
            let (stream, storage) = builder.memory().map_err(|e| err(e.to_string()))?;
            return Ok(Recording {
                stream,
                sink: Sink::Memory(storage, target.clone()),
            });
        }
        let out = target.stream().map_err(RecordError::Output)?;
        let temp = out
            .path()
            .ok_or_else(|| err("no temporary file".into()))?
            .to_path_buf();
        let stream = builder.save(&temp).map_err(|e| err(e.to_string()))?;
        Ok(Recording {
            stream,
            sink: Sink::File(out),
        })
    }

    /// A recording that discards everything (for callers that do not record).
    pub fn disabled() -> Recording {
        Recording {
            stream: RecordingStream::disabled(),
            sink: Sink::None,
        }
    }

    pub fn stream(&self) -> &RecordingStream {
        &self.stream
    }

    /// Flushes and moves the file into place (or writes the device).
    pub fn finish(self) -> Result<(), RecordError> {
        let err = |path: &Path, reason: String| RecordError::Write {
            path: path.to_path_buf(),
            reason,
        };
        match self.sink {
            Sink::None => Ok(()),
            Sink::File(out) => {
                let path = out.target().path().to_path_buf();
                self.stream
                    .flush_blocking()
                    .map_err(|e| err(&path, e.to_string()))?;
                drop(self.stream);
                out.commit().map_err(RecordError::Output)
            }
            Sink::Memory(storage, target) => {
                let bytes = storage
                    .drain_as_bytes()
                    .map_err(|e| err(target.path(), e.to_string()))?;
                drop(self.stream);
                target.write(&bytes).map_err(RecordError::Output)
            }
        }
    }
}

fn color([r, g, b]: Rgb) -> rerun::Color {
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

fn strips(rings: Vec<Vec<[f32; 2]>>, rgb: Rgb, radius: f32) -> rerun::LineStrips2D {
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

fn xy32(p: Point) -> [f32; 2] {
    [p.x as f32, p.y as f32]
}

fn path_strip(points: &[Point]) -> Vec<[f32; 2]> {
    points.iter().map(|&p| xy32(p)).collect()
}

/// Puts what follows on `stage`'s step of the `stage` timeline.
fn set_stage(rec: &RecordingStream, stage: Stage) {
    rec.set_time_sequence(timeline::STAGE, stage.index());
}
