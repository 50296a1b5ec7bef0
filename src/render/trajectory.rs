//! The smoothed trajectory (paper Fig. 11(b)): the cubic Bezier pieces through the optimized
//! waypoints over the configuration-space obstacles, with the Dijkstra route for reference,
//! the pieces kept straight, and an inset on the sharpest piece showing its control polygon
//! and Algorithm 3's bounding polyline (at map scale a 0.4 m turning radius is invisible).

use std::path::PathBuf;

use super::canvas::{Layer, cspace_legend, cspace_outlines, query_layers};
use super::map_figure::{Inset, MapFigure};
use super::{PlanFigure, RenderError, Target, style, write};
use crate::geometry::bounding_box;
use crate::pipeline::Smoothed;

/// Writes the trajectory figure of `plan` and its smoothed, certified trajectory.
pub fn trajectory(
    plan: &PlanFigure,
    smoothed: &Smoothed,
    title: &str,
    target: &Target,
) -> Result<Vec<PathBuf>, RenderError> {
    let t = &smoothed.trajectory;
    let c = &smoothed.certificate;
    let cs = &plan.prepared.cspace;
    let curved: Vec<&crate::smooth::Piece> = t.pieces.iter().filter(|p| p.arm.is_some()).collect();
    let mut layers = vec![
        Layer::areas(
            cs.obstacles.iter().map(|o| o.polygon.clone()).collect(),
            style::CSPACE,
            0.35,
        )
        .under_map()
        .legend(cspace_legend(cs)),
        cspace_outlines(cs, 1),
    ];
    if let Some(route) = plan.routes.first() {
        layers.push(
            Layer::lines(vec![route.waypoints.clone()], style::ROUTE, 2)
                .alpha(0.7)
                .legend(format!("Dijkstra route: {:.2} m", route.length)),
        );
    }
    layers.push(
        Layer::lines(vec![t.waypoints.clone()], style::OPTIMIZED, 1)
            .dashed()
            .legend(format!(
                "optimized waypoints: {} ({} pieces)",
                t.waypoints.len(),
                t.pieces.len()
            )),
    );
    layers.push(
        Layer::lines(
            curved.iter().map(|p| p.curve.control.to_vec()).collect(),
            style::CONTROL,
            1,
        )
        .legend("Bezier control polygons"),
    );
    layers.push(
        Layer::lines(
            t.pieces
                .iter()
                .filter(|p| !p.bounds.is_empty())
                .map(|p| p.bounds.clone())
                .collect(),
            style::BOUNDS,
            1,
        )
        .legend("bounding polylines (Algorithm 3)"),
    );
    layers.push(
        Layer::lines(vec![t.sample(0.02)], style::TRAJECTORY, 3).legend(format!(
            "Bezier trajectory: {:.2} m, κ ≤ {:.2} /m",
            t.length(),
            t.max_curvature()
        )),
    );
    let fallbacks: Vec<Vec<_>> = t
        .pieces
        .iter()
        .filter(|p| p.fallback.is_some())
        .map(|p| vec![p.curve.control[0], p.curve.control[3]])
        .collect();
    if !fallbacks.is_empty() {
        let n = fallbacks.len();
        layers.push(
            Layer::lines(fallbacks, style::FALLBACK, 3)
                .legend(format!("pieces kept straight: {n}")),
        );
    }
    layers.extend(query_layers(plan.query));
    let notes = vec![
        format!(
            "certified: {} — min clearance {:.3} m for R = {} m ({} samples)",
            if c.certified { "yes" } else { "NO" },
            c.min_clearance_m,
            c.robot_radius,
            c.samples
        ),
        format!(
            "{} curved pieces, {} straight",
            curved.len(),
            t.pieces.len() - curved.len()
        ),
    ];
    // The inset shows the piece that turns the most (where smoothing is visible at all).
    let turn = |p: &crate::smooth::Piece| {
        let (a, b) = (p.curve.velocity(0.0), p.curve.velocity(1.0));
        a.perp_dot(b).atan2(a.dot(b)).abs()
    };
    let sharpest = curved.iter().max_by(|a, b| turn(a).total_cmp(&turn(b)));
    let inset = sharpest.and_then(|p| {
        let focus = bounding_box(&p.curve.control)?;
        Some(Inset {
            focus,
            min_side: 2.0,
            caption: format!(
                "largest turn ({:.0}°), zoomed: κ max {:.2} /m",
                turn(p).to_degrees(),
                p.max_curvature
            ),
            layers: None,
        })
    });
    let figure = MapFigure::new(title.to_string(), plan.map, layers, notes, inset);
    write(&figure, target)
}
