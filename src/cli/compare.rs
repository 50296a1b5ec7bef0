//! `gullpath compare`: every planner on one query, in one Rerun recording: each run under its
//! own entity path (`world/planners/{name}`) in its own colour, on the same map, with a
//! blueprint that shows them side by side (design-extensions.md).

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::PathBuf;

use clap::Args;

use super::outputs::Claims;
use super::query::{check_query, scenario_query};
use super::{Failure, MapArgs, Resolved, bad, output_failed};
use crate::baselines::{Limits, Visited};
use crate::geometry::Point;
use crate::pipeline::{MethodConfig, prepare};
use crate::planner::{CertifyOn, DEFAULT_PLANNERS, Model, ModelRef, PlanOptions, PlannerSpec};
use crate::record::{self, PlannerRun, Recording};

#[derive(Debug, Args)]
pub(super) struct CompareArgs {
    #[command(flatten)]
    map: MapArgs,
    /// Which of the scenario's queries (0-based).
    #[arg(long, default_value_t = 0, allow_negative_numbers = true)]
    query: usize,
    /// Planners, comma-separated, as for `bench`.
    #[arg(long, default_value = DEFAULT_PLANNERS)]
    planners: String,
    /// The recording to write.
    #[arg(long)]
    rrd: PathBuf,
    /// Seed of the randomised planners (iSOA, SOA, RRT, BIT*).
    #[arg(long, default_value_t = MethodConfig::DEFAULT_SEED)]
    seed: u64,
    /// Homotopy corridors the method optimises.
    #[arg(long, default_value_t = MethodConfig::DEFAULT_CORRIDORS)]
    corridors: usize,
}

/// One planner's answer.
struct Answer {
    name: String,
    /// The method's own prepared map, when its ε is not the scenario's.
    own_model: Option<Box<crate::pipeline::Prepared>>,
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
    let rrd = Claims::new(&[&args.map.input])
        .claim(Some(&args.rrd), "--rrd")?
        .ok_or_else(|| bad("--rrd is required"))?;
    let planners =
        PlannerSpec::parse_list(&args.planners).map_err(|e| bad(format!("--planners: {e}")))?;
    let resolved = Resolved::from_args(&args.map)?;
    let mut method = resolved.method_config();
    method.corridors = args.corridors;
    super::method_args::check(&method)?;
    let query = scenario_query(&resolved, args.query)?;
    let (map, _) = resolved.load_map()?;
    let r = resolved.robot_radius;
    check_query(&map, query, r)?;
    let eps = method.epsilon_m();
    let prepared = prepare(&map, eps, r)?;
    let method_prep_ms = prepared.timing.total();
    let reference = crate::pipeline::cspace_optimum(&prepared, query).unwrap_or_else(|spent| {
        use std::io::Write;
        let _ = writeln!(std::io::stderr(), "warning: c-space optimum {spent}");
        None
    });
    let options = PlanOptions {
        method,
        limits: Limits::default(),
    };
    let certify_on = CertifyOn {
        map: &map,
        field: &prepared.field,
    };

    let mut answers = Vec::new();
    for spec in &planners {
        // The method at the scenario's ε shares the prepared map; every other planner prepares
        // its own model (timed as its preparation; a grid's inside the baseline's run).
        let shared = matches!(
            spec,
            PlannerSpec::Method {
                epsilon: None,
                paper: false,
                ..
            }
        );
        let t = std::time::Instant::now();
        let own = if shared {
            None
        } else {
            Some(spec.prepare(&map, &options)?)
        };
        let prepare_ms = match own {
            None => method_prep_ms,
            Some(Model::Method(ref p)) => p.timing.total(),
            Some(_) => t.elapsed().as_secs_f64() * 1e3,
        };
        let model = match &own {
            None => ModelRef::Method(&prepared),
            Some(m) => m.as_ref(),
        };
        let a = spec.answer(model, &map, certify_on, query, args.seed, &options);
        let own_model = match own {
            Some(Model::Method(p)) => Some(p),
            _ => None,
        };
        if let Some(e @ crate::pipeline::PlanError::Route(_)) = a.plan_error {
            return Err(super::plan_failure(
                e,
                spec.method_config(&options).epsilon_m(),
            ));
        }
        answers.push(Answer {
            own_model,
            name: spec.to_string(),
            rgb: crate::palette::planner_colour(spec),
            length: a.length,
            clearance: a.certificate.as_ref().map(|c| c.min_clearance_m),
            certified: a.certificate.as_ref().is_some_and(|c| c.certified),
            path: a.path,
            visited: a.visited,
            prepare_ms,
            plan_ms: a.plan_ms,
            failure: a.failure,
        });
    }

    let rec = Recording::create(&rrd)?;
    let stream = rec.stream().clone();
    let rec_err = |e: rerun::RecordingStreamError| output_failed(&args.rrd, e);
    let planners: Vec<record::ComparePlanner> = answers
        .iter()
        .map(|a| record::ComparePlanner {
            name: &a.name,
            own_cspace: a.own_model.is_some(),
        })
        .collect();
    let names: Vec<&str> = answers.iter().map(|a| a.name.as_str()).collect();
    super::query::run_info(
        format!(
            "compare {} {} q{}",
            names.join(","),
            resolved.scenario.name,
            args.query
        ),
        &resolved,
        Some(query),
    )
    .with("planners", names.join(","))
    .with("epsilon_m", eps)
    .with("seed", args.seed)
    .with("corridors", args.corridors)
    .send(&stream)
    .map_err(rec_err)?;
    record::send_compare_blueprint(&stream, &planners).map_err(rec_err)?;
    record::log_map(&stream, &map).map_err(rec_err)?;
    record::log_polygons(&stream, &prepared).map_err(rec_err)?;
    record::log_query(&stream, query).map_err(rec_err)?;
    let summary = summary(
        &answers,
        &resolved.scenario.name,
        args.query,
        reference.as_ref().map(|p| p.length),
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
                cspace: a.own_model.as_deref().map(|p| &p.cspace),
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
    super::outputs::print(&summary)?;
    let _ = writeln!(std::io::stderr(), "wrote {}", args.rrd.display());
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
