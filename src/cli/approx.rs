//! `gullpath approx`: the ε sweep of Tables 1–2 (design.md §4).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use clap::Args;

use super::outputs::{Claims, is_stdout};
use super::{Failure, MapArgs, Resolved, bad, output_failed};
use crate::approx::sweep::{EpsilonRange, Sweep, SweepRow, sweep};
use crate::map::trace_contours;
use crate::record::{self, Recording};

#[derive(Debug, Args)]
pub(super) struct ApproxArgs {
    #[command(flatten)]
    map: MapArgs,
    /// Tolerances to sweep, metres: A..B[:STEP] (step 0.01 by default).
    #[arg(long)]
    eps: String,
    /// Sweep one obstacle only, by index (0 = the largest).
    #[arg(long, allow_negative_numbers = true)]
    obstacle: Option<usize>,
    /// Write the sweep as JSON here (`-` for stdout).
    #[arg(long)]
    json: Option<PathBuf>,
    /// Write the sweep as CSV here (`-` for stdout).
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Write a Rerun recording: the map, contours, and DP/mDP polygons per ε.
    #[arg(long)]
    rrd: Option<PathBuf>,
}

#[derive(serde::Serialize)]
struct SweepReport<'a> {
    version: &'static str,
    scenario: &'a str,
    resolution: f64,
    obstacles: Vec<ObstacleInfo>,
    #[serde(flatten)]
    sweep: &'a Sweep,
}

#[derive(serde::Serialize)]
struct ObstacleInfo {
    index: usize,
    area_m2: f64,
    contour_points: usize,
}

pub(super) fn run(args: &ApproxArgs) -> Result<(), Failure> {
    let mut claims = Claims::new(&[&args.map.input]);
    let json = claims.claim(args.json.as_deref(), "--json")?;
    let csv_out = claims.claim(args.csv.as_deref(), "--csv")?;
    let rrd = claims.claim(args.rrd.as_deref(), "--rrd")?;
    let range: EpsilonRange = args.eps.parse().map_err(|e| bad(format!("--eps: {e}")))?;
    let resolved = Resolved::from_args(&args.map)?;
    let (map, _) = resolved.load_map()?;
    let obstacles = trace_contours(&map);
    if let Some(k) = args.obstacle
        && k >= obstacles.len()
    {
        return Err(bad(format!(
            "--obstacle {k}: the map has {} obstacles (0..{})",
            obstacles.len(),
            obstacles.len()
        )));
    }
    let rec = match &rrd {
        Some(target) => Recording::create(target)?,
        None => Recording::disabled(),
    };
    let stream = rec.stream().clone();
    let rec_err = |e: rerun::RecordingStreamError| {
        output_failed(args.rrd.as_deref().unwrap_or(Path::new("")), e)
    };
    if rrd.is_some() {
        super::query::run_info(
            format!("approx ε {} {}", args.eps, resolved.scenario.name),
            &resolved,
            None,
        )
        .with("epsilon_m", &args.eps)
        .send(&stream)
        .map_err(rec_err)?;
        record::send_blueprint(&stream, record::Kind::Approx, None).map_err(rec_err)?;
        record::log_map(&stream, &map).map_err(rec_err)?;
        record::log_contours(&stream, &obstacles).map_err(rec_err)?;
    }
    let mut step = 0;
    let mut rec_failure = None;
    let result = sweep(
        &obstacles,
        args.obstacle,
        &range,
        &map.bounds(),
        |eps, approx| {
            if rrd.is_none() || rec_failure.is_some() {
                return;
            }
            stream.set_time_sequence(record::timeline::STAGE, 2);
            stream.set_time_sequence(record::timeline::EPSILON_STEP, step);
            step += 1;
            let (v, ratio) = crate::approx::totals(approx);
            let logged = record::log_approximations(&stream, approx).and_then(|_| {
                record::log_text(
                    &stream,
                    &format!(
                        "ε = {eps} m: {v} mDP vertices, redundant area {:.2} %",
                        ratio * 100.0
                    ),
                )
            });
            if let Err(e) = logged {
                rec_failure = Some(e);
            }
        },
    )?;
    if let Some(e) = rec_failure {
        return Err(rec_err(e));
    }
    drop(stream);
    rec.finish()?;

    let info = obstacles
        .iter()
        .enumerate()
        .filter(|(k, _)| args.obstacle.is_none_or(|o| o == *k))
        .map(|(k, o)| ObstacleInfo {
            index: k,
            area_m2: o.area,
            contour_points: o.contour_points(),
        })
        .collect();
    let report = SweepReport {
        version: env!("CARGO_PKG_VERSION"),
        scenario: &resolved.scenario.name,
        resolution: map.resolution(),
        obstacles: info,
        sweep: &result,
    };
    // Files first (stdout, `-`, last), then the table unless stdout has an output.
    let mut targets = [
        json.as_ref()
            .map(|t| (t, serde_json::to_vec_pretty(&report))),
        csv_out.as_ref().map(|t| (t, Ok(csv(&result).into_bytes()))),
    ];
    targets.sort_by_key(|t| t.as_ref().is_some_and(|(t, _)| t.is_stdout()));
    for (target, bytes) in targets.into_iter().flatten() {
        let bytes = bytes.map_err(|e| output_failed(target.path(), e))?;
        target.write(&bytes)?;
    }
    if !is_stdout(json.as_ref()) && !is_stdout(csv_out.as_ref()) {
        super::outputs::print(&table(&result, &resolved.scenario.name, obstacles.len()))?;
    }
    Ok(())
}

/// The Markdown tables: one row per ε, then the stable intervals (Table 2's layout).
pub(super) fn table(s: &Sweep, name: &str, obstacles: usize) -> String {
    let mut out = String::new();
    let what = match s.obstacle {
        Some(k) => format!("obstacle {k} of {obstacles}"),
        None => format!("all {obstacles} obstacles"),
    };
    let _ = writeln!(out, "mDP sweep on '{name}', {what}\n");
    let _ = writeln!(
        out,
        "| ε (m) | DP vertices | mDP vertices | redundant area |"
    );
    let _ = writeln!(out, "|---:|---:|---:|---:|");
    for r in &s.rows {
        let _ = writeln!(
            out,
            "| {:.3} | {} | {} | {:.2} % |",
            r.epsilon,
            r.dp_vertices,
            r.mdp_vertices,
            r.redundant_area_ratio * 100.0
        );
    }
    let _ = writeln!(out, "\nε intervals with a stable mDP vertex count:\n");
    let _ = writeln!(out, "| vertices | ε (m) | interval (m) | redundant area |");
    let _ = writeln!(out, "|---:|---|---:|---:|");
    for iv in &s.intervals {
        let _ = writeln!(
            out,
            "| {} | {:.3}–{:.3} | {:.3} | {:.2} % |",
            iv.vertices,
            iv.epsilon_from,
            iv.epsilon_to,
            iv.width,
            iv.redundant_area_ratio * 100.0
        );
    }
    out
}

/// CSV: a row per ε and obstacle (`total` for the sum over the swept obstacles).
pub(super) fn csv(s: &Sweep) -> String {
    let mut out = String::from("epsilon,obstacle,dp_vertices,mdp_vertices,redundant_area_ratio\n");
    let mut row = |r: &SweepRow, who: &str| {
        let _ = writeln!(
            out,
            "{},{who},{},{},{}",
            r.epsilon, r.dp_vertices, r.mdp_vertices, r.redundant_area_ratio
        );
    };
    for (i, r) in s.rows.iter().enumerate() {
        row(r, "total");
        for (k, rows) in s.per_obstacle.iter().enumerate() {
            let index = s.obstacle.unwrap_or(k);
            row(&rows[i], &index.to_string());
        }
    }
    out
}
