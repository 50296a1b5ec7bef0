//! The stages that exist so far, run in order with their timings: map → contours → DP/mDP →
//! configuration space. Pure: no I/O besides what the caller already loaded.

use std::time::Instant;

use crate::approx::{
    ApproxError, ApproxObstacle, Cspace, InflateError, InflateParams, approximate, inflate,
};
use crate::map::{OccupancyMap, TracedObstacle, trace_contours};

/// Wall-clock time per stage, ms.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct Timing {
    pub load: f64,
    pub contours: f64,
    pub approx: f64,
    pub inflate: f64,
    pub total: f64,
}

/// Everything computed from one map for one (ε, R).
#[derive(Debug, Clone)]
pub struct Prepared {
    pub obstacles: Vec<TracedObstacle>,
    pub approx: Vec<ApproxObstacle>,
    pub cspace: Cspace,
    pub epsilon: f64,
    pub timing: Timing,
}

/// Why preparing a map failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PrepareError {
    #[error(transparent)]
    Approx(#[from] ApproxError),
    #[error(transparent)]
    Inflate(#[from] InflateError),
}

/// Traces, approximates (tolerance `epsilon`, m) and inflates (robot radius `robot_radius`, m).
pub fn prepare(
    map: &OccupancyMap,
    epsilon: f64,
    robot_radius: f64,
) -> Result<Prepared, PrepareError> {
    crate::approx::check_epsilon(epsilon)?;
    let params = InflateParams::new(robot_radius);
    let t0 = Instant::now();
    let obstacles = trace_contours(map);
    let t1 = Instant::now();
    let approx = approximate(&obstacles, epsilon, &map.bounds())?;
    let t2 = Instant::now();
    let mdp: Vec<_> = approx.iter().map(|a| a.mdp.clone()).collect();
    let cspace = inflate(&mdp, map.bounds(), &params)?;
    let t3 = Instant::now();
    let ms = |a: Instant, b: Instant| (b - a).as_secs_f64() * 1e3;
    Ok(Prepared {
        obstacles,
        approx,
        cspace,
        epsilon,
        timing: Timing {
            load: 0.0,
            contours: ms(t0, t1),
            approx: ms(t1, t2),
            inflate: ms(t2, t3),
            total: ms(t0, t3),
        },
    })
}
