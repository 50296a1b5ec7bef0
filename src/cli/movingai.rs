//! `gullpath movingai MAP.map SCEN.scen [--limit N]`: the grid planners on the benchmark's own
//! grid against the `.scen` optima (exit 1 if an optimal planner is off by more than 1e-4, or
//! by more than half the last digit the `.scen` prints when it rounds more coarsely).

use std::path::PathBuf;

use clap::Args;

use super::{Failure, bad};
use crate::baselines::Grid;
use crate::baselines::movingai_check::{check, parse_scen};
use crate::map::{LoadOptions, Scenario};

#[derive(Debug, Args)]
pub(super) struct MovingaiArgs {
    /// The benchmark map (.map).
    map: PathBuf,
    /// Its scenario file (.scen).
    scen: PathBuf,
    /// Check only the first N lines.
    #[arg(long)]
    limit: Option<usize>,
}

pub(super) fn run(args: &MovingaiArgs) -> Result<(), Failure> {
    let map = Scenario::for_map(&args.map).load_map(&LoadOptions {
        resolution: Some(1.0),
        ..LoadOptions::default()
    })?;
    let text = std::fs::read_to_string(&args.scen)
        .map_err(|e| bad(format!("cannot read {}: {e}", args.scen.display())))?;
    let mut lines = parse_scen(&text).map_err(|e| bad(format!("{}: {e}", args.scen.display())))?;
    if let Some(n) = args.limit {
        lines.truncate(n);
    }
    let grid = Grid::from_pixels(&map);
    let results = check(&grid, &lines);
    println!(
        "{} on {}×{} cells: {} .scen lines",
        args.map.display(),
        grid.width,
        grid.height,
        lines.len()
    );
    println!(
        "{:<12} {:>6} {:>12} {:>10} {:>10} {:>9}",
        "planner", "lines", "worst diff", "mismatch", "total ms", "optimal"
    );
    let mut failed = false;
    for r in &results {
        println!(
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
    if failed {
        return Err(Failure::Planning(
            "an optimal planner differs from a .scen optimum by more than 1e-4 (or the file's printed precision)".into(),
        ));
    }
    Ok(())
}
