//! Runs the bench's jobs: prepares every map once (untimed, shared by the runs), then the
//! jobs of the shard in parallel with rayon, each timed on the thread that runs it.

use std::time::Instant;

use rayon::prelude::*;

use super::jobs::{self, Job};
use super::{
    BenchConfig, BenchError, BenchResults, BenchScenario, ConfigRecord, MapVariant, Phase,
    PlannerSpec, PrepRecord, Preparation, ReferenceRecord, RunRecord, ScenarioRecord, summarize,
};
use crate::baselines::{Baseline, Grid, Limits, planner};
use crate::geometry::{Point, Polygon};
use crate::map::{DistanceField, OccupancyMap, Query};
use crate::pipeline::{MethodConfig, Prepared, ReplanRequest, UpdatedMap, replan};
use crate::planner::{CertifyOn, ModelRef, PlanOptions};

/// One map prepared for every planner: the method's model at each ε (`None` = the
/// scenario's, always built: the references use it), the paper's when asked for, and each
/// grid.
struct MapData {
    map: OccupancyMap,
    /// Keyed by (ε, the paper's pipeline).
    models: Vec<((Option<f64>, bool), Prepared)>,
    grids: Vec<(f64, Grid)>,
}

impl MapData {
    fn new(
        map: OccupancyMap,
        s: &BenchScenario,
        config: &BenchConfig,
        preps: &[Preparation],
    ) -> Result<MapData, BenchError> {
        let err = |e: &dyn std::fmt::Display| BenchError::Scenario {
            scenario: s.name.clone(),
            message: e.to_string(),
        };
        let mut keys = vec![(None, false)];
        for p in preps {
            if let Preparation::Maklink { epsilon, paper } = *p
                && !keys.contains(&(epsilon, paper))
            {
                keys.push((epsilon, paper));
            }
        }
        let mut models = Vec::new();
        for (eps, paper) in keys {
            let preparation = Preparation::Maklink {
                epsilon: eps,
                paper,
            };
            let prepared = prepare_model(&map, s, config, preparation).map_err(|e| err(&e))?;
            models.push(((eps, paper), prepared));
        }
        let grids = preps
            .iter()
            .filter_map(|p| match *p {
                Preparation::Grid { cell } => {
                    Some((cell, Grid::from_map(&map, cell, s.robot_radius)))
                }
                _ => None,
            })
            .collect();
        Ok(MapData { map, models, grids })
    }

    /// The certifier's distance field of this map (part of every method preparation).
    fn field(&self) -> &DistanceField {
        &self.model(None, false).field
    }

    /// The map and its field, to certify a path on.
    fn certify_on(&self) -> CertifyOn<'_> {
        CertifyOn {
            map: &self.map,
            field: self.field(),
        }
    }

    /// The method's model at `epsilon`, the paper's or not (built for every one a planner
    /// asks for).
    fn model(&self, epsilon: Option<f64>, paper: bool) -> &Prepared {
        self.models
            .iter()
            .find(|(k, _)| *k == (epsilon, paper))
            .or(self.models.first())
            .map(|(_, m)| m)
            .expect("the scenario's model is always built")
    }

    fn grid(&self, cell: f64) -> Option<&Grid> {
        self.grids.iter().find(|(c, _)| *c == cell).map(|(_, g)| g)
    }
}

/// A scenario's maps: as given, and with the added obstacles.
struct ScenarioData {
    original: MapData,
    updated: Option<MapData>,
    added: Vec<Polygon>,
}

impl ScenarioData {
    fn map(&self, v: MapVariant) -> &MapData {
        match v {
            MapVariant::Updated => self.updated.as_ref().unwrap_or(&self.original),
            MapVariant::Original => &self.original,
        }
    }
}

/// What a job produced.
enum Outcome {
    Prep(PrepRecord),
    Run(RunRecord),
}

pub(super) fn run(
    scenarios: &[BenchScenario],
    config: &BenchConfig,
    tick: &(dyn Fn() + Sync),
) -> Result<BenchResults, BenchError> {
    let preps = jobs::preparations(config);
    let all = jobs::list(scenarios, config);
    let total_jobs = all.len();
    let mine: Vec<Job> = all
        .into_iter()
        .enumerate()
        .filter(|(j, _)| config.shard.owns(*j))
        .map(|(_, job)| job)
        .collect();
    let needed = |si: usize| {
        mine.iter().any(|j| match j {
            Job::Prepare { scenario, .. } | Job::Query { scenario, .. } => *scenario == si,
        })
    };
    // Every map is prepared once, untimed; the timed preparations are jobs of their own.
    let data: Vec<Option<ScenarioData>> = scenarios
        .par_iter()
        .enumerate()
        .map(|(si, s)| {
            if !needed(si) {
                return Ok(None);
            }
            let added: Vec<Polygon> = s.added.iter().map(|r| counter_clockwise(r)).collect();
            let original = MapData::new(s.map.clone(), s, config, &preps)?;
            let updated = if added.is_empty() {
                None
            } else {
                Some(MapData::new(
                    s.map.with_polygons(&added),
                    s,
                    config,
                    &preps,
                )?)
            };
            Ok(Some(ScenarioData {
                original,
                updated,
                added,
            }))
        })
        .collect::<Result<_, BenchError>>()?;

    let outcomes: Vec<Outcome> = mine
        .par_iter()
        .map(|job| {
            let out = match *job {
                Job::Prepare {
                    scenario,
                    map,
                    preparation,
                } => {
                    let s = &scenarios[scenario];
                    let d = data[scenario].as_ref().map(|d| d.map(map));
                    Outcome::Prep(time_preparation(s, d, map, preparation, config))
                }
                Job::Query {
                    scenario,
                    query,
                    planner,
                    phase,
                    run,
                } => {
                    let s = &scenarios[scenario];
                    let seed = config.seed.wrapping_add(run as u64);
                    let rec = match &data[scenario] {
                        Some(d) => {
                            run_query(s, d, query, &config.planners[planner], phase, seed, config)
                        }
                        None => unreachable!("scenario data is built for every job's scenario"),
                    };
                    Outcome::Run(RunRecord {
                        scenario: s.name.clone(),
                        query,
                        planner: config.planners[planner].to_string(),
                        phase,
                        run,
                        seed,
                        ..rec
                    })
                }
            };
            tick();
            out
        })
        .collect();

    let mut preparations = Vec::new();
    let mut runs = Vec::new();
    for o in outcomes {
        match o {
            Outcome::Prep(p) => preparations.push(p),
            Outcome::Run(r) => runs.push(r),
        }
    }
    let references = scenarios
        .iter()
        .zip(&data)
        .filter_map(|(s, d)| d.as_ref().map(|d| (s, d)))
        .flat_map(|(s, d)| {
            let mut variants = vec![MapVariant::Original];
            if d.updated.is_some() {
                variants.push(MapVariant::Updated);
            }
            variants.into_iter().flat_map(move |v| {
                let prepared = d.map(v).model(None, false);
                s.queries
                    .iter()
                    .enumerate()
                    .map(|(q, &query)| ReferenceRecord {
                        scenario: s.name.clone(),
                        map: v,
                        query: q,
                        start: [query.start.x, query.start.y],
                        goal: [query.goal.x, query.goal.y],
                        visibility_optimum_m: crate::pipeline::cspace_optimum(prepared, query)
                            .ok()
                            .flatten()
                            .map(|p| p.length),
                        exact_lower_m: exact(prepared, query).map(|e| e.lower_m),
                        exact_upper_m: exact(prepared, query).map(|e| e.upper_m),
                    })
                    .collect::<Vec<_>>()
            })
        })
        .collect();
    let mut out = BenchResults {
        version: env!("CARGO_PKG_VERSION").to_string(),
        config: ConfigRecord {
            planners: config.planners.iter().map(|p| p.to_string()).collect(),
            runs: config.runs,
            seed: config.seed,
            corridors: config.corridors,
            prep_repeats: config.prep_repeats,
            max_curvature: config.smooth.max_curvature,
            rrt_max_iterations: config.limits.rrt.max_iterations,
            bitstar_max_samples: config.limits.bitstar.max_samples,
            jobs: total_jobs,
        },
        shards: vec![config.shard],
        scenarios: scenarios.iter().map(scenario_record).collect(),
        references,
        preparations,
        runs,
        rows: Vec::new(),
    };
    out.rows = summarize(&out);
    Ok(out)
}

fn scenario_record(s: &BenchScenario) -> ScenarioRecord {
    ScenarioRecord {
        name: s.name.clone(),
        width_m: s.map.width_m(),
        height_m: s.map.height_m(),
        resolution: s.map.resolution(),
        robot_radius: s.robot_radius,
        epsilon: s.method_config().epsilon_m(),
        queries: s.queries.len(),
        added_obstacles: s.added.len(),
    }
}

fn counter_clockwise(ring: &[Point]) -> Polygon {
    let mut ring = ring.to_vec();
    if crate::geometry::signed_area(&ring) < 0.0 {
        ring.reverse();
    }
    Polygon::new(ring, vec![])
}

/// Times one preparation `prep_repeats` times on the map variant `v` of scenario `s`.
fn time_preparation(
    s: &BenchScenario,
    d: Option<&MapData>,
    v: MapVariant,
    preparation: Preparation,
    config: &BenchConfig,
) -> PrepRecord {
    let times_ms = match d {
        Some(d) => (0..config.prep_repeats.max(1))
            .map(|_| {
                let t = Instant::now();
                match preparation {
                    Preparation::Maklink { .. } => {
                        // Contours, mDP, inflation, the decomposition, the free-space index
                        // and the certifier's distance field; the map as loaded.
                        let m = prepare_model(&d.map, s, config, preparation);
                        std::hint::black_box(m.is_ok());
                    }
                    Preparation::Grid { cell } => {
                        std::hint::black_box(Grid::from_map(&d.map, cell, s.robot_radius));
                    }
                    Preparation::None => {}
                }
                t.elapsed().as_secs_f64() * 1e3
            })
            .collect(),
        None => Vec::new(),
    };
    PrepRecord {
        scenario: s.name.clone(),
        map: v,
        preparation: preparation.to_string(),
        times_ms,
    }
}

/// The result of one run before it is labelled.
fn record(
    path: Option<(f64, crate::certify::Certificate)>,
    plan_ms: f64,
    work: usize,
    failure: Option<String>,
) -> RunRecord {
    RunRecord {
        scenario: String::new(),
        query: 0,
        planner: String::new(),
        phase: Phase::Plan,
        run: 0,
        seed: 0,
        found: path.is_some(),
        certified: path.as_ref().is_some_and(|(_, c)| c.certified),
        length_m: path.as_ref().map(|(l, _)| *l),
        min_clearance_m: path.as_ref().map(|(_, c)| c.min_clearance_m),
        plan_ms,
        work,
        failure: match (&path, failure) {
            (Some((_, c)), None) if !c.certified => Some(format!(
                "min clearance {:.4} m < R = {} m",
                c.min_clearance_m, c.robot_radius
            )),
            (_, f) => f,
        },
    }
}

/// The exact bracket of `query` on `prepared`'s map, if it has an exact model.
fn exact(prepared: &Prepared, query: Query) -> Option<crate::reference::ExactBracket> {
    prepared
        .exact
        .as_ref()?
        .query_within(query.start, query.goal, crate::pipeline::EXACT_BUDGET)
        .ok()
}

/// The method's configuration for scenario `s` (the spec sets the optimiser and ε).
fn options(s: &BenchScenario, config: &BenchConfig) -> PlanOptions {
    let mut method = s.method_config();
    method.corridors = config.corridors;
    method.smooth = config.smooth;
    PlanOptions {
        method,
        limits: config.limits,
    }
}

fn run_query(
    s: &BenchScenario,
    d: &ScenarioData,
    query: usize,
    planner: &PlannerSpec,
    phase: Phase,
    seed: u64,
    config: &BenchConfig,
) -> RunRecord {
    let query = s.queries[query];
    let r = s.robot_radius;
    let md = d.map(phase.map());
    let check = d.map(phase.certified_on());
    let options = options(s, config);
    match (*planner, phase) {
        (PlannerSpec::Method { epsilon, paper, .. }, Phase::Replan) => {
            let mut method = planner.method_config(&options);
            method.seed = seed;
            let model = d.original.model(epsilon, paper);
            run_method_replan(s, d, query, model, &method)
        }
        (PlannerSpec::Grid { baseline, cell }, Phase::Replan) => {
            let limits = Limits {
                cell,
                ..config.limits
            };
            match planner::dstar_replan(&d.original.map, r, query, &d.added, &limits) {
                Some(rep) => {
                    let path = rep.replanned.path.as_deref().map(|p| {
                        let c = crate::pipeline::certify_polyline(p, &check.map, check.field(), r);
                        (crate::geometry::polyline_length(p), c)
                    });
                    debug_assert_eq!(baseline, Baseline::DstarLite);
                    record(
                        path,
                        rep.replan_ms,
                        rep.replanned.work,
                        rep.replanned.failure,
                    )
                }
                None => record(
                    None,
                    0.0,
                    0,
                    Some("the start or goal cell is blocked".into()),
                ),
            }
        }
        (spec, _) => {
            let model = match spec {
                PlannerSpec::Method { epsilon, paper, .. } => {
                    ModelRef::Method(md.model(epsilon, paper))
                }
                PlannerSpec::Grid { cell, .. } => match md.grid(cell) {
                    Some(g) => ModelRef::Grid(g),
                    None => {
                        return record(
                            None,
                            0.0,
                            0,
                            Some(format!("no grid of {cell} m was prepared")),
                        );
                    }
                },
                PlannerSpec::Sampling(_) => ModelRef::Continuous,
            };
            let a = spec.answer(model, &md.map, check.certify_on(), query, seed, &options);
            record(a.length.zip(a.certificate), a.plan_ms, a.work, a.failure)
        }
    }
}

/// The method's per-map preparation `preparation` (a [`Preparation::Maklink`]) of scenario
/// `s`: the model its planners' own configurations ask for ([`Preparation::method_config`]),
/// so ε is resolved where every command resolves it.
fn prepare_model(
    map: &OccupancyMap,
    s: &BenchScenario,
    config: &BenchConfig,
    preparation: Preparation,
) -> Result<Prepared, crate::pipeline::PrepareError> {
    preparation
        .method_config(options(s, config).method)
        .prepare(map)
}

/// The method after the obstacles appear (paper §6.2, Scenario 3): the Maklink local update,
/// the routes again, the optimiser, and the smoother checked against the configuration space
/// minus the added obstacles grown by R; certified on the updated map. The full rebuild that
/// `replan` can time for comparison is not run.
fn run_method_replan(
    s: &BenchScenario,
    d: &ScenarioData,
    query: Query,
    model: &Prepared,
    method: &MethodConfig,
) -> RunRecord {
    let check = d.map(MapVariant::Updated);
    let request = ReplanRequest {
        query: Some(query),
        added: &s.added,
        time_full_rebuild: false,
        updated: Some(UpdatedMap {
            map: &check.map,
            field: check.field(),
            exact: check.model(None, false).exact.as_ref(),
        }),
    };
    let replanned = match replan(model, s.map.bounds(), &request, method) {
        Ok(x) => x,
        Err(e) => return record(None, 0.0, 0, Some(e.to_string())),
    };
    let t = replanned.timing;
    let plan_ms = t.method_total();
    let work = replanned
        .optimized
        .as_ref()
        .map_or(0, |o| o.runs.iter().map(|x| x.evaluations).sum());
    match replanned.smoothed {
        Some(sm) => record(
            Some((sm.trajectory.length(), sm.certificate)),
            plan_ms,
            work,
            None,
        ),
        None => record(
            None,
            plan_ms,
            work,
            Some("no corridor after the obstacles appeared".into()),
        ),
    }
}
