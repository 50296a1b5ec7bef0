//! `gullpath plan --planner astar|bidir-astar|dstar-lite|bfs|rrt|bitstar`: a baseline of the
//! paper's Table 3 on the same map and query, with the same certification of its path, the
//! visibility-graph reference, JSON and recording.

use std::path::Path;
use std::time::Instant;

use clap::ValueEnum;

use super::{Failure, Resolved, bad};
use crate::baselines::{Baseline, BaselineRun, Limits, VisibilityGraph, planner};
use crate::geometry::Point;
use crate::map::OccupancyMap;
use crate::pipeline::{Prepared, Smoothed, Timing, prepare};
use crate::record::{self, Recording};
use crate::report::{PlanReport, write_atomic};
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

/// Runs `baseline` for `query` and writes the outputs like `plan` does.
#[allow(clippy::too_many_arguments)]
pub(super) fn execute(
    resolved: &Resolved,
    map: &OccupancyMap,
    load_ms: f64,
    query: (Point, Point),
    baseline: Baseline,
    (seed, limits): (u64, &Limits),
    added: Option<&[Vec<Point>]>,
    rrd: Option<&Path>,
    json: Option<&Path>,
) -> Result<(), Failure> {
    let r = resolved.robot_radius;
    // The configuration space is built for the reference (the exact optimum) only.
    let mut prepared = prepare(map, resolved.epsilon.resolve(r), r)?;
    let t = Instant::now();
    let reference = VisibilityGraph::new(&prepared.cspace.free, &prepared.cspace.workspace)
        .shortest_path(query.0, query.1);
    let reference_ms = t.elapsed().as_secs_f64() * 1e3;
    let run = planner::run(baseline, map, r, query, seed, limits);
    let t = Instant::now();
    let checked = run.path.as_ref().map(|p| {
        let trajectory = Trajectory::polyline(p);
        let certificate = crate::certify::certify(&trajectory, map, r);
        Smoothed {
            trajectory,
            certificate,
        }
    });
    let certify_ms = t.elapsed().as_secs_f64() * 1e3;
    let c = prepared.timing;
    prepared.timing = Timing {
        load: load_ms,
        prepare: Some(run.prepare_ms),
        plan: Some(run.plan_ms),
        certify: Some(certify_ms),
        reference: Some(c.contours + c.approx + c.inflate + reference_ms),
        total: load_ms + run.prepare_ms + run.plan_ms,
        ..c
    };
    let mut report = PlanReport::new(
        &resolved.scenario.name,
        map,
        &prepared,
        resolved.epsilon.is_auto(),
        Some(query),
        None,
    );
    report.seed = seed;
    report.add_baseline(&run, checked.as_ref(), reference.as_ref());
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
            let certified = d.replanned.path.as_ref().map(|p| {
                let t = Trajectory::polyline(p);
                crate::certify::certify(&t, map, r)
            });
            report.add_dstar_replan(&d, polys.len(), certified.as_ref());
            Some((d, certified, polys))
        }
        _ => None,
    };
    if let Some(path) = json {
        let text = serde_json::to_vec_pretty(&report)?;
        write_atomic(path, &text)
            .map_err(|e| bad(format!("cannot write {}: {e}", path.display())))?;
    }
    if let Some(path) = rrd {
        let rec = Recording::create(path)?;
        let write = |rec: &rerun::RecordingStream| -> rerun::RecordingStreamResult<()> {
            record::start_plan(rec)?;
            record::log_prepared(rec, map, &prepared)?;
            record::log_query(rec, query.0, query.1)?;
            record::log_baseline(rec, &run)?;
            if let Some((d, _, polys)) = &replanned {
                record::log_baseline_replan(rec, d, polys)?;
            }
            Ok(())
        };
        write(rec.stream())
            .map_err(|e| bad(format!("cannot record to {}: {e}", path.display())))?;
        rec.finish()?;
    }
    if let Some((d, _, _)) = &replanned
        && json.is_none_or(|p| p.as_os_str() != "-")
    {
        println!(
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
    if json.is_none_or(|p| p.as_os_str() != "-") {
        print_summary(
            &resolved.scenario.name,
            &prepared,
            &run,
            checked.as_ref(),
            reference.as_ref().map(|r| r.length),
            rrd,
        );
    }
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
    name: &str,
    p: &Prepared,
    run: &BaselineRun,
    checked: Option<&Smoothed>,
    reference: Option<f64>,
    rrd: Option<&Path>,
) {
    let t = &p.timing;
    println!(
        "gullpath {} — scenario '{name}', planner {}",
        env!("CARGO_PKG_VERSION"),
        run.baseline.name()
    );
    println!("{:<12} {:>10} {:>14}", "stage", "time (ms)", "result");
    println!("{:<12} {:>10.2}", "load", t.load);
    let work = if run.baseline.on_grid() {
        "expansions"
    } else {
        "samples"
    };
    println!(
        "{:<12} {:>10.2} {:>14}",
        "prepare",
        run.prepare_ms,
        if run.baseline.on_grid() { "grid" } else { "-" }
    );
    println!(
        "{:<12} {:>10.2} {:>14}",
        "plan",
        run.plan_ms,
        format!("{} {work}", run.work)
    );
    match (&run.path, checked) {
        (Some(_), Some(sm)) => {
            let gap = reference.map_or(String::new(), |r| {
                format!(
                    " ({:+.2} % vs the visibility optimum {r:.3} m)",
                    (run.length / r - 1.0) * 100.0
                )
            });
            println!("path: {:.3} m{gap}", run.length);
            println!(
                "clearance: min {:.4} m for R = {} m — {}",
                sm.certificate.min_clearance_m,
                sm.certificate.robot_radius,
                if sm.certificate.certified {
                    "certified"
                } else {
                    "NOT certified"
                }
            );
        }
        _ => println!("no path: {}", run.failure.as_deref().unwrap_or("")),
    }
    println!(
        "{:<12} {:>10.2}   (load + prepare + plan)",
        "total", t.total
    );
    if let Some(path) = rrd {
        println!(
            "recording: {} (open with `rerun {}`)",
            path.display(),
            path.display()
        );
    }
}
