//! The bench's job list, in a fixed order so that shards (`j mod N`) are reproducible.

use super::{BenchConfig, BenchScenario, MapVariant, Phase, PlannerSpec, Preparation};
use crate::baselines::Baseline;

/// One unit of work.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Job {
    /// Time one per-map preparation `prep_repeats` times.
    Prepare {
        scenario: usize,
        map: MapVariant,
        preparation: Preparation,
    },
    /// One seeded run of one planner on one query.
    Query {
        scenario: usize,
        query: usize,
        planner: usize,
        phase: Phase,
        run: usize,
    },
}

/// Whether `planner` has a replanning step of its own (rather than only planning from
/// scratch): the method's Maklink local update, D* Lite's repair.
pub(super) fn replans(planner: &PlannerSpec) -> bool {
    matches!(
        planner,
        PlannerSpec::Method { .. }
            | PlannerSpec::Grid {
                baseline: Baseline::DstarLite,
                ..
            }
    )
}

/// The distinct preparations the planners need.
pub(super) fn preparations(config: &BenchConfig) -> Vec<Preparation> {
    let mut out = Vec::new();
    for p in &config.planners {
        let prep = p.preparation();
        if prep != Preparation::None && !out.contains(&prep) {
            out.push(prep);
        }
    }
    out
}

/// Every job of the bench, shards not yet applied.
pub(super) fn list(scenarios: &[BenchScenario], config: &BenchConfig) -> Vec<Job> {
    let mut jobs = Vec::new();
    let preps = preparations(config);
    for (si, s) in scenarios.iter().enumerate() {
        let phase = |jobs: &mut Vec<Job>, phase: Phase, keep: &dyn Fn(&PlannerSpec) -> bool| {
            for q in 0..s.queries.len() {
                for (pi, p) in config.planners.iter().enumerate() {
                    if !keep(p) {
                        continue;
                    }
                    for run in 0..config.runs {
                        jobs.push(Job::Query {
                            scenario: si,
                            query: q,
                            planner: pi,
                            phase,
                            run,
                        });
                    }
                }
            }
        };
        let prepare = |jobs: &mut Vec<Job>, map: MapVariant| {
            for &preparation in &preps {
                jobs.push(Job::Prepare {
                    scenario: si,
                    map,
                    preparation,
                });
            }
        };
        prepare(&mut jobs, MapVariant::Original);
        phase(&mut jobs, Phase::Plan, &|_| true);
        if !s.added.is_empty() {
            phase(&mut jobs, Phase::Replan, &replans);
            prepare(&mut jobs, MapVariant::Updated);
            phase(&mut jobs, Phase::Scratch, &|_| true);
        }
    }
    jobs
}
