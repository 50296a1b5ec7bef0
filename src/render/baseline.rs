//! A baseline planner's result with its search range (paper Fig. 11(c)–(h)): the path (dark)
//! over what the planner visited, in the planner's own translucent colour — expanded grid
//! cells as squares (A*, bidirectional A*, D* Lite, BFS) or the tree's edges (RRT, BIT*).

use std::collections::HashSet;
use std::path::PathBuf;

use super::canvas::{Layer, cspace_legend, cspace_outlines, query_layers};
use super::map_figure::MapFigure;
use super::{RenderError, Target, style, write};
use crate::approx::Cspace;
use crate::baselines::{BaselineRun, Visited};
use crate::map::{OccupancyMap, Query};

/// Writes the figure of `run` for `query` on `map`; with `cspace`, its obstacles' outlines
/// (R around the obstacles) are drawn for reference.
pub fn baseline(
    map: &OccupancyMap,
    cspace: Option<&Cspace>,
    run: &BaselineRun,
    query: Query,
    title: &str,
    target: &Target,
) -> Result<Vec<PathBuf>, RenderError> {
    let rgb = crate::palette::baseline_colour(run.baseline);
    let name = run.baseline.name();
    let mut layers = Vec::new();
    let visited = match &run.visited {
        Visited::Cells { centres, cell } => {
            let distinct: HashSet<(i64, i64)> = centres
                .iter()
                .map(|p| ((p.x / cell).floor() as i64, (p.y / cell).floor() as i64))
                .collect();
            layers.push(
                Layer::squares(centres.clone(), *cell, rgb, 0.4).legend(format!(
                    "expanded cells: {} ({} m cells)",
                    distinct.len(),
                    cell
                )),
            );
            format!("{} expansions", run.work)
        }
        Visited::Tree(edges) => {
            layers.push(
                Layer::lines(edges.iter().map(|&(a, b)| vec![a, b]).collect(), rgb, 1)
                    .alpha(0.55)
                    .legend(format!("tree edges: {}", edges.len())),
            );
            format!("{} samples", run.work)
        }
    };
    if let Some(cs) = cspace {
        layers.push(cspace_outlines(cs, 1).alpha(0.8).legend(cspace_legend(cs)));
    }
    match &run.path {
        Some(path) => layers.push(
            Layer::lines(vec![path.clone()], style::BASELINE_PATH, 3)
                .legend(format!("{name} path: {:.2} m", run.length)),
        ),
        None => layers.push(
            Layer::lines(vec![], style::BASELINE_PATH, 3).legend(format!(
                "{name}: no path ({})",
                run.failure.as_deref().unwrap_or("not found")
            )),
        ),
    }
    layers.extend(query_layers(query));
    let mut notes = vec![format!(
        "planning {:.2} ms per query, {visited}",
        run.plan_ms
    )];
    if run.baseline.on_grid() {
        notes.push(format!(
            "+ {:.2} ms building the grid (once per map)",
            run.prepare_ms
        ));
    }
    let figure = MapFigure::new(title.to_string(), map, layers, notes, None);
    write(&figure, target)
}
