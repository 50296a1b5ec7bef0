//! The colours of every stage's geometry, shared by the Rerun recording ([`crate::record`])
//! and the figures ([`crate::render`]), so a figure and a recording of the same run read
//! alike; each planner's own colour for `compare` and the bar charts.

use crate::baselines::Baseline;
use crate::planner::{DEFAULT_CELL, MethodOptimizer, PlannerSpec};

/// An sRGB colour.
pub type Rgb = [u8; 3];

/// Grey of obstacle pixels in the recorded map image.
pub const OBSTACLE_GREY: u8 = 70;
pub const CONTOUR: Rgb = [40, 40, 40];
/// The traced contours in the recording, where they lie on the dark obstacle pixels of the
/// map image (the figures' near-black would vanish there).
pub const CONTOUR_RECORDING: Rgb = [255, 200, 0];
pub const DP: Rgb = [170, 60, 200];
pub const MDP: Rgb = [0, 170, 220];
/// Stage 2b: contour points whose tolerance was lowered, and the sub-pixel passages' saddles.
pub const REFINED: Rgb = [255, 60, 160];
pub const CSPACE: Rgb = [240, 140, 20];
pub const WORKSPACE: Rgb = [150, 150, 150];
pub const LINES: Rgb = [40, 170, 60];
pub const CELLS: Rgb = [190, 210, 190];
pub const GRAPH: Rgb = [90, 120, 230];
pub const ROUTE: Rgb = [20, 60, 220];
/// The other corridors' routes in the recording (light, under the route).
pub const ALTERNATIVE: Rgb = [120, 200, 120];
/// The other corridors' routes in a figure (the recording's light green would vanish among
/// the Maklink lines on paper).
pub const ALTERNATIVE_FIGURE: Rgb = [130, 90, 160];
pub const CORRIDOR_OPTIMUM: Rgb = [150, 40, 160];
pub const REFERENCE: Rgb = [230, 120, 0];
/// The exact yardstick's certified path.
pub const EXACT: Rgb = [0, 0, 0];
pub const POPULATION: Rgb = [150, 150, 150];
pub const BEST: Rgb = [220, 30, 60];
pub const OPTIMIZED: Rgb = [200, 0, 40];
/// Stage 5b's taut path.
pub const TIGHTENED: Rgb = [255, 120, 0];
/// Another optimiser's path on the same corridor.
pub const COMPARE: Rgb = [120, 60, 0];
pub const TRAJECTORY: Rgb = [0, 150, 60];
pub const CONTROL: Rgb = [110, 110, 220];
pub const BOUNDS: Rgb = [200, 160, 0];
pub const FALLBACK: Rgb = [255, 0, 0];
pub const START: Rgb = [0, 160, 0];
pub const GOAL: Rgb = [220, 0, 0];
pub const ADDED_OBSTACLE: Rgb = [200, 0, 0];
/// A baseline's path (dark, over its translucent search range).
pub const BASELINE_PATH: Rgb = [20, 20, 20];

/// Each baseline's own colour.
pub fn baseline_colour(b: Baseline) -> Rgb {
    match b {
        Baseline::Astar => [230, 80, 20],
        Baseline::BidirAstar => [200, 40, 160],
        Baseline::DstarLite => [30, 160, 200],
        Baseline::Bfs => [120, 120, 0],
        Baseline::Rrt => [90, 60, 200],
        Baseline::Bitstar => [0, 140, 80],
    }
}

/// Each planner's own colour (`compare`, the bench's bar charts): a baseline's from
/// [`baseline_colour`], the method's by optimiser; another cell side or ε than the default
/// in a darker shade of the same colour.
pub fn planner_colour(spec: &PlannerSpec) -> Rgb {
    let (rgb, variant) = match *spec {
        PlannerSpec::Method { paper: true, .. } => ([120, 120, 120], false),
        PlannerSpec::Method {
            optimizer, epsilon, ..
        } => (
            match optimizer {
                MethodOptimizer::Isoa => OPTIMIZED,
                MethodOptimizer::Soa => [150, 90, 20],
                MethodOptimizer::Exact => CORRIDOR_OPTIMUM,
            },
            epsilon.is_some(),
        ),
        PlannerSpec::Grid { baseline, cell } => (baseline_colour(baseline), cell != DEFAULT_CELL),
        PlannerSpec::Sampling(baseline) => (baseline_colour(baseline), false),
    };
    if variant { rgb.map(|c| c / 2) } else { rgb }
}
