//! `gullpath plan` and the default run.

use std::path::{Path, PathBuf};

use clap::Args;

use super::baseline::PlannerArg;
use super::optimizer_args::OptimizerArgs;
use super::{Failure, MapArgs, Resolved, bad, parse_point};
use crate::baselines::{Baseline, Limits};
use crate::geometry::Point;
use crate::map::{OccupancyMap, Scenario};
use crate::optimize::seagull::SeagullParams;
use crate::optimize::{Optimized, Optimizer, optimize_corridors};
use crate::pipeline::{
    PlanError, Planned, Prepared, ReplanError, Replanned, Smoothed, optimize, plan_routes, prepare,
    replan, smooth_and_certify,
};
use crate::record::{self, Recording};
use crate::render::{self, PlanFigure, Target};
use crate::report::{PlanReport, write_atomic};
use crate::smooth::SmoothParams;

/// Where the default run writes its recording (relative to the working directory).
pub const DEFAULT_RECORDING: &str = "recordings/default.rrd";

#[derive(Debug, Args)]
pub(super) struct PlanArgs {
    #[command(flatten)]
    map: MapArgs,
    /// Which of the scenario's queries to plan (0-based).
    #[arg(long, conflicts_with_all = ["start", "goal"])]
    query: Option<usize>,
    /// Start X,Y in metres (with --goal).
    #[arg(long, requires = "goal", allow_hyphen_values = true)]
    start: Option<String>,
    /// Goal X,Y in metres (with --start).
    #[arg(long, requires = "start", allow_hyphen_values = true)]
    goal: Option<String>,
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
    /// How many best corridors (Yen's k shortest routes) to compute, the Dijkstra route first.
    #[arg(long, default_value_t = DEFAULT_CORRIDORS)]
    corridors: usize,
    #[command(flatten)]
    optimizer: OptimizerArgs,
    /// Curvature bound κ_max of the Bezier trajectory, 1/m.
    #[arg(long, default_value_t = SmoothParams::DEFAULT_MAX_CURVATURE, allow_hyphen_values = true)]
    max_curvature: f64,
    /// Robot heading at the start, radians (0 = +x, counter-clockwise); default: along the path.
    #[arg(long, allow_hyphen_values = true)]
    start_heading: Option<f64>,
    /// Heading at the goal, radians; default: along the path.
    #[arg(long, allow_hyphen_values = true)]
    goal_heading: Option<f64>,
    /// The planner: the paper's method, or a baseline of its Table 3.
    #[arg(long, value_enum, default_value = "maklink")]
    planner: PlannerArg,
    /// Cell side of the grid baselines, m.
    #[arg(long, default_value_t = 1.0, allow_hyphen_values = true)]
    cell: f64,
    /// Most iterations (RRT) or samples (BIT*) of the sampling baselines.
    #[arg(long, default_value_t = 10_000)]
    max_samples: usize,
}

/// What stages 4–6 are asked for.
struct PlanSettings {
    corridors: usize,
    optimizer: Optimizer,
    seed: u64,
    smooth: SmoothParams,
    /// A baseline instead of the paper's method.
    baseline: Option<Baseline>,
    limits: Limits,
    /// `--figure`: where the main figure goes.
    figure: Option<Target>,
}

impl PlanSettings {
    fn defaults() -> Self {
        Self {
            corridors: DEFAULT_CORRIDORS,
            optimizer: Optimizer::Isoa(SeagullParams::isoa()),
            seed: DEFAULT_SEED,
            smooth: SmoothParams::new(SmoothParams::DEFAULT_MAX_CURVATURE),
            baseline: None,
            limits: Limits::default(),
            figure: None,
        }
    }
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

/// Most corridors one run may ask for (Yen's algorithm is polynomial in k, but not cheap).
pub const MAX_CORRIDORS: usize = 100;

/// Corridors optimised by default: the Dijkstra route and three alternatives. Measured with
/// `examples/corridor_count.rs`: on the generated maps' 15 queries the best of the first
/// 1 / 2 / 4 corridors is within 19.1 / 1.4 / 0.0 % of the visibility-graph optimum.
pub const DEFAULT_CORRIDORS: usize = 4;

/// The seed of the default run.
pub const DEFAULT_SEED: u64 = 1;

/// The default run: the built-in scenario, recorded to `recordings/default.rrd`.
pub(super) fn run_default() -> Result<(), Failure> {
    let resolved = Resolved::new(Scenario::builtin(), None)?;
    let query = resolved.scenario.queries.first().map(|q| (q.start, q.goal));
    execute(
        &resolved,
        query,
        &PlanSettings::defaults(),
        Some(Path::new(DEFAULT_RECORDING)),
        None,
        None,
    )
}

pub(super) fn run(args: &PlanArgs) -> Result<(), Failure> {
    run_with(args, None)
}

pub(super) fn run_replan(args: &ReplanArgs) -> Result<(), Failure> {
    let mut added = Resolved::from_args(&args.plan.map)?
        .scenario
        .added_obstacles;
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
        added.push(ring);
    }
    if added.is_empty() {
        return Err(bad(
            "replan needs obstacles to add: [[added_obstacle]] in the scenario or --add-obstacle",
        ));
    }
    run_with(&args.plan, Some(added))
}

fn run_with(args: &PlanArgs, added: Option<Vec<Vec<Point>>>) -> Result<(), Failure> {
    let resolved = Resolved::from_args(&args.map)?;
    let query = select_query(
        &resolved,
        args.start.as_deref(),
        args.goal.as_deref(),
        args.query,
    )?;
    let figure = args
        .figure
        .as_deref()
        .map(Target::file)
        .transpose()
        .map_err(|e| bad(format!("--figure {e}")))?;
    if !(1..=MAX_CORRIDORS).contains(&args.corridors) {
        return Err(bad(format!(
            "--corridors must be between 1 and {MAX_CORRIDORS}, got {}",
            args.corridors
        )));
    }
    let optimizer = args.optimizer.resolve()?;
    if !(args.max_curvature.is_finite() && args.max_curvature > 0.0 && args.max_curvature <= 1e6) {
        return Err(bad(format!(
            "--max-curvature must be a number in (0, 1e6] (1/m), got {}",
            args.max_curvature
        )));
    }
    for (flag, v) in [
        ("--start-heading", args.start_heading),
        ("--goal-heading", args.goal_heading),
    ] {
        if v.is_some_and(|a| !a.is_finite()) {
            return Err(bad(format!("{flag} must be a finite angle in radians")));
        }
    }
    let mut smooth = SmoothParams::new(args.max_curvature);
    smooth.start_heading = args.start_heading;
    smooth.goal_heading = args.goal_heading;
    if !(args.cell.is_finite() && args.cell >= 0.01 && args.cell <= 100.0) {
        return Err(bad(format!(
            "--cell must be a cell side in [0.01, 100] m, got {}",
            args.cell
        )));
    }
    if !(1..=1_000_000).contains(&args.max_samples) {
        return Err(bad(format!(
            "--max-samples must be between 1 and 1000000, got {}",
            args.max_samples
        )));
    }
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
        corridors: args.corridors,
        optimizer,
        seed: args.optimizer.seed,
        smooth,
        baseline,
        limits: {
            let mut l = Limits {
                cell: args.cell,
                ..Limits::default()
            };
            l.rrt.max_iterations = args.max_samples;
            l.bitstar.max_samples = args.max_samples;
            l
        },
        figure,
    };
    execute(
        &resolved,
        query,
        &settings,
        args.rrd.as_deref(),
        args.json.as_deref(),
        added,
    )
}

/// The query to plan: `--start`/`--goal`, else the scenario's query `index`, else its first
/// (`None` when it has none).
pub(super) fn select_query(
    resolved: &Resolved,
    start: Option<&str>,
    goal: Option<&str>,
    index: Option<usize>,
) -> Result<Option<(Point, Point)>, Failure> {
    Ok(match (start, goal, index) {
        (Some(s), Some(g), _) => Some((
            parse_point(s).map_err(|e| bad(format!("--start: {e}")))?,
            parse_point(g).map_err(|e| bad(format!("--goal: {e}")))?,
        )),
        (_, _, Some(i)) => {
            let n = resolved.scenario.queries.len();
            let q = resolved.scenario.queries.get(i).ok_or_else(|| {
                bad(format!(
                    "--query {i}: the scenario has {n} queries (0..{n})"
                ))
            })?;
            Some((q.start, q.goal))
        }
        _ => resolved.scenario.queries.first().map(|q| (q.start, q.goal)),
    })
}

/// Checks that `p` is a valid robot position: inside the map and ≥ R from every obstacle.
pub(super) fn check_position(
    map: &OccupancyMap,
    p: Point,
    r: f64,
    what: &str,
) -> Result<(), Failure> {
    let b = map.bounds();
    if !b.contains(p) {
        return Err(bad(format!(
            "{what} ({}, {}) is outside the map [{}, {}] × [{}, {}] m",
            p.x, p.y, b.min.x, b.max.x, b.min.y, b.max.y
        )));
    }
    let clearance = map.clearance(p, r.max(map.resolution()));
    if clearance == 0.0 || clearance < r {
        return Err(bad(format!(
            "{what} ({}, {}) is inside an obstacle or the wall for robot radius {r} m (clearance {clearance:.3} m)",
            p.x, p.y
        )));
    }
    Ok(())
}

fn execute(
    resolved: &Resolved,
    query: Option<(Point, Point)>,
    settings: &PlanSettings,
    rrd: Option<&Path>,
    json: Option<&Path>,
    added: Option<Vec<Vec<Point>>>,
) -> Result<(), Failure> {
    let (map, load_ms) = resolved.load_map()?;
    let r = resolved.robot_radius;
    if let Some((s, g)) = query {
        check_position(&map, s, r, "start")?;
        check_position(&map, g, r, "goal")?;
    }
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
            (settings.seed, &settings.limits),
            added.as_deref(),
            rrd,
            json,
        );
    }
    let eps = resolved.epsilon.resolve(r);
    let mut prepared = prepare(&map, eps, r)?;
    prepared.timing.load = load_ms;
    prepared.timing.total += load_ms;
    let PlanSettings {
        corridors,
        optimizer,
        seed,
        smooth,
        ..
    } = settings;
    let (corridors, seed) = (*corridors, *seed);
    let planned = plan_routes(&mut prepared, query, corridors).map_err(|e| match e {
        PlanError::Route(e) => bad(format!(
            "{e}; at ε = {eps} m the mDP polygons may cover it: try a smaller --epsilon"
        )),
        other => bad(other.to_string()),
    })?;
    let optimized =
        (!planned.routes.is_empty()).then(|| optimize(&mut prepared, &planned, optimizer, seed));
    let smoothed = optimized
        .as_ref()
        .and_then(|o| o.best_run())
        .map(|b| smooth_and_certify(&mut prepared, &map, &b.points, smooth));

    let replanned = match &added {
        Some(added) => Some(
            replan(&prepared, &planned, map.bounds(), added, corridors).map_err(|e| match e {
                ReplanError::Plan(PlanError::Route(e)) => {
                    bad(format!("after adding the obstacles, {e}"))
                }
                other => bad(other.to_string()),
            })?,
        ),
        None => None,
    };
    let mut report = PlanReport::new(
        &resolved.scenario.name,
        &map,
        &prepared,
        resolved.epsilon.is_auto(),
        query,
        Some(&planned),
    );
    report.seed = seed;
    if let Some(o) = &optimized {
        report.add_optimized(o);
    }
    if let Some(sm) = &smoothed {
        report.add_trajectory(sm, smooth);
    }
    if let Some(r) = &replanned {
        report.add_replan(r);
    }
    if let Some(path) = json {
        let text = serde_json::to_vec_pretty(&report)?;
        write_atomic(path, &text)
            .map_err(|e| bad(format!("cannot write {}: {e}", path.display())))?;
    }
    if let Some(path) = rrd {
        // The same run again, keeping its history (same seed, same result; untimed).
        let history = optimized.as_ref().map(|o| {
            optimize_corridors(&planned.maklink, &planned.routes, &o.optimizer, seed, true)
        });
        // For comparison in the same recording: the other seagull optimiser, with its default
        // parameters and the same seed, on the winning corridor.
        let comparison = optimized.as_ref().and_then(|o| {
            let other = match o.optimizer {
                Optimizer::Isoa(_) => Optimizer::Soa(SeagullParams::soa()),
                Optimizer::Soa(_) => Optimizer::Isoa(SeagullParams::isoa()),
                Optimizer::Exact => return None,
            };
            let k = o.best_run()?.corridor;
            let run = optimize_corridors(
                &planned.maklink,
                &planned.routes[k..=k],
                &other,
                seed,
                false,
            );
            Some((other.name(), run))
        });
        record_plan(
            path,
            &map,
            &prepared,
            &planned,
            (history.as_ref(), comparison.as_ref()),
            smoothed.as_ref().map(|sm| (sm, smooth.max_curvature)),
            replanned.as_ref(),
        )?;
    }
    if let Some(target) = &settings.figure {
        let figure = PlanFigure {
            map: &map,
            prepared: &prepared,
            planned: &planned,
            optimized: optimized.as_ref(),
        };
        let title = super::render::main_title(&resolved.scenario.name, settings.optimizer.name());
        render::maklink(
            &figure,
            smoothed.as_ref().map(|s| &s.trajectory),
            &title,
            target,
        )
        .map_err(|e| bad(e.to_string()))?;
    }
    if json.is_none_or(|p| p.as_os_str() != "-") {
        print_summary(
            &resolved.scenario.name,
            &map,
            &prepared,
            &planned,
            optimized.as_ref(),
            smoothed.as_ref(),
            rrd,
        );
        if let Some(r) = &replanned {
            print_replan(r, query.is_some());
        }
        for path in settings.figure.iter().flat_map(Target::paths) {
            println!("figure: {}", path.display());
        }
    }
    let replan_lost = replanned
        .as_ref()
        .is_some_and(|r| query.is_some() && r.routes.is_empty());
    if replan_lost {
        return Err(Failure::Planning(
            "no path after adding the obstacles: they cut the start off from the goal".into(),
        ));
    }
    if let Some(sm) = smoothed.as_ref().filter(|sm| !sm.certificate.certified) {
        let c = &sm.certificate;
        return Err(Failure::Planning(format!(
            "the trajectory is not certified: {} of {} samples closer than R = {} m to an obstacle (min clearance {:.4} m at ({:.3}, {:.3}))",
            c.violations,
            c.samples,
            c.robot_radius,
            c.min_clearance_m,
            c.worst_point[0],
            c.worst_point[1]
        )));
    }
    if query.is_some() && planned.routes.is_empty() {
        return Err(Failure::Planning(
            "no path: the start and goal are in different components of the free space".into(),
        ));
    }
    Ok(())
}

fn record_plan(
    path: &Path,
    map: &OccupancyMap,
    prepared: &Prepared,
    planned: &Planned,
    (optimized, comparison): (Option<&Optimized>, Option<&(&str, Optimized)>),
    smoothed: Option<(&Smoothed, f64)>,
    replanned: Option<&Replanned>,
) -> Result<(), Failure> {
    let rec = Recording::create(path)?;
    let write = |rec: &rerun::RecordingStream| -> rerun::RecordingStreamResult<()> {
        record::start_plan(rec)?;
        record::log_prepared(rec, map, prepared)?;
        if let Some((s, g)) = planned.query {
            record::log_query(rec, s, g)?;
        }
        record::log_planned(rec, prepared, planned)?;
        if let Some(o) = optimized {
            record::log_optimized(rec, o, prepared.timing.optimize.unwrap_or(0.0))?;
        }
        if let Some((name, run)) = comparison {
            record::log_comparison(rec, name, run)?;
        }
        if let Some((sm, kappa)) = smoothed {
            let t = &prepared.timing;
            record::log_trajectory(
                rec,
                sm,
                kappa,
                (t.smooth.unwrap_or(0.0), t.certify.unwrap_or(0.0)),
            )?;
        }
        if let Some(r) = replanned {
            record::log_replanned(rec, r)?;
        }
        Ok(())
    };
    write(rec.stream()).map_err(|e| bad(format!("cannot record to {}: {e}", path.display())))?;
    rec.finish()?;
    Ok(())
}

fn print_summary(
    name: &str,
    map: &OccupancyMap,
    p: &Prepared,
    planned: &Planned,
    optimized: Option<&Optimized>,
    smoothed: Option<&Smoothed>,
    rrd: Option<&Path>,
) {
    let query = planned.query;
    let (mdp, ratio) = crate::approx::totals(&p.approx);
    let dp: usize = p.approx.iter().map(|a| a.dp_vertices()).sum();
    let points: usize = p.obstacles.iter().map(|o| o.contour_points()).sum();
    let t = &p.timing;
    println!(
        "gullpath {} — scenario '{name}': {}×{} px, {:.1} × {:.1} m at {} m/px",
        env!("CARGO_PKG_VERSION"),
        map.width(),
        map.height(),
        map.width_m(),
        map.height_m(),
        map.resolution()
    );
    if let Some((s, g)) = query {
        println!("query: start ({}, {}) → goal ({}, {})", s.x, s.y, g.x, g.y);
    }
    println!(
        "robot radius {} m, ε = {} m{}",
        p.cspace.robot_radius,
        p.epsilon,
        if (p.epsilon - 2.0 * p.cspace.robot_radius).abs() < 1e-12 {
            " (robot diameter)"
        } else {
            ""
        }
    );
    println!("{:<12} {:>10} {:>12}", "stage", "time (ms)", "result");
    println!(
        "{:<12} {:>10.2} {:>12}",
        "load",
        t.load,
        format!("{} px", map.occupied_count())
    );
    println!(
        "{:<12} {:>10.2} {:>12}",
        "contours",
        t.contours,
        format!("{} obst.", p.obstacles.len())
    );
    println!("{:<12} {:>10} {:>12}", "", "", format!("{points} points"));
    println!(
        "{:<12} {:>10.2} {:>12}",
        "approx",
        t.approx,
        format!("{mdp} vert.")
    );
    println!("{:<12} {:>10} {:>12}", "", "", format!("DP {dp} vert."));
    println!(
        "{:<12} {:>10} {:>12}",
        "",
        "",
        format!("+{:.1} % area", ratio * 100.0)
    );
    println!(
        "{:<12} {:>10.2} {:>12}",
        "inflate",
        t.inflate,
        format!("{} c-obst.", p.cspace.obstacles.len())
    );
    let m = &planned.maklink;
    println!(
        "{:<12} {:>10.2} {:>12}",
        "maklink",
        t.maklink.unwrap_or(0.0),
        format!("{} lines", m.lines.len())
    );
    println!(
        "{:<12} {:>10} {:>12}",
        "",
        "",
        format!("{} cells", m.cells.len())
    );
    if query.is_some() {
        let result = match planned.routes.first() {
            Some(c) => format!("{:.2} m", c.length),
            None => "no path".to_string(),
        };
        println!(
            "{:<12} {:>10.2} {:>12}",
            "route",
            t.route.unwrap_or(0.0),
            result
        );
        for (k, c) in planned.routes.iter().enumerate().skip(1) {
            println!(
                "{:<12} {:>10} {:>12}",
                format!("  corridor {k}"),
                "",
                format!("{:.2} m", c.length)
            );
        }
    }
    if let Some(best) = optimized.and_then(|o| o.best_run().map(|b| (o, b))) {
        let (o, b) = best;
        println!(
            "{:<12} {:>10.2} {:>12}",
            "optimize",
            t.optimize.unwrap_or(0.0),
            format!("{:.2} m", b.length)
        );
        println!(
            "{:<12} {:>10} {:>12}",
            "",
            "",
            format!("{} corridor {}", o.optimizer.name(), b.corridor)
        );
        println!(
            "{:<12} {:>10} {:>12}",
            "",
            "",
            format!(
                "+{:.3} % vs exact",
                (b.length / b.corridor_optimum - 1.0) * 100.0
            )
        );
    }
    if let Some(sm) = smoothed {
        let tr = &sm.trajectory;
        let c = &sm.certificate;
        println!(
            "{:<12} {:>10.2} {:>12}",
            "smooth",
            t.smooth.unwrap_or(0.0),
            format!("{:.2} m", tr.length())
        );
        println!(
            "{:<12} {:>10} {:>12}",
            "",
            "",
            format!("{} pieces", tr.pieces.len())
        );
        println!(
            "{:<12} {:>10} {:>12}",
            "",
            "",
            format!("κ ≤ {:.3} /m", tr.max_curvature())
        );
        println!(
            "{:<12} {:>10} {:>12}",
            "",
            "",
            format!("{} straight", tr.fallbacks().len())
        );
        println!(
            "{:<12} {:>10.2} {:>12}",
            "certify",
            t.certify.unwrap_or(0.0),
            if c.certified { "ok" } else { "FAILED" }
        );
    }
    println!("{:<12} {:>10.2}", "total", t.total);
    if let Some(r) = &planned.reference {
        println!(
            "{:<12} {:>10.2} {:>12}   (exact reference, not part of the method; not in total)",
            "reference",
            t.reference.unwrap_or(0.0),
            format!("{:.2} m", r.length)
        );
    }
    if let (Some(c), Some(b)) = (planned.routes.first(), optimized.and_then(|o| o.best_run())) {
        let gap = |l: f64| {
            planned.reference.as_ref().map_or(String::new(), |r| {
                format!(" ({:+.2} %)", (l / r.length - 1.0) * 100.0)
            })
        };
        println!("lengths vs the visibility-graph optimum:");
        println!("  route       {:>9.3} m{}", c.length, gap(c.length));
        println!("  optimized   {:>9.3} m{}", b.length, gap(b.length));
        if let Some(sm) = smoothed {
            let l = sm.trajectory.length();
            println!("  trajectory  {:>9.3} m{}", l, gap(l));
            let cert = &sm.certificate;
            println!(
                "clearance: min {:.4} m for R = {} m over {} samples ≤ {:.3} m apart — {}",
                cert.min_clearance_m,
                cert.robot_radius,
                cert.samples,
                cert.spacing_m,
                if cert.certified {
                    "certified"
                } else {
                    "NOT certified"
                }
            );
        }
    }
    if let Some(path) = rrd {
        println!(
            "recording: {} (open with `rerun {}`)",
            path.display(),
            path.display()
        );
    }
}

fn print_replan(r: &Replanned, has_query: bool) {
    let t = &r.timing;
    println!(
        "replan: {} obstacles added: {} cells and {} lines cancelled, {} cells and {} lines new",
        r.added.len(),
        r.stats.cancelled_cells,
        r.stats.cancelled_lines,
        r.stats.new_cells,
        r.stats.new_lines
    );
    println!(
        "  local update {:.3} ms vs full rebuild {:.3} ms ({:.0}× faster)",
        t.local_update,
        t.full_rebuild,
        t.full_rebuild / t.local_update.max(1e-9)
    );
    if has_query {
        match r.routes.first() {
            Some(c) => println!(
                "  new route {:.2} m across {} lines ({:.3} ms)",
                c.length,
                c.lines.len(),
                t.route
            ),
            None => println!("  no route any more"),
        }
    }
}
