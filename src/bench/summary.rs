//! The statistics of a bench: one row per scenario, phase, query and planner (Table 3's
//! columns and more).

use serde::{Deserialize, Serialize};

use super::{BenchResults, Phase, RunRecord};

/// The statistics of one planner's runs on one query.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SummaryRow {
    pub scenario: String,
    pub phase: Phase,
    pub query: usize,
    pub planner: String,
    pub runs: usize,
    /// Runs that found a path.
    pub found: usize,
    /// Runs whose path was certified (found and clear by R): the success rate's numerator.
    pub certified: usize,
    pub success_rate: f64,
    /// Length statistics over the runs that found a path, m (sample standard deviation).
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub length_min_m: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub length_mean_m: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub length_std_m: Option<f64>,
    /// The yardstick, m: the exact optimum's certified upper bound in the pixel model (or, when
    /// there is none, the configuration-space optimum).
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub reference_m: Option<f64>,
    /// The optimum inside the method's configuration space, m (its own optimum, not the truth).
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub cspace_optimum_m: Option<f64>,
    /// (mean length / reference − 1) · 100.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub gap_mean_percent: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub gap_min_percent: Option<f64>,
    /// The smallest clearance over the runs that found a path, m.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub min_clearance_m: Option<f64>,
    /// Median time of the per-map preparation the planner needs, ms (0: none).
    pub prepare_ms_median: f64,
    pub plan_ms_mean: f64,
    pub plan_ms_median: f64,
    pub work_mean: f64,
}

/// Mean and sample standard deviation (0 for one value).
pub fn mean_std(xs: &[f64]) -> Option<(f64, f64)> {
    if xs.is_empty() {
        return None;
    }
    let n = xs.len() as f64;
    let mean = xs.iter().sum::<f64>() / n;
    let var = if xs.len() > 1 {
        xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)
    } else {
        0.0
    };
    Some((mean, var.sqrt()))
}

/// The median (the mean of the middle two for an even count).
pub fn median(xs: &[f64]) -> Option<f64> {
    if xs.is_empty() {
        return None;
    }
    let mut v = xs.to_vec();
    v.sort_by(f64::total_cmp);
    let m = v.len() / 2;
    Some(if v.len() % 2 == 1 {
        v[m]
    } else {
        (v[m - 1] + v[m]) / 2.0
    })
}

/// One row per (scenario, phase, query, planner) present in `results.runs`, in the order
/// of the scenarios, phases, queries and planners.
pub fn summarize(results: &BenchResults) -> Vec<SummaryRow> {
    let mut rows = Vec::new();
    let planners = &results.config.planners;
    for s in &results.scenarios {
        for phase in [Phase::Plan, Phase::Replan, Phase::Scratch] {
            for q in 0..s.queries {
                for p in planners {
                    let runs: Vec<&RunRecord> = results
                        .runs
                        .iter()
                        .filter(|r| {
                            r.scenario == s.name
                                && r.phase == phase
                                && r.query == q
                                && r.planner == *p
                        })
                        .collect();
                    if runs.is_empty() {
                        continue;
                    }
                    rows.push(row(results, &s.name, phase, q, p, &runs));
                }
            }
        }
    }
    rows
}

fn row(
    results: &BenchResults,
    scenario: &str,
    phase: Phase,
    query: usize,
    planner: &str,
    runs: &[&RunRecord],
) -> SummaryRow {
    let lengths: Vec<f64> = runs.iter().filter_map(|r| r.length_m).collect();
    let yardstick = results
        .references
        .iter()
        .find(|r| r.scenario == scenario && r.map == phase.certified_on() && r.query == query);
    let cspace_optimum = yardstick.and_then(|r| r.visibility_optimum_m);
    let reference = yardstick.and_then(|r| r.exact_upper_m.or(r.visibility_optimum_m));
    let stats = mean_std(&lengths);
    let min = lengths.iter().copied().reduce(f64::min);
    let gap = |l: f64| reference.map(|r| crate::pipeline::gap_percent(l, r));
    let prep_name = planner_preparation(planner);
    let prepare_ms_median = prep_name
        .and_then(|name| {
            results
                .preparations
                .iter()
                .find(|p| p.scenario == scenario && p.map == phase.map() && p.preparation == name)
        })
        .and_then(|p| median(&p.times_ms))
        .unwrap_or(0.0);
    let plan: Vec<f64> = runs.iter().map(|r| r.plan_ms).collect();
    let certified = runs.iter().filter(|r| r.certified).count();
    SummaryRow {
        scenario: scenario.to_string(),
        phase,
        query,
        planner: planner.to_string(),
        runs: runs.len(),
        found: lengths.len(),
        certified,
        success_rate: certified as f64 / runs.len() as f64,
        length_min_m: min,
        length_mean_m: stats.map(|s| s.0),
        length_std_m: stats.map(|s| s.1),
        reference_m: reference,
        cspace_optimum_m: cspace_optimum,
        gap_mean_percent: stats.and_then(|s| gap(s.0)),
        gap_min_percent: min.and_then(gap),
        min_clearance_m: runs
            .iter()
            .filter_map(|r| r.min_clearance_m)
            .reduce(f64::min),
        prepare_ms_median,
        plan_ms_mean: mean_std(&plan).map_or(0.0, |s| s.0),
        plan_ms_median: median(&plan).unwrap_or(0.0),
        work_mean: runs.iter().map(|r| r.work as f64).sum::<f64>() / runs.len() as f64,
    }
}

/// The preparation a planner (by its printed name) needs, as [`super::Preparation`] prints it.
fn planner_preparation(planner: &str) -> Option<String> {
    let spec: super::PlannerSpec = planner.parse().ok()?;
    match spec.preparation() {
        super::Preparation::None => None,
        p => Some(p.to_string()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn statistics_match_hand_values() {
        let (m, s) = mean_std(&[1.0, 2.0, 3.0, 4.0]).unwrap();
        assert_eq!(m, 2.5);
        assert!((s - (5.0f64 / 3.0).sqrt()).abs() < 1e-12);
        assert_eq!(mean_std(&[7.0]), Some((7.0, 0.0)));
        assert_eq!(mean_std(&[]), None);
        assert_eq!(median(&[3.0, 1.0, 2.0]), Some(2.0));
        assert_eq!(median(&[4.0, 1.0, 3.0, 2.0]), Some(2.5));
        assert_eq!(median(&[]), None);
    }
}
