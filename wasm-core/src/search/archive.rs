//! A behaviour grid and its archive of elites (MODEL.md §5.7): the best genome found for
//! every cell of a grid over two behaviour descriptors. MAP-Elites searches with one; the
//! driver keeps one for any run that maps its evaluations, so the atlas of a single-objective
//! search can be compared with MAP-Elites' on the same grid.

use crate::fitness::{Descriptor, DESCRIPTOR_COUNT};
use serde::{Deserialize, Serialize};

/// Most bins along one axis (a 100 × 100 grid already holds 10,000 elites).
pub const MAX_BINS: usize = 100;

/// One axis of a grid: a descriptor's range cut into equal bins. Values outside the range
/// fall into the outermost bins.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(test, derive(ts_rs::TS))]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub struct GridAxis {
    /// The descriptor along this axis.
    pub descriptor: Descriptor,
    /// Lower edge of the first bin (in the descriptor's unit).
    pub min: f64,
    /// Upper edge of the last bin.
    pub max: f64,
    /// Number of bins, 1 to [`MAX_BINS`].
    pub bins: usize,
}

impl GridAxis {
    /// The descriptor's default range in `bins` bins.
    pub fn of(descriptor: Descriptor, bins: usize) -> GridAxis {
        let (min, max) = descriptor.default_range();
        GridAxis { descriptor, min, max, bins }
    }

    /// The bin of `value` (NaN has none).
    pub fn bin(&self, value: f64) -> Option<usize> {
        if value.is_nan() {
            return None;
        }
        let t = (value - self.min) / (self.max - self.min) * self.bins as f64;
        // `as usize` saturates: below the range → 0; above → clamped to the last bin.
        Some((t.max(0.0) as usize).min(self.bins - 1))
    }

    fn validate(&self, which: &str) -> Result<(), String> {
        let name = self.descriptor.name();
        if !(self.min.is_finite() && self.max.is_finite() && self.min < self.max) {
            return Err(format!(
                "grid: the {which} axis ({name}) needs finite min < max (got {} … {})",
                self.min, self.max
            ));
        }
        if self.bins == 0 || self.bins > MAX_BINS {
            return Err(format!("grid: the {which} axis ({name}) needs 1 to {MAX_BINS} bins (got {})", self.bins));
        }
        Ok(())
    }
}

/// A grid over two descriptors; cell `bin_x + bins_x · bin_y`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(test, derive(ts_rs::TS))]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
pub struct Grid {
    /// The horizontal axis.
    pub x: GridAxis,
    /// The vertical axis.
    pub y: GridAxis,
}

impl Default for Grid {
    /// Airtime × distance, 20 × 20: jumps, walks and leaps land in different cells.
    fn default() -> Self {
        Grid { x: GridAxis::of(Descriptor::Airtime, 20), y: GridAxis::of(Descriptor::Distance, 20) }
    }
}

impl Grid {
    /// Check the axes.
    pub fn validate(&self) -> Result<(), String> {
        self.x.validate("x")?;
        self.y.validate("y")?;
        if self.x.descriptor == self.y.descriptor {
            return Err(format!("grid: both axes are {}; choose two different descriptors", self.x.descriptor.name()));
        }
        Ok(())
    }

    /// Number of cells.
    pub fn cells(&self) -> usize {
        self.x.bins * self.y.bins
    }

    /// The cell of a motion's descriptors ([`Descriptor::ALL`] order), if they are numbers.
    pub fn cell(&self, descriptors: &[f64]) -> Option<usize> {
        let bx = self.x.bin(descriptors[self.x.descriptor.index()])?;
        let by = self.y.bin(descriptors[self.y.descriptor.index()])?;
        Some(bx + self.x.bins * by)
    }
}

/// The best motion found for one cell.
#[derive(Clone, Debug, PartialEq)]
pub struct Elite {
    /// Its fitness (finite).
    pub fitness: f64,
    /// All its descriptors, in [`Descriptor::ALL`] order.
    pub descriptors: [f64; DESCRIPTOR_COUNT],
    /// Which evaluation of the run found it (1-based).
    pub found_at: usize,
    /// Its genome.
    pub genome: Vec<f64>,
}

/// The elites of a grid's cells.
#[derive(Clone, Debug)]
pub struct Archive {
    grid: Grid,
    elites: Vec<Option<Elite>>,
    /// Filled cells, in the order they were first filled (what selection draws from).
    filled: Vec<usize>,
}

impl Archive {
    /// An empty archive over `grid` (validated by the caller).
    pub fn new(grid: Grid) -> Archive {
        Archive { grid, elites: vec![None; grid.cells()], filled: Vec::new() }
    }

    /// The grid.
    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// Offer a motion: it becomes its cell's elite if the cell is empty or it is strictly
    /// fitter. Invalid motions (non-finite fitness or descriptors) are never kept. Returns
    /// whether it was kept.
    pub fn offer(&mut self, genome: &[f64], fitness: f64, descriptors: &[f64], found_at: usize) -> bool {
        if !fitness.is_finite() {
            return false;
        }
        let Some(cell) = self.grid.cell(descriptors) else { return false };
        let slot = &mut self.elites[cell];
        match slot {
            Some(e) if e.fitness >= fitness => false,
            _ => {
                if slot.is_none() {
                    self.filled.push(cell);
                }
                let mut d = [0.0; DESCRIPTOR_COUNT];
                d.copy_from_slice(&descriptors[..DESCRIPTOR_COUNT]);
                *slot = Some(Elite { fitness, descriptors: d, found_at, genome: genome.to_vec() });
                true
            }
        }
    }

    /// The elite of `cell`, if any.
    pub fn elite(&self, cell: usize) -> Option<&Elite> {
        self.elites.get(cell).and_then(Option::as_ref)
    }

    /// Filled cells, in the order they were first filled.
    pub fn filled(&self) -> &[usize] {
        &self.filled
    }

    /// Fraction of the cells that hold an elite.
    pub fn coverage(&self) -> f64 {
        self.filled.len() as f64 / self.grid.cells() as f64
    }

    /// QD-score: the sum of the elites' fitness, a negative fitness counting as 0 (so that
    /// filling a cell never lowers it).
    pub fn qd_score(&self) -> f64 {
        let mut cells: Vec<usize> = self.filled.clone();
        cells.sort_unstable(); // a sum in cell order: the same bits however the cells were filled
        cells.iter().map(|&c| self.elites[c].as_ref().map_or(0.0, |e| e.fitness.max(0.0))).sum()
    }

    /// Elites found after evaluation `since`, in cell order: `(cell, elite)`.
    pub fn found_since(&self, since: usize) -> Vec<(usize, &Elite)> {
        let mut out: Vec<(usize, &Elite)> = self
            .filled
            .iter()
            .map(|&c| (c, self.elites[c].as_ref().expect("filled")))
            .filter(|(_, e)| e.found_at > since)
            .collect();
        out.sort_unstable_by_key(|(c, _)| *c);
        out
    }
}

/// Values before an elite's genes in its flat row: `[cell, fitness, foundAt, descriptors…]`.
pub const ELITE_HEADER: usize = 3 + DESCRIPTOR_COUNT;

impl Archive {
    /// Append the elites found after evaluation `since`, in cell order, as flat rows
    /// `[cell, fitness, foundAt, d₀ … d₄, genes…]` ([`ELITE_HEADER`] + genome length each):
    /// what crosses the worker boundary and what the golden hashes.
    pub fn write_flat(&self, since: usize, out: &mut Vec<f64>) {
        for (cell, e) in self.found_since(since) {
            out.extend_from_slice(&[cell as f64, e.fitness, e.found_at as f64]);
            out.extend_from_slice(&e.descriptors);
            out.extend_from_slice(&e.genome);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid() -> Grid {
        Grid {
            x: GridAxis { descriptor: Descriptor::Airtime, min: 0.0, max: 2.0, bins: 4 },
            y: GridAxis { descriptor: Descriptor::Rotation, min: -1.0, max: 1.0, bins: 2 },
        }
    }
    fn d(airtime: f64, rotation: f64) -> [f64; DESCRIPTOR_COUNT] {
        [airtime, 0.0, 1.0, 0.0, rotation]
    }

    #[test]
    fn cells_bin_and_clamp() {
        let g = grid();
        assert_eq!(g.cell(&d(0.0, -1.0)), Some(0));
        assert_eq!(g.cell(&d(0.49, -0.1)), Some(0));
        assert_eq!(g.cell(&d(0.5, -0.1)), Some(1));
        assert_eq!(g.cell(&d(1.99, 0.0)), Some(3 + 4));
        // Outside the range: the outermost bins.
        assert_eq!(g.cell(&d(-3.0, 5.0)), Some(4));
        assert_eq!(g.cell(&d(9.0, -9.0)), Some(3));
        assert_eq!(g.cell(&d(f64::INFINITY, f64::NEG_INFINITY)), Some(3));
        assert_eq!(g.cell(&d(f64::NAN, 0.0)), None);
    }

    #[test]
    fn an_elite_is_replaced_only_by_a_strictly_fitter_motion() {
        let mut a = Archive::new(grid());
        assert!(a.offer(&[1.0], 0.5, &d(0.1, 0.5), 1));
        assert!(!a.offer(&[2.0], 0.5, &d(0.2, 0.6), 2), "equal fitness keeps the first");
        assert!(a.offer(&[3.0], 0.7, &d(0.3, 0.7), 3));
        assert!(!a.offer(&[4.0], f64::NEG_INFINITY, &d(1.0, 0.0), 4));
        assert!(!a.offer(&[5.0], 1.0, &d(f64::NAN, 0.0), 5));
        assert!(a.offer(&[6.0], -2.0, &d(1.5, -0.5), 6));
        let e = a.elite(4).unwrap();
        assert_eq!((e.genome.as_slice(), e.fitness, e.found_at), (&[3.0][..], 0.7, 3));
        assert_eq!(a.filled(), &[4, 3]);
        assert_eq!(a.coverage(), 2.0 / 8.0);
        assert_eq!(a.qd_score(), 0.7, "a negative fitness counts as 0");
        assert_eq!(a.found_since(3).iter().map(|(c, _)| *c).collect::<Vec<_>>(), vec![3]);
        assert_eq!(a.found_since(0).iter().map(|(c, _)| *c).collect::<Vec<_>>(), vec![3, 4]);
    }

    #[test]
    fn bad_grids_are_refused_with_the_axis_named() {
        let mut g = grid();
        g.y.descriptor = Descriptor::Airtime;
        assert_eq!(g.validate().unwrap_err(), "grid: both axes are airtime; choose two different descriptors");
        let mut g = grid();
        g.x.bins = 0;
        assert_eq!(g.validate().unwrap_err(), "grid: the x axis (airtime) needs 1 to 100 bins (got 0)");
        let mut g = grid();
        g.y.max = -1.0;
        assert_eq!(g.validate().unwrap_err(), "grid: the y axis (rotation) needs finite min < max (got -1 … -1)");
        assert!(Grid::default().validate().is_ok());
        let json = serde_json::to_string(&Grid::default()).unwrap();
        assert_eq!(
            json,
            r#"{"x":{"descriptor":"airtime","min":0.0,"max":5.0,"bins":20},"y":{"descriptor":"distance","min":-5.0,"max":5.0,"bins":20}}"#
        );
    }
}
