//! The query of a run: `--start`/`--goal`, or the scenario's `--query I`, checked against the
//! map (inside it, and ≥ R from every occupied pixel square).

use super::{Failure, Resolved, bad};
use crate::geometry::Point;
use crate::map::{OccupancyMap, Query};

/// `--start`/`--goal` if given, else the scenario's query `index`, else its first (`None`
/// when it has none).
pub(super) fn select_query(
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
            p.x, p.y, b.min.x, b.max.x, b.min.y, b.max.y
        )));
    }
    let clearance = map.clearance(p, r.max(map.resolution()));
    if clearance == 0.0 || clearance < r {
        return Err(bad(format!(
            "{what} ({}, {}) is inside an obstacle or the wall for robot radius {r} m (clearance {clearance:.3} m)",
            p.x, p.y
        )));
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
