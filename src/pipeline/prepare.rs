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
    /// Stage 1: traced obstacles (pixel-corner contours); empty with
    /// [`PrepareOptions::lean`].
    pub obstacles: Vec<TracedObstacle>,
    /// Stage 2: DP and mDP polygons per obstacle; empty with [`PrepareOptions::lean`].
    pub approx: Vec<ApproxObstacle>,
    /// Stage 2: the mDP polygons grown by R and merged (`cspace.obstacles` is empty with
    /// [`PrepareOptions::lean`]; the free space is always there).
    pub cspace: Cspace,
    /// The counts of stages 1–2, kept also when their results are not.
    pub totals: StageTotals,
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
    /// Drop the traced contours and the DP/mDP polygons once the c-space is grown from them,
    /// and the c-space obstacles once the free space is cut out (only [`Prepared::totals`]
    /// stays of them): the queries never read them, only reports, recordings and figures
    /// that show the stages do. On a noisy 8000 × 8000 px map they are about 200 MB, in
    /// more than a million small allocations, held through every later step's peak.
    pub lean: bool,
}

/// The counts of stages 1–2, taken before [`PrepareOptions::lean`] drops what they count;
/// the JSON report's `totals` as they are (design.md's field order).
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct StageTotals {
    /// Traced obstacles (= DP/mDP polygons).
    pub obstacles: usize,
    pub contour_points: usize,
    pub dp_vertices: usize,
    pub mdp_vertices: usize,
    pub cspace_obstacles: usize,
    pub cspace_vertices: usize,
    /// (area(mDP polygons) − area(obstacles)) / area(obstacles) ([`crate::approx::totals`]).
    pub redundant_area_ratio: f64,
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
    /// The whole preparation's elapsed time: it can be less than the steps' sum, since the
    /// exact model is built on a second thread beside the others.
    pub wall: f64,
}

impl PrepareTiming {
    /// The preparation's elapsed time, ms ([`Self::wall`]).
    pub fn total(&self) -> f64 {
        self.wall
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

/// A step of the per-map preparation, in the order they run (for a progress display: on a
/// noisy 8000 × 8000 px map each takes seconds).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PrepareStep {
    Contours,
    Approximate,
    DistanceField,
    Refine,
    Inflate,
    Maklink,
    FreeSpaceIndex,
}

impl PrepareStep {
    /// Every step, in order.
    pub const ALL: [PrepareStep; 7] = [
        PrepareStep::Contours,
        PrepareStep::Approximate,
        PrepareStep::DistanceField,
        PrepareStep::Refine,
        PrepareStep::Inflate,
        PrepareStep::Maklink,
        PrepareStep::FreeSpaceIndex,
    ];

    /// The step's place in [`Self::ALL`], from 1 (for "step 3 of 7").
    pub fn number(self) -> usize {
        Self::ALL
            .iter()
            .position(|&s| s == self)
            .map_or(0, |k| k + 1)
    }

    /// What the step does, for a progress line.
    pub fn describe(self) -> &'static str {
        match self {
            PrepareStep::Contours => "stage 1: tracing the obstacle contours",
            PrepareStep::Approximate => "stage 2: DP and mDP polygons",
            PrepareStep::DistanceField => "the map's distance field",
            PrepareStep::Refine => "stage 2b: refining the polygons at narrow passages",
            PrepareStep::Inflate => "stage 2: growing the polygons by R and merging them",
            PrepareStep::Maklink => "stage 3: Maklink lines and convex cells",
            PrepareStep::FreeSpaceIndex => "the free space's segment index",
        }
    }
}

/// [`prepare`] with options: the paper's pipeline (no refinement), points to keep free.
pub fn prepare_with(
    map: &OccupancyMap,
    epsilon: f64,
    robot_radius: f64,
    options: &PrepareOptions,
) -> Result<Prepared, PrepareError> {
    prepare_observed(map, epsilon, robot_radius, options, &mut |_| {})
}

/// [`prepare_with`], calling `step` as each step starts (outside the timed spans). The exact
/// model of the pixels is not announced: it is built beside the other steps.
pub fn prepare_observed(
    map: &OccupancyMap,
    epsilon: f64,
    robot_radius: f64,
    options: &PrepareOptions,
    step: &mut (dyn FnMut(PrepareStep) + Send),
) -> Result<Prepared, PrepareError> {
    crate::approx::check_epsilon(epsilon)?;
    let start = Instant::now();
    // The exact model needs only the map: it is built on a second thread beside the other
    // steps, all of them on a small map (its time hides behind theirs), only beside the
    // free-space index on a large one, once the triangulation and the Maklink decomposition
    // have freed their working memory (at 8000 × 8000 px of speckle, beside the decomposition
    // it made the preparation's peak). Each step's time is its own elapsed time; `wall` is
    // the whole.
    let want_exact = !(options.paper || robot_radius <= 0.0);
    let exact_model = || {
        want_exact.then(|| {
            let t = Instant::now();
            let exact = crate::reference::ExactReference::new(map, robot_radius).ok();
            (exact, t.elapsed().as_secs_f64() * 1e3)
        })
    };
    let (mut prepared, exact) = if map.width() * map.height() < EXACT_AFTER_TRIANGULATION_FROM {
        let (model, exact) = rayon::join(
            || method_model(map, epsilon, robot_radius, options, step, || ()),
            exact_model,
        );
        (model?.0, exact)
    } else {
        method_model(map, epsilon, robot_radius, options, step, exact_model)?
    };
    if let Some((exact, ms)) = exact {
        prepared.exact = exact;
        prepared.timing.index += ms;
    }
    prepared.timing.wall = start.elapsed().as_secs_f64() * 1e3;
    release_free_memory();
    Ok(prepared)
}

/// Hands the allocator's free pages back to the system (glibc's `malloc_trim`; nothing
/// elsewhere). The steps before the triangulation free hundreds of MB of small allocations
/// on a noisy map, which glibc keeps; the triangulation's large arrays are mapped afresh
/// beside them, so without this the kept pages add to its peak (8000 × 8000 px of speckle:
/// 315 MB kept at 195 MB in use). Called before and after the triangulation and at the end.
fn release_free_memory() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: malloc_trim only returns free memory to the system; it has no preconditions.
    unsafe {
        libc::malloc_trim(0);
    }
}

/// From this many pixels on, the exact model is built only beside the free-space index,
/// after the Maklink decomposition (see [`prepare_observed`]).
const EXACT_AFTER_TRIANGULATION_FROM: usize = 16 << 20;

/// From this many pixels on, the distance field is kept in bytes for the queries (capped at
/// [`DistanceField::BYTE_CAP`]; 64 MB less at 8000 × 8000 px than in 2 bytes), for robots of
/// at most [`BYTE_FIELD_MAX_RADIUS_PX`]. It is dropped once stage 2b is done and computed again after
/// the triangulation, whose peak it would add to (a fraction of a second at 8000² px, for
/// 64 MB less at the preparation's peak). The byte field gives the same verdicts, but its
/// bounds stop at 15.9 px, so on a map with wide open space the smoother's walks take more
/// steps: it is kept for the maps whose field is the memory that matters.
const BYTE_FIELD_FROM: usize = 16 << 20;

/// The largest robot radius, px, for which the field is capped: the certifier and the
/// smoother ask it up to R + 2√2 + 2 px ≈ 13 px, below the cap's 15.9 px.
const BYTE_FIELD_MAX_RADIUS_PX: f64 = 8.0;

/// Beyond what the certifier and the smoother must read exactly (R + 2√2 + 2 px), the field
/// is exact this much farther, px, so that their walks in the open take longer steps. A
/// query's instructions hardly change with it (scenario 1 q0, exact optimiser: 4.89 M at 0 px,
/// 4.87 M uncapped), the preparation's do (scenario 1: 72 M at 0 px, 75 M at 8, 77 M at 16,
/// 113 M uncapped).
const FIELD_OPEN_REACH_PX: f64 = 8.0;

/// The squared distance, px², up to which the distance field is kept exact
/// ([`DistanceField::capped`]): as far as stage 2b reads it and as far as the queries' bounds
/// need to reach ([`FIELD_OPEN_REACH_PX`]). Pixels farther than that from every obstacle read
/// as the cap, and the transform does not follow the columns that are.
fn field_cap(params: &InflateParams, res: f64, paper: bool) -> u32 {
    let queries = params.robot_radius / res + 2.0 * std::f64::consts::SQRT_2 + 2.0;
    let open = (queries + FIELD_OPEN_REACH_PX).ceil();
    let refine = if paper {
        0.0
    } else {
        f64::from(crate::approx::refine::field_reach_px(params, res))
    };
    let reach = open.max(refine).min(f64::from(u16::MAX));
    (reach * reach) as u32
}

/// Everything but the exact model, which `beside` builds on a second thread beside the
/// free-space index; its result is returned beside the model.
fn method_model<E: Send>(
    map: &OccupancyMap,
    epsilon: f64,
    robot_radius: f64,
    options: &PrepareOptions,
    step: &mut (dyn FnMut(PrepareStep) + Send),
    beside: impl FnOnce() -> E + Send,
) -> Result<(Prepared, E), PrepareError> {
    let params = InflateParams::new(robot_radius);
    step(PrepareStep::Contours);
    let t0 = Instant::now();
    let obstacles = crate::map::trace_contours(map);
    let t1 = Instant::now();
    step(PrepareStep::Approximate);
    let t1b = Instant::now();
    let mut approx = crate::approx::approximate(&obstacles, epsilon, &map.bounds())?;
    let t2 = Instant::now();
    step(PrepareStep::DistanceField);
    let t2b = Instant::now();
    let cap = field_cap(&params, map.resolution(), options.paper);
    let field = DistanceField::capped(map, cap);
    let t_field = Instant::now();
    if !options.paper {
        step(PrepareStep::Refine);
    }
    let t_refine0 = Instant::now();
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
    // Stage 2b was the field's last reader until the queries: on a large map it is computed
    // again once the triangulation is done, in bytes (see [`BYTE_FIELD_FROM`]).
    let byte_field = map.width() * map.height() >= BYTE_FIELD_FROM
        && robot_radius <= BYTE_FIELD_MAX_RADIUS_PX * map.resolution();
    let field = (!byte_field).then_some(field);
    let (mdp_vertices, redundant_area_ratio) = crate::approx::totals(&approx);
    let mut totals = StageTotals {
        obstacles: approx.len(),
        contour_points: approx.iter().map(|a| a.contour_points).sum(),
        dp_vertices: approx.iter().map(|a| a.dp_vertices()).sum(),
        mdp_vertices,
        redundant_area_ratio,
        ..StageTotals::default()
    };
    step(PrepareStep::Inflate);
    let t_inflate = Instant::now();
    let (obstacles, mdp): (Vec<TracedObstacle>, Vec<_>) = if options.lean {
        drop(obstacles);
        (
            Vec::new(),
            std::mem::take(&mut approx)
                .into_iter()
                .map(|a| a.mdp)
                .collect(),
        )
    } else {
        (obstacles, approx.iter().map(|a| a.mdp.clone()).collect())
    };
    let fans = refinement
        .as_ref()
        .map(|r| r.fans.clone())
        .unwrap_or_default();
    let mut cspace = crate::approx::inflate_joined(&mdp, &fans, map.bounds(), &params)?;
    drop((mdp, fans));
    totals.cspace_obstacles = cspace.obstacles.len();
    totals.cspace_vertices = (cspace.obstacles.iter())
        .map(|o| o.polygon.vertex_count())
        .sum();
    if options.lean {
        cspace.obstacles = Vec::new();
    }
    let t3 = Instant::now();
    step(PrepareStep::Maklink);
    let t3b = Instant::now();
    let params = crate::maklink::MaklinkParams::default();
    release_free_memory();
    let mesh = crate::maklink::triangulate_free(&cspace, &params)?;
    release_free_memory();
    let t_field_again = Instant::now();
    let field =
        field.unwrap_or_else(|| DistanceField::capped(map, DistanceField::BYTE_CAP.min(cap)));
    let t_field_done = Instant::now();
    // The decomposition holds the mesh, the convex cells and the packed cells at once, so
    // `beside` waits for it and runs beside the free-space index only.
    let maklink = crate::maklink::decompose_mesh(&cspace, mesh, &params);
    let t4 = Instant::now();
    step(PrepareStep::FreeSpaceIndex);
    let t4b = Instant::now();
    let ((free, t4c), beside) = rayon::join(
        || {
            let free = FreeSpaceIndex::new(&cspace.free, &cspace.workspace);
            (free, Instant::now())
        },
        beside,
    );
    let ms = |a: Instant, b: Instant| (b - a).as_secs_f64() * 1e3;
    let prepared = Prepared {
        obstacles,
        approx,
        cspace,
        totals,
        maklink,
        free,
        field,
        exact: None,
        epsilon,
        refinement,
        timing: PrepareTiming {
            contours: ms(t0, t1),
            approx: ms(t1b, t2),
            inflate: ms(t_inflate, t3),
            refine: if options.paper {
                0.0
            } else {
                ms(t_refine0, t_refine)
            },
            maklink: ms(t3b, t4),
            index: ms(t2b, t_field) + ms(t_field_again, t_field_done) + ms(t4b, t4c),
            wall: 0.0,
        },
    };
    Ok((prepared, beside))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::Query;
    use crate::pipeline::{MethodConfig, Observer, Stage, StageEvent};

    fn room() -> OccupancyMap {
        OccupancyMap::from_fn(100, 60, 0.1, |c, r| {
            (40..60).contains(&c) && (20..40).contains(&r)
        })
    }

    /// The prepared field is the full one below its cap, and the cap reaches R + 2√2 + 2 px
    /// and stage 2b's reach (robots of 0 to 8 px; the room's far corners are beyond the caps).
    #[test]
    fn the_prepared_field_is_exact_as_far_as_its_readers_read() {
        let map = room();
        let full = DistanceField::new(&map);
        for r_px in [0.0, 3.0, 8.0] {
            let r = r_px * map.resolution();
            let prepared = prepare(&map, 0.2, r).unwrap();
            let cap = prepared.field.exact_below();
            let params = InflateParams::new(r);
            let refine = f64::from(crate::approx::refine::field_reach_px(&params, 0.1));
            assert!(cap.sqrt() >= (r_px + 2.0 * std::f64::consts::SQRT_2 + 2.0).max(refine));
            let mut beyond = 0;
            for row in 0..map.height() {
                for col in 0..map.width() {
                    let d = full.squared_centre_distance(row, col);
                    assert_eq!(prepared.field.squared_centre_distance(row, col), d.min(cap));
                    beyond += usize::from(d > cap);
                }
            }
            assert!(beyond > 0, "R {r_px} px: {beyond} beyond {cap}");
        }
    }

    #[test]
    fn every_step_is_announced_in_order_and_the_model_is_the_same() {
        let map = room();
        let mut steps = Vec::new();
        let observed = prepare_observed(&map, 0.2, 0.3, &PrepareOptions::default(), &mut |s| {
            steps.push(s)
        })
        .unwrap();
        assert_eq!(steps, PrepareStep::ALL);
        let numbers: Vec<usize> = steps.iter().map(|s| s.number()).collect();
        assert_eq!(numbers, (1..=PrepareStep::ALL.len()).collect::<Vec<_>>());
        let plain = prepare(&map, 0.2, 0.3).unwrap();
        assert_eq!(observed.maklink.lines, plain.maklink.lines);
        assert_eq!(observed.cspace, plain.cspace);

        // The paper's pipeline has neither the refinement nor the exact model.
        let mut steps = Vec::new();
        let paper = PrepareOptions {
            paper: true,
            ..Default::default()
        };
        prepare_observed(&map, 0.2, 0.3, &paper, &mut |s| steps.push(s)).unwrap();
        assert!(!steps.contains(&PrepareStep::Refine));
        assert_eq!(steps.len(), 6);
        assert!(observed.exact.is_some() && plain.exact.is_some());
    }

    #[test]
    fn a_lean_preparation_keeps_the_same_model_and_counts_without_the_stages_polygons() {
        let map = OccupancyMap::from_fn(120, 80, 0.1, |c, r| {
            (30..50).contains(&c) && (20..40).contains(&r)
                || (70..72).contains(&c) && (10..70).contains(&r)
                || (c * 7 + r * 13) % 97 == 0
        });
        let full = prepare_with(&map, 0.2, 0.2, &PrepareOptions::default()).unwrap();
        let lean = PrepareOptions {
            lean: true,
            ..Default::default()
        };
        let lean = prepare_with(&map, 0.2, 0.2, &lean).unwrap();
        assert!(lean.obstacles.is_empty() && lean.approx.is_empty());
        assert!(lean.cspace.obstacles.is_empty() && !full.cspace.obstacles.is_empty());
        assert_eq!(lean.totals, full.totals);
        assert_eq!(full.totals.obstacles, full.approx.len());
        assert_eq!(full.totals.cspace_obstacles, full.cspace.obstacles.len());
        assert!(full.totals.contour_points > full.totals.obstacles);
        assert_eq!(lean.cspace.free, full.cspace.free);
        assert_eq!(lean.maklink.lines, full.maklink.lines);
        assert_eq!(lean.maklink.cells, full.maklink.cells);
        // The first and the last pixel centre (row by row) with room for the robot.
        let clear: Vec<Point> = (0..80 * 120)
            .map(|k| Point::new((k % 120) as f64 * 0.1 + 0.05, (k / 120) as f64 * 0.1 + 0.05))
            .filter(|&p| map.clearance(p, 1.0) > 0.25)
            .collect();
        let (a, b) = (clear[0], clear[clear.len() - 1]);
        let (x, y) = (lean.exact.as_ref().unwrap(), full.exact.as_ref().unwrap());
        assert_eq!(
            x.query(a, b).unwrap().upper_m,
            y.query(a, b).unwrap().upper_m
        );
    }

    #[test]
    fn a_large_map_builds_the_exact_model_after_the_triangulation_with_the_same_model() {
        // 4096² px: the exact model starts after the triangulation (EXACT_AFTER_…).
        let map = OccupancyMap::from_fn(4096, 4096, 0.05, |c, r| {
            (1000..1400).contains(&c) && (900..3000).contains(&r)
                || (2500..2600).contains(&c) && (200..3900).contains(&r)
        });
        assert!(map.width() * map.height() >= EXACT_AFTER_TRIANGULATION_FROM);
        let prepared = prepare(&map, 0.1, 0.3).unwrap();
        let alone = crate::maklink::decompose(&prepared.cspace).unwrap();
        assert_eq!(prepared.maklink.lines, alone.lines);
        assert_eq!(prepared.maklink.cells, alone.cells);
        let exact = prepared.exact.as_ref().expect("the exact model");
        let direct = crate::reference::ExactReference::new(&map, 0.3).unwrap();
        let (a, b) = (Point::new(10.0, 10.0), Point::new(190.0, 190.0));
        let (x, y) = (exact.query(a, b).unwrap(), direct.query(a, b).unwrap());
        assert_eq!((x.lower_m, x.upper_m), (y.lower_m, y.upper_m));
        assert!(x.upper_m > a.distance(b));
    }

    /// Records which stages were announced and which finished.
    #[derive(Default)]
    struct Log(Vec<(bool, Stage)>);

    impl Observer for Log {
        fn starting(&mut self, stage: Stage) {
            self.0.push((true, stage));
        }
        fn observe(&mut self, event: StageEvent<'_>) {
            let stage = match event {
                StageEvent::Routes { .. } => Stage::Route,
                StageEvent::Optimized { .. } => Stage::Optimize,
                StageEvent::Tightened { .. } => Stage::Tighten,
                StageEvent::Smoothed { .. } => Stage::Trajectory,
            };
            self.0.push((false, stage));
        }
    }

    #[test]
    fn each_query_stage_is_announced_before_its_result() {
        let map = room();
        let config = MethodConfig::new(0.3);
        let prepared = config.prepare(&map).unwrap();
        let query = Query {
            start: Point::new(1.0, 3.0),
            goal: Point::new(9.0, 3.0),
        };
        let mut log = Log::default();
        crate::pipeline::plan(&prepared, &map, query, &config, &mut log).unwrap();
        let expected: Vec<(bool, Stage)> = [
            Stage::Route,
            Stage::Optimize,
            Stage::Tighten,
            Stage::Trajectory,
        ]
        .into_iter()
        .flat_map(|s| [(true, s), (false, s)])
        .collect();
        assert_eq!(log.0, expected);
    }
}
