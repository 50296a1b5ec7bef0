//! The main figure (paper Fig. 11(a)): the free Maklink lines, the convex cells they cut the
//! free space into, the midpoint graph, the Dijkstra route over the midpoints (blue) and the
//! optimized path (red; the paper's purple), with the trajectory optionally overlaid.
//! `plan --figure` writes this one.

use std::path::PathBuf;

use super::canvas::{Layer, cspace_legend, cspace_outlines, query_layers};
use super::map_figure::MapFigure;
use super::{PlanFigure, RenderError, Target, style, write};
use crate::geometry::Polygon;
use crate::maklink::Maklink;
use crate::smooth::Trajectory;

/// Colours the cells so that two cells sharing a Maklink line differ (greedy; cells are
/// convex and few share a line with many others, so the palette rarely runs out — when it
/// does the colour repeats, which only costs contrast).
pub(crate) fn cell_colours(m: &Maklink, palette: usize) -> Vec<usize> {
    let mut colour = vec![usize::MAX; m.cells.len()];
    for k in 0..m.cells.len() {
        let used: Vec<usize> = m
            .cells
            .get(k)
            .lines()
            .filter_map(|l| m.lines.get(l))
            .flat_map(|l| l.cells)
            .filter(|&c| c != k && c < colour.len())
            .map(|c| colour[c])
            .collect();
        colour[k] = (0..palette)
            .find(|c| !used.contains(c))
            .unwrap_or(k % palette);
    }
    colour
}

/// The Maklink model's layers: cells, configuration-space outlines, lines, graph, midpoints.
pub(crate) fn model_layers(plan: &PlanFigure) -> Vec<Layer> {
    let m = &plan.prepared.maklink;
    let colours = cell_colours(m, style::CELL_FILLS.len());
    let mut layers: Vec<Layer> = style::CELL_FILLS
        .iter()
        .enumerate()
        .map(|(i, &rgb)| {
            let cells: Vec<Polygon> = m
                .cells
                .iter()
                .zip(&colours)
                .filter(|(_, c)| **c == i)
                .map(|(cell, _)| Polygon::new(cell.ring.to_vec(), vec![]))
                .collect();
            Layer::areas(cells, rgb, 0.6)
        })
        .collect();
    if let Some(first) = layers.first_mut() {
        first.legend = Some(format!("convex free cells: {}", m.cells.len()));
    }
    let cs = &plan.prepared.cspace;
    layers.push(cspace_outlines(cs, 2).legend(cspace_legend(cs)));
    layers.push(
        Layer::lines(
            m.lines.iter().map(|l| vec![l.a, l.b]).collect(),
            style::LINES,
            1,
        )
        .legend(format!("free Maklink lines: {}", m.lines.len())),
    );
    layers.push(
        Layer::lines(
            m.edges()
                .map(|(i, j, _)| vec![m.lines[i].midpoint(), m.lines[j].midpoint()])
                .collect(),
            style::GRAPH,
            1,
        )
        .alpha(0.45)
        .legend(format!("midpoint graph: {} edges", m.edge_count())),
    );
    layers.push(Layer::dots(
        m.lines.iter().map(|l| l.midpoint()).collect(),
        2,
        style::GRAPH,
    ));
    layers
}

/// The Dijkstra route and the optimized path (and `overlay`), then S and T.
pub(crate) fn path_layers(plan: &PlanFigure, overlay: Option<&Trajectory>) -> Vec<Layer> {
    let mut layers = Vec::new();
    let others: Vec<Vec<_>> = plan
        .routes
        .iter()
        .skip(1)
        .map(|c| c.waypoints.clone())
        .collect();
    if !others.is_empty() {
        let n = others.len();
        layers.push(
            Layer::lines(others, style::ALTERNATIVE, 2)
                .dashed()
                .legend(format!("other corridors' routes: {n}")),
        );
    }
    if let Some(r) = plan.evaluation.and_then(|e| e.cspace_optimum.as_ref()) {
        layers.push(
            Layer::lines(vec![r.points.clone()], style::REFERENCE, 2)
                .dashed()
                .legend(format!("visibility-graph optimum: {:.2} m", r.length)),
        );
    }
    if let Some(route) = plan.routes.first() {
        layers.push(
            Layer::lines(vec![route.waypoints.clone()], style::ROUTE, 3)
                .legend(format!("Dijkstra route: {:.2} m", route.length)),
        );
    }
    if let Some((o, best)) = plan.optimized.and_then(|o| Some((o, o.best_run()?))) {
        layers.push(
            Layer::lines(vec![best.points.clone()], style::OPTIMIZED, 3).legend(format!(
                "{} optimized path: {:.2} m (corridor {})",
                super::optimizer_label(o.optimizer.name()),
                best.length,
                best.corridor
            )),
        );
    }
    if let Some(t) = overlay {
        layers.push(
            Layer::lines(vec![t.sample(0.05)], style::TRAJECTORY, 2)
                .legend(format!("Bezier trajectory: {:.2} m", t.length())),
        );
    }
    layers.extend(query_layers(plan.query));
    layers
}

/// Lengths against the visibility-graph optimum, ε and R.
pub(crate) fn plan_notes(plan: &PlanFigure) -> Vec<String> {
    let p = plan.prepared;
    let mut notes = vec![format!(
        "ε = {} m, R = {} m",
        p.epsilon, p.cspace.robot_radius
    )];
    if let Some(best) = plan.optimized.and_then(|o| o.best_run()) {
        notes.push(format!(
            "exact optimum of the same corridor: {:.2} m ({:+.3} %)",
            best.corridor_optimum,
            crate::pipeline::gap_percent(best.length, best.corridor_optimum)
        ));
        if let Some(r) = plan.evaluation.and_then(|e| e.cspace_optimum.as_ref()) {
            notes.push(format!(
                "optimized path vs the visibility-graph optimum: {:+.2} %",
                crate::pipeline::gap_percent(best.length, r.length)
            ));
        }
    }
    notes
}

/// Writes the main figure of `plan`, with `overlay` drawn over the paths if given.
pub fn maklink(
    plan: &PlanFigure,
    overlay: Option<&Trajectory>,
    title: &str,
    target: &Target,
) -> Result<Vec<PathBuf>, RenderError> {
    let mut layers = model_layers(plan);
    layers.extend(path_layers(plan, overlay));
    let figure = MapFigure::new(title.to_string(), plan.map, layers, plan_notes(plan), None);
    write(&figure, target)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn neighbouring_cells_get_different_colours() {
        let boxes = crate::maklink::fixtures::staggered_boxes();
        let m = crate::maklink::fixtures::room(12.0, 8.0, &boxes);
        let colours = cell_colours(&m, 6);
        assert_eq!(colours.len(), m.cells.len());
        for l in &m.lines {
            assert_ne!(colours[l.cells[0]], colours[l.cells[1]], "{l:?}");
        }
    }
}
