//! Every planner behind one interface — the paper's method and the baselines of its Table 3 —
//! so `plan --planner`, `compare` and `bench` run them the same way: [`PlannerSpec::prepare`]
//! once per map, [`PlannerSpec::answer`] per query, the path certified against the pixels.
//! A new planner is a new [`PlannerSpec`] variant here and nowhere else.
//!
//! Planners are named as on the command line: the paper's method with one of
//! its optimisers (`isoa`, `soa`, `exact`; `isoa@0.2` with the mDP tolerance ε = 0.2 m instead
//! of the scenario's), or a baseline, grid baselines with their cell side (`astar@0.1` =
//! 8-connected A* on 0.1 m cells; `astar` = 1 m cells, the paper's grid). `paper` is the
//! method exactly as the paper has it (iSOA, ε = robot diameter, no refinement, no
//! tightening: `plan --paper`), beside the default `isoa`.

use std::fmt;
use std::str::FromStr;

use crate::baselines::{Baseline, BaselineRun, Grid, Limits, Visited};
use crate::certify::Certificate;
use crate::geometry::Point;
use crate::map::{DistanceField, OccupancyMap, Query};
use crate::pipeline::{MethodConfig, MethodRun, NoObserver, PrepareError, Prepared};

/// One planner of a bench.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PlannerSpec {
    /// Maklink corridors, the named optimiser, Bezier smoothing, certification; with its own
    /// mDP tolerance ε (m), or the scenario's; `paper`: the paper's pipeline (no stage 2b
    /// or 5b).
    Method {
        optimizer: MethodOptimizer,
        epsilon: Option<f64>,
        paper: bool,
    },
    /// A grid baseline on cells of `cell` metres.
    Grid { baseline: Baseline, cell: f64 },
    /// RRT or BIT* in the continuous space.
    Sampling(Baseline),
}

/// The optimiser of the paper's method (stage 5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum MethodOptimizer {
    Isoa,
    Soa,
    Exact,
}

impl MethodOptimizer {
    /// The name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            MethodOptimizer::Isoa => "isoa",
            MethodOptimizer::Soa => "soa",
            MethodOptimizer::Exact => "exact",
        }
    }

    /// The optimiser with its default parameters.
    pub fn optimizer(self) -> crate::optimize::Optimizer {
        use crate::optimize::{Optimizer, seagull::SeagullParams};
        match self {
            MethodOptimizer::Isoa => Optimizer::Isoa(SeagullParams::isoa()),
            MethodOptimizer::Soa => Optimizer::Soa(SeagullParams::soa()),
            MethodOptimizer::Exact => Optimizer::Exact,
        }
    }
}

/// The default cell side of the grid baselines, m (the paper's 1 m grid).
pub use crate::baselines::planner::DEFAULT_CELL;

/// The planners `gullpath bench` runs by default: the method with each optimiser (iSOA and
/// the exact optimiser also at ε = 0.2 m, where the mDP polygons add far less area than at the
/// paper's ε = robot diameter), the grid baselines on the paper's 1 m grid, A* also on 0.1 m
/// cells, D* Lite also on 0.1 m cells (on 1 m cells the start is often blocked, and then
/// there is no repair to time), and the sampling planners.
pub const DEFAULT_PLANNERS: &str = "isoa,paper,soa,exact,isoa@0.2,exact@0.2,astar,astar@0.1,bidir-astar,dstar-lite,dstar-lite@0.1,bfs,rrt,bitstar";

impl PlannerSpec {
    /// Whether this is the paper's method.
    pub fn is_method(&self) -> bool {
        matches!(self, PlannerSpec::Method { .. })
    }

    /// The per-map preparation this planner needs: the Maklink model, a grid of one cell side,
    /// or nothing.
    pub fn preparation(&self) -> Preparation {
        match *self {
            PlannerSpec::Method { epsilon, paper, .. } => Preparation::Maklink { epsilon, paper },
            PlannerSpec::Grid { cell, .. } => Preparation::Grid { cell },
            PlannerSpec::Sampling(_) => Preparation::None,
        }
    }

    /// Parses a comma-separated list (`isoa,astar@0.1,bitstar`), rejecting duplicates.
    pub fn parse_list(text: &str) -> Result<Vec<PlannerSpec>, String> {
        let mut out: Vec<PlannerSpec> = Vec::new();
        for item in text.split(',').map(str::trim) {
            if item.is_empty() {
                return Err(format!("empty planner name in {text:?}"));
            }
            let spec: PlannerSpec = item.parse()?;
            if out.contains(&spec) {
                return Err(format!("planner {spec} is listed twice"));
            }
            out.push(spec);
        }
        Ok(out)
    }
}

/// What a planner builds once per map.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Preparation {
    /// Contours, mDP polygons (at this ε, or the scenario's), configuration space, Maklink
    /// decomposition.
    Maklink {
        epsilon: Option<f64>,
        paper: bool,
    },
    /// An 8-connected grid of this cell side, blocked within R of the obstacles.
    Grid {
        cell: f64,
    },
    None,
}

impl Preparation {
    /// The method's configuration for this preparation: `method` with the preparation's ε (its
    /// own, or `method`'s) and, for the paper's pipeline, ε = auto (the robot diameter) and
    /// `paper` set. A grid or no preparation leaves `method` as it is. The bench prepares its
    /// shared models from this, so they are the models the planners' own configurations ask
    /// for (ε resolved by [`MethodConfig::epsilon_m`] alone).
    pub fn method_config(&self, mut method: MethodConfig) -> MethodConfig {
        if let Preparation::Maklink { epsilon, paper } = *self {
            if let Some(e) = epsilon {
                method.epsilon = crate::map::Epsilon::Metres(e);
            }
            if paper {
                method.paper = true;
                method.epsilon = crate::map::Epsilon::Auto;
            }
        }
        method
    }
}

impl fmt::Display for Preparation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Preparation::Maklink { paper: true, .. } => write!(f, "maklink-paper"),
            Preparation::Maklink { epsilon: None, .. } => write!(f, "maklink"),
            Preparation::Maklink {
                epsilon: Some(e), ..
            } => write!(f, "maklink@{e}"),
            Preparation::Grid { cell } => write!(f, "grid@{cell}"),
            Preparation::None => write!(f, "none"),
        }
    }
}

impl fmt::Display for PlannerSpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PlannerSpec::Method { paper: true, .. } => write!(f, "paper"),
            PlannerSpec::Method {
                optimizer, epsilon, ..
            } => {
                let name = optimizer.name();
                match epsilon {
                    Some(e) => write!(f, "{name}@{e}"),
                    None => write!(f, "{name}"),
                }
            }
            PlannerSpec::Grid { baseline, cell } if *cell == DEFAULT_CELL => {
                write!(f, "{}", baseline.name())
            }
            PlannerSpec::Grid { baseline, cell } => write!(f, "{}@{cell}", baseline.name()),
            PlannerSpec::Sampling(b) => write!(f, "{}", b.name()),
        }
    }
}

impl FromStr for PlannerSpec {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let (name, cell) = match s.split_once('@') {
            Some((n, c)) => {
                let cell: f64 = c.parse().map_err(|_| {
                    format!("planner {s:?}: the cell side or ε after @ is not a number")
                })?;
                if !(cell.is_finite() && (0.01..=100.0).contains(&cell)) {
                    return Err(format!(
                        "planner {s:?}: the cell side or ε must be in [0.01, 100] m"
                    ));
                }
                (n, Some(cell))
            }
            None => (s, None),
        };
        if name == "paper" {
            return match cell {
                None => Ok(PlannerSpec::Method {
                    optimizer: MethodOptimizer::Isoa,
                    epsilon: None,
                    paper: true,
                }),
                Some(_) => Err(format!(
                    "planner {s:?}: the paper's method has its own ε (the robot diameter)"
                )),
            };
        }
        let method = match name {
            "isoa" => Some(MethodOptimizer::Isoa),
            "soa" => Some(MethodOptimizer::Soa),
            "exact" => Some(MethodOptimizer::Exact),
            _ => None,
        };
        if let Some(optimizer) = method {
            return Ok(PlannerSpec::Method {
                optimizer,
                epsilon: cell,
                paper: false,
            });
        }
        let baseline = Baseline::ALL
            .into_iter()
            .find(|b| b.name() == name)
        .ok_or_else(|| {
            format!(
                "unknown planner {name:?} (isoa, paper, soa, exact, astar, bidir-astar, dstar-lite, bfs, rrt, bitstar; grid ones as NAME@CELL)"
            )
        })?;
        if baseline.on_grid() {
            Ok(PlannerSpec::Grid {
                baseline,
                cell: cell.unwrap_or(DEFAULT_CELL),
            })
        } else if cell.is_some() {
            Err(format!(
                "planner {s:?}: only grid planners (@CELL) and the method (@ε) take @"
            ))
        } else {
            Ok(PlannerSpec::Sampling(baseline))
        }
    }
}

/// What a planner built once per map ([`PlannerSpec::prepare`]).
#[derive(Debug)]
pub enum Model {
    /// The method's prepared map.
    Method(Box<Prepared>),
    /// A grid baseline's grid.
    Grid(Grid),
    /// The sampling planners work on the map itself.
    Continuous,
}

/// A planner's model, borrowed (a caller may keep its models elsewhere, e.g. shared by several
/// planners of a bench).
#[derive(Debug, Clone, Copy)]
pub enum ModelRef<'a> {
    Method(&'a Prepared),
    Grid(&'a Grid),
    Continuous,
}

impl Model {
    pub fn as_ref(&self) -> ModelRef<'_> {
        match self {
            Model::Method(p) => ModelRef::Method(p),
            Model::Grid(g) => ModelRef::Grid(g),
            Model::Continuous => ModelRef::Continuous,
        }
    }
}

/// The settings every planner of a run shares: the method's configuration (its optimiser and
/// ε are replaced by the spec's) and the baselines' limits (the grid cell by the spec's).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanOptions {
    pub method: MethodConfig,
    pub limits: Limits,
}

/// A planner's answer to one query, certified against a map.
#[derive(Debug, Clone)]
pub struct Answer {
    /// Start … goal (the method: its trajectory, densely sampled).
    pub path: Option<Vec<Point>>,
    pub length: Option<f64>,
    pub certificate: Option<Certificate>,
    /// Per-query planning, ms (the method: certification included).
    pub plan_ms: f64,
    /// A baseline's certification of its path, ms (not in `plan_ms`).
    pub certify_ms: f64,
    /// Objective evaluations (method), expansions (grid) or samples (sampling).
    pub work: usize,
    /// Why there is no path, when there is none.
    pub failure: Option<String>,
    /// What it searched: cells, tree edges, or (the method) its corridors' Maklink lines.
    pub visited: Visited,
    /// The whole method run, for the method.
    pub method: Option<Box<MethodRun>>,
    /// Why the method found no answer (e.g. the start outside its configuration space).
    pub plan_error: Option<crate::pipeline::PlanError>,
    /// The baseline's own run, for a baseline.
    pub baseline: Option<BaselineRun>,
}

/// The map a path is certified against, with its distance field.
#[derive(Debug, Clone, Copy)]
pub struct CertifyOn<'a> {
    pub map: &'a OccupancyMap,
    pub field: &'a DistanceField,
}

impl PlannerSpec {
    /// The method's configuration for this spec: `options`'s with the spec's optimiser, ε
    /// and pipeline ([`Preparation::method_config`]).
    pub fn method_config(&self, options: &PlanOptions) -> MethodConfig {
        let mut c = self.preparation().method_config(options.method);
        if let PlannerSpec::Method { optimizer, .. } = *self {
            c.optimizer = optimizer.optimizer();
        }
        c
    }

    /// The per-map work: the method's preparation (at this spec's ε), a grid, or nothing.
    pub fn prepare(
        &self,
        map: &OccupancyMap,
        options: &PlanOptions,
    ) -> Result<Model, PrepareError> {
        let r = options.method.robot_radius;
        Ok(match *self {
            PlannerSpec::Method { .. } => {
                Model::Method(Box::new(self.method_config(options).prepare(map)?))
            }
            PlannerSpec::Grid { cell, .. } => Model::Grid(Grid::from_map(map, cell, r)),
            PlannerSpec::Sampling(_) => Model::Continuous,
        })
    }

    /// Plans `query` on `model` (this spec's kind, from [`Self::prepare`] on `map`) and
    /// certifies the path on `certify_on` (the method certifies on `map`, its own).
    pub fn answer(
        &self,
        model: ModelRef<'_>,
        map: &OccupancyMap,
        certify_on: CertifyOn<'_>,
        query: Query,
        seed: u64,
        options: &PlanOptions,
    ) -> Answer {
        let r = options.method.robot_radius;
        let certify =
            |p: &[Point]| crate::pipeline::certify_polyline(p, certify_on.map, certify_on.field, r);
        let from_baseline = |run: BaselineRun| {
            let t = std::time::Instant::now();
            let certificate = run.path.as_deref().map(certify);
            let certify_ms = t.elapsed().as_secs_f64() * 1e3;
            Answer {
                certify_ms,
                path: run.path.clone(),
                length: run.path.as_deref().map(crate::geometry::polyline_length),
                certificate,
                plan_ms: run.plan_ms,
                work: run.work,
                failure: run.failure.clone(),
                visited: run.visited.clone(),
                method: None,
                plan_error: None,
                baseline: Some(run),
            }
        };
        let limits = |cell: f64| Limits {
            cell,
            ..options.limits
        };
        match (*self, model) {
            (PlannerSpec::Method { .. }, ModelRef::Method(prepared)) => {
                let mut config = self.method_config(options);
                config.seed = seed;
                method_answer(prepared, map, query, &config)
            }
            (PlannerSpec::Grid { baseline, .. }, ModelRef::Grid(grid)) => from_baseline(
                crate::baselines::planner::run_on_grid(baseline, grid, query),
            ),
            (PlannerSpec::Grid { baseline, cell }, _) => from_baseline(
                crate::baselines::planner::run(baseline, map, r, query, seed, &limits(cell)),
            ),
            (PlannerSpec::Sampling(baseline), _) => from_baseline(crate::baselines::planner::run(
                baseline,
                map,
                r,
                query,
                seed,
                &options.limits,
            )),
            (PlannerSpec::Method { .. }, _) => failed("the method needs its prepared map", 0.0),
        }
    }
}

/// Spacing of the method's trajectory as an [`Answer::path`], m.
const ANSWER_SPACING: f64 = 0.05;

fn failed(why: impl Into<String>, plan_ms: f64) -> Answer {
    Answer {
        path: None,
        length: None,
        certificate: None,
        plan_ms,
        certify_ms: 0.0,
        work: 0,
        failure: Some(why.into()),
        visited: Visited::Tree(Vec::new()),
        method: None,
        plan_error: None,
        baseline: None,
    }
}

fn method_answer(
    prepared: &Prepared,
    map: &OccupancyMap,
    query: Query,
    config: &MethodConfig,
) -> Answer {
    let t = std::time::Instant::now();
    match crate::pipeline::plan(prepared, map, query, config, &mut NoObserver) {
        Ok(run) => {
            let lines = run
                .routes
                .iter()
                .flat_map(|c| c.lines.iter())
                .map(|&i| (prepared.maklink.lines[i].a, prepared.maklink.lines[i].b))
                .collect();
            Answer {
                path: Some(run.smoothed.trajectory.sample(ANSWER_SPACING)),
                length: Some(run.smoothed.trajectory.length()),
                certificate: Some(run.smoothed.certificate.clone()),
                plan_ms: run.timing.total(),
                certify_ms: 0.0,
                work: run.optimized.runs.iter().map(|r| r.evaluations).sum(),
                failure: None,
                visited: Visited::Tree(lines),
                method: Some(Box::new(run)),
                plan_error: None,
                baseline: None,
            }
        }
        Err(e) => Answer {
            plan_error: Some(e.clone()),
            ..failed(e.to_string(), t.elapsed().as_secs_f64() * 1e3)
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        let list = PlannerSpec::parse_list(DEFAULT_PLANNERS).unwrap();
        assert_eq!(list.len(), 14);
        let text: Vec<String> = list.iter().map(|p| p.to_string()).collect();
        assert_eq!(text.join(","), DEFAULT_PLANNERS);
        assert_eq!(
            "astar@0.1".parse::<PlannerSpec>().unwrap(),
            PlannerSpec::Grid {
                baseline: Baseline::Astar,
                cell: 0.1
            }
        );
        assert_eq!(
            "astar@1".parse::<PlannerSpec>().unwrap().to_string(),
            "astar"
        );
        assert_eq!(
            "isoa@0.2".parse::<PlannerSpec>().unwrap(),
            PlannerSpec::Method {
                optimizer: MethodOptimizer::Isoa,
                epsilon: Some(0.2),
                paper: false,
            }
        );
        let paper = "paper".parse::<PlannerSpec>().unwrap();
        assert_eq!(paper.to_string(), "paper");
        assert!(matches!(paper, PlannerSpec::Method { paper: true, .. }));
    }

    #[test]
    fn bad_names_are_rejected() {
        for bad in [
            "",
            "dijkstra",
            "isoa@0",
            "paper@0.2",
            "rrt@0.5",
            "astar@x",
            "astar@0",
            "astar@-1",
        ] {
            assert!(PlannerSpec::parse_list(bad).is_err(), "{bad}");
        }
        assert!(PlannerSpec::parse_list("astar,astar@1").is_err());
    }
}
