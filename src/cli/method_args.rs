//! The method's flags shared by `plan`, `replan`, `render`, `compare` and `bench`, checked
//! into one [`MethodConfig`].

use clap::{Args, ValueEnum};

use super::optimizer_args::OptimizerArgs;
use super::{Failure, Resolved, bad};
use crate::pipeline::MethodConfig;
use crate::smooth::SmoothParams;

/// Stages 4–6: corridors, optimiser, curvature bound and headings.
#[derive(Debug, Args)]
pub(super) struct MethodArgs {
    /// How many corridors of distinct homotopy classes to optimise, the Dijkstra route first.
    #[arg(long, default_value_t = MethodConfig::DEFAULT_CORRIDORS)]
    pub corridors: usize,
    #[command(flatten)]
    pub optimizer: OptimizerArgs,
    /// Curvature bound κ_max of the Bezier trajectory, 1/m.
    #[arg(long, default_value_t = SmoothParams::DEFAULT_MAX_CURVATURE, allow_hyphen_values = true)]
    pub max_curvature: f64,
    /// Robot heading at the start, radians (0 = +x, counter-clockwise); default: along the path.
    #[arg(long, allow_hyphen_values = true)]
    pub start_heading: Option<f64>,
    /// Heading at the goal, radians; default: along the path.
    #[arg(long, allow_hyphen_values = true)]
    pub goal_heading: Option<f64>,
    /// The paper's pipeline as published: ε as given (default the robot diameter) for every
    /// obstacle, no refinement of the mDP polygons, no tightening against the pixels.
    #[arg(long)]
    pub paper: bool,
}

impl MethodArgs {
    /// The configuration these flags and the resolved scenario ask for.
    pub(super) fn resolve(&self, resolved: &Resolved) -> Result<MethodConfig, Failure> {
        let mut c = resolved.method_config();
        c.corridors = self.corridors;
        c.optimizer = self.optimizer.resolve()?;
        c.seed = self.optimizer.seed;
        c.smooth.max_curvature = self.max_curvature;
        c.smooth.start_heading = self.start_heading;
        c.smooth.goal_heading = self.goal_heading;
        c.paper |= self.paper;
        check(&c)?;
        Ok(c)
    }
}

/// [`MethodConfig::validate`] with the flag named.
pub(super) fn check(c: &MethodConfig) -> Result<(), Failure> {
    c.validate().map_err(|e| bad(format!("--{e}")))
}

/// `--reference`: which yardstick a run is measured against (evaluation, not the method).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, ValueEnum)]
pub(super) enum ReferenceArg {
    /// The exact bracket in the pixel model (design.md §1) and the configuration-space optimum.
    #[default]
    Exact,
    /// Only the configuration-space optimum (the method's own optimum).
    Cspace,
    /// No yardstick.
    Off,
}

/// The exact reference of `map` for radius `r` when `which` asks for it and the prepared
/// map has none of its own (`--paper`), and its build time (ms). `None` for R = 0 (the exact
/// model needs a disc).
pub(super) fn exact_reference(
    which: ReferenceArg,
    prepared: &crate::pipeline::Prepared,
    map: &crate::map::OccupancyMap,
    r: f64,
) -> (Option<crate::reference::ExactReference>, f64) {
    if which != ReferenceArg::Exact || prepared.exact.is_some() {
        return (None, 0.0);
    }
    let t = std::time::Instant::now();
    let reference = crate::reference::ExactReference::new(map, r).ok();
    (reference, t.elapsed().as_secs_f64() * 1e3)
}

/// The yardsticks of one query: the corridor optima and the configuration-space optimum
/// (unless `which` is off), with the exact bracket when there is an exact reference.
pub(super) fn evaluate(
    which: ReferenceArg,
    prepared: &crate::pipeline::Prepared,
    exact: Option<&crate::reference::ExactReference>,
    query: crate::map::Query,
    routes: &[crate::route::Corridor],
) -> crate::pipeline::Evaluation {
    let e = match which {
        ReferenceArg::Off => crate::pipeline::evaluate_corridors(prepared, routes),
        _ => crate::pipeline::evaluate(prepared, query, routes),
    };
    match exact.or(prepared.exact.as_ref()) {
        Some(x) if which == ReferenceArg::Exact => e.with_exact(x, query),
        _ => e,
    }
}
