//! sep-CMA-ES with IPOP restarts: the CMA-ES variant meant for many genes (not in Fukunaga,
//! Marks & Ngo). R. Ros & N. Hansen, "A simple modification in CMA-ES achieving linear time
//! and space complexity" (PPSN 2008): a diagonal covariance, learned (n + 2)/3 times faster;
//! A. Auger & N. Hansen, "A restart CMA evolution strategy with increasing population size"
//! (CEC 2005): on every stop the search restarts from a fresh genome with twice the
//! population. The stop rules are pycma's (N. Hansen et al., pycma 4.x): tolfun, tolx,
//! noeffectcoord, conditioncov, tolupsigma, and a state that is not finite.
//!
//! Search space: every gene is mapped to [0, 1] through its box `Operators::bounds`. The
//! search moves in unbounded coordinates; a sample's genes are the coordinates *mirrored*
//! into the box (reflected at 0 and 1, periodically), then `Operators::repair` (which
//! re-sorts a box's bounds). The update uses the unbounded samples, so the bounds never
//! shorten a step or bias the mean (a transformation, not a repair).
//!
//! Tests (tests/search_contract.rs): on the sphere and the separable ellipsoid in 10 and
//! 30 dimensions it needs as many evaluations as pycma 4.6.0's sep-CMA (`CMA_diagonal`,
//! without active updates) within 15%.

// Index loops mirror the formulas; negated comparisons are deliberate (they are true for
// NaN, which must count as failure).
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

use super::cma_es::{default_lambda, recombination_weights};
use super::select::{random_genome, rank_order};
use super::{Batch, Operators, Search};
use crate::rng::Rng;

/// Initial step size in the box's normalised coordinates **\[default\]**: chosen on the
/// clearance problem (BENCHMARKS.md, "Tuning sep-CMA-ES"), not on the problems reported.
pub const DEFAULT_SEP_SIGMA0: f64 = 0.05;
/// Stop when the best fitness of the last 10 + ⌈30n/λ⌉ generations and every fitness of
/// this one lie within this range (pycma's `tolfun` and `tolfunhist`).
pub const TOL_FUN: f64 = 1e-11;
/// Stop when σ·max(√cᵢ, |p_c,i|) falls below this, in normalised units (pycma's `tolx`).
pub const TOL_X: f64 = 1e-11;
/// Stop when the axis ratio² max cᵢ / min cᵢ exceeds this (pycma's `conditioncov`).
pub const MAX_CONDITION: f64 = 1e14;
/// Stop when σ/σ₀ exceeds this times max √cᵢ (pycma's `tolupsigma`: the step diverges).
pub const TOL_UP_SIGMA: f64 = 1e20;
/// The largest population a restart doubles to.
pub const MAX_LAMBDA: usize = 10_000;

/// Parameters of sep-CMA-ES.
#[derive(Clone, Debug, PartialEq)]
pub struct SepCmaParams {
    /// Offspring per generation of the first run, λ₀; `None` = 4 + ⌊3 ln n⌋. ≥ 2.
    pub lambda: Option<usize>,
    /// Initial step size of every run in normalised coordinates; > 0.
    pub sigma0: f64,
}

impl Default for SepCmaParams {
    fn default() -> Self {
        SepCmaParams { lambda: None, sigma0: DEFAULT_SEP_SIGMA0 }
    }
}

/// A gene's normalised coordinate mirrored into [0, 1]: reflected at 0 and at 1, with
/// period 2 (continuous, and the identity inside the box).
pub fn mirror(x: f64) -> f64 {
    let y = x.rem_euclid(2.0);
    if y > 1.0 {
        2.0 - y
    } else {
        y
    }
}

/// The strategy parameters of one run (they depend on λ).
#[derive(Clone, Debug)]
struct Strategy {
    lambda: usize,
    weights: Vec<f64>,
    mueff: f64,
    cc: f64,
    cs: f64,
    c1: f64,
    cmu: f64,
    damps: f64,
    /// Generations of best fitness that `tolfun` looks back over.
    history: usize,
}

impl Strategy {
    fn new(n: usize, lambda: usize) -> Strategy {
        let nf = n as f64;
        let (weights, mueff) = recombination_weights(lambda);
        let cc = (4.0 + mueff / nf) / (nf + 4.0 + 2.0 * mueff / nf);
        let cs = (mueff + 2.0) / (nf + mueff + 5.0);
        // Ros & Hansen: the diagonal is learned (n + 2)/3 times faster than a full matrix.
        let speed = (nf + 2.0) / 3.0;
        let c1 = (speed * 2.0 / ((nf + 1.3) * (nf + 1.3) + mueff)).min(1.0);
        let cmu_full = 2.0 * (mueff - 2.0 + 1.0 / mueff) / ((nf + 2.0) * (nf + 2.0) + mueff);
        let cmu = (1.0 - c1).min(speed * cmu_full);
        let damps = 1.0 + 2.0 * (libm::sqrt((mueff - 1.0) / (nf + 1.0)) - 1.0).max(0.0) + cs;
        let history = 10 + libm::ceil(30.0 * nf / lambda as f64) as usize;
        Strategy { lambda, weights, mueff, cc, cs, c1, cmu, damps, history }
    }
}

/// sep-CMA-ES with IPOP restarts over the normalised box.
#[derive(Clone, Debug)]
pub struct SepCma {
    n: usize,
    sigma0: f64,
    chi_n: f64,
    strategy: Strategy,
    // Box normalisation, set at the first ask.
    lo: Vec<f64>,
    span: Vec<f64>,
    /// A run is to start at the next ask (the first one, or after a stop).
    fresh: bool,
    mean: Vec<f64>,
    sigma: f64,
    pc: Vec<f64>,
    ps: Vec<f64>,
    /// The diagonal covariance.
    c: Vec<f64>,
    /// The steps y = (x − m)/σ of the last batch, row by row.
    steps: Vec<Vec<f64>>,
    generation: usize,
    /// Best fitness of each recent generation (at most `strategy.history`).
    bests: Vec<f64>,
    restarts: usize,
}

impl SepCma {
    /// sep-CMA-ES on `n` genes; `params` validated by `AlgorithmSpec::build` (λ ≥ 2, σ₀ > 0).
    pub fn new(n: usize, params: SepCmaParams) -> Self {
        let nf = n as f64;
        let lambda = params.lambda.unwrap_or_else(|| default_lambda(n));
        SepCma {
            n,
            sigma0: params.sigma0,
            chi_n: libm::sqrt(nf) * (1.0 - 1.0 / (4.0 * nf) + 1.0 / (21.0 * nf * nf)),
            strategy: Strategy::new(n, lambda),
            lo: Vec::new(),
            span: Vec::new(),
            fresh: true,
            mean: Vec::new(),
            sigma: params.sigma0,
            pc: Vec::new(),
            ps: Vec::new(),
            c: Vec::new(),
            steps: Vec::new(),
            generation: 0,
            bests: Vec::new(),
            restarts: 0,
        }
    }

    /// Runs stopped and restarted so far.
    pub fn restarts(&self) -> usize {
        self.restarts
    }

    /// Offspring per generation of the current run.
    pub fn lambda(&self) -> usize {
        self.strategy.lambda
    }

    /// Start a run at a fresh random genome (its normalised coordinates) with σ₀.
    fn start_run(&mut self, rng: &mut Rng, ops: &dyn Operators) {
        let g = random_genome(rng, ops);
        self.mean = g.iter().enumerate().map(|(i, &x)| (x - self.lo[i]) / self.span[i]).collect();
        self.sigma = self.sigma0;
        self.pc = vec![0.0; self.n];
        self.ps = vec![0.0; self.n];
        self.c = vec![1.0; self.n];
        self.generation = 0;
        self.bests.clear();
        self.fresh = false;
    }

    /// The stop rules after an update; true when this run is over.
    fn should_stop(&self, fitness: &[f64]) -> bool {
        let finite = |v: &f64| v.is_finite();
        if !(self.sigma.is_finite() && self.mean.iter().all(finite) && self.c.iter().all(finite)) {
            return true;
        }
        let max_c = self.c.iter().copied().fold(0.0, f64::max);
        let min_c = self.c.iter().copied().fold(f64::INFINITY, f64::min);
        // tolfun: the recent bests and this generation within TOL_FUN of each other.
        if self.bests.len() >= self.strategy.history {
            let (lo, hi) = self
                .bests
                .iter()
                .chain(fitness.iter().filter(|f| f.is_finite()))
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &f| (lo.min(f), hi.max(f)));
            if hi - lo < TOL_FUN {
                return true;
            }
        }
        // tolx: every coordinate's step and path tiny.
        let spread = (0..self.n).map(|i| libm::sqrt(self.c[i]).max(self.pc[i].abs())).fold(0.0, f64::max);
        if self.sigma * spread < TOL_X {
            return true;
        }
        // noeffectcoord: a fifth of a standard deviation along some coordinate changes nothing.
        if (0..self.n).any(|i| self.mean[i] + 0.2 * self.sigma * libm::sqrt(self.c[i]) == self.mean[i]) {
            return true;
        }
        max_c / min_c > MAX_CONDITION || self.sigma / self.sigma0 > TOL_UP_SIGMA * libm::sqrt(max_c)
    }
}

impl Search for SepCma {
    fn ask(&mut self, rng: &mut Rng, ops: &dyn Operators) -> Batch {
        if self.lo.is_empty() {
            for i in 0..self.n {
                let (lo, hi) = ops.bounds(i);
                self.lo.push(lo);
                self.span.push((hi - lo).max(f64::MIN_POSITIVE));
            }
        }
        if self.fresh {
            self.start_run(rng, ops);
        }
        let lambda = self.strategy.lambda;
        let mut batch = Batch::with_capacity(self.n, lambda);
        self.steps.clear();
        let mut genome = vec![0.0; self.n];
        for _ in 0..lambda {
            let y: Vec<f64> = (0..self.n).map(|i| libm::sqrt(self.c[i]) * rng.normal()).collect();
            for i in 0..self.n {
                genome[i] = self.lo[i] + self.span[i] * mirror(self.mean[i] + self.sigma * y[i]);
            }
            ops.repair(&mut genome);
            batch.push(&genome);
            self.steps.push(y);
        }
        batch
    }

    fn tell(&mut self, _rng: &mut Rng, _ops: &dyn Operators, _batch: &Batch, fitness: &[f64]) {
        let n = self.n;
        let s = &self.strategy;
        let order = rank_order(fitness);
        // The weighted mean step of the best μ.
        let mut yw = vec![0.0; n];
        for (k, &w) in s.weights.iter().enumerate() {
            let y = &self.steps[order[k]];
            for i in 0..n {
                yw[i] += w * y[i];
            }
        }
        for i in 0..n {
            self.mean[i] += self.sigma * yw[i];
        }
        // Evolution paths; C^(−1/2) of a diagonal C is 1/√cᵢ.
        let norm_s = libm::sqrt(s.cs * (2.0 - s.cs) * s.mueff);
        for i in 0..n {
            self.ps[i] = (1.0 - s.cs) * self.ps[i] + norm_s * yw[i] / libm::sqrt(self.c[i]);
        }
        let ps_len = libm::sqrt(self.ps.iter().map(|v| v * v).sum::<f64>());
        let gen = (self.generation + 1) as f64;
        let hsig =
            ps_len / libm::sqrt(1.0 - libm::pow(1.0 - s.cs, 2.0 * gen)) / self.chi_n < 1.4 + 2.0 / (n as f64 + 1.0);
        let hsig_f = if hsig { 1.0 } else { 0.0 };
        let norm_c = libm::sqrt(s.cc * (2.0 - s.cc) * s.mueff);
        for i in 0..n {
            self.pc[i] = (1.0 - s.cc) * self.pc[i] + hsig_f * norm_c * yw[i];
        }
        // The diagonal: old, rank one (the path) and rank μ (the selected steps).
        let keep = 1.0 - s.c1 - s.cmu + (1.0 - hsig_f) * s.c1 * s.cc * (2.0 - s.cc);
        for i in 0..n {
            let mut rank_mu = 0.0;
            for (k, &w) in s.weights.iter().enumerate() {
                let y = self.steps[order[k]][i];
                rank_mu += w * y * y;
            }
            self.c[i] = keep * self.c[i] + s.c1 * self.pc[i] * self.pc[i] + s.cmu * rank_mu;
        }
        self.sigma *= libm::exp((s.cs / s.damps) * (ps_len / self.chi_n - 1.0));
        self.generation += 1;
        let best = fitness[order[0]];
        if self.bests.len() == s.history {
            self.bests.remove(0);
        }
        if best.is_finite() {
            self.bests.push(best);
        }
        if self.should_stop(fitness) {
            // IPOP: the next run starts afresh with twice the population.
            self.restarts += 1;
            self.fresh = true;
            let lambda = (2 * self.strategy.lambda).min(MAX_LAMBDA);
            self.strategy = Strategy::new(n, lambda);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mirroring_is_continuous_periodic_and_the_identity_inside_the_box() {
        for &(x, y) in
            &[(0.3, 0.3), (1.0, 1.0), (0.0, 0.0), (1.25, 0.75), (-0.25, 0.25), (2.5, 0.5), (-1.75, 0.25), (3.0, 1.0)]
        {
            assert!((mirror(x) - y).abs() < 1e-15, "mirror({x}) = {}", mirror(x));
        }
        for k in -400..400 {
            let x = k as f64 * 0.01;
            assert!((0.0..=1.0).contains(&mirror(x)));
            assert!((mirror(x + 0.001) - mirror(x)).abs() <= 0.001 + 1e-12);
        }
    }

    #[test]
    fn a_flat_fitness_stops_the_run_and_the_next_has_twice_the_population() {
        use crate::search::test_ops::Cube;
        let ops = Cube { dim: 12 };
        let mut rng = Rng::new(4);
        let mut s = SepCma::new(12, SepCmaParams { lambda: None, sigma0: 0.2 });
        let lambda0 = s.lambda();
        let mut generations = 0;
        while s.restarts() == 0 {
            let b = s.ask(&mut rng, &ops);
            s.tell(&mut rng, &ops, &b, &vec![0.6577; b.len()]);
            generations += 1;
            assert!(generations < 1000, "no restart on a plateau");
        }
        // tolfun: after the history window, not before.
        assert_eq!(generations, Strategy::new(12, lambda0).history);
        assert_eq!(s.lambda(), 2 * lambda0);
        let b = s.ask(&mut rng, &ops);
        assert_eq!(b.len(), 2 * lambda0);
        assert!(b.rows().all(|r| r.iter().all(|x| (0.0..=1.0).contains(x))));
    }

    #[test]
    fn the_diagonal_is_learned_faster_than_a_full_matrix() {
        let s = Strategy::new(290, default_lambda(290));
        assert!(s.c1 > 50.0 * 2.0 / (291.3 * 291.3 + s.mueff));
        assert!(s.c1 + s.cmu <= 1.0);
        assert_eq!(s.history, 10 + (30.0 * 290.0 / 21.0f64).ceil() as usize);
    }
}
