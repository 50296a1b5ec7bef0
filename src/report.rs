//! The JSON result of `plan --json` (design.md §5), read by outside checkers, and atomic file
//! output (write to a temporary file beside the target, then rename).

use std::io::Write;
use std::path::Path;

use serde::Serialize;

use crate::geometry::{Point, Polygon};
use crate::map::OccupancyMap;
use crate::map::Query;
use crate::pipeline::{Evaluation, Prepared, Timing};
use crate::route::Corridor;

/// The JSON document; fields of stages not reached are omitted.
#[derive(Debug, Serialize)]
pub struct PlanReport {
    /// Whether the geometry (polygons, lines, cells) is copied in: only for a JSON file (on a
    /// noisy 8000 × 8000 px map the copy is half a gigabyte).
    #[serde(skip)]
    pub geometry: bool,
    pub version: &'static str,
    pub scenario: String,
    /// The seed of every random choice (stage 5).
    pub seed: u64,
    pub map: MapReport,
    pub robot_radius: f64,
    pub epsilon: f64,
    /// Whether ε was coupled to the robot size (`--epsilon auto` = robot diameter, §6.1).
    pub epsilon_auto: bool,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub start: Option<[f64; 2]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub goal: Option<[f64; 2]>,
    pub status: &'static str,
    /// The pipeline stages this run computed.
    pub stages: Vec<&'static str>,
    pub obstacles: Vec<ObstacleReport>,
    /// The configuration-space obstacles (grown, merged) the planner uses.
    pub cspace: CspaceReport,
    /// Stage 2b: the obstacles approximated again at a finer ε so that the grown polygons
    /// keep every passage the pixels leave open (absent with `--paper`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub refinement: Option<crate::approx::Refinement>,
    pub totals: crate::pipeline::StageTotals,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub maklink: Option<MaklinkReport>,
    /// The Dijkstra route (stage 4).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub route: Option<RouteReport>,
    /// The next best corridors (Yen), shortest first.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub alternatives: Vec<RouteReport>,
    /// Stage 5: the waypoints moved along their lines, on the best of the corridors.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub optimized: Option<OptimizedReport>,
    /// `maklink` (the paper's method) or the baseline planner that ran.
    pub planner: &'static str,
    /// A baseline planner's own numbers (`--planner`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub baseline: Option<BaselineReport>,
    /// Stage 6: the Bezier trajectory, certified against the map.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub trajectory: Option<TrajectoryReport>,
    /// Stage 5b: the optimised path made taut against the pixel model (design.md §5).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tightened: Option<TightenedReport>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reference: Option<ReferenceReport>,
    /// After obstacles were added (`gullpath replan`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub replan: Option<ReplanReport>,
    pub timing_ms: Timing,
}

/// The state after the added obstacles: the updated Maklink model and the new routes.
#[derive(Debug, Serialize)]
pub struct ReplanReport {
    pub status: &'static str,
    pub added_obstacles: Vec<Vec<[f64; 2]>>,
    pub update: crate::maklink::UpdateStats,
    pub maklink: MaklinkReport,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub route: Option<RouteReport>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub alternatives: Vec<RouteReport>,
    pub timing_ms: crate::pipeline::ReplanTiming,
}

impl MaklinkReport {
    /// Without `geometry`, no lines nor cells (their counts stay).
    fn new(m: &crate::maklink::Maklink, with_query: bool, geometry: bool) -> Self {
        let keep = if geometry { usize::MAX } else { 0 };
        MaklinkReport {
            line_count: m.lines.len(),
            lines: m
                .lines
                .iter()
                .take(keep)
                .map(|l| [xy(&l.a), xy(&l.b)])
                .collect(),
            cells: m.cells.len(),
            nodes: m.lines.len() + if with_query { 2 } else { 0 },
            edges: m.edge_count(),
            // Line ends on a cell's side are straight-angle vertices: left out here.
            cell_polygons: m
                .cells
                .iter()
                .take(keep)
                .map(|c| ring(&crate::geometry::remove_collinear(c.ring, 1e-9)))
                .collect(),
            free_area_m2: m.free_area(),
        }
    }
}

/// Stage 3: the free Maklink lines, the convex cells and the midpoint graph.
#[derive(Debug, Serialize)]
pub struct MaklinkReport {
    /// How many lines (`lines` is empty when the report leaves the geometry out).
    #[serde(skip)]
    pub line_count: usize,
    pub lines: Vec<[[f64; 2]; 2]>,
    pub cells: usize,
    /// Graph nodes: the line midpoints, plus S and T when there is a query.
    pub nodes: usize,
    /// Graph edges between midpoints of adjacent lines (S and T edges not counted).
    pub edges: usize,
    /// The convex cells, counter-clockwise, without straight-angle vertices.
    pub cell_polygons: Vec<Vec<[f64; 2]>>,
    /// Area of the free space, m² (= the sum of the cell areas).
    pub free_area_m2: f64,
}

/// A route: waypoints from start to goal and the indices of the Maklink lines crossed.
#[derive(Debug, Serialize)]
pub struct RouteReport {
    pub points: Vec<[f64; 2]>,
    pub length_m: f64,
    pub lines: Vec<usize>,
    /// The exact minimum of Eq. (9) over this corridor's lines (what the optimiser can reach).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub corridor_optimum_m: Option<f64>,
}

impl RouteReport {
    fn new(c: &crate::route::Corridor, optimum: Option<&crate::optimize::CorridorOptimum>) -> Self {
        Self {
            points: ring(&c.waypoints),
            length_m: c.length,
            lines: c.lines.clone(),
            corridor_optimum_m: optimum.map(|o| o.length),
        }
    }
}

/// Stage 5b: the taut path.
#[derive(Debug, Serialize)]
pub struct TightenedReport {
    pub points: Vec<[f64; 2]>,
    pub length_m: f64,
}

/// Stage 5 (design.md §5 `optimized`, extended).
#[derive(Debug, Serialize)]
pub struct OptimizedReport {
    /// `isoa`, `soa` or `exact`.
    pub optimizer: &'static str,
    /// S, W_1 … W_d, T of the shortest result.
    pub points: Vec<[f64; 2]>,
    pub length_m: f64,
    /// The exact optimum of the same corridor.
    pub corridor_optimum_m: f64,
    /// (length / corridor optimum − 1) × 100.
    pub gap_to_corridor_optimum_percent: f64,
    /// The best length after each iteration, on the winning corridor (empty for `exact`).
    pub best_per_iteration: Vec<f64>,
    /// Which corridor won (0 = the Dijkstra route; `alternatives[k − 1]` otherwise).
    pub corridor: usize,
    /// γ_i per line of that corridor (0 at the line's first end point).
    pub gammas: Vec<f64>,
    pub evaluations: usize,
    /// Every corridor's result, in corridor order.
    pub corridors: Vec<CorridorRunReport>,
}

/// Stage 6 (design.md §5 `trajectory`, extended).
#[derive(Debug, Serialize)]
pub struct TrajectoryReport {
    /// The dense trajectory, start to goal, points at most 0.1 m apart.
    pub points: Vec<[f64; 2]>,
    pub length_m: f64,
    /// Whether this is the Bezier trajectory (stage 6) or a baseline's polyline.
    pub smoothed: bool,
    /// The largest analytic curvature |x'y'' − y'x''| / |v|³ over the curved pieces, 1/m
    /// (null for a polyline: unbounded at its corners).
    pub max_curvature: Option<f64>,
    /// The paper's three-point estimate of it (Eq. 12), 1/m.
    pub estimated_max_curvature: Option<f64>,
    /// κ_max asked for, 1/m.
    pub max_curvature_limit: Option<f64>,
    /// The certified minimum clearance to the obstacle pixel squares and the wall, m.
    pub min_clearance_m: f64,
    pub certified: bool,
    pub certificate: crate::certify::Certificate,
    /// The waypoints the trajectory passes through (the optimized path, simplified).
    pub waypoints: Vec<[f64; 2]>,
    /// Pieces kept as straight segments, with why.
    pub fallbacks: Vec<FallbackReport>,
    /// Each piece's control points T0 … T3.
    pub control_points: Vec<[[f64; 2]; 4]>,
    pub start_heading: Option<f64>,
    pub goal_heading: Option<f64>,
    /// (length / `reference.exact_upper_m` − 1) × 100: the gap to the true optimum's certified
    /// upper bound.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gap_to_exact_percent: Option<f64>,
}

/// A baseline planner's run.
#[derive(Debug, Serialize)]
pub struct BaselineReport {
    pub planner: &'static str,
    pub found: bool,
    pub length_m: Option<f64>,
    /// Building the grid (once per map), ms.
    pub prepare_ms: f64,
    /// Planning the query, ms.
    pub plan_ms: f64,
    /// Expansions (grid planners) or samples (RRT, BIT*).
    pub work: usize,
    /// Cells expanded or tree edges: the search range.
    pub visited: usize,
    /// The grid's cell side, m (grid planners).
    pub cell_m: Option<f64>,
    pub failure: Option<String>,
    /// `replan --planner dstar-lite`: D* Lite's repair after the added obstacles.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub replan: Option<DstarReplanReport>,
}

/// D* Lite's repair against planning from scratch.
#[derive(Debug, Serialize)]
pub struct DstarReplanReport {
    pub added_obstacles: usize,
    pub blocked_cells: usize,
    /// The repair: blocking the cells and repairing the search, ms.
    pub replan_ms: f64,
    pub expansions: usize,
    pub astar_from_scratch_ms: f64,
    pub dstar_from_scratch_ms: f64,
    pub points: Option<Vec<[f64; 2]>>,
    pub length_m: Option<f64>,
    pub min_clearance_m: Option<f64>,
    pub certified: bool,
}

/// A piece kept as its straight segment.
#[derive(Debug, Serialize)]
pub struct FallbackReport {
    pub piece: usize,
    pub reason: crate::smooth::FallbackReason,
}

/// The optimiser's result on one corridor.
#[derive(Debug, Serialize)]
pub struct CorridorRunReport {
    pub corridor: usize,
    /// The optimiser's length on it (absent when it was left out, see `left_out_at_m`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub length_m: Option<f64>,
    pub corridor_optimum_m: f64,
    /// Not optimised: its exact optimum was already ≥ this length in hand, m (no optimiser
    /// beats its corridor's optimum, so it could not have won).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub left_out_at_m: Option<f64>,
    pub evaluations: usize,
    /// How often seagull moves and mutants improved the best.
    pub swarm_improvements: usize,
    pub mutation_improvements: usize,
}

/// The global reference (design.md §5 `reference`).
#[derive(Debug, Serialize)]
pub struct ReferenceReport {
    /// The shortest path inside the method's configuration space (the grown mDP polygons;
    /// visibility graph), m: the method's own optimum, not the truth of the pixels.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub visibility_optimum_m: Option<f64>,
    /// That path.
    pub points: Vec<[f64; 2]>,
    /// The certified bracket of the true optimum in the pixel model (design.md §1):
    /// `exact_lower_m` ≤ true optimum ≤ `exact_upper_m`, m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub exact_lower_m: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub exact_upper_m: Option<f64>,
    /// A collision-free path of length `exact_upper_m`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub exact_points: Option<Vec<[f64; 2]>>,
    /// Why there is no exact bracket (e.g. a passage within the enclosing margin).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub exact_unavailable: Option<String>,
    /// Why there is no configuration-space optimum (its search gave up at its budget).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub visibility_unavailable: Option<String>,
}

#[derive(Debug, Serialize)]
pub struct MapReport {
    pub width_m: f64,
    pub height_m: f64,
    pub resolution: f64,
    pub origin: [f64; 2],
    pub width_px: usize,
    pub height_px: usize,
    /// Occupied pixels (the obstacle model's squares).
    pub occupied_px: usize,
}

/// One traced obstacle (largest first).
#[derive(Debug, Serialize)]
pub struct ObstacleReport {
    pub contour_points: usize,
    pub dp_vertices: usize,
    pub mdp_vertices: usize,
    /// The inflated configuration-space polygon containing this obstacle (exterior ring,
    /// unclipped, so every boundary point keeps ≥ R from the obstacle pixels). Obstacles merged
    /// by inflation share it; its holes are in `cspace`.
    pub polygon: Vec<[f64; 2]>,
    /// Index into `cspace.obstacles`.
    pub cspace_index: usize,
    /// The mDP polygon (encloses every pixel of the obstacle), exterior ring.
    pub mdp_polygon: Vec<[f64; 2]>,
    pub mdp_holes: Vec<Vec<[f64; 2]>>,
    pub redundant_area_ratio: f64,
    pub area_m2: f64,
    pub pixels: usize,
    pub construction: String,
}

#[derive(Debug, Serialize)]
pub struct CspaceReport {
    /// The robot centre's workspace: the map shrunk by R, `[[xmin, ymin], [xmax, ymax]]`.
    pub workspace: [[f64; 2]; 2],
    pub obstacles: Vec<CspaceObstacleReport>,
}

#[derive(Debug, Serialize)]
pub struct CspaceObstacleReport {
    pub polygon: Vec<[f64; 2]>,
    pub holes: Vec<Vec<[f64; 2]>>,
    /// Indices into `obstacles`.
    pub members: Vec<usize>,
    /// The polygon clipped to `workspace` (may be several pieces), exteriors and holes.
    pub clipped: Vec<PolygonReport>,
}

#[derive(Debug, Serialize)]
pub struct PolygonReport {
    pub exterior: Vec<[f64; 2]>,
    pub holes: Vec<Vec<[f64; 2]>>,
}

pub use crate::smooth::TRAJECTORY_SPACING;

fn xy(p: &Point) -> [f64; 2] {
    [p.x, p.y]
}

fn ring(r: &[Point]) -> Vec<[f64; 2]> {
    r.iter().map(xy).collect()
}

fn polygon(p: &Polygon) -> PolygonReport {
    PolygonReport {
        exterior: ring(&p.exterior),
        holes: p.holes.iter().map(|h| ring(h)).collect(),
    }
}

impl PlanReport {
    /// The report of a run that prepared `map` (stages 0–2).
    ///
    /// The Maklink model, routes, optimised path and trajectory are added by the `add_*`
    /// methods as far as the run got. Without `geometry` the obstacles, c-space obstacles,
    /// lines and cells are left out (their counts stay): what the summary on stdout needs.
    pub fn new(
        scenario: &str,
        map: &OccupancyMap,
        prepared: &Prepared,
        epsilon_auto: bool,
        query: Option<Query>,
        timing: Timing,
        geometry: bool,
    ) -> Self {
        let cs = &prepared.cspace;
        debug_assert!(
            !geometry || prepared.approx.len() == prepared.totals.obstacles,
            "the geometry of a lean preparation"
        );
        // The c-space obstacle each mDP polygon merged into (the first that lists it), built
        // once: noisy maps have hundreds of thousands of both.
        let mut owners = vec![None; prepared.approx.len()];
        for (ci, o) in cs.obstacles.iter().enumerate() {
            for &k in &o.members {
                if let Some(slot) = owners.get_mut(k) {
                    slot.get_or_insert(ci);
                }
            }
        }
        let owner = |k: usize| owners[k].unwrap_or(0);
        let obstacles = prepared
            .approx
            .iter()
            .zip(&prepared.obstacles)
            .take(if geometry { usize::MAX } else { 0 })
            .enumerate()
            .map(|(k, (a, t))| {
                let ci = owner(k);
                ObstacleReport {
                    contour_points: a.contour_points,
                    dp_vertices: a.dp_vertices(),
                    mdp_vertices: a.mdp_vertices(),
                    polygon: cs
                        .obstacles
                        .get(ci)
                        .map(|o| ring(&o.polygon.exterior))
                        .unwrap_or_default(),
                    cspace_index: ci,
                    mdp_polygon: ring(&a.mdp.exterior),
                    mdp_holes: a.mdp.holes.iter().map(|h| ring(h)).collect(),
                    redundant_area_ratio: a.redundant_area_ratio(),
                    area_m2: a.obstacle_area,
                    pixels: t.pixels,
                    construction: format!("{:?}", a.construction),
                }
            })
            .collect();
        PlanReport {
            geometry,
            version: env!("CARGO_PKG_VERSION"),
            scenario: scenario.to_string(),
            seed: 0,
            map: MapReport {
                width_m: map.width_m(),
                height_m: map.height_m(),
                resolution: map.resolution(),
                origin: xy(&map.origin()),
                width_px: map.width(),
                height_px: map.height(),
                occupied_px: map.occupied_count(),
            },
            robot_radius: cs.robot_radius,
            epsilon: prepared.epsilon,
            epsilon_auto,
            start: query.map(|q| xy(&q.start)),
            goal: query.map(|q| xy(&q.goal)),
            status: "ok",
            stages: vec!["map", "contours", "approx", "inflate"],
            obstacles,
            cspace: CspaceReport {
                workspace: [xy(&cs.workspace.min), xy(&cs.workspace.max)],
                obstacles: cs
                    .obstacles
                    .iter()
                    .take(if geometry { usize::MAX } else { 0 })
                    .map(|o| CspaceObstacleReport {
                        polygon: ring(&o.polygon.exterior),
                        holes: o.polygon.holes.iter().map(|h| ring(h)).collect(),
                        members: o.members.clone(),
                        clipped: o.clipped().iter().map(polygon).collect(),
                    })
                    .collect(),
            },
            totals: prepared.totals,
            refinement: prepared.refinement.clone(),
            maklink: None,
            route: None,
            alternatives: Vec::new(),
            optimized: None,
            planner: "maklink",
            baseline: None,
            trajectory: None,
            tightened: None,
            reference: None,
            replan: None,
            timing_ms: timing,
        }
    }

    /// Adds stage 3's Maklink model.
    pub fn add_maklink(&mut self, m: &crate::maklink::Maklink) {
        self.stages.push("maklink");
        self.maklink = Some(MaklinkReport::new(m, self.start.is_some(), self.geometry));
    }

    /// Adds stage 4's corridors (none: no path), each with its exact corridor optimum when
    /// `evaluation` has them.
    pub fn add_routes(&mut self, routes: &[Corridor], evaluation: Option<&Evaluation>) {
        self.stages.push("route");
        let optimum = |k: usize| evaluation.and_then(|e| e.corridor_optima.get(k));
        self.route = routes.first().map(|c| RouteReport::new(c, optimum(0)));
        self.alternatives = routes
            .iter()
            .enumerate()
            .skip(1)
            .map(|(k, c)| RouteReport::new(c, optimum(k)))
            .collect();
        if routes.is_empty() {
            self.status = "no_path";
        }
    }

    /// Adds the yardsticks: the configuration-space optimum and the exact bracket (see
    /// [`crate::pipeline::Evaluation`]), and the trajectory's gap to the exact upper bound.
    pub fn add_reference(
        &mut self,
        cspace: Option<&crate::baselines::ShortestPath>,
        cspace_unavailable: Option<&str>,
        exact: Option<&Result<crate::reference::ExactBracket, crate::reference::QueryError>>,
    ) {
        if cspace.is_none() && cspace_unavailable.is_none() && exact.is_none() {
            self.reference = None;
            return;
        }
        let bracket = exact.and_then(|e| e.as_ref().ok());
        self.reference = Some(ReferenceReport {
            visibility_optimum_m: cspace.map(|r| r.length),
            points: cspace.map(|r| ring(&r.points)).unwrap_or_default(),
            exact_lower_m: bracket.map(|b| b.lower_m),
            exact_upper_m: bracket.map(|b| b.upper_m),
            exact_points: bracket.map(|b| ring(&b.points)),
            exact_unavailable: exact.and_then(|e| e.as_ref().err()).map(|e| e.to_string()),
            visibility_unavailable: cspace_unavailable.map(str::to_string),
        });
        if let (Some(t), Some(b)) = (&mut self.trajectory, bracket) {
            t.gap_to_exact_percent = Some(crate::pipeline::gap_percent(t.length_m, b.upper_m));
        }
    }

    /// Adds a whole method run: its corridors (with `evaluation`'s optima and reference), the
    /// optimised path and the certified trajectory.
    pub fn add_run(
        &mut self,
        run: &crate::pipeline::MethodRun,
        evaluation: Option<&Evaluation>,
        params: &crate::smooth::SmoothParams,
    ) {
        self.add_routes(&run.routes, evaluation);
        self.add_optimized(&run.optimized);
        if let Some(t) = &run.tightened {
            self.stages.push("tighten");
            self.tightened = Some(TightenedReport {
                points: ring(&t.points),
                length_m: t.length_m,
            });
        }
        self.add_trajectory(&run.smoothed, params);
        if let Some(e) = evaluation {
            self.add_reference(
                e.cspace_optimum.as_ref(),
                e.cspace_unavailable.as_deref(),
                e.exact.as_ref(),
            );
        }
    }

    /// Adds stage 5's result.
    pub fn add_optimized(&mut self, o: &crate::optimize::Optimized) {
        let Some(best) = o.best_run() else {
            return;
        };
        self.stages.push("optimize");
        self.optimized = Some(OptimizedReport {
            optimizer: o.optimizer.name(),
            points: ring(&best.points),
            length_m: best.length,
            corridor_optimum_m: best.corridor_optimum,
            gap_to_corridor_optimum_percent: crate::pipeline::gap_percent(
                best.length,
                best.corridor_optimum,
            ),
            best_per_iteration: best.best_per_iteration.clone(),
            corridor: best.corridor,
            gammas: best.gammas.clone(),
            evaluations: o.runs.iter().map(|r| r.evaluations).sum(),
            corridors: {
                let mut all: Vec<CorridorRunReport> = o
                    .runs
                    .iter()
                    .map(|r| CorridorRunReport {
                        corridor: r.corridor,
                        length_m: Some(r.length),
                        corridor_optimum_m: r.corridor_optimum,
                        left_out_at_m: None,
                        evaluations: r.evaluations,
                        swarm_improvements: r.swarm_improvements,
                        mutation_improvements: r.mutation_improvements,
                    })
                    .chain(o.pruned.iter().map(|p| CorridorRunReport {
                        corridor: p.corridor,
                        length_m: None,
                        corridor_optimum_m: p.corridor_optimum,
                        left_out_at_m: Some(p.bound),
                        evaluations: 0,
                        swarm_improvements: 0,
                        mutation_improvements: 0,
                    }))
                    .collect();
                all.sort_by_key(|c| c.corridor);
                all
            },
        });
    }

    /// Adds stage 6's trajectory and its certificate.
    pub fn add_trajectory(
        &mut self,
        sm: &crate::pipeline::Smoothed,
        params: &crate::smooth::SmoothParams,
    ) {
        let t = &sm.trajectory;
        self.stages.push("smooth");
        self.stages.push("certify");
        if !sm.certificate.certified {
            self.status = "not_certified";
        }
        self.trajectory = Some(TrajectoryReport {
            points: ring(&t.sample(TRAJECTORY_SPACING)),
            length_m: t.length(),
            smoothed: true,
            max_curvature: Some(t.max_curvature()),
            estimated_max_curvature: Some(
                t.pieces
                    .iter()
                    .map(|p| p.estimated_curvature)
                    .fold(0.0, f64::max),
            ),
            max_curvature_limit: Some(params.max_curvature),
            min_clearance_m: sm.certificate.min_clearance_m,
            certified: sm.certificate.certified,
            certificate: sm.certificate.clone(),
            waypoints: ring(&t.waypoints),
            fallbacks: t
                .pieces
                .iter()
                .enumerate()
                .filter_map(|(piece, p)| p.fallback.map(|reason| FallbackReport { piece, reason }))
                .collect(),
            control_points: t
                .pieces
                .iter()
                .map(|p| p.curve.control.map(|c| xy(&c)))
                .collect(),
            start_heading: params.start_heading,
            goal_heading: params.goal_heading,
            gap_to_exact_percent: None,
        });
    }

    /// A baseline planner's run (`--planner`), its certified polyline, and the reference.
    pub fn add_baseline(
        &mut self,
        run: &crate::baselines::BaselineRun,
        path: Option<&crate::pipeline::Smoothed>,
        evaluation: &crate::pipeline::Evaluation,
    ) {
        self.planner = run.baseline.name();
        self.stages.push(run.baseline.name());
        self.baseline = Some(BaselineReport {
            planner: run.baseline.name(),
            found: run.path.is_some(),
            length_m: run.path.as_ref().map(|_| run.length),
            prepare_ms: run.prepare_ms,
            plan_ms: run.plan_ms,
            work: run.work,
            visited: match &run.visited {
                crate::baselines::Visited::Cells { centres, .. } => centres.len(),
                crate::baselines::Visited::Tree(edges) => edges.len(),
            },
            cell_m: match &run.visited {
                crate::baselines::Visited::Cells { cell, .. } => Some(*cell),
                crate::baselines::Visited::Tree(_) => None,
            },
            failure: run.failure.clone(),
            replan: None,
        });
        if run.path.is_none() {
            self.status = "no_path";
        }
        if let Some(sm) = path {
            self.stages.push("certify");
            if !sm.certificate.certified {
                self.status = "not_certified";
            }
            let t = &sm.trajectory;
            self.trajectory = Some(TrajectoryReport {
                points: ring(&t.sample(TRAJECTORY_SPACING)),
                length_m: t.length(),
                smoothed: false,
                max_curvature: None,
                estimated_max_curvature: None,
                max_curvature_limit: None,
                min_clearance_m: sm.certificate.min_clearance_m,
                certified: sm.certificate.certified,
                certificate: sm.certificate.clone(),
                waypoints: ring(&t.waypoints),
                fallbacks: vec![],
                control_points: vec![],
                start_heading: None,
                goal_heading: None,
                gap_to_exact_percent: None,
            });
        }
        self.add_reference(
            evaluation.cspace_optimum.as_ref(),
            evaluation.cspace_unavailable.as_deref(),
            evaluation.exact.as_ref(),
        );
    }

    /// Adds D* Lite's repair (`replan --planner dstar-lite`).
    pub fn add_dstar_replan(
        &mut self,
        d: &crate::baselines::planner::DstarReplan,
        added_obstacles: usize,
        certificate: Option<&crate::certify::Certificate>,
    ) {
        if let Some(b) = &mut self.baseline {
            b.replan = Some(DstarReplanReport {
                added_obstacles,
                blocked_cells: d.blocked_cells,
                replan_ms: d.replan_ms,
                expansions: d.replanned.work,
                astar_from_scratch_ms: d.astar_scratch_ms,
                dstar_from_scratch_ms: d.dstar_scratch_ms,
                points: d.replanned.path.as_ref().map(|p| ring(p)),
                length_m: d.replanned.path.as_ref().map(|_| d.replanned.length),
                min_clearance_m: certificate.map(|c| c.min_clearance_m),
                certified: certificate.is_some_and(|c| c.certified),
            });
        }
    }

    /// Adds the state after `gullpath replan`'s added obstacles.
    pub fn add_replan(&mut self, r: &crate::pipeline::Replanned) {
        let with_query = self.start.is_some();
        self.replan = Some(ReplanReport {
            status: if with_query && r.routes.is_empty() {
                "no_path"
            } else {
                "ok"
            },
            added_obstacles: r.added.iter().map(|p| ring(&p.exterior)).collect(),
            update: r.stats,
            maklink: MaklinkReport::new(&r.maklink, with_query, true),
            route: r.routes.first().map(|c| RouteReport::new(c, None)),
            alternatives: r
                .routes
                .iter()
                .skip(1)
                .map(|c| RouteReport::new(c, None))
                .collect(),
            timing_ms: r.timing,
        });
    }
}

/// Writes `bytes` to `path` atomically: a temporary file in the same folder, then a rename, so
/// no half-written file is ever left at `path`. `-` writes to stdout.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    if path.as_os_str() == "-" {
        let mut out = std::io::stdout().lock();
        out.write_all(bytes)?;
        return out.flush();
    }
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let mut tmp = tempfile::NamedTempFile::new_in(dir)?;
    tmp.write_all(bytes)?;
    tmp.as_file().sync_all()?;
    tmp.persist(path).map_err(|e| e.error)?;
    make_readable(path)
}

/// Temporary files are created private (0600); a finished output gets the usual 0644.
pub(crate) fn make_readable(path: &Path) -> std::io::Result<()> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(path, std::fs::Permissions::from_mode(0o644))?;
    }
    #[cfg(not(unix))]
    let _ = path;
    Ok(())
}
