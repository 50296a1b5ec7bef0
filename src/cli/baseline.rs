//! `gullpath plan --planner astar|bidir-astar|dstar-lite|bfs|rrt|bitstar`: a baseline of the
//! paper's Table 3 on the same map and query, with the same certification of its path, the
//! visibility-graph reference, JSON and recording.

use std::path::Path;
use std::time::Instant;

use clap::ValueEnum;

use super::method_args::{ReferenceArg, evaluate, exact_reference};
use super::outputs::is_stdout;
use super::outputs::{Outputs, write_json};
use super::{Failure, Resolved, bad, output_failed};
use crate::baselines::{Baseline, BaselineRun, Limits, planner};
use crate::geometry::Point;
use crate::map::{OccupancyMap, Query};
use crate::output::OutputTarget;
use crate::pipeline::{Smoothed, Timing, prepare};
use crate::planner::{CertifyOn, PlanOptions, PlannerSpec};
use crate::record::{self, Recording};
use crate::report::PlanReport;
use crate::smooth::Trajectory;

/// `--planner`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(super) enum PlannerArg {
    /// The paper's method: Maklink corridors, iSOA, Bezier trajectory.
    Maklink,
    Astar,
    BidirAstar,
    DstarLite,
    Bfs,
    Rrt,
    Bitstar,
}

impl PlannerArg {
    pub(super) fn baseline(self) -> Option<Baseline> {
        Some(match self {
            PlannerArg::Maklink => return None,
            PlannerArg::Astar => Baseline::Astar,
            PlannerArg::BidirAstar => Baseline::BidirAstar,
            PlannerArg::DstarLite => Baseline::DstarLite,
            PlannerArg::Bfs => Baseline::Bfs,
            PlannerArg::Rrt => Baseline::Rrt,
            PlannerArg::Bitstar => Baseline::Bitstar,
        })
    }
}

/// The baselines' limits from `--cell` and `--max-samples`.
pub(super) fn sampling_limits(cell: f64, max_samples: usize) -> Result<Limits, Failure> {
    if !(1..=MAX_SAMPLES).contains(&max_samples) {
        return Err(bad(format!(
            "--max-samples must be between 1 and {MAX_SAMPLES}, got {max_samples}"
        )));
    }
    let mut l = Limits {
        cell,
        ..Limits::default()
    };
    l.rrt.max_iterations = max_samples;
    l.bitstar.max_samples = max_samples;
    Ok(l)
}

/// Most samples (BIT*) or iterations (RRT) one run may ask for, in `plan` and `bench` alike.
pub(super) const MAX_SAMPLES: usize = 1_000_000;

/// The planner interface's spec of `baseline` on `cell`-metre cells.
pub(super) fn spec(baseline: Baseline, cell: f64) -> PlannerSpec {
    if baseline.on_grid() {
        PlannerSpec::Grid { baseline, cell }
    } else {
        PlannerSpec::Sampling(baseline)
    }
}

/// Runs `baseline` for `query` and writes the outputs like `plan` does.
#[allow(clippy::too_many_arguments)]
pub(super) fn execute(
    resolved: &Resolved,
    map: &OccupancyMap,
    load_ms: f64,
    query: Query,
    baseline: Baseline,
    (seed, limits): (u64, &Limits),
    added: Option<&[Vec<Point>]>,
    outputs: &Outputs,
    which: ReferenceArg,
) -> Result<(), Failure> {
    let r = resolved.robot_radius;
    // The configuration space is built for the c-space reference (and the distance field of
    // the certifier) only.
    let method = resolved.method_config();
    let prepared = prepare(map, method.epsilon_m(), r)?;
    let (exact, exact_build_ms) = exact_reference(which, &prepared, map, r);
    let evaluation = evaluate(which, &prepared, exact.as_ref(), query, &[]);
    let spec = spec(baseline, limits.cell);
    let options = PlanOptions {
        method,
        limits: *limits,
    };
    let t = Instant::now();
    let model = spec.prepare(map, &options)?;
    let prepare_ms = t.elapsed().as_secs_f64() * 1e3;
    let certify_on = CertifyOn {
        map,
        field: &prepared.field,
    };
    let answer = spec.answer(model.as_ref(), map, certify_on, query, seed, &options);
    let Some(mut run) = answer.baseline else {
        return Err(Failure::Planning(format!(
            "{} did not run",
            baseline.name()
        )));
    };
    run.prepare_ms = prepare_ms;
    let checked = run
        .path
        .as_ref()
        .zip(answer.certificate)
        .map(|(p, certificate)| Smoothed {
            trajectory: Trajectory::polyline(p),
            certificate,
        });
    let p = prepared.timing;
    let timing = Timing {
        load: load_ms,
        contours: p.contours,
        approx: p.approx,
        inflate: p.inflate,
        prepare: Some(run.prepare_ms),
        plan: Some(run.plan_ms),
        certify: Some(answer.certify_ms),
        reference: Some(
            p.contours
                + p.approx
                + p.inflate
                + evaluation.ms
                + exact_build_ms
                + evaluation.exact_ms,
        ),
        total: load_ms + run.prepare_ms + run.plan_ms,
        ..Timing::default()
    };
    let mut report = PlanReport::new(
        &resolved.scenario.name,
        map,
        &prepared,
        resolved.epsilon.is_auto(),
        Some(query),
        timing,
        outputs.json.is_some(),
    );
    report.seed = seed;
    report.add_baseline(&run, checked.as_ref(), &evaluation);
    // `replan --planner dstar-lite`: the obstacles appear after the first plan; D* Lite
    // repairs its search, timed against planning again from scratch.
    let replanned = match added {
        Some(rings) if baseline == Baseline::DstarLite => {
            let polys: Vec<crate::geometry::Polygon> = rings
                .iter()
                .map(|ring| crate::geometry::Polygon::new(ring.clone(), vec![]))
                .collect();
            let d = planner::dstar_replan(map, r, query, &polys, limits)
                .ok_or_else(|| bad("the start or goal cell is blocked on the grid"))?;
            let certified = d
                .replanned
                .path
                .as_ref()
                .map(|p| crate::pipeline::certify_polyline(p, map, &prepared.field, r));
            report.add_dstar_replan(&d, polys.len(), certified.as_ref());
            Some((d, certified, polys))
        }
        _ => None,
    };
    let rrd = outputs.rrd.as_ref().map(OutputTarget::path);
    if let Some(target) = &outputs.rrd {
        let path = target.path();
        let rec = Recording::create(target)?;
        let write = |rec: &rerun::RecordingStream| -> rerun::RecordingStreamResult<()> {
            let name = format!(
                "{spec} {}seed{seed} {} {}",
                if replanned.is_some() { "replan " } else { "" },
                resolved.scenario.name,
                super::query::query_label(resolved, Some(query))
            );
            super::query::run_info(name, resolved, Some(query))
                .with("planner", spec)
                .with("epsilon_m", prepared.epsilon)
                .with("seed", seed)
                .send(rec)?;
            record::PlanRecorder::new(rec).start(
                map,
                &prepared,
                load_ms,
                Some(query),
                record::Kind::Baseline(baseline.name()),
            )?;
            record::log_baseline(rec, &run)?;
            if let Some((d, _, polys)) = &replanned {
                record::log_baseline_replan(rec, d, polys)?;
            }
            Ok(())
        };
        write(rec.stream()).map_err(|e| output_failed(path, e))?;
        rec.finish()?;
    }
    let mut out = String::new();
    let to_stdout = is_stdout(outputs.json.as_ref());
    if let Some((d, _, _)) = &replanned
        && !to_stdout
    {
        say!(
            out,
            "replan: {} cells blocked; D* Lite repair {:.3} ms ({} expansions) against A* {:.3} ms and D* Lite {:.3} ms from scratch; new path {}",
            d.blocked_cells,
            d.replan_ms,
            d.replanned.work,
            d.astar_scratch_ms,
            d.dstar_scratch_ms,
            d.replanned
                .path
                .as_ref()
                .map_or("none".to_string(), |_| format!(
                    "{:.3} m",
                    d.replanned.length
                ))
        );
    }
    if !to_stdout {
        print_summary(
            &mut out,
            &resolved.scenario.name,
            &report,
            &run,
            checked.as_ref(),
            rrd,
        );
    }
    write_json(outputs.json.as_ref(), &report)?;
    super::outputs::print(&out)?;
    if let Some((d, certified, _)) = &replanned {
        if d.replanned.path.is_none() {
            return Err(Failure::Planning(
                "no path after adding the obstacles".into(),
            ));
        }
        if certified.as_ref().is_some_and(|c| !c.certified) {
            return Err(Failure::Planning(
                "D* Lite's repaired path is not collision-free".into(),
            ));
        }
    }
    if let Some(f) = &run.failure {
        return Err(Failure::Planning(format!("{}: {f}", baseline.name())));
    }
    if let Some(sm) = checked.as_ref().filter(|sm| !sm.certificate.certified) {
        return Err(Failure::Planning(format!(
            "{}'s path is not collision-free: min clearance {:.4} m < R = {} m",
            baseline.name(),
            sm.certificate.min_clearance_m,
            r
        )));
    }
    Ok(())
}

fn print_summary(
    out: &mut String,
    name: &str,
    report: &PlanReport,
    run: &BaselineRun,
    checked: Option<&Smoothed>,
    rrd: Option<&Path>,
) {
    let t = &report.timing_ms;
    say!(
        out,
        "gullpath {} — scenario '{name}', planner {}",
        env!("CARGO_PKG_VERSION"),
        run.baseline.name()
    );
    say!(out, "{:<12} {:>10} {:>14}", "stage", "time (ms)", "result");
    say!(out, "{:<12} {:>10.2}", "load", t.load);
    let work = if run.baseline.on_grid() {
        "expansions"
    } else {
        "samples"
    };
    say!(
        out,
        "{:<12} {:>10.2} {:>14}",
        "prepare",
        run.prepare_ms,
        if run.baseline.on_grid() { "grid" } else { "-" }
    );
    say!(
        out,
        "{:<12} {:>10.2} {:>14}",
        "plan",
        run.plan_ms,
        format!("{} {work}", run.work)
    );
    match (&run.path, checked) {
        (Some(_), Some(sm)) => {
            super::summary::print_reference(out, report);
            super::summary::print_lengths(out, report, std::iter::once(("path", run.length)));
            super::summary::print_clearance(out, &sm.certificate);
        }
        _ => say!(out, "no path: {}", run.failure.as_deref().unwrap_or("")),
    }
    say!(
        out,
        "{:<12} {:>10.2}   (load + prepare + plan)",
        "total",
        t.total
    );
    if let Some(path) = rrd {
        super::summary::print_recording(out, path);
    }
}
