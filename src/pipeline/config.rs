//! Everything the method is asked for, in one value checked once: the obstacle model (ε, R),
//! the corridors, the optimiser, the seed and the smoother. The command line, the bench and
//! the figures build a [`MethodConfig`] and hand it to [`super::plan`].

use super::{PrepareError, PrepareOptions, Prepared};
use crate::map::{Epsilon, OccupancyMap};
use crate::optimize::Optimizer;
use crate::optimize::seagull::SeagullParams;
use crate::smooth::SmoothParams;

/// The paper's method, configured.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MethodConfig {
    /// Robot radius R, m.
    pub robot_radius: f64,
    /// mDP tolerance ε: metres, or `Auto` = the robot diameter (paper §6.1).
    pub epsilon: Epsilon,
    /// Corridors optimised (distinct homotopy classes, the Dijkstra route first).
    pub corridors: usize,
    /// Stage 5's optimiser with its parameters.
    pub optimizer: Optimizer,
    /// Seed of every random choice (same seed, same result).
    pub seed: u64,
    /// Stage 6: κ_max and the optional headings.
    pub smooth: SmoothParams,
    /// The paper's pipeline as published: no refinement of the mDP polygons (stage 2b), no
    /// tightening against the pixels (stage 5b).
    pub paper: bool,
}

/// Why a configuration cannot run. Each message names the setting as the command line does
/// (`--` + the name gives the flag).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ConfigError {
    #[error("robot-radius must be a finite number ≥ 0 m, got {0}")]
    RobotRadius(f64),
    #[error("epsilon must be a finite number > 0 m, got {value}{}", if *auto { " (auto = robot diameter; give a length when the robot radius is 0)" } else { "" })]
    Epsilon { value: f64, auto: bool },
    #[error("corridors must be between 1 and {max}, got {value}", max = MethodConfig::MAX_CORRIDORS)]
    Corridors { value: usize },
    #[error("max-curvature must be a number in (0, 1e6] (1/m), got {0}")]
    MaxCurvature(f64),
    #[error("{which}-heading must be a finite angle in radians, got {value}")]
    Heading { which: &'static str, value: f64 },
    #[error(
        "population × iterations (with mutants) asks for {0:.0} evaluations per corridor; at most 1e9"
    )]
    Budget(f64),
    #[error("the map was prepared for R = {prepared} m, the configuration asks for R = {config} m")]
    RadiusMismatch { prepared: f64, config: f64 },
}

impl MethodConfig {
    /// Corridors optimised by default: the Dijkstra route and three alternatives. Measured with
    /// `examples/corridor_count.rs`: on the generated maps' 15 queries the best of the first
    /// 1 / 2 / 4 corridors is within 19.1 / 1.4 / 0.0 % of the visibility-graph optimum.
    pub const DEFAULT_CORRIDORS: usize = 4;
    /// Homotopy classes searched per corridor optimised (not with `paper`): the `corridors`
    /// kept are the Dijkstra route's class and the classes with the shortest exact corridor
    /// optimum (the funnel, microseconds each) among `CANDIDATES_PER_CORRIDOR × corridors`
    /// found in order of midpoint-route length. The midpoint route ranks classes poorly where
    /// the lines are long: on Scenario 3 after the obstacles appear, the optimum's class is the
    /// 6th by midpoint length, 1st by funnel length.
    pub const CANDIDATES_PER_CORRIDOR: usize = 2;
    /// Most corridors one run may ask for (the homotopy search is polynomial in k, not cheap).
    pub const MAX_CORRIDORS: usize = 100;
    /// The seed of the default run.
    pub const DEFAULT_SEED: u64 = 1;
    /// Upper bound of population × iterations × (1 + mutants / population), so that no setting
    /// asks for hours.
    pub const MAX_WORK: f64 = 1e9;

    /// The defaults for a robot of radius `robot_radius`: ε = auto, 4 corridors, iSOA with its
    /// defaults, seed 1, κ_max = 2.5 /m.
    pub fn new(robot_radius: f64) -> Self {
        Self {
            robot_radius,
            epsilon: Epsilon::Auto,
            corridors: Self::DEFAULT_CORRIDORS,
            optimizer: Optimizer::Isoa(SeagullParams::isoa()),
            seed: Self::DEFAULT_SEED,
            smooth: SmoothParams::new(SmoothParams::DEFAULT_MAX_CURVATURE),
            paper: false,
        }
    }

    /// ε in metres: the one place where `auto` becomes the robot diameter (paper §6.1), so
    /// every command and the bench prepare the same model for the same configuration.
    pub fn epsilon_m(&self) -> f64 {
        self.epsilon.resolve(self.robot_radius)
    }

    /// The per-map preparation this configuration asks for: stage 2b unless `paper`, no
    /// points to keep free (a caller with queries adds them to `keep_free`).
    pub fn prepare_options(&self) -> PrepareOptions {
        PrepareOptions {
            paper: self.paper,
            ..Default::default()
        }
    }

    /// [`super::prepare_with`] at this configuration's ε and R with
    /// [`Self::prepare_options`]: the method's model of `map`.
    pub fn prepare(&self, map: &OccupancyMap) -> Result<Prepared, PrepareError> {
        super::prepare_with(
            map,
            self.epsilon_m(),
            self.robot_radius,
            &self.prepare_options(),
        )
    }

    /// Checks every setting; the first bad one is the error.
    pub fn validate(&self) -> Result<(), ConfigError> {
        let r = self.robot_radius;
        if !(r.is_finite() && r >= 0.0) {
            return Err(ConfigError::RobotRadius(r));
        }
        let eps = self.epsilon_m();
        if !(eps.is_finite() && eps > 0.0) {
            return Err(ConfigError::Epsilon {
                value: eps,
                auto: self.epsilon.is_auto(),
            });
        }
        if !(1..=Self::MAX_CORRIDORS).contains(&self.corridors) {
            return Err(ConfigError::Corridors {
                value: self.corridors,
            });
        }
        let k = self.smooth.max_curvature;
        if !(k.is_finite() && k > 0.0 && k <= 1e6) {
            return Err(ConfigError::MaxCurvature(k));
        }
        for (which, v) in [
            ("start", self.smooth.start_heading),
            ("goal", self.smooth.goal_heading),
        ] {
            if let Some(value) = v.filter(|a| !a.is_finite()) {
                return Err(ConfigError::Heading { which, value });
            }
        }
        if let Optimizer::Isoa(p) | Optimizer::Soa(p) = &self.optimizer {
            let trials = p.mutation.map_or(0, |m| m.trials) as f64;
            let work =
                p.population as f64 * p.iterations as f64 * (1.0 + trials / p.population as f64);
            if work > Self::MAX_WORK {
                return Err(ConfigError::Budget(work));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_each_bad_setting_is_named() {
        let ok = MethodConfig::new(0.5);
        assert_eq!(ok.validate(), Ok(()));
        assert_eq!(ok.epsilon_m(), 1.0);
        let mut c = ok;
        c.robot_radius = f64::NAN;
        assert!(matches!(c.validate(), Err(ConfigError::RobotRadius(_))));
        let mut c = MethodConfig::new(0.0);
        assert!(
            c.validate()
                .unwrap_err()
                .to_string()
                .starts_with("epsilon must")
        );
        c.epsilon = Epsilon::Metres(0.2);
        assert_eq!(c.validate(), Ok(()));
        let mut c = ok;
        c.corridors = 0;
        assert!(
            c.validate()
                .unwrap_err()
                .to_string()
                .starts_with("corridors")
        );
        let mut c = ok;
        c.smooth.max_curvature = 0.0;
        assert!(matches!(c.validate(), Err(ConfigError::MaxCurvature(_))));
        let mut c = ok;
        c.smooth.goal_heading = Some(f64::INFINITY);
        assert!(
            c.validate()
                .unwrap_err()
                .to_string()
                .starts_with("goal-heading")
        );
        let mut c = ok;
        let mut p = SeagullParams::isoa();
        p.population = 100_000;
        p.iterations = 1_000_000;
        c.optimizer = Optimizer::Isoa(p);
        assert!(matches!(c.validate(), Err(ConfigError::Budget(_))));
    }
}
