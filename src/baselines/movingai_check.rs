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
    /// The line number in the file (1-based).
    pub line: usize,
    /// The map size the line states, (width, height) in cells.
    pub map_size: (usize, usize),
    pub start: (usize, usize),
    pub goal: (usize, usize),
    pub optimal: f64,
    /// How far a length may differ: the printed rounding of the optimum plus floating error.
    /// A length printed with k decimals is within one unit of its last digit, 10^−k, of the
    /// true one (the benchmark's files round, e.g. den312d's 3.82843, but some generators
    /// truncate: 284.764 for 284.764502 is 5.02e-4 off, more than half a unit), never below
    /// 1e-4; plus 1e-9 relative for the sums of √2 in either program.
    pub tolerance: f64,
}

/// Why a `.scen` file cannot be read: bad input (exit 2), every message names the line.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScenError {
    #[error("line {line}: {reason}")]
    Line { line: usize, reason: String },
    #[error("no 'version' header")]
    NoHeader,
    #[error("{reason}")]
    Read { reason: String },
}

/// The tolerance of an optimum printed as `text` (see [`ScenLine::tolerance`]).
pub fn printed_tolerance(text: &str, optimal: f64) -> f64 {
    let decimals = text
        .split_once(['e', 'E'])
        .map_or(text, |(m, _)| m)
        .split_once('.')
        .map_or(0, |(_, d)| d.len())
        .min(300) as i32;
    10f64.powi(-decimals).max(1e-4) + 1e-9 * optimal.abs().max(1.0)
}

/// Parses a `.scen` file: `version 1`, then tab-separated
/// `bucket map width height start_x start_y goal_x goal_y optimal_length`. An optimum that is
/// not a finite number ≥ 0 is an error; [`validate`] checks the lines against the map.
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
        let bad = |reason: String| ScenError::Line {
            line: i + 1,
            reason,
        };
        if f.len() < 9 {
            return Err(bad(format!("expected 9 fields, found {}", f.len())));
        }
        // bucket, map name, then the 7 numbers.
        let f = &f[2..9];
        let n = |k: usize, what: &str| {
            f[k].parse::<usize>().map_err(|_| {
                bad(format!(
                    "{what} '{}' is not a whole number",
                    f[k].escape_debug()
                ))
            })
        };
        let optimal: f64 = f[6].parse().map_err(|_| {
            bad(format!(
                "optimal length '{}' is not a number",
                f[6].escape_debug()
            ))
        })?;
        if !(optimal.is_finite() && optimal >= 0.0) {
            return Err(bad(format!(
                "optimal length {} is not a finite length ≥ 0",
                crate::units::fmt_num(optimal)
            )));
        }
        out.push(ScenLine {
            line: i + 1,
            map_size: (n(0, "map width")?, n(1, "map height")?),
            start: (n(2, "start x")?, n(3, "start y")?),
            goal: (n(4, "goal x")?, n(5, "goal y")?),
            optimal,
            tolerance: printed_tolerance(f[6], optimal),
        });
    }
    Ok(out)
}

/// Checks `lines` against the map of `width` × `height` cells: each line's stated map size
/// must be the map's, and its start and goal must lie on the map. Bad input, naming the line.
pub fn validate(lines: &[ScenLine], width: usize, height: usize) -> Result<(), ScenError> {
    for l in lines {
        let bad = |reason: String| ScenError::Line {
            line: l.line,
            reason,
        };
        if l.map_size != (width, height) {
            return Err(bad(format!(
                "the line is for a {}×{} map, the map file is {width}×{height}",
                l.map_size.0, l.map_size.1
            )));
        }
        for (what, (x, y)) in [("start", l.start), ("goal", l.goal)] {
            if x >= width || y >= height {
                return Err(bad(format!(
                    "{what} ({x}, {y}) is outside the {width}×{height} map (x < {width}, y < {height})"
                )));
            }
        }
    }
    Ok(())
}

/// Reads and parses the `.scen` file `path` (a regular file of at most `max_bytes`), then
/// [`validate`]s it against the map of `width` × `height` cells.
pub fn load_scen(
    path: &std::path::Path,
    max_bytes: u64,
    width: usize,
    height: usize,
) -> Result<Vec<ScenLine>, ScenError> {
    let bytes = crate::map::read_input(path, max_bytes).map_err(|e| ScenError::Read {
        reason: e.to_string(),
    })?;
    let text = String::from_utf8(bytes).map_err(|e| ScenError::Read {
        reason: format!(
            "{}: not UTF-8 text (invalid byte at offset {})",
            path.display(),
            e.utf8_error().valid_up_to()
        ),
    })?;
    let lines = parse_scen(&text)?;
    validate(&lines, width, height)?;
    Ok(lines)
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
    // Rows from the bottom; a row off the map stays off it (never clamped onto the last row).
    let flip = |(x, y): (usize, usize)| (x, grid.height.checked_sub(1 + y).unwrap_or(usize::MAX));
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

#[cfg(test)]
mod tests {
    use super::*;

    const HEAD: &str = "version 1\n";

    #[test]
    fn the_tolerance_covers_the_printed_digits() {
        let l = parse_scen(&format!("{HEAD}0\tm.map\t8\t8\t1\t1\t2\t2\t284.764\n")).unwrap();
        assert!((284.764502 - l[0].optimal).abs() <= l[0].tolerance);
        assert!((284.7651 - l[0].optimal).abs() > l[0].tolerance);
        let l = parse_scen(&format!("{HEAD}0\tm.map\t8\t8\t1\t1\t2\t2\t3.82843\n")).unwrap();
        assert!((1.0 + 2.0 * 2f64.sqrt() - l[0].optimal).abs() <= l[0].tolerance);
        // Eight decimals: 1e-4 is the floor.
        let l = parse_scen(&format!("{HEAD}0\tm.map\t8\t8\t1\t1\t2\t2\t1.41421356\n")).unwrap();
        assert!(l[0].tolerance < 1.0001e-4 && l[0].tolerance >= 1e-4);
        assert_eq!(l[0].line, 2);
        assert_eq!(l[0].map_size, (8, 8));
    }

    #[test]
    fn bad_rows_are_errors_naming_the_line() {
        for bad in ["nan", "inf", "-1", "x"] {
            let e =
                parse_scen(&format!("{HEAD}\n0\tm.map\t8\t8\t1\t1\t2\t2\t{bad}\n")).unwrap_err();
            assert!(e.to_string().starts_with("line 3: optimal length"), "{e}");
        }
        let text = format!("{HEAD}0\tm.map\t8\t8\t1\t1\t2\t2\t1\n0\tm.map\t8\t8\t1\t8\t2\t2\t1\n");
        let lines = parse_scen(&text).unwrap();
        let e = validate(&lines, 8, 8).unwrap_err().to_string();
        assert!(
            e.contains("line 3") && e.contains("start (1, 8) is outside the 8×8 map"),
            "{e}"
        );
        let e = validate(&lines[..1], 8, 9).unwrap_err().to_string();
        assert!(
            e.contains("line 2") && e.contains("8×8 map, the map file is 8×9"),
            "{e}"
        );
        assert!(validate(&lines[..1], 8, 8).is_ok());
        let e = parse_scen(&format!("{HEAD}0\tm.map\t8\t8\t-1\t1\t2\t2\t1\n")).unwrap_err();
        assert!(e.to_string().contains("start x '-1'"), "{e}");
    }

    #[test]
    fn the_shipped_files_validate_against_their_maps() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/movingai");
        for (name, w, h) in [("den312d", 65, 81), ("Berlin_0_256", 256, 256)] {
            let lines = load_scen(&dir.join(format!("{name}.map.scen")), 1 << 28, w, h).unwrap();
            assert!(!lines.is_empty());
            assert!(load_scen(&dir.join(format!("{name}.map.scen")), 1 << 28, w + 1, h).is_err());
        }
        let e = load_scen(std::path::Path::new("/dev/zero"), 1 << 20, 1, 1).unwrap_err();
        assert!(e.to_string().contains("character device"), "{e}");
    }
}
