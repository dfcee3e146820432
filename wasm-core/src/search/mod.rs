//! Search: one ask/tell interface for every algorithm, and the driver that does the
//! shared bookkeeping (budget, best-so-far after every evaluation, invalid count).
//!
//! Fitness is "higher is better"; an invalid evaluation arrives as `f64::NEG_INFINITY`.
//!
//! Algorithms (one module each, following the figures of Fukunaga, Marks & Ngo):
//! [`rgt`] (baseline), [`gga`] (Fig. 3), [`ssga`] (Fig. 4), [`dga`] (Fig. 5),
//! [`ep1`] (Fig. 6), [`ep2`] (Fig. 7), [`shc`] (Fig. 8), [`sphc`] (Fig. 9),
//! [`pga`] (Fig. 2), the modern baselines [`cma_es`] and [`sep_cma`] (sep-CMA-ES with IPOP
//! restarts), and the quality-diversity search [`map_elites`] over an [`archive`] of
//! elites. [`presets`] names the parameter
//! sets of the study's Table 2; [`driver`] runs any of them against a budget;
//! [`run_preset`] is the one-call helper for experiments.
//!
//! A typical run:
//! ```
//! use evomotion_core::rng::Rng;
//! use evomotion_core::search::{presets, run_preset, Operators};
//!
//! struct Cube;
//! impl Operators for Cube {
//!     fn dim(&self) -> usize { 4 }
//!     fn init(&self, rng: &mut Rng, g: &mut [f64]) { for x in g { *x = rng.uniform(); } }
//!     fn mutate(&self, rng: &mut Rng, g: &mut [f64]) {
//!         let i = rng.below(g.len());
//!         g[i] = (g[i] + 0.1 * rng.normal()).clamp(0.0, 1.0);
//!     }
//!     fn crossover(&self, _rng: &mut Rng, a: &mut [f64], b: &mut [f64]) { a[0..2].swap_with_slice(&mut b[0..2]); }
//!     fn bounds(&self, _gene: usize) -> (f64, f64) { (0.0, 1.0) }
//!     fn repair(&self, g: &mut [f64]) { for x in g { *x = x.clamp(0.0, 1.0); } }
//! }
//!
//! let spec = presets::preset("SPHC-1").unwrap();
//! let result = run_preset(&spec, &Cube, &mut |g: &[f64]| g.iter().sum(), 500, 0).unwrap();
//! assert_eq!(result.curve.len(), 500);
//! assert!(result.best_fitness > 3.0);
//! ```

use crate::rng::Rng;

pub mod archive;
pub mod cma_es;
pub mod dga;
pub mod driver;
pub mod ep1;
pub mod ep2;
pub mod gga;
pub mod map_elites;
pub mod pga;
pub mod presets;
pub mod rgt;
pub mod select;
pub mod sep_cma;
pub mod shc;
pub mod sphc;
pub mod ssga;

pub use driver::{checkpoints, shard_rows, Checkpoint, Climb, Driver, RunResult};
pub use presets::{preset, preset_names, AlgorithmId, AlgorithmSpec};

/// Genome operators a search uses. The BSR controller genome implements this
/// (`controller::genome::GenomeOps`), and so do the synthetic objectives of the tests.
pub trait Operators {
    /// Number of genes.
    fn dim(&self) -> usize;
    /// Fill `genome` with a random initial genome.
    fn init(&self, rng: &mut Rng, genome: &mut [f64]);
    /// Mutate `genome` in place.
    fn mutate(&self, rng: &mut Rng, genome: &mut [f64]);
    /// Cross two genomes in place (they become the two children).
    fn crossover(&self, rng: &mut Rng, a: &mut [f64], b: &mut [f64]);
    /// Per-gene lower and upper bounds, for algorithms that sample freely (CMA-ES).
    fn bounds(&self, gene: usize) -> (f64, f64);
    /// Project a freely sampled genome back into the valid set (clip, re-sort boxes).
    fn repair(&self, genome: &mut [f64]);
}

/// Candidates to evaluate, as rows of `dim` genes.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Batch {
    /// Genes per row.
    pub dim: usize,
    /// Row-major genes, `len = rows * dim`.
    pub genes: Vec<f64>,
}

impl Batch {
    /// An empty batch of rows with `dim` genes.
    pub fn new(dim: usize) -> Self {
        Batch { dim, genes: Vec::new() }
    }
    /// An empty batch with room for `rows` rows.
    pub fn with_capacity(dim: usize, rows: usize) -> Self {
        Batch { dim, genes: Vec::with_capacity(dim * rows) }
    }
    /// Number of rows.
    pub fn len(&self) -> usize {
        self.genes.len().checked_div(self.dim).unwrap_or(0)
    }
    /// True when there are no rows.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Row `i`.
    pub fn row(&self, i: usize) -> &[f64] {
        &self.genes[i * self.dim..(i + 1) * self.dim]
    }
    /// Append a row.
    pub fn push(&mut self, row: &[f64]) {
        debug_assert_eq!(row.len(), self.dim);
        self.genes.extend_from_slice(row);
    }
    /// Iterate over the rows in order.
    pub fn rows(&self) -> impl Iterator<Item = &[f64]> + '_ {
        // `max(1)` keeps `chunks_exact` well-defined for the degenerate dim 0 (no rows).
        self.genes.chunks_exact(self.dim.max(1))
    }
    /// Keep only the first `rows` rows.
    pub fn truncate(&mut self, rows: usize) {
        self.genes.truncate(rows * self.dim);
    }
}

/// Every algorithm implements this.
///
/// Contract (the [`Driver`] keeps it): `ask` and `tell` alternate, starting with `ask`;
/// `tell` receives the batch `ask` returned with one fitness per row, in row order. All
/// randomness comes from the `rng` argument (or from streams derived from the seed given
/// to [`Search::start`]), so a run is a pure function of configuration and seed. The last
/// batch of a run may be cut short by the budget; it is then never told.
pub trait Search: SearchClone {
    /// The next candidates to evaluate (a whole generation, or one or two).
    fn ask(&mut self, rng: &mut Rng, ops: &dyn Operators) -> Batch;
    /// Their fitness, in the same order; invalid evaluations arrive as −∞.
    fn tell(&mut self, rng: &mut Rng, ops: &dyn Operators, batch: &Batch, fitness: &[f64]);
    /// Called once with the run's seed before the first `ask`. Algorithms that keep
    /// their own random streams (dga: one per deme, `Rng::stream(seed, deme)`) derive
    /// them here; the default does nothing.
    fn start(&mut self, _seed: u64) {}
    /// How many of the next ask/tell rounds are *lineage-independent*: every one asks the
    /// same number of rows, row i of a round descends only from row i of the rounds before
    /// (or is fresh), and what a round asks — its rows' number and the random draws —
    /// depends on the fitness told only through each row's own lineage. The last of these
    /// rounds may couple the rows in its `tell` (SPHC reseeds there). Over such rounds a
    /// worker can evaluate only its share of the rows, telling −∞ for the others, and be
    /// put back in step afterwards by replaying the rounds with every row's fitness
    /// ([`Driver::climb`]). SPHC's hill climbers between reseeds and RG&T's independent
    /// samples have them; the default, 0, says every round couples all rows.
    ///
    /// Relies on the operators drawing a number of random values that does not depend
    /// on the genome's values (true of every [`Operators`] here); [`Driver::replay_climbed`]
    /// checks the owned rows it replays against those it climbed.
    fn independent_rounds(&self) -> usize {
        0
    }
    /// Whether this search's genomes may move as genomes it evaluated before (children are
    /// near copies of their parents): a run then remembers its motions to recall them
    /// ([`Recall`](crate::recall::Recall), docs/physics.md §10). True by default; RG&T's
    /// fresh samples never can, and remembering them costs its run a few per cent.
    fn recalls(&self) -> bool {
        true
    }
    /// Behaviour descriptors each evaluation must report to this search (quality-diversity
    /// search: [`DESCRIPTOR_COUNT`](crate::fitness::DESCRIPTOR_COUNT)); the driver then
    /// calls [`tell_described`](Self::tell_described) instead of `tell`. The default, 0,
    /// needs none.
    fn descriptor_count(&self) -> usize {
        0
    }
    /// `tell` with every row's descriptors (`descriptor_count()` values per row, row after
    /// row; NaN for an invalid evaluation). The default ignores them.
    fn tell_described(
        &mut self,
        rng: &mut Rng,
        ops: &dyn Operators,
        batch: &Batch,
        fitness: &[f64],
        _descriptors: &[f64],
    ) {
        self.tell(rng, ops, batch, fitness)
    }
}

/// A copy of a boxed search (for [`Driver::climb`]'s look-ahead); every `Search + Clone`
/// has it.
pub trait SearchClone {
    /// A boxed copy of this search in its current state.
    fn clone_box(&self) -> Box<dyn Search>;
}

impl<T: Search + Clone + 'static> SearchClone for T {
    fn clone_box(&self) -> Box<dyn Search> {
        Box::new(self.clone())
    }
}

/// Run the algorithm `spec` on `ops` for exactly `budget` evaluations of `evaluate`
/// (one genome in, fitness out; non-finite results count as invalid) with `seed`.
///
/// This is the one-call helper of the CLI and the experiments. The result depends only on
/// `spec`, the operators, the objective, `budget` and `seed`. Errors are the parameter
/// validation messages of [`AlgorithmSpec::build`].
pub fn run_preset(
    spec: &AlgorithmSpec,
    ops: &dyn Operators,
    evaluate: &mut dyn FnMut(&[f64]) -> f64,
    budget: usize,
    seed: u64,
) -> Result<RunResult, String> {
    let search = spec.build(ops.dim())?;
    if search.descriptor_count() > 0 {
        return Err(format!(
            "{}: a quality-diversity search needs behaviour descriptors; run it with Driver::run_described",
            spec.algorithm.as_str()
        ));
    }
    let mut driver = Driver::new(search, ops.dim(), budget, seed);
    driver.run_each(ops, evaluate);
    Ok(driver.into_result())
}

/// Small operator sets for the unit tests of the algorithm files.
#[cfg(test)]
pub(crate) mod test_ops {
    use super::Operators;
    use crate::rng::Rng;

    /// One gene in [0, 1]: uniform start, Gaussian steps, crossover swaps.
    pub struct Line;

    impl Operators for Line {
        fn dim(&self) -> usize {
            1
        }
        fn init(&self, rng: &mut Rng, g: &mut [f64]) {
            g[0] = rng.uniform();
        }
        fn mutate(&self, rng: &mut Rng, g: &mut [f64]) {
            g[0] = (g[0] + 0.1 * rng.normal()).clamp(0.0, 1.0);
        }
        fn crossover(&self, _rng: &mut Rng, a: &mut [f64], b: &mut [f64]) {
            a.swap_with_slice(b);
        }
        fn bounds(&self, _gene: usize) -> (f64, f64) {
            (0.0, 1.0)
        }
        fn repair(&self, g: &mut [f64]) {
            g[0] = g[0].clamp(0.0, 1.0);
        }
    }

    /// `dim` genes in [0, 1]: uniform start, 1 + Poisson(1) genes + N(0, 0.1), two-point
    /// crossover.
    pub struct Cube {
        pub dim: usize,
    }

    impl Operators for Cube {
        fn dim(&self) -> usize {
            self.dim
        }
        fn init(&self, rng: &mut Rng, g: &mut [f64]) {
            for x in g {
                *x = rng.uniform();
            }
        }
        fn mutate(&self, rng: &mut Rng, g: &mut [f64]) {
            for _ in 0..1 + rng.poisson(1.0) {
                let i = rng.below(g.len());
                g[i] = (g[i] + 0.1 * rng.normal()).clamp(0.0, 1.0);
            }
        }
        fn crossover(&self, rng: &mut Rng, a: &mut [f64], b: &mut [f64]) {
            let (mut i, mut j) = (rng.below(a.len() + 1), rng.below(a.len() + 1));
            if i > j {
                core::mem::swap(&mut i, &mut j);
            }
            a[i..j].swap_with_slice(&mut b[i..j]);
        }
        fn bounds(&self, _gene: usize) -> (f64, f64) {
            (0.0, 1.0)
        }
        fn repair(&self, g: &mut [f64]) {
            for x in g {
                *x = x.clamp(0.0, 1.0);
            }
        }
    }
}
