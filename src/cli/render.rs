//! `gullpath render`: the paper's figures for one query of a scenario (issue 7, item 4) —
//! the DP/mDP polygons for several ε (Figs. 8–9), the Maklink model with the Dijkstra route
//! and the optimized path (Fig. 11(a)), the trajectory (Fig. 11(b)), the iSOA and SOA
//! convergence curves (Fig. 12(c)), each baseline with its search range (Fig. 11(c)–(h)), and
//! the length and time per planner; PNG and SVG each, under stable names.

use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::Args;
use rayon::prelude::*;

use super::outputs::{Claims, final_path};
use super::query::{QueryArgs, check_query};
use super::{Failure, MapArgs, Resolved, bad, plan_failure};
use crate::baselines::{Baseline, BaselineRun, Limits, planner};
use crate::pipeline::{self, MethodConfig, NoObserver, prepare};
use crate::render::{self, Convergence, PlanFigure, PlannerBar, Target, main_title};

#[derive(Debug, Args)]
pub(super) struct RenderArgs {
    #[command(flatten)]
    map: MapArgs,
    /// Directory for the figures (created if missing).
    #[arg(long)]
    out: PathBuf,
    #[command(flatten)]
    query: QueryArgs,
    /// Seed of iSOA, SOA and the sampling baselines.
    #[arg(long, default_value_t = MethodConfig::DEFAULT_SEED)]
    seed: u64,
    /// The ε values of the polygon figures, metres, comma-separated (e.g. 0.5,1,2); default:
    /// half, once and twice the planning ε.
    #[arg(long, allow_hyphen_values = true)]
    eps: Option<String>,
}

/// The baselines drawn, in the paper's order (Fig. 11(c)–(h)).
const BASELINES: [Baseline; 6] = Baseline::ALL;

/// Most ε values one run draws.
const MAX_EPS: usize = 12;

/// Parses `--eps`: finite lengths > 0, duplicates dropped, in the given order.
fn parse_eps(text: &str) -> Result<Vec<f64>, Failure> {
    let mut out: Vec<f64> = Vec::new();
    for t in text.split(',').map(str::trim).filter(|t| !t.is_empty()) {
        let e = t
            .parse::<f64>()
            .ok()
            .filter(|e| e.is_finite() && *e > 0.0)
            .ok_or_else(|| bad(format!("--eps: '{t}' is not a length in metres > 0")))?;
        if !out.contains(&e) {
            out.push(e);
        }
    }
    if out.is_empty() || out.len() > MAX_EPS {
        return Err(bad(format!(
            "--eps needs 1 to {MAX_EPS} comma-separated lengths in metres, got '{text}'"
        )));
    }
    Ok(out)
}

/// The file stem of the polygon figure for ε (`polygons_eps1.0`).
fn polygons_stem(dir: &Path, eps: f64) -> PathBuf {
    dir.join(format!("polygons_eps{eps:?}"))
}

fn fig_err(e: render::RenderError) -> Failure {
    e.into()
}

pub(super) fn run(args: &RenderArgs) -> Result<(), Failure> {
    let t0 = Instant::now();
    // The figures go to a temporary folder, moved into place when all are drawn.
    let dir = Claims::new(&[&args.map.input]).claim_dir(&args.out, "--out")?;
    let resolved = Resolved::from_args(&args.map)?;
    let r = resolved.robot_radius;
    // The paper's method, as `plan` runs it with its defaults and this seed.
    let mut config = resolved.method_config();
    config.seed = args.seed;
    let eps = config.epsilon_m();
    let eps_list = match &args.eps {
        Some(text) => parse_eps(text)?,
        None => vec![eps / 2.0, eps, eps * 2.0],
    };
    let query = args.query.select(&resolved)?.ok_or_else(|| {
        bad(format!(
            "render needs a query: {} has no [[query]]; give --start X,Y --goal X,Y",
            args.map.input.display()
        ))
    })?;
    let (map, _) = resolved.load_map()?;
    check_query(&map, query, r)?;
    let out = dir.path();
    let name = &resolved.scenario.name;
    let seed = args.seed;

    // As `plan` prepares it: a scenario's `paper = true` is the paper's pipeline here too.
    let prepared = config.prepare(&map)?;
    let run = pipeline::plan(&prepared, &map, query, &config, &mut NoObserver)
        .map_err(|e| plan_failure(e, eps))?;
    let evaluation = pipeline::evaluate(&prepared, query, &run.routes);
    let isoa_name = run.optimized.optimizer.name();
    // SOA and iSOA on the Dijkstra corridor (corridor k draws from stream k, so iSOA's is the
    // run the plan made there, when it did not leave that corridor out).
    let isoa = pipeline::optimizer_on(&prepared, &run.routes[..1], &config.optimizer, seed);
    let soa = pipeline::optimizer_on(
        &prepared,
        &run.routes[..1],
        &crate::planner::MethodOptimizer::Soa.optimizer(),
        seed,
    );
    let baselines: Vec<BaselineRun> = BASELINES
        .iter()
        .map(|&b| planner::run(b, &map, r, query, seed, &Limits::default()))
        .collect();
    let computed_ms = t0.elapsed().as_secs_f64() * 1e3;

    let t1 = Instant::now();
    let fig = PlanFigure {
        map: &map,
        prepared: &prepared,
        query,
        routes: &run.routes,
        evaluation: Some(&evaluation),
        optimized: Some(&run.optimized),
    };
    let mut curves = vec![];
    if let Some(first) = isoa.runs.first() {
        curves.push(Convergence {
            optimizer: isoa_name,
            run: first,
        });
    }
    if let Some(first) = soa.runs.first() {
        curves.push(Convergence {
            optimizer: "soa",
            run: first,
        });
    }
    let rows = planner_rows(&run, &evaluation, &baselines);
    // Every figure is independent: draw them in parallel, list them in this order.
    type Job<'a> = Box<dyn Fn() -> Result<Vec<PathBuf>, Failure> + Send + Sync + 'a>;
    let mut jobs: Vec<Job> = Vec::new();
    for &e in &eps_list {
        let (map, prepared) = (&map, &prepared);
        jobs.push(Box::new(move || {
            let other;
            let p = if e == eps {
                prepared
            } else {
                other = prepare(map, e, r)?;
                &other
            };
            render::polygons(
                map,
                p,
                &format!("{name}: DP and mDP polygons at ε = {e} m (Figs. 8–9)"),
                &Target::both(&polygons_stem(out, e)),
            )
            .map_err(fig_err)
        }));
    }
    jobs.push(Box::new(|| {
        render::maklink(
            &fig,
            None,
            &main_title(name, isoa_name),
            &Target::both(&out.join("maklink")),
        )
        .map_err(fig_err)
    }));
    jobs.push(Box::new(|| {
        render::trajectory(
            &fig,
            &run.smoothed,
            &format!("{name}: smoothed cubic Bezier trajectory (Fig. 11(b))"),
            &Target::both(&out.join("trajectory")),
        )
        .map_err(fig_err)
    }));
    jobs.push(Box::new(|| {
        render::convergence(
            &curves,
            &format!("{name}: iSOA and SOA on the Dijkstra corridor, seed {seed} (Fig. 12(c))"),
            &Target::both(&out.join("convergence")),
        )
        .map_err(fig_err)
    }));
    for run in &baselines {
        let (map, cspace) = (&map, &prepared.cspace);
        jobs.push(Box::new(move || {
            let b = run.baseline.name();
            render::baseline(
                map,
                Some(cspace),
                run,
                query,
                &format!("{name}: {b} path and search range (Fig. 11(c)–(h))"),
                &Target::both(&out.join(format!("baseline_{b}"))),
            )
            .map_err(fig_err)
        }));
    }
    jobs.push(Box::new(|| {
        render::planner_bars(
            &rows,
            &format!("{name}: length and per-query planning time, one query (seed {seed})"),
            &out.join("planners"),
        )
        .map_err(fig_err)
    }));
    let results: Vec<Result<Vec<PathBuf>, Failure>> = jobs.par_iter().map(|job| job()).collect();
    drop(jobs);
    let mut written: Vec<PathBuf> = Vec::new();
    for r in results {
        written.extend(r?);
    }
    let render_ms = t1.elapsed().as_secs_f64() * 1e3;
    let written: Vec<PathBuf> = written.iter().map(|p| final_path(&dir, p)).collect();
    dir.commit()?;
    let mut text = String::new();
    for p in &written {
        say!(text, "{}", p.display());
    }
    say!(
        text,
        "{} files in {}: planning {computed_ms:.0} ms, drawing {render_ms:.0} ms",
        written.len(),
        args.out.display()
    );
    super::outputs::print(&text)
}

/// The bars of one query: the method's optimized polyline and its trajectory, the
/// configuration-space optimum, and every baseline that found a path.
fn planner_rows(
    run: &pipeline::MethodRun,
    evaluation: &pipeline::Evaluation,
    baselines: &[BaselineRun],
) -> Vec<PlannerBar> {
    let t = &run.timing;
    // The optimised polyline's time, and the trajectory's: made from the tightened path when
    // there is one, so stage 5b counts towards it.
    let route_opt = t.route + t.optimize;
    let bar = |planner: &str, length_m: f64, plan_ms: f64| PlannerBar {
        planner: planner.to_string(),
        length_m,
        length_std_m: 0.0,
        plan_ms,
    };
    let name = run.optimized.optimizer.name();
    let mut rows = vec![
        bar(name, run.best().length, route_opt),
        bar(
            &format!("{name}+bezier"),
            run.smoothed.trajectory.length(),
            route_opt + t.tighten + t.smooth,
        ),
    ];
    if let Some(r) = &evaluation.cspace_optimum {
        rows.push(bar("visibility-graph", r.length, evaluation.ms));
    }
    for b in baselines.iter().filter(|r| r.path.is_some()) {
        rows.push(bar(b.baseline.name(), b.length, b.plan_ms));
    }
    rows
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eps_lists() {
        assert_eq!(parse_eps("0.5, 1,2,1").unwrap(), vec![0.5, 1.0, 2.0]);
        for bad in ["", "0", "-1", "a", "1,,x", "inf"] {
            assert!(parse_eps(bad).is_err(), "{bad}");
        }
        assert_eq!(
            polygons_stem(Path::new("out"), 1.0),
            PathBuf::from("out/polygons_eps1.0")
        );
        assert_eq!(
            polygons_stem(Path::new("out"), 0.25),
            PathBuf::from("out/polygons_eps0.25")
        );
    }
}
