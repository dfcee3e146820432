//! CMA-ES, the modern baseline of the comparison (not in Fukunaga, Marks & Ngo): the
//! standard (μ/μ_w, λ)-CMA-ES with the default parameters of N. Hansen, "The CMA
//! Evolution Strategy: A Tutorial" (2016), Table 1 / Appendix C.
//!
//! Search space: every gene is mapped to [0, 1] through its box `Operators::bounds`
//! (x = (g − lo)/(hi − lo)); a sample is clipped to the unit box, mapped back and passed
//! through `Operators::repair`. The update uses the *repaired* points (Lamarckian
//! repair), with each step's Mahalanobis length capped at √n + 2n/(n + 2) as recommended
//! by Hansen, "Injecting external solutions into CMA-ES" (2011), so the mean stays in the
//! box and repairs cannot blow up the paths.
//!
//! Robustness **\[default\]**: eigen-decomposition every ⌈0.5/(n·(c₁ + c_μ))⌉ generations
//! (lazy update, [`EIGEN_LAZY_GAP`]); σ grows by exp(0.2 + c_σ/d_σ) when ≥ 70 % of a
//! generation ties with the best (flat fitness); σ·max(D) is capped at 1 (the box width);
//! a restart from a fresh initial genome (same λ) when σ·max√C_ii < [`TOL_X`], the
//! condition number exceeds [`MAX_CONDITION`] or the state is not finite.
//!
//! The covariance matrix is decomposed by [`crate::math::eigen::symmetric_eigen`].

// Index loops mirror the formulas and EISPACK's code; negated comparisons are deliberate
// (they are true for NaN, which must count as failure).
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

use super::select::{random_genome, rank_order};
use super::{Batch, Operators, Search};
use crate::math::eigen::symmetric_eigen;
use crate::rng::Rng;

/// Initial step size in normalised coordinates (the box is [0, 1] per gene) **\[default\]**.
pub const DEFAULT_SIGMA0: f64 = 0.3;
/// Restart when σ·max√C_ii (normalised units) falls below this **\[default\]**.
pub const TOL_X: f64 = 1e-12;
/// Restart when the covariance's condition number exceeds this **\[default\]**.
pub const MAX_CONDITION: f64 = 1e14;

/// Lazy eigen-decomposition: decompose C every ⌈g/(n·(c₁ + c_μ))⌉ generations with this
/// g **\[default\]**. Hansen's tutorial code uses 0.1, pycma 0.5. C moves by a fraction
/// ≈ c₁ + c_μ per generation, so between decompositions it moves by ≈ g/n of itself —
/// little — while at n = 290 one decomposition costs as much as ~50 generations of
/// sampling and updating: 0.5 makes CMA-ES's own cost per evaluation comparable to a
/// physics evaluation instead of several times larger.
pub const EIGEN_LAZY_GAP: f64 = 0.5;

/// Parameters of CMA-ES.
#[derive(Clone, Debug, PartialEq)]
pub struct CmaParams {
    /// Offspring per generation λ; `None` = 4 + ⌊3 ln n⌋. ≥ 2.
    pub lambda: Option<usize>,
    /// Initial step size in normalised coordinates; > 0.
    pub sigma0: f64,
}

impl Default for CmaParams {
    fn default() -> Self {
        CmaParams { lambda: None, sigma0: DEFAULT_SIGMA0 }
    }
}

/// The default population size 4 + ⌊3 ln n⌋.
pub fn default_lambda(n: usize) -> usize {
    4 + libm::floor(3.0 * libm::log(n.max(1) as f64)) as usize
}

/// The tutorial's positive recombination weights of the best μ = ⌊λ/2⌋ of λ samples
/// (log-decreasing, summing to 1) and their variance-effective number μ_eff.
pub fn recombination_weights(lambda: usize) -> (Vec<f64>, f64) {
    let mu = lambda / 2;
    let raw: Vec<f64> = (1..=mu).map(|i| libm::log((lambda as f64 + 1.0) / 2.0) - libm::log(i as f64)).collect();
    let total: f64 = raw.iter().sum();
    let weights: Vec<f64> = raw.iter().map(|w| w / total).collect();
    let mueff = 1.0 / weights.iter().map(|w| w * w).sum::<f64>();
    (weights, mueff)
}

/// (μ/μ_w, λ)-CMA-ES over the normalised box.
#[derive(Clone, Debug)]
pub struct CmaEs {
    n: usize,
    lambda: usize,
    weights: Vec<f64>,
    mueff: f64,
    cc: f64,
    cs: f64,
    c1: f64,
    cmu: f64,
    damps: f64,
    chi_n: f64,
    eigen_gap: usize,
    sigma0: f64,
    // Box normalisation, set at the first ask.
    lo: Vec<f64>,
    span: Vec<f64>,
    // State.
    started: bool,
    mean: Vec<f64>,
    sigma: f64,
    pc: Vec<f64>,
    ps: Vec<f64>,
    /// Covariance, row-major n × n.
    c: Vec<f64>,
    /// Eigenvectors (columns), row-major n × n.
    b: Vec<f64>,
    /// Square roots of the eigenvalues.
    d: Vec<f64>,
    generation: usize,
    eigen_generation: usize,
    restarts: usize,
}

impl CmaEs {
    /// CMA-ES on `n` genes; `params` validated by `AlgorithmSpec::build` (λ ≥ 2, σ₀ > 0).
    pub fn new(n: usize, params: CmaParams) -> Self {
        let nf = n as f64;
        let lambda = params.lambda.unwrap_or_else(|| default_lambda(n));
        let (weights, mueff) = recombination_weights(lambda);
        let cc = (4.0 + mueff / nf) / (nf + 4.0 + 2.0 * mueff / nf);
        let cs = (mueff + 2.0) / (nf + mueff + 5.0);
        let c1 = 2.0 / ((nf + 1.3) * (nf + 1.3) + mueff);
        let cmu = (1.0 - c1).min(2.0 * (mueff - 2.0 + 1.0 / mueff) / ((nf + 2.0) * (nf + 2.0) + mueff));
        let damps = 1.0 + 2.0 * (libm::sqrt((mueff - 1.0) / (nf + 1.0)) - 1.0).max(0.0) + cs;
        let chi_n = libm::sqrt(nf) * (1.0 - 1.0 / (4.0 * nf) + 1.0 / (21.0 * nf * nf));
        let eigen_gap = (libm::ceil(EIGEN_LAZY_GAP / (nf * (c1 + cmu))) as usize).max(1);
        CmaEs {
            n,
            lambda,
            weights,
            mueff,
            cc,
            cs,
            c1,
            cmu,
            damps,
            chi_n,
            eigen_gap,
            sigma0: params.sigma0,
            lo: Vec::new(),
            span: Vec::new(),
            started: false,
            mean: Vec::new(),
            sigma: params.sigma0,
            pc: Vec::new(),
            ps: Vec::new(),
            c: Vec::new(),
            b: Vec::new(),
            d: Vec::new(),
            generation: 0,
            eigen_generation: 0,
            restarts: 0,
        }
    }

    /// Offspring per generation.
    pub fn lambda(&self) -> usize {
        self.lambda
    }

    /// Current step size (normalised units).
    pub fn sigma(&self) -> f64 {
        self.sigma
    }

    /// Current mean, in genome coordinates.
    pub fn mean_genome(&self) -> Vec<f64> {
        (0..self.mean.len()).map(|i| self.lo[i] + self.mean[i] * self.span[i]).collect()
    }

    /// Restarts so far.
    pub fn restarts(&self) -> usize {
        self.restarts
    }

    /// Generations between eigen-decompositions.
    pub fn eigen_gap(&self) -> usize {
        self.eigen_gap
    }

    fn normalise(&self, genome: &[f64], out: &mut [f64]) {
        for i in 0..self.n {
            out[i] = (genome[i] - self.lo[i]) / self.span[i];
        }
    }

    /// (Re)start: fresh mean from the initial distribution, identity covariance.
    fn restart(&mut self, rng: &mut Rng, ops: &dyn Operators) {
        let n = self.n;
        if self.lo.is_empty() {
            // Degenerate or infinite bounds fall back to an offset of 0 / width of 1, so the
            // normalisation stays finite.
            for i in 0..n {
                let (lo, hi) = ops.bounds(i);
                let ok = lo.is_finite() && hi.is_finite() && hi > lo;
                self.lo.push(if lo.is_finite() { lo } else { 0.0 });
                self.span.push(if ok { hi - lo } else { 1.0 });
            }
        }
        let g = random_genome(rng, ops);
        let mut m = vec![0.0; n];
        self.normalise(&g, &mut m);
        for x in &mut m {
            *x = if x.is_finite() { x.clamp(0.0, 1.0) } else { 0.5 };
        }
        self.mean = m;
        self.sigma = self.sigma0;
        self.pc = vec![0.0; n];
        self.ps = vec![0.0; n];
        self.c = identity(n);
        self.b = identity(n);
        self.d = vec![1.0; n];
        self.generation = 0;
        self.eigen_generation = 0;
        if self.started {
            self.restarts += 1;
        }
        self.started = true;
    }

    /// C^{-1/2}·y with the current eigen-decomposition.
    fn inv_sqrt_times(&self, y: &[f64], out: &mut [f64]) {
        let n = self.n;
        let mut t = vec![0.0; n];
        for i in 0..n {
            let row = &self.b[i * n..(i + 1) * n];
            for j in 0..n {
                t[j] += row[j] * y[i];
            }
        }
        for j in 0..n {
            t[j] /= self.d[j];
        }
        for i in 0..n {
            let row = &self.b[i * n..(i + 1) * n];
            out[i] = dot(row, &t);
        }
    }

    /// Decompose C; false if it is not usable (restart).
    fn update_eigen(&mut self) -> bool {
        let n = self.n;
        for i in 0..n {
            for j in 0..i {
                // Symmetrise from the upper triangle (rounding may break symmetry).
                self.c[i * n + j] = self.c[j * n + i];
            }
        }
        let Some((values, vectors)) = symmetric_eigen(&self.c, n) else { return false };
        let max = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let min = values.iter().copied().fold(f64::INFINITY, f64::min);
        if !(min > 0.0) || !(max / min <= MAX_CONDITION) {
            return false;
        }
        self.d = values.iter().map(|&v| libm::sqrt(v)).collect();
        self.b = vectors;
        self.eigen_generation = self.generation;
        true
    }
}

/// Dot product with four running sums (a fixed order of additions, so the result is the
/// same everywhere, and about four times faster than one running sum).
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut acc = [0.0; 4];
    let (a4, b4) = (a.chunks_exact(4), b.chunks_exact(4));
    let (ra, rb) = (a4.remainder(), b4.remainder());
    for (x, y) in a4.zip(b4) {
        for k in 0..4 {
            acc[k] += x[k] * y[k];
        }
    }
    let tail: f64 = ra.iter().zip(rb).map(|(x, y)| x * y).sum();
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail
}

fn identity(n: usize) -> Vec<f64> {
    let mut m = vec![0.0; n * n];
    for i in 0..n {
        m[i * n + i] = 1.0;
    }
    m
}

impl Search for CmaEs {
    fn ask(&mut self, rng: &mut Rng, ops: &dyn Operators) -> Batch {
        if !self.started {
            self.restart(rng, ops);
        }
        let n = self.n;
        let mut batch = Batch::with_capacity(n, self.lambda);
        let mut dz = vec![0.0; n];
        let mut g = vec![0.0; n];
        for _ in 0..self.lambda {
            for j in 0..n {
                dz[j] = self.d[j] * rng.normal();
            }
            for i in 0..n {
                let row = &self.b[i * n..(i + 1) * n];
                let y = dot(row, &dz);
                let x = (self.mean[i] + self.sigma * y).clamp(0.0, 1.0);
                g[i] = self.lo[i] + x * self.span[i];
            }
            ops.repair(&mut g);
            batch.push(&g);
        }
        batch
    }

    fn tell(&mut self, rng: &mut Rng, ops: &dyn Operators, batch: &Batch, fitness: &[f64]) {
        let order = rank_order(fitness);
        let steps = self.recombine(batch, &order);
        let ps_norm = self.update_step_path(&steps.zw);
        let hs = self.update_covariance_path(ps_norm, &steps.yw);
        self.update_covariance(hs, &steps.ys);
        self.update_step_size(ps_norm, fitness, &order);
        self.generation += 1;

        let n = self.n;
        let mut healthy = self.sigma.is_finite()
            && self.sigma > 0.0
            && self.mean.iter().chain(&self.ps).chain(&self.pc).all(|v| v.is_finite());
        if healthy && self.generation - self.eigen_generation >= self.eigen_gap {
            healthy = self.update_eigen();
        }
        let max_std = (0..n).map(|i| self.c[i * n + i]).fold(0.0, f64::max);
        if !healthy || self.sigma * libm::sqrt(max_std) < TOL_X {
            self.restart(rng, ops);
        }
    }
}

/// The μ best steps of a generation (normalised, each capped in Mahalanobis length) and
/// their weighted sums, in the sampling space (`yw`) and whitened (`zw`).
struct Steps {
    ys: Vec<Vec<f64>>,
    yw: Vec<f64>,
    zw: Vec<f64>,
}

impl CmaEs {
    /// Selection and recombination (tutorial eqs. 41–42): the steps y of the μ best
    /// repaired points, ⟨y⟩_w, and the mean moved by σ⟨y⟩_w (kept in the box).
    fn recombine(&mut self, batch: &Batch, order: &[usize]) -> Steps {
        let n = self.n;
        let nf = n as f64;
        let mu = self.weights.len();
        // Length cap of a step (injection paper, eq. 3), so repairs cannot blow up the paths.
        let cap = libm::sqrt(nf) + 2.0 * nf / (nf + 2.0);
        let mut ys = vec![vec![0.0; n]; mu];
        let mut yw = vec![0.0; n];
        let mut zw = vec![0.0; n];
        let mut x = vec![0.0; n];
        let mut z = vec![0.0; n];
        for (k, &row) in order.iter().take(mu).enumerate() {
            self.normalise(batch.row(row), &mut x);
            let y = &mut ys[k];
            for i in 0..n {
                y[i] = (x[i].clamp(0.0, 1.0) - self.mean[i]) / self.sigma;
            }
            self.inv_sqrt_times(y, &mut z);
            let len = libm::sqrt(z.iter().map(|v| v * v).sum());
            let scale = if len > cap { cap / len } else { 1.0 };
            let w = self.weights[k];
            for i in 0..n {
                y[i] *= scale;
                yw[i] += w * y[i];
                zw[i] += w * scale * z[i];
            }
        }
        for i in 0..n {
            self.mean[i] = (self.mean[i] + self.sigma * yw[i]).clamp(0.0, 1.0);
        }
        Steps { ys, yw, zw }
    }

    /// The step-size evolution path p_σ (tutorial eq. 43); returns ‖p_σ‖.
    fn update_step_path(&mut self, zw: &[f64]) -> f64 {
        let a = libm::sqrt(self.cs * (2.0 - self.cs) * self.mueff);
        for (p, z) in self.ps.iter_mut().zip(zw) {
            *p = (1.0 - self.cs) * *p + a * z;
        }
        libm::sqrt(self.ps.iter().map(|v| v * v).sum())
    }

    /// The covariance evolution path p_c with the stall indicator h_σ (tutorial eq. 45);
    /// returns h_σ as 1 or 0.
    fn update_covariance_path(&mut self, ps_norm: f64, yw: &[f64]) -> f64 {
        let nf = self.n as f64;
        let decay = 1.0 - libm::pow(1.0 - self.cs, 2.0 * (self.generation + 1) as f64);
        let hsig = ps_norm / libm::sqrt(decay) / self.chi_n < 1.4 + 2.0 / (nf + 1.0);
        let hs = if hsig { 1.0 } else { 0.0 };
        let a = hs * libm::sqrt(self.cc * (2.0 - self.cc) * self.mueff);
        for (p, y) in self.pc.iter_mut().zip(yw) {
            *p = (1.0 - self.cc) * *p + a * y;
        }
        hs
    }

    /// Covariance matrix adaptation (tutorial eq. 47): rank-one plus rank-μ update of the
    /// upper triangle (mirrored before each decomposition), row by row so the inner loops
    /// run over contiguous memory.
    fn update_covariance(&mut self, hs: f64, ys: &[Vec<f64>]) {
        let n = self.n;
        let old = 1.0 - self.c1 - self.cmu + (1.0 - hs) * self.c1 * self.cc * (2.0 - self.cc);
        for i in 0..n {
            let row = &mut self.c[i * n + i..(i + 1) * n];
            let a = self.c1 * self.pc[i];
            for (cij, pj) in row.iter_mut().zip(&self.pc[i..]) {
                *cij = old * *cij + a * pj;
            }
            for (k, y) in ys.iter().enumerate() {
                let a = self.cmu * self.weights[k] * y[i];
                for (cij, yj) in row.iter_mut().zip(&y[i..]) {
                    *cij += a * yj;
                }
            }
        }
    }

    /// Step-size control (tutorial eq. 44, the exponent capped at 1), then the robustness
    /// rules: widen on flat fitness, keep σ·max(D) within the box.
    fn update_step_size(&mut self, ps_norm: f64, fitness: &[f64], order: &[usize]) {
        self.sigma *= libm::exp(((self.cs / self.damps) * (ps_norm / self.chi_n - 1.0)).min(1.0));
        // Flat fitness: most of the generation ties with the best; widen the search.
        let tie = order[(7 * self.lambda).div_ceil(10).clamp(1, self.lambda) - 1];
        if fitness[order[0]] == fitness[tie] {
            self.sigma *= libm::exp(0.2 + self.cs / self.damps);
        }
        let max_d = self.d.iter().copied().fold(0.0, f64::max);
        if self.sigma * max_d > 1.0 {
            self.sigma = 1.0 / max_d;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::search::test_ops::Cube;
    use crate::search::Driver;

    #[test]
    fn default_parameters_follow_the_tutorial() {
        let c = CmaEs::new(10, CmaParams::default());
        assert_eq!(c.lambda(), 10); // 4 + ⌊3 ln 10⌋ = 4 + 6
        assert_eq!(c.weights.len(), 5);
        assert!((c.weights.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        assert!(c.weights.windows(2).all(|w| w[0] > w[1]));
        assert!((c.mueff - 3.1672).abs() < 1e-3, "mueff {}", c.mueff);
        assert_eq!(default_lambda(290), 21);
    }

    #[test]
    fn converges_on_a_sphere() {
        // Optimum at 0.3 per gene inside the unit box; fitness = −‖x − 0.3‖².
        let ops = Cube { dim: 10 };
        let mut d = Driver::new(Box::new(CmaEs::new(10, CmaParams::default())), 10, 6000, 1);
        d.run_each(&ops, &mut |g| -g.iter().map(|x| (x - 0.3) * (x - 0.3)).sum::<f64>());
        assert!(d.best_fitness() > -1e-12, "best {}", d.best_fitness());
    }

    #[test]
    fn converges_on_an_ill_conditioned_ellipsoid() {
        // Axis scales 1 … 10³: needs the covariance adaptation, not just σ.
        let ops = Cube { dim: 8 };
        let f = |g: &[f64]| {
            -g.iter().enumerate().map(|(i, x)| libm::pow(1e3, i as f64 / 7.0) * (x - 0.6) * (x - 0.6)).sum::<f64>()
        };
        let mut d = Driver::new(Box::new(CmaEs::new(8, CmaParams::default())), 8, 8000, 2);
        d.run_each(&ops, &mut |g| f(g));
        assert!(d.best_fitness() > -1e-10, "best {}", d.best_fitness());
    }

    #[test]
    fn survives_all_invalid_and_flat_fitness() {
        let ops = Cube { dim: 5 };
        for value in [f64::NEG_INFINITY, 1.0] {
            let mut d = Driver::new(Box::new(CmaEs::new(5, CmaParams::default())), 5, 2000, 3);
            d.run_each(&ops, &mut |_| value);
            assert_eq!(d.evaluations(), 2000);
        }
    }
}
