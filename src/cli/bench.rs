//! `gullpath bench`: the paper's evaluation (§6, Tables 1–3) in one command: every planner
//! on every scenario's queries, N seeded runs each, as Markdown on stdout and `results.md`,
//! `results.csv`, `results.json` in the output directory, with Tables 1–2 (the ε sweep).
//! `--shard I/N` runs a deterministic slice; `--merge DIR…` joins the slices.

use std::io::Write as _;
use std::path::{Path, PathBuf};

use clap::Args;

use super::outputs::Claims;
use super::{Failure, Resolved, bad, output_failed};
use crate::approx::sweep::{EpsilonRange, sweep};
use crate::bench::{
    BenchConfig, BenchResults, BenchScenario, DEFAULT_PLANNERS, Phase, PlannerSpec, Shard,
    job_count, run_bench, tables,
};
use crate::map::{InputLimits, trace_contours};
use crate::output::OutputDir;
use crate::smooth::SmoothParams;

#[derive(Debug, Args)]
pub(super) struct BenchArgs {
    /// Scenario .toml files (each with at least one [[query]]).
    #[arg(required_unless_present = "merge")]
    scenarios: Vec<PathBuf>,
    /// Seeded runs per scenario, query and planner (run i uses seed SEED + i).
    #[arg(long, default_value_t = 50, allow_negative_numbers = true)]
    runs: usize,
    /// Planners, comma-separated: isoa, soa, exact (the method with that optimiser;
    /// NAME@EPS for an mDP tolerance of EPS m), paper (the paper's configuration exactly, as
    /// `plan --paper`), astar, bidir-astar, dstar-lite, bfs (grid; NAME@CELL for cells of
    /// CELL m, default 1 m), rrt, bitstar.
    #[arg(long, default_value = DEFAULT_PLANNERS)]
    planners: String,
    /// Output directory.
    #[arg(long, default_value = "results")]
    out: PathBuf,
    /// Seed of run 0.
    #[arg(long, default_value_t = crate::pipeline::MethodConfig::DEFAULT_SEED)]
    seed: u64,
    /// Homotopy corridors the method optimises.
    #[arg(long, default_value_t = crate::pipeline::MethodConfig::DEFAULT_CORRIDORS)]
    corridors: usize,
    /// How often each per-map preparation is timed (its median is reported).
    #[arg(long, default_value_t = 5, allow_negative_numbers = true)]
    prep_repeats: usize,
    /// Curvature bound of the method's trajectory, 1/m.
    #[arg(long, default_value_t = SmoothParams::DEFAULT_MAX_CURVATURE, allow_hyphen_values = true)]
    max_curvature: f64,
    /// Most iterations (RRT) or samples (BIT*).
    #[arg(long, default_value_t = crate::baselines::planner::DEFAULT_MAX_SAMPLES, allow_negative_numbers = true)]
    max_samples: usize,
    /// Run only slice I of N (0-based) of the job list: for a Slurm job array or GNU parallel.
    #[arg(long, conflicts_with = "merge", allow_hyphen_values = true)]
    shard: Option<String>,
    /// Join the results of shards: their output directories (or results.json files).
    #[arg(long, num_args = 1.., conflicts_with = "scenarios")]
    merge: Vec<PathBuf>,
    /// Worker threads (default: all cores). Each run is timed on the one thread it runs on.
    #[arg(long, allow_negative_numbers = true)]
    threads: Option<usize>,
    /// Tables 1–2 (the ε sweep) on this scenario's map; default: the first scenario.
    #[arg(long)]
    tables: Option<PathBuf>,
    /// Tolerances of Tables 1–2, metres, A..B[:STEP].
    #[arg(long, default_value = "0.1..3:0.1", allow_hyphen_values = true)]
    table_eps: String,
    #[command(flatten)]
    limits: super::LimitArgs,
}

const TABLE_FILES: [&str; 4] = ["table1.md", "table1.csv", "table2.md", "table2.csv"];

pub(super) fn run(args: &BenchArgs) -> Result<(), Failure> {
    if !args.merge.is_empty() {
        return merge(args);
    }
    let mut inputs = args.scenarios.clone();
    inputs.extend(args.tables.iter().cloned());
    // The run's files appear together when it ends (or not at all: Ctrl-C removes them).
    let out = Claims::new(&inputs).claim_dir(&args.out, "--out")?;
    if !(1..=100_000).contains(&args.runs) {
        return Err(bad(format!(
            "--runs must be in 1..=100000, got {}",
            args.runs
        )));
    }
    if !(1..=1000).contains(&args.prep_repeats) {
        return Err(bad(format!(
            "--prep-repeats must be in 1..=1000, got {}",
            args.prep_repeats
        )));
    }
    // The bench's own method flags, checked before any scenario is read: the robot and ε
    // are each scenario's (checked as it loads), so stand-ins that pass are used here.
    let mut method = crate::pipeline::MethodConfig::new(0.0);
    method.epsilon = crate::map::Epsilon::Metres(1.0);
    method.corridors = args.corridors;
    method.smooth = SmoothParams::new(args.max_curvature);
    super::method_args::check(&method)?;
    let limits = super::baseline::sampling_limits(crate::planner::DEFAULT_CELL, args.max_samples)?;
    let planners =
        PlannerSpec::parse_list(&args.planners).map_err(|e| bad(format!("--planners: {e}")))?;
    let shard = match &args.shard {
        Some(s) => s
            .parse::<Shard>()
            .map_err(|e| bad(format!("--shard: {e}")))?,
        None => Shard::ALL,
    };
    let table_eps: EpsilonRange = args
        .table_eps
        .parse()
        .map_err(|e| bad(format!("--table-eps: {e}")))?;
    let threads = match args.threads {
        Some(0) => return Err(bad("--threads must be at least 1")),
        Some(n) => n,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let input_limits = args.limits.limits()?;
    let mut scenarios = Vec::new();
    for path in &args.scenarios {
        scenarios.push(load_scenario(path, &input_limits)?);
    }
    let mut names = std::collections::HashSet::new();
    for s in &scenarios {
        if !names.insert(s.name.clone()) {
            return Err(bad(format!("scenario name {:?} is given twice", s.name)));
        }
    }
    let config = BenchConfig {
        planners,
        runs: args.runs,
        seed: args.seed,
        corridors: args.corridors,
        prep_repeats: args.prep_repeats,
        limits,
        smooth: SmoothParams::new(args.max_curvature),
        shard,
    };
    let jobs = job_count(&scenarios, &config);
    let bar = super::progress::bar(jobs as u64);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| bad(format!("cannot start {threads} threads: {e}")))?;
    let tick = || bar.inc(1);
    let results = pool
        .install(|| run_bench(&scenarios, &config, &tick))
        .map_err(|e| bad(e.to_string()))?;
    bar.finish_and_clear();

    if shard.index == 0 {
        let table_path = args.tables.as_ref().unwrap_or(&args.scenarios[0]);
        write_tables(table_path, &table_eps, &input_limits, &out)?;
    }
    write_results(&results, out)
}

/// Loads a scenario file with its own settings and checks its queries.
fn load_scenario(path: &Path, limits: &InputLimits) -> Result<BenchScenario, Failure> {
    let resolved = Resolved::read(path, limits)?;
    let (map, _) = resolved.load_map()?;
    let r = resolved.robot_radius;
    let s = &resolved.scenario;
    if s.queries.is_empty() {
        return Err(bad(format!(
            "{}: the scenario has no [[query]] to plan",
            path.display()
        )));
    }
    for (i, q) in s.queries.iter().enumerate() {
        super::query::check_position(
            &map,
            q.start,
            r,
            &format!("{}: query {i}'s start", path.display()),
        )?;
        super::query::check_position(
            &map,
            q.goal,
            r,
            &format!("{}: query {i}'s goal", path.display()),
        )?;
    }
    Ok(BenchScenario {
        name: s.name.clone(),
        robot_radius: r,
        epsilon: resolved.epsilon,
        queries: s.queries.clone(),
        added: s.added_obstacles.clone(),
        map,
    })
}

/// Tables 1–2 of the paper on `scenario`'s map: the ε sweep on its largest obstacle
/// (Table 1) and on all its obstacles (Table 2).
fn write_tables(
    scenario: &Path,
    eps: &EpsilonRange,
    limits: &InputLimits,
    out: &OutputDir,
) -> Result<(), Failure> {
    let resolved = Resolved::read(scenario, limits)?;
    let (map, _) = resolved.load_map()?;
    let obstacles = trace_contours(&map);
    if obstacles.is_empty() {
        return Err(bad(format!(
            "--tables {}: the map has no obstacles to approximate",
            scenario.display()
        )));
    }
    let name = &resolved.scenario.name;
    for (file, which) in [("table1", Some(0)), ("table2", None)] {
        let s = sweep(&obstacles, which, eps, &map.bounds(), |_, _| {})?;
        let table = super::approx::table(&s, name, obstacles.len());
        out.write(&format!("{file}.md"), table.as_bytes())?;
        out.write(&format!("{file}.csv"), super::approx::csv(&s).as_bytes())?;
    }
    Ok(())
}

/// Writes the results into `out`, moves the folder into place, then prints the Markdown.
fn write_results(results: &BenchResults, out: OutputDir) -> Result<(), Failure> {
    let md = tables::markdown(results);
    out.write("results.md", md.as_bytes())?;
    out.write("results.csv", tables::csv(results).as_bytes())?;
    let json = serde_json::to_vec_pretty(results).map_err(|e| output_failed(out.target(), e))?;
    out.write("results.json", &json)?;
    let figures = write_bars(results, out.path())?;
    let tables = out.path().join(TABLE_FILES[0]).exists();
    let target = out.target().to_path_buf();
    out.commit()?;
    let _ = writeln!(
        std::io::stderr(),
        "wrote {} (results.md, results.csv, results.json{}, {figures} bar chart{}, {})",
        target.display(),
        if tables { ", table1/2.md/.csv" } else { "" },
        if figures == 1 { "" } else { "s" },
        crate::output::MANIFEST_NAME
    );
    super::outputs::print(&md)
}

/// Per scenario, the bar chart of length (mean ± sd) and median per-query time of every
/// planner that found a path on the first query before obstacles appear
/// (`planners_{scenario}.png` and `.svg`); returns how many were written.
fn write_bars(results: &BenchResults, out: &Path) -> Result<usize, Failure> {
    let mut n = 0;
    for s in &results.scenarios {
        let rows: Vec<crate::render::PlannerBar> = results
            .rows
            .iter()
            .filter(|r| r.scenario == s.name && r.phase == Phase::Plan && r.query == 0)
            .filter_map(|r| {
                Some(crate::render::PlannerBar {
                    planner: r.planner.clone(),
                    length_m: r.length_mean_m?,
                    length_std_m: r.length_std_m.unwrap_or(0.0),
                    plan_ms: r.plan_ms_median,
                })
            })
            .collect();
        if rows.is_empty() {
            continue;
        }
        let title = format!(
            "{}, query 0: mean length and median per-query time over {} runs",
            s.name, results.config.runs
        );
        crate::render::planner_bars(&rows, &title, &out.join(format!("planners_{}", s.name)))?;
        n += 1;
    }
    Ok(n)
}

/// `--merge`: joins shards' results.json and writes the whole result.
fn merge(args: &BenchArgs) -> Result<(), Failure> {
    let files: Vec<PathBuf> = args
        .merge
        .iter()
        .map(|p| {
            if p.is_dir() {
                p.join("results.json")
            } else {
                p.clone()
            }
        })
        .collect();
    let mut claims = Claims::new(&files);
    for f in &files {
        if let Some(dir) = f.parent() {
            for t in TABLE_FILES {
                claims.add_input(&dir.join(t));
            }
        }
    }
    let out = claims.claim_dir(&args.out, "--out")?;
    let mut parts = Vec::new();
    let mut table_dir = None;
    for file in files {
        let text = crate::map::read_input(&file, MAX_RESULTS_BYTES)
            .map_err(|e| bad(format!("--merge: {e}")))?;
        let part: BenchResults = serde_json::from_slice(&text).map_err(|e| {
            bad(format!(
                "--merge: {} is not a gullpath bench results.json: {e}",
                file.display()
            ))
        })?;
        let dir = file.parent().map(Path::to_path_buf).unwrap_or_default();
        if dir.join(TABLE_FILES[0]).exists() {
            table_dir = Some(dir);
        }
        parts.push(part);
    }
    let merged = BenchResults::merge(parts).map_err(|e| bad(e.to_string()))?;
    if !merged.is_complete() {
        let _ = writeln!(
            std::io::stderr(),
            "warning: shards {:?} of {} are missing",
            missing(&merged),
            merged.shards.first().map_or(1, |s| s.count)
        );
    }
    if let Some(dir) = table_dir {
        for f in TABLE_FILES {
            let from: PathBuf = dir.join(f);
            let bytes = crate::map::read_input(&from, MAX_RESULTS_BYTES)
                .map_err(|e| bad(format!("--merge: {e}")))?;
            out.write(f, &bytes)?;
        }
    }
    write_results(&merged, out)
}

/// Largest shard results.json (or table) `--merge` reads, bytes.
const MAX_RESULTS_BYTES: u64 = 1 << 30;

fn missing(r: &BenchResults) -> Vec<usize> {
    let count = r.shards.first().map_or(1, |s| s.count);
    (0..count)
        .filter(|i| !r.shards.iter().any(|s| s.index == *i))
        .collect()
}
