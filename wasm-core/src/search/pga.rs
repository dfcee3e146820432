//! Fukunaga, Marks & Ngo, Fig. 2: the massively parallel GA of Ngo & Marks (PGA), one
//! genome per processor of a toroidal grid.
//!
//! ```text
//! do parallel
//!     Randomize genome
//! end do
//! for generation = 1 to number_of_generations
//!     do parallel
//!         Evaluate genome
//!         Select mate genome from a nearby processor
//!         Cross genome with mate genome
//!         Mutate new genome
//!     end do
//! end for
//! ```
//! Details the figure leaves open **\[default\]** (MODEL.md §5): a 20 × 20 torus; the mate is
//! the fittest of the 8 surrounding cells (ties: first in [`NEIGHBOUR_OFFSETS`] order);
//! the child is the first offspring of `crossover(cell, mate)`, then mutated; it replaces
//! the cell's genome if it is not worse. The figure crosses and mutates unconditionally,
//! so the preset uses rates 1.0. One `ask` is one generation: the children of all cells,
//! in row-major cell order, all bred from the previous generation (synchronous update).

use super::select::{key, maybe_mutate, random_genome};
use super::{Batch, Operators, Search};
use crate::rng::Rng;

/// The 8 neighbours as (row, column) offsets, in the order ties are broken.
pub const NEIGHBOUR_OFFSETS: [(isize, isize); 8] =
    [(-1, -1), (-1, 0), (-1, 1), (0, -1), (0, 1), (1, -1), (1, 0), (1, 1)];

/// Parameters of the PGA.
#[derive(Clone, Debug, PartialEq)]
pub struct PgaParams {
    /// Grid columns (≥ 3 so the 8 neighbours are distinct cells).
    pub width: usize,
    /// Grid rows (≥ 3).
    pub height: usize,
    /// Probability that a cell's genome is crossed with its mate.
    pub crossover_rate: f64,
    /// Probability that the new genome is mutated.
    pub mutation_rate: f64,
}

/// The 8 neighbours of cell `cell` (row-major index) on a `width` × `height` torus, in
/// [`NEIGHBOUR_OFFSETS`] order.
pub fn torus_neighbours(cell: usize, width: usize, height: usize) -> [usize; 8] {
    let (r, c) = ((cell / width) as isize, (cell % width) as isize);
    let (w, h) = (width as isize, height as isize);
    NEIGHBOUR_OFFSETS.map(|(dr, dc)| {
        let rr = (r + dr).rem_euclid(h);
        let cc = (c + dc).rem_euclid(w);
        (rr * w + cc) as usize
    })
}

/// Toroidal-grid GA with fittest-neighbour mating.
#[derive(Clone, Debug)]
pub struct Pga {
    params: PgaParams,
    /// Cell genomes (row-major), empty until the first generation is told.
    genomes: Vec<Vec<f64>>,
    fitness: Vec<f64>,
    /// Neighbour table, computed once.
    neighbours: Vec<[usize; 8]>,
}

impl Pga {
    /// A PGA; `width` and `height` must be ≥ 3.
    pub fn new(params: PgaParams) -> Self {
        let neighbours =
            (0..params.width * params.height).map(|i| torus_neighbours(i, params.width, params.height)).collect();
        Pga { params, genomes: Vec::new(), fitness: Vec::new(), neighbours }
    }

    /// The fittest neighbour of `cell` (first in offset order on ties).
    pub fn mate_of(&self, cell: usize) -> usize {
        let mut best = self.neighbours[cell][0];
        for &n in &self.neighbours[cell][1..] {
            if self.fitness[n] > self.fitness[best] {
                best = n;
            }
        }
        best
    }

    /// Current fitness per cell.
    pub fn fitness(&self) -> &[f64] {
        &self.fitness
    }
}

impl Search for Pga {
    fn ask(&mut self, rng: &mut Rng, ops: &dyn Operators) -> Batch {
        let cells = self.params.width * self.params.height;
        let mut batch = Batch::with_capacity(ops.dim(), cells);
        if self.genomes.is_empty() {
            for _ in 0..cells {
                batch.push(&random_genome(rng, ops));
            }
            return batch;
        }
        let mut mate = vec![0.0; ops.dim()];
        for cell in 0..cells {
            let mut child = self.genomes[cell].clone();
            mate.copy_from_slice(&self.genomes[self.mate_of(cell)]);
            if rng.chance(self.params.crossover_rate) {
                ops.crossover(rng, &mut child, &mut mate);
            }
            maybe_mutate(rng, ops, &mut child, self.params.mutation_rate);
            batch.push(&child);
        }
        batch
    }

    fn tell(&mut self, _rng: &mut Rng, _ops: &dyn Operators, batch: &Batch, fitness: &[f64]) {
        if self.genomes.is_empty() {
            self.genomes = batch.rows().map(<[f64]>::to_vec).collect();
            self.fitness = fitness.iter().map(|&f| key(f)).collect();
            return;
        }
        for (cell, (g, &f)) in batch.rows().zip(fitness).enumerate() {
            let f = key(f);
            if f >= self.fitness[cell] {
                self.genomes[cell].copy_from_slice(g);
                self.fitness[cell] = f;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::search::test_ops::Line;

    #[test]
    fn neighbours_wrap_around_the_torus() {
        // Corner of a 20 × 20 grid.
        assert_eq!(torus_neighbours(0, 20, 20), [399, 380, 381, 19, 1, 39, 20, 21]);
        // Last cell.
        assert_eq!(torus_neighbours(399, 20, 20), [378, 379, 360, 398, 380, 18, 19, 0]);
        // Interior cell (row 5, column 7), and a non-square grid.
        assert_eq!(torus_neighbours(107, 20, 20), [86, 87, 88, 106, 108, 126, 127, 128]);
        assert_eq!(torus_neighbours(4, 5, 3), [13, 14, 10, 3, 0, 8, 9, 5]);
        for cell in 0..400 {
            let mut n = torus_neighbours(cell, 20, 20).to_vec();
            n.sort();
            n.dedup();
            assert_eq!(n.len(), 8);
            assert!(!n.contains(&cell));
        }
    }

    #[test]
    fn mate_is_the_fittest_neighbour_and_children_replace_if_not_worse() {
        let ops = Line;
        let mut rng = Rng::new(4);
        let mut p = Pga::new(PgaParams { width: 3, height: 3, crossover_rate: 1.0, mutation_rate: 1.0 });
        let init = p.ask(&mut rng, &ops);
        let f = [0.0, 1.0, 2.0, 3.0, 8.0, 5.0, f64::NEG_INFINITY, 7.0, 8.0];
        p.tell(&mut rng, &ops, &init, &f);
        // On a 3 × 3 torus every other cell is a neighbour: ties at 8.0 go to the first
        // in offset order.
        assert_eq!(torus_neighbours(0, 3, 3), [8, 6, 7, 2, 1, 5, 3, 4]);
        assert_eq!(p.mate_of(0), 8, "cells 8 and 4 tie at 8.0; 8 comes first for cell 0");
        assert_eq!(torus_neighbours(8, 3, 3)[0], 4);
        assert_eq!(p.mate_of(8), 4, "and 4 comes first for cell 8");
        assert_eq!(p.mate_of(7), 4);
        let kids = p.ask(&mut rng, &ops);
        let mut kf = vec![-1.0; 9];
        kf[3] = 3.0; // equal: replaces
        kf[4] = 7.5; // worse: kept out
        kf[6] = -5.0; // valid beats invalid
        p.tell(&mut rng, &ops, &kids, &kf);
        assert_eq!(p.fitness(), &[0.0, 1.0, 2.0, 3.0, 8.0, 5.0, -5.0, 7.0, 8.0]);
        assert_eq!(p.genomes[3], kids.row(3));
        assert_eq!(p.genomes[4], init.row(4));
    }
}
