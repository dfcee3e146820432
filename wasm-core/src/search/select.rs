//! Shared pieces of the population algorithms: roulette-wheel and linear-rank selection,
//! the rank-ordered population of the steady-state algorithms (Figs. 4, 5, 7), and the
//! "apply an operator with probability *rate*" step of Table 2.
//!
//! Invalid evaluations (−∞, or anything non-finite) are handled the same way everywhere:
//! they rank below every valid genome, they get selection weight 0 while any valid genome
//! exists, and only if *no* genome is valid does selection fall back to uniform.

use super::Operators;
use crate::rng::Rng;
use core::cmp::Ordering;

/// Linear rank selection pressure of the study's GAs and EP2 (the expected number of
/// offspring of the best genome; the worst valid genome gets 0) **\[default\]**.
pub const DEFAULT_SELECTION_PRESSURE: f64 = 2.0;

/// True for a usable fitness. The driver turns every non-finite value into −∞, but the
/// algorithms do not rely on it.
#[inline]
pub fn is_valid(fitness: f64) -> bool {
    fitness.is_finite()
}

/// The fitness as a sort key: invalid values become −∞ so the order is total.
#[inline]
pub fn key(fitness: f64) -> f64 {
    if fitness.is_finite() {
        fitness
    } else {
        f64::NEG_INFINITY
    }
}

/// Descending order of fitness (best first); invalid values last.
#[inline]
pub fn better_first(a: f64, b: f64) -> Ordering {
    key(b).partial_cmp(&key(a)).unwrap_or(Ordering::Equal)
}

/// Indices of `fitness` best first; ties keep index order (a stable sort), so the
/// result is a pure function of the values.
pub fn rank_order(fitness: &[f64]) -> Vec<usize> {
    let mut idx: Vec<usize> = (0..fitness.len()).collect();
    idx.sort_by(|&i, &j| better_first(fitness[i], fitness[j]));
    idx
}

/// A discrete distribution over indices, sampled by inverse CDF on cumulative weights.
#[derive(Clone, Debug)]
pub struct Wheel {
    cumulative: Vec<f64>,
    /// Used when every weight is 0: uniform over these indices.
    fallback: Vec<usize>,
}

impl Wheel {
    /// A wheel from non-negative finite `weights`; if they are all 0, spins are uniform
    /// over `fallback` (which must then be non-empty).
    pub fn from_weights(weights: &[f64], fallback: Vec<usize>) -> Self {
        let mut acc = 0.0;
        let cumulative = weights
            .iter()
            .map(|&w| {
                debug_assert!(w.is_finite() && w >= 0.0, "bad weight {w}");
                acc += w;
                acc
            })
            .collect();
        Wheel { cumulative, fallback }
    }

    /// Roulette-wheel selection (Goldberg) over raw fitness values: weights are the
    /// fitness shifted by the population minimum (so they are non-negative), scaled to
    /// [0, 1] so their sum cannot overflow. Invalid genomes weigh 0. If every weight is 0
    /// (all valid genomes equally fit, or none valid) a spin is uniform over the valid
    /// genomes, or over all when none is valid.
    pub fn roulette(fitness: &[f64]) -> Self {
        let valid: Vec<usize> = (0..fitness.len()).filter(|&i| is_valid(fitness[i])).collect();
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for &i in &valid {
            lo = lo.min(fitness[i]);
            hi = hi.max(fitness[i]);
        }
        // Halves keep `hi - lo` finite even for fitness values near ±f64::MAX.
        let span = hi * 0.5 - lo * 0.5;
        let weights: Vec<f64> = fitness
            .iter()
            .map(|&f| if is_valid(f) && span > 0.0 { ((f * 0.5 - lo * 0.5) / span).clamp(0.0, 1.0) } else { 0.0 })
            .collect();
        let fallback = if valid.is_empty() { (0..fitness.len()).collect() } else { valid };
        Wheel::from_weights(&weights, fallback)
    }

    /// Roulette-wheel selection by the fitness itself (no shift): a genome weighs its fitness,
    /// a negative or invalid one 0. Much gentler than [`roulette`](Self::roulette) when the
    /// fitness values are far from 0 (jump heights of 0.5–2.7 m); if every weight is 0 a
    /// spin is uniform over the valid genomes (all when none is valid).
    pub fn roulette_raw(fitness: &[f64]) -> Self {
        let valid: Vec<usize> = (0..fitness.len()).filter(|&i| is_valid(fitness[i])).collect();
        let hi = valid.iter().map(|&i| fitness[i]).fold(0.0, f64::max);
        // Scaled by the largest so the sum cannot overflow.
        let weights: Vec<f64> =
            fitness.iter().map(|&f| if is_valid(f) && hi > 0.0 { (f / hi).max(0.0) } else { 0.0 }).collect();
        let fallback = if valid.is_empty() { (0..fitness.len()).collect() } else { valid };
        Wheel::from_weights(&weights, fallback)
    }

    /// The roulette of `weights`' kind.
    pub fn roulette_of(weights: RouletteWeights, fitness: &[f64]) -> Self {
        match weights {
            RouletteWeights::Shifted => Wheel::roulette(fitness),
            RouletteWeights::Raw => Wheel::roulette_raw(fitness),
        }
    }

    /// Linear rank selection over a population of `n` genomes sorted best first, of
    /// which the first `n_valid` are valid. Rank `i` (0 = best) of the valid ones weighs
    /// `s − 2(s − 1)·i/(n_valid − 1)` for selection pressure `s` ∈ [1, 2]; invalid ones
    /// weigh 0. A single valid genome takes every spin; none valid means uniform.
    pub fn linear_rank(n: usize, n_valid: usize, pressure: f64) -> Self {
        let n_valid = n_valid.min(n);
        let weights: Vec<f64> = (0..n)
            .map(|i| {
                if i >= n_valid {
                    0.0
                } else if n_valid == 1 {
                    1.0
                } else {
                    let w = pressure - 2.0 * (pressure - 1.0) * i as f64 / (n_valid - 1) as f64;
                    w.max(0.0)
                }
            })
            .collect();
        Wheel::from_weights(&weights, (0..n).collect())
    }

    /// Number of slots.
    pub fn len(&self) -> usize {
        self.cumulative.len()
    }

    /// True for a wheel without slots.
    pub fn is_empty(&self) -> bool {
        self.cumulative.is_empty()
    }

    /// Probability of slot `i` (for tests and displays).
    pub fn probability(&self, i: usize) -> f64 {
        let total = self.cumulative.last().copied().unwrap_or(0.0);
        if total > 0.0 {
            let prev = if i == 0 { 0.0 } else { self.cumulative[i - 1] };
            (self.cumulative[i] - prev) / total
        } else if self.fallback.contains(&i) {
            1.0 / self.fallback.len() as f64
        } else {
            0.0
        }
    }

    /// Draw one index. One uniform variate per spin.
    pub fn spin(&self, rng: &mut Rng) -> usize {
        let total = self.cumulative.last().copied().unwrap_or(0.0);
        if total > 0.0 {
            let u = rng.uniform() * total;
            // First slot whose cumulative weight exceeds u: zero-weight slots are never
            // chosen because their cumulative value equals the previous one.
            let i = self.cumulative.partition_point(|&c| c <= u);
            if i < self.cumulative.len() {
                return i;
            }
            // u rounded up to `total`: take the last slot with positive weight.
            let mut j = self.cumulative.len() - 1;
            while j > 0 && self.cumulative[j - 1] >= self.cumulative[j] {
                j -= 1;
            }
            j
        } else {
            self.fallback[rng.below(self.fallback.len())]
        }
    }
}

/// An evaluated genome.
#[derive(Clone, Debug, PartialEq)]
pub struct Member {
    /// Genes.
    pub genome: Vec<f64>,
    /// Fitness (−∞ if invalid).
    pub fitness: f64,
}

/// A population kept in rank order, best first: the data structure of the steady-state
/// algorithms ("Insert child genomes in order into population; delete the lowest-ranked").
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RankedPop {
    members: Vec<Member>,
}

impl RankedPop {
    /// "Rank order the population": the evaluated rows of `batch`, sorted best first
    /// (a stable sort: equal fitness keeps row order).
    pub fn from_evaluated(batch: &super::Batch, fitness: &[f64]) -> Self {
        let mut members: Vec<Member> =
            batch.rows().zip(fitness).map(|(g, &f)| Member { genome: g.to_vec(), fitness: key(f) }).collect();
        members.sort_by(|a, b| better_first(a.fitness, b.fitness));
        RankedPop { members }
    }

    /// Number of members.
    pub fn len(&self) -> usize {
        self.members.len()
    }

    /// True for an empty population.
    pub fn is_empty(&self) -> bool {
        self.members.is_empty()
    }

    /// Members, best first.
    pub fn members(&self) -> &[Member] {
        &self.members
    }

    /// Member of rank `i` (0 = best).
    pub fn get(&self, i: usize) -> &Member {
        &self.members[i]
    }

    /// Number of valid members (they form a prefix, since invalid ones rank last).
    pub fn valid_count(&self) -> usize {
        self.members.partition_point(|m| is_valid(m.fitness))
    }

    /// Insert in rank order. A newcomer goes *ahead* of members of equal fitness, so
    /// that on a plateau the population keeps moving (neutral drift) instead of
    /// rejecting every equally fit child.
    pub fn insert(&mut self, genome: Vec<f64>, fitness: f64) {
        let f = key(fitness);
        let at = self.members.partition_point(|m| m.fitness > f);
        self.members.insert(at, Member { genome, fitness: f });
    }

    /// Delete lowest-ranked members until `len` remain.
    pub fn truncate(&mut self, len: usize) {
        self.members.truncate(len);
    }

    /// The linear-rank selection wheel for the current population.
    pub fn rank_wheel(&self, pressure: f64) -> Wheel {
        Wheel::linear_rank(self.len(), self.valid_count(), pressure)
    }
}

/// "Cross & mutate to generate two child genomes" with Table 2's rates: the pair is
/// crossed with probability `crossover_rate`, then each child is mutated with
/// probability `mutation_rate`. The draws happen in this fixed order.
pub fn cross_and_mutate(
    rng: &mut Rng,
    ops: &dyn Operators,
    a: &mut [f64],
    b: &mut [f64],
    crossover_rate: f64,
    mutation_rate: f64,
) {
    if rng.chance(crossover_rate) {
        ops.crossover(rng, a, b);
    }
    maybe_mutate(rng, ops, a, mutation_rate);
    maybe_mutate(rng, ops, b, mutation_rate);
}

/// What a roulette wheel weighs genomes by.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[cfg_attr(test, derive(ts_rs::TS))]
#[serde(rename_all = "camelCase")]
pub enum RouletteWeights {
    /// The fitness shifted by the population's minimum (MODEL.md §5.2) **\[default\]**.
    #[default]
    Shifted,
    /// The fitness itself, negative values as 0 (an ablation).
    Raw,
}

/// Most tries at a generation or step with at least one changed child before an algorithm
/// that skips unchanged copies evaluates copies after all (with mutation and crossover off,
/// every child is a copy).
pub const MAX_CLONE_TRIES: usize = 1000;

/// The fitness of `child` if it is a bit-for-bit copy of one of `parents` (then evaluating
/// it again would give that fitness: evaluations are deterministic).
pub fn clone_fitness(child: &[f64], parents: &[(&[f64], f64)]) -> Option<f64> {
    parents.iter().find(|(g, _)| *g == child).map(|&(_, f)| f)
}

/// Mutate `genome` with probability `mutation_rate` (Table 2's "mutation rate").
pub fn maybe_mutate(rng: &mut Rng, ops: &dyn Operators, genome: &mut [f64], mutation_rate: f64) {
    if rng.chance(mutation_rate) {
        ops.mutate(rng, genome);
    }
}

/// A fresh random genome from the operators' initial distribution.
pub fn random_genome(rng: &mut Rng, ops: &dyn Operators) -> Vec<f64> {
    let mut g = vec![0.0; ops.dim()];
    ops.init(rng, &mut g);
    g
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::search::Batch;

    fn frequencies(w: &Wheel, draws: usize, seed: u64) -> Vec<f64> {
        let mut rng = Rng::new(seed);
        let mut count = vec![0usize; w.len()];
        for _ in 0..draws {
            count[w.spin(&mut rng)] += 1;
        }
        count.iter().map(|&c| c as f64 / draws as f64).collect()
    }

    #[test]
    fn linear_rank_pressure_two_probabilities() {
        // n = 4, s = 2: weights 2, 4/3, 2/3, 0 → 1/2, 1/3, 1/6, 0.
        let w = Wheel::linear_rank(4, 4, 2.0);
        let expect = [0.5, 1.0 / 3.0, 1.0 / 6.0, 0.0];
        for (i, e) in expect.iter().enumerate() {
            assert!((w.probability(i) - e).abs() < 1e-12, "p[{i}] = {}", w.probability(i));
        }
        let f = frequencies(&w, 200_000, 3);
        for (i, e) in expect.iter().enumerate() {
            assert!((f[i] - e).abs() < 0.005, "freq[{i}] = {} vs {e}", f[i]);
        }
        assert_eq!(f[3], 0.0, "the worst genome is never chosen at pressure 2");
    }

    #[test]
    fn linear_rank_pressure_one_is_uniform_and_invalid_never_chosen() {
        let w = Wheel::linear_rank(5, 5, 1.0);
        for i in 0..5 {
            assert!((w.probability(i) - 0.2).abs() < 1e-12);
        }
        // Two invalid members at the bottom: the ranking runs over the 3 valid ones.
        let w = Wheel::linear_rank(5, 3, 2.0);
        let f = frequencies(&w, 50_000, 4);
        assert_eq!(f[3] + f[4], 0.0);
        assert!((f[0] - 2.0 / 3.0).abs() < 0.01 && (f[1] - 1.0 / 3.0).abs() < 0.01);
        // Nothing valid: uniform over everyone.
        let w = Wheel::linear_rank(4, 0, 2.0);
        let f = frequencies(&w, 40_000, 5);
        assert!(f.iter().all(|&p| (p - 0.25).abs() < 0.01), "{f:?}");
        // One valid: always it.
        let w = Wheel::linear_rank(3, 1, 2.0);
        assert_eq!(frequencies(&w, 1000, 6), vec![1.0, 0.0, 0.0]);
    }

    #[test]
    fn roulette_shifts_by_minimum_and_ignores_invalid() {
        let fit = [3.0, f64::NEG_INFINITY, 1.0, 5.0, f64::NAN];
        let w = Wheel::roulette(&fit);
        // Shifted weights 2, 0, 0, 4, 0 → probabilities 1/3, 0, 0, 2/3, 0.
        let expect = [1.0 / 3.0, 0.0, 0.0, 2.0 / 3.0, 0.0];
        for (i, e) in expect.iter().enumerate() {
            assert!((w.probability(i) - e).abs() < 1e-12);
            assert!(w.probability(i).is_finite());
        }
        let f = frequencies(&w, 60_000, 7);
        assert_eq!(f[1] + f[2] + f[4], 0.0);
        assert!((f[3] - 2.0 / 3.0).abs() < 0.01);
        // Negative fitness works the same way.
        let w = Wheel::roulette(&[-10.0, -12.0, -11.0]);
        assert!((w.probability(0) - 2.0 / 3.0).abs() < 1e-12);
        // Huge magnitudes stay finite.
        let w = Wheel::roulette(&[f64::MAX, -f64::MAX, 0.0]);
        assert!((0..3).all(|i| w.probability(i).is_finite()));
        assert!(w.probability(0) > 0.6);
    }

    #[test]
    fn raw_roulette_weighs_by_the_fitness_itself() {
        let w = Wheel::roulette_raw(&[1.0, 3.0, -2.0, f64::NEG_INFINITY]);
        let mut rng = Rng::new(4);
        let mut counts = [0usize; 4];
        for _ in 0..40_000 {
            counts[w.spin(&mut rng)] += 1;
        }
        // 1 : 3, the negative and the invalid genome never.
        assert_eq!((counts[2], counts[3]), (0, 0));
        let ratio = counts[1] as f64 / counts[0] as f64;
        assert!((ratio - 3.0).abs() < 0.15, "{counts:?}");
        // All at or below 0: uniform over the valid genomes.
        let w = Wheel::roulette_raw(&[-1.0, f64::NEG_INFINITY, 0.0]);
        let picks: std::collections::BTreeSet<usize> = (0..200).map(|_| w.spin(&mut rng)).collect();
        assert_eq!(picks.into_iter().collect::<Vec<_>>(), vec![0, 2]);
    }

    #[test]
    fn roulette_degenerate_cases_are_uniform() {
        // All equal: uniform over the valid ones only.
        let w = Wheel::roulette(&[2.0, f64::NEG_INFINITY, 2.0, 2.0]);
        let f = frequencies(&w, 30_000, 8);
        assert_eq!(f[1], 0.0);
        assert!((f[0] - 1.0 / 3.0).abs() < 0.015 && (f[3] - 1.0 / 3.0).abs() < 0.015);
        // All invalid: uniform over all.
        let w = Wheel::roulette(&[f64::NEG_INFINITY; 4]);
        let f = frequencies(&w, 40_000, 9);
        assert!(f.iter().all(|&p| (p - 0.25).abs() < 0.015), "{f:?}");
    }

    #[test]
    fn ranked_population_inserts_in_order_and_drops_the_worst() {
        let mut b = Batch::new(1);
        for x in [1.0, 4.0, f64::NEG_INFINITY, 2.0] {
            b.push(&[x]);
        }
        let fit: Vec<f64> = b.rows().map(|r| r[0]).collect();
        let mut p = RankedPop::from_evaluated(&b, &fit);
        let order: Vec<f64> = p.members().iter().map(|m| m.fitness).collect();
        assert_eq!(order, vec![4.0, 2.0, 1.0, f64::NEG_INFINITY]);
        assert_eq!(p.valid_count(), 3);
        // A newcomer of equal fitness goes ahead of the incumbent.
        p.insert(vec![99.0], 2.0);
        assert_eq!(p.get(1).genome, vec![99.0]);
        p.insert(vec![5.0], f64::NAN);
        assert_eq!(p.get(5).fitness, f64::NEG_INFINITY);
        p.truncate(4);
        let order: Vec<f64> = p.members().iter().map(|m| m.fitness).collect();
        assert_eq!(order, vec![4.0, 2.0, 2.0, 1.0]);
    }

    #[test]
    fn rank_order_is_stable() {
        let f = [1.0, 3.0, f64::NEG_INFINITY, 3.0, 0.0];
        assert_eq!(rank_order(&f), vec![1, 3, 0, 4, 2]);
    }
}
