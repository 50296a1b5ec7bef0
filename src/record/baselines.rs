//! The baselines' answers (path, search range) and `gullpath compare`'s planners, each under
//! its own entity subtree and colour.

use rerun::RecordingStream;

use super::{closed_strip, entity, log_text, path_strip, polygon_strips, set_stage, strips, xy32};
use crate::geometry::Point;
use crate::geometry::Polygon;
use crate::palette::*;
use crate::pipeline::Stage;

/// A baseline planner's run at stage 6: `world/baselines/{name}/path` (dark, on top) and
/// `world/baselines/{name}/visited` (expanded cells as squares, or the tree's edges, in the
/// planner's own translucent colour).
pub fn log_baseline(
    rec: &RecordingStream,
    run: &crate::baselines::BaselineRun,
) -> rerun::RecordingStreamResult<()> {
    let name = run.baseline.name();
    let rgb = baseline_colour(run.baseline);
    set_stage(rec, Stage::Trajectory);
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
    set_stage(rec, Stage::Replan);
    let rings: Vec<Vec<[f32; 2]>> = added.iter().map(|p| closed_strip(&p.exterior)).collect();
    rec.log(entity::ADDED_OBSTACLES, &strips(rings, [200, 0, 0], 2.0))?;
    set_stage(rec, Stage::Rerouted);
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

fn strips_rgba(rings: Vec<Vec<[f32; 2]>>, rgb: [u8; 3], radius: f32) -> rerun::LineStrips2D {
    rerun::LineStrips2D::new(rings)
        .with_colors([rerun::Color::from_unmultiplied_rgba(
            rgb[0], rgb[1], rgb[2], 45,
        )])
        .with_radii([rerun::Radius::new_ui_points(radius)])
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
    /// The method's own configuration space when its ε is not the scenario's, logged at
    /// `…/cspace/{k}` (the scenario's is `world/cspace`).
    pub cspace: Option<&'a crate::approx::Cspace>,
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

/// A planner's run for `compare`: `…/path` in its colour (on top), `…/visited` translucent,
/// and a method configuration's own `…/cspace/{k}`.
pub fn log_planner_run(
    rec: &RecordingStream,
    run: &PlannerRun,
) -> rerun::RecordingStreamResult<()> {
    let base = planner_entity(run.name);
    let rgb = run.rgb;
    log_visited(rec, &format!("{base}/visited"), run.visited, rgb, 0.6)?;
    if let Some(cs) = run.cspace {
        for (k, o) in cs.obstacles.iter().enumerate() {
            rec.log(
                format!("{base}/cspace/{k}"),
                &strips(polygon_strips(&o.polygon), CSPACE, 1.5),
            )?;
        }
    }
    if let Some(path) = run.path {
        rec.log(
            format!("{base}/path"),
            &strips(vec![path_strip(path)], rgb, 2.5).with_labels([run.name]),
        )?;
    }
    log_text(rec, &run.summary)
}
