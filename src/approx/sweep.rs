//! The ε sweep of the paper's Tables 1–2 (§6.1): vertex count and redundant-area ratio of the
//! mDP polygons for a range of tolerances, and the ε intervals over which the vertex count stays
//! the same ("the interval range of ε represents the approximate polygonal obstacle stability").

use super::{ApproxError, ApproxObstacle, approximate_obstacle, check_epsilon, totals};
use crate::geometry::Rect;
use crate::map::TracedObstacle;

/// Most ε values one sweep evaluates.
pub const MAX_SWEEP_STEPS: usize = 100_000;

/// A range of tolerances `from..to` in steps of `step` (metres), written `A..B[:STEP]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EpsilonRange {
    pub from: f64,
    pub to: f64,
    pub step: f64,
}

impl EpsilonRange {
    /// Default step when `:STEP` is left out, m (the resolution of Table 2).
    pub const DEFAULT_STEP: f64 = 0.01;

    pub fn new(from: f64, to: f64, step: f64) -> Result<Self, String> {
        let r = Self { from, to, step };
        if check_epsilon(from).is_err() || !to.is_finite() || to < from {
            return Err(format!("need 0 < A ≤ B for A..B, got {from}..{to}"));
        }
        if !(step.is_finite() && step > 0.0) {
            return Err(format!("step must be > 0, got {step}"));
        }
        if r.len() > MAX_SWEEP_STEPS {
            return Err(format!(
                "{from}..{to}:{step} has {} values, at most {MAX_SWEEP_STEPS} are allowed",
                r.len()
            ));
        }
        Ok(r)
    }

    /// Number of values.
    pub fn len(&self) -> usize {
        ((self.to - self.from) / self.step + 1e-9).floor() as usize + 1
    }

    pub fn is_empty(&self) -> bool {
        false
    }

    /// The values, computed as `from + i·step` (no accumulated round-off) and rounded to 1e-9.
    pub fn values(&self) -> Vec<f64> {
        (0..self.len())
            .map(|i| ((self.from + i as f64 * self.step) * 1e9).round() / 1e9)
            .collect()
    }
}

impl std::str::FromStr for EpsilonRange {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let (range, step) = match s.split_once(':') {
            Some((r, st)) => (r, Some(st)),
            None => (s, None),
        };
        let num = |v: &str| {
            v.trim()
                .parse::<f64>()
                .map_err(|_| format!("'{v}' is not a number (expected A..B[:STEP])"))
        };
        let (from, to) = match range.split_once("..") {
            Some((a, b)) => (num(a)?, num(b)?),
            None => {
                let v = num(range)?;
                (v, v)
            }
        };
        let step = step.map(num).transpose()?.unwrap_or(Self::DEFAULT_STEP);
        Self::new(from, to, step)
    }
}

/// The measures at one ε.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SweepRow {
    pub epsilon: f64,
    pub mdp_vertices: usize,
    pub dp_vertices: usize,
    pub redundant_area_ratio: f64,
}

/// A maximal run of ε values with the same mDP vertex count (one row of Table 2).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct StableInterval {
    pub vertices: usize,
    pub epsilon_from: f64,
    pub epsilon_to: f64,
    /// `epsilon_to − epsilon_from`, as Table 2 reports it.
    pub width: f64,
    /// Ratio at the interval's first ε.
    pub redundant_area_ratio: f64,
}

/// A sweep over a whole map (totals and each obstacle) or over one obstacle.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Sweep {
    /// `None`: totals over all obstacles; `Some(k)`: obstacle k (largest first).
    pub obstacle: Option<usize>,
    /// Rows of the total (or of the one obstacle).
    pub rows: Vec<SweepRow>,
    /// Rows of each obstacle, indexed like the obstacles (only obstacle k for `Some(k)`).
    pub per_obstacle: Vec<Vec<SweepRow>>,
    pub intervals: Vec<StableInterval>,
}

/// Runs the sweep. `obstacle` selects one obstacle (index into `obstacles`, largest first).
/// `on_step` sees the approximations at each ε (e.g. to record them).
pub fn sweep(
    obstacles: &[TracedObstacle],
    obstacle: Option<usize>,
    range: &EpsilonRange,
    map: &Rect,
    mut on_step: impl FnMut(f64, &[ApproxObstacle]),
) -> Result<Sweep, ApproxError> {
    let chosen: Vec<&TracedObstacle> = match obstacle {
        Some(k) => obstacles.get(k).into_iter().collect(),
        None => obstacles.iter().collect(),
    };
    let mut rows = Vec::new();
    let mut per_obstacle = vec![Vec::new(); chosen.len()];
    for eps in range.values() {
        let approx = chosen
            .iter()
            .map(|o| approximate_obstacle(o, eps, map))
            .collect::<Result<Vec<_>, _>>()?;
        for (k, a) in approx.iter().enumerate() {
            per_obstacle[k].push(row(eps, std::slice::from_ref(a)));
        }
        rows.push(row(eps, &approx));
        on_step(eps, &approx);
    }
    let intervals = stable_intervals(&rows);
    Ok(Sweep {
        obstacle,
        rows,
        per_obstacle,
        intervals,
    })
}

fn row(epsilon: f64, approx: &[ApproxObstacle]) -> SweepRow {
    let (mdp_vertices, redundant_area_ratio) = totals(approx);
    SweepRow {
        epsilon,
        mdp_vertices,
        dp_vertices: approx.iter().map(ApproxObstacle::dp_vertices).sum(),
        redundant_area_ratio,
    }
}

/// Groups consecutive rows with equal vertex counts.
pub fn stable_intervals(rows: &[SweepRow]) -> Vec<StableInterval> {
    let mut out: Vec<StableInterval> = Vec::new();
    for r in rows {
        match out.last_mut() {
            Some(last) if last.vertices == r.mdp_vertices => {
                last.epsilon_to = r.epsilon;
                last.width = ((last.epsilon_to - last.epsilon_from) * 1e9).round() / 1e9;
            }
            _ => out.push(StableInterval {
                vertices: r.mdp_vertices,
                epsilon_from: r.epsilon,
                epsilon_to: r.epsilon,
                width: 0.0,
                redundant_area_ratio: r.redundant_area_ratio,
            }),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_parse_with_and_without_step() {
        let r: EpsilonRange = "0.5..0.6".parse().unwrap();
        assert_eq!(r.len(), 11);
        assert_eq!(r.values()[10], 0.6);
        let r: EpsilonRange = "0.2..3:0.2".parse().unwrap();
        assert_eq!(r.values().len(), 15);
        assert_eq!("1".parse::<EpsilonRange>().unwrap().len(), 1);
        for bad in [
            "0..1",
            "-1..1",
            "2..1",
            "a..b",
            "1..2:0",
            "nan..1",
            "1e-9..1e9:1e-9",
        ] {
            assert!(bad.parse::<EpsilonRange>().is_err(), "{bad}");
        }
    }

    #[test]
    fn intervals_group_equal_counts() {
        let mk = |e: f64, v: usize| SweepRow {
            epsilon: e,
            mdp_vertices: v,
            dp_vertices: v,
            redundant_area_ratio: e,
        };
        let rows = [mk(0.1, 9), mk(0.2, 9), mk(0.3, 7), mk(0.4, 7), mk(0.5, 7)];
        let iv = stable_intervals(&rows);
        assert_eq!(iv.len(), 2);
        assert_eq!(
            (iv[1].epsilon_from, iv[1].epsilon_to, iv[1].width),
            (0.3, 0.5, 0.2)
        );
    }
}
