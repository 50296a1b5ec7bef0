//! iSOA's mutation operator. §4.2 names "mutation operators" without a formula; this one is
//! built from standard parts, each cited, and measured (the optimisation issue's ablation):
//!
//! - **Elitist, greedy**: each iteration tries `trials` mutants of the global best and keeps a
//!   mutant only if it is strictly better (Higashi & Iba 2003, mutation of the best).
//! - **Coordinate mutants** (share 1 − `block_share`): each coordinate is moved by N(0, σ²)
//!   with probability 1/d, at least one — Gaussian mutation at the usual rate 1/d
//!   (Mühlenbein 1992; Bäck 1996).
//! - **Block mutants** (share `block_share`): a run of consecutive coordinates, of log-uniform
//!   length in 1..=d, is shifted by one common Cauchy(0, s) step — Cauchy mutation for its
//!   heavy tail (Yao, Liu & Lin 1999) — whose scale s = σ^U (U ∈ U[0, 1]) is log-uniform between
//!   σ and 1 (`multiscale`), so that a whole group can still jump to the far end of its lines
//!   after σ has shrunk for the fine work. Why a block: neighbouring Maklink lines often run nearly
//!   parallel a few centimetres apart (the fan of lines from one polygon vertex, or lines
//!   dropped to the same wall), and the path shortens only when such a group moves together,
//!   a direction single-coordinate and isotropic moves almost never hit. It assumes that
//!   neighbouring coordinates are related, as consecutive waypoints of a path are.
//! - **Step size** σ by Rechenberg's 1/5 success rule (Rechenberg 1973): ×1.5 after an
//!   iteration in which more than a fifth of the mutants succeeded, ×1.5^(−1/4) otherwise,
//!   kept in [1e-9, 0.5].

use rand::Rng;
use rand_chacha::ChaCha8Rng;

use super::Objective;

/// The mutation operator's parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mutation {
    /// The initial step σ, in units of γ.
    pub sigma: f64,
    /// Mutants tried per iteration.
    pub trials: usize,
    /// The share of block mutants, in [0, 1].
    pub block_share: f64,
    /// Block steps on every scale from σ to 1 (log-uniform) instead of σ alone.
    pub multiscale: bool,
}

/// What one round of mutation did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MutationRound {
    pub evaluations: usize,
    pub successes: usize,
}

impl Mutation {
    /// One round: up to `trials` mutants of `best` (value `best_value`), each kept if better;
    /// `sigma` is the current step, updated by the 1/5 rule; `bound` maps a coordinate back
    /// into [0, 1]; `scratch` is reused for the mutant.
    #[allow(clippy::too_many_arguments)]
    pub fn round(
        &self,
        sigma: &mut f64,
        best: &mut [f64],
        best_value: &mut f64,
        objective: &mut impl Objective,
        bound: impl Fn(f64) -> f64,
        scratch: &mut Vec<f64>,
        rng: &mut ChaCha8Rng,
    ) -> MutationRound {
        let d = best.len();
        let mut out = MutationRound {
            evaluations: 0,
            successes: 0,
        };
        if d == 0 || self.trials == 0 {
            return out;
        }
        // A mutant is measured against the best (`value_near`: only its moved coordinates),
        // and one that looks better is measured whole before it is kept.
        objective.set_base(best);
        for _ in 0..self.trials {
            scratch.clear();
            scratch.extend_from_slice(best);
            let anchor = rng.random_range(0..d);
            let changed;
            if rng.random::<f64>() < self.block_share {
                let len = ((d as f64 + 1.0).powf(rng.random::<f64>()) as usize).clamp(1, d);
                let lo = anchor.saturating_sub(rng.random_range(0..len));
                let scale = if self.multiscale {
                    sigma.powf(rng.random::<f64>())
                } else {
                    *sigma
                };
                let step = scale * standard_cauchy(rng);
                let hi = (lo + len).min(d);
                for g in &mut scratch[lo..hi] {
                    *g = bound(*g + step);
                }
                changed = lo..hi;
            } else {
                let rate = 1.0 / d as f64;
                let (mut lo, mut hi) = (anchor, anchor + 1);
                for (i, g) in scratch.iter_mut().enumerate() {
                    if i == anchor || rng.random::<f64>() < rate {
                        *g = bound(*g + *sigma * standard_normal(rng));
                        (lo, hi) = (lo.min(i), hi.max(i + 1));
                    }
                }
                changed = lo..hi;
            }
            let f = objective.value_near(scratch, changed);
            out.evaluations += 1;
            if f < *best_value {
                let f = objective.value(scratch);
                if f < *best_value {
                    best.copy_from_slice(scratch);
                    *best_value = f;
                    out.successes += 1;
                    objective.set_base(best);
                }
            }
        }
        let widen = out.successes * 5 > self.trials;
        *sigma = if widen {
            *sigma * 1.5
        } else {
            *sigma / 1.5f64.powf(0.25)
        }
        .clamp(1e-9, 0.5);
        out
    }
}

/// A standard normal draw (Box–Muller).
pub fn standard_normal(rng: &mut ChaCha8Rng) -> f64 {
    let u1: f64 = rng.random::<f64>().max(f64::MIN_POSITIVE);
    let u2: f64 = rng.random();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// A standard Cauchy draw (inverse CDF).
pub fn standard_cauchy(rng: &mut ChaCha8Rng) -> f64 {
    (std::f64::consts::PI * (rng.random::<f64>() - 0.5)).tan()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn keeps_only_improvements_and_follows_the_one_fifth_rule() {
        let m = Mutation {
            sigma: 0.1,
            trials: 10,
            block_share: 0.5,
            multiscale: true,
        };
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut f = |x: &[f64]| x.iter().map(|v| (v - 0.7).powi(2)).sum::<f64>();
        let mut best = vec![0.2; 6];
        let mut value = f(&best);
        let mut sigma = 0.1;
        let mut scratch = Vec::new();
        let mut last = value;
        for _ in 0..200 {
            let before = sigma;
            let r = m.round(
                &mut sigma,
                &mut best,
                &mut value,
                &mut f,
                |x| x.clamp(0.0, 1.0),
                &mut scratch,
                &mut rng,
            );
            assert_eq!(r.evaluations, 10);
            assert!(value <= last, "greedy: the best never gets worse");
            assert!((value - f(&best)).abs() < 1e-15, "value matches the point");
            let expected = if r.successes > 2 {
                before * 1.5
            } else {
                before / 1.5f64.powf(0.25)
            };
            assert!((sigma - expected.clamp(1e-9, 0.5)).abs() < 1e-18);
            last = value;
        }
        assert!(value < 1e-8, "the 6-D sphere is solved: {value}");
    }

    #[test]
    fn block_mutants_move_neighbours_together_where_single_moves_cannot() {
        // Moving every coordinate towards 0.8 pays 1 per unit, a difference between neighbours
        // costs 2 per unit: a single coordinate never moves alone (it gains 1, pays 4), but a
        // block of three or more that touches an end does.
        let mut f = |x: &[f64]| {
            let shift = x.iter().map(|v| (v - 0.8).abs()).sum::<f64>();
            let kinks: f64 = x.windows(2).map(|w| 2.0 * (w[0] - w[1]).abs()).sum();
            shift + kinks
        };
        let run = |block_share: f64, f: &mut dyn FnMut(&[f64]) -> f64| {
            let m = Mutation {
                sigma: 0.05,
                trials: 20,
                block_share,
                multiscale: true,
            };
            let mut rng = ChaCha8Rng::seed_from_u64(5);
            let mut best = vec![0.1; 8];
            let mut value = f(&best);
            let (mut sigma, mut scratch) = (0.05, Vec::new());
            let mut objective = |x: &[f64]| f(x);
            for _ in 0..300 {
                m.round(
                    &mut sigma,
                    &mut best,
                    &mut value,
                    &mut objective,
                    |x| x.clamp(0.0, 1.0),
                    &mut scratch,
                    &mut rng,
                );
            }
            best
        };
        let with_blocks = run(0.8, &mut f);
        assert!(
            with_blocks.iter().all(|v| (v - 0.8).abs() < 1e-3),
            "the whole run moved to 0.8: {with_blocks:?}"
        );
        let without = run(0.0, &mut f);
        assert!(
            without.iter().all(|v| (v - 0.1).abs() < 1e-3),
            "coordinate mutants (rarely more than one coordinate) barely move: {without:?}"
        );
    }
}
