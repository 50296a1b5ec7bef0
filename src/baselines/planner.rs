//! The common interface of the baseline planners: one call with the map, the robot radius, the
//! query, a seed and the limits; one result with the path in metres, its length, the time to
//! prepare the map (grid building; once per map) and to plan (per query), the work done
//! (expansions or samples) and what the planner visited (the paper's "search range").

use std::time::Instant;

use super::astar::astar;
use super::bfs::bfs;
use super::bidirectional_astar::bidirectional_astar;
use super::bitstar::{BitStarParams, bitstar};
use super::dstar_lite::DStarLite;
use super::grid::Grid;
use super::rrt::{RrtParams, rrt};
use super::sampling::Robot;
use crate::geometry::Point;
use crate::map::{OccupancyMap, Query};

/// The baselines of the paper's Table 3.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Baseline {
    Astar,
    BidirAstar,
    DstarLite,
    Bfs,
    Rrt,
    Bitstar,
}

impl Baseline {
    /// Every baseline, in the paper's order (Table 3, Fig. 11(c)–(h)).
    pub const ALL: [Baseline; 6] = [
        Baseline::Astar,
        Baseline::BidirAstar,
        Baseline::DstarLite,
        Baseline::Bfs,
        Baseline::Rrt,
        Baseline::Bitstar,
    ];

    /// The name on the command line, in the JSON and in the recording's entity paths.
    pub fn name(self) -> &'static str {
        match self {
            Baseline::Astar => "astar",
            Baseline::BidirAstar => "bidir-astar",
            Baseline::DstarLite => "dstar-lite",
            Baseline::Bfs => "bfs",
            Baseline::Rrt => "rrt",
            Baseline::Bitstar => "bitstar",
        }
    }

    pub fn on_grid(self) -> bool {
        !matches!(self, Baseline::Rrt | Baseline::Bitstar)
    }
}

/// The default grid cell side of the grid baselines, m (the paper's 1 m grid).
pub const DEFAULT_CELL: f64 = 1.0;
/// The default budget of the sampling baselines: RRT's iterations and BIT*'s samples.
pub const DEFAULT_MAX_SAMPLES: usize = 10_000;

/// Limits and settings of the baselines.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Grid cell side, m (the paper: 1 m).
    pub cell: f64,
    pub rrt: RrtParams,
    pub bitstar: BitStarParams,
}

impl Default for Limits {
    fn default() -> Self {
        Self {
            cell: DEFAULT_CELL,
            rrt: RrtParams::default(),
            bitstar: BitStarParams::default(),
        }
    }
}

/// What a planner visited.
#[derive(Debug, Clone, PartialEq)]
pub enum Visited {
    /// Expanded grid cells (their centres) and the cell side.
    Cells { centres: Vec<Point>, cell: f64 },
    /// Tree edges.
    Tree(Vec<(Point, Point)>),
}

/// A baseline's answer to one query.
#[derive(Debug, Clone, PartialEq)]
pub struct BaselineRun {
    pub baseline: Baseline,
    /// start … goal, if found.
    pub path: Option<Vec<Point>>,
    pub length: f64,
    /// Per-map preparation (building the grid), ms; 0 for the sampling planners.
    pub prepare_ms: f64,
    /// Per-query planning, ms.
    pub plan_ms: f64,
    /// Expansions (grid) or samples (sampling planners).
    pub work: usize,
    pub visited: Visited,
    /// Why there is no path, when there is none.
    pub failure: Option<String>,
}

/// Runs `baseline` on `query` for a disc of radius `r` on `map`.
pub fn run(
    baseline: Baseline,
    map: &OccupancyMap,
    r: f64,
    query: Query,
    seed: u64,
    limits: &Limits,
) -> BaselineRun {
    let Query { start, goal } = query;
    if baseline.on_grid() {
        let t = Instant::now();
        let grid = Grid::from_map(map, limits.cell, r);
        let prepare_ms = t.elapsed().as_secs_f64() * 1e3;
        let mut out = run_on_grid(baseline, &grid, query);
        out.prepare_ms = prepare_ms;
        return out;
    }
    let robot = Robot { map, r };
    let t = Instant::now();
    let res = match baseline {
        Baseline::Rrt => rrt(&robot, start, goal, seed, &limits.rrt),
        _ => bitstar(&robot, start, goal, seed, &limits.bitstar),
    };
    let plan_ms = t.elapsed().as_secs_f64() * 1e3;
    BaselineRun {
        baseline,
        failure: res.points.is_none().then(|| {
            format!(
                "no path within {} samples",
                match baseline {
                    Baseline::Rrt => limits.rrt.max_iterations,
                    _ => limits.bitstar.max_samples,
                }
            )
        }),
        path: res.points,
        length: res.length,
        prepare_ms: 0.0,
        plan_ms,
        work: res.samples,
        visited: Visited::Tree(res.tree),
    }
}

/// A grid planner on a prepared grid (the start and goal cells must be free).
pub fn run_on_grid(baseline: Baseline, grid: &Grid, query: Query) -> BaselineRun {
    let Query { start, goal } = query;
    let mut out = BaselineRun {
        baseline,
        path: None,
        length: 0.0,
        prepare_ms: 0.0,
        plan_ms: 0.0,
        work: 0,
        visited: Visited::Cells {
            centres: vec![],
            cell: grid.cell,
        },
        failure: None,
    };
    let (Some(a), Some(b)) = (grid.cell_of(start), grid.cell_of(goal)) else {
        out.failure = Some("start or goal outside the grid".into());
        return out;
    };
    for (what, c) in [("start", a), ("goal", b)] {
        if grid.is_blocked(c) {
            out.failure = Some(format!(
                "the {what}'s cell is blocked at {} m cells (it lies within R of an obstacle)",
                grid.cell
            ));
            return out;
        }
    }
    if super::same_point(start, goal) {
        out.path = Some(vec![start]);
        return out;
    }
    let t = Instant::now();
    let res = match baseline {
        Baseline::Astar => astar(grid, a, b),
        Baseline::BidirAstar => bidirectional_astar(grid, a, b),
        Baseline::DstarLite => DStarLite::new(grid.clone(), a, b).plan(),
        _ => bfs(grid, a, b),
    };
    out.plan_ms = t.elapsed().as_secs_f64() * 1e3;
    out.work = res.expansions;
    out.path = res.world_path(grid, start, goal);
    out.length = out
        .path
        .as_ref()
        .map_or(0.0, |p| p.windows(2).map(|w| w[0].distance(w[1])).sum());
    if out.path.is_none() {
        out.failure = Some("no path on the grid".into());
    }
    out.visited = Visited::Cells {
        centres: res.visited.iter().map(|&c| grid.centre(c)).collect(),
        cell: grid.cell,
    };
    out
}

/// D* Lite's replanning after `added` obstacles appear, against planning from scratch.
#[derive(Debug, Clone, PartialEq)]
pub struct DstarReplan {
    pub first: BaselineRun,
    pub replanned: BaselineRun,
    /// The repair, ms (blocking the cells and repairing the search).
    pub replan_ms: f64,
    /// A* from scratch on the updated grid, ms.
    pub astar_scratch_ms: f64,
    /// D* Lite from scratch on the updated grid, ms.
    pub dstar_scratch_ms: f64,
    pub blocked_cells: usize,
}

/// Plans with D* Lite, blocks the cells within R of the `added` polygons, and repairs.
pub fn dstar_replan(
    map: &OccupancyMap,
    r: f64,
    query: Query,
    added: &[crate::geometry::Polygon],
    limits: &Limits,
) -> Option<DstarReplan> {
    let Query { start, goal } = query;
    let grid = Grid::from_map(map, limits.cell, r);
    let (a, b) = (grid.cell_of(start)?, grid.cell_of(goal)?);
    if grid.is_blocked(a) || grid.is_blocked(b) {
        return None;
    }
    let first = run_on_grid(Baseline::DstarLite, &grid, query);
    let mut d = DStarLite::new(grid.clone(), a, b);
    d.plan();
    let t = Instant::now();
    let mut changed = Vec::new();
    for p in added {
        changed.extend(d.grid.block_polygon(p, r));
    }
    d.cells_blocked(&changed);
    let res = d.plan();
    let replan_ms = t.elapsed().as_secs_f64() * 1e3;
    let updated = d.grid.clone();
    let scratch = run_on_grid(Baseline::Astar, &updated, query);
    let dscratch = run_on_grid(Baseline::DstarLite, &updated, query);
    let path = if super::same_point(start, goal) {
        (!updated.is_blocked(a)).then(|| vec![start])
    } else {
        res.world_path(&updated, start, goal)
    };
    let replanned = BaselineRun {
        baseline: Baseline::DstarLite,
        length: path
            .as_ref()
            .map_or(0.0, |p| p.windows(2).map(|w| w[0].distance(w[1])).sum()),
        failure: path
            .is_none()
            .then(|| "no path after the obstacles appeared".into()),
        path,
        prepare_ms: 0.0,
        plan_ms: replan_ms,
        work: res.expansions,
        visited: Visited::Cells {
            centres: res.visited.iter().map(|&c| updated.centre(c)).collect(),
            cell: updated.cell,
        },
    };
    Some(DstarReplan {
        first,
        replanned,
        replan_ms,
        astar_scratch_ms: scratch.plan_ms,
        dstar_scratch_ms: dscratch.plan_ms,
        blocked_cells: changed.len(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::certify::certify_point;
    use crate::map::{LoadOptions, Scenario};

    #[test]
    fn start_equal_to_goal_is_a_certified_one_point_path_for_every_baseline() {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/generated/map_s1.png");
        let map = Scenario::for_map(&path)
            .load_map(&LoadOptions {
                resolution: Some(0.1),
                ..LoadOptions::default()
            })
            .unwrap();
        let a = Point::new(5.05, 3.05);
        for goal in [a, a + Point::new(0.0, 1e-7)] {
            for b in Baseline::ALL {
                let run = run(b, &map, 0.5, Query::new(a, goal), 3, &Limits::default());
                assert_eq!(run.path, Some(vec![a]), "{b:?}: {:?}", run.failure);
                assert_eq!(run.length, 0.0, "{b:?}");
                assert!(run.failure.is_none(), "{b:?}");
                assert!(run.length.is_finite());
            }
            let c = certify_point(a, &map, 0.5);
            assert!(
                c.certified && c.samples == 1 && c.min_clearance_m >= 0.5,
                "{c:?}"
            );
        }
        // Inside an obstacle's reach it stays a failure, not a path.
        let wall = Point::new(0.2, 0.2);
        for b in Baseline::ALL {
            let run = run(b, &map, 0.5, Query::new(wall, wall), 3, &Limits::default());
            assert!(run.path.is_none(), "{b:?}");
        }
        assert!(!certify_point(wall, &map, 0.5).certified);
        let replan = dstar_replan(&map, 0.5, Query::new(a, a), &[], &Limits::default()).unwrap();
        assert_eq!(replan.first.path, Some(vec![a]));
        assert_eq!(replan.replanned.path, Some(vec![a]));
    }
}
