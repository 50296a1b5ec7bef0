//! The paper's evaluation (§6, Table 3) as one experiment: for each scenario, query and
//! planner, N seeded runs, each timed on one thread; the per-map preparation timed apart from
//! the per-query planning; every answer certified against the obstacle model and compared
//! with the visibility-graph optimum. Scenarios with `[[added_obstacle]]` (Scenario 3) are also
//! replanned after the obstacles appear: by the Maklink local update, by D* Lite's repair,
//! and by every planner from scratch on the updated map.
//!
//! The job list is deterministic, so a run can be cut into shards ([`Shard`]) and the shards'
//! results joined again ([`BenchResults::merge`]) with the same numbers as one run.

mod jobs;
mod runner;
pub mod summary;
pub mod tables;

use serde::{Deserialize, Serialize};

pub use crate::planner::{DEFAULT_PLANNERS, MethodOptimizer, PlannerSpec, Preparation};
pub use summary::{SummaryRow, summarize};

use crate::baselines::Limits;
use crate::geometry::Point;
use crate::map::{Epsilon, OccupancyMap, Query};
use crate::pipeline::MethodConfig;
use crate::smooth::SmoothParams;

/// One scenario, loaded and checked.
#[derive(Debug, Clone)]
pub struct BenchScenario {
    pub name: String,
    pub map: OccupancyMap,
    pub robot_radius: f64,
    /// The mDP tolerance as the scenario gives it (metres or `auto`), resolved by
    /// [`MethodConfig::epsilon_m`] like every command's.
    pub epsilon: Epsilon,
    pub queries: Vec<Query>,
    /// Obstacles that appear after the first plan (world polygons).
    pub added: Vec<Vec<Point>>,
}

impl BenchScenario {
    /// The method's defaults for this scenario's robot and ε (the bench's settings and each
    /// planner's spec are applied on top).
    pub fn method_config(&self) -> MethodConfig {
        let mut c = MethodConfig::new(self.robot_radius);
        c.epsilon = self.epsilon;
        c
    }
}

/// What to run.
#[derive(Debug, Clone)]
pub struct BenchConfig {
    pub planners: Vec<PlannerSpec>,
    /// Seeded runs per scenario, query and planner (run i uses seed `seed + i`).
    pub runs: usize,
    pub seed: u64,
    /// Homotopy corridors the method optimises.
    pub corridors: usize,
    /// How often each per-map preparation is timed (the median is reported).
    pub prep_repeats: usize,
    /// RRT and BIT* limits (the cell side comes from each grid planner's spec).
    pub limits: Limits,
    pub smooth: SmoothParams,
    pub shard: Shard,
}

/// A deterministic slice of the job list: job j belongs to shard `j mod count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

impl Shard {
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    fn owns(&self, job: usize) -> bool {
        job % self.count == self.index
    }
}

impl std::str::FromStr for Shard {
    type Err = String;

    /// `I/N`, 0-based: `0/4` … `3/4`.
    fn from_str(s: &str) -> Result<Self, String> {
        let (i, n) = s
            .split_once('/')
            .ok_or_else(|| format!("{s:?} is not I/N (e.g. 0/4)"))?;
        let index: usize = i
            .trim()
            .parse()
            .map_err(|_| format!("{s:?}: shard index {i:?} is not a number"))?;
        let count: usize = n
            .trim()
            .parse()
            .map_err(|_| format!("{s:?}: shard count {n:?} is not a number"))?;
        if count == 0 || index >= count {
            return Err(format!("{s:?}: need 0 ≤ I < N"));
        }
        Ok(Shard { index, count })
    }
}

/// Which phase of a scenario a run belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Phase {
    /// The query on the map as given.
    Plan,
    /// After the added obstacles appear: the Maklink local update (the method) or D* Lite's
    /// repair of its previous search.
    Replan,
    /// After the added obstacles appear: planning from scratch on the updated map (its
    /// preparation timed again).
    Scratch,
}

impl Phase {
    pub fn name(self) -> &'static str {
        match self {
            Phase::Plan => "plan",
            Phase::Replan => "replan",
            Phase::Scratch => "scratch",
        }
    }

    /// Which map the phase's preparation belongs to.
    pub fn map(self) -> MapVariant {
        match self {
            Phase::Plan | Phase::Replan => MapVariant::Original,
            Phase::Scratch => MapVariant::Updated,
        }
    }

    /// The map the phase's answers are certified on and compared with the optimum of (with
    /// the added obstacles after replanning).
    pub fn certified_on(self) -> MapVariant {
        match self {
            Phase::Plan => MapVariant::Original,
            Phase::Replan | Phase::Scratch => MapVariant::Updated,
        }
    }
}

/// The map as given, or with the added obstacles drawn in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MapVariant {
    Original,
    Updated,
}

/// One seeded run of one planner on one query.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    pub scenario: String,
    pub query: usize,
    pub planner: String,
    pub phase: Phase,
    pub run: usize,
    pub seed: u64,
    /// A path was found.
    pub found: bool,
    /// It keeps the robot radius clear of every obstacle pixel (the certifier's verdict).
    pub certified: bool,
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub length_m: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub min_clearance_m: Option<f64>,
    /// Per-query planning time on one thread, ms. The method: route search, optimisation,
    /// smoothing and certification (after replanning also the local update); baselines: the
    /// search (after replanning, D* Lite: blocking the cells and repairing).
    pub plan_ms: f64,
    /// Expansions, samples or objective evaluations.
    pub work: usize,
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub failure: Option<String>,
}

/// The timings of one per-map preparation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PrepRecord {
    pub scenario: String,
    pub map: MapVariant,
    /// `maklink`, `grid@CELL`.
    pub preparation: String,
    pub times_ms: Vec<f64>,
}

/// The visibility-graph optimum of one query in the method's configuration space.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReferenceRecord {
    pub scenario: String,
    pub map: MapVariant,
    pub query: usize,
    pub start: [f64; 2],
    pub goal: [f64; 2],
    /// The optimum inside the method's configuration space (the grown mDP polygons), m.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub visibility_optimum_m: Option<f64>,
    /// The certified bracket of the true optimum in the pixel model (design.md §1), m: every
    /// gap of the bench is against `exact_upper_m`.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub exact_lower_m: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub exact_upper_m: Option<f64>,
}

/// A scenario as run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScenarioRecord {
    pub name: String,
    pub width_m: f64,
    pub height_m: f64,
    pub resolution: f64,
    pub robot_radius: f64,
    pub epsilon: f64,
    pub queries: usize,
    pub added_obstacles: usize,
}

/// The settings a result was made with (shards must agree to be merged).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConfigRecord {
    pub planners: Vec<String>,
    pub runs: usize,
    pub seed: u64,
    pub corridors: usize,
    pub prep_repeats: usize,
    pub max_curvature: f64,
    pub rrt_max_iterations: usize,
    pub bitstar_max_samples: usize,
    pub jobs: usize,
}

/// Everything a bench run produced (the `results.json` of `gullpath bench`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BenchResults {
    pub version: String,
    pub config: ConfigRecord,
    /// The shards these results hold (all of `0..count` after a complete merge).
    pub shards: Vec<Shard>,
    pub scenarios: Vec<ScenarioRecord>,
    pub references: Vec<ReferenceRecord>,
    pub preparations: Vec<PrepRecord>,
    pub runs: Vec<RunRecord>,
    /// The per-(scenario, query, planner, phase) statistics of `runs`.
    pub rows: Vec<SummaryRow>,
}

/// Why a bench cannot run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BenchError {
    #[error("scenario {scenario}: {message}")]
    Scenario { scenario: String, message: String },
    #[error("cannot merge: {0}")]
    Merge(String),
}

/// Runs the slice `config.shard` of the bench on `scenarios`, calling `tick` after each job
/// (from any thread) for a progress display. Returns the results and the number of jobs in
/// the slice.
pub fn run_bench(
    scenarios: &[BenchScenario],
    config: &BenchConfig,
    tick: &(dyn Fn() + Sync),
) -> Result<BenchResults, BenchError> {
    runner::run(scenarios, config, tick)
}

/// The number of jobs `config.shard` holds (for a progress bar).
pub fn job_count(scenarios: &[BenchScenario], config: &BenchConfig) -> usize {
    jobs::list(scenarios, config)
        .into_iter()
        .enumerate()
        .filter(|(j, _)| config.shard.owns(*j))
        .count()
}

impl BenchResults {
    /// Joins shards of one bench (same configuration and scenarios; disjoint shards), keeping
    /// the job order of a single run, and recomputes the statistics.
    pub fn merge(parts: Vec<BenchResults>) -> Result<BenchResults, BenchError> {
        let mut parts = parts.into_iter();
        let mut out = parts
            .next()
            .ok_or_else(|| BenchError::Merge("no results given".into()))?;
        for p in parts {
            if p.config != out.config {
                return Err(BenchError::Merge(
                    "the results were made with different settings (planners, runs, seed, …)"
                        .into(),
                ));
            }
            if p.scenarios != out.scenarios {
                return Err(BenchError::Merge(
                    "the results are of different scenarios".into(),
                ));
            }
            for s in &p.shards {
                if out.shards.contains(s) {
                    return Err(BenchError::Merge(format!(
                        "shard {}/{} is given twice",
                        s.index, s.count
                    )));
                }
            }
            out.shards.extend(p.shards);
            out.runs.extend(p.runs);
            for prep in p.preparations {
                match out.preparations.iter_mut().find(|q| {
                    (&q.scenario, q.map, &q.preparation)
                        == (&prep.scenario, prep.map, &prep.preparation)
                }) {
                    Some(q) => q.times_ms.extend(prep.times_ms),
                    None => out.preparations.push(prep),
                }
            }
        }
        let count = out.shards.first().map_or(1, |s| s.count);
        if out.shards.iter().any(|s| s.count != count) {
            return Err(BenchError::Merge(
                "the shards are of different splits".into(),
            ));
        }
        out.shards.sort_by_key(|s| s.index);
        out.runs.sort_by(|a, b| {
            let key = |r: &RunRecord| {
                (
                    out.scenarios.iter().position(|s| s.name == r.scenario),
                    r.phase,
                    r.query,
                    out.config.planners.iter().position(|p| *p == r.planner),
                    r.run,
                )
            };
            key(a).cmp(&key(b))
        });
        out.rows = summarize(&out);
        Ok(out)
    }

    /// Whether every shard of the split is present.
    pub fn is_complete(&self) -> bool {
        let count = self.shards.first().map_or(1, |s| s.count);
        self.shards.len() == count
    }
}
