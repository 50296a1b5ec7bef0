//! The optimiser's command-line flags (stage 5), checked into an [`Optimizer`].

use clap::{Args, ValueEnum};

use super::{Failure, bad};
use crate::optimize::Optimizer;
use crate::optimize::seagull::{BoundHandling, ControlFactor, Mutation, SeagullParams, Spiral};

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(super) enum OptimizerKind {
    /// The paper's improved seagull optimisation (§4.2).
    Isoa,
    /// The original seagull optimisation (Dhiman & Kumar 2019).
    Soa,
    /// The exact corridor optimum (string pulling).
    Exact,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(super) enum Switch {
    On,
    Off,
}

/// Stage-5 flags; each unset seagull parameter takes the chosen optimiser's default.
#[derive(Debug, Args)]
pub(super) struct OptimizerArgs {
    /// How the waypoints are moved along their Maklink lines.
    #[arg(long, value_enum, default_value = "isoa")]
    optimizer: OptimizerKind,
    /// Seed of every random choice (same seed, same result).
    #[arg(long, default_value_t = crate::pipeline::MethodConfig::DEFAULT_SEED)]
    pub seed: u64,
    /// Search agents (SOA default 30, iSOA 5).
    #[arg(long)]
    population: Option<usize>,
    /// Iterations (default 100).
    #[arg(long)]
    iterations: Option<usize>,
    /// f_c of the control factor, Eqs. (4) and (6) (default 2).
    #[arg(long)]
    fc: Option<f64>,
    /// u of the spiral r = u·e^{kv} (default 1).
    #[arg(long, allow_hyphen_values = true)]
    spiral_u: Option<f64>,
    /// v of the spiral r = u·e^{kv} (default 1).
    #[arg(long, allow_hyphen_values = true)]
    spiral_v: Option<f64>,
    /// Use the spiral factor as written, or divided by its peak (default literal).
    #[arg(long, value_enum)]
    spiral: Option<SpiralArg>,
    /// Control factor schedule: Eq. (4) or Eq. (6) (SOA default linear, iSOA nonlinear).
    #[arg(long, value_enum)]
    control: Option<ControlArg>,
    /// iSOA's personal-best memory, Eq. (7) (SOA off, iSOA on).
    #[arg(long, value_enum)]
    memory: Option<Switch>,
    /// Inertia weight W0:W1 (linear from W0 to W1), or `off` (iSOA default 0.9:0.4).
    #[arg(long)]
    inertia: Option<String>,
    /// Mutants of the best tried per iteration; 0 switches the mutation off (iSOA default 30).
    #[arg(long)]
    mutation_trials: Option<usize>,
    /// Initial mutation step σ in units of γ (default 0.1).
    #[arg(long)]
    mutation_sigma: Option<f64>,
    /// Share of block mutants (default 0.8).
    #[arg(long)]
    block_share: Option<f64>,
    /// How positions outside [0, 1] are brought back (default clamp).
    #[arg(long, value_enum)]
    bounds: Option<BoundsArg>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(super) enum SpiralArg {
    Literal,
    Normalized,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(super) enum ControlArg {
    Linear,
    Nonlinear,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(super) enum BoundsArg {
    Clamp,
    Reflect,
}

impl OptimizerArgs {
    /// The optimiser these flags ask for, or a one-line error naming the flag.
    pub(super) fn resolve(&self) -> Result<Optimizer, Failure> {
        let mut p = match self.optimizer {
            OptimizerKind::Exact => return Ok(Optimizer::Exact),
            OptimizerKind::Isoa => SeagullParams::isoa(),
            OptimizerKind::Soa => SeagullParams::soa(),
        };
        if let Some(n) = self.population {
            p.population = n;
        }
        if let Some(n) = self.iterations {
            p.iterations = n;
        }
        if !(1..=100_000).contains(&p.population) {
            return Err(bad(format!(
                "--population must be between 1 and 100000, got {}",
                p.population
            )));
        }
        if !(1..=1_000_000).contains(&p.iterations) {
            return Err(bad(format!(
                "--iterations must be between 1 and 1000000, got {}",
                p.iterations
            )));
        }
        let finite = |name: &str, v: f64, lo: f64, hi: f64| {
            if v.is_finite() && (lo..=hi).contains(&v) {
                Ok(v)
            } else {
                Err(bad(format!("{name} must be in [{lo}, {hi}], got {v}")))
            }
        };
        if let Some(v) = self.fc {
            p.fc = finite("--fc", v, 0.0, 100.0)?;
        }
        if let Some(v) = self.spiral_u {
            p.spiral_u = finite("--spiral-u", v, -100.0, 100.0)?;
        }
        if let Some(v) = self.spiral_v {
            p.spiral_v = finite("--spiral-v", v, -10.0, 10.0)?;
        }
        if let Some(s) = self.spiral {
            p.spiral = match s {
                SpiralArg::Literal => Spiral::Literal,
                SpiralArg::Normalized => Spiral::Normalized,
            };
        }
        if let Some(c) = self.control {
            p.control = match c {
                ControlArg::Linear => ControlFactor::Linear,
                ControlArg::Nonlinear => ControlFactor::Nonlinear,
            };
        }
        if let Some(m) = self.memory {
            p.memory = m == Switch::On;
        }
        if let Some(text) = &self.inertia {
            p.inertia = if text == "off" {
                None
            } else {
                let (a, b) = text.split_once(':').ok_or_else(|| {
                    bad(format!("--inertia: expected W0:W1 or off, got '{text}'"))
                })?;
                let parse = |t: &str| {
                    t.trim()
                        .parse::<f64>()
                        .ok()
                        .filter(|v| v.is_finite() && (0.0..=2.0).contains(v))
                        .ok_or_else(|| {
                            bad(format!(
                                "--inertia: weights must be numbers in [0, 2], got '{text}'"
                            ))
                        })
                };
                Some((parse(a)?, parse(b)?))
            };
        }
        let mut m = p.mutation.unwrap_or(Mutation {
            sigma: 0.1,
            trials: 0,
            block_share: 0.8,
            multiscale: true,
        });
        if let Some(n) = self.mutation_trials {
            if n > 10_000 {
                return Err(bad(format!(
                    "--mutation-trials must be at most 10000, got {n}"
                )));
            }
            m.trials = n;
        }
        if let Some(v) = self.mutation_sigma {
            if !(v.is_finite() && v > 0.0 && v <= 0.5) {
                return Err(bad(format!(
                    "--mutation-sigma must be in (0, 0.5], got {v}"
                )));
            }
            m.sigma = v;
        }
        if let Some(v) = self.block_share {
            m.block_share = finite("--block-share", v, 0.0, 1.0)?;
        }
        p.mutation = (m.trials > 0).then_some(m);
        if let Some(b) = self.bounds {
            p.bounds = match b {
                BoundsArg::Clamp => BoundHandling::Clamp,
                BoundsArg::Reflect => BoundHandling::Reflect,
            };
        }
        Ok(match self.optimizer {
            OptimizerKind::Soa => Optimizer::Soa(p),
            _ => Optimizer::Isoa(p),
        })
    }
}
