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
//! The symmetric eigen-solver is Householder tridiagonalisation followed by the implicit
//! QL algorithm (`tred2`/`tql2` of EISPACK, as in JAMA): plain `f64` arithmetic and libm
//! `sqrt`/`hypot`, so it is deterministic natively and in WebAssembly.

// Index loops mirror the formulas and EISPACK's code; negated comparisons are deliberate
// (they are true for NaN, which must count as failure).
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

use super::select::{random_genome, rank_order};
use super::{Batch, Operators, Search};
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
        let mu = lambda / 2;
        let raw: Vec<f64> = (1..=mu).map(|i| libm::log((lambda as f64 + 1.0) / 2.0) - libm::log(i as f64)).collect();
        let total: f64 = raw.iter().sum();
        let weights: Vec<f64> = raw.iter().map(|w| w / total).collect();
        let mueff = 1.0 / weights.iter().map(|w| w * w).sum::<f64>();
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
        let n = self.n;
        let nf = n as f64;
        let mu = self.weights.len();
        let order = rank_order(fitness);
        // Steps of the μ best (repaired) points, and their whitened versions.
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
        // Step-size path and cumulative step-size adaptation.
        let a = libm::sqrt(self.cs * (2.0 - self.cs) * self.mueff);
        for i in 0..n {
            self.ps[i] = (1.0 - self.cs) * self.ps[i] + a * zw[i];
        }
        let ps_norm = libm::sqrt(self.ps.iter().map(|v| v * v).sum());
        let decay = 1.0 - libm::pow(1.0 - self.cs, 2.0 * (self.generation + 1) as f64);
        let hsig = ps_norm / libm::sqrt(decay) / self.chi_n < 1.4 + 2.0 / (nf + 1.0);
        let hs = if hsig { 1.0 } else { 0.0 };
        let a = hs * libm::sqrt(self.cc * (2.0 - self.cc) * self.mueff);
        for i in 0..n {
            self.pc[i] = (1.0 - self.cc) * self.pc[i] + a * yw[i];
        }
        // Covariance: rank-one plus rank-μ update of the upper triangle (mirrored before
        // each decomposition), row by row so the inner loops run over contiguous memory.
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
        self.generation += 1;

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

/// Eigen-decomposition of the symmetric `n × n` row-major matrix `a`: eigenvalues in
/// ascending order and the matching orthonormal eigenvectors as the *columns* of a
/// row-major matrix. `None` if `a` has a non-finite entry or QL does not converge.
pub fn symmetric_eigen(a: &[f64], n: usize) -> Option<(Vec<f64>, Vec<f64>)> {
    if a.len() != n * n || a.iter().any(|v| !v.is_finite()) {
        return None;
    }
    if n == 0 {
        return Some((Vec::new(), Vec::new()));
    }
    // `a` is symmetric, so it is its own transpose: tred2/tql2 work on Vᵀ (see `at`).
    let mut v = a.to_vec();
    let mut d = vec![0.0; n];
    let mut e = vec![0.0; n];
    tred2(n, &mut v, &mut d, &mut e);
    if !tql2(n, &mut v, &mut d, &mut e) {
        return None;
    }
    // Sort ascending, moving the eigenvector columns along.
    let mut idx: Vec<usize> = (0..n).collect();
    idx.sort_by(|&i, &j| d[i].partial_cmp(&d[j]).unwrap_or(core::cmp::Ordering::Equal));
    let values: Vec<f64> = idx.iter().map(|&i| d[i]).collect();
    let mut vectors = vec![0.0; n * n];
    for (col, &src) in idx.iter().enumerate() {
        for r in 0..n {
            vectors[r * n + col] = v[src * n + r];
        }
    }
    if values.iter().chain(&vectors).any(|x| !x.is_finite()) {
        return None;
    }
    Some((values, vectors))
}

/// Householder reduction to tridiagonal form (EISPACK tred2, via JAMA). On return `v`
/// holds the orthogonal transformation, `d` the diagonal and `e[1..]` the off-diagonal.
fn tred2(n: usize, v: &mut [f64], d: &mut [f64], e: &mut [f64]) {
    // Element (i, j) of V lives at j·n + i: the storage holds Vᵀ, so the inner loops
    // (which walk down columns of V) run along contiguous memory.
    let at = |i: usize, j: usize| j * n + i;
    for j in 0..n {
        d[j] = v[at(n - 1, j)];
    }
    for i in (1..n).rev() {
        let mut scale = 0.0;
        let mut h = 0.0;
        for k in 0..i {
            scale += d[k].abs();
        }
        if scale == 0.0 {
            e[i] = d[i - 1];
            for j in 0..i {
                d[j] = v[at(i - 1, j)];
                v[at(i, j)] = 0.0;
                v[at(j, i)] = 0.0;
            }
        } else {
            for k in 0..i {
                d[k] /= scale;
                h += d[k] * d[k];
            }
            let mut f = d[i - 1];
            let mut g = libm::sqrt(h);
            if f > 0.0 {
                g = -g;
            }
            e[i] = scale * g;
            h -= f * g;
            d[i - 1] = f - g;
            for x in e.iter_mut().take(i) {
                *x = 0.0;
            }
            for j in 0..i {
                f = d[j];
                v[at(j, i)] = f;
                g = e[j] + v[at(j, j)] * f;
                for k in j + 1..i {
                    g += v[at(k, j)] * d[k];
                    e[k] += v[at(k, j)] * f;
                }
                e[j] = g;
            }
            f = 0.0;
            for j in 0..i {
                e[j] /= h;
                f += e[j] * d[j];
            }
            let hh = f / (h + h);
            for j in 0..i {
                e[j] -= hh * d[j];
            }
            for j in 0..i {
                f = d[j];
                g = e[j];
                for k in j..i {
                    v[at(k, j)] -= f * e[k] + g * d[k];
                }
                d[j] = v[at(i - 1, j)];
                v[at(i, j)] = 0.0;
            }
        }
        d[i] = h;
    }
    // Accumulate transformations.
    for i in 0..n - 1 {
        v[at(n - 1, i)] = v[at(i, i)];
        v[at(i, i)] = 1.0;
        let h = d[i + 1];
        if h != 0.0 {
            for k in 0..=i {
                d[k] = v[at(k, i + 1)] / h;
            }
            for j in 0..=i {
                let mut g = 0.0;
                for k in 0..=i {
                    g += v[at(k, i + 1)] * v[at(k, j)];
                }
                for k in 0..=i {
                    v[at(k, j)] -= g * d[k];
                }
            }
        }
        for k in 0..=i {
            v[at(k, i + 1)] = 0.0;
        }
    }
    for j in 0..n {
        d[j] = v[at(n - 1, j)];
        v[at(n - 1, j)] = 0.0;
    }
    v[at(n - 1, n - 1)] = 1.0;
    e[0] = 0.0;
}

/// Symmetric tridiagonal QL with implicit shifts (EISPACK tql2, via JAMA). False if an
/// eigenvalue needs more than 64 iterations (not seen on finite input).
fn tql2(n: usize, v: &mut [f64], d: &mut [f64], e: &mut [f64]) -> bool {
    // As in `tred2`, `v` holds Vᵀ.
    for i in 1..n {
        e[i - 1] = e[i];
    }
    e[n - 1] = 0.0;
    let mut f = 0.0;
    let mut tst1: f64 = 0.0;
    let eps = f64::EPSILON;
    for l in 0..n {
        tst1 = tst1.max(d[l].abs() + e[l].abs());
        let mut m = l;
        while m < n - 1 && e[m].abs() > eps * tst1 {
            m += 1;
        }
        if m > l {
            let mut iter = 0;
            loop {
                iter += 1;
                if iter > 64 {
                    return false;
                }
                // Implicit shift.
                let mut g = d[l];
                let mut p = (d[l + 1] - g) / (2.0 * e[l]);
                let mut r = libm::hypot(p, 1.0);
                if p < 0.0 {
                    r = -r;
                }
                d[l] = e[l] / (p + r);
                d[l + 1] = e[l] * (p + r);
                let dl1 = d[l + 1];
                let mut h = g - d[l];
                for x in d.iter_mut().take(n).skip(l + 2) {
                    *x -= h;
                }
                f += h;
                // Implicit QL transformation.
                p = d[m];
                let mut c = 1.0;
                let mut c2 = c;
                let mut c3 = c;
                let el1 = e[l + 1];
                let mut s = 0.0;
                let mut s2 = 0.0;
                for i in (l..m).rev() {
                    c3 = c2;
                    c2 = c;
                    s2 = s;
                    g = c * e[i];
                    h = c * p;
                    r = libm::hypot(p, e[i]);
                    e[i + 1] = s * r;
                    s = e[i] / r;
                    c = p / r;
                    p = c * d[i] - s * g;
                    d[i + 1] = h + s * (c * g + s * d[i]);
                    // Accumulate the transformation: columns i and i + 1 of V are rows of
                    // the stored Vᵀ.
                    let (head, tail) = v.split_at_mut((i + 1) * n);
                    for (vi, vi1) in head[i * n..].iter_mut().zip(&mut tail[..n]) {
                        let t = *vi1;
                        *vi1 = s * *vi + c * t;
                        *vi = c * *vi - s * t;
                    }
                }
                p = -s * s2 * c3 * el1 * e[l] / dl1;
                e[l] = s * p;
                d[l] = c * p;
                if !(e[l].abs() > eps * tst1) {
                    break;
                }
            }
        }
        d[l] += f;
        e[l] = 0.0;
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::search::test_ops::Cube;
    use crate::search::Driver;

    fn random_symmetric(n: usize, seed: u64) -> Vec<f64> {
        let mut rng = Rng::new(seed);
        let mut a = vec![0.0; n * n];
        for i in 0..n {
            for j in i..n {
                let x = rng.normal();
                a[i * n + j] = x;
                a[j * n + i] = x;
            }
        }
        a
    }

    fn check_decomposition(a: &[f64], n: usize, tol: f64) {
        let (vals, vecs) = symmetric_eigen(a, n).expect("decomposes");
        assert!(vals.windows(2).all(|w| w[0] <= w[1]), "ascending");
        let scale = a.iter().fold(1.0f64, |m, x| m.max(x.abs()));
        for i in 0..n {
            for j in 0..n {
                // A·v_j = λ_j·v_j, and VᵀV = I.
                let av: f64 = (0..n).map(|k| a[i * n + k] * vecs[k * n + j]).sum();
                assert!((av - vals[j] * vecs[i * n + j]).abs() < tol * scale, "A v != λ v at ({i},{j})");
                let dot: f64 = (0..n).map(|k| vecs[k * n + i] * vecs[k * n + j]).sum();
                let want = if i == j { 1.0 } else { 0.0 };
                assert!((dot - want).abs() < tol, "not orthonormal at ({i},{j}): {dot}");
            }
        }
    }

    #[test]
    fn eigen_solver_on_random_and_degenerate_matrices() {
        for (n, seed) in [(1, 0), (2, 1), (7, 2), (40, 3)] {
            check_decomposition(&random_symmetric(n, seed), n, 1e-10);
        }
        // Diagonal with repeated eigenvalues, zero matrix, rank one.
        let mut diag = vec![0.0; 25];
        for (i, v) in [3.0, 1.0, 3.0, -2.0, 1.0].iter().enumerate() {
            diag[i * 5 + i] = *v;
        }
        check_decomposition(&diag, 5, 1e-12);
        let (vals, _) = symmetric_eigen(&diag, 5).unwrap();
        assert_eq!(vals, vec![-2.0, 1.0, 1.0, 3.0, 3.0]);
        check_decomposition(&[0.0; 16], 4, 1e-12);
        let u = [1.0, 2.0, -1.0, 0.5];
        let r1: Vec<f64> = (0..16).map(|k| u[k / 4] * u[k % 4]).collect();
        check_decomposition(&r1, 4, 1e-12);
        let (vals, _) = symmetric_eigen(&r1, 4).unwrap();
        assert!((vals[3] - 6.25).abs() < 1e-12 && vals[0].abs() < 1e-12);
        assert!(symmetric_eigen(&[f64::NAN], 1).is_none());
    }

    #[test]
    fn eigen_solver_at_genome_size() {
        // The BSR genome of Mr. Star-Man has 290 genes.
        let n = 290;
        check_decomposition(&random_symmetric(n, 9), n, 1e-9);
    }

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
