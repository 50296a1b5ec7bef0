//! `gullpath movingai MAP.map SCEN.scen [--limit N]`: the grid planners on the benchmark's own
//! grid against the `.scen` optima (exit 1 if an optimal planner is off by more than the
//! printed precision of the optimum, at least 1e-4, plus floating error; exit 2 for a line that
//! does not fit the map).

use std::path::PathBuf;

use clap::Args;

use super::{Failure, bad};
use crate::baselines::Grid;
use crate::baselines::movingai_check::{ScenError, check, load_scen};
use crate::map::{InputLimits, LoadOptions, Scenario};

#[derive(Debug, Args)]
pub(super) struct MovingaiArgs {
    /// The benchmark map (.map).
    map: PathBuf,
    /// Its scenario file (.scen).
    scen: PathBuf,
    /// Check only the first N lines.
    #[arg(long, allow_negative_numbers = true)]
    limit: Option<usize>,
    #[command(flatten)]
    limits: super::LimitArgs,
}

pub(super) fn run(args: &MovingaiArgs) -> Result<(), Failure> {
    let limits: InputLimits = args.limits.limits()?;
    let map = Scenario::for_map(&args.map).load_map_with(
        &LoadOptions {
            resolution: Some(1.0),
            ..LoadOptions::default()
        },
        &limits,
    )?;
    // Every line is checked against this map (its stated size, start and goal on the map)
    // before any is planned.
    let mut lines = load_scen(&args.scen, limits.max_bytes, map.width(), map.height()).map_err(
        |e| match e {
            ScenError::Read { .. } => bad(e.to_string()),
            e => bad(format!("{}: {e}", args.scen.display())),
        },
    )?;
    if let Some(n) = args.limit {
        lines.truncate(n);
    }
    let grid = Grid::from_pixels(&map);
    let results = check(&grid, &lines);
    let mut out = String::new();
    say!(
        out,
        "{} on {}×{} cells: {} .scen lines",
        args.map.display(),
        grid.width,
        grid.height,
        lines.len()
    );
    say!(
        out,
        "{:<12} {:>6} {:>12} {:>10} {:>10} {:>9}",
        "planner",
        "lines",
        "worst diff",
        "mismatch",
        "total ms",
        "optimal"
    );
    let mut failed = false;
    for r in &results {
        say!(
            out,
            "{:<12} {:>6} {:>12.2e} {:>10} {:>10.1} {:>9}",
            r.planner,
            r.lines,
            r.worst_difference,
            r.mismatches,
            r.total_ms,
            if r.optimal { "yes" } else { "no (BFS)" }
        );
        failed |= r.optimal && r.mismatches > 0;
    }
    super::outputs::print(&out)?;
    if failed {
        return Err(Failure::Planning(
            "an optimal planner differs from a .scen optimum by more than 1e-4 (or the file's printed precision)".into(),
        ));
    }
    Ok(())
}
