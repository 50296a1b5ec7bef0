//! The Moving AI benchmark check (Sturtevant 2012): grid planners on the benchmark's own grid
//! (one cell per map cell, R = 0, 8-connected without corner cutting) against the optimal
//! lengths in its `.scen` file.

use super::astar::astar;
use super::bfs::bfs;
use super::bidirectional_astar::bidirectional_astar;
use super::dstar_lite::DStarLite;
use super::grid::{Cell, Grid};

/// One `.scen` line: start and goal (column x, row y from the top) and the optimal length.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScenLine {
    pub start: (usize, usize),
    pub goal: (usize, usize),
    pub optimal: f64,
    /// How far a length may differ: 1e-4, or half a unit of the last digit the file prints
    /// (den312d's `.scen` prints six significant digits, e.g. 125.87).
    pub tolerance: f64,
}

/// Why a `.scen` file cannot be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScenError {
    #[error("line {line}: {reason}")]
    Line { line: usize, reason: String },
    #[error("no 'version' header")]
    NoHeader,
}

/// Parses a `.scen` file: `version 1`, then tab-separated
/// `bucket map width height start_x start_y goal_x goal_y optimal_length`.
pub fn parse_scen(text: &str) -> Result<Vec<ScenLine>, ScenError> {
    let mut lines = text.lines().enumerate();
    match lines.next() {
        Some((_, l)) if l.trim_start().starts_with("version") => {}
        _ => return Err(ScenError::NoHeader),
    }
    let mut out = Vec::new();
    for (i, l) in lines {
        if l.trim().is_empty() {
            continue;
        }
        let f: Vec<&str> = l.split_whitespace().collect();
        let bad = |reason: &str| ScenError::Line {
            line: i + 1,
            reason: reason.to_string(),
        };
        if f.len() < 9 {
            return Err(bad("expected 9 fields"));
        }
        let n = |k: usize| {
            f[k].parse::<usize>()
                .map_err(|_| bad("not a cell coordinate"))
        };
        let optimal: f64 = f[8].parse().map_err(|_| bad("not a length"))?;
        let decimals = f[8].split_once('.').map_or(0, |(_, d)| d.len()) as i32;
        out.push(ScenLine {
            start: (n(4)?, n(5)?),
            goal: (n(6)?, n(7)?),
            optimal,
            tolerance: (0.5 * 10f64.powi(-decimals)).max(1e-4),
        });
    }
    Ok(out)
}

/// One planner's results over the checked lines.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize)]
pub struct PlannerCheck {
    pub planner: &'static str,
    pub lines: usize,
    /// The largest |length − optimal|.
    pub worst_difference: f64,
    /// Lines where |length − optimal| exceeds the line's tolerance (or no path was found).
    pub mismatches: usize,
    /// Whether the planner is optimal in length (BFS is not: it is reported, not judged).
    pub optimal: bool,
    pub total_ms: f64,
}

/// Runs A*, bidirectional A*, D* Lite and BFS on each line (in the grid's bottom-up rows).
pub fn check(grid: &Grid, lines: &[ScenLine]) -> Vec<PlannerCheck> {
    type Run = fn(&Grid, Cell, Cell) -> f64;
    let runs: [(&'static str, bool, Run); 4] = [
        ("astar", true, |g, s, t| {
            let r = astar(g, s, t);
            if r.cells.is_some() { r.cost } else { f64::NAN }
        }),
        ("bidir-astar", true, |g, s, t| {
            let r = bidirectional_astar(g, s, t);
            if r.cells.is_some() { r.cost } else { f64::NAN }
        }),
        ("dstar-lite", true, |g, s, t| {
            let r = DStarLite::new(g.clone(), s, t).plan();
            if r.cells.is_some() { r.cost } else { f64::NAN }
        }),
        ("bfs", false, |g, s, t| {
            let r = bfs(g, s, t);
            if r.cells.is_some() { r.cost } else { f64::NAN }
        }),
    ];
    let flip = |(x, y): (usize, usize)| (x, grid.height.saturating_sub(1 + y));
    runs.iter()
        .map(|&(planner, optimal, run)| {
            let mut c = PlannerCheck {
                planner,
                optimal,
                ..PlannerCheck::default()
            };
            let t = std::time::Instant::now();
            for l in lines {
                let (s, g) = (flip(l.start), flip(l.goal));
                let inside = |(x, y): Cell| x < grid.width && y < grid.height;
                let length = if inside(s) && inside(g) {
                    run(grid, s, g)
                } else {
                    f64::NAN
                };
                let d = (length - l.optimal).abs();
                c.lines += 1;
                if d.is_nan() || d > l.tolerance {
                    c.mismatches += 1;
                }
                if d.is_finite() {
                    c.worst_difference = c.worst_difference.max(d);
                } else {
                    c.worst_difference = f64::INFINITY;
                }
            }
            c.total_ms = t.elapsed().as_secs_f64() * 1e3;
            c
        })
        .collect()
}
