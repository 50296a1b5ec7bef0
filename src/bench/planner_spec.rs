//! The planners a bench compares, named as on the command line: the paper's method with one of
//! its optimisers (`isoa`, `soa`, `exact`; `isoa@0.2` with the mDP tolerance ε = 0.2 m instead
//! of the scenario's), or a baseline, grid baselines with their cell side (`astar@0.1` =
//! 8-connected A* on 0.1 m cells; `astar` = 1 m cells, the paper's grid).

use std::fmt;
use std::str::FromStr;

use crate::baselines::Baseline;

/// One planner of a bench.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PlannerSpec {
    /// Maklink corridors, the named optimiser, Bezier smoothing, certification; with its own
    /// mDP tolerance ε (m), or the scenario's.
    Method {
        optimizer: MethodOptimizer,
        epsilon: Option<f64>,
    },
    /// A grid baseline on cells of `cell` metres.
    Grid { baseline: Baseline, cell: f64 },
    /// RRT or BIT* in the continuous space.
    Sampling(Baseline),
}

/// The optimiser of the paper's method (stage 5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum MethodOptimizer {
    Isoa,
    Soa,
    Exact,
}

impl MethodOptimizer {
    /// The optimiser with its default parameters.
    pub fn optimizer(self) -> crate::optimize::Optimizer {
        use crate::optimize::{Optimizer, seagull::SeagullParams};
        match self {
            MethodOptimizer::Isoa => Optimizer::Isoa(SeagullParams::isoa()),
            MethodOptimizer::Soa => Optimizer::Soa(SeagullParams::soa()),
            MethodOptimizer::Exact => Optimizer::Exact,
        }
    }
}

/// The default cell side of the grid baselines, m (the paper's 1 m grid).
pub const DEFAULT_CELL: f64 = 1.0;

/// The planners `gullpath bench` runs by default: the method with each optimiser (iSOA and
/// the exact optimiser also at ε = 0.2 m, where the mDP polygons add far less area than at the
/// paper's ε = robot diameter), the grid baselines on the paper's 1 m grid, A* also on 0.1 m
/// cells, D* Lite also on 0.1 m cells (on 1 m cells the start is often blocked, and then
/// there is no repair to time), and the sampling planners.
pub const DEFAULT_PLANNERS: &str = "isoa,soa,exact,isoa@0.2,exact@0.2,astar,astar@0.1,bidir-astar,dstar-lite,dstar-lite@0.1,bfs,rrt,bitstar";

impl PlannerSpec {
    /// Whether this is the paper's method.
    pub fn is_method(&self) -> bool {
        matches!(self, PlannerSpec::Method { .. })
    }

    /// The per-map preparation this planner needs: the Maklink model, a grid of one cell side,
    /// or nothing.
    pub fn preparation(&self) -> Preparation {
        match *self {
            PlannerSpec::Method { epsilon, .. } => Preparation::Maklink { epsilon },
            PlannerSpec::Grid { cell, .. } => Preparation::Grid { cell },
            PlannerSpec::Sampling(_) => Preparation::None,
        }
    }

    /// Parses a comma-separated list (`isoa,astar@0.1,bitstar`), rejecting duplicates.
    pub fn parse_list(text: &str) -> Result<Vec<PlannerSpec>, String> {
        let mut out: Vec<PlannerSpec> = Vec::new();
        for item in text.split(',').map(str::trim) {
            if item.is_empty() {
                return Err(format!("empty planner name in {text:?}"));
            }
            let spec: PlannerSpec = item.parse()?;
            if out.contains(&spec) {
                return Err(format!("planner {spec} is listed twice"));
            }
            out.push(spec);
        }
        Ok(out)
    }
}

/// What a planner builds once per map.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Preparation {
    /// Contours, mDP polygons (at this ε, or the scenario's), configuration space, Maklink
    /// decomposition.
    Maklink {
        epsilon: Option<f64>,
    },
    /// An 8-connected grid of this cell side, blocked within R of the obstacles.
    Grid {
        cell: f64,
    },
    None,
}

impl fmt::Display for Preparation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Preparation::Maklink { epsilon: None } => write!(f, "maklink"),
            Preparation::Maklink { epsilon: Some(e) } => write!(f, "maklink@{e}"),
            Preparation::Grid { cell } => write!(f, "grid@{cell}"),
            Preparation::None => write!(f, "none"),
        }
    }
}

impl fmt::Display for PlannerSpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PlannerSpec::Method { optimizer, epsilon } => {
                let name = match optimizer {
                    MethodOptimizer::Isoa => "isoa",
                    MethodOptimizer::Soa => "soa",
                    MethodOptimizer::Exact => "exact",
                };
                match epsilon {
                    Some(e) => write!(f, "{name}@{e}"),
                    None => write!(f, "{name}"),
                }
            }
            PlannerSpec::Grid { baseline, cell } if *cell == DEFAULT_CELL => {
                write!(f, "{}", baseline.name())
            }
            PlannerSpec::Grid { baseline, cell } => write!(f, "{}@{cell}", baseline.name()),
            PlannerSpec::Sampling(b) => write!(f, "{}", b.name()),
        }
    }
}

impl FromStr for PlannerSpec {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let (name, cell) = match s.split_once('@') {
            Some((n, c)) => {
                let cell: f64 = c.parse().map_err(|_| {
                    format!("planner {s:?}: the cell side or ε after @ is not a number")
                })?;
                if !(cell.is_finite() && (0.01..=100.0).contains(&cell)) {
                    return Err(format!(
                        "planner {s:?}: the cell side or ε must be in [0.01, 100] m"
                    ));
                }
                (n, Some(cell))
            }
            None => (s, None),
        };
        let method = match name {
            "isoa" => Some(MethodOptimizer::Isoa),
            "soa" => Some(MethodOptimizer::Soa),
            "exact" => Some(MethodOptimizer::Exact),
            _ => None,
        };
        if let Some(optimizer) = method {
            return Ok(PlannerSpec::Method {
                optimizer,
                epsilon: cell,
            });
        }
        let baseline = Baseline::ALL
            .into_iter()
            .find(|b| b.name() == name)
        .ok_or_else(|| {
            format!(
                "unknown planner {name:?} (isoa, soa, exact, astar, bidir-astar, dstar-lite, bfs, rrt, bitstar; grid ones as NAME@CELL)"
            )
        })?;
        if baseline.on_grid() {
            Ok(PlannerSpec::Grid {
                baseline,
                cell: cell.unwrap_or(DEFAULT_CELL),
            })
        } else if cell.is_some() {
            Err(format!(
                "planner {s:?}: only grid planners (@CELL) and the method (@ε) take @"
            ))
        } else {
            Ok(PlannerSpec::Sampling(baseline))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        let list = PlannerSpec::parse_list(DEFAULT_PLANNERS).unwrap();
        assert_eq!(list.len(), 13);
        let text: Vec<String> = list.iter().map(|p| p.to_string()).collect();
        assert_eq!(text.join(","), DEFAULT_PLANNERS);
        assert_eq!(
            "astar@0.1".parse::<PlannerSpec>().unwrap(),
            PlannerSpec::Grid {
                baseline: Baseline::Astar,
                cell: 0.1
            }
        );
        assert_eq!(
            "astar@1".parse::<PlannerSpec>().unwrap().to_string(),
            "astar"
        );
        assert_eq!(
            "isoa@0.2".parse::<PlannerSpec>().unwrap(),
            PlannerSpec::Method {
                optimizer: MethodOptimizer::Isoa,
                epsilon: Some(0.2)
            }
        );
    }

    #[test]
    fn bad_names_are_rejected() {
        for bad in [
            "", "dijkstra", "isoa@0", "rrt@0.5", "astar@x", "astar@0", "astar@-1",
        ] {
            assert!(PlannerSpec::parse_list(bad).is_err(), "{bad}");
        }
        assert!(PlannerSpec::parse_list("astar,astar@1").is_err());
    }
}
