//! `gullpath compare`: every planner on one query, in one Rerun recording: each run under its
//! own entity path (`world/planners/{name}`) in its own colour, on the same map, with a
//! blueprint that shows them side by side (design-extensions.md).

use std::fmt::Write as _;
use std::path::PathBuf;

use clap::Args;

use super::{Failure, MapArgs, Resolved, bad};
use crate::baselines::{Limits, Visited, planner};
use crate::bench::{DEFAULT_PLANNERS, PlannerSpec};
use crate::geometry::Point;
use crate::optimize::optimize_corridors;
use crate::pipeline::{PlanError, plan_routes, prepare, smooth_certified};
use crate::record::{self, PlannerRun, Recording};
use crate::smooth::{SmoothParams, Trajectory};

#[derive(Debug, Args)]
pub(super) struct CompareArgs {
    #[command(flatten)]
    map: MapArgs,
    /// Which of the scenario's queries (0-based).
    #[arg(long, default_value_t = 0)]
    query: usize,
    /// Planners, comma-separated, as for `bench`.
    #[arg(long, default_value = DEFAULT_PLANNERS)]
    planners: String,
    /// The recording to write.
    #[arg(long)]
    rrd: PathBuf,
    /// Seed of the randomised planners (iSOA, SOA, RRT, BIT*).
    #[arg(long, default_value_t = super::plan::DEFAULT_SEED)]
    seed: u64,
    /// Homotopy corridors the method optimises.
    #[arg(long, default_value_t = super::plan::DEFAULT_CORRIDORS)]
    corridors: usize,
}

/// One planner's answer.
struct Answer {
    name: String,
    rgb: [u8; 3],
    path: Option<Vec<Point>>,
    visited: Visited,
    length: Option<f64>,
    prepare_ms: f64,
    plan_ms: f64,
    clearance: Option<f64>,
    certified: bool,
    failure: Option<String>,
}

pub(super) fn run(args: &CompareArgs) -> Result<(), Failure> {
    let planners =
        PlannerSpec::parse_list(&args.planners).map_err(|e| bad(format!("--planners: {e}")))?;
    if !(1..=super::plan::MAX_CORRIDORS).contains(&args.corridors) {
        return Err(bad(format!(
            "--corridors must be between 1 and {}, got {}",
            super::plan::MAX_CORRIDORS,
            args.corridors
        )));
    }
    let resolved = Resolved::from_args(&args.map)?;
    let n = resolved.scenario.queries.len();
    let q = resolved.scenario.queries.get(args.query).ok_or_else(|| {
        bad(format!(
            "--query {}: the scenario has {n} queries (0..{n})",
            args.query
        ))
    })?;
    let (start, goal) = (q.start, q.goal);
    let (map, _) = resolved.load_map()?;
    let r = resolved.robot_radius;
    super::plan::check_position(&map, start, r, "start")?;
    super::plan::check_position(&map, goal, r, "goal")?;
    let eps = resolved.epsilon.resolve(r);
    let mut prepared = prepare(&map, eps, r)?;
    let prep_ms = prepared.timing.total;
    let planned =
        plan_routes(&mut prepared, Some((start, goal)), args.corridors).map_err(|e| match e {
            PlanError::Route(e) => bad(format!(
                "{e}; at ε = {eps} m the mDP polygons may cover it: try a smaller --epsilon"
            )),
            other => bad(other.to_string()),
        })?;
    let method_prep_ms = prep_ms + prepared.timing.maklink.unwrap_or(0.0);
    let smooth = SmoothParams::new(SmoothParams::DEFAULT_MAX_CURVATURE);
    let certify = |p: &[Point]| crate::certify::certify(&Trajectory::polyline(p), &map, r);

    let baseline_answer = |name: String, rgb, baseline: crate::baselines::Baseline, cell: f64| {
        let limits = Limits {
            cell,
            ..Limits::default()
        };
        let run = planner::run(baseline, &map, r, (start, goal), args.seed, &limits);
        let cert = run.path.as_deref().map(certify);
        Answer {
            name,
            rgb,
            length: run.path.as_ref().map(|_| run.length),
            clearance: cert.as_ref().map(|c| c.min_clearance_m),
            certified: cert.as_ref().is_some_and(|c| c.certified),
            path: run.path,
            visited: run.visited,
            prepare_ms: run.prepare_ms,
            plan_ms: run.plan_ms,
            failure: run.failure,
        }
    };
    let mut answers = Vec::new();
    for spec in &planners {
        let name = spec.to_string();
        let rgb = record::planner_colour(spec);
        let answer = match *spec {
            PlannerSpec::Method {
                optimizer: m,
                epsilon,
            } => {
                // Its own ε: the model again (timed as its preparation).
                let own;
                let (prepared, planned, method_prep_ms) = match epsilon {
                    Some(e) => {
                        let mut p = prepare(&map, e, r)?;
                        let pl = plan_routes(&mut p, Some((start, goal)), args.corridors)
                            .map_err(|e| bad(e.to_string()))?;
                        let ms = p.timing.total - p.timing.route.unwrap_or(0.0);
                        own = (p, pl);
                        (&own.0, &own.1, ms)
                    }
                    None => (&prepared, &planned, method_prep_ms),
                };
                let optimizer = m.optimizer();
                let t = std::time::Instant::now();
                let o = optimize_corridors(
                    &planned.maklink,
                    &planned.routes,
                    &optimizer,
                    args.seed,
                    false,
                );
                let smoothed = o
                    .best_run()
                    .map(|b| smooth_certified(&prepared.cspace, &map, None, &b.points, &smooth).0);
                let plan_ms =
                    t.elapsed().as_secs_f64() * 1e3 + prepared.timing.route.unwrap_or(0.0);
                // The method's search range: the Maklink lines of its corridors.
                let lines = planned
                    .routes
                    .iter()
                    .flat_map(|c| c.lines.iter())
                    .map(|&i| (planned.maklink.lines[i].a, planned.maklink.lines[i].b))
                    .collect();
                Answer {
                    name,
                    rgb,
                    length: smoothed.as_ref().map(|s| s.trajectory.length()),
                    clearance: smoothed.as_ref().map(|s| s.certificate.min_clearance_m),
                    certified: smoothed.as_ref().is_some_and(|s| s.certificate.certified),
                    path: smoothed.as_ref().map(|s| s.trajectory.sample(0.05)),
                    visited: Visited::Tree(lines),
                    prepare_ms: method_prep_ms,
                    plan_ms,
                    failure: smoothed.is_none().then(|| "no corridor".to_string()),
                }
            }
            PlannerSpec::Grid { baseline, cell } => baseline_answer(name, rgb, baseline, cell),
            PlannerSpec::Sampling(baseline) => baseline_answer(
                name,
                rgb,
                baseline,
                crate::bench::planner_spec::DEFAULT_CELL,
            ),
        };
        answers.push(answer);
    }

    let rec = Recording::create(&args.rrd)?;
    let stream = rec.stream().clone();
    let rec_err = |e: rerun::RecordingStreamError| bad(format!("cannot record: {e}"));
    let names: Vec<&str> = answers.iter().map(|a| a.name.as_str()).collect();
    record::send_compare_blueprint(&stream, &names).map_err(rec_err)?;
    record::log_map(&stream, &map).map_err(rec_err)?;
    record::log_polygons(&stream, &prepared).map_err(rec_err)?;
    record::log_query(&stream, start, goal).map_err(rec_err)?;
    let summary = summary(
        &answers,
        &resolved.scenario.name,
        args.query,
        planned.reference.as_ref().map(|p| p.length),
    );
    for a in &answers {
        record::log_planner_run(
            &stream,
            &PlannerRun {
                name: &a.name,
                rgb: a.rgb,
                path: a.path.as_deref(),
                visited: &a.visited,
                summary: line(a),
            },
        )
        .map_err(rec_err)?;
    }
    stream
        .log_static(
            "summary",
            &rerun::TextDocument::from_markdown(summary.clone()),
        )
        .map_err(rec_err)?;
    drop(stream);
    rec.finish()?;
    print!("{summary}");
    eprintln!("wrote {}", args.rrd.display());
    Ok(())
}

fn line(a: &Answer) -> String {
    match (a.length, &a.failure) {
        (Some(l), _) => format!(
            "{}: {l:.3} m in {:.3} ms (+{:.2} ms preparing), min clearance {:.3} m{}",
            a.name,
            a.plan_ms,
            a.prepare_ms,
            a.clearance.unwrap_or(0.0),
            if a.certified {
                ""
            } else {
                " — NOT certified"
            }
        ),
        (None, f) => format!(
            "{}: no path ({})",
            a.name,
            f.as_deref().unwrap_or("unknown reason")
        ),
    }
}

/// The Markdown table of the comparison.
fn summary(answers: &[Answer], scenario: &str, query: usize, reference: Option<f64>) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "# {scenario}, query {query}\n\nVisibility-graph optimum in the method's configuration space: {}\n\n| planner | length (m) | vs optimum | min clearance (m) | certified | prepare ms | plan ms |\n|---|---|---|---|---|---|---|",
        reference.map_or("–".into(), |r| format!("{r:.3} m"))
    );
    for a in answers {
        let gap = match (a.length, reference) {
            (Some(l), Some(r)) => format!("{:+.2} %", (l / r - 1.0) * 100.0),
            _ => "–".into(),
        };
        let _ = writeln!(
            out,
            "| {} | {} | {gap} | {} | {} | {:.2} | {:.3} |",
            a.name,
            a.length.map_or("no path".into(), |l| format!("{l:.3}")),
            a.clearance.map_or("–".into(), |c| format!("{c:.3}")),
            if a.certified { "yes" } else { "no" },
            a.prepare_ms,
            a.plan_ms
        );
    }
    out
}
