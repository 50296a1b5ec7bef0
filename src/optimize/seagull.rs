//! The seagull optimisation algorithm (SOA, Dhiman & Kumar 2019) and the paper's improved SOA
//! (iSOA, §4.2, Eqs. 4–7, Algorithm 2), minimising a function of γ ∈ [0, 1]^d.
//!
//! Per agent and dimension, with A the control factor, B = 2·A²·rd (rd ∈ U[0, 1]) and the
//! spiral x'·y'·z' = (r cos k)(r sin k)(r k), r = u·e^{k v}, k ∈ U[0, 2π]:
//! - SOA (Eq. 5): P' = |A·P + B·(P_best − P)| · x'y'z' + P_best.
//! - iSOA (Eq. 7): P' = w · |A·P + B·(P_best − P_own)| · x'y'z' + δ_P, where P_own is the
//!   agent's own best position so far. Eq. (7) writes δ_c(i+1) on both sides; as design.md §8
//!   says, the right-hand one is read as the personal best — the memory term the text
//!   describes. The offset δ_P is the personal best too by default ([`Anchor`]).
//! - iSOA's control factor is nonlinear (Eq. 6): A = fc − fc·(2·t/T − (t/T)²).
//! - §4.2 names an inertia weight and a mutation operator without formulas: a linearly
//!   decreasing inertia weight w from 0.9 to 0.4 (Shi & Eberhart 1998) scales the step, and
//!   the elitist mutation of [`super::mutation`] refines the global best each iteration.
//!
//! Each ingredient can be switched off to measure it (`examples/optimizer_ablation.rs`).
//!
//! With u = v = 1 the spiral factor reaches ≈ 10⁸ (design.md §8), which throws agents far
//! outside [0, 1]. [`BoundHandling`] says how they are brought back and [`Spiral`] whether the
//! factor is first divided by its peak, so that it lies in [−1, 1].

use std::sync::{Arc, Mutex};

use rand::Rng;
use rand_chacha::ChaCha8Rng;

use super::Objective;

pub use super::mutation::Mutation;

/// The control factor's schedule.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ControlFactor {
    /// Eq. (4): A = fc − t·fc/T.
    Linear,
    /// Eq. (6): A = fc − fc·(2·t/T − (t/T)²).
    Nonlinear,
}

/// How positions outside [0, 1] are brought back.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BoundHandling {
    /// To the nearest bound.
    Clamp,
    /// Folded back, as if the bounds were mirrors.
    Reflect,
}

/// Parameters of SOA and iSOA.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeagullParams {
    pub population: usize,
    pub iterations: usize,
    /// fc of Eqs. (4) and (6).
    pub fc: f64,
    /// u and v of the spiral r = u·e^{k v}.
    pub spiral_u: f64,
    pub spiral_v: f64,
    pub control: ControlFactor,
    /// Eq. (7)'s personal-best memory.
    pub memory: bool,
    /// Inertia weight from the first to the second value over the run.
    pub inertia: Option<(f64, f64)>,
    /// Gaussian mutation of the global best, kept only if it improves.
    pub mutation: Option<Mutation>,
    pub bounds: BoundHandling,
    /// How the spiral factor x'·y'·z' is scaled.
    pub spiral: Spiral,
    /// The point each new position is offset from in Eq. (7) (SOA: always the global best).
    pub anchor: Anchor,
}

/// The spiral factor's scale.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Spiral {
    /// x'·y'·z' as written (up to ≈ 10⁸ for u = v = 1).
    Literal,
    /// x'·y'·z' divided by its largest magnitude over k ∈ [0, 2π], so it lies in [−1, 1] and
    /// keeps its shape (sign changes, growth with k).
    Normalized,
}

/// The offset δ_P(i) of Eq. (7).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Anchor {
    GlobalBest,
    PersonalBest,
}

impl SeagullParams {
    /// The original SOA.
    pub fn soa() -> Self {
        Self {
            population: 30,
            iterations: 100,
            fc: 2.0,
            spiral_u: 1.0,
            spiral_v: 1.0,
            control: ControlFactor::Linear,
            memory: false,
            inertia: None,
            mutation: None,
            bounds: BoundHandling::Clamp,
            spiral: Spiral::Literal,
            anchor: Anchor::GlobalBest,
        }
    }

    /// The paper's iSOA with every ingredient on, with the defaults chosen by measurement
    /// (`examples/optimizer_ablation.rs` on the generated maps' 15 queries, 50 seeds each:
    /// 5 agents × 100 iterations with 30 mutants per iteration put 97.6 % of the 750 runs
    /// within 0.5 % of the exact optimum of the Dijkstra corridor (all of them when this was
    /// first measured, on the corridors of that time); 70 iterations give 93.1 %, 20
    /// mutants 92.0 %, 50 iterations 81.2 %, all below issue 14's 95 %; 8 agents cost a third
    /// more time for no gain).
    pub fn isoa() -> Self {
        Self {
            population: 5,
            control: ControlFactor::Nonlinear,
            memory: true,
            inertia: Some((0.9, 0.4)),
            mutation: Some(Mutation {
                sigma: 0.1,
                trials: 30,
                block_share: 0.8,
                multiscale: true,
            }),
            anchor: Anchor::PersonalBest,
            ..Self::soa()
        }
    }
}

/// One iteration's state, for observers (e.g. the recording of stage 5).
#[derive(Debug)]
pub struct Iteration<'a> {
    pub index: usize,
    pub population: &'a [Vec<f64>],
    pub best: &'a [f64],
    pub best_value: f64,
}

/// The best point found.
#[derive(Debug, Clone, PartialEq)]
pub struct Optimum {
    pub best: Vec<f64>,
    pub value: f64,
    pub evaluations: usize,
    /// How often a seagull move (Eq. 5 or 7) improved the global best, after initialisation.
    pub swarm_improvements: usize,
    /// How often a mutant improved it.
    pub mutation_improvements: usize,
}

/// The control factor A at iteration `t` of `total` (Eqs. 4 and 6).
pub fn control_factor(kind: ControlFactor, fc: f64, t: usize, total: usize) -> f64 {
    let s = t as f64 / total.max(1) as f64;
    match kind {
        ControlFactor::Linear => fc - s * fc,
        ControlFactor::Nonlinear => fc - fc * (2.0 * s - s * s),
    }
}

/// The spiral factor x'·y'·z' for angle `k`.
pub fn spiral(u: f64, v: f64, k: f64) -> f64 {
    // (r cos k)(r sin k)(r k) = r³·k·sin(2k)/2 with r³ = u³·e^{3kv}: one exp and one sin.
    u * u * u * (3.0 * k * v).exp() * k * (2.0 * k).sin() * 0.5
}

/// The spiral factor x'·y'·z' at k = 2π·`r` for `r` ∈ [0, 1], from [`SPIRAL_STEPS`] + 1 samples
/// over [0, 2π] joined linearly: the exp and sin of [`spiral`] for every coordinate of every
/// move were a third of iSOA's time. The samples are [`spiral`]'s own values; between them
/// the error is below 2·10⁻⁵ of the factor's peak (`spiral_table_is_within_its_bound`).
#[derive(Debug)]
pub struct SpiralTable {
    samples: Vec<f64>,
}

/// The tables [`SpiralTable::shared`] keeps, by the bits of (u, v).
type SharedTables = Vec<((u64, u64), Arc<SpiralTable>)>;

/// How many (u, v) tables [`SpiralTable::shared`] keeps (32 KiB each); a parameter sweep past
/// that builds the others afresh.
pub const SHARED_TABLES: usize = 16;

/// Intervals of [`SpiralTable`] over [0, 2π] (32 KiB of samples: the table stays in cache).
pub const SPIRAL_STEPS: usize = 4096;

impl SpiralTable {
    pub fn new(u: f64, v: f64) -> Self {
        let samples = (0..=SPIRAL_STEPS)
            .map(|i| spiral(u, v, std::f64::consts::TAU * i as f64 / SPIRAL_STEPS as f64))
            .collect();
        Self { samples }
    }

    /// The table of (u, v), built once per process for the first [`SHARED_TABLES`] pairs asked
    /// (its 4,097 exp and sin cost about a tenth of one corridor's iSOA run) and shared; the
    /// same samples as [`Self::new`].
    pub fn shared(u: f64, v: f64) -> Arc<SpiralTable> {
        static TABLES: Mutex<SharedTables> = Mutex::new(Vec::new());
        let key = (u.to_bits(), v.to_bits());
        // A poisoned lock only means another thread panicked while pushing: the tables in it
        // are whole (each is built before the push).
        let mut tables = TABLES.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((_, t)) = tables.iter().find(|(k, _)| *k == key) {
            return Arc::clone(t);
        }
        let table = Arc::new(SpiralTable::new(u, v));
        if tables.len() < SHARED_TABLES {
            tables.push((key, Arc::clone(&table)));
        }
        table
    }

    /// x'·y'·z' at k = 2π·`r`.
    pub fn at(&self, r: f64) -> f64 {
        let pos = r.clamp(0.0, 1.0) * SPIRAL_STEPS as f64;
        let i = pos as usize;
        if i >= SPIRAL_STEPS {
            return self.samples[SPIRAL_STEPS];
        }
        let (lo, hi) = (self.samples[i], self.samples[i + 1]);
        lo + (hi - lo) * (pos - i as f64)
    }

    /// max |x'·y'·z'| over the samples.
    pub fn peak(&self) -> f64 {
        self.samples
            .iter()
            .fold(f64::MIN_POSITIVE, |m, s| m.max(s.abs()))
    }
}

/// One coordinate's update P' = w·|A·x + B·(leader − from)|·x'y'z' + offset, B = 2·A²·rd:
/// SOA's Eq. (5) with `from` = x and `offset` = leader (the global best); iSOA's Eq. (7) with
/// both the agent's own best. `spiral` is x'·y'·z' (see [`spiral`]), `rd` ∈ [0, 1], `w` the
/// inertia weight (1 = none).
#[allow(clippy::too_many_arguments)]
pub fn update(
    x: f64,
    leader: f64,
    from: f64,
    offset: f64,
    a: f64,
    rd: f64,
    spiral: f64,
    w: f64,
) -> f64 {
    let b = 2.0 * a * a * rd;
    let d = (a * x + b * (leader - from)).abs();
    w * d * spiral + offset
}

fn bring_back(x: f64, how: BoundHandling) -> f64 {
    if !x.is_finite() {
        return 0.5;
    }
    match how {
        BoundHandling::Clamp => x.clamp(0.0, 1.0),
        BoundHandling::Reflect => {
            let m = x.rem_euclid(2.0);
            if m > 1.0 { 2.0 - m } else { m }
        }
    }
}

/// NaN never wins a comparison: it counts as +∞.
struct NanIsInfinite<'o, O>(&'o mut O);

impl<O: Objective> Objective for NanIsInfinite<'_, O> {
    fn value(&mut self, x: &[f64]) -> f64 {
        finite_or_infinity(self.0.value(x))
    }
    fn set_base(&mut self, x: &[f64]) {
        self.0.set_base(x);
    }
    fn value_near(&mut self, x: &[f64], changed: std::ops::Range<usize>) -> f64 {
        finite_or_infinity(self.0.value_near(x, changed))
    }
}

fn finite_or_infinity(f: f64) -> f64 {
    if f.is_nan() { f64::INFINITY } else { f }
}

/// Minimises `objective` over [0, 1]^`dim` with SOA or iSOA (per `params`), drawing every random
/// number from `rng`; `observer` sees each iteration.
///
/// ```
/// use gullpath::optimize::seagull::{SeagullParams, minimize};
/// use rand::SeedableRng;
/// // A bowl with its minimum at (0.3, 0.7).
/// let f = |x: &[f64]| (x[0] - 0.3).powi(2) + (x[1] - 0.7).powi(2);
/// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
/// let best = minimize(2, f, &SeagullParams::isoa(), &mut rng, |_| {});
/// assert!(best.value < 1e-6, "{}", best.value);
/// assert!((best.best[0] - 0.3).abs() < 1e-3 && (best.best[1] - 0.7).abs() < 1e-3);
/// ```
pub fn minimize(
    dim: usize,
    mut objective: impl FnMut(&[f64]) -> f64,
    params: &SeagullParams,
    rng: &mut ChaCha8Rng,
    observer: impl FnMut(&Iteration),
) -> Optimum {
    minimize_with(dim, &mut objective, params, rng, observer)
}

/// [`minimize`] of an [`Objective`] (whose mutants may be measured by their moved coordinates).
pub fn minimize_with(
    dim: usize,
    objective: &mut impl Objective,
    params: &SeagullParams,
    rng: &mut ChaCha8Rng,
    mut observer: impl FnMut(&Iteration),
) -> Optimum {
    let table = SpiralTable::shared(params.spiral_u, params.spiral_v);
    let spiral_max = match params.spiral {
        Spiral::Literal => 1.0,
        Spiral::Normalized => table.peak(),
    };
    let n = params.population.max(1);
    let total = params.iterations;
    let mut objective = NanIsInfinite(objective);
    let mut pop: Vec<Vec<f64>> = (0..n)
        .map(|_| (0..dim).map(|_| rng.random::<f64>()).collect())
        .collect();
    let mut values: Vec<f64> = pop.iter().map(|x| objective.value(x)).collect();
    let mut evaluations = n;
    let mut own = pop.clone();
    let mut own_values = values.clone();
    let first = (0..n)
        .min_by(|&a, &b| values[a].total_cmp(&values[b]))
        .unwrap_or(0);
    let (mut best, mut best_value) = (pop[first].clone(), values[first]);
    let mut sigma = params.mutation.map_or(0.0, |m| m.sigma);
    let mut scratch = Vec::with_capacity(dim);
    let (mut swarm_improvements, mut mutation_improvements) = (0, 0);
    for t in 0..total {
        let a = control_factor(params.control, params.fc, t, total);
        let w = params.inertia.map_or(1.0, |(w0, w1)| {
            w0 - (w0 - w1) * t as f64 / total.max(1) as f64
        });
        for j in 0..n {
            for i in 0..dim {
                // rd ∈ [0, 1] and k = 2π·r, r ∈ [0, 1].
                let (rd, r) = (rng.random::<f64>(), rng.random::<f64>());
                let x = pop[j][i];
                let from = if params.memory { own[j][i] } else { x };
                let offset = match params.anchor {
                    Anchor::PersonalBest => own[j][i],
                    Anchor::GlobalBest => best[i],
                };
                let x = update(x, best[i], from, offset, a, rd, table.at(r), w / spiral_max);
                pop[j][i] = bring_back(x, params.bounds);
            }
            values[j] = objective.value(&pop[j]);
            evaluations += 1;
            if values[j] < own_values[j] {
                own[j].clone_from(&pop[j]);
                own_values[j] = values[j];
            }
            if values[j] < best_value {
                best.clone_from(&pop[j]);
                best_value = values[j];
                swarm_improvements += 1;
            }
        }
        if let Some(m) = params.mutation {
            let round = m.round(
                &mut sigma,
                &mut best,
                &mut best_value,
                &mut objective,
                |x| bring_back(x, params.bounds),
                &mut scratch,
                rng,
            );
            evaluations += round.evaluations;
            mutation_improvements += round.successes;
        }
        observer(&Iteration {
            index: t,
            population: &pop,
            best: &best,
            best_value,
        });
    }
    Optimum {
        best,
        value: best_value,
        evaluations,
        swarm_improvements,
        mutation_improvements,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn control_factors_match_eqs_4_and_6() {
        assert_eq!(control_factor(ControlFactor::Linear, 2.0, 0, 100), 2.0);
        assert_eq!(control_factor(ControlFactor::Linear, 2.0, 50, 100), 1.0);
        assert_eq!(control_factor(ControlFactor::Linear, 2.0, 100, 100), 0.0);
        // Eq. 6 at t/T = 1/2: 2 − 2·(1 − 1/4) = 0.5, below the linear 1.0.
        assert_eq!(control_factor(ControlFactor::Nonlinear, 2.0, 50, 100), 0.5);
        assert_eq!(control_factor(ControlFactor::Nonlinear, 2.0, 100, 100), 0.0);
    }

    #[test]
    fn updates_match_hand_computed_values() {
        let k = std::f64::consts::FRAC_PI_4;
        // SOA, Eq. 5: x = 0.2, best = 0.6, A = 1, rd = 0.5 → B = 1, D = |0.2 + 0.4| = 0.6,
        // r = e^{π/4}, x'y'z' = r³·(π/4)·cos·sin; P' = 0.6·x'y'z' + 0.6.
        let soa = update(0.2, 0.6, 0.2, 0.6, 1.0, 0.5, spiral(1.0, 1.0, k), 1.0);
        assert!((soa - 3.085955793116449).abs() < 1e-12, "{soa}");
        // iSOA, Eq. 7 with personal best 0.5 and inertia 0.9: D = |0.2 + 1·(0.6 − 0.5)| = 0.3.
        let isoa = update(0.2, 0.6, 0.5, 0.5, 1.0, 0.5, spiral(1.0, 1.0, k), 0.9);
        assert!((isoa - 1.6186801069024022).abs() < 1e-12, "{isoa}");
    }

    #[test]
    fn spiral_table_is_within_its_bound() {
        for (u, v) in [(1.0, 1.0), (0.5, 0.2), (2.0, 0.05)] {
            let table = SpiralTable::new(u, v);
            let peak = table.peak();
            // Between the samples (4 points per interval) and at them.
            for i in 0..=4 * SPIRAL_STEPS {
                let r = i as f64 / (4 * SPIRAL_STEPS) as f64;
                let exact = spiral(u, v, std::f64::consts::TAU * r);
                let err = (table.at(r) - exact).abs();
                assert!(err <= 2e-5 * peak, "u {u} v {v} r {r}: {err:e} of {peak:e}");
                if i % 4 == 0 {
                    assert_eq!(table.at(r), exact);
                }
            }
            // The peak: the 2π end's e^{6πv}·2π·sin(4π) is 0; the largest is inside.
            assert!(peak > spiral(u, v, 6.0).abs() * 0.99);
        }
    }

    #[test]
    fn shared_tables_are_the_tables_and_built_once() {
        let (a, b) = (SpiralTable::shared(0.7, 0.3), SpiralTable::shared(0.7, 0.3));
        assert!(Arc::ptr_eq(&a, &b));
        assert_eq!(a.samples, SpiralTable::new(0.7, 0.3).samples);
        assert_eq!(
            SpiralTable::shared(0.7, 0.31).samples,
            SpiralTable::new(0.7, 0.31).samples
        );
    }

    #[test]
    fn bounds_fold_or_clamp() {
        assert_eq!(bring_back(1.25, BoundHandling::Clamp), 1.0);
        assert_eq!(bring_back(1.25, BoundHandling::Reflect), 0.75);
        assert_eq!(bring_back(-0.25, BoundHandling::Reflect), 0.25);
        assert_eq!(bring_back(f64::NAN, BoundHandling::Reflect), 0.5);
    }

    #[test]
    fn same_seed_same_result_and_the_sphere_is_found() {
        let sphere = |x: &[f64]| x.iter().map(|v| (v - 0.3) * (v - 0.3)).sum::<f64>();
        let run = |seed: u64| {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            minimize(5, sphere, &SeagullParams::isoa(), &mut rng, |_| {})
        };
        let (a, b) = (run(7), run(7));
        assert_eq!(a, b);
        assert!(
            a.value < 1e-3,
            "iSOA on the 5-D sphere reached only {}",
            a.value
        );
        let mut iterations = 0;
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let mut last = f64::MAX;
        minimize(3, sphere, &SeagullParams::soa(), &mut rng, |it| {
            iterations += 1;
            assert!(it.best_value <= last, "the best value never gets worse");
            last = it.best_value;
        });
        assert_eq!(iterations, SeagullParams::soa().iterations);
    }
}
