//! A bench's results as Markdown (per scenario: a summary over its queries, the per-query
//! rows, and the checks of issue 7's must-shows) and as CSV (one line per row).

use std::fmt::Write as _;

use super::summary::{SummaryRow, median};
use super::{BenchResults, Phase, PlannerSpec};

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or_else(|| "–".to_string(), |x| format!("{x:.digits$}"))
}

/// Per-planner statistics over all queries of one scenario and phase.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannerOverQueries {
    pub planner: String,
    pub runs: usize,
    pub success_rate: f64,
    /// The mean over the queries of each query's mean gap, %.
    pub gap_mean_percent: Option<f64>,
    /// The largest query mean gap, %.
    pub gap_max_percent: Option<f64>,
    pub min_clearance_m: Option<f64>,
    pub prepare_ms_median: f64,
    /// The median over every run's planning time, ms.
    pub plan_ms_median: f64,
}

/// Aggregates `rows` of one scenario and phase per planner (in the config's order).
pub fn over_queries(
    results: &BenchResults,
    scenario: &str,
    phase: Phase,
) -> Vec<PlannerOverQueries> {
    let mut out = Vec::new();
    for p in &results.config.planners {
        let rows: Vec<&SummaryRow> = results
            .rows
            .iter()
            .filter(|r| r.scenario == scenario && r.phase == phase && &r.planner == p)
            .collect();
        if rows.is_empty() {
            continue;
        }
        let runs: usize = rows.iter().map(|r| r.runs).sum();
        let certified: usize = rows.iter().map(|r| r.certified).sum();
        let gaps: Vec<f64> = rows.iter().filter_map(|r| r.gap_mean_percent).collect();
        let all_gaps = gaps.len() == rows.len();
        let times: Vec<f64> = results
            .runs
            .iter()
            .filter(|r| r.scenario == scenario && r.phase == phase && &r.planner == p)
            .map(|r| r.plan_ms)
            .collect();
        out.push(PlannerOverQueries {
            planner: p.clone(),
            runs,
            success_rate: certified as f64 / runs as f64,
            gap_mean_percent: (all_gaps && !gaps.is_empty())
                .then(|| gaps.iter().sum::<f64>() / gaps.len() as f64),
            gap_max_percent: all_gaps.then(|| gaps.iter().copied().fold(f64::MIN, f64::max)),
            min_clearance_m: rows
                .iter()
                .filter_map(|r| r.min_clearance_m)
                .reduce(f64::min),
            prepare_ms_median: median(
                &rows.iter().map(|r| r.prepare_ms_median).collect::<Vec<_>>(),
            )
            .unwrap_or(0.0),
            plan_ms_median: median(&times).unwrap_or(0.0),
        });
    }
    out
}

/// The whole Markdown report.
pub fn markdown(results: &BenchResults) -> String {
    let mut out = String::new();
    let c = &results.config;
    let _ = writeln!(
        out,
        "# gullpath bench\n\n{} runs per query and planner, seeds {}…{}, {} corridors, κ_max = {} /m; \
         RRT ≤ {} iterations, BIT* ≤ {} samples. Lengths in m; gap = mean length over the \
         exact optimum (the certified upper bound of the shortest path among the occupied pixel \
         squares; the c-space optimum where it is unavailable) − 1; success = path found \
         and certified clear by R; times in ms on one thread (preparation: median of {} per map).\n",
        c.runs,
        c.seed,
        c.seed + c.runs.saturating_sub(1) as u64,
        c.corridors,
        c.max_curvature,
        c.rrt_max_iterations,
        c.bitstar_max_samples,
        c.prep_repeats,
    );
    if !results.is_complete() {
        let _ = writeln!(
            out,
            "**Partial results:** shards {:?} of {}.\n",
            results.shards.iter().map(|s| s.index).collect::<Vec<_>>(),
            results.shards.first().map_or(1, |s| s.count)
        );
    }
    for s in &results.scenarios {
        let _ = writeln!(
            out,
            "## {} — {:.1} m × {:.1} m, {} m/px, R = {} m, ε = {} m, {} {}{}\n",
            s.name,
            s.width_m,
            s.height_m,
            s.resolution,
            s.robot_radius,
            s.epsilon,
            s.queries,
            if s.queries == 1 { "query" } else { "queries" },
            if s.added_obstacles > 0 {
                format!(
                    ", {} obstacles added after the first plan",
                    s.added_obstacles
                )
            } else {
                String::new()
            }
        );
        for phase in [Phase::Plan, Phase::Replan, Phase::Scratch] {
            let agg = over_queries(results, &s.name, phase);
            if agg.is_empty() {
                continue;
            }
            let title = match phase {
                Phase::Plan => "All queries",
                Phase::Replan => "After the obstacles appear: local update / repair",
                Phase::Scratch => "After the obstacles appear: from scratch on the updated map",
            };
            let _ = writeln!(
                out,
                "{title}:\n\n| planner | runs | success | mean gap % | max gap % | min clearance | prepare ms | plan ms (median) |\n|---|---|---|---|---|---|---|---|"
            );
            for a in &agg {
                let _ = writeln!(
                    out,
                    "| {} | {} | {:.0} % | {} | {} | {} | {:.2} | {:.3} |",
                    a.planner,
                    a.runs,
                    a.success_rate * 100.0,
                    opt(a.gap_mean_percent, 2),
                    opt(a.gap_max_percent, 2),
                    opt(a.min_clearance_m, 3),
                    a.prepare_ms_median,
                    a.plan_ms_median
                );
            }
            out.push('\n');
        }
        let _ = writeln!(
            out,
            "Per query:\n\n| q | phase | planner | success | min | mean | std | optimum | gap % | min clearance | prepare ms | plan ms mean | plan ms median |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|"
        );
        for r in results.rows.iter().filter(|r| r.scenario == s.name) {
            let _ = writeln!(
                out,
                "| {} | {} | {} | {}/{} | {} | {} | {} | {} | {} | {} | {:.2} | {:.3} | {:.3} |",
                r.query,
                r.phase.name(),
                r.planner,
                r.certified,
                r.runs,
                opt(r.length_min_m, 2),
                opt(r.length_mean_m, 2),
                opt(r.length_std_m, 3),
                opt(r.reference_m, 2),
                opt(r.gap_mean_percent, 2),
                opt(r.min_clearance_m, 3),
                r.prepare_ms_median,
                r.plan_ms_mean,
                r.plan_ms_median
            );
        }
        out.push('\n');
        for line in checks(results, &s.name) {
            let _ = writeln!(out, "- {line}");
        }
        out.push('\n');
    }
    out
}

/// Issue 7's must-shows on one scenario, as sentences: is the method's mean length the
/// shortest of the planners that keep clearance, and is its per-query planning ≥ 10× faster
/// than BIT* and than A* on 0.1 m cells?
pub fn checks(results: &BenchResults, scenario: &str) -> Vec<String> {
    let agg = over_queries(results, scenario, Phase::Plan);
    let is_method = |name: &str| name.parse::<PlannerSpec>().is_ok_and(|p| p.is_method());
    let clear: Vec<&PlannerOverQueries> = agg
        .iter()
        .filter(|a| a.success_rate == 1.0 && a.gap_mean_percent.is_some())
        .collect();
    let gap = |a: &PlannerOverQueries| a.gap_mean_percent.unwrap_or(f64::INFINITY);
    let best_method = clear
        .iter()
        .filter(|a| is_method(&a.planner))
        .min_by(|a, b| gap(a).total_cmp(&gap(b)));
    let best_other = clear
        .iter()
        .filter(|a| !is_method(&a.planner))
        .min_by(|a, b| gap(a).total_cmp(&gap(b)));
    let mut out = Vec::new();
    match (best_method, best_other) {
        (Some(m), Some(o)) => {
            let verdict = if gap(m) <= gap(o) {
                "the shortest of all planners that kept clearance in every run".to_string()
            } else {
                format!(
                    "**not** the shortest: {} is {:.2} percentage points shorter",
                    o.planner,
                    gap(m) - gap(o)
                )
            };
            out.push(format!(
                "Length: the method's best ({}) is {:+.2} % from the optimum on average, the best baseline ({}) {:+.2} %: {verdict}.",
                m.planner,
                gap(m),
                o.planner,
                gap(o)
            ));
        }
        (None, _) => out.push(
            "Length: no configuration of the method kept clearance in every run.".to_string(),
        ),
        (Some(m), None) => out.push(format!(
            "Length: the method ({}) {:+.2} %; no baseline kept clearance in every run.",
            m.planner,
            gap(m)
        )),
    }
    let find = |name: &str| agg.iter().find(|a| a.planner == name);
    // Speed: iSOA and the exact optimiser, and the configuration with the shortest paths.
    let mut fast: Vec<&PlannerOverQueries> =
        ["isoa", "exact"].into_iter().filter_map(find).collect();
    if let Some(m) = best_method
        && !fast.iter().any(|f| f.planner == m.planner)
    {
        fast.push(m);
    }
    for m in fast {
        for other in ["bitstar", "astar@0.1"] {
            if let Some(o) = find(other)
                && m.plan_ms_median > 0.0
            {
                let ratio = o.plan_ms_median / m.plan_ms_median;
                out.push(format!(
                    "Speed: {} plans a query in {:.3} ms (median), {other} in {:.3} ms: {ratio:.1}× — {}.",
                    m.planner,
                    m.plan_ms_median,
                    o.plan_ms_median,
                    if ratio >= 10.0 {
                        "at least 10× faster"
                    } else {
                        "**less than 10× faster**"
                    }
                ));
            }
        }
    }
    out
}

/// One CSV line per row, with a header.
pub fn csv(results: &BenchResults) -> String {
    let mut out = String::from(
        "scenario,phase,query,planner,runs,found,certified,success_rate,length_min_m,length_mean_m,length_std_m,reference_m,gap_mean_percent,gap_min_percent,min_clearance_m,prepare_ms_median,plan_ms_mean,plan_ms_median,work_mean\n",
    );
    let f = |v: Option<f64>| v.map_or_else(String::new, |x| format!("{x}"));
    for r in &results.rows {
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            r.scenario,
            r.phase.name(),
            r.query,
            r.planner,
            r.runs,
            r.found,
            r.certified,
            r.success_rate,
            f(r.length_min_m),
            f(r.length_mean_m),
            f(r.length_std_m),
            f(r.reference_m),
            f(r.gap_mean_percent),
            f(r.gap_min_percent),
            f(r.min_clearance_m),
            r.prepare_ms_median,
            r.plan_ms_mean,
            r.plan_ms_median,
            r.work_mean
        );
    }
    out
}
