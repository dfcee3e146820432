//! MAP-Elites — Mouret, J.-B. & Clune, J. (2015). *Illuminating search spaces by mapping
//! elites.* arXiv:1504.04909.
//!
//! ```text
//! for i = 1 to I
//!   if i < G then x' = random_solution()
//!   else x = random_selection(X); x' = random_variation(x)
//!   b' = feature_descriptor(x'); p' = performance(x')
//!   if P(b') = ∅ or P(b') < p' then P(b') = p'; X(b') = x'
//! ```
//! The archive X is this search's whole state (MODEL.md §5.7). A batch is `population`
//! candidates: random genomes until `initial_samples` have been told (or while the archive
//! is empty), then copies of elites drawn uniformly from the filled cells, crossed with a
//! second drawn elite (with the crossover rate) and mutated (with the mutation rate), all
//! with the genome's own operators. The candidates of a batch depend only on the archive,
//! so a batch can be cut over workers like a generation.

use super::archive::{Archive, Grid};
use super::select::{maybe_mutate, random_genome};
use super::{Batch, Operators, Search};
use crate::fitness::DESCRIPTOR_COUNT;
use crate::rng::Rng;

/// Random genomes MAP-Elites evaluates before it starts selecting from the archive, when a
/// spec does not say **\[default\]**.
pub const DEFAULT_INITIAL_SAMPLES: usize = 1000;

/// Parameters of MAP-Elites.
#[derive(Clone, Debug, PartialEq)]
pub struct MapElitesParams {
    /// Candidates per batch.
    pub population: usize,
    /// Random genomes told before selection starts.
    pub initial_samples: usize,
    /// Probability that a child is mutated.
    pub mutation_rate: f64,
    /// Probability that a child is crossed with a second elite first.
    pub crossover_rate: f64,
    /// The behaviour grid.
    pub grid: Grid,
}

/// MAP-Elites over a behaviour grid.
#[derive(Clone, Debug)]
pub struct MapElites {
    params: MapElitesParams,
    archive: Archive,
    /// Evaluations told so far (an elite's `found_at` counts them).
    told: usize,
}

impl MapElites {
    /// A MAP-Elites search with an empty archive.
    pub fn new(params: MapElitesParams) -> Self {
        MapElites { archive: Archive::new(params.grid), params, told: 0 }
    }

    /// The archive (the search's population).
    pub fn archive(&self) -> &Archive {
        &self.archive
    }
}

impl Search for MapElites {
    fn ask(&mut self, rng: &mut Rng, ops: &dyn Operators) -> Batch {
        let n = self.params.population;
        let mut batch = Batch::with_capacity(ops.dim(), n);
        let filled = self.archive.filled();
        if self.told < self.params.initial_samples || filled.is_empty() {
            for _ in 0..n {
                batch.push(&random_genome(rng, ops));
            }
            return batch;
        }
        let elite = |rng: &mut Rng| &self.archive.elite(filled[rng.below(filled.len())]).expect("filled").genome;
        for _ in 0..n {
            let mut child = elite(rng).clone();
            if rng.chance(self.params.crossover_rate) {
                let mut mate = elite(rng).clone();
                ops.crossover(rng, &mut child, &mut mate);
            }
            maybe_mutate(rng, ops, &mut child, self.params.mutation_rate);
            batch.push(&child);
        }
        batch
    }

    /// Without descriptors nothing can be placed: the rows only count as told.
    fn tell(&mut self, _rng: &mut Rng, _ops: &dyn Operators, batch: &Batch, _fitness: &[f64]) {
        self.told += batch.len();
    }

    fn descriptor_count(&self) -> usize {
        DESCRIPTOR_COUNT
    }

    fn tell_described(
        &mut self,
        _rng: &mut Rng,
        _ops: &dyn Operators,
        batch: &Batch,
        fitness: &[f64],
        descriptors: &[f64],
    ) {
        for (i, (row, &f)) in batch.rows().zip(fitness).enumerate() {
            let d = &descriptors[i * DESCRIPTOR_COUNT..(i + 1) * DESCRIPTOR_COUNT];
            self.archive.offer(row, f, d, self.told + i + 1);
        }
        self.told += batch.len();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fitness::Descriptor;
    use crate::search::archive::GridAxis;
    use crate::search::test_ops::Cube;
    use crate::search::Driver;

    /// Descriptors of a genome of the unit cube: its first two genes as airtime and rotation.
    fn describe(g: &[f64]) -> [f64; DESCRIPTOR_COUNT] {
        [g[0], 0.0, 0.0, 0.0, g[1]]
    }

    fn params() -> MapElitesParams {
        MapElitesParams {
            population: 10,
            initial_samples: 50,
            mutation_rate: 1.0,
            crossover_rate: 0.2,
            grid: Grid {
                x: GridAxis { descriptor: Descriptor::Airtime, min: 0.0, max: 1.0, bins: 10 },
                y: GridAxis { descriptor: Descriptor::Rotation, min: 0.0, max: 1.0, bins: 10 },
            },
        }
    }

    #[test]
    fn fills_the_grid_and_keeps_the_fittest_per_cell() {
        let ops = Cube { dim: 4 };
        let mut d = Driver::mapping(Box::new(MapElites::new(params())), 4, 3000, 7, params().grid);
        d.run_described(&ops, &mut |g, out| {
            out.copy_from_slice(&describe(g));
            g[2] + g[3]
        });
        let a = d.archive().unwrap();
        assert!(a.coverage() > 0.9, "coverage {}", a.coverage());
        for &c in a.filled() {
            let e = a.elite(c).unwrap();
            assert_eq!(a.grid().cell(&describe(&e.genome)), Some(c));
            assert_eq!(e.fitness, e.genome[2] + e.genome[3]);
        }
        // Selection improves the cells: the mean elite is far above a random genome's 1.0.
        let mean = a.filled().iter().map(|&c| a.elite(c).unwrap().fitness).sum::<f64>() / a.filled().len() as f64;
        assert!(mean > 1.6, "mean elite fitness {mean}");
    }

    #[test]
    fn random_until_the_initial_samples_are_told_then_children_of_elites() {
        let ops = Cube { dim: 4 };
        // No variation: a child is then exactly an elite's genome.
        let mut s = MapElites::new(MapElitesParams { mutation_rate: 0.0, crossover_rate: 0.0, ..params() });
        let mut rng = Rng::new(1);
        for round in 0..6 {
            let b = s.ask(&mut rng, &ops);
            let is_elite = |row: &[f64]| s.archive.filled().iter().any(|&c| s.archive.elite(c).unwrap().genome == row);
            // Five rounds of 10 random genomes (50 initial samples), then copies of elites.
            assert_eq!(b.rows().all(is_elite), round == 5, "round {round}");
            let f: Vec<f64> = b.rows().map(|g| g[2]).collect();
            let desc: Vec<f64> = b.rows().flat_map(describe).collect();
            s.tell_described(&mut rng, &ops, &b, &f, &desc);
        }
        assert_eq!(s.told, 60);
    }
}
