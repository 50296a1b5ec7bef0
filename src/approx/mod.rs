//! Stage 2: polygonal approximation of the traced obstacles (paper §3, §6.1).
//!
//! - [`douglas_peucker`]: the classic DP polygon, for comparison (it may cut the obstacle).
//! - [`mdp`]: the paper's modified DP polygon, which encloses every contour point.
//! - [`inflate`]: the configuration space: mDP polygons grown by the robot radius and merged.
//! - [`sweep`]: the ε sweep of Tables 1–2 (vertices, redundant-area ratio, stable intervals).

pub mod douglas_peucker;
pub mod inflate;
pub mod mdp;
pub mod refine;
mod saddles;
pub mod sweep;

pub use douglas_peucker::{
    Tolerance, douglas_peucker_closed, douglas_peucker_closed_simple, douglas_peucker_closed_with,
    douglas_peucker_ring, douglas_peucker_ring_with,
};
pub use inflate::{
    Cspace, CspaceObstacle, FanSpot, FineFans, InflateError, InflateParams, inflate, inflate_joined,
};
pub use mdp::{
    Construction, MdpParams, MdpRing, mdp_hole, mdp_hole_with, mdp_hole_with_params, mdp_outer,
    mdp_outer_from_dp, mdp_outer_with, mdp_outer_with_params,
};
pub use refine::{RefineError, RefinedObstacle, Refinement, refine};

use crate::geometry::{Point, Polygon, Rect, clip_ring_to_rect, signed_area};
use crate::map::TracedObstacle;

/// Why an approximation cannot be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ApproxError {
    #[error("epsilon must be a finite number > 0 m, got {0}")]
    BadEpsilon(f64),
}

/// One obstacle's DP and mDP polygons and the measures of Tables 1–2.
#[derive(Debug, Clone, PartialEq)]
pub struct ApproxObstacle {
    /// Classic DP polygon of the outer contour (not guaranteed to enclose it).
    pub dp: Vec<Point>,
    /// The mDP polygon: the outer mDP ring and the holes that stay free.
    pub mdp: Polygon,
    /// How the outer mDP ring was obtained.
    pub construction: Construction,
    /// Contour points over all rings.
    pub contour_points: usize,
    /// Holes of the traced obstacle filled because their mDP ring was not valid.
    pub filled_holes: usize,
    /// Area of the traced obstacle, m².
    pub obstacle_area: f64,
    /// Area of the mDP polygon inside the map, m².
    pub mdp_area: f64,
}

impl ApproxObstacle {
    pub fn dp_vertices(&self) -> usize {
        self.dp.len()
    }
    pub fn mdp_vertices(&self) -> usize {
        self.mdp.vertex_count()
    }
    /// (area(mDP polygon) − area(obstacle)) / area(obstacle), the paper's redundant-area ratio
    /// (Tables 1–2), with the polygon's area taken inside the map.
    pub fn redundant_area_ratio(&self) -> f64 {
        (self.mdp_area - self.obstacle_area) / self.obstacle_area
    }
}

/// Checks ε: finite and positive.
pub fn check_epsilon(epsilon: f64) -> Result<(), ApproxError> {
    if epsilon.is_finite() && epsilon > 0.0 {
        Ok(())
    } else {
        Err(ApproxError::BadEpsilon(epsilon))
    }
}

/// DP and mDP polygons of one traced obstacle at tolerance `epsilon` (m); `map` is the map
/// rectangle, inside which the mDP area is measured.
pub fn approximate_obstacle(
    obstacle: &TracedObstacle,
    epsilon: f64,
    map: &Rect,
) -> Result<ApproxObstacle, ApproxError> {
    check_epsilon(epsilon)?;
    Ok(approximate_rings(
        obstacle,
        Tolerance::Uniform(epsilon),
        |_| Tolerance::Uniform(epsilon),
        map,
    ))
}

/// Per-point DP tolerances of one traced obstacle (m): one per point of its outer ring and of
/// each hole. Stage 2b lowers them only near where the obstacle's grown polygon closed a
/// passage, so the rest of the outline keeps the map's ε (and its few vertices).
#[derive(Debug, Clone, PartialEq)]
pub struct PointTolerances {
    pub outer: Vec<f64>,
    pub holes: Vec<Vec<f64>>,
}

impl PointTolerances {
    /// ε at every point of `obstacle`.
    pub fn uniform(obstacle: &TracedObstacle, epsilon: f64) -> PointTolerances {
        PointTolerances {
            outer: vec![epsilon; obstacle.outer.len()],
            holes: obstacle
                .holes
                .iter()
                .map(|h| vec![epsilon; h.len()])
                .collect(),
        }
    }

    /// The smallest tolerance of any point.
    pub fn finest(&self) -> f64 {
        self.outer
            .iter()
            .chain(self.holes.iter().flatten())
            .copied()
            .fold(f64::INFINITY, f64::min)
    }
}

/// [`approximate_obstacle`] with a tolerance per contour point (all of them > 0).
pub fn approximate_obstacle_with(
    obstacle: &TracedObstacle,
    tolerances: &PointTolerances,
    map: &Rect,
) -> Result<ApproxObstacle, ApproxError> {
    if let Some(&bad) = tolerances
        .outer
        .iter()
        .chain(tolerances.holes.iter().flatten())
        .find(|e| !(e.is_finite() && **e > 0.0))
    {
        return Err(ApproxError::BadEpsilon(bad));
    }
    Ok(approximate_rings(
        obstacle,
        Tolerance::PerPoint(&tolerances.outer),
        |h| Tolerance::PerPoint(&tolerances.holes[h]),
        map,
    ))
}

fn approximate_rings<'a>(
    obstacle: &TracedObstacle,
    outer_tolerance: Tolerance<'a>,
    hole_tolerance: impl Fn(usize) -> Tolerance<'a>,
    map: &Rect,
) -> ApproxObstacle {
    // One DP run for both the DP polygon and the mDP ring built on it.
    let plain = douglas_peucker_closed_with(&obstacle.outer, outer_tolerance);
    let dp = plain.iter().map(|&k| obstacle.outer[k]).collect();
    let outer = mdp_outer_from_dp(&obstacle.outer, plain, &MdpParams::default());
    let mut holes = Vec::new();
    let mut filled_holes = 0;
    for (h, hole) in obstacle.holes.iter().enumerate() {
        match mdp_hole_with(hole, hole_tolerance(h)) {
            Some(h) => holes.push(h.ring),
            None => filled_holes += 1,
        }
    }
    let mdp_area = signed_area(&clip_ring_to_rect(&outer.ring, map))
        + holes.iter().map(|h| signed_area(h)).sum::<f64>();
    ApproxObstacle {
        dp,
        mdp: Polygon::new(outer.ring, holes),
        construction: outer.construction,
        contour_points: obstacle.contour_points(),
        filled_holes,
        obstacle_area: obstacle.area,
        mdp_area,
    }
}

/// [`approximate_obstacle`] for every obstacle, in order.
pub fn approximate(
    obstacles: &[TracedObstacle],
    epsilon: f64,
    map: &Rect,
) -> Result<Vec<ApproxObstacle>, ApproxError> {
    obstacles
        .iter()
        .map(|o| approximate_obstacle(o, epsilon, map))
        .collect()
}

/// Totals over a set of obstacles: vertices and redundant-area ratio
/// (Σ mDP area − Σ obstacle area) / Σ obstacle area.
pub fn totals(approx: &[ApproxObstacle]) -> (usize, f64) {
    let vertices = approx.iter().map(ApproxObstacle::mdp_vertices).sum();
    let poly: f64 = approx.iter().map(|a| a.mdp_area).sum();
    let obs: f64 = approx.iter().map(|a| a.obstacle_area).sum();
    (vertices, if obs > 0.0 { (poly - obs) / obs } else { 0.0 })
}
