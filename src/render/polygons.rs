//! The polygonal approximation of the obstacles for one ε (paper Figs. 8–10): the occupancy
//! map (grey), the traced contours, the classic DP polygons (purple, dashed: they may cut the
//! obstacle) and the mDP polygons (light blue areas: they enclose it), with the vertex counts
//! and the redundant-area ratio of Tables 1–2; an inset shows the largest obstacle up close,
//! as Fig. 8 does.

use std::path::PathBuf;

use super::canvas::{Layer, polygon_rings};
use super::map_figure::{Inset, MapFigure};
use super::{RenderError, Target, style, write};
use crate::map::OccupancyMap;
use crate::pipeline::Prepared;

/// Writes the DP/mDP figure of `prepared` (one ε) over `map` to `target`.
pub fn polygons(
    map: &OccupancyMap,
    prepared: &Prepared,
    title: &str,
    target: &Target,
) -> Result<Vec<PathBuf>, RenderError> {
    let approx = &prepared.approx;
    let (mdp_vertices, ratio) = crate::approx::totals(approx);
    let dp_vertices: usize = approx.iter().map(|a| a.dp_vertices()).sum();
    let points: usize = prepared.obstacles.iter().map(|o| o.contour_points()).sum();
    let grey = super::raster::OBSTACLE_GREY;
    let layers = vec![
        Layer::areas(vec![], [grey; 3], 1.0).legend(format!(
            "obstacles: {} ({} occupied pixels)",
            prepared.obstacles.len(),
            map.occupied_count()
        )),
        Layer::areas(
            approx.iter().map(|a| a.mdp.clone()).collect(),
            style::MDP,
            0.45,
        )
        .under_map()
        .legend(format!(
            "mDP polygons: {mdp_vertices} vertices, redundant area +{:.1} %",
            ratio * 100.0
        )),
        Layer::rings(
            prepared
                .obstacles
                .iter()
                .flat_map(|o| std::iter::once(o.outer.clone()).chain(o.holes.iter().cloned()))
                .collect(),
            style::CONTOUR,
            1,
        )
        .legend(format!("traced contours: {points} points")),
        Layer::rings(
            approx.iter().flat_map(|a| polygon_rings(&a.mdp)).collect(),
            style::MDP,
            2,
        ),
        Layer::rings(approx.iter().map(|a| a.dp.clone()).collect(), style::DP, 2)
            .dashed()
            .legend(format!(
                "DP polygons: {dp_vertices} vertices (may cut obstacles)"
            )),
    ];
    let mut notes = vec![format!(
        "ε = {} m, {} contour points → {} mDP vertices",
        prepared.epsilon, points, mdp_vertices
    )];
    // The inset zooms on the largest obstacle small enough for a zoom to show more than the
    // whole map does (at most a quarter of the map's shorter side), as Fig. 8 shows one.
    let limit = 0.25 * map.width_m().min(map.height_m());
    let boxed = || {
        approx
            .iter()
            .enumerate()
            .filter_map(|(k, a)| Some((k, a, a.mdp.bounding_box()?)))
    };
    let chosen = boxed()
        .find(|(_, _, b)| b.width().max(b.height()) <= limit)
        .or_else(|| boxed().next());
    let inset = chosen.map(|(k, a, b)| {
        notes.push(format!(
            "obstacle {k} (inset): {} contour points; DP {} and mDP {} vertices; redundant area +{:.1} %",
            a.contour_points,
            a.dp_vertices(),
            a.mdp_vertices(),
            a.redundant_area_ratio() * 100.0
        ));
        Inset {
            focus: b,
            min_side: 4.0,
            caption: format!("obstacle {k} (by area), zoomed"),
            layers: None,
        }
    });
    let figure = MapFigure::new(title.to_string(), map, layers, notes, inset);
    write(&figure, target)
}
