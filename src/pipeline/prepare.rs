//! The per-map half of the method: contours → DP/mDP polygons → configuration space → Maklink
//! decomposition, plus the two indexes the per-query half asks (the free space's segment index
//! for the smoother, the distance field for the certifier). Built once per (map, ε, R); every
//! query on the map reuses it.

use std::time::Instant;

use crate::approx::{
    ApproxError, ApproxObstacle, Cspace, InflateError, InflateParams, RefineError, Refinement,
};
use crate::geometry::FreeSpaceIndex;
use crate::geometry::Point;
use crate::maklink::{Maklink, MaklinkError};
use crate::map::{DistanceField, OccupancyMap, TracedObstacle};

/// Everything computed from one map for one (ε, R).
#[derive(Debug, Clone)]
pub struct Prepared {
    /// Stage 1: traced obstacles (pixel-corner contours).
    pub obstacles: Vec<TracedObstacle>,
    /// Stage 2: DP and mDP polygons per obstacle.
    pub approx: Vec<ApproxObstacle>,
    /// Stage 2: the mDP polygons grown by R and merged.
    pub cspace: Cspace,
    /// Stage 3: free Maklink lines, convex cells, midpoint graph.
    pub maklink: Maklink,
    /// The configuration space's free space as a segment index (stage 6's safety checks).
    pub free: FreeSpaceIndex,
    /// The map's distance field (the certifier's lower bounds; same verdict, faster).
    pub field: DistanceField,
    /// The exact free space of the pixel model (design.md §1) that stage 5b tightens the
    /// optimised path against, and the evaluation's exact bracket reuses (`None` with `paper`
    /// or R = 0).
    pub exact: Option<crate::reference::ExactReference>,
    /// The mDP tolerance used, m (the map's; refined obstacles have their own, see
    /// `refinement`).
    pub epsilon: f64,
    /// What stage 2b approximated again so the grown polygons keep the pixels' passages
    /// (`None`: not asked for, e.g. `--paper`).
    pub refinement: Option<Refinement>,
    pub timing: PrepareTiming,
}

/// What the per-map preparation is asked for beyond ε and R.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PrepareOptions {
    /// Skip stage 2b (the paper's pipeline: one ε for every obstacle).
    pub paper: bool,
    /// Points that must stay free when their clearance is ≥ R (the queries' starts and goals).
    pub keep_free: Vec<Point>,
}

/// Per-map times, ms.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PrepareTiming {
    pub contours: f64,
    pub approx: f64,
    pub inflate: f64,
    /// Stage 2b, the refinement (0 with `paper`).
    pub refine: f64,
    pub maklink: f64,
    /// The free-space index, the distance field and the exact model.
    pub index: f64,
}

impl PrepareTiming {
    pub fn total(&self) -> f64 {
        self.contours + self.approx + self.inflate + self.refine + self.maklink + self.index
    }
}

/// Why preparing a map failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PrepareError {
    #[error(transparent)]
    Approx(#[from] ApproxError),
    #[error(transparent)]
    Inflate(#[from] InflateError),
    #[error(transparent)]
    Maklink(#[from] MaklinkError),
    #[error(transparent)]
    Refine(#[from] RefineError),
}

/// Traces, approximates (tolerance `epsilon`, m), inflates (robot radius `robot_radius`, m)
/// and decomposes `map`.
///
/// ```
/// use gullpath::map::OccupancyMap;
/// use gullpath::pipeline::prepare;
/// // A 10 m × 6 m room (0.1 m/px) with one 2 m × 2 m block in the middle.
/// let map = OccupancyMap::from_fn(100, 60, 0.1, |c, r| (40..60).contains(&c) && (20..40).contains(&r));
/// let prepared = prepare(&map, 0.2, 0.3).unwrap();
/// assert_eq!(prepared.obstacles.len(), 1);
/// assert_eq!(prepared.cspace.obstacles.len(), 1);
/// assert!(!prepared.maklink.lines.is_empty());
/// ```
pub fn prepare(
    map: &OccupancyMap,
    epsilon: f64,
    robot_radius: f64,
) -> Result<Prepared, PrepareError> {
    prepare_with(map, epsilon, robot_radius, &PrepareOptions::default())
}

/// [`prepare`] with options: the paper's pipeline (no refinement), points to keep free.
pub fn prepare_with(
    map: &OccupancyMap,
    epsilon: f64,
    robot_radius: f64,
    options: &PrepareOptions,
) -> Result<Prepared, PrepareError> {
    crate::approx::check_epsilon(epsilon)?;
    let params = InflateParams::new(robot_radius);
    let t0 = Instant::now();
    let obstacles = crate::map::trace_contours(map);
    let t1 = Instant::now();
    let mut approx = crate::approx::approximate(&obstacles, epsilon, &map.bounds())?;
    let t2 = Instant::now();
    let field = DistanceField::new(map);
    let t_field = Instant::now();
    // Stage 2b refines the mDP polygons before they are grown, so the union is built once.
    let refinement = if options.paper {
        None
    } else {
        Some(crate::approx::refine(
            map,
            &field,
            &obstacles,
            &mut approx,
            epsilon,
            &params,
            &options.keep_free,
        )?)
    };
    let t_refine = Instant::now();
    let mdp: Vec<_> = approx.iter().map(|a| a.mdp.clone()).collect();
    let fans = refinement
        .as_ref()
        .map(|r| r.fans.clone())
        .unwrap_or_default();
    let cspace = crate::approx::inflate_joined(&mdp, &fans, map.bounds(), &params)?;
    let t3 = Instant::now();
    let maklink = crate::maklink::decompose(&cspace)?;
    let t4 = Instant::now();
    let free = FreeSpaceIndex::new(&cspace.free, &cspace.workspace);
    let exact = if options.paper || robot_radius <= 0.0 {
        None
    } else {
        crate::reference::ExactReference::new(map, robot_radius).ok()
    };
    let t5 = Instant::now();
    let ms = |a: Instant, b: Instant| (b - a).as_secs_f64() * 1e3;
    Ok(Prepared {
        obstacles,
        approx,
        cspace,
        maklink,
        free,
        field,
        exact,
        epsilon,
        refinement,
        timing: PrepareTiming {
            contours: ms(t0, t1),
            approx: ms(t1, t2),
            inflate: ms(t_refine, t3),
            refine: if options.paper {
                0.0
            } else {
                ms(t_field, t_refine)
            },
            maklink: ms(t3, t4),
            index: ms(t2, t_field) + ms(t4, t5),
        },
    })
}
