//! The query of a run: `--start`/`--goal`, or the scenario's `--query I`, checked against the
//! map (inside it, and ≥ R from every occupied pixel square).

use clap::Args;

use super::{Failure, Resolved, bad};
use crate::geometry::Point;
use crate::map::{OccupancyMap, Query};
use crate::units::fmt_num;

/// The query flags of the subcommands that plan one query of a scenario or any start and goal
/// (`plan`, `replan`, `render`), defined once so they read and behave the same in each.
#[derive(Debug, Args)]
pub(super) struct QueryArgs {
    /// Which of the scenario's queries (0-based; default the first).
    #[arg(long, conflicts_with_all = ["start", "goal"], allow_negative_numbers = true)]
    pub query: Option<usize>,
    /// Start X,Y in metres (with --goal), e.g. for a plain map.
    #[arg(long, requires = "goal", allow_hyphen_values = true)]
    pub start: Option<String>,
    /// Goal X,Y in metres (with --start).
    #[arg(long, requires = "start", allow_hyphen_values = true)]
    pub goal: Option<String>,
}

impl QueryArgs {
    /// The query these flags ask for on `resolved` ([`select_query`]).
    pub(super) fn select(&self, resolved: &Resolved) -> Result<Option<Query>, Failure> {
        select_query(
            resolved,
            self.start.as_deref(),
            self.goal.as_deref(),
            self.query,
        )
    }
}

/// `--start`/`--goal` if given, else the scenario's query `index`, else its first (`None`
/// when it has none).
fn select_query(
    resolved: &Resolved,
    start: Option<&str>,
    goal: Option<&str>,
    index: Option<usize>,
) -> Result<Option<Query>, Failure> {
    Ok(match (start, goal, index) {
        (Some(s), Some(g), _) => Some(Query {
            start: parse_point(s).map_err(|e| bad(format!("--start: {e}")))?,
            goal: parse_point(g).map_err(|e| bad(format!("--goal: {e}")))?,
        }),
        (_, _, Some(i)) => Some(scenario_query(resolved, i)?),
        _ => resolved.scenario.queries.first().copied(),
    })
}

/// The scenario's query `i`, or an error naming `--query`.
pub(super) fn scenario_query(resolved: &Resolved, i: usize) -> Result<Query, Failure> {
    let n = resolved.scenario.queries.len();
    resolved.scenario.queries.get(i).copied().ok_or_else(|| {
        bad(format!(
            "--query {i}: the scenario has {n} queries (0..{n})"
        ))
    })
}

/// Checks that both ends of `q` are valid robot positions for radius `r`.
pub(super) fn check_query(map: &OccupancyMap, q: Query, r: f64) -> Result<(), Failure> {
    check_position(map, q.start, r, "start")?;
    check_position(map, q.goal, r, "goal")
}

/// Checks that `p` is a valid robot position: inside the map and ≥ R from every obstacle.
pub(super) fn check_position(
    map: &OccupancyMap,
    p: Point,
    r: f64,
    what: &str,
) -> Result<(), Failure> {
    let b = map.bounds();
    if !b.contains(p) {
        return Err(bad(format!(
            "{what} ({}, {}) is outside the map [{}, {}] × [{}, {}] m",
            fmt_num(p.x),
            fmt_num(p.y),
            fmt_num(b.min.x),
            fmt_num(b.max.x),
            fmt_num(b.min.y),
            fmt_num(b.max.y)
        )));
    }
    let clearance = map.clearance(p, r.max(map.resolution()));
    if clearance == 0.0 || clearance < r {
        return Err(bad(format!(
            "{what} ({}, {}) is inside an obstacle or the wall for robot radius {} m (clearance {clearance:.3} m)",
            fmt_num(p.x),
            fmt_num(p.y),
            fmt_num(r)
        )));
    }
    Ok(())
}

/// Checks an obstacle added after the first plan (`name` labels it): a simple polygon of
/// finite points with an area. The method and every `--planner` use this one check.
pub(super) fn check_obstacle(name: &str, ring: &[Point]) -> Result<(), Failure> {
    use crate::geometry::{EPS, ring_is_simple};
    if let Some(p) = ring.iter().find(|p| !p.is_finite()) {
        return Err(bad(format!(
            "{name}: ({}, {}) is not a finite point",
            fmt_num(p.x),
            fmt_num(p.y)
        )));
    }
    if !ring_is_simple(ring, EPS) {
        return Err(bad(format!(
            "{name} is not a simple polygon: it needs at least 3 distinct points, an area, and edges that do not cross"
        )));
    }
    Ok(())
}

/// Checks that the obstacle `ring` (`name` labels it) leaves the query's start and goal valid
/// robot positions: at least R from it.
pub(super) fn check_clear_of(name: &str, ring: &[Point], q: Query, r: f64) -> Result<(), Failure> {
    let poly = crate::geometry::Polygon::new(ring.to_vec(), vec![]);
    for (what, p) in [("start", q.start), ("goal", q.goal)] {
        let d = crate::geometry::distance_segment_polygon(p, p, &poly);
        if d < r || d == 0.0 {
            return Err(bad(format!(
                "{name} covers the {what} ({}, {}): it comes within {} m of it, closer than the robot radius {} m",
                fmt_num(p.x),
                fmt_num(p.y),
                fmt_num(d),
                fmt_num(r)
            )));
        }
    }
    Ok(())
}

/// Parses `X,Y` in metres.
pub(super) fn parse_point(s: &str) -> Result<Point, String> {
    let (x, y) = s
        .split_once(',')
        .ok_or_else(|| format!("'{s}' is not a point X,Y"))?;
    let num = |v: &str| {
        v.trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| format!("'{s}' is not a point X,Y of finite numbers"))
    };
    Ok(Point::new(num(x)?, num(y)?))
}

/// A query as a recording's name says it: `q{i}` for the scenario's query `i`, else its ends.
pub(super) fn query_label(resolved: &Resolved, q: Option<Query>) -> String {
    match q {
        None => "no query".into(),
        Some(q) => match resolved.scenario.queries.iter().position(|s| *s == q) {
            Some(i) => format!("q{i}"),
            None => format!(
                "({}, {})→({}, {})",
                q.start.x, q.start.y, q.goal.x, q.goal.y
            ),
        },
    }
}

/// The properties every recording of a run carries: scenario, query, robot radius.
pub(super) fn run_info(
    name: String,
    resolved: &Resolved,
    q: Option<Query>,
) -> crate::record::RunInfo {
    let query = match q {
        None => "none".to_string(),
        Some(p) => format!(
            "{}: ({}, {}) → ({}, {})",
            query_label(resolved, q),
            p.start.x,
            p.start.y,
            p.goal.x,
            p.goal.y
        ),
    };
    crate::record::RunInfo::new(name)
        .with("scenario", &resolved.scenario.name)
        .with("query", query)
        .with("robot_radius_m", resolved.robot_radius)
        .with("version", env!("CARGO_PKG_VERSION"))
}
