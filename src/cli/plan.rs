//! `gullpath plan`, `gullpath replan` and the default run: the method (or a baseline) on one
//! query, with the JSON report, the recording and the main figure as outputs.

use std::path::{Path, PathBuf};

use clap::Args;

use super::baseline::PlannerArg;
use super::method_args::{MethodArgs, ReferenceArg, evaluate, exact_reference};
use super::outputs::{Claims, Outputs, is_stdout, write_json};
use super::query::{
    QueryArgs, check_clear_of, check_obstacle, check_query, parse_point, query_label, run_info,
};
use super::{Failure, MapArgs, Resolved, bad, output_failed, plan_failure};
use crate::baselines::{Baseline, Limits};
use crate::geometry::Point;
use crate::map::{OccupancyMap, Query, Scenario};
use crate::output::OutputTarget;
use crate::pipeline::{
    self, Evaluation, MethodConfig, MethodRun, NoObserver, Observer, PlanError, Prepared,
    ReplanRequest, Replanned, Timing,
};
use crate::record::{self, PlanRecorder, Recording};
use crate::render::{self, PlanFigure, Target};
use crate::report::PlanReport;

/// Where the default run writes its recording (relative to the working directory).
pub const DEFAULT_RECORDING: &str = "recordings/default.rrd";

#[derive(Debug, Args)]
pub(super) struct PlanArgs {
    #[command(flatten)]
    map: MapArgs,
    #[command(flatten)]
    query: QueryArgs,
    /// Write a Rerun recording of the stages here.
    #[arg(long)]
    rrd: Option<PathBuf>,
    /// Write the JSON result (design.md §5) here; `-` for stdout.
    #[arg(long)]
    json: Option<PathBuf>,
    /// Write the main figure (Maklink model, route, optimized path, trajectory; paper
    /// Fig. 11(a)) here: PATH.png or PATH.svg.
    #[arg(long)]
    figure: Option<PathBuf>,
    #[command(flatten)]
    method: MethodArgs,
    /// The planner: the paper's method, or a baseline of its Table 3.
    #[arg(long, value_enum, default_value = "maklink")]
    planner: PlannerArg,
    /// Cell side of the grid baselines, m.
    #[arg(long, default_value_t = crate::planner::DEFAULT_CELL, allow_hyphen_values = true)]
    cell: f64,
    /// Most iterations (RRT) or samples (BIT*) of the sampling baselines.
    #[arg(long, default_value_t = crate::baselines::planner::DEFAULT_MAX_SAMPLES, allow_negative_numbers = true)]
    max_samples: usize,
    /// The yardstick every length is measured against (evaluation, not the method): the
    /// exact optimum in the pixel model, only the configuration-space optimum, or none.
    #[arg(long, value_enum, default_value = "exact")]
    reference: ReferenceArg,
}

/// `gullpath replan`: plan, then add obstacles (the scenario's `[[added_obstacle]]` and
/// `--add-obstacle`), update the Maklink model locally and plan again (paper Scenario 3).
#[derive(Debug, Args)]
pub(super) struct ReplanArgs {
    #[command(flatten)]
    plan: PlanArgs,
    /// An obstacle appearing after the first plan: X1,Y1;X2,Y2;X3,Y3;… in metres (repeatable).
    #[arg(long = "add-obstacle", allow_hyphen_values = true)]
    add_obstacle: Vec<String>,
}

/// What one `plan` run is asked for.
struct PlanSettings {
    method: MethodConfig,
    reference: ReferenceArg,
    /// A baseline instead of the paper's method.
    baseline: Option<Baseline>,
    limits: Limits,
    /// `--figure`: where the main figure goes.
    figure: Option<Target>,
}

/// The default run: the built-in scenario, recorded to `recordings/default.rrd`.
pub(super) fn run_default() -> Result<(), Failure> {
    let resolved = Resolved::new(Scenario::builtin(), None)?;
    let query = resolved.scenario.queries.first().copied();
    let settings = PlanSettings {
        method: resolved.method_config(),
        reference: ReferenceArg::default(),
        baseline: None,
        limits: Limits::default(),
        figure: None,
    };
    let outputs = Outputs {
        rrd: Claims::new::<&Path>(&[]).claim(Some(Path::new(DEFAULT_RECORDING)), "recording")?,
        json: None,
    };
    execute(&resolved, query, &settings, &outputs, None)
}

pub(super) fn run(args: &PlanArgs) -> Result<(), Failure> {
    run_with(args, None)
}

pub(super) fn run_replan(args: &ReplanArgs) -> Result<(), Failure> {
    let mut added: Vec<Added> = Resolved::from_args(&args.plan.map)?
        .scenario
        .added_obstacles
        .into_iter()
        .enumerate()
        .map(|(i, ring)| (format!("added_obstacle {i}"), ring))
        .collect();
    for (i, text) in args.add_obstacle.iter().enumerate() {
        let ring = text
            .split(';')
            .filter(|t| !t.trim().is_empty())
            .map(parse_point)
            .collect::<Result<Vec<Point>, String>>()
            .map_err(|e| bad(format!("--add-obstacle {i}: {e}")))?;
        if ring.len() < 3 {
            return Err(bad(format!(
                "--add-obstacle {i}: a polygon needs at least 3 points X,Y;X,Y;X,Y, got {}",
                ring.len()
            )));
        }
        added.push((format!("--add-obstacle {i}"), ring));
    }
    if added.is_empty() {
        return Err(bad(
            "replan needs obstacles to add: [[added_obstacle]] in the scenario or --add-obstacle",
        ));
    }
    // The same checks for the method and every planner, before anything is planned.
    for (name, ring) in &added {
        check_obstacle(name, ring)?;
    }
    run_with(&args.plan, Some(added))
}

/// An obstacle appearing after the first plan, with what named it (`--add-obstacle 0`).
type Added = (String, Vec<Point>);

fn run_with(args: &PlanArgs, added: Option<Vec<Added>>) -> Result<(), Failure> {
    // Claimed first: an output that is an input (or another output) is refused before any
    // work, and nothing is written.
    let mut claims = Claims::new(&[&args.map.input]);
    let outputs = Outputs {
        rrd: claims.claim(args.rrd.as_deref(), "--rrd")?,
        json: claims.claim(args.json.as_deref(), "--json")?,
    };
    let figure = claims
        .claim(args.figure.as_deref(), "--figure")?
        .map(Target::claimed)
        .transpose()
        .map_err(|e| bad(format!("--figure {e}")))?;
    let resolved = Resolved::from_args(&args.map)?;
    let query = args.query.select(&resolved)?;
    let method = args.method.resolve(&resolved)?;
    if !(args.cell.is_finite() && args.cell >= 0.01 && args.cell <= 100.0) {
        return Err(bad(format!(
            "--cell must be a cell side in [0.01, 100] m, got {}",
            args.cell
        )));
    }
    let limits = super::baseline::sampling_limits(args.cell, args.max_samples)?;
    let baseline = args.planner.baseline();
    if let (Some(b), Some(_)) = (baseline, &added)
        && b != Baseline::DstarLite
    {
        return Err(bad(format!(
            "replan --planner {}: only the paper's method (maklink) and dstar-lite replan",
            b.name()
        )));
    }
    if figure.is_some() && baseline.is_some() {
        return Err(bad(
            "--figure draws the paper's method; for a baseline's figure use `gullpath render`",
        ));
    }
    let settings = PlanSettings {
        method,
        reference: args.reference,
        baseline,
        limits,
        figure,
    };
    execute(&resolved, query, &settings, &outputs, added)
}

/// The method's answer to the query: a run, or no path (with the route search's time).
enum Answer {
    None,
    Run(Box<MethodRun>, Evaluation),
    NoPath(f64),
}

fn execute(
    resolved: &Resolved,
    query: Option<Query>,
    settings: &PlanSettings,
    outputs: &Outputs,
    added: Option<Vec<Added>>,
) -> Result<(), Failure> {
    let (map, load_ms) = resolved.load_map()?;
    let r = resolved.robot_radius;
    if let Some(q) = query {
        check_query(&map, q, r)?;
        for (name, ring) in added.iter().flatten() {
            check_clear_of(name, ring, q, r)?;
        }
    }
    let added: Option<Vec<Vec<Point>>> =
        added.map(|a| a.into_iter().map(|(_, ring)| ring).collect());
    if let Some(b) = settings.baseline {
        let Some(q) = query else {
            return Err(bad(format!(
                "--planner {} needs a query (--query, --start/--goal, or [[query]] in the scenario)",
                b.name()
            )));
        };
        return super::baseline::execute(
            resolved,
            &map,
            load_ms,
            q,
            b,
            (settings.method.seed, &settings.limits),
            added.as_deref(),
            outputs,
            settings.reference,
        );
    }
    let config = &settings.method;
    let eps = config.epsilon_m();
    let options = pipeline::PrepareOptions {
        paper: config.paper,
        keep_free: query.iter().flat_map(|q| [q.start, q.goal]).collect(),
        // Only the JSON report's geometry, the recording, the figure and a replan's full
        // rebuild read the stages' polygons.
        lean: outputs.json.is_none()
            && outputs.rrd.is_none()
            && settings.figure.is_none()
            && added.is_none(),
    };
    let spinner = super::progress::spinner("preparing the map");
    let prepared = pipeline::prepare_observed(&map, eps, r, &options, &mut |step| {
        spinner.set_message(format!(
            "preparing the map, step {} of {}: {}",
            step.number(),
            pipeline::PrepareStep::ALL.len(),
            step.describe()
        ));
    });
    spinner.finish_and_clear();
    // Never freed: the process ends right after, and freeing a noisy 8000 × 8000 px map's
    // millions of small allocations one by one took seconds (so did the report's).
    let prepared = std::mem::ManuallyDrop::new(prepared?);
    let spinner = super::progress::spinner("exact reference (pixel model)");
    let (exact, exact_build_ms) = match query {
        Some(_) => exact_reference(settings.reference, &prepared, &map, r),
        None => (None, 0.0),
    };
    spinner.finish_and_clear();
    let recording = outputs.rrd.as_ref().map(Recording::create).transpose()?;
    let rrd_path = outputs.rrd.as_ref().map(OutputTarget::path);
    let rec_err =
        |e: rerun::RecordingStreamError| output_failed(rrd_path.unwrap_or(Path::new("")), e);
    if let Some(rec) = &recording {
        method_info(resolved, query, config, added.is_some())
            .send(rec.stream())
            .map_err(rec_err)?;
    }
    let mut recorder = recording
        .as_ref()
        .map(|rec| PlanRecorder::new(rec.stream()));
    if let Some(rec) = &recorder {
        let kind = if added.is_some() {
            record::Kind::Replan
        } else {
            record::Kind::Plan
        };
        rec.start(&map, &prepared, load_ms, query, kind)
            .map_err(rec_err)?;
    }

    let answer = match query {
        None => Answer::None,
        Some(q) => {
            let mut none = NoObserver;
            let inner: &mut dyn Observer = match recorder.as_mut() {
                Some(r) => r,
                None => &mut none,
            };
            let spinner = super::progress::spinner("planning");
            let mut observer = super::progress::StageProgress {
                spinner: &spinner,
                inner,
            };
            let planned = pipeline::plan(&prepared, &map, q, config, &mut observer);
            spinner.finish_and_clear();
            match planned {
                Ok(run) => {
                    let mut evaluation = evaluate(
                        settings.reference,
                        &prepared,
                        exact.as_ref(),
                        q,
                        &run.routes,
                    );
                    evaluation.exact_ms += exact_build_ms;
                    Answer::Run(Box::new(run), evaluation)
                }
                Err(PlanError::NoPath { route_ms }) => Answer::NoPath(route_ms),
                Err(e) => return Err(plan_failure(e, eps)),
            }
        }
    };
    let replanned = match &added {
        Some(added) => Some(
            pipeline::replan(
                &prepared,
                map.bounds(),
                &ReplanRequest {
                    query,
                    added,
                    time_full_rebuild: true,
                    updated: None,
                },
                config,
            )
            .map_err(|e| match e {
                pipeline::ReplanError::Plan(PlanError::Route(e)) => {
                    bad(format!("after adding the obstacles, {e}"))
                }
                other => bad(other.to_string()),
            })?,
        ),
        None => None,
    };

    let report = std::mem::ManuallyDrop::new(report(
        resolved,
        &map,
        &prepared,
        load_ms,
        query,
        &answer,
        config,
        replanned.as_ref(),
        outputs.json.is_some(),
    ));
    // Files first, stdout last.
    if let Some(rec) = recorder {
        let stream = rec.finish().map_err(rec_err)?;
        if let Answer::Run(run, evaluation) = &answer {
            record::log_evaluation(stream, evaluation).map_err(rec_err)?;
            if let Some((name, other)) = pipeline::optimizer_comparison(&prepared, run) {
                record::log_comparison(stream, name, &other).map_err(rec_err)?;
            }
        }
        if let Answer::NoPath(_) = answer {
            record::log_no_path(stream).map_err(rec_err)?;
        }
        if let Some(r) = &replanned {
            record::log_replanned(stream, r).map_err(rec_err)?;
        }
    }
    if let Some(recording) = recording {
        recording.finish()?;
    }
    if let (Some(target), Answer::Run(run, evaluation)) = (&settings.figure, &answer) {
        let figure = PlanFigure {
            map: &map,
            prepared: &prepared,
            query: run.query,
            routes: &run.routes,
            evaluation: Some(evaluation),
            optimized: Some(&run.optimized),
        };
        let title = render::main_title(&resolved.scenario.name, config.optimizer.name());
        render::maklink(&figure, Some(&run.smoothed.trajectory), &title, target)?;
    }
    let mut out = String::new();
    if !is_stdout(outputs.json.as_ref()) {
        super::summary::print(&mut out, &report, rrd_path);
        if let Some(r) = &replanned {
            print_replan(&mut out, r, query.is_some());
        }
        for path in settings.figure.iter().flat_map(Target::paths) {
            say!(out, "figure: {}", path.display());
        }
    }
    write_json(outputs.json.as_ref(), &report)?;
    super::outputs::print(&out)?;
    if replanned
        .as_ref()
        .is_some_and(|r| query.is_some() && r.routes.is_empty())
    {
        return Err(Failure::Planning(
            "no path after adding the obstacles: they cut the start off from the goal".into(),
        ));
    }
    match &answer {
        Answer::Run(run, _) if !run.smoothed.certificate.certified => {
            let c = &run.smoothed.certificate;
            Err(Failure::Planning(format!(
                "the trajectory is not certified: {} of {} samples closer than R = {} m to an obstacle (min clearance {:.4} m at ({:.3}, {:.3}))",
                c.violations,
                c.samples,
                c.robot_radius,
                c.min_clearance_m,
                c.worst_point[0],
                c.worst_point[1]
            )))
        }
        Answer::NoPath(_) => Err(plan_failure(PlanError::NoPath { route_ms: 0.0 }, eps)),
        _ => Ok(()),
    }
}

/// A method run's recording name (ε, optimiser and seed first: what tells runs apart) and
/// properties.
fn method_info(
    resolved: &Resolved,
    query: Option<Query>,
    config: &MethodConfig,
    replan: bool,
) -> record::RunInfo {
    let eps = config.epsilon_m();
    let optimizer = config.optimizer.name();
    let name = format!(
        "{}ε={eps} {optimizer} seed{} {} {}",
        if replan { "replan " } else { "" },
        config.seed,
        resolved.scenario.name,
        query_label(resolved, query)
    );
    run_info(name, resolved, query)
        .with("planner", "maklink")
        .with("epsilon_m", eps)
        .with("optimizer", optimizer)
        .with("optimizer_parameters", format!("{:?}", config.optimizer))
        .with("seed", config.seed)
        .with("corridors", config.corridors)
        .with("max_curvature", config.smooth.max_curvature)
}

/// The JSON report of a method run.
#[allow(clippy::too_many_arguments)]
fn report(
    resolved: &Resolved,
    map: &OccupancyMap,
    prepared: &Prepared,
    load_ms: f64,
    query: Option<Query>,
    answer: &Answer,
    config: &MethodConfig,
    replanned: Option<&Replanned>,
    geometry: bool,
) -> PlanReport {
    let mut timing = Timing::method(
        load_ms,
        &prepared.timing,
        match answer {
            Answer::Run(run, _) => Some(&run.timing),
            _ => None,
        },
    );
    let mut report = PlanReport::new(
        &resolved.scenario.name,
        map,
        prepared,
        resolved.epsilon.is_auto(),
        query,
        timing,
        geometry,
    );
    report.seed = config.seed;
    report.add_maklink(&prepared.maklink);
    match answer {
        Answer::Run(run, evaluation) => {
            timing.reference = Some(evaluation.ms + evaluation.exact_ms);
            report.add_run(run, Some(evaluation), &config.smooth);
        }
        Answer::NoPath(route_ms) => {
            timing.route = Some(*route_ms);
            timing.total += route_ms;
            report.add_routes(&[], None);
        }
        Answer::None => {}
    }
    report.timing_ms = timing;
    if let Some(r) = replanned {
        report.add_replan(r);
    }
    report
}

fn print_replan(out: &mut String, r: &Replanned, has_query: bool) {
    let t = &r.timing;
    say!(
        out,
        "replan: {} obstacles added: {} cells and {} lines cancelled, {} cells and {} lines new",
        r.added.len(),
        r.stats.cancelled_cells,
        r.stats.cancelled_lines,
        r.stats.new_cells,
        r.stats.new_lines
    );
    say!(
        out,
        "  local update {:.3} ms vs full rebuild {:.3} ms ({:.0}× faster)",
        t.local_update,
        t.full_rebuild,
        t.full_rebuild / t.local_update.max(1e-9)
    );
    if has_query {
        match r.routes.first() {
            Some(c) => say!(
                out,
                "  new route {:.2} m across {} lines ({:.3} ms)",
                c.length,
                c.lines.len(),
                t.route
            ),
            None => say!(out, "  no route any more"),
        }
    }
}
